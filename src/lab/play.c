/* play.c — a drive file on a board's analogue output (see play.h). */
#include "play.h"

#include <stdlib.h>

#include "formats/drivefile.h"
#include "model/err.h"
#include "model/units.h"

struct sl_lab_play {
    const struct sl_driver *drv;
    void *ctx;
    double duration_s;
};

struct sl_lab_play *sl_lab_play_open(const struct sl_lab_play_opts *o, struct sl_err *err)
{
    const char *options;
    const struct sl_driver *drv = sl_driver_find(o->uri, &options);
    if (!drv)
        return sl_err_set(err, "no driver for '%s' ('shakelab record --driver list')", o->uri),
               NULL;
    if (!drv->play_open)
        return sl_err_set(err,
                          "the %s driver has no analogue output: a drive file plays on a "
                          "board's (comedi:DEVICE)",
                          drv->prefix),
               NULL;
    struct sl_drive_loaded d;
    if (sl_drivefile_read(o->file, &d, err) < 0)
        return NULL;
    int disp = o->volts_per_m > 0;
    double k = disp ? o->volts_per_m : o->volts_per_g / SL_G;
    const double *h = disp ? d.s.disp_h_m : d.s.acc_h_ms2, *v = disp ? d.s.disp_v_m : d.s.acc_v_ms2;
    struct sl_play p = {.n = d.s.n,
                        .nchan = o->ao_v >= 0 ? 2 : 1,
                        .chan = {o->ao_h, o->ao_v},
                        .rate_hz = d.s.rate_hz,
                        .stop = o->stop};
    double *volts = malloc(p.n * p.nchan * sizeof *volts);
    struct sl_lab_play *pl = calloc(1, sizeof *pl);
    if (!volts || !pl) {
        free(volts);
        free(pl);
        sl_drive_loaded_free(&d);
        return sl_err_set(err, "out of memory"), NULL;
    }
    for (size_t i = 0; i < p.n; i++) {
        volts[i * p.nchan] = k * h[i];
        if (p.nchan == 2)
            volts[i * p.nchan + 1] = k * v[i];
    }
    p.volts = volts;
    pl->drv = drv;
    pl->duration_s = (double)p.n / p.rate_hz;
    pl->ctx = drv->play_open(options, &p, err);
    free(volts);
    sl_drive_loaded_free(&d);
    if (!pl->ctx) {
        free(pl);
        return NULL;
    }
    return pl;
}

double sl_lab_play_duration(const struct sl_lab_play *p)
{
    return p->duration_s;
}

int sl_lab_play_start(struct sl_lab_play *p, struct sl_err *err)
{
    return p->drv->play_start(p->ctx, err);
}

int sl_lab_play_finish(struct sl_lab_play *p, struct sl_play_report *r, struct sl_err *err)
{
    return p->drv->play_finish(p->ctx, r, err);
}

void sl_lab_play_close(struct sl_lab_play *p)
{
    if (!p)
        return;
    p->drv->play_close(p->ctx);
    free(p);
}

int sl_lab_drive_play(const struct sl_lab_play_opts *o, struct sl_play_report *r,
                      struct sl_err *err)
{
    struct sl_lab_play *p = sl_lab_play_open(o, err);
    if (!p)
        return -1;
    int rc = sl_lab_play_start(p, err);
    if (rc == 0)
        rc = sl_lab_play_finish(p, r, err);
    sl_lab_play_close(p);
    return rc;
}
