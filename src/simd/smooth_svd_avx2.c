/*
 * simd/smooth_svd_avx2.c -- the SVD smoothing window on AVX2: four
 * neighbouring windows at once, one per lane, by the kernel of
 * simd/smooth_svd_kernel.h (see src/smooth_window.c for the method).
 * Compiled with -mavx2 -mfma (CMake's ROTKIT_AVX2_SOURCES), called only
 * when the dispatch chose AVX2. No fused multiply-add (contraction is off
 * and none is written): each lane does the operations of the 2-lane
 * kernel, so every window has the bits it has on every other target.
 */
#include "internal.h"
#include "numerics.h"

#include "simd/smooth_svd_lanes.h"

#if ROT_I_BUILD_AVX2
#include <immintrin.h>

#define SV __m256d
#define SV_W 4
#define SV_SPLAT(x) _mm256_set1_pd(x)
#define SV_ADD(a, b) _mm256_add_pd(a, b)
#define SV_SUB(a, b) _mm256_sub_pd(a, b)
#define SV_MUL(a, b) _mm256_mul_pd(a, b)
#define SV_DIV(a, b) _mm256_div_pd(a, b)
#define SV_SQRT(a) _mm256_sqrt_pd(a)
#define SV_ABS(a) _mm256_andnot_pd(_mm256_set1_pd(-0.0), a)
#define SV_XORSIGN(a, b) _mm256_xor_pd(a, _mm256_and_pd(_mm256_set1_pd(-0.0), b))
#define SV_LT(a, b) _mm256_cmp_pd(a, b, _CMP_LT_OQ)
#define SV_LE(a, b) _mm256_cmp_pd(a, b, _CMP_LE_OQ)
#define SV_GT(a, b) _mm256_cmp_pd(a, b, _CMP_GT_OQ)
#define SV_AND(m, n) _mm256_and_pd(m, n)
#define SV_ALL(m) (_mm256_movemask_pd(m) == 15)
#define SV_LANE(v, i) svd_lane(v, i)
/* four consecutive quaternions (stride 1, the only one used here) as
 * lanes: 128-bit halves q0 | q2 and q1 | q3, then one unpack per
 * component */
#define SV_LOADQ(q, stride, ox, oy, oz, ow)                                                    \
    do {                                                                                     \
        const double *p_ = &(q)->x;                                                          \
        (void)(stride);                                                                      \
        __m256d a02_ = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p_)),        \
                                            _mm_loadu_pd(p_ + 8), 1);                        \
        __m256d a13_ = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p_ + 4)),    \
                                            _mm_loadu_pd(p_ + 12), 1);                       \
        __m256d b02_ = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p_ + 2)),    \
                                            _mm_loadu_pd(p_ + 10), 1);                       \
        __m256d b13_ = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p_ + 6)),    \
                                            _mm_loadu_pd(p_ + 14), 1);                       \
        ox = _mm256_unpacklo_pd(a02_, a13_);                                                  \
        oy = _mm256_unpackhi_pd(a02_, a13_);                                                  \
        oz = _mm256_unpacklo_pd(b02_, b13_);                                                  \
        ow = _mm256_unpackhi_pd(b02_, b13_);                                                  \
    } while (0)
#define SV_GROUP svd_quad

static inline double svd_lane(__m256d v, int i)
{
    double t[4];
    _mm256_storeu_pd(t, v);
    return t[i];
}

#include "simd/smooth_svd_kernel.h"

int rot_i_smooth_svd_quad_avx2(const rot_quat *q, const double *w, size_t m, size_t centre,
                               double iw, double rule_g, rot_quat r[4], int *rule)
{
    return svd_quad(q, 1, w, m, centre, iw, rule_g, r, rule);
}

#else
typedef int rot_i_smooth_svd_avx2_unused;
#endif
