/* main.c — shakelab's entry point: global options, the settings, then one
 * command, git-style; `shakelab help CMD [SUB]` and `--help` anywhere. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "model/err.h"

static const char usage[] =
    "usage: shakelab [--db FILE] COMMAND [ARGS]\n"
    "       shakelab help [COMMAND [SUBCOMMAND]]\n"
    "\n"
    "Shaking-table tests of unanchored equipment, and the Coulomb sliding model\n"
    "they are compared with (Chong & Soong, Sliding Fragility of Unrestrained\n"
    "Equipment in Critical Facilities).\n"
    "\n"
    "commands:\n"
    "  motion    generate (SIMQKE), import, list and export input motions\n"
    "  slide     solve one record with the exact sliding solver\n"
    "  spectrum  response spectra of a record, a motion, a set or a run\n"
    "  predict   Monte-Carlo campaign: every motion x HPGA x k x mu_d, stored\n"
    "  record    a shaking-table run from a driver (comedi, replay, sim)\n"
    "  runs      the run log; runs show, set, exclude, include, delete RUN\n"
    "  recover   finalise a run whose recorder died\n"
    "  reduce    reduce runs again (record reduces each run as it ends)\n"
    "  friction  pulling and tilting tests: mu_s, and mu_d for predict\n"
    "  campaigns the stored campaigns; campaigns show C prints one's cells\n"
    "  plan      run plans: create, import, export, list; status, next, check\n"
    "  drive     drive files for a plan's runs, checked against the table\n"
    "  compare   experiment beside model per HPGA/k cell, and fragility fits\n"
    "  report    one HTML page: tables, fragility curves, runs, spectra\n"
    "  export    every run as CSV and JSON, for DesignSafe, or as one HDF5 file\n"
    "  demo      the report's analytical campaign into a store, with its tables\n"
    "  config    the settings in effect (store, surface, run folder), and why\n"
    "  help      this text, or a command's: shakelab help COMMAND [SUBCOMMAND]\n"
    "\n"
    "options (before or after the command):\n"
    "  --db FILE    the store (default: $SHAKELAB_DB, the config, ./shakelab.db)\n"
    "  --help, -h   this text; 'shakelab COMMAND --help' for a command\n"
    "  --version    the version\n"
    "\n"
    "Defaults can be set in ./shakelab.ini or ~/.config/shakelab/config.ini:\n"
    "see 'shakelab config --help'. The manual: 'man shakelab'.\n";

static const char help_usage[] =
    "usage: shakelab help [COMMAND [SUBCOMMAND]]\n"
    "\n"
    "Prints the help of shakelab (as 'shakelab --help' does), of a command (as\n"
    "'shakelab COMMAND --help') or of a subcommand (as 'shakelab COMMAND\n"
    "SUBCOMMAND --help').\n";

/* The one mutable global: what the signal handler may touch. */
static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

/* A command and its subcommands. sub_help: 'CMD SUB --help' prints the
 * subcommand's own help (the command file reads --help before operands);
 * otherwise it prints the command's, which covers its subcommands. */
struct command {
    const char *name;
    int (*fn)(const struct cli *, int, char **);
    const char *const *subs; /* NULL-terminated; NULL: none */
    int sub_help;
};
static const char *const motion_subs[] = {"generate", "import", "list", "export", NULL};
static const char *const friction_subs[] = {"add", "summary", NULL};
static const char *const runs_subs[] = {"show", "set", "exclude", "include", "delete", NULL};
static const char *const campaigns_subs[] = {"show", NULL};
static const char *const plan_subs[] = {"create", "import", "export", "list",
                                        "status", "next",   "check",  NULL};
