/* spectrum.h — response spectra of any motion a lab has: a record file, a
 * stored motion, a motion set (each motion, or their mean and standard
 * deviation) or a recorded run's channel, at any damping, with the NEHRP
 * 1997 target beside. The peak between samples is converged to 0.1 %
 * (model/spectrum.h, SL_SPECTRUM_FINE). */
#ifndef SL_LAB_SPECTRUM_H
#define SL_LAB_SPECTRUM_H

#include <stddef.h>
#include <stdint.h>

#include "model/err.h"

struct sl_store;

struct sl_lab_spectrum_req {
    /* exactly one source: */
    const char *file; /* a record file, read as slide reads it (dt_s, unit) */
    double dt_s;
    const char *unit;
    const char *motion; /* a stored motion's name (in set, when given) */
    const char *set;    /* a stored set: every motion, or with mean their mean */
    int mean;
    int64_t run_id; /* a run's channel, in physical units */
    const char *channel;
    double damping; /* 0.05 */
    const double *periods_s;
    size_t np;
    int target; /* add the NEHRP 1997 target: the set's, else the report's */
};

/* Per motion (one, or each of a set), or one row of the mean: at each
 * period the pseudo-acceleration w^2 SD (m/s2) and SD (m); with the mean,
 * psa_sd the standard deviation of psa over the set's motions. */
struct sl_lab_spectrum {
    size_t nm, np;
    char **name;      /* nm names */
    double *psa, *sd; /* nm x np, motion-major */
    double *psa_sd;   /* np, with the mean; else NULL */
    double *target_g; /* np, with the target; else NULL */
    char site;
};
int sl_lab_spectrum(struct sl_store *st, const struct sl_lab_spectrum_req *q,
                    struct sl_lab_spectrum *out, struct sl_err *err);
void sl_lab_spectrum_free(struct sl_lab_spectrum *s);

#endif
