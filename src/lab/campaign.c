/* campaign.c — friction, campaigns and the campaign compared with (see
 * campaign.h). */
#include "campaign.h"

#include <stdlib.h>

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

int sl_lab_predict(struct sl_store *st, const struct sl_lab_predict *r, int64_t *campaign_id,
                   struct sl_err *err)
{
    int64_t set_id, seed;
    int f = sl_store_set_find(st, r->set_name, &set_id, &seed, err);
    if (f < 0)
        return -1;
    if (f == 0)
        return sl_err_set(err, "%s: no motion set named '%s'", sl_store_path(st), r->set_name);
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
