/* fragility.h — lognormal fragility curves fitted by maximum likelihood
 * (Baker 2015, "Efficient analytical fragility function fitting using
 * dynamic structural analysis", Earthquake Spectra 31(1)).
 *
 * At intensity levels x_j (here HPGA) with n_j trials and z_j exceedances,
 * P(exceed | x) = Phi(ln(x / theta) / beta) and the likelihood is binomial.
 * That is a probit model in ln x, fitted by Fisher scoring with
 * step-halving. Stripes that are all 0 or all 1 are data like any other;
 * data with no transition at all (every trial below, or every trial above,
 * or a clean separation) has no finite maximum and is reported as such.
 * Intervals: a seeded bootstrap, resampling each stripe binomially. Pure. */
#ifndef SL_FRAGILITY_H
#define SL_FRAGILITY_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;

enum sl_fit_status {
    SL_FIT_OK = 0,
    SL_FIT_NONE_EXCEED = 1, /* no exceedance anywhere: theta above the data */
    SL_FIT_ALL_EXCEED = 2,  /* every trial exceeds: theta below the data */
    SL_FIT_SEPARATED = 3,   /* zeros then ones, meeting at one level at most: beta -> 0 */
};

struct sl_fragility {
    enum sl_fit_status status;
    double theta, beta;                          /* NAN unless SL_FIT_OK */
    double nll;                                  /* -ln L with the binomial coefficients */
    double theta_lo, theta_hi, beta_lo, beta_hi; /* 90 % bootstrap, NAN if not run */
    /* no transition: where the step lies, in x's units. NONE_EXCEED: above
     * step_lo (the highest level); ALL_EXCEED: below step_hi (the lowest);
     * SEPARATED: between the highest level with a trial below and the
     * lowest with one above (equal at quasi-separation). NAN otherwise. */
    double step_lo, step_hi;
};

/* Fragility data at one k and threshold: at each HPGA level (g), the trials
 * and how many of them slid beyond the threshold (Baker's stripes). */
struct sl_stripes {
    double *hpga_g;
    int *n, *n_exceed;
    size_t m;
};
void sl_stripes_free(struct sl_stripes *s);

int sl_fragility_fit(const double *x, const int *n, const int *z, size_t m, struct sl_fragility *f,
                     struct sl_err *err);
/* fit, then B bootstrap fits with the seed; 5th and 95th percentiles */
int sl_fragility_fit_boot(const double *x, const int *n, const int *z, size_t m, int B,
                          uint64_t seed, struct sl_fragility *f, struct sl_err *err);
/* the same, and the fitted curve's pointwise 90 % band over those
 * resamples: at each at[i] (x's units) the 5th and 95th percentiles of the
 * resampled fits' P(exceed | at[i]) in lo[i], hi[i] (NAN where the fit or
 * too few resamples are not finite) */
int sl_fragility_fit_band(const double *x, const int *n, const int *z, size_t m, int B,
                          uint64_t seed, struct sl_fragility *f, const double *at, size_t nat,
                          double *lo, double *hi, struct sl_err *err);

/* the 90 % Wilson score interval of z exceedances in n trials (Wilson
 * 1927): the p whose score test at z_0.95 = 1.6449 accepts z / n; n 0:
 * [0, 1] */
void sl_wilson90(int z, int n, double *lo, double *hi);

/* Do two sets of stripes (experiment and model) share one lognormal
 * fragility? The likelihood-ratio test of one fit to both pooled against a
 * fit to each: LR = 2 (nll_pooled - nll_a - nll_b), chi-squared with 2
 * degrees of freedom under the shared curve, whose survival is exactly
 * exp(-LR / 2). Made only when all three fits have a finite maximum
 * (status SL_FIT_OK each); otherwise lr and p are NAN and the statuses say
 * why (a separated or no-transition set is reported by its status, not as
 * a number). */
struct sl_fragility_lr {
    struct sl_fragility a, b, pooled;
    double lr, p;
};
int sl_fragility_lr_test(const double *xa, const int *na, const int *za, size_t ma,
                         const double *xb, const int *nb, const int *zb, size_t mb,
                         struct sl_fragility_lr *t, struct sl_err *err);

#endif
