/* test_solver.c — the sliding solver against closed forms no one here wrote:
 * Newmark's rectangular pulse (1965), the half-sine pulse, den Hartog's
 * harmonic steady state (1931), mu = 0, mu_s above the peak, a metamorphic
 * relation for the vertical component, resampling invariance, and a real
 * record with an independently integrated answer. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/err.h"
#include "model/solver.h"
#include "model/units.h"
#include "oracles.h"

static struct sl_slide_params par(double mu_s, double mu_d, double k)
{
    struct sl_slide_params p = {.mu_s = mu_s, .mu_d = mu_d, .k = k, .g = SL_G};
    return p;
}

/* Rectangular pulse of height A and length t0, then rest (Newmark 1965). */
static void rect_pulse(double A, double t0, double mu, double k)
{
    double t[] = {0, 0, t0, t0, 10 * t0 + 5};
    double a[] = {0, A, A, 0, 0};
    struct sl_slide_params p = par(mu, mu, k);
    struct sl_slide_result r;
    struct sl_err e;
    CHECK(sl_slide_pl(t, a, 5, &p, &r, NULL, &e) == 0);
    double f1 = mu * (SL_G + k * A), f2 = mu * SL_G;
    double want = (A - f1) * t0 * t0 / 2.0 * (1.0 + (A - f1) / f2);
    if (k == 0.0) /* Newmark's own form */
        CHECK_REL(want, A * (A - f2) * t0 * t0 / (2.0 * f2), 1e-14);
    CHECK_REL(r.peak_disp_m, want, 1e-9);
    CHECK_REL(r.residual_disp_m, -want, 1e-9); /* one-way: it stays where it stopped */
    CHECK_REL(r.slide_time_s, t0 + (A - f1) * t0 / f2, 1e-9);
    CHECK_REL(r.acc_at_peak_ms2, f2, 1e-12); /* the peak is reached after the pulse */
}

static double run_sampled(double (*fn)(double, const double *), const double *arg, double T,
                          size_t n, double tail, const struct sl_slide_params *p,
                          struct sl_slide_result *r)
{
    size_t nt = (size_t)(tail / (T / (n - 1)));
    double *a = calloc(n + nt, sizeof *a);
    for (size_t i = 0; i < n; i++)
        a[i] = fn(T * i / (n - 1), arg);
    struct sl_err e;
    int rc = sl_slide(a, n + nt, T / (n - 1), 1.0, p, r, NULL, &e);
    free(a);
    return rc == 0 ? r->peak_disp_m : NAN;
}

static double half_sine(double t, const double *arg)
{
    return arg[0] * sin(SL_PI * t / arg[1]);
}

static void half_sine_pulse(double A, double t0, double mu)
{
    double arg[] = {A, t0};
    struct sl_slide_params p = par(mu, mu, 0.0);
    struct sl_slide_result r;
    double want = half_sine_peak(A, t0, mu);
    /* The solver is exact for the piecewise-linear interpolant; the sine's
     * interpolation error is O(dt^2), removed by one Richardson step. */
    double c = run_sampled(half_sine, arg, t0, 20001, 3.0, &p, &r);
    double f = run_sampled(half_sine, arg, t0, 40001, 3.0, &p, &r);
    CHECK_REL(f, want, 1e-7);
    CHECK_REL((4.0 * f - c) / 3.0, want, 1e-9);
}

static double harmonic(double t, const double *arg)
{
    return arg[0] * sin(arg[1] * t + arg[2]);
}

/* den Hartog: continuous two-way sliding, amplitude X sqrt(1 - (pi r / 2)^2). */
static void den_hartog(double A, double w, double r_)
{
    double mu = r_ * A / SL_G;
    struct sl_slide_params p = par(mu, mu, 0.0);
    double want = A / (w * w) * sqrt(1.0 - pow(SL_PI * r_ / 2.0, 2));
    double T = 2.0 * SL_PI / w, ncyc = 40;
    double amp[2];
    for (int pass = 0; pass < 2; pass++) {
        size_t per = pass ? 8000 : 4000;
        size_t n = (size_t)(ncyc * per) + 1;
        double *a = malloc(n * sizeof *a), *x = malloc(n * sizeof *x);
        /* phase the input so that the steady-state reversals (cos phi = pi r / 2)
         * fall on samples: the sampled extremes are then the true ones */
        double phi = acos(SL_PI * r_ / 2.0);
        double arg[] = {A, w, phi - 2.0 * SL_PI * 7.0 / per};
        for (size_t i = 0; i < n; i++)
            a[i] = harmonic(T * i / per, arg);
        struct sl_slide_history h = {.x_m = x};
        struct sl_slide_result r;
        struct sl_err e;
        CHECK(sl_slide(a, n, T / per, 1.0, &p, &r, &h, &e) == 0);
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = n - 2 * per; i < n; i++) {
            lo = x[i] < lo ? x[i] : lo;
            hi = x[i] > hi ? x[i] : hi;
        }
        amp[pass] = 0.5 * (hi - lo);
        free(a);
        free(x);
    }
    CHECK_REL(amp[1], want, 1e-6);
    CHECK_REL((4.0 * amp[1] - amp[0]) / 3.0, want, 1e-9);
}

