/* nehrp.h — the NEHRP 1997 general-procedure design spectrum (report §2.4.2).
 *
 * Site coefficients Fa and Fv from Tables 2.1 and 2.2 with straight-line
 * interpolation in Ss and S1; SMS = Fa Ss, SM1 = Fv S1 (eq. 2.15-2.16);
 * SDS = 2/3 SMS, SD1 = 2/3 SM1 (eq. 2.17-2.18); Sa(T) by eq. 2.19, the
 * plateau, and eq. 2.20. Site class F, and class E where the table says
 * "a", need a site-specific study and are refused. Pure. */
#ifndef SL_NEHRP_H
#define SL_NEHRP_H

struct sl_err;

struct sl_nehrp {
    char site;       /* 'A'..'E' */
    double ss, s1;   /* mapped MCE accelerations, g */
    double fa, fv;   /* site coefficients */
    double sms, sm1; /* g */
    double sds, sd1; /* g */
    double t0, ts;   /* s */
};

int sl_nehrp_init(struct sl_nehrp *d, char site, double ss, double s1, struct sl_err *err);

/* Design spectral acceleration at period T (s), in g. */
double sl_nehrp_sa_g(const struct sl_nehrp *d, double period_s);

/* The same in m/s², in the form SIMQKE's target callback takes (ctx: a
 * struct sl_nehrp). */
double sl_nehrp_target_ms2(double period_s, const void *ctx);

#endif
