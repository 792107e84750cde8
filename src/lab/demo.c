/* demo.c — the demo's script (see demo.h). */
#include "demo.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "formats/chanmap.h"
#include "formats/path.h"
#include "formats/record.h"
#include "lab/campaign.h"
#include "lab/compare.h"
#include "lab/motions.h"
#include "lab/plan.h"
#include "lab/record.h"
#include "lab/report.h"
#include "model/nehrp.h"
#include "model/paper.h"
#include "model/simqke.h"
#include "report/tables.h"
#include "store/campaigns.h"
#include "store/friction.h"
#include "store/motions.h"
#include "store/plans.h"
#include "store/runs.h"
#include "store/store.h"

enum { RECORDS = 5 };

/* the report's five records, as SLAMMER's library names them */
static const struct {
    const char *file, *name;
    double dt_s;
} records[RECORDS] = {
    {"Imperial_Valley_1940__ELC-180.txt", "El Centro", 0.01},
    {"Kern_County_1952__TAF-021.txt", "Taft", 0.01},
    {"San_Fernando_1971__PUL-164.txt", "Pacoima", 0.01},
    {"Kobe_Japan_1995__KJM-000.txt", "Kobe", 0.02},
    {"Northridge_1994__SYL-360.txt", "Northridge", 0.02},
};

/* the simulated rig: accelerometers at 1e-4 g a count, the LVDT at 1e-3 in */
static const char rig_map[] = "[acquisition]\nrate = 100\n\n"
                              "[channel table_h]\ninput = 0\nrole = table_h\nunit = g\n"
                              "scale = 0.0001\nfull_scale = 3.0\n\n"
                              "[channel table_v]\ninput = 1\nrole = table_v\nunit = g\n"
                              "scale = 0.0001\nfull_scale = 3.0\n\n"
                              "[channel block_h]\ninput = 2\nrole = block_h\nunit = g\n"
                              "scale = 0.0001\nfull_scale = 3.0\n\n"
                              "[channel lvdt]\ninput = 3\nrole = lvdt\nunit = in\n"
                              "scale = 0.001\nfull_scale = 30\n";
#define RUN_LABEL "demo k="
#define PLAN "table-3.1" /* the demo's plan: Table 3.1 */
#define SURFACE "demo-raised-floor"

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

/* 1. the motion set, made once */
static int motions(struct sl_store *st, const struct sl_lab_demo *d, const char *set,
                   struct sl_err *err)
{
    double t0 = seconds();
    int64_t id;
    int f = sl_store_set_find(st, set, &id, NULL, err);
    if (f < 0)
        return -1;
    if (f == 1) {
        fprintf(d->out, "reusing motion set '%s' from %s\n", set, sl_store_path(st));
        return 0;
    }
    struct sl_nehrp target;
    struct sl_simqke_opts so;
    sl_simqke_defaults(&so);
    if (sl_nehrp_init(&target, SL_PAPER_SITE, SL_PAPER_SS_G, SL_PAPER_S1_G, err) < 0 ||
        sl_lab_generate(st, set, d->seed, SL_PAPER_MOTIONS, &so, &target, d->threads, &id, err) < 0)
        return -1;
    fprintf(d->out,
            "generated motion set '%s': %d SIMQKE motions on the NEHRP 1997 class %c "
            "spectrum (SDS %.1f g, SD1 %.1f g), seed %llu, in %.2f s\n",
            set, SL_PAPER_MOTIONS, target.site, target.sds, target.sd1, (unsigned long long)d->seed,
            seconds() - t0);
    return 0;
}

/* the report's analytical campaign, or (friction given) one at its mu_d */
static int campaign(struct sl_store *st, const struct sl_lab_demo *d, const char *set,
                    const struct sl_surface_friction *friction, int64_t *id, struct sl_err *err)
{
    struct sl_lab_predict req = {
        .set_name = set,
        .grid = {.hpga_g = sl_paper_hpga_g,
                 .nh = sl_paper_nhpga,
                 .k = sl_paper_k,
                 .nk = sl_paper_nk,
                 .mu_d = sl_paper_mu_d,
                 .nmu = sl_paper_nmu_d},
        .thresholds_in = sl_paper_thresholds_in,
        .nthr = sl_paper_nthresholds,
        .threads = d->threads,
        .friction = friction,
    };
    if (friction) {
        req.grid.mu_d = &friction->est.mu_d;
        req.grid.nmu = 1;
    }
    return sl_lab_predict(st, &req, id, NULL, err);
}

