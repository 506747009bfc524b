/*
 * simd/mean_lanes.h -- the means' per-target block kernels (not
 * installed): the portable ones, the reference, are in src/mean_quat.c
 * (QUAT) and src/mean_iter.c (KARCHER); src/simd/mean_avx2.c has the AVX2
 * ones, which give the same bits.
 *
 * QUAT.
 * A block kernel sums the samples q[b .. b + 2 floor((end - b) / 2)) of one
 * block (the pairs; the odd last sample is added by the caller), each
 * nearly unit sample aligned to r and scaled by 1/|q| from its series:
 *   f_k = sign(q_k . r) w_k (1 - e_k (1/2 - 3/8 e_k)),  e_k = |q_k|^2 - 1,
 *   |q|^2 = ((x x + y y) + z z) + w w,  q . r likewise, in that order;
 * sample b + j goes to chain j % 4, a last pair (two or three samples
 * left) to chains 0 and 1; each chain adds f_k q_k in sample order, and the
 * block's sum is (c0 + c2) + (c1 + c3), component by component. Every
 * target does exactly these IEEE operations (no fused multiply-add), so
 * the sums have the same bits on every target. The decisions (emax: the
 * largest | |q|^2 - 1 |; margin: the smallest (q.r)^2 - T^2 |q|^2 over
 * samples of non-zero weight, T = ROT_I_QUAT_COS_FAST) are the same too.
 */
#ifndef ROTKIT_SIMD_MEAN_LANES_H
#define ROTKIT_SIMD_MEAN_LANES_H

#include "rotkit.h"
#include "simd/dispatch.h"

#include <stddef.h>

/* cos(pi/4) + 1e-12: |q^ . r| above it means q is within a rotation of
 * pi/2 of r, with a margin for rounding. */
#define ROT_I_QUAT_COS_FAST (0.70710678118654752440 + 1e-12)

typedef struct rot_i_quat_block {
    double x, y, z, w; /* the block's sum (pairs only) */
    double margin;     /* smallest (q.r)^2 - T^2 |q|^2, weight > 0 (1 if none) */
    double emax;       /* largest | |q|^2 - 1 | (0 if none) */
} rot_i_quat_block;

#if ROT_I_BUILD_AVX2
/* The AVX2 block kernel (w NULL: all weights 1; only when rot_i_isa() is
 * ROT_I_ISA_AVX2). Returns 1 when the block is clean: the portable kernel
 * would find margin > 0 and emax <= 2^-20; then *o holds the sums (the
 * portable kernel's bits), margin 1 and emax 0 (decisions unchanged by
 * them). Returns 0 otherwise (a sample not nearly unit, too far from r,
 * NaN): the caller runs the portable kernel on that block. */
int rot_i_quat_block_avx2(const rot_quat *q, const double *w, size_t b, size_t end, rot_quat r,
                          rot_i_quat_block *o);

/* KARCHER (the iteration pass of the mean, src/mean_iter.c's
 * karcher_block): over k in [b, end), the sum of w_k Log(mc q_k) into
 * *out and the largest |Log|^2 of a sample of non-zero weight into *bmax
 * (0 if none). The portable kernel: pairs (k, k + 1) from b on, each Log
 * by the rational Log in lanes (rot_i_quat_log_rat's operations) when both
 * of the pair are in its range, else both by `slow` (its karcher_log); a
 * weight 0 adds an exact 0; the four chains and their sum as QUAT's above
 * (sample b + j in chain j % 4, a last pair in chains 0 and 1,
 * (c0 + c2) + (c1 + c3)), then an odd last sample (slow, skipped at
 * weight 0). */
typedef rot_vec3 (*rot_i_karcher_log_fn)(rot_quat p, double *t2);
void rot_i_karcher_block_avx2(const rot_quat *q, const double *w, size_t b, size_t end,
                              rot_quat mc, rot_i_karcher_log_fn slow, rot_vec3 *out,
                              double *bmax);
#endif

#endif /* ROTKIT_SIMD_MEAN_LANES_H */
