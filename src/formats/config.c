/* config.c — the settings file (see config.h). */
#include "config.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ini.h"

static const struct {
    const char *section, *name;
} keys[SL_CONFIG_NKEYS] = {
    [SL_CONFIG_STORE_PATH] = {"store", "path"},
    [SL_CONFIG_SURFACE] = {"lab", "surface"},
    [SL_CONFIG_OUT_DIR] = {"lab", "out_dir"},
};

const char *sl_config_section(enum sl_config_key k)
{
    return keys[k].section;
}

const char *sl_config_name(enum sl_config_key k)
{
    return keys[k].name;
}

struct parse {
    const char *file, *home;
    struct sl_config *c;
    struct sl_err *err;
    int bad; /* the line the message is about, 0: none yet */
    int oom;
};

/* the keys a section holds, for a message: "path" or "surface, out_dir" */
static void known_keys(const char *section, char *buf, size_t len)
{
    size_t at = 0;
    buf[0] = 0;
    for (int k = 0; k < SL_CONFIG_NKEYS; k++)
        if (!strcmp(keys[k].section, section) && at < len)
            at += (size_t)snprintf(buf + at, len - at, "%s%s", at ? ", " : "", keys[k].name);
}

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

/* value with "~" or "~/" put under home; NULL after saying why */
static char *expanded(struct parse *p, const struct sl_ini_pos *at, const char *value)
{
    const char *rest = value;
    const char *home = "";
    if (value[0] == '~' && (value[1] == 0 || value[1] == '/')) {
        if (!p->home || !*p->home) {
            refuse(p, at->line, "'%s' starts with ~, but there is no home folder (HOME)", value);
            return NULL;
        }
        home = p->home;
        rest = value + 1;
    }
    size_t n = strlen(home) + strlen(rest) + 1;
    char *s = malloc(n);
    if (!s) {
        p->oom = 1;
        return NULL;
    }
    snprintf(s, n, "%s%s", home, rest);
    return s;
}

static int on_key(void *user, const struct sl_ini_pos *at, const char *key, const char *value)
{
    struct parse *p = user;
    if (p->bad || p->oom) /* the first bad line is the one reported */
        return 1;
    if (!at->section_no)
        return refuse(p, at->line,
                      "'%s' is outside any section (the keys are under [store] and [lab])", key);
    int k = 0, section_known = 0;
    for (; k < SL_CONFIG_NKEYS; k++) {
        section_known |= !strcmp(keys[k].section, at->section);
        if (!strcmp(keys[k].section, at->section) && !strcmp(keys[k].name, key))
            break;
    }
    if (!section_known)
        return refuse(p, at->section_line,
                      "unknown section [%s] (the sections are [store] and [lab])", at->section);
    if (k == SL_CONFIG_NKEYS) {
        char known[128];
        known_keys(at->section, known, sizeof known);
        return refuse(p, at->line, "unknown key '%s' in [%s] (it holds: %s)", key, at->section,
                      known);
    }
    if (p->c->value[k]) {
        return refuse(p, at->line, "[%s] %s is given twice (first on line %d)", keys[k].section,
                      keys[k].name, p->c->line[k]);
    }
    if (!*value)
        return refuse(p, at->line, "[%s] %s is empty", keys[k].section, keys[k].name);
    char *v = expanded(p, at, value);
    if (!v)
        return 0;
    p->c->value[k] = v;
    p->c->line[k] = at->line;
    return 1;
}

void sl_config_free(struct sl_config *c)
{
    for (int k = 0; k < SL_CONFIG_NKEYS; k++)
        free(c->value[k]);
    *c = (struct sl_config){0};
}

int sl_config_parse(const char *text, const char *file, const char *home, struct sl_config *c,
                    struct sl_err *err)
{
    struct sl_err scratch;
    *c = (struct sl_config){0};
    struct parse p = {.file = file, .home = home, .c = c, .err = err ? err : &scratch};
    int rc = sl_ini_parse(text, on_key, &p);
    if (rc == 0 && !p.oom)
        return 0;
    sl_config_free(c);
    if (p.oom || rc < 0)
        return sl_err_set(err, "%s: out of memory", file);
    if (!p.bad) /* the reader's own: a line that is not INI */
        sl_err_set(err, "%s:%d: not a [section] or a 'key = value' line", file, rc);
    return -1;
}
