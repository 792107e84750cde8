/* cmd_predict.c — `shakelab predict`: a Monte-Carlo campaign into the store,
 * its per-cell tables read back from the store's cell_prediction view. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "targets.h"
#include "model/campaign.h"
#include "model/err.h"
#include "model/paper.h"
#include "model/units.h"
#include "lab/campaign.h"
#include "report/tables.h"
#include "store/campaigns.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab predict --motions SET --mu-d M[,M...]|friction|identified\n"
    "                        [--surface S] [--mu-d-spread SD|tests]\n"
    "                        [--mu-d-draw normal|empirical] [--seed N]\n"
    "                        [--mu-s M] [--hpga 0.3:1.0:0.1] [--k 0,1/4,1/3,1/2]\n"
    "                        [--thresholds 0.1,0.2,0.5,0.75,1,2,2.5,3]\n"
    "                        [--campaign NAME] [--threads N] [--high-g]\n"
    "                        [--slope-deg A] [--until-se REL [--max-motions N]]\n"
    "                        [--csv]\n"
    "\n"
    "Solves every motion of SET at every HPGA (g; each motion scaled so its peak\n"
    "is HPGA), every k (vertical = k x horizontal) and every mu_d, stores every\n"
    "solution and the campaign's parameters in one transaction, named --campaign\n"
    "(default: automatic), and prints per cell the mean peak displacement, the\n"
    "mean acceleration at the peak and the probability that the peak exceeds\n"
    "each threshold (in). predict is the only command that solves: 'shakelab\n"
    "campaigns show C' prints a stored campaign again. mu_s defaults to mu_d.\n"
    "--mu-d friction: mu_d from the surface's friction tests (shakelab friction\n"
    "summary; the surface as there), stored with the campaign. An HPGA above\n"
    "2.5 g needs --high-g. --slope-deg A: the floor sloped along the motion, as\n"
    "slide --slope-deg (stored with the campaign).\n"
    "--mu-d-spread SD: mu_d as a distribution, each motion solved at its own\n"
    "draw (normal, truncated at 0; seeded by --seed, default 1, a motion keeping\n"
    "its draw however many motions the set has) about the one mu_d; 'tests':\n"
    "the SD from the friction tests' scatter about their method's mean, times\n"
    "0.7. --mu-d identified: about the median of the identified mu_d of the runs\n"
    "that count, by default with their 1.4826 MAD as SD; --mu-d-draw empirical\n"
    "draws the runs' values themselves. The distribution and each motion's\n"
    "draw are kept with the campaign; a spread of 0 is the fixed campaign.\n"
    "--until-se REL: until every cell's mean peak has a relative Monte-Carlo\n"
    "error (sd / sqrt n / mean) below REL, SET (a generated one) is given more\n"
    "motions in batches of its size, from its own seed and settings, up to\n"
    "--max-motions (default 1000); it says how many it used and which cells did\n"
    "not reach REL (a cell that never slides is resolved).\n"
    "--csv: hpga_g,k,mu_d,n_motions,mean_peak_disp_in,\n"
    "mean_acc_at_peak_g,threshold_in,p_exceed,se_mean_peak_disp_in,se_p,\n"
    "p05_peak_disp_in,p95_peak_disp_in: the mean's standard error, the binomial\n"
    "one of p_exceed, and the band of the motions' peaks (5 and 95 %).\n";

/* --mu-d: a list, or "friction", or "identified" */
struct mu_d_arg {
    struct cli_list list;
    int friction, identified;
};

static int mu_d_of(const char *arg, void *dst, struct sl_err *e)
{
    struct mu_d_arg *m = dst;
    free(m->list.v);
    m->list = (struct cli_list){0};
    m->friction = !strcmp(arg, "friction");
    m->identified = !strcmp(arg, "identified");
    if (m->friction || m->identified)
        return 0;
    return cli_list(arg, "--mu-d", &m->list.v, &m->list.n, e) ||
                   cli_list_check(m->list.v, m->list.n, &cli_mu_d, "--mu-d", e)
               ? -1
               : 0;
}

/* the grid's checks, which a usage error reports */
static int check(const struct sl_grid *g)
{
    struct sl_err e;
    if (sl_grid_check(g, &e) < 0)
        return cli_usage("predict", "%s", e.msg);
    return CLI_GO_ON;
}

