/* html.c — the report's page (see html.h). */
#include "html.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model/err.h"
#include "report/plot.h"
#include "report/tables.h"

static void esc(FILE *o, const char *s)
{
    for (; s && *s; s++)
        if (*s == '<')
            fputs("&lt;", o);
        else if (*s == '>')
            fputs("&gt;", o);
        else if (*s == '&')
            fputs("&amp;", o);
        else if (*s == '"')
            fputs("&quot;", o);
        else
            fputc(*s, o);
}

/* an SVG's text with every id it defines and every reference to one
 * (id="X", url(#X), href="#X") given the figure's prefix fN-, so that the
 * page's inlined figures share no id: PLplot names its clip paths
 * text-clipping0... in every file, and a page that repeats them sends every
 * figure's labels to the first figure's clip */
static void svg_ids(FILE *o, const char *svg, int n)
{
    static const char *const refs[] = {"id=\"", "url(#", "href=\"#"};
    for (const char *p = svg; *p;) {
        size_t hit = 0;
        for (size_t r = 0; r < sizeof refs / sizeof *refs && !hit; r++)
            if (!strncmp(p, refs[r], strlen(refs[r])))
                hit = strlen(refs[r]);
        if (hit) {
            fwrite(p, 1, hit, o);
            fprintf(o, "f%d-", n);
            p += hit;
        } else {
            fputc(*p++, o);
        }
    }
}

/* the SVG file inline, from its <svg ...> on, as figure n */
static int inline_svg(FILE *o, const char *path, const char *caption, int n)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = len >= 0 ? malloc((size_t)len + 1) : NULL;
    size_t got = b ? fread(b, 1, (size_t)len, f) : 0;
    fclose(f);
    unlink(path);
    if (!b)
        return -1;
    b[got] = 0;
    char *svg = strstr(b, "<svg");
    fputs("<figure>", o);
    svg_ids(o, svg ? svg : "", n);
    fprintf(o, "<figcaption>");
    esc(o, caption);
    fprintf(o, "</figcaption></figure>\n");
    free(b);
    return svg ? 0 : -1;
}

