/*
 * rotkit.h -- interpolation and smoothing of 3-D rotations.
 *
 * This header is the manual. Every function below states what it computes,
 * its preconditions, units and ranges, what it does at the edges, and every
 * status code it returns.
 *
 * Conventions (said once, valid everywhere):
 *   - Angles are in radians. Time is in whatever unit the caller uses; rates
 *     are "per that unit".
 *   - rot_quat is {x, y, z, w}: vector part first, scalar LAST in memory, as
 *     in numpy/scipy, Eigen's storage, ROS and glTF. Products are Hamilton
 *     products (i*j = k). q and -q are the same rotation.
 *   - A unit quaternion q rotates a column vector v as v' = q v q^*; the
 *     matching matrix R(q) is row-major (m[row][col]) and acts on column
 *     vectors: v' = R v. Composition a*b applies b first, then a, exactly as
 *     the matrix product R(a) R(b).
 *   - Rotation vectors ("rotvec", "axis-angle vector") phi have direction =
 *     axis (right-hand rule) and length = angle. Exp maps phi to a rotation,
 *     Log maps back, with |Log| in [0, pi].
 *   - [v]x is the skew (hat) matrix with [v]x w = v x w.
 *   - Arrays of rot_quat are plain contiguous doubles (an n x 4 float64 array
 *     in numpy); no alignment beyond that of double is required.
 *   - Functions that cannot fail return void. Functions that can fail return
 *     rot_status (ROT_OK == 0, errors negative) and write their outputs only
 *     on success, unless their comment says exactly what they write on error.
 *     Unless stated otherwise an output may alias an input of the same type.
 *   - There is no global state: every function is safe to call from several
 *     threads at once on distinct outputs.
 */
#ifndef ROTKIT_H
#define ROTKIT_H

/* ROT_NO_INCLUDES: leave out system headers (for cdef-style preprocessing,
 * where size_t is predeclared). */
#ifndef ROT_NO_INCLUDES
#include <stddef.h>
#endif

/* ROT_API marks exported symbols. The library builds with hidden
 * visibility; define ROT_API to nothing before including this header to
 * obtain plain declarations (e.g. for cffi.cdef over the preprocessed
 * header). */
#ifndef ROT_API
#  if defined(_WIN32) && defined(ROT_BUILDING_SHARED)
#    define ROT_API __declspec(dllexport)
#  elif defined(__GNUC__) || defined(__clang__)
#    define ROT_API __attribute__((visibility("default")))
#  else
#    define ROT_API
#  endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ========================================================================
 * Version
 * ===================================================================== */

#define ROT_VERSION_MAJOR 0
#define ROT_VERSION_MINOR 1
#define ROT_VERSION_PATCH 0
/* ROT_VERSION_NUMBER = major*10000 + minor*100 + patch. */
#define ROT_VERSION_NUMBER \
    (ROT_VERSION_MAJOR * 10000 + ROT_VERSION_MINOR * 100 + ROT_VERSION_PATCH)

/* The library's version as major*10000 + minor*100 + patch, at run time
 * (for FFI users who cannot read the macros). */
ROT_API int rot_version(void);

/* The library's version as a static string "MAJOR.MINOR.PATCH". */
ROT_API const char *rot_version_string(void);

/* ========================================================================
 * Types and status codes
 * ===================================================================== */

/* Quaternion x i + y j + z k + w, scalar last. Rotations are unit ones. */
typedef struct rot_quat { double x, y, z, w; } rot_quat;

/* A 3-vector: a point, a direction, a rotation vector, an angular rate. */
typedef struct rot_vec3 { double x, y, z; } rot_vec3;

/* A 3x3 matrix, row-major: m[row][col]; acts on column vectors v' = R v. */
typedef struct rot_mat3 { double m[3][3]; } rot_mat3;

typedef enum rot_status {
    ROT_OK = 0,
    ROT_EINVAL = -1,      /* bad argument: NULL pointer, bad count, size or
                             enum value, byte count overflowing size_t */
    ROT_EDOM = -2,        /* bad value: NaN or Inf, zero-norm quaternion,
                             matrix that is not a rotation, times not
                             strictly increasing, negative weights */
    ROT_ENOMEM = -3,      /* out of memory */
    ROT_ENOCONV = -4,     /* an iteration did not converge */
    ROT_EDEGENERATE = -5, /* the answer is not unique (e.g. the mean of two
                             rotations pi apart) or the problem is
                             ill-conditioned beyond a documented bound */
    ROT_ERANGE = -6       /* a result grew past a documented bound */
} rot_status;

