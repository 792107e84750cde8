/* test_reducer.c — the per-run reducer against answers worked out on paper:
 * a synthetic run whose peaks, k, residual, sliding time and mu_d are known,
 * the median and MAD of mu_d against their definitions, the LVDT's
 * central-difference velocity exact on a parabola, and the streaming reducer
 * equal to the bit to the run reduced whole, for blocks of every size. Runs
 * built to have them give, counted by hand: the pre-event window's length
 * and offsets, the mu_d samples of slides that start and end gradually, the
 * MAD, the spike and clipping limits, the LVDT's zero, noise and sliding
 * threshold, and the markers' tolerance. */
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
    struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 0, th, 0},
                                     {"tv", SL_ROLE_TABLE_V, 0, tv, 0},
                                     {"bh", SL_ROLE_BLOCK_H, 0, bh, 0},
                                     {"lv", SL_ROLE_LVDT, 0, lv, 0}};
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
    /* the LVDT's central differences: 0.025 m/s at 2.00 s and 3.00 s (half a
     * step each side), 0.05 m/s between: 101 samples slide, and 99 have both
     * neighbours sliding (2.01 s ... 2.99 s) */
    CHECK_ABS(r.slide_time_s, 1.01, 1e-12);
    CHECK_REL(r.mu_d, mu, 1e-12);
    CHECK_ABS(r.mu_d_scatter, 0.0, 1e-12);
    CHECK(r.mu_d_samples == 99);
    /* the peak is first reached at 3.00 s; the last sliding sample before it
     * is 2.99 s, where the block's acceleration is mu (g + k a(2.99 s)). Only
     * rounding apart (the offsets taken off are exact here) */
    double a299 = 0.4 * SL_G * sin(2 * SL_PI * 0.5 * (2.99 - 1.0));
    CHECK_REL(r.acc_at_peak_ms2, mu * (SL_G + k * a299), 1e-12);
    /* this slide does not hold together: at a constant speed, yet with the
     * block decelerating at mu (g + k a); the LVDT against the accelerometers
     * says so, and nothing else is flagged */
    CHECK(!strcmp(r.flags, "lvdt_accel_disagree"));
    /* permanent markers against the residual D, relative to the larger of
     * the two: 10.5 % over is 9.5 % of the marker, inside 10 %; 12 % over is
     * 10.7 %, outside; 9 % under is 9 % of the residual, inside; 11 % outside.
     * Two markers: the mean of their sizes; one: itself */
    struct {
        double left, right;
        int disagree;
    } mk[] = {{1.105 * D, 1.105 * D, 0}, {1.12 * D, 1.12 * D, 1}, {0.91 * D, 0.91 * D, 0},
              {0.89 * D, 0.89 * D, 1},   {-1.3 * D, 0.7 * D, 0},  {NAN, 1.05 * D, 0},
              {NAN, 1.2 * D, 1},         {1.2 * D, NAN, 1},       {-1.05 * D, NAN, 0}};
    for (size_t j = 0; j < sizeof mk / sizeof mk[0]; j++) {
        struct sl_reduce_input im = in;
        im.t.marker_left_m = mk[j].left, im.t.marker_right_m = mk[j].right;
        CHECK(sl_reduce(&im, &o, &r, &e) == 0);
        CHECK(!strstr(r.flags, "markers_disagree") == !mk[j].disagree);
    }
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

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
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
        bh[i] = t < 1 ? 0.0 : mi * SL_G;  /* at rest before the motion */
        if (i >= 101 && i + 2 < N)        /* it and both neighbours slide */
            mu[m++] = fabs(bh[i]) / SL_G; /* the definition, |a| / g (no vertical) */
    }
    struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 0, th, 0},
                                     {"bh", SL_ROLE_BLOCK_H, 0, bh, 0},
                                     {"lv", SL_ROLE_LVDT, 0, lv, 0}};
    struct sl_reduce_input in = {100, N, ch, 3, {NAN, NAN, NAN, NAN}};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err e;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    qsort(mu, m, sizeof *mu, cmp_double); /* the oracle: a full sort */
    CHECK(r.mu_d_samples == m);
    double med = m % 2 ? mu[m / 2] : 0.5 * (mu[m / 2 - 1] + mu[m / 2]);
    CHECK_REL(r.mu_d, med, 1e-15);
    /* the MAD by its definition: the median of the sorted |mu - median| */
    for (size_t i = 0; i < m; i++)
        mu[i] = fabs(mu[i] - med);
    qsort(mu, m, sizeof *mu, cmp_double);
    double mad = m % 2 ? mu[m / 2] : 0.5 * (mu[m / 2 - 1] + mu[m / 2]);
    CHECK_REL(r.mu_d_scatter, 1.4826 * mad, 1e-15);
    /* and the data what it is meant to be, uniform +-0.01 (MAD 0.005): the
     * sample MAD of m = 19898 such values has a spread of 1 / (2 f sqrt(m)) =
     * 3.5e-5 (f = 100, the density of |mu - 0.2|), 5.3e-5 once scaled: the
     * bound is 3 sigma (this seed's MAD is 0.004956, 1.2 sigma low) */
    CHECK_ABS(r.mu_d_scatter, 1.4826 * 0.005, 1.6e-4);
}

