/* signal.h — the signal processing the reduction may apply.
 *
 * A Butterworth low-pass of even order as a cascade of biquads (bilinear
 * transform with pre-warping), run forward then backward: zero phase, the
 * magnitude squared, 1 / (1 + (f/fc)^(2N)) per pass at the warped frequency,
 * so exactly 1/2 at the cutoff. Ends are padded by odd reflection so the
 * filter starts settled. And resampling, by libsoxr. Pure. */
#ifndef SL_SIGNAL_H
#define SL_SIGNAL_H

#include <stddef.h>

struct sl_err;

/* x[0..n-1] filtered in place; order 2, 4, 6 or 8; 0 < cutoff < rate/2. */
int sl_lowpass_zero_phase(double *x, size_t n, double rate_hz, double cutoff_hz, int order,
                          struct sl_err *err);

/* x[0..n-1] at rate_in resampled to rate_out by libsoxr (very high
 * quality, linear phase, the signal taken as zero outside the record):
 * *y (malloc'd) holds *m = floor((n - 1) rate_out / rate_in) + 1 samples,
 * sample i at i / rate_out s, so the last is no later than x's last. */
int sl_resample(const double *x, size_t n, double rate_in, double rate_out, double **y, size_t *m,
                struct sl_err *err);

#endif
