/* json.c — JSON written as a stream (see json.h). */
#include "json.h"

#include <math.h>

void sl_json_start(struct sl_json *j, FILE *o)
{
    j->o = o;
    j->depth = 0;
    j->members[0] = 0;
}

static void text(FILE *o, const char *s)
{
    fputc('"', o);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++)
        if (*c == '"' || *c == '\\')
            fprintf(o, "\\%c", *c);
        else if (*c == '\n')
            fputs("\\n", o);
        else if (*c == '\t')
            fputs("\\t", o);
        else if (*c < 0x20 || *c == 0x7f)
            fprintf(o, "\\u%04x", *c);
        else
            fputc(*c, o);
    fputc('"', o);
}

/* the comma before a member, its indent and its key */
static void member(struct sl_json *j, const char *key)
{
    if (j->members[j->depth]++)
        fputc(',', j->o);
    if (j->depth) {
        fputc('\n', j->o);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->o);
    }
    if (key) {
        text(j->o, key);
        fputs(": ", j->o);
    }
}

static void level(struct sl_json *j, const char *key, char c)
{
    member(j, key);
    fputc(c, j->o);
    if (j->depth + 1 < SL_JSON_DEPTH) {
        j->members[++j->depth] = 0;
        j->close[j->depth] = c == '{' ? '}' : ']';
    }
}

void sl_json_object(struct sl_json *j, const char *key)
{
    level(j, key, '{');
}

void sl_json_array(struct sl_json *j, const char *key)
{
    level(j, key, '[');
}

void sl_json_end(struct sl_json *j)
{
    if (j->depth <= 0)
        return;
    char c = j->close[j->depth];
    int had = j->members[j->depth--]; /* an empty level closes on its line */
    if (had) {
        fputc('\n', j->o);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->o);
    }
    fputc(c, j->o);
}

void sl_json_str(struct sl_json *j, const char *key, const char *s)
{
    member(j, key);
    if (s)
        text(j->o, s);
    else
        fputs("null", j->o);
}

void sl_json_num(struct sl_json *j, const char *key, double v)
{
    member(j, key);
    if (isfinite(v))
        fprintf(j->o, "%.17g", v);
    else
        fputs("null", j->o);
}

void sl_json_int(struct sl_json *j, const char *key, int64_t v)
{
    member(j, key);
    fprintf(j->o, "%lld", (long long)v);
}

void sl_json_bool(struct sl_json *j, const char *key, int v)
{
    member(j, key);
    fputs(v ? "true" : "false", j->o);
}

int sl_json_finish(struct sl_json *j)
{
    fputc('\n', j->o);
    return j->depth ? -1 : 0;
}
