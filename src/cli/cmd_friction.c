/* cmd_friction.c — `shakelab friction add pull|tilt`, `friction summary`:
 * static friction from pulling tests (mu_s = F/N, eq. 3.1) and tilting tests
 * (mu_s = tan theta, eq. 3.2), averaged as the report does (the mean of the
 * method means, §3.2.3) and scaled to dynamic friction (mu_d = 0.7 mu_s by
 * default, the report's reading of Table C1). */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "model/err.h"
#include "model/units.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab friction add pull --force N --normal N [--surface S] [--note TEXT]\n"
    "       shakelab friction add tilt --angle DEG [--surface S] [--note TEXT]\n"
    "       shakelab friction summary [--surface S] [--scale 0.7] [--csv]\n"
    "\n"
    "Pulling test: mu_s = F / N (eq. 3.1); tilting test: mu_s = tan(angle) (eq. 3.2).\n"
    "The summary gives each method's mean and the row 'all': mu_s, the mean of the\n"
    "method means (as the report, §3.2.3), and mu_d = scale x mu_s; the default\n"
    "scale 0.7 is the report's reading of Table C1 (static/kinetic ratios,\n"
    "Dimarogonas 1996). The surface defaults to 'default' (summary: to 'default'\n"
    "or, if it has no tests, to the one surface that has).\n"
    "--csv: method,n,mu_s,scale,mu_d.\n";

static const char scale_source[] = "Table C1 (Dimarogonas 1996): the report's mu_d = 0.7 mu_s";

static int surface_id(struct sl_store *st, const char *name, int create, long long *id,
                      struct sl_err *e)
{
    sqlite3 *db = sl_store_db(st);
    sqlite3_stmt *s;
    if (create) {
        if (sqlite3_prepare_v2(db, "INSERT OR IGNORE INTO surface (name) VALUES (?)", -1, &s,
                               NULL) != SQLITE_OK)
            return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
        sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
        int rc = sqlite3_step(s);
        sqlite3_finalize(s);
        if (rc != SQLITE_DONE)
            return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
    }
    if (sqlite3_prepare_v2(db, "SELECT surface_id FROM surface WHERE name = ?", -1, &s, NULL) !=
        SQLITE_OK)
        return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    int found = sqlite3_step(s) == SQLITE_ROW;
    if (found)
        *id = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return found ? 0
                 : sl_err_set(e, "%s: no friction tests for surface '%s'", sl_store_path(st), name);
}

/* no surface named: 'default' if it has friction tests, else the only
 * surface that has any, else 'default' (whose absence the caller reports) */
static void default_surface(struct sl_store *st, char *name, size_t len)
{
    snprintf(name, len, "default");
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(sl_store_db(st),
                           "SELECT name FROM surface WHERE surface_id IN (SELECT surface_id FROM "
                           "friction_test) ORDER BY name = 'default' DESC, name LIMIT 2",
                           -1, &s, NULL) != SQLITE_OK)
        return;
    int n = 0;
    char first[128] = "";
    while (sqlite3_step(s) == SQLITE_ROW && n < 2) {
        const char *v = (const char *)sqlite3_column_text(s, 0);
        if (n++ == 0)
            snprintf(first, sizeof first, "%s", v);
    }
    sqlite3_finalize(s);
    if (!strcmp(first, "default") || n == 1)
        snprintf(name, len, "%s", first);
}

