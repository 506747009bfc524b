/*
 * internal.h -- helpers shared by the rotkit sources; not installed.
 *
 * Small static inline functions for the inner loops of the modules (the
 * public wrappers in quat.c / so3.c call the same code), so that curve
 * evaluation and smoothing do not pay a cross-unit call per quaternion.
 * Everything here is prefixed rot_i_.
 */
#ifndef ROTKIT_INTERNAL_H
#define ROTKIT_INTERNAL_H

#include "rotkit.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define ROT_PI 3.14159265358979323846
/* ROT_NAN is a float expression; this spares -Wdouble-promotion everywhere. */
#define ROT_NAN ((double)NAN)

/* ---- Finite checks ---------------------------------------------------- */

static inline int rot_i_isfinite_quat(const rot_quat *q)
{
    return isfinite(q->x) && isfinite(q->y) && isfinite(q->z) && isfinite(q->w);
}

static inline int rot_i_isfinite_vec3(const rot_vec3 *v)
{
    return isfinite(v->x) && isfinite(v->y) && isfinite(v->z);
}

static inline int rot_i_isfinite_mat3(const rot_mat3 *m)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (!isfinite(m->m[i][j]))
                return 0;
    return 1;
}

/* n * size fits in size_t (and n itself is not absurd). */
static inline int rot_i_size_ok(size_t n, size_t size)
{
    return size == 0 || n <= SIZE_MAX / size;
}

/* ---- Vectors ----------------------------------------------------------- */

