/* play.h — a drive file (formats/drivefile.h) played on a board's
 * analogue output (drivers/driver.h's play_*): by 'drive play' alone, or
 * started with a recording (lab/record.h). */
#ifndef SL_LAB_PLAY_H
#define SL_LAB_PLAY_H

#include <signal.h>

#include "drivers/driver.h"

struct sl_err;

/* A drive file played on a board's analogue output (drivers/driver.h's
 * play): the horizontal on channel ao_h and, ao_v >= 0, the vertical on
 * ao_v, as acceleration at volts_per_g V/g or (volts_per_m > 0 instead)
 * as displacement at volts_per_m V/m, at the file's rate. */
struct sl_lab_play_opts {
    const char *uri, *file;
    double volts_per_g, volts_per_m; /* one of them > 0 */
    int ao_h, ao_v;
    volatile sig_atomic_t *stop;
};
/* The same in steps, for a recording that starts it (lab/record.h): the
 * file read and the board's output armed (NULL when it cannot play, with
 * nothing sent), started, fed to its end, closed; its length in s. */
struct sl_lab_play;
struct sl_lab_play *sl_lab_play_open(const struct sl_lab_play_opts *o, struct sl_err *err);
double sl_lab_play_duration(const struct sl_lab_play *p);
int sl_lab_play_start(struct sl_lab_play *p, struct sl_err *err);
int sl_lab_play_finish(struct sl_lab_play *p, struct sl_play_report *r, struct sl_err *err);
void sl_lab_play_close(struct sl_lab_play *p);
/* all four: 0 with the board's report (an underrun or a stop said there);
 * -1 when it cannot be played, nothing sent */
int sl_lab_drive_play(const struct sl_lab_play_opts *o, struct sl_play_report *r,
                      struct sl_err *err);

#endif
