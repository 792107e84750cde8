/* drivers.c — the static driver table, picked by URI prefix (libiio's way). */
#include <string.h>

#include "drivers/driver.h"

extern const struct sl_driver sl_driver_sim;
extern const struct sl_driver sl_driver_replay;
#ifdef SL_HAVE_COMEDI
extern const struct sl_driver sl_driver_comedi;
#endif

static const struct sl_driver *const table[] = {
#ifdef SL_HAVE_COMEDI
    &sl_driver_comedi,
#endif
    &sl_driver_replay,
    &sl_driver_sim,
    NULL,
};

const struct sl_driver *const *sl_drivers(void)
{
    return table;
}

const struct sl_driver *sl_driver_find(const char *uri, const char **options)
{
    const char *colon = strchr(uri, ':');
    size_t len = colon ? (size_t)(colon - uri) : strlen(uri);
    for (const struct sl_driver *const *d = table; *d; d++)
        if (strlen((*d)->prefix) == len && !strncmp((*d)->prefix, uri, len)) {
            if (options)
                *options = colon ? colon + 1 : "";
            return *d;
        }
    return NULL;
}

int sl_driver_input(const char *uri, struct sl_drive_input *in, struct sl_err *err)
{
    const char *options;
    const struct sl_driver *d = sl_driver_find(uri, &options);
    return d && d->input ? d->input(options, in, err) : 0;
}
