/* chanmap.c — channel maps (see chanmap.h). */
#include "chanmap.h"

#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "formats/ini.h"
#include "model/err.h"
#include "model/units.h"

static const char *const role_names[] = {"table_h",   "table_v",    "block_h",    "block_v",
                                         "floor_h",   "floor_v",    "lvdt",       "command_h",
                                         "command_v", "feedback_h", "feedback_v", "other"};
static const char *const unit_names[] = {"g", "m/s2", "in", "mm", "m", "V"};
static const char *const aref_names[] = {"ground", "common", "diff", "other"};

const char *sl_role_name(enum sl_role r)
{
    return r >= 0 && r < SL_ROLE_COUNT ? role_names[r] : "?";
}

const char *sl_unit_name(enum sl_unit u)
{
    return u >= 0 && u < SL_UNIT_COUNT ? unit_names[u] : "?";
}

const char *sl_aref_name(int a)
{
    return a >= 0 && a < 4 ? aref_names[a] : "";
}

int sl_role_is_controller(enum sl_role r)
{
    return r >= SL_ROLE_COMMAND_H && r <= SL_ROLE_FEEDBACK_V;
}

int sl_role_is_accel(enum sl_role r)
{
    return r != SL_ROLE_LVDT && r != SL_ROLE_OTHER && !sl_role_is_controller(r);
}

int sl_unit_is_length(enum sl_unit u)
{
    return u == SL_UNIT_IN || u == SL_UNIT_MM || u == SL_UNIT_M;
}

double sl_chan_value(const struct sl_channel *c, double raw)
{
    if (!c->npoly)
        return c->offset + c->scale * raw;
    double v = 0.0;
    for (int i = c->npoly - 1; i >= 0; i--)
        v = v * raw + c->poly[i];
    return v;
}

double sl_unit_to_si(enum sl_unit u, double v)
{
    switch (u) {
    case SL_UNIT_G:
        return v * SL_G;
    case SL_UNIT_IN:
        return v * SL_M_PER_IN;
    case SL_UNIT_MM:
        return v * 1e-3;
    default:
        return v;
    }
}

void sl_si_conv_init(struct sl_si_conv *k, const struct sl_channel *q, const double p[4],
                     double origin)
{
    k->q = q;
    memcpy(k->p, p, sizeof k->p);
    k->origin = origin;
    k->linear = p[2] == 0 && p[3] == 0 && q->npoly <= 2;
    double c0 = q->npoly ? q->poly[0] : q->offset;
    double c1 = q->npoly == 2 ? q->poly[1] : (q->npoly ? 0.0 : q->scale);
    double s1 = sl_unit_to_si(q->unit, 1.0);
    k->B = s1 * c1 * p[1];
    k->A = s1 * (c0 + c1 * (p[0] - p[1] * origin));
    k->code_lo = k->code_hi = 0;
}

void sl_si_conv_codes(struct sl_si_conv *k, int32_t lo, int32_t hi)
{
    k->code_lo = lo;
    k->code_hi = hi;
}

void sl_si_conv_apply(const struct sl_si_conv *k, const void *raw, int is_int, size_t stride,
                      size_t n, double *out)
{
    const int32_t *ri = raw;
    const double *rd = raw;
    if (k->linear) {
        double A = k->A, B = k->B;
        if (is_int)
            for (size_t i = 0; i < n; i++)
                out[i] = A + B * ri[i * stride];
        else
            for (size_t i = 0; i < n; i++)
                out[i] = A + B * rd[i * stride];
        return;
    }
    for (size_t i = 0; i < n; i++) {
        double u = (is_int ? (double)ri[i * stride] : rd[i * stride]) - k->origin;
        double phys = k->p[0] + u * (k->p[1] + u * (k->p[2] + u * k->p[3]));
        out[i] = sl_unit_to_si(k->q->unit, sl_chan_value(k->q, phys));
    }
}

double sl_unit_from_si(enum sl_unit u, double si)
{
    switch (u) {
    case SL_UNIT_G:
        return si / SL_G;
    case SL_UNIT_IN:
        return si / SL_M_PER_IN;
    case SL_UNIT_MM:
        return si * 1e3;
    default:
        return si;
    }
}