/* has the run's flags the whole flag f? */
static int flagged(const struct sl_reduction *r, const char *f)
{
    size_t n = strlen(f);
    for (const char *p = r->flags; *p;) {
        size_t k = strcspn(p, ",");
        if (k == n && !strncmp(p, f, n))
            return 1;
        p += k + (p[k] == ',');
    }
    return 0;
}

/* The pre-event window on a run built to have it: the table shakes by
 * +-0.005 g (under the 0.02 g onset) until a 1 Hz sine of 0.3 g starts at
 * sample 73, whose next sample (0.0188 g) is under the onset and the one
 * after (0.0376 g) over: the window is samples 0 ... 74, 0.75 s. The
 * offsets are those samples' means, by hand; the largest magnitude, the
 * sine's trough at 1.48 s, larger by the offset taken off than its crest. */
static void onset_window(void)
{
    enum { N = 220 }; /* twice the 1 s window, and the trough at 2.48 s left out */
    double rate = 100, th[N], tv[N], e = 0.005 * SL_G, k = 0.3, A = 0.3 * SL_G;
    for (int i = 0; i < N; i++) {
        double sn = i < 73 ? 0.0 : A * sin(2 * SL_PI * (i - 73) / rate);
        th[i] = sn + (i < 73 ? (i % 2 ? -e : e) : 0.0);
        tv[i] = k * sn;
    }
    struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 0, th, 0},
                                     {"tv", SL_ROLE_TABLE_V, 0, tv, 0}};
    struct sl_reduce_input in = {rate, N, ch, 2, {0.3, 0.25, NAN, NAN}};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err err;
    CHECK(sl_reduce(&in, &o, &r, &err) == 0);
    CHECK_ABS(r.pre_event_used_s, 0.75, 1e-12);
    /* samples 0 ... 74: 37 of +e, 36 of -e, the sine's 0 and its 0.0188 g */
    double s74 = A * sin(2 * SL_PI * 0.01), mh = (e + s74) / 75, mv = k * s74 / 75;
    double hpga = A + mh, vpga = k * A + mv;
    CHECK_REL(r.hpga_ms2, hpga, 1e-12);
    CHECK_ABS(r.hpga_time_s, 1.48, 1e-12);
    CHECK_REL(r.vpga_ms2, vpga, 1e-12);
    CHECK_ABS(r.vpga_time_s, 1.48, 1e-12);
    CHECK_REL(r.k_peaks, vpga / hpga, 1e-12);
    /* k: the least-squares ratio of the offset vertical to the offset
     * horizontal over the run, the horizontal's pre-event variance (its
     * noise) taken out of the denominator, recomputed here as defined */
    double shh = 0, shv = 0, s2 = 0;
    for (int i = 0; i < 75; i++)
        s2 += (th[i] - mh) * (th[i] - mh) / 75;
    for (int i = 0; i < N; i++) {
        shh += (th[i] - mh) * (th[i] - mh);
        shv += (th[i] - mh) * (tv[i] - mv);
    }
    double kls = shv / (shh - N * s2);
    CHECK_REL(r.k, kls, 1e-12);
    CHECK(fabs(r.k - k) < 1e-3); /* the sine's own k, to the window's bias */
    CHECK_ABS(r.hpga_deviation, hpga / A - 1.0, 1e-12);
    CHECK_ABS(r.k_deviation, kls - 0.25, 1e-12); /* achieved - target: > 0 */
    CHECK(!flagged(&r, "noisy_pre:th") && !flagged(&r, "hpga_off_target"));
    /* the pre-event window for a run shorter than twice it: half the run,
     * and 2 samples at least */
    static const size_t len[] = {3, 4, 150, 151, 199, 200, 500};
    static const double used[] = {0.02, 0.02, 0.75, 0.75, 0.99, 1.0, 1.0};
    static double z[500];
    for (int i = 0; i < 500; i++)
        z[i] = i % 3 ? 0.0 : 0.001; /* not flat; no table_h, so no onset cut */
    struct sl_reduce_channel zc[] = {{"aux", SL_ROLE_OTHER, 0, z, 0}};
    for (int j = 0; j < 7; j++) {
        struct sl_reduce_input zi = {rate, len[j], zc, 1, {NAN, NAN, NAN, NAN}};
        CHECK(sl_reduce(&zi, &o, &r, &err) == 0);
        CHECK_ABS(r.pre_event_used_s, used[j], 1e-12);
    }
}

