/* store.h — shakelab's SQLite store: one file holding motions, campaigns and
 * predictions, runs and their channels, reductions and friction tests.
 *
 * Opening applies the embedded migrations (schema/NNN_*.sql) in order under
 * PRAGMA user_version; a store written by a newer shakelab is refused and
 * left untouched. Foreign keys are on, the journal is WAL, a busy timeout
 * waits for other writers. Every multi-row write is one transaction, so a
 * failure leaves nothing half-written. */
#ifndef SL_STORE_H
#define SL_STORE_H

#include <sqlite3.h>
#include <stddef.h>
#include <stdint.h>

#include "model/campaign.h"

struct sl_err;
struct sl_store;

struct sl_store *sl_store_open(const char *path, struct sl_err *err);
void sl_store_close(struct sl_store *st);
sqlite3 *sl_store_db(struct sl_store *st);
const char *sl_store_path(const struct sl_store *st);

int sl_store_begin(struct sl_store *st, struct sl_err *err);
int sl_store_commit(struct sl_store *st, struct sl_err *err);
void sl_store_rollback(struct sl_store *st);

/* Run one SQL statement with no result rows. */
int sl_store_exec(struct sl_store *st, const char *sql, struct sl_err *err);

/* Motion sets. seed < 0: none. */
int sl_store_set_add(struct sl_store *st, const char *name, const char *kind, int64_t seed,
                     const char *params_json, int64_t *set_id, struct sl_err *err);
/* 0 found, 1 not found, -1 error */
int sl_store_set_find(struct sl_store *st, const char *name, int64_t *set_id, int64_t *seed,
                      struct sl_err *err);
int sl_store_motion_add(struct sl_store *st, int64_t set_id, int idx, const char *name,
                        const char *source, double dt_s, const double *acc_ms2, size_t n,
                        struct sl_err *err);

struct sl_motion {
    int64_t motion_id;
    int idx;
    char *name;
    char *source;
    double dt_s;
    size_t n;
    double *acc_ms2;
};
struct sl_motion_list {
    size_t count;
    struct sl_motion *m;
};
int sl_store_motions_load(struct sl_store *st, int64_t set_id, struct sl_motion_list *out,
                          struct sl_err *err);
void sl_motion_list_free(struct sl_motion_list *l);

/* Campaigns. */
struct sl_campaign_meta {
    const char *name; /* NULL: "campaign-<id>" */
    int64_t set_id;
    int64_t seed;                  /* the motion set's, < 0 none */
    double mu_s;                   /* <= 0: mu_s = mu_d */
    const char *mu_d_source;       /* "value" | "friction" */
    int64_t friction_surface_id;   /* <= 0: none */
    const char *friction_estimate; /* JSON or NULL */
    const char *version;
};

/* Writes the campaign, every prediction and the per-cell aggregates in one
 * transaction. motion_ids[i] is the id of motion i of the grid. */
int sl_store_campaign_save(struct sl_store *st, const struct sl_campaign_meta *meta,
                           const struct sl_grid *g, const int64_t *motion_ids, size_t nm,
                           const struct sl_prediction *pred, const double *thresholds_in,
                           size_t nthr, int64_t *campaign_id, struct sl_err *err);

/* Runs. */
struct sl_chanmap;
struct sl_run_new {
    const char *label, *record_name;
    double target_hpga_g, target_k; /* NAN: not given */
    long rep;                       /* < 0: not given */
    const char *driver_uri;
    double rate_hz;
    const char *channel_map; /* INI text */
    const char *out_dir;     /* the file is OUT_DIR/run-NNNNNN.wav */
};

/* The run (status "recording") and its channels in one transaction; the
 * file's path (malloc'd) in *path. */
int sl_store_run_begin(struct sl_store *st, const struct sl_run_new *r,
                       const struct sl_chanmap *map, int64_t *run_id, char **path,
                       struct sl_err *err);
/* status: complete | interrupted | aborted | failed */
int sl_store_run_end(struct sl_store *st, int64_t run_id, const char *status,
                     unsigned long long frames, const char *sha256, const char *message,
                     struct sl_err *err);

/* Reductions: one row per run, replaced when the run is reduced again. */
struct sl_reduction;
int sl_store_reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                            const char *processing_json, struct sl_err *err);

#endif
