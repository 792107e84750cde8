/* nehrp.c — NEHRP 1997 general procedure (see nehrp.h). */
#include "nehrp.h"

#include <ctype.h>
#include <math.h>

#include "err.h"
#include "units.h"

/* Table 2.1: Fa at Ss <= 0.25, 0.50, 0.75, 1.00, >= 1.25. NAN = site-specific. */
static const double fa_tab[5][5] = {
    {0.8, 0.8, 0.8, 0.8, 0.8}, /* A */
    {1.0, 1.0, 1.0, 1.0, 1.0}, /* B */
    {1.2, 1.2, 1.1, 1.0, 1.0}, /* C */
    {1.6, 1.4, 1.2, 1.1, 1.0}, /* D */
    {2.5, 1.7, 1.2, 0.9, NAN}, /* E */
};
/* Table 2.2: Fv at S1 <= 0.1, 0.2, 0.3, 0.4, >= 0.5. */
static const double fv_tab[5][5] = {
    {0.8, 0.8, 0.8, 0.8, 0.8}, /* A */
    {1.0, 1.0, 1.0, 1.0, 1.0}, /* B */
    {1.7, 1.6, 1.5, 1.4, 1.3}, /* C */
    {2.4, 2.0, 1.8, 1.6, 1.5}, /* D */
    {3.5, 3.2, 2.8, 2.4, NAN}, /* E */
};

/* Straight-line interpolation in a row tabulated at x0, x0+dx, ..., held
 * constant outside. NAN when the value depends on a site-specific entry. */
static double interp(const double *row, double x0, double dx, double x)
{
    double u = (x - x0) / dx, iu = round(u);
    /* a tabulated column, up to the rounding of (x - x0) / dx: S1 = 0.4 gives
     * u = 3.0000000000000004, which would mix in the next (site-specific) entry */
    if (fabs(u - iu) < 1e-9)
        u = iu;
    if (u <= 0.0)
        return row[0];
    if (u >= 4.0)
        return row[4];
    int i = (int)floor(u);
    double f = u - i;
    if (f == 0.0)
        return row[i];
    return row[i] + f * (row[i + 1] - row[i]);
}

int sl_nehrp_init(struct sl_nehrp *d, char site, double ss, double s1, struct sl_err *err)
{
    int c = toupper((unsigned char)site);
    if (c == 'F')
        return sl_err_set(err, "site class F needs a site-specific geotechnical investigation "
                               "and dynamic site response analysis (NEHRP 1997 Sec. 4.1.2.1)");
    if (c < 'A' || c > 'E')
        return sl_err_set(err, "site class must be one of A-F (got '%c')", site);
    if (!(ss > 0.0) || !isfinite(ss) || !(s1 > 0.0) || !isfinite(s1))
        return sl_err_set(err, "Ss and S1 must be > 0 (got Ss %g, S1 %g)", ss, s1);
    d->site = (char)c;
    d->ss = ss;
    d->s1 = s1;
    d->fa = interp(fa_tab[c - 'A'], 0.25, 0.25, ss);
    d->fv = interp(fv_tab[c - 'A'], 0.1, 0.1, s1);
    if (isnan(d->fa) || isnan(d->fv))
        return sl_err_set(err,
                          "site class %c with Ss %g, S1 %g needs a site-specific study "
                          "(Tables 2.1-2.2, note a)",
                          c, ss, s1);
    d->sms = d->fa * ss;
    d->sm1 = d->fv * s1;
    d->sds = 2.0 / 3.0 * d->sms;
    d->sd1 = 2.0 / 3.0 * d->sm1;
    d->t0 = 0.2 * d->sd1 / d->sds;
    d->ts = d->sd1 / d->sds;
    return 0;
}

double sl_nehrp_sa_g(const struct sl_nehrp *d, double T)
{
    if (T <= d->t0)
        return 0.6 * d->sds / d->t0 * T + 0.4 * d->sds; /* eq. 2.19 */
    if (T <= d->ts)
        return d->sds;
    return d->sd1 / T; /* eq. 2.20 */
}

double sl_nehrp_target_ms2(double period_s, const void *ctx)
{
    return sl_nehrp_sa_g(ctx, period_s) * SL_G;
}
