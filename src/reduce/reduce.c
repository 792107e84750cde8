/* reduce.c — per-run reduction (see reduce.h). */
#include "reduce.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/campaign.h"
#include "model/err.h"
#include "model/units.h"
#include "signal.h"

void sl_reduce_defaults(struct sl_reduce_opts *o)
{
    *o = (struct sl_reduce_opts){
        .pre_event_s = 1.0,
        .onset_g = 0.02,
        .lowpass_hz = 0.0,
        .lowpass_order = 4,
        .spike_fraction = 0.25,
        .clip_fraction = 0.005,
        .pre_noise_g = 0.01,
        .pre_noise_lvdt_m = 0.0005,
        .hpga_tolerance = 0.10,
        .k_tolerance = 0.05,
        .marker_tolerance = 0.10,
        .slide_speed_ms = 0.005,
    };
}

int sl_reduce_processing_json(const struct sl_reduce_opts *o, char *buf, size_t len)
{
    char lp[128];
    if (o->lowpass_hz > 0)
        snprintf(lp, sizeof lp,
                 "{\"type\":\"butterworth\",\"order\":%d,\"cutoff_hz\":%.17g,\"zero_phase\":true}",
                 o->lowpass_order, o->lowpass_hz);
    else
        snprintf(lp, sizeof lp, "null");
    int n = snprintf(buf, len,
                     "{\"version\":%d,\"pre_event_s\":%.17g,\"onset_g\":%.17g,"
                     "\"offsets\":\"pre-event mean, accelerometers\",\"lvdt_zero\":\"pre-event "
                     "mean\",\"highpass\":null,\"lowpass\":%s,\"spike_fraction\":%.17g,"
                     "\"clip_fraction\":%.17g,\"pre_noise_g\":%.17g,\"pre_noise_lvdt_m\":%.17g,"
                     "\"hpga_tolerance\":%.17g,\"k_tolerance\":%.17g,\"marker_tolerance\":%.17g,"
                     "\"slide_speed_ms\":%.17g}",
                     SL_REDUCE_VERSION, o->pre_event_s, o->onset_g, lp, o->spike_fraction,
                     o->clip_fraction, o->pre_noise_g, o->pre_noise_lvdt_m, o->hpga_tolerance,
                     o->k_tolerance, o->marker_tolerance, o->slide_speed_ms);
    return n > 0 && (size_t)n < len ? 0 : -1;
}

void sl_reduce_channels(const struct sl_chanmap *map, struct sl_reduce_channel *ch)
{
    for (size_t c = 0; c < map->n; c++) {
        const struct sl_channel *q = &map->ch[c];
        ch[c] = (struct sl_reduce_channel){
            q->name, q->role, q->full_scale > 0 ? sl_unit_to_si(q->unit, q->full_scale) : 0.0, NULL,
            sl_unit_is_length(q->unit)};
    }
}

/* a flag, once: "what" or "what:CHANNEL" */
void sl_reduction_flag(struct sl_reduction *r, const char *what, const char *chan)
{
    char tok[128];
    snprintf(tok, sizeof tok, "%s%s%s", what, chan ? ":" : "", chan ? chan : "");
    size_t n = strlen(tok), at = strlen(r->flags);
    for (const char *f = r->flags; *f;) { /* whole flags only: flat:a is not flat:ab */
        size_t k = strcspn(f, ",");
        if (k == n && !strncmp(f, tok, n))
            return;
        f += k + (f[k] == ',');
    }
    if (SL_NEVER(at + n + 2 > sizeof r->flags))
        return;
    snprintf(r->flags + at, sizeof r->flags - at, "%s%s", at ? "," : "", tok);
}

/* the k-th smallest of v[0..n-1] (Hoare's selection, v is reordered) */
static double select_kth(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        double pivot = v[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot)
                i++;
            while (v[j] > pivot)
                j--;
            if (i <= j) {
                double t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return v[k];
    }
    return v[k];
}

static double median(double *v, size_t n)
{
    double hi = select_kth(v, n, n / 2);
    if (n % 2)
        return hi;
    double lo = v[0]; /* the largest of the lower half, left below n / 2 */
    for (size_t i = 1; i < n / 2; i++)
        lo = v[i] > lo ? v[i] : lo;
    return 0.5 * (lo + hi);
}

static double mean_of(const double *x, size_t a, size_t b)
{
    double s = 0;
    size_t m = 0;
    for (size_t i = a; i < b; i++)
        if (isfinite(x[i])) {
            s += x[i];
            m++;
        }
    return m ? s / m : 0.0;
}

static double rms_about(const double *x, size_t a, size_t b, double mu)
{
    double s = 0;
    size_t m = 0;
    for (size_t i = a; i < b; i++)
        if (isfinite(x[i])) {
            s += (x[i] - mu) * (x[i] - mu);
            m++;
        }
    return m ? sqrt(s / m) : 0.0;
}

enum { SL_REDUCER_BLOCK = 512 };

/* what is tracked of each channel as recorded */
struct chan_track {
    char name[64];
    enum sl_role role;
    double fs, clip_at;
    double lo, hi;
    size_t run, bad;
    int clipped;
    size_t saturated; /* samples at the converter's end codes */
    double a, b;      /* the two samples before the next (NAN: none, or not finite) */
    double spike;     /* largest min(|v - a|, |v - b|) of a sample leaving both the same way */
    double pre_mu, pre_rms, pre_peak;
    double pre_jitter; /* 1.4826 MAD of the pre-event window's steps: the noise
                          a sample-to-sample jump is judged against */
    int length;        /* in m: a controller's displacement */
};

