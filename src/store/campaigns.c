/* campaigns.c — campaigns, their predictions and cells (see campaigns.h). */
#include "campaigns.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "model/paper.h"
#include "model/units.h"
#include "store/db.h"
#include "store/friction.h"
#include "store/store.h"

/* a JSON string's body: quotes, backslashes and control characters escaped */
static size_t json_escape(char *out, size_t cap, const char *s)
{
    size_t len = 0;
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        char tmp[8];
        const char *put = tmp;
        if (c == '"' || c == '\\')
            snprintf(tmp, sizeof tmp, "\\%c", c);
        else if (c < 0x20)
            snprintf(tmp, sizeof tmp, "\\u%04x", c);
        else
            tmp[0] = (char)c, tmp[1] = 0;
        for (; *put; put++, len++)
            if (len + 1 < cap)
                out[len] = *put;
    }
    if (cap)
        out[len < cap ? len : cap - 1] = 0;
    return len;
}

/* printf into a string of the right size (malloc'd), NULL out of memory */
static char *format_alloc(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static char *format_alloc(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int len = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *out = len >= 0 ? malloc((size_t)len + 1) : NULL;
    if (out) {
        va_start(ap, fmt);
        vsnprintf(out, (size_t)len + 1, fmt, ap);
        va_end(ap);
    }
    return out;
}

/* The friction estimate a campaign's mu_d came from, as it is kept in the
 * campaign (malloc'd). The report reads it back with json_extract. */
static char *dist_json(const struct sl_campaign_meta *m)
{
    const struct sl_mu_d_dist *d = m->dist;
    size_t nh = json_escape(NULL, 0, m->dist_how) + 1;
    char *how = malloc(nh);
    char *vals = d->draw == SL_MU_D_EMPIRICAL ? sl_db_json_array(d->values, d->nvalues) : NULL;
    char *out = NULL;
    if (how && (vals || d->draw != SL_MU_D_EMPIRICAL)) {
        json_escape(how, nh, m->dist_how);
        out = format_alloc("{\"source\":\"%s\",\"draw\":\"%s\",\"centre\":%.17g,\"sd\":%.17g,"
                           "\"seed\":%llu,\"how\":\"%s\"%s%s}",
                           m->dist_source, d->draw == SL_MU_D_EMPIRICAL ? "empirical" : "normal",
                           d->centre, d->sd, (unsigned long long)d->seed, how,
                           vals ? ",\"values\":" : "", vals ? vals : "");
    }
    free(how);
    free(vals);
    return out;
}

static char *friction_json(const struct sl_surface_friction *f)
{
    size_t ns = json_escape(NULL, 0, f->surface) + 1;
    char *surface = malloc(ns);
    if (!surface)
        return NULL;
    json_escape(surface, ns, f->surface);
    const struct sl_friction_estimate *e = &f->est;
    const char *source =
        e->scale == SL_PAPER_MU_D_OVER_MU_S ? SL_PAPER_MU_D_OVER_MU_S_SOURCE : "given with --scale";
    char *out = format_alloc(
        "{\"surface\":\"%s\",\"pull\":{\"n\":%d,\"mu_s\":%.17g,\"tests\":[%s]},"
        "\"tilt\":{\"n\":%d,\"mu_s\":%.17g,\"tests\":[%s]},\"mu_s\":%.17g,"
        "\"averaging\":\"mean of the method means\",\"scale\":%.17g,\"scale_source\":\"%s\","
        "\"mu_d\":%.17g}",
        surface, e->n[SL_FRICTION_PULL],
        e->n[SL_FRICTION_PULL] ? e->mu_s_method[SL_FRICTION_PULL] : 0.0, f->tests[SL_FRICTION_PULL],
        e->n[SL_FRICTION_TILT], e->n[SL_FRICTION_TILT] ? e->mu_s_method[SL_FRICTION_TILT] : 0.0,
        f->tests[SL_FRICTION_TILT], e->mu_s, e->scale, source, e->mu_d);
    free(surface);
    return out;
}

/* 1 when the campaign of that name is being written */
static int name_writing(struct sl_store *st, const char *name)
{
    sqlite3_stmt *s;
    if (!name ||
        sqlite3_prepare_v2(st->db, "SELECT 1 FROM campaign WHERE name = ? AND status = 'writing'",
                           -1, &s, NULL) != SQLITE_OK)
        return 0;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int found = sqlite3_step(s) == SQLITE_ROW;
    sqlite3_finalize(s);
    return found;
}

static int campaign_row(struct sl_store *st, const struct sl_campaign_meta *meta,
                        const struct sl_grid *g, int64_t *id, struct sl_err *err)
{
    char *hj = sl_db_json_array(g->hpga_g, g->nh), *kj = sl_db_json_array(g->k, g->nk);
    char *mj = sl_db_json_array(g->mu_d, g->nmu);
    char *fj = meta->friction ? friction_json(meta->friction) : NULL;
    char *dj = meta->dist ? dist_json(meta) : NULL;
    sqlite3_stmt *s = NULL;
    int rc = -1;
    if (!hj || !kj || !mj || (meta->friction && !fj) || (meta->dist && !dj)) {
        sl_err_set(err, "out of memory");
        goto out;
    }
    if (sl_db_prepare(st,
                      "INSERT INTO campaign (name, set_id, seed, mu_s, mu_d_source, "
                      "friction_surface_id, friction_estimate, hpga_grid_g, k_grid, mu_d_grid, "
                      "software_version, status, slope_deg, mu_d_dist) VALUES (coalesce(?, "
                      "'campaign-' || (SELECT coalesce(max(campaign_id), 0) + 1 FROM campaign)), "
                      "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'writing', ?, ?)",
                      &s, err) < 0)
        goto out;
    sl_db_bind_opt_text(s, 1, meta->name);
    sqlite3_bind_int64(s, 2, meta->set_id);
    if (meta->seed >= 0)
        sqlite3_bind_int64(s, 3, meta->seed);
    if (meta->mu_s > 0)
        sqlite3_bind_double(s, 4, meta->mu_s);
    sqlite3_bind_text(s, 5, meta->friction ? "friction" : "value", -1, SQLITE_STATIC);
    if (meta->friction)
        sqlite3_bind_int64(s, 6, meta->friction->surface_id);
    sl_db_bind_opt_text(s, 7, fj);
    sqlite3_bind_text(s, 8, hj, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 9, kj, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 10, mj, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 11, meta->version, -1, SQLITE_STATIC);
    sqlite3_bind_double(s, 12, g->slope_rad * 180.0 / SL_PI);
    sl_db_bind_opt_text(s, 13, dj);
    int r = sqlite3_step(s);
    if (r == SQLITE_CONSTRAINT && sqlite3_extended_errcode(st->db) == SQLITE_CONSTRAINT_UNIQUE)
        sl_err_set(err, "%s: a campaign named '%s' %s", st->path, meta->name ? meta->name : "?",
                   name_writing(st, meta->name) ? "is being written by another predict"
                                                : "already exists");
    else if (r != SQLITE_DONE)
        sl_db_err(st, err, "cannot add the campaign");
    else {
        *id = sqlite3_last_insert_rowid(st->db);
        rc = 0;
    }
out:
    sqlite3_finalize(s);
    free(hj);
    free(kj);
    free(mj);
    free(fj);
    free(dj);
    return rc;
}

/* each motion's mu_d draw */
static int draws_save(struct sl_store *st, int64_t id, const struct sl_grid *g,
                      const int64_t *motion_ids, size_t nm, struct sl_err *err)
{
    if (!g->mu_d_offset)
        return 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "INSERT INTO campaign_mu_d VALUES (?, ?, ?)", &s, err) < 0)
        return -1;
    int rc = 0;
    for (size_t i = 0; i < nm && rc == 0; i++) {
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_int64(s, 2, motion_ids[i]);
        sqlite3_bind_double(s, 3, g->mu_d[0] + g->mu_d_offset[i]);
        rc = sl_db_step_done(st, s, err, "cannot add a motion's mu_d");
    }
    sqlite3_finalize(s);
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

