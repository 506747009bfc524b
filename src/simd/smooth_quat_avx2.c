/*
 * simd/smooth_quat_avx2.c -- the QUAT row's chained window runs on AVX2
 * (see src/smooth_quat.c, "QUAT with chained signs"): 4 consecutive
 * outputs at a time, each window sum in one 256-bit register (one
 * quaternion), the 4 sums transposed so that their squared norms, square
 * roots and divisions take one instruction each. Compiled with -mavx2
 * -mfma (CMake's ROTKIT_AVX2_SOURCES), called only when the dispatch chose
 * AVX2. No fused multiply-add (contraction is off and none is written):
 * each lane does the scalar kernel's IEEE operations in its order
 * (chain_sum, rot_i_q4_unflip, normalize_canonical's safe branch), so the
 * outputs are the scalar reference's bits, as rot_smooth_ex == streaming
 * needs.
 */
#include "internal.h"

#include "simd/smooth_quat_avx2.h"

#if ROT_I_BUILD_AVX2
#include <immintrin.h>

#include "simd/avx2_t4.h"

/* chain_sum (w_0 v_0, then + w_j v_j; boxed: v_0, then + v_j), then
 * rot_i_q4_unflip with the centre's sign s */
static inline __m256d sum1(const rot_quat *win, const __m256d *wb, size_t m, int boxed,
                           uint64_t s)
{
    __m256d acc = _mm256_loadu_pd(&win[0].x);
    if (!boxed)
        acc = _mm256_mul_pd(wb[0], acc);
    for (size_t j = 1; j < m; j++) {
        __m256d a = _mm256_loadu_pd(&win[j].x);
        acc = boxed ? _mm256_add_pd(acc, a) : _mm256_add_pd(acc, _mm256_mul_pd(wb[j], a));
    }
    __m256d f = _mm256_castsi256_pd(_mm256_set1_epi64x((long long)s));
    return _mm256_add_pd(_mm256_xor_pd(acc, f), _mm256_setzero_pd());
}

static inline size_t run_impl(const rot_quat *win, const uint64_t *sg, const double *w,
                              size_t m, int boxed, size_t count, rot_quat *out)
{
    __m256d wb[ROT_I_SMOOTH_QUAT_AVX2_MAXW];
    for (size_t j = 0; j < m && !boxed; j++)
        wb[j] = _mm256_set1_pd(w[j]);
    const __m256d lo = _mm256_set1_pd(ROT_SAFE_SQ_MIN), hi = _mm256_set1_pd(ROT_SAFE_SQ_MAX);
    const __m256d one = _mm256_set1_pd(1.0), sgn = _mm256_set1_pd(-0.0);
    size_t t = 0;
    for (; t + 4 <= count; t += 4) {
        __m256d a0 = sum1(win + t, wb, m, boxed, sg[t]);
        __m256d a1 = sum1(win + t + 1, wb, m, boxed, sg[t + 1]);
        __m256d a2 = sum1(win + t + 2, wb, m, boxed, sg[t + 2]);
        __m256d a3 = sum1(win + t + 3, wb, m, boxed, sg[t + 3]);
        __m256d x, y, z, ww;
        rot_i_avx2_t4(a0, a1, a2, a3, &x, &y, &z, &ww);
        /* the order of rot_i_qdot */
        __m256d s2 = _mm256_add_pd(
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y)),
                          _mm256_mul_pd(z, z)),
            _mm256_mul_pd(ww, ww));
        __m256d ok = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(s2, lo, _CMP_GT_OQ),
                                                 _mm256_cmp_pd(s2, hi, _CMP_LT_OQ)),
                                   _mm256_cmp_pd(ww, _mm256_setzero_pd(), _CMP_NEQ_OQ));
        if (_mm256_movemask_pd(ok) != 15)
            break; /* the caller's scalar kernel takes this group */
        __m256d inv = _mm256_div_pd(one, _mm256_sqrt_pd(s2));
        __m256d k = _mm256_xor_pd(inv, _mm256_and_pd(ww, sgn)); /* copysign(inv, w) */
        x = _mm256_mul_pd(x, k);
        y = _mm256_mul_pd(y, k);
        z = _mm256_mul_pd(z, k);
        ww = _mm256_mul_pd(ww, k);
        rot_i_avx2_t4(x, y, z, ww, &a0, &a1, &a2, &a3);
        _mm256_storeu_pd(&out[t].x, a0);
        _mm256_storeu_pd(&out[t + 1].x, a1);
        _mm256_storeu_pd(&out[t + 2].x, a2);
        _mm256_storeu_pd(&out[t + 3].x, a3);
    }
    return t;
}

size_t rot_i_smooth_quat_run_avx2(const rot_quat *win, const uint64_t *sg, const double *w,
                                  size_t m, size_t count, rot_quat *out)
{
    if (m > ROT_I_SMOOTH_QUAT_AVX2_MAXW)
        return 0;
    if (!w) {
        switch (m) {
        case 3:
            return run_impl(win, sg, NULL, 3, 1, count, out);
        case 5:
            return run_impl(win, sg, NULL, 5, 1, count, out);
        default:
            return run_impl(win, sg, NULL, m, 1, count, out);
        }
    }
    switch (m) {
    case 3:
        return run_impl(win, sg, w, 3, 0, count, out);
    case 5:
        return run_impl(win, sg, w, 5, 0, count, out);
    default:
        return run_impl(win, sg, w, m, 0, count, out);
    }
}

