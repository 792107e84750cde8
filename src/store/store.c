/* store.c — opening a store, its migrations and the helpers of db.h. */
#include "store.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "formats/path.h"
#include "model/err.h"
#include "store/db.h"
#include "store/migrations.h"

/* SQLite's message, or what a busy store means for the user */
static const char *why(struct sl_store *st)
{
    int rc = sqlite3_errcode(st->db);
    return rc == SQLITE_BUSY || rc == SQLITE_LOCKED
               ? "another command has been writing to the store for 5 s; try again when it is done"
               : sqlite3_errmsg(st->db);
}

int sl_db_err(struct sl_store *st, struct sl_err *err, const char *what)
{
    return sl_err_set(err, "%s: %s: %s", st->path, what, why(st));
}

int sl_db_exec(struct sl_store *st, const char *sql, struct sl_err *err)
{
    char *msg = NULL;
    int rc = sqlite3_exec(st->db, sql, NULL, NULL, &msg);
    sl_db_unwait(st);
    if (rc != SQLITE_OK) {
        sl_err_set(err, "%s: %s", st->path,
                   rc == SQLITE_BUSY || rc == SQLITE_LOCKED ? why(st)
                   : msg                                    ? msg
                                                            : why(st));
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
    sl_db_unwait(st);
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
    if (sl_db_prepare(st, "SELECT value, type FROM json_each(?) ORDER BY key", &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, json, -1, SQLITE_STATIC);
    size_t cap = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        const char *type = (const char *)sqlite3_column_text(s, 1);
        if (!type || (strcmp(type, "real") && strcmp(type, "integer"))) {
            sqlite3_finalize(s);
            free(*v);
            *v = NULL;
            *n = 0;
            return sl_err_set(err, "'%.64s' is not an array of numbers", json);
        }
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
        return sl_err_set(err, "'%.64s' is not an array of numbers: %s", json,
                          sqlite3_errmsg(st->db));
    }
    return 0;
}

const char *sl_store_path(const struct sl_store *st)
{
    return st->path;
}

int sl_store_begin(struct sl_store *st, struct sl_err *err)
{
    if (sl_db_exec(st, "BEGIN IMMEDIATE", err) < 0)
        return -1;
    sl_db_turn_begun(st);
    return 0;
}

int sl_store_commit(struct sl_store *st, struct sl_err *err)
{
    return sl_db_exec(st, "COMMIT", err);
}

int sl_store_in_transaction(struct sl_store *st)
{
    return !sqlite3_get_autocommit(st->db);
}

void sl_store_rollback(struct sl_store *st)
{
    if (!sqlite3_get_autocommit(st->db))
        sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
}

/* an integer PRAGMA (user_version, application_id) */
static int pragma_int(struct sl_store *st, const char *pragma, int *v, struct sl_err *err)
{
    sqlite3_stmt *s;
    char sql[64];
    snprintf(sql, sizeof sql, "PRAGMA %s", pragma);
    if (sqlite3_prepare_v2(st->db, sql, -1, &s, NULL) != SQLITE_OK)
        return sl_err_set(err, "%s: not a shakelab store: %s", st->path, sqlite3_errmsg(st->db));
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW)
        *v = sqlite3_column_int(s, 0);
    sqlite3_finalize(s);
    return rc == SQLITE_ROW
               ? 0
               : sl_err_set(err, "%s: not a shakelab store: %s", st->path, sqlite3_errmsg(st->db));
}

/* 1 when the store's rows hold together (PRAGMA foreign_key_check finds
 * nothing), 0 when not, -1 error */
static int keys_hold(struct sl_store *st)
{
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, "PRAGMA foreign_key_check", -1, &s, NULL) != SQLITE_OK)
        return -1;
    int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    return rc == SQLITE_DONE ? 1 : rc == SQLITE_ROW ? 0 : -1;
}

/* Each migration in its own transaction, with foreign keys off (a table
 * rebuilt must not cascade into the tables that refer to it) and checked
 * before it commits; the caller turns them on afterwards. */
