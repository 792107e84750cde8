/* cmd_drive.c — `shakelab drive`: the drive files of a plan's runs
 * (lab/drivefiles.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "formats/table.h"
#include "lab/drivefiles.h"
#include "lab/play.h"
#include "model/err.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab drive --plan P [--run N] [--table FILE] [--mass-kg M]\n"
    "                      [--taper S] --out DIR\n"
    "\n"
    "The table's command signals for a plan's runs (every one, or planned run N):\n"
    "each run's record resampled to the controller's rate (the table file's\n"
    "rate_hz, by libsoxr; without --table the record's own), baseline-corrected\n"
    "so the table's velocity and displacement start and end at zero (SIMQKE's\n"
    "least-squares quadratic, a cosine taper of --taper s at either end, default\n"
    "1, and two half-sine terms that zero the end velocity and displacement),\n"
    "scaled so its horizontal peak is the planned HPGA, the vertical k times it.\n"
    "Written as DIR/PLAN-runNNNN.csv (time_s,acc_h_g,acc_v_g,vel_h_m_s,disp_h_m,\n"
    "vel_v_m_s,disp_v_m, after '#' lines stating the method and its effect) and\n"
    "as .wav (the same six channels, 64-bit float, with the run's metadata), and\n"
    "noted in the store for 'plan next'. With --table FILE ([table] stroke_m,\n"
    "velocity_m_s, acceleration_g, payload_kg, rate_hz) a run whose displacement,\n"
    "velocity or acceleration exceeds the table's, or a --mass-kg above its\n"
    "payload, is refused with the quantity, its peak and the limit, and then no\n"
    "file is written (exit 1). 'shakelab plan check P --table FILE' checks\n"
    "without writing.\n"
    "\n"
    "usage: shakelab drive play --driver comedi:DEVICE --file DRIVE.wav\n"
    "                           (--volts-per-g V | --volts-per-m V) [--ao H[,V]]\n"
    "\n"
    "A drive file played on a board's analogue output, for a small table driven\n"
    "from a DAQ: acceleration at --volts-per-g, or displacement at --volts-per-m,\n"
    "the horizontal on output channel H and the vertical on V (--ao, default 0,1;\n"
    "--ao H alone: no vertical), at the file's rate, as one asynchronous command\n"
    "started by the board's internal trigger once its buffer holds the first\n"
    "part, then fed as it drains. It says how many frames the board took in how\n"
    "long, the last code sent and the code read back on each channel. A board\n"
    "that ran out of samples (an underrun) or a stop by a signal is said, exit 1;\n"
    "a voltage beyond the output's range, a rate it refuses or a board without\n"
    "analogue output is refused before anything is sent.\n";

int cli_drive_opts(const char *cmd, const char *table_path, double mass_kg, double taper_s,
                   struct sl_table *table, struct sl_lab_drive_opts *o)
{
    struct sl_err e;
    *o = (struct sl_lab_drive_opts){
        .table_path = table_path ? table_path : "", .taper_s = taper_s, .mass_kg = mass_kg};
    if (table_path && sl_table_load(table_path, table, &e) < 0)
        return cli_usage(cmd, "--table: %s", e.msg);
    if (table_path)
        o->table = table;
    if (!isnan(mass_kg) && !(mass_kg > 0))
        return cli_usage(cmd, "--mass-kg must be above 0 (got %g)", mass_kg);
    if (!isnan(mass_kg) && !table_path)
        return cli_usage(cmd, "--mass-kg is checked against a table's payload: give --table FILE");
    if (!(taper_s >= 0))
        return cli_usage(cmd, "--taper must be >= 0 s (got %g)", taper_s);
    return CLI_GO_ON;
}

int cli_play_opts(const char *cmd, const char *uri, const char *file, double vg, double vm,
                  const char *ao, struct sl_lab_play_opts *o)
{
    if (isnan(vg) == isnan(vm))
        return cli_usage(cmd, "give --volts-per-g V or --volts-per-m V (one of them)");
    if (!((isnan(vg) ? vm : vg) > 0))
        return cli_usage(cmd, "the volts per unit must be above 0");
    int h = 0, v = -1;
    char tail[2];
    int got = sscanf(ao ? ao : "0,1", "%d,%d%1s", &h, &v, tail);
    if (got < 1 || got > 2 || h < 0 || (got == 2 && (v < 0 || v == h)))
        return cli_usage(cmd, "--ao: '%s' is not H or H,V (two different channels)", ao);
    *o = (struct sl_lab_play_opts){.uri = uri,
                                   .file = file,
                                   .volts_per_g = isnan(vg) ? 0 : vg,
                                   .volts_per_m = isnan(vm) ? 0 : vm,
                                   .ao_h = h,
                                   .ao_v = got == 2 ? v : -1};
    return CLI_GO_ON;
}

static int play(const struct cli *c, int argc, char **argv)
{
    const char *uri = NULL, *file = NULL, *ao = NULL;
    double vg = NAN, vm = NAN;
    const struct cli_opt opts[] = {
        CLI_OPT("driver", CLI_STRING, &uri),     CLI_OPT("file", CLI_STRING, &file),
        CLI_OPT("volts-per-g", CLI_DOUBLE, &vg), CLI_OPT("volts-per-m", CLI_DOUBLE, &vm),
        CLI_OPT("ao", CLI_STRING, &ao),          {0},
    };
    int next, rc = cli_parse("drive play", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next < argc)
        rc = cli_usage("drive play", "unexpected argument '%s'", argv[next]);
    else if (rc == CLI_GO_ON && (!uri || !file))
        rc = cli_usage("drive play", "--driver comedi:DEVICE and --file DRIVE.wav are required");
    struct sl_lab_play_opts o;
    if (rc == CLI_GO_ON)
        rc = cli_play_opts("drive play", uri, file, vg, vm, ao, &o);
    if (rc != CLI_GO_ON)
        return rc;
    o.stop = c->stop;
    int h = o.ao_h, v = o.ao_v;
    struct sl_play_report r;
    struct sl_err e;
    if (sl_lab_drive_play(&o, &r, &e) < 0)
        return cli_fail("drive play", &e);
    printf("played %s on %s: %zu frames at %g S/s in %.3f s (%.3f s asked)\n", file, uri,
           r.consumed, r.rate_hz, r.elapsed_s, (double)r.consumed / r.rate_hz);
    for (int k = 0; k < (v >= 0 ? 2 : 1); k++)
        printf("output channel %d: last code sent %ld, read back %ld (%.6g V)\n", k ? v : h,
               r.last_code[k], r.readback_code[k], r.readback_v[k]);
    if (r.stopped)
        return cli_error("drive play", "stopped by a signal after %zu frames", r.consumed);
    if (r.underrun)
        return cli_error("drive play",
                         "underrun: the board ran out of samples after %zu frames (the drive "
                         "was not fed fast enough; its buffer holds %zu bytes)",
                         r.consumed, r.buffer_bytes);
    return CLI_OK;
}

int cmd_drive(const struct cli *c, int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "play"))
        return play(c, argc - 1, argv + 1);
    const char *plan = NULL, *table_path = NULL, *out = NULL;
    long run = 0;
    double mass = NAN, taper = SL_LAB_TAPER_S;
    const struct cli_opt opts[] = {
        CLI_OPT("plan", CLI_STRING, &plan),
        CLI_OPT_INT("run", &run, 1, INT64_MAX),
        CLI_OPT("table", CLI_STRING, &table_path),
        CLI_OPT("mass-kg", CLI_DOUBLE, &mass),
        CLI_OPT("taper", CLI_DOUBLE, &taper),
        CLI_OPT("out", CLI_STRING, &out),
        {0},
    };
    int next, rc = cli_parse("drive", help, opts, argc, argv, 1, &next);
    if (rc == CLI_GO_ON && next < argc)
        rc = cli_usage("drive", "unexpected argument '%s'", argv[next]);
    else if (rc == CLI_GO_ON && (!plan || !out))
        rc = cli_usage("drive", "--plan P and --out DIR are required");
    struct sl_table table;
    struct sl_lab_drive_opts o;
    if (rc == CLI_GO_ON)
        rc = cli_drive_opts("drive", table_path, mass, taper, &table, &o);
    if (rc != CLI_GO_ON)
        return rc;
    struct sl_store *st = cli_open_store(c, "drive", SL_STORE_WRITE);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_lab_drives d;
    if (sl_lab_drives(st, plan, run, &o, out, &d, &e) < 0) {
        rc = d.bad ? cli_usage("drive", "%s", e.msg) : cli_fail("drive", &e);
    } else if (d.refused) {
        fputs(d.why, stderr);
        rc = cli_error("drive", "%zu of %zu planned runs exceed the limits of %s; no file written",
                       d.refused, d.runs, table_path);
    } else if (run) {
        rc = printf("%s\n%s\n", d.csv, d.wav) < 0 ? CLI_FAIL : CLI_OK;
    } else {
        rc = printf("%zu drive files (CSV and WAV) in %s; largest displacement %.4g m, "
                    "velocity %.4g m/s\n",
                    d.written, out, d.max_disp_m, d.max_vel_ms) < 0
                 ? CLI_FAIL
                 : CLI_OK;
    }
    sl_lab_drives_free(&d);
    sl_store_close(st);
    return rc;
}
