/* test_pose_curve.c -- pose curves (decoupled and screw), pose smoothing and
 * pose mean.
 *
 * References: closed forms (a free rigid body tumbling about a fixed axis
 * through its centre of mass while the centre moves on a straight line;
 * polynomials that a cubic spline must reproduce), finite differences for
 * the rates, and the recorded TUM fr1/xyz trajectory
 * (examples/data/tum-fr1-xyz/groundtruth.txt) for held-out poses. */
#include "testutil.h"

#include "internal.h"

#include "testutil_case.h"

#include "curve_kinds.h"

#define EPS 2.220446049250313e-16

static const rot_curve_kind KINDS[5] = {ROT_CURVE_SLERP, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD,
                                        ROT_CURVE_SPLINE, ROT_CURVE_SPLINE_RECURSIVE};
static const char *KIND_NAMES[5] = {"slerp", "bezier", "squad", "spline", "spline-recursive"};

static rot_vec3 v3(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

static rot_quat quat_aa(rot_vec3 axis, double angle)
{
    rot_quat q;
    ck_assert_int_eq(rot_quat_from_axis_angle(&axis, angle, &q), ROT_OK);
    return q;
}

static rot_vec3 rotate(rot_quat q, rot_vec3 v)
{
    rot_vec3 o;
    rot_quat_rotate(&q, &v, &o);
    return o;
}

static double rot_err(const rot_pose *a, const rot_pose *b)
{
    return rot_quat_distance(&a->q, &b->q);
}

static double trans_err(const rot_pose *a, const rot_pose *b)
{
    rot_vec3 d = rot_i_sub(a->t, b->t);
    return t_vnorm(&d);
}

static rot_pose_curve *make_curve(rot_curve_kind kind, rot_pose_mode mode, const double *times,
                                  const rot_pose *keys, size_t n, const rot_vec3 *c)
{
    rot_pose_curve_options o;
    ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
    o.mode = mode;
    if (c)
        o.body_point = *c;
    rot_pose_curve *pc = NULL;
    rot_status st = rot_pose_curve_create_ex(kind, times, keys, n, &o, &pc);
    ck_assert_msg(st == ROT_OK, "create %d/%d: %s", (int)kind, (int)mode, rot_strerror(st));
    return pc;
}

/* ---- the free rigid body ----------------------------------------------- */

/* A torque-free body spinning about a principal axis: the world angular
 * velocity Omega a is constant, R(t) = exp(t Omega [a]x) R0, and its centre
 * of mass (body coordinates c) moves on the line p(t) = p0 + v t, so the
 * pose is (R(t), p(t) - R(t) c). */
typedef struct free_body {
    rot_vec3 axis, c, p0, v;
    double rate;
    rot_quat q0;
} free_body;

static free_body the_body(void)
{
    free_body b;
    b.axis = v3(0.0, 0.6, 0.8);
    b.rate = 1.3;
    b.c = v3(0.3, -0.2, 0.5);
    b.p0 = v3(1.0, 2.0, -0.5);
    b.v = v3(0.9, -0.4, 0.2); /* not parallel to the axis */
    b.q0 = quat_aa(v3(1, 2, -1), 0.7);
    return b;
}

static rot_pose body_pose(const free_body *b, double t)
{
    rot_quat r = quat_aa(b->axis, b->rate * t);
    rot_pose p;
    rot_quat_mul(&r, &b->q0, &p.q);
    rot_vec3 pc = rot_i_add(b->p0, rot_i_scale(b->v, t));
    p.t = rot_i_sub(pc, rotate(p.q, b->c));
    return p;
}

/* dt/dt = v - Omega a x (R c) and the body angular velocity R^T Omega a. */
static void body_rates(const free_body *b, double t, rot_vec3 *vel, rot_vec3 *omega)
{
    rot_pose p = body_pose(b, t);
    rot_vec3 w = rot_i_scale(b->axis, b->rate);
    *vel = rot_i_sub(b->v, rot_i_cross(w, rotate(p.q, b->c)));
    rot_quat qc = rot_i_qconj(p.q);
    *omega = rotate(qc, w);
}

static const double BODY_TIMES[7] = {0.0, 0.4, 1.1, 1.5, 2.3, 3.0, 3.2};

START_TEST(test_free_body_decoupled_slerp_exact)
{
    free_body b = the_body();
    rot_pose keys[7];
    for (int i = 0; i < 7; i++)
        keys[i] = body_pose(&b, BODY_TIMES[i]);
    keys[3].q = rot_i_qneg(keys[3].q); /* a sign flip changes nothing */
    rot_pose_curve *pc = make_curve(ROT_CURVE_SLERP, ROT_POSE_DECOUPLED, BODY_TIMES, keys, 7,
                                    &b.c);
    double er = 0, et = 0, ev = 0, ew = 0;
    for (int k = 0; k <= 640; k++) {
        double t = 3.2 * k / 640.0;
        rot_pose p, want = body_pose(&b, t);
        rot_vec3 vel, om, wv, ww;
        ck_assert_int_eq(rot_pose_curve_eval(pc, t, &p, &vel, &om), ROT_OK);
        body_rates(&b, t, &wv, &ww);
        er = fmax(er, rot_err(&p, &want));
        et = fmax(et, trans_err(&p, &want));
        ev = fmax(ev, t_vec_diff(&vel, &wv));
        ew = fmax(ew, t_vec_diff(&om, &ww));
    }
    ck_assert_msg(er <= 1e-13, "rotation error %g", er);
    ck_assert_msg(et <= 1e-12, "translation error %g", et);
    ck_assert_msg(ev <= 1e-12, "velocity error %g", ev);
    ck_assert_msg(ew <= 1e-12, "omega error %g", ew);
    rot_pose_curve_free(pc);
}
END_TEST

/* The same body through clamped cubic curves (SPLINE, BEZIER, SQUAD) whose
 * end conditions are the body's own rates: the pose velocity dt/dt and the
 * body angular velocity at t_0 and t_{n-1}. A constant-rate turn about a
 * fixed axis is reproduced exactly by each rotation curve (the angle is
 * linear in t), and the centre of mass, linear in t, by the clamped cubic
 * with the matching end velocities of the body point, which the pose curve
 * derives from velocity_start/_end, omega_start/_end and c. */
START_TEST(test_free_body_clamped_cubics_exact)
{
    free_body b = the_body();
    rot_pose keys[7];
    for (int i = 0; i < 7; i++)
        keys[i] = body_pose(&b, BODY_TIMES[i]);
    const rot_curve_kind kinds[3] = {ROT_CURVE_SPLINE, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};
    for (int k = 0; k < 3; k++) {
        rot_pose_curve_options o;
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.body_point = b.c;
        o.rotation.end = ROT_CURVE_END_CLAMPED;
        body_rates(&b, BODY_TIMES[0], &o.velocity_start, &o.rotation.omega_start);
        body_rates(&b, BODY_TIMES[6], &o.velocity_end, &o.rotation.omega_end);
        rot_pose_curve *pc = NULL;
        ck_assert_int_eq(rot_pose_curve_create_ex(kinds[k], BODY_TIMES, keys, 7, &o, &pc), ROT_OK);
        double er = 0, et = 0;
        for (int j = 0; j <= 320; j++) {
            double t = 3.2 * j / 320.0;
            rot_pose p, want = body_pose(&b, t);
            ck_assert_int_eq(rot_pose_curve_eval(pc, t, &p, NULL, NULL), ROT_OK);
            er = fmax(er, rot_err(&p, &want));
            et = fmax(et, trans_err(&p, &want));
        }
        ck_assert_msg(er <= 1e-12 && et <= 1e-12, "kind %d: rotation %g translation %g",
                      (int)kinds[k], er, et);
        rot_pose_curve_free(pc);
    }
}
END_TEST

/* The same samples through the screw interpolation (and through decoupled
 * interpolation of the wrong body point, the origin): the rotations agree
 * (both are slerp), but the centre of mass leaves its straight line. */
START_TEST(test_free_body_screw_is_wrong)
{
    free_body b = the_body();
    rot_pose keys[7];
    for (int i = 0; i < 7; i++)
        keys[i] = body_pose(&b, BODY_TIMES[i]);
    rot_pose_curve *screw = make_curve(ROT_CURVE_SLERP, ROT_POSE_SCREW, BODY_TIMES, keys, 7, NULL);
    rot_pose_curve *origin =
        make_curve(ROT_CURVE_SLERP, ROT_POSE_DECOUPLED, BODY_TIMES, keys, 7, NULL);
    double er = 0, et_screw = 0, et_origin = 0, knot_err = 0;
    for (int k = 0; k <= 640; k++) {
        double t = 3.2 * k / 640.0;
        rot_pose p, q, want = body_pose(&b, t);
        ck_assert_int_eq(rot_pose_curve_eval(screw, t, &p, NULL, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_curve_eval(origin, t, &q, NULL, NULL), ROT_OK);
        er = fmax(er, rot_err(&p, &want));
        /* the centre of mass of the interpolated pose */
        rot_vec3 cm = rot_i_add(p.t, rotate(p.q, b.c));
        rot_vec3 cw = rot_i_add(b.p0, rot_i_scale(b.v, t));
        rot_vec3 d = rot_i_sub(cm, cw);
        et_screw = fmax(et_screw, t_vnorm(&d));
        et_origin = fmax(et_origin, trans_err(&q, &want));
        for (int i = 0; i < 7; i++)
            if (t == BODY_TIMES[i])
                knot_err = fmax(knot_err, trans_err(&p, &want));
    }
    ck_assert_msg(er <= 1e-13, "screw rotation differs from slerp: %g", er);
    ck_assert_msg(knot_err <= 1e-13, "screw misses its keys: %g", knot_err);
    /* chord |v_perp| h ~ 0.8 over a turn of ~1 rad: the arc of the screw
     * about its axis bulges from the chord by (chord/2) tan(theta/4) ~ 0.1 */
    ck_assert_msg(et_screw > 2e-2, "screw error only %g", et_screw);
    ck_assert_msg(et_origin > 2e-2, "wrong body point error only %g", et_origin);
    rot_pose_curve_free(screw);
    rot_pose_curve_free(origin);
}
END_TEST

/* ---- keys, rates, continuity ---------------------------------------------- */

/* SPLINE_RECURSIVE refuses more than a few keys (its growth bound): use the
 * first four of a set for it. */
static size_t nkeys(rot_curve_kind kind, size_t n)
{
    return kind == ROT_CURVE_SPLINE_RECURSIVE && n > 4 ? 4 : n;
}

static void random_keys(t_rng *r, size_t n, double *times, rot_pose *keys)
{
    double t = 0.5;
    rot_quat q = t_rng_quat(r);
    rot_vec3 p = v3(0, 0, 0);
    for (size_t i = 0; i < n; i++) {
        times[i] = t;
        keys[i].q = (i % 3 == 2) ? rot_i_qneg(q) : q;
        keys[i].t = p;
        t += 0.2 + 1.5 * t_rng_uniform(r);
        rot_vec3 step = v3(2 * t_rng_uniform(r) - 1, 2 * t_rng_uniform(r) - 1,
                           2 * t_rng_uniform(r) - 1);
        rot_quat dq;
        rot_quat_from_rotvec(&step, &dq);
        q = rot_i_qmul(q, dq);
        p = rot_i_add(p, v3(3 * t_rng_uniform(r) - 1.5, 3 * t_rng_uniform(r) - 1.5,
                            3 * t_rng_uniform(r) - 1.5));
    }
}

START_TEST(test_keys_interpolated)
{
    t_rng rng = {41};
    const size_t n = 6;
    double times[6];
    rot_pose keys[6];
    random_keys(&rng, n, times, keys);
    rot_vec3 c = v3(0.4, -0.3, 0.2);
    for (int m = 0; m < 2; m++)
        for (int k = 0; k < 5; k++) {
            if (m == 1 && k > 0)
                break;
            size_t nn = nkeys(KINDS[k], n);
            rot_pose_curve *pc = make_curve(KINDS[k], (rot_pose_mode)m, times, keys, nn, &c);
            for (size_t i = 0; i < nn; i++) {
                rot_pose p;
                ck_assert_int_eq(rot_pose_curve_eval(pc, times[i], &p, NULL, NULL), ROT_OK);
                ck_assert_msg(rot_err(&p, &keys[i]) <= 1e-13 && trans_err(&p, &keys[i]) <= 1e-13,
                              "%s mode %d key %zu: %g %g", KIND_NAMES[k], m, i,
                              rot_err(&p, &keys[i]), trans_err(&p, &keys[i]));
            }
            rot_pose_curve_free(pc);
        }
}
END_TEST

/* velocity and omega against central differences of the pose, inside the
 * segments, for every kind and both modes, with a body point. */
START_TEST(test_rates_finite_differences)
{
    t_rng rng = {42};
    const size_t n = 6;
    double times[6];
    rot_pose keys[6];
    random_keys(&rng, n, times, keys);
    rot_vec3 c = v3(0.4, -0.3, 0.2);
    const double d = 1e-5;
    for (int m = 0; m < 2; m++)
        for (int k = 0; k < 5; k++) {
            if (m == 1 && k > 0)
                break;
            size_t nn = nkeys(KINDS[k], n);
            rot_pose_curve *pc = make_curve(KINDS[k], (rot_pose_mode)m, times, keys, nn, &c);
            double ev = 0, ew = 0;
            for (size_t i = 0; i + 1 < nn; i++)
                for (int j = 1; j < 10; j++) {
                    double t = times[i] + (times[i + 1] - times[i]) * j / 10.0;
                    rot_pose p, pm, pp;
                    rot_vec3 vel, om;
                    ck_assert_int_eq(rot_pose_curve_eval(pc, t, &p, &vel, &om), ROT_OK);
                    ck_assert_int_eq(rot_pose_curve_eval(pc, t - d, &pm, NULL, NULL), ROT_OK);
                    ck_assert_int_eq(rot_pose_curve_eval(pc, t + d, &pp, NULL, NULL), ROT_OK);
                    rot_vec3 fv = rot_i_scale(rot_i_sub(pp.t, pm.t), 0.5 / d);
                    rot_vec3 fw = rot_i_scale(rot_i_quat_log(rot_i_qmul(rot_i_qconj(pm.q), pp.q)),
                                              0.5 / d);
                    ev = fmax(ev, t_vec_diff(&vel, &fv) / fmax(1.0, t_vnorm(&fv)));
                    ew = fmax(ew, t_vec_diff(&om, &fw) / fmax(1.0, t_vnorm(&fw)));
                }
            ck_assert_msg(ev <= 1e-7, "%s mode %d: velocity vs FD %g", KIND_NAMES[k], m, ev);
            ck_assert_msg(ew <= 1e-7, "%s mode %d: omega vs FD %g", KIND_NAMES[k], m, ew);
            rot_pose_curve_free(pc);
        }
}
END_TEST

/* Velocity of the body point c at t: the pose velocity plus R (omega x c). */
static rot_vec3 point_velocity(const rot_pose_curve *pc, rot_vec3 c, double t)
{
    rot_pose p;
    rot_vec3 vel, om;
    ck_assert_int_eq(rot_pose_curve_eval(pc, t, &p, &vel, &om), ROT_OK);
    return rot_i_add(vel, rotate(p.q, rot_i_cross(om, c)));
}

/* One-sided limits of the body point's velocity and acceleration at t, from
 * samples at t +- d, 2d, 3d inside the segments: on a cubic segment the
 * velocity is a quadratic, so the extrapolations
 * v(t+-) = 3 v(t+-d) - 3 v(t+-2d) + v(t+-3d)
 * and a(t+-) = the derivative at t of the quadratic through the three
 * samples are exact up to rounding. */
static void one_sided(const rot_pose_curve *pc, rot_vec3 c, double t, double side, double d,
                      rot_vec3 *v, rot_vec3 *a)
{
    rot_vec3 v1 = point_velocity(pc, c, t + side * d);
    rot_vec3 v2 = point_velocity(pc, c, t + side * 2 * d);
    rot_vec3 v3_ = point_velocity(pc, c, t + side * 3 * d);
    *v = rot_i_add(rot_i_scale(rot_i_sub(v1, v2), 3.0), v3_);
    /* quadratic through (d, v1), (2d, v2), (3d, v3): slope at 0 is
     * (-5 v1 + 8 v2 - 3 v3) / (2d) (per unit of side * t) */
    rot_vec3 s = rot_i_add(rot_i_add(rot_i_scale(v1, -5.0), rot_i_scale(v2, 8.0)),
                           rot_i_scale(v3_, -3.0));
    *a = rot_i_scale(s, side / (2.0 * d));
}

/* C1 (BEZIER, SQUAD) and C2 (SPLINE, SPLINE_RECURSIVE) of the body point's
 * path at the knots, and p'' = 0 at the natural ends. */
START_TEST(test_translation_continuity)
{
    t_rng rng = {43};
    const size_t n = 7;
    double times[7];
    rot_pose keys[7];
    random_keys(&rng, n, times, keys);
    rot_vec3 c = v3(0.4, -0.3, 0.2);
    const double d = 1e-3;
    for (int k = 1; k < 5; k++) {
        size_t nn = nkeys(KINDS[k], n);
        rot_pose_curve *pc = make_curve(KINDS[k], ROT_POSE_DECOUPLED, times, keys, nn, &c);
        int c2 = KINDS[k] == ROT_CURVE_SPLINE || KINDS[k] == ROT_CURVE_SPLINE_RECURSIVE;
        for (size_t i = 1; i + 1 < nn; i++) {
            rot_vec3 vl, al, vr, ar;
            one_sided(pc, c, times[i], -1.0, d, &vl, &al);
            one_sided(pc, c, times[i], 1.0, d, &vr, &ar);
            rot_vec3 jv = rot_i_sub(vr, vl), ja = rot_i_sub(ar, al);
            ck_assert_msg(t_vnorm(&jv) <= 1e-10 * fmax(1.0, t_vnorm(&vl)),
                          "%s knot %zu: velocity jump %g", KIND_NAMES[k], i, t_vnorm(&jv));
            if (c2)
                ck_assert_msg(t_vnorm(&ja) <= 1e-7 * fmax(1.0, t_vnorm(&al)),
                              "%s knot %zu: acceleration jump %g", KIND_NAMES[k], i,
                              t_vnorm(&ja));
            else /* a C1 curve, not C2 (so the measurement can see a jump) */
                ck_assert_msg(t_vnorm(&ja) > 1e-3, "%s knot %zu: no acceleration jump",
                              KIND_NAMES[k], i);
        }
        {
            /* natural ends (SPLINE: p'' = 0; BEZIER, SQUAD: the end rule
             * m_0 = (3 s_0 - m_1)/2, which also makes p'' = 0 there): the
             * body point's acceleration vanishes */
            rot_vec3 v0, a0, v1, a1;
            one_sided(pc, c, times[0], 1.0, d, &v0, &a0);
            one_sided(pc, c, times[nn - 1], -1.0, d, &v1, &a1);
            ck_assert_double_le(t_vnorm(&a0), 1e-7 * fmax(1.0, t_vnorm(&v0)));
            ck_assert_double_le(t_vnorm(&a1), 1e-7 * fmax(1.0, t_vnorm(&v1)));
        }
        rot_pose_curve_free(pc);
    }
}
END_TEST

/* Identity rotations and positions on a cubic polynomial: the clamped
 * spline with the exact end velocities is that polynomial (uniqueness of
 * the interpolating cubic spline); with positions on a quadratic and exact
 * end slopes, the Catmull-Rom Hermite curve (BEZIER, SQUAD) is that
 * quadratic (the non-uniform Catmull-Rom slope is exact for quadratics). A
 * natural spline and all kinds reproduce a straight line. */
static rot_vec3 poly(double t, int degree)
{
    if (degree == 3)
        return v3(1 + t - 0.5 * t * t + 0.25 * t * t * t, -2 + 0.3 * t * t * t, 0.5 * t - t * t);
    if (degree == 2)
        return v3(1 + t - 0.5 * t * t, -2 + 0.3 * t * t, 0.5 * t - t * t);
    return v3(1 + t, -2 + 0.3 * t, 0.5 * t);
}

static rot_vec3 dpoly(double t, int degree)
{
    if (degree == 3)
        return v3(1 - t + 0.75 * t * t, 0.9 * t * t, 0.5 - 2 * t);
    if (degree == 2)
        return v3(1 - t, 0.6 * t, 0.5 - 2 * t);
    return v3(1, 0.3, 0.5);
}

START_TEST(test_translation_reproduces_polynomials)
{
    const double times[6] = {-1.0, -0.7, 0.1, 0.3, 1.4, 2.0};
    rot_pose keys[6];
    for (int deg = 1; deg <= 3; deg++) {
        for (int i = 0; i < 6; i++) {
            keys[i].q = rot_i_quat(0, 0, 0, 1);
            keys[i].t = poly(times[i], deg);
        }
        for (int k = 0; k < 5; k++) {
            int exact_needed;
            rot_pose_curve_options o;
            ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
            if (deg == 1) {
                exact_needed = 1; /* every kind, natural ends */
            } else if (deg == 2) {
                exact_needed = KINDS[k] == ROT_CURVE_BEZIER || KINDS[k] == ROT_CURVE_SQUAD ||
                               KINDS[k] == ROT_CURVE_SPLINE;
                o.rotation.end = ROT_CURVE_END_CLAMPED;
            } else {
                exact_needed = KINDS[k] == ROT_CURVE_SPLINE;
                o.rotation.end = ROT_CURVE_END_CLAMPED;
            }
            if (!exact_needed)
                continue;
            o.velocity_start = dpoly(times[0], deg);
            o.velocity_end = dpoly(times[5], deg);
            rot_pose_curve *pc = NULL;
            ck_assert_int_eq(rot_pose_curve_create_ex(KINDS[k], times, keys, 6, &o, &pc), ROT_OK);
            double ep = 0, ev = 0;
            for (int j = 0; j <= 300; j++) {
                double t = -1.0 + 3.0 * j / 300.0;
                rot_pose p;
                rot_vec3 vel;
                ck_assert_int_eq(rot_pose_curve_eval(pc, t, &p, &vel, NULL), ROT_OK);
                rot_vec3 w = poly(t, deg), dw = dpoly(t, deg);
                ep = fmax(ep, t_vec_diff(&p.t, &w));
                ev = fmax(ev, t_vec_diff(&vel, &dw));
            }
            ck_assert_msg(ep <= 1e-14 && ev <= 1e-13, "degree %d %s: position %g velocity %g",
                          deg, KIND_NAMES[k], ep, ev);
            rot_pose_curve_free(pc);
        }
    }
}
END_TEST

/* Periodic end conditions: a closed loop of poses; the body point's
 * velocity (and for SPLINE acceleration) match at t_0 and t_{n-1}. */
START_TEST(test_periodic)
{
    /* _i = 0: seven keys; _i = 1: three keys (the smallest loop, two
     * unknown knot slopes) */
    const size_t n = _i == 0 ? 7 : 3;
    double times[7] = {0.0, 0.8, 1.5, 2.9, 3.6, 4.4, 6.0};
    if (_i == 1) {
        times[1] = 2.5;
        times[2] = 6.0;
    }
    rot_pose keys[7];
    for (size_t i = 0; i < n; i++) {
        double a = 2 * T_PI * times[i] / 6.0;
        keys[i].q = quat_aa(v3(0.2, 0.3, 1.0), i + 1 < n ? 0.8 * sin(a) : 0.0);
        keys[i].t = v3(cos(a), sin(a), 0.3 * sin(2 * a));
    }
    keys[n - 1].t = keys[0].t;
    rot_curve_kind kinds[3] = {ROT_CURVE_BEZIER, ROT_CURVE_SQUAD, ROT_CURVE_SPLINE};
    for (int k = 0; k < 3; k++) {
        rot_pose_curve_options o;
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.end = ROT_CURVE_END_PERIODIC;
        rot_pose_curve *pc = NULL;
        ck_assert_int_eq(rot_pose_curve_create_ex(kinds[k], times, keys, n, &o, &pc), ROT_OK);
        const double d = 1e-3;
        const rot_vec3 c = v3(0, 0, 0);
        int c2 = kinds[k] == ROT_CURVE_SPLINE;
        for (size_t i = 0; i + 1 < n; i++) {
            /* left limit at t_i; at i = 0 it is the left limit at t_{n-1} */
            rot_vec3 vl, al, vr, ar;
            one_sided(pc, c, i == 0 ? times[n - 1] : times[i], -1.0, d, &vl, &al);
            one_sided(pc, c, times[i], 1.0, d, &vr, &ar);
            rot_vec3 jv = rot_i_sub(vr, vl), ja = rot_i_sub(ar, al);
            ck_assert_msg(t_vnorm(&jv) <= 1e-10 * fmax(1.0, t_vnorm(&vl)),
                          "periodic kind %d knot %zu: velocity jump %g", (int)kinds[k], i,
                          t_vnorm(&jv));
            if (c2)
                ck_assert_msg(t_vnorm(&ja) <= 1e-7 * fmax(1.0, t_vnorm(&al)),
                              "periodic spline knot %zu: acceleration jump %g", i, t_vnorm(&ja));
        }
        rot_pose_curve_free(pc);
        /* an open loop is refused */
        rot_pose bad[7];
        memcpy(bad, keys, sizeof bad);
        bad[n - 1].t.x += 1e-3;
        pc = NULL;
        ck_assert_int_eq(rot_pose_curve_create_ex(kinds[k], times, bad, n, &o, &pc), ROT_EDOM);
        ck_assert_ptr_null(pc);
    }
}
END_TEST

/* ---- the recorded trajectory ------------------------------------------- */

typedef struct traj {
    size_t n;
    double *t;
    rot_pose *p;
} traj;

static traj load_tum(void)
{
    size_t rows = 0;
    double *d = t_read_table(ROT_EXAMPLE_DATA "/tum-fr1-xyz/groundtruth.txt", 8, &rows);
    ck_assert_ptr_nonnull(d);
    ck_assert_uint_ge(rows, 2900);
    traj tr = {rows, malloc(rows * sizeof(double)), malloc(rows * sizeof(rot_pose))};
    ck_assert(tr.t && tr.p);
    for (size_t i = 0; i < rows; i++) {
        const double *r = d + 8 * i;
        tr.t[i] = r[0] - d[0]; /* seconds from the start (exact: same exponent) */
        rot_quat q = {r[4], r[5], r[6], r[7]};
        ck_assert_int_eq(rot_quat_normalize(&q, &tr.p[i].q), ROT_OK);
        tr.p[i].t = v3(r[1], r[2], r[3]);
    }
    free(d);
    return tr;
}

START_TEST(test_tum_decimated_spline_beats_slerp)
{
    traj tr = load_tum();
    const size_t step = 10;
    size_t nk = (tr.n - 1) / step + 1;
    double *kt = malloc(nk * sizeof *kt);
    rot_pose *kp = malloc(nk * sizeof *kp);
    ck_assert(kt && kp);
    size_t flips = 0;
    for (size_t i = 0; i < nk; i++) {
        kt[i] = tr.t[i * step];
        kp[i] = tr.p[i * step];
        if (i > 0 && rot_quat_dot(&kp[i].q, &kp[i - 1].q) < 0)
            flips++;
    }
    double rms_r[5] = {0}, rms_t[5] = {0};
    size_t cnt = 0;
    for (int k = 0; k < 4; k++) { /* SPLINE_RECURSIVE refuses 300 keys */
        rot_pose_curve *pc = make_curve(KINDS[k], ROT_POSE_DECOUPLED, kt, kp, nk, NULL);
        double sr = 0, st = 0;
        cnt = 0;
        for (size_t i = 0; i <= (nk - 1) * step; i++) {
            if (i % step == 0)
                continue;
            rot_pose p;
            ck_assert_int_eq(rot_pose_curve_eval(pc, tr.t[i], &p, NULL, NULL), ROT_OK);
            double er = rot_err(&p, &tr.p[i]), et = trans_err(&p, &tr.p[i]);
            sr += er * er;
            st += et * et;
            cnt++;
        }
        rms_r[k] = sqrt(sr / (double)cnt);
        rms_t[k] = sqrt(st / (double)cnt);
        rot_pose_curve_free(pc);
    }
    printf("tum fr1/xyz, every 10th of %zu poses as keys (%zu sign flips), %zu held out:\n",
           tr.n, flips, cnt);
    for (int k = 0; k < 4; k++)
        printf("  decoupled %-7s rms rotation %.3e rad, rms translation %.3e m\n", KIND_NAMES[k],
               rms_r[k], rms_t[k]);
    /* This copy has no sign flips between rows: make some (q -> -q on every
     * third key); the curve must not change. */
    for (size_t i = 0; i < nk; i += 3)
        kp[i].q = rot_i_qneg(kp[i].q);
    {
        rot_pose_curve *pc = make_curve(ROT_CURVE_SPLINE, ROT_POSE_DECOUPLED, kt, kp, nk, NULL);
        double sr = 0, st = 0;
        for (size_t i = 0; i <= (nk - 1) * step; i++) {
            if (i % step == 0)
                continue;
            rot_pose p;
            ck_assert_int_eq(rot_pose_curve_eval(pc, tr.t[i], &p, NULL, NULL), ROT_OK);
            double er = rot_err(&p, &tr.p[i]), et = trans_err(&p, &tr.p[i]);
            sr += er * er;
            st += et * et;
        }
        ck_assert_double_le(fabs(sqrt(sr / (double)cnt) - rms_r[3]), 1e-12 * rms_r[3]);
        ck_assert_double_le(fabs(sqrt(st / (double)cnt) - rms_t[3]), 1e-12 * rms_t[3]);
        rot_pose_curve_free(pc);
    }
    ck_assert_msg(rms_r[3] < rms_r[0], "spline rotation %g vs slerp %g", rms_r[3], rms_r[0]);
    ck_assert_msg(rms_t[3] < rms_t[0], "spline translation %g vs slerp %g", rms_t[3], rms_t[0]);
    free(kt);
    free(kp);
    free(tr.t);
    free(tr.p);
}
END_TEST

/* ---- screw mode, extrapolation, batches, n = 1 ---------------------------- */

START_TEST(test_screw_mode_matches_pairwise)
{
    t_rng rng = {44};
    double times[6];
    rot_pose keys[6];
    random_keys(&rng, 6, times, keys);
    rot_pose_curve *pc = make_curve(ROT_CURVE_SLERP, ROT_POSE_SCREW, times, keys, 6, NULL);
    ck_assert_int_eq(rot_pose_curve_get_mode(pc), ROT_POSE_SCREW);
    for (size_t i = 0; i + 1 < 6; i++)
        for (int j = 0; j <= 8; j++) {
            double s = j / 8.0, t = times[i] + s * (times[i + 1] - times[i]);
            rot_pose a, b;
            ck_assert_int_eq(rot_pose_curve_eval(pc, t, &a, NULL, NULL), ROT_OK);
            double sl = (t - times[i]) / (times[i + 1] - times[i]);
            ck_assert_int_eq(rot_pose_interpolate_screw(&keys[i], &keys[i + 1], sl, &b), ROT_OK);
            ck_assert_double_le(rot_err(&a, &b), 1e-14);
            ck_assert_double_le(trans_err(&a, &b), 1e-13);
        }
    rot_pose_curve_free(pc);
}
END_TEST

START_TEST(test_extrapolation_policies)
{
    t_rng rng = {45};
    double times[5];
    rot_pose keys[5];
    random_keys(&rng, 5, times, keys);
    rot_vec3 c = v3(0.1, 0.2, 0.3);
    for (int m = 0; m < 2; m++) {
        rot_pose_curve_options o;
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)m;
        o.body_point = c;
        rot_pose_curve *pc = NULL;
        /* CLAMP (default): the end poses, zero rates */
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, keys, 5, &o, &pc),
                         ROT_OK);
        rot_pose p;
        rot_vec3 vel, om;
        ck_assert_int_eq(rot_pose_curve_eval(pc, times[0] - 3.0, &p, &vel, &om), ROT_OK);
        ck_assert_double_le(rot_err(&p, &keys[0]), 1e-15);
        ck_assert_double_le(trans_err(&p, &keys[0]), 1e-15);
        ck_assert(t_vnorm(&vel) == 0.0 && t_vnorm(&om) == 0.0);
        ck_assert_int_eq(rot_pose_curve_eval(pc, times[4] + 3.0, &p, &vel, &om), ROT_OK);
        ck_assert_double_le(rot_err(&p, &keys[4]), 1e-13);
        ck_assert_double_le(trans_err(&p, &keys[4]), 1e-13);
        ck_assert(t_vnorm(&vel) == 0.0 && t_vnorm(&om) == 0.0);
        rot_pose_curve_free(pc);
        /* EXTEND: the end segment continues; rates stay those of the end
         * segment (constant for SLERP) */
        o.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, keys, 5, &o, &pc),
                         ROT_OK);
        rot_pose pin;
        rot_vec3 vin, win, vout;
        double tin = times[4] - 0.1, tout = times[4] + 0.5;
        ck_assert_int_eq(rot_pose_curve_eval(pc, tin, &pin, &vin, &win), ROT_OK);
        ck_assert_int_eq(rot_pose_curve_eval(pc, tout, &p, &vout, &om), ROT_OK);
        ck_assert_double_le(t_vec_diff(&om, &win), 1e-13);
        if (m == 0) {
            /* the body point moves on at its constant end velocity */
            rot_vec3 bin = rot_i_add(pin.t, rotate(pin.q, c));
            rot_vec3 bout = rot_i_add(p.t, rotate(p.q, c));
            rot_vec3 bv = rot_i_add(vin, rotate(pin.q, rot_i_cross(win, c)));
            rot_vec3 want = rot_i_add(bin, rot_i_scale(bv, tout - tin));
            ck_assert_double_le(t_vec_diff(&bout, &want), 1e-12);
        }
        /* the rotation continues on the same geodesic */
        rot_quat qexp;
        rot_vec3 step = rot_i_scale(win, tout - tin);
        rot_quat_from_rotvec(&step, &qexp);
        rot_quat qw = rot_i_qmul(pin.q, qexp);
        ck_assert_double_le(rot_quat_distance(&qw, &p.q), 1e-13);
        rot_pose_curve_free(pc);
        /* ERROR: refused, untouched */
        o.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_ERROR;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, keys, 5, &o, &pc),
                         ROT_OK);
        rot_pose sent = {{7, 7, 7, 7}, {7, 7, 7}}, q = sent;
        rot_vec3 vs = {8, 8, 8}, ws = {9, 9, 9};
        ck_assert_int_eq(rot_pose_curve_eval(pc, times[0] - 1e-9, &q, &vs, &ws), ROT_EDOM);
        ck_assert_int_eq(rot_pose_curve_eval(pc, times[4] + 1e-9, &q, &vs, &ws), ROT_EDOM);
        ck_assert_mem_eq(&q, &sent, sizeof q);
        ck_assert(vs.x == 8 && ws.x == 9);
        ck_assert_int_eq(rot_pose_curve_eval(pc, times[4], &q, &vs, &ws), ROT_OK);
        rot_pose_curve_free(pc);
        /* EXTEND is bounded (ROT_CURVE_EXTEND_MAX end-segment lengths), also
         * in eval_n after more than one internal chunk: nothing written */
        o.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, keys, 5, &o, &pc),
                         ROT_OK);
        double h = times[4] - times[3];
        double far = times[4] + 1.01 * ROT_CURVE_EXTEND_MAX * h;
        double near_ = times[4] + 0.99 * ROT_CURVE_EXTEND_MAX * h;
        q = sent;
        ck_assert_int_eq(rot_pose_curve_eval(pc, far, &q, &vs, &ws), ROT_ERANGE);
        ck_assert_mem_eq(&q, &sent, sizeof q);
        ck_assert_int_eq(rot_pose_curve_eval(pc, near_, &q, NULL, NULL), ROT_OK);
        enum { NT = 150 };
        double tt[NT];
        rot_pose ps[NT];
        for (int i = 0; i < NT; i++) {
            tt[i] = times[0] + (times[4] - times[0]) * i / (double)NT;
            ps[i] = sent;
        }
        tt[NT - 1] = far;
        ck_assert_int_eq(rot_pose_curve_eval_n(pc, tt, NT, ps, NULL, NULL), ROT_ERANGE);
        for (int i = 0; i < NT; i++)
            ck_assert_mem_eq(&ps[i], &sent, sizeof sent);
        ck_assert_int_eq(rot_pose_curve_eval_n(pc, tt, SIZE_MAX / 16, ps, NULL, NULL),
                         ROT_EINVAL);
        rot_pose_curve_free(pc);
    }
}
END_TEST

