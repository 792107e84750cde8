/* cli.h — what the command files share: the global options, error and usage
 * reporting in the contract's form ("shakelab: COMMAND: message" on stderr,
 * exit 1 for a failure, 2 for a usage error), strict number parsing, and the
 * grid syntaxes (lists "0,1/4,1/3" and ranges "0.3:1.0:0.1"). */
#ifndef SL_CLI_H
#define SL_CLI_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

struct sl_err;
struct sl_store;

struct cli {
    const char *db_path;         /* --db, SHAKELAB_DB, or ./shakelab.db */
    volatile sig_atomic_t *stop; /* set by SIGINT/SIGTERM (main.c) */
};

enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

int cli_fail(const char *cmd, const struct sl_err *e);
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int cli_usage(const char *cmd, const char *fmt, ...);
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int cli_error(const char *cmd, const char *fmt, ...);

/* Strict parsing: the whole string, finite. 0 ok, -1 bad (message set). */
int cli_double(const char *s, const char *what, double *out, struct sl_err *e);
int cli_int(const char *s, const char *what, long lo, long hi, long *out, struct sl_err *e);
/* a decimal or a fraction p/q */
int cli_fraction(const char *s, const char *what, double *out, struct sl_err *e);
/* "a,b,c" (fractions allowed) or "lo:hi:step"; *out malloc'd */
int cli_list(const char *s, const char *what, double **out, size_t *n, struct sl_err *e);

struct sl_store *cli_open_store(const struct cli *c, const char *cmd);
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
#endif
