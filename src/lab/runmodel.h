/* runmodel.h — the model at a run's achieved input (issue 16's first step
 * from the report's cell-by-cell comparison towards why experiment and model
 * differ): the exact solver (model/solver.h, sl_slide_xy) driven by the
 * run's own table_h and table_v as the reducer kept them, their pre-event
 * offsets taken off as the reduction takes them, the vertical as measured
 * (none without a table_v), solved
 *
 *  - at the surface's friction-test mu_d (SL_MODEL_FRICTION), and
 *  - at the run's own identified mu_d (SL_MODEL_IDENTIFIED),
 *
 * both breaking away at the friction tests' mu_s (at least the mu_d; with
 * no friction tests the identified mu_d breaks away at mu_d / 0.7, the
 * report's scale). Nothing is solved where the reduction refused the
 * table's channels (saturated); a vertical that lifts the block off the
 * floor is flagged model_jump. */
#ifndef SL_LAB_RUNMODEL_H
#define SL_LAB_RUNMODEL_H

#include "model/err.h"
#include "reduce/reduce.h"

struct sl_store;

/* a surface's friction as the model takes it; NAN: no friction tests */
struct sl_lab_friction_mu {
    double mu_s, mu_d;
};

/* The surface's friction (the report's scale), NAN where it has no tests. */
int sl_lab_friction_mu(struct sl_store *st, const char *surface, struct sl_lab_friction_mu *f,
                       struct sl_err *err);

/* red->model and its offsets from the reducer's kept table channels (it
 * was told sl_reducer_keep_table_h before its first block, and red is its
 * finished reduction). f NULL: no friction tests. */
int sl_lab_run_model(const struct sl_reducer *r, double rate_hz, const struct sl_lab_friction_mu *f,
                     struct sl_reduction *red, struct sl_err *err);

#endif
