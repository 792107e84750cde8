/* slide.c — one record through the solver (see slide.h). */
#include "slide.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "formats/record.h"
#include "model/units.h"

static int write_history(const char *path, const struct sl_record *r, double scale,
                         const struct sl_slide_history *h, struct sl_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return sl_err_set(err, "%s: cannot write: %s", path, strerror(errno));
    fprintf(f, "time_s,floor_acc_g,block_abs_acc_g,rel_disp_in,rel_vel_in_s\n");
    for (size_t i = 0; i < r->n; i++)
        fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g\n", i * r->dt_s, scale * r->acc_ms2[i] / SL_G,
                h->abs_acc_ms2[i] / SL_G, h->x_m[i] / SL_M_PER_IN, h->v_ms[i] / SL_M_PER_IN);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        int e = errno;
        unlink(path); /* not half a history */
        return sl_err_set(err, "%s: write failed: %s", path, strerror(e));
    }
    return 0;
}

int sl_lab_slide(const struct sl_lab_slide *s, struct sl_lab_slid *out, struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    struct sl_record r;
    if (sl_record_read(s->record, s->dt_s > 0 ? s->dt_s : -1.0, s->unit, &r, err) < 0)
        return -1;
    double peak = 0;
    for (size_t i = 0; i < r.n; i++)
        peak = fabs(r.acc_ms2[i]) > peak ? fabs(r.acc_ms2[i]) : peak;
    if (!isnan(s->hpga_g) && !(peak > 0)) {
        sl_record_free(&r);
        return sl_err_set(err, "%s: the record is all zero, it cannot be scaled", s->record);
    }
    double scale = isnan(s->hpga_g) ? 1.0 : sl_scale_to(peak, s->hpga_g * SL_G);
    if (s->inverse)
        scale = -scale;
    out->n = r.n;
    out->dt_s = r.dt_s;
    out->peak_g = scale * peak / SL_G;
    struct sl_record rv = {0};
    double *v = NULL;
    if (s->vertical) {
        if (sl_record_read(s->vertical, s->dt_s > 0 ? s->dt_s : r.dt_s, s->unit, &rv, err) < 0) {
            sl_record_free(&r);
            return -1;
        }
        if (rv.n != r.n || rv.dt_s != r.dt_s) {
            sl_err_set(err,
                       "%s: %zu samples at dt %g s, but %s has %zu at dt %g s: the vertical "
                       "goes with the horizontal sample by sample",
                       s->vertical, rv.n, rv.dt_s, s->record, r.n, r.dt_s);
            sl_record_free(&rv);
            sl_record_free(&r);
            return -1;
        }
        v = rv.acc_ms2;
        for (size_t i = 0; i < r.n; i++)
            v[i] *= fabs(scale); /* the exact product sl_slide would form */
        for (size_t i = 0; i < r.n; i++)
            r.acc_ms2[i] *= scale;
        scale = 1.0;
        out->motion = sl_motion_type_xy(r.acc_ms2, v, r.n, 1.0, s->p.mu_s, s->p.g, s->b_over_h);
    } else {
        out->motion = sl_motion_type(r.acc_ms2, r.n, scale, s->p.mu_s, s->p.k, s->p.g, s->b_over_h);
    }
    struct sl_slide_history h = {0};
    int rc = -1;
    if (s->history_csv) {
        h.x_m = malloc(r.n * sizeof(double));
        h.v_ms = malloc(r.n * sizeof(double));
        h.abs_acc_ms2 = malloc(r.n * sizeof(double));
        if (!h.x_m || !h.v_ms || !h.abs_acc_ms2) {
            sl_err_set(err, "out of memory");
            goto out;
        }
    }
    if (v ? sl_slide_xy(r.acc_ms2, v, r.n, r.dt_s, &s->p, &out->r, s->history_csv ? &h : NULL,
                        err) < 0
          : sl_slide(r.acc_ms2, r.n, r.dt_s, scale, &s->p, &out->r, s->history_csv ? &h : NULL,
                     err) < 0)
        goto out;
    if (s->history_csv && write_history(s->history_csv, &r, scale, &h, err) < 0)
        goto out;
    rc = 0;
out:
    free(h.x_m);
    free(h.v_ms);
    free(h.abs_acc_ms2);
    sl_record_free(&rv);
    sl_record_free(&r);
    return rc;
}
