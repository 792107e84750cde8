/* test_record.c — record files: the three layouts, every malformed case
 * refused with file and line, and a real record (SLAMMER's Cape Mendocino
 * PET-000) solved against an independent fine-step integration. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "formats/record.h"
#include "model/err.h"
#include "model/solver.h"
#include "model/units.h"
#include "oracles.h"

static char dir[] = "/tmp/sl_record_XXXXXX";

static const char *write_file(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

static void good(void)
{
    struct sl_record r;
    struct sl_err e;
    const char *p = write_file("a.at2", "PEER STRONG MOTION DATABASE RECORD\n"
                                        "TEST 1999, STATION, 000\n"
                                        "ACCELERATION TIME SERIES IN UNITS OF G\n"
                                        "NPTS=    7, DT=   .0200 SEC\n"
                                        "  .1000000E-01  -.2000000E-01   .5E-1 0.0 1\n"
                                        " -1.0 2.5E-3\n");
    CHECK(sl_record_read(p, -1, "g", &r, &e) == 0);
    CHECK(r.n == 7 && !strcmp(r.format, "at2"));
    CHECK_REL(r.dt_s, 0.02, 1e-15);
    CHECK_REL(r.acc_ms2[1], -0.02 * SL_G, 1e-15);
    CHECK_REL(r.acc_ms2[6], 2.5e-3 * SL_G, 1e-15);
    sl_record_free(&r);
    p = write_file("b.txt", "0.01\n-0.02\n\n# a comment\n0.03\n");
    CHECK(sl_record_read(p, 0.005, "m/s2", &r, &e) == 0);
    CHECK(r.n == 3 && r.acc_ms2[2] == 0.03 && r.dt_s == 0.005);
    sl_record_free(&r);
    p = write_file("c.csv", "# t, a\n0.00, 0.1\n0.01, 0.2\n0.02,0.3\n0.03 0.4\n");
    CHECK(sl_record_read(p, -1, "g", &r, &e) == 0);
    CHECK(r.n == 4 && !strcmp(r.format, "time-acc"));
    CHECK_REL(r.dt_s, 0.01, 1e-12);
    sl_record_free(&r);
}

static void bad(const char *name, const char *text, double dt, const char *want)
{
    struct sl_record r;
    struct sl_err e = {{0}};
    const char *p = write_file(name, text);
    CHECK(sl_record_read(p, dt, "g", &r, &e) < 0);
    if (!strstr(e.msg, want))
        fprintf(stderr, "%s: message '%s' lacks '%s'\n", name, e.msg, want);
    CHECK(strstr(e.msg, want) != NULL);
    CHECK(strstr(e.msg, name) != NULL);
}

static void malformed(void)
{
    const char *hdr = "T\nE\nACCELERATION TIME SERIES IN UNITS OF G\n";
    char buf[512];
    snprintf(buf, sizeof buf, "%sNPTS=  -3, DT= .01 SEC\n1 2 3\n", hdr);
    bad("npts.at2", buf, -1, "npts.at2:4: AT2 header: NPTS");
    snprintf(buf, sizeof buf, "%sNPTS=  x, DT= .01 SEC\n1 2 3\n", hdr);
    bad("npts2.at2", buf, -1, ":4: AT2 header: NPTS");
    snprintf(buf, sizeof buf, "%sNPTS=  3, DT= 0 SEC\n1 2 3\n", hdr);
    bad("dt.at2", buf, -1, ":4: AT2 header: DT");
    snprintf(buf, sizeof buf, "%sNPTS=  5, DT= .01 SEC\n1 2 3\n", hdr);
    bad("trunc.at2", buf, -1, "truncated: NPTS says 5 values, found 3");
    snprintf(buf, sizeof buf, "%sNPTS=  3, DT= .01 SEC\n1 2 3\n4\n", hdr);
    bad("long.at2", buf, -1, "too long");
    snprintf(buf, sizeof buf, "%sNPTS=  3, DT= .01 SEC\n1 2\nabc\n", hdr);
    bad("nan.at2", buf, -1, "nan.at2:6: 'abc' is not a number");
    bad("empty.txt", "", 0.01, "no samples");
    bad("blank.txt", "\n\n# only comments\n", 0.01, "no samples");
    bad("nodt.txt", "0.1\n0.2\n", -1, "the time step must be given");
    bad("word.txt", "0.1\n0.2\n1.5e\n", 0.01, "word.txt:3: '1.5e' is not a number");
    bad("cols.txt", "0 0.1\n0.01 0.2 0.3\n", -1, "cols.txt:2: expected 2 fields, found 3");
    bad("nonuni.txt", "0 0.1\n0.01 0.2\n0.03 0.3\n", -1, "nonuni.txt:3: the time step");
    bad("back.txt", "0.01 0.1\n0.0 0.2\n", -1, "back.txt:2: time does not increase");
    bad("one.txt", "0.1\n", 0.01, "at least 2 samples");
    bad("inf.txt", "0.1\ninf\n", 0.01, "inf.txt:2");
    bad("dtmix.csv", "0 0.1\n0.01 0.2\n", 0.02, "disagrees");
    /* the edges: a time 0.5 % of a step off its place is refused, 0.05 %
     * (what 4 printed digits of 0.01 s make of a step) read as uniform; a
     * --dt 0.1 % off the file's refused, 1e-9 s off (a decimal's rounding)
     * taken */
    bad("jitter.txt", "0 0.1\n0.01 0.2\n0.02005 0.3\n", -1, "jitter.txt:3: the time step");
    bad("dt01.txt", "0 0.1\n0.01 0.2\n0.02 0.3\n", 0.01001, "disagrees with the file's");
    struct sl_record r;
    struct sl_err e;
    CHECK(sl_record_read("/nonexistent/x.at2", -1, "g", &r, &e) < 0 &&
          strstr(e.msg, "/nonexistent/x.at2: cannot open"));
    CHECK(sl_record_read(write_file("u.txt", "1\n2\n"), 0.01, "furlong", &r, &e) < 0);
    CHECK(sl_record_read(write_file("near.txt", "0 0.1\n0.01 0.2\n0.020005 0.3\n"), -1, "g", &r,
                         &e) == 0 &&
          r.n == 3 && r.dt_s == 0.01);
    sl_record_free(&r);
    CHECK(sl_record_read(write_file("dtok.txt", "0 0.1\n0.01 0.2\n0.02 0.3\n"), 0.01 + 1e-9, "g",
                         &r, &e) == 0 &&
          r.n == 3);
    sl_record_free(&r);
}