START_TEST(test_eval_n_matches_eval)
{
    t_rng rng = {46};
    double times[8];
    rot_pose keys[8];
    random_keys(&rng, 8, times, keys);
    rot_vec3 c = v3(-0.3, 0.1, 0.25);
    enum { NS = 301 };
    static double ts[NS];
    static rot_pose pa[NS];
    static rot_vec3 va[NS], wa[NS];
    double span = times[7] - times[0];
    for (int order = 0; order < 2; order++) {
        for (int i = 0; i < NS; i++) {
            double u = order == 0 ? (double)i / (NS - 1) : t_rng_uniform(&rng);
            ts[i] = times[0] - 0.1 * span + 1.2 * span * u;
        }
        for (int m = 0; m < 2; m++)
            for (int k = 0; k < 5; k++) {
                if (m == 1 && k > 0)
                    break;
                rot_pose_curve *pc =
                    make_curve(KINDS[k], (rot_pose_mode)m, times, keys, nkeys(KINDS[k], 8), &c);
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, NS, pa, va, wa), ROT_OK);
                for (int i = 0; i < NS; i++) {
                    rot_pose p;
                    rot_vec3 v, w;
                    ck_assert_int_eq(rot_pose_curve_eval(pc, ts[i], &p, &v, &w), ROT_OK);
                    /* rot_curve_eval and rot_curve_eval_n may round
                     * differently (a few ulps); the rest is the same code */
                    ck_assert_double_le(t_quat_diff(&p.q, &pa[i].q), 4 * EPS);
                    ck_assert_msg(t_vec_diff(&p.t, &pa[i].t) <= 16 * EPS,
                                  "order %d mode %d %s t[%d] = %g: t off by %g", order, m,
                                  KIND_NAMES[k], i, ts[i], t_vec_diff(&p.t, &pa[i].t));
                    ck_assert_double_le(t_vec_diff(&v, &va[i]), 1e-14);
                    ck_assert_double_le(t_vec_diff(&w, &wa[i]), 1e-14);
                }
                /* without rates */
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, NS, pa, NULL, NULL), ROT_OK);
                for (int i = 0; i < NS; i++) {
                    rot_pose p;
                    ck_assert_int_eq(rot_pose_curve_eval(pc, ts[i], &p, NULL, NULL), ROT_OK);
                    ck_assert_double_le(t_quat_diff(&p.q, &pa[i].q), 4 * EPS);
                    ck_assert_double_le(t_vec_diff(&p.t, &pa[i].t), 16 * EPS);
                }
                /* one bad time: nothing written */
                double keep = ts[NS / 2];
                ts[NS / 2] = ROT_NAN;
                rot_pose sent = {{5, 5, 5, 5}, {5, 5, 5}};
                for (int i = 0; i < NS; i++)
                    pa[i] = sent;
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, NS, pa, va, wa), ROT_EDOM);
                for (int i = 0; i < NS; i++)
                    ck_assert_mem_eq(&pa[i], &sent, sizeof sent);
                ts[NS / 2] = keep;
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, 0, NULL, NULL, NULL), ROT_OK);
                ck_assert_int_eq(rot_pose_curve_eval_n(NULL, ts, NS, pa, NULL, NULL), ROT_EINVAL);
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, NULL, NS, pa, NULL, NULL), ROT_EINVAL);
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, NS, NULL, NULL, NULL), ROT_EINVAL);
                rot_pose_curve_free(pc);
            }
    }
}
END_TEST

