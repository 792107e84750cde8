/* cmd_campaigns.c — `shakelab campaigns`: the stored campaigns, and one
 * campaign's cells read back (predict is the only command that solves). */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "model/err.h"
#include "report/tables.h"
#include "report/text.h"
#include "store/campaigns.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab campaigns [--csv]\n"
    "       shakelab campaigns show C [--csv]\n"
    "\n"
    "The stored campaigns: id, name, motion set and its number of motions, where\n"
    "mu_d came from, the grids and when each was made. 'campaigns show C' (an id\n"
    "or a name) prints a campaign's cells as predict did, from the store, without\n"
    "solving anything. --csv: campaign_id,name,motion_set,n_motions,mu_d_source,\n"
    "mu_d,hpga_g,k,n_cells,created_at (grids as JSON arrays); with show:\n"
    "hpga_g,k,mu_d,n_motions,mean_peak_disp_in,mean_acc_at_peak_g,threshold_in,\n"
    "p_exceed.\n";

static int show(const struct cli *c, int argc, char **argv)
{
    int csv = 0;
    const struct cli_opt opts[] = {CLI_OPT("csv", CLI_FLAG, &csv), {0}};
    int next, rc = cli_parse("campaigns show", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next >= argc)
        rc = cli_usage("campaigns show", "give a campaign: its id or name");
    if (rc == CLI_GO_ON && next + 1 < argc)
        rc = cli_usage("campaigns show", "unexpected argument '%s'", argv[next + 1]);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "campaigns show", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    int64_t id = 0;
    struct sl_cell_model *cells = NULL;
    size_t n = 0;
    int found = sl_store_campaign_find(st, argv[next], &id, &e);
    if (found < 0 || (found == 1 && sl_store_cells_model(st, id, &cells, &n, &e) < 0))
        rc = cli_fail("campaigns show", &e);
    else if (found == 0)
        rc = cli_error("campaigns show", "%s: no campaign '%s' ('shakelab campaigns' lists them)",
                       sl_store_path(st), argv[next]);
    else if (!csv && printf("campaign %lld\n", (long long)id) < 0)
        rc = CLI_FAIL;
    else if (sl_report_model_cells(stdout, cells, n, csv) < 0)
        rc = cli_error("campaigns show", "out of memory");
    else
        rc = CLI_OK;
    free(cells);
    sl_store_close(st);
    return rc;
}

int cmd_campaigns(const struct cli *c, int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "show"))
        return show(c, argc - 1, argv + 1);
    int csv = 0;
    const struct cli_opt opts[] = {CLI_OPT("csv", CLI_FLAG, &csv), {0}};
    int next, rc = cli_parse("campaigns", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next != argc)
        rc = cli_usage("campaigns", "unexpected argument '%s' (campaigns show C)", argv[next]);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "campaigns", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_campaign_row *rows;
    size_t n;
    rc = sl_store_campaigns_list(st, &rows, &n, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("campaigns", &e);
    if (csv)
        printf("campaign_id,name,motion_set,n_motions,mu_d_source,mu_d,hpga_g,k,n_cells,"
               "created_at\n");
    else
        printf("%-4s %-20s %-14s %9s %-8s %-18s %s\n", "id", "name", "motion_set", "n_motions",
               "mu_d_src", "mu_d", "created_at");
    for (size_t i = 0; i < n; i++) {
        const struct sl_campaign_row *r = &rows[i];
        if (csv) {
            printf("%lld,", (long long)r->campaign_id);
            sl_csv_text(stdout, r->name);
            putchar(',');
            sl_csv_text(stdout, r->set_name);
            printf(",%lld,%s,", (long long)r->n_motions, r->mu_d_source);
            sl_csv_text(stdout, r->mu_d_grid);
            putchar(',');
            sl_csv_text(stdout, r->hpga_grid_g);
            putchar(',');
            sl_csv_text(stdout, r->k_grid);
            printf(",%lld,%s\n", (long long)r->n_cells, r->created_at);
        } else {
            char name[21], set[15], mu[19];
            printf("%-4lld %-20s %-14s %9lld %-8s %-18s %.19s\n", (long long)r->campaign_id,
                   sl_text_shown(r->name, name, sizeof name),
                   sl_text_shown(r->set_name, set, sizeof set), (long long)r->n_motions,
                   r->mu_d_source, sl_text_shown(r->mu_d_grid, mu, sizeof mu), r->created_at);
        }
    }
    sl_campaign_rows_free(rows, n);
    return CLI_OK;
}