/* An independent check that shares no code with the solver: fixed small
 * steps, the input sampled at step midpoints, the stop located within the
 * step where the velocity changes sign. First order in the step. */
static void brute_force(const double *a, size_t n, double dt, double mu, int sub, double *peak,
                        double *net)
{
    double h = dt / sub, x = 0, v = 0, pk = 0, f = mu * SL_G;
    int stuck = 1;
    for (size_t i = 0; i + 1 < n; i++)
        for (int j = 0; j < sub; j++) {
            double ag = a[i] + (a[i + 1] - a[i]) * ((j + 0.5) / sub);
            if (stuck) {
                if (fabs(ag) <= f)
                    continue;
                stuck = 0;
            }
            double s = v > 0 ? 1 : (v < 0 ? -1 : (ag > 0 ? -1 : 1));
            double acc = -ag - f * s, vn = v + acc * h;
            if (v != 0 && vn * v < 0) {
                double tz = -v / acc;
                x += v * tz + 0.5 * acc * tz * tz;
                v = 0;
                stuck = fabs(ag) <= f;
            } else {
                x += v * h + 0.5 * acc * h * h;
                v = vn;
            }
            pk = fabs(x) > pk ? fabs(x) : pk;
        }
    *peak = pk;
    *net = fabs(x);
}

/* The records' README: PET-000 (dt 0.02 s), mu = 0.1, k = 0, two-way
 * sliding on a level floor: peak |x| 14.78-14.79 cm and a net 11.457 cm from
 * an independent fine-step integration. */
