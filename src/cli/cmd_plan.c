/* cmd_plan.c — `shakelab plan`: run plans made, imported, exported and
 * listed (lab/plan.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "formats/table.h"
#include "lab/drivefiles.h"
#include "lab/plan.h"
#include "model/err.h"
#include "report/tables.h"
#include "report/text.h"
#include "store/plans.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab plan create --name P --records SET[,SET...] (--hpga LIST\n"
    "                            --k LIST --reps N | --counts FILE.csv)\n"
    "       shakelab plan import --name P FILE.csv\n"
    "       shakelab plan export P\n"
    "       shakelab plan list [--csv]\n"
    "       shakelab plan status P [--csv] [--runs]\n"
    "       shakelab plan next P\n"
    "       shakelab plan check P --table FILE [--mass-kg M] [--taper S]\n"
    "\n"
    "A run plan: the planned runs of a test campaign, each a stored motion at a\n"
    "target HPGA and k, and its repetition. 'plan create' makes one from the\n"
    "records (a set: each of its motions; SET/MOTION: one) x --hpga x --k, each\n"
    "record --reps times a cell; or from --counts, a CSV of hpga_g,k,runs whose\n"
    "runs go to the records in turn (Table 3.1's way:\n"
    "fixtures/plan-table-3.1.csv). 'plan import' reads a plan CSV: a header\n"
    "naming record,hpga_g,k,rep (record: SET when the set holds one motion, else\n"
    "SET/MOTION; k may be 1/3), other columns kept as notes. A row naming no\n"
    "stored motion, an HPGA not above 0, a k outside (-10, 10) or one that lifts\n"
    "the block off the floor, a rep not a whole number from 1, or a row given\n"
    "twice, is refused with its line, and nothing is stored. 'plan export' writes\n"
    "the plan back as that CSV; 'plan list' the plans, with their runs, cells and\n"
    "records. 'record --plan P --next' records the next planned run without an\n"
    "accepted run (the latest attempt that counts), 'record --plan-run N' a given\n"
    "one. 'plan status' gives per cell (record, HPGA, k) the runs planned,\n"
    "recorded, accepted, flagged and to repeat, and the accepted runs' achieved\n"
    "HPGA and k; --csv: record,hpga_g,k,planned,recorded,accepted,flagged,\n"
    "to_repeat,hpga_achieved_g,hpga_deviation,k_achieved,k_deviation; --runs: each\n"
    "planned run. 'plan next' names the next planned run and its drive file.\n"
    "'plan check' makes every planned run's drive signal as 'shakelab drive' does\n"
    "and says which exceed the table's limits (exit 1 when any does), writing\n"
    "nothing.\n";

/* "a,b,c" into its parts (in the copy) */
static char **split(char *s, size_t *n)
{
    *n = 0;
    char **v = malloc((strlen(s) / 2 + 2) * sizeof *v), *save = NULL;
    for (char *t = v ? strtok_r(s, ",", &save) : NULL; t; t = strtok_r(NULL, ",", &save))
        v[(*n)++] = t;
    return v;
}

static int create(const struct cli *c, int argc, char **argv)
{
    const char *name = NULL, *records = NULL, *counts = NULL;
    struct cli_list hpga = {0}, k = {0};
    long reps = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("name", CLI_STRING, &name),
        CLI_OPT("records", CLI_STRING, &records),
        CLI_OPT_IN("hpga", CLI_LIST, &hpga, &cli_hpga),
        CLI_OPT_IN("k", CLI_LIST, &k, &cli_k),
        CLI_OPT_INT("reps", &reps, 1, 1000),
        CLI_OPT("counts", CLI_STRING, &counts),
        {0},
    };
    int next, rc = cli_parse("plan create", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next < argc)
        rc = cli_usage("plan create", "unexpected argument '%s'", argv[next]);
    else if (rc == CLI_GO_ON && (!name || !records))
        rc = cli_usage("plan create", "--name P and --records SET[,SET...] are required");
    else if (rc == CLI_GO_ON && !counts == !(hpga.v || k.v || reps))
        rc = cli_usage("plan create", "give --hpga, --k and --reps, or --counts FILE.csv");
    else if (rc == CLI_GO_ON && !counts && !(hpga.v && k.v && reps))
        rc = cli_usage("plan create", "--hpga, --k and --reps go together");
    struct sl_lab_plan_cell *cells = NULL;
    size_t ncells = 0, nrec = 0;
    struct sl_err e;
    if (rc == CLI_GO_ON && counts && sl_lab_plan_cells_read(counts, &cells, &ncells, &e) < 0)
        rc = cli_usage("plan create", "--counts: %s", e.msg);
    char *copy = rc == CLI_GO_ON ? strdup(records) : NULL;
    char **rec = copy ? split(copy, &nrec) : NULL;
    if (rc == CLI_GO_ON && !rec)
        rc = cli_error("plan create", "out of memory");
    struct sl_store *st = rc == CLI_GO_ON ? cli_open_store(c, "plan create", SL_STORE_WRITE) : NULL;
    if (rc == CLI_GO_ON && !st)
        rc = CLI_FAIL;
    if (rc == CLI_GO_ON) {
        struct sl_lab_plan_new p = {.name = name,
                                    .records = (const char *const *)rec,
                                    .nrec = nrec,
                                    .hpga_g = hpga.v,
                                    .nh = hpga.n,
                                    .k = k.v,
                                    .nk = k.n,
                                    .reps = reps,
                                    .cells = cells,
                                    .ncells = ncells};
        struct sl_lab_plan_made made;
        if (sl_lab_plan_create(st, &p, &made, &e) < 0)
            rc = made.bad ? cli_usage("plan create", "%s", e.msg) : cli_fail("plan create", &e);
        else
            rc = printf("plan %s: %zu runs, %zu cells, %zu records\n", name, made.runs, made.cells,
                        made.records) < 0
                     ? CLI_FAIL
                     : CLI_OK;
    }
    if (st)
        sl_store_close(st);
    free(rec);
    free(copy);
    free(cells);
    cli_opts_free(opts);
    return rc;
}

