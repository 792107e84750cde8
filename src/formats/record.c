/* record.c — reading and writing earthquake records (see record.h). */
#include "record.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "model/err.h"
#include "model/units.h"

struct reader {
    FILE *f;
    const char *path;
    char *line;
    size_t cap;
    long lineno;
};

static int next_line(struct reader *rd)
{
    ssize_t len = getline(&rd->line, &rd->cap, rd->f);
    if (len < 0)
        return 0;
    rd->lineno++;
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
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(x) ||
            (*end && !isspace((unsigned char)*end) && *end != ',')) {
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

static int parse_at2_header(struct reader *rd, long *npts, double *dt, struct sl_err *err)
{
    char *s = rd->line, *p;
    *npts = -1;
    *dt = -1;
    for (p = s; *p; p++)
        *p = (char)toupper((unsigned char)*p);
    if ((p = strstr(s, "NPTS"))) {
        p += 4;
        while (*p == ' ' || *p == '=')
            p++;
        char *end;
        long v = strtol(p, &end, 10);
        if (end != p)
            *npts = v;
    }
    if ((p = strstr(s, "DT"))) {
        p += 2;
        while (*p == ' ' || *p == '=')
            p++;
        char *end;
        double v = strtod(p, &end);
        if (end != p)
            *dt = v;
    }
    if (*npts <= 0)
        return sl_err_set(err, "%s:%ld: AT2 header: NPTS missing or not a positive count", rd->path,
                          rd->lineno);
    if (!(*dt > 0) || !isfinite(*dt))
        return sl_err_set(err, "%s:%ld: AT2 header: DT missing or not positive", rd->path,
                          rd->lineno);
    return 0;
}

/* AT2: the NPTS line (the fourth, now in rd->line), then the values */
static int read_at2(struct reader *rd, struct vec *a, double *file_dt, struct sl_err *err)
{
    long npts = -1;
    double v[3];
    char *bad;
    if (parse_at2_header(rd, &npts, file_dt, err) < 0)
        return -1;
    while (next_line(rd)) {
        int k = numbers(rd->line, v, 0, &bad);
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
        if (hi < nhead) {
            s = head[hi++];
            rd->lineno++;
        } else if (next_line(rd)) {
            s = rd->line;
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

int sl_record_read(const char *path, double dt_s, const char *unit, struct sl_record *r,
                   struct sl_err *err)
{
    memset(r, 0, sizeof *r);
    double to_si;
    if (!unit || !strcmp(unit, "g"))
        to_si = SL_G;
    else if (!strcmp(unit, "m/s2"))
        to_si = 1.0;
    else
        return sl_err_set(err, "unknown unit '%s' (g or m/s2)", unit);
    struct reader rd = {.path = path};
    if (!(rd.f = fopen(path, "r")))
        return sl_err_set(err, "%s: cannot open: %s", path, strerror(errno));
    struct vec a = {0};
    int rc = -1;
    double file_dt = -1;
    /* the first four lines decide: AT2 has NPTS on its fourth */
    char *head[4] = {0};
    int nhead = 0;
    while (nhead < 4 && next_line(&rd))
        head[nhead++] = strdup(rd.line);
    int at2 = 0;
    if (nhead == 4 && head[3]) {
        for (const char *q = head[3]; *q && !at2; q++)
            at2 = !strncasecmp(q, "NPTS", 4);
    }
    if (at2) {
        free(rd.line);
        rd.line = head[3];
        rd.cap = strlen(head[3]) + 1;
        head[3] = NULL;
        if (read_at2(&rd, &a, &file_dt, err) < 0)
            goto out;
        r->format = "at2";
    } else {
        int cols;
        if (read_columns(&rd, head, nhead, &a, &file_dt, &cols, err) < 0)
            goto out;
        if (cols == 1) {
            if (!(dt_s > 0)) {
                sl_err_set(err, "%s: one value per line: the time step must be given (--dt)", path);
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
    for (size_t i = 0; i < a.n; i++)
        a.v[i] *= to_si;
    r->dt_s = file_dt;
    r->n = a.n;
    r->acc_ms2 = a.v;
    a.v = NULL;
    rc = 0;
out:
    for (int i = 0; i < 4; i++)
        free(head[i]);
    free(rd.line);
    free(a.v);
    fclose(rd.f);
    return rc;
}

void sl_record_free(struct sl_record *r)
{
    free(r->acc_ms2);
    r->acc_ms2 = NULL;
    r->n = 0;
}

int sl_record_write(const char *path, const char *comment, double dt_s, const double *acc_ms2,
                    size_t n, struct sl_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return sl_err_set(err, "%s: cannot write: %s", path, strerror(errno));
    if (comment)
        fprintf(f, "# %s\n", comment);
    fprintf(f, "# time_s,acc_g\n");
    for (size_t k = 0; k < n; k++)
        fprintf(f, "%.10g,%.17g\n", k * dt_s, acc_ms2[k] / SL_G);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        return sl_err_set(err, "%s: write failed: %s", path, strerror(errno));
    return 0;
}
