/*
 * smooth_karcher.h -- the KARCHER window of the smoothers and its batch
 * loop (src/smooth_karcher.c; not installed).
 */
#ifndef ROTKIT_SMOOTH_KARCHER_H
#define ROTKIT_SMOOTH_KARCHER_H

#include "mean_kernels.h"

/* half-width limit of the batch loop */
#define KW_BATCH_MAX_H 64

/* rot_smooth_ex for KARCHER (samples checked, kernel scaled as for the
 * generic loop): the same outputs, statuses, *index and iteration counts
 * as the generic window loop with rot_i_window_karcher, windows taken four
 * at a time in lanes. *index gets the failing output sample, or n;
 * *max_seen the most iterations of a window (that of the failing one
 * included). width <= 2 KW_BATCH_MAX_H + 1 (else ROT_EINVAL, nothing written). */
rot_status rot_i_smooth_karcher_batch(const rot_quat *in, size_t n, const double *w,
                                      size_t width, double tol, int max_iter, rot_quat *out,
                                      size_t *index, int *max_seen);

#endif /* ROTKIT_SMOOTH_KARCHER_H */
