/* spectrum.h — linear SDOF response and response spectra (Nigam & Jennings 1969).
 *
 * For u'' + 2 zeta w u' + w^2 u = -ag(t) with ag linear between samples, the
 * state after a step is an exact linear map of the state before and of the two
 * end accelerations. A step is divided into sub-steps when dt/T > 0.1, as in
 * SIMQKE's SPECT, so that the monitored maximum is sampled finely enough.
 * Pure: no I/O, no globals. */
#ifndef SL_SPECTRUM_H
#define SL_SPECTRUM_H

#include <stddef.h>

struct sl_err;

/* Relative displacement history u[0..n-1] (m) from rest, no sub-steps. */
int sl_sdof_response(const double *acc, size_t n, double dt, double period_s, double zeta,
                     double *u, struct sl_err *err);

/* Pseudo-acceleration spectrum w^2 max|u| (m/s²) at each period, with
 * tail_periods periods of free vibration after the record (SIMQKE uses 2).
 * sd (optional) receives max|u|. */
int sl_response_spectrum(const double *acc, size_t n, double dt, const double *periods, size_t np,
                         double zeta, double tail_periods, double *psa, double *sd,
                         struct sl_err *err);
/* The same with each step divided so that h/T <= h_over_t (SIMQKE's SPECT:
 * 0.1, which reads the peak between sub-steps up to about 1 % low near
 * T = 10 dt; SL_SPECTRUM_FINE, 0.02, reads it within 0.1 %: the largest
 * miss of a sampled 1 - cos is 1 - cos(pi h / T) / 2 of the peak). */
#define SL_SPECTRUM_FINE 0.02
int sl_response_spectrum_h(const double *acc, size_t n, double dt, const double *periods, size_t np,
                           double zeta, double tail_periods, double h_over_t, double *psa,
                           double *sd, struct sl_err *err);

#endif
