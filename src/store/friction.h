/* friction.h — surfaces and their friction tests in the store (§3.2), and
 * each surface's tests summarised into the estimate of model/friction.h.
 * The conventions are store.h's. */
#ifndef SL_STORE_FRICTION_H
#define SL_STORE_FRICTION_H

#include <stddef.h>
#include <stdint.h>

#include "model/friction.h"

struct sl_err;
struct sl_store;

/* One test: mu_s already found by sl_friction_pull or sl_friction_tilt, with
 * the readings it came from (force_n and normal_n, or angle_deg). */
struct sl_friction_test {
    enum sl_friction_method method;
    double force_n, normal_n, angle_deg;
    double mu_s;
    const char *note; /* NULL: none */
};
/* n tests of a surface in one transaction; the surface is made, with the
 * description (NULL: none), when it is new. */
int sl_store_friction_add(struct sl_store *st, const char *surface, const char *description,
                          const struct sl_friction_test *t, size_t n, struct sl_err *err);

/* The surface's id, the surface made when it is new (inside the caller's
 * transaction, if any). */
int sl_store_surface_make(struct sl_store *st, const char *surface, const char *description,
                          int64_t *id, struct sl_err *err);

/* A surface's tests, summarised. */
struct sl_surface_friction {
    int64_t surface_id;               /* 0: there is no such surface */
    char *surface;                    /* its name */
    char *tests[SL_FRICTION_METHODS]; /* each method's test ids, "1,2,3" ("" for none) */
    struct sl_friction_estimate est;  /* at the scale asked for */
};
/* 1: the surface has tests; 0: it has none, or there is no such surface
 * (surface_id 0). Free it either way. */
int sl_store_surface_friction(struct sl_store *st, const char *surface, double scale,
                              struct sl_surface_friction *f, struct sl_err *err);
void sl_surface_friction_free(struct sl_surface_friction *f);

/* A surface's tests' mu_s by one method, in test order (malloc'd; n 0 and
 * NULL: none). */
int sl_store_friction_values(struct sl_store *st, int64_t surface_id, enum sl_friction_method m,
                             double **mu_s, size_t *n, struct sl_err *err);

/* The surface to use when none is named (malloc'd): 'default' if it has
 * tests, else the one surface that has any, else 'default'. */
int sl_store_surface_default(struct sl_store *st, char **name, struct sl_err *err);

#endif
