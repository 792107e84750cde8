/* runs.c — runs, channels and reductions (see runs.h). */
#include "runs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>
#include <unistd.h>

#include "formats/chanmap.h"
#include "model/err.h"
#include "model/paper.h"
#include "store/db.h"
#include "store/store.h"

static int run_row(struct sl_store *st, const struct sl_run_new *r, int64_t *id, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "INSERT INTO run (label, record_name, target_hpga_g, target_k, rep, "
                      "driver_uri, rate_hz, channel_map, started_at, status, source_run_id, "
                      "source_store, source_sha256) VALUES (?, ?, ?, ?, ?, ?, ?, ?, "
                      "strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), 'recording', ?, ?, ?)",
                      &s, err) < 0)
        return -1;
    sl_db_bind_opt_text(s, 1, r->label);
    sl_db_bind_opt_text(s, 2, r->record_name);
    sl_db_bind_opt_double(s, 3, r->target_hpga_g);
    sl_db_bind_opt_double(s, 4, r->target_k);
    if (r->rep >= 0)
        sqlite3_bind_int64(s, 5, r->rep);
    sqlite3_bind_text(s, 6, r->driver_uri, -1, SQLITE_STATIC);
    sqlite3_bind_double(s, 7, r->rate_hz);
    sl_db_bind_opt_text(s, 8, r->channel_map);
    if (r->source_run_id > 0) {
        sqlite3_bind_int64(s, 9, r->source_run_id);
        sl_db_bind_opt_text(s, 10, r->source_store);
        sl_db_bind_opt_text(s, 11, r->source_sha256);
    }
    int rc = sl_db_step_done(st, s, err, "cannot add the run");
    sqlite3_finalize(s);
    if (rc == 0)
        *id = sqlite3_last_insert_rowid(st->db);
    return rc;
}

static int set_file(struct sl_store *st, int64_t id, const char *file, struct sl_err *err)
{
    sqlite3_stmt *u;
    if (sl_db_prepare(st, "UPDATE run SET file_path = ? WHERE run_id = ?", &u, err) < 0)
        return -1;
    sl_db_bind_opt_text(u, 1, file);
    sqlite3_bind_int64(u, 2, id);
    int rc = sl_db_step_done(st, u, err, "cannot set the run's file");
    sqlite3_finalize(u);
    return rc;
}

static int channel_rows(struct sl_store *st, int64_t id, const struct sl_chanmap *map,
                        struct sl_err *err)
{
    sqlite3_stmt *c;
    if (sl_db_prepare(st,
                      "INSERT INTO channel (run_id, idx, name, input, role, unit, scale, offset, "
                      "poly, full_scale, range_index, aref) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                      "?, ?)",
                      &c, err) < 0)
        return -1;
    int rc = 0;
    for (size_t i = 0; i < map->n && rc == 0; i++) {
        const struct sl_channel *ch = &map->ch[i];
        char poly[SL_MAX_POLY * 26] = "";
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
            sqlite3_bind_text(c, 9, poly, -1, SQLITE_TRANSIENT);
        } else {
            sqlite3_bind_double(c, 7, ch->scale);
            sqlite3_bind_double(c, 8, ch->offset);
        }
        if (ch->full_scale > 0)
            sqlite3_bind_double(c, 10, ch->full_scale);
        if (ch->range >= 0)
            sqlite3_bind_int(c, 11, ch->range);
        sl_db_bind_opt_text(c, 12, ch->aref >= 0 ? sl_aref_name(ch->aref) : NULL);
        rc = sl_db_step_done(st, c, err, "cannot add a channel");
        sqlite3_clear_bindings(c);
    }
    sqlite3_finalize(c);
    return rc;
}

/* The run's file: the path to open (absolute), and the one kept, relative
 * to the store's folder when the file is inside it. */
