/* campaign.c — friction, campaigns and the campaign compared with (see
 * campaign.h). */
#include "campaign.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lab/motions.h"
#include "model/paper.h"
#include "store/campaigns.h"
#include "store/motions.h"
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
        for (size_t i = 0; rc == 0 && i < nm; i++)
            refs[i] = (struct sl_motion_ref){ml.m[i].acc_ms2, ml.m[i].n, ml.m[i].dt_s};
        if (rc == 0 && nm == 0)
            rc = sl_err_set(err, "motion set '%s' has no motions", r->set_name);
        if (rc == 0)
            rc = sl_campaign_run(refs, nm, &r->grid, r->threads, pred, err);
        free(u->cells);
        u->cells = NULL;
        if (rc == 0)
            u->unresolved = unresolved(pred, nm, &r->grid, r->until_se, &u->cells);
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
    struct sl_prediction *pred = NULL;
    const struct sl_grid g = r->grid;
    if (!refs || !ids) {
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
    };
    rc = sl_store_campaign_save(st, &meta, &g, ids, ml.count, pred, solving, r->thresholds_in,
                                r->nthr, campaign_id, err);
    sl_campaign_solve_end(solving);
out:
    free(pred);
    free(refs);
    free(ids);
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
