/* compare.c — experiment beside model (see compare.h). */
#include "compare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/paper.h"
#include "store/campaigns.h"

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

/* per k and threshold: the experiment's stripes (the cells that have runs)
 * and the model's over its whole HPGA grid, each fitted */
static int fits(struct sl_store *st, struct sl_lab_compare *c, int boot, struct sl_err *err)
{
    size_t n = c->ncells;
    const struct sl_cell_compare *r = c->cells;
    double *x = malloc((n ? n : 1) * sizeof *x);
    int *nn = malloc((n ? n : 1) * sizeof *nn), *zz = malloc((n ? n : 1) * sizeof *zz);
    c->fits = calloc(n ? n : 1, sizeof *c->fits);
    int rc = x && nn && zz && c->fits ? 0 : sl_err_set(err, "out of memory");
    for (size_t i = 0; i < n && rc == 0;) {
        size_t j = i;
        while (j < n && r[j].k == r[i].k)
            j++;
        for (size_t a = i; a < j && rc == 0; a++) {
            int first = 1;
            for (size_t b = i; b < a; b++)
                if (r[b].threshold_in == r[a].threshold_in)
                    first = 0;
            if (!first)
                continue;
            size_t m = 0;
            for (size_t b = i; b < j; b++)
                if (r[b].threshold_in == r[a].threshold_in) {
                    x[m] = r[b].hpga_g;
                    nn[m] = r[b].n_runs;
                    zz[m] = r[b].exp_n_exceed;
                    m++;
                }
            struct sl_report_fit *f = &c->fits[c->nfits];
            *f = (struct sl_report_fit){.k = r[a].k, .threshold_in = r[a].threshold_in};
            if (sl_fragility_fit_boot(x, nn, zz, m, boot, SL_FIT_SEED_EXPERIMENT, &f->experiment,
                                      err) < 0) {
                rc = -1;
                break;
            }
            struct sl_stripes ms;
            if (sl_store_stripes_model(st, c->campaign_id, c->mu_d, r[a].k, r[a].threshold_in, &ms,
                                       err) < 0) {
                rc = -1;
                break;
            }
            f->have_model = ms.m > 0;
            if (ms.m && sl_fragility_fit_boot(ms.hpga_g, ms.n, ms.n_exceed, ms.m, boot,
                                              SL_FIT_SEED_MODEL, &f->model, err) < 0)
                rc = -1;
            sl_stripes_free(&ms);
            c->nfits++;
        }
        i = j;
    }
    free(x);
    free(nn);
    free(zz);
    return rc;
}

int sl_lab_compare(struct sl_store *st, int64_t campaign_id, const double *mu_d,
                   const double *thresholds_in, size_t nthr, int boot, struct sl_lab_compare *c,
                   struct sl_err *err)
{
    memset(c, 0, sizeof *c);
    c->campaign_id = campaign_id;
    if (mu_d)
        c->mu_d = *mu_d;
    else if (campaign_mu_d(st, campaign_id, &c->mu_d, err) < 0)
        return -1;
    struct sl_cell_compare *all;
    size_t nall;
    if (sl_store_cells_compare(st, campaign_id, c->mu_d, &all, &nall, err) < 0)
        return -1;
    size_t n = 0;
    for (size_t i = 0; i < nall; i++)
        if (wanted(all[i].threshold_in, thresholds_in, nthr))
            all[n++] = all[i];
    c->cells = all;
    c->ncells = n;
    if (n == 0) {
        sl_err_set(err,
                   "no cell has both runs and predictions (campaign %lld, mu_d %g): are the "
                   "runs' target HPGA and k on the campaign's grid?",
                   (long long)campaign_id, c->mu_d);
        sl_lab_compare_free(c);
        return -1;
    }
    if (boot >= 0 && fits(st, c, boot, err) < 0) {
        sl_lab_compare_free(c);
        return -1;
    }
    return 0;
}

void sl_lab_compare_free(struct sl_lab_compare *c)
{
    free(c->cells);
    free(c->fits);
    memset(c, 0, sizeof *c);
}