/* mu_d's samples counted on a slide that starts and ends gradually: the
 * LVDT's velocity ramps at 0.08 m/s^2 from 0 at 1 s to 0.08 m/s at 2 s, holds
 * to 3 s and ramps down to 0 at 4 s. The central difference is exact on each
 * quadratic piece, so sample i slides (v > 0.005 m/s) from 1.07 s (v = 0.0056;
 * 0.0048 at 1.06 s) to 3.93 s (0.0056; 0.0048 at 3.94 s): 287 samples. A mu_d
 * sample needs both neighbours sliding: 1.08 s ... 3.92 s, 285 samples. The
 * block's mu is 0.2 + 0.01 (i mod 5 - 2): 57 of each of 0.18 ... 0.22 in the
 * 285, so the median is 0.2, the deviations 57 x 0, 114 x 0.01, 114 x 0.02,
 * and the MAD 0.01: scatter 1.4826 x 0.01. Then a box slide (0.05 m/s) of 10
 * mu_d samples identifies mu_d, one of 9 does not. */
static double slide_x(double t)
{
    double a = 0.08;
    if (t <= 1)
        return 0;
    if (t <= 2)
        return 0.5 * a * (t - 1) * (t - 1);
    if (t <= 3)
        return 0.04 + a * (t - 2);
    if (t <= 4)
        return 0.12 + a * (t - 3) - 0.5 * a * (t - 3) * (t - 3);
    return 0.16;
}

