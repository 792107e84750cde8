/* spectrum.c — Nigam-Jennings recurrence and response spectra (see spectrum.h). */
#include "spectrum.h"

#include <math.h>

#include "err.h"
#include "units.h"

/* Exact one-step map for period T (s), damping zeta (0 <= zeta < 1), step h. */
struct sl_nj {
    double a11, a12, a21, a22; /* state transition */
    double b11, b12, b21, b22; /* input at step start and end */
};

static void nj_init(struct sl_nj *m, double period_s, double zeta, double h)
{
    double w = 2.0 * SL_PI / period_s;
    double dw = zeta * w, w2 = w * w;
    double wd = w * sqrt(1.0 - zeta * zeta);
    double e = exp(-dw * h), s = sin(wd * h), c = cos(wd * h);
    /* homogeneous part */
    m->a11 = e * (dw * s / wd + c);
    m->a12 = e * s / wd;
    m->a21 = -e * w2 * s / wd;
    m->a22 = e * (c - dw * s / wd);
    /* particular part for ag linear from g0 to g1 over h (Nigam & Jennings 1969) */
    double k1 = (2.0 * zeta * zeta - 1.0) / w2, k2 = zeta / w, k3 = 2.0 * k2 / w2, k4 = 1.0 / w2;
    double p8 = (wd * c - dw * s) * e, p9 = -(wd * s + dw * c) * e;
    double p10 = p8 / wd, p12 = e * s / wd, p13 = e * c;
    double p14 = p10 * k1, p15 = p12 * k1, p16 = k3 * p13, p17 = p9 * k3;
    m->b11 = (-p15 - p16 + k3) / h - p12 * k2 - k4 * p13;
    m->b12 = (p15 + p16 - k3) / h + k4;
    m->b21 = (-p14 - p17 - k4) / h - p10 * k2 - p9 * k4;
    m->b22 = (p14 + p17 + k4) / h;
}

static int check_args(size_t n, double dt, double period_s, double zeta, struct sl_err *err)
{
    if (n < 2)
        return sl_err_set(err, "a record needs at least 2 samples (got %zu)", n);
    if (!(dt > 0.0) || !isfinite(dt))
        return sl_err_set(err, "dt must be > 0 (got %g)", dt);
    if (!(period_s > 0.0) || !isfinite(period_s))
        return sl_err_set(err, "period must be > 0 (got %g)", period_s);
    if (!(zeta >= 0.0 && zeta < 1.0))
        return sl_err_set(err, "damping must be in [0, 1) (got %g)", zeta);
    return 0;
}

int sl_sdof_response(const double *acc, size_t n, double dt, double period_s, double zeta,
                     double *u, struct sl_err *err)
{
    if (check_args(n, dt, period_s, zeta, err) < 0)
        return -1;
    struct sl_nj m;
    nj_init(&m, period_s, zeta, dt);
    double x = 0.0, v = 0.0;
    u[0] = 0.0;
    for (size_t i = 1; i < n; i++) {
        double g0 = acc[i - 1], g1 = acc[i];
        double xn = m.a11 * x + m.a12 * v - m.b11 * g0 - m.b12 * g1;
        v = m.a21 * x + m.a22 * v - m.b21 * g0 - m.b22 * g1;
        x = xn;
        u[i] = x;
    }
    return 0;
}

#define LANES 16

/* max |u| for up to LANES oscillators driven by the same record, each with
 * nsub sub-steps per sample, then tail_steps samples of free vibration. The
 * lanes share the input, so the inner loop runs across them, in fours the
 * compiler turns into vector operations (16 lanes: a spectrum's periods of
 * equal sub-steps at once; the unused lanes of a four copy lane 0). A lane
 * whose own tail is shorter runs on harmlessly: damped free-vibration peaks
 * only decrease. */
static void peak_response(const double *acc, size_t n, const struct sl_nj *m, int lanes, int nsub,
                          size_t tail_steps, double *peak)
{
    double a11[LANES], a12[LANES], a21[LANES], a22[LANES];
    double b11[LANES], b12[LANES], b21[LANES], b22[LANES];
    double x[LANES] = {0}, v[LANES] = {0}, pk[LANES] = {0};
    for (int l = 0; l < LANES; l++) {
        const struct sl_nj *q = &m[l < lanes ? l : 0];
        a11[l] = q->a11, a12[l] = q->a12, a21[l] = q->a21, a22[l] = q->a22;
        b11[l] = q->b11, b12[l] = q->b12, b21[l] = q->b21, b22[l] = q->b22;
    }
    double inv = 1.0 / nsub;
    int nl = (lanes + 3) / 4 * 4; /* the lanes run, in fours */
    for (size_t i = 1; i < n + tail_steps; i++) {
        double ga = i - 1 < n ? acc[i - 1] : 0.0;
        double gb = i < n ? acc[i] : 0.0;
        double slope = (gb - ga) * inv;
        for (int j = 0; j < nsub; j++) {
            double g0 = ga + slope * j, g1 = ga + slope * (j + 1);
            for (int l = 0; l < nl; l++) {
                double xn = a11[l] * x[l] + a12[l] * v[l] - b11[l] * g0 - b12[l] * g1;
                v[l] = a21[l] * x[l] + a22[l] * v[l] - b21[l] * g0 - b22[l] * g1;
                x[l] = xn;
                double ax = fabs(xn);
                pk[l] = ax > pk[l] ? ax : pk[l];
            }
        }
    }
    for (int l = 0; l < lanes; l++)
        peak[l] = pk[l];
}

static int substeps(double dt, double T, double h_over_t)
{
    int nsub = (int)ceil(dt / (h_over_t * T) - 1e-9); /* h / T <= h_over_t */
    return nsub < 1 ? 1 : nsub;
}

int sl_response_spectrum(const double *acc, size_t n, double dt, const double *periods, size_t np,
                         double zeta, double tail_periods, double *psa, double *sd,
                         struct sl_err *err)
{
    return sl_response_spectrum_h(acc, n, dt, periods, np, zeta, tail_periods, 0.1, psa, sd, err);
}

int sl_response_spectrum_h(const double *acc, size_t n, double dt, const double *periods, size_t np,
                           double zeta, double tail_periods, double h_over_t, double *psa,
                           double *sd, struct sl_err *err)
{
    if (!(h_over_t > 0.0 && h_over_t <= 1.0))
        return sl_err_set(err, "spectrum: the sub-step ratio h/T must be in (0, 1] (got %g)",
                          h_over_t);
    for (size_t k = 0; k < np; k++)
        if (check_args(n, dt, periods[k], zeta, err) < 0)
            return -1;
    /* consecutive periods with the same sub-step count go through together */
    for (size_t k = 0; k < np;) {
        int nsub = substeps(dt, periods[k], h_over_t), lanes = 0;
        struct sl_nj m[LANES];
        size_t tail = 0;
        while (k + lanes < np && lanes < LANES &&
               substeps(dt, periods[k + lanes], h_over_t) == nsub) {
            double T = periods[k + lanes];
            nj_init(&m[lanes], T, zeta, dt / nsub);
            size_t tl = tail_periods > 0.0 ? (size_t)ceil(tail_periods * T / dt) : 0;
            tail = tl > tail ? tl : tail;
            lanes++;
        }
        double peak[LANES];
        peak_response(acc, n, m, lanes, nsub, tail, peak);
        for (int l = 0; l < lanes; l++) {
            double w = 2.0 * SL_PI / periods[k + l];
            psa[k + l] = w * w * peak[l];
            if (sd)
                sd[k + l] = peak[l];
        }
        k += lanes;
    }
    return 0;
}
