/* cmd_export.c — `shakelab export --format csv|designsafe DIR` and
 * `shakelab export --format hdf5 FILE`: every run of the store in the forms
 * others read (lab/export.h). */
#include <stdio.h>

#include "cli.h"
#include "lab/export.h"
#include "model/err.h"
#include "store/store.h"

static const char help[] =
    "usage: shakelab export --format csv|designsafe DIR\n"
    "       shakelab export --format hdf5 FILE\n"
    "\n"
    "Every run of the store, written whole or not at all (DIR must be new or an\n"
    "empty folder). csv: per run run-NNNNNN.csv (time_s, then each channel in\n"
    "physical units, the unit in its name: accelerometers in g, the LVDT in in,\n"
    "others in their SI unit) and run-NNNNNN.json (the run's metadata, channel\n"
    "map and calibrations, reduction, flags and what they mean, whether it\n"
    "counts, the model at its achieved input), and export.json. designsafe: the\n"
    "same laid out as the NHERI DesignSafe experimental model (experiment,\n"
    "model_configuration, sensor_information, events with each run's file and\n"
    "quick look, analysis with the store's campaigns, comparisons and the\n"
    "report), with data_dictionary.csv. hdf5: one file, a group per run (its\n"
    "metadata as attributes), a dataset per channel in the units of the CSV\n"
    "(unit, role and calibration as attributes), and /reductions, a table.\n";

int cmd_export(const struct cli *c, int argc, char **argv)
{
    const char *format = NULL;
    const struct cli_opt opts[] = {CLI_OPT("format", CLI_STRING, &format), {0}};
    int next, rc = cli_parse("export", help, opts, argc, argv, 1, &next);
    if (rc != CLI_GO_ON)
        return rc;
    enum sl_export_format f;
    if (!format)
        return cli_usage("export", "--format csv|designsafe|hdf5 is required");
    if (sl_export_format_parse(format, &f) < 0)
        return cli_usage("export", "--format %s: not csv, designsafe or hdf5", format);
    if (next == argc)
        return cli_usage("export",
                         f == SL_EXPORT_HDF5 ? "give the FILE to write" : "give the DIR to write");
    if (next + 1 != argc)
        return cli_usage("export", "unexpected argument '%s'", argv[next + 1]);
    struct sl_store *st = cli_open_store(c, "export", SL_STORE_READ);
    if (!st)
        return CLI_FAIL;
    struct sl_err e;
    struct sl_export_summary sum;
    if (sl_lab_export_runs(st, f, argv[next], &sum, &e) < 0)
        rc = cli_fail("export", &e);
    else {
        printf("exported %zu runs (%zu samples) as %s into %s: %zu files\n", sum.runs, sum.samples,
               format, argv[next], sum.files);
        rc = CLI_OK;
    }
    sl_store_close(st);
    return rc;
}
