/* baseline.h — a drive signal the table can play: velocity and displacement
 * that start and end at zero.
 *
 * The method (sl_baseline_correct), in three steps on the acceleration:
 *  1. SIMQKE's least-squares quadratic baseline (simqke.h: the report's
 *     listing), which takes the trend in t, t^2, t^3 out of the velocity;
 *  2. a cosine (Hann) taper over taper_s at either end, so the command
 *     starts and ends at rest (taper_s is cut to a tenth of the record);
 *  3. two end terms, alpha sin(pi t / T) + beta sin(2 pi t / T), solved so
 *     that the velocity and displacement at the end are zero as
 *     sl_integrate computes them (to rounding); both vanish at the ends,
 *     so the acceleration still starts and ends at zero.
 * Every step is linear in the acceleration, so a correction and then a
 * scaling is the scaling and then the correction.
 *
 * Pure: no I/O, no globals; acc is changed in place. */
#ifndef SL_BASELINE_H
#define SL_BASELINE_H

#include <stddef.h>

struct sl_err;

/* the method, as a drive file's header states it */
#define SL_BASELINE_METHOD                                                                         \
    "SIMQKE least-squares quadratic baseline, cosine taper at both ends, then "                    \
    "a sin(pi t/T) + b sin(2 pi t/T) fitted so the end velocity and displacement are zero"

/* What the correction did: the velocity (m/s) and displacement (m) at the
 * end before (the record as given) and after, the taper used, the end
 * terms' amplitudes (m/s²). */
struct sl_baseline_report {
    double taper_s;
    double v_end_before_ms, d_end_before_m;
    double v_end_after_ms, d_end_after_m;
    double alpha_ms2, beta_ms2;
};

/* Velocity by the trapezoid rule and displacement exact for an
 * acceleration linear between samples, both from rest (either may be
 * NULL); n >= 1. */
void sl_integrate(const double *acc, size_t n, double dt, double *vel, double *disp);
/* The cosine taper alone (the first and last taper_s, cut to n/10 samples). */
void sl_taper_cosine(double *acc, size_t n, double dt, double taper_s);
/* The three steps on acc[0..n-1] (n >= 16, dt > 0, taper_s >= 0, every
 * sample finite): 0, or -1 with err set. */
int sl_baseline_correct(double *acc, size_t n, double dt, double taper_s,
                        struct sl_baseline_report *rep, struct sl_err *err);
/* Step 3 alone (the end terms' amplitudes out): for a corrected signal
 * resampled, whose ends the resampling moved by a little. */
int sl_baseline_ends(double *acc, size_t n, double dt, double *alpha_ms2, double *beta_ms2,
                     struct sl_err *err);

#endif
