/* record.h — one shaking-table run, from the driver to the store: the run
 * and its channels logged, its samples streamed into its channel file
 * (acq.h) with the run's metadata inside (runmeta.h), reduced block by
 * block as they stream by (reduce.h), hashed, and its end and reduction
 * stored. record, demo and every other recorder go through here.
 *
 * What is left when something fails: a driver that cannot be opened leaves
 * a run logged as failed, with no file; once the file exists, every frame
 * that reached it is kept and counted, and the run is logged as failed with
 * the reason. */
#ifndef SL_LAB_RECORD_H
#define SL_LAB_RECORD_H

#include <signal.h>
#include <stdint.h>

#include "acq/acq.h"
#include "drivers/driver.h"
#include "model/err.h"
#include "reduce/reduce.h"

struct sl_lab_play_opts;

struct sl_chanmap;
struct sl_store;

struct sl_lab_record {
    const char *uri;
    const struct sl_chanmap *map;
    double rate_hz;
    double duration_s;                   /* 0: until the source ends or a stop */
    double speed;                        /* 0: as fast as possible; 1: real time; else factor */
    const char *out_dir;                 /* the file is OUT_DIR/run-NNNNNN-ID.wav */
    const char *label, *record_name;     /* NULL: none */
    double target_hpga_g, target_k;      /* NAN: not given */
    long rep;                            /* < 0: not given */
    const char *surface;                 /* NULL: 'default' */
    const struct sl_reduce_opts *reduce; /* NULL: the defaults */
    /* a replay of a run shakelab recorded: that run, its store, the
     * SHA-256 of its file (0: not a replay) */
    int64_t source_run_id;
    const char *source_store, *source_sha256;
    volatile sig_atomic_t *stop;      /* set by a signal handler */
    int live;                         /* live status on stderr */
    const struct sl_trigger *trigger; /* NULL: manual (acq/trigger.h) */
    int64_t plan_run_id;              /* the planned run this is an attempt at; 0: none */
    /* a drive file played on the board's analogue output, started the
     * moment the acquisition starts (lab/drivefiles.h; NULL: none); without
     * a duration the run lasts the drive and 1 s more */
    const struct sl_lab_play_opts *play;
    int quicklook; /* write the run's quick look beside its file (lab/quicklook.h) */
};

struct sl_lab_recorded {
    int64_t run_id;
    char *path;               /* its file (malloc'd) */
    struct sl_acq_result acq; /* frames, and whether it stopped or failed */
    struct sl_err acq_err;    /* with acq.failed: why */
    int hashed;               /* sha256 holds the file's hash */
    char sha256[65];
    int logged; /* the run's end is in the store, else log_err says why */
    struct sl_err log_err;
    int stopped_short; /* a signal ended it before its planned end: 'stopped' */
    int reducible;     /* it has enough frames to be reduced (3) */
    int reduced;       /* its reduction is stored, else reduce_err says why */
    struct sl_err reduce_err;
    struct sl_acq_armed armed; /* where the run began in the source */
    int never_fired;           /* -1 returned: a stop or the source's end came first */
    /* the drive played with it: started, and what the board did (played,
     * else play_err says why not) */
    int play_started, played;
    struct sl_play_report play;
    struct sl_err play_err;
    /* the quick look asked for: where (malloc'd), written, else why not,
     * and how long it took */
    char *quicklook_path;
    int quicklook_written;
    struct sl_err quicklook_err;
    double quicklook_ms;
};

/* 0 once the run's file exists (res says how the run went); -1 when nothing
 * was recorded, err saying why (never_fired: the trigger never fired, and
 * no run and no file exist). Free res either way. */
int sl_lab_record(struct sl_store *st, const struct sl_lab_record *r, struct sl_lab_recorded *res,
                  struct sl_err *err);
void sl_lab_recorded_free(struct sl_lab_recorded *res);

/* The targets as the grids know them (sl_grid_match): the report's HPGA
 * and k and those of every complete campaign. A target within
 * SL_GRID_MATCH_REL of a grid value is replaced by it (NAN stays NAN);
 * *changed says which: bit 0 HPGA, bit 1 k. */
int sl_lab_match_targets(struct sl_store *st, double *hpga_g, double *k, int *changed,
                         struct sl_err *err);

/* The folder run files go to, made with its parents, and writable. */
int sl_lab_out_dir(const char *dir, struct sl_err *err);

#endif