static void cape_mendocino(void)
{
    const char *shared = getenv("SHAKELAB_SHARED");
    char path[4096];
    snprintf(path, sizeof path, "%s/records/Cape_Mendocino_1992__PET-000.txt",
             shared ? shared : "../shared");
    if (access(path, R_OK) != 0) {
        printf("test_record: %s absent, real-record check skipped\n", path);
        return;
    }
    struct sl_record r;
    struct sl_err e;
    CHECK(sl_record_read(path, 0.02, "g", &r, &e) == 0);
    CHECK(r.n == 1800);
    struct sl_slide_params p = {.mu_s = 0.1, .mu_d = 0.1, .k = 0.0, .g = SL_G};
    struct sl_slide_result res;
    CHECK(sl_slide(r.acc_ms2, r.n, r.dt_s, 1.0, &p, &res, NULL, &e) == 0);
    printf("PET-000, mu 0.1: peak %.4f cm, net %.4f cm\n", res.peak_disp_m * 100,
           fabs(res.residual_disp_m) * 100);
    /* the published figures, to their precision */
    CHECK_ABS(res.peak_disp_m * 100, 14.785, 0.01);
    CHECK_ABS(fabs(res.residual_disp_m) * 100, 11.457, 0.01);
    /* the brute-force integration converges onto the exact solution: at
     * dt/10^4 it agrees to 2e-4 cm (at dt/100, README's 11.457 cm) */
    double bp, bn;
    brute_force(r.acc_ms2, r.n, r.dt_s, 0.1, 10000, &bp, &bn);
    CHECK_ABS(res.peak_disp_m * 100, bp * 100, 2e-4);
    CHECK_ABS(fabs(res.residual_disp_m) * 100, bn * 100, 2e-4);
    sl_record_free(&r);
}

/* The fixture half-sine through the AT2 reader and the solver: the closed
 * form, to the piecewise-linear interpolation error of a 0.5 s sine at
 * dt 0.01 s (about (pi dt / t0)^2 / 8 = 4e-4) and the file's 7 digits. */
static void fixture(void)
{
    const char *src = getenv("SHAKELAB_SOURCE");
    char path[4096];
    snprintf(path, sizeof path, "%s/fixtures/halfsine-0.5g-0.5s.at2", src ? src : "..");
    struct sl_record r;
    struct sl_err e;
    CHECK(sl_record_read(path, -1, "g", &r, &e) == 0);
    if (r.n == 0)
        return;
    CHECK(r.n == 201 && !strcmp(r.format, "at2"));
    struct sl_slide_params p = {.mu_s = 0.2, .mu_d = 0.2, .k = 0.0, .g = SL_G};
    struct sl_slide_result res;
    CHECK(sl_slide(r.acc_ms2, r.n, r.dt_s, 1.0, &p, &res, NULL, &e) == 0);
    double want = half_sine_peak(0.5 * SL_G, 0.5, 0.2);
    CHECK_REL(res.peak_disp_m, want, 1e-3);
    CHECK(fabs(res.peak_disp_m - want) > 1e-7 * want); /* it is the sampled record */
    sl_record_free(&r);
}

/* a file of LEN bytes (NUL bytes and all) */
static const char *write_bytes(const char *name, const char *bytes, size_t len)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    fwrite(bytes, 1, len, f);
    fclose(f);
    return path;
}

/* What records in the wild carry: the older PEER header, the units of the
 * third line (by definition 1 gal = 1 cm/s², 1 in = 0.0254 m, g =
 * 9.80665 m/s²), a byte order mark, subnormal values; and what is refused
 * with the line: a NUL byte, units not known, units that disagree with
 * --unit, a record of zeros. */