/* The rotations of a DECOUPLED curve's eval_n are rot_curve_eval_n's, bit
 * for bit (the header's implementation notes): a rotation curve built with
 * the same kind, times, keys and rotation options, evaluated at the same
 * times. Several thousand samples over few segments (long runs, so the
 * batch paths' restarts and the 64-sample blocks matter), uniform times
 * (t_k = t_0 + k dt, rounded) and jittered ones (restarts by jitter), some
 * of them outside the domain; without rates, and with omega (which the
 * pose asks its rotation for), with and without a body point. */
START_TEST(test_eval_n_rotations_equal_curve_eval_n)
{
    enum { NS = 4099, NK = 6 };
    static double ts[NS];
    static rot_pose pa[NS];
    static rot_vec3 wa[NS], wb[NS], va[NS];
    static rot_quat qb[NS];
    t_rng rng = {91};
    double times[NK];
    rot_pose keys[NK];
    rot_quat kq[NK];
    random_keys(&rng, NK, times, keys);
    for (int i = 0; i < NK; i++)
        kq[i] = keys[i].q;
    const rot_curve_kind kinds[4] = {ROT_CURVE_SLERP, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD,
                                     ROT_CURVE_SPLINE};
    rot_vec3 body = v3(0.4, -0.3, 0.2);
    size_t compared = 0;
    for (int jitter = 0; jitter < 2; jitter++) {
        double t0 = times[0], span = times[NK - 1] - times[0];
        double dt = 1.1 * span / (NS - 1);
        for (int i = 0; i < NS; i++) {
            ts[i] = t0 - 0.05 * span + i * dt;
            if (jitter)
                ts[i] += (t_rng_uniform(&rng) - 0.5) * (i % 7 == 3 ? 0.5 * dt : 1e-9 * dt);
        }
        for (int k = 0; k < 4; k++)
            for (int bp = 0; bp < 2; bp++) {
                rot_pose_curve *pc = make_curve(kinds[k], ROT_POSE_DECOUPLED, times, keys, NK,
                                                bp ? &body : NULL);
                rot_curve *rc = NULL;
                ck_assert_int_eq(rot_curve_create(kinds[k], times, kq, NK, &rc), ROT_OK);
                /* no rates */
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, NS, pa, NULL, NULL), ROT_OK);
                ck_assert_int_eq(rot_curve_eval_n(rc, ts, NS, qb, NULL, NULL), ROT_OK);
                for (int i = 0; i < NS; i++)
                    ck_assert_msg(memcmp(&pa[i].q, &qb[i], sizeof qb[i]) == 0,
                                  "%s jitter %d body %d, no rates: sample %d differs by %g",
                                  KIND_NAMES[k], jitter, bp, i, t_quat_diff(&pa[i].q, &qb[i]));
                /* omega (and the velocity, which with a body point needs
                 * omega too) */
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, NS, pa, va, wa), ROT_OK);
                ck_assert_int_eq(rot_curve_eval_n(rc, ts, NS, qb, wb, NULL), ROT_OK);
                for (int i = 0; i < NS; i++) {
                    ck_assert_msg(memcmp(&pa[i].q, &qb[i], sizeof qb[i]) == 0,
                                  "%s jitter %d body %d, omega: sample %d differs by %g",
                                  KIND_NAMES[k], jitter, bp, i, t_quat_diff(&pa[i].q, &qb[i]));
                    ck_assert(memcmp(&wa[i], &wb[i], sizeof wb[i]) == 0);
                }
                compared += 2 * NS;
                rot_curve_free(rc);
                rot_pose_curve_free(pc);
            }
    }
    ck_assert_uint_eq(compared, 2u * 4u * 2u * 2u * NS);
}
END_TEST

