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
 *   - NULL pointers never crash: a function returning rot_status returns
 *     ROT_EINVAL; a void function returns without writing anything; a
 *     function returning double returns NaN. A NaN or Inf in the input of a
 *     void or double function gives a non-finite result (it is the caller's
 *     to check); functions that validate return ROT_EDOM instead.
 *   - There is no global state: every function is safe to call from several
 *     threads at once on distinct outputs.
 *   - Options structs (rot_X_options) begin with `unsigned int version`.
 *     Fill one with rot_X_options_init(&opt, ROT_X_OPTIONS_VERSION) or
 *     initialise it with ROT_X_OPTIONS_INIT, then change fields. The
 *     library reads and writes only the bytes of the version the caller
 *     states, so code compiled against an older header keeps working when
 *     a struct grows. Passing NULL for options means the defaults; a
 *     zero-initialised struct (version 0) is refused with ROT_ENOTINIT, a
 *     version newer than the library's with ROT_EINVAL.
 *   - Each module's comments state the contract: what is computed, units,
 *     ranges, errors, accuracy. Blocks headed "Implementation notes (may
 *     change between versions)" describe how it is currently done (fast
 *     paths, storage, internal constants) and promise nothing.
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
 * header). On Windows, define ROT_STATIC when linking the static library
 * (the CMake target rotkit::rotkit_static does it for you); the shared
 * library's own build defines ROT_BUILDING_SHARED. */
#ifndef ROT_API
#  if defined(_WIN32) || defined(__CYGWIN__)
#    if defined(ROT_STATIC)
#      define ROT_API
#    elif defined(ROT_BUILDING_SHARED)
#      define ROT_API __declspec(dllexport)
#    else
#      define ROT_API __declspec(dllimport)
#    endif
#  elif defined(__GNUC__) || defined(__clang__)
#    define ROT_API __attribute__((visibility("default")))
#  else
#    define ROT_API
#  endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ==== SECTION: version (src/quat.c) ==== */

#define ROT_VERSION_MAJOR 0
#define ROT_VERSION_MINOR 3
#define ROT_VERSION_PATCH 0
/* ROT_VERSION_NUMBER = major*10000 + minor*100 + patch. */
#define ROT_VERSION_NUMBER \
    (ROT_VERSION_MAJOR * 10000 + ROT_VERSION_MINOR * 100 + ROT_VERSION_PATCH)

/* The library's version as major*10000 + minor*100 + patch, at run time
 * (for FFI users who cannot read the macros). */
ROT_API int rot_version(void);

/* The library's version as a static string "MAJOR.MINOR.PATCH". */
ROT_API const char *rot_version_string(void);

/* ---- SIMD targets and their dispatch -------------------------------------
 *
 * Targets. The batch kernels exist for several instruction-set targets:
 *   "scalar"  portable C, always built and tested: the reference;
 *   "sse2"    x86-64 baseline, 2 double lanes;
 *   "avx2"    AVX2 + FMA, 4 double lanes (x86-64 builds with GCC or Clang;
 *             used only on a CPU and OS that support both).
 * Choice. One target per process, chosen once at the first call that needs
 * it (thread-safe; later calls cost one atomic load): the best one this
 * build and CPU support. The environment variable ROTKIT_ISA, read at that
 * first use only, caps it: "scalar", "sse2" or "avx2" selects that target,
 * or the best available below it (ROTKIT_ISA=avx2 on a CPU without AVX2
 * gives sse2); any other value is ignored. Changing ROTKIT_ISA after the
 * first call has no effect. Building with -DROTKIT_SIMD=OFF leaves only
 * "scalar".
 * What is the same across targets. Every kernel states it in its own
 * contract; today:
 *   rot_slerp_n          the same bits on every target, and equal to
 *                        rot_slerp element by element (rot_slerp itself
 *                        has one code path on every target);
 *   rot_curve_eval_n     (SLERP) the same bits on every target;
 *   the smoothers and means: see their sections (batch = streaming stays
 *                        bit-identical on a given machine and target).
 * Where a kernel's results may differ between targets (an FMA changes the
 * last bit), its contract gives the bound: at most 2 ulps per component
 * (of the unit norm) between any two targets, tested under each forced
 * target. Results never depend on compiler flags we
 * support: contraction is off throughout, and a fused multiply-add is only
 * where a target's kernel writes one explicitly.
 * Across machines: the same target gives the same bits (IEEE double,
 * round to nearest, no libm call in the kernels), so two x86-64 machines
 * that choose the same target agree bit for bit. */

/* The name of the target in use: "scalar", "sse2" or "avx2" (a static
 * string, never NULL). Makes the choice if it was not made yet. */
ROT_API const char *rot_simd_target(void);

/* Implementation notes (may change between versions). The targets' kernel
 * files live in src/simd/ (<module>_sse2.c, <module>_avx2.c; the AVX2 ones
 * compiled with -mavx2 -mfma alone); src/simd/dispatch.h holds the choice
 * and a test hook that forces a target (tests/test_dispatch.c runs the
 * kernels under each; ctest repeats the slerp, curve and accuracy suites
 * under each forced target). */

/* ==== SECTION: types and status codes (src/quat.c) ==== */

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
    ROT_ERANGE = -6,      /* a result grew past a documented bound */
    ROT_ENOTINIT = -7     /* options not initialised: an options struct whose
                             version field is 0 (zero-initialised, never
                             passed through rot_X_options_init or set from
                             ROT_X_OPTIONS_INIT) */
} rot_status;

/* A static English description of a status code (never NULL; unknown codes
 * give "unknown status"). */
ROT_API const char *rot_strerror(rot_status status);

/* ==== SECTION: core: quaternions (src/quat.c) ==== */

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
 *   accurate).
 *   rot_quat_from_axis_angle 2 (any axis length 1e-3..1e3, angles to 4 pi)
 *   rot_quat_to_axis_angle: angle 2.5 ulps of the angle, axis 2
 *   rot_quat_inverse 3.5   rot_quat_norm 2 (ulps of |q|)   rot_quat_normalize
 *   2 (both at scales 1e-300 .. 1e300)
 *   rot_so3_exp 3   rot_so3_hat exact   rot_so3_vee exact on hat(v), and
 *   correctly rounded (0.5 ulp per component) on any matrix
 *   rot_quat_from_euler 2 (all 12 sequences, intrinsic and extrinsic)
 *   rot_quat_to_euler, middle angle at least 0.1 rad from gimbal lock: the
 *   returned angles reproduce q (unit) to 2 DBL_EPSILON; they differ from
 *   the angles q was rounded from by at most 7 DBL_EPSILON radians (the
 *   rounding of q times the angles' condition number, which grows as
 *   1/sin(distance to gimbal lock)).
 *   rot_mat3_svd: singular values within 5 DBL_EPSILON s1 (matrices with
 *   s1/s3 <= 1e3, scales 1e-100 .. 1e100)
 *   rot_mat3_nearest_rotation 4.5 on M = R + E, |E_ij| <= 1e-3 .. 1e-1
 *   rot_slerp 2 (t in [0, 1]; angles between a and b from 1e-12 to pi, and
 *   past pi, where b is flipped). */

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

/* Inverse out = q^* / |q|^2 for any non-zero finite q, to a few ulps and
 * without intermediate overflow or underflow (q is rescaled by a power of
 * two outside |q| in [1e-150, 1e150]).
 * Errors: ROT_EINVAL for NULL, ROT_EDOM if q is zero or not finite,
 * ROT_ERANGE if |q| < 1/DBL_MAX (about 5.6e-309), where q^-1 overflows. */
ROT_API rot_status rot_quat_inverse(const rot_quat *q, rot_quat *out);

/* Four-dimensional dot product a.b (cosine of half the relative angle for
 * unit inputs, with the sign telling the hemisphere). */
ROT_API double rot_quat_dot(const rot_quat *a, const rot_quat *b);

/* Euclidean norm |q|, without overflow or underflow for any finite q. A NaN
 * component gives NaN; otherwise an infinite one gives +Inf (as hypot). */
ROT_API double rot_quat_norm(const rot_quat *q);

/* out = q / |q|, safe at every scale (1e-300 .. 1e300 and subnormal).
 * Errors: ROT_EINVAL for NULL, ROT_EDOM if q is zero or has a NaN/Inf. */
ROT_API rot_status rot_quat_normalize(const rot_quat *q, rot_quat *out);

/* out = R(q) v for a unit q. A non-unit q is normalised first, so any
 * non-zero finite q gives a pure rotation; a zero or non-finite q gives an
 * all-NaN out (a NaN/Inf in v propagates as in a matrix product). */
ROT_API void rot_quat_rotate(const rot_quat *q, const rot_vec3 *v, rot_vec3 *out);

/* Exp: the unit quaternion of the rotation by angle |v| about v/|v|:
 * (sin(|v|/2) v/|v|, cos(|v|/2)), computed with sin(x)/x so that it is exact
 * at v = 0 and accurate for tiny v. Any finite v (angles past pi wrap
 * around: the result is still the rotation by |v|); a NaN or Inf in any
 * component gives an all-NaN out. */
ROT_API void rot_quat_from_rotvec(const rot_vec3 *v, rot_quat *out);

/* Log: the rotation vector phi of q, |phi| = 2 atan2(|vec q|, |w|) in
 * [0, pi], direction sign(w) vec q. Works for any non-zero finite q (unit or
 * not, at any scale); q and -q give the same phi except at exactly pi, where
 * both phi and -phi are correct and the result follows the sign of vec q.
 * The identity gives phi = 0 exactly. A zero q (not a rotation) also gives
 * phi = 0; a non-finite q gives an all-NaN phi. */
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
 * scale gives an orthogonal matrix to rounding). A zero or non-finite q
 * gives an all-NaN matrix. */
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

/* ---- Batch conversions (src/convert_n.c) ----------------------------------
 * Array forms of the functions above, for callers holding arrays (the
 * Python package; FFI users): element i of out is, bit for bit, what the
 * per-element function gives for element i of the input(s) (the same
 * code runs), in one call. Inputs are plain contiguous arrays of n
 * elements; n = 0 is a no-op returning ROT_OK (NULL pointers allowed then).
 * The per-element functions' rules for bad values apply element by element
 * (a NaN in becomes a NaN out, as documented for each), except
 * rot_quat_from_mat3_n, which refuses. No allocation; thread-safe.
 * Errors: ROT_EINVAL for a NULL array with n > 0 (nothing written).
 * Aliasing: rot_quat_mul_n's out may be a or b, rot_quat_rotate_n's out
 * may be v (each element is read before it is written); the others'
 * outputs must not overlap their inputs. */
ROT_API rot_status rot_quat_from_rotvec_n(const rot_vec3 *v, size_t n, rot_quat *out);
ROT_API rot_status rot_quat_to_rotvec_n(const rot_quat *q, size_t n, rot_vec3 *out);
ROT_API rot_status rot_quat_to_mat3_n(const rot_quat *q, size_t n, rot_mat3 *out);
/* rot_quat_from_mat3 per element. Every matrix is checked first: on the
 * first one that is not a rotation (within ROT_MAT3_TOLERANCE) it returns
 * ROT_EDOM, writes that element's index into *bad_index (when bad_index is
 * not NULL) and leaves out untouched. */
ROT_API rot_status rot_quat_from_mat3_n(const rot_mat3 *m, size_t n, rot_quat *out,
                                        size_t *bad_index);
ROT_API rot_status rot_quat_mul_n(const rot_quat *a, const rot_quat *b, size_t n,
                                  rot_quat *out);
ROT_API rot_status rot_quat_rotate_n(const rot_quat *q, const rot_vec3 *v, size_t n,
                                     rot_vec3 *out);

/* ---- Rotation tools (src/rotation_tools.c) ---------------------------------
 * Constants, the rotation between two directions, powers, swing-twist,
 * nlerp, uniform random rotations and the integration of body angular
 * rates. Conventions as at the top of this header: rot_quat is
 * {x, y, z, w}; body rates as everywhere in rotkit, dR/dt = R [omega]x,
 * i.e. dq/dt = q (omega, 0) / 2 (omega in the moving frame, the rotation
 * right-multiplied). */

/* pi to the precision of a double (strict C11 has no M_PI). */
#define ROT_PI 3.14159265358979323846

/* Initialiser of the identity rotation, for declarations:
 *   rot_quat q = ROT_QUAT_IDENTITY;
 * rot_quat is {x, y, z, w}, so this is {0, 0, 0, 1}. Beware: {1, 0, 0, 0}
 * (the scalar-first habit) is the rotation by pi about x, NOT the
 * identity. */
#define ROT_QUAT_IDENTITY {0.0, 0.0, 0.0, 1.0}

/* The shortest rotation taking the direction of `from` to the direction of
 * `to`: with f = from/|from| and g = to/|to|, the rotation by the angle
 * theta in [0, pi] between f and g about the axis f x g, so that
 * R(out) f = g. Any non-zero finite lengths (each vector is rescaled by a
 * power of two, then normalised: 1e-300 .. 1e300 and subnormal work).
 * The result is unit with w >= 0.
 * Edges: parallel directions (f == g in double) give exactly the identity
 * (0, 0, 0, 1). Antiparallel ones (f == -g in double) give the rotation by
 * pi about n = f x e_k / |f x e_k|, e_k the coordinate axis along which f
 * has its smallest component in absolute value (the first one on ties):
 * out = (n, 0) exactly as computed. E.g. from = (1, 0, 0), to = (-1, 0, 0):
 * e_k = y, n = (0, 0, 1), out = (0, 0, 1, 0).
 * Accuracy: backward stable at every angle (no catastrophic cancellation
 * near 0 or near pi): |R(out) f - g| <= 6 DBL_EPSILON, w and |vec| within
 * 4 DBL_EPSILON of cos(theta/2) and sin(theta/2), and when f and g are
 * exact in double (e.g. unit inputs) tiny angles keep full relative
 * accuracy (tests/test_rotation_tools.c: closed forms and double-double
 * references, angles 1e-15 and pi - 1e-15, scales 2^-900 .. 2^900 and
 * DBL_MAX/subnormal). Near antiparallel directions the axis is
 * ill-conditioned, as the problem is: a change d in g turns it by about
 * |d|/(pi - theta).
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a zero or non-finite vector
 * (out untouched). */
ROT_API rot_status rot_quat_from_two_vectors(const rot_vec3 *from, const rot_vec3 *to,
                                             rot_quat *out);

/* Power q^t = Exp(t Log(q)) for any finite real t, along the SHORTEST path:
 * Log(q) is the rotation vector of q with |Log| in [0, pi] (q and -q give
 * the same result), so for t in [0, 1] out moves from the identity to q by
 * the short way, and out is the rotation by t theta (theta in [0, pi] the
 * angle of q) about q's axis; |t| > 1 goes on past q at the same rate.
 * Same rules as rot_slerp(identity, q, t) (it is that curve):
 * - exactly pi (w == 0): both ways are equally short; the tie is broken by
 *   NOT flipping q: out turns about +vec(q) (so q and -q then give
 *   different powers, as rot_slerp does at a.b == 0);
 * - t = 0 gives exactly the identity; t = 1 gives q normalised, with
 *   w >= 0, to rounding;
 * - q need not be unit (it is normalised; any scale); out is unit;
 * - a zero or non-finite q, or a non-finite t, gives an all-NaN out.
 * Accuracy: within 4 DBL_EPSILON per component for |t| <= 1, and |t| times
 * that beyond (the rounding of q's angle is scaled by t); relative-accurate
 * at tiny angles. Once t theta passes 2^50 rad its phase is not resolved
 * (the rounding of t alone exceeds a turn) and t is reduced modulo the
 * period 4 pi / theta first, so out stays unit for every finite t (as
 * rot_slerp's). out may alias q. */
ROT_API void rot_quat_pow(const rot_quat *q, double t, rot_quat *out);

/* Swing-twist decomposition about `axis`: q = swing * twist (as a
 * quaternion product, exactly up to rounding; twist is applied first),
 * with twist a rotation about axis and swing a rotation about an axis
 * perpendicular to it. With u = axis/|axis| and q normalised to (v, w):
 *   twist = ((v.u) u, w) / |((v.u) u, w)|,   swing = q twist^*.
 * The twist angle 2 atan2(v.u, w) is the part of q about u (Dobrowolski
 * 2015, "Swing-twist decomposition in Clifford algebra"). swing has
 * w >= 0 (its angle is in [0, pi]); twist carries the sign of q (its w has
 * the sign of q's w), so the product gives q itself, not -q.
 * Undefined twist: when v.u == 0 and w == 0 (q is a rotation by pi about
 * an axis perpendicular to u; every split is then as valid), twist is the
 * identity and swing is q normalised. Close to that case the split is
 * ill-conditioned, but defined: the errors of swing and twist are a few
 * DBL_EPSILON divided by |(v.u, w)| = cos(swing angle / 2).
 * axis: any non-zero finite vector (normalised here; any scale). q: any
 * non-zero finite quaternion (normalised here).
 * swing or twist may be NULL (that output is not written), not both.
 * The outputs may alias q.
 * Errors: ROT_EINVAL for a NULL q or axis or both outputs NULL; ROT_EDOM
 * for a zero or non-finite q or axis (outputs untouched). */
ROT_API rot_status rot_quat_swing_twist(const rot_quat *q, const rot_vec3 *axis,
                                        rot_quat *swing, rot_quat *twist);

/* Normalised linear interpolation along the shortest path:
 *   out = ((1 - t) a + t b') / |(1 - t) a + t b'|,  b' = -b if a.b < 0
 * else b (the tie at a.b == 0 keeps b, as rot_slerp). Inputs are
 * normalised first, like rot_slerp's (unit inputs are used as given, so
 * t = 0 and t = 1 give a and b' bit for bit); the output is unit. Any
 * finite t (outside [0, 1] out stays on the same great circle, but
 * slows down: it tends to the direction of b' - a as t grows; computed as
 * a + t (b' - a) scaled by 1/max(1, |t|), so huge t neither overflows nor
 * cancels, and a = b' gives a for every t). A zero or non-finite input, or
 * a non-finite t, gives an all-NaN out. out may alias a or b.
 * Error against slerp: nlerp traces the same great arc as
 * rot_slerp(a, b, t), only at a different rate. For t in [0, 1] the
 * rotation angle between rot_nlerp(a, b, t) and rot_slerp(a, b, t) is at
 * most
 *   E(theta) = 2 |t* W - atan2(t* sin W, 1 - t* (1 - cos W))|,
 *   W = theta/2,  t* = 1/2 - sqrt(1/4 - (1 - sin(W)/W) / (2 (1 - cos W))),
 * theta in [0, pi] the angle between a and b; the maximum is reached at
 * t* and 1 - t* (and the error is 0 at t = 0, 1/2, 1). For small theta
 * E(theta) ~ sqrt(3) theta^3 / 432 (t* -> (3 - sqrt 3)/6). Values:
 *   theta  10 deg: 2.13e-5 rad   45 deg: 1.96e-3   90 deg: 1.60e-2
 *          180 deg: 0.142 rad (8.15 deg).
 * (tests/test_rotation_tools.c checks E against rot_slerp numerically.) */
ROT_API void rot_nlerp(const rot_quat *a, const rot_quat *b, double t, rot_quat *out);

/* A uniformly distributed rotation (the Haar measure on SO(3)) from three
 * independent uniforms in [0, 1) (Shoemake 1992, "Uniform random
 * rotations", Graphics Gems III, pp. 124-132):
 *   r1 = sqrt(1 - u1), r2 = sqrt(u1), a1 = 2 pi u2, a2 = 2 pi u3,
 *   out = (r1 sin a1, r1 cos a1, r2 sin a2, r2 cos a2)   ({x, y, z, w}).
 * The map has a constant volume element (2 pi^2, the area of S^3) so equal
 * volumes of [0, 1)^3 map to equal volumes of rotations; both signs of w
 * occur. u = 1 is accepted too (the closed interval [0, 1]; it gives the
 * same point as u = 0 for u2 and u3).
 * Errors: ROT_EINVAL for a NULL out; ROT_EDOM when a u is NaN or outside
 * [0, 1] (out untouched). */
ROT_API rot_status rot_quat_random(double u1, double u2, double u3, rot_quat *out);

/* Integration of a constant body angular velocity omega (rad per time
 * unit) over dt (any finite sign): out = q Exp(omega dt), the exact
 * solution of dq/dt = q (omega, 0)/2 (dR/dt = R [omega]x). q need not be
 * unit (normalised here); out is unit.
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a zero or non-finite q, or a
 * non-finite omega or dt; ROT_ERANGE when omega dt overflows (out
 * untouched on every error). out may alias q. */
ROT_API rot_status rot_quat_integrate(const rot_quat *q, const rot_vec3 *omega, double dt,
                                      rot_quat *out);

/* Integration over one step dt of a body rate sampled at its ends, omega0
 * at the start and omega1 at the end: the fourth-order Magnus rule
 *   out = q Exp(dt (omega0 + omega1)/2 + dt^2/12 (omega0 x omega1)).
 * Derivation: for dR/dt = R A(t) (body frame, right-multiplied), Z = R^-1
 * solves dZ/dt = -A Z, whose Magnus series (Magnus 1954; Iserles and
 * Norsett 1999) for A linear in t over the step has second term
 * (dt^2/12) [A1, A0]; inverting flips the sign of the first term only, so
 * R(dt) = R(0) exp(dt (A0 + A1)/2 + dt^2/12 [A0, A1]), and [[a]x, [b]x] =
 * [a x b]x. (For the world-frame convention, dR/dt = [omega]x R, the
 * commutator term has the opposite sign.)
 * Order: when omega varies linearly over the step (the usual model for
 * samples at the ends, e.g. IMU rates), the local error is O(dt^5), so
 * fourth order over many steps (the Magnus terms left out are all
 * O(dt^5) for a linear A); measured by
 * tests/test_rotation_tools.c (error ratio 16 per halving of dt). For a
 * general smooth omega(t) no rule that sees only the end rates beats the
 * trapezoid quadrature of omega: local O(dt^3), second order (ratio 4),
 * with the commutator term still removing the coning error of the plain
 * trapezoid rule. omega0 == omega1 gives rot_quat_integrate exactly.
 * Errors and aliasing as rot_quat_integrate (ROT_ERANGE when the rotation
 * vector of the step overflows). */
ROT_API rot_status rot_quat_integrate2(const rot_quat *q, const rot_vec3 *omega0,
                                       const rot_vec3 *omega1, double dt, rot_quat *out);

/* Implementation notes (may change between versions).
 * rot_quat_from_two_vectors: with h = f + g and d = g - f, for theta <=
 * pi/2 (|d| <= |h|) out is proportional to (f x d, 2 - |d|^2/2) and past
 * it to (f x h/|h|, |h|/2) (both equal (f x g, 1 + f.g) up to a positive
 * factor; f x d and f x h lose nothing to cancellation, and h/|h| is
 * formed scale-safely, so nothing underflows within a hair of pi).
 * rot_quat_pow is rot_i_quat_exp(t rot_i_quat_log(q)) (numerics.h), with
 * the tie at w == 0 taken from Log's sign rule. rot_nlerp scales its two
 * weights by the larger of |1 - t| and |t| when that exceeds 1, so huge t
 * cannot overflow. */

/* ==== SECTION: core: SO(3) matrices, exp/log and Jacobians (src/so3.c) ==== */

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
 * is orthogonal to rounding and exact at phi = 0. Any finite phi; a NaN or
 * Inf in any component gives an all-NaN matrix. */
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
 *                      |t| < 2 pi, infinite at 2 pi where J is singular.
 * A NaN or infinite argument gives NaN. */
ROT_API double rot_so3_coef_a(double t);
ROT_API double rot_so3_coef_b(double t);
ROT_API double rot_so3_coef_c(double t);
ROT_API double rot_so3_coef_d(double t);

/* Right Jacobian J_r(phi) = I - B [phi]x + C [phi]x^2 (B, C as above, at
 * t = |phi|): exp(phi + d) = exp(phi) exp(J_r(phi) d) to first order in d.
 * Left Jacobian J_l(phi) = I + B [phi]x + C [phi]x^2 = J_r(-phi):
 * exp(phi + d) = exp(J_l(phi) d) exp(phi); J_l = R J_r with R = exp(phi).
 * J_l is also the V matrix of the SE(3) exponential. A NaN or Inf in any
 * component of phi gives an all-NaN matrix (also for the inverses). */
ROT_API void rot_so3_jacobian_right(const rot_vec3 *phi, rot_mat3 *out);
ROT_API void rot_so3_jacobian_left(const rot_vec3 *phi, rot_mat3 *out);

/* Inverses: J_r^-1(phi) = I + [phi]x/2 + D [phi]x^2,
 * J_l^-1(phi) = I - [phi]x/2 + D [phi]x^2 (D = rot_so3_coef_d(|phi|)).
 * Valid for |phi| < 2 pi (J is singular at 2 pi: the output is then not
 * finite). For phi from rot_so3_log (|phi| <= pi) they are well conditioned. */
ROT_API void rot_so3_jacobian_right_inverse(const rot_vec3 *phi, rot_mat3 *out);
ROT_API void rot_so3_jacobian_left_inverse(const rot_vec3 *phi, rot_mat3 *out);

/* ==== SECTION: core: 3x3 SVD and projection onto SO(3) (src/svd3.c) ==== */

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

/* ==== SECTION: core: Euler angles (src/euler.c) ==== */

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

/* ==== SECTION: interpolation and curves (src/slerp.c, src/curve*.c, src/knots.c) ==== */

/* ---- SLERP ------------------------------------------------------------ */

/* Spherical linear interpolation (Shoemake 1985):
 *   SLERP(a, b, t) = a (a^-1 b)^t = a exp(t log(a^* b)),
 * along the SHORTEST path: b is replaced by -b when a.b < 0 (q and -q are
 * the same rotation). t is any finite real: t outside [0, 1] extrapolates
 * on the same geodesic at the same angular rate (constant in t).
 * Accuracy: within 2 ulps for t in [0, 1] (see "Accuracy." above), with no
 * switch to lerp/nlerp for close inputs, at every angle including tiny ones
 * and q/-q-antipodal pairs; for t outside [0, 1] the error is |t| times the
 * rounding of the inputs' relative rotation (past 2^50 rad of angle the
 * phase is not resolved and t is reduced modulo the period first: the
 * output stays unit for every finite t).
 * Edges: t = 0 gives a, t = 1 gives b or -b (bit-exact for unit inputs);
 * a = b gives a for every t; at exactly 180 degrees (a.b == 0 exactly) both
 * directions are equally short and the tie is broken by NOT flipping b (the
 * path goes from a towards +b). Inputs are normalised first (an input with
 * | |q|^2 - 1 | <= 8 eps is used as given, so unit inputs keep exact
 * endpoints); the output is unit to a few ulps. A zero or non-finite input,
 * or a non-finite t, gives an all-NaN output (also at t = 0 and t = 1).
 * out may alias a or b. */
