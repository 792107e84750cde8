/* campaign.c — parallel Monte-Carlo sliding campaigns (see campaign.h). */
#include "campaign.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>

#include "err.h"
#include "paper.h"
#include "prng.h"
#include "solver.h"
#include "units.h"

/* the first value of v that an earlier one equals to SL_GRID_EPS, or -1 */
static long repeated(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            if (fabs(v[i] - v[j]) < SL_GRID_EPS)
                return (long)i;
    return -1;
}

int sl_grid_check(const struct sl_grid *g, struct sl_err *err)
{
    if (g->nh == 0 || g->nk == 0 || g->nmu == 0)
        return sl_err_set(err, "empty grid");
    for (size_t i = 0; i < g->nh; i++)
        if (!(g->hpga_g[i] >= SL_HPGA_MIN_G && g->hpga_g[i] <= SL_HPGA_MAX_G))
            return sl_err_set(err, "HPGA must be in [%g, %g] g (got %g)", SL_HPGA_MIN_G,
                              SL_HPGA_MAX_G, g->hpga_g[i]);
    for (size_t i = 0; i < g->nk; i++)
        if (!(fabs(g->k[i]) <= SL_K_MAX))
            return sl_err_set(err, "k must be in [-%g, %g] (got %g)", SL_K_MAX, SL_K_MAX, g->k[i]);
    if (!(g->slope_rad >= 0.0 && g->slope_rad < 0.5 * SL_PI))
        return sl_err_set(err, "the slope must be in [0, 90) degrees (got %g)",
                          g->slope_rad * 180.0 / SL_PI);
    for (size_t i = 0; i < g->nmu; i++) {
        double mu_s = g->mu_s > 0.0 ? g->mu_s : g->mu_d[i];
        if (g->slope_rad > 0.0 && !(mu_s * cos(g->slope_rad) > sin(g->slope_rad)))
            return sl_err_set(err,
                              "a slope of %g degrees is steeper than the friction angle of mu_s "
                              "%g: the block slides at rest",
                              g->slope_rad * 180.0 / SL_PI, mu_s);
        if (!(g->mu_d[i] >= 0.0 && g->mu_d[i] <= SL_MU_MAX))
            return sl_err_set(err, "mu_d must be in [0, %g] (got %g)", SL_MU_MAX, g->mu_d[i]);
        if (g->mu_s > 0.0 && !(g->mu_s >= g->mu_d[i] && g->mu_s <= SL_MU_MAX))
            return sl_err_set(err, "mu_s must be in [mu_d, %g] (got mu_s %g, mu_d %g)", SL_MU_MAX,
                              g->mu_s, g->mu_d[i]);
    }
    const struct {
        const char *what;
        const double *v;
        size_t n;
    } axes[] = {{"HPGA", g->hpga_g, g->nh}, {"k", g->k, g->nk}, {"mu_d", g->mu_d, g->nmu}};
    for (size_t a = 0; a < 3; a++) {
        long r = repeated(axes[a].v, axes[a].n);
        if (r >= 0)
            return sl_err_set(err, "%s %g is given twice", axes[a].what, axes[a].v[r]);
    }
    return 0;
}

/* A campaign being solved. A stripe is the nk cells of one mu_d and one
 * HPGA (cells s * nk ... s * nk + nk - 1, consecutive in the store's
 * order); a unit of work is one motion through one stripe, so a motion's
 * samples stay in cache for its nk solutions. Units are taken in order,
 * stripe by stripe; left[s] counts a stripe's units not yet done, and
 * `ready` the leading stripes that are complete. */
struct sl_campaign_solve {
    const struct sl_motion_ref *m;
    size_t nm, nstripe, band; /* stripes to a unit */
    const struct sl_grid *g;
    struct sl_prediction *out;
    struct sl_record_stats *stats; /* per motion */
    atomic_size_t next;            /* the next unit: band next / nm, motion next % nm */
    atomic_size_t *left;           /* per stripe */
    pthread_mutex_t lock;
    pthread_cond_t more;
    size_t ready; /* under lock */
    pthread_t *tid;
    int nthreads;
};

