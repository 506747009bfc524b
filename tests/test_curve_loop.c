/* test_curve_loop.c -- ROT_CURVE_EXTRAPOLATE_LOOP (knots.c) for rotation
 * and pose curves, and the PERIODIC tolerance for loops exported in float.
 *
 * References: the wrapped time is computed here independently in long
 * double (t_0 + fmodl(t - t_0, T)), and the curve is evaluated there
 * through the ordinary in-domain path. */
#include "testutil.h"
#include "testutil_case.h"

#include <float.h>
#include <string.h>

static rot_curve *loop_curve(rot_curve_kind kind, const double *t, const rot_quat *q, size_t n,
                             rot_curve_end end)
{
    rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
    o.extrapolate = ROT_CURVE_EXTRAPOLATE_LOOP;
    o.end = end;
    rot_curve *c = NULL;
    ck_assert_int_eq(rot_curve_create_ex(kind, t, q, n, &o, &c), ROT_OK);
    return c;
}

static void keys(t_rng *r, size_t n, double *t, rot_quat *q, int closed)
{
    double tt = 0.3;
    for (size_t i = 0; i < n; i++) {
        t[i] = tt;
        tt += 0.2 + t_rng_uniform(r);
        q[i] = t_rng_quat(r);
    }
    if (closed)
        q[n - 1] = q[0];
}

/* t + k T against the value at t (k periods away), for times inside */
START_TEST(test_loop_periods)
{
    t_rng r = {1201};
    enum { N = 7 };
    double t[N];
    rot_quat q[N];
    const rot_curve_kind kinds[4] = {ROT_CURVE_SLERP, ROT_CURVE_SPLINE, ROT_CURVE_BEZIER,
                                     ROT_CURVE_STEP};
    for (int ki = 0; ki < 4; ki++) {
        keys(&r, N, t, q, 0);
        rot_curve *c = loop_curve(kinds[ki], t, q, N, ROT_CURVE_END_NATURAL);
        double T = t[N - 1] - t[0];
        for (int s = 0; s < 200; s++) {
            double tin = t[0] + T * t_rng_uniform(&r);
            long k = (long)(t_rng_uniform(&r) * 2001) - 1000;
            double tt = tin + (double)k * T;
            /* the independent wrap, in long double */
            long double d = fmodl((long double)tt - (long double)t[0], (long double)T);
            if (d < 0)
                d += (long double)T;
            double tw = (double)((long double)t[0] + d);
            rot_quat a, b;
            rot_vec3 wa, wb;
            ck_assert_int_eq(rot_curve_eval(c, tt, &a, &wa, NULL), ROT_OK);
            ck_assert_int_eq(rot_curve_eval(c, tw, &b, &wb, NULL), ROT_OK);
            if (kinds[ki] == ROT_CURVE_STEP) {
                /* the same key unless tw is within rounding of a knot */
                int near = 0;
                for (size_t i = 0; i < N; i++)
                    near |= fabs(tw - t[i]) <= 1e-12 * (1 + fabs(tt));
                if (!near)
                    ck_assert(memcmp(&a, &b, sizeof a) == 0);
                continue;
            }
            /* the phase is t's own rounding: a few eps |t| */
            double dt = 8.0 * DBL_EPSILON * fmax(fabs(tt), t[N - 1]);
            ck_assert_msg(t_quat_diff(&a, &b) <= 1e-14 + 2.0 * dt * t_vnorm(&wb),
                          "kind %d t=%.17g: %g", (int)kinds[ki], tt, t_quat_diff(&a, &b));
        }
        /* t_0 + k T computed in double: exactly the value at t_0; t_{n-1} too */
        rot_quat q0, qk;
        ck_assert_int_eq(rot_curve_eval(c, t[0], &q0, NULL, NULL), ROT_OK);
        for (long k = -3000; k <= 3000; k += 7) {
            ck_assert_int_eq(rot_curve_eval(c, t[0] + (double)k * T, &qk, NULL, NULL), ROT_OK);
            ck_assert_msg(memcmp(&q0, &qk, sizeof q0) == 0, "kind %d k %ld", (int)kinds[ki], k);
        }
        ck_assert_int_eq(rot_curve_eval(c, t[N - 1], &qk, NULL, NULL), ROT_OK);
        ck_assert(memcmp(&q0, &qk, sizeof q0) == 0);
        /* huge |t|: no phase is resolved; the value at t_0, finite */
        ck_assert_int_eq(rot_curve_eval(c, 1e300, &qk, NULL, NULL), ROT_OK);
        ck_assert(memcmp(&q0, &qk, sizeof q0) == 0);
        ck_assert_int_eq(rot_curve_eval(c, -DBL_MAX, &qk, NULL, NULL), ROT_OK);
        ck_assert(memcmp(&q0, &qk, sizeof q0) == 0);
        /* not finite: refused */
        ck_assert_int_eq(rot_curve_eval(c, (double)INFINITY, &qk, NULL, NULL), ROT_EDOM);
        rot_curve_free(c);
    }
}
END_TEST

