/* oracles.h — closed-form answers that the tests compare with.
 *
 * half_sine_peak: peak relative displacement of a rigid block (mu_s = mu_d =
 * mu, no vertical) on a floor driven by A sin(pi t / t0) for 0 <= t <= t0 and
 * at rest after: sliding starts where A sin = mu g; the velocity has a closed
 * form; the stop is found by one root-find (bisection) if it comes inside
 * the pulse, in closed form after it. */
#ifndef SL_ORACLES_H
#define SL_ORACLES_H

#include <math.h>

#include "model/units.h"

static inline double half_sine_v(double A, double w, double f, double t1, double t)
{
    return -(A / w * (cos(w * t1) - cos(w * t)) - f * (t - t1));
}

static inline double half_sine_x(double A, double w, double f, double t1, double t)
{
    return -(A / w * cos(w * t1) * (t - t1) - A / (w * w) * (sin(w * t) - sin(w * t1)) -
             0.5 * f * (t - t1) * (t - t1));
}

/* The instant the block stops: inside the pulse by bisection on v, after it
 * in closed form (v0 + f (t - t0) = 0). */
static inline double half_sine_stop(double A, double t0, double mu)
{
    double w = SL_PI / t0, f = mu * SL_G;
    double t1 = asin(f / A) / w;
    double v0 = half_sine_v(A, w, f, t1, t0);
    if (v0 < 0.0)
        return t0 - v0 / f;
    /* v < 0 after breakaway, decreasing until a = f again at t0 - t1, then
     * rising: the first sign change lies in (t0 - t1, t0] */
    double lo = t0 - t1, hi = t0;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (half_sine_v(A, w, f, t1, m) < 0.0)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

static inline double half_sine_peak(double A, double t0, double mu)
{
    double w = SL_PI / t0, f = mu * SL_G;
    double t1 = asin(f / A) / w; /* breakaway */
    double v0 = half_sine_v(A, w, f, t1, t0);
    if (v0 < 0.0) { /* still sliding when the pulse ends: decelerates at f */
        double x0 = half_sine_x(A, w, f, t1, t0), ts = -v0 / f;
        return fabs(x0 + v0 * ts + 0.5 * f * ts * ts);
    }
    /* it stops inside the pulse */
    return fabs(half_sine_x(A, w, f, t1, half_sine_stop(A, t0, mu)));
}

#endif
