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

/* the latest campaign at the surface's current friction estimate */
static int default_campaign(struct sl_store *st, const char *surface, long long *id,
                            struct sl_err *e)
{
    struct friction_est fe;
    struct sl_err why;
    if (friction_estimate(st, surface, 0.7, &fe, &why) < 0)
        return sl_err_set(e, "%s; or give --campaign", why.msg);
    sqlite3_stmt *s;
    sqlite3 *db = sl_store_db(st);
    if (sqlite3_prepare_v2(db,
                           "SELECT campaign_id FROM campaign WHERE mu_d_source = 'friction' AND "
                           "friction_surface_id = ? AND abs(json_extract(friction_estimate, "
                           "'$.mu_d') - ?) < 1e-12 ORDER BY campaign_id DESC LIMIT 1",
                           -1, &s, NULL) != SQLITE_OK)
        return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
    sqlite3_bind_int64(s, 1, fe.surface_id);
    sqlite3_bind_double(s, 2, fe.mu_d);
    int found = sqlite3_step(s) == SQLITE_ROW;
    if (found)
        *id = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    if (!found)
        return sl_err_set(e,
                          "%s: no campaign at the current friction estimate of '%s' (mu_d "
                          "%.6f); run 'shakelab predict --motions SET --mu-d friction' or give "
                          "--campaign",
                          sl_store_path(st), fe.surface, fe.mu_d);
    return 0;
}

static int find_campaign(struct sl_store *st, const char *c, long long *id, struct sl_err *e)
{
    sqlite3_stmt *s;
    sqlite3 *db = sl_store_db(st);
    if (sqlite3_prepare_v2(db,
                           "SELECT campaign_id FROM campaign WHERE name = ?1 OR "
                           "CAST(campaign_id AS TEXT) = ?1",
                           -1, &s, NULL) != SQLITE_OK)
        return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
    sqlite3_bind_text(s, 1, c, -1, SQLITE_STATIC);
    int found = sqlite3_step(s) == SQLITE_ROW;
    if (found)
        *id = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return found ? 0 : sl_err_set(e, "%s: no campaign '%s'", sl_store_path(st), c);
}

struct row {
    double h, k, t, em, mm, ep, mp;
    int n, ez, mn;
};

static int wanted(double t, const double *thr, size_t nthr)
{
    if (!thr)
        return 1;
    for (size_t i = 0; i < nthr; i++)
        if (fabs(thr[i] - t) < 1e-9)
            return 1;
    return 0;
}

int model_stripes(struct sl_store *st, long long cid, double mu, double k, double thr, double *x,
                  int *n, int *z, int max, struct sl_err *e)
{
    sqlite3 *db = sl_store_db(st);
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(db,
                           "SELECT c.hpga_g, c.n, x.n_exceed FROM prediction_cell c JOIN "
                           "prediction_exceed x USING (cell_id) WHERE c.campaign_id = ? AND "
                           "abs(c.mu_d - ?) < 1e-12 AND abs(c.k - ?) < 5e-10 AND x.threshold_in "
                           "= ? ORDER BY c.hpga_g",
                           -1, &s, NULL) != SQLITE_OK)
        return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
    sqlite3_bind_int64(s, 1, cid);
    sqlite3_bind_double(s, 2, mu);
    sqlite3_bind_double(s, 3, k);
    sqlite3_bind_double(s, 4, thr);
    int m = 0;
    while (m < max && sqlite3_step(s) == SQLITE_ROW) {
        x[m] = sqlite3_column_double(s, 0);
        n[m] = sqlite3_column_int(s, 1);
        z[m] = sqlite3_column_int(s, 2);
        m++;
    }
    sqlite3_finalize(s);
    return m;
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

