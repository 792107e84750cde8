/* campaign.h — Monte-Carlo sliding campaigns: every motion x mu_d x HPGA x k.
 *
 * Each motion is scaled so that max |xg''| = HPGA, the vertical is k times the
 * horizontal (eq. 2.13-2.14), and the exact solver (solver.h) gives one
 * prediction per combination. Work is shared among threads a motion and
 * a (mu_d, HPGA) at a time, and every result has a fixed slot, so results are bit-identical
 * whatever the thread count. Per-cell statistics (mean peak, mean acceleration at the peak,
 * exceedance counts) are reduced afterwards in a fixed order. Pure numerics: no I/O. */
#ifndef SL_CAMPAIGN_H
#define SL_CAMPAIGN_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;

struct sl_motion_ref {
    const double *acc; /* m/s² */
    size_t n;
    double dt_s;
};

struct sl_grid {
    const double *hpga_g;
    size_t nh;
    const double *k;
    size_t nk;
    const double *mu_d;
    size_t nmu;
    double mu_s;      /* static friction for every mu_d; <= 0: mu_s = mu_d */
    double slope_rad; /* the floor's slope (solver.h); 0: level */
    /* mu_d as a distribution: motion im is solved at mu_d[iu] +
     * mu_d_offset[im] (its own draw; the caller keeps it >= 0), and mu_s at
     * that too when mu_s <= 0, else at the larger of mu_s and it. NULL:
     * every motion at mu_d[iu] */
    const double *mu_d_offset;
};

struct sl_prediction {
    double peak_disp_m;
    double acc_at_peak_ms2;
    double residual_disp_m;
    double slide_time_s;
};

/* slot of (motion, mu_d, hpga, k) in the results array */
static inline size_t sl_grid_slot(const struct sl_grid *g, size_t im, size_t iu, size_t ih,
                                  size_t ik)
{
    return ((im * g->nmu + iu) * g->nh + ih) * g->nk + ik;
}

static inline size_t sl_grid_size(const struct sl_grid *g, size_t nmotions)
{
    return nmotions * g->nmu * g->nh * g->nk;
}

/* What a grid may hold: HPGA in [SL_HPGA_MIN_G, SL_HPGA_MAX_G] (a shaking
 * table's 0.3-0.7 g, and every earthquake recorded, well inside), |k| <=
 * SL_K_MAX with g + k a > 0 throughout (checked per motion when solving),
 * mu_d in [0, SL_MU_MAX] and mu_s (when given) in [mu_d,
 * SL_MU_MAX]; no value twice (to SL_GRID_EPS, paper.h). Sliding thresholds
 * are in [SL_THRESHOLD_MIN_IN, SL_THRESHOLD_MAX_IN]. */
#define SL_HPGA_MIN_G 1e-3
#define SL_HPGA_MAX_G 10.0
#define SL_MU_MAX 5.0
#define SL_THRESHOLD_MIN_IN 1e-3
#define SL_THRESHOLD_MAX_IN 1000.0
int sl_grid_check(const struct sl_grid *g, struct sl_err *err);

/* A target as the grid knows it: the grid value nearest v when it lies
 * within SL_GRID_MATCH_REL of that value (relative: 0.333 is 1/3, 0 only
 * 0), else v. 1 when v was taken as another value, 0 when kept. The
 * tolerance is far below the step of any grid the report uses (1/4 to 1/3
 * is 33 %). An HPGA above SL_HPGA_PLAUSIBLE_G is more likely m/s² typed as
 * g than a table test: commands refuse it unless confirmed. */
#define SL_GRID_MATCH_REL 0.02
#define SL_HPGA_PLAUSIBLE_G 2.5
int sl_grid_match(double v, const double *grid, size_t n, double *out);

/* mu_d as a distribution, drawn per motion (the grid's mu_d_offset):
 * normal about the centre with sd (a draw below 0 drawn again: the normal
 * truncated at 0), or empirical (each motion one of values, uniformly:
 * the offset is its distance from the centre). A motion's draw comes from
 * its own stream of the seed, so it keeps it however many motions its set
 * has. sd 0, or one value: every offset is 0. */
enum sl_mu_d_draw { SL_MU_D_NORMAL, SL_MU_D_EMPIRICAL };
struct sl_mu_d_dist {
    enum sl_mu_d_draw draw;
    double centre, sd;
    const double *values; /* empirical */
    size_t nvalues;
    uint64_t seed;
};
int sl_mu_d_offsets(const struct sl_mu_d_dist *d, size_t nm, double *off, struct sl_err *err);

/* Solve the whole grid with `threads` threads (>= 1); out has
 * sl_grid_size() slots. */
int sl_campaign_run(const struct sl_motion_ref *m, size_t nm, const struct sl_grid *g, int threads,
                    struct sl_prediction *out, struct sl_err *err);

/* The same in the background, for a caller that uses cells as they come
 * (the store writes them while the next are solved). Cell
 * ic = (iu * nh + ih) * nk + ik; the cells are solved about in that order,
 * nk at a time. start checks the grid and the motions (NULL with the
 * message) and starts `threads` threads; wait blocks until the first
 * `cells` cells are in out and returns how many leading cells are (at least
 * that many, at most all); end stops the threads, leaving unsolved what they
 * had not begun, and frees. m, g and out must outlive it. */
struct sl_campaign_solve;
struct sl_campaign_solve *sl_campaign_solve_start(const struct sl_motion_ref *m, size_t nm,
                                                  const struct sl_grid *g, int threads,
                                                  struct sl_prediction *out, struct sl_err *err);
size_t sl_campaign_solve_wait(struct sl_campaign_solve *c, size_t cells);
void sl_campaign_solve_end(struct sl_campaign_solve *c);

struct sl_cell {
    size_t n;
    double mean_peak_disp_m;
    double sd_peak_disp_m; /* the sample standard deviation (n - 1); NAN for one motion */
    double mean_acc_at_peak_ms2;
    size_t *n_exceed; /* one count per threshold: peak > threshold */
    /* the 5 and 95 % quantiles of the motions' peaks (linear between order
     * statistics: numpy's default, Hyndman & Fan's type 7), when the caller
     * gives `sorted`, room for nm doubles; else NAN */
    double *sorted;
    double p05_peak_disp_m, p95_peak_disp_m;
};

/* the q-quantile (0..1) of x[0..n-1] sorted ascending, type 7 */
double sl_quantile_sorted(const double *x, size_t n, double q);

/* Cell ic = (iu * nh + ih) * nk + ik from its predictions (motions in
 * order); its n_exceed array (nthr long) is the caller's.
 * sl_campaign_cells: every cell. */
void sl_campaign_cell(const struct sl_prediction *out, size_t nm, const struct sl_grid *g,
                      size_t ic, const double *thresholds_m, size_t nthr, struct sl_cell *c);
void sl_campaign_cells(const struct sl_prediction *out, size_t nm, const struct sl_grid *g,
                       const double *thresholds_m, size_t nthr, struct sl_cell *cells);

#endif
