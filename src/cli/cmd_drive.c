/* cmd_drive.c — `shakelab drive`: the drive files of a plan's runs
 * (lab/drivefiles.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "formats/table.h"
#include "lab/drivefiles.h"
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
    "without writing.\n";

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

int cmd_drive(const struct cli *c, int argc, char **argv)
{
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