static void wild(void)
{
    struct sl_record r;
    struct sl_err e;
    const char *p = write_file("old.at2", "PEER STRONG MOTION DATABASE RECORD. PROCESSING BY PEA\n"
                                          "IMPERIAL VALLEY 5/19/40, EL CENTRO ARRAY #9, 180\n"
                                          "ACCELERATION TIME HISTORY IN UNITS OF G. FILTER POINTS\n"
                                          "   5    0.0050    NPTS, DT\n"
                                          " .1 -.2 .3\n .4 -.5\n");
    CHECK(sl_record_read(p, -1, NULL, &r, &e) == 0);
    CHECK(r.n == 5 && r.dt_s == 0.005 && r.acc_ms2[4] == -0.5 * SL_G);
    sl_record_free(&r);
    static const struct {
        const char *units;
        double si;
    } u[] = {{"CM/SEC/SEC", 0.01}, {"CM/S^2", 0.01},       {"GAL", 0.01},  {"M/S/S", 1.0},
             {"m/s2", 1.0},        {"IN/SEC/SEC", 0.0254}, {"G", 9.80665}, {"MM/S**2", 0.001}};
    for (size_t i = 0; i < sizeof u / sizeof u[0]; i++) {
        char text[256];
        snprintf(text, sizeof text,
                 "H\nS\nACCELERATION TIME SERIES IN UNITS OF %s\n"
                 "NPTS=  2, DT= .01 SEC\n805.0 -2\n",
                 u[i].units);
        p = write_file("u.at2", text);
        CHECK(sl_record_read(p, -1, NULL, &r, &e) == 0);
        CHECK(r.n == 2 && r.acc_ms2[0] == 805.0 * u[i].si && r.acc_ms2[1] == -2 * u[i].si);
        if (r.n == 2 && r.acc_ms2[0] != 805.0 * u[i].si)
            fprintf(stderr, "units %s: %g\n", u[i].units, r.acc_ms2[0]);
        sl_record_free(&r);
    }
    p = write_file("cm.at2", "H\nS\nUNITS: CM/SEC/SEC\nNPTS=  2, DT= .01 SEC\n805.0 -2\n");
    CHECK(sl_record_read(p, -1, "g", &r, &e) < 0 &&
          strstr(e.msg, "cm.at2:3: the file is in CM/SEC/SEC, not in g as given"));
    CHECK(sl_record_read(p, -1, "m/s2", &r, &e) < 0);
    p = write_file("ft.at2", "H\nS\nACCELERATION IN UNITS OF FT/S/S\nNPTS=  2, DT= .01\n1 2\n");
    CHECK(sl_record_read(p, -1, NULL, &r, &e) < 0 &&
          strstr(e.msg, "ft.at2:3: AT2 units 'FT/S/S' are not ones shakelab knows"));
    p = write_file("none.at2", "H\nS\nACCELERATION\nNPTS=  2, DT= .01\n1 2\n");
    CHECK(sl_record_read(p, -1, NULL, &r, &e) == 0 && r.acc_ms2[1] == 2 * SL_G);
    sl_record_free(&r);
    /* a byte order mark; a subnormal value (ERANGE from strtod) */
    p = write_file("bom.txt", "\xef\xbb\xbf"
                              "0.5\n4.9406564584124654e-324\n-0.5\n");
    CHECK(sl_record_read(p, 0.01, "g", &r, &e) == 0);
    CHECK(r.n == 3 && r.acc_ms2[0] == 0.5 * SL_G && r.acc_ms2[1] > 0);
    sl_record_free(&r);
    p = write_bytes("nul.txt", "0.5\n0.25\0 9\n0.5\n", 16);
    CHECK(sl_record_read(p, 0.01, "g", &r, &e) < 0 &&
          strstr(e.msg, "nul.txt:2: a NUL byte: not a text record"));
    p = write_bytes("nul.at2", "H\nS\nUNITS OF G\nNPTS= 3, DT= .01\n1 2\0\n3\n", 39);
    CHECK(sl_record_read(p, -1, NULL, &r, &e) < 0 && strstr(e.msg, "nul.at2:5: a NUL byte"));
    p = write_file("zero.txt", "0\n0.0\n-0\n");
    CHECK(sl_record_read(p, 0.01, "g", &r, &e) < 0 &&
          strstr(e.msg, "zero.txt: all 3 samples are zero: no motion to scale"));
}

/* What shakelab writes reads back: the samples to the bit in g, the name
 * and source as they were, whatever they hold */
static void round_trip(void)
{
    const double acc[] = {0.1 * SL_G, -1.2345678901234567, 4.9406564584124654e-324, 0};
    const char *name = " kobe\n# name: x ; 100%", *source = "/data/a b/\tc.at2 ";
    char path[300];
    snprintf(path, sizeof path, "%s/out.txt", dir);
    struct sl_err e;
    CHECK(sl_record_write(path, name, source, "a comment\nwith a line", 0.01, acc, 4, &e) == 0);
    struct sl_record r;
    CHECK(sl_record_read(path, -1, NULL, &r, &e) == 0);
    CHECK(r.n == 4 && !strcmp(r.format, "time-acc") && r.dt_s == 0.01);
    for (size_t i = 0; i < 4 && r.n == 4; i++)
        CHECK(r.acc_ms2[i] / SL_G == acc[i] / SL_G); /* %.17g of the value in g */
    CHECK(r.name && !strcmp(r.name, name) && r.source && !strcmp(r.source, source));
    sl_record_free(&r);
}

int main(void)
{
    fixture();
    if (!mkdtemp(dir))
        return 99;
    good();
    malformed();
    wild();
    round_trip();
    cape_mendocino();
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    return check_done("test_record");
}
