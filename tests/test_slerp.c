/* test_slerp.c -- rot_slerp and its variants.
 *
 * Independent references: rotations about one fixed axis, where
 * slerp(Exp(a n), Exp(b n), t) = Exp((a + t (b - a)) n) is a closed form
 * evaluated here with cos/sin of the half angle; the geodesic property
 * (angle from a grows linearly in t); and the failure modes of other
 * libraries named in the issue (cglm's lerp fallback on nearly antipodal
 * inputs, nlerp above dot 0.9995), re-implemented here as the thing not to
 * do. */
#include "testutil.h"
#include "testutil_case.h"

#include <float.h>

#include "internal.h"

/* |q| of a slerp is 1 to within 3 ulps (measured worst case 2.5 ulps over
 * 2e5 random pairs). */
#define NORM_TOL (3.0 * DBL_EPSILON)

static rot_quat axis_quat(rot_vec3 n, double angle) /* n unit */
{
    double s = sin(0.5 * angle), c = cos(0.5 * angle);
    rot_quat q = {s * n.x, s * n.y, s * n.z, c};
    return q;
}

static rot_quat neg(rot_quat q)
{
    rot_quat r = {-q.x, -q.y, -q.z, -q.w};
    return r;
}

static rot_vec3 unit_vec(t_rng *r)
{
    rot_vec3 v = {t_rng_normal(r), t_rng_normal(r), t_rng_normal(r)};
    double n = t_vnorm(&v);
    v.x /= n;
    v.y /= n;
    v.z /= n;
    return v;
}

/* Exact endpoints: t = 0 gives a, t = 1 gives b or -b, bit for bit. */
START_TEST(test_endpoints_exact)
{
    t_rng r = {1};
    for (int i = 0; i < 2000; i++) {
        rot_quat a = t_rng_quat(&r), b = t_rng_quat(&r), o;
        if (i % 7 == 0) { /* close pairs too */
            rot_vec3 n = unit_vec(&r);
            rot_quat d = axis_quat(n, pow(10.0, -1 - 15 * t_rng_uniform(&r))), bb;
            rot_quat_mul(&a, &d, &bb);
            b = bb;
            rot_quat_normalize(&b, &b);
        }
        rot_slerp(&a, &b, 0.0, &o);
        ck_assert(memcmp(&o, &a, sizeof o) == 0);
        rot_slerp(&a, &b, 1.0, &o);
        rot_quat nb = rot_quat_dot(&a, &b) < 0 ? neg(b) : b;
        ck_assert(memcmp(&o, &nb, sizeof o) == 0);
        rot_slerp_no_flip(&a, &b, 0.0, &o);
        ck_assert(memcmp(&o, &a, sizeof o) == 0);
        rot_slerp_no_flip(&a, &b, 1.0, &o);
        ck_assert(memcmp(&o, &b, sizeof o) == 0);
    }
}
END_TEST

/* One fixed axis: the closed form, for steps up to pi, t in [-3, 4]
 * (extrapolation included), to a few ulps. */
START_TEST(test_single_axis_closed_form)
{
    t_rng r = {2};
    double worst = 0.0;
    for (int i = 0; i < 3000; i++) {
        rot_vec3 n = unit_vec(&r);
        double a0 = (2 * t_rng_uniform(&r) - 1) * 3.0;
        double d = (2 * t_rng_uniform(&r) - 1) * T_PI * (i % 3 ? 1.0 : pow(10.0, -12 * t_rng_uniform(&r)));
        double t = -3.0 + 7.0 * t_rng_uniform(&r);
        if (i % 5 == 0)
            t = t_rng_uniform(&r);
        rot_quat a = axis_quat(n, a0), b = axis_quat(n, a0 + d), o;
        if (i % 2)
            b = neg(b); /* sign of b does not matter */
        rot_slerp(&a, &b, t, &o);
        rot_quat ref = axis_quat(n, a0 + t * d);
        double e = t_quat_diff(&o, &ref);
        worst = fmax(worst, e);
        ck_assert_msg(e <= 2e-15 * fmax(1.0, fabs(t)), "err %g at t %g d %g", e, t, d);
        ck_assert(fabs(rot_quat_norm(&o) - 1.0) <= NORM_TOL * fmax(1.0, fabs(t)));
    }
}
END_TEST

