/* cmd_record.c — `shakelab record`: a run from a driver into a channel file
 * and the store. */
#include <math.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "targets.h"
#include "drivers/driver.h"
#include "acq/trigger.h"
#include "formats/chanmap.h"
#include "lab/play.h"
#include "lab/record.h"
#include "lab/replay.h"
#include "model/err.h"
#include "model/units.h"
#include "reduce/reduce.h"
#include "report/tables.h"
#include "report/text.h"
#include "store/plans.h"
#include "store/runs.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab record --driver URI [--channels MAP] [--rate R] [--duration S]\n"
    "                       [--speed max|realtime|FACTOR] [--record-name NAME]\n"
    "                       [--hpga G] [--k K] [--rep N] [--surface S]\n"
    "                       [--label TEXT] [--out-dir DIR] [--high-g] [--quiet]\n"
    "                       [--no-quicklook]\n"
    "                       [--trigger manual|CH>LEVEL|rising:CH>LEVEL|\n"
    "                                  falling:CH<LEVEL|dio:SUBDEV/LINE|ext:LINE]\n"
    "                       [--pre-trigger S] [--post-trigger S]\n"
    "                       [--stop-quiet S --quiet-level LEVEL]\n"
    "                       [--plan P --next | --plan-run N]\n"
    "                       [--play DRIVE.wav (--volts-per-g V | --volts-per-m V)\n"
    "                        [--ao H[,V]]]\n"
    "       shakelab record --driver list\n"
    "\n"
    "Streams a run from the driver into DIR/run-NNNNNN-ID.wav (default DIR: the\n"
    "configured out_dir, else runs/; see 'shakelab config';\n"
    "ID names the store) with the run's metadata inside the file, logs it in the\n"
    "store, and ends with a summary: achieved HPGA and k, peak and residual, mu_d\n"
    "identified, each flag, and whether the run counts in compare. Beside the\n"
    "file it writes the run's quick look, run-NNNNNN-ID.html (--no-quicklook:\n"
    "none; 'shakelab runs show RUN --html FILE' writes one later). --channels is\n"
    "required except when replaying a shakelab file, which is read through the\n"
    "map stored inside it. URIs: comedi:/dev/comedi0[,cal=FILE] (FILE: a soft\n"
    "calibration, as comedi_soft_calibrate writes), replay:FILE,\n"
    "sim:motion=FILE[,dt=S][,hpga=G][,k=K],mu_d=M[,mu_s=M][,noise=G][,seed=N]\n"
    "[,adc_bits=16,adc_volts=10][,pre=1][,post=2] (dt= for a file of one value\n"
    "per line). --hpga and --k are the run's targets (k as 1/3 or 0.333: a value\n"
    "within 2 % of a grid value is taken as it); for sim they fill in what the\n"
    "address leaves out, and must agree with what it gives. An HPGA above 2.5 g\n"
    "needs --high-g. The run belongs to --surface (default: the configured one,\n"
    "else 'default'). The rate is\n"
    "--rate, else the map's [acquisition] rate, else 100. --speed defaults to max\n"
    "for replay and sim. SIGINT/SIGTERM end the run cleanly: before --duration (or\n"
    "the source's end) the run is kept as stopped and counts nowhere; after a\n"
    "kill, 'shakelab recover RUN' finalises it.\n"
    "--trigger (default manual: at once) arms the recorder: nothing is written\n"
    "and no run exists until the channel (a name or a role) passes LEVEL (in its\n"
    "unit or another of its dimension: 0.02g), the mean of the frames held\n"
    "before it taken off (judged once 1 s is held): |x| > LEVEL, or a crossing.\n"
    "The run then begins --pre-trigger seconds before (default 2, at least the\n"
    "reduction's 1 s pre-event window) and lasts --post-trigger seconds from the\n"
    "trigger, or until the channel has stayed within --quiet-level for\n"
    "--stop-quiet seconds, or --duration (default 600 s). dio:SUBDEV/LINE polls\n"
    "a digital line of a comedi board at every scan\n"
    "(the trigger: the first scan read with it high); ext:LINE starts the board's\n"
    "scans on its external trigger line (TRIG_EXT), where the board can. A stop\n"
    "before the trigger leaves nothing. Each run stores the UTC of its first\n"
    "frame, and a triggered one its trigger (runs show).\n"
    "--plan P --next records the plan's next planned run without an accepted run,\n"
    "--plan-run N a given one: the record name, --hpga, --k and --rep come from\n"
    "the plan, and the run is kept as an attempt at it (see 'shakelab plan').\n"
    "--play DRIVE.wav plays a drive file on the same board's analogue output as\n"
    "'shakelab drive play' does, its command armed before and started by its\n"
    "internal trigger the moment the acquisition starts; without --duration the\n"
    "run lasts the drive and 1 s more. An underrun or a drive cut short by the\n"
    "run's end is said (exit 1); the run is kept.\n";

