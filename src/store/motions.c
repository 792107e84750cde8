/* motions.c — motion sets and motions (see motions.h). */
#include "motions.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "store/db.h"
#include "store/store.h"

static int set_add(struct sl_store *st, const char *name, const char *kind, int64_t seed,
                   const char *params_json, int64_t *set_id, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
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
    if (rc == SQLITE_CONSTRAINT && sqlite3_extended_errcode(st->db) == SQLITE_CONSTRAINT_UNIQUE)
        return sl_err_set(err, "%s: a motion set named '%s' already exists", st->path, name);
    if (rc != SQLITE_DONE)
        return sl_db_err(st, err, "cannot add the motion set");
    *set_id = sqlite3_last_insert_rowid(st->db);
    return 0;
}

int sl_store_set_find(struct sl_store *st, const char *name, int64_t *set_id, int64_t *seed,
                      struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st, "SELECT set_id, seed FROM motion_set WHERE name = ?", &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s), found = 0;
    if (rc == SQLITE_ROW) {
        *set_id = sqlite3_column_int64(s, 0);
        if (seed)
            *seed = sqlite3_column_type(s, 1) == SQLITE_NULL ? -1 : sqlite3_column_int64(s, 1);
        found = 1;
    } else if (rc != SQLITE_DONE) {
        found = sl_db_err(st, err, "cannot look up the motion set");
    }
    sqlite3_finalize(s);
    return found;
}

int sl_store_sets_list(struct sl_store *st, struct sl_set_summary **sets, size_t *n,
                       struct sl_err *err)
{
    *sets = NULL;
    *n = 0;
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT s.set_id, s.name, s.kind, count(m.motion_id), "
                      "coalesce(min(m.dt_s), 0), coalesce(max((m.n_samples - 1) * m.dt_s), 0), "
                      "coalesce(s.seed, -1), s.created_at FROM motion_set s LEFT JOIN motion m "
                      "USING (set_id) GROUP BY s.set_id ORDER BY s.set_id",
                      &s, err) < 0)
        return -1;
    size_t cap = 0;
    int rc, oom = 0;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (*n == cap) {
            cap = cap ? 2 * cap : 16;
            struct sl_set_summary *ns = realloc(*sets, cap * sizeof *ns);
            if (!ns) {
                oom = 1;
                break;
            }
            *sets = ns;
        }
        struct sl_set_summary *q = &(*sets)[(*n)++];
        *q = (struct sl_set_summary){
            .set_id = sqlite3_column_int64(s, 0),
            .name = sl_db_col_strdup(s, 1, &oom),
            .kind = sl_db_col_strdup(s, 2, &oom),
            .motions = sqlite3_column_int(s, 3),
            .dt_s = sqlite3_column_double(s, 4),
            .duration_s = sqlite3_column_double(s, 5),
            .seed = sqlite3_column_int64(s, 6),
            .created_at = sl_db_col_strdup(s, 7, &oom),
        };
    }
    sqlite3_finalize(s);
    if (oom || (rc != SQLITE_ROW && rc != SQLITE_DONE)) {
        sl_set_summaries_free(*sets, *n);
        *sets = NULL;
        *n = 0;
        return oom ? sl_err_set(err, "out of memory") : sl_db_err(st, err, "cannot list the sets");
    }
    return 0;
}

void sl_set_summaries_free(struct sl_set_summary *sets, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(sets[i].name);
        free(sets[i].kind);
        free(sets[i].created_at);
    }
    free(sets);
}

