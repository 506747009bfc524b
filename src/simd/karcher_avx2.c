/*
 * simd/karcher_avx2.c -- the fast path of the KARCHER window kernel
 * (simd/karcher_kernel.h) in four AVX2 lanes, for the batch loop of
 * src/smooth_karcher.c (compiled with -mavx2 -mfma; ROTKIT_AVX2_SOURCES).
 * No FMA: contraction is off and none is written, so every lane performs
 * the operations of the two-lane kernel and gives its bits.
 */
#include "smooth_karcher.h"

#include "simd/dispatch.h"
#include "simd/karcher_lanes.h"

#if ROT_I_BUILD_AVX2
#include <immintrin.h>

static inline __m256d kw_signbits4(void)
{
    return _mm256_castsi256_pd(_mm256_set1_epi64x((long long)ROT_I_SIGN_BIT));
}

static inline __m256d kw_mask4(unsigned bits)
{
    const __m256i b = _mm256_set_epi64x(8, 4, 2, 1);
    return _mm256_castsi256_pd(
        _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x((long long)bits), b), b));
}

static inline double kw_lane4(__m256d v, int h)
{
    double t[4];
    _mm256_storeu_pd(t, v);
    return t[h];
}

#define ROT_I_KW_FN kw_fast4
#define ROT_I_KW_V __m256d
#define ROT_I_KW_M __m256d
#define ROT_I_KW_N 4
#define ROT_I_KW_NV 2
#define ROT_I_KW_ADD(a, b) _mm256_add_pd(a, b)
#define ROT_I_KW_SUB(a, b) _mm256_sub_pd(a, b)
#define ROT_I_KW_MUL(a, b) _mm256_mul_pd(a, b)
#define ROT_I_KW_DIV(a, b) _mm256_div_pd(a, b)
#define ROT_I_KW_SQRT(a) _mm256_sqrt_pd(a)
#define ROT_I_KW_ABS(a) _mm256_andnot_pd(kw_signbits4(), a)
#define ROT_I_KW_K(c) _mm256_set1_pd(c)
#define ROT_I_KW_XORSIGN(a, b) _mm256_xor_pd(a, _mm256_and_pd(b, kw_signbits4()))
#define ROT_I_KW_GT(a, b) _mm256_cmp_pd(a, b, _CMP_GT_OQ)
#define ROT_I_KW_LT(a, b) _mm256_cmp_pd(a, b, _CMP_LT_OQ)
#define ROT_I_KW_LE(a, b) _mm256_cmp_pd(a, b, _CMP_LE_OQ)
#define ROT_I_KW_AND(a, b) _mm256_and_pd(a, b)
#define ROT_I_KW_TRUE() _mm256_castsi256_pd(_mm256_set1_epi64x(-1))
#define ROT_I_KW_SELECT(m, a, b) _mm256_blendv_pd(b, a, m)
#define ROT_I_KW_LD(p, d) ((d) ? _mm256_loadu_pd(p) : _mm256_broadcast_sd(p))
#define ROT_I_KW_BITS(m) ((unsigned)_mm256_movemask_pd(m))
#define ROT_I_KW_MASK(b) kw_mask4(b)
#define ROT_I_KW_LANE(v, h) kw_lane4(v, h)
#include "simd/karcher_kernel.h"

unsigned rot_i_karcher_fast_avx2(const rot_i_kw_pair *pr, int np, const double *w, size_t m,
                                 double wsum, size_t centre, double tol, int max_iter,
                                 rot_quat *out, int *it, double *step)
{
    return kw_fast4(pr, np, 1, w, m, wsum, centre, tol, max_iter, out, it, step);
}
#else
typedef int rot_i_karcher_avx2_unused;
#endif
