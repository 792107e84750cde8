/* test_paper.c — the report's analytical campaign reproduced: 90 SIMQKE
 * motions on the NEHRP target, HPGA 0.3-1.0 g, k = 0, 1/4, 1/3, 1/2,
 * mu_d = 0.1, 0.2, 0.21, 0.3, 0.4, against Tables 2.4-2.11, 3.3 and 3.5
 * (../shared/paper, OCR-checked). Skips (77) when ../shared is absent.
 *
 * Agreement asked for, per seed: where the report's mean exceeds 0.1 in, the
 * median ratio ours/report in [0.89, 1.07] and every ratio in [0.77, 1.35];
 * smaller means within 0.035 in; probabilities within 0.25 per cell and
 * 0.023 on average; cells where nothing can slide exactly zero.
 *
 * The bands are what the reproduction achieves over seeds 1-8 (measured with
 * this campaign, 90 motions per seed), widened by a margin of about one
 * seed-to-seed standard deviation so that another seed passes too:
 *   seed            1      2      3      4      5      6      7      8
 *   median ratio  1.039  0.941  0.918  1.008  0.990  1.009  1.004  0.922
 *   min ratio     0.907  0.826  0.836  0.905  0.876  0.819  0.877  0.798
 *   max ratio     1.306  1.181  1.173  1.291  1.314  1.297  1.281  1.180
 *   small |d| in  0.016  0.024  0.019  0.019  0.019  0.028  0.019  0.017
 *   max |dp|      0.222  0.211  0.189  0.144  0.233  0.189  0.211  0.211
 *   mean |dp|     0.015  0.014  0.016  0.013  0.013  0.015  0.013  0.020
 * Median 0.918-1.039 (sd 0.045) -> [0.89, 1.07]; ratios 0.798-1.314 ->
 * [0.77, 1.35]; small cells 0.028 -> 0.035; max |dp| 0.233 -> 0.25 (as
 * before); mean |dp| 0.020 -> 0.023. Before: [0.85, 1.15], [0.70, 1.45],
 * 0.05, 0.25, 0.03. Seeds 1 and 2 run here (the run time of two campaigns). */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/campaign.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "model/units.h"

#define NH 8
#define NK 4
#define NMU 5
#define NT 8
#define NM 90

static const double hpga[NH] = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
static const double kv[NK] = {0.0, 0.25, 1.0 / 3.0, 0.5};
static const double mus[NMU] = {0.1, 0.2, 0.21, 0.3, 0.4};
static const double thr_in[NT] = {0.1, 0.2, 0.5, 0.75, 1.0, 2.0, 2.5, 3.0};

/* report values, NAN where the OCR left the cell blank */
static double rep_mean[NMU][NH][NK], rep_p[NMU][NH][NK][NT];

static int idx_of(const double *v, int n, double x)
{
    for (int i = 0; i < n; i++)
        if (fabs(v[i] - x) < 1e-4)
            return i;
    return -1;
}

/* Fields of one CSV line (no quoting needed in these files). */
static int split(char *line, char **f, int max)
{
    int n = 0;
    char *s = line;
    while (n < max) {
        f[n++] = s;
        char *c = strchr(s, ',');
        if (!c)
            break;
        *c = 0;
        s = c + 1;
    }
    s = f[n - 1];
    s[strcspn(s, "\r\n")] = 0;
    return n;
}

