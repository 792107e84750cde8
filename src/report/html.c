/* html.c — the report's page (see html.h). */
#include "html.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "report/page.h"
#include "report/plot.h"
#include "report/tables.h"

static void header(FILE *o, const struct sl_report_campaign *c)
{
    fprintf(o,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>shakelab report: campaign %lld</title><style>body{font-family:sans-"
            "serif;max-width:1200px;margin:2em auto;color:#111}table{border-collapse:"
            "collapse;font-size:11px}td,th{border:1px solid #bbb;padding:2px 4px;text-align:"
            "right}.se{color:#666;font-size:9px}.wide{overflow-x:auto}figure{margin:1em "
            "0}svg{max-width:100%%;height:auto}</style></head><body>\n",
            (long long)c->id);
    fprintf(o,
            "<h1>Sliding of unrestrained equipment: experiment and model</h1>\n<p>Campaign "
            "%lld (",
            (long long)c->id);
    sl_page_esc(o, c->name);
    fprintf(o, "), motion set ");
    sl_page_esc(o, c->set_name);
    fprintf(o, ", mu_d %.4f from ", c->mu_d);
    sl_page_esc(o, c->mu_d_source);
    fprintf(o, ", grid HPGA ");
    for (size_t i = 0; i < c->nh; i++)
        fprintf(o, "%s%g", i ? ", " : "", c->hpga_g[i]);
    fprintf(o, " g; k ");
    for (size_t i = 0; i < c->nk; i++)
        fprintf(o, "%s%.4g", i ? ", " : "", c->k[i]);
    fprintf(o, "; shakelab ");
    sl_page_esc(o, c->software_version);
    fprintf(o, ".</p>\n");
}

/* the friction estimate the campaign's mu_d came from, as a table */
static void friction_table(FILE *o, const struct sl_report_campaign *c)
{
    const struct sl_friction_estimate *f = &c->friction;
    fprintf(o, "<h2>Friction estimate</h2>\n<p>Surface ");
    sl_page_esc(o, c->friction_surface);
    fprintf(o, ".</p><table id=\"friction\"><tr><th>test</th><th>n</th><th>mu_s</th></tr>\n");
    static const char *const m[SL_FRICTION_METHODS] = {"pulling (F/N)", "tilting (tan theta)"};
    for (int i = 0; i < SL_FRICTION_METHODS; i++)
        if (f->n[i] > 0)
            fprintf(o, "<tr><td>%s</td><td>%d</td><td>%.4f</td></tr>\n", m[i], f->n[i],
                    f->mu_s_method[i]);
    fprintf(o,
            "<tr><td>mean of the methods</td><td></td><td>%.4f</td></tr></table>\n<p>mu_d = "
            "%.4g mu_s = %.4f (the scale from ",
            f->mu_s, f->scale, f->mu_d);
    sl_page_esc(o, c->scale_source);
    fprintf(o, ").</p>\n");
}

/* a table cell: a number, or a dash where there is none */
static void cell(FILE *o, double v)
{
    if (isnan(v))
        fputs("<td>&ndash;</td>", o);
    else
        fprintf(o, "<td>%.3f</td>", v);
}

/* a model's value and its Monte-Carlo standard error beside it, smaller */
static void cell_se(FILE *o, double v, double se)
{
    if (isnan(v) || isnan(se)) {
        cell(o, v);
        return;
    }
    fprintf(o, "<td>%.3f<span class=\"se\"> &plusmn; %.3f</span></td>", v, se);
}

/* experiment beside model: a table per k, a row per HPGA, the mean peak
 * and the fraction beyond each threshold side by side */
static int compare_tables(FILE *o, const struct sl_cell_compare *c, size_t n)
{
    /* the thresholds, ascending */
    double *thr = malloc((n ? n : 1) * sizeof *thr);
    if (!thr)
        return -1;
    size_t nt = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = 0;
        while (j < nt && thr[j] < c[i].threshold_in)
            j++;
        if (j < nt && thr[j] == c[i].threshold_in)
            continue;
        memmove(thr + j + 1, thr + j, (nt - j) * sizeof *thr);
        thr[j] = c[i].threshold_in;
        nt++;
    }
    fprintf(o, "<h2>Experiment beside model</h2>\n<p>Runs binned by target HPGA and k: the "
               "number that count and why the others do not (shakelab runs), the mean peak sliding "
               "and the fraction sliding beyond each threshold, "
               "the experiment's (exp) beside the model's, with the model's Monte-Carlo "
               "standard error (&plusmn;: of the mean over its motions, and binomial for "
               "each fraction) and its band: the 5 to 95 %% range of its motions' peaks (with "
               "mu_d a distribution, over the motions and their mu_d draws).</p>\n");
    double k_at = NAN, h_at = NAN;
    char kb[32];
    for (size_t i = 0; i < n; i++) {
        double h = c[i].hpga_g, k = c[i].k;
        if (k != k_at) {
            if (!isnan(k_at))
                fprintf(o, "</tr></table></div>\n");
            fprintf(o,
                    "<h3>k = %s</h3>\n<div class=\"wide\"><table class=\"compare\" "
                    "data-k=\"%.17g\"><tr><th "
                    "rowspan=\"2\">HPGA, g</th><th rowspan=\"2\">runs</th><th "
                    "rowspan=\"2\">not counted</th><th colspan=\"3\">peak, in</th>",
                    sl_report_k_label(k, kb, sizeof kb), k);
            for (size_t t = 0; t < nt; t++)
                fprintf(o, "<th colspan=\"2\">P &gt; %g in</th>", thr[t]);
            fprintf(o, "</tr>\n<tr>");
            fprintf(o, "<th>exp, mean</th><th>model, mean</th><th>model, 5-95 %%</th>");
            for (size_t t = 0; t < nt; t++)
                fprintf(o, "<th>exp</th><th>model</th>");
            fprintf(o, "</tr>");
            k_at = k;
            h_at = NAN;
        }
        if (h != h_at) {
            fprintf(o, "%s<tr><td>%g</td><td>%d</td><td>", isnan(h_at) ? "\n" : "</tr>\n", h,
                    c[i].n_runs);
            if (c[i].n_excluded) {
                fprintf(o, "%d: ", c[i].n_excluded);
                sl_page_esc(o, c[i].excluded);
            }
            fputs("</td>", o);
            cell(o, c[i].exp_mean_peak_disp_in);
            cell_se(o, c[i].model_mean_peak_disp_in, c[i].model_se_mean_peak_disp_in);
            if (isnan(c[i].model_p05_peak_disp_in) || isnan(c[i].model_p95_peak_disp_in))
                fputs("<td>-</td>", o);
            else
                fprintf(o, "<td class=\"band\">%.3f&ndash;%.3f</td>", c[i].model_p05_peak_disp_in,
                        c[i].model_p95_peak_disp_in);
            h_at = h;
        }
        cell(o, c[i].exp_p);
        cell_se(o, c[i].model_p, c[i].model_se_p);
    }
    if (!isnan(k_at))
        fprintf(o, "</tr></table></div>\n");
    free(thr);
    return 0;
}

