/* store.c — SQLite access and migrations (see store.h). */
#include "store.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "formats/chanmap.h"
#include "reduce/reduce.h"
#include "store/migrations.h"

struct sl_store {
    sqlite3 *db;
    char *path;
};

static int db_err(struct sl_store *st, struct sl_err *err, const char *what)
{
    return sl_err_set(err, "%s: %s: %s", st->path, what, sqlite3_errmsg(st->db));
}

sqlite3 *sl_store_db(struct sl_store *st)
{
    return st->db;
}

const char *sl_store_path(const struct sl_store *st)
{
    return st->path;
}

int sl_store_exec(struct sl_store *st, const char *sql, struct sl_err *err)
{
    char *msg = NULL;
    if (sqlite3_exec(st->db, sql, NULL, NULL, &msg) != SQLITE_OK) {
        sl_err_set(err, "%s: %s", st->path, msg ? msg : sqlite3_errmsg(st->db));
        sqlite3_free(msg);
        return -1;
    }
    return 0;
}

int sl_store_begin(struct sl_store *st, struct sl_err *err)
{
    return sl_store_exec(st, "BEGIN IMMEDIATE", err);
}

int sl_store_commit(struct sl_store *st, struct sl_err *err)
{
    return sl_store_exec(st, "COMMIT", err);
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
        return db_err(st, err, "cannot read the schema version");
    int rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(s);
        return db_err(st, err, "cannot read the schema version");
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
        if (sl_store_exec(st, sl_migrations[v], err) < 0 || sl_store_exec(st, bump, err) < 0) {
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
    if (sl_store_exec(st, "PRAGMA foreign_keys = ON", err) < 0 ||
        sl_store_exec(st, "PRAGMA journal_mode = WAL", err) < 0 ||
        sl_store_exec(st, "PRAGMA synchronous = NORMAL", err) < 0 ||
        sl_store_exec(st, "PRAGMA cache_size = -131072", err) < 0 || migrate(st, v, err) < 0) {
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

static int prepare(struct sl_store *st, const char *sql, sqlite3_stmt **s, struct sl_err *err)
{
    if (sqlite3_prepare_v2(st->db, sql, -1, s, NULL) != SQLITE_OK)
        return db_err(st, err, "cannot prepare a statement");
    return 0;
}

static int step_done(struct sl_store *st, sqlite3_stmt *s, struct sl_err *err, const char *what)
{
    int rc = sqlite3_step(s);
    if (rc != SQLITE_DONE) {
        db_err(st, err, what);
        sqlite3_reset(s);
        return -1;
    }
    sqlite3_reset(s);
    return 0;
}

int sl_store_set_add(struct sl_store *st, const char *name, const char *kind, int64_t seed,
                     const char *params_json, int64_t *set_id, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (prepare(st,
                "INSERT INTO motion_set (name, kind, seed, params, software_version) "
                "VALUES (?, ?, ?, ?, ?)",
                &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, kind, -1, SQLITE_STATIC);
    if (seed >= 0)
        sqlite3_bind_int64(s, 3, seed);
    else
        sqlite3_bind_null(s, 3);
    sqlite3_bind_text(s, 4, params_json, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 5, SL_VERSION, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    if (rc == SQLITE_CONSTRAINT)
        return sl_err_set(err, "%s: a motion set named '%s' already exists", st->path, name);
    if (rc != SQLITE_DONE)
        return db_err(st, err, "cannot add the motion set");
    *set_id = sqlite3_last_insert_rowid(st->db);
    return 0;
}

int sl_store_set_find(struct sl_store *st, const char *name, int64_t *set_id, int64_t *seed,
                      struct sl_err *err)
{
    sqlite3_stmt *s;
    if (prepare(st, "SELECT set_id, seed FROM motion_set WHERE name = ?", &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s), found = 1;
    if (rc == SQLITE_ROW) {
        *set_id = sqlite3_column_int64(s, 0);
        if (seed)
            *seed = sqlite3_column_type(s, 1) == SQLITE_NULL ? -1 : sqlite3_column_int64(s, 1);
        found = 0;
    } else if (rc != SQLITE_DONE) {
        found = -1;
        db_err(st, err, "cannot look up the motion set");
    }
    sqlite3_finalize(s);
    return found;
}

/* Sample blobs are float64 little-endian on every machine. */
static void to_le(const double *src, unsigned char *dst, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u;
        memcpy(&u, &src[i], 8);
        for (int b = 0; b < 8; b++)
            dst[8 * i + b] = (unsigned char)(u >> (8 * b));
    }
}

static void from_le(const unsigned char *src, double *dst, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u = 0;
        for (int b = 0; b < 8; b++)
            u |= (uint64_t)src[8 * i + b] << (8 * b);
        memcpy(&dst[i], &u, 8);
    }
}

int sl_store_motion_add(struct sl_store *st, int64_t set_id, int idx, const char *name,
                        const char *source, double dt_s, const double *acc, size_t n,
                        struct sl_err *err)
{
    double peak = 0.0;
    for (size_t i = 0; i < n; i++)
        peak = fabs(acc[i]) > peak ? fabs(acc[i]) : peak;
    unsigned char *blob = malloc(8 * n);
    if (!blob)
        return sl_err_set(err, "out of memory");
    to_le(acc, blob, n);
    sqlite3_stmt *s;
    if (prepare(st,
                "INSERT INTO motion (set_id, idx, name, source, dt_s, n_samples, peak_acc_ms2, "
                "acc_ms2) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                &s, err) < 0) {
        free(blob);
        return -1;
    }
    sqlite3_bind_int64(s, 1, set_id);
    sqlite3_bind_int(s, 2, idx);
    sqlite3_bind_text(s, 3, name, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 4, source, -1, SQLITE_STATIC);
    sqlite3_bind_double(s, 5, dt_s);
    sqlite3_bind_int64(s, 6, (sqlite3_int64)n);
    sqlite3_bind_double(s, 7, peak);
    sqlite3_bind_blob64(s, 8, blob, 8 * n, free);
    int rc = step_done(st, s, err, "cannot add a motion");
    sqlite3_finalize(s);
    return rc;
}

int sl_store_motions_load(struct sl_store *st, int64_t set_id, struct sl_motion_list *out,
                          struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    sqlite3_stmt *s;
    if (prepare(st,
                "SELECT motion_id, idx, name, source, dt_s, n_samples, acc_ms2 FROM motion "
                "WHERE set_id = ? ORDER BY idx",
                &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, set_id);
    size_t cap = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (out->count == cap) {
            cap = cap ? 2 * cap : 64;
            struct sl_motion *m = realloc(out->m, cap * sizeof *m);
            if (!m)
                goto oom;
            out->m = m;
        }
        struct sl_motion *m = &out->m[out->count];
        memset(m, 0, sizeof *m);
        out->count++;
        m->motion_id = sqlite3_column_int64(s, 0);
        m->idx = sqlite3_column_int(s, 1);
        m->name = strdup((const char *)sqlite3_column_text(s, 2));
        m->source = strdup((const char *)sqlite3_column_text(s, 3));
        m->dt_s = sqlite3_column_double(s, 4);
        m->n = (size_t)sqlite3_column_int64(s, 5);
        m->acc_ms2 = malloc(m->n * sizeof(double));
        if (!m->name || !m->source || !m->acc_ms2)
            goto oom;
        if ((size_t)sqlite3_column_bytes(s, 6) != 8 * m->n) {
            sqlite3_finalize(s);
            sl_motion_list_free(out);
            return sl_err_set(err, "%s: motion %lld is damaged (sample count)", st->path,
                              (long long)m->motion_id);
        }
        from_le(sqlite3_column_blob(s, 6), m->acc_ms2, m->n);
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        sl_motion_list_free(out);
        return db_err(st, err, "cannot read motions");
    }
    return 0;
oom:
    sqlite3_finalize(s);
    sl_motion_list_free(out);
    return sl_err_set(err, "out of memory");
}

void sl_motion_list_free(struct sl_motion_list *l)
{
    for (size_t i = 0; i < l->count; i++) {
        free(l->m[i].name);
        free(l->m[i].source);
        free(l->m[i].acc_ms2);
    }
    free(l->m);
    l->m = NULL;
    l->count = 0;
}

/* "[a,b,c]" with values printed to round-trip */
static char *json_array(const double *v, size_t n)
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

static int campaign_row(struct sl_store *st, const struct sl_campaign_meta *meta,
                        const struct sl_grid *g, int64_t *id, struct sl_err *err)
{
    char *hj = json_array(g->hpga_g, g->nh), *kj = json_array(g->k, g->nk);
    char *mj = json_array(g->mu_d, g->nmu);
    sqlite3_stmt *s = NULL;
    int rc = -1;
    if (!hj || !kj || !mj) {
        sl_err_set(err, "out of memory");
        goto out;
    }
    if (prepare(st,
                "INSERT INTO campaign (name, set_id, seed, mu_s, mu_d_source, "
                "friction_surface_id, friction_estimate, hpga_grid_g, k_grid, mu_d_grid, "
                "software_version) VALUES (coalesce(?, 'campaign-' || (SELECT coalesce(max("
                "campaign_id), 0) + 1 FROM campaign)), ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                &s, err) < 0)
        goto out;
    if (meta->name)
        sqlite3_bind_text(s, 1, meta->name, -1, SQLITE_STATIC);
    sqlite3_bind_int64(s, 2, meta->set_id);
    if (meta->seed >= 0)
        sqlite3_bind_int64(s, 3, meta->seed);
    if (meta->mu_s > 0)
        sqlite3_bind_double(s, 4, meta->mu_s);
    sqlite3_bind_text(s, 5, meta->mu_d_source, -1, SQLITE_STATIC);
    if (meta->friction_surface_id > 0)
        sqlite3_bind_int64(s, 6, meta->friction_surface_id);
    if (meta->friction_estimate)
        sqlite3_bind_text(s, 7, meta->friction_estimate, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 8, hj, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 9, kj, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 10, mj, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 11, meta->version, -1, SQLITE_STATIC);
    int r = sqlite3_step(s);
    if (r == SQLITE_CONSTRAINT)
        sl_err_set(err, "%s: a campaign named '%s' already exists", st->path,
                   meta->name ? meta->name : "?");
    else if (r != SQLITE_DONE)
        db_err(st, err, "cannot add the campaign");
    else {
        *id = sqlite3_last_insert_rowid(st->db);
        rc = 0;
    }
out:
    sqlite3_finalize(s);
    free(hj);
    free(kj);
    free(mj);
    return rc;
}

#define PRED_ROWS 100

static void bind_pred(sqlite3_stmt *s, int base, sqlite3_int64 cell, int64_t motion,
                      const struct sl_prediction *p)
{
    sqlite3_bind_int64(s, base + 1, cell);
    sqlite3_bind_int64(s, base + 2, motion);
    sqlite3_bind_double(s, base + 3, p->peak_disp_m);
    sqlite3_bind_double(s, base + 4, p->acc_at_peak_ms2);
    sqlite3_bind_double(s, base + 5, p->residual_disp_m);
    sqlite3_bind_double(s, base + 6, p->slide_time_s);
}

int sl_store_campaign_save(struct sl_store *st, const struct sl_campaign_meta *meta,
                           const struct sl_grid *g, const int64_t *motion_ids, size_t nm,
                           const struct sl_prediction *pred, const double *thresholds_in,
                           size_t nthr, int64_t *campaign_id, struct sl_err *err)
{
    size_t ncell = g->nmu * g->nh * g->nk;
    struct sl_cell *cells = calloc(ncell, sizeof *cells);
    size_t *counts = calloc(ncell * (nthr ? nthr : 1), sizeof *counts);
    double *thr_m = calloc(nthr ? nthr : 1, sizeof *thr_m);
    sqlite3_stmt *sp = NULL, *sp1 = NULL, *sc = NULL, *se = NULL, *st_thr = NULL;
    int rc = -1;
    /* predictions go in PRED_ROWS at a time: SQLite's cost is mostly per
     * statement (cursors, halting, constraint bookkeeping) */
    static const char one_sql[] = "INSERT INTO prediction VALUES (?, ?, ?, ?, ?, ?)";
    char pred_sql[sizeof one_sql + PRED_ROWS * 22];
    int len = snprintf(pred_sql, sizeof pred_sql, "%s", one_sql);
    for (int r = 1; r < PRED_ROWS; r++)
        len += snprintf(pred_sql + len, sizeof pred_sql - len, ", (?, ?, ?, ?, ?, ?)");
    if (!cells || !counts || !thr_m) {
        sl_err_set(err, "out of memory");
        goto out;
    }
    for (size_t t = 0; t < nthr; t++)
        thr_m[t] = thresholds_in[t] * 0.0254;
    for (size_t c = 0; c < ncell; c++)
        cells[c].n_exceed = counts + c * nthr;
    sl_campaign_cells(pred, nm, g, thr_m, nthr, cells);

    if (sl_store_begin(st, err) < 0)
        goto out;
    int64_t id;
    if (campaign_row(st, meta, g, &id, err) < 0)
        goto fail;
    if (prepare(st, "INSERT INTO campaign_threshold VALUES (?, ?)", &st_thr, err) < 0 ||
        prepare(st, pred_sql, &sp, err) < 0 || prepare(st, one_sql, &sp1, err) < 0 ||
        prepare(st,
                "INSERT INTO prediction_cell (campaign_id, mu_d, hpga_g, k, n, "
                "mean_peak_disp_m, mean_acc_at_peak_ms2) VALUES (?, ?, ?, ?, ?, ?, ?)",
                &sc, err) < 0 ||
        prepare(st, "INSERT INTO prediction_exceed VALUES (?, ?, ?)", &se, err) < 0)
        goto fail;
    for (size_t t = 0; t < nthr; t++) {
        sqlite3_bind_int64(st_thr, 1, id);
        sqlite3_bind_double(st_thr, 2, thresholds_in[t]);
        if (step_done(st, st_thr, err, "cannot add a threshold") < 0)
            goto fail;
    }
    for (size_t iu = 0; iu < g->nmu; iu++)
        for (size_t ih = 0; ih < g->nh; ih++)
            for (size_t ik = 0; ik < g->nk; ik++) {
                const struct sl_cell *c = &cells[(iu * g->nh + ih) * g->nk + ik];
                sqlite3_bind_int64(sc, 1, id);
                sqlite3_bind_double(sc, 2, g->mu_d[iu]);
                sqlite3_bind_double(sc, 3, g->hpga_g[ih]);
                sqlite3_bind_double(sc, 4, g->k[ik]);
                sqlite3_bind_int64(sc, 5, (sqlite3_int64)c->n);
                sqlite3_bind_double(sc, 6, c->mean_peak_disp_m);
                sqlite3_bind_double(sc, 7, c->mean_acc_at_peak_ms2);
                if (step_done(st, sc, err, "cannot add a cell") < 0)
                    goto fail;
                sqlite3_int64 cell = sqlite3_last_insert_rowid(st->db);
                for (size_t t = 0; t < nthr; t++) {
                    sqlite3_bind_int64(se, 1, cell);
                    sqlite3_bind_double(se, 2, thresholds_in[t]);
                    sqlite3_bind_int64(se, 3, (sqlite3_int64)c->n_exceed[t]);
                    if (step_done(st, se, err, "cannot add an exceedance count") < 0)
                        goto fail;
                }
                size_t im = 0;
                for (; im + PRED_ROWS <= nm; im += PRED_ROWS) {
                    for (int r = 0; r < PRED_ROWS; r++)
                        bind_pred(sp, 6 * r, cell, motion_ids[im + r],
                                  &pred[sl_grid_slot(g, im + r, iu, ih, ik)]);
                    if (step_done(st, sp, err, "cannot add predictions") < 0)
                        goto fail;
                }
                for (; im < nm; im++) {
                    bind_pred(sp1, 0, cell, motion_ids[im], &pred[sl_grid_slot(g, im, iu, ih, ik)]);
                    if (step_done(st, sp1, err, "cannot add a prediction") < 0)
                        goto fail;
                }
            }
    if (sl_store_commit(st, err) < 0)
        goto fail;
    *campaign_id = id;
    rc = 0;
    goto out;
fail:
    sl_store_rollback(st);
out:
    sqlite3_finalize(sp);
    sqlite3_finalize(sp1);
    sqlite3_finalize(sc);
    sqlite3_finalize(se);
    sqlite3_finalize(st_thr);
    free(cells);
    free(counts);
    free(thr_m);
    return rc;
}

static void bind_opt_double(sqlite3_stmt *s, int i, double v)
{
    if (isnan(v))
        sqlite3_bind_null(s, i);
    else
        sqlite3_bind_double(s, i, v);
}

static void bind_opt_text(sqlite3_stmt *s, int i, const char *v)
{
    if (v)
        sqlite3_bind_text(s, i, v, -1, SQLITE_STATIC);
    else
        sqlite3_bind_null(s, i);
}

int sl_store_run_begin(struct sl_store *st, const struct sl_run_new *r,
                       const struct sl_chanmap *map, int64_t *run_id, char **path,
                       struct sl_err *err)
{
    sqlite3_stmt *s = NULL, *c = NULL, *u = NULL;
    char *file = NULL;
    if (sl_store_begin(st, err) < 0)
        return -1;
    if (prepare(st,
                "INSERT INTO run (label, record_name, target_hpga_g, target_k, rep, "
                "driver_uri, rate_hz, channel_map, started_at, status) VALUES (?, ?, ?, ?, ?, "
                "?, ?, ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), 'recording')",
                &s, err) < 0)
        goto fail;
    bind_opt_text(s, 1, r->label);
    bind_opt_text(s, 2, r->record_name);
    bind_opt_double(s, 3, r->target_hpga_g);
    bind_opt_double(s, 4, r->target_k);
    if (r->rep >= 0)
        sqlite3_bind_int64(s, 5, r->rep);
    sqlite3_bind_text(s, 6, r->driver_uri, -1, SQLITE_STATIC);
    sqlite3_bind_double(s, 7, r->rate_hz);
    bind_opt_text(s, 8, r->channel_map);
    if (sqlite3_step(s) != SQLITE_DONE) {
        db_err(st, err, "cannot add the run");
        goto fail;
    }
    int64_t id = sqlite3_last_insert_rowid(st->db);
    size_t len = strlen(r->out_dir) + 32;
    if (!(file = malloc(len))) {
        sl_err_set(err, "out of memory");
        goto fail;
    }
    snprintf(file, len, "%s/run-%06lld.wav", r->out_dir, (long long)id);
    if (prepare(st, "UPDATE run SET file_path = ? WHERE run_id = ?", &u, err) < 0)
        goto fail;
    sqlite3_bind_text(u, 1, file, -1, SQLITE_STATIC);
    sqlite3_bind_int64(u, 2, id);
    if (step_done(st, u, err, "cannot set the run's file") < 0)
        goto fail;
    if (prepare(st,
                "INSERT INTO channel (run_id, idx, name, input, role, unit, scale, offset, "
                "poly, full_scale, range_index, aref) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                "?)",
                &c, err) < 0)
        goto fail;
    for (size_t i = 0; i < map->n; i++) {
        const struct sl_channel *ch = &map->ch[i];
        char poly[256] = "";
        size_t at = 0;
        for (int k = 0; k < ch->npoly; k++)
            at +=
                (size_t)snprintf(poly + at, sizeof poly - at, "%s%.17g", k ? "," : "", ch->poly[k]);
        sqlite3_bind_int64(c, 1, id);
        sqlite3_bind_int(c, 2, (int)i);
        sqlite3_bind_text(c, 3, ch->name, -1, SQLITE_STATIC);
        sqlite3_bind_int(c, 4, ch->input);
        sqlite3_bind_text(c, 5, sl_role_name(ch->role), -1, SQLITE_STATIC);
        sqlite3_bind_text(c, 6, sl_unit_name(ch->unit), -1, SQLITE_STATIC);
        if (ch->npoly) {
            sqlite3_bind_null(c, 7);
            sqlite3_bind_null(c, 8);
            sqlite3_bind_text(c, 9, poly, -1, SQLITE_TRANSIENT);
        } else {
            sqlite3_bind_double(c, 7, ch->scale);
            sqlite3_bind_double(c, 8, ch->offset);
            sqlite3_bind_null(c, 9);
        }
        if (ch->full_scale > 0)
            sqlite3_bind_double(c, 10, ch->full_scale);
        else
            sqlite3_bind_null(c, 10);
        if (ch->range >= 0)
            sqlite3_bind_int(c, 11, ch->range);
        else
            sqlite3_bind_null(c, 11);
        bind_opt_text(c, 12, ch->aref >= 0 ? sl_aref_name(ch->aref) : NULL);
        if (step_done(st, c, err, "cannot add a channel") < 0)
            goto fail;
        sqlite3_clear_bindings(c);
    }
    sqlite3_finalize(s);
    sqlite3_finalize(u);
    sqlite3_finalize(c);
    if (sl_store_commit(st, err) < 0) {
        free(file);
        sl_store_rollback(st);
        return -1;
    }
    *run_id = id;
    *path = file;
    return 0;
fail:
    sqlite3_finalize(s);
    sqlite3_finalize(u);
    sqlite3_finalize(c);
    free(file);
    sl_store_rollback(st);
    return -1;
}

int sl_store_run_end(struct sl_store *st, int64_t run_id, const char *status,
                     unsigned long long frames, const char *sha256, const char *message,
                     struct sl_err *err)
{
    sqlite3_stmt *s;
    if (prepare(st,
                "UPDATE run SET status = ?, frames = ?, sha256 = ?, message = ?, ended_at = "
                "coalesce(ended_at, strftime('%Y-%m-%dT%H:%M:%fZ', 'now')) WHERE run_id = ?",
                &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, status, -1, SQLITE_STATIC);
    sqlite3_bind_int64(s, 2, (sqlite3_int64)frames);
    bind_opt_text(s, 3, sha256);
    bind_opt_text(s, 4, message);
    sqlite3_bind_int64(s, 5, run_id);
    int rc = step_done(st, s, err, "cannot update the run");
    sqlite3_finalize(s);
    return rc;
}

int sl_store_reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                            const char *processing_json, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (prepare(st,
                "INSERT OR REPLACE INTO reduction (run_id, processing_version, processing, "
                "hpga_ms2, hpga_time_s, vpga_ms2, vpga_time_s, k, peak_disp_m, "
                "peak_disp_time_s, acc_at_peak_ms2, peak_block_acc_ms2, residual_disp_m, "
                "slide_time_s, mu_d_identified, mu_d_scatter, flags, hpga_deviation, "
                "k_deviation, mu_d_samples, pre_event_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, run_id);
    sqlite3_bind_int(s, 2, SL_REDUCE_VERSION);
    sqlite3_bind_text(s, 3, processing_json, -1, SQLITE_STATIC);
    const double v[] = {r->hpga_ms2,
                        r->hpga_time_s,
                        r->vpga_ms2,
                        r->vpga_time_s,
                        r->k,
                        r->peak_disp_m,
                        r->peak_disp_time_s,
                        r->acc_at_peak_ms2,
                        r->peak_block_acc_ms2,
                        r->residual_disp_m,
                        r->slide_time_s,
                        r->mu_d,
                        r->mu_d_scatter};
    for (int i = 0; i < 13; i++)
        bind_opt_double(s, 4 + i, v[i]);
    sqlite3_bind_text(s, 17, r->flags, -1, SQLITE_STATIC);
    bind_opt_double(s, 18, r->hpga_deviation);
    bind_opt_double(s, 19, r->k_deviation);
    sqlite3_bind_int64(s, 20, (sqlite3_int64)r->mu_d_samples);
    sqlite3_bind_double(s, 21, r->pre_event_used_s);
    int rc = step_done(st, s, err, "cannot store the reduction");
    sqlite3_finalize(s);
    return rc;
}
