/* cmd_reduce.c — `shakelab reduce RUN...|--all`: runs to their numbers.
 * Each run's file is streamed through the reducer that record runs live. */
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
    "                       [--pre-event S] [--spike-fraction F] [--threads N]\n"
    "\n"
    "Reduces runs again from their files (record reduces each run as it streams\n"
    "in, to the same numbers): HPGA, VPGA and k from the table accelerometers,\n"
    "the LVDT's peak (zeroed on the pre-event window, never high-passed), the\n"
    "block's acceleration at that instant, the residual, the time sliding, mu_d\n"
    "identified from the block accelerometer while sliding, and quality flags.\n"
    "Accelerometer offsets come from the pre-event window; --lowpass adds a\n"
    "zero-phase Butterworth (off by default).\n"
    "The processing is stored with each result. The files are read and reduced\n"
    "on --threads threads (default: one per processor); the results are the same\n"
    "on any number.\n";

/* a run that could not be reduced: said, and the others go on */
static void failed(void *user, int64_t run_id, const char *msg)
{
    (void)user;
    fprintf(stderr, "shakelab: reduce: run %lld: %s\n", (long long)run_id, msg);
}

int cmd_reduce(const struct cli *c, int argc, char **argv)
{
    struct sl_reduce_opts ro;
    sl_reduce_defaults(&ro);
    int all = 0;
    long order = ro.lowpass_order, threads = cli_threads_default();
    const struct cli_opt opts[] = {
        CLI_OPT("all", CLI_FLAG, &all),
        CLI_OPT("lowpass", CLI_DOUBLE, &ro.lowpass_hz),
        CLI_OPT_INT("lowpass-order", &order, 2, 8),
        CLI_OPT("pre-event", CLI_DOUBLE, &ro.pre_event_s),
        CLI_OPT("spike-fraction", CLI_DOUBLE, &ro.spike_fraction),
        CLI_OPT_INT("threads", &threads, 1, 64),
        {0},
    };
    int optind, rc = cli_parse("reduce", help, opts, argc, argv, 1, &optind);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_err e;
    ro.lowpass_order = (int)order;
    if (ro.lowpass_hz < 0 || ro.pre_event_s < 0 || !(ro.spike_fraction > 0) || order % 2)
        return cli_usage("reduce", "bad processing option (lowpass >= 0, an even order, "
                                   "pre-event >= 0, spike fraction > 0)");
    if (all == (optind < argc))
        return cli_usage("reduce", "give RUN ids or --all");
    struct sl_store *st = cli_open_store(c, "reduce", SL_STORE_WRITE);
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
    rc = CLI_OK;
    if (sl_lab_reduce_runs(st, ids, nids, &ro, (int)threads, failed, NULL, &done, &e) < 0)
        rc = cli_fail("reduce", &e);
    else
        printf("%zu run%s reduced\n", done, done == 1 ? "" : "s");
    free(ids);
    sl_store_close(st);
    return rc;
}
