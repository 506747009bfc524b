/*
 * pose_curve_avx2.c -- rot_i_pose_body_avx2 (pose_curve_avx2.h): R(q) c
 * and R(q) (omega x c) of rot_pose_curve_eval_n's tight pass for four
 * samples at a time. Compiled with -mavx2 -mfma (CMake's
 * ROTKIT_AVX2_SOURCES), called only when the dispatch chose AVX2. Written
 * in GCC/Clang vector extensions, each lane one IEEE operation in the
 * order of the scalar code (rot_i_mat3_from_quat_unit, rot_i_mat3_apply,
 * rot_i_cross, rot_i_cubic_value[_linear], rot_i_cubic_velocity); with
 * contraction off (rotkit_fp) no fused multiply-add is formed, so the bits
 * are the per-sample path's.
 */
#include "internal.h"

#include "pose_curve_avx2.h"
#include "simd/dispatch.h"

#if ROT_I_BUILD_AVX2

typedef double pc_v4 __attribute__((vector_size(32)));
typedef __typeof__((pc_v4){0.0, 0.0, 0.0, 0.0} < 0.0) pc_m4; /* comparison masks */

typedef struct pc_vec4 {
    pc_v4 x, y, z;
} pc_vec4;

static inline pc_v4 pc_splat(double a)
{
    pc_v4 r = {a, a, a, a};
    return r;
}

/* m (rows) times v, rot_i_mat3_apply's order */
#define PC_ROW(a, b, c, v) ((a) * (v).x + (b) * (v).y + (c) * (v).z)

size_t rot_i_pose_body_avx2(const rot_i_cubic_knot *sk, double ti, int linear, rot_vec3 c,
                            const double *t, const rot_quat *q, const rot_vec3 *w, size_t e,
                            rot_pose *pose, rot_vec3 *velocity)
{
    const pc_vec4 cv = {pc_splat(c.x), pc_splat(c.y), pc_splat(c.z)};
    const pc_v4 vmin = pc_splat(ROT_SAFE_SQ_MIN), vmax = pc_splat(ROT_SAFE_SQ_MAX);
    const pc_v4 tiv = pc_splat(ti), one = pc_splat(1.0), two = pc_splat(2.0);
    const rot_vec3 *k = sk->c;
    size_t j = 0;
    for (; j + 4 <= e; j += 4) {
        const rot_quat *qj = q + j;
        pc_v4 x = {qj[0].x, qj[1].x, qj[2].x, qj[3].x};
        pc_v4 y = {qj[0].y, qj[1].y, qj[2].y, qj[3].y};
        pc_v4 z = {qj[0].z, qj[1].z, qj[2].z, qj[3].z};
        pc_v4 wq = {qj[0].w, qj[1].w, qj[2].w, qj[3].w};
        pc_v4 xx = x * x, yy = y * y, zz = z * z, ww = wq * wq;
        pc_v4 n2 = xx + yy + zz + ww;
        pc_m4 safe = (n2 > vmin) & (n2 < vmax);
        if (!(safe[0] && safe[1] && safe[2] && safe[3]))
            break;
        pc_v4 inv = one / n2, s = two * inv;
        pc_v4 xy = x * y, xz = x * z, yz = y * z;
        pc_v4 wx = wq * x, wy = wq * y, wz = wq * z;
        pc_v4 m00 = (ww + xx - yy - zz) * inv, m11 = (ww - xx + yy - zz) * inv,
              m22 = (ww - xx - yy + zz) * inv;
        pc_v4 m01 = s * (xy - wz), m02 = s * (xz + wy), m10 = s * (xy + wz);
        pc_v4 m12 = s * (yz - wx), m20 = s * (xz - wy), m21 = s * (yz + wx);
        pc_v4 tv = {t[j], t[j + 1], t[j + 2], t[j + 3]};
        pc_v4 u = tv - tiv;
        pc_vec4 p;
        if (linear) {
            p.x = pc_splat(sk->p.x) + u * pc_splat(k[0].x);
            p.y = pc_splat(sk->p.y) + u * pc_splat(k[0].y);
            p.z = pc_splat(sk->p.z) + u * pc_splat(k[0].z);
        } else {
            p.x = pc_splat(sk->p.x) +
                  u * (pc_splat(k[0].x) + u * (pc_splat(k[1].x) + u * pc_splat(k[2].x)));
            p.y = pc_splat(sk->p.y) +
                  u * (pc_splat(k[0].y) + u * (pc_splat(k[1].y) + u * pc_splat(k[2].y)));
            p.z = pc_splat(sk->p.z) +
                  u * (pc_splat(k[0].z) + u * (pc_splat(k[1].z) + u * pc_splat(k[2].z)));
        }
        pc_v4 tx = p.x - PC_ROW(m00, m01, m02, cv), ty = p.y - PC_ROW(m10, m11, m12, cv),
              tz = p.z - PC_ROW(m20, m21, m22, cv);
        for (size_t i = 0; i < 4; i++) {
            pose[j + i].q = qj[i];
            pose[j + i].t.x = tx[i];
            pose[j + i].t.y = ty[i];
            pose[j + i].t.z = tz[i];
        }
        if (velocity) {
            const rot_vec3 *wj = w + j;
            pc_vec4 om = {{wj[0].x, wj[1].x, wj[2].x, wj[3].x},
                          {wj[0].y, wj[1].y, wj[2].y, wj[3].y},
                          {wj[0].z, wj[1].z, wj[2].z, wj[3].z}};
            pc_vec4 wc = {om.y * cv.z - om.z * cv.y, om.z * cv.x - om.x * cv.z,
                          om.x * cv.y - om.y * cv.x};
            pc_vec4 dp;
            if (linear) {
                dp.x = pc_splat(k[0].x);
                dp.y = pc_splat(k[0].y);
                dp.z = pc_splat(k[0].z);
            } else {
                dp.x = pc_splat(k[0].x) +
                       u * (pc_splat(2.0 * k[1].x) + u * pc_splat(3.0 * k[2].x));
                dp.y = pc_splat(k[0].y) +
                       u * (pc_splat(2.0 * k[1].y) + u * pc_splat(3.0 * k[2].y));
                dp.z = pc_splat(k[0].z) +
                       u * (pc_splat(2.0 * k[1].z) + u * pc_splat(3.0 * k[2].z));
            }
            pc_v4 vx = dp.x - PC_ROW(m00, m01, m02, wc), vy = dp.y - PC_ROW(m10, m11, m12, wc),
                  vz = dp.z - PC_ROW(m20, m21, m22, wc);
            for (size_t i = 0; i < 4; i++) {
                velocity[j + i].x = vx[i];
                velocity[j + i].y = vy[i];
                velocity[j + i].z = vz[i];
            }
        }
    }
    return j;
}

#else
typedef int rot_i_pose_curve_avx2_unused; /* ISO C: no empty translation unit */
#endif
