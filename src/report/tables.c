/* tables.c — the terminal and CSV tables (see tables.h). */
#include "tables.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "model/paper.h"
#include "model/units.h"
#include "report/text.h"

const char *sl_report_k_label(double k, char *buf, size_t len)
{
    static const struct {
        double v;
        const char *s;
    } frac[] = {{0.0, "0"}, {0.25, "1/4"}, {1.0 / 3.0, "1/3"}, {0.5, "1/2"}};
    for (size_t i = 0; i < sizeof frac / sizeof frac[0]; i++)
        if (fabs(k - frac[i].v) < SL_GRID_EPS)
            return frac[i].s;
    snprintf(buf, len, "%.6f", k);
    return buf;
}

/* the distinct values of a column, in the order met (malloc'd) */
static double *distinct(const struct sl_cell_model *c, size_t n, size_t off, size_t *m)
{
    double *v = malloc((n ? n : 1) * sizeof *v);
    *m = 0;
    for (size_t i = 0; v && i < n; i++) {
        double x = *(const double *)((const char *)&c[i] + off);
        size_t j = 0;
        while (j < *m && v[j] != x)
            j++;
        if (j == *m)
            v[(*m)++] = x;
    }
    return v;
}

static const struct sl_cell_model *cell_at(const struct sl_cell_model *c, size_t n, double mu,
                                           double h, double k, double t)
{
    for (size_t i = 0; i < n; i++)
        if (c[i].mu_d == mu && c[i].hpga_g == h && c[i].k == k && c[i].threshold_in == t)
            return &c[i];
    return NULL;
}

static void num(FILE *out, const char *fmt, int width, double v);

int sl_report_model_cells(FILE *out, const struct sl_cell_model *c, size_t n, int csv)
{
    if (csv) {
        fprintf(out, "hpga_g,k,mu_d,n_motions,mean_peak_disp_in,mean_acc_at_peak_g,threshold_in,"
                     "p_exceed,se_mean_peak_disp_in,se_p,p05_peak_disp_in,p95_peak_disp_in\n");
        for (size_t i = 0; i < n; i++) {
            fprintf(out, "%g,%.6f,%g,%d,%.6f,%.6f,%g,%.6f,", c[i].hpga_g, c[i].k, c[i].mu_d, c[i].n,
                    c[i].mean_peak_disp_in, c[i].mean_acc_at_peak_g, c[i].threshold_in,
                    c[i].p_exceed);
            num(out, "%.6f", 0, c[i].se_mean_peak_disp_in);
            fprintf(out, ",%.6f,", c[i].se_p);
            num(out, "%.6f", 0, c[i].p05_peak_disp_in);
            fputc(',', out);
            num(out, "%.6f", 0, c[i].p95_peak_disp_in);
            fputc('\n', out);
        }
        return 0;
    }
    size_t nmu, nh, nk, nt;
    double *mus = distinct(c, n, offsetof(struct sl_cell_model, mu_d), &nmu);
    double *hs = distinct(c, n, offsetof(struct sl_cell_model, hpga_g), &nh);
    double *ks = distinct(c, n, offsetof(struct sl_cell_model, k), &nk);
    double *ts = distinct(c, n, offsetof(struct sl_cell_model, threshold_in), &nt);
    int rc = mus && hs && ks && ts ? 0 : -1;
    char kb[32];
    for (size_t u = 0; rc == 0 && u < nmu; u++) {
        for (int q = 0; q < 2; q++) {
            fprintf(out, "\nmu_d = %g: %s\n%-6s", mus[u],
                    q ? "mean acceleration at the peak, g"
                      : "mean peak displacement, in (rows k, columns HPGA g)",
                    "k");
            for (size_t h = 0; h < nh; h++)
                fprintf(out, " %9g", hs[h]);
            fputc('\n', out);
            for (size_t k = 0; k < nk; k++) {
                fprintf(out, "%-6s", sl_report_k_label(ks[k], kb, sizeof kb));
                for (size_t h = 0; h < nh; h++) {
                    const struct sl_cell_model *x = cell_at(c, n, mus[u], hs[h], ks[k], ts[0]);
                    if (x)
                        fprintf(out, " %9.6f", q ? x->mean_acc_at_peak_g : x->mean_peak_disp_in);
                }
                fputc('\n', out);
            }
        }
        for (size_t k = 0; k < nk; k++) {
            fprintf(out, "\nmu_d = %g, k = %s: P(peak > threshold)\n%-6s", mus[u],
                    sl_report_k_label(ks[k], kb, sizeof kb), "HPGA");
            for (size_t t = 0; t < nt; t++)
                fprintf(out, " %6g in", ts[t]);
            fputc('\n', out);
            for (size_t h = 0; h < nh; h++) {
                fprintf(out, "%-6g", hs[h]);
                for (size_t t = 0; t < nt; t++) {
                    const struct sl_cell_model *x = cell_at(c, n, mus[u], hs[h], ks[k], ts[t]);
                    if (x)
                        fprintf(out, " %9.6f", x->p_exceed);
                }
                fputc('\n', out);
            }
        }
    }
    free(mus);
    free(hs);
    free(ks);
    free(ts);
    return rc;
}

