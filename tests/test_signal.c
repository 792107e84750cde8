/* test_signal.c — the reduction's filter against its closed form: the
 * zero-phase Butterworth's magnitude (1 / (1 + (tan(pi f/fs)/tan(pi fc/fs))^2N)
 * after the two passes, exactly 1/2 at the cutoff, no phase shift), a
 * constant and a ramp passed unchanged to the ends (unit gain at DC, zero
 * phase, a settled start and an odd reflection), and the orders and cutoffs
 * it refuses. The resampler (libsoxr) against the closed form of a
 * band-limited signal at the new instants, and its length; the drive's
 * baseline correction (model/baseline.h) against what it promises: ends
 * at rest to rounding, linear, and the integrator exact for a ramp. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/baseline.h"
#include "model/err.h"
#include "model/units.h"
#include "reduce/signal.h"

static double gain(double f, double fc, double fs, int order)
{
    double r = tan(SL_PI * f / fs) / tan(SL_PI * fc / fs);
    return 1.0 / (1.0 + pow(r, 2 * order)); /* two passes of |H| */
}

static void butterworth(int order, double f)
{
    enum { N = 4000 };
    double x[N], fs = 100, fc = 10;
    for (int i = 0; i < N; i++)
        x[i] = sin(2 * SL_PI * f * i / fs);
    struct sl_err e;
    CHECK(sl_lowpass_zero_phase(x, N, fs, fc, order, &e) == 0);
    /* amplitude and phase in the middle, far from the ends: project onto sin, cos */
    double s = 0, c = 0;
    for (int i = 1000; i < 3000; i++) {
        s += x[i] * sin(2 * SL_PI * f * i / fs);
        c += x[i] * cos(2 * SL_PI * f * i / fs);
    }
    double amp = 2 * sqrt(s * s + c * c) / 2000, ph = atan2(c, s);
    CHECK_REL(amp, gain(f, fc, fs, order), 2e-3);
    CHECK(fabs(ph) < 1e-3 || amp < 1e-4); /* zero phase */
}

/* A constant is the filter's steady state: each section starts in the state a
 * constant input leaves it in, so nothing moves, at the ends as in the
 * middle, however short the run (the padding is then the run itself). The
 * tolerance is rounding: 2 passes of at most 4 biquads on a value of 3.7 give
 * ~1e-14; a section started from rest instead is off by 3e-6 (order 2) to
 * 0.05 (order 8) at the ends. */
static void constant(int order, size_t n)
{
    double x[2000];
    for (size_t i = 0; i < n; i++)
        x[i] = 3.7;
    struct sl_err e;
    CHECK(sl_lowpass_zero_phase(x, n, 100, 10, order, &e) == 0);
    double worst = 0;
    for (size_t i = 0; i < n; i++)
        worst = fmax(worst, fabs(x[i] - 3.7));
    CHECK_ABS(worst, 0.0, 1e-12);
}

/* A ramp passes a zero-phase filter of unit DC gain unchanged (the two
 * passes' delays cancel), and the odd reflection continues it as a ramp
 * through the padding, so it stays straight to its ends. What is left is the
 * transient of starting each pass from a constant's state on a ramp, decayed
 * over the three time constants of padding: at most 0.027 of a sample's step
 * (order 8, 10 Hz at 100 S/s; less for lower orders). The bound, 0.05 of a
 * step, is that with a margin; an even reflection bends the ramp at each end
 * by a whole step (0.98). In the middle of a long ramp the error is rounding. */
static void ramp(int order, size_t n)
{
    double x[2000];
    const double step = 0.01;
    for (size_t i = 0; i < n; i++)
        x[i] = 0.5 + step * (double)i;
    struct sl_err e;
    CHECK(sl_lowpass_zero_phase(x, n, 100, 10, order, &e) == 0);
    double worst = 0, mid = 0;
    for (size_t i = 0; i < n; i++) {
        double d = fabs(x[i] - (0.5 + step * (double)i));
        worst = fmax(worst, d);
        if (i > n / 4 && i < 3 * n / 4)
            mid = fmax(mid, d);
    }
    CHECK_ABS(worst, 0.0, 0.05 * step);
    if (n >= 1000)
        CHECK_ABS(mid, 0.0, 1e-12); /* rounding on values up to 20 */
}

/* three sinusoids well inside both bands, under a Hann window so the
 * record starts and ends at rest: at 100 Hz to rate_out, compared with the
 * formula at each new instant */
static double tones(double t, double T)
{
    double w = 0.5 * (1.0 - cos(2.0 * SL_PI * t / T));
    return w * (sin(2 * SL_PI * 1.3 * t) + 0.5 * sin(2 * SL_PI * 4.1 * t + 0.3) +
                0.25 * cos(2 * SL_PI * 11.7 * t));
}

