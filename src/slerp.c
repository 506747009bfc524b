/*
 * slerp.c -- spherical linear interpolation of rotations: quaternion,
 * matrix and batch forms, with and without the shortest-path flip.
 *
 * Reference: K. Shoemake, "Animating rotation with quaternion curves",
 * SIGGRAPH 1985, eq. for Slerp(q1, q2; u) = sin((1-u)Omega)/sin(Omega) q1 +
 * sin(u Omega)/sin(Omega) q2.
 *
 * Accuracy notes. The half angle Omega between unit a and b is taken as
 * 2 atan2(|b - a|, |b + a|) (|b - a| = 2 sin(Omega/2), |b + a| =
 * 2 cos(Omega/2)), which is accurate at every angle, unlike acos(a.b) near 0
 * and pi. The weights are written as sinc ratios,
 *   w_a = (1-t) sinc((1-t) Omega) / sinc(Omega),
 *   w_b = t sinc(t Omega) / sinc(Omega),
 * which are exact at Omega = 0 and need no switch to lerp (rot_i_sinc is
 * accurate to about an ulp everywhere). With the shortest-path flip Omega is
 * at most pi/2, where sinc >= 2/pi, so nothing is ill-conditioned. At t = 0
 * the ratio sinc(Omega)/sinc(Omega) is exactly 1 and w_b exactly 0, so the
 * endpoints are reproduced bit for bit.
 */
#include "internal.h"

/* Use q as given when it is unit to within 8 eps in |q|^2 (so unit inputs
 * keep exact endpoints), otherwise normalise it. Returns 0 for a zero or
 * non-finite q. */
static int slerp_unit(rot_quat q, rot_quat *out)
{
    if (!rot_i_isfinite_quat(&q))
        return 0;
    double s = rot_i_qdot(q, q);
    if (fabs(s - 1.0) <= 8.0 * DBL_EPSILON) {
        *out = q;
        return 1;
    }
    return rot_i_quat_normalize(q, out);
}

static rot_quat quat_axpby(double wa, rot_quat a, double wb, rot_quat b)
{
    return rot_i_quat(wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z,
                      wa * a.w + wb * b.w);
}

static double norm4(rot_quat q)
{
    return sqrt(rot_i_qdot(q, q));
}

/* Slerp of unit a, b (already sign-chosen) at finite t. */
static rot_quat slerp_unit_core(rot_quat a, rot_quat b, double t)
{
    if (!(t >= 0.0 && t <= 1.0)) {
        /* Extrapolation: a exp(t log(a^* b)) keeps full accuracy for any t
         * (the sinc-ratio weights would cancel when |t| is large). */
        rot_vec3 phi = rot_i_quat_log(rot_i_qmul(rot_i_qconj(a), b));
        /* rot_i_quat_log returns the rotation vector of the SHORTER arc of
         * a^* b; when a.b < 0 (no-flip variant) the arc to follow is the
         * long one: phi - 2 pi phi/|phi|. */
        if (rot_i_qdot(a, b) < 0.0) {
            double th = rot_i_norm3(phi);
            phi = rot_i_scale(phi, (th - 2.0 * ROT_PI) / th);
        }
        rot_quat r = rot_i_qmul(a, rot_i_quat_exp(rot_i_scale(phi, t)));
        rot_quat u = r;
        (void)rot_i_quat_normalize(r, &u);
        return u;
    }
    double nd = norm4(rot_i_quat(b.x - a.x, b.y - a.y, b.z - a.z, b.w - a.w));
    double ns = norm4(rot_i_quat(b.x + a.x, b.y + a.y, b.z + a.z, b.w + a.w));
    double omega = 2.0 * atan2(nd, ns);
    double wa, wb;
    if (omega <= 0.5 * ROT_PI) {
        double s = rot_i_sinc(omega);
        wa = (1.0 - t) * rot_i_sinc((1.0 - t) * omega) / s;
        wb = t * rot_i_sinc(t * omega) / s;
    } else if (t == 0.0) {
        wa = 1.0;
        wb = 0.0;
    } else if (t == 1.0) {
        wa = 0.0;
        wb = 1.0;
    } else {
        /* Only without the flip: sin(Omega) = 2 sin(Omega/2) cos(Omega/2) =
         * nd ns / 2 keeps its relative accuracy as Omega -> pi, where
         * sin(fl(Omega)) would not. */
        double s = 0.5 * nd * ns;
        wa = sin((1.0 - t) * omega) / s;
        wb = sin(t * omega) / s;
    }
    return quat_axpby(wa, a, wb, b);
}

