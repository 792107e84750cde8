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
    "                        [--thresholds 0.1,...] [--include-flagged]\n"
    "                        [--fits [--boot 1000]] [--csv] [--wide]\n"
    "       shakelab compare --per-run [--surface S] [--include-flagged] [--csv]\n"
    "       shakelab compare --explain [--campaign C] [--surface S] [--mu-d M]\n"
    "                        [--include-flagged] [--csv]\n"
    "\n"
    "Experiment beside model per HPGA/k cell and threshold: the runs that\n"
    "count, those that do not and why, their mean peak displacement and\n"
    "acceleration at the peak, the fraction beyond each threshold, and the\n"
    "model's. Runs are binned by target HPGA and k. A run counts when it is\n"
    "complete (not stopped, aborted or failed), not excluded (runs exclude), has\n"
    "its targets and a peak, and is not flagged hpga_off_target (achieved HPGA\n"
    "more than 10 % from the target), k_off_target (more than 0.05),\n"
    "hpga_implausible (above 2.5 g), clipped or lvdt_stroke; --include-flagged\n"
    "brings the flagged back. --surface S keeps\n"
    "the runs and the friction tests of surface S (default: every run; the\n"
    "friction of 'default', or of the one surface with tests). By default the\n"
    "campaign is the latest whose mu_d came from that friction estimate.\n"
    "--fits adds lognormal fragility fits (Baker 2015, maximum likelihood; theta\n"
    "in g, beta, 90 % bootstrap intervals) and, per k and threshold, whether\n"
    "experiment and model share one curve: the likelihood-ratio test of one fit\n"
    "to both (source 'shared') against the two, its p-value p_shared (untested\n"
    "where a fit has no finite maximum). --wide: one row per HPGA with all.\n"
    "--csv: hpga_g,k,n_runs,exp_mean_peak_disp_in,model_mean_peak_disp_in,\n"
    "threshold_in,exp_p,model_p,n_excluded,excluded,exp_mean_acc_at_peak_g,\n"
    "model_mean_acc_at_peak_g,n_motions,campaign_id,mu_d,se_mean_peak_disp_in,\n"
    "se_p (the model's Monte-Carlo errors; empty: no value); with --fits:\n"
    "source,k,threshold_in,status,theta_g,beta,theta_lo_g,theta_hi_g,beta_lo,\n"
    "beta_hi,nll,p_shared.\n"
    "\n"
    "--per-run: each run that counts against the model driven by its own table\n"
    "channels as recorded (no campaign: the exact solver at the run's achieved\n"
    "input, at the surface's friction-test mu_d and at the run's identified\n"
    "mu_d, stored with its reduction), with the ratio measured / model (where\n"
    "the model slid 0.01 in or more); per cell the mean ratio and its scatter.\n"
    "CSV: level (run, cell),run_id,record_name,target_hpga_g,target_k,hpga_g,k,\n"
    "n_runs,peak_disp_in,mu_d_identified,mu_d_friction,\n"
    "model_peak_disp_in_friction,model_peak_disp_in_identified,ratio_friction,\n"
    "ratio_identified,sd_ratio_friction,sd_ratio_identified,\n"
    "model_acc_at_peak_g_friction,acc_at_peak_g,vertical.\n"
    "\n"
    "--explain: why experiment and model differ, per cell: the experiment's mean\n"
    "peak, the campaign's (its motions), the model's at the runs' own achieved\n"
    "inputs at the friction-test mu_d, and at each run's identified mu_d, with\n"
    "the share of the experiment-to-campaign difference each step takes away.\n"
    "CSV: hpga_g,k,n_runs,exp_mean_peak_disp_in,model_campaign_mean_peak_disp_in,\n"
    "model_input_friction_mean_peak_disp_in,\n"
    "model_input_identified_mean_peak_disp_in,n_runs_own_mu_d,share_input,\n"
    "share_friction,share_left,campaign_id,mu_d.\n";

/* compare --per-run */
static int per_run_show(struct sl_store *st, const struct sl_lab_count_rule *rule, int csv)
{
    struct sl_lab_per_run p;
    struct sl_err e;
    if (sl_lab_compare_runs(st, rule, &p, &e) < 0)
        return cli_fail("compare", &e);
    if (!p.nruns) {
        sl_lab_per_run_free(&p);
        sl_err_set(&e, "no run counts (shakelab runs says why)");
        return cli_fail("compare", &e);
    }
    sl_report_per_run(stdout, p.runs, p.nruns, p.cells, p.ncells, csv);
    cli_stale_models("compare", p.n_stale, 1);
    if (p.n_unsolved)
        fprintf(stderr,
                "shakelab: compare: %zu run%s no model at %s input (reduced before shakelab "
                "solved one, or the table's channels were refused): 'shakelab reduce --all'\n",
                p.n_unsolved, p.n_unsolved == 1 ? " has" : "s have",
                p.n_unsolved == 1 ? "its" : "their");
    sl_lab_per_run_free(&p);
    return CLI_OK;
}

