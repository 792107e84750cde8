/* runmeta.h — a run's metadata as it travels inside its channel file: the
 * [run] section of INI text in the file's "slrn" chunk. chanfile.h carries
 * the chunk; this module is the only one that writes or reads what is in
 * it, so a file replays and reduces without the store.
 *
 *   [run]
 *   run_id = 7                    ; the store's id
 *   store = 3f2a...               ; and the store's identity (32 hex digits)
 *   shakelab = 0.1.0              ; the version that recorded it
 *   driver = sim:motion=...       ; the URI it was recorded from
 *   rate = 100                    ; samples/s
 *   label = ...                   ; as given (empty: none)
 *   record_name = kobe            ; (empty: none)
 *   target_hpga_g = 0.5           ; nan: not given
 *   target_k = 0.33333333333333331
 *   rep = 1                       ; -1: not given
 *   count_offset = 32768          ; stored sample = driver count - count_offset
 *   bits = 16                     ; significant bits of an integer sample
 *   comedi_board = ...            ; the driver's own lines
 *   phys0 = c0 c1 c2 c3 @ origin  ; file channel 0: stored sample x -> physical
 *                                 ; value sum c_k (x - origin)^k
 *   driver_input0 = 3             ; the driver channel it came from
 *   codes0 = -32768 32767         ; its converter's end codes, as stored
 *
 *   source_run_id = 3             ; a replay: the run it replays,
 *   source_store = 9c1d...        ; that run's store
 *   source_sha256 = ...           ; and the SHA-256 of that run's file
 *
 * Numbers are written to round-trip (%.17g); text values (driver, label,
 * record_name, source_*) with control characters, '%', ';', '#' and
 * spaces at either end as %XX, so that whatever was given reads back
 * exactly and can never add a key. Lines may be of any length (ini.h). */
#ifndef SL_RUNMETA_H
#define SL_RUNMETA_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;

/* What the run is: the lines written before the acquisition starts. */
/* When a run's frames were taken and what started it (store: 010). */
struct sl_run_timing {
    char first_frame_utc[32]; /* ISO 8601, to the millisecond */
    const char *clock;        /* how it was read */
    const char *trigger;      /* "manual", or the condition */
    long long trigger_frame;  /* the trigger's frame in the file; < 0: manual */
    double pre_trigger_s;     /* asked for; NAN: manual */
    char trigger_utc[32];     /* "" manual */
};
/* t (s since the epoch, UTC) as 2026-12-16T12:00:00.123Z */
void sl_utc_iso(double t, char *buf, size_t len);

struct sl_run_meta {
    int64_t run_id;
    const char *store;  /* the store's identity (store.h) */
    const char *driver; /* the URI */
    double rate_hz;
    const char *label, *record_name; /* NULL: none */
    double target_hpga_g, target_k;  /* NAN: not given */
    long rep;                        /* < 0: not given */
    /* a replay's lineage: the run it replays (0: none), its store, the
     * SHA-256 of its file */
    int64_t source_run_id;
    const char *source_store, *source_sha256;
    const struct sl_run_timing *timing; /* NULL: not known */
};
/* the [run] section's opening lines (malloc'd), NULL out of memory */
char *sl_runmeta_format(const struct sl_run_meta *m);

/* How the acquisition stored its samples: added by the acquisition loop
 * once the driver is open. */
struct sl_run_stream {
    int32_t count_offset;
    int bits;
    const char *driver_lines;         /* INI lines of the driver's own, or "" */
    size_t nchan;                     /* file channels */
    const double (*phys)[4];          /* per file channel: the conversion's c0..c3 */
    const double *origin;             /* and its origin */
    const int *driver_input;          /* the driver channel of each */
    const int32_t *code_lo, *code_hi; /* the converter's end codes (NULL, or lo == hi: none) */
};
/* run_ini followed by the stream's lines (malloc'd), NULL out of memory */
char *sl_runmeta_append_stream(const char *run_ini, const struct sl_run_stream *s);

/* A key's value in the [run] section, copied into buf: 0, or -1 when the
 * text, the section or the key is missing, or the value is longer than buf. */
int sl_runmeta_get(const char *run_ini, const char *key, char *buf, size_t len);
/* A text value (driver, label, record_name, source_*) as it was written
 * (malloc'd), or NULL when it is missing. */
char *sl_runmeta_text(const char *run_ini, const char *key);
/* the count offset; 0 when not given */
int32_t sl_runmeta_count_offset(const char *run_ini);
/* File channel c's converter end codes as stored: its codesC line, else
 * the run's bits (a signed range), else the file's bits (file_bits, PCM),
 * else none (lo = hi = 0). */
void sl_runmeta_codes(const char *run_ini, int c, int file_bits, int32_t *lo, int32_t *hi);
/* File channel c's conversion, the identity (0 1 0 0 @ 0) when the file has
 * none: 0, or -1 when the line is there but is not five numbers. */
int sl_runmeta_phys(const char *run_ini, int c, double p[4], double *origin, struct sl_err *err);

#endif