static int import(const struct cli *c, int argc, char **argv)
{
    const char *name = NULL;
    const struct cli_opt opts[] = {CLI_OPT("name", CLI_STRING, &name), {0}};
    int next, rc = cli_parse("plan import", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && (!name || next + 1 != argc))
        rc = cli_usage("plan import", "give --name P and one FILE.csv");
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan import", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_lab_plan_made made;
    if (sl_lab_plan_import(st, name, argv[next], &made, &e) < 0)
        rc = made.bad ? cli_usage("plan import", "%s", e.msg) : cli_fail("plan import", &e);
    else
        rc = printf("plan %s: %zu runs from %s\n", name, made.runs, argv[next]) < 0 ? CLI_FAIL
                                                                                    : CLI_OK;
    sl_store_close(st);
    return rc;
}

static int export(const struct cli *c, int argc, char **argv)
{
    const struct cli_opt opts[] = {{0}};
    int next, rc = cli_parse("plan export", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next + 1 != argc)
        rc = cli_usage("plan export", "give one plan's name");
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan export", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    int found = sl_lab_plan_export(st, argv[next], stdout, &e);
    rc = found < 0    ? cli_fail("plan export", &e)
         : found == 0 ? cli_error("plan export", "%s: no plan '%s' ('shakelab plan list')",
                                  sl_store_path(st), argv[next])
                      : CLI_OK;
    sl_store_close(st);
    return rc;
}

static int list(const struct cli *c, int argc, char **argv)
{
    int csv = 0;
    const struct cli_opt opts[] = {CLI_OPT("csv", CLI_FLAG, &csv), {0}};
    int next, rc = cli_parse("plan list", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next < argc)
        rc = cli_usage("plan list", "unexpected argument '%s'", argv[next]);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan list", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_plan_summary *p;
    size_t n;
    if (sl_store_plans_list(st, &p, &n, &e) < 0) {
        sl_store_close(st);
        return cli_fail("plan list", &e);
    }
    printf(csv ? "plan_id,name,runs,cells,records,created_at\n" : "%-5s %-20s %6s %6s %8s  %s\n",
           "plan", "name", "runs", "cells", "records", "created");
    for (size_t i = 0; i < n; i++) {
        char buf[64];
        if (csv) {
            printf("%lld,", (long long)p[i].plan_id);
            sl_csv_text(stdout, p[i].name);
            printf(",%zu,%zu,%zu,%s\n", p[i].runs, p[i].cells, p[i].records, p[i].created_at);
        } else {
            printf("%-5lld %-20s %6zu %6zu %8zu  %s\n", (long long)p[i].plan_id,
                   sl_text_shown(p[i].name, buf, sizeof buf), p[i].runs, p[i].cells, p[i].records,
                   p[i].created_at);
        }
    }
    sl_plan_summaries_free(p, n);
    sl_store_close(st);
    return CLI_OK;
}

static void num(char *buf, size_t len, double v, const char *fmt)
{
    if (isnan(v))
        *buf = 0;
    else
        snprintf(buf, len, fmt, v);
}