/* With a body point c the pose is (q, p - R(q) c) and its velocity
 * dp/dt - R(q) (omega x c) (the header's DECOUPLED definition), where p is
 * the body point's curve through the key positions t_k + R(q_k) c. So a
 * curve with body point c and one with body point 0 through those key
 * positions (made here with rot_quat_rotate) have the same rotations,
 * omegas and position cubics, and eval_n of the first must be the
 * composition of the second's outputs, formed here with rot_quat_rotate
 * and the cross product transcribed from its definition: bit for bit (the
 * batch paths form R(q) c for two samples at a time in lanes with the
 * operations of the per-sample path, which is rot_quat_rotate's). Every
 * pose kind, sorted times with runs of both parities inside segments,
 * samples outside the domain (CLAMP and EXTEND) and exactly on the knots,
 * with and without rates. STEP's eval_n is also rot_pose_curve_eval's at
 * every sample, bit for bit. */
START_TEST(test_eval_n_body_point_composition)
{
    enum { NK = 9, NS = 1001 };
    static double ts[NS];
    static rot_pose pa[NS], pb[NS];
    static rot_vec3 va[NS], vb[NS], wa[NS], wb[NS];
    t_rng rng = {1414};
    double times[NK];
    rot_pose keys[NK], moved[NK];
    random_keys(&rng, NK, times, keys);
    const rot_vec3 c = v3(0.37, -1.25, 0.5);
    for (int i = 0; i < NK; i++) {
        moved[i].q = keys[i].q;
        moved[i].t = rot_i_add(keys[i].t, rotate(keys[i].q, c));
    }
    double span = times[NK - 1] - times[0];
    for (int i = 0; i < NS; i++) {
        ts[i] = times[0] - 0.03 * span + 1.06 * span * i / (NS - 1.0);
        if (i % 111 == 5) /* runs of odd and even lengths, knots exactly */
            ts[i] = times[(i / 111) % NK];
    }
    for (int a = 1; a < NS; a++) /* sorted (the knots inserted above) */
        for (int b = a; b > 0 && ts[b - 1] > ts[b]; b--) {
            double x = ts[b];
            ts[b] = ts[b - 1];
            ts[b - 1] = x;
        }
    size_t checked = 0;
    FOR_KINDS_WITH_STEP(kind)
        for (int ext = 0; ext < 2; ext++) {
            size_t n = kind == ROT_CURVE_SPLINE_RECURSIVE ? 4 : NK;
            rot_pose_curve_options o = ROT_POSE_CURVE_OPTIONS_INIT;
            o.rotation.extrapolate =
                ext ? ROT_CURVE_EXTRAPOLATE_EXTEND : ROT_CURVE_EXTRAPOLATE_CLAMP;
            rot_pose_curve *p0 = NULL, *pc = NULL;
            ck_assert_int_eq(rot_pose_curve_create_ex((rot_curve_kind)kind, times, moved, n, &o,
                                                      &p0),
                             ROT_OK);
            o.body_point = c;
            ck_assert_int_eq(
                rot_pose_curve_create_ex((rot_curve_kind)kind, times, keys, n, &o, &pc), ROT_OK);
            for (int rates = 0; rates < 2; rates++) {
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, NS, pa, rates ? va : NULL,
                                                       rates ? wa : NULL),
                                 ROT_OK);
                /* rates asked of both or neither: the rotation curve's
                 * omega asked in both or neither, so the same rotations */
                ck_assert_int_eq(rot_pose_curve_eval_n(p0, ts, NS, pb, rates ? vb : NULL,
                                                       rates ? wb : NULL),
                                 ROT_OK);
                for (int i = 0; i < NS; i++) {
                    ck_assert_msg(memcmp(&pa[i].q, &pb[i].q, sizeof pa[i].q) == 0,
                                  "kind %d ext %d rates %d sample %d: q differs", kind, ext,
                                  rates, i);
                    rot_vec3 want = rot_i_sub(pb[i].t, rotate(pb[i].q, c));
                    ck_assert_msg(memcmp(&pa[i].t, &want, sizeof want) == 0,
                                  "kind %d ext %d rates %d t[%d] = %.17g: t differs by %g", kind,
                                  ext, rates, i, ts[i], t_vec_diff(&pa[i].t, &want));
                    if (!rates)
                        continue;
                    rot_vec3 w = wb[i];
                    rot_vec3 wxc = v3(w.y * c.z - w.z * c.y, w.z * c.x - w.x * c.z,
                                      w.x * c.y - w.y * c.x);
                    rot_vec3 vwant = rot_i_sub(vb[i], rotate(pb[i].q, wxc));
                    ck_assert_msg(memcmp(&va[i], &vwant, sizeof vwant) == 0,
                                  "kind %d ext %d sample %d: velocity differs by %g", kind, ext,
                                  i, t_vec_diff(&va[i], &vwant));
                    ck_assert(memcmp(&wa[i], &wb[i], sizeof wb[i]) == 0);
                    checked++;
                    if (kind != ROT_CURVE_STEP)
                        continue;
                    /* STEP: eval_n copies the pose over a segment's samples;
                     * rot_pose_curve_eval's at each (no batch rounding: the
                     * rotation is a key) */
                    rot_pose pe;
                    rot_vec3 ve, we;
                    ck_assert_int_eq(rot_pose_curve_eval(pc, ts[i], &pe, &ve, &we), ROT_OK);
                    ck_assert(memcmp(&pe.q, &pa[i].q, sizeof pe.q) == 0);
                    ck_assert(memcmp(&pe.t, &pa[i].t, sizeof pe.t) == 0);
                    ck_assert(memcmp(&ve, &va[i], sizeof ve) == 0);
                    ck_assert(memcmp(&we, &wa[i], sizeof we) == 0);
                }
            }
            rot_pose_curve_free(p0);
            rot_pose_curve_free(pc);
        }
    ck_assert_uint_eq(checked, 6u * 2u * NS); /* six pose kinds, two extrapolations */
}
END_TEST

/* With the body point at the origin a DECOUPLED pose's translation is the
 * position cubic alone (the header's definition), which eval and eval_n
 * both form with cubic.h's Horner operations at u = t - t_i of the same
 * segment: so eval_n's translation and velocity must be rot_pose_curve_eval's
 * bit for bit, whatever batch path (lanes of 2 or 4, with the last group
 * of a run overlapping the one before) writes them. Runs of 1 to 11
 * samples per segment (every remainder modulo 4), a run longer than a
 * 64-sample block, samples on knots and outside the domain, every pose
 * kind, with and without rates; each target forced by the _isa_ variants. */
START_TEST(test_eval_n_body_origin_positions_equal_eval)
{
    enum { NK = 14, NS = 300 };
    static double ts[NS];
    static rot_pose pa[NS];
    static rot_vec3 va[NS], wa[NS];
    t_rng rng = {2718};
    double times[NK];
    rot_pose keys[NK];
    random_keys(&rng, NK, times, keys);
    size_t ns = 0;
    ts[ns++] = times[0] - 0.25 * (times[1] - times[0]);
    for (int i = 0; i + 1 < NK && ns < NS; i++) {
        /* segment i: 1 .. 11 samples, the 12th segment 90 (past a block) */
        int per = i == 11 ? 90 : 1 + (i * 5) % 11;
        double h = times[i + 1] - times[i];
        for (int j = 0; j < per && ns < NS; j++)
            ts[ns++] = j == 0 && i % 3 == 0 ? times[i] : times[i] + h * (j + 0.5) / per;
    }
    ts[ns++] = times[NK - 1];
    ts[ns++] = times[NK - 1] + 0.3 * (times[NK - 1] - times[NK - 2]);
    ck_assert_uint_lt(ns, NS);
    size_t checked = 0;
    FOR_KINDS_WITH_STEP(kind)
        for (int ext = 0; ext < 2; ext++) {
            size_t n = kind == ROT_CURVE_SPLINE_RECURSIVE ? 5 : NK;
            size_t m = ns;
            if (n < NK) /* the samples up to t_{n-1}, plus one beyond */
                for (m = 0; m < ns && ts[m] <= times[n - 1]; m++) {
                }
            rot_pose_curve_options o = ROT_POSE_CURVE_OPTIONS_INIT;
            o.rotation.extrapolate =
                ext ? ROT_CURVE_EXTRAPOLATE_EXTEND : ROT_CURVE_EXTRAPOLATE_CLAMP;
            rot_pose_curve *pc = NULL;
            ck_assert_int_eq(
                rot_pose_curve_create_ex((rot_curve_kind)kind, times, keys, n, &o, &pc), ROT_OK);
            for (int rates = 0; rates < 2; rates++) {
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, m, pa, rates ? va : NULL,
                                                       rates ? wa : NULL),
                                 ROT_OK);
                for (size_t i = 0; i < m; i++) {
                    rot_pose pe;
                    rot_vec3 ve, we;
                    ck_assert_int_eq(rot_pose_curve_eval(pc, ts[i], &pe, &ve, &we), ROT_OK);
                    ck_assert_msg(memcmp(&pe.t, &pa[i].t, sizeof pe.t) == 0,
                                  "kind %d ext %d rates %d t[%zu] = %.17g: t differs by %g",
                                  kind, ext, rates, i, ts[i], t_vec_diff(&pe.t, &pa[i].t));
                    if (rates)
                        ck_assert_msg(memcmp(&ve, &va[i], sizeof ve) == 0,
                                      "kind %d ext %d sample %zu: velocity differs by %g", kind,
                                      ext, i, t_vec_diff(&ve, &va[i]));
                    checked++;
                }
            }
            rot_pose_curve_free(pc);
        }
    ck_assert_uint_gt(checked, 6u * 2u * 2u * 40u);
}
END_TEST

/* Segment search at random, sorted and reversed times over very uneven
 * knots (geometric spacing over six decades): a piecewise linear path
 * (SLERP kind, identity rotations) must equal the linear interpolation of
 * the segment found here by a plain scan. */
/* SLERP, body point at the origin (eval_n's fused AVX2 pass there): runs
 * of every length 1 .. 11 per segment (so runs end at every lane of a
 * group of four, and on a group's edge), a constant segment (two equal
 * keys), calls starting at offsets 0 .. 5 of the times: the rotations and
 * rates are rot_curve_eval_n's of the rotation curve at the same times,
 * the positions and velocities rot_pose_curve_eval's (the same cubic
 * operations; the rotation not involved), bit for bit. */
START_TEST(test_eval_n_slerp_origin_run_ends)
{
    enum { NK = 13, NS = 140 };
    double times[NK], ts[NS];
    rot_pose keys[NK];
    rot_quat kq[NK], qb[NS];
    rot_pose pa[NS];
    rot_vec3 va[NS], wa[NS], wb[NS];
    t_rng rng = {2027};
    random_keys(&rng, NK, times, keys);
    keys[5].q = keys[4].q; /* segment 4 constant */
    for (int i = 0; i < NK; i++)
        kq[i] = keys[i].q;
    /* segment i gets 1 + (i % 11) samples, spread inside it */
    int m = 0;
    for (int i = 0; i + 1 < NK && m < NS; i++) {
        int per = 1 + i % 11;
        for (int j = 0; j < per && m < NS; j++)
            ts[m++] = times[i] + (times[i + 1] - times[i]) * (j + 0.25) / per;
    }
    ts[m++] = times[NK - 1];
    for (int tr = 0; tr < 2; tr++) {
        rot_pose_curve_options o = ROT_POSE_CURVE_OPTIONS_INIT;
        o.translation = tr ? ROT_POSE_TRANSLATION_SPLINE : ROT_POSE_TRANSLATION_LINEAR;
        rot_pose_curve *pc = NULL;
        rot_curve *rc = NULL;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, keys, NK, &o, &pc),
                         ROT_OK);
        ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SLERP, times, kq, NK, &o.rotation, &rc),
                         ROT_OK);
        for (int off = 0; off < 6; off++)
            for (int rates = 0; rates < 2; rates++) {
                size_t cnt = (size_t)(m - off);
                ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts + off, cnt, pa, rates ? va : NULL,
                                                       rates ? wa : NULL),
                                 ROT_OK);
                ck_assert_int_eq(rot_curve_eval_n(rc, ts + off, cnt, qb, rates ? wb : NULL, NULL),
                                 ROT_OK);
                for (size_t i = 0; i < cnt; i++) {
                    ck_assert_msg(memcmp(&pa[i].q, &qb[i], sizeof qb[i]) == 0,
                                  "tr %d off %d rates %d sample %zu: q differs", tr, off, rates,
                                  i);
                    rot_pose pe;
                    rot_vec3 ve, we;
                    ck_assert_int_eq(rot_pose_curve_eval(pc, ts[off + (int)i], &pe, &ve, &we),
                                     ROT_OK);
                    ck_assert_msg(memcmp(&pa[i].t, &pe.t, sizeof pe.t) == 0,
                                  "tr %d off %d rates %d sample %zu: t differs by %g", tr, off,
                                  rates, i, t_vec_diff(&pa[i].t, &pe.t));
                    if (!rates)
                        continue;
                    ck_assert(memcmp(&wa[i], &wb[i], sizeof wb[i]) == 0);
                    ck_assert_msg(memcmp(&va[i], &ve, sizeof ve) == 0,
                                  "tr %d off %d sample %zu: velocity differs by %g", tr, off, i,
                                  t_vec_diff(&va[i], &ve));
                }
            }
        rot_pose_curve_free(pc);
        rot_curve_free(rc);
    }
}
END_TEST