/* 2. the report's friction tests, once: pulling 14.0 ... 14.2 N on 100 N
 * (mean 0.143), tilting 24.40 and 24.54 degrees (mean 0.455) */
static int friction(struct sl_store *st, const struct sl_lab_demo *d,
                    struct sl_surface_friction *fe, struct sl_err *err)
{
    if (sl_lab_friction(st, SURFACE, SL_PAPER_MU_D_OVER_MU_S, fe, err) < 0) {
        static const double force_n[] = {14.0, 14.5, 14.2, 14.6, 14.2},
                            angle_deg[] = {24.40, 24.54};
        enum { NPULL = sizeof force_n / sizeof force_n[0], NTILT = 2 };
        struct sl_friction_test t[NPULL + NTILT];
        for (int i = 0; i < NPULL; i++) {
            t[i] =
                (struct sl_friction_test){.method = SL_FRICTION_PULL,
                                          .force_n = force_n[i],
                                          .normal_n = 100.0,
                                          .note = "demo: the report's pulling tests, mean 0.143"};
            if (sl_friction_pull(t[i].force_n, t[i].normal_n, &t[i].mu_s, err) < 0)
                return -1;
        }
        for (int i = 0; i < NTILT; i++) {
            struct sl_friction_test *q = &t[NPULL + i];
            *q = (struct sl_friction_test){.method = SL_FRICTION_TILT,
                                           .angle_deg = angle_deg[i],
                                           .note = "demo: the report's tilting tests, mean 0.455"};
            if (sl_friction_tilt(q->angle_deg, &q->mu_s, err) < 0)
                return -1;
        }
        if (sl_store_friction_add(st, SURFACE, "the report's raised floor and block (demo)", t,
                                  NPULL + NTILT, err) < 0 ||
            sl_lab_friction(st, SURFACE, SL_PAPER_MU_D_OVER_MU_S, fe, err) < 0)
            return -1;
    }
    fprintf(d->out,
            "\nfriction (surface %s): pull %.3f, tilt %.3f -> mu_s %.3f -> mu_d = %g mu_s = "
            "%.4f\n",
            SURFACE, fe->est.mu_s_method[SL_FRICTION_PULL], fe->est.mu_s_method[SL_FRICTION_TILT],
            fe->est.mu_s, fe->est.scale, fe->est.mu_d);
    return 0;
}

/* the records the table plays: SLAMMER's five when they are there, else
 * five of the generated motions written out as record files */
struct demo_records {
    char *path[RECORDS];
    const char *name[RECORDS];
    double dt_s[RECORDS];
    char ref[RECORDS][192]; /* the stored motion each is, as a plan names it */
};

static void records_free(struct demo_records *r)
{
    for (int i = 0; i < RECORDS; i++)
        free(r->path[i]);
}

static int choose_records(struct sl_store *st, const struct sl_lab_demo *d, const char *set,
                          struct demo_records *r, struct sl_err *err)
{
    memset(r, 0, sizeof *r);
    int have = 1;
    for (int i = 0; i < RECORDS; i++) {
        if (!(r->path[i] = sl_path_join(d->records_dir, records[i].file)))
            return sl_err_set(err, "out of memory");
        have &= access(r->path[i], R_OK) == 0;
        r->name[i] = records[i].name;
        r->dt_s[i] = records[i].dt_s;
        snprintf(r->ref[i], sizeof r->ref[i], "%s", records[i].name); /* a set of its own */
    }
    if (have)
        return 0;
    static const char *const generated[RECORDS] = {"simqke-0", "simqke-1", "simqke-2", "simqke-3",
                                                   "simqke-4"};
    int64_t id = -1;
    struct sl_motion_list ml;
    if (sl_store_set_find(st, set, &id, NULL, err) < 0 ||
        sl_store_motions_load(st, id, &ml, err) < 0)
        return -1;
    int rc = 0;
    for (int i = 0; i < RECORDS && i < (int)ml.count && rc == 0; i++) {
        char file[32];
        snprintf(file, sizeof file, "%s.txt", generated[i]);
        free(r->path[i]);
        if (!(r->path[i] = sl_path_join(d->out_dir, file)))
            rc = sl_err_set(err, "out of memory");
        else
            rc = sl_record_write(r->path[i], ml.m[i].name, ml.m[i].source, NULL, ml.m[i].dt_s,
                                 ml.m[i].acc_ms2, ml.m[i].n, err);
        r->name[i] = generated[i];
        r->dt_s[i] = ml.m[i].dt_s;
        snprintf(r->ref[i], sizeof r->ref[i], "%s/%s", set, ml.m[i].name);
    }
    sl_motion_list_free(&ml);
    if (rc == 0)
        fprintf(d->out, "(%s not found: the experiments use five generated motions)\n",
                d->records_dir);
    return rc;
}

