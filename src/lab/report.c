/* report.c — a campaign's report, assembled (see report.h). */
#include "report.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "lab/compare.h"
#include "lab/plan.h"
#include "lab/quicklook.h"
#include "lab/runfile.h"
#include "lab/runs.h"
#include "model/nehrp.h"
#include "model/paper.h"
#include "model/spectrum.h"
#include "model/units.h"
#include "report/html.h"
#include "store/campaigns.h"
#include "store/motions.h"
#include "store/runs.h"
#include "store/plans.h"
#include "store/store.h"

/* the figures' choices: the report's thresholds of Figs 3.25-3.26, its k of
 * Figs 3.16-3.20, a record each, bootstrap samples per fit, and the
 * spectrum's periods */
static const double figure_thresholds_in[] = {1.0, 2.0};
#define HISTORY_K (1.0 / 3.0)
#define HISTORY_RUNS 5
#define FIGURE_BOOT 200
enum { SPECTRUM_PERIODS = 40 };
#define SPECTRUM_T0_S 0.05
#define SPECTRUM_T1_S 2.5

struct assembly {
    struct sl_campaign_info ci;
    struct sl_lab_compare cmp;
    struct sl_report_fragility frag[2 * 8];
    size_t nfrag;
    struct sl_report_history hist[HISTORY_RUNS];
    struct sl_run_ref *runs;
    size_t nhist, nruns;
    double *spec; /* periods, mean, target */
    struct sl_report_spectrum spectrum;
    int has_spectrum;
    struct sl_plan_summary *plan_list;
    struct sl_report_plan *plans;
    size_t nplans;
    struct sl_cell_explain *explain;
    size_t nexplain;
    struct sl_run_row *rows; /* every run, and those of the surface listed */
    size_t nrows, nlisted;
    struct sl_report_run *listed;
};

static void assembly_free(struct assembly *a)
{
    for (size_t i = 0; i < a->nplans; i++)
        free((void *)a->plans[i].cells);
    free(a->plans);
    sl_plan_summaries_free(a->plan_list, a->nplans);
    sl_campaign_info_free(&a->ci);
    sl_lab_compare_free(&a->cmp);
    free(a->explain);
    for (size_t i = 0; i < a->nlisted; i++)
        free((char *)a->listed[i].quicklook_href);
    free(a->listed);
    sl_run_rows_free(a->rows, a->nrows);
    for (size_t i = 0; i < a->nfrag; i++) {
        sl_stripes_free(&a->frag[i].experiment);
        sl_stripes_free(&a->frag[i].model);
    }
    for (size_t i = 0; i < a->nhist; i++)
        free((double *)a->hist[i].t_s);
    sl_run_refs_free(a->runs, a->nruns);
    free(a->spec);
}

static int fragility(struct sl_store *st, struct assembly *a, double k, double thr,
                     struct sl_err *err)
{
    if (a->nfrag == sizeof a->frag / sizeof a->frag[0])
        return sl_err_set(err, "the report has room for %zu fragility figures", a->nfrag);
    struct sl_report_fragility *f = &a->frag[a->nfrag];
    *f = (struct sl_report_fragility){
        .k = k,
        .threshold_in = thr,
        .fit_experiment = {.theta = NAN, .beta = NAN},
        .fit_model = {.theta = NAN, .beta = NAN},
    };
    if (sl_lab_stripes_experiment(&a->cmp, k, thr, &f->experiment, err) < 0)
        return -1;
    a->nfrag++;
    if (sl_store_stripes_model(st, a->ci.campaign_id, a->ci.mu_d[0], k, thr, &f->model, err) < 0)
        return -1;
    const struct sl_stripes *se = &f->experiment, *sm = &f->model;
    if (se->m && sl_fragility_fit_boot(se->hpga_g, se->n, se->n_exceed, se->m, FIGURE_BOOT,
                                       SL_FIT_SEED_EXPERIMENT, &f->fit_experiment, err) < 0)
        return -1;
    /* the band where the figure draws: to the last level and a little beyond */
    double x1 = 0.8;
    for (size_t i = 0; i < sm->m; i++)
        x1 = fmax(x1, sm->hpga_g[i] + 0.05);
    f->nband = sm->m ? SL_REPORT_BAND : 0;
    for (size_t i = 0; i < f->nband; i++)
        f->band_x[i] = 0.01 + (x1 - 0.01) * (double)i / (SL_REPORT_BAND - 1);
    if (sm->m && sl_fragility_fit_band(sm->hpga_g, sm->n, sm->n_exceed, sm->m, FIGURE_BOOT,
                                       SL_FIT_SEED_MODEL, &f->fit_model, f->band_x, f->nband,
                                       f->band_lo, f->band_hi, err) < 0)
        return -1;
    return 0;
}

