/* acq.h — the acquisition loop: a driver's blocks into a channel file.
 *
 * One loop for every source (hardware, replay, simulation). It streams raw
 * frames into the channel file, syncs data and header at least once a
 * second, paces max|realtime|factor, shows live status on a terminal, stops
 * cleanly when *stop becomes nonzero (SIGINT, SIGTERM) and holds an
 * exclusive lock on the file while it writes: a file whose lock is free but
 * whose run still says "recording" was left by a recorder that died. */
#ifndef SL_ACQ_H
#define SL_ACQ_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "acq/trigger.h"
#include "formats/chanmap.h"

struct sl_err;
struct sl_stream_info;

/* the longest a triggered run lasts when no --duration is given, s */
#define SL_ACQ_TRIGGERED_MAX_S 600.0

struct sl_acq_opts {
    const char *uri;
    const struct sl_chanmap *map;
    double rate_hz;
    double duration_s;           /* 0: until the source ends or a stop */
    double speed;                /* 0: as fast as possible; 1: real time; else factor */
    const char *path;            /* the channel file to create */
    const char *run_ini;         /* the run's metadata for the file */
    volatile sig_atomic_t *stop; /* set by a signal handler */
    int live;                    /* live status on stderr */
    /* when the run starts and ends (NULL: manual); with a trigger,
     * duration_s (else SL_ACQ_TRIGGERED_MAX_S) is the longest it lasts */
    const struct sl_trigger *trigger;
    /* optional: each block of raw frames once it is in the file (after a
     * failed write, the frames that did reach it) */
    void (*sink)(void *user, const struct sl_stream_info *si, const void *frames, size_t n);
    void *sink_user;
    /* optional: called the moment the driver has started (what must begin
     * with the acquisition: a drive's output); -1 fails the start */
    int (*on_start)(void *user, struct sl_err *err);
    void *start_user;
};

struct sl_acq_result {
    uint64_t frames;
    double seconds; /* wall time */
    uint64_t overruns;
    int stopped;      /* ended by *stop */
    uint64_t planned; /* the frames planned (--duration, else the source's), 0: no end */
    int failed;       /* ended by an error (message in err) */
};

/* Where the run begins in its source, found by sl_acq_arm. Times are UTC,
 * seconds since the epoch: CLOCK_REALTIME read as each block arrives, each
 * frame dated back from the block's last by its place in the block (for a
 * real-time source, its depth in the buffer). */
struct sl_acq_armed {
    uint64_t seen;       /* frames read while armed, the trigger's block included */
    uint64_t trigger_at; /* the trigger's frame, counted in the source from 0 */
    uint64_t pre_frames; /* the frames before it that begin the file */
    double first_utc, trigger_utc;
    const char *clock; /* how the times were read */
    int fired;         /* 1: the run begins; 0: stopped or the source ended first */
};

/* A recording in four steps, so that nothing exists before the source is
 * known to work and, with a trigger, before the trigger fires:
 *  - sl_acq_open: the driver opened (bad devices, rates and files fail
 *    here, with nothing written; o->path and o->run_ini are not used);
 *  - sl_acq_arm: the driver started and read, frames held in a ring of
 *    o->trigger's pre_s seconds, until the trigger fires (manual: at once,
 *    on the first frame); nothing is written. 0 with armed->fired 0 when a
 *    stop or the source's end came first, -1 on a failure;
 *  - sl_acq_create: the channel file made (never over an existing file),
 *    with the run's metadata and the driver's conversions inside, and
 *    locked (acq.h's recorder lock);
 *  - sl_acq_record: the frames streamed into it; 0, a failure after the
 *    file exists in res->failed with err set (the file keeps every frame
 *    that reached the loop);
 * and sl_acq_close, which also removes a file that was made but never
 * recorded into. */
struct sl_acq;
struct sl_acq *sl_acq_open(const struct sl_acq_opts *o, struct sl_err *err);
const struct sl_stream_info *sl_acq_info(const struct sl_acq *a);
int sl_acq_arm(struct sl_acq *a, struct sl_acq_armed *armed, struct sl_err *err);
int sl_acq_create(struct sl_acq *a, const char *path, const char *run_ini, struct sl_err *err);
int sl_acq_record(struct sl_acq *a, struct sl_acq_result *res, struct sl_err *err);
void sl_acq_close(struct sl_acq *a);

/* All of them, into o->path with o->run_ini: -1 when the driver or the file
 * fails, or the trigger does not fire (nothing recorded), else 0 with res
 * as sl_acq_record's. */
int sl_acq_run(const struct sl_acq_opts *o, struct sl_acq_result *res, struct sl_err *err);

/* 1: the recorder holding path is gone (lock free), 0: still held, -1 error */
int sl_acq_lock_free(const char *path);

#endif
