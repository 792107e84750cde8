/* cmd_reduce.c — `shakelab reduce RUN...|--all`: runs to their numbers.
 * Each run's file is streamed through the reducer that record runs live. */
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "lab/runs.h"
#include "model/err.h"
#include "reduce/reduce.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab reduce RUN... | --all [--lowpass HZ] [--lowpass-order N]\n"
    "                       [--pre-event S] [--spike-fraction F]\n"
    "\n"
    "Reduces runs again from their files (record reduces each run as it streams\n"
    "in, to the same numbers): HPGA, VPGA and k from the table accelerometers,\n"
    "the LVDT's peak (zeroed on the pre-event window, never high-passed), the\n"
    "block's acceleration at that instant, the residual, the time sliding, mu_d\n"
    "identified from the block accelerometer while sliding, and quality flags.\n"
    "Accelerometer offsets come from the pre-event window; --lowpass adds a\n"
    "zero-phase Butterworth (off by default).\n"
    "The processing is stored with each result.\n";

/* a run that could not be reduced: said, and the others go on */
static void failed(void *user, int64_t run_id, const char *msg)
{
    *(int *)user = 1;
    fprintf(stderr, "shakelab: reduce: run %lld: %s\n", (long long)run_id, msg);
}

int cmd_reduce(const struct cli *c, int argc, char **argv)
{
    enum { O_ALL = 256, O_LP, O_LPO, O_PRE, O_SPIKE };
    static const struct option opts[] = {
        {"all", 0, 0, O_ALL},
        {"lowpass", 1, 0, O_LP},
        {"lowpass-order", 1, 0, O_LPO},
        {"pre-event", 1, 0, O_PRE},
        {"spike-fraction", 1, 0, O_SPIKE},
        {"help", 0, 0, 'h'},
        {0, 0, 0, 0},
    };
    struct sl_reduce_opts ro;
    sl_reduce_defaults(&ro);
    int all = 0, o;
    long order = ro.lowpass_order;
    struct sl_err e;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case O_ALL:
            all = 1;
            break;
        case O_LP:
            bad = cli_double(optarg, "--lowpass", &ro.lowpass_hz, &e);
            break;
        case O_LPO:
            bad = cli_int(optarg, "--lowpass-order", 2, 8, &order, &e);
            break;
        case O_PRE:
            bad = cli_double(optarg, "--pre-event", &ro.pre_event_s, &e);
            break;
        case O_SPIKE:
            bad = cli_double(optarg, "--spike-fraction", &ro.spike_fraction, &e);
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("reduce", "bad option");
        }
        if (bad)
            return cli_usage("reduce", "%s", e.msg);
    }
    ro.lowpass_order = (int)order;
    if (ro.lowpass_hz < 0 || ro.pre_event_s < 0 || !(ro.spike_fraction > 0) || order % 2)
        return cli_usage("reduce", "bad processing option (lowpass >= 0, an even order, "
                                   "pre-event >= 0, spike fraction > 0)");
    if (all == (optind < argc))
        return cli_usage("reduce", "give RUN ids or --all");
    struct sl_store *st = cli_open_store(c, "reduce");
    if (!st)
        return CLI_FAIL;
    int64_t *ids = NULL;
    size_t nids = 0, done;
    if (!all) {
        ids = calloc((size_t)(argc - optind), sizeof *ids);
        for (int i = optind; ids && i < argc; i++) {
            long v;
            if (cli_int(argv[i], "RUN", 1, 1L << 53, &v, &e) < 0) {
                free(ids);
                sl_store_close(st);
                return cli_usage("reduce", "%s", e.msg);
            }
            ids[nids++] = v;
        }
        if (!ids) {
            sl_store_close(st);
            return cli_error("reduce", "out of memory");
        }
    }
    int any_failed = 0, rc = CLI_OK;
    if (sl_lab_reduce_runs(st, ids, nids, &ro, failed, &any_failed, &done, &e) < 0)
        rc = cli_fail("reduce", &e);
    else
        printf("%zu run%s reduced\n", done, done == 1 ? "" : "s");
    free(ids);
    sl_store_close(st);
    return rc != CLI_OK || any_failed ? CLI_FAIL : CLI_OK;
}
