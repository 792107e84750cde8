/* table.c — the table's limits (see table.h). */
#include "table.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ini.h"
#include "model/err.h"
#include "model/units.h"

static const char *const keys[] = {"stroke_m", "velocity_m_s", "acceleration_g", "payload_kg",
                                   "rate_hz"};
enum { NKEYS = sizeof keys / sizeof keys[0] };

struct parse {
    const char *file;
    double v[NKEYS];
    int line[NKEYS];
    struct sl_err *err;
    int bad;
};

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static int
refuse(struct parse *p, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sl_ini_verror(p->err, p->file, line, fmt, ap);
    va_end(ap);
    p->bad = line;
    return 0;
}

static int on_key(void *user, const struct sl_ini_pos *at, const char *key, const char *value)
{
    struct parse *p = user;
    if (p->bad)
        return 1;
    if (!at->section_no)
        return refuse(p, at->line, "'%s' is outside any section (the keys are under [table])", key);
    if (strcmp(at->section, "table"))
        return refuse(p, at->section_line, "unknown section [%s] (the one section is [table])",
                      at->section);
    int k = 0;
    while (k < NKEYS && strcmp(keys[k], key))
        k++;
    if (k == NKEYS)
        return refuse(p, at->line,
                      "unknown key '%s' in [table] (it holds: stroke_m, velocity_m_s, "
                      "acceleration_g, payload_kg, rate_hz)",
                      key);
    if (p->line[k])
        return refuse(p, at->line, "[table] %s is given twice (first on line %d)", key, p->line[k]);
    char *end;
    double x = strtod(value, &end);
    if (!*value || *end || !isfinite(x) || !(x > 0))
        return refuse(p, at->line, "[table] %s = '%s' is not a number above 0", key, value);
    p->v[k] = x;
    p->line[k] = at->line;
    return 1;
}

int sl_table_parse(const char *text, const char *file, struct sl_table *t, struct sl_err *err)
{
    struct sl_err scratch;
    struct parse p = {.file = file, .err = err ? err : &scratch};
    int rc = sl_ini_parse(text, on_key, &p);
    if (rc < 0)
        return sl_err_set(err, "%s: out of memory", file);
    if (rc > 0 && !p.bad)
        refuse(&p, rc, "not '[section]' or 'key = value'");
    if (p.bad)
        return -1;
    for (int k = 0; k < NKEYS; k++)
        if (!p.line[k])
            return sl_err_set(err,
                              "%s: [table] %s is missing (the file gives stroke_m, "
                              "velocity_m_s, acceleration_g, payload_kg and rate_hz)",
                              file, keys[k]);
    *t = (struct sl_table){.stroke_m = p.v[0],
                           .velocity_ms = p.v[1],
                           .acceleration_ms2 = p.v[2] * SL_G,
                           .payload_kg = p.v[3],
                           .rate_hz = p.v[4]};
    return 0;
}

int sl_table_load(const char *path, struct sl_table *t, struct sl_err *err)
{
    char *text = sl_ini_read_file(path, err);
    if (!text)
        return -1;
    int rc = sl_table_parse(text, path, t, err);
    free(text);
    return rc;
}
