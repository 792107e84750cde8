/* test_reducer.c — the per-run reducer against answers worked out on paper:
 * a synthetic run whose peaks, k, residual, sliding time and mu_d are known,
 * the median and MAD of mu_d against their definitions, the LVDT's
 * central-difference velocity exact on a parabola, and the streaming reducer
 * equal to the bit to the run reduced whole, for blocks of every size. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/err.h"
#include "model/units.h"
#include "reduce/reduce.h"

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
    struct sl_reduce_input in = {rate, N, ch, 4, {0.4, 0.3, NAN, NAN}};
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
    struct sl_reduce_input in2 = {rate, N, ch, 2, {0.4, 0.3, NAN, NAN}};
    CHECK(sl_reduce(&in2, &o, &r, &e) == 0);
    CHECK_REL(r.hpga_ms2, 0.4 * SL_G, 1e-12);
    CHECK(strstr(r.flags, "no_lvdt") && strstr(r.flags, "no_block_h") && isnan(r.peak_disp_m));
    /* target 0.5 g: 20 % short */
    in.t.target_hpga_g = 0.5;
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
    struct sl_reduce_input in = {100, N, ch, 3, {NAN, NAN, NAN, NAN}};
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

/* The LVDT's velocity by central differences is exact on a parabola: with
 * x = c (t - 2)^2 from 2 s, v = 2 c (t - 2), so at c = 0.04 m/s^2 the
 * block slides (v > 0.005 m/s) from t = 2.07 s to the last interior sample
 * at 9.98 s: 792 samples. A one-sided difference would count 2.06 s too. */
static void velocity_on_a_parabola(void)
{
    enum { N = 1000 };
    static double th[N], lv[N];
    for (int i = 0; i < N; i++) {
        double t = i / 100.0;
        th[i] = 0.0;
        lv[i] = t < 2.0 ? 0.0 : 0.04 * (t - 2.0) * (t - 2.0);
    }
    struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 0, th}, {"lv", SL_ROLE_LVDT, 0, lv}};
    struct sl_reduce_input in = {100, N, ch, 2, {NAN, NAN, NAN, NAN}};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err e;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK_ABS(r.slide_time_s, 7.92, 1e-9);
    CHECK_REL(r.peak_disp_m, 0.04 * 7.99 * 7.99, 1e-12);
    /* the residual, the mean of the last 50: s = 7.50 ... 7.99, mean s^2 =
     * 7.745^2 + 0.01^2 (50^2 - 1) / 12 */
    CHECK_REL(r.residual_disp_m, 0.04 * (7.745 * 7.745 + 1e-4 * 2499 / 12), 1e-12);
}

/* A run streamed block by block, blocks of any size down to one frame,
 * reduces to the bit what the whole run does; with raw frames through
 * their conversions as well. The run has every feature that carries state
 * across blocks: the pre-event window and its onset cut, a spike, a clip, a
 * non-finite sample, slides, the peak's look back and the residual. */
