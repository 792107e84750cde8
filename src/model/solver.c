/* solver.c — exact event-driven solution of eq. 2.14 (see solver.h). */
#include "solver.h"

#include <math.h>

#include "err.h"
#include "units.h"

/* Breakaway happens where |a| = mu_s (g + k a): on the positive side at
 * a_pos = mu_s g / (1 - mu_s k) (never, if mu_s k >= 1), on the negative side
 * at a_neg = -mu_s g / (1 + mu_s k). */
struct coef {
    double mu_d, k, g;
    double gc, gs; /* g cos(slope), g sin(slope) */
    double a_pos, a_neg;
    double p[3], f[3]; /* by sgn + 1: 1 + sgn mu_d k and sgn mu_d g (eq. 2.14) */
};

struct state {
    double x, v;
    int sgn;   /* 0 stuck, +1 / -1 sliding in that direction */
    int fresh; /* just started from rest: velocity is exactly zero */
    double peak, acc_at_peak, slide_time;
};

static void coef_init(struct coef *c, const struct sl_slide_params *p)
{
    c->mu_d = p->mu_d;
    c->k = p->k;
    c->g = p->g;
    /* level: gc = g, gs = 0 exactly */
    c->gc = p->slope_rad == 0.0 ? p->g : p->g * cos(p->slope_rad);
    c->gs = p->slope_rad == 0.0 ? 0.0 : p->g * sin(p->slope_rad);
    /* stuck while |gs - a| <= mu_s (gc + k a): up the slope beyond a_pos,
     * down it beyond a_neg */
    c->a_pos =
        (p->mu_s * p->k < 1.0) ? (p->mu_s * c->gc + c->gs) / (1.0 - p->mu_s * p->k) : INFINITY;
    c->a_neg = (p->mu_s * p->k > -1.0 && !p->one_way)
                   ? -(p->mu_s * c->gc - c->gs) / (1.0 + p->mu_s * p->k)
                   : -INFINITY;
    for (int sg = -1; sg <= 1; sg++) { /* x'' = -p a - f while sliding sg */
        c->p[sg + 1] = 1.0 + sg * p->mu_d * p->k;
        c->f[sg + 1] = sg * p->mu_d * c->gc - c->gs;
    }
}

int sl_slide_params_check(const struct sl_slide_params *p, struct sl_err *err)
{
    if (!(p->mu_d >= 0.0) || !isfinite(p->mu_d))
        return sl_err_set(err, "mu_d must be >= 0 (got %g)", p->mu_d);
    if (!(p->mu_s >= p->mu_d) || !isfinite(p->mu_s))
        return sl_err_set(err, "mu_s must be >= mu_d (got mu_s %g, mu_d %g)", p->mu_s, p->mu_d);
    if (!(fabs(p->k) <= SL_K_MAX))
        return sl_err_set(err, "k must be in [-%g, %g] (got %g)", SL_K_MAX, SL_K_MAX, p->k);
    if (!(p->g > 0.0) || !isfinite(p->g))
        return sl_err_set(err, "g must be > 0 (got %g)", p->g);
    if (!(p->slope_rad >= 0.0 && p->slope_rad < 0.5 * SL_PI))
        return sl_err_set(err, "the slope must be in [0, 90) degrees (got %g)",
                          p->slope_rad * 180.0 / SL_PI);
    if (p->slope_rad > 0.0 && !(p->mu_s * cos(p->slope_rad) > sin(p->slope_rad)))
        return sl_err_set(err,
                          "a slope of %g degrees is steeper than the friction angle atan(mu_s) = "
                          "%g degrees: the block slides at rest",
                          p->slope_rad * 180.0 / SL_PI, atan(p->mu_s) * 180.0 / SL_PI);
    return 0;
}

/* Smallest tau in (0, L] where u(tau) = u0 + b tau + q tau^2 reaches zero,
 * given that it does (u0 >= 0). Closed form, cancellation-free. */
