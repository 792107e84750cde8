/* runs.h — shaking-table runs in the store: each run with its channels, its
 * file and how its recording ended, and its reduction. The conventions are
 * store.h's; values are SI (m, m/s²) and NAN where a column is empty. */
#ifndef SL_STORE_RUNS_H
#define SL_STORE_RUNS_H

#include <stddef.h>
#include <stdint.h>

#include "reduce/reduction.h"

struct sl_chanmap;
struct sl_err;
struct sl_store;

struct sl_run_timing;
struct sl_run_new {
    const char *label, *record_name; /* NULL: none */
    double target_hpga_g, target_k;  /* NAN: not given */
    long rep;                        /* < 0: not given */
    const char *surface;             /* NULL: 'default'; made when new */
    const char *driver_uri;
    double rate_hz;
    const char *channel_map; /* INI text */
    const char *out_dir;     /* an existing folder */
    /* a replay: the run it replays (0: none), its store, its file's SHA-256 */
    int64_t source_run_id;
    const char *source_store, *source_sha256;
    const struct sl_run_timing *timing; /* NULL: not known */
    int64_t plan_run_id;                /* the planned run it is an attempt at; 0: none */
};

/* The run (status "recording") and its channels in one transaction, inside
 * which create() makes the run's file OUT_DIR/run-NNNNNN-IDENTITY.wav (the
 * run id, the store's identity's first 8 digits), so that once the run is
 * seen its file exists; when create() fails nothing is kept. The path is
 * kept relative to the store's folder when the file is inside it, else
 * absolute. *path (malloc'd) is the path to open. */
int sl_store_run_begin(struct sl_store *st, const struct sl_run_new *r,
                       const struct sl_chanmap *map,
                       int (*create)(void *user, int64_t run_id, const char *path,
                                     struct sl_err *err),
                       void *user, int64_t *run_id, char **path, struct sl_err *err);
/* status: complete | interrupted | aborted | failed; sha256 and message may
 * be NULL */
int sl_store_run_end(struct sl_store *st, int64_t run_id, const char *status,
                     unsigned long long frames, const char *sha256, const char *message,
                     struct sl_err *err);
/* a run whose source could not be opened: failed, no frames and no file */
int sl_store_run_unstarted(struct sl_store *st, int64_t run_id, const char *message,
                           struct sl_err *err);

/* One run as the reduction and recovery need it. */
struct sl_run_info {
    int64_t run_id;
    char *status;
    char *file_path;                /* to open (sl_store_resolve); "" when it has none */
    char *sha256;                   /* its file's, when it ended; "" otherwise */
    char *driver_uri, *record_name; /* "" when not given */
    double target_hpga_g, target_k, marker_left_m, marker_right_m;
    int64_t plan_run_id; /* 0: none */
    char *surface;       /* its surface's name; "" when it has none */
};
int sl_store_run_get(struct sl_store *st, int64_t run_id, struct sl_run_info *ri,
                     struct sl_err *err);
void sl_run_info_free(struct sl_run_info *ri);

struct sl_run_ref {
    int64_t run_id;
    char *file_path;   /* to open (sl_store_resolve); "" when it has none */
    char *record_name; /* "" when not given */
};
void sl_run_refs_free(struct sl_run_ref *runs, size_t n);
/* the runs still marked recording */
int sl_store_runs_recording(struct sl_store *st, struct sl_run_ref **runs, size_t *n,
                            struct sl_err *err);
/* recording -> interrupted (the caller has seen that its recorder is gone) */
int sl_store_run_mark_interrupted(struct sl_store *st, int64_t run_id, struct sl_err *err);
/* The first run of each record at the strongest shaking the runs of the
 * experiment (those the views count) had at k, at most max of them, in run
 * order. */
int sl_store_runs_strongest(struct sl_store *st, double k, size_t max, struct sl_run_ref **runs,
                            size_t *n, struct sl_err *err);

/* the runs that have a file and are not being recorded, in order */
int sl_store_runs_reducible(struct sl_store *st, int64_t **ids, size_t *n, struct sl_err *err);
/* the runs whose label starts with prefix, and (others) those whose label
 * does not */
int sl_store_runs_count_labelled(struct sl_store *st, const char *prefix, int64_t *n,
                                 struct sl_err *err);
int sl_store_runs_count_others(struct sl_store *st, const char *prefix, int64_t *n,
                               struct sl_err *err);

/* A change to a run, kept in its history (run_edit): a field set to a
 * number (value), a text (text), or cleared (clear). Fields: label,
 * record_name, target_hpga_g, target_k, rep, surface (text, made when
 * new), marker_left_m, marker_right_m, excluded_why. */
struct sl_run_change {
    const char *field;
    double value;
    const char *text;
    int clear;
};
/* The changes in one transaction (the caller's, when it holds one), each
 * with its old and new value and why: 1, 0 no such run, -1 (a field not
 * above, a value the table refuses). A change to the value a field holds
 * already is not kept. */
int sl_store_run_change(struct sl_store *st, int64_t run_id, const struct sl_run_change *c,
                        size_t n, const char *why, struct sl_err *err);