ROT_API void rot_slerp(const rot_quat *a, const rot_quat *b, double t, rot_quat *out);

/* As rot_slerp but WITHOUT the shortest-path flip: interpolates along the
 * great arc from a to b as given (the rotation path is longer than pi when
 * a.b < 0: a rotation by 2 pi - theta about the axis of a^* b, theta the
 * short distance), for callers who manage their own signs. Every finite t
 * gives a unit result on that arc, at a constant rate.
 * Near antipodal inputs (b within 2e-10 of -a on the unit sphere: nearly
 * the same rotation as a, reached by almost a full turn) the arc's
 * axis is ill-conditioned: it is set by the tiny vec(a^* b), as it must be;
 * the result is still unit and on an arc from a to b. At exactly antipodal
 * inputs (vec(a^* b) = 0, e.g. b = -a) the arc is not unique; the
 * tie-break turns about the x axis of the body (out = a (sin(pi t), 0, 0,
 * cos(pi t)) in quaternion terms). Endpoints, NaN and normalisation as
 * rot_slerp. */
ROT_API void rot_slerp_no_flip(const rot_quat *a, const rot_quat *b, double t,
                               rot_quat *out);

/* Matrix form: out = R1 exp(t log(R1^T R2)), shortest path, any finite t;
 * computed through the quaternions of R1, R2 (Shepperd, w >= 0) and
 * rot_slerp, so at an angle of exactly pi the tie-break is rot_slerp's on
 * those quaternions. out may alias r1 or r2.
 * Errors: ROT_EINVAL for NULL; ROT_EDOM if t is not finite or a matrix is
 * not a rotation within ROT_MAT3_TOLERANCE (see rot_quat_from_mat3). */
ROT_API rot_status rot_slerp_mat3(const rot_mat3 *r1, const rot_mat3 *r2, double t,
                                  rot_mat3 *out);

/* Batch form: out[i] = rot_slerp(&a[i], &b[i], t[i]) for i < n. out may
 * alias a or b (element by element). n = 0 is a no-op (NULLs allowed).
 * Errors: ROT_EINVAL for a NULL array with n > 0, or an n whose byte count
 * overflows size_t (nothing is read or written then). Non-finite values are
 * not an error: they give NaN elements as in rot_slerp. */
ROT_API rot_status rot_slerp_n(const rot_quat *a, const rot_quat *b, const double *t,
                               size_t n, rot_quat *out);

/* Implementation notes (may change between versions).
 * rot_slerp and rot_slerp_no_flip compute w_a a + w_b b with the
 * sinc-ratio weights w_a = (1-t) sinc((1-t) Omega) / sinc(Omega),
 * w_b = t sinc(t Omega) / sinc(Omega), exact at Omega = 0 (Omega the 4-D
 * angle, half the rotation angle). For finite non-zero inputs and t in
 * [-1, 2] other than 0 and 1, rot_slerp takes them by a chain without
 * square root and with one division (src/simd/slerp_core.h): with
 * u = |b' - a|^2 and v = |a + b'|^2 (b' the flipped b), Omega/sin(Omega) =
 * 4 F/v and Omega^2 = 4 (u/v) F^2, F = atan(sqrt q)/sqrt q at q = u/v from
 * a (6,6) rational with positive coefficients evaluated homogeneously in
 * (u, v) (tools/gen_slerp_rational.py: 2.5e-17 relative), the sincs from
 * polynomials (both weights in one pair of lanes per call), one Newton
 * step for the norm; measured worst error 1.56 ulp (test_accuracy, 10^5
 * cases; tests/test_dispatch.c holds every target within 2 ulp of a
 * long-double formula over its hard classes). Where the AVX2 target is
 * chosen, rot_slerp runs an AVX2 build of that same code (no FMA: the
 * same bits). Inputs that are not unit to
 * 8 eps (float32 data, for one) are normalised first by a series (see the
 * notes of rot_slerp_n_f32 below for what stays on the slower path).
 * rot_slerp_n runs that same core on 2 (SSE2) or 4 (AVX2) elements at once
 * (no FMA: the same bits); a group with an element off that path (t outside
 * (0, 1), an input not unit to 8 eps, a = b) goes element by element.
 * Past Omega = pi/2 (only without the flip) and for t outside [-1, 2] (and
 * without the flip, outside [0, 1]) the arc is computed as a exp(t step),
 * step the rotation vector of the arc. One
 * implementation of the arc and of its near-antipodal rule serves the whole
 * library (src/numerics.h), the curves' Bezier and squad constructions
 * included. */

/* ---- float32 batch slerp -------------------------------------------------
 *
 * For quaternion arrays stored as float (glTF buffers, glm/cglm data):
 * a[4i .. 4i+3], b[...] and out[...] are (x, y, z, w) floats, t[i] a float.
 * Double inside: out[i] is the float rounding (round to nearest) of
 * rot_slerp on the inputs widened to double (exact), bit for bit; so each
 * component is within half a float ulp (plus rot_slerp's 2 double ulps) of
 * the slerp of the float inputs normalised. Float inputs that are unit to
 * float precision (| |q|^2 - 1 | about 1e-7) are normalised by rot_slerp's
 * fast path (see the notes below): no slower path for them. out may alias
 * a or b (element by element). n = 0 is a no-op (NULLs allowed).
 * Errors: ROT_EINVAL for a NULL array with n > 0, or an n for which
 * n * sizeof(rot_quat) overflows size_t (nothing is read or written then).
 * Non-finite values are not an error: NaN elements as in rot_slerp. */
ROT_API rot_status rot_slerp_n_f32(const float *a, const float *b, const float *t, size_t n,
                                   float *out);

/* Implementation notes (may change between versions).
 * rot_slerp's fast path (no libm call: one division and polynomials) takes every finite, non-zero input and every t in [-1, 2]
 * other than 0 and 1. Inputs unit to within 8 eps in |q|^2 are used as
 * given (unit inputs keep their exact endpoints and their bits); others are
 * normalised first, by the series 1/sqrt(1 + e) = 1 - e/2 + 3e^2/8 for
 * | |q|^2 - 1 | <= 2^-20 (every float32 quaternion unit to float
 * precision: about 1 ns more than unit double input), by a division
 * beyond. Outside [0, 1] the same sine weights are used (Shoemake's formula
 * is the whole great circle), with sinc(2x) = sinc(x) cos(x) for arguments
 * past pi/2. What remains on the general path (libm's atan2 and sin, about
 * 3x the fast path's cost): t outside [-1, 2] (computed as a exp(t step)
 * for accuracy at large |t|), the endpoints t = 0 and t = 1 (cheap: a
 * normalisation at most), rot_slerp_no_flip, and NaN / zero inputs.
 * A single rot_slerp on float-rounded inputs waits for their
 * normalisation (a dot product and the series, about 30 cycles of latency
 * before the rest, itself one dependency chain, can start);
 * rot_slerp_n_f32 normalises each block of 64 pairs ahead in a branch-free
 * loop whose iterations overlap, then runs the fast path's core on them
 * (the same operations: bit for bit rot_slerp's result).
 * Measured (bench/bench_many.c, module many, and min-of-300 interleaved
 * loops; a shared, noisy machine): rot_slerp on float-rounded inputs
 * 1.05-1.3x unit double inputs (before: 3.4x, on the general path), t in
 * [-0.5, 1.5] 0.8-1.0x t in (0, 1) (before: 3x). rot_slerp_n_f32 is
 * 0.97-1.08x rot_slerp_n on unit doubles (min-of-loops 1.03x; before
 * 1.23-1.37x) and 0.80-0.93x rot_slerp_n on the same float data held in
 * doubles (rot_slerp_n normalises call by call). */

/* ---- Curves through key rotations ----------------------------------------
 *
 * A curve passes through keys q_0 .. q_{n-1} at strictly increasing times
 * t_0 < ... < t_{n-1} (its knots). It is evaluated together with its body
 * angular velocity omega (dR/dt = R [omega]x, rad per time unit) and its
 * derivative alpha = d omega / dt.
 *
 * Segment index (the one convention of every curve in rotkit, rotation and
 * pose curves alike): segment i, 0 <= i <= n - 2, joins knot i and knot
 * i + 1 and covers [t_i, t_{i+1}] with local parameter
 * tau = (t - t_i) / h_{i+1}; at a knot t_i the segment to the right
 * (segment i) is used, and the last knot t_{n-1} belongs to the last
 * segment (tau = 1). Steps are indexed by the knot where they end:
 * h_k = t_k - t_{k-1} and phi_k = log(q_{k-1}^* q_k) (rotation vector,
 * |phi_k| <= pi) for k = 1 .. n-1, so segment i has step phi_{i+1} and
 * length h_{i+1} (the papers' notation).
 *
 * Keys may come with any signs: q and -q are the same key (keys are sign
 * aligned internally so that consecutive ones have a non-negative dot
 * product; returned quaternions are continuous in t, and equal each key up
 * to sign).
 * Keys that are all one key (bitwise, up to sign) give exactly the constant
 * curve, for every kind and end condition, inside the domain and under
 * EXTEND: q is the normalised key (rot_quat_normalize, bit for bit, up to
 * sign) and omega = alpha = 0 exactly, through rot_curve_eval and
 * rot_curve_eval_n.
 * Memory: at most 120 bytes per key (168 for HERMITE and 144 for
 * GLTF_CUBICSPLINE, which keep their per-key rates or tangents) plus a
 * constant header (see rot_curve_memory); construction also uses a temporary work area of at most
 * 72 bytes per key (SPLINE with PERIODIC ends 144; a SPLINE solve that
 * needs its homotopy, for extreme data, 24 more), freed before returning:
 * at most 192 bytes per key at the peak of a SPLINE build (measured by
 * peak resident set: tests/test_scale.c).
 * A curve does not change after creation: any number of threads may
 * evaluate it at once. */

typedef struct rot_curve rot_curve;

typedef enum rot_curve_kind {  /* values 0 .. ROT_CURVE_KIND_COUNT - 1 in this order */
    ROT_CURVE_SLERP,            /* piecewise slerp: C0 */
    ROT_CURVE_BEZIER,           /* cumulative cubic Bezier on Shoemake's control points (Kim-Kim-Shin 1995), C1 */
    ROT_CURVE_SQUAD,            /* Shoemake 1987 squad with rotation-vector offsets, C1 */
    ROT_CURVE_SPLINE,           /* Park-Ravani cubic, globally solved natural C2 spline (default choice) */
    ROT_CURVE_SPLINE_RECURSIVE, /* Park-Ravani's own recursion, b0 = c0 = 0 */
    ROT_CURVE_STEP,             /* the last key at or before t: piecewise constant,
                                   omega = alpha = 0 (see rot_curve_create_gltf) */
    ROT_CURVE_HERMITE,          /* user rates at the keys (rot_curve_create_hermite): BEZIER's segments */
    ROT_CURVE_GLTF_CUBICSPLINE  /* glTF 2.0 CUBICSPLINE sampler (rot_curve_create_gltf) */
} rot_curve_kind;

/* Number of curve kinds: valid kinds are 0 .. ROT_CURVE_KIND_COUNT - 1. */
#define ROT_CURVE_KIND_COUNT 8

/* End conditions (rot_curve_options.end).
 *   NATURAL  SPLINE: alpha = 0 at t_0 and t_{n-1} (the default).
 *            BEZIER/SQUAD: end rates omega_0 = (3 phi_1/h_1 - omega_1^in)/2
 *            and omega_{n-1} = (3 phi_{n-1}/h_{n-1} - omega_{n-2}^out)/2
 *            (the Euclidean natural-end rule for a cubic Hermite segment,
 *            with the rate at the segment's other end); n = 2: phi_1/h_1
 *            at both ends.
 *   CLAMPED  omega(t_0) = omega_start and omega(t_{n-1}) = omega_end (body
 *            rates); SPLINE, BEZIER and SQUAD.
 *   PERIODIC closed loop: keys[n-1] must be the same rotation as keys[0]
 *            (within rot_curve_options.periodic_tolerance rad, default
 *            ROT_CURVE_PERIODIC_TOLERANCE; else ROT_EDOM) and
 *            n >= 3 (else ROT_EINVAL); omega (and for SPLINE alpha) match
 *            at t_0 and t_{n-1}, tangents wrap around.
 * SLERP and SPLINE_RECURSIVE ignore the end condition (SPLINE_RECURSIVE
 * always starts at rest: b_0 = c_0 = 0, as in the paper). */
typedef enum rot_curve_end {
    ROT_CURVE_END_NATURAL = 0,
    ROT_CURVE_END_CLAMPED = 1,
    ROT_CURVE_END_PERIODIC = 2
} rot_curve_end;

#define ROT_CURVE_PERIODIC_TOLERANCE 1e-9

/* Tangent rule of BEZIER and SQUAD: the body rates omega_k^in (arriving at
 * key k) and omega_k^out (leaving it) at interior keys, per time unit
 * (rot_curve_tangents returns them). phi_k, h_k: the step and length of
 * the segment ending at key k.
 *   CATMULL_ROM  the non-uniform Catmull-Rom rate (default)
 *                omega_k^in = omega_k^out = (h_{k+1} phi_k / h_k +
 *                                  h_k phi_{k+1} / h_{k+1}) / (h_k + h_{k+1}):
 *                C1 in t for any knot spacing.
 *   SHOEMAKE     Shoemake's original uniform rule, which ignores the times:
 *                the tangent (phi_k + phi_{k+1})/2 per unit of each side's
 *                segment parameter, omega_k^in = (phi_k + phi_{k+1})/(2 h_k),
 *                omega_k^out = (phi_k + phi_{k+1})/(2 h_{k+1}) (for squad on
 *                uniform knots Shoemake's s_k = q_k exp(-(log(q_k^-1 q_{k+1})
 *                + log(q_k^-1 q_{k-1}))/4); for Bezier the rotation-vector
 *                form of his bisect(double(q_{k-1}, q_k), q_{k+1}) with the
 *                control points at one third). C1 in t only for uniform knot
 *                spacing (kept for compatibility with other libraries).
 *   TCB          Kochanek and Bartels (1984, eqs. 8-9: the source and
 *                destination derivatives, with their adjustment for unequal
 *                intervals, the factors 2 N_i/(N_{i-1} + N_i)), in rate
 *                form with key k's tension t, continuity c, bias b
 *                (rot_curve_options.tension/continuity/bias, or per key
 *                rot_curve_options.tcb):
 *                  omega_k^out = (1-t) [(1+c)(1+b) phi_k + (1-c)(1-b) phi_{k+1}]
 *                                / (h_k + h_{k+1}),
 *                  omega_k^in  = (1-t) [(1-c)(1+b) phi_k + (1+c)(1-b) phi_{k+1}]
 *                                / (h_k + h_{k+1}).
 *                t = c = b = 0 gives (phi_k + phi_{k+1})/(h_k + h_{k+1})
 *                (Catmull-Rom on uniform knots); t = 1 stops at the key;
 *                c != 0 makes omega^in != omega^out, so the curve is only
 *                C0 at such keys (C1 where c = 0); b > 0 weights the step
 *                before the key. Per-key values must be finite and in
 *                [-1, 1] (else ROT_EDOM from creation).
 * End keys follow rot_curve_end for every rule (PERIODIC: key 0 = key n-1
 * is an interior key between phi_{n-1} and phi_1, with key 0's TCB
 * values). */
typedef enum rot_curve_tangent {
    ROT_CURVE_TANGENT_CATMULL_ROM = 0,
    ROT_CURVE_TANGENT_SHOEMAKE = 1,
    ROT_CURVE_TANGENT_TCB = 2      /* Kochanek-Bartels (1984): tension,
                                      continuity, bias (rot_curve_options) */
} rot_curve_tangent;

/* Evaluation outside [t_0, t_{n-1}].
 *   CLAMP   (default) the end key is held: q = q_0 for t < t_0, q_{n-1} for
 *           t > t_{n-1}, and omega = alpha = 0 there.
 *   EXTEND  the end segment's formula is continued (tau < 0 or > 1): the
 *           SLERP kind keeps its constant rate, the cubic kinds their
 *           polynomial, so the curve is as smooth as inside at t_0, t_{n-1}.
 *           Up to ROT_CURVE_EXTEND_MAX end-segment lengths beyond the
 *           domain; further out evaluation returns ROT_ERANGE (a cubic
 *           continued that far is meaningless and would overflow). With
 *           extreme rates (a continued formula that overflows nearer, e.g.
 *           clamped rates of 1e300 rad per time unit) the reach is
 *           shortened at creation to where the rotation and both rates are
 *           still finite, and ROT_ERANGE starts there.
 *   ERROR   rot_curve_eval returns ROT_EDOM (outputs untouched).
 *   LOOP    t is wrapped into [t_0, t_{n-1}) by the period
 *           T = t_{n-1} - t_0: the curve at t_0 + ((t - t_0) mod T), for
 *           every finite t (t_{n-1} itself gives the value at t_0). With
 *           PERIODIC ends (keys[n-1] = keys[0]) this is a C1 (BEZIER,
 *           SQUAD) or C2 (SPLINE) loop; otherwise the curve jumps from its
 *           last key back to its first at each period. Accuracy: the phase
 *           is t's own rounding, at most about 2 DBL_EPSILON
 *           max(|t|, |t_0|, |t_{n-1}|) off; a phase within 8 DBL_EPSILON
 *           max(|t|, |t_0|, |t_{n-1}|) of a period boundary counts as the
 *           boundary, so t_0 + k T computed in double gives exactly the
 *           value at t_0 for every integer k; beyond |t| of about
 *           T / (16 DBL_EPSILON) no phase is resolved and every t gives the
 *           value at t_0. Pose curves wrap the same way (one knot module).
 *           Outside [t_0, t_{n-1}) rot_curve_eval_n evaluates sample by
 *           sample (bit for bit rot_curve_eval's there).
 * A curve of one key is constant (q_0, omega = alpha = 0) under CLAMP,
 * EXTEND and LOOP; under ERROR every t other than t_0 is refused.
 * STEP under EXTEND holds its end keys (a step curve continued), exactly as
 * under CLAMP. */
typedef enum rot_curve_extrapolate {
    ROT_CURVE_EXTRAPOLATE_CLAMP = 0,
    ROT_CURVE_EXTRAPOLATE_EXTEND = 1,
    ROT_CURVE_EXTRAPOLATE_ERROR = 2,
    ROT_CURVE_EXTRAPOLATE_LOOP = 3   /* t wrapped into [t_0, t_{n-1}) (above) */
} rot_curve_extrapolate;

#define ROT_CURVE_EXTEND_MAX 1e6

/* Smallest accepted knot spacing h_k (absolute, in time units): below it
 * 1/h^2 (in the accelerations) approaches overflow, so such times are
 * refused with ROT_ERANGE. */
#define ROT_CURVE_MIN_SPACING 1e-150

#define ROT_CURVE_OPTIONS_VERSION 2

/* Options of rot_curve_create_ex. Initialise with ROT_CURVE_OPTIONS_INIT or
 * rot_curve_options_init(&opt, ROT_CURVE_OPTIONS_VERSION) before setting
 * fields: a zero-initialised struct (version 0) is refused with
 * ROT_ENOTINIT. The defaults are given next to each field. */
typedef struct rot_curve_options {
    unsigned int version;              /* ROT_CURVE_OPTIONS_VERSION */
    rot_curve_end end;                 /* ROT_CURVE_END_NATURAL */
    rot_vec3 omega_start, omega_end;   /* for CLAMPED; zero */
    rot_curve_tangent tangent;         /* ROT_CURVE_TANGENT_CATMULL_ROM */
    rot_curve_extrapolate extrapolate; /* ROT_CURVE_EXTRAPOLATE_CLAMP */
    /* version 2 */
    double periodic_tolerance;         /* PERIODIC closure tolerance (rad;
                                          for pose curves also the relative
                                          tolerance of the positions),
                                          finite and >= 0 (checked with
                                          PERIODIC only, else ROT_EDOM):
                                          ROT_CURVE_PERIODIC_TOLERANCE */
    double tension, continuity, bias;  /* ROT_CURVE_TANGENT_TCB, each in
                                          [-1, 1] (checked with the TCB rule
                                          only, else ROT_EDOM): 0, 0, 0 */
    const double *tcb;                 /* NULL, or 3 n values (tension,
                                          continuity, bias of key k at
                                          tcb[3k..3k+2]) that replace the
                                          three above per key; read during
                                          creation only: NULL */
} rot_curve_options;

#define ROT_CURVE_OPTIONS_INIT                                                               \
    { ROT_CURVE_OPTIONS_VERSION, ROT_CURVE_END_NATURAL, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, \
      ROT_CURVE_TANGENT_CATMULL_ROM, ROT_CURVE_EXTRAPOLATE_CLAMP,                          \
      ROT_CURVE_PERIODIC_TOLERANCE, 0.0, 0.0, 0.0, NULL }

/* Write the defaults of the given version into *opt (version set), no more
 * than that version's bytes of the struct.
 * Errors: ROT_EINVAL for a NULL opt or an unknown version (0 or newer than
 * the library's); *opt is untouched then. */
ROT_API rot_status rot_curve_options_init(rot_curve_options *opt, unsigned int version);

/* SPLINE_RECURSIVE refuses (ROT_ERANGE) when a segment's coefficients grow
 * past this bound: max(|a_k|, |b_k|, |c_k|) > ROT_CURVE_RECURSIVE_GROWTH *
 * max_j |phi_j| (coefficients in the segment parameter tau, so they compare
 * with the steps). Errors of the recursion grow about 2 + sqrt(3) = 3.73
 * times per knot, so this allows roughly five to eight keys. */
#define ROT_CURVE_RECURSIVE_GROWTH 1e3

/* Build a curve of the given kind through n keys at the given times, with
 * the default options (rot_curve_create_ex with opt = NULL). On the segment
 * joining keys k-1 and k (step phi_k, length h_k, tau in [0, 1]):
 *   SLERP             R(t) = R_{k-1} exp(tau [phi_k]x): C0, omega constant
 *                     on each segment, alpha = 0.
 *   BEZIER            the cumulative cubic Bezier on SO(3) (Kim, Kim and
 *                     Shin, SIGGRAPH 1995, eq. 9 with the cumulative
 *                     Bernstein basis) on Shoemake's (1985) control points
 *                     q_{k-1}, q_{k-1} Exp(v1), q_k Exp(-v3), q_k:
 *                       R(t) = q_{k-1} Exp(b1 v1) Exp(b2 v2) Exp(b3 v3),
 *                       b1 = 1 - (1 - tau)^3, b2 = 3 tau^2 - 2 tau^3,
 *                       b3 = tau^3, v1 = h_k omega_{k-1}^out / 3,
 *                       v3 = h_k omega_k^in / 3 (rotation vectors of any
 *                       size), v2 = the arc from q_{k-1} Exp(v1) to
 *                       q_k Exp(-v3) (|v2| <= 2 pi, no sign flip, so
 *                       R(t_k) = q_k with its sign);
 *                     omega(t_{k-1}) = omega_{k-1}^out and omega(t_k) =
 *                     omega_k^in exactly (to rounding), at any knot spacing
 *                     and rate size (rates: rot_curve_tangent): C1.
 *   SQUAD             Shoemake's (1987) squad with the offsets kept as
 *                     rotation vectors:
 *                       R(t) = q_{k-1} Exp(tau phi_k) Exp(u L),
 *                       u = 2 tau (1 - tau), L = (1 - tau) a_{k-1}^+ + tau a_k^-,
 *                       a_j^+ = (h_{j+1} omega_j^out - phi_{j+1})/2,
 *                       a_j^- = (phi_j - h_j omega_j^in)/2
 *                     (Shoemake's inner points are s_j^+ = q_j Exp(a_j^+),
 *                     s_j^- = q_j Exp(a_j^-), equal for uniform knots; his
 *                     relative rotation slerp(q, q; tau)^-1 slerp(s, s; tau)
 *                     is replaced by the exponential of the linear
 *                     interpolation of its end values, which is what keeps
 *                     offsets beyond 2 pi): the rate per unit of tau is
 *                     phi_k + 2 a_{k-1}^+ = h_k omega_{k-1}^out at tau = 0
 *                     and phi_k - 2 a_k^- = h_k omega_k^in at tau = 1, so
 *                     the end rates are met exactly (to rounding) at any
 *                     spacing and rate size: C1.
 *   HERMITE           BEZIER's segments with the caller's rates: built by
 *                     rot_curve_create_hermite only (rot_curve_create and
 *                     rot_curve_create_ex refuse it with ROT_EINVAL).
 *   SPLINE            Park and Ravani (1997): R(t) = R_{k-1} exp([a_k tau^3 +
 *                     b_k tau^2 + c_k tau]x), the coefficients from the knot
 *                     rates omega_j solving the whole C2 boundary-value
 *                     problem (continuity of omega and alpha through the right
 *                     Jacobian and its derivative), to machine precision. C2.
 *                     Keys on one fixed axis give exactly the scalar cubic
 *                     spline of the angle.
 *   SPLINE_RECURSIVE  Park and Ravani's forward recursion (b = c = 0 on the
 *                     first segment, the b_0 = c_0 = 0 above, so the curve
 *                     starts at rest; then c_{k+1} = h_{k+1} omega(t_k),
 *                     b_{k+1} = h_{k+1}^2 alpha(t_k)/2 from the end of the
 *                     previous segment, a = phi - b - c): C2 but unstable (see
 *                     ROT_CURVE_RECURSIVE_GROWTH); for a few keys only, to
 *                     reproduce the paper. n = 2 is therefore NOT the slerp
 *                     (r = phi tau^3), unlike every other kind.
 * n = 1 gives a constant curve. times and keys are copied.
 * Keys need not be unit (any non-zero finite scale; they are normalised).
 * Errors: ROT_EINVAL for NULL pointers, n = 0, an n whose storage overflows
 * size_t (checked before the arrays are read), a kind outside
 * 0 .. ROT_CURVE_KIND_COUNT - 1, bad options (an enum value outside its
 * range, a version newer than the library's, PERIODIC with n < 3), or
 * 1 < n < the number of keys a segment of the kind reads (2 for every kind
 * today, so no n is refused for this yet);
 * ROT_ENOTINIT for options whose version is 0 (not initialised); ROT_EDOM
 * for non-finite or not strictly increasing times (-0.0 and 0.0 are equal),
 * a spacing that overflows, a zero or non-finite key, non-finite clamped
 * rates, PERIODIC keys that do not close, a negative or non-finite
 * periodic_tolerance (with PERIODIC), a global tension, continuity or bias
 * outside [-1, 1] (with ROT_CURVE_TANGENT_TCB; these two option checks come
 * first, with the other option checks), or (ROT_CURVE_TANGENT_TCB with
 * BEZIER/SQUAD) a per-key tcb value that is not finite or outside [-1, 1]
 * (checked with the segments, so after the ROT_ERANGE spacing check: the
 * one exception to the precedence below); ROT_ERANGE (only when no
 * ROT_EDOM applies) for a spacing below ROT_CURVE_MIN_SPACING, for rates or
 * coefficients that overflow (a step over a spacing too small to represent
 * its rate), and (SPLINE_RECURSIVE) for growth past
 * ROT_CURVE_RECURSIVE_GROWTH; ROT_ENOCONV if the SPLINE solve does not
 * converge (not observed in tests with steps up to 0.999 pi and spacing
 * ratios of 1000); ROT_ENOMEM. *out is written only on success. */
