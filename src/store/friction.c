/* friction.c — surfaces and friction tests (see friction.h). */
#include "friction.h"

#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "store/db.h"
#include "store/store.h"

static int surface_id(struct sl_store *st, const char *name, int64_t *id, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "SELECT surface_id FROM surface WHERE name = ?", &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s), found = 0;
    if (rc == SQLITE_ROW) {
        *id = sqlite3_column_int64(s, 0);
        found = 1;
    } else if (rc != SQLITE_DONE) {
        found = sl_db_err(st, err, "cannot look up the surface");
    }
    sqlite3_finalize(s);
    return found;
}

int sl_store_surface_make(struct sl_store *st, const char *surface, const char *description,
                          int64_t *id, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "INSERT OR IGNORE INTO surface (name, description) VALUES (?, ?)", &s,
                      err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, surface, -1, SQLITE_STATIC);
    sl_db_bind_opt_text(s, 2, description);
    int rc = sl_db_step_done(st, s, err, "cannot add the surface");
    sqlite3_finalize(s);
    if (rc < 0)
        return -1;
    int found = surface_id(st, surface, id, err);
    return found == 1 ? 0 : found < 0 ? -1 : sl_err_set(err, "cannot add the surface");
}

static int add_tests(struct sl_store *st, const char *surface, const char *description,
                     const struct sl_friction_test *t, size_t n, struct sl_err *err)
{
    sqlite3_stmt *s;
    int64_t sid = 0;
    if (sl_store_surface_make(st, surface, description, &sid, err) < 0)
        return -1;
    int rc = 0;
    if (sl_db_prepare(st,
                      "INSERT INTO friction_test (surface_id, method, force_n, normal_n, "
                      "angle_deg, mu_s, note) VALUES (?, ?, ?, ?, ?, ?, ?)",
                      &s, err) < 0)
        return -1;
    for (size_t i = 0; i < n && rc == 0; i++) {
        sqlite3_bind_int64(s, 1, sid);
        sqlite3_bind_text(s, 2, sl_friction_method_name(t[i].method), -1, SQLITE_STATIC);
        if (t[i].method == SL_FRICTION_PULL) {
            sqlite3_bind_double(s, 3, t[i].force_n);
            sqlite3_bind_double(s, 4, t[i].normal_n);
        } else {
            sqlite3_bind_double(s, 5, t[i].angle_deg);
        }
        sqlite3_bind_double(s, 6, t[i].mu_s);
        sl_db_bind_opt_text(s, 7, t[i].note);
        if (sqlite3_step(s) != SQLITE_DONE)
            rc = sl_err_set(err, "%s: %s", st->path, sqlite3_errmsg(st->db));
        sqlite3_reset(s);
        sqlite3_clear_bindings(s);
    }
    sqlite3_finalize(s);
    return rc;
}

int sl_store_friction_add(struct sl_store *st, const char *surface, const char *description,
                          const struct sl_friction_test *t, size_t n, struct sl_err *err)
{
    if (sl_store_begin(st, err) < 0)
        return -1;
    if (add_tests(st, surface, description, t, n, err) < 0 || sl_store_commit(st, err) < 0) {
        sl_store_rollback(st);
        return -1;
    }
    return 0;
}

int sl_store_surface_friction(struct sl_store *st, const char *surface, double scale,
                              struct sl_surface_friction *f, struct sl_err *err)
{
    memset(f, 0, sizeof *f);
    if (!(f->surface = strdup(surface)))
        return sl_err_set(err, "out of memory");
    int found = surface_id(st, surface, &f->surface_id, err);
    if (found <= 0)
        return found;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT method, count(*), avg(mu_s), group_concat(test_id) FROM "
                      "friction_test WHERE surface_id = ? GROUP BY method ORDER BY method",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, f->surface_id);
    int n[SL_FRICTION_METHODS] = {0}, rc, oom = 0;
    double mean[SL_FRICTION_METHODS] = {0};
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        int m = !strcmp((const char *)sqlite3_column_text(s, 0), "tilt") ? SL_FRICTION_TILT
                                                                         : SL_FRICTION_PULL;
        n[m] = sqlite3_column_int(s, 1);
        mean[m] = sqlite3_column_double(s, 2);
        free(f->tests[m]);
        f->tests[m] = sl_db_col_strdup(s, 3, &oom);
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE)
        return sl_db_err(st, err, "cannot read the friction tests");
    for (int m = 0; m < SL_FRICTION_METHODS; m++)
        if (!f->tests[m] && !(f->tests[m] = strdup("")))
            oom = 1;
    if (oom)
        return sl_err_set(err, "out of memory");
    if (n[SL_FRICTION_PULL] + n[SL_FRICTION_TILT] == 0)
        return 0;
    return sl_friction_estimate(n, mean, scale, &f->est, err) < 0 ? -1 : 1;
}

void sl_surface_friction_free(struct sl_surface_friction *f)
{
    free(f->surface);
    for (int m = 0; m < SL_FRICTION_METHODS; m++)
        free(f->tests[m]);
    memset(f, 0, sizeof *f);
}

int sl_store_surface_default(struct sl_store *st, char **name, struct sl_err *err)
{
    *name = NULL;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT name FROM surface WHERE surface_id IN (SELECT surface_id FROM "
                      "friction_test) ORDER BY name = 'default' DESC, name LIMIT 2",
                      &s, err) < 0)
        return -1;
    int n = 0, rc, oom = 0;
    char *first = NULL;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW)
        if (n++ == 0)
            first = sl_db_col_strdup(s, 0, &oom);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        free(first);
        return sl_db_err(st, err, "cannot read the surfaces");
    }
    if (first && (!strcmp(first, "default") || n == 1)) {
        *name = first;
        return 0;
    }
    free(first);
    if (oom || !(*name = strdup("default")))
        return sl_err_set(err, "out of memory");
    return 0;
}

int sl_store_friction_values(struct sl_store *st, int64_t surface_id, enum sl_friction_method m,
                             double **mu_s, size_t *n, struct sl_err *err)
{
    *mu_s = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT mu_s FROM friction_test WHERE surface_id = ? AND method = ? "
                      "ORDER BY test_id",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, surface_id);
    sqlite3_bind_text(s, 2, sl_friction_method_name(m), -1, SQLITE_STATIC);
    size_t cap = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 16;
            double *v = realloc(*mu_s, cap * sizeof *v);
            if (!v) {
                sqlite3_finalize(s);
                free(*mu_s);
                *mu_s = NULL;
                *n = 0;
                return sl_err_set(err, "out of memory");
            }
            *mu_s = v;
        }
        (*mu_s)[(*n)++] = sqlite3_column_double(s, 0);
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        free(*mu_s);
        *mu_s = NULL;
        *n = 0;
        return sl_db_err(st, err, "cannot read the friction tests");
    }
    return 0;
}
