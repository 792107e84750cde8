/* runs.c — runs, channels and reductions (see runs.h). */
#include "runs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>
#include <unistd.h>

#include "formats/chanmap.h"
#include "formats/runmeta.h"
#include "model/cells.h"
#include "model/err.h"
#include "model/paper.h"
#include "store/db.h"
#include "store/friction.h"
#include "store/store.h"

static int run_row(struct sl_store *st, const struct sl_run_new *r, int64_t *id, struct sl_err *err)
{
    sqlite3_stmt *s;
    int64_t surface = 0;
    if (sl_store_surface_make(st, r->surface ? r->surface : "default", NULL, &surface, err) < 0 ||
        sl_db_prepare(st,
                      "INSERT INTO run (label, record_name, target_hpga_g, target_k, rep, "
                      "driver_uri, rate_hz, channel_map, started_at, status, source_run_id, "
                      "source_store, source_sha256, surface_id, first_frame_utc, clock_source, "
                      "trigger, trigger_frame, pre_trigger_s, trigger_utc, plan_run_id) VALUES "
                      "(?, ?, ?, ?, ?, ?, ?, ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), "
                      "'recording', ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 12, surface);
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
    const struct sl_run_timing *t = r->timing;
    if (t) {
        sl_db_bind_opt_text(s, 13, *t->first_frame_utc ? t->first_frame_utc : NULL);
        sl_db_bind_opt_text(s, 14, t->clock);
        sl_db_bind_opt_text(s, 15, t->trigger);
        if (t->trigger_frame >= 0) {
            sqlite3_bind_int64(s, 16, t->trigger_frame);
            sl_db_bind_opt_double(s, 17, t->pre_trigger_s);
            sl_db_bind_opt_text(s, 18, t->trigger_utc);
        }
    }
    if (r->plan_run_id > 0)
        sqlite3_bind_int64(s, 19, r->plan_run_id);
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
                      "marker_right_m, sha256, driver_uri, record_name, coalesce(plan_run_id, 0), "
                      "(SELECT name FROM surface s WHERE s.surface_id = run.surface_id) "
                      "FROM run WHERE run_id = ?",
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
    ri->driver_uri = sl_db_col_strdup(s, 7, &oom);
    ri->record_name = sl_db_col_strdup(s, 8, &oom);
    ri->target_hpga_g = sl_db_col_opt_double(s, 2);
    ri->target_k = sl_db_col_opt_double(s, 3);
    ri->marker_left_m = sl_db_col_opt_double(s, 4);
    ri->marker_right_m = sl_db_col_opt_double(s, 5);
    ri->plan_run_id = sqlite3_column_int64(s, 9);
    ri->surface = sl_db_col_strdup(s, 10, &oom);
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
    free(ri->driver_uri);
    free(ri->record_name);
    free(ri->surface);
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

static int count_labelled(struct sl_store *st, const char *sql, const char *prefix, int64_t *n,
                          struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st, sql, &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, prefix, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW)
        *n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return rc == SQLITE_ROW ? 0 : sl_db_err(st, err, "cannot count the runs");
}

int sl_store_runs_count_labelled(struct sl_store *st, const char *prefix, int64_t *n,
                                 struct sl_err *err)
{
    return count_labelled(st, "SELECT count(*) FROM run WHERE substr(label, 1, length(?1)) = ?1",
                          prefix, n, err);
}

int sl_store_runs_count_others(struct sl_store *st, const char *prefix, int64_t *n,
                               struct sl_err *err)
{
    return count_labelled(st,
                          "SELECT count(*) FROM run WHERE label IS NULL OR substr(label, 1, "
                          "length(?1)) != ?1",
                          prefix, n, err);
}

static int rows_of(struct sl_store *st, int64_t only, struct sl_run_row **rows, size_t *n,
                   struct sl_err *err)
{
    *rows = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(
            st,
            "SELECT r.run_id, r.label, r.record_name, r.target_hpga_g, r.target_k, "
            "r.rep, r.status, coalesce(r.frames, 0), r.file_path, d.hpga_ms2, "
            "d.vpga_ms2, d.k, d.peak_disp_m, d.acc_at_peak_ms2, d.residual_disp_m, "
            "d.mu_d_identified, d.flags, c.surface, r.excluded_why, r.message, "
            "r.started_at, r.sha256, r.driver_uri, d.processing, d.reduced_at, "
            "r.rate_hz, d.mu_d_scatter, d.hpga_deviation, d.k_deviation, "
            "d.peak_disp_time_s, d.slide_time_s, r.marker_left_m, r.marker_right_m, "
            "coalesce(c.hard_reason, ''), coalesce(c.flag_reason, ''), r.channel_map, "
            "d.noise_rms_table_h, d.noise_rms_table_v, d.noise_rms_block_h, "
            "d.noise_rms_lvdt, d.k_peaks, d.spectrum_ratio_mean, d.spectrum_ratio_min, "
            "d.spectrum_ratio_max, d.spectrum_input, r.first_frame_utc, r.clock_source, "
            "r.trigger, r.trigger_frame, r.pre_trigger_s, r.trigger_utc, d.command_lag_ms, "
            "d.command_peak_ratio, coalesce(r.plan_run_id, 0), coalesce((SELECT p.name "
            "FROM plan_run q JOIN plan p USING (plan_id) WHERE q.plan_run_id = "
            "r.plan_run_id), '') , mf.mu_s, mf.mu_d, mf.peak_disp_m, mf.acc_at_peak_ms2, "
            "mf.residual_disp_m, mf.slide_time_s, mi.mu_s, mi.mu_d, mi.peak_disp_m, "
            "mi.acc_at_peak_ms2, mi.residual_disp_m, mi.slide_time_s, "
            "coalesce(mf.vertical, mi.vertical, ''), coalesce(mf.offset_h_ms2, mi.offset_h_ms2), "
            "coalesce(mf.offset_v_ms2, mi.offset_v_ms2), d.pre_event_s, d.noise_peak_table_h, "
            "d.noise_peak_table_v, d.noise_peak_block_h, d.noise_peak_lvdt FROM run r "
            "LEFT JOIN reduction d USING (run_id) JOIN run_count c USING (run_id) "
            "LEFT JOIN run_model mf ON mf.run_id = r.run_id AND mf.mu_source = 'friction' "
            "LEFT JOIN run_model mi ON mi.run_id = r.run_id AND mi.mu_source = 'identified' "
            "WHERE ?1 = 0 OR r.run_id = ?1 ORDER BY r.run_id",
            &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, only);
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
        struct sl_run_row *r = &(*rows)[(*n)++];
        *r = (struct sl_run_row){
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
            .surface = sl_db_col_strdup(s, 17, &oom),
            .excluded_why = sl_db_col_strdup(s, 18, &oom),
            .message = sl_db_col_strdup(s, 19, &oom),
            .started_at = sl_db_col_strdup(s, 20, &oom),
            .sha256 = sl_db_col_strdup(s, 21, &oom),
            .driver_uri = sl_db_col_strdup(s, 22, &oom),
            .processing = sl_db_col_strdup(s, 23, &oom),
            .reduced_at = sl_db_col_strdup(s, 24, &oom),
            .rate_hz = sqlite3_column_double(s, 25),
            .mu_d_scatter = sl_db_col_opt_double(s, 26),
            .hpga_deviation = sl_db_col_opt_double(s, 27),
            .k_deviation = sl_db_col_opt_double(s, 28),
            .peak_disp_time_s = sl_db_col_opt_double(s, 29),
            .slide_time_s = sl_db_col_opt_double(s, 30),
            .marker_left_m = sl_db_col_opt_double(s, 31),
            .marker_right_m = sl_db_col_opt_double(s, 32),
            .channel_map = sl_db_col_strdup(s, 35, &oom),
            .noise_rms = {sl_db_col_opt_double(s, 36), sl_db_col_opt_double(s, 37),
                          sl_db_col_opt_double(s, 38), sl_db_col_opt_double(s, 39)},
            .k_peaks = sl_db_col_opt_double(s, 40),
            .spectrum_ratio = {sl_db_col_opt_double(s, 41), sl_db_col_opt_double(s, 42),
                               sl_db_col_opt_double(s, 43)},
            .spectrum_input = sl_db_col_strdup(s, 44, &oom),
            .first_frame_utc = sl_db_col_strdup(s, 45, &oom),
            .clock_source = sl_db_col_strdup(s, 46, &oom),
            .trigger = sl_db_col_strdup(s, 47, &oom),
            .trigger_frame =
                sqlite3_column_type(s, 48) == SQLITE_NULL ? -1 : sqlite3_column_int64(s, 48),
            .pre_trigger_s = sl_db_col_opt_double(s, 49),
            .trigger_utc = sl_db_col_strdup(s, 50, &oom),
            .command_lag_ms = sl_db_col_opt_double(s, 51),
            .command_peak_ratio = sl_db_col_opt_double(s, 52),
            .plan_run_id = sqlite3_column_int64(s, 53),
            .plan = sl_db_col_strdup(s, 54, &oom),
            .mu_d_friction = NAN,
            .model_offset_h_ms2 = sl_db_col_opt_double(s, 68),
            .model_offset_v_ms2 = sl_db_col_opt_double(s, 69),
            .pre_event_s = sl_db_col_opt_double(s, 70),
            .noise_peak = {sl_db_col_opt_double(s, 71), sl_db_col_opt_double(s, 72),
                           sl_db_col_opt_double(s, 73), sl_db_col_opt_double(s, 74)},
        };
        for (int m = 0; m < SL_MODEL_SOURCES; m++) {
            double v[6];
            for (int q = 0; q < 6; q++)
                v[q] = sl_db_col_opt_double(s, 55 + 6 * m + q);
            r->model[m] = (struct sl_reduction_model){v[0], v[1], v[2], v[3], v[4], v[5]};
        }
        snprintf(r->model_vertical, sizeof r->model_vertical, "%s", sqlite3_column_text(s, 67));
        snprintf(r->hard_reason, sizeof r->hard_reason, "%s", sqlite3_column_text(s, 33));
        snprintf(r->flag_reason, sizeof r->flag_reason, "%s", sqlite3_column_text(s, 34));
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

int sl_store_runs_list(struct sl_store *st, struct sl_run_row **rows, size_t *n, struct sl_err *err)
{
    return rows_of(st, 0, rows, n, err);
}

int sl_store_run_row(struct sl_store *st, int64_t run_id, struct sl_run_row *row,
                     struct sl_err *err)
{
    struct sl_run_row *rows;
    size_t n;
    if (run_id <= 0)
        return 0;
    if (rows_of(st, run_id, &rows, &n, err) < 0)
        return -1;
    if (n == 1)
        *row = rows[0];
    free(rows);
    return n == 1;
}

void sl_run_rows_free(struct sl_run_row *rows, size_t n)
{
    for (size_t i = 0; i < n; i++)
        sl_run_row_free(&rows[i]);
    free(rows);
}

void sl_run_row_free(struct sl_run_row *r)
{
    char *const f[] = {r->label,        r->record_name, r->status,         r->file_path,
                       r->flags,        r->surface,     r->message,        r->excluded_why,
                       r->started_at,   r->sha256,      r->driver_uri,     r->processing,
                       r->reduced_at,   r->channel_map, r->spectrum_input, r->first_frame_utc,
                       r->clock_source, r->trigger,     r->trigger_utc,    r->plan};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        free(f[i]);
    memset(r, 0, sizeof *r);
}

/* the model at the run's achieved input, beside its reduction */
static int run_models_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                           struct sl_err *err)
{
    static const char *const source[SL_MODEL_SOURCES] = {"friction", "identified"};
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "DELETE FROM run_model WHERE run_id = ?", &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, run_id);
    int rc = sl_db_step_done(st, s, err, "cannot store the run's model");
    sqlite3_finalize(s);
    for (int m = 0; m < SL_MODEL_SOURCES && rc == 0; m++) {
        const struct sl_reduction_model *x = &r->model[m];
        if (isnan(x->mu_d))
            continue;
        if (sl_db_prepare(st,
                          "INSERT INTO run_model (run_id, mu_source, mu_s, mu_d, vertical, "
                          "offset_h_ms2, offset_v_ms2, peak_disp_m, acc_at_peak_ms2, "
                          "residual_disp_m, slide_time_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                          &s, err) < 0)
            return -1;
        sqlite3_bind_int64(s, 1, run_id);
        sqlite3_bind_text(s, 2, source[m], -1, SQLITE_STATIC);
        sqlite3_bind_double(s, 3, x->mu_s);
        sqlite3_bind_double(s, 4, x->mu_d);
        sqlite3_bind_text(s, 5, r->model_vertical ? "measured" : "none", -1, SQLITE_STATIC);
        sqlite3_bind_double(s, 6, r->model_offset_h_ms2);
        sl_db_bind_opt_double(s, 7, r->model_vertical ? r->model_offset_v_ms2 : NAN);
        sqlite3_bind_double(s, 8, x->peak_disp_m);
        sqlite3_bind_double(s, 9, x->acc_at_peak_ms2);
        sqlite3_bind_double(s, 10, x->residual_disp_m);
        sqlite3_bind_double(s, 11, x->slide_time_s);
        rc = sl_db_step_done(st, s, err, "cannot store the run's model");
        sqlite3_finalize(s);
    }
    return rc;
}

static int reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                          const char *processing_json, struct sl_err *err);

int sl_store_reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                            const char *processing_json, struct sl_err *err)
{
    /* the reduction and its model together, or neither */
    int own = !sl_store_in_transaction(st);
    if (own && sl_store_begin(st, err) < 0)
        return -1;
    int rc = reduction_save(st, run_id, r, processing_json, err);
    if (rc == 0)
        rc = run_models_save(st, run_id, r, err);
    if (own && rc == 0)
        rc = sl_store_commit(st, err);
    if (own && rc < 0)
        sl_store_rollback(st);
    return rc;
}

static int reduction_save(struct sl_store *st, int64_t run_id, const struct sl_reduction *r,
                          const char *processing_json, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "INSERT OR REPLACE INTO reduction (run_id, processing_version, processing, "
                      "hpga_ms2, hpga_time_s, vpga_ms2, vpga_time_s, k, peak_disp_m, "
                      "peak_disp_time_s, acc_at_peak_ms2, peak_block_acc_ms2, residual_disp_m, "
                      "slide_time_s, mu_d_identified, mu_d_scatter, flags, hpga_deviation, "
                      "k_deviation, mu_d_samples, pre_event_s, noise_rms_table_h, "
                      "noise_rms_table_v, noise_rms_block_h, noise_rms_lvdt, noise_peak_table_h, "
                      "noise_peak_table_v, noise_peak_block_h, noise_peak_lvdt, k_peaks, "
                      "spectrum_input, spectrum_ratio_mean, spectrum_ratio_min, "
                      "spectrum_ratio_max, command_lag_ms, command_peak_ratio) VALUES "
                      "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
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
        sl_db_bind_opt_double(s, 4 + i, v[i]);
    sqlite3_bind_text(s, 17, r->flags, -1, SQLITE_STATIC);
    sl_db_bind_opt_double(s, 18, r->hpga_deviation);
    sl_db_bind_opt_double(s, 19, r->k_deviation);
    sqlite3_bind_int64(s, 20, (sqlite3_int64)r->mu_d_samples);
    sqlite3_bind_double(s, 21, r->pre_event_used_s);
    for (int q = 0; q < 4; q++) {
        sl_db_bind_opt_double(s, 22 + q, r->noise_rms[q]);
        sl_db_bind_opt_double(s, 26 + q, r->noise_peak[q]);
    }
    sl_db_bind_opt_double(s, 30, r->k_peaks);
    sl_db_bind_opt_text(s, 31, *r->spectrum_input ? r->spectrum_input : NULL);
    sl_db_bind_opt_double(s, 32, r->spectrum_ratio_mean);
    sl_db_bind_opt_double(s, 33, r->spectrum_ratio_min);
    sl_db_bind_opt_double(s, 34, r->spectrum_ratio_max);
    sl_db_bind_opt_double(s, 35, r->command_lag_ms);
    sl_db_bind_opt_double(s, 36, r->command_peak_ratio);
    int rc = sl_db_step_done(st, s, err, "cannot store the reduction");
    sqlite3_finalize(s);
    return rc;
}

/* text into a fixed field, cut at a UTF-8 character's start */
static void field_copy(char *dst, size_t len, const unsigned char *src)
{
    size_t n = src ? strlen((const char *)src) : 0;
    if (n >= len) {
        n = len - 1;
        while (n > 0 && (src[n] & 0xC0) == 0x80)
            n--;
    }
    if (n)
        memcpy(dst, src, n);
    dst[n] = 0;
}

int sl_store_run_compare(struct sl_store *st, const char *surface, int include_flagged,
                         struct sl_run_vs_model **rows, size_t *n, struct sl_err *err)
{
    *rows = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT run_id, record_name, surface, target_hpga_g, target_k, hpga_g, k, "
                      "peak_disp_in, acc_at_peak_g, mu_d_identified, mu_d_friction, "
                      "model_peak_disp_in_friction, model_peak_disp_in_identified, "
                      "model_acc_at_peak_g_friction, model_acc_at_peak_g_identified, "
                      "ratio_friction, ratio_identified, coalesce(vertical, '') FROM run_compare "
                      "WHERE (?1 IS NULL OR surface = ?1) AND hard_reason IS NULL AND "
                      "(flag_reason IS NULL OR ?2) ORDER BY run_id",
                      &s, err) < 0)
        return -1;
    sl_db_bind_opt_text(s, 1, surface);
    sqlite3_bind_int(s, 2, include_flagged != 0);
    size_t cap = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 256;
            struct sl_run_vs_model *nr = realloc(*rows, cap * sizeof *nr);
            if (!nr) {
                sqlite3_finalize(s);
                free(*rows);
                *rows = NULL;
                *n = 0;
                return sl_err_set(err, "out of memory");
            }
            *rows = nr;
        }
        struct sl_run_vs_model *r = &(*rows)[(*n)++];
        memset(r, 0, sizeof *r);
        r->run_id = sqlite3_column_int64(s, 0);
        field_copy(r->record_name, sizeof r->record_name, sqlite3_column_text(s, 1));
        field_copy(r->surface, sizeof r->surface, sqlite3_column_text(s, 2));
        double *const v[] = {&r->target_hpga_g,
                             &r->target_k,
                             &r->hpga_g,
                             &r->k,
                             &r->peak_disp_in,
                             &r->acc_at_peak_g,
                             &r->mu_d_identified,
                             &r->mu_d_friction,
                             &r->model_peak_disp_in[0],
                             &r->model_peak_disp_in[1],
                             &r->model_acc_at_peak_g[0],
                             &r->model_acc_at_peak_g[1],
                             &r->ratio[0],
                             &r->ratio[1]};
        for (int q = 0; q < 14; q++)
            *v[q] = sl_db_col_opt_double(s, 3 + q);
        field_copy(r->vertical, sizeof r->vertical, sqlite3_column_text(s, 17));
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        free(*rows);
        *rows = NULL;
        *n = 0;
        return sl_db_err(st, err, "cannot read the runs against the model");
    }
    return 0;
}