int sl_store_set_target(struct sl_store *st, int64_t set_id, char *site, double *ss_g, double *s1_g,
                        struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT json_extract(params, '$.site'), json_extract(params, '$.ss'), "
                      "json_extract(params, '$.s1') FROM motion_set WHERE set_id = ?",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, set_id);
    int rc = sqlite3_step(s), found = 0;
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
        found = sl_err_set(err, "%s: motion set %lld is damaged: its parameters: %s", st->path,
                           (long long)set_id, sqlite3_errmsg(st->db));
    if (rc == SQLITE_ROW) {
        const char *c = (const char *)sqlite3_column_text(s, 0);
        if (c && c[0] && sqlite3_column_type(s, 1) != SQLITE_NULL &&
            sqlite3_column_type(s, 2) != SQLITE_NULL) {
            *site = c[0];
            *ss_g = sqlite3_column_double(s, 1);
            *s1_g = sqlite3_column_double(s, 2);
            found = 1;
        }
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

static int motion_add(struct sl_store *st, int64_t set_id, int idx, const char *name,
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
    if (sl_db_prepare(st,
                      "INSERT INTO motion (set_id, idx, name, source, dt_s, n_samples, "
                      "peak_acc_ms2, acc_ms2) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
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
    int rc = sl_db_step_done(st, s, err, "cannot add a motion");
    sqlite3_finalize(s);
    return rc;
}

/* what made the set, as JSON: SIMQKE's settings and target, or the
 * import's unit (the report reads the target back: sl_store_set_target) */
static void params_json(const struct sl_set_new *set, size_t n, char *buf, size_t len)
{
    const struct sl_simqke_opts *so = set->simqke;
    const struct sl_nehrp *d = set->target;
    if (!so) {
        snprintf(buf, len, "{\"generator\":\"import\",\"unit\":\"%s\",\"files\":%zu}", set->unit,
                 n);
        return;
    }
    snprintf(buf, len,
             "{\"generator\":\"simqke\",\"target\":\"nehrp1997\",\"site\":\"%c\",\"ss\":%.17g,"
             "\"s1\":%.17g,\"sds_g\":%.17g,\"sd1_g\":%.17g,\"duration_s\":%.17g,\"dt_s\":%.17g,"
             "\"envelope\":\"%s\",\"trise_s\":%.17g,\"tlvl_s\":%.17g,\"a0\":%.17g,"
             "\"alfa0\":%.17g,\"beta0\":%.17g,\"ipow\":%d,\"ts_s\":%.17g,\"tl_s\":%.17g,"
             "\"periods\":%d,\"cycles\":%d,\"damping\":%.17g,\"p\":%.17g,\"agmx_ms2\":%.17g,"
             "\"psd_floor\":%.17g,\"peak_adjust\":\"%s\",\"normalised_peak_g\":1}",
             d->site, d->ss, d->s1, d->sds, d->sd1, so->duration_s, so->dt_s,
             sl_simqke_envelope_name(so->envelope), so->trise_s, so->tlvl_s, so->a0, so->alfa0,
             so->beta0, so->ipow, so->ts_s, so->tl_s, so->nkk, so->ncycle, so->damping, so->p,
             so->agmx_ms2, so->psd_floor, so->peak_adjust_each_cycle ? "each" : "last");
}

int sl_store_set_save(struct sl_store *st, const struct sl_set_new *set,
                      const struct sl_motion_new *m, size_t n, int64_t *set_id, struct sl_err *err)
{
    char params[1024];
    params_json(set, n, params, sizeof params);
    if (sl_store_begin(st, err) < 0)
        return -1;
    int64_t id = 0;
    int rc = set_add(st, set->name, set->simqke ? "simqke" : "import",
                     set->simqke ? (int64_t)set->seed : -1, params, &id, err);
    for (size_t i = 0; i < n && rc == 0; i++)
        rc = motion_add(st, id, (int)i, m[i].name, m[i].source, m[i].dt_s, m[i].acc_ms2, m[i].n,
                        err);
    if (rc == 0)
        rc = sl_store_commit(st, err);
    if (rc < 0) {
        sl_store_rollback(st);
        return -1;
    }
    *set_id = id;
    return 0;
}

/* One motion row, checked before anything is copied: its sample count
 * against its blob's real size, its step. */
static int motion_row(struct sl_store *st, sqlite3_stmt *s, int64_t set_id, struct sl_motion *m,
                      struct sl_err *err)
{
    int oom = 0;
    m->motion_id = sqlite3_column_int64(s, 0);
    m->idx = sqlite3_column_int(s, 1);
    m->name = sl_db_col_strdup(s, 2, &oom);
    m->source = sl_db_col_strdup(s, 3, &oom);
    m->dt_s = sqlite3_column_double(s, 4);
    sqlite3_int64 n = sqlite3_column_int64(s, 5);
    const void *blob = sqlite3_column_blob(s, 6);
    size_t bytes = (size_t)sqlite3_column_bytes(s, 6);
    if (oom)
        return sl_err_set(err, "out of memory");
    char what[160] = "";
    if (sqlite3_column_type(s, 6) != SQLITE_BLOB)
        snprintf(what, sizeof what, "its samples are not a blob");
    else if (n < 2 || (uint64_t)n > SIZE_MAX / 8 || bytes != 8 * (size_t)n)
        snprintf(what, sizeof what, "the row says %lld samples, its blob holds %zu bytes",
                 (long long)n, bytes);
    else if (!(m->dt_s > 0) || !isfinite(m->dt_s))
        snprintf(what, sizeof what, "its time step is %g s", m->dt_s);
    if (*what)
        return sl_err_set(err, "%s: motion %lld (%s) of set %lld is damaged: %s", st->path,
                          (long long)m->motion_id, m->name, (long long)set_id, what);
    m->n = (size_t)n;
    if (!(m->acc_ms2 = malloc(bytes)))
        return sl_err_set(err, "out of memory for motion %lld (%zu samples)",
                          (long long)m->motion_id, m->n);
    from_le(blob, m->acc_ms2, m->n);
    return 0;
}

int sl_store_motions_load(struct sl_store *st, int64_t set_id, struct sl_motion_list *out,
                          struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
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
            if (!m) {
                sqlite3_finalize(s);
                sl_motion_list_free(out);
                return sl_err_set(err, "out of memory");
            }
            out->m = m;
        }
        struct sl_motion *m = &out->m[out->count++];
        memset(m, 0, sizeof *m);
        if (motion_row(st, s, set_id, m, err) < 0) {
            sqlite3_finalize(s);
            sl_motion_list_free(out);
            return -1;
        }
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        sl_motion_list_free(out);
        return sl_db_err(st, err, "cannot read motions");
    }
    return 0;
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

int sl_store_motion_named(struct sl_store *st, const char *name, struct sl_motion_list *out,
                          struct sl_err *err)
{
    memset(out, 0, sizeof *out);
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT m.motion_id, m.idx, m.name, m.source, m.dt_s, m.n_samples, "
                      "m.acc_ms2, m.set_id, t.name FROM motion m JOIN motion_set t USING (set_id) "
                      "WHERE m.name = ?1 OR (t.name = ?1 AND (SELECT count(*) FROM motion o "
                      "WHERE o.set_id = m.set_id) = 1) ORDER BY m.set_id LIMIT 2",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) {
        sqlite3_finalize(s);
        return 0;
    }
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(s);
        return sl_db_err(st, err, "cannot read motions");
    }
    char first[256];
    snprintf(first, sizeof first, "%s", (const char *)sqlite3_column_text(s, 8));
    if (!(out->m = calloc(1, sizeof *out->m))) {
        sqlite3_finalize(s);
        return sl_err_set(err, "out of memory");
    }
    out->count = 1;
    int got = motion_row(st, s, sqlite3_column_int64(s, 7), out->m, err);
    if (got == 0 && (rc = sqlite3_step(s)) != SQLITE_DONE)
        got = rc == SQLITE_ROW ? sl_err_set(err, "motion '%s' is in more than one set (%s, %s)",
                                            name, first, (const char *)sqlite3_column_text(s, 8))
                               : sl_db_err(st, err, "cannot read motions");
    sqlite3_finalize(s);
    if (got < 0) {
        sl_motion_list_free(out);
        return -1;
    }
    return 1;
}

