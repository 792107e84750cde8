/* html.h — the report: one self-contained HTML page with the campaign, the
 * friction estimate its mu_d came from, experiment beside model per HPGA/k
 * cell, the fragility curves of both with their fits, a run's time
 * histories per record, and the motion set's mean spectrum against its
 * target; the figures drawn by plot.h and inlined as SVG.
 *
 * It renders what it is handed (plain data, nothing read from a store) and
 * writes the page through a temporary file in the target's folder renamed
 * over it, so a failed report leaves no page behind. Every text from the
 * data is escaped. */
#ifndef SL_REPORT_HTML_H
#define SL_REPORT_HTML_H

#include <stddef.h>
#include <stdint.h>

#include "model/cells.h"
#include "model/fragility.h"
#include "model/friction.h"

struct sl_err;

struct sl_report_campaign {
    int64_t id;
    const char *name, *set_name, *mu_d_source, *software_version;
    double mu_d; /* the mu_d shown */
    const double *hpga_g, *k;
    size_t nh, nk;
    /* the friction estimate mu_d came from, when it did */
    int has_friction;
    const char *friction_surface, *scale_source;
    struct sl_friction_estimate friction;
};

enum { SL_REPORT_BAND = 60 };

/* a fragility panel at one k and threshold: the experiment's stripes with
 * their fit, the model's with theirs (m = 0: none) */
struct sl_report_fragility {
    double k, threshold_in;
    struct sl_stripes experiment, model;
    struct sl_fragility fit_experiment, fit_model;
    /* the model fit's pointwise 90 % bootstrap band at band_x (g) */
    double band_x[SL_REPORT_BAND], band_lo[SL_REPORT_BAND], band_hi[SL_REPORT_BAND];
    size_t nband;
};

/* a run's time histories */
struct sl_report_history {
    int64_t run_id;
    const char *record_name;
    size_t n;
    const double *t_s, *table_g, *block_g, *disp_in;
    double hpga_g, k;      /* achieved (the reduction's); NAN: not reduced */
    double mu_d;           /* the friction level drawn; NAN: none */
    const char *mu_d_what; /* whose mu_d: "identified", "friction tests" */
};

/* the motion set's mean spectrum and its target */
struct sl_report_spectrum {
    size_t n, motions;
    const double *period_s, *mean_g, *target_g;
    char site;
};

/* a plan's progress per HPGA/k cell (its records together) */
struct sl_report_plan_cell {
    double hpga_g, k;
    size_t planned, recorded, accepted, flagged, to_repeat;
};
struct sl_report_plan {
    const char *name;
    const struct sl_report_plan_cell *cells;
    size_t ncells;
};

/* a run as the report lists it, in report units (NAN: not known), with
 * its quick look's address relative to the page (NULL: none written) */
struct sl_report_run {
    int64_t run_id;
    const char *record_name, *status, *flags, *why_not; /* why_not "": it counts */
    double target_hpga_g, target_k, hpga_g, k, peak_disp_in;
    const char *quicklook_href;
};

struct sl_report_page {
    struct sl_report_campaign campaign;
    const struct sl_cell_compare *cells; /* ordered by k, HPGA, threshold */
    size_t ncells;
    const struct sl_report_fragility *fragility;
    size_t nfragility;
    const struct sl_report_history *histories;
    size_t nhistories;
    const struct sl_report_spectrum *spectrum; /* NULL: none */
    const struct sl_report_plan *plans;        /* the store's run plans */
    size_t nplans;
    const struct sl_cell_explain *explain; /* why they differ, per cell (compare --explain) */
    size_t nexplain;
    const struct sl_report_run *runs; /* every run of the surface, in run order */
    size_t nruns;
};

int sl_report_html_write(const char *path, const struct sl_report_page *p, struct sl_err *err);

#endif