static double first_root(double u0, double b, double q, double L)
{
    double r;
    if (u0 <= 0.0) {
        if (b <= 0.0)
            return 0.0;
        r = -b / q; /* the other root of tau (b + q tau) */
    } else if (q == 0.0) {
        r = -u0 / b;
    } else {
        double disc = b * b - 4.0 * q * u0;
        double sq = disc > 0.0 ? sqrt(disc) : 0.0;
        double qq = -0.5 * (b + (b >= 0.0 ? sq : -sq));
        double r1 = qq / q;
        double r2 = qq != 0.0 ? u0 / qq : INFINITY;
        if (r1 > 0.0 && r2 > 0.0)
            r = r1 < r2 ? r1 : r2;
        else
            r = r1 > 0.0 ? r1 : r2;
    }
    if (!(r > 0.0))
        r = 0.0;
    return r < L ? r : L;
}

static inline void note_peak(struct state *s, const struct coef *c, double a_now)
{
    double ax = fabs(s->x);
    if (ax > s->peak) {
        s->peak = ax;
        s->acc_at_peak = fabs(c->gs - s->sgn * c->mu_d * (c->gc + c->k * a_now));
    }
}

/* Slide over the rest L of a step, x'' = c0 + c1 tau: to its end
 * (returns -1) or to the stop inside it (returns when, the block at rest) */
static double slide_span(struct state *s, double c0, double c1, double L)
{
    double sg = s->sgn;
    double u0 = sg * s->v, b = sg * c0, q = 0.5 * sg * c1;
    if (s->fresh) {
        u0 = 0.0;
        if (b < 0.0)
            b = 0.0;
        s->fresh = 0;
    }
    double uL = u0 + L * (b + q * L);
    double tr = -1.0;
    if (uL <= 0.0) {
        tr = first_root(u0, b, q, L);
    } else if (q > 0.0 && b < 0.0) {
        double tv = -b / (2.0 * q);
        if (tv < L && u0 + tv * (b + q * tv) <= 0.0)
            tr = first_root(u0, b, q, L);
    }
    if (tr < 0.0) {
        s->x += L * (s->v + L * (0.5 * c0 + c1 * L / 6.0));
        s->v += L * (c0 + 0.5 * c1 * L);
        s->slide_time += L;
        return -1.0;
    }
    s->x += tr * (s->v + tr * (0.5 * c0 + c1 * tr / 6.0));
    s->v = 0.0;
    s->slide_time += tr;
    return tr;
}

/* Advance the state over one step of length h in which the floor
 * acceleration goes linearly from a0 to a1. */
static void step(struct state *s, const struct coef *c, double a0, double a1, double h)
{
    if (SL_NEVER(!(h > 0))) /* every caller steps forward in time */
        return;
    double tau = 0.0;
    double da = a1 - a0;
    /* Each pass handles one event; a linear input allows only a few per step,
     * the bound is a guard against a non-terminating floating-point case. */
    for (int pass = 0; pass < 64 && tau < h; pass++) {
        double at = a0 + da * (tau / h);
        if (s->sgn == 0) {
            double tc;
            if (at > c->a_pos || at < c->a_neg) {
                tc = tau;
                s->sgn = at > c->a_pos ? -1 : 1;
            } else if (a1 > c->a_pos) {
                tc = h * ((c->a_pos - a0) / da);
                s->sgn = -1;
            } else if (a1 < c->a_neg) {
                tc = h * ((c->a_neg - a0) / da);
                s->sgn = 1;
            } else {
                return; /* stuck to the end of the step */
            }
            tau = tc > tau ? (tc < h ? tc : h) : tau;
            s->fresh = 1;
            continue;
        }
        double sg = s->sgn;
        double p = 1.0 + sg * c->mu_d * c->k;
        double c0 = -p * at - c->f[s->sgn + 1]; /* x'' at tau (eq. 2.14) */
        double c1 = -p * (da / h);              /* its slope */
        double tr = slide_span(s, c0, c1, h - tau);
        if (tr < 0.0)
            return;
        tau += tr;
        double an = a0 + da * (tau / h);
        note_peak(s, c, an);
        s->sgn = an > c->a_pos ? -1 : (an < c->a_neg ? 1 : 0);
        s->fresh = 1;
    }
}

