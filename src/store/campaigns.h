/* campaigns.h — analytical campaigns in the store: a motion set solved at
 * every mu_d x HPGA x k of a grid, every solution kept, with the per-cell
 * aggregates the views read, and how mu_d was chosen. The conventions are
 * store.h's; the cells come back in the report's units, as the views give
 * them (model/cells.h). */
#ifndef SL_STORE_CAMPAIGNS_H
#define SL_STORE_CAMPAIGNS_H

#include <stddef.h>
#include <stdint.h>

#include "model/campaign.h"
#include "model/cells.h"
#include "model/fragility.h"
#include "model/friction.h"

struct sl_err;
struct sl_store;
struct sl_surface_friction;

struct sl_campaign_meta {
    const char *name; /* NULL: "campaign-<id>" */
    int64_t set_id;
    int64_t seed; /* the motion set's, < 0 none */
    double mu_s;  /* <= 0: mu_s = mu_d */
    /* where mu_d came from: NULL, given as a value; else a surface's
     * friction tests, kept with the campaign as JSON */
    const struct sl_surface_friction *friction;
    const char *version;
    /* mu_d as a distribution (the grid's mu_d_offset, one mu_d): what it is,
     * where it came from ("friction", "identified") and how it was found,
     * kept as JSON with the campaign and each motion's draw beside it; NULL:
     * none */
    const struct sl_mu_d_dist *dist;
    const char *dist_source, *dist_how;
};

/* Writes the campaign, every prediction and the per-cell aggregates.
 * motion_ids[i] is the id of motion i of the grid; pred has
 * sl_grid_size(g, nm) slots, which `solving` fills while the cells already
 * solved are written (NULL: pred is complete).
 *
 * A campaign is written in turns: the write lock is let go every
 * SL_DB_TURN_S or so (a quarter of a second) so that a run can always
 * start, and a command waiting for it goes first. Until its last turn
 * commits the campaign is 'writing' and no query or view shows it; if the
 * writer dies, the next predict removes it. On an error nothing of it is
 * left. A campaign of that name already there (or being written) is an
 * error that says so. */
int sl_store_campaign_save(struct sl_store *st, const struct sl_campaign_meta *meta,
                           const struct sl_grid *g, const int64_t *motion_ids, size_t nm,
                           const struct sl_prediction *pred, struct sl_campaign_solve *solving,
                           const double *thresholds_in, size_t nthr, int64_t *campaign_id,
                           struct sl_err *err);

/* 1 and its id: the campaign named so, or with that id written in decimal */
int sl_store_campaign_find(struct sl_store *st, const char *name_or_id, int64_t *id,
                           struct sl_err *err);
/* 1 and its id: the latest campaign whose mu_d came from the friction tests
 * of the surface and equals mu_d (to SL_GRID_EPS) */
int sl_store_campaign_latest_friction(struct sl_store *st, int64_t surface_id, double mu_d,
                                      int64_t *id, struct sl_err *err);

struct sl_campaign_info {
    int64_t campaign_id, set_id;
    char *name, *set_name, *mu_d_source, *software_version;
    double *hpga_g, *k, *mu_d; /* its grid, in the order given */
    size_t nh, nk, nmu;
    /* with mu_d_source "friction": the estimate it used, as stored */
    int has_friction;
    char *friction_surface, *scale_source;
    struct sl_friction_estimate friction;
};
int sl_store_campaign_get(struct sl_store *st, int64_t id, struct sl_campaign_info *ci,
                          struct sl_err *err);
void sl_campaign_info_free(struct sl_campaign_info *ci);

/* the campaigns (any status) whose motion set's name does not start with
 * prefix */
int sl_store_campaigns_count_others(struct sl_store *st, const char *prefix, int64_t *n,
                                    struct sl_err *err);

/* The complete campaigns, in order: what each is, for a list. The grids
 * are JSON arrays as stored. */
struct sl_campaign_row {
    int64_t campaign_id, n_motions, n_cells;
    char *name, *set_name, *mu_d_source, *created_at, *hpga_grid_g, *k_grid, *mu_d_grid;
};
int sl_store_campaigns_list(struct sl_store *st, struct sl_campaign_row **rows, size_t *n,
                            struct sl_err *err);
void sl_campaign_rows_free(struct sl_campaign_row *rows, size_t n);

/* the mu_d values the campaign has predictions at (malloc'd) */
int sl_store_campaign_mu_d(struct sl_store *st, int64_t id, double **mu_d, size_t *n,
                           struct sl_err *err);
/* every HPGA (k 0) or k (k 1) value of the complete campaigns' grids */
int sl_store_campaign_grids(struct sl_store *st, int k, double **v, size_t *n, struct sl_err *err);

/* Its cells (the cell_prediction view), ordered by mu_d, HPGA, k and
 * threshold. */
int sl_store_cells_model(struct sl_store *st, int64_t id, struct sl_cell_model **cells, size_t *n,
                         struct sl_err *err);
/* Experiment beside model at one mu_d (the cell_compare view): the cells
 * that have runs, ordered by k, HPGA and threshold. */
int sl_store_cells_compare(struct sl_store *st, int64_t id, double mu_d,
                           struct sl_cell_compare **cells, size_t *n, struct sl_err *err);

/* The fragility data at one k and threshold, ordered by HPGA: the model's
 * over its whole HPGA grid, and the experiment's runs binned into cells by
 * the cell_experiment view. */
int sl_store_stripes_model(struct sl_store *st, int64_t id, double mu_d, double k,
                           double threshold_in, struct sl_stripes *s, struct sl_err *err);
int sl_store_stripes_experiment(struct sl_store *st, double k, double threshold_in,
                                struct sl_stripes *s, struct sl_err *err);

#endif