/* a number, or an empty field (CSV) / a dash (text) for NAN */
static void num(FILE *out, const char *fmt, int width, double v)
{
    if (isnan(v))
        fprintf(out, "%*s", width, width ? "-" : "");
    else if (width)
        fprintf(out, fmt, width, v);
    else
        fprintf(out, fmt, v);
}

static void compare_csv(FILE *out, int64_t campaign_id, double mu_d,
                        const struct sl_cell_compare *c, size_t n)
{
    fprintf(out, "hpga_g,k,n_runs,exp_mean_peak_disp_in,model_mean_peak_disp_in,threshold_in,"
                 "exp_p,model_p,n_excluded,excluded,exp_mean_acc_at_peak_g,"
                 "model_mean_acc_at_peak_g,n_motions,campaign_id,mu_d,se_mean_peak_disp_in,se_p,"
                 "model_p05_peak_disp_in,model_p95_peak_disp_in\n");
    for (size_t i = 0; i < n; i++) {
        const struct sl_cell_compare *x = &c[i];
        fprintf(out, "%g,%.6f,%d,", x->hpga_g, x->k, x->n_runs);
        num(out, "%.6f", 0, x->exp_mean_peak_disp_in);
        fputc(',', out);
        num(out, "%.6f", 0, x->model_mean_peak_disp_in);
        fprintf(out, ",%g,", x->threshold_in);
        num(out, "%.6f", 0, x->exp_p);
        fputc(',', out);
        num(out, "%.6f", 0, x->model_p);
        fprintf(out, ",%d,", x->n_excluded);
        sl_csv_text(out, x->excluded);
        fputc(',', out);
        num(out, "%.6f", 0, x->exp_mean_acc_at_peak_g);
        fputc(',', out);
        num(out, "%.6f", 0, x->model_mean_acc_at_peak_g);
        fputc(',', out);
        if (x->has_model)
            fprintf(out, "%d", x->model_n);
        fprintf(out, ",%lld,%.6g,", (long long)campaign_id, mu_d);
        num(out, "%.6f", 0, x->model_se_mean_peak_disp_in);
        fputc(',', out);
        num(out, "%.6f", 0, x->model_se_p);
        fputc(',', out);
        num(out, "%.6f", 0, x->model_p05_peak_disp_in);
        fputc(',', out);
        num(out, "%.6f", 0, x->model_p95_peak_disp_in);
        fputc('\n', out);
    }
}

/* the rows of one k: [i, j) */
static size_t k_end(const struct sl_cell_compare *c, size_t n, size_t i)
{
    size_t j = i;
    while (j < n && c[j].k == c[i].k)
        j++;
    return j;
}

/* the cells of one HPGA at one k: [i, j), a threshold each */
static size_t h_end(const struct sl_cell_compare *c, size_t n, size_t i)
{
    size_t j = i;
    while (j < n && c[j].k == c[i].k && c[j].hpga_g == c[i].hpga_g)
        j++;
    return j;
}

/* a table per k in two parts that fit 100 columns: the runs and the means,
 * then P beyond each threshold (exp/model); wide: one row per HPGA */
