/* plot.h — the report's figures as SVG files, drawn with PLplot (Debian's
 * libplplot, its built-in svg device, on a white page).
 *
 *  - fragility as small multiples, a panel per k: the experimental
 *    fractions beyond a threshold per HPGA with their 90 % Wilson intervals,
 *    the model's fractions, both lognormal fits and the model fit's band
 *    (the report's Figs 3.21-3.26);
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

/* one panel of a fragility figure: the experiment's fractions with their
 * 90 % Wilson intervals and its fit, the model's fractions, its fit and its
 * fit's band (nband 0: none); NULL stripes or fits: none */
struct sl_plot_fragility_panel {
    const char *label;
    const struct sl_plot_stripes *exp, *model;
    const struct sl_fragility *fit_exp, *fit_model;
    const double *band_x, *band_lo, *band_hi;
    size_t nband;
};
/* small multiples: the panels side by side on shared axes (HPGA, g;
 * probability of exceeding), y tick labels on the first only, one legend
 * for the figure beneath them */
int sl_plot_fragility(const char *path, const char *title,
                      const struct sl_plot_fragility_panel *panels, size_t n, struct sl_err *err);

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

/* A run's quick look: a panel per channel as recorded, stacked on one time
 * axis (label: name and unit), and beneath them the relative displacement
 * measured (in) with the model's at the run's achieved input overlaid
 * (disp_in or model_in NULL: not drawn). Each panel has at least three tick
 * labels; a channel longer than the page is wide is drawn as its minimum
 * and maximum per pixel column, so no peak is lost. */
struct sl_plot_channel {
    const char *label;
    const double *y;
};
struct sl_plot_quicklook {
    const char *title;
    const double *t;
    size_t n;
    const struct sl_plot_channel *ch;
    size_t nchan;
    const double *disp_in, *model_in;
    const char *model_label;
};
int sl_plot_quicklook(const char *path, const struct sl_plot_quicklook *q, struct sl_err *err);

int sl_plot_spectrum(const char *path, const char *title, const double *period_s,
                     const double *mean_g, const double *target_g, size_t n, struct sl_err *err);

#endif