/* table and block acceleration (g) and the LVDT from its first sample (in)
 * of a run that has the three */
static int history(struct sl_store *st, struct assembly *a, const struct sl_run_ref *run,
                   struct sl_err *err)
{
    struct sl_lab_series rs;
    if (sl_lab_series_load(st, run->run_id, &rs, err) < 0)
        return -1;
    const double *th = NULL, *bh = NULL, *lv = NULL;
    for (size_t c = 0; c < rs.nchan; c++) {
        if (rs.ch[c].role == SL_ROLE_TABLE_H && !th)
            th = rs.ch[c].x;
        if (rs.ch[c].role == SL_ROLE_BLOCK_H && !bh)
            bh = rs.ch[c].x;
        if (rs.ch[c].role == SL_ROLE_LVDT && !lv)
            lv = rs.ch[c].x;
    }
    int rc = 0;
    double *t = th && bh && lv && rs.n > 1 ? malloc(rs.n * 4 * sizeof *t) : NULL;
    if (t) {
        double *ag = t + rs.n, *ab = ag + rs.n, *x = ab + rs.n;
        for (size_t i = 0; i < rs.n; i++) {
            t[i] = i / rs.rate_hz;
            ag[i] = th[i] / SL_G;
            ab[i] = bh[i] / SL_G;
            x[i] = (lv[i] - lv[0]) / SL_M_PER_IN;
        }
        struct sl_run_row row;
        int found = sl_lab_run_row(st, run->run_id, &row, err);
        if (found < 0) {
            free(t);
            sl_lab_series_free(&rs);
            return -1;
        }
        double mu = found && !isnan(row.mu_d) ? row.mu_d : found ? row.mu_d_friction : NAN;
        a->hist[a->nhist++] =
            (struct sl_report_history){run->run_id,
                                       run->record_name,
                                       rs.n,
                                       t,
                                       ag,
                                       ab,
                                       x,
                                       found ? row.hpga_ms2 / SL_G : NAN,
                                       found ? row.k : NAN,
                                       mu,
                                       found && !isnan(row.mu_d) ? "identified" : "friction tests"};
        if (found)
            sl_run_row_free(&row);
    } else if (th && bh && lv && rs.n > 1) {
        rc = sl_err_set(err, "out of memory");
    }
    sl_lab_series_free(&rs);
    return rc;
}

/* the mean spectrum of the set's motions (each scaled to 1 g) and the
 * NEHRP target it was generated against; none for an imported set */
static int spectrum(struct sl_store *st, struct assembly *a, struct sl_err *err)
{
    struct sl_motion_list ml;
    if (sl_store_motions_load(st, a->ci.set_id, &ml, err) < 0 || !ml.count)
        return 0;
    enum { NP = SPECTRUM_PERIODS };
    double *T = a->spec = calloc(3 * NP, sizeof *a->spec), psa[NP];
    int rc = T ? 0 : sl_err_set(err, "out of memory");
    double *mean = T + NP, *target = mean + NP;
    for (int i = 0; rc == 0 && i < NP; i++)
        T[i] = SPECTRUM_T0_S * pow(SPECTRUM_T1_S / SPECTRUM_T0_S, i / (NP - 1.0));
    for (size_t m = 0; m < ml.count && rc == 0; m++) {
        if (sl_response_spectrum(ml.m[m].acc_ms2, ml.m[m].n, ml.m[m].dt_s, T, NP, 0.05, 0.0, psa,
                                 NULL, err) < 0)
            rc = -1;
        for (int i = 0; rc == 0 && i < NP; i++)
            mean[i] += psa[i] / SL_G / ml.count;
    }
    char site;
    double ss, s1;
    struct sl_nehrp d;
    int found = rc == 0 ? sl_store_set_target(st, a->ci.set_id, &site, &ss, &s1, err) : 0;
    if (found < 0)
        rc = -1;
    if (found == 1 && sl_nehrp_init(&d, site, ss, s1, err) == 0) {
        for (int i = 0; i < NP; i++)
            target[i] = sl_nehrp_sa_g(&d, T[i]);
        a->spectrum = (struct sl_report_spectrum){NP, ml.count, T, mean, target, d.site};
        a->has_spectrum = 1;
    }
    sl_motion_list_free(&ml);
    return rc;
}

