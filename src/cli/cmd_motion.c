/* cmd_motion.c — `shakelab motion generate|import|list|export`. */
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "lab/motions.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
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
    "time,acceleration; values in g unless --unit m/s2. All files or none.\n"
    "export: each motion as DIR/NNN_NAME.txt, two columns time_s,acc_g.\n";

static int generate(const struct cli *c, int argc, char **argv)
{
    enum {
        O_NAME = 256,
        O_COUNT,
        O_SEED,
        O_SITE,
        O_SS,
        O_S1,
        O_DUR,
        O_DT,
        O_ENV,
        O_TRISE,
        O_TLVL,
        O_A0,
        O_ALFA0,
        O_BETA0,
        O_IPOW,
        O_TS,
        O_TL,
        O_PERIODS,
        O_CYCLES,
        O_DAMP,
        O_P,
        O_AGMX,
        O_FLOOR,
        O_PADJ,
        O_THREADS
    };
    static const struct option opts[] = {
        {"name", 1, 0, O_NAME},       {"count", 1, 0, O_COUNT},     {"seed", 1, 0, O_SEED},
        {"site", 1, 0, O_SITE},       {"ss", 1, 0, O_SS},           {"s1", 1, 0, O_S1},
        {"duration", 1, 0, O_DUR},    {"dt", 1, 0, O_DT},           {"envelope", 1, 0, O_ENV},
        {"trise", 1, 0, O_TRISE},     {"tlvl", 1, 0, O_TLVL},       {"a0", 1, 0, O_A0},
        {"alfa0", 1, 0, O_ALFA0},     {"beta0", 1, 0, O_BETA0},     {"ipow", 1, 0, O_IPOW},
        {"ts", 1, 0, O_TS},           {"tl", 1, 0, O_TL},           {"periods", 1, 0, O_PERIODS},
        {"cycles", 1, 0, O_CYCLES},   {"damping", 1, 0, O_DAMP},    {"p", 1, 0, O_P},
        {"agmx", 1, 0, O_AGMX},       {"psd-floor", 1, 0, O_FLOOR}, {"peak-adjust", 1, 0, O_PADJ},
        {"threads", 1, 0, O_THREADS}, {"help", 0, 0, 'h'},          {0, 0, 0, 0},
    };
    struct sl_simqke_opts so;
    sl_simqke_defaults(&so);
    const char *name = NULL;
    long count = 90, periods = so.nkk, cycles = so.ncycle, ipow = so.ipow;
    long threads = cli_threads_default();
    double ss = 3.0, s1 = 1.0, agmx_g = so.agmx_ms2 / SL_G;
    unsigned long long seed = 0;
    int have_seed = 0;
    char site = 'D';
    struct sl_err e;
    int o;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        char *end;
        switch (o) {
        case O_NAME:
            name = optarg;
            break;
        case O_COUNT:
            bad = cli_int(optarg, "--count", 1, 1000000, &count, &e);
            break;
        case O_SEED:
            errno = 0;
            seed = strtoull(optarg, &end, 10);
            if (!*optarg || *end || errno || seed > INT64_MAX || optarg[0] == '-')
                bad = sl_err_set(&e, "--seed: '%s' is not a seed (0 .. 2^63-1)", optarg);
            have_seed = 1;
            break;
        case O_SITE:
            if (strlen(optarg) != 1)
                bad = sl_err_set(&e, "--site: one letter A-E (got '%s')", optarg);
            site = optarg[0];
            break;
        case O_SS:
            bad = cli_double(optarg, "--ss", &ss, &e);
            break;
        case O_S1:
            bad = cli_double(optarg, "--s1", &s1, &e);
            break;
        case O_DUR:
            bad = cli_double(optarg, "--duration", &so.duration_s, &e);
            break;
        case O_DT:
            bad = cli_double(optarg, "--dt", &so.dt_s, &e);
            break;
        case O_ENV:
            so.envelope = sl_simqke_envelope_of(optarg);
            if (!so.envelope)
                bad = sl_err_set(&e,
                                 "--envelope: stationary, trapezoid, exponential or "
                                 "compound (got '%s')",
                                 optarg);
            break;
        case O_TRISE:
            bad = cli_double(optarg, "--trise", &so.trise_s, &e);
            break;
        case O_TLVL:
            bad = cli_double(optarg, "--tlvl", &so.tlvl_s, &e);
            break;
        case O_A0:
            bad = cli_double(optarg, "--a0", &so.a0, &e);
            break;
        case O_ALFA0:
            bad = cli_double(optarg, "--alfa0", &so.alfa0, &e);
            break;
        case O_BETA0:
            bad = cli_double(optarg, "--beta0", &so.beta0, &e);
            break;
        case O_IPOW:
            bad = cli_int(optarg, "--ipow", 1, 10, &ipow, &e);
            break;
        case O_TS:
            bad = cli_double(optarg, "--ts", &so.ts_s, &e);
            break;
        case O_TL:
            bad = cli_double(optarg, "--tl", &so.tl_s, &e);
            break;
        case O_PERIODS:
            bad = cli_int(optarg, "--periods", 2, 1000, &periods, &e);
            break;
        case O_CYCLES:
            bad = cli_int(optarg, "--cycles", 1, 100, &cycles, &e);
            break;
        case O_DAMP:
            bad = cli_double(optarg, "--damping", &so.damping, &e);
            break;
        case O_P:
            bad = cli_double(optarg, "--p", &so.p, &e);
            break;
        case O_AGMX:
            bad = cli_double(optarg, "--agmx", &agmx_g, &e);
            break;
        case O_FLOOR:
            bad = cli_double(optarg, "--psd-floor", &so.psd_floor, &e);
            break;
        case O_PADJ:
            if (strcmp(optarg, "each") && strcmp(optarg, "last"))
                bad = sl_err_set(&e, "--peak-adjust: each or last (got '%s')", optarg);
            so.peak_adjust_each_cycle = !strcmp(optarg, "each");
            break;
        case O_THREADS:
            bad = cli_int(optarg, "--threads", 1, 64, &threads, &e);
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("motion generate", "bad option");
        }
        if (bad)
            return cli_usage("motion generate", "%s", e.msg);
    }
    if (optind != argc)
        return cli_usage("motion generate", "unexpected argument '%s'", argv[optind]);
    if (!name || !*name)
        return cli_usage("motion generate", "--name is required");
    so.nkk = (int)periods;
    so.ncycle = (int)cycles;
    so.ipow = (int)ipow;
    so.agmx_ms2 = agmx_g * SL_G;
    struct sl_nehrp d;
    if (sl_nehrp_init(&d, site, ss, s1, &e) < 0 || sl_simqke_check(&so, &e) < 0)
        return cli_usage("motion generate", "%s", e.msg);
    if (!have_seed)
        seed = ((unsigned long long)time(NULL) * 2654435761ull ^ (unsigned long long)getpid()) &
               INT64_MAX;
    struct sl_store *st = cli_open_store(c, "motion generate");
    if (!st)
        return CLI_FAIL;
    int64_t id;
    if (sl_lab_generate(st, name, seed, (size_t)count, &so, &d, (int)threads, &id, &e) < 0) {
        sl_store_close(st);
        return cli_fail("motion generate", &e);
    }
    printf("motion set '%s' (id %lld): %ld SIMQKE motions, seed %llu, NEHRP 1997 class %c "
           "(SDS %.3g g, SD1 %.3g g)\n",
           name, (long long)id, count, seed, d.site, d.sds, d.sd1);
    sl_store_close(st);
    return CLI_OK;
}