struct parse {
    const char *name; /* file name for messages */
    int line;         /* the line of the key being read */
    int headers;      /* which section header the key is under */
    int header_line;  /* and where that header is */
    int cur_header;   /* the header the current channel came from */
    struct sl_chanmap *m;
    struct sl_channel *cur;
    unsigned seen[SL_MAX_CHANNELS]; /* which keys each channel had */
    int acq_seen;
    struct sl_err *err;
    int failed;
};

enum {
    K_INPUT = 1,
    K_ROLE = 2,
    K_UNIT = 4,
    K_SCALE = 8,
    K_OFFSET = 16,
    K_POLY = 32,
    K_FULL = 64,
    K_RANGE = 128,
    K_AREF = 256
};

static int fail(struct parse *p, const char *fmt, const char *a, const char *b)
{
    if (!p->failed) {
        char msg[256];
        snprintf(msg, sizeof msg, fmt, a, b);
        sl_err_set(p->err, "%s:%d: %s", p->name, p->line, msg);
        p->failed = 1;
    }
    return 0;
}

static int number(struct parse *p, const char *key, const char *v, double *out)
{
    char *end;
    errno = 0;
    double x = strtod(v, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    /* an underflow is a number: strtod gives the nearest double (a
     * subnormal, or 0), as %.17g wrote it; an overflow is not */
    int overflow = errno == ERANGE && !(fabs(x) <= DBL_MIN);
    if (!*v || *end || overflow || !isfinite(x))
        return fail(p, "key '%s': '%s' is not a number", key, v);
    *out = x;
    return 1;
}

static int integer(struct parse *p, const char *key, const char *v, int *out)
{
    double x;
    if (!number(p, key, v, &x))
        return 0;
    if (x != floor(x) || x < 0 || x > 1e6)
        return fail(p, "key '%s': '%s' is not a whole number >= 0", key, v);
    *out = (int)x;
    return 1;
}

/* a channel's name: what a section header can hold and give back */
static const char *bad_name(const char *n)
{
    if (!*n)
        return "it is empty";
    if (strlen(n) >= sizeof((struct sl_channel *)0)->name)
        return "it is longer than 63 bytes";
    for (const unsigned char *c = (const unsigned char *)n; *c; c++)
        if (*c < 0x20 || *c == 0x7f || *c == '[' || *c == ']' || *c == ';')
            return "it holds a control character, '[', ']' or ';'";
    return NULL;
}

static int handler(void *user, const struct sl_ini_pos *at, const char *key, const char *value)
{
    struct parse *p = user;
    if (p->failed)
        return 1;
    p->line = at->line;
    p->headers = at->section_no;
    p->header_line = at->section_line;
    const char *section = at->section;
    if (!strcmp(section, "acquisition")) {
        if (p->cur_header != p->headers) {
            p->cur_header = p->headers;
            p->cur = NULL;
            if (p->acq_seen)
                return fail(p, "section [%s] given twice%s", section, "");
            p->acq_seen = 1;
        }
        if (!strcmp(key, "rate")) {
            if (!number(p, key, value, &p->m->rate_hz))
                return 0;
            if (!(p->m->rate_hz > 0))
                return fail(p, "key '%s': the rate must be > 0 (got %s)", key, value);
            return 1;
        }
        return fail(p, "unknown key '%s' in [%s]", key, section);
    }
    if (strncmp(section, "channel ", 8) || !section[8])
        return fail(p, "unknown section [%s] (expected [acquisition] or [channel NAME])%s", section,
                    "");
    const char *cname = section + 8;
    if (p->cur_header != p->headers || !p->cur) {
        /* a new section: its name must be new too */
        const char *why = bad_name(cname);
        if (why) {
            p->line = p->header_line;
            return fail(p, "channel name '%s': %s", cname, why);
        }
        for (size_t i = 0; i < p->m->n; i++)
            if (!strcmp(p->m->ch[i].name, cname)) {
                p->line = p->header_line;
                return fail(p, "duplicate channel '%s'%s", cname, "");
            }
        if (p->m->n == SL_MAX_CHANNELS)
            return fail(p, "too many channels (at most 64)%s%s", "", "");
        struct sl_channel *c = &p->m->ch[p->m->n];
        memset(c, 0, sizeof *c);
        snprintf(c->name, sizeof c->name, "%s", cname);
        c->scale = 1.0;
        c->range = -1;
        c->aref = SL_AREF_NONE;
        c->line = p->header_line;
        p->seen[p->m->n] = 0;
        p->cur = c;
        p->cur_header = p->headers;
        p->m->n++;
    }
    struct sl_channel *c = p->cur;
    unsigned *seen = &p->seen[c - p->m->ch];
    static const struct {
        const char *k;
        unsigned bit;
    } keys[] = {{"input", K_INPUT},     {"role", K_ROLE},     {"unit", K_UNIT},
                {"scale", K_SCALE},     {"offset", K_OFFSET}, {"poly", K_POLY},
                {"full_scale", K_FULL}, {"range", K_RANGE},   {"aref", K_AREF}};
    unsigned bit = 0;
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (!strcmp(key, keys[i].k))
            bit = keys[i].bit;
    if (!bit)
        return fail(p, "unknown key '%s' in [%s]", key, section);
    if (*seen & bit)
        return fail(p, "key '%s' given twice in [%s]", key, section);
    *seen |= bit;
    switch (bit) {
    case K_INPUT:
        if (!integer(p, key, value, &c->input))
            return 0;
        for (size_t i = 0; i + 1 < p->m->n; i++)
            if (p->m->ch[i].input == c->input && (p->seen[i] & K_INPUT))
                return fail(p, "key 'input': input %s is already channel '%s'", value,
                            p->m->ch[i].name);
        return 1;
    case K_ROLE:
        for (int r = 0; r < SL_ROLE_COUNT; r++)
            if (!strcmp(value, role_names[r])) {
                c->role = (enum sl_role)r;
                return 1;
            }
        return fail(p,
                    "key 'role': unknown role '%s' (table_h, table_v, block_h, block_v, "
                    "floor_h, floor_v, lvdt, command_h, command_v, feedback_h, feedback_v, "
                    "other)%s",
                    value, "");
    case K_UNIT:
        for (int u = 0; u < SL_UNIT_COUNT; u++)
            if (!strcmp(value, unit_names[u])) {
                c->unit = (enum sl_unit)u;
                return 1;
            }
        return fail(p, "key 'unit': unknown unit '%s' (g, m/s2, in, mm, m, V)%s", value, "");
    case K_SCALE:
        return number(p, key, value, &c->scale);
    case K_OFFSET:
        return number(p, key, value, &c->offset);
    case K_FULL:
        if (!number(p, key, value, &c->full_scale))
            return 0;
        if (!(c->full_scale > 0))
            return fail(p, "key 'full_scale': must be > 0 (got %s)%s", value, "");
        return 1;
    case K_RANGE:
        return integer(p, key, value, &c->range);
    case K_AREF:
        for (int a = 0; a < 4; a++)
            if (!strcmp(value, aref_names[a])) {
                c->aref = a;
                return 1;
            }
        return fail(p, "key 'aref': unknown reference '%s' (ground, common, diff, other)%s", value,
                    "");
    case K_POLY: {
        char *buf = strdup(value);
        if (!buf)
            return fail(p, "out of memory%s%s", "", "");
        char *save = NULL;
        int ok = 1;
        c->npoly = 0;
        for (char *t = strtok_r(buf, ",", &save); t && ok; t = strtok_r(NULL, ",", &save)) {
            while (*t == ' ')
                t++;
            if (c->npoly == SL_MAX_POLY)
                ok = fail(p, "key 'poly': at most 8 coefficients%s%s", "", "");
            else if ((ok = number(p, key, t, &c->poly[c->npoly])))
                c->npoly++;
        }
        free(buf);
        if (ok && !c->npoly)
            ok = fail(p, "key 'poly': no coefficients%s%s", "", "");
        return ok;
    }
    }
    return 1;
}

/* line L of a text, for saying what is wrong with it */
static int starts_header(const char *text, int line)
{
    for (int l = 1; l < line && text; l++)
        if ((text = strchr(text, '\n')))
            text++;
    if (!text)
        return 0;
    while (*text == ' ' || *text == '\t')
        text++;
    return *text == '[';
}

int sl_chanmap_parse(const char *text, const char *name, struct sl_chanmap *m, struct sl_err *err)
{
    memset(m, 0, sizeof *m);
    struct parse p = {.name = name, .m = m, .err = err, .cur_header = -1};
    int rc = sl_ini_parse(text, handler, &p);
    if (p.failed)
        return -1;
    if (rc > 0)
        return sl_err_set(err, "%s:%d: %s", name, rc,
                          starts_header(text, rc) ? "not a valid section header"
                                                  : "not a valid INI line");
    if (rc < 0)
        return sl_err_set(err, "%s: out of memory", name);
    if (m->n == 0)
        return sl_err_set(err, "%s: no [channel NAME] sections", name);
    for (size_t i = 0; i < m->n; i++) {
        const struct sl_channel *c = &m->ch[i];
        const char *miss = !(p.seen[i] & K_INPUT)  ? "input"
                           : !(p.seen[i] & K_ROLE) ? "role"
                           : !(p.seen[i] & K_UNIT) ? "unit"
                                                   : NULL;
        if (miss)
            return sl_err_set(err, "%s:%d: [channel %s] lacks the required key '%s'", name, c->line,
                              c->name, miss);
        if (c->npoly && (p.seen[i] & (K_SCALE | K_OFFSET)))
            return sl_err_set(err,
                              "%s:%d: [channel %s]: 'poly' replaces 'scale' and 'offset'; "
                              "give one or the other",
                              name, c->line, c->name);
    }
    return 0;
}

int sl_chanmap_load(const char *path, struct sl_chanmap *m, struct sl_err *err)
{
    char *text = sl_ini_read_file(path, err);
    if (!text)
        return -1;
    int rc = sl_chanmap_parse(text, path, m, err);
    free(text);
    return rc;
}

static int put(char *buf, size_t len, size_t *at, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int put(char *buf, size_t len, size_t *at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf + *at, *at < len ? len - *at : 0, fmt, ap);
    va_end(ap);
    if (n < 0)
        return -1;
    *at += (size_t)n;
    return 0;
}

int sl_chanmap_format(const struct sl_chanmap *m, char *buf, size_t len)
{
    size_t at = 0;
    if (m->rate_hz > 0)
        put(buf, len, &at, "[acquisition]\nrate = %.17g\n", m->rate_hz);
    for (size_t i = 0; i < m->n; i++) {
        const struct sl_channel *c = &m->ch[i];
        put(buf, len, &at, "\n[channel %s]\ninput = %d\nrole = %s\nunit = %s\n", c->name, c->input,
            sl_role_name(c->role), sl_unit_name(c->unit));
        if (c->npoly) {
            put(buf, len, &at, "poly = ");
            for (int k = 0; k < c->npoly; k++)
                put(buf, len, &at, "%s%.17g", k ? "," : "", c->poly[k]);
            put(buf, len, &at, "\n");
        } else {
            put(buf, len, &at, "scale = %.17g\noffset = %.17g\n", c->scale, c->offset);
        }
        if (c->full_scale > 0)
            put(buf, len, &at, "full_scale = %.17g\n", c->full_scale);
        if (c->range >= 0)
            put(buf, len, &at, "range = %d\n", c->range);
        if (c->aref >= 0)
            put(buf, len, &at, "aref = %s\n", sl_aref_name(c->aref));
    }
    return at < len ? (int)at : -1;
}

char *sl_chanmap_format_alloc(const struct sl_chanmap *m)
{
    for (size_t len = 4096;; len *= 2) {
        char *buf = malloc(len);
        if (!buf)
            return NULL;
        if (sl_chanmap_format(m, buf, len) >= 0)
            return buf;
        free(buf);
    }
}

char *sl_chanmap_comment(const struct sl_chanmap *m, const double (*phys)[4], const double *origin)
{
    size_t cap = 256 + m->n * 192, len = 0;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    len += (size_t)snprintf(out, cap,
                            "shakelab run file, %zu channels. Each channel's value from its "
                            "stored sample x (an integer of the file's width, or the float "
                            "stored):",
                            m->n);
    for (size_t c = 0; c < m->n && len < cap; c++) {
        const struct sl_channel *q = &m->ch[c];
        struct sl_si_conv k;
        sl_si_conv_init(&k, q, phys[c], origin[c]);
        double f = sl_unit_to_si(q->unit, 1.0); /* the unit in SI, no offset */
        if (k.linear)
            len += (size_t)snprintf(out + len, cap - len, " %zu %s (%s): %s = %.10g + %.10g x;", c,
                                    q->name, sl_role_name(q->role), sl_unit_name(q->unit), k.A / f,
                                    k.B / f);
        else
            len += (size_t)snprintf(out + len, cap - len,
                                    " %zu %s (%s): %s by the calibration polynomial of the slmp "
                                    "chunk;",
                                    c, q->name, sl_role_name(q->role), sl_unit_name(q->unit));
    }
    if (len >= cap) { /* names longer than room was made for */
        free(out);
        return NULL;
    }
    return out;
}
