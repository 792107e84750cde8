/* friction.c — the report's friction tests (see friction.h). */
#include "friction.h"

#include <math.h>
#include <string.h>

#include "err.h"
#include "units.h"

const char *sl_friction_method_name(enum sl_friction_method m)
{
    return m == SL_FRICTION_PULL ? "pull" : m == SL_FRICTION_TILT ? "tilt" : NULL;
}

int sl_friction_pull(double force_n, double normal_n, double *mu_s, struct sl_err *err)
{
    if (!(normal_n > 0))
        return sl_err_set(err, "the normal force must be > 0 N (got %g)", normal_n);
    if (!(force_n >= 0))
        return sl_err_set(err, "the pulling force must be >= 0 N (got %g)", force_n);
    *mu_s = force_n / normal_n; /* eq. 3.1 */
    return 0;
}

int sl_friction_tilt(double angle_deg, double *mu_s, struct sl_err *err)
{
    if (!(angle_deg >= 0 && angle_deg < 90))
        return sl_err_set(err, "the angle must be in [0, 90) degrees (got %g)", angle_deg);
    *mu_s = tan(angle_deg * SL_PI / 180.0); /* eq. 3.2 */
    return 0;
}

int sl_friction_estimate(const int n[SL_FRICTION_METHODS], const double mean[SL_FRICTION_METHODS],
                         double scale, struct sl_friction_estimate *fe, struct sl_err *err)
{
    memset(fe, 0, sizeof *fe);
    fe->scale = scale;
    double sum = 0;
    int nm = 0;
    for (int m = 0; m < SL_FRICTION_METHODS; m++) {
        fe->n[m] = n[m];
        if (n[m] > 0) {
            fe->mu_s_method[m] = mean[m];
            sum += mean[m];
            nm++;
        }
    }
    if (!nm)
        return sl_err_set(err, "no friction tests");
    fe->mu_s = sum / nm; /* §3.2.3: the mean of the method means */
    fe->mu_d = scale * fe->mu_s;
    return 0;
}
