/* friction.h — static friction from the report's two tests and the dynamic
 * friction the model is run at (§3.2).
 *
 *  - pulling: mu_s = F / N (eq. 3.1), F the force that starts the block
 *    sliding, N its weight;
 *  - tilting: mu_s = tan(theta) (eq. 3.2), theta the angle at which it
 *    starts to slide;
 *  - the estimate: mu_s is the mean of the method means (§3.2.3), and
 *    mu_d = scale x mu_s, the report's scale being 0.7 (paper.h).
 * Pure. */
#ifndef SL_FRICTION_H
#define SL_FRICTION_H

struct sl_err;

enum sl_friction_method { SL_FRICTION_PULL = 0, SL_FRICTION_TILT = 1, SL_FRICTION_METHODS = 2 };

/* "pull" or "tilt"; NULL for an out-of-range method */
const char *sl_friction_method_name(enum sl_friction_method m);

/* One test's mu_s. Pulling takes force_n >= 0 and normal_n > 0, tilting an
 * angle in [0, 90) degrees; otherwise -1 with the message naming the value. */
int sl_friction_pull(double force_n, double normal_n, double *mu_s, struct sl_err *err);
int sl_friction_tilt(double angle_deg, double *mu_s, struct sl_err *err);

struct sl_friction_estimate {
    int n[SL_FRICTION_METHODS];              /* tests per method */
    double mu_s_method[SL_FRICTION_METHODS]; /* each method's mean mu_s */
    double mu_s;                             /* the mean of the method means */
    double scale;                            /* mu_d / mu_s */
    double mu_d;
};

/* From each method's count and mean (a method with n = 0 does not count);
 * -1 when no method has a test. */
int sl_friction_estimate(const int n[SL_FRICTION_METHODS], const double mean[SL_FRICTION_METHODS],
                         double scale, struct sl_friction_estimate *fe, struct sl_err *err);

#endif