static int status(const struct cli *c, int argc, char **argv)
{
    int csv = 0, runs = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("csv", CLI_FLAG, &csv), CLI_OPT("runs", CLI_FLAG, &runs), {0}};
    int next, rc = cli_parse("plan status", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next + 1 != argc)
        rc = cli_usage("plan status", "give one plan's name");
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan status", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_lab_plan_status ps;
    int found = sl_lab_plan_status(st, argv[next], &ps, &e);
    if (found <= 0) {
        rc = found < 0 ? cli_fail("plan status", &e)
                       : cli_error("plan status", "%s: no plan '%s' ('shakelab plan list')",
                                   sl_store_path(st), argv[next]);
        sl_store_close(st);
        return rc;
    }
    char kb[32], a[32], b[32], d1[32], d2[32], buf[256];
    if (runs) { /* each planned run */
        printf(csv ? "plan_run_id,record,hpga_g,k,rep,attempts,accepted_run_id,last_run_id,"
                     "last_status,flags,why,hpga_achieved_g,k_achieved\n"
                   : "%-6s %-24s %6s %5s %3s %8s %8s %6s  %s\n",
               "prun", "record", "hpga_g", "k", "rep", "attempts", "accepted", "last", "flags");
        for (size_t i = 0; i < ps.nruns; i++) {
            const struct sl_plan_run_state *r = &ps.run[i];
            num(a, sizeof a, r->hpga_achieved_g, "%.6f");
            num(b, sizeof b, r->k_achieved, "%.6f");
            if (csv) {
                printf("%lld,", (long long)r->plan_run_id);
                sl_csv_text(stdout, r->record);
                printf(",%g,%.17g,%ld,%ld,", r->hpga_g, r->k, r->rep, r->attempts);
                if (r->accepted_run_id)
                    printf("%lld", (long long)r->accepted_run_id);
                putchar(',');
                if (r->last_run_id)
                    printf("%lld", (long long)r->last_run_id);
                printf(",%s,", r->last_status);
                sl_csv_text(stdout, r->last_flags);
                printf(",%s,%s,%s\n", r->last_why, a, b);
            } else {
                printf("%-6lld %-24s %6g %5s %3ld %8ld %8lld %6lld  %s\n",
                       (long long)r->plan_run_id, sl_text_shown(r->record, buf, 25), r->hpga_g,
                       sl_report_k_label(r->k, kb, sizeof kb), r->rep, r->attempts,
                       (long long)r->accepted_run_id, (long long)r->last_run_id, r->last_flags);
            }
        }
    } else {
        printf(csv ? "record,hpga_g,k,planned,recorded,accepted,flagged,to_repeat,"
                     "hpga_achieved_g,hpga_deviation,k_achieved,k_deviation\n"
                   : "%-30s %6s %5s %7s %8s %8s %7s %9s %7s %6s\n",
               "record", "hpga_g", "k", "planned", "recorded", "accepted", "flagged", "to_repeat",
               "hpga_ac", "k_ac");
        for (size_t i = 0; i < ps.ncells; i++) {
            const struct sl_lab_plan_cell_status *cs = &ps.cell[i];
            num(a, sizeof a, cs->hpga_achieved_g, "%.6f");
            num(b, sizeof b, cs->k_achieved, "%.6f");
            num(d1, sizeof d1, cs->hpga_achieved_g / cs->hpga_g - 1.0, "%+.6f");
            num(d2, sizeof d2, cs->k_achieved - cs->k, "%+.6f");
            if (csv) {
                sl_csv_text(stdout, cs->record);
                printf(",%g,%.17g,%zu,%zu,%zu,%zu,%zu,%s,%s,%s,%s\n", cs->hpga_g, cs->k,
                       cs->planned, cs->recorded, cs->accepted, cs->flagged, cs->to_repeat, a, d1,
                       b, d2);
            } else {
                printf("%-30s %6g %5s %7zu %8zu %8zu %7zu %9zu %7.7s %6.6s\n",
                       sl_text_shown(cs->record, buf, 31), cs->hpga_g,
                       sl_report_k_label(cs->k, kb, sizeof kb), cs->planned, cs->recorded,
                       cs->accepted, cs->flagged, cs->to_repeat, a, b);
            }
        }
        if (!csv) { /* what to do: the runs to repeat, and how many are missing */
            size_t missing = 0;
            for (size_t i = 0; i < ps.nruns; i++) {
                const struct sl_plan_run_state *r = &ps.run[i];
                missing += r->attempts == 0;
                if (r->attempts && !r->accepted_run_id)
                    printf("repeat planned run %lld (%s, %g g, k %s, rep %ld): run %lld %s%s%s\n",
                           (long long)r->plan_run_id, sl_text_shown(r->record, buf, 64), r->hpga_g,
                           sl_report_k_label(r->k, kb, sizeof kb), r->rep,
                           (long long)r->last_run_id, *r->last_why ? r->last_why : r->last_status,
                           *r->last_flags ? ", flags " : "", r->last_flags);
            }
            printf("%zu of %zu planned runs not yet recorded\n", missing, ps.nruns);
        }
    }
    sl_lab_plan_status_free(&ps);
    sl_store_close(st);
    return CLI_OK;
}

