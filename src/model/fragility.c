/* fragility.c — lognormal fragility fits (see fragility.h). */
#include "fragility.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "prng.h"
#include "units.h"

void sl_stripes_free(struct sl_stripes *s)
{
    free(s->hpga_g);
    free(s->n);
    free(s->n_exceed);
    *s = (struct sl_stripes){0};
}

static double Phi(double t)
{
    return 0.5 * erfc(-t / sqrt(2.0));
}

static double phi(double t)
{
    return exp(-0.5 * t * t) / sqrt(2.0 * SL_PI);
}

/* the log of the binomial coefficients, sum ln C(n_j, z_j): -ln L's part
 * that no parameter moves, found once a fit */
static double log_binomials(const int *n, const int *z, size_t m)
{
    double c = 0;
    for (size_t j = 0; j < m; j++)
        c += lgamma(n[j] + 1.0) - lgamma(z[j] + 1.0) - lgamma(n[j] - z[j] + 1.0);
    return c;
}

/* -ln L for P = Phi(a + b u), given the log binomials c */
static double nll(const double *u, const int *n, const int *z, size_t m, double c, double a,
                  double b)
{
    double s = -c;
    for (size_t j = 0; j < m; j++) {
        double eta = a + b * u[j];
        /* log Phi and log(1 - Phi) without cancellation */
        double lp = log(fmax(Phi(eta), 1e-300)), lq = log(fmax(Phi(-eta), 1e-300));
        s -= z[j] * lp + (n[j] - z[j]) * lq;
    }
    return s;
}

int sl_fragility_fit(const double *x, const int *n, const int *z, size_t m, struct sl_fragility *f,
                     struct sl_err *err)
{
    f->status = SL_FIT_OK;
    f->theta = f->beta = f->nll = NAN;
    f->theta_lo = f->theta_hi = f->beta_lo = f->beta_hi = NAN;
    f->step_lo = f->step_hi = NAN;
    if (m == 0 || m > 4096)
        return sl_err_set(err, "fragility: 1 to 4096 intensity levels (got %zu)", m);
    double u[4096];
    int tot = 0, exc = 0;
    for (size_t j = 0; j < m; j++) {
        if (!(x[j] > 0) || n[j] < 0 || z[j] < 0 || z[j] > n[j])
            return sl_err_set(err, "fragility: level %zu: need x > 0 and 0 <= z <= n", j);
        u[j] = log(x[j]);
        tot += n[j];
        exc += z[j];
    }
    if (tot == 0)
        return sl_err_set(err, "fragility: no trials");
    double xmin = INFINITY, xmax = -INFINITY;
    for (size_t j = 0; j < m; j++)
        if (n[j]) {
            xmin = fmin(xmin, x[j]);
            xmax = fmax(xmax, x[j]);
        }
    if (exc == 0) {
        f->status = SL_FIT_NONE_EXCEED;
        f->step_lo = xmax;
        return 0;
    }
    if (exc == tot) {
        f->status = SL_FIT_ALL_EXCEED;
        f->step_hi = xmin;
        return 0;
    }
    /* separation: every level with a zero below every level with a one */
    double max0 = -INFINITY, min1 = INFINITY;
    for (size_t j = 0; j < m; j++) {
        if (z[j] < n[j])
            max0 = fmax(max0, u[j]);
        if (z[j] > 0)
            min1 = fmin(min1, u[j]);
    }
    /* (quasi-)separation: no finite maximum (Albert & Anderson 1984); the
     * likelihood keeps rising as beta -> 0 with theta in the gap, or at the
     * one level where zeros and ones meet */
    if (max0 <= min1) {
        f->status = SL_FIT_SEPARATED;
        f->theta = exp(0.5 * (max0 + min1));
        f->step_lo = exp(max0);
        f->step_hi = exp(min1);
        return 0;
    }
    /* start: theta at the mean ln x, beta 0.5 */
    double su = 0;
    for (size_t j = 0; j < m; j++)
        su += n[j] * u[j];
    double c = log_binomials(n, z, m), b = 2.0, a = -b * su / tot, L = nll(u, n, z, m, c, a, b);
    for (int it = 0; it < 200; it++) {
        /* Fisher scoring for the probit: information and score */
        double I00 = 0, I01 = 0, I11 = 0, g0 = 0, g1 = 0;
        for (size_t j = 0; j < m; j++) {
            if (!n[j])
                continue;
            double eta = a + b * u[j], P = Phi(eta), Q = Phi(-eta), d = phi(eta);
            P = fmax(P, 1e-300);
            Q = fmax(Q, 1e-300);
            double w = n[j] * d * d / (P * Q), r = (z[j] - n[j] * P) * d / (P * Q);
            I00 += w;
            I01 += w * u[j];
            I11 += w * u[j] * u[j];
            g0 += r;
            g1 += r * u[j];
        }
        double det = I00 * I11 - I01 * I01;
        if (!(det > 0))
            break;
        double da = (I11 * g0 - I01 * g1) / det, db = (I00 * g1 - I01 * g0) / det;
        double step = 1.0, Ln;
        for (;;) { /* step-halving keeps the likelihood rising */
            Ln = nll(u, n, z, m, c, a + step * da, b + step * db);
            if ((Ln <= L && b + step * db > 0) || step <= 1e-12)
                break;
            step *= 0.5;
        }
        /* no step lowers -ln L: the maximum, to what -ln L's rounding
         * tells apart (the score there is rounding, about 1e-9) */
        if (!(Ln <= L) || !(b + step * db > 0))
            break;
        a += step * da;
        b += step * db;
        double dL = L - Ln;
        L = Ln;
        /* converged: a step too small to move -ln L, or -ln L still and a
         * step near the score's rounding (1e-9 of a and b) */
        double size = fabs(da) + fabs(db), scale = 1 + fabs(a) + fabs(b);
        if (size < 1e-13 * scale || (dL < 1e-15 * (1 + L) && size < 1e-8 * scale))
            break;
    }
    if (!(b > 0) || !isfinite(a))
        return sl_err_set(err, "fragility: the fit did not converge");
    f->beta = 1.0 / b;
    f->theta = exp(-a / b);
    f->nll = L;
    return 0;
}

