/* bench_runmodel.c — the model at each run's achieved input (lab/runmodel.h)
 * for 1,000 sixty-second runs at 100 S/s: two solutions a run (friction-test
 * and identified mu_d) by sl_slide_xy on the table's horizontal and measured
 * vertical, one thread. Printed, never asserted.
 *
 * The runs: SIMQKE-like broadband shaking (eight tones of random phase under
 * a 50 s window) at 0.3-0.7 g, the vertical k = 1/3 of it, each with
 * 0.002 g of Gaussian sensor noise as the sim rig adds it.
 * usage: bench_runmodel [runs] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "model/err.h"
#include "model/prng.h"
#include "model/solver.h"
#include "model/units.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    size_t runs = argc > 1 ? (size_t)atol(argv[1]) : 1000, n = 6000;
    double dt = 0.01;
    double *h = malloc(runs * n * sizeof *h), *v = malloc(runs * n * sizeof *v);
    if (!h || !v)
        return 1;
    struct sl_prng g;
    sl_prng_seed(&g, 16, 0);
    for (size_t r = 0; r < runs; r++) {
        double ph[8], peak = 0, hpga = (0.3 + 0.1 * (double)(r % 5)) * SL_G;
        for (int q = 0; q < 8; q++)
            ph[q] = 2 * SL_PI * sl_prng_uniform(&g);
        double *x = h + r * n, *y = v + r * n;
        for (size_t i = 0; i < n; i++) {
            double t = (double)i * dt, w = t > 5 && t < 55 ? sin(SL_PI * (t - 5) / 50) : 0, a = 0;
            for (int q = 0; q < 8; q++)
                a += sin(2 * SL_PI * (0.7 + 0.6 * q) * t + ph[q]) / (1 + 0.3 * q);
            x[i] = w * a;
            peak = fabs(x[i]) > peak ? fabs(x[i]) : peak;
        }
        for (size_t i = 0; i < n; i++) {
            x[i] *= hpga / peak;
            y[i] = x[i] / 3 + 0.002 * SL_G * sl_prng_normal(&g);
            x[i] += 0.002 * SL_G * sl_prng_normal(&g);
        }
    }
    double best = 1e9, slid = 0;
    for (int rep = 0; rep < 5; rep++) {
        double t0 = now();
        slid = 0;
        for (size_t r = 0; r < runs; r++)
            for (int m = 0; m < 2; m++) {
                struct sl_slide_params p = {.mu_s = 0.3, .mu_d = m ? 0.2103 : 0.21, .g = SL_G};
                struct sl_slide_result res;
                struct sl_err e;
                if (sl_slide_xy(h + r * n, v + r * n, n, dt, &p, &res, NULL, &e) < 0) {
                    fprintf(stderr, "run %zu: %s\n", r, e.msg);
                    return 1;
                }
                slid += res.slide_time_s;
            }
        double t = now() - t0;
        best = t < best ? t : best;
    }
    printf("the model at the achieved input: %zu runs of 60 s at 100 S/s, two solutions each "
           "(friction-test and identified mu_d, the vertical measured), one thread: %.3f s "
           "(best of 5; %.2f us a solution, the block sliding %.0f %% of the time)\n",
           runs, best, 1e6 * best / (2.0 * (double)runs),
           100.0 * slid / (2.0 * 60.0 * (double)runs));
    free(h);
    free(v);
    return 0;
}
