/* fuzz_mean.c -- the four means with arbitrary samples and weights. No
 * crash or sanitizer report; success gives a unit quaternion; a failure
 * other than ROT_ENOCONV leaves out untouched; inputs are never modified;
 * the mean is invariant under flipping the sign of a sample. */
#include "fuzz_input.h"
#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 40

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f = {data, size};
    int method = fz_byte(&f) % (ROT_MEAN_METHOD_COUNT + 1); /* COUNT is a bad method */
    size_t n = fz_byte(&f) % MAXN;
    int use_weights = fz_byte(&f) & 1;
    rot_quat q[MAXN] = {{0, 0, 0, 0}}, copy[MAXN];
    double w[MAXN] = {0};
    for (size_t i = 0; i < n; i++) {
        q[i].x = fz_value(&f);
        q[i].y = fz_value(&f);
        q[i].z = fz_value(&f);
        q[i].w = fz_value(&f);
        w[i] = fz_value(&f);
    }
    if (n)
        memcpy(copy, q, n * sizeof q[0]);
    rot_quat out = {7, 7, 7, 7};
    rot_status st = rot_mean((rot_mean_method)method, q, use_weights ? w : NULL, n, &out);
    FZ_REQUIRE(memcmp(copy, q, n * sizeof q[0]) == 0);
    if (st == ROT_OK || st == ROT_ENOCONV) {
        FZ_REQUIRE(fz_finite(&out.x, 4));
        FZ_REQUIRE(fabs(out.x * out.x + out.y * out.y + out.z * out.z + out.w * out.w - 1) < 1e-12);
    } else {
        FZ_REQUIRE(out.x == 7 && out.y == 7 && out.z == 7 && out.w == 7);
    }
    if (st == ROT_OK && n > 0) {
        /* flip one sample's sign: the same rotation, so the same mean */
        size_t k = fz_byte(&f) % n;
        q[k].x = -q[k].x;
        q[k].y = -q[k].y;
        q[k].z = -q[k].z;
        q[k].w = -q[k].w;
        rot_quat out2;
        rot_status st2 = rot_mean((rot_mean_method)method, q, use_weights ? w : NULL, n, &out2);
        /* MEDIAN is only unique (so sign-invariant) when every sample of
         * non-zero weight lies within pi/2 of it (see rotkit.h). */
        int unique = 1;
        if (method == ROT_MEAN_MEDIAN)
            for (size_t i = 0; i < n; i++)
                if ((!use_weights || w[i] > 0) && rot_quat_distance(&out, &q[i]) >= 1.5707963)
                    unique = 0;
        if (st2 == ROT_OK && unique)
            FZ_REQUIRE(rot_quat_distance(&out, &out2) < 1e-6);
    }
    return 0;
}