/* A static English description of a status code (never NULL; unknown codes
 * give "unknown status"). */
ROT_API const char *rot_strerror(rot_status status);

/* ========================================================================
 * Core: quaternions
 * ===================================================================== */

/* Accuracy. tests/test_accuracy.c checks, over 10^5 random cases each
 * (angles log-uniform in [1e-12, pi], uniform in [0, pi], near pi, and past
 * the series thresholds), against an extended-precision reference, that the
 * error never exceeds these bounds. Vector/quaternion outputs: max component
 * error in ulps of the output's Euclidean norm; matrices: in ulps of 1.
 *   rot_quat_mul 2.5   rot_quat_normalize 2   rot_quat_rotate 5
 *   rot_quat_from_rotvec 2   rot_quat_to_rotvec 3
 *   rot_quat_to_mat3 2.5   rot_quat_from_mat3 2.5   rot_so3_log 5
 *   rot_so3_coef_a 2   rot_so3_coef_b 4   rot_so3_coef_c 3   rot_so3_coef_d 3
 *   rot_so3_jacobian_left/right 3   their inverses 2
 *   rot_quat_distance: absolute error at most 4 DBL_EPSILON radians (a^* b
 *   is formed in double, so tiny distances are absolute- not relative-
 *   accurate). */

/* Tolerance of rot_quat_from_mat3 and rot_so3_log: a matrix M is accepted
 * as a rotation when every entry of M^T M - I is at most this in absolute
 * value and det M > 0. Matrices from estimators that drift further must be
 * projected with rot_mat3_nearest_rotation first. */
#define ROT_MAT3_TOLERANCE 1e-6

/* out = (0, 0, 0, 1). */
ROT_API void rot_quat_identity(rot_quat *out);

/* Hamilton product out = a*b: the rotation that applies b, then a.
 * Non-unit inputs give the exact product (norms multiply). out may alias
 * a or b. */
ROT_API void rot_quat_mul(const rot_quat *a, const rot_quat *b, rot_quat *out);

/* Conjugate out = (-x, -y, -z, w); for a unit quaternion, its inverse. */
ROT_API void rot_quat_conj(const rot_quat *q, rot_quat *out);

/* Inverse out = q^* / |q|^2 (exact for any non-zero q; no overflow or
 * underflow for |q| in [1e-150, 1e150], normalised first outside it).
 * Errors: ROT_EINVAL for NULL, ROT_EDOM if q is zero or not finite. */
ROT_API rot_status rot_quat_inverse(const rot_quat *q, rot_quat *out);

/* Four-dimensional dot product a.b (cosine of half the relative angle for
 * unit inputs, with the sign telling the hemisphere). */
ROT_API double rot_quat_dot(const rot_quat *a, const rot_quat *b);

/* Euclidean norm |q|, without overflow or underflow for any finite q. */
ROT_API double rot_quat_norm(const rot_quat *q);

/* out = q / |q|, safe at every scale (1e-300 .. 1e300 and subnormal).
 * Errors: ROT_EINVAL for NULL, ROT_EDOM if q is zero or has a NaN/Inf. */
ROT_API rot_status rot_quat_normalize(const rot_quat *q, rot_quat *out);

/* out = R(q) v for a unit q. A non-unit q is normalised first, so any
 * non-zero finite q gives a pure rotation; a zero or non-finite q gives a
 * non-finite out. */
ROT_API void rot_quat_rotate(const rot_quat *q, const rot_vec3 *v, rot_vec3 *out);

/* Exp: the unit quaternion of the rotation by angle |v| about v/|v|:
 * (sin(|v|/2) v/|v|, cos(|v|/2)), computed with sin(x)/x so that it is exact
 * at v = 0 and accurate for tiny v. Any finite v (angles past pi wrap
 * around: the result is still the rotation by |v|). */
