/* cmd_friction.c — `shakelab friction add pull|tilt`, `friction summary`:
 * static friction from pulling tests (mu_s = F/N, eq. 3.1) and tilting tests
 * (mu_s = tan theta, eq. 3.2), averaged as the report does (the mean of the
 * method means, §3.2.3) and scaled to dynamic friction (mu_d = 0.7 mu_s by
 * default, the report's reading of Table C1). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "model/err.h"
#include "model/paper.h"
#include "lab/campaign.h"
#include "store/friction.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab friction add pull --force N --normal N [--surface S]\n"
    "                             [--note TEXT]\n"
    "       shakelab friction add tilt --angle DEG [--surface S] [--note TEXT]\n"
    "       shakelab friction summary [--surface S] [--scale 0.7] [--csv]\n"
    "\n"
    "Static friction from pulling tests (mu_s = F / N, eq. 3.1) and tilting\n"
    "tests (mu_s = tan(angle), eq. 3.2), and from them mu_d for predict.\n"
    "'shakelab help friction add' and 'shakelab help friction summary' say more.\n";

static const char add_help[] =
    "usage: shakelab friction add pull --force N --normal N [--surface S]\n"
    "                             [--note TEXT]\n"
    "       shakelab friction add tilt --angle DEG [--surface S] [--note TEXT]\n"
    "\n"
    "Stores one friction test of a surface. A pulling test: mu_s = F / N\n"
    "(eq. 3.1), with --force the force that starts the block sliding and\n"
    "--normal the normal force, both in newtons. A tilting test: mu_s =\n"
    "tan(angle) (eq. 3.2), with --angle the tilt in degrees at which it starts.\n"
    "--surface: the surface tested (default: the configured surface, see\n"
    "'shakelab config', else 'default'); --note: any text, kept with the test.\n";

static const char summary_help[] =
    "usage: shakelab friction summary [--surface S] [--scale 0.7] [--csv]\n"
    "\n"
    "Each method's mean and the row 'all': mu_s, the mean of the method means\n"
    "(as the report, §3.2.3), and mu_d = scale x mu_s; the default scale 0.7 is\n"
    "the report's reading of Table C1 (static/kinetic ratios, Dimarogonas 1996).\n"
    "The surface is --surface, else the configured one (see 'shakelab config'),\n"
    "else 'default' or, if it has no tests, the one surface that has.\n"
    "--csv: method,n,mu_s,scale,mu_d.\n";

/* a pull's forces in N, a tilt's angle in degrees, the mu_d / mu_s scale */
static const struct cli_range force_n = {0, 1e9, 0, 0, "N"}, normal_n = {0, 1e9, 1, 0, "N"},
                              angle_deg = {0, 90, 0, 1, "degrees"}, scale_range = {0, 1, 1, 0, ""};

