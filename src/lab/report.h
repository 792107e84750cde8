/* report.h — the report of a campaign assembled from the store and the run
 * files, then rendered by report/html.h: the campaign and its friction
 * estimate, experiment beside model, the fragility curves at 1 and 2 in
 * for each k with both fits (Figs 3.25-3.26), a run's time histories per
 * record at the strongest shaking and k = 1/3 (Figs 3.16-3.20), and the
 * motion set's mean 5 %-damped spectrum against its NEHRP target
 * (Fig. 2.4). */
#ifndef SL_LAB_REPORT_H
#define SL_LAB_REPORT_H

#include <stdint.h>

#include "lab/compare.h"
#include "model/err.h"

struct sl_store;

/* -1 (and no page) when the campaign has no cell with runs to compare */
int sl_lab_report(struct sl_store *st, int64_t campaign_id, const struct sl_lab_count_rule *rule,
                  const char *path, struct sl_err *err);

#endif
