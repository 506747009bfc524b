/*
 * simd/quat4_sse2.h -- the lane API of simd/quat4.h with SSE2 intrinsics
 * (x86-64, and x86 with SSE2; GCC, Clang and MSVC). Include simd/quat4.h,
 * not this. Lane by lane the same IEEE operations as quat4_scalar.h.
 */
#ifndef ROTKIT_SIMD_QUAT4_SSE2_H
#define ROTKIT_SIMD_QUAT4_SSE2_H

#include <emmintrin.h>

#define ROT_I_Q4_IMPL "sse2"

/* ---- a quaternion in lanes: (x, y) and (z, w) ------------------------- */

typedef struct rot_i_q4 {
    __m128d xy, zw;
} rot_i_q4;

static inline __m128d rot_i_sse2_mask_(uint64_t s)
{
    double d;
    memcpy(&d, &s, sizeof d);
    return _mm_set1_pd(d);
}

static inline rot_i_q4 rot_i_q4_load(const rot_quat *q)
{
    rot_i_q4 r = {_mm_loadu_pd(&q->x), _mm_loadu_pd(&q->z)};
    return r;
}

static inline void rot_i_q4_store(rot_quat *q, rot_i_q4 a)
{
    _mm_storeu_pd(&q->x, a.xy);
    _mm_storeu_pd(&q->z, a.zw);
}

static inline rot_quat rot_i_q4_quat(rot_i_q4 a)
{
    rot_quat q;
    rot_i_q4_store(&q, a);
    return q;
}

static inline rot_i_q4 rot_i_q4_zero(void)
{
    rot_i_q4 r = {_mm_setzero_pd(), _mm_setzero_pd()};
    return r;
}

static inline rot_i_q4 rot_i_q4_add(rot_i_q4 a, rot_i_q4 b)
{
    rot_i_q4 r = {_mm_add_pd(a.xy, b.xy), _mm_add_pd(a.zw, b.zw)};
    return r;
}

static inline rot_i_q4 rot_i_q4_scale(rot_i_q4 a, double s)
{
    __m128d k = _mm_set1_pd(s);
    rot_i_q4 r = {_mm_mul_pd(k, a.xy), _mm_mul_pd(k, a.zw)};
    return r;
}

static inline rot_i_q4 rot_i_q4_madd(rot_i_q4 acc, double s, rot_i_q4 a)
{
    __m128d k = _mm_set1_pd(s);
    rot_i_q4 r = {_mm_add_pd(acc.xy, _mm_mul_pd(k, a.xy)), _mm_add_pd(acc.zw, _mm_mul_pd(k, a.zw))};
    return r;
}

static inline rot_i_q4 rot_i_q4_flip(rot_i_q4 a, uint64_t s)
{
    __m128d m = rot_i_sse2_mask_(s);
    rot_i_q4 r = {_mm_xor_pd(a.xy, m), _mm_xor_pd(a.zw, m)};
    return r;
}

static inline rot_i_q4 rot_i_q4_unflip(rot_i_q4 a, uint64_t s)
{
    rot_i_q4 r = rot_i_q4_flip(a, s);
    r.xy = _mm_add_pd(r.xy, _mm_setzero_pd());
    r.zw = _mm_add_pd(r.zw, _mm_setzero_pd());
    return r;
}

static inline double rot_i_q4_dot(rot_i_q4 a, rot_i_q4 b)
{
    __m128d p = _mm_add_pd(_mm_mul_pd(a.xy, b.xy), _mm_mul_pd(a.zw, b.zw));
    return _mm_cvtsd_f64(p) + _mm_cvtsd_f64(_mm_unpackhi_pd(p, p));
}

/* ---- a pair of doubles, one lane per sample ------------------------------ */

typedef __m128d rot_i_d2;
typedef __m128d rot_i_m2; /* all ones / all zeros per lane */

static inline rot_i_d2 rot_i_d2_set(double a, double b)
{
    return _mm_set_pd(b, a);
}

static inline rot_i_d2 rot_i_d2_splat(double a)
{
    return _mm_set1_pd(a);
}

static inline double rot_i_d2_lane0(rot_i_d2 a)
{
    return _mm_cvtsd_f64(a);
}

static inline double rot_i_d2_lane1(rot_i_d2 a)
{
    return _mm_cvtsd_f64(_mm_unpackhi_pd(a, a));
}

static inline rot_i_d2 rot_i_d2_add(rot_i_d2 a, rot_i_d2 b)
{
    return _mm_add_pd(a, b);
}

static inline rot_i_d2 rot_i_d2_sub(rot_i_d2 a, rot_i_d2 b)
{
    return _mm_sub_pd(a, b);
}

static inline rot_i_d2 rot_i_d2_mul(rot_i_d2 a, rot_i_d2 b)
{
    return _mm_mul_pd(a, b);
}

static inline rot_i_d2 rot_i_d2_div(rot_i_d2 a, rot_i_d2 b)
{
    return _mm_div_pd(a, b);
}

static inline rot_i_d2 rot_i_d2_sqrt(rot_i_d2 a)
{
    return _mm_sqrt_pd(a);
}

static inline rot_i_d2 rot_i_d2_abs(rot_i_d2 a)
{
    return _mm_andnot_pd(_mm_set1_pd(-0.0), a);
}

static inline rot_i_d2 rot_i_d2_xorsign(rot_i_d2 a, rot_i_d2 b)
{
    return _mm_xor_pd(a, _mm_and_pd(b, _mm_set1_pd(-0.0)));
}

static inline rot_i_m2 rot_i_d2_gt(rot_i_d2 a, rot_i_d2 b)
{
    return _mm_cmpgt_pd(a, b);
}

static inline rot_i_m2 rot_i_d2_lt(rot_i_d2 a, rot_i_d2 b)
{
    return _mm_cmplt_pd(a, b);
}

static inline rot_i_m2 rot_i_d2_le(rot_i_d2 a, rot_i_d2 b)
{
    return _mm_cmple_pd(a, b);
}

static inline rot_i_m2 rot_i_m2_and(rot_i_m2 a, rot_i_m2 b)
{
    return _mm_and_pd(a, b);
}

static inline rot_i_m2 rot_i_m2_true(void)
{
    __m128d z = _mm_setzero_pd();
    return _mm_cmpeq_pd(z, z);
}

static inline int rot_i_m2_all(rot_i_m2 a)
{
    return _mm_movemask_pd(a) == 3;
}

static inline rot_i_d2 rot_i_d2_select(rot_i_m2 m, rot_i_d2 a, rot_i_d2 b)
{
    return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b));
}

static inline void rot_i_q4_transpose2(rot_i_q4 a, rot_i_q4 b, rot_i_d2 *x, rot_i_d2 *y,
                                       rot_i_d2 *z, rot_i_d2 *w)
{
    *x = _mm_unpacklo_pd(a.xy, b.xy);
    *y = _mm_unpackhi_pd(a.xy, b.xy);
    *z = _mm_unpacklo_pd(a.zw, b.zw);
    *w = _mm_unpackhi_pd(a.zw, b.zw);
}

#endif /* ROTKIT_SIMD_QUAT4_SSE2_H */
