/* cmd_plan.c — `shakelab plan`: run plans made, imported, exported and
 * listed (lab/plan.h). */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "lab/plan.h"
#include "model/err.h"
#include "report/text.h"
#include "store/plans.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab plan create --name P --records SET[,SET...] (--hpga LIST\n"
    "                            --k LIST --reps N | --counts FILE.csv)\n"
    "       shakelab plan import --name P FILE.csv\n"
    "       shakelab plan export P\n"
    "       shakelab plan list [--csv]\n"
    "\n"
    "A run plan: the planned runs of a test campaign, each a stored motion at a\n"
    "target HPGA and k, and its repetition. 'plan create' makes one from the\n"
    "records (a set: each of its motions; SET/MOTION: one) x --hpga x --k, each\n"
    "record --reps times a cell; or from --counts, a CSV of hpga_g,k,runs whose\n"
    "runs go to the records in turn (Table 3.1's way:\n"
    "fixtures/plan-table-3.1.csv). 'plan import' reads a plan CSV: a header\n"
    "naming record,hpga_g,k,rep (record: SET when the set holds one motion, else\n"
    "SET/MOTION; k may be 1/3), other columns kept as notes. A row naming no\n"
    "stored motion, an HPGA not above 0, a k outside (-10, 10) or one that lifts\n"
    "the block off the floor, a rep not a whole number from 1, or a row given\n"
    "twice, is refused with its line, and nothing is stored. 'plan export' writes\n"
    "the plan back as that CSV; 'plan list' the plans, with their runs, cells and\n"
    "records.\n";

/* "a,b,c" into its parts (in the copy) */
static char **split(char *s, size_t *n)
{
    *n = 0;
    char **v = malloc((strlen(s) / 2 + 2) * sizeof *v), *save = NULL;
    for (char *t = v ? strtok_r(s, ",", &save) : NULL; t; t = strtok_r(NULL, ",", &save))
        v[(*n)++] = t;
    return v;
}

static int create(const struct cli *c, int argc, char **argv)
{
    const char *name = NULL, *records = NULL, *counts = NULL;
    struct cli_list hpga = {0}, k = {0};
    long reps = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("name", CLI_STRING, &name),
        CLI_OPT("records", CLI_STRING, &records),
        CLI_OPT_IN("hpga", CLI_LIST, &hpga, &cli_hpga),
        CLI_OPT_IN("k", CLI_LIST, &k, &cli_k),
        CLI_OPT_INT("reps", &reps, 1, 1000),
        CLI_OPT("counts", CLI_STRING, &counts),
        {0},
    };
    int next, rc = cli_parse("plan create", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next < argc)
        rc = cli_usage("plan create", "unexpected argument '%s'", argv[next]);
    else if (rc == CLI_GO_ON && (!name || !records))
        rc = cli_usage("plan create", "--name P and --records SET[,SET...] are required");
    else if (rc == CLI_GO_ON && !counts == !(hpga.v || k.v || reps))
        rc = cli_usage("plan create", "give --hpga, --k and --reps, or --counts FILE.csv");
    else if (rc == CLI_GO_ON && !counts && !(hpga.v && k.v && reps))
        rc = cli_usage("plan create", "--hpga, --k and --reps go together");
    struct sl_lab_plan_cell *cells = NULL;
    size_t ncells = 0, nrec = 0;
    struct sl_err e;
    if (rc == CLI_GO_ON && counts && sl_lab_plan_cells_read(counts, &cells, &ncells, &e) < 0)
        rc = cli_usage("plan create", "--counts: %s", e.msg);
    char *copy = rc == CLI_GO_ON ? strdup(records) : NULL;
    char **rec = copy ? split(copy, &nrec) : NULL;
    if (rc == CLI_GO_ON && !rec)
        rc = cli_error("plan create", "out of memory");
    struct sl_store *st = rc == CLI_GO_ON ? cli_open_store(c, "plan create", SL_STORE_WRITE) : NULL;
    if (rc == CLI_GO_ON && !st)
        rc = CLI_FAIL;
    if (rc == CLI_GO_ON) {
        struct sl_lab_plan_new p = {.name = name,
                                    .records = (const char *const *)rec,
                                    .nrec = nrec,
                                    .hpga_g = hpga.v,
                                    .nh = hpga.n,
                                    .k = k.v,
                                    .nk = k.n,
                                    .reps = reps,
                                    .cells = cells,
                                    .ncells = ncells};
        struct sl_lab_plan_made made;
        if (sl_lab_plan_create(st, &p, &made, &e) < 0)
            rc = made.bad ? cli_usage("plan create", "%s", e.msg) : cli_fail("plan create", &e);
        else
            rc = printf("plan %s: %zu runs, %zu cells, %zu records\n", name, made.runs, made.cells,
                        made.records) < 0
                     ? CLI_FAIL
                     : CLI_OK;
    }
    if (st)
        sl_store_close(st);
    free(rec);
    free(copy);
    free(cells);
    cli_opts_free(opts);
    return rc;
}

