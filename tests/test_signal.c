/* test_signal.c — the reduction's numerics against closed forms: the
 * zero-phase Butterworth's magnitude (1 / (1 + (tan(pi f/fs)/tan(pi fc/fs))^2N)
 * after the two passes, exactly 1/2 at the cutoff, no phase shift), and a
 * synthetic run whose peaks, k, residual, sliding time and mu_d are known. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/err.h"
#include "model/units.h"
#include "reduce/reduce.h"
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

static void reduction(void)
{
    enum { N = 1000 };
    double rate = 100, th[N], tv[N], bh[N], lv[N], k = 0.3, mu = 0.21, D = 0.05;
    for (int i = 0; i < N; i++) {
        double t = i / rate;
        double a =
            t < 1.0 ? 0.0 : 0.4 * SL_G * sin(2 * SL_PI * 0.5 * (t - 1.0)); /* peak at 1.5 s */
        th[i] = a + 0.05; /* an offset the pre-event window removes */
        tv[i] = k * a - 0.02;
        /* the block slides from 2 s to 3 s at D m/s, then rests */
        double x = t < 2.0 ? 0.0 : (t < 3.0 ? D * (t - 2.0) : D);
        lv[i] = x + 0.003; /* the LVDT's zero is not the block's */
        bh[i] = (t > 2.0 && t < 3.0) ? -mu * (SL_G + k * a) : a;
    }
    struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 0, th},
                                     {"tv", SL_ROLE_TABLE_V, 0, tv},
                                     {"bh", SL_ROLE_BLOCK_H, 0, bh},
                                     {"lv", SL_ROLE_LVDT, 0, lv}};
    struct sl_reduce_input in = {rate, N, ch, 4, 0.4, 0.3, NAN, NAN};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err e;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK_REL(r.hpga_ms2, 0.4 * SL_G, 1e-12);
    CHECK_REL(r.hpga_time_s, 1.5, 1e-12);
    CHECK_REL(r.k, k, 1e-12);
    CHECK_ABS(r.hpga_deviation, 0.0, 1e-12);
    CHECK_REL(r.peak_disp_m, D, 1e-12);
    CHECK_REL(r.residual_disp_m, D, 1e-12);
    CHECK_ABS(r.slide_time_s, 1.0, 0.015); /* central differences blur each end by a sample */
    CHECK_REL(r.mu_d, mu, 1e-12);
    CHECK_ABS(r.mu_d_scatter, 0.0, 1e-12);
    CHECK(r.mu_d_samples > 90);
    CHECK_REL(r.acc_at_peak_ms2, mu * SL_G, 0.2); /* the last sliding sample: mu (g + k a) */
    CHECK(r.flags[0] == 0);
    /* without an LVDT: what can be had, and a flag */
    struct sl_reduce_input in2 = {rate, N, ch, 2, 0.4, 0.3, NAN, NAN};
    CHECK(sl_reduce(&in2, &o, &r, &e) == 0);
    CHECK_REL(r.hpga_ms2, 0.4 * SL_G, 1e-12);
    CHECK(strstr(r.flags, "no_lvdt") && strstr(r.flags, "no_block_h") && isnan(r.peak_disp_m));
    /* target 0.5 g: 20 % short */
    in.target_hpga_g = 0.5;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0 && strstr(r.flags, "hpga_off_target"));
    CHECK_REL(r.hpga_deviation, -0.2, 1e-12);
}

/* mu_d's median and scatter against a sort (an even and an odd count) */
static void robust_stats(void)
{
    enum { N = 20001 };
    static double th[N], bh[N], lv[N];
    unsigned u = 7;
    double mu[N];
    size_t m = 0;
    for (int i = 0; i < N; i++) {
        double t = i / 100.0;
        th[i] = 0;
        lv[i] = t < 1 ? 0 : 0.1 * (t - 1); /* slides from 1 s on */
        u = u * 1103515245u + 12345u;
        double mi = 0.2 + 0.01 * ((double)(u >> 8) / (1u << 24) - 0.5) * 2;
        bh[i] = t < 1 ? 0.0 : mi * SL_G; /* at rest before the motion */
        if (i >= 101 && i + 2 < N)       /* it and both neighbours slide */
            mu[m++] = mi;
    }
    struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 0, th},
                                     {"bh", SL_ROLE_BLOCK_H, 0, bh},
                                     {"lv", SL_ROLE_LVDT, 0, lv}};
    struct sl_reduce_input in = {100, N, ch, 3, NAN, NAN, NAN, NAN};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err e;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    /* the oracle: a full sort */
    for (size_t i = 1; i < m; i++)
        for (size_t j = i; j > 0 && mu[j - 1] > mu[j]; j--) {
            double t = mu[j];
            mu[j] = mu[j - 1];
            mu[j - 1] = t;
        }
    CHECK(r.mu_d_samples == m);
    double med = m % 2 ? mu[m / 2] : 0.5 * (mu[m / 2 - 1] + mu[m / 2]);
    CHECK_REL(r.mu_d, med, 1e-15);
    CHECK_ABS(r.mu_d_scatter, 1.4826 * 0.005, 2e-4); /* uniform +-0.01: MAD 0.005 */
}

int main(void)
{
    robust_stats();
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
    reduction();
    return check_done("test_signal");
}