static void record_history(struct sl_slide_history *hist, size_t i, const struct state *s,
                           const struct coef *c, double a)
{
    if (!hist)
        return;
    if (hist->x_m)
        hist->x_m[i] = s->x;
    if (hist->v_ms)
        hist->v_ms[i] = s->v;
    if (hist->abs_acc_ms2)
        hist->abs_acc_ms2[i] = s->sgn ? c->gs - s->sgn * c->mu_d * (c->gc + c->k * a) : a;
}

static void finish(struct state *s, const struct coef *c, double a_end, double peak_a, double min_a,
                   struct sl_slide_result *r)
{
    double ax = fabs(s->x);
    if (ax > s->peak) {
        s->peak = ax;
        s->acc_at_peak = s->sgn ? fabs(c->gs - s->sgn * c->mu_d * (c->gc + c->k * a_end))
                                : c->mu_d * (c->gc + c->k * a_end);
    }
    r->peak_disp_m = s->peak;
    r->acc_at_peak_ms2 = s->slide_time > 0.0 ? s->acc_at_peak : peak_a;
    r->residual_disp_m = s->x;
    r->slide_time_s = s->slide_time;
    r->peak_floor_acc_ms2 = peak_a;
    r->min_normal_ms2 = c->g + c->k * min_a;
}

int sl_record_check(const double *acc, size_t n, double dt, struct sl_record_stats *st,
                    struct sl_err *err)
{
    if (n < 2)
        return sl_err_set(err, "a record needs at least 2 samples (got %zu)", n);
    if (!(dt > 0.0) || !isfinite(dt))
        return sl_err_set(err, "dt must be > 0 (got %g)", dt);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(acc[i]))
            return sl_err_set(err, "sample %zu is not a finite number", i);
        lo = acc[i] < lo ? acc[i] : lo;
        hi = acc[i] > hi ? acc[i] : hi;
    }
    st->min = lo;
    st->max = hi;
    st->peak_abs = fabs(lo) > fabs(hi) ? fabs(lo) : fabs(hi);
    return 0;
}

double sl_scale_to(double peak, double target)
{
    double s = target / peak;
    for (int i = 0; i < 4 && s * peak > target; i++)
        s = nextafter(s, 0.0);
    for (int i = 0; i < 4 && nextafter(s, INFINITY) * peak <= target && s * peak < target; i++)
        s = nextafter(s, INFINITY);
    return s;
}

/* The largest raw sample r with scale * r <= thr (scale > 0), so that the
 * raw scan decides exactly as scale * r <= thr would */
static double raw_limit(double thr, double scale)
{
    double r = thr / scale;
    if (!isfinite(r))
        return r;
    for (int i = 0; i < 4 && scale * r > thr; i++)
        r = nextafter(r, -INFINITY);
    for (int i = 0; i < 4 && scale * nextafter(r, INFINITY) <= thr; i++)
        r = nextafter(r, INFINITY);
    return r;
}