static int import(const struct cli *c, int argc, char **argv)
{
    static const struct option opts[] = {
        {"name", 1, 0, 'n'}, {"dt", 1, 0, 't'}, {"unit", 1, 0, 'u'},
        {"help", 0, 0, 'h'}, {0, 0, 0, 0},
    };
    const char *name = NULL, *unit = "g";
    double dt = -1;
    struct sl_err e;
    int o;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (o) {
        case 'n':
            name = optarg;
            break;
        case 't':
            if (cli_double(optarg, "--dt", &dt, &e) < 0)
                return cli_usage("motion import", "%s", e.msg);
            if (!(dt > 0))
                return cli_usage("motion import", "--dt must be > 0 (got %g)", dt);
            break;
        case 'u':
            if (strcmp(optarg, "g") && strcmp(optarg, "m/s2"))
                return cli_usage("motion import", "--unit: g or m/s2 (got '%s')", optarg);
            unit = optarg;
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("motion import", "bad option");
        }
    }
    if (!name || !*name)
        return cli_usage("motion import", "--name is required");
    if (optind >= argc)
        return cli_usage("motion import", "give one or more record files");
    size_t nf = (size_t)(argc - optind);
    const char *const *files = (const char *const *)argv + optind;
    struct sl_record *r;
    /* read every file before touching the store: all or nothing */
    if (sl_lab_import_read(files, nf, dt, unit, &r, &e) < 0)
        return cli_fail("motion import", &e);
    int rc = CLI_FAIL;
    struct sl_store *st = cli_open_store(c, "motion import");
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
    struct sl_store *st = cli_open_store(c, "motion list");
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
        printf(csv ? "%lld,%s,%s,%d,%g,%g,%s,%s\n" : "%-6lld %-24s %-7s %7d %8g %10g %20s  %s\n",
               (long long)q->set_id, q->name, q->kind, q->motions, q->dt_s, q->duration_s, seed,
               q->created_at);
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
    const char *set = argv[1], *dir = argv[2];
    struct sl_err e;
    struct sl_store *st = cli_open_store(c, "motion export");
    if (!st)
        return CLI_FAIL;
    int64_t id;
    int f = sl_store_set_find(st, set, &id, NULL, &e);
    if (f != 1) {
        sl_store_close(st);
        if (f == 0)
            return cli_error("motion export", "%s: no motion set named '%s'", c->db_path, set);
        return cli_fail("motion export", &e);
    }
    struct sl_motion_list ml;
    int rc = sl_store_motions_load(st, id, &ml, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("motion export", &e);
    if (mkdir(dir, 0777) < 0 && errno != EEXIST) {
        sl_motion_list_free(&ml);
        return cli_error("motion export", "%s: cannot create: %s", dir, strerror(errno));
    }
    for (size_t i = 0; i < ml.count; i++) {
        const struct sl_motion *m = &ml.m[i];
        char path[4096];
        snprintf(path, sizeof path, "%s/%03d_%s%s", dir, m->idx, m->name,
                 strchr(m->name, '.') ? "" : ".txt");
        FILE *fp = fopen(path, "w");
        if (!fp) {
            sl_motion_list_free(&ml);
            return cli_error("motion export", "%s: cannot write: %s", path, strerror(errno));
        }
        fprintf(fp, "# shakelab motion set %s, motion %d (%s), dt %.17g s\n# time_s,acc_g\n", set,
                m->idx, m->source, m->dt_s);
        for (size_t k = 0; k < m->n; k++)
            fprintf(fp, "%.10g,%.17g\n", k * m->dt_s, m->acc_ms2[k] / SL_G);
        if (fclose(fp) != 0) {
            sl_motion_list_free(&ml);
            return cli_error("motion export", "%s: write failed", path);
        }
    }
    printf("%zu motions of '%s' written to %s\n", ml.count, set, dir);
    sl_motion_list_free(&ml);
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