static void compare_text(FILE *out, const struct sl_cell_compare *c, size_t n, int wide)
{
    char kb[32];
    for (size_t i = 0; i < n;) {
        size_t j = k_end(c, n, i), nt = h_end(c, n, i) - i;
        fprintf(out, "\nk = %s\n", sl_report_k_label(c[i].k, kb, sizeof kb));
        fprintf(out, "%-7s %4s %4s  %-32s  %-19s%s\n", "", "", "",
                "    peak, in: means, model band", "mean acc at peak, g",
                wide ? "" : "  not counted");
        fprintf(out, "%-7s %4s %4s  %9s %9s %12s  %9s %9s", "HPGA, g", "runs", "not", "exp",
                "model", "5-95 %", "exp", "model");
        if (wide)
            for (size_t t = i; t < i + nt; t++) {
                char th[32];
                snprintf(th, sizeof th, "P > %g in", c[t].threshold_in);
                fprintf(out, "  %-17s", th);
            }
        fputc('\n', out);
        for (size_t h = i; h < j; h = h_end(c, n, h)) {
            const struct sl_cell_compare *x = &c[h];
            fprintf(out, "%-7g %4d %4d  ", x->hpga_g, x->n_runs, x->n_excluded);
            num(out, "%*.4f", 9, x->exp_mean_peak_disp_in);
            fputc(' ', out);
            num(out, "%*.4f", 9, x->model_mean_peak_disp_in);
            char band[32] = "-";
            if (!isnan(x->model_p05_peak_disp_in) && !isnan(x->model_p95_peak_disp_in))
                snprintf(band, sizeof band, "%.2f-%.2f", x->model_p05_peak_disp_in,
                         x->model_p95_peak_disp_in);
            fprintf(out, " %12s  ", band);
            num(out, "%*.3f", 9, x->exp_mean_acc_at_peak_g);
            fputc(' ', out);
            num(out, "%*.3f", 9, x->model_mean_acc_at_peak_g);
            if (wide) {
                for (size_t t = h; t < h_end(c, n, h); t++) {
                    fputs("  ", out);
                    num(out, "%*.3f", 7, c[t].exp_p);
                    fputs(" / ", out);
                    num(out, "%-*.3f", 7, c[t].model_p);
                }
                if (*x->excluded)
                    fprintf(out, "  %s", x->excluded);
            } else if (*x->excluded) {
                fprintf(out, "  %.25s", x->excluded);
            }
            fputc('\n', out);
        }
        if (!wide) {
            fprintf(out, "\n%-7s P(peak > threshold), exp/model\n%-7s", "", "HPGA, g");
            for (size_t t = i; t < i + nt; t++) {
                char th[32];
                snprintf(th, sizeof th, "%g in", c[t].threshold_in);
                fprintf(out, " %10s", th);
            }
            fputc('\n', out);
            for (size_t h = i; h < j; h = h_end(c, n, h)) {
                fprintf(out, "%-7g", c[h].hpga_g);
                for (size_t t = h; t < h_end(c, n, h); t++) {
                    char e[16] = "-", m[16] = "-", cell[40];
                    if (!isnan(c[t].exp_p))
                        snprintf(e, sizeof e, "%.2f", c[t].exp_p);
                    if (!isnan(c[t].model_p))
                        snprintf(m, sizeof m, "%.2f", c[t].model_p);
                    snprintf(cell, sizeof cell, "%s/%s", e, m);
                    fprintf(out, " %10s", cell);
                }
                fputc('\n', out);
            }
        }
        i = j;
    }
}

void sl_report_compare(FILE *out, int64_t campaign_id, double mu_d, const struct sl_cell_compare *c,
                       size_t n, int csv, int wide)
{
    if (csv) {
        compare_csv(out, campaign_id, mu_d, c, n);
        return;
    }
    fprintf(out, "campaign %lld, mu_d = %g: experiment (exp) beside model\n",
            (long long)campaign_id, mu_d);
    size_t nomodel = 0;
    for (size_t i = 0; i < n; i++)
        nomodel +=
            !c[i].has_model && (i == 0 || c[i].hpga_g != c[i - 1].hpga_g || c[i].k != c[i - 1].k);
    compare_text(out, c, n, wide);
    if (nomodel)
        fprintf(out, "\n%zu cell%s of runs %s not on the campaign's grid (model '-')\n", nomodel,
                nomodel == 1 ? "" : "s", nomodel == 1 ? "is" : "are");
}

const char *sl_report_fit_words(const struct sl_fragility *f, char *buf, size_t len)
{
    switch (f->status) {
    case SL_FIT_OK:
        snprintf(buf, len, "theta %.3f g, beta %.3f", f->theta, f->beta);
        break;
    case SL_FIT_NONE_EXCEED:
        snprintf(buf, len, "none beyond the threshold: theta above %g g", f->step_lo);
        break;
    case SL_FIT_ALL_EXCEED:
        snprintf(buf, len, "all beyond the threshold: theta below %g g", f->step_hi);
        break;
    case SL_FIT_SEPARATED:
        if (f->step_lo < f->step_hi)
            snprintf(buf, len, "a step between %g and %g g (beta -> 0)", f->step_lo, f->step_hi);
        else
            snprintf(buf, len, "a step at %g g (beta -> 0)", f->step_lo);
        break;
    }
    return buf;
}