/* the options, as given */
struct record_args {
    const char *uri, *mapfile, *name, *label, *out, *speed, *surface;
    const char *trigger, *quiet_level, *plan, *play, *ao;
    double volts_per_g, volts_per_m;
    char *owned_name; /* the planned run's record name (malloc'd) */
    long plan_run;
    int next;
    double rate_hz, duration_s, hpga_g, k;
    double pre_s, post_s, quiet_s;
    long rep;
    int quiet, high_g, no_quicklook;
};

/* "max" | "realtime" | a factor; the default: real time for hardware */
static int speed_of(const char *s, const struct sl_driver *drv, double *speed)
{
    if (!s) {
        *speed = strcmp(drv->prefix, "comedi") ? 0 : 1;
        return 0;
    }
    struct sl_err e;
    if (!strcmp(s, "max"))
        *speed = 0;
    else if (!strcmp(s, "realtime"))
        *speed = 1;
    else if (cli_double(s, "--speed", speed, &e) < 0 || !(*speed > 0))
        return -1;
    return 0;
}

/* the driver for the URI, or the message naming those this build has */
static const struct sl_driver *driver_for(const char *uri)
{
    const char *dopts;
    const struct sl_driver *drv = sl_driver_find(uri, &dopts);
    if (drv)
        return drv;
    char have[256] = "";
    size_t at = 0;
    for (const struct sl_driver *const *d = sl_drivers(); *d && at < sizeof have; d++)
        at += (size_t)snprintf(have + at, sizeof have - at, "%s%s", at ? ", " : "", (*d)->prefix);
    cli_error("record", "unknown driver '%.*s' in '%s' (this build has: %s%s)",
              (int)strcspn(uri, ":"), uri, uri, have,
#ifdef SL_HAVE_COMEDI
              ""
#else
              "; comedi was not built"
#endif
    );
    return NULL;
}

/* A file to replay: a file shakelab wrote replays through the map inside
 * it (a map given must agree) and keeps its run's metadata unless given
 * its own. */
static int replay_source(struct record_args *a, const char *path, struct sl_chanmap *map,
                         struct sl_lab_source *src)
{
    struct sl_err e;
    if (access(path, R_OK) != 0)
        return cli_error("record", "replay: %s: cannot open: %s", path, strerror(errno));
    if (sl_lab_replay_source(path, a->mapfile ? map : NULL, src, &e) < 0)
        return cli_fail("record", &e);
    *map = src->map;
    if (!src->shakelab)
        return 0;
    if (!a->name)
        a->name = src->record_name;
    if (isnan(a->hpga_g))
        a->hpga_g = src->target_hpga_g;
    if (isnan(a->k))
        a->k = src->target_k;
    if (a->rep < 0)
        a->rep = src->rep;
    return 0;
}

/* The run at a glance, from the store: what was achieved against the
 * targets, the sliding, mu_d, each flag in a sentence, and whether it
 * counts. */