void sl_slide_fast(const double *acc, size_t n, double dt, double scale,
                   const struct sl_record_stats *st, const struct sl_slide_params *p,
                   struct sl_slide_result *r)
{
    /* the promise of solver.h: a checked record, checked parameters and a
     * finite scale; nothing slides on anything else */
    if (SL_NEVER(n < 2 || !(dt > 0) || !isfinite(scale) || !(p->mu_s >= p->mu_d) ||
                 !(p->mu_d >= 0) || !(fabs(p->k) <= SL_K_MAX) || !(p->g > 0))) {
        *r = (struct sl_slide_result){0};
        return;
    }
    struct coef c;
    coef_init(&c, p);
    struct state s = {0};
    /* While stuck, scan raw samples against thresholds divided by the scale. */
    double hi = INFINITY, lo = -INFINITY;
    if (scale > 0.0) {
        hi = raw_limit(c.a_pos, scale);
        lo = -raw_limit(-c.a_neg, scale);
    } else if (scale < 0.0) {
        hi = raw_limit(-c.a_neg, -scale);
        lo = -raw_limit(c.a_pos, -scale);
    }
    double h = dt;
    size_t i = 1;
    while (i < n) {
        if (s.sgn == 0) {
            while (i < n && acc[i] <= hi && acc[i] >= lo)
                i++;
            if (i == n)
                break;
            double a0 = scale * acc[i - 1], a1 = scale * acc[i];
            if (a0 <= c.a_pos && a0 >= c.a_neg) {
                /* Breakaway inside the step where a crosses a threshold; the
                 * input keeps moving away from it, so the block cannot stop
                 * again before the step ends (u = b tau + q tau^2, b, q >= 0). */
                int sg = a1 > c.a_pos ? -1 : 1, j = sg + 1;
                double thr = sg < 0 ? c.a_pos : c.a_neg, da = a1 - a0;
                double tc = h * ((thr - a0) / da), L = h - tc;
                if (L > 0.0) {
                    double pp = c.p[j], c0 = -pp * thr - c.f[j], c1 = -pp * da / h;
                    if (sg * c0 < 0.0)
                        c0 = 0.0; /* mu_s = mu_d: the block starts from rest exactly */
                    s.x += L * L * (0.5 * c0 + c1 * L / 6.0);
                    s.v = L * (c0 + 0.5 * c1 * L);
                    s.slide_time += L;
                    s.sgn = sg;
                    s.fresh = 0;
                    i++;
                    continue;
                }
            }
            step(&s, &c, a0, a1, h);
            i++;
            continue;
        }
        if (s.fresh) {
            step(&s, &c, scale * acc[i - 1], scale * acc[i], h);
            i++;
            continue;
        }
        /* A sliding episode in direction sg, step by step in closed form, in
         * the frame where the motion is positive: u = sg v, xi = sg x,
         * u' = b + (rate) tau with b = -P a0 - mu_d g and P = sg (1 + sg mu_d k)
         * times the scale, applied to raw samples. */
        double sg = s.sgn, P = sg * c.p[s.sgn + 1] * scale, mug = sg * c.f[s.sgn + 1];
        double u = sg * s.v, xi = sg * s.x, r0 = acc[i - 1];
        size_t first = i;
        for (; i < n; i++) {
            double r1 = acc[i];
            double t = P * (r1 - r0), b = -P * r0 - mug;
            double u1 = u + h * (b - 0.5 * t);
            /* u ends positive; it dips through zero inside the step only if its
             * minimum lies inside (-b < D = -t) and is not positive
             * (2 D u <= h b^2) */
            if (!(u1 > 0.0) || (b < 0.0 && -b < -t && -2.0 * t * u <= h * b * b))
                break;
            xi += h * (u + h * (0.5 * b - t * (1.0 / 6.0)));
            u = u1;
            r0 = r1;
        }
        s.slide_time += h * (double)(i - first);
        if (i == n) {
            s.x = sg * xi;
            s.v = sg * u;
            break;
        }
        /* The block stops inside step i: locate the stop, then hand the rest
         * of the step (still linear) to the general step. */
        double r1 = acc[i], t = P * (r1 - r0), b = -P * r0 - mug;
        double tr = first_root(u, b, -0.5 * t / h, h);
        xi += tr * (u + tr * (0.5 * b - t * tr / (6.0 * h)));
        s.x = sg * xi;
        s.v = 0.0;
        s.slide_time += tr;
        double ar = scale * (r0 + (r1 - r0) * (tr / h)), a1 = scale * r1;
        note_peak(&s, &c, ar);
        s.sgn = ar > c.a_pos ? -1 : (ar < c.a_neg ? 1 : 0);
        s.fresh = 1;
        if (h - tr > 0.0)
            step(&s, &c, ar, a1, h - tr);
        i++;
    }
    double a_end = scale * acc[n - 1];
    double pk = fabs(scale) * st->peak_abs;
    /* the normal force's least: at the lowest a for k >= 0, the highest else */
    double amin = scale >= 0.0 ? scale * st->min : scale * st->max;
    double amax = scale >= 0.0 ? scale * st->max : scale * st->min;
    finish(&s, &c, a_end, pk, p->k >= 0.0 ? amin : amax, r);
}