int friction_estimate(struct sl_store *st, const char *surface, double scale,
                      struct friction_est *fe, struct sl_err *e)
{
    memset(fe, 0, sizeof *fe);
    fe->scale = scale;
    if (surface)
        snprintf(fe->surface, sizeof fe->surface, "%s", surface);
    else
        default_surface(st, fe->surface, sizeof fe->surface);
    surface = fe->surface;
    if (surface_id(st, surface, 0, &fe->surface_id, e) < 0)
        return -1;
    sqlite3 *db = sl_store_db(st);
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(db,
                           "SELECT method, count(*), avg(mu_s), group_concat(test_id) FROM "
                           "friction_test WHERE surface_id = ? GROUP BY method ORDER BY method",
                           -1, &s, NULL) != SQLITE_OK)
        return sl_err_set(e, "%s: %s", sl_store_path(st), sqlite3_errmsg(db));
    sqlite3_bind_int64(s, 1, fe->surface_id);
    double sum = 0;
    int nm = 0;
    char ids[2][512] = {"", ""};
    while (sqlite3_step(s) == SQLITE_ROW) {
        int m = !strcmp((const char *)sqlite3_column_text(s, 0), "tilt");
        fe->n[m] = sqlite3_column_int(s, 1);
        fe->mu_s[m] = sqlite3_column_double(s, 2);
        snprintf(ids[m], sizeof ids[m], "%s", sqlite3_column_text(s, 3));
        sum += fe->mu_s[m];
        nm++;
    }
    sqlite3_finalize(s);
    if (!nm)
        return sl_err_set(e,
                          "%s: no friction tests for surface '%s' (add them with 'shakelab "
                          "friction add')",
                          sl_store_path(st), surface);
    fe->mu_s_all = sum / nm; /* the mean of the method means */
    fe->mu_d = scale * fe->mu_s_all;
    snprintf(fe->json, sizeof fe->json,
             "{\"surface\":\"%s\",\"pull\":{\"n\":%d,\"mu_s\":%.17g,\"tests\":[%s]},"
             "\"tilt\":{\"n\":%d,\"mu_s\":%.17g,\"tests\":[%s]},\"mu_s\":%.17g,"
             "\"averaging\":\"mean of the method means\",\"scale\":%.17g,\"scale_source\":\"%s\","
             "\"mu_d\":%.17g}",
             surface, fe->n[0], fe->n[0] ? fe->mu_s[0] : 0.0, ids[0], fe->n[1],
             fe->n[1] ? fe->mu_s[1] : 0.0, ids[1], fe->mu_s_all, scale,
             scale == 0.7 ? scale_source : "given with --scale", fe->mu_d);
    return 0;
}

static int add(const struct cli *c, int argc, char **argv)
{
    if (argc < 2)
        return cli_usage("friction add", "pull or tilt");
    const char *method = argv[1];
    if (strcmp(method, "pull") && strcmp(method, "tilt"))
        return cli_usage("friction add", "the method is pull or tilt (got '%s')", method);
    static const struct option opts[] = {
        {"force", 1, 0, 'f'}, {"normal", 1, 0, 'n'}, {"angle", 1, 0, 'a'}, {"surface", 1, 0, 's'},
        {"note", 1, 0, 'o'},  {"help", 0, 0, 'h'},   {0, 0, 0, 0}};
    double force = NAN, normal = NAN, angle = NAN;
    const char *surface = "default", *note = NULL;
    struct sl_err e;
    int o;
    optind = 2;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case 'f':
            bad = cli_double(optarg, "--force", &force, &e);
            break;
        case 'n':
            bad = cli_double(optarg, "--normal", &normal, &e);
            break;
        case 'a':
            bad = cli_double(optarg, "--angle", &angle, &e);
            break;
        case 's':
            surface = optarg;
            break;
        case 'o':
            note = optarg;
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("friction add", "bad option");
        }
        if (bad)
            return cli_usage("friction add", "%s", e.msg);
    }
    if (optind != argc)
        return cli_usage("friction add", "unexpected argument '%s'", argv[optind]);
    double mu;
    int pull = !strcmp(method, "pull");
    if (pull) {
        if (isnan(force) || isnan(normal) || !isnan(angle))
            return cli_usage("friction add", "a pulling test takes --force N and --normal N");
        if (!(normal > 0))
            return cli_usage("friction add", "the normal force must be > 0 N (got %g)", normal);
        if (force < 0)
            return cli_usage("friction add", "the pulling force must be >= 0 N (got %g)", force);
        mu = force / normal; /* eq. 3.1 */
    } else {
        if (isnan(angle) || !isnan(force) || !isnan(normal))
            return cli_usage("friction add", "a tilting test takes --angle DEG");
        if (!(angle >= 0 && angle < 90))
            return cli_usage("friction add", "the angle must be in [0, 90) degrees (got %g)",
                             angle);
        mu = tan(angle * SL_PI / 180.0); /* eq. 3.2 */
    }
    struct sl_store *st = cli_open_store(c, "friction add");
    if (!st)
        return CLI_FAIL;
    long long sid;
    sqlite3_stmt *s = NULL;
    int rc = CLI_FAIL;
    if (sl_store_begin(st, &e) < 0 || surface_id(st, surface, 1, &sid, &e) < 0)
        goto fail;
    if (sqlite3_prepare_v2(sl_store_db(st),
                           "INSERT INTO friction_test (surface_id, method, force_n, normal_n, "
                           "angle_deg, mu_s, note) VALUES (?, ?, ?, ?, ?, ?, ?)",
                           -1, &s, NULL) != SQLITE_OK) {
        sl_err_set(&e, "%s: %s", sl_store_path(st), sqlite3_errmsg(sl_store_db(st)));
        goto fail;
    }
    sqlite3_bind_int64(s, 1, sid);
    sqlite3_bind_text(s, 2, method, -1, SQLITE_STATIC);
    if (pull) {
        sqlite3_bind_double(s, 3, force);
        sqlite3_bind_double(s, 4, normal);
    } else {
        sqlite3_bind_double(s, 5, angle);
    }
    sqlite3_bind_double(s, 6, mu);
    if (note)
        sqlite3_bind_text(s, 7, note, -1, SQLITE_STATIC);
    if (sqlite3_step(s) != SQLITE_DONE) {
        sl_err_set(&e, "%s: %s", sl_store_path(st), sqlite3_errmsg(sl_store_db(st)));
        goto fail;
    }
    if (sl_store_commit(st, &e) < 0)
        goto fail;
    printf("%s test on '%s': mu_s = %.6f\n", method, surface, mu);
    rc = CLI_OK;
    goto out;
