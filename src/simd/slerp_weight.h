/*
 * simd/slerp_weight.h -- the slerp weight formula of simd/slerp_core.h,
 * for any lane type (not installed).
 */
#ifndef ROTKIT_SIMD_SLERP_WEIGHT_H
#define ROTKIT_SIMD_SLERP_WEIGHT_H

/* The weight of one endpoint (Shoemake's sin(x W)/sin W, with W/sin W =
 * 4 g and x^2 W^2 = g^2 (4 u v x^2); x = 1 - t for a, t for b), written
 * once for any lane type T with C operators: one weight a lane, or, for
 * the double instantiation, both weights in one pair of lanes (x = (1 - t,
 * t): the same operations, the same bits). Defines
 *   static inline T NAME(T x, T uv4, T g2, T g4),
 * uv4 = 4 u v, g2 = g^2, g4 = 4 g, SINC the sinc of T. The factors
 * without g are formed while the division runs: g is two products from
 * the sine's argument and one from the weight. */
#define ROT_I_SLERP_WEIGHT_DEFINE(T, NAME, SINC)                                              \
    static inline T NAME(T x, T uv4, T g2, T g4)                                          \
    {                                                                                     \
        return SINC(g2 * (uv4 * (x * x))) * (x * g4);                                     \
    }
#define ROT_I_SLERP_CAT_(a, b) a##b
#define ROT_I_SLERP_CAT(a, b) ROT_I_SLERP_CAT_(a, b)


#endif /* ROTKIT_SIMD_SLERP_WEIGHT_H */
