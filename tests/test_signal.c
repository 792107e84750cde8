/* test_signal.c — the reduction's filter against its closed form: the
 * zero-phase Butterworth's magnitude (1 / (1 + (tan(pi f/fs)/tan(pi fc/fs))^2N)
 * after the two passes, exactly 1/2 at the cutoff, no phase shift), a
 * constant and a ramp passed unchanged to the ends (unit gain at DC, zero
 * phase, a settled start and an odd reflection), and the orders and cutoffs
 * it refuses. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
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

int main(void)
{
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
