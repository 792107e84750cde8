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

/* Rectangular pulse of height A and length t0, then rest (Newmark 1965);
 * sign -1: the same pulse downwards (with k = 0 the mirror image). */
static void rect_pulse_s(double A, double t0, double mu, double k, double sign)
{
    double t[] = {0, 0, t0, t0, 10 * t0 + 5};
    double a[] = {0, sign * A, sign * A, 0, 0};
    struct sl_slide_params p = par(mu, mu, k);
    struct sl_slide_result r;
    struct sl_err e;
    CHECK(sl_slide_pl(t, a, 5, &p, &r, NULL, &e) == 0);
    double f1 = mu * (SL_G + k * sign * A), f2 = mu * SL_G;
    double want = (A - f1) * t0 * t0 / 2.0 * (1.0 + (A - f1) / f2);
    if (k == 0.0) /* Newmark's own form */
        CHECK_REL(want, A * (A - f2) * t0 * t0 / (2.0 * f2), 1e-14);
    CHECK_REL(r.peak_disp_m, want, 1e-9);
    CHECK_REL(r.residual_disp_m, -sign * want, 1e-9); /* one-way: it stays where it stopped */
    CHECK_REL(r.slide_time_s, t0 + (A - f1) * t0 / f2, 1e-9);
    CHECK_REL(r.acc_at_peak_ms2, f2, 1e-12); /* the peak is reached after the pulse */
}

static void rect_pulse(double A, double t0, double mu, double k)
{
    rect_pulse_s(A, t0, mu, k, 1.0);
    rect_pulse_s(A, t0, mu, k, -1.0);
}

/* A sawtooth with jumps both ways (each followed by a ramp back towards 0):
 * with k = 0 the mirrored input gives the mirrored motion. 1e-13: both runs
 * do the same operations on negated numbers (measured: exact). */
