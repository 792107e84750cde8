/* solver.h — exact Coulomb sliding of a rigid block on a moving floor.
 *
 * Solves eq. 2.14 of Chong & Soong, x'' + xg'' + mu_d (g + yg'') sgn(x') = 0,
 * with stick-slip: the block sticks while |xg''| <= mu_s (g + yg''), and the
 * vertical floor acceleration is yg'' = k xg''. The floor acceleration is
 * taken as linear between samples, so within a step the relative acceleration
 * is linear in time, velocity quadratic and displacement cubic: every start
 * and stop instant is found in closed form (a linear or quadratic root), with
 * no sub-stepping and no velocity threshold. Resampling a piecewise-linear
 * record to a finer step does not change the answer.
 *
 * Pure: no I/O, no allocation, no globals. Thread-safe. */
#ifndef SL_SOLVER_H
#define SL_SOLVER_H

#include <stddef.h>

struct sl_err;

struct sl_slide_params {
    double mu_s;      /* static friction, >= mu_d */
    double mu_d;      /* dynamic friction, >= 0 */
    double k;         /* vertical = k * horizontal, |k| <= SL_K_MAX: negative is the
                         vertical in opposite phase; g + k a must stay > 0 */
    double g;         /* gravity, m/s² (SL_G) */
    double slope_rad; /* the floor's slope along the motion, [0, pi/2): x is
                         downslope, the block yields at (mu_s cos - sin) g
                         down and (mu_s cos + sin) g up, the normal force is
                         g cos + k a; 0: level */
    int one_way;      /* Newmark's rigid block on a slope: it breaks away only when
                         a > mu_s (g + k a) and slides that way only (mu_s = mu_d
                         = ky, the yield acceleration in g); else both ways */
};

struct sl_slide_result {
    double peak_disp_m;        /* max |x(t)| over the record */
    double acc_at_peak_ms2;    /* |block absolute accel| at that instant, sliding side;
                                  the peak floor acceleration if the block never slides */
    double residual_disp_m;    /* x at the end of the record */
    double slide_time_s;       /* time spent sliding */
    double peak_floor_acc_ms2; /* max |xg''| (after scaling) */
    double min_normal_ms2;     /* min of g + k xg'' (< 0 means the block would jump) */
};

/* Optional per-sample history (each array n long, or NULL). */
struct sl_slide_history {
    double *x_m;         /* relative displacement */
    double *v_ms;        /* relative velocity */
    double *abs_acc_ms2; /* block absolute acceleration (x'' + xg'') */
};

/* k may be any value for which the normal force g + k a stays positive
 * (Table 1.1: otherwise the block jumps); this bounds it far outside that */
#define SL_K_MAX 10.0

/* Check the parameters: mu_d >= 0, mu_s >= mu_d, |k| <= SL_K_MAX, g > 0. */
int sl_slide_params_check(const struct sl_slide_params *p, struct sl_err *err);

/* Uniformly sampled floor acceleration acc[0..n-1] (m/s²) times scale, step
 * dt. The block starts at rest and stays stuck while |a| <= mu_s (g + k a),
 * with a = scale * acc[i] as computed in floating point: at k = 0 a sample
 * of exactly mu_s g does not move it. Returns 0, or -1 on bad input (n < 2,
 * dt <= 0, non-finite samples, bad parameters) with err set. */
int sl_slide(const double *acc, size_t n, double dt, double scale, const struct sl_slide_params *p,
             struct sl_slide_result *r, struct sl_slide_history *hist, struct sl_err *err);

/* The scale that puts a record's peak |acc| exactly at target (both > 0):
 * scale * peak == target in floating point where some double does it (the
 * quotient, moved by an ulp or two), else the largest scale whose product
 * is below target, so that a record scaled to HPGA = mu_s g never
 * overshoots the breakaway level by an ulp. */
double sl_scale_to(double peak, double target);

/* 0 when g + k scale acc[i] > 0 at every sample, else -1 naming the first
 * instant where the normal force vanishes (sl_slide checks it itself). */
int sl_normal_check(const double *acc, size_t n, double dt, double scale, double k, double g,
                    struct sl_err *err);

/* What the hot path needs to know about a record, found once per record. */
struct sl_record_stats {
    double peak_abs; /* max |acc| */
    double min, max;
};

/* Check a record (n >= 2, dt > 0, every sample finite) and summarise it. */
int sl_record_check(const double *acc, size_t n, double dt, struct sl_record_stats *st,
                    struct sl_err *err);

/* The hot path of a campaign: sl_slide without history, for a record that
 * sl_record_check accepted, parameters that sl_slide_params_check accepted
 * and a finite scale. Same results as sl_slide to rounding. */
void sl_slide_fast(const double *acc, size_t n, double dt, double scale,
                   const struct sl_record_stats *st, const struct sl_slide_params *p,
                   struct sl_slide_result *r);

/* Non-uniform piecewise-linear input: times t[] non-decreasing (equal
 * neighbours express a jump), acceleration a[] in m/s². */
int sl_slide_pl(const double *t, const double *a, size_t n, const struct sl_slide_params *p,
                struct sl_slide_result *r, struct sl_slide_history *hist, struct sl_err *err);

/* The floor's vertical acceleration measured rather than k times the
 * horizontal (a shaking-table run's table_v beside its table_h): acc_v[i]
 * (m/s², up positive) with acc_h[i], both linear between samples, so the
 * normal force g + yg'' (g cos of the slope) is linear within a step and
 * every start and stop is still a closed-form root. p->k must be 0. With
 * acc_v = k acc_h the answer is sl_slide's at k, to rounding. Returns 0, or
 * -1 on bad input (as sl_slide; a normal force that vanishes names when). */
int sl_slide_xy(const double *acc_h, const double *acc_v, size_t n, double dt,
                const struct sl_slide_params *p, struct sl_slide_result *r,
                struct sl_slide_history *hist, struct sl_err *err);

/* Table 1.1: which motion a record can initiate. Bits of the result. */
enum {
    SL_MOTION_SLIDE = 1, /* |xg''| > mu_s (g + yg'') somewhere */
    SL_MOTION_ROCK = 2,  /* |xg''| > (b/h)(g + yg'') somewhere: rocking can start */
    SL_MOTION_JUMP = 4,  /* g + yg'' < 0 somewhere */
};
int sl_motion_type(const double *acc, size_t n, double scale, double mu_s, double k, double g,
                   double b_over_h);
/* the same with the vertical measured: acc_h times scale, acc_v times
 * |scale| (a record turned over keeps its vertical) */
int sl_motion_type_xy(const double *acc_h, const double *acc_v, size_t n, double scale, double mu_s,
                      double g, double b_over_h);

#endif
