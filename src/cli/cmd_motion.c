/* cmd_motion.c — `shakelab motion generate|import|list|export`. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "report/text.h"
#include "lab/motions.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "model/paper.h"
#include "model/units.h"
#include "store/motions.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab motion generate --name SET [--count 90] [--seed S] [options]\n"
    "       shakelab motion import --name SET FILE... [--dt S] [--unit g|m/s2]\n"
    "       shakelab motion list [--csv]\n"
    "       shakelab motion export SET DIR\n"
    "\n"
    "generate: SIMQKE motions (appendix B) matched to the NEHRP 1997 design\n"
    "spectrum, each divided by its own peak (1 g). The defaults reproduce the\n"
    "report. Target: --site D --ss 3 --s1 1 (SDS 2.0 g, SD1 1.0 g).\n"
    "SIMQKE: --duration 10 --dt 0.01 --envelope stationary|trapezoid|exponential|\n"
    "compound --trise 2 --tlvl 8 --a0 1 --alfa0 0.5 --beta0 1 --ipow 2 --ts 0.04\n"
    "--tl 2.5 --periods 60 --cycles 6 --damping 0.05 --p 0.368 --agmx 1 (g)\n"
    "--psd-floor 5e-6 (m^2/s^3) --peak-adjust each|last; --threads N.\n"
    "The seed (default: from the clock) is stored and printed.\n"
    "\n"
    "import: PEER AT2 files, one value per line (needs --dt), or two columns\n"
    "time,acceleration; values in g unless --unit m/s2 (an AT2 file's in the units\n"
    "its header states: g, gal, cm/s/s, m/s/s, in/s/s). All files or none.\n"
    "export: each motion as DIR/NNN_NAME.txt, two columns time_s,acc_g, under '#'\n"
    "lines with its name and source, which import keeps.\n";

/* the seed: 0 .. 2^63-1, as SQLite keeps it */
struct seed_arg {
    uint64_t seed;
    int given;
};

static int seed_of(const char *arg, void *dst, struct sl_err *e)
{
    struct seed_arg *s = dst;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(arg, &end, 10);
    s->given = 1;
    if (!*arg || *end || errno || v > INT64_MAX || arg[0] == '-')
        return sl_err_set(e, "--seed: '%s' is not a seed (0 .. 2^63-1)", arg);
    s->seed = v;
    return 0;
}

static int site_of(const char *arg, void *dst, struct sl_err *e)
{
    if (strlen(arg) != 1)
        return sl_err_set(e, "--site: one letter A-E (got '%s')", arg);
    *(char *)dst = arg[0];
    return 0;
}

static int envelope_of(const char *arg, void *dst, struct sl_err *e)
{
    if (!(*(int *)dst = sl_simqke_envelope_of(arg)))
        return sl_err_set(
            e, "--envelope: stationary, trapezoid, exponential or compound (got '%s')", arg);
    return 0;
}

static int peak_adjust_of(const char *arg, void *dst, struct sl_err *e)
{
    if (strcmp(arg, "each") && strcmp(arg, "last"))
        return sl_err_set(e, "--peak-adjust: each or last (got '%s')", arg);
    *(int *)dst = !strcmp(arg, "each");
    return 0;
}

