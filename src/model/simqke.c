/* simqke.c — SIMQKE motion generation (see simqke.h; appendix B). */
#include "simqke.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "prng.h"
#include "spectrum.h"
#include "units.h"

#define BETAS 0.005 /* geometric frequency spacing */
#define BLK 8       /* samples synthesised per rotation */
#define BETAL 0.2

struct sl_simqke_plan {
    struct sl_simqke_opts o;
    size_t n;      /* samples, NACCG */
    size_t stride; /* padded row length of the synthesis buffers */
    int nkk;       /* control periods */
    double *tq;    /* periods, ascending */
    double *wb;    /* circular frequencies, ascending (wb[j] = 2 pi / tq[nkk-1-j]) */
    double *sa;    /* target pseudo-acceleration at tq, m/s² */
    double *gwk0;  /* initial PSD at wb (SVGW) */
    size_t nf;     /* sinusoids */
    double *fq;    /* their frequencies */
    double *amp1;  /* first-cycle amplitude (linear PSD interpolation, DUMMY) */
    double *cbas;  /* sqrt(2 dw): amplitude per unit PSD in later cycles */
    int *band;     /* control index of each sinusoid in later cycles (DUMMX) */
    double *env;   /* intensity envelope at each sample */
};

struct sl_simqke_work {
    double *basis; /* nkk x n band signals */
    double *acc;   /* n */
    double *gwk;   /* nkk */
    double *psa;   /* nkk */
    double *phase; /* nf */
};

static const char *const envelope_names[] = {"stationary", "trapezoid", "exponential", "compound"};

const char *sl_simqke_envelope_name(int envelope)
{
    return envelope >= SL_ENV_STATIONARY && envelope <= SL_ENV_COMPOUND
               ? envelope_names[envelope - 1]
               : NULL;
}

int sl_simqke_envelope_of(const char *name)
{
    for (int e = SL_ENV_STATIONARY; e <= SL_ENV_COMPOUND; e++)
        if (!strcmp(name, envelope_names[e - 1]))
            return e;
    return 0;
}

void sl_simqke_defaults(struct sl_simqke_opts *o)
{
    *o = (struct sl_simqke_opts){
        .duration_s = 10.0,
        .dt_s = 0.01,
        .envelope = SL_ENV_STATIONARY,
        .trise_s = 2.0,
        .tlvl_s = 8.0,
        .a0 = 1.0,
        .alfa0 = 0.5,
        .beta0 = 1.0,
        .ipow = 2,
        .ts_s = 0.04,
        .tl_s = 2.5,
        .nkk = 60,
        .ncycle = 6,
        .damping = 0.05,
        .p = 0.368,
        .agmx_ms2 = SL_G,
        .psd_floor = 5e-6,
        .peak_adjust_each_cycle = 1,
    };
}

int sl_simqke_check(const struct sl_simqke_opts *o, struct sl_err *err)
{
    if (!(o->duration_s > 0) || !(o->dt_s > 0) || o->dt_s > o->duration_s / 10)
        return sl_err_set(err, "need duration > 0 and 0 < dt <= duration/10 (got %g, %g)",
                          o->duration_s, o->dt_s);
    if (o->duration_s / o->dt_s > 1e7)
        return sl_err_set(err, "too many samples (duration/dt = %g)", o->duration_s / o->dt_s);
    if (o->envelope < 1 || o->envelope > 4)
        return sl_err_set(err, "envelope must be 1-4 (got %d)", o->envelope);
    if (o->envelope == SL_ENV_TRAPEZOID &&
        (o->trise_s < 0 || o->tlvl_s < 0 || o->trise_s + o->tlvl_s >= o->duration_s))
        return sl_err_set(err, "trapezoid envelope needs trise + tlvl < duration");
    if (o->envelope == SL_ENV_COMPOUND && !(o->trise_s > 0))
        return sl_err_set(err, "compound envelope needs trise > 0");
    if (!(o->ts_s > 0) || !(o->tl_s > o->ts_s))
        return sl_err_set(err, "need 0 < ts < tl (got %g, %g)", o->ts_s, o->tl_s);
    if (o->nkk < 2 || o->nkk > 1000)
        return sl_err_set(err, "control periods must be 2-1000 (got %d)", o->nkk);
    if (o->ncycle < 1 || o->ncycle > 100)
        return sl_err_set(err, "cycles must be 1-100 (got %d)", o->ncycle);
    if (!(o->damping > 0 && o->damping < 1))
        return sl_err_set(err, "damping must be in (0, 1) (got %g)", o->damping);
    if (!(o->p > 0 && o->p < 1))
        return sl_err_set(err, "peak-factor probability must be in (0, 1) (got %g)", o->p);
    if (!(o->agmx_ms2 > 0) || !(o->psd_floor > 0))
        return sl_err_set(err, "agmx and psd floor must be > 0");
    return 0;
}

