/* chanmap.h — the channel map: which driver channel is which sensor, and how
 * its raw value becomes a quantity (INI, parsed with Debian's libinih).
 *
 *   [acquisition]
 *   rate = 100              ; samples/s per channel
 *   [channel table_h]       ; the section name is the channel's name
 *   input = 0               ; driver channel (file channel for replay), from 0
 *   role = table_h          ; table_h|table_v|block_h|block_v|floor_h|floor_v|lvdt|other
 *   unit = g                ; g | m/s2 | in | mm | m | V
 *   scale = 1.0             ; value in unit = offset + scale * raw
 *   offset = 0.0
 *   full_scale = 2.0        ; optional, in unit: for clipping flags
 *   range = 0               ; optional, comedi range index
 *   aref = diff             ; optional, comedi: ground | common | diff | other
 *   poly = 0.0,1.0,0.0      ; optional: raw-to-unit polynomial, replaces scale/offset
 *
 * Required per channel: input, role, unit. Any error names the file, the line
 * and the key: unknown section, key or role, duplicate channel or input,
 * missing required key, a number that does not parse. */
#ifndef SL_CHANMAP_H
#define SL_CHANMAP_H

#include <stddef.h>
#include <stdint.h>

struct sl_err;

enum sl_role {
    SL_ROLE_TABLE_H,
    SL_ROLE_TABLE_V,
    SL_ROLE_BLOCK_H,
    SL_ROLE_BLOCK_V,
    SL_ROLE_FLOOR_H,
    SL_ROLE_FLOOR_V,
    SL_ROLE_LVDT,
    /* the table controller's drive signal as it outputs it, and its own
     * measure of the table (displacement or acceleration: the unit says) */
    SL_ROLE_COMMAND_H,
    SL_ROLE_COMMAND_V,
    SL_ROLE_FEEDBACK_H,
    SL_ROLE_FEEDBACK_V,
    SL_ROLE_OTHER,
    SL_ROLE_COUNT
};
enum sl_unit {
    SL_UNIT_G,
    SL_UNIT_MS2,
    SL_UNIT_IN,
    SL_UNIT_MM,
    SL_UNIT_M,
    SL_UNIT_V,
    SL_UNIT_COUNT
};
enum sl_aref { SL_AREF_NONE = -1, SL_AREF_GROUND, SL_AREF_COMMON, SL_AREF_DIFF, SL_AREF_OTHER };

#define SL_MAX_CHANNELS 64
#define SL_MAX_POLY 8

struct sl_channel {
    char name[64];
    int input;
    enum sl_role role;
    enum sl_unit unit;
    double scale, offset;
    int npoly;                /* 0: scale and offset */
    double poly[SL_MAX_POLY]; /* c0 + c1 raw + c2 raw^2 ... */
    double full_scale;        /* in unit; 0 if not given */
    int range;                /* -1 if not given */
    int aref;                 /* enum sl_aref */
    int line;                 /* where the section starts */
};

struct sl_chanmap {
    double rate_hz; /* 0 if not given */
    size_t n;
    struct sl_channel ch[SL_MAX_CHANNELS];
};

int sl_chanmap_load(const char *path, struct sl_chanmap *m, struct sl_err *err);
/* The same from text (a map stored in a channel file); name for messages. */
int sl_chanmap_parse(const char *text, const char *name, struct sl_chanmap *m, struct sl_err *err);

const char *sl_role_name(enum sl_role r);
/* a controller's channel (command_*, feedback_*) */
int sl_role_is_controller(enum sl_role r);
/* the unit is a length (in, mm, m) */
int sl_unit_is_length(enum sl_unit u);
const char *sl_unit_name(enum sl_unit u);
const char *sl_aref_name(int a);
int sl_role_is_accel(enum sl_role r);

/* raw -> value in the channel's unit (calibration) */
double sl_chan_value(const struct sl_channel *c, double raw);
/* value in unit -> SI (m/s² for accelerations, m for lengths, V) and back */
double sl_unit_to_si(enum sl_unit u, double v);
double sl_unit_from_si(enum sl_unit u, double si);

/* A stored sample of one channel -> SI: the driver's physical polynomial
 * phys(x) = sum_k p[k] (x - origin)^k (identity for replay and sim), then
 * the map's calibration, then the unit; one linear map si = A + B x when
 * every step is linear. Recording and reduction convert through this. */
struct sl_si_conv {
    const struct sl_channel *q;
    double p[4], origin;
    int linear;
    double A, B;
    int32_t code_lo, code_hi; /* the converter's end codes (lo == hi: not known) */
};
void sl_si_conv_init(struct sl_si_conv *k, const struct sl_channel *q, const double p[4],
                     double origin);
/* the converter's end codes of integer samples (sl_si_conv_init: none) */
void sl_si_conv_codes(struct sl_si_conv *k, int32_t lo, int32_t hi);
/* n samples, stride apart, from int32_t (is_int) or double raw samples */
void sl_si_conv_apply(const struct sl_si_conv *k, const void *raw, int is_int, size_t stride,
                      size_t n, double *out);

/* The map as INI text again (what the store and channel files keep):
 * into buf (the length, or -1 when it does not fit), or malloc'd (NULL out
 * of memory). */
int sl_chanmap_format(const struct sl_chanmap *m, char *buf, size_t len);
char *sl_chanmap_format_alloc(const struct sl_chanmap *m);

/* What a run file's comment says of its channels (channel file's
 * SF_STR_COMMENT, a LIST/INFO ICMT chunk that soxi and Python's soundfile
 * show), so that a reader without shakelab gets physical units: for file
 * channel c (from 0) of the map, stored as x (an integer of the file's
 * width, or the float stored), "NAME (ROLE): UNIT = a + b x" through the
 * driver's physical polynomial phys[c] about origin[c] and the map's
 * calibration, or where that is not linear, that it is the map's
 * polynomial of the slmp chunk (malloc'd; NULL out of memory). */
char *sl_chanmap_comment(const struct sl_chanmap *m, const double (*phys)[4], const double *origin);

#endif
