/* record.h — earthquake acceleration records from text files.
 *
 * Three layouts, told apart by their content:
 *  - PEER AT2: four header lines, the third stating the units ("... IN
 *    UNITS OF G"; g, gal, cm/s/s, m/s/s, in/s/s and their spellings; none
 *    stated: g), the fourth "NPTS= n, DT= dt SEC" (NGA) or
 *    "  n  dt  NPTS, DT" (the older PEER database), then n values, any
 *    number per line;
 *  - one value per line (SLAMMER's library), dt from the caller;
 *  - two columns, time (s) and acceleration, separated by blanks or a
 *    comma; the step must be uniform.
 * Blank lines and lines starting with '#' are ignored in the last two.
 * Values are converted to m/s²: an AT2 file's from its own units (a `unit`
 * given that disagrees is an error), the others' from `unit` ("g", the
 * default, or "m/s2"). A UTF-8 byte order mark is skipped; a NUL byte, a
 * value that is not a finite number and a record whose samples are all
 * zero are refused, as is any malformed file, with its name and the line.
 *
 * shakelab writes records in the two-column layout, in g, under '#' lines
 * that keep the motion's name and source, which the reader gives back. */
#ifndef SL_RECORD_H
#define SL_RECORD_H

#include <stddef.h>

struct sl_err;

struct sl_record {
    double dt_s;
    size_t n;
    double *acc_ms2;
    const char *format;  /* "at2", "single", "time-acc" */
    char *name, *source; /* from a file shakelab wrote, else NULL */
};

/* dt_s <= 0: not given (required for one value per line; when given for the
 * other layouts it must agree with the file). unit NULL: not given. */
int sl_record_read(const char *path, double dt_s, const char *unit, struct sl_record *r,
                   struct sl_err *err);
void sl_record_free(struct sl_record *r);

/* A record as two columns, time_s,acc_g (the layout read above), under
 * '#' lines: "shakelab record", the name and the source (each NULL: none),
 * a comment (NULL: none) and the columns' names. */
int sl_record_write(const char *path, const char *name, const char *source, const char *comment,
                    double dt_s, const double *acc_ms2, size_t n, struct sl_err *err);

#endif
