/* drivefiles.h — a planned run's drive signal: its stored motion
 * resampled to the table controller's rate (libsoxr), baseline-corrected
 * (model/baseline.h) and scaled so its horizontal peak is the HPGA, the
 * vertical k times it sample by sample; integrated to velocity and
 * displacement, checked against the table's limits (formats/table.h), and
 * written as a drive file (formats/drivefile.h), where the store notes it
 * (plan_drive, schema 014) for 'plan next' and the spectrum check. */
#ifndef SL_LAB_DRIVEFILES_H
#define SL_LAB_DRIVEFILES_H

#include <stddef.h>
#include <stdint.h>

#include "formats/drivefile.h"
#include "model/baseline.h"

struct sl_err;
struct sl_store;
struct sl_table;

#define SL_LAB_TAPER_S 1.0 /* the default cosine taper at either end */

struct sl_lab_drive_opts {
    const struct sl_table *table; /* NULL: no limits, the record's own rate */
    const char *table_path;       /* for the files' headers ("" none) */
    double taper_s;
    double mass_kg; /* the specimen on the table; NAN: the payload not checked */
};

/* One planned run's drive, made in memory: its signals, the correction,
 * its peaks (SI) and, when it exceeds a limit, why (else ""). */
struct sl_lab_drive_made {
    struct sl_drive_signal s;
    struct sl_baseline_report corr;
    double peak_disp_h_m, peak_vel_h_ms, peak_acc_h_ms2;
    double peak_disp_v_m, peak_vel_v_ms, peak_acc_v_ms2;
    char refused[512];
};
void sl_lab_drive_made_free(struct sl_lab_drive_made *m);
/* planned run r's drive made from its motion mo and checked (o->table not
 * NULL): 0, or -1 with err set */
struct sl_motion;
struct sl_plan_run_state;
int sl_lab_drive_make(const struct sl_motion *mo, const struct sl_plan_run_state *r,
                      const struct sl_lab_drive_opts *o, struct sl_lab_drive_made *out,
                      struct sl_err *err);

/* A plan's drives: for every planned run (plan_run_id 0) or one, made and
 * checked; when every one is within the limits and out_dir is not NULL,
 * written there as PLAN-runNNNN.csv and .wav (the folder made if need
 * be) and noted in the store. Nothing is written when any run is refused:
 * *refused says how many, and each refusal is a line in why (malloc'd),
 * "planned run 17 (Kobe, 0.7 g, k 1/2): displacement 0.31 m exceeds the
 * stroke +-0.15 m". */
struct sl_lab_drives {
    size_t runs, written, refused;
    char *why;         /* "" none */
    int bad;           /* 1: no such plan or planned run (a usage error) */
    double max_disp_m; /* the largest horizontal displacement and */
    double max_vel_ms; /* velocity over the runs */
    char *csv, *wav;   /* the last files written (malloc'd; NULL none) */
};
void sl_lab_drives_free(struct sl_lab_drives *d);
int sl_lab_drives(struct sl_store *st, const char *plan, int64_t plan_run_id,
                  const struct sl_lab_drive_opts *o, const char *out_dir, struct sl_lab_drives *out,
                  struct sl_err *err);

#endif
