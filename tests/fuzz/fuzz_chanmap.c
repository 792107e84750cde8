/* fuzz_chanmap.c — the channel-map parser on any text, and its round trip:
 * a map it accepts, formatted, parses again to the same values, bit for
 * bit (a map that record accepts always reads back from its file). */
#include "formats/chanmap.h"
#include "fuzz.h"
#include "model/err.h"

static int same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    char *text = fuzz_text(data, n);
    static struct sl_chanmap m, back;
    struct sl_err e;
    if (sl_chanmap_parse(text, "fuzz.ini", &m, &e) == 0) {
        char *out = sl_chanmap_format_alloc(&m);
        FUZZ_ASSERT(out != NULL);
        if (sl_chanmap_parse(out, "formatted", &back, &e) != 0) {
            fprintf(stderr, "the formatted map does not parse: %s\n%s\n", e.msg, out);
            abort();
        }
        FUZZ_ASSERT(back.n == m.n && same_bits(back.rate_hz, m.rate_hz));
        for (size_t c = 0; c < m.n; c++) {
            const struct sl_channel *a = &m.ch[c], *b = &back.ch[c];
            FUZZ_ASSERT(!strcmp(a->name, b->name) && a->input == b->input);
            FUZZ_ASSERT(a->role == b->role && a->unit == b->unit && a->npoly == b->npoly);
            FUZZ_ASSERT(a->npoly ||
                        (same_bits(a->scale, b->scale) && same_bits(a->offset, b->offset)));
            for (int k = 0; k < a->npoly; k++)
                FUZZ_ASSERT(same_bits(a->poly[k], b->poly[k]));
            FUZZ_ASSERT(same_bits(a->full_scale, b->full_scale));
            FUZZ_ASSERT(a->range == b->range && a->aref == b->aref);
        }
        free(out);
    } else {
        FUZZ_ASSERT(e.msg[0] != 0);
    }
    free(text);
    return 0;
}
