/* page.c — what the report's pages share (see page.h). */
#include "page.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model/err.h"

void sl_page_esc(FILE *o, const char *s)
{
    for (; s && *s; s++)
        if (*s == '<')
            fputs("&lt;", o);
        else if (*s == '>')
            fputs("&gt;", o);
        else if (*s == '&')
            fputs("&amp;", o);
        else if (*s == '"')
            fputs("&quot;", o);
        else
            fputc(*s, o);
}

/* an SVG's text with every id it defines and every reference to one
 * (id="X", url(#X), href="#X") given the figure's prefix fN-, so that the
 * page's inlined figures share no id: PLplot names its clip paths
 * text-clipping0... in every file, and a page that repeats them sends every
 * figure's labels to the first figure's clip */
static void svg_ids(FILE *o, const char *svg, int n)
{
    static const char *const refs[] = {"id=\"", "url(#", "href=\"#"};
    const char *p = svg, *done = svg; /* p: where to look; done: written up to */
    while ((p = strpbrk(p, "iuh"))) { /* each reference starts with one of these */
        size_t hit = 0;
        for (size_t r = 0; r < sizeof refs / sizeof *refs && !hit; r++)
            if (!strncmp(p, refs[r], strlen(refs[r])))
                hit = strlen(refs[r]);
        if (!hit) {
            p++;
            continue;
        }
        fwrite(done, 1, (size_t)(p - done) + hit, o);
        fprintf(o, "f%d-", n);
        p = done = p + hit;
    }
    fputs(done, o);
}

/* the SVG file inline, from its <svg ...> on, as figure n */
int sl_page_svg(FILE *o, const char *path, const char *caption, int n)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = len >= 0 ? malloc((size_t)len + 1) : NULL;
    size_t got = b ? fread(b, 1, (size_t)len, f) : 0;
    fclose(f);
    unlink(path);
    if (!b)
        return -1;
    b[got] = 0;
    char *svg = strstr(b, "<svg");
    fputs("<figure>", o);
    svg_ids(o, svg ? svg : "", n);
    fprintf(o, "<figcaption>");
    sl_page_esc(o, caption);
    fprintf(o, "</figcaption></figure>\n");
    free(b);
    return svg ? 0 : -1;
}

/* a temporary file beside path, with the permissions a new file gets */
static FILE *temp_beside(const char *path, char **tmp_path)
{
    size_t len = strlen(path);
    char *t = malloc(len + 16);
    if (!t)
        return NULL;
    snprintf(t, len + 16, "%s.XXXXXX", path);
    int fd = mkstemp(t);
    if (fd < 0) {
        free(t);
        return NULL;
    }
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        unlink(t);
        free(t);
        return NULL;
    }
    *tmp_path = t;
    return f;
}

int sl_page_write(const char *path, sl_page_body body, const void *ctx, struct sl_err *err)
{
    char tmp[] = "/tmp/shakelab-page-XXXXXX";
    if (!mkdtemp(tmp))
        return sl_err_set(err, "cannot make a temporary folder: %s", strerror(errno));
    char *part = NULL;
    FILE *o = temp_beside(path, &part);
    if (!o) {
        int e = errno;
        rmdir(tmp);
        return sl_err_set(err, "%s: cannot write: %s", path, strerror(e));
    }
    int rc = body(o, ctx, tmp, err);
    if (fclose(o) != 0 && rc == 0)
        rc = sl_err_set(err, "%s: write failed: %s", path, strerror(errno));
    rmdir(tmp);
    if (rc == 0 && rename(part, path) != 0)
        rc = sl_err_set(err, "%s: cannot write: %s", path, strerror(errno));
    if (rc < 0)
        unlink(part);
    free(part);
    return rc;
}
