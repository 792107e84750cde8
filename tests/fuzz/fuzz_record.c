/* fuzz_record.c — the earthquake-record reader on any bytes: it reads a
 * record or refuses it, and what it reads is a record (two or more finite
 * samples, a time step > 0, not all zero). */
#include <math.h>

#include "formats/record.h"
#include "fuzz.h"
#include "model/err.h"

static void read_as(const char *path, double dt, const char *unit)
{
    struct sl_record r;
    struct sl_err e;
    if (sl_record_read(path, dt, unit, &r, &e) < 0) {
        FUZZ_ASSERT(e.msg[0] != 0);
        return;
    }
    FUZZ_ASSERT(r.n >= 2 && r.dt_s > 0 && isfinite(r.dt_s) && r.format);
    int nonzero = 0;
    for (size_t i = 0; i < r.n; i++) {
        FUZZ_ASSERT(isfinite(r.acc_ms2[i]));
        nonzero |= r.acc_ms2[i] != 0;
    }
    FUZZ_ASSERT(nonzero);
    sl_record_free(&r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    const char *path = fuzz_file(data, n);
    read_as(path, -1, NULL);
    read_as(path, 0.01, "m/s2");
    return 0;
}