static void summary(struct sl_store *st, int64_t run_id)
{
    struct sl_run_row r;
    struct sl_err e;
    if (sl_store_run_row(st, run_id, &r, &e) != 1)
        return;
    char kb[32], tb[32], buf[256];
    if (!isnan(r.hpga_ms2)) {
        printf("  achieved   hpga_g %.4f", r.hpga_ms2 / SL_G);
        if (!isnan(r.target_hpga_g))
            printf(" (target %g, %+.1f %%)", r.target_hpga_g, 100 * r.hpga_deviation);
        if (!isnan(r.k)) {
            printf("   k %.3f", r.k);
            if (!isnan(r.target_k))
                printf(" (target %s)", sl_report_k_label(r.target_k, tb, sizeof tb));
        }
        putchar('\n');
    }
    if (!isnan(r.peak_disp_m))
        printf("  sliding    peak_disp_in %.4f   residual_disp_in %.4f\n",
               r.peak_disp_m / SL_M_PER_IN, r.residual_disp_m / SL_M_PER_IN);
    if (!isnan(r.mu_d))
        printf("  friction   mu_d_identified %.4f (scatter %.4f)\n", r.mu_d, r.mu_d_scatter);
    char *copy = *r.flags ? strdup(r.flags) : NULL, *save = NULL;
    for (char *f = copy ? strtok_r(copy, ",", &save) : NULL; f; f = strtok_r(NULL, ",", &save))
        printf("  flag       %s: %s\n", sl_text_shown(f, kb, sizeof kb),
               sl_flag_meaning(f, buf, sizeof buf));
    free(copy);
    const char *why = *r.hard_reason ? r.hard_reason : r.flag_reason;
    if (*why)
        printf("  counts     no: %s%s\n", why,
               !strcmp(why, "no target") ? " (give --hpga and --k, or runs set)" : "");
    else
        printf("  counts     yes, in the cell HPGA %g g, k %s\n", r.target_hpga_g,
               sl_report_k_label(r.target_k, kb, sizeof kb));
    sl_run_row_free(&r);
}

static int report(struct sl_store *st, const struct record_args *a,
                  const struct sl_lab_recorded *res)
{
    int rc = CLI_OK;
    if (!res->logged)
        rc = cli_fail("record", &res->log_err);
    if (res->reducible && !res->reduced)
        fprintf(stderr, "shakelab: record: run %lld was recorded but not reduced: %s\n",
                (long long)res->run_id, res->reduce_err.msg);
    if (res->acq.failed)
        return cli_error("record", "run %lld failed after %llu frames: %s (%s keeps them)",
                         (long long)res->run_id, (unsigned long long)res->acq.frames,
                         res->acq_err.msg, res->path);
    /* the file as the user named its folder */
    const char *base = strrchr(res->path, '/');
    int short_ = res->stopped_short;
    if (!a->quiet) {
        printf("run %lld %s: %llu frames (%.2f s at %g samples/s)", (long long)res->run_id,
               short_ ? "stopped" : "complete", (unsigned long long)res->acq.frames,
               res->acq.frames / a->rate_hz, a->rate_hz);
        if (short_)
            printf(" of %llu planned", (unsigned long long)res->acq.planned);
        printf("\n  file       %s/%s\n  sha256     %s\n", a->out, base ? base + 1 : res->path,
               res->sha256);
        if (res->logged)
            summary(st, res->run_id);
        if (res->quicklook_written) {
            const char *qb = strrchr(res->quicklook_path, '/');
            printf("  quick look %s/%s (%.0f ms)\n", a->out, qb ? qb + 1 : res->quicklook_path,
                   res->quicklook_ms);
        }
    }
    if (res->quicklook_path && !res->quicklook_written)
        fprintf(stderr, "shakelab: record: run %lld: no quick look: %s\n", (long long)res->run_id,
                res->quicklook_err.msg);
    if (a->play && res->play_started) {
        const struct sl_play_report *p = &res->play;
        if (!a->quiet)
            printf("  drive      %s: %zu frames at %g S/s in %.3f s from the acquisition's "
                   "start\n",
                   a->play, p->consumed, p->rate_hz, p->elapsed_s);
        if (!res->played)
            return cli_error("record", "run %lld: the drive failed: %s", (long long)res->run_id,
                             res->play_err.msg);
        if (p->underrun)
            return cli_error("record",
                             "run %lld: the drive underran: the board ran out of samples after "
                             "%zu frames",
                             (long long)res->run_id, p->consumed);
        if (p->stopped)
            return cli_error("record", "run %lld: the drive was cut short after %zu frames",
                             (long long)res->run_id, p->consumed);
    }
    return rc;
}

