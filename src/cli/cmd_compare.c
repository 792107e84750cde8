/* cmd_compare.c — `shakelab compare`: the experiments beside the model for
 * every HPGA/k cell (the report's Tables 3.1-3.5 side by side), from the
 * store's cell_compare view, and lognormal fragility fits of both. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "model/err.h"
#include "lab/campaign.h"
#include "lab/compare.h"
#include "report/tables.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab compare [--campaign C] [--surface S] [--mu-d M]\n"
    "                        [--thresholds 0.1,...] [--fits [--boot 1000]] [--csv]\n"
    "\n"
    "Experiment beside model per HPGA/k cell and threshold: the number of runs,\n"
    "their mean peak displacement, the fraction beyond each threshold, and the\n"
    "model's. Runs are binned by target HPGA and k. By default the campaign is\n"
    "the latest whose mu_d came from the current friction estimate of the\n"
    "surface (default 'default', or the one surface with friction tests).\n"
    "--fits adds lognormal fragility fits (Baker 2015, maximum likelihood; theta\n"
    "in g, beta, 90 % bootstrap intervals).\n"
    "--csv: hpga_g,k,n_runs,exp_mean_peak_disp_in,model_mean_peak_disp_in,\n"
    "threshold_in,exp_p,model_p; with --fits: source,k,threshold_in,status,\n"
    "theta_g,beta,theta_lo_g,theta_hi_g,beta_lo,beta_hi,nll.\n";

int cmd_compare(const struct cli *c, int argc, char **argv)
{
    const char *camp = NULL, *surface = NULL;
    double muv = NAN;
    struct cli_list thr = {0};
    long boot = 1000;
    int fits = 0, csv = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("campaign", CLI_STRING, &camp),
        CLI_OPT("surface", CLI_STRING, &surface),
        CLI_OPT_IN("mu-d", CLI_DOUBLE, &muv, &cli_mu_d),
        CLI_OPT_IN("thresholds", CLI_LIST, &thr, &cli_thresholds),
        CLI_OPT("fits", CLI_FLAG, &fits),
        CLI_OPT_INT("boot", &boot, 0, 100000),
        CLI_OPT("csv", CLI_FLAG, &csv),
        {0},
    };
    int next, rc = cli_parse("compare", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next != argc)
        rc = cli_usage("compare", "unexpected argument '%s'", argv[next]);
    if (rc != CLI_GO_ON) {
        cli_opts_free(opts);
        return rc;
    }
    struct sl_err e;
    struct sl_store *st = cli_open_store(c, "compare", SL_STORE_READ);
    if (!st) {
        cli_opts_free(opts);
        return CLI_FAIL;
    }
    int64_t id = 0;
    rc = CLI_OK;
    struct sl_lab_compare cmp;
    if (sl_lab_campaign(st, camp, surface, &id, &e) < 0 ||
        sl_lab_compare(st, id, isnan(muv) ? NULL : &muv, thr.v, thr.n, fits ? (int)boot : -1, &cmp,
                       &e) < 0) {
        rc = cli_fail("compare", &e);
    } else {
        if (fits)
            sl_report_fits(stdout, cmp.campaign_id, cmp.mu_d, cmp.fits, cmp.nfits, csv);
        else
            sl_report_compare(stdout, cmp.campaign_id, cmp.mu_d, cmp.cells, cmp.ncells, csv);
        sl_lab_compare_free(&cmp);
    }
    cli_opts_free(opts);
    sl_store_close(st);
    return rc;
}
