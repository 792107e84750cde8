/* baseline.c — see baseline.h. */
#include "model/baseline.h"

#include <math.h>

#include "model/err.h"
#include "model/simqke.h"
#include "model/units.h"

void sl_integrate(const double *acc, size_t n, double dt, double *vel, double *disp)
{
    double v = 0.0, d = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (i > 0) {
            d += v * dt + (2.0 * acc[i - 1] + acc[i]) * dt * dt / 6.0;
            v += 0.5 * (acc[i - 1] + acc[i]) * dt;
        }
        if (vel)
            vel[i] = v;
        if (disp)
            disp[i] = d;
    }
}

/* the end velocity and displacement of an acceleration, as sl_integrate
 * gives them, without the histories */
static void ends(const double *acc, size_t n, double dt, double *v_end, double *d_end)
{
    double v = 0.0, d = 0.0;
    for (size_t i = 1; i < n; i++) {
        d += v * dt + (2.0 * acc[i - 1] + acc[i]) * dt * dt / 6.0;
        v += 0.5 * (acc[i - 1] + acc[i]) * dt;
    }
    *v_end = v;
    *d_end = d;
}

static size_t taper_samples(size_t n, double dt, double taper_s)
{
    double m = floor(taper_s / dt + 0.5);
    return m > (double)(n / 10) ? n / 10 : (size_t)m;
}

void sl_taper_cosine(double *acc, size_t n, double dt, double taper_s)
{
    size_t m = taper_samples(n, dt, taper_s);
    for (size_t i = 0; i < m; i++) { /* 0 at the end sample, 1 just inside the taper */
        double w = 0.5 * (1.0 - cos(SL_PI * (double)i / (double)m));
        acc[i] *= w;
        acc[n - 1 - i] *= w;
    }
}

/* the end terms' ends, as ends() gives them: sin(j pi t / T), j = 1, 2 */
static void basis_ends(size_t n, double dt, int j, double *v_end, double *d_end)
{
    double T = (double)(n - 1) * dt, v = 0.0, d = 0.0;
    double prev = 0.0;
    for (size_t i = 1; i < n; i++) {
        double cur = i == n - 1 ? 0.0 : sin(j * SL_PI * (double)i * dt / T);
        d += v * dt + (2.0 * prev + cur) * dt * dt / 6.0;
        v += 0.5 * (prev + cur) * dt;
        prev = cur;
    }
    *v_end = v;
    *d_end = d;
}

int sl_baseline_correct(double *acc, size_t n, double dt, double taper_s,
                        struct sl_baseline_report *rep, struct sl_err *err)
{
    if (n < 16 || !(dt > 0) || !isfinite(dt))
        return sl_err_set(err, "baseline: %zu samples at dt %g s (need 16 or more, dt > 0)", n, dt);
    if (!(taper_s >= 0) || !isfinite(taper_s))
        return sl_err_set(err, "baseline: taper %g s (must be >= 0)", taper_s);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(acc[i]))
            return sl_err_set(err, "baseline: sample %zu is not finite", i);
    struct sl_baseline_report r = {.taper_s = (double)taper_samples(n, dt, taper_s) * dt};
    ends(acc, n, dt, &r.v_end_before_ms, &r.d_end_before_m);
    sl_simqke_baseline(acc, n, dt);
    sl_taper_cosine(acc, n, dt, taper_s); /* after it: the quadratic moves the ends */
    if (sl_baseline_ends(acc, n, dt, &r.alpha_ms2, &r.beta_ms2, err) < 0)
        return -1;
    ends(acc, n, dt, &r.v_end_after_ms, &r.d_end_after_m);
    if (rep)
        *rep = r;
    return 0;
}

int sl_baseline_ends(double *acc, size_t n, double dt, double *alpha_ms2, double *beta_ms2,
                     struct sl_err *err)
{
    if (n < 16 || !(dt > 0))
        return sl_err_set(err, "baseline: %zu samples (need 16 or more)", n);
    double v_end, d_end, v1, d1, v2, d2;
    ends(acc, n, dt, &v_end, &d_end);
    basis_ends(n, dt, 1, &v1, &d1);
    basis_ends(n, dt, 2, &v2, &d2);
    double det = v1 * d2 - v2 * d1;
    if (!(fabs(det) > 0))
        return sl_err_set(err, "baseline: the end terms are singular at %zu samples", n);
    double a = (v_end * d2 - v2 * d_end) / det, b = (v1 * d_end - v_end * d1) / det;
    double T = (double)(n - 1) * dt;
    for (size_t i = 1; i + 1 < n; i++) {
        double t = (double)i * dt;
        acc[i] -= a * sin(SL_PI * t / T) + b * sin(2.0 * SL_PI * t / T);
    }
    *alpha_ms2 = a;
    *beta_ms2 = b;
    return 0;
}
