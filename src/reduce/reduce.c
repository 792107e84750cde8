/* reduce.c — per-run reduction (see reduce.h). */
#include "reduce.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
                     "\"hpga_tolerance\":%.17g,\"marker_tolerance\":%.17g,"
                     "\"slide_speed_ms\":%.17g}",
                     SL_REDUCE_VERSION, o->pre_event_s, o->onset_g, lp, o->spike_fraction,
                     o->clip_fraction, o->pre_noise_g, o->pre_noise_lvdt_m, o->hpga_tolerance,
                     o->marker_tolerance, o->slide_speed_ms);
    return n > 0 && (size_t)n < len ? 0 : -1;
}

static void flag(struct sl_reduction *r, const char *what, const char *chan)
{
    size_t at = strlen(r->flags);
    char tok[96];
    snprintf(tok, sizeof tok, "%s%s%s", what, chan ? ":" : "", chan ? chan : "");
    if (strstr(r->flags, tok)) /* once each */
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

/* where |x| is largest (the first such sample) */
static size_t peak_index(const double *x, size_t n)
{
    size_t im = 0;
    for (size_t i = 1; i < n; i++)
        if (fabs(x[i]) > fabs(x[im]))
            im = i;
    return im;
}

/* flags that look at a channel as recorded */
static void check_channel(const struct sl_reduce_channel *c, size_t n, size_t npre,
                          const struct sl_reduce_opts *o, struct sl_reduction *r)
{
    double lo = INFINITY, hi = -INFINITY;
    size_t run = 0, bad = 0;
    double fs = c->full_scale_si;
    for (size_t i = 0; i < n; i++) {
        double v = c->x[i];
        if (!isfinite(v)) {
            bad++;
            run = 0;
            continue;
        }
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
        if (fs > 0 && fabs(v) >= (1.0 - o->clip_fraction) * fs) {
            if (++run == 3)
                flag(r, c->role == SL_ROLE_LVDT ? "lvdt_stroke" : "clipped",
                     c->role == SL_ROLE_LVDT ? NULL : c->name);
        } else {
            run = 0;
        }
    }
    if (bad)
        flag(r, "nonfinite", c->name);
    if (!(hi > lo)) {
        flag(r, "flat", c->name);
        return;
    }
    /* a spike: one sample that leaves both neighbours, the same way, by more
     * than a fraction of the range (a step, such as the block's acceleration
     * reversing under Coulomb friction, is not one) */
    double range = fs > 0 ? 2.0 * fs : hi - lo, lim_j = o->spike_fraction * range;
    for (size_t i = 1; i + 1 < n; i++) {
        double a = c->x[i - 1], v = c->x[i], b = c->x[i + 1];
        if (!isfinite(a) || !isfinite(v) || !isfinite(b))
            continue;
        if (fabs(v - a) > lim_j && fabs(v - b) > lim_j && (v - a) * (v - b) > 0) {
            flag(r, "spike", c->name);
            break;
        }
    }
    double pre_mu = mean_of(c->x, 0, npre), pre_rms = rms_about(c->x, 0, npre, pre_mu);
    double lim = c->role == SL_ROLE_LVDT ? o->pre_noise_lvdt_m : o->pre_noise_g * SL_G;
    if (c->role != SL_ROLE_OTHER && pre_rms > lim)
        flag(r, "noisy_pre", c->name);
}

int sl_reduce(const struct sl_reduce_input *in, const struct sl_reduce_opts *o,
              struct sl_reduction *r, struct sl_err *err)
{
    memset(r, 0, sizeof *r);
    r->hpga_ms2 = r->hpga_time_s = r->vpga_ms2 = r->vpga_time_s = r->k = NAN;
    r->hpga_deviation = r->k_deviation = NAN;
    r->peak_disp_m = r->peak_disp_time_s = r->acc_at_peak_ms2 = r->peak_block_acc_ms2 = NAN;
    r->residual_disp_m = r->slide_time_s = r->mu_d = r->mu_d_scatter = NAN;
    if (!(in->rate_hz > 0))
        return sl_err_set(err, "reduce: the rate must be > 0");
    size_t n = in->n;
    if (n < 3)
        return sl_err_set(err, "reduce: a run needs at least 3 frames (got %zu)", n);
    double dt = 1.0 / in->rate_hz;
    int idx[SL_ROLE_COUNT];
    for (int k = 0; k < SL_ROLE_COUNT; k++)
        idx[k] = -1;
    for (size_t c = 0; c < in->nchan; c++)
        if (idx[in->ch[c].role] < 0)
            idx[in->ch[c].role] = (int)c;
    /* the pre-event window: the first second, cut where the table moves */
    size_t npre = (size_t)llround(o->pre_event_s * in->rate_hz);
    if (npre > n / 2)
        npre = n / 2;
    if (idx[SL_ROLE_TABLE_H] >= 0) {
        const double *x = in->ch[idx[SL_ROLE_TABLE_H]].x;
        size_t nb = npre < 10 ? npre : 10;
        double base = mean_of(x, 0, nb);
        for (size_t i = nb; i < npre; i++)
            if (isfinite(x[i]) && fabs(x[i] - base) > o->onset_g * SL_G) {
                npre = i;
                break;
            }
    }
    if (npre < 2)
        npre = 2;
    r->pre_event_used_s = npre * dt;
    for (size_t c = 0; c < in->nchan; c++)
        check_channel(&in->ch[c], n, npre, o, r);

    /* in place: offsets (accelerometers) and zero (LVDT) from the pre-event
     * window, the optional low-pass; never a high-pass */
    double *w[SL_ROLE_COUNT] = {0};
    int rc = -1;
    for (int k = 0; k < SL_ROLE_COUNT; k++) {
        if (idx[k] < 0 || k == SL_ROLE_OTHER)
            continue;
        const struct sl_reduce_channel *c = &in->ch[idx[k]];
        w[k] = c->x;
        double mu = mean_of(c->x, 0, npre);
        for (size_t i = 0; i < n; i++)
            w[k][i] = isfinite(w[k][i]) ? w[k][i] - mu : 0.0;
        if (o->lowpass_hz > 0 && sl_role_is_accel((enum sl_role)k) &&
            sl_lowpass_zero_phase(w[k], n, in->rate_hz, o->lowpass_hz, o->lowpass_order, err) < 0)
            goto out;
    }
    /* HPGA, VPGA, k */
    double *th = w[SL_ROLE_TABLE_H], *tv = w[SL_ROLE_TABLE_V];
    if (th) {
        size_t im = peak_index(th, n);
        r->hpga_ms2 = fabs(th[im]);
        r->hpga_time_s = im * dt;
        if (isfinite(in->target_hpga_g) && in->target_hpga_g > 0) {
            r->hpga_deviation = r->hpga_ms2 / (in->target_hpga_g * SL_G) - 1.0;
            if (fabs(r->hpga_deviation) > o->hpga_tolerance)
                flag(r, "hpga_off_target", NULL);
        }
    } else {
        flag(r, "no_table_h", NULL);
    }
    if (tv) {
        size_t im = peak_index(tv, n);
        r->vpga_ms2 = fabs(tv[im]);
        r->vpga_time_s = im * dt;
        if (th && r->hpga_ms2 > 0) {
            r->k = r->vpga_ms2 / r->hpga_ms2;
            if (isfinite(in->target_k))
                r->k_deviation = r->k - in->target_k;
        }
    } else {
        flag(r, "no_table_v", NULL);
    }
    /* the LVDT: peak, residual, sliding */
    double *x = w[SL_ROLE_LVDT], *ab = w[SL_ROLE_BLOCK_H];
    if (ab) {
        r->peak_block_acc_ms2 = fabs(ab[peak_index(ab, n)]);
    } else {
        flag(r, "no_block_h", NULL);
    }
    if (!x) {
        flag(r, "no_lvdt", NULL);
        rc = 0;
        goto out;
    }
    size_t ip = peak_index(x, n);
    r->peak_disp_m = fabs(x[ip]);
    r->peak_disp_time_s = ip * dt;
    size_t tail = (size_t)llround(0.5 * in->rate_hz);
    r->residual_disp_m = mean_of(x, n > tail ? n - tail : 0, n);
    /* velocity by central differences; the threshold clears the pre-event
     * noise and quantisation */
    double *v = malloc(n * sizeof *v), *mu = malloc(n * sizeof *mu);
    if (!v || !mu) {
        free(v);
        free(mu);
        sl_err_set(err, "out of memory");
        goto out;
    }
    v[0] = v[n - 1] = 0.0;
    for (size_t i = 1; i + 1 < n; i++)
        v[i] = (x[i + 1] - x[i - 1]) * (0.5 * in->rate_hz);
    double vn = rms_about(v, 1, npre, 0.0);
    double vthr = fmax(o->slide_speed_ms, 5.0 * vn);
    size_t nslide = 0, nmu = 0;
    for (size_t i = 1; i + 1 < n; i++) {
        if (fabs(v[i]) <= vthr)
            continue;
        nslide++;
        /* mu_d from samples well inside a slide: neighbours slide the same way */
        if (!ab || i < 2 || i + 2 >= n || !(v[i - 1] * v[i] > 0 && v[i + 1] * v[i] > 0) ||
            fabs(v[i - 1]) <= vthr || fabs(v[i + 1]) <= vthr)
            continue;
        double nf = SL_G + (tv ? tv[i] : 0.0);
        if (nf > 0)
            mu[nmu++] = fabs(ab[i]) / nf;
    }
    r->slide_time_s = nslide * dt;
    /* the block's acceleration at the peak, on the sliding side as the
     * model's: the peak is where the block stops, so take the last sliding
     * sample before it (within 0.1 s), else the sample itself */
    if (ab) {
        size_t back = (size_t)ceil(0.1 * in->rate_hz), j = ip > 0 ? ip - 1 : 0;
        while (j > 0 && ip - j < back && !(fabs(v[j]) > vthr))
            j--;
        r->acc_at_peak_ms2 = fabs(ab[fabs(v[j]) > vthr ? j : ip]);
    }
    if (nmu >= 10) {
        r->mu_d = median(mu, nmu);
        for (size_t i = 0; i < nmu; i++)
            mu[i] = fabs(mu[i] - r->mu_d);
        r->mu_d_scatter = 1.4826 * median(mu, nmu);
        r->mu_d_samples = nmu;
    } else {
        flag(r, "mu_d_unidentified", NULL);
    }
    free(v);
    free(mu);
    /* permanent markers against the LVDT's residual */
    if (isfinite(in->marker_left_m) || isfinite(in->marker_right_m)) {
        double ml = in->marker_left_m, mr = in->marker_right_m;
        double m = isfinite(ml) && isfinite(mr) ? 0.5 * (fabs(ml) + fabs(mr))
                                                : fabs(isfinite(ml) ? ml : mr);
        double res = fabs(r->residual_disp_m);
        if (fabs(res - m) > o->marker_tolerance * fmax(m, res))
            flag(r, "markers_disagree", NULL);
    }
    rc = 0;
out:
    return rc;
}
