/* cmd_report.c — `shakelab report --out FILE.html`: one self-contained page
 * with the campaign, the friction estimate, experiment beside model, the
 * fragility curves, run time histories and the motion set's spectrum, the
 * figures inline as SVG (drawn with PLplot). */
#include <stdio.h>

#include "cli.h"
#include "lab/campaign.h"
#include "lab/report.h"
#include "model/err.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab report [--campaign C] [--surface S] [--include-flagged]\n"
    "                       --out FILE.html\n"
    "\n"
    "Writes one self-contained page: the campaign (default: as compare chooses;\n"
    "the surface: --surface, else the configured one, see 'shakelab config'),\n"
    "the friction estimate, experiment beside model per HPGA/k cell, fragility\n"
    "curves for 1 and 2 in (experiment, model and both lognormal fits), the time\n"
    "histories of a run per record at the strongest shaking, and the motion\n"
    "set's mean spectrum against the NEHRP target. Runs count as in compare:\n"
    "--surface keeps the surface's runs, --include-flagged brings flagged runs back.\n";

int cmd_report(const struct cli *c, int argc, char **argv)
{
    /* the surface configured, else NULL: as compare chooses */
    const char *camp = NULL, *surface = cli_surface_configured(c), *out = NULL;
    int include_flagged = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("campaign", CLI_STRING, &camp),
        CLI_OPT("surface", CLI_STRING, &surface),
        CLI_OPT("include-flagged", CLI_FLAG, &include_flagged),
        CLI_OPT("out", CLI_STRING, &out),
        {0},
    };
    int next, rc = cli_parse("report", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next != argc)
        return cli_usage("report", "unexpected argument '%s'", argv[next]);
    if (!out)
        return cli_usage("report", "--out FILE.html is required");
    struct sl_store *st = cli_open_store(c, "report", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    int64_t id = 0;
    rc = CLI_OK;
    const struct sl_lab_count_rule rule = {surface, include_flagged};
    if (sl_lab_campaign(st, camp, surface, &id, &e) < 0 ||
        sl_lab_report(st, id, &rule, out, &e) < 0)
        rc = cli_fail("report", &e);
    else
        printf("report of campaign %lld written to %s\n", (long long)id, out);
    sl_store_close(st);
    return rc;
}