static void header(FILE *o, const struct sl_report_campaign *c)
{
    fprintf(o,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>shakelab report: campaign %lld</title><style>body{font-family:sans-"
            "serif;max-width:900px;margin:2em auto;color:#111}table{border-collapse:"
            "collapse;font-size:11px}td,th{border:1px solid #bbb;padding:2px 4px;text-align:"
            "right}.se{color:#666;font-size:9px}.wide{overflow-x:auto}figure{margin:1em "
            "0}svg{max-width:100%%;height:auto}</style></head><body>\n",
            (long long)c->id);
    fprintf(o,
            "<h1>Sliding of unrestrained equipment: experiment and model</h1>\n<p>Campaign "
            "%lld (",
            (long long)c->id);
    esc(o, c->name);
    fprintf(o, "), motion set ");
    esc(o, c->set_name);
    fprintf(o, ", mu_d %.4f from ", c->mu_d);
    esc(o, c->mu_d_source);
    fprintf(o, ", grid HPGA ");
    for (size_t i = 0; i < c->nh; i++)
        fprintf(o, "%s%g", i ? ", " : "", c->hpga_g[i]);
    fprintf(o, " g; k ");
    for (size_t i = 0; i < c->nk; i++)
        fprintf(o, "%s%.4g", i ? ", " : "", c->k[i]);
    fprintf(o, "; shakelab ");
    esc(o, c->software_version);
    fprintf(o, ".</p>\n");
}

/* the friction estimate the campaign's mu_d came from, as a table */
static void friction_table(FILE *o, const struct sl_report_campaign *c)
{
    const struct sl_friction_estimate *f = &c->friction;
    fprintf(o, "<h2>Friction estimate</h2>\n<p>Surface ");
    esc(o, c->friction_surface);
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
    esc(o, c->scale_source);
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
                esc(o, c[i].excluded);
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

static int fragility_figure(FILE *o, int n, const struct sl_report_fragility *f, double mu,
                            const char *tmp, struct sl_err *err)
{
    const struct sl_stripes *se = &f->experiment, *sm = &f->model;
    if (!se->m && !sm->m)
        return 0;
    struct sl_plot_stripes pe = {se->hpga_g, se->n, se->n_exceed, se->m},
                           pm = {sm->hpga_g, sm->n, sm->n_exceed, sm->m};
    char kb[32], title[160], path[4200], cap[400];
    snprintf(title, sizeof title, "threshold %g in, k = %s, mu_d = %.4f", f->threshold_in,
             sl_report_k_label(f->k, kb, sizeof kb), mu);
    snprintf(path, sizeof path, "%s/frag.svg", tmp);
    if (sl_plot_fragility(path, title, se->m ? &pe : NULL, se->m ? &f->fit_experiment : NULL,
                          sm->m ? &pm : NULL, sm->m ? &f->fit_model : NULL, err) < 0)
        return -1;
    char we[128] = "no runs", wm[128] = "no predictions";
    if (se->m)
        sl_report_fit_words(&f->fit_experiment, we, sizeof we);
    if (sm->m)
        sl_report_fit_words(&f->fit_model, wm, sizeof wm);
    snprintf(cap, sizeof cap,
             "Fragility, %s. Experiment: %s; model: %s (maximum likelihood, Baker 2015).", title,
             we, wm);
    return inline_svg(o, path, cap, n) < 0 ? sl_err_set(err, "%s: no SVG drawn", path) : 0;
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
    return inline_svg(o, path, cap, n) < 0 ? sl_err_set(err, "%s: no SVG drawn", path) : 0;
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
    return inline_svg(o, path, cap, n) < 0 ? sl_err_set(err, "%s: no SVG drawn", path) : 0;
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
    for (size_t i = 0; i < p->nfragility; i++)
        if (fragility_figure(o, (int)i, &p->fragility[i], p->campaign.mu_d, tmp, err) < 0)
            return -1;
    fprintf(o, "<h2>Runs: table and block acceleration, relative displacement</h2>\n");
    for (size_t i = 0; i < p->nhistories; i++)
        if (history_figure(o, (int)(p->nfragility + i), &p->histories[i], tmp, err) < 0)
            return -1;
    /* the motion set's mean spectrum against its target (Fig. 2.4) */
    if (p->spectrum && spectrum_figure(o, (int)(p->nfragility + p->nhistories), p->spectrum,
                                       p->campaign.set_name, tmp, err) < 0)
        return -1;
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
        esc(o, pl[i].name);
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

/* a temporary file beside path, with the permissions a new file gets */
static FILE *temp_beside(const char *path, char **tmp_path)
{
    size_t len = strlen(path);
    char *t = malloc(len + 16);
    if (!t)
        return NULL;
    snprintf(t, len + 16, "%s.XXXXXX", path);
    int fd = mkstemp(t);
    if (fd < 0) {
        free(t);
        return NULL;
    }
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        unlink(t);
        free(t);
        return NULL;
    }
    *tmp_path = t;
    return f;
}

int sl_report_html_write(const char *path, const struct sl_report_page *p, struct sl_err *err)
{
    char tmp[] = "/tmp/shakelab-report-XXXXXX";
    if (!mkdtemp(tmp))
        return sl_err_set(err, "cannot make a temporary folder: %s", strerror(errno));
    char *part = NULL;
    FILE *o = temp_beside(path, &part);
    if (!o) {
        int e = errno;
        rmdir(tmp);
        return sl_err_set(err, "%s: cannot write: %s", path, strerror(e));
    }
    int rc = page(o, p, tmp, err);
    if (fclose(o) != 0 && rc == 0)
        rc = sl_err_set(err, "%s: write failed: %s", path, strerror(errno));
    rmdir(tmp);
    if (rc == 0 && rename(part, path) != 0)
        rc = sl_err_set(err, "%s: cannot write: %s", path, strerror(errno));
    if (rc < 0)
        unlink(part);
    free(part);
    return rc;
}
