/*
 * simd/slerp_lanes.h -- the batch slerp kernels of each target (not
 * installed). Each computes out[i] = rot_slerp(&a[i], &b[i], t[i]) for
 * i < n, bit for bit (rot_slerp_n's contract), groups of 2 (SSE2) or 4
 * (AVX2) elements at a time through simd/slerp_core.h; a group with an
 * element off the lanes' path (t outside (0, 1), an input not unit to
 * 8 eps in |q|^2, a = b up to sign... ) and the tail go element by element
 * through rot_i_slerp_one. out may alias a or b element by element.
 */
#ifndef ROTKIT_SIMD_SLERP_LANES_H
#define ROTKIT_SIMD_SLERP_LANES_H

#include "rotkit.h"
#include "simd/dispatch.h"

#include <stddef.h>

/* rot_slerp without the NULL checks (src/slerp.c), and its part after
 * the common case of simd/slerp_one.h (inputs to normalise, t outside
 * (0, 1), the endpoints, bad input). */
void rot_i_slerp_one(const rot_quat *a, const rot_quat *b, double t, rot_quat *out);
void rot_i_slerp_one_rest(const rot_quat *a, const rot_quat *b, double t, rot_quat *out);
#if ROT_I_BUILD_AVX2
/* rot_i_slerp_one compiled for AVX2 (simd/slerp_avx2.c): the same bits */
void rot_i_slerp_one_avx2(const rot_quat *a, const rot_quat *b, double t, rot_quat *out);
#endif

void rot_i_slerp_n_scalar(const rot_quat *a, const rot_quat *b, const double *t, size_t n,
                          rot_quat *out);
#if ROT_I_BUILD_SSE2
void rot_i_slerp_n_sse2(const rot_quat *a, const rot_quat *b, const double *t, size_t n,
                        rot_quat *out);
#endif
#if ROT_I_BUILD_AVX2
void rot_i_slerp_n_avx2(const rot_quat *a, const rot_quat *b, const double *t, size_t n,
                        rot_quat *out);
#endif

/* The dispatch: the kernel of the target in use. */
static inline void rot_i_slerp_n_dispatch(const rot_quat *a, const rot_quat *b, const double *t,
                                          size_t n, rot_quat *out)
{
    switch (rot_i_isa()) {
    case ROT_I_ISA_AVX2:
#if ROT_I_BUILD_AVX2
        rot_i_slerp_n_avx2(a, b, t, n, out);
        return;
#endif
    case ROT_I_ISA_SSE2: /* fall through when not built */
#if ROT_I_BUILD_SSE2
        rot_i_slerp_n_sse2(a, b, t, n, out);
        return;
#endif
    case ROT_I_ISA_SCALAR:
    case ROT_I_ISA_COUNT:
        break;
    }
    rot_i_slerp_n_scalar(a, b, t, n, out);
}

/* ---- One segment of the SLERP curve at many samples (curve_slerp.c's
 * eval_n runs) ----------------------------------------------------------
 *
 * The segment's data, formed once per segment by the caller:
 *   t0, inv_h  its start and 1/h, h its length: tau = (t - t0) inv_h
 *           (rot_curve_eval divides: tau differs by an ulp or so, within
 *           the eval_n bound; measured 3 eps against 2.5 with the division,
 *           which cost 0.75 ns a sample on AVX2)
 *   lim     the end of [t0, lim) (rot_i_knots_seg_limit)
 *   Z       |phi|^2/4 (phi the segment's rotation vector, |phi| <= pi)
 *   q0      the key at t0; qp = q0 (phi, 0) (a quaternion product)
 * Each sample is then, with z = tau^2 Z (= x^2, x = tau |phi|/2):
 *   r = cos_z(z) q0 + (tau/2) sinc_z(z) qp     (= q0 exp(tau phi))
 *   q = r (3 - |r|^2)/2                        (one Newton step to unit)
 * with numerics.h's polynomials: no square root and no division by the
 * angle, so nothing per segment waits on one. The kernels compute q[i]
 * for the samples t[0 .. e-1] (t[0] in [t0, lim): the caller checked; e
 * <= m the first index whose time is not in [t0, lim), or m) and return
 * e, 1, 2 or 4 samples at a time, every lane in the same IEEE
 * operations in the same order (simd/slerp_seg_core.h, contraction off,
 * no FMA): the same bits on every target. A group of lanes that would
 * run past m is moved back to end at m (it recomputes some samples, with
 * the same bits), so there is no tail loop; m below the lane count goes
 * sample by sample. The vector kernels store a whole group before its
 * times are checked: q[e .. m-1] may be overwritten with values of no
 * meaning (the caller evaluates those samples afterwards). */
typedef struct rot_i_slerp_seg {
    double t0, inv_h, lim, Z;
    double q0[4], qp[4]; /* x, y, z, w */
} rot_i_slerp_seg;

size_t rot_i_slerp_seg_scalar(const rot_i_slerp_seg *s, const double *t, size_t m, rot_quat *q);
#if ROT_I_BUILD_SSE2
size_t rot_i_slerp_seg_sse2(const rot_i_slerp_seg *s, const double *t, size_t m, rot_quat *q);
#endif
#if ROT_I_BUILD_AVX2
size_t rot_i_slerp_seg_avx2(const rot_i_slerp_seg *s, const double *t, size_t m, rot_quat *q);
#endif

static inline size_t rot_i_slerp_seg_dispatch(const rot_i_slerp_seg *s, const double *t, size_t m,
                                            rot_quat *q)
{
    switch (rot_i_isa()) {
    case ROT_I_ISA_AVX2:
#if ROT_I_BUILD_AVX2
        return rot_i_slerp_seg_avx2(s, t, m, q);
#endif
    case ROT_I_ISA_SSE2: /* fall through when not built */
#if ROT_I_BUILD_SSE2
        return rot_i_slerp_seg_sse2(s, t, m, q);
#endif
    case ROT_I_ISA_SCALAR:
    case ROT_I_ISA_COUNT:
        break;
    }
    return rot_i_slerp_seg_scalar(s, t, m, q);
}

#endif /* ROTKIT_SIMD_SLERP_LANES_H */