int sl_slide(const double *acc, size_t n, double dt, double scale, const struct sl_slide_params *p,
             struct sl_slide_result *r, struct sl_slide_history *hist, struct sl_err *err)
{
    if (sl_slide_params_check(p, err) < 0)
        return -1;
    struct sl_record_stats st;
    if (sl_record_check(acc, n, dt, &st, err) < 0)
        return -1;
    if (!isfinite(scale) || !isfinite(scale * st.peak_abs))
        return sl_err_set(err, "scale must be finite");
    if (sl_normal_check(acc, n, dt, scale, p->k, p->g * cos(p->slope_rad), err) < 0)
        return -1;
    if (!hist) {
        sl_slide_fast(acc, n, dt, scale, &st, p, r);
        return 0;
    }
    /* with a history: every sample through the general step */
    struct coef c;
    coef_init(&c, p);
    struct state s = {0};
    double a0 = scale * acc[0];
    record_history(hist, 0, &s, &c, a0);
    for (size_t i = 1; i < n; i++) {
        double a1 = scale * acc[i];
        if (s.sgn != 0 || a1 > c.a_pos || a1 < c.a_neg)
            step(&s, &c, a0, a1, dt);
        record_history(hist, i, &s, &c, a1);
        a0 = a1;
    }
    double lo = scale >= 0.0 ? scale * st.min : scale * st.max;
    double hi = scale >= 0.0 ? scale * st.max : scale * st.min;
    finish(&s, &c, a0, fabs(scale) * st.peak_abs, p->k >= 0.0 ? lo : hi, r);
    return 0;
}

int sl_slide_pl(const double *t, const double *a, size_t n, const struct sl_slide_params *p,
                struct sl_slide_result *r, struct sl_slide_history *hist, struct sl_err *err)
{
    if (sl_slide_params_check(p, err) < 0)
        return -1;
    if (n < 2)
        return sl_err_set(err, "a record needs at least 2 samples (got %zu)", n);
    double peak_a = 0.0, min_a = p->k >= 0.0 ? INFINITY : -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(a[i]) || !isfinite(t[i]))
            return sl_err_set(err, "sample %zu is not a finite number", i);
        if (i > 0 && t[i] < t[i - 1])
            return sl_err_set(err, "time goes backwards at sample %zu", i);
        if (fabs(a[i]) > peak_a)
            peak_a = fabs(a[i]);
        if (p->k >= 0.0 ? a[i] < min_a : a[i] > min_a) /* where g + k a is least */
            min_a = a[i];
    }
    struct coef c;
    coef_init(&c, p);
    struct state s = {0};
    record_history(hist, 0, &s, &c, a[0]);
    for (size_t i = 1; i < n; i++) {
        double h = t[i] - t[i - 1];
        if (h > 0.0) {
            step(&s, &c, a[i - 1], a[i], h);
        } else if (s.sgn == 0 && (a[i] > c.a_pos || a[i] < c.a_neg)) {
            s.sgn = a[i] > c.a_pos ? -1 : 1; /* a jump in the input breaks the block away */
            s.fresh = 1;
        }
        record_history(hist, i, &s, &c, a[i]);
    }
    finish(&s, &c, a[n - 1], peak_a, min_a, r);
    return 0;
}

