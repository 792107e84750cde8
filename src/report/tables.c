/* tables.c — the terminal and CSV tables (see tables.h). */
#include "tables.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "model/paper.h"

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

int sl_report_model_cells(FILE *out, const struct sl_cell_model *c, size_t n, int csv)
{
    if (csv) {
        fprintf(out, "hpga_g,k,mu_d,n,mean_peak_disp_in,mean_acc_at_peak_g,threshold_in,"
                     "p_exceed\n");
        for (size_t i = 0; i < n; i++)
            fprintf(out, "%g,%.6f,%g,%d,%.6f,%.6f,%g,%.6f\n", c[i].hpga_g, c[i].k, c[i].mu_d,
                    c[i].n, c[i].mean_peak_disp_in, c[i].mean_acc_at_peak_g, c[i].threshold_in,
                    c[i].p_exceed);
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

void sl_report_compare(FILE *out, int64_t campaign_id, double mu_d, const struct sl_cell_compare *c,
                       size_t n, int csv)
{
    if (csv) {
        fprintf(out, "hpga_g,k,n_runs,exp_mean_peak_disp_in,model_mean_peak_disp_in,"
                     "threshold_in,exp_p,model_p\n");
        for (size_t i = 0; i < n; i++)
            fprintf(out, "%g,%.6f,%d,%.6f,%.6f,%g,%.6f,%.6f\n", c[i].hpga_g, c[i].k, c[i].n_runs,
                    c[i].exp_mean_peak_disp_in, c[i].model_mean_peak_disp_in, c[i].threshold_in,
                    c[i].exp_p, c[i].model_p);
        return;
    }
    char kb[32];
    fprintf(out, "campaign %lld, mu_d = %g: experiment (exp) beside model\n",
            (long long)campaign_id, mu_d);
    for (size_t i = 0; i < n; i++) {
        if (i == 0 || c[i].k != c[i - 1].k) {
            /* two header lines: the thresholds, then exp / model under each */
            fprintf(out, "\nk = %s\n%-6s %4s %21s", sl_report_k_label(c[i].k, kb, sizeof kb), "",
                    "", "mean peak, in");
            size_t nt = 0;
            while (i + nt < n && c[i + nt].k == c[i].k && c[i + nt].hpga_g == c[i].hpga_g)
                nt++;
            for (size_t j = i; j < i + nt; j++) {
                char th[32];
                int w = snprintf(th, sizeof th, "P > %g in", c[j].threshold_in), pad = (17 - w) / 2;
                fprintf(out, "   %*s%-*s", pad > 0 ? pad : 0, "", 17 - (pad > 0 ? pad : 0), th);
            }
            fprintf(out, "\n%-6s %4s %10s %10s", "HPGA", "runs", "exp", "model");
            for (size_t j = 0; j < nt; j++)
                fprintf(out, "   %7s / %-7s", "exp", "model");
            fputc('\n', out);
        }
        if (i == 0 || c[i].hpga_g != c[i - 1].hpga_g || c[i].k != c[i - 1].k)
            fprintf(out, "%-6g %4d %10.4f %10.4f", c[i].hpga_g, c[i].n_runs,
                    c[i].exp_mean_peak_disp_in, c[i].model_mean_peak_disp_in);
        fprintf(out, "   %7.3f / %-7.3f", c[i].exp_p, c[i].model_p);
        if (i + 1 == n || c[i + 1].hpga_g != c[i].hpga_g || c[i + 1].k != c[i].k)
            fputc('\n', out);
    }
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
        fprintf(out, "  %-10s %s\n", src,
                f->status == SL_FIT_NONE_EXCEED  ? "no run exceeds: theta above the HPGA tested"
                : f->status == SL_FIT_ALL_EXCEED ? "every run exceeds: theta below the HPGA tested"
                                                 : "a clean step between HPGA levels: beta -> 0");
}

void sl_report_fits(FILE *out, int64_t campaign_id, double mu_d, const struct sl_report_fit *f,
                    size_t n, int csv)
{
    char kb[32];
    if (csv)
        fprintf(out, "source,k,threshold_in,status,theta_g,beta,theta_lo_g,theta_hi_g,beta_lo,"
                     "beta_hi,nll\n");
    else
        fprintf(out, "campaign %lld, mu_d = %g: lognormal fragility fits (Baker 2015)\n",
                (long long)campaign_id, mu_d);
    for (size_t i = 0; i < n; i++) {
        if (!csv)
            fprintf(out, "\nk = %s, threshold %g in\n", sl_report_k_label(f[i].k, kb, sizeof kb),
                    f[i].threshold_in);
        print_fit(out, csv, "experiment", f[i].k, f[i].threshold_in, &f[i].experiment);
        if (f[i].have_model)
            print_fit(out, csv, "model", f[i].k, f[i].threshold_in, &f[i].model);
    }
}
