/* acq.c — the acquisition loop (see acq.h). */
#include "acq.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/ioctl.h>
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
    /* one line of the terminal, never wrapped: cut to its width (the \r
     * takes none) */
    struct winsize ws;
    size_t cols = ioctl(fileno(stderr), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1 ? ws.ws_col : 80;
    if (strlen(line) > cols)
        line[cols] = 0; /* the \r and cols - 1 characters */
    fputs(line, stderr);
}

/* an acquisition under way */
struct sl_acq {
    struct sl_acq_opts opts;
    const struct sl_acq_opts *o;
    char *path;
    int recorded;
    const struct sl_driver *d;
    void *ctx;
    struct sl_stream_info si;
    struct sl_chanfile *f;
    int lockfd;
    void *buf;
    size_t block;
    double peak[SL_MAX_CHANNELS];
    double t0, last_sync, last_live;
    double pace_t0; /* when the source started: frame n is due n / (rate x speed) after */
    /* armed: the frames before the trigger in a ring, the trigger channel's
     * values summed over it (its offset), and the trigger's block from the
     * trigger on; after it, the stop on quiet */
    int started, armed;
    size_t fsize;  /* bytes a frame */
    size_t settle; /* frames held before a level is judged */
    unsigned char *ring, *pend;
    size_t ring_cap, ring_n, ring_head, npend;
    double off_sum, prev, trig_off;
    uint64_t pre_frames, quiet_run, quiet_need;
    /* the source's frames read, and CLOCK_REALTIME when the last arrived */
    uint64_t src_frames;
    double utc_end;
};

static double realtime(void)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

/* channel c of a raw frame, in its map unit */
static double frame_value(const struct sl_acq *a, const unsigned char *frame, size_t c)
{
    double raw = a->si.kind == SL_RAW_INT32 ? ((const int32_t *)(const void *)frame)[c]
                                            : ((const double *)(const void *)frame)[c];
    return sl_chan_value(&a->o->map->ch[c], sl_stream_phys(&a->si, c, raw));
}

/* a block arrived: its frames are dated back from now */
static void stamp(struct sl_acq *a, long got)
{
    a->src_frames += (uint64_t)got;
    a->utc_end = realtime();
}

/* the UTC of the source's frame i (one of those read so far) */
static double utc_of(const struct sl_acq *a, uint64_t i)
{
    return a->utc_end - (double)(a->src_frames - 1 - i) / a->o->rate_hz;
}

static int open_driver(struct sl_acq *a, struct sl_err *err)
{
    const char *opts;
    a->d = sl_driver_find(a->o->uri, &opts);
    if (!a->d)
        return sl_err_set(err, "unknown driver '%s' (see 'shakelab record --driver list')",
                          a->o->uri);
    if (a->d->version != SL_DRIVER_VERSION || !a->d->open || !a->d->read)
        return sl_err_set(err, "driver '%s' is not usable by this shakelab", a->d->prefix);
    a->ctx = a->d->open(opts, a->o->map->ch, a->o->map->n, a->o->rate_hz, &a->si, err);
    return a->ctx ? 0 : -1;
}

/* The file, with the run's metadata and the driver's conversion of each
 * channel (so a replay converts exactly as this run did) and the map as the
 * file holds it (channel c is the map's channel c), locked while it is
 * written. */
static int create_file(struct sl_acq *a, const char *run_ini_in, struct sl_err *err)
{
    const struct sl_acq_opts *o = a->o;
    const struct sl_stream_info *si = &a->si;
    /* integer counts keep their width, so other readers see the same values */
    enum sl_cf_kind kind = si->kind == SL_RAW_DOUBLE    ? SL_CF_DOUBLE
                           : si->bits && si->bits <= 16 ? SL_CF_INT16
                           : si->bits && si->bits <= 24 ? SL_CF_INT24
                                                        : SL_CF_INT32;
    int inputs[SL_MAX_CHANNELS];
    for (size_t c = 0; c < si->nchan; c++)
        inputs[c] = o->map->ch[c].input;
    struct sl_run_stream rs = {.count_offset = si->count_offset,
                               .bits = si->bits,
                               .driver_lines = si->calibration,
                               .nchan = si->nchan,
                               .phys = (const double(*)[4])si->phys,
                               .origin = si->phys_origin,
                               .driver_input = inputs,
                               .code_lo = si->code_lo,
                               .code_hi = si->code_hi};
    char *run_ini = sl_runmeta_append_stream(run_ini_in, &rs), *map_ini = NULL, *comment = NULL;
    struct sl_chanmap *fmap = malloc(sizeof *fmap);
    if (fmap) {
        *fmap = *o->map;
        fmap->rate_hz = o->rate_hz;
        for (size_t c = 0; c < fmap->n; c++)
            fmap->ch[c].input = (int)c;
        map_ini = sl_chanmap_format_alloc(fmap);
        comment = sl_chanmap_comment(fmap, (const double(*)[4])si->phys, si->phys_origin);
        free(fmap);
    }
    if (run_ini && map_ini && comment)
        a->f = sl_chanfile_create(a->path, (int)si->nchan, o->rate_hz, kind, run_ini, map_ini,
                                  comment, err);
    else
        sl_err_set(err, "out of memory");
    free(run_ini);
    free(map_ini);
    free(comment);
    if (!a->f)
        return -1;
    a->lockfd = open(a->path, O_RDONLY | O_CLOEXEC);
    if (a->lockfd >= 0)
        flock(a->lockfd, LOCK_EX | LOCK_NB);
    return 0;
}