static void solve_stripe(struct sl_campaign_solve *c, size_t stripe, size_t im)
{
    const struct sl_grid *g = c->g;
    const struct sl_motion_ref *m = &c->m[im];
    size_t ih = stripe % g->nh, iu = stripe / g->nh;
    double scale = sl_scale_to(c->stats[im].peak_abs, g->hpga_g[ih] * SL_G); /* max = HPGA */
    double mu = g->mu_d_offset ? g->mu_d[iu] + g->mu_d_offset[im] : g->mu_d[iu];
    for (size_t ik = 0; ik < g->nk; ik++) {
        struct sl_slide_params p = {
            .mu_s = g->mu_s > 0.0 ? (g->mu_s > mu ? g->mu_s : mu) : mu,
            .mu_d = mu,
            .k = g->k[ik],
            .g = SL_G,
            .slope_rad = g->slope_rad,
        };
        struct sl_slide_result r;
        sl_slide_fast(m->acc, m->n, m->dt_s, scale, &c->stats[im], &p, &r); /* grid checked */
        struct sl_prediction *o = &c->out[sl_grid_slot(g, im, iu, ih, ik)];
        o->peak_disp_m = r.peak_disp_m;
        o->acc_at_peak_ms2 = r.acc_at_peak_ms2;
        o->residual_disp_m = r.residual_disp_m;
        o->slide_time_s = r.slide_time_s;
    }
}

static void *worker(void *arg)
{
    struct sl_campaign_solve *c = arg;
    for (;;) {
        size_t u = atomic_fetch_add(&c->next, 1), first = u / c->nm * c->band;
        if (first >= c->nstripe)
            break;
        size_t end = first + c->band < c->nstripe ? first + c->band : c->nstripe;
        for (size_t stripe = first; stripe < end; stripe++)
            solve_stripe(c, stripe, u % c->nm);
        if (atomic_fetch_sub(&c->left[first / c->band], 1) == 1) { /* the band's last */
            pthread_mutex_lock(&c->lock);
            size_t was = c->ready;
            while (c->ready < c->nstripe && atomic_load(&c->left[c->ready / c->band]) == 0)
                c->ready = c->ready + c->band < c->nstripe ? c->ready + c->band : c->nstripe;
            if (c->ready != was)
                pthread_cond_broadcast(&c->more);
            pthread_mutex_unlock(&c->lock);
        }
    }
    return NULL;
}

static void solve_free(struct sl_campaign_solve *c)
{
    free(c->stats);
    free(c->left);
    free(c->tid);
    free(c);
}

