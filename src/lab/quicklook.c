/* quicklook.c — a run's quick look assembled (see quicklook.h). */
#include "quicklook.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "lab/runfile.h"
#include "model/err.h"
#include "model/solver.h"
#include "model/units.h"
#include "report/quicklook.h"
#include "store/runs.h"
#include "store/store.h"

char *sl_lab_quicklook_path(const char *run_file)
{
    const char *slash = strrchr(run_file, '/'), *dot = strrchr(run_file, '.');
    size_t stem = dot && (!slash || dot > slash) ? (size_t)(dot - run_file) : strlen(run_file);
    char *p = malloc(stem + 6);
    if (p)
        snprintf(p, stem + 6, "%.*s.html", (int)stem, run_file);
    return p;
}

/* what the page is made of, freed together */
struct parts {
    struct sl_run_row row;
    int have_row;
    struct sl_lab_series rs;
    double *unit;  /* every channel in its map's unit, n apart */
    double *t;     /* time, s */
    double *disp;  /* the LVDT from its pre-event mean, in */
    double *model; /* the model's relative displacement, in */
    double *hv;    /* the model's drive: table_h then table_v, offsets off, SI */
    char *flags;   /* the row's flags, cut in place */
    struct sl_report_ql_channel ch[SL_MAX_CHANNELS];
    struct sl_plot_channel pc[SL_MAX_CHANNELS];
    char labels[SL_MAX_CHANNELS][96];
};

static void parts_free(struct parts *p)
{
    if (p->have_row)
        sl_run_row_free(&p->row);
    sl_lab_series_free(&p->rs);
    free(p->unit);
    free(p->t);
    free(p->disp);
    free(p->model);
    free(p->hv);
}

/* mean, rms about it and largest excursion of x[0..m) */
static void noise(const double *x, size_t m, double *mean, double *rms, double *peak)
{
    double s = 0, q = 0, e = 0;
    for (size_t i = 0; i < m; i++)
        s += x[i];
    s /= (double)m;
    for (size_t i = 0; i < m; i++) {
        q += (x[i] - s) * (x[i] - s);
        e = fmax(e, fabs(x[i] - s));
    }
    *mean = s;
    *rms = sqrt(q / (double)m);
    *peak = e;
}

static int role_channel(const struct sl_lab_series *rs, enum sl_role role)
{
    for (size_t c = 0; c < rs->nchan; c++)
        if (rs->ch[c].role == role)
            return (int)c;
    return -1;
}

/* the model at the stored friction, on the table's channels with the
 * stored offsets off: p->model in inches, its mu_d in *mu (NAN: none) */
static int model(struct parts *p, double *mu, const char **what, struct sl_err *err)
{
    const struct sl_run_row *r = &p->row;
    int m = isfinite(r->model[SL_MODEL_IDENTIFIED].mu_d) ? SL_MODEL_IDENTIFIED : SL_MODEL_FRICTION;
    int ch = role_channel(&p->rs, SL_ROLE_TABLE_H), cv = role_channel(&p->rs, SL_ROLE_TABLE_V);
    int vertical = !strcmp(r->model_vertical, "measured");
    *mu = NAN;
    if (!isfinite(r->model[m].mu_d) || ch < 0 || !isfinite(r->model_offset_h_ms2) ||
        (vertical && (cv < 0 || !isfinite(r->model_offset_v_ms2))))
        return 0;
    size_t n = p->rs.n;
    p->hv = malloc(2 * n * sizeof *p->hv);
    p->model = malloc(n * sizeof *p->model);
    if (!p->hv || !p->model)
        return sl_err_set(err, "out of memory");
    for (size_t i = 0; i < n; i++) {
        p->hv[i] = p->rs.ch[ch].x[i] - r->model_offset_h_ms2;
        p->hv[n + i] = vertical ? p->rs.ch[cv].x[i] - r->model_offset_v_ms2 : 0.0;
    }
    struct sl_slide_params sp = {.mu_s = r->model[m].mu_s, .mu_d = r->model[m].mu_d, .g = SL_G};
    struct sl_slide_result res;
    struct sl_slide_history h = {.x_m = p->model};
    if (sl_slide_xy(p->hv, p->hv + n, n, 1.0 / p->rs.rate_hz, &sp, &res, &h, NULL) < 0) {
        free(p->model); /* the block would jump (model_jump says it): none drawn */
        p->model = NULL;
        return 0;
    }
    for (size_t i = 0; i < n; i++)
        p->model[i] /= SL_M_PER_IN;
    *mu = sp.mu_d;
    *what = m == SL_MODEL_IDENTIFIED ? "identified" : "friction tests";
    return 0;
}