/* SVGW: initial PSD at wb[] from the target, with Vanmarcke's peak factor. */
static void svgw(struct sl_simqke_plan *p)
{
    int nkk = p->nkk;
    double s = (p->o.duration_s + p->o.tlvl_s) / 2.0, b = p->o.damping, gsum = 0.0;
    for (int i = 0; i < nkk; i++) {
        double w = p->wb[i];
        double sa = p->sa[nkk - 1 - i]; /* the target at this frequency's period */
        double pw = 2.0 * b * w * s;
        double trans = pw > 50.0 ? 1.0 : 1.0 - exp(-pw);
        double bs = b / trans; /* the line the OCR lost */
        double qys = sqrt(4.0 * bs / SL_PI);
        double xsp = -w * s / (2.0 * SL_PI * log(p->o.p));
        double rstar = sqrt(2.0 * log(2.0 * xsp));
        double et = -rstar * qys * sqrt(SL_PI / 2.0);
        double arg = 2.0 * xsp * (1.0 - exp(et));
        double rsp = sqrt(2.0 * log(arg));
        double gw = (4.0 * bs / (w * SL_PI)) * (pow(sa / rsp, 2) - gsum);
        if (!(gw > p->o.psd_floor))
            gw = p->o.psd_floor;
        p->gwk0[i] = gw;
        gsum += i == 0 ? 0.5 * w * gw : gw * (w - p->wb[i - 1]);
    }
}

/* DUMMY: linear interpolation of G between control frequencies. */
static double psd_linear(const struct sl_simqke_plan *p, const double *g, double w)
{
    const double *wb = p->wb;
    int n = p->nkk;
    if (w <= wb[0])
        return g[0];
    if (w >= wb[n - 1])
        return g[n - 1];
    int j = 1;
    while (wb[j] < w)
        j++;
    return g[j - 1] + (g[j] - g[j - 1]) / (wb[j] - wb[j - 1]) * (w - wb[j - 1]);
}

/* DUMMX: the control value nearest in frequency (switching at midpoints). */
static int psd_band(const struct sl_simqke_plan *p, double w)
{
    const double *wb = p->wb;
    int n = p->nkk;
    if (w <= wb[0])
        return 0;
    if (w >= wb[n - 1])
        return n - 1;
    int j = 1;
    while (wb[j] < w)
        j++;
    if (w == wb[j])
        return j;
    return w <= 0.5 * (wb[j] + wb[j - 1]) ? j - 1 : j;
}

static double envelope_at(const struct sl_simqke_opts *o, double t)
{
    switch (o->envelope) {
    case SL_ENV_STATIONARY:
        return t <= 2.0 ? 0.5 * t : 1.0;
    case SL_ENV_TRAPEZOID:
        if (t <= o->trise_s)
            return t / o->trise_s;
        if (t - o->trise_s - o->tlvl_s > 0.0)
            return 1.0 - (t - o->trise_s - o->tlvl_s) / (o->duration_s - o->trise_s - o->tlvl_s);
        return 1.0;
    case SL_ENV_EXPONENTIAL:
        return o->a0 * (exp(-o->alfa0 * t) - exp(-o->beta0 * t));
    default: /* SL_ENV_COMPOUND */
        if (t < o->trise_s)
            return pow(t / o->trise_s, o->ipow);
        if (t <= o->tlvl_s)
            return 1.0;
        return exp(-o->alfa0 * (t - o->tlvl_s));
    }
}

void sl_simqke_plan_free(struct sl_simqke_plan *p)
{
    if (!p)
        return;
    free(p->tq);
    free(p->wb);
    free(p->sa);
    free(p->gwk0);
    free(p->fq);
    free(p->amp1);
    free(p->cbas);
    free(p->band);
    free(p->env);
    free(p);
}

