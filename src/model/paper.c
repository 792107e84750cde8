/* paper.c — the report's grids (see paper.h). */
#include "paper.h"

const double sl_paper_hpga_g[] = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
const size_t sl_paper_nhpga = sizeof sl_paper_hpga_g / sizeof sl_paper_hpga_g[0];

const double sl_paper_k[] = {0.0, 0.25, 1.0 / 3.0, 0.5};
const size_t sl_paper_nk = sizeof sl_paper_k / sizeof sl_paper_k[0];

const double sl_paper_mu_d[] = {0.1, 0.2, 0.21, 0.3, 0.4};
const size_t sl_paper_nmu_d = sizeof sl_paper_mu_d / sizeof sl_paper_mu_d[0];

const double sl_paper_thresholds_in[] = {0.1, 0.2, 0.5, 0.75, 1.0, 2.0, 2.5, 3.0};
const size_t sl_paper_nthresholds =
    sizeof sl_paper_thresholds_in / sizeof sl_paper_thresholds_in[0];

const double sl_paper_exp_hpga_g[] = {0.3, 0.4, 0.5, 0.6, 0.7};
const int sl_paper_exp_runs[] = {10, 10, 13, 13, 11};
const size_t sl_paper_nexp_hpga = sizeof sl_paper_exp_hpga_g / sizeof sl_paper_exp_hpga_g[0];
