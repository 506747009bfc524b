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

/* rot_slerp without the NULL checks (src/slerp.c). */
void rot_i_slerp_one(const rot_quat *a, const rot_quat *b, double t, rot_quat *out);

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

#endif /* ROTKIT_SIMD_SLERP_LANES_H */
