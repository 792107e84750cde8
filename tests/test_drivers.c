/* test_drivers.c — every driver of the table as the acquisition sees it:
 * its version, a prefix of its own that finds it again, its operations
 * (open, read and close required; start and stop may be NULL and the loop
 * does without them), and each source read to its end: the simulated rig
 * on the bundled half-sine record (peak 0.5 g by construction, 1 s before
 * and 2 s after it), the bundled recorded run through replay (501 frames,
 * as sox counts them in test_reduce.sh), both again through the whole
 * acquisition loop into a channel file. comedi, when built, refuses a
 * device that is not one; under qemu comedi_vm.sh drives it for real. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "acq/acq.h"
#include "check.h"
#include "drivers/driver.h"
#include "formats/chanfile.h"
#include "formats/chanmap.h"
#include "model/err.h"
#include "formats/record.h"
#include "model/solver.h"
#include "model/units.h"
#include "oracles.h"

static char src[1024], dir[] = "/tmp/sl_drivers_XXXXXX";

static const char *fixture(const char *name)
{
    static char path[2][1200];
    static int at;
    char *p = path[at++ % 2];
    snprintf(p, sizeof path[0], "%s/fixtures/%s", src, name);
    return p;
}

/* a driver opened on options, read in blocks of 64 frames to its end: the
 * frames read, and the largest |value| of the table channel in g */
static long read_all(const struct sl_driver *d, const char *options, const struct sl_chanmap *m,
                     struct sl_stream_info *si, double *table_peak_g)
{
    struct sl_err e;
    memset(si, 0, sizeof *si);
    void *ctx = d->open(options, m->ch, m->n, 100.0, si, &e);
    CHECK(ctx != NULL);
    if (!ctx) {
        fprintf(stderr, "%s: %s\n", d->prefix, e.msg);
        return -1;
    }
    CHECK(si->nchan == m->n && si->rate_hz == 100.0);
    CHECK(!d->start || d->start(ctx, &e) == 0);
    size_t sz = si->kind == SL_RAW_INT32 ? sizeof(int32_t) : sizeof(double);
    void *buf = malloc(64 * si->nchan * sz);
    long total = 0, got;
    *table_peak_g = 0;
    while ((got = d->read(ctx, buf, 64, &e)) > 0) {
        for (long i = 0; i < got; i++) {
            double raw = si->kind == SL_RAW_INT32 ? ((int32_t *)buf)[i * si->nchan]
                                                  : ((double *)buf)[i * si->nchan];
            double v = fabs(sl_chan_value(&m->ch[0], sl_stream_phys(si, 0, raw)));
            *table_peak_g = v > *table_peak_g ? v : *table_peak_g;
        }
        total += got;
    }
    CHECK(got == 0);
    CHECK(d->read(ctx, buf, 64, &e) == 0); /* and stays at the end */
    CHECK(!d->stop || d->stop(ctx, &e) == 0);
    d->close(ctx);
    free(buf);
    return total;
}

/* the same source through the acquisition loop into a channel file */
static void acquire(const char *uri, const struct sl_chanmap *m, uint64_t want)
{
    char path[300];
    static int n;
    snprintf(path, sizeof path, "%s/run-%d.wav", dir, ++n);
    struct sl_acq_opts o = {
        .uri = uri, .map = m, .rate_hz = 100.0, .path = path, .run_ini = "[run]\n"};
    struct sl_acq_result res;
    struct sl_err e;
    CHECK(sl_acq_run(&o, &res, &e) == 0);
    CHECK(!res.failed && !res.stopped && res.frames == want);
    struct sl_chanfile_info info;
    struct sl_chanfile *f = sl_chanfile_open(path, &info, &e);
    CHECK(f != NULL);
    if (f) {
        CHECK(info.frames == want && info.channels == (int)m->n && info.rate_hz == 100.0);
        CHECK(info.run_ini && strstr(info.run_ini, "phys0 = "));
        sl_chanfile_close(f, NULL);
        sl_chanfile_info_free(&info);
    }
}

