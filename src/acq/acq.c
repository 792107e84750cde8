/* acq.c — the acquisition loop (see acq.h). */
#include "acq.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <time.h>
#include <unistd.h>

#include "drivers/driver.h"
#include "formats/chanfile.h"
#include "formats/runmeta.h"
#include "model/err.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

int sl_acq_lock_free(const char *path)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return -1;
    int rc = flock(fd, LOCK_EX | LOCK_NB) == 0 ? 1 : (errno == EWOULDBLOCK ? 0 : -1);
    close(fd);
    return rc;
}

static void live_status(const struct sl_acq_opts *o, const struct sl_stream_info *si,
                        const void *block, long got, double *peak, uint64_t frames,
                        uint64_t overruns, double elapsed)
{
    char line[1024];
    int len =
        snprintf(line, sizeof line, "\r%7.1f s %9llu frames", elapsed, (unsigned long long)frames);
    for (size_t c = 0; c < o->map->n && len < (int)sizeof line - 64; c++) {
        const struct sl_channel *ch = &o->map->ch[c];
        double raw = si->kind == SL_RAW_INT32 ? ((const int32_t *)block)[(got - 1) * si->nchan + c]
                                              : ((const double *)block)[(got - 1) * si->nchan + c];
        len += snprintf(line + len, sizeof line - len, " | %s %.4g %s (peak %.4g)", ch->name,
                        sl_chan_value(ch, sl_stream_phys(si, c, raw)), sl_unit_name(ch->unit),
                        peak[c]);
    }
    snprintf(line + len, sizeof line - len, " | overruns %llu ", (unsigned long long)overruns);
    fputs(line, stderr);
}

