/*
 * simd/quat4.h -- the small lane API of the averaging and smoothing loops
 * (not installed): a quaternion in lanes (rot_i_q4: load, store, add,
 * scale, multiply-add, flip sign, dot) and a pair of doubles, one lane per
 * sample (rot_i_d2, with masks rot_i_m2), for the loops that take two
 * samples at a time.
 *
 * One implementation per instruction set, chosen here:
 *   quat4_sse2.h    x86 SSE2 intrinsics (also MSVC; ROTKIT_NO_SSE2 skips it)
 *   quat4_vext.h    GCC/Clang vector extensions (NEON, other targets)
 *   quat4_scalar.h  plain C: the reference, and the one used when
 *                   ROTKIT_NO_SIMD is defined or nothing else applies.
 * Every operation is defined by the scalar reference: each lane is one
 * correctly rounded IEEE operation, in the order written there (no fused
 * multiply-add, no reassociation), so every implementation gives the same
 * bits. The algorithms (mean_*.c, smooth_*.c) use only this API and
 * contain no instruction-set code.
 */
#ifndef ROTKIT_SIMD_QUAT4_H
#define ROTKIT_SIMD_QUAT4_H

#include "rotkit.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* The sign bit of a double, as the flip operand of rot_i_q4_flip. */
#define ROT_I_SIGN_BIT ((uint64_t)1 << 63)

/* The bits of a double and back (memcpy: no aliasing questions). */
static inline uint64_t rot_i_bits(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static inline double rot_i_from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static inline uint64_t rot_i_sign_bit(double x)
{
    return rot_i_bits(x) & ROT_I_SIGN_BIT;
}

#if !defined(ROTKIT_NO_SIMD) && !defined(ROTKIT_NO_SSE2) && \
    (defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2))
#include "quat4_sse2.h"
#elif !defined(ROTKIT_NO_SIMD) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(ROTKIT_NO_VECTOR_EXT)
#include "quat4_vext.h"
#else
#include "quat4_scalar.h"
#endif

#endif /* ROTKIT_SIMD_QUAT4_H */
