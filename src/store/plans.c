/* plans.c — run plans in the store (see plans.h). */
#include "plans.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "store/db.h"
#include "store/store.h"

void sl_plan_free(struct sl_plan *p)
{
    for (size_t i = 0; p->row && i < p->n; i++) {
        free(p->row[i].record);
        for (size_t c = 0; p->row[i].notes && c < p->ncols; c++)
            free(p->row[i].notes[c]);
        free(p->row[i].notes);
    }
    for (size_t c = 0; p->col && c < p->ncols; c++)
        free(p->col[c]);
    free(p->row);
    free(p->col);
    memset(p, 0, sizeof *p);
}

void sl_plan_summaries_free(struct sl_plan_summary *plans, size_t n)
{
    for (size_t i = 0; plans && i < n; i++) {
        free(plans[i].name);
        free(plans[i].created_at);
    }
    free(plans);
}

/* one statement run once with an id and an index and a text */
static int put3(struct sl_store *st, const char *sql, int64_t id, int64_t col, const char *text,
                struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st, sql, &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    sqlite3_bind_int64(s, 2, col);
    sqlite3_bind_text(s, 3, text, -1, SQLITE_STATIC);
    int rc = sl_db_step_done(st, s, err, "cannot store the plan");
    sqlite3_finalize(s);
    return rc;
}

int sl_store_plan_save(struct sl_store *st, const char *name, const struct sl_plan *p,
                       int64_t *plan_id, struct sl_err *err)
{
    if (sl_store_begin(st, err) < 0)
        return -1;
    sqlite3_stmt *s = NULL;
    if (sl_db_prepare(st, "SELECT 1 FROM plan WHERE name = ?", &s, err) < 0)
        goto fail;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int exists = sqlite3_step(s) == SQLITE_ROW;
    sqlite3_finalize(s);
    s = NULL;
    if (exists) {
        sl_err_set(err, "%s: a plan '%s' exists already", sl_store_path(st), name);
        goto fail;
    }
    if (sl_db_prepare(st, "INSERT INTO plan (name) VALUES (?)", &s, err) < 0)
        goto fail;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int rc = sl_db_step_done(st, s, err, "cannot add the plan");
    sqlite3_finalize(s);
    s = NULL;
    if (rc < 0)
        goto fail;
    *plan_id = sqlite3_last_insert_rowid(st->db);
    for (size_t c = 0; c < p->ncols; c++)
        if (put3(st, "INSERT INTO plan_column (plan_id, col, name) VALUES (?, ?, ?)", *plan_id,
                 (int64_t)c, p->col[c], err) < 0)
            goto fail;
    if (sl_db_prepare(st,
                      "INSERT INTO plan_run (plan_id, idx, record, motion_id, hpga_g, k, rep) "
                      "VALUES (?, ?, ?, ?, ?, ?, ?)",
                      &s, err) < 0)
        goto fail;
    for (size_t i = 0; i < p->n; i++) {
        const struct sl_plan_row *r = &p->row[i];
        sqlite3_reset(s);
        sqlite3_bind_int64(s, 1, *plan_id);
        sqlite3_bind_int64(s, 2, (sqlite3_int64)i);
        sqlite3_bind_text(s, 3, r->record, -1, SQLITE_STATIC);
        sqlite3_bind_int64(s, 4, r->motion_id);
        sqlite3_bind_double(s, 5, r->hpga_g);
        sqlite3_bind_double(s, 6, r->k);
        sqlite3_bind_int64(s, 7, r->rep);
        if (sl_db_step_done(st, s, err, "cannot add the planned run") < 0)
            goto fail;
        int64_t id = sqlite3_last_insert_rowid(st->db);
        for (size_t c = 0; r->notes && c < p->ncols; c++)
            if (*r->notes[c] &&
                put3(st, "INSERT INTO plan_note (plan_run_id, col, value) VALUES (?, ?, ?)", id,
                     (int64_t)c, r->notes[c], err) < 0)
                goto fail;
    }
    sqlite3_finalize(s);
    s = NULL;
    if (sl_store_commit(st, err) < 0)
        goto fail;
    return 0;
fail:
    sqlite3_finalize(s);
    sl_store_rollback(st);
    return -1;
}

