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
#include "report/tables.h"

struct sl_store;

struct sl_lab_compare {
    int64_t campaign_id;
    double mu_d;
    struct sl_cell_compare *cells; /* ordered by k, HPGA, threshold */
    size_t ncells;
    struct sl_report_fit *fits; /* with fits asked for: per k, then threshold */
    size_t nfits;
};

/* mu_d NULL: the campaign's only value (more is an error that says so);
 * thresholds NULL: all of the campaign's. boot < 0: no fits, else fits with
 * that many bootstrap samples. -1 also when no cell has both runs and
 * predictions. */
int sl_lab_compare(struct sl_store *st, int64_t campaign_id, const double *mu_d,
                   const double *thresholds_in, size_t nthr, int boot, struct sl_lab_compare *c,
                   struct sl_err *err);
void sl_lab_compare_free(struct sl_lab_compare *c);

#endif