/* the sim opened at RATE on the map, read to its end: every frame's values
 * in the map's units (frames x channels, malloc'd), and the frame count */
static double *sim_values(const char *options, const struct sl_chanmap *m, double rate,
                          size_t *frames)
{
    struct sl_err e;
    struct sl_stream_info si;
    const struct sl_driver *d = sl_driver_find("sim:", NULL);
    void *ctx = d->open(options, m->ch, m->n, rate, &si, &e);
    *frames = 0;
    CHECK(ctx != NULL);
    if (!ctx) {
        fprintf(stderr, "sim: %s\n", e.msg);
        return NULL;
    }
    size_t sz = si.kind == SL_RAW_INT32 ? sizeof(int32_t) : sizeof(double);
    void *buf = malloc(si.frames * m->n * sz);
    double *v = malloc(si.frames * m->n * sizeof *v);
    long got;
    while (*frames < si.frames &&
           (got = d->read(ctx, (char *)buf + *frames * m->n * sz, si.frames - *frames, &e)) > 0)
        *frames += (size_t)got;
    for (size_t i = 0; i < *frames * m->n; i++) {
        double raw = si.kind == SL_RAW_INT32 ? ((int32_t *)buf)[i] : ((double *)buf)[i];
        v[i] = sl_chan_value(&m->ch[i % m->n], sl_stream_phys(&si, i % m->n, raw));
    }
    d->close(ctx);
    free(buf);
    return v;
}

/* The simulated rig against what it promises, each from an oracle of its
 * own: the table is the record resampled linearly (recomputed here from the
 * record), the LVDT the exact solver's sliding (the closed form of the
 * half-sine), the noise of the standard deviation asked, the LVDT clipped
 * at its stroke, counts clamped at the ADC's width. */
