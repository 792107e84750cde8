/* chanfile.c — channel files through libsndfile (see chanfile.h). */
#include "chanfile.h"

#include <errno.h>
#include <fcntl.h>
#include <unistd.h>
#include <math.h>
#include <sndfile.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"

struct sl_chanfile {
    SNDFILE *sf;
    char *path;
    int writing;
    int nchan;
    enum sl_cf_kind kind;
    int shift;   /* reading integers: sf_readf_int is left-justified */
    short *sbuf; /* PCM_16 conversion buffer */
    size_t sbuf_cap;
    int *ibuf; /* PCM_24 conversion buffer */
    size_t ibuf_cap;
};

static struct sl_chanfile *cf_new(const char *path)
{
    struct sl_chanfile *f = calloc(1, sizeof *f);
    if (f && !(f->path = strdup(path))) {
        free(f);
        f = NULL;
    }
    return f;
}

static void cf_free(struct sl_chanfile *f)
{
    free(f->sbuf);
    free(f->ibuf);
    free(f->path);
    free(f);
}

static int add_chunk(SNDFILE *sf, const char *id, const char *text)
{
    SF_CHUNK_INFO ci;
    memset(&ci, 0, sizeof ci);
    snprintf(ci.id, sizeof ci.id, "%s", id);
    ci.id_size = 4;
    ci.datalen = (unsigned)strlen(text);
    ci.data = (void *)text;
    return sf_set_chunk(sf, &ci);
}

struct sl_chanfile *sl_chanfile_create(const char *path, int nchan, double rate_hz,
                                       enum sl_cf_kind kind, const char *run_ini,
                                       const char *map_ini, const char *comment, struct sl_err *err)
{
    static const int sub[] = {
        0, SF_FORMAT_PCM_16, SF_FORMAT_PCM_32, SF_FORMAT_FLOAT, SF_FORMAT_DOUBLE, SF_FORMAT_PCM_24};
    if (kind < SL_CF_INT16 || kind > SL_CF_INT24 || nchan < 1 || nchan > 1024) {
        sl_err_set(err, "%s: bad channel file layout (%d channels)", path, nchan);
        return NULL;
    }
    if (!(rate_hz >= 1.0) || rate_hz != floor(rate_hz) || rate_hz > 1e6) {
        sl_err_set(err, "%s: a channel file needs a whole number of samples/s (got %g)", path,
                   rate_hz);
        return NULL;
    }
    struct sl_chanfile *f = cf_new(path);
    if (!f) {
        sl_err_set(err, "out of memory");
        return NULL;
    }
    SF_INFO info = {
        .samplerate = (int)rate_hz, .channels = nchan, .format = SF_FORMAT_WAV | sub[kind]};
    /* a new file, never one that is there: it may be another run's */
    int fd = open(path, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        sl_err_set(err,
                   errno == EEXIST ? "%s: cannot create: the file exists (another run's?); it is "
                                     "left as it is"
                                   : "%s: cannot create: %s",
                   path, strerror(errno));
        cf_free(f);
        return NULL;
    }
    f->sf = sf_open_fd(fd, SFM_WRITE, &info, SF_TRUE);
    if (!f->sf) {
        sl_err_set(err, "%s: cannot create: %s", path, sf_strerror(NULL));
        close(fd);
        unlink(path);
        cf_free(f);
        return NULL;
    }
    f->writing = 1;
    f->nchan = nchan;
    f->kind = kind;
    sf_command(f->sf, SFC_SET_UPDATE_HEADER_AUTO, NULL, SF_TRUE);
    int rc = 0;
    if (run_ini && *run_ini)
        rc = add_chunk(f->sf, "slrn", run_ini);
    if (!rc && map_ini && *map_ini)
        rc = add_chunk(f->sf, "slmp", map_ini);
    /* in the header, with the chunks, so that a run whose recorder died has it */
    if (!rc && comment && *comment)
        rc = sf_set_string(f->sf, SF_STR_COMMENT, comment);
    if (rc) {
        sl_err_set(err, "%s: cannot write the metadata: %s", path, sf_error_number(rc));
        sf_close(f->sf);
        unlink(path);
        cf_free(f);
        return NULL;
    }
    return f;
}

