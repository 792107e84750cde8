/* test_chanmap.c — the channel map format of the DAQ issue, and every error
 * it promises to name (file, line, key). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "formats/chanmap.h"
#include "formats/escape.h"
#include "formats/runmeta.h"
#include "model/err.h"
#include "model/units.h"

static const char good[] = "[acquisition]\n"
                           "rate = 100              ; samples/s per channel\n"
                           "\n"
                           "[channel table_h]       ; the section name is the channel's name\n"
                           "input = 0               ; driver channel\n"
                           "role = table_h          ; role\n"
                           "unit = g                ; unit\n"
                           "scale = 1.0             ; value in unit = offset + scale * raw\n"
                           "offset = 0.0\n"
                           "full_scale = 2.0        ; optional\n"
                           "range = 0               ; optional, comedi range index\n"
                           "aref = diff             ; optional\n"
                           "\n"
                           "[channel lvdt]\n"
                           "input = 3\n"
                           "role = lvdt\n"
                           "unit = mm\n"
                           "poly = 0.5,2.0,0.25     ; replaces scale and offset\n";

static void parses(void)
{
    struct sl_chanmap m;
    struct sl_err e;
    CHECK(sl_chanmap_parse(good, "good.ini", &m, &e) == 0);
    CHECK(m.rate_hz == 100 && m.n == 2);
    CHECK(!strcmp(m.ch[0].name, "table_h") && m.ch[0].input == 0);
    CHECK(m.ch[0].role == SL_ROLE_TABLE_H && m.ch[0].unit == SL_UNIT_G);
    CHECK(m.ch[0].full_scale == 2.0 && m.ch[0].range == 0 && m.ch[0].aref == SL_AREF_DIFF);
    CHECK(m.ch[1].role == SL_ROLE_LVDT && m.ch[1].npoly == 3);
    CHECK_REL(sl_chan_value(&m.ch[1], 2.0), 0.5 + 2.0 * 2 + 0.25 * 4, 1e-15);
    CHECK_REL(sl_chan_value(&m.ch[0], 0.3), 0.3, 1e-15);
    CHECK_REL(sl_unit_to_si(SL_UNIT_G, 1.0), SL_G, 1e-15);
    CHECK_REL(sl_unit_to_si(SL_UNIT_IN, 1.0), 0.0254, 1e-15);
    CHECK_REL(sl_unit_from_si(SL_UNIT_MM, 0.002), 2.0, 1e-15);
    /* what the store and the files keep parses back to the same map */
    char text[4096];
    CHECK(sl_chanmap_format(&m, text, sizeof text) > 0);
    struct sl_chanmap m2;
    CHECK(sl_chanmap_parse(text, "again", &m2, &e) == 0);
    CHECK(m2.n == 2 && m2.ch[1].npoly == 3 && m2.ch[1].poly[2] == 0.25 && m2.ch[0].aref == 2);
}

static void refused(const char *text, const char *want)
{
    struct sl_chanmap m;
    struct sl_err e = {{0}};
    CHECK(sl_chanmap_parse(text, "map.ini", &m, &e) < 0);
    if (!strstr(e.msg, want))
        fprintf(stderr, "message '%s' lacks '%s'\n", e.msg, want);
    CHECK(strstr(e.msg, want) != NULL);
}

/* a double from random bits, finite (subnormals, extremes, signed zeros) */
static double any_double(uint64_t *x)
{
    for (;;) {
        *x ^= *x << 13, *x ^= *x >> 7, *x ^= *x << 17;
        double d;
        uint64_t u = *x;
        if (u % 5 == 0) /* a subnormal, often */
            u &= 0x800fffffffffffffull;
        memcpy(&d, &u, sizeof d);
        if (isfinite(d))
            return d;
    }
}

static int same(double a, double b)
{
    return !memcmp(&a, &b, sizeof a);
}

/* Every map the parser accepts comes back from sl_chanmap_format as the
 * same map, bit for bit: 64 channels, 63-byte names of every allowed byte,
 * 8-term polynomials of any double. */
