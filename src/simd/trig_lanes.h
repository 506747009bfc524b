/*
 * simd/trig_lanes.h -- the library's half-angle polynomials in lanes (not
 * installed): numerics.h's rot_i_sinc_z and rot_i_cos_z on the pair type
 * of simd/quat4.h (rot_i_d2, two samples at a time), from the same
 * coefficient tables in the same Estrin order, so each lane is bit for bit
 * the scalar function's value (every rot_i_d2 operation is one correctly
 * rounded IEEE operation, see simd/quat4.h). The one copy of this lane
 * form, shared by the curve kinds' batch paths (curve_bezier.c,
 * curve_spline.c) and, as ROT_I_TRIG_LANES_DEFINE, the dispatched
 * kernels (simd/slerp_kernel.h, simd/slerp_seg_kernel.h).
 */
#ifndef ROTKIT_SIMD_TRIG_LANES_H
#define ROTKIT_SIMD_TRIG_LANES_H

#include "numerics.h"
#include "simd/quat4.h"

/* c0 + c1 z, lane by lane (an Estrin pair of numerics.h: c[i] + c[i-1] * z) */
static inline rot_i_d2 rot_i_d2_lin(double c0, double c1, rot_i_d2 z)
{
    return rot_i_d2_add(rot_i_d2_splat(c0), rot_i_d2_mul(rot_i_d2_splat(c1), z));
}

/* *sh = rot_i_sinc_z(z), *ch = rot_i_cos_z(z), lane by lane, bit for bit
 * (z2, z4, z8 computed once for both, as each scalar form computes them).
 * Valid as the scalar forms: 0 <= z <= ROT_HALF_PI_SQ for full accuracy. */
static inline void rot_i_d2_sinc_cos_z(rot_i_d2 z, rot_i_d2 *sh, rot_i_d2 *ch)
{
    const double *s = rot_i_sinc_z_coef, *c = rot_i_cos_z_coef;
    rot_i_d2 z2 = rot_i_d2_mul(z, z), z4 = rot_i_d2_mul(z2, z2), z8 = rot_i_d2_mul(z4, z4);
    rot_i_d2 e0 = rot_i_d2_lin(s[8], s[7], z), e1 = rot_i_d2_lin(s[6], s[5], z),
             e2 = rot_i_d2_lin(s[4], s[3], z), e3 = rot_i_d2_lin(s[2], s[1], z);
    *sh = rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(e0, rot_i_d2_mul(e1, z2)),
                                    rot_i_d2_mul(rot_i_d2_add(e2, rot_i_d2_mul(e3, z2)), z4)),
                       rot_i_d2_mul(rot_i_d2_splat(s[0]), z8));
    rot_i_d2 f0 = rot_i_d2_lin(c[9], c[8], z), f1 = rot_i_d2_lin(c[7], c[6], z),
             f2 = rot_i_d2_lin(c[5], c[4], z), f3 = rot_i_d2_lin(c[3], c[2], z),
             f4 = rot_i_d2_lin(c[1], c[0], z);
    *ch = rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(f0, rot_i_d2_mul(f1, z2)),
                                    rot_i_d2_mul(rot_i_d2_add(f2, rot_i_d2_mul(f3, z2)), z4)),
                       rot_i_d2_mul(f4, z8));
}

/* The same two polynomials for a lane type with C operators: double, or a
 * GCC/Clang vector of doubles (the dispatched kernels of src/simd/slerp_<target>.c,
 * which cannot use the rot_i_d2 API of a fixed target). Defines
 *   static inline T SINC(T z)  (= rot_i_sinc_z lane by lane, bit for bit)
 *   static inline T COS(T z)   (= rot_i_cos_z lane by lane, bit for bit)
 * with numerics.h's tables and its order of operations. */
#define ROT_I_TRIG_LANES_DEFINE(T, SINC, COS)                                               \
    static inline T SINC(T z)                                                               \
    {                                                                                       \
        const double *c = rot_i_sinc_z_coef;                                                \
        T z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;                                           \
        T e0 = c[8] + c[7] * z, e1 = c[6] + c[5] * z, e2 = c[4] + c[3] * z,                 \
          e3 = c[2] + c[1] * z;                                                             \
        return ((e0 + e1 * z2) + (e2 + e3 * z2) * z4) + c[0] * z8;                          \
    }                                                                                       \
    static inline T COS(T z)                                                                \
    {                                                                                       \
        const double *c = rot_i_cos_z_coef;                                                 \
        T z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;                                           \
        T e0 = c[9] + c[8] * z, e1 = c[7] + c[6] * z, e2 = c[5] + c[4] * z,                 \
          e3 = c[3] + c[2] * z, e4 = c[1] + c[0] * z;                                       \
        return ((e0 + e1 * z2) + (e2 + e3 * z2) * z4) + e4 * z8;                            \
    }

#endif /* ROTKIT_SIMD_TRIG_LANES_H */
