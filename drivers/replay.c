/* replay.c — `replay:FILE`: a recorded file back through the live path.
 *
 * Any file libsndfile reads; raw integers for integer PCM, values as stored
 * for float files; the channel map's inputs pick the file's channels. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "drivers/driver.h"
#include "formats/chanfile.h"
#include "formats/chanmap.h"
#include "formats/runmeta.h"
#include "model/err.h"

struct replay {
    struct sl_chanfile *f;
    struct sl_chanfile_info info;
    size_t nchan;
    int inputs[SL_MAX_CHANNELS];
    void *buf;
    size_t cap;
};

static void replay_close(void *ctx)
{
    struct replay *r = ctx;
    if (!r)
        return;
    sl_chanfile_close(r->f, NULL);
    sl_chanfile_info_free(&r->info);
    free(r->buf);
    free(r);
}

static void *replay_open(const char *path, const struct sl_channel *ch, size_t nchan, double rate,
                         struct sl_stream_info *info, struct sl_err *err)
{
    if (!*path)
        return sl_err_set(err, "replay: give a file (replay:FILE)"), NULL;
    if (access(path, R_OK) != 0)
        return sl_err_set(err, "replay: %s: cannot open: %s", path, strerror(errno)), NULL;
    struct replay *r = calloc(1, sizeof *r);
    if (!r)
        return sl_err_set(err, "out of memory"), NULL;
    if (!(r->f = sl_chanfile_open(path, &r->info, err))) {
        free(r);
        return NULL;
    }
    if (r->info.rate_hz != rate) {
        sl_err_set(err, "replay: %s is at %g samples/s, not %g (--rate)", path, r->info.rate_hz,
                   rate);
        replay_close(r);
        return NULL;
    }
    for (size_t c = 0; c < nchan; c++) {
        if (ch[c].input >= r->info.channels) {
            sl_err_set(err, "replay: %s has %d channel%s; channel '%s' needs input %d", path,
                       r->info.channels, r->info.channels == 1 ? "" : "s", ch[c].name, ch[c].input);
            replay_close(r);
            return NULL;
        }
        r->inputs[c] = ch[c].input;
    }
    r->nchan = nchan;
    *info = (struct sl_stream_info){.rate_hz = rate,
                                    .nchan = nchan,
                                    .kind = r->info.is_int ? SL_RAW_INT32 : SL_RAW_DOUBLE,
                                    .bits = r->info.bits,
                                    .frames = r->info.frames};
    sl_stream_phys_identity(info);
    /* a file recorded by shakelab carries the conversion its driver used */
    info->count_offset = sl_runmeta_count_offset(r->info.run_ini);
    for (size_t c = 0; c < nchan; c++) {
        struct sl_err why;
        sl_runmeta_codes(r->info.run_ini, ch[c].input, r->info.bits, &info->code_lo[c],
                         &info->code_hi[c]);
        if (sl_runmeta_phys(r->info.run_ini, ch[c].input, info->phys[c], &info->phys_origin[c],
                            &why) < 0) {
            sl_err_set(err, "replay: %s: %s", path, why.msg);
            replay_close(r);
            return NULL;
        }
    }
    return r;
}

static long replay_read(void *ctx, void *out, size_t max, struct sl_err *err)
{
    struct replay *r = ctx;
    size_t fc = (size_t)r->info.channels, sz = r->info.is_int ? 4 : 8;
    if (max * fc > r->cap) {
        void *b = realloc(r->buf, max * fc * sz);
        if (!b)
            return sl_err_set(err, "out of memory");
        r->buf = b;
        r->cap = max * fc;
    }
    long got = sl_chanfile_read(r->f, r->buf, max, err);
    if (got <= 0)
        return got;
    if (r->info.is_int) {
        const int32_t *in = r->buf;
        int32_t *o = out;
        for (long i = 0; i < got; i++)
            for (size_t c = 0; c < r->nchan; c++)
                o[i * r->nchan + c] = in[i * fc + r->inputs[c]];
    } else {
        const double *in = r->buf;
        double *o = out;
        for (long i = 0; i < got; i++)
            for (size_t c = 0; c < r->nchan; c++)
                o[i * r->nchan + c] = in[i * fc + r->inputs[c]];
    }
    return got;
}

const struct sl_driver sl_driver_replay = {
    .version = SL_DRIVER_VERSION,
    .prefix = "replay",
    .description = "a recorded file (WAV, FLAC, W64, CAF, AIFF, ...) through the live path",
    .open = replay_open,
    .read = replay_read,
    .close = replay_close,
};
