/* test_simqke.c — SIMQKE motions: matched to the NEHRP target, reproducible,
 * normalised, baseline-corrected. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "model/spectrum.h"
#include "model/units.h"

static double target(double T, const void *ctx)
{
    return sl_nehrp_sa_g(ctx, T) * SL_G;
}

/* SIMQKE's coefficients are the continuous least-squares fit of the
 * velocity by t, t^2, t^3 (checked with exact fractions), so a quadratic trend
 * in acceleration is removed up to the error of the rectangle-rule sums, which
 * must shrink in proportion to dt. */
static double baseline_residual(double dt)
{
    int n = (int)(10.0 / dt + 0.5) + 1;
    double *a = malloc(n * sizeof *a), v = 0, v0 = 0, vmax = 0, v0max = 0;
    for (int k = 0; k < n; k++) {
        double t = k * dt;
        a[k] = 0.3 - 0.2 * t + 0.05 * t * t;
    }
    sl_simqke_baseline(a, n, dt);
    for (int k = 0; k < n; k++) {
        double t = k * dt;
        v += a[k] * dt;
        v0 += (0.3 - 0.2 * t + 0.05 * t * t) * dt;
        vmax = fmax(vmax, fabs(v));
        v0max = fmax(v0max, fabs(v0));
    }
    free(a);
    return vmax / v0max;
}

static void baseline(void)
{
    double r1 = baseline_residual(0.01), r2 = baseline_residual(0.005);
    CHECK(r1 < 0.01);
    CHECK_REL(r1 / r2, 2.0, 0.05); /* first order in dt */
}

