/* campaign.c — friction, campaigns and the campaign compared with (see
 * campaign.h). */
#include "campaign.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lab/motions.h"
#include "model/cells.h"
#include "model/paper.h"
#include "store/campaigns.h"
#include "store/friction.h"
#include "store/motions.h"
#include "store/runs.h"
#include "store/store.h"

int sl_lab_friction(struct sl_store *st, const char *surface, double scale,
                    struct sl_surface_friction *f, struct sl_err *err)
{
    char *dflt = NULL;
    if (!surface) {
        if (sl_store_surface_default(st, &dflt, err) < 0)
            return -1;
        surface = dflt;
    }
    int found = sl_store_surface_friction(st, surface, scale, f, err);
    free(dflt);
    if (found == 0)
        sl_err_set(err,
                   f->surface_id ? "%s: no friction tests for surface '%s' (add them with "
                                   "'shakelab friction add')"
                                 : "%s: no friction tests for surface '%s'",
                   sl_store_path(st), f->surface);
    if (found <= 0) {
        sl_surface_friction_free(f);
        return -1;
    }
    return 0;
}

/* the cells whose mean peak is not resolved to rel, over nm motions solved
 * into pred: their count, and (cells not NULL) their lines appended */
static size_t unresolved(const struct sl_prediction *pred, size_t nm, const struct sl_grid *g,
                         double rel, char **cells)
{
    size_t n = 0, nc = g->nmu * g->nh * g->nk;
    for (size_t ic = 0; ic < nc; ic++) {
        struct sl_cell c = {0};
        sl_campaign_cell(pred, nm, g, ic, NULL, 0, &c);
        double r =
            c.mean_peak_disp_m > 0 ? c.sd_peak_disp_m / sqrt((double)nm) / c.mean_peak_disp_m : 0.0;
        if (!(r < rel)) {
            n++;
            size_t ik = ic % g->nk, ih = ic / g->nk % g->nh, iu = ic / g->nk / g->nh;
            char line[96];
            int len = snprintf(line, sizeof line, "%g/%g/%.4g: %.3f\n", g->mu_d[iu], g->hpga_g[ih],
                               g->k[ik], r);
            size_t at = *cells ? strlen(*cells) : 0;
            char *grown = realloc(*cells, at + (size_t)len + 1);
            if (grown) {
                memcpy(grown + at, line, (size_t)len + 1);
                *cells = grown;
            }
        }
    }
    return n;
}

/* --until-se: the set given more motions until every cell is resolved or
 * it holds max_motions */
static int until_resolved(struct sl_store *st, const struct sl_lab_predict *r, int64_t set_id,
                          int64_t seed, struct sl_lab_until *u, struct sl_err *err)
{
    size_t batch = 0;
    for (;;) {
        struct sl_motion_list ml;
        if (sl_store_motions_load(st, set_id, &ml, err) < 0)
            return -1;
        size_t nm = ml.count;
        batch = batch ? batch : nm;
        struct sl_motion_ref *refs = calloc(nm ? nm : 1, sizeof *refs);
        struct sl_prediction *pred = malloc((sl_grid_size(&r->grid, nm) + 1) * sizeof *pred);
        int rc = refs && pred ? 0 : sl_err_set(err, "out of memory");
        double *off = r->dist ? malloc((nm ? nm : 1) * sizeof *off) : NULL;
        struct sl_grid g = r->grid;
        g.mu_d_offset = off;
        if (r->dist && !off)
            rc = sl_err_set(err, "out of memory");
        for (size_t i = 0; rc == 0 && i < nm; i++)
            refs[i] = (struct sl_motion_ref){ml.m[i].acc_ms2, ml.m[i].n, ml.m[i].dt_s};
        if (rc == 0 && nm == 0)
            rc = sl_err_set(err, "motion set '%s' has no motions", r->set_name);
        if (rc == 0 && off)
            rc = sl_mu_d_offsets(r->dist, nm, off, err);
        if (rc == 0)
            rc = sl_campaign_run(refs, nm, &g, r->threads, pred, err);
        free(u->cells);
        u->cells = NULL;
        if (rc == 0)
            u->unresolved = unresolved(pred, nm, &g, r->until_se, &u->cells);
        free(off);
        free(refs);
        free(pred);
        sl_motion_list_free(&ml);
        if (rc < 0)
            return -1;
        u->motions = nm;
        if (!u->unresolved || nm >= r->max_motions)
            return 0;
        size_t add = r->max_motions - nm < batch ? r->max_motions - nm : batch;
        if (seed < 0)
            return sl_err_set(err,
                              "--until-se: motion set '%s' was imported; only a generated "
                              "(SIMQKE) set can be given more motions",
                              r->set_name);
        if (sl_lab_generate_more(st, set_id, (uint64_t)seed, nm, add, r->threads, err) < 0)
            return -1;
        u->added += add;
    }
}