/* the panels f[0..n) at one threshold, a panel per k, as one figure */
static int fragility_figure(FILE *o, int fig, const struct sl_report_fragility *f, size_t n,
                            double mu, const char *tmp, struct sl_err *err)
{
    enum { MAX = 8 };
    struct sl_plot_stripes pe[MAX], pm[MAX];
    struct sl_plot_fragility_panel p[MAX];
    char lab[MAX][48], kb[32], title[160], path[4200], cap[1600], we[128], wm[128];
    size_t np = 0, w = 0;
    w +=
        (size_t)snprintf(cap, sizeof cap, "Fragility beyond %g in, a panel per k", f->threshold_in);
    for (size_t i = 0; i < n && np < MAX; i++) {
        const struct sl_stripes *se = &f[i].experiment, *sm = &f[i].model;
        if (!se->m && !sm->m)
            continue;
        pe[np] = (struct sl_plot_stripes){se->hpga_g, se->n, se->n_exceed, se->m};
        pm[np] = (struct sl_plot_stripes){sm->hpga_g, sm->n, sm->n_exceed, sm->m};
        snprintf(lab[np], sizeof lab[np], "k = %s", sl_report_k_label(f[i].k, kb, sizeof kb));
        p[np] = (struct sl_plot_fragility_panel){
            lab[np],
            se->m ? &pe[np] : NULL,
            sm->m ? &pm[np] : NULL,
            se->m ? &f[i].fit_experiment : NULL,
            sm->m ? &f[i].fit_model : NULL,
            f[i].band_x,
            f[i].band_lo,
            f[i].band_hi,
            f[i].nband,
        };
        snprintf(we, sizeof we, "no runs");
        snprintf(wm, sizeof wm, "no predictions");
        if (se->m)
            sl_report_fit_words(&f[i].fit_experiment, we, sizeof we);
        if (sm->m)
            sl_report_fit_words(&f[i].fit_model, wm, sizeof wm);
        if (w < sizeof cap)
            w += (size_t)snprintf(cap + w, sizeof cap - w, "; %s: experiment %s, model %s", lab[np],
                                  we, wm);
        np++;
    }
    if (!np)
        return 0;
    if (w < sizeof cap)
        snprintf(cap + w, sizeof cap - w,
                 " (maximum likelihood, Baker 2015). Shaded: the model fit's 90 %% band, a "
                 "bootstrap over the campaign's motions (with their mu_d draws where mu_d is a "
                 "distribution).");
    snprintf(title, sizeof title, "sliding beyond %g in, mu_d = %.4f", f->threshold_in, mu);
    snprintf(path, sizeof path, "%s/frag.svg", tmp);
    if (sl_plot_fragility(path, title, p, np, err) < 0)
        return -1;
    return sl_page_svg(o, path, cap, fig) < 0 ? sl_err_set(err, "%s: no SVG drawn", path) : 0;
}

