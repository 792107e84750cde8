/* targets.h — a run's targets as the commands that set them check them:
 * plausible (an HPGA above SL_HPGA_PLAUSIBLE_G is likely m/s² typed as g,
 * refused unless --high-g), then matched to the grid (0.333 is 1/3), with a
 * line saying so. */
#ifndef SL_CLI_TARGETS_H
#define SL_CLI_TARGETS_H

struct sl_store;

/* CLI_OK, CLI_USAGE (said) or CLI_FAIL (said); NAN targets pass */
int cli_target_plausible(const char *cmd, const char *what, double hpga_g, int high_g);
int cli_targets_match(const char *cmd, struct sl_store *st, double *hpga_g, double *k);

#endif
