/* cmd_record.c — `shakelab record`: a run from a driver into a channel file
 * and the store. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "acq/acq.h"
#include "cli.h"
#include "driver.h"
#include "formats/chanfile.h"
#include "formats/chanmap.h"
#include "formats/hash.h"
#include "model/err.h"
#include "reduce/reduce.h"
#include "store/runs.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab record --driver URI --channels MAP [--rate R] [--duration S]\n"
    "                       [--speed max|realtime|FACTOR] [--record-name NAME --hpga G\n"
    "                       --k K --rep N] [--label TEXT] [--out DIR] [--quiet]\n"
    "       shakelab record --driver list\n"
    "\n"
    "Streams a run from the driver into DIR/run-NNNNNN.wav (default DIR runs/)\n"
    "with the run's metadata inside the file, and logs it in the store. URIs:\n"
    "comedi:/dev/comedi0[,cal=FILE] (FILE: a soft calibration, as\n"
    "comedi_soft_calibrate writes), replay:FILE, sim:motion=FILE,dt=S,hpga=G,k=K,\n"
    "mu_s=M,mu_d=M[,noise=G][,seed=N][,adc_bits=16,adc_volts=10][,pre=1][,post=2].\n"
    "The rate is --rate, else the map's [acquisition] rate, else 100. --speed\n"
    "defaults to max for replay and sim. SIGINT/SIGTERM end the run cleanly;\n"
    "after a kill, 'shakelab recover RUN' finalises it.\n";

static int mkdirs(const char *dir)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = 0;
            if (mkdir(buf, 0777) < 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    if (mkdir(buf, 0777) < 0 && errno != EEXIST)
        return -1;
    return 0;
}

/* the acquisition's sink: each block through the reducer, converted as
 * the file will be read (the driver's conversion, then the map's) */
struct stream_reduce {
    const struct sl_chanmap *map;
    const struct sl_reduce_opts *o;
    struct sl_reducer *r;
    struct sl_si_conv conv[SL_MAX_CHANNELS];
    size_t col[SL_MAX_CHANNELS];
    int failed;
    struct sl_err *err;
};

static void stream_reduce_block(void *user, const struct sl_stream_info *si, const void *frames,
                                size_t n)
{
    struct stream_reduce *s = user;
    if (s->failed)
        return;
    if (!s->r) {
        struct sl_reduce_channel ch[SL_MAX_CHANNELS];
        reduce_channels(s->map, ch);
        for (size_t c = 0; c < s->map->n; c++) {
            sl_si_conv_init(&s->conv[c], &s->map->ch[c], si->phys[c], si->phys_origin[c]);
            s->col[c] = c;
        }
        if (!(s->r = sl_reducer_new(si->rate_hz, ch, s->map->n, s->o, s->err))) {
            s->failed = 1;
            return;
        }
    }
    if (sl_reducer_feed_raw(s->r, s->conv, s->col, frames, si->kind == SL_RAW_INT32, si->nchan, n,
                            s->err) < 0)
        s->failed = 1;
}

int acquire_reduced(const struct sl_acq_opts *ao, const struct sl_reduce_opts *ro,
                    const struct sl_reduce_targets *t, struct sl_acq_result *res,
                    struct sl_reduction *red, int *reduced, struct sl_err *e, struct sl_err *rerr)
{
    struct stream_reduce sr = {ao->map, ro, NULL, {{0}}, {0}, 0, rerr};
    struct sl_acq_opts o = *ao;
    o.sink = stream_reduce_block;
    o.sink_user = &sr;
    *reduced = 0;
    sl_err_set(rerr, "nothing was recorded");
    int rc = sl_acq_run(&o, res, e);
    if (rc == 0 && sr.r && !sr.failed && sl_reducer_finish(sr.r, t, red, rerr) == 0)
        *reduced = 1;
    sl_reducer_free(sr.r);
    return rc;
}

