/* plan.h — the test campaign as data: a run plan made from a cross product
 * (records x HPGA x k, each record reps times a cell, or each cell's count
 * of runs given, the records in turn as in Table 3.1), or imported from a
 * CSV file, checked, stored, and written back as CSV.
 *
 * The plan CSV (this file owns it): a header naming record, hpga_g, k and
 * rep, any other columns kept as notes; a row a planned run. record names
 * a stored motion: SET when the set holds one motion, else SET/MOTION; k
 * may be a fraction (1/3). A row is refused, with its line, when its record
 * names no stored motion, its HPGA is not above 0, its k is outside (-10,
 * 10) or would lift the block off the floor (g + k a <= 0 somewhere on the
 * motion scaled to the HPGA), its rep is not a whole number from 1, or it
 * repeats an earlier row; then nothing is stored. */
#ifndef SL_LAB_PLAN_H
#define SL_LAB_PLAN_H

#include <stddef.h>
#include <stdio.h>

struct sl_err;
struct sl_plan_run_state;
struct sl_store;

/* a cell of the plan and its count of runs, the records in turn */
struct sl_lab_plan_cell {
    double hpga_g, k;
    long runs;
};

struct sl_lab_plan_new {
    const char *name;
    const char *const *records; /* "SET" (each of its motions) or "SET/MOTION" */
    size_t nrec;
    /* either the cross product, each record reps times a cell ... */
    const double *hpga_g, *k;
    size_t nh, nk;
    long reps;
    /* ... or each cell's count (cells not NULL) */
    const struct sl_lab_plan_cell *cells;
    size_t ncells;
};

/* What went wrong with a plan: bad says the input was wrong (a usage
 * error, exit 2), else the store failed. */
struct sl_lab_plan_made {
    size_t runs, cells, records;
    int bad;
};

int sl_lab_plan_create(struct sl_store *st, const struct sl_lab_plan_new *p,
                       struct sl_lab_plan_made *made, struct sl_err *err);
int sl_lab_plan_import(struct sl_store *st, const char *name, const char *path,
                       struct sl_lab_plan_made *made, struct sl_err *err);
/* A counts file: a header naming hpga_g, k and runs, a row a cell. */
int sl_lab_plan_cells_read(const char *path, struct sl_lab_plan_cell **cells, size_t *n,
                           struct sl_err *err);
/* the plan as its CSV: 1, 0 when there is no such plan */
int sl_lab_plan_export(struct sl_store *st, const char *name, FILE *out, struct sl_err *err);

/* A plan's progress by cell (record, HPGA, k): planned runs, those
 * recorded (an attempt or more), accepted (an attempt that counts),
 * flagged (the latest attempt has flags) and to repeat (recorded, none
 * accepted), with the accepted runs' mean achieved HPGA and k (NAN: none). */
struct sl_lab_plan_cell_status {
    char *record;
    double hpga_g, k;
    size_t planned, recorded, accepted, flagged, to_repeat;
    double hpga_achieved_g, k_achieved;
};
struct sl_lab_plan_status {
    struct sl_lab_plan_cell_status *cell;
    size_t ncells;
    struct sl_plan_run_state *run; /* every planned run, in order */
    size_t nruns;
};
/* 1, 0 when there is no such plan */
int sl_lab_plan_status(struct sl_store *st, const char *name, struct sl_lab_plan_status *out,
                       struct sl_err *err);
void sl_lab_plan_status_free(struct sl_lab_plan_status *s);

#endif