int compare_print(struct sl_store *st, long long cid, const char *mu_s, const double *thr,
                  size_t nthr, int fits, int boot, int csv, FILE *out, struct sl_err *e)
{
    sqlite3 *db = sl_store_db(st);
    sqlite3_stmt *s;
    /* the campaign's mu_d values: one unless --mu-d says which */
    double mu = NAN;
    if (mu_s) {
        if (cli_double(mu_s, "--mu-d", &mu, e) < 0)
            return -1;
    } else {
        if (sqlite3_prepare_v2(db,
                               "SELECT DISTINCT mu_d FROM prediction_cell WHERE campaign_id = ?",
                               -1, &s, NULL) != SQLITE_OK)
            return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
        sqlite3_bind_int64(s, 1, cid);
        int nm = 0;
        while (sqlite3_step(s) == SQLITE_ROW) {
            mu = sqlite3_column_double(s, 0);
            nm++;
        }
        sqlite3_finalize(s);
        if (nm > 1)
            return sl_err_set(e, "campaign %lld has %d values of mu_d: choose one with --mu-d", cid,
                              nm);
        if (nm == 0)
            return sl_err_set(e, "campaign %lld has no predictions", cid);
    }
    /* The experiment's cells, binned in one pass over the run results (the
     * same as the cell_experiment view, which is for the sqlite3 shell), then
     * each beside the model's cell from cell_prediction. */
    struct cell {
        double h, k, sum_peak;
        int n;
        double *peaks;
        int cap;
    } cells[256];
    int nc = 0;
    if (sqlite3_prepare_v2(db, "SELECT target_hpga_g, target_k, peak_disp_in FROM run_result", -1,
                           &s, NULL) != SQLITE_OK)
        return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
    int oom = 0;
    while (sqlite3_step(s) == SQLITE_ROW) {
        double h = sqlite3_column_double(s, 0), k = sqlite3_column_double(s, 1);
        double pk = sqlite3_column_double(s, 2);
        int c = 0;
        while (c < nc && !(cells[c].h == h && cells[c].k == k))
            c++;
        if (c == nc) {
            if (nc == 256)
                continue;
            cells[nc++] = (struct cell){h, k, 0, 0, NULL, 0};
        }
        struct cell *q = &cells[c];
        if (q->n == q->cap) {
            int cap = q->cap ? 2 * q->cap : 64;
            double *np = realloc(q->peaks, (size_t)cap * sizeof *np);
            if (!np) {
                oom = 1;
                break;
            }
            q->peaks = np;
            q->cap = cap;
        }
        q->peaks[q->n++] = pk;
        q->sum_peak += pk;
    }
    sqlite3_finalize(s);
    size_t n = 0, cap = 256;
    struct row *rows = oom ? NULL : malloc(cap * sizeof *rows);
    if (rows &&
        sqlite3_prepare_v2(db,
                           "SELECT hpga_g, k, threshold_in, mean_peak_disp_in, p_exceed, n, "
                           "CAST(round(p_exceed * n) AS INTEGER) FROM cell_prediction WHERE "
                           "campaign_id = ? AND abs(mu_d - ?) < 1e-12 ORDER BY k, hpga_g, "
                           "threshold_in",
                           -1, &s, NULL) != SQLITE_OK) {
        free(rows);
        rows = NULL;
    }
    if (rows) {
        sqlite3_bind_int64(s, 1, cid);
        sqlite3_bind_double(s, 2, mu);
        while (sqlite3_step(s) == SQLITE_ROW) {
            double h = sqlite3_column_double(s, 0), k = sqlite3_column_double(s, 1);
            double t = sqlite3_column_double(s, 2);
            if (!wanted(t, thr, nthr))
                continue;
            const struct cell *q = NULL;
            for (int c = 0; c < nc; c++) /* as the view joins: to 1e-9 */
                if (fabs(cells[c].h - h) < 5e-10 && fabs(cells[c].k - k) < 5e-10)
                    q = &cells[c];
            if (!q || q->n == 0)
                continue;
            int ez = 0;
            for (int i = 0; i < q->n; i++)
                ez += q->peaks[i] > t;
            if (n == cap) {
                struct row *nr = realloc(rows, 2 * cap * sizeof *nr);
                if (!nr)
                    break;
                rows = nr;
                cap *= 2;
            }
            rows[n++] = (struct row){q->h,
                                     q->k,
                                     t,
                                     q->sum_peak / q->n,
                                     sqlite3_column_double(s, 3),
                                     (double)ez / q->n,
                                     sqlite3_column_double(s, 4),
                                     q->n,
                                     ez,
                                     sqlite3_column_int(s, 5)};
        }
    }
    for (int c = 0; c < nc; c++)
        free(cells[c].peaks);
    sqlite3_finalize(s);
    if (!rows)
        return sl_err_set(e, "out of memory");
    if (n == 0) {
        free(rows);
        return sl_err_set(e,
                          "no cell has both runs and predictions (campaign %lld, mu_d %g): "
                          "are the runs' target HPGA and k on the campaign's grid?",
                          cid, mu);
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
            fprintf(out, "campaign %lld, mu_d = %g: experiment (exp) beside model\n", cid, mu);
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
        fprintf(out, "campaign %lld, mu_d = %g: lognormal fragility fits (Baker 2015)\n", cid, mu);
    int rc = 0;
    for (size_t i = 0; i < n && rc == 0;) {
        size_t j = i, m;
        double x[64];
        int nn[64], zz[64];
        while (j < n && rows[j].k == rows[i].k)
            j++;
        /* the thresholds of this k, each with its stripes */
        for (size_t a = i; a < j; a++) {
            int first = 1;
            for (size_t b = i; b < a; b++)
                if (rows[b].t == rows[a].t)
                    first = 0;
            if (!first)
                continue;
            m = 0;
            for (size_t b = i; b < j; b++)
                if (rows[b].t == rows[a].t && m < 64) {
                    x[m] = rows[b].h;
                    nn[m] = rows[b].n;
                    zz[m] = rows[b].ez;
                    m++;
                }
            if (!csv)
                fprintf(out, "\nk = %s, threshold %g in\n", cli_k_label(rows[a].k, kb, sizeof kb),
                        rows[a].t);
            struct sl_fragility f;
            if (sl_fragility_fit_boot(x, nn, zz, m, boot, 2026, &f, e) < 0) {
                rc = -1;
                break;
            }
            print_fit(out, csv, "experiment", rows[a].k, rows[a].t, &f);
            /* the model at every HPGA of its grid */
            int got = model_stripes(st, cid, mu, rows[a].k, rows[a].t, x, nn, zz, 64, e);
            if (got < 0) {
                rc = -1;
                break;
            }
            m = (size_t)got;
            if (m && sl_fragility_fit_boot(x, nn, zz, m, boot, 2027, &f, e) < 0) {
                rc = -1;
                break;
            }
            if (m)
                print_fit(out, csv, "model", rows[a].k, rows[a].t, &f);
        }
        i = j;
    }
    free(rows);
    return rc;
}

int compare_campaign(struct sl_store *st, const char *camp, const char *surface, long long *id,
                     struct sl_err *e)
{
    return camp ? find_campaign(st, camp, id, e) : default_campaign(st, surface, id, e);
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
    long long id = 0;
    int rc = CLI_OK;
    if ((camp ? find_campaign(st, camp, &id, &e) : default_campaign(st, surface, &id, &e)) < 0 ||
        compare_print(st, id, mu, thr, nthr, fits, (int)boot, csv, stdout, &e) < 0)
        rc = cli_fail("compare", &e);
    free(thr);
    sl_store_close(st);
    return rc;
}
