/*
 * numerics.h -- the one numerics layer of rotkit: every primitive that more
 * than one module needs, written once (vectors, quaternions, norms at any
 * scale, the sinc/cos table, Exp/Log, rotation of a vector, the canonical
 * sign, the slerp arc and its near-antipodal policy, 3x3 helpers, weight
 * scaling). Internal, not installed; included through internal.h. Every
 * name is rot_i_ / ROT_ prefixed.
 *
 * A module that needs one of these must call it, not keep a copy: fixes
 * then reach every caller (the lesson of the no-flip slerp that existed
 * twice and got a fix in one copy only).
 */
#ifndef ROTKIT_NUMERICS_H
#define ROTKIT_NUMERICS_H

#include "rotkit.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ROT_PI is public (rotkit.h). */
/* ROT_NAN is a float expression; this spares -Wdouble-promotion everywhere. */
#define ROT_NAN ((double)NAN)

/* ---- Safe ranges ---------------------------------------------------------
 * A squared norm s with ROT_SAFE_SQ_MIN < s < ROT_SAFE_SQ_MAX can be used
 * as it is (sqrt(s), 1/s, products with unit quantities neither overflow nor
 * lose precision to underflow); outside it, code rescales by a power of two
 * first. A single component above ROT_HUGE_COMPONENT may overflow when
 * squared or added: such vectors are halved before taking their norm. */
#define ROT_SAFE_SQ_MIN 1e-290
#define ROT_SAFE_SQ_MAX 1e290
#define ROT_HUGE_COMPONENT 1e300
/* A length n with ROT_SAFE_NORM_MIN < n < ROT_SAFE_NORM_MAX can be squared,
 * and 1/n taken, without overflow or underflow (the square roots of the
 * squared-norm range, with margin). */
#define ROT_SAFE_NORM_MIN 1e-150
#define ROT_SAFE_NORM_MAX 1e150

static inline int rot_i_sq_safe(double s)
{
    return s > ROT_SAFE_SQ_MIN && s < ROT_SAFE_SQ_MAX;
}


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
    if (rot_i_sq_safe(s))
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

/* Hamilton product a b. Each component sums its four products in pairs,
 * (a.w b.v + a.v b.w) + (cross term), so that conj(q) q and q conj(q) are
 * EXACTLY the identity (each pair cancels exactly): curves through identical
 * keys are then exactly constant, with exactly zero rates. */
