/*
 * smooth_karcher.h -- the KARCHER window of the smoothers and its batch
 * loop (src/smooth_karcher.c; not installed).
 */
#ifndef ROTKIT_SMOOTH_KARCHER_H
#define ROTKIT_SMOOTH_KARCHER_H

#include "mean_kernels.h"

/* half-width limit of the batch loop */
#define ROT_I_KW_BATCH_MAX_H 64

/* The fast path takes windows whose samples of non-zero weight are within
 * a rotation of pi/8 of the centre sample, |q_j . c| > cos(pi/16): then
 * the centre alignment of the start is unambiguous, every estimate (a mean
 * of the window) is within pi/8 of c and every sample within pi/4 of it,
 * inside the rational Log's range (pi/2) and far inside the ball rule. */
#define ROT_I_KW_COS_FAST 0.98078528040323044913
/* The fast path's Log range: |vec|^2 <= ROT_I_KW_LOG_T w^2, ROT_I_KW_LOG_T =
 * tan^2(0.68), i.e. a rotation angle t <= 1.36 rad (inside the rational's
 * pi/2). With the step <= 0.1 (the series of Exp), t + step < 1.46 <
 * pi/2 - ROT_MEAN_DEGENERATE_TOL: the ball rule of rot_mean's KARCHER
 * kernel (tmax + step, tmax at the estimate before the last step) holds
 * for every window the fast path completes, so it is not evaluated. */
#define ROT_I_KW_LOG_T 0.65
/* Iterations on the fast path (a window of spread 0.02 rad takes two or
 * three); a window that needs more takes the general route. */
#define ROT_I_KW_FAST_MAX_IT 8
/* rot_i_quat_exp takes its series for |delta|^2 <= 0.01. */
#define ROT_I_KW_EXP_SERIES_T2 0.01

/* The windows of a vector of lanes, as components: lane 0's sample j is
 * (x[j], y[j], z[j], w[j]), lane h's the one h d places further (d = 1:
 * the next windows of a sequence; d = 0: the same window in every lane). */
typedef struct rot_i_kw_pair {
    const double *x, *y, *z, *w;
} rot_i_kw_pair;

/* src/simd/karcher_avx2.c: the fast path (simd/karcher_kernel.h) in four
 * lanes, for np <= 2 vectors of windows with d = 1; only when rot_i_isa()
 * is ROT_I_ISA_AVX2. */
unsigned rot_i_karcher_fast_avx2(const rot_i_kw_pair *pr, int np, const double *w, size_t m,
                                 double wsum, size_t centre, double tol, int max_iter,
                                 rot_quat *out, int *it, double *step);

/* rot_smooth_ex for KARCHER (samples checked, kernel scaled as for the
 * generic loop): the same outputs, statuses, *index and iteration counts
 * as the generic window loop with rot_i_window_karcher, windows taken four
 * at a time in lanes. *index gets the failing output sample, or n;
 * *max_seen the most iterations of a window (that of the failing one
 * included). width <= 2 ROT_I_KW_BATCH_MAX_H + 1 (else ROT_EINVAL, nothing written). */
rot_status rot_i_smooth_karcher_batch(const rot_quat *in, size_t n, const double *w,
                                      size_t width, double tol, int max_iter, rot_quat *out,
                                      size_t *index, int *max_seen);

#endif /* ROTKIT_SMOOTH_KARCHER_H */
