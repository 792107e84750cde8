/* plot.h — the report's figures as SVG files, drawn with PLplot (Debian's
 * libplplot, its built-in svg device, on a white page).
 *
 *  - fragility: the experimental fractions beyond a threshold per HPGA with
 *    their 90 % Wilson intervals, the model's fractions, and both lognormal
 *    fits (the report's Figs 3.21-3.26);
 *  - a run's time histories: table and block acceleration, relative
 *    displacement (Figs 3.16-3.20);
 *  - a motion set's mean response spectrum against the NEHRP target (Fig. 2.4). */
#ifndef SL_PLOT_H
#define SL_PLOT_H

#include <stddef.h>

struct sl_err;
struct sl_fragility;

struct sl_plot_stripes {
    const double *x;  /* HPGA, g */
    const int *n, *z; /* trials, exceedances */
    size_t m;
};

int sl_plot_fragility(const char *path, const char *title, const struct sl_plot_stripes *exp,
                      const struct sl_fragility *fit_exp, const struct sl_plot_stripes *model,
                      const struct sl_fragility *fit_model, struct sl_err *err);

/* A run's time histories: three panels stacked on one time axis and one
 * left edge (table acc., g; block acc., g; relative displacement, in), each
 * y axis labelled with at least three tick labels, the friction level
 * +/- mu_d g dashed on the block's panel (mu_d NAN: none; mu_d_what says
 * whose), the peak displacement and its time marked on the last. */
struct sl_plot_history {
    const char *title;
    const double *t, *table_g, *block_g, *disp_in;
    size_t n;
    double mu_d;
    const char *mu_d_what;
};
int sl_plot_history(const char *path, const struct sl_plot_history *h, struct sl_err *err);

int sl_plot_spectrum(const char *path, const char *title, const double *period_s,
                     const double *mean_g, const double *target_g, size_t n, struct sl_err *err);

#endif
