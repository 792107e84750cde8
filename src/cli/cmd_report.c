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
#include "lab/campaign.h"
#include "lab/runfile.h"
#include "model/paper.h"
#include "store/campaigns.h"
#include "store/motions.h"
#include "store/runs.h"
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

static int fragility_figure(FILE *o, struct sl_store *st, int64_t cid, double mu, double k,
                            double thr, const char *tmp, struct sl_err *e)
{
    /* the experiment: runs binned into cells by the cell_experiment view */
    struct sl_stripes se, sm;
    if (sl_store_stripes_experiment(st, k, thr, &se, e) < 0)
        return -1;
    if (sl_store_stripes_model(st, cid, mu, k, thr, &sm, e) < 0) {
        sl_stripes_free(&se);
        return -1;
    }
    int rc = 0;
    struct sl_fragility fe, fm;
    if (!se.m && !sm.m)
        goto out;
    if ((se.m && sl_fragility_fit_boot(se.hpga_g, se.n, se.n_exceed, se.m, 200,
                                       SL_FIT_SEED_EXPERIMENT, &fe, e) < 0) ||
        (sm.m && sl_fragility_fit_boot(sm.hpga_g, sm.n, sm.n_exceed, sm.m, 200, SL_FIT_SEED_MODEL,
                                       &fm, e) < 0)) {
        rc = -1;
        goto out;
    }
    struct sl_plot_stripes pe = {se.hpga_g, se.n, se.n_exceed, se.m},
                           pm = {sm.hpga_g, sm.n, sm.n_exceed, sm.m};
    char kb[32], title[160], path[4200], cap[400];
    snprintf(title, sizeof title, "threshold %g in, k = %s, mu_d = %.4f", thr,
             cli_k_label(k, kb, sizeof kb), mu);
    snprintf(path, sizeof path, "%s/frag.svg", tmp);
    if (sl_plot_fragility(path, title, se.m ? &pe : NULL, se.m ? &fe : NULL, sm.m ? &pm : NULL,
                          sm.m ? &fm : NULL, e) < 0) {
        rc = -1;
        goto out;
    }
    snprintf(cap, sizeof cap,
             "Fragility, %s. Experiment: theta %.3f g, beta %.3f; model: theta %.3f g, beta %.3f "
             "(maximum likelihood, Baker 2015; NaN where the data have no transition).",
             title, fe.theta, fe.beta, fm.theta, fm.beta);
    rc = inline_svg(o, path, cap) < 0 ? sl_err_set(e, "%s: no SVG drawn", path) : 0;
out:
    sl_stripes_free(&se);
    sl_stripes_free(&sm);
    return rc;
}

/* the friction estimate the campaign's mu_d came from, as a table */
static void friction_table(FILE *o, const struct sl_campaign_info *ci)
{
    const struct sl_friction_estimate *f = &ci->friction;
    fprintf(o, "<h2>Friction estimate</h2>\n<p>Surface ");
    esc(o, ci->friction_surface);
    fprintf(o, ".</p><table id=\"friction\"><tr><th>test</th><th>n</th><th>mu_s</th></tr>\n");
    static const char *const m[2] = {"pulling (F/N)", "tilting (tan theta)"};
    for (int i = 0; i < SL_FRICTION_METHODS; i++)
        if (f->n[i] > 0)
            fprintf(o, "<tr><td>%s</td><td>%d</td><td>%.4f</td></tr>\n", m[i], f->n[i],
                    f->mu_s_method[i]);
    fprintf(o,
            "<tr><td>mean of the methods</td><td></td><td>%.4f</td></tr></table>\n<p>mu_d = "
            "%.4g mu_s = %.4f (the scale from ",
            f->mu_s, f->scale, f->mu_d);
    esc(o, ci->scale_source);
    fprintf(o, ").</p>\n");
}

/* experiment beside model: a table per k, a row per HPGA, the mean peak
 * and the fraction beyond each threshold side by side; returns the cells */
