/* cmd_runs.c — `shakelab runs` (the run log, a run shown, runs corrected,
 * excluded, included and deleted) and `shakelab recover RUN`. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "targets.h"
#include "lab/export.h"
#include "lab/quicklook.h"
#include "lab/runfile.h"
#include "lab/runs.h"
#include "model/err.h"
#include "model/units.h"
#include "report/tables.h"
#include "report/text.h"
#include "store/runs.h"
#include "store/store.h"

static const char runs_help[] =
    "usage: shakelab runs [--csv] [--wide]\n"
    "       shakelab runs show RUN [--csv | --html FILE]\n"
    "       shakelab runs set RUN [--label T] [--record-name N] [--hpga G] [--k K]\n"
    "                            [--rep N] [--surface S] [--marker-left-in X]\n"
    "                            [--marker-right-in Y] [--clear-markers] [--high-g]\n"
    "                            [--why TEXT]\n"
    "       shakelab runs exclude RUN --why TEXT\n"
    "       shakelab runs include RUN [--why TEXT]\n"
    "       shakelab runs delete RUN [--files]\n"
    "\n"
    "The runs in the store, each with its reduction and whether it counts in\n"
    "compare (and why not). A run still marked recording whose recorder is gone\n"
    "is shown, and stored, as interrupted; 'shakelab recover RUN' finalises it.\n"
    "--wide: every column. --csv: run_id,label,record_name,target_hpga_g,\n"
    "target_k,rep,status,frames,file,hpga_g,vpga_g,k,peak_disp_in,acc_at_peak_g,\n"
    "residual_disp_in,mu_d_identified,flags,surface,counts,not_counted_why,\n"
    "excluded_why,marker_left_in,marker_right_in,slid,noise_rms_g:table_h,\n"
    "noise_rms_g:table_v,noise_rms_g:block_h,noise_rms_in:lvdt,k_peaks,\n"
    "mu_d_vs_friction,spectrum_ratio_mean,spectrum_ratio_min,spectrum_ratio_max,\n"
    "first_frame_utc,trigger,trigger_frame,pre_trigger_s,command_lag_ms,\n"
    "command_peak_ratio,plan,plan_run_id\n"
    "(target_*: as given; the others achieved, from the reduction; empty until a\n"
    "run is reduced; k by least squares of table_v on table_h, k_peaks VPGA /\n"
    "HPGA; mu_d_vs_friction mu_d identified over the run's surface's mu_d from\n"
    "its friction tests; spectrum_ratio_* the 5 %-damped spectrum of table_h over\n"
    "its input's scaled to the target, 0.1-2 s, where the input is known: the sim\n"
    "driver's motion, or the stored motion named as the record; first_frame_utc\n"
    "the UTC of the file's first frame, ISO 8601 to the ms; trigger the start\n"
    "condition, trigger_frame the trigger's frame in the file, pre_trigger_s the\n"
    "pre-trigger length asked for; command_lag_ms the table's lag behind the\n"
    "controller's command_h at their cross-correlation's peak, command_peak_ratio\n"
    "the achieved peak over the commanded, where a run has a command_h; plan and\n"
    "plan_run_id the planned run it is an attempt at).\n"
    "'runs show' gives a run's metadata, channel map, reduction and processing,\n"
    "flags, markers and edits; with --csv its time series (time_s, then each\n"
    "channel: accelerometers in g, the LVDT in in, others in their SI unit);\n"
    "with --html FILE its quick look (the page record writes beside each run\n"
    "file: the reduction, each flag and what it means, every channel and its\n"
    "pre-event noise, the model at the run's achieved input over the LVDT).\n"
    "'runs set' corrects a run; a change to its targets or markers reduces it\n"
    "again. Markers are the permanent marks read on the floor after the run (in):\n"
    "their mean is compared with the LVDT's residual displacement, and a\n"
    "difference over 10 % flags markers_disagree. 'runs exclude' keeps a run out\n"
    "of every count, 'runs include' brings it back; 'runs delete' removes a\n"
    "failed or aborted run (its file too with --files). Every change is kept,\n"
    "old and new, in the run's history ('runs show').\n";

static const char recover_help[] =
    "usage: shakelab recover RUN\n"
    "\n"
    "Finalises an interrupted run: counts the frames its file holds, hashes it,\n"
    "marks it aborted and reduces what it holds.\n";

/* a value or "" for NAN */
static void opt_num(char *buf, size_t len, double v, const char *fmt)
{
    if (isnan(v))
        buf[0] = 0;
    else
        snprintf(buf, len, fmt, v);
}

