/* drivefiles.c — planned runs' drive files (see drivefiles.h). */
#include "drivefiles.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "formats/table.h"
#include "lab/record.h"
#include "model/err.h"
#include "model/solver.h"
#include "model/units.h"
#include "reduce/signal.h"
#include "report/tables.h"
#include "store/motions.h"
#include "store/plans.h"
#include "store/store.h"

void sl_lab_drive_made_free(struct sl_lab_drive_made *m)
{
    sl_drive_signal_free(&m->s);
}

void sl_lab_drives_free(struct sl_lab_drives *d)
{
    free(d->why);
    free(d->csv);
    free(d->wav);
    *d = (struct sl_lab_drives){0};
}

static double peak_abs(const double *x, size_t n)
{
    double p = 0.0;
    for (size_t i = 0; i < n; i++)
        p = fabs(x[i]) > p ? fabs(x[i]) : p;
    return p;
}

static void scale_to_hpga(double *a, size_t n, double hpga_ms2)
{
    double s = sl_scale_to(peak_abs(a, n), hpga_ms2);
    for (size_t i = 0; i < n; i++)
        a[i] *= s;
}

/* "; " between the limits a run exceeds */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void
exceeds(struct sl_lab_drive_made *m, const char *fmt, ...)
{
    size_t at = strlen(m->refused);
    if (at && at + 2 < sizeof m->refused)
        at += (size_t)snprintf(m->refused + at, sizeof m->refused - at, "; ");
    va_list ap;
    va_start(ap, fmt);
    if (at < sizeof m->refused)
        vsnprintf(m->refused + at, sizeof m->refused - at, fmt, ap);
    va_end(ap);
}

static void limits(const struct sl_lab_drive_opts *o, struct sl_lab_drive_made *m)
{
    const struct sl_table *t = o->table;
    if (!t)
        return;
    const struct {
        const char *what;
        double peak, limit;
        const char *unit, *name;
        double in_unit;
    } q[] = {
        {"displacement", m->peak_disp_h_m, t->stroke_m, "m", "the stroke +-", 1.0},
        {"vertical displacement", m->peak_disp_v_m, t->stroke_m, "m", "the stroke +-", 1.0},
        {"velocity", m->peak_vel_h_ms, t->velocity_ms, "m/s", "the table's ", 1.0},
        {"vertical velocity", m->peak_vel_v_ms, t->velocity_ms, "m/s", "the table's ", 1.0},
        {"acceleration", m->peak_acc_h_ms2, t->acceleration_ms2, "g", "the table's ", 1.0 / SL_G},
        {"vertical acceleration", m->peak_acc_v_ms2, t->acceleration_ms2, "g", "the table's ",
         1.0 / SL_G},
    };
    for (size_t i = 0; i < sizeof q / sizeof q[0]; i++)
        if (q[i].peak > q[i].limit)
            exceeds(m, "%s %.3g %s exceeds %s%.3g %s", q[i].what, q[i].peak * q[i].in_unit,
                    q[i].unit, q[i].name, q[i].limit * q[i].in_unit, q[i].unit);
    if (o->mass_kg > t->payload_kg)
        exceeds(m, "the specimen's %.4g kg exceeds the payload %.4g kg", o->mass_kg, t->payload_kg);
}

int sl_lab_drive_make(const struct sl_motion *mo, const struct sl_plan_run_state *r,
                      const struct sl_lab_drive_opts *o, struct sl_lab_drive_made *out,
                      struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    double rate_in = 1.0 / mo->dt_s, rate = o->table ? o->table->rate_hz : rate_in;
    size_t n = mo->n;
    double *a = malloc(n * sizeof *a), hpga = r->hpga_g * SL_G;
    if (!a)
        return sl_err_set(err, "out of memory");
    memcpy(a, mo->acc_ms2, n * sizeof *a);
    /* at the record's own rate: scaled, corrected, and scaled again, so
     * the record's samples peak at HPGA */
    scale_to_hpga(a, n, hpga);
    if (sl_baseline_correct(a, n, mo->dt_s, o->taper_s, &out->corr, err) < 0) {
        free(a);
        return -1;
    }
    scale_to_hpga(a, n, hpga); /* the correction moved the peak */
    /* then at the controller's: between the record's samples the motion
     * may peak higher (the limits see it), and the ends are set at rest
     * again at the new rate */
    if (fabs(rate * mo->dt_s - 1.0) > 1e-12) {
        double *b, al, be;
        int rc = sl_resample(a, n, rate_in, rate, &b, &n, err);
        free(a);
        if (rc < 0)
            return -1;
        a = b;
        a[0] = a[n - 1] = 0.0; /* the resampler's ripple at the ends */
        if (sl_baseline_ends(a, n, 1.0 / rate, &al, &be, err) < 0) {
            free(a);
            return -1;
        }
    }
    if (sl_drive_signal_alloc(&out->s, n, rate, err) < 0) {
        free(a);
        return -1;
    }
    struct sl_drive_signal *s = &out->s;
    memcpy(s->acc_h_ms2, a, n * sizeof *a);
    free(a);
    for (size_t i = 0; i < n; i++)
        s->acc_v_ms2[i] = r->k * s->acc_h_ms2[i];
    sl_integrate(s->acc_h_ms2, n, 1.0 / rate, s->vel_h_ms, s->disp_h_m);
    sl_integrate(s->acc_v_ms2, n, 1.0 / rate, s->vel_v_ms, s->disp_v_m);
    out->peak_acc_h_ms2 = peak_abs(s->acc_h_ms2, n);
    out->peak_acc_v_ms2 = peak_abs(s->acc_v_ms2, n);
    out->peak_vel_h_ms = peak_abs(s->vel_h_ms, n);
    out->peak_vel_v_ms = peak_abs(s->vel_v_ms, n);
    out->peak_disp_h_m = peak_abs(s->disp_h_m, n);
    out->peak_disp_v_m = peak_abs(s->disp_v_m, n);
    limits(o, out);
    return 0;
}