static int history_figure(FILE *o, int n, const struct sl_report_history *h, const char *tmp,
                          struct sl_err *err)
{
    char title[256], path[4200], cap[512];
    int w = snprintf(title, sizeof title, "run %lld: %.127s", (long long)h->run_id, h->record_name);
    if (!isnan(h->hpga_g) && w > 0 && (size_t)w < sizeof title)
        snprintf(title + w, sizeof title - (size_t)w, ", HPGA %.2f g, k %.2f", h->hpga_g, h->k);
    snprintf(path, sizeof path, "%s/run.svg", tmp);
    const struct sl_plot_history ph = {title,      h->t_s, h->table_g, h->block_g,
                                       h->disp_in, h->n,   h->mu_d,    h->mu_d_what};
    if (sl_plot_history(path, &ph, err) < 0)
        return -1;
    snprintf(cap, sizeof cap,
             "%s. The table's and the block's horizontal acceleration and the LVDT's relative "
             "displacement on one time axis%s; the dot marks the peak.",
             title, isnan(h->mu_d) ? "" : ", the friction level dashed");
    return sl_page_svg(o, path, cap, n) < 0 ? sl_err_set(err, "%s: no SVG drawn", path) : 0;
}

static int spectrum_figure(FILE *o, int n, const struct sl_report_spectrum *s, const char *set,
                           const char *tmp, struct sl_err *err)
{
    char path[4200], cap[512];
    snprintf(path, sizeof path, "%s/spec.svg", tmp);
    snprintf(cap, sizeof cap,
             "Mean 5 %%-damped spectrum of the %zu motions of '%.255s' (each scaled to "
             "1 g) and the NEHRP 1997 target, class %c.",
             s->motions, set, s->site);
    fprintf(o, "<h2>The motions</h2>\n");
    if (sl_plot_spectrum(path, "mean response spectrum", s->period_s, s->mean_g, s->target_g, s->n,
                         err) < 0)
        return -1;
    return sl_page_svg(o, path, cap, n) < 0 ? sl_err_set(err, "%s: no SVG drawn", path) : 0;
}