ROT_API rot_status rot_curve_create(rot_curve_kind kind, const double *times,
                                    const rot_quat *keys, size_t n, rot_curve **out);

/* As rot_curve_create, with options (NULL = defaults). */
ROT_API rot_status rot_curve_create_ex(rot_curve_kind kind, const double *times,
                                       const rot_quat *keys, size_t n,
                                       const rot_curve_options *opt, rot_curve **out);

/* Evaluate at time t: the rotation q (unit), and if not NULL the body
 * angular velocity omega and acceleration alpha (per time unit), on the
 * segment given by the segment-index convention above (at a knot the
 * segment to the right); the kinds are continuous at knots as stated.
 * For SLERP, BEZIER, SQUAD and HERMITE, q is the same bits whether or not
 * omega or alpha is asked for.
 * Outside [t_0, t_{n-1}]: see rot_curve_extrapolate. Does not allocate.
 * Errors: ROT_EINVAL for a NULL curve or q; ROT_EDOM for a non-finite t, or
 * t outside the domain under ROT_CURVE_EXTRAPOLATE_ERROR; ROT_ERANGE for t
 * beyond ROT_CURVE_EXTEND_MAX end-segment lengths under EXTEND. Outputs are
 * written only on success. */
ROT_API rot_status rot_curve_eval(const rot_curve *curve, double t, rot_quat *q,
                                  rot_vec3 *omega, rot_vec3 *alpha);

/* Evaluate at n times t[0..n-1] into q[0..n-1] (and omega[], alpha[] when
 * not NULL), in any order; increasing runs are cheapest. Does not allocate.
 * n = 0 is a no-op.
 * Results: omega and alpha, and q for BEZIER, SQUAD, HERMITE and for the splines
 * when omega or alpha is asked for, are bit for bit those of rot_curve_eval.
 * Otherwise (SLERP, and the splines' values alone) the q differ from
 * rot_curve_eval's by rounding only: at most 4 DBL_EPSILON per component,
 * at every knot spacing, with | |q| - 1 | at most 2 DBL_EPSILON or
 * rot_curve_eval's own, whichever is larger (rot_curve_eval itself reaches
 * 3 DBL_EPSILON where a short segment meets a long one).
 * Errors: ROT_EINVAL for NULL curve, t or q with n > 0, or an n whose byte
 * count overflows size_t; ROT_EDOM / ROT_ERANGE for a t[i] that
 * rot_curve_eval would refuse: all times are checked first and nothing is
 * written on error. */
ROT_API rot_status rot_curve_eval_n(const rot_curve *curve, const double *t, size_t n,
                                    rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha);

/* Release a curve. NULL is a no-op. */
ROT_API void rot_curve_free(rot_curve *curve); /* NULL is a no-op */

/* The kind, the number of keys, and the time domain [t_0, t_{n-1}] of a
 * curve (t0, t1 may be NULL). Return 0 / do nothing for a NULL curve. */
ROT_API rot_curve_kind rot_curve_get_kind(const rot_curve *curve);
ROT_API size_t rot_curve_key_count(const rot_curve *curve);
ROT_API void rot_curve_domain(const rot_curve *curve, double *t0, double *t1);

/* Bytes of memory the curve holds (header plus per-key storage); 0 for
 * NULL. */
ROT_API size_t rot_curve_memory(const rot_curve *curve);

/* ---- Hermite curves with user rates, and the knot rates of the tangent rules ----
 *
 * Build a HERMITE curve through n keys at the given times with the caller's
 * body angular velocities at the keys (rad per time unit, body frame, as
 * rot_curve_eval's omega): rate_out[i] is the rate as the curve leaves key i
 * (used by segment i), rate_in[i] as it arrives (used by segment i-1);
 * rate_in NULL means rate_in = rate_out (C1 then). rate_in[0] and
 * rate_out[n-1] are read (and checked) but not used inside the domain.
 * Each segment is BEZIER's cumulative cubic Bezier (rot_curve_create) with
 * v1 = h rate_out[k-1]/3 and v3 = h rate_in[k]/3, so it meets both keys
 * and both rates exactly (to rounding) at any knot spacing and any rate
 * size (rates of 200 rad/s over h = 1, i.e. 30 turns, are met; tested).
 * Keys as rot_curve_create (any non-zero scale and sign; sign-aligned, so
 * a rate describes the rotation, not the quaternion's sign).
 * opt (NULL = defaults): only extrapolate applies (EXTEND continues the
 * end segment's cubic; LOOP, CLAMP, ERROR as for every kind); end,
 * omega_start/omega_end, tangent, tension/continuity/bias and tcb are
 * ignored (not checked beyond rot_curve_create_ex's option checks).
 * Rates from a tangent rule (Catmull-Rom, Shoemake, TCB) come from
 * rot_curve_tangents below.
 * Pose curves of kind HERMITE are refused (ROT_EINVAL): there is no way to
 * pass rates through rot_pose_curve_create.
 * Errors: ROT_EINVAL for NULL times, keys, rate_out or out, n = 0, an n
 * whose storage overflows size_t, or bad options (as rot_curve_create_ex);
 * ROT_ENOTINIT for options of version 0; ROT_EDOM for a non-finite rate (in
 * either array), then rot_curve_create's ROT_EDOM and ROT_ERANGE cases
 * (times, keys; ROT_ERANGE also when an offset h rate/3 exceeds 2^50 rad, a
 * phase no double resolves); ROT_ENOMEM.
 * *out is written only on success. Memory: rot_curve_create's plus 48 bytes
 * per key (the rates are kept); the rates are copied. */
ROT_API rot_status rot_curve_create_hermite(const double *times, const rot_quat *keys,
                                            const rot_vec3 *rate_in, const rot_vec3 *rate_out,
                                            size_t n, const rot_curve_options *opt,
                                            rot_curve **out);

/* The knot rates (body frame, per time unit) that a BEZIER or SQUAD curve
 * built by rot_curve_create_ex(kind, times, keys, n, opt) uses: the tangent
 * rule (rot_curve_tangent: Catmull-Rom, Shoemake or TCB) at interior keys
 * and the end condition (rot_curve_end) at the ends. rate_in[k] is the rate
 * arriving at key k, rate_out[k] leaving it (equal except for TCB with
 * continuity != 0 and for SHOEMAKE on non-uniform knots). At the ends, which
 * have one side only: rate_in[0] = rate_out[0] and rate_out[n-1] =
 * rate_in[n-1], except PERIODIC, where rate_in[0] = rate_in[n-1] and
 * rate_out[n-1] = rate_out[0] (the closing key). n = 1: zero rates.
 * rot_curve_create_hermite(times, keys, rate_in, rate_out, n, ...) then
 * gives the BEZIER curve of the same options (to rounding), so a tangent
 * rule, TCB included, serves Hermite curves too, and the rates can be
 * edited before.
 * Errors: ROT_EINVAL for a kind other than BEZIER and SQUAD, NULL pointers,
 * n = 0; otherwise exactly rot_curve_create_ex's errors for the same
 * arguments (options, times, keys, PERIODIC closure, clamped rates,
 * per-key TCB values); ROT_ENOMEM. rate_in and rate_out (n each) are
 * written only on success. */
ROT_API rot_status rot_curve_tangents(rot_curve_kind kind, const double *times,
                                      const rot_quat *keys, size_t n,
                                      const rot_curve_options *opt, rot_vec3 *rate_in,
                                      rot_vec3 *rate_out);

/* ---- STEP curves and glTF 2.0 rotation samplers ---- */

/* ROT_CURVE_STEP (rot_curve_create / rot_curve_create_ex): q(t) = key k for
 * t_k <= t < t_{k+1}, the last key at t_{n-1} (at a knot the key of that
 * knot), omega = alpha = 0 everywhere. The end condition and the tangent
 * rule do not apply (as for SLERP); CLAMP and EXTEND both hold the end keys;
 * LOOP repeats the steps. Keys are returned up to sign (sign aligned, as
 * for every kind).
 * Pose curves of kind STEP (rot_pose_curve_create[_ex], DECOUPLED): with
 * the default translation rule (ROT_POSE_TRANSLATION_AUTO) the position
 * steps too: the key position of the same key, velocity zero; an explicit
 * LINEAR, HERMITE or SPLINE rule is honoured as asked (the position then
 * moves while the rotation steps). SCREW is SLERP only (ROT_EINVAL).
 * Implementation notes (may change between versions): no segment data
 * (16 bytes of knots and 32 of key per key). On the last segment the
 * switch to the last key is at tau = (t - t_{n-2})/h >= 1, so a time
 * within one rounding below t_{n-1} can already give the last key. */

/* glTF 2.0 animation sampler interpolation (animation.sampler.interpolation). */
typedef enum rot_gltf_interpolation {
    ROT_GLTF_LINEAR = 0,
    ROT_GLTF_STEP = 1,
    ROT_GLTF_CUBICSPLINE = 2
} rot_gltf_interpolation;

/* A rotation curve that evaluates a glTF 2.0 rotation sampler as the
 * specification does (glTF 2.0 Specification, Appendix C "Animation
 * Sampler Interpolation Modes"; section 3.11 "Animations" for the
 * clamping outside the input range).
 * times: the sampler's input accessor (n key times, seconds, strictly
 * increasing). values: the output accessor as doubles, quaternions
 * (x, y, z, w): 4 n of them for LINEAR and STEP (v_k at values[4k]), 12 n
 * for CUBICSPLINE (per key the in-tangent a_k, the value v_k, the
 * out-tangent b_k: values[12k], values[12k + 4], values[12k + 8]). Both
 * arrays are copied. With t_k <= t <= t_{k+1}, h = t_{k+1} - t_k,
 * s = (t - t_k)/h:
 *   LINEAR       the spec's slerp, v_k to sign(v_k . v_{k+1}) v_{k+1} along
 *                the short arc: a ROT_CURVE_SLERP curve. The same rotation
 *                as the spec at every t; the quaternion may be the spec's
 *                negated (rotkit's output is continuous in t, the spec's
 *                changes sign at keys where consecutive values have a
 *                negative dot product). At exactly 180 degrees
 *                (v_k . v_{k+1} = 0, where the spec's sign is 0/0) the arc
 *                is taken with sign +1: the turn by pi about the axis of
 *                vec(v_k^* v_{k+1}).
 *   STEP         v_k on [t_k, t_{k+1}) and v_{n-1} at t_{n-1}: a
 *                ROT_CURVE_STEP curve (up to sign, as LINEAR).
 *   CUBICSPLINE  ROT_CURVE_GLTF_CUBICSPLINE: component-wise
 *                p = (2s^3 - 3s^2 + 1) v_k + h (s^3 - 2s^2 + s) b_k
 *                  + (-2s^3 + 3s^2) v_{k+1} + h (s^3 - s^2) a_{k+1},
 *                q = p/|p|, with the keys and tangents exactly as given (no
 *                sign alignment: a key given as -q is a different point of
 *                the cubic, as in the spec); at t_k, q = v_k/|v_k| with
 *                v_k's own sign. omega (body frame) and alpha are the
 *                analytic rates of the normalised cubic:
 *                omega = 2 vec(p^* p')/|p|^2,
 *                alpha = 2 vec(p^* p'')/|p|^2 - 2 (p . p')/|p|^2 omega.
 *                Where p(t) = 0 (wild tangents, or v_{k+1} = -v_k, which the
 *                spec asks exporters to avoid) or is within rounding of it
 *                (|p| at most 64 DBL_EPSILON times the size of the four
 *                terms), q is the limit direction p'/|p'| (the same
 *                rotation from both sides of a simple zero; the next
 *                derivative where p' vanishes too) and omega = alpha = 0
 *                there; the same where the rates would overflow. No input
 *                makes rot_curve_eval return a non-finite value with ROT_OK.
 * Before t_0 and after t_{n-1} the first or last value is held (CLAMP,
 * omega = alpha = 0), as the spec requires; n = 1 gives the constant curve
 * v_0/|v_0| (the spec asks for at least 2 keys with CUBICSPLINE; rotkit
 * accepts 1). Values need not be unit (glTF's are; the cubic's p is
 * normalised, LINEAR and STEP keys are normalised first). The curve is an
 * ordinary rot_curve: rot_curve_eval, rot_curve_eval_n (bit for bit
 * rot_curve_eval's for CUBICSPLINE and STEP), rot_curve_get_kind etc.
 * ROT_CURVE_GLTF_CUBICSPLINE curves come only from this function:
 * rot_curve_create[_ex] and rot_pose_curve_create[_ex] refuse that kind
 * (ROT_EINVAL: no tangents).
 * Errors: ROT_EINVAL for an interp outside the enum, NULL times, values or
 * out, n = 0, or an n whose storage overflows size_t; ROT_EDOM for
 * non-finite or not strictly increasing times, a non-finite value or
 * tangent component, or a zero value quaternion; ROT_ERANGE (only when no
 * ROT_EDOM applies) for a spacing below ROT_CURVE_MIN_SPACING or a scaled
 * tangent h a_k, h b_k that overflows; ROT_ENOMEM. *out is written only on
 * success.
 * Implementation notes (may change between versions): CUBICSPLINE keeps 12
 * doubles per key (96 bytes) besides the knots and keys: the values and the
 * tangents times their segment's length (the products the spec's formula
 * forms), and evaluates the spec's formula with them (inputs beyond
 * 2^+-500 in magnitude are scaled by a power of two first, which changes no
 * result; the derivatives are formed only when omega or alpha is asked
 * for, and the near-zero fallback's term sums only when a cheap bound
 * says |p| may be near zero); rot_curve_eval at 1.0-1.3x and eval_n at
 * 1.0-1.25x SPLINE's (bench/bench_gltf.c);
 * a temporary copy of the n values (32 bytes per key) is made during
 * creation. */
ROT_API rot_status rot_curve_create_gltf(rot_gltf_interpolation interp, const double *times,
                                         const double *values, size_t n, rot_curve **out);

/* ---- Many curves at one time, strided and float32 entry points ---------
 *
 * The hot path of an animation engine: every bone's curve at one time t.
 *
 * Evaluate k curves (any kinds, each with its own knots, domain and
 * extrapolation) at one time t: the rotation of curves[i] to
 * (rot_quat *)((char *)q + i * q_stride) and, when omega is not NULL, its
 * body rate to (rot_vec3 *)((char *)omega + i * omega_stride), so results
 * land in the caller's own structs (e.g. q_stride = omega_stride =
 * sizeof(struct bone)). Strides are in bytes.
 * Results: bit for bit those of rot_curve_eval(curves[i], t, &q, omega ?
 * &w : NULL, NULL), for every kind, with or without cursors.
 * cursor: NULL, or k caller-owned entries, one per curve, that cache the
 * curve's segment between calls (read and written; any initial value is
 * valid, 0 is a fine start; a stale or garbage entry only costs a lookup).
 * With the cursors, monotone playback (t increasing from call to call)
 * finds each segment without a search; they are updated when t lies in
 * [t_0, t_{n-1}) of their curve and left alone otherwise. Does not
 * allocate. The outputs of different curves (and q and omega) must not
 * overlap; curves may repeat.
 * Strides: at least the element (sizeof(rot_quat), sizeof(rot_vec3)) and a
 * multiple of its alignment (_Alignof(double)), with q and omega aligned
 * as well; 0 or a smaller stride (which would overlap elements) and
 * misaligned strides or pointers are refused. omega_stride is ignored when
 * omega is NULL.
 * k = 0 is a no-op (NULLs allowed).
 * Errors (every check on every curve is made before anything is written:
 * on error q, omega and cursor are untouched): ROT_EINVAL for a NULL
 * curves or q with k > 0, a NULL curves[i], a bad stride or alignment, or
 * (k - 1) strides plus one element overflowing size_t; then, in the order
 * of the curves, the first refusal of t by a curve: ROT_EDOM / ROT_ERANGE
 * exactly when rot_curve_eval would refuse it (non-finite t, t outside the
 * domain under ERROR, beyond ROT_CURVE_EXTEND_MAX under EXTEND). */
ROT_API rot_status rot_curve_eval_many(const rot_curve *const *curves, size_t k, double t,
                                       size_t *cursor, rot_quat *q, size_t q_stride,
                                       rot_vec3 *omega, size_t omega_stride);

/* As rot_curve_eval_many, with float results: q points at 4 floats
 * (x, y, z, w) and omega at 3 per curve, strides in bytes (at least 16
 * and 12, multiples of _Alignof(float), pointers aligned). Each component
 * is the float rounding of rot_curve_eval_many's double result, bit for
 * bit (a rate beyond FLT_MAX becomes +-Inf, as the rounding does). Errors
 * and the cursor as rot_curve_eval_many. */
ROT_API rot_status rot_curve_eval_many_f32(const rot_curve *const *curves, size_t k, double t,
                                           size_t *cursor, float *q, size_t q_stride,
                                           float *omega, size_t omega_stride);

/* rot_curve_eval_n with strided outputs: sample i to (char *)q + i *
 * q_stride (and omega, alpha when not NULL, with their strides), bytes;
 * the same stride rules as rot_curve_eval_many (alpha_stride like
 * omega_stride). Results bit for bit those of rot_curve_eval_n on the same
 * times. Does not allocate. n = 0 is a no-op.
 * Errors: as rot_curve_eval_n, plus ROT_EINVAL for a bad stride or
 * alignment; all times are checked first and nothing is written on
 * error. */
ROT_API rot_status rot_curve_eval_n_strided(const rot_curve *curve, const double *t, size_t n,
                                            rot_quat *q, size_t q_stride, rot_vec3 *omega,
                                            size_t omega_stride, rot_vec3 *alpha,
                                            size_t alpha_stride);

/* rot_curve_eval_n over float data: n float times in, q as 4 n floats
 * (x, y, z, w) and omega, alpha (when not NULL) as 3 n floats out. Double
 * inside: each component is the float rounding of rot_curve_eval_n on the
 * times widened to double (exact), bit for bit (so within half a float ulp
 * of the double result; rates beyond FLT_MAX become +-Inf). Does not
 * allocate. n = 0 is a no-op.
 * Errors: as rot_curve_eval_n (ROT_EINVAL for NULL curve, t or q with
 * n > 0, or n * sizeof(rot_quat) overflowing size_t; ROT_EDOM / ROT_ERANGE
 * for a time rot_curve_eval would refuse); all times are checked first and
 * nothing is written on error. */
ROT_API rot_status rot_curve_eval_n_f32(const rot_curve *curve, const float *t, size_t n,
                                        float *q, float *omega, float *alpha);

/* rot_curve_create_ex over float data (a glTF sampler's input and output
 * accessors, glm/cglm arrays): n float times and 4 n floats of keys
 * (x, y, z, w). They are widened to double (exact) and the curve is the one
 * rot_curve_create_ex builds from the widened arrays, bit for bit (same
 * kinds, options, precision: double inside). Keys unit to float precision
 * are normalised like any other key. Allocates a temporary copy of 40 bytes
 * per key, freed before returning.
 * Errors: as rot_curve_create_ex (ROT_EINVAL for NULL pointers, n = 0, a
 * kind that needs per-key data, e.g. HERMITE, ...), ROT_EINVAL also when
 * 40 n overflows size_t; ROT_ENOMEM when the copy cannot be allocated.
 * *out is written only on success. */
ROT_API rot_status rot_curve_create_f32(rot_curve_kind kind, const float *times,
                                        const float *keys, size_t n,
                                        const rot_curve_options *opt, rot_curve **out);

/* Implementation notes (may change between versions).
 * rot_curve_eval_many: inside [t_0, t_{n-1}) the cursor's segment is used
 * when it holds t, else the next one, else the time index (as
 * rot_curve_eval); then the kind's own evaluation. At the end knot,
 * outside the domain and for one-key curves it calls rot_curve_eval.
 * rot_curve_eval_n_strided and rot_curve_eval_n_f32 check every time once,
 * then run rot_curve_eval_n's loop (without a second check) on blocks of
 * 64 samples (its runs restart at the multiples of 64 of the call, so the
 * blocks give the same results) into stack buffers and copy them out
 * (rot_curve_eval_n_f32: blocks of 256, times and results converted by
 * flat loops). Measured (bench/bench_many.c, module many, 100
 * curves of 40 keys, 600 frames; a shared, noisy machine): eval_many with
 * cursors 0.15-0.6x a cached-segment Eigen Quaterniond::slerp loop over the
 * same keys (SLERP), 0.5x (SPLINE values); without cursors about a
 * rot_curve_eval loop. rot_curve_eval_n_f32 against rot_curve_eval_n:
 * 0.7-1.1x (SPLINE; min-of-300 interleaved loops 1.04x); SLERP, whose
 * own batch path is about 8 ns a sample: values 1.07-1.09x (min-of-300
 * loops; before 1.15-1.17x), with omega 1.15x (before 1.17-1.2x). What
 * remains is the conversion pass: one float in, 4 (7 with omega) doubles
 * out per sample, about 0.6 (1.3) ns a sample. */

/* Implementation notes (may change between versions).
 * Storage: one allocation per curve: a header (96 bytes), then per key the
 * time (8 bytes), one entry of a time index (8), the sign-aligned unit key
 * (32) and the data of the segment that starts there: SLERP phi (24),
 * BEZIER/HERMITE v1, v2, v3 and SQUAD phi, a^+, a^- (72), the splines
 * phi, b, c (72; a = phi - b - c, so tau = 1 gives exactly phi): 72 bytes
 * per key for SLERP, 120 for the others, plus the rates in and out (48)
 * for HERMITE. The time index cuts [t_0, t_{n-1}] into n - 1 equal
 * buckets, each naming the segment at its start, so evaluation at random
 * times is a constant-time lookup for evenly spread knots (a binary search
 * otherwise). Construction work: 24 bytes per key for the steps, plus 48
 * for BEZIER/SQUAD/HERMITE (knot rates in and out) and 48 for SPLINE (knot rates
 * and the block solver's right-hand sides; the solver's 3x3 factors use the
 * segment storage before the coefficients are written, the segment
 * geometry is recomputed where needed; PERIODIC adds 72 for the border
 * columns).
 * SPLINE solve: Newton's method on the knot rates from the linearised
 * solution, with a 3x3 block-tridiagonal (Thomas) solve per step (a
 * bordered one for PERIODIC), reusing a factorisation while it converges;
 * for extreme data (steps near pi next to spacing jumps of 100 or more) the
 * quadratic term is switched on gradually (homotopy).
 * rot_curve_eval_n walks the segments along increasing runs (no search per
 * sample; a time before its predecessor restarts with a lookup), in blocks
 * that end at the multiples of 64 samples of the call (as
 * rot_pose_curve_eval_n's, so the two give the same rotations). SLERP
 * sets up each segment's fixed arc once (|phi|^2/4, q_i (phi, 0), 1/h; no
 * square root) and evaluates every sample on its own, cos and sinc
 * polynomials of tau^2 |phi|^2/4 and one Newton step to unit norm, 2 or 4
 * samples at a time in SIMD lanes in the scalar order (so each sample's
 * bits depend on its time alone, on every target); the splines evaluate
 * their cubic with quaternion coefficients formed once per segment.
 * Measured against rot_curve_eval: 3 eps (SLERP) and 3.5 eps (splines) per
 * component at most, | |q| - 1 | <= 2 eps. A spline segment whose
 * coefficients are large (|phi| + |b| + |c| > 4: steps near pi, or a short
 * segment next to a long one, where b and c cancel) is evaluated with
 * rot_curve_eval's own formula, bit for bit, because the quaternion
 * coefficients' rounding would exceed the bound there (13 to 33 eps were
 * seen at spacing ratios of 50 to 1000).
 * BEZIER, HERMITE and SQUAD evaluate their products of exponentials
 * directly (three Exp for BEZIER/HERMITE, two for SQUAD, no libm call
 * while each factor turns by at most pi; the first factor as
 * c q_{k-1} + k q_{k-1} (v, 0) and, for BEZIER/HERMITE, Exp(b2 v2) Exp(b3 v3)
 * expanded, so one quaternion product waits for the polynomials);
 * rot_curve_eval_n runs the same operations on two samples at a time in
 * SIMD lanes (the scalar order, so the same bits); omega and alpha are
 * analytic: for BEZIER/HERMITE the chain rule over
 * the three fixed-axis factors (each rate rotated back with the factor's own
 * quaternion), for SQUAD the fixed-axis factor plus Park-Ravani's J_r and
 * its derivative for Exp(u L) (the spline kinds' coefficients, from the
 * same sin/cos pair as the Exp). q is computed the same way with or without
 * rates, and rot_curve_eval_n runs the same per-sample formula, so both are
 * bit for bit rot_curve_eval's. Measured (bench/bench_curve_hermite.c,
 * ratios to SPLINE in the same run, best of several runs, shared noisy
 * machine; --quick, 100 keys): rot_curve_eval 1.1-1.45x (values),
 * 1.2-1.35x (+omega), 1.1-1.3x (+alpha); rot_curve_eval_n 1.05-1.3x in
 * every mode (one loaded run over 1000 keys: up to 1.56x for eval_n
 * values, 1.52x for eval +omega).
 * Kinds are rows of one table (src/curve_kind.h), each in its own file
 * (src/curve_slerp.c, src/curve_bezier.c, src/curve_spline.c); the knots
 * (times, index, extrapolation) are src/knots.c's, shared with the pose
 * curves. */

