/* test_spectrum.c — Nigam-Jennings against the closed-form ramp response,
 * and the NEHRP 1997 procedure against its tables and the report's case. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/spectrum.h"
#include "model/units.h"

static void ramp(void)
{
    /* ag = t (m/s²): u(1 s) = -0.00631327125956566 m for T = 0.5 s, zeta 0.05 */
    enum { N = 101 };
    double a[N], u[N];
    for (int i = 0; i < N; i++)
        a[i] = 0.01 * i;
    struct sl_err e;
    CHECK(sl_sdof_response(a, N, 0.01, 0.5, 0.05, u, &e) == 0);
    CHECK_REL(u[N - 1], -0.00631327125956566, 1e-12);
    /* the spectrum's sub-steps do not change an exact recurrence */
    double T = 0.05, psa, sd;
    CHECK(sl_response_spectrum(a, N, 0.01, &T, 1, 0.05, 0.0, &psa, &sd, &e) == 0);
    /* long after the transient, u -> -(t - 2 zeta / w) / w^2, closed form; the
     * transient left at t = 1 s is below exp(-zeta w t) = 2e-3 of 2 zeta / w^3 */
    double w = 2 * SL_PI / T;
    CHECK_REL(sd, (1.0 - 2 * 0.05 / w) / (w * w), 2e-5);
    CHECK_REL(psa, w * w * sd, 1e-15);
}

static void harmonic_resonance(void)
{
    /* undamped-free steady state: ag = A sin(W t) far from resonance with
     * zeta = 0.02 reaches amplitude A / (w^2 sqrt((1-b^2)^2 + (2 zeta b)^2)) */
    enum { N = 60001 };
    static double a[N];
    double T = 1.0, w = 2 * SL_PI / T, W = 0.5 * w, zeta = 0.02, dt = 0.002;
    for (int i = 0; i < N; i++)
        a[i] = sin(W * i * dt);
    static double u[N];
    struct sl_err e;
    CHECK(sl_sdof_response(a, N, dt, T, zeta, u, &e) == 0);
    double b = W / w, want = 1.0 / (w * w * sqrt(pow(1 - b * b, 2) + pow(2 * zeta * b, 2)));
    double peak = 0;
    for (int i = N - 5000; i < N; i++)
        peak = fabs(u[i]) > peak ? fabs(u[i]) : peak;
    CHECK_REL(peak, want, 1e-4); /* the sampled peak of a 4 s sine at dt 2 ms */
}

static void nehrp(void)
{
    struct sl_nehrp d;
    struct sl_err e;
    /* the report's case: class D, Ss = 3, S1 = 1 */
    CHECK(sl_nehrp_init(&d, 'D', 3.0, 1.0, &e) == 0);
    CHECK_REL(d.fa, 1.0, 1e-15);
    CHECK_REL(d.fv, 1.5, 1e-15);
    CHECK_REL(d.sds, 2.0, 1e-15);
    CHECK_REL(d.sd1, 1.0, 1e-15);
    CHECK_REL(d.t0, 0.1, 1e-15);
    CHECK_REL(d.ts, 0.5, 1e-15);
    CHECK_REL(sl_nehrp_sa_g(&d, 0.0), 0.8, 1e-15); /* 0.4 SDS */
    CHECK_REL(sl_nehrp_sa_g(&d, 0.05), 1.4, 1e-15);
    CHECK_REL(sl_nehrp_sa_g(&d, 0.3), 2.0, 1e-15);
    CHECK_REL(sl_nehrp_sa_g(&d, 2.0), 0.5, 1e-15);
    /* table entries and straight-line interpolation */
    CHECK(sl_nehrp_init(&d, 'D', 0.625, 0.25, &e) == 0);
    CHECK_REL(d.fa, 1.3, 1e-14); /* between 1.4 and 1.2 */
    CHECK_REL(d.fv, 1.9, 1e-14); /* between 2.0 and 1.8 */
    CHECK(sl_nehrp_init(&d, 'C', 0.1, 0.05, &e) == 0);
    CHECK_REL(d.fa, 1.2, 1e-15);
    CHECK_REL(d.fv, 1.7, 1e-15);
    CHECK(sl_nehrp_init(&d, 'e', 0.9, 0.35, &e) == 0);
    CHECK_REL(d.fa, 1.2 + 0.6 * (0.9 - 1.2), 1e-14); /* 1.02 */
    CHECK_REL(d.fv, 2.6, 1e-14);
    CHECK(sl_nehrp_init(&d, 'A', 2.0, 2.0, &e) == 0);
    CHECK_REL(d.fa, 0.8, 1e-15);
    CHECK(sl_nehrp_init(&d, 'B', 0.4, 0.4, &e) == 0);
    CHECK_REL(d.fv, 1.0, 1e-15);
    /* refused */
    CHECK(sl_nehrp_init(&d, 'F', 1.0, 0.4, &e) < 0 && strstr(e.msg, "site-specific"));
    CHECK(sl_nehrp_init(&d, 'E', 1.5, 0.3, &e) < 0 && strstr(e.msg, "site-specific"));
    CHECK(sl_nehrp_init(&d, 'E', 0.5, 0.6, &e) < 0);
    CHECK(sl_nehrp_init(&d, 'G', 0.5, 0.5, &e) < 0);
    CHECK(sl_nehrp_init(&d, 'D', -1.0, 0.5, &e) < 0);
}

