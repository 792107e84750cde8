/* store.c — opening a store, its migrations and the helpers of db.h. */
#include "store.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "store/db.h"
#include "store/migrations.h"

int sl_db_err(struct sl_store *st, struct sl_err *err, const char *what)
{
    return sl_err_set(err, "%s: %s: %s", st->path, what, sqlite3_errmsg(st->db));
}

int sl_db_exec(struct sl_store *st, const char *sql, struct sl_err *err)
{
    char *msg = NULL;
    if (sqlite3_exec(st->db, sql, NULL, NULL, &msg) != SQLITE_OK) {
        sl_err_set(err, "%s: %s", st->path, msg ? msg : sqlite3_errmsg(st->db));
        sqlite3_free(msg);
        return -1;
    }
    return 0;
}

int sl_db_prepare(struct sl_store *st, const char *sql, sqlite3_stmt **s, struct sl_err *err)
{
    if (sqlite3_prepare_v2(st->db, sql, -1, s, NULL) != SQLITE_OK) {
        *s = NULL;
        return sl_db_err(st, err, "cannot prepare a statement");
    }
    return 0;
}

int sl_db_step_done(struct sl_store *st, sqlite3_stmt *s, struct sl_err *err, const char *what)
{
    int rc = sqlite3_step(s);
    if (rc != SQLITE_DONE) {
        sl_db_err(st, err, what);
        sqlite3_reset(s);
        return -1;
    }
    sqlite3_reset(s);
    return 0;
}

void sl_db_bind_opt_double(sqlite3_stmt *s, int i, double v)
{
    if (isnan(v))
        sqlite3_bind_null(s, i);
    else
        sqlite3_bind_double(s, i, v);
}

void sl_db_bind_opt_text(sqlite3_stmt *s, int i, const char *v)
{
    if (v)
        sqlite3_bind_text(s, i, v, -1, SQLITE_STATIC);
    else
        sqlite3_bind_null(s, i);
}

double sl_db_col_opt_double(sqlite3_stmt *s, int col)
{
    return sqlite3_column_type(s, col) == SQLITE_NULL ? NAN : sqlite3_column_double(s, col);
}

char *sl_db_col_strdup(sqlite3_stmt *s, int col, int *oom)
{
    const char *t = (const char *)sqlite3_column_text(s, col);
    char *c = strdup(t ? t : "");
    if (!c)
        *oom = 1;
    return c;
}

char *sl_db_json_array(const double *v, size_t n)
{
    size_t cap = 4 + 26 * n, len = 0;
    char *s = malloc(cap);
    if (!s)
        return NULL;
    s[len++] = '[';
    for (size_t i = 0; i < n; i++)
        len += (size_t)snprintf(s + len, cap - len, "%s%.17g", i ? "," : "", v[i]);
    snprintf(s + len, cap - len, "]");
    return s;
}

int sl_db_json_doubles(struct sl_store *st, const char *json, double **v, size_t *n,
                       struct sl_err *err)
{
    *v = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "SELECT value FROM json_each(?) ORDER BY key", &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, json, -1, SQLITE_STATIC);
    size_t cap = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 16;
            double *nv = realloc(*v, cap * sizeof *nv);
            if (!nv) {
                sqlite3_finalize(s);
                free(*v);
                *v = NULL;
                *n = 0;
                return sl_err_set(err, "out of memory");
            }
            *v = nv;
        }
        (*v)[(*n)++] = sqlite3_column_double(s, 0);
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        free(*v);
        *v = NULL;
        *n = 0;
        return sl_db_err(st, err, "cannot read a grid");
    }
    return 0;
}

const char *sl_store_path(const struct sl_store *st)
{
    return st->path;
}

int sl_store_begin(struct sl_store *st, struct sl_err *err)
{
    return sl_db_exec(st, "BEGIN IMMEDIATE", err);
}

int sl_store_commit(struct sl_store *st, struct sl_err *err)
{
    return sl_db_exec(st, "COMMIT", err);
}

void sl_store_rollback(struct sl_store *st)
{
    if (!sqlite3_get_autocommit(st->db))
        sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
}

static int user_version(struct sl_store *st, int *v, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, "PRAGMA user_version", -1, &s, NULL) != SQLITE_OK)
        return sl_db_err(st, err, "cannot read the schema version");
    int rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(s);
        return sl_db_err(st, err, "cannot read the schema version");
    }
    *v = sqlite3_column_int(s, 0);
    sqlite3_finalize(s);
    return 0;
}

static int migrate(struct sl_store *st, int from, struct sl_err *err)
{
    for (int v = from; v < sl_migrations_count; v++) {
        char bump[64];
        snprintf(bump, sizeof bump, "PRAGMA user_version = %d", v + 1);
        if (sl_store_begin(st, err) < 0)
            return -1;
        if (sl_db_exec(st, sl_migrations[v], err) < 0 || sl_db_exec(st, bump, err) < 0) {
            sl_store_rollback(st);
            return sl_err_set(err, "%s: migration %03d failed: %s", st->path, v + 1,
                              err ? err->msg : "");
        }
        if (sl_store_commit(st, err) < 0)
            return -1;
    }
    return 0;
}

struct sl_store *sl_store_open(const char *path, struct sl_err *err)
{
    struct sl_store *st = calloc(1, sizeof *st);
    if (!st || !(st->path = strdup(path))) {
        free(st);
        sl_err_set(err, "out of memory");
        return NULL;
    }
    if (sqlite3_open_v2(path, &st->db,
                        SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                        NULL) != SQLITE_OK) {
        sl_err_set(err, "%s: cannot open the store: %s", path,
                   st->db ? sqlite3_errmsg(st->db) : "out of memory");
        sl_store_close(st);
        return NULL;
    }
    sqlite3_busy_timeout(st->db, 5000);
    int v = 0;
    if (user_version(st, &v, err) < 0) {
        sl_store_close(st);
        return NULL;
    }
    if (v > sl_migrations_count) {
        /* nothing has been written yet: the file is left as it was */
        sl_err_set(err,
                   "%s was written by a newer shakelab (schema %d; this one knows up to %d); "
                   "left untouched",
                   path, v, sl_migrations_count);
        sl_store_close(st);
        return NULL;
    }
    if (sl_db_exec(st, "PRAGMA foreign_keys = ON", err) < 0 ||
        sl_db_exec(st, "PRAGMA journal_mode = WAL", err) < 0 ||
        sl_db_exec(st, "PRAGMA synchronous = NORMAL", err) < 0 ||
        sl_db_exec(st, "PRAGMA cache_size = -131072", err) < 0 || migrate(st, v, err) < 0) {
        sl_store_close(st);
        return NULL;
    }
    return st;
}

void sl_store_close(struct sl_store *st)
{
    if (!st)
        return;
    sqlite3_close(st->db);
    free(st->path);
    free(st);
}
