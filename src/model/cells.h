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
    /* Monte-Carlo standard errors: of the mean peak (sd / sqrt n; NAN for a
     * campaign stored before schema 015 without its solutions), and the
     * binomial sqrt(p (1 - p) / n) of p_exceed */
    double se_mean_peak_disp_in, se_p;
    /* the band: the 5 and 95 % quantiles of the motions' peaks (with mu_d
     * a distribution, over the motions and their draws); NAN for a
     * campaign stored before schema 017 */
    double p05_peak_disp_in, p95_peak_disp_in;
};

/* experiment beside model for a cell that has runs (the cell_compare view,
 * or compare's own count with its options) */
struct sl_cell_compare {
    double hpga_g, k, threshold_in;
    int n_runs;        /* the runs that count */
    int n_excluded;    /* the cell's runs that do not */
    char excluded[96]; /* why, e.g. "aborted 1, stopped 2"; "" when none */
    int has_model;     /* 0: the campaign has no prediction here (model_* NAN) */
    double exp_mean_peak_disp_in, model_mean_peak_disp_in;
    double exp_mean_acc_at_peak_g, model_mean_acc_at_peak_g;
    double exp_p, model_p; /* exp NAN when no run counts */
    int exp_n_exceed, model_n;
    double model_se_mean_peak_disp_in, model_se_p; /* the model's Monte-Carlo errors; NAN: none */
    double model_p05_peak_disp_in, model_p95_peak_disp_in; /* the model's band; NAN: none */
};

/* one run measured against the model at its own achieved input (the
 * run_compare view): by mu_d source, SL_MODEL_FRICTION (the surface's
 * friction-test mu_d) and SL_MODEL_IDENTIFIED (the run's own), reduction.h's
 * order; NAN where not solved, or (friction) stale */
struct sl_run_vs_model {
    long long run_id;
    char record_name[64], surface[64];
    double target_hpga_g, target_k, hpga_g, k;
    double peak_disp_in, acc_at_peak_g, mu_d_identified, mu_d_friction;
    double model_peak_disp_in[2], model_acc_at_peak_g[2];
    double ratio[2];   /* measured / model peak; NAN where the model slid < 0.01 in */
    char vertical[12]; /* the model's: "measured", "none" */
};

/* a cell's runs against the model at their own inputs: the mean of their
 * ratios (measured / model peak) and its scatter (the sample standard
 * deviation; NAN for one), over the runs with a ratio, per source */
struct sl_cell_ratio {
    double hpga_g, k;
    int n_runs;
    int n_ratio[2];
    double mean_ratio[2], sd_ratio[2];
    double exp_mean_peak_disp_in, model_mean_peak_disp_in[2]; /* over the cell's runs */
};

/* why experiment and model differ in a cell (compare --explain): the
 * experiment's mean peak, the model's at the cell's campaign motions, the
 * model's at the runs' own achieved inputs (friction-test mu_d), and at their
 * own identified mu_d (a run without one, its block barely sliding, at the
 * friction-test mu_d: n_own_mu_d say how many have one); and the share of
 * the experiment-to-campaign difference each step takes away (input: from
 * the campaign to the achieved inputs; friction: from the friction-test to
 * the identified mu_d; left: what remains), NAN where the difference is
 * within 0.01 in or a value is missing */
struct sl_cell_explain {
    double hpga_g, k;
    int n_runs, n_own_mu_d;
    double exp_mean_peak_disp_in, model_campaign_in, model_input_friction_in,
        model_input_identified_in;
    double share_input, share_friction, share_left;
};

#endif