static int compare_tables(FILE *o, const struct sl_cell_compare *c, size_t n)
{
    /* the thresholds, ascending */
    double *thr = malloc((n ? n : 1) * sizeof *thr);
    size_t nt = 0;
    for (size_t i = 0; thr && i < n; i++) {
        size_t j = 0;
        while (j < nt && thr[j] < c[i].threshold_in)
            j++;
        if (j < nt && thr[j] == c[i].threshold_in)
            continue;
        memmove(thr + j + 1, thr + j, (nt - j) * sizeof *thr);
        thr[j] = c[i].threshold_in;
        nt++;
    }
    fprintf(o, "<h2>Experiment beside model</h2>\n<p>Runs binned by target HPGA and k: their "
               "number, the mean peak sliding and the fraction sliding beyond each threshold, "
               "the experiment's (exp) beside the model's.</p>\n");
    double k_at = NAN, h_at = NAN;
    char kb[32];
    for (size_t i = 0; i < n; i++) {
        double h = c[i].hpga_g, k = c[i].k;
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
            for (size_t t = 0; t < nt; t++)
                fprintf(o, "<th colspan=\"2\">P &gt; %g in</th>", thr[t]);
            fprintf(o, "</tr>\n<tr>");
            for (size_t t = 0; t <= nt; t++)
                fprintf(o, "<th>exp</th><th>model</th>");
            fprintf(o, "</tr>");
            k_at = k;
            h_at = NAN;
        }
        if (h != h_at) {
            fprintf(o, "%s<tr><td>%g</td><td>%d</td><td>%.3f</td><td>%.3f</td>",
                    isnan(h_at) ? "\n" : "</tr>\n", h, c[i].n_runs, c[i].exp_mean_peak_disp_in,
                    c[i].model_mean_peak_disp_in);
            h_at = h;
        }
        fprintf(o, "<td>%.3f</td><td>%.3f</td>", c[i].exp_p, c[i].model_p);
    }
    if (!isnan(k_at))
        fprintf(o, "</tr></table></div>\n");
    free(thr);
    return (int)n;
}

/* a run's time histories per record at the strongest shaking, k = 1/3 */
static int history_figures(FILE *o, struct sl_store *st, const char *tmp, struct sl_err *e)
{
    struct sl_run_ref *runs;
    size_t nr;
    if (sl_store_runs_strongest(st, 1.0 / 3.0, 5, &runs, &nr, e) < 0)
        return -1;
    int rc = 0;
    for (size_t r = 0; r < nr && rc == 0; r++) {
        int64_t id = runs[r].run_id;
        struct sl_lab_series rs;
        if (sl_lab_series_load(st, id, &rs, e) < 0) {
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
                snprintf(title, sizeof title, "run %lld: %.128s", (long long)id,
                         runs[r].record_name);
                snprintf(path, sizeof path, "%s/run.svg", tmp);
                if (sl_plot_history(path, title, t, a, b, x, rs.n, e) < 0 ||
                    inline_svg(o, path, title) < 0)
                    rc = -1;
                free(t);
            }
        }
        sl_lab_series_free(&rs);
    }
    sl_run_refs_free(runs, nr);
    return rc;
}

/* the motion set's mean spectrum against its NEHRP target (Fig. 2.4) */
static int spectrum_figure(FILE *o, struct sl_store *st, const struct sl_campaign_info *ci,
                           const char *tmp, struct sl_err *e)
{
    struct sl_motion_list ml;
    if (sl_store_motions_load(st, ci->set_id, &ml, e) < 0 || !ml.count)
        return 0;
    enum { NP = 40 };
    double T[NP], mean[NP] = {0}, tg[NP], psa[NP];
    for (int i = 0; i < NP; i++)
        T[i] = 0.05 * pow(2.5 / 0.05, i / (NP - 1.0));
    int rc = 0;
    for (size_t m = 0; m < ml.count && rc == 0; m++) {
        if (sl_response_spectrum(ml.m[m].acc_ms2, ml.m[m].n, ml.m[m].dt_s, T, NP, 0.05, 0.0, psa,
                                 NULL, e) < 0)
            rc = -1;
        for (int i = 0; i < NP; i++)
            mean[i] += psa[i] / SL_G / ml.count;
    }
    char site;
    double ss, s1;
    struct sl_nehrp d;
    int target = rc == 0 ? sl_store_set_target(st, ci->set_id, &site, &ss, &s1, e) : 0;
    if (target < 0)
        rc = -1;
    if (target == 1 && sl_nehrp_init(&d, site, ss, s1, e) == 0) {
        for (int i = 0; i < NP; i++)
            tg[i] = sl_nehrp_sa_g(&d, T[i]);
        char path[4200], cap[512];
        snprintf(path, sizeof path, "%s/spec.svg", tmp);
        snprintf(cap, sizeof cap,
                 "Mean 5 %%-damped spectrum of the %zu motions of '%.200s' (each scaled to "
                 "1 g) and the NEHRP 1997 target, class %c.",
                 ml.count, ci->set_name, d.site);
        fprintf(o, "<h2>The motions</h2>\n");
        if (sl_plot_spectrum(path, "mean response spectrum", T, mean, tg, NP, e) < 0 ||
            inline_svg(o, path, cap) < 0)
            rc = -1;
    }
    sl_motion_list_free(&ml);
    return rc;
}