/* the next turn when this one is over; 0 or -1 */
static int turn(struct sl_store *st, int *turns, struct sl_err *err)
{
    if (!sl_db_turn_over(st))
        return 0;
    ++*turns;
    if (sl_store_commit(st, err) < 0)
        return -1;
    sl_db_yield(st); /* a command waiting for the lock goes first */
    return sl_store_begin(st, err);
}

/* Removes campaign ID, which was being written (its lock held by the
 * caller), a cell's predictions at a time in turns. 0 or -1. */
static int remove_writing(struct sl_store *st, int64_t id, struct sl_err *err)
{
    sqlite3_stmt *cells = NULL, *del = NULL, *row = NULL;
    int turns = 0, rc = -1, r;
    if (sl_store_begin(st, err) < 0)
        return -1;
    if (sl_db_prepare(st,
                      "SELECT cell_id FROM prediction_cell WHERE campaign_id = ? AND cell_id > ? "
                      "ORDER BY cell_id",
                      &cells, err) < 0 ||
        sl_db_prepare(st, "DELETE FROM prediction WHERE cell_id = ?", &del, err) < 0 ||
        sl_db_prepare(st, "DELETE FROM campaign WHERE campaign_id = ? AND status = 'writing'", &row,
                      err) < 0)
        goto out;
    int64_t cell = 0;
    for (;;) {
        /* a cell at a time: the query starts again, after the last cell
         * done, after each turn */
        sqlite3_bind_int64(cells, 1, id);
        sqlite3_bind_int64(cells, 2, cell);
        int more = 0;
        while ((r = sqlite3_step(cells)) == SQLITE_ROW) {
            cell = sqlite3_column_int64(cells, 0);
            sqlite3_bind_int64(del, 1, cell);
            if (sl_db_step_done(st, del, err, "cannot remove an abandoned campaign") < 0)
                goto out;
            if (sl_db_turn_over(st)) {
                more = 1;
                break;
            }
        }
        sqlite3_reset(cells);
        if (r != SQLITE_ROW && r != SQLITE_DONE) {
            sl_db_err(st, err, "cannot remove an abandoned campaign");
            goto out;
        }
        if (!more)
            break;
        if (turn(st, &turns, err) < 0)
            goto out;
    }
    sqlite3_bind_int64(row, 1, id);
    if (sl_db_step_done(st, row, err, "cannot remove an abandoned campaign") < 0 ||
        sl_store_commit(st, err) < 0)
        goto out;
    rc = 0;
out:
    if (rc < 0)
        sl_store_rollback(st);
    sqlite3_finalize(cells);
    sqlite3_finalize(del);
    sqlite3_finalize(row);
    return rc;
}

