/* cmd_report.c — `shakelab report --out FILE.html`: one self-contained page
 * with the campaign, the friction estimate, experiment beside model, the
 * fragility curves, run time histories and the motion set's spectrum, the
 * figures inline as SVG (drawn with PLplot). */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "model/err.h"
#include "model/fragility.h"
#include "model/nehrp.h"
#include "model/spectrum.h"
#include "model/units.h"
#include "report/plot.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab report [--campaign C] [--surface S] --out FILE.html\n"
    "\n"
    "Writes one self-contained page: the campaign (default: as compare chooses),\n"
    "the friction estimate, experiment beside model per HPGA/k cell, fragility\n"
    "curves for 1 and 2 in (experiment, model and both lognormal fits), the time\n"
    "histories of a run per record at the strongest shaking, and the motion\n"
    "set's mean spectrum against the NEHRP target.\n";

static void esc(FILE *o, const char *s)
{
    for (; s && *s; s++)
        if (*s == '<')
            fputs("&lt;", o);
        else if (*s == '>')
            fputs("&gt;", o);
        else if (*s == '&')
            fputs("&amp;", o);
        else
            fputc(*s, o);
}

/* the SVG file inline, from its <svg ...> on */
static int inline_svg(FILE *o, const char *path, const char *caption)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)len + 1);
    size_t got = b ? fread(b, 1, (size_t)len, f) : 0;
    fclose(f);
    unlink(path);
    if (!b)
        return -1;
    b[got] = 0;
    char *svg = strstr(b, "<svg");
    fputs("<figure>", o);
    fputs(svg ? svg : "", o);
    fprintf(o, "<figcaption>");
    esc(o, caption);
    fprintf(o, "</figcaption></figure>\n");
    free(b);
    return svg ? 0 : -1;
}

static int q1(sqlite3 *db, const char *sql, long long id, char *out, size_t len)
{
    sqlite3_stmt *s;
    out[0] = 0;
    if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    int ok = sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0);
    if (ok)
        snprintf(out, len, "%s", sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
    return ok ? 0 : -1;
}

static int fragility_figure(FILE *o, struct sl_store *st, long long cid, double mu, double k,
                            double thr, const char *tmp, struct sl_err *e)
{
    sqlite3 *db = sl_store_db(st);
    double xe[64], xm[64];
    int ne[64], ze[64], nm[64], zm[64];
    size_t me = 0, mm = 0;
    sqlite3_stmt *s;
    /* the experiment: runs binned by target HPGA and k */
    if (sqlite3_prepare_v2(db,
                           "SELECT target_hpga_g, count(*), sum(peak_disp_in > ?3) FROM "
                           "run_result WHERE abs(target_k - ?1) < 5e-10 GROUP BY target_hpga_g "
                           "ORDER BY target_hpga_g",
                           -1, &s, NULL) != SQLITE_OK)
        return sl_err_set(e, "%s", sqlite3_errmsg(db));
    sqlite3_bind_double(s, 1, k);
    sqlite3_bind_double(s, 3, thr);
    while (sqlite3_step(s) == SQLITE_ROW && me < 64) {
        xe[me] = sqlite3_column_double(s, 0);
        ne[me] = sqlite3_column_int(s, 1);
        ze[me] = sqlite3_column_int(s, 2);
        me++;
    }
    sqlite3_finalize(s);
    int got = model_stripes(st, cid, mu, k, thr, xm, nm, zm, 64, e);
    if (got < 0)
        return -1;
    mm = (size_t)got;
    if (!me && !mm)
        return 0;
    struct sl_fragility fe, fm;
    if ((me && sl_fragility_fit_boot(xe, ne, ze, me, 200, 2026, &fe, e) < 0) ||
        (mm && sl_fragility_fit_boot(xm, nm, zm, mm, 200, 2027, &fm, e) < 0))
        return -1;
    struct sl_plot_stripes se = {xe, ne, ze, me}, sm = {xm, nm, zm, mm};
    char kb[32], title[160], path[4200], cap[400];
    snprintf(title, sizeof title, "threshold %g in, k = %s, mu_d = %.4f", thr,
             cli_k_label(k, kb, sizeof kb), mu);
    snprintf(path, sizeof path, "%s/frag.svg", tmp);
    if (sl_plot_fragility(path, title, me ? &se : NULL, me ? &fe : NULL, mm ? &sm : NULL,
                          mm ? &fm : NULL, e) < 0)
        return -1;
    snprintf(cap, sizeof cap,
             "Fragility, %s. Experiment: theta %.3f g, beta %.3f; model: theta %.3f g, beta %.3f "
             "(maximum likelihood, Baker 2015; NaN where the data have no transition).",
             title, fe.theta, fe.beta, fm.theta, fm.beta);
    return inline_svg(o, path, cap) < 0 ? sl_err_set(e, "%s: no SVG drawn", path) : 0;
}

