/* record.c — a run from the driver to the store (see record.h). */
#include "record.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "drivers/driver.h"
#include "formats/chanmap.h"
#include "formats/hash.h"
#include "formats/runmeta.h"
#include "lab/runs.h"
#include "store/runs.h"

int sl_lab_out_dir(const char *dir, struct sl_err *err)
{
    size_t len = strlen(dir);
    char *buf = malloc(len + 1);
    if (!buf)
        return sl_err_set(err, "out of memory");
    memcpy(buf, dir, len + 1);
    int rc = 0;
    for (char *p = buf + 1; *p && rc == 0; p++)
        if (*p == '/') {
            *p = 0;
            if (mkdir(buf, 0777) < 0 && errno != EEXIST)
                rc = -1;
            *p = '/';
        }
    if (rc == 0 && mkdir(buf, 0777) < 0 && errno != EEXIST)
        rc = -1;
    free(buf);
    if (rc < 0 || access(dir, W_OK) != 0)
        return sl_err_set(err, "%s: cannot write there: %s", dir, strerror(errno));
    return 0;
}

/* the acquisition's sink: each block through the reducer, converted as
 * the file will be read (the driver's conversion, then the map's) */
struct stream_reduce {
    const struct sl_chanmap *map;
    const struct sl_reduce_opts *o;
    struct sl_reducer *r;
    struct sl_si_conv conv[SL_MAX_CHANNELS];
    size_t col[SL_MAX_CHANNELS];
    int failed;
    struct sl_err *err;
};

static void stream_reduce_block(void *user, const struct sl_stream_info *si, const void *frames,
                                size_t n)
{
    struct stream_reduce *s = user;
    if (s->failed)
        return;
    if (!s->r) {
        struct sl_reduce_channel ch[SL_MAX_CHANNELS];
        sl_reduce_channels(s->map, ch);
        for (size_t c = 0; c < s->map->n; c++) {
            sl_si_conv_init(&s->conv[c], &s->map->ch[c], si->phys[c], si->phys_origin[c]);
            s->col[c] = c;
        }
        if (!(s->r = sl_reducer_new(si->rate_hz, ch, s->map->n, s->o, s->err))) {
            s->failed = 1;
            return;
        }
    }
    if (sl_reducer_feed_raw(s->r, s->conv, s->col, frames, si->kind == SL_RAW_INT32, si->nchan, n,
                            s->err) < 0)
        s->failed = 1;
}

/* the acquisition with the reducer as its sink; returns what sl_acq_run
 * does, *reduced saying whether red holds the reduction (else rerr why) */
static int acquire_reduced(const struct sl_acq_opts *ao, const struct sl_reduce_opts *ro,
                           const struct sl_reduce_targets *t, struct sl_acq_result *res,
                           struct sl_reduction *red, int *reduced, struct sl_err *e,
                           struct sl_err *rerr)
{
    struct stream_reduce sr = {.map = ao->map, .o = ro, .err = rerr};
    struct sl_acq_opts o = *ao;
    o.sink = stream_reduce_block;
    o.sink_user = &sr;
    *reduced = 0;
    sl_err_set(rerr, "nothing was recorded");
    int rc = sl_acq_run(&o, res, e);
    if (rc == 0 && sr.r && !sr.failed && sl_reducer_finish(sr.r, t, red, rerr) == 0)
        *reduced = 1;
    sl_reducer_free(sr.r);
    return rc;
}

int sl_lab_record(struct sl_store *st, const struct sl_lab_record *r, struct sl_lab_recorded *res,
                  struct sl_err *err)
{
    memset(res, 0, sizeof *res);
    struct sl_reduce_opts ro;
    if (r->reduce)
        ro = *r->reduce;
    else
        sl_reduce_defaults(&ro);
    char *map_text = sl_chanmap_format_alloc(r->map);
    if (!map_text)
        return sl_err_set(err, "out of memory");
    struct sl_run_new rn = {.label = r->label,
                            .record_name = r->record_name,
                            .target_hpga_g = r->target_hpga_g,
                            .target_k = r->target_k,
                            .rep = r->rep,
                            .driver_uri = r->uri,
                            .rate_hz = r->rate_hz,
                            .channel_map = map_text,
                            .out_dir = r->out_dir};
    int rc = sl_store_run_begin(st, &rn, r->map, &res->run_id, &res->path, err);
    free(map_text);
    if (rc < 0)
        return -1;
    struct sl_run_meta meta = {.run_id = res->run_id,
                               .driver = r->uri,
                               .rate_hz = r->rate_hz,
                               .label = r->label,
                               .record_name = r->record_name,
                               .target_hpga_g = r->target_hpga_g,
                               .target_k = r->target_k,
                               .rep = r->rep};
    char *run_ini = sl_runmeta_format(&meta);
    if (!run_ini) {
        sl_err_set(err, "out of memory");
        sl_store_run_unstarted(st, res->run_id, err->msg, NULL);
        return -1;
    }
    struct sl_acq_opts ao = {.uri = r->uri,
                             .map = r->map,
                             .rate_hz = r->rate_hz,
                             .duration_s = r->duration_s,
                             .speed = r->speed,
                             .path = res->path,
                             .run_ini = run_ini,
                             .stop = r->stop,
                             .live = r->live};
    struct sl_reduce_targets t = {r->target_hpga_g, r->target_k, NAN, NAN};
    struct sl_reduction red;
    int reduced;
    rc = acquire_reduced(&ao, &ro, &t, &res->acq, &red, &reduced, &res->acq_err, &res->reduce_err);
    free(run_ini);
    if (rc < 0) {
        /* the source could not be opened: nothing was recorded, no file made */
        sl_store_run_unstarted(st, res->run_id, res->acq_err.msg, NULL);
        *err = res->acq_err;
        return -1;
    }
    struct sl_err he;
    res->hashed = sl_sha256_file(res->path, res->sha256, &he) == 0;
    if (!res->hashed)
        res->sha256[0] = 0;
    const char *message = res->acq.failed    ? res->acq_err.msg
                          : res->acq.stopped ? "stopped by a signal"
                                             : NULL;
    res->logged =
        sl_store_run_end(st, res->run_id, res->acq.failed ? "failed" : "complete", res->acq.frames,
                         res->hashed ? res->sha256 : NULL, message, &res->log_err) == 0;
    /* the reduction, made as the run streamed by */
    res->reducible = res->acq.frames >= 3;
    if (res->reducible && reduced)
        res->reduced = sl_lab_reduction_save(st, res->run_id, &ro, &red, &res->reduce_err) == 0;
    return 0;
}

void sl_lab_recorded_free(struct sl_lab_recorded *res)
{
    free(res->path);
    res->path = NULL;
}