/* each run plan's progress, its records together per HPGA/k cell */
static int plans(struct sl_store *st, struct assembly *a, struct sl_err *err)
{
    size_t n;
    if (sl_store_plans_list(st, &a->plan_list, &n, err) < 0)
        return -1;
    if (n && !(a->plans = calloc(n, sizeof *a->plans)))
        return sl_plan_summaries_free(a->plan_list, n), a->plan_list = NULL,
                                                        sl_err_set(err, "out of memory");
    a->nplans = n;
    for (size_t i = 0; i < n; i++) {
        struct sl_lab_plan_status ps;
        if (sl_lab_plan_status(st, a->plan_list[i].name, &ps, err) < 0)
            return -1;
        struct sl_report_plan_cell *cells = calloc(ps.ncells ? ps.ncells : 1, sizeof *cells);
        size_t nc = 0;
        for (size_t c = 0; cells && c < ps.ncells; c++) {
            const struct sl_lab_plan_cell_status *x = &ps.cell[c];
            size_t j = 0;
            while (j < nc && !(cells[j].hpga_g == x->hpga_g && cells[j].k == x->k))
                j++;
            if (j == nc)
                cells[nc++] = (struct sl_report_plan_cell){.hpga_g = x->hpga_g, .k = x->k};
            cells[j].planned += x->planned;
            cells[j].recorded += x->recorded;
            cells[j].accepted += x->accepted;
            cells[j].flagged += x->flagged;
            cells[j].to_repeat += x->to_repeat;
        }
        sl_lab_plan_status_free(&ps);
        if (!cells)
            return sl_err_set(err, "out of memory");
        a->plans[i] = (struct sl_report_plan){a->plan_list[i].name, cells, nc};
    }
    return 0;
}

/* file (absolute) as a path relative to the folder dir (absolute): "../"
 * for each of dir's components below the folders they share (malloc'd) */
static char *relative(const char *dir, const char *file)
{
    size_t common = 0, i = 0; /* where the shared folders end: a '/' */
    for (; dir[i] && dir[i] == file[i]; i++)
        if (dir[i] == '/')
            common = i;
    if (!dir[i] && file[i] == '/')
        common = i;
    size_t up = 0;
    for (const char *c = dir + common; *c; c++)
        up += *c == '/' && c[1];
    const char *rest = file + common + 1;
    char *out = malloc(3 * up + strlen(rest) + 1);
    if (!out)
        return NULL;
    char *w = out;
    for (size_t k = 0; k < up; k++, w += 3)
        memcpy(w, "../", 3);
    strcpy(w, rest);
    return out;
}

/* every run of the surface (all without one), its quick look linked where
 * one is beside its file */
