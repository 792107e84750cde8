/* config.h — shakelab's settings file: an INI file (read through ini.h) of
 * the defaults a lab would otherwise give on every command line.
 *
 *     [store]
 *     path = lab.db        ; the store (--db, $SHAKELAB_DB)
 *     [lab]
 *     surface = steel      ; the default surface ($SHAKELAB_SURFACE)
 *     out_dir = runs       ; the folder for run files ($SHAKELAB_OUT_DIR)
 *
 * Every key is optional. A key or a section this module does not know, a
 * key outside any section, a key given twice, an empty value and a line that
 * is neither "[section]" nor "key = value" are refused, the message naming
 * the file and the line. A value "~" or starting "~/" is under the home
 * folder given; any other value is kept as written (a relative path is
 * relative to the folder a command runs in, as on the command line).
 *
 * Pure: text in, values out; it reads no file and no environment, and the
 * same text always gives the same values or the same message. */
#ifndef SL_CONFIG_H
#define SL_CONFIG_H

#include "model/err.h"

enum sl_config_key { SL_CONFIG_STORE_PATH, SL_CONFIG_SURFACE, SL_CONFIG_OUT_DIR, SL_CONFIG_NKEYS };

struct sl_config {
    char *value[SL_CONFIG_NKEYS]; /* NULL: not in the file */
    int line[SL_CONFIG_NKEYS];    /* the line it was on */
};

/* a key's section and name: "store", "path" */
const char *sl_config_section(enum sl_config_key k);
const char *sl_config_name(enum sl_config_key k);

/* The settings in text, the contents of the file called file (for the
 * messages); home: the home folder for "~/", NULL when there is none (a "~"
 * is then refused). 0, or -1 with *c empty and err saying
 * "FILE:LINE: what is wrong". */
int sl_config_parse(const char *text, const char *file, const char *home, struct sl_config *c,
                    struct sl_err *err);
/* the values freed, *c empty */
void sl_config_free(struct sl_config *c);

#endif