/* the live status while armed: the trigger channel against its level */
static void live_armed(struct sl_acq *a, const unsigned char *frame, double t)
{
    if (t - a->last_live < 0.25)
        return;
    const struct sl_trigger *tr = a->o->trigger;
    const struct sl_channel *ch = &a->o->map->ch[tr->chan];
    double off = a->ring_n ? a->off_sum / a->ring_n : 0.0;
    char line[256];
    snprintf(line, sizeof line, "\r%7.1f s armed | %s %.4g %s, trigger %s ", t - a->t0, ch->name,
             frame_value(a, frame, tr->chan) - off, sl_unit_name(ch->unit), tr->text);
    fputs(line, stderr);
    a->last_live = t;
}

/* the live status: each channel's latest value and peak, at most 4 a second */
static void live(struct sl_acq *a, long got, const struct sl_acq_result *res, double t)
{
    const struct sl_stream_info *si = &a->si;
    for (long i = 0; i < got; i++)
        for (size_t c = 0; c < si->nchan; c++) {
            double raw = si->kind == SL_RAW_INT32 ? ((int32_t *)a->buf)[i * si->nchan + c]
                                                  : ((double *)a->buf)[i * si->nchan + c];
            double v = fabs(sl_chan_value(&a->o->map->ch[c], sl_stream_phys(si, c, raw)));
            a->peak[c] = v > a->peak[c] ? v : a->peak[c];
        }
    if (t - a->last_live >= 0.25) {
        live_status(a->o, si, a->buf, got, a->peak, res->frames, res->overruns, t - a->t0);
        a->last_live = t;
    }
}

/* a source that does not pace itself, paced: its frame n is due
 * n / (rate x speed) after its start, armed or not */
static void pace(const struct sl_acq *a)
{
    const struct sl_acq_opts *o = a->o;
    if (!(o->speed > 0) || a->si.realtime)
        return;
    double due = a->pace_t0 + (double)a->src_frames / (o->rate_hz * o->speed), wait = due - now();
    if (wait > 0) {
        struct timespec ts = {(time_t)wait, (long)((wait - floor(wait)) * 1e9)};
        nanosleep(&ts, NULL);
    }
}

/* how many of n frames from the trigger on to keep: all, or up to the one
 * that makes the trigger channel quiet for long enough */
static size_t quiet_cut(struct sl_acq *a, const unsigned char *frames, size_t n)
{
    const struct sl_trigger *t = a->o->trigger;
    if (!a->quiet_need)
        return n;
    for (size_t i = 0; i < n; i++) {
        double x = frame_value(a, frames + i * a->fsize, t->chan) - a->trig_off;
        a->quiet_run = fabs(x) < t->quiet_level ? a->quiet_run + 1 : 0;
        if (a->quiet_run >= a->quiet_need)
            return i + 1;
    }
    return n;
}

/* frames held while armed into the file (and the sink), as a block would */
static int emit(struct sl_acq *a, const unsigned char *frames, size_t n, struct sl_acq_result *res,
                struct sl_err *err)
{
    size_t written = 0;
    int rc = n ? sl_chanfile_write(a->f, frames, n, &written, err) : 0;
    res->frames += rc < 0 ? written : n;
    if (a->o->sink && (rc < 0 ? written : n))
        a->o->sink(a->o->sink_user, &a->si, frames, rc < 0 ? written : n);
    return rc;
}