static inline rot_quat rot_i_qmul(rot_quat a, rot_quat b)
{
    return rot_i_quat((a.w * b.x + a.x * b.w) + (a.y * b.z - a.z * b.y),
                      (a.w * b.y + a.y * b.w) + (a.z * b.x - a.x * b.z),
                      (a.w * b.z + a.z * b.w) + (a.x * b.y - a.y * b.x),
                      (a.w * b.w - a.x * b.x) - (a.y * b.y + a.z * b.z));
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
    if (!rot_i_sq_safe(s)) {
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

/* ---- The one sinc / cos table ------------------------------------------
 * sin(sqrt z)/sqrt z and cos(sqrt z) as polynomials in z for 0 <= z <=
 * (pi/2)^2 (mpmath.chebyfit, 50 digits: errors 2.1e-19 relative and 6.4e-21
 * absolute, far under an ulp), by Estrin's scheme (dependency depth four or
 * five instead of Horner's nine). Exp of a rotation up to pi (half angle up
 * to pi/2) and the slerp fast path then need no libm call. Coefficients
 * from the highest power down. */
#define ROT_HALF_PI_SQ 2.4674011002723395 /* (pi/2)^2 */

static const double rot_i_sinc_z_coef[9] = {
    2.7215660921125597e-15, -7.643025738964345e-13, 1.6058940847832492e-10,
    -2.505210688997513e-08, 2.7557319211223257e-06, -0.00019841269841208638,
    0.008333333333333186,   -0.16666666666666666,   1.0,
};
static const double rot_i_cos_z_coef[10] = {
    -1.51197786600161e-16, 4.776871733415368e-14,  -1.1470670142864075e-11,
    2.087675566605353e-09, -2.755731920964734e-07, 2.4801587301492586e-05,
    -0.001388888888888853, 0.04166666666666666,    -0.5,
    1.0,
};
static inline double rot_i_sinc_z(double z)
{
    const double *c = rot_i_sinc_z_coef;
    double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    double e0 = c[8] + c[7] * z, e1 = c[6] + c[5] * z, e2 = c[4] + c[3] * z,
           e3 = c[2] + c[1] * z;
    return ((e0 + e1 * z2) + (e2 + e3 * z2) * z4) + c[0] * z8;
}

static inline double rot_i_cos_z(double z)
{
    const double *c = rot_i_cos_z_coef;
    double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    double e0 = c[9] + c[8] * z, e1 = c[7] + c[6] * z, e2 = c[5] + c[4] * z,
           e3 = c[3] + c[2] * z, e4 = c[1] + c[0] * z;
    return ((e0 + e1 * z2) + (e2 + e3 * z2) * z4) + e4 * z8;
}

/* 1 - cos(sqrt z) from the same cos_z table, for 0 <= z <= ROT_HALF_PI_SQ:
 * -z times the table's terms of degree >= 1 divided by z (the constant term
 * 1 cancels exactly, so small z keeps full relative accuracy; the slerp
 * fast path's angle-addition step, curve_slerp.c). */
static inline double rot_i_omc_z(double z)
{
    _Static_assert(sizeof rot_i_cos_z_coef / sizeof rot_i_cos_z_coef[0] == 10,
                   "rot_i_omc_z reads the degree-9 cos_z table by index");
    const double *c = rot_i_cos_z_coef;
    double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    double e0 = c[8] + c[7] * z, e1 = c[6] + c[5] * z, e2 = c[4] + c[3] * z,
           e3 = c[2] + c[1] * z;
    return -z * ((((e0 + e1 * z2) + (e2 + e3 * z2) * z4)) + c[0] * z8);
}

/* sinc(theta/2) and cos(theta/2) of the rotation vector r, theta = |r|:
 * the polynomials for theta <= pi (z = theta^2/4, no square root), libm
 * beyond (the half angle from r/2 when r is huge, so |r| may overflow). A
 * non-finite r gives NaN. */
static inline void rot_i_half_sinc_cos(rot_vec3 r, double *sh, double *ch)
{
    double z = 0.25 * rot_i_dot3(r, r);
    if (z <= ROT_HALF_PI_SQ) {
        *sh = rot_i_sinc_z(z);
        *ch = rot_i_cos_z(z);
        return;
    }
    double big = fmax(fabs(r.x), fmax(fabs(r.y), fabs(r.z)));
    double half = big > ROT_HUGE_COMPONENT ? rot_i_norm3(rot_i_scale(r, 0.5)) : 0.5 * rot_i_norm3(r);
    if (!isfinite(half)) {
        *sh = *ch = ROT_NAN;
        return;
    }
    *sh = rot_i_sinc(half);
    *ch = cos(half);
}

/* Exp: the unit quaternion (sinc(theta/2) v/2, cos(theta/2)) of the
 * rotation vector v, theta = |v|; every finite v works (even one whose
 * length would overflow); a non-finite v gives NaN. The one quaternion
 * exponential of the library. Half angles x <= 0.05 (theta <= 0.1: the steps
 * of every iteration) take cos x and sin(x)/x from their series to x^8
 * (omitted terms below x^10/3628800 < 3e-20), shorter than the full
 * polynomials. */
static inline rot_quat rot_i_quat_exp(rot_vec3 v)
{
    double t2 = rot_i_dot3(v, v);
    if (t2 <= 0.01) {
        double x2 = 0.25 * t2;
        double c = 1.0 - x2 * (1.0 / 2.0 - x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0 - x2 / 40320.0)));
        double k = 0.5 * (1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0 -
                                                                          x2 / 362880.0))));
        return rot_i_quat(v.x * k, v.y * k, v.z * k, c);
    }
    double sh, ch;
    rot_i_half_sinc_cos(v, &sh, &ch);
    double k = 0.5 * sh;
    return rot_i_quat(v.x * k, v.y * k, v.z * k, ch);
}

