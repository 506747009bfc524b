/*
 * rotation_tools.c -- small rotation tools: the rotation between two
 * directions, q^t, swing-twist, nlerp, uniform random rotations (Shoemake
 * 1992) and the integration of body angular rates (exact for a constant
 * rate; the fourth-order Magnus rule for rates sampled at the ends).
 * Every primitive comes from numerics.h (Exp, Log, products, norms).
 */
#include "internal.h"

/* v / |v| at any scale: rescaled by the power of two that brings its
 * largest component into [0.5, 1) (exact, subnormals included), then
 * divided by its norm. Returns 0 for a zero or non-finite v (out
 * untouched). */
static int tools_unit3(rot_vec3 v, rot_vec3 *out)
{
    if (!rot_i_isfinite_vec3(&v))
        return 0;
    double m = fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
    if (!(m > 0.0))
        return 0;
    int e;
    (void)frexp(m, &e);
    v = rot_i_vec3(ldexp(v.x, -e), ldexp(v.y, -e), ldexp(v.z, -e));
    double n = sqrt(rot_i_dot3(v, v)); /* in [0.5, sqrt 3] */
    *out = rot_i_vec3(v.x / n, v.y / n, v.z / n);
    return 1;
}

/* ---- rotation between two directions ----------------------------------
 * For unit f, g the shortest rotation is (f x g, 1 + f.g) / |.|
 * (|(f x g, 1 + f.g)|^2 = 2 (1 + f.g) = |f + g|^2). Written with d = g - f
 * and h = g + f, both differences of nearly equal numbers where they
 * matter, so formed exactly by Sterbenz' lemma when f and g are close (d)
 * or nearly opposite (h):
 *   theta <= pi/2 (|d| <= |h|): f x g = f x d,  1 + f.g = 2 - |d|^2/2;
 *   theta >  pi/2:              f x g = f x h,  1 + f.g = |h|^2/2,
 * and in the second case the common factor |h| is divided out first,
 * (f x h/|h|, |h|/2), so nothing underflows when h is tiny. */
rot_status rot_quat_from_two_vectors(const rot_vec3 *from, const rot_vec3 *to, rot_quat *out)
{
    if (!from || !to || !out)
        return ROT_EINVAL;
    rot_vec3 f, g;
    if (!tools_unit3(*from, &f) || !tools_unit3(*to, &g))
        return ROT_EDOM;
    rot_vec3 d = rot_i_sub(g, f), h = rot_i_add(g, f);
    double dd = rot_i_dot3(d, d), hh = rot_i_dot3(h, h);
    rot_quat r;
    if (dd <= hh) {
        rot_vec3 c = rot_i_cross(f, d);
        r = rot_i_quat(c.x, c.y, c.z, 2.0 - 0.5 * dd); /* w in [1, 2] */
    } else {
        rot_vec3 hu;
        if (!tools_unit3(h, &hu)) {
            /* exactly antiparallel: pi about f x e_k, e_k the axis of f's
             * smallest component (the first on ties) */
            double ax = fabs(f.x), ay = fabs(f.y), az = fabs(f.z);
            rot_vec3 e = ax <= ay && ax <= az ? rot_i_vec3(1.0, 0.0, 0.0)
                         : ay <= az           ? rot_i_vec3(0.0, 1.0, 0.0)
                                              : rot_i_vec3(0.0, 0.0, 1.0);
            rot_vec3 n;
            /* |f x e_k| >= sqrt(2/3): never zero for a unit f */
            (void)tools_unit3(rot_i_cross(f, e), &n);
            *out = rot_i_quat(n.x, n.y, n.z, 0.0);
            return ROT_OK;
        }
        rot_vec3 c = rot_i_cross(f, hu);
        r = rot_i_quat(c.x, c.y, c.z, 0.5 * rot_i_norm3(h)); /* |h| scale-safe */
    }
    rot_quat u = r;
    (void)rot_i_quat_normalize(r, &u); /* |r| >= 1 or r = (unit, tiny) */
    *out = u;
    return ROT_OK;
}

/* ---- power ---------------------------------------------------------------- */