static void sim_rig(const struct sl_chanmap *rig)
{
    const char *mot = fixture("halfsine-0.5g-0.5s.at2");
    struct sl_record rec;
    struct sl_err e;
    CHECK(sl_record_read(mot, -1, "g", &rec, &e) == 0);
    if (rec.n != 201)
        return;
    double rpeak = 0;
    for (size_t i = 0; i < rec.n; i++)
        rpeak = fmax(rpeak, fabs(rec.acc_ms2[i]));
    char o[1400];
    size_t n;
    /* at 200 S/s: every other frame halfway between two of the record's samples */
    snprintf(o, sizeof o, "motion=%s,hpga=0.5,mu_d=0.2,pre=0,post=0", mot);
    double *v = sim_values(o, rig, 200.0, &n);
    CHECK(n == 401);
    double worst = 0;
    for (size_t i = 0; v && i < n; i++) {
        size_t j = i / 2;
        double a = i % 2 ? 0.5 * (rec.acc_ms2[j] + rec.acc_ms2[j + 1]) : rec.acc_ms2[j];
        worst = fmax(worst, fabs(v[i * rig->n] - 0.5 * a / rpeak));
    }
    CHECK(worst <= 1e-12); /* in g: the rounding of a scaled interpolation */
    /* the LVDT (k = 0, mu 0.2): the solver on the record itself to 1e-9 (both
     * solve the same piecewise-linear motion exactly; floating point), and
     * the closed form of the half-sine to 1e-3 (the record is that pulse
     * sampled at 0.01 s and printed to 7 digits: (pi dt / t0)^2 / 8 = 4e-4) */
    double lpeak = 0;
    for (size_t i = 0; v && i < n; i++)
        lpeak = fmax(lpeak, fabs(v[i * rig->n + 3]));
    free(v);
    struct sl_slide_params sp = {.mu_s = 0.2, .mu_d = 0.2, .k = 0, .g = SL_G};
    struct sl_slide_result res;
    CHECK(sl_slide(rec.acc_ms2, rec.n, rec.dt_s, 0.5 * SL_G / rpeak, &sp, &res, NULL, &e) == 0);
    CHECK_REL(lpeak * SL_M_PER_IN, res.peak_disp_m, 1e-9);
    CHECK_REL(lpeak * SL_M_PER_IN, half_sine_peak(0.5 * SL_G, 0.5, 0.2), 1e-3);
    /* the stroke: an LVDT of 1 in full scale reads at most 1 in */
    struct sl_chanmap short_lvdt = *rig;
    short_lvdt.ch[3].full_scale = 1.0;
    CHECK(lpeak > 1.0);
    v = sim_values(o, &short_lvdt, 100.0, &n);
    double cpeak = 0;
    for (size_t i = 0; v && i < n; i++)
        cpeak = fmax(cpeak, fabs(v[i * rig->n + 3]));
    CHECK(cpeak == 1.0);
    free(v);
    /* noise 0.01 g over 20 s of rest (2000 samples): the sample standard
     * deviation within 5 % (three times its own spread, 1/sqrt(2 N) = 1.6 %),
     * the mean within 3 sigma / sqrt(N); the LVDT gets none */
    snprintf(o, sizeof o, "motion=%s,hpga=0.5,mu_d=0.2,pre=20,post=0,noise=0.01,seed=5", mot);
    v = sim_values(o, rig, 100.0, &n);
    double s1 = 0, s2 = 0, lv = 0;
    for (size_t i = 0; v && i < 2000; i++) {
        s1 += v[i * rig->n];
        s2 += v[i * rig->n] * v[i * rig->n];
        lv = fmax(lv, fabs(v[i * rig->n + 3]));
    }
    free(v);
    double mean = s1 / 2000, sd = sqrt((s2 - 2000 * mean * mean) / 1999);
    printf("sim noise 0.01 g: sample sd %.5f g, mean %.2e g\n", sd, mean);
    CHECK_REL(sd, 0.01, 0.05);
    CHECK_ABS(mean, 0.0, 3 * 0.01 / sqrt(2000.0));
    CHECK(lv == 0.0);
    /* 16-bit counts: 4 g at 1e-4 g a count is past full scale, held at the
     * top count 32767 (3.2767 g), and the file takes it */
    snprintf(o, sizeof o, "motion=%s,hpga=4,mu_d=0.2,adc_bits=16", mot);
    v = sim_values(o, rig, 100.0, &n);
    double tpeak = 0;
    for (size_t i = 0; v && i < n; i++)
        tpeak = fmax(tpeak, v[i * rig->n]);
    CHECK_ABS(tpeak, 3.2767, 1e-12);
    free(v);
    char uri[1500];
    snprintf(uri, sizeof uri, "sim:%s", o);
    acquire(uri, rig, 501);
    sl_record_free(&rec);
}

/* a channel file's integer widths, at their edges: the extremes read back,
 * one count past them refused */
static void widths(void)
{
    static const struct {
        enum sl_cf_kind kind;
        int32_t lo, hi;
    } w[] = {{SL_CF_INT16, -32768, 32767}, {SL_CF_INT24, -8388608, 8388607}};
    for (int k = 0; k < 2; k++) {
        char path[300];
        snprintf(path, sizeof path, "%s/width-%d.wav", dir, k);
        struct sl_err e;
        struct sl_chanfile *f = sl_chanfile_create(path, 2, 100, w[k].kind, NULL, NULL, NULL, &e);
        CHECK(f != NULL);
        if (!f)
            continue;
        int32_t ok[2] = {w[k].lo, w[k].hi}, over[2] = {0, w[k].hi + 1}, under[2] = {w[k].lo - 1, 0};
        CHECK(sl_chanfile_write(f, ok, 1, NULL, &e) == 0);
        CHECK(sl_chanfile_write(f, over, 1, NULL, &e) < 0 && strstr(e.msg, "does not fit"));
        CHECK(sl_chanfile_write(f, under, 1, NULL, &e) < 0 && strstr(e.msg, "does not fit"));
        CHECK(sl_chanfile_close(f, &e) == 0);
        struct sl_chanfile_info info;
        int32_t back[4] = {0};
        CHECK((f = sl_chanfile_open(path, &info, &e)) != NULL);
        if (f) {
            CHECK(info.frames == 1 && sl_chanfile_read(f, back, 2, &e) == 1);
            CHECK(back[0] == w[k].lo && back[1] == w[k].hi);
            sl_chanfile_close(f, NULL);
            sl_chanfile_info_free(&info);
        }
    }
}