/* Log: rotation vector of a non-zero finite q of any scale, |result| in
 * [0, pi]. theta = 2 atan2(|vec|, |w|); the factor theta/|vec| is taken as
 * (2/w) atan(r)/r with r = |vec|/w when |vec| < w, so tiny angles keep full
 * relative accuracy and theta -> 0 needs no special case.
 * Small angles (r <= 0.05, below about 0.1 rad, for |q|^2 in (1/2, 2): the
 * steps of every iteration and most smoothing windows) take atan(r)/r from
 * its series to r^10 (omitted terms below r^12/13 < 2e-17 relative, 0.1
 * ulp) with r^2 = |vec|^2/w^2: no square root, no atan. */
static inline rot_vec3 rot_i_quat_log(rot_quat q)
{
    double vv = q.x * q.x + q.y * q.y + q.z * q.z, ww = q.w * q.w;
    double n2 = vv + ww;
    if (n2 > 0.5 && n2 < 2.0 && vv <= 0.0025 * ww) {
        double iw = 1.0 / q.w, r2 = vv * (iw * iw);
        double a = 1.0 - r2 * (1.0 / 3.0 -
                               r2 * (1.0 / 5.0 - r2 * (1.0 / 7.0 - r2 * (1.0 / 9.0 - r2 / 11.0))));
        double f = 2.0 * a * iw; /* a negative w flips the sign: q and -q agree */
        return rot_i_vec3(q.x * f, q.y * f, q.z * f);
    }
    if (!rot_i_sq_safe(n2)) {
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

/* ---- atan(sqrt q)/sqrt q as one rational (issue 14) ---------------------
 * F(q) = atan(sqrt q)/sqrt q ~ P(q)/Q(q) on q in [0, 1], a (6,6) rational
 * with all coefficients positive (tools/gen_slerp_rational.py: 5.8e-18
 * relative, 2.5e-17 with the coefficients rounded to double), so a
 * homogeneous evaluation in (s, c), q = s/c, adds only positive terms and
 * stays within about 2.4 ulp. The one table: the slerp core
 * (src/simd/slerp_core.h) and the log below. Coefficients from q^0 up. */
static const double rot_i_atanc_rat_P[7] = {
    1.0, 2.505543537521028, 2.2828889530795924, 0.9209593269004809,
    0.1591893457244805, 0.009359085130239123, 8.070014509104355e-05,
};
static const double rot_i_atanc_rat_Q[7] = {
    1.0, 2.838876870854359, 3.029181243364597, 1.505768176701581,
    0.3497185503087026, 0.032996803948489556, 0.0008266159704841048,
};

/* Pt = c^6 P(s/c) and Qt = c^6 Q(s/c) for s, c >= 0, in the order of the
 * slerp core (a dependency depth of six or seven):
 * Pt = (p0 c^2 + p1 sc + p2 s^2) c^4 + ((p3 c^2 + p4 sc + p5 s^2) s^3 c
 * + p6 s^6). Written as a macro over any lane type T with + and *
 * (double, or a GCC/Clang vector); _OPS takes the lane operations as
 * MUL(a, b), ADD(a, b) and K(constant), for lane APIs without operators
 * (simd/quat4.h's rot_i_d2). Every lane gives the scalar bits (one IEEE
 * operation each, in this order, contraction off). */
#define ROT_I_ATANC_RAT_HOM_OPS(T, MUL, ADD, K, s, c, pt, qt)                          \
    do {                                                                              \
        const double *P_ = rot_i_atanc_rat_P, *Q_ = rot_i_atanc_rat_Q;                \
        T u2_ = MUL(s, s), v2_ = MUL(c, c), uv_ = MUL(s, c);                          \
        T v4_ = MUL(v2_, v2_), u3v_ = MUL(u2_, uv_), u6_ = MUL(MUL(u2_, u2_), u2_);   \
        T pa_ = ADD(ADD(MUL(K(P_[0]), v2_), MUL(K(P_[1]), uv_)), MUL(K(P_[2]), u2_)); \
        T pb_ = ADD(ADD(MUL(K(P_[3]), v2_), MUL(K(P_[4]), uv_)), MUL(K(P_[5]), u2_)); \
        T qa_ = ADD(ADD(MUL(K(Q_[0]), v2_), MUL(K(Q_[1]), uv_)), MUL(K(Q_[2]), u2_)); \
        T qb_ = ADD(ADD(MUL(K(Q_[3]), v2_), MUL(K(Q_[4]), uv_)), MUL(K(Q_[5]), u2_)); \
        (pt) = ADD(MUL(pa_, v4_), ADD(MUL(pb_, u3v_), MUL(K(P_[6]), u6_)));           \
        (qt) = ADD(MUL(qa_, v4_), ADD(MUL(qb_, u3v_), MUL(K(Q_[6]), u6_)));           \
    } while (0)
#define ROT_I_SCALAR_MUL_(a, b) ((a) * (b))
#define ROT_I_SCALAR_ADD_(a, b) ((a) + (b))
#define ROT_I_SCALAR_K_(a) (a)
#define ROT_I_ATANC_RAT_HOM(T, s, c, pt, qt)                                              \
    ROT_I_ATANC_RAT_HOM_OPS(T, ROT_I_SCALAR_MUL_, ROT_I_SCALAR_ADD_, ROT_I_SCALAR_K_, s, c, \
                            pt, qt)

/* The range of the rational Log: |q|^2 in (1/2, 2) and |vec|^2 <= w^2
 * (rotation angle <= pi/2). */
static inline int rot_i_quat_log_rat_ok(double vv, double ww)
{
    double n2 = vv + ww;
    return n2 > 0.5 && n2 < 2.0 && vv <= ww;
}

/* Log of q within rot_i_quat_log_rat_ok: theta/|vec| = (2/w) F(|vec|^2/w^2),
 * F from the rational, f = 2 Pt / (w Qt) with s = |vec|^2, c = w^2: one
 * division, no square root, no libm call, no branch (a negative w flips
 * the factor's sign: q and -q give one log). Relative error a few ulp
 * (the rational's 2.4 ulp and the products); |Log|^2 = f^2 s in *t2. */
static inline rot_vec3 rot_i_quat_log_rat(rot_quat q, double *t2)
{
    double s = q.x * q.x + q.y * q.y + q.z * q.z, c = q.w * q.w;
    double pt, qt;
    ROT_I_ATANC_RAT_HOM(double, s, c, pt, qt);
    double f = (2.0 * pt) / (q.w * qt);
    *t2 = (f * f) * s;
    return rot_i_vec3(q.x * f, q.y * f, q.z * f);
}

/* ---- Matrices ---------------------------------------------------------- */

/* Rotation matrix of a quaternion of any norm whose squared norm is in the
 * safe range [1e-290, 1e290] (unit ones included). The diagonal is
 * (w^2 + x^2 - y^2 - z^2)/|q|^2 etc. and the off-diagonal 2(xy - wz)/|q|^2
 * etc.: no square root, and about half the rounding error of normalising
 * first, with one division (1/|q|^2, multiplied in): measured 1.9 ulp for
 * the matrix and 3.9 ulp for rot_i_rotate through it, against 1.8 and 4.2
 * with a division per diagonal entry and 6 / 10 when normalising first. */
static inline rot_mat3 rot_i_mat3_from_quat_unit(rot_quat q)
{
    double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z, ww = q.w * q.w;
    double n2 = xx + yy + zz + ww, inv = 1.0 / n2, s = 2.0 * inv;
    double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    rot_mat3 r;
    r.m[0][0] = (ww + xx - yy - zz) * inv;
    r.m[1][1] = (ww - xx + yy - zz) * inv;
    r.m[2][2] = (ww - xx - yy + zz) * inv;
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

/* 1/sqrt(1 + e) for |e| <= ROT_I_NEAR_UNIT (the Taylor series
 * 1 - e/2 + 3e^2/8 - 5e^3/16 + ..., alternating with decreasing terms for
 * |e| < 1, so the omitted tail is below (5/16)|e|^3 <= 2.8e-19 at
 * |e| = 2^-20: far under half an ulp of the result, 1.1e-16). For
 * |q|^2 = 1 + e (e = |q|^2 - 1, exact by Sterbenz's lemma) it replaces a
 * sqrt and a division. Branch-free, so loops over many quaternions can
 * use it lane by lane. */
#define ROT_I_NEAR_UNIT 0x1p-20

static inline double rot_i_inv_sqrt_near_unit(double e)
{
    return 1.0 - e * (0.5 - 0.375 * e);
}

/* q / |q| as rot_i_quat_normalize, faster for nearly unit q (the common
 * case in averaging loops and float32 data): with |q|^2 = 1 + e and
 * |e| <= ROT_I_NEAR_UNIT, q rot_i_inv_sqrt_near_unit(e). Otherwise the exact
 * path. Returns 0 for zero or non-finite q (out untouched). */
static inline int rot_i_quat_normalize_near_unit(rot_quat q, rot_quat *out)
{
    double e = rot_i_qdot(q, q) - 1.0;
    if (fabs(e) <= ROT_I_NEAR_UNIT) {
        double inv = rot_i_inv_sqrt_near_unit(e);
        *out = rot_i_quat(q.x * inv, q.y * inv, q.z * inv, q.w * inv);
        return 1;
    }
    return rot_i_quat_normalize(q, out);
}

/* The input rule of rot_slerp, rot_nlerp and their kin: q as given when it
 * is unit to within 8 eps in |q|^2 (so unit inputs keep exact endpoints),
 * otherwise q/|q|. Returns 0 for a zero or non-finite q (out untouched). */
static inline int rot_i_quat_unit_as_given(rot_quat q, rot_quat *out)
{
    if (!rot_i_isfinite_quat(&q))
        return 0;
    if (fabs(rot_i_qdot(q, q) - 1.0) <= 8.0 * DBL_EPSILON) {
        *out = q;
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


/* ---- Rotating a vector -------------------------------------------------
 * R(q) v for any non-zero finite q (not necessarily unit), through the
 * matrix of rot_i_mat3_from_quat_unit: more accurate (3.9 ulp measured by
 * test_accuracy, against 4.2 for v + 2w (u x v) + 2 u x (u x v) on a unit
 * q), with one division and no square root. A zero or non-finite q gives NaN. The one rotate of the library. */
static inline rot_vec3 rot_i_rotate(rot_quat q, rot_vec3 v)
{
    if (!rot_i_sq_safe(rot_i_qdot(q, q)) && !rot_i_quat_rescale(&q))
        return rot_i_vec3(ROT_NAN, ROT_NAN, ROT_NAN);
    rot_mat3 r = rot_i_mat3_from_quat_unit(q);
    return rot_i_mat3_apply(&r, v);
}

/* ---- The canonical sign --------------------------------------------------
 * +1 or -1: the sign of w, and at w = +-0 that of the first non-zero of x,
 * y, z (+1 for the zero quaternion). canon_sign(-q) = -canon_sign(q) for
 * every q (signed zeros included), so a result made canonical does not
 * depend on the sign a sample was stored with. Results documented "with
 * w >= 0" are q * rot_i_canon_sign(q). */
static inline double rot_i_canon_sign(rot_quat q)
{
    if (q.w != 0.0)
        return copysign(1.0, q.w);
    if (q.x != 0.0)
        return copysign(1.0, q.x);
    if (q.y != 0.0)
        return copysign(1.0, q.y);
    return q.z < 0.0 ? -1.0 : 1.0;
}

static inline rot_quat rot_i_quat_canonical(rot_quat q)
{
    double s = rot_i_canon_sign(q);
    return rot_i_quat(s * q.x, s * q.y, s * q.z, s * q.w);
}

/* ---- Slerp on a given arc --------------------------------------------------
 * Shoemake (1985): slerp(a, b; t) = sin((1-t) W)/sin W a + sin(t W)/sin W b
 * on the great arc from unit a to unit b as given (no sign flip), W the
 * angle between them. */

/* The near-antipodal policy, one for the whole library. Without the
 * shortest-path flip, a.b < 0 means the long arc: a rotation by
 * 2 pi - theta about the axis of vec(a^* b) (theta the short distance).
 * When b is within ROT_I_ANTIPODAL_TH rad of -a, that axis is set by the
 * rounding of the tiny vec(a^* b) (and is undefined at b = -a exactly,
 * where the body x axis is taken); values stay finite and on an arc from a
 * to b, but any derivative of the arc with respect to a or b would
 * overflow, so code that differentiates it (the Bezier/squad jets) holds
 * the axis fixed there. |vec(a^* b)| = sin(theta/2) < ROT_I_ANTIPODAL_TH/2
 * is the test, on squares: ROT_I_ANTIPODAL_X. */
#define ROT_I_ANTIPODAL_TH 2e-10
#define ROT_I_ANTIPODAL_X 1e-20

/* Rotation vector of the arc from unit a to unit b without the flip:
 * log(a^* b) when a.b >= 0, else the long arc alpha n with
 * alpha = 2 atan2(|v|, w) in (pi, 2 pi] and n = v/|v| (v = vec(a^* b),
 * normalised scale-safely; the body x axis when v = 0). */
static inline rot_vec3 rot_i_no_flip_step(rot_quat a, rot_quat b)
{
    rot_quat d = rot_i_qmul(rot_i_qconj(a), b);
    if (!(d.w < 0.0))
        return rot_i_quat_log(d);
    rot_vec3 v = rot_i_qvec(d);
    double vn = rot_i_norm3(v);
    double alpha = 2.0 * atan2(vn, d.w);
    if (vn == 0.0)
        return rot_i_vec3(alpha, 0.0, 0.0);
    /* component-wise: 1/vn would overflow for a subnormal vn */
    return rot_i_vec3(alpha * (v.x / vn), alpha * (v.y / vn), alpha * (v.z / vn));
}

/* Exp(t v) for finite t and v of moderate size (|v| <= 2 pi: steps and
 * logs): Exp(t v) bit for bit while every component of t v is below 2^50;
 * beyond (where the phase of the rotation is no longer resolved by t's
 * rounding anyway, or t v overflows) t is reduced modulo Exp's period
 * 4 pi / |v| first, so the result stays a unit quaternion. */
static inline rot_quat rot_i_quat_exp_t(rot_vec3 v, double t)
{
    rot_vec3 w = rot_i_scale(v, t);
    double m = fmax(fabs(w.x), fmax(fabs(w.y), fabs(w.z)));
    if (!(m < 0x1p50)) {
        double th = rot_i_norm3(v);
        if (th > 0.0)
            w = rot_i_scale(v, fmod(t, 4.0 * ROT_PI / th));
    }
    return rot_i_quat_exp(w);
}

/* a Exp(t step), renormalised: the arc for any finite t (extrapolation keeps
 * full accuracy: the error is |t| times the rounding of the step). */
static inline rot_quat rot_i_slerp_exp(rot_quat a, rot_vec3 step, double t)
{
    rot_quat r = rot_i_qmul(a, rot_i_quat_exp_t(step, t));
    rot_quat u = r;
    (void)rot_i_quat_normalize(r, &u);
    return u;
}

/* Slerp of unit a, b along the great arc as given (no flip), finite t.
 * For 0 < t < 1 and W <= pi/2 (always the case after a shortest-path flip)
 * the weights are sinc ratios with W = 2 atan2(|b - a|, |b + a|) (accurate
 * at every angle, unlike acos(a.b); no switch to lerp). Past pi/2 the sine
 * weights would be ill-conditioned (they divide by sin W, which vanishes at
 * the antipode: |q| was off by 2e-6 at 2e-10 rad from it), so there, and
 * outside [0, 1], the arc is a Exp(t step) with rot_i_no_flip_step, which
 * carries the near-antipodal policy and is unit by construction. t = 0 and
 * t = 1 give a and b bit for bit. */
/* rot_i_slerp_arc in two parts, so that callers sampling one arc at many t
 * (the first De Casteljau level of a Bezier segment, squad's two arcs) take
 * its angle once: rot_i_slerp_arc_prepare(a, b) and then
 * rot_i_slerp_arc_at(a, b, &prep, t) give rot_i_slerp_arc(a, b, t) bit for
 * bit. sine: the sine-weights form applies (W <= pi/2); omega = W and
 * s = sinc(W) then. */
typedef struct rot_i_slerp_arc_prep {
    double omega, s;
    int sine;
} rot_i_slerp_arc_prep;

static inline rot_i_slerp_arc_prep rot_i_slerp_arc_prepare(rot_quat a, rot_quat b)
{
    rot_quat d = rot_i_quat(b.x - a.x, b.y - a.y, b.z - a.z, b.w - a.w);
    rot_quat p = rot_i_quat(b.x + a.x, b.y + a.y, b.z + a.z, b.w + a.w);
    double nd2 = rot_i_qdot(d, d), ns2 = rot_i_qdot(p, p);
    rot_i_slerp_arc_prep r = {0.0, 0.0, nd2 <= ns2};
    if (r.sine) {
        r.omega = 2.0 * atan2(sqrt(nd2), sqrt(ns2)); /* <= pi/2 */
        r.s = rot_i_sinc(r.omega);
    }
    return r;
}

static inline rot_quat rot_i_slerp_arc_at(rot_quat a, rot_quat b,
                                          const rot_i_slerp_arc_prep *pr, double t)
{
    if (t == 0.0)
        return a;
    if (t == 1.0)
        return b;
    if (!(t > 0.0 && t < 1.0 && pr->sine))
        return rot_i_slerp_exp(a, rot_i_no_flip_step(a, b), t);
    double omega = pr->omega, s = pr->s;
    double wa = (1.0 - t) * rot_i_sinc((1.0 - t) * omega) / s;
    double wb = t * rot_i_sinc(t * omega) / s;
    return rot_i_quat(wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z,
                      wa * a.w + wb * b.w);
}

static inline rot_quat rot_i_slerp_arc(rot_quat a, rot_quat b, double t)
{
    /* outside (0, 1) _at takes the exp form (or an end) without the angle */
    rot_i_slerp_arc_prep pr = {0.0, 0.0, 0};
    if (t > 0.0 && t < 1.0)
        pr = rot_i_slerp_arc_prepare(a, b);
    return rot_i_slerp_arc_at(a, b, &pr, t);
}

/* The one no-flip slerp: rot_i_slerp_arc. (Named for its callers.) */
static inline rot_quat rot_i_slerp_no_flip(rot_quat a, rot_quat b, double t)
{
    return rot_i_slerp_arc(a, b, t);
}

/* ---- Slerp weights of nearby rotations ---------------------------------
 * For unit a, b at 4-D angle W (b on a's side, a.b > 0) the slerp weights
 *   w_a = sin((1 - t) W)/sin W,  w_b = sin(t W)/sin W,
 * as series in m = |b - a|^2 = 4 sin^2(W/2): Gauss' hypergeometric
 * function at s = sin^2(W/2) (Abramowitz & Stegun 15.1.16 with a = 1 + t,
 * z = W/2),
 *   sin(t W)/sin W = t F(1 + t, 1 - t; 3/2; s) = t sum_k c_k(t) s^k
 *                  = sum_k d_k(t) m^k,
 *   c_k = (1 + t)_k (1 - t)_k / ((3/2)_k k!),  d_k = t c_k / 4^k,
 *   d_0 = t,  d_(k+1) = d_k ((k+1)^2 - t^2) / ((k+1) (4k + 6)),
 * and w_a the same with 1 - t. The coefficients are exact functions of t
 * (no fit) and positive for 0 <= t <= 1, so no term cancels, and the ratio
 * of consecutive terms of F is below s: the sum to k = 7 misses less than
 * c_8 s^8/(1 - s) of F (c_8(t) <= c_8(0) = 8!/(3/2)_8 = 0.2995), below
 * 4.2e-18 relative for m <= ROT_I_SLERP_NEAR_M = 1/32 (a rotation angle
 * 4 asin(sqrt(m)/2) of 0.354 rad, 20.3 degrees; mpmath gives 4.17e-18 as
 * the largest truncation over t). Eight terms by Estrin's scheme: a
 * dependency depth of three multiply-adds in m after m^2, no square root,
 * no division, no libm call, so a recurrence of slerps between close
 * rotations (the exponential smoother) waits for less than half the
 * latency of the general slerp; the coefficients depend on t alone and
 * are computed beside the recurrence. t = 0 gives exactly (1, 0) and
 * t = 1 exactly (0, 1). For 0 <= m <= ROT_I_SLERP_NEAR_M and
 * 0 <= t <= 1; test_smooth_exp checks it against mpmath and a long-double
 * transcription (within 1.5 eps relative, measured). */
#define ROT_I_SLERP_NEAR_M 0.03125

static inline void rot_i_slerp_near_weights(double m, double t, double *wa, double *wb)
{
    double u = 1.0 - t, tt = t * t, uu = u * u;
    double b0 = t, b1 = b0 * ((1.0 - tt) * (1.0 / 6.0)), b2 = b1 * ((4.0 - tt) * (1.0 / 20.0)),
           b3 = b2 * ((9.0 - tt) * (1.0 / 42.0)), b4 = b3 * ((16.0 - tt) * (1.0 / 72.0)),
           b5 = b4 * ((25.0 - tt) * (1.0 / 110.0)), b6 = b5 * ((36.0 - tt) * (1.0 / 156.0)),
           b7 = b6 * ((49.0 - tt) * (1.0 / 210.0));
    double a0 = u, a1 = a0 * ((1.0 - uu) * (1.0 / 6.0)), a2 = a1 * ((4.0 - uu) * (1.0 / 20.0)),
           a3 = a2 * ((9.0 - uu) * (1.0 / 42.0)), a4 = a3 * ((16.0 - uu) * (1.0 / 72.0)),
           a5 = a4 * ((25.0 - uu) * (1.0 / 110.0)), a6 = a5 * ((36.0 - uu) * (1.0 / 156.0)),
           a7 = a6 * ((49.0 - uu) * (1.0 / 210.0));
    double m2 = m * m, m4 = m2 * m2;
    *wb = ((b0 + b1 * m) + (b2 + b3 * m) * m2) + ((b4 + b5 * m) + (b6 + b7 * m) * m2) * m4;
    *wa = ((a0 + a1 * m) + (a2 + a3 * m) * m2) + ((a4 + a5 * m) + (a6 + a7 * m) * m2) * m4;
}

#endif /* ROTKIT_NUMERICS_H */