/* one of Table 3.1's runs through the simulated rig, recorded and reduced
 * as `shakelab record` does it */
static int experiment(struct sl_store *st, const struct sl_lab_demo *d,
                      const struct sl_chanmap *map, const struct demo_records *rec, int which,
                      double hpga, double k, int rep, int seed, int64_t plan_run_id,
                      struct sl_err *err)
{
    char kb[32], label[64];
    snprintf(label, sizeof label, RUN_LABEL "%s", sl_report_k_label(k, kb, sizeof kb));
    size_t len = strlen(rec->path[which]) + 256;
    char *uri = malloc(len);
    if (!uri)
        return sl_err_set(err, "out of memory");
    /* the block on the table: the report's raised floor (§3.2), its sensors'
     * noise and a 16-bit ADC */
    snprintf(uri, len,
             "sim:motion=%s,dt=%g,hpga=%g,k=%.17g,mu_s=0.3,mu_d=0.21,noise=0.002,seed=%d,"
             "adc_bits=16,post=5",
             rec->path[which], rec->dt_s[which], hpga, k, seed);
    struct sl_lab_record r = {.uri = uri,
                              .map = map,
                              .rate_hz = map->rate_hz,
                              .out_dir = d->out_dir,
                              .label = label,
                              .surface = SURFACE,
                              .record_name = rec->name[which],
                              .target_hpga_g = hpga,
                              .target_k = k,
                              .rep = rep,
                              .stop = d->stop,
                              .plan_run_id = plan_run_id,
                              .quicklook = 1};
    struct sl_lab_recorded res;
    int rc = sl_lab_record(st, &r, &res, err);
    if (rc == 0 && res.acq.failed)
        rc = sl_err_set(err, "run %lld: %s", (long long)res.run_id, res.acq_err.msg);
    else if (rc == 0 && !res.hashed)
        rc = sl_err_set(err, "run %lld: %s cannot be hashed", (long long)res.run_id, res.path);
    else if (rc == 0 && !res.logged)
        *err = res.log_err, rc = -1;
    else if (rc == 0 && !res.reduced)
        *err = res.reduce_err, rc = -1;
    else if (rc == 0 && !res.quicklook_written)
        *err = res.quicklook_err, rc = -1;
    sl_lab_recorded_free(&res);
    free(uri);
    return rc;
}

/* Table 3.1 as the demo's plan, made once: each SLAMMER record stored as a
 * set of its own named as the record (the generated ones are motions of
 * the demo's set already), and the plan of its cells' counts, the records
 * in turn (fixtures/plan-table-3.1.csv holds the same) */
