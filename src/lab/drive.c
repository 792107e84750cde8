/* drive.c — a run's input and the achieved spectrum against it (drive.h). */
#include "drive.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drivers/driver.h"
#include "formats/drivefile.h"
#include "formats/record.h"
#include "model/err.h"
#include "model/spectrum.h"
#include "model/units.h"
#include "reduce/reduce.h"
#include "store/motions.h"
#include "store/plans.h"

/* what into d, cut short if it must be (a path is at most 4095 bytes) */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void
say(struct sl_lab_drive *d, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->what, sizeof d->what, fmt, ap);
    va_end(ap);
}

static void check_periods(double *T)
{
    for (size_t i = 0; i < SL_LAB_CHECK_NP; i++)
        T[i] = 0.1 * pow(20.0, (double)i / (SL_LAB_CHECK_NP - 1));
}

/* the check's spectrum of acc, scaled so its peak is peak_ms2 (0: as is) */
static int check_psa(const double *acc, size_t n, double dt, double peak_ms2, double *psa,
                     struct sl_err *err)
{
    double T[SL_LAB_CHECK_NP], top = 0.0;
    check_periods(T);
    for (size_t i = 0; i < n; i++)
        top = fabs(acc[i]) > top ? fabs(acc[i]) : top;
    if (!(top > 0.0))
        return sl_err_set(err, "the motion is all zero");
    if (sl_response_spectrum_h(acc, n, dt, T, SL_LAB_CHECK_NP, 0.05, 2.0, 0.1, psa, NULL, err) < 0)
        return -1;
    double f = peak_ms2 > 0.0 ? peak_ms2 / top : 1.0;
    for (size_t i = 0; i < SL_LAB_CHECK_NP; i++)
        psa[i] *= f;
    return 0;
}

/* a drive file's horizontal as the input: 1 compared, 0 not (why says) */
static int drive_file_psa(const char *path, double peak, struct sl_lab_drive *d, struct sl_err *why)
{
    struct sl_drive_loaded dl;
    if (sl_drivefile_read(path, &dl, why) < 0)
        return 0;
    int ok = check_psa(dl.s.acc_h_ms2, dl.s.n, 1.0 / dl.s.rate_hz, peak, d->psa_ms2, why) == 0;
    sl_drive_loaded_free(&dl);
    return ok;
}

int sl_lab_drive_resolve(struct sl_store *st, const char *driver_uri, const char *record_name,
                         double target_hpga_g, int64_t plan_run_id, struct sl_lab_drive *d,
                         struct sl_err *err)
{
    memset(d, 0, sizeof *d);
    struct sl_drive_input in;
    struct sl_err why = {0};
    int got = driver_uri ? sl_driver_input(driver_uri, &in, &why) : 0;
    int named = record_name && *record_name;
    char *planned = NULL;
    if (got <= 0 && plan_run_id && sl_store_plan_drive_wav(st, plan_run_id, &planned, err) < 0)
        return -1;
    if (got <= 0 && !named && !planned)
        return 0;
    if (!(target_hpga_g > 0.0)) {
        say(d, "not compared: the run has no target HPGA");
        free(planned);
        return 0;
    }
    double peak = target_hpga_g * SL_G;
    if (got <= 0 && planned) { /* the planned run's drive file */
        d->known = drive_file_psa(planned, peak, d, &why);
        say(d, "%sthe drive file %s%s%s", d->known ? "" : "not compared: ", planned,
            d->known ? "" : ": ", d->known ? "" : why.msg);
        free(planned);
        return 0;
    }
    if (got > 0 && in.drive_file) {
        d->known = drive_file_psa(in.path, peak, d, &why);
        say(d, "%sthe driver's drive file %s%s%s", d->known ? "" : "not compared: ", in.path,
            d->known ? "" : ": ", d->known ? "" : why.msg);
        return 0;
    }
    if (got > 0) {
        struct sl_record r;
        int ok = sl_record_read(in.path, in.dt_s, *in.unit ? in.unit : NULL, &r, &why) == 0;
        if (ok) {
            ok = check_psa(r.acc_ms2, r.n, r.dt_s, peak, d->psa_ms2, &why) == 0;
            sl_record_free(&r);
        }
        say(d, "%sthe driver's motion %s%s%s", ok ? "" : "not compared: ", in.path, ok ? "" : ": ",
            ok ? "" : why.msg);
        d->known = ok;
        return 0;
    }
    if (got < 0) {
        say(d, "not compared: %s", why.msg);
        return 0;
    }
    struct sl_motion_list ml;
    int found = sl_store_motion_named(st, record_name, &ml, &why);
    if (found < 0 && !strstr(why.msg, "more than one set"))
        return sl_err_set(err, "%s", why.msg);
    if (found == 1) {
        d->known = check_psa(ml.m[0].acc_ms2, ml.m[0].n, ml.m[0].dt_s, peak, d->psa_ms2, &why) == 0;
        sl_motion_list_free(&ml);
    } else if (found == 0 && strchr(record_name, '/')) { /* a plan's SET/MOTION */
        struct sl_motion m;
        int64_t id;
        struct sl_err no;
        int got = sl_store_motion_ref(st, record_name, &id, &m, &no);
        if (got < 0)
            return sl_err_set(err, "%s", no.msg);
        if (got == 1) {
            found = 1;
            d->known = check_psa(m.acc_ms2, m.n, m.dt_s, peak, d->psa_ms2, &why) == 0;
            free(m.name);
            free(m.source);
            free(m.acc_ms2);
        }
    }
    if (d->known)
        say(d, "the stored motion '%s'", record_name);
    else if (found == 0)
        snprintf(d->what, sizeof d->what,
                 "not compared: no stored motion '%s', and the driver plays none", record_name);
    else
        say(d, "not compared: %s", why.msg);
    return 0;
}

void sl_lab_drive_judge(const struct sl_lab_drive *d, const double *table_h, size_t n,
                        double rate_hz, struct sl_reduction *red)
{
    snprintf(red->spectrum_input, sizeof red->spectrum_input, "%s", d->what);
    if (!d->known || !table_h || n < 2 || !isfinite(red->hpga_ms2))
        return;
    double psa[SL_LAB_CHECK_NP];
    struct sl_err why;
    if (check_psa(table_h, n, 1.0 / rate_hz, 0.0, psa, &why) < 0)
        return;
    double sum = 0.0, lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < SL_LAB_CHECK_NP; i++) {
        double q = psa[i] / d->psa_ms2[i];
        sum += q;
        lo = q < lo ? q : lo;
        hi = q > hi ? q : hi;
    }
    red->spectrum_ratio_mean = sum / SL_LAB_CHECK_NP;
    red->spectrum_ratio_min = lo;
    red->spectrum_ratio_max = hi;
    if (lo < 1.0 - SL_LAB_SPECTRUM_TOL || hi > 1.0 + SL_LAB_SPECTRUM_TOL)
        sl_reduction_flag(red, "spectrum_off_target", NULL);
}
