/* drive.h — the input a run was driven with, and the achieved table motion
 * checked against it (issue 13's spectrum_off_target). */
#ifndef SL_LAB_DRIVE_H
#define SL_LAB_DRIVE_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;
struct sl_reduction;
struct sl_store;

/* The achieved table motion against the input it was driven with: the
 * 5 %-damped pseudo-acceleration spectrum of the run's table_h channel (its
 * pre-event offset off) and of its input scaled to the target HPGA, at
 * SL_LAB_CHECK_NP periods log-spaced over 0.1-2 s, both with SIMQKE's
 * sub-steps (h/T <= 0.1) and two periods of free vibration after the
 * motion, so that like is divided by like. A ratio beyond
 * +-SL_LAB_SPECTRUM_TOL at any period flags spectrum_off_target.
 *
 * The input is the driver's own (sim: its motion= record or drive= file),
 * else the drive file written for the run's planned run (plan_drive), else
 * the stored motion named as the run's record (a motion's name, a
 * one-motion set's, or a plan's SET/MOTION). */
#define SL_LAB_CHECK_NP 14
#define SL_LAB_SPECTRUM_TOL 0.20
struct sl_lab_drive {
    int known;                       /* an input to compare with */
    char what[4200];                 /* which input; why none, where a run names one; "" */
    double psa_ms2[SL_LAB_CHECK_NP]; /* the input's, scaled to the target */
};
/* The run's input: 0 (known or not: an input that cannot be read is "not
 * compared" with the reason in what), -1 only on a store error. */
int sl_lab_drive_resolve(struct sl_store *st, const char *driver_uri, const char *record_name,
                         double target_hpga_g, int64_t plan_run_id, struct sl_lab_drive *d,
                         struct sl_err *err);
/* the check into red (its spectrum fields and flag), from the run's
 * table_h as the reducer kept it; nothing when the input is not known
 * or the reduction refused HPGA */
void sl_lab_drive_judge(const struct sl_lab_drive *d, const double *table_h, size_t n,
                        double rate_hz, struct sl_reduction *red);

#endif