int sl_store_run_counts(struct sl_store *st, const char *surface, struct sl_run_count **rows,
                        size_t *n, struct sl_err *err)
{
    *rows = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT c.run_id, r.surface_id, c.target_hpga_g, c.target_k, c.hpga_g, c.k, "
                      "c.peak_disp_in, c.acc_at_peak_g, coalesce(c.hard_reason, ''), "
                      "coalesce(c.flag_reason, '') FROM run_count c JOIN run r USING (run_id) "
                      "WHERE ?1 IS NULL OR c.surface = ?1 ORDER BY c.run_id",
                      &s, err) < 0)
        return -1;
    sl_db_bind_opt_text(s, 1, surface);
    size_t cap = 0;
    int rc, oom = 0;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 256;
            struct sl_run_count *nr = realloc(*rows, cap * sizeof *nr);
            if (!nr) {
                oom = 1;
                break;
            }
            *rows = nr;
        }
        struct sl_run_count *r = &(*rows)[(*n)++];
        *r = (struct sl_run_count){
            .run_id = sqlite3_column_int64(s, 0),
            .surface_id = sqlite3_column_int64(s, 1),
            .target_hpga_g = sl_db_col_opt_double(s, 2),
            .target_k = sl_db_col_opt_double(s, 3),
            .hpga_g = sl_db_col_opt_double(s, 4),
            .k = sl_db_col_opt_double(s, 5),
            .peak_disp_in = sl_db_col_opt_double(s, 6),
            .acc_at_peak_g = sl_db_col_opt_double(s, 7),
        };
        snprintf(r->hard_reason, sizeof r->hard_reason, "%s", sqlite3_column_text(s, 8));
        snprintf(r->flag_reason, sizeof r->flag_reason, "%s", sqlite3_column_text(s, 9));
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE) {
        free(*rows);
        *rows = NULL;
        *n = 0;
        return oom ? sl_err_set(err, "out of memory") : sl_db_err(st, err, "cannot read the runs");
    }
    return 0;
}

