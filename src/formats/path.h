/* path.h — file paths put together, the one way shakelab does it. */
#ifndef SL_PATH_H
#define SL_PATH_H

/* "dir/name" (malloc'd; NULL out of memory) */
char *sl_path_join(const char *dir, const char *name);

#endif