void rot_quat_pow(const rot_quat *q, double t, rot_quat *out)
{
    if (!q || !out)
        return;
    rot_quat a = *q;
    if (!isfinite(t) || !rot_i_isfinite_quat(&a) ||
        (a.x == 0.0 && a.y == 0.0 && a.z == 0.0 && a.w == 0.0)) {
        *out = rot_i_quat(ROT_NAN, ROT_NAN, ROT_NAN, ROT_NAN);
        return;
    }
    if (t == 0.0) {
        *out = rot_i_quat(0.0, 0.0, 0.0, 1.0);
        return;
    }
    /* Log: |phi| in [0, pi], sign-invariant except at w == 0, where it
     * follows vec(q) (the tie is not flipped, as rot_slerp's). */
    rot_vec3 phi = rot_i_quat_log(a);
    *out = rot_i_quat_exp_t(phi, t);
}

/* ---- swing-twist ------------------------------------------------------------
 * Dobrowolski (2015), "Swing-twist decomposition in Clifford algebra"
 * (arXiv:1506.05481): the twist is the projection of q's vector part on
 * the axis, with q's scalar, normalised; swing = q twist^*. */
rot_status rot_quat_swing_twist(const rot_quat *q, const rot_vec3 *axis, rot_quat *swing,
                                rot_quat *twist)
{
    if (!q || !axis || (!swing && !twist))
        return ROT_EINVAL;
    rot_quat a;
    rot_vec3 u;
    if (!rot_i_quat_normalize(*q, &a) || !tools_unit3(*axis, &u))
        return ROT_EDOM;
    double p = rot_i_dot3(rot_i_qvec(a), u);
    rot_quat tw = rot_i_quat(p * u.x, p * u.y, p * u.z, a.w), tn;
    rot_quat sw;
    if (!rot_i_quat_normalize(tw, &tn)) {
        /* p == 0 and w == 0: a half turn about an axis perpendicular to u */
        tn = rot_i_quat(0.0, 0.0, 0.0, 1.0);
        sw = a;
    } else {
        sw = rot_i_qmul(a, rot_i_qconj(tn));
    }
    if (swing)
        *swing = sw;
    if (twist)
        *twist = tn;
    return ROT_OK;
}

/* ---- nlerp ------------------------------------------------------------------ */

void rot_nlerp(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    if (!a || !b || !out)
        return;
    rot_quat qa, qb;
    if (!isfinite(t) || !rot_i_quat_unit_as_given(*a, &qa) || !rot_i_quat_unit_as_given(*b, &qb)) {
        *out = rot_i_quat(ROT_NAN, ROT_NAN, ROT_NAN, ROT_NAN);
        return;
    }
    if (rot_i_qdot(qa, qb) < 0.0) /* tie at a.b == 0: keep b */
        qb = rot_i_qneg(qb);
    if (t == 0.0 || (qa.x == qb.x && qa.y == qb.y && qa.z == qb.z && qa.w == qb.w)) {
        *out = qa; /* and a = b gives a for every t */
        return;
    }
    if (t == 1.0) {
        *out = qb;
        return;
    }
    rot_quat r;
    if (t > 0.0 && t < 1.0) {
        double wa = 1.0 - t, wb = t;
        r = rot_i_quat(wa * qa.x + wb * qb.x, wa * qa.y + wb * qb.y, wa * qa.z + wb * qb.z,
                       wa * qa.w + wb * qb.w);
    } else {
        /* Outside [0, 1]: a + t (b - a), as a/|t| + sign(t) (b - a) for
         * |t| > 1 (only the direction matters; nothing overflows). The
         * difference is formed first so that a = b gives a exactly for
         * every t (the weights 1 - t and t would cancel with rounding). */
        rot_quat d = rot_i_quat(qb.x - qa.x, qb.y - qa.y, qb.z - qa.z, qb.w - qa.w);
        double ia = fabs(t) > 1.0 ? 1.0 / fabs(t) : 1.0;
        double s = fabs(t) > 1.0 ? copysign(1.0, t) : t;
        r = rot_i_quat(ia * qa.x + s * d.x, ia * qa.y + s * d.y, ia * qa.z + s * d.z,
                       ia * qa.w + s * d.w);
    }
    /* |r| > 0: inside [0, 1] |r|^2 = wa^2 + wb^2 + 2 wa wb a.b with a.b >= 0
     * and the larger weight at least 1/2; outside, r is a + t (b - a) scaled
     * by 1/max(1, |t|), zero only if b - a and a are parallel, i.e. a = b
     * (handled above). */
    rot_quat o = r;
    (void)rot_i_quat_normalize(r, &o);
    *out = o;
}

