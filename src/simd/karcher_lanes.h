/*
 * simd/karcher_lanes.h -- the pieces of the KARCHER iteration in two lanes
 * (simd/quat4.h's rot_i_d2; not installed): the product a b of two
 * quaternions in lanes and the rational Log. Each lane performs the IEEE
 * operations of the scalar reference in its order (rot_i_qmul,
 * rot_i_quat_log_rat of numerics.h; contraction off), so every lane gives
 * the scalar bits on every target. Used by rot_mean's KARCHER kernel
 * (src/mean_iter.c, two samples at a time) and by the KARCHER window
 * kernel of the smoothers (src/smooth_karcher.c, one window per lane).
 */
#ifndef ROTKIT_SIMD_KARCHER_LANES_H
#define ROTKIT_SIMD_KARCHER_LANES_H

#include "internal.h"
#include "simd/quat4.h"

/* Rounding floor of the KARCHER and MEDIAN iterations (src/mean_iter.c):
 * a step below this that no longer decreases is the noise of the sums. */
#define ROT_I_MEAN_STEP_FLOOR 1e-12

/* The stopping rule of KARCHER: the prediction of the next step. The
 * gradient iteration converges linearly with a ratio rho = step / prev
 * that is steady from the second step on (about the squared spread of the
 * data), so the distance still to go after this step is about
 * step rho / (1 - rho), the sum of the steps not taken. Converged when
 * that is <= tol (with this step taken), from the second step on (the
 * first has no observed rho); the rule of stop_rule that this replaces
 * also asked step <= tol, which cost one more iteration that only
 * confirmed. The rounding floor as in src/mean_iter.c's stop_rule. */
static inline int rot_i_karcher_stop(double step, double prev, double tol)
{
    if (!(step > 0.0))
        return 1;
    if (!isfinite(prev))
        return 0;
    double rho = step / prev;
    if (rho >= 1.0)
        return step <= ROT_I_MEAN_STEP_FLOOR;
    return step * rho <= tol * (1.0 - rho);
}

/* (rx, ry, rz, rw) = a b over any lane type T with the lane operations
 * ADD(a, b), SUB(a, b), MUL(a, b): lane by lane the bits of rot_i_qmul. */
#define ROT_I_KARCHER_QMUL_OPS(ADD, SUB, MUL, ax, ay, az, aw, bx, by, bz, bw, rx, ry, rz, rw) \
    do {                                                                                  \
        (rx) = ADD(ADD(MUL(aw, bx), MUL(ax, bw)), SUB(MUL(ay, bz), MUL(az, by)));         \
        (ry) = ADD(ADD(MUL(aw, by), MUL(ay, bw)), SUB(MUL(az, bx), MUL(ax, bz)));         \
        (rz) = ADD(ADD(MUL(aw, bz), MUL(az, bw)), SUB(MUL(ax, by), MUL(ay, bx)));         \
        (rw) = SUB(SUB(MUL(aw, bw), MUL(ax, bx)), ADD(MUL(ay, by), MUL(az, bz)));         \
    } while (0)

/* f = theta/|vec| = 2 Pt / (w Qt), the factor of the rational Log
 * (numerics.h's rot_i_quat_log_rat) of (x, y, z, w), with s = |vec|^2 and
 * c = w^2 (its range: rot_i_quat_log_rat_ok(s, c)), over any lane type T
 * with ADD, MUL, DIV and K(constant): lane by lane the scalar bits. */
#define ROT_I_KARCHER_LOGF_OPS(T, ADD, MUL, DIV, K, x, y, z, w, s, c, f)                  \
    do {                                                                              \
        (s) = ADD(ADD(MUL(x, x), MUL(y, y)), MUL(z, z));                              \
        (c) = MUL(w, w);                                                              \
        T pt_, qt_;                                                                   \
        ROT_I_ATANC_RAT_HOM_OPS(T, MUL, ADD, K, s, c, pt_, qt_);                      \
        (f) = DIV(MUL(K(2.0), pt_), MUL(w, qt_));                                     \
    } while (0)

#define ROT_I_KL_MUL(a, b) rot_i_d2_mul(a, b)
#define ROT_I_KL_ADD(a, b) rot_i_d2_add(a, b)
#define ROT_I_KL_SUB(a, b) rot_i_d2_sub(a, b)
#define ROT_I_KL_DIV(a, b) rot_i_d2_div(a, b)
#define ROT_I_KL_K(a) rot_i_d2_splat(a)

/* (rx, ry, rz, rw) = a b in two lanes (rot_i_d2). */
static inline void rot_i_karcher_qmul2(rot_i_d2 ax, rot_i_d2 ay, rot_i_d2 az, rot_i_d2 aw,
                                       rot_i_d2 bx, rot_i_d2 by, rot_i_d2 bz, rot_i_d2 bw,
                                       rot_i_d2 *rx, rot_i_d2 *ry, rot_i_d2 *rz, rot_i_d2 *rw)
{
    ROT_I_KARCHER_QMUL_OPS(ROT_I_KL_ADD, ROT_I_KL_SUB, ROT_I_KL_MUL, ax, ay, az, aw, bx, by, bz,
                           bw, *rx, *ry, *rz, *rw);
}

/* The rational Log of (x, y, z, w) in two lanes, |Log|^2 in *t2; *in: the
 * lanes inside its range (rot_i_quat_log_rat_ok: |q|^2 in (1/2, 2),
 * |vec|^2 <= w^2). */
static inline void rot_i_karcher_log2(rot_i_d2 x, rot_i_d2 y, rot_i_d2 z, rot_i_d2 w,
                                      rot_i_d2 *lx, rot_i_d2 *ly, rot_i_d2 *lz, rot_i_d2 *t2,
                                      rot_i_m2 *in)
{
    rot_i_d2 s, c, f;
    ROT_I_KARCHER_LOGF_OPS(rot_i_d2, ROT_I_KL_ADD, ROT_I_KL_MUL, ROT_I_KL_DIV, ROT_I_KL_K, x, y,
                           z, w, s, c, f);
    rot_i_d2 n2 = rot_i_d2_add(s, c);
    *in = rot_i_m2_and(rot_i_m2_and(rot_i_d2_gt(n2, rot_i_d2_splat(0.5)),
                                    rot_i_d2_lt(n2, rot_i_d2_splat(2.0))),
                       rot_i_d2_le(s, c));
    *t2 = rot_i_d2_mul(rot_i_d2_mul(f, f), s);
    *lx = rot_i_d2_mul(x, f);
    *ly = rot_i_d2_mul(y, f);
    *lz = rot_i_d2_mul(z, f);
}
#undef ROT_I_KL_MUL
#undef ROT_I_KL_ADD
#undef ROT_I_KL_SUB
#undef ROT_I_KL_DIV
#undef ROT_I_KL_K

#endif /* ROTKIT_SIMD_KARCHER_LANES_H */