/* One block from the driver into the file: 1 to go on, 0 at the end (the
 * source ended, the duration is reached, a stop), or -1 on a failure. */
static int block(struct sl_acq *a, uint64_t limit, struct sl_acq_result *res, struct sl_err *err)
{
    const struct sl_acq_opts *o = a->o;
    if (o->stop && *o->stop) {
        res->stopped = 1;
        return 0;
    }
    size_t want = a->block;
    if (limit && res->frames + want > limit)
        want = (size_t)(limit - res->frames);
    if (want == 0)
        return 0;
    long got = a->d->read(a->ctx, a->buf, want, err);
    if (got < 0) {
        if (o->stop && *o->stop) { /* interrupted read while stopping */
            res->stopped = 1;
            return 0;
        }
        return -1;
    }
    if (got == 0)
        return a->si.realtime && !(o->stop && *o->stop) ? 1 : 0;
    stamp(a, got);
    long all = got;
    got = (long)quiet_cut(a, a->buf, (size_t)got);
    size_t written = 0;
    if (sl_chanfile_write(a->f, a->buf, (size_t)got, &written, err) < 0) {
        res->frames += written; /* what did reach the file is kept and counted */
        if (o->sink && written)
            o->sink(o->sink_user, &a->si, a->buf, written);
        return -1;
    }
    res->frames += (uint64_t)got;
    if (o->sink)
        o->sink(o->sink_user, &a->si, a->buf, (size_t)got);
    double t = now();
    if (t - a->last_sync >= 0.5) { /* at least once a second, with margin */
        if (sl_chanfile_sync(a->f, err) < 0)
            return -1;
        a->last_sync = t;
    }
    if (o->live)
        live(a, got, res, t);
    pace(a);
    return got < all ? 0 : 1; /* quiet long enough: the run ends here */
}

/* the driver stopped, the file closed and unlocked; a failure here fails
 * the run unless it already failed */
static void finish(struct sl_acq *a, struct sl_acq_result *res, struct sl_err *err)
{
    struct sl_err ignored;
    if (a->d->stop && a->d->stop(a->ctx, res->failed ? &ignored : err) < 0)
        res->failed = 1;
    if (sl_chanfile_close(a->f, res->failed ? &ignored : err) < 0)
        res->failed = 1;
    a->f = NULL;
    if (a->o->live)
        fputc('\n', stderr);
    if (a->lockfd >= 0)
        close(a->lockfd);
    a->lockfd = -1;
    res->seconds = now() - a->t0;
}

struct sl_acq *sl_acq_open(const struct sl_acq_opts *o, struct sl_err *err)
{
    struct sl_acq *a = calloc(1, sizeof *a);
    if (!a)
        return sl_err_set(err, "out of memory"), NULL;
    a->opts = *o;
    a->o = &a->opts;
    a->lockfd = -1;
    if (open_driver(a, err) < 0) {
        free(a);
        return NULL;
    }
    return a;
}

const struct sl_stream_info *sl_acq_info(const struct sl_acq *a)
{
    return &a->si;
}

int sl_acq_create(struct sl_acq *a, const char *path, const char *run_ini, struct sl_err *err)
{
    if (SL_NEVER(a->f != NULL))
        return sl_err_set(err, "%s: the run's file is made already", path);
    free(a->path);
    if (!(a->path = strdup(path)))
        return sl_err_set(err, "out of memory");
    return create_file(a, run_ini ? run_ini : "", err);
}

/* the trigger's frame in a block of n, or n: each frame judged against the
 * mean of the ring before it, then held in the ring */
static size_t scan(struct sl_acq *a, const unsigned char *frames, size_t n, int line_high)
{
    const struct sl_trigger *t = a->o->trigger;
    if (!t || t->kind == SL_TRIGGER_MANUAL || t->kind == SL_TRIGGER_EXT)
        return 0;
    int dio = t->kind == SL_TRIGGER_DIO;
    for (size_t i = 0; i < n; i++) {
        const unsigned char *f = frames + i * a->fsize;
        if (dio && line_high && i == n - 1) /* the scan the line was seen high with */
            return i;
        double v = dio ? 0.0 : frame_value(a, f, t->chan);
        if (!dio && a->ring_n && a->ring_n >= a->settle) {
            double off = a->off_sum / a->ring_n, x = v - off, p = a->prev - off;
            int fire = t->edge == SL_EDGE_ABOVE    ? fabs(x) > t->level
                       : t->edge == SL_EDGE_RISING ? p <= t->level && x > t->level
                                                   : p >= t->level && x < t->level;
            if (fire)
                return i;
        }
        a->prev = v;
        if (a->ring_n == a->ring_cap) { /* the oldest frame leaves */
            unsigned char *old = a->ring + a->ring_head * a->fsize;
            a->off_sum -= frame_value(a, old, t->chan);
            memcpy(old, f, a->fsize);
            a->ring_head = (a->ring_head + 1) % a->ring_cap;
        } else {
            memcpy(a->ring + ((a->ring_head + a->ring_n) % a->ring_cap) * a->fsize, f, a->fsize);
            a->ring_n++;
        }
        a->off_sum += v;
    }
    return n;
}