/* a key's value in a sim address, parsed as the command line parses
 * numbers (k=1/3): 1 given, 0 not, -1 not a number */
static int sim_key(const char *uri, const char *key, double *v)
{
    const char *p = strchr(uri, ':');
    size_t kl = strlen(key);
    for (p = p ? p + 1 : uri; *p;) {
        size_t len = strcspn(p, ",");
        if (len > kl && !strncmp(p, key, kl) && p[kl] == '=') {
            char buf[64];
            size_t vl = len - kl - 1;
            struct sl_err e;
            if (vl >= sizeof buf)
                return -1;
            memcpy(buf, p + kl + 1, vl);
            buf[vl] = 0;
            return cli_fraction(buf, key, v, &e) < 0 ? -1 : 1;
        }
        p += len + (p[len] == ',');
    }
    return 0;
}

/* The sim address and --hpga/--k: each fills in what the other leaves
 * out; a disagreement is a usage error. *uri (malloc'd) the address to
 * drive with (a drive= address as given). */
static int sim_targets(struct record_args *a, char **uri)
{
    const struct {
        const char *key, *opt;
        double *v;
    } t[] = {{"hpga", "--hpga", &a->hpga_g}, {"k", "--k", &a->k}};
    size_t len = strlen(a->uri) + 2 * 40 + 1;
    if (!(*uri = malloc(len)))
        return cli_error("record", "out of memory");
    snprintf(*uri, len, "%s", a->uri);
    const char *o = strchr(a->uri, ':');
    for (o = o ? o + 1 : a->uri; *o; o += strcspn(o, ",") + (o[strcspn(o, ",")] == ','))
        if (!strncmp(o, "drive=", 6))
            return CLI_OK; /* a drive file plays as it is: the targets are the run's own */
    for (size_t i = 0; i < 2; i++) {
        double av = NAN;
        int given = sim_key(a->uri, t[i].key, &av);
        if (given < 0)
            return cli_usage("record", "the sim address's %s= is not a number", t[i].key);
        /* the same to 1e-6: 0.333333333 in the address is --k 1/3 */
        if (given && !isnan(*t[i].v) && fabs(av - *t[i].v) > 1e-6 * fmax(1e-3, fabs(av)))
            return cli_usage("record",
                             "the sim address gives %s=%.12g but %s is %.12g: give one of "
                             "them, or the same",
                             t[i].key, av, t[i].opt, *t[i].v);
        if (given)
            *t[i].v = av;
        else if (!isnan(*t[i].v))
            snprintf(*uri + strlen(*uri), len - strlen(*uri), ",%s=%.17g", t[i].key, *t[i].v);
    }
    return CLI_OK;
}

/* The start and end conditions: --trigger and the lengths that go with it,
 * checked against the map; a usage error names the option. */
