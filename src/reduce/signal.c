/* signal.c — zero-phase Butterworth low-pass and resampling (see signal.h). */
#include "signal.h"

#include <math.h>
#include <soxr.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "model/units.h"

struct biquad {
    double b0, b1, b2, a1, a2;
};

/* section k of an order-n Butterworth: Q = 1 / (2 sin((2k + 1) pi / (2n))) */
static void design(struct biquad *s, int order, double rate, double fc)
{
    double K = tan(SL_PI * fc / rate); /* pre-warped */
    for (int k = 0; k < order / 2; k++) {
        double q = 1.0 / (2.0 * sin((2 * k + 1) * SL_PI / (2.0 * order)));
        double norm = 1.0 / (1.0 + K / q + K * K);
        s[k].b0 = K * K * norm;
        s[k].b1 = 2.0 * s[k].b0;
        s[k].b2 = s[k].b0;
        s[k].a1 = 2.0 * (K * K - 1.0) * norm;
        s[k].a2 = (1.0 - K / q + K * K) * norm;
    }
}

/* one pass over y (length m), each section starting from the steady state of
 * its first input */
static void pass(const struct biquad *s, int nsec, double *y, size_t m)
{
    for (int k = 0; k < nsec; k++) {
        const struct biquad *q = &s[k];
        double x0 = y[0];
        /* transposed direct form II, initial state for a constant input x0 */
        double z1 = x0 * (1.0 - q->b0), z2 = x0 * (q->b2 - q->a2);
        for (size_t i = 0; i < m; i++) {
            double in = y[i], out = q->b0 * in + z1;
            z1 = q->b1 * in - q->a1 * out + z2;
            z2 = q->b2 * in - q->a2 * out;
            y[i] = out;
        }
    }
}

int sl_lowpass_zero_phase(double *x, size_t n, double rate, double fc, int order,
                          struct sl_err *err)
{
    if (order < 2 || order > 8 || order % 2)
        return sl_err_set(err, "low-pass order must be 2, 4, 6 or 8 (got %d)", order);
    if (!(rate > 0) || !(fc > 0) || !(fc < 0.5 * rate))
        return sl_err_set(err, "low-pass cutoff must be in (0, %g) Hz (got %g)", 0.5 * rate, fc);
    if (n < 2)
        return 0;
    struct biquad s[4];
    design(s, order, rate, fc);
    /* pad each end by odd reflection, about three time constants */
    size_t pad = (size_t)ceil(3.0 * rate / fc);
    if (pad > n - 1)
        pad = n - 1;
    size_t m = n + 2 * pad;
    double *y = malloc(m * sizeof *y);
    if (!y)
        return sl_err_set(err, "out of memory");
    for (size_t i = 0; i < pad; i++) {
        y[i] = 2.0 * x[0] - x[pad - i];
        y[pad + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
    }
    memcpy(y + pad, x, n * sizeof *x);
    pass(s, order / 2, y, m);
    for (size_t i = 0; i < m / 2; i++) { /* backward: reverse, filter, reverse */
        double t = y[i];
        y[i] = y[m - 1 - i];
        y[m - 1 - i] = t;
    }
    pass(s, order / 2, y, m);
    for (size_t i = 0; i < n; i++)
        x[i] = y[m - 1 - pad - i];
    free(y);
    return 0;
}

int sl_resample(const double *x, size_t n, double rate_in, double rate_out, double **y, size_t *m,
                struct sl_err *err)
{
    *y = NULL;
    *m = 0;
    if (n < 2 || !(rate_in > 0) || !(rate_out > 0) || !isfinite(rate_in) || !isfinite(rate_out))
        return sl_err_set(err, "resample: %zu samples from %g to %g Hz (need 2 or more, rates > 0)",
                          n, rate_in, rate_out);
    double want = floor((double)(n - 1) * rate_out / rate_in + 1e-9) + 1.0;
    if (want > 1e9)
        return sl_err_set(err, "resample: %.0f samples is too many", want);
    size_t olen = (size_t)want, done = 0;
    double *out = malloc(olen * sizeof *out);
    if (!out)
        return sl_err_set(err, "out of memory");
    soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT64_I, SOXR_FLOAT64_I);
    soxr_quality_spec_t q = soxr_quality_spec(SOXR_VHQ, SOXR_STEEP_FILTER);
    soxr_error_t e =
        soxr_oneshot(rate_in, rate_out, 1, x, n, NULL, out, olen, &done, &io, &q, NULL);
    if (e || done != olen) {
        free(out);
        return sl_err_set(err, "resample from %g to %g Hz: %s", rate_in, rate_out,
                          e ? soxr_strerror(e) : "libsoxr gave too few samples");
    }
    *y = out;
    *m = olen;
    return 0;
}
