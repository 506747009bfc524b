/*
 * simd/avx2_t4.h -- the 4x4 transpose of AVX2 lanes (not installed; only
 * for the files of ROTKIT_AVX2_SOURCES, compiled with -mavx2): rows
 * (x, y, z, w) of 4 quaternions <-> 4 lanes of x, y, z, w, by unpack and
 * 128-bit permutes. Its own inverse. Moves only: no rounding.
 */
#ifndef ROTKIT_SIMD_AVX2_T4_H
#define ROTKIT_SIMD_AVX2_T4_H

#include <immintrin.h>

static inline void rot_i_avx2_t4(__m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d *o0,
                                 __m256d *o1, __m256d *o2, __m256d *o3)
{
    __m256d t0 = _mm256_unpacklo_pd(r0, r1);
    __m256d t1 = _mm256_unpackhi_pd(r0, r1);
    __m256d t2 = _mm256_unpacklo_pd(r2, r3);
    __m256d t3 = _mm256_unpackhi_pd(r2, r3);
    *o0 = _mm256_permute2f128_pd(t0, t2, 0x20);
    *o1 = _mm256_permute2f128_pd(t1, t3, 0x20);
    *o2 = _mm256_permute2f128_pd(t0, t2, 0x31);
    *o3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

#endif /* ROTKIT_SIMD_AVX2_T4_H */