static void mu_d_counts(void)
{
    enum { N = 500 };
    double rate = 100, bh[N], lv[N];
    for (int i = 0; i < N; i++) {
        lv[i] = slide_x(i / rate);
        bh[i] = i < 100 ? 0.0 : -(0.2 + 0.01 * (i % 5 - 2)) * SL_G;
    }
    struct sl_reduce_channel ch[] = {{"bh", SL_ROLE_BLOCK_H, 0, bh, 0},
                                     {"lv", SL_ROLE_LVDT, 0, lv, 0}};
    struct sl_reduce_input in = {rate, N, ch, 2, {NAN, NAN, NAN, NAN}};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err e;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK_ABS(r.slide_time_s, 2.87, 1e-12);
    CHECK(r.mu_d_samples == 285);
    CHECK_REL(r.mu_d, 0.2, 1e-14);                   /* |mu g| / g: mu to an ulp */
    CHECK_REL(r.mu_d_scatter, 1.4826 * 0.01, 1e-12); /* 0.21 - 0.2: 0.01 to 3e-15 */
    CHECK_REL(r.peak_disp_m, 0.16, 1e-12);
    /* the peak is reached at 4.00 s; the last sliding sample, 3.93 s: mu 0.21 */
    CHECK_REL(r.acc_at_peak_ms2, 0.21 * SL_G, 1e-14);
    /* box slides from 2.00 s to 2.10 s or 2.11 s: the velocity 0.025 m/s at
     * each end, 0.05 m/s between, so 11 or 12 samples slide and 9 or 10 have
     * both neighbours sliding */
    for (int end = 210; end <= 211; end++) {
        for (int i = 0; i < N; i++) {
            int j = i < 200 ? 200 : (i > end ? end : i);
            lv[i] = 0.05 * (j - 200) / rate;
            bh[i] = i < 100 ? 0.0 : 0.25 * SL_G;
        }
        CHECK(sl_reduce(&in, &o, &r, &e) == 0);
        CHECK_ABS(r.slide_time_s, (end - 199) / rate, 1e-12);
        if (end == 211) {
            CHECK(r.mu_d_samples == 10 && !flagged(&r, "mu_d_unidentified"));
            CHECK_REL(r.mu_d, 0.25, 1e-14);
        } else { /* too short a slide for mu_d: an observation, no flag */
            CHECK(r.mu_d_samples == 0 && !flagged(&r, "mu_d_unidentified") && isnan(r.mu_d));
        }
    }
    /* an LVDT that jitters from 2 s on, a step of 2 cm up and down every two
     * samples: it "slides" for seconds, never one way for three samples, so
     * mu_d cannot be told from it, and that is a problem, flagged */
    for (int i = 0; i < N; i++) {
        lv[i] = i < 200 ? 0.0 : ((i / 2) % 2 ? 0.02 : 0.0);
        bh[i] = i < 100 ? 0.0 : 0.25 * SL_G;
    }
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK(r.slide_time_s > 2.0 && r.mu_d_samples == 0 && isnan(r.mu_d));
    CHECK(flagged(&r, "mu_d_unidentified"));
}

/* The spike limit, just below it (0.99) and just above it (1.01), at
 * fractions 0.15, 0.25 and 0.3 of the range: a channel with a full scale of
 * 10 m/s^2 (range 20) and one without (range hi - lo, the spike's own height
 * and a -1 step down and back that is not a spike). The spike's size is its
 * smaller side: 0 -> 5 -> 4, a step that overshoots, is a spike of 1. */
static void spike_limits(void)
{
    enum { N = 300 };
    static const double frac[] = {0.15, 0.25, 0.3};
    double th[N], ax[N];
    for (int f = 0; f < 3; f++)
        for (int side = 0; side < 2; side++) {
            double by = side ? 1.01 : 0.99;
            for (int i = 0; i < N; i++) {
                th[i] = i < 200 ? 0.0 : (i == 200 ? 5.0 : 4.0);
                ax[i] = i >= 50 && i < 60 ? -1.0 : 0.0;
            }
            th[150] = by * frac[f] * 20;            /* spike > frac x 20 */
            ax[150] = by * frac[f] / (1 - frac[f]); /* spike > frac (spike + 1) */
            struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 10, th, 0},
                                             {"ax", SL_ROLE_OTHER, 0, ax, 0}};
            struct sl_reduce_input in = {100, N, ch, 2, {NAN, NAN, NAN, NAN}};
            struct sl_reduce_opts o;
            sl_reduce_defaults(&o);
            o.spike_fraction = frac[f];
            struct sl_reduction r;
            struct sl_err e;
            CHECK(sl_reduce(&in, &o, &r, &e) == 0);
            CHECK(flagged(&r, "spike:th") == side);
            CHECK(flagged(&r, "spike:ax") == side);
        }
}

