/* test_store.c — the store against a real SQLite file, read back through
 * SQLite's own API as an independent client:
 *  - migrations from an empty file and from each older schema with data in
 *    it, the data kept;
 *  - a store from a newer shakelab, and a file that is not a store, refused
 *    and left byte-identical;
 *  - every found / not-found / error path of the read functions (errors
 *    from a store whose tables were dropped behind its back);
 *  - faults injected without hooks: a trigger that RAISE(ABORT)s on the
 *    N-th insert of a write, for every N, after which nothing of that write
 *    remains and the write before it is intact. */
#define _GNU_SOURCE
#include <fcntl.h>
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "formats/chanmap.h"
#include "model/campaign.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "model/units.h"
#include "store/campaigns.h"
#include "store/db.h"
#include "store/friction.h"
#include "store/migrations.h"
#include "store/motions.h"
#include "store/runs.h"
#include "store/store.h"

static char dir[] = "/tmp/sl_store_XXXXXX";

static const char *path_of(const char *name)
{
    static char path[8][256];
    static int at;
    char *p = path[at++ % 8];
    snprintf(p, 256, "%s/%s", dir, name);
    return p;
}

/* the file through SQLite itself, no shakelab in between */
static sqlite3 *raw(const char *path)
{
    sqlite3 *db = NULL;
    CHECK(sqlite3_open(path, &db) == SQLITE_OK);
    sqlite3_busy_timeout(db, 5000);
    return db;
}

static void exec(sqlite3 *db, const char *sql)
{
    char *msg = NULL;
    if (sqlite3_exec(db, sql, NULL, NULL, &msg) != SQLITE_OK) {
        fprintf(stderr, "sql failed: %s: %s\n", sql, msg);
        CHECK(0);
    }
    sqlite3_free(msg);
}

/* the first column of the first row, as an integer (-999 for none) */
static long long q1(sqlite3 *db, const char *sql)
{
    sqlite3_stmt *s;
    long long v = -999;
    if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK)
        return -998;
    if (sqlite3_step(s) == SQLITE_ROW)
        v = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return v;
}

static long long count(const char *path, const char *sql)
{
    sqlite3 *db = raw(path);
    long long v = q1(db, sql);
    sqlite3_close(db);
    return v;
}

/* a file's bytes (malloc'd) */
static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)len + 1);
    *n = b ? fread(b, 1, (size_t)len, f) : 0;
    fclose(f);
    return b;
}

/* ---- migrations */

static void from_empty(void)
{
    const char *p = path_of("empty.db");
    struct sl_err e;
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    sl_store_close(st);
    CHECK(count(p, "PRAGMA user_version") == sl_migrations_count);
    CHECK(count(p, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                   "('surface', 'friction_test', 'motion_set', 'motion', 'run', 'channel', "
                   "'reduction', 'campaign', 'campaign_threshold', 'prediction_cell', "
                   "'prediction_exceed', 'prediction')") == 12);
    CHECK(count(p, "SELECT count(*) FROM sqlite_master WHERE type = 'view' AND name IN "
                   "('cell_prediction', 'run_result', 'cell_experiment', 'cell_compare')") == 4);
    /* opening again changes nothing */
    st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    sl_store_close(st);
    CHECK(count(p, "PRAGMA user_version") == sl_migrations_count);
}

/* a store left at schema `version` by an older shakelab, with data */
static void from_older(int version)
{
    char name[32];
    snprintf(name, sizeof name, "v%d.db", version);
    const char *p = path_of(name);
    sqlite3 *db = raw(p);
    for (int v = 0; v < version; v++)
        exec(db, sl_migrations[v]);
    char sql[64];
    snprintf(sql, sizeof sql, "PRAGMA user_version = %d", version);
    exec(db, sql);
    exec(db, "INSERT INTO surface (name) VALUES ('kept');"
             "INSERT INTO run (run_id, target_hpga_g, target_k, driver_uri, rate_hz, started_at, "
             "status) VALUES (1, 0.5, 0, 'sim:x', 100, 't', 'complete');"
             "INSERT INTO reduction (run_id, processing_version, processing, peak_disp_m, flags) "
             "VALUES (1, 1, '{}', 0.0254, '')");
    sqlite3_close(db);
    struct sl_err e;
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    if (st) {
        struct sl_run_info ri;
        CHECK(sl_store_run_get(st, 1, &ri, &e) == 1);
        CHECK(!strcmp(ri.status, "complete") && ri.target_hpga_g == 0.5);
        sl_run_info_free(&ri);
        sl_store_close(st);
    }
    CHECK(count(p, "PRAGMA user_version") == sl_migrations_count);
    CHECK(count(p, "SELECT count(*) FROM surface WHERE name = 'kept'") == 1);
    /* 002's columns are there, empty for the old row; 003's views see it */
    CHECK(count(p, "SELECT hpga_deviation IS NULL AND mu_d_samples IS NULL FROM reduction") == 1);
    CHECK(count(p, "SELECT n_runs FROM cell_experiment WHERE threshold_in = 0.1") == 1);
}

/* a file shakelab must not touch: refused, its bytes as they were */
static void refused_untouched(const char *name, const char *want)
{
    const char *p = path_of(name);
    size_t n0, n1;
    char *before = slurp(p, &n0);
    struct sl_err e = {{0}};
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st == NULL);
    if (st)
        sl_store_close(st);
    if (!strstr(e.msg, want) || !strstr(e.msg, p)) {
        fprintf(stderr, "message '%s' lacks '%s' or the path\n", e.msg, want);
        CHECK(0);
    }
    char *after = slurp(p, &n1);
    CHECK(before && after && n0 == n1 && !memcmp(before, after, n0));
    char wal[300];
    snprintf(wal, sizeof wal, "%s-wal", p);
    CHECK(access(wal, F_OK) != 0);
    free(before);
    free(after);
}

