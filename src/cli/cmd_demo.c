/* cmd_demo.c — `shakelab demo`: the report's analytical campaign from
 * nothing: 90 SIMQKE motions on the NEHRP 1997 target (class D, Ss 3, S1 1),
 * HPGA 0.3-1.0 g, k = 0, 1/4, 1/3, 1/2, mu_d = 0.1, 0.2, 0.21, 0.3, 0.4 -
 * Tables 2.4-2.11, 3.3 and 3.5 - into the store. */
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab demo [--seed S] [--threads N]\n"
    "\n"
    "Generates the report's 90 SIMQKE motions (set 'demo-nehrp97-seed-S', kept\n"
    "and reused if already in the store), runs the report's analytical campaign\n"
    "(HPGA 0.3-1.0 g, k = 0, 1/4, 1/3, 1/2, mu_d = 0.1, 0.2, 0.21, 0.3, 0.4) into\n"
    "the store (--db, default ./shakelab.db) and prints the report's tables:\n"
    "mean peak displacement, mean acceleration at the peak, and the probability\n"
    "of sliding beyond 0.1 ... 3 in.\n";

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

int cmd_demo(const struct cli *c, int argc, char **argv)
{
    static const struct option opts[] = {
        {"seed", 1, 0, 's'}, {"threads", 1, 0, 'j'}, {"help", 0, 0, 'h'}, {0, 0, 0, 0}};
    long seed = 1997, threads = cli_threads_default();
    struct sl_err e;
    int o;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case 's':
            bad = cli_int(optarg, "--seed", 0, 2147483647L, &seed, &e);
            break;
        case 'j':
            bad = cli_int(optarg, "--threads", 1, 64, &threads, &e);
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("demo", "bad option");
        }
        if (bad)
            return cli_usage("demo", "%s", e.msg);
    }
    if (optind != argc)
        return cli_usage("demo", "unexpected argument '%s'", argv[optind]);
    struct sl_store *st = cli_open_store(c, "demo");
    if (!st)
        return CLI_FAIL;
    char set[64];
    snprintf(set, sizeof set, "demo-nehrp97-seed-%ld", seed);
    double t0 = seconds();
    int64_t set_id;
    int f = sl_store_set_find(st, set, &set_id, NULL, &e);
    if (f < 0)
        goto fail;
    if (f > 0) {
        struct sl_nehrp d;
        struct sl_simqke_opts so;
        sl_simqke_defaults(&so);
        long long id;
        if (sl_nehrp_init(&d, 'D', 3.0, 1.0, &e) < 0 ||
            motion_generate_set(st, set, (unsigned long long)seed, 90, &so, &d, (int)threads, &id,
                                &e) < 0)
            goto fail;
        printf("generated motion set '%s': 90 SIMQKE motions on the NEHRP 1997 class D "
               "spectrum (SDS 2.0 g, SD1 1.0 g), seed %ld, in %.2f s\n",
               set, seed, seconds() - t0);
    } else {
        printf("reusing motion set '%s' from %s\n", set, sl_store_path(st));
    }
    static const double hpga[] = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
    static const double k[] = {0.0, 0.25, 1.0 / 3.0, 0.5};
    static const double mu[] = {0.1, 0.2, 0.21, 0.3, 0.4};
    static const double thr[] = {0.1, 0.2, 0.5, 0.75, 1.0, 2.0, 2.5, 3.0};
    struct predict_req req = {set, NULL, {hpga, 8, k, 4, mu, 5, 0.0}, thr, 8, (int)threads, "value",
                              0,   NULL};
    double t1 = seconds();
    long long cid;
    if (predict_run(st, &req, &cid, &e) < 0)
        goto fail;
    printf("campaign %lld: 90 motions x 8 HPGA x 4 k x 5 mu_d = 14400 exact solutions, "
           "solved and stored in %.2f s\n",
           cid, seconds() - t1);
    if (predict_print(st, cid, 0, stdout, &e) < 0)
        goto fail;
    printf("\nthe store: %s (campaign %lld; query it with the sqlite3 shell, e.g.\n"
           "  sqlite3 %s \"SELECT * FROM cell_prediction WHERE campaign_id = %lld\")\n",
           sl_store_path(st), cid, sl_store_path(st), cid);
    sl_store_close(st);
    return CLI_OK;
fail:
    sl_store_close(st);
    return cli_fail("demo", &e);
}
