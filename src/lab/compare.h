/* compare.h — experiment beside model for a campaign: the cells that have
 * runs (the store's cell_compare view, at one mu_d and the thresholds asked
 * for), and the lognormal fragility fits of both per k and threshold, with
 * seeded bootstrap intervals (model/fragility.h). */
#ifndef SL_LAB_COMPARE_H
#define SL_LAB_COMPARE_H

#include <stddef.h>
#include <stdint.h>

#include "model/cells.h"
#include "model/err.h"
#include "model/fragility.h"
#include "report/tables.h"

struct sl_store;

/* which runs count: complete, ran to their planned end, not excluded, with
 * targets and a peak, and not flagged as off target or clipped (the store's
 * run_count view); include_flagged brings the flagged back */
struct sl_lab_count_rule {
    const char *surface; /* NULL: runs of every surface */
    int include_flagged;
};

struct sl_lab_compare {
    int64_t campaign_id;
    double mu_d;
    struct sl_cell_compare *cells; /* ordered by k, HPGA, threshold; has_model 0 for a
                                      cell of runs that is not on the campaign's grid */
    size_t ncells;
    size_t n_untargeted;        /* runs without a target HPGA or k: in no cell */
    size_t n_surfaces;          /* the surfaces of the runs that count */
    struct sl_report_fit *fits; /* with fits asked for: per k, then threshold */
    size_t nfits;
};

/* mu_d NULL: the campaign's only value (more is an error that says so);
 * thresholds NULL: all of the campaign's. boot < 0: no fits, else fits with
 * that many bootstrap samples. -1 also when no cell has both runs and
 * predictions. */
int sl_lab_compare(struct sl_store *st, int64_t campaign_id, const double *mu_d,
                   const double *thresholds_in, size_t nthr, int boot,
                   const struct sl_lab_count_rule *rule, struct sl_lab_compare *c,
                   struct sl_err *err);
/* the experiment's stripes at k and a threshold from a comparison's cells
 * (those with runs that count), for a fit or a figure */
int sl_lab_stripes_experiment(const struct sl_lab_compare *c, double k, double threshold_in,
                              struct sl_stripes *out, struct sl_err *err);
void sl_lab_compare_free(struct sl_lab_compare *c);

/* The runs that count (rule) measured against the model at their own
 * achieved input (lab/runmodel.h), run by run, and per HPGA/k cell (by
 * target) the mean ratio measured / model with its scatter. A friction
 * model solved at another mu_d than its surface's friction tests give now
 * is left out (NAN) and counted in n_stale; a run reduced before the model
 * existed, in n_unsolved. */
struct sl_lab_per_run {
    struct sl_run_vs_model *runs;
    size_t nruns;
    struct sl_cell_ratio *cells; /* ordered by k, then HPGA */
    size_t ncells;
    size_t n_stale, n_unsolved;
};
/* (rule NULL: every surface, the flagged left out) */
int sl_lab_compare_runs(struct sl_store *st, const struct sl_lab_count_rule *rule,
                        struct sl_lab_per_run *out, struct sl_err *err);
/* the cells of runs (ordered by k, then HPGA): the pure part of the above */
int sl_lab_cell_ratios(const struct sl_run_vs_model *runs, size_t n, struct sl_cell_ratio **cells,
                       size_t *ncells, struct sl_err *err);
void sl_lab_per_run_free(struct sl_lab_per_run *p);

/* The explanation table (model/cells.h's sl_cell_explain) of a campaign at
 * its mu_d (mu_d NULL: its only one), per cell that has runs, ordered by
 * k then HPGA; *n_stale as sl_lab_compare_runs. */
int sl_lab_explain(struct sl_store *st, int64_t campaign_id, const double *mu_d,
                   const struct sl_lab_count_rule *rule, struct sl_cell_explain **cells,
                   size_t *ncells, double *mu_d_used, size_t *n_stale, struct sl_err *err);
/* the pure part: the shares from the four means */
void sl_cell_explain_shares(struct sl_cell_explain *x);

#endif