static inline rot_vec3 rot_i_vec3(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

static inline rot_vec3 rot_i_add(rot_vec3 a, rot_vec3 b)
{
    return rot_i_vec3(a.x + b.x, a.y + b.y, a.z + b.z);
}

static inline rot_vec3 rot_i_sub(rot_vec3 a, rot_vec3 b)
{
    return rot_i_vec3(a.x - b.x, a.y - b.y, a.z - b.z);
}

static inline rot_vec3 rot_i_scale(rot_vec3 a, double s)
{
    return rot_i_vec3(a.x * s, a.y * s, a.z * s);
}

static inline double rot_i_dot3(rot_vec3 a, rot_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

static inline rot_vec3 rot_i_cross(rot_vec3 a, rot_vec3 b)
{
    return rot_i_vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
                      a.x * b.y - a.y * b.x);
}

/* |v| without overflow or underflow: the plain sum of squares when it is in
 * the safe range (the common case), otherwise rescaled by the largest
 * component. */
static inline double rot_i_norm3(rot_vec3 v)
{
    double s = v.x * v.x + v.y * v.y + v.z * v.z;
    if (s > 1e-290 && s < 1e290)
        return sqrt(s);
    if (!rot_i_isfinite_vec3(&v)) /* fmax below would skip a NaN */
        return isnan(v.x) || isnan(v.y) || isnan(v.z) ? ROT_NAN : (double)INFINITY;
    double m = fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
    if (m == 0.0)
        return 0.0;
    double a = v.x / m, b = v.y / m, c = v.z / m;
    return m * sqrt(a * a + b * b + c * c);
}

/* ---- Quaternions ------------------------------------------------------- */

static inline rot_quat rot_i_quat(double x, double y, double z, double w)
{
    rot_quat q = {x, y, z, w};
    return q;
}

static inline rot_quat rot_i_qmul(rot_quat a, rot_quat b)
{
    return rot_i_quat(a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
                      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                      a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
                      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z);
}

static inline rot_quat rot_i_qconj(rot_quat q)
{
    return rot_i_quat(-q.x, -q.y, -q.z, q.w);
}

static inline rot_quat rot_i_qneg(rot_quat q)
{
    return rot_i_quat(-q.x, -q.y, -q.z, -q.w);
}

static inline double rot_i_qdot(rot_quat a, rot_quat b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

static inline rot_vec3 rot_i_qvec(rot_quat q)
{
    return rot_i_vec3(q.x, q.y, q.z);
}

/* Multiply q by 2^k so that its largest component is in [0.5, 1); exact.
 * Returns 0 (and leaves q) if q is zero or not finite. */
static inline int rot_i_quat_rescale(rot_quat *q)
{
    double m = fmax(fmax(fabs(q->x), fabs(q->y)), fmax(fabs(q->z), fabs(q->w)));
    if (!(m > 0.0) || !isfinite(m) || !rot_i_isfinite_quat(q))
        return 0;
    int e;
    (void)frexp(m, &e);
    q->x = ldexp(q->x, -e);
    q->y = ldexp(q->y, -e);
    q->z = ldexp(q->z, -e);
    q->w = ldexp(q->w, -e);
    return 1;
}

/* q / |q| at any scale. Returns 0 for zero or non-finite q (out untouched).
 * Fast path: sum of squares in the safe range, one sqrt and one division. */
static inline int rot_i_quat_normalize(rot_quat q, rot_quat *out)
{
    double s = rot_i_qdot(q, q);
    if (!(s > 1e-290 && s < 1e290)) {
        if (!rot_i_quat_rescale(&q))
            return 0;
        s = rot_i_qdot(q, q);
    }
    double inv = 1.0 / sqrt(s);
    *out = rot_i_quat(q.x * inv, q.y * inv, q.z * inv, q.w * inv);
    return 1;
}

/* sin(x)/x. Below 1e-4 the series 1 - x^2/6 + x^4/120 has truncation error
 * below x^6/5040 < 2e-28 (far under half an ulp of 1); above it sin(x)/x is
 * accurate to about one ulp (sin is correctly rounded to within an ulp and
 * there is no cancellation). So the switch costs nothing. */
static inline double rot_i_sinc(double x)
{
    if (fabs(x) < 1e-4) {
        double x2 = x * x;
        return 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0);
    }
    return sin(x) / x;
}

/* atan(r)/r for |r| <= 1. Below 1e-4 the series 1 - r^2/3 + r^4/5 errs by
 * under r^6/7 < 2e-25 relative; above, atan(r)/r has no cancellation. */
static inline double rot_i_atanc(double r)
{
    if (fabs(r) < 1e-4) {
        double r2 = r * r;
        return 1.0 - r2 * (1.0 / 3.0 - r2 / 5.0);
    }
    return atan(r) / r;
}

/* Exp: unit quaternion of the rotation vector v. The half angle is
 * computed directly (from v/2 when v is huge), so every finite v works,
 * even one whose length |v| would overflow. */
static inline rot_quat rot_i_quat_exp(rot_vec3 v)
{
    double big = fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
    double half = big > 1e300 ? rot_i_norm3(rot_i_scale(v, 0.5)) : 0.5 * rot_i_norm3(v);
    if (!isfinite(half))
        return rot_i_quat(ROT_NAN, ROT_NAN, ROT_NAN, ROT_NAN);
    double k = 0.5 * rot_i_sinc(half); /* sin(theta/2)/theta */
    return rot_i_quat(v.x * k, v.y * k, v.z * k, cos(half));
}

/* Log: rotation vector of a non-zero finite q of any scale, |result| in
 * [0, pi]. theta = 2 atan2(|vec|, |w|); the factor theta/|vec| is taken as
 * (2/w) atan(r)/r with r = |vec|/w when |vec| < w, so tiny angles keep full
 * relative accuracy and theta -> 0 needs no special case. */
static inline rot_vec3 rot_i_quat_log(rot_quat q)
{
    double s = rot_i_qdot(q, q);
    if (!(s > 1e-290 && s < 1e290)) {
        if (!rot_i_quat_rescale(&q)) {
            if (rot_i_isfinite_quat(&q))
                return rot_i_vec3(0.0, 0.0, 0.0);
            return rot_i_vec3(ROT_NAN, ROT_NAN, ROT_NAN);
        }
    }
    if (q.w < 0.0)
        q = rot_i_qneg(q);
    rot_vec3 u = rot_i_qvec(q);
    double vn = rot_i_norm3(u);
    double f;
    if (vn < q.w)
        f = 2.0 * rot_i_atanc(vn / q.w) / q.w;
    else
        f = 2.0 * atan2(vn, q.w) / vn;
    return rot_i_scale(u, f);
}

/* ---- Matrices ---------------------------------------------------------- */

/* Rotation matrix of a quaternion of any norm whose squared norm is in the
 * safe range [1e-290, 1e290] (unit ones included). The diagonal is
 * (w^2 + x^2 - y^2 - z^2)/|q|^2 etc. and the off-diagonal 2(xy - wz)/|q|^2
 * etc.: no square root, and about half the rounding error of normalising
 * first (max 1.5 ulp on the diagonal, 3 ulp off it, against 6 ulp). */
static inline rot_mat3 rot_i_mat3_from_quat_unit(rot_quat q)
{
    double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z, ww = q.w * q.w;
    double n2 = xx + yy + zz + ww, s = 2.0 / n2;
    double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    rot_mat3 r;
    r.m[0][0] = (ww + xx - yy - zz) / n2;
    r.m[1][1] = (ww - xx + yy - zz) / n2;
    r.m[2][2] = (ww - xx - yy + zz) / n2;
    r.m[0][1] = s * (xy - wz);
    r.m[0][2] = s * (xz + wy);
    r.m[1][0] = s * (xy + wz);
    r.m[1][2] = s * (yz - wx);
    r.m[2][0] = s * (xz - wy);
    r.m[2][1] = s * (yz + wx);
    return r;
}

static inline rot_mat3 rot_i_mat3_mul(const rot_mat3 *a, const rot_mat3 *b)
{
    rot_mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a->m[i][0] * b->m[0][j] + a->m[i][1] * b->m[1][j] +
                        a->m[i][2] * b->m[2][j];
    return r;
}

static inline rot_vec3 rot_i_mat3_apply(const rot_mat3 *a, rot_vec3 v)
{
    return rot_i_vec3(a->m[0][0] * v.x + a->m[0][1] * v.y + a->m[0][2] * v.z,
                      a->m[1][0] * v.x + a->m[1][1] * v.y + a->m[1][2] * v.z,
                      a->m[2][0] * v.x + a->m[2][1] * v.y + a->m[2][2] * v.z);
}

static inline rot_vec3 rot_i_mat3_apply_t(const rot_mat3 *a, rot_vec3 v)
{
    return rot_i_vec3(a->m[0][0] * v.x + a->m[1][0] * v.y + a->m[2][0] * v.z,
                      a->m[0][1] * v.x + a->m[1][1] * v.y + a->m[2][1] * v.z,
                      a->m[0][2] * v.x + a->m[1][2] * v.y + a->m[2][2] * v.z);
}

static inline rot_mat3 rot_i_mat3_transpose(const rot_mat3 *a)
{
    rot_mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a->m[j][i];
    return r;
}

static inline double rot_i_mat3_det(const rot_mat3 *a)
{
    return a->m[0][0] * (a->m[1][1] * a->m[2][2] - a->m[1][2] * a->m[2][1]) -
           a->m[0][1] * (a->m[1][0] * a->m[2][2] - a->m[1][2] * a->m[2][0]) +
           a->m[0][2] * (a->m[1][0] * a->m[2][1] - a->m[1][1] * a->m[2][0]);
}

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

/* q / |q| as rot_i_quat_normalize, faster for nearly unit q (the common
 * case in averaging loops): with |q|^2 = 1 + e and |e| <= 2^-20,
 * 1/sqrt(1 + e) = 1 - e/2 + 3e^2/8 - ..., the omitted terms below
 * (5/16)|e|^3 < 3e-19, far under half an ulp. Otherwise the exact path.
 * Returns 0 for zero or non-finite q (out untouched). */
static inline int rot_i_quat_normalize_near_unit(rot_quat q, rot_quat *out)
{
    double e = rot_i_qdot(q, q) - 1.0;
    if (fabs(e) <= 0x1p-20) {
        double inv = 1.0 - e * (0.5 - 0.375 * e);
        *out = rot_i_quat(q.x * inv, q.y * inv, q.z * inv, q.w * inv);
        return 1;
    }
    return rot_i_quat_normalize(q, out);
}

/* Weights of means and kernels: only their ratios matter. When the largest
 * one is outside [2^-500, 2^500] (products w q could underflow, sums or
 * w / t overflow) they are used as a copy scaled by the power of two that
 * brings the largest into [0.5, 1): exact, except that weights below
 * 2^-1074 of the largest become 0 (they could not move a double anyway).
 * Inside the range they are used as given, and scaling them would not
 * change a bit of any result. */
static inline int rot_i_weights_need_scaling(double wmax)
{
    return wmax < 0x1p-500 || wmax > 0x1p500;
}

static inline void rot_i_weights_scale(const double *w, size_t n, double wmax, double *out)
{
    int e;
    (void)frexp(wmax, &e);
    for (size_t k = 0; k < n; k++)
        out[k] = ldexp(w[k], -e);
}


#endif /* ROTKIT_INTERNAL_H */
