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
    /* > 0: until every cell's mean peak has a relative Monte-Carlo error
     * (sd / sqrt n / mean) below it, the set (a generated one) given more
     * motions in seeded batches of its own size, up to max_motions; a cell
     * that never slides is resolved. The campaign is then run on them all. */
    double until_se;
    size_t max_motions;
    /* mu_d as a distribution about the grid's one mu_d (its centre), each
     * motion solved at its own draw; where it came from and how, as
     * store/campaigns.h keeps it. NULL: every motion at the grid's mu_d */
    const struct sl_mu_d_dist *dist;
    const char *dist_source, *dist_how;
};
/* What --until-se did: the motions the campaign ran on, those it added to
 * the set, and the cells (mu_d, HPGA, k) still above the target, with
 * their relative errors, as "0.21/0.3/0: 0.089" lines (malloc'd; "" none). */
struct sl_lab_until {
    size_t motions, added, unresolved;
    char *cells;
};
/* Every motion of the set solved at every point of the grid, stored with
 * the campaign's parameters in one transaction. */
int sl_lab_predict(struct sl_store *st, const struct sl_lab_predict *r, int64_t *campaign_id,
                   struct sl_lab_until *until, struct sl_err *err);

/* The campaign to compare with: by id or name, else (campaign NULL) the
 * latest whose mu_d came from the current friction estimate of the surface
 * (surface as for sl_lab_friction). */
int sl_lab_campaign(struct sl_store *st, const char *campaign, const char *surface, int64_t *id,
                    struct sl_err *err);

/* The spread of a surface's friction tests as a spread of mu_d: scale x
 * the pooled standard deviation of the tests about their method's mean
 * (within pull, within tilt), with how it was found (and how far apart the
 * methods' means are, which it leaves out) in how[len]. -1 when no method
 * has two tests. */
int sl_lab_friction_spread(struct sl_store *st, const struct sl_surface_friction *f, double *sd,
                           char *how, size_t len, struct sl_err *err);

/* The identified mu_d of the surface's runs that count (surface NULL: every
 * run): their values (malloc'd), median and 1.4826 MAD. -1 when no run has
 * one. */
int sl_lab_identified_mu_d(struct sl_store *st, const char *surface, double **values, size_t *n,
                           double *median, double *mad, struct sl_err *err);

#endif