/* A failed or aborted run, its channels and reduction deleted, the deletion
 * kept in its history; *file (malloc'd) the path to its file, "" none. 1,
 * 0 no such run, -1 (a run of another status is refused). */
int sl_store_run_delete(struct sl_store *st, int64_t run_id, char **file, struct sl_err *err);
/* A run's history, oldest first. */
struct sl_run_edit {
    char *at, *field, *old_value, *new_value, *why; /* "" when empty */
};
int sl_store_run_edits(struct sl_store *st, int64_t run_id, struct sl_run_edit **edits, size_t *n,
                       struct sl_err *err);
void sl_run_edits_free(struct sl_run_edit *edits, size_t n);

/* The run log: every run with its reduction, in order, and why it does
 * not count (as sl_run_count). */
struct sl_run_row {
    int64_t run_id;
    char *label, *record_name, *status, *file_path, *flags; /* "" when empty */
    char *surface, *excluded_why, *message, *started_at;    /* "" when empty */
    char *sha256, *driver_uri, *processing, *reduced_at;    /* "" when empty */
    char *channel_map;                                      /* INI, as recorded */
    double target_hpga_g, target_k;                         /* NAN: not given */
    int64_t rep;                                            /* < 0: not given */
    int64_t frames;
    double rate_hz;
    double hpga_ms2, vpga_ms2, k, peak_disp_m, acc_at_peak_ms2, residual_disp_m, mu_d;
    double mu_d_scatter, hpga_deviation, k_deviation, peak_disp_time_s, slide_time_s;
    double marker_left_m, marker_right_m; /* NAN: none */
    double noise_rms[4], k_peaks;         /* reduction.h's SL_NOISE_*, SI */
    double noise_peak[4];                 /* the largest pre-event excursion, SI */
    double pre_event_s;                   /* the pre-event window the reduction took; NAN */
    double spectrum_ratio[3];             /* mean, min, max; NAN: input not known */
    char *spectrum_input;                 /* what the table was compared with; "" when nothing */
    /* when its first frame was taken and what started it; "", -1, NAN:
     * not known (a run recorded before) or manual */
    char *first_frame_utc, *clock_source, *trigger, *trigger_utc;
    int64_t trigger_frame;
    double pre_trigger_s;
    double command_lag_ms, command_peak_ratio; /* NAN: no command_h channel */
    int64_t plan_run_id;                       /* the planned run it is an attempt at; 0: none */
    char *plan;                                /* that run's plan; "" none */
    double mu_d_friction; /* the surface's friction-test mu_d (lab/runs.h fills it), NAN */
    /* the model at the run's achieved input (lab/runmodel.h), NAN where not
     * solved; its vertical "measured", "none" or "" (no model); stale: the
     * friction row was solved at another mu_d than the surface's friction
     * tests give now (lab/runs.h finds it) */
    struct sl_reduction_model model[SL_MODEL_SOURCES];
    char model_vertical[12];
    double model_offset_h_ms2, model_offset_v_ms2; /* taken off the table's channels; NAN */
    int model_stale;
    char hard_reason[24], flag_reason[24];
};
int sl_store_runs_list(struct sl_store *st, struct sl_run_row **rows, size_t *n,
                       struct sl_err *err);
/* one run's row: 1, or 0 when there is no such run */
int sl_store_run_row(struct sl_store *st, int64_t run_id, struct sl_run_row *row,
                     struct sl_err *err);
void sl_run_rows_free(struct sl_run_row *rows, size_t n);
void sl_run_row_free(struct sl_run_row *row);

/* Every run as the experiment counts it (the run_count view), in report
 * units (g, in) as the cells are: why it does not count, "" when it does.
 * hard_reason: not complete (its status), excluded, no target, not
 * reduced, no peak; flag_reason: hpga off target, k off target, clipped
 * (brought back by compare --include-flagged). surface NULL: every run. */
struct sl_run_count {
    int64_t run_id, surface_id;
    double target_hpga_g, target_k;                /* NAN: not given */
    double hpga_g, k, peak_disp_in, acc_at_peak_g; /* NAN: not reduced */
    char hard_reason[24], flag_reason[24];
};
int sl_store_run_counts(struct sl_store *st, const char *surface, struct sl_run_count **rows,
                        size_t *n, struct sl_err *err);

/* Every run that counts (as sl_run_counts; include_flagged: the flagged
 * too) measured against the model at its own input (the run_compare view),
 * in run order; a name longer than the row's field is cut at a character.
 * surface NULL: every run. */
struct sl_run_vs_model;
int sl_store_run_compare(struct sl_store *st, const char *surface, int include_flagged,
                         struct sl_run_vs_model **rows, size_t *n, struct sl_err *err);

/* Numbers from the processing (JSON) of a run's stored reduction, each at
 * its JSON path (NAN where it has none): 1, or 0 when the run has no
 * reduction. */
int sl_store_reduction_numbers(struct sl_store *st, int64_t run_id, const char *const *paths,
                               size_t n, double *out, struct sl_err *err);

/* A run's reduction, replacing the one it had, with the processing (JSON)
 * that made it and SL_REDUCE_VERSION. */
int sl_store_reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                            const char *processing_json, struct sl_err *err);

#endif
