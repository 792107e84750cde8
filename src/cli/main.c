/* main.c — shakelab's entry point: global options, then one command, git-style. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: shakelab [--db FILE] COMMAND [ARGS]\n"
    "\n"
    "Shaking-table tests of unanchored equipment, and the Coulomb sliding model\n"
    "they are compared with (Chong & Soong, Sliding Fragility of Unrestrained\n"
    "Equipment in Critical Facilities).\n"
    "\n"
    "commands:\n"
    "  motion    generate (SIMQKE), import, list and export input motions\n"
    "  slide     solve one record with the exact sliding solver\n"
    "  predict   Monte-Carlo campaign: every motion x HPGA x k x mu_d, into the store\n"
    "  record    a shaking-table run from a driver (comedi, replay, sim)\n"
    "  runs      the run log and reductions; runs set RUN --marker-left-in X ...\n"
    "  recover   finalise a run whose recorder died\n"
    "  reduce    reduce runs again (record reduces each run as it ends)\n"
    "  friction  pulling and tilting tests: mu_s, and mu_d for predict\n"
    "  campaigns the stored campaigns; campaigns show C prints one's cells\n"
    "  compare   experiment beside model per HPGA/k cell, and fragility fits\n"
    "  report    one HTML page: tables, fragility curves, runs, spectra\n"
    "  demo      the report's analytical campaign into a store, with its tables\n"
    "\n"
    "options:\n"
    "  --db FILE     the store (default $SHAKELAB_DB, else ./shakelab.db)\n"
    "  --help        this text; 'shakelab COMMAND --help' for a command\n"
    "  --version     the version\n";

/* The one mutable global: what the signal handler may touch. */
static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

int main(int argc, char **argv)
{
    struct cli c = {.db_path = getenv("SHAKELAB_DB"), .stop = &stop_requested};
    /* SIGINT and SIGTERM end a recording cleanly; no SA_RESTART, so a
     * blocking read returns */
    struct sigaction sa = {.sa_handler = on_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    /* a file-size limit (or a full disk) must fail the write, not kill us */
    signal(SIGXFSZ, SIG_IGN);
    if (!c.db_path || !*c.db_path)
        c.db_path = "shakelab.db";
    int i = 1;
    for (; i < argc && argv[i][0] == '-'; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage, stdout);
            return CLI_OK;
        } else if (!strcmp(a, "--version")) {
            printf("shakelab %s\n", SL_VERSION);
            return CLI_OK;
        } else if (!strcmp(a, "--db")) {
            if (++i >= argc) {
                fprintf(stderr, "shakelab: --db needs a file\n");
                return CLI_USAGE;
            }
            c.db_path = argv[i];
        } else if (!strncmp(a, "--db=", 5)) {
            c.db_path = a + 5;
        } else {
            fprintf(stderr, "shakelab: unknown option '%s' (see 'shakelab --help')\n", a);
            return CLI_USAGE;
        }
    }
    if (i >= argc) {
        fputs(usage, stderr);
        return CLI_USAGE;
    }
    static const struct {
        const char *name;
        int (*fn)(const struct cli *, int, char **);
    } cmds[] = {
        {"motion", cmd_motion},   {"slide", cmd_slide},   {"predict", cmd_predict},
        {"demo", cmd_demo},       {"record", cmd_record}, {"runs", cmd_runs},
        {"recover", cmd_recover}, {"reduce", cmd_reduce}, {"friction", cmd_friction},
        {"compare", cmd_compare}, {"report", cmd_report}, {"campaigns", cmd_campaigns},
    };
    for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; k++)
        if (!strcmp(argv[i], cmds[k].name))
            return cmds[k].fn(&c, argc - i, argv + i); /* it parses its own options */
    fprintf(stderr, "shakelab: unknown command '%s' (see 'shakelab --help')\n", argv[i]);
    return CLI_USAGE;
}