static int migrate(struct sl_store *st, int from, struct sl_err *err)
{
    for (int v = from; v < sl_migrations_count; v++) {
        char bump[64];
        snprintf(bump, sizeof bump, "PRAGMA user_version = %d", v + 1);
        if (sl_store_begin(st, err) < 0)
            return -1;
        char *msg = NULL;
        if (sqlite3_exec(st->db, sl_migrations[v], NULL, NULL, &msg) != SQLITE_OK ||
            sqlite3_exec(st->db, bump, NULL, NULL, &msg) != SQLITE_OK) {
            sl_err_set(err, "%s: migration %03d failed: %s", st->path, v + 1,
                       msg ? msg : "out of memory");
            sqlite3_free(msg);
            sl_store_rollback(st);
            return -1;
        }
        if (keys_hold(st) != 1) {
            sl_err_set(err, "%s: migration %03d failed: its rows do not hold together", st->path,
                       v + 1);
            sl_store_rollback(st);
            return -1;
        }
        if (sl_store_commit(st, err) < 0)
            return -1;
    }
    return 0;
}

/* 1 when the database holds shakelab's tables */
static int has_our_tables(struct sl_store *st)
{
    sqlite3_stmt *s;
    int n = 0;
    if (sqlite3_prepare_v2(st->db,
                           "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                           "('motion_set', 'motion', 'run', 'campaign', 'reduction')",
                           -1, &s, NULL) == SQLITE_OK) {
        if (sqlite3_step(s) == SQLITE_ROW)
            n = sqlite3_column_int(s, 0);
        sqlite3_finalize(s);
    }
    return n == 5;
}

static int objects(struct sl_store *st)
{
    sqlite3_stmt *s;
    int n = -1;
    if (sqlite3_prepare_v2(st->db, "SELECT count(*) FROM sqlite_master", -1, &s, NULL) ==
        SQLITE_OK) {
        if (sqlite3_step(s) == SQLITE_ROW)
            n = sqlite3_column_int(s, 0);
        sqlite3_finalize(s);
    }
    return n;
}

/* Is this a shakelab store we may use? 1 yes, 0 an empty database (a new
 * store), -1 refused (err says why). Nothing is written. */
static int identify(struct sl_store *st, int v, struct sl_err *err)
{
    if (v < 0)
        return sl_err_set(err,
                          "%s has schema version %d, which no shakelab writes: it is damaged or "
                          "not a store; left untouched",
                          st->path, v);
    if (v > sl_migrations_count)
        return sl_err_set(err,
                          "%s was written by a newer shakelab (schema %d; this one knows up to "
                          "%d); left untouched",
                          st->path, v, sl_migrations_count);
    int n = objects(st);
    if (n < 0)
        return sl_err_set(err, "%s: not a shakelab store: %s", st->path, sqlite3_errmsg(st->db));
    if (v == 0) {
        if (n > 0)
            return sl_err_set(err,
                              "%s is not a shakelab store (an SQLite database of another "
                              "application); left untouched",
                              st->path);
        return 0;
    }
    int app = 0;
    if (pragma_int(st, "application_id", &app, err) < 0)
        return -1;
    if ((app != 0 && app != SL_DB_APPLICATION_ID) || !has_our_tables(st))
        return sl_err_set(err,
                          "%s is not a shakelab store (an SQLite database of another "
                          "application, schema version %d); left untouched",
                          st->path, v);
    return 1;
}

/* "file:PATH?immutable=1" with the path's URI characters escaped */
static char *immutable_uri(const char *path)
{
    size_t n = strlen(path);
    char *enc = sqlite3_malloc64(3 * n + 32);
    if (!enc)
        return NULL;
    size_t at = (size_t)snprintf(enc, 8, "file:");
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)path[i];
        if (c == '?' || c == '#' || c == '%' || (c == '/' && i < 2 && path[1] == '/'))
            at += (size_t)snprintf(enc + at, 4, "%%%02X", c);
        else
            enc[at++] = (char)c;
    }
    snprintf(enc + at, 16, "?immutable=1");
    return enc;
}

/* The connection; immutable: read-only without locks, for a WAL store on a
 * read-only filesystem, where SQLite cannot make the WAL's index. */