static void round_trip(void)
{
    uint64_t x = 0x9e3779b97f4a7c15ull;
    for (int trial = 0; trial < 200; trial++) {
        struct sl_chanmap m = {.rate_hz = fabs(any_double(&x)) + 1, .n = SL_MAX_CHANNELS};
        for (size_t c = 0; c < m.n; c++) {
            struct sl_channel *q = &m.ch[c];
            *q = (struct sl_channel){.input = (int)c,
                                     .role = (enum sl_role)(c % SL_ROLE_COUNT),
                                     .unit = (enum sl_unit)(c % SL_UNIT_COUNT),
                                     .range = -1,
                                     .aref = SL_AREF_NONE,
                                     .scale = 1};
            size_t len = 63;
            for (size_t i = 0; i < len; i++) { /* printable and UTF-8 bytes, not []; */
                unsigned char b = (unsigned char)(0x21 + (x >> (i % 50)) % 0xde);
                if (b == '[' || b == ']' || b == ';' || b == 0x7f)
                    b = 'a';
                q->name[i] = (char)b;
            }
            q->name[0] = (char)('A' + c % 26), q->name[1] = (char)('A' + c / 26);
            q->name[len] = 0;
            if (c % 2) {
                q->npoly = SL_MAX_POLY;
                for (int k = 0; k < q->npoly; k++)
                    q->poly[k] = any_double(&x);
            } else {
                q->scale = any_double(&x);
                q->offset = any_double(&x);
            }
            if (c % 3 == 0)
                q->full_scale = fabs(any_double(&x)) + 1e-300;
            if (c % 4 == 0)
                q->range = (int)(c % 7), q->aref = (int)(c % 4);
        }
        char *text = sl_chanmap_format_alloc(&m);
        struct sl_chanmap back;
        struct sl_err e;
        int ok = text && sl_chanmap_parse(text, "formatted", &back, &e) == 0;
        if (!ok)
            fprintf(stderr, "round trip %d: %s\n", trial, text ? e.msg : "no text");
        CHECK(ok);
        for (size_t c = 0; ok && c < m.n; c++) {
            const struct sl_channel *a = &m.ch[c], *b = &back.ch[c];
            int eq = !strcmp(a->name, b->name) && a->input == b->input && a->role == b->role &&
                     a->unit == b->unit && a->npoly == b->npoly &&
                     same(a->full_scale, b->full_scale) && a->range == b->range &&
                     a->aref == b->aref;
            if (a->npoly)
                for (int k = 0; k < a->npoly; k++)
                    eq &= same(a->poly[k], b->poly[k]);
            else
                eq &= same(a->scale, b->scale) && same(a->offset, b->offset);
            if (!eq)
                fprintf(stderr, "round trip %d: channel %zu differs\n", trial, c);
            CHECK(eq);
        }
        CHECK(!ok || (back.n == m.n && same(back.rate_hz, m.rate_hz)));
        free(text);
    }
}

/* libinih's limits taken out: indentation, comments and lines of any
 * length, each line numbered as the file numbers it */
static void lines(void)
{
    struct sl_chanmap m, flat;
    struct sl_err e;
    const char *plain = "[channel a]\ninput = 0\nrole = lvdt\nunit = in\nscale = 0.001\n";
    CHECK(sl_chanmap_parse(plain, "plain", &flat, &e) == 0);
    CHECK(sl_chanmap_parse("  [channel a]\n    input = 0\n\trole = lvdt\n    unit = in\n    "
                           "scale = 0.001\n",
                           "indented", &m, &e) == 0);
    CHECK(m.n == 1 && m.ch[0].input == 0 && m.ch[0].unit == SL_UNIT_IN && m.ch[0].scale == 0.001);
    /* a comment longer than libinih's line, ending in what looks like a key */
    char text[2048] = "[channel a]\ninput = 0\nrole = lvdt\nunit = in\n; ";
    for (int i = 0; i < 300; i++)
        strcat(text, "x");
    strcat(text, " full_scale = 0.01\n");
    CHECK(sl_chanmap_parse(text, "comment", &m, &e) == 0 && m.ch[0].full_scale == 0);
    /* a long key line is read whole; a long line that is not one is refused at its line */
    char longpoly[1024] = "[channel a]\ninput = 0\nrole = lvdt\nunit = in\npoly = ";
    for (int k = 0; k < 8; k++)
        strcat(longpoly, k ? ",-2.2250738585072014e-308" : "-2.2250738585072014e-308");
    strcat(longpoly, "   ; a comment\n");
    CHECK(sl_chanmap_parse(longpoly, "poly", &m, &e) == 0 && m.ch[0].npoly == 8 &&
          m.ch[0].poly[7] == -2.2250738585072014e-308);
    char tail[1024] = "[channel a]\ninput = 0\nrole = lvdt\nunit = in\n\n";
    for (int i = 0; i < 250; i++)
        strcat(tail, "y");
    strcat(tail, "\n");
    CHECK(sl_chanmap_parse(tail, "tail", &m, &e) < 0 &&
          strstr(e.msg, "tail:6: not a valid INI line"));
    /* the subnormal a map may hold, and what %.17g makes of it */
    CHECK(sl_chanmap_parse("[channel a]\ninput = 0\nrole = lvdt\nunit = in\npoly = 0x1p-1074,"
                           "0.0001\n",
                           "sub", &m, &e) == 0 &&
          m.ch[0].poly[0] == 0x1p-1074);
    CHECK(sl_chanmap_parse(
              "[channel a]\ninput = 0\nrole = lvdt\nunit = in\npoly = 4.9406564584124654e-324\n",
              "sub", &m, &e) == 0 &&
          m.ch[0].poly[0] == 0x1p-1074);
    refused("[channel a]\ninput = 0\nrole = lvdt\nunit = in\nscale = 1e999\n",
            "'1e999' is not a number");
    refused("[channel a;b]\ninput = 0\nrole = lvdt\nunit = in\n", "channel name 'a;b': it holds");
}