ROT_API void rot_quat_from_rotvec(const rot_vec3 *v, rot_quat *out);

/* Log: the rotation vector phi of q, |phi| = 2 atan2(|vec q|, |w|) in
 * [0, pi], direction sign(w) vec q. Works for any non-zero finite q (unit or
 * not, at any scale); q and -q give the same phi except at exactly pi, where
 * both phi and -phi are correct and the result follows the sign of vec q.
 * The identity (and a zero or non-finite q, which is not a rotation) give
 * phi = 0 for the identity and a non-finite phi for non-finite q. */
ROT_API void rot_quat_to_rotvec(const rot_quat *q, rot_vec3 *out);

/* The rotation by angle (radians, any finite value) about axis (any
 * non-zero finite vector; normalised here).
 * Errors: ROT_EINVAL for NULL, ROT_EDOM for a zero or non-finite axis or a
 * non-finite angle. */
ROT_API rot_status rot_quat_from_axis_angle(const rot_vec3 *axis, double angle,
                                            rot_quat *out);

/* Axis and angle of q: angle in [0, pi], axis a unit vector. At the identity
 * the axis is not defined and (1, 0, 0) is written. Works for non-unit q.
 * Errors: ROT_EINVAL for NULL, ROT_EDOM for zero or non-finite q. */
ROT_API rot_status rot_quat_to_axis_angle(const rot_quat *q, rot_vec3 *axis,
                                          double *angle);

/* Rotation matrix of q (q normalised first, so any non-zero finite q at any
 * scale gives an orthogonal matrix to rounding). */
ROT_API void rot_quat_to_mat3(const rot_quat *q, rot_mat3 *out);

/* Quaternion of a rotation matrix by Shepperd's method (the largest of
 * 1 + trace and 1 + 2 m_ii - trace decides the pivot), normalised, with
 * w >= 0. Accurate at and near pi.
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a NaN/Inf entry, or when M is
 * not a rotation within ROT_MAT3_TOLERANCE (see above). */
ROT_API rot_status rot_quat_from_mat3(const rot_mat3 *m, rot_quat *out);

/* Geodesic distance: the angle in [0, pi] of the rotation a^-1 b, computed
 * as 2 atan2(|vec(a^* b)|, |w(a^* b)|). q and -q are 0 apart; inputs need not
 * be unit (each is normalised). A zero or non-finite input gives NaN. */
ROT_API double rot_quat_distance(const rot_quat *a, const rot_quat *b);

/* ========================================================================
 * Core: SO(3) matrices, exp/log and Jacobians
 * ===================================================================== */

/* out = I. */
ROT_API void rot_mat3_identity(rot_mat3 *out);

/* out = a b (out may alias a or b). */
ROT_API void rot_mat3_mul(const rot_mat3 *a, const rot_mat3 *b, rot_mat3 *out);

/* out = a^T (out may alias a). */
ROT_API void rot_mat3_transpose(const rot_mat3 *a, rot_mat3 *out);

/* out = a v. */
ROT_API void rot_mat3_apply(const rot_mat3 *a, const rot_vec3 *v, rot_vec3 *out);

/* Determinant of a. */
ROT_API double rot_mat3_det(const rot_mat3 *a);

/* Hat: out = [v]x, the skew matrix with [v]x w = v x w. */
ROT_API void rot_so3_hat(const rot_vec3 *v, rot_mat3 *out);

/* Vee: the inverse of hat, out = ((m21 - m12)/2, (m02 - m20)/2,
 * (m10 - m01)/2): the axial vector of the skew part of any matrix. */
ROT_API void rot_so3_vee(const rot_mat3 *m, rot_vec3 *out);

/* Exp on SO(3): out = exp([phi]x) = I + sin(t)/t [phi]x + (1-cos t)/t^2
 * [phi]x^2 with t = |phi| (Rodrigues), computed through the quaternion so it
 * is orthogonal to rounding and exact at phi = 0. Any finite phi. */
ROT_API void rot_so3_exp(const rot_vec3 *phi, rot_mat3 *out);