/* Campaigns left 'writing' by a writer that died (no one holds their lock)
 * are removed. 0 or -1. */
static int remove_abandoned(struct sl_store *st, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT campaign_id FROM campaign WHERE status = 'writing' AND campaign_id > "
                      "? ORDER BY campaign_id LIMIT 1",
                      &s, err) < 0)
        return -1;
    int64_t id = 0;
    int rc = 0, r;
    for (;;) {
        sqlite3_bind_int64(s, 1, id);
        r = sqlite3_step(s);
        if (r != SQLITE_ROW)
            break;
        id = sqlite3_column_int64(s, 0);
        sqlite3_reset(s);
        int held = sl_db_hold_campaign(st, id, err);
        if (held < 0 || (held && remove_writing(st, id, err) < 0))
            rc = -1;
        if (held)
            sl_db_release_campaign(st, id);
        if (rc < 0)
            break;
    }
    if (rc == 0 && r != SQLITE_DONE)
        rc = sl_db_err(st, err, "cannot look for abandoned campaigns");
    sqlite3_finalize(s);
    return rc;
}

/* the campaign's rows: its thresholds, then cell by cell (each once it is
 * solved) the cell, its exceedance counts and its predictions */
struct writer {
    struct sl_store *st;
    const struct sl_grid *g;
    const int64_t *motion_ids;
    size_t nm, ncell, nthr;
    const struct sl_prediction *pred;
    struct sl_campaign_solve *solving; /* NULL: pred is complete */
    const double *thresholds_in;
    double *thr_m;
    struct sl_cell cell;
    sqlite3_stmt *thr, *cell_row, *exceed, *many, *one;
    size_t cells_in, solved;
    int turns;
};

static int add_cell(struct writer *w, int64_t id, size_t ic, sqlite3_int64 *cell_id,
                    struct sl_err *err)
{
    const struct sl_grid *g = w->g;
    size_t ik = ic % g->nk, ih = ic / g->nk % g->nh, iu = ic / g->nk / g->nh;
    sl_campaign_cell(w->pred, w->nm, g, ic, w->thr_m, w->nthr, &w->cell);
    sqlite3_stmt *sc = w->cell_row;
    sqlite3_bind_int64(sc, 1, id);
    sqlite3_bind_double(sc, 2, g->mu_d[iu]);
    sqlite3_bind_double(sc, 3, g->hpga_g[ih]);
    sqlite3_bind_double(sc, 4, g->k[ik]);
    sqlite3_bind_int64(sc, 5, (sqlite3_int64)w->cell.n);
    sqlite3_bind_double(sc, 6, w->cell.mean_peak_disp_m);
    sqlite3_bind_double(sc, 7, w->cell.mean_acc_at_peak_ms2);
    sqlite3_bind_double(sc, 8, w->cell.sd_peak_disp_m);
    sl_db_bind_opt_double(sc, 9, w->cell.p05_peak_disp_m);
    sl_db_bind_opt_double(sc, 10, w->cell.p95_peak_disp_m);
    if (sl_db_step_done(w->st, sc, err, "cannot add a cell") < 0)
        return -1;
    *cell_id = sqlite3_last_insert_rowid(w->st->db);
    for (size_t t = 0; t < w->nthr; t++) {
        sqlite3_bind_int64(w->exceed, 1, *cell_id);
        sqlite3_bind_double(w->exceed, 2, w->thresholds_in[t]);
        sqlite3_bind_int64(w->exceed, 3, (sqlite3_int64)w->cell.n_exceed[t]);
        if (sl_db_step_done(w->st, w->exceed, err, "cannot add an exceedance count") < 0)
            return -1;
    }
    return 0;
}

/* row j of the predictions is motion j % nm of cell j / nm: PRED_ROWS of
 * them to a statement (SQLite's cost is mostly per statement), across cells */