static void sawtooth_mirror(void)
{
    enum { N = 41 };
    double t[N], a[N], b[N];
    for (int i = 0; i < N; i++) {
        int tooth = i / 2, up = tooth % 2 ? -1 : 1;
        t[i] = 0.25 * (tooth + (i % 2));
        a[i] = i % 2 ? 0.1 * up * SL_G : 0.45 * up * SL_G;
        if (i == 0)
            a[i] = 0.0;
        b[i] = -a[i];
    }
    struct sl_slide_params p = par(0.3, 0.25, 0.0);
    struct sl_slide_result ra, rb;
    struct sl_err e;
    CHECK(sl_slide_pl(t, a, N, &p, &ra, NULL, &e) == 0);
    CHECK(sl_slide_pl(t, b, N, &p, &rb, NULL, &e) == 0);
    CHECK(ra.slide_time_s > 1.0);
    CHECK_REL(rb.peak_disp_m, ra.peak_disp_m, 1e-13);
    CHECK_REL(rb.residual_disp_m, -ra.residual_disp_m, 1e-13);
    CHECK_REL(rb.slide_time_s, ra.slide_time_s, 1e-13);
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
 * same as scaling the input by (1 - mu k) with k = 0, for k of either sign. */
static void vertical_metamorphic(double k)
{
    enum { N = 300 };
    double a[N], b[N];
    double mu = 0.2;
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

/* A rough record: AR(1) noise (coefficient 0.3, from an LCG so that it is the
 * same everywhere) on a slow swell, under a 1 s rise, scaled to `peak`. At
 * dt = 0.01 s its slope changes sign from sample to sample, so the relative
 * velocity dips to zero inside a step and the block stops there (counted with
 * an instrumented solver: 2-7 times per run of paths_agree at 0.6 g). */
static void rough_record(double *a, size_t n, double dt, double peak, unsigned seed)
{
    double y = 0.0, hi = 0.0;
    for (size_t i = 0; i < n; i++) {
        seed = seed * 1103515245u + 12345u;
        double e = (double)(seed >> 8) / (1u << 24) - 0.5, t = i * dt;
        y = 0.3 * y + e;
        a[i] = (t < 1.0 ? t : 1.0) * (y + 0.3 * sin(2.0 * SL_PI * 1.3 * t));
        hi = fabs(a[i]) > hi ? fabs(a[i]) : hi;
    }
    for (size_t i = 0; i < n; i++)
        a[i] *= peak / hi;
}

static void smooth_record(double *a, size_t n, double dt, double peak)
{
    for (size_t i = 0; i < n; i++) {
        double t = i * dt;
        a[i] = peak * sin(7.1 * t) * sin(1.3 * t + 0.4) * exp(-0.1 * t);
    }
}

/* Every result field of two solutions; rel is the relative tolerance. */
static void same_result(const struct sl_slide_result *x, const struct sl_slide_result *y,
                        double rel)
{
    CHECK_REL(x->peak_disp_m, y->peak_disp_m, rel);
    CHECK_ABS(x->residual_disp_m, y->residual_disp_m, rel * y->peak_disp_m);
    CHECK_REL(x->slide_time_s, y->slide_time_s, rel);
    CHECK_REL(x->acc_at_peak_ms2, y->acc_at_peak_ms2, rel);
    CHECK_REL(x->peak_floor_acc_ms2, y->peak_floor_acc_ms2, 1e-15);
    CHECK_REL(x->min_normal_ms2, y->min_normal_ms2, 1e-15);
}

/* The history path (every sample through the general step, as slide
 * --history and the sim driver run it) against the fast path (the stuck scan,
 * the closed-form breakaway and the per-episode loop), and both against the
 * piecewise-linear entry on the same samples: three codings of one exact
 * solution, on a rough and a smooth record, mu_s > mu_d and = mu_d, with the
 * vertical component and under a negative scale. 1e-12: the paths differ only
 * in the order of their floating-point operations (measured: <= 6e-14, the
 * slide time, a sum of ~1000 step lengths). */
static void paths_agree(void)
{
    enum { N = 1501 };
    static double a[N], x[N], v[N], aa[N], t[N], as[N];
    const double dt = 0.01;
    const struct sl_slide_params ps[] = {par(0.25, 0.2, 0.0), par(0.2, 0.2, 0.25),
                                         par(0.3, 0.15, 0.5), par(0.12, 0.1, 1.0 / 3.0)};
    const double scales[] = {1.0, -1.3};
    for (int rec = 0; rec < 2; rec++) {
        if (rec == 0)
            rough_record(a, N, dt, 0.6 * SL_G, 777u);
        else
            smooth_record(a, N, dt, 0.7 * SL_G);
        for (size_t ip = 0; ip < sizeof ps / sizeof *ps; ip++)
            for (int is = 0; is < 2; is++) {
                double sc = scales[is];
                struct sl_slide_result rf, rh, rp;
                struct sl_slide_history h = {.x_m = x, .v_ms = v, .abs_acc_ms2 = aa};
                struct sl_err e;
                CHECK(sl_slide(a, N, dt, sc, &ps[ip], &rf, NULL, &e) == 0);
                CHECK(sl_slide(a, N, dt, sc, &ps[ip], &rh, &h, &e) == 0);
                for (size_t i = 0; i < N; i++) {
                    t[i] = i * dt;
                    as[i] = sc * a[i];
                }
                CHECK(sl_slide_pl(t, as, N, &ps[ip], &rp, NULL, &e) == 0);
                CHECK(rf.slide_time_s > 0.5 && rf.peak_disp_m > 1e-3);
                same_result(&rh, &rf, 1e-12);
                same_result(&rp, &rf, 1e-12);
                CHECK(rh.residual_disp_m == x[N - 1]);
            }
    }
}

/* Inserting linear points changes nothing, on the rough record too: there the
 * coarse run finds the stops inside its steps that the fine run meets at its
 * samples. Both paths. 1e-12: rounding only, over 8x the steps (measured:
 * <= 6e-14). */
static void rough_resampling(void)
{
    enum { N = 1201, M = 8, NF = (N - 1) * M + 1 };
    static double a[N], f[NF], x[NF];
    rough_record(a, N, 0.01, 0.6 * SL_G, 4242u);
    for (int i = 0; i < N - 1; i++)
        for (int j = 0; j < M; j++)
            f[i * M + j] = a[i] + (a[i + 1] - a[i]) * j / M;
    f[NF - 1] = a[N - 1];
    const struct sl_slide_params ps[] = {par(0.3, 0.2, 0.0), par(0.2, 0.2, 0.5),
                                         par(0.35, 0.25, 0.25)};
    for (size_t ip = 0; ip < sizeof ps / sizeof *ps; ip++) {
        struct sl_slide_result r1, r2, r3;
        struct sl_slide_history h = {.x_m = x};
        struct sl_err e;
        CHECK(sl_slide(a, N, 0.01, 1.0, &ps[ip], &r1, NULL, &e) == 0);
        CHECK(sl_slide(f, NF, 0.01 / M, 1.0, &ps[ip], &r2, NULL, &e) == 0);
        CHECK(sl_slide(f, NF, 0.01 / M, 1.0, &ps[ip], &r3, &h, &e) == 0);
        CHECK(r1.slide_time_s > 1.0);
        same_result(&r2, &r1, 1e-12);
        same_result(&r3, &r1, 1e-12);
    }
}

/* The block stops inside a half-sine pulse while the floor still accelerates,
 * with k > 0: acc at the peak is mu_d (g + k a(t_stop)). With mu_s = mu_d and
 * one-way sliding, x'' = -(1 - mu k) a + mu g, i.e. k = 0 on the input scaled
 * by 1 - mu k (vertical_metamorphic): t_stop comes from half_sine_stop. */
static void acc_at_peak_stop(double A, double t0, double mu, double k)
{
    double Ae = (1.0 - mu * k) * A, ts = half_sine_stop(Ae, t0, mu);
    CHECK(ts < t0); /* the stop is inside the pulse, where a(t_stop) > 0 */
    double want = mu * (SL_G + k * A * sin(SL_PI * ts / t0));
    double arg[] = {A, t0};
    struct sl_slide_params p = par(mu, mu, k);
    struct sl_slide_result r;
    double c = run_sampled(half_sine, arg, t0, 20001, 1.0, &p, &r);
    double ac = r.acc_at_peak_ms2;
    double f = run_sampled(half_sine, arg, t0, 40001, 1.0, &p, &r);
    double af = r.acc_at_peak_ms2;
    CHECK_REL(f, half_sine_peak(Ae, t0, mu), 1e-7);
    CHECK_REL((4.0 * f - c) / 3.0, half_sine_peak(Ae, t0, mu), 1e-9);
    /* the error is the sine's interpolant's, O(dt^2): measured 2.1e-10 at
     * 40000 steps and 1.7e-11 after one Richardson step; the wrong sign of
     * k a(t_stop) is 8 %, a(t_stop) taken at the step's end 3e-5 */
    CHECK_REL(af, want, 1e-9);
    CHECK_REL((4.0 * af - ac) / 3.0, want, 1e-10);
    /* t_stop taken from the history, on the history path: the first sample
     * where v is exactly 0 again; the stop lies in the step before it */
    enum { N = 4001 };
    static double a[N], x[N], v[N];
    double dt = 1.5 * t0 / (N - 1);
    for (int i = 0; i < N; i++)
        a[i] = i * dt <= t0 ? half_sine(i * dt, arg) : 0.0;
    struct sl_slide_history h = {.x_m = x, .v_ms = v};
    struct sl_err e;
    CHECK(sl_slide(a, N, dt, 1.0, &p, &r, &h, &e) == 0);
    int i = 1;
    while (i < N && v[i] == 0.0)
        i++;
    while (i < N && v[i] != 0.0)
        i++;
    CHECK(i < N && (i - 1) * dt <= ts && ts <= i * dt + 1e-9);
    if (i < N) {
        double lo = mu * (SL_G + k * fmin(a[i - 1], a[i])),
               hi = mu * (SL_G + k * fmax(a[i - 1], a[i]));
        CHECK(r.acc_at_peak_ms2 >= lo - 1e-12 && r.acc_at_peak_ms2 <= hi + 1e-12);
        CHECK(r.peak_disp_m == fabs(x[i])); /* stuck from there on */
    }
}

/* The history's absolute acceleration x'' + xg'' against the velocity it
 * records: while sliding one way, x'' is linear in the (linear) input, so
 * (v[i+1] - v[i-1]) / 2h = x'' at t_i up to (1 + mu k) |a[i-1] - 2a[i] + a[i+1]| / 4;
 * while stuck it is the floor's. */
static void abs_acc_history(void)
{
    enum { N = 1201 };
    static double a[N], x[N], v[N], aa[N];
    double dt = 0.005;
    smooth_record(a, N, dt, 0.6 * SL_G);
    for (int kk = 0; kk < 2; kk++) {
        struct sl_slide_params p = par(0.25, 0.2, 0.5 * kk);
        struct sl_slide_history h = {.x_m = x, .v_ms = v, .abs_acc_ms2 = aa};
        struct sl_slide_result r;
        struct sl_err e;
        CHECK(sl_slide(a, N, dt, 1.0, &p, &r, &h, &e) == 0);
        int nslide = 0, nstuck = 0;
        for (int i = 1; i + 1 < N; i++) {
            if (v[i - 1] == 0.0 && v[i] == 0.0 && v[i + 1] == 0.0) {
                CHECK(aa[i] == a[i]);
                nstuck++;
            } else if ((v[i - 1] > 0 && v[i] > 0 && v[i + 1] > 0) ||
                       (v[i - 1] < 0 && v[i] < 0 && v[i + 1] < 0)) {
                double fd = (v[i + 1] - v[i - 1]) / (2 * dt) + a[i];
                double tol = (1 + p.mu_d * p.k) * fabs(a[i - 1] - 2 * a[i] + a[i + 1]) / 4 + 1e-9;
                CHECK_ABS(aa[i], fd, tol);
                nslide++;
            }
        }
        CHECK(nslide > 100 && nstuck > 100);
    }
}

/* The breakaway rule as written, stuck while |a| <= mu_s (g + k a): a record
 * scaled to HPGA = mu_s g (the report's grid has HPGA 0.3 with mu_s 0.3)
 * does not move on either path, under either sign of the scale, for rough
 * and smooth records of any peak; HPGA a millionth above it slides. The
 * scale puts the peak sample at exactly the target where a double can (for
 * 10,000 random peaks and targets), else an ulp below, never above. */
static void breakaway_exact(void)
{
    enum { N = 2001 };
    static double a[N];
    unsigned seed = 7;
    int exact = 0;
    for (int i = 0; i < 10000; i++) {
        seed = seed * 1103515245u + 12345u;
        double peak = 0.01 + (double)(seed >> 8) / (1u << 24) * 30.0;
        seed = seed * 1103515245u + 12345u;
        double target = 0.1 + (double)(seed >> 8) / (1u << 24) * 10.0;
        double sc = sl_scale_to(peak, target);
        /* exactly the target, or (when no double times peak rounds to it)
         * the closest product below it */
        CHECK(sc * peak == target ||
              (sc * peak < target && nextafter(sc, INFINITY) * peak > target));
        exact += sc * peak == target;
    }
    printf("breakaway_exact: %d of 10000 scales give the target exactly, the rest an ulp below\n",
           exact);
    CHECK(exact >= 8500); /* measured 9050: most products can be hit */
    for (int r = 0; r < 6; r++) {
        double peak = 0.37 + 1.9 * r;
        if (r % 2)
            rough_record(a, N, 0.01, peak, 11u + (unsigned)r);
        else
            smooth_record(a, N, 0.01, peak);
        struct sl_record_stats st;
        struct sl_err e;
        CHECK(sl_record_check(a, N, 0.01, &st, &e) == 0);
        for (int sign = -1; sign <= 1; sign += 2) {
            struct sl_slide_params p = {.mu_s = 0.3, .mu_d = 0.21, .k = 0.0, .g = SL_G};
            double sc = sign * sl_scale_to(st.peak_abs, 0.3 * SL_G);
            CHECK(fabs(sc) * st.peak_abs == 0.3 * SL_G);
            struct sl_slide_result fast, hist;
            sl_slide_fast(a, N, 0.01, sc, &st, &p, &fast);
            CHECK(sl_slide(a, N, 0.01, sc, &p, &hist, NULL, &e) == 0);
            CHECK(fast.peak_disp_m == 0.0 && hist.peak_disp_m == 0.0);
            double up = sign * sl_scale_to(st.peak_abs, (0.3 + 1e-6) * SL_G);
            sl_slide_fast(a, N, 0.01, up, &st, &p, &fast);
            CHECK(sl_slide(a, N, 0.01, up, &p, &hist, NULL, &e) == 0);
            CHECK(fast.peak_disp_m > 0.0 && hist.peak_disp_m > 0.0);
        }
    }
}

/* Newmark's one-way block (SLAMMER's rigid analysis): a square wave, +A
 * for t0 then -A for t0. The block slides while the floor exceeds f = ky g,
 * then decelerates at A + f under the -A half, and stops: one way it goes
 * (A - f) t0^2 / 2 (1 + (A - f) / (A + f)) and no further; both ways it then
 * slides back under the -A half. The inverse (the record turned over) is
 * the mirror image at k = 0. */
static void one_way_square(double A, double t0, double ky)
{
    double t[] = {0, 0, t0, t0, 2 * t0, 2 * t0, 10 * t0};
    double a[] = {0, A, A, -A, -A, 0, 0};
    double f = ky * SL_G;
    struct sl_slide_params p = par(ky, ky, 0.0), q = p;
    p.one_way = 1;
    struct sl_slide_result r, r2;
    struct sl_err e;
    CHECK(sl_slide_pl(t, a, 7, &p, &r, NULL, &e) == 0);
    double want = (A - f) * t0 * t0 / 2.0 * (1.0 + (A - f) / (A + f));
    CHECK_REL(r.peak_disp_m, want, 1e-12);
    CHECK_REL(r.residual_disp_m, -want, 1e-12);
    CHECK(sl_slide_pl(t, a, 7, &q, &r2, NULL, &e) == 0);
    CHECK(fabs(r2.residual_disp_m) < 0.99 * want); /* both ways it comes back some */
    for (int i = 0; i < 7; i++)
        a[i] = -a[i];
    CHECK(sl_slide_pl(t, a, 7, &p, &r2, NULL, &e) == 0);
    /* turned over, the -A half drives it: the same travel a t0 later, the
     * other way, and the +A half stops it */
    CHECK_REL(r2.peak_disp_m, (A - f) * t0 * t0 / 2.0 * (1.0 + (A - f) / f), 1e-12);
}

/* A floor sloped at alpha (x downslope): a rectangular pulse that pushes
 * the block down the slope yields at f_d = (mu cos - sin) g, one that
 * pushes it up at f_u = (mu cos + sin) g, and each gives Newmark's
 * (A - f) t0^2 / 2 (1 + (A - f) / f); the fast path and the history path
 * agree on a rough record to 1e-12; a slope past the friction angle, and
 * 90 degrees, are refused. */
static void slope(double A, double t0, double mu, double deg)
{
    double al = deg * SL_PI / 180.0, t[] = {0, 0, t0, t0, 10 * t0 + 5};
    struct sl_slide_params p = par(mu, mu, 0.0);
    p.slope_rad = al;
    struct sl_slide_result r;
    struct sl_err e;
    for (int dir = -1; dir <= 1; dir += 2) { /* -1: the floor pulses up, the block goes down */
        double a[] = {0, dir * A, dir * A, 0, 0};
        double f = (mu * cos(al) + dir * sin(al)) * SL_G;
        CHECK(sl_slide_pl(t, a, 5, &p, &r, NULL, &e) == 0);
        double want = (A - f) * t0 * t0 / 2.0 * (1.0 + (A - f) / f);
        CHECK_REL(r.peak_disp_m, want, 1e-9);
        CHECK_REL(r.residual_disp_m, -dir * want, 1e-9);
        CHECK_REL(r.acc_at_peak_ms2, f, 1e-12); /* stopping, on the sliding side */
    }
    enum { N = 1501 };
    static double a[N], x[N], v[N], ab[N];
    rough_record(a, N, 0.01, 0.6 * SL_G, 5u);
    struct sl_record_stats st;
    CHECK(sl_record_check(a, N, 0.01, &st, &e) == 0);
    struct sl_slide_result fast, hist;
    struct sl_slide_history h = {.x_m = x, .v_ms = v, .abs_acc_ms2 = ab};
    sl_slide_fast(a, N, 0.01, 1.0, &st, &p, &fast);
    CHECK(sl_slide(a, N, 0.01, 1.0, &p, &hist, &h, &e) == 0);
    CHECK(fast.peak_disp_m > 0.01);
    same_result(&fast, &hist, 1e-12);
    p.slope_rad = atan(mu) + 1e-6;
    CHECK(sl_slide(a, N, 0.01, 1.0, &p, &hist, NULL, &e) < 0 && strstr(e.msg, "friction angle"));
    p.slope_rad = 0.5 * SL_PI;
    CHECK(sl_slide(a, N, 0.01, 1.0, &p, &hist, NULL, &e) < 0 && strstr(e.msg, "[0, 90)"));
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
    p = par(0.2, 0.2, 11.0);
    CHECK(sl_slide(a, 3, 0.01, 1.0, &p, &r, NULL, &e) < 0 && strstr(e.msg, "k"));
    p = par(0.2, 0.2, -11.0);
    CHECK(sl_slide(a, 3, 0.01, 1.0, &p, &r, NULL, &e) < 0);
    /* a normal force that vanishes: refused, naming the instant (the block
     * would jump, Table 1.1): 2 g down at t = 0.01 s with k = 0.5 */
    double jump[] = {0, -2.0 * SL_G, 0};
    p = par(0.2, 0.2, 0.5);
    CHECK(sl_slide(jump, 3, 0.01, 1.0, &p, &r, NULL, &e) < 0 && strstr(e.msg, "t = 0.010 s"));
    p = par(0.2, 0.2, -0.5); /* in opposite phase the same pulse presses it down */
    CHECK(sl_slide(jump, 3, 0.01, 1.0, &p, &r, NULL, &e) == 0);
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

/* The vertical measured: at acc_v = k acc_h the answer is sl_slide's at k
 * (two codings of one exact solution: the thresholds a > mu_s (g + k a)
 * solved for a once, or tested as they stand), on the rough and the smooth
 * record, both phases, mu_s > mu_d and = mu_d. 1e-11: rounding in the
 * thresholds and the event times (measured: <= 1.7e-14). */
static void xy_is_k(void)
{
    enum { N = 1501 };
    static double a[N], v[N], x[N];
    const double dt = 0.01;
    const struct sl_slide_params ps[] = {par(0.25, 0.2, 0.25), par(0.2, 0.2, 1.0 / 3.0),
                                         par(0.3, 0.15, -0.5), par(0.12, 0.1, 0.0)};
    for (int rec = 0; rec < 2; rec++) {
        if (rec == 0)
            rough_record(a, N, dt, 0.6 * SL_G, 9191u);
        else
            smooth_record(a, N, dt, 0.7 * SL_G);
        for (size_t ip = 0; ip < sizeof ps / sizeof *ps; ip++) {
            for (size_t i = 0; i < N; i++)
                v[i] = ps[ip].k * a[i];
            struct sl_slide_params p0 = ps[ip];
            p0.k = 0.0;
            struct sl_slide_result rk, rx;
            struct sl_slide_history h = {.x_m = x};
            struct sl_err e;
            CHECK(sl_slide(a, N, dt, 1.0, &ps[ip], &rk, NULL, &e) == 0);
            CHECK(sl_slide_xy(a, v, N, dt, &p0, &rx, &h, &e) == 0);
            CHECK(rk.slide_time_s > 0.5 && rk.peak_disp_m > 1e-3);
            same_result(&rx, &rk, 1e-11);
            CHECK(rx.residual_disp_m == x[N - 1]);
        }
    }
}

/* A rectangular horizontal pulse A over t0 with a vertical pulse B over its
 * first t1 only (no k makes them proportional), against kinematics:
 * relative deceleration A - mu (g + B) to t1, A - mu g to t0, then -mu g to
 * the stop. The samples ramp over one step at each jump, an O(dt) error that
 * one Richardson step removes (1e-7: measured 6e-10). */
static double xy_pulse_run(double A, double t0, double B, double t1, double mu, int per)
{
    double dt = t0 / per, T = 10 * t0 + 3;
    size_t n = (size_t)(T / dt) + 1;
    double *a = malloc(n * sizeof *a), *v = malloc(n * sizeof *v);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt;
        a[i] = i >= 1 && t <= t0 + 1e-12 ? A : 0.0;
        v[i] = i >= 1 && t <= t1 + 1e-12 ? B : 0.0;
    }
    struct sl_slide_params p = par(mu, mu, 0.0);
    struct sl_slide_result r;
    struct sl_err e;
    CHECK(sl_slide_xy(a, v, n, dt, &p, &r, NULL, &e) == 0);
    free(a);
    free(v);
    return r.peak_disp_m;
}

static void xy_pulse(double A, double t0, double B, double t1, double mu)
{
    double f1 = mu * (SL_G + B), f2 = mu * SL_G;
    double v1 = (A - f1) * t1, x1 = 0.5 * (A - f1) * t1 * t1, L = t0 - t1;
    double v2 = v1 + (A - f2) * L, x2 = x1 + v1 * L + 0.5 * (A - f2) * L * L;
    double want = x2 + v2 * v2 / (2.0 * f2);
    double c = xy_pulse_run(A, t0, B, t1, mu, 2000), f = xy_pulse_run(A, t0, B, t1, mu, 4000);
    CHECK_REL(f, want, 1e-3);
    CHECK_REL(2.0 * f - c, want, 1e-7);
}

/* A constant vertical is gravity changed: g + c */
static void xy_gravity(void)
{
    enum { N = 1201 };
    static double a[N], v[N];
    smooth_record(a, N, 0.01, 0.6 * SL_G);
    const double c = -0.15 * SL_G;
    for (size_t i = 0; i < N; i++)
        v[i] = c;
    struct sl_slide_params px = par(0.3, 0.21, 0.0), pg = px;
    pg.g = SL_G + c;
    struct sl_slide_result rx, rg;
    struct sl_err e;
    CHECK(sl_slide_xy(a, v, N, 0.01, &px, &rx, NULL, &e) == 0);
    CHECK(sl_slide(a, N, 0.01, 1.0, &pg, &rg, NULL, &e) == 0);
    CHECK(rg.peak_disp_m > 0.01);
    CHECK_REL(rx.peak_disp_m, rg.peak_disp_m, 1e-12);
    CHECK_REL(rx.slide_time_s, rg.slide_time_s, 1e-12);
    CHECK_REL(rx.acc_at_peak_ms2, rg.acc_at_peak_ms2, 1e-12);
    CHECK_REL(rx.min_normal_ms2, SL_G + c, 1e-15);
}

static void xy_bad_input(void)
{
    double a[4] = {0, 1, 2, 0}, v[4] = {0, 0, -11.0, 0}, w[4] = {0, NAN, 0, 0};
    struct sl_slide_params p = par(0.3, 0.2, 0.0), pk = par(0.3, 0.2, 0.25);
    struct sl_slide_result r;
    struct sl_err e;
    CHECK(sl_slide_xy(a, v, 4, 0.01, &pk, &r, NULL, &e) < 0 && strstr(e.msg, "k = 0"));
    CHECK(sl_slide_xy(a, v, 4, 0.01, &p, &r, NULL, &e) < 0 && strstr(e.msg, "t = 0.020 s"));
    CHECK(sl_slide_xy(a, w, 4, 0.01, &p, &r, NULL, &e) < 0 &&
          strstr(e.msg, "the vertical: sample 1"));
}

int main(void)
{
    xy_is_k();
    xy_pulse(0.5 * SL_G, 0.3, 0.2 * SL_G, 0.15, 0.2); /* t1 on a sample at both steps */
    xy_pulse(0.6 * SL_G, 0.25, -0.3 * SL_G, 0.2, 0.25);
    xy_gravity();
    xy_bad_input();
    rect_pulse(0.5 * SL_G, 0.3, 0.2, 0.0);
    rect_pulse(0.8 * SL_G, 0.15, 0.35, 0.0);
    rect_pulse(0.5 * SL_G, 0.3, 0.2, 0.25);
    rect_pulse(0.7 * SL_G, 0.2, 0.21, 0.5);
    /* downwards, just above mu g / (1 + mu k) = 0.182 g (upwards it would
     * need 0.222 g): the negative side's threshold */
    rect_pulse_s(0.2 * SL_G, 0.3, 0.2, 0.5, -1.0);
    sawtooth_mirror();
    half_sine_pulse(0.6 * SL_G, 0.5, 0.2);  /* stops after the pulse */
    half_sine_pulse(0.9 * SL_G, 0.5, 0.1);  /* stops after the pulse, longer slide */
    half_sine_pulse(0.3 * SL_G, 0.4, 0.25); /* small exceedance */
    den_hartog(0.5 * SL_G, 2 * SL_PI * 1.0, 0.3);
    den_hartog(0.4 * SL_G, 2 * SL_PI * 2.5, 0.5);
    frictionless();
    never_slides();
    vertical_metamorphic(1.0 / 3.0);
    vertical_metamorphic(-0.25); /* in opposite phase: the input scaled by 1.05 */
    /* the vertical in opposite phase (k < 0) against the same closed form:
     * the friction during the pulse mu (g + k A) is the larger one way */
    rect_pulse(0.5 * SL_G, 0.3, 0.2, -0.25);
    rect_pulse(0.7 * SL_G, 0.2, 0.21, -0.5);
    resampling();
    paths_agree();
    rough_resampling();
    acc_at_peak_stop(0.3 * SL_G, 0.5, 0.2, 0.5);
    acc_at_peak_stop(0.35 * SL_G, 0.5, 0.25, 0.5);
    abs_acc_history();
    breakaway_exact();
    slope(0.5 * SL_G, 0.3, 0.3, 5.0);
    slope(0.8 * SL_G, 0.2, 0.45, 12.0);
    one_way_square(0.5 * SL_G, 0.3, 0.2);
    one_way_square(0.8 * SL_G, 0.2, 0.1);
    bad_input();
    motion_type();
    return check_done("test_solver");
}
