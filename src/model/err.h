/* err.h — how every shakelab module reports a failure.
 *
 * Library code never prints and never exits: a function that can fail returns
 * a negative value (or NULL) and, when given a non-NULL struct sl_err, leaves a
 * one-line message there naming what was wrong (file, line, channel, value).
 * The command line prints it as "shakelab: COMMAND: message".
 *
 * It lives in model/ because model/ is the bottom of the dependency order:
 * every wing may include it, and model/ includes nothing outside itself. */
#ifndef SL_ERR_H
#define SL_ERR_H

#include <assert.h>
#include <stdarg.h>
#include <stdio.h>

struct sl_err {
    char msg[512];
};

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
/* A condition that cannot happen when the callers keep a function's
 * promise (SQLite's ALWAYS()/NEVER()): fatal in a debug build, so a broken
 * promise is found, and handled like any bad input in a release build
 * (NDEBUG), so it is never undefined behaviour:
 *     if (SL_NEVER(n < 2)) return sl_err_set(err, "...");  */
#ifdef NDEBUG
#define SL_ALWAYS(x) (x)
#define SL_NEVER(x) (x)
#else
#define SL_ALWAYS(x) ((x) ? 1 : (assert(!"SL_ALWAYS: " #x), 0))
#define SL_NEVER(x) ((x) ? (assert(!"SL_NEVER: " #x), 1) : 0)
#endif

#endif
static inline int
sl_err_set(struct sl_err *e, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* A condition that cannot happen when the callers keep a function's
 * promise (SQLite's ALWAYS()/NEVER()): fatal in a debug build, so a broken
 * promise is found, and handled like any bad input in a release build
 * (NDEBUG), so it is never undefined behaviour:
 *     if (SL_NEVER(n < 2)) return sl_err_set(err, "...");  */
#ifdef NDEBUG
#define SL_ALWAYS(x) (x)
#define SL_NEVER(x) (x)
#else
#define SL_ALWAYS(x) ((x) ? 1 : (assert(!"SL_ALWAYS: " #x), 0))
#define SL_NEVER(x) ((x) ? (assert(!"SL_NEVER: " #x), 1) : 0)
#endif

#endif