static int add(const struct cli *c, int argc, char **argv)
{
    if (cli_help_asked(argc, argv, 1)) { /* before the method */
        fputs(add_help, stdout);
        return CLI_OK;
    }
    if (argc < 2)
        return cli_usage("friction add", "give the method: pull or tilt");
    const char *method = argv[1];
    if (strcmp(method, "pull") && strcmp(method, "tilt"))
        return cli_usage("friction add", "the method is pull or tilt (got '%s')", method);
    double force = NAN, normal = NAN, angle = NAN;
    const char *surface = c->surface, *note = NULL;
    const struct cli_opt opts[] = {
        CLI_OPT_IN("force", CLI_DOUBLE, &force, &force_n),
        CLI_OPT_IN("normal", CLI_DOUBLE, &normal, &normal_n),
        CLI_OPT_IN("angle", CLI_DOUBLE, &angle, &angle_deg),
        CLI_OPT("surface", CLI_STRING, &surface),
        CLI_OPT("note", CLI_STRING, &note),
        {0},
    };
    int next, rc = cli_parse("friction add", add_help, opts, argc, argv, 2, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next != argc)
        return cli_usage("friction add", "unexpected argument '%s'", argv[next]);
    struct sl_err e;
    int pull = !strcmp(method, "pull");
    struct sl_friction_test t = {.method = pull ? SL_FRICTION_PULL : SL_FRICTION_TILT,
                                 .force_n = force,
                                 .normal_n = normal,
                                 .angle_deg = angle,
                                 .note = note};
    if (pull) {
        if (isnan(force) || isnan(normal) || !isnan(angle))
            return cli_usage("friction add", "a pulling test takes --force N and --normal N");
        if (sl_friction_pull(force, normal, &t.mu_s, &e) < 0)
            return cli_usage("friction add", "%s", e.msg);
    } else {
        if (isnan(angle) || !isnan(force) || !isnan(normal))
            return cli_usage("friction add", "a tilting test takes --angle DEG");
        if (sl_friction_tilt(angle, &t.mu_s, &e) < 0)
            return cli_usage("friction add", "%s", e.msg);
    }
    struct sl_store *st = cli_open_store(c, "friction add", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    rc = sl_store_friction_add(st, surface, NULL, &t, 1, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("friction add", &e);
    printf("%s test on '%s': mu_s = %.6f\n", method, surface, t.mu_s);
    return CLI_OK;
}

static int summary(const struct cli *c, int argc, char **argv)
{
    const char *surface = cli_surface_configured(c); /* NULL: sl_lab_friction's fallback */
    double scale = SL_PAPER_MU_D_OVER_MU_S;
    int csv = 0;
    const struct cli_opt opts[] = {
        CLI_OPT("surface", CLI_STRING, &surface),
        CLI_OPT_IN("scale", CLI_DOUBLE, &scale, &scale_range),
        CLI_OPT("csv", CLI_FLAG, &csv),
        {0},
    };
    int next, rc = cli_parse("friction summary", summary_help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next != argc)
        return cli_usage("friction summary", "unexpected argument '%s'", argv[next]);
    struct sl_err e;
    struct sl_store *st = cli_open_store(c, "friction summary", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_surface_friction sf;
    rc = sl_lab_friction(st, surface, scale, &sf, &e);
    sl_store_close(st);
    if (rc < 0)
        return cli_fail("friction summary", &e);
    const struct sl_friction_estimate *fe = &sf.est;
    int n_all = fe->n[SL_FRICTION_PULL] + fe->n[SL_FRICTION_TILT];
    if (csv) {
        printf("method,n,mu_s,scale,mu_d\n");
        for (int m = 0; m < SL_FRICTION_METHODS; m++)
            if (fe->n[m])
                printf("%s,%d,%.6f,%g,%.6f\n", sl_friction_method_name(m), fe->n[m],
                       fe->mu_s_method[m], scale, scale * fe->mu_s_method[m]);
        printf("all,%d,%.6f,%g,%.6f\n", n_all, fe->mu_s, scale, fe->mu_d);
    } else {
        printf("surface '%s'\n%-6s %4s %10s %7s %10s\n", sf.surface, "method", "n", "mu_s", "scale",
               "mu_d");
        for (int m = 0; m < SL_FRICTION_METHODS; m++)
            if (fe->n[m])
                printf("%-6s %4d %10.6f %7g %10.6f\n", sl_friction_method_name(m), fe->n[m],
                       fe->mu_s_method[m], scale, scale * fe->mu_s_method[m]);
        printf("%-6s %4d %10.6f %7g %10.6f   (mu_s: mean of the method means; scale: %s)\n", "all",
               n_all, fe->mu_s, scale, fe->mu_d,
               scale == SL_PAPER_MU_D_OVER_MU_S ? SL_PAPER_MU_D_OVER_MU_S_SOURCE : "given");
    }
    sl_surface_friction_free(&sf);
    return CLI_OK;
}

int cmd_friction(const struct cli *c, int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        fputs(help, argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_USAGE : CLI_OK;
    }
    if (!strcmp(argv[1], "add"))
        return add(c, argc - 1, argv + 1);
    if (!strcmp(argv[1], "summary"))
        return summary(c, argc - 1, argv + 1);
    static const char *const subs[] = {"add", "summary"};
    return cli_unknown("friction", "subcommand", "", argv[1], subs, 2);
}