/* Tables 2.1 and 2.2 of the report (NEHRP 1997 Tables 4.1.2.4a and b), typed
 * here from the report: Fa at Ss = 0.25 ... 1.25, Fv at S1 = 0.1 ... 0.5,
 * classes A-E; NAN for "a" (site-specific). */
static const double FA[5][5] = {{0.8, 0.8, 0.8, 0.8, 0.8},
                                {1.0, 1.0, 1.0, 1.0, 1.0},
                                {1.2, 1.2, 1.1, 1.0, 1.0},
                                {1.6, 1.4, 1.2, 1.1, 1.0},
                                {2.5, 1.7, 1.2, 0.9, NAN}};
static const double FV[5][5] = {{0.8, 0.8, 0.8, 0.8, 0.8},
                                {1.0, 1.0, 1.0, 1.0, 1.0},
                                {1.7, 1.6, 1.5, 1.4, 1.3},
                                {2.4, 2.0, 1.8, 1.6, 1.5},
                                {3.5, 3.2, 2.8, 2.4, NAN}};

/* Every entry at its tabulated value, the midpoint of every interval by
 * straight-line interpolation, and the ends held. 1e-14: two table numbers
 * and one interpolation in binary floating point. The other coefficient is
 * taken where it is defined (Ss 0.5 / S1 0.2). */
static void nehrp_tables(void)
{
    struct sl_nehrp d;
    struct sl_err e;
    for (int c = 0; c < 5; c++) {
        char site = (char)('A' + c);
        for (int j = 0; j < 5; j++) {
            double ss = 0.25 * (j + 1), s1 = 0.1 * (j + 1);
            if (isnan(FA[c][j])) {
                CHECK(sl_nehrp_init(&d, site, ss, 0.2, &e) < 0);
            } else {
                CHECK(sl_nehrp_init(&d, site, ss, 0.2, &e) == 0);
                CHECK_REL(d.fa, FA[c][j], 1e-14);
                CHECK_REL(d.sds, 2.0 / 3.0 * FA[c][j] * ss, 1e-14);
            }
            if (isnan(FV[c][j])) {
                CHECK(sl_nehrp_init(&d, site, 0.5, s1, &e) < 0);
            } else {
                CHECK(sl_nehrp_init(&d, site, 0.5, s1, &e) == 0);
                CHECK_REL(d.fv, FV[c][j], 1e-14);
                CHECK_REL(d.sd1, 2.0 / 3.0 * FV[c][j] * s1, 1e-14);
            }
            if (j < 4 && !isnan(FA[c][j + 1])) {
                CHECK(sl_nehrp_init(&d, site, ss + 0.125, 0.2, &e) == 0);
                CHECK_REL(d.fa, 0.5 * (FA[c][j] + FA[c][j + 1]), 1e-14);
            }
            if (j < 4 && !isnan(FV[c][j + 1])) {
                CHECK(sl_nehrp_init(&d, site, 0.5, s1 + 0.05, &e) == 0);
                CHECK_REL(d.fv, 0.5 * (FV[c][j] + FV[c][j + 1]), 1e-14);
            }
        }
        /* below the first column and above the last: held */
        CHECK(sl_nehrp_init(&d, site, 0.05, 0.02, &e) == 0);
        CHECK_REL(d.fa, FA[c][0], 1e-15);
        CHECK_REL(d.fv, FV[c][0], 1e-15);
        if (!isnan(FA[c][4])) {
            CHECK(sl_nehrp_init(&d, site, 2.5, 0.9, &e) == 0);
            CHECK_REL(d.fa, FA[c][4], 1e-15);
            CHECK_REL(d.fv, FV[c][4], 1e-15);
        }
    }
}

