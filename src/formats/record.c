/* record.c — reading and writing earthquake records (see record.h). */
#include "record.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "formats/escape.h"
#include "model/err.h"
#include "model/units.h"

struct reader {
    FILE *f;
    const char *path;
    char *line;
    size_t cap;
    long lineno;
};

/* 1 with the next line in rd->line, 0 at the end, -1 (err set) on a line
 * that is not text: a NUL byte in it. A UTF-8 byte order mark before the
 * first line is skipped. */
static int next_line(struct reader *rd, struct sl_err *err)
{
    ssize_t len = getline(&rd->line, &rd->cap, rd->f);
    if (len < 0)
        return 0;
    rd->lineno++;
    if ((size_t)len != strlen(rd->line))
        return sl_err_set(err, "%s:%ld: a NUL byte: not a text record", rd->path, rd->lineno);
    if (rd->lineno == 1 && !strncmp(rd->line, "\xef\xbb\xbf", 3))
        memmove(rd->line, rd->line + 3, (size_t)len - 2);
    return 1;
}

static int blank_or_comment(const char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    return *s == 0 || *s == '#';
}

/* Parse up to max numbers from s. Returns the count, or -1 if a token is not
 * a finite number (its text in *bad). */
static int numbers(char *s, double *v, int max, char **bad)
{
    int n = 0;
    char *p = s;
    for (;;) {
        while (isspace((unsigned char)*p) || *p == ',')
            p++;
        if (!*p)
            return n;
        char *end;
        double x = strtod(p, &end); /* an underflow (ERANGE) is a number, if tiny */
        if (end == p || !isfinite(x) || (*end && !isspace((unsigned char)*end) && *end != ',')) {
            *bad = p;
            p[strcspn(p, " \t\r\n,")] = 0;
            return -1;
        }
        if (n < max)
            v[n] = x;
        n++;
        p = end;
    }
}

struct vec {
    double *v;
    size_t n, cap;
};

static int push(struct vec *a, double x)
{
    if (a->n == a->cap) {
        size_t cap = a->cap ? 2 * a->cap : 4096;
        double *v = realloc(a->v, cap * sizeof *v);
        if (!v)
            return -1;
        a->v = v;
        a->cap = cap;
    }
    a->v[a->n++] = x;
    return 0;
}

/* the NPTS line: "NPTS=  4000, DT= .0100 SEC" (NGA) or, in the older PEER
 * database, "  4000    0.0100    NPTS, DT" */
static int parse_at2_header(struct reader *rd, long *npts, double *dt, struct sl_err *err)
{
    char *s = rd->line, *p, *end;
    *npts = -1;
    *dt = -1;
    for (p = s; *p; p++)
        *p = (char)toupper((unsigned char)*p);
    for (p = s; isspace((unsigned char)*p); p++) {
    }
    if (isdigit((unsigned char)*p)) { /* the older form: the numbers first */
        long v = strtol(p, &end, 10);
        if (end != p && isspace((unsigned char)*end)) {
            *npts = v;
            p = end;
            double d = strtod(p, &end);
            if (end != p)
                *dt = d;
        }
    } else {
        if ((p = strstr(s, "NPTS"))) {
            p += 4;
            while (*p == ' ' || *p == '=')
                p++;
            long v = strtol(p, &end, 10);
            if (end != p)
                *npts = v;
        }
        if ((p = strstr(s, "DT"))) {
            p += 2;
            while (*p == ' ' || *p == '=')
                p++;
            double v = strtod(p, &end);
            if (end != p)
                *dt = v;
        }
    }
    if (*npts <= 0)
        return sl_err_set(err, "%s:%ld: AT2 header: NPTS missing or not a positive count", rd->path,
                          rd->lineno);
    if (!(*dt > 0) || !isfinite(*dt))
        return sl_err_set(err, "%s:%ld: AT2 header: DT missing or not positive", rd->path,
                          rd->lineno);
    return 0;
}

/* the length in metres of a unit of length, 0 for none known */
static double length_m(const char *s, size_t n)
{
    static const struct {
        const char *name;
        double m;
    } len[] = {{"CM", 0.01}, {"MM", 0.001}, {"M", 1.0}, {"IN", SL_M_PER_IN}};
    for (size_t i = 0; i < sizeof len / sizeof len[0]; i++)
        if (n == strlen(len[i].name) && !strncmp(s, len[i].name, n))
            return len[i].m;
    return 0;
}

