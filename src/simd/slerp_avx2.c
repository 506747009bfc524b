/*
 * simd/slerp_avx2.c -- rot_slerp_n on AVX2: 4 elements per group (see
 * simd/slerp_lanes.h, simd/slerp_kernel.h); the SLERP curve's segment
 * kernel; and one rot_slerp per call (simd/slerp_one.h) in the VEX
 * encoding. Compiled with -mavx2 -mfma
 * (CMake's ROTKIT_AVX2_SOURCES), called only when the dispatch chose
 * AVX2. No fused multiply-add here (contraction is off and none is
 * written): the bits are the scalar reference's, which rot_slerp_n's
 * contract (= rot_slerp, bit for bit) needs.
 */
#include "internal.h"

#include "simd/slerp_lanes.h"

#if ROT_I_BUILD_AVX2
#include <immintrin.h>

#include "simd/avx2_t4.h"

typedef double rot_i_v4d __attribute__((vector_size(32)));
typedef __typeof__((rot_i_v4d){0.0, 0.0, 0.0, 0.0} < 0.0) rot_i_v4l; /* the mask type of comparisons */

#define KV rot_i_v4d
#define KM rot_i_v4l
#define KW 4
#define K_LOAD4(p, x, y, z, w)                                                  \
    do {                                                                        \
        __m256d q0 = _mm256_loadu_pd(p), q1 = _mm256_loadu_pd((p) + 4);         \
        __m256d q2 = _mm256_loadu_pd((p) + 8), q3 = _mm256_loadu_pd((p) + 12);  \
        __m256d c0, c1, c2, c3;                                                 \
        rot_i_avx2_t4(q0, q1, q2, q3, &c0, &c1, &c2, &c3);                       \
        x = (KV)c0, y = (KV)c1, z = (KV)c2, w = (KV)c3;                         \
    } while (0)
#define K_STORE4(p, x, y, z, w)                                                 \
    do {                                                                        \
        __m256d c0, c1, c2, c3;                                                 \
        rot_i_avx2_t4((__m256d)(x), (__m256d)(y), (__m256d)(z), (__m256d)(w), &c0, \
                      &c1, &c2, &c3);                                           \
        _mm256_storeu_pd((p), c0);                                              \
        _mm256_storeu_pd((p) + 4, c1);                                          \
        _mm256_storeu_pd((p) + 8, c2);                                          \
        _mm256_storeu_pd((p) + 12, c3);                                         \
    } while (0)
#define K_LOADT(p) ((KV)_mm256_loadu_pd(p))
#define K_ALL(m) (_mm256_movemask_pd((__m256d)(m)) == 15)
#define K_NAME rot_i_slerp_n_avx2
#include "simd/slerp_kernel.h"
#define K_BITS(m) _mm256_movemask_pd((__m256d)(m))
#define K_SEG_NAME rot_i_slerp_seg_avx2
#include "simd/slerp_seg_kernel.h"

/* One rot_slerp (per call): simd/slerp_one.h's common case in this
 * file's encoding, the rest through src/slerp.c. */
#include "simd/slerp_one.h"

void rot_i_slerp_one_avx2(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    if (!rot_i_slerp1_try(a, b, t, out))
        rot_i_slerp_one_rest(a, b, t, out);
}

#else
typedef int rot_i_slerp_avx2_unused;
#endif