/* the last few samples, for the velocity's neighbours and the look back
 * from the peak */
struct ring_slot {
    double v, ab, tv, ar; /* ar: the block's acceleration relative to the table */
};

struct sl_reducer {
    struct sl_reduce_opts o;
    double rate, dt;
    size_t nchan;
    struct chan_track ch[SL_MAX_CHANNELS];
    int idx[SL_ROLE_COUNT]; /* the first channel of each role, -1 if none */
    int err;                /* a feed failed: finish refuses */
    /* the first frames, held until the pre-event window is known */
    double *held;
    size_t nheld, hold; /* channel c at held[c * hold] */
    int started;
    size_t n; /* frames fed */
    size_t npre;
    double off[SL_ROLE_COUNT]; /* the pre-event offsets (LVDT: its zero) */
    double vthr;
    /* with a low-pass, the role channels kept whole */
    double *keep[SL_ROLE_COUNT];
    size_t nkeep, keep_cap;
    /* table_h and table_v kept whole on request (sl_reducer_keep_table_h,
     * and with a command channel); command_h and feedback_h, when there is
     * a command */
    int keep_series;
    double *series, *series_v, *ctl[2];
    size_t nseries, series_cap;
    /* the tracked quantities, over the offset (and filtered) role channels */
    size_t i; /* frames tracked */
    double th_peak, tv_peak, ab_peak, x_peak;
    double shh, shv; /* sums of th^2 and th tv: k by least squares */
    size_t nhv;
    /* each slide's travel, by the LVDT and by the relative acceleration
     * integrated twice from rest (exact between stops: no drift builds up) */
    double slide_x0, slide_v, slide_x, path_lvdt, path_acc;
    size_t th_at, tv_at, x_at;
    double acc_at_peak;
    double x1, x2; /* x[i - 1], x[i - 2] */
    struct ring_slot *ring;
    size_t ring_mask, back;
    double *tail;
    size_t ntail, tail_mask;
    size_t nslide, nmu, mu_cap;
    double *mu;
    double *conv; /* feed_raw's converted block */
};

static const enum sl_role tracked[] = {SL_ROLE_TABLE_H, SL_ROLE_TABLE_V, SL_ROLE_BLOCK_H,
                                       SL_ROLE_LVDT};

/* 2^k - 1 for the least 2^k >= n (and >= 4) */
static size_t pow2_mask(size_t n)
{
    size_t p = 4;
    while (p < n)
        p *= 2;
    return p - 1;
}

struct sl_reducer *sl_reducer_new(double rate_hz, const struct sl_reduce_channel *ch, size_t nchan,
                                  const struct sl_reduce_opts *o, struct sl_err *err)
{
    if (!(rate_hz > 0)) {
        sl_err_set(err, "reduce: the rate must be > 0");
        return NULL;
    }
    if (nchan > SL_MAX_CHANNELS) {
        sl_err_set(err, "reduce: %zu channels (at most %d)", nchan, SL_MAX_CHANNELS);
        return NULL;
    }
    if (!(o->pre_event_s >= 0) || !(o->pre_event_s * rate_hz < 1e7)) {
        sl_err_set(err, "reduce: a pre-event window of %g s at %g samples/s", o->pre_event_s,
                   rate_hz);
        return NULL;
    }
    struct sl_reducer *r = calloc(1, sizeof *r);
    if (!r) {
        sl_err_set(err, "out of memory");
        return NULL;
    }
    r->o = *o;
    r->rate = rate_hz;
    r->dt = 1.0 / rate_hz;
    r->nchan = nchan;
    for (int k = 0; k < SL_ROLE_COUNT; k++)
        r->idx[k] = -1;
    for (size_t c = 0; c < nchan; c++) {
        struct chan_track *t = &r->ch[c];
        snprintf(t->name, sizeof t->name, "%s", ch[c].name);
        t->role = ch[c].role;
        t->length = ch[c].length;
        t->fs = ch[c].full_scale_si;
        t->clip_at = t->fs > 0 ? (1.0 - o->clip_fraction) * t->fs : INFINITY;
        t->a = t->b = NAN;
        t->lo = INFINITY;
        t->hi = -INFINITY;
        if (r->idx[t->role] < 0)
            r->idx[t->role] = (int)c;
    }
    if (r->idx[SL_ROLE_COMMAND_H] >= 0) /* the table is compared with its command */
        r->keep_series = 1;
    /* the window is the first pre_event_s but at most half the run: known
     * for sure once twice the window has come (and 3 frames, for a velocity) */
    size_t npre0 = (size_t)llround(o->pre_event_s * rate_hz);
    r->hold = 2 * npre0 > 3 ? 2 * npre0 : 3;
    /* rings of powers of two: the look back from the peak and the
     * velocity's neighbours; the last 0.5 s for the residual */
    r->back = (size_t)ceil(0.1 * rate_hz);
    r->ring_mask = pow2_mask(r->back + 2);
    r->ntail = (size_t)llround(0.5 * rate_hz);
    r->tail_mask = pow2_mask(r->ntail);
    r->held = malloc(r->hold * (nchan ? nchan : 1) * sizeof *r->held);
    r->ring = calloc(r->ring_mask + 1, sizeof *r->ring);
    r->tail = malloc((r->tail_mask + 1) * sizeof *r->tail);
    r->conv = malloc((nchan ? nchan : 1) * SL_REDUCER_BLOCK * sizeof *r->conv);
    if (!r->held || !r->ring || !r->tail || !r->conv) {
        sl_reducer_free(r);
        sl_err_set(err, "out of memory");
        return NULL;
    }
    return r;
}

