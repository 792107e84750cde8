/* export.h — the store's runs in the forms others read (issue 17):
 *
 *  - csv DIR: per run, run-NNNNNN.csv (time_s, then each channel in
 *    physical units, its unit in its column's name: accelerometers in g,
 *    the LVDT and other lengths in in, the rest in their SI unit) and
 *    run-NNNNNN.json (the run's metadata, channel map and calibrations, its
 *    reduction, flags with what they mean, whether it counts, the model at
 *    its achieved input); and export.json naming what was exported;
 *  - designsafe DIR: the same laid out as the NHERI DesignSafe data depot's
 *    experimental model (experiment, model_configuration,
 *    sensor_information, events, analysis), each run's event with its
 *    original file and quick look, the store's tables and views as CSV,
 *    and data_dictionary.csv naming every file's every column, its type,
 *    unit and meaning;
 *  - hdf5 FILE: one HDF5 file, a group per run (its metadata as
 *    attributes), a dataset per channel in the same units as the CSV (unit,
 *    role and calibration as attributes), and the reductions as a table.
 *
 * A run with a file is exported with its samples, read and checked as
 * every reader of run files does (lab/runfile.h); a run without one (it
 * failed before its file) with its metadata only. Written whole or not at
 * all: into a sibling of DEST, renamed onto it at the end; DEST must not
 * exist, or be an empty folder. */
#ifndef SL_LAB_EXPORT_H
#define SL_LAB_EXPORT_H

#include <stddef.h>
#include <stdio.h>

struct sl_err;
struct sl_store;
struct sl_lab_series;

enum sl_export_format { SL_EXPORT_CSV, SL_EXPORT_DESIGNSAFE, SL_EXPORT_HDF5 };

/* "csv", "designsafe", "hdf5": 0 and *f, or -1 */
int sl_export_format_parse(const char *s, enum sl_export_format *f);

struct sl_export_summary {
    size_t runs;    /* exported */
    size_t samples; /* their channels' samples */
    size_t files;   /* files written */
};

int sl_lab_export_runs(struct sl_store *st, enum sl_export_format f, const char *dest,
                       struct sl_export_summary *sum, struct sl_err *err);

/* a run's channels as shakelab exports them (and `runs show --csv` prints
 * them): each column's name (the channel's and its unit: table_h_g), its
 * unit, and the factor from SI (value = SI x per_si) */
struct sl_export_column {
    char name[96];
    const char *unit;
    double per_si;
};
void sl_lab_export_columns(const struct sl_lab_series *rs, struct sl_export_column *c);
/* the run's time series as that CSV: time_s, then each column */
int sl_lab_series_csv(FILE *o, const struct sl_lab_series *rs);

#endif