static int cmp_d(const void *p, const void *q)
{
    double x = *(const double *)p, y = *(const double *)q;
    return (x > y) - (x < y);
}

static double quantile(double *v, int n, double q)
{
    qsort(v, (size_t)n, sizeof *v, cmp_d);
    double pos = q * (n - 1);
    int i = (int)floor(pos);
    double fr = pos - i;
    return i + 1 < n ? v[i] + fr * (v[i + 1] - v[i]) : v[i];
}

/* B resamples of the stripes (each binomial at z/n, drawn from the stream
 * (seed, 0xF4A6) stripe by stripe, trial by trial), each refitted: the
 * finite fits' theta and beta in th and be, *got of them */
static int resample_fits(const double *x, const int *n, const int *z, size_t m, int B,
                         uint64_t seed, double *th, double *be, int *got, struct sl_err *err)
{
    int *zb = malloc((m ? m : 1) * sizeof *zb);
    if (!zb)
        return sl_err_set(err, "out of memory");
    struct sl_prng r;
    sl_prng_seed(&r, seed, 0xF4A6);
    *got = 0;
    for (int b = 0; b < B; b++) {
        for (size_t j = 0; j < m; j++) {
            double p = n[j] ? (double)z[j] / n[j] : 0;
            int c = 0;
            for (int t = 0; t < n[j]; t++)
                c += sl_prng_uniform(&r) < p;
            zb[j] = c;
        }
        struct sl_fragility fb;
        if (sl_fragility_fit(x, n, zb, m, &fb, NULL) == 0 && fb.status == SL_FIT_OK) {
            th[*got] = fb.theta;
            be[*got] = fb.beta;
            (*got)++;
        }
    }
    free(zb);
    return 0;
}

