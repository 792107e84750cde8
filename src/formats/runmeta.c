/* runmeta.c — the run's metadata in its file (see runmeta.h). */
#include "runmeta.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "formats/escape.h"
#include "formats/ini.h"
#include "model/err.h"

/* a growing string */
struct text {
    char *s;
    size_t len, cap;
    int oom;
};

static void put(struct text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(struct text *t, const char *fmt, ...)
{
    if (t->oom)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(t->s + t->len, t->cap - t->len, fmt, ap);
        va_end(ap);
        if (n < 0) {
            t->oom = 1;
            return;
        }
        if (t->len + (size_t)n < t->cap) {
            t->len += (size_t)n;
            return;
        }
        size_t cap = 2 * (t->len + (size_t)n + 1);
        char *s = realloc(t->s, cap);
        if (!s) {
            t->oom = 1;
            return;
        }
        t->s = s;
        t->cap = cap;
    }
}

static char *text_done(struct text *t)
{
    if (t->oom) {
        free(t->s);
        return NULL;
    }
    return t->s;
}

static struct text text_new(void)
{
    struct text t = {malloc(1024), 0, 1024, 0};
    if (!t.s)
        t.oom = 1;
    else
        t.s[0] = 0;
    return t;
}

/* a text value as it must stand in an INI line to be read back exactly */
static void put_text(struct text *t, const char *key, const char *v)
{
    char *e = sl_escape(v);
    if (!e) {
        t->oom = 1;
        return;
    }
    put(t, "%s = %s\n", key, e);
    free(e);
}

char *sl_runmeta_format(const struct sl_run_meta *m)
{
    struct text t = text_new();
    put(&t, "[run]\nrun_id = %lld\nstore = %s\nshakelab = %s\n", (long long)m->run_id,
        m->store ? m->store : "", SL_VERSION);
    put_text(&t, "driver", m->driver);
    put(&t, "rate = %.17g\n", m->rate_hz);
    put_text(&t, "label", m->label);
    put_text(&t, "record_name", m->record_name);
    put(&t, "target_hpga_g = %.17g\ntarget_k = %.17g\nrep = %ld\n", m->target_hpga_g, m->target_k,
        m->rep);
    if (m->source_run_id > 0) {
        put(&t, "source_run_id = %lld\n", (long long)m->source_run_id);
        put_text(&t, "source_store", m->source_store);
        put_text(&t, "source_sha256", m->source_sha256);
    }
    const struct sl_run_timing *tm = m->timing;
    if (tm) {
        put(&t, "first_frame_utc = %s\n", tm->first_frame_utc);
        put_text(&t, "clock", tm->clock);
        put_text(&t, "trigger", tm->trigger);
        if (tm->trigger_frame >= 0)
            put(&t, "trigger_frame = %lld\npre_trigger_s = %.17g\ntrigger_utc = %s\n",
                tm->trigger_frame, tm->pre_trigger_s, tm->trigger_utc);
    }
    return text_done(&t);
}

char *sl_runmeta_append_stream(const char *run_ini, const struct sl_run_stream *s)
{
    struct text t = text_new();
    size_t n = strlen(run_ini);
    put(&t, "%s%scount_offset = %d\nbits = %d\n%s", run_ini,
        n && run_ini[n - 1] != '\n' ? "\n" : "", (int)s->count_offset, s->bits,
        s->driver_lines ? s->driver_lines : "");
    for (size_t c = 0; c < s->nchan; c++) {
        put(&t, "phys%zu = %.17g %.17g %.17g %.17g @ %.17g\ndriver_input%zu = %d\n", c,
            s->phys[c][0], s->phys[c][1], s->phys[c][2], s->phys[c][3], s->origin[c], c,
            s->driver_input[c]);
        if (s->code_lo && s->code_lo[c] < s->code_hi[c])
            put(&t, "codes%zu = %ld %ld\n", c, (long)s->code_lo[c], (long)s->code_hi[c]);
    }
    return text_done(&t);
}

struct get {
    const char *key;
    char *value; /* the first one, malloc'd */
    int oom;
};

static int get_handler(void *user, const struct sl_ini_pos *at, const char *key, const char *value)
{
    struct get *g = user;
    if (!g->value && !strcmp(at->section, "run") && !strcmp(key, g->key))
        g->oom = !(g->value = strdup(value));
    return 1;
}

/* the raw value (malloc'd), or NULL */
static char *get(const char *run_ini, const char *key)
{
    struct get g = {key, NULL, 0};
    if (!run_ini || sl_ini_parse(run_ini, get_handler, &g) < 0) {
        free(g.value);
        return NULL;
    }
    return g.value;
}

int sl_runmeta_get(const char *run_ini, const char *key, char *buf, size_t len)
{
    char *v = get(run_ini, key);
    if (!v)
        return -1;
    int fits = strlen(v) < len;
    if (fits)
        memcpy(buf, v, strlen(v) + 1);
    free(v);
    return fits ? 0 : -1;
}

char *sl_runmeta_text(const char *run_ini, const char *key)
{
    char *v = get(run_ini, key);
    if (v)
        sl_unescape(v);
    return v;
}

int32_t sl_runmeta_count_offset(const char *run_ini)
{
    char v[64];
    return sl_runmeta_get(run_ini, "count_offset", v, sizeof v) == 0 ? (int32_t)atoi(v) : 0;
}

void sl_runmeta_codes(const char *run_ini, int c, int file_bits, int32_t *lo, int32_t *hi)
{
    *lo = *hi = 0;
    char key[32], v[64];
    long a, b;
    snprintf(key, sizeof key, "codes%d", c);
    if (sl_runmeta_get(run_ini, key, v, sizeof v) == 0 && sscanf(v, "%ld %ld", &a, &b) == 2 &&
        a < b && a >= INT32_MIN && b <= INT32_MAX) {
        *lo = (int32_t)a;
        *hi = (int32_t)b;
        return;
    }
    int bits = sl_runmeta_get(run_ini, "bits", v, sizeof v) == 0 ? atoi(v) : 0;
    if (!(bits > 1 && bits <= 32))
        bits = file_bits;
    if (bits > 1 && bits <= 32) {
        *lo = (int32_t) - (INT64_C(1) << (bits - 1));
        *hi = (int32_t)((INT64_C(1) << (bits - 1)) - 1);
    }
}

int sl_runmeta_phys(const char *run_ini, int c, double p[4], double *origin, struct sl_err *err)
{
    p[0] = p[2] = p[3] = 0.0;
    p[1] = 1.0;
    *origin = 0.0;
    char key[32], v[256];
    snprintf(key, sizeof key, "phys%d", c);
    if (sl_runmeta_get(run_ini, key, v, sizeof v) < 0)
        return 0;
    double q[5];
    if (sscanf(v, "%lf %lf %lf %lf @ %lf", &q[0], &q[1], &q[2], &q[3], &q[4]) != 5)
        return sl_err_set(err, "the run's %s is not 'c0 c1 c2 c3 @ origin': '%s'", key, v);
    memcpy(p, q, 4 * sizeof *p);
    *origin = q[4];
    return 0;
}

void sl_utc_iso(double t, char *buf, size_t len)
{
    double whole = floor(t);
    long ms = lround((t - whole) * 1000.0);
    time_t sec = (time_t)whole;
    if (ms == 1000)
        sec++, ms = 0;
    struct tm tm;
    gmtime_r(&sec, &tm);
    char day[24];
    strftime(day, sizeof day, "%Y-%m-%dT%H:%M:%S", &tm);
    snprintf(buf, len, "%s.%03ldZ", day, ms);
}