/* the motion of set_id whose name is mname (NULL: its one motion): 1, 0 */
static int ref_row(struct sl_store *st, int64_t set_id, const char *mname, int64_t *motion_id,
                   struct sl_motion *m, struct sl_err *err)
{
    sqlite3_stmt *s;
    if (sl_db_prepare(st,
                      "SELECT motion_id, idx, name, source, dt_s, n_samples, acc_ms2 FROM motion "
                      "WHERE set_id = ?1 AND (?2 IS NULL OR name = ?2) ORDER BY idx LIMIT 1",
                      &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, set_id);
    sqlite3_bind_text(s, 2, mname, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s), found = 0;
    if (rc == SQLITE_ROW) {
        *motion_id = sqlite3_column_int64(s, 0);
        found = 1;
        if (m) {
            memset(m, 0, sizeof *m);
            if (motion_row(st, s, set_id, m, err) < 0)
                found = -1;
        }
    } else if (rc != SQLITE_DONE) {
        found = sl_db_err(st, err, "cannot read motions");
    }
    sqlite3_finalize(s);
    return found;
}

int sl_store_motion_ref(struct sl_store *st, const char *ref, int64_t *motion_id,
                        struct sl_motion *m, struct sl_err *err)
{
    int64_t set_id;
    int found = sl_store_set_find(st, ref, &set_id, NULL, err);
    if (found < 0)
        return -1;
    if (found) {
        sqlite3_stmt *s;
        if (sl_db_prepare(st, "SELECT count(*) FROM motion WHERE set_id = ?", &s, err) < 0)
            return -1;
        sqlite3_bind_int64(s, 1, set_id);
        long count = sqlite3_step(s) == SQLITE_ROW ? (long)sqlite3_column_int64(s, 0) : -1;
        sqlite3_finalize(s);
        if (count < 0)
            return sl_db_err(st, err, "cannot count motions");
        if (count != 1)
            return sl_err_set(err, "set '%s' holds %ld motions: name one as %s/MOTION", ref, count,
                              ref),
                   0;
        return ref_row(st, set_id, NULL, motion_id, m, err);
    }
    const char *slash = strrchr(ref, '/');
    if (!slash)
        return sl_err_set(err, "no stored motion set '%s'", ref), 0;
    char set[256];
    size_t len = (size_t)(slash - ref);
    if (len >= sizeof set)
        return sl_err_set(err, "no stored motion set '%.*s'", (int)len, ref), 0;
    memcpy(set, ref, len);
    set[len] = 0;
    if ((found = sl_store_set_find(st, set, &set_id, NULL, err)) <= 0)
        return found < 0 ? -1 : (sl_err_set(err, "no stored motion set '%s'", set), 0);
    found = ref_row(st, set_id, slash + 1, motion_id, m, err);
    if (found == 0)
        sl_err_set(err, "set '%s' has no motion '%s'", set, slash + 1);
    return found;
}

int sl_store_set_simqke(struct sl_store *st, int64_t set_id, struct sl_simqke_opts *so,
                        struct sl_nehrp *target, struct sl_err *err)
{
    static const char *const num[] = {"duration_s", "dt_s",   "trise_s", "tlvl_s", "a0",
                                      "alfa0",      "beta0",  "ipow",    "ts_s",   "tl_s",
                                      "periods",    "cycles", "damping", "p",      "agmx_ms2",
                                      "psd_floor",  "ss",     "s1"};
    enum { NNUM = sizeof num / sizeof num[0] };
    char sql[2048];
    int at = snprintf(sql, sizeof sql,
                      "SELECT kind, json_extract(params, '$.site'), json_extract(params, "
                      "'$.envelope'), json_extract(params, '$.peak_adjust')");
    for (int i = 0; i < NNUM; i++)
        at += snprintf(sql + at, sizeof sql - (size_t)at, ", json_extract(params, '$.%s')", num[i]);
    snprintf(sql + at, sizeof sql - (size_t)at, " FROM motion_set WHERE set_id = ?");
    sqlite3_stmt *s;
    if (sl_db_prepare(st, sql, &s, err) < 0)
        return -1;
    sqlite3_bind_int64(s, 1, set_id);
    int rc = sqlite3_step(s), found = 0;
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(s);
        return rc == SQLITE_DONE ? 0 : sl_db_err(st, err, "cannot read the set");
    }
    const char *kind = (const char *)sqlite3_column_text(s, 0);
    if (kind && !strcmp(kind, "simqke")) {
        double v[NNUM];
        int whole = 1;
        for (int i = 0; i < NNUM; i++) {
            whole &= sqlite3_column_type(s, 4 + i) != SQLITE_NULL;
            v[i] = sqlite3_column_double(s, 4 + i);
        }
        const char *site = (const char *)sqlite3_column_text(s, 1);
        const char *env = (const char *)sqlite3_column_text(s, 2);
        const char *adj = (const char *)sqlite3_column_text(s, 3);
        int envelope = -1;
        for (int e = SL_ENV_STATIONARY; env && e <= SL_ENV_COMPOUND; e++)
            if (!strcmp(env, sl_simqke_envelope_name(e)))
                envelope = e;
        if (!whole || !site || !adj || envelope < 0) {
            found = sl_err_set(err, "%s: motion set %lld is damaged: its SIMQKE settings", st->path,
                               (long long)set_id);
        } else {
            *so = (struct sl_simqke_opts){.duration_s = v[0],
                                          .dt_s = v[1],
                                          .envelope = envelope,
                                          .trise_s = v[2],
                                          .tlvl_s = v[3],
                                          .a0 = v[4],
                                          .alfa0 = v[5],
                                          .beta0 = v[6],
                                          .ipow = (int)v[7],
                                          .ts_s = v[8],
                                          .tl_s = v[9],
                                          .nkk = (int)v[10],
                                          .ncycle = (int)v[11],
                                          .damping = v[12],
                                          .p = v[13],
                                          .agmx_ms2 = v[14],
                                          .psd_floor = v[15],
                                          .peak_adjust_each_cycle = !strcmp(adj, "each")};
            found = sl_nehrp_init(target, site[0], v[16], v[17], err) < 0 ? -1 : 1;
        }
    }
    sqlite3_finalize(s);
    return found;
}

int sl_store_set_extend(struct sl_store *st, int64_t set_id, int first,
                        const struct sl_motion_new *m, size_t n, struct sl_err *err)
{
    if (sl_store_begin(st, err) < 0)
        return -1;
    int rc = 0;
    for (size_t i = 0; i < n && rc == 0; i++)
        rc = motion_add(st, set_id, first + (int)i, m[i].name, m[i].source, m[i].dt_s, m[i].acc_ms2,
                        m[i].n, err);
    if (rc == 0)
        return sl_store_commit(st, err);
    sl_store_rollback(st);
    return -1;
}
