/* drivefile.c — drive files (see drivefile.h). */
#include "drivefile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "formats/chanfile.h"
#include "formats/escape.h"
#include "formats/ini.h"
#include "model/err.h"
#include "model/units.h"

static const char *const column[6] = {"acc_h_g",  "acc_v_g",   "vel_h_m_s",
                                      "disp_h_m", "vel_v_m_s", "disp_v_m"};

int sl_drive_signal_alloc(struct sl_drive_signal *s, size_t n, double rate_hz, struct sl_err *err)
{
    *s = (struct sl_drive_signal){.n = n, .rate_hz = rate_hz};
    double *b = n && n < SIZE_MAX / (6 * sizeof *b) ? malloc(6 * n * sizeof *b) : NULL;
    if (!b)
        return sl_err_set(err, "out of memory (%zu samples)", n);
    s->acc_h_ms2 = b;
    s->acc_v_ms2 = b + n;
    s->vel_h_ms = b + 2 * n;
    s->disp_h_m = b + 3 * n;
    s->vel_v_ms = b + 4 * n;
    s->disp_v_m = b + 5 * n;
    return 0;
}

void sl_drive_signal_free(struct sl_drive_signal *s)
{
    free(s->acc_h_ms2);
    *s = (struct sl_drive_signal){0};
}

/* sample i of column c, in the column's unit (a zero never "-0") */
static double value(const struct sl_drive_signal *s, int c, size_t i)
{
    double v;
    switch (c) {
    case 0:
        v = s->acc_h_ms2[i] / SL_G;
        break;
    case 1:
        v = s->acc_v_ms2[i] / SL_G;
        break;
    case 2:
        v = s->vel_h_ms[i];
        break;
    case 3:
        v = s->disp_h_m[i];
        break;
    case 4:
        v = s->vel_v_ms[i];
        break;
    default:
        v = s->disp_v_m[i];
        break;
    }
    return v + 0.0;
}

/* v with dec decimals (at most 10), trailing zeros dropped, at p: the
 * end. Integer arithmetic (printf's %g is twenty times slower); values too
 * large for it go through printf. */
static char *fixed(char *p, double v, int dec)
{
    static const long long pow10[] = {
        1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000, 10000000000LL};
    long long scale = pow10[dec];
    if (!(fabs(v) < 1e8))
        return p + sprintf(p, "%.*g", dec, v);
    long long q = llround(v * (double)scale);
    if (q < 0) {
        *p++ = '-';
        q = -q;
    }
    long long ip = q / scale, fp = q % scale;
    char d[24];
    int nd = 0;
    do
        d[nd++] = (char)('0' + ip % 10);
    while ((ip /= 10) > 0);
    while (nd)
        *p++ = d[--nd];
    if (fp) {
        *p++ = '.';
        for (int k = dec - 1; k >= 0; k--) {
            d[k] = (char)('0' + fp % 10);
            fp /= 10;
        }
        int last = dec;
        while (last > 0 && d[last - 1] == '0')
            last--;
        for (int k = 0; k < last; k++)
            *p++ = d[k];
    }
    return p;
}

static char *temp_name(const char *path)
{
    size_t n = strlen(path) + 32;
    char *t = malloc(n);
    if (t)
        snprintf(t, n, "%s.tmp-%ld", path, (long)getpid());
    return t;
}