static const char *const drive_subs[] = {"play", NULL};
static const struct command commands[] = {
    {"motion", cmd_motion, motion_subs, 1},
    {"slide", cmd_slide, NULL, 0},
    {"spectrum", cmd_spectrum, NULL, 0},
    {"predict", cmd_predict, NULL, 0},
    {"record", cmd_record, NULL, 0},
    {"runs", cmd_runs, runs_subs, 1},
    {"recover", cmd_recover, NULL, 0},
    {"reduce", cmd_reduce, NULL, 0},
    {"friction", cmd_friction, friction_subs, 1},
    {"campaigns", cmd_campaigns, campaigns_subs, 1},
    {"plan", cmd_plan, plan_subs, 0},
    {"drive", cmd_drive, drive_subs, 0},
    {"compare", cmd_compare, NULL, 0},
    {"report", cmd_report, NULL, 0},
    {"export", cmd_export, NULL, 0},
    {"demo", cmd_demo, NULL, 0},
    {"config", cmd_config, NULL, 0},
    {"help", NULL, NULL, 0}, /* main's own */
};
enum { NCOMMANDS = sizeof commands / sizeof commands[0] };

static const struct command *command_named(const char *name)
{
    for (size_t k = 0; k < NCOMMANDS; k++)
        if (!strcmp(name, commands[k].name))
            return &commands[k];
    return NULL;
}

static int unknown_command(const char *cmd, const char *name)
{
    const char *names[NCOMMANDS];
    for (size_t k = 0; k < NCOMMANDS; k++)
        names[k] = commands[k].name;
    return cli_unknown(cmd, "command", "", name, names, NCOMMANDS);
}

/* sub among k's subcommands: 1, or 0 after saying it is not */
static int known_sub(const struct command *k, const char *sub)
{
    size_t n = 0;
    while (k->subs && k->subs[n])
        if (!strcmp(k->subs[n++], sub))
            return 1;
    if (!n) {
        fprintf(stderr, "shakelab: %s: '%s' has no subcommands (see 'shakelab %s --help')\n",
                k->name, k->name, k->name);
        return 0;
    }
    cli_unknown(k->name, "subcommand", "", sub, k->subs, n);
    return 0;
}

/* k's help, or its subcommand's, on stdout: the command file prints it when
 * asked with CMD [SUB] --help */
static int command_help(const struct command *k, const char *sub)
{
    if (!k->fn) { /* help itself */
        fputs(help_usage, stdout);
        return CLI_OK;
    }
    if (sub && !known_sub(k, sub))
        return CLI_USAGE;
    char *av[4] = {(char *)k->name};
    int ac = 1;
    if (sub && k->sub_help)
        av[ac++] = (char *)sub;
    av[ac++] = "--help";
    struct cli c = {.db_path = CLI_DEFAULT_DB,
                    .surface = CLI_DEFAULT_SURFACE,
                    .out_dir = CLI_DEFAULT_OUT_DIR,
                    .stop = &stop_requested};
    return k->fn(&c, ac, av);
}

/* shakelab help [COMMAND [SUBCOMMAND]] */
static int help(int argc, char **argv)
{
    if (cli_help_asked(argc, argv, 1)) {
        fputs(help_usage, stdout);
        return CLI_OK;
    }
    int i = 1;
    if (i < argc && !strcmp(argv[i], "--"))
        i++;
    if (i >= argc) {
        fputs(usage, stdout);
        return CLI_OK;
    }
    if (argc - i > 2) {
        fprintf(stderr, "shakelab: help: unexpected argument '%s' (see 'shakelab --help')\n",
                argv[i + 2]);
        return CLI_USAGE;
    }
    const struct command *k = command_named(argv[i]);
    if (!k)
        return unknown_command("help", argv[i]);
    return command_help(k, argc - i == 2 ? argv[i + 1] : NULL);
}

/* --db FILE or --db=FILE among a command's arguments, up to a "--": kept
 * in c and taken out of argv. The new argc, or -1 after saying why. */
