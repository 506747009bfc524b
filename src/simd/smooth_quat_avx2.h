/*
 * simd/smooth_quat_avx2.h -- the AVX2 kernel of the QUAT row's chained
 * window runs (not installed; see simd/smooth_quat_avx2.c and
 * src/smooth_quat.c). Call only when rot_i_isa() is ROT_I_ISA_AVX2.
 */
#ifndef ROTKIT_SIMD_SMOOTH_QUAT_AVX2_H
#define ROTKIT_SIMD_SMOOTH_QUAT_AVX2_H

#include "rotkit.h"
#include "simd/dispatch.h"

#include <stddef.h>
#include <stdint.h>

/* Widest window the kernel takes (wider: it returns 0). */
#define ROT_I_SMOOTH_QUAT_AVX2_MAXW 64

/* The first pass's chain state (chain_link in src/smooth_quat.c). */
typedef struct rot_i_smooth_quat_chain_state {
    rot_quat up;      /* u_(i-1) */
    uint64_t s;       /* s_(i-1) */
    size_t last_bad;  /* last sample whose link failed the test (0: none) */
    double t_h;       /* the test's threshold */
} rot_i_smooth_quat_chain_state;

#if ROT_I_BUILD_AVX2
/* Samples in[0 .. count-1] (sample indices i0 + t) normalised and linked
 * into the chain, 4 at a time, as the first pass of
 * rot_i_smooth_quat_chain does, bit for bit: v[t], sg[t], lb[t] and *cs
 * as of the last one done. Stops before the first group of 4 with a
 * sample not unit to within ROT_I_NEAR_UNIT in |q|^2, or when fewer than
 * 4 remain; returns the number of samples done (a multiple of 4). */
size_t rot_i_smooth_quat_link_avx2(const rot_quat *in, size_t count, size_t i0,
                                   rot_i_smooth_quat_chain_state *cs, rot_quat *v,
                                   uint64_t *sg, size_t *lb);

/* The outputs t = 0, 1, ... of a chained run (window of output t at
 * win + t, m samples, weights w or NULL for a box; centre sign sg[t]), 4 at
 * a time, as chain_run_impl computes them, bit for bit. Stops before the
 * first group of 4 whose sums are not all in the safe range with w != 0,
 * or when fewer than 4 remain; returns the number of outputs written
 * (a multiple of 4). */
size_t rot_i_smooth_quat_run_avx2(const rot_quat *win, const uint64_t *sg, const double *w,
                                  size_t m, size_t count, rot_quat *out);
#endif

#endif /* ROTKIT_SIMD_SMOOTH_QUAT_AVX2_H */