/* eval_n equals eval, bit for bit outside the domain (and within the
 * documented rounding inside) */
START_TEST(test_loop_eval_n)
{
    t_rng r = {1202};
    enum { N = 6, M = 500 };
    double t[N], ts[M];
    rot_quat q[N], qn[M];
    rot_vec3 wn[M], an[M];
    for (int kind = 0; kind < ROT_CURVE_KIND_COUNT; kind++) {
        if (kind == ROT_CURVE_HERMITE || kind == ROT_CURVE_GLTF_CUBICSPLINE)
            continue;
        keys(&r, N, t, q, 0);
        rot_curve *c = loop_curve((rot_curve_kind)kind, t, q, kind == ROT_CURVE_SPLINE_RECURSIVE ? 4 : N,
                                  ROT_CURVE_END_NATURAL);
        double t0, t1;
        rot_curve_domain(c, &t0, &t1);
        for (int pattern = 0; pattern < 2; pattern++) {
            for (int j = 0; j < M; j++)
                ts[j] = pattern == 0 ? t0 - 3.0 * (t1 - t0) + 7.0 * (t1 - t0) * j / (M - 1)
                                     : t0 + (t1 - t0) * (20.0 * t_rng_uniform(&r) - 10.0);
            ck_assert_int_eq(rot_curve_eval_n(c, ts, M, qn, wn, an), ROT_OK);
            for (int j = 0; j < M; j++) {
                rot_quat qq;
                rot_vec3 w, a;
                ck_assert_int_eq(rot_curve_eval(c, ts[j], &qq, &w, &a), ROT_OK);
                ck_assert(memcmp(&w, &wn[j], sizeof w) == 0 && memcmp(&a, &an[j], sizeof a) == 0);
                if (ts[j] < t0 || ts[j] >= t1)
                    ck_assert(memcmp(&qq, &qn[j], sizeof qq) == 0);
                else
                    ck_assert(t_quat_diff(&qq, &qn[j]) <= 4.0 * DBL_EPSILON * 2.0);
            }
        }
        rot_curve_free(c);
    }
}
END_TEST

/* PERIODIC + LOOP: C1 (BEZIER, SQUAD) or C2 (SPLINE) across the wrap */
START_TEST(test_loop_periodic_smooth)
{
    t_rng r = {1203};
    enum { N = 8 };
    double t[N];
    rot_quat q[N];
    keys(&r, N, t, q, 1);
    const rot_curve_kind kinds[3] = {ROT_CURVE_SPLINE, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};
    for (int ki = 0; ki < 3; ki++) {
        rot_curve *c = loop_curve(kinds[ki], t, q, N, ROT_CURVE_END_PERIODIC);
        double T = t[N - 1] - t[0], d = 1e-7;
        for (int k = -2; k <= 2; k++) {
            double tb = t[0] + (double)k * T; /* a period boundary */
            rot_quat ql, qr;
            rot_vec3 wl, wr, al, ar;
            ck_assert_int_eq(rot_curve_eval(c, tb - d, &ql, &wl, &al), ROT_OK);
            ck_assert_int_eq(rot_curve_eval(c, tb + d, &qr, &wr, &ar), ROT_OK);
            ck_assert(t_quat_diff(&ql, &qr) <= 3.0 * d * fmax(1.0, t_vnorm(&wl)));
            ck_assert_msg(t_vec_diff(&wl, &wr) <= 1e-5 * fmax(1.0, t_vnorm(&wl)), "kind %d w %g",
                          (int)kinds[ki], t_vec_diff(&wl, &wr));
            if (kinds[ki] == ROT_CURVE_SPLINE)
                ck_assert_msg(t_vec_diff(&al, &ar) <= 1e-4 * fmax(1.0, t_vnorm(&al)), "a %g",
                              t_vec_diff(&al, &ar));
        }
        rot_curve_free(c);
    }
}
END_TEST

