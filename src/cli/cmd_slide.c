/* cmd_slide.c — `shakelab slide FILE`: one record through the exact solver. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "formats/record.h"
#include "model/err.h"
#include "model/solver.h"
#include "model/units.h"

static const char help[] =
    "usage: shakelab slide FILE --mu-d M [--mu-s M] [--k K] [--hpga G] [--dt S]\n"
    "                      [--unit g|m/s2] [--b-over-h X] [--history CSV] [--csv]\n"
    "\n"
    "Solves eq. 2.14 exactly for the record in FILE (PEER AT2, one value per line\n"
    "with --dt, or time,acceleration columns). Without --hpga the record is used\n"
    "as it is; with it, it is scaled so that its peak is HPGA (g). The vertical is\n"
    "k times the horizontal. mu_s defaults to mu_d. --b-over-h checks Table 1.1\n"
    "(rocking). --history writes time_s,floor_acc_ms2,block_abs_acc_ms2,\n"
    "rel_disp_m,rel_vel_ms for every sample.\n"
    "\n"
    "Prints peak_disp_in,acc_at_peak_g,residual_disp_in,slide_time_s.\n";

int cmd_slide(const struct cli *c, int argc, char **argv)
{
    (void)c;
    static const struct option opts[] = {
        {"mu-d", required_argument, 0, 'd'},
        {"mu-s", required_argument, 0, 's'},
        {"k", required_argument, 0, 'k'},
        {"hpga", required_argument, 0, 'H'},
        {"dt", required_argument, 0, 't'},
        {"unit", required_argument, 0, 'u'},
        {"b-over-h", required_argument, 0, 'b'},
        {"history", required_argument, 0, 'y'},
        {"csv", no_argument, 0, 'c'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    double mu_d = NAN, mu_s = NAN, k = 0.0, hpga = NAN, dt = 0.0, boh = INFINITY;
    const char *unit = "g", *history = NULL;
    int csv = 0, dt_given = 0, o;
    struct sl_err e;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case 'd':
            bad = cli_double(optarg, "--mu-d", &mu_d, &e);
            break;
        case 's':
            bad = cli_double(optarg, "--mu-s", &mu_s, &e);
            break;
        case 'k':
            bad = cli_fraction(optarg, "--k", &k, &e);
            break;
        case 'H':
            bad = cli_double(optarg, "--hpga", &hpga, &e);
            break;
        case 't':
            bad = cli_double(optarg, "--dt", &dt, &e), dt_given = 1;
            break;
        case 'b':
            bad = cli_double(optarg, "--b-over-h", &boh, &e);
            break;
        case 'u':
            unit = optarg;
            break;
        case 'y':
            history = optarg;
            break;
        case 'c':
            csv = 1;
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("slide", "bad option");
        }
        if (bad)
            return cli_usage("slide", "%s", e.msg);
    }
    if (optind != argc - 1)
        return cli_usage("slide", "give exactly one record FILE");
    if (isnan(mu_d))
        return cli_usage("slide", "--mu-d is required");
    if (isnan(mu_s))
        mu_s = mu_d;
    if (!isnan(hpga) && !(hpga > 0))
        return cli_usage("slide", "--hpga must be > 0 (got %g)", hpga);
    if (dt_given && !(dt > 0))
        return cli_usage("slide", "--dt must be > 0 (got %g)", dt);
    struct sl_slide_params p = {.mu_s = mu_s, .mu_d = mu_d, .k = k, .g = SL_G};
    if (sl_slide_params_check(&p, &e) < 0)
        return cli_usage("slide", "%s", e.msg);
    if (!(boh > 0))
        return cli_usage("slide", "--b-over-h must be > 0");
    struct sl_record r;
    if (sl_record_read(argv[optind], dt > 0 ? dt : -1.0, unit, &r, &e) < 0)
        return cli_fail("slide", &e);
    double peak = 0;
    for (size_t i = 0; i < r.n; i++)
        peak = fabs(r.acc_ms2[i]) > peak ? fabs(r.acc_ms2[i]) : peak;
    if (!isnan(hpga) && !(peak > 0)) {
        sl_record_free(&r);
        return cli_error("slide", "%s: the record is all zero, it cannot be scaled", argv[optind]);
    }
    double scale = isnan(hpga) ? 1.0 : hpga * SL_G / peak;
    int mt = sl_motion_type(r.acc_ms2, r.n, scale, mu_s, k, SL_G, boh);
    if (mt & SL_MOTION_JUMP)
        fprintf(stderr, "shakelab: slide: warning: g + k xg'' < 0 somewhere: the block would "
                        "jump (Table 1.1); pure sliding does not hold\n");
    if (mt & SL_MOTION_ROCK)
        fprintf(stderr, "shakelab: slide: warning: |xg''| > (b/h)(g + k xg'') somewhere: "
                        "rocking can start (Table 1.1); pure sliding does not hold\n");
    struct sl_slide_history h = {0};
    if (history) {
        h.x_m = malloc(r.n * sizeof(double));
        h.v_ms = malloc(r.n * sizeof(double));
        h.abs_acc_ms2 = malloc(r.n * sizeof(double));
        if (!h.x_m || !h.v_ms || !h.abs_acc_ms2) {
            sl_err_set(&e, "out of memory");
            goto fail;
        }
    }
    struct sl_slide_result res;
    if (sl_slide(r.acc_ms2, r.n, r.dt_s, scale, &p, &res, history ? &h : NULL, &e) < 0)
        goto fail;
    if (history) {
        FILE *f = fopen(history, "w");
        if (!f) {
            sl_err_set(&e, "%s: cannot write", history);
            goto fail;
        }
        fprintf(f, "time_s,floor_acc_ms2,block_abs_acc_ms2,rel_disp_m,rel_vel_ms\n");
        for (size_t i = 0; i < r.n; i++)
            fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g\n", i * r.dt_s, scale * r.acc_ms2[i],
                    h.abs_acc_ms2[i], h.x_m[i], h.v_ms[i]);
        if (fclose(f) != 0) {
            sl_err_set(&e, "%s: write failed", history);
            goto fail;
        }
    }
    double pin = res.peak_disp_m / SL_M_PER_IN, acc = res.acc_at_peak_ms2 / SL_G;
    double rin = res.residual_disp_m / SL_M_PER_IN;
    if (csv) {
        printf("peak_disp_in,acc_at_peak_g,residual_disp_in,slide_time_s\n");
        printf("%.6f,%.6f,%.6f,%.4f\n", pin, acc, rin, res.slide_time_s);
    } else {
        printf("record            %s (%zu samples, dt %g s, peak %.4f g)\n", argv[optind], r.n,
               r.dt_s, scale * peak / SL_G);
        printf("mu_d, mu_s, k     %g, %g, %g\n", mu_d, mu_s, k);
        printf("peak displacement %.6f in (%.3f cm)\n", pin, res.peak_disp_m * 100);
        printf("accel at the peak %.6f g\n", acc);
        printf("residual          %.6f in\n", rin);
        printf("time sliding      %.4f s\n", res.slide_time_s);
    }
    free(h.x_m);
    free(h.v_ms);
    free(h.abs_acc_ms2);
    sl_record_free(&r);
    return CLI_OK;
fail:
    free(h.x_m);
    free(h.v_ms);
    free(h.abs_acc_ms2);
    sl_record_free(&r);
    return cli_fail("slide", &e);
}