/* ---- Fast path (shortest path, unit inputs, 0 < t < 1) -----------------
 *
 * The same weights without libm calls. With nd = |b - a| = 2 sin(Omega/2)
 * and ns = |b + a| = 2 cos(Omega/2):
 *   tan(Omega/4) = nd/(2 + ns), so Omega = 4 sqrt(y4) F(y4) with
 *     y4 = nd^2/(2 + ns)^2 in [0, tan^2(pi/8)] and F(y) = atan(sqrt y)/sqrt y;
 *   sin(Omega) = nd ns / 2, hence Omega/sin(Omega) = 8 F(y4)/((2 + ns) ns),
 *     finite at Omega = 0;
 *   w_b = sin(t Omega)/sin(Omega) = t S(t^2 Omega^2) Omega/sin(Omega),
 *   w_a = (1 - t) S((1 - t)^2 Omega^2) Omega/sin(Omega),
 *     with S(z) = sin(sqrt z)/sqrt z and Omega^2 = 16 y4 F^2.
 * One sqrt, one division, three polynomials, no cancellation (all terms
 * positive). F and S were fitted by mpmath.chebyfit (50 digits) on
 * [0, tan^2(pi/8)] and [0, (pi/2)^2]; their approximation errors (1.3e-18
 * and 2.1e-19 relative) are far under an ulp, so the result agrees with the
 * libm formulation to rounding. A final Newton step on 1/|q| makes the
 * norm 1 within an ulp. No threshold anywhere: only squared or smooth
 * quantities enter. */
static const double slerp_F[12] = {
    -0.017805397205419446, 0.03796525745386593,  -0.05035102456601552, 0.05846878297330872,
    -0.06662951813629191,  0.07692045330902225,  -0.09090896809064027, 0.11111110744919658,
    -0.14285714279250245,  0.19999999999940893,  -0.3333333333333312,  1.0,
};
static const double slerp_S[9] = {
    2.7215660921125597e-15, -7.643025738964345e-13, 1.6058940847832492e-10,
    -2.505210688997513e-08, 2.7557319211223257e-06, -0.00019841269841208638,
    0.008333333333333186,   -0.16666666666666666,   1.0,
};
/* Estrin's scheme (pairs, then powers z^2, z^4, z^8): a dependency depth of
 * four or five multiply-adds instead of Horner's nine or eleven, so the
 * polynomials overlap in the pipeline. Coefficients from the highest power
 * down. */
static inline double slerp_poly_S(double z)
{
    const double *c = slerp_S;
    double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    double e0 = c[8] + c[7] * z, e1 = c[6] + c[5] * z, e2 = c[4] + c[3] * z,
           e3 = c[2] + c[1] * z;
    double f0 = e0 + e1 * z2, f1 = e2 + e3 * z2;
    return (f0 + f1 * z4) + c[0] * z8;
}

static inline double slerp_poly_F(double y)
{
    const double *c = slerp_F;
    double y2 = y * y, y4 = y2 * y2, y8 = y4 * y4;
    double e0 = c[11] + c[10] * y, e1 = c[9] + c[8] * y, e2 = c[7] + c[6] * y,
           e3 = c[5] + c[4] * y, e4 = c[3] + c[2] * y, e5 = c[1] + c[0] * y;
    double f0 = e0 + e1 * y2, f1 = e2 + e3 * y2, f2 = e4 + e5 * y2;
    return (f0 + f1 * y4) + f2 * y8;
}

/* Returns 1 and writes *out when the fast path applies: both inputs unit to
 * within 8 eps in |q|^2 and 0 < t < 1 (NaN fails every comparison and goes
 * to the general path, as do the endpoints, which are returned exactly). */