static int write_csv(const char *path, const char *tmp, const struct sl_drive_meta *m,
                     const struct sl_drive_signal *s, struct sl_err *err)
{
    FILE *f = fopen(tmp, "w");
    if (!f)
        return sl_err_set(err, "%s: cannot write: %s", path, strerror(errno));
    char *b = malloc(1 << 16);
    if (b)
        setvbuf(f, b, _IOFBF, 1 << 16);
    fprintf(f, "# shakelab drive file: record %s at %.9g g, k %.9g, rep %ld", m->record, m->hpga_g,
            m->k, m->rep);
    if (m->plan && *m->plan)
        fprintf(f, "; plan %s, planned run %lld", m->plan, (long long)m->plan_run_id);
    fprintf(f, "\n# rate_hz = %.17g\n# correction: %s; taper %.9g s\n", s->rate_hz, m->method,
            m->taper_s);
    fprintf(f,
            "# before it (scaled to the HPGA): end velocity %.6g m/s, end displacement %.6g m; "
            "after: %.3g m/s, %.3g m\n",
            m->v_end_raw_ms, m->d_end_raw_m, s->vel_h_ms[s->n - 1], s->disp_h_m[s->n - 1]);
    double ph = 0, pv = 0, pd = 0;
    for (size_t i = 0; i < s->n; i++) {
        ph = fmax(ph, fabs(s->acc_h_ms2[i]));
        pv = fmax(pv, fabs(s->vel_h_ms[i]));
        pd = fmax(pd, fabs(s->disp_h_m[i]));
    }
    fprintf(f, "# peaks at this rate: acc_h %.6g g, vel_h %.6g m/s, disp_h %.6g m\n", ph / SL_G, pv,
            pd);
    if (m->table && *m->table)
        fprintf(f, "# within the limits of %s\n", m->table);
    fputs("time_s", f);
    for (int c = 0; c < 6; c++)
        fprintf(f, ",%s", column[c]);
    fputc('\n', f);
    char row[7 * 40];
    for (size_t i = 0; i < s->n; i++) {
        char *p = fixed(row, (double)i / s->rate_hz, 10);
        for (int c = 0; c < 6; c++) {
            *p++ = ',';
            p = fixed(p, value(s, c, i), 9);
        }
        *p++ = '\n';
        fwrite(row, 1, (size_t)(p - row), f);
    }
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    free(b);
    if (bad)
        return sl_err_set(err, "%s: write error: %s", path, strerror(errno));
    return 0;
}

static char *drive_ini(const struct sl_drive_meta *m, double rate_hz)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return NULL;
    char *plan = sl_escape(m->plan), *record = sl_escape(m->record), *method = sl_escape(m->method);
    char *table = sl_escape(m->table);
    int ok = plan && record && method && table;
    if (ok) {
        fprintf(f,
                "[drive]\nshakelab = %s\nplan = %s\nplan_run_id = %lld\nrecord = %s\n"
                "hpga_g = %.17g\nk = %.17g\nrep = %ld\nrate_hz = %.17g\nmethod = %s\n"
                "taper_s = %.17g\nv_end_raw_m_s = %.17g\nd_end_raw_m = %.17g\ntable = %s\n"
                "store = %s\n",
                SL_VERSION, plan, (long long)m->plan_run_id, record, m->hpga_g, m->k, m->rep,
                rate_hz, method, m->taper_s, m->v_end_raw_ms, m->d_end_raw_m, table,
                m->store ? m->store : "");
        for (int c = 0; c < 6; c++)
            fprintf(f, "channel%d = %s\n", c, column[c]);
    }
    free(plan);
    free(record);
    free(method);
    free(table);
    if (fclose(f) != 0 || !ok) {
        free(text);
        return NULL;
    }
    return text;
}

static int write_wav(const char *path, const char *tmp, const struct sl_drive_meta *m,
                     const struct sl_drive_signal *s, struct sl_err *err)
{
    char *ini = drive_ini(m, s->rate_hz);
    if (!ini)
        return sl_err_set(err, "out of memory");
    struct sl_err e;
    struct sl_chanfile *f =
        sl_chanfile_create(tmp, 6, s->rate_hz, SL_CF_DOUBLE, ini, NULL, NULL, &e);
    free(ini);
    if (!f)
        return sl_err_set(err, "%s: %s", path, e.msg);
    double frames[6 * 1024];
    int rc = 0;
    for (size_t at = 0; at < s->n && rc == 0; at += 1024) {
        size_t k = s->n - at < 1024 ? s->n - at : 1024;
        for (size_t i = 0; i < k; i++)
            for (int c = 0; c < 6; c++)
                frames[6 * i + c] = value(s, c, at + i);
        rc = sl_chanfile_write(f, frames, k, NULL, &e);
    }
    if (sl_chanfile_close(f, rc ? NULL : &e) < 0)
        rc = -1;
    return rc ? sl_err_set(err, "%s: %s", path, e.msg) : 0;
}