/* the campaign, its tables */
static int run(struct sl_store *st, const struct sl_lab_predict *req, int csv)
{
    struct sl_err e;
    int64_t id;
    struct sl_cell_model *cells = NULL;
    size_t ncells = 0;
    int rc = CLI_FAIL;
    struct sl_lab_until u = {0};
    if (sl_lab_predict(st, req, &id, &u, &e) < 0 ||
        sl_store_cells_model(st, id, &cells, &ncells, &e) < 0) {
        cli_fail("predict", &e);
    } else if (sl_report_model_cells(stdout, cells, ncells, csv) < 0) {
        cli_error("predict", "out of memory");
    } else {
        if (!csv)
            printf("\ncampaign %lld stored in %s%s\n", (long long)id, sl_store_path(st),
                   req->friction ? " (mu_d from the friction tests)" : "");
        rc = CLI_OK;
    }
    if (req->until_se > 0 && rc == CLI_OK) {
        fprintf(stderr,
                "shakelab: predict: --until-se %g: %zu motions (%zu added to %s); %zu cells not "
                "resolved%s\n%s",
                req->until_se, u.motions, u.added, req->set_name, u.unresolved,
                u.unresolved ? " (mu_d/HPGA/k: relative error of the mean peak):" : "",
                u.cells ? u.cells : "");
    }
    free(u.cells);
    free(cells);
    return rc;
}