static int add_rows(struct writer *w, int64_t id, sqlite3_int64 *cell_ids, struct sl_err *err)
{
    const struct sl_grid *g = w->g;
    size_t total = w->nm * w->ncell, done = 0;
    while (done < total) {
        size_t rows = total - done >= PRED_ROWS ? PRED_ROWS : 1;
        size_t last = (done + rows - 1) / w->nm;
        if (w->solving && w->solved <= last)
            w->solved = sl_campaign_solve_wait(w->solving, last + 1);
        for (; w->cells_in <= last; w->cells_in++)
            if (add_cell(w, id, w->cells_in, &cell_ids[w->cells_in], err) < 0)
                return -1;
        sqlite3_stmt *s = rows == PRED_ROWS ? w->many : w->one;
        for (size_t r = 0; r < rows; r++) {
            size_t j = done + r, ic = j / w->nm, im = j % w->nm;
            size_t ik = ic % g->nk, ih = ic / g->nk % g->nh, iu = ic / g->nk / g->nh;
            bind_pred(s, 6 * (int)r, cell_ids[ic], w->motion_ids[im],
                      &w->pred[sl_grid_slot(g, im, iu, ih, ik)]);
        }
        if (sl_db_step_done(w->st, s, err, "cannot add predictions") < 0)
            return -1;
        done += rows;
        if (turn(w->st, &w->turns, err) < 0)
            return -1;
    }
    return 0;
}

static int write_rows(struct writer *w, int64_t id, struct sl_err *err)
{
    static const char one_sql[] = "INSERT INTO prediction VALUES (?, ?, ?, ?, ?, ?)";
    char many_sql[sizeof one_sql + PRED_ROWS * 22];
    int len = snprintf(many_sql, sizeof many_sql, "%s", one_sql);
    for (int r = 1; r < PRED_ROWS; r++)
        len += snprintf(many_sql + len, sizeof many_sql - len, ", (?, ?, ?, ?, ?, ?)");
    struct sl_store *st = w->st;
    if (sl_db_prepare(st, "INSERT INTO campaign_threshold VALUES (?, ?)", &w->thr, err) < 0 ||
        sl_db_prepare(st,
                      "INSERT INTO prediction_cell (campaign_id, mu_d, hpga_g, k, n, "
                      "mean_peak_disp_m, mean_acc_at_peak_ms2, sd_peak_disp_m, p05_peak_disp_m, "
                      "p95_peak_disp_m) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                      &w->cell_row, err) < 0 ||
        sl_db_prepare(st, "INSERT INTO prediction_exceed VALUES (?, ?, ?)", &w->exceed, err) < 0 ||
        sl_db_prepare(st, many_sql, &w->many, err) < 0 ||
        sl_db_prepare(st, one_sql, &w->one, err) < 0)
        return -1;
    for (size_t t = 0; t < w->nthr; t++) {
        sqlite3_bind_int64(w->thr, 1, id);
        sqlite3_bind_double(w->thr, 2, w->thresholds_in[t]);
        if (sl_db_step_done(st, w->thr, err, "cannot add a threshold") < 0)
            return -1;
    }
    sqlite3_int64 *cell_ids = calloc(w->ncell, sizeof *cell_ids);
    if (!cell_ids)
        return sl_err_set(err, "out of memory");
    int rc = add_rows(w, id, cell_ids, err);
    free(cell_ids);
    return rc;
}

int sl_store_campaign_save(struct sl_store *st, const struct sl_campaign_meta *meta,
                           const struct sl_grid *g, const int64_t *motion_ids, size_t nm,
                           const struct sl_prediction *pred, struct sl_campaign_solve *solving,
                           const double *thresholds_in, size_t nthr, int64_t *campaign_id,
                           struct sl_err *err)
{
    struct writer w = {.st = st,
                       .g = g,
                       .motion_ids = motion_ids,
                       .nm = nm,
                       .ncell = g->nmu * g->nh * g->nk,
                       .nthr = nthr,
                       .pred = pred,
                       .solving = solving,
                       .thresholds_in = thresholds_in};
    size_t *counts = calloc(nthr ? nthr : 1, sizeof *counts);
    w.thr_m = calloc(nthr ? nthr : 1, sizeof *w.thr_m);
    w.cell.n_exceed = counts;
    w.cell.sorted = malloc((nm ? nm : 1) * sizeof *w.cell.sorted);
    sqlite3_stmt *done = NULL;
    int rc = -1, held = 0, fk_off = 0;
    int64_t id = 0;
    if (!counts || !w.thr_m || !w.cell.sorted) {
        sl_err_set(err, "out of memory");
        goto out;
    }
    for (size_t t = 0; t < nthr; t++)
        w.thr_m[t] = thresholds_in[t] * SL_M_PER_IN;
    if (remove_abandoned(st, err) < 0)
        goto out;
    /* The rows refer to cells this campaign makes and motions of the store
     * (which no command deletes): checking each row's two references would
     * cost a third of the write, so foreign keys are off while it lasts. */
    if (sl_db_exec(st, "PRAGMA foreign_keys = OFF", err) < 0)
        goto out;
    fk_off = 1;
    if (sl_store_begin(st, err) < 0)
        goto out;
    if (campaign_row(st, meta, g, &id, err) < 0 || (held = sl_db_hold_campaign(st, id, err)) < 0)
        goto fail;
    if (!held) {
        sl_err_set(err, "%s: campaign %lld is locked by another writer", st->path, (long long)id);
        goto fail;
    }
    if (draws_save(st, id, g, motion_ids, nm, err) < 0 || write_rows(&w, id, err) < 0 ||
        sl_db_prepare(st, "UPDATE campaign SET status = 'complete' WHERE campaign_id = ?", &done,
                      err) < 0)
        goto fail;
    sqlite3_bind_int64(done, 1, id);
    if (sl_db_step_done(st, done, err, "cannot complete the campaign") < 0 ||
        sl_store_commit(st, err) < 0)
        goto fail;
    *campaign_id = id;
    rc = 0;
    goto out;
fail:
    sl_store_rollback(st); /* this turn's rows; the committed turns go below */
    if (sl_db_exec(st, "PRAGMA foreign_keys = ON", &(struct sl_err){{0}}) == 0)
        fk_off = 0;
    if (!fk_off && w.turns > 0 && held > 0) /* its first turns are in: out again */
        remove_writing(st, id, &(struct sl_err){{0}});
out:
    if (fk_off &&
        sl_db_exec(st, "PRAGMA foreign_keys = ON", rc == 0 ? err : &(struct sl_err){{0}}) < 0)
        rc = -1;
    if (held > 0)
        sl_db_release_campaign(st, id);
    sqlite3_finalize(done);
    sqlite3_finalize(w.thr);
    sqlite3_finalize(w.cell_row);
    sqlite3_finalize(w.exceed);
    sqlite3_finalize(w.many);
    sqlite3_finalize(w.one);
    free(counts);
    free(w.thr_m);
    free(w.cell.sorted);
    return rc;
}

/* a statement whose first column is one id: 1 with it, 0 no row, -1 */
static int one_id(struct sl_store *st, sqlite3_stmt *s, int64_t *id, struct sl_err *err)
{
    int rc = sqlite3_step(s), found = 0;
    if (rc == SQLITE_ROW) {
        *id = sqlite3_column_int64(s, 0);
        found = 1;
    } else if (rc != SQLITE_DONE) {
        found = sl_db_err(st, err, "cannot look up the campaign");
    }
    sqlite3_finalize(s);
    return found;
}

int sl_store_campaign_find(struct sl_store *st, const char *name_or_id, int64_t *id,
                           struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT campaign_id FROM campaign WHERE status = 'complete' AND (name = ?1 "
                      "OR CAST(campaign_id AS TEXT) = ?1)",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name_or_id, -1, SQLITE_STATIC);
    return one_id(st, s, id, err);
}

int sl_store_campaign_latest_friction(struct sl_store *st, int64_t surface_id, double mu_d,
                                      int64_t *id, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT campaign_id FROM campaign WHERE status = 'complete' AND "
                      "mu_d_source = 'friction' AND "
                      "friction_surface_id = ? AND abs(json_extract(friction_estimate, "
                      "'$.mu_d') - ?) < ? ORDER BY campaign_id DESC LIMIT 1",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, surface_id);
    sqlite3_bind_double(s, 2, mu_d);
    sqlite3_bind_double(s, 3, SL_GRID_EPS);
    return one_id(st, s, id, err);
}