static int file_paths(struct sl_store *st, const char *out_dir, int64_t id, char **open_path,
                      char **kept, struct sl_err *err)
{
    char ident[33], name[64];
    if (sl_store_identity(st, ident, err) < 0)
        return -1;
    snprintf(name, sizeof name, "run-%06lld-%.8s.wav", (long long)id, ident);
    char *out = realpath(out_dir, NULL), *dir = sl_db_dir(st);
    char *sdir = dir ? realpath(dir, NULL) : NULL;
    free(dir);
    int rc = -1;
    if (!out) {
        sl_err_set(err, "%s: %s", out_dir, strerror(errno));
        goto done;
    }
    size_t lo = strlen(out), ld = sdir ? strlen(sdir) : 0, len = lo + strlen(name) + 2;
    *open_path = malloc(len);
    *kept = malloc(len);
    if (!*open_path || !*kept) {
        free(*open_path);
        free(*kept);
        sl_err_set(err, "out of memory");
        goto done;
    }
    snprintf(*open_path, len, "%s/%s", out, name);
    if (sdir && !strncmp(out, sdir, ld) && (out[ld] == 0 || out[ld] == '/' || ld == 1)) {
        const char *rel = ld == 1 ? out + 1 : out + ld + (out[ld] == '/');
        snprintf(*kept, len, "%s%s%s", rel, *rel ? "/" : "", name);
    } else {
        snprintf(*kept, len, "%s", *open_path);
    }
    rc = 0;
done:
    free(out);
    free(sdir);
    return rc;
}

int sl_store_run_begin(struct sl_store *st, const struct sl_run_new *r,
                       const struct sl_chanmap *map,
                       int (*create)(void *user, int64_t run_id, const char *path,
                                     struct sl_err *err),
                       void *user, int64_t *run_id, char **path, struct sl_err *err)
{
    if (sl_store_begin(st, err) < 0)
        return -1;
    int64_t id = 0;
    char *file = NULL, *kept = NULL;
    if (run_row(st, r, &id, err) < 0 || file_paths(st, r->out_dir, id, &file, &kept, err) < 0 ||
        set_file(st, id, kept, err) < 0 || channel_rows(st, id, map, err) < 0 ||
        (create && create(user, id, file, err) < 0))
        goto fail;
    if (sl_store_commit(st, err) < 0) {
        if (create)
            unlink(file); /* nothing refers to it */
        goto fail;
    }
    free(kept);
    *run_id = id;
    *path = file;
    return 0;
fail:
    free(file);
    free(kept);
    sl_store_rollback(st);
    return -1;
}

int sl_store_run_end(struct sl_store *st, int64_t run_id, const char *status,
                     unsigned long long frames, const char *sha256, const char *message,
                     struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "UPDATE run SET status = ?, frames = ?, sha256 = ?, message = ?, ended_at = "
                      "coalesce(ended_at, strftime('%Y-%m-%dT%H:%M:%fZ', 'now')) WHERE run_id = ?",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, status, -1, SQLITE_STATIC);
    sqlite3_bind_int64(s, 2, (sqlite3_int64)frames);
    sl_db_bind_opt_text(s, 3, sha256);
    sl_db_bind_opt_text(s, 4, message);
    sqlite3_bind_int64(s, 5, run_id);
    int rc = sl_db_step_done(st, s, err, "cannot update the run");
    sqlite3_finalize(s);
    return rc;
}

int sl_store_run_unstarted(struct sl_store *st, int64_t run_id, const char *message,
                           struct sl_err *err)
{
    if (sl_store_begin(st, err) < 0)
        return -1;
    if (sl_store_run_end(st, run_id, "failed", 0, NULL, message, err) < 0 ||
        set_file(st, run_id, NULL, err) < 0 || sl_store_commit(st, err) < 0) {
        sl_store_rollback(st);
        return -1;
    }
    return 0;
}

int sl_store_run_get(struct sl_store *st, int64_t run_id, struct sl_run_info *ri,
                     struct sl_err *err)
{
    memset(ri, 0, sizeof *ri);
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT status, file_path, target_hpga_g, target_k, marker_left_m, "
                      "marker_right_m, sha256 FROM run WHERE run_id = ?",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, run_id);
    int rc = sqlite3_step(s), oom = 0;
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(s);
        return rc == SQLITE_DONE ? 0 : sl_db_err(st, err, "cannot read the run");
    }
    ri->run_id = run_id;
    ri->status = sl_db_col_strdup(s, 0, &oom);
    char *kept = sl_db_col_strdup(s, 1, &oom);
    ri->file_path = kept ? sl_store_resolve(st, kept) : NULL;
    oom |= !ri->file_path;
    free(kept);
    ri->sha256 = sl_db_col_strdup(s, 6, &oom);
    ri->target_hpga_g = sl_db_col_opt_double(s, 2);
    ri->target_k = sl_db_col_opt_double(s, 3);
    ri->marker_left_m = sl_db_col_opt_double(s, 4);
    ri->marker_right_m = sl_db_col_opt_double(s, 5);
    sqlite3_finalize(s);
    if (oom) {
        sl_run_info_free(ri);
        return sl_err_set(err, "out of memory");
    }
    return 1;
}