static int trigger_of(struct record_args *a, const struct sl_chanmap *map, struct sl_trigger *t)
{
    struct sl_reduce_opts ro;
    sl_reduce_defaults(&ro);
    const char *spec = a->trigger ? a->trigger : "manual";
    int manual = !strcmp(spec, "manual");
    if (manual && (!isnan(a->pre_s) || a->post_s || a->quiet_s || a->quiet_level))
        return cli_usage("record", "--pre-trigger, --post-trigger, --stop-quiet and "
                                   "--quiet-level go with --trigger CH>LEVEL");
    /* a level is judged once the reduction's pre-event window is held */
    *t = (struct sl_trigger){.pre_s = isnan(a->pre_s) ? 2.0 : a->pre_s,
                             .post_s = a->post_s,
                             .quiet_s = a->quiet_s,
                             .settle_s = ro.pre_event_s};
    struct sl_err e;
    if (sl_trigger_parse(spec, map, t, &e) < 0)
        return cli_usage("record", "--trigger: %s", e.msg);
    if (manual)
        return CLI_OK;
    if (t->kind == SL_TRIGGER_EXT) { /* the board's scans begin on the line */
        if (!isnan(a->pre_s) && a->pre_s != 0)
            return cli_usage("record",
                             "--trigger %s: the board begins its scans on the line, "
                             "so no frame comes before it: no --pre-trigger",
                             t->text);
        t->pre_s = 0;
    } else if (!(t->pre_s >= ro.pre_event_s) || !isfinite(t->pre_s))
        return cli_usage("record",
                         "--pre-trigger %g: the reduction takes its %g s pre-event window "
                         "from the frames before the trigger: give at least %g s",
                         t->pre_s, ro.pre_event_s, ro.pre_event_s);
    if (!(t->post_s >= 0) || !(t->quiet_s >= 0))
        return cli_usage("record", "--post-trigger and --stop-quiet must be >= 0");
    if (!t->quiet_s != !a->quiet_level)
        return cli_usage("record", "--stop-quiet S and --quiet-level LEVEL go together");
    if (a->quiet_level && t->kind != SL_TRIGGER_LEVEL)
        return cli_usage("record", "--stop-quiet needs a level trigger: its channel is judged");
    if (a->quiet_level &&
        (sl_trigger_level(a->quiet_level, &map->ch[t->chan], &t->quiet_level, &e) < 0 ||
         !(t->quiet_level > 0)))
        return cli_usage("record", "--quiet-level: %s",
                         t->quiet_level > 0 ? e.msg : "a level above 0");
    return CLI_OK;
}

/* --plan P --next, or --plan-run N: the planned run, its record name,
 * targets and rep into a (none of them given besides); the store opened */
static int planned(const struct cli *c, struct record_args *a, struct sl_store **st,
                   int64_t *plan_run_id)
{
    if (a->plan_run && (a->next || a->plan))
        return cli_usage("record",
                         "--plan-run N names the planned run itself: no --plan or --next");
    if (!a->plan_run && !(a->plan && a->next))
        return cli_usage("record", "--plan P goes with --next (or give --plan-run N)");
    if (a->name || !isnan(a->hpga_g) || !isnan(a->k) || a->rep >= 0)
        return cli_usage("record", "a planned run takes its record name, --hpga, --k and --rep "
                                   "from the plan: give none of them");
    if (!(*st = cli_open_store(c, "record", SL_STORE_WRITE)))
        return CLI_FAIL;
    struct sl_err e;
    struct sl_plan_run_state one = {0}, *all = NULL, *pick = NULL;
    size_t n = 0;
    char *plan = NULL;
    int found = a->plan_run ? sl_store_plan_run_state(*st, a->plan_run, &one, &plan, &e)
                            : sl_store_plan_status(*st, a->plan, &all, &n, &e);
    int rc = CLI_OK;
    if (found < 0)
        rc = cli_fail("record", &e);
    else if (found == 0 && a->plan_run)
        rc = cli_usage("record", "--plan-run %ld: no such planned run ('shakelab plan status P')",
                       a->plan_run);
    else if (found == 0)
        rc = cli_usage("record", "--plan: no plan '%s' ('shakelab plan list')", a->plan);
    else if (a->plan_run)
        pick = &one;
    for (size_t i = 0; rc == CLI_OK && !pick && i < n; i++)
        if (!all[i].accepted_run_id)
            pick = &all[i];
    if (rc == CLI_OK && !pick)
        rc = cli_error("record", "plan %s is complete: every planned run has an accepted run",
                       a->plan);
    if (rc == CLI_OK && !(a->owned_name = strdup(pick->record)))
        rc = cli_error("record", "out of memory");
    if (rc == CLI_OK) {
        a->name = a->owned_name;
        a->hpga_g = pick->hpga_g;
        a->k = pick->k;
        a->rep = pick->rep;
        *plan_run_id = pick->plan_run_id;
        if (!a->quiet)
            printf("planned run %lld of plan %s: %s, %g g, k %g, rep %ld (attempt %ld)\n",
                   (long long)pick->plan_run_id, plan ? plan : a->plan, pick->record, pick->hpga_g,
                   pick->k, pick->rep, pick->attempts + 1);
    }
    if (a->plan_run && found == 1) {
        free(one.record);
        free(one.last_status);
        free(one.last_flags);
        free(one.last_why);
    }
    sl_plan_states_free(all, n);
    free(plan);
    return rc;
}

