/* cmd_demo.c — `shakelab demo`: the report's analytical campaign from
 * nothing: 90 SIMQKE motions on the NEHRP 1997 target (class D, Ss 3, S1 1),
 * HPGA 0.3-1.0 g, k = 0, 1/4, 1/3, 1/2, mu_d = 0.1, 0.2, 0.21, 0.3, 0.4 -
 * Tables 2.4-2.11, 3.3 and 3.5 - into the store. */
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <errno.h>
#include <math.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "formats/chanmap.h"
#include "lab/campaign.h"
#include "lab/motions.h"
#include "lab/record.h"
#include "model/err.h"
#include "model/nehrp.h"
#include "model/simqke.h"
#include "model/paper.h"
#include "model/units.h"
#include "store/motions.h"
#include "store/runs.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab demo [--seed S] [--threads N] [--out DIR] [--records DIR]\n"
    "\n"
    "The whole pipeline from nothing, into the store (--db, default ./shakelab.db):\n"
    " 1. the report's 90 SIMQKE motions (set 'demo-nehrp97-seed-S', reused if there)\n"
    "    and its analytical campaign: HPGA 0.3-1.0 g x k = 0, 1/4, 1/3, 1/2 x\n"
    "    mu_d = 0.1, 0.2, 0.21, 0.3, 0.4 (Tables 2.4-2.11, 3.3, 3.5), printed;\n"
    " 2. the report's friction tests (pull 0.143, tilt 0.455 -> mu_d 0.209);\n"
    " 3. the report's experimental design (Table 3.1: five records, HPGA 0.3-0.7,\n"
    "    four k, 10/10/13/13/11 runs per HPGA) through the simulated rig (true\n"
    "    mu_s 0.3, mu_d 0.21, 0.002 g noise, 16-bit ADC), each run reduced; the\n"
    "    records are El Centro, Taft, Pacoima, Kobe and Northridge from --records\n"
    "    (default ../shared/records) when there, else five generated motions;\n"
    " 4. a campaign at mu_d from the friction tests, and the comparison.\n"
    "Run files and the report (report.html) go to --out (default shakelab-demo/).\n";

struct demo_record {
    const char *file;
    double dt;
};

/* the report's five, as SLAMMER's library names them */
static const struct demo_record records[5] = {
    {"Imperial_Valley_1940__ELC-180.txt", 0.01}, {"Kern_County_1952__TAF-021.txt", 0.01},
    {"San_Fernando_1971__PUL-164.txt", 0.01},    {"Kobe_Japan_1995__KJM-000.txt", 0.02},
    {"Northridge_1994__SYL-360.txt", 0.02},
};

static const char demo_map[] = "[acquisition]\nrate = 100\n\n"
                               "[channel table_h]\ninput = 0\nrole = table_h\nunit = g\n"
                               "scale = 0.0001\nfull_scale = 3.0\n\n"
                               "[channel table_v]\ninput = 1\nrole = table_v\nunit = g\n"
                               "scale = 0.0001\nfull_scale = 3.0\n\n"
                               "[channel block_h]\ninput = 2\nrole = block_h\nunit = g\n"
                               "scale = 0.0001\nfull_scale = 3.0\n\n"
                               "[channel lvdt]\ninput = 3\nrole = lvdt\nunit = in\n"
                               "scale = 0.001\nfull_scale = 30\n";

/* Table 3.1 through the simulated rig, each run recorded and reduced like
 * 'shakelab record' does it. */
