/* trigger.h — when a run starts and ends.
 *
 * A run starts on the operator's word (manual, the default), on a level of
 * one of its channels, on a digital line of the board polled at each scan
 * (dio:SUBDEV/LINE: the trigger is the first scan read with the line high),
 * or on the board's own external start line (ext:LINE: the board begins
 * its scans there, so no frame comes before it).
 * A level is judged on the channel's value in its map unit, after the mean
 * of the frames held before it (its pre-event offset) is taken off, once
 * settle_s seconds are held:
 *   CH>L           |x| > L
 *   rising:CH>L    x crosses L upward (the frame before <= L, this one > L)
 *   falling:CH<L   x crosses L downward
 * CH is a channel's name or a role; L a number with the channel's unit or
 * another of its dimension (0.02g, 0.196m/s2, 5mm), or none. The last
 * pre_s seconds before the trigger are kept; the run then lasts post_s
 * seconds from the trigger frame (0: no fixed length), or ends once the
 * trigger channel has stayed within quiet_level of its offset for quiet_s
 * seconds, and never lasts longer than the maximum (acq.h). */
#ifndef SL_TRIGGER_H
#define SL_TRIGGER_H

#include <stddef.h>

#include "formats/chanmap.h"

struct sl_err;

enum sl_trigger_kind { SL_TRIGGER_MANUAL, SL_TRIGGER_LEVEL, SL_TRIGGER_DIO, SL_TRIGGER_EXT };
enum sl_trigger_edge { SL_EDGE_ABOVE, SL_EDGE_RISING, SL_EDGE_FALLING };

struct sl_trigger {
    enum sl_trigger_kind kind;
    size_t chan; /* the map's channel (a level) */
    enum sl_trigger_edge edge;
    double level;         /* in the channel's unit */
    int subdev, line;     /* a digital line; ext: line only */
    double pre_s, post_s; /* post_s 0: no fixed length */
    double settle_s;      /* a level is judged once this much is held (0: from the
                             second frame), so that its offset is a mean over it */
    double quiet_s;       /* 0: no stop on quiet */
    double quiet_level;   /* in the channel's unit */
    char text[160];       /* the condition, as stored with the run */
};

/* The condition spec ("manual", "dio:0/3", "table_h>0.02g", ...) for map:
 * -1 with the reason naming the channel or the part that is wrong. The
 * lengths are set apart (sl_trigger_lengths). */
int sl_trigger_parse(const char *spec, const struct sl_chanmap *map, struct sl_trigger *t,
                     struct sl_err *err);
/* A level ("0.01g", "0.01") in channel ch's unit: -1 when it is not a number
 * or its unit is of another dimension. */
int sl_trigger_level(const char *text, const struct sl_channel *ch, double *v, struct sl_err *err);

#endif