void sl_reducer_keep_table_h(struct sl_reducer *r)
{
    r->keep_series = 1;
}

const double *sl_reducer_table_h(const struct sl_reducer *r, size_t *n)
{
    *n = r->nseries;
    return r->series;
}

const double *sl_reducer_table_v(const struct sl_reducer *r, size_t *n)
{
    *n = r->series_v ? r->nseries : 0;
    return r->series_v;
}

double sl_reducer_offset(const struct sl_reducer *r, enum sl_role role)
{
    return r->started && role >= 0 && role < SL_ROLE_COUNT && r->idx[role] >= 0 ? r->off[role]
                                                                                : NAN;
}

void sl_reducer_free(struct sl_reducer *r)
{
    if (!r)
        return;
    free(r->held);
    free(r->series);
    free(r->series_v);
    free(r->ctl[0]);
    free(r->ctl[1]);
    for (int k = 0; k < SL_ROLE_COUNT; k++)
        free(r->keep[k]);
    free(r->ring);
    free(r->tail);
    free(r->mu);
    free(r->conv);
    free(r);
}

/* flags that look at a channel as recorded: range, clipping, non-finite
 * samples, spikes (a sample that leaves both neighbours, the same way, by
 * more than a fraction of the range; a step, such as the block's
 * acceleration reversing under Coulomb friction, is not one) */
static void check_samples(struct chan_track *t, const double *x, size_t n)
{
    /* a and b hold NAN for a non-finite sample, so that any comparison
     * with one fails, as the spike test wants */
    double lo = t->lo, hi = t->hi, a = t->a, b = t->b, spike = t->spike, clip_at = t->clip_at;
    size_t run = t->run, bad = t->bad;
    int clipped = t->clipped;
    for (size_t i = 0; i < n; i++) {
        double v = x[i];
        int finite = isfinite(v);
        double da = b - a, dv = b - (finite ? v : NAN); /* b, the middle sample */
        if (da * dv > 0) {
            double m = fabs(da) < fabs(dv) ? fabs(da) : fabs(dv);
            spike = m > spike ? m : spike;
        }
        a = b;
        b = finite ? v : NAN;
        if (!finite) {
            bad++;
            run = 0;
            continue;
        }
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
        if (fabs(v) >= clip_at) {
            if (++run == 3)
                clipped = 1;
        } else {
            run = 0;
        }
    }
    t->lo = lo, t->hi = hi, t->a = a, t->b = b, t->spike = spike;
    t->run = run, t->bad = bad, t->clipped = clipped;
}

/* the role channels' quantities, frame by frame: peaks, the LVDT's
 * velocity by central differences, the time sliding, the mu_d samples (from
 * samples well inside a slide: both neighbours slide the same way), the
 * block's acceleration at the LVDT's peak and the last samples for the
 * residual */
static int track(struct sl_reducer *r, const double *th, const double *tv, const double *ab,
                 const double *x, size_t n, struct sl_err *err)
{
    double half_rate = 0.5 * r->rate, vthr = r->vthr;
    size_t M = r->ring_mask;
    for (size_t f = 0; f < n; f++) {
        size_t i = r->i + f;
        if (th && (i == 0 || fabs(th[f]) > r->th_peak))
            r->th_peak = fabs(th[f]), r->th_at = i;
        if (tv && (i == 0 || fabs(tv[f]) > r->tv_peak))
            r->tv_peak = fabs(tv[f]), r->tv_at = i;
        if (th && tv) {
            r->shh += th[f] * th[f];
            r->shv += th[f] * tv[f];
            r->nhv++;
        }
        if (ab && (i == 0 || fabs(ab[f]) > r->ab_peak))
            r->ab_peak = fabs(ab[f]);
        if (!x)
            continue;
        struct ring_slot *s = &r->ring[i & M];
        s->v = 0.0; /* v[0], and v[n - 1] at the end, are 0 */
        s->ab = ab ? ab[f] : 0.0;
        s->tv = tv ? tv[f] : 0.0;
        s->ar = ab && th ? ab[f] - th[f] : 0.0;
        if (i >= 2) {
            double vm = (x[f] - r->x2) * half_rate; /* v[i - 1] */
            struct ring_slot *m = &r->ring[(i - 1) & M];
            m->v = vm;
            if (fabs(vm) > vthr)
                r->nslide++;
            if (ab && th && i >= 3) { /* the step from i - 2 to i - 1 */
                const struct ring_slot *q = &r->ring[(i - 2) & M];
                int now = fabs(vm) > vthr, before = fabs(q->v) > vthr;
                if (now && !before) {
                    r->slide_x0 = r->x2;
                    r->slide_v = r->slide_x = 0.0;
                }
                if (now || before) {
                    double v1 = r->slide_v + 0.5 * (q->ar + m->ar) * r->dt;
                    r->slide_x += 0.5 * (r->slide_v + v1) * r->dt;
                    r->slide_v = v1;
                }
                if (before && !now) {
                    r->path_lvdt += fabs(r->x1 - r->slide_x0);
                    r->path_acc += fabs(r->slide_x);
                }
            }
            if (i >= 4 && ab) { /* mu_d at i - 2, between v[i - 3] and v[i - 1] */
                const struct ring_slot *c = &r->ring[(i - 2) & M], *p = &r->ring[(i - 3) & M];
                if (fabs(c->v) > vthr && p->v * c->v > 0 && vm * c->v > 0 && fabs(p->v) > vthr &&
                    fabs(vm) > vthr) {
                    double nf = SL_G + c->tv;
                    if (nf > 0) {
                        if (r->nmu == r->mu_cap) {
                            size_t cap = r->mu_cap ? 2 * r->mu_cap : 4096;
                            double *mu = realloc(r->mu, cap * sizeof *mu);
                            if (!mu)
                                return sl_err_set(err, "out of memory");
                            r->mu = mu, r->mu_cap = cap;
                        }
                        r->mu[r->nmu++] = fabs(c->ab) / nf;
                    }
                }
            }
        }
        if (i == 0 || fabs(x[f]) > r->x_peak) {
            r->x_peak = fabs(x[f]), r->x_at = i;
            /* the block's acceleration at the peak, on the sliding side as
             * the model's: the peak is where the block stops, so the last
             * sliding sample before it (within 0.1 s), else the sample itself */
            size_t j = i > 0 ? i - 1 : 0;
            while (j > 0 && i - j < r->back && !(fabs(r->ring[j & M].v) > vthr))
                j--;
            r->acc_at_peak = fabs(fabs(r->ring[j & M].v) > vthr ? r->ring[j & M].ab : s->ab);
        }
        r->tail[i & r->tail_mask] = x[f];
        r->x2 = r->x1;
        r->x1 = x[f];
    }
    r->i += n;
    return 0;
}