static int take_db(struct cli *c, const char *cmd, int argc, char **argv)
{
    int out = 1, i = 1;
    for (; i < argc && strcmp(argv[i], "--"); i++) {
        if (!strcmp(argv[i], "--db")) {
            if (i + 1 >= argc) {
                fprintf(stderr,
                        "shakelab: %s: option '--db' needs a value (see 'shakelab --help')\n", cmd);
                return -1;
            }
            c->db_path = argv[++i];
            c->db_from = (struct cli_origin){CLI_FROM_ARGV, "--db", 0};
        } else if (!strncmp(argv[i], "--db=", 5)) {
            c->db_path = argv[i] + 5;
            c->db_from = (struct cli_origin){CLI_FROM_ARGV, "--db", 0};
        } else {
            argv[out++] = argv[i];
        }
    }
    while (i < argc)
        argv[out++] = argv[i++];
    argv[out] = NULL;
    return out;
}

static int run(struct cli *c, const struct command *k, int argc, char **argv)
{
    if ((argc = take_db(c, k->name, argc, argv)) < 0)
        return CLI_USAGE;
    /* help before anything else: before operands, settings or the store */
    if (cli_help_asked(argc, argv, 1)) {
        const char *sub = NULL;
        if (k->subs && argc > 1 && argv[1][0] != '-') {
            if (!known_sub(k, argv[1]))
                return CLI_USAGE;
            sub = argv[1];
        }
        return command_help(k, sub);
    }
    struct cli_settings s;
    struct sl_err e;
    int rc;
    if (cli_settings_load(c, &s, &e) < 0) {
        fprintf(stderr, "shakelab: %s: %s (see 'shakelab config --help')\n", k->name, e.msg);
        rc = CLI_USAGE;
    } else {
        rc = k->fn(c, argc, argv);
    }
    cli_settings_free(&s);
    return rc;
}

int main(int argc, char **argv)
{
    struct cli c = {.stop = &stop_requested};
    /* SIGINT and SIGTERM end a recording cleanly; no SA_RESTART, so a
     * blocking read returns */
    struct sigaction sa = {.sa_handler = on_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    /* a file-size limit (or a full disk) must fail the write, not kill us */
    signal(SIGXFSZ, SIG_IGN);
    int i = 1;
    for (; i < argc && argv[i][0] == '-'; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--")) { /* the command follows */
            i++;
            break;
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage, stdout);
            return CLI_OK;
        } else if (!strcmp(a, "--version")) {
            printf("shakelab %s\n", SL_VERSION);
            return CLI_OK;
        } else if (!strcmp(a, "--db")) {
            if (++i >= argc) {
                fprintf(stderr, "shakelab: option '--db' needs a value (see 'shakelab --help')\n");
                return CLI_USAGE;
            }
            c.db_path = argv[i];
            c.db_from = (struct cli_origin){CLI_FROM_ARGV, "--db", 0};
        } else if (!strncmp(a, "--db=", 5)) {
            c.db_path = a + 5;
            c.db_from = (struct cli_origin){CLI_FROM_ARGV, "--db", 0};
        } else {
            static const char *const globals[] = {"db", "help", "version"};
            if (a[1] != '-')
                return cli_unknown(NULL, "option", "-", a + 1, globals, 0);
            char *name = strndup(a + 2, strcspn(a + 2, "="));
            int rc = name ? cli_unknown(NULL, "option", "--", name, globals, 3)
                          : cli_error("shakelab", "out of memory");
            free(name);
            return rc;
        }
    }
    if (i >= argc) {
        fputs(usage, stderr);
        return CLI_USAGE;
    }
    const struct command *k = command_named(argv[i]);
    if (!k)
        return unknown_command(NULL, argv[i]);
    if (!k->fn) { /* help: a --db there changes nothing, but is no command */
        int n = take_db(&c, "help", argc - i, argv + i);
        return n < 0 ? CLI_USAGE : help(n, argv + i);
    }
    return run(&c, k, argc - i, argv + i);
}
