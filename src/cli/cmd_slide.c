/* cmd_slide.c — `shakelab slide FILE`: one record through the exact solver. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "targets.h"
#include "lab/slide.h"
#include "model/err.h"
#include "model/units.h"

static const char help[] =
    "usage: shakelab slide FILE --mu-d M [--mu-s M] [--k K] [--hpga G] [--dt S]\n"
    "                      [--unit g|m/s2] [--b-over-h X] [--history CSV] [--high-g]\n"
    "                      [--one-way --ky G [--inverse]] [--slope-deg A]\n"
    "                      [--vertical FILE] [--csv [--digits N]]\n"
    "\n"
    "Solves eq. 2.14 exactly for the record in FILE (PEER AT2, one value per line\n"
    "with --dt, or time,acceleration columns). Without --hpga the record is used\n"
    "as it is; with it, it is scaled so that its peak is HPGA (g). The vertical is\n"
    "k times the horizontal, or (--vertical FILE) the floor's vertical as\n"
    "recorded, a record of the same layout and samples scaled with the\n"
    "horizontal. mu_s defaults to mu_d. --b-over-h checks Table 1.1\n"
    "(rocking). --history writes time_s,floor_acc_g,block_abs_acc_g,\n"
    "rel_disp_in,rel_vel_in_s for every sample. A peak above 2.5 g (an HPGA, or\n"
    "the record's own) needs --high-g: was the record in m/s2 (--unit m/s2)?\n"
    "\n"
    "--one-way: Newmark's rigid block (USGS SLAMMER's rigid analysis): it yields\n"
    "at --ky G and slides one way only, so peak_disp_in is the one-way\n"
    "displacement; --inverse turns the record over. --slope-deg A: a floor\n"
    "sloped at A degrees along the motion (the block yields at (mu_s cos A -\n"
    "sin A) g down the slope, (mu_s cos A + sin A) g up it; the normal force\n"
    "g cos A + k a).\n"
    "\n"
    "Prints peak_disp_in,acc_at_peak_g,residual_disp_in,slide_time_s; --digits N\n"
    "gives the CSV's numbers to N significant digits (1-17).\n";

int cmd_slide(const struct cli *c, int argc, char **argv)
{
    (void)c;
    double mu_d = NAN, mu_s = NAN, k = 0.0, hpga = NAN, dt = NAN, boh = INFINITY;
    const char *unit = NULL, *history = NULL, *vertical = NULL;
    long digits = 0;
    int csv = 0, high_g = 0, one_way = 0, inverse = 0;
    double ky = NAN, slope_deg = 0.0;
    const struct cli_opt opts[] = {
        CLI_OPT_IN("mu-d", CLI_DOUBLE, &mu_d, &cli_mu_d),
        CLI_OPT_IN("mu-s", CLI_DOUBLE, &mu_s, &cli_mu_s),
        CLI_OPT_IN("k", CLI_FRACTION, &k, &cli_k),
        CLI_OPT_IN("hpga", CLI_DOUBLE, &hpga, &cli_hpga),
        CLI_OPT("dt", CLI_DOUBLE, &dt),
        CLI_OPT("unit", CLI_STRING, &unit),
        CLI_OPT("b-over-h", CLI_DOUBLE, &boh),
        CLI_OPT("history", CLI_STRING, &history),
        CLI_OPT("csv", CLI_FLAG, &csv),
        CLI_OPT("high-g", CLI_FLAG, &high_g),
        CLI_OPT("one-way", CLI_FLAG, &one_way),
        CLI_OPT_IN("ky", CLI_DOUBLE, &ky, &cli_mu_d),
        CLI_OPT("inverse", CLI_FLAG, &inverse),
        CLI_OPT("slope-deg", CLI_DOUBLE, &slope_deg),
        CLI_OPT("vertical", CLI_STRING, &vertical),
        CLI_OPT_INT("digits", &digits, 1, 17),
        {0},
    };
    int next, rc = cli_parse("slide", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next != argc - 1)
        return cli_usage("slide", "give exactly one record FILE");
    if (!isnan(ky) && !one_way)
        return cli_usage("slide", "--ky is the yield acceleration of --one-way");
    if (one_way && isnan(ky) && isnan(mu_d))
        return cli_usage("slide", "--one-way needs --ky G (or --mu-d)");
    if (one_way && !isnan(ky)) {
        if (!isnan(mu_d) || !isnan(mu_s))
            return cli_usage("slide", "--ky sets mu_s and mu_d: give one or the other");
        mu_d = mu_s = ky;
    }
    if (isnan(mu_d))
        return cli_usage("slide", "--mu-d is required");
    if (vertical && k != 0.0)
        return cli_usage("slide", "--vertical is the vertical as recorded: --k is for the "
                                  "vertical k times the horizontal, give one or the other");
    if (digits != 0 && !csv)
        return cli_usage("slide", "--digits N is for --csv");
    if (isnan(mu_s))
        mu_s = mu_d;
    if (!isnan(dt) && !(dt > 0))
        return cli_usage("slide", "--dt must be > 0 (got %g)", dt);
    if ((rc = cli_target_plausible("slide", "--hpga", hpga, high_g)) != CLI_OK)
        return rc;
    struct sl_lab_slide s = {.record = argv[next],
                             .dt_s = dt,
                             .unit = unit,
                             .hpga_g = hpga,
                             .p = {.mu_s = mu_s,
                                   .mu_d = mu_d,
                                   .k = k,
                                   .g = SL_G,
                                   .one_way = one_way,
                                   .slope_rad = slope_deg * SL_PI / 180.0},
                             .inverse = inverse,
                             .b_over_h = boh,
                             .history_csv = history,
                             .vertical = vertical};
    struct sl_err e;
    if (sl_slide_params_check(&s.p, &e) < 0)
        return cli_usage("slide", "%s", e.msg);
    if (!(boh > 0))
        return cli_usage("slide", "--b-over-h must be > 0");
    struct sl_lab_slid out;
    rc = sl_lab_slide(&s, &out, &e);
    /* (a normal force that vanishes is refused by the solver, naming when) */
    if (rc == 0 && (out.motion & SL_MOTION_ROCK))
        fprintf(stderr, "shakelab: slide: warning: |xg''| > (b/h)(g + k xg'') somewhere: "
                        "rocking can start (Table 1.1); pure sliding does not hold\n");
    if (rc < 0)
        return cli_fail("slide", &e);
    if (isnan(hpga) &&
        (rc = cli_target_plausible("slide", "the record's peak", out.peak_g, high_g)) != CLI_OK)
        return rc;
    const struct sl_slide_result *r = &out.r;
    double pin = r->peak_disp_m / SL_M_PER_IN, acc = r->acc_at_peak_ms2 / SL_G;
    double rin = r->residual_disp_m / SL_M_PER_IN;
    if (csv) {
        printf("peak_disp_in,acc_at_peak_g,residual_disp_in,slide_time_s\n");
        if (digits)
            printf("%.*g,%.*g,%.*g,%.*g\n", (int)digits, pin, (int)digits, acc, (int)digits, rin,
                   (int)digits, r->slide_time_s);
        else
            printf("%.6f,%.6f,%.6f,%.4f\n", pin, acc, rin, r->slide_time_s);
    } else {
        printf("record            %s (%zu samples, dt %g s, peak %.4f g)\n", argv[next], out.n,
               out.dt_s, out.peak_g);
        if (vertical)
            printf("mu_d, mu_s        %g, %g (vertical %s)\n", mu_d, mu_s, vertical);
        else
            printf("mu_d, mu_s, k     %g, %g, %g\n", mu_d, mu_s, k);
        printf("peak displacement %.6f in (%.3f cm)\n", pin, r->peak_disp_m * 100);
        printf("accel at the peak %.6f g\n", acc);
        printf("residual          %.6f in\n", rin);
        printf("time sliding      %.4f s\n", r->slide_time_s);
    }
    return CLI_OK;
}