START_TEST(test_segment_search)
{
    enum { NK = 300, NS = 2000 };
    static double kt[NK], ts[NS];
    static rot_pose kp[NK], out[NS];
    t_rng rng = {47};
    for (int i = 0; i < NK; i++) {
        kt[i] = -1.0 + pow(10.0, 6.0 * i / (NK - 1.0)) + 1e-3 * i;
        kp[i].q = rot_i_quat(0, 0, 0, 1);
        kp[i].t = v3(t_rng_normal(&rng), t_rng_normal(&rng), t_rng_normal(&rng));
    }
    rot_pose_curve *pc = make_curve(ROT_CURVE_SLERP, ROT_POSE_DECOUPLED, kt, kp, NK, NULL);
    for (int order = 0; order < 3; order++) {
        for (int j = 0; j < NS; j++) {
            double u = t_rng_uniform(&rng);
            /* log-uniform so every decade of knots is visited */
            ts[j] = -1.0 + pow(10.0, 6.0 * u);
            if (j % 97 == 0)
                ts[j] = kt[(j / 97) % NK]; /* exactly on knots */
        }
        if (order > 0)
            for (int a = 1; a < NS; a++) /* insertion sort, then maybe reverse */
                for (int b = a; b > 0 && ts[b - 1] > ts[b]; b--) {
                    double x = ts[b];
                    ts[b] = ts[b - 1];
                    ts[b - 1] = x;
                }
        if (order == 2)
            for (int a = 0; a < NS / 2; a++) {
                double x = ts[a];
                ts[a] = ts[NS - 1 - a];
                ts[NS - 1 - a] = x;
            }
        ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, NS, out, NULL, NULL), ROT_OK);
        for (int j = 0; j < NS; j++) {
            int i = 0;
            while (i < NK - 2 && ts[j] >= kt[i + 1])
                i++;
            double f = (ts[j] - kt[i]) / (kt[i + 1] - kt[i]);
            rot_vec3 want = rot_i_add(kp[i].t, rot_i_scale(rot_i_sub(kp[i + 1].t, kp[i].t), f));
            rot_pose one;
            ck_assert_int_eq(rot_pose_curve_eval(pc, ts[j], &one, NULL, NULL), ROT_OK);
            ck_assert_mem_eq(&one.t, &out[j].t, sizeof one.t); /* same code */
            ck_assert_msg(t_vec_diff(&one.t, &want) <= 1e-12, "order %d t = %.17g: off by %g",
                          order, ts[j], t_vec_diff(&one.t, &want));
        }
    }
    rot_pose_curve_free(pc);
}
END_TEST

START_TEST(test_single_key)
{
    double t0 = 2.0;
    rot_pose key = {{0.1, 0.2, 0.3, 0.9}, {1, 2, 3}};
    rot_quat qn;
    rot_quat_normalize(&key.q, &qn);
    for (int m = 0; m < 2; m++) {
        rot_pose_curve *pc = make_curve(ROT_CURVE_SLERP, (rot_pose_mode)m, &t0, &key, 1, NULL);
        ck_assert_uint_eq(rot_pose_curve_key_count(pc), 1);
        double a, b;
        rot_pose_curve_domain(pc, &a, &b);
        ck_assert(a == 2.0 && b == 2.0);
        for (int i = -2; i <= 2; i++) {
            rot_pose p;
            rot_vec3 v, w;
            ck_assert_int_eq(rot_pose_curve_eval(pc, t0 + i, &p, &v, &w), ROT_OK);
            ck_assert_double_le(t_quat_diff(&p.q, &qn), 1e-15);
            ck_assert_mem_eq(&p.t, &key.t, sizeof p.t);
            ck_assert(t_vnorm(&v) == 0.0 && t_vnorm(&w) == 0.0);
        }
        rot_pose_curve_free(pc);
    }
}
END_TEST

START_TEST(test_create_bad_input)
{
    double times[4] = {0, 1, 2, 3};
    rot_pose keys[4];
    for (int i = 0; i < 4; i++) {
        keys[i].q = quat_aa(v3(0, 0, 1), 0.3 * i);
        keys[i].t = v3(i, 0, 0);
    }
    rot_pose_curve *sentinel = (rot_pose_curve *)(void *)&keys[0], *pc = sentinel;
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_SPLINE, NULL, keys, 4, &pc), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_SPLINE, times, NULL, 4, &pc), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_SPLINE, times, keys, 4, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_SPLINE, times, keys, 0, &pc), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_create((rot_curve_kind)7, times, keys, 4, &pc), ROT_EINVAL);
    rot_pose_curve_options o;
    ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
    o.mode = ROT_POSE_SCREW;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE, times, keys, 4, &o, &pc),
                     ROT_EINVAL);
    o.mode = (rot_pose_mode)5;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, keys, 4, &o, &pc),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
    o.version = 99;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, keys, 4, &o, &pc),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
    o.rotation.end = ROT_CURVE_END_PERIODIC;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE, times, keys, 2, &o, &pc),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
    o.body_point.y = ROT_NAN;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, keys, 4, &o, &pc),
                     ROT_EDOM);
    ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
    o.rotation.end = ROT_CURVE_END_CLAMPED;
    o.velocity_end.z = (double)INFINITY;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE, times, keys, 4, &o, &pc),
                     ROT_EDOM);
    double bt[4] = {0, 1, 1, 3};
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_SLERP, bt, keys, 4, &pc), ROT_EDOM);
    bt[2] = ROT_NAN;
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_SLERP, bt, keys, 4, &pc), ROT_EDOM);
    for (int m = 0; m < 2; m++) {
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)m;
        rot_pose bk[4];
        memcpy(bk, keys, sizeof bk);
        bk[1].t.y = ROT_NAN;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, bk, 4, &o, &pc),
                         ROT_EDOM);
        memcpy(bk, keys, sizeof bk);
        bk[2].q = rot_i_quat(0, 0, 0, 0);
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, bk, 4, &o, &pc),
                         ROT_EDOM);
        bk[2].q = rot_i_quat(0, ROT_NAN, 0, 1);
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, times, bk, 4, &o, &pc),
                         ROT_EDOM);
    }
    /* spacings below ROT_CURVE_MIN_SPACING: ROT_ERANGE in both modes */
    double tiny[4] = {0, 1e-300, 1, 2};
    for (int m = 0; m < 2; m++) {
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)m;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, tiny, keys, 4, &o, &pc),
                         ROT_ERANGE);
    }
    /* a huge n is refused before any array is read */
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_SLERP, times, keys, SIZE_MAX / 8, &pc),
                     ROT_EINVAL);
    ck_assert_ptr_eq(pc, sentinel);
    /* eval with bad arguments */
    pc = make_curve(ROT_CURVE_SPLINE, ROT_POSE_DECOUPLED, times, keys, 4, NULL);
    rot_pose ps = {{4, 4, 4, 4}, {4, 4, 4}}, p = ps;
    ck_assert_int_eq(rot_pose_curve_eval(NULL, 1.0, &p, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_eval(pc, 1.0, NULL, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_eval(pc, ROT_NAN, &p, NULL, NULL), ROT_EDOM);
    ck_assert_int_eq(rot_pose_curve_eval(pc, (double)INFINITY, &p, NULL, NULL), ROT_EDOM);
    ck_assert_mem_eq(&p, &ps, sizeof p);
    rot_pose_curve_free(pc);
    rot_pose_curve_free(NULL);
    ck_assert_int_eq(rot_pose_curve_options_init(NULL, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    ck_assert_uint_eq(rot_pose_curve_key_count(NULL), 0);
}
END_TEST

/* ---- smoothing and mean ------------------------------------------------- */

/* Samples of the free rigid body at a uniform rate: its centre of mass
 * moves uniformly on a line and its rotation uniformly on a geodesic, so a
 * symmetric kernel reproduces the interior poses when the body point is the
 * centre of mass, whatever the rotation method; with the origin as body
 * point the averaged origin leaves its (curved) path. */
START_TEST(test_smooth_free_body)
{
    free_body b = the_body();
    enum { N = 40 };
    rot_pose in[N], out[N], out0[N];
    for (int i = 0; i < N; i++)
        in[i] = body_pose(&b, 0.1 * i);
    double w[7];
    ck_assert_int_eq(rot_smooth_kernel_binomial(7, w), ROT_OK);
    for (int m = 0; m < 3; m++) {
        ck_assert_int_eq(rot_pose_smooth((rot_smooth_method)m, in, N, w, 7, &b.c, NULL, out, NULL),
                         ROT_OK);
        ck_assert_int_eq(
            rot_pose_smooth((rot_smooth_method)m, in, N, w, 7, NULL, NULL, out0, NULL), ROT_OK);
        double er = 0, et = 0, et0 = 0;
        for (int i = 3; i < N - 3; i++) {
            er = fmax(er, rot_err(&out[i], &in[i]));
            et = fmax(et, trans_err(&out[i], &in[i]));
            et0 = fmax(et0, trans_err(&out0[i], &in[i]));
        }
        ck_assert_msg(er <= 1e-13 && et <= 1e-13, "method %d: %g %g", m, er, et);
        ck_assert_msg(et0 > 1e-3, "method %d: origin error only %g", m, et0);
    }
}
END_TEST

/* Translation smoothing is the convolution with the truncated,
 * renormalised kernel; the rotation part is rot_smooth_ex's output bit for
 * bit; out may alias in. */
START_TEST(test_smooth_convolution)
{
    t_rng rng = {51};
    enum { N = 25 };
    rot_pose in[N], out[N];
    rot_quat qi[N], qo[N];
    rot_vec3 c = v3(0.2, -0.1, 0.4);
    rot_quat q = t_rng_quat(&rng);
    for (int i = 0; i < N; i++) {
        rot_vec3 st = v3(0.1 * t_rng_normal(&rng), 0.1 * t_rng_normal(&rng),
                         0.1 * t_rng_normal(&rng));
        rot_quat dq;
        rot_quat_from_rotvec(&st, &dq);
        q = rot_i_qmul(q, dq);
        in[i].q = (i % 4 == 1) ? rot_i_qneg(q) : q;
        in[i].t = v3(t_rng_normal(&rng), t_rng_normal(&rng), t_rng_normal(&rng));
        qi[i] = in[i].q;
    }
    const double w[5] = {0.1, 0.2, 0.4, 0.2, 0.1};
    for (int m = 0; m < 3; m++) {
        ck_assert_int_eq(rot_smooth_ex((rot_smooth_method)m, qi, N, w, 5, NULL, qo, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_smooth((rot_smooth_method)m, in, N, w, 5, &c, NULL, out, NULL),
                         ROT_OK);
        for (int k = 0; k < N; k++) {
            ck_assert_mem_eq(&out[k].q, &qo[k], sizeof qo[k]);
            rot_vec3 s = v3(0, 0, 0);
            double ws = 0;
            for (int j = 0; j < 5; j++) {
                int i = k + j - 2;
                if (i < 0 || i >= N)
                    continue;
                s = rot_i_add(s, rot_i_scale(rot_i_add(in[i].t, rotate(in[i].q, c)), w[j]));
                ws += w[j];
            }
            rot_vec3 want = rot_i_sub(rot_i_scale(s, 1.0 / ws), rotate(qo[k], c));
            ck_assert_double_le(t_vec_diff(&out[k].t, &want), 1e-14);
        }
        rot_pose al[N];
        memcpy(al, in, sizeof al);
        ck_assert_int_eq(rot_pose_smooth((rot_smooth_method)m, al, N, w, 5, &c, NULL, al, NULL),
                         ROT_OK);
        ck_assert_mem_eq(al, out, sizeof al);
    }
}
END_TEST

START_TEST(test_smooth_bad_input)
{
    enum { N = 6 };
    rot_pose in[N], out[N], sent[N];
    for (int i = 0; i < N; i++) {
        in[i].q = quat_aa(v3(1, 0, 0), 0.1 * i);
        in[i].t = v3(i, 0, 0);
        sent[i].q = rot_i_quat(6, 6, 6, 6);
        sent[i].t = v3(6, 6, 6);
    }
    memcpy(out, sent, sizeof out);
    const double w[3] = {1, 0, 0};
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, NULL, N, NULL, 3, NULL, NULL, out, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, in, N, NULL, 3, NULL, NULL, NULL, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, in, 0, NULL, 3, NULL, NULL, out, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, in, N, NULL, 4, NULL, NULL, out, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth((rot_smooth_method)9, in, N, NULL, 3, NULL, NULL, out, NULL),
                     ROT_EINVAL);
    rot_vec3 badc = {0, ROT_NAN, 0};
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, in, N, NULL, 3, &badc, NULL, out, NULL),
                     ROT_EDOM);
    rot_smooth_info info;
    /* the truncated kernel {1, 0, 0} has no weight at k = 0 */
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, in, N, w, 3, NULL, NULL, out, &info),
                     ROT_EDOM);
    ck_assert_uint_eq(info.index, 0);
    rot_pose b[N];
    memcpy(b, in, sizeof b);
    b[3].t.z = (double)INFINITY;
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_SVD, b, N, NULL, 3, NULL, NULL, out, NULL),
                     ROT_EDOM);
    memcpy(b, in, sizeof b);
    b[2].q = rot_i_quat(0, 0, 0, 0);
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_KARCHER, b, N, NULL, 3, NULL, NULL, out, NULL),
                     ROT_EDOM);
    /* counts and widths whose byte counts overflow: refused before reading */
    ck_assert_int_eq(
        rot_pose_smooth(ROT_SMOOTH_QUAT, in, SIZE_MAX / 64, NULL, 3, NULL, NULL, out, NULL),
        ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, in, N, w, SIZE_MAX, NULL, NULL, out, NULL),
                     ROT_EINVAL);
    ck_assert_mem_eq(out, sent, sizeof out);
}
END_TEST

/* Extreme weights (subnormal, or a sum that overflows) give the same pose
 * mean as equal unit weights, as rot_mean promises for the rotation (found
 * by fuzz_pose: subnormal weights gave ROT_EDOM, 1/sum overflowed). */
START_TEST(test_pose_mean_extreme_weights)
{
    rot_pose p[3];
    for (int k = 0; k < 3; k++) {
        rot_vec3 v = {0.1 * k, -0.2 * k, 0.05};
        rot_quat_from_rotvec(&v, &p[k].q);
        p[k].t = (rot_vec3){0.3 + 0.2 * k, -1.0 * k, 2.0};
    }
    rot_pose ref;
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, p, NULL, 3, NULL, NULL, &ref, NULL), ROT_OK);
    static const double scales[] = {1e-310, 4.9e-324 * 4, 1e-200, 1e200, 1e308};
    for (size_t i = 0; i < sizeof scales / sizeof scales[0]; i++) {
        double w[3] = {scales[i], scales[i], scales[i]};
        rot_pose out;
        ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, p, w, 3, NULL, NULL, &out, NULL), ROT_OK);
        ck_assert_msg(fabs(out.t.x - ref.t.x) <= 1e-15 && fabs(out.t.y - ref.t.y) <= 1e-15 &&
                          fabs(out.t.z - ref.t.z) <= 1e-15,
                      "weights %g: t (%g %g %g)", scales[i], out.t.x, out.t.y, out.t.z);
        ck_assert(t_quat_diff(&out.q, &ref.q) <= 1e-15);
    }
}
END_TEST