/* the controller's roles kept with a command: command_h, feedback_h */
static const enum sl_role ctl_roles[2] = {SL_ROLE_COMMAND_H, SL_ROLE_FEEDBACK_H};

/* the pre-event offsets taken off, then tracked; or kept whole for the filter */
static int track_raw(struct sl_reducer *r, const double *const *x, size_t n, struct sl_err *err)
{
    enum { B = 256 };
    double w[4][B];
    for (size_t at = 0; at < n; at += B) {
        size_t m = n - at < B ? n - at : B;
        const double *p[4] = {0};
        for (int q = 0; q < 4; q++) {
            int c = r->idx[tracked[q]];
            if (c < 0)
                continue;
            double mu = r->off[tracked[q]], *out = w[q];
            const double *in = x[c] + at;
            for (size_t i = 0; i < m; i++)
                out[i] = isfinite(in[i]) ? in[i] - mu : 0.0;
            p[q] = out;
        }
        if (r->keep_series && p[0]) {
            if (r->nseries + m > r->series_cap) {
                size_t cap = r->series_cap ? 2 * r->series_cap : 65536;
                while (cap < r->nseries + m)
                    cap *= 2;
                for (int q = -2; q < 2; q++) {
                    double **to = q == -2 ? &r->series_v : q < 0 ? &r->series : &r->ctl[q];
                    if (q == -2 && !p[1])
                        continue;
                    if (q >= 0 && r->idx[ctl_roles[q]] < 0)
                        continue;
                    double *k = realloc(*to, cap * sizeof *k);
                    if (!k)
                        return sl_err_set(err, "out of memory");
                    *to = k;
                }
                r->series_cap = cap;
            }
            memcpy(r->series + r->nseries, p[0], m * sizeof(double));
            if (p[1])
                memcpy(r->series_v + r->nseries, p[1], m * sizeof(double));
            for (int q = 0; q < 2; q++) { /* the controller's, their offsets off */
                int c = r->idx[ctl_roles[q]];
                if (c < 0)
                    continue;
                const double *in = x[c] + at;
                double mu = r->off[ctl_roles[q]];
                for (size_t i = 0; i < m; i++)
                    r->ctl[q][r->nseries + i] = isfinite(in[i]) ? in[i] - mu : 0.0;
            }
            r->nseries += m;
        }
        if (r->o.lowpass_hz > 0) { /* the filter needs them whole */
            if (r->nkeep + m > r->keep_cap) {
                size_t cap = r->keep_cap ? 2 * r->keep_cap : 65536;
                while (cap < r->nkeep + m)
                    cap *= 2;
                for (int q = 0; q < 4; q++) {
                    if (!p[q])
                        continue;
                    double *k = realloc(r->keep[tracked[q]], cap * sizeof *k);
                    if (!k)
                        return sl_err_set(err, "out of memory");
                    r->keep[tracked[q]] = k;
                }
                r->keep_cap = cap;
            }
            for (int q = 0; q < 4; q++)
                if (p[q])
                    memcpy(r->keep[tracked[q]] + r->nkeep, p[q], m * sizeof(double));
            r->nkeep += m;
        } else if (track(r, p[0], p[1], p[2], p[3], m, err) < 0) {
            return -1;
        }
    }
    return 0;
}

/* The pre-event window, the offsets and the velocity threshold, from the
 * frames held; then the held frames go the way of every other. */
