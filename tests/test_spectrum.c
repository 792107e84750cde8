/* test_spectrum.c — Nigam-Jennings against the closed-form ramp response,
 * and the NEHRP 1997 procedure against its tables and the report's case. */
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

int main(void)
{
    ramp();
    harmonic_resonance();
    nehrp();
    return check_done("test_spectrum");
}