/* the stored motions the plan names, each loaded once */
struct cache {
    size_t n;
    struct {
        char *ref;
        struct sl_motion m;
    } e[64];
};

static void cache_free(struct cache *c)
{
    for (size_t i = 0; i < c->n; i++) {
        free(c->e[i].ref);
        free(c->e[i].m.name);
        free(c->e[i].m.source);
        free(c->e[i].m.acc_ms2);
    }
    c->n = 0;
}

static const struct sl_motion *motion(struct sl_store *st, struct cache *c, const char *ref,
                                      struct sl_err *err)
{
    for (size_t i = 0; i < c->n; i++)
        if (!strcmp(c->e[i].ref, ref))
            return &c->e[i].m;
    if (c->n == sizeof c->e / sizeof c->e[0])
        cache_free(c);
    int64_t id;
    struct sl_motion *m = &c->e[c->n].m;
    int got = sl_store_motion_ref(st, ref, &id, m, err);
    if (got <= 0)
        return NULL; /* a stored plan names stored motions: only a store error */
    if (!(c->e[c->n].ref = strdup(ref))) {
        free(m->name);
        free(m->source);
        free(m->acc_ms2);
        return sl_err_set(err, "out of memory"), NULL;
    }
    return &c->e[c->n++].m;
}

/* "PLAN-runNNNN.EXT" under dir, the plan's '/' and control characters '_' */
static char *file_path(const char *dir, const char *plan, int64_t id, const char *ext)
{
    size_t len = strlen(dir) + strlen(plan) + 48;
    char *p = malloc(len);
    if (!p)
        return NULL;
    int at = snprintf(p, len, "%s/", dir);
    for (const char *c = plan; *c; c++)
        p[at++] = *c == '/' || (unsigned char)*c < 0x20 || *c == 0x7f ? '_' : *c;
    snprintf(p + at, len - (size_t)at, "-run%04lld.%s", (long long)id, ext);
    return p;
}

static void run_label(const struct sl_plan_run_state *r, char *buf, size_t len)
{
    char kb[32];
    snprintf(buf, len, "planned run %lld (%s, %g g, k %s)", (long long)r->plan_run_id, r->record,
             r->hpga_g, sl_report_k_label(r->k, kb, sizeof kb));
}

/* the line "planned run ...: why" added to the refusals */
static int refuse(struct sl_lab_drives *d, const struct sl_plan_run_state *r, const char *why)
{
    char label[600];
    run_label(r, label, sizeof label);
    size_t at = d->why ? strlen(d->why) : 0, add = strlen(label) + strlen(why) + 4;
    char *w = realloc(d->why, at + add);
    if (!w)
        return -1;
    snprintf(w + at, add, "%s: %s\n", label, why);
    d->why = w;
    d->refused++;
    return 0;
}