int sl_lab_predict(struct sl_store *st, const struct sl_lab_predict *r, int64_t *campaign_id,
                   struct sl_lab_until *until, struct sl_err *err)
{
    int64_t set_id, seed;
    int f = sl_store_set_find(st, r->set_name, &set_id, &seed, err);
    if (f < 0)
        return -1;
    if (f == 0)
        return sl_err_set(err, "%s: no motion set named '%s'", sl_store_path(st), r->set_name);
    if (until)
        *until = (struct sl_lab_until){0};
    if (r->until_se > 0 && (!until || until_resolved(st, r, set_id, seed, until, err) < 0))
        return -1;
    struct sl_motion_list ml;
    if (sl_store_motions_load(st, set_id, &ml, err) < 0)
        return -1;
    int rc = -1;
    struct sl_motion_ref *refs = calloc(ml.count ? ml.count : 1, sizeof *refs);
    int64_t *ids = calloc(ml.count ? ml.count : 1, sizeof *ids);
    double *off = r->dist ? malloc((ml.count ? ml.count : 1) * sizeof *off) : NULL;
    struct sl_prediction *pred = NULL;
    struct sl_grid g = r->grid;
    g.mu_d_offset = off;
    if (r->dist && r->grid.nmu != 1) {
        sl_err_set(err, "a mu_d distribution is about one mu_d (got %zu)", r->grid.nmu);
        goto out;
    }
    if (!refs || !ids || (r->dist && !off)) {
        sl_err_set(err, "out of memory");
        goto out;
    }
    if (ml.count == 0) {
        sl_err_set(err, "motion set '%s' has no motions", r->set_name);
        goto out;
    }
    for (size_t i = 0; i < ml.count; i++) {
        refs[i] = (struct sl_motion_ref){ml.m[i].acc_ms2, ml.m[i].n, ml.m[i].dt_s};
        ids[i] = ml.m[i].motion_id;
    }
    if (off && sl_mu_d_offsets(r->dist, ml.count, off, err) < 0)
        goto out;
    if (!(pred = malloc(sl_grid_size(&g, ml.count) * sizeof *pred))) {
        sl_err_set(err, "out of memory");
        goto out;
    }
    /* the store writes each cell while the next ones are solved */
    struct sl_campaign_solve *solving =
        sl_campaign_solve_start(refs, ml.count, &g, r->threads, pred, err);
    if (!solving)
        goto out;
    struct sl_campaign_meta meta = {
        .name = r->campaign_name,
        .set_id = set_id,
        .seed = seed,
        .mu_s = g.mu_s,
        .friction = r->friction,
        .version = SL_VERSION,
        .dist = r->dist,
        .dist_source = r->dist_source,
        .dist_how = r->dist_how,
    };
    rc = sl_store_campaign_save(st, &meta, &g, ids, ml.count, pred, solving, r->thresholds_in,
                                r->nthr, campaign_id, err);
    sl_campaign_solve_end(solving);
out:
    free(pred);
    free(refs);
    free(ids);
    free(off);
    sl_motion_list_free(&ml);
    return rc;
}

/* the latest campaign at the surface's current friction estimate */
static int default_campaign(struct sl_store *st, const char *surface, int64_t *id,
                            struct sl_err *err)
{
    struct sl_surface_friction fe;
    struct sl_err why;
    if (sl_lab_friction(st, surface, SL_PAPER_MU_D_OVER_MU_S, &fe, &why) < 0)
        return sl_err_set(err, "%s; or give --campaign", why.msg);
    int found = sl_store_campaign_latest_friction(st, fe.surface_id, fe.est.mu_d, id, err);
    if (found == 0)
        sl_err_set(err,
                   "%s: no campaign at the current friction estimate of '%s' (mu_d "
                   "%.6f); run 'shakelab predict --motions SET --mu-d friction' or give "
                   "--campaign",
                   sl_store_path(st), fe.surface, fe.est.mu_d);
    sl_surface_friction_free(&fe);
    return found == 1 ? 0 : -1;
}

