/* cmd_predict.c — `shakelab predict`: a Monte-Carlo campaign into the store,
 * its per-cell tables read back from the store's cell_prediction view. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "model/campaign.h"
#include "model/err.h"
#include "model/paper.h"
#include "lab/campaign.h"
#include "report/tables.h"
#include "store/campaigns.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab predict --motions SET --mu-d M[,M...]|friction [--surface S]\n"
    "                        [--mu-s M]\n"
    "                        [--hpga 0.3:1.0:0.1] [--k 0,1/4,1/3,1/2]\n"
    "                        [--thresholds 0.1,0.2,0.5,0.75,1,2,2.5,3] [--name C]\n"
    "                        [--threads N] [--csv]\n"
    "\n"
    "Solves every motion of SET at every HPGA (g; each motion scaled so its peak\n"
    "is HPGA), every k (vertical = k x horizontal) and every mu_d, stores every\n"
    "solution and the campaign's parameters in one transaction, and prints per\n"
    "cell the mean peak displacement, the mean acceleration at the peak and the\n"
    "probability that the peak exceeds each threshold (in). mu_s defaults to\n"
    "mu_d. --mu-d friction: mu_d from the surface's friction tests (shakelab friction\n"
    "summary; the surface as there), stored with the campaign. --csv: "
    "hpga_g,k,mu_d,n,mean_peak_disp_in,\n"
    "mean_acc_at_peak_g,\n"
    "threshold_in,p_exceed.\n";

int cmd_predict(const struct cli *c, int argc, char **argv)
{
    static const struct option opts[] = {
        {"motions", 1, 0, 'm'}, {"mu-d", 1, 0, 'd'},    {"mu-s", 1, 0, 's'},
        {"hpga", 1, 0, 'H'},    {"k", 1, 0, 'k'},       {"thresholds", 1, 0, 't'},
        {"name", 1, 0, 'n'},    {"threads", 1, 0, 'j'}, {"csv", 0, 0, 'c'},
        {"surface", 1, 0, 'S'}, {"help", 0, 0, 'h'},    {0, 0, 0, 0},
    };
    double *hpga = NULL, *k = NULL, *mu = NULL, *thr = NULL, mu_s = 0;
    size_t nh = 0, nk = 0, nmu = 0, nthr = 0;
    const char *set = NULL, *name = NULL, *surface = NULL;
    int from_friction = 0;
    struct sl_surface_friction fe = {0};
    long threads = cli_threads_default();
    int csv = 0, o, rc = CLI_USAGE;
    struct sl_err e;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case 'm':
            set = optarg;
            break;
        case 'd':
            free(mu);
            mu = NULL;
            from_friction = !strcmp(optarg, "friction");
            if (!from_friction)
                bad = cli_list(optarg, "--mu-d", &mu, &nmu, &e);
            break;
        case 'S':
            surface = optarg;
            break;
        case 's':
            bad = cli_double(optarg, "--mu-s", &mu_s, &e);
            break;
        case 'H':
            free(hpga);
            bad = cli_list(optarg, "--hpga", &hpga, &nh, &e);
            break;
        case 'k':
            free(k);
            bad = cli_list(optarg, "--k", &k, &nk, &e);
            break;
        case 't':
            free(thr);
            bad = cli_list(optarg, "--thresholds", &thr, &nthr, &e);
            break;
        case 'n':
            name = optarg;
            break;
        case 'j':
            bad = cli_int(optarg, "--threads", 1, 64, &threads, &e);
            break;
        case 'c':
            csv = 1;
            break;
        case 'h':
            fputs(help, stdout);
            rc = CLI_OK;
            goto out;
        default:
            cli_usage("predict", "bad option");
            goto out;
        }
        if (bad) {
            cli_usage("predict", "%s", e.msg);
            goto out;
        }
    }
    if (optind != argc) {
        cli_usage("predict", "unexpected argument '%s'", argv[optind]);
        goto out;
    }
    if (!set) {
        cli_usage("predict", "--motions SET is required");
        goto out;
    }
    if (!mu && !from_friction) {
        cli_usage("predict", "--mu-d is required");
        goto out;
    }
    struct sl_store *st = NULL;
    if (from_friction) {
        /* the store is needed now to know mu_d */
        rc = CLI_FAIL;
        if (!(st = cli_open_store(c, "predict")))
            goto out;
        if (sl_lab_friction(st, surface, SL_PAPER_MU_D_OVER_MU_S, &fe, &e) < 0) {
            cli_fail("predict", &e);
            sl_store_close(st);
            goto out;
        }
        if (!(mu = malloc(sizeof *mu))) {
            sl_store_close(st);
            goto out;
        }
        mu[0] = fe.est.mu_d;
        nmu = 1;
        rc = CLI_USAGE;
    }
    if (!hpga && cli_list("0.3:1.0:0.1", "--hpga", &hpga, &nh, &e) < 0)
        goto out;
    if (!k && cli_list("0,1/4,1/3,1/2", "--k", &k, &nk, &e) < 0)
        goto out;
    if (!thr && cli_list("0.1,0.2,0.5,0.75,1,2,2.5,3", "--thresholds", &thr, &nthr, &e) < 0)
        goto out;
    if (mu_s != 0 && !(mu_s > 0)) {
        cli_usage("predict", "--mu-s must be > 0 (got %g)", mu_s);
        goto out;
    }
    for (size_t i = 0; i < nthr; i++)
        if (!(thr[i] > 0)) {
            cli_usage("predict", "thresholds must be > 0 (got %g)", thr[i]);
            goto out;
        }
    struct sl_grid g = {hpga, nh, k, nk, mu, nmu, mu_s};
    if (sl_grid_check(&g, &e) < 0) {
        cli_usage("predict", "%s", e.msg);
        sl_store_close(st);
        goto out;
    }
    rc = CLI_FAIL;
    if (!st && !(st = cli_open_store(c, "predict")))
        goto out;
    struct sl_lab_predict req = {.set_name = set,
                                 .campaign_name = name,
                                 .grid = g,
                                 .thresholds_in = thr,
                                 .nthr = nthr,
                                 .threads = (int)threads,
                                 .friction = from_friction ? &fe : NULL};
    int64_t id;
    struct sl_cell_model *cells = NULL;
    size_t ncells = 0;
    if (sl_lab_predict(st, &req, &id, &e) < 0 ||
        sl_store_cells_model(st, id, &cells, &ncells, &e) < 0) {
        cli_fail("predict", &e);
    } else if (sl_report_model_cells(stdout, cells, ncells, csv) < 0) {
        cli_error("predict", "out of memory");
    } else {
        if (!csv)
            printf("\ncampaign %lld stored in %s%s\n", (long long)id, sl_store_path(st),
                   from_friction ? " (mu_d from the friction tests)" : "");
        rc = CLI_OK;
    }
    free(cells);
    sl_store_close(st);
out:
    free(hpga);
    free(k);
    free(mu);
    free(thr);
    sl_surface_friction_free(&fe);
    return rc;
}
