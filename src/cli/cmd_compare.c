/* cmd_compare.c — `shakelab compare`: the experiments beside the model for
 * every HPGA/k cell (the report's Tables 3.1-3.5 side by side), from the
 * store's cell_compare view, and lognormal fragility fits of both. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "model/err.h"
#include "model/fragility.h"
#include "model/paper.h"
#include "store/campaigns.h"
#include "lab/campaign.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab compare [--campaign C] [--surface S] [--mu-d M]\n"
    "                        [--thresholds 0.1,...] [--fits [--boot 1000]] [--csv]\n"
    "\n"
    "Experiment beside model per HPGA/k cell and threshold: the number of runs,\n"
    "their mean peak displacement, the fraction beyond each threshold, and the\n"
    "model's. Runs are binned by target HPGA and k. By default the campaign is\n"
    "the latest whose mu_d came from the current friction estimate of the\n"
    "surface (default 'default', or the one surface with friction tests). --fits adds lognormal "
    "fragility fits (Baker\n"
    "2015, maximum likelihood; theta in g, beta, 90 % bootstrap intervals).\n"
    "--csv: hpga_g,k,n_runs,exp_mean_peak_disp_in,model_mean_peak_disp_in,\n"
    "threshold_in,exp_p,model_p; with --fits: source,k,threshold_in,status,\n"
    "theta_g,beta,theta_lo_g,theta_hi_g,beta_lo,beta_hi,nll.\n";

struct row {
    double h, k, t, em, mm, ep, mp;
    int n, ez, mn;
};

static int wanted(double t, const double *thr, size_t nthr)
{
    if (!thr)
        return 1;
    for (size_t i = 0; i < nthr; i++)
        if (fabs(thr[i] - t) < SL_GRID_EPS)
            return 1;
    return 0;
}

static void print_fit(FILE *out, int csv, const char *src, double k, double t,
                      const struct sl_fragility *f)
{
    static const char *const st[] = {"ok", "no_exceedance", "all_exceed", "separated"};
    if (csv) {
        fprintf(out, "%s,%.6f,%g,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", src, k, t, st[f->status],
                f->theta, f->beta, f->theta_lo, f->theta_hi, f->beta_lo, f->beta_hi, f->nll);
        return;
    }
    if (f->status == SL_FIT_OK)
        fprintf(out, "  %-10s theta %6.3f g [%6.3f, %6.3f]  beta %6.3f [%6.3f, %6.3f]\n", src,
                f->theta, f->theta_lo, f->theta_hi, f->beta, f->beta_lo, f->beta_hi);
    else
        fprintf(out, "  %-10s %s%s\n", src,
                f->status == SL_FIT_NONE_EXCEED  ? "no run exceeds: theta above the HPGA tested"
                : f->status == SL_FIT_ALL_EXCEED ? "every run exceeds: theta below the HPGA tested"
                                                 : "a clean step between HPGA levels: beta -> 0",
                "");
}

int compare_print(struct sl_store *st, int64_t cid, const char *mu_s, const double *thr,
                  size_t nthr, int fits, int boot, int csv, FILE *out, struct sl_err *e)
{
    /* the campaign's mu_d values: one unless --mu-d says which */
    double mu = NAN;
    if (mu_s) {
        if (cli_double(mu_s, "--mu-d", &mu, e) < 0)
            return -1;
    } else {
        double *mus;
        size_t nm;
        if (sl_store_campaign_mu_d(st, cid, &mus, &nm, e) < 0)
            return -1;
        if (nm)
            mu = mus[nm - 1];
        free(mus);
        if (nm > 1)
            return sl_err_set(e, "campaign %lld has %zu values of mu_d: choose one with --mu-d",
                              (long long)cid, nm);
        if (nm == 0)
            return sl_err_set(e, "campaign %lld has no predictions", (long long)cid);
    }
    /* the experiment's cells beside the model's (the cell_compare view),
     * at the thresholds asked for */
    struct sl_cell_compare *all;
    size_t nall, n = 0;
    if (sl_store_cells_compare(st, cid, mu, &all, &nall, e) < 0)
        return -1;
    struct row *rows = malloc((nall ? nall : 1) * sizeof *rows);
    if (!rows) {
        free(all);
        return sl_err_set(e, "out of memory");
    }
    for (size_t i = 0; i < nall; i++)
        if (wanted(all[i].threshold_in, thr, nthr)) {
            const struct sl_cell_compare *q = &all[i];
            rows[n++] = (struct row){q->hpga_g,
                                     q->k,
                                     q->threshold_in,
                                     q->exp_mean_peak_disp_in,
                                     q->model_mean_peak_disp_in,
                                     q->exp_p,
                                     q->model_p,
                                     q->n_runs,
                                     q->exp_n_exceed,
                                     q->model_n};
        }
    free(all);
    if (n == 0) {
        free(rows);
        return sl_err_set(e,
                          "no cell has both runs and predictions (campaign %lld, mu_d %g): "
                          "are the runs' target HPGA and k on the campaign's grid?",
                          (long long)cid, mu);
    }
    char kb[32];
    if (!fits) {
        if (csv) {
            fprintf(out, "hpga_g,k,n_runs,exp_mean_peak_disp_in,model_mean_peak_disp_in,"
                         "threshold_in,exp_p,model_p\n");
            for (size_t i = 0; i < n; i++)
                fprintf(out, "%g,%.6f,%d,%.6f,%.6f,%g,%.6f,%.6f\n", rows[i].h, rows[i].k, rows[i].n,
                        rows[i].em, rows[i].mm, rows[i].t, rows[i].ep, rows[i].mp);
        } else {
            fprintf(out, "campaign %lld, mu_d = %g: experiment (exp) beside model\n",
                    (long long)cid, mu);
            for (size_t i = 0; i < n; i++) {
                if (i == 0 || rows[i].k != rows[i - 1].k) {
                    /* two header lines: the thresholds, then exp / model under each */
                    fprintf(out, "\nk = %s\n%-6s %4s %21s", cli_k_label(rows[i].k, kb, sizeof kb),
                            "", "", "mean peak, in");
                    size_t nt = 0;
                    while (i + nt < n && rows[i + nt].k == rows[i].k && rows[i + nt].h == rows[i].h)
                        nt++;
                    for (size_t j = i; j < i + nt; j++) {
                        char th[32];
                        int w = snprintf(th, sizeof th, "P > %g in", rows[j].t), pad = (17 - w) / 2;
                        fprintf(out, "   %*s%-*s", pad > 0 ? pad : 0, "", 17 - (pad > 0 ? pad : 0),
                                th);
                    }
                    fprintf(out, "\n%-6s %4s %10s %10s", "HPGA", "runs", "exp", "model");
                    for (size_t j = 0; j < nt; j++)
                        fprintf(out, "   %7s / %-7s", "exp", "model");
                    fputc('\n', out);
                }
                if (i == 0 || rows[i].h != rows[i - 1].h || rows[i].k != rows[i - 1].k) {
                    fprintf(out, "%-6g %4d %10.4f %10.4f", rows[i].h, rows[i].n, rows[i].em,
                            rows[i].mm);
                }
                fprintf(out, "   %7.3f / %-7.3f", rows[i].ep, rows[i].mp);
                if (i + 1 == n || rows[i + 1].h != rows[i].h || rows[i + 1].k != rows[i].k)
                    fputc('\n', out);
            }
        }
        free(rows);
        return 0;
    }
    /* fits: per k and threshold, the experiment's stripes and the model's */
    if (csv)
        fprintf(out, "source,k,threshold_in,status,theta_g,beta,theta_lo_g,theta_hi_g,beta_lo,"
                     "beta_hi,nll\n");
    else
        fprintf(out, "campaign %lld, mu_d = %g: lognormal fragility fits (Baker 2015)\n",
                (long long)cid, mu);
    int rc = 0;
    double *x = malloc(n * sizeof *x);
    int *nn = malloc(n * sizeof *nn), *zz = malloc(n * sizeof *zz);
    if (!x || !nn || !zz)
        rc = sl_err_set(e, "out of memory");
    for (size_t i = 0; i < n && rc == 0;) {
        size_t j = i;
        while (j < n && rows[j].k == rows[i].k)
            j++;
        /* the thresholds of this k, each with its stripes */
        for (size_t a = i; a < j && rc == 0; a++) {
            int first = 1;
            for (size_t b = i; b < a; b++)
                if (rows[b].t == rows[a].t)
                    first = 0;
            if (!first)
                continue;
            size_t m = 0;
            for (size_t b = i; b < j; b++)
                if (rows[b].t == rows[a].t) {
                    x[m] = rows[b].h;
                    nn[m] = rows[b].n;
                    zz[m] = rows[b].ez;
                    m++;
                }
            if (!csv)
                fprintf(out, "\nk = %s, threshold %g in\n", cli_k_label(rows[a].k, kb, sizeof kb),
                        rows[a].t);
            struct sl_fragility f;
            if (sl_fragility_fit_boot(x, nn, zz, m, boot, SL_FIT_SEED_EXPERIMENT, &f, e) < 0) {
                rc = -1;
                break;
            }
            print_fit(out, csv, "experiment", rows[a].k, rows[a].t, &f);
            /* the model at every HPGA of its grid */
            struct sl_stripes ms;
            if (sl_store_stripes_model(st, cid, mu, rows[a].k, rows[a].t, &ms, e) < 0) {
                rc = -1;
                break;
            }
            if (ms.m && sl_fragility_fit_boot(ms.hpga_g, ms.n, ms.n_exceed, ms.m, boot,
                                              SL_FIT_SEED_MODEL, &f, e) < 0)
                rc = -1;
            else if (ms.m)
                print_fit(out, csv, "model", rows[a].k, rows[a].t, &f);
            sl_stripes_free(&ms);
        }
        i = j;
    }
    free(x);
    free(nn);
    free(zz);
    free(rows);
    return rc;
}

