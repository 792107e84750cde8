/* cmd_config.c — the settings (cli.h): the store, the default surface and
 * the folder for run files, from the command line, the environment, the
 * config files (formats/config.h) or the built-in defaults; and `shakelab
 * config`, which prints them with where each came from. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "formats/config.h"
#include "model/err.h"

static const char help[] =
    "usage: shakelab config\n"
    "\n"
    "Prints the settings in effect, in the config file's form, each with where it\n"
    "came from: the command line, the environment, a config file and its line,\n"
    "or the built-in default. For each setting the first of these that has it\n"
    "wins:\n"
    "  1. the command line: --db, and a command's own options\n"
    "  2. the environment: SHAKELAB_DB, SHAKELAB_SURFACE, SHAKELAB_OUT_DIR\n"
    "  3. ./shakelab.ini, in the folder the command runs in\n"
    "  4. $XDG_CONFIG_HOME/shakelab/config.ini (default ~/.config/shakelab/)\n"
    "  5. the built-in defaults: ./shakelab.db, surface 'default', folder runs\n"
    "\n"
    "The config file, every key optional (';' starts a comment):\n"
    "  [store]\n"
    "  path = lab.db      ; the store\n"
    "  [lab]\n"
    "  surface = steel    ; the surface of friction tests and runs\n"
    "  out_dir = runs     ; the folder record writes run files to\n"
    "A relative path is relative to the folder a command runs in; ~/ is $HOME.\n"
    "An unknown section or key, a key given twice, an empty value or a line\n"
    "that is not INI is refused by every command, naming the file and the line\n"
    "(exit 2).\n";

/* the whole of a file: 1, 0 when there is none, -1 with e set */
static int read_text(const char *path, char **text, struct sl_err *e)
{
    *text = NULL;
    FILE *f = fopen(path, "r");
    if (!f) {
        if (errno == ENOENT || errno == ENOTDIR)
            return 0;
        return sl_err_set(e, "%s: cannot open: %s", path, strerror(errno));
    }
    size_t cap = 4096, len = 0;
    char *t = malloc(cap);
    int rc = 1;
    while (t) {
        if (len + 1 >= cap) {
            char *u = realloc(t, cap *= 2);
            if (!u) {
                free(t);
                t = NULL;
                break;
            }
            t = u;
        }
        size_t r = fread(t + len, 1, cap - len - 1, f);
        len += r;
        if (r == 0)
            break;
    }
    if (!t)
        rc = sl_err_set(e, "%s: out of memory", path);
    else if (ferror(f))
        rc = sl_err_set(e, "%s: cannot read: %s", path, strerror(errno));
    else if (memchr(t, 0, len))
        rc = sl_err_set(e, "%s: not a text file (a NUL byte)", path);
    fclose(f);
    if (rc < 0) {
        free(t);
        return -1;
    }
    t[len] = 0;
    *text = t;
    return 1;
}

static char *joined(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 1;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s%s", a, b);
    return s;
}

/* one setting: kept when the command line gave it, else the environment's,
 * else the first file's that has it, else the default */
static void resolve(const struct cli *c, const struct cli_settings *s, enum sl_config_key k,
                    const char *env, const char *dflt, const char **value, struct cli_origin *from)
{
    if (from->from == CLI_FROM_ARGV)
        return;
    const char *v = getenv(env);
    if (v && *v) {
        *value = v;
        *from = (struct cli_origin){CLI_FROM_ENV, env, 0};
        return;
    }
    for (int i = 0; i < CLI_CONFIG_FILES; i++)
        if (s->file[i].value[k]) {
            *value = s->file[i].value[k];
            *from = (struct cli_origin){CLI_FROM_CONFIG, c->config[i].path, s->file[i].line[k]};
            return;
        }
    *value = dflt;
    *from = (struct cli_origin){CLI_FROM_DEFAULT, NULL, 0};
}