/* a column's value as the history keeps it: NULL, a whole number, a double
 * to 17 digits, or the text */
static char *value_text(sqlite3_stmt *s, int col, int *oom)
{
    char buf[64];
    switch (sqlite3_column_type(s, col)) {
    case SQLITE_NULL:
        return NULL;
    case SQLITE_INTEGER:
        snprintf(buf, sizeof buf, "%lld", (long long)sqlite3_column_int64(s, col));
        break;
    case SQLITE_FLOAT:
        snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(s, col));
        break;
    default:
        return sl_db_col_strdup(s, col, oom);
    }
    char *t = strdup(buf);
    *oom |= !t;
    return t;
}

static int edit_row(struct sl_store *st, int64_t run_id, const char *field, const char *old_value,
                    const char *new_value, const char *why, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "INSERT INTO run_edit (run_id, field, old_value, new_value, why) VALUES "
                      "(?, ?, ?, ?, ?)",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, run_id);
    sqlite3_bind_text(s, 2, field, -1, SQLITE_STATIC);
    sl_db_bind_opt_text(s, 3, old_value);
    sl_db_bind_opt_text(s, 4, new_value);
    sl_db_bind_opt_text(s, 5, why);
    int rc = sl_db_step_done(st, s, err, "cannot keep the run's history");
    sqlite3_finalize(s);
    return rc;
}