static int load(const char *dir)
{
    char path[4096], line[512];
    for (int u = 0; u < NMU; u++)
        for (int h = 0; h < NH; h++)
            for (int k = 0; k < NK; k++) {
                rep_mean[u][h][k] = NAN;
                for (int t = 0; t < NT; t++)
                    rep_p[u][h][k][t] = NAN;
            }
    snprintf(path, sizeof path, "%s/paper/analytical_averages.csv", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    while (fgets(line, sizeof line, f)) {
        char *c[8];
        /* table,quantity,mu_d,k,k_value,hpga,value */
        if (split(line, c, 8) != 7 || strcmp(c[1], "avg_peak_disp_in") || !*c[6])
            continue;
        int u = idx_of(mus, NMU, atof(c[2])), k = idx_of(kv, NK, atof(c[4]));
        int h = idx_of(hpga, NH, atof(c[5]));
        if (u >= 0 && k >= 0 && h >= 0)
            rep_mean[u][h][k] = atof(c[6]);
    }
    fclose(f);
    snprintf(path, sizeof path, "%s/paper/analytical_probabilities.csv", dir);
    if (!(f = fopen(path, "r")))
        return -1;
    while (fgets(line, sizeof line, f)) {
        char *c[9];
        /* table,source,mu_d,k,k_value,hpga,threshold_in,value */
        if (split(line, c, 9) != 8 || strcmp(c[1], "analytical") || !*c[7])
            continue;
        int u = idx_of(mus, NMU, atof(c[2])), k = idx_of(kv, NK, atof(c[4]));
        int h = idx_of(hpga, NH, atof(c[5])), t = idx_of(thr_in, NT, atof(c[6]));
        if (u >= 0 && k >= 0 && h >= 0 && t >= 0)
            rep_p[u][h][k][t] = atof(c[7]);
    }
    fclose(f);
    return 0;
}

static double target(double T, const void *ctx)
{
    return sl_nehrp_sa_g(ctx, T) * SL_G;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void campaign(unsigned seed)
{
    struct sl_nehrp d;
    struct sl_err e;
    CHECK(sl_nehrp_init(&d, 'D', 3.0, 1.0, &e) == 0);
    struct sl_simqke_opts o;
    sl_simqke_defaults(&o);
    struct sl_simqke_plan *p = sl_simqke_plan_new(&o, target, &d, &e);
    struct sl_simqke_work *w = sl_simqke_work_new(p);
    size_t n = sl_simqke_nsamples(p);
    double *acc = malloc(NM * n * sizeof *acc);
    struct sl_motion_ref m[NM];
    for (int i = 0; i < NM; i++) {
        CHECK(sl_simqke_motion(p, w, seed, i, acc + i * n, &e) == 0);
        m[i] = (struct sl_motion_ref){acc + i * n, n, o.dt_s};
    }
    struct sl_grid g = {hpga, NH, kv, NK, mus, NMU, 0.0, 0.0, NULL};
    struct sl_prediction *out = malloc(sl_grid_size(&g, NM) * sizeof *out);
    CHECK(sl_campaign_run(m, NM, &g, 2, out, &e) == 0);
    /* the same bits with one thread, and with five in the background read
     * cell by cell as they come (as the store writes them) */
    size_t size = sl_grid_size(&g, NM) * sizeof *out;
    struct sl_prediction *one = malloc(size), *bg = calloc(1, size);
    CHECK(sl_campaign_run(m, NM, &g, 1, one, &e) == 0);
    CHECK(memcmp(one, out, size) == 0);
    struct sl_campaign_solve *c = sl_campaign_solve_start(m, NM, &g, 5, bg, &e);
    CHECK(c != NULL);
    size_t ncell = NMU * NH * NK, have = 0, calls = 0;
    while (c && have < ncell) {
        size_t got = sl_campaign_solve_wait(c, have + 1);
        CHECK(got > have && got <= ncell);
        for (; have < got; have++) /* cell `have` is complete: every motion */
            for (int im = 0; im < NM; im++)
                CHECK(memcmp(&bg[im * ncell + have], &out[im * ncell + have], sizeof *bg) == 0);
        calls++;
    }
    CHECK(have == ncell && calls >= 1);
    sl_campaign_solve_end(c);
    /* stopped early, it leaves what it had not begun */
    c = sl_campaign_solve_start(m, NM, &g, 2, bg, &e);
    CHECK(c != NULL && sl_campaign_solve_wait(c, 1) >= 1);
    sl_campaign_solve_end(c);
    free(one);
    free(bg);
    double thr_m[NT];
    for (int t = 0; t < NT; t++)
        thr_m[t] = thr_in[t] * SL_M_PER_IN;
    static struct sl_cell cells[NMU * NH * NK];
    static size_t counts[NMU * NH * NK][NT];
    for (int c = 0; c < NMU * NH * NK; c++)
        cells[c].n_exceed = counts[c];
    sl_campaign_cells(out, NM, &g, thr_m, NT, cells);

    double ratios[NMU * NH * NK], rmin = INFINITY, rmax = 0, small = 0, pmax = 0, psum = 0;
    int nr = 0, np = 0, nzero = 0;
    for (int u = 0; u < NMU; u++)
        for (int h = 0; h < NH; h++)
            for (int k = 0; k < NK; k++) {
                struct sl_cell *c = &cells[(u * NH + h) * NK + k];
                double ours = c->mean_peak_disp_m / SL_M_PER_IN, rep = rep_mean[u][h][k];
                if (k == 0 && hpga[h] <= mus[u] + 1e-12) {
                    CHECK(ours == 0.0); /* nothing can slide */
                    nzero++;
                }
                if (!isnan(rep)) {
                    if (rep > 0.1) {
                        double r = ours / rep;
                        ratios[nr++] = r;
                        rmin = fmin(rmin, r);
                        rmax = fmax(rmax, r);
                        if (r < 0.77 || r > 1.35)
                            fprintf(stderr, "seed %u mu %.2f hpga %.1f k %.3f: %.4f vs %.4f\n",
                                    seed, mus[u], hpga[h], kv[k], ours, rep);
                    } else {
                        small = fmax(small, fabs(ours - rep));
                    }
                }
                for (int t = 0; t < NT; t++) {
                    double rp = rep_p[u][h][k][t];
                    if (isnan(rp))
                        continue;
                    double dp = fabs((double)c->n_exceed[t] / c->n - rp);
                    pmax = fmax(pmax, dp);
                    psum += dp;
                    np++;
                }
            }
    qsort(ratios, nr, sizeof *ratios, cmp_d);
    double med = nr % 2 ? ratios[nr / 2] : 0.5 * (ratios[nr / 2 - 1] + ratios[nr / 2]);
    printf("seed %u: %d mean cells > 0.1 in: median ratio %.3f, range [%.3f, %.3f]; "
           "smaller cells within %.4f in; %d probabilities: max |dp| %.3f, mean |dp| %.4f; "
           "%d no-slide cells exactly 0\n",
           seed, nr, med, rmin, rmax, small, np, pmax, psum / np, nzero);
    CHECK(nr > 100 && np > 1000);
    CHECK(med >= 0.89 && med <= 1.07);
    CHECK(rmin >= 0.77 && rmax <= 1.35);
    CHECK(small <= 0.035);
    CHECK(pmax <= 0.25);
    CHECK(psum / np <= 0.023);
    free(out);
    free(acc);
    sl_simqke_work_free(w);
    sl_simqke_plan_free(p);
}

int main(void)
{
    const char *dir = getenv("SHAKELAB_SHARED");
    if (!dir || load(dir) < 0) {
        printf("test_paper: ../shared/paper not found, skipped\n");
        return 77;
    }
    campaign(1);
    campaign(2);
    return check_done("test_paper");
}
