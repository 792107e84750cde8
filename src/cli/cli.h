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

#include "model/campaign.h"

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

/* k for people: 1/4, 1/3, 1/2 or a decimal */
const char *cli_k_label(double k, char *buf, size_t len);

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
/* the campaign compare and report use: C by id or name, else the latest at
 * the surface's current friction estimate */
int compare_campaign(struct sl_store *st, const char *camp, const char *surface, int64_t *id,
                     struct sl_err *e);
int report_write(struct sl_store *st, int64_t campaign_id, const char *path, struct sl_err *e);
/* compare's tables (or fits) for one campaign; mu_d NULL: its only value */
int compare_print(struct sl_store *st, int64_t campaign_id, const char *mu_d,
                  const double *thresholds, size_t nthr, int fits, int boot, int csv, FILE *out,
                  struct sl_err *e);

/* The friction estimate of a surface (store/friction.h), the message
 * saying why when it has none. surface NULL: 'default' if it has friction
 * tests, else the one surface that has them. */
struct sl_surface_friction;
int friction_estimate(struct sl_store *st, const char *surface, double scale,
                      struct sl_surface_friction *fe, struct sl_err *e);

/* A run's series from its file in SI, as the reduction sees them (the
 * channels' x point into si). meta: target HPGA, target k, markers. */
#include "reduce/reduce.h"
struct run_series {
    struct sl_chanmap *map;
    double *si;
    struct sl_reduce_channel ch[SL_MAX_CHANNELS];
    size_t n, nchan;
    double rate_hz;
    double meta[4];
};
int run_series_load(struct sl_store *st, int64_t run_id, struct run_series *rs, struct sl_err *e);
void run_series_free(struct run_series *rs);

/* reduce one run from its file into the store */
int reduce_run(struct sl_store *st, int64_t run_id, const struct sl_reduce_opts *o,
               struct sl_err *e);
/* the reducer's view of a map's channels (names point into map) */
void reduce_channels(const struct sl_chanmap *map, struct sl_reduce_channel *ch);
/* A run begun in the store, acquired into its file (sl_acq_run) and reduced
 * as it streams by; returns what sl_acq_run does. *reduced says whether red
 * holds the reduction, else rerr says why. */
struct sl_acq_opts;
struct sl_acq_result;
int acquire_reduced(const struct sl_acq_opts *ao, const struct sl_reduce_opts *ro,
                    const struct sl_reduce_targets *t, struct sl_acq_result *res,
                    struct sl_reduction *red, int *reduced, struct sl_err *e, struct sl_err *rerr);
/* a reduction into the store, with its processing */
int reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduce_opts *o,
                   const struct sl_reduction *red, struct sl_err *e);

/* motion generate's engine, shared with demo: a SIMQKE set into the store,
 * all or nothing. */
struct sl_simqke_opts;
struct sl_nehrp;
int motion_generate_set(struct sl_store *st, const char *name, unsigned long long seed,
                        size_t count, const struct sl_simqke_opts *so, const struct sl_nehrp *d,
                        int threads, int64_t *set_id, struct sl_err *e);

/* predict's engine, shared with demo: runs and stores a campaign and prints
 * its tables (csv: the contract's CSV). */
struct predict_req {
    const char *set_name;
    const char *campaign_name; /* NULL: automatic */
    struct sl_grid grid;       /* HPGA, k, mu_d, mu_s */
    const double *thresholds_in;
    size_t nthr;
    int threads;
    const struct sl_surface_friction *friction; /* mu_d from these tests; NULL: given */
};
int predict_run(struct sl_store *st, const struct predict_req *r, int64_t *campaign_id,
                struct sl_err *e);
int predict_print(struct sl_store *st, int64_t campaign_id, int csv, FILE *out, struct sl_err *e);

#endif