void sl_run_info_free(struct sl_run_info *ri)
{
    free(ri->status);
    free(ri->file_path);
    free(ri->sha256);
    memset(ri, 0, sizeof *ri);
}

void sl_run_refs_free(struct sl_run_ref *runs, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(runs[i].file_path);
        free(runs[i].record_name);
    }
    free(runs);
}

/* rows of (run_id, file_path, record_name) */
static int refs(struct sl_store *st, sqlite3_stmt *s, struct sl_run_ref **runs, size_t *n,
                struct sl_err *err)
{
    *runs = NULL;
    *n = 0;
    size_t cap = 0;
    int rc, oom = 0;
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 64;
            struct sl_run_ref *nr = realloc(*runs, cap * sizeof *nr);
            if (!nr) {
                oom = 1;
                break;
            }
            *runs = nr;
        }
        char *kept = sl_db_col_strdup(s, 1, &oom);
        char *path = kept ? sl_store_resolve(st, kept) : NULL;
        oom |= !path;
        free(kept);
        (*runs)[(*n)++] =
            (struct sl_run_ref){sqlite3_column_int64(s, 0), path, sl_db_col_strdup(s, 2, &oom)};
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE) {
        sl_run_refs_free(*runs, *n);
        *runs = NULL;
        *n = 0;
        return oom ? sl_err_set(err, "out of memory") : sl_db_err(st, err, "cannot read the runs");
    }
    return 0;
}

int sl_store_runs_recording(struct sl_store *st, struct sl_run_ref **runs, size_t *n,
                            struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT run_id, file_path, record_name FROM run WHERE status = 'recording' "
                      "ORDER BY run_id",
                      &s, err) < 0)
        return -1;
    return refs(st, s, runs, n, err);
}

int sl_store_run_mark_interrupted(struct sl_store *st, int64_t run_id, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "UPDATE run SET status = 'interrupted' WHERE run_id = ? AND status = "
                      "'recording'",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, run_id);
    int rc = sl_db_step_done(st, s, err, "cannot mark the run interrupted");
    sqlite3_finalize(s);
    return rc;
}

int sl_store_runs_strongest(struct sl_store *st, double k, size_t max, struct sl_run_ref **runs,
                            size_t *n, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT min(run_id), '', record_name FROM run_result WHERE target_hpga_g = "
                      "(SELECT max(target_hpga_g) FROM run_result) AND abs(target_k - ?) < ? "
                      "GROUP BY record_name ORDER BY 1 LIMIT ?",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_double(s, 1, k);
    sqlite3_bind_double(s, 2, SL_GRID_EPS);
    sqlite3_bind_int64(s, 3, (sqlite3_int64)max);
    return refs(st, s, runs, n, err);
}

int sl_store_runs_reducible(struct sl_store *st, int64_t **ids, size_t *n, struct sl_err *err)
{
    *ids = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT run_id FROM run WHERE file_path IS NOT NULL AND status != "
                      "'recording' ORDER BY run_id",
                      &s, err) < 0)
        return -1;
    size_t cap = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 256;
            int64_t *ni = realloc(*ids, cap * sizeof *ni);
            if (!ni) {
                rc = SQLITE_NOMEM;
                break;
            }
            *ids = ni;
        }
        (*ids)[(*n)++] = sqlite3_column_int64(s, 0);
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        free(*ids);
        *ids = NULL;
        *n = 0;
        return rc == SQLITE_NOMEM ? sl_err_set(err, "out of memory")
                                  : sl_db_err(st, err, "cannot read the runs");
    }
    return 0;
}

int sl_store_runs_count_labelled(struct sl_store *st, const char *prefix, int64_t *n,
                                 struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "SELECT count(*) FROM run WHERE substr(label, 1, length(?1)) = ?1", &s,
                      err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, prefix, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW)
        *n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return rc == SQLITE_ROW ? 0 : sl_db_err(st, err, "cannot count the runs");
}