/* the fields a change may touch, their columns and how they read */
static const struct {
    const char *field, *read, *column;
    int text;
} change_fields[] = {
    {"label", "label", "label", 1},
    {"record_name", "record_name", "record_name", 1},
    {"target_hpga_g", "target_hpga_g", "target_hpga_g", 0},
    {"target_k", "target_k", "target_k", 0},
    {"rep", "rep", "rep", 0},
    {"surface", "(SELECT name FROM surface s WHERE s.surface_id = run.surface_id)", "surface_id",
     1},
    {"marker_left_m", "marker_left_m", "marker_left_m", 0},
    {"marker_right_m", "marker_right_m", "marker_right_m", 0},
    {"excluded_why", "excluded_why", "excluded_why", 1},
};

static int change_one(struct sl_store *st, int64_t run_id, const struct sl_run_change *c,
                      const char *why, struct sl_err *err)
{
    size_t f = 0, nf = sizeof change_fields / sizeof change_fields[0];
    while (f < nf && strcmp(change_fields[f].field, c->field))
        f++;
    if (f == nf)
        return sl_err_set(err, "a run has no field '%s' to change", c->field);
    char sql[256];
    snprintf(sql, sizeof sql, "SELECT %s FROM run WHERE run_id = ?", change_fields[f].read);
    sqlite3_stmt *s;
    if (sl_db_prepare(st, sql, &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, run_id);
    int rc = sqlite3_step(s), oom = 0;
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(s);
        return rc == SQLITE_DONE ? 0 : sl_db_err(st, err, "cannot read the run");
    }
    char *old = value_text(s, 0, &oom);
    sqlite3_finalize(s);
    char num[64], *new_value = NULL;
    if (!c->clear && change_fields[f].text) {
        new_value = (char *)c->text;
    } else if (!c->clear) {
        if (!strcmp(c->field, "rep"))
            snprintf(num, sizeof num, "%lld", (long long)llround(c->value));
        else
            snprintf(num, sizeof num, "%.17g", c->value);
        new_value = num;
    }
    int same = (!old && !new_value) || (old && new_value && !strcmp(old, new_value));
    int64_t surface = 0;
    rc = oom ? sl_err_set(err, "out of memory") : same ? 1 : 0;
    if (rc == 0 && !strcmp(c->field, "surface") && !c->clear &&
        sl_store_surface_make(st, c->text, NULL, &surface, err) < 0)
        rc = -1;
    if (rc == 0) {
        snprintf(sql, sizeof sql, "UPDATE run SET %s = ? WHERE run_id = ?",
                 change_fields[f].column);
        if (sl_db_prepare(st, sql, &s, err) < 0) {
            rc = -1;
        } else {
            if (c->clear)
                sqlite3_bind_null(s, 1);
            else if (!strcmp(c->field, "surface"))
                sqlite3_bind_int64(s, 1, surface);
            else if (change_fields[f].text)
                sqlite3_bind_text(s, 1, c->text, -1, SQLITE_STATIC);
            else if (!strcmp(c->field, "rep"))
                sqlite3_bind_int64(s, 1, llround(c->value));
            else
                sqlite3_bind_double(s, 1, c->value);
            sqlite3_bind_int64(s, 2, run_id);
            rc = sl_db_step_done(st, s, err, "cannot change the run");
            sqlite3_finalize(s);
        }
        if (rc == 0)
            rc = edit_row(st, run_id, c->field, old, new_value, why, err) < 0 ? -1 : 1;
    }
    free(old);
    return rc;
}

