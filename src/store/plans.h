/* plans.h — run plans in the store (schema 012): a named list of planned
 * runs, each a stored motion at a target HPGA and k, with its repetition.
 * The conventions are store.h's. */
#ifndef SL_STORE_PLANS_H
#define SL_STORE_PLANS_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;
struct sl_store;

struct sl_plan_row {
    char *record; /* "SET", or "SET/MOTION" */
    int64_t motion_id;
    double hpga_g, k;
    long rep;
    char **notes; /* one per note column ("" none); NULL without columns */
};
/* A plan: its planned runs in order, and the names of its note columns. */
struct sl_plan {
    size_t n, ncols;
    struct sl_plan_row *row;
    char **col;
};
void sl_plan_free(struct sl_plan *p);

/* A new plan, in one transaction: -1 (nothing stored) when a plan of that
 * name exists. */
int sl_store_plan_save(struct sl_store *st, const char *name, const struct sl_plan *p,
                       int64_t *plan_id, struct sl_err *err);
/* A plan: 1, 0 when there is no such plan. */
int sl_store_plan_load(struct sl_store *st, const char *name, struct sl_plan *p,
                       struct sl_err *err);

struct sl_plan_summary {
    int64_t plan_id;
    char *name, *created_at;
    size_t runs, cells, records;
};
int sl_store_plans_list(struct sl_store *st, struct sl_plan_summary **plans, size_t *n,
                        struct sl_err *err);
void sl_plan_summaries_free(struct sl_plan_summary *plans, size_t n);

/* A planned run's state (the plan_run_status view): its attempts, the
 * accepted one (the latest that counts) and the latest, with that run's
 * status, flags, why it does not count, and achieved HPGA and k. */
struct sl_plan_run_state {
    int64_t plan_run_id;
    size_t idx;
    char *record;
    double hpga_g, k;
    long rep;
    long attempts;
    int64_t accepted_run_id, last_run_id;      /* 0: none */
    char *last_status, *last_flags, *last_why; /* "" none */
    double hpga_achieved_g, k_achieved;        /* the accepted run's, else NAN */
};
void sl_plan_states_free(struct sl_plan_run_state *s, size_t n);
/* every planned run of a plan, in order: 1, 0 when there is no such plan */
int sl_store_plan_status(struct sl_store *st, const char *name, struct sl_plan_run_state **s,
                         size_t *n, struct sl_err *err);
/* one planned run by its id, and its plan's name (malloc'd): 1, 0 none */
int sl_store_plan_run_state(struct sl_store *st, int64_t plan_run_id,
                            struct sl_plan_run_state *state, char **plan, struct sl_err *err);

/* The drive file written for a planned run (schema 014), the latest. */
struct sl_plan_drive {
    int64_t plan_run_id;
    const char *csv_path, *wav_path, *table_file; /* absolute; table "" none */
    double rate_hz;
    size_t samples;
    double peak_disp_m, peak_vel_ms, peak_acc_h_g, peak_acc_v_g;
    double v_end_raw_ms, d_end_raw_m;
};
/* noted, replacing the planned run's earlier one */
int sl_store_plan_drive_save(struct sl_store *st, const struct sl_plan_drive *d,
                             struct sl_err *err);
/* its WAV's path (malloc'd) in *wav_path: 1, 0 when none was written */
int sl_store_plan_drive_wav(struct sl_store *st, int64_t plan_run_id, char **wav_path,
                            struct sl_err *err);

#endif
