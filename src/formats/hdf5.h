/* hdf5.h — an HDF5 file written through libhdf5 (Debian's libhdf5-dev):
 * groups, float64 datasets, attributes (text, number, integer) on any
 * group or dataset, and a table as a one-dimensional dataset of a compound
 * type (a member per column: float64, int64 or a variable-length UTF-8
 * string), which h5py reads as a structured array and h5dump prints. The
 * library's own error printing is off: every failure comes back as err,
 * naming the file and the object. */
#ifndef SL_HDF5_H
#define SL_HDF5_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;
struct sl_h5;

int sl_h5_create(const char *path, struct sl_h5 **h, struct sl_err *err);
/* 0, or -1 when anything written failed or the file cannot be closed */
int sl_h5_close(struct sl_h5 *h, struct sl_err *err);

/* a group at path ("/runs/run-000001"), its parents made as needed */
int sl_h5_group(struct sl_h5 *h, const char *path, struct sl_err *err);
int sl_h5_doubles(struct sl_h5 *h, const char *path, const double *v, size_t n, struct sl_err *err);
/* an attribute on the group or dataset at obj */
int sl_h5_attr_text(struct sl_h5 *h, const char *obj, const char *name, const char *v,
                    struct sl_err *err);
int sl_h5_attr_num(struct sl_h5 *h, const char *obj, const char *name, double v,
                   struct sl_err *err);
int sl_h5_attr_int(struct sl_h5 *h, const char *obj, const char *name, int64_t v,
                   struct sl_err *err);

enum sl_h5_type { SL_H5_DOUBLE, SL_H5_INT, SL_H5_TEXT };
struct sl_h5_column {
    const char *name;
    enum sl_h5_type type;
    const double *d;      /* SL_H5_DOUBLE: nrows values (NAN stays NAN) */
    const int64_t *i;     /* SL_H5_INT */
    const char *const *s; /* SL_H5_TEXT (NULL entries: "") */
};
int sl_h5_table(struct sl_h5 *h, const char *path, const struct sl_h5_column *c, size_t ncols,
                size_t nrows, struct sl_err *err);

#endif