int sl_chanfile_write(struct sl_chanfile *f, const void *frames, size_t n, size_t *written,
                      struct sl_err *err)
{
    sf_count_t done;
    if (written)
        *written = 0;
    if (SL_NEVER(!f->writing))
        return sl_err_set(err, "%s: not open for writing", f->path);
    size_t ns = n * (size_t)f->nchan;
    switch (f->kind) {
    case SL_CF_INT16: {
        if (ns > f->sbuf_cap) {
            short *b = realloc(f->sbuf, ns * sizeof *b);
            if (!b)
                return sl_err_set(err, "out of memory");
            f->sbuf = b;
            f->sbuf_cap = ns;
        }
        const int32_t *in = frames;
        for (size_t i = 0; i < ns; i++) {
            if (in[i] < -32768 || in[i] > 32767)
                return sl_err_set(err, "%s: count %d does not fit 16 bits", f->path, (int)in[i]);
            f->sbuf[i] = (short)in[i];
        }
        done = sf_writef_short(f->sf, f->sbuf, (sf_count_t)n);
        break;
    }
    case SL_CF_INT32:
        done = sf_writef_int(f->sf, frames, (sf_count_t)n);
        break;
    case SL_CF_INT24: {
        /* libsndfile takes 24-bit data left-justified in an int */
        if (ns > f->ibuf_cap) {
            int *b = realloc(f->ibuf, ns * sizeof *b);
            if (!b)
                return sl_err_set(err, "out of memory");
            f->ibuf = b;
            f->ibuf_cap = ns;
        }
        const int32_t *in = frames;
        for (size_t i = 0; i < ns; i++) {
            if (in[i] < -8388608 || in[i] > 8388607)
                return sl_err_set(err, "%s: count %d does not fit 24 bits", f->path, (int)in[i]);
            f->ibuf[i] = (int)((uint32_t)in[i] << 8);
        }
        done = sf_writef_int(f->sf, f->ibuf, (sf_count_t)n);
        break;
    }
    default:
        done = sf_writef_double(f->sf, frames, (sf_count_t)n);
        break;
    }
    if (written)
        *written = done > 0 ? (size_t)done : 0;
    if (done != (sf_count_t)n)
        return sl_err_set(err, "%s: write failed after %lld of %zu frames: %s", f->path,
                          (long long)done, n, sf_strerror(f->sf));
    return 0;
}

int sl_chanfile_sync(struct sl_chanfile *f, struct sl_err *err)
{
    if (SL_NEVER(!f->writing))
        return sl_err_set(err, "%s: not open for writing", f->path);
    sf_write_sync(f->sf);
    int e = sf_error(f->sf);
    if (e)
        return sl_err_set(err, "%s: %s", f->path, sf_error_number(e));
    return 0;
}

static char *get_chunk(SNDFILE *sf, const char *id)
{
    SF_CHUNK_INFO ci;
    memset(&ci, 0, sizeof ci);
    snprintf(ci.id, sizeof ci.id, "%s", id);
    ci.id_size = 4;
    SF_CHUNK_ITERATOR *it = sf_get_chunk_iterator(sf, &ci);
    if (!it)
        return NULL;
    memset(&ci, 0, sizeof ci);
    if (sf_get_chunk_size(it, &ci) != SF_ERR_NO_ERROR || ci.datalen > (1u << 24))
        return NULL;
    char *buf = calloc(1, ci.datalen + 1);
    if (!buf)
        return NULL;
    ci.data = buf;
    if (sf_get_chunk_data(it, &ci) != SF_ERR_NO_ERROR) {
        free(buf);
        return NULL;
    }
    return buf;
}

