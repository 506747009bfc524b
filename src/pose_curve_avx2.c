/*
 * pose_curve_avx2.c -- rot_i_pose_run_avx2 (pose_curve_avx2.h): the tight
 * pass of rot_pose_curve_eval_n for four samples at a time: the rotations
 * copied, the body point's position (and velocity) by the cubic's Horner
 * form, and with a body point c, R(q) c and R(q) (omega x c). Compiled with
 * -mavx2 -mfma (CMake's ROTKIT_AVX2_SOURCES), called only when the dispatch
 * chose AVX2. Each lane does one IEEE operation in the order of the scalar
 * code (rot_i_mat3_from_quat_unit, rot_i_mat3_apply, rot_i_cross,
 * rot_i_cubic_value[_linear], rot_i_cubic_velocity); with contraction off
 * (rotkit_fp) no fused multiply-add is formed, so the bits are the
 * per-sample path's. The shuffles only move data: four quaternions are
 * loaded whole and transposed to lanes (x, y, z, w), and the lanes'
 * vectors are transposed back to each sample's (x, y, z) for the stores.
 */
#include "internal.h"

#include "pose_curve_avx2.h"
#include "simd/dispatch.h"

#if ROT_I_BUILD_AVX2

#include <immintrin.h>

typedef struct pc_vec4 {
    __m256d x, y, z;
} pc_vec4;

static inline __m256d pc_splat(double a)
{
    return _mm256_set1_pd(a);
}

/* m (rows) times v, rot_i_mat3_apply's order */
#define PC_ROW(a, b, c, v) ((a) * (v).x + (b) * (v).y + (c) * (v).z)

/* Lane i of x, y, z to d_i[0 .. 2]. */
static inline void pc_store3(__m256d x, __m256d y, __m256d z, double *d0, double *d1,
                             double *d2, double *d3)
{
    __m256d u0 = _mm256_unpacklo_pd(x, y); /* x0 y0 x2 y2 */
    __m256d u1 = _mm256_unpackhi_pd(x, y); /* x1 y1 x3 y3 */
    __m128d zl = _mm256_castpd256_pd128(z), zh = _mm256_extractf128_pd(z, 1);
    _mm_storeu_pd(d0, _mm256_castpd256_pd128(u0));
    _mm_storeu_pd(d1, _mm256_castpd256_pd128(u1));
    _mm_storeu_pd(d2, _mm256_extractf128_pd(u0, 1));
    _mm_storeu_pd(d3, _mm256_extractf128_pd(u1, 1));
    _mm_store_sd(d0 + 2, zl);
    _mm_storeh_pd(d1 + 2, zl);
    _mm_store_sd(d2 + 2, zh);
    _mm_storeh_pd(d3 + 2, zh);
}

/* The cubic's value at the lanes' u (rot_i_cubic_value / _linear). */
static inline pc_vec4 pc_value(const rot_i_cubic_knot *sk, int linear, __m256d u)
{
    const rot_vec3 *k = sk->c;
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
    return p;
}

/* rot_i_cubic_velocity at the lanes' u (cubic rules only). */
static inline pc_vec4 pc_velocity(const rot_i_cubic_knot *sk, __m256d u)
{
    const rot_vec3 *k = sk->c;
    pc_vec4 d;
    d.x = pc_splat(k[0].x) + u * (pc_splat(2.0 * k[1].x) + u * pc_splat(3.0 * k[2].x));
    d.y = pc_splat(k[0].y) + u * (pc_splat(2.0 * k[1].y) + u * pc_splat(3.0 * k[2].y));
    d.z = pc_splat(k[0].z) + u * (pc_splat(2.0 * k[1].z) + u * pc_splat(3.0 * k[2].z));
    return d;
}

/* Samples j .. j+3. Returns 0 (nothing written) when a squared norm is
 * outside the safe range and the body point needs R(q) (the rotations
 * written, nothing else). */
