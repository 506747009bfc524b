/* fuzz_core.c -- libFuzzer harness for the quaternion/SO(3) core.
 *
 * The input bytes are read as doubles (any bit pattern: NaN, Inf,
 * subnormals, huge values). Every function must return without a crash or
 * sanitizer report, and: a function that reports ROT_OK on finite input
 * writes finite output; void functions on finite input never produce NaN. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int finite_n(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

#define REQUIRE(c) \
    do {           \
        if (!(c))  \
            abort(); \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    double d[16] = {0};
    memcpy(d, data, size < sizeof d ? size : sizeof d);
    int fin = finite_n(d, 16);

    rot_quat q = {d[0], d[1], d[2], d[3]}, p = {d[4], d[5], d[6], d[7]}, o;
    rot_vec3 v = {d[8], d[9], d[10]}, w;
    rot_mat3 m, r;
    memcpy(&m, &d[4], sizeof m);

    /* quaternions of any scale */
    if (rot_quat_normalize(&q, &o) == ROT_OK)
        REQUIRE(finite_n(&o.x, 4) && fabs(rot_quat_norm(&o) - 1.0) < 1e-15);
    if (rot_quat_inverse(&q, &o) == ROT_OK) {
        /* may overflow only where |q| < 1e-308; require finiteness above */
        if (rot_quat_norm(&q) > 1e-300)
            REQUIRE(finite_n(&o.x, 4));
    }
    if (fin) {
        int nonzero = q.x != 0 || q.y != 0 || q.z != 0 || q.w != 0;
        rot_quat_to_rotvec(&q, &w);
        REQUIRE(finite_n(&w.x, 3) && sqrt(w.x * w.x + w.y * w.y + w.z * w.z) <= 3.14159265358979324 * (1 + 1e-15));
        if (nonzero) {
            rot_mat3 qm;
            rot_quat_to_mat3(&q, &qm);
            REQUIRE(finite_n(&qm.m[0][0], 9));
            rot_vec3 x = {d[8], d[9], d[10]}, y;
            if (fabs(x.x) < 1e150 && fabs(x.y) < 1e150 && fabs(x.z) < 1e150) {
                rot_quat_rotate(&q, &x, &y);
                REQUIRE(finite_n(&y.x, 3));
            }
            double ang[3];
            int lock;
            for (int s = 0; s < 12; s++)
                for (int f = 0; f < 2; f++) {
                    REQUIRE(rot_quat_to_euler(&q, (rot_euler_seq)s, (rot_euler_frame)f, ang, &lock) == ROT_OK);
                    REQUIRE(finite_n(ang, 3));
                    rot_quat back;
                    REQUIRE(rot_quat_from_euler(ang, (rot_euler_seq)s, (rot_euler_frame)f, &back) == ROT_OK);
                    REQUIRE(rot_quat_distance(&q, &back) < 1e-6);
                }
            if (p.x != 0 || p.y != 0 || p.z != 0 || p.w != 0) {
                double dist = rot_quat_distance(&q, &p);
                REQUIRE(isfinite(dist) && dist >= 0 && dist <= 3.14159265358979324 * (1 + 1e-15));
            }
        }
        rot_quat_from_rotvec(&v, &o);
        REQUIRE(finite_n(&o.x, 4));
        rot_mat3 j;
        rot_so3_jacobian_right(&v, &j);
        REQUIRE(finite_n(&j.m[0][0], 9) || sqrt(v.x * v.x + v.y * v.y + v.z * v.z) > 1e100);
    }

    /* matrices: refused, or accepted with finite output */
    if (rot_quat_from_mat3(&m, &o) == ROT_OK)
        REQUIRE(finite_n(&o.x, 4) && fabs(rot_quat_norm(&o) - 1) < 1e-14);
    if (rot_so3_log(&m, &w) == ROT_OK)
        REQUIRE(finite_n(&w.x, 3));
    rot_vec3 s;
    rot_mat3 u, vv;
    rot_status st = rot_mat3_svd(&m, &u, &s, &vv);
    if (finite_n(&m.m[0][0], 9))
        REQUIRE(st == ROT_OK);
    if (st == ROT_OK)
        REQUIRE(s.x >= s.y && s.y >= s.z && s.z >= 0 && finite_n(&u.m[0][0], 9) && finite_n(&vv.m[0][0], 9));
    if (rot_mat3_nearest_rotation(&m, &r) == ROT_OK) {
        rot_quat rq;
        REQUIRE(rot_quat_from_mat3(&r, &rq) == ROT_OK);
    }
    return 0;
}
