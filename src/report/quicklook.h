/* quicklook.h — a run's quick look: one self-contained HTML page, written
 * the moment a run is recorded (or by `runs show N --html FILE`), that says
 * whether the run is sound before the next is set up: the run and its
 * targets, the reduction's numbers, each flag with what it means, every
 * channel's range and pre-event noise, and a figure of every channel as
 * recorded with the measured relative displacement and the model's at the
 * run's achieved input overlaid. */
#ifndef SL_REPORT_QUICKLOOK_H
#define SL_REPORT_QUICKLOOK_H

#include <stddef.h>
#include <stdint.h>

#include "report/plot.h"

struct sl_err;

/* a channel as recorded, in its map's unit */
struct sl_report_ql_channel {
    const char *name, *role, *unit;
    double lo, hi;                /* its smallest and largest sample */
    double noise_rms, noise_peak; /* over the pre-event window, about its mean; NAN: none */
};

struct sl_report_quicklook {
    int64_t run_id;
    const char *record_name, *label, *status, *started_at, *file_path, *surface;
    const char *flags; /* the reduction's, comma-separated; "" none */
    double rate_hz;
    size_t frames;
    double target_hpga_g, target_k; /* NAN: not given */
    int reduced;
    /* the reduction, report units; NAN where it has none */
    double hpga_g, vpga_g, k, peak_disp_in, peak_time_s, acc_at_peak_g, residual_in;
    double mu_d, mu_d_scatter, slide_time_s, pre_event_s;
    /* the model at the run's achieved input drawn over the LVDT: its mu_d,
     * whose (identified, friction tests), its peak (NAN: no model) */
    double model_mu_d, model_peak_in;
    const char *model_what;
    const struct sl_report_ql_channel *ch;
    size_t nchan;
    struct sl_plot_quicklook plot;
};

int sl_report_quicklook_write(const char *path, const struct sl_report_quicklook *q,
                              struct sl_err *err);

#endif
