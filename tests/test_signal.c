/* test_signal.c — the reduction's filter against its closed form: the
 * zero-phase Butterworth's magnitude (1 / (1 + (tan(pi f/fs)/tan(pi fc/fs))^2N)
 * after the two passes, exactly 1/2 at the cutoff, no phase shift), and the
 * orders and cutoffs it refuses. */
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

int main(void)
{
    for (int order = 2; order <= 8; order += 2) {
        butterworth(order, 10.0); /* exactly 1/2 at the cutoff */
        butterworth(order, 2.0);
        butterworth(order, 7.0);
        butterworth(order, 14.0);
    }
    struct sl_err e;
    double x[4] = {0};
    CHECK(sl_lowpass_zero_phase(x, 4, 100, 60, 4, &e) < 0);
    CHECK(sl_lowpass_zero_phase(x, 4, 100, 10, 3, &e) < 0);
    return check_done("test_signal");
}