static int experiments(const struct cli *c, struct sl_store *st, const char *out,
                       char motion[5][4096], const double *mdt, const char *names[5], int *nruns,
                       struct sl_err *e)
{
    const double *hpga = sl_paper_exp_hpga_g, *kv = sl_paper_k;
    const int *count = sl_paper_exp_runs;
    struct sl_chanmap map;
    if (sl_chanmap_parse(demo_map, "demo map", &map, e) < 0)
        return -1;
    int total = 0, tty = cli_is_tty(stderr);
    for (size_t ik = 0; ik < sl_paper_nk; ik++)
        for (size_t ih = 0; ih < sl_paper_nexp_hpga; ih++)
            for (int r = 0; r < count[ih]; r++) {
                int rec = r % 5;
                char uri[8192], label[64], kb[32];
                snprintf(uri, sizeof uri,
                         "sim:motion=%s,dt=%g,hpga=%g,k=%.17g,mu_s=0.3,mu_d=0.21,noise=0.002,"
                         "seed=%d,adc_bits=16,post=5",
                         motion[rec], mdt[rec], hpga[ih], kv[ik], 1000 + total);
                snprintf(label, sizeof label, "demo k=%s", cli_k_label(kv[ik], kb, sizeof kb));
                struct sl_lab_record rq = {.uri = uri,
                                           .map = &map,
                                           .rate_hz = 100.0,
                                           .out_dir = out,
                                           .label = label,
                                           .record_name = names[rec],
                                           .target_hpga_g = hpga[ih],
                                           .target_k = kv[ik],
                                           .rep = r / 5 + 1,
                                           .stop = c->stop};
                struct sl_lab_recorded res;
                int rc = sl_lab_record(st, &rq, &res, e);
                if (rc == 0 && res.acq.failed)
                    rc = sl_err_set(e, "run %lld: %s", (long long)res.run_id, res.acq_err.msg);
                else if (rc == 0 && !res.hashed)
                    rc = sl_err_set(e, "run %lld: %s cannot be hashed", (long long)res.run_id,
                                    res.path);
                else if (rc == 0 && !res.logged)
                    *e = res.log_err, rc = -1;
                else if (rc == 0 && !res.reduced)
                    *e = res.reduce_err, rc = -1;
                sl_lab_recorded_free(&res);
                if (rc < 0)
                    return -1;
                total++;
                if (tty)
                    fprintf(stderr, "\r  recording the experiments: run %d of 228 ", total);
                if (c->stop && *c->stop)
                    return sl_err_set(e, "stopped by a signal after %d runs", total);
            }
    if (tty)
        fputc('\n', stderr);
    *nruns = total;
    return 0;
}

static int64_t set_id_of(struct sl_store *st, const char *name, struct sl_err *e)
{
    int64_t id = -1;
    return sl_store_set_find(st, name, &id, NULL, e) == 1 ? id : -1;
}

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

