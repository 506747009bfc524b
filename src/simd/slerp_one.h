/*
 * simd/slerp_one.h -- the common case of one rot_slerp, inline (not
 * installed): 0 < t < 1 and both inputs unit to within 8 eps in |q|^2
 * (used as given), straight into the double instantiation of
 * simd/slerp_core.h. Included by src/slerp.c (the portable build) and by
 * src/simd/slerp_avx2.c, where the same C compiled with -mavx2 gets the
 * VEX encoding (three-operand: no register copies, about a quarter fewer
 * instructions on the long chain) and, contraction being off, no fused
 * multiply-add: the same bits. Only static inline functions (see
 * simd/dispatch.h's rules).
 */
#ifndef ROTKIT_SIMD_SLERP_ONE_H
#define ROTKIT_SIMD_SLERP_ONE_H

#include "internal.h"
#include "simd/slerp_weight.h"
#include "simd/trig_lanes.h"

#if defined(__GNUC__) || defined(__clang__)
#define ROT_I_SLERP1_INLINE static inline __attribute__((always_inline))
#else
#define ROT_I_SLERP1_INLINE static inline
#endif

/* The core's sign operations on doubles, on the bit patterns with a mask
 * from d < 0 (all ones, else zero): no branch (compilers keep a ternary
 * on the sign of a.b as a jump, which goes either way at random for
 * random pairs). rot_i_slerp1_flip(d, x) = -x where d < 0, else x (the bits of
 * -1.0 * x); rot_i_slerp1_sel(d, x, y) = x where d < 0, else y. */
static inline uint64_t rot_i_slerp1_mask(double d)
{
    return (uint64_t)0 - (uint64_t)(d < 0.0);
}

#if (defined(__GNUC__) || defined(__clang__)) && !defined(ROTKIT_NO_SIMD)
/* The same bit operations in the floating-point registers (a generic
 * vector of two doubles, lane 0 used: a compare to a mask, and, or, xor),
 * sparing the trip through the integer registers on the long chain. */
typedef double rot_i_slerp1_d2 __attribute__((vector_size(16)));
typedef int64_t rot_i_slerp1_m2 __attribute__((vector_size(16)));

static inline double rot_i_slerp1_flip(double d, double x)
{
    rot_i_slerp1_d2 dv = {d, d}, xv = {x, x}, zv = {-0.0, -0.0};
    rot_i_slerp1_m2 m = dv < 0.0;
    return ((rot_i_slerp1_d2)((rot_i_slerp1_m2)xv ^ (m & (rot_i_slerp1_m2)zv)))[0];
}

static inline double rot_i_slerp1_sel(double d, double x, double y)
{
    rot_i_slerp1_d2 dv = {d, d}, xv = {x, x}, yv = {y, y};
    rot_i_slerp1_m2 m = dv < 0.0;
    return ((rot_i_slerp1_d2)((m & (rot_i_slerp1_m2)xv) | (~m & (rot_i_slerp1_m2)yv)))[0];
}
#else
static inline double rot_i_slerp1_flip(double d, double x)
{
    return rot_i_from_bits(rot_i_bits(x) ^ (rot_i_slerp1_mask(d) & UINT64_C(0x8000000000000000)));
}

static inline double rot_i_slerp1_sel(double d, double x, double y)
{
    uint64_t xb = rot_i_bits(x), yb = rot_i_bits(y);
    return rot_i_from_bits(yb ^ ((xb ^ yb) & rot_i_slerp1_mask(d)));
}
#endif

#if (defined(__GNUC__) || defined(__clang__)) && !defined(ROTKIT_NO_SIMD)
/* Both weights in one pair of lanes (simd/slerp_core.h's
 * ROT_I_LANE_WEIGHTS2): numerics.h's sinc on the pair (simd/trig_lanes.h,
 * lane by lane the scalar bits) and the one weight formula, so the long
 * chain after the division has half the instructions */
ROT_I_TRIG_LANES_DEFINE(rot_i_slerp1_d2, rot_i_slerp1_sinc2, rot_i_slerp1_cos2)
ROT_I_SLERP_WEIGHT_DEFINE(rot_i_slerp1_d2, rot_i_slerp1_weight2, rot_i_slerp1_sinc2)
#define ROT_I_LANE_WEIGHTS2(s, t, uv4, g2, g4, wa, wb)                                   \
    do {                                                                                 \
        rot_i_slerp1_d2 x2_ = {(s), (t)}, uv4_ = {(uv4), (uv4)}, g2_ = {(g2), (g2)},     \
                        g4_ = {(g4), (g4)};                                              \
        rot_i_slerp1_d2 w2_ = rot_i_slerp1_weight2(x2_, uv4_, g2_, g4_);                 \
        (wa) = w2_[0];                                                                   \
        (wb) = w2_[1];                                                                   \
    } while (0)
#endif
#define ROT_I_LANE double
#define ROT_I_LANE_FLIP(d, x) rot_i_slerp1_flip((d), (x))
#define ROT_I_LANE_SEL(d, x, y) rot_i_slerp1_sel((d), (x), (y))
#define ROT_I_LANE_PICK(u, a, r) ((u) == 0.0 ? (a) : (r))
#define ROT_I_LANE_SINC(z) rot_i_sinc_z(z)
#define ROT_I_SLERP_CORE rot_i_slerp1_core_inside
#include "simd/slerp_core.h"
#undef ROT_I_LANE
#undef ROT_I_LANE_FLIP
#undef ROT_I_LANE_SEL
#undef ROT_I_LANE_PICK
#undef ROT_I_LANE_SINC
#undef ROT_I_LANE_WEIGHTS2

/* The common case: returns 1 with *out written when 0 < t < 1 and both
 * inputs are unit to within 8 eps in |q|^2 (rot_slerp's rule for using an
 * input as given); else 0, nothing written (the caller takes the rest of
 * rot_slerp's sequence). Exactly what that sequence computes for such
 * inputs (the same test, the same core): the same bits. The inputs are
 * read into locals first: out may alias a or b. */
ROT_I_SLERP1_INLINE int rot_i_slerp1_try(const rot_quat *a, const rot_quat *b, double t,
                                         rot_quat *out)
{
    const double tol = 8.0 * DBL_EPSILON;
    double ax = a->x, ay = a->y, az = a->z, aw = a->w;
    double bx = b->x, by = b->y, bz = b->z, bw = b->w;
    /* rot_i_qdot's order, as slerp.c's slerp_fast_unit */
    double ea = (ax * ax + ay * ay + az * az + aw * aw) - 1.0;
    double eb = (bx * bx + by * by + bz * bz + bw * bw) - 1.0;
    if (!(t > 0.0 && t < 1.0 && fabs(ea) <= tol && fabs(eb) <= tol))
        return 0;
    double ox, oy, oz, ow;
    rot_i_slerp1_core_inside(ax, ay, az, aw, bx, by, bz, bw, t, &ox, &oy, &oz, &ow);
    out->x = ox;
    out->y = oy;
    out->z = oz;
    out->w = ow;
    return 1;
}

#endif /* ROTKIT_SIMD_SLERP_ONE_H */
