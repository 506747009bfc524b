/*
 * internal.h -- helpers shared by the rotkit sources; not installed.
 *
 * The numerics layer (numerics.h: the one copy of every primitive, as
 * static inline functions for the inner loops) plus the declarations of the
 * internal functions one module defines and another calls. Everything here
 * is prefixed rot_i_.
 */
#ifndef ROTKIT_INTERNAL_H
#define ROTKIT_INTERNAL_H

#include "rotkit.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "numerics.h"

/* ---- Shared non-inline helpers -------------------------------------- */

/* Quaternion (w >= 0, unit) of a matrix already known to be a rotation
 * (Shepperd 1978: pivot on the largest of 1 + trace and 1 + 2 m_ii - trace,
 * so the square root is never taken of a small number). */
rot_quat rot_i_quat_from_rotation(const rot_mat3 *m);

/* Whether m is a rotation within ROT_MAT3_TOLERANCE. */
int rot_i_mat3_is_rotation(const rot_mat3 *m);

/* Orthogonal Procrustes: out = U diag(1, 1, d) V^T from the SVD of m, the
 * rotation maximising tr(R^T m). ROT_EDEGENERATE when it is not unique,
 * s2 + d s3 <= tol s1 (or m = 0); ROT_EDOM for non-finite m. */
rot_status rot_i_procrustes(const rot_mat3 *m, double tol, rot_mat3 *out);

/* Right Jacobian of SO(3) applied to / built for phi (see rotkit.h). */
rot_mat3 rot_i_jacobian(rot_vec3 phi, double sign_b);

/* ---- Averaging cores (src/mean.c), shared with src/smooth.c ------------
 * No argument checks: samples finite and non-zero, weights (NULL = all 1)
 * finite, >= 0, with sum W > 0. Same rules and statuses as rot_mean_ex. */
rot_status rot_i_mean_quat(const rot_quat *q, const double *w, size_t n, rot_quat *out);
rot_status rot_i_mean_svd(const rot_quat *q, const double *w, size_t n, rot_quat *out);
rot_status rot_i_mean_karcher(const rot_quat *q, const double *w, size_t n, double wsum,
                              rot_quat start, double tol, int max_iter, rot_quat *out,
                              rot_mean_info *info);

#endif /* ROTKIT_INTERNAL_H */