struct sl_simqke_plan *sl_simqke_plan_new(const struct sl_simqke_opts *o, sl_target_fn target,
                                          const void *ctx, struct sl_err *err)
{
    if (sl_simqke_check(o, err) < 0)
        return NULL;
    struct sl_simqke_plan *p = calloc(1, sizeof *p);
    if (!p) {
        sl_err_set(err, "out of memory");
        return NULL;
    }
    p->o = *o;
    p->n = (size_t)(o->duration_s / o->dt_s + 1.000001);
    p->stride = 1 + (p->n - 1 + BLK - 1) / BLK * BLK;
    int nkk = p->nkk = o->nkk;
    p->tq = malloc(nkk * sizeof(double));
    p->wb = malloc(nkk * sizeof(double));
    p->sa = malloc(nkk * sizeof(double));
    p->gwk0 = malloc(nkk * sizeof(double));
    p->env = malloc(p->n * sizeof(double));
    if (!p->tq || !p->wb || !p->sa || !p->gwk0 || !p->env)
        goto oom;
    /* PLTX2: log-spaced control periods */
    double space = log10(o->tl_s / o->ts_s) / (nkk - 1);
    for (int i = 0; i < nkk; i++)
        p->tq[i] = o->ts_s * pow(10.0, space * i);
    p->tq[nkk - 1] = o->tl_s;
    for (int i = 0; i < nkk; i++) {
        p->wb[nkk - 1 - i] = 2.0 * SL_PI / p->tq[i];
        p->sa[i] = target(p->tq[i], ctx);
        if (!(p->sa[i] > 0.0) || !isfinite(p->sa[i])) {
            sl_err_set(err, "target spectrum must be > 0 (got %g at T = %g s)", p->sa[i], p->tq[i]);
            sl_simqke_plan_free(p);
            return NULL;
        }
    }
    svgw(p);
    /* frequencies of the sinusoids: WBEGIN .. WEND at 0.5 % spacing */
    double wl = 2.0 * SL_PI / o->ts_s, ws = 2.0 * SL_PI / o->tl_s;
    double wend = (5.0 * BETAL >= 1.0) ? wl * (1.0 + 5.0 * BETAL) : 2.0 * wl;
    double wbegin = (BETAL < 0.05) ? ws * (1.0 - 10.0 * BETAL) : 0.5 * ws;
    size_t cap = (size_t)(log(wend / wbegin) / log(1.0 + BETAS)) + 4;
    p->fq = malloc(cap * sizeof(double));
    p->amp1 = malloc(cap * sizeof(double));
    p->cbas = malloc(cap * sizeof(double));
    p->band = malloc(cap * sizeof(int));
    if (!p->fq || !p->amp1 || !p->cbas || !p->band)
        goto oom;
    double w = wbegin;
    size_t nf = 0;
    do {
        double dw = BETAS * w;
        w += dw;
        p->fq[nf] = w;
        p->amp1[nf] = sqrt(fabs(psd_linear(p, p->gwk0, w)) * dw * 2.0);
        p->cbas[nf] = sqrt(dw * 2.0);
        p->band[nf] = psd_band(p, w);
        nf++;
    } while (w < wend && nf < cap);
    p->nf = nf;
    for (size_t k = 0; k < p->n; k++)
        p->env[k] = k == 0 ? 0.0 : envelope_at(o, k * o->dt_s);
    return p;
oom:
    sl_err_set(err, "out of memory");
    sl_simqke_plan_free(p);
    return NULL;
}

size_t sl_simqke_nsamples(const struct sl_simqke_plan *p)
{
    return p->n;
}

struct sl_simqke_work *sl_simqke_work_new(const struct sl_simqke_plan *p)
{
    struct sl_simqke_work *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->basis = malloc((size_t)p->nkk * p->stride * sizeof(double));
    w->acc = malloc(p->stride * sizeof(double));
    w->gwk = malloc(p->nkk * sizeof(double));
    w->psa = malloc(p->nkk * sizeof(double));
    w->phase = malloc(p->nf * sizeof(double));
    if (!w->basis || !w->acc || !w->gwk || !w->psa || !w->phase) {
        sl_simqke_work_free(w);
        return NULL;
    }
    return w;
}

