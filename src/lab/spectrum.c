/* spectrum.c — response spectra of any motion (see spectrum.h). */
#include "spectrum.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "formats/record.h"
#include "lab/runfile.h"
#include "model/nehrp.h"
#include "model/paper.h"
#include "model/spectrum.h"
#include "store/motions.h"
#include "store/store.h"

void sl_lab_spectrum_free(struct sl_lab_spectrum *s)
{
    for (size_t i = 0; s->name && i < s->nm; i++)
        free(s->name[i]);
    free(s->name);
    free(s->psa);
    free(s->sd);
    free(s->psa_sd);
    free(s->target_g);
    memset(s, 0, sizeof *s);
}

/* room for nm motions */
static int room(struct sl_lab_spectrum *s, size_t nm, size_t np, struct sl_err *err)
{
    s->nm = nm;
    s->np = np;
    s->name = calloc(nm ? nm : 1, sizeof *s->name);
    s->psa = malloc((nm * np > 0 ? nm * np : 1) * sizeof *s->psa);
    s->sd = malloc((nm * np > 0 ? nm * np : 1) * sizeof *s->sd);
    return s->name && s->psa && s->sd ? 0 : sl_err_set(err, "out of memory");
}

static int one(const struct sl_lab_spectrum_req *q, const double *acc, size_t n, double dt,
               const char *name, struct sl_lab_spectrum *s, size_t at, struct sl_err *err)
{
    if (!(s->name[at] = strdup(name ? name : "")))
        return sl_err_set(err, "out of memory");
    return sl_response_spectrum_h(acc, n, dt, q->periods_s, q->np, q->damping, 0.0,
                                  SL_SPECTRUM_FINE, s->psa + at * q->np, s->sd + at * q->np, err);
}

static int from_file(const struct sl_lab_spectrum_req *q, struct sl_lab_spectrum *s,
                     struct sl_err *err)
{
    struct sl_record r;
    if (sl_record_read(q->file, q->dt_s > 0 ? q->dt_s : -1.0, q->unit, &r, err) < 0)
        return -1;
    int rc = room(s, 1, q->np, err) == 0 ? one(q, r.acc_ms2, r.n, r.dt_s, q->file, s, 0, err) : -1;
    sl_record_free(&r);
    return rc;
}

static int from_run(struct sl_store *st, const struct sl_lab_spectrum_req *q,
                    struct sl_lab_spectrum *s, struct sl_err *err)
{
    struct sl_lab_series rs;
    if (sl_lab_series_load(st, q->run_id, &rs, err) < 0)
        return -1;
    int rc = -1;
    size_t c = 0;
    while (c < rs.nchan && strcmp(rs.ch[c].name, q->channel))
        c++;
    if (c == rs.nchan)
        sl_err_set(err, "run %lld has no channel '%s'", (long long)q->run_id, q->channel);
    else if (!sl_role_is_accel(rs.ch[c].role))
        sl_err_set(err, "run %lld: channel '%s' is %s, not an acceleration", (long long)q->run_id,
                   q->channel, sl_role_name(rs.ch[c].role));
    else if (room(s, 1, q->np, err) == 0)
        rc = one(q, rs.ch[c].x, rs.n, 1.0 / rs.rate_hz, q->channel, s, 0, err);
    sl_lab_series_free(&rs);
    return rc;
}

