/* test_fragility.c — the lognormal MLE against Baker's (2015) published
 * example, the degenerate cases, the fit on sparse data against a grid
 * search written here, and the bootstrap's quantiles recomputed here from
 * the same resamples. */
#include <stdlib.h>

#include "check.h"
#include "model/err.h"
#include "model/fragility.h"
#include "model/prng.h"

/* -ln L of P = Phi(ln(x / theta) / beta), binomial coefficients included:
 * written here from the definition, not taken from fragility.c */
static double nll_at(const double *x, const int *n, const int *z, size_t m, double theta,
                     double beta)
{
    double s = 0;
    for (size_t j = 0; j < m; j++) {
        double t = log(x[j] / theta) / beta;
        double p = 0.5 * erfc(-t / sqrt(2.0)), q = 0.5 * erfc(t / sqrt(2.0));
        double logc = lgamma(n[j] + 1.0) - lgamma(z[j] + 1.0) - lgamma(n[j] - z[j] + 1.0);
        s -= logc + (z[j] ? z[j] * log(p) : 0) + (n[j] - z[j] ? (n[j] - z[j]) * log(q) : 0);
    }
    return s;
}

/* the minimum of nll_at over ln theta and ln beta: a grid, then a pattern
 * search from the grid's best shrinking its step to 1e-12 */
static double grid_min(const double *x, const int *n, const int *z, size_t m, double *theta,
                       double *beta, double *grid_best)
{
    double lt = 0, lb = 0, best = INFINITY;
    for (int i = 0; i <= 120; i++)      /* theta 0.01 ... 10 g */
        for (int j = 0; j <= 80; j++) { /* beta 0.02 ... 5 */
            double t = log(0.01) + i * (log(10.0) - log(0.01)) / 120;
            double b = log(0.02) + j * (log(5.0) - log(0.02)) / 80;
            double v = nll_at(x, n, z, m, exp(t), exp(b));
            if (v < best)
                best = v, lt = t, lb = b;
        }
    *grid_best = best;
    for (double h = 0.05; h > 1e-12;) {
        int moved = 0;
        for (int d = 0; d < 4; d++) {
            double t = lt + (d == 0 ? h : d == 1 ? -h : 0), b = lb + (d == 2 ? h : d == 3 ? -h : 0);
            double v = nll_at(x, n, z, m, exp(t), exp(b));
            if (v < best)
                best = v, lt = t, lb = b, moved = 1;
        }
        if (!moved)
            h *= 0.5;
    }
    *theta = exp(lt);
    *beta = exp(lb);
    return best;
}

/* type-7 quantile (linear between order statistics) of a sorted copy */
static int cmp(const void *p, const void *q)
{
    double a = *(const double *)p, b = *(const double *)q;
    return (a > b) - (a < b);
}
static double q7(const double *v, int n, double q)
{
    double *s = malloc((size_t)n * sizeof *s);
    for (int i = 0; i < n; i++)
        s[i] = v[i];
    qsort(s, (size_t)n, sizeof *s, cmp);
    double h = (n - 1) * q;
    int lo = (int)h;
    double r = lo + 1 < n ? s[lo] + (h - lo) * (s[lo + 1] - s[lo]) : s[lo];
    free(s);
    return r;
}

/* z[j] of n[j] trials beyond a lognormal fragility (theta, beta) at x[j] */
static void draw(struct sl_prng *r, const double *x, const int *n, size_t m, double theta,
                 double beta, int *z)
{
    for (size_t j = 0; j < m; j++) {
        double p = 0.5 * erfc(-log(x[j] / theta) / (beta * sqrt(2.0)));
        z[j] = 0;
        for (int i = 0; i < n[j]; i++)
            z[j] += sl_prng_uniform(r) < p;
    }
}

/* the likelihood-ratio test of a shared fragility (issue 16, item 4) on
 * made-up data with known answers: drawn from one curve, its p-values are
 * uniform over seeds; drawn 0.2 g apart with 100 runs a stripe, p < 0.01
 * every time; LR is the three fits' own nll, p its chi-squared(2) survival;
 * separated data get no number */
