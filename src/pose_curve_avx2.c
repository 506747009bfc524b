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
#include "simd/trig_lanes.h"

#if ROT_I_BUILD_AVX2

#include <immintrin.h>

#include "simd/avx2_t4.h"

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
static inline __attribute__((always_inline)) void pc_store3(__m256d x, __m256d y, __m256d z, double *d0, double *d1,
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
static inline __attribute__((always_inline)) pc_vec4 pc_value(const rot_i_cubic_knot *sk, int linear, __m256d u)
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
static inline __attribute__((always_inline)) pc_vec4 pc_velocity(const rot_i_cubic_knot *sk, __m256d u)
{
    const rot_vec3 *k = sk->c;
    pc_vec4 d;
    d.x = pc_splat(k[0].x) + u * (pc_splat(2.0 * k[1].x) + u * pc_splat(3.0 * k[2].x));
    d.y = pc_splat(k[0].y) + u * (pc_splat(2.0 * k[1].y) + u * pc_splat(3.0 * k[2].y));
    d.z = pc_splat(k[0].z) + u * (pc_splat(2.0 * k[1].z) + u * pc_splat(3.0 * k[2].z));
    return d;
}

/* The poses of samples j .. j+3 from their rotations' lanes x, y, z, wq
 * (pose[j .. j+3].q already stored) and times' offsets u = t - ti; om the
 * rates' lanes (read with velocity and a body point only). Returns 0
 * (positions not written) when a squared norm is outside the safe range
 * and the body point needs R(q). */
static inline __attribute__((always_inline)) int pc_pose_lanes(const rot_i_cubic_knot *sk, int linear, int body,
                                const pc_vec4 *cv, __m256d u, __m256d x, __m256d y, __m256d z,
                                __m256d wq, const pc_vec4 *om, size_t j, rot_pose *pose,
                                rot_vec3 *velocity)
{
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
            pc_vec4 wc = {om->y * cv->z - om->z * cv->y, om->z * cv->x - om->x * cv->z,
                          om->x * cv->y - om->y * cv->x};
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


/* Samples j .. j+3 of a run (rotations q[j ..] given). Returns 0 (the
 * rotations written, nothing else) when a squared norm is outside the
 * safe range and the body point needs R(q). */
static inline __attribute__((always_inline)) int pc_group(const rot_i_cubic_knot *sk, double ti, int linear, int body,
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
    __m256d x = pc_splat(0.0), y = x, z = x, wq = x;
    pc_vec4 om = {x, x, x};
    if (body) {
        rot_i_avx2_t4(a0, a1, a2, a3, &x, &y, &z, &wq);
        if (velocity) {
            const rot_vec3 *wj = w + j;
            om.x = _mm256_setr_pd(wj[0].x, wj[1].x, wj[2].x, wj[3].x);
            om.y = _mm256_setr_pd(wj[0].y, wj[1].y, wj[2].y, wj[3].y);
            om.z = _mm256_setr_pd(wj[0].z, wj[1].z, wj[2].z, wj[3].z);
        }
    }
    return pc_pose_lanes(sk, linear, body, cv, u, x, y, z, wq, &om, j, pose, velocity);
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

/* ---- The fused SLERP pass ---------------------------------------------
 * The SLERP segment kernel's sample (simd/slerp_seg_core.h, the one copy,
 * with simd/trig_lanes.h's polynomials) in this file's lanes: each lane
 * the double instantiation's operations, so the rotations are
 * rot_curve_eval_n's (slerp_run's) bit for bit, kept in lanes for R(q) c
 * instead of a round trip through a buffer. */
ROT_I_TRIG_LANES_DEFINE(__m256d, pc_sinc_z, pc_cos_z)
#define ROT_I_LANE __m256d
#define ROT_I_LANE_SINC(z) pc_sinc_z(z)
#define ROT_I_LANE_COS(z) pc_cos_z(z)
#define ROT_I_SLERP_SEG_CORE pc_seg_core
#include "simd/slerp_seg_core.h"
#undef ROT_I_LANE
#undef ROT_I_LANE_SINC
#undef ROT_I_LANE_COS

typedef struct pc_q4 {
    __m256d x, y, z, w;
} pc_q4;

/* The rotations' lanes at times tv */
static inline __attribute__((always_inline)) pc_q4 pc_slerp_q(const rot_i_slerp_seg *s, __m256d tv)
{
    pc_q4 r;
    pc_seg_core(s, tv, &r.x, &r.y, &r.z, &r.w);
    return r;
}

/* The samples at times tv (slots j .. j+3) from their rotations' lanes r:
 * the rotations stored, then the rest (pc_pose_lanes' return). */
static inline __attribute__((always_inline)) int pc_slerp_store(const rot_i_slerp_seg *s, const rot_i_cubic_knot *sk,
                                 int linear, int body, const pc_vec4 *cv, const pc_vec4 *om,
                                 __m256d tv, const pc_q4 *r, size_t j, rot_pose *pose,
                                 rot_vec3 *velocity)
{
    __m256d r0, r1, r2, r3;
    rot_i_avx2_t4(r->x, r->y, r->z, r->w, &r0, &r1, &r2, &r3);
    _mm256_storeu_pd(&pose[j].q.x, r0);
    _mm256_storeu_pd(&pose[j + 1].q.x, r1);
    _mm256_storeu_pd(&pose[j + 2].q.x, r2);
    _mm256_storeu_pd(&pose[j + 3].q.x, r3);
    return pc_pose_lanes(sk, linear, body, cv, tv - pc_splat(s->t0), r->x, r->y, r->z, r->w, om,
                         j, pose, velocity);
}

static inline __attribute__((always_inline)) int pc_slerp_group(const rot_i_slerp_seg *s, const rot_i_cubic_knot *sk,
                                 int linear, int body, const pc_vec4 *cv, const pc_vec4 *om,
                                 __m256d tv, size_t j, rot_pose *pose, rot_vec3 *velocity)
{
    pc_q4 r = pc_slerp_q(s, tv);
    return pc_slerp_store(s, sk, linear, body, cv, om, tv, &r, j, pose, velocity);
}

/* The lanes of times tv in [t0, lim), as bits */
static inline int pc_in(__m256d tv, double t0, double lim)
{
    return _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(tv, pc_splat(t0), _CMP_GE_OQ),
                                            _mm256_cmp_pd(tv, pc_splat(lim), _CMP_LT_OQ)));
}

size_t rot_i_pose_slerp_run_avx2(const rot_i_slerp_seg *s, const rot_i_cubic_knot *sk,
                                 int linear, int body, rot_vec3 c, rot_vec3 w, const double *t,
                                 size_t m, rot_pose *pose, rot_vec3 *velocity, int *complete)
{
    *complete = 1;
    if (m < 4) {
        *complete = 0;
        return 0;
    }
    const double t0 = s->t0, lim = s->lim;
    const pc_vec4 cv = {pc_splat(c.x), pc_splat(c.y), pc_splat(c.z)};
    const pc_vec4 om = {pc_splat(w.x), pc_splat(w.y), pc_splat(w.z)};
    size_t i = 0;
    /* software-pipelined while whole groups stay in the segment: the next
     * group's rotations are computed before this group's poses (two
     * independent chains in flight: one group alone waits on its
     * polynomial, then on its division) */
    __m256d tv = _mm256_loadu_pd(t);
    if (pc_in(tv, t0, lim) == 0xF && m >= 8) {
        pc_q4 r = pc_slerp_q(s, tv);
        for (;;) {
            __m256d tn = _mm256_loadu_pd(t + i + 4);
            int inn = pc_in(tn, t0, lim);
            pc_q4 rn = pc_slerp_q(s, tn); /* lanes past the segment: no meaning, not kept */
            if (!pc_slerp_store(s, sk, linear, body, &cv, &om, tv, &r, i, pose, velocity)) {
                *complete = 0;
                return i;
            }
            i += 4;
            if (inn != 0xF) {
                if ((inn & 1) &&
                    !pc_slerp_store(s, sk, linear, body, &cv, &om, tn, &rn, i, pose, velocity)) {
                    *complete = 0;
                    return i;
                }
                return i + (size_t)__builtin_ctz((unsigned)~inn);
            }
            if (i + 8 > m) { /* group i (all inside) stored below */
                if (!pc_slerp_store(s, sk, linear, body, &cv, &om, tn, &rn, i, pose, velocity)) {
                    *complete = 0;
                    return i;
                }
                i += 4;
                break;
            }
            tv = tn;
            r = rn;
        }
    }
    /* the loop of simd/slerp_seg_kernel.h: whole groups, the run's end the
     * one data-dependent exit, a group with samples past the segment
     * stored whole (the caller overwrites those later), the last group
     * moved back to end at m (the same bits again) */
    for (; i + 4 <= m; i += 4) {
        tv = _mm256_loadu_pd(t + i);
        int in = pc_in(tv, t0, lim);
        if (in != 0xF) {
            if ((in & 1) && !pc_slerp_group(s, sk, linear, body, &cv, &om, tv, i, pose, velocity))
                break;
            return i + (size_t)__builtin_ctz((unsigned)~in);
        }
        if (!pc_slerp_group(s, sk, linear, body, &cv, &om, tv, i, pose, velocity))
            break;
    }
    if (i + 4 > m && i < m) {
        size_t g = m - 4;
        tv = _mm256_loadu_pd(t + g);
        int in = pc_in(tv, t0, lim);
        if (pc_slerp_group(s, sk, linear, body, &cv, &om, tv, g, pose, velocity))
            return in != 0xF ? g + (size_t)__builtin_ctz((unsigned)~in) : m;
        i = g;
    } else if (i + 4 > m) {
        return m;
    }
    *complete = 0; /* a group refused at i: the samples before it done */
    return i;
}

#else
typedef int rot_i_pose_curve_avx2_unused; /* ISO C: no empty translation unit */
#endif