int sl_store_run_set_markers(struct sl_store *st, int64_t run_id, double left_m, double right_m,
                             struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "UPDATE run SET marker_left_m = coalesce(?, marker_left_m), "
                      "marker_right_m = coalesce(?, marker_right_m) WHERE run_id = ?",
                      &s, err) < 0)
        return -1;
    sl_db_bind_opt_double(s, 1, left_m);
    sl_db_bind_opt_double(s, 2, right_m);
    sqlite3_bind_int64(s, 3, run_id);
    int rc = sl_db_step_done(st, s, err, "cannot store the markers");
    sqlite3_finalize(s);
    if (rc < 0)
        return -1;
    return sqlite3_changes(st->db) > 0;
}

int sl_store_runs_list(struct sl_store *st, struct sl_run_row **rows, size_t *n, struct sl_err *err)
{
    *rows = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT run_id, label, record_name, target_hpga_g, target_k, rep, status, "
                      "coalesce(frames, 0), file_path, r.hpga_ms2, r.vpga_ms2, r.k, "
                      "r.peak_disp_m, r.acc_at_peak_ms2, r.residual_disp_m, r.mu_d_identified, "
                      "r.flags FROM run LEFT JOIN reduction r USING (run_id) ORDER BY run_id",
                      &s, err) < 0)
        return -1;
    size_t cap = 0;
    int rc, oom = 0;
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 256;
            struct sl_run_row *nr = realloc(*rows, cap * sizeof *nr);
            if (!nr) {
                oom = 1;
                break;
            }
            *rows = nr;
        }
        (*rows)[(*n)++] = (struct sl_run_row){
            .run_id = sqlite3_column_int64(s, 0),
            .label = sl_db_col_strdup(s, 1, &oom),
            .record_name = sl_db_col_strdup(s, 2, &oom),
            .target_hpga_g = sl_db_col_opt_double(s, 3),
            .target_k = sl_db_col_opt_double(s, 4),
            .rep = sqlite3_column_type(s, 5) == SQLITE_NULL ? -1 : sqlite3_column_int64(s, 5),
            .status = sl_db_col_strdup(s, 6, &oom),
            .frames = sqlite3_column_int64(s, 7),
            .file_path = sl_db_col_strdup(s, 8, &oom),
            .hpga_ms2 = sl_db_col_opt_double(s, 9),
            .vpga_ms2 = sl_db_col_opt_double(s, 10),
            .k = sl_db_col_opt_double(s, 11),
            .peak_disp_m = sl_db_col_opt_double(s, 12),
            .acc_at_peak_ms2 = sl_db_col_opt_double(s, 13),
            .residual_disp_m = sl_db_col_opt_double(s, 14),
            .mu_d = sl_db_col_opt_double(s, 15),
            .flags = sl_db_col_strdup(s, 16, &oom),
        };
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE) {
        sl_run_rows_free(*rows, *n);
        *rows = NULL;
        *n = 0;
        return oom ? sl_err_set(err, "out of memory") : sl_db_err(st, err, "cannot read the runs");
    }
    return 0;
}

void sl_run_rows_free(struct sl_run_row *rows, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(rows[i].label);
        free(rows[i].record_name);
        free(rows[i].status);
        free(rows[i].file_path);
        free(rows[i].flags);
    }
    free(rows);
}

int sl_store_reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                            const char *processing_json, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "INSERT OR REPLACE INTO reduction (run_id, processing_version, processing, "
                      "hpga_ms2, hpga_time_s, vpga_ms2, vpga_time_s, k, peak_disp_m, "
                      "peak_disp_time_s, acc_at_peak_ms2, peak_block_acc_ms2, residual_disp_m, "
                      "slide_time_s, mu_d_identified, mu_d_scatter, flags, hpga_deviation, "
                      "k_deviation, mu_d_samples, pre_event_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, "
                      "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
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
        sl_db_bind_opt_double(s, 4 + i, v[i]);
    sqlite3_bind_text(s, 17, r->flags, -1, SQLITE_STATIC);
    sl_db_bind_opt_double(s, 18, r->hpga_deviation);
    sl_db_bind_opt_double(s, 19, r->k_deviation);
    sqlite3_bind_int64(s, 20, (sqlite3_int64)r->mu_d_samples);
    sqlite3_bind_double(s, 21, r->pre_event_used_s);
    int rc = sl_db_step_done(st, s, err, "cannot store the reduction");
    sqlite3_finalize(s);
    return rc;
}