/* RUN, the first operand after a subcommand's options */
static int run_id_of(const char *cmd, int argc, char **argv, int next, long *id)
{
    struct sl_err e;
    if (next >= argc)
        return cli_usage(cmd, "give a RUN id");
    if (next + 1 < argc)
        return cli_usage(cmd, "unexpected argument '%s'", argv[next + 1]);
    if (cli_int(argv[next], "RUN", 1, 1L << 53, id, &e) < 0)
        return cli_usage(cmd, "%s", e.msg);
    return CLI_GO_ON;
}

static int no_run(const char *cmd, struct sl_store *st, long id)
{
    return cli_error(cmd, "%s: no run %ld", sl_store_path(st), id);
}

static int set(const struct cli *c, int argc, char **argv)
{
    const char *label = NULL, *name = NULL, *surface = NULL, *why = NULL;
    double ml = NAN, mr = NAN, hpga = NAN, k = NAN;
    long rep = -1;
    int clear = 0, high_g = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("label", CLI_STRING, &label),
        CLI_OPT("record-name", CLI_STRING, &name),
        CLI_OPT_IN("hpga", CLI_DOUBLE, &hpga, &cli_hpga),
        CLI_OPT_IN("k", CLI_FRACTION, &k, &cli_k),
        CLI_OPT_INT("rep", &rep, 0, 1000000),
        CLI_OPT("surface", CLI_STRING, &surface),
        CLI_OPT("marker-left-in", CLI_DOUBLE, &ml),
        CLI_OPT("marker-right-in", CLI_DOUBLE, &mr),
        CLI_OPT("clear-markers", CLI_FLAG, &clear),
        CLI_OPT("high-g", CLI_FLAG, &high_g),
        CLI_OPT("why", CLI_STRING, &why),
        {0},
    };
    int next, rc = cli_parse("runs set", runs_help, opts, argc, argv, 1, &next);
    long id = 0;
    if (rc == CLI_GO_ON)
        rc = run_id_of("runs set", argc, argv, next, &id);
    if (rc != CLI_GO_ON)
        return rc;
    if (clear && (!isnan(ml) || !isnan(mr)))
        return cli_usage("runs set", "--clear-markers with a marker's reading: choose one");
    if ((rc = cli_target_plausible("runs set", "--hpga", hpga, high_g)) != CLI_OK)
        return rc;
    struct sl_run_change ch[10];
    size_t n = 0;
    if (label)
        ch[n++] = (struct sl_run_change){.field = "label", .text = label};
    if (name)
        ch[n++] = (struct sl_run_change){.field = "record_name", .text = name};
    if (rep >= 0)
        ch[n++] = (struct sl_run_change){.field = "rep", .value = (double)rep};
    if (surface)
        ch[n++] = (struct sl_run_change){.field = "surface", .text = surface};
    if (!isnan(ml))
        ch[n++] = (struct sl_run_change){.field = "marker_left_m", .value = ml * SL_M_PER_IN};
    if (!isnan(mr))
        ch[n++] = (struct sl_run_change){.field = "marker_right_m", .value = mr * SL_M_PER_IN};
    if (clear) {
        ch[n++] = (struct sl_run_change){.field = "marker_left_m", .clear = 1};
        ch[n++] = (struct sl_run_change){.field = "marker_right_m", .clear = 1};
    }
    if (n == 0 && isnan(hpga) && isnan(k))
        return cli_usage("runs set", "nothing to set");
    struct sl_store *st = cli_open_store(c, "runs set", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    rc = cli_targets_match("runs set", st, &hpga, &k);
    if (rc == CLI_OK && !isnan(hpga))
        ch[n++] = (struct sl_run_change){.field = "target_hpga_g", .value = hpga};
    if (rc == CLI_OK && !isnan(k))
        ch[n++] = (struct sl_run_change){.field = "target_k", .value = k};
    struct sl_err e;
    int found = rc == CLI_OK ? sl_lab_run_change(st, id, ch, n, why, &e) : 1;
    if (rc != CLI_OK)
        ;
    else if (found < 0)
        rc = cli_fail("runs set", &e);
    else if (found == 0)
        rc = no_run("runs set", st, id);
    else
        printf("run %ld: changed%s\n", id,
               !isnan(hpga) || !isnan(k) || !isnan(ml) || !isnan(mr) || clear
                   ? ", and reduced again"
                   : "");
    sl_store_close(st);
    return rc;
}

