/* hdf5.c — an HDF5 file through libhdf5 (see hdf5.h). */
#include "hdf5.h"

#include <hdf5.h>
#include <stdlib.h>
#include <string.h>

#include "model/err.h"

struct sl_h5 {
    hid_t file;
    char *path;
    int failed;
};

int sl_h5_create(const char *path, struct sl_h5 **h, struct sl_err *err)
{
    *h = NULL;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* failures come back, not printed */
    struct sl_h5 *n = calloc(1, sizeof *n);
    if (!n || !(n->path = strdup(path))) {
        free(n);
        return sl_err_set(err, "out of memory");
    }
    n->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (n->file < 0) {
        free(n->path);
        free(n);
        return sl_err_set(err, "%s: cannot create the HDF5 file", path);
    }
    *h = n;
    return 0;
}

int sl_h5_close(struct sl_h5 *h, struct sl_err *err)
{
    if (!h)
        return 0;
    int rc = H5Fclose(h->file) < 0 || h->failed ? -1 : 0;
    if (rc < 0)
        sl_err_set(err, "%s: the HDF5 file could not be written whole", h->path);
    free(h->path);
    free(h);
    return rc;
}

static int fail(struct sl_h5 *h, struct sl_err *err, const char *what, const char *obj)
{
    h->failed = 1;
    return sl_err_set(err, "%s: cannot write %s %s", h->path, what, obj);
}

int sl_h5_group(struct sl_h5 *h, const char *path, struct sl_err *err)
{
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t g = H5Gcreate2(h->file, path, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
    if (g < 0)
        return fail(h, err, "the group", path);
    H5Gclose(g);
    return 0;
}

int sl_h5_doubles(struct sl_h5 *h, const char *path, const double *v, size_t n, struct sl_err *err)
{
    hsize_t dim = n;
    hid_t sp = H5Screate_simple(1, &dim, NULL);
    hid_t d = sp < 0 ? -1
                     : H5Dcreate2(h->file, path, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT,
                                  H5P_DEFAULT);
    herr_t w = d < 0 || !n ? 0 : H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    if (d >= 0)
        H5Dclose(d);
    if (sp >= 0)
        H5Sclose(sp);
    return d < 0 || w < 0 ? fail(h, err, "the dataset", path) : 0;
}

static int attr(struct sl_h5 *h, const char *obj, const char *name, hid_t type, hid_t mem,
                const void *v, struct sl_err *err)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a =
        H5Acreate_by_name(h->file, obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t w = a < 0 ? -1 : H5Awrite(a, mem, v);
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(sp);
    if (a < 0 || w < 0) {
        h->failed = 1;
        return sl_err_set(err, "%s: cannot write the attribute %s of %s", h->path, name, obj);
    }
    return 0;
}

/* variable-length UTF-8 strings, as h5py writes its own */
static hid_t text_type(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

int sl_h5_attr_text(struct sl_h5 *h, const char *obj, const char *name, const char *v,
                    struct sl_err *err)
{
    hid_t t = text_type();
    const char *s = v ? v : "";
    int rc = attr(h, obj, name, t, t, &s, err);
    H5Tclose(t);
    return rc;
}

int sl_h5_attr_num(struct sl_h5 *h, const char *obj, const char *name, double v, struct sl_err *err)
{
    return attr(h, obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, err);
}

int sl_h5_attr_int(struct sl_h5 *h, const char *obj, const char *name, int64_t v,
                   struct sl_err *err)
{
    return attr(h, obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, err);
}

int sl_h5_table(struct sl_h5 *h, const char *path, const struct sl_h5_column *c, size_t ncols,
                size_t nrows, struct sl_err *err)
{
    /* a row: each column's value at its offset, 8 bytes apart (a double,
     * an int64 or a string's pointer) */
    size_t row = 8 * (ncols ? ncols : 1);
    char *buf = malloc((nrows ? nrows : 1) * row);
    if (!buf)
        return sl_err_set(err, "out of memory");
    hid_t str = text_type(), mem = H5Tcreate(H5T_COMPOUND, row),
          file = H5Tcreate(H5T_COMPOUND, row);
    for (size_t k = 0; k < ncols; k++) {
        hid_t m = c[k].type == SL_H5_DOUBLE ? H5T_NATIVE_DOUBLE
                  : c[k].type == SL_H5_INT  ? H5T_NATIVE_INT64
                                            : str;
        hid_t f = c[k].type == SL_H5_DOUBLE ? H5T_IEEE_F64LE
                  : c[k].type == SL_H5_INT  ? H5T_STD_I64LE
                                            : str;
        H5Tinsert(mem, c[k].name, 8 * k, m);
        H5Tinsert(file, c[k].name, 8 * k, f);
        for (size_t r = 0; r < nrows; r++) {
            char *at = buf + r * row + 8 * k;
            if (c[k].type == SL_H5_DOUBLE)
                memcpy(at, &c[k].d[r], 8);
            else if (c[k].type == SL_H5_INT)
                memcpy(at, &c[k].i[r], 8);
            else {
                const char *s = c[k].s[r] ? c[k].s[r] : "";
                memcpy(at, &s, sizeof s);
            }
        }
    }
    hsize_t dim = nrows;
    hid_t sp = H5Screate_simple(1, &dim, NULL);
    hid_t d = H5Dcreate2(h->file, path, file, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t w = d < 0 || !nrows ? 0 : H5Dwrite(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
    if (d >= 0)
        H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(mem);
    H5Tclose(file);
    H5Tclose(str);
    free(buf);
    return d < 0 || w < 0 ? fail(h, err, "the table", path) : 0;
}