/* ==== SECTION: averaging and smoothing (src/mean*.c, src/smooth*.c, src/stabilize.c) ==== */

/* ---- Averaging ----------------------------------------------------------
 *
 * Common rules of rot_mean / rot_mean_ex:
 *   - q[0..n-1] are rotations; each is normalised before use (so the
 *     4-decimal quaternions of recorded data are fine), q and -q are the
 *     same sample. A zero or non-finite q[k] is refused (ROT_EDOM), even
 *     when its weight is 0.
 *   - weights NULL means equal weights. Otherwise every weight must be
 *     finite and >= 0 and at least one > 0 (else ROT_EDOM); only the ratios
 *     matter. Weights far from 1 (the largest outside [2^-500, 2^500]) are
 *     used as a copy scaled by the power of two that brings the largest
 *     into [0.5, 1) (exact; rot_mean_ex allocates it: ROT_ENOMEM), so
 *     subnormal weights or weights whose sum overflows work too. A sample
 *     of weight 0 (or -0.0) takes no part in the mean or in the degeneracy
 *     rules below.
 *   - n = 0, n * sizeof(rot_quat) overflowing size_t, a NULL q or out, or a
 *     bad method: ROT_EINVAL.
 *   - One sample (or one sample of non-zero weight) returns that sample,
 *     normalised, for every method (with w >= 0).
 *   - The result does not depend on the order of the samples (up to the
 *     rounding of the sums, a few ulps) nor on the sign of any q[k] (for
 *     MEDIAN: when all samples lie within pi/2 of the result, see below).
 *   - The result is written with the canonical sign: w >= 0, and where
 *     w = 0 (a half turn) the first non-zero of x, y, z positive. On error
 *     out is untouched, except ROT_ENOCONV (see rot_mean_ex).
 *   - The same bits (result, status, rot_mean_info) on every SIMD dispatch
 *     target (see "SIMD targets" above), for every method.
 *
 * Degenerate input. Where the method's answer is not unique the functions
 * return ROT_EDEGENERATE instead of an arbitrary rotation. The rule for each
 * method, with tol = ROT_MEAN_DEGENERATE_TOL:
 *   QUAT    Markley's matrix M = sum w_k q_k q_k^T (eigenvalues l1 >= l2 >=
 *           ...) has l1 - l2 <= tol * l1 (the eigenvector is not unique:
 *           e.g. {I, Rx(pi)}, three rotations 120 degrees apart about one
 *           axis), or a sample's sign is ambiguous, |q_k . e| <= tol with e
 *           the top eigenvector (a sample a half turn from the mean), or the
 *           aligned sum vanishes. (Only evaluated when the one-pass test
 *           of rot_mean_ex does not already prove the alignment unique.)
 *   SVD     with S = sum w_k R(q_k) = U diag(s1, s2, s3) V^T and
 *           d = det(U) det(V): s2 + d s3 <= tol * s1 (the Procrustes
 *           maximiser of tr(R^T S) is not unique; e.g. {I, Rx(pi)} gives
 *           S = diag(2, 0, 0)).
 *   KARCHER the QUAT start is degenerate (when no initial estimate is
 *           given), or at the converged estimate some sample lies at a
 *           geodesic distance >= pi/2 - tol: uniqueness of the geodesic L2
 *           mean is only guaranteed for data inside a ball of radius pi/2
 *           (Afsari 2011; Hartley, Trumpf, Dai, Li 2013, Sec. 5), and
 *           outside it two rotations pi apart or three 120 degrees apart
 *           have several minimisers.
 *   MEDIAN  the start (Markley's eigenvector) is degenerate as for QUAT; or
 *           the samples within pi/2 - tol of the estimate carry at most half
 *           of the total weight; or the cost is flat along some direction at
 *           the estimate, whether or not it is a sample (the data lie on one
 *           geodesic through it with balanced weights, e.g. two samples of
 *           equal weight: every point between them is a median). The L1
 *           median may have up to half of the weight anywhere else
 *           (outliers), which is what it is for. These MEDIAN rules are
 *           heuristics, not a proof: the L1 cost is only known to have a
 *           single minimiser when all samples lie within pi/2 of it. With
 *           samples beyond that (e.g. {I, Rx(pi), R_(1,1,0)(pi)}, whose cost
 *           is the same at R and at R^-1) a second minimum may exist, and
 *           which one the iteration finds can then depend on the order and
 *           signs of the samples. Check rot_quat_distance from the result to
 *           the samples when your data may be spread that far.
 */

/* The values are part of the contract, and a method has the same value in
 * rot_mean_method and rot_smooth_method (ROT_MEAN_QUAT == ROT_SMOOTH_QUAT,
 * ...): KARCHER 0, QUAT 1, SVD 2, MEDIAN 3. New methods get the next
 * values; ROT_MEAN_METHOD_COUNT is one past the last. */
typedef enum rot_mean_method {
    ROT_MEAN_KARCHER = 0, /* geodesic L2 (maximum-likelihood, Karcher/Frechet)
                             mean: argmin_R sum w_k d_geo(R, R_k)^2 */
    ROT_MEAN_QUAT = 1,    /* sign-aligned weighted quaternion average,
                             renormalised (signs from Markley's eigenvector
                             where a one-pass test cannot prove them) */
    ROT_MEAN_SVD = 2,     /* weighted sum of rotation matrices projected to
                             SO(3) by SVD (the chordal L2 mean) */
    ROT_MEAN_MEDIAN = 3   /* geodesic L1 median: argmin_R sum w_k d_geo(R, R_k),
                             Weiszfeld iteration on SO(3) */
} rot_mean_method;

/* The number of averaging methods: valid values are 0 .. COUNT - 1. */
#define ROT_MEAN_METHOD_COUNT 4

/* Tolerance of the degeneracy rules above (dimensionless for QUAT and SVD,
 * radians for KARCHER and MEDIAN). */
#define ROT_MEAN_DEGENERATE_TOL 1e-9

/* Options of rot_mean_ex. Initialise with ROT_MEAN_OPTIONS_INIT or
 * rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), then change
 * fields. A zero-initialised struct (version 0) is refused with
 * ROT_ENOTINIT. */
#define ROT_MEAN_OPTIONS_VERSION 1

typedef struct rot_mean_options {
    unsigned int version;   /* ROT_MEAN_OPTIONS_VERSION (set by _init) */
    double tolerance;       /* radians, > 0: KARCHER stops when the
                               distance still to go, predicted from the
                               last two steps, is <= tolerance; MEDIAN
                               when also the update step |delta| is
                               (default 1e-14; see rot_mean_ex) */
    int max_iterations;     /* >= 1: cap on the iterations of KARCHER and
                               MEDIAN (default 1000) */
    const rot_quat *initial;/* start of KARCHER / MEDIAN (normalised; any
                               sign), or NULL for the default start: the QUAT
                               mean for KARCHER, Markley's eigenvector for
                               MEDIAN (default NULL). QUAT and SVD ignore it
                               (it is not even read) */
} rot_mean_options;

/* The defaults, in field order: tolerance 1e-14 rad, max_iterations 1000,
 * initial NULL. */
#define ROT_MEAN_OPTIONS_INIT { ROT_MEAN_OPTIONS_VERSION, 1e-14, 1000, NULL }

/* What an iterative mean did. */
typedef struct rot_mean_info {
    int iterations;     /* update steps taken (0 for QUAT and SVD) */
    double final_step;  /* radians: |delta| of the last step (0 for QUAT and
                           SVD, and when MEDIAN stopped exactly on a sample) */
} rot_mean_info;

/* Write the defaults of options version `version` (pass
 * ROT_MEAN_OPTIONS_VERSION) into *opt, no more than that version's bytes.
 * Errors: ROT_EINVAL (NULL opt, version 0 or newer than the library's). */
ROT_API rot_status rot_mean_options_init(rot_mean_options *opt, unsigned int version);

/* The weighted mean of n rotations by `method`, with the default options.
 * Same as rot_mean_ex(method, q, weights, n, NULL, out, NULL); see the
 * common rules above and rot_mean_ex for the methods. */
ROT_API rot_status rot_mean(rot_mean_method method, const rot_quat *q,
                            const double *weights, size_t n, rot_quat *out);

/* The weighted mean of n rotations. opt may be NULL (defaults); info may be
 * NULL.
 *
 * QUAT: out = normalise(sum w_k s_k q_k) with s_k = sign(q_k . e), e the
 *   unit quaternion maximising sum w_k (q_k . e)^2 (Markley, Cheng,
 *   Crassidis, Oshman 2007, eq. 13). Gramkow (2001) shows this is a
 *   second-order approximation of the Karcher mean.
 * SVD: S = sum w_k R(q_k); out = U diag(1, 1, det(U)det(V)) V^T (the
 *   nearest rotation to S; the chordal L2 mean: it maximises
 *   sum w_k tr(R^T R_k) and is the same rotation as Markley's eigenvector e).
 * KARCHER: Riemannian gradient iteration (Manton 2004; Hartley et al. 2013,
 *   Alg. 1) m <- m Exp(delta), delta = sum w_k Log(m^* q_k) / sum w_k,
 *   from opt->initial or the QUAT mean. Stopping rule: with rho =
 *   |delta| / |delta_prev| the observed contraction, converged from the
 *   second step on when the distance still to go after this step, about
 *   |delta| rho / (1 - rho), is <= tolerance (the step itself may be
 *   larger: info->final_step is that of the last step taken); also when
 *   |delta| <= 1e-12 no longer decreases (the rounding floor of the sums,
 *   reached only for very large n). MEDIAN's rule asks |delta| <=
 *   tolerance as well.
 * MEDIAN: Weiszfeld iteration on SO(3) (Hartley, Aftab, Trumpf 2011, Alg. 1)
 *   delta = sum (w_k/t_k) v_k / sum (w_k/t_k), v_k = Log(m^* q_k),
 *   t_k = |v_k|, from opt->initial or Markley's eigenvector. Where the
 *   estimate sits on samples (t_k <= 1e-15) those samples are left out of
 *   the sums and the step is the modified one of Vardi and Zhang (2000):
 *   if |r| <= W with r = sum_{others} w_k v_k / t_k and W their weight, the
 *   sample is the median and is returned exactly (normalised input);
 *   otherwise delta is scaled by (1 - W/|r|). Safeguards that speed the
 *   iteration up without changing its fixed point are described in the
 *   implementation notes below. Stopping rule: converged when |delta| <=
 *   tolerance and the distance still to go, about |delta| rho / (1 - rho),
 *   is <= tolerance too, on the Weiszfeld step; and the rounding floor of
 *   KARCHER.
 *
 * Errors: ROT_EINVAL (NULL q or out, n = 0 or too large, bad method,
 * opt->version newer than the library's, tolerance not > 0 or not finite,
 * max_iterations < 1); ROT_ENOTINIT (opt->version 0: options not
 * initialised, e.g. a zero-initialised struct); ROT_EDOM (bad weights or samples; for KARCHER and
 * MEDIAN a zero or non-finite opt->initial); ROT_ENOMEM (no memory for
 * the scaled copy of extreme weights); ROT_EDEGENERATE (see the rules above; out
 * untouched); ROT_ENOCONV: max_iterations steps did not reach the
 * tolerance; the last estimate (the best one available) IS written to out
 * and info is filled. info is filled on success, on ROT_ENOCONV and on
 * ROT_EDEGENERATE of the iterative methods, and left untouched on every
 * other error (ROT_EINVAL, ROT_EDOM, ROT_ENOMEM, ROT_EDEGENERATE of QUAT and
 * SVD). */
ROT_API rot_status rot_mean_ex(rot_mean_method method, const rot_quat *q,
                               const double *weights, size_t n,
                               const rot_mean_options *opt, rot_quat *out,
                               rot_mean_info *info);

/* Implementation notes (may change between versions).
 * QUAT: when every sample lies within a rotation of pi/2 of the first
 *   sample of non-zero weight r (|q_k . r| > cos(pi/4) + 1e-12), the data
 *   are pairwise less than pi apart and the signs sign(q_k . r) are those of
 *   e (Perron-Frobenius), so one pass suffices (1/|q| by its series for
 *   nearly unit samples, sums in blocks of 256, four samples at a time on
 *   AVX2 and two on the other targets, into four addition chains in the
 *   same order on every target; 10^6 samples in a 0.3 rad cluster, AVX2,
 *   this shared 2-core machine, three runs: 1.36x-1.48x (median) and
 *   1.38x-1.84x (best) a plain sum over the array, was 2.7x-3.5x);
 *   otherwise M is accumulated in a second pass, its eigenvector found by
 *   cyclic Jacobi rotations, and a third pass sums.
 * KARCHER: each Log(m^* q_k) within a rotation of pi/2 (and |q_k|^2 in
 *   (1/2, 2)) is theta/|vec| = (2/w) F(|vec|^2/w^2) with F(q) =
 *   atan(sqrt q)/sqrt q from one (6,6) rational with positive coefficients
 *   evaluated homogeneously in (|vec|^2, w^2) (the rational of the slerp
 *   fast path): one division, no square root, no libm call, no branch,
 *   relative error a few ulp; four samples at a time on AVX2 and two on
 *   the other targets (the same two addition chains on every target),
 *   partial sums in blocks of 256. Samples farther out take the general Log (an
 *   atan2). Figures (10^6 samples in a 0.3 rad cluster, signs mixed, 3
 *   iterations, AVX2, this shared 2-core machine, three runs): 8.9x-9.7x
 *   (median) and 7.4x-10.5x (best) the QUAT mean of the same data, which
 *   itself became 1.6x-2.4x faster (before: 9.0x-10x of the slower QUAT).
 * MEDIAN: plain Weiszfeld is slow (and only sublinear toward a median at a
 *   data point), so three safeguards speed it up: a Newton step with the
 *   Riemannian Hessian sum w_k (1/2) cot(t_k/2) (I - u_k u_k^T), kept only
 *   when the cost sum w_k t_k went down (trust region 0.25 rad); Aitken's
 *   extrapolation of steady linear steps where Newton is not available;
 *   and moving onto the nearest sample to test it exactly (Vardi-Zhang)
 *   when the estimate comes within max(1e-6 rad, twice the extrapolated
 *   remaining distance) of it, when a Newton step was refused, or after 8
 *   steps each above 0.9 of the last (never the sample tested last; at
 *   most 16 times per call). Samples within 1e-15 rad of the estimate
 *   count as "at" it.
 * Every method is a row of one internal table (kernel, flags, work); the
 *   smoothers below run the same table's window kernels. */

/* ---- Windowed smoothing -------------------------------------------------
 *
 * out[k] is the `method` mean of the window in[k - h .. k + h], h = width/2,
 * with kernel weights weights[0 .. width-1] (weights[h] on in[k]):
 *   out[k] = mean_j { in[k + j - h] : weight weights[j] }.
 * Near the ends the window is truncated to the samples that exist and the
 * weights of the remaining samples are renormalised (divided by their sum):
 * out[0] uses in[0 .. h] with weights[h .. 2h]. A width larger than n is
 * fine (every window is truncated); a box (weights NULL) of any width above
 * 2n - 1, up to SIZE_MAX, gives exactly the outputs of width 2n - 1. Only
 * the ratios of the weights matter; weights far from 1 are rescaled by a
 * power of two as in rot_mean (exact). The output has n samples.
 *
 * QUAT: each sample of the window is aligned to the window's centre sample
 *   in[k] (sign of the dot product; not chained to its neighbour), the
 *   aligned quaternions are convolved with the weights and renormalised.
 *   Ties are broken canonically, so that the result never depends on the
 *   signs of the inputs nor on the sign of a zero: a dot product of exactly
 *   0 (a sample a half turn from a centre of weight 0) aligns the sample by
 *   the product of its and the centre's canonical signs, and the output
 *   takes w >= 0, or where w = 0 the first non-zero of x, y, z positive
 *   (the canonical sign: that of w, else of the first non-zero of x, y, z).
 * SVD: the rotation matrices are convolved and projected:
 *   out[k] = U diag(1, 1, det(U) det(V)) V^T of S = sum w_j R(q_j) (the
 *   rot_mean SVD mean of the window, with its degeneracy rule; to
 *   rounding, see the implementation notes).
 * KARCHER: the geodesic L2 mean of the window (rot_mean_ex ROT_MEAN_KARCHER
 *   with opt's tolerance and iteration cap, started from the window's QUAT
 *   mean).
 *
 * Window rule: a window spans too much rotation for a chordal mean when a
 * sample of non-zero weight lies at a geodesic distance >= pi/2 - tol
 * (tol = ROT_MEAN_DEGENERATE_TOL) from the window's result, or the method's
 * own degeneracy rule (see rot_mean) fires. Then ROT_EDEGENERATE is
 * returned and info->index names the output sample k of that window (a box
 * of 21 over a spin of 0.3 rad per sample fails at k = 1: the truncated
 * window of k = 0 spans 3 rad, its ends 1.5 rad from its mean, that of
 * k = 1 spans 3.3 rad; full windows span 6 rad). Within the rule
 * every sample is less than pi/2 from the result, so the QUAT alignment is
 * unambiguous and out[k] equals rot_mean of the window (to rounding).
 *
 * Cost: O(n width) (times the iteration count for KARCHER). No allocation
 * per sample; rot_smooth_ex allocates at most once per call (O(width)), so
 * it may return ROT_ENOMEM.
 *
 * Methods: rot_smooth_method has the values of rot_mean_method for the same
 * method (KARCHER 0, QUAT 1, SVD 2); ROT_SMOOTH_METHOD_COUNT bounds them.
 *
 * Implementation notes (may change between versions).
 *   - rot_smooth_ex and the streaming smoother run one generic window loop
 *     over the method table's window kernels (the same bits either way).
 *     rot_smooth_ex keeps its ring of 2 min(width, n) normalised samples (a
 *     rescaled kernel, if one is needed, and for QUAT their chain signs, 8
 *     bytes per slot) on the stack up to width 32 and allocates them once
 *     above. QUAT up to width 31 uses a block buffer of about 10 KB of
 *     stack instead, SVD up to width 31 one of about 5 KB.
 *   - QUAT fast path: samples are stored once with a sign chained to their
 *     neighbour's; a full window whose every link passes a chain test
 *     (|u_i . u_(i-1)| > 1 - 0.99 (1 - cos((pi/4 - 5e-10)/2)) / h^2) is
 *     summed without dot products, with bit-for-bit the result of the
 *     centre alignment above; other windows are aligned to the centre.
 *     Renormalisations of rot_smooth_ex are batched 16 at a time. Under
 *     the "avx2" target rot_smooth_ex normalises and chains 4 samples and
 *     sums and renormalises 4 such windows at a time, each lane doing the
 *     scalar operations in their order (no FMA): the same bits on every
 *     target, so batch = streaming holds under each.
 *   - SVD is computed, as the same rotation, as the unit quaternion e
 *     maximising tr(R(e)^T S) = e^T (4 M - W I) e, M = sum w_j q_j q_j^T,
 *     i.e. the top eigenvector of M (Davenport's q-method; Markley 1988), by
 *     power iteration with (M/W)^4 from the window's centre sample, stopped
 *     by a bound proven from the centre's Rayleigh quotient mu (the other
 *     eigenvalues sum to at most W - mu, which bounds both l2/l1 and the
 *     start's angle to e) once tan of the angle to e is below 2^-56 (one
 *     step for a window of spread ~0.02 rad); windows with l2/l1 possibly
 *     above 1/4 go to the SVD itself, which decides. M is kept as its 10
 *     distinct entries; rot_smooth_ex up to width 31 takes neighbouring
 *     full windows four at a time in AVX2 lanes (when the run-time dispatch
 *     chose AVX2), else two at a time in the lanes of one vector, each
 *     window with the power steps its own bound needs (the same operations
 *     per window on every target, no fused multiply-add, so the same bits
 *     as the streaming smoother, under every target).
 *     Where W - mu is below a quarter of the smallest non-zero weight,
 *     every sample is provably within pi/6 of the result and the window
 *     rule's per-sample test is skipped (it would pass).
 *   - KARCHER runs the iteration of rot_mean's KARCHER kernel one window
 *     per SIMD lane (the rational Log above, Exp by its series; a lane
 *     stops when its window has converged): the streaming smoother puts a
 *     window in both lanes of a pair, rot_smooth_ex up to width 129 takes
 *     four windows side by side (eight with AVX2). A lane performs the
 *     same IEEE operations whatever its neighbours and the target, so the
 *     batch and the streaming smoother give the same bits. A window with a
 *     sample (of non-zero weight) farther than pi/8 from its centre
 *     sample, or that needs more than 8 iterations or the cap, is computed
 *     by rot_mean's kernel from the window's QUAT mean, with its rules. A
 *     window of the width-5 bench (spread ~0.02 rad) takes two
 *     iterations: about 9x-13x the plain 5-tap weighted sum on this
 *     machine (AVX2; was 50x-90x).
 *   - Vector code (SSE2, or GCC/Clang vector extensions) performs the same
 *     IEEE operations as the scalar reference built with ROTKIT_SIMD=OFF:
 *     the results are the same bits.
 */

/* The values are part of the contract and equal those of the same method
 * in rot_mean_method (the window mean is that method's mean). (Before
 * 0.2.0 QUAT was 0, SVD 1, KARCHER 2.) */
typedef enum rot_smooth_method {
    ROT_SMOOTH_KARCHER = 0, /* = ROT_MEAN_KARCHER */
    ROT_SMOOTH_QUAT = 1,    /* = ROT_MEAN_QUAT */
    ROT_SMOOTH_SVD = 2      /* = ROT_MEAN_SVD */
} rot_smooth_method;

/* The number of smoothing methods: valid values are 0 .. COUNT - 1. */
#define ROT_SMOOTH_METHOD_COUNT 3

/* Options of rot_smooth_ex / rot_smoother_create (KARCHER only so far).
 * Initialise with ROT_SMOOTH_OPTIONS_INIT or
 * rot_smooth_options_init(&opt, ROT_SMOOTH_OPTIONS_VERSION), then change
 * fields. A zero-initialised struct (version 0) is refused with
 * ROT_ENOTINIT. */
#define ROT_SMOOTH_OPTIONS_VERSION 1

typedef struct rot_smooth_options {
    unsigned int version; /* ROT_SMOOTH_OPTIONS_VERSION (set by _init) */
    double tolerance;     /* radians, > 0, KARCHER step tolerance (1e-14) */
    int max_iterations;   /* >= 1, KARCHER iteration cap per window (1000) */
} rot_smooth_options;

/* The defaults, in field order: tolerance 1e-14, max_iterations 1000. */
#define ROT_SMOOTH_OPTIONS_INIT { ROT_SMOOTH_OPTIONS_VERSION, 1e-14, 1000 }

/* Where and why a smoothing call failed. */
typedef struct rot_smooth_info {
    size_t index;         /* on ROT_EDEGENERATE / ROT_ENOCONV / per-window
                             ROT_EDOM: the output sample whose window failed;
                             n on success */
    int max_iterations;   /* KARCHER: the most iterations a window needed
                             (0 for QUAT and SVD) */
} rot_smooth_info;

/* Write the defaults of options version `version` (pass
 * ROT_SMOOTH_OPTIONS_VERSION) into *opt, no more than that version's bytes.
 * Errors: ROT_EINVAL (NULL opt, version 0 or newer than the library's). */
ROT_API rot_status rot_smooth_options_init(rot_smooth_options *opt, unsigned int version);

/* Smooth n rotations with a sliding window (see the rules above), default
 * options. Same as rot_smooth_ex(method, in, n, weights, width, NULL, out,
 * NULL). */
ROT_API rot_status rot_smooth(rot_smooth_method method, const rot_quat *in, size_t n,
                              const double *weights, size_t width, rot_quat *out);

/* Smooth n rotations. weights: width kernel weights (NULL: a box), finite,
 * >= 0, not all zero; width odd and >= 1. in must not be zero or
 * non-finite anywhere. out must not overlap in (checked). opt, info may be
 * NULL.
 * Errors, with nothing written (out and info untouched): ROT_EINVAL (NULL
 * in or out, n = 0 or n * sizeof(rot_quat) overflowing, width even or 0, weights given with
 * width * sizeof(double) overflowing, bad method, overlapping in/out, bad
 * opt: version newer than the library's, tolerance not > 0 or not finite,
 * max_iterations < 1); ROT_ENOTINIT (opt->version 0: options not
 * initialised); ROT_EDOM (bad weights, a zero or non-finite sample);
 * ROT_ENOMEM
 * (see Cost above).
 * Errors found at a window, with out[0 .. info->index - 1] written and the
 * rest untouched: ROT_EDOM (the truncated kernel has zero weight at that
 * window, e.g. weights {1, 0, 0} at k = 0), ROT_EDEGENERATE (window rule),
 * ROT_ENOCONV (KARCHER did not converge; out[index] is NOT written). */
ROT_API rot_status rot_smooth_ex(rot_smooth_method method, const rot_quat *in, size_t n,
                                 const double *weights, size_t width,
                                 const rot_smooth_options *opt, rot_quat *out,
                                 rot_smooth_info *info);

/* Kernel helpers: fill weights[0 .. width-1] (width odd >= 1), normalised to
 * sum 1, symmetric about weights[width/2].
 *   box:      all 1/width.
 *   binomial: C(width-1, j) / 2^(width-1) (the (width-1)-fold convolution of
 *             {1/2, 1/2}; variance (width-1)/4 samples^2), computed outward
 *             from the centre so no width overflows (far tails may
 *             underflow to 0).
 *   gaussian: exp(-(j - h)^2 / (2 sigma^2)) / sum, sigma in samples, finite
 *             and > 0.
 * Errors: ROT_EINVAL (NULL, width even or 0, width * sizeof(double)
 * overflowing size_t); ROT_EDOM (bad sigma). */
ROT_API rot_status rot_smooth_kernel_box(size_t width, double *weights);
ROT_API rot_status rot_smooth_kernel_binomial(size_t width, double *weights);
ROT_API rot_status rot_smooth_kernel_gaussian(size_t width, double sigma, double *weights);

/* ---- Streaming smoother -------------------------------------------------
 * A sliding-window smoother for real-time use: push samples one at a time;
 * the output for sample j comes out when sample j + h has been pushed
 * (fixed lag h = width/2 samples); rot_smoother_flush emits the last
 * min(h, pushed) outputs. The outputs are bit-for-bit those of rot_smooth_ex
 * on the whole sequence (same method, kernel, options). O(width) memory,
 * allocated once in _create; push and flush never allocate. */