/* the friction estimate the campaign's mu_d came from, as a table */
static void friction_table(FILE *o, sqlite3 *db, long long cid)
{
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(db,
                           "SELECT json_extract(friction_estimate, '$.surface'), "
                           "json_extract(friction_estimate, '$.pull.n'), "
                           "json_extract(friction_estimate, '$.pull.mu_s'), "
                           "json_extract(friction_estimate, '$.tilt.n'), "
                           "json_extract(friction_estimate, '$.tilt.mu_s'), "
                           "json_extract(friction_estimate, '$.mu_s'), "
                           "json_extract(friction_estimate, '$.scale'), "
                           "json_extract(friction_estimate, '$.scale_source'), "
                           "json_extract(friction_estimate, '$.mu_d') FROM campaign WHERE "
                           "campaign_id = ?",
                           -1, &s, NULL) != SQLITE_OK)
        return;
    sqlite3_bind_int64(s, 1, cid);
    if (sqlite3_step(s) == SQLITE_ROW) {
        fprintf(o, "<h2>Friction estimate</h2>\n<p>Surface ");
        esc(o, (const char *)sqlite3_column_text(s, 0));
        fprintf(o, ".</p><table id=\"friction\"><tr><th>test</th><th>n</th><th>mu_s</th></tr>\n");
        static const char *const m[2] = {"pulling (F/N)", "tilting (tan theta)"};
        for (int i = 0; i < 2; i++)
            if (sqlite3_column_int(s, 1 + 2 * i) > 0)
                fprintf(o, "<tr><td>%s</td><td>%d</td><td>%.4f</td></tr>\n", m[i],
                        sqlite3_column_int(s, 1 + 2 * i), sqlite3_column_double(s, 2 + 2 * i));
        fprintf(o,
                "<tr><td>mean of the methods</td><td></td><td>%.4f</td></tr></table>\n<p>mu_d = "
                "%.4g mu_s = %.4f (the scale from ",
                sqlite3_column_double(s, 5), sqlite3_column_double(s, 6),
                sqlite3_column_double(s, 8));
        esc(o, (const char *)sqlite3_column_text(s, 7));
        fprintf(o, ").</p>\n");
    }
    sqlite3_finalize(s);
}

/* columns of the campaign's cell_compare rows at mu_d, in an order */
static sqlite3_stmt *campaign_cells(sqlite3 *db, const char *columns, const char *order,
                                    long long cid, double mu)
{
    char sql[512];
    snprintf(sql, sizeof sql,
             "SELECT %s FROM cell_compare WHERE campaign_id = ? AND abs(mu_d - ?) < 1e-12 "
             "ORDER BY %s",
             columns, order);
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK)
        return NULL;
    sqlite3_bind_int64(s, 1, cid);
    sqlite3_bind_double(s, 2, mu);
    return s;
}

/* experiment beside model: a table per k, a row per HPGA, the mean peak
 * and the fraction beyond each threshold side by side; returns the cells */