/* Log on SO(3): the rotation vector phi with exp([phi]x) = R, |phi| in
 * [0, pi], via Shepperd's quaternion extraction (no acos of the trace), so it
 * is accurate near 0 and at and near pi. At exactly pi, phi and -phi are both
 * correct; the one returned follows rot_quat_to_rotvec.
 * Errors: ROT_EINVAL for NULL; ROT_EDOM as rot_quat_from_mat3. */
ROT_API rot_status rot_so3_log(const rot_mat3 *r, rot_vec3 *out);

/* Coefficient functions of the SO(3) series, each exact at 0, accurate to a
 * few ulps for every finite argument (series below a threshold chosen so the
 * switch loses nothing, closed form above; the source states each one):
 *   rot_so3_coef_a(t) = sin(t)/t                 (1 at 0)
 *   rot_so3_coef_b(t) = (1 - cos t)/t^2          (1/2 at 0)
 *   rot_so3_coef_c(t) = (t - sin t)/t^3          (1/6 at 0)
 *   rot_so3_coef_d(t) = (1 - (t/2) cot(t/2))/t^2 (1/12 at 0), the coefficient
 *                      of [phi]x^2 in the inverse Jacobians; finite for
 *                      |t| < 2 pi, infinite at 2 pi where J is singular. */
ROT_API double rot_so3_coef_a(double t);
ROT_API double rot_so3_coef_b(double t);
ROT_API double rot_so3_coef_c(double t);
ROT_API double rot_so3_coef_d(double t);

/* Right Jacobian J_r(phi) = I - B [phi]x + C [phi]x^2 (B, C as above, at
 * t = |phi|): exp(phi + d) = exp(phi) exp(J_r(phi) d) to first order in d.
 * Left Jacobian J_l(phi) = I + B [phi]x + C [phi]x^2 = J_r(-phi):
 * exp(phi + d) = exp(J_l(phi) d) exp(phi); J_l = R J_r with R = exp(phi).
 * J_l is also the V matrix of the SE(3) exponential. */
ROT_API void rot_so3_jacobian_right(const rot_vec3 *phi, rot_mat3 *out);
ROT_API void rot_so3_jacobian_left(const rot_vec3 *phi, rot_mat3 *out);

/* Inverses: J_r^-1(phi) = I + [phi]x/2 + D [phi]x^2,
 * J_l^-1(phi) = I - [phi]x/2 + D [phi]x^2 (D = rot_so3_coef_d(|phi|)).
 * Valid for |phi| < 2 pi (J is singular at 2 pi: the output is then not
 * finite). For phi from rot_so3_log (|phi| <= pi) they are well conditioned. */
ROT_API void rot_so3_jacobian_right_inverse(const rot_vec3 *phi, rot_mat3 *out);
ROT_API void rot_so3_jacobian_left_inverse(const rot_vec3 *phi, rot_mat3 *out);

/* ========================================================================
 * Core: 3x3 SVD and projection onto SO(3)
 * ===================================================================== */

/* Singular value decomposition a = U diag(s) V^T of any finite 3x3 matrix,
 * by one-sided Jacobi rotations (accurate small singular values, no
 * iteration count to tune: sweeps until the columns are orthogonal to
 * rounding, at most 30). s.x >= s.y >= s.z >= 0; U and V orthogonal (each
 * with determinant +1 or -1; where a has rank < 3 the missing columns of U
 * are completed to an orthonormal basis). Any of u, s, v may be NULL.
 * Errors: ROT_EINVAL for a NULL a; ROT_EDOM for a NaN/Inf entry;
 * ROT_ENOCONV if 30 sweeps do not suffice (not observed in practice). */
ROT_API rot_status rot_mat3_svd(const rot_mat3 *a, rot_mat3 *u, rot_vec3 *s,
                                rot_mat3 *v);

/* Nearest rotation in the Frobenius norm (orthogonal Procrustes):
 * out = U diag(1, 1, det(U V^T)) V^T from the SVD of m. This is unique when
 * s2 + det(UV^T) s3 > 0; otherwise (rank < 2, or det m < 0 with s2 = s3 to
 * within 1e-12 s1) the answer is not unique and ROT_EDEGENERATE is returned.
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for NaN/Inf entries or m = 0;
 * ROT_EDEGENERATE as said. */