int sl_store_run_change(struct sl_store *st, int64_t run_id, const struct sl_run_change *c,
                        size_t n, const char *why, struct sl_err *err)
{
    int own = sl_store_in_transaction(st) ? 0 : 1;
    if (own && sl_store_begin(st, err) < 0)
        return -1;
    int rc = 1;
    for (size_t i = 0; i < n && rc == 1; i++)
        rc = change_one(st, run_id, &c[i], why, err);
    if (n == 0) { /* is there such a run? */
        struct sl_run_info ri;
        rc = sl_store_run_get(st, run_id, &ri, err);
        if (rc == 1)
            sl_run_info_free(&ri);
    }
    if (own && rc == 1 && sl_store_commit(st, err) < 0)
        rc = -1;
    if (own && rc != 1)
        sl_store_rollback(st);
    return rc;
}

int sl_store_run_delete(struct sl_store *st, int64_t run_id, char **file, struct sl_err *err)
{
    *file = NULL;
    struct sl_run_info ri;
    if (sl_store_begin(st, err) < 0)
        return -1;
    int rc = sl_store_run_get(st, run_id, &ri, err);
    if (rc == 1) {
        if (strcmp(ri.status, "failed") && strcmp(ri.status, "aborted"))
            rc = sl_err_set(err,
                            "run %lld is %s: only a failed or aborted run can be deleted (runs "
                            "exclude keeps it out of the counts)",
                            (long long)run_id, ri.status);
        sqlite3_stmt *s;
        if (rc == 1 && sl_db_prepare(st, "DELETE FROM run WHERE run_id = ?", &s, err) == 0) {
            sqlite3_bind_int64(s, 1, run_id);
            rc = sl_db_step_done(st, s, err, "cannot delete the run") < 0 ? -1 : 1;
            sqlite3_finalize(s);
        } else if (rc == 1) {
            rc = -1;
        }
        if (rc == 1 && edit_row(st, run_id, "deleted", ri.status, NULL, NULL, err) < 0)
            rc = -1;
        if (rc == 1) {
            *file = ri.file_path;
            ri.file_path = NULL;
        }
        sl_run_info_free(&ri);
    }
    if (rc == 1 && sl_store_commit(st, err) < 0)
        rc = -1;
    if (rc != 1) {
        sl_store_rollback(st);
        free(*file);
        *file = NULL;
    }
    return rc;
}