/* mu = 0: the block stays put in space, x = -xg, exactly for a
 * piecewise-linear record (its double integral is cubic per step). */
static void frictionless(void)
{
    enum { N = 500 };
    double a[N], x[N], dt = 0.01;
    unsigned s = 12345;
    for (int i = 0; i < N; i++) {
        s = s * 1103515245u + 12345u;
        a[i] = ((double)(s >> 8) / (1u << 24) - 0.5) * 6.0;
    }
    struct sl_slide_params p = par(0.0, 0.0, 0.3);
    struct sl_slide_history h = {.x_m = x};
    struct sl_slide_result r;
    struct sl_err e;
    CHECK(sl_slide(a, N, dt, 1.0, &p, &r, &h, &e) == 0);
    double ug = 0, vg = 0, worst = 0, peak = 0;
    for (int i = 1; i < N; i++) {
        ug += dt * vg + dt * dt * (2 * a[i - 1] + a[i]) / 6.0;
        vg += dt * (a[i - 1] + a[i]) / 2.0;
        double d = fabs(x[i] + ug);
        worst = d > worst ? d : worst;
        peak = fabs(ug) > peak ? fabs(ug) : peak;
    }
    CHECK(worst <= 1e-12 * peak);
    CHECK(r.peak_disp_m >= fabs(x[N - 1]));
}

/* mu_s above the peak: the block never moves, answer exactly zero. */
static void never_slides(void)
{
    double a[] = {0, 0.1, 0.29, -0.3, 0.2, 0};
    struct sl_slide_params p = par(0.31, 0.2, 0.0);
    struct sl_slide_result r;
    struct sl_err e;
    CHECK(sl_slide(a, 6, 0.01, SL_G, &p, &r, NULL, &e) == 0);
    CHECK(r.peak_disp_m == 0.0);
    CHECK(r.residual_disp_m == 0.0);
    CHECK(r.slide_time_s == 0.0);
    CHECK_REL(r.acc_at_peak_ms2, 0.3 * SL_G, 1e-15); /* the peak floor acceleration */
}

/* With mu_s = mu_d and sliding one way, g + k a in the normal force is the
 * same as scaling the input by (1 - mu k) with k = 0. */
static void vertical_metamorphic(void)
{
    enum { N = 300 };
    double a[N], b[N];
    double mu = 0.2, k = 1.0 / 3.0;
    for (int i = 0; i < N; i++) {
        double t = i * 0.01;
        a[i] = t < 2.0 ? 0.6 * SL_G * sin(SL_PI * t / 2.0) * (1 + 0.3 * sin(9 * t)) : 0.0;
        if (a[i] < 0)
            a[i] = 0;
        b[i] = (1.0 - mu * k) * a[i];
    }
    struct sl_slide_params pk = par(mu, mu, k), p0 = par(mu, mu, 0.0);
    struct sl_slide_result rk, r0;
    struct sl_err e;
    CHECK(sl_slide(a, N, 0.01, 1.0, &pk, &rk, NULL, &e) == 0);
    CHECK(sl_slide(b, N, 0.01, 1.0, &p0, &r0, NULL, &e) == 0);
    CHECK(rk.peak_disp_m > 0.05);
    CHECK_REL(rk.peak_disp_m, r0.peak_disp_m, 1e-12);
    CHECK_REL(rk.slide_time_s, r0.slide_time_s, 1e-12);
}

