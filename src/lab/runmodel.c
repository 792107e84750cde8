/* runmodel.c — the model at a run's achieved input (see runmodel.h). */
#include "runmodel.h"

#include <math.h>
#include <stdlib.h>

#include "model/paper.h"
#include "model/solver.h"
#include "model/units.h"
#include "store/friction.h"

int sl_lab_friction_mu(struct sl_store *st, const char *surface, struct sl_lab_friction_mu *f,
                       struct sl_err *err)
{
    f->mu_s = f->mu_d = NAN;
    if (!surface || !*surface)
        return 0;
    struct sl_surface_friction sf;
    int found = sl_store_surface_friction(st, surface, SL_PAPER_MU_D_OVER_MU_S, &sf, err);
    if (found == 1) {
        f->mu_s = sf.est.mu_s;
        f->mu_d = sf.est.mu_d;
    }
    sl_surface_friction_free(&sf);
    return found < 0 ? -1 : 0;
}

static int solve(const double *h, const double *v, size_t n, double dt, double mu_s, double mu_d,
                 struct sl_reduction_model *m)
{
    struct sl_slide_params p = {.mu_s = mu_s > mu_d ? mu_s : mu_d, .mu_d = mu_d, .g = SL_G};
    struct sl_slide_result res;
    if (sl_slide_xy(h, v, n, dt, &p, &res, NULL, NULL) < 0)
        return -1;
    *m = (struct sl_reduction_model){.mu_s = p.mu_s,
                                     .mu_d = mu_d,
                                     .peak_disp_m = res.peak_disp_m,
                                     .acc_at_peak_ms2 = res.acc_at_peak_ms2,
                                     .residual_disp_m = res.residual_disp_m,
                                     .slide_time_s = res.slide_time_s};
    return 0;
}

int sl_lab_run_model(const struct sl_reducer *r, double rate_hz, const struct sl_lab_friction_mu *f,
                     struct sl_reduction *red, struct sl_err *err)
{
    size_t n, nv;
    const double *h = sl_reducer_table_h(r, &n), *v = sl_reducer_table_v(r, &nv);
    /* nothing to drive it with: no table_h, or the reduction refused it
     * (saturated), or the vertical */
    if (!h || n < 2 || isnan(red->hpga_ms2) || (v && isnan(red->vpga_ms2)))
        return 0;
    double *zero = NULL;
    if (!v || nv != n) {
        if (!(zero = calloc(n, sizeof *zero)))
            return sl_err_set(err, "out of memory");
        v = zero;
    } else {
        red->model_vertical = 1;
    }
    red->model_offset_h_ms2 = sl_reducer_offset(r, SL_ROLE_TABLE_H);
    red->model_offset_v_ms2 = red->model_vertical ? sl_reducer_offset(r, SL_ROLE_TABLE_V) : NAN;
    double dt = 1.0 / rate_hz, mu_s = f ? f->mu_s : NAN;
    int jump = 0;
    if (f && isfinite(f->mu_d))
        jump |= solve(h, v, n, dt, f->mu_s, f->mu_d, &red->model[SL_MODEL_FRICTION]) < 0;
    if (isfinite(red->mu_d))
        jump |= solve(h, v, n, dt, isfinite(mu_s) ? mu_s : red->mu_d / SL_PAPER_MU_D_OVER_MU_S,
                      red->mu_d, &red->model[SL_MODEL_IDENTIFIED]) < 0;
    if (jump)
        sl_reduction_flag(red, "model_jump", NULL);
    free(zero);
    return 0;
}