static inline int slerp_fast(const rot_quat *pa, const rot_quat *pb, double t, rot_quat *out)
{
    rot_quat a = *pa, b = *pb;
    double sa = rot_i_qdot(a, a), sb = rot_i_qdot(b, b);
    if (!(fabs(sa - 1.0) <= 8.0 * DBL_EPSILON && fabs(sb - 1.0) <= 8.0 * DBL_EPSILON &&
          t > 0.0 && t < 1.0))
        return 0;
    double sg = rot_i_qdot(a, b) < 0.0 ? -1.0 : 1.0; /* tie at 0: keep b */
    b = rot_i_quat(sg * b.x, sg * b.y, sg * b.z, sg * b.w);
    double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z, dw = b.w - a.w;
    double px = b.x + a.x, py = b.y + a.y, pz = b.z + a.z, pw = b.w + a.w;
    double nd2 = dx * dx + dy * dy + dz * dz + dw * dw;
    double ns2 = px * px + py * py + pz * pz + pw * pw;
    double ns = sqrt(ns2), g = 2.0 + ns;
    double r = 1.0 / (g * ns);     /* 1/((2 + ns) ns) */
    double gi = r * ns;            /* 1/(2 + ns) */
    double y4 = nd2 * gi * gi;     /* tan^2(Omega/4) */
    double f = slerp_poly_F(y4);
    double om2 = 16.0 * y4 * f * f, k8 = 8.0 * f * r; /* Omega^2, Omega/sin(Omega) */
    double u = 1.0 - t;
    double wb = t * slerp_poly_S(t * t * om2) * k8;
    double wa = u * slerp_poly_S(u * u * om2) * k8;
    rot_quat o = quat_axpby(wa, a, wb, b);
    /* |o|^2 = 1 + d with |d| of a few eps: one Newton step for 1/|o|,
     * (3 - |o|^2)/2, brings the norm to 1 within an ulp without a sqrt. */
    double k = 0.5 * (3.0 - rot_i_qdot(o, o));
    *out = rot_i_quat(o.x * k, o.y * k, o.z * k, o.w * k);
    return 1;
}

static void slerp_impl(const rot_quat *pa, const rot_quat *pb, double t, int shortest,
                       rot_quat *out)
{
    rot_quat a, b;
    if (!isfinite(t) || !slerp_unit(*pa, &a) || !slerp_unit(*pb, &b)) {
        *out = rot_i_quat(ROT_NAN, ROT_NAN, ROT_NAN, ROT_NAN);
        return;
    }
    double d = rot_i_qdot(a, b);
    if (shortest && d < 0.0) /* tie-break at d == 0: keep b */
        b = rot_i_qneg(b);
    if (!shortest && rot_i_qdot(rot_i_quat(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w),
                                rot_i_quat(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w)) == 0.0) {
        /* b == -a exactly: the full turn about the body x axis. */
        if (t == 1.0) {
            *out = b;
            return;
        }
        double h = ROT_PI * t;
        *out = rot_i_qmul(a, rot_i_quat(sin(h), 0.0, 0.0, cos(h)));
        return;
    }
    *out = slerp_unit_core(a, b, t);
}

void rot_slerp(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    if (!a || !b || !out)
        return;
    if (!slerp_fast(a, b, t, out))
        slerp_impl(a, b, t, 1, out);
}

void rot_slerp_no_flip(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    if (!a || !b || !out)
        return;
    slerp_impl(a, b, t, 0, out);
}

rot_status rot_slerp_mat3(const rot_mat3 *r1, const rot_mat3 *r2, double t, rot_mat3 *out)
{
    if (!r1 || !r2 || !out)
        return ROT_EINVAL;
    if (!isfinite(t))
        return ROT_EDOM;
    rot_quat a, b, q;
    rot_status st = rot_quat_from_mat3(r1, &a);
    if (st != ROT_OK)
        return st;
    st = rot_quat_from_mat3(r2, &b);
    if (st != ROT_OK)
        return st;
    if (!slerp_fast(&a, &b, t, &q))
        slerp_impl(&a, &b, t, 1, &q);
    *out = rot_i_mat3_from_quat_unit(q);
    return ROT_OK;
}

rot_status rot_slerp_n(const rot_quat *a, const rot_quat *b, const double *t, size_t n,
                       rot_quat *out)
{
    if (n == 0)
        return ROT_OK;
    if (!a || !b || !t || !out || !rot_i_size_ok(n, sizeof(rot_quat)))
        return ROT_EINVAL;
    for (size_t i = 0; i < n; i++)
        if (!slerp_fast(&a[i], &b[i], t[i], &out[i]))
            slerp_impl(&a[i], &b[i], t[i], 1, &out[i]);
    return ROT_OK;
}
