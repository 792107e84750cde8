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

#include "formats/chanmap.h"

struct sl_err;
struct sl_stream_info;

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
    /* optional: each block of raw frames once it is in the file (after a
     * failed write, the frames that did reach it) */
    void (*sink)(void *user, const struct sl_stream_info *si, const void *frames, size_t n);
    void *sink_user;
};

struct sl_acq_result {
    uint64_t frames;
    double seconds; /* wall time */
    uint64_t overruns;
    int stopped;      /* ended by *stop */
    uint64_t planned; /* the frames planned (--duration, else the source's), 0: no end */
    int failed;       /* ended by an error (message in err) */
};

/* A recording in three steps, so that nothing exists before the source is
 * known to work:
 *  - sl_acq_open: the driver opened (bad devices, rates and files fail
 *    here, with nothing written; o->path and o->run_ini are not used);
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
int sl_acq_create(struct sl_acq *a, const char *path, const char *run_ini, struct sl_err *err);
int sl_acq_record(struct sl_acq *a, struct sl_acq_result *res, struct sl_err *err);
void sl_acq_close(struct sl_acq *a);

/* All four, into o->path with o->run_ini: -1 when the driver or the file
 * fails (nothing recorded), else 0 with res as sl_acq_record's. */
int sl_acq_run(const struct sl_acq_opts *o, struct sl_acq_result *res, struct sl_err *err);

/* 1: the recorder holding path is gone (lock free), 0: still held, -1 error */
int sl_acq_lock_free(const char *path);

#endif