int sl_store_plan_load(struct sl_store *st, const char *name, struct sl_plan *p, struct sl_err *err)
{
    memset(p, 0, sizeof *p);
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "SELECT plan_id FROM plan WHERE name = ?", &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    int64_t id = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
    sqlite3_finalize(s);
    if (rc != SQLITE_ROW)
        return rc == SQLITE_DONE ? 0 : sl_db_err(st, err, "cannot read the plan");
    int oom = 0;
    /* the note columns */
    if (sl_db_prepare(st, "SELECT name FROM plan_column WHERE plan_id = ? ORDER BY col", &s, err) <
        0)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        char **nc = realloc(p->col, (p->ncols + 1) * sizeof *nc);
        if (!nc) {
            oom = 1;
            break;
        }
        p->col = nc;
        p->col[p->ncols++] = sl_db_col_strdup(s, 0, &oom);
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE)
        goto fail;
    /* the planned runs, each with its notes */
    if (sl_db_prepare(st,
                      "SELECT r.record, r.motion_id, r.hpga_g, r.k, r.rep, c.col, "
                      "coalesce(n.value, '') FROM plan_run r LEFT JOIN plan_column c "
                      "ON c.plan_id = r.plan_id LEFT JOIN plan_note n ON n.plan_run_id = "
                      "r.plan_run_id AND n.col = c.col WHERE r.plan_id = ? ORDER BY r.idx, c.col",
                      &s, err) < 0)
        goto fail;
    sqlite3_bind_int64(s, 1, id);
    size_t cap = 0;
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        long col = sqlite3_column_type(s, 5) == SQLITE_NULL ? -1 : (long)sqlite3_column_int64(s, 5);
        if (col <= 0) { /* a new planned run */
            if (p->n == cap) {
                cap = cap ? 2 * cap : 64;
                struct sl_plan_row *nr = realloc(p->row, cap * sizeof *nr);
                if (!nr) {
                    oom = 1;
                    break;
                }
                p->row = nr;
            }
            struct sl_plan_row *r = &p->row[p->n++];
            *r = (struct sl_plan_row){.record = sl_db_col_strdup(s, 0, &oom),
                                      .motion_id = sqlite3_column_int64(s, 1),
                                      .hpga_g = sqlite3_column_double(s, 2),
                                      .k = sqlite3_column_double(s, 3),
                                      .rep = (long)sqlite3_column_int64(s, 4)};
            if (p->ncols && !(r->notes = calloc(p->ncols, sizeof *r->notes)))
                oom = 1;
        }
        if (!oom && col >= 0 && (size_t)col < p->ncols)
            p->row[p->n - 1].notes[col] = sl_db_col_strdup(s, 6, &oom);
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE)
        goto fail;
    return 1;
fail:
    sl_plan_free(p);
    return oom ? sl_err_set(err, "out of memory") : sl_db_err(st, err, "cannot read the plan");
}

int sl_store_plans_list(struct sl_store *st, struct sl_plan_summary **plans, size_t *n,
                        struct sl_err *err)
{
    *plans = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT p.plan_id, p.name, p.created_at, count(r.plan_run_id), "
                      "count(DISTINCT r.hpga_g || ' ' || r.k), count(DISTINCT r.record) "
                      "FROM plan p LEFT JOIN plan_run r USING (plan_id) GROUP BY p.plan_id "
                      "ORDER BY p.plan_id",
                      &s, err) < 0)
        return -1;
    size_t cap = 0;
    int rc, oom = 0;
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 16;
            struct sl_plan_summary *np = realloc(*plans, cap * sizeof *np);
            if (!np) {
                oom = 1;
                break;
            }
            *plans = np;
        }
        (*plans)[(*n)++] = (struct sl_plan_summary){
            .plan_id = sqlite3_column_int64(s, 0),
            .name = sl_db_col_strdup(s, 1, &oom),
            .created_at = sl_db_col_strdup(s, 2, &oom),
            .runs = (size_t)sqlite3_column_int64(s, 3),
            .cells = (size_t)sqlite3_column_int64(s, 4),
            .records = (size_t)sqlite3_column_int64(s, 5),
        };
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE) {
        sl_plan_summaries_free(*plans, *n);
        *plans = NULL;
        *n = 0;
        return oom ? sl_err_set(err, "out of memory") : sl_db_err(st, err, "cannot read the plans");
    }
    return 0;
}

void sl_plan_states_free(struct sl_plan_run_state *s, size_t n)
{
    for (size_t i = 0; s && i < n; i++) {
        free(s[i].record);
        free(s[i].last_status);
        free(s[i].last_flags);
        free(s[i].last_why);
    }
    free(s);
}

static int states(struct sl_store *st, const char *column, int64_t id,
                  struct sl_plan_run_state **out, size_t *n, struct sl_err *err);

int sl_store_plan_status(struct sl_store *st, const char *name, struct sl_plan_run_state **out,
                         size_t *n, struct sl_err *err)
{
    *out = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "SELECT plan_id FROM plan WHERE name = ?", &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    int64_t id = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
    sqlite3_finalize(s);
    if (rc != SQLITE_ROW)
        return rc == SQLITE_DONE ? 0 : sl_db_err(st, err, "cannot read the plan");
    return states(st, "p.plan_id", id, out, n, err) < 0 ? -1 : 1;
}

int sl_store_plan_run_state(struct sl_store *st, int64_t plan_run_id,
                            struct sl_plan_run_state *state, char **plan, struct sl_err *err)
{
    struct sl_plan_run_state *s;
    size_t n;
    if (states(st, "p.plan_run_id", plan_run_id, &s, &n, err) < 0)
        return -1;
    if (n == 0) {
        free(s);
        return 0;
    }
    *state = s[0];
    free(s);
    sqlite3_stmt *q;
    int oom = 0;
    *plan = NULL;
    if (sl_db_prepare(st,
                      "SELECT name FROM plan JOIN plan_run USING (plan_id) WHERE plan_run_id = ?",
                      &q, err) < 0)
        return -1;
    sqlite3_bind_int64(q, 1, plan_run_id);
    if (sqlite3_step(q) == SQLITE_ROW)
        *plan = sl_db_col_strdup(q, 0, &oom);
    sqlite3_finalize(q);
    if (oom || !*plan) {
        free(state->record);
        free(state->last_status);
        free(state->last_flags);
        free(state->last_why);
        return sl_err_set(err, "out of memory");
    }
    return 1;
}