/* Clipping: 3 samples in a row at or beyond 99.5 % of full scale, either
 * sign; 2, or 3 broken by one under it, are not. */
static void clipping(void)
{
    enum { N = 300 };
    double ca[N] = {0}, cb[N] = {0}, cc[N] = {0}, cd[N] = {0};
    for (int i = 100; i < 103; i++)
        ca[i] = -1.0, cd[i] = 0.995;
    cb[100] = cb[101] = cb[103] = 1.0, cb[102] = 0.99;
    cc[100] = cc[101] = -1.0;
    struct sl_reduce_channel ch[] = {{"ca", SL_ROLE_OTHER, 1, ca, 0},
                                     {"cb", SL_ROLE_OTHER, 1, cb, 0},
                                     {"cc", SL_ROLE_OTHER, 1, cc, 0},
                                     {"cd", SL_ROLE_OTHER, 1, cd, 0}};
    struct sl_reduce_input in = {100, N, ch, 4, {NAN, NAN, NAN, NAN}};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err e;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK(flagged(&r, "clipped:ca") && flagged(&r, "clipped:cd"));
    CHECK(!flagged(&r, "clipped:cb") && !flagged(&r, "clipped:cc"));
}

/* The LVDT: flat, noisy before the motion, zeroed on the pre-event mean, and
 * the sliding threshold raised over its pre-event velocity noise. */
static void lvdt(void)
{
    enum { N = 400 };
    double rate = 100, th[N], lv[N];
    for (int i = 0; i < N; i++)
        th[i] = i < 100 ? 0.0 : 0.3 * SL_G * sin(2 * SL_PI * (i - 100) / rate);
    struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 0, th, 0},
                                     {"lv", SL_ROLE_LVDT, 0, lv, 0}};
    struct sl_reduce_input in = {rate, N, ch, 2, {NAN, NAN, NAN, NAN}};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err e;
    /* flat: a block that did not slide, an observation and no flag (nor
     * mu_d, with nothing to identify it from) */
    for (int i = 0; i < N; i++)
        lv[i] = 0.01;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK(!flagged(&r, "flat:lv") && !flagged(&r, "mu_d_unidentified") && r.slide_time_s == 0);
    CHECK(isnan(r.mu_d) && r.acc_at_peak_ms2 == r.hpga_ms2); /* moved with the floor */
    /* +-1 mm before the motion (1 mm rms, over the 0.5 mm limit; its mean, the
     * zero, is 0, its first sample +1 mm), then a slide of 0.05 m */
    for (int i = 0; i < N; i++) {
        int j = i < 150 ? 150 : (i > 250 ? 250 : i);
        lv[i] = i <= 100 ? (i % 2 ? -0.001 : 0.001) : 0.05 * (j - 150) / rate;
    }
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK(flagged(&r, "noisy_pre:lv") && !flagged(&r, "flat:lv"));
    CHECK_REL(r.peak_disp_m, 0.05, 1e-12);
    CHECK_REL(r.residual_disp_m, 0.05, 1e-12);
    /* 0.1 mm in a period of 4 samples (0, e, 0, -e) before the motion: the
     * central differences are +-0.01 m/s at 49 of the window's 99 and 0 at
     * the rest, an rms of 0.00704 m/s; the threshold, 5 of it, 0.0352 m/s.
     * A slide at 0.04 m/s from 1.50 s to 2.00 s counts (1.51 s ... 1.99 s:
     * 49 samples; the ends, at 0.02 m/s, do not), one at 0.032 m/s from 2.50 s
     * to 3.00 s does not: any factor between 4.55 and 5.68 gives 0.49 s */
    static const double p4[] = {0, 1e-4, 0, -1e-4};
    for (int i = 0; i < N; i++) {
        double x = 0;
        if (i <= 100)
            x = p4[i % 4];
        else if (i > 150)
            x = 0.04 * ((i < 200 ? i : 200) - 150) / rate;
        if (i > 250)
            x += 0.032 * ((i < 300 ? i : 300) - 250) / rate;
        lv[i] = x;
    }
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK_ABS(r.slide_time_s, 0.49, 1e-12);
    CHECK(!flagged(&r, "noisy_pre:lv")); /* 0.07 mm rms */
}