/* The vertical measured (sl_slide_xy): the normal force gc + v(t) with v
 * linear between samples like the horizontal, so that the breakaway excess
 * and the relative acceleration are linear within a step and every event is
 * still a closed-form root. */
struct coef_xy {
    double mu_s, mu_d, gc, gs;
    int one_way;
};

/* > 0: the floor pulls harder than friction holds. up: a beyond gs +
 * mu_s N, the block slides back (-1); down: the other way (+1) */
static inline double excess_up(const struct coef_xy *c, double a, double v)
{
    return (a - c->gs) - c->mu_s * (c->gc + v);
}

static inline double excess_down(const struct coef_xy *c, double a, double v)
{
    return c->one_way ? -INFINITY : (c->gs - a) - c->mu_s * (c->gc + v);
}

static inline void note_peak_xy(struct state *s, const struct coef_xy *c, double v_now)
{
    double ax = fabs(s->x);
    if (ax > s->peak) {
        s->peak = ax;
        s->acc_at_peak = fabs(c->gs - s->sgn * c->mu_d * (c->gc + v_now));
    }
}

/* step() with the vertical its own: a from a0 to a1, v from v0 to v1 */
static void step_xy(struct state *s, const struct coef_xy *c, double a0, double a1, double v0,
                    double v1, double h)
{
    if (SL_NEVER(!(h > 0)))
        return;
    double tau = 0.0, da = a1 - a0, dv = v1 - v0;
    for (int pass = 0; tau < h && pass < 64; pass++) { /* as step() */
        double at = a0 + da * (tau / h), vt = v0 + dv * (tau / h);
        if (s->sgn == 0) {
            double ut = excess_up(c, at, vt), dt = excess_down(c, at, vt);
            double u1 = excess_up(c, a1, v1), d1 = excess_down(c, a1, v1);
            double tc;
            if (ut > 0.0 || dt > 0.0) {
                tc = tau;
                s->sgn = ut > 0.0 ? -1 : 1;
            } else if (u1 > 0.0) {
                tc = tau + (h - tau) * (-ut / (u1 - ut));
                s->sgn = -1;
            } else if (d1 > 0.0) {
                tc = tau + (h - tau) * (-dt / (d1 - dt));
                s->sgn = 1;
            } else {
                return;
            }
            tau = tc > tau ? (tc < h ? tc : h) : tau;
            s->fresh = 1;
            continue;
        }
        double sg = s->sgn;
        double c0 = c->gs - at - sg * c->mu_d * (c->gc + vt); /* x'' at tau */
        double c1 = -(da + sg * c->mu_d * dv) / h;            /* its slope */
        double tr = slide_span(s, c0, c1, h - tau);
        if (tr < 0.0)
            return;
        tau += tr;
        double an = a0 + da * (tau / h), vn = v0 + dv * (tau / h);
        note_peak_xy(s, c, vn);
        s->sgn = excess_up(c, an, vn) > 0.0 ? -1 : (excess_down(c, an, vn) > 0.0 ? 1 : 0);
        s->fresh = 1;
    }
}

