/*
 * test_mean_log.c -- the rational Log of the KARCHER iterations
 * (numerics.h rot_i_quat_log_rat, issue 14 WP-F2), against the closed form
 * theta = 2 atan2(|vec|, |w|), Log = theta vec/|vec| * sign(w), evaluated
 * independently in long double (atan2l): over its whole range (rotation
 * angle up to pi/2 inclusive, |q|^2 in (1/2, 2), either sign of w, angles
 * down to 1e-300), each component within 8 eps of |Log| and |Log|^2 within
 * 16 eps relative (plus the underflow of |Log|^2 below 1e-308); and the range test itself at its edges.
 */
#include "testutil.h"

#include <float.h>
#include "numerics.h"
#include "testutil_case.h"

static void check_one(rot_quat q, double *worst)
{
    long double vx = (long double)q.x, vy = (long double)q.y, vz = (long double)q.z,
                w = (long double)q.w;
    long double vn = sqrtl(vx * vx + vy * vy + vz * vz);
    long double f = vn > 0.0L ? 2.0L * atan2l(vn, fabsl(w)) / vn : 2.0L / fabsl(w);
    if (w < 0.0L)
        f = -f;
    long double ref[3] = {vx * f, vy * f, vz * f};
    long double rn = sqrtl(ref[0] * ref[0] + ref[1] * ref[1] + ref[2] * ref[2]);
    double t2;
    rot_vec3 v = rot_i_quat_log_rat(q, &t2);
    double got[3] = {v.x, v.y, v.z};
    for (int i = 0; i < 3; i++) {
        double e = (double)(fabsl((long double)got[i] - ref[i]) / (rn > 0.0L ? rn : 1.0L));
        ck_assert_msg(e <= 8.0 * DBL_EPSILON, "component %d error %.3g eps (q %a %a %a %a)", i,
                      e / DBL_EPSILON, q.x, q.y, q.z, q.w);
        *worst = e > *worst ? e : *worst;
    }
    long double r2 = rn * rn;
    /* |Log|^2 of an angle below ~1e-154 underflows: the squares' rounding
     * to subnormals (a few DBL_TRUE_MIN, times f^2 = 4) is the only slack */
    ck_assert_msg(fabsl((long double)t2 - r2) <=
                      16.0L * (long double)DBL_EPSILON * r2 + 64.0L * (long double)DBL_TRUE_MIN,
                  "t2 %.17g ref %.17Lg", t2, r2);
}

START_TEST(rational_log_matches_atan2_closed_form)
{
    t_rng r = {1401};
    double worst = 0.0;
    for (int k = 0; k < 40000; k++) {
        /* angle: uniform in [0, pi/2], or log-uniform down to 1e-300 */
        double th = k % 4 == 0 ? pow(10.0, -300.0 * t_rng_uniform(&r))
                               : 0.5 * ROT_PI * t_rng_uniform(&r);
        rot_vec3 a = {t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r)};
        double an = sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
        double s = sin(0.5 * th) / an, c = cos(0.5 * th);
        double scale = sqrt(0.5 + 1.49 * t_rng_uniform(&r)); /* |q|^2 in (1/2, 2) */
        rot_quat q = {a.x * s * scale, a.y * s * scale, a.z * s * scale, c * scale};
        if (k % 2)
            q = (rot_quat){-q.x, -q.y, -q.z, -q.w};
        double vv = q.x * q.x + q.y * q.y + q.z * q.z, ww = q.w * q.w;
        if (!rot_i_quat_log_rat_ok(vv, ww))
            continue; /* the edge of the range, rounded: checked below */
        check_one(q, &worst);
    }
    ck_assert(worst > 0.0); /* the reference resolves the error */
}
END_TEST

START_TEST(rational_log_at_the_edges)
{
    double worst = 0.0;
    /* exactly pi/2: |vec| = |w| */
    check_one((rot_quat){0.0, 0.7, 0.0, 0.7}, &worst);
    check_one((rot_quat){0.6, 0.0, 0.0, -0.6}, &worst);
    /* the identity, either sign, and tiny angles */
    check_one((rot_quat){0.0, 0.0, 0.0, 1.0}, &worst);
    check_one((rot_quat){0.0, 0.0, 0.0, -1.0}, &worst);
    check_one((rot_quat){1e-300, -2e-300, 0.0, 1.0}, &worst);
    check_one((rot_quat){0x1p-1074, 0.0, 0.0, -1.0}, &worst);
    /* the range: angle just over pi/2, and |q|^2 outside (1/2, 2) */
    ck_assert(rot_i_quat_log_rat_ok(0.5, 0.5));
    ck_assert(!rot_i_quat_log_rat_ok(0.5, 0.5 - 0x1p-40));
    ck_assert(!rot_i_quat_log_rat_ok(0.0, 0.5));
    ck_assert(!rot_i_quat_log_rat_ok(0.0, 2.0));
    ck_assert(!rot_i_quat_log_rat_ok(0.1, 0.0));
    ck_assert(!rot_i_quat_log_rat_ok(ROT_NAN, 1.0));
}
END_TEST

static Suite *mean_log_suite(void)
{
    Suite *s = suite_create("mean_log");
    ADD_CASE(s, rational_log_matches_atan2_closed_form);
    ADD_CASE(s, rational_log_at_the_edges);
    return s;
}

int main(void)
{
    return t_run_suite(mean_log_suite());
}