typedef struct rot_smoother rot_smoother;

/* Create a smoother. weights: width kernel weights copied (NULL: a box);
 * width odd >= 1; opt may be NULL. Extreme weights are rescaled as by
 * rot_smooth_ex (the same bits).
 * Errors: ROT_EINVAL (NULL out, bad width, method or opt (as rot_smooth_ex),
 * or a ring of 2 width quaternions whose byte count overflows size_t),
 * ROT_ENOTINIT (opt->version 0), ROT_EDOM (bad weights), ROT_ENOMEM. *out is set only on success. */
ROT_API rot_status rot_smoother_create(rot_smooth_method method, const double *weights,
                                       size_t width, const rot_smooth_options *opt,
                                       rot_smoother **out);

/* Free a smoother (NULL is fine). */
ROT_API void rot_smoother_free(rot_smoother *s);

/* Push the next sample q. If an output became ready (from the (h+1)-th push
 * on) it is written to *out and *n_out = 1, else *n_out = 0. Outputs come
 * in order: the j-th output written since create/flush is sample j.
 * info (may be NULL), when an output was due: index = that output sample
 * (written or failed), max_iterations = the most KARCHER iterations of a
 * window so far.
 * Errors: ROT_EINVAL (NULL s, q, out or n_out); ROT_EDOM (zero or
 * non-finite q: the sample is NOT taken, nothing changes); on both, out,
 * *n_out and info are untouched. Window errors as
 * rot_smooth_ex (ROT_EDOM zero-weight window, ROT_EDEGENERATE,
 * ROT_ENOCONV): the sample IS taken, that output is skipped (*n_out = 0)
 * and the next push continues with the following output. */
ROT_API rot_status rot_smoother_push(rot_smoother *s, const rot_quat *q, rot_quat *out,
                                     size_t *n_out, rot_smooth_info *info);

/* End the sequence: write the remaining min(h, pushed) outputs to
 * out[0 .. *n_out - 1] (room for width/2 quaternions needed) and reset the
 * smoother for a new sequence. On a window error the outputs before the
 * failing one are written, *n_out counts them, info->index names the
 * failing sample, and the smoother is reset all the same (on success
 * info->index = the number of samples of the sequence).
 * Errors: ROT_EINVAL (NULL s, n_out, or out when outputs are pending);
 * window errors as rot_smoother_push. */
ROT_API rot_status rot_smoother_flush(rot_smoother *s, rot_quat *out, size_t *n_out,
                                      rot_smooth_info *info);

/* Forget all pushed samples (start a new sequence without flushing). NULL
 * is fine. */
ROT_API void rot_smoother_reset(rot_smoother *s);

/* ---- Smoothing in time --------------------------------------------------
 *
 * The windowed smoothers above count samples. Recorded trajectories are
 * sampled unevenly and have gaps, so these count time instead. Inputs are
 * timestamps t[0..n-1] (any time unit, finite, non-decreasing: a repeated
 * time is allowed and counts as two samples at the same time) and
 * rotations in[0..n-1].
 *
 * Segments. Two consecutive samples more than opt->max_gap apart
 * (t[i+1] - t[i] > max_gap) belong to different segments, and no window
 * crosses from one segment into another: each segment is smoothed on its
 * own, with the same truncated and renormalised windows at its ends as
 * rot_smooth has at the ends of the whole sequence. max_gap 0 (the
 * default) or +INFINITY: no splitting.
 *
 * Window. With H = half_width (> 0, in the unit of t), out[k] is the
 * `method` mean (QUAT, SVD or KARCHER, exactly as for rot_smooth_ex) of the
 * samples j of k's segment with |t[j] - t[k]| <= H, sample j weighted by
 * K(t[j] - t[k]), the kernel evaluated at its actual time offset d:
 *   TRIWEIGHT (default)  K(d) = (1 - (d/H)^2)^3, a smooth bell that falls
 *                        to 0 at |d| = H with zero slope and curvature;
 *                        standard deviation H/3: the time counterpart of
 *                        the binomial kernel (whose width-W version has
 *                        sd sqrt(W - 1)/2 samples over a half-width of
 *                        (W - 1)/2 samples);
 *   GAUSSIAN             K(d) = exp(-d^2 / (2 sigma^2)), cut at |d| <= H
 *                        (opt->sigma; 0 means H/3);
 *   BOX                  K(d) = 1.
 * K(0) = 1, so every window has positive weight, and a sample alone in its
 * window (isolated by gaps) is returned as it is (normalised, canonical
 * sign for QUAT). On evenly spaced times t[k] = t0 + k dt the result is
 * that of rot_smooth_ex with the kernel weights K((j - h) dt), h the number
 * of whole steps dt within H (to rounding: the weights are computed from
 * the times). The window rule, the degeneracy rules and the accuracy are
 * those of rot_smooth_ex.
 *
 * Cost: O(sum of the window sizes) kernel evaluations and means, the same
 * per window as rot_smooth_ex. rot_smooth_timed allocates once per call
 * (O(largest window)); the streaming smoother allocates only in _create.
 */
typedef enum rot_time_kernel {
    ROT_TIME_KERNEL_TRIWEIGHT = 0, /* (1 - (d/H)^2)^3, the default */
    ROT_TIME_KERNEL_GAUSSIAN = 1,  /* exp(-d^2 / (2 sigma^2)), |d| <= H */
    ROT_TIME_KERNEL_BOX = 2        /* 1 for |d| <= H */
} rot_time_kernel;

/* The number of time kernels: valid values are 0 .. COUNT - 1. */
#define ROT_TIME_KERNEL_COUNT 3

/* Options of the timed smoothers (rotations and poses, batch and
 * streaming). Initialise with ROT_TIMED_OPTIONS_INIT or
 * rot_timed_options_init(&opt, ROT_TIMED_OPTIONS_VERSION), then change
 * fields. A zero-initialised struct (version 0) is refused with
 * ROT_ENOTINIT. */
#define ROT_TIMED_OPTIONS_VERSION 1

typedef struct rot_timed_options {
    unsigned int version;   /* ROT_TIMED_OPTIONS_VERSION (set by _init) */
    rot_time_kernel kernel; /* default ROT_TIME_KERNEL_TRIWEIGHT */
    double sigma;           /* GAUSSIAN: standard deviation in time units,
                               finite and >= 0; 0 (default) means H/3
                               (at least the smallest positive double).
                               Must be 0 for the other kernels */
    double max_gap;         /* time units, >= 0 or +INFINITY: windows never
                               cross a step t[i+1] - t[i] > max_gap;
                               0 (default) means no limit */
    double tolerance;       /* KARCHER step tolerance, radians, > 0 (1e-14) */
    int max_iterations;     /* KARCHER iteration cap per window, >= 1 (1000) */
} rot_timed_options;

/* The defaults, in field order. */
#define ROT_TIMED_OPTIONS_INIT \
    { ROT_TIMED_OPTIONS_VERSION, ROT_TIME_KERNEL_TRIWEIGHT, 0.0, 0.0, 1e-14, 1000 }

/* Write the defaults of options version `version` (pass
 * ROT_TIMED_OPTIONS_VERSION) into *opt, no more than that version's bytes.
 * Errors: ROT_EINVAL (NULL opt, version 0 or newer than the library's). */
ROT_API rot_status rot_timed_options_init(rot_timed_options *opt, unsigned int version);

/* Smooth n timed rotations (see the rules above). opt and info may be
 * NULL; out must not overlap t or in.
 * Errors, with nothing written (out and info untouched): ROT_EINVAL (NULL
 * t, in or out, n = 0 or n * sizeof(rot_quat) overflowing, bad method,
 * half_width not > 0 or not finite, overlapping arrays, bad opt: version
 * newer than the library's, bad kernel, sigma negative, non-finite, or
 * non-zero for a kernel other than GAUSSIAN, max_gap negative or NaN,
 * tolerance not > 0 or not finite, max_iterations < 1); ROT_ENOTINIT
 * (opt->version 0); ROT_EDOM (a non-finite time, a time before its
 * predecessor, a zero or non-finite sample); ROT_ENOMEM.
 * Errors found at a window, with out[0 .. info->index - 1] written and the
 * rest untouched: ROT_EDEGENERATE (window rule), ROT_ENOCONV (KARCHER did
 * not converge; out[index] is NOT written). On success info->index = n and
 * info->max_iterations is as for rot_smooth_ex. */
ROT_API rot_status rot_smooth_timed(rot_smooth_method method, const double *t,
                                    const rot_quat *in, size_t n, double half_width,
                                    const rot_timed_options *opt, rot_quat *out,
                                    rot_smooth_info *info);

/* ---- Streaming timed smoother -------------------------------------------
 * rot_smooth_timed one sample at a time. The output of sample k is due
 * when a sample with time > t[k] + half_width has been pushed, or when a
 * pushed sample starts a new segment (a step > max_gap: every pending
 * output of the old segment is then due), and at flush. So one push may
 * emit several outputs (or none). The outputs are bit-for-bit those of
 * rot_smooth_timed on the whole sequence (same method, half-width and
 * options), in sample order.
 * Memory: a ring of `capacity` samples, allocated in _create; push and
 * flush never allocate. The ring must hold every sample from the oldest
 * sample still needed (t >= t[k] - H of the oldest pending k) to the
 * newest: capacity >= the most samples in any time span of 2 H, plus one.
 * A push that would need more is refused with ROT_ERANGE. */
typedef struct rot_timed_smoother rot_timed_smoother;

/* Create a timed smoother. method, half_width and opt (may be NULL) as
 * rot_smooth_timed; capacity >= 1 samples (see above).
 * Errors: ROT_EINVAL (NULL out, bad method, half_width or opt as
 * rot_smooth_timed, capacity 0 or a ring whose byte count overflows
 * size_t), ROT_ENOTINIT (opt->version 0), ROT_ENOMEM. *out is set only on
 * success. */
ROT_API rot_status rot_timed_smoother_create(rot_smooth_method method, double half_width,
                                             size_t capacity, const rot_timed_options *opt,
                                             rot_timed_smoother **out);

/* Free a timed smoother (NULL is fine). */
ROT_API void rot_timed_smoother_free(rot_timed_smoother *s);

/* Push the next sample (t, q). The outputs that became due are written to
 * out[0 .. *n_out - 1] (room for `capacity` rotations needed) and their
 * times to t_out[0 .. *n_out - 1] (t_out may be NULL); the j-th output
 * written since create/flush/reset is sample j.
 * info (may be NULL): index = the last output sample written or failed,
 * max_iterations = the most KARCHER iterations of a window so far (info is
 * untouched when no output was due).
 * Errors: ROT_EINVAL (NULL s, q, out or n_out); ROT_EDOM (a non-finite t,
 * a t before the previous sample's, a zero or non-finite q); ROT_ERANGE
 * (the ring is full: capacity too small for this density of samples). On
 * these the sample is NOT taken, nothing changes, and out, t_out, *n_out
 * and info are untouched. Window errors as rot_smooth_timed
 * (ROT_EDEGENERATE, ROT_ENOCONV): the sample IS taken; the outputs before
 * the failing one are written and counted in *n_out, info->index names the
 * failing sample, whose output is skipped; due outputs after it stay
 * pending and come out at the next push or flush. */
ROT_API rot_status rot_timed_smoother_push(rot_timed_smoother *s, double t, const rot_quat *q,
                                           double *t_out, rot_quat *out, size_t *n_out,
                                           rot_smooth_info *info);

/* End the sequence: write every pending output (at most `capacity`) to
 * out and t_out (may be NULL) and reset the smoother for a new sequence.
 * On a window error the outputs before the failing one are written,
 * *n_out counts them, info->index names the failing sample, and the
 * smoother is reset all the same (on success info->index = the number of
 * samples of the sequence).
 * Errors: ROT_EINVAL (NULL s, n_out, or out when outputs are pending);
 * window errors as rot_timed_smoother_push. */
ROT_API rot_status rot_timed_smoother_flush(rot_timed_smoother *s, double *t_out, rot_quat *out,
                                            size_t *n_out, rot_smooth_info *info);

/* Forget all pushed samples. NULL is fine. */
ROT_API void rot_timed_smoother_reset(rot_timed_smoother *s);

/* Implementation notes (may change between versions).
 * One engine (src/smooth_timed.c) runs every timed smoother, rotations
 * and poses, and one function evaluates their windows: the kernel weights
 * of the window's time offsets go into a scratch array (as large as the
 * largest window: the ring's capacity when streaming), then the method's
 * window kernel of rot_smooth_ex runs on the window's normalised samples.
 * rot_smooth_timed for QUAT has a faster loop of its own with the same
 * results bit for bit (tested against the streaming smoother).
 *   - rot_smooth_timed reads the times where they are (checked, and the
 *     largest window found, in one pass) and normalises the samples block
 *     by block (256 at a time) into a buffer that keeps, in front, the
 *     samples of the oldest window not yet evaluated, so that every window
 *     is one contiguous run. The buffer holds the largest window (counted
 *     as if there were no gaps) plus a block, 32 bytes per sample (48 for
 *     QUAT, which keeps chain signs too; 24 more for pose positions), in
 *     one allocation per call.
 *   - QUAT rotations, windows of at most 64 samples on either side of the
 *     centre: the samples are normalised two at a time and sign-chained;
 *     a window whose every link passes the chain test is summed without
 *     dot products, two windows at a time, as the window kernel sums it
 *     (the others go to the common window function). Weights: in an evenly
 *     sampled segment (all its times in one binade, every step the
 *     smallest or one ulp more: a clock grid away from 0) a window's
 *     offsets are fixed by its size, its centre and which of its steps are
 *     the longer ones, so its weights are computed once per such pattern
 *     (a table of 64 windows, 32 KB, for windows of at most 31 samples on
 *     a side), and its bounds follow from the steps without a search where
 *     they are certain; elsewhere each pair of samples within H is weighted
 *     once (K is even) into rows kept in a ring of R C doubles (R, C the
 *     powers of two at least h + 2 and 2 h + 1, h the most samples on one
 *     side of a centre: 2 KB for windows of 15 samples, 256 KB at most).
 *     All in the one allocation of the call.
 *   - The streaming smoothers keep a ring of `capacity` slots, each sample
 *     stored twice (slots i % capacity and i % capacity + capacity) so
 *     that every window is one contiguous run: 88 bytes per slot (112 for
 *     QUAT, 48 more for poses), and 4 KB for the memo below, allocated in
 *     _create. QUAT samples are stored with chained signs as by
 *     rot_smoother, and a window whose every link passes the chain test of
 *     its most links from the centre is summed without dot products (the
 *     same bits as the centre alignment).
 *   - GAUSSIAN: the exponential is the library's own (Tang's table-driven
 *     method, two arguments at a time in SIMD lanes), within 1 ulp of the
 *     exact exponential of its argument (measured: 0.54 ulp; below the
 *     normal range 0.76 of the subnormal spacing; it may differ from the C
 *     library's exp in the last bit): each weight is exp(-u^2/2), u =
 *     d/sigma in double precision, to within an ulp, the same bits in
 *     every build (and no call to the C library's exp, whose last bit
 *     varies between C libraries). The
 *     streaming smoothers and the other methods keep the weights of recent
 *     offsets by the bits of |d| (256 entries); rot_smooth_timed's QUAT
 *     rows keep the last two offsets of each row entry (a clock grid
 *     repeats them), skipped while they miss (uneven times).
 *   - Poses: the position sums of rot_pose_smooth (one function for every
 *     pose smoother) with the window's weights. */

/* ---- Exponential smoothing -----------------------------------------------
 *
 * The first-order low-pass filter of video-stabilisation tools, on SO(3),
 * with a time constant tau (> 0, in the unit of t) and the actual time
 * step of every sample:
 *   f[0] = in[0],  f[k] = slerp(f[k-1], in[k], a_k),
 *   a_k = 1 - exp(-(t[k] - t[k-1]) / tau)   (computed as -expm1(...)),
 * slerp the shortest-path rot_slerp. A step > max_gap restarts the filter:
 * f[k] = in[k] (the same segments as the timed smoothers). A repeated time
 * (step 0) gives a_k = 0: that sample does not move the filter.
 *   CAUSAL      out = f (the streaming filter, for live use; it lags the
 *               input by about tau on a steady turn).
 *   ZERO_PHASE  (default) f is filtered again backward in time within
 *               each segment, b[last] = f[last],
 *               b[k] = slerp(b[k+1], f[k], a_(k+1)), out = b: no lag on a
 *               steady turn away from the segment ends, the squared
 *               response of the causal filter. Batch only.
 * Samples may have any non-zero norm and either sign: each is normalised
 * first, and flipping the sign of any samples changes no bit of the
 * result. The results are unit quaternions with the canonical sign
 * (w >= 0).
 * Cost: one slerp per sample and pass, no allocation. */
typedef enum rot_exp_mode {
    ROT_EXP_ZERO_PHASE = 0, /* forward then backward (default, batch) */
    ROT_EXP_CAUSAL = 1      /* forward only (what the streaming filter gives) */
} rot_exp_mode;

/* The number of modes: valid values are 0 .. COUNT - 1. */
#define ROT_EXP_MODE_COUNT 2

/* Options of the exponential smoothers. Initialise with
 * ROT_EXP_OPTIONS_INIT or rot_exp_options_init(&opt,
 * ROT_EXP_OPTIONS_VERSION). A zero-initialised struct is refused with
 * ROT_ENOTINIT. */
#define ROT_EXP_OPTIONS_VERSION 1

typedef struct rot_exp_options {
    unsigned int version; /* ROT_EXP_OPTIONS_VERSION (set by _init) */
    rot_exp_mode mode;    /* default ROT_EXP_ZERO_PHASE (the streaming
                             filter is always causal and ignores it) */
    double max_gap;       /* as rot_timed_options.max_gap (0: no limit) */
} rot_exp_options;

/* The defaults, in field order. */
#define ROT_EXP_OPTIONS_INIT { ROT_EXP_OPTIONS_VERSION, ROT_EXP_ZERO_PHASE, 0.0 }

/* Write the defaults of options version `version` into *opt.
 * Errors: ROT_EINVAL (NULL opt, version 0 or newer than the library's). */
ROT_API rot_status rot_exp_options_init(rot_exp_options *opt, unsigned int version);

/* Exponential smoothing of n timed rotations (see above). opt may be NULL.
 * out may be in (in place) but must not overlap t or partly overlap in.
 * Errors, with nothing written: ROT_EINVAL (NULL t, in or out, n = 0 or
 * too large, bad opt: version newer, bad mode, max_gap negative or NaN;
 * partial overlap); ROT_ENOTINIT (opt->version 0); ROT_EDOM (tau not > 0
 * or not finite, a non-finite time, a time before its predecessor, a zero
 * or non-finite sample). */
ROT_API rot_status rot_smooth_exp(const double *t, const rot_quat *in, size_t n, double tau,
                                  const rot_exp_options *opt, rot_quat *out);

/* The causal filter one sample at a time: each push returns f[k] at once,
 * bit-for-bit rot_smooth_exp with ROT_EXP_CAUSAL on the same sequence. */
typedef struct rot_exp_smoother rot_exp_smoother;

/* Errors: ROT_EINVAL (NULL out, bad opt), ROT_ENOTINIT, ROT_EDOM (bad tau),
 * ROT_ENOMEM. */
ROT_API rot_status rot_exp_smoother_create(double tau, const rot_exp_options *opt,
                                           rot_exp_smoother **out);
ROT_API void rot_exp_smoother_free(rot_exp_smoother *s);
/* Errors: ROT_EINVAL (NULL s, q or out); ROT_EDOM (non-finite t, t before
 * the previous sample's, zero or non-finite q): nothing changes, out
 * untouched. */
ROT_API rot_status rot_exp_smoother_push(rot_exp_smoother *s, double t, const rot_quat *q,
                                         rot_quat *out);
/* Start a new sequence (the next push restarts the filter). NULL is fine. */
ROT_API void rot_exp_smoother_reset(rot_exp_smoother *s);

/* Implementation notes (may change between versions).
 * One step function serves the batch forward and backward passes, the
 * streaming filter and rot_pose_smooth_exp (so the streaming outputs are
 * rot_smooth_exp CAUSAL's bit for bit, and the pose rotations
 * rot_smooth_exp's): the sample normalised (near unit norm by the series
 * of 1/sqrt(1 + e)) and given the canonical sign, a = -expm1(-dt/tau),
 * the slerp, the canonical sign; a = 0 returns the state and a = 1 the
 * sample bit for bit. The filter is a recurrence, each step waiting for
 * the previous one, so a step costs its latency. When the state f and the
 * sample u are close, m = |u - f|^2 <= 1/32 (a rotation of up to 20.3
 * degrees between them: the filter's usual case; on TUM fr1/xyz with tau
 * from 0.1 to 2 s every step of both passes), the step is
 *   o = w_a f + w_b u,  w_b = sin(a W)/sin W = a F(1 + a, 1 - a; 3/2; m/4)
 * (W the angle of f and u as 4-vectors, F Gauss' hypergeometric function,
 * Abramowitz & Stegun 15.1.16), w_a the same with 1 - a, each summed to
 * m^7 (truncation below 4.2e-18 relative; the coefficients are exact
 * products in a, computed beside the recurrence), then one Newton step
 * for 1/|o| with the canonical sign folded in: no square root, division
 * or libm call waits for the previous step. Farther apart (or with u
 * nearer -f), rot_slerp. Measured: the weights within 1.5 eps of mpmath
 * (relative), a step within 0.9 eps per component of a long-double slerp
 * (rot_slerp: 0.93 eps), norms within 1 eps. The batch passes compute the
 * gains a block of 64 steps ahead of the recurrence (a stack array; the
 * backward pass recomputes them rather than storing them: no allocation).
 * Against independent rot_slerp calls (bench/bench_smooth_exp.c, paired
 * timings) CAUSAL costs about 0.9 of them per sample, ZERO_PHASE about 1.6
 * and the streaming push about 1.1; a fast turn whose lag exceeds 20
 * degrees takes rot_slerp's path in every step (ZERO_PHASE about 3.4). */

/* ---- Stabilisation with a bounded correction -----------------------------
 *
 * A stabilised video shows the frame rotated from the raw camera
 * orientation raw[k] to the smoothed one; the crop limits that rotation to
 * an angle theta_max. rot_stabilize_bound takes a smoothed path (from any
 * smoother above) and returns the path closest to it that stays within
 * theta_max of the raw path, blending toward the raw orientation smoothly
 * where the bound is active:
 *   v_k   = Log(raw[k]^-1 smooth[k])      (the wanted correction, body
 *                                          frame of the raw camera)
 *   c_k   = min(1, theta_max / |v_k|)     (the largest admissible fraction)
 *   m_k   = min { c_j : |t[j] - t[k]| <= T }   (erosion over +-T)
 *   l_k   = sum_j K(t[j] - t[k]) m_j / sum_j K(t[j] - t[k]), |t[j] - t[k]| <= T,
 *           K the triweight kernel of half-width T   (smoothing of m)
 *   out[k] = raw[k] Exp(l_k v_k),  correction[k] = Exp(l_k v_k).
 * Every m_j in k's window is <= c_k (the erosion window of j contains k),
 * so l_k <= c_k and the correction never exceeds theta_max: the computed
 * rot_quat_distance(raw[k], out[k]) <= theta_max holds exactly (the
 * fraction is shrunk by a few ulps where it would put the output within
 * rounding of the bound; should even l_k = 0, the normalised raw[k], be farther than
 * theta_max by the rounding of a normalisation, about 1e-16 rad, out[k] is
 * raw[k] as given, at distance exactly 0, with the sign below). Where no sample within 2T needs
 * limiting, l_k = 1 and out[k] = smooth[k] (bit for bit: the input
 * rotation, normalised as by rot_quat_normalize). out[k] has the sign of
 * smooth[k] (q and -q being the same rotation). The fraction
 * changes over at least T on each side, so the blend adds no jitter of
 * its own; T = transition (time units, >= 0; 0 gives the plain clamp
 * l_k = c_k, to those ulps). The correction is the rotation from the raw to the output
 * orientation in the raw camera's frame: out[k] = raw[k] correction[k];
 * an image-warping tool applies its inverse to the raw frame's pixels.
 */
typedef struct rot_stabilize_info {
    double max_correction; /* radians: the largest rot_quat_distance(raw[k],
                              out[k]) (= |Log(correction[k])| to rounding),
                              <= theta_max */
    size_t index;          /* the first sample where it occurs */
    size_t n_limited;      /* samples with l_k < 1 */
} rot_stabilize_info;

/* Bound the correction of a smoothed path (see above). t: n non-decreasing
 * finite times; raw, smooth: n rotations each (any norm, any sign);
 * theta_max in radians, > 0 (values >= pi never bind); transition T >= 0.
 * out (may be smooth, in place) and correction (n rotations, canonical
 * sign) may each be NULL, not both; info may be NULL. Time O(n), plus
 * the size of its window (the samples within T) for each sample whose
 * window holds a limited one; allocates O(n) once.
 * Errors, nothing written: ROT_EINVAL (NULL t, raw or smooth, both
 * outputs NULL, n = 0 or too large, an output overlapping an input other
 * than out == smooth, or out overlapping correction); ROT_EDOM (theta_max
 * not > 0 or NaN, T negative or not finite, a non-finite time, a time
 * before its predecessor, a zero or non-finite rotation); ROT_ENOMEM. */
ROT_API rot_status rot_stabilize_bound(const double *t, const rot_quat *raw,
                                       const rot_quat *smooth, size_t n, double theta_max,
                                       double transition, rot_quat *out, rot_quat *correction,
                                       rot_stabilize_info *info);

/* Implementation notes (may change between versions).
 * Four passes: v_k and c_k; the erosion by a monotonic deque of indices
 * (O(1) amortised per sample for the windows of uneven times); l_k, set to
 * 1 without a sum where a prefix count of the samples with m_j < 1 says
 * the window has none, else the triweight sum over the window; the
 * outputs. A fraction that would put the output within 8 DBL_EPSILON
 * (absolute and relative) of the bound is lowered to that distance inside
 * it, so that the rounding of the check rarely crosses it; each output is
 * then checked with rot_quat_distance, and the fraction shrunk by a
 * relative 4 eps, doubled at each retry, until the check passes (a retry
 * is rare but for bounds near the rounding of a unit quaternion). Working
 * memory: 48 bytes per sample plus 8, in one allocation. */


