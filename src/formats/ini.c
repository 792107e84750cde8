/* ini.c — INI text through libinih without its line limits (see ini.h). */
#include "ini.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"

struct reader {
    const char *text; /* what is left */
    int line;         /* the line just handed over */
    char *section;    /* the current section, as this reader saw it */
    int section_no, section_line;
    sl_ini_handler handler;
    void *user;
    int error; /* the first bad line */
    int oom;
};

static void note_error(struct reader *r, int line)
{
    if (!r->error)
        r->error = line;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = 0;
    return s;
}

static void set_section(struct reader *r, const char *name, size_t n)
{
    char *s = malloc(n + 1);
    if (!s) {
        r->oom = 1;
        return;
    }
    memcpy(s, name, n);
    s[n] = 0;
    free(r->section);
    r->section = s;
    r->section_no++;
    r->section_line = r->line;
}

static int call(struct reader *r, const char *key, const char *value)
{
    if (r->error) /* the first bad line is the one reported */
        return 1;
    struct sl_ini_pos at = {r->section ? r->section : "", r->section_no, r->section_line, r->line};
    return r->handler(r->user, &at, key, value);
}

/* a line too long for libinih: key = value, as libinih would split it */
static void long_line(struct reader *r, char *s)
{
    if (*s == '[') { /* a header: libinih would have cut it */
        char *end = strchr(s, ']');
        if (!end) {
            note_error(r, r->line);
            return;
        }
        char *name = trim(s + 1);
        *end = 0;
        set_section(r, name, strlen(trim(name)));
        return;
    }
    char *sep = strpbrk(s, "=:");
    if (!sep) {
        note_error(r, r->line);
        return;
    }
    *sep = 0;
    char *value = sep + 1;
    for (char *c = value; *c; c++) /* an inline comment: " ;" */
        if (*c == ';' && c > value && isspace((unsigned char)c[-1])) {
            *c = 0;
            break;
        }
    if (!call(r, trim(s), trim(value)))
        note_error(r, r->line);
}

static char *reader(char *str, int num, void *stream)
{
    struct reader *r = stream;
    if (!*r->text)
        return NULL;
    size_t n = strcspn(r->text, "\n");
    const char *next = r->text + n + (r->text[n] == '\n');
    char *line = malloc(n + 1);
    if (!line) {
        r->oom = 1;
        return NULL;
    }
    memcpy(line, r->text, n);
    line[n] = 0;
    r->text = next;
    r->line++;
    char *s = line;
    while (*s == ' ' || *s == '\t')
        s++;
    size_t len = strlen(s);
    if (len && s[len - 1] == '\r')
        s[--len] = 0;
    if (*s == ';' || *s == '#') { /* a comment: nothing in it is read */
        str[0] = '\n', str[1] = 0;
    } else if (len + 2 <= (size_t)num) {
        if (*s == '[') {
            char *end = strchr(s, ']');
            if (!end)
                note_error(r, r->line);
            else {
                char *name = s + 1;
                while (isspace((unsigned char)*name))
                    name++;
                size_t k = (size_t)(end - name);
                while (k && isspace((unsigned char)name[k - 1]))
                    k--;
                set_section(r, name, k);
            }
        } else if (*s && !strpbrk(s, "=:"))
            note_error(r, r->line); /* neither a header nor key = value */
        memcpy(str, s, len);
        str[len] = '\n', str[len + 1] = 0;
    } else {
        long_line(r, s);
        str[0] = '\n', str[1] = 0;
    }
    free(line);
    return str;
}

/* libinih's call: passed on with this reader's section and line */
static int on_value(void *user, const char *section, const char *key, const char *value)
{
    (void)section;
    return call(user, key, value);
}

int sl_ini_parse(const char *text, sl_ini_handler handler, void *user)
{
    struct reader r = {.text = text ? text : "", .handler = handler, .user = user};
    /* libinih's reader and handler share one user pointer: the reader's */
    int rc = ini_parse_stream(reader, &r, on_value, &r);
    free(r.section);
    if (r.oom || rc < 0)
        return -1;
    if (r.error && (rc == 0 || r.error < rc))
        return r.error;
    return rc;
}

char *sl_ini_read_file(const char *path, struct sl_err *err)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return sl_err_set(err, "%s: cannot open: %s", path, strerror(errno)), NULL;
    char *text = NULL;
    size_t cap = 0, len = 0;
    for (;;) {
        if (len + 4096 + 1 > cap) {
            cap = cap ? 2 * cap : 8192;
            char *t = realloc(text, cap);
            if (!t) {
                free(text);
                fclose(f);
                return sl_err_set(err, "%s: out of memory", path), NULL;
            }
            text = t;
        }
        size_t r = fread(text + len, 1, 4096, f);
        len += r;
        if (r < 4096)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(text);
        return sl_err_set(err, "%s: read error", path), NULL;
    }
    text[len] = 0;
    return text;
}

void sl_ini_verror(struct sl_err *e, const char *file, int line, const char *fmt, va_list ap)
{
    int n = snprintf(e->msg, sizeof e->msg, "%s:%d: ", file, line);
    if (n >= 0 && (size_t)n < sizeof e->msg)
        vsnprintf(e->msg + n, sizeof e->msg - (size_t)n, fmt, ap);
}