static int next_run(const struct cli *c, int argc, char **argv)
{
    const struct cli_opt opts[] = {{0}};
    int next, rc = cli_parse("plan next", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next + 1 != argc)
        rc = cli_usage("plan next", "give one plan's name");
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan next", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_lab_plan_status ps;
    int found = sl_lab_plan_status(st, argv[next], &ps, &e);
    rc = found < 0    ? cli_fail("plan next", &e)
         : found == 0 ? cli_error("plan next", "%s: no plan '%s' ('shakelab plan list')",
                                  sl_store_path(st), argv[next])
                      : CLI_FAIL;
    int named = 0;
    for (size_t i = 0; found == 1 && i < ps.nruns && !named; i++) {
        const struct sl_plan_run_state *r = &ps.run[i];
        char kb[32];
        if (r->accepted_run_id)
            continue;
        printf("planned run %lld: %s, %g g, k %s, rep %ld (attempt %ld): shakelab record "
               "--plan-run %lld ...\n",
               (long long)r->plan_run_id, r->record, r->hpga_g,
               sl_report_k_label(r->k, kb, sizeof kb), r->rep, r->attempts + 1,
               (long long)r->plan_run_id);
        named = 1;
        char *wav;
        int has = sl_store_plan_drive_wav(st, r->plan_run_id, &wav, &e);
        if (has < 0)
            rc = cli_fail("plan next", &e);
        else if (has)
            rc = printf("drive file: %s\n", wav) < 0 ? CLI_FAIL : CLI_OK;
        else
            rc = printf("drive file: none yet (shakelab drive --plan %s --run %lld --out DIR)\n",
                        argv[next], (long long)r->plan_run_id) < 0
                     ? CLI_FAIL
                     : CLI_OK;
        free(wav);
    }
    if (found == 1 && !named)
        cli_error("plan next", "plan %s is complete: every planned run has an accepted run",
                  argv[next]);
    if (found == 1)
        sl_lab_plan_status_free(&ps);
    sl_store_close(st);
    return rc;
}

static int check(const struct cli *c, int argc, char **argv)
{
    const char *table_path = NULL;
    double mass = NAN, taper = SL_LAB_TAPER_S;
    const struct cli_opt opts[] = {
        CLI_OPT("table", CLI_STRING, &table_path),
        CLI_OPT("mass-kg", CLI_DOUBLE, &mass),
        CLI_OPT("taper", CLI_DOUBLE, &taper),
        {0},
    };
    int next, rc = cli_parse("plan check", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next + 1 != argc)
        rc = cli_usage("plan check", "give one plan's name");
    else if (rc == CLI_GO_ON && !table_path)
        rc = cli_usage("plan check", "--table FILE is required (the table's limits)");
    struct sl_table table;
    struct sl_lab_drive_opts o;
    if (rc == CLI_GO_ON)
        rc = cli_drive_opts("plan check", table_path, mass, taper, &table, &o);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan check", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_lab_drives d;
    if (sl_lab_drives(st, argv[next], 0, &o, NULL, &d, &e) < 0) {
        rc = d.bad ? cli_usage("plan check", "%s", e.msg) : cli_fail("plan check", &e);
    } else {
        fputs(d.why, stdout);
        printf("plan %s: %zu of %zu planned runs within the limits of %s (largest displacement "
               "%.4g m of +-%.4g, velocity %.4g m/s of %.4g)%s\n",
               argv[next], d.runs - d.refused, d.runs, table_path, d.max_disp_m, table.stroke_m,
               d.max_vel_ms, table.velocity_ms,
               isnan(mass) ? "; payload not checked (no --mass-kg)" : "");
        rc = d.refused ? CLI_FAIL : CLI_OK;
    }
    sl_lab_drives_free(&d);
    sl_store_close(st);
    return rc;
}

int cmd_plan(const struct cli *c, int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "check"))
        return check(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "status"))
        return status(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "next"))
        return next_run(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "create"))
        return create(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "import"))
        return import(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "export"))
        return export(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "list"))
        return list(c, argc - 1, argv + 1);
    const struct cli_opt opts[] = {{0}};
    int next, rc = cli_parse("plan", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next < argc)
        return cli_usage(
            "plan", "unknown subcommand '%s' (create, import, export, list, status, next, check)",
            argv[next]);
    return cli_usage("plan",
                     "give a subcommand: create, import, export, list, status, next or check");
}
