/* fuzz_smooth.c -- windowed smoothing (batch and streaming) with arbitrary
 * methods, widths, kernels and samples. No crash or sanitizer report; a
 * successful call writes unit quaternions; the streaming smoother gives
 * exactly what the batch call gives whenever both succeed. */
#include "fuzz_input.h"
#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 64
#define MAXW 15

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f = {data, size};
    int method = fz_byte(&f) % (ROT_SMOOTH_METHOD_COUNT + 1); /* COUNT is a bad method */
    size_t n = fz_byte(&f) % MAXN;
    size_t width = fz_byte(&f) % (MAXW + 1); /* includes 0 and even widths */
    int use_weights = fz_byte(&f) & 1;
    double w[MAXW + 1];
    for (size_t i = 0; i < width; i++)
        w[i] = fz_value(&f);
    rot_quat in[MAXN] = {{0, 0, 0, 0}}, copy[MAXN], out[MAXN], out2[MAXN];
    for (size_t i = 0; i < n; i++) {
        in[i].x = fz_value(&f);
        in[i].y = fz_value(&f);
        in[i].z = fz_value(&f);
        in[i].w = fz_value(&f);
    }
    if (n)
        memcpy(copy, in, n * sizeof in[0]);
    memset(out, 0x5a, sizeof out);
    rot_status st = rot_smooth((rot_smooth_method)method, in, n, use_weights ? w : NULL, width, out);
    FZ_REQUIRE(memcmp(copy, in, n * sizeof in[0]) == 0);
    if (st == ROT_OK) {
        for (size_t i = 0; i < n; i++) {
            FZ_REQUIRE(fz_finite(&out[i].x, 4));
            FZ_REQUIRE(fabs(out[i].x * out[i].x + out[i].y * out[i].y + out[i].z * out[i].z +
                            out[i].w * out[i].w - 1) < 1e-12);
        }
    }
    rot_smoother *s = NULL;
    if (rot_smoother_create((rot_smooth_method)method, use_weights ? w : NULL, width, NULL, &s) != ROT_OK)
        return 0;
    size_t got = 0, k;
    int ok = 1;
    for (size_t i = 0; i < n && ok; i++) {
        if (rot_smoother_push(s, &in[i], &out2[got], &k, NULL) != ROT_OK)
            ok = 0;
        else
            got += k;
    }
    if (ok && rot_smoother_flush(s, &out2[got], &k, NULL) == ROT_OK) {
        got += k;
        if (st == ROT_OK) {
            FZ_REQUIRE(got == n);
            FZ_REQUIRE(memcmp(out, out2, n * sizeof out[0]) == 0);
        }
    }
    rot_smoother_free(s);
    return 0;
}