/* ==== SECTION: SE(3) (src/se3.c, src/pose_curve.c, src/pose_smooth.c, src/cubic.c) ==== */

/* Rigid motions (SE(3)). A pose T = (q, t) maps body coordinates to world
 * coordinates: x' = R(q) x + t. As a 4x4 homogeneous matrix (row-major,
 * acting on column vectors (x, 1)) it is [R t; 0 0 0 1]. q must be a unit
 * quaternion (functions that rotate vectors normalise it, as
 * rot_quat_rotate does); q and -q are the same pose. */
typedef struct rot_pose { rot_quat q; rot_vec3 t; } rot_pose;

/* A 4x4 matrix, row-major: m[row][col], acting on column vectors. */
typedef struct rot_mat4 { double m[4][4]; } rot_mat4;

/* A twist xi = (rho, phi) in se(3), translational part first as in Barfoot
 * (2017, ch. 7) and Sophus: its hat is [[phi]x rho; 0 0 0 0]. phi is a
 * rotation vector (radians), rho has the unit of the translations. */
typedef struct rot_twist { rot_vec3 rho; rot_vec3 phi; } rot_twist;

/* out = (identity quaternion, 0). (The void functions of this section do
 * nothing when a pointer is NULL, as everywhere.) */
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

/* SE(3) exponential (Barfoot 2017, ch. 7; Sola, Deray, Atchuthan 2018,
 * arXiv:1812.01537, the SE(3) appendix): exp(xi) = (Exp(phi), V(phi) rho) with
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
 * (the closed-form inverse of J_l, Barfoot 2017, ch. 7). J_l is well
 * conditioned on the whole range (singular values 1 along phi and
 * |sin(t/2)/(t/2)| in [2/pi, 1] across it), so the result is accurate at 0,
 * tiny angles, near pi and at pi. At exactly pi both phi and -phi are
 * logarithms; the one of rot_quat_to_rotvec is chosen and rho matches it, so
 * exp(log T) = T either way. A pure translation (q = +-identity) gives
 * phi = 0 and rho = t exactly. q need not be unit (it is normalised).
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a zero or non-finite q or a
 * non-finite t. */
ROT_API rot_status rot_se3_log(const rot_pose *p, rot_twist *out);

/* Screw (geodesic) interpolation on SE(3): out = a exp(s log(a^-1 b)), the
 * constant-twist motion from a (s = 0) to b (s = 1), invariant under a change
 * of the world and of the body frame: out(G a K, G b K) = G out(a, b) K (the
 * geodesic of SE(3); cf. Park and Ravani 1997 for the SO(3) analogue). The
 * relative rotation takes the shorter way (|phi| <= pi; at exactly pi the
 * tie-break of rot_se3_log). s outside [0, 1] continues
 * the same screw. s = 0 gives a exactly and s = 1 gives b exactly (its
 * quaternion possibly negated to the hemisphere of the path). Note that a
 * free rigid body does NOT move like this unless its centre of mass lies
 * on the screw axis: for physical motion use the decoupled pose curve.
 * Errors: ROT_EINVAL for NULL; ROT_EDOM for a non-finite s or a zero or
 * non-finite a or b. */
ROT_API rot_status rot_pose_interpolate_screw(const rot_pose *a, const rot_pose *b,
                                              double s, rot_pose *out);

/* ---- SE(3) adjoint and Jacobians (src/se3_jacobian.c) ---------------------
 *
 * 6x6 matrices are double out[6][6], row-major (out[row][col]), acting on
 * twists as column 6-vectors in the order of rot_twist: (rho_x, rho_y,
 * rho_z, phi_x, phi_y, phi_z). The hat of a twist is [[phi]x rho; 0 0], as
 * rot_se3_exp. All five functions are void: a NULL pointer writes nothing;
 * a NaN or Inf input (or a zero quaternion for the adjoint) gives an
 * all-NaN matrix.
 *
 * Conventions (the same as Sophus' SE3 and manif's SE3, which both order
 * the tangent (translation, rotation) = (upsilon, omega) in Sophus,
 * (rho, theta) in manif, exactly as here; Barfoot 2017, sec. 7.1.5):
 *   Adj(T) = [[R, [t]x R], [0, R]], so that (Adj(T) xi)^ = T xi^ T^-1 and
 *     T exp(xi) = exp(Adj(T) xi) T. It equals Sophus' SE3::Adj() and
 *     manif's SE3::adj().
 *   J_l(xi) = [[J_l(phi), Q(rho, phi)], [0, J_l(phi)]] (Barfoot eq. 7.85,
 *     J_l(phi) the SO(3) left Jacobian, rot_so3_jacobian_left), with
 *     exp(xi + d) = exp(J_l(xi) d) exp(xi) to first order in d. It is
 *     Sophus' SE3::leftJacobian() and manif's SE3Tangent::ljac().
 *   J_r(xi) = J_l(-xi) = [[J_r(phi), Q(-rho, -phi)], [0, J_r(phi)]], with
 *     exp(xi + d) = exp(xi) exp(J_r(xi) d); J_l(xi) = Adj(exp(xi)) J_r(xi).
 *     It is manif's SE3Tangent::rjac() (Sophus has no right Jacobian of
 *     SE(3) by that name; its leftJacobian(-xi) is this).
 *   Q(rho, phi) = 1/2 P + gamma (F P + P F + F P F)
 *       + c2 (F F P + P F F - 3 F P F) + c3 (F P F F + F F P F),
 *     P = [rho]x, F = [phi]x, t = |phi|, gamma = (t - sin t)/t^3,
 *     c2 = (t^2 + 2 cos t - 2)/(2 t^4), c3 = (2 t - 3 sin t + t cos t)/(2 t^5)
 *     (Barfoot eq. 7.86; limits 1/6, 1/24, 1/120 at t = 0).
 *   The inverses: J^-1 = [[J(phi)^-1, -J(phi)^-1 Q J(phi)^-1], [0,
 *     J(phi)^-1]] (Barfoot eq. 7.95), for |phi| < 2 pi (singular at 2 pi).
 * Edges: at phi = 0 the Jacobians are exactly [[I, +-P/2], [0, I]] and
 * their inverses [[I, -+P/2], [0, I]] (series, no division); tiny and
 * near-pi angles are accurate (the SO(3) coefficient series below their
 * thresholds). Accuracy: every entry within 1e-14 of the largest entry of
 * its block times (1 + |rho|) for |phi| <= pi (tests/test_se3_jacobian.c
 * checks an independent transcription, finite differences of rot_se3_exp
 * and J J^-1 = I). */

/* out = Adj(T) of p (q normalised first). */
ROT_API void rot_se3_adjoint(const rot_pose *p, double out[6][6]);

/* The left and right Jacobians of SE(3) at xi (any finite xi). */
ROT_API void rot_se3_jacobian_left(const rot_twist *xi, double out[6][6]);
ROT_API void rot_se3_jacobian_right(const rot_twist *xi, double out[6][6]);

/* Their inverses (|phi| < 2 pi; at 2 pi the output is not finite). */
ROT_API void rot_se3_jacobian_left_inverse(const rot_twist *xi, double out[6][6]);
ROT_API void rot_se3_jacobian_right_inverse(const rot_twist *xi, double out[6][6]);

/* The same over arrays, element i from element i, bit for bit the
 * per-element functions above (NaN/Inf input gives that element's all-NaN
 * matrix, as they do). out[i] is a 6x6 matrix (288 bytes, row-major);
 * out must not overlap the input. n = 0 is a no-op (NULL arrays allowed).
 * Errors (nothing written): ROT_EINVAL for a NULL array with n > 0, a
 * bad kind, or an n whose byte count overflows size_t. */
typedef enum rot_se3_jacobian_kind {
    ROT_SE3_JACOBIAN_LEFT = 0,          /* rot_se3_jacobian_left */
    ROT_SE3_JACOBIAN_RIGHT = 1,         /* rot_se3_jacobian_right */
    ROT_SE3_JACOBIAN_LEFT_INVERSE = 2,  /* rot_se3_jacobian_left_inverse */
    ROT_SE3_JACOBIAN_RIGHT_INVERSE = 3  /* rot_se3_jacobian_right_inverse */
} rot_se3_jacobian_kind;
ROT_API rot_status rot_se3_adjoint_n(const rot_pose *p, size_t n, double (*out)[6][6]);
ROT_API rot_status rot_se3_jacobian_n(rot_se3_jacobian_kind kind, const rot_twist *xi, size_t n,
                                      double (*out)[6][6]);

/* Implementation notes (may change between versions).
 * The coefficients are those of src/so3_coefs.h: gamma, and c2 =
 * (gamma + dbeta)/2, c3 = -dgamma/2 (dbeta, dgamma as defined there), so
 * the series and their thresholds are the SO(3) ones; no libm call beyond
 * one sin/cos pair. */

/* ---- Pose curves ----------------------------------------------------------
 *
 * A pose curve passes through key poses T_0 .. T_{n-1} at strictly
 * increasing times t_0 < ... < t_{n-1}, with the segment-index, knot and
 * extrapolation conventions of rot_curve, stated once in the curves section
 * above (they are not repeated here). Outside the domain the rotation
 * options' extrapolate policy holds for the whole pose: CLAMP holds the end
 * pose with zero velocities, EXTEND continues the end segment, ERROR
 * refuses. Two modes, chosen by name, because they are different motions:
 *
 *   ROT_POSE_DECOUPLED (the default): the rotation follows a rot_curve of
 *     the chosen kind through the key rotations, and the world position
 *     p = t + R(q) c of a body point c (given in body coordinates; the
 *     origin by default; set it to the centre of mass) follows its own
 *     curve through the key positions, by default (the translation rule
 *     ROT_POSE_TRANSLATION_AUTO; other rules: rot_pose_translation below):
 *       SLERP             linear: p constant-velocity on each segment
 *                         (end conditions do not apply);
 *       BEZIER, SQUAD     the C1 cubic Hermite spline with the rotation's
 *                         tangent rule: non-uniform Catmull-Rom slopes
 *                         m_k = (h_{k+1} s_k + h_k s_{k+1}) / (h_k + h_{k+1})
 *                         at interior knots, with the curves section's
 *                         h_k = t_k - t_{k-1} and the step slopes
 *                         s_k = (p_k - p_{k-1})/h_k (the slope of segment
 *                         k - 1, indexed by the knot where it ends, as
 *                         phi_k), or for ROT_CURVE_TANGENT_SHOEMAKE the
 *                         uniform rule (p_{k+1} - p_{k-1})/2 per unit of the
 *                         segment parameter; ends as the rotation's end
 *                         condition (natural: m_0 = (3 s_1 - m_1)/2 and
 *                         m_{n-1} = (3 s_{n-1} - m_{n-2})/2, clamped,
 *                         periodic). (Shoemake's Bezier and squad in
 *                         Euclidean space are exactly this cubic.)
 *       SPLINE            the C2 cubic spline (de Boor 2001, ch. IV),
 *                         natural (p'' = 0 at the ends), clamped or periodic
 *                         as the rotation's end condition;
 *       SPLINE_RECURSIVE  the natural C2 cubic spline (the translation
 *                         analogue of Park-Ravani's recursion is unstable
 *                         and is not used).
 *     The pose is then (q, p - R(q) c). This is the motion of a free rigid
 *     body: with no external force its centre of mass moves on a straight
 *     line at constant speed while it rotates about it, and decoupled SLERP
 *     interpolation with c = the centre of mass reproduces such a motion
 *     exactly when the body rotates about a fixed axis at a constant rate.
 *
 *   ROT_POSE_SCREW: piecewise geodesic (screw) motion on SE(3): on segment
 *     i, T(t) = T_i exp(tau log(T_i^-1 T_{i+1})) with the curves section's
 *     tau = (t - t_i)/h_{i+1}, h_{i+1} = t_{i+1} - t_i (see
 *     rot_pose_interpolate_screw): frame-invariant, C0 at the knots, only
 *     with kind ROT_CURVE_SLERP. It moves every body point on a helix about
 *     the segment's screw axis, so a free body's centre of mass does NOT
 *     follow its straight line (unless it lies on the axis). The body point
 *     and the end conditions are ignored (the motion does not depend on
 *     them).
 *
 * Rates returned by the evaluators: omega is the body angular velocity of
 * the rotation (dR/dt = R [omega]x, as rot_curve), velocity is dt/dt, the
 * world-frame velocity of the pose's translation (the body origin). The
 * velocity of the body point c is velocity + R(q) (omega x c).
 * Identical key poses give exactly constant poses with zero velocities.
 * A pose curve does not change after creation: any number of threads may
 * evaluate it at once. */

typedef struct rot_pose_curve rot_pose_curve;

typedef enum rot_pose_mode {
    ROT_POSE_DECOUPLED = 0, /* rotation curve + body-point position curve */
    ROT_POSE_SCREW = 1      /* piecewise SE(3) geodesic (SLERP kind only) */
} rot_pose_mode;

/* The curve of the body point's position in DECOUPLED mode (see above).
 *   AUTO     the rule of the rotation kind (the table above): LINEAR for
 *            SLERP, HERMITE for BEZIER and SQUAD, SPLINE for SPLINE and
 *            SPLINE_RECURSIVE.
 *   LINEAR   constant velocity on each segment (C0).
 *   HERMITE  the C1 cubic Hermite spline with the rotation options' tangent
 *            rule (non-uniform Catmull-Rom, or Shoemake's uniform rule).
 *   SPLINE   the C2 cubic spline (de Boor 2001, ch. IV).
 * The rotation options' end condition shapes HERMITE and SPLINE for the
 * kinds that take end conditions (BEZIER, SQUAD, SPLINE); with SLERP and
 * SPLINE_RECURSIVE, whose rotations ignore them, the translation has
 * natural ends. LINEAR takes no end condition (clamped velocities are
 * ignored; PERIODIC keys must still close). SCREW ignores the rule. */
typedef enum rot_pose_translation {
    ROT_POSE_TRANSLATION_AUTO = 0,
    ROT_POSE_TRANSLATION_LINEAR = 1,
    ROT_POSE_TRANSLATION_HERMITE = 2,
    ROT_POSE_TRANSLATION_SPLINE = 3
} rot_pose_translation;

/* The number of translation rules (valid values are 0 .. COUNT - 1). */
#define ROT_POSE_TRANSLATION_COUNT 4

#define ROT_POSE_CURVE_OPTIONS_VERSION 2

/* Options of rot_pose_curve_create_ex. Initialise with
 * ROT_POSE_CURVE_OPTIONS_INIT or rot_pose_curve_options_init(&opt,
 * ROT_POSE_CURVE_OPTIONS_VERSION) before setting fields (the embedded
 * rotation options are initialised with them); a zero-initialised struct is
 * refused with ROT_ENOTINIT. The defaults are given next to each field.
 * Versioning rule: the struct embeds a whole rot_curve_options, so when
 * rot_curve_options gains a version, ROT_POSE_CURVE_OPTIONS_VERSION is
 * bumped too and older pose options are converted field by field (the
 * fields after `rotation` move, so a prefix copy no longer matches). */
typedef struct rot_pose_curve_options {
    unsigned int version;             /* ROT_POSE_CURVE_OPTIONS_VERSION */
    rot_pose_mode mode;               /* ROT_POSE_DECOUPLED */
    rot_pose_translation translation; /* ROT_POSE_TRANSLATION_AUTO */
    rot_vec3 body_point;              /* c in body coordinates (DECOUPLED):
                                         the origin */
    rot_curve_options rotation;       /* the rotation curve's options (end
                                         condition, tangent rule,
                                         extrapolation), also used by the
                                         translation: ROT_CURVE_OPTIONS_INIT */
    rot_vec3 velocity_start,          /* for ROT_CURVE_END_CLAMPED: dt/dt of */
             velocity_end;            /* the pose at t_0 and t_{n-1} (world
                                         frame; rotation.omega_start/_end
                                         give omega); zero */
} rot_pose_curve_options;

#define ROT_POSE_CURVE_OPTIONS_INIT                                                 \
    { ROT_POSE_CURVE_OPTIONS_VERSION, ROT_POSE_DECOUPLED, ROT_POSE_TRANSLATION_AUTO, \
      {0.0, 0.0, 0.0}, ROT_CURVE_OPTIONS_INIT, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0} }

/* Write the defaults of the given version into *opt (version set; the
 * embedded rotation options as ROT_CURVE_OPTIONS_INIT), no more than that
 * version's bytes of the struct.
 * Errors: ROT_EINVAL for a NULL opt or an unknown version (0 or newer than
 * the library's); *opt is untouched then. */
ROT_API rot_status rot_pose_curve_options_init(rot_pose_curve_options *opt,
                                               unsigned int version);

/* Build a DECOUPLED pose curve of the given kind with default options
 * (rot_pose_curve_create_ex with opt = NULL). */
ROT_API rot_status rot_pose_curve_create(rot_curve_kind kind, const double *times,
                                         const rot_pose *keys, size_t n,
                                         rot_pose_curve **out);

/* Build a pose curve through n key poses (copied; quaternions normalised,
 * any sign) at the given times. n = 1 gives a constant curve. opt NULL =
 * defaults.
 * Errors: ROT_EINVAL for NULL pointers, n = 0, a bad kind, bad options (a
 * version newer than the library's, here or in the embedded rotation
 * options; a bad enum value, translation rule included; SCREW with a kind
 * other than SLERP; PERIODIC with n < 3); ROT_ENOTINIT for options not
 * initialised (version 0, here or in the embedded rotation options); ROT_EDOM for non-finite or not strictly increasing times, a zero
 * or non-finite key quaternion, a non-finite translation, body point or
 * clamped velocity, or PERIODIC keys whose rotations (see rot_curve) or
 * body-point positions (|p_{n-1} - p_0| > rotation.periodic_tolerance *
 * max(1, max |p_k|)) do not close; ROT_ERANGE (both modes) for a spacing
 * below ROT_CURVE_MIN_SPACING, or rates or translation coefficients that
 * overflow (a large step over a tiny spacing); every other error of
 * rot_curve_create_ex (ROT_ERANGE for SPLINE_RECURSIVE growth,
 * ROT_ENOCONV); ROT_ENOMEM. The n check (ROT_EINVAL when the storage would
 * overflow size_t) comes before any array is read. *out is written only on
 * success. */
ROT_API rot_status rot_pose_curve_create_ex(rot_curve_kind kind, const double *times,
                                            const rot_pose *keys, size_t n,
                                            const rot_pose_curve_options *opt,
                                            rot_pose_curve **out);

/* Evaluate at time t: the pose (unit quaternion, continuous in t), and if
 * not NULL the translation velocity dt/dt and the body angular velocity
 * omega (per time unit; see above). Does not allocate.
 * Errors: ROT_EINVAL for a NULL curve or pose; ROT_EDOM for a non-finite t
 * or, under ROT_CURVE_EXTRAPOLATE_ERROR, t outside [t_0, t_{n-1}];
 * ROT_ERANGE (both modes) under EXTEND for t more than
 * ROT_CURVE_EXTEND_MAX end-segment lengths outside the domain (the rule of
 * rot_curve_eval). Outputs are written only on success. */
ROT_API rot_status rot_pose_curve_eval(const rot_pose_curve *curve, double t, rot_pose *pose,
                                       rot_vec3 *velocity, rot_vec3 *omega);

/* Evaluate at n times into pose[0..n-1] (and velocity[], omega[] when not
 * NULL). Increasing runs of times walk the segments; no allocation. n = 0
 * is a no-op.
 * Errors: ROT_EINVAL for NULL curve, t or pose with n > 0, or an n whose
 * byte count (of the poses) overflows size_t; ROT_EDOM / ROT_ERANGE as
 * rot_pose_curve_eval for any t[i]: all times are checked first and
 * nothing is written on error. */
ROT_API rot_status rot_pose_curve_eval_n(const rot_pose_curve *curve, const double *t,
                                         size_t n, rot_pose *pose, rot_vec3 *velocity,
                                         rot_vec3 *omega);

/* Release a pose curve. NULL is a no-op. */
ROT_API void rot_pose_curve_free(rot_pose_curve *curve);

/* The mode, the number of keys and the domain [t_0, t_{n-1}] (t0, t1 may be
 * NULL) of a curve; DECOUPLED / 0 / nothing for a NULL curve. */
ROT_API rot_pose_mode rot_pose_curve_get_mode(const rot_pose_curve *curve);
ROT_API size_t rot_pose_curve_key_count(const rot_pose_curve *curve);
ROT_API void rot_pose_curve_domain(const rot_pose_curve *curve, double *t0, double *t1);

/* Implementation notes (may change between versions).
 * Storage: a DECOUPLED curve holds its rot_curve (whose knots, the times
 * and their time index, it shares: one time check and one segment search
 * per evaluation) and 96 bytes per key: the body point's key position and
 * the power-form coefficients of the segment's cubic in one record; a
 * SCREW curve holds its own knots and 128 bytes per key in all. Creation
 * uses a temporary work area of at most 144 bytes per key.
 * Evaluation: the rotation is evaluated at the segment found, through the
 * kind's own code; eval_n runs the kind's batch path over the samples of a
 * segment in blocks of 64 (stack buffers of 3.5 KiB), with block
 * boundaries at the multiples of 64 samples of the call where
 * rot_curve_eval_n ends its runs too, so the rotations of a DECOUPLED
 * curve's eval_n are bit for bit those of rot_curve_eval_n of its rotation
 * curve at the same times (with omega asked for when the pose's omega, or
 * its velocity with a non-zero body point, is), and differ from
 * rot_pose_curve_eval's by the rounding documented for rot_curve_eval_n
 * (at most 4 DBL_EPSILON per component).
 * R(q) c is formed once per sample for the pose and its velocity; eval_n
 * forms it (and R(q) (omega x c)) for two samples at a time in SSE2 lanes,
 * four under AVX2 (the dispatch of the slerp kernels), with the operations
 * of the per-sample path: the same bits on every target. Under AVX2 a
 * SLERP curve with the body point at the origin runs the rotation's
 * segment kernel and the positions in one pass (the rotations kept in
 * lanes, no buffer): the same bits. STEP curves'
 * eval_n evaluates once per run of samples inside a segment and copies.
 * Translation splines: tridiagonal systems for the knot slopes (Thomas;
 * cyclic ones by Sherman-Morrison), then Hermite segments (src/cubic.c).
 * SCREW: exp(tau xi) with one sinc/cos pair of the library's polynomials,
 * from which V's two coefficients come too (the library's one SO(3)
 * coefficient family). */

/* ---- Pose smoothing and averaging (decoupled) ---------------------------- */

/* Smooth n poses with a sliding window: the rotations by rot_smooth_ex
 * (method, weights, width, opt: every rule of rot_smooth applies, including
 * the truncated and renormalised windows at the ends), and the world
 * positions p_k = t_k + R(q_k) c of the body point c (body coordinates;
 * NULL = the origin) by the same kernel with the same truncation:
 *   p'_k = sum_j w_j p_{k+j-h} / sum_j w_j (j over the samples that exist),
 * computed relative to the centre sample as
 *   p'_k = p_k + sum_j w_j (p_{k+j-h} - p_k) / sum_j w_j
 * (positions far from the origin keep their digits), with the kernel as
 * given or, when it is extreme, scaled exactly as the rotation smoother
 * scales it; then out[k] = (q'_k, p'_k - R(q'_k) c). out may alias in (the
 * whole input is read before anything is written). Allocates O(n) working
 * memory once (and a copy of an extreme kernel).
 * Errors (nothing written to out in every case): ROT_EINVAL (NULL in or
 * out, n = 0, width even or 0, bad method or opt, an n or width whose byte
 * count overflows size_t, checked before any array is read); ROT_ENOTINIT
 * (opt not initialised: version 0); ROT_EDOM (bad
 * weights, a zero or non-finite quaternion, a non-finite translation or
 * body point, a window whose truncated kernel has zero weight);
 * ROT_EDEGENERATE and ROT_ENOCONV from the rotation smoother (info->index
 * names the sample, as rot_smooth_ex); ROT_ENOMEM. info may be NULL. */
ROT_API rot_status rot_pose_smooth(rot_smooth_method method, const rot_pose *in, size_t n,
                                   const double *weights, size_t width,
                                   const rot_vec3 *body_point,
                                   const rot_smooth_options *opt, rot_pose *out,
                                   rot_smooth_info *info);

/* ---- Streaming pose smoother --------------------------------------------
 * rot_pose_smooth one sample at a time, as rot_smoother is rot_smooth_ex
 * one sample at a time: the output for sample j comes out when sample
 * j + h has been pushed (fixed lag h = width/2), rot_pose_smoother_flush
 * emits the last min(h, pushed) outputs, and the outputs are bit for bit
 * those of rot_pose_smooth on the whole sequence (same method, kernel,
 * options and body point). O(width) memory, allocated once in _create;
 * push and flush never allocate. Every rule of rot_smoother (output order,
 * info, window errors, flush and reset) holds for the pose smoother. */
typedef struct rot_pose_smoother rot_pose_smoother;

/* Create a pose smoother: method, weights (width kernel weights, copied;
 * NULL: a box), width (odd >= 1) and opt (may be NULL) as
 * rot_smoother_create; body_point c in body coordinates (copied; NULL =
 * the origin).
 * Errors: every error of rot_smoother_create (ROT_EINVAL for NULL out, bad
 * width, method or opt or a ring whose byte count overflows size_t;
 * ROT_ENOTINIT for opt not initialised (version 0); ROT_EDOM for bad
 * weights; ROT_ENOMEM), ROT_EDOM for a non-finite body point. *out is set
 * only on success. */
ROT_API rot_status rot_pose_smoother_create(rot_smooth_method method, const double *weights,
                                            size_t width, const rot_smooth_options *opt,
                                            const rot_vec3 *body_point,
                                            rot_pose_smoother **out);

/* Free a pose smoother (NULL is fine). */
ROT_API void rot_pose_smoother_free(rot_pose_smoother *s);

/* Push the next pose. If an output became ready (from the (h+1)-th push on)
 * it is written to *out and *n_out = 1, else *n_out = 0. info as
 * rot_smoother_push.
 * Errors: ROT_EINVAL (NULL s, pose, out or n_out); ROT_EDOM (a zero or
 * non-finite quaternion, a non-finite translation, or a body-point position
 * t + R(q) c that overflows: the sample is NOT taken, nothing changes); on
 * both, out, *n_out and info are untouched. Window errors as
 * rot_smoother_push (ROT_EDOM zero-weight window, ROT_EDEGENERATE,
 * ROT_ENOCONV): the sample IS taken, that output is skipped (*n_out = 0)
 * and the next push continues with the following output. */