int cmd_record(const struct cli *c, int argc, char **argv)
{
    enum {
        O_DRIVER = 256,
        O_CHANNELS,
        O_RATE,
        O_DURATION,
        O_SPEED,
        O_NAME,
        O_HPGA,
        O_K,
        O_REP,
        O_LABEL,
        O_OUT,
        O_QUIET
    };
    static const struct option opts[] = {
        {"driver", 1, 0, O_DRIVER}, {"channels", 1, 0, O_CHANNELS},
        {"rate", 1, 0, O_RATE},     {"duration", 1, 0, O_DURATION},
        {"speed", 1, 0, O_SPEED},   {"record-name", 1, 0, O_NAME},
        {"hpga", 1, 0, O_HPGA},     {"k", 1, 0, O_K},
        {"rep", 1, 0, O_REP},       {"label", 1, 0, O_LABEL},
        {"out", 1, 0, O_OUT},       {"quiet", 0, 0, O_QUIET},
        {"help", 0, 0, 'h'},        {0, 0, 0, 0},
    };
    const char *uri = NULL, *mapfile = NULL, *name = NULL, *label = NULL, *out = "runs";
    const char *speed_s = NULL;
    double rate = 0, duration = 0, hpga = NAN, k = NAN, speed = 0;
    long rep = -1;
    int quiet = 0, o;
    struct sl_err e;
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case O_DRIVER:
            uri = optarg;
            break;
        case O_CHANNELS:
            mapfile = optarg;
            break;
        case O_RATE:
            bad = cli_double(optarg, "--rate", &rate, &e);
            break;
        case O_DURATION:
            bad = cli_double(optarg, "--duration", &duration, &e);
            break;
        case O_SPEED:
            speed_s = optarg;
            break;
        case O_NAME:
            name = optarg;
            break;
        case O_HPGA:
            bad = cli_double(optarg, "--hpga", &hpga, &e);
            break;
        case O_K:
            bad = cli_fraction(optarg, "--k", &k, &e);
            break;
        case O_REP:
            bad = cli_int(optarg, "--rep", 0, 1000000, &rep, &e);
            break;
        case O_LABEL:
            label = optarg;
            break;
        case O_OUT:
            out = optarg;
            break;
        case O_QUIET:
            quiet = 1;
            break;
        case 'h':
            fputs(help, stdout);
            return CLI_OK;
        default:
            return cli_usage("record", "bad option");
        }
        if (bad)
            return cli_usage("record", "%s", e.msg);
    }
    if (optind != argc)
        return cli_usage("record", "unexpected argument '%s'", argv[optind]);
    if (!uri)
        return cli_usage("record", "--driver URI is required");
    if (!strcmp(uri, "list")) {
        for (const struct sl_driver *const *d = sl_drivers(); *d; d++)
            printf("%-8s %s\n", (*d)->prefix, (*d)->description);
        return CLI_OK;
    }
    const char *dopts;
    const struct sl_driver *drv = sl_driver_find(uri, &dopts);
    if (!drv)
        return cli_error("record", "unknown driver '%.*s' in '%s' (this build has: %s)",
                         (int)strcspn(uri, ":"), uri, uri,
#ifdef SL_HAVE_COMEDI
                         "comedi, replay, sim"
#else
                         "replay, sim; comedi was not built"
#endif
        );
    if (!mapfile)
        return cli_usage("record", "--channels MAP is required");
    if (speed_s) {
        if (!strcmp(speed_s, "max"))
            speed = 0;
        else if (!strcmp(speed_s, "realtime"))
            speed = 1;
        else if (cli_double(speed_s, "--speed", &speed, &e) < 0 || !(speed > 0))
            return cli_usage("record", "--speed: max, realtime or a factor > 0 (got '%s')",
                             speed_s);
    } else {
        speed = strcmp(drv->prefix, "comedi") ? 0 : 1;
    }
    if (rate != 0 && !(rate > 0))
        return cli_usage("record", "--rate must be > 0 (got %g)", rate);
    if (duration < 0)
        return cli_usage("record", "--duration must be >= 0 (got %g)", duration);
    if (!isnan(hpga) && !(hpga > 0))
        return cli_usage("record", "--hpga must be > 0 (got %g)", hpga);
    if (!isnan(k) && !(k >= 0 && k < 1))
        return cli_usage("record", "--k must be in [0, 1) (got %g)", k);
    struct sl_chanmap map;
    if (sl_chanmap_load(mapfile, &map, &e) < 0)
        return cli_fail("record", &e);
    if (rate == 0)
        rate = map.rate_hz > 0 ? map.rate_hz : 100.0;
    if (mkdirs(out) < 0 || access(out, W_OK) != 0)
        return cli_error("record", "%s: cannot write there: %s", out, strerror(errno));
    char map_text[16384];
    sl_chanmap_format(&map, map_text, sizeof map_text);

    struct sl_store *st = cli_open_store(c, "record");
    if (!st)
        return CLI_FAIL;
    struct sl_run_new rn = {label, name, hpga, k, rep, uri, rate, map_text, out};
    int64_t run_id;
    char *path = NULL;
    if (sl_store_run_begin(st, &rn, &map, &run_id, &path, &e) < 0) {
        sl_store_close(st);
        return cli_fail("record", &e);
    }
    char run_ini[4096];
    snprintf(run_ini, sizeof run_ini,
             "[run]\nrun_id = %lld\nshakelab = %s\ndriver = %s\nrate = %.17g\n"
             "label = %s\nrecord_name = %s\ntarget_hpga_g = %.17g\ntarget_k = %.17g\nrep = %ld\n",
             (long long)run_id, SL_VERSION, uri, rate, label ? label : "", name ? name : "", hpga,
             k, rep);
    struct sl_acq_opts ao = {
        uri,  &map, rate, duration, speed, path, run_ini, c->stop, !quiet && cli_is_tty(stderr),
        NULL, NULL};
    struct sl_acq_result res;
    int rc = CLI_OK;
    struct sl_reduce_opts ro;
    sl_reduce_defaults(&ro);
    struct sl_reduce_targets t = {hpga, k, NAN, NAN};
    struct sl_reduction red;
    struct sl_err re;
    int reduced;
    if (acquire_reduced(&ao, &ro, &t, &res, &red, &reduced, &e, &re) < 0) {
        /* the source could not be opened: nothing was recorded, no file made */
        sl_store_run_unstarted(st, run_id, e.msg, NULL);
        cli_fail("record", &e);
        rc = CLI_FAIL;
    } else {
        char hex[65] = "";
        struct sl_err he;
        int hashed = sl_sha256_file(path, hex, &he) == 0;
        const char *status = res.failed ? "failed" : "complete";
        struct sl_err se;
        if (sl_store_run_end(st, run_id, status, res.frames, hashed ? hex : NULL,
                             res.failed ? e.msg : (res.stopped ? "stopped by a signal" : NULL),
                             &se) < 0) {
            cli_fail("record", &se);
            rc = CLI_FAIL;
        }
        /* the reduction, made as the run streamed by */
        if (res.frames >= 3 && (!reduced || reduction_save(st, run_id, &ro, &red, &re) < 0))
            fprintf(stderr, "shakelab: record: run %lld was recorded but not reduced: %s\n",
                    (long long)run_id, re.msg);
        if (res.failed) {
            cli_error("record", "run %lld failed after %llu frames: %s (%s keeps them)",
                      (long long)run_id, (unsigned long long)res.frames, e.msg, path);
            rc = CLI_FAIL;
        } else if (!quiet) {
            printf("run %lld %s: %llu frames (%.2f s at %g samples/s) in %s, sha256 %s\n",
                   (long long)run_id, res.stopped ? "stopped" : "complete",
                   (unsigned long long)res.frames, res.frames / rate, rate, path, hex);
        }
    }
    free(path);
    sl_store_close(st);
    return rc;
}