/* An acceleration unit (upper case): G, GAL, or LENGTH/TIME/TIME,
 * LENGTH/TIME2, LENGTH/TIME^2, LENGTH/TIME**2 with TIME S or SEC: its
 * value in m/s², 0 for none known. */
static double accel_unit(const char *u)
{
    if (!strcmp(u, "G"))
        return SL_G;
    if (!strcmp(u, "GAL") || !strcmp(u, "GALS"))
        return 0.01;
    const char *slash = strchr(u, '/');
    double l = slash ? length_m(u, (size_t)(slash - u)) : 0;
    if (!(l > 0))
        return 0;
    static const char *const per[] = {"S/S",  "SEC/SEC", "S2",     "S^2",   "S**2",
                                      "SEC2", "SEC^2",   "SEC**2", "S/SEC", "SEC/S"};
    for (size_t i = 0; i < sizeof per / sizeof per[0]; i++)
        if (!strcmp(slash + 1, per[i]))
            return l;
    return 0;
}

/* The units the AT2 header's third line states ("... IN UNITS OF G",
 * "UNITS: CM/SEC/SEC"): 1 with their value in m/s² and their words, 0 when
 * it states none, -1 for units it does not know. */
static int at2_units(const char *line, double *to_si, char *word, size_t wlen)
{
    char up[512];
    snprintf(up, sizeof up, "%s", line);
    for (char *q = up; *q; q++)
        *q = (char)toupper((unsigned char)*q);
    char *p = strstr(up, "UNITS");
    if (!p)
        return 0;
    p += 5;
    while (*p == ' ' || *p == ':' || *p == '=')
        p++;
    if (!strncmp(p, "OF ", 3) || !strncmp(p, "IN ", 3))
        p += 3;
    while (*p == ' ')
        p++;
    size_t n = strcspn(p, " \t\r\n,;()");
    while (n > 0 && p[n - 1] == '.')
        n--;
    snprintf(word, wlen, "%.*s", (int)n, p);
    *to_si = accel_unit(word);
    return *to_si > 0 ? 1 : -1;
}

/* AT2: the values after the lines already read, NPTS of them in all */
static int read_at2_rest(struct reader *rd, struct vec *a, long npts, struct sl_err *err)
{
    char *bad;
    int more;
    while ((more = next_line(rd, err)) > 0) {
        int k = numbers(rd->line, NULL, 0, &bad);
        if (k < 0)
            return sl_err_set(err, "%s:%ld: '%s' is not a number", rd->path, rd->lineno, bad);
        /* parse again, storing, now that the line is known good */
        char *p = rd->line;
        for (int i = 0; i < k; i++) {
            while (isspace((unsigned char)*p) || *p == ',')
                p++;
            char *end;
            if (push(a, strtod(p, &end)) < 0)
                return sl_err_set(err, "%s: out of memory", rd->path);
            p = end;
        }
    }
    if (more < 0)
        return -1;
    if ((long)a->n != npts)
        return sl_err_set(err, "%s:%ld: AT2 file %s: NPTS says %ld values, found %zu", rd->path,
                          rd->lineno, (long)a->n < npts ? "truncated" : "too long", npts, a->n);
    return 0;
}

/* one value per line, or time and acceleration: the head lines already
 * read, then the rest; *cols says which */
