/* campaign.h — the model's side: the friction estimate a campaign is run
 * at, a Monte-Carlo campaign from a stored motion set into the store, and
 * which campaign the experiment is compared with. */
#ifndef SL_LAB_CAMPAIGN_H
#define SL_LAB_CAMPAIGN_H

#include <stddef.h>
#include <stdint.h>

#include "model/campaign.h"
#include "model/err.h"
#include "store/friction.h"

struct sl_store;

/* The friction estimate of a surface at a scale (store/friction.h), or -1
 * saying it has no tests. surface NULL: 'default' if it has friction tests,
 * else the one surface that has them. */
int sl_lab_friction(struct sl_store *st, const char *surface, double scale,
                    struct sl_surface_friction *f, struct sl_err *err);

struct sl_lab_predict {
    const char *set_name;
    const char *campaign_name; /* NULL: automatic */
    struct sl_grid grid;       /* HPGA, k, mu_d, mu_s */
    const double *thresholds_in;
    size_t nthr;
    int threads;
    const struct sl_surface_friction *friction; /* mu_d from these tests; NULL: given */
};
/* Every motion of the set solved at every point of the grid, stored with
 * the campaign's parameters in one transaction. */
int sl_lab_predict(struct sl_store *st, const struct sl_lab_predict *r, int64_t *campaign_id,
                   struct sl_err *err);

/* The campaign to compare with: by id or name, else (campaign NULL) the
 * latest whose mu_d came from the current friction estimate of the surface
 * (surface as for sl_lab_friction). */
int sl_lab_campaign(struct sl_store *st, const char *campaign, const char *surface, int64_t *id,
                    struct sl_err *err);

#endif