int sl_acq_run(const struct sl_acq_opts *o, struct sl_acq_result *res, struct sl_err *err)
{
    memset(res, 0, sizeof *res);
    const char *opts;
    const struct sl_driver *d = sl_driver_find(o->uri, &opts);
    if (!d)
        return sl_err_set(err, "unknown driver '%s' (see 'shakelab record --driver list')", o->uri);
    if (d->version != SL_DRIVER_VERSION || !d->open || !d->read)
        return sl_err_set(err, "driver '%s' is not usable by this shakelab", d->prefix);
    struct sl_stream_info si;
    memset(&si, 0, sizeof si);
    void *ctx = d->open(opts, o->map->ch, o->map->n, o->rate_hz, &si, err);
    if (!ctx)
        return -1;
    /* integer counts keep their width, so other readers see the same values */
    enum sl_cf_kind kind = si.kind == SL_RAW_DOUBLE   ? SL_CF_DOUBLE
                           : si.bits && si.bits <= 16 ? SL_CF_INT16
                           : si.bits && si.bits <= 24 ? SL_CF_INT24
                                                      : SL_CF_INT32;
    /* the run's metadata, with the driver's conversion of each channel, so a
     * replay converts exactly as this run did */
    int inputs[SL_MAX_CHANNELS];
    for (size_t c = 0; c < si.nchan; c++)
        inputs[c] = o->map->ch[c].input;
    struct sl_run_stream rs = {.count_offset = si.count_offset,
                               .bits = si.bits,
                               .driver_lines = si.calibration,
                               .nchan = si.nchan,
                               .phys = (const double(*)[4])si.phys,
                               .origin = si.phys_origin,
                               .driver_input = inputs};
    char *run_ini = sl_runmeta_append_stream(o->run_ini, &rs);
    if (!run_ini) {
        d->close(ctx);
        return sl_err_set(err, "out of memory");
    }
    /* in the file, channel c is the map's channel c: the stored map says so */
    struct sl_chanmap *fmap = malloc(sizeof *fmap);
    char map_ini[16384];
    if (fmap) {
        *fmap = *o->map;
        fmap->rate_hz = o->rate_hz;
        for (size_t c = 0; c < fmap->n; c++)
            fmap->ch[c].input = (int)c;
    }
    int fmt = fmap ? sl_chanmap_format(fmap, map_ini, sizeof map_ini) : -1;
    free(fmap);
    if (fmt < 0) {
        free(run_ini);
        d->close(ctx);
        return sl_err_set(err, "the channel map is too large to store");
    }
    struct sl_chanfile *f =
        sl_chanfile_create(o->path, (int)si.nchan, o->rate_hz, kind, run_ini, map_ini, err);
    free(run_ini);
    if (!f) {
        d->close(ctx);
        return -1;
    }
    int lockfd = open(o->path, O_RDONLY);
    if (lockfd >= 0)
        flock(lockfd, LOCK_EX | LOCK_NB);
    size_t block = o->speed == 0 ? 4096 : (size_t)fmax(1.0, o->rate_hz / 10.0);
    size_t sz = si.kind == SL_RAW_INT32 ? sizeof(int32_t) : sizeof(double);
    void *buf = malloc(block * si.nchan * sz);
    double peak[SL_MAX_CHANNELS] = {0};
    uint64_t limit = o->duration_s > 0 ? (uint64_t)llround(o->duration_s * o->rate_hz) : 0;
    double t0 = now(), last_sync = t0, last_live = 0;
    if (!buf) {
        sl_err_set(err, "out of memory");
        res->failed = 1;
        goto done;
    }
    if (d->start && d->start(ctx, err) < 0) {
        res->failed = 1;
        goto done;
    }
    for (;;) {
        if (o->stop && *o->stop) {
            res->stopped = 1;
            break;
        }
        size_t want = block;
        if (limit && res->frames + want > limit)
            want = (size_t)(limit - res->frames);
        if (want == 0)
            break;
        long got = d->read(ctx, buf, want, err);
        if (got < 0) {
            if (o->stop && *o->stop) { /* interrupted read while stopping */
                res->stopped = 1;
                break;
            }
            res->failed = 1;
            break;
        }
        if (got == 0) {
            if (si.realtime && !(o->stop && *o->stop))
                continue;
            break;
        }
        size_t written = 0;
        if (sl_chanfile_write(f, buf, (size_t)got, &written, err) < 0) {
            res->frames += written; /* what did reach the file is kept and counted */
            if (o->sink && written)
                o->sink(o->sink_user, &si, buf, written);
            res->failed = 1;
            break;
        }
        res->frames += (uint64_t)got;
        if (o->sink)
            o->sink(o->sink_user, &si, buf, (size_t)got);
        double t = now();
        if (t - last_sync >= 0.5) { /* at least once a second, with margin */
            if (sl_chanfile_sync(f, err) < 0) {
                res->failed = 1;
                break;
            }
            last_sync = t;
        }
        if (o->live) {
            for (long i = 0; i < got; i++)
                for (size_t c = 0; c < si.nchan; c++) {
                    double raw = si.kind == SL_RAW_INT32 ? ((int32_t *)buf)[i * si.nchan + c]
                                                         : ((double *)buf)[i * si.nchan + c];
                    double v = fabs(sl_chan_value(&o->map->ch[c], sl_stream_phys(&si, c, raw)));
                    peak[c] = v > peak[c] ? v : peak[c];
                }
            if (t - last_live >= 0.25) {
                live_status(o, &si, buf, got, peak, res->frames, res->overruns, t - t0);
                last_live = t;
            }
        }
        if (o->speed > 0 && !si.realtime) {
            /* pace: frame n is due at n / (rate x speed) */
            double due = t0 + (double)res->frames / (o->rate_hz * o->speed), wait = due - now();
            if (wait > 0) {
                struct timespec ts = {(time_t)wait, (long)((wait - floor(wait)) * 1e9)};
                nanosleep(&ts, NULL);
            }
        }
    }
done:
    if (d->stop) {
        struct sl_err e2;
        if (d->stop(ctx, res->failed ? &e2 : err) < 0 && !res->failed)
            res->failed = 1;
    }
    d->close(ctx);
    {
        struct sl_err e3;
        if (sl_chanfile_close(f, res->failed ? &e3 : err) < 0)
            res->failed = 1;
    }
    if (o->live)
        fputc('\n', stderr);
    if (lockfd >= 0)
        close(lockfd);
    free(buf);
    res->seconds = now() - t0;
    return 0;
}