int main(void)
{
    const char *s = getenv("SHAKELAB_SOURCE");
    snprintf(src, sizeof src, "%s", s ? s : ".");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    struct sl_chanmap rig;
    struct sl_err e;
    if (sl_chanmap_load(fixture("rig.ini"), &rig, &e) < 0) {
        fprintf(stderr, "test_drivers: %s\n", e.msg);
        return 1;
    }
    /* the table: one version, distinct prefixes that find their driver */
    int have_sim = 0, have_replay = 0, have_comedi = 0, n = 0;
    for (const struct sl_driver *const *d = sl_drivers(); *d; d++, n++) {
        CHECK((*d)->version == SL_DRIVER_VERSION);
        CHECK((*d)->prefix && *(*d)->prefix && !strchr((*d)->prefix, ':'));
        CHECK((*d)->description && *(*d)->description);
        CHECK((*d)->open && (*d)->read && (*d)->close);
        char uri[64];
        snprintf(uri, sizeof uri, "%s:opt=1", (*d)->prefix);
        const char *opts = NULL;
        CHECK(sl_driver_find(uri, &opts) == *d && opts && !strcmp(opts, "opt=1"));
        for (const struct sl_driver *const *o = sl_drivers(); *o != *d; o++)
            CHECK(strcmp((*o)->prefix, (*d)->prefix) != 0);
        have_sim += !strcmp((*d)->prefix, "sim");
        have_replay += !strcmp((*d)->prefix, "replay");
        have_comedi += !strcmp((*d)->prefix, "comedi");
    }
    CHECK(n >= 2 && have_sim == 1 && have_replay == 1);
#ifdef SL_HAVE_COMEDI
    CHECK(have_comedi == 1);
#else
    CHECK(have_comedi == 0);
#endif
    CHECK(sl_driver_find("nope:x", NULL) == NULL && sl_driver_find("", NULL) == NULL);
    CHECK(sl_driver_find("simulator:x", NULL) == NULL);

    struct sl_stream_info si;
    double peak;
    /* sim: 1 s of rest, the 2 s half-sine (201 samples), 2 s after: 501 */
    char sim[1400];
    snprintf(sim, sizeof sim, "motion=%s,hpga=0.5,k=0.25,mu_d=0.2",
             fixture("halfsine-0.5g-0.5s.at2"));
    CHECK(read_all(sl_driver_find("sim:", NULL), sim, &rig, &si, &peak) == 501);
    CHECK(si.frames == 501 && si.kind == SL_RAW_DOUBLE);
    CHECK_REL(peak, 0.5, 1e-12);
    snprintf(sim, sizeof sim, "motion=%s,hpga=0.5,mu_d=0.2,adc_bits=16,pre=0,post=0",
             fixture("halfsine-0.5g-0.5s.at2"));
    CHECK(read_all(sl_driver_find("sim:", NULL), sim, &rig, &si, &peak) == 201);
    CHECK(si.kind == SL_RAW_INT32 && si.bits == 16);
    CHECK_ABS(peak, 0.5, 0.5e-4); /* 1e-4 g a count, rounded */
    /* a nonlinear calibration (g = 1e-4 raw + 1e-12 raw^3): the rig's raw
     * values are the ones it turns back into the table's motion */
    struct sl_chanmap cubic = rig;
    cubic.ch[0].npoly = 4;
    memcpy(cubic.ch[0].poly, (double[]){0.0, 1e-4, 0.0, 1e-12}, 4 * sizeof(double));
    snprintf(sim, sizeof sim, "motion=%s,hpga=0.5,k=0.25,mu_d=0.2",
             fixture("halfsine-0.5g-0.5s.at2"));
    CHECK(read_all(sl_driver_find("sim:", NULL), sim, &cubic, &si, &peak) == 501);
    CHECK_REL(peak, 0.5, 1e-12);
    /* one that never reaches 0.5 g (its largest value is 0.385 g), and one
     * without a linear term, are refused */
    cubic.ch[0].poly[3] = -1e-12;
    CHECK(sl_driver_find("sim:", NULL)->open(sim, cubic.ch, cubic.n, 100.0, &si, &e) == NULL &&
          strstr(e.msg, "channel 'table_h': its calibration gives"));
    cubic.ch[0].poly[1] = 0;
    CHECK(sl_driver_find("sim:", NULL)->open(sim, cubic.ch, cubic.n, 100.0, &si, &e) == NULL &&
          strstr(e.msg, "non-zero linear term"));
    /* replay: the recorded run, every frame, its table peak at 0.5 g */
    CHECK(read_all(sl_driver_find("replay:", NULL), fixture("halfsine-run.wav"), &rig, &si,
                   &peak) == 501);
    CHECK(si.frames == 501 && si.kind == SL_RAW_INT32 && si.bits == 16);
    CHECK_ABS(peak, 0.5, 0.5e-4); /* 5000 counts of 1e-4 g, no noise in that run */
    /* the loop honours the operations sim and replay leave NULL */
    const struct sl_driver *ds = sl_driver_find("sim:", NULL),
                           *dr = sl_driver_find("replay:", NULL);
    CHECK(!ds->start && !ds->stop && !dr->start && !dr->stop);
    char uri[1500];
    snprintf(uri, sizeof uri, "sim:motion=%s,hpga=0.5,mu_d=0.2,adc_bits=16",
             fixture("halfsine-0.5g-0.5s.at2"));
    acquire(uri, &rig, 501);
    snprintf(uri, sizeof uri, "replay:%s", fixture("halfsine-run.wav"));
    acquire(uri, &rig, 501);
    /* refusals with their reasons, before anything is written */
    struct sl_err why = {{0}};
    CHECK(dr->open("", rig.ch, rig.n, 100.0, &si, &why) == NULL && strstr(why.msg, "give a file"));
    CHECK(dr->open(fixture("halfsine-run.wav"), rig.ch, rig.n, 200.0, &si, &why) == NULL &&
          strstr(why.msg, "is at 100 samples/s, not 200"));
    CHECK(ds->open("hpga=0.5", rig.ch, rig.n, 100.0, &si, &why) == NULL &&
          strstr(why.msg, "motion=FILE (or drive=FILE) is required"));
    /* a map's input is one of the file's channels: 0 to 3 of 4, not 4 */
    struct sl_chanmap past = rig;
    past.ch[3].input = 4;
    CHECK(dr->open(fixture("halfsine-run.wav"), past.ch, past.n, 100.0, &si, &why) == NULL &&
          strstr(why.msg, "has 4 channels; channel 'lvdt' needs input 4"));
    past.ch[3].input = 0; /* two channels may read one input */
    void *ctx = dr->open(fixture("halfsine-run.wav"), past.ch, past.n, 100.0, &si, &why);
    CHECK(ctx != NULL);
    if (ctx)
        dr->close(ctx);
    sim_rig(&rig);
    widths();
#ifdef SL_HAVE_COMEDI
    const struct sl_driver *dc = sl_driver_find("comedi:", NULL);
    CHECK(dc->start && dc->stop); /* a streaming command is started and cancelled */
    CHECK(dc->open("/dev/null", rig.ch, rig.n, 100.0, &si, &why) == NULL &&
          strstr(why.msg, "not a comedi device"));
#endif
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_done("test_drivers");
}