static void plan_tables(FILE *o, const struct sl_report_plan *pl, size_t n);

/* why experiment and model differ: compare --explain's table */
static void explain_table(FILE *o, const struct sl_cell_explain *x, size_t n)
{
    if (!n)
        return;
    fprintf(o, "<h2>Why experiment and model differ</h2>\n<p>Per cell, the mean peak sliding "
               "(in) of the experiment, of the model at the campaign's motions, of the model "
               "driven by the runs' own recorded table motion at the friction-test mu_d, and "
               "at each run's identified mu_d (a run whose block barely slid, without one, at "
               "the friction-test mu_d; own: how many have one); then the share of the "
               "difference between experiment and campaign that each step takes away, and "
               "what is left.</p>\n<div class=\"wide\"><table class=\"explain\"><tr>"
               "<th>HPGA, g</th><th>k</th><th>runs</th><th>experiment</th><th>campaign</th>"
               "<th>input</th><th>own mu_d</th><th>own</th><th>share: input</th>"
               "<th>friction</th><th>left</th></tr>\n");
    char kb[32];
    for (size_t i = 0; i < n; i++) {
        fprintf(o, "<tr data-k=\"%.17g\"><td>%g</td><td>%s</td><td>%d</td>", x[i].k, x[i].hpga_g,
                sl_report_k_label(x[i].k, kb, sizeof kb), x[i].n_runs);
        cell(o, x[i].exp_mean_peak_disp_in);
        cell(o, x[i].model_campaign_in);
        cell(o, x[i].model_input_friction_in);
        cell(o, x[i].model_input_identified_in);
        fprintf(o, "<td>%d</td>", x[i].n_own_mu_d);
        cell(o, x[i].share_input);
        cell(o, x[i].share_friction);
        cell(o, x[i].share_left);
        fputs("</tr>\n", o);
    }
    fputs("</table></div>\n", o);
}

/* every run with its flags, each linked to its quick look */
static void runs_table(FILE *o, const struct sl_report_run *r, size_t n)
{
    if (!n)
        return;
    fprintf(o, "<h2>Every run</h2>\n<p>Each run of the comparison's surface with its targets, "
               "what was achieved, whether it counts (and why not) and its flags; the run's "
               "number opens its quick look, written beside its file when it was recorded "
               "(or by <code>shakelab runs show RUN --html FILE</code>).</p>\n<div "
               "class=\"wide\"><table class=\"runs\"><tr><th>run</th><th>record</th>"
               "<th>status</th><th>target HPGA, g</th><th>target k</th><th>HPGA, g</th>"
               "<th>k</th><th>peak, in</th><th>counts</th><th>flags</th></tr>\n");
    char kb[32];
    for (size_t i = 0; i < n; i++) {
        fprintf(o, "<tr data-run=\"%lld\"><td>", (long long)r[i].run_id);
        if (r[i].quicklook_href) {
            fputs("<a href=\"", o);
            sl_page_esc(o, r[i].quicklook_href);
            fprintf(o, "\">%lld</a>", (long long)r[i].run_id);
        } else {
            fprintf(o, "%lld", (long long)r[i].run_id);
        }
        fputs("</td><td style=\"text-align:left\">", o);
        sl_page_esc(o, r[i].record_name);
        fputs("</td><td>", o);
        sl_page_esc(o, r[i].status);
        fputs("</td>", o);
        cell(o, r[i].target_hpga_g);
        if (isnan(r[i].target_k))
            fputs("<td>&ndash;</td>", o);
        else
            fprintf(o, "<td>%s</td>", sl_report_k_label(r[i].target_k, kb, sizeof kb));
        cell(o, r[i].hpga_g);
        cell(o, r[i].k);
        cell(o, r[i].peak_disp_in);
        fputs("<td>", o);
        sl_page_esc(o, *r[i].why_not ? r[i].why_not : "yes");
        fputs("</td><td style=\"text-align:left\">", o);
        sl_page_esc(o, r[i].flags);
        fputs("</td></tr>\n", o);
    }
    fputs("</table></div>\n", o);
}