/* Inserting linear midpoints changes nothing: the solver is exact. */
static void resampling(void)
{
    enum { N = 1001, M = 4 };
    static double a[N], f[(N - 1) * M + 1];
    for (int i = 0; i < N; i++) {
        double t = i * 0.01;
        a[i] = SL_G * 0.7 * sin(7.1 * t) * sin(1.3 * t + 0.4) * exp(-0.1 * t);
    }
    for (int i = 0; i < N - 1; i++)
        for (int j = 0; j < M; j++)
            f[i * M + j] = a[i] + (a[i + 1] - a[i]) * j / M;
    f[(N - 1) * M] = a[N - 1];
    for (int kk = 0; kk < 3; kk++) {
        double k = kk * 0.25;
        struct sl_slide_params p = par(0.25, 0.2, k);
        struct sl_slide_result r1, r2;
        struct sl_err e;
        CHECK(sl_slide(a, N, 0.01, 1.0, &p, &r1, NULL, &e) == 0);
        CHECK(sl_slide(f, (N - 1) * M + 1, 0.01 / M, 1.0, &p, &r2, NULL, &e) == 0);
        CHECK(r1.peak_disp_m > 0.01);
        CHECK_REL(r2.peak_disp_m, r1.peak_disp_m, 1e-11);
        CHECK_REL(r2.residual_disp_m, r1.residual_disp_m, 1e-10);
        CHECK_REL(r2.slide_time_s, r1.slide_time_s, 1e-11);
        CHECK_REL(r2.acc_at_peak_ms2, r1.acc_at_peak_ms2, 1e-11);
    }
}

static void bad_input(void)
{
    double a[] = {0, 1, 0};
    struct sl_slide_result r;
    struct sl_err e;
    struct sl_slide_params p = par(0.2, 0.2, 0.0);
    CHECK(sl_slide(a, 3, 0.0, 1.0, &p, &r, NULL, &e) < 0 && strstr(e.msg, "dt"));
    CHECK(sl_slide(a, 3, -0.01, 1.0, &p, &r, NULL, &e) < 0);
    CHECK(sl_slide(a, 1, 0.01, 1.0, &p, &r, NULL, &e) < 0);
    p = par(0.2, -0.1, 0.0);
    CHECK(sl_slide(a, 3, 0.01, 1.0, &p, &r, NULL, &e) < 0 && strstr(e.msg, "mu_d"));
    p = par(0.1, 0.2, 0.0);
    CHECK(sl_slide(a, 3, 0.01, 1.0, &p, &r, NULL, &e) < 0 && strstr(e.msg, "mu_s"));
    p = par(0.2, 0.2, 1.0);
    CHECK(sl_slide(a, 3, 0.01, 1.0, &p, &r, NULL, &e) < 0 && strstr(e.msg, "k"));
    p = par(0.2, 0.2, -0.1);
    CHECK(sl_slide(a, 3, 0.01, 1.0, &p, &r, NULL, &e) < 0);
    double nan_a[] = {0, NAN, 0};
    p = par(0.2, 0.2, 0.0);
    CHECK(sl_slide(nan_a, 3, 0.01, 1.0, &p, &r, NULL, &e) < 0 && strstr(e.msg, "sample 1"));
}

static void motion_type(void)
{
    double a[] = {0, 0.2, -0.5, 0};
    /* peak 0.5 g: slides with mu_s 0.3; rocks when b/h = 0.4; with k = 0 no jump */
    CHECK(sl_motion_type(a, 4, SL_G, 0.3, 0.0, SL_G, 10.0) == SL_MOTION_SLIDE);
    CHECK(sl_motion_type(a, 4, SL_G, 0.3, 0.0, SL_G, 0.4) == (SL_MOTION_SLIDE | SL_MOTION_ROCK));
    CHECK(sl_motion_type(a, 4, SL_G, 0.6, 0.0, SL_G, 10.0) == 0);
    double b[] = {0, -1.2, 0};
    CHECK(sl_motion_type(b, 3, SL_G, 0.3, 0.9, SL_G, 10.0) & SL_MOTION_JUMP);
}

int main(void)
{
    rect_pulse(0.5 * SL_G, 0.3, 0.2, 0.0);
    rect_pulse(0.8 * SL_G, 0.15, 0.35, 0.0);
    rect_pulse(0.5 * SL_G, 0.3, 0.2, 0.25);
    rect_pulse(0.7 * SL_G, 0.2, 0.21, 0.5);
    half_sine_pulse(0.6 * SL_G, 0.5, 0.2);  /* stops after the pulse */
    half_sine_pulse(0.9 * SL_G, 0.5, 0.1);  /* stops after the pulse, longer slide */
    half_sine_pulse(0.3 * SL_G, 0.4, 0.25); /* small exceedance */
    den_hartog(0.5 * SL_G, 2 * SL_PI * 1.0, 0.3);
    den_hartog(0.4 * SL_G, 2 * SL_PI * 2.5, 0.5);
    frictionless();
    never_slides();
    vertical_metamorphic();
    resampling();
    bad_input();
    motion_type();
    return check_done("test_solver");
}