int cmd_compare(const struct cli *c, int argc, char **argv)
{
    static const struct option opts[] = {
        {"campaign", 1, 0, 'c'},   {"surface", 1, 0, 's'}, {"mu-d", 1, 0, 'm'},
        {"thresholds", 1, 0, 't'}, {"fits", 0, 0, 'f'},    {"boot", 1, 0, 'b'},
        {"csv", 0, 0, 'v'},        {"help", 0, 0, 'h'},    {0, 0, 0, 0},
    };
    const char *camp = NULL, *surface = NULL, *mu = NULL;
    double *thr = NULL;
    size_t nthr = 0;
    long boot = 1000;
    int fits = 0, csv = 0, o;
    struct sl_err e;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case 'c':
            camp = optarg;
            break;
        case 's':
            surface = optarg;
            break;
        case 'm':
            mu = optarg;
            break;
        case 't':
            free(thr);
            bad = cli_list(optarg, "--thresholds", &thr, &nthr, &e);
            break;
        case 'f':
            fits = 1;
            break;
        case 'b':
            bad = cli_int(optarg, "--boot", 0, 100000, &boot, &e);
            break;
        case 'v':
            csv = 1;
            break;
        case 'h':
            free(thr);
            fputs(help, stdout);
            return CLI_OK;
        default:
            free(thr);
            return cli_usage("compare", "bad option");
        }
        if (bad) {
            free(thr);
            return cli_usage("compare", "%s", e.msg);
        }
    }
    if (optind != argc) {
        free(thr);
        return cli_usage("compare", "unexpected argument '%s'", argv[optind]);
    }
    struct sl_store *st = cli_open_store(c, "compare");
    if (!st) {
        free(thr);
        return CLI_FAIL;
    }
    int64_t id = 0;
    int rc = CLI_OK;
    if (sl_lab_campaign(st, camp, surface, &id, &e) < 0 ||
        compare_print(st, id, mu, thr, nthr, fits, (int)boot, csv, stdout, &e) < 0)
        rc = cli_fail("compare", &e);
    free(thr);
    sl_store_close(st);
    return rc;
}