void sl_simqke_work_free(struct sl_simqke_work *w)
{
    if (!w)
        return;
    free(w->basis);
    free(w->acc);
    free(w->gwk);
    free(w->psa);
    free(w->phase);
    free(w);
}

/* Sum of sinusoids for samples 1..n-1 (sample 0 is zero, as in SIMQKE):
 * acc1 gets the first-cycle motion, basis row j the unit-PSD signal of band
 * j. Each sinusoid is advanced BLK samples at a time by exact rotation, and
 * the BLK samples inside a block come from independent products, so the
 * inner loops vectorise. */
static void synthesise(const struct sl_simqke_plan *p, struct sl_simqke_work *w)
{
    size_t stride = p->stride, nblk = (stride - 1) / BLK;
    memset(w->acc, 0, stride * sizeof(double));
    memset(w->basis, 0, (size_t)p->nkk * stride * sizeof(double));
    for (size_t f = 0; f < p->nf; f++) {
        double alfa = p->fq[f] * p->o.dt_s;
        double cm[BLK], sm[BLK];
        for (int m = 0; m < BLK; m++) {
            cm[m] = cos(alfa * m);
            sm[m] = sin(alfa * m);
        }
        double cb = cos(alfa * BLK), sb = sin(alfa * BLK);
        /* phase at sample 1 */
        double s0 = sin(w->phase[f] + alfa), c0 = cos(w->phase[f] + alfa);
        double a1 = p->amp1[f], cbas = p->cbas[f];
        double *restrict out = w->acc + 1;
        double *restrict row = w->basis + (size_t)p->band[f] * stride + 1;
        for (size_t blk = 0; blk < nblk; blk++) {
            double *restrict o = out + blk * BLK, *restrict r = row + blk * BLK;
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 1 /* a loop for the vectoriser, not eight statements */
#endif
            for (int m = 0; m < BLK; m++) {
                double t = s0 * cm[m] + c0 * sm[m];
                o[m] += a1 * t;
                r[m] += cbas * t;
            }
            /* every 1000 samples SIMQKE re-evaluates the phase exactly; so do we */
            if (blk % 128 == 127) {
                double ph = w->phase[f] + alfa * (double)(1 + (blk + 1) * BLK);
                s0 = sin(ph);
                c0 = cos(ph);
            } else {
                double sn = s0 * cb + c0 * sb;
                c0 = c0 * cb - s0 * sb;
                s0 = sn;
            }
        }
    }
}

void sl_simqke_baseline(double *acc, size_t n, double dt)
{
    double t1 = -dt * 0.5, vel = 0.0, b1 = 0.0, b2 = 0.0, b3 = 0.0;
    for (size_t k = 0; k < n; k++) {
        vel += acc[k] * dt;
        t1 += dt;
        b1 += vel * t1;
        b2 += vel * t1 * t1;
        b3 += vel * t1 * t1 * t1;
    }
    b1 = b1 * dt / (t1 * t1 * t1);
    b2 = b2 * dt / (t1 * t1 * t1 * t1); /* T1^4: the listing's T1^3 is an OCR fault */
    b3 = b3 * dt / (t1 * t1 * t1 * t1 * t1);
    double c1 = 300.0 * b1 - 900.0 * b2 + 630.0 * b3;
    double c2 = (-1800.0 * b1 + 5760.0 * b2 - 4200.0 * b3) / t1;
    double c3 = (1890.0 * b1 - 6300.0 * b2 + 4725.0 * b3) / (t1 * t1);
    for (size_t k = 0; k < n; k++) {
        double t = k * dt;
        acc[k] -= c1 + c2 * t + c3 * t * t;
    }
}

static void shape(const struct sl_simqke_plan *p, double *acc)
{
    for (size_t k = 0; k < p->n; k++)
        acc[k] *= p->env[k];
    sl_simqke_baseline(acc, p->n, p->o.dt_s);
}

static void peak_adjust(const struct sl_simqke_plan *p, double *acc)
{
    size_t n = p->n, imax = 0;
    double gamx = fabs(acc[0]);
    for (size_t k = 1; k < n; k++)
        if (fabs(acc[k]) > gamx) {
            gamx = fabs(acc[k]);
            imax = k;
        }
    double agmx = p->o.agmx_ms2, ttt = gamx / agmx;
    if (ttt > 1.0) {
        /* only peaks above AGMX are brought down, the rest is left alone */
        for (size_t k = 0; k < n; k++)
            if (fabs(acc[k]) - agmx > 0.0)
                acc[k] /= ttt;
    } else if (ttt > 0.0) {
        acc[imax] /= ttt; /* one peak raised to AGMX */
    }
}