static int compare_tables(FILE *o, sqlite3 *db, long long cid, double mu)
{
    int cells = 0;
    double thr[32];
    int nt = 0;
    sqlite3_stmt *s = campaign_cells(db, "DISTINCT threshold_in", "threshold_in", cid, mu);
    if (!s)
        return 0;
    while (sqlite3_step(s) == SQLITE_ROW && nt < 32)
        thr[nt++] = sqlite3_column_double(s, 0);
    sqlite3_finalize(s);
    fprintf(o, "<h2>Experiment beside model</h2>\n<p>Runs binned by target HPGA and k: their "
               "number, the mean peak sliding and the fraction sliding beyond each threshold, "
               "the experiment's (exp) beside the model's.</p>\n");
    if (!(s = campaign_cells(db,
                             "hpga_g, k, n_runs, exp_mean_peak_disp_in, model_mean_peak_disp_in, "
                             "threshold_in, exp_p, model_p",
                             "k, hpga_g, threshold_in", cid, mu)))
        return 0;
    double k_at = NAN, h_at = NAN;
    char kb[32];
    while (sqlite3_step(s) == SQLITE_ROW) {
        double h = sqlite3_column_double(s, 0), k = sqlite3_column_double(s, 1);
        if (k != k_at) {
            if (!isnan(k_at))
                fprintf(o, "</tr></table></div>\n");
            const char *kl = cli_k_label(k, kb, sizeof kb);
            fprintf(o,
                    "<h3>k = %s</h3>\n<div class=\"wide\"><table class=\"compare\" "
                    "data-k=\"%.17g\"><tr><th "
                    "rowspan=\"2\">HPGA, g</th><th rowspan=\"2\">runs</th><th colspan=\"2\">mean "
                    "peak, in</th>",
                    kl, k);
            for (int i = 0; i < nt; i++)
                fprintf(o, "<th colspan=\"2\">P &gt; %g in</th>", thr[i]);
            fprintf(o, "</tr>\n<tr>");
            for (int i = 0; i <= nt; i++)
                fprintf(o, "<th>exp</th><th>model</th>");
            fprintf(o, "</tr>");
            k_at = k;
            h_at = NAN;
        }
        if (h != h_at) {
            fprintf(o, "%s<tr><td>%g</td><td>%d</td><td>%.3f</td><td>%.3f</td>",
                    isnan(h_at) ? "\n" : "</tr>\n", h, sqlite3_column_int(s, 2),
                    sqlite3_column_double(s, 3), sqlite3_column_double(s, 4));
            h_at = h;
        }
        fprintf(o, "<td>%.3f</td><td>%.3f</td>", sqlite3_column_double(s, 6),
                sqlite3_column_double(s, 7));
        cells++;
    }
    if (!isnan(k_at))
        fprintf(o, "</tr></table></div>\n");
    sqlite3_finalize(s);
    return cells;
}