/* With ../shared: the typed tables against the report's own text (the OCR'd
 * report, whose rows read "D. 1.6 1.4 1.2 -1.1 1.0" and with a Cyrillic
 * B/C: the first five numbers after the class letter, sign dropped). */
static void nehrp_tables_report(void)
{
    const char *dir = getenv("SHAKELAB_SHARED");
    char path[4096], line[1024];
    if (!dir) {
        printf("test_spectrum: SHAKELAB_SHARED unset, the report's tables not read\n");
        return;
    }
    snprintf(path, sizeof path, "%s/seed/000_ce654deebcece0a0.txt", dir);
    FILE *f = fopen(path, "r");
    if (!f) {
        printf("test_spectrum: %s not found, the report's tables not read\n", path);
        return;
    }
    int table = 0, row = 0, found = 0;
    while (fgets(line, sizeof line, f)) {
        if (!strncmp(line, "Table 2.1 ", 10) || !strncmp(line, "Table 2.2 ", 10)) {
            table = line[8] - '0';
            row = 0;
            continue;
        }
        if (!table || row >= 5)
            continue;
        /* a row: a class letter (or its Cyrillic look-alike), then numbers */
        char *p = line;
        int letter = (*p >= 'A' && *p <= 'E') || (unsigned char)*p == 0xD0;
        while (*p && *p != '\t')
            p++;
        if (!letter || !*p || p - line > 3)
            continue;
        double v[5];
        int nv = 0;
        while (*p && nv < 5) {
            while (*p && !(*p >= '0' && *p <= '9') && *p != '\n')
                p++;
            if (!(*p >= '0' && *p <= '9'))
                break;
            v[nv++] = strtod(p, &p);
        }
        if (nv < 4)
            continue;
        const double *want = table == 1 ? FA[row] : FV[row];
        for (int j = 0; j < nv; j++)
            CHECK_REL(v[j], want[j], 1e-15);
        CHECK(nv == (row == 4 ? 4 : 5)); /* class E ends in "a" */
        row++;
        found += row == 5;
        if (row == 5)
            table = 0;
    }
    fclose(f);
    CHECK(found == 2);
}

/* A rough record growing to its end (AR(1) noise on a 1.7 Hz swell,
 * LCG-driven, under a t^2 envelope), so that the free vibration after it
 * matters. */
static void rough_record(double *a, size_t n, unsigned seed)
{
    double y = 0;
    for (size_t i = 0; i < n; i++) {
        seed = seed * 1103515245u + 12345u;
        y = 0.4 * y + (double)(seed >> 8) / (1u << 24) - 0.5;
        a[i] = (3.0 * y + 2.0 * sin(2 * SL_PI * 1.7 * 0.01 * i)) * pow((i + 1.0) / n, 2);
    }
}

/* The free-vibration tail of 2 T is the record padded with zeros for 2 T;
 * periods batched together are each computed alone; the tail matters here
 * (without it the long periods come out lower). Exact: the same arithmetic
 * on the same numbers, lane by lane (a lane's longer batch tail only adds
 * decaying free-vibration peaks). */
static void tail_and_batches(void)
{
    enum { N = 800, NP = 9 };
    static double a[N], pad[N + 700];
    const double per[NP] = {0.03, 0.05, 0.08, 0.1, 0.3, 0.7, 1.5, 2.5, 3.0};
    double desc[NP], psa[NP], psa0[NP], psad[NP], one, sd[NP];
    struct sl_err e;
    rough_record(a, N, 99u);
    CHECK(sl_response_spectrum(a, N, 0.01, per, NP, 0.05, 2.0, psa, sd, &e) == 0);
    CHECK(sl_response_spectrum(a, N, 0.01, per, NP, 0.05, 0.0, psa0, NULL, &e) == 0);
    for (int k = 0; k < NP; k++)
        desc[k] = per[NP - 1 - k];
    CHECK(sl_response_spectrum(a, N, 0.01, desc, NP, 0.05, 2.0, psad, NULL, &e) == 0);
    int longer = 0;
    for (int k = 0; k < NP; k++) {
        size_t nt = (size_t)ceil(2.0 * per[k] / 0.01);
        memcpy(pad, a, sizeof a);
        memset(pad + N, 0, nt * sizeof *pad);
        CHECK(sl_response_spectrum(pad, N + nt, 0.01, &per[k], 1, 0.05, 0.0, &one, NULL, &e) == 0);
        CHECK(psa[k] == one);
        CHECK(psad[NP - 1 - k] == one);
        CHECK(sl_response_spectrum(a, N, 0.01, &per[k], 1, 0.05, 2.0, &one, NULL, &e) == 0);
        CHECK(psa[k] == one);
        double w = 2 * SL_PI / per[k];
        CHECK_REL(sd[k], psa[k] / (w * w), 1e-15);
        longer += psa[k] > psa0[k] * 1.01;
    }
    CHECK(longer >= 2); /* the tail decides the peak at two periods or more */
}