/* Geodesic at constant rate: distance(a, slerp(t)) = t distance(a, b) and
 * distance(slerp(t), b) = (1 - t) distance(a, b), for t in [0, 1]. */
START_TEST(test_constant_rate)
{
    t_rng r = {3};
    for (int i = 0; i < 2000; i++) {
        rot_quat a = t_rng_quat(&r), b = t_rng_quat(&r), o;
        double t = t_rng_uniform(&r), th = rot_quat_distance(&a, &b);
        rot_slerp(&a, &b, t, &o);
        ck_assert(fabs(rot_quat_distance(&a, &o) - t * th) <= 4e-15);
        ck_assert(fabs(rot_quat_distance(&o, &b) - (1 - t) * th) <= 4e-15);
        ck_assert(fabs(rot_quat_norm(&o) - 1.0) <= NORM_TOL);
    }
}
END_TEST

/* Engines that switch to nlerp above a.b = 0.9995 (half angle < 0.0316)
 * lose about 1e-6 rad in the middle and their angular rate jumps at the
 * switch. rot_slerp: ulp accuracy and a rate that is the same on both sides
 * of that dot product. */
static rot_quat nlerp(rot_quat a, rot_quat b, double t)
{
    rot_quat o = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z),
                  a.w + t * (b.w - a.w)};
    rot_quat_normalize(&o, &o);
    return o;
}

START_TEST(test_no_nlerp_threshold)
{
    rot_vec3 n = {0.36, 0.48, 0.8};
    /* rotation angles with a.b just above and below 0.9995 */
    double om = acos(0.9995); /* half angle at the switch */
    double worst_nlerp = 0.0;
    double rate[2];
    for (int side = 0; side < 2; side++) {
        double ang = 2.0 * om * (side ? 0.999 : 1.001);
        rot_quat a = axis_quat(n, 0.3), b = axis_quat(n, 0.3 + ang), o;
        double t = 0.5;
        rot_slerp(&a, &b, t, &o);
        rot_quat ref = axis_quat(n, 0.3 + t * ang);
        ck_assert_msg(rot_quat_distance(&o, &ref) <= 1e-15, "slerp err %g",
                      rot_quat_distance(&o, &ref));
        rot_quat nl = nlerp(a, b, 0.25);
        rot_quat ref2 = axis_quat(n, 0.3 + 0.25 * ang);
        worst_nlerp = fmax(worst_nlerp, rot_quat_distance(&nl, &ref2));
        /* rate at t = 0 by a one-sided difference, relative to the angle */
        rot_quat o1;
        rot_slerp(&a, &b, 1e-3, &o1);
        rate[side] = rot_quat_distance(&a, &o1) / 1e-3 / ang;
    }
    ck_assert_msg(worst_nlerp > 1e-7, "the nlerp reference should be visibly off (%g)",
                  worst_nlerp);
    ck_assert_msg(fabs(rate[0] - 1.0) <= 1e-12 && fabs(rate[1] - 1.0) <= 1e-12, "rates %.17g %.17g",
                  rate[0], rate[1]);
    /* and the nlerp rate at the ends differs from the slerp rate by ~ ang^2/12 */
}
END_TEST

/* cglm: for un-negated inputs with a.b ~ -1 its sin(theta) < 0.001 branch
 * lerps between a and b, which nearly cancel (output norm ~ 3e-4). rot_slerp
 * flips first, so nearly antipodal quaternions are nearly the SAME rotation
 * and the output is unit and between them. */