int sl_acq_arm(struct sl_acq *a, struct sl_acq_armed *ar, struct sl_err *err)
{
    memset(ar, 0, sizeof *ar);
    const struct sl_acq_opts *o = a->o;
    const struct sl_trigger *t = o->trigger;
    int level = t && t->kind == SL_TRIGGER_LEVEL, dio = t && t->kind == SL_TRIGGER_DIO;
    int ext = t && t->kind == SL_TRIGGER_EXT, bit = 0;
    if (dio && !a->d->dio_read)
        return sl_err_set(err, "trigger %s: this driver (%s) has no digital lines", t->text,
                          a->d->prefix);
    if (ext && !a->d->start_external)
        return sl_err_set(err, "trigger %s: this driver (%s) has no external start", t->text,
                          a->d->prefix);
    /* the line read once before anything starts: a board without it is
     * refused here, with nothing started */
    if (dio && a->d->dio_read(a->ctx, t->subdev, t->line, &bit, err) < 0)
        return -1;
    if (SL_NEVER(a->started))
        return sl_err_set(err, "the source is started already");
    a->fsize = a->si.nchan * (a->si.kind == SL_RAW_INT32 ? sizeof(int32_t) : sizeof(double));
    a->block = o->speed == 0 ? 4096 : (size_t)fmax(1.0, o->rate_hz / 10.0);
    size_t armed_block = dio ? 1 : a->block; /* a line is polled at every scan */
    a->ring_cap = level || dio ? (size_t)llround(t->pre_s * o->rate_hz) : 0;
    a->settle = level ? (size_t)llround(t->settle_s * o->rate_hz) : 0;
    if (a->settle > a->ring_cap)
        a->settle = a->ring_cap;
    if ((level || dio) && a->ring_cap == 0)
        return sl_err_set(err,
                          "trigger %s: a level trigger keeps frames before it: give a "
                          "pre-trigger length of at least one frame",
                          t->text);
    a->buf = malloc(a->block * a->fsize);
    a->pend = malloc(a->block * a->fsize);
    a->ring = malloc((a->ring_cap ? a->ring_cap : 1) * a->fsize);
    if (!a->buf || !a->pend || !a->ring)
        return sl_err_set(err, "out of memory");
    ar->clock = a->si.realtime ? "CLOCK_REALTIME as each block arrived, each frame dated back "
                                 "by its depth in the buffer"
                               : "CLOCK_REALTIME as each block was read (not a real-time "
                                 "source: its frames are not on this clock)";
    a->t0 = a->pace_t0 = a->last_live = now();
    if (ext ? a->d->start_external(a->ctx, t->line, err) < 0
            : a->d->start && a->d->start(a->ctx, err) < 0)
        return -1;
    a->started = 1;
    if (o->on_start && o->on_start(o->start_user, err) < 0)
        return -1;
    for (;;) {
        if (o->stop && *o->stop)
            return 0;
        long got = a->d->read(a->ctx, a->buf, armed_block, err);
        if (got < 0)
            return o->stop && *o->stop ? 0 : -1;
        if (got == 0 && a->si.realtime)
            continue;
        if (got == 0) { /* the source ended: a manual run of no frames */
            ar->fired = !level;
            ar->first_utc = ar->trigger_utc = realtime();
            a->armed = ar->fired;
            return 0;
        }
        stamp(a, got);
        if (dio && a->d->dio_read(a->ctx, t->subdev, t->line, &bit, err) < 0)
            return -1;
        size_t at = scan(a, a->buf, (size_t)got, bit);
        if (at < (size_t)got) {
            ar->fired = 1;
            ar->seen = a->src_frames;
            ar->trigger_at = a->src_frames - (uint64_t)got + at;
            ar->pre_frames = a->pre_frames = a->ring_n;
            ar->first_utc = utc_of(a, ar->trigger_at - ar->pre_frames);
            ar->trigger_utc = utc_of(a, ar->trigger_at);
            a->npend = (size_t)got - at;
            memcpy(a->pend, a->buf + at * a->fsize, a->npend * a->fsize);
            a->trig_off = a->ring_n ? a->off_sum / a->ring_n : 0.0;
            a->quiet_need =
                level && t->quiet_s > 0 ? (uint64_t)llround(t->quiet_s * o->rate_hz) : 0;
            a->armed = 1;
            return 0;
        }
        double tn = now();
        if (o->live && level)
            live_armed(a, a->buf + ((size_t)got - 1) * a->fsize, tn);
        pace(a);
    }
}