static void lr_test(void)
{
    double x[] = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
    int n30[8], n100[8], za[8], zb[8];
    for (int j = 0; j < 8; j++)
        n30[j] = 30, n100[j] = 100;
    struct sl_err e;
    struct sl_fragility_lr t;
    int made = 0, below05 = 0, below50 = 0;
    double sum = 0;
    for (uint64_t seed = 1; seed <= 200; seed++) {
        struct sl_prng r;
        sl_prng_seed(&r, seed, 0x1e57);
        draw(&r, x, n30, 8, 0.6, 0.4, za);
        draw(&r, x, n30, 8, 0.6, 0.4, zb);
        CHECK(sl_fragility_lr_test(x, n30, za, 8, x, n30, zb, 8, &t, &e) == 0);
        if (isfinite(t.p)) {
            made++;
            below05 += t.p < 0.05;
            below50 += t.p < 0.5;
            sum += t.p;
        }
    }
    printf("shared curve, 200 seeds: %d tests, %d with p < 0.05, %d with p < 0.5, mean p %.3f\n",
           made, below05, below50, sum / made);
    CHECK(made >= 190);
    CHECK(below05 >= 0.01 * made && below05 <= 0.10 * made);
    CHECK(below50 >= 0.40 * made && below50 <= 0.60 * made);
    CHECK_ABS(sum / made, 0.5, 0.06);
    double worst = 0;
    for (uint64_t seed = 1; seed <= 20; seed++) {
        struct sl_prng r;
        sl_prng_seed(&r, seed, 0x5417);
        draw(&r, x, n100, 8, 0.5, 0.4, za);
        draw(&r, x, n100, 8, 0.7, 0.4, zb);
        CHECK(sl_fragility_lr_test(x, n100, za, 8, x, n100, zb, 8, &t, &e) == 0);
        CHECK(isfinite(t.p) && t.p < 0.01);
        worst = fmax(worst, t.p);
        /* the statistic from the three fits made apart */
        struct sl_fragility fa, fb, fp;
        double xp[16];
        int np_[16], zp[16];
        for (int j = 0; j < 16; j++)
            xp[j] = x[j % 8], np_[j] = 100, zp[j] = j < 8 ? za[j] : zb[j - 8];
        CHECK(sl_fragility_fit(x, n100, za, 8, &fa, &e) == 0 &&
              sl_fragility_fit(x, n100, zb, 8, &fb, &e) == 0 &&
              sl_fragility_fit(xp, np_, zp, 16, &fp, &e) == 0);
        CHECK_REL(t.lr, 2 * (fp.nll - fa.nll - fb.nll), 1e-12);
        CHECK_REL(t.p, exp(-t.lr / 2), 1e-15);
    }
    printf("0.2 g apart, 100 runs a stripe, 20 seeds: the largest p %.2e\n", worst);
    int sep[] = {0, 0, 0, 0, 30, 30, 30, 30};
    struct sl_prng r;
    sl_prng_seed(&r, 7, 0x1e57);
    draw(&r, x, n30, 8, 0.6, 0.4, zb);
    CHECK(sl_fragility_lr_test(x, n30, sep, 8, x, n30, zb, 8, &t, &e) == 0);
    CHECK(t.a.status == SL_FIT_SEPARATED && isnan(t.lr) && isnan(t.p));
}

/* The fitted curve's bootstrap band against the delta method, which no
 * resampling enters: with P = Phi(a + b ln x), the Fisher information of
 * the stripes is I = sum n_j phi(eta_j)^2 / (P_j (1 - P_j)) [1 l_j; l_j
 * l_j^2], so eta(x) has variance v' I^-1 v (v = [1, ln x]) and P(x) a 90 %
 * band of half-width 1.645 phi(eta) sqrt(var). At 1,000 trials a stripe the
 * bootstrap is in its asymptotic regime: the widths agree to 10 % (1,000
 * resamples put about 4 % of noise on a 5th percentile). An 80 % band is
 * 22 % narrower: far outside. Separated data has no band. */