static void print_fit(FILE *out, int csv, const char *src, double k, double t,
                      const struct sl_fragility *f, double p_shared)
{
    static const char *const st[] = {"ok", "no_exceedance", "all_exceed", "separated"};
    if (csv) {
        int shared = !strcmp(src, "shared");
        fprintf(out, "%s,%.6f,%g,%s", src, k, t,
                shared && isnan(p_shared) ? "untested" : st[f->status]);
        const double v[] = {f->theta,   f->beta,    f->theta_lo, f->theta_hi,
                            f->beta_lo, f->beta_hi, f->nll,      p_shared};
        for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
            fputc(',', out);
            num(out, "%.6g", 0, v[i]); /* empty where the fit has no value */
        }
        fputc('\n', out);
        return;
    }
    if (!strcmp(src, "shared")) {
        if (isnan(p_shared))
            fprintf(out, "  %-10s not tested: a fit has no finite maximum\n", src);
        else
            fprintf(out, "  %-10s theta %6.3f g, beta %6.3f; one curve for both: p = %.3g\n", src,
                    f->theta, f->beta, p_shared);
        return;
    }
    if (f->status == SL_FIT_OK)
        fprintf(out, "  %-10s theta %6.3f g [%6.3f, %6.3f]  beta %6.3f [%6.3f, %6.3f]\n", src,
                f->theta, f->theta_lo, f->theta_hi, f->beta, f->beta_lo, f->beta_hi);
    else {
        char w[128];
        fprintf(out, "  %-10s %s\n", src, sl_report_fit_words(f, w, sizeof w));
    }
}

void sl_report_fits(FILE *out, int64_t campaign_id, double mu_d, const struct sl_report_fit *f,
                    size_t n, int csv)
{
    char kb[32];
    if (csv)
        fprintf(out, "source,k,threshold_in,status,theta_g,beta,theta_lo_g,theta_hi_g,beta_lo,"
                     "beta_hi,nll,p_shared\n");
    else
        fprintf(out, "campaign %lld, mu_d = %g: lognormal fragility fits (Baker 2015)\n",
                (long long)campaign_id, mu_d);
    for (size_t i = 0; i < n; i++) {
        if (!csv)
            fprintf(out, "\nk = %s, threshold %g in\n", sl_report_k_label(f[i].k, kb, sizeof kb),
                    f[i].threshold_in);
        if (f[i].have_experiment)
            print_fit(out, csv, "experiment", f[i].k, f[i].threshold_in, &f[i].experiment, NAN);
        if (f[i].have_model)
            print_fit(out, csv, "model", f[i].k, f[i].threshold_in, &f[i].model, NAN);
        if (f[i].have_experiment && f[i].have_model)
            print_fit(out, csv, "shared", f[i].k, f[i].threshold_in, &f[i].shared.pooled,
                      f[i].shared.p);
    }
}

void sl_report_spectrum(FILE *out, char *const *names, size_t nm, const double *periods_s,
                        size_t np, const double *psa, const double *sd, const double *psa_sd,
                        const double *target_g, int csv)
{
    int many = nm > 1;
    if (csv)
        fprintf(out, "%speriod_s,psa_g,psv_m_s,sd_m%s%s\n", many ? "motion," : "",
                psa_sd ? ",psa_sd_g" : "", target_g ? ",target_psa_g" : "");
    else
        fprintf(out, "%s%10s %10s %10s %12s%s%s\n", many ? "motion               " : "", "period_s",
                "psa_g", "psv_m_s", "sd_m", psa_sd ? "   psa_sd_g" : "",
                target_g ? " target_psa_g" : "");
    for (size_t i = 0; i < nm; i++)
        for (size_t k = 0; k < np; k++) {
            double T = periods_s[k], w = 2.0 * SL_PI / T, a = psa[i * np + k] / SL_G;
            double d = sd[i * np + k], v = w * d;
            if (csv) {
                if (many) {
                    sl_csv_text(out, names[i]);
                    fputc(',', out);
                }
                fprintf(out, "%.6g,%.6g,%.6g,%.6g", T, a, v, d);
                if (psa_sd)
                    fprintf(out, ",%.6g", psa_sd[k] / SL_G);
                if (target_g)
                    fprintf(out, ",%.6g", target_g[k]);
                fputc('\n', out);
            } else {
                char nb[24];
                if (many)
                    fprintf(out, "%-20s ", sl_text_shown(names[i], nb, sizeof nb));
                fprintf(out, "%10.4g %10.4f %10.4f %12.6f", T, a, v, d);
                if (psa_sd)
                    fprintf(out, " %10.4f", psa_sd[k] / SL_G);
                if (target_g)
                    fprintf(out, " %12.4f", target_g[k]);
                fputc('\n', out);
            }
        }
}