static void migrations(void)
{
    from_empty();
    for (int v = 1; v < sl_migrations_count; v++)
        from_older(v);
    const char *p = path_of("newer.db");
    sqlite3 *db = raw(p);
    for (int v = 0; v < sl_migrations_count; v++)
        exec(db, sl_migrations[v]);
    exec(db, "PRAGMA user_version = 99");
    sqlite3_close(db);
    refused_untouched("newer.db", "written by a newer shakelab (schema 99");
    db = raw(p);
    exec(db, "PRAGMA user_version = -1");
    sqlite3_close(db);
    refused_untouched("newer.db", "schema version -1, which no shakelab writes");
    /* a migration that fails: the store's message, once, and the store as it
     * was (a schema-4 store that has, by hand, a table 005 makes) */
    const char *q = path_of("conflict.db");
    db = raw(q);
    for (int v = 0; v < 4; v++)
        exec(db, sl_migrations[v]);
    exec(db, "PRAGMA user_version = 4; CREATE TABLE store_identity (x)");
    sqlite3_close(db);
    {
        struct sl_err e = {{0}};
        char want[400];
        snprintf(want, sizeof want, "%s: migration 005 failed: table store_identity already exists",
                 q);
        CHECK(sl_store_open(q, SL_STORE_WRITE, &e) == NULL && !strcmp(e.msg, want));
        if (strcmp(e.msg, want))
            fprintf(stderr, "'%s'\n", e.msg);
        CHECK(count(q, "PRAGMA user_version") == 4);
    }
    db = raw(path_of("other.db"));
    exec(db, "CREATE TABLE photo (id INTEGER PRIMARY KEY)");
    sqlite3_close(db);
    refused_untouched("other.db", "is not a shakelab store (an SQLite database of another");
    /* reading never makes a store */
    struct sl_err e;
    CHECK(sl_store_open(path_of("none.db"), SL_STORE_READ, &e) == NULL &&
          strstr(e.msg, "no store at"));
    CHECK(access(path_of("none.db"), F_OK) != 0);
    struct sl_store *st = sl_store_open(path_of("empty.db"), SL_STORE_READ, &e);
    CHECK(st != NULL && !sl_store_readonly(st));
    sl_store_close(st);
    FILE *f = fopen(path_of("junk.db"), "w");
    fputs("this is not a database, and it is long enough to be read as a header\n", f);
    fclose(f);
    refused_untouched("junk.db", "junk.db");
}

/* ---- the read side, on a store filled through the store's own writes */

static const double mot[2][5] = {{0.0, 1.0, -2.0, 1.5, 0.0}, {0.0, -3.0, 2.5, -1.0, 0.5}};

static void fill(struct sl_store *st, int64_t *set_id, int64_t *sim_id, int64_t *cid, int64_t *fcid,
                 struct sl_prediction *pred, const struct sl_grid *g)
{
    struct sl_err e;
    struct sl_motion_new m[2] = {{"a.txt", "dir/a.txt", 0.01, mot[0], 5},
                                 {"b.txt", "dir/b.txt", 0.01, mot[1], 5}};
    struct sl_set_new imported = {.name = "rec", .unit = "g"};
    CHECK(sl_store_set_save(st, &imported, m, 2, set_id, &e) == 0);
    struct sl_simqke_opts so;
    sl_simqke_defaults(&so);
    struct sl_nehrp d;
    CHECK(sl_nehrp_init(&d, 'C', 1.5, 0.6, &e) == 0);
    struct sl_set_new gen = {.name = "gen", .simqke = &so, .target = &d, .seed = 77};
    CHECK(sl_store_set_save(st, &gen, m, 1, sim_id, &e) == 0);
    struct sl_motion_ref refs[2] = {{mot[0], 5, 0.01}, {mot[1], 5, 0.01}};
    CHECK(sl_campaign_run(refs, 2, g, 1, pred, &e) == 0);
    struct sl_motion_list ml;
    CHECK(sl_store_motions_load(st, *set_id, &ml, &e) == 0);
    int64_t ids[2] = {ml.m[0].motion_id, ml.m[1].motion_id};
    sl_motion_list_free(&ml);
    static const double thr[] = {0.1, 1.0};
    struct sl_campaign_meta meta = {.name = "c", .set_id = *set_id, .seed = -1, .version = "test"};
    CHECK(sl_store_campaign_save(st, &meta, g, ids, 2, pred, NULL, thr, 2, cid, &e) == 0);
    /* friction: 2 pulls and a tilt on 'floor' */
    struct sl_friction_test t[3] = {
        {.method = SL_FRICTION_PULL, .force_n = 10, .normal_n = 100, .mu_s = 0.1},
        {.method = SL_FRICTION_PULL, .force_n = 30, .normal_n = 100, .mu_s = 0.3},
        {.method = SL_FRICTION_TILT, .angle_deg = 20, .mu_s = 0.4, .note = "n"},
    };
    CHECK(sl_store_friction_add(st, "floor", "a floor", t, 3, &e) == 0);
    struct sl_surface_friction sf;
    CHECK(sl_store_surface_friction(st, "floor", 0.5, &sf, &e) == 1);
    struct sl_campaign_meta fmeta = {
        .name = "cf", .set_id = *set_id, .seed = -1, .friction = &sf, .version = "test"};
    struct sl_grid fg = *g;
    fg.mu_d = &sf.est.mu_d;
    fg.nmu = 1;
    struct sl_prediction *fp = calloc(sl_grid_size(&fg, 2), sizeof *fp);
    CHECK(sl_campaign_run(refs, 2, &fg, 1, fp, &e) == 0);
    CHECK(sl_store_campaign_save(st, &fmeta, &fg, ids, 2, fp, NULL, thr, 2, fcid, &e) == 0);
    free(fp);
    sl_surface_friction_free(&sf);
}

