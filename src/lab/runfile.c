/* runfile.c — a stored run's file, read back (see runfile.h). */
#include "runfile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "formats/hash.h"
#include "formats/runmeta.h"
#include "lab/drive.h"
#include "lab/runmodel.h"
#include "model/err.h"
#include "store/runs.h"
#include "store/store.h"

void sl_lab_runfile_close(struct sl_lab_runfile *rf)
{
    sl_chanfile_close(rf->f, NULL);
    sl_chanfile_info_free(&rf->info);
    free(rf->map);
    free(rf->path);
    memset(rf, 0, sizeof *rf);
}

/* the conversion of each map channel, from the file's own lines */
static int conversions(struct sl_lab_runfile *rf, struct sl_err *err)
{
    for (size_t c = 0; c < rf->map->n; c++) {
        const struct sl_channel *q = &rf->map->ch[c];
        if (q->input >= rf->info.channels)
            return sl_err_set(err, "%s: channel '%s' is input %d of %d", rf->path, q->name,
                              q->input, rf->info.channels);
        double p[4], origin;
        struct sl_err why;
        if (sl_runmeta_phys(rf->info.run_ini, q->input, p, &origin, &why) < 0)
            return sl_err_set(err, "%s: %s", rf->path, why.msg);
        sl_si_conv_init(&rf->conv[c], q, p, origin);
        int32_t lo, hi;
        sl_runmeta_codes(rf->info.run_ini, q->input, rf->info.bits, &lo, &hi);
        sl_si_conv_codes(&rf->conv[c], lo, hi);
        rf->col[c] = (size_t)q->input;
    }
    return 0;
}

/* the map inside the file, and each channel's conversion */
static int map_inside(struct sl_lab_runfile *rf, struct sl_err *err)
{
    if (!(rf->map = malloc(sizeof *rf->map)))
        return sl_err_set(err, "out of memory");
    if (!rf->info.map_ini)
        return sl_err_set(err, "%s: no channel map inside (not recorded by shakelab)", rf->path);
    if (!rf->info.run_ini)
        return sl_err_set(err, "%s: no run metadata inside (not recorded by shakelab)", rf->path);
    if (sl_chanmap_parse(rf->info.map_ini, rf->path, rf->map, err) < 0)
        return -1;
    return conversions(rf, err);
}

int sl_lab_runfile_own(struct sl_store *st, int64_t run_id, const char *path, const char *run_ini,
                       const char *sha256, struct sl_err *err)
{
    char ident[33];
    if (sl_store_identity(st, ident, err) < 0)
        return -1;
    return sl_lab_runfile_is(run_id, ident, path, run_ini, sha256, err);
}

int sl_lab_runfile_is(int64_t run_id, const char *ident, const char *path, const char *run_ini,
                      const char *sha256, struct sl_err *err)
{
    char v[64];
    long long id = sl_runmeta_get(run_ini, "run_id", v, sizeof v) == 0 ? atoll(v) : -1;
    if (id != run_id)
        return sl_err_set(err,
                          "%s is not run %lld's file: it holds %s%s (another store's, or a "
                          "file put in its place)",
                          path, (long long)run_id, id >= 0 ? "run " : "no run id",
                          id >= 0 ? v : "");
    /* the store's identity, in every file written since stores had one */
    if (sl_runmeta_get(run_ini, "store", v, sizeof v) == 0 && *v && strcmp(v, ident))
        return sl_err_set(err,
                          "%s is not run %lld's file: it holds run %lld of another store (%s; "
                          "this one is %s)",
                          path, (long long)run_id, id, v, ident);
    if (sha256 && *sha256) {
        char hex[65];
        if (sl_sha256_file(path, hex, err) < 0)
            return -1;
        if (strcmp(hex, sha256))
            return sl_err_set(err,
                              "%s has changed since run %lld was recorded (SHA-256 %.12s..., "
                              "recorded %.12s...)",
                              path, (long long)run_id, hex, sha256);
    }
    return 0;
}

int sl_lab_runfile_open_ref(const struct sl_lab_runfile_ref *ref, struct sl_lab_runfile *rf,
                            struct sl_err *err)
{
    memset(rf, 0, sizeof *rf);
    rf->targets = ref->targets;
    if (!*ref->path)
        return sl_err_set(err, "run %lld has no file", (long long)ref->run_id);
    if (!(rf->path = strdup(ref->path)))
        return sl_err_set(err, "out of memory");
    if (!(rf->f = sl_chanfile_open(rf->path, &rf->info, err)) ||
        sl_lab_runfile_is(ref->run_id, ref->ident, rf->path, rf->info.run_ini, ref->sha256, err) <
            0 ||
        map_inside(rf, err) < 0) {
        sl_lab_runfile_close(rf);
        return -1;
    }
    return 0;
}

