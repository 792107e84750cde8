/* motions.c — motion sets into the store (see motions.h). */
#include "motions.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/nehrp.h"
#include "model/simqke.h"
#include "store/motions.h"

int sl_lab_generate(struct sl_store *st, const char *name, uint64_t seed, size_t count,
                    const struct sl_simqke_opts *so, const struct sl_nehrp *target, int threads,
                    int64_t *set_id, struct sl_err *err)
{
    struct sl_simqke_plan *plan = sl_simqke_plan_new(so, sl_nehrp_target_ms2, target, err);
    if (!plan)
        return -1;
    size_t n = sl_simqke_nsamples(plan);
    double *acc = malloc(count * n * sizeof *acc);
    struct sl_motion_new *m = calloc(count ? count : 1, sizeof *m);
    char(*names)[32] = calloc(count ? count : 1, sizeof *names);
    int rc = -1;
    if (!acc || !m || !names) {
        sl_err_set(err, "out of memory for %zu motions", count);
        goto out;
    }
    if (sl_simqke_generate(plan, seed, 0, count, threads, acc, err) < 0)
        goto out;
    for (size_t i = 0; i < count; i++) {
        snprintf(names[i], sizeof names[i], "simqke-%04zu", i);
        m[i] = (struct sl_motion_new){names[i], "simqke", so->dt_s, acc + i * n, n};
    }
    struct sl_set_new set = {.name = name, .simqke = so, .target = target, .seed = seed};
    rc = sl_store_set_save(st, &set, m, count, set_id, err);
out:
    free(names);
    free(m);
    free(acc);
    sl_simqke_plan_free(plan);
    return rc;
}

int sl_lab_import_read(const char *const *paths, size_t n, double dt_s, const char *unit,
                       struct sl_record **records, struct sl_err *err)
{
    struct sl_record *r = calloc(n ? n : 1, sizeof *r);
    if (!r)
        return sl_err_set(err, "out of memory");
    for (size_t i = 0; i < n; i++)
        if (sl_record_read(paths[i], dt_s, unit, &r[i], err) < 0) {
            sl_lab_records_free(r, i);
            return -1;
        }
    *records = r;
    return 0;
}

void sl_lab_records_free(struct sl_record *records, size_t n)
{
    for (size_t i = 0; records && i < n; i++)
        sl_record_free(&records[i]);
    free(records);
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

int sl_lab_import(struct sl_store *st, const char *name, const char *unit, const char *const *paths,
                  const struct sl_record *records, size_t n, int64_t *set_id, struct sl_err *err)
{
    struct sl_motion_new *m = calloc(n ? n : 1, sizeof *m);
    if (!m)
        return sl_err_set(err, "out of memory");
    for (size_t i = 0; i < n; i++)
        m[i] = (struct sl_motion_new){base_name(paths[i]), paths[i], records[i].dt_s,
                                      records[i].acc_ms2, records[i].n};
    struct sl_set_new set = {.name = name, .unit = unit};
    int rc = sl_store_set_save(st, &set, m, n, set_id, err);
    free(m);
    return rc;
}