START_TEST(test_pose_mean)
{
    free_body b = the_body();
    /* symmetric samples of the free body about t = 1: the mean with the
     * centre of mass as body point is the pose at t = 1 */
    rot_pose s[5];
    const double w[5] = {1, 2, 3, 2, 1};
    for (int i = 0; i < 5; i++)
        s[i] = body_pose(&b, 1.0 + 0.2 * (i - 2));
    s[1].q = rot_i_qneg(s[1].q);
    rot_pose want = body_pose(&b, 1.0);
    rot_mean_method methods[3] = {ROT_MEAN_KARCHER, ROT_MEAN_QUAT, ROT_MEAN_SVD};
    for (int m = 0; m < 3; m++) {
        rot_pose out;
        ck_assert_int_eq(rot_pose_mean(methods[m], s, w, 5, &b.c, NULL, &out, NULL), ROT_OK);
        ck_assert_double_le(rot_err(&out, &want), 1e-14);
        ck_assert_double_le(trans_err(&out, &want), 1e-14);
        ck_assert(out.q.w >= 0.0);
        ck_assert_int_eq(rot_pose_mean(methods[m], s, w, 5, NULL, NULL, &out, NULL), ROT_OK);
        ck_assert_double_gt(trans_err(&out, &want), 1e-3);
    }
    /* same rotation: the translation is the weighted mean; zero weights
     * take no part; one sample returns itself */
    rot_pose t3[3] = {{{0, 0, 0, 1}, {1, 0, 0}}, {{0, 0, 0, 1}, {0, 4, 0}},
                      {{0, 0, 0, -1}, {100, 100, 100}}};
    const double w3[3] = {3, 1, 0};
    rot_pose out;
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, t3, w3, 3, NULL, NULL, &out, NULL), ROT_OK);
    ck_assert(out.t.x == 0.75 && out.t.y == 1.0 && out.t.z == 0.0);
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_KARCHER, t3 + 1, NULL, 1, NULL, NULL, &out, NULL),
                     ROT_OK);
    ck_assert_mem_eq(&out.t, &t3[1].t, sizeof out.t);
    /* errors leave out untouched */
    rot_pose sent = {{2, 2, 2, 2}, {2, 2, 2}};
    out = sent;
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, NULL, NULL, 3, NULL, NULL, &out, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, t3, NULL, 0, NULL, NULL, &out, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, t3, NULL, 3, NULL, NULL, NULL, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_mean((rot_mean_method)17, t3, NULL, 3, NULL, NULL, &out, NULL),
                     ROT_EINVAL);
    const double wneg[3] = {1, -1, 1};
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, t3, wneg, 3, NULL, NULL, &out, NULL), ROT_EDOM);
    rot_pose bad[2] = {{{0, 0, 0, 1}, {0, ROT_NAN, 0}}, {{0, 0, 0, 1}, {0, 0, 0}}};
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, bad, NULL, 2, NULL, NULL, &out, NULL), ROT_EDOM);
    /* counts whose byte count overflows: refused before reading */
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, t3, NULL, SIZE_MAX / 32, NULL, NULL, &out, NULL),
                     ROT_EINVAL);
    /* {I, Rx(pi)}: the rotation mean is not unique */
    rot_pose amb[2] = {{{0, 0, 0, 1}, {0, 0, 0}}, {{1, 0, 0, 0}, {1, 0, 0}}};
    ck_assert_int_eq(rot_pose_mean(ROT_MEAN_QUAT, amb, NULL, 2, NULL, NULL, &out, NULL),
                     ROT_EDEGENERATE);
    ck_assert_mem_eq(&out, &sent, sizeof out);
}
END_TEST

/* ---- the streaming pose smoother ---------------------------------------- */

/* A random walk of poses: rotation steps of about 0.1 rad (some keys
 * negated) and positions far from the origin (1e5 plus unit noise), where
 * the centred sums of the smoothers matter. */
static void walk_poses(t_rng *r, size_t n, rot_pose *p)
{
    rot_quat q = t_rng_quat(r);
    for (size_t i = 0; i < n; i++) {
        rot_vec3 st = v3(0.1 * t_rng_normal(r), 0.1 * t_rng_normal(r), 0.1 * t_rng_normal(r));
        rot_quat dq;
        rot_quat_from_rotvec(&st, &dq);
        q = rot_i_qmul(q, dq);
        p[i].q = (i % 5 == 2) ? rot_i_qneg(q) : q;
        p[i].t = v3(1e5 + t_rng_normal(r), -2e5 + t_rng_normal(r), t_rng_normal(r));
    }
}

/* Run the pose smoother over in[0..n-1] (one push at a time, then flush)
 * into out[0..n-1]; every status must be ROT_OK. Returns the outputs. */
static size_t stream_poses(rot_pose_smoother *s, const rot_pose *in, size_t n, size_t width,
                           rot_pose *out)
{
    size_t got = 0;
    for (size_t i = 0; i < n; i++) {
        size_t n_out = 7;
        rot_smooth_info info;
        ck_assert_int_eq(rot_pose_smoother_push(s, &in[i], &out[got], &n_out, &info), ROT_OK);
        ck_assert_uint_eq(n_out, i >= width / 2 ? 1 : 0);
        if (n_out)
            ck_assert_uint_eq(info.index, got);
        got += n_out;
    }
    size_t n_out = 7;
    rot_smooth_info info;
    ck_assert_int_eq(rot_pose_smoother_flush(s, &out[got], &n_out, &info), ROT_OK);
    ck_assert_uint_eq(info.index, n);
    return got + n_out;
}

START_TEST(test_pose_smoother_matches_batch)
{
    enum { N = 41 };
    static const size_t widths[] = {1, 3, 5, 9, 15, 101};
    static const size_t lens[] = {1, 2, 6, N};
    t_rng rng = {77};
    rot_pose in[N], want[N], got[N], junk[N];
    walk_poses(&rng, N, in);
    walk_poses(&rng, N, junk);
    rot_vec3 c = v3(0.3, -0.7, 1.1);
    for (int m = 0; m < 3; m++)
        for (size_t wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
            size_t width = widths[wi];
            double *w = malloc(width * sizeof *w);
            ck_assert_ptr_nonnull(w);
            for (int kern = 0; kern < 4; kern++) {
                const double *wk = NULL;
                if (kern == 1) {
                    ck_assert_int_eq(rot_smooth_kernel_binomial(width, w), ROT_OK);
                    wk = w;
                } else if (kern == 2 || kern == 3) {
                    ck_assert_int_eq(
                        rot_smooth_kernel_gaussian(width, 0.3 + (double)width / 6.0, w), ROT_OK);
                    if (kern == 3) /* extreme weights: scaled by a power of two */
                        for (size_t j = 0; j < width; j++)
                            w[j] *= 0x1p-700;
                    wk = w;
                }
                for (int bp = 0; bp < 2; bp++) {
                    const rot_vec3 *cp = bp ? &c : NULL;
                    rot_pose_smoother *s = NULL;
                    ck_assert_int_eq(rot_pose_smoother_create((rot_smooth_method)m, wk, width,
                                                              NULL, cp, &s),
                                     ROT_OK);
                    for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++) {
                        size_t n = lens[li];
                        ck_assert_int_eq(rot_pose_smooth((rot_smooth_method)m, in, n, wk, width,
                                                         cp, NULL, want, NULL),
                                         ROT_OK);
                        /* pattern 1: a fresh sequence (after the previous
                         * flush) */
                        memset(got, 0x5a, sizeof got);
                        ck_assert_uint_eq(stream_poses(s, in, n, width, got), n);
                        ck_assert_msg(memcmp(got, want, n * sizeof want[0]) == 0,
                                      "method %d width %zu kernel %d bp %d n %zu", m, width, kern,
                                      bp, n);
                        /* pattern 2: other poses pushed, then reset */
                        for (size_t i = 0; i < 5; i++) {
                            size_t n_out;
                            ck_assert_int_eq(
                                rot_pose_smoother_push(s, &junk[i], &got[0], &n_out, NULL),
                                ROT_OK);
                        }
                        rot_pose_smoother_reset(s);
                        memset(got, 0x5a, sizeof got);
                        ck_assert_uint_eq(stream_poses(s, in, n, width, got), n);
                        ck_assert_msg(memcmp(got, want, n * sizeof want[0]) == 0,
                                      "after reset: method %d width %zu kernel %d n %zu", m,
                                      width, kern, n);
                    }
                    rot_pose_smoother_free(s);
                }
            }
            free(w);
        }
    rot_pose_smoother_free(NULL);
    rot_pose_smoother_reset(NULL);
}
END_TEST

/* The centred sums keep the digits of positions far from the origin: the
 * smoothed position of points on a line, 1e9 away, is the point itself
 * (a symmetric kernel's weighted mean of equally spaced points). */
START_TEST(test_pose_smooth_far_positions)
{
    enum { N = 21 };
    rot_pose in[N], out[N];
    for (int i = 0; i < N; i++) {
        in[i].q = rot_i_quat(0, 0, 0, 1);
        in[i].t = v3(1e9 + 0.25 * i, -3e9, 7.0);
    }
    double w[5];
    ck_assert_int_eq(rot_smooth_kernel_binomial(5, w), ROT_OK);
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, in, N, w, 5, NULL, NULL, out, NULL),
                     ROT_OK);
    for (int i = 2; i < N - 2; i++)
        ck_assert_double_le(trans_err(&out[i], &in[i]), 0.0);
}
END_TEST

/* Statuses, outputs and info of the pose smoother track those of the
 * rotation smoother on the same data, window errors included. */
static void parallel_run(rot_smooth_method m, const double *w, size_t width, const rot_pose *in,
                         size_t n, int *n_errors)
{
    rot_smoother *rs = NULL;
    rot_pose_smoother *ps = NULL;
    ck_assert_int_eq(rot_smoother_create(m, w, width, NULL, &rs), ROT_OK);
    ck_assert_int_eq(rot_pose_smoother_create(m, w, width, NULL, NULL, &ps), ROT_OK);
    for (size_t i = 0; i < n; i++) {
        rot_quat q;
        rot_pose p;
        size_t nq = 9, np = 9;
        rot_smooth_info iq = {77, 77}, ip = {77, 77};
        rot_status sq = rot_smoother_push(rs, &in[i].q, &q, &nq, &iq);
        rot_status sp = rot_pose_smoother_push(ps, &in[i], &p, &np, &ip);
        ck_assert_int_eq(sp, sq);
        ck_assert_uint_eq(np, nq);
        ck_assert_uint_eq(ip.index, iq.index);
        ck_assert_int_eq(ip.max_iterations, iq.max_iterations);
        if (nq)
            ck_assert_mem_eq(&p.q, &q, sizeof q);
        *n_errors += sq != ROT_OK;
    }
    rot_quat qf[64];
    rot_pose pf[64];
    size_t nq = 9, np = 9;
    rot_smooth_info iq = {77, 77}, ip = {77, 77};
    rot_status sq = rot_smoother_flush(rs, qf, &nq, &iq);
    rot_status sp = rot_pose_smoother_flush(ps, pf, &np, &ip);
    ck_assert_int_eq(sp, sq);
    ck_assert_uint_eq(np, nq);
    ck_assert_uint_eq(ip.index, iq.index);
        ck_assert_int_eq(ip.max_iterations, iq.max_iterations);
    for (size_t k = 0; k < nq; k++)
        ck_assert_mem_eq(&pf[k].q, &qf[k], sizeof qf[k]);
    *n_errors += sq != ROT_OK;
    rot_smoother_free(rs);
    rot_pose_smoother_free(ps);
}

START_TEST(test_pose_smoother_window_errors)
{
    enum { N = 30 };
    rot_pose in[N];
    int errors = 0;
    /* a spin of 0.3 rad per sample: a box of 21 is refused from k = 1 on */
    for (int i = 0; i < N; i++) {
        in[i].q = quat_aa(v3(0, 0, 1), 0.3 * i);
        in[i].t = v3(i, 0, 0);
    }
    parallel_run(ROT_SMOOTH_QUAT, NULL, 21, in, N, &errors);
    ck_assert_int_gt(errors, 0);
    /* the kernel {0, 0, 1} has no weight at the last output (flush) and
     * {1, 0, 0} none at the first (push) */
    const double w1[3] = {1, 0, 0}, w2[3] = {0, 0, 1};
    for (int i = 0; i < N; i++)
        in[i].q = quat_aa(v3(0, 0, 1), 0.01 * i);
    errors = 0;
    parallel_run(ROT_SMOOTH_SVD, w1, 3, in, N, &errors);
    ck_assert_int_eq(errors, 1);
    errors = 0;
    parallel_run(ROT_SMOOTH_KARCHER, w2, 3, in, N, &errors);
    ck_assert_int_eq(errors, 1);
    errors = 0;
    parallel_run(ROT_SMOOTH_QUAT, NULL, 7, in, N, &errors);
    ck_assert_int_eq(errors, 0);
}
END_TEST