static int page(FILE *o, const struct sl_report_page *p, const char *tmp, struct sl_err *err)
{
    header(o, &p->campaign);
    if (p->campaign.has_friction)
        friction_table(o, &p->campaign);
    if (compare_tables(o, p->cells, p->ncells) < 0)
        return sl_err_set(err, "out of memory");
    explain_table(o, p->explain, p->nexplain);
    plan_tables(o, p->plans, p->nplans);
    /* fragility curves (Figs 3.25-3.26) */
    fprintf(o, "<h2>Fragility curves</h2>\n");
    int fig = 0;
    for (size_t i = 0, j; i < p->nfragility; i = j) { /* a figure per threshold */
        for (j = i + 1;
             j < p->nfragility && p->fragility[j].threshold_in == p->fragility[i].threshold_in; j++)
            ;
        if (fragility_figure(o, fig++, &p->fragility[i], j - i, p->campaign.mu_d, tmp, err) < 0)
            return -1;
    }
    fprintf(o, "<h2>Runs: table and block acceleration, relative displacement</h2>\n");
    for (size_t i = 0; i < p->nhistories; i++)
        if (history_figure(o, fig++, &p->histories[i], tmp, err) < 0)
            return -1;
    /* the motion set's mean spectrum against its target (Fig. 2.4) */
    if (p->spectrum && spectrum_figure(o, fig, p->spectrum, p->campaign.set_name, tmp, err) < 0)
        return -1;
    runs_table(o, p->runs, p->nruns);
    fprintf(o, "</body></html>\n");
    return 0;
}

/* each run plan's progress: a row per HPGA/k cell */
static void plan_tables(FILE *o, const struct sl_report_plan *pl, size_t n)
{
    if (!n)
        return;
    fprintf(o, "<h2>Plan progress</h2>\n<p>Planned runs per cell; accepted: a planned run's "
               "latest attempt that counts; to repeat: attempted, none accepted.</p>\n");
    for (size_t i = 0; i < n; i++) {
        size_t tot[5] = {0};
        fprintf(o, "<h3>Plan ");
        sl_page_esc(o, pl[i].name);
        fprintf(o, "</h3>\n<table class=\"plan\"><tr><th>HPGA (g)</th><th>k</th><th>planned</th>"
                   "<th>recorded</th><th>accepted</th><th>flagged</th><th>to repeat</th></tr>\n");
        for (size_t c = 0; c < pl[i].ncells; c++) {
            const struct sl_report_plan_cell *x = &pl[i].cells[c];
            char kb[32];
            fprintf(o,
                    "<tr><td>%g</td><td>%s</td><td>%zu</td><td>%zu</td><td>%zu</td><td>%zu</td>"
                    "<td>%zu</td></tr>\n",
                    x->hpga_g, sl_report_k_label(x->k, kb, sizeof kb), x->planned, x->recorded,
                    x->accepted, x->flagged, x->to_repeat);
            const size_t v[5] = {x->planned, x->recorded, x->accepted, x->flagged, x->to_repeat};
            for (int j = 0; j < 5; j++)
                tot[j] += v[j];
        }
        fprintf(o,
                "<tr><th>all</th><th></th><th>%zu</th><th>%zu</th><th>%zu</th><th>%zu</th>"
                "<th>%zu</th></tr></table>\n",
                tot[0], tot[1], tot[2], tot[3], tot[4]);
    }
}

static int page_body(FILE *o, const void *ctx, const char *tmp, struct sl_err *err)
{
    return page(o, ctx, tmp, err);
}

int sl_report_html_write(const char *path, const struct sl_report_page *p, struct sl_err *err)
{
    return sl_page_write(path, page_body, p, err);
}