/* The bounds the parser promises, each at its edge: an input is a whole
 * number >= 0 (-1 would make replay read before its buffer), a rate and a
 * full scale are > 0 (0 refused, the least positive double accepted). */
static void bounds(void)
{
    struct sl_chanmap m;
    struct sl_err e;
    refused("[channel a]\ninput = -1\nrole = lvdt\nunit = m\n",
            "map.ini:2: key 'input': '-1' is not a whole number >= 0");
    CHECK(sl_chanmap_parse("[channel a]\ninput = 0\nrole = lvdt\nunit = m\n", "m", &m, &e) == 0 &&
          m.ch[0].input == 0);
    refused("[channel a]\ninput = 0\nrole = lvdt\nunit = m\nrange = -1\n",
            "map.ini:5: key 'range': '-1' is not a whole number >= 0");
    refused("[acquisition]\nrate = 0\n[channel a]\ninput = 0\nrole = lvdt\nunit = m\n",
            "map.ini:2: key 'rate': the rate must be > 0 (got 0)");
    CHECK(sl_chanmap_parse("[acquisition]\nrate = 5e-324\n[channel a]\ninput = 0\nrole = lvdt\n"
                           "unit = m\n",
                           "m", &m, &e) == 0 &&
          m.rate_hz == 0x1p-1074);
    refused("[channel a]\ninput = 0\nrole = lvdt\nunit = m\nfull_scale = 0\n",
            "map.ini:5: key 'full_scale': must be > 0 (got 0)");
    CHECK(sl_chanmap_parse("[channel a]\ninput = 0\nrole = lvdt\nunit = m\nfull_scale = 5e-324\n",
                           "m", &m, &e) == 0 &&
          m.ch[0].full_scale == 0x1p-1074);
}

/* escape.h's promise, byte for byte: a space at either end (and only
 * there), '%', ';', '#' and control bytes as %XX; and what the run's
 * metadata keeps reads back exactly, edges and all */
static void escapes(void)
{
    static const struct {
        const char *in, *out;
    } t[] = {{" a b ", "%20a b%20"},      {"a ", "a%20"}, {" ", "%20"}, {"x;y#z%", "x%3By%23z%25"},
             {"l\n\t\x7f", "l%0A%09%7F"}, {"", ""}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        char *e = sl_escape(t[i].in);
        CHECK(e && !strcmp(e, t[i].out));
        if (e && strcmp(e, t[i].out))
            fprintf(stderr, "escape '%s': '%s', want '%s'\n", t[i].in, e, t[i].out);
        sl_unescape(e);
        CHECK(e && !strcmp(e, t[i].in));
        free(e);
    }
    struct sl_run_meta meta = {.store = "s",
                               .driver = "sim:x ",
                               .label = " lab ",
                               .record_name = "kobe ; 1 ",
                               .rate_hz = 100,
                               .rep = -1};
    char *ini = sl_runmeta_format(&meta);
    char *label = sl_runmeta_text(ini, "label"), *name = sl_runmeta_text(ini, "record_name");
    char *drv = sl_runmeta_text(ini, "driver");
    CHECK(label && !strcmp(label, " lab ") && name && !strcmp(name, "kobe ; 1 "));
    CHECK(drv && !strcmp(drv, "sim:x "));
    free(label), free(name), free(drv);
    /* the stream's lines: each file channel's driver input as the driver had it */
    static const double phys[2][4] = {{0, 1, 0, 0}, {0.5, 2, 0, 0}};
    static const double origin[2] = {0, 0};
    static const int input[2] = {3, 1};
    struct sl_run_stream rs = {.bits = 16,
                               .driver_lines = "",
                               .nchan = 2,
                               .phys = phys,
                               .origin = origin,
                               .driver_input = input};
    char *full = sl_runmeta_append_stream(ini, &rs), v[32];
    CHECK(full && sl_runmeta_get(full, "driver_input0", v, sizeof v) == 0 && !strcmp(v, "3"));
    CHECK(full && sl_runmeta_get(full, "driver_input1", v, sizeof v) == 0 && !strcmp(v, "1"));
    double p[4], o;
    struct sl_err e;
    CHECK(full && sl_runmeta_phys(full, 1, p, &o, &e) == 0 && p[0] == 0.5 && p[1] == 2);
    free(full);
    free(ini);
}

