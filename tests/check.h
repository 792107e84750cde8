/* check.h — the few assertions shakelab's unit tests use.
 *
 * A failed check prints file:line, the expression and the values, and marks
 * the test failed; the test goes on so that one run shows every failure.
 * check_done() returns the exit code meson reads (0 pass, 1 fail). */
#ifndef SL_CHECK_H
#define SL_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int check_failures;
static int check_count;

#define CHECK(cond)                                                                                \
    do {                                                                                           \
        check_count++;                                                                             \
        if (!(cond)) {                                                                             \
            check_failures++;                                                                      \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);               \
        }                                                                                          \
    } while (0)

/* |got - want| <= rel * |want| (or <= rel when want == 0) */
#define CHECK_REL(got, want, rel)                                                                  \
    do {                                                                                           \
        double g_ = (got), w_ = (want), r_ = (rel);                                                \
        double tol_ = w_ != 0.0 ? r_ * fabs(w_) : r_;                                              \
        check_count++;                                                                             \
        if (!(fabs(g_ - w_) <= tol_)) {                                                            \
            check_failures++;                                                                      \
            fprintf(stderr, "%s:%d: %s = %.17g, want %.17g (rel err %.3g > %.3g)\n", __FILE__,     \
                    __LINE__, #got, g_, w_, w_ != 0.0 ? fabs(g_ - w_) / fabs(w_) : fabs(g_), r_);  \
        }                                                                                          \
    } while (0)

#define CHECK_ABS(got, want, tol)                                                                  \
    do {                                                                                           \
        double g_ = (got), w_ = (want), t_ = (tol);                                                \
        check_count++;                                                                             \
        if (!(fabs(g_ - w_) <= t_)) {                                                              \
            check_failures++;                                                                      \
            fprintf(stderr, "%s:%d: %s = %.17g, want %.17g (abs err %.3g > %.3g)\n", __FILE__,     \
                    __LINE__, #got, g_, w_, fabs(g_ - w_), t_);                                    \
        }                                                                                          \
    } while (0)

static inline int check_done(const char *name)
{
    printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
    if (check_count == 0) {
        fprintf(stderr, "%s: no checks ran\n", name);
        return 1;
    }
    return check_failures ? 1 : 0;
}

#endif
