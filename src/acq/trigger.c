/* trigger.c — a run's start condition, parsed (see trigger.h). */
#include "trigger.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"

/* the unit's dimension: 0 acceleration, 1 length, 2 volts */
static int dimension(enum sl_unit u)
{
    return u == SL_UNIT_G || u == SL_UNIT_MS2 ? 0 : u == SL_UNIT_V ? 2 : 1;
}

int sl_trigger_level(const char *text, const struct sl_channel *ch, double *v, struct sl_err *err)
{
    char *end;
    double x = strtod(text, &end);
    if (end == text || !isfinite(x))
        return sl_err_set(err, "'%s' is not a level (a number, with a unit such as g)", text);
    if (!*end) {
        *v = x;
        return 0;
    }
    for (int u = 0; u < SL_UNIT_COUNT; u++)
        if (!strcmp(end, sl_unit_name((enum sl_unit)u))) {
            if (dimension((enum sl_unit)u) != dimension(ch->unit))
                return sl_err_set(err, "'%s': channel '%s' is in %s, not in %s", text, ch->name,
                                  sl_unit_name(ch->unit), end);
            *v = sl_unit_from_si(ch->unit, sl_unit_to_si((enum sl_unit)u, x));
            return 0;
        }
    return sl_err_set(err, "'%s': '%s' is not a unit (g, m/s2, in, mm, m, V)", text, end);
}

static int parse_dio(const char *s, struct sl_trigger *t, struct sl_err *err)
{
    char *end;
    long sub = strtol(s, &end, 10), line = -1;
    if (end != s && *end == '/') {
        const char *l = end + 1;
        line = strtol(l, &end, 10);
        if (end == l)
            line = -1;
    }
    if (*end || sub < 0 || sub > 255 || line < 0 || line > 255)
        return sl_err_set(err, "'dio:%s': give the digital line as dio:SUBDEVICE/LINE (dio:2/0)",
                          s);
    t->kind = SL_TRIGGER_DIO;
    t->subdev = (int)sub;
    t->line = (int)line;
    snprintf(t->text, sizeof t->text, "dio:%ld/%ld", sub, line);
    return 0;
}

int sl_trigger_parse(const char *spec, const struct sl_chanmap *map, struct sl_trigger *t,
                     struct sl_err *err)
{
    double pre = t->pre_s, post = t->post_s, qs = t->quiet_s, ql = t->quiet_level;
    double settle = t->settle_s;
    memset(t, 0, sizeof *t);
    t->pre_s = pre, t->post_s = post, t->quiet_s = qs, t->quiet_level = ql;
    t->settle_s = settle;
    if (!strcmp(spec, "manual")) {
        snprintf(t->text, sizeof t->text, "manual");
        return 0;
    }
    if (!strncmp(spec, "dio:", 4))
        return parse_dio(spec + 4, t, err);
    if (!strncmp(spec, "ext:", 4)) {
        char *end;
        long line = strtol(spec + 4, &end, 10);
        if (end == spec + 4 || *end || line < 0 || line > 255)
            return sl_err_set(err, "'%s': give the board's external trigger line as ext:LINE",
                              spec);
        t->kind = SL_TRIGGER_EXT;
        t->line = (int)line;
        snprintf(t->text, sizeof t->text, "ext:%ld", line);
        return 0;
    }
    const char *s = spec;
    t->edge = SL_EDGE_ABOVE;
    if (!strncmp(s, "rising:", 7))
        t->edge = SL_EDGE_RISING, s += 7;
    else if (!strncmp(s, "falling:", 8))
        t->edge = SL_EDGE_FALLING, s += 8;
    size_t n = strcspn(s, "<>");
    char op = s[n];
    if (!op || n == 0 || n >= sizeof map->ch[0].name)
        return sl_err_set(err,
                          "'%s' is not a trigger: give manual, dio:SUBDEVICE/LINE, ext:LINE, "
                          "CH>LEVEL, rising:CH>LEVEL or falling:CH<LEVEL",
                          spec);
    if ((op == '<') != (t->edge == SL_EDGE_FALLING))
        return sl_err_set(err, "'%s': %s", spec,
                          op == '<' ? "'<' goes with falling:CH<LEVEL"
                                    : "a falling crossing is falling:CH<LEVEL");
    char name[sizeof map->ch[0].name];
    memcpy(name, s, n);
    name[n] = 0;
    /* a channel's name, else the one channel of that role */
    size_t found = map->n;
    for (size_t c = 0; c < map->n && found == map->n; c++)
        if (!strcmp(map->ch[c].name, name))
            found = c;
    for (size_t c = 0; c < map->n && found == map->n; c++)
        if (!strcmp(sl_role_name(map->ch[c].role), name))
            found = c;
    if (found == map->n)
        return sl_err_set(err, "trigger '%s': the channel map has no channel or role '%s'", spec,
                          name);
    t->kind = SL_TRIGGER_LEVEL;
    t->chan = found;
    struct sl_err why;
    if (sl_trigger_level(s + n + 1, &map->ch[found], &t->level, &why) < 0)
        return sl_err_set(err, "trigger '%s': %s", spec, why.msg);
    if (t->edge == SL_EDGE_ABOVE && !(t->level > 0))
        return sl_err_set(err, "trigger '%s': |x| > LEVEL needs a level above 0", spec);
    snprintf(t->text, sizeof t->text, "%s%s%c%.9g%s",
             t->edge == SL_EDGE_RISING    ? "rising:"
             : t->edge == SL_EDGE_FALLING ? "falling:"
                                          : "",
             map->ch[found].name, op, t->level, sl_unit_name(map->ch[found].unit));
    return 0;
}
