/* reduce.h — a recorded run reduced to the numbers of the report's Table 3.2
 * and more. Pure: calibrated SI series in, numbers and flags out,
 * a whole run at once or block by block as it is recorded.
 *
 *  - a pre-event window: the first pre_event_s, cut where motion starts (the
 *    table leaves its starting level by onset_g); accelerometer offsets and
 *    the LVDT's zero come from it; nothing is high-passed;
 *  - HPGA and VPGA from the table accelerometers with their times; k by least
 *    squares of the vertical on the horizontal over the run (tv = k th), the
 *    horizontal's pre-event variance taken out of the denominator, so that
 *    noise neither raises it nor hides its sign (in phase > 0); VPGA / HPGA
 *    beside it as k_peaks; the deviations from the targets;
 *  - each tracked sensor's noise floor from the pre-event window: the rms
 *    about its mean and its largest excursion (below_noise:CH when a peak is
 *    within 3 times it; the vertical at a target k of 0 is meant to be);
 *  - peak relative displacement (LVDT), the block's absolute horizontal
 *    acceleration at that instant on the sliding side (the last sliding
 *    sample before the peak, as the model's; a block that did not slide moves
 *    with the floor, and its acceleration at the peak is HPGA, as the
 *    model's), the peak block acceleration, the residual
 *    (mean of the last 0.5 s) and the time spent sliding (LVDT velocity above
 *    a noise-aware threshold);
 *  - mu_d identified (the report's §4.2.3): while the block slides its
 *    absolute acceleration is mu_d (g + yg), so mu_d = |a_block| / (g + yg)
 *    per sliding sample, summarised by the median with 1.4826 MAD as scatter;
 *  - quality flags, comma-separated: saturated:CH (raw codes at the
 *    converter's end: HPGA, VPGA, k, mu_d, the sliding and the acceleration
 *    at the peak that depend on the channel are refused, NAN), clipped:CH, flat:CH, spike:CH,
 *    nonfinite:CH, lvdt_stroke, noisy_pre:CH, hpga_off_target, k_off_target,
 *    hpga_implausible (above SL_HPGA_PLAUSIBLE_G),
 *    markers_disagree, no_table_h, no_table_v, no_lvdt, no_block_h,
 *    below_noise:CH, mu_d_unidentified (it slid, too briefly),
 *    lvdt_accel_disagree (each slide's travel by the LVDT and by the double
 *    integral of block - table acceleration from rest, exact between stops,
 *    differ by more than 25 % once they travel 0.1 in). A spike is a
 *    jump over spike_fraction of the range and 10 times the pre-event
 *    jitter. A block that did not slide (slide_time 0) is an observation,
 *    not a flag: no flat:lvdt, no mu_d. */
#ifndef SL_REDUCE_H
#define SL_REDUCE_H

#include <stddef.h>

#include "formats/chanmap.h"
#include "reduce/reduction.h"

struct sl_err;

struct sl_reduce_opts {
    double pre_event_s;      /* 1.0 */
    double onset_g;          /* 0.02 */
    double lowpass_hz;       /* 0: off; else a zero-phase Butterworth on the table's
                                accelerometers (HPGA, VPGA, k), never the block's */
    int lowpass_order;       /* 4 */
    double spike_fraction;   /* 0.25 of the channel's range */
    double clip_fraction;    /* 0.005 of full scale */
    double pre_noise_g;      /* 0.01 g rms in the pre-event window */
    double pre_noise_lvdt_m; /* 0.0005 m rms */
    double hpga_tolerance;   /* 0.10: relative */
    double k_tolerance;      /* 0.05: absolute */
    double marker_tolerance; /* 0.10 */
    double slide_speed_ms;   /* 0.005 m/s at least */
};
void sl_reduce_defaults(struct sl_reduce_opts *o);
/* the options as JSON, with the processing version */
int sl_reduce_processing_json(const struct sl_reduce_opts *o, char *buf, size_t len);

struct sl_reduce_channel {
    const char *name;
    enum sl_role role;
    double full_scale_si; /* 0: not given */
    const double *x;      /* SI (m/s² for accelerometers, m for the LVDT): the
                             samples for sl_reduce; sl_reducer_new ignores it */
    int length;           /* its SI unit is m (a controller's displacement) */
};

/* The reducer's view of a map's channels (names point into map). */
void sl_reduce_channels(const struct sl_chanmap *map, struct sl_reduce_channel *ch);

struct sl_reduce_targets {
    double target_hpga_g, target_k;       /* NAN: not given */
    double marker_left_m, marker_right_m; /* NAN: not given */
};

struct sl_reduce_input {
    double rate_hz;
    size_t n;
    const struct sl_reduce_channel *ch;
    size_t nchan;
    struct sl_reduce_targets t;
};

/* A whole run at once (the input is not changed). */
int sl_reduce(const struct sl_reduce_input *in, const struct sl_reduce_opts *o,
              struct sl_reduction *r, struct sl_err *err);

/* The same reduction as the run streams by, block after block, so a run is
 * reduced the moment it ends without being read again: the blocks may have
 * any sizes and the result is the same to the bit. Memory is small and
 * fixed apart from the mu_d samples (and, with a low-pass, the role
 * channels, which a zero-phase filter needs whole). Channel names are
 * copied. */
struct sl_reducer;
struct sl_reducer *sl_reducer_new(double rate_hz, const struct sl_reduce_channel *ch, size_t nchan,
                                  const struct sl_reduce_opts *o, struct sl_err *err);
/* n frames: x[c] points to channel c's n samples, SI */
int sl_reducer_feed(struct sl_reducer *r, const double *const *x, size_t n, struct sl_err *err);
/* n frames of raw samples (int32_t if is_int, else double), frame f's sample
 * of channel c at raw[f * stride + col[c]], converted by conv[c] */
int sl_reducer_feed_raw(struct sl_reducer *r, const struct sl_si_conv *conv, const size_t *col,
                        const void *raw, int is_int, size_t stride, size_t n, struct sl_err *err);
int sl_reducer_finish(struct sl_reducer *r, const struct sl_reduce_targets *t,
                      struct sl_reduction *out, struct sl_err *err);
/* Keep the table_h channel whole, and table_v beside it, their pre-event
 * offsets taken off and before any filter (call before the first block):
 * sl_reducer_table_h gives it, the frames fed so far, for the work outside
 * the reducer (the achieved spectrum, lab/spectrum.h; the model at the
 * achieved input, lab/runmodel.h). NULL and 0 when not kept or no table_h. */
void sl_reducer_keep_table_h(struct sl_reducer *r);
const double *sl_reducer_table_h(const struct sl_reducer *r, size_t *n);
/* table_v kept the same way, beside it (NULL and 0: no table_v) */
const double *sl_reducer_table_v(const struct sl_reducer *r, size_t *n);
/* the pre-event offset taken off a role's channel, SI; NAN before the
 * window is known or without the channel */
double sl_reducer_offset(const struct sl_reducer *r, enum sl_role role);
void sl_reducer_free(struct sl_reducer *r);

/* Add a flag (what, or what:chan) to a reduction's flags, once. */
void sl_reduction_flag(struct sl_reduction *r, const char *what, const char *chan);

#endif