START_TEST(test_nearly_antipodal_inputs)
{
    t_rng r = {4};
    for (int i = 0; i < 500; i++) {
        rot_quat a = t_rng_quat(&r), d = axis_quat(unit_vec(&r), 6e-4 * t_rng_uniform(&r)), b;
        rot_quat_mul(&a, &d, &b);
        b = neg(b); /* a.b ~ -1 */
        double th = rot_quat_distance(&a, &b);
        for (int k = 0; k <= 10; k++) {
            double t = k / 10.0;
            rot_quat o;
            rot_slerp(&a, &b, t, &o);
            ck_assert_msg(fabs(rot_quat_norm(&o) - 1.0) <= NORM_TOL, "norm %g", rot_quat_norm(&o));
            ck_assert(fabs(rot_quat_distance(&a, &o) - t * th) <= 1e-15);
            /* what the lerp fallback would give: */
            rot_quat l = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z),
                          a.w + t * (b.w - a.w)};
            if (k == 5)
                ck_assert(rot_quat_norm(&l) < 1e-3);
        }
    }
}
END_TEST

/* Exactly 180 degrees (a.b == 0): finite, unit, and the documented
 * tie-break (no flip: towards +b). */
START_TEST(test_half_turn_tie_break)
{
    rot_quat id = {0, 0, 0, 1}, bx = {1, 0, 0, 0}, mbx = {-1, 0, 0, 0}, o;
    rot_slerp(&id, &bx, 0.5, &o);
    double h = sqrt(0.5);
    ck_assert(fabs(o.x - h) <= 2.3e-16 && o.y == 0 && o.z == 0 && fabs(o.w - h) <= 2.3e-16);
    rot_slerp(&id, &mbx, 0.5, &o);
    ck_assert(fabs(o.x + h) <= 2.3e-16 && fabs(o.w - h) <= 2.3e-16);
    t_rng r = {5};
    for (int i = 0; i < 200; i++) {
        rot_quat a = t_rng_quat(&r), p = {0, 0, 0, 0}, b;
        rot_vec3 n = unit_vec(&r);
        rot_quat half = {n.x, n.y, n.z, 0.0};
        rot_quat_mul(&a, &half, &p); /* a.p = 0 up to rounding */
        b = p;
        double t = t_rng_uniform(&r);
        rot_slerp(&a, &b, t, &o);
        ck_assert(isfinite(o.x) && fabs(rot_quat_norm(&o) - 1.0) <= NORM_TOL);
        ck_assert(fabs(rot_quat_distance(&a, &o) - t * T_PI) <= 1e-14);
    }
}
END_TEST

/* Non-unit inputs are normalised; zero or non-finite give NaN. */
START_TEST(test_non_unit_and_bad_values)
{
    t_rng r = {6};
    for (int i = 0; i < 500; i++) {
        rot_quat a = t_rng_quat(&r), b = t_rng_quat(&r), o, p;
        double sa = pow(10.0, -100 + 200 * t_rng_uniform(&r)), sb = pow(10.0, -5 + 10 * t_rng_uniform(&r));
        rot_quat a2 = {a.x * sa, a.y * sa, a.z * sa, a.w * sa}, b2 = {b.x * sb, b.y * sb, b.z * sb, b.w * sb};
        double t = -1 + 3 * t_rng_uniform(&r);
        rot_slerp(&a, &b, t, &o);
        rot_slerp(&a2, &b2, t, &p);
        ck_assert(t_quat_diff(&o, &p) <= 4e-15 * fmax(1, fabs(t)));
        ck_assert(fabs(rot_quat_norm(&p) - 1.0) <= NORM_TOL * fmax(1, fabs(t)));
    }
    rot_quat z = {0, 0, 0, 0}, a = {0, 0, 0, 1}, nn = {ROT_NAN, 0, 0, 1}, inf = {0, (double)INFINITY, 0, 1}, o;
    rot_slerp(&z, &a, 0.5, &o);
    ck_assert(isnan(o.x) && isnan(o.w));
    rot_slerp(&a, &nn, 0.5, &o);
    ck_assert(isnan(o.x));
    rot_slerp(&a, &inf, 0.5, &o);
    ck_assert(isnan(o.x));
    rot_slerp(&a, &a, ROT_NAN, &o);
    ck_assert(isnan(o.x));
    rot_slerp(&a, &a, 0.3, &o);
    ck_assert(memcmp(&o, &a, sizeof o) == 0);
    /* aliasing */
    rot_quat b = {0.6, 0, 0, 0.8}, c = a;
    rot_slerp(&c, &b, 0.5, &c);
    rot_slerp(&a, &b, 0.5, &o);
    ck_assert(memcmp(&o, &c, sizeof o) == 0);
}
END_TEST

