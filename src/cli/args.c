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
#include "model/solver.h"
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

void cli_stale_models(const char *cmd, size_t n, int left_out)
{
    if (n)
        fprintf(stderr,
                "shakelab: %s: %zu run%s model at the friction-test mu_d %s solved at another "
                "mu_d than the friction tests give now%s: 'shakelab reduce --all' solves %s "
                "again\n",
                cmd, n, n == 1 ? "'s" : "s'", n == 1 ? "was" : "were",
                left_out ? ", and left out" : "", n == 1 ? "it" : "them");
}

/* Damerau-Levenshtein distance (the optimal string alignment form: each
 * letter edited at most once), or SIZE_MAX for names longer than any a
 * command has */
enum { NAME_MAX_LEN = 63 };
static size_t edits(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > NAME_MAX_LEN || lb > NAME_MAX_LEN)
        return SIZE_MAX;
    unsigned char d[NAME_MAX_LEN + 1][NAME_MAX_LEN + 1];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = (unsigned char)i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = (unsigned char)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            unsigned v = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1u < v)
                v = d[i - 1][j] + 1u;
            if (d[i][j - 1] + 1u < v)
                v = d[i][j - 1] + 1u;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1u < v)
                v = d[i - 2][j - 2] + 1u;
            d[i][j] = (unsigned char)v;
        }
    return d[la][lb];
}

const char *cli_suggest(const char *got, const char *const *cands, size_t n)
{
    size_t len = strlen(got), best = SIZE_MAX, nbest = 0, nprefix = 0;
    const char *near = NULL, *prefix = NULL;
    for (size_t i = 0; i < n; i++) {
        size_t d = edits(got, cands[i]);
        if (d < best)
            best = d, near = cands[i], nbest = 1;
        else if (d == best)
            nbest++;
        if (len && !strncmp(got, cands[i], len))
            prefix = cands[i], nprefix++;
    }
    if (best <= 2 && best < len)
        return nbest == 1 ? near : NULL;
    return nprefix == 1 ? prefix : NULL;
}

int cli_unknown(const char *cmd, const char *what, const char *pre, const char *got,
                const char *const *cands, size_t n)
{
    const char *hint = cli_suggest(got, cands, n);
    fprintf(stderr, "shakelab: %s%sunknown %s '%s%s'", cmd ? cmd : "", cmd ? ": " : "", what, pre,
            got);
    if (hint)
        fprintf(stderr, " (did you mean '%s%s'?)\n", pre, hint);
    else
        fprintf(stderr, " (see 'shakelab%s%s --help')\n", cmd ? " " : "", cmd ? cmd : "");
    return CLI_USAGE;
}

int cli_help_asked(int argc, char **argv, int first)
{
    for (int i = first; i < argc && strcmp(argv[i], "--"); i++)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            return 1;
    return 0;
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
                       cli_k = {-SL_K_MAX, SL_K_MAX, 0, 0, ""}, cli_mu_d = {0, SL_MU_MAX, 0, 0, ""},
                       cli_mu_s = {0, SL_MU_MAX, 1, 0, ""},
                       cli_thresholds = {SL_THRESHOLD_MIN_IN, SL_THRESHOLD_MAX_IN, 0, 0, "in"};

int cli_in_range(double v, const struct cli_range *r, const char *what, struct sl_err *e)
{
    if ((r->open_lo ? v > r->lo : v >= r->lo) && (r->open_hi ? v < r->hi : v <= r->hi))
        return 0;
    return sl_err_set(e, "%s: %g is outside %c%g, %g%c%s%s", what, v, r->open_lo ? '(' : '[', r->lo,
                      r->hi, r->open_hi ? ')' : ']', *r->unit ? " " : "", r->unit);
}

/* What getopt_long stopped at ('?' or ':'), said in the contract's form:
 * lo holds the n options of the table and then --help. */
static int bad_option(const char *cmd, const struct option *lo, size_t n, int o, int argc,
                      char **argv)
{
    const char *tok = optind > 0 && optind <= argc ? argv[optind - 1] : "";
    if (o == ':') /* optopt: the option's value, 256 + its index */
        return cli_usage(cmd, "option '--%s' needs a value",
                         optopt >= 256 && optopt < 256 + (int)n ? lo[optopt - 256].name : tok);
    /* a short option (getopt leaves optind inside a cluster, so optopt says
     * which); a long one always moves optind past itself */
    if (optopt > 0 && optopt < 256 && optopt != 'h')
        return cli_usage(cmd, "unknown option '-%c'", optopt);
    if (strncmp(tok, "--", 2))
        return cli_usage(cmd, "unknown option '%s'", tok);
    size_t len = strcspn(tok + 2, "=");
    if (optopt) /* a known option given a value it does not take */
        return cli_usage(cmd, "option '--%.*s' takes no value", (int)len, tok + 2);
    /* unknown, or an abbreviation of several */
    const char **names = malloc((n + 1) * sizeof *names);
    if (!names)
        return cli_error(cmd, "out of memory");
    size_t k = 0;
    for (size_t i = 0; i <= n; i++)
        if (!strncmp(lo[i].name, tok + 2, len))
            names[k++] = lo[i].name;
    int rc;
    if (k > 1 && len) {
        fprintf(stderr, "shakelab: %s: option '--%.*s' is ambiguous:", cmd, (int)len, tok + 2);
        for (size_t i = 0; i < k; i++)
            fprintf(stderr, " --%s", names[i]);
        fputc('\n', stderr);
        rc = CLI_USAGE;
    } else {
        char *got = strndup(tok + 2, len);
        for (size_t i = 0; i <= n; i++)
            names[i] = lo[i].name;
        rc = got ? cli_unknown(cmd, "option", "--", got, names, n + 1)
                 : cli_error(cmd, "out of memory");
        free(got);
    }
    free(names);
    return rc;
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
    opterr = 0; /* every message is ours, in the shakelab: CMD: form */
    int o, rc = CLI_GO_ON;
    while (rc == CLI_GO_ON && (o = getopt_long(argc, argv, ":h", lo, NULL)) != -1) {
        if (o == 'h') {
            fputs(help, stdout);
            rc = CLI_OK;
            break;
        }
        if (o < 256 || o >= 256 + (int)n) {
            rc = bad_option(cmd, lo, n, o, argc, argv);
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
