/* fuzz_runmeta.c — the run metadata inside a channel file: its reader on
 * any text (every key a reader asks for), and its writer on any label and
 * record name, which must read back exactly and add no key. */
#include <math.h>

#include "formats/runmeta.h"
#include "fuzz.h"
#include "model/err.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    char *text = fuzz_text(data, n);
    /* reading */
    static const char *const keys[] = {"run_id", "store",       "rate",
                                       "label",  "record_name", "target_hpga_g",
                                       "rep",    "bits",        "source_run_id"};
    char v[64];
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        sl_runmeta_get(text, keys[i], v, sizeof v);
        free(sl_runmeta_text(text, keys[i]));
    }
    sl_runmeta_count_offset(text);
    for (int c = 0; c < 4; c++) {
        double p[4], origin;
        struct sl_err e;
        sl_runmeta_phys(text, c, p, &origin, &e);
    }
    /* writing: the input split at its first NUL byte into a label and a
     * record name, read back as they were */
    const char *label = text, *name = text + strlen(text) + (strlen(text) < n);
    struct sl_run_meta m = {.run_id = 7,
                            .store = "0123456789abcdef0123456789abcdef",
                            .driver = name,
                            .rate_hz = 100,
                            .label = label,
                            .record_name = name,
                            .target_hpga_g = 0.5,
                            .target_k = NAN,
                            .rep = 3};
    char *ini = sl_runmeta_format(&m);
    FUZZ_ASSERT(ini != NULL);
    char *l = sl_runmeta_text(ini, "label"), *r = sl_runmeta_text(ini, "record_name");
    FUZZ_ASSERT(l && !strcmp(l, label) && r && !strcmp(r, name));
    FUZZ_ASSERT(sl_runmeta_get(ini, "run_id", v, sizeof v) == 0 && !strcmp(v, "7"));
    FUZZ_ASSERT(sl_runmeta_get(ini, "rep", v, sizeof v) == 0 && !strcmp(v, "3"));
    FUZZ_ASSERT(sl_runmeta_get(ini, "phys0", v, sizeof v) != 0); /* nothing injected */
    free(l);
    free(r);
    free(ini);
    free(text);
    return 0;
}