int sl_slide_xy(const double *acc_h, const double *acc_v, size_t n, double dt,
                const struct sl_slide_params *p, struct sl_slide_result *r,
                struct sl_slide_history *hist, struct sl_err *err)
{
    if (sl_slide_params_check(p, err) < 0)
        return -1;
    if (p->k != 0.0)
        return sl_err_set(err, "with the vertical measured k is not used: give k = 0 (got %g)",
                          p->k);
    struct sl_record_stats sh, sv;
    if (sl_record_check(acc_h, n, dt, &sh, err) < 0)
        return -1;
    struct sl_err ev;
    if (sl_record_check(acc_v, n, dt, &sv, &ev) < 0)
        return sl_err_set(err, "the vertical: %s", ev.msg);
    struct coef_xy c = {.mu_s = p->mu_s,
                        .mu_d = p->mu_d,
                        .gc = p->slope_rad == 0.0 ? p->g : p->g * cos(p->slope_rad),
                        .gs = p->slope_rad == 0.0 ? 0.0 : p->g * sin(p->slope_rad),
                        .one_way = p->one_way};
    for (size_t i = 0; i < n; i++)
        if (!(c.gc + acc_v[i] > 0.0))
            return sl_err_set(err,
                              "the vertical %.4g g makes the normal force vanish at t = %.3f s: "
                              "the block would jump (Table 1.1), no pure sliding",
                              acc_v[i] / p->g, (double)i * dt);
    struct state s = {0};
    if (hist) {
        if (hist->x_m)
            hist->x_m[0] = 0.0;
        if (hist->v_ms)
            hist->v_ms[0] = 0.0;
        if (hist->abs_acc_ms2)
            hist->abs_acc_ms2[0] = acc_h[0];
    }
    for (size_t i = 1; i < n; i++) {
        double a1 = acc_h[i], v1 = acc_v[i];
        if (s.sgn != 0 || excess_up(&c, a1, v1) > 0.0 || excess_down(&c, a1, v1) > 0.0)
            step_xy(&s, &c, acc_h[i - 1], a1, acc_v[i - 1], v1, dt);
        if (hist) {
            if (hist->x_m)
                hist->x_m[i] = s.x;
            if (hist->v_ms)
                hist->v_ms[i] = s.v;
            if (hist->abs_acc_ms2)
                hist->abs_acc_ms2[i] = s.sgn ? c.gs - s.sgn * c.mu_d * (c.gc + v1) : a1;
        }
    }
    double v_end = acc_v[n - 1];
    double ax = fabs(s.x);
    if (ax > s.peak) {
        s.peak = ax;
        s.acc_at_peak =
            s.sgn ? fabs(c.gs - s.sgn * c.mu_d * (c.gc + v_end)) : c.mu_d * (c.gc + v_end);
    }
    r->peak_disp_m = s.peak;
    r->acc_at_peak_ms2 = s.slide_time > 0.0 ? s.acc_at_peak : sh.peak_abs;
    r->residual_disp_m = s.x;
    r->slide_time_s = s.slide_time;
    r->peak_floor_acc_ms2 = sh.peak_abs;
    r->min_normal_ms2 = p->g + sv.min;
    return 0;
}

int sl_normal_check(const double *acc, size_t n, double dt, double scale, double k, double g,
                    struct sl_err *err)
{
    for (size_t i = 0; i < n; i++) {
        double a = scale * acc[i];
        if (!(g + k * a > 0.0))
            return sl_err_set(err,
                              "k = %g makes the normal force g + k a vanish at t = %.3f s (a = "
                              "%.4g g): the block would jump (Table 1.1), no pure sliding",
                              k, (double)i * dt, a / g);
    }
    return 0;
}

/* Table 1.1 at one instant: floor acceleration a, normal force nf */
static inline int motion_at(double a, double nf, double mu_s, double b_over_h)
{
    return (nf < 0.0 ? SL_MOTION_JUMP : 0) | (fabs(a) > mu_s * nf ? SL_MOTION_SLIDE : 0) |
           (fabs(a) > b_over_h * nf ? SL_MOTION_ROCK : 0);
}

int sl_motion_type_xy(const double *acc_h, const double *acc_v, size_t n, double scale, double mu_s,
                      double g, double b_over_h)
{
    int m = 0;
    for (size_t i = 0; i < n; i++)
        m |= motion_at(scale * acc_h[i], g + fabs(scale) * acc_v[i], mu_s, b_over_h);
    return m;
}

int sl_motion_type(const double *acc, size_t n, double scale, double mu_s, double k, double g,
                   double b_over_h)
{
    int m = 0;
    for (size_t i = 0; i < n; i++) {
        double a = scale * acc[i];
        m |= motion_at(a, g + k * a, mu_s, b_over_h);
    }
    return m;
}
