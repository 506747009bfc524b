/*
 * simd/slerp_sse2.c -- rot_slerp_n on SSE2: 2 elements per group (see
 * simd/slerp_lanes.h, simd/slerp_kernel.h). GCC/Clang vector extensions
 * for the arithmetic, SSE2 intrinsics for the transposes.
 */
#include "internal.h"

#include "simd/slerp_lanes.h"

#if ROT_I_BUILD_SSE2
#if defined(__GNUC__) || defined(__clang__)
#include <emmintrin.h>

typedef double rot_i_v2d __attribute__((vector_size(16)));
typedef __typeof__((rot_i_v2d){0.0, 0.0} < 0.0) rot_i_v2l; /* the mask type of comparisons */

#define KV rot_i_v2d
#define KM rot_i_v2l
#define KW 2
#define K_LOAD4(p, x, y, z, w)                                             \
    do {                                                                   \
        __m128d r0 = _mm_loadu_pd(p), r1 = _mm_loadu_pd((p) + 2);          \
        __m128d r2 = _mm_loadu_pd((p) + 4), r3 = _mm_loadu_pd((p) + 6);    \
        x = (KV)_mm_unpacklo_pd(r0, r2);                                   \
        y = (KV)_mm_unpackhi_pd(r0, r2);                                   \
        z = (KV)_mm_unpacklo_pd(r1, r3);                                   \
        w = (KV)_mm_unpackhi_pd(r1, r3);                                   \
    } while (0)
#define K_STORE4(p, x, y, z, w)                                                    \
    do {                                                                           \
        _mm_storeu_pd((p), _mm_unpacklo_pd((__m128d)(x), (__m128d)(y)));           \
        _mm_storeu_pd((p) + 2, _mm_unpacklo_pd((__m128d)(z), (__m128d)(w)));       \
        _mm_storeu_pd((p) + 4, _mm_unpackhi_pd((__m128d)(x), (__m128d)(y)));       \
        _mm_storeu_pd((p) + 6, _mm_unpackhi_pd((__m128d)(z), (__m128d)(w)));       \
    } while (0)
#define K_LOADT(p) ((KV)_mm_loadu_pd(p))
#define K_ALL(m) (_mm_movemask_pd((__m128d)(m)) == 3)
#define K_NAME rot_i_slerp_n_sse2
#include "simd/slerp_kernel.h"
#define K_BITS(m) _mm_movemask_pd((__m128d)(m))
#define K_SEG_NAME rot_i_slerp_seg_sse2
#include "simd/slerp_seg_kernel.h"

#else /* SSE2 without GCC/Clang vector extensions (MSVC): the scalar loop */
void rot_i_slerp_n_sse2(const rot_quat *a, const rot_quat *b, const double *t, size_t n,
                        rot_quat *out)
{
    rot_i_slerp_n_scalar(a, b, t, n, out);
}

size_t rot_i_slerp_seg_sse2(const rot_i_slerp_seg *s, const double *t, size_t m, rot_quat *q)
{
    return rot_i_slerp_seg_scalar(s, t, m, q);
}
#endif
#else
/* ISO C forbids an empty translation unit */
typedef int rot_i_slerp_sse2_unused;
#endif
