/* hash.h — SHA-256 of a file, from GNU Nettle (never by hand). */
#ifndef SL_HASH_H
#define SL_HASH_H

struct sl_err;

/* hex: 65 bytes */
int sl_sha256_file(const char *path, char *hex, struct sl_err *err);

#endif
