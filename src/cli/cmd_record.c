/* cmd_record.c — `shakelab record`: a run from a driver into a channel file
 * and the store. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "drivers/driver.h"
#include "formats/chanmap.h"
#include "lab/record.h"
#include "model/err.h"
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
    if (!drv) {
        char have[256] = "";
        size_t at = 0;
        for (const struct sl_driver *const *d = sl_drivers(); *d && at < sizeof have; d++)
            at +=
                (size_t)snprintf(have + at, sizeof have - at, "%s%s", at ? ", " : "", (*d)->prefix);
        return cli_error("record", "unknown driver '%.*s' in '%s' (this build has: %s%s)",
                         (int)strcspn(uri, ":"), uri, uri, have,
#ifdef SL_HAVE_COMEDI
                         ""
#else
                         "; comedi was not built"
#endif
        );
    }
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
    if (sl_lab_out_dir(out, &e) < 0)
        return cli_fail("record", &e);
    struct sl_store *st = cli_open_store(c, "record");
    if (!st)
        return CLI_FAIL;
    struct sl_lab_record r = {.uri = uri,
                              .map = &map,
                              .rate_hz = rate,
                              .duration_s = duration,
                              .speed = speed,
                              .out_dir = out,
                              .label = label,
                              .record_name = name,
                              .target_hpga_g = hpga,
                              .target_k = k,
                              .rep = rep,
                              .stop = c->stop,
                              .live = !quiet && cli_is_tty(stderr)};
    struct sl_lab_recorded res;
    int rc = CLI_OK;
    if (sl_lab_record(st, &r, &res, &e) < 0) {
        /* the source could not be opened: nothing was recorded, no file made */
        cli_fail("record", &e);
        rc = CLI_FAIL;
    } else {
        if (!res.logged) {
            cli_fail("record", &res.log_err);
            rc = CLI_FAIL;
        }
        if (res.reducible && !res.reduced)
            fprintf(stderr, "shakelab: record: run %lld was recorded but not reduced: %s\n",
                    (long long)res.run_id, res.reduce_err.msg);
        if (res.acq.failed) {
            cli_error("record", "run %lld failed after %llu frames: %s (%s keeps them)",
                      (long long)res.run_id, (unsigned long long)res.acq.frames, res.acq_err.msg,
                      res.path);
            rc = CLI_FAIL;
        } else if (!quiet) {
            printf("run %lld %s: %llu frames (%.2f s at %g samples/s) in %s, sha256 %s\n",
                   (long long)res.run_id, res.acq.stopped ? "stopped" : "complete",
                   (unsigned long long)res.acq.frames, res.acq.frames / rate, rate, res.path,
                   res.sha256);
        }
    }
    sl_lab_recorded_free(&res);
    sl_store_close(st);
    return rc;
}
