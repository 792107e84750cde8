/* fuzz_reducer.c — a damaged channel file through the reducer, as `reduce`
 * reads it: the file opens and reduces, or is refused with a reason. */
#include "fuzz.h"
#include "lab/runfile.h"
#include "model/err.h"
#include "reduce/reduce.h"
#include "reduce/reduction.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    const char *path = fuzz_file(data, n);
    struct sl_lab_runfile rf;
    struct sl_err e;
    if (sl_lab_runfile_at(path, &rf, &e) < 0) {
        FUZZ_ASSERT(e.msg[0] != 0);
        return 0;
    }
    struct sl_reduce_opts o;
    sl_reduce_defaults(&o);
    struct sl_reduction red;
    if (sl_lab_runfile_reduce(&rf, &o, NULL, NULL, &red, &e) < 0)
        FUZZ_ASSERT(e.msg[0] != 0);
    sl_lab_runfile_close(&rf);
    return 0;
}