/* runs: two on the grid (HPGA 0.4, k 0) with reductions, one recording */
static void runs(struct sl_store *st, int64_t *ids)
{
    struct sl_err e;
    struct sl_chanmap map;
    CHECK(sl_chanmap_parse("[channel x]\ninput = 0\nrole = table_h\nunit = g\n"
                           "[channel l]\ninput = 1\nrole = lvdt\nunit = in\npoly = 0,0.001\n",
                           "map", &map, &e) == 0);
    for (int i = 0; i < 3; i++) {
        struct sl_run_new r = {.label = i < 2 ? "lab one" : NULL,
                               .record_name = i == 1 ? "B" : "A",
                               .target_hpga_g = 0.4,
                               .target_k = 0.0,
                               .rep = i,
                               .driver_uri = "sim:x",
                               .rate_hz = 100,
                               .channel_map = "[channel x]\n",
                               .out_dir = dir};
        char *path = NULL;
        CHECK(sl_store_run_begin(st, &r, &map, NULL, NULL, &ids[i], &path, &e) == 0);
        /* OUT_DIR/run-NNNNNN-IDENTITY.wav, absolute to open */
        char ident[33], want[64];
        CHECK(sl_store_identity(st, ident, &e) == 0 && strlen(ident) == 32);
        snprintf(want, sizeof want, "/run-%06lld-%.8s.wav", (long long)ids[i], ident);
        CHECK(path && path[0] == '/' && strstr(path, want));
        free(path);
    }
    CHECK(sl_store_run_end(st, ids[0], "complete", 500, "abc", NULL, &e) == 0);
    CHECK(sl_store_run_end(st, ids[1], "aborted", 300, NULL, "killed", &e) == 0);
    struct sl_reduction red = {.hpga_ms2 = 0.41 * SL_G,
                               .k = 0.0,
                               .peak_disp_m = 0.5 * SL_M_PER_IN,
                               .acc_at_peak_ms2 = 0.2 * SL_G,
                               .hpga_deviation = NAN,
                               .k_deviation = NAN,
                               .mu_d = NAN,
                               .mu_d_scatter = NAN};
    CHECK(sl_store_reduction_save(st, ids[0], &red, "{}", &e) == 0);
    red.peak_disp_m = 1.5 * SL_M_PER_IN;
    CHECK(sl_store_reduction_save(st, ids[1], &red, "{\"v\":1}", &e) == 0);
}

static int refuse_file(void *user, int64_t id, const char *path, struct sl_err *err)
{
    (void)user, (void)id, (void)path;
    return sl_err_set(err, "no file");
}