/* ---- uniform random rotation ----------------------------------------------
 * Shoemake (1992), Graphics Gems III, "Uniform random rotations":
 * (sqrt(1 - u1) sin 2 pi u2, sqrt(1 - u1) cos 2 pi u2, sqrt(u1) sin 2 pi u3,
 *  sqrt(u1) cos 2 pi u3). Angles 2 pi u for u >= 1/2 are taken as
 * 2 pi (u - 1) (u - 1 is exact there), so the argument of sin and cos is
 * in [-pi, pi). */
static void tools_sincos_turn(double u, double *s, double *c)
{
    if (u >= 0.5)
        u -= 1.0;
    double a = 2.0 * ROT_PI * u;
    *s = sin(a);
    *c = cos(a);
}

rot_status rot_quat_random(double u1, double u2, double u3, rot_quat *out)
{
    if (!out)
        return ROT_EINVAL;
    if (!(u1 >= 0.0 && u1 <= 1.0 && u2 >= 0.0 && u2 <= 1.0 && u3 >= 0.0 && u3 <= 1.0))
        return ROT_EDOM;
    double r1 = sqrt(1.0 - u1), r2 = sqrt(u1), s1, c1, s2, c2;
    tools_sincos_turn(u2, &s1, &c1);
    tools_sincos_turn(u3, &s2, &c2);
    *out = rot_i_quat(r1 * s1, r1 * c1, r2 * s2, r2 * c2);
    return ROT_OK;
}

/* ---- integration of body rates ---------------------------------------------
 * dq/dt = q (omega, 0)/2. Constant omega: q(dt) = q Exp(omega dt).
 * End samples: the Magnus rule (see rotkit.h for the derivation and the
 * sign of the commutator term in the body frame). */
static rot_status tools_step(const rot_quat *q, rot_vec3 phi, rot_quat *out)
{
    rot_quat a;
    if (!rot_i_quat_normalize_near_unit(*q, &a))
        return ROT_EDOM;
    if (!rot_i_isfinite_vec3(&phi))
        return ROT_ERANGE;
    rot_quat r = rot_i_qmul(a, rot_i_quat_exp(phi)), u = r;
    (void)rot_i_quat_normalize(r, &u);
    *out = u;
    return ROT_OK;
}

rot_status rot_quat_integrate(const rot_quat *q, const rot_vec3 *omega, double dt, rot_quat *out)
{
    if (!q || !omega || !out)
        return ROT_EINVAL;
    if (!rot_i_isfinite_quat(q) || !rot_i_isfinite_vec3(omega) || !isfinite(dt))
        return ROT_EDOM;
    return tools_step(q, rot_i_scale(*omega, dt), out);
}

rot_status rot_quat_integrate2(const rot_quat *q, const rot_vec3 *omega0, const rot_vec3 *omega1,
                               double dt, rot_quat *out)
{
    if (!q || !omega0 || !omega1 || !out)
        return ROT_EINVAL;
    if (!rot_i_isfinite_quat(q) || !rot_i_isfinite_vec3(omega0) ||
        !rot_i_isfinite_vec3(omega1) || !isfinite(dt))
        return ROT_EDOM;
    rot_vec3 w0 = *omega0, w1 = *omega1;
    /* dt (w0 + w1)/2 as dt w0/2 + dt w1/2 (no overflow of w0 + w1), plus
     * dt^2/12 (w0 x w1) as (dt w0/2) x (dt w1/2) / 3: the same value, with
     * each factor of the cross product already scaled by dt */
    rot_vec3 a0 = rot_i_scale(w0, 0.5 * dt), a1 = rot_i_scale(w1, 0.5 * dt);
    rot_vec3 phi = rot_i_add(rot_i_add(a0, a1), rot_i_scale(rot_i_cross(a0, a1), 1.0 / 3.0));
    if (w0.x == w1.x && w0.y == w1.y && w0.z == w1.z)
        phi = rot_i_scale(w0, dt); /* constant rate: rot_quat_integrate exactly */
    return tools_step(q, phi, out);
}
