/*
 * simd/smooth_svd_lanes.h -- the AVX2 group of the SVD smoothing window
 * (not installed): four neighbouring full windows at once, one per lane,
 * by the kernel of simd/smooth_svd_kernel.h (each window the same bits as
 * in the 2-lane kernel of src/smooth_window.c).
 */
#ifndef ROTKIT_SIMD_SMOOTH_SVD_LANES_H
#define ROTKIT_SIMD_SMOOTH_SVD_LANES_H

#include "rotkit.h"
#include "simd/dispatch.h"

#include <stddef.h>

#if ROT_I_BUILD_AVX2
/* The windows q + i, i < 4 (m samples each, weights w or NULL for a box,
 * iw = 1/W, centre the window's centre index, rule_g = SVD_RULE_G w_min /
 * W): 1 with their canonical results in r[0..3] and *rule = 1 when the
 * window rule is proven for all four; 0 with nothing written when one of
 * them needs another route. Only when rot_i_isa() is ROT_I_ISA_AVX2. */
int rot_i_smooth_svd_quad_avx2(const rot_quat *q, const double *w, size_t m, size_t centre,
                               double iw, double rule_g, rot_quat r[4], int *rule);
#endif

#endif /* ROTKIT_SIMD_SMOOTH_SVD_LANES_H */