static void reads(void)
{
    const char *p = path_of("reads.db");
    struct sl_err e;
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    if (!st)
        return;
    static const double h[] = {0.2, 0.4}, k[] = {0.0, 0.5}, mu[] = {0.1, 0.3};
    struct sl_grid g = {h, 2, k, 2, mu, 2, 0.0, 0.0, NULL};
    struct sl_prediction pred[2 * 2 * 2 * 2];
    int64_t set_id, sim_id, cid, fcid, id, run[3];
    fill(st, &set_id, &sim_id, &cid, &fcid, pred, &g);
    runs(st, run);
    struct sl_err untouched = {"untouched"};

    /* motion sets */
    int64_t seed = 5;
    CHECK(sl_store_set_find(st, "rec", &id, &seed, &e) == 1 && id == set_id && seed == -1);
    CHECK(sl_store_set_find(st, "gen", &id, &seed, &e) == 1 && id == sim_id && seed == 77);
    e = untouched;
    CHECK(sl_store_set_find(st, "nope", &id, NULL, &e) == 0 && !strcmp(e.msg, "untouched"));
    char site = 0;
    double ss = 0, s1 = 0;
    CHECK(sl_store_set_target(st, sim_id, &site, &ss, &s1, &e) == 1);
    CHECK(site == 'C' && ss == 1.5 && s1 == 0.6);
    CHECK(sl_store_set_target(st, set_id, &site, &ss, &s1, &e) == 0); /* imported */
    CHECK(sl_store_set_target(st, 999, &site, &ss, &s1, &e) == 0);
    struct sl_set_summary *sets;
    size_t n;
    CHECK(sl_store_sets_list(st, &sets, &n, &e) == 0 && n == 2);
    if (n == 2) {
        CHECK(!strcmp(sets[0].name, "rec") && !strcmp(sets[0].kind, "import"));
        CHECK(sets[0].motions == 2 && sets[0].dt_s == 0.01 && sets[0].seed == -1);
        CHECK_REL(sets[0].duration_s, 0.04, 1e-15); /* 4 x 0.01 in SQL: rounding */
        CHECK(!strcmp(sets[1].kind, "simqke") && sets[1].seed == 77);
    }
    sl_set_summaries_free(sets, n);
    struct sl_motion_list ml;
    CHECK(sl_store_motions_load(st, set_id, &ml, &e) == 0 && ml.count == 2);
    if (ml.count == 2)
        CHECK(ml.m[1].n == 5 && !memcmp(ml.m[1].acc_ms2, mot[1], sizeof mot[1]) &&
              !strcmp(ml.m[1].name, "b.txt") && !strcmp(ml.m[1].source, "dir/b.txt"));
    sl_motion_list_free(&ml);
    CHECK(sl_store_motions_load(st, 999, &ml, &e) == 0 && ml.count == 0);

    /* campaigns */
    CHECK(sl_store_campaign_find(st, "c", &id, &e) == 1 && id == cid);
    char num[32];
    snprintf(num, sizeof num, "%lld", (long long)fcid);
    CHECK(sl_store_campaign_find(st, num, &id, &e) == 1 && id == fcid);
    e = untouched;
    CHECK(sl_store_campaign_find(st, "nope", &id, &e) == 0 && !strcmp(e.msg, "untouched"));
    struct sl_surface_friction sf;
    CHECK(sl_store_surface_friction(st, "floor", 0.5, &sf, &e) == 1);
    /* the mean of the method means: pull (0.1 + 0.3) / 2, tilt 0.4 */
    CHECK(sf.est.n[SL_FRICTION_PULL] == 2 && sf.est.n[SL_FRICTION_TILT] == 1);
    CHECK_REL(sf.est.mu_s, (0.2 + 0.4) / 2, 1e-15); /* rounding */
    CHECK_REL(sf.est.mu_d, 0.5 * 0.3, 1e-15);       /* rounding */
    CHECK(!strcmp(sf.tests[SL_FRICTION_PULL], "1,2") && !strcmp(sf.tests[SL_FRICTION_TILT], "3"));
    CHECK(sl_store_campaign_latest_friction(st, sf.surface_id, sf.est.mu_d, &id, &e) == 1 &&
          id == fcid);
    CHECK(sl_store_campaign_latest_friction(st, sf.surface_id, 0.2, &id, &e) == 0);
    CHECK(sl_store_campaign_latest_friction(st, 999, sf.est.mu_d, &id, &e) == 0);
    struct sl_campaign_info ci;
    CHECK(sl_store_campaign_get(st, fcid, &ci, &e) == 1);
    CHECK(!strcmp(ci.name, "cf") && !strcmp(ci.set_name, "rec") && ci.set_id == set_id);
    CHECK(!strcmp(ci.mu_d_source, "friction") && ci.has_friction);
    CHECK(ci.nh == 2 && ci.hpga_g[1] == 0.4 && ci.nk == 2 && ci.k[1] == 0.5 && ci.nmu == 1);
    CHECK(ci.nmu == 1 && ci.mu_d[0] == sf.est.mu_d);
    CHECK(!strcmp(ci.friction_surface, "floor") && ci.friction.n[SL_FRICTION_PULL] == 2);
    CHECK(ci.friction.mu_d == sf.est.mu_d && !strcmp(ci.scale_source, "given with --scale"));
    sl_campaign_info_free(&ci);
    CHECK(sl_store_campaign_get(st, cid, &ci, &e) == 1 && !ci.has_friction && ci.nmu == 2);
    CHECK(!strcmp(ci.mu_d_source, "value"));
    sl_campaign_info_free(&ci);
    CHECK(sl_store_campaign_get(st, 999, &ci, &e) == 0);
    sl_surface_friction_free(&sf);
    double *mus;
    CHECK(sl_store_campaign_mu_d(st, cid, &mus, &n, &e) == 0 && n == 2);
    free(mus);
    CHECK(sl_store_campaign_mu_d(st, 999, &mus, &n, &e) == 0 && n == 0);
    free(mus);

    /* the model's cells, recomputed here from the solutions */
    struct sl_cell_model *cm;
    CHECK(sl_store_cells_model(st, cid, &cm, &n, &e) == 0 && n == 2 * 2 * 2 * 2);
    for (size_t i = 0; i < n; i++) {
        size_t iu = cm[i].mu_d == 0.3, ih = cm[i].hpga_g == 0.4, ik = cm[i].k == 0.5;
        double sum = 0;
        int over = 0;
        for (size_t im = 0; im < 2; im++) {
            double pk = pred[sl_grid_slot(&g, im, iu, ih, ik)].peak_disp_m;
            sum += pk;
            over += pk > cm[i].threshold_in * SL_M_PER_IN;
        }
        CHECK(cm[i].n == 2);
        CHECK_REL(cm[i].mean_peak_disp_in, sum / 2 / SL_M_PER_IN,
                  1e-12); /* SQL avg() and m/in: rounding */
        CHECK(cm[i].p_exceed == over / 2.0);
    }
    free(cm);
    /* experiment beside model: the one run that counts at HPGA 0.4, k 0 (the
     * aborted and the recording ones do not): 0.5 in, beyond 0.1 in, not
     * beyond 1 in */
    struct sl_cell_compare *cc;
    CHECK(sl_store_cells_compare(st, cid, 0.1, &cc, &n, &e) == 0 && n == 2);
    if (n == 2) {
        CHECK(cc[0].hpga_g == 0.4 && cc[0].k == 0 && cc[0].threshold_in == 0.1);
        CHECK(cc[0].n_runs == 1 && cc[0].exp_p == 1.0 && cc[0].exp_n_exceed == 1);
        CHECK_REL(cc[0].exp_mean_peak_disp_in, 0.5, 1e-12); /* SQL avg() and m/in */
        CHECK(cc[1].threshold_in == 1.0 && cc[1].exp_p == 0.0 && cc[1].model_n == 2);
    }
    free(cc);
    CHECK(sl_store_cells_compare(st, cid, 0.2, &cc, &n, &e) == 0 && n == 0); /* no such mu_d */
    free(cc);
    struct sl_stripes s;
    CHECK(sl_store_stripes_model(st, cid, 0.3, 0.5, 1.0, &s, &e) == 0 && s.m == 2);
    if (s.m == 2)
        CHECK(s.hpga_g[0] == 0.2 && s.hpga_g[1] == 0.4 && s.n[0] == 2);
    sl_stripes_free(&s);
    CHECK(sl_store_stripes_model(st, cid, 0.3, 0.25, 1.0, &s, &e) == 0 && s.m == 0);
    sl_stripes_free(&s);
    CHECK(sl_store_stripes_experiment(st, 0.0, 1.0, &s, &e) == 0 && s.m == 1);
    if (s.m == 1)
        CHECK(s.hpga_g[0] == 0.4 && s.n[0] == 1 && s.n_exceed[0] == 0);
    sl_stripes_free(&s);
    CHECK(sl_store_stripes_experiment(st, 0.5, 1.0, &s, &e) == 0 && s.m == 0);
    sl_stripes_free(&s);

    /* runs */
    struct sl_run_info ri;
    CHECK(sl_store_run_get(st, run[1], &ri, &e) == 1);
    CHECK(!strcmp(ri.status, "aborted") && ri.target_hpga_g == 0.4 && isnan(ri.marker_left_m));
    CHECK(strstr(ri.file_path, "/run-000002-") && ri.file_path[0] == '/');
    sl_run_info_free(&ri);
    CHECK(sl_store_run_get(st, 999, &ri, &e) == 0);
    struct sl_run_ref *refs;
    CHECK(sl_store_runs_recording(st, &refs, &n, &e) == 0 && n == 1 && refs[0].run_id == run[2]);
    sl_run_refs_free(refs, n);
    CHECK(sl_store_runs_strongest(st, 0.0, 5, &refs, &n, &e) == 0 && n == 1); /* B aborted */
    if (n == 1)
        CHECK(refs[0].run_id == run[0] && !strcmp(refs[0].record_name, "A"));
    sl_run_refs_free(refs, n);
    CHECK(sl_store_runs_strongest(st, 0.0, 1, &refs, &n, &e) == 0 && n == 1);
    sl_run_refs_free(refs, n);
    CHECK(sl_store_runs_strongest(st, 0.5, 5, &refs, &n, &e) == 0 && n == 0);
    sl_run_refs_free(refs, n);
    int64_t *rid;
    CHECK(sl_store_runs_reducible(st, &rid, &n, &e) == 0 && n == 2 && rid[1] == run[1]);
    free(rid);
    int64_t cnt = -1;
    CHECK(sl_store_runs_count_labelled(st, "lab", &cnt, &e) == 0 && cnt == 2);
    CHECK(sl_store_runs_count_labelled(st, "LAB", &cnt, &e) == 0 && cnt == 0);
    CHECK(sl_store_run_mark_interrupted(st, run[2], &e) == 0);
    CHECK(sl_store_runs_recording(st, &refs, &n, &e) == 0 && n == 0);
    sl_run_refs_free(refs, n);
    const struct sl_run_change mleft = {.field = "marker_left_m", .value = 0.01},
                               mright = {.field = "marker_right_m", .value = 0.02},
                               bad = {.field = "status", .text = "complete"},
                               surf = {.field = "surface", .text = "steel"};
    CHECK(sl_store_run_change(st, run[0], &mleft, 1, NULL, &e) == 1);
    CHECK(sl_store_run_change(st, run[0], &mright, 1, "read again", &e) == 1);
    CHECK(sl_store_run_change(st, run[0], &mright, 1, NULL, &e) == 1); /* the same: not kept */
    CHECK(sl_store_run_change(st, run[0], &surf, 1, NULL, &e) == 1);
    CHECK(sl_store_run_get(st, run[0], &ri, &e) == 1 && ri.marker_left_m == 0.01 &&
          ri.marker_right_m == 0.02);
    sl_run_info_free(&ri);
    CHECK(sl_store_run_change(st, 999, &mleft, 1, NULL, &e) == 0);
    CHECK(sl_store_run_change(st, run[0], &bad, 1, NULL, &e) < 0 && strstr(e.msg, "'status'"));
    struct sl_run_edit *ed;
    CHECK(sl_store_run_edits(st, run[0], &ed, &n, &e) == 0 && n == 3);
    if (n == 3) {
        CHECK(!strcmp(ed[0].field, "marker_left_m") && !strcmp(ed[0].old_value, "") &&
              !strcmp(ed[0].new_value, "0.01") && !strcmp(ed[0].why, ""));
        CHECK(!strcmp(ed[1].why, "read again"));
        CHECK(!strcmp(ed[2].field, "surface") && !strcmp(ed[2].old_value, "default") &&
              !strcmp(ed[2].new_value, "steel"));
    }
    sl_run_edits_free(ed, n);
    CHECK(count(p, "SELECT count(*) FROM surface WHERE name = 'steel'") == 1);
    struct sl_run_row *rows;
    CHECK(sl_store_runs_list(st, &rows, &n, &e) == 0 && n == 3);
    if (n == 3) {
        CHECK(rows[0].frames == 500 && rows[0].rep == 0 && !strcmp(rows[0].label, "lab one"));
        CHECK(rows[0].peak_disp_m == 0.5 * SL_M_PER_IN && isnan(rows[0].mu_d));
        CHECK(!strcmp(rows[2].status, "interrupted") && isnan(rows[2].hpga_ms2) &&
              !strcmp(rows[2].label, "") && !strcmp(rows[2].flags, ""));
    }
    sl_run_rows_free(rows, n);
    CHECK(sl_store_run_unstarted(st, run[2], "no source", &e) == 0);
    /* a run whose file cannot be made is not kept; paths are kept relative
     * to the store's folder */
    struct sl_run_new r = {.target_hpga_g = NAN,
                           .target_k = NAN,
                           .rep = -1,
                           .driver_uri = "sim:x",
                           .rate_hz = 100,
                           .out_dir = dir};
    char *path = NULL;
    struct sl_chanmap one;
    CHECK(sl_chanmap_parse("[channel x]\ninput = 0\nrole = other\nunit = V\n", "m", &one, &e) == 0);
    CHECK(sl_store_run_begin(st, &r, &one, refuse_file, NULL, &id, &path, &e) == -1 &&
          !strcmp(e.msg, "no file"));
    CHECK(count(p, "SELECT count(*) FROM run") == 3);
    CHECK(count(p, "SELECT count(*) FROM run WHERE file_path GLOB 'run-00000?-*.wav'") == 2);
    CHECK(count(p, "SELECT count(*) FROM run WHERE status = 'failed' AND file_path IS NULL AND "
                   "message = 'no source' AND frames = 0") == 1);

    /* surfaces */
    CHECK(sl_store_surface_friction(st, "nope", 0.7, &sf, &e) == 0 && sf.surface_id == 0);
    sl_surface_friction_free(&sf);
    CHECK(sl_store_friction_add(st, "bare", NULL, NULL, 0, &e) == 0);
    CHECK(sl_store_surface_friction(st, "bare", 0.7, &sf, &e) == 0 && sf.surface_id > 0);
    sl_surface_friction_free(&sf);
    char *dflt;
    CHECK(sl_store_surface_default(st, &dflt, &e) == 0 && !strcmp(dflt, "floor"));
    free(dflt);
    struct sl_friction_test t = {.method = SL_FRICTION_TILT, .angle_deg = 10, .mu_s = 0.17};
    CHECK(sl_store_friction_add(st, "other", NULL, &t, 1, &e) == 0);
    CHECK(sl_store_surface_default(st, &dflt, &e) == 0 && !strcmp(dflt, "default"));
    free(dflt);
    sl_store_close(st);
}

