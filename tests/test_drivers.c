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
#include "model/units.h"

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
          strstr(why.msg, "motion=FILE is required"));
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