static int start(struct sl_reducer *r, struct sl_err *err)
{
    size_t n = r->nheld, H = r->hold;
    size_t npre = (size_t)llround(r->o.pre_event_s * r->rate);
    if (npre > n / 2) /* only when the run is shorter than twice the window */
        npre = n / 2;
    if (r->idx[SL_ROLE_TABLE_H] >= 0) { /* cut where the table moves */
        const double *x = r->held + (size_t)r->idx[SL_ROLE_TABLE_H] * H;
        size_t nb = npre < 10 ? npre : 10;
        double base = mean_of(x, 0, nb);
        for (size_t i = nb; i < npre; i++)
            if (isfinite(x[i]) && fabs(x[i] - base) > r->o.onset_g * SL_G) {
                npre = i;
                break;
            }
    }
    if (npre < 2)
        npre = 2;
    r->npre = npre;
    for (size_t c = 0; c < r->nchan; c++) {
        struct chan_track *t = &r->ch[c];
        const double *x = r->held + c * H;
        t->pre_mu = mean_of(x, 0, npre);
        t->pre_rms = rms_about(x, 0, npre, t->pre_mu);
        t->pre_peak = 0.0;
        for (size_t i = 0; i < npre; i++)
            if (isfinite(x[i]) && fabs(x[i] - t->pre_mu) > t->pre_peak)
                t->pre_peak = fabs(x[i] - t->pre_mu);
        double *d = malloc(npre * sizeof *d);
        if (!d)
            return sl_err_set(err, "out of memory");
        size_t m = 0;
        for (size_t i = 1; i < npre; i++)
            if (isfinite(x[i]) && isfinite(x[i - 1]))
                d[m++] = fabs(x[i] - x[i - 1]);
        t->pre_jitter = m ? 1.4826 * median(d, m) : 0.0;
        free(d);
    }
    for (int k = 0; k < SL_ROLE_COUNT; k++)
        if (r->idx[k] >= 0)
            r->off[k] = r->ch[r->idx[k]].pre_mu;
    /* the sliding threshold clears the pre-event noise and quantisation */
    r->vthr = r->o.slide_speed_ms;
    if (r->idx[SL_ROLE_LVDT] >= 0) {
        const double *x = r->held + (size_t)r->idx[SL_ROLE_LVDT] * H;
        double mu = r->off[SL_ROLE_LVDT], s = 0;
        size_t m = 0;
        for (size_t i = 1; i < npre; i++) {
            double a = isfinite(x[i - 1]) ? x[i - 1] - mu : 0.0;
            double b = isfinite(x[i + 1]) ? x[i + 1] - mu : 0.0;
            double v = (b - a) * (0.5 * r->rate);
            if (isfinite(v)) {
                s += v * v;
                m++;
            }
        }
        double vn = m ? sqrt(s / m) : 0.0;
        r->vthr = fmax(r->o.slide_speed_ms, 5.0 * vn);
    }
    r->started = 1;
    const double *x[SL_MAX_CHANNELS];
    for (size_t c = 0; c < r->nchan; c++) {
        x[c] = r->held + c * H;
        check_samples(&r->ch[c], x[c], n);
    }
    return track_raw(r, x, n, err);
}

int sl_reducer_feed(struct sl_reducer *r, const double *const *x, size_t n, struct sl_err *err)
{
    if (r->err)
        return sl_err_set(err, "reduce: an earlier block failed");
    size_t at = 0;
    if (!r->started) {
        size_t m = r->hold - r->nheld < n ? r->hold - r->nheld : n;
        for (size_t c = 0; c < r->nchan; c++)
            memcpy(r->held + c * r->hold + r->nheld, x[c], m * sizeof(double));
        r->nheld += m;
        r->n += m;
        at = m;
        if (r->nheld < r->hold)
            return 0;
        if (start(r, err) < 0)
            goto fail;
    }
    if (at < n) {
        const double *y[SL_MAX_CHANNELS];
        for (size_t c = 0; c < r->nchan; c++) {
            y[c] = x[c] + at;
            check_samples(&r->ch[c], y[c], n - at);
        }
        if (track_raw(r, y, n - at, err) < 0)
            goto fail;
        r->n += n - at;
    }
    return 0;
fail:
    r->err = 1;
    return -1;
}

int sl_reducer_feed_raw(struct sl_reducer *r, const struct sl_si_conv *conv, const size_t *col,
                        const void *raw, int is_int, size_t stride, size_t n, struct sl_err *err)
{
    enum { B = SL_REDUCER_BLOCK };
    const double *x[SL_MAX_CHANNELS];
    for (size_t at = 0; at < n; at += B) {
        size_t m = n - at < B ? n - at : B;
        for (size_t c = 0; c < r->nchan; c++) {
            size_t off = at * stride + col[c];
            const void *src = is_int ? (const void *)((const int32_t *)raw + off)
                                     : (const void *)((const double *)raw + off);
            sl_si_conv_apply(&conv[c], src, is_int, stride, m, r->conv + c * B);
            x[c] = r->conv + c * B;
            if (is_int && conv[c].code_lo < conv[c].code_hi) {
                const int32_t *q = src;
                int32_t lo = conv[c].code_lo, hi = conv[c].code_hi;
                for (size_t i = 0; i < m; i++)
                    r->ch[c].saturated += q[i * stride] <= lo || q[i * stride] >= hi;
            }
        }
        if (sl_reducer_feed(r, x, m, err) < 0)
            return -1;
    }
    return 0;
}

/* a spike is this many times the channel's pre-event jitter at least, and a
 * peak below this many times its pre-event noise peak is noise */
#define SPIKE_NOISE 10.0
/* mu_d is the median of this many sliding samples at least */
#define MU_D_MIN_SAMPLES 10
/* the LVDT and the double integral of (block - table) agree on the slides'
 * travel within 25 %, once they travel 0.1 in */
#define LVDT_ACCEL_TOLERANCE 0.25
#define LVDT_ACCEL_MIN_M 0.00254
#define PEAK_OVER_NOISE 3.0