ROT_API rot_status rot_mat3_nearest_rotation(const rot_mat3 *m, rot_mat3 *out);

/* ========================================================================
 * Core: Euler angles
 * ===================================================================== */

/* The 12 axis sequences. Names give the axes in the order the angles are
 * listed (angles[0] about the first axis, ...). */
typedef enum rot_euler_seq {
    ROT_EULER_XYZ, ROT_EULER_XZY, ROT_EULER_YXZ, ROT_EULER_YZX,
    ROT_EULER_ZXY, ROT_EULER_ZYX,          /* Tait-Bryan (three axes) */
    ROT_EULER_XYX, ROT_EULER_XZX, ROT_EULER_YXY, ROT_EULER_YZY,
    ROT_EULER_ZXZ, ROT_EULER_ZYZ           /* proper Euler (first = last) */
} rot_euler_seq;

/* Intrinsic: rotations about the moving (body) axes, R = R1(a0) R2(a1)
 * R3(a2). Extrinsic: about the fixed axes, R = R3(a2) R2(a1) R1(a0). So
 * intrinsic "ZYX" (yaw, pitch, roll, as in aerospace) equals extrinsic "XYZ"
 * with the angles reversed. Same convention as scipy's "ZYX" / "xyz". */
typedef enum rot_euler_frame {
    ROT_EULER_INTRINSIC = 0,
    ROT_EULER_EXTRINSIC = 1
} rot_euler_frame;

/* Rotation from three angles (radians, any finite values).
 * Errors: ROT_EINVAL for NULL or a bad seq/frame; ROT_EDOM for a non-finite
 * angle. */
ROT_API rot_status rot_quat_from_euler(const double angles[3], rot_euler_seq seq,
                                       rot_euler_frame frame, rot_quat *out);

/* Angles of q in the sequence: angles[0] and angles[2] in (-pi, pi];
 * angles[1] in [-pi/2, pi/2] for Tait-Bryan sequences and [0, pi] for proper
 * Euler ones. Computed from the quaternion with atan2 only (Bernardes and
 * Viollet 2022 style: no asin/acos, so accurate near the poles).
 * Gimbal lock (the middle angle within 1e-7 rad of its singular value):
 * only the sum or difference of the outer angles is defined; the third angle
 * (angles[2]) is then set to 0, the first carries the whole rotation, and
 * *gimbal_lock (if not NULL) is set to 1; otherwise it is set to 0.
 * q need not be unit.
 * Errors: ROT_EINVAL for NULL q/angles or a bad seq/frame; ROT_EDOM for a
 * zero or non-finite q. */
ROT_API rot_status rot_quat_to_euler(const rot_quat *q, rot_euler_seq seq,
                                     rot_euler_frame frame, double angles[3],
                                     int *gimbal_lock);

/* ==== SECTION: interpolation and curves (src/slerp.c, src/curve.c) ==== */

/* ==== SECTION: averaging and smoothing (src/mean.c, src/smooth.c) ==== */

/* ==== SECTION: SE(3) (src/se3.c, src/pose_curve.c) ==== */

/* Rigid motions (SE(3)). A pose T = (q, t) maps body coordinates to world
 * coordinates: x' = R(q) x + t. As a 4x4 homogeneous matrix (row-major,
 * acting on column vectors (x, 1)) it is [R t; 0 0 0 1]. q must be a unit
 * quaternion (functions that rotate vectors normalise it, as
 * rot_quat_rotate does); q and -q are the same pose. */
typedef struct rot_pose { rot_quat q; rot_vec3 t; } rot_pose;

/* A 4x4 matrix, row-major: m[row][col], acting on column vectors. */
typedef struct rot_mat4 { double m[4][4]; } rot_mat4;

/* A twist xi = (rho, phi) in se(3), translational part first as in Barfoot
 * (2017, eq. 7.14) and Sophus: its hat is [[phi]x rho; 0 0 0 0]. phi is a
 * rotation vector (radians), rho has the unit of the translations. */
typedef struct rot_twist { rot_vec3 rho; rot_vec3 phi; } rot_twist;

/* out = (identity quaternion, 0). */
ROT_API void rot_pose_identity(rot_pose *out);