int cli_settings_load(struct cli *c, struct cli_settings *s, struct sl_err *e)
{
    *s = (struct cli_settings){0};
    const char *home = getenv("HOME"), *xdg = getenv("XDG_CONFIG_HOME");
    if (home && !*home)
        home = NULL;
    /* the XDG base directory spec: a relative $XDG_CONFIG_HOME is ignored */
    if (xdg && xdg[0] == '/')
        s->xdg_path = joined(xdg, "/shakelab/config.ini");
    else if (home)
        s->xdg_path = joined(home, "/.config/shakelab/config.ini");
    if ((xdg && xdg[0] == '/') || home)
        if (!s->xdg_path)
            return sl_err_set(e, "out of memory");
    c->config[0] = (struct cli_config_file){"./shakelab.ini", 0};
    c->config[1] = (struct cli_config_file){s->xdg_path, 0};
    for (int i = 0; i < CLI_CONFIG_FILES; i++) {
        const char *path = c->config[i].path;
        char *text;
        int got = path ? read_text(path, &text, e) : 0;
        if (got < 0)
            return -1;
        if (!got)
            continue;
        c->config[i].read = 1;
        int rc = sl_config_parse(text, path, home, &s->file[i], e);
        free(text);
        if (rc < 0)
            return -1;
    }
    resolve(c, s, SL_CONFIG_STORE_PATH, CLI_ENV_DB, CLI_DEFAULT_DB, &c->db_path, &c->db_from);
    resolve(c, s, SL_CONFIG_SURFACE, CLI_ENV_SURFACE, CLI_DEFAULT_SURFACE, &c->surface,
            &c->surface_from);
    resolve(c, s, SL_CONFIG_OUT_DIR, CLI_ENV_OUT_DIR, CLI_DEFAULT_OUT_DIR, &c->out_dir,
            &c->out_dir_from);
    return 0;
}

void cli_settings_free(struct cli_settings *s)
{
    for (int i = 0; i < CLI_CONFIG_FILES; i++)
        sl_config_free(&s->file[i]);
    free(s->xdg_path);
    s->xdg_path = NULL;
}

const char *cli_surface_configured(const struct cli *c)
{
    return c->surface_from.from == CLI_FROM_DEFAULT ? NULL : c->surface;
}

/* "path = lab.db    ; ./shakelab.ini:2" */
static void show(enum sl_config_key k, const char *value, const struct cli_origin *from)
{
    int n = printf("%s = %s", sl_config_name(k), value);
    printf("%*s; ", n < 24 ? 24 - n : 1, "");
    switch (from->from) {
    case CLI_FROM_DEFAULT:
        printf("built-in default\n");
        break;
    case CLI_FROM_CONFIG:
        printf("%s:%d\n", from->where, from->line);
        break;
    case CLI_FROM_ENV:
        printf("environment %s\n", from->where);
        break;
    case CLI_FROM_ARGV:
        printf("command line %s\n", from->where);
        break;
    }
}

int cmd_config(const struct cli *c, int argc, char **argv)
{
    const struct cli_opt opts[] = {{0}};
    int next, rc = cli_parse("config", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next != argc)
        return cli_usage("config", "unexpected argument '%s'", argv[next]);
    printf("; the settings in effect, and where each came from\n");
    for (int i = 0; i < CLI_CONFIG_FILES; i++)
        if (c->config[i].path)
            printf("; %s: %s\n", c->config[i].path, c->config[i].read ? "read" : "absent");
        else
            printf("; the XDG config file: none (neither XDG_CONFIG_HOME nor HOME is set)\n");
    const char *value[SL_CONFIG_NKEYS] = {
        [SL_CONFIG_STORE_PATH] = c->db_path,
        [SL_CONFIG_SURFACE] = c->surface,
        [SL_CONFIG_OUT_DIR] = c->out_dir,
    };
    const struct cli_origin *from[SL_CONFIG_NKEYS] = {
        [SL_CONFIG_STORE_PATH] = &c->db_from,
        [SL_CONFIG_SURFACE] = &c->surface_from,
        [SL_CONFIG_OUT_DIR] = &c->out_dir_from,
    };
    const char *section = "";
    for (int k = 0; k < SL_CONFIG_NKEYS; k++) {
        if (strcmp(section, sl_config_section(k)))
            printf("[%s]\n", section = sl_config_section(k));
        show(k, value[k], from[k]);
    }
    return CLI_OK;
}
