/* cmd_runs.c — `shakelab runs` (the run log) and `shakelab recover RUN`. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "report/text.h"
#include "lab/runs.h"
#include "model/err.h"
#include "model/units.h"
#include "store/runs.h"
#include "store/store.h"

static const char runs_help[] =
    "usage: shakelab runs [--csv]\n"
    "       shakelab runs set RUN [--marker-left-in X] [--marker-right-in Y]\n"
    "\n"
    "The runs in the store. A run still marked recording whose recorder is gone\n"
    "is shown, and stored, as interrupted; 'shakelab recover RUN' finalises it.\n"
    "--csv: run_id,label,record_name,target_hpga_g,target_k,rep,status,frames,file,\n"
    "hpga_g,vpga_g,k,peak_disp_in,acc_at_peak_g,residual_disp_in,mu_d_identified,\n"
    "flags (the reduction; empty until a run is reduced). 'runs set' stores the\n"
    "permanent markers' readings and reduces the run again, flagging\n"
    "markers_disagree when they and the LVDT differ by more than 10 %.\n";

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

static int set(const struct cli *c, int argc, char **argv)
{
    if (argc < 2)
        return cli_usage("runs set", "give a RUN id");
    struct sl_err e;
    long id;
    if (cli_int(argv[1], "RUN", 1, 1L << 53, &id, &e) < 0)
        return cli_usage("runs set", "%s", e.msg);
    double ml = NAN, mr = NAN;
    for (int i = 2; i < argc; i++) {
        double *dst = !strcmp(argv[i], "--marker-left-in")    ? &ml
                      : !strcmp(argv[i], "--marker-right-in") ? &mr
                                                              : NULL;
        if (!dst || i + 1 >= argc)
            return cli_usage("runs set", "expected --marker-left-in X or --marker-right-in Y");
        const char *what = argv[i++];
        if (cli_double(argv[i], what, dst, &e) < 0)
            return cli_usage("runs set", "%s", e.msg);
    }
    if (isnan(ml) && isnan(mr))
        return cli_usage("runs set", "nothing to set");
    struct sl_store *st = cli_open_store(c, "runs set", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    int rc = CLI_FAIL;
    int found = sl_lab_set_markers(st, id, isnan(ml) ? NAN : ml * SL_M_PER_IN,
                                   isnan(mr) ? NAN : mr * SL_M_PER_IN, &e);
    if (found < 0) {
        cli_fail("runs set", &e);
        goto out;
    }
    if (found == 0) {
        cli_error("runs set", "%s: no run %ld", sl_store_path(st), id);
        goto out;
    }
    printf("run %ld: markers stored, reduced again\n", id);
    rc = CLI_OK;
out:
    sl_store_close(st);
    return rc;
}

int cmd_runs(const struct cli *c, int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "set"))
        return set(c, argc - 1, argv + 1);
    int csv = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--csv"))
            csv = 1;
        else if (!strcmp(argv[i], "--help")) {
            fputs(runs_help, stdout);
            return CLI_OK;
        } else
            return cli_usage("runs", "unexpected argument '%s'", argv[i]);
    }
    struct sl_store *st = cli_open_store(c, "runs", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_run_row *rows;
    size_t n;
    int rc = sl_lab_runs_list(st, &rows, &n, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("runs", &e);
    if (csv)
        printf("run_id,label,record_name,target_hpga_g,target_k,rep,status,frames,file,hpga_g,"
               "vpga_g,k,peak_disp_in,acc_at_peak_g,residual_disp_in,mu_d_identified,flags\n");
    else
        printf("%-5s %-12s %-10s %6s %8s %3s %-11s %7s %7s %7s %8s %8s %8s  %s  %s\n", "run",
               "label", "record", "hpga_g", "k", "rep", "status", "frames", "hpga", "k_got",
               "peak_in", "acc_pk_g", "mu_d_id", "file", "flags");
    for (size_t i = 0; i < n; i++) {
        const struct sl_run_row *r = &rows[i];
        char h[32], k[32], rep[32] = "", red[7][32];
        opt_num(h, sizeof h, r->target_hpga_g, "%g");
        opt_num(k, sizeof k, r->target_k, "%.6f");
        if (r->rep >= 0)
            snprintf(rep, sizeof rep, "%lld", (long long)r->rep);
        const double v[7] = {r->hpga_ms2 / SL_G,
                             r->vpga_ms2 / SL_G,
                             r->k,
                             r->peak_disp_m / SL_M_PER_IN,
                             r->acc_at_peak_ms2 / SL_G,
                             r->residual_disp_m / SL_M_PER_IN,
                             r->mu_d};
        for (int j = 0; j < 7; j++)
            opt_num(red[j], sizeof red[j], v[j], "%.6f");
        if (csv) {
            printf("%lld,", (long long)r->run_id);
            sl_csv_text(stdout, r->label);
            putchar(',');
            sl_csv_text(stdout, r->record_name);
            printf(",%s,%s,%s,%s,%lld,", h, k, rep, r->status, (long long)r->frames);
            sl_csv_text(stdout, r->file_path);
            printf(",%s,%s,%s,%s,%s,%s,%s,", red[0], red[1], red[2], red[3], red[4], red[5],
                   red[6]);
            sl_csv_text(stdout, r->flags);
            putchar('\n');
        } else {
            char label[16], name[16], file[4096];
            printf("%-5lld %-12.12s %-10.10s %6s %8.8s %3s %-11s %7lld %7.7s %7.7s %8.8s %8.8s "
                   "%8.8s  %s  %s\n",
                   (long long)r->run_id, sl_text_shown(r->label, label, sizeof label),
                   sl_text_shown(r->record_name, name, sizeof name), h, k, rep, r->status,
                   (long long)r->frames, red[0], red[2], red[3], red[4], red[6],
                   sl_text_shown(r->file_path, file, sizeof file), r->flags);
        }
    }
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