static void band_test(void)
{
    enum { M = 8, B = 1000, NAT = 5 };
    double x[M], at[NAT] = {0.4, 0.5, 0.6, 0.7, 0.8}, lo[NAT], hi[NAT];
    int n[M], z[M];
    for (int j = 0; j < M; j++) {
        x[j] = 0.2 + 0.1 * j;
        n[j] = 1000;
        z[j] = (int)lround(n[j] * 0.5 * erfc(-log(x[j] / 0.6) / (0.4 * sqrt(2.0))));
    }
    struct sl_fragility f;
    struct sl_err e;
    CHECK(sl_fragility_fit_band(x, n, z, M, B, 9, &f, at, NAT, lo, hi, &e) == 0);
    CHECK(f.status == SL_FIT_OK);
    double a = -log(f.theta) / f.beta, b = 1 / f.beta, i11 = 0, i12 = 0, i22 = 0;
    for (int j = 0; j < M; j++) {
        double l = log(x[j]), eta = a + b * l, P = 0.5 * erfc(-eta / sqrt(2.0));
        double w = n[j] * exp(-eta * eta) / (2 * M_PI) / (P * (1 - P));
        i11 += w;
        i12 += w * l;
        i22 += w * l * l;
    }
    double det = i11 * i22 - i12 * i12, worst = 0;
    for (int i = 0; i < NAT; i++) {
        double l = log(at[i]), eta = a + b * l;
        double var = (i22 - 2 * l * i12 + l * l * i11) / det;
        double half = 1.6448536269514722 * exp(-0.5 * eta * eta) / sqrt(2 * M_PI) * sqrt(var);
        double P = 0.5 * erfc(-eta / sqrt(2.0));
        CHECK(lo[i] < P && P < hi[i]);
        CHECK_REL(hi[i] - lo[i], 2 * half, 0.10);
        worst = fmax(worst, fabs((hi[i] - lo[i]) / (2 * half) - 1));
    }
    printf("the fit's bootstrap band against the delta method, 1,000 trials a stripe: widths "
           "within %.1f %%\n",
           100 * worst);
    int sep[M] = {0, 0, 0, 0, 1000, 1000, 1000, 1000};
    CHECK(sl_fragility_fit_band(x, n, sep, M, 50, 9, &f, at, NAT, lo, hi, &e) == 0);
    CHECK(f.status == SL_FIT_SEPARATED && isnan(lo[0]) && isnan(hi[NAT - 1]));
}

/* The Wilson interval against its definition: the p for which the score
 * statistic (z/n - p)^2 / (p (1 - p) / n) equals 1.6449^2, the two roots
 * of that quadratic in p (written here from the definition, not from the
 * centre-and-half-width form the code uses). Both ends to 1e-12; the 95 %
 * interval (z 1.96) is 20 % wider, far outside. At 0 of n the lower end is
 * 0, at n of n the upper is 1. */
static void wilson_test(void)
{
    static const int zn[][2] = {{3, 10}, {0, 10}, {10, 10}, {81, 263}, {1, 2}, {17, 40}};
    for (size_t i = 0; i < sizeof zn / sizeof zn[0]; i++) {
        int z = zn[i][0], n = zn[i][1];
        double c2 = 1.6448536269514722 * 1.6448536269514722, ph = (double)z / n;
        /* (1 + c2/n) p^2 - (2 ph + c2/n) p + ph^2 = 0 */
        double A = 1 + c2 / n, B = -(2 * ph + c2 / n), C = ph * ph;
        double disc = sqrt(B * B - 4 * A * C);
        double r0 = (-B - disc) / (2 * A), r1 = (-B + disc) / (2 * A), lo, hi;
        sl_wilson90(z, n, &lo, &hi);
        CHECK_ABS(lo, fmax(0, r0), 1e-12);
        CHECK_ABS(hi, fmin(1, r1), 1e-12);
    }
    double lo, hi;
    sl_wilson90(0, 0, &lo, &hi);
    CHECK(lo == 0 && hi == 1);
}