struct sl_campaign_solve *sl_campaign_solve_start(const struct sl_motion_ref *m, size_t nm,
                                                  const struct sl_grid *g, int threads,
                                                  struct sl_prediction *out, struct sl_err *err)
{
    if (sl_grid_check(g, err) < 0)
        return NULL;
    if (nm == 0)
        return sl_err_set(err, "no motions"), NULL;
    struct sl_campaign_solve *c = calloc(1, sizeof *c);
    if (!c)
        return sl_err_set(err, "out of memory"), NULL;
    c->m = m;
    c->nm = nm;
    c->nstripe = g->nmu * g->nh;
    c->g = g;
    c->out = out;
    c->nthreads = threads < 1 ? 1 : threads;
    c->stats = calloc(nm, sizeof *c->stats);
    c->left = calloc(c->nstripe, sizeof *c->left);
    c->tid = calloc((size_t)c->nthreads, sizeof *c->tid);
    if (!c->stats || !c->left || !c->tid) {
        solve_free(c);
        return sl_err_set(err, "out of memory"), NULL;
    }
    for (size_t im = 0; im < nm; im++) {
        struct sl_err why;
        if (sl_record_check(m[im].acc, m[im].n, m[im].dt_s, &c->stats[im], &why) < 0) {
            sl_err_set(err, "motion %zu: %s", im, why.msg);
            solve_free(c);
            return NULL;
        }
        if (!(c->stats[im].peak_abs > 0.0)) {
            sl_err_set(err, "motion %zu has no amplitude", im);
            solve_free(c);
            return NULL;
        }
        /* the normal force g + k a stays positive at every HPGA and k */
        for (size_t ih = 0; ih < g->nh; ih++)
            for (size_t ik = 0; ik < g->nk; ik++) {
                double sc = sl_scale_to(c->stats[im].peak_abs, g->hpga_g[ih] * SL_G);
                if (sl_normal_check(m[im].acc, m[im].n, m[im].dt_s, sc, g->k[ik],
                                    SL_G * cos(g->slope_rad), &why) < 0) {
                    sl_err_set(err, "motion %zu at HPGA %g g: %s", im, g->hpga_g[ih], why.msg);
                    solve_free(c);
                    return NULL;
                }
            }
    }
    /* a unit solves 32 or more predictions of one motion, which stays in
     * cache for them */
    c->band = (32 + g->nk - 1) / g->nk;
    for (size_t b = 0; b < c->nstripe; b++)
        atomic_init(&c->left[b], nm);
    atomic_init(&c->next, 0);
    pthread_mutex_init(&c->lock, NULL);
    pthread_cond_init(&c->more, NULL);
    int started = 0;
    while (started < c->nthreads && pthread_create(&c->tid[started], NULL, worker, c) == 0)
        started++;
    c->nthreads = started;
    if (started == 0)
        worker(c); /* no thread to be had: solved here, now */
    return c;
}

size_t sl_campaign_solve_wait(struct sl_campaign_solve *c, size_t cells)
{
    size_t nk = c->g->nk, want = (cells + nk - 1) / nk; /* stripes */
    if (want > c->nstripe)
        want = c->nstripe;
    pthread_mutex_lock(&c->lock);
    while (c->ready < want)
        pthread_cond_wait(&c->more, &c->lock);
    size_t ready = c->ready;
    pthread_mutex_unlock(&c->lock);
    return ready * nk;
}

void sl_campaign_solve_end(struct sl_campaign_solve *c)
{
    if (!c)
        return;
    atomic_store(&c->next, c->nstripe * c->nm); /* the units not taken yet are left */
    for (int t = 0; t < c->nthreads; t++)
        pthread_join(c->tid[t], NULL);
    pthread_mutex_destroy(&c->lock);
    pthread_cond_destroy(&c->more);
    solve_free(c);
}