/* The first pass, 4 samples at a time: each normalised as
 * rot_i_quat_normalize_near_unit does (e = rot_i_qdot(q, q) - 1, then
 * q rot_i_inv_sqrt_near_unit(e)) and linked as chain_link does (the link's
 * dot product in the order of rot_i_q4_dot, the sign bits XOR-chained, the
 * chain test). */
size_t rot_i_smooth_quat_link_avx2(const rot_quat *in, size_t count, size_t i0,
                                   rot_i_smooth_quat_chain_state *cs, rot_quat *v,
                                   uint64_t *sg, size_t *lb)
{
    const __m256d one = _mm256_set1_pd(1.0), lim = _mm256_set1_pd(ROT_I_NEAR_UNIT);
    const __m256d half = _mm256_set1_pd(0.5), c38 = _mm256_set1_pd(0.375);
    const __m256d sgn = _mm256_set1_pd(-0.0), th = _mm256_set1_pd(cs->t_h);
    __m256d px = _mm256_set1_pd(cs->up.x), py = _mm256_set1_pd(cs->up.y);
    __m256d pz = _mm256_set1_pd(cs->up.z), pw = _mm256_set1_pd(cs->up.w);
    uint64_t s = cs->s;
    size_t last_bad = cs->last_bad;
    size_t t = 0;
    for (; t + 4 <= count; t += 4) {
        const double *p = &in[t].x;
        __m256d x, y, z, w;
        rot_i_avx2_t4(_mm256_loadu_pd(p), _mm256_loadu_pd(p + 4), _mm256_loadu_pd(p + 8),
           _mm256_loadu_pd(p + 12), &x, &y, &z, &w);
        __m256d e = _mm256_sub_pd(
            _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y)),
                                        _mm256_mul_pd(z, z)),
                          _mm256_mul_pd(w, w)),
            one);
        if (_mm256_movemask_pd(_mm256_cmp_pd(_mm256_andnot_pd(sgn, e), lim, _CMP_LE_OQ)) != 15)
            break; /* the caller's loops take this group */
        __m256d inv = _mm256_sub_pd(one, _mm256_mul_pd(e, _mm256_sub_pd(half, _mm256_mul_pd(c38, e))));
        x = _mm256_mul_pd(x, inv);
        y = _mm256_mul_pd(y, inv);
        z = _mm256_mul_pd(z, inv);
        w = _mm256_mul_pd(w, inv);
        /* the predecessors u_(i-1): lanes shifted up by one, lane 0 from
         * the carry (px..pw hold u_(i-1) of the group's first in lane 3) */
        __m256d qx = _mm256_blend_pd(_mm256_permute4x64_pd(x, 0x90), px, 1);
        __m256d qy = _mm256_blend_pd(_mm256_permute4x64_pd(y, 0x90), py, 1);
        __m256d qz = _mm256_blend_pd(_mm256_permute4x64_pd(z, 0x90), pz, 1);
        __m256d qw = _mm256_blend_pd(_mm256_permute4x64_pd(w, 0x90), pw, 1);
        __m256d r = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, qx), _mm256_mul_pd(z, qz)),
                                  _mm256_add_pd(_mm256_mul_pd(y, qy), _mm256_mul_pd(w, qw)));
        int rb = _mm256_movemask_pd(r); /* sign bits */
        int good = _mm256_movemask_pd(_mm256_cmp_pd(_mm256_andnot_pd(sgn, r), th, _CMP_GT_OQ));
        uint64_t f[4];
        for (int j = 0; j < 4; j++) {
            s ^= (uint64_t)((rb >> j) & 1) << 63;
            f[j] = s;
            sg[t + (size_t)j] = s;
            last_bad = (good >> j) & 1 ? last_bad : i0 + t + (size_t)j;
            lb[t + (size_t)j] = last_bad;
        }
        px = _mm256_permute4x64_pd(x, 0xFF);
        py = _mm256_permute4x64_pd(y, 0xFF);
        pz = _mm256_permute4x64_pd(z, 0xFF);
        pw = _mm256_permute4x64_pd(w, 0xFF);
        __m256d fm = _mm256_castsi256_pd(_mm256_set_epi64x((long long)f[3], (long long)f[2],
                                                           (long long)f[1], (long long)f[0]));
        __m256d o0, o1, o2, o3;
        rot_i_avx2_t4(_mm256_xor_pd(x, fm), _mm256_xor_pd(y, fm), _mm256_xor_pd(z, fm),
           _mm256_xor_pd(w, fm), &o0, &o1, &o2, &o3);
        double *o = &v[t].x;
        _mm256_storeu_pd(o, o0);
        _mm256_storeu_pd(o + 4, o1);
        _mm256_storeu_pd(o + 8, o2);
        _mm256_storeu_pd(o + 12, o3);
    }
    cs->up.x = _mm256_cvtsd_f64(px);
    cs->up.y = _mm256_cvtsd_f64(py);
    cs->up.z = _mm256_cvtsd_f64(pz);
    cs->up.w = _mm256_cvtsd_f64(pw);
    cs->s = s;
    cs->last_bad = last_bad;
    return t;
}

#else
typedef int rot_i_smooth_quat_avx2_unused;
#endif