/* every read on a store whose tables are gone: -1, naming the file */
static void errors(void)
{
    const char *p = path_of("broken.db");
    struct sl_err e;
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    if (!st)
        return;
    sqlite3 *db = raw(p);
    exec(db, "PRAGMA foreign_keys = OFF; DROP VIEW cell_compare; DROP VIEW cell_experiment; "
             "DROP VIEW run_result; DROP VIEW cell_prediction; DROP VIEW prediction_full; "
             "DROP TABLE prediction; DROP TABLE prediction_exceed; DROP TABLE prediction_cell; "
             "DROP TABLE campaign_threshold; DROP TABLE campaign; DROP TABLE reduction; "
             "DROP TABLE channel; DROP TABLE run; DROP TABLE motion; DROP TABLE motion_set; "
             "DROP TABLE friction_test; DROP TABLE surface");
    sqlite3_close(db);
    int64_t id, seed;
    size_t n;
    char site, *name;
    double x, *mus;
    int fails = 0, calls = 0;
#define FAILS(call)                                                                                \
    do {                                                                                           \
        e.msg[0] = 0;                                                                              \
        calls++;                                                                                   \
        if ((call) == -1 && strstr(e.msg, p))                                                      \
            fails++;                                                                               \
        else                                                                                       \
            fprintf(stderr, "%s: not -1 with the path (%s)\n", #call, e.msg);                      \
    } while (0)
    struct sl_set_summary *sets;
    struct sl_motion_list ml;
    struct sl_campaign_info ci;
    struct sl_cell_model *cm;
    struct sl_cell_compare *cc;
    struct sl_stripes s;
    struct sl_run_info ri;
    struct sl_run_ref *refs;
    struct sl_run_row *rows;
    struct sl_surface_friction sf;
    int64_t *ids;
    FAILS(sl_store_set_find(st, "x", &id, &seed, &e));
    FAILS(sl_store_sets_list(st, &sets, &n, &e));
    FAILS(sl_store_set_target(st, 1, &site, &x, &x, &e));
    FAILS(sl_store_motions_load(st, 1, &ml, &e));
    FAILS(sl_store_campaign_find(st, "x", &id, &e));
    FAILS(sl_store_campaign_latest_friction(st, 1, 0.2, &id, &e));
    FAILS(sl_store_campaign_get(st, 1, &ci, &e));
    FAILS(sl_store_campaign_mu_d(st, 1, &mus, &n, &e));
    FAILS(sl_store_cells_model(st, 1, &cm, &n, &e));
    FAILS(sl_store_cells_compare(st, 1, 0.2, &cc, &n, &e));
    FAILS(sl_store_stripes_model(st, 1, 0.2, 0, 1, &s, &e));
    FAILS(sl_store_stripes_experiment(st, 0, 1, &s, &e));
    FAILS(sl_store_run_get(st, 1, &ri, &e));
    FAILS(sl_store_runs_recording(st, &refs, &n, &e));
    FAILS(sl_store_run_mark_interrupted(st, 1, &e));
    FAILS(sl_store_runs_strongest(st, 0, 5, &refs, &n, &e));
    FAILS(sl_store_runs_reducible(st, &ids, &n, &e));
    FAILS(sl_store_runs_count_labelled(st, "x", &id, &e));
    FAILS(sl_store_run_change(st, 1, &(struct sl_run_change){.field = "rep", .value = 1}, 1, NULL,
                              &e));
    FAILS(sl_store_runs_list(st, &rows, &n, &e));
    FAILS(sl_store_surface_friction(st, "x", 0.7, &sf, &e));
    sl_surface_friction_free(&sf);
    FAILS(sl_store_surface_default(st, &name, &e));
#undef FAILS
    CHECK(calls == 22 && fails == calls);
    sl_store_close(st);
}

/* ---- faults: the N-th insert of a write fails */

/* BEFORE INSERT on each table: count down, and abort at zero */
static void arm(const char *path, int n, const char *const *tables)
{
    sqlite3 *db = raw(path);
    exec(db, "CREATE TABLE IF NOT EXISTS fault (n INTEGER); DELETE FROM fault");
    char sql[512];
    snprintf(sql, sizeof sql, "INSERT INTO fault VALUES (%d)", n);
    exec(db, sql);
    for (; *tables; tables++) {
        snprintf(sql, sizeof sql,
                 "DROP TRIGGER IF EXISTS fault_%s; CREATE TRIGGER fault_%s BEFORE INSERT ON %s "
                 "BEGIN UPDATE fault SET n = n - 1; SELECT RAISE(ABORT, 'injected fault') "
                 "WHERE (SELECT n FROM fault) = 0; END",
                 *tables, *tables, *tables);
        exec(db, sql);
    }
    sqlite3_close(db);
}

static void campaign_faults(void)
{
    static const char *const tables[] = {"campaign",        "campaign_threshold",
                                         "prediction_cell", "prediction_exceed",
                                         "prediction",      NULL};
    const char *p = path_of("faults.db");
    struct sl_err e;
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    if (!st)
        return;
    int64_t set_id, sim_id, cid, fcid;
    static const double h[] = {0.2, 0.4}, k[] = {0.0}, mu[] = {0.1};
    struct sl_grid g = {h, 2, k, 1, mu, 1, 0.0, 0.0, NULL};
    struct sl_prediction pred[4];
    fill(st, &set_id, &sim_id, &cid, &fcid, pred, &g);
    sl_store_close(st);
    long long rows0 = count(p, "SELECT count(*) FROM prediction");
    /* one campaign: 1 row, 2 thresholds, 2 cells each with 2 exceedance
     * counts and 2 predictions: 11 inserts */
    int total = 1 + 2 + 2 * (1 + 2 + 2), refused = 0;
    /* in one turn, then with a turn per statement: a fault after turns have
     * committed takes them out again */
    for (int n = 1; n <= 2 * (total + 1); n++) {
        int turns = n > total + 1;
        arm(p, turns ? n - total - 1 : n, tables);
        st = sl_store_open(p, SL_STORE_WRITE, &e);
        if (turns)
            st->turn_s = 0;
        struct sl_motion_list ml;
        CHECK(sl_store_motions_load(st, set_id, &ml, &e) == 0 && ml.count == 2);
        int64_t ids[2] = {ml.m[0].motion_id, ml.m[1].motion_id}, id;
        sl_motion_list_free(&ml);
        static const double thr[] = {0.1, 1.0};
        struct sl_campaign_meta meta = {
            .name = "faulty", .set_id = set_id, .seed = -1, .version = "test"};
        int rc = sl_store_campaign_save(st, &meta, &g, ids, 2, pred, NULL, thr, 2, &id, &e);
        sl_store_close(st);
        long long camp = count(p, "SELECT count(*) FROM campaign WHERE name = 'faulty'");
        long long rows = count(p, "SELECT count(*) FROM prediction");
        if (n != total + 1 && n != 2 * (total + 1)) {
            if (!strstr(e.msg, "injected fault"))
                fprintf(stderr, "fault at insert %d: '%s'\n", n, e.msg);
            refused += rc == -1 && strstr(e.msg, "injected fault") && camp == 0 && rows == rows0 &&
                       count(p, "SELECT count(*) FROM prediction_cell WHERE campaign_id NOT IN "
                                "(SELECT campaign_id FROM campaign)") == 0;
        } else { /* past the last insert: it goes through whole */
            CHECK(rc == 0 && camp == 1 && rows == rows0 + 4);
            CHECK(count(p, "SELECT count(*) FROM campaign WHERE status = 'writing'") == 0);
            if (!turns) { /* written again with turns */
                struct sl_store *s2 = sl_store_open(p, SL_STORE_WRITE, &e);
                sqlite3_exec(s2->db, "DELETE FROM campaign WHERE name = 'faulty'", NULL, NULL,
                             NULL);
                sl_store_close(s2);
            }
        }
    }
    CHECK(refused == 2 * total);
    /* the campaigns written before are intact */
    CHECK(count(p, "SELECT count(*) FROM campaign WHERE name IN ('c', 'cf')") == 2);
    CHECK(count(p, "SELECT count(*) FROM prediction p JOIN prediction_cell c USING (cell_id) "
                   "JOIN campaign USING (campaign_id) WHERE name = 'c'") == 4);
}

static void other_faults(void)
{
    const char *p = path_of("faults2.db");
    struct sl_err e;
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    sl_store_close(st);
    struct sl_chanmap map;
    CHECK(sl_chanmap_parse("[channel a]\ninput = 0\nrole = table_h\nunit = g\n"
                           "[channel b]\ninput = 1\nrole = lvdt\nunit = in\n",
                           "map", &map, &e) == 0);
    static const char *const run_tables[] = {"run", "channel", NULL};
    static const char *const set_tables[] = {"motion_set", "motion", NULL};
    static const char *const fr_tables[] = {"surface", "friction_test", NULL};
    int refused = 0;
    /* a run and its two channels: 3 inserts */
    for (int n = 1; n <= 3; n++) {
        arm(p, n, run_tables);
        st = sl_store_open(p, SL_STORE_WRITE, &e);
        struct sl_run_new r = {.target_hpga_g = NAN,
                               .target_k = NAN,
                               .rep = -1,
                               .driver_uri = "sim:x",
                               .rate_hz = 100,
                               .out_dir = dir};
        int64_t id;
        char *path = NULL;
        refused += sl_store_run_begin(st, &r, &map, NULL, NULL, &id, &path, &e) == -1 &&
                   strstr(e.msg, "injected fault");
        free(path);
        sl_store_close(st);
        CHECK(count(p, "SELECT count(*) FROM run") == 0);
        CHECK(count(p, "SELECT count(*) FROM channel") == 0);
    }
    /* a set and its two motions: 3 inserts */
    for (int n = 1; n <= 3; n++) {
        arm(p, n, set_tables);
        st = sl_store_open(p, SL_STORE_WRITE, &e);
        struct sl_motion_new m[2] = {{"a", "a", 0.01, mot[0], 5}, {"b", "b", 0.01, mot[1], 5}};
        struct sl_set_new set = {.name = "s", .unit = "g"};
        int64_t id;
        refused +=
            sl_store_set_save(st, &set, m, 2, &id, &e) == -1 && strstr(e.msg, "injected fault");
        sl_store_close(st);
        CHECK(count(p, "SELECT count(*) FROM motion_set") == 0);
        CHECK(count(p, "SELECT count(*) FROM motion") == 0);
    }
    /* a new surface and its two tests: 3 inserts */
    for (int n = 1; n <= 3; n++) {
        arm(p, n, fr_tables);
        st = sl_store_open(p, SL_STORE_WRITE, &e);
        struct sl_friction_test t[2] = {
            {.method = SL_FRICTION_PULL, .force_n = 1, .normal_n = 10, .mu_s = 0.1},
            {.method = SL_FRICTION_TILT, .angle_deg = 5, .mu_s = 0.087}};
        refused +=
            sl_store_friction_add(st, "s", NULL, t, 2, &e) == -1 && strstr(e.msg, "injected fault");
        sl_store_close(st);
        CHECK(count(p, "SELECT count(*) FROM surface") == 0);
        CHECK(count(p, "SELECT count(*) FROM friction_test") == 0);
    }
    CHECK(refused == 9);
}

/* What shakelab's own connection promises, seen through it and through a
 * second client: foreign keys on (a row for a run that is not there
 * refused; PRAGMA foreign_keys is per connection, so it is read from
 * shakelab's); the channel rows as the map has them (inputs that are not
 * the indexes, range 0 and its absence); and a failed run, reduced, never
 * counted among the experiment's runs. */
static void integrity(void)
{
    const char *p = path_of("integrity.db");
    struct sl_err e;
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    if (!st)
        return;
    CHECK(q1(st->db, "PRAGMA foreign_keys") == 1);
    struct sl_reduction red = {.hpga_ms2 = 0.5 * SL_G,
                               .k = 0.0,
                               .peak_disp_m = 1.0 * SL_M_PER_IN,
                               .acc_at_peak_ms2 = 0.2 * SL_G,
                               .hpga_deviation = 0.01,
                               .k_deviation = -0.02,
                               .mu_d = NAN,
                               .mu_d_scatter = NAN,
                               .flags = ""};
    CHECK(sl_store_reduction_save(st, 999, &red, "{}", &e) == -1 && strstr(e.msg, "FOREIGN KEY"));
    struct sl_chanmap map;
    CHECK(sl_chanmap_parse("[channel x]\ninput = 5\nrole = table_h\nunit = g\nrange = 0\n"
                           "aref = diff\n[channel l]\ninput = 2\nrole = lvdt\nunit = in\n",
                           "map", &map, &e) == 0);
    int64_t id[2];
    for (int i = 0; i < 2; i++) {
        struct sl_run_new r = {.target_hpga_g = 0.5,
                               .target_k = 0.0,
                               .rep = i,
                               .driver_uri = "sim:x",
                               .rate_hz = 100,
                               .out_dir = dir};
        char *path = NULL;
        CHECK(sl_store_run_begin(st, &r, &map, NULL, NULL, &id[i], &path, &e) == 0);
        free(path);
    }
    CHECK(sl_store_run_end(st, id[0], "complete", 500, NULL, NULL, &e) == 0);
    CHECK(sl_store_run_end(st, id[1], "failed", 300, NULL, "write failed", &e) == 0);
    CHECK(sl_store_reduction_save(st, id[0], &red, "{}", &e) == 0);
    red.peak_disp_m = 3.0 * SL_M_PER_IN;
    CHECK(sl_store_reduction_save(st, id[1], &red, "{}", &e) == 0);
    sl_store_close(st);
    char sql[512];
    snprintf(sql, sizeof sql,
             "SELECT count(*) FROM channel WHERE run_id = %lld AND ((idx = 0 AND name = 'x' AND "
             "input = 5 AND range_index = 0 AND aref = 'diff') OR (idx = 1 AND name = 'l' AND "
             "input = 2 AND range_index IS NULL AND aref IS NULL))",
             (long long)id[0]);
    CHECK(count(p, sql) == 2);
    /* the deviations where the reduction put them */
    CHECK(count(p, "SELECT count(*) FROM reduction WHERE hpga_deviation = 0.01 AND k_deviation = "
                   "-0.02") == 2);
    CHECK(count(p, "SELECT n_runs FROM cell_experiment WHERE threshold_in = 0.1") == 1);
    CHECK(count(p, "SELECT n_exceed FROM cell_experiment WHERE threshold_in = 2.0") == 0);
    CHECK(count(p, "PRAGMA foreign_key_check") == -999); /* no row */
}

/* A command waiting for the write lock says so, as db.h promises: a read
 * lock on the store file's byte 2^40 (seen here with fcntl, as another
 * process would see it) while it waits, gone once it has the lock. */
static void waiting(void)
{
    const char *p = path_of("waiting.db");
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    struct sl_err e;
    struct sl_store *st = sl_store_open(p, SL_STORE_WRITE, &e);
    CHECK(st != NULL);
    sl_store_close(st);
    /* the child opens nothing of SQLite's before it forks (no connection
     * crosses a fork); it starts once the parent holds the write lock */
    int go[2];
    CHECK(pipe(go) == 0);
    pid_t pid = fork();
    if (pid == 0) {
        char c;
        close(go[1]);
        if (read(go[0], &c, 1) != 1)
            _exit(2);
        struct sl_store *w = sl_store_open(p, SL_STORE_WRITE, &e);
        int ok = w && sl_store_begin(w, &e) == 0 && sl_store_commit(w, &e) == 0;
        sl_store_close(w);
        _exit(ok ? 0 : 1);
    }
    close(go[0]);
    sqlite3 *db = raw(p);
    exec(db, "BEGIN IMMEDIATE");
    CHECK(write(go[1], "g", 1) == 1);
    close(go[1]);
    int fd = open(p, O_RDONLY);
    int seen = 0;
    for (int i = 0; i < 300 && !seen; i++) { /* up to 3 s, well inside its 5 s wait */
        struct flock l = {
            .l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = (off_t)1 << 40, .l_len = 1};
        seen = fcntl(fd, F_OFD_GETLK, &l) == 0 && l.l_type == F_RDLCK;
        if (!seen)
            nanosleep(&(struct timespec){0, 10000000L}, NULL);
    }
    CHECK(seen);
    exec(db, "ROLLBACK");
    int status = -1;
    CHECK(waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0);
    struct flock l = {
        .l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = (off_t)1 << 40, .l_len = 1};
    CHECK(fcntl(fd, F_OFD_GETLK, &l) == 0 && l.l_type == F_UNLCK);
    close(fd);
    sqlite3_close(db);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    printf("test_store: a waiting writer seen and let in: %.2f s\n",
           (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
}

int main(void)
{
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    migrations();
    reads();
    integrity();
    waiting();
    errors();
    campaign_faults();
    other_faults();
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_done("test_store");
}
