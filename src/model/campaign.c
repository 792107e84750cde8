/* campaign.c — parallel Monte-Carlo sliding campaigns (see campaign.h). */
#include "campaign.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>

#include "err.h"
#include "solver.h"
#include "units.h"

static int has_duplicate(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++)
            if (v[i] == v[j])
                return 1;
    return 0;
}

int sl_grid_check(const struct sl_grid *g, struct sl_err *err)
{
    if (g->nh == 0 || g->nk == 0 || g->nmu == 0)
        return sl_err_set(err, "empty grid");
    if (has_duplicate(g->hpga_g, g->nh) || has_duplicate(g->k, g->nk) ||
        has_duplicate(g->mu_d, g->nmu))
        return sl_err_set(err, "a grid value is repeated");
    for (size_t i = 0; i < g->nh; i++)
        if (!(g->hpga_g[i] > 0.0) || !isfinite(g->hpga_g[i]))
            return sl_err_set(err, "HPGA must be > 0 (got %g)", g->hpga_g[i]);
    for (size_t i = 0; i < g->nk; i++)
        if (!(g->k[i] >= 0.0 && g->k[i] < 1.0))
            return sl_err_set(err, "k must be in [0, 1) (got %g)", g->k[i]);
    for (size_t i = 0; i < g->nmu; i++) {
        if (!(g->mu_d[i] >= 0.0) || !isfinite(g->mu_d[i]))
            return sl_err_set(err, "mu_d must be >= 0 (got %g)", g->mu_d[i]);
        if (g->mu_s > 0.0 && g->mu_s < g->mu_d[i])
            return sl_err_set(err, "mu_s must be >= mu_d (got mu_s %g, mu_d %g)", g->mu_s,
                              g->mu_d[i]);
    }
    return 0;
}

struct job {
    const struct sl_motion_ref *m;
    size_t nm;
    const struct sl_grid *g;
    struct sl_prediction *out;
    atomic_size_t next;
    atomic_int failed;
    struct sl_err err; /* written by the first failing thread only */
};

static int solve_motion(struct job *j, size_t im, struct sl_err *err)
{
    const struct sl_motion_ref *m = &j->m[im];
    const struct sl_grid *g = j->g;
    struct sl_record_stats st;
    struct sl_err why;
    if (sl_record_check(m->acc, m->n, m->dt_s, &st, &why) < 0)
        return sl_err_set(err, "motion %zu: %s", im, why.msg);
    double peak = st.peak_abs;
    if (!(peak > 0.0))
        return sl_err_set(err, "motion %zu has no amplitude", im);
    for (size_t iu = 0; iu < g->nmu; iu++)
        for (size_t ih = 0; ih < g->nh; ih++) {
            double scale = g->hpga_g[ih] * SL_G / peak; /* max |xg''| = HPGA */
            for (size_t ik = 0; ik < g->nk; ik++) {
                struct sl_slide_params p = {
                    .mu_s = g->mu_s > 0.0 ? g->mu_s : g->mu_d[iu],
                    .mu_d = g->mu_d[iu],
                    .k = g->k[ik],
                    .g = SL_G,
                };
                struct sl_slide_result r;
                sl_slide_fast(m->acc, m->n, m->dt_s, scale, &st, &p, &r); /* grid checked */
                struct sl_prediction *o = &j->out[sl_grid_slot(g, im, iu, ih, ik)];
                o->peak_disp_m = r.peak_disp_m;
                o->acc_at_peak_ms2 = r.acc_at_peak_ms2;
                o->residual_disp_m = r.residual_disp_m;
                o->slide_time_s = r.slide_time_s;
            }
        }
    return 0;
}

static void *worker(void *arg)
{
    struct job *j = arg;
    for (;;) {
        size_t im = atomic_fetch_add(&j->next, 1);
        if (im >= j->nm || atomic_load(&j->failed))
            break;
        struct sl_err e;
        if (solve_motion(j, im, &e) < 0) {
            if (atomic_exchange(&j->failed, 1) == 0)
                j->err = e;
            break;
        }
    }
    return NULL;
}

int sl_campaign_run(const struct sl_motion_ref *m, size_t nm, const struct sl_grid *g, int threads,
                    struct sl_prediction *out, struct sl_err *err)
{
    if (sl_grid_check(g, err) < 0)
        return -1;
    if (nm == 0)
        return sl_err_set(err, "no motions");
    if (threads < 1)
        threads = 1;
    if ((size_t)threads > nm)
        threads = (int)nm;
    struct job j = {.m = m, .nm = nm, .g = g, .out = out};
    atomic_init(&j.next, 0);
    atomic_init(&j.failed, 0);
    pthread_t *tid = calloc((size_t)threads, sizeof *tid);
    if (!tid)
        return sl_err_set(err, "out of memory");
    int started = 0;
    for (int t = 1; t < threads; t++) {
        if (pthread_create(&tid[t], NULL, worker, &j) != 0)
            break;
        started++;
    }
    worker(&j); /* the calling thread works too */
    for (int t = 1; t <= started; t++)
        pthread_join(tid[t], NULL);
    free(tid);
    if (atomic_load(&j.failed)) {
        if (err)
            *err = j.err;
        return -1;
    }
    return 0;
}

void sl_campaign_cells(const struct sl_prediction *out, size_t nm, const struct sl_grid *g,
                       const double *thresholds_m, size_t nthr, struct sl_cell *cells)
{
    for (size_t iu = 0; iu < g->nmu; iu++)
        for (size_t ih = 0; ih < g->nh; ih++)
            for (size_t ik = 0; ik < g->nk; ik++) {
                struct sl_cell *c = &cells[(iu * g->nh + ih) * g->nk + ik];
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
            }
}