/* the motions of a set (set_id > 0), or every set, that the request names */
static int from_store(struct sl_store *st, const struct sl_lab_spectrum_req *q,
                      struct sl_lab_spectrum *s, int64_t *set_used, struct sl_err *err)
{
    struct sl_set_summary *sets;
    size_t ns;
    if (sl_store_sets_list(st, &sets, &ns, err) < 0)
        return -1;
    int rc = 0;
    size_t found = 0, have = 0;
    for (size_t i = 0; i < ns && rc == 0; i++) {
        if (q->set && strcmp(sets[i].name, q->set))
            continue;
        struct sl_motion_list ml;
        if (sl_store_motions_load(st, sets[i].set_id, &ml, err) < 0) {
            rc = -1;
            break;
        }
        for (size_t m = 0; m < ml.count && rc == 0; m++) {
            if (q->motion && strcmp(ml.m[m].name, q->motion))
                continue;
            if (found++ == 0)
                *set_used = sets[i].set_id;
            if (q->motion && found > 1) {
                rc = sl_err_set(err, "motion '%s' is in more than one set: choose with --set",
                                q->motion);
                break;
            }
            if (have == 0 && room(s, q->motion ? 1 : ml.count, q->np, err) < 0) {
                rc = -1;
                break;
            }
            have = 1;
            rc = one(q, ml.m[m].acc_ms2, ml.m[m].n, ml.m[m].dt_s, ml.m[m].name, s, found - 1, err);
        }
        sl_motion_list_free(&ml);
        if (q->set)
            break;
    }
    if (rc == 0 && !found)
        rc = q->motion ? sl_err_set(err, "%s: no motion '%s'%s%s", sl_store_path(st), q->motion,
                                    q->set ? " in set " : "", q->set ? q->set : "")
                       : sl_err_set(err, "%s: no motion set '%s'", sl_store_path(st), q->set);
    if (rc == 0)
        s->nm = found;
    sl_set_summaries_free(sets, ns);
    return rc;
}

/* the set's mean and standard deviation, in place of its motions */
static int to_mean(struct sl_lab_spectrum *s, struct sl_err *err)
{
    size_t nm = s->nm, np = s->np;
    double *sdv = calloc(np ? np : 1, sizeof *sdv);
    if (!sdv)
        return sl_err_set(err, "out of memory");
    for (size_t k = 0; k < np; k++) {
        double m = 0, d = 0, v = 0;
        for (size_t i = 0; i < nm; i++) {
            m += s->psa[i * np + k] / nm;
            d += s->sd[i * np + k] / nm;
        }
        for (size_t i = 0; i < nm; i++)
            v += (s->psa[i * np + k] - m) * (s->psa[i * np + k] - m);
        sdv[k] = nm > 1 ? sqrt(v / (nm - 1)) : 0.0;
        s->psa[k] = m;
        s->sd[k] = d;
    }
    for (size_t i = 1; i < nm; i++)
        free(s->name[i]);
    char buf[64];
    snprintf(buf, sizeof buf, "mean of %zu", nm);
    free(s->name[0]);
    s->name[0] = strdup(buf);
    s->nm = 1;
    s->psa_sd = sdv;
    return s->name[0] ? 0 : sl_err_set(err, "out of memory");
}

int sl_lab_spectrum(struct sl_store *st, const struct sl_lab_spectrum_req *q,
                    struct sl_lab_spectrum *out, struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    if (!(q->damping >= 0.0 && q->damping < 1.0))
        return sl_err_set(err, "the damping ratio must be in [0, 1) (got %g)", q->damping);
    if (q->np == 0)
        return sl_err_set(err, "no periods");
    int64_t set_id = 0;
    int rc = q->file               ? from_file(q, out, err)
             : q->run_id > 0       ? from_run(st, q, out, err)
             : q->motion || q->set ? from_store(st, q, out, &set_id, err)
                                   : sl_err_set(err, "no motion to take the spectrum of");
    if (rc == 0 && q->mean && q->set && !q->motion)
        rc = to_mean(out, err);
    if (rc == 0 && q->target) {
        /* the set's own target, else the report's (site D, Ss 3 g, S1 1 g) */
        char site = SL_PAPER_SITE, st_site;
        double ss = SL_PAPER_SS_G, s1 = SL_PAPER_S1_G, st_ss, st_s1;
        int own = set_id > 0 ? sl_store_set_target(st, set_id, &st_site, &st_ss, &st_s1, err) : 0;
        if (own == 1)
            site = st_site, ss = st_ss, s1 = st_s1;
        struct sl_nehrp d;
        if (own < 0 || sl_nehrp_init(&d, site, ss, s1, err) < 0 ||
            !(out->target_g = malloc(q->np * sizeof *out->target_g))) {
            if (!out->target_g)
                sl_err_set(err, "out of memory");
            rc = -1;
        } else {
            for (size_t k = 0; k < q->np; k++)
                out->target_g[k] = sl_nehrp_sa_g(&d, q->periods_s[k]);
            out->site = d.site;
        }
    }
    if (rc < 0)
        sl_lab_spectrum_free(out);
    return rc;
}
