/* compare.c — experiment beside model (see compare.h). */
#include "compare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lab/runmodel.h"
#include "model/paper.h"
#include "store/campaigns.h"
#include "store/runs.h"
#include "store/store.h"

/* the campaign's mu_d: one unless asked for */
static int campaign_mu_d(struct sl_store *st, int64_t id, double *mu, struct sl_err *err)
{
    double *mus;
    size_t nm;
    if (sl_store_campaign_mu_d(st, id, &mus, &nm, err) < 0)
        return -1;
    if (nm)
        *mu = mus[nm - 1];
    free(mus);
    if (nm > 1)
        return sl_err_set(err, "campaign %lld has %zu values of mu_d: choose one with --mu-d",
                          (long long)id, nm);
    if (nm == 0)
        return sl_err_set(err, "campaign %lld has no predictions", (long long)id);
    return 0;
}

static int wanted(double t, const double *thr, size_t nthr)
{
    if (!thr)
        return 1;
    for (size_t i = 0; i < nthr; i++)
        if (fabs(thr[i] - t) < SL_GRID_EPS)
            return 1;
    return 0;
}

/* a grid value as cells are matched: to 9 decimals, as the views do */
static double grid9(double x)
{
    return round(x * 1e9) / 1e9;
}

int sl_lab_stripes_experiment(const struct sl_lab_compare *c, double k, double threshold_in,
                              struct sl_stripes *out, struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    size_t n = c->ncells, m = 0;
    out->hpga_g = malloc((n ? n : 1) * sizeof *out->hpga_g);
    out->n = malloc((n ? n : 1) * sizeof *out->n);
    out->n_exceed = malloc((n ? n : 1) * sizeof *out->n_exceed);
    if (!out->hpga_g || !out->n || !out->n_exceed) {
        sl_stripes_free(out);
        return sl_err_set(err, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        const struct sl_cell_compare *x = &c->cells[i];
        if (x->n_runs > 0 && fabs(x->k - k) < SL_GRID_EPS &&
            fabs(x->threshold_in - threshold_in) < SL_GRID_EPS) {
            out->hpga_g[m] = x->hpga_g;
            out->n[m] = x->n_runs;
            out->n_exceed[m] = x->exp_n_exceed;
            m++;
        }
    }
    out->m = m;
    return 0;
}

/* per k and threshold: the experiment's stripes (the cells that have runs)
 * and the model's over its whole HPGA grid, each fitted */
static int fits(struct sl_store *st, struct sl_lab_compare *c, int boot, struct sl_err *err)
{
    size_t n = c->ncells;
    const struct sl_cell_compare *r = c->cells;
    c->fits = calloc(n ? n : 1, sizeof *c->fits);
    if (!c->fits)
        return sl_err_set(err, "out of memory");
    for (size_t a = 0; a < n; a++) {
        int first = 1;
        for (size_t b = 0; b < a && first; b++)
            if (r[b].k == r[a].k && r[b].threshold_in == r[a].threshold_in)
                first = 0;
        if (!first)
            continue;
        struct sl_report_fit *f = &c->fits[c->nfits];
        *f = (struct sl_report_fit){.k = r[a].k, .threshold_in = r[a].threshold_in};
        struct sl_stripes se, ms;
        if (sl_lab_stripes_experiment(c, r[a].k, r[a].threshold_in, &se, err) < 0)
            return -1;
        f->have_experiment = se.m > 0;
        int rc = se.m ? sl_fragility_fit_boot(se.hpga_g, se.n, se.n_exceed, se.m, boot,
                                              SL_FIT_SEED_EXPERIMENT, &f->experiment, err)
                      : 0;
        if (rc < 0 || sl_store_stripes_model(st, c->campaign_id, c->mu_d, r[a].k, r[a].threshold_in,
                                             &ms, err) < 0) {
            sl_stripes_free(&se);
            return -1;
        }
        f->have_model = ms.m > 0;
        if (ms.m && sl_fragility_fit_boot(ms.hpga_g, ms.n, ms.n_exceed, ms.m, boot,
                                          SL_FIT_SEED_MODEL, &f->model, err) < 0)
            rc = -1;
        if (rc == 0 && se.m && ms.m &&
            sl_fragility_lr_test(se.hpga_g, se.n, se.n_exceed, se.m, ms.hpga_g, ms.n, ms.n_exceed,
                                 ms.m, &f->shared, err) < 0)
            rc = -1;
        sl_stripes_free(&se);
        sl_stripes_free(&ms);
        if (rc < 0)
            return -1;
        c->nfits++;
    }
    return 0;
}

/* the runs of one cell (target HPGA and k), and why the others in it do
 * not count (each reason with its count, at most one per kind of reason) */
enum { MAX_REASONS = 12 };
struct bin {
    double hpga_g, k;
    size_t n;                 /* runs that count */
    double sum_peak, sum_acc; /* over them */
    size_t n_acc;
    size_t n_excluded;
    struct {
        const char *reason;
        int n;
    } why[MAX_REASONS];
    size_t nwhy;
    size_t first; /* where its runs start in the sorted list */
};

static void tally(struct bin *b, const char *reason)
{
    b->n_excluded++;
    size_t i = 0;
    while (i < b->nwhy && strcmp(b->why[i].reason, reason))
        i++;
    if (i == MAX_REASONS)
        i--; /* the view has fewer kinds of reason than this */
    if (i == b->nwhy)
        b->why[b->nwhy++].reason = reason;
    b->why[i].n++;
}

/* "aborted 1, stopped 2" */
static void reasons(const struct bin *b, char *buf, size_t len)
{
    size_t at = 0;
    buf[0] = 0;
    for (size_t i = 0; i < b->nwhy && at < len; i++)
        at += (size_t)snprintf(buf + at, len - at, "%s%s %d", i ? ", " : "", b->why[i].reason,
                               b->why[i].n);
}

static int by_cell(const void *pa, const void *pb)
{
    const struct sl_run_count *a = pa, *b = pb;
    double ka = grid9(a->target_k), kb = grid9(b->target_k);
    double ha = grid9(a->target_hpga_g), hb = grid9(b->target_hpga_g);
    if (ka != kb)
        return ka < kb ? -1 : 1;
    if (ha != hb)
        return ha < hb ? -1 : 1;
    return a->run_id < b->run_id ? -1 : a->run_id > b->run_id;
}

static int counts(const struct sl_run_count *r, const struct sl_lab_count_rule *rule)
{
    return !*r->hard_reason && (!*r->flag_reason || rule->include_flagged);
}

/* the model's cells at mu_d, checked */
static int model_cells(struct sl_store *st, int64_t id, double mu_d, struct sl_cell_model **cm,
                       size_t *ncm, struct sl_err *err)
{
    struct sl_cell_model *all;
    size_t nall, m = 0;
    if (sl_store_cells_model(st, id, &all, &nall, err) < 0)
        return -1;
    for (size_t i = 0; i < nall; i++) {
        if (fabs(all[i].mu_d - mu_d) > SL_GRID_EPS)
            continue;
        if (!(all[i].n > 0 && all[i].p_exceed >= 0 && all[i].p_exceed <= 1)) {
            sl_err_set(err,
                       "%s: campaign %lld is damaged: its cell at HPGA %g, k %g has %d "
                       "motions and P %g",
                       sl_store_path(st), (long long)id, all[i].hpga_g, all[i].k, all[i].n,
                       all[i].p_exceed);
            free(all);
            return -1;
        }
        all[m++] = all[i];
    }
    *cm = all;
    *ncm = m;
    return 0;
}

static const struct sl_cell_model *model_at(const struct sl_cell_model *cm, size_t n, double h,
                                            double k, double t)
{
    for (size_t i = 0; i < n; i++)
        if (grid9(cm[i].hpga_g) == grid9(h) && grid9(cm[i].k) == grid9(k) &&
            cm[i].threshold_in == t)
            return &cm[i];
    return NULL;
}

/* the cells: each bin of runs at each of the campaign's thresholds wanted */
static int cells(const struct sl_run_count *runs, const struct bin *bins, size_t nb,
                 const struct sl_cell_model *cm, size_t ncm, const double *thr, size_t nthr,
                 const struct sl_lab_count_rule *rule, struct sl_lab_compare *c, struct sl_err *err)
{
    double *ts = malloc((ncm ? ncm : 1) * sizeof *ts);
    size_t nt = 0;
    if (!ts)
        return sl_err_set(err, "out of memory");
    for (size_t i = 0; i < ncm; i++) {
        size_t j = 0;
        while (j < nt && ts[j] != cm[i].threshold_in)
            j++;
        if (j == nt && wanted(cm[i].threshold_in, thr, nthr))
            ts[nt++] = cm[i].threshold_in;
    }
    for (size_t i = 1; i < nt; i++) /* ascending */
        for (size_t j = i; j > 0 && ts[j - 1] > ts[j]; j--) {
            double t = ts[j];
            ts[j] = ts[j - 1];
            ts[j - 1] = t;
        }
    c->cells = malloc((nb * nt > 0 ? nb * nt : 1) * sizeof *c->cells);
    if (!c->cells) {
        free(ts);
        return sl_err_set(err, "out of memory");
    }
    for (size_t b = 0; b < nb; b++) {
        const struct bin *x = &bins[b];
        for (size_t t = 0; t < nt; t++) {
            struct sl_cell_compare *o = &c->cells[c->ncells++];
            *o = (struct sl_cell_compare){.hpga_g = x->hpga_g,
                                          .k = x->k,
                                          .threshold_in = ts[t],
                                          .n_runs = (int)x->n,
                                          .n_excluded = (int)x->n_excluded,
                                          .exp_mean_peak_disp_in = NAN,
                                          .exp_mean_acc_at_peak_g = NAN,
                                          .exp_p = NAN,
                                          .model_mean_peak_disp_in = NAN,
                                          .model_mean_acc_at_peak_g = NAN,
                                          .model_p = NAN,
                                          .model_se_mean_peak_disp_in = NAN,
                                          .model_se_p = NAN,
                                          .model_p05_peak_disp_in = NAN,
                                          .model_p95_peak_disp_in = NAN};
            reasons(x, o->excluded, sizeof o->excluded);
            if (x->n) {
                int z = 0;
                for (size_t i = x->first; i < x->first + x->n + x->n_excluded; i++)
                    if (counts(&runs[i], rule) && runs[i].peak_disp_in > ts[t])
                        z++;
                o->exp_n_exceed = z;
                o->exp_p = (double)z / (double)x->n;
                o->exp_mean_peak_disp_in = x->sum_peak / (double)x->n;
                if (x->n_acc)
                    o->exp_mean_acc_at_peak_g = x->sum_acc / (double)x->n_acc;
            }
            const struct sl_cell_model *m = model_at(cm, ncm, x->hpga_g, x->k, ts[t]);
            if (m) {
                o->has_model = 1;
                o->model_n = m->n;
                o->model_p = m->p_exceed;
                o->model_mean_peak_disp_in = m->mean_peak_disp_in;
                o->model_mean_acc_at_peak_g = m->mean_acc_at_peak_g;
                o->model_se_mean_peak_disp_in = m->se_mean_peak_disp_in;
                o->model_se_p = m->se_p;
                o->model_p05_peak_disp_in = m->p05_peak_disp_in;
                o->model_p95_peak_disp_in = m->p95_peak_disp_in;
            }
        }
    }
    free(ts);
    return 0;
}

int sl_lab_compare(struct sl_store *st, int64_t campaign_id, const double *mu_d,
                   const double *thresholds_in, size_t nthr, int boot,
                   const struct sl_lab_count_rule *rule, struct sl_lab_compare *c,
                   struct sl_err *err)
{
    static const struct sl_lab_count_rule by_default = {NULL, 0};
    if (!rule)
        rule = &by_default;
    memset(c, 0, sizeof *c);
    c->campaign_id = campaign_id;
    if (mu_d)
        c->mu_d = *mu_d;
    else if (campaign_mu_d(st, campaign_id, &c->mu_d, err) < 0)
        return -1;
    struct sl_cell_model *cm = NULL;
    struct sl_run_count *runs = NULL;
    struct bin *bins = NULL;
    size_t ncm = 0, nr = 0, nb = 0;
    int rc = -1;
    if (model_cells(st, campaign_id, c->mu_d, &cm, &ncm, err) < 0 ||
        sl_store_run_counts(st, rule->surface, &runs, &nr, err) < 0)
        goto out;
    /* the runs with targets first, by cell; the others are in no cell */
    size_t nt = 0;
    for (size_t i = 0; i < nr; i++)
        if (!isnan(runs[i].target_hpga_g) && !isnan(runs[i].target_k)) {
            struct sl_run_count r = runs[i];
            runs[i] = runs[nt];
            runs[nt++] = r;
        }
    c->n_untargeted = nr - nt;
    qsort(runs, nt, sizeof *runs, by_cell);
    if (!(bins = calloc(nt ? nt : 1, sizeof *bins))) {
        sl_err_set(err, "out of memory");
        goto out;
    }
    int64_t surfaces[8];
    for (size_t i = 0; i < nt; i++) {
        const struct sl_run_count *r = &runs[i];
        /* a cell is its targets to 9 decimals, named by its first run's */
        double h = grid9(r->target_hpga_g), k = grid9(r->target_k);
        if (nb == 0 || grid9(bins[nb - 1].hpga_g) != h || grid9(bins[nb - 1].k) != k)
            bins[nb++] = (struct bin){.hpga_g = r->target_hpga_g, .k = r->target_k, .first = i};
        struct bin *b = &bins[nb - 1];
        if (!counts(r, rule)) {
            tally(b, *r->hard_reason ? r->hard_reason : r->flag_reason);
            continue;
        }
        b->n++;
        b->sum_peak += r->peak_disp_in;
        if (!isnan(r->acc_at_peak_g)) {
            b->sum_acc += r->acc_at_peak_g;
            b->n_acc++;
        }
        size_t s = 0;
        while (s < c->n_surfaces && s < 8 && surfaces[s] != r->surface_id)
            s++;
        if (s == c->n_surfaces) {
            if (s < 8)
                surfaces[s] = r->surface_id;
            c->n_surfaces++;
        }
    }
    if (cells(runs, bins, nb, cm, ncm, thresholds_in, nthr, rule, c, err) < 0)
        goto out;
    size_t matched = 0;
    for (size_t i = 0; i < c->ncells; i++)
        matched += c->cells[i].has_model && c->cells[i].n_runs > 0;
    if (matched == 0) {
        sl_err_set(err,
                   "no cell has both runs that count and predictions (campaign %lld, mu_d %g): "
                   "are the runs' target HPGA and k on the campaign's grid? ('shakelab runs' "
                   "says why a run does not count)",
                   (long long)campaign_id, c->mu_d);
        goto out;
    }
    if (boot >= 0 && fits(st, c, boot, err) < 0)
        goto out;
    rc = 0;
out:
    free(cm);
    free(runs);
    free(bins);
    if (rc < 0)
        sl_lab_compare_free(c);
    return rc;
}

void sl_lab_compare_free(struct sl_lab_compare *c)
{
    free(c->cells);
    free(c->fits);
    memset(c, 0, sizeof *c);
}

static int cell_order(const void *a, const void *b)
{
    const struct sl_cell_ratio *x = a, *y = b;
    if (x->k != y->k)
        return x->k < y->k ? -1 : 1;
    return x->hpga_g < y->hpga_g ? -1 : x->hpga_g > y->hpga_g;
}

int sl_lab_cell_ratios(const struct sl_run_vs_model *runs, size_t n, struct sl_cell_ratio **cells,
                       size_t *ncells, struct sl_err *err)
{
    *cells = NULL;
    *ncells = 0;
    struct sl_cell_ratio *c = malloc((n ? n : 1) * sizeof *c);
    if (!c)
        return sl_err_set(err, "out of memory");
    size_t nc = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = 0;
        while (j < nc && !(c[j].hpga_g == runs[i].target_hpga_g && c[j].k == runs[i].target_k))
            j++;
        if (j == nc)
            c[nc++] =
                (struct sl_cell_ratio){.hpga_g = runs[i].target_hpga_g, .k = runs[i].target_k};
    }
    qsort(c, nc, sizeof *c, cell_order);
    for (size_t j = 0; j < nc; j++) {
        struct sl_cell_ratio *x = &c[j];
        double sum_p = 0, sum_m[2] = {0, 0}, sum[2] = {0, 0};
        int nm[2] = {0, 0};
        for (size_t i = 0; i < n; i++) {
            const struct sl_run_vs_model *r = &runs[i];
            if (r->target_hpga_g != x->hpga_g || r->target_k != x->k)
                continue;
            x->n_runs++;
            sum_p += r->peak_disp_in;
            for (int m = 0; m < 2; m++) {
                if (!isnan(r->model_peak_disp_in[m])) {
                    sum_m[m] += r->model_peak_disp_in[m];
                    nm[m]++;
                }
                if (!isnan(r->ratio[m])) {
                    sum[m] += r->ratio[m];
                    x->n_ratio[m]++;
                }
            }
        }
        x->exp_mean_peak_disp_in = sum_p / x->n_runs;
        for (int m = 0; m < 2; m++) {
            /* the model's mean over the same runs as the experiment's, or none */
            x->model_mean_peak_disp_in[m] = nm[m] == x->n_runs ? sum_m[m] / nm[m] : NAN;
            int k = x->n_ratio[m];
            x->mean_ratio[m] = k ? sum[m] / k : NAN;
            double ss = 0;
            for (size_t i = 0; i < n && k > 1; i++)
                if (runs[i].target_hpga_g == x->hpga_g && runs[i].target_k == x->k &&
                    !isnan(runs[i].ratio[m]))
                    ss += (runs[i].ratio[m] - x->mean_ratio[m]) *
                          (runs[i].ratio[m] - x->mean_ratio[m]);
            x->sd_ratio[m] = k > 1 ? sqrt(ss / (k - 1)) : NAN;
        }
    }
    *cells = c;
    *ncells = nc;
    return 0;
}