int sl_lab_runfile_open(struct sl_store *st, int64_t run_id, struct sl_lab_runfile *rf,
                        struct sl_err *err)
{
    memset(rf, 0, sizeof *rf);
    struct sl_run_info ri;
    char ident[33];
    int found = sl_store_run_get(st, run_id, &ri, err);
    if (found < 0)
        return -1;
    if (found == 0)
        return sl_err_set(err, "%s: no run %lld", sl_store_path(st), (long long)run_id);
    int rc = sl_store_identity(st, ident, err);
    if (rc == 0) {
        struct sl_lab_runfile_ref ref = {
            .run_id = run_id,
            .path = ri.file_path,
            .ident = ident,
            .sha256 = ri.sha256,
            .targets = {ri.target_hpga_g, ri.target_k, ri.marker_left_m, ri.marker_right_m}};
        rc = sl_lab_runfile_open_ref(&ref, rf, err);
    }
    sl_run_info_free(&ri);
    return rc;
}

int sl_lab_runfile_at(const char *path, struct sl_lab_runfile *rf, struct sl_err *err)
{
    memset(rf, 0, sizeof *rf);
    rf->targets = (struct sl_reduce_targets){NAN, NAN, NAN, NAN};
    if (!(rf->path = strdup(path)))
        return sl_err_set(err, "out of memory");
    if (!(rf->f = sl_chanfile_open(rf->path, &rf->info, err)) || map_inside(rf, err) < 0) {
        sl_lab_runfile_close(rf);
        return -1;
    }
    return 0;
}

int sl_lab_runfile_reduce(struct sl_lab_runfile *rf, const struct sl_reduce_opts *o,
                          const struct sl_lab_drive *drive, const struct sl_lab_friction_mu *fric,
                          struct sl_reduction *out, struct sl_err *err)
{
    size_t chunk = 4096;
    struct sl_reduce_channel ch[SL_MAX_CHANNELS];
    sl_reduce_channels(rf->map, ch);
    void *raw = sl_lab_runfile_buffer(rf, chunk);
    struct sl_reducer *r = raw ? sl_reducer_new(rf->info.rate_hz, ch, rf->map->n, o, err) : NULL;
    if (r)
        sl_reducer_keep_table_h(r); /* the spectrum check and the model at the input */
    int rc = -1;
    if (!raw)
        sl_err_set(err, "out of memory");
    long got = -1;
    while (r && (got = sl_chanfile_read(rf->f, raw, chunk, err)) > 0)
        if (sl_reducer_feed_raw(r, rf->conv, rf->col, raw, rf->info.is_int,
                                (size_t)rf->info.channels, (size_t)got, err) < 0)
            break;
    if (r && got == 0 && (rc = sl_reducer_finish(r, &rf->targets, out, err)) == 0) {
        size_t nh;
        const double *h = sl_reducer_table_h(r, &nh);
        if (drive)
            sl_lab_drive_judge(drive, h, nh, rf->info.rate_hz, out);
        rc = sl_lab_run_model(r, rf->info.rate_hz, fric, out, err);
    }
    sl_reducer_free(r);
    free(raw);
    return rc;
}

void *sl_lab_runfile_buffer(const struct sl_lab_runfile *rf, size_t frames)
{
    return malloc(frames * (size_t)rf->info.channels *
                  (rf->info.is_int ? sizeof(int32_t) : sizeof(double)));
}

int sl_lab_series_load(struct sl_store *st, int64_t run_id, struct sl_lab_series *rs,
                       struct sl_err *err)
{
    memset(rs, 0, sizeof *rs);
    struct sl_lab_runfile rf;
    if (sl_lab_runfile_open(st, run_id, &rf, err) < 0)
        return -1;
    size_t n = (size_t)rf.info.frames, nc = (size_t)rf.info.channels, chunk = 8192;
    size_t nmap = rf.map->n;
    void *raw = sl_lab_runfile_buffer(&rf, chunk);
    double *si = malloc((n ? n : 1) * (nmap ? nmap : 1) * sizeof *si);
    int rc = -1;
    if (!raw || !si) {
        sl_err_set(err, "out of memory");
        goto out;
    }
    size_t done = 0;
    while (done < n) {
        long got = sl_chanfile_read(rf.f, raw, n - done < chunk ? n - done : chunk, err);
        if (got < 0)
            goto out;
        if (got == 0)
            break;
        for (size_t c = 0; c < nmap; c++) {
            const void *src = rf.info.is_int ? (const void *)((int32_t *)raw + rf.col[c])
                                             : (const void *)((double *)raw + rf.col[c]);
            sl_si_conv_apply(&rf.conv[c], src, rf.info.is_int, nc, (size_t)got, si + c * n + done);
        }
        done += (size_t)got;
    }
    sl_reduce_channels(rf.map, rs->ch);
    for (size_t c = 0; c < nmap; c++) { /* channels laid out done apart */
        if (done != n && c > 0)
            memmove(si + c * done, si + c * n, done * sizeof(double));
        rs->ch[c].x = si + c * done;
    }
    rs->si = si;
    si = NULL;
    rs->map = rf.map; /* the names the channels point to */
    rf.map = NULL;
    rs->n = done;
    rs->nchan = nmap;
    rs->rate_hz = rf.info.rate_hz;
    rs->targets = rf.targets;
    rc = 0;
out:
    sl_lab_runfile_close(&rf);
    free(raw);
    free(si);
    return rc;
}

void sl_lab_series_free(struct sl_lab_series *rs)
{
    free(rs->map);
    free(rs->si);
    memset(rs, 0, sizeof *rs);
}
