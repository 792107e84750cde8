/* table.h — the shaking table's limits: an INI file (read through ini.h),
 * SI inside, named in its keys' units at the edge.
 *
 *     [table]
 *     stroke_m = 0.15          ; the actuator's half stroke: |disp| <= it
 *     velocity_m_s = 1.0       ; peak table velocity
 *     acceleration_g = 2.0     ; peak table acceleration (either axis)
 *     payload_kg = 2000        ; the heaviest specimen it carries
 *     rate_hz = 1024           ; the controller's sample rate
 *
 * Every key is required, each a finite number above zero, given once. An
 * unknown key or section, a key outside [table], a key given twice and a
 * value that is not a number are refused, the message naming the file and
 * the line. Pure: text in, values out. */
#ifndef SL_TABLE_H
#define SL_TABLE_H

struct sl_err;

struct sl_table {
    double stroke_m, velocity_ms, acceleration_ms2, payload_kg, rate_hz;
};

/* the limits in text, the file called file: 0, or -1 with err "FILE:LINE: ..." */
int sl_table_parse(const char *text, const char *file, struct sl_table *t, struct sl_err *err);
/* the same from the file at path */
int sl_table_load(const char *path, struct sl_table *t, struct sl_err *err);

#endif
