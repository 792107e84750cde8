/* csv.c — CSV files read (see csv.h). */
#include "csv.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"

#define MAX_BYTES (64L << 20)

void sl_csv_free(struct sl_csv *c)
{
    for (size_t r = 0; r < c->n; r++) {
        for (size_t f = 0; f < c->row[r].n; f++)
            free(c->row[r].field[f]);
        free(c->row[r].field);
    }
    free(c->row);
    memset(c, 0, sizeof *c);
}

long sl_csv_column(const struct sl_csv *c, const char *name)
{
    if (c->n == 0)
        return -1;
    for (size_t f = 0; f < c->row[0].n; f++)
        if (!strcmp(c->row[0].field[f], name))
            return (long)f;
    return -1;
}

/* a growing field and a growing row */
struct build {
    char *buf;
    size_t len, cap;
    struct sl_csv_row row;
    size_t fcap;
};

static int put_char(struct build *b, char ch)
{
    if (b->len + 1 >= b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 64;
        char *n = realloc(b->buf, cap);
        if (!n)
            return -1;
        b->buf = n;
        b->cap = cap;
    }
    b->buf[b->len++] = ch;
    return 0;
}

static int end_field(struct build *b)
{
    if (b->row.n == b->fcap) {
        size_t cap = b->fcap ? 2 * b->fcap : 8;
        char **n = realloc(b->row.field, cap * sizeof *n);
        if (!n)
            return -1;
        b->row.field = n;
        b->fcap = cap;
    }
    char *f = malloc(b->len + 1);
    if (!f)
        return -1;
    memcpy(f, b->buf, b->len);
    f[b->len] = 0;
    b->row.field[b->row.n++] = f;
    b->len = 0;
    return 0;
}

static int end_row(struct sl_csv *c, struct build *b, size_t *rcap)
{
    /* a blank line is one empty field: skipped */
    if (b->row.n == 1 && !*b->row.field[0]) {
        free(b->row.field[0]);
        b->row.n = 0;
        return 0;
    }
    if (c->n == *rcap) {
        size_t cap = *rcap ? 2 * *rcap : 64;
        struct sl_csv_row *n = realloc(c->row, cap * sizeof *n);
        if (!n)
            return -1;
        c->row = n;
        *rcap = cap;
    }
    c->row[c->n++] = b->row;
    memset(&b->row, 0, sizeof b->row);
    b->fcap = 0;
    return 0;
}

int sl_csv_read(const char *path, struct sl_csv *out, struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "rb");
    if (!f)
        return sl_err_set(err, "%s: cannot open: %s", path, strerror(errno));
    struct build b = {0};
    size_t rcap = 0, line = 1;
    int quoted = 0, oom = 0, ch;
    long bytes = 0;
    size_t quote_line = 0;
    b.row.line = 1;
    while (!oom && (ch = getc(f)) != EOF) {
        if (++bytes > MAX_BYTES)
            break;
        if (quoted) {
            if (ch == '"') {
                int next = getc(f);
                if (next == '"') {
                    oom = put_char(&b, '"') < 0;
                    continue;
                }
                quoted = 0;
                if (next != EOF)
                    ungetc(next, f);
                continue;
            }
            if (ch == '\n')
                line++;
            oom = put_char(&b, (char)ch) < 0;
            continue;
        }
        if (ch == '"' && b.len == 0) {
            quoted = 1;
            quote_line = line;
        } else if (ch == ',') {
            oom = end_field(&b) < 0;
        } else if (ch == '\n' || ch == '\r') {
            if (ch == '\r') {
                int next = getc(f);
                if (next != '\n' && next != EOF)
                    ungetc(next, f);
            }
            oom = end_field(&b) < 0 || end_row(out, &b, &rcap) < 0;
            b.row.line = ++line;
        } else {
            oom = put_char(&b, (char)ch) < 0;
        }
    }
    int bad = ferror(f);
    fclose(f);
    int rc = 0;
    if (oom)
        rc = sl_err_set(err, "out of memory");
    else if (bad)
        rc = sl_err_set(err, "%s: read error", path);
    else if (bytes > MAX_BYTES)
        rc = sl_err_set(err, "%s: larger than %ld MiB", path, MAX_BYTES >> 20);
    else if (quoted)
        rc = sl_err_set(err, "%s:%zu: a quoted field is not closed", path, quote_line);
    else if ((b.len || b.row.n) && (end_field(&b) < 0 || end_row(out, &b, &rcap) < 0))
        rc = sl_err_set(err, "out of memory");
    for (size_t i = 0; i < b.row.n; i++)
        free(b.row.field[i]);
    free(b.row.field);
    free(b.buf);
    if (rc < 0)
        sl_csv_free(out);
    return rc;
}
