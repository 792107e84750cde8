/* cmd_spectrum.c — `shakelab spectrum`: the response spectra of a record
 * file, a stored motion, a motion set or a run's channel. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "lab/spectrum.h"
#include "model/err.h"
#include "report/tables.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab spectrum FILE --dt S [--unit g|m/s2] [OPTIONS]\n"
    "       shakelab spectrum MOTION [--set NAME] [OPTIONS]\n"
    "       shakelab spectrum --set NAME [--mean] [OPTIONS]\n"
    "       shakelab spectrum --run N --channel CH [OPTIONS]\n"
    "options: [--damping 0.05] [--periods LIST | A:B:N] [--target nehrp97] [--csv]\n"
    "\n"
    "The response spectra of a motion: pseudo-acceleration (g), pseudo-velocity\n"
    "(m/s) and relative displacement (m) of a linear oscillator of --damping at\n"
    "each period, the peak between samples converged to 0.1 % (sub-steps of\n"
    "h/T <= 0.02). The input is a record file (PEER AT2, one value per line with\n"
    "--dt, or time,acceleration; --dt for a file with none), a stored motion by\n"
    "name (its set by --set when the name is in more than one), every motion of\n"
    "a set (--set) or their mean and standard deviation (--mean), or a recorded\n"
    "run's accelerometer channel in physical units (--run, --channel). --periods:\n"
    "a list (0.1,0.2,0.5) or A:B:N, N periods log-spaced from A to B s (default\n"
    "0.05:4:100). --target nehrp97 adds the NEHRP 1997 design spectrum: the set's\n"
    "own, else the report's (site D, Ss 3 g, S1 1 g). --csv: period_s,psa_g,\n"
    "psv_m_s,sd_m (after motion, for a set; then psa_sd_g with --mean, and\n"
    "target_psa_g with --target).\n";

/* "A:B:N": N log-spaced periods from A to B; or a list */
static int periods_of(const char *arg, void *dst, struct sl_err *e)
{
    struct cli_list *l = dst;
    free(l->v);
    *l = (struct cli_list){0};
    const char *c1 = strchr(arg, ':');
    if (!c1) {
        if (cli_list(arg, "--periods", &l->v, &l->n, e) < 0)
            return -1;
    } else {
        char *end;
        errno = 0;
        double a = strtod(arg, &end);
        double b = *end == ':' ? strtod(end + 1, &end) : NAN;
        long n = *end == ':' ? strtol(end + 1, &end, 10) : 0;
        if (*end || errno || !(a > 0) || !(b > a) || n < 2 || n > 100000)
            return sl_err_set(e,
                              "--periods: A:B:N is N >= 2 periods from A to B > A > 0 s (got "
                              "'%s')",
                              arg);
        if (!(l->v = malloc((size_t)n * sizeof *l->v)))
            return sl_err_set(e, "out of memory");
        for (long i = 0; i < n; i++)
            l->v[i] = a * pow(b / a, (double)i / (double)(n - 1));
        l->n = (size_t)n;
    }
    for (size_t i = 0; i < l->n; i++)
        if (!(l->v[i] > 0) || !isfinite(l->v[i]))
            return sl_err_set(e, "--periods: %g s is not a period", l->v[i]);
    return 0;
}

int cmd_spectrum(const struct cli *c, int argc, char **argv)
{
    const char *set = NULL, *channel = NULL, *unit = NULL, *target = NULL;
    double dt = NAN, damping = 0.05;
    long run = 0;
    int mean = 0, csv = 0;
    struct cli_list periods = {0};
    const struct cli_opt opts[] = {
        CLI_OPT("dt", CLI_DOUBLE, &dt),
        CLI_OPT("unit", CLI_STRING, &unit),
        CLI_OPT("set", CLI_STRING, &set),
        CLI_OPT("mean", CLI_FLAG, &mean),
        CLI_OPT_INT("run", &run, 1, 1L << 53),
        CLI_OPT("channel", CLI_STRING, &channel),
        CLI_OPT("damping", CLI_DOUBLE, &damping),
        CLI_OPT_CALL("periods", &periods, periods_of),
        CLI_OPT("target", CLI_STRING, &target),
        CLI_OPT("csv", CLI_FLAG, &csv),
        {0},
    };
    int next, rc = cli_parse("spectrum", help, opts, argc, argv, 1, &next);
    const char *operand = rc == CLI_GO_ON && next < argc ? argv[next] : NULL;
    if (rc == CLI_GO_ON && next + 1 < argc)
        rc = cli_usage("spectrum", "unexpected argument '%s'", argv[next + 1]);
    if (rc == CLI_GO_ON && (run > 0) != (channel != NULL))
        rc = cli_usage("spectrum", "--run N and --channel CH go together");
    if (rc == CLI_GO_ON && run > 0 && (operand || set))
        rc = cli_usage("spectrum", "one input: a FILE or MOTION, --set, or --run");
    if (rc == CLI_GO_ON && !operand && !set && run == 0)
        rc = cli_usage("spectrum", "give a FILE or MOTION, --set NAME, or --run N --channel CH");
    if (rc == CLI_GO_ON && mean && (!set || operand))
        rc = cli_usage("spectrum", "--mean is the mean of a --set's motions");
    if (rc == CLI_GO_ON && target && strcmp(target, "nehrp97"))
        rc = cli_usage("spectrum", "--target: nehrp97 is the one target (got '%s')", target);
    if (rc == CLI_GO_ON && !(damping >= 0 && damping < 1))
        rc = cli_usage("spectrum", "--damping: a ratio in [0, 1) (got %g)", damping);
    struct sl_err e;
    if (rc == CLI_GO_ON && !periods.v && periods_of("0.05:4:100", &periods, &e) < 0)
        rc = cli_fail("spectrum", &e);
    if (rc != CLI_GO_ON) {
        free(periods.v);
        return rc;
    }
    /* an operand that is a file is a record; otherwise a stored motion */
    FILE *probe = operand ? fopen(operand, "r") : NULL;
    int is_file = probe != NULL;
    if (probe)
        fclose(probe);
    struct sl_lab_spectrum_req q = {.file = is_file ? operand : NULL,
                                    .dt_s = isnan(dt) ? 0 : dt,
                                    .unit = unit,
                                    .motion = is_file ? NULL : operand,
                                    .set = set,
                                    .mean = mean,
                                    .run_id = run,
                                    .channel = channel,
                                    .damping = damping,
                                    .periods_s = periods.v,
                                    .np = periods.n,
                                    .target = target != NULL};
    struct sl_store *st = NULL;
    if (!is_file && !(st = cli_open_store(c, "spectrum", SL_STORE_READ))) {
        free(periods.v);
        return CLI_FAIL;
    }
    struct sl_lab_spectrum s;
    if (sl_lab_spectrum(st, &q, &s, &e) < 0) {
        rc = cli_fail("spectrum", &e);
    } else {
        sl_report_spectrum(stdout, s.name, s.nm, periods.v, periods.n, s.psa, s.sd, s.psa_sd,
                           s.target_g, csv);
        sl_lab_spectrum_free(&s);
        rc = CLI_OK;
    }
    if (st)
        sl_store_close(st);
    free(periods.v);
    return rc;
}
