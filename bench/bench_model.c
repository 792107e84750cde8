/* bench_model.c — speed of the numeric core, printed, never asserted.
 *
 *   solver: the report's whole grid, 90 motions x 8 HPGA x 4 k x 5 mu_d
 *           = 14,400 solutions of 1,001 samples, on all cores
 *   simqke: 90 motions with 6 matching cycles, on all cores
 *
 * usage: bench_model [solver|simqke|all] [threads] [repeats] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "model/campaign.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "model/units.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    const char *what = argc > 1 ? argv[1] : "all";
    long nproc = sysconf(_SC_NPROCESSORS_ONLN);
    int threads = argc > 2 ? atoi(argv[2]) : (int)(nproc > 0 ? nproc : 1);
    int reps = argc > 3 ? atoi(argv[3]) : 5;
    struct sl_nehrp d;
    struct sl_err e;
    sl_nehrp_init(&d, 'D', 3.0, 1.0, &e);
    struct sl_simqke_opts o;
    sl_simqke_defaults(&o);
    struct sl_simqke_plan *p = sl_simqke_plan_new(&o, sl_nehrp_target_ms2, &d, &e);
    size_t n = sl_simqke_nsamples(p), nm = 90;
    double *acc = malloc(nm * n * sizeof *acc);
    double best = 1e9;
    for (int r = 0; r < reps; r++) {
        double t0 = now();
        if (sl_simqke_generate(p, 1, 0, nm, threads, acc, &e) < 0) {
            fprintf(stderr, "%s\n", e.msg);
            return 1;
        }
        double t = now() - t0;
        best = t < best ? t : best;
    }
    if (!strcmp(what, "simqke") || !strcmp(what, "all"))
        printf("simqke: 90 motions x 6 cycles, %d threads: %.4f s (best of %d)\n", threads, best,
               reps);
    if (!strcmp(what, "solver") || !strcmp(what, "all")) {
        static const double hpga[] = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
        static const double k[] = {0.0, 0.25, 1.0 / 3.0, 0.5};
        static const double mu[] = {0.1, 0.2, 0.21, 0.3, 0.4};
        struct sl_grid g = {hpga, 8, k, 4, mu, 5, 0.0, 0.0, NULL};
        struct sl_motion_ref m[90];
        for (size_t i = 0; i < nm; i++)
            m[i] = (struct sl_motion_ref){acc + i * n, n, o.dt_s};
        struct sl_prediction *out = malloc(sl_grid_size(&g, nm) * sizeof *out);
        best = 1e9;
        for (int r = 0; r < reps; r++) {
            double t0 = now();
            if (sl_campaign_run(m, nm, &g, threads, out, &e) < 0) {
                fprintf(stderr, "%s\n", e.msg);
                return 1;
            }
            double t = now() - t0;
            best = t < best ? t : best;
        }
        double steps = (double)sl_grid_size(&g, nm) * (n - 1);
        printf("solver: 14,400 solutions x 1,000 steps, %d threads: %.4f s (best of %d), "
               "%.3g sample-steps/s\n",
               threads, best, reps, steps / best);
        free(out);
    }
    free(acc);
    sl_simqke_plan_free(p);
    return 0;
}