int report_write(struct sl_store *st, long long cid, const char *out_path, struct sl_err *e)
{
    sqlite3 *db = sl_store_db(st);
    char tmp[] = "/tmp/shakelab-report-XXXXXX";
    if (!mkdtemp(tmp))
        return sl_err_set(e, "cannot make a temporary folder");
    FILE *o = fopen(out_path, "w");
    if (!o) {
        rmdir(tmp);
        return sl_err_set(e, "%s: cannot write", out_path);
    }
    char name[256], set[256], mu_s[64], src[32], fest[2048], grid[512], ver[64], setid[32];
    q1(db, "SELECT name FROM campaign WHERE campaign_id = ?", cid, name, sizeof name);
    q1(db, "SELECT s.name FROM campaign c JOIN motion_set s USING (set_id) WHERE campaign_id = ?",
       cid, set, sizeof set);
    q1(db, "SELECT set_id FROM campaign WHERE campaign_id = ?", cid, setid, sizeof setid);
    q1(db, "SELECT mu_d_grid FROM campaign WHERE campaign_id = ?", cid, mu_s, sizeof mu_s);
    q1(db, "SELECT mu_d_source FROM campaign WHERE campaign_id = ?", cid, src, sizeof src);
    q1(db, "SELECT coalesce(friction_estimate, '') FROM campaign WHERE campaign_id = ?", cid, fest,
       sizeof fest);
    q1(db,
       "SELECT 'HPGA ' || (SELECT group_concat(printf('%g', value), ', ') FROM "
       "json_each(hpga_grid_g)) || ' g; k ' || (SELECT group_concat(printf('%.4g', value), ', ') "
       "FROM json_each(k_grid)) FROM campaign WHERE campaign_id = ?",
       cid, grid, sizeof grid);
    q1(db, "SELECT software_version FROM campaign WHERE campaign_id = ?", cid, ver, sizeof ver);
    double mu = atof(mu_s + (mu_s[0] == '['));
    fprintf(o,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>shakelab report: campaign %lld</title><style>body{font-family:sans-"
            "serif;max-width:900px;margin:2em auto;color:#111}table{border-collapse:"
            "collapse;font-size:11px}td,th{border:1px solid #bbb;padding:2px 4px;text-align:"
            "right}.wide{overflow-x:auto}figure{margin:1em "
            "0}svg{max-width:100%%;height:auto}</style></head><body>\n",
            cid);
    fprintf(o,
            "<h1>Sliding of unrestrained equipment: experiment and model</h1>\n<p>Campaign "
            "%lld (",
            cid);
    esc(o, name);
    fprintf(o, "), motion set ");
    esc(o, set);
    fprintf(o, ", mu_d %.4f from %s, grid ", mu, src);
    esc(o, grid);
    fprintf(o, "; shakelab %s.</p>\n", ver);
    if (fest[0])
        friction_table(o, db, cid);
    int rows = compare_tables(o, db, cid, mu);
    sqlite3_stmt *s;
    /* fragility curves: 1 and 2 in, each k (Figs 3.25-3.26) */
    fprintf(o, "<h2>Fragility curves</h2>\n");
    static const double kv[4] = {0.0, 0.25, 1.0 / 3.0, 0.5};
    int rc = 0;
    for (int t = 0; t < 2 && rc == 0; t++)
        for (int ik = 0; ik < 4 && rc == 0; ik++)
            rc = fragility_figure(o, st, cid, mu, kv[ik], t ? 2.0 : 1.0, tmp, e);
    /* time histories: a run per record at the strongest shaking, k = 1/3 */
    fprintf(o, "<h2>Runs: table and block acceleration, relative displacement</h2>\n");
    if (rc == 0 &&
        sqlite3_prepare_v2(db,
                           "SELECT min(run_id), record_name FROM run_result WHERE "
                           "target_hpga_g = (SELECT max(target_hpga_g) FROM run_result) AND "
                           "abs(target_k - 1.0 / 3) < 1e-6 GROUP BY record_name ORDER BY 1 LIMIT 5",
                           -1, &s, NULL) == SQLITE_OK) {
        while (rc == 0 && sqlite3_step(s) == SQLITE_ROW) {
            long long id = sqlite3_column_int64(s, 0);
            char rec[128];
            snprintf(rec, sizeof rec, "%s",
                     sqlite3_column_text(s, 1) ? (const char *)sqlite3_column_text(s, 1) : "");
            struct run_series rs;
            if (run_series_load(st, id, &rs, e) < 0) {
                rc = -1;
                break;
            }
            const double *th = NULL, *bh = NULL, *lv = NULL;
            for (size_t c = 0; c < rs.nchan; c++) {
                if (rs.ch[c].role == SL_ROLE_TABLE_H && !th)
                    th = rs.ch[c].x;
                if (rs.ch[c].role == SL_ROLE_BLOCK_H && !bh)
                    bh = rs.ch[c].x;
                if (rs.ch[c].role == SL_ROLE_LVDT && !lv)
                    lv = rs.ch[c].x;
            }
            if (th && bh && lv && rs.n > 1) {
                double *t = malloc(rs.n * 4 * sizeof *t);
                if (t) {
                    double *a = t + rs.n, *b = a + rs.n, *x = b + rs.n;
                    for (size_t i = 0; i < rs.n; i++) {
                        t[i] = i / rs.rate_hz;
                        a[i] = th[i] / SL_G;
                        b[i] = bh[i] / SL_G;
                        x[i] = (lv[i] - lv[0]) / SL_M_PER_IN;
                    }
                    char title[200], path[4200];
                    snprintf(title, sizeof title, "run %lld: %s", id, rec);
                    snprintf(path, sizeof path, "%s/run.svg", tmp);
                    if (sl_plot_history(path, title, t, a, b, x, rs.n, e) < 0 ||
                        inline_svg(o, path, title) < 0)
                        rc = -1;
                    free(t);
                }
            }
            run_series_free(&rs);
        }
        sqlite3_finalize(s);
    }
    /* the motion set's mean spectrum against its NEHRP target (Fig. 2.4) */
    if (rc == 0) {
        struct sl_motion_list ml;
        if (sl_store_motions_load(st, atoll(setid), &ml, e) == 0 && ml.count) {
            enum { NP = 40 };
            double T[NP], mean[NP] = {0}, tg[NP], psa[NP];
            for (int i = 0; i < NP; i++)
                T[i] = 0.05 * pow(2.5 / 0.05, i / (NP - 1.0));
            for (size_t m = 0; m < ml.count && rc == 0; m++) {
                if (sl_response_spectrum(ml.m[m].acc_ms2, ml.m[m].n, ml.m[m].dt_s, T, NP, 0.05, 0.0,
                                         psa, NULL, e) < 0)
                    rc = -1;
                for (int i = 0; i < NP; i++)
                    mean[i] += psa[i] / SL_G / ml.count;
            }
            char site[8] = "D", ss[32] = "3", s1[32] = "1";
            q1(db, "SELECT json_extract(params, '$.site') FROM motion_set WHERE set_id = ?",
               atoll(setid), site, sizeof site);
            q1(db, "SELECT json_extract(params, '$.ss') FROM motion_set WHERE set_id = ?",
               atoll(setid), ss, sizeof ss);
            q1(db, "SELECT json_extract(params, '$.s1') FROM motion_set WHERE set_id = ?",
               atoll(setid), s1, sizeof s1);
            struct sl_nehrp d;
            if (rc == 0 && sl_nehrp_init(&d, site[0], atof(ss), atof(s1), e) == 0) {
                for (int i = 0; i < NP; i++)
                    tg[i] = sl_nehrp_sa_g(&d, T[i]);
                char path[4200], cap[512];
                snprintf(path, sizeof path, "%s/spec.svg", tmp);
                snprintf(cap, sizeof cap,
                         "Mean 5 %%-damped spectrum of the %zu motions of '%s' (each scaled to "
                         "1 g) and the NEHRP 1997 target, class %c.",
                         ml.count, set, d.site);
                fprintf(o, "<h2>The motions</h2>\n");
                if (sl_plot_spectrum(path, "mean response spectrum", T, mean, tg, NP, e) < 0 ||
                    inline_svg(o, path, cap) < 0)
                    rc = -1;
            }
            sl_motion_list_free(&ml);
        }
    }
    fprintf(o, "</body></html>\n");
    if (fclose(o) != 0 && rc == 0)
        rc = sl_err_set(e, "%s: write failed", out_path);
    rmdir(tmp);
    if (rc == 0 && rows == 0)
        rc = sl_err_set(e, "campaign %lld has no cell with runs to compare", cid);
    return rc;
}

int cmd_report(const struct cli *c, int argc, char **argv)
{
    static const struct option opts[] = {{"campaign", 1, 0, 'c'},
                                         {"surface", 1, 0, 's'},
                                         {"out", 1, 0, 'o'},
                                         {"help", 0, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *camp = NULL, *surface = NULL, *out = NULL;
    int o;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (o) {
        case 'c':
            camp = optarg;
            break;
        case 's':
            surface = optarg;
            break;
        case 'o':
            out = optarg;
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("report", "bad option");
        }
    }
    if (optind != argc)
        return cli_usage("report", "unexpected argument '%s'", argv[optind]);
    if (!out)
        return cli_usage("report", "--out FILE.html is required");
    struct sl_store *st = cli_open_store(c, "report");
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    long long id = 0;
    int rc = CLI_OK;
    if (compare_campaign(st, camp, surface, &id, &e) < 0 || report_write(st, id, out, &e) < 0)
        rc = cli_fail("report", &e);
    else
        printf("report of campaign %lld written to %s\n", id, out);
    sl_store_close(st);
    return rc;
}