int sl_lab_compare_runs(struct sl_store *st, const struct sl_lab_count_rule *rule,
                        struct sl_lab_per_run *out, struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    static const struct sl_lab_count_rule every = {NULL, 0};
    if (!rule)
        rule = &every;
    if (sl_store_run_compare(st, rule->surface, rule->include_flagged, &out->runs, &out->nruns,
                             err) < 0)
        return -1;
    /* each surface's friction-test mu_d now, against the one each run's
     * model was solved at */
    for (size_t i = 0; i < out->nruns; i++) {
        struct sl_run_vs_model *r = &out->runs[i];
        if (!*r->vertical) {
            out->n_unsolved++;
            continue;
        }
        struct sl_lab_friction_mu f;
        if (sl_lab_friction_mu(st, r->surface, &f, err) < 0) {
            sl_lab_per_run_free(out);
            return -1;
        }
        if (!isnan(f.mu_d) && !(r->mu_d_friction == f.mu_d)) {
            out->n_stale++;
            r->model_peak_disp_in[0] = r->model_acc_at_peak_g[0] = r->ratio[0] = NAN;
        }
    }
    if (sl_lab_cell_ratios(out->runs, out->nruns, &out->cells, &out->ncells, err) < 0) {
        sl_lab_per_run_free(out);
        return -1;
    }
    return 0;
}

