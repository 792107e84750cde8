/* cli.h — what the command files share: the global options and settings
 * (command line > environment > config file > built-in default, each with
 * where it came from), error and usage reporting in the contract's form
 * ("shakelab: COMMAND: message" on stderr, exit 1 for a failure, 2 for a
 * usage error) with a suggestion for a mistyped name, strict number parsing,
 * and the grid syntaxes (lists "0,1/4,1/3" and ranges "0.3:1.0:0.1"). */
#ifndef SL_CLI_H
#define SL_CLI_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "formats/config.h"
#include "store/store.h"

struct sl_err;

/* where a setting came from (`shakelab config` shows it) */
enum cli_source { CLI_FROM_DEFAULT, CLI_FROM_CONFIG, CLI_FROM_ENV, CLI_FROM_ARGV };
struct cli_origin {
    enum cli_source from;
    const char *where; /* the file (CONFIG), the variable (ENV), the option (ARGV) */
    int line;          /* CONFIG: the file's line */
};
/* the config files, the first winning over the second key by key */
enum { CLI_CONFIG_FILES = 2 };
struct cli_config_file {
    const char *path; /* NULL: no such place (no HOME) */
    int read;         /* 1 read, 0 absent */
};

struct cli {
    const char *db_path;         /* --db, SHAKELAB_DB, config, or ./shakelab.db */
    volatile sig_atomic_t *stop; /* set by SIGINT/SIGTERM (main.c) */
    const char *surface;         /* default surface: config/env, else "default" */
    const char *out_dir;         /* folder for run files: config/env, else "runs" */
    struct cli_origin db_from, surface_from, out_dir_from;
    struct cli_config_file config[CLI_CONFIG_FILES]; /* ./shakelab.ini, the XDG file */
};

/* The built-in defaults, and the variables that override the config */
#define CLI_DEFAULT_DB "shakelab.db"
#define CLI_DEFAULT_SURFACE "default"
#define CLI_DEFAULT_OUT_DIR "runs"
#define CLI_ENV_DB "SHAKELAB_DB"
#define CLI_ENV_SURFACE "SHAKELAB_SURFACE"
#define CLI_ENV_OUT_DIR "SHAKELAB_OUT_DIR"

/* What main keeps alive for struct cli's strings until it exits. */
struct cli_settings {
    struct sl_config file[CLI_CONFIG_FILES];
    char *xdg_path;
};
/* c's settings: a --db main already set (db_from CLI_FROM_ARGV) stays;
 * then the environment (a variable set and not empty), ./shakelab.ini,
 * $XDG_CONFIG_HOME/shakelab/config.ini (default ~/.config), and the
 * built-in default, each key from the first that has it. 0, or -1 with e
 * naming the file and line at fault. cli_settings_free in either case. */
int cli_settings_load(struct cli *c, struct cli_settings *s, struct sl_err *e);
void cli_settings_free(struct cli_settings *s);
/* the surface configured (command line aside), or NULL when none was: for
 * a command whose own fallback is 'the one surface with tests' */
const char *cli_surface_configured(const struct cli *c);

enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

int cli_fail(const char *cmd, const struct sl_err *e);
/* on stderr: n runs' model at the friction-test mu_d is of an older
 * friction estimate (left_out: and the command left them out) */
void cli_stale_models(const char *cmd, size_t n, int left_out);
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int cli_usage(const char *cmd, const char *fmt, ...);
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int cli_error(const char *cmd, const char *fmt, ...);

/* The candidate among cands[0..n) that got was most likely meant to be:
 * the nearest within two edits (Damerau-Levenshtein: a swap of neighbours
 * is one edit) and fewer edits than got has letters, else the one candidate
 * got begins; NULL when none is, or two are equally near. */
const char *cli_suggest(const char *got, const char *const *cands, size_t n);
/* "shakelab: CMD: unknown WHAT 'PREgot' (did you mean 'PREx'?)", or with
 * no suggestion "(see 'shakelab CMD --help')"; cmd NULL: "shakelab:
 * unknown WHAT ...". pre is put before every name ("--" for options).
 * Returns CLI_USAGE. */
int cli_unknown(const char *cmd, const char *what, const char *pre, const char *got,
                const char *const *cands, size_t n);
/* 1 when argv[first..] asks for help (--help or -h, before any "--") */
int cli_help_asked(int argc, char **argv, int first);

/* Strict parsing: the whole string, finite. 0 ok, -1 bad (message set). */
int cli_double(const char *s, const char *what, double *out, struct sl_err *e);
int cli_int(const char *s, const char *what, long lo, long hi, long *out, struct sl_err *e);
/* a decimal or a fraction p/q */
int cli_fraction(const char *s, const char *what, double *out, struct sl_err *e);
/* "a,b,c" (fractions allowed; no empty item) or "lo:hi:step" (each value
 * to 12 significant digits, so 0.3:0.7:0.1 ends at 0.7); *out malloc'd */
int cli_list(const char *s, const char *what, double **out, size_t *n, struct sl_err *e);

/* What a number may be: [lo, hi], either end open, in a unit (for the
 * message); the ranges the commands share */
struct cli_range {
    double lo, hi;
    int open_lo, open_hi;
    const char *unit;
};
extern const struct cli_range cli_hpga, cli_k, cli_mu_d, cli_mu_s, cli_thresholds;
/* 0, or -1 saying "WHAT: V is outside [lo, hi] UNIT" */
int cli_in_range(double v, const struct cli_range *r, const char *what, struct sl_err *e);
/* a list's values each in r (NULL: any) and none twice (to SL_GRID_EPS) */
int cli_list_check(const double *v, size_t n, const struct cli_range *r, const char *what,
                   struct sl_err *e);