static int generate(const struct cli *c, int argc, char **argv)
{
    struct sl_simqke_opts so;
    sl_simqke_defaults(&so);
    const char *name = NULL;
    long count = SL_PAPER_MOTIONS, periods = so.nkk, cycles = so.ncycle, ipow = so.ipow;
    long threads = cli_threads_default();
    double ss = SL_PAPER_SS_G, s1 = SL_PAPER_S1_G, agmx_g = so.agmx_ms2 / SL_G;
    struct seed_arg seed = {0, 0};
    char site = SL_PAPER_SITE;
    const struct cli_opt opts[] = {
        CLI_OPT("name", CLI_STRING, &name),
        CLI_OPT_INT("count", &count, 1, 1000000),
        CLI_OPT_CALL("seed", &seed, seed_of),
        CLI_OPT_CALL("site", &site, site_of),
        CLI_OPT("ss", CLI_DOUBLE, &ss),
        CLI_OPT("s1", CLI_DOUBLE, &s1),
        CLI_OPT("duration", CLI_DOUBLE, &so.duration_s),
        CLI_OPT("dt", CLI_DOUBLE, &so.dt_s),
        CLI_OPT_CALL("envelope", &so.envelope, envelope_of),
        CLI_OPT("trise", CLI_DOUBLE, &so.trise_s),
        CLI_OPT("tlvl", CLI_DOUBLE, &so.tlvl_s),
        CLI_OPT("a0", CLI_DOUBLE, &so.a0),
        CLI_OPT("alfa0", CLI_DOUBLE, &so.alfa0),
        CLI_OPT("beta0", CLI_DOUBLE, &so.beta0),
        CLI_OPT_INT("ipow", &ipow, 1, 10),
        CLI_OPT("ts", CLI_DOUBLE, &so.ts_s),
        CLI_OPT("tl", CLI_DOUBLE, &so.tl_s),
        CLI_OPT_INT("periods", &periods, 2, 1000),
        CLI_OPT_INT("cycles", &cycles, 1, 100),
        CLI_OPT("damping", CLI_DOUBLE, &so.damping),
        CLI_OPT("p", CLI_DOUBLE, &so.p),
        CLI_OPT("agmx", CLI_DOUBLE, &agmx_g),
        CLI_OPT("psd-floor", CLI_DOUBLE, &so.psd_floor),
        CLI_OPT_CALL("peak-adjust", &so.peak_adjust_each_cycle, peak_adjust_of),
        CLI_OPT_INT("threads", &threads, 1, 64),
        {0},
    };
    int next, rc = cli_parse("motion generate", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next != argc)
        return cli_usage("motion generate", "unexpected argument '%s'", argv[next]);
    struct sl_err e;
    if (!name || !*name)
        return cli_usage("motion generate", "--name is required");
    so.nkk = (int)periods;
    so.ncycle = (int)cycles;
    so.ipow = (int)ipow;
    so.agmx_ms2 = agmx_g * SL_G;
    struct sl_nehrp d;
    if (sl_nehrp_init(&d, site, ss, s1, &e) < 0 || sl_simqke_check(&so, &e) < 0)
        return cli_usage("motion generate", "%s", e.msg);
    if (!seed.given)
        seed.seed = ((uint64_t)time(NULL) * 2654435761ull ^ (uint64_t)getpid()) & INT64_MAX;
    struct sl_store *st = cli_open_store(c, "motion generate", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    int64_t id;
    if (sl_lab_generate(st, name, seed.seed, (size_t)count, &so, &d, (int)threads, &id, &e) < 0) {
        sl_store_close(st);
        return cli_fail("motion generate", &e);
    }
    printf("motion set '%s' (id %lld): %ld SIMQKE motions, seed %llu, NEHRP 1997 class %c "
           "(SDS %.3g g, SD1 %.3g g)\n",
           name, (long long)id, count, (unsigned long long)seed.seed, d.site, d.sds, d.sd1);
    sl_store_close(st);
    return CLI_OK;
}

static int import(const struct cli *c, int argc, char **argv)
{
    const char *name = NULL, *unit = NULL;
    double dt = NAN;
    const struct cli_opt opts[] = {
        CLI_OPT("name", CLI_STRING, &name),
        CLI_OPT("dt", CLI_DOUBLE, &dt),
        CLI_OPT("unit", CLI_STRING, &unit),
        {0},
    };
    int optind, rc = cli_parse("motion import", help, opts, argc, argv, 1, &optind);
    if (rc != CLI_GO_ON)
        return rc;
    if (!isnan(dt) && !(dt > 0))
        return cli_usage("motion import", "--dt must be > 0 (got %g)", dt);
    if (unit && strcmp(unit, "g") && strcmp(unit, "m/s2"))
        return cli_usage("motion import", "--unit: g or m/s2 (got '%s')", unit);
    struct sl_err e;
    if (!name || !*name)
        return cli_usage("motion import", "--name is required");
    if (optind >= argc)
        return cli_usage("motion import", "give one or more record files");
    size_t nf = (size_t)(argc - optind);
    const char *const *files = (const char *const *)argv + optind;
    struct sl_record *r;
    /* read every file before touching the store: all or nothing */
    if (sl_lab_import_read(files, nf, isnan(dt) ? -1 : dt, unit, &r, &e) < 0)
        return cli_fail("motion import", &e);
    rc = CLI_FAIL;
    struct sl_store *st = cli_open_store(c, "motion import", SL_STORE_WRITE);
    if (!st)
        goto out;
    int64_t id;
    if (sl_lab_import(st, name, unit, files, r, nf, &id, &e) < 0) {
        cli_fail("motion import", &e);
    } else {
        for (size_t i = 0; i < nf; i++)
            printf("%s: %s, %zu samples at dt %g s\n", files[i], r[i].format, r[i].n, r[i].dt_s);
        printf("motion set '%s' (id %lld): %zu imported motion%s\n", name, (long long)id, nf,
               nf > 1 ? "s" : "");
        rc = CLI_OK;
    }
    sl_store_close(st);
out:
    sl_lab_records_free(r, nf);
    return rc;
}

static int list(const struct cli *c, int argc, char **argv)
{
    int csv = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--csv"))
            csv = 1;
        else if (!strcmp(argv[i], "--help")) {
            fputs(help, stdout);
            return CLI_OK;
        } else
            return cli_usage("motion list", "unexpected argument '%s'", argv[i]);
    }
    struct sl_store *st = cli_open_store(c, "motion list", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_set_summary *sets;
    size_t n;
    int rc = sl_store_sets_list(st, &sets, &n, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("motion list", &e);
    if (csv)
        printf("set_id,name,kind,motions,dt_s,duration_s,seed,created_at\n");
    else
        printf("%-6s %-24s %-7s %7s %8s %10s %20s  %s\n", "set", "name", "kind", "motions", "dt_s",
               "duration_s", "seed", "created");
    for (size_t i = 0; i < n; i++) {
        const struct sl_set_summary *q = &sets[i];
        char seed[32] = "";
        if (q->seed >= 0)
            snprintf(seed, sizeof seed, "%lld", (long long)q->seed);
        if (csv) {
            printf("%lld,", (long long)q->set_id);
            sl_csv_text(stdout, q->name);
            printf(",%s,%d,%g,%g,%s,%s\n", q->kind, q->motions, q->dt_s, q->duration_s, seed,
                   q->created_at);
        } else {
            char name[256];
            printf("%-6lld %-24s %-7s %7d %8g %10g %20s  %s\n", (long long)q->set_id,
                   sl_text_shown(q->name, name, sizeof name), q->kind, q->motions, q->dt_s,
                   q->duration_s, seed, q->created_at);
        }
    }
    sl_set_summaries_free(sets, n);
    return CLI_OK;
}

static int export(const struct cli *c, int argc, char **argv)
{
    if (argc == 2 && !strcmp(argv[1], "--help")) {
        fputs(help, stdout);
        return CLI_OK;
    }
    if (argc != 3)
        return cli_usage("motion export", "give SET and DIR");
    struct sl_store *st = cli_open_store(c, "motion export", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    size_t n = 0;
    int rc = sl_lab_export(st, argv[1], argv[2], &n, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("motion export", &e);
    printf("%zu motions of '%s' written to %s\n", n, argv[1], argv[2]);
    return CLI_OK;
}

int cmd_motion(const struct cli *c, int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        fputs(help, argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_USAGE : CLI_OK;
    }
    const char *sub = argv[1];
    if (!strcmp(sub, "generate"))
        return generate(c, argc - 1, argv + 1);
    if (!strcmp(sub, "import"))
        return import(c, argc - 1, argv + 1);
    if (!strcmp(sub, "list"))
        return list(c, argc - 1, argv + 1);
    if (!strcmp(sub, "export"))
        return export(c, argc - 1, argv + 1);
    return cli_usage("motion", "unknown subcommand '%s'", sub);
}
