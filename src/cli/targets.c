/* targets.c — a run's targets checked and matched (see targets.h). */
#include "targets.h"

#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "lab/record.h"
#include "model/campaign.h"
#include "model/err.h"
#include "report/tables.h"

int cli_target_plausible(const char *cmd, const char *what, double hpga_g, int high_g)
{
    if (isnan(hpga_g) || hpga_g <= SL_HPGA_PLAUSIBLE_G || high_g)
        return CLI_OK;
    return cli_usage(cmd,
                     "%s: %g g is above %g g, more than any shaking table gives: was it m/s² "
                     "(%.3g g)? Give --high-g if it is meant",
                     what, hpga_g, SL_HPGA_PLAUSIBLE_G, hpga_g / 9.80665);
}

int cli_targets_match(const char *cmd, struct sl_store *st, double *hpga_g, double *k)
{
    double h0 = *hpga_g, k0 = *k;
    int changed = 0;
    struct sl_err e;
    if (sl_lab_match_targets(st, hpga_g, k, &changed, &e) < 0)
        return cli_fail(cmd, &e);
    char kb[32];
    if (changed & 1)
        fprintf(stderr, "shakelab: %s: --hpga %g taken as the grid value %.12g g (within %g %%)\n",
                cmd, h0, *hpga_g, 100 * SL_GRID_MATCH_REL);
    if (changed & 2)
        fprintf(stderr, "shakelab: %s: --k %g taken as the grid value %s (%.12g; within %g %%)\n",
                cmd, k0, sl_report_k_label(*k, kb, sizeof kb), *k, 100 * SL_GRID_MATCH_REL);
    return CLI_OK;
}