int main(void)
{
    bounds();
    escapes();
    parses();
    round_trip();
    lines();
    const char *ch0 = "[channel a]\ninput = 0\nrole = table_h\nunit = g\n";
    char buf[1024];
    refused("[channel a]\ninput = 0\nrole = table_h\nunit = g\ncolour = red\n",
            "map.ini:5: unknown key 'colour' in [channel a]");
    refused("[channel a]\ninput = 0\nrole = table_x\nunit = g\n",
            "map.ini:3: key 'role': unknown role 'table_x'");
    refused("[channel a]\ninput = 0\nrole = lvdt\nunit = furlong\n",
            "map.ini:4: key 'unit': unknown unit 'furlong'");
    snprintf(buf, sizeof buf, "%s[channel a]\ninput = 1\nrole = lvdt\nunit = m\n", ch0);
    refused(buf, "map.ini:5: duplicate channel 'a'");
    snprintf(buf, sizeof buf, "%s[channel b]\ninput = 0\nrole = lvdt\nunit = m\n", ch0);
    refused(buf, "map.ini:6: key 'input': input 0 is already channel 'a'");
    refused("[channel a]\ninput = 0\nunit = g\n", "map.ini:1: [channel a] lacks the required "
                                                  "key 'role'");
    refused("[channel a]\nrole = lvdt\nunit = g\n", "lacks the required key 'input'");
    refused("[channel a]\ninput = 0\nrole = lvdt\n", "lacks the required key 'unit'");
    refused("[channel a]\ninput = zero\nrole = lvdt\nunit = m\n",
            "map.ini:2: key 'input': 'zero' is not a number");
    refused("[channel a]\ninput = 0\nrole = lvdt\nunit = m\nscale = 1.0x\n",
            "map.ini:5: key 'scale': '1.0x' is not a number");
    refused("[channel a]\ninput = 0\nrole = lvdt\nunit = m\npoly = 1,two\n",
            "map.ini:5: key 'poly': 'two' is not a number");
    refused("[channel a]\ninput = 0\nrole = lvdt\nunit = m\nscale = 2\npoly = 0,1\n",
            "'poly' replaces 'scale' and 'offset'");
    refused("[channel a]\ninput = 1.5\nrole = lvdt\nunit = m\n", "not a whole number");
    refused("[acquisition]\nrate = -5\n[channel a]\ninput = 0\nrole = lvdt\nunit = m\n",
            "map.ini:2: key 'rate': the rate must be > 0");
    refused("[acquisition]\nspeed = 5\n", "map.ini:2: unknown key 'speed' in [acquisition]");
    refused("[channels a]\ninput = 0\n", "map.ini:2: unknown section [channels a]");
    refused("[channel a]\ninput = 0\ninput = 1\nrole = lvdt\nunit = m\n",
            "map.ini:3: key 'input' given twice");
    refused("[acquisition]\nrate = 100\n", "map.ini: no [channel NAME] sections");
    refused("[channel a\ninput = 0\n", "map.ini:1: not a valid section header");
    struct sl_chanmap m;
    struct sl_err e;
    CHECK(sl_chanmap_load("/nonexistent/map.ini", &m, &e) < 0 &&
          strstr(e.msg, "/nonexistent/map.ini: cannot open"));
    return check_done("test_chanmap");
}