static void campaign_header(FILE *o, const struct sl_campaign_info *ci, double mu)
{
    fprintf(o,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>shakelab report: campaign %lld</title><style>body{font-family:sans-"
            "serif;max-width:900px;margin:2em auto;color:#111}table{border-collapse:"
            "collapse;font-size:11px}td,th{border:1px solid #bbb;padding:2px 4px;text-align:"
            "right}.wide{overflow-x:auto}figure{margin:1em "
            "0}svg{max-width:100%%;height:auto}</style></head><body>\n",
            (long long)ci->campaign_id);
    fprintf(o,
            "<h1>Sliding of unrestrained equipment: experiment and model</h1>\n<p>Campaign "
            "%lld (",
            (long long)ci->campaign_id);
    esc(o, ci->name);
    fprintf(o, "), motion set ");
    esc(o, ci->set_name);
    fprintf(o, ", mu_d %.4f from %s, grid HPGA ", mu, ci->mu_d_source);
    for (size_t i = 0; i < ci->nh; i++)
        fprintf(o, "%s%g", i ? ", " : "", ci->hpga_g[i]);
    fprintf(o, " g; k ");
    for (size_t i = 0; i < ci->nk; i++)
        fprintf(o, "%s%.4g", i ? ", " : "", ci->k[i]);
    fprintf(o, "; shakelab ");
    esc(o, ci->software_version);
    fprintf(o, ".</p>\n");
}

int report_write(struct sl_store *st, int64_t cid, const char *out_path, struct sl_err *e)
{
    struct sl_campaign_info ci;
    int found = sl_store_campaign_get(st, cid, &ci, e);
    if (found <= 0)
        return found < 0 ? -1
                         : sl_err_set(e, "%s: no campaign %lld", sl_store_path(st), (long long)cid);
    double mu = ci.nmu ? ci.mu_d[0] : NAN;
    struct sl_cell_compare *cells;
    size_t ncells;
    if (sl_store_cells_compare(st, cid, mu, &cells, &ncells, e) < 0) {
        sl_campaign_info_free(&ci);
        return -1;
    }
    char tmp[] = "/tmp/shakelab-report-XXXXXX";
    FILE *o = NULL;
    int rc = 0;
    if (!mkdtemp(tmp)) {
        rc = sl_err_set(e, "cannot make a temporary folder");
        goto out;
    }
    if (!(o = fopen(out_path, "w"))) {
        rmdir(tmp);
        rc = sl_err_set(e, "%s: cannot write", out_path);
        goto out;
    }
    campaign_header(o, &ci, mu);
    if (ci.has_friction)
        friction_table(o, &ci);
    int rows = compare_tables(o, cells, ncells);
    /* fragility curves: 1 and 2 in, each k (Figs 3.25-3.26) */
    fprintf(o, "<h2>Fragility curves</h2>\n");
    for (int t = 0; t < 2 && rc == 0; t++)
        for (size_t ik = 0; ik < sl_paper_nk && rc == 0; ik++)
            rc = fragility_figure(o, st, cid, mu, sl_paper_k[ik], t ? 2.0 : 1.0, tmp, e);
    fprintf(o, "<h2>Runs: table and block acceleration, relative displacement</h2>\n");
    if (rc == 0)
        rc = history_figures(o, st, tmp, e);
    if (rc == 0)
        rc = spectrum_figure(o, st, &ci, tmp, e);
    fprintf(o, "</body></html>\n");
    if (fclose(o) != 0 && rc == 0)
        rc = sl_err_set(e, "%s: write failed", out_path);
    rmdir(tmp);
    if (rc == 0 && rows == 0)
        rc = sl_err_set(e, "campaign %lld has no cell with runs to compare", (long long)cid);
out:
    free(cells);
    sl_campaign_info_free(&ci);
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
    int64_t id = 0;
    int rc = CLI_OK;
    if (sl_lab_campaign(st, camp, surface, &id, &e) < 0 || report_write(st, id, out, &e) < 0)
        rc = cli_fail("report", &e);
    else
        printf("report of campaign %lld written to %s\n", (long long)id, out);
    sl_store_close(st);
    return rc;
}