int sl_acq_record(struct sl_acq *a, struct sl_acq_result *res, struct sl_err *err)
{
    memset(res, 0, sizeof *res);
    if (SL_NEVER(!a->f))
        return sl_err_set(err, "no file to record into");
    const struct sl_acq_opts *o = a->o;
    const struct sl_trigger *t = o->trigger;
    int level = t && t->kind != SL_TRIGGER_MANUAL;
    a->recorded = 1;
    struct sl_acq_armed ar = {0};
    if (!a->started && sl_acq_arm(a, &ar, err) < 0) {
        res->failed = 1;
        finish(a, res, err);
        return 0;
    }
    /* the frames the file may hold: a triggered run's fixed length or its
     * maximum; a manual run's --duration; and what is left in the source */
    uint64_t max = (uint64_t)llround((o->duration_s > 0 ? o->duration_s
                                      : level           ? SL_ACQ_TRIGGERED_MAX_S
                                                        : 0.0) *
                                     o->rate_hz);
    uint64_t limit =
        level && t->post_s > 0 ? a->pre_frames + (uint64_t)llround(t->post_s * o->rate_hz) : 0;
    limit = limit && (!max || limit < max) ? limit : max;
    uint64_t first = a->src_frames - a->npend - a->pre_frames; /* the file's first, in the source */
    uint64_t left = a->si.frames > first ? a->si.frames - first : 0;
    res->planned = limit ? limit : left;
    if (limit && a->si.frames && left < limit)
        res->planned = left;
    a->t0 = a->last_sync = now();
    if (!a->armed && !res->failed) /* the source ended, or a stop, before any frame */
        res->stopped = o->stop && *o->stop;
    /* the ring from its oldest frame, then the trigger's block */
    size_t first_part =
        a->ring_n < a->ring_cap - a->ring_head ? a->ring_n : a->ring_cap - a->ring_head;
    if (a->armed && a->ring_n &&
        (emit(a, a->ring + a->ring_head * a->fsize, first_part, res, err) < 0 ||
         emit(a, a->ring, a->ring_n - first_part, res, err) < 0))
        res->failed = 1;
    int more = a->armed;
    if (a->armed && !res->failed) {
        size_t n = a->npend;
        if (limit && res->frames + n > limit)
            n = (size_t)(limit - res->frames);
        size_t keep = quiet_cut(a, a->pend, n);
        if (emit(a, a->pend, keep, res, err) < 0)
            res->failed = 1;
        more = keep == a->npend;
    }
    while (!res->failed && more > 0)
        if ((more = block(a, limit, res, err)) < 0)
            res->failed = 1;
    finish(a, res, err);
    return 0;
}

void sl_acq_close(struct sl_acq *a)
{
    if (!a)
        return;
    if (a->f) { /* made, never recorded into: nothing refers to it */
        sl_chanfile_close(a->f, NULL);
        if (!a->recorded)
            unlink(a->path);
    }
    if (a->lockfd >= 0)
        close(a->lockfd);
    if (a->started && !a->recorded && a->d->stop) { /* armed, never recorded */
        struct sl_err ignored;
        a->d->stop(a->ctx, &ignored);
    }
    a->d->close(a->ctx);
    free(a->buf);
    free(a->ring);
    free(a->pend);
    free(a->path);
    free(a);
}

int sl_acq_run(const struct sl_acq_opts *o, struct sl_acq_result *res, struct sl_err *err)
{
    memset(res, 0, sizeof *res);
    struct sl_acq *a = sl_acq_open(o, err);
    if (!a)
        return -1;
    if (sl_acq_create(a, o->path, o->run_ini, err) < 0) {
        sl_acq_close(a);
        return -1;
    }
    int rc = sl_acq_record(a, res, err);
    sl_acq_close(a);
    return rc;
}