static void streaming(double lowpass_hz, double pre_event_s, size_t n)
{
    enum { NC = 5, NMAX = 3000 };
    static double x[NC][NMAX];
    static int32_t raw[NMAX * (NC + 1)];
    double rate = 100;
    unsigned u = 11;
    for (size_t i = 0; i < n; i++) {
        double t = i / rate;
        u = u * 1103515245u + 12345u;
        double noise = 0.002 * SL_G * ((double)(u >> 8) / (1u << 24) - 0.5);
        double a = t < 1.2 ? 0.0 : 0.5 * SL_G * sin(2 * SL_PI * 1.3 * (t - 1.2));
        double d = t < 2.0 ? 0.0 : 0.04 * (1 - cos(2 * SL_PI * 0.4 * (t - 2.0)));
        x[0][i] = a + noise + 0.03;                              /* table_h, offset */
        x[1][i] = 0.3 * a - noise;                               /* table_v */
        x[2][i] = d > 0 ? -0.2 * SL_G * (d > 0.04 ? 1 : -1) : a; /* block_h */
        x[3][i] = d + 0.002 + 1e-5 * noise;                      /* lvdt */
        x[4][i] = noise;                                         /* other */
    }
    x[0][n / 2] = 3.0 * SL_G; /* a spike */
    x[4][n / 3] = NAN;        /* a non-finite sample */
    for (size_t i = n / 4; i < n / 4 + 5; i++)
        x[1][i] = 1.0 * SL_G; /* table_v at its full scale */
    struct sl_reduce_channel ch[NC] = {{"th", SL_ROLE_TABLE_H, 2.0 * SL_G, x[0]},
                                       {"tv", SL_ROLE_TABLE_V, 1.0 * SL_G, x[1]},
                                       {"bh", SL_ROLE_BLOCK_H, 0, x[2]},
                                       {"lv", SL_ROLE_LVDT, 0.5, x[3]},
                                       {"aux", SL_ROLE_OTHER, 0, x[4]}};
    struct sl_reduce_input in = {rate, n, ch, NC, {0.5, 0.3, 0.03, NAN}};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    o.lowpass_hz = lowpass_hz;
    o.pre_event_s = pre_event_s;
    struct sl_reduction whole, part;
    struct sl_err e;
    CHECK(sl_reduce(&in, &o, &whole, &e) == 0);
    CHECK(strstr(whole.flags, "spike:th") && strstr(whole.flags, "clipped:tv") &&
          strstr(whole.flags, "nonfinite:aux"));
    CHECK(whole.mu_d_samples > 10 || n < 400);
    for (int trial = 0; trial < 4; trial++) {
        struct sl_reducer *r = sl_reducer_new(rate, ch, NC, &o, &e);
        CHECK(r != NULL);
        if (!r)
            return;
        size_t at = 0;
        while (at < n) {
            u = u * 1103515245u + 12345u;
            size_t m = trial == 0 ? 1 : 1 + (u >> 16) % (trial == 1 ? 7 : 700);
            m = m < n - at ? m : n - at;
            const double *p[NC];
            for (int c = 0; c < NC; c++)
                p[c] = x[c] + at;
            CHECK(sl_reducer_feed(r, p, m, &e) == 0);
            at += m;
        }
        CHECK(sl_reducer_finish(r, &in.t, &part, &e) == 0);
        CHECK(memcmp(&whole, &part, sizeof whole) == 0);
        sl_reducer_free(r);
    }
    /* raw counts, interleaved with a channel that is not mapped, through
     * linear conversions (1e-4 g, 1e-5 in a count) */
    struct sl_channel q[NC] = {
        {.name = "th", .role = SL_ROLE_TABLE_H, .unit = SL_UNIT_G, .scale = 1e-4},
        {.name = "tv", .role = SL_ROLE_TABLE_V, .unit = SL_UNIT_G, .scale = 1e-4},
        {.name = "bh", .role = SL_ROLE_BLOCK_H, .unit = SL_UNIT_G, .scale = 1e-4},
        {.name = "lv", .role = SL_ROLE_LVDT, .unit = SL_UNIT_IN, .scale = 1e-5},
        {.name = "aux", .role = SL_ROLE_OTHER, .unit = SL_UNIT_V, .scale = 1e-3}};
    struct sl_si_conv conv[NC];
    const double ident[4] = {0, 1, 0, 0};
    size_t col[NC] = {5, 3, 1, 0, 2}; /* column 4 is not mapped */
    static double si[NC][NMAX];
    for (int c = 0; c < NC; c++) {
        sl_si_conv_init(&conv[c], &q[c], ident, 0.0);
        double unit = c == 3 ? SL_M_PER_IN : (c == 4 ? 1.0 : SL_G);
        for (size_t i = 0; i < n; i++) {
            double v = isfinite(x[c][i]) ? x[c][i] : 0.0;
            raw[i * (NC + 1) + col[c]] = (int32_t)lround(v / unit / q[c].scale);
            raw[i * (NC + 1) + 4] = -7;
        }
        sl_si_conv_apply(&conv[c], raw + col[c], 1, NC + 1, n, si[c]);
        /* the conversion against its closed form: unit x scale x count */
        CHECK_REL(si[c][n - 1], unit * q[c].scale * raw[(n - 1) * (NC + 1) + col[c]], 1e-15);
        ch[c].x = si[c];
    }
    CHECK(sl_reduce(&in, &o, &whole, &e) == 0);
    struct sl_reducer *r = sl_reducer_new(rate, ch, NC, &o, &e);
    for (size_t at = 0; r && at < n; at += 333) {
        size_t m = n - at < 333 ? n - at : 333;
        CHECK(sl_reducer_feed_raw(r, conv, col, raw + at * (NC + 1), 1, NC + 1, m, &e) == 0);
    }
    CHECK(r && sl_reducer_finish(r, &in.t, &part, &e) == 0);
    CHECK(memcmp(&whole, &part, sizeof whole) == 0);
    sl_reducer_free(r);
    /* a polynomial calibration goes the long way, to the same values */
    struct sl_channel qp = q[0];
    qp.npoly = 3;
    qp.poly[0] = 0.01, qp.poly[1] = 1e-4, qp.poly[2] = 1e-9;
    sl_si_conv_init(&conv[0], &qp, ident, 0.0);
    double got;
    int32_t c1 = 1234;
    sl_si_conv_apply(&conv[0], &c1, 1, 1, 1, &got);
    CHECK_REL(got, SL_G * (0.01 + 1e-4 * 1234 + 1e-9 * 1234.0 * 1234.0), 1e-15);
}

int main(void)
{
    robust_stats();
    reduction();
    velocity_on_a_parabola();
    streaming(0, 1.0, 3000);
    streaming(20, 1.0, 3000);
    streaming(0, 0.3, 2999);
    streaming(0, 1.0, 150); /* shorter than twice the window */
    streaming(0, 0.0, 50);
    return check_done("test_reducer");
}