int sl_store_campaign_get(struct sl_store *st, int64_t id, struct sl_campaign_info *ci,
                          struct sl_err *err)
{
    memset(ci, 0, sizeof *ci);
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT c.campaign_id, c.set_id, c.name, s.name, c.mu_d_source, "
                      "c.software_version, c.hpga_grid_g, c.k_grid, c.mu_d_grid, "
                      "c.friction_estimate IS NOT NULL, json_extract(friction_estimate, "
                      "'$.surface'), json_extract(friction_estimate, '$.scale_source'), "
                      "json_extract(friction_estimate, '$.pull.n'), json_extract("
                      "friction_estimate, '$.pull.mu_s'), json_extract(friction_estimate, "
                      "'$.tilt.n'), json_extract(friction_estimate, '$.tilt.mu_s'), "
                      "json_extract(friction_estimate, '$.mu_s'), json_extract("
                      "friction_estimate, '$.scale'), json_extract(friction_estimate, '$.mu_d') "
                      "FROM campaign c JOIN motion_set s USING (set_id) WHERE campaign_id = ? AND "
                      "c.status = 'complete'",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    int rc = sqlite3_step(s), oom = 0;
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(s);
        return rc == SQLITE_DONE ? 0
                                 : sl_err_set(err, "%s: campaign %lld is damaged: %s", st->path,
                                              (long long)id, sqlite3_errmsg(st->db));
    }
    ci->campaign_id = sqlite3_column_int64(s, 0);
    ci->set_id = sqlite3_column_int64(s, 1);
    ci->name = sl_db_col_strdup(s, 2, &oom);
    ci->set_name = sl_db_col_strdup(s, 3, &oom);
    ci->mu_d_source = sl_db_col_strdup(s, 4, &oom);
    ci->software_version = sl_db_col_strdup(s, 5, &oom);
    char *grids[3] = {sl_db_col_strdup(s, 6, &oom), sl_db_col_strdup(s, 7, &oom),
                      sl_db_col_strdup(s, 8, &oom)};
    ci->has_friction = sqlite3_column_int(s, 9);
    if (ci->has_friction) {
        ci->friction_surface = sl_db_col_strdup(s, 10, &oom);
        ci->scale_source = sl_db_col_strdup(s, 11, &oom);
        ci->friction = (struct sl_friction_estimate){
            .n = {sqlite3_column_int(s, 12), sqlite3_column_int(s, 14)},
            .mu_s_method = {sqlite3_column_double(s, 13), sqlite3_column_double(s, 15)},
            .mu_s = sqlite3_column_double(s, 16),
            .scale = sqlite3_column_double(s, 17),
            .mu_d = sqlite3_column_double(s, 18),
        };
    }
    sqlite3_finalize(s);
    rc = oom ? sl_err_set(err, "out of memory") : 1;
    static const char *const grid_name[3] = {"HPGA", "k", "mu_d"};
    double **grid[3] = {&ci->hpga_g, &ci->k, &ci->mu_d};
    size_t *count[3] = {&ci->nh, &ci->nk, &ci->nmu};
    for (int g = 0; g < 3 && rc == 1; g++) {
        struct sl_err why;
        if (sl_db_json_doubles(st, grids[g], grid[g], count[g], &why) < 0)
            rc = sl_err_set(err, "%s: campaign %lld is damaged: its %s grid %s", st->path,
                            (long long)id, grid_name[g], why.msg);
    }
    for (int i = 0; i < 3; i++)
        free(grids[i]);
    if (rc < 0)
        sl_campaign_info_free(ci);
    return rc;
}

