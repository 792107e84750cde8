/* drivefile.h — drive files: the command signals of one planned run, as
 * the table's controller (or shakelab's own AO playback, or the sim rig)
 * plays them. This module is the only one that writes or reads them.
 *
 * Two files with the same samples:
 *  - CSV: '#' lines saying what the run is and how the signal was made
 *    (the baseline method and its effect), then the header
 *        time_s,acc_h_g,acc_v_g,vel_h_m_s,disp_h_m,vel_v_m_s,disp_v_m
 *    and a row a sample: time to 1e-10 s, the rest to 1e-9 of their unit
 *    (g, m/s, m), trailing zeros dropped;
 *  - WAV (libsndfile, 64-bit float, the six columns after time_s as its
 *    channels in that order, at the drive's rate), its metadata as INI
 *    text in an "slrn" chunk the way channel files carry theirs
 *    (chanfile.h), in a [drive] section:
 *        plan, plan_run_id, record, hpga_g, k, rep, rate_hz, method,
 *        taper_s, v_end_raw_m_s, d_end_raw_m, table, store, shakelab
 *    and channel0 .. channel5 naming the columns.
 * Both are written under temporary names and renamed into place, so a
 * drive file is whole or absent; one that exists already is replaced. */
#ifndef SL_DRIVEFILE_H
#define SL_DRIVEFILE_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;

/* The signals, SI inside: n samples at rate_hz, from t = 0. */
struct sl_drive_signal {
    size_t n;
    double rate_hz;
    double *acc_h_ms2, *acc_v_ms2, *vel_h_ms, *disp_h_m, *vel_v_ms, *disp_v_m;
};
/* the six arrays in one block (n each); -1 out of memory */
int sl_drive_signal_alloc(struct sl_drive_signal *s, size_t n, double rate_hz, struct sl_err *err);
void sl_drive_signal_free(struct sl_drive_signal *s);

struct sl_drive_meta {
    const char *plan; /* "" none */
    int64_t plan_run_id;
    const char *record;
    double hpga_g, k;
    long rep;
    const char *method;
    double taper_s;
    double v_end_raw_ms, d_end_raw_m; /* the record's, scaled, before correction */
    const char *table;                /* the table file, "" none */
    const char *store;                /* the store's identity, "" none */
};

/* Either path may be NULL (that file not written). */
int sl_drivefile_write(const char *csv_path, const char *wav_path, const struct sl_drive_meta *m,
                       const struct sl_drive_signal *s, struct sl_err *err);

/* A drive WAV read back: its signals and what it says it is (strings
 * malloc'd). */
struct sl_drive_loaded {
    struct sl_drive_signal s;
    char *plan, *record;
    int64_t plan_run_id;
    double hpga_g, k;
    long rep;
};
/* 0; -1 naming the file when it is not a drive WAV (no [drive] metadata,
 * not six 64-bit float channels) or cannot be read */
int sl_drivefile_read(const char *path, struct sl_drive_loaded *d, struct sl_err *err);
void sl_drive_loaded_free(struct sl_drive_loaded *d);

#endif
