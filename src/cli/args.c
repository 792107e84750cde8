/* args.c — shared command-line helpers (see cli.h). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "model/campaign.h"
#include "model/err.h"
#include "model/paper.h"
#include "store/store.h"

int cli_fail(const char *cmd, const struct sl_err *e)
{
    fprintf(stderr, "shakelab: %s: %s\n", cmd, e->msg);
    return CLI_FAIL;
}

int cli_usage(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "shakelab: %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, " (see 'shakelab %s --help')\n", cmd);
    va_end(ap);
    return CLI_USAGE;
}

int cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "shakelab: %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return CLI_FAIL;
}

int cli_double(const char *s, const char *what, double *out, struct sl_err *e)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (!*s || *end || errno == ERANGE || !isfinite(v))
        return sl_err_set(e, "%s: '%s' is not a number", what, s);
    *out = v;
    return 0;
}

int cli_int(const char *s, const char *what, long lo, long hi, long *out, struct sl_err *e)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (!*s || *end || errno == ERANGE)
        return sl_err_set(e, "%s: '%s' is not a whole number", what, s);
    if (v < lo || v > hi)
        return sl_err_set(e, "%s: %ld is outside [%ld, %ld]", what, v, lo, hi);
    *out = v;
    return 0;
}

int cli_fraction(const char *s, const char *what, double *out, struct sl_err *e)
{
    const char *slash = strchr(s, '/');
    if (!slash)
        return cli_double(s, what, out, e);
    char num[64];
    size_t len = (size_t)(slash - s);
    if (len == 0 || len >= sizeof num)
        return sl_err_set(e, "%s: '%s' is not a number or fraction", what, s);
    memcpy(num, s, len);
    num[len] = 0;
    double p = 0, q = 1;
    if (cli_double(num, what, &p, e) < 0 || cli_double(slash + 1, what, &q, e) < 0 || q == 0)
        return sl_err_set(e, "%s: '%s' is not a number or fraction", what, s);
    *out = p / q;
    return 0;
}

/* x to 12 significant digits: a range's values as they are written */
static double decimal(double x)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%.12g", x);
    return strtod(buf, NULL);
}

static int range_values(char *copy, const char *s, const char *what, double **out, size_t *n,
                        struct sl_err *e)
{
    char *a = copy, *b = strchr(a, ':'), *c;
    *b++ = 0;
    if (!(c = strchr(b, ':')))
        return sl_err_set(e, "%s: a range is lo:hi:step (got '%s')", what, s);
    *c++ = 0;
    double lo = 0, hi = 0, step = 0;
    if (cli_double(a, what, &lo, e) < 0 || cli_double(b, what, &hi, e) < 0 ||
        cli_double(c, what, &step, e) < 0)
        return -1;
    double span = (hi - lo) / step;
    if (!(step > 0) || hi < lo || !(span <= 1e6))
        return sl_err_set(e, "%s: range '%s' needs lo <= hi, a step > 0 and at most 10^6 values",
                          what, s);
    size_t cnt = (size_t)floor(span * (1 + 1e-12) + 1e-9) + 1;
    double *v = malloc(cnt * sizeof *v);
    if (!v)
        return sl_err_set(e, "out of memory");
    for (size_t i = 0; i < cnt; i++)
        v[i] = decimal(lo + step * (double)i);
    *out = v;
    *n = cnt;
    return 0;
}

static int list_values(char *copy, const char *s, const char *what, double **out, size_t *n,
                       struct sl_err *e)
{
    size_t cap = 1;
    for (const char *p = copy; *p; p++)
        cap += *p == ',';
    double *v = malloc(cap * sizeof *v);
    if (!v)
        return sl_err_set(e, "out of memory");
    char *tok = copy;
    for (size_t i = 0; i < cap; i++) {
        char *comma = strchr(tok, ',');
        if (comma)
            *comma = 0;
        if (!*tok) {
            free(v);
            return sl_err_set(e, "%s: an empty item in '%s'", what, s);
        }
        if (cli_fraction(tok, what, &v[i], e) < 0) {
            free(v);
            return -1;
        }
        tok = comma + 1;
    }
    *out = v;
    *n = cap;
    return 0;
}

int cli_list(const char *s, const char *what, double **out, size_t *n, struct sl_err *e)
{
    *out = NULL;
    *n = 0;
    char *copy = strdup(s);
    if (!copy)
        return sl_err_set(e, "out of memory");
    int rc = strchr(copy, ':') ? range_values(copy, s, what, out, n, e)
                               : list_values(copy, s, what, out, n, e);
    free(copy);
    return rc;
}

