/* test_chanmap.c — the channel map format of the DAQ issue, and every error
 * it promises to name (file, line, key). */
#include <string.h>

#include "check.h"
#include "formats/chanmap.h"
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

int main(void)
{
    parses();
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
