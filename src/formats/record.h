/* record.h — earthquake acceleration records from text files.
 *
 * Three layouts, told apart by their content:
 *  - PEER AT2: four header lines, the fourth giving "NPTS= n, DT= dt SEC",
 *    then n values (any number per line), in g;
 *  - one value per line (SLAMMER's library), dt from the caller;
 *  - two columns, time (s) and acceleration, separated by blanks or a
 *    comma; the step must be uniform.
 * Blank lines and lines starting with '#' are ignored in the last two.
 * Values are converted to m/s² from `unit` ("g" or "m/s2"). A malformed file
 * is refused with its name and the line number. shakelab writes records in
 * the two-column layout, in g. */
#ifndef SL_RECORD_H
#define SL_RECORD_H

#include <stddef.h>

struct sl_err;

struct sl_record {
    double dt_s;
    size_t n;
    double *acc_ms2;
    const char *format; /* "at2", "single", "time-acc" */
};

/* dt_s <= 0: not given (required for one value per line; when given for the
 * other layouts it must agree with the file). */
int sl_record_read(const char *path, double dt_s, const char *unit, struct sl_record *r,
                   struct sl_err *err);
void sl_record_free(struct sl_record *r);

/* A record as two columns, time_s,acc_g (the layout read above), after a
 * '#' line of comment (NULL: none) and a '#' line naming the columns. */
int sl_record_write(const char *path, const char *comment, double dt_s, const double *acc_ms2,
                    size_t n, struct sl_err *err);

#endif