int cmd_record(const struct cli *c, int argc, char **argv)
{
    /* the run folder and the surface: as configured, else runs/ and 'default' */
    struct record_args a = {.out = c->out_dir,
                            .surface = c->surface,
                            .hpga_g = NAN,
                            .k = NAN,
                            .rep = -1,
                            .pre_s = NAN,
                            .volts_per_g = NAN,
                            .volts_per_m = NAN};
    const struct cli_opt opts[] = {
        CLI_OPT("driver", CLI_STRING, &a.uri),
        CLI_OPT("channels", CLI_STRING, &a.mapfile),
        CLI_OPT("rate", CLI_DOUBLE, &a.rate_hz),
        CLI_OPT("duration", CLI_DOUBLE, &a.duration_s),
        CLI_OPT("speed", CLI_STRING, &a.speed),
        CLI_OPT("record-name", CLI_STRING, &a.name),
        CLI_OPT_IN("hpga", CLI_DOUBLE, &a.hpga_g, &cli_hpga),
        CLI_OPT_IN("k", CLI_FRACTION, &a.k, &cli_k),
        CLI_OPT_INT("rep", &a.rep, 0, 1000000),
        CLI_OPT("label", CLI_STRING, &a.label),
        CLI_OPT("out-dir", CLI_STRING, &a.out),
        CLI_OPT("out", CLI_STRING, &a.out), /* --out-dir's old name */
        CLI_OPT("surface", CLI_STRING, &a.surface),
        CLI_OPT("high-g", CLI_FLAG, &a.high_g),
        CLI_OPT("quiet", CLI_FLAG, &a.quiet),
        CLI_OPT("no-quicklook", CLI_FLAG, &a.no_quicklook),
        CLI_OPT("trigger", CLI_STRING, &a.trigger),
        CLI_OPT("pre-trigger", CLI_DOUBLE, &a.pre_s),
        CLI_OPT("post-trigger", CLI_DOUBLE, &a.post_s),
        CLI_OPT("stop-quiet", CLI_DOUBLE, &a.quiet_s),
        CLI_OPT("quiet-level", CLI_STRING, &a.quiet_level),
        CLI_OPT("plan", CLI_STRING, &a.plan),
        CLI_OPT("next", CLI_FLAG, &a.next),
        CLI_OPT_INT("plan-run", &a.plan_run, 1, 1L << 53),
        CLI_OPT("play", CLI_STRING, &a.play),
        CLI_OPT("volts-per-g", CLI_DOUBLE, &a.volts_per_g),
        CLI_OPT("volts-per-m", CLI_DOUBLE, &a.volts_per_m),
        CLI_OPT("ao", CLI_STRING, &a.ao),
        {0},
    };
    int next, rc = cli_parse("record", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    if (next != argc)
        return cli_usage("record", "unexpected argument '%s'", argv[next]);
    if (!a.uri)
        return cli_usage("record", "--driver URI is required");
    if (!strcmp(a.uri, "list")) {
        for (const struct sl_driver *const *d = sl_drivers(); *d; d++)
            printf("%-8s %s\n", (*d)->prefix, (*d)->description);
        return CLI_OK;
    }
    const struct sl_driver *drv = driver_for(a.uri);
    if (!drv)
        return CLI_FAIL;
    const char *replay = NULL; /* a file to replay */
    if (!strcmp(drv->prefix, "replay"))
        sl_driver_find(a.uri, &replay);
    if (!a.mapfile && !replay)
        return cli_usage("record", "--channels MAP is required");
    double speed;
    if (speed_of(a.speed, drv, &speed) < 0)
        return cli_usage("record", "--speed: max, realtime or a factor > 0 (got '%s')", a.speed);
    if (a.rate_hz != 0 && !(a.rate_hz > 0))
        return cli_usage("record", "--rate must be > 0 (got %g)", a.rate_hz);
    if (a.duration_s < 0)
        return cli_usage("record", "--duration must be >= 0 (got %g)", a.duration_s);
    /* a planned run: its record, targets and rep from the plan */
    struct sl_store *st = NULL;
    int64_t plan_run_id = 0;
    char *uri = NULL;
    if ((a.plan || a.plan_run || a.next) && (rc = planned(c, &a, &st, &plan_run_id)) != CLI_OK)
        goto early;
    if (!strcmp(drv->prefix, "sim") && (rc = sim_targets(&a, &uri)) != CLI_OK)
        goto early;
    if ((rc = cli_target_plausible("record", "--hpga", a.hpga_g, a.high_g)) != CLI_OK)
        goto early;
    struct sl_chanmap map;
    struct sl_err e;
    struct sl_lab_source src = {0};
    rc = CLI_FAIL;
    if (a.mapfile && sl_chanmap_load(a.mapfile, &map, &e) < 0) {
        cli_fail("record", &e);
        goto out;
    }
    if (replay && *replay && replay_source(&a, replay, &map, &src) != CLI_OK)
        goto out;
    if (a.rate_hz == 0)
        a.rate_hz = map.rate_hz > 0 ? map.rate_hz : 100.0;
    struct sl_trigger trig;
    if ((rc = trigger_of(&a, &map, &trig)) != CLI_OK)
        goto out;
    rc = CLI_FAIL;
    if (sl_lab_out_dir(a.out, &e) < 0) {
        cli_fail("record", &e);
        goto out;
    }
    if ((!st && !(st = cli_open_store(c, "record", SL_STORE_WRITE))) ||
        cli_targets_match("record", st, &a.hpga_g, &a.k) != CLI_OK)
        goto out;
    struct sl_lab_record r = {.uri = uri ? uri : a.uri,
                              .map = &map,
                              .rate_hz = a.rate_hz,
                              .duration_s = a.duration_s,
                              .speed = speed,
                              .out_dir = a.out,
                              .label = a.label,
                              .record_name = a.name,
                              .target_hpga_g = a.hpga_g,
                              .target_k = a.k,
                              .rep = a.rep,
                              .surface = a.surface,
                              .stop = c->stop,
                              .live = !a.quiet && cli_is_tty(stderr),
                              .source_run_id = src.run_id,
                              .source_store = src.store,
                              .source_sha256 = src.shakelab ? src.sha256 : NULL,
                              .trigger = &trig,
                              .plan_run_id = plan_run_id,
                              .quicklook = !a.no_quicklook};
    struct sl_lab_play_opts play;
    if (a.play) {
        if ((rc = cli_play_opts("record", r.uri, a.play, a.volts_per_g, a.volts_per_m, a.ao,
                                &play)) != CLI_GO_ON)
            goto out;
        rc = CLI_FAIL;
        r.play = &play;
    } else if (a.ao || !isnan(a.volts_per_g) || !isnan(a.volts_per_m)) {
        rc = cli_usage("record", "--ao, --volts-per-g and --volts-per-m go with --play");
        goto out;
    }
    struct sl_lab_recorded res;
    if (sl_lab_record(st, &r, &res, &e) < 0) /* nothing was recorded, no file made */
        rc = cli_fail("record", &e);
    else
        rc = report(st, &a, &res);
    sl_lab_recorded_free(&res);
out:
    sl_lab_source_free(&src);
early:
    free(uri);
    free(a.owned_name);
    if (st)
        sl_store_close(st);
    return rc;
}
