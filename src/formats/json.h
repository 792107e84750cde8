/* json.h — JSON (RFC 8259) written as a stream: objects and arrays nested,
 * the commas between members put in, strings escaped (control characters
 * as \u00XX, '"' and '\\' escaped, UTF-8 passed through), numbers to 17
 * significant digits so that they read back to the same double, and a
 * non-finite number written null (JSON has no NaN). */
#ifndef SL_JSON_H
#define SL_JSON_H

#include <stdint.h>
#include <stdio.h>

enum { SL_JSON_DEPTH = 16 };

struct sl_json {
    FILE *o;
    int depth;
    int members[SL_JSON_DEPTH]; /* how many each open level holds so far */
    char close[SL_JSON_DEPTH];  /* and the bracket that closes it */
};

void sl_json_start(struct sl_json *j, FILE *o);
/* key: the member's name inside an object, NULL inside an array (or at
 * the top) */
void sl_json_object(struct sl_json *j, const char *key);
void sl_json_array(struct sl_json *j, const char *key);
void sl_json_end(struct sl_json *j); /* the innermost object or array */
void sl_json_str(struct sl_json *j, const char *key, const char *s); /* NULL: null */
void sl_json_num(struct sl_json *j, const char *key, double v);
void sl_json_int(struct sl_json *j, const char *key, int64_t v);
void sl_json_bool(struct sl_json *j, const char *key, int v);
/* the document ended with a newline; 0, or -1 when a level is still open */
int sl_json_finish(struct sl_json *j);

#endif
