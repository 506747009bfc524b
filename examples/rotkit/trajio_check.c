/* trajio_check.c -- checks of the number printing and timestamp conversions
 * of trajio.c against plain references (run by ctest as trajio_check):
 *   - traj_format_double gives the same text as the obvious shortest
 *     round-trip rule (try "%.15g", "%.16g", "%.17g", keep the first that
 *     strtod reads back), on special values, random bit patterns, values in
 *     [-1, 1], 4-decimal values and the neighbours of powers of two;
 *   - decimal seconds -> integer nanoseconds (exact, half to even) and back
 *     on hand-checked cases. */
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
    if (failures) {
        printf("trajio_check: %ld failures\n", failures);
        return 1;
    }
    printf("trajio_check: %ld numbers print as the shortest round trip; timestamp "
           "conversions exact\n", n + 40);
    return 0;
}