int cli_list_check(const double *v, size_t n, const struct cli_range *r, const char *what,
                   struct sl_err *e)
{
    for (size_t i = 0; r && i < n; i++)
        if (cli_in_range(v[i], r, what, e) < 0)
            return -1;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            if (v[i] == v[j])
                return sl_err_set(e, "%s: %.12g is given twice", what, v[i]);
            else if (fabs(v[i] - v[j]) < SL_GRID_EPS)
                return sl_err_set(e, "%s: %.15g and %.15g are one grid value (to %g)", what, v[j],
                                  v[i], SL_GRID_EPS);
    return 0;
}

const struct cli_range cli_hpga = {SL_HPGA_MIN_G, SL_HPGA_MAX_G, 0, 0, "g"},
                       cli_k = {0, 1, 0, 1, ""}, cli_mu_d = {0, SL_MU_MAX, 0, 0, ""},
                       cli_mu_s = {0, SL_MU_MAX, 1, 0, ""},
                       cli_thresholds = {SL_THRESHOLD_MIN_IN, SL_THRESHOLD_MAX_IN, 0, 0, "in"};

int cli_in_range(double v, const struct cli_range *r, const char *what, struct sl_err *e)
{
    if ((r->open_lo ? v > r->lo : v >= r->lo) && (r->open_hi ? v < r->hi : v <= r->hi))
        return 0;
    return sl_err_set(e, "%s: %g is outside %c%g, %g%c%s%s", what, v, r->open_lo ? '(' : '[', r->lo,
                      r->hi, r->open_hi ? ')' : ']', *r->unit ? " " : "", r->unit);
}

int cli_parse(const char *cmd, const char *help, const struct cli_opt *opts, int argc, char **argv,
              int first, int *next)
{
    size_t n = 0;
    while (opts[n].name)
        n++;
    struct option *lo = calloc(n + 2, sizeof *lo);
    if (!lo)
        return cli_error(cmd, "out of memory");
    for (size_t i = 0; i < n; i++)
        lo[i] = (struct option){opts[i].name,
                                opts[i].kind == CLI_FLAG ? no_argument : required_argument, NULL,
                                256 + (int)i};
    lo[n] = (struct option){"help", no_argument, NULL, 'h'};
    optind = first;
    int o, rc = CLI_GO_ON;
    while (rc == CLI_GO_ON && (o = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
        if (o == 'h') {
            fputs(help, stdout);
            rc = CLI_OK;
            break;
        }
        if (o < 256 || o >= 256 + (int)n) {
            rc = cli_usage(cmd, "bad option");
            break;
        }
        const struct cli_opt *q = &opts[o - 256];
        char what[64];
        snprintf(what, sizeof what, "--%s", q->name);
        struct sl_err e;
        int bad = 0;
        switch (q->kind) {
        case CLI_FLAG:
            *(int *)q->dst = 1;
            break;
        case CLI_STRING:
            *(const char **)q->dst = optarg;
            if (!*optarg)
                bad = sl_err_set(&e, "%s: empty", what);
            break;
        case CLI_DOUBLE:
            bad = cli_double(optarg, what, q->dst, &e) ||
                  (q->range && cli_in_range(*(double *)q->dst, q->range, what, &e));
            break;
        case CLI_FRACTION:
            bad = cli_fraction(optarg, what, q->dst, &e) ||
                  (q->range && cli_in_range(*(double *)q->dst, q->range, what, &e));
            break;
        case CLI_INT:
            bad = cli_int(optarg, what, q->lo, q->hi, q->dst, &e);
            break;
        case CLI_LIST: {
            struct cli_list *l = q->dst;
            free(l->v);
            bad = cli_list(optarg, what, &l->v, &l->n, &e) ||
                  cli_list_check(l->v, l->n, q->range, what, &e);
            break;
        }
        case CLI_CALL:
            bad = q->call(optarg, q->dst, &e);
            break;
        }
        if (bad)
            rc = cli_usage(cmd, "%s", e.msg);
    }
    free(lo);
    *next = optind;
    return rc;
}

void cli_opts_free(const struct cli_opt *opts)
{
    for (; opts->name; opts++)
        if (opts->kind == CLI_LIST) {
            struct cli_list *l = opts->dst;
            free(l->v);
            *l = (struct cli_list){0};
        }
}

int cli_list_copy(const double *v, size_t n, struct cli_list *out, struct sl_err *e)
{
    if (!(out->v = malloc((n ? n : 1) * sizeof *out->v)))
        return sl_err_set(e, "out of memory");
    memcpy(out->v, v, n * sizeof *v);
    out->n = n;
    return 0;
}

struct sl_store *cli_open_store(const struct cli *c, const char *cmd, enum sl_store_mode mode)
{
    struct sl_err e;
    struct sl_store *st = sl_store_open(c->db_path, mode, &e);
    if (!st)
        cli_fail(cmd, &e);
    return st;
}

int cli_threads_default(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)(n > 64 ? 64 : n) : 1;
}

int cli_is_tty(FILE *f)
{
    return isatty(fileno(f));
}