void sl_campaign_info_free(struct sl_campaign_info *ci)
{
    free(ci->name);
    free(ci->set_name);
    free(ci->mu_d_source);
    free(ci->software_version);
    free(ci->hpga_g);
    free(ci->k);
    free(ci->mu_d);
    free(ci->friction_surface);
    free(ci->scale_source);
    memset(ci, 0, sizeof *ci);
}

/* the first column of every row, as doubles */
static int doubles(struct sl_store *st, sqlite3_stmt *s, double **v, size_t *n, const char *what,
                   struct sl_err *err)
{
    *v = NULL;
    *n = 0;
    size_t cap = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 8;
            double *nv = realloc(*v, cap * sizeof *nv);
            if (!nv) {
                rc = SQLITE_NOMEM;
                break;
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
        return rc == SQLITE_NOMEM ? sl_err_set(err, "out of memory") : sl_db_err(st, err, what);
    }
    return 0;
}

int sl_store_campaign_mu_d(struct sl_store *st, int64_t id, double **mu_d, size_t *n,
                           struct sl_err *err)
{
    sqlite3_stmt *s;
    *mu_d = NULL;
    *n = 0;
    if (sl_db_prepare(st, "SELECT DISTINCT mu_d FROM prediction_cell WHERE campaign_id = ?", &s,
                      err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    return doubles(st, s, mu_d, n, "cannot read the campaign's mu_d", err);
}

int sl_store_campaign_grids(struct sl_store *st, int k, double **v, size_t *n, struct sl_err *err)
{
    sqlite3_stmt *s;
    *v = NULL;
    *n = 0;
    if (sl_db_prepare(st,
                      k ? "SELECT DISTINCT j.value FROM campaign c, json_each(c.k_grid) j WHERE "
                          "c.status = 'complete'"
                        : "SELECT DISTINCT j.value FROM campaign c, json_each(c.hpga_grid_g) j "
                          "WHERE c.status = 'complete'",
                      &s, err) < 0)
        return -1;
    return doubles(st, s, v, n, "cannot read the campaigns' grids", err);
}

/* rows of a statement into a growing array of size-byte elements, each
 * filled by row(); 0 or -1 */
static int collect(struct sl_store *st, sqlite3_stmt *s, size_t size,
                   void (*row)(sqlite3_stmt *s, void *out), void **out, size_t *n,
                   struct sl_err *err)
{
    *out = NULL;
    *n = 0;
    size_t cap = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 256;
            void *nv = realloc(*out, cap * size);
            if (!nv) {
                rc = SQLITE_NOMEM;
                break;
            }
            *out = nv;
        }
        row(s, (char *)*out + (*n)++ * size);
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        free(*out);
        *out = NULL;
        *n = 0;
        return rc == SQLITE_NOMEM ? sl_err_set(err, "out of memory")
                                  : sl_db_err(st, err, "cannot read the cells");
    }
    return 0;
}

