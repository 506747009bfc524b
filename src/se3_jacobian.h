/*
 * se3_jacobian.h -- internal 6x6 helpers of SE(3) (src/se3_jacobian.c),
 * shared with the pose B-spline (src/pose_bspline.c). Not installed.
 *
 * 6x6 matrices are rot_i_mat6 {double m[6][6]}, row-major, acting on twists
 * (rho, phi) as column 6-vectors (the public double[6][6] layout).
 */
#ifndef ROTKIT_SE3_JACOBIAN_H
#define ROTKIT_SE3_JACOBIAN_H

#include "internal.h"

typedef struct rot_i_mat6 { double m[6][6]; } rot_i_mat6;

/* The SE(3) left Jacobian J_l(rho, phi) (Barfoot eq. 7.85) and, with
 * inverse = 1, its inverse (eq. 7.95). J_r(xi) = J_l(-xi). */
rot_i_mat6 rot_i_se3_jacobian_left(rot_vec3 rho, rot_vec3 phi, int inverse);

/* Adj(T) of T = (R, t), R already a rotation matrix. */
rot_i_mat6 rot_i_se3_adjoint_mat(const rot_mat3 *r, rot_vec3 t);

/* The small adjoint ad(xi) = [[[phi]x, [rho]x], [0, [phi]x]]:
 * ad(xi1) xi2 = vee([xi1^, xi2^]). */
rot_i_mat6 rot_i_se3_ad(rot_vec3 rho, rot_vec3 phi);

/* c = a b (c must not alias a or b). */
void rot_i_mat6_mul(const rot_i_mat6 *a, const rot_i_mat6 *b, rot_i_mat6 *c);

#endif /* ROTKIT_SE3_JACOBIAN_H */