static int write_one(struct sl_store *st, const char *plan, const char *dir, const char *store_id,
                     const struct sl_plan_run_state *r, const struct sl_lab_drive_opts *o,
                     const struct sl_lab_drive_made *m, struct sl_lab_drives *d, struct sl_err *err)
{
    free(d->csv);
    free(d->wav);
    d->csv = file_path(dir, plan, r->plan_run_id, "csv");
    d->wav = file_path(dir, plan, r->plan_run_id, "wav");
    if (!d->csv || !d->wav)
        return sl_err_set(err, "out of memory");
    const struct sl_drive_meta meta = {.plan = plan,
                                       .plan_run_id = r->plan_run_id,
                                       .record = r->record,
                                       .hpga_g = r->hpga_g,
                                       .k = r->k,
                                       .rep = r->rep,
                                       .method = SL_BASELINE_METHOD,
                                       .taper_s = m->corr.taper_s,
                                       .v_end_raw_ms = m->corr.v_end_before_ms,
                                       .d_end_raw_m = m->corr.d_end_before_m,
                                       .table = o->table_path ? o->table_path : "",
                                       .store = store_id};
    if (sl_drivefile_write(d->csv, d->wav, &meta, &m->s, err) < 0)
        return -1;
    const struct sl_plan_drive note = {.plan_run_id = r->plan_run_id,
                                       .csv_path = d->csv,
                                       .wav_path = d->wav,
                                       .table_file = meta.table,
                                       .rate_hz = m->s.rate_hz,
                                       .samples = m->s.n,
                                       .peak_disp_m = m->peak_disp_h_m,
                                       .peak_vel_ms = m->peak_vel_h_ms,
                                       .peak_acc_h_g = m->peak_acc_h_ms2 / SL_G,
                                       .peak_acc_v_g = m->peak_acc_v_ms2 / SL_G,
                                       .v_end_raw_ms = m->corr.v_end_before_ms,
                                       .d_end_raw_m = m->corr.d_end_before_m};
    if (sl_store_plan_drive_save(st, &note, err) < 0)
        return -1;
    d->written++;
    return 0;
}

int sl_lab_drives(struct sl_store *st, const char *plan, int64_t plan_run_id,
                  const struct sl_lab_drive_opts *o, const char *out_dir, struct sl_lab_drives *d,
                  struct sl_err *err)
{
    *d = (struct sl_lab_drives){0};
    struct sl_plan_run_state *runs;
    size_t n;
    int found = sl_store_plan_status(st, plan, &runs, &n, err);
    if (found <= 0) {
        d->bad = found == 0;
        return found < 0 ? -1
                         : sl_err_set(err, "%s: no plan '%s' ('shakelab plan list')",
                                      sl_store_path(st), plan);
    }
    size_t first = 0, last = n;
    if (plan_run_id) {
        while (first < n && runs[first].plan_run_id != plan_run_id)
            first++;
        if (first == n) {
            d->bad = 1;
            if (n)
                sl_err_set(err,
                           "plan %s has no planned run %lld (its planned runs are %lld-%lld: "
                           "'shakelab plan status %s --runs')",
                           plan, (long long)plan_run_id, (long long)runs[0].plan_run_id,
                           (long long)runs[n - 1].plan_run_id, plan);
            else
                sl_err_set(err, "plan %s has no planned runs", plan);
            sl_plan_states_free(runs, n);
            return -1;
        }
        last = first + 1;
    }
    char store_id[33] = "";
    struct cache cache = {0};
    int rc = out_dir ? sl_store_identity(st, store_id, err) : 0;
    char *dir = NULL;
    /* first every run made and checked, then (none refused) written */
    for (int pass = 0; pass < 2 && rc == 0; pass++) {
        if (pass == 1) {
            if (d->refused || !out_dir)
                break;
            if (sl_lab_out_dir(out_dir, err) < 0 || !(dir = realpath(out_dir, NULL))) {
                rc = dir ? -1 : sl_err_set(err, "%s: cannot write there", out_dir);
                break;
            }
        }
        for (size_t i = first; i < last && rc == 0; i++) {
            const struct sl_motion *mo = motion(st, &cache, runs[i].record, err);
            struct sl_lab_drive_made m;
            if (!mo || sl_lab_drive_make(mo, &runs[i], o, &m, err) < 0) {
                char label[600];
                run_label(&runs[i], label, sizeof label);
                struct sl_err e = *err;
                rc = sl_err_set(err, "%s: %s", label, e.msg);
                break;
            }
            if (pass == 0) {
                d->runs++;
                d->max_disp_m = fmax(d->max_disp_m, m.peak_disp_h_m);
                d->max_vel_ms = fmax(d->max_vel_ms, m.peak_vel_h_ms);
                if (*m.refused && refuse(d, &runs[i], m.refused) < 0)
                    rc = sl_err_set(err, "out of memory");
            } else {
                rc = write_one(st, plan, dir, store_id, &runs[i], o, &m, d, err);
            }
            sl_lab_drive_made_free(&m);
        }
    }
    if (rc == 0 && !d->why && !(d->why = strdup("")))
        rc = sl_err_set(err, "out of memory");
    free(dir);
    cache_free(&cache);
    sl_plan_states_free(runs, n);
    return rc;
}