void sl_report_per_run(FILE *out, const struct sl_run_vs_model *r, size_t n,
                       const struct sl_cell_ratio *c, size_t nc, int csv)
{
    char kb[32];
    if (csv) {
        fprintf(out, "level,run_id,record_name,target_hpga_g,target_k,hpga_g,k,n_runs,"
                     "peak_disp_in,mu_d_identified,mu_d_friction,model_peak_disp_in_friction,"
                     "model_peak_disp_in_identified,ratio_friction,ratio_identified,"
                     "sd_ratio_friction,sd_ratio_identified,model_acc_at_peak_g_friction,"
                     "acc_at_peak_g,vertical\n");
        for (size_t i = 0; i < n; i++) {
            const struct sl_run_vs_model *x = &r[i];
            fprintf(out, "run,%lld,", x->run_id);
            sl_csv_text(out, x->record_name);
            fprintf(out, ",%g,%.6f,", x->target_hpga_g, x->target_k);
            const double v[] = {x->hpga_g,
                                x->k,
                                NAN,
                                x->peak_disp_in,
                                x->mu_d_identified,
                                x->mu_d_friction,
                                x->model_peak_disp_in[0],
                                x->model_peak_disp_in[1],
                                x->ratio[0],
                                x->ratio[1],
                                NAN,
                                NAN,
                                x->model_acc_at_peak_g[0],
                                x->acc_at_peak_g};
            for (size_t q = 0; q < sizeof v / sizeof *v; q++) {
                num(out, "%.6f", 0, v[q]);
                fputc(',', out);
            }
            fprintf(out, "%s\n", x->vertical);
        }
        for (size_t j = 0; j < nc; j++) {
            const struct sl_cell_ratio *x = &c[j];
            fprintf(out, "cell,,,%g,%.6f,,,%d,", x->hpga_g, x->k, x->n_runs);
            const double v[] = {x->exp_mean_peak_disp_in,
                                NAN,
                                NAN,
                                x->model_mean_peak_disp_in[0],
                                x->model_mean_peak_disp_in[1],
                                x->mean_ratio[0],
                                x->mean_ratio[1],
                                x->sd_ratio[0],
                                x->sd_ratio[1],
                                NAN,
                                NAN};
            for (size_t q = 0; q < sizeof v / sizeof *v; q++) {
                num(out, "%.6f", 0, v[q]);
                fputc(',', out);
            }
            fputc('\n', out);
        }
        return;
    }
    fprintf(out, "runs against the model at their own achieved input (the table's channels as "
                 "recorded),\nat the friction-test mu_d and at each run's identified mu_d; "
                 "ratio = measured / model\n\n");
    fprintf(out, "%-5s %-14s %6s %-5s %8s %9s %8s %7s %9s %8s\n", "run", "record", "hpga_g", "k",
            "meas_in", "model_fr", "ratio_fr", "mu_d_id", "model_id", "ratio_id");
    for (size_t i = 0; i < n; i++) {
        const struct sl_run_vs_model *x = &r[i];
        char name[64];
        fprintf(out, "%-5lld %-14.14s %6g %-5s %8.3f ", x->run_id,
                sl_text_shown(x->record_name, name, sizeof name), x->target_hpga_g,
                sl_report_k_label(x->target_k, kb, sizeof kb), x->peak_disp_in);
        num(out, "%*.3f", 9, x->model_peak_disp_in[0]);
        fputc(' ', out);
        num(out, "%*.3f", 8, x->ratio[0]);
        fputc(' ', out);
        num(out, "%*.4f", 7, x->mu_d_identified);
        fputc(' ', out);
        num(out, "%*.3f", 9, x->model_peak_disp_in[1]);
        fputc(' ', out);
        num(out, "%*.3f", 8, x->ratio[1]);
        fputc('\n', out);
    }
    fprintf(out, "\nper cell: the runs' mean peak and the model's over the same runs, and the "
                 "mean ratio\n(sd: its scatter over the runs with a ratio, the model sliding "
                 ">= 0.01 in)\n\n");
    fprintf(out, "%6s %-5s %3s %8s %9s %15s %9s %15s\n", "hpga_g", "k", "n", "meas_in", "model_fr",
            "ratio_fr (sd)", "model_id", "ratio_id (sd)");
    for (size_t j = 0; j < nc; j++) {
        const struct sl_cell_ratio *x = &c[j];
        fprintf(out, "%6g %-5s %3d %8.3f ", x->hpga_g, sl_report_k_label(x->k, kb, sizeof kb),
                x->n_runs, x->exp_mean_peak_disp_in);
        for (int m = 0; m < 2; m++) {
            num(out, "%*.3f", 9, x->model_mean_peak_disp_in[m]);
            char b[40] = "-";
            if (!isnan(x->mean_ratio[m]))
                snprintf(b, sizeof b, isnan(x->sd_ratio[m]) ? "%.3f" : "%.3f (%.3f)",
                         x->mean_ratio[m], x->sd_ratio[m]);
            fprintf(out, " %15s%s", b, m ? "\n" : " ");
        }
    }
}