int cmd_predict(const struct cli *c, int argc, char **argv)
{
    struct cli_list hpga = {0}, k = {0}, thr = {0};
    struct mu_d_arg mu = {{0}, 0, 0};
    const char *spread = NULL, *draw = NULL;
    long seed = 1;
    double *idv = NULL;
    size_t nidv = 0;
    char how[512] = "";
    double mu_s = 0;
    const char *set = NULL, *name = NULL, *surface = NULL;
    long threads = cli_threads_default();
    int csv = 0, high_g = 0;
    double slope_deg = 0.0, until_se = 0.0;
    long max_motions = 1000;
    const struct cli_opt opts[] = {
        CLI_OPT("until-se", CLI_DOUBLE, &until_se),
        CLI_OPT_INT("max-motions", &max_motions, 1, 100000),
        CLI_OPT("motions", CLI_STRING, &set),
        CLI_OPT_CALL("mu-d", &mu, mu_d_of),
        CLI_OPT_IN("mu-s", CLI_DOUBLE, &mu_s, &cli_mu_s),
        CLI_OPT_IN("hpga", CLI_LIST, &hpga, &cli_hpga),
        CLI_OPT_IN("k", CLI_LIST, &k, &cli_k),
        CLI_OPT_IN("thresholds", CLI_LIST, &thr, &cli_thresholds),
        CLI_OPT("campaign", CLI_STRING, &name),
        CLI_OPT("name", CLI_STRING, &name), /* --campaign's old name */
        CLI_OPT("high-g", CLI_FLAG, &high_g),
        CLI_OPT("slope-deg", CLI_DOUBLE, &slope_deg),
        CLI_OPT_INT("threads", &threads, 1, 64),
        CLI_OPT("csv", CLI_FLAG, &csv),
        CLI_OPT("surface", CLI_STRING, &surface),
        CLI_OPT("mu-d-spread", CLI_STRING, &spread),
        CLI_OPT("mu-d-draw", CLI_STRING, &draw),
        CLI_OPT_INT("seed", &seed, 0, 1L << 53),
        {0},
    };
    struct sl_surface_friction fe = {0};
    struct sl_store *st = NULL;
    struct sl_err e;
    int next, rc = cli_parse("predict", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        goto out;
    rc = CLI_USAGE;
    if (next != argc) {
        cli_usage("predict", "unexpected argument '%s'", argv[next]);
        goto out;
    }
    if (!set) {
        cli_usage("predict", "--motions SET is required");
        goto out;
    }
    if (!mu.list.v && !mu.friction && !mu.identified) {
        cli_usage("predict", "--mu-d is required");
        goto out;
    }
    struct sl_mu_d_dist dist = {.draw = SL_MU_D_NORMAL, .seed = (uint64_t)seed};
    int spread_tests = spread && !strcmp(spread, "tests");
    if (spread && !spread_tests) {
        char *end;
        dist.sd = strtod(spread, &end);
        if (end == spread || *end || !(dist.sd >= 0 && dist.sd <= 1)) {
            cli_usage("predict",
                      "--mu-d-spread: '%s' is not a standard deviation in [0, 1] or "
                      "'tests'",
                      spread);
            goto out;
        }
        snprintf(how, sizeof how, "given: --mu-d-spread %g", dist.sd);
    }
    if (spread_tests && !mu.friction) {
        cli_usage("predict", "--mu-d-spread tests is the friction tests' scatter: with --mu-d "
                             "friction");
        goto out;
    }
    if (draw && strcmp(draw, "normal") && strcmp(draw, "empirical")) {
        cli_usage("predict", "--mu-d-draw is normal or empirical (got '%s')", draw);
        goto out;
    }
    if (draw && !strcmp(draw, "empirical") && !mu.identified) {
        cli_usage("predict", "--mu-d-draw empirical draws the runs' identified mu_d: with --mu-d "
                             "identified");
        goto out;
    }
    if (draw && !strcmp(draw, "empirical") && spread) {
        cli_usage("predict", "--mu-d-draw empirical draws the runs' own values: no --mu-d-spread");
        goto out;
    }
    if (spread && mu.list.n > 1) {
        cli_usage("predict", "--mu-d-spread is about one mu_d (got %zu)", mu.list.n);
        goto out;
    }
    if (!(until_se >= 0 && until_se < 1)) {
        cli_usage("predict", "--until-se must be a relative error in (0, 1) (got %g)", until_se);
        goto out;
    }
    if (mu.friction) {
        /* the store is needed now to know mu_d */
        rc = CLI_FAIL;
        if (!(st = cli_open_store(c, "predict", SL_STORE_WRITE)))
            goto out;
        if (sl_lab_friction(st, surface, SL_PAPER_MU_D_OVER_MU_S, &fe, &e) < 0 ||
            cli_list_copy(&fe.est.mu_d, 1, &mu.list, &e) < 0 ||
            (spread_tests && sl_lab_friction_spread(st, &fe, &dist.sd, how, sizeof how, &e) < 0)) {
            cli_fail("predict", &e);
            goto out;
        }
    }
    if (mu.identified) {
        rc = CLI_FAIL;
        if (!(st = cli_open_store(c, "predict", SL_STORE_WRITE)))
            goto out;
        double median, mad;
        if (sl_lab_identified_mu_d(st, surface, &idv, &nidv, &median, &mad, &e) < 0 ||
            cli_list_copy(&median, 1, &mu.list, &e) < 0) {
            cli_fail("predict", &e);
            goto out;
        }
        dist.centre = median;
        if (draw && !strcmp(draw, "empirical")) {
            dist.draw = SL_MU_D_EMPIRICAL;
            dist.values = idv;
            dist.nvalues = nidv;
            snprintf(how, sizeof how,
                     "the identified mu_d of %zu runs that count, drawn as they "
                     "are (their median %.6g the centre)",
                     nidv, median);
        } else if (!spread) {
            dist.sd = mad;
            snprintf(how, sizeof how,
                     "the median and 1.4826 MAD of the identified mu_d of %zu "
                     "runs that count",
                     nidv);
        }
    }
    const int has_dist = spread || mu.identified;
    if (has_dist)
        dist.centre = mu.list.v[0];
    /* the report's grid where none is given */
    if ((!hpga.v && cli_list_copy(sl_paper_hpga_g, sl_paper_nhpga, &hpga, &e) < 0) ||
        (!k.v && cli_list_copy(sl_paper_k, sl_paper_nk, &k, &e) < 0) ||
        (!thr.v && cli_list_copy(sl_paper_thresholds_in, sl_paper_nthresholds, &thr, &e) < 0)) {
        rc = cli_fail("predict", &e);
        goto out;
    }
    struct sl_grid g = {.hpga_g = hpga.v,
                        .nh = hpga.n,
                        .k = k.v,
                        .nk = k.n,
                        .mu_d = mu.list.v,
                        .nmu = mu.list.n,
                        .mu_s = mu_s,
                        .slope_rad = slope_deg * SL_PI / 180.0};
    if ((rc = check(&g)) != CLI_GO_ON)
        goto out;
    for (size_t i = 0; i < hpga.n; i++)
        if ((rc = cli_target_plausible("predict", "--hpga", hpga.v[i], high_g)) != CLI_OK)
            goto out;
    rc = CLI_FAIL;
    if (!st && !(st = cli_open_store(c, "predict", SL_STORE_WRITE)))
        goto out;
    struct sl_lab_predict req = {.set_name = set,
                                 .campaign_name = name,
                                 .grid = g,
                                 .thresholds_in = thr.v,
                                 .nthr = thr.n,
                                 .threads = (int)threads,
                                 .friction = mu.friction ? &fe : NULL,
                                 .until_se = until_se,
                                 .max_motions = (size_t)max_motions,
                                 .dist = has_dist ? &dist : NULL,
                                 .dist_source = mu.identified ? "identified"
                                                : mu.friction ? "friction"
                                                              : "value",
                                 .dist_how = how};
    if (has_dist && !csv)
        printf("mu_d drawn per motion: %s about %.6g, sd %.6g (%s), seed %ld\n",
               dist.draw == SL_MU_D_EMPIRICAL ? "empirical" : "normal", dist.centre, dist.sd, how,
               seed);
    rc = run(st, &req, csv);
out:
    sl_store_close(st);
    cli_opts_free(opts);
    free(mu.list.v);
    free(idv);
    sl_surface_friction_free(&fe);
    return rc;
}
