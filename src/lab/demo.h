/* demo.h — the whole pipeline from nothing, into a store: the report's 90
 * SIMQKE motions and its analytical campaign (Tables 2.4-2.11, 3.3, 3.5),
 * its friction tests (pull 0.143, tilt 0.455 -> mu_d 0.209), its
 * experimental design (Table 3.1: 228 runs, five records x HPGA 0.3-0.7 x
 * four k) recorded through the simulated rig and reduced, a campaign at
 * mu_d from the friction tests, the comparison and the report. What is
 * already in the store (the motion set, the friction tests, the runs) is
 * reused. */
#ifndef SL_LAB_DEMO_H
#define SL_LAB_DEMO_H

#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include "model/err.h"

struct sl_store;

struct sl_lab_demo {
    uint64_t seed; /* the motion set's */
    int threads;
    const char *out_dir;         /* run files, generated records, report.html */
    const char *records_dir;     /* SLAMMER's records; else five generated motions */
    FILE *out;                   /* the tables and what was done */
    int progress;                /* show the runs' progress on stderr */
    volatile sig_atomic_t *stop; /* set by a signal handler: stop after a run */
};

int sl_lab_demo(struct sl_store *st, const struct sl_lab_demo *d, struct sl_err *err);

#endif
