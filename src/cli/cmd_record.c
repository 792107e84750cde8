/* cmd_record.c — `shakelab record`: a run from a driver into a channel file
 * and the store. */
#include <math.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "drivers/driver.h"
#include "formats/chanmap.h"
#include "lab/record.h"
#include "lab/replay.h"
#include "model/err.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab record --driver URI [--channels MAP] [--rate R] [--duration S]\n"
    "                       [--speed max|realtime|FACTOR] [--record-name NAME\n"
    "                       --hpga G --k K --rep N] [--label TEXT] [--out DIR]\n"
    "                       [--quiet]\n"
    "       shakelab record --driver list\n"
    "\n"
    "Streams a run from the driver into DIR/run-NNNNNN-ID.wav (default DIR runs/;\n"
    "ID names the store) with the run's metadata inside the file, and logs it in\n"
    "the store. --channels is required except when replaying a shakelab file,\n"
    "which is read through the map stored inside it. URIs:\n"
    "comedi:/dev/comedi0[,cal=FILE] (FILE: a soft calibration, as\n"
    "comedi_soft_calibrate writes), replay:FILE, sim:motion=FILE,dt=S,hpga=G,k=K,\n"
    "mu_s=M,mu_d=M[,noise=G][,seed=N][,adc_bits=16,adc_volts=10][,pre=1][,post=2].\n"
    "The rate is --rate, else the map's [acquisition] rate, else 100. --speed\n"
    "defaults to max for replay and sim. SIGINT/SIGTERM end the run cleanly;\n"
    "after a kill, 'shakelab recover RUN' finalises it.\n";

/* the options, as given */
struct record_args {
    const char *uri, *mapfile, *name, *label, *out, *speed;
    double rate_hz, duration_s, hpga_g, k;
    long rep;
    int quiet;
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

static int report(const struct record_args *a, const struct sl_lab_recorded *res)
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
    if (!a->quiet)
        printf("run %lld %s: %llu frames (%.2f s at %g samples/s) in %s/%s, sha256 %s\n",
               (long long)res->run_id, res->acq.stopped ? "stopped" : "complete",
               (unsigned long long)res->acq.frames, res->acq.frames / a->rate_hz, a->rate_hz,
               a->out, base ? base + 1 : res->path, res->sha256);
    return rc;
}

int cmd_record(const struct cli *c, int argc, char **argv)
{
    struct record_args a = {.out = "runs", .hpga_g = NAN, .k = NAN, .rep = -1};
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
        CLI_OPT("out", CLI_STRING, &a.out),
        CLI_OPT("quiet", CLI_FLAG, &a.quiet),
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
    struct sl_chanmap map;
    struct sl_err e;
    if (a.mapfile && sl_chanmap_load(a.mapfile, &map, &e) < 0)
        return cli_fail("record", &e);
    struct sl_lab_source src = {0};
    if (replay && *replay && replay_source(&a, replay, &map, &src) != CLI_OK)
        return CLI_FAIL;
    if (a.rate_hz == 0)
        a.rate_hz = map.rate_hz > 0 ? map.rate_hz : 100.0;
    if (sl_lab_out_dir(a.out, &e) < 0)
        return cli_fail("record", &e);
    struct sl_store *st = cli_open_store(c, "record", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    struct sl_lab_record r = {.uri = a.uri,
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
                              .stop = c->stop,
                              .live = !a.quiet && cli_is_tty(stderr),
                              .source_run_id = src.run_id,
                              .source_store = src.store,
                              .source_sha256 = src.shakelab ? src.sha256 : NULL};
    struct sl_lab_recorded res;
    if (sl_lab_record(st, &r, &res, &e) < 0) /* nothing was recorded, no file made */
        rc = cli_fail("record", &e);
    else
        rc = report(&a, &res);
    sl_lab_recorded_free(&res);
    sl_lab_source_free(&src);
    sl_store_close(st);
    return rc;
}