/* A loop exported in float: keys[n-1] = keys[0] rounded to float32 */
START_TEST(test_periodic_tolerance_float_loop)
{
    t_rng r = {1204};
    enum { N = 6 };
    double t[N];
    rot_quat q[N];
    double dist = 0.0;
    for (int trial = 0; trial < 50 && !(dist > 2e-8); trial++) {
        keys(&r, N, t, q, 1);
        q[N - 1].x = (double)(float)q[0].x;
        q[N - 1].y = (double)(float)q[0].y;
        q[N - 1].z = (double)(float)q[0].z;
        q[N - 1].w = (double)(float)q[0].w;
        dist = rot_quat_distance(&q[0], &q[N - 1]);
    }
    ck_assert(dist > ROT_CURVE_PERIODIC_TOLERANCE && dist < 1e-6); /* about 6e-8 rad */
    const rot_curve_kind kinds[3] = {ROT_CURVE_SPLINE, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};
    for (int ki = 0; ki < 3; ki++) {
        rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
        o.end = ROT_CURVE_END_PERIODIC;
        o.extrapolate = ROT_CURVE_EXTRAPOLATE_LOOP;
        rot_curve *sentinel = (rot_curve *)(void *)t, *c = sentinel;
        ck_assert_int_eq(rot_curve_create_ex(kinds[ki], t, q, N, &o, &c), ROT_EDOM);
        ck_assert_ptr_eq(c, sentinel);
        o.periodic_tolerance = 1e-6;
        ck_assert_int_eq(rot_curve_create_ex(kinds[ki], t, q, N, &o, &c), ROT_OK);
        rot_quat a;
        ck_assert_int_eq(rot_curve_eval(c, t[0] + 3.5 * (t[N - 1] - t[0]), &a, NULL, NULL),
                         ROT_OK);
        ck_assert(fabs(rot_quat_norm(&a) - 1.0) <= 1e-15);
        rot_curve_free(c);
    }
}
END_TEST

/* One key: constant under LOOP. Pose curves wrap their positions too. */
START_TEST(test_loop_one_key_and_pose)
{
    double t1[1] = {4.0};
    rot_quat q1[1] = {{0, 0, 0.6, 0.8}};
    rot_curve *c = loop_curve(ROT_CURVE_SPLINE, t1, q1, 1, ROT_CURVE_END_NATURAL);
    rot_quat a;
    rot_vec3 w, al;
    ck_assert_int_eq(rot_curve_eval(c, -123.0, &a, &w, &al), ROT_OK);
    ck_assert(a.z == 0.6 && a.w == 0.8 && t_vnorm(&w) == 0 && t_vnorm(&al) == 0);
    rot_curve_free(c);

    t_rng r = {1205};
    enum { N = 5, M = 200 };
    double t[N];
    rot_quat q[N];
    keys(&r, N, t, q, 0);
    rot_pose k[N];
    for (int i = 0; i < N; i++) {
        k[i].q = q[i];
        k[i].t = (rot_vec3){t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r)};
    }
    double T = t[N - 1] - t[0];
    for (int mode = 0; mode < 2; mode++) {
        rot_pose_curve_options o;
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_LOOP;
        o.mode = mode ? ROT_POSE_SCREW : ROT_POSE_DECOUPLED;
        o.body_point = mode ? (rot_vec3){0, 0, 0} : (rot_vec3){0.1, -0.2, 0.3};
        rot_pose_curve *pc = NULL;
        ck_assert_int_eq(rot_pose_curve_create_ex(mode ? ROT_CURVE_SLERP : ROT_CURVE_SPLINE, t, k,
                                                  N, &o, &pc),
                         ROT_OK);
        double ts[M];
        rot_pose pn[M];
        rot_vec3 vn[M];
        for (int j = 0; j < M; j++)
            ts[j] = t[0] + T * (8.0 * t_rng_uniform(&r) - 4.0);
        ck_assert_int_eq(rot_pose_curve_eval_n(pc, ts, M, pn, vn, NULL), ROT_OK);
        for (int j = 0; j < M; j++) {
            long double d = fmodl((long double)ts[j] - (long double)t[0], (long double)T);
            if (d < 0)
                d += (long double)T;
            double tw = (double)((long double)t[0] + d);
            rot_pose pa, pb;
            rot_vec3 va, vb;
            ck_assert_int_eq(rot_pose_curve_eval(pc, ts[j], &pa, &va, NULL), ROT_OK);
            ck_assert_int_eq(rot_pose_curve_eval(pc, tw, &pb, &vb, NULL), ROT_OK);
            if (ts[j] < t[0] || ts[j] >= t[N - 1])
                ck_assert_msg(memcmp(&pa, &pn[j], sizeof pa) == 0, "mode %d t %.17g: %g %g", mode, ts[j], t_quat_diff(&pa.q, &pn[j].q), t_vec_diff(&pa.t, &pn[j].t));
            ck_assert(t_quat_diff(&pa.q, &pb.q) <= 1e-13);
            ck_assert_msg(t_vec_diff(&pa.t, &pb.t) <= 1e-12 * (1 + t_vnorm(&vb)), "mode %d: %g",
                          mode, t_vec_diff(&pa.t, &pb.t));
        }
        rot_pose_curve_free(pc);
    }
}
END_TEST

static Suite *loop_suite(void)
{
    Suite *s = suite_create("curve_loop");
    ADD_CASE_T(s, test_loop_periods, 600);
    ADD_CASE_T(s, test_loop_eval_n, 600);
    ADD_CASE_T(s, test_loop_periodic_smooth, 600);
    ADD_CASE_T(s, test_periodic_tolerance_float_loop, 600);
    ADD_CASE_T(s, test_loop_one_key_and_pose, 600);
    return s;
}

int main(void)
{
    return t_run_suite(loop_suite());
}
