/* paper.h — the report's numbers, each named once with its source.
 *
 * Chong & Soong, "Sliding Fragility of Unrestrained Equipment in Critical
 * Facilities": the grids of its analytical campaign (Tables 2.4-2.11, 3.3,
 * 3.5), of its experiments (Table 3.1), its sliding thresholds, the scale
 * from static to dynamic friction, and the tolerance shakelab matches grid
 * values with. Everything else reads them from here. */
#ifndef SL_PAPER_H
#define SL_PAPER_H

#include <stddef.h>

/* mu_d = 0.7 mu_s: the report's reading of Table C1, the static/kinetic
 * friction ratios of Dimarogonas (1996), §3.2.3 */
#define SL_PAPER_MU_D_OVER_MU_S 0.7
#define SL_PAPER_MU_D_OVER_MU_S_SOURCE "Table C1 (Dimarogonas 1996): the report's mu_d = 0.7 mu_s"

/* Two grid values (HPGA in g, k, mu_d, thresholds in in) are the same grid
 * point when they differ by less than this; the views of schema/003 round
 * to the same 9 decimals. */
#define SL_GRID_EPS 1e-9

/* The analytical campaign: HPGA 0.3-1.0 g (Tables 2.4-2.11) */
extern const double sl_paper_hpga_g[];
extern const size_t sl_paper_nhpga;
/* k = vertical / horizontal: 0, 1/4, 1/3, 1/2 (§2.3, Table 3.1) */
extern const double sl_paper_k[];
extern const size_t sl_paper_nk;
/* the dynamic friction values of Tables 2.4-2.11 and 3.5 */
extern const double sl_paper_mu_d[];
extern const size_t sl_paper_nmu_d;
/* sliding thresholds, in (Tables 2.8-2.11, 3.4) */
extern const double sl_paper_thresholds_in[];
extern const size_t sl_paper_nthresholds;

/* The experiments (Table 3.1): five records at HPGA 0.3-0.7 g, each k, with
 * this many runs per HPGA (228 in all over the four k) */
extern const double sl_paper_exp_hpga_g[];
extern const int sl_paper_exp_runs[];
extern const size_t sl_paper_nexp_hpga;

/* The NEHRP 1997 site of the report's motions (§2.2): class D, Ss 3 g, S1 1 g */
#define SL_PAPER_SITE 'D'
#define SL_PAPER_SS_G 3.0
#define SL_PAPER_S1_G 1.0
/* and the motions per set (§2.4) */
#define SL_PAPER_MOTIONS 90

/* Fragility fits (Baker 2015): the seeds of the bootstrap intervals, so a
 * report and a compare give the same bands every time */
#define SL_FIT_SEED_EXPERIMENT 2026
#define SL_FIT_SEED_MODEL 2027

#endif