void sl_report_explain(FILE *out, int64_t campaign_id, double mu_d, const struct sl_cell_explain *c,
                       size_t n, int csv)
{
    char kb[32];
    if (csv) {
        fprintf(out, "hpga_g,k,n_runs,exp_mean_peak_disp_in,model_campaign_mean_peak_disp_in,"
                     "model_input_friction_mean_peak_disp_in,"
                     "model_input_identified_mean_peak_disp_in,n_runs_own_mu_d,share_input,"
                     "share_friction,share_left,campaign_id,mu_d\n");
        for (size_t i = 0; i < n; i++) {
            const struct sl_cell_explain *x = &c[i];
            fprintf(out, "%g,%.6f,%d,", x->hpga_g, x->k, x->n_runs);
            const double v[] = {x->exp_mean_peak_disp_in, x->model_campaign_in,
                                x->model_input_friction_in, x->model_input_identified_in};
            for (int q = 0; q < 4; q++) {
                num(out, "%.6f", 0, v[q]);
                fputc(',', out);
            }
            fprintf(out, "%d,", x->n_own_mu_d);
            const double s[] = {x->share_input, x->share_friction, x->share_left};
            for (int q = 0; q < 3; q++) {
                num(out, "%.4f", 0, s[q]);
                fputc(',', out);
            }
            fprintf(out, "%lld,%.6g\n", (long long)campaign_id, mu_d);
        }
        return;
    }
    fprintf(out,
            "campaign %lld, mu_d = %.6g: why experiment and model differ (mean peak, in)\n"
            "  campaign: the model at the cell's campaign motions; input: at the runs' own\n"
            "  achieved inputs, friction-test mu_d; own mu_d: at each run's identified mu_d\n"
            "  (runs without one at the friction-test mu_d; own: how many have one). The\n"
            "  shares of exp - campaign that each step takes away, and what is left.\n\n",
            (long long)campaign_id, mu_d);
    fprintf(out, "%6s %-5s %4s %8s %9s %8s %8s %4s  %7s %8s %7s\n", "hpga_g", "k", "runs", "exp",
            "campaign", "input", "own mu_d", "own", "input", "friction", "left");
    for (size_t i = 0; i < n; i++) {
        const struct sl_cell_explain *x = &c[i];
        fprintf(out, "%6g %-5s %4d ", x->hpga_g, sl_report_k_label(x->k, kb, sizeof kb), x->n_runs);
        num(out, "%*.3f", 8, x->exp_mean_peak_disp_in);
        fputc(' ', out);
        num(out, "%*.3f", 9, x->model_campaign_in);
        fputc(' ', out);
        num(out, "%*.3f", 8, x->model_input_friction_in);
        fputc(' ', out);
        num(out, "%*.3f", 8, x->model_input_identified_in);
        fprintf(out, " %4d  ", x->n_own_mu_d);
        num(out, "%*.2f", 7, x->share_input);
        fputc(' ', out);
        num(out, "%*.2f", 8, x->share_friction);
        fputc(' ', out);
        num(out, "%*.2f", 7, x->share_left);
        fputc('\n', out);
    }
}