ROT_API rot_status rot_pose_smoother_push(rot_pose_smoother *s, const rot_pose *pose,
                                          rot_pose *out, size_t *n_out, rot_smooth_info *info);

/* End the sequence: write the remaining min(h, pushed) outputs to
 * out[0 .. *n_out - 1] (room for width/2 poses needed) and reset the
 * smoother, as rot_smoother_flush (on a window error the outputs before the
 * failing one are written and counted, info->index names the failing
 * sample, and the smoother is reset all the same).
 * Errors: ROT_EINVAL (NULL s, n_out, or out when outputs are pending);
 * window errors as rot_pose_smoother_push. */
ROT_API rot_status rot_pose_smoother_flush(rot_pose_smoother *s, rot_pose *out, size_t *n_out,
                                           rot_smooth_info *info);

/* Forget all pushed poses (start a new sequence without flushing). NULL is
 * fine. */
ROT_API void rot_pose_smoother_reset(rot_pose_smoother *s);

/* ---- Pose smoothing in time ------------------------------------------------
 * rot_pose_smooth with time windows: the rotations by rot_smooth_timed
 * (method, t, half_width, opt: every rule applies, segments and kernel
 * included) and the body-point positions p_j = t_j + R(q_j) c by the local
 * linear fit with the same weights w_j = K(d_j), d_j = t[j] - t[k], over
 * the same window: the weighted least-squares line a + b d through
 * (d_j, p_j), evaluated at d = 0,
 *   p'_k = pbar - b dbar,  pbar = sum w_j p_j / W,  dbar = sum w_j d_j / W,
 *   b = sum w_j (d_j - dbar)(p_j - pbar) / sum w_j (d_j - dbar)^2
 * (Fan and Gijbels 1996, the local linear estimator; sums relative to the
 * centre sample, so positions far from the origin keep their digits), and
 * p'_k = pbar where all d_j are equal. Where the window is balanced in time
 * (dbar = 0: a full window on even times) this is the weighted mean pbar
 * of rot_pose_smooth; where it is not (a window cut by a gap or an end of
 * the sequence, uneven sampling) it has no lag: the weighted mean of a
 * one-sided window trails a path moving at speed v by about v |dbar|,
 * which next to a gap would move the poses more than anywhere else.
 * out[k] = (q'_k, p'_k - R(q'_k) c). out may be in (out == in; no other
 * overlap with in or t).
 * Errors: those of rot_smooth_timed, plus ROT_EDOM for a non-finite
 * translation or body point, or a body-point position t + R(q) c that
 * overflows; ROT_EINVAL for an n whose working copy overflows. */
ROT_API rot_status rot_pose_smooth_timed(rot_smooth_method method, const double *t,
                                         const rot_pose *in, size_t n, double half_width,
                                         const rot_vec3 *body_point,
                                         const rot_timed_options *opt, rot_pose *out,
                                         rot_smooth_info *info);

/* The streaming counterpart: rot_timed_smoother's rules (due outputs,
 * capacity, errors, flush, reset) with poses; bit-for-bit
 * rot_pose_smooth_timed. body_point is copied (NULL = the origin); create
 * also returns ROT_EDOM for a non-finite body point, push ROT_EDOM for a
 * non-finite translation or a body-point position that overflows. */
typedef struct rot_pose_timed_smoother rot_pose_timed_smoother;

ROT_API rot_status rot_pose_timed_smoother_create(rot_smooth_method method, double half_width,
                                                  size_t capacity,
                                                  const rot_timed_options *opt,
                                                  const rot_vec3 *body_point,
                                                  rot_pose_timed_smoother **out);
ROT_API void rot_pose_timed_smoother_free(rot_pose_timed_smoother *s);
ROT_API rot_status rot_pose_timed_smoother_push(rot_pose_timed_smoother *s, double t,
                                                const rot_pose *pose, double *t_out,
                                                rot_pose *out, size_t *n_out,
                                                rot_smooth_info *info);
ROT_API rot_status rot_pose_timed_smoother_flush(rot_pose_timed_smoother *s, double *t_out,
                                                 rot_pose *out, size_t *n_out,
                                                 rot_smooth_info *info);
ROT_API void rot_pose_timed_smoother_reset(rot_pose_timed_smoother *s);

/* Exponential smoothing of poses: the rotations by rot_smooth_exp and the
 * body-point positions by the same first-order filter with the same a_k
 * (p_f[k] = p_f[k-1] + a_k (p[k] - p_f[k-1]), backward likewise for
 * ZERO_PHASE), out[k] = (q'_k, p'_k - R(q'_k) c). out may alias in.
 * Errors: those of rot_smooth_exp, plus ROT_EDOM for a non-finite
 * translation or body point, or a body-point position t + R(q) c that
 * overflows. */
ROT_API rot_status rot_pose_smooth_exp(const double *t, const rot_pose *in, size_t n, double tau,
                                       const rot_vec3 *body_point, const rot_exp_options *opt,
                                       rot_pose *out);

/* Implementation notes (may change between versions).
 * A pose smoother holds a rot_smoother (see its memory) plus a ring of
 * width positions (24 bytes each), the kernel (8 bytes per weight, when
 * given) and width/2 rotations for flush (32 bytes each), in one
 * allocation. The position sums of rot_pose_smooth and of the streaming
 * smoother are one function accumulating in the same order, which makes
 * them bit-identical. */

/* The weighted mean of n poses, decoupled: q' = rot_mean_ex(method, q_k,
 * weights, opt) (every rule of rot_mean applies: weights NULL = equal,
 * degeneracy, q vs -q) and the weighted mean of the body-point positions
 * p' = sum w_k (t_k + R(q_k) c) / sum w_k; out = (q', p' - R(q') c). c is
 * in body coordinates (NULL = the origin). Allocates n quaternions.
 * Errors (out untouched): ROT_EINVAL (NULL poses or out, n = 0, bad method
 * or opt, an n whose byte count overflows size_t: checked before any array
 * is read); ROT_ENOTINIT (opt not initialised: version 0); ROT_EDOM (bad
 * weights, a zero or non-finite quaternion, a non-finite translation or
 * body point, or finite translations whose weighted sum overflows);
 * ROT_EDEGENERATE (the rotation mean is not
 * unique); ROT_ENOMEM. ROT_ENOCONV (KARCHER / MEDIAN did not
 * converge): out IS written with the last estimate, as rot_mean_ex. info
 * may be NULL (see rot_mean_ex). */
ROT_API rot_status rot_pose_mean(rot_mean_method method, const rot_pose *poses,
                                 const double *weights, size_t n,
                                 const rot_vec3 *body_point, const rot_mean_options *opt,
                                 rot_pose *out, rot_mean_info *info);

/* ==== SECTION: continuous-time B-splines (src/bspline*.c) ==== */

/* Cumulative cubic B-splines on SO(3) (Kim, Kim and Shin 1995; Sommer,
 * Usenko, Schubert, Demmel and Cremers, "Efficient Derivative Computation
 * for Cumulative B-Splines on Lie Groups", CVPR 2020).
 *
 * Knots. n_ctrl >= 4 control rotations c_0 .. c_{n_ctrl-1} and n_ctrl + 4
 * non-decreasing knots k_0 .. k_{n_ctrl+3} (a uniform spline of start t0 and
 * spacing dt has the implied knots k_k = t0 + (k - 3) dt). Domain
 * [k_3, k_{n_ctrl}]. A time t in the knot span [k_m, k_{m+1}) (non-empty,
 * 3 <= m <= n_ctrl - 1) uses the four controls first = m - 3 .. m:
 *   R(t) = c_first * prod_{j=1..3} Exp(Btilde_j(t) d_j),
 *   d_j = Log(c_{first+j-1}^-1 c_{first+j}),
 * Btilde_j = sum_{l >= j} N_{first+l} the cumulative cubic basis (N the
 * de Boor-Cox B-splines of the knots; for uniform knots with
 * u = (t - k_m)/dt: Btilde_1 = (5 + 3u - 3u^2 + u^3)/6,
 * Btilde_2 = (1 + 3u + 3u^2 - 2u^3)/6, Btilde_3 = u^3/6).
 * Segments are the non-empty spans; at a knot the span to the right is
 * used, the domain end belongs to the last span (u = 1).
 *
 * Continuity. C2 in t (rotation, omega and alpha continuous) at simple
 * knots; an interior knot repeated r times (r <= 3) leaves C^(3-r): r = 2
 * C1 (alpha jumps), r = 3 C0 (omega jumps).
 *
 * Controls. Any non-zero finite quaternions: unit ones (|q|^2 within 8 eps
 * of 1) are used as given, others normalised; q and -q are the same
 * control. Each d_j is the SHORTER relative rotation (|d_j| <= pi; at
 * exactly pi the axis is the one of the stored vector part). The stored
 * controls are sign-aligned (c_k . c_{k+1} >= 0, c_0's sign as given), so
 * the q output is continuous in t as a quaternion (no sign jumps), with
 * the sign that follows from c_0's.
 *
 * Rates. omega and alpha are BODY-frame: dR/dt = R [omega]x,
 * alpha = d omega / dt (rad per time unit, per time unit squared).
 *
 * Extrapolation (rot_bspline_set_extrapolate): as rot_curve_extrapolate.
 * CLAMP (default) holds the end rotation R(k_3) or R(k_{n_ctrl}) with
 * omega = alpha = 0; EXTEND continues the end span's cubic basis (u < 0 or
 * > 1) up to ROT_CURVE_EXTEND_MAX end-span lengths, less where the rates
 * could overflow (for spans below about 1e-148 time units), ROT_ERANGE
 * beyond; ERROR refuses t outside the domain with ROT_EDOM; LOOP wraps t by
 * the period k_{n_ctrl} - k_3 (rot_curve's rule and accuracy).
 *
 * Accuracy (tests/test_bspline.c): R within 2e-14 per component of a
 * long-double evaluation of the formula above for steps up to pi; |q| = 1
 * within 4 DBL_EPSILON in |q|^2; non-uniform knots equal to uniform ones
 * give the uniform spline to 8 DBL_EPSILON.
 *
 * Implementation notes (may change between versions): the steps d_j and
 * J_r^-1(d_j) are computed once at creation; non-uniform spans keep their
 * cumulative basis as cubic polynomial coefficients from the de Boor-Cox
 * recursion carried out on polynomials (src/bspline_basis.h, shared with
 * the pose splines and the fits); the segment search is the knot module's
 * (src/knots.h) over the distinct knots. Memory: 128 bytes per control plus
 * 24 (uniform) or 128 (non-uniform) per knot span. */

/* A cumulative cubic B-spline on SO(3) (opaque; immutable after creation
 * except for rot_bspline_set_extrapolate; safe to evaluate from several
 * threads at once). */
typedef struct rot_bspline rot_bspline;

/* Create a uniform spline: knots t0 + (k - 3) dt, domain
 * [t0, t0 + (n_ctrl - 3) dt], n_ctrl controls (see the overview for their
 * rules; ctrl is copied).
 * Errors (*out untouched): ROT_EINVAL for NULL ctrl or out, n_ctrl < 4 or
 * an n_ctrl whose storage overflows; ROT_EDOM for a non-finite t0 or dt,
 * dt <= 0, an implied knot t0 - 3 dt or t0 + n_ctrl dt that is not finite,
 * or a zero or non-finite control; ROT_ERANGE (after every ROT_EDOM check)
 * for dt < ROT_CURVE_MIN_SPACING, or a dt below the resolution of the
 * times near t0 (the implied knots t0 + (k - 3) dt, computed in double, not
 * strictly increasing: e.g. t0 = 1e300 with dt = 1); ROT_ENOMEM. */
ROT_API rot_status rot_bspline_create_uniform(double t0, double dt, const rot_quat *ctrl,
                                              size_t n_ctrl, rot_bspline **out);
/* Create a spline on a knot vector of n_knots = n_ctrl + 4 knots (copied)
 * with n_ctrl = n_knots - 4 controls. Valid knot vectors: every knot
 * finite, non-decreasing, each consecutive difference finite, a non-empty
 * first span (k_3 < k_4) and last span (k_{n_ctrl-1} < k_{n_ctrl}), no value
 * strictly inside (k_3, k_{n_ctrl}) repeated more than 3 times; the outer
 * knots may repeat the ends (clamped vectors k_0 = k_1 = k_2 = k_3 are
 * valid). With k_k = t0 + (k - 3) dt it equals rot_bspline_create_uniform's
 * spline to rounding.
 * Errors (*out untouched): ROT_EINVAL for NULL knots, ctrl or out, or
 * n_knots < 8 (or absurd); ROT_EDOM for a knot vector breaking the rules
 * above or a zero or non-finite control; ROT_ERANGE (after every ROT_EDOM
 * check) for a non-empty span in the domain shorter than
 * ROT_CURVE_MIN_SPACING; ROT_ENOMEM. */
ROT_API rot_status rot_bspline_create(const double *knots, size_t n_knots, const rot_quat *ctrl,
                                      rot_bspline **out);

/* Evaluate at time t: q = R(t) (unit; its sign see the overview), and when
 * not NULL the body angular velocity omega and acceleration alpha. q is
 * the same bits whether or not omega or alpha is asked for. Does not
 * allocate.
 * Errors (outputs untouched): ROT_EINVAL for NULL s or q; ROT_EDOM for a
 * non-finite t or t outside the domain under ERROR; ROT_ERANGE beyond
 * EXTEND's reach. */
ROT_API rot_status rot_bspline_eval(const rot_bspline *s, double t, rot_quat *q, rot_vec3 *omega,
                                    rot_vec3 *alpha);
/* Evaluate at n times t[0..n-1] into q[] (and omega[], alpha[] when not
 * NULL), in any order; increasing runs are cheapest (a segment cursor).
 * Results are bit for bit rot_bspline_eval's. Does not allocate; n = 0 is a
 * no-op. Errors: ROT_EINVAL for NULL s, or NULL t or q with n > 0, or an n
 * whose byte count overflows; ROT_EDOM / ROT_ERANGE for a t[i] that
 * rot_bspline_eval would refuse: all times are checked first and nothing is
 * written on error. */
ROT_API rot_status rot_bspline_eval_n(const rot_bspline *s, const double *t, size_t n,
                                      rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha);

/* Derivatives at t with respect to the right perturbations
 * c_k -> c_k Exp(delta_k) of the four controls that act at t,
 * k = *first .. *first + 3 (delta_k in rad, the body frame of c_k):
 *   R(t; delta) = R(t) Exp(jq delta + O(|delta|^2)),
 *   omega(t; delta) = omega(t) + jomega delta + ...,
 *   alpha(t; delta) = alpha(t) + jalpha delta + ...,
 * delta = (delta_first, .., delta_first+3) stacked: column block j
 * (columns 3j .. 3j+2) belongs to control *first + j. Any of jq, jomega,
 * jalpha may be NULL (not computed); first may not. Outside the domain:
 * the derivatives of what rot_bspline_eval returns there (under CLAMP the
 * end span at its end, jomega = jalpha = 0). Near-pi steps are fine (the
 * steps' J_r^-1 are bounded up to pi); at a step of exactly pi the
 * shorter-way Log is not differentiable and the result is that of the
 * stored axis. Recursive scheme of Sommer et al. (CVPR 2020, Sec. 4):
 * cost linear in the order, no allocation. Accuracy: jq and jomega within
 * 1e-7, jalpha within 1e-6 (relative to 1 + |omega| + |alpha|) of central
 * differences in the tests.
 * Errors (outputs untouched): ROT_EINVAL for NULL s or first; ROT_EDOM /
 * ROT_ERANGE as rot_bspline_eval. */
ROT_API rot_status rot_bspline_jacobian(const rot_bspline *s, double t, size_t *first,
                                        double jq[3][12], double jomega[3][12],
                                        double jalpha[3][12]);

/* Release a spline. */
ROT_API void rot_bspline_free(rot_bspline *s); /* NULL is a no-op */
/* The domain [k_3, k_{n_ctrl}] (t0, t1 may be NULL; nothing for NULL s). */
ROT_API void rot_bspline_domain(const rot_bspline *s, double *t0, double *t1);
/* n_ctrl (0 for NULL). */
ROT_API size_t rot_bspline_control_count(const rot_bspline *s);
/* Copy the n_ctrl stored controls into ctrl[]: unit, sign-aligned
 * (c_k . c_{k+1} >= 0), the same rotations as given. ROT_EINVAL for NULL. */
ROT_API rot_status rot_bspline_get_control(const rot_bspline *s, rot_quat *ctrl);
/* Copy the n_ctrl + 4 knots into knots[] (uniform splines: the implied
 * t0 + (k - 3) dt, computed in double). ROT_EINVAL for NULL. */
ROT_API rot_status rot_bspline_get_knots(const rot_bspline *s, double *knots);
/* Set the extrapolation mode (default CLAMP). Not thread-safe against
 * concurrent evaluation of the same spline. ROT_EINVAL for NULL s or a mode
 * outside the enum (the spline is then unchanged). */
ROT_API rot_status rot_bspline_set_extrapolate(rot_bspline *s, rot_curve_extrapolate mode);

/* ---- Fitting a B-spline to timestamped rotations -------------------------- */

/* The robust loss rho(r) applied to each sample's residual angle r (rad)
 * with scale c (rad): SQUARED rho = r^2; HUBER rho = r^2 for r <= c and
 * 2 c r - c^2 beyond; CAUCHY rho = c^2 log(1 + r^2/c^2). */
typedef enum rot_robust_loss {
    ROT_LOSS_SQUARED = 0,
    ROT_LOSS_HUBER = 1,
    ROT_LOSS_CAUCHY = 2
} rot_robust_loss;

#define ROT_BSPLINE_FIT_OPTIONS_VERSION 1

/* Options of rot_bspline_fit (and the rotation part of rot_pose_bspline_fit).
 * Initialise with ROT_BSPLINE_FIT_OPTIONS_INIT or rot_bspline_fit_options_init.
 * Defaults next to each field. */
typedef struct rot_bspline_fit_options {
    unsigned int version;          /* ROT_BSPLINE_FIT_OPTIONS_VERSION */
    double lambda;                 /* weight of the smoothness term
                                      lambda * integral |alpha|^2 dt,
                                      finite >= 0: 0 */
    const double *knots;           /* NULL: uniform knots of spacing dt
                                      covering the sample times; else a
                                      knot vector as rot_bspline_create's
                                      (dt is then ignored): NULL */
    size_t n_knots;                /* with knots: 0 */
    rot_robust_loss loss;          /* ROT_LOSS_SQUARED */
    double loss_scale;             /* c of the loss (rad), finite > 0:
                                      ROT_BSPLINE_FIT_LOSS_SCALE */
    unsigned int max_iterations;   /* Levenberg-Marquardt cap, >= 1: 50 */
    double tolerance;              /* stop when the relative cost decrease
                                      and the step fall below it: 1e-10 */
    rot_curve_extrapolate extrapolate; /* of the returned spline:
                                      ROT_CURVE_EXTRAPOLATE_CLAMP */
} rot_bspline_fit_options;

#define ROT_BSPLINE_FIT_LOSS_SCALE 0.017453292519943295 /* 1 degree */

#define ROT_BSPLINE_FIT_OPTIONS_INIT                                                   \
    { ROT_BSPLINE_FIT_OPTIONS_VERSION, 0.0, NULL, 0, ROT_LOSS_SQUARED,                  \
      ROT_BSPLINE_FIT_LOSS_SCALE, 50u, 1e-10, ROT_CURVE_EXTRAPOLATE_CLAMP }

/* What a fit did. */
typedef struct rot_bspline_fit_info {
    unsigned int iterations;   /* Levenberg-Marquardt iterations taken */
    int converged;             /* 1 when the tolerance was met */
    double cost;               /* final value of the objective */
    double rms_residual;       /* sqrt(sum w_k r_k^2 / sum w_k), r_k the
                                  residual angle (rad), of the final spline */
    double max_residual;       /* largest r_k (rad) */
    size_t n_samples;          /* samples used (weight > 0) */
    size_t n_ctrl;             /* control rotations of the result */
} rot_bspline_fit_info;

/* Write the defaults of options version `version` (pass
 * ROT_BSPLINE_FIT_OPTIONS_VERSION) into *opt, no more than that version's
 * bytes. Errors: ROT_EINVAL (NULL opt, version 0 or newer than the
 * library's). */

/* Least-squares fit of a cumulative cubic B-spline R(t) on SO(3) to n
 * timestamped rotations (times[k], samples[k]) with weights w_k:
 *
 *   min over the controls of
 *     sum_k w_k rho(r_k) + lambda * integral over the domain |alpha(t)|^2 dt,
 *     r_k = |Log(R(t_k)^-1 R_k)| (rad, in [0, pi]),
 *
 * opt NULL means the defaults (ROT_BSPLINE_FIT_OPTIONS_INIT).
 * rho the robust loss opt->loss with scale opt->loss_scale (rot_robust_loss),
 * alpha the body-frame angular acceleration of rot_bspline_eval (rad/s^2 when
 * t is in seconds; lambda then has units s^3 relative to the rad^2 of the
 * data term). The result is a new spline in *out (free it with
 * rot_bspline_free), extrapolating as opt->extrapolate.
 *
 * Knots. opt->knots NULL: uniform knots of spacing dt (finite > 0) starting
 * at the earliest time of a sample of positive weight, t0 = min t_k, with
 * N = max(1, ceil((max t_k - t0) / dt)) segments, i.e. N + 3 controls and
 * the domain [t0, t0 + N dt] that covers every sample (as
 * rot_bspline_create_uniform(t0, dt, ctrl, N + 3)). opt->knots given: the
 * knot vector as rot_bspline_create's (n_knots >= 8, n_knots - 4 controls;
 * dt is ignored) and every sample of positive weight must lie in its domain
 * [knots[3], knots[n_knots - 4]].
 *
 * Samples: unit or not (they are normalised), q and -q the same rotation
 * (the result does not depend on the sign a sample is stored with);
 * times finite, in ANY order, repeats allowed (several samples at one time
 * simply all count). weights NULL means all 1; otherwise finite >= 0, only
 * their ratios matter (with lambda: the ratio to lambda), a weight 0 drops
 * the sample (its time and rotation must still be finite and usable). Gaps
 * in the data need nothing: the samples are simply absent there.
 *
 * Controls that no sample reaches. Control j acts on the open interval
 * (knots[j], knots[j+4]). With lambda = 0 a control none of whose interval
 * holds a sample of positive weight is undetermined and the call fails
 * with ROT_EDEGENERATE (use lambda > 0 to bridge gaps longer than about
 * 3 dt: the smoothness term then carries the spline across the gap, the
 * gap's controls are no longer free). Directions of the controls that
 * neither the samples nor the smoothness term determine (e.g. fewer samples
 * than unknowns) keep their initial value (below). Controls that only the
 * far ends of their interval reach (a gap of about 2 to 4 dt, where their
 * basis weights at the nearest samples are small) are ill-conditioned with
 * lambda = 0: fitting the noise, the least-squares optimum may lie many
 * radians away, beyond where neighbouring controls are pi apart (there
 * the spline, through the Log of their relative rotation, and so the cost,
 * jump), and the call ends with ROT_ENOCONV. On the TUM fr1/xyz ground
 * truth (a 110 ms gap, 100 Hz) with 0.5 degrees of noise, lambda = 0
 * fails so at some dt between 30 and 80 ms, and every lambda >= 1e-7
 * tried converged at every dt from 20 to 120 ms: with gaps in the data,
 * use lambda > 0.
 *
 * Accuracy. Samples of a spline with the same knots, noiseless, give back
 * its control rotations to about 1e-12 rad times the conditioning of the
 * problem (checked to 1e-9 rad by the tests) with lambda = 0.
 *
 * Stopping: after an accepted Levenberg-Marquardt step whose relative cost
 * decrease is <= opt->tolerance and whose largest control update is
 * <= opt->tolerance rad, or when a step <= opt->tolerance rad no longer
 * decreases the cost (its rounding floor), or at cost 0. Each attempted
 * solve of the damped normal equations (including a factorisation that
 * failed and raised the damping) counts as one iteration.
 *
 * info (may be NULL) is filled on ROT_OK and ROT_ENOCONV: iterations,
 * converged, cost (the objective above, in the caller's weight units),
 * rms_residual = sqrt(sum w_k r_k^2 / sum w_k), max_residual = max r_k,
 * n_samples (samples of positive weight), n_ctrl.
 *
 * Errors (out and info untouched unless stated): ROT_EINVAL (NULL times,
 * samples or out; n = 0 or too large, i.e. the work storage for n samples
 * and the knots would overflow size_t; opt->version newer than the
 * library's; a bad loss or extrapolate value; max_iterations 0; knots NULL
 * with n_knots != 0 or knots with n_knots < 8); ROT_ENOTINIT (opt->version
 * 0); ROT_EDOM (a non-finite time, a zero or non-finite sample, a weight
 * negative, NaN or Inf, no weight > 0, dt not finite > 0 without knots,
 * lambda negative or not finite, loss_scale or tolerance not finite > 0, a
 * non-finite knot, a sample outside the given knots' domain); ROT_ERANGE
 * (more than 2^31 segments, or more than SIZE_MAX / 256 where size_t is
 * narrower: (max t - min t)/dt too large, or lambda so
 * large against the weights that it overflows); the errors of
 * rot_bspline_create for a bad knot vector (checked before any storage is
 * sized) and of
 * rot_bspline_set_extrapolate for a mode the spline refuses;
 * ROT_EDEGENERATE (see "Controls that no sample reaches"); ROT_ENOMEM.
 * ROT_ENOCONV: max_iterations were used up before the stopping rule held
 * (or the damping grew past 1e30): *out IS written with the last accepted
 * spline (the best found, never worse than the initial one) and info is
 * filled with converged = 0; the caller frees *out. */

