/* simqke.h — artificial motions matched to a response spectrum (appendix B).
 *
 * SIMQKE (Gasparini & Vanmarcke 1976, as listed in the report): an initial
 * power spectral density from the target spectrum through Vanmarcke's peak
 * factor (SVGW), sinusoids at 0.5 % geometric frequency spacing with random
 * phases, an intensity envelope, SIMQKE's quadratic baseline correction, the
 * peak adjustment to AGMX, then NCYCLE-1 iterations G <- G (target/computed)^2
 * against the 5 %-damped response spectrum. Each motion is finally divided by
 * its own peak and expressed in m/s² with a peak of 1 g.
 *
 * Two faults of the OCR'd listing are corrected: SVGW's missing line
 * BS = B/TRANS, and the baseline term BETA2 divided by T1^4 (not T1^3).
 *
 * Restructured, not changed: from the second cycle on SIMQKE interpolates the
 * PSD stepwise (DUMMX), so the motion is a fixed combination of one signal
 * per control period; those signals are synthesised once per motion and each
 * later cycle only recombines them. Pure and thread-safe: a plan is read-only
 * once made, each thread passes its own workspace. */
#ifndef SL_SIMQKE_H
#define SL_SIMQKE_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;

enum sl_envelope {
    SL_ENV_STATIONARY = 1,  /* ICASE 1: linear rise over 2 s, then constant */
    SL_ENV_TRAPEZOID = 2,   /* ICASE 2: rise TRISE, level TLVL, linear decay to DUR */
    SL_ENV_EXPONENTIAL = 3, /* ICASE 3: A0 (exp(-ALFA0 t) - exp(-BETA0 t)) */
    SL_ENV_COMPOUND = 4,    /* ICASE 4: (t/TRISE)^IPOW, 1 until TLVL, exp(-ALFA0 (t-TLVL)) */
};

/* "stationary", "trapezoid", "exponential", "compound"; NULL for another
 * value; and back (0 for a name it does not know) */
const char *sl_simqke_envelope_name(int envelope);
int sl_simqke_envelope_of(const char *name);

struct sl_simqke_opts {
    double duration_s;          /* DUR */
    double dt_s;                /* DELT */
    int envelope;               /* ICASE, enum sl_envelope */
    double trise_s, tlvl_s;     /* TRISE, TLVL */
    double a0, alfa0, beta0;    /* exponential / compound envelope */
    int ipow;                   /* compound envelope */
    double ts_s, tl_s;          /* TS, TL: control periods, log-spaced */
    int nkk;                    /* number of control periods */
    int ncycle;                 /* NCYCLE: NCYCLE-1 matching iterations */
    double damping;             /* AMOR(1) */
    double p;                   /* peak-factor probability (SVGW's P) */
    double agmx_ms2;            /* AGMX */
    double psd_floor;           /* SVGW's lower bound on G, m²/s³ */
    int peak_adjust_each_cycle; /* 1: as the listing (every cycle); 0: last only */
};

/* The settings that reproduce the report's tables (DESIGN.md, measured). */
void sl_simqke_defaults(struct sl_simqke_opts *o);
int sl_simqke_check(const struct sl_simqke_opts *o, struct sl_err *err);

/* Target pseudo-acceleration (m/s²) at a period (s). */
typedef double (*sl_target_fn)(double period_s, const void *ctx);

struct sl_simqke_plan;

struct sl_simqke_plan *sl_simqke_plan_new(const struct sl_simqke_opts *o, sl_target_fn target,
                                          const void *ctx, struct sl_err *err);
void sl_simqke_plan_free(struct sl_simqke_plan *p);
size_t sl_simqke_nsamples(const struct sl_simqke_plan *p);

struct sl_simqke_work;
struct sl_simqke_work *sl_simqke_work_new(const struct sl_simqke_plan *p);
void sl_simqke_work_free(struct sl_simqke_work *w);

/* Motion number `index` of the set with `seed`: acc[0..nsamples-1] in m/s².
 * Returns 0 or -1. */
int sl_simqke_motion(const struct sl_simqke_plan *p, struct sl_simqke_work *w, uint64_t seed,
                     uint64_t index, double *acc, struct sl_err *err);

/* Motions first .. first+count-1 of the set with `seed` on `threads`
 * threads: out holds count x nsamples values (m/s²). Identical whatever the
 * thread count. */
int sl_simqke_generate(const struct sl_simqke_plan *p, uint64_t seed, uint64_t first, size_t count,
                       int threads, double *out, struct sl_err *err);

/* SIMQKE's baseline correction: subtracts the quadratic c1 + c2 t + c3 t^2
 * from the acceleration whose velocity best fits (least squares over the
 * record) the velocity, so the corrected velocity has no trend in t, t^2, t^3. */
void sl_simqke_baseline(double *acc, size_t n, double dt);

#endif