int main(void)
{
    baseline();
    struct sl_nehrp d;
    struct sl_err e;
    CHECK(sl_nehrp_init(&d, 'D', 3.0, 1.0, &e) == 0);
    struct sl_simqke_opts o;
    sl_simqke_defaults(&o);
    struct sl_simqke_plan *p = sl_simqke_plan_new(&o, target, &d, &e);
    CHECK(p != NULL);
    if (!p)
        return check_done("test_simqke");
    struct sl_simqke_work *w = sl_simqke_work_new(p);
    size_t n = sl_simqke_nsamples(p);
    CHECK(n == 1001);
    enum { NM = 90, NP = 40 };
    double per[NP], mean[NP] = {0}, psa[NP];
    for (int i = 0; i < NP; i++)
        per[i] = 0.05 * pow(2.5 / 0.05, i / (NP - 1.0));
    double *acc = malloc(n * sizeof *acc), *again = malloc(n * sizeof *again);
    double ms_rise = 0, ms_level = 0, rms_dev = 0, psa2[NP];
    for (int m = 0; m < NM; m++) {
        CHECK(sl_simqke_motion(p, w, 2026, m, acc, &e) == 0);
        double peak = 0;
        for (size_t k = 0; k < n; k++)
            peak = fabs(acc[k]) > peak ? fabs(acc[k]) : peak;
        CHECK(peak == SL_G); /* divided by its own peak */
        CHECK(sl_response_spectrum(acc, n, o.dt_s, per, NP, 0.05, 0.0, psa, NULL, &e) == 0);
        for (int i = 0; i < NP; i++)
            mean[i] += psa[i] / SL_G / NM;
        for (size_t k = 0; k < n; k++) {
            double t = k * o.dt_s;
            if (t >= 0.25 && t < 0.75)
                ms_rise += acc[k] * acc[k] / (SL_G * SL_G);
            else if (t >= 4.0)
                ms_level += acc[k] * acc[k] / (SL_G * SL_G);
        }
        CHECK(sl_response_spectrum(acc, n, o.dt_s, per, NP, 0.05, 2.0, psa2, NULL, &e) == 0);
        double dev = 0;
        for (int i = 0; i < NP; i++)
            dev += pow(log(psa2[i] / SL_G / sl_nehrp_sa_g(&d, per[i])), 2) / NP;
        rms_dev += sqrt(dev) / NM;
    }
    ms_rise /= 50, ms_level /= 601;
    printf("mean square in 0.25-0.75 s / in 4-10 s: %.4f; rms log deviation per motion %.4f\n",
           ms_rise / ms_level, rms_dev);
    /* The stationary envelope rises as t / 2 over 2 s: in 0.25-0.75 s the
     * mean square is (t/2)^2 averaged, 0.068 of the level's, raised to the
     * measured 0.100 by the baseline correction and the peak adjustment.
     * [0.07, 0.13]: the spread of a mean square of 90 x 50 samples (~10 %)
     * and a margin; a rise over 1 s gives 0.34. */
    CHECK(ms_rise / ms_level >= 0.07 && ms_rise / ms_level <= 0.13);
    /* Each motion matched, not only their mean: the rms over 40 periods of
     * ln(PSA / target), averaged over the motions, measured 0.0678 (seed
     * 2026, deterministic); 0.075 leaves 10 %. The iteration G (ratio)^1
     * instead of ^2 gives 0.083, a sinusoid in the farther band 0.087. */
    CHECK(rms_dev <= 0.075);
    double worst = 0;
    for (int i = 0; i < NP; i++) {
        double r = mean[i] / sl_nehrp_sa_g(&d, per[i]);
        worst = fabs(r - 1) > worst ? fabs(r - 1) : worst;
        if (fabs(r - 1) > 0.03)
            fprintf(stderr, "T = %.3f s: mean/target = %.3f\n", per[i], r);
    }
    printf("mean spectrum of %d motions: worst deviation from NEHRP %.1f %% (0.05-2.5 s)\n", NM,
           100 * worst);
    /* measured 1.9 % (seed 2026, deterministic); 3 %: the mean of 90 matched
     * motions, whose own spread about the target is ~7 % (rms_dev), is good
     * to ~0.7 % per period, x3 across 40 periods, plus a margin. Was 10 %;
     * slower matching gives 3.7 %, the farther band 5.3 %. */
    CHECK(worst <= 0.03);
    /* SVGW alone (one cycle, no matching): Vanmarcke's peak factor turns the
     * target into a PSD whose motions already have the target's spectrum.
     * The mean of 30 motions per period in [0.85, 1.12] of the target:
     * measured 0.879-1.064 (seed 2026); the mean of 30 spectral ordinates,
     * each ~20 % in spread, is good to ~4 %, the rest is SVGW's own
     * approximation. (The accumulated PSD not subtracted: 1.16 at 0.07 s.) */
    struct sl_simqke_opts o1 = o;
    o1.ncycle = 1;
    struct sl_simqke_plan *p1 = sl_simqke_plan_new(&o1, target, &d, &e);
    struct sl_simqke_work *w1 = sl_simqke_work_new(p1);
    double m1[NP] = {0}, lo1 = INFINITY, hi1 = 0;
    for (int m = 0; m < 30; m++) {
        CHECK(sl_simqke_motion(p1, w1, 2026, m, acc, &e) == 0);
        CHECK(sl_response_spectrum(acc, n, o.dt_s, per, NP, 0.05, 2.0, psa, NULL, &e) == 0);
        for (int i = 0; i < NP; i++)
            m1[i] += psa[i] / SL_G / sl_nehrp_sa_g(&d, per[i]) / 30;
    }
    for (int i = 0; i < NP; i++)
        lo1 = fmin(lo1, m1[i]), hi1 = fmax(hi1, m1[i]);
    printf("first cycle: mean spectrum of 30 motions / NEHRP in [%.3f, %.3f]\n", lo1, hi1);
    CHECK(lo1 >= 0.85 && hi1 <= 1.12);
    sl_simqke_work_free(w1);
    sl_simqke_plan_free(p1);
    /* reproducible: same seed and index, same bytes; another index differs */
    CHECK(sl_simqke_motion(p, w, 2026, 5, acc, &e) == 0);
    CHECK(sl_simqke_motion(p, w, 2026, 5, again, &e) == 0);
    CHECK(memcmp(acc, again, n * sizeof *acc) == 0);
    CHECK(sl_simqke_motion(p, w, 2026, 6, again, &e) == 0);
    CHECK(memcmp(acc, again, n * sizeof *acc) != 0);
    CHECK(sl_simqke_motion(p, w, 2027, 5, again, &e) == 0);
    CHECK(memcmp(acc, again, n * sizeof *acc) != 0);
    /* bad settings are refused */
    struct sl_simqke_opts bad = o;
    bad.dt_s = 0;
    CHECK(sl_simqke_plan_new(&bad, target, &d, &e) == NULL);
    bad = o;
    bad.tl_s = 0.01;
    CHECK(sl_simqke_plan_new(&bad, target, &d, &e) == NULL && strstr(e.msg, "ts"));
    free(acc);
    free(again);
    sl_simqke_work_free(w);
    sl_simqke_plan_free(p);
    return check_done("test_simqke");
}