/* compare --explain */
static int explain_show(struct sl_store *st, int64_t id, const double *mu_d,
                        const struct sl_lab_count_rule *rule, int csv)
{
    struct sl_cell_explain *x;
    size_t n, stale;
    double mu;
    struct sl_err e;
    if (sl_lab_explain(st, id, mu_d, rule, &x, &n, &mu, &stale, &e) < 0)
        return cli_fail("compare", &e);
    sl_report_explain(stdout, id, mu, x, n, csv);
    cli_stale_models("compare", stale, 0);
    free(x);
    return CLI_OK;
}

int cmd_compare(const struct cli *c, int argc, char **argv)
{
    /* the surface configured, else NULL: every run, and the friction as
     * sl_lab_friction chooses */
    const char *camp = NULL, *surface = cli_surface_configured(c);
    double muv = NAN;
    struct cli_list thr = {0};
    long boot = 1000;
    int fits = 0, csv = 0, wide = 0, include_flagged = 0, per_run = 0, explain = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("campaign", CLI_STRING, &camp),
        CLI_OPT("surface", CLI_STRING, &surface),
        CLI_OPT_IN("mu-d", CLI_DOUBLE, &muv, &cli_mu_d),
        CLI_OPT_IN("thresholds", CLI_LIST, &thr, &cli_thresholds),
        CLI_OPT("include-flagged", CLI_FLAG, &include_flagged),
        CLI_OPT("fits", CLI_FLAG, &fits),
        CLI_OPT_INT("boot", &boot, 0, 100000),
        CLI_OPT("csv", CLI_FLAG, &csv),
        CLI_OPT("wide", CLI_FLAG, &wide),
        CLI_OPT("per-run", CLI_FLAG, &per_run),
        CLI_OPT("explain", CLI_FLAG, &explain),
        {0},
    };
    int next, rc = cli_parse("compare", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next != argc)
        rc = cli_usage("compare", "unexpected argument '%s'", argv[next]);
    if (rc == CLI_GO_ON && explain && (per_run || fits || wide || thr.n))
        rc = cli_usage("compare", "--explain is a table of its own: no --per-run, --fits, --wide "
                                  "or --thresholds");
    if (rc == CLI_GO_ON && per_run && (camp || fits || wide || !isnan(muv) || thr.n))
        rc = cli_usage("compare", "--per-run compares each run with the model at its own input: "
                                  "no campaign, so no --campaign, --mu-d, --thresholds, --fits "
                                  "or --wide");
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
    const struct sl_lab_count_rule rule = {surface, include_flagged};
    if (per_run) {
        rc = per_run_show(st, &rule, csv);
    } else if (explain) {
        rc = sl_lab_campaign(st, camp, surface, &id, &e) < 0
                 ? cli_fail("compare", &e)
                 : explain_show(st, id, isnan(muv) ? NULL : &muv, &rule, csv);
    } else if (sl_lab_campaign(st, camp, surface, &id, &e) < 0 ||
               sl_lab_compare(st, id, isnan(muv) ? NULL : &muv, thr.v, thr.n, fits ? (int)boot : -1,
                              &rule, &cmp, &e) < 0) {
        rc = cli_fail("compare", &e);
    } else {
        if (cmp.n_surfaces > 1)
            fprintf(stderr,
                    "shakelab: compare: the runs of %zu surfaces are counted together; choose "
                    "one with --surface\n",
                    cmp.n_surfaces);
        if (cmp.n_untargeted)
            fprintf(stderr,
                    "shakelab: compare: %zu run%s without a target HPGA or k %s in no cell "
                    "(shakelab runs set RUN --hpga H --k K)\n",
                    cmp.n_untargeted, cmp.n_untargeted == 1 ? "" : "s",
                    cmp.n_untargeted == 1 ? "is" : "are");
        if (fits)
            sl_report_fits(stdout, cmp.campaign_id, cmp.mu_d, cmp.fits, cmp.nfits, csv);
        else
            sl_report_compare(stdout, cmp.campaign_id, cmp.mu_d, cmp.cells, cmp.ncells, csv, wide);
        sl_lab_compare_free(&cmp);
    }
    cli_opts_free(opts);
    sl_store_close(st);
    return rc;
}