/* A peak at the converter's end is no measurement: the numbers that depend
 * on a saturated role channel are refused (empty), its flag says why. */
static void refuse_saturated(const struct sl_reducer *r, struct sl_reduction *res)
{
    int th = r->idx[SL_ROLE_TABLE_H], tv = r->idx[SL_ROLE_TABLE_V];
    int ab = r->idx[SL_ROLE_BLOCK_H], x = r->idx[SL_ROLE_LVDT];
    int sh = th >= 0 && r->ch[th].saturated, sv = tv >= 0 && r->ch[tv].saturated;
    int sb = ab >= 0 && r->ch[ab].saturated, sx = x >= 0 && r->ch[x].saturated;
    if (sh)
        res->hpga_ms2 = res->hpga_time_s = res->hpga_deviation = NAN;
    if (sv)
        res->vpga_ms2 = res->vpga_time_s = NAN;
    if (sh || sv)
        res->k = res->k_deviation = NAN;
    if (sx)
        res->peak_disp_m = res->peak_disp_time_s = res->residual_disp_m = res->slide_time_s = NAN;
    if (sb)
        res->peak_block_acc_ms2 = NAN;
    if (sb || sx)
        res->acc_at_peak_ms2 = NAN;
    if (sb || sv || sx) { /* mu_d = |a_block| / (g + yg) while the LVDT says it slides */
        res->mu_d = res->mu_d_scatter = NAN;
        res->mu_d_samples = 0;
    }
}

/* The table against the controller's horizontal command: a command in
 * acceleration against table_h; a command in displacement against a
 * feedback_h in displacement, else (differenced twice) against table_h.
 * The lag is where their cross-correlation peaks within +-0.5 s, to a
 * fraction of a sample by the parabola through it and its neighbours
 * (positive: the table after the command); the ratio the achieved peak
 * over the commanded, like against like (none for a displacement command
 * without a displacement feedback). */
static int controller(const struct sl_reducer *r, struct sl_reduction *res, struct sl_err *err)
{
    int cc = r->idx[SL_ROLE_COMMAND_H], fb = r->idx[SL_ROLE_FEEDBACK_H];
    size_t n = r->nseries;
    if (cc < 0 || !r->ctl[0] || n < 8)
        return 0;
    int cmd_len = r->ch[cc].length, fb_len = fb >= 0 && r->ch[fb].length;
    const double *x = r->ctl[0], *y = cmd_len && fb_len ? r->ctl[1] : r->series;
    double *acc = NULL;
    if (cmd_len && !fb_len) { /* the command's acceleration */
        if (!(acc = calloc(n, sizeof *acc)))
            return sl_err_set(err, "out of memory");
        for (size_t i = 1; i + 1 < n; i++)
            acc[i] = (x[i + 1] - 2.0 * x[i] + x[i - 1]) * r->rate * r->rate;
        x = acc;
    }
    double px = 0.0, py = 0.0;
    for (size_t i = 0; i < n; i++) {
        px = fabs(x[i]) > px ? fabs(x[i]) : px;
        py = fabs(y[i]) > py ? fabs(y[i]) : py;
    }
    long L = lround(0.5 * r->rate), best = 0;
    if (L > (long)n / 4)
        L = (long)n / 4;
    double cbest = -INFINITY;
    for (long l = -L; l <= L; l++) {
        double c = 0.0; /* sum of x[i] y[i + l] */
        for (long i = l < 0 ? -l : 0; i < (long)n && i + l < (long)n; i++)
            c += x[i] * y[i + l];
        if (c > cbest)
            cbest = c, best = l;
    }
    /* the neighbours of the best lag, for the parabola */
    double cn[3];
    for (int k = 0; k < 3; k++) {
        long l = best - 1 + k;
        double c = 0.0;
        for (long i = l < 0 ? -l : 0; i < (long)n && i + l < (long)n; i++)
            c += x[i] * y[i + l];
        cn[k] = c;
    }
    double den = cn[0] - 2.0 * cn[1] + cn[2];
    double frac = den < 0.0 ? 0.5 * (cn[0] - cn[2]) / den : 0.0;
    if (px > 0.0 && cbest > 0.0) {
        res->command_lag_ms = 1000.0 * (best + frac) / r->rate;
        /* like against like: a displacement differenced twice is too
         * rough a peak (a count's step is rate^2 counts of acceleration) */
        if (!acc)
            res->command_peak_ratio = py / px;
    }
    free(acc);
    return 0;
}