struct sl_chanfile *sl_chanfile_open(const char *path, struct sl_chanfile_info *info,
                                     struct sl_err *err)
{
    memset(info, 0, sizeof *info);
    struct sl_chanfile *f = cf_new(path);
    if (!f) {
        sl_err_set(err, "out of memory");
        return NULL;
    }
    SF_INFO si = {0};
    f->sf = sf_open(path, SFM_READ, &si);
    if (!f->sf) {
        sl_err_set(err, "%s: not a readable sound file: %s", path, sf_strerror(NULL));
        cf_free(f);
        return NULL;
    }
    f->nchan = si.channels;
    int sub = si.format & SF_FORMAT_SUBMASK;
    int bits = sub == SF_FORMAT_PCM_S8 || sub == SF_FORMAT_PCM_U8 ? 8
               : sub == SF_FORMAT_PCM_16                          ? 16
               : sub == SF_FORMAT_PCM_24                          ? 24
               : sub == SF_FORMAT_PCM_32                          ? 32
                                                                  : 0;
    info->channels = si.channels;
    info->rate_hz = si.samplerate;
    info->frames = si.frames > 0 ? (uint64_t)si.frames : 0;
    info->is_int = bits > 0;
    info->bits = bits;
    info->kind = bits == 0    ? (sub == SF_FORMAT_DOUBLE ? SL_CF_DOUBLE : SL_CF_FLOAT)
                 : bits <= 16 ? SL_CF_INT16
                 : bits <= 24 ? SL_CF_INT24
                              : SL_CF_INT32;
    f->kind = info->kind;
    f->shift = bits ? 32 - bits : 0;
    SF_FORMAT_INFO fi = {.format = si.format & SF_FORMAT_TYPEMASK};
    const char *major = sf_command(NULL, SFC_GET_FORMAT_INFO, &fi, sizeof fi) == 0 ? fi.name : "?";
    snprintf(info->format, sizeof info->format, "%s, %s", major,
             bits ? (bits == 8    ? "8-bit PCM"
                     : bits == 16 ? "16-bit PCM"
                     : bits == 24 ? "24-bit PCM"
                                  : "32-bit PCM")
                  : (sub == SF_FORMAT_DOUBLE ? "double" : "float"));
    if (!bits)
        sf_command(f->sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
    info->run_ini = get_chunk(f->sf, "slrn");
    info->map_ini = get_chunk(f->sf, "slmp");
    return f;
}

long sl_chanfile_read(struct sl_chanfile *f, void *frames, size_t max, struct sl_err *err)
{
    if (SL_NEVER(f->writing))
        return sl_err_set(err, "%s: not open for reading", f->path);
    sf_count_t got;
    if (f->kind == SL_CF_INT16 || f->kind == SL_CF_INT24 || f->kind == SL_CF_INT32) {
        int32_t *out = frames;
        got = sf_readf_int(f->sf, out, (sf_count_t)max);
        if (got > 0 && f->shift)
            for (size_t i = 0; i < (size_t)got * (size_t)f->nchan; i++)
                out[i] >>= f->shift; /* arithmetic on every compiler we build with */
    } else {
        got = sf_readf_double(f->sf, frames, (sf_count_t)max);
    }
    if (got < 0 || (got == 0 && sf_error(f->sf)))
        return sl_err_set(err, "%s: read failed: %s", f->path, sf_strerror(f->sf));
    return (long)got;
}

void sl_chanfile_info_free(struct sl_chanfile_info *info)
{
    free(info->run_ini);
    free(info->map_ini);
    info->run_ini = info->map_ini = NULL;
}

int sl_chanfile_close(struct sl_chanfile *f, struct sl_err *err)
{
    if (!f)
        return 0;
    int rc = 0;
    if (f->writing) {
        sf_write_sync(f->sf);
        int e = sf_error(f->sf);
        if (e)
            rc = sl_err_set(err, "%s: %s", f->path, sf_error_number(e));
    }
    if (sf_close(f->sf) != 0 && rc == 0)
        rc = sl_err_set(err, "%s: close failed", f->path);
    cf_free(f);
    return rc;
}