static int connect(struct sl_store *st, enum sl_store_mode mode, int immutable, struct sl_err *err)
{
    sqlite3_close(st->db);
    st->db = NULL;
    int rc;
    if (immutable) {
        char *uri = immutable_uri(st->path);
        if (!uri)
            return sl_err_set(err, "out of memory");
        rc = sqlite3_open_v2(uri, &st->db,
                             SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_URI, NULL);
        sqlite3_free(uri);
    } else {
        rc = sqlite3_open_v2(st->path, &st->db,
                             SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX |
                                 (mode == SL_STORE_WRITE ? SQLITE_OPEN_CREATE : 0),
                             NULL);
    }
    if (rc != SQLITE_OK)
        return sl_err_set(err, "%s: cannot open the store: %s", st->path,
                          st->db ? sqlite3_errmsg(st->db) : "out of memory");
    sqlite3_busy_handler(st->db, sl_db_busy, st);
    st->readonly = immutable || sqlite3_db_readonly(st->db, "main") == 1;
    return 0;
}

struct sl_store *sl_store_open(const char *path, enum sl_store_mode mode, struct sl_err *err)
{
    struct sl_store *st = calloc(1, sizeof *st);
    if (st) {
        st->lock_fd = -1;
        st->turn_s = SL_DB_TURN_S;
    }
    if (!st || !(st->path = strdup(path))) {
        free(st);
        sl_err_set(err, "out of memory");
        return NULL;
    }
    if (mode == SL_STORE_READ && access(path, F_OK) != 0) {
        sl_err_set(err, "no store at %s", path);
        goto fail;
    }
    if (connect(st, mode, 0, err) < 0)
        goto fail;
    if (st->readonly && mode == SL_STORE_WRITE) {
        sl_err_set(err, "%s: the store is read-only, and this command writes to it", path);
        goto fail;
    }
    int v = 0;
    if (pragma_int(st, "user_version", &v, err) < 0) {
        /* a WAL store on a read-only filesystem reads only as immutable */
        if (mode == SL_STORE_WRITE || !st->readonly || connect(st, mode, 1, err) < 0 ||
            pragma_int(st, "user_version", &v, err) < 0)
            goto fail;
    }
    int ours = identify(st, v, err);
    if (ours < 0)
        goto fail;
    if (ours == 0 && mode == SL_STORE_READ) {
        sl_err_set(err, "no store at %s (an empty database)", path);
        goto fail;
    }
    if (st->readonly) {
        if (v < sl_migrations_count) {
            sl_err_set(err,
                       "%s is read-only and of schema %d: this shakelab reads schema %d, which a "
                       "writing command brings it to",
                       path, v, sl_migrations_count);
            goto fail;
        }
        if (sl_db_exec(st, "PRAGMA query_only = ON", err) < 0)
            goto fail;
        return st;
    }
    if (sl_db_locks_open(st, err) < 0 || sl_db_exec(st, "PRAGMA foreign_keys = OFF", err) < 0 ||
        sl_db_exec(st, "PRAGMA journal_mode = WAL", err) < 0 ||
        sl_db_exec(st, "PRAGMA synchronous = NORMAL", err) < 0 ||
        sl_db_exec(st, "PRAGMA cache_size = -131072", err) < 0 || migrate(st, v, err) < 0 ||
        sl_db_exec(st, "PRAGMA foreign_keys = ON", err) < 0)
        goto fail;
    return st;
fail:
    sl_store_close(st);
    return NULL;
}

int sl_store_identity(struct sl_store *st, char *buf, struct sl_err *err)
{
    sqlite3_stmt *s;
    snprintf(buf, 33, "%032d", 0);
    if (sqlite3_prepare_v2(st->db, "SELECT uuid FROM store_identity", -1, &s, NULL) != SQLITE_OK)
        return 0; /* an older schema, read-only */
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW && sqlite3_column_bytes(s, 0) == 32)
        snprintf(buf, 33, "%s", sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? 0
                                                 : sl_db_err(st, err, "cannot read the identity");
}

char *sl_db_dir(const struct sl_store *st)
{
    const char *slash = strrchr(st->path, '/');
    size_t n = slash ? (size_t)(slash - st->path) : 1;
    char *d = malloc(n + 1);
    if (!d)
        return NULL;
    if (slash && n == 0) /* /store.db */
        n = 1, d[0] = '/';
    else if (slash)
        memcpy(d, st->path, n);
    else
        d[0] = '.';
    d[n] = 0;
    return d;
}