static int assemble(struct sl_store *st, int64_t run_id, const char *path, struct parts *p,
                    struct sl_err *err)
{
    int found = sl_store_run_row(st, run_id, &p->row, err);
    if (found <= 0)
        return found < 0 ? -1
                         : sl_err_set(err, "%s: no run %lld", sl_store_path(st), (long long)run_id);
    p->have_row = 1;
    if (sl_lab_series_load(st, run_id, &p->rs, err) < 0)
        return -1;
    size_t n = p->rs.n, nc = p->rs.nchan;
    if (n < 2)
        return sl_err_set(err, "run %lld: %zu frames, too few to look at", (long long)run_id, n);
    p->unit = malloc(n * (nc ? nc : 1) * sizeof *p->unit);
    p->t = malloc(n * sizeof *p->t);
    if (!p->unit || !p->t)
        return sl_err_set(err, "out of memory");
    for (size_t i = 0; i < n; i++)
        p->t[i] = (double)i / p->rs.rate_hz;
    const struct sl_run_row *r = &p->row;
    size_t npre = isfinite(r->pre_event_s) ? (size_t)lround(r->pre_event_s * p->rs.rate_hz) : 0;
    npre = npre > n ? n : npre;
    for (size_t c = 0; c < nc; c++) {
        const struct sl_channel *mc = &p->rs.map->ch[c];
        double *y = p->unit + c * n, lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < n; i++) {
            y[i] = sl_unit_from_si(mc->unit, p->rs.ch[c].x[i]);
            lo = fmin(lo, y[i]);
            hi = fmax(hi, y[i]);
        }
        double mean = NAN, rms = NAN, peak = NAN;
        if (npre >= 2)
            noise(y, npre, &mean, &rms, &peak);
        p->ch[c] = (struct sl_report_ql_channel){
            mc->name, sl_role_name(mc->role), sl_unit_name(mc->unit), lo, hi, rms, peak};
        snprintf(p->labels[c], sizeof p->labels[c], "%s, %s", mc->name, sl_unit_name(mc->unit));
        p->pc[c] = (struct sl_plot_channel){p->labels[c], y};
    }
    int lv = role_channel(&p->rs, SL_ROLE_LVDT);
    if (lv >= 0) {
        const double *x = p->rs.ch[lv].x;
        double zero = x[0], rms, peak;
        if (npre >= 2)
            noise(x, npre, &zero, &rms, &peak);
        if (!(p->disp = malloc(n * sizeof *p->disp)))
            return sl_err_set(err, "out of memory");
        for (size_t i = 0; i < n; i++)
            p->disp[i] = (x[i] - zero) / SL_M_PER_IN;
    }
    double mu;
    const char *what = NULL;
    if (model(p, &mu, &what, err) < 0)
        return -1;
    char title[256], mlabel[96];
    int w = snprintf(title, sizeof title, "run %lld: %.127s", (long long)run_id,
                     *r->record_name ? r->record_name : "no record named");
    if (isfinite(r->hpga_ms2) && w > 0 && (size_t)w < sizeof title)
        snprintf(title + w, sizeof title - (size_t)w, ", HPGA %.2f g, k %.2f", r->hpga_ms2 / SL_G,
                 r->k);
    snprintf(mlabel, sizeof mlabel, "model, mu_d %.3f (%s)", mu, what ? what : "");
    const double ms2_g = 1.0 / SL_G, m_in = 1.0 / SL_M_PER_IN;
    int reduced = *r->reduced_at != 0;
    const struct sl_report_quicklook q = {
        .run_id = run_id,
        .record_name = r->record_name,
        .label = r->label,
        .status = r->status,
        .started_at = r->started_at,
        .file_path = r->file_path,
        .surface = r->surface,
        .flags = r->flags,
        .rate_hz = p->rs.rate_hz,
        .frames = n,
        .target_hpga_g = r->target_hpga_g,
        .target_k = r->target_k,
        .reduced = reduced,
        .hpga_g = r->hpga_ms2 * ms2_g,
        .vpga_g = r->vpga_ms2 * ms2_g,
        .k = r->k,
        .peak_disp_in = r->peak_disp_m * m_in,
        .peak_time_s = r->peak_disp_time_s,
        .acc_at_peak_g = r->acc_at_peak_ms2 * ms2_g,
        .residual_in = r->residual_disp_m * m_in,
        .mu_d = r->mu_d,
        .mu_d_scatter = r->mu_d_scatter,
        .slide_time_s = r->slide_time_s,
        .pre_event_s = r->pre_event_s,
        .model_mu_d = p->model ? mu : NAN,
        .model_peak_in = p->model
                             ? r->model[what && !strcmp(what, "identified") ? SL_MODEL_IDENTIFIED
                                                                            : SL_MODEL_FRICTION]
                                       .peak_disp_m *
                                   m_in
                             : NAN,
        .model_what = what,
        .ch = p->ch,
        .nchan = nc,
        .plot = {title, p->t, n, p->pc, nc, p->disp, p->disp ? p->model : NULL, mlabel},
    };
    return sl_report_quicklook_write(path, &q, err);
}

int sl_lab_quicklook(struct sl_store *st, int64_t run_id, const char *path, struct sl_err *err)
{
    struct parts p;
    memset(&p, 0, sizeof p);
    int rc = assemble(st, run_id, path, &p, err);
    parts_free(&p);
    return rc;
}

int sl_lab_quicklook_refresh(struct sl_store *st, int64_t run_id, const char *file,
                             struct sl_err *err)
{
    if (!file || !*file)
        return 0;
    char *ql = sl_lab_quicklook_path(file);
    if (!ql)
        return sl_err_set(err, "out of memory");
    int rc = 0;
    if (access(ql, F_OK) == 0) {
        rc = sl_lab_quicklook(st, run_id, ql, err) < 0 ? -1 : 1;
        if (rc < 0) {
            unlink(ql);
            sl_err_set(err, "run %lld: its quick look %s was not rewritten (removed): %s",
                       (long long)run_id, ql, err->msg);
        }
    }
    free(ql);
    return rc;
}