/* A record's spectrum against the same record linearly resampled x20: the
 * recurrence is exact for the piecewise-linear input, so they differ only in
 * how finely the maximum is sampled, h/T <= 0.1 for the coarse one: then the
 * sampled peak of a sinusoid is off by at most 1 - cos(pi h / T) = 4.9 %, and
 * by (pi h/T)^2 / 6 = 1.6 % on average over its phase; the fine one is
 * itself within 1.2e-4. Real responses are closer: measured worst 1.92 %
 * (rough record) and 2.05 % (ELC-180), mean 0.36 % and 0.20 %. Asked: worst
 * 3 %, mean 0.6 %, i.e. 1.5x the measured values of these fixed records and
 * under the sinusoid's bounds; with h/T <= 0.2 the rough record gives 5.2 %
 * and 0.73 %. */
static void resampled_x20(const double *a, size_t n, double dt, const char *what)
{
    enum { NP = 40, M = 20 };
    double per[NP], psa[NP], psaf[NP];
    for (int k = 0; k < NP; k++)
        per[k] = 0.02 * pow(3.0 / 0.02, k / (NP - 1.0));
    size_t nf = (n - 1) * M + 1;
    double *f = malloc(nf * sizeof *f);
    for (size_t i = 0; i + 1 < n; i++)
        for (int j = 0; j < M; j++)
            f[i * M + j] = a[i] + (a[i + 1] - a[i]) * j / M;
    f[nf - 1] = a[n - 1];
    struct sl_err e;
    CHECK(sl_response_spectrum(a, n, dt, per, NP, 0.05, 2.0, psa, NULL, &e) == 0);
    CHECK(sl_response_spectrum(f, nf, dt / M, per, NP, 0.05, 2.0, psaf, NULL, &e) == 0);
    double worst = 0, mean = 0;
    for (int k = 0; k < NP; k++) {
        double r = fabs(psa[k] / psaf[k] - 1);
        worst = fmax(worst, r);
        mean += r / NP;
    }
    printf("%s: spectrum vs x20 resampled: worst %.2f %%, mean %.3f %%\n", what, 100 * worst,
           100 * mean);
    CHECK(worst <= 0.03);
    CHECK(mean <= 0.006);
    free(f);
}

static void resampled(void)
{
    enum { N = 1000 };
    static double a[N];
    rough_record(a, N, 5u);
    resampled_x20(a, N, 0.01, "rough record");
    const char *dir = getenv("SHAKELAB_SHARED");
    char path[4096];
    snprintf(path, sizeof path, "%s/records/Imperial_Valley_1940__ELC-180.txt", dir ? dir : ".");
    FILE *f = dir ? fopen(path, "r") : NULL;
    if (!f) {
        printf("test_spectrum: ELC-180 not found, the real record skipped\n");
        return;
    }
    static double r[4000];
    size_t n = 0;
    while (n < 4000 && fscanf(f, "%lf", &r[n]) == 1)
        r[n++] *= SL_G;
    fclose(f);
    CHECK(n == 3949); /* the records' README */
    resampled_x20(r, n, 0.01, "ELC-180");
}

/* The spectrum's fine sub-steps (h/T <= 0.02) read the peak between
 * samples within 0.1 %, against closed forms: a step of a0 from rest gives
 * PSA = a0 (1 + exp(-pi zeta / sqrt(1 - zeta^2))) (2 a0 undamped); a ramp
 * r t, undamped, u = -(r / w^2)(t - sin(w t) / w), growing, so PSA at the
 * record's end L is r (L - sin(w L) / w). Coarse steps (0.1 s a sample) at
 * periods down to 0.15 s leave the peak between samples. */
