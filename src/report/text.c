/* text.c — strings from the user as shakelab prints them (see text.h). */
#include "text.h"

#include <string.h>

void sl_csv_text(FILE *out, const char *s)
{
    if (!s)
        return;
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, out);
        return;
    }
    putc('"', out);
    for (; *s; s++) {
        if (*s == '"')
            putc('"', out);
        putc(*s, out);
    }
    putc('"', out);
}

const char *sl_text_shown(const char *s, char *buf, size_t len)
{
    size_t i = 0;
    for (; s && s[i] && i + 1 < len; i++)
        buf[i] = (unsigned char)s[i] < 0x20 || s[i] == 0x7f ? '?' : s[i];
    if (len)
        buf[i] = 0;
    return buf;
}

const char *sl_flag_meaning(const char *flag, char *buf, size_t len)
{
    static const struct {
        const char *flag, *says;
    } m[] = {
        {"clipped", "%s reached the map's full_scale: its peaks are cut, and the run does not "
                    "count"},
        {"saturated", "%s reached the converter's end codes: its peak is no measurement, "
                      "the numbers that depend on it are left empty, and the run does not "
                      "count"},
        {"flat", "%s never changed: is it connected?"},
        {"spike", "%s jumped by more than a quarter of its range from one sample to the next"},
        {"nonfinite", "%s has samples that are not numbers: the run does not count"},
        {"noisy_pre", "%s was noisy before the motion started (rms above the limit)"},
        {"lvdt_stroke", "the LVDT reached the end of its stroke: the run does not count"},
        {"hpga_off_target", "the achieved HPGA is more than 10 %% from the target: the run "
                            "does not count (compare --include-flagged)"},
        {"hpga_implausible", "the table's peak is above 2.5 g, more than any shaking table "
                             "gives: is the channel map's unit m/s2 read as g? The run does not "
                             "count"},
        {"k_off_target", "the achieved k is more than 0.05 from the target: the run does not "
                         "count (compare --include-flagged)"},
        {"markers_disagree", "the permanent markers and the LVDT's residual differ by more "
                             "than 10 %%"},
        {"no_table_h", "there is no table_h channel: no HPGA"},
        {"no_table_v", "there is no table_v channel: no VPGA and no k"},
        {"no_lvdt", "there is no LVDT channel: no sliding, and the run does not count"},
        {"no_block_h", "there is no block_h channel: no acceleration at the peak and no mu_d"},
        {"lvdt_accel_disagree", "the LVDT's travel and the double integral of the block's "
                                "acceleration relative to the table's differ by more than 25 %% "
                                "over the slides: is a scale in the channel map wrong?"},
        {"mu_d_unidentified", "the block did not slide long enough to identify mu_d"},
        {"spectrum_off_target", "the achieved table motion's 5 %%-damped spectrum differs from "
                                "its input's, scaled to the target HPGA, by more than 20 %% "
                                "somewhere over 0.1-2 s: the table did not play its drive"},
        {"below_noise", "%s's peak is less than three times its pre-event noise peak: it "
                        "measured noise"},
        {"model_jump", "the measured vertical lifts the block off the floor at some instant "
                       "(g + vertical < 0): the sliding model does not hold there, and the "
                       "run has no model"},
    };
    const char *colon = strchr(flag, ':');
    size_t n = colon ? (size_t)(colon - flag) : strlen(flag);
    for (size_t i = 0; i < sizeof m / sizeof m[0]; i++)
        if (strlen(m[i].flag) == n && !strncmp(m[i].flag, flag, n)) {
            char ch[80];
            snprintf(ch, sizeof ch, "channel %s", colon ? colon + 1 : "?");
            snprintf(buf, len, m[i].says, ch);
            return buf;
        }
    snprintf(buf, len, "(a flag this shakelab does not know)");
    return buf;
}