int sl_reducer_finish(struct sl_reducer *r, const struct sl_reduce_targets *t,
                      struct sl_reduction *out, struct sl_err *err)
{
    struct sl_reduction *res = out;
    memset(res, 0, sizeof *res);
    res->hpga_ms2 = res->hpga_time_s = res->vpga_ms2 = res->vpga_time_s = res->k = NAN;
    res->hpga_deviation = res->k_deviation = NAN;
    res->peak_disp_m = res->peak_disp_time_s = res->acc_at_peak_ms2 = res->peak_block_acc_ms2 = NAN;
    res->residual_disp_m = res->slide_time_s = res->mu_d = res->mu_d_scatter = NAN;
    if (r->err)
        return sl_err_set(err, "reduce: an earlier block failed");
    size_t n = r->n;
    if (n < 3)
        return sl_err_set(err, "reduce: a run needs at least 3 frames (got %zu)", n);
    if (!r->started && start(r, err) < 0)
        return -1;
    if (r->o.lowpass_hz > 0) {
        /* the table's accelerometers only: the block's acceleration at the
         * peak and mu_d are read across the stop instant, where the block's
         * acceleration jumps from mu_d (g + yg) to the floor's, a jump a
         * filter smears; they come from the block signal as recorded */
        for (int q = 0; q < 2; q++)
            if (r->keep[tracked[q]] &&
                sl_lowpass_zero_phase(r->keep[tracked[q]], r->nkeep, r->rate, r->o.lowpass_hz,
                                      r->o.lowpass_order, err) < 0)
                return -1;
        if (track(r, r->keep[SL_ROLE_TABLE_H], r->keep[SL_ROLE_TABLE_V], r->keep[SL_ROLE_BLOCK_H],
                  r->keep[SL_ROLE_LVDT], r->nkeep, err) < 0)
            return -1;
    }
    res->pre_event_used_s = r->npre * r->dt;
    res->command_lag_ms = res->command_peak_ratio = NAN;
    res->k_peaks = res->spectrum_ratio_mean = res->spectrum_ratio_min = NAN;
    res->spectrum_ratio_max = NAN;
    for (int m = 0; m < SL_MODEL_SOURCES; m++)
        res->model[m] = (struct sl_reduction_model){NAN, NAN, NAN, NAN, NAN, NAN};
    res->model_offset_h_ms2 = res->model_offset_v_ms2 = NAN;
    res->model_vertical = 0;
    for (int q = 0; q < 4; q++) {
        int c = r->idx[tracked[q]];
        res->noise_rms[q] = c >= 0 ? r->ch[c].pre_rms : NAN;
        res->noise_peak[q] = c >= 0 ? r->ch[c].pre_peak : NAN;
    }
    const struct sl_reduce_opts *o = &r->o;
    /* a channel with a fault of its own (saturated, clipped, not finite,
     * flat, a spike, a noisy pre-event window), which the checks between sensors
     * leave alone: its own flag says it */
    int faulty[SL_MAX_CHANNELS] = {0};
    for (size_t c = 0; c < r->nchan; c++) {
        const struct chan_track *k = &r->ch[c];
        faulty[c] = k->saturated || k->clipped || k->bad;
        if (k->saturated)
            sl_reduction_flag(res, "saturated", k->name);
        if (k->clipped)
            sl_reduction_flag(res, k->role == SL_ROLE_LVDT ? "lvdt_stroke" : "clipped",
                              k->role == SL_ROLE_LVDT ? NULL : k->name);
        if (k->bad)
            sl_reduction_flag(res, "nonfinite", k->name);
        if (!(k->hi > k->lo)) {
            /* a still LVDT is a block that did not slide, a still vertical
             * at a target k of 0 the motion asked for: observations */
            if (k->role != SL_ROLE_LVDT && !(k->role == SL_ROLE_TABLE_V && t->target_k == 0)) {
                sl_reduction_flag(res, "flat", k->name);
                faulty[c] = 1;
            }
            continue;
        }
        /* a spike leaves its neighbours by a fraction of the range and by
         * far more than the noise: a channel that carries only noise (the
         * vertical at k = 0) has no spikes */
        double range = k->fs > 0 ? 2.0 * k->fs : k->hi - k->lo;
        if (k->spike > o->spike_fraction * range && k->spike > SPIKE_NOISE * k->pre_jitter) {
            sl_reduction_flag(res, "spike", k->name);
            faulty[c] = 1;
        }
        double lim = k->role == SL_ROLE_LVDT ? o->pre_noise_lvdt_m : o->pre_noise_g * SL_G;
        /* (a command leads the table: its motion begins before the table's) */
        if (k->role != SL_ROLE_OTHER && k->role != SL_ROLE_COMMAND_H &&
            k->role != SL_ROLE_COMMAND_V && k->pre_rms > lim) {
            sl_reduction_flag(res, "noisy_pre", k->name);
            faulty[c] = 1;
        }
    }
    int th = r->idx[SL_ROLE_TABLE_H] >= 0, tv = r->idx[SL_ROLE_TABLE_V] >= 0;
    int ab = r->idx[SL_ROLE_BLOCK_H] >= 0, x = r->idx[SL_ROLE_LVDT] >= 0;
    if (th) {
        res->hpga_ms2 = r->th_peak;
        res->hpga_time_s = r->th_at * r->dt;
        /* no shaking table gives this: a map in m/s2 read as g, most likely;
         * a saturated peak is judged no further (saturated:CH says it) */
        int sat = r->ch[r->idx[SL_ROLE_TABLE_H]].saturated > 0;
        if (!sat && res->hpga_ms2 > SL_HPGA_PLAUSIBLE_G * SL_G)
            sl_reduction_flag(res, "hpga_implausible", NULL);
        if (isfinite(t->target_hpga_g) && t->target_hpga_g > 0) {
            res->hpga_deviation = res->hpga_ms2 / (t->target_hpga_g * SL_G) - 1.0;
            if (!sat && fabs(res->hpga_deviation) > o->hpga_tolerance)
                sl_reduction_flag(res, "hpga_off_target", NULL);
        }
    } else {
        sl_reduction_flag(res, "no_table_h", NULL);
    }
    if (tv) {
        res->vpga_ms2 = r->tv_peak;
        res->vpga_time_s = r->tv_at * r->dt;
        if (th && res->hpga_ms2 > 0) {
            /* k by least squares over the run, tv = k th: the vertical's
             * noise averages out, and the horizontal's (whose variance the
             * pre-event window measures) is taken out of the denominator;
             * the sign says in phase or not. VPGA / HPGA stands beside. */
            double s_h = r->ch[r->idx[SL_ROLE_TABLE_H]].pre_rms;
            double den = r->shh - (double)r->nhv * s_h * s_h;
            res->k_peaks = res->vpga_ms2 / res->hpga_ms2;
            res->k = den > 0.5 * r->shh ? r->shv / den : res->k_peaks;
            if (isfinite(t->target_k)) {
                res->k_deviation = res->k - t->target_k;
                if (fabs(res->k_deviation) > o->k_tolerance &&
                    !r->ch[r->idx[SL_ROLE_TABLE_H]].saturated &&
                    !r->ch[r->idx[SL_ROLE_TABLE_V]].saturated)
                    sl_reduction_flag(res, "k_off_target", NULL);
            }
        }
    } else {
        sl_reduction_flag(res, "no_table_v", NULL);
    }
    if (ab)
        res->peak_block_acc_ms2 = r->ab_peak;
    else
        sl_reduction_flag(res, "no_block_h", NULL);
    /* a peak within a few times its channel's pre-event noise is noise; the
     * vertical at a target k of 0 is meant to be */
    const double peaks[3] = {r->th_peak, r->tv_peak, r->ab_peak};
    for (int q = 0; q < 3; q++) {
        int c = r->idx[tracked[q]];
        if (c < 0 || !(r->ch[c].hi > r->ch[c].lo) || (q == 1 && t->target_k == 0))
            continue;
        if (peaks[q] < PEAK_OVER_NOISE * r->ch[c].pre_peak)
            sl_reduction_flag(res, "below_noise", r->ch[c].name);
    }
    if (controller(r, res, err) < 0)
        return -1;
    if (!x) {
        sl_reduction_flag(res, "no_lvdt", NULL);
        refuse_saturated(r, res);
        return 0;
    }
    res->peak_disp_m = r->x_peak;
    res->peak_disp_time_s = r->x_at * r->dt;
    /* the residual: the mean of the last 0.5 s, oldest first */
    size_t nt = n < r->ntail ? n : r->ntail;
    double s = 0;
    for (size_t i = n - nt; i < n; i++)
        s += r->tail[i & r->tail_mask];
    res->residual_disp_m = nt ? s / nt : 0.0;
    res->slide_time_s = r->nslide * r->dt;
    if (ab)
        res->acc_at_peak_ms2 = r->acc_at_peak;
    /* a block that did not slide moves with the floor: its acceleration at
     * the peak is the floor's peak, HPGA, as the model's (solver.h) */
    if (r->nslide == 0 && th)
        res->acc_at_peak_ms2 = res->hpga_ms2;
    if (r->nmu >= MU_D_MIN_SAMPLES) {
        res->mu_d = median(r->mu, r->nmu);
        for (size_t i = 0; i < r->nmu; i++)
            r->mu[i] = fabs(r->mu[i] - res->mu_d);
        res->mu_d_scatter = 1.4826 * median(r->mu, r->nmu);
        res->mu_d_samples = r->nmu;
    } else if (r->nslide >= 2 * MU_D_MIN_SAMPLES) {
        /* it slid long enough, yet the block's accelerometer gave no
         * steady reading: a problem. A slide too short for mu_d (the
         * demo's at 0.3 g) is an observation: mu_d is left empty */
        sl_reduction_flag(res, "mu_d_unidentified", NULL);
    }
    /* the LVDT against the accelerometers: each slide's travel both ways,
     * where none of the three has a fault of its own */
    if (ab && th && x && !faulty[r->idx[SL_ROLE_TABLE_H]] && !faulty[r->idx[SL_ROLE_BLOCK_H]] &&
        !faulty[r->idx[SL_ROLE_LVDT]] && r->path_lvdt > LVDT_ACCEL_MIN_M &&
        fabs(r->path_acc / r->path_lvdt - 1.0) > LVDT_ACCEL_TOLERANCE)
        sl_reduction_flag(res, "lvdt_accel_disagree", NULL);
    /* permanent markers against the LVDT's residual */
    if (isfinite(t->marker_left_m) || isfinite(t->marker_right_m)) {
        double ml = t->marker_left_m, mr = t->marker_right_m;
        double m = isfinite(ml) && isfinite(mr) ? 0.5 * (fabs(ml) + fabs(mr))
                                                : fabs(isfinite(ml) ? ml : mr);
        double rd = fabs(res->residual_disp_m);
        if (fabs(rd - m) > o->marker_tolerance * fmax(m, rd))
            sl_reduction_flag(res, "markers_disagree", NULL);
    }
    refuse_saturated(r, res);
    return 0;
}

int sl_reduce(const struct sl_reduce_input *in, const struct sl_reduce_opts *o,
              struct sl_reduction *r, struct sl_err *err)
{
    struct sl_reducer *rd = sl_reducer_new(in->rate_hz, in->ch, in->nchan, o, err);
    if (!rd) {
        memset(r, 0, sizeof *r);
        return -1;
    }
    const double *x[SL_MAX_CHANNELS];
    for (size_t c = 0; c < in->nchan; c++)
        x[c] = in->ch[c].x;
    int rc = sl_reducer_feed(rd, x, in->n, err) == 0 ? sl_reducer_finish(rd, &in->t, r, err) : -1;
    sl_reducer_free(rd);
    return rc;
}