static void fine_closed_forms(void)
{
    enum { N = 61 };
    static const double T[] = {0.15, 0.23, 0.37, 0.5, 0.9, 1.3};
    enum { NT = sizeof T / sizeof T[0] };
    double a[N], psa[NT], dt = 0.1, a0 = 0.3 * SL_G, r = 0.2 * SL_G, L = (N - 1) * dt;
    struct sl_err e;
    for (int z = 0; z < 2; z++) {
        double zeta = z ? 0.05 : 0.0;
        for (int i = 0; i < N; i++)
            a[i] = a0;
        CHECK(sl_response_spectrum_h(a, N, dt, T, NT, zeta, 0.0, SL_SPECTRUM_FINE, psa, NULL, &e) ==
              0);
        double want = a0 * (1.0 + exp(-SL_PI * zeta / sqrt(1.0 - zeta * zeta)));
        for (int k = 0; k < NT; k++)
            CHECK_REL(psa[k], want, 1e-3);
    }
    for (int i = 0; i < N; i++)
        a[i] = r * i * dt;
    CHECK(sl_response_spectrum_h(a, N, dt, T, NT, 0.0, 0.0, SL_SPECTRUM_FINE, psa, NULL, &e) == 0);
    for (int k = 0; k < NT; k++) {
        double w = 2.0 * SL_PI / T[k];
        CHECK_REL(psa[k], r * (L - sin(w * L) / w), 1e-9); /* at a sample: exact */
    }
    CHECK(sl_response_spectrum_h(a, N, dt, T, NT, 0.0, 0.0, 0.0, psa, NULL, &e) < 0);
}

/* Against a recurrence of our own run to convergence: RK4 on the piecewise
 * linear input, 2000 steps a sample, its peak sampled at each; on a rough
 * record at 5 % damping, periods 0.05-2 s. The fine spectrum within 0.1 %
 * (SIMQKE's h/T 0.1, printed beside, misses by up to a few %). */
static void fine_against_rk4(void)
{
    enum { N = 401, M = 2000 };
    static double a[N];
    rough_record(a, N, 21u);
    static const double T[] = {0.05, 0.08, 0.1, 0.13, 0.2, 0.5, 1.0, 2.0};
    enum { NT = sizeof T / sizeof T[0] };
    double fine[NT], coarse[NT], dt = 0.01, zeta = 0.05, worst_f = 0, worst_c = 0;
    struct sl_err e;
    CHECK(sl_response_spectrum_h(a, N, dt, T, NT, zeta, 0.0, SL_SPECTRUM_FINE, fine, NULL, &e) ==
          0);
    CHECK(sl_response_spectrum(a, N, dt, T, NT, zeta, 0.0, coarse, NULL, &e) == 0);
    for (int k = 0; k < NT; k++) {
        double w = 2.0 * SL_PI / T[k], u = 0, v = 0, peak = 0, h = dt / M;
        for (int i = 0; i + 1 < N; i++)
            for (int j = 0; j < M; j++) {
                double t0 = (double)j / M, t1 = (j + 0.5) / M, t2 = (j + 1.0) / M;
                double g0 = a[i] + (a[i + 1] - a[i]) * t0, g1 = a[i] + (a[i + 1] - a[i]) * t1;
                double g2 = a[i] + (a[i + 1] - a[i]) * t2;
#define ACC(uu, vv, gg) (-(gg)-2.0 * zeta * w * (vv)-w * w * (uu))
                double k1u = v, k1v = ACC(u, v, g0);
                double k2u = v + 0.5 * h * k1v, k2v = ACC(u + 0.5 * h * k1u, k2u, g1);
                double k3u = v + 0.5 * h * k2v, k3v = ACC(u + 0.5 * h * k2u, k3u, g1);
                double k4u = v + h * k3v, k4v = ACC(u + h * k3u, k4u, g2);
#undef ACC
                u += h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
                v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
                peak = fabs(u) > peak ? fabs(u) : peak;
            }
        double want = w * w * peak;
        CHECK_REL(fine[k], want, 1e-3);
        worst_f = fmax(worst_f, fabs(fine[k] / want - 1));
        worst_c = fmax(worst_c, fabs(coarse[k] / want - 1));
    }
    printf("spectrum against RK4: h/T 0.02 worst %.3f %%, SIMQKE's 0.1 worst %.2f %%\n",
           100 * worst_f, 100 * worst_c);
}

int main(void)
{
    fine_closed_forms();
    fine_against_rk4();
    ramp();
    harmonic_resonance();
    nehrp();
    nehrp_tables();
    nehrp_tables_report();
    tail_and_batches();
    resampled();
    return check_done("test_spectrum");
}
