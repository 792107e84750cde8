/* cmd_demo.c — `shakelab demo`: the whole pipeline from nothing (lab/demo.h). */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "lab/demo.h"
#include "model/err.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab demo [--seed S] [--threads N] [--out-dir DIR] [--records DIR]\n"
    "\n"
    "The whole pipeline from nothing, into the store (--db, default ./shakelab.db):\n"
    " 1. the report's 90 SIMQKE motions (set 'demo-nehrp97-seed-S', reused if there)\n"
    "    and its analytical campaign: HPGA 0.3-1.0 g x k = 0, 1/4, 1/3, 1/2 x\n"
    "    mu_d = 0.1, 0.2, 0.21, 0.3, 0.4 (Tables 2.4-2.11, 3.3, 3.5), printed;\n"
    " 2. the report's friction tests (pull 0.143, tilt 0.455 -> mu_d 0.209);\n"
    " 3. the report's experimental design (Table 3.1: five records, HPGA 0.3-0.7,\n"
    "    four k, 10/10/13/13/11 runs per HPGA) through the simulated rig (true\n"
    "    mu_s 0.3, mu_d 0.21, 0.002 g noise, 16-bit ADC), each run reduced; the\n"
    "    records are El Centro, Taft, Pacoima, Kobe and Northridge from --records\n"
    "    (default ../shared/records) when there, else five generated motions;\n"
    " 4. a campaign at mu_d from the friction tests, and the comparison.\n"
    "Run files and the report (report.html) go to --out-dir (default\n"
    "shakelab-demo/). The demo writes only into a store of its own: a new one, or\n"
    "one an earlier demo made; a store with a lab's runs or campaigns is refused.\n";

int cmd_demo(const struct cli *c, int argc, char **argv)
{
    const char *out = "shakelab-demo", *recdir = NULL;
    long seed = 1997, threads = cli_threads_default();
    const struct cli_opt opts[] = {
        CLI_OPT_INT("seed", &seed, 0, 2147483647L),
        CLI_OPT_INT("threads", &threads, 1, 64),
        CLI_OPT("out-dir", CLI_STRING, &out),
        CLI_OPT("out", CLI_STRING, &out), /* --out-dir's old name */
        CLI_OPT("records", CLI_STRING, &recdir),
        {0},
    };
    int next, rc = cli_parse("demo", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next != argc)
        return cli_usage("demo", "unexpected argument '%s'", argv[next]);
    struct sl_err e;
    /* SLAMMER's records in ../shared (or $SHAKELAB_SHARED), unless given */
    const char *shared = getenv("SHAKELAB_SHARED");
    char *dflt = NULL;
    if (!recdir) {
        size_t len = strlen(shared ? shared : "../shared") + 16;
        if (!(dflt = malloc(len)))
            return cli_error("demo", "out of memory");
        snprintf(dflt, len, "%s/records", shared ? shared : "../shared");
    }
    struct sl_store *st = cli_open_store(c, "demo", SL_STORE_WRITE);
    if (!st) {
        free(dflt);
        return CLI_FAIL;
    }
    struct sl_lab_demo d = {.seed = (uint64_t)seed,
                            .threads = (int)threads,
                            .out_dir = out,
                            .records_dir = recdir ? recdir : dflt,
                            .out = stdout,
                            .progress = cli_is_tty(stderr),
                            .stop = c->stop};
    rc = sl_lab_demo(st, &d, &e) < 0 ? cli_fail("demo", &e) : CLI_OK;
    sl_store_close(st);
    free(dflt);
    return rc;
}
