/* cells.h — the report's unit of comparison: an HPGA/k cell (with mu_d for
 * the model), at a sliding threshold. Plain data, in the report's units
 * (g, in) as the store's views give them: what compare, predict and the
 * report show. */
#ifndef SL_CELLS_H
#define SL_CELLS_H

#include <stddef.h>

/* the model's prediction for a cell (the cell_prediction view) */
struct sl_cell_model {
    double mu_d, hpga_g, k, threshold_in;
    int n; /* motions */
    double mean_peak_disp_in, mean_acc_at_peak_g;
    double p_exceed; /* the fraction of motions sliding beyond the threshold */
};

/* experiment beside model for a cell that has runs (the cell_compare view) */
struct sl_cell_compare {
    double hpga_g, k, threshold_in;
    int n_runs;
    double exp_mean_peak_disp_in, model_mean_peak_disp_in;
    double exp_p, model_p;
    int exp_n_exceed, model_n;
};

#endif