int main(void)
{
    lr_test();
    band_test();
    wilson_test();
    /* Baker 2015: IM 0.2 ... 1.0, 40 records each, 0 0 0 4 6 13 12 16 exceed:
     * theta = 1.0761, beta = 0.4292, -ln L = 10.7977. 5e-5: half a unit of
     * the published fourth decimal. */
    double x[] = {0.2, 0.3, 0.4, 0.6, 0.7, 0.8, 0.9, 1.0};
    int n[] = {40, 40, 40, 40, 40, 40, 40, 40};
    int z[] = {0, 0, 0, 4, 6, 13, 12, 16};
    struct sl_fragility f;
    struct sl_err e;
    CHECK(sl_fragility_fit(x, n, z, 8, &f, &e) == 0 && f.status == SL_FIT_OK);
    printf("Baker's example: theta %.4f, beta %.4f, -ln L %.4f\n", f.theta, f.beta, f.nll);
    CHECK_ABS(f.theta, 1.0761, 5e-5);
    CHECK_ABS(f.beta, 0.4292, 5e-5);
    CHECK_ABS(f.nll, 10.7977, 5e-5);
    /* the maximum: nearby parameters are less likely (checked through refits
     * of data drawn to match: the bootstrap brackets the estimate) */
    CHECK(sl_fragility_fit_boot(x, n, z, 8, 500, 42, &f, &e) == 0);
    CHECK(f.theta_lo < 1.0761 && 1.0761 < f.theta_hi && f.beta_lo < 0.4292 && 0.4292 < f.beta_hi);
    struct sl_fragility f2;
    CHECK(sl_fragility_fit_boot(x, n, z, 8, 500, 42, &f2, &e) == 0);
    CHECK(f2.theta_lo == f.theta_lo && f2.beta_hi == f.beta_hi); /* seeded */

    /* The bootstrap's 90 % band recomputed here: the same resamples (each
     * stripe binomial at z/n, drawn from prng.h's stream (seed, 0xF4A6) in
     * the order documented in fragility.c), each refitted, and the 5th and
     * 95th percentiles taken by a quantile written here. The resamples and
     * their fits are the same bits, so the band is too: 1e-12 allows only
     * for a different order of the interpolation's operations. An 85 % band
     * (7.5th / 92.5th) is 3 % narrower on each side here: far outside. */
    {
        enum { B = 200 };
        struct sl_prng r;
        sl_prng_seed(&r, 42, 0xF4A6);
        double th[B], be[B];
        int got = 0, zb[8];
        for (int b = 0; b < B; b++) {
            for (int j = 0; j < 8; j++) {
                double p = (double)z[j] / n[j];
                zb[j] = 0;
                for (int t = 0; t < n[j]; t++)
                    zb[j] += sl_prng_uniform(&r) < p;
            }
            struct sl_fragility fb;
            if (sl_fragility_fit(x, n, zb, 8, &fb, NULL) == 0 && fb.status == SL_FIT_OK) {
                th[got] = fb.theta;
                be[got] = fb.beta;
                got++;
            }
        }
        CHECK(got == B); /* 40 trials a stripe: every resample has a finite fit */
        CHECK(sl_fragility_fit_boot(x, n, z, 8, B, 42, &f, &e) == 0);
        CHECK_REL(f.theta_lo, q7(th, got, 0.05), 1e-12);
        CHECK_REL(f.theta_hi, q7(th, got, 0.95), 1e-12);
        CHECK_REL(f.beta_lo, q7(be, got, 0.05), 1e-12);
        CHECK_REL(f.beta_hi, q7(be, got, 0.95), 1e-12);
        /* and the band is 90 %: 5 % of the resamples' theta below it, 5 % above
         * (to one resample: the quantile interpolates between two) */
        int below = 0, above = 0;
        for (int i = 0; i < got; i++)
            below += th[i]<f.theta_lo, above += th[i]> f.theta_hi;
        CHECK(abs(below - B / 20) <= 1 && abs(above - B / 20) <= 1);
    }

    /* Sparse data (1 to 4 trials a level, as a short experiment has): the
     * fit is the maximum. Its -ln L is checked against the value computed
     * here at its theta and beta (1e-10: the two sums differ only in rounding),
     * against the start point (theta at the mean ln x, beta 0.5), and against
     * a grid search here refined to 1e-12: no worse than either (1e-9: the
     * refined minimum's own rounding, -ln L being flat to 1e-16 relative
     * there), and at the same place (1e-5 relative: -ln L is flat near its
     * minimum, so a parameter is known only to about sqrt(1e-16 / curvature)
     * ~ 1e-7 from -ln L's values; 1e-5 leaves a margin for the pattern
     * search's last step). Without step-halving the first of these fits
     * runs to beta ~ 0 with status OK and -ln L in the thousands. */
    {
        static const struct {
            size_t m;
            double x[8];
            int n[8], z[8];
        } sp[] = {
            {5, {0.1, 0.2, 0.3, 0.4, 0.5}, {2, 2, 3, 2, 1}, {1, 1, 3, 2, 1}},
            {5, {0.1, 0.2, 0.3, 0.4, 0.5}, {2, 2, 2, 2, 1}, {1, 1, 2, 2, 1}},
            {8,
             {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0},
             {1, 2, 1, 4, 2, 1, 5, 4},
             {1, 1, 0, 3, 2, 1, 5, 4}},
            {5, {0.3, 0.4, 0.5, 0.6, 0.7}, {2, 3, 3, 2, 1}, {0, 1, 1, 2, 1}},
            {6, {0.3, 0.4, 0.5, 0.6, 0.7, 0.8}, {3, 3, 3, 3, 3, 3}, {0, 1, 1, 2, 2, 3}},
        };
        for (size_t s = 0; s < sizeof sp / sizeof *sp; s++) {
            const double *sx = sp[s].x;
            const int *sn = sp[s].n, *sz = sp[s].z;
            size_t m = sp[s].m;
            CHECK(sl_fragility_fit(sx, sn, sz, m, &f, &e) == 0 && f.status == SL_FIT_OK);
            double su = 0;
            int tot = 0;
            for (size_t j = 0; j < m; j++)
                su += sn[j] * log(sx[j]), tot += sn[j];
            double start = nll_at(sx, sn, sz, m, exp(su / tot), 0.5), gt, gb, gbest;
            double gmin = grid_min(sx, sn, sz, m, &gt, &gb, &gbest);
            printf("sparse %zu: theta %.6f beta %.6f -ln L %.9f (start %.6f, grid %.9f at %.6f "
                   "%.6f)\n",
                   s, f.theta, f.beta, f.nll, start, gmin, gt, gb);
            CHECK_ABS(f.nll, nll_at(sx, sn, sz, m, f.theta, f.beta), 1e-10);
            CHECK(f.nll <= start + 1e-9);
            CHECK(f.nll <= gbest + 1e-9);
            CHECK(f.nll <= gmin + 1e-9);
            CHECK_REL(f.theta, gt, 1e-5);
            CHECK_REL(f.beta, gb, 1e-5);
        }
    }

    /* stripes all 0 or all 1 beside overlapping partial ones: a finite fit */
    int z2[] = {0, 0, 5, 20, 30, 40, 40, 40};
    CHECK(sl_fragility_fit(x, n, z2, 8, &f, &e) == 0 && f.status == SL_FIT_OK);
    {
        /* the grid search's minimum (was: theta in (0.4, 0.7), beta in (0,
         * 0.5)); 1e-5 as for the sparse data above */
        double gt, gb, gbest, gmin = grid_min(x, n, z2, 8, &gt, &gb, &gbest);
        CHECK(f.nll <= gmin + 1e-9);
        CHECK_REL(f.theta, gt, 1e-5);
        CHECK_REL(f.beta, gb, 1e-5);
    }
    /* no transition: reported, not iterated to divergence */
    int z0[] = {0, 0, 0, 0, 0, 0, 0, 0}, z1[] = {40, 40, 40, 40, 40, 40, 40, 40};
    int zs[] = {0, 0, 0, 40, 40, 40, 40, 40};
    CHECK(sl_fragility_fit(x, n, z0, 8, &f, &e) == 0 && f.status == SL_FIT_NONE_EXCEED);
    CHECK(sl_fragility_fit(x, n, z1, 8, &f, &e) == 0 && f.status == SL_FIT_ALL_EXCEED);
    CHECK(sl_fragility_fit(x, n, zs, 8, &f, &e) == 0 && f.status == SL_FIT_SEPARATED);
    /* theta in the gap, at its middle in ln x (was: in (0.4, 0.6)); 1e-12:
     * exp(log) rounding */
    CHECK_REL(f.theta, sqrt(0.4 * 0.6), 1e-12);
    /* quasi-separation: zeros below, ones above, mixed at one level only */
    int zq[] = {0, 0, 0, 0, 10, 40, 40, 40};
    CHECK(sl_fragility_fit(x, n, zq, 8, &f, &e) == 0 && f.status == SL_FIT_SEPARATED);
    CHECK_REL(f.theta, 0.7, 1e-12);
    int bad[] = {0, 0, 0, 50, 0, 0, 0, 0};
    CHECK(sl_fragility_fit(x, n, bad, 8, &f, &e) < 0);
    return check_done("test_fragility");
}
