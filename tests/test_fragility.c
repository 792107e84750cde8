/* test_fragility.c — the lognormal MLE against Baker's (2015) published
 * example, the degenerate cases, and the bootstrap. */
#include "check.h"
#include "model/err.h"
#include "model/fragility.h"

int main(void)
{
    /* Baker 2015: IM 0.2 ... 1.0, 40 records each, 0 0 0 4 6 13 12 16 exceed:
     * theta = 1.0761, beta = 0.4292, -ln L = 10.7977 */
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
    /* stripes all 0 or all 1 beside overlapping partial ones: a finite fit */
    int z2[] = {0, 0, 5, 20, 30, 40, 40, 40};
    CHECK(sl_fragility_fit(x, n, z2, 8, &f, &e) == 0 && f.status == SL_FIT_OK);
    CHECK(f.theta > 0.4 && f.theta < 0.7 && f.beta > 0 && f.beta < 0.5);
    /* no transition: reported, not iterated to divergence */
    int z0[] = {0, 0, 0, 0, 0, 0, 0, 0}, z1[] = {40, 40, 40, 40, 40, 40, 40, 40};
    int zs[] = {0, 0, 0, 40, 40, 40, 40, 40};
    CHECK(sl_fragility_fit(x, n, z0, 8, &f, &e) == 0 && f.status == SL_FIT_NONE_EXCEED);
    CHECK(sl_fragility_fit(x, n, z1, 8, &f, &e) == 0 && f.status == SL_FIT_ALL_EXCEED);
    CHECK(sl_fragility_fit(x, n, zs, 8, &f, &e) == 0 && f.status == SL_FIT_SEPARATED);
    CHECK(f.theta > 0.4 && f.theta < 0.6);
    /* quasi-separation: zeros below, ones above, mixed at one level only */
    int zq[] = {0, 0, 0, 0, 10, 40, 40, 40};
    CHECK(sl_fragility_fit(x, n, zq, 8, &f, &e) == 0 && f.status == SL_FIT_SEPARATED);
    CHECK_REL(f.theta, 0.7, 1e-12);
    int bad[] = {0, 0, 0, 50, 0, 0, 0, 0};
    CHECK(sl_fragility_fit(x, n, bad, 8, &f, &e) < 0);
    return check_done("test_fragility");
}