START_TEST(test_pose_smoother_bad_input)
{
    enum { N = 12 };
    t_rng rng = {5};
    rot_pose in[N], want[N], got[N];
    walk_poses(&rng, N, in);
    rot_pose_smoother *const SENT = (rot_pose_smoother *)(uintptr_t)0x1234;
    rot_pose_smoother *s = SENT;
    const double neg[3] = {1, -1, 1};
    rot_vec3 badc = v3(0, (double)INFINITY, 0), c = v3(1e308, 0, 0);
    ck_assert_int_eq(rot_pose_smoother_create(ROT_SMOOTH_QUAT, NULL, 3, NULL, NULL, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_create(ROT_SMOOTH_QUAT, NULL, 4, NULL, NULL, &s),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_create(ROT_SMOOTH_QUAT, NULL, 0, NULL, NULL, &s),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_create((rot_smooth_method)7, NULL, 3, NULL, NULL, &s),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_create(ROT_SMOOTH_QUAT, NULL, SIZE_MAX, NULL, NULL, &s),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_create(ROT_SMOOTH_QUAT, neg, 3, NULL, NULL, &s), ROT_EDOM);
    ck_assert_int_eq(rot_pose_smoother_create(ROT_SMOOTH_QUAT, NULL, 3, NULL, &badc, &s),
                     ROT_EDOM);
    ck_assert_ptr_eq(s, SENT);

    ck_assert_int_eq(rot_pose_smoother_create(ROT_SMOOTH_QUAT, NULL, 5, NULL, &c, &s), ROT_OK);
    rot_pose o, osent;
    memset(&osent, 0x6b, sizeof osent);
    o = osent;
    size_t n_out = 99;
    rot_smooth_info info = {88, 88};
    ck_assert_int_eq(rot_pose_smoother_push(NULL, &in[0], &o, &n_out, &info), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_push(s, NULL, &o, &n_out, &info), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_push(s, &in[0], NULL, &n_out, &info), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_push(s, &in[0], &o, NULL, &info), ROT_EINVAL);
    /* bad samples: refused, not taken */
    rot_pose bad = in[0];
    bad.t.y = ROT_NAN;
    ck_assert_int_eq(rot_pose_smoother_push(s, &bad, &o, &n_out, &info), ROT_EDOM);
    bad = in[0];
    bad.q = rot_i_quat(0, 0, 0, 0);
    ck_assert_int_eq(rot_pose_smoother_push(s, &bad, &o, &n_out, &info), ROT_EDOM);
    bad = in[0];
    bad.q.x = (double)INFINITY;
    ck_assert_int_eq(rot_pose_smoother_push(s, &bad, &o, &n_out, &info), ROT_EDOM);
    /* t + R(q) c overflows */
    bad.q = rot_i_quat(0, 0, 0, 1);
    bad.t = v3(1e308, 0, 0);
    ck_assert_int_eq(rot_pose_smoother_push(s, &bad, &o, &n_out, &info), ROT_EDOM);
    ck_assert_mem_eq(&o, &osent, sizeof o);
    ck_assert_uint_eq(n_out, 99);
    ck_assert_uint_eq(info.index, 88);
    ck_assert_int_eq(info.max_iterations, 88);
    /* nothing pending: flush takes a NULL out */
    ck_assert_int_eq(rot_pose_smoother_flush(s, NULL, &n_out, NULL), ROT_OK);
    ck_assert_uint_eq(n_out, 0);
    ck_assert_int_eq(rot_pose_smoother_flush(NULL, got, &n_out, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smoother_flush(s, got, NULL, NULL), ROT_EINVAL);
    /* bad samples between good ones change nothing */
    size_t k = 0;
    for (size_t i = 0; i < N; i++) {
        bad = in[i];
        bad.t.z = (double)-INFINITY;
        ck_assert_int_eq(rot_pose_smoother_push(s, &bad, &got[k], &n_out, NULL), ROT_EDOM);
        ck_assert_int_eq(rot_pose_smoother_push(s, &in[i], &got[k], &n_out, NULL), ROT_OK);
        k += n_out;
    }
    n_out = 99;
    ck_assert_int_eq(rot_pose_smoother_flush(s, NULL, &n_out, NULL), ROT_EINVAL);
    ck_assert_uint_eq(n_out, 99);
    ck_assert_int_eq(rot_pose_smoother_flush(s, &got[k], &n_out, NULL), ROT_OK);
    ck_assert_uint_eq(k + n_out, N);
    ck_assert_int_eq(rot_pose_smooth(ROT_SMOOTH_QUAT, in, N, NULL, 5, &c, NULL, want, NULL),
                     ROT_OK);
    ck_assert_mem_eq(got, want, sizeof want);
    rot_pose_smoother_free(s);
}
END_TEST

/* ---- the translation rule option ----------------------------------------- */

static rot_pose_curve *make_tr_curve(rot_curve_kind kind, rot_pose_translation tr,
                                     const double *times, const rot_pose *keys, size_t n)
{
    rot_pose_curve_options o = ROT_POSE_CURVE_OPTIONS_INIT;
    o.translation = tr;
    rot_pose_curve *pc = NULL;
    rot_status st = rot_pose_curve_create_ex(kind, times, keys, n, &o, &pc);
    ck_assert_msg(st == ROT_OK, "create kind %d rule %d: %s", (int)kind, (int)tr,
                  rot_strerror(st));
    return pc;
}

/* position of the pose curve (identity rotations: the translation itself) */
static rot_vec3 tr_pos(const rot_pose_curve *pc, double t)
{
    rot_pose p;
    ck_assert_int_eq(rot_pose_curve_eval(pc, t, &p, NULL, NULL), ROT_OK);
    return p.t;
}

enum { TR_N = 7 };
static const double TR_T[TR_N] = {0.0, 0.3, 1.0, 1.25, 2.5, 2.9, 4.0};

static void tr_keys(rot_pose *k)
{
    t_rng rng = {91};
    for (int i = 0; i < TR_N; i++) {
        k[i].q = rot_i_quat(0, 0, 0, 1);
        k[i].t = v3(t_rng_normal(&rng), t_rng_normal(&rng), t_rng_normal(&rng));
    }
}

/* AUTO is the table's rule for each kind (the same bits as the explicit
 * rule); every rule works with every kind. */
START_TEST(test_translation_auto_table)
{
    static const rot_pose_translation want[ROT_CURVE_KIND_COUNT] = {
        ROT_POSE_TRANSLATION_LINEAR, ROT_POSE_TRANSLATION_HERMITE, ROT_POSE_TRANSLATION_HERMITE,
        ROT_POSE_TRANSLATION_SPLINE, ROT_POSE_TRANSLATION_SPLINE};
    ck_assert_int_eq(ROT_CURVE_KIND_COUNT, 8); /* the new kinds: tests of their own */
    rot_pose k[TR_N];
    tr_keys(k);
    for (int i = 0; i < TR_N; i++) /* rotations too, so the kinds differ */
        k[i].q = quat_aa(v3(1, 2, 3), 0.1 * i * i);
    enum { M = 97 };
    double ts[M];
    for (int j = 0; j < M; j++)
        ts[j] = -0.5 + 5.0 * j / (M - 1.0);
    FOR_KEY_KINDS(kind) {
        size_t n = kind == ROT_CURVE_SPLINE_RECURSIVE ? 4 : TR_N;
        rot_pose_curve *a = make_tr_curve((rot_curve_kind)kind, ROT_POSE_TRANSLATION_AUTO, TR_T,
                                          k, n);
        rot_pose_curve *b = make_tr_curve((rot_curve_kind)kind, want[kind], TR_T, k, n);
        rot_pose pa[M], pb[M];
        rot_vec3 va[M], vb[M];
        ck_assert_int_eq(rot_pose_curve_eval_n(a, ts, M, pa, va, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_curve_eval_n(b, ts, M, pb, vb, NULL), ROT_OK);
        ck_assert_mem_eq(pa, pb, sizeof pa);
        ck_assert_mem_eq(va, vb, sizeof va);
        rot_pose_curve_free(a);
        rot_pose_curve_free(b);
        for (int tr = 1; tr < ROT_POSE_TRANSLATION_COUNT; tr++) {
            rot_pose_curve *c = make_tr_curve((rot_curve_kind)kind, (rot_pose_translation)tr,
                                              TR_T, k, n);
            for (size_t i = 0; i < n; i++) { /* through the keys */
                rot_pose p;
                ck_assert_int_eq(rot_pose_curve_eval(c, TR_T[i], &p, NULL, NULL), ROT_OK);
                ck_assert_double_le(t_vec_diff(&p.t, &k[i].t), 4 * EPS);
            }
            rot_pose_curve_free(c);
        }
    }
}
END_TEST

/* LINEAR: the chord, exactly at the midpoint (to rounding), with the chord
 * slope as velocity. */
START_TEST(test_translation_linear_closed_form)
{
    rot_pose k[TR_N];
    tr_keys(k);
    for (int kind = 0; kind < 4; kind++) {
        rot_pose_curve *c = make_tr_curve((rot_curve_kind)kind, ROT_POSE_TRANSLATION_LINEAR, TR_T,
                                          k, TR_N);
        for (int i = 0; i + 1 < TR_N; i++) {
            double h = TR_T[i + 1] - TR_T[i];
            rot_vec3 mid = rot_i_scale(rot_i_add(k[i].t, k[i + 1].t), 0.5);
            rot_vec3 slope = rot_i_scale(rot_i_sub(k[i + 1].t, k[i].t), 1.0 / h);
            rot_pose p;
            rot_vec3 v;
            ck_assert_int_eq(rot_pose_curve_eval(c, TR_T[i] + 0.5 * h, &p, &v, NULL), ROT_OK);
            ck_assert_double_le(t_vec_diff(&p.t, &mid), 8 * EPS);
            ck_assert_double_le(t_vec_diff(&v, &slope), 16 * EPS / h);
        }
        rot_pose_curve_free(c);
    }
}
END_TEST

/* One-sided second differences at a knot (Richardson-corrected: the O(d)
 * terms cancel), for the acceleration left and right of it. */
static rot_vec3 accel_side(const rot_pose_curve *pc, double t, double s, double d)
{
    rot_vec3 a1 = {0, 0, 0}, a2 = {0, 0, 0};
    for (int r = 0; r < 2; r++) {
        double e = r ? d / 2 : d;
        rot_vec3 p0 = tr_pos(pc, t), p1 = tr_pos(pc, t + s * e), p2 = tr_pos(pc, t + 2 * s * e);
        rot_vec3 a = rot_i_scale(rot_i_add(rot_i_sub(p0, rot_i_scale(p1, 2.0)), p2), 1.0 / (e * e));
        if (r)
            a2 = a;
        else
            a1 = a;
    }
    return rot_i_sub(rot_i_scale(a2, 2.0), a1);
}

static rot_vec3 vel_side(const rot_pose_curve *pc, double t, double s, double d)
{
    /* second-order one-sided difference: (-3 p0 + 4 p1 - p2) / (2 s d) */
    rot_vec3 p0 = tr_pos(pc, t), p1 = tr_pos(pc, t + s * d), p2 = tr_pos(pc, t + 2 * s * d);
    rot_vec3 r = rot_i_sub(rot_i_add(rot_i_scale(p0, -3.0), rot_i_scale(p1, 4.0)), p2);
    return rot_i_scale(r, 1.0 / (2.0 * s * d));
}

/* SPLINE is C2 at the interior knots (by finite differences) and HERMITE is
 * C1 but not C2 there; HERMITE's knot slopes are the non-uniform
 * Catmull-Rom slopes (h_k s_{k-1} + h_{k-1} s_k)/(h_{k-1} + h_k). */
START_TEST(test_translation_spline_c2_hermite_c1)
{
    rot_pose k[TR_N];
    tr_keys(k);
    double d = 1e-4;
    for (int kind = 0; kind < 4; kind++) {
        rot_pose_curve *sp = make_tr_curve((rot_curve_kind)kind, ROT_POSE_TRANSLATION_SPLINE,
                                           TR_T, k, TR_N);
        rot_pose_curve *he = make_tr_curve((rot_curve_kind)kind, ROT_POSE_TRANSLATION_HERMITE,
                                           TR_T, k, TR_N);
        double hermite_jump = 0.0;
        for (int i = 1; i + 1 < TR_N; i++) {
            double t = TR_T[i];
            rot_vec3 al = accel_side(sp, t, -1.0, d), ar = accel_side(sp, t, 1.0, d);
            ck_assert_msg(t_vec_diff(&al, &ar) <= 1e-4 * (1.0 + t_vnorm(&al)),
                          "spline kind %d knot %d: acceleration jumps by %g", kind, i,
                          t_vec_diff(&al, &ar));
            rot_vec3 vl = vel_side(he, t, -1.0, d), vr = vel_side(he, t, 1.0, d);
            ck_assert_msg(t_vec_diff(&vl, &vr) <= 1e-6, "hermite kind %d knot %d: %g", kind, i,
                          t_vec_diff(&vl, &vr));
            double hm = TR_T[i] - TR_T[i - 1], hk = TR_T[i + 1] - TR_T[i];
            rot_vec3 sm = rot_i_scale(rot_i_sub(k[i].t, k[i - 1].t), 1.0 / hm);
            rot_vec3 sk = rot_i_scale(rot_i_sub(k[i + 1].t, k[i].t), 1.0 / hk);
            rot_vec3 cr = rot_i_scale(rot_i_add(rot_i_scale(sm, hk), rot_i_scale(sk, hm)),
                                      1.0 / (hm + hk));
            rot_pose p;
            rot_vec3 v;
            ck_assert_int_eq(rot_pose_curve_eval(he, t, &p, &v, NULL), ROT_OK);
            ck_assert_double_le(t_vec_diff(&v, &cr), 1e-13);
            al = accel_side(he, t, -1.0, d);
            ar = accel_side(he, t, 1.0, d);
            hermite_jump = fmax(hermite_jump, t_vec_diff(&al, &ar));
        }
        /* the C2 check above can tell the rules apart */
        ck_assert_msg(hermite_jump > 0.1, "kind %d: hermite jump only %g", kind, hermite_jump);
        rot_pose_curve_free(sp);
        rot_pose_curve_free(he);
    }
}
END_TEST

/* Identical key poses give exactly constant poses with exactly zero
 * velocities (every kind, both modes, every translation rule, inside and
 * outside the domain). */
START_TEST(test_identical_keys_constant)
{
    enum { N = 6, M = 41 };
    const double t[N] = {0.0, 0.5, 0.7, 1.9, 2.0, 3.5};
    rot_pose k[N];
    rot_quat q = rot_i_quat(0.1, -0.7, 0.3, 0.6);
    (void)rot_i_quat_normalize(q, &q);
    for (int i = 0; i < N; i++) {
        k[i].q = q;
        k[i].t = v3(1.5, -2.25, 1e3);
    }
    double ts[M];
    for (int j = 0; j < M; j++)
        ts[j] = -1.0 + 5.5 * j / (M - 1.0);
    FOR_KINDS_WITH_STEP(kind)
        for (int mode = 0; mode < 2; mode++)
            for (int tr = 0; tr < ROT_POSE_TRANSLATION_COUNT; tr++)
                for (int ext = 0; ext < 2; ext++) {
                    if (mode == 1 && kind != ROT_CURVE_SLERP)
                        continue;
                    rot_pose_curve_options o = ROT_POSE_CURVE_OPTIONS_INIT;
                    o.mode = (rot_pose_mode)mode;
                    o.translation = (rot_pose_translation)tr;
                    o.rotation.extrapolate = ext ? ROT_CURVE_EXTRAPOLATE_EXTEND
                                                 : ROT_CURVE_EXTRAPOLATE_CLAMP;
                    size_t n = kind == ROT_CURVE_SPLINE_RECURSIVE ? 5 : N;
                    rot_pose_curve *pc = NULL;
                    ck_assert_int_eq(
                        rot_pose_curve_create_ex((rot_curve_kind)kind, t, k, n, &o, &pc),
                        ROT_OK);
                    rot_pose p[M];
                    rot_vec3 v[M], w[M];
                    ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, M, p, v, w), ROT_OK);
                    for (int j = 0; j < M; j++) {
                        ck_assert_msg(memcmp(&p[j].t, &k[0].t, sizeof k[0].t) == 0,
                                      "kind %d mode %d rule %d t %g: t (%.17g %.17g %.17g)",
                                      kind, mode, tr, ts[j], p[j].t.x, p[j].t.y, p[j].t.z);
                        ck_assert(v[j].x == 0.0 && v[j].y == 0.0 && v[j].z == 0.0);
                        ck_assert(w[j].x == 0.0 && w[j].y == 0.0 && w[j].z == 0.0);
                        ck_assert_double_le(rot_err(&p[j], &k[0]), 0.0);
                    }
                    rot_pose_curve_free(pc);
                }
}
END_TEST

/* The same at a span near DBL_MAX (times -1.0e308, -5e-169, 0.34375; the
 * fuzzer's find): dp/du of the translation once computed 3 u c_2 with
 * 3 u = inf and c_2 = 0, a NaN velocity for keys that do not move. */
START_TEST(test_identical_keys_huge_span)
{
    const double t[3] = {-1.0252177758961656e+308, -5.2580733389667059e-169, 0.34375};
    rot_pose k[3];
    for (int i = 0; i < 3; i++) {
        k[i].q = quat_aa(v3(1, -0.3, -0.2), 0.26);
        k[i].t = v3(-1.488991131807277, -1.2422000839786864, 4.4552261857028918e-313);
    }
    const double ts[4] = {-2.5328909757434684e+307, -1e300, -1.0, 0.2};
    for (int tr = 0; tr < ROT_POSE_TRANSLATION_COUNT; tr++) {
        rot_pose_curve_options o = ROT_POSE_CURVE_OPTIONS_INIT;
        o.translation = (rot_pose_translation)tr;
        o.body_point = v3(0.5, -0.25, 1.0);
        rot_pose_curve *pc = NULL;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE_RECURSIVE, t, k, 3, &o, &pc),
                         ROT_OK);
        for (int j = 0; j < 4; j++) {
            rot_pose p;
            rot_vec3 v, w;
            ck_assert_int_eq(rot_pose_curve_eval(pc, ts[j], &p, &v, &w), ROT_OK);
            ck_assert_msg(v.x == 0.0 && v.y == 0.0 && v.z == 0.0, "rule %d t %g: v %g %g %g", tr,
                          ts[j], v.x, v.y, v.z);
            ck_assert(w.x == 0.0 && w.y == 0.0 && w.z == 0.0);
        }
        rot_pose_curve_free(pc);
    }
}
END_TEST