fail:
    sl_store_rollback(st);
    cli_fail("friction add", &e);
out:
    sqlite3_finalize(s);
    sl_store_close(st);
    return rc;
}

static int summary(const struct cli *c, int argc, char **argv)
{
    static const struct option opts[] = {{"surface", 1, 0, 's'},
                                         {"scale", 1, 0, 'k'},
                                         {"csv", 0, 0, 'c'},
                                         {"help", 0, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *surface = NULL;
    double scale = 0.7;
    int csv = 0, o;
    struct sl_err e;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (o) {
        case 's':
            surface = optarg;
            break;
        case 'k':
            if (cli_double(optarg, "--scale", &scale, &e) < 0)
                return cli_usage("friction summary", "%s", e.msg);
            if (!(scale > 0 && scale <= 1))
                return cli_usage("friction summary", "--scale must be in (0, 1] (got %g)", scale);
            break;
        case 'c':
            csv = 1;
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("friction summary", "bad option");
        }
    }
    if (optind != argc)
        return cli_usage("friction summary", "unexpected argument '%s'", argv[optind]);
    struct sl_store *st = cli_open_store(c, "friction summary");
    if (!st)
        return CLI_FAIL;
    struct friction_est fe;
    int rc = friction_estimate(st, surface, scale, &fe, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("friction summary", &e);
    static const char *const names[] = {"pull", "tilt"};
    if (csv) {
        printf("method,n,mu_s,scale,mu_d\n");
        for (int m = 0; m < 2; m++)
            if (fe.n[m])
                printf("%s,%d,%.6f,%g,%.6f\n", names[m], fe.n[m], fe.mu_s[m], scale,
                       scale * fe.mu_s[m]);
        printf("all,%d,%.6f,%g,%.6f\n", fe.n[0] + fe.n[1], fe.mu_s_all, scale, fe.mu_d);
    } else {
        printf("surface '%s'\n%-6s %4s %10s %7s %10s\n", fe.surface, "method", "n", "mu_s", "scale",
               "mu_d");
        for (int m = 0; m < 2; m++)
            if (fe.n[m])
                printf("%-6s %4d %10.6f %7g %10.6f\n", names[m], fe.n[m], fe.mu_s[m], scale,
                       scale * fe.mu_s[m]);
        printf("%-6s %4d %10.6f %7g %10.6f   (mu_s: mean of the method means; scale: %s)\n", "all",
               fe.n[0] + fe.n[1], fe.mu_s_all, scale, fe.mu_d,
               scale == 0.7 ? scale_source : "given");
    }
    return CLI_OK;
}

int cmd_friction(const struct cli *c, int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help")) {
        fputs(help, argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_USAGE : CLI_OK;
    }
    if (!strcmp(argv[1], "add"))
        return add(c, argc - 1, argv + 1);
    if (!strcmp(argv[1], "summary"))
        return summary(c, argc - 1, argv + 1);
    return cli_usage("friction", "unknown subcommand '%s'", argv[1]);
}
