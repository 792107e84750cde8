/* slide.h — one record through the exact sliding solver (model/solver.h):
 * read, scaled to a peak if asked, checked against Table 1.1 for rocking
 * and jumping, solved, and its history written as CSV when asked:
 * time_s,floor_acc_ms2,block_abs_acc_ms2,rel_disp_m,rel_vel_ms. */
#ifndef SL_LAB_SLIDE_H
#define SL_LAB_SLIDE_H

#include <stddef.h>

#include "model/err.h"
#include "model/solver.h"

struct sl_lab_slide {
    const char *record; /* a file of formats/record.h's layouts */
    double dt_s;        /* <= 0 or NAN: not given */
    const char *unit;   /* "g" or "m/s2" */
    double hpga_g;      /* NAN: the record as it is; else its peak */
    struct sl_slide_params p;
    double b_over_h;         /* INFINITY: no rocking check */
    const char *history_csv; /* NULL: none */
    int inverse;             /* the record turned over (SLAMMER's inverse) */
    /* the floor's vertical, a record of the same layout, samples and step
     * (scaled with the horizontal, never turned over); NULL: k times the
     * horizontal (p.k), else p.k must be 0 */
    const char *vertical;
};

struct sl_lab_slid {
    size_t n;
    double dt_s, peak_g; /* after scaling */
    int motion;          /* Table 1.1's SL_MOTION_* bits */
    struct sl_slide_result r;
};

/* out->motion is set as soon as the record is read, even when -1 follows */
int sl_lab_slide(const struct sl_lab_slide *s, struct sl_lab_slid *out, struct sl_err *err);

#endif