static int demo_plan(struct sl_store *st, const struct demo_records *rec, struct sl_err *err)
{
    struct sl_plan p;
    int found = sl_store_plan_load(st, PLAN, &p, err);
    if (found != 0) {
        if (found == 1)
            sl_plan_free(&p);
        return found < 0 ? -1 : 0;
    }
    for (int i = 0; i < RECORDS; i++) {
        int64_t id;
        int have = sl_store_set_find(st, rec->ref[i], &id, NULL, err);
        if (have < 0)
            return -1;
        if (have || strchr(rec->ref[i], '/'))
            continue;
        struct sl_record *r;
        const char *path = rec->path[i];
        if (sl_lab_import_read(&path, 1, rec->dt_s[i], NULL, &r, err) < 0)
            return -1;
        int rc = sl_lab_import(st, rec->ref[i], NULL, &path, r, 1, &id, err);
        sl_lab_records_free(r, 1);
        if (rc < 0)
            return -1;
    }
    struct sl_lab_plan_cell cells[16 * 16];
    size_t n = 0;
    for (size_t ik = 0; ik < sl_paper_nk; ik++)
        for (size_t ih = 0; ih < sl_paper_nexp_hpga && n < 256; ih++)
            cells[n++] = (struct sl_lab_plan_cell){sl_paper_exp_hpga_g[ih], sl_paper_k[ik],
                                                   sl_paper_exp_runs[ih]};
    const char *refs[RECORDS];
    for (int i = 0; i < RECORDS; i++)
        refs[i] = rec->ref[i];
    struct sl_lab_plan_new q = {
        .name = PLAN, .records = refs, .nrec = RECORDS, .cells = cells, .ncells = n};
    struct sl_lab_plan_made made;
    return sl_lab_plan_create(st, &q, &made, err);
}

/* 3. Table 3.1's plan run: each planned run through the simulated rig, in
 * the plan's order */
static int run_all(struct sl_store *st, const struct sl_lab_demo *d, const struct demo_records *rec,
                   int planned, struct sl_err *err)
{
    struct sl_chanmap map;
    if (sl_chanmap_parse(rig_map, "demo map", &map, err) < 0)
        return -1;
    double t0 = seconds();
    struct sl_plan_run_state *pr;
    size_t n;
    if (demo_plan(st, rec, err) < 0 || sl_store_plan_status(st, PLAN, &pr, &n, err) < 0)
        return -1;
    int total = 0, rc = 0;
    for (size_t i = 0; i < n && rc == 0; i++) {
        int which = 0;
        while (which < RECORDS && strcmp(rec->ref[which], pr[i].record))
            which++;
        if (which == RECORDS) {
            rc = sl_err_set(err, "plan %s: record %s is not one of the demo's", PLAN, pr[i].record);
            break;
        }
        if (experiment(st, d, &map, rec, which, pr[i].hpga_g, pr[i].k, (int)pr[i].rep, 1000 + total,
                       pr[i].plan_run_id, err) < 0) {
            rc = -1;
            break;
        }
        total++;
        if (d->progress)
            fprintf(stderr, "\r  recording the experiments: run %d of %d ", total, planned);
        if (d->stop && *d->stop)
            rc = sl_err_set(err, "stopped by a signal after %d runs", total);
    }
    sl_plan_states_free(pr, n);
    if (rc < 0)
        return -1;
    if (d->progress)
        fputc('\n', stderr);
    fprintf(d->out,
            "experiments: %d runs (Table 3.1, plan '%s') recorded through the simulated rig into "
            "%s/ and reduced, in %.2f s\n",
            total, PLAN, d->out_dir, seconds() - t0);
    return 0;
}

static int experiments(struct sl_store *st, const struct sl_lab_demo *d, const char *set,
                       struct sl_err *err)
{
    if (mkdir(d->out_dir, 0777) < 0 && errno != EEXIST)
        return sl_err_set(err, "%s: cannot create: %s", d->out_dir, strerror(errno));
    struct demo_records rec;
    int64_t existing = 0;
    int planned = 0, rc = choose_records(st, d, set, &rec, err);
    for (size_t ih = 0; ih < sl_paper_nexp_hpga; ih++)
        planned += sl_paper_exp_runs[ih] * (int)sl_paper_nk;
    if (rc == 0)
        rc = sl_store_runs_count_labelled(st, RUN_LABEL, &existing, err);
    if (rc == 0 && existing >= planned)
        fprintf(d->out, "reusing the %lld demo runs already in %s\n", (long long)existing,
                sl_store_path(st));
    else if (rc == 0)
        rc = run_all(st, d, &rec, planned, err);
    records_free(&rec);
    return rc;
}