static int import(const struct cli *c, int argc, char **argv)
{
    const char *name = NULL;
    const struct cli_opt opts[] = {CLI_OPT("name", CLI_STRING, &name), {0}};
    int next, rc = cli_parse("plan import", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && (!name || next + 1 != argc))
        rc = cli_usage("plan import", "give --name P and one FILE.csv");
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan import", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_lab_plan_made made;
    if (sl_lab_plan_import(st, name, argv[next], &made, &e) < 0)
        rc = made.bad ? cli_usage("plan import", "%s", e.msg) : cli_fail("plan import", &e);
    else
        rc = printf("plan %s: %zu runs from %s\n", name, made.runs, argv[next]) < 0 ? CLI_FAIL
                                                                                    : CLI_OK;
    sl_store_close(st);
    return rc;
}

static int export(const struct cli *c, int argc, char **argv)
{
    const struct cli_opt opts[] = {{0}};
    int next, rc = cli_parse("plan export", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next + 1 != argc)
        rc = cli_usage("plan export", "give one plan's name");
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan export", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    int found = sl_lab_plan_export(st, argv[next], stdout, &e);
    rc = found < 0    ? cli_fail("plan export", &e)
         : found == 0 ? cli_error("plan export", "%s: no plan '%s' ('shakelab plan list')",
                                  sl_store_path(st), argv[next])
                      : CLI_OK;
    sl_store_close(st);
    return rc;
}

static int list(const struct cli *c, int argc, char **argv)
{
    int csv = 0;
    const struct cli_opt opts[] = {CLI_OPT("csv", CLI_FLAG, &csv), {0}};
    int next, rc = cli_parse("plan list", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next < argc)
        rc = cli_usage("plan list", "unexpected argument '%s'", argv[next]);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "plan list", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_plan_summary *p;
    size_t n;
    if (sl_store_plans_list(st, &p, &n, &e) < 0) {
        sl_store_close(st);
        return cli_fail("plan list", &e);
    }
    printf(csv ? "plan_id,name,runs,cells,records,created_at\n" : "%-5s %-20s %6s %6s %8s  %s\n",
           "plan", "name", "runs", "cells", "records", "created");
    for (size_t i = 0; i < n; i++) {
        char buf[64];
        if (csv) {
            printf("%lld,", (long long)p[i].plan_id);
            sl_csv_text(stdout, p[i].name);
            printf(",%zu,%zu,%zu,%s\n", p[i].runs, p[i].cells, p[i].records, p[i].created_at);
        } else {
            printf("%-5lld %-20s %6zu %6zu %8zu  %s\n", (long long)p[i].plan_id,
                   sl_text_shown(p[i].name, buf, sizeof buf), p[i].runs, p[i].cells, p[i].records,
                   p[i].created_at);
        }
    }
    sl_plan_summaries_free(p, n);
    sl_store_close(st);
    return CLI_OK;
}

int cmd_plan(const struct cli *c, int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "create"))
        return create(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "import"))
        return import(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "export"))
        return export(c, argc - 1, argv + 1);
    if (argc > 1 && !strcmp(argv[1], "list"))
        return list(c, argc - 1, argv + 1);
    const struct cli_opt opts[] = {{0}};
    int next, rc = cli_parse("plan", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next < argc)
        return cli_usage("plan", "unknown subcommand '%s' (create, import, export, list)",
                         argv[next]);
    return cli_usage("plan", "give a subcommand: create, import, export or list");
}