int sl_simqke_motion(const struct sl_simqke_plan *p, struct sl_simqke_work *w, uint64_t seed,
                     uint64_t index, double *out, struct sl_err *err)
{
    struct sl_prng r;
    sl_prng_seed(&r, seed, index);
    for (size_t f = 0; f < p->nf; f++)
        w->phase[f] = 2.0 * SL_PI * sl_prng_uniform(&r);
    synthesise(p, w);
    memcpy(w->gwk, p->gwk0, p->nkk * sizeof(double));
    size_t n = p->n;
    int nkk = p->nkk;
    for (int cycle = 1; cycle <= p->o.ncycle; cycle++) {
        if (cycle > 1) {
            /* DUMMX amplitudes: recombine the band signals */
            memset(w->acc, 0, n * sizeof(double));
            for (int j = 0; j < nkk; j++) {
                double a = sqrt(w->gwk[j]);
                const double *row = w->basis + (size_t)j * p->stride;
                for (size_t k = 0; k < n; k++)
                    w->acc[k] += a * row[k];
            }
        }
        shape(p, w->acc);
        if (p->o.peak_adjust_each_cycle || cycle == p->o.ncycle)
            peak_adjust(p, w->acc);
        if (cycle == p->o.ncycle)
            break;
        if (sl_response_spectrum(w->acc, n, p->o.dt_s, p->tq, nkk, p->o.damping, 2.0, w->psa, NULL,
                                 err) < 0)
            return -1;
        for (int i = 0; i < nkk; i++) {
            double amult = p->sa[i] / w->psa[i];
            if (!isfinite(amult))
                return sl_err_set(err, "spectrum matching diverged at T = %g s", p->tq[i]);
            w->gwk[nkk - 1 - i] *= amult * amult;
        }
    }
    double peak = 0.0;
    for (size_t k = 0; k < n; k++)
        peak = fabs(w->acc[k]) > peak ? fabs(w->acc[k]) : peak;
    if (!(peak > 0.0))
        return sl_err_set(err, "motion %llu has no amplitude", (unsigned long long)index);
    for (size_t k = 0; k < n; k++)
        out[k] = w->acc[k] / peak * SL_G; /* each motion divided by its own peak: 1 g */
    return 0;
}

struct gen_job {
    const struct sl_simqke_plan *p;
    uint64_t seed, first;
    size_t count;
    double *out;
    atomic_size_t next;
    atomic_int failed;
    struct sl_err err;
};

static void *gen_worker(void *arg)
{
    struct gen_job *j = arg;
    struct sl_simqke_work *w = sl_simqke_work_new(j->p);
    struct sl_err e;
    if (!w) {
        sl_err_set(&e, "out of memory");
        if (atomic_exchange(&j->failed, 1) == 0)
            j->err = e;
        return NULL;
    }
    for (;;) {
        size_t i = atomic_fetch_add(&j->next, 1);
        if (i >= j->count || atomic_load(&j->failed))
            break;
        if (sl_simqke_motion(j->p, w, j->seed, j->first + i, j->out + i * j->p->n, &e) < 0) {
            if (atomic_exchange(&j->failed, 1) == 0)
                j->err = e;
            break;
        }
    }
    sl_simqke_work_free(w);
    return NULL;
}

int sl_simqke_generate(const struct sl_simqke_plan *p, uint64_t seed, uint64_t first, size_t count,
                       int threads, double *out, struct sl_err *err)
{
    struct gen_job j = {.p = p, .seed = seed, .first = first, .count = count, .out = out};
    atomic_init(&j.next, 0);
    atomic_init(&j.failed, 0);
    if (threads < 1)
        threads = 1;
    if ((size_t)threads > count)
        threads = count ? (int)count : 1;
    pthread_t tid[64];
    int started = 0;
    for (int t = 1; t < threads && t < 64; t++) {
        if (pthread_create(&tid[started], NULL, gen_worker, &j) != 0)
            break;
        started++;
    }
    gen_worker(&j);
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    if (atomic_load(&j.failed)) {
        if (err)
            *err = j.err;
        return -1;
    }
    return 0;
}