/* Without the flip: the long arc. b = Exp(theta n) with theta in (pi, 2 pi)
 * written with w < 0; at t the result is Exp(t theta n). Exactly antipodal:
 * the documented full turn about the body x axis. */
START_TEST(test_no_flip)
{
    t_rng r = {7};
    for (int i = 0; i < 1000; i++) {
        rot_vec3 n = unit_vec(&r);
        double a0 = t_rng_uniform(&r), th = T_PI + (T_PI - 1e-3) * t_rng_uniform(&r);
        rot_quat a = axis_quat(n, a0), b = axis_quat(n, a0 + th), o;
        ck_assert(rot_quat_dot(&a, &b) < 0);
        double t = -0.5 + 2 * t_rng_uniform(&r);
        rot_slerp_no_flip(&a, &b, t, &o);
        rot_quat ref = axis_quat(n, a0 + t * th);
        double tol = (t >= 0 && t <= 1 ? 1e-15 / (2 * T_PI - th) : 2e-15) * 4;
        ck_assert_msg(t_quat_diff(&o, &ref) <= tol, "no flip err %g (th %g t %g)",
                      t_quat_diff(&o, &ref), th, t);
        /* the flipping version takes the short way instead */
        rot_slerp(&a, &b, t, &o);
        ref = axis_quat(n, a0 + t * (th - 2 * T_PI));
        ck_assert(t_quat_diff(&o, &ref) <= 4e-15);
    }
    rot_quat a = {0.5, 0.5, 0.5, 0.5}, b = neg(a), o, ref, x = {1, 0, 0, 0};
    rot_slerp_no_flip(&a, &b, 0.5, &o);
    rot_quat_mul(&a, &x, &ref);
    ck_assert(t_quat_diff(&o, &ref) <= 1e-16 && isfinite(o.w));
    rot_slerp_no_flip(&a, &b, 1.0, &o);
    ck_assert(memcmp(&o, &b, sizeof o) == 0);
}
END_TEST

/* Extrapolation far outside [0, 1] keeps full accuracy: the error is the
 * rounding of the inputs (each ~1e-16, i.e. ~1e-16/1e-3 relative in their
 * 1e-3 rad relative rotation) amplified by t, nothing more. */
START_TEST(test_far_extrapolation)
{
    rot_vec3 n = {0, 0.6, 0.8};
    double d = 1e-3;
    rot_quat a = axis_quat(n, 0.2), b = axis_quat(n, 0.2 + d), o;
    double ts[4] = {1000.0, -1000.0, 3000.5, 1e4};
    for (int i = 0; i < 4; i++) {
        rot_slerp(&a, &b, ts[i], &o);
        rot_quat ref = axis_quat(n, 0.2 + ts[i] * d);
        double tol = 4e-15 + 2.2e-16 * fabs(ts[i]);
        ck_assert_msg(t_quat_diff(&o, &ref) <= tol, "t %g err %g", ts[i], t_quat_diff(&o, &ref));
        ck_assert(fabs(rot_quat_norm(&o) - 1.0) <= NORM_TOL);
    }
}
END_TEST