int sl_fragility_fit_band(const double *x, const int *n, const int *z, size_t m, int B,
                          uint64_t seed, struct sl_fragility *f, const double *at, size_t nat,
                          double *lo, double *hi, struct sl_err *err)
{
    for (size_t i = 0; i < nat; i++)
        lo[i] = hi[i] = NAN;
    if (sl_fragility_fit(x, n, z, m, f, err) < 0)
        return -1;
    if (f->status != SL_FIT_OK || B < 10)
        return 0;
    double *th = malloc((size_t)B * sizeof *th), *be = malloc((size_t)B * sizeof *be);
    double *p = malloc((size_t)B * sizeof *p);
    int got = 0;
    int rc = th && be && p ? resample_fits(x, n, z, m, B, seed, th, be, &got, err)
                           : sl_err_set(err, "out of memory");
    if (rc == 0 && got >= 10) {
        for (size_t i = 0; i < nat; i++) { /* each point's curve values, then its quantiles */
            for (int b = 0; b < got; b++)
                p[b] = at[i] > 0 ? Phi(log(at[i] / th[b]) / be[b]) : 0;
            lo[i] = quantile(p, got, 0.05);
            hi[i] = quantile(p, got, 0.95);
        }
        f->theta_lo = quantile(th, got, 0.05);
        f->theta_hi = quantile(th, got, 0.95);
        f->beta_lo = quantile(be, got, 0.05);
        f->beta_hi = quantile(be, got, 0.95);
    }
    free(th);
    free(be);
    free(p);
    return rc;
}

int sl_fragility_fit_boot(const double *x, const int *n, const int *z, size_t m, int B,
                          uint64_t seed, struct sl_fragility *f, struct sl_err *err)
{
    return sl_fragility_fit_band(x, n, z, m, B, seed, f, NULL, 0, NULL, NULL, err);
}

void sl_wilson90(int z, int n, double *lo, double *hi)
{
    if (n <= 0) {
        *lo = 0;
        *hi = 1;
        return;
    }
    double zc = 1.6448536269514722, p = (double)z / n, d = 1 + zc * zc / n;
    double c = (p + zc * zc / (2.0 * n)) / d;
    double h = zc * sqrt(p * (1 - p) / n + zc * zc / (4.0 * n * n)) / d;
    *lo = fmax(0, c - h);
    *hi = fmin(1, c + h);
}

int sl_fragility_lr_test(const double *xa, const int *na, const int *za, size_t ma,
                         const double *xb, const int *nb, const int *zb, size_t mb,
                         struct sl_fragility_lr *t, struct sl_err *err)
{
    t->lr = t->p = NAN;
    size_t m = ma + mb;
    double *x = malloc((m ? m : 1) * sizeof *x);
    int *n = malloc((m ? m : 1) * sizeof *n), *z = malloc((m ? m : 1) * sizeof *z);
    int rc = x && n && z ? 0 : sl_err_set(err, "out of memory");
    for (size_t i = 0; rc == 0 && i < m; i++) {
        x[i] = i < ma ? xa[i] : xb[i - ma];
        n[i] = i < ma ? na[i] : nb[i - ma];
        z[i] = i < ma ? za[i] : zb[i - ma];
    }
    if (rc == 0)
        rc = sl_fragility_fit(xa, na, za, ma, &t->a, err);
    if (rc == 0)
        rc = sl_fragility_fit(xb, nb, zb, mb, &t->b, err);
    if (rc == 0)
        rc = sl_fragility_fit(x, n, z, m, &t->pooled, err);
    if (rc == 0 && t->a.status == SL_FIT_OK && t->b.status == SL_FIT_OK &&
        t->pooled.status == SL_FIT_OK) {
        double lr = 2.0 * (t->pooled.nll - t->a.nll - t->b.nll);
        t->lr = lr > 0.0 ? lr : 0.0; /* the pooled fit cannot be better: rounding */
        t->p = exp(-0.5 * t->lr);
    }
    free(x);
    free(n);
    free(z);
    return rc;
}
