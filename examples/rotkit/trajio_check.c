/* trajio_check.c -- checks of the number printing and timestamp conversions
 * of trajio.c against plain references (run by ctest as trajio_check):
 *   - traj_format_double gives the same text as the obvious shortest
 *     round-trip rule (try "%.15g", "%.16g", "%.17g", keep the first that
 *     strtod reads back), on special values, random bit patterns, values in
 *     [-1, 1], 4-decimal values and the neighbours of powers of two;
 *   - decimal seconds -> integer nanoseconds (exact, half to even) and back
 *     on hand-checked cases;
 *   - the exact decimal --rate grid (traj_grid_*) on hand-checked cases;
 *   - traj_auto_max_gap against ten times a median taken by sorting;
 *   - traj_time_rel across units: a time written in nanoseconds or seconds
 *     gives the double the other unit's reader gives. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "trajio.h"

static void reference(char *buf, size_t size, double x)
{
    for (int p = 15; p <= 17; p++) {
        snprintf(buf, size, "%.*g", p, x);
        if (p == 17 || strtod(buf, NULL) == x)
            return;
    }
}

static long failures;

static void check_double(double x)
{
    char a[64], b[64];
    traj_format_double(a, sizeof a, x);
    reference(b, sizeof b, x);
    if (strcmp(a, b) != 0 || strtod(a, NULL) != x) {
        if (failures < 10)
            printf("FAIL: %.17g printed as %s, expected %s\n", x, a, b);
        failures++;
    }
}

/* TUM timestamp text -> EuRoC ns text through the writer, and ns -> s. */
static void check_time(const char *tok, traj_format in, traj_format out, const char *want)
{
    char buf[256];
    FILE *f = tmpfile();
    if (!f) {
        printf("FAIL: tmpfile\n");
        failures++;
        return;
    }
    traj_origin o = {0};
    traj_writer w;
    traj_writer_init(&w, f, in, out, 0, 3, &o);
    rot_quat q = {0, 0, 0, 1};
    traj_write_sample(&w, tok, strlen(tok), 0, &q, NULL, NULL);
    rewind(f);
    if (!fgets(buf, sizeof buf, f))
        buf[0] = '\0';
    fclose(f);
    size_t l = strcspn(buf, out == TRAJ_TUM ? " " : ",");
    buf[l] = '\0';
    if (strcmp(buf, want) != 0) {
        printf("FAIL: timestamp %s (%s -> %s) gave %s, expected %s\n", tok,
               traj_format_name(in), traj_format_name(out), buf, want);
        failures++;
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* traj_auto_max_gap against 10 x the median of the sorted positive steps */
static void check_auto_gap(const double *t, size_t n)
{
    double *d = malloc((n ? n : 1) * sizeof *d);
    if (!d)
        abort();
    size_t m = 0;
    for (size_t i = 0; i + 1 < n; i++)
        if (t[i + 1] - t[i] > 0)
            d[m++] = t[i + 1] - t[i];
    qsort(d, m, sizeof *d, cmp_double);
    double want = m == 0 ? (double)INFINITY : 10.0 * (m % 2 ? d[m / 2] : 0.5 * (d[m / 2 - 1] + d[m / 2]));
    free(d);
    double got = -1;
    if (traj_auto_max_gap(t, n, &got) != 0 || got != want) {
        if (failures < 10)
            printf("FAIL: traj_auto_max_gap of %zu times: %.17g, expected %.17g\n", n, got, want);
        failures++;
    }
}

/* an origin read from text tok in format fmt */
static traj_origin origin_of(const char *tok, traj_format fmt)
{
    traj_origin o = {0};
    traj_sample s;
    memset(&s, 0, sizeof s);
    s.tok = tok;
    s.toklen = strlen(tok);
    s.t_s = strtod(tok, NULL);
    if (fmt == TRAJ_EUROC) {
        s.t_ns = strtoll(tok, NULL, 10);
        s.t_s = (double)s.t_ns * 1e-9;
    }
    (void)traj_time_rel(&o, fmt, &s);
    return o;
}

/* grid time k of origin tok at rate (want NULL: no exact grid) */
static void check_grid(const char *tok, traj_format fmt, const char *rate, unsigned long long k,
                       const char *want)
{
    traj_origin o = origin_of(tok, fmt);
    traj_grid g;
    char buf[96] = "(none)";
    int ok = traj_grid_init(&g, &o, rate) == 0;
    if (ok && traj_grid_text(&g, k, buf, sizeof buf) < 0)
        strcpy(buf, "(overflow)");
    if (want ? !ok || strcmp(buf, want) != 0 : ok) {
        printf("FAIL: grid %s + %llu / %s gave %s, expected %s\n", tok, k, rate, buf,
               want ? want : "no exact grid");
        failures++;
    }
}

/* traj_time_rel of a sample written as text tok in fmt, against origin */
static void check_rel(const char *origin_tok, traj_format ofmt, const char *tok,
                      traj_format fmt, double want)
{
    traj_origin o = origin_of(origin_tok, ofmt);
    traj_sample s;
    memset(&s, 0, sizeof s);
    s.tok = tok;
    s.toklen = strlen(tok);
    if (fmt == TRAJ_EUROC) {
        s.t_ns = strtoll(tok, NULL, 10);
        s.t_s = (double)s.t_ns * 1e-9;
    } else {
        s.t_s = strtod(tok, NULL);
    }
    double got = traj_time_rel(&o, fmt, &s);
    if (got != want) {
        printf("FAIL: time %s (%s) since %s (%s): %.17g, expected %.17g\n", tok,
               traj_format_name(fmt), origin_tok, traj_format_name(ofmt), got, want);
        failures++;
    }
}

int main(void)
{
    static const double special[] = {
        0.1, 0.3, 1.0 / 3, 2.5, 1e-5, 1e-4, 1e15, 1e16, 1e17, 123456789012345678.0,
        9.999999999999999e22, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
        1305031098.6659, 0.6132, 0.999999999999999944, 99999999999999990.0, 1.0, 10.0};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
        check_double(special[i]);
        check_double(-special[i]);
    }
    uint64_t s = 88172645463325252ull;
    long n = 0;
    for (long i = 0; i < 400000; i++) {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        double x;
        switch (i % 4) {
        case 0:
            memcpy(&x, &s, sizeof x);
            if (!isfinite(x) || x == 0.0)
                continue;
            break;
        case 1:
            x = (double)(s >> 11) * 0x1p-53 * 2 - 1;
            break;
        case 2:
            x = round((double)(s >> 11) * 0x1p-53 * 1e6) / 1e4;
            break;
        default:
            x = nextafter(ldexp(1.0, (int)(s % 2000) - 1000), (s & 1) ? 0.0 : 1e300);
        }
        check_double(x);
        n++;
    }
    check_time("1305031098.6659", TRAJ_TUM, TRAJ_EUROC, "1305031098665900000");
    check_time("1.5", TRAJ_TUM, TRAJ_EUROC, "1500000000");
    check_time("1e-9", TRAJ_TUM, TRAJ_EUROC, "1");
    check_time("0.0000000005", TRAJ_TUM, TRAJ_EUROC, "0");  /* half to even */
    check_time("0.0000000015", TRAJ_TUM, TRAJ_EUROC, "2");
    check_time("0.00000000250001", TRAJ_TUM, TRAJ_EUROC, "3");
    check_time("-1.25", TRAJ_TUM, TRAJ_EUROC, "-1250000000");
    check_time("12.5E2", TRAJ_TUM, TRAJ_EUROC, "1250000000000");
    check_time("1403636579758555392", TRAJ_EUROC, TRAJ_TUM, "1403636579.758555392");
    check_time("1403636579000000000", TRAJ_EUROC, TRAJ_CSV, "1403636579");
    check_time("5", TRAJ_EUROC, TRAJ_TUM, "0.000000005");
    check_time("1305031098.6659", TRAJ_TUM, TRAJ_CSV, "1305031098.6659"); /* echoed */

    /* exact grids: the input's decimals, or the step's when it has more */
    check_grid("1311868164.368181", TRAJ_TUM, "100", 0, "1311868164.368181");
    check_grid("1311868164.368181", TRAJ_TUM, "100", 1, "1311868164.378181");
    check_grid("1311868164.368181", TRAJ_TUM, "100", 9487, "1311868259.238181");
    check_grid("1305031098.6659", TRAJ_TUM, "3200", 3, "1305031098.6668375");
    check_grid("1305031098.6659", TRAJ_TUM, "1e3", 7, "1305031098.6729");
    check_grid("1305031098.6600", TRAJ_TUM, "2.5", 3, "1305031099.8600");
    check_grid("12", TRAJ_TUM, "0.5", 3, "18");
    check_grid("1.5000000000000", TRAJ_TUM, "10", 1, "1.6000000000000");
    check_grid("-0.5", TRAJ_TUM, "10", 1, "-0.4");
    check_grid("-0.5", TRAJ_TUM, "10", 10, "0.5");
    check_grid("1.5e3", TRAJ_TUM, "4", 1, "1500.25");
    check_grid("1403636579758555392", TRAJ_EUROC, "200", 2, "1403636579768555392");
    check_grid("1403636579758555392", TRAJ_EUROC, "30", 2, NULL); /* 1/30 s: not whole ns */
    check_grid("1305031098.6659", TRAJ_TUM, "30", 1, NULL);
    check_grid("1.0000000001", TRAJ_TUM, "10", 1, NULL); /* origin below 1 ns */
    check_grid("1305031098.6659", TRAJ_TUM, "3e9", 1, NULL); /* step below 1 ns */
    check_grid("9223372036.854775807", TRAJ_TUM, "1", 1, "(overflow)");
    {
        traj_origin o = origin_of("1305031098.6659", TRAJ_TUM);
        traj_grid g;
        unsigned long long c1 = 0, c2 = 0;
        if (traj_grid_init(&g, &o, "100") == 0) {
            c1 = traj_grid_count(&g, 1305031128755500000ll); /* 30.0896 s: 3009 */
            c2 = traj_grid_count(&g, 1305031128665900000ll); /* 30 s exactly: 3001 */
        }
        if (c1 != 3009 || c2 != 3001) {
            printf("FAIL: grid counts %llu %llu, expected 3009 3001\n", c1, c2);
            failures++;
        }
    }

    /* the automatic gap: odd and even counts, repeated times, no steps */
    {
        static const double t1[] = {0, 1, 3, 6};         /* steps 1 2 3: median 2 */
        static const double t2[] = {0, 1, 1, 3, 6, 10};  /* 1 2 3 4: 2.5 */
        static const double t3[] = {5, 5, 5};            /* no positive step */
        check_auto_gap(t1, 4);
        check_auto_gap(t2, 6);
        check_auto_gap(t3, 3);
        check_auto_gap(t3, 1);
        check_auto_gap(t3, 0);
        double got = 0;
        if (traj_auto_max_gap(t1, 4, &got) != 0 || got != 20.0 ||
            traj_auto_max_gap(t2, 6, &got) != 0 || got != 25.0) {
            printf("FAIL: traj_auto_max_gap hand cases\n");
            failures++;
        }
        uint64_t r = 0x9E3779B97F4A7C15ull;
        double *t = malloc(2001 * sizeof *t);
        if (!t)
            abort();
        for (int trial = 0; trial < 200; trial++) {
            size_t nt = (size_t)(trial * 10 % 2001);
            double acc = 0;
            for (size_t i = 0; i < nt; i++) {
                r ^= r << 13;
                r ^= r >> 7;
                r ^= r << 17;
                /* steps from a few values (many ties), zeros, and gaps */
                unsigned v = (unsigned)(r % 16);
                acc += v < 3 ? 0.0 : v < 12 ? 0.01 * (double)(v % 4 + 1) : 1.0 + (double)v;
                t[i] = acc;
            }
            check_auto_gap(t, nt);
        }
        free(t);
    }

    /* across units: ns against a seconds origin gives what the seconds
     * reader gives; seconds against a ns origin the exact ns difference */
    check_rel("1305031098.6659", TRAJ_TUM, "1305031099665900000", TRAJ_EUROC,
              strtod("1305031099.6659", NULL) - strtod("1305031098.6659", NULL));
    check_rel("1305031098.6659", TRAJ_TUM, "1305031098665900001", TRAJ_EUROC,
              strtod("1305031098.665900001", NULL) - strtod("1305031098.6659", NULL));
    check_rel("1305031098665900000", TRAJ_EUROC, "1305031099.6659", TRAJ_TUM, 1.0);
    check_rel("1305031098665900000", TRAJ_EUROC, "1305031098.6659000015", TRAJ_TUM, 2e-9);
    check_rel("1305031098665900000", TRAJ_EUROC, "1305031098665900005", TRAJ_EUROC,
              5 * 1e-9);
    check_rel("1305031098.6659", TRAJ_TUM, "1305031099.6659", TRAJ_CSV,
              strtod("1305031099.6659", NULL) - strtod("1305031098.6659", NULL));
    if (failures) {
        printf("trajio_check: %ld failures\n", failures);
        return 1;
    }
    printf("trajio_check: %ld numbers print as the shortest round trip; timestamp "
           "conversions, decimal grids and automatic gaps exact\n", n + 40);
    return 0;
}
