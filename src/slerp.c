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
    slerp_impl(a, b, t, 1, out);
}

void rot_slerp_no_flip(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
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
        slerp_impl(&a[i], &b[i], t[i], 1, &out[i]);
    return ROT_OK;
}
