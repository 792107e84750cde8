/* bench_drive.c — a drive file for a 60 s record at 100 S/s: made (baseline
 * correction, scaling, integration) and checked against a table's limits,
 * at the record's rate and resampled to 1024 S/s, and written as CSV and
 * WAV. Prints the median of many repetitions. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "formats/table.h"
#include "lab/drivefiles.h"
#include "model/err.h"
#include "model/units.h"
#include "store/motions.h"
#include "store/plans.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    return v[n / 2];
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "/tmp";
    enum { N = 6001, REPS = 101 };
    static double acc[N];
    for (int i = 0; i < N; i++) { /* a broadband motion with a drift */
        double t = i * 0.01;
        acc[i] = 0.02 + exp(-0.1 * (t - 15) * (t - 15) / 25) *
                            (sin(2 * SL_PI * 1.1 * t) + 0.6 * sin(2 * SL_PI * 3.7 * t + 1) +
                             0.3 * sin(2 * SL_PI * 9.3 * t + 2));
    }
    struct sl_motion mo = {.name = "bench", .dt_s = 0.01, .n = N, .acc_ms2 = acc};
    struct sl_plan_run_state r = {
        .plan_run_id = 17, .record = "bench", .hpga_g = 0.7, .k = 0.5, .rep = 1};
    struct sl_table t100 = {.stroke_m = 1,
                            .velocity_ms = 2,
                            .acceleration_ms2 = 2 * SL_G,
                            .payload_kg = 2000,
                            .rate_hz = 100};
    struct sl_table t1024 = t100;
    t1024.rate_hz = 1024;
    struct sl_err e;
    const struct sl_table *tables[] = {&t100, &t1024};
    for (int k = 0; k < 2; k++) {
        struct sl_lab_drive_opts o = {.table = tables[k], .taper_s = 1.0, .mass_kg = NAN};
        double make[REPS], write[REPS];
        for (int i = 0; i < REPS; i++) {
            struct sl_lab_drive_made m;
            double t0 = now();
            if (sl_lab_drive_make(&mo, &r, &o, &m, &e) < 0) {
                fprintf(stderr, "bench_drive: %s\n", e.msg);
                return 1;
            }
            double t1 = now();
            char csv[4096], wav[4096];
            snprintf(csv, sizeof csv, "%s/bench-drive.csv", dir);
            snprintf(wav, sizeof wav, "%s/bench-drive.wav", dir);
            struct sl_drive_meta meta = {.plan = "bench",
                                         .plan_run_id = 17,
                                         .record = "bench",
                                         .hpga_g = 0.7,
                                         .k = 0.5,
                                         .rep = 1,
                                         .method = SL_BASELINE_METHOD,
                                         .taper_s = 1.0};
            if (sl_drivefile_write(csv, wav, &meta, &m.s, &e) < 0) {
                fprintf(stderr, "bench_drive: %s\n", e.msg);
                return 1;
            }
            double t2 = now();
            make[i] = t1 - t0;
            write[i] = t2 - t1;
            sl_lab_drive_made_free(&m);
        }
        printf("drive file for a 60 s record at 100 S/s, played at %g S/s: made and checked "
               "against the limits %.2f ms, CSV and WAV written %.2f ms, together %.2f ms "
               "(medians of %d)\n",
               tables[k]->rate_hz, 1e3 * median(make, REPS), 1e3 * median(write, REPS),
               1e3 * (median(make, REPS) + median(write, REPS)), REPS);
    }
    return 0;
}
