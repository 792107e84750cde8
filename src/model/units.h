/* units.h — the only conversion factors in shakelab.
 *
 * Everything inside is SI (m, s, m/s²). Inches and g appear only at the edges
 * (command line, CSV, views), always through these constants and in names that
 * say so (peak_disp_in, acc_g). */
#ifndef SL_UNITS_H
#define SL_UNITS_H

#define SL_G 9.80665       /* standard gravity, m/s² */
#define SL_M_PER_IN 0.0254 /* exact */
#define SL_PI 3.14159265358979323846

#endif
