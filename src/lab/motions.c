/* motions.c — motion sets into the store (see motions.h). */
#include "motions.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "model/nehrp.h"
#include "model/simqke.h"
#include "store/motions.h"
#include "store/store.h"

/* count SIMQKE motions from index first, named simqke-NNNN by index: saved
 * by save (a new set, or more of one) */
static int generate(uint64_t seed, size_t first, size_t count, const struct sl_simqke_opts *so,
                    const struct sl_nehrp *target, int threads,
                    int (*save)(void *user, const struct sl_motion_new *m, size_t n,
                                struct sl_err *err),
                    void *user, struct sl_err *err)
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
    if (sl_simqke_generate(plan, seed, first, count, threads, acc, err) < 0)
        goto out;
    for (size_t i = 0; i < count; i++) {
        snprintf(names[i], sizeof names[i], "simqke-%04zu", first + i);
        m[i] = (struct sl_motion_new){names[i], "simqke", so->dt_s, acc + i * n, n};
    }
    rc = save(user, m, count, err);
out:
    free(names);
    free(m);
    free(acc);
    sl_simqke_plan_free(plan);
    return rc;
}

struct new_set {
    struct sl_store *st;
    const struct sl_set_new *set;
    int64_t *set_id;
};

static int save_new(void *user, const struct sl_motion_new *m, size_t n, struct sl_err *err)
{
    struct new_set *ns = user;
    return sl_store_set_save(ns->st, ns->set, m, n, ns->set_id, err);
}

int sl_lab_generate(struct sl_store *st, const char *name, uint64_t seed, size_t count,
                    const struct sl_simqke_opts *so, const struct sl_nehrp *target, int threads,
                    int64_t *set_id, struct sl_err *err)
{
    struct sl_set_new set = {.name = name, .simqke = so, .target = target, .seed = seed};
    struct new_set ns = {st, &set, set_id};
    return generate(seed, 0, count, so, target, threads, save_new, &ns, err);
}

struct more {
    struct sl_store *st;
    int64_t set_id;
    size_t first;
};

static int save_more(void *user, const struct sl_motion_new *m, size_t n, struct sl_err *err)
{
    struct more *mo = user;
    return sl_store_set_extend(mo->st, mo->set_id, (int)mo->first, m, n, err);
}

int sl_lab_generate_more(struct sl_store *st, int64_t set_id, uint64_t seed, size_t first,
                         size_t count, int threads, struct sl_err *err)
{
    struct sl_simqke_opts so;
    struct sl_nehrp target;
    int got = sl_store_set_simqke(st, set_id, &so, &target, err);
    if (got <= 0)
        return got < 0 ? -1
                       : sl_err_set(err,
                                    "motion set %lld was imported: only a generated "
                                    "(SIMQKE) set can be given more motions",
                                    (long long)set_id);
    struct more mo = {st, set_id, first};
    return generate(seed, first, count, &so, &target, threads, save_more, &mo, err);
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
    /* a file shakelab exported keeps the motion's own name and source */
    for (size_t i = 0; i < n; i++)
        m[i] = (struct sl_motion_new){records[i].name ? records[i].name : base_name(paths[i]),
                                      records[i].source ? records[i].source : paths[i],
                                      records[i].dt_s, records[i].acc_ms2, records[i].n};
    struct sl_set_new set = {.name = name, .unit = unit ? unit : "as the files state"};
    int rc = sl_store_set_save(st, &set, m, n, set_id, err);
    free(m);
    return rc;
}

/* DIR/NNN_NAME.txt, the name made safe for a file name (malloc'd) */
static char *export_path(const char *dir, int idx, const char *name)
{
    size_t len = strlen(dir) + strlen(name) + 32;
    char *p = malloc(len);
    if (!p)
        return NULL;
    int at = snprintf(p, len, "%s/%03d_", dir, idx);
    for (const char *c = name; *c; c++)
        p[at++] = *c == '/' || (unsigned char)*c < 0x20 || *c == 0x7f ? '_' : *c;
    snprintf(p + at, len - (size_t)at, ".txt");
    return p;
}

int sl_lab_export(struct sl_store *st, const char *set, const char *dir, size_t *count,
                  struct sl_err *err)
{
    int64_t id;
    int f = sl_store_set_find(st, set, &id, NULL, err);
    if (f == 0)
        return sl_err_set(err, "%s: no motion set named '%s'", sl_store_path(st), set);
    if (f < 0)
        return -1;
    struct sl_motion_list ml;
    if (sl_store_motions_load(st, id, &ml, err) < 0)
        return -1;
    int rc = 0;
    if (mkdir(dir, 0777) < 0 && errno != EEXIST)
        rc = sl_err_set(err, "%s: cannot create: %s", dir, strerror(errno));
    for (size_t i = 0; rc == 0 && i < ml.count; i++) {
        const struct sl_motion *m = &ml.m[i];
        char *path = export_path(dir, m->idx, m->name), comment[128];
        snprintf(comment, sizeof comment, "motion %d of set %lld", m->idx, (long long)id);
        rc = path ? sl_record_write(path, m->name, m->source, comment, m->dt_s, m->acc_ms2, m->n,
                                    err)
                  : sl_err_set(err, "out of memory");
        free(path);
    }
    *count = ml.count;
    sl_motion_list_free(&ml);
    return rc;
}