static int read_columns(struct reader *rd, char *const *head, int nhead, struct vec *a,
                        double *file_dt, int *cols, struct sl_err *err)
{
    int hi = 0;
    double v[3], t0 = 0;
    char *bad;
    *cols = 0;
    rd->lineno = 0;
    for (;;) {
        char *s;
        int more = 0;
        if (hi < nhead) {
            s = head[hi++];
            rd->lineno++;
        } else if ((more = next_line(rd, err)) > 0) {
            s = rd->line;
        } else if (more < 0) {
            return -1;
        } else {
            break;
        }
        if (blank_or_comment(s))
            continue;
        int k = numbers(s, v, 3, &bad);
        if (k < 0)
            return sl_err_set(err, "%s:%ld: '%s' is not a number", rd->path, rd->lineno, bad);
        if (!*cols) {
            if (k != 1 && k != 2)
                return sl_err_set(err,
                                  "%s:%ld: expected one value, or time and acceleration "
                                  "(found %d fields)",
                                  rd->path, rd->lineno, k);
            *cols = k;
        } else if (k != *cols) {
            return sl_err_set(err, "%s:%ld: expected %d field%s, found %d", rd->path, rd->lineno,
                              *cols, *cols > 1 ? "s" : "", k);
        }
        if (*cols == 2) {
            if (a->n == 0) {
                t0 = v[0];
            } else if (a->n == 1) {
                *file_dt = v[0] - t0;
                if (!(*file_dt > 0))
                    return sl_err_set(err, "%s:%ld: time does not increase", rd->path, rd->lineno);
            } else if (fabs(v[0] - (t0 + *file_dt * a->n)) > 1e-3 * *file_dt) {
                return sl_err_set(err, "%s:%ld: the time step is not uniform (t = %g, expected %g)",
                                  rd->path, rd->lineno, v[0], t0 + *file_dt * a->n);
            }
        }
        if (push(a, v[*cols == 2 ? 1 : 0]) < 0)
            return sl_err_set(err, "%s: out of memory", rd->path);
    }
    if (a->n == 0)
        return sl_err_set(err, "%s: no samples", rd->path);
    return 0;
}

/* A file shakelab wrote keeps its motion's name and source in '#' lines
 * ("# name: ...", "# source: ...", escaped) under "# shakelab record". */
static int own_header(char *const *head, int nhead, struct sl_record *r)
{
    if (nhead < 1 || strncmp(head[0], "# shakelab record", 17))
        return 0;
    for (int i = 1; i < nhead && head[i][0] == '#'; i++) {
        char **to = !strncmp(head[i], "# name: ", 8)      ? &r->name
                    : !strncmp(head[i], "# source: ", 10) ? &r->source
                                                          : NULL;
        if (!to)
            continue;
        const char *v = strchr(head[i], ':') + 2;
        free(*to);
        if (!(*to = strndup(v, strcspn(v, "\r\n"))))
            return -1;
        sl_unescape(*to);
    }
    return 0;
}

