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

struct sl_run_new {
    const char *label, *record_name; /* NULL: none */
    double target_hpga_g, target_k;  /* NAN: not given */
    long rep;                        /* < 0: not given */
    const char *driver_uri;
    double rate_hz;
    const char *channel_map; /* INI text */
    const char *out_dir;     /* an existing folder */
    /* a replay: the run it replays (0: none), its store, its file's SHA-256 */
    int64_t source_run_id;
    const char *source_store, *source_sha256;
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
    char *file_path; /* to open (sl_store_resolve); "" when it has none */
    char *sha256;    /* its file's, when it ended; "" otherwise */
    double target_hpga_g, target_k, marker_left_m, marker_right_m;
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
/* the runs whose label starts with prefix */
int sl_store_runs_count_labelled(struct sl_store *st, const char *prefix, int64_t *n,
                                 struct sl_err *err);

/* the permanent markers' readings (NAN: leave as it is); 1, or 0 no run */
int sl_store_run_set_markers(struct sl_store *st, int64_t run_id, double left_m, double right_m,
                             struct sl_err *err);

/* The run log: every run with its reduction, in order. */
struct sl_run_row {
    int64_t run_id;
    char *label, *record_name, *status, *file_path, *flags; /* "" when empty */
    double target_hpga_g, target_k;                         /* NAN: not given */
    int64_t rep;                                            /* < 0: not given */
    int64_t frames;
    double hpga_ms2, vpga_ms2, k, peak_disp_m, acc_at_peak_ms2, residual_disp_m, mu_d;
};
int sl_store_runs_list(struct sl_store *st, struct sl_run_row **rows, size_t *n,
                       struct sl_err *err);
void sl_run_rows_free(struct sl_run_row *rows, size_t n);

/* A run's reduction, replacing the one it had, with the processing (JSON)
 * that made it and SL_REDUCE_VERSION. */
int sl_store_reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                            const char *processing_json, struct sl_err *err);

#endif