static int runs(struct sl_store *st, const struct sl_lab_count_rule *rule, const char *path,
                struct assembly *a, struct sl_err *err)
{
    if (sl_store_runs_list(st, &a->rows, &a->nrows, err) < 0)
        return -1;
    if (!(a->listed = calloc(a->nrows ? a->nrows : 1, sizeof *a->listed)))
        return sl_err_set(err, "out of memory");
    /* the page's folder, absolute */
    char dir[PATH_MAX], *slash = strrchr(path, '/'), here[PATH_MAX];
    snprintf(here, sizeof here, "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
    if (!*here)
        snprintf(here, sizeof here, "/");
    int have_dir = realpath(here, dir) != NULL;
    for (size_t i = 0; i < a->nrows; i++) {
        const struct sl_run_row *r = &a->rows[i];
        if (rule && rule->surface && strcmp(rule->surface, r->surface))
            continue;
        struct sl_report_run *o = &a->listed[a->nlisted++];
        const char *why = *r->hard_reason                 ? r->hard_reason
                          : rule && rule->include_flagged ? ""
                                                          : r->flag_reason;
        *o = (struct sl_report_run){r->run_id,   r->record_name,
                                    r->status,   r->flags,
                                    why,         r->target_hpga_g,
                                    r->target_k, r->hpga_ms2 / SL_G,
                                    r->k,        r->peak_disp_m / SL_M_PER_IN,
                                    NULL};
        if (!*r->file_path || !have_dir)
            continue;
        char *ql = sl_lab_quicklook_path(r->file_path), *at = ql ? sl_store_resolve(st, ql) : NULL;
        char abs[PATH_MAX];
        if (at && access(at, R_OK) == 0 && realpath(at, abs))
            o->quicklook_href = relative(dir, abs);
        free(ql);
        free(at);
    }
    return 0;
}

static int assemble(struct sl_store *st, int64_t id, const struct sl_lab_count_rule *rule,
                    struct assembly *a, struct sl_err *err)
{
    int found = sl_store_campaign_get(st, id, &a->ci, err);
    if (found <= 0)
        return found < 0
                   ? -1
                   : sl_err_set(err, "%s: no campaign %lld", sl_store_path(st), (long long)id);
    if (!a->ci.nmu)
        return sl_err_set(err, "campaign %lld has no mu_d", (long long)id);
    if (sl_lab_compare(st, id, &a->ci.mu_d[0], NULL, 0, -1, rule, &a->cmp, err) < 0)
        return -1;
    double mu;
    size_t stale;
    if (sl_lab_explain(st, id, &a->ci.mu_d[0], rule, &a->explain, &a->nexplain, &mu, &stale, err) <
        0)
        return -1;
    for (size_t t = 0; t < sizeof figure_thresholds_in / sizeof figure_thresholds_in[0]; t++)
        for (size_t ik = 0; ik < sl_paper_nk; ik++)
            if (fragility(st, a, sl_paper_k[ik], figure_thresholds_in[t], err) < 0)
                return -1;
    if (sl_store_runs_strongest(st, HISTORY_K, HISTORY_RUNS, &a->runs, &a->nruns, err) < 0)
        return -1;
    for (size_t r = 0; r < a->nruns; r++)
        if (history(st, a, &a->runs[r], err) < 0)
            return -1;
    return spectrum(st, a, err) < 0 || plans(st, a, err) < 0 ? -1 : 0;
}

int sl_lab_report(struct sl_store *st, int64_t campaign_id, const struct sl_lab_count_rule *rule,
                  const char *path, struct sl_err *err)
{
    struct assembly a;
    memset(&a, 0, sizeof a);
    int rc = assemble(st, campaign_id, rule, &a, err);
    if (rc == 0)
        rc = runs(st, rule, path, &a, err);
    if (rc == 0) {
        const struct sl_campaign_info *ci = &a.ci;
        struct sl_report_page p = {
            .campaign = {.id = ci->campaign_id,
                         .name = ci->name,
                         .set_name = ci->set_name,
                         .mu_d_source = ci->mu_d_source,
                         .software_version = ci->software_version,
                         .mu_d = ci->mu_d[0],
                         .hpga_g = ci->hpga_g,
                         .k = ci->k,
                         .nh = ci->nh,
                         .nk = ci->nk,
                         .has_friction = ci->has_friction,
                         .friction_surface = ci->friction_surface,
                         .scale_source = ci->scale_source,
                         .friction = ci->friction},
            .cells = a.cmp.cells,
            .ncells = a.cmp.ncells,
            .fragility = a.frag,
            .nfragility = a.nfrag,
            .histories = a.hist,
            .nhistories = a.nhist,
            .spectrum = a.has_spectrum ? &a.spectrum : NULL,
            .plans = a.plans,
            .nplans = a.nplans,
            .explain = a.explain,
            .nexplain = a.nexplain,
            .runs = a.listed,
            .nruns = a.nlisted,
        };
        rc = sl_report_html_write(path, &p, err);
    }
    assembly_free(&a);
    return rc;
}