/* A map's channels as the reducer sees them: full scales in SI (the inch is
 * 0.0254 m by definition, g 9.80665 m/s^2), 0 where none is given; an LVDT
 * held at its 20 in stroke is said to be. */
static void map_channels(void)
{
    static struct sl_chanmap map = {.n = 3};
    map.ch[0] = (struct sl_channel){
        .name = "th", .role = SL_ROLE_TABLE_H, .unit = SL_UNIT_G, .full_scale = 2.0};
    map.ch[1] = (struct sl_channel){
        .name = "lv", .role = SL_ROLE_LVDT, .unit = SL_UNIT_IN, .full_scale = 20.0};
    map.ch[2] = (struct sl_channel){.name = "aux", .role = SL_ROLE_OTHER, .unit = SL_UNIT_V};
    struct sl_reduce_channel ch[3];
    sl_reduce_channels(&map, ch);
    CHECK_REL(ch[0].full_scale_si, 2.0 * 9.80665, 1e-15);
    CHECK_REL(ch[1].full_scale_si, 20.0 * 0.0254, 1e-15);
    CHECK(ch[2].full_scale_si == 0 && ch[1].role == SL_ROLE_LVDT && !strcmp(ch[1].name, "lv"));
    enum { N = 300 };
    double th[N], lv[N], aux[N] = {0};
    for (int i = 0; i < N; i++) {
        th[i] = i < 100 ? 0.0 : 0.3 * SL_G * sin(2 * SL_PI * (i - 100) / 100.0);
        lv[i] = i < 150 ? 0.0 : (i < 200 ? 0.508 * (i - 150) / 50.0 : 0.508); /* to 20 in */
        aux[i] = i % 2;
    }
    ch[0].x = th, ch[1].x = lv, ch[2].x = aux;
    struct sl_reduce_input in = {100, N, ch, 3, {NAN, NAN, NAN, NAN}};
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction r;
    struct sl_err e;
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK(flagged(&r, "lvdt_stroke") && !flagged(&r, "clipped:th"));
    for (int i = 200; i < N; i++)
        lv[i] = 0.50; /* 19.7 in: short of 99.5 % of the stroke */
    CHECK(sl_reduce(&in, &o, &r, &e) == 0);
    CHECK(!flagged(&r, "lvdt_stroke"));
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
    struct sl_reduce_channel ch[] = {{"th", SL_ROLE_TABLE_H, 0, th, 0},
                                     {"lv", SL_ROLE_LVDT, 0, lv, 0}};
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
    struct sl_reduce_channel ch[NC] = {{"th", SL_ROLE_TABLE_H, 2.0 * SL_G, x[0], 0},
                                       {"tv", SL_ROLE_TABLE_V, 1.0 * SL_G, x[1], 0},
                                       {"bh", SL_ROLE_BLOCK_H, 0, x[2], 0},
                                       {"lv", SL_ROLE_LVDT, 0.5, x[3], 0},
                                       {"aux", SL_ROLE_OTHER, 0, x[4], 0}};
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
    onset_window();
    mu_d_counts();
    spike_limits();
    clipping();
    lvdt();
    map_channels();
    streaming(0, 1.0, 3000);
    streaming(20, 1.0, 3000);
    streaming(0, 0.3, 2999);
    streaming(0, 1.0, 150); /* shorter than twice the window */
    streaming(0, 0.0, 50);
    return check_done("test_reducer");
}