static inline int pc_group(const rot_i_cubic_knot *sk, double ti, int linear, int body,
                           const pc_vec4 *cv, const double *t, const rot_quat *q,
                           const rot_vec3 *w, size_t j, rot_pose *pose, rot_vec3 *velocity)
{
    __m256d a0 = _mm256_loadu_pd(&q[j].x), a1 = _mm256_loadu_pd(&q[j + 1].x),
            a2 = _mm256_loadu_pd(&q[j + 2].x), a3 = _mm256_loadu_pd(&q[j + 3].x);
    /* the rotations first (a group refused below is written again by
     * the caller, with the same values), which frees their registers */
    _mm256_storeu_pd(&pose[j].q.x, a0);
    _mm256_storeu_pd(&pose[j + 1].q.x, a1);
    _mm256_storeu_pd(&pose[j + 2].q.x, a2);
    _mm256_storeu_pd(&pose[j + 3].q.x, a3);
    __m256d u = _mm256_loadu_pd(t + j) - pc_splat(ti);
    pc_vec4 p = pc_value(sk, linear, u);
    pc_vec4 dp = {pc_splat(0.0), pc_splat(0.0), pc_splat(0.0)};
    if (velocity) {
        if (linear) {
            dp.x = pc_splat(sk->c[0].x);
            dp.y = pc_splat(sk->c[0].y);
            dp.z = pc_splat(sk->c[0].z);
        } else {
            dp = pc_velocity(sk, u);
        }
    }
    if (body) {
        __m256d t0 = _mm256_unpacklo_pd(a0, a1), t1 = _mm256_unpackhi_pd(a0, a1);
        __m256d t2 = _mm256_unpacklo_pd(a2, a3), t3 = _mm256_unpackhi_pd(a2, a3);
        __m256d x = _mm256_permute2f128_pd(t0, t2, 0x20), z = _mm256_permute2f128_pd(t0, t2, 0x31);
        __m256d y = _mm256_permute2f128_pd(t1, t3, 0x20), wq = _mm256_permute2f128_pd(t1, t3, 0x31);
        __m256d xx = x * x, yy = y * y, zz = z * z, ww = wq * wq;
        __m256d n2 = xx + yy + zz + ww;
        __m256d safe = _mm256_and_pd(_mm256_cmp_pd(n2, pc_splat(ROT_SAFE_SQ_MIN), _CMP_GT_OQ),
                                     _mm256_cmp_pd(n2, pc_splat(ROT_SAFE_SQ_MAX), _CMP_LT_OQ));
        if (_mm256_movemask_pd(safe) != 0xF)
            return 0;
        __m256d inv = pc_splat(1.0) / n2, s = pc_splat(2.0) * inv;
        __m256d xy = x * y, xz = x * z, yz = y * z;
        __m256d wx = wq * x, wy = wq * y, wz = wq * z;
        __m256d m00 = (ww + xx - yy - zz) * inv, m11 = (ww - xx + yy - zz) * inv,
                m22 = (ww - xx - yy + zz) * inv;
        __m256d m01 = s * (xy - wz), m02 = s * (xz + wy), m10 = s * (xy + wz);
        __m256d m12 = s * (yz - wx), m20 = s * (xz - wy), m21 = s * (yz + wx);
        p.x = p.x - PC_ROW(m00, m01, m02, *cv);
        p.y = p.y - PC_ROW(m10, m11, m12, *cv);
        p.z = p.z - PC_ROW(m20, m21, m22, *cv);
        if (velocity) {
            const rot_vec3 *wj = w + j;
            pc_vec4 om = {_mm256_setr_pd(wj[0].x, wj[1].x, wj[2].x, wj[3].x),
                          _mm256_setr_pd(wj[0].y, wj[1].y, wj[2].y, wj[3].y),
                          _mm256_setr_pd(wj[0].z, wj[1].z, wj[2].z, wj[3].z)};
            pc_vec4 wc = {om.y * cv->z - om.z * cv->y, om.z * cv->x - om.x * cv->z,
                          om.x * cv->y - om.y * cv->x};
            dp.x = dp.x - PC_ROW(m00, m01, m02, wc);
            dp.y = dp.y - PC_ROW(m10, m11, m12, wc);
            dp.z = dp.z - PC_ROW(m20, m21, m22, wc);
        }
    }
    pc_store3(p.x, p.y, p.z, &pose[j].t.x, &pose[j + 1].t.x, &pose[j + 2].t.x,
              &pose[j + 3].t.x);
    if (velocity)
        pc_store3(dp.x, dp.y, dp.z, &velocity[j].x, &velocity[j + 1].x, &velocity[j + 2].x,
                  &velocity[j + 3].x);
    return 1;
}

size_t rot_i_pose_run_avx2(const rot_i_cubic_knot *sk, double ti, int linear, int body,
                           rot_vec3 c, const double *t, const rot_quat *q, const rot_vec3 *w,
                           size_t e, rot_pose *pose, rot_vec3 *velocity)
{
    if (e < 4)
        return 0;
    const pc_vec4 cv = {pc_splat(c.x), pc_splat(c.y), pc_splat(c.z)};
    for (size_t j = 0; j < e; j += 4) {
        /* the last group overlaps the done samples (the same bits again) */
        size_t g = j + 4 <= e ? j : e - 4;
        if (!pc_group(sk, ti, linear, body, &cv, t, q, w, g, pose, velocity))
            return g;
    }
    return e;
}

#else
typedef int rot_i_pose_curve_avx2_unused; /* ISO C: no empty translation unit */
#endif
