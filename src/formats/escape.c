/* escape.c — text values that read back as written (see escape.h). */
#include "escape.h"

#include <stdlib.h>
#include <string.h>

char *sl_escape(const char *s)
{
    size_t n = s ? strlen(s) : 0;
    char *o = malloc(3 * n + 1), *p = o;
    if (!o)
        return NULL;
    static const char hex[] = "0123456789ABCDEF";
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        int edge = c == ' ' && (i == 0 || i + 1 == n);
        if (c < 0x20 || c == 0x7f || c == '%' || c == ';' || c == '#' || edge) {
            *p++ = '%';
            *p++ = hex[c >> 4];
            *p++ = hex[c & 15];
        } else {
            *p++ = (char)c;
        }
    }
    *p = 0;
    return o;
}

static int hexval(char c)
{
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
                                  : -1;
}

void sl_unescape(char *s)
{
    char *o = s;
    for (const char *i = s; *i; i++) {
        int h, l;
        if (*i == '%' && (h = hexval(i[1])) >= 0 && (l = hexval(i[2])) >= 0) {
            *o++ = (char)(h * 16 + l);
            i += 2;
        } else {
            *o++ = *i;
        }
    }
    *o = 0;
}