/* the planned runs whose column is id, in order */
static int states(struct sl_store *st, const char *column, int64_t id,
                  struct sl_plan_run_state **out, size_t *n, struct sl_err *err)
{
    *out = NULL;
    *n = 0;
    char sql[1024];
    snprintf(sql, sizeof sql,
             "SELECT p.plan_run_id, p.idx, p.record, p.hpga_g, p.k, p.rep, p.attempts, "
             "coalesce(p.accepted_run_id, 0), coalesce(p.last_run_id, 0), "
             "coalesce(l.status, ''), coalesce(l.flags, ''), "
             "coalesce(l.hard_reason, l.flag_reason, ''), a.hpga_g, a.k "
             "FROM plan_run_status p LEFT JOIN run_count l ON l.run_id = p.last_run_id "
             "LEFT JOIN run_count a ON a.run_id = p.accepted_run_id "
             "WHERE %s = ? ORDER BY p.idx",
             column);
    sqlite3_stmt *s;
    if (sl_db_prepare(st, sql, &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, id);
    int rc;
    size_t cap = 0;
    int oom = 0;
    while (!oom && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 64;
            struct sl_plan_run_state *nr = realloc(*out, cap * sizeof *nr);
            if (!nr) {
                oom = 1;
                break;
            }
            *out = nr;
        }
        (*out)[(*n)++] = (struct sl_plan_run_state){
            .plan_run_id = sqlite3_column_int64(s, 0),
            .idx = (size_t)sqlite3_column_int64(s, 1),
            .record = sl_db_col_strdup(s, 2, &oom),
            .hpga_g = sqlite3_column_double(s, 3),
            .k = sqlite3_column_double(s, 4),
            .rep = (long)sqlite3_column_int64(s, 5),
            .attempts = (long)sqlite3_column_int64(s, 6),
            .accepted_run_id = sqlite3_column_int64(s, 7),
            .last_run_id = sqlite3_column_int64(s, 8),
            .last_status = sl_db_col_strdup(s, 9, &oom),
            .last_flags = sl_db_col_strdup(s, 10, &oom),
            .last_why = sl_db_col_strdup(s, 11, &oom),
            .hpga_achieved_g = sl_db_col_opt_double(s, 12),
            .k_achieved = sl_db_col_opt_double(s, 13),
        };
    }
    sqlite3_finalize(s);
    if (oom || rc != SQLITE_DONE) {
        sl_plan_states_free(*out, *n);
        *out = NULL;
        *n = 0;
        return oom ? sl_err_set(err, "out of memory") : sl_db_err(st, err, "cannot read the plan");
    }
    return 0;
}

int sl_store_plan_drive_save(struct sl_store *st, const struct sl_plan_drive *d, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "INSERT OR REPLACE INTO plan_drive (plan_run_id, csv_path, wav_path, "
                      "rate_hz, samples, peak_disp_m, peak_vel_m_s, peak_acc_h_g, peak_acc_v_g, "
                      "v_end_raw_m_s, d_end_raw_m, table_file) "
                      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, d->plan_run_id);
    sqlite3_bind_text(s, 2, d->csv_path, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 3, d->wav_path, -1, SQLITE_STATIC);
    sqlite3_bind_double(s, 4, d->rate_hz);
    sqlite3_bind_int64(s, 5, (sqlite3_int64)d->samples);
    const double v[] = {d->peak_disp_m,  d->peak_vel_ms,  d->peak_acc_h_g,
                        d->peak_acc_v_g, d->v_end_raw_ms, d->d_end_raw_m};
    for (int i = 0; i < 6; i++)
        sqlite3_bind_double(s, 6 + i, v[i]);
    sqlite3_bind_text(s, 12, d->table_file ? d->table_file : "", -1, SQLITE_STATIC);
    int rc = sl_db_step_done(st, s, err, "cannot note the drive file");
    sqlite3_finalize(s);
    return rc;
}

int sl_store_plan_drive_wav(struct sl_store *st, int64_t plan_run_id, char **wav_path,
                            struct sl_err *err)
{
    *wav_path = NULL;
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "SELECT wav_path FROM plan_drive WHERE plan_run_id = ?", &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, plan_run_id);
    int rc = sqlite3_step(s), oom = 0;
    if (rc == SQLITE_ROW)
        *wav_path = sl_db_col_strdup(s, 0, &oom);
    sqlite3_finalize(s);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
        return sl_db_err(st, err, "cannot read the drive file's note");
    if (oom)
        return sl_err_set(err, "out of memory");
    return rc == SQLITE_ROW;
}