static void resample(double rate_out)
{
    enum { N = 2001 };
    double x[N], T = (N - 1) / 100.0, *y;
    size_t m;
    for (int i = 0; i < N; i++)
        x[i] = tones(i / 100.0, T);
    struct sl_err e;
    CHECK(sl_resample(x, N, 100.0, rate_out, &y, &m, &e) == 0);
    CHECK(m == (size_t)floor((N - 1) * rate_out / 100.0 + 1e-9) + 1);
    double worst = 0;
    for (size_t j = 0; j < m; j++)
        worst = fmax(worst, fabs(y[j] - tones((double)j / rate_out, T)));
    CHECK_ABS(worst, 0.0, 2e-4); /* of a peak near 1.5 */
    free(y);
}

/* a ramp is linear between samples: v = a t^2 / 2 and d = a t^3 / 6 exactly */
static void integrate_ramp(void)
{
    enum { N = 101 };
    double a[N], v[N], d[N], dt = 0.01;
    for (int i = 0; i < N; i++)
        a[i] = 3.0 * i * dt;
    sl_integrate(a, N, dt, v, d);
    for (int i = 0; i < N; i += 10) {
        double t = i * dt;
        CHECK_ABS(v[i], 1.5 * t * t, 1e-12);
        CHECK_ABS(d[i], 0.5 * t * t * t, 1e-12);
    }
}

/* a record with a drift (a constant, a ramp and a pulse): the corrected
 * one starts and ends at rest in acceleration, velocity and displacement;
 * twice the record gives twice the correction */
static void baseline(void)
{
    enum { N = 3000 };
    static double a[N], b[N], v[N], d[N];
    double dt = 0.01;
    for (int i = 0; i < N; i++) {
        double t = i * dt;
        a[i] = 0.3 + 0.01 * t + 2.0 * exp(-(t - 7) * (t - 7)) * sin(2 * SL_PI * 2 * t);
        b[i] = 2.0 * a[i];
    }
    struct sl_baseline_report r, rb;
    struct sl_err e;
    CHECK(sl_baseline_correct(a, N, dt, 1.0, &r, &e) == 0);
    CHECK(sl_baseline_correct(b, N, dt, 1.0, &rb, &e) == 0);
    sl_integrate(a, N, dt, v, d);
    CHECK(a[0] == 0.0 && a[N - 1] == 0.0);
    CHECK_ABS(v[N - 1], 0.0, 1e-12);
    CHECK_ABS(d[N - 1], 0.0, 1e-12);
    CHECK_ABS(r.v_end_after_ms, v[N - 1], 1e-15);
    CHECK_ABS(r.v_end_before_ms, 0.3 * 29.99 + 0.005 * 29.99 * 29.99, 0.05); /* the drift's */
    CHECK(fabs(r.v_end_before_ms) > 1.0 && fabs(r.d_end_before_m) > 10.0);
    CHECK_ABS(r.taper_s, 1.0, 1e-12);
    double worst = 0;
    for (int i = 0; i < N; i++)
        worst = fmax(worst, fabs(b[i] - 2.0 * a[i]));
    CHECK_ABS(worst, 0.0, 1e-12);
    CHECK(sl_baseline_correct(a, 15, dt, 1.0, &r, &e) < 0);
    a[5] = NAN;
    CHECK(sl_baseline_correct(a, N, dt, 1.0, &r, &e) < 0);
}

int main(void)
{
    resample(1024.0);
    resample(250.0);
    resample(60.0);
    integrate_ramp();
    baseline();
    double *y;
    size_t m;
    struct sl_err e0;
    double one[2] = {0};
    CHECK(sl_resample(one, 1, 100, 200, &y, &m, &e0) < 0);
    CHECK(sl_resample(one, 2, 100, 0, &y, &m, &e0) < 0);
    for (int order = 2; order <= 8; order += 2) {
        butterworth(order, 10.0); /* exactly 1/2 at the cutoff */
        butterworth(order, 2.0);
        butterworth(order, 7.0);
        butterworth(order, 14.0);
        for (size_t n = 5; n <= 1280; n *= 4) {
            constant(order, n);
            if (n > 30) /* a full padding of 3 rate / cutoff (a shorter run pads less) */
                ramp(order, n);
        }
    }
    struct sl_err e;
    double x[4] = {0};
    CHECK(sl_lowpass_zero_phase(x, 4, 100, 60, 4, &e) < 0);
    CHECK(sl_lowpass_zero_phase(x, 4, 100, 10, 3, &e) < 0);
    return check_done("test_signal");
}
