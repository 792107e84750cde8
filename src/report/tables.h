/* tables.h — the tables shakelab prints, on a terminal and as CSV: the
 * model's cells (predict), experiment beside model per HPGA/k cell and the
 * lognormal fits of both (compare). They render the plain structs of
 * model/cells.h and model/fragility.h; the CSV columns are the interface
 * users script against. */
#ifndef SL_REPORT_TABLES_H
#define SL_REPORT_TABLES_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "model/cells.h"
#include "model/fragility.h"

/* k for people: 0, 1/4, 1/3, 1/2 or a decimal (in buf) */
const char *sl_report_k_label(double k, char *buf, size_t len);

/* A campaign's cells, ordered by mu_d, HPGA, k and threshold: per mu_d the
 * mean peak and the mean acceleration at the peak (rows k, columns HPGA),
 * then per k P(peak > threshold) (rows HPGA, columns thresholds). CSV:
 * hpga_g,k,mu_d,n_motions,mean_peak_disp_in,mean_acc_at_peak_g,threshold_in,
 * p_exceed */
int sl_report_model_cells(FILE *out, const struct sl_cell_model *c, size_t n, int csv);

/* Experiment beside model, ordered by k, HPGA and threshold: per k a table
 * of the runs that count, those that do not and why, and the means, then
 * P beyond each threshold, within 100 columns (wide: one row per HPGA with
 * everything). CSV: hpga_g,k,n_runs,exp_mean_peak_disp_in,
 * model_mean_peak_disp_in,threshold_in,exp_p,model_p,n_excluded,excluded,
 * exp_mean_acc_at_peak_g,model_mean_acc_at_peak_g,n_motions,campaign_id,mu_d
 * (a value the cell does not have is empty) */
void sl_report_compare(FILE *out, int64_t campaign_id, double mu_d, const struct sl_cell_compare *c,
                       size_t n, int csv, int wide);

/* Response spectra: per motion (names[i], nm of them) at each of np
 * periods, psa (m/s2) and sd (m), motion-major; psa_sd (the set's standard
 * deviation, with its mean) and target_g (NEHRP) may be NULL. CSV:
 * [motion,]period_s,psa_g,psv_m_s,sd_m[,psa_sd_g][,target_psa_g] (motion
 * only for more than one). */
void sl_report_spectrum(FILE *out, char *const *names, size_t nm, const double *periods_s,
                        size_t np, const double *psa, const double *sd, const double *psa_sd,
                        const double *target_g, int csv);

/* a fit in words: theta and beta, or where the step lies when the data
 * have no transition (never "nan") */
const char *sl_report_fit_words(const struct sl_fragility *f, char *buf, size_t len);

/* the fits at one k and threshold: the experiment's, and the model's when
 * it has stripes there */
struct sl_report_fit {
    double k, threshold_in;
    struct sl_fragility experiment, model;
    int have_experiment, have_model;
    /* both: do they share one curve (fragility.h's likelihood-ratio test) */
    struct sl_fragility_lr shared;
};
/* CSV: source,k,threshold_in,status,theta_g,beta,theta_lo_g,theta_hi_g,
 * beta_lo,beta_hi,nll,p_shared: the experiment's fit, the model's, and
 * (both there) the fit to both pooled, "shared", with the test's p-value,
 * or status "untested" (a fit with no finite maximum) and no p */
void sl_report_fits(FILE *out, int64_t campaign_id, double mu_d, const struct sl_report_fit *f,
                    size_t n, int csv);

/* Runs against the model at their own achieved input: run by run the
 * measured peak, the model's at the friction-test mu_d and at the run's
 * identified mu_d, and measured / model; then per cell the mean ratio and
 * its scatter. CSV: level,run_id,record_name,target_hpga_g,target_k,hpga_g,
 * k,n_runs,peak_disp_in,mu_d_identified,mu_d_friction,
 * model_peak_disp_in_friction,model_peak_disp_in_identified,ratio_friction,
 * ratio_identified,sd_ratio_friction,sd_ratio_identified,
 * model_acc_at_peak_g_friction,acc_at_peak_g,vertical; level "run" per run,
 * "cell" per cell (its means in the run's columns, no run_id) */
void sl_report_per_run(FILE *out, const struct sl_run_vs_model *r, size_t n,
                       const struct sl_cell_ratio *c, size_t nc, int csv);

/* The explanation table (compare --explain). CSV: hpga_g,k,n_runs,
 * exp_mean_peak_disp_in,model_campaign_mean_peak_disp_in,
 * model_input_friction_mean_peak_disp_in,
 * model_input_identified_mean_peak_disp_in,n_runs_own_mu_d,share_input,
 * share_friction,share_left,campaign_id,mu_d */
void sl_report_explain(FILE *out, int64_t campaign_id, double mu_d, const struct sl_cell_explain *c,
                       size_t n, int csv);

#endif