/* Composition out = a b: applies b first, then a, like the matrix product
 * T_a T_b: q = q_a q_b (Hamilton product, exact), t = R(q_a) t_b + t_a.
 * out may alias a or b. */
ROT_API void rot_pose_compose(const rot_pose *a, const rot_pose *b, rot_pose *out);

/* Inverse out = T^-1 = (q^*, -R(q)^T t), so that T^-1 T = identity. out may
 * alias p. */
ROT_API void rot_pose_inverse(const rot_pose *p, rot_pose *out);

/* out = R(q) x + t (a point; for a direction use rot_quat_rotate). out may
 * alias x. */
ROT_API void rot_pose_apply(const rot_pose *p, const rot_vec3 *x, rot_vec3 *out);

/* The homogeneous matrix [R(q) t; 0 0 0 1] of p (q normalised first). */
ROT_API void rot_pose_to_mat4(const rot_pose *p, rot_mat4 *out);

/* The pose of a rigid homogeneous matrix: the last row must be exactly
 * 0 0 0 1 and the upper-left 3x3 block a rotation within ROT_MAT3_TOLERANCE
 * (as rot_quat_from_mat3, whose w >= 0 quaternion is returned); a matrix
 * with scale, shear, reflection or projective part is refused (project the
 * block with rot_mat3_nearest_rotation first if it has merely drifted).
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a NaN/Inf entry, a last row
 * other than 0 0 0 1, or a block that is not a rotation. */
ROT_API rot_status rot_pose_from_mat4(const rot_mat4 *m, rot_pose *out);

/* SE(3) exponential (Barfoot 2017, eqs. 7.83-7.86; Sola et al. 2018,
 * eqs. 172-174): exp(xi) = (Exp(phi), V(phi) rho) with
 * V(phi) = J_l(phi) = I + (1 - cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2,
 * t = |phi| (the left Jacobian of SO(3), see rot_so3_jacobian_left). Exact
 * at phi = 0 (V = I, so t = rho bit for bit) and accurate for tiny phi
 * (series coefficients, no cancellation); any finite phi (angles past pi
 * wrap around in the rotation; V stays the exact integral of the motion).
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a NaN/Inf component. */
ROT_API rot_status rot_se3_exp(const rot_twist *xi, rot_pose *out);

/* SE(3) logarithm, the inverse of rot_se3_exp on |phi| <= pi:
 * phi = Log(q) (|phi| in [0, pi], see rot_quat_to_rotvec), rho = J_l^-1(phi) t
 * with J_l^-1(phi) = I - [phi]x/2 + (1 - (t/2) cot(t/2))/t^2 [phi]x^2
 * (Barfoot 2017, eq. 7.95). J_l is well conditioned on the whole range
 * (singular values between 2/pi and 1), so the result is accurate at 0,
 * tiny angles, near pi and at pi. At exactly pi both phi and -phi are
 * logarithms; the one of rot_quat_to_rotvec is chosen and rho matches it, so
 * exp(log T) = T either way. A pure translation (q = +-identity) gives
 * phi = 0 and rho = t exactly. q need not be unit (it is normalised).
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a zero or non-finite q or a
 * non-finite t. */
ROT_API rot_status rot_se3_log(const rot_pose *p, rot_twist *out);

/* Screw (geodesic) interpolation on SE(3): out = a exp(s log(a^-1 b)), the
 * constant-twist motion from a (s = 0) to b (s = 1), invariant under a change
 * of the world and of the body frame (Park and Ravani 1997; Sola et al.
 * 2018, eq. 68). The relative rotation takes the shorter way (|phi| <= pi;
 * at exactly pi the tie-break of rot_se3_log). s outside [0, 1] continues
 * the same screw. s = 0 gives a exactly and s = 1 gives b exactly (its
 * quaternion possibly negated to the hemisphere of the path). Note that a
 * free rigid body does NOT move like this unless its centre of mass lies
 * on the screw axis: for physical motion use the decoupled pose curve.
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a non-finite s or a zero or
 * non-finite a or b. */
ROT_API rot_status rot_pose_interpolate_screw(const rot_pose *a, const rot_pose *b,
                                              double s, rot_pose *out);

#ifdef __cplusplus
}
#endif

#endif /* ROTKIT_H */