static void model_row(sqlite3_stmt *s, void *out)
{
    *(struct sl_cell_model *)out = (struct sl_cell_model){
        .mu_d = sqlite3_column_double(s, 0),
        .hpga_g = sqlite3_column_double(s, 1),
        .k = sqlite3_column_double(s, 2),
        .threshold_in = sqlite3_column_double(s, 3),
        .n = sqlite3_column_int(s, 4),
        .mean_peak_disp_in = sqlite3_column_double(s, 5),
        .mean_acc_at_peak_g = sqlite3_column_double(s, 6),
        .p_exceed = sqlite3_column_double(s, 7),
        .se_mean_peak_disp_in = sl_db_col_opt_double(s, 8),
        .se_p = sqlite3_column_double(s, 9),
        .p05_peak_disp_in = sl_db_col_opt_double(s, 10),
        .p95_peak_disp_in = sl_db_col_opt_double(s, 11),
    };
}

int sl_store_cells_model(struct sl_store *st, int64_t id, struct sl_cell_model **cells, size_t *n,
                         struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(
            st,
            "SELECT mu_d, hpga_g, k, threshold_in, n, mean_peak_disp_in, "
            "mean_acc_at_peak_g, p_exceed, se_mean_peak_disp_in, se_p, "
            "p05_peak_disp_in, p95_peak_disp_in FROM cell_prediction WHERE campaign_id = ? "
            "ORDER BY mu_d, hpga_g, k, threshold_in",
            &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    return collect(st, s, sizeof **cells, model_row, (void **)cells, n, err);
}

static void compare_row(sqlite3_stmt *s, void *out)
{
    *(struct sl_cell_compare *)out = (struct sl_cell_compare){
        .hpga_g = sqlite3_column_double(s, 0),
        .k = sqlite3_column_double(s, 1),
        .threshold_in = sqlite3_column_double(s, 2),
        .n_runs = sqlite3_column_int(s, 3),
        .exp_mean_peak_disp_in = sqlite3_column_double(s, 4),
        .model_mean_peak_disp_in = sqlite3_column_double(s, 5),
        .exp_p = sqlite3_column_double(s, 6),
        .model_p = sqlite3_column_double(s, 7),
        .exp_n_exceed = sqlite3_column_int(s, 8),
        .model_n = sqlite3_column_int(s, 9),
        .exp_mean_acc_at_peak_g = sl_db_col_opt_double(s, 10),
        .model_mean_acc_at_peak_g = sl_db_col_opt_double(s, 11),
        .model_se_mean_peak_disp_in = NAN,
        .model_se_p = NAN,
        .model_p05_peak_disp_in = NAN,
        .model_p95_peak_disp_in = NAN,
        .has_model = 1,
    };
}

int sl_store_cells_compare(struct sl_store *st, int64_t id, double mu_d,
                           struct sl_cell_compare **cells, size_t *n, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT hpga_g, k, threshold_in, n_runs, exp_mean_peak_disp_in, "
                      "model_mean_peak_disp_in, exp_p, model_p, exp_n_exceed, model_n, "
                      "exp_mean_acc_at_peak_g, model_mean_acc_at_peak_g FROM cell_compare WHERE "
                      "campaign_id = ?1 AND mu_d BETWEEN ?2 - ?3 AND ?2 + ?3 "
                      "ORDER BY k, hpga_g, threshold_in",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    sqlite3_bind_double(s, 2, mu_d);
    sqlite3_bind_double(s, 3, SL_GRID_EPS);
    if (collect(st, s, sizeof **cells, compare_row, (void **)cells, n, err) < 0)
        return -1;
    for (size_t i = 0; i < *n; i++) {
        const struct sl_cell_compare *c = &(*cells)[i];
        if (!(c->model_n > 0 && c->model_p >= 0 && c->model_p <= 1)) {
            sl_err_set(err,
                       "%s: campaign %lld is damaged: its cell at HPGA %g, k %g has %d "
                       "motions and P %g",
                       st->path, (long long)id, c->hpga_g, c->k, c->model_n, c->model_p);
            free(*cells);
            *cells = NULL;
            *n = 0;
            return -1;
        }
    }
    return 0;
}

struct stripe {
    double x;
    int n, z;
};

static void stripe_row(sqlite3_stmt *s, void *out)
{
    *(struct stripe *)out = (struct stripe){sqlite3_column_double(s, 0), sqlite3_column_int(s, 1),
                                            sqlite3_column_int(s, 2)};
}

static int stripes(struct sl_store *st, sqlite3_stmt *s, struct sl_stripes *out, struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    struct stripe *v;
    size_t m;
    if (collect(st, s, sizeof *v, stripe_row, (void **)&v, &m, err) < 0)
        return -1;
    for (size_t i = 0; i < m; i++)
        if (!(v[i].n > 0 && v[i].z >= 0 && v[i].z <= v[i].n) || !isfinite(v[i].x)) {
            sl_err_set(err, "%s is damaged: at HPGA %g, %d of %d trials exceed", st->path, v[i].x,
                       v[i].z, v[i].n);
            free(v);
            return -1;
        }
    out->hpga_g = malloc((m ? m : 1) * sizeof *out->hpga_g);
    out->n = malloc((m ? m : 1) * sizeof *out->n);
    out->n_exceed = malloc((m ? m : 1) * sizeof *out->n_exceed);
    if (!out->hpga_g || !out->n || !out->n_exceed) {
        free(v);
        sl_stripes_free(out);
        return sl_err_set(err, "out of memory");
    }
    for (size_t i = 0; i < m; i++) {
        out->hpga_g[i] = v[i].x;
        out->n[i] = v[i].n;
        out->n_exceed[i] = v[i].z;
    }
    out->m = m;
    free(v);
    return 0;
}

int sl_store_stripes_model(struct sl_store *st, int64_t id, double mu_d, double k,
                           double threshold_in, struct sl_stripes *out, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(
            st,
            "SELECT c.hpga_g, c.n, x.n_exceed FROM prediction_cell c JOIN "
            "prediction_exceed x USING (cell_id) WHERE c.campaign_id = ?1 AND "
            "c.mu_d BETWEEN ?2 - ?5 AND ?2 + ?5 AND abs(c.k - ?3) < ?5 AND abs(x.threshold_in - "
            "?4) < ?5 ORDER BY c.hpga_g",
            &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    sqlite3_bind_double(s, 2, mu_d);
    sqlite3_bind_double(s, 3, k);
    sqlite3_bind_double(s, 4, threshold_in);
    sqlite3_bind_double(s, 5, SL_GRID_EPS);
    return stripes(st, s, out, err);
}

int sl_store_stripes_experiment(struct sl_store *st, double k, double threshold_in,
                                struct sl_stripes *out, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT hpga_g, n_runs, n_exceed FROM cell_experiment WHERE abs(k - ?1) < "
                      "?3 AND abs(threshold_in - ?2) < ?3 ORDER BY hpga_g",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_double(s, 1, k);
    sqlite3_bind_double(s, 2, threshold_in);
    sqlite3_bind_double(s, 3, SL_GRID_EPS);
    return stripes(st, s, out, err);
}

int sl_store_campaigns_list(struct sl_store *st, struct sl_campaign_row **rows, size_t *n,
                            struct sl_err *err)
{
    *rows = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT c.campaign_id, c.name, m.name, c.mu_d_source, c.created_at, "
                      "c.hpga_grid_g, c.k_grid, c.mu_d_grid, (SELECT count(*) FROM motion x "
                      "WHERE x.set_id = c.set_id), (SELECT count(*) FROM prediction_cell p WHERE "
                      "p.campaign_id = c.campaign_id) FROM campaign c JOIN motion_set m ON "
                      "m.set_id = c.set_id WHERE c.status = 'complete' ORDER BY c.campaign_id",
                      &s, err) < 0)
        return -1;
    size_t cap = 0;
    int rc, oom = 0;
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 16;
            struct sl_campaign_row *nr = realloc(*rows, cap * sizeof *nr);
            if (!nr) {
                oom = 1;
                break;
            }
            *rows = nr;
        }
        (*rows)[(*n)++] = (struct sl_campaign_row){
            .campaign_id = sqlite3_column_int64(s, 0),
            .name = sl_db_col_strdup(s, 1, &oom),
            .set_name = sl_db_col_strdup(s, 2, &oom),
            .mu_d_source = sl_db_col_strdup(s, 3, &oom),
            .created_at = sl_db_col_strdup(s, 4, &oom),
            .hpga_grid_g = sl_db_col_strdup(s, 5, &oom),
            .k_grid = sl_db_col_strdup(s, 6, &oom),
            .mu_d_grid = sl_db_col_strdup(s, 7, &oom),
            .n_motions = sqlite3_column_int64(s, 8),
            .n_cells = sqlite3_column_int64(s, 9),
        };
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE) {
        sl_campaign_rows_free(*rows, *n);
        *rows = NULL;
        *n = 0;
        return oom ? sl_err_set(err, "out of memory")
                   : sl_db_err(st, err, "cannot read the campaigns");
    }
    return 0;
}

void sl_campaign_rows_free(struct sl_campaign_row *rows, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(rows[i].name);
        free(rows[i].set_name);
        free(rows[i].mu_d_source);
        free(rows[i].created_at);
        free(rows[i].hpga_grid_g);
        free(rows[i].k_grid);
        free(rows[i].mu_d_grid);
    }
    free(rows);
}

int sl_store_campaigns_count_others(struct sl_store *st, const char *prefix, int64_t *n,
                                    struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT count(*) FROM campaign c JOIN motion_set m ON m.set_id = c.set_id "
                      "WHERE substr(m.name, 1, length(?1)) != ?1",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, prefix, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW)
        *n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return rc == SQLITE_ROW ? 0 : sl_db_err(st, err, "cannot count the campaigns");
}
