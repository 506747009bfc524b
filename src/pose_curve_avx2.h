/*
 * pose_curve_avx2.h -- the AVX2 kernel of rot_pose_curve_eval_n's tight
 * pass (src/pose_curve_avx2.c; not installed). Call it only when
 * ROT_I_BUILD_AVX2 and rot_i_isa() returns ROT_I_ISA_AVX2 (simd/dispatch.h).
 */
#ifndef ROTKIT_POSE_CURVE_AVX2_H
#define ROTKIT_POSE_CURVE_AVX2_H

#include "cubic.h"
#include "simd/slerp_lanes.h"

#include <stddef.h>

/* The samples j = 0 .. e-1 of a run on one segment (record sk, knot time
 * ti, LINEAR or cubic), four at a time (a last incomplete group is done
 * again overlapping the one before: the same bits): pose[j].q = q[j],
 * pose[j].t = p(t[j] - ti) - R(q[j]) c (body not 0; else p(t[j] - ti)) and
 * (velocity not NULL) velocity[j] = dp/dt - R(q[j]) (w[j] x c) (w then not
 * NULL; dp/dt with body 0), by the operations of pose_curve.c's per-sample
 * path in lanes (no fused multiply-add: the same bits). Returns e, or, with
 * a body point, the start of the first group with a squared norm |q|^2
 * outside rot_i_sq_safe's range (the samples before it written); 0 for
 * e < 4. */
size_t rot_i_pose_run_avx2(const rot_i_cubic_knot *sk, double ti, int linear, int body,
                           rot_vec3 c, const double *t, const rot_quat *q, const rot_vec3 *w,
                           size_t e, rot_pose *pose, rot_vec3 *velocity);

/* The fused SLERP pass: a run of samples t[0 .. m-1] (t[0] in the
 * segment [s->t0, s->lim), m >= 4) on a SLERP segment with lanes' data s
 * (rot_i_slerp_seg_setup) and rate w: the rotations by the segment
 * kernel's operations (simd/slerp_seg_core.h: rot_curve_eval_n's bits)
 * kept in lanes, then the poses as rot_i_pose_run_avx2 (w the rate of
 * every sample; ti = s->t0). Returns e, the run's end as the segment
 * kernel finds it, with *complete = 1; the poses (velocities) of slots up
 * to the last group's end may be written past e (within m). *complete = 0
 * (m < 4, or a group with a squared norm outside rot_i_sq_safe's range
 * and a body point): returns how many leading samples are done. */
size_t rot_i_pose_slerp_run_avx2(const rot_i_slerp_seg *s, const rot_i_cubic_knot *sk,
                                 int linear, int body, rot_vec3 c, rot_vec3 w, const double *t,
                                 size_t m, rot_pose *pose, rot_vec3 *velocity, int *complete);

#endif /* ROTKIT_POSE_CURVE_AVX2_H */