int sl_drivefile_write(const char *csv_path, const char *wav_path, const struct sl_drive_meta *m,
                       const struct sl_drive_signal *s, struct sl_err *err)
{
    if (SL_NEVER(s->n < 1 || !(s->rate_hz > 0)))
        return sl_err_set(err, "drive file: no samples");
    char *tc = csv_path ? temp_name(csv_path) : NULL, *tw = wav_path ? temp_name(wav_path) : NULL;
    int rc = (csv_path && !tc) || (wav_path && !tw) ? sl_err_set(err, "out of memory") : 0;
    if (rc == 0 && tc)
        rc = write_csv(csv_path, tc, m, s, err);
    if (rc == 0 && tw)
        rc = write_wav(wav_path, tw, m, s, err);
    if (rc == 0 && tc && rename(tc, csv_path) != 0)
        rc = sl_err_set(err, "%s: cannot rename into place: %s", csv_path, strerror(errno));
    if (rc == 0 && tw && rename(tw, wav_path) != 0)
        rc = sl_err_set(err, "%s: cannot rename into place: %s", wav_path, strerror(errno));
    if (rc < 0) { /* nothing half-written left behind */
        if (tc)
            unlink(tc);
        if (tw)
            unlink(tw);
    }
    free(tc);
    free(tw);
    return rc;
}

struct meta_read {
    struct sl_drive_loaded *d;
    int drive, channels, bad;
};

static int on_key(void *user, const struct sl_ini_pos *at, const char *key, const char *value)
{
    struct meta_read *r = user;
    if (strcmp(at->section, "drive"))
        return 1;
    r->drive = 1;
    char *end = NULL;
    if (!strcmp(key, "plan") || !strcmp(key, "record")) {
        char **dst = !strcmp(key, "plan") ? &r->d->plan : &r->d->record;
        free(*dst);
        if (!(*dst = strdup(value)))
            r->bad = 1;
        else
            sl_unescape(*dst);
    } else if (!strcmp(key, "plan_run_id")) {
        r->d->plan_run_id = strtoll(value, &end, 10);
    } else if (!strcmp(key, "hpga_g")) {
        r->d->hpga_g = strtod(value, &end);
    } else if (!strcmp(key, "k")) {
        r->d->k = strtod(value, &end);
    } else if (!strcmp(key, "rep")) {
        r->d->rep = strtol(value, &end, 10);
    } else if (!strncmp(key, "channel", 7) && key[7] >= '0' && key[7] <= '5' && !key[8]) {
        r->channels += !strcmp(value, column[key[7] - '0']);
    }
    if (end && (*end || end == value))
        r->bad = 1;
    return 1;
}

void sl_drive_loaded_free(struct sl_drive_loaded *d)
{
    sl_drive_signal_free(&d->s);
    free(d->plan);
    free(d->record);
    *d = (struct sl_drive_loaded){0};
}

int sl_drivefile_read(const char *path, struct sl_drive_loaded *d, struct sl_err *err)
{
    *d = (struct sl_drive_loaded){.hpga_g = NAN, .k = NAN, .rep = -1};
    struct sl_chanfile_info info;
    struct sl_err e;
    struct sl_chanfile *f = sl_chanfile_open(path, &info, &e);
    if (!f)
        return sl_err_set(err, "%s", e.msg);
    struct meta_read r = {.d = d};
    int rc = 0;
    if (info.run_ini && sl_ini_parse(info.run_ini, on_key, &r) < 0)
        rc = sl_err_set(err, "%s: out of memory", path);
    else if (!r.drive || r.bad || r.channels != 6 || !d->record)
        rc = sl_err_set(err,
                        "%s: not a drive file (no whole [drive] metadata naming its six "
                        "channels; 'shakelab drive' writes one)",
                        path);
    else if (info.channels != 6 || info.is_int || !(info.rate_hz > 0) || info.frames < 2)
        rc = sl_err_set(err, "%s: a drive file holds six float channels, two frames or more", path);
    else if (sl_drive_signal_alloc(&d->s, (size_t)info.frames, info.rate_hz, err) < 0)
        rc = -1;
    double frames[6 * 1024];
    for (size_t at = 0; rc == 0 && at < d->s.n;) {
        long got = sl_chanfile_read(f, frames, 1024, &e);
        if (got <= 0) {
            rc = sl_err_set(err, "%s: %s", path, got < 0 ? e.msg : "ends before its frames");
            break;
        }
        for (long i = 0; i < got && at < d->s.n; i++, at++) {
            const double *v = frames + 6 * i;
            d->s.acc_h_ms2[at] = v[0] * SL_G;
            d->s.acc_v_ms2[at] = v[1] * SL_G;
            d->s.vel_h_ms[at] = v[2];
            d->s.disp_h_m[at] = v[3];
            d->s.vel_v_ms[at] = v[4];
            d->s.disp_v_m[at] = v[5];
        }
    }
    sl_chanfile_close(f, NULL);
    sl_chanfile_info_free(&info);
    if (rc < 0)
        sl_drive_loaded_free(d);
    return rc;
}