/* 4. the model at mu_d from friction, experiment beside it, the report */
static int comparison(struct sl_store *st, const struct sl_lab_demo *d, const char *set,
                      const struct sl_surface_friction *fe, int64_t *id, struct sl_err *err)
{
    if (campaign(st, d, set, fe, id, err) < 0)
        return -1;
    fprintf(d->out, "campaign %lld: the model at mu_d %.4f from the friction tests\n\n",
            (long long)*id, fe->est.mu_d);
    struct sl_lab_compare c;
    if (sl_lab_compare(st, *id, NULL, NULL, 0, -1, NULL, &c, err) < 0)
        return -1;
    sl_report_compare(d->out, c.campaign_id, c.mu_d, c.cells, c.ncells, 0, 0);
    sl_lab_compare_free(&c);
    /* the report's section 4.2 question: why do they differ? */
    struct sl_cell_explain *x;
    size_t nx, stale;
    double mu;
    if (sl_lab_explain(st, *id, NULL, NULL, &x, &nx, &mu, &stale, err) < 0)
        return -1;
    fputc('\n', d->out);
    sl_report_explain(d->out, *id, mu, x, nx, 0);
    free(x);
    char *report = sl_path_join(d->out_dir, "report.html");
    if (!report)
        return sl_err_set(err, "out of memory");
    int rc = sl_lab_report(st, *id, NULL, report, err);
    if (rc == 0)
        fprintf(d->out, "\nthe report: %s\n", report);
    free(report);
    return rc;
}

#define SET_PREFIX "demo-nehrp97-seed-"

/* the demo writes into a store of its own (a new one, or one an earlier
 * demo made), never among a lab's runs and campaigns */
static int own_store(struct sl_store *st, struct sl_err *err)
{
    int64_t runs = 0, campaigns = 0;
    if (sl_store_runs_count_others(st, RUN_LABEL, &runs, err) < 0 ||
        sl_store_campaigns_count_others(st, SET_PREFIX, &campaigns, err) < 0)
        return -1;
    if (runs || campaigns)
        return sl_err_set(err,
                          "%s holds %lld run%s and %lld campaign%s that are not the demo's: the "
                          "demo would mix 228 simulated runs into them. Give it a store of its "
                          "own: shakelab --db demo.db demo",
                          sl_store_path(st), (long long)runs, runs == 1 ? "" : "s",
                          (long long)campaigns, campaigns == 1 ? "" : "s");
    return 0;
}

int sl_lab_demo(struct sl_store *st, const struct sl_lab_demo *d, struct sl_err *err)
{
    double t0 = seconds();
    if (own_store(st, err) < 0)
        return -1;
    char set[64];
    snprintf(set, sizeof set, SET_PREFIX "%llu", (unsigned long long)d->seed);
    if (motions(st, d, set, err) < 0)
        return -1;
    double t1 = seconds();
    int64_t cid;
    if (campaign(st, d, set, NULL, &cid, err) < 0)
        return -1;
    fprintf(d->out,
            "campaign %lld: %d motions x %zu HPGA x %zu k x %zu mu_d = %zu exact solutions, "
            "solved and stored in %.2f s\n",
            (long long)cid, SL_PAPER_MOTIONS, sl_paper_nhpga, sl_paper_nk, sl_paper_nmu_d,
            (size_t)SL_PAPER_MOTIONS * sl_paper_nhpga * sl_paper_nk * sl_paper_nmu_d,
            seconds() - t1);
    struct sl_cell_model *cells;
    size_t n;
    if (sl_store_cells_model(st, cid, &cells, &n, err) < 0)
        return -1;
    int rc = sl_report_model_cells(d->out, cells, n, 0);
    free(cells);
    if (rc < 0)
        return sl_err_set(err, "out of memory");
    struct sl_surface_friction fe = {0};
    if (friction(st, d, &fe, err) < 0 || experiments(st, d, set, err) < 0 ||
        comparison(st, d, set, &fe, &cid, err) < 0) {
        sl_surface_friction_free(&fe);
        return -1;
    }
    sl_surface_friction_free(&fe);
    fprintf(d->out,
            "\nthe store: %s (query it with the sqlite3 shell, e.g.\n"
            "  sqlite3 %s \"SELECT * FROM cell_compare WHERE campaign_id = %lld\")\n"
            "total %.1f s\n",
            sl_store_path(st), sl_store_path(st), (long long)cid, seconds() - t0);
    return 0;
}