int sl_record_read(const char *path, double dt_s, const char *unit, struct sl_record *r,
                   struct sl_err *err)
{
    memset(r, 0, sizeof *r);
    double to_si = 0;
    if (unit && !(to_si = !strcmp(unit, "g") ? SL_G : !strcmp(unit, "m/s2") ? 1.0 : 0))
        return sl_err_set(err, "unknown unit '%s' (g or m/s2)", unit);
    struct reader rd = {.path = path};
    if (!(rd.f = fopen(path, "r")))
        return sl_err_set(err, "%s: cannot open: %s", path, strerror(errno));
    struct vec a = {0};
    int rc = -1, more = 0;
    double file_dt = -1;
    /* the first lines decide: AT2 has NPTS on its fourth; shakelab's own
     * files say so on their first */
    enum { NHEAD = 8 };
    char *head[NHEAD] = {0};
    int nhead = 0;
    while (nhead < NHEAD && (more = next_line(&rd, err)) > 0)
        if (!(head[nhead++] = strdup(rd.line))) {
            sl_err_set(err, "%s: out of memory", path);
            goto out;
        }
    if (more < 0)
        goto out;
    int at2 = 0;
    if (nhead >= 4)
        for (const char *q = head[3]; *q && !at2; q++)
            at2 = !strncasecmp(q, "NPTS", 4);
    if (at2) {
        /* the units are the file's: the third line's, else g (PEER's) */
        char word[64];
        double file_si;
        int said = at2_units(head[2], &file_si, word, sizeof word);
        if (said < 0) {
            sl_err_set(err,
                       "%s:3: AT2 units '%s' are not ones shakelab knows (g, gal, cm/s/s, "
                       "m/s/s, in/s/s)",
                       path, word);
            goto out;
        }
        if (said && to_si > 0 && fabs(file_si - to_si) > 1e-12 * to_si) {
            sl_err_set(err, "%s:3: the file is in %s, not in %s as given", path, word, unit);
            goto out;
        }
        to_si = said ? file_si : SL_G;
        rd.lineno = 4;
        free(rd.line);
        rd.line = head[3];
        rd.cap = strlen(head[3]) + 1;
        head[3] = NULL;
        /* lines 5 to 8 were read already: values too */
        long at = rd.lineno;
        long npts;
        if (parse_at2_header(&rd, &npts, &file_dt, err) < 0)
            goto out;
        for (int i = 4; i < nhead; i++) {
            rd.lineno = ++at;
            char *bad;
            double v;
            int k = numbers(head[i], &v, 0, &bad);
            if (k < 0) {
                sl_err_set(err, "%s:%ld: '%s' is not a number", path, rd.lineno, bad);
                goto out;
            }
            char *p = head[i];
            for (int j = 0; j < k; j++) {
                while (isspace((unsigned char)*p) || *p == ',')
                    p++;
                char *end;
                if (push(&a, strtod(p, &end)) < 0) {
                    sl_err_set(err, "%s: out of memory", path);
                    goto out;
                }
                p = end;
            }
        }
        if (read_at2_rest(&rd, &a, npts, err) < 0)
            goto out;
        r->format = "at2";
    } else {
        if (own_header(head, nhead, r) < 0) {
            sl_err_set(err, "%s: out of memory", path);
            goto out;
        }
        if (to_si == 0)
            to_si = SL_G;
        int cols;
        if (read_columns(&rd, head, nhead, &a, &file_dt, &cols, err) < 0)
            goto out;
        if (cols == 1) {
            if (!(dt_s > 0)) {
                sl_err_set(
                    err,
                    "%s: one value per line: the time step must be given (--dt S, or dt=S in a sim "
                    "address)",
                    path);
                goto out;
            }
            file_dt = dt_s;
            r->format = "single";
        } else {
            r->format = "time-acc";
        }
    }
    if (a.n < 2) {
        sl_err_set(err, "%s: a record needs at least 2 samples (found %zu)", path, a.n);
        goto out;
    }
    if (dt_s > 0 && fabs(dt_s - file_dt) > 1e-6 * file_dt) {
        sl_err_set(err, "%s: --dt %g disagrees with the file's time step %g", path, dt_s, file_dt);
        goto out;
    }
    size_t nonzero = 0;
    for (size_t i = 0; i < a.n; i++)
        nonzero += (a.v[i] *= to_si) != 0;
    if (!nonzero) {
        sl_err_set(err, "%s: all %zu samples are zero: no motion to scale", path, a.n);
        goto out;
    }
    r->dt_s = file_dt;
    r->n = a.n;
    r->acc_ms2 = a.v;
    a.v = NULL;
    rc = 0;
out:
    for (int i = 0; i < NHEAD; i++)
        free(head[i]);
    free(rd.line);
    free(a.v);
    fclose(rd.f);
    if (rc < 0)
        sl_record_free(r);
    return rc;
}

void sl_record_free(struct sl_record *r)
{
    free(r->acc_ms2);
    free(r->name);
    free(r->source);
    r->acc_ms2 = NULL;
    r->name = r->source = NULL;
    r->n = 0;
}

int sl_record_write(const char *path, const char *name, const char *source, const char *comment,
                    double dt_s, const double *acc_ms2, size_t n, struct sl_err *err)
{
    char *en = sl_escape(name), *es = sl_escape(source), *ec = sl_escape(comment);
    FILE *f = en && es && ec ? fopen(path, "w") : NULL;
    if (!f) {
        int e = errno;
        free(en);
        free(es);
        free(ec);
        return sl_err_set(err, "%s: cannot write: %s", path,
                          en && es && ec ? strerror(e) : "out of memory");
    }
    fprintf(f, "# shakelab record\n");
    if (name)
        fprintf(f, "# name: %s\n", en);
    if (source)
        fprintf(f, "# source: %s\n", es);
    if (comment)
        fprintf(f, "# %s\n", ec);
    fprintf(f, "# time_s,acc_g\n");
    free(en);
    free(es);
    free(ec);
    for (size_t k = 0; k < n; k++)
        fprintf(f, "%.10g,%.17g\n", k * dt_s, acc_ms2[k] / SL_G);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        int e = errno;
        unlink(path); /* not half a record */
        return sl_err_set(err, "%s: write failed: %s", path, strerror(e));
    }
    return 0;
}
