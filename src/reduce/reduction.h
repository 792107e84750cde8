/* reduction.h — what a run is reduced to (the type only, no functions), so
 * that the store keeps reductions without depending on the reducer.
 * reduce.h says how each number is found. */
#ifndef SL_REDUCTION_H
#define SL_REDUCTION_H

#include <stddef.h>

/* the reducer's version: stored with each reduction, raised whenever the
 * same file and options would give other numbers */
#define SL_REDUCE_VERSION 3 /* 2: k_off_target; 3: k by least squares, noise floors */

/* room for every flag of a 64-channel run with 63-byte names: five flags a
 * channel ("nonfinite:" and the like, 10 bytes, the name and a comma) and
 * the run's own */
#define SL_REDUCE_FLAGS_LEN (64 * 5 * (10 + 63 + 1) + 512)

enum { SL_NOISE_TABLE_H, SL_NOISE_TABLE_V, SL_NOISE_BLOCK_H, SL_NOISE_LVDT };

/* the model at the run's achieved input (lab/runmodel.h): at the surface's
 * friction-test mu_d, and at the run's own identified mu_d */
enum { SL_MODEL_FRICTION, SL_MODEL_IDENTIFIED, SL_MODEL_SOURCES };

struct sl_reduction_model {
    double mu_s, mu_d; /* what it was solved at; NAN: not solved */
    double peak_disp_m, acc_at_peak_ms2, residual_disp_m, slide_time_s;
};

struct sl_reduction {
    double hpga_ms2, hpga_time_s, vpga_ms2, vpga_time_s, k;
    double hpga_deviation, k_deviation; /* (HPGA - target) / target, k - target */
    double peak_disp_m, peak_disp_time_s, acc_at_peak_ms2, peak_block_acc_ms2;
    double residual_disp_m, slide_time_s;
    double mu_d, mu_d_scatter;
    size_t mu_d_samples;
    double pre_event_used_s;
    /* the noise floor of each tracked role (table_h, table_v, block_h, the
     * LVDT: SL_NOISE_*), from the pre-event window: the rms about its mean
     * and the largest excursion from it, SI; NAN without the channel */
    double noise_rms[4], noise_peak[4];
    double k_peaks; /* VPGA / HPGA, beside k (the least-squares ratio) */
    /* the achieved table_h spectrum against the run's input scaled to the
     * target (lab/spectrum.h: sl_lab_spectrum_check): the mean, smallest
     * and largest ratio over 0.1-2 s, and the input compared ("" and NAN
     * where the run's input is not known; the reducer leaves them so) */
    double spectrum_ratio_mean, spectrum_ratio_min, spectrum_ratio_max;
    char spectrum_input[4200];
    /* the table against the controller's horizontal command (reduce.h):
     * its lag behind the command, ms, and the achieved peak over the
     * commanded; NAN without a command_h channel */
    double command_lag_ms, command_peak_ratio;
    /* the exact solver driven by the table's own channels, their pre-event
     * offsets (SI) taken off as here, the vertical as measured (model_vertical
     * 1) or none (0: no table_v); the reducer leaves them NAN and the lab
     * fills them (lab/runmodel.h) */
    struct sl_reduction_model model[SL_MODEL_SOURCES];
    double model_offset_h_ms2, model_offset_v_ms2;
    int model_vertical;
    char flags[SL_REDUCE_FLAGS_LEN];
};

#endif