int sl_lab_campaign(struct sl_store *st, const char *campaign, const char *surface, int64_t *id,
                    struct sl_err *err)
{
    if (!campaign)
        return default_campaign(st, surface, id, err);
    int found = sl_store_campaign_find(st, campaign, id, err);
    if (found == 0)
        sl_err_set(err, "%s: no campaign '%s'", sl_store_path(st), campaign);
    return found == 1 ? 0 : -1;
}

int sl_lab_friction_spread(struct sl_store *st, const struct sl_surface_friction *f, double *sd,
                           char *how, size_t len, struct sl_err *err)
{
    double ss = 0.0, mean[SL_FRICTION_METHODS] = {0};
    size_t total = 0, methods = 0, nm[SL_FRICTION_METHODS] = {0};
    for (int m = 0; m < SL_FRICTION_METHODS; m++) {
        double *v;
        size_t n;
        if (sl_store_friction_values(st, f->surface_id, (enum sl_friction_method)m, &v, &n, err) <
            0)
            return -1;
        for (size_t i = 0; i < n; i++)
            mean[m] += v[i] / (double)n;
        for (size_t i = 0; i < n; i++)
            ss += (v[i] - mean[m]) * (v[i] - mean[m]);
        total += n;
        methods += n > 0;
        nm[m] = n;
        free(v);
    }
    if (total <= methods)
        return sl_err_set(err,
                          "surface '%s': the friction tests' scatter needs two tests of one "
                          "method (shakelab friction add)",
                          f->surface);
    double sp = sqrt(ss / (double)(total - methods));
    *sd = f->est.scale * sp;
    int w = snprintf(how, len,
                     "%g x the pooled standard deviation of the friction tests about their "
                     "method's mean (%zu pull, %zu tilt: mu_s sd %.4g)",
                     f->est.scale, nm[SL_FRICTION_PULL], nm[SL_FRICTION_TILT], sp);
    if (nm[SL_FRICTION_PULL] && nm[SL_FRICTION_TILT] && w > 0 && (size_t)w < len)
        snprintf(how + w, len - (size_t)w,
                 "; the methods' means differ by %.4g in mu_s, which it leaves out",
                 fabs(mean[SL_FRICTION_PULL] - mean[SL_FRICTION_TILT]));
    return 0;
}

static int by_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int sl_lab_identified_mu_d(struct sl_store *st, const char *surface, double **values, size_t *n,
                           double *median, double *mad, struct sl_err *err)
{
    *values = NULL;
    *n = 0;
    struct sl_run_vs_model *runs;
    size_t nr;
    if (sl_store_run_compare(st, surface, 0, &runs, &nr, err) < 0)
        return -1;
    double *v = malloc((nr ? nr : 1) * sizeof *v), *d = malloc((nr ? nr : 1) * sizeof *d);
    size_t m = 0;
    for (size_t i = 0; v && d && i < nr; i++)
        if (!isnan(runs[i].mu_d_identified))
            v[m++] = runs[i].mu_d_identified;
    free(runs);
    if (!v || !d) {
        free(v);
        free(d);
        return sl_err_set(err, "out of memory");
    }
    if (m == 0) {
        free(v);
        free(d);
        return sl_err_set(err,
                          "%s: no run that counts has an identified mu_d (the block slid in "
                          "none long enough)",
                          sl_store_path(st));
    }
    memcpy(d, v, m * sizeof *d);
    qsort(d, m, sizeof *d, by_double);
    *median = m % 2 ? d[m / 2] : 0.5 * (d[m / 2 - 1] + d[m / 2]);
    for (size_t i = 0; i < m; i++)
        d[i] = fabs(d[i] - *median);
    qsort(d, m, sizeof *d, by_double);
    *mad = 1.4826 * (m % 2 ? d[m / 2] : 0.5 * (d[m / 2 - 1] + d[m / 2]));
    free(d);
    *values = v;
    *n = m;
    return 0;
}