START_TEST(test_mat3_form)
{
    t_rng r = {8};
    for (int i = 0; i < 500; i++) {
        rot_quat a = t_rng_quat(&r), b = t_rng_quat(&r), o;
        rot_mat3 ra, rb, ro, ref;
        rot_quat_to_mat3(&a, &ra);
        rot_quat_to_mat3(&b, &rb);
        double t = -1 + 3 * t_rng_uniform(&r);
        ck_assert_int_eq(rot_slerp_mat3(&ra, &rb, t, &ro), ROT_OK);
        rot_slerp(&a, &b, t, &o);
        rot_quat_to_mat3(&o, &ref);
        ck_assert(t_mat_diff(&ro, &ref) <= 1e-14 * fmax(1, fabs(t)));
        /* R1 exp(t log(R1^T R2)) directly */
        rot_mat3 rt, rel, e, dr;
        rot_vec3 phi;
        rot_mat3_transpose(&ra, &rt);
        rot_mat3_mul(&rt, &rb, &rel);
        ck_assert_int_eq(rot_so3_log(&rel, &phi), ROT_OK);
        phi.x *= t;
        phi.y *= t;
        phi.z *= t;
        rot_so3_exp(&phi, &e);
        rot_mat3_mul(&ra, &e, &dr);
        ck_assert(t_mat_diff(&ro, &dr) <= 1e-13 * fmax(1, fabs(t)));
        /* aliasing */
        rot_mat3 alias = ra;
        ck_assert_int_eq(rot_slerp_mat3(&alias, &rb, t, &alias), ROT_OK);
        ck_assert(t_mat_diff(&alias, &ro) == 0.0);
    }
    rot_mat3 id, bad, out, keep;
    rot_mat3_identity(&id);
    bad = id;
    bad.m[0][0] = 2.0;
    memset(&keep, 0x5a, sizeof keep);
    out = keep;
    ck_assert_int_eq(rot_slerp_mat3(&id, &bad, 0.5, &out), ROT_EDOM);
    ck_assert_int_eq(rot_slerp_mat3(&bad, &id, 0.5, &out), ROT_EDOM);
    ck_assert_int_eq(rot_slerp_mat3(&id, &id, ROT_NAN, &out), ROT_EDOM);
    ck_assert_int_eq(rot_slerp_mat3(NULL, &id, 0.5, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_mat3(&id, NULL, 0.5, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_mat3(&id, &id, 0.5, NULL), ROT_EINVAL);
    ck_assert(memcmp(&out, &keep, sizeof out) == 0);
}
END_TEST

START_TEST(test_batch)
{
    enum { N = 257 };
    t_rng r = {9};
    rot_quat a[N], b[N], o[N], e;
    double t[N];
    for (int i = 0; i < N; i++) {
        a[i] = t_rng_quat(&r);
        b[i] = t_rng_quat(&r);
        t[i] = -1 + 3 * t_rng_uniform(&r);
    }
    ck_assert_int_eq(rot_slerp_n(a, b, t, N, o), ROT_OK);
    for (int i = 0; i < N; i++) {
        rot_slerp(&a[i], &b[i], t[i], &e);
        ck_assert(memcmp(&e, &o[i], sizeof e) == 0);
    }
    ck_assert_int_eq(rot_slerp_n(a, b, t, N, a), ROT_OK); /* in place */
    ck_assert(memcmp(a, o, sizeof o) == 0);
    ck_assert_int_eq(rot_slerp_n(NULL, NULL, NULL, 0, NULL), ROT_OK);
    ck_assert_int_eq(rot_slerp_n(NULL, b, t, 1, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, NULL, t, 1, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, b, NULL, 1, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, b, t, 1, NULL), ROT_EINVAL);
    /* an n whose byte count overflows: refused before anything is read */
    ck_assert_int_eq(rot_slerp_n(a, b, t, SIZE_MAX / 16, o), ROT_EINVAL);
}
END_TEST

static Suite *slerp_suite(void)
{
    Suite *s = suite_create("slerp");
    ADD_CASE(s, test_endpoints_exact);
    ADD_CASE(s, test_single_axis_closed_form);
    ADD_CASE(s, test_constant_rate);
    ADD_CASE(s, test_no_nlerp_threshold);
    ADD_CASE(s, test_nearly_antipodal_inputs);
    ADD_CASE(s, test_half_turn_tie_break);
    ADD_CASE(s, test_non_unit_and_bad_values);
    ADD_CASE(s, test_no_flip);
    ADD_CASE(s, test_far_extrapolation);
    ADD_CASE(s, test_mat3_form);
    ADD_CASE(s, test_batch);
    return s;
}

int main(void)
{
    return t_run_suite(slerp_suite());
}