/* Implementation notes (may change between versions).
 * Initial controls: control j is the QUAT mean (rot_mean_ex) of the samples
 * between the Greville abscissae of controls j-1 and j+1 (the mean of three
 * consecutive knots; for uniform knots t0 + (j - 1) dt), weighted by w_k
 * times a hat that is 1 at control j's own abscissa; controls with no sample
 * there are slerped between the nearest controls that have one, and copied
 * at the ends. Solver: Gauss-Newton with the residual Jacobian
 * -J_l^-1(r_k) jq (rot_bspline_jacobian, rot_so3_jacobian_left_inverse),
 * robust losses by iteratively reweighted least squares (weights
 * rho'(r)/(2r)), Levenberg-Marquardt damping (H + mu max(diag H, 1e-12 max
 * diag H)) with Nielsen's update, the banded normal equations (3 unknowns
 * per control, half-bandwidth 11) factored by banded Cholesky: O(n + N)
 * time per iteration and O(n + N) memory. The smoothness integral is
 * summed per non-empty segment by 3-point Gauss-Legendre quadrature,
 * linearised through jalpha. */
ROT_API rot_status rot_bspline_fit_options_init(rot_bspline_fit_options *opt,
                                                unsigned int version);
ROT_API rot_status rot_bspline_fit(const double *times, const rot_quat *samples,
                                   const double *weights, size_t n, double dt,
                                   const rot_bspline_fit_options *opt, rot_bspline **out,
                                   rot_bspline_fit_info *info);

/* ---- Pose B-splines -------------------------------------------------------- */

/* Pose B-splines: cumulative cubic B-splines of poses, with the knots,
 * domain, segment lookup and extrapolation of rot_bspline (stated once
 * above: uniform knots t0 + (k - 3) dt, domain [t0, t0 + (n_ctrl - 3) dt],
 * or a non-uniform cubic knot vector of
 * n_ctrl + 4 non-decreasing knots, domain [knots[3], knots[n_ctrl]]; on
 * segment i the control poses ctrl[i..i+3] act, with the cumulative basis
 * B~_j, j = 1..3, of that segment). Two modes:
 *
 *   ROT_POSE_BSPLINE_SPLIT: the decoupled (split) representation. The
 *     orientation is the rot_bspline of the control rotations q_k (same
 *     knots), and the position is the cubic B-spline of the control
 *     translations t_k in R3:
 *       p(t) = t_i + sum_{j=1..3} B~_j(t) (t_{i+j} - t_{i+j-1})
 *            = sum_{j=0..3} B_{i+j}(t) t_{i+j},
 *     B the ordinary (non-cumulative) cubic B-spline basis. The pose is
 *     (q(t), p(t)).
 *   ROT_POSE_BSPLINE_SE3: the cumulative B-spline on SE(3) (the Lie-group
 *     form of Kim, Kim and Shin 1995; Sommer et al. CVPR 2020):
 *       T(t) = T_i prod_{j=1..3} exp(B~_j(t) d_j),
 *       d_j = log(T_{i+j-1}^-1 T_{i+j})      (rot_se3_exp / rot_se3_log).
 *     Its rotation equals the rot_bspline of the control rotations (the
 *     rotation part of each factor is Exp(B~_j Log(q_{i+j-1}^* q_{i+j}))),
 *     its translation couples rotation and translation (screw motion per
 *     factor). A relative rotation of exactly pi between neighbours takes
 *     rot_se3_log's tie-break (as rot_bspline).
 * Both are C2 in t at simple knots (both the pose and its rates below);
 * repeated knots lower the continuity as for rot_bspline.
 *
 * Rates (rot_pose_bspline_rates), per time unit, R = R(q(t)), p = t(t):
 *   body_velocity      the body twist (v_b, omega_b): T^-1 dT/dt =
 *                      body_velocity^; v_b = R^T dp/dt, omega_b the body
 *                      angular velocity (dR/dt = R [omega_b]x, as
 *                      rot_bspline's omega).
 *   body_acceleration  d/dt body_velocity = (d v_b/dt, alpha_b), alpha_b
 *                      rot_bspline's alpha; d v_b/dt = R^T d2p/dt2 -
 *                      omega_b x v_b.
 *   world_velocity     dp/dt (the velocity of the body origin in the world).
 *   world_acceleration d2p/dt2.
 *   world_omega        R omega_b (dR/dt = [world_omega]x R).
 *   world_alpha        R alpha_b = d/dt world_omega.
 * Both modes fill every field. Outside the domain the extrapolation policy
 * (rot_pose_bspline_set_extrapolate, default CLAMP) holds for the whole
 * pose: CLAMP holds the end pose with zero rates, EXTEND continues the end
 * segment's polynomials (basis and control poses), ERROR refuses with
 * ROT_EDOM, LOOP wraps t into the domain. EXTEND's reach is rot_bspline's,
 * shortened where the continued position cubic (or, SE3, the
 * translational rates) could overflow 1e290 for very large translations.
 *
 * A pose B-spline does not change after creation except through
 * rot_pose_bspline_set_extrapolate; evaluation is thread-safe. */
typedef struct rot_pose_bspline rot_pose_bspline;

typedef enum rot_pose_bspline_mode {
    ROT_POSE_BSPLINE_SPLIT = 0, /* R3 cubic B-spline + SO(3) rot_bspline */
    ROT_POSE_BSPLINE_SE3 = 1    /* cumulative B-spline on SE(3) */
} rot_pose_bspline_mode;

typedef struct rot_pose_bspline_rates {
    rot_twist body_velocity;     /* (v_b, omega_b) */
    rot_twist body_acceleration; /* (d v_b/dt, alpha_b) */
    rot_vec3 world_velocity;     /* dp/dt */
    rot_vec3 world_acceleration; /* d2p/dt2 */
    rot_vec3 world_omega;        /* R omega_b */
    rot_vec3 world_alpha;        /* R alpha_b */
} rot_pose_bspline_rates;

/* Create from n_ctrl >= 4 control poses (copied; quaternions normalised,
 * any sign: q and -q give the same spline, as rot_bspline) with uniform
 * knots t0 + (k - 3) dt (domain [t0, t0 + (n_ctrl - 3) dt]), or from a
 * non-uniform cubic knot vector of n_knots = n_ctrl + 4 knots (the rules
 * and errors of rot_bspline_create). mode is SPLIT or SE3.
 * Errors (*out untouched): ROT_EINVAL for NULL ctrl or out (or knots),
 * n_ctrl < 4 (n_knots < 8), a bad mode, an n whose storage overflows
 * size_t (checked before any array is read); ROT_EDOM for non-finite t0,
 * dt <= 0 or non-finite, a bad knot vector (as rot_bspline_create), a zero
 * or non-finite quaternion, a non-finite translation; ROT_ERANGE where
 * rot_bspline_create(_uniform) gives it, and for translations whose
 * differences (SE3: relative translations) overflow or whose position
 * rates inside the domain could exceed 1e290 (huge steps over tiny
 * spans); ROT_ENOMEM.
 * Implementation notes (may change between versions): one allocation of
 * the controls (56 bytes each), the steps (24 bytes each for SPLIT,
 * 48 for SE3: the twists log(T_k^-1 T_{k+1}) are precomputed) and the
 * knot grid of bspline_basis.h; SPLIT also holds a rot_bspline. Eval in
 * SE3 mode: three rot_se3_exp and the rate recursion; the Jacobian
 * forward recursion costs about 20 6x6-by-6x24 products. */
ROT_API rot_status rot_pose_bspline_create_uniform(double t0, double dt, const rot_pose *ctrl,
                                                   size_t n_ctrl, rot_pose_bspline_mode mode,
                                                   rot_pose_bspline **out);
ROT_API rot_status rot_pose_bspline_create(const double *knots, size_t n_knots,
                                           const rot_pose *ctrl, rot_pose_bspline_mode mode,
                                           rot_pose_bspline **out);

/* Evaluate at t: the pose (unit quaternion) and, if rates is not NULL, all
 * the rates above. Either output may be NULL. Does not allocate.
 * Errors (outputs untouched): ROT_EINVAL for a NULL s; ROT_EDOM for a
 * non-finite t or t outside the domain under ERROR; ROT_ERANGE as
 * rot_bspline_eval under EXTEND. */
ROT_API rot_status rot_pose_bspline_eval(const rot_pose_bspline *s, double t, rot_pose *pose,
                                         rot_pose_bspline_rates *rates);

/* Evaluate at n times into pose[0..n-1] and rates[0..n-1] (either NULL).
 * n = 0 is a no-op. Errors: ROT_EINVAL for NULL s or t with n > 0, or n
 * whose byte count overflows size_t; ROT_EDOM / ROT_ERANGE as
 * rot_pose_bspline_eval for any t[i]: all times are checked first and
 * nothing is written on error. */
ROT_API rot_status rot_pose_bspline_eval_n(const rot_pose_bspline *s, const double *t, size_t n,
                                           rot_pose *pose, rot_pose_bspline_rates *rates);

/* Jacobians at t with respect to the four control poses first..first+3
 * that act there (*first = i, the segment's index). Columns: 6 per control
 * pose, k = 0..3 in order, each (delta_rho_k or delta_p_k (3),
 * delta_phi_k (3)). Any of jpose, jvel, jacc may be NULL.
 *   SE3 mode: control poses perturbed on the right, T_k exp(delta_k),
 *     delta_k a twist (rho, phi). jpose: T(t) becomes T(t) exp(jpose delta)
 *     (rows: a twist); jvel: of body_velocity (rows v_b, omega_b); jacc: of
 *     body_acceleration.
 *   SPLIT mode: control k perturbed as (q_k Exp(delta_phi_k),
 *     t_k + delta_p_k) (world translation, right rotation). jpose rows
 *     0..2: dp (world), rows 3..5: the right rotation perturbation
 *     (R(t) Exp(.)); jvel rows: world_velocity (0..2), omega_b (3..5); jacc
 *     rows: world_acceleration, alpha_b. (The rotation rows are
 *     rot_bspline_jacobian's; the position rows are B_{first+k}(t) I.)
 * Outside the domain: CLAMP gives zero velocity and acceleration rows and
 * the pose rows of the clamped end; EXTEND the end segment's; ERROR
 * refuses. Errors (outputs untouched): ROT_EINVAL for NULL s or first;
 * ROT_EDOM / ROT_ERANGE as rot_pose_bspline_eval. */
ROT_API rot_status rot_pose_bspline_jacobian(const rot_pose_bspline *s, double t, size_t *first,
                                             double jpose[6][24], double jvel[6][24],
                                             double jacc[6][24]);

/* Release (NULL is a no-op). */
ROT_API void rot_pose_bspline_free(rot_pose_bspline *s);
/* Domain [t0, t1] (either NULL; nothing written for a NULL s). */
ROT_API void rot_pose_bspline_domain(const rot_pose_bspline *s, double *t0, double *t1);
/* Number of control poses (0 for NULL). */
ROT_API size_t rot_pose_bspline_control_count(const rot_pose_bspline *s);
/* The mode (SPLIT for NULL). */
ROT_API rot_pose_bspline_mode rot_pose_bspline_get_mode(const rot_pose_bspline *s);
/* Copy the n_ctrl control poses (normalised quaternions) into ctrl.
 * Errors: ROT_EINVAL for NULL. */
ROT_API rot_status rot_pose_bspline_get_control(const rot_pose_bspline *s, rot_pose *ctrl);
/* Copy the n_ctrl + 4 knots (uniform splines: t0 + (k - 3) dt).
 * Errors: ROT_EINVAL for NULL. */
ROT_API rot_status rot_pose_bspline_get_knots(const rot_pose_bspline *s, double *knots);
/* The extrapolation policy, as rot_bspline_set_extrapolate (CLAMP, EXTEND,
 * ERROR, LOOP: t wrapped into the domain). Errors: ROT_EINVAL for NULL s
 * or a bad value. */
ROT_API rot_status rot_pose_bspline_set_extrapolate(rot_pose_bspline *s,
                                                    rot_curve_extrapolate mode);

/* ---- Fitting a pose B-spline to timestamped poses -------------------------- */

#define ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION 1

/* Options of rot_pose_bspline_fit. Initialise with
 * ROT_POSE_BSPLINE_FIT_OPTIONS_INIT or rot_pose_bspline_fit_options_init.
 * Defaults next to each field. */
typedef struct rot_pose_bspline_fit_options {
    unsigned int version;               /* ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION */
    rot_bspline_fit_options rotation;   /* the rotation part, exactly as
                                           rot_bspline_fit's options (its own
                                           version field must be set:
                                           ROT_BSPLINE_FIT_OPTIONS_INIT). Its
                                           knots, loss, loss_scale,
                                           max_iterations, tolerance and
                                           extrapolate hold for the positions
                                           too: ROT_BSPLINE_FIT_OPTIONS_INIT */
    double position_weight;             /* pw: weight of a squared position
                                           residual (length unit^2) against a
                                           squared rotation residual (rad^2),
                                           finite > 0: 1 */
    double position_lambda;             /* lambda_p: weight of the position
                                           smoothness term
                                           lambda_p * integral |p''(t)|^2 dt,
                                           finite >= 0: 0 */
} rot_pose_bspline_fit_options;

#define ROT_POSE_BSPLINE_FIT_OPTIONS_INIT                                              \
    { ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION, ROT_BSPLINE_FIT_OPTIONS_INIT, 1.0, 0.0 }

/* What a pose fit did. */
typedef struct rot_pose_bspline_fit_info {
    rot_bspline_fit_info rotation;    /* the rotation part, as rot_bspline_fit's
                                         info (its cost: the rotation terms) */
    unsigned int position_iterations; /* linear solves of the position part
                                         (1 for ROT_LOSS_SQUARED) */
    int position_converged;           /* 1 when the position part met the
                                         tolerance */
    double position_cost;             /* sum w_k rho(sqrt(pw) e_k) +
                                         lambda_p integral |p''|^2 dt */
    double rms_position;              /* sqrt(sum w_k e_k^2 / sum w_k), e_k the
                                         position residual (length unit) */
    double max_position;              /* largest e_k */
    double cost;                      /* the whole objective:
                                         rotation.cost + position_cost */
    int converged;                    /* rotation.converged && position_converged */
} rot_pose_bspline_fit_info;

/* Write the defaults of options version `version` (pass
 * ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION) into *opt, no more than that
 * version's bytes (the nested rotation options get
 * ROT_BSPLINE_FIT_OPTIONS_INIT). Errors: ROT_EINVAL (NULL opt, version 0 or
 * newer than the library's). */
ROT_API rot_status rot_pose_bspline_fit_options_init(rot_pose_bspline_fit_options *opt,
                                                     unsigned int version);

/* Least-squares fit of a pose B-spline (R(t), p(t)) to n timestamped poses
 * (times[k], samples[k] = (q_k, p_k)) with weights w_k:
 *
 *   min over the control poses of
 *     sum_k w_k [rho(r_k) + rho(sqrt(pw) e_k)]
 *       + lambda * integral |alpha(t)|^2 dt + lambda_p * integral |p''(t)|^2 dt,
 *     r_k = |Log(R(t_k)^-1 R(q_k))| (rad),   e_k = |p(t_k) - p_k| (length),
 *
 * rho the robust loss opt->rotation.loss with scale opt->rotation.loss_scale
 * (rot_robust_loss), applied SEPARATELY to the rotation residual r_k and to
 * the scaled position residual sqrt(pw) e_k (so a sample whose position is
 * an outlier keeps its rotation, and the other way round; the position's
 * loss scale is loss_scale / sqrt(pw) length units). pw =
 * opt->position_weight, lambda = opt->rotation.lambda, lambda_p =
 * opt->position_lambda (units length^2 s^3 relative to the data term when t
 * is in seconds). p(t) is the position of the body origin (the pose's
 * translation), not of a body point.
 *
 * mode: ROT_POSE_BSPLINE_SPLIT (an R3 cubic B-spline and the SO(3)
 * B-spline on the same knots). In this mode the two halves of the
 * objective share no unknown: the rotation part is exactly
 * rot_bspline_fit(times, q, weights, n, dt, &opt->rotation, ...) (same
 * knots, initialisation, iterations, result), the position part is linear
 * least squares (iteratively reweighted under a robust loss).
 * ROT_POSE_BSPLINE_SE3 is refused with ROT_EINVAL in this version (not
 * implemented).
 *
 * Knots, sample order and repeats, weights (NULL: all 1; 0 drops a sample),
 * q versus -q, gaps and the extrapolation of the result: as rot_bspline_fit
 * (uniform knots of spacing dt from the earliest positive-weight time, or
 * opt->rotation.knots). The result is a new pose B-spline in *out (free it
 * with rot_pose_bspline_free), mode SPLIT, extrapolating as
 * opt->rotation.extrapolate. opt NULL means the defaults
 * (ROT_POSE_BSPLINE_FIT_OPTIONS_INIT, whose rotation part is
 * ROT_BSPLINE_FIT_OPTIONS_INIT).
 *
 * Controls that no sample reaches: with lambda = 0, as rot_bspline_fit
 * (ROT_EDEGENERATE); with lambda_p = 0 likewise for the positions
 * (ROT_EDEGENERATE). With lambda_p > 0 the position system is definite as
 * soon as the positive-weight samples have two distinct times (the
 * smoothness term leaves only straight lines free); otherwise
 * ROT_EDEGENERATE.
 *
 * Accuracy. Noiseless samples of a split pose spline with the same knots
 * give back its control translations to rounding times the conditioning of
 * the banded system (the tests check 1e-9 length units at unit scale) and
 * its control rotations as rot_bspline_fit does. With the squared loss the
 * control translations are the unique minimiser of the quadratic above.
 *
 * Positions under a robust loss: iteratively reweighted least squares from
 * the squared-loss solution, stopping when the relative cost decrease is
 * <= opt->rotation.tolerance and the largest control change is <=
 * tolerance * max(1, largest control coordinate), or when a reweighted
 * solve no longer lowers the cost; at most opt->rotation.max_iterations
 * solves (Cauchy's loss is not convex: the result is the local minimum
 * reached from the squared-loss solution).
 *
 * info (may be NULL) is filled on ROT_OK and ROT_ENOCONV (fields above).
 *
 * Errors (out and info untouched unless stated): ROT_EINVAL (NULL times,
 * samples or out; n = 0 or too large; mode SE3 or not a mode; an options
 * version newer than the library's; and every ROT_EINVAL of
 * rot_bspline_fit for the rotation options); ROT_ENOTINIT (opt->version 0
 * or opt->rotation.version 0); ROT_EDOM (a non-finite translation,
 * position_weight not finite > 0, position_lambda negative or not finite,
 * and every ROT_EDOM of rot_bspline_fit); ROT_ERANGE (as rot_bspline_fit;
 * lambda_p so large against the weights that it overflows; positions so
 * large that the normal equations or the result overflow; the pose
 * spline's own ROT_ERANGE for translations whose differences overflow);
 * ROT_EDEGENERATE (above); ROT_ENOMEM. ROT_ENOCONV: the rotation fit
 * returned ROT_ENOCONV or the position iterations used up the cap: *out IS
 * written with the last (best) controls and info is filled; the caller
 * frees *out. */

/* Implementation notes (may change between versions).
 * Positions: p(t) = sum_j N_j(t) x_j with the ordinary cubic basis (the
 * differences of the cumulative basis); one m x m banded system (half
 * bandwidth 3, shared by the three coordinates) factored by banded
 * Cholesky; the smoothness matrix integral N_a'' N_b'' dt summed per
 * non-empty span by 3-point Gauss-Legendre (exact). IRLS weights
 * rho'(s)/(2 s), s = sqrt(pw) e_k (Holland and Welsch 1977). O(n + m) time
 * per solve and memory. */
ROT_API rot_status rot_pose_bspline_fit(const double *times, const rot_pose *samples,
                                        const double *weights, size_t n, double dt,
                                        rot_pose_bspline_mode mode,
                                        const rot_pose_bspline_fit_options *opt,
                                        rot_pose_bspline **out, rot_pose_bspline_fit_info *info);

/* ==== SECTION: alignment (src/align.c) ==== */

/* Two alignments used to compare trajectories: the rotation that best maps
 * one set of weighted vectors onto another (Wahba's problem), and the
 * similarity (rotation, translation, optional scale) that best maps one
 * point set onto another (Umeyama 1991), the alignment evo runs before it
 * computes trajectory errors. Both return the rotation as a unit
 * quaternion with w >= 0 (at w = 0 the first non-zero of x, y, z
 * positive), a deterministic choice of the sign that scipy does not make:
 * compare with scipy's as_quat() up to sign. */

/* Wahba's problem (Wahba 1965) with the semantics of scipy's
 * Rotation.align_vectors(a, b, weights) (scipy 1.10): the rotation R
 * minimising
 *     L(R) = 1/2 sum_i w_i |a_i - R b_i|^2,
 * i.e. a_i ~ R b_i (R maps frame B's vectors into frame A). Vectors need
 * not be unit: their lengths weight them, as in scipy. weights: NULL means
 * all 1; otherwise n finite values >= 0, at least one > 0 (scipy >= 1.11
 * takes an infinite weight as a "primary" vector that is aligned exactly;
 * this function refuses it).
 * out: the optimal rotation (w >= 0). rssd (may be NULL): scipy's second
 * return value, sqrt(sum_i w_i |a_i - R b_i|^2) = sqrt(2 L(R)) (the ROOT
 * SUM of squared distances, not divided by n or sum w: scipy 1.10 names it
 * rssd, older versions rmsd). sensitivity (may be NULL): scipy's
 * sensitivity matrix (return_sensitivity=True), mean(w) / zeta
 * (kappa I + B B^T) with B = sum w_i a_i b_i^T and its singular values
 * s1 >= s2 >= s3 (s3 negated when det B < 0), zeta = (s1 + s2)(s2 + s3)
 * (s3 + s1), kappa = s1 s2 + s2 s3 + s3 s1 (Markley 1993): times the
 * variance of the measurements in a, the covariance of the error of R as a
 * rotation vector in frame A.
 * When the answer is not unique (s2 + s3 <= 1e-12 s1, s as above):
 *   - rank one (s2 <= 1e-12 s1: a single pair with non-zero weight, or all
 *     a_i along one line and all b_i along one line): every R with
 *     R v = u is optimal (u, v the directions of B = s1 u v^T); out is the
 *     SHORTEST such rotation, exactly rot_quat_from_two_vectors(v, u)
 *     (scipy >= 1.11 gives the shortest rotation for one pair; scipy 1.10
 *     warns and returns an arbitrary optimal one). For one pair, v and u
 *     are the directions of b_0 and a_0 (or of -b_0 and -a_0). Antiparallel
 *     u and v get that function's documented axis. The rotation about u is
 *     then unobservable: sensitivity is filled with +Inf.
 *   - otherwise (an improper tie: the set is a reflection of itself, e.g.
 *     a_i = diag(-1, 1, 1) b_i for b_i = e1, e2, e3): ROT_EDEGENERATE,
 *     out untouched (scipy 1.10 warns and returns one of the optimal
 *     rotations).
 * Accuracy: R is the Procrustes solution of B through rot_mat3_svd; for a
 * well-determined problem (s2 + s3 > 1e-6 s1) it agrees with scipy to
 * about 1e-12 rad (tests/test_align.c, against tests/data/align_refs.txt
 * generated by tests/gen_align_refs.py with scipy 1.10). rssd is summed
 * from the residuals directly (scipy subtracts 2 tr(S) from the summed
 * squared lengths): it keeps relative accuracy for near-exact data, where
 * scipy's has an absolute error of about 1e-8 |a|.
 * Errors (outputs untouched): ROT_EINVAL for NULL a, b or out, n = 0 or an
 * n whose byte count overflows size_t; ROT_EDOM for a NaN or Inf
 * component, a negative or non-finite weight, or all weights 0;
 * ROT_EDEGENERATE for B = 0 (all vectors zero) and the improper tie above;
 * ROT_ERANGE when w a b^T or the residual overflows (components beyond
 * about 1e150 with weights about 1). */
ROT_API rot_status rot_align_vectors(const rot_vec3 *a, const rot_vec3 *b, const double *weights,
                                     size_t n, rot_quat *out, double *rssd,
                                     rot_mat3 *sensitivity);

/* Umeyama's similarity (Umeyama 1991, "Least-squares estimation of
 * transformation parameters between two point patterns", IEEE PAMI 13(4),
 * eq. (40)-(42)): the rotation R, translation t and (with_scale = 1) scale
 * c > 0 minimising
 *     sum_i w_i |y_i - (c R x_i + t)|^2,
 * i.e. y ~ c R x + t (with_scale = 0: c = 1, a rigid motion). out = (R, t)
 * as a rot_pose (q with w >= 0): out applied to x (rot_pose_apply) gives
 * the aligned points when c = 1. The reflection correction is made: R is
 * always a rotation (det +1), also when the best orthogonal matrix would be
 * a reflection (Umeyama's S = diag(1, 1, -1)). weights: NULL means all 1,
 * else as rot_align_vectors. scale (may be NULL): c (1 when with_scale =
 * 0). rmsd (may be NULL): sqrt(sum w_i |y_i - (c R x_i + t)|^2 / sum w_i),
 * the weighted root mean square of the residuals (evo's APE RMSE after
 * alignment, for unit weights).
 * Degenerate cases (ROT_EDEGENERATE, outputs untouched): fewer than three
 * distinct points with non-zero weight, or all of them on one line
 * (rotation about the line undetermined: the covariance has rank < 2,
 * s2 <= 1e-12 s1), all x equal, and the improper tie (s2 + d s3 <=
 * 1e-12 s1 with d = -1 when det(Sigma_xy) < 0, e.g. y a mirror image of a
 * planar-symmetric x). Otherwise R is unique and the scale
 * c = tr(R^T Sigma_xy) / sigma_x^2 (eq. (42)) is > 0.
 * Errors (outputs untouched): ROT_EINVAL for NULL x, y or out, n = 0, an n
 * whose byte count overflows size_t, with_scale not 0 or 1; ROT_EDOM for a
 * NaN or Inf component, a negative or non-finite weight, or all weights 0;
 * ROT_EDEGENERATE as said; ROT_ERANGE when the centroids, covariance or
 * residual overflow. */
ROT_API rot_status rot_align_umeyama(const rot_vec3 *x, const rot_vec3 *y, const double *weights,
                                     size_t n, int with_scale, rot_pose *out, double *scale,
                                     double *rmsd);

/* Implementation notes (may change between versions): both form the 3x3
 * matrix (B, or Umeyama's Sigma_xy from centred points, two passes) in one
 * sweep with the weights scaled by a power of two (the largest into
 * [0.5, 1)), then take the Procrustes rotation from rot_mat3_svd (one-sided
 * Jacobi); the degenerate branch takes a second SVD for the singular
 * vectors; the sensitivity matrix takes one more SVD (values only). No
 * allocation. */

#ifdef __cplusplus
}
#endif

#endif /* ROTKIT_H */
