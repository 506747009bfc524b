/*
 * simd/slerp_seg_setup.h -- the per-segment setup of the SLERP curve's
 * eval_n runs (src/curve_slerp.c), for the callers that run the segment
 * kernel (simd/slerp_seg_core.h) themselves: the pose curve's fused SLERP
 * pass (src/pose_curve_avx2.c). Not installed.
 */
#ifndef ROTKIT_SIMD_SLERP_SEG_SETUP_H
#define ROTKIT_SIMD_SLERP_SEG_SETUP_H

#include "curve_kind.h"
#include "simd/slerp_lanes.h"

/* Segment seg of SLERP curve c, its samples in [t_seg, lim): *omega =
 * phi/h (the rate slerp_run writes, the same bits) when omega is not NULL,
 * whatever is returned; returns 1
 * with *s the lanes' data (rot_i_slerp_seg: the values slerp_run hands to
 * rot_i_slerp_seg_dispatch, so the samples are rot_curve_eval_n's bit for
 * bit), 0 for a constant segment (phi = 0: every sample is the key
 * c->q[seg]; *s not written), -1 for a subnormal h (the batch path
 * declines; *s not written). */
int rot_i_slerp_seg_setup(const rot_curve *c, size_t seg, double lim, rot_i_slerp_seg *s,
                          rot_vec3 *omega);

#endif /* ROTKIT_SIMD_SLERP_SEG_SETUP_H */