int cmd_demo(const struct cli *c, int argc, char **argv)
{
    static const struct option opts[] = {{"seed", 1, 0, 's'}, {"threads", 1, 0, 'j'},
                                         {"out", 1, 0, 'o'},  {"records", 1, 0, 'r'},
                                         {"help", 0, 0, 'h'}, {0, 0, 0, 0}};
    const char *out = "shakelab-demo", *recdir = NULL;
    long seed = 1997, threads = cli_threads_default();
    struct sl_err e;
    int o;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case 's':
            bad = cli_int(optarg, "--seed", 0, 2147483647L, &seed, &e);
            break;
        case 'j':
            bad = cli_int(optarg, "--threads", 1, 64, &threads, &e);
            break;
        case 'o':
            out = optarg;
            break;
        case 'r':
            recdir = optarg;
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("demo", "bad option");
        }
        if (bad)
            return cli_usage("demo", "%s", e.msg);
    }
    if (optind != argc)
        return cli_usage("demo", "unexpected argument '%s'", argv[optind]);
    struct sl_store *st = cli_open_store(c, "demo");
    if (!st)
        return CLI_FAIL;
    struct sl_surface_friction fe = {0};
    char set[64];
    snprintf(set, sizeof set, "demo-nehrp97-seed-%ld", seed);
    double t0 = seconds();
    int64_t set_id;
    int f = sl_store_set_find(st, set, &set_id, NULL, &e);
    if (f < 0)
        goto fail;
    if (f == 0) {
        struct sl_nehrp d;
        struct sl_simqke_opts so;
        sl_simqke_defaults(&so);
        int64_t id;
        if (sl_nehrp_init(&d, SL_PAPER_SITE, SL_PAPER_SS_G, SL_PAPER_S1_G, &e) < 0 ||
            sl_lab_generate(st, set, (uint64_t)seed, SL_PAPER_MOTIONS, &so, &d, (int)threads, &id,
                            &e) < 0)
            goto fail;
        printf("generated motion set '%s': 90 SIMQKE motions on the NEHRP 1997 class D "
               "spectrum (SDS 2.0 g, SD1 1.0 g), seed %ld, in %.2f s\n",
               set, seed, seconds() - t0);
    } else {
        printf("reusing motion set '%s' from %s\n", set, sl_store_path(st));
    }
    struct sl_lab_predict req = {.set_name = set,
                                 .grid = {sl_paper_hpga_g, sl_paper_nhpga, sl_paper_k, sl_paper_nk,
                                          sl_paper_mu_d, sl_paper_nmu_d, 0.0},
                                 .thresholds_in = sl_paper_thresholds_in,
                                 .nthr = sl_paper_nthresholds,
                                 .threads = (int)threads};
    double t1 = seconds();
    int64_t cid;
    if (sl_lab_predict(st, &req, &cid, &e) < 0)
        goto fail;
    printf("campaign %lld: 90 motions x 8 HPGA x 4 k x 5 mu_d = 14400 exact solutions, "
           "solved and stored in %.2f s\n",
           (long long)cid, seconds() - t1);
    if (predict_print(st, cid, 0, stdout, &e) < 0)
        goto fail;
    /* 2. the report's friction tests, once */
    if (sl_lab_friction(st, "demo-raised-floor", SL_PAPER_MU_D_OVER_MU_S, &fe, &e) < 0) {
        /* pulling: 14.0 ... 14.2 N on 100 N, mean 0.143; tilting: 24.40 and
         * 24.54 degrees, mean 0.455 */
        static const double force[5] = {14.0, 14.5, 14.2, 14.6, 14.2}, angle[2] = {24.40, 24.54};
        struct sl_friction_test t[7];
        for (int i = 0; i < 7; i++) {
            t[i] = i < 5 ? (struct sl_friction_test){.method = SL_FRICTION_PULL,
                                                     .force_n = force[i],
                                                     .normal_n = 100.0,
                                                     .note = "demo: the report's pulling tests, "
                                                             "mean 0.143"}
                         : (struct sl_friction_test){.method = SL_FRICTION_TILT,
                                                     .angle_deg = angle[i - 5],
                                                     .note = "demo: the report's tilting tests, "
                                                             "mean 0.455"};
            if ((i < 5 ? sl_friction_pull(t[i].force_n, t[i].normal_n, &t[i].mu_s, &e)
                       : sl_friction_tilt(t[i].angle_deg, &t[i].mu_s, &e)) < 0)
                goto fail;
        }
        if (sl_store_friction_add(st, "demo-raised-floor",
                                  "the report's raised floor and block (demo)", t, 7, &e) < 0 ||
            sl_lab_friction(st, "demo-raised-floor", SL_PAPER_MU_D_OVER_MU_S, &fe, &e) < 0)
            goto fail;
    }
    printf("\nfriction (surface demo-raised-floor): pull %.3f, tilt %.3f -> mu_s %.3f -> "
           "mu_d = 0.7 mu_s = %.4f\n",
           fe.est.mu_s_method[SL_FRICTION_PULL], fe.est.mu_s_method[SL_FRICTION_TILT], fe.est.mu_s,
           fe.est.mu_d);
    /* 3. the experiments */
    if (mkdir(out, 0777) < 0 && errno != EEXIST) {
        sl_err_set(&e, "%s: cannot create: %s", out, strerror(errno));
        goto fail;
    }
    char motion[5][4096];
    double mdt[5];
    const char *names[5];
    char dflt[4096];
    snprintf(dflt, sizeof dflt, "%s/records",
             getenv("SHAKELAB_SHARED") ? getenv("SHAKELAB_SHARED") : "../shared");
    const char *rd = recdir ? recdir : dflt;
    int have = 1;
    for (int i = 0; i < 5; i++) {
        int len = snprintf(motion[i], sizeof motion[i], "%.4000s/%s", rd, records[i].file);
        have &= len > 0 && (size_t)len < sizeof motion[i] && access(motion[i], R_OK) == 0;
    }
    static const char *const rnames[5] = {"El Centro", "Taft", "Pacoima", "Kobe", "Northridge"};
    if (have) {
        for (int i = 0; i < 5; i++) {
            mdt[i] = records[i].dt;
            names[i] = rnames[i];
        }
    } else {
        /* five of the generated motions, written out as time,acceleration files */
        struct sl_motion_list ml;
        if (sl_store_motions_load(st, set_id_of(st, set, &e), &ml, &e) < 0)
            goto fail;
        static const char *const gnames[5] = {"simqke-0", "simqke-1", "simqke-2", "simqke-3",
                                              "simqke-4"};
        for (int i = 0; i < 5 && i < (int)ml.count; i++) {
            snprintf(motion[i], sizeof motion[i], "%s/%s.txt", out, gnames[i]);
            FILE *f = fopen(motion[i], "w");
            if (!f) {
                sl_motion_list_free(&ml);
                sl_err_set(&e, "%s: cannot write", motion[i]);
                goto fail;
            }
            for (size_t k = 0; k < ml.m[i].n; k++)
                fprintf(f, "%.6f,%.17g\n", k * ml.m[i].dt_s, ml.m[i].acc_ms2[k] / SL_G);
            fclose(f);
            mdt[i] = ml.m[i].dt_s;
            names[i] = gnames[i];
        }
        sl_motion_list_free(&ml);
        printf("(%s not found: the experiments use five generated motions)\n", rd);
    }
    double t2 = seconds();
    int nruns = 0;
    int64_t existing = 0;
    if (sl_store_runs_count_labelled(st, "demo k=", &existing, &e) < 0)
        goto fail;
    if (existing >= 228) {
        printf("reusing the %lld demo runs already in %s\n", (long long)existing,
               sl_store_path(st));
    } else {
        if (experiments(c, st, out, motion, mdt, names, &nruns, &e) < 0)
            goto fail;
        printf("experiments: %d runs (Table 3.1) recorded through the simulated rig into %s/ "
               "and reduced, in %.2f s\n",
               nruns, out, seconds() - t2);
    }
    /* 4. the model at mu_d from friction, and the comparison */
    double mud[1] = {fe.est.mu_d};
    struct sl_lab_predict fr = {
        .set_name = set,
        .grid = {sl_paper_hpga_g, sl_paper_nhpga, sl_paper_k, sl_paper_nk, mud, 1, 0.0},
        .thresholds_in = sl_paper_thresholds_in,
        .nthr = sl_paper_nthresholds,
        .threads = (int)threads,
        .friction = &fe};
    int64_t fcid;
    if (sl_lab_predict(st, &fr, &fcid, &e) < 0)
        goto fail;
    printf("campaign %lld: the model at mu_d %.4f from the friction tests\n\n", (long long)fcid,
           fe.est.mu_d);
    if (compare_print(st, fcid, NULL, NULL, 0, 0, 0, 0, stdout, &e) < 0)
        goto fail;
    char report[4200];
    snprintf(report, sizeof report, "%.4000s/report.html", out);
    if (report_write(st, fcid, report, &e) < 0)
        goto fail;
    printf("\nthe report: %s\n", report);
    printf("\nthe store: %s (query it with the sqlite3 shell, e.g.\n"
           "  sqlite3 %s \"SELECT * FROM cell_compare WHERE campaign_id = %lld\")\n"
           "total %.1f s\n",
           sl_store_path(st), sl_store_path(st), (long long)fcid, seconds() - t0);
    sl_surface_friction_free(&fe);
    sl_store_close(st);
    return CLI_OK;
fail:
    sl_surface_friction_free(&fe);
    sl_store_close(st);
    return cli_fail("demo", &e);
}