int sl_store_run_edits(struct sl_store *st, int64_t run_id, struct sl_run_edit **edits, size_t *n,
                       struct sl_err *err)
{
    *edits = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT at, field, old_value, new_value, why FROM run_edit WHERE run_id = ? "
                      "ORDER BY edit_id",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, run_id);
    size_t cap = 0;
    int rc, oom = 0;
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 16;
            struct sl_run_edit *ne = realloc(*edits, cap * sizeof *ne);
            if (!ne) {
                oom = 1;
                break;
            }
            *edits = ne;
        }
        (*edits)[(*n)++] =
            (struct sl_run_edit){sl_db_col_strdup(s, 0, &oom), sl_db_col_strdup(s, 1, &oom),
                                 sl_db_col_strdup(s, 2, &oom), sl_db_col_strdup(s, 3, &oom),
                                 sl_db_col_strdup(s, 4, &oom)};
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE) {
        sl_run_edits_free(*edits, *n);
        *edits = NULL;
        *n = 0;
        return oom ? sl_err_set(err, "out of memory")
                   : sl_db_err(st, err, "cannot read the run's history");
    }
    return 0;
}

void sl_run_edits_free(struct sl_run_edit *edits, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(edits[i].at);
        free(edits[i].field);
        free(edits[i].old_value);
        free(edits[i].new_value);
        free(edits[i].why);
    }
    free(edits);
}

int sl_store_reduction_numbers(struct sl_store *st, int64_t run_id, const char *const *paths,
                               size_t n, double *out, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT json_extract(processing, ?2) FROM reduction WHERE run_id = ?1 AND "
                      "json_valid(processing)",
                      &s, err) < 0)
        return -1;
    int found = 1;
    for (size_t i = 0; i < n && found == 1; i++) {
        sqlite3_reset(s);
        sqlite3_bind_int64(s, 1, run_id);
        sqlite3_bind_text(s, 2, paths[i], -1, SQLITE_STATIC);
        int rc = sqlite3_step(s);
        if (rc == SQLITE_ROW) {
            int t = sqlite3_column_type(s, 0);
            out[i] = t == SQLITE_INTEGER || t == SQLITE_FLOAT ? sqlite3_column_double(s, 0) : NAN;
        } else {
            found = rc == SQLITE_DONE ? 0 : sl_db_err(st, err, "cannot read the reduction");
        }
    }
    sqlite3_finalize(s);
    return found;
}