/* The translation follows the rotation options' tangent rule, TCB
 * included (the reviewer's find: it silently used Catmull-Rom): tension 1
 * stops both the rotation and the position at every interior key; with
 * continuity 0.5 the velocities into and out of a key differ by the TCB
 * formula (Kochanek-Bartels in rate form, transcribed here). */
START_TEST(test_translation_tcb)
{
    enum { N = 5 };
    const double t[N] = {0.0, 1.0, 1.5, 3.0, 4.0};
    rot_pose k[N];
    for (int i = 0; i < N; i++) {
        k[i].q = quat_aa(v3(0.2, 1.0, -0.4), 0.3 * i);
        k[i].t = v3(i * i, 2.0 * i, -0.5 * i * i * i);
    }
    rot_pose_curve_options o = ROT_POSE_CURVE_OPTIONS_INIT;
    o.rotation.tangent = ROT_CURVE_TANGENT_TCB;
    o.rotation.tension = 1.0;
    o.translation = ROT_POSE_TRANSLATION_HERMITE;
    rot_pose_curve *pc = NULL;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_BEZIER, t, k, N, &o, &pc), ROT_OK);
    for (int i = 1; i + 1 < N; i++) {
        rot_pose p;
        rot_vec3 v, w;
        ck_assert_int_eq(rot_pose_curve_eval(pc, t[i], &p, &v, &w), ROT_OK);
        ck_assert_msg(fabs(v.x) + fabs(v.y) + fabs(v.z) < 1e-14, "key %d: v %g %g %g", i, v.x,
                      v.y, v.z);
        ck_assert(fabs(w.x) + fabs(w.y) + fabs(w.z) < 1e-14);
    }
    rot_pose_curve_free(pc);
    o.rotation.tension = 0.0;
    o.rotation.continuity = 0.5;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_BEZIER, t, k, N, &o, &pc), ROT_OK);
    for (int i = 1; i + 1 < N; i++) {
        double hl = t[i] - t[i - 1], hr = t[i + 1] - t[i];
        rot_vec3 dl = rot_i_sub(k[i].t, k[i - 1].t), dr = rot_i_sub(k[i + 1].t, k[i].t);
        double c = 0.5, sc = 1.0 / (hl + hr);
        rot_vec3 vout = rot_i_add(rot_i_scale(dl, sc * (1 + c)), rot_i_scale(dr, sc * (1 - c)));
        rot_vec3 vin = rot_i_add(rot_i_scale(dl, sc * (1 - c)), rot_i_scale(dr, sc * (1 + c)));
        rot_pose p;
        rot_vec3 va, vb;
        ck_assert_int_eq(rot_pose_curve_eval(pc, t[i], &p, &va, NULL), ROT_OK); /* leaving */
        ck_assert_int_eq(rot_pose_curve_eval(pc, nextafter(t[i], -1.0), &p, &vb, NULL), ROT_OK);
        ck_assert_msg(rot_i_norm3(rot_i_sub(va, vout)) < 1e-12 * (1 + rot_i_norm3(vout)),
                      "key %d out: %g %g %g vs %g %g %g", i, va.x, va.y, va.z, vout.x, vout.y,
                      vout.z);
        ck_assert_msg(rot_i_norm3(rot_i_sub(vb, vin)) < 1e-6 * (1 + rot_i_norm3(vin)),
                      "key %d in: %g %g %g vs %g %g %g", i, vb.x, vb.y, vb.z, vin.x, vin.y,
                      vin.z);
    }
    rot_pose_curve_free(pc);
}
END_TEST

/* ---- the options scheme --------------------------------------------------- */

/* The embedded rotation options are validated by the rotation curve's own
 * validator: every bad rot_curve_options gets the status
 * rot_curve_create_ex gives it, for every kind, and nothing is written. */
START_TEST(test_rotation_options_as_curve)
{
    enum { N = 4 };
    const double t[N] = {0, 1, 2.5, 3};
    rot_pose k[N];
    rot_quat q[N];
    for (int i = 0; i < N; i++) {
        k[i].q = q[i] = quat_aa(v3(1, -2, 0.5), 0.3 * i);
        k[i].t = v3(i, 0.5 * i, 0);
    }
    static const rot_pose_curve_options lit = ROT_POSE_CURVE_OPTIONS_INIT;
    enum { NB = 7 };
    rot_curve_options bad[NB];
    for (int i = 0; i < NB; i++)
        bad[i] = lit.rotation;
    bad[0].version = 0;
    bad[1].version = ROT_CURVE_OPTIONS_VERSION + 1;
    bad[2].end = (rot_curve_end)3;
    bad[3].end = (rot_curve_end)-1;
    bad[4].tangent = (rot_curve_tangent)3;
    bad[5].extrapolate = (rot_curve_extrapolate)4;
    bad[6].extrapolate = (rot_curve_extrapolate)-2;
    for (int i = 0; i < NB; i++)
        FOR_KINDS_WITH_STEP(kind) {
            rot_curve *const CS = (rot_curve *)(uintptr_t)0x55;
            rot_curve *rc = CS;
            rot_status want = rot_curve_create_ex((rot_curve_kind)kind, t, q, N, &bad[i], &rc);
            ck_assert(want == ROT_EINVAL || want == ROT_ENOTINIT);
            ck_assert_int_eq(want, i == 0 ? ROT_ENOTINIT : ROT_EINVAL);
            ck_assert_ptr_eq(rc, CS);
            rot_pose_curve_options o = lit;
            o.rotation = bad[i];
            rot_pose_curve *const PS = (rot_pose_curve *)(uintptr_t)0x66;
            rot_pose_curve *pc = PS;
            ck_assert_int_eq(rot_pose_curve_create_ex((rot_curve_kind)kind, t, k, N, &o, &pc),
                             want);
            ck_assert_ptr_eq(pc, PS);
        }
}
END_TEST

START_TEST(test_pose_curve_options_scheme)
{
    static const rot_pose_curve_options lit = ROT_POSE_CURVE_OPTIONS_INIT;
    rot_pose_curve_options o;
    memset(&o, 0xa5, sizeof o);
    ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
    ck_assert_mem_eq(&o, &lit, sizeof o);
    ck_assert_uint_eq(o.version, ROT_POSE_CURVE_OPTIONS_VERSION);
    ck_assert_uint_eq(o.rotation.version, ROT_CURVE_OPTIONS_VERSION);
    ck_assert_int_eq(o.mode, ROT_POSE_DECOUPLED);
    ck_assert_int_eq(o.translation, ROT_POSE_TRANSLATION_AUTO);
    rot_curve_options ro;
    ck_assert_int_eq(rot_curve_options_init(&ro, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    ck_assert_mem_eq(&o.rotation, &ro, sizeof ro);
    /* bad versions and NULL: refused, nothing written */
    rot_pose_curve_options s;
    memset(&s, 0x3c, sizeof s);
    rot_pose_curve_options s0 = s;
    ck_assert_int_eq(rot_pose_curve_options_init(NULL, ROT_POSE_CURVE_OPTIONS_VERSION),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_options_init(&s, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_options_init(&s, ROT_POSE_CURVE_OPTIONS_VERSION + 1),
                     ROT_EINVAL);
    ck_assert_mem_eq(&s, &s0, sizeof s);
    /* no byte past the version's size is written */
    unsigned char big[sizeof(rot_pose_curve_options) + 64];
    memset(big, 0xee, sizeof big);
    ck_assert_int_eq(rot_pose_curve_options_init((rot_pose_curve_options *)(void *)big,
                                                 ROT_POSE_CURVE_OPTIONS_VERSION),
                     ROT_OK);
    for (size_t i = sizeof(rot_pose_curve_options); i < sizeof big; i++)
        ck_assert_uint_eq(big[i], 0xee);
    /* create: zero struct, newer versions, bad translation rule */
    enum { N = 4 };
    const double t[N] = {0, 1, 2, 3};
    rot_pose k[N];
    for (int i = 0; i < N; i++) {
        k[i].q = rot_i_quat(0, 0, 0, 1);
        k[i].t = v3(i, 0, 0);
    }
    rot_pose_curve *const SENT = (rot_pose_curve *)(uintptr_t)0x77;
    rot_pose_curve *c = SENT;
    rot_pose_curve_options z;
    memset(&z, 0, sizeof z);
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE, t, k, N, &z, &c), ROT_ENOTINIT);
    rot_pose_curve_options b = lit;
    b.version = ROT_POSE_CURVE_OPTIONS_VERSION + 1;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE, t, k, N, &b, &c), ROT_EINVAL);
    b = lit;
    b.rotation.version = 0;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE, t, k, N, &b, &c), ROT_ENOTINIT);
    b = lit;
    b.rotation.version = ROT_CURVE_OPTIONS_VERSION + 1;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE, t, k, N, &b, &c), ROT_EINVAL);
    const int bad_tr[3] = {-1, ROT_POSE_TRANSLATION_COUNT, 99};
    for (int i = 0; i < 3; i++) {
        b = lit;
        b.translation = (rot_pose_translation)bad_tr[i];
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SPLINE, t, k, N, &b, &c),
                         ROT_EINVAL);
    }
    ck_assert_ptr_eq(c, SENT);
    /* the kinds through ROT_CURVE_KIND_COUNT: one past is refused */
    ck_assert_int_eq(
        rot_pose_curve_create((rot_curve_kind)ROT_CURVE_KIND_COUNT, t, k, N, &c), ROT_EINVAL);
    ck_assert_ptr_eq(c, SENT);
}
END_TEST

static Suite *pose_curve_suite(void)
{
    Suite *s = suite_create("pose_curve");
    ADD_CASE_T(s, test_free_body_decoupled_slerp_exact, 120);
    ADD_CASE_T(s, test_free_body_screw_is_wrong, 120);
    ADD_CASE_T(s, test_free_body_clamped_cubics_exact, 120);
    ADD_CASE_T(s, test_keys_interpolated, 120);
    ADD_CASE_T(s, test_rates_finite_differences, 120);
    ADD_CASE_T(s, test_translation_continuity, 120);
    ADD_CASE_T(s, test_translation_reproduces_polynomials, 120);
    ADD_LOOP_CASE_T(s, test_periodic, 0, 2, 120);
    ADD_CASE_T(s, test_tum_decimated_spline_beats_slerp, 120);
    ADD_CASE_T(s, test_screw_mode_matches_pairwise, 120);
    ADD_CASE_T(s, test_extrapolation_policies, 120);
    ADD_CASE_T(s, test_eval_n_matches_eval, 120);
    ADD_CASE_T(s, test_eval_n_rotations_equal_curve_eval_n, 120);
    ADD_CASE_T(s, test_eval_n_body_point_composition, 120);
    ADD_CASE_T(s, test_eval_n_body_origin_positions_equal_eval, 60);
    ADD_CASE_T(s, test_eval_n_slerp_origin_run_ends, 60);
    ADD_CASE_T(s, test_segment_search, 120);
    ADD_CASE_T(s, test_single_key, 120);
    ADD_CASE_T(s, test_create_bad_input, 120);
    ADD_CASE_T(s, test_smooth_free_body, 120);
    ADD_CASE_T(s, test_smooth_convolution, 120);
    ADD_CASE_T(s, test_smooth_bad_input, 120);
    ADD_CASE_T(s, test_pose_mean, 120);
    ADD_CASE(s, test_pose_mean_extreme_weights);
    ADD_CASE_T(s, test_pose_smoother_matches_batch, 120);
    ADD_CASE_T(s, test_pose_smooth_far_positions, 120);
    ADD_CASE_T(s, test_pose_smoother_window_errors, 120);
    ADD_CASE_T(s, test_pose_smoother_bad_input, 120);
    ADD_CASE_T(s, test_translation_auto_table, 120);
    ADD_CASE_T(s, test_translation_linear_closed_form, 120);
    ADD_CASE_T(s, test_translation_spline_c2_hermite_c1, 120);
    ADD_CASE_T(s, test_identical_keys_constant, 120);
    ADD_CASE_T(s, test_identical_keys_huge_span, 120);
    ADD_CASE_T(s, test_translation_tcb, 120);
    ADD_CASE_T(s, test_pose_curve_options_scheme, 120);
    ADD_CASE_T(s, test_rotation_options_as_curve, 120);
    return s;
}

int main(void)
{
    return t_run_suite(pose_curve_suite());
}