/* exclude (1) or include (0) */
static int exclude(const struct cli *c, int argc, char **argv, int out)
{
    const char *cmd = out ? "runs exclude" : "runs include", *why = NULL;
    const struct cli_opt opts[] = {CLI_OPT("why", CLI_STRING, &why), {0}};
    int next, rc = cli_parse(cmd, runs_help, opts, argc, argv, 1, &next);
    long id = 0;
    if (rc == CLI_GO_ON)
        rc = run_id_of(cmd, argc, argv, next, &id);
    if (rc != CLI_GO_ON)
        return rc;
    if (out && !why)
        return cli_usage(cmd, "--why TEXT is required: it is kept with the run");
    struct sl_store *st = cli_open_store(c, cmd, SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_run_change ch = {.field = "excluded_why", .text = why, .clear = !out};
    int found = sl_lab_run_change(st, id, &ch, 1, out ? NULL : why, &e);
    if (found < 0)
        rc = cli_fail(cmd, &e);
    else if (found == 0)
        rc = no_run(cmd, st, id);
    else {
        rc = CLI_OK;
        printf("run %ld %s\n", id, out ? "excluded: it counts nowhere" : "included again");
    }
    sl_store_close(st);
    return rc;
}

static int delete (const struct cli *c, int argc, char **argv)
{
    int files = 0;
    const struct cli_opt opts[] = {CLI_OPT("files", CLI_FLAG, &files), {0}};
    int next, rc = cli_parse("runs delete", runs_help, opts, argc, argv, 1, &next);
    long id = 0;
    if (rc == CLI_GO_ON)
        rc = run_id_of("runs delete", argc, argv, next, &id);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "runs delete", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    char *file = NULL;
    int found = sl_lab_run_delete(st, id, files, &file, &e);
    if (found < 0)
        rc = cli_fail("runs delete", &e);
    else if (found == 0)
        rc = no_run("runs delete", st, id);
    else {
        rc = CLI_OK;
        if (!*file)
            printf("run %ld deleted (it had no file)\n", id);
        else
            printf("run %ld deleted; its file %s %s\n", id, file,
                   files ? "was removed" : "stays (--files removes it)");
    }
    free(file);
    sl_store_close(st);
    return rc;
}

/* why a run does not count, or "" */
static const char *not_counted(const struct sl_run_row *r)
{
    return *r->hard_reason ? r->hard_reason : r->flag_reason;
}

/* JSON a key a line: a break after each comma outside nested braces */
static void json_wrapped(const char *j)
{
    int depth = 0;
    for (; *j; j++) {
        depth += (*j == '{') - (*j == '}');
        putchar(*j);
        if (*j == ',' && depth == 1)
            fputs("\n    ", stdout);
    }
    putchar('\n');
}

static void show_text(const struct sl_run_row *r, const struct sl_run_edit *ed, size_t ned)
{
    char kb[32], buf[4096];
    const char *why = not_counted(r);
    printf("run %lld: %s; %s%s\n", (long long)r->run_id, r->status,
           *why ? "does not count: " : "counts in compare", why);
    if (*r->excluded_why)
        printf("  excluded      %s\n", sl_text_shown(r->excluded_why, buf, sizeof buf));
    printf("  record_name   %s\n", sl_text_shown(r->record_name, buf, sizeof buf));
    if (*r->label)
        printf("  label         %s\n", sl_text_shown(r->label, buf, sizeof buf));
    printf("  surface       %s\n", sl_text_shown(r->surface, buf, sizeof buf));
    if (!isnan(r->target_hpga_g))
        printf("  target_hpga_g %g\n", r->target_hpga_g);
    if (!isnan(r->target_k))
        printf("  target_k      %s (%.9g)\n", sl_report_k_label(r->target_k, kb, sizeof kb),
               r->target_k);
    if (r->rep >= 0)
        printf("  rep           %lld\n", (long long)r->rep);
    printf("  recorded      %s from %s at %g samples/s: %lld frames (%.2f s)\n", r->started_at,
           sl_text_shown(r->driver_uri, buf, sizeof buf), r->rate_hz, (long long)r->frames,
           r->rate_hz > 0 ? (double)r->frames / r->rate_hz : 0.0);
    if (r->plan_run_id)
        printf("  planned run   %lld of plan %s\n", (long long)r->plan_run_id,
               sl_text_shown(r->plan, buf, sizeof buf));
    if (*r->first_frame_utc)
        printf("  first frame   %s (%s)\n", r->first_frame_utc, r->clock_source);
    if (r->trigger_frame >= 0)
        printf("  trigger       %s at %s: frame %lld of the file (%g s asked before it)\n",
               r->trigger, r->trigger_utc, (long long)r->trigger_frame, r->pre_trigger_s);
    else if (*r->trigger)
        printf("  trigger       %s\n", r->trigger);
    if (*r->message)
        printf("  message       %s\n", sl_text_shown(r->message, buf, sizeof buf));
    if (*r->file_path)
        printf("  file          %s\n  sha256        %s\n",
               sl_text_shown(r->file_path, buf, sizeof buf), *r->sha256 ? r->sha256 : "-");
    if (*r->channel_map)
        printf("\nchannel map, as recorded:\n%s%s", r->channel_map,
               r->channel_map[strlen(r->channel_map) - 1] == '\n' ? "" : "\n");
    if (!*r->processing) {
        printf("\nnot reduced\n");
    } else {
        printf("\nreduction (%s), processing ", r->reduced_at);
        json_wrapped(r->processing);
        if (!isnan(r->hpga_ms2))
            printf("  hpga_g           %.4f%s", r->hpga_ms2 / SL_G,
                   isnan(r->hpga_deviation) ? "\n" : "");
        if (!isnan(r->hpga_ms2) && !isnan(r->hpga_deviation))
            printf(" (%+.1f %% from the target)\n", 100 * r->hpga_deviation);
        if (!isnan(r->vpga_ms2))
            printf("  vpga_g           %.4f\n", r->vpga_ms2 / SL_G);
        if (!isnan(r->k))
            printf("  k                %.4f%s", r->k, isnan(r->k_deviation) ? "\n" : "");
        if (!isnan(r->k) && !isnan(r->k_deviation))
            printf(" (%+.4f from the target)\n", r->k_deviation);
        if (!isnan(r->peak_disp_m))
            printf("  peak_disp_in     %.4f at %.2f s\n", r->peak_disp_m / SL_M_PER_IN,
                   r->peak_disp_time_s);
        if (!isnan(r->residual_disp_m))
            printf("  residual_disp_in %.4f\n", r->residual_disp_m / SL_M_PER_IN);
        if (!isnan(r->acc_at_peak_ms2))
            printf("  acc_at_peak_g    %.4f\n", r->acc_at_peak_ms2 / SL_G);
        if (!isnan(r->slide_time_s))
            printf("  slide_time_s     %.2f\n", r->slide_time_s);
        if (!isnan(r->mu_d))
            printf("  mu_d_identified  %.4f (scatter %.4f, 1.4826 MAD)\n", r->mu_d,
                   r->mu_d_scatter);
        if (!isnan(r->mu_d) && !isnan(r->mu_d_friction))
            printf("  mu_d_vs_friction %.4f (the surface's friction tests give mu_d %.4f)\n",
                   r->mu_d / r->mu_d_friction, r->mu_d_friction);
        if (!isnan(r->command_lag_ms))
            printf("  command          the table %.1f ms behind command_h, its peak %.4f of "
                   "the commanded\n",
                   r->command_lag_ms, r->command_peak_ratio);
        if (!isnan(r->spectrum_ratio[0]))
            printf("  spectrum_ratio   %.4f mean, %.4f to %.4f over 0.1-2 s, against %s\n",
                   r->spectrum_ratio[0], r->spectrum_ratio[1], r->spectrum_ratio[2],
                   sl_text_shown(r->spectrum_input, buf, sizeof buf));
        else if (*r->spectrum_input)
            printf("  spectrum         %s\n", sl_text_shown(r->spectrum_input, buf, sizeof buf));
        static const char *const src[SL_MODEL_SOURCES] = {"friction-test", "identified"};
        for (int m = 0; m < SL_MODEL_SOURCES; m++) {
            const struct sl_reduction_model *x = &r->model[m];
            if (isnan(x->mu_d))
                continue;
            printf("  model, %-13s peak %.4f in, acc at the peak %.4f g, residual %.4f in "
                   "(mu_d %.4f, mu_s %.4f, the table's own motion, vertical %s)%s\n",
                   src[m], x->peak_disp_m / SL_M_PER_IN, x->acc_at_peak_ms2 / SL_G,
                   x->residual_disp_m / SL_M_PER_IN, x->mu_d, x->mu_s, r->model_vertical,
                   m == SL_MODEL_FRICTION && r->model_stale
                       ? ": stale, the friction tests changed since ('shakelab reduce')"
                       : "");
        }
    }
    if (*r->flags) {
        printf("\nflags\n");
        char *copy = strdup(r->flags), *save = NULL;
        for (char *f = copy ? strtok_r(copy, ",", &save) : NULL; f; f = strtok_r(NULL, ",", &save))
            printf("  %-20s %s\n", sl_text_shown(f, kb, sizeof kb),
                   sl_flag_meaning(f, buf, sizeof buf));
        free(copy);
    }
    if (!isnan(r->marker_left_m) || !isnan(r->marker_right_m)) {
        printf("\nmarkers (read on the floor after the run)\n");
        if (!isnan(r->marker_left_m))
            printf("  marker_left_in   %.4f\n", r->marker_left_m / SL_M_PER_IN);
        if (!isnan(r->marker_right_m))
            printf("  marker_right_in  %.4f\n", r->marker_right_m / SL_M_PER_IN);
        if (!isnan(r->residual_disp_m))
            printf("  compared with the LVDT's residual, %.4f in: %s\n",
                   fabs(r->residual_disp_m) / SL_M_PER_IN,
                   strstr(r->flags, "markers_disagree") ? "they disagree (over 10 %)"
                                                        : "they agree (within 10 %)");
    }
    if (ned) {
        printf("\nedits\n");
        for (size_t i = 0; i < ned; i++) {
            printf("  %s  %s: %s -> %s", ed[i].at, ed[i].field,
                   *ed[i].old_value ? ed[i].old_value : "(none)",
                   *ed[i].new_value ? ed[i].new_value : "(none)");
            if (*ed[i].why)
                printf("  (%s)", sl_text_shown(ed[i].why, buf, sizeof buf));
            putchar('\n');
        }
    }
}

/* the time series: time_s, then each channel in g, in or its SI unit */
static int show_csv(struct sl_store *st, long id)
{
    struct sl_lab_series rs;
    struct sl_err e;
    if (sl_lab_series_load(st, id, &rs, &e) < 0)
        return cli_fail("runs show", &e);
    int rc = sl_lab_series_csv(stdout, &rs) < 0 ? cli_error("runs show", "cannot write the CSV")
                                                : CLI_OK;
    sl_lab_series_free(&rs);
    return rc;
}

static int show(const struct cli *c, int argc, char **argv)
{
    int csv = 0;
    const char *html = NULL;
    const struct cli_opt opts[] = {
        CLI_OPT("csv", CLI_FLAG, &csv), CLI_OPT("html", CLI_STRING, &html), {0}};
    int next, rc = cli_parse("runs show", runs_help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && csv && html)
        rc = cli_usage("runs show", "--csv and --html are two answers: give one");
    long id = 0;
    if (rc == CLI_GO_ON)
        rc = run_id_of("runs show", argc, argv, next, &id);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "runs show", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_run_row r;
    struct sl_run_edit *ed = NULL;
    size_t ned = 0;
    int found = sl_lab_run_row(st, id, &r, &e);
    if (found < 0)
        rc = cli_fail("runs show", &e);
    else if (found == 0)
        rc = no_run("runs show", st, id);
    else if (csv)
        rc = show_csv(st, id);
    else if (html) {
        if (sl_lab_quicklook(st, id, html, &e) < 0)
            rc = cli_fail("runs show", &e);
        else {
            printf("the quick look of run %ld: %s\n", id, html);
            rc = CLI_OK;
        }
    } else if (sl_store_run_edits(st, id, &ed, &ned, &e) < 0)
        rc = cli_fail("runs show", &e);
    else {
        show_text(&r, ed, ned);
        rc = CLI_OK;
    }
    if (found == 1)
        sl_run_row_free(&r);
    sl_run_edits_free(ed, ned);
    sl_store_close(st);
    return rc;
}

static void list_csv(const struct sl_run_row *rows, size_t n)
{
    printf("run_id,label,record_name,target_hpga_g,target_k,rep,status,frames,file,hpga_g,"
           "vpga_g,k,peak_disp_in,acc_at_peak_g,residual_disp_in,mu_d_identified,flags,surface,"
           "counts,not_counted_why,excluded_why,marker_left_in,marker_right_in,slid,"
           "noise_rms_g:table_h,noise_rms_g:table_v,noise_rms_g:block_h,noise_rms_in:lvdt,"
           "k_peaks,mu_d_vs_friction,spectrum_ratio_mean,spectrum_ratio_min,"
           "spectrum_ratio_max,first_frame_utc,trigger,trigger_frame,pre_trigger_s,"
           "command_lag_ms,command_peak_ratio,plan,plan_run_id,model_peak_disp_in_friction,"
           "model_peak_disp_in_identified,model_acc_at_peak_g_friction,"
           "model_acc_at_peak_g_identified,model_residual_disp_in_friction,"
           "model_residual_disp_in_identified,model_mu_d_friction,model_vertical,"
           "model_stale\n");
    for (size_t i = 0; i < n; i++) {
        const struct sl_run_row *r = &rows[i];
        char h[32], k[32], rep[32] = "", red[9][32];
        opt_num(h, sizeof h, r->target_hpga_g, "%g");
        opt_num(k, sizeof k, r->target_k, "%.6f");
        if (r->rep >= 0)
            snprintf(rep, sizeof rep, "%lld", (long long)r->rep);
        const double v[9] = {r->hpga_ms2 / SL_G,
                             r->vpga_ms2 / SL_G,
                             r->k,
                             r->peak_disp_m / SL_M_PER_IN,
                             r->acc_at_peak_ms2 / SL_G,
                             r->residual_disp_m / SL_M_PER_IN,
                             r->mu_d,
                             r->marker_left_m / SL_M_PER_IN,
                             r->marker_right_m / SL_M_PER_IN};
        for (int j = 0; j < 9; j++)
            opt_num(red[j], sizeof red[j], v[j], "%.6f");
        printf("%lld,", (long long)r->run_id);
        sl_csv_text(stdout, r->label);
        putchar(',');
        sl_csv_text(stdout, r->record_name);
        printf(",%s,%s,%s,%s,%lld,", h, k, rep, r->status, (long long)r->frames);
        sl_csv_text(stdout, r->file_path);
        printf(",%s,%s,%s,%s,%s,%s,%s,", red[0], red[1], red[2], red[3], red[4], red[5], red[6]);
        sl_csv_text(stdout, r->flags);
        putchar(',');
        sl_csv_text(stdout, r->surface);
        printf(",%d,%s,", !*not_counted(r), not_counted(r));
        sl_csv_text(stdout, r->excluded_why);
        printf(",%s,%s,", red[7], red[8]);
        if (!isnan(r->slide_time_s))
            printf("%d", r->slide_time_s > 0);
        const double nz[9] = {r->noise_rms[0] / SL_G,
                              r->noise_rms[1] / SL_G,
                              r->noise_rms[2] / SL_G,
                              r->noise_rms[3] / SL_M_PER_IN,
                              r->k_peaks,
                              r->mu_d / r->mu_d_friction,
                              r->spectrum_ratio[0],
                              r->spectrum_ratio[1],
                              r->spectrum_ratio[2]};
        for (int j = 0; j < 9; j++) {
            char b[32];
            opt_num(b, sizeof b, nz[j], "%.6g");
            printf(",%s", b);
        }
        printf(",%s,", r->first_frame_utc);
        sl_csv_text(stdout, r->trigger);
        char pre[32] = "";
        opt_num(pre, sizeof pre, r->pre_trigger_s, "%g");
        if (r->trigger_frame >= 0)
            printf(",%lld,%s", (long long)r->trigger_frame, pre);
        else
            printf(",,%s", pre);
        char lag[32], ratio[32];
        opt_num(lag, sizeof lag, r->command_lag_ms, "%.3f");
        opt_num(ratio, sizeof ratio, r->command_peak_ratio, "%.6g");
        printf(",%s,%s,", lag, ratio);
        sl_csv_text(stdout, r->plan);
        if (r->plan_run_id)
            printf(",%lld", (long long)r->plan_run_id);
        else
            putchar(',');
        /* a stale friction model is not shown as if it were of today's mu_d */
        const struct sl_reduction_model *mf = &r->model[SL_MODEL_FRICTION],
                                        *mi = &r->model[SL_MODEL_IDENTIFIED];
        double fs = r->model_stale ? NAN : 1.0;
        const double mv[7] = {fs * mf->peak_disp_m / SL_M_PER_IN,
                              mi->peak_disp_m / SL_M_PER_IN,
                              fs * mf->acc_at_peak_ms2 / SL_G,
                              mi->acc_at_peak_ms2 / SL_G,
                              fs * mf->residual_disp_m / SL_M_PER_IN,
                              mi->residual_disp_m / SL_M_PER_IN,
                              mf->mu_d};
        for (int j = 0; j < 7; j++) {
            char b[32];
            opt_num(b, sizeof b, mv[j], "%.6f");
            printf(",%s", b);
        }
        printf(",%s,%d\n", r->model_vertical, r->model_stale);
    }
}

/* the terminal's table: 100 columns, or with wide every column */
static void list_text(const struct sl_run_row *rows, size_t n, int wide)
{
    printf("%-5s %-10s %13s %8s %3s %-11s %7s %6s %7s", "run", "record", "target_hpga_g",
           "target_k", "rep", "status", "hpga_g", "k", "peak_in");
    if (wide)
        printf(" %7s %8s %8s %7s %-24s %-12s %-10s %s  %s", "vpga_g", "acc_pk_g", "resid_in",
               "mu_d_id", "first_frame_utc", "label", "surface", "file", "flags");
    printf(" %s\n", "counts");
    for (size_t i = 0; i < n; i++) {
        const struct sl_run_row *r = &rows[i];
        char h[32], k[32] = "", rep[32] = "", red[6][32], kb[32];
        opt_num(h, sizeof h, r->target_hpga_g, "%g");
        if (!isnan(r->target_k))
            snprintf(k, sizeof k, "%s", sl_report_k_label(r->target_k, kb, sizeof kb));
        if (r->rep >= 0)
            snprintf(rep, sizeof rep, "%lld", (long long)r->rep);
        opt_num(red[0], sizeof red[0], r->hpga_ms2 / SL_G, "%.4f");
        opt_num(red[1], sizeof red[1], r->k, "%.3f");
        opt_num(red[2], sizeof red[2], r->peak_disp_m / SL_M_PER_IN, "%.4f");
        opt_num(red[3], sizeof red[3], r->vpga_ms2 / SL_G, "%.4f");
        opt_num(red[4], sizeof red[4], r->acc_at_peak_ms2 / SL_G, "%.4f");
        opt_num(red[5], sizeof red[5], r->residual_disp_m / SL_M_PER_IN, "%.4f");
        char name[16], why[40];
        const char *nc = not_counted(r);
        snprintf(why, sizeof why, "%s%s", *nc ? "no: " : "yes", nc);
        printf("%-5lld %-10.10s %13s %8.8s %3s %-11s %7.7s %6.6s %7.7s", (long long)r->run_id,
               sl_text_shown(r->record_name, name, sizeof name), h, k, rep, r->status, red[0],
               red[1], red[2]);
        if (wide) {
            char mu[32], label[16], surf[16], file[4096];
            opt_num(mu, sizeof mu, r->mu_d, "%.4f");
            printf(" %7.7s %8.8s %8.8s %7.7s %-24.24s %-12.12s %-10.10s %s  %s", red[3], red[4],
                   red[5], mu, r->first_frame_utc, sl_text_shown(r->label, label, sizeof label),
                   sl_text_shown(r->surface, surf, sizeof surf),
                   sl_text_shown(r->file_path, file, sizeof file), r->flags);
        }
        printf(" %.20s\n", why);
    }
}

int cmd_runs(const struct cli *c, int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "set"))
        return set(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "exclude"))
        return exclude(c, argc - 1, argv + 1, 1);
    if (argc > 1 && !strcmp(argv[1], "include"))
        return exclude(c, argc - 1, argv + 1, 0);
    if (argc > 1 && !strcmp(argv[1], "delete"))
        return delete (c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "show"))
        return show(c, argc - 1, argv + 1);
    int csv = 0, wide = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("csv", CLI_FLAG, &csv), CLI_OPT("wide", CLI_FLAG, &wide), {0}};
    int next, rc = cli_parse("runs", runs_help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next != argc)
        rc = cli_usage("runs", "unexpected argument '%s' (runs show|set|exclude|include|delete)",
                       argv[next]);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "runs", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_run_row *rows;
    size_t n;
    rc = sl_lab_runs_list(st, &rows, &n, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("runs", &e);
    if (csv)
        list_csv(rows, n);
    else
        list_text(rows, n, wide);
    size_t stale = 0;
    for (size_t i = 0; i < n; i++)
        stale += rows[i].model_stale;
    cli_stale_models("runs", stale, 0);
    sl_run_rows_free(rows, n);
    return CLI_OK;
}

int cmd_recover(const struct cli *c, int argc, char **argv)
{
    if (argc == 2 && !strcmp(argv[1], "--help")) {
        fputs(recover_help, stdout);
        return CLI_OK;
    }
    if (argc != 2)
        return cli_usage("recover", "give one RUN id");
    struct sl_err e;
    long id;
    if (cli_int(argv[1], "RUN", 1, 1L << 53, &id, &e) < 0)
        return cli_usage("recover", "%s", e.msg);
    struct sl_store *st = cli_open_store(c, "recover", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    struct sl_lab_recovered r;
    int rc = CLI_FAIL;
    if (sl_lab_recover(st, id, &r, &e) < 0) {
        cli_fail("recover", &e);
    } else {
        printf("run %ld aborted: %llu frames in %s, sha256 %s\n", id, (unsigned long long)r.frames,
               r.path, r.sha256);
        if (r.reducible && !r.reduced)
            fprintf(stderr, "shakelab: recover: run %ld was recovered but not reduced: %s\n", id,
                    r.reduce_err.msg);
        rc = CLI_OK;
    }
    sl_lab_recovered_free(&r);
    sl_store_close(st);
    return rc;
}