void sl_lab_per_run_free(struct sl_lab_per_run *p)
{
    free(p->runs);
    free(p->cells);
    memset(p, 0, sizeof *p);
}

void sl_cell_explain_shares(struct sl_cell_explain *x)
{
    double d = x->exp_mean_peak_disp_in - x->model_campaign_in;
    x->share_input = x->share_friction = x->share_left = NAN;
    if (!(fabs(d) >= 0.01) || isnan(x->model_input_friction_in) ||
        isnan(x->model_input_identified_in))
        return;
    x->share_input = (x->model_input_friction_in - x->model_campaign_in) / d;
    x->share_friction = (x->model_input_identified_in - x->model_input_friction_in) / d;
    x->share_left = (x->exp_mean_peak_disp_in - x->model_input_identified_in) / d;
}

int sl_lab_explain(struct sl_store *st, int64_t campaign_id, const double *mu_d,
                   const struct sl_lab_count_rule *rule, struct sl_cell_explain **cells,
                   size_t *ncells, double *mu_d_used, size_t *n_stale, struct sl_err *err)
{
    *cells = NULL;
    *ncells = 0;
    struct sl_lab_compare cmp;
    if (sl_lab_compare(st, campaign_id, mu_d, NULL, 0, -1, rule, &cmp, err) < 0)
        return -1;
    struct sl_lab_per_run pr;
    if (sl_lab_compare_runs(st, rule, &pr, err) < 0) {
        sl_lab_compare_free(&cmp);
        return -1;
    }
    *mu_d_used = cmp.mu_d;
    *n_stale = pr.n_stale;
    struct sl_cell_explain *x = calloc(pr.ncells ? pr.ncells : 1, sizeof *x);
    if (!x) {
        sl_lab_per_run_free(&pr);
        sl_lab_compare_free(&cmp);
        return sl_err_set(err, "out of memory");
    }
    for (size_t j = 0; j < pr.ncells; j++) {
        const struct sl_cell_ratio *c = &pr.cells[j];
        struct sl_cell_explain *e = &x[j];
        *e = (struct sl_cell_explain){.hpga_g = c->hpga_g,
                                      .k = c->k,
                                      .n_runs = c->n_runs,
                                      .exp_mean_peak_disp_in = c->exp_mean_peak_disp_in,
                                      .model_campaign_in = NAN,
                                      .model_input_friction_in = c->model_mean_peak_disp_in[0]};
        for (size_t i = 0; i < cmp.ncells; i++)
            if (cmp.cells[i].has_model && fabs(cmp.cells[i].hpga_g - c->hpga_g) < SL_GRID_EPS &&
                fabs(cmp.cells[i].k - c->k) < SL_GRID_EPS) {
                e->model_campaign_in = cmp.cells[i].model_mean_peak_disp_in;
                break;
            }
        /* the runs' own mu_d where they have one, else the friction tests' */
        double s = 0;
        int m = 0;
        for (size_t i = 0; i < pr.nruns; i++) {
            const struct sl_run_vs_model *r = &pr.runs[i];
            if (r->target_hpga_g != c->hpga_g || r->target_k != c->k)
                continue;
            int own = !isnan(r->model_peak_disp_in[1]);
            e->n_own_mu_d += own;
            s += own ? r->model_peak_disp_in[1] : r->model_peak_disp_in[0];
            m++;
        }
        e->model_input_identified_in = m ? s / m : NAN; /* NAN with a friction model missing */
        sl_cell_explain_shares(e);
    }
    *cells = x;
    *ncells = pr.ncells;
    sl_lab_per_run_free(&pr);
    sl_lab_compare_free(&cmp);
    return 0;
}