int sl_campaign_run(const struct sl_motion_ref *m, size_t nm, const struct sl_grid *g, int threads,
                    struct sl_prediction *out, struct sl_err *err)
{
    struct sl_campaign_solve *c = sl_campaign_solve_start(m, nm, g, threads, out, err);
    if (!c)
        return -1;
    sl_campaign_solve_wait(c, c->nstripe * g->nk);
    sl_campaign_solve_end(c);
    return 0;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

void sl_campaign_cell(const struct sl_prediction *out, size_t nm, const struct sl_grid *g,
                      size_t ic, const double *thresholds_m, size_t nthr, struct sl_cell *c)
{
    size_t ik = ic % g->nk, ih = ic / g->nk % g->nh, iu = ic / g->nk / g->nh;
    double sp = 0.0, sa = 0.0;
    for (size_t t = 0; t < nthr; t++)
        c->n_exceed[t] = 0;
    for (size_t im = 0; im < nm; im++) {
        const struct sl_prediction *p = &out[sl_grid_slot(g, im, iu, ih, ik)];
        sp += p->peak_disp_m;
        sa += p->acc_at_peak_ms2;
        for (size_t t = 0; t < nthr; t++)
            c->n_exceed[t] += p->peak_disp_m > thresholds_m[t];
    }
    c->n = nm;
    c->mean_peak_disp_m = nm ? sp / nm : 0.0;
    c->mean_acc_at_peak_ms2 = nm ? sa / nm : 0.0;
    double ss = 0.0; /* about the mean, a second pass: no cancellation */
    for (size_t im = 0; im < nm; im++) {
        double d = out[sl_grid_slot(g, im, iu, ih, ik)].peak_disp_m - c->mean_peak_disp_m;
        ss += d * d;
    }
    c->sd_peak_disp_m = nm > 1 ? sqrt(ss / (double)(nm - 1)) : NAN; /* one motion: unknown */
    c->p05_peak_disp_m = c->p95_peak_disp_m = NAN;
    if (c->sorted && nm > 0) {
        for (size_t im = 0; im < nm; im++)
            c->sorted[im] = out[sl_grid_slot(g, im, iu, ih, ik)].peak_disp_m;
        qsort(c->sorted, nm, sizeof *c->sorted, by_value);
        c->p05_peak_disp_m = sl_quantile_sorted(c->sorted, nm, 0.05);
        c->p95_peak_disp_m = sl_quantile_sorted(c->sorted, nm, 0.95);
    }
}

double sl_quantile_sorted(const double *x, size_t n, double q)
{
    if (n == 0)
        return NAN;
    double h = (double)(n - 1) * q;
    size_t lo = (size_t)floor(h);
    if (lo >= n - 1)
        return x[n - 1];
    return x[lo] + (h - (double)lo) * (x[lo + 1] - x[lo]);
}

void sl_campaign_cells(const struct sl_prediction *out, size_t nm, const struct sl_grid *g,
                       const double *thresholds_m, size_t nthr, struct sl_cell *cells)
{
    for (size_t ic = 0; ic < g->nmu * g->nh * g->nk; ic++)
        sl_campaign_cell(out, nm, g, ic, thresholds_m, nthr, &cells[ic]);
}

int sl_mu_d_offsets(const struct sl_mu_d_dist *d, size_t nm, double *off, struct sl_err *err)
{
    if (!(d->centre >= 0.0 && d->centre <= SL_MU_MAX))
        return sl_err_set(err, "the mu_d distribution's centre must be in [0, %g] (got %g)",
                          SL_MU_MAX, d->centre);
    if (d->draw == SL_MU_D_NORMAL && !(d->sd >= 0.0 && d->sd <= SL_MU_MAX))
        return sl_err_set(err, "the mu_d spread must be in [0, %g] (got %g)", SL_MU_MAX, d->sd);
    if (d->draw == SL_MU_D_EMPIRICAL && d->nvalues == 0)
        return sl_err_set(err, "an empirical mu_d distribution needs values");
    for (size_t im = 0; im < nm; im++) {
        struct sl_prng r;
        sl_prng_seed(&r, d->seed, (uint64_t)im);
        if (d->draw == SL_MU_D_EMPIRICAL) {
            size_t j = (size_t)(sl_prng_uniform(&r) * (double)d->nvalues);
            off[im] = d->values[j < d->nvalues ? j : d->nvalues - 1] - d->centre;
            continue;
        }
        off[im] = 0.0;
        if (d->sd == 0.0)
            continue;
        for (int tries = 0; tries < 1000; tries++) { /* truncated at 0 */
            double z = sl_prng_normal(&r);
            if (d->centre + d->sd * z >= 0.0) {
                off[im] = d->sd * z;
                break;
            }
        }
    }
    return 0;
}

int sl_grid_match(double v, const double *grid, size_t n, double *out)
{
    double best = v, gap = INFINITY;
    for (size_t i = 0; i < n; i++) {
        double d = fabs(v - grid[i]);
        if (d <= SL_GRID_MATCH_REL * fabs(grid[i]) && d < gap) {
            best = grid[i];
            gap = d;
        }
    }
    *out = best;
    return best != v;
}