char *sl_store_resolve(const struct sl_store *st, const char *stored)
{
    if (stored[0] == '/' || !stored[0])
        return strdup(stored);
    char *dir = sl_db_dir(st);
    if (!dir)
        return NULL;
    char *p = sl_path_join(dir, stored);
    free(dir);
    /* a run logged before paths were kept relative to the store: relative
     * to the folder its recorder ran in, most often the store's */
    if (p && access(p, F_OK) != 0 && access(stored, F_OK) == 0) {
        free(p);
        return strdup(stored);
    }
    return p;
}

int sl_store_readonly(const struct sl_store *st)
{
    return st->readonly;
}

void sl_store_close(struct sl_store *st)
{
    if (!st)
        return;
    sqlite3_close(st->db);
    sl_db_locks_close(st);
    free(st->path);
    free(st);
}

void sl_store_table_free(struct sl_store_table *t)
{
    for (size_t c = 0; c < t->ncol; c++) {
        free(t->col ? t->col[c] : NULL);
        free(t->type ? t->type[c] : NULL);
    }
    for (size_t i = 0; t->cell && i < t->nrow * t->ncol; i++)
        free(t->cell[i]);
    free(t->col);
    free(t->type);
    free(t->cell);
    memset(t, 0, sizeof *t);
}

static char *cell_text(sqlite3_stmt *s, int c, int *oom)
{
    char buf[40], *v = NULL;
    switch (sqlite3_column_type(s, c)) {
    case SQLITE_NULL:
        return NULL;
    case SQLITE_FLOAT:
        snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(s, c));
        v = strdup(buf);
        break;
    case SQLITE_INTEGER:
        snprintf(buf, sizeof buf, "%lld", (long long)sqlite3_column_int64(s, c));
        v = strdup(buf);
        break;
    default:
        v = strdup((const char *)sqlite3_column_text(s, c));
    }
    *oom |= !v;
    return v;
}

int sl_store_table_read(struct sl_store *st, const char *name, struct sl_store_table *t,
                        struct sl_err *err)
{
    memset(t, 0, sizeof *t);
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT count(*) FROM sqlite_schema WHERE type IN ('table', 'view') AND "
                      "name = ?",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int known = sqlite3_step(s) == SQLITE_ROW && sqlite3_column_int(s, 0) == 1;
    sqlite3_finalize(s);
    if (!known)
        return sl_err_set(err, "%s: no table or view %s", sl_store_path(st), name);
    char sql[160];
    snprintf(sql, sizeof sql, "SELECT * FROM \"%s\" ORDER BY 1", name); /* a name it holds */
    if (sl_db_prepare(st, sql, &s, err) < 0)
        return -1;
    int oom = 0, rc;
    t->ncol = (size_t)sqlite3_column_count(s);
    t->col = calloc(t->ncol ? t->ncol : 1, sizeof *t->col);
    t->type = calloc(t->ncol ? t->ncol : 1, sizeof *t->type);
    oom = !t->col || !t->type;
    for (size_t c = 0; !oom && c < t->ncol; c++) {
        const char *d = sqlite3_column_decltype(s, (int)c);
        t->col[c] = strdup(sqlite3_column_name(s, (int)c));
        t->type[c] = strdup(d ? d : "");
        oom |= !t->col[c] || !t->type[c];
    }
    size_t cap = 0;
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        if ((t->nrow + 1) * t->ncol > cap) {
            size_t ncap = cap ? 2 * cap : 256 * (t->ncol ? t->ncol : 1);
            char **nc = realloc(t->cell, ncap * sizeof *nc);
            if (!nc) {
                oom = 1;
                break;
            }
            t->cell = nc;
            cap = ncap;
        }
        for (size_t c = 0; c < t->ncol; c++)
            t->cell[t->nrow * t->ncol + c] = cell_text(s, (int)c, &oom);
        t->nrow++;
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE) {
        sl_store_table_free(t);
        return oom ? sl_err_set(err, "out of memory") : sl_db_err(st, err, "cannot read the table");
    }
    return 0;
}