/* One table per command describes its options; cli_parse reads them with
 * getopt_long (so --name=value, abbreviations and any order work) and
 * stores each value where dst points, checked as its kind says:
 *   CLI_FLAG      int, set to 1
 *   CLI_STRING    const char *, not empty
 *   CLI_DOUBLE    double, finite
 *   CLI_FRACTION  double, a decimal or p/q
 *   CLI_INT       long in [lo, hi]
 *   CLI_LIST      struct cli_list: "a,b,c" (fractions) or "lo:hi:step"; a
 *                 repeated option replaces the list
 *   CLI_CALL      call(arg, dst, err): whatever the option needs
 * A number, or each of a list, must lie in `range` when one is given; a
 * list holds no value twice.
 * --help (or -h) prints help to stdout. A bad value is a usage error naming
 * the option; an unknown option is one with a suggestion (cli_unknown), an
 * ambiguous abbreviation names what it could be, and a missing value says
 * "option '--X' needs a value": getopt's own messages are never printed. */
enum cli_kind { CLI_FLAG, CLI_STRING, CLI_DOUBLE, CLI_FRACTION, CLI_INT, CLI_LIST, CLI_CALL };
struct cli_list {
    double *v;
    size_t n;
};
struct cli_opt {
    const char *name; /* without the leading -- */
    enum cli_kind kind;
    void *dst;
    long lo, hi;                                               /* CLI_INT */
    int (*call)(const char *arg, void *dst, struct sl_err *e); /* CLI_CALL */
    const struct cli_range *range; /* CLI_DOUBLE, CLI_FRACTION, CLI_LIST; NULL: any */
};
#define CLI_OPT(n, k, d)                                                                           \
    {                                                                                              \
        .name = (n), .kind = (k), .dst = (d)                                                       \
    }
#define CLI_OPT_IN(n, k, d, r)                                                                     \
    {                                                                                              \
        .name = (n), .kind = (k), .dst = (d), .range = (r)                                         \
    }
#define CLI_OPT_INT(n, d, l, h)                                                                    \
    {                                                                                              \
        .name = (n), .kind = CLI_INT, .dst = (d), .lo = (l), .hi = (h)                             \
    }
#define CLI_OPT_CALL(n, d, f)                                                                      \
    {                                                                                              \
        .name = (n), .kind = CLI_CALL, .dst = (d), .call = (f)                                     \
    }
/* CLI_GO_ON: parsed, the operands start at *next; otherwise the exit code
 * (CLI_OK after --help, CLI_USAGE after a bad option), already said. The
 * table ends with a {0} entry; parsing starts at argv[first]. */
enum { CLI_GO_ON = -1 };
int cli_parse(const char *cmd, const char *help, const struct cli_opt *opts, int argc, char **argv,
              int first, int *next);
/* the CLI_LIST values a table holds, freed */
void cli_opts_free(const struct cli_opt *opts);
/* a copy of n values as a list (for defaults); 0 or -1 */
int cli_list_copy(const double *v, size_t n, struct cli_list *out, struct sl_err *e);

/* the store for a command that reads it (SL_STORE_READ: never made) or
 * writes it; NULL after saying why */
struct sl_store *cli_open_store(const struct cli *c, const char *cmd, enum sl_store_mode mode);
int cli_threads_default(void);
int cli_is_tty(FILE *f);

int cmd_motion(const struct cli *c, int argc, char **argv);
int cmd_slide(const struct cli *c, int argc, char **argv);
int cmd_predict(const struct cli *c, int argc, char **argv);
int cmd_demo(const struct cli *c, int argc, char **argv);
int cmd_record(const struct cli *c, int argc, char **argv);
int cmd_runs(const struct cli *c, int argc, char **argv);
int cmd_recover(const struct cli *c, int argc, char **argv);
int cmd_reduce(const struct cli *c, int argc, char **argv);
int cmd_friction(const struct cli *c, int argc, char **argv);
int cmd_compare(const struct cli *c, int argc, char **argv);
int cmd_report(const struct cli *c, int argc, char **argv);
int cmd_export(const struct cli *c, int argc, char **argv);
int cmd_campaigns(const struct cli *c, int argc, char **argv);
int cmd_plan(const struct cli *c, int argc, char **argv);
int cmd_drive(const struct cli *c, int argc, char **argv);
int cmd_spectrum(const struct cli *c, int argc, char **argv);
int cmd_config(const struct cli *c, int argc, char **argv);
/* drive and plan check: their shared --table, --mass-kg and --taper
 * checked into o (table holds the limits read): CLI_GO_ON, or the exit
 * code after saying why */
struct sl_table;
struct sl_lab_drive_opts;
int cli_drive_opts(const char *cmd, const char *table_path, double mass_kg, double taper_s,
                   struct sl_table *table, struct sl_lab_drive_opts *o);
/* drive play and record --play: the drive file on uri's analogue output,
 * --volts-per-g or --volts-per-m and --ao (NULL: 0,1) checked into o:
 * CLI_GO_ON, or the exit code after saying why */
struct sl_lab_play_opts;
int cli_play_opts(const char *cmd, const char *uri, const char *file, double vg, double vm,
                  const char *ao, struct sl_lab_play_opts *o);
#endif
