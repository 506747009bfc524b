/* test_contract_se3.c -- the bad-input contract of the SE(3) (poses, pose curves, pose smoothing and mean):
 * README.md, section "Bad input: the contract", table "SE(3)", one test
 * per row (the row names the test without its "test_" prefix; each test is
 * a TCase of that name, so CK_RUN_CASE=<name> runs one).
 *
 * What every test checks besides the documented status (outputs untouched
 * on error, inputs never modified, huge counts refused in a forked child
 * against a PROT_NONE guard page), and the helpers that check it, are in
 * contract_util.h.
 *
 * Every row tests what the header documents. A test that fails because the
 * library does not do what its header says is marked FINDING: it states the
 * documented behaviour and stays as it is until the library is fixed. */
#define _GNU_SOURCE 1
#include "contract_util.h"
#include "testutil_case.h"

/* ======================================================================
 * SE(3)
 * ==================================================================== */

static rot_pose P(rot_quat q, rot_vec3 t)
{
    rot_pose p = {q, t};
    return p;
}

/* Component i (0..6) of a pose. */
static double *pc(rot_pose *p, int i)
{
    return i < 4 ? qc(&p->q, i) : vc(&p->t, i - 4);
}

START_TEST(test_se3_from_mat4)
{
    rot_pose p0 = P(Q(0.1, 0.2, -0.3, 0.9), V(1, 2, 3)), out;
    rot_quat_normalize(&p0.q, &p0.q);
    rot_mat4 m0;
    rot_pose_to_mat4(&p0, &m0);
    sent(&out, sizeof out);
    ck_assert_int_eq(rot_pose_from_mat4(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_from_mat4(&m0, NULL), ROT_EINVAL);
    for (int b = 0; b < 3; b++) {
        for (int k = 0; k < 16; k++) {
            rot_mat4 m = m0, mc;
            m.m[k / 4][k % 4] = BAD[b];
            mc = m;
            ck_assert_msg(rot_pose_from_mat4(&m, &out) == ROT_EDOM, "entry %d bad %d", k, b);
            ck_assert(memcmp(&m, &mc, sizeof m) == 0);
        }
    }
    const double last[4][4] = {{0, 0, 0, 2}, {D_SUB, 0, 0, 1}, {0, 0, 1e-300, 1}, {0, 0, 0, 0}};
    for (int k = 0; k < 4; k++) {
        rot_mat4 m = m0;
        for (int j = 0; j < 4; j++)
            m.m[3][j] = last[k][j];
        ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
    }
    rot_mat4 ms = m0; /* scaled block */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            ms.m[i][j] *= 1.5;
    ck_assert_int_eq(rot_pose_from_mat4(&ms, &out), ROT_EDOM);
    ck_assert(SENT_OK(out));
    /* -0.0 in the last row is 0 */
    rot_mat4 mz = m0;
    mz.m[3][0] = mz.m[3][1] = mz.m[3][2] = -0.0;
    ck_assert_int_eq(rot_pose_from_mat4(&mz, &out), ROT_OK);
    ck_assert(t_quat_diff(&out.q, &p0.q) < 1e-15);
}
END_TEST

START_TEST(test_se3_exp_log)
{
    rot_twist xi = {V(1, 2, 3), V(0.1, -0.2, 0.3)}, ox;
    rot_pose p = P(Q(0.1, 0.2, -0.3, 0.9), V(1, 2, 3)), op;
    sent(&op, sizeof op);
    sent(&ox, sizeof ox);
    ck_assert_int_eq(rot_se3_exp(NULL, &op), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_exp(&xi, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_log(NULL, &ox), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_log(&p, NULL), ROT_EINVAL);
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 6; i++) {
            rot_twist x = xi, xc;
            *vc(i < 3 ? &x.rho : &x.phi, i % 3) = BAD[b];
            xc = x;
            ck_assert_int_eq(rot_se3_exp(&x, &op), ROT_EDOM);
            ck_assert(memcmp(&x, &xc, sizeof x) == 0);
        }
        for (int i = 0; i < 7; i++) {
            rot_pose pp = p, ppc;
            *pc(&pp, i) = BAD[b];
            ppc = pp;
            ck_assert_int_eq(rot_se3_log(&pp, &ox), ROT_EDOM);
            ck_assert(memcmp(&pp, &ppc, sizeof pp) == 0);
        }
    }
    rot_pose pz = P(Q(0, 0, 0, 0), V(1, 2, 3));
    ck_assert_int_eq(rot_se3_log(&pz, &ox), ROT_EDOM);
    pz.q = Q(-0.0, -0.0, -0.0, -0.0);
    ck_assert_int_eq(rot_se3_log(&pz, &ox), ROT_EDOM);
    ck_assert(SENT_OK(op) && SENT_OK(ox));
    /* non-unit q: normalised (any scale) */
    rot_twist r0, r1;
    const double scales[3] = {1e-300, -1e300, 1e-310};
    for (int s = 0; s < 3; s++) {
        rot_pose ps = p, pr = p;
        for (int i = 0; i < 4; i++)
            *pc(&ps, i) *= scales[s];
        pr.q = q_ref(ps.q, p.q, scales[s]);
        ck_assert_int_eq(rot_se3_log(&pr, &r0), ROT_OK);
        ck_assert_int_eq(rot_se3_log(&ps, &r1), ROT_OK);
        ck_assert(t_vec_diff(&r0.phi, &r1.phi) < 1e-14 && t_vec_diff(&r0.rho, &r1.rho) < 1e-13);
    }
    /* -0.0 / subnormal twist: identity rotation, t = rho bit for bit */
    rot_twist xz = {V(D_SUB, -0.0, 1.0), V(-0.0, D_SUB, 0.0)};
    ck_assert_int_eq(rot_se3_exp(&xz, &op), ROT_OK);
    ck_assert(op.q.w == 1.0 && op.t.x == D_SUB && op.t.z == 1.0);
}
END_TEST

START_TEST(test_se3_screw)
{
    rot_pose a = P(rz(0.2), V(1, 0, 0)), b = P(rx(0.5), V(0, 2, 0)), o;
    sent(&o, sizeof o);
    ck_assert_int_eq(rot_pose_interpolate_screw(NULL, &b, 0.5, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, NULL, 0.5, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, 0.5, NULL), ROT_EINVAL);
    for (int bb = 0; bb < 3; bb++) {
        ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, BAD[bb], &o), ROT_EDOM);
        for (int i = 0; i < 14; i++) {
            rot_pose x = a, y = b, xc, yc;
            *pc(i < 7 ? &x : &y, i % 7) = BAD[bb];
            xc = x;
            yc = y;
            /* at s = 0 and s = 1 too (the endpoint shortcuts) */
            const double ss[3] = {0.0, 0.5, 1.0};
            for (int k = 0; k < 3; k++)
                ck_assert_msg(rot_pose_interpolate_screw(&x, &y, ss[k], &o) == ROT_EDOM,
                              "comp %d bad %d s %g", i, bb, ss[k]);
            ck_assert(memcmp(&x, &xc, sizeof x) == 0 && memcmp(&y, &yc, sizeof y) == 0);
        }
    }
    rot_pose z = P(Q(0, 0, 0, 0), V(0, 0, 0));
    ck_assert_int_eq(rot_pose_interpolate_screw(&z, &b, 0.5, &o), ROT_EDOM);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &z, 0.0, &o), ROT_EDOM);
    ck_assert(SENT_OK(o));
}
END_TEST

/* ---- pose curves ---------------------------------------------------------- */

static void pose_data(double *t, rot_pose *k)
{
    for (int i = 0; i < NK; i++) {
        t[i] = 0.5 * i;
        rot_quat a = rz(0.3 * i), b = rx(0.1 * i);
        rot_quat_mul(&a, &b, &k[i].q);
        k[i].t = V(0.1 * i, 0.2 * i * i, -0.3 * i);
    }
}

START_TEST(test_pose_curve_create)
{
    double t[NK];
    rot_pose k[NK], kc[NK];
    pose_data(t, k);
    memcpy(kc, k, sizeof k);
    rot_pose_curve *c;
    rot_pose_curve_options o;
    for (int kk = 0; kk < 5; kk++) {
        rot_curve_kind kind = KINDS[kk];
        for (int mode = 0; mode < 2; mode++) {
            if (mode == ROT_POSE_SCREW && kind != ROT_CURVE_SLERP)
                continue;
            ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
            o.mode = (rot_pose_mode)mode;
            sent(&c, sizeof c);
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, NULL, k, NK, &o, &c), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, NULL, NK, &o, &c), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, NULL), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, 0, &o, &c), ROT_EINVAL);
            /* times: bad value at each position, duplicate, swapped */
            for (int i = 0; i < NK; i++) {
                for (int b = 0; b < 3; b++) {
                    double tt[NK];
                    memcpy(tt, t, sizeof t);
                    tt[i] = BAD[b];
                    ck_assert_msg(rot_pose_curve_create_ex(kind, tt, k, NK, &o, &c) == ROT_EDOM,
                                  "kind %d mode %d time %d bad %d", kk, mode, i, b);
                }
                if (i + 1 < NK) {
                    double tt[NK];
                    memcpy(tt, t, sizeof t);
                    tt[i + 1] = tt[i];
                    ck_assert_int_eq(rot_pose_curve_create_ex(kind, tt, k, NK, &o, &c), ROT_EDOM);
                    memcpy(tt, t, sizeof t);
                    tt[i] = t[i + 1];
                    tt[i + 1] = t[i];
                    ck_assert_int_eq(rot_pose_curve_create_ex(kind, tt, k, NK, &o, &c), ROT_EDOM);
                }
            }
            /* keys: bad value in each of the 7 components, zero q */
            for (int i = 0; i < NK; i++) {
                for (int b = 0; b < 4; b++) {
                    for (int comp = 0; comp < 7; comp++) {
                        rot_pose kk2[NK];
                        memcpy(kk2, k, sizeof k);
                        if (b == 3) {
                            if (comp > 1)
                                continue;
                            kk2[i].q = comp ? Q(0, 0, 0, 0) : Q(-0.0, -0.0, -0.0, -0.0);
                        } else {
                            *pc(&kk2[i], comp) = BAD[b];
                        }
                        ck_assert_msg(rot_pose_curve_create_ex(kind, t, kk2, NK, &o, &c) ==
                                          ROT_EDOM,
                                      "kind %d mode %d key %d bad %d comp %d", kk, mode, i, b,
                                      comp);
                    }
                }
            }
            ck_assert(SENT_OK(c));
            ck_assert(memcmp(k, kc, sizeof k) == 0);
        }
        /* options */
        sent(&c, sizeof c);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.version = 0;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_ENOTINIT);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.version = 0;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_ENOTINIT);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)2;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.end = (rot_curve_end)3;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.tangent = (rot_curve_tangent)-1;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.extrapolate = (rot_curve_extrapolate)7;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        if (kind != ROT_CURVE_SLERP) {
            ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
            o.mode = ROT_POSE_SCREW;
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        }
        int uses_end = kind == ROT_CURVE_BEZIER || kind == ROT_CURVE_SQUAD ||
                       kind == ROT_CURVE_SPLINE;
        if (uses_end) {
            ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
            o.rotation.end = ROT_CURVE_END_PERIODIC;
            rot_pose k2[2] = {k[0], k[0]};
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k2, 2, &o, &c), ROT_EINVAL);
            /* periodic keys that do not close */
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EDOM);
        }
        for (int b = 0; b < 3; b++) {
            for (int i = 0; i < 3; i++) {
                ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
                *vc(&o.body_point, i) = BAD[b];
                ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EDOM);
                if (uses_end) {
                    for (int e = 0; e < 2; e++) {
                        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
                        o.rotation.end = ROT_CURVE_END_CLAMPED;
                        *vc(e ? &o.velocity_end : &o.velocity_start, i) = BAD[b];
                        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c),
                                         ROT_EDOM);
                        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
                        o.rotation.end = ROT_CURVE_END_CLAMPED;
                        *vc(e ? &o.rotation.omega_end : &o.rotation.omega_start, i) = BAD[b];
                        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c),
                                         ROT_EDOM);
                    }
                }
            }
        }
        ck_assert(SENT_OK(c));
    }
    sent(&c, sizeof c);
    ck_assert_int_eq(rot_pose_curve_create((rot_curve_kind)ROT_CURVE_KIND_COUNT, t, k, NK, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_create((rot_curve_kind)-1, t, k, NK, &c), ROT_EINVAL);
    ck_assert(SENT_OK(c));
    ck_assert_int_eq(rot_pose_curve_options_init(NULL, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_EINVAL);
}
END_TEST

START_TEST(test_pose_curve_eval)
{
    double t[NK];
    rot_pose k[NK];
    pose_data(t, k);
    for (int mode = 0; mode < 2; mode++) {
        rot_pose_curve_options o;
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)mode;
        o.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_ERROR;
        rot_pose_curve *c;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, t, k, NK, &o, &c), ROT_OK);
        rot_pose p;
        rot_vec3 v, w;
        sent(&p, sizeof p);
        sent(&v, sizeof v);
        sent(&w, sizeof w);
        ck_assert_int_eq(rot_pose_curve_eval(NULL, 0.5, &p, &v, &w), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_eval(c, 0.5, NULL, &v, &w), ROT_EINVAL);
        for (int b = 0; b < 3; b++)
            ck_assert_int_eq(rot_pose_curve_eval(c, BAD[b], &p, &v, &w), ROT_EDOM);
        ck_assert_int_eq(rot_pose_curve_eval(c, nextafter(0.0, -1.0), &p, &v, &w), ROT_EDOM);
        ck_assert_int_eq(rot_pose_curve_eval(c, nextafter(2.0, 3.0), &p, &v, &w), ROT_EDOM);
        ck_assert(SENT_OK(p) && SENT_OK(v) && SENT_OK(w));
        ck_assert_int_eq(rot_pose_curve_eval(c, -0.0, &p, NULL, NULL), ROT_OK);

        /* eval_n */
        double tt[6] = {0.1, 1.9, 0.7, 0.7, 0.0, 2.0}, tc[6];
        memcpy(tc, tt, sizeof tt);
        rot_pose ps[6];
        rot_vec3 vs[6], ws[6];
        ck_assert_int_eq(rot_pose_curve_eval_n(NULL, NULL, 0, NULL, NULL, NULL), ROT_OK);
        sent(ps, sizeof ps);
        sent(vs, sizeof vs);
        sent(ws, sizeof ws);
        ck_assert_int_eq(rot_pose_curve_eval_n(NULL, tt, 6, ps, vs, ws), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_eval_n(c, NULL, 6, ps, vs, ws), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_eval_n(c, tt, 6, NULL, vs, ws), ROT_EINVAL);
        for (int i = 0; i < 6; i++) {
            for (int b = 0; b < 4; b++) {
                double t2[6];
                memcpy(t2, tt, sizeof tt);
                t2[i] = b < 3 ? BAD[b] : -1.0;
                ck_assert_int_eq(rot_pose_curve_eval_n(c, t2, 6, ps, vs, ws), ROT_EDOM);
            }
        }
        ck_assert(is_sent(ps, sizeof ps) && is_sent(vs, sizeof vs) && is_sent(ws, sizeof ws));
        ck_assert_int_eq(rot_pose_curve_eval_n(c, tt, 6, ps, vs, ws), ROT_OK);
        ck_assert(memcmp(tt, tc, sizeof tt) == 0);
        for (int i = 0; i < 6; i++) {
            ck_assert_int_eq(rot_pose_curve_eval(c, tt[i], &p, &v, &w), ROT_OK);
            ck_assert(t_quat_diff(&p.q, &ps[i].q) < 1e-15 && t_vec_diff(&p.t, &ps[i].t) < 1e-14);
        }
        /* getters on a real curve */
        ck_assert_int_eq(rot_pose_curve_get_mode(c), mode);
        ck_assert_uint_eq(rot_pose_curve_key_count(c), NK);
        double d0, d1;
        rot_pose_curve_domain(c, &d0, &d1);
        ck_assert(d0 == 0.0 && d1 == 2.0);
        sent(&d0, sizeof d0);
        rot_pose_curve_domain(c, &d0, NULL);
        ck_assert(d0 == 0.0);
        rot_pose_curve_domain(c, NULL, &d1);
        ck_assert(d1 == 2.0);
        rot_pose_curve_free(c);
    }
    rot_pose_curve_free(NULL);
    ck_assert_int_eq(rot_pose_curve_get_mode(NULL), ROT_POSE_DECOUPLED);
    ck_assert_uint_eq(rot_pose_curve_key_count(NULL), 0);
    double t0, t1;
    sent(&t0, sizeof t0);
    sent(&t1, sizeof t1);
    rot_pose_curve_domain(NULL, &t0, &t1);
    ck_assert(SENT_OK(t0) && SENT_OK(t1));
}
END_TEST

/* EXTEND far outside the domain: ROT_ERANGE in both modes beyond
 * ROT_CURVE_EXTEND_MAX end-segment lengths (the rule of rot_curve_eval),
 * outputs untouched; eval_n checks all times first and writes nothing. */
START_TEST(test_pose_curve_extend_far)
{
    double t[NK];
    rot_pose k[NK];
    pose_data(t, k);
    for (int mode = 0; mode < 2; mode++) {
        rot_pose_curve_options o;
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)mode;
        o.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
        rot_pose_curve *c;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, t, k, NK, &o, &c), ROT_OK);
        const double far = 2.0 + 1e9; /* 2e9 end-segment lengths */
        rot_pose p;
        rot_vec3 v, w;
        sent(&p, sizeof p);
        sent(&v, sizeof v);
        sent(&w, sizeof w);
        rot_status st1 = rot_pose_curve_eval(c, far, &p, &v, &w);
        ck_assert_msg(st1 == ROT_ERANGE, "mode %d: status %d", mode, st1);
        ck_assert(SENT_OK(p) && SENT_OK(v) && SENT_OK(w));
        ck_assert_int_eq(rot_pose_curve_eval(c, -far, &p, &v, &w), ROT_ERANGE);
        ck_assert(SENT_OK(p) && SENT_OK(v) && SENT_OK(w));
        /* within the bound: evaluated */
        ck_assert_int_eq(rot_pose_curve_eval(c, 2.0 + 0.25 * ROT_CURVE_EXTEND_MAX, &p, &v, &w),
                         ROT_OK);
        ck_assert(unit_q(p.q));
        /* eval_n with the far time after more than one internal chunk */
        double tt[70];
        rot_pose ps[70];
        rot_vec3 vs[70], ws[70];
        for (int i = 0; i < 70; i++)
            tt[i] = 0.02 * i;
        tt[69] = far;
        sent(ps, sizeof ps);
        sent(vs, sizeof vs);
        sent(ws, sizeof ws);
        rot_status st = rot_pose_curve_eval_n(c, tt, 70, ps, vs, ws);
        rot_pose_curve_free(c); /* before the assertions: no leak when they fail */
        ck_assert_int_eq(st, ROT_ERANGE);
        ck_assert_msg(is_sent(ps, sizeof ps) && is_sent(vs, sizeof vs) && is_sent(ws, sizeof ws),
                      "mode %d: status %d but outputs written", mode, st);
    }
}
END_TEST

/* Knot spacings below ROT_CURVE_MIN_SPACING: ROT_ERANGE in both modes,
 * *out untouched (header). */
START_TEST(test_pose_curve_spacing)
{
    rot_pose k[3];
    for (int i = 0; i < 3; i++) {
        k[i].q = rz(0.2 * i);
        k[i].t = V(i, 0, 0);
    }
    const double small[3] = {D_SUB, 1e-300, 0.5 * ROT_CURVE_MIN_SPACING};
    for (int kk = 0; kk < 5; kk++) {
        for (int mode = 0; mode < 2; mode++) {
            if (mode == ROT_POSE_SCREW && KINDS[kk] != ROT_CURVE_SLERP)
                continue;
            for (int j = 0; j < 3; j++) {
                double t[3] = {0.0, small[j], 1.0};
                rot_pose_curve_options o;
                ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
                o.mode = (rot_pose_mode)mode;
                rot_pose_curve *c;
                sent(&c, sizeof c);
                rot_status st = rot_pose_curve_create_ex(KINDS[kk], t, k, 3, &o, &c);
                if (st == ROT_OK)
                    rot_pose_curve_free(c); /* before the assertion: no leak */
                ck_assert_msg(st == ROT_ERANGE, "kind %d mode %d spacing %g: status %d", kk,
                              mode, small[j], st);
                ck_assert(SENT_OK(c));
            }
        }
    }
}
END_TEST

static int child_pose_curve_create(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int k = 0; k < 5; k++) {
        rot_pose_curve *c;
        sent(&c, sizeof c);
        rot_status st = rot_pose_curve_create(KINDS[k], s.t, s.pose, n, &c);
        if (st != ROT_EINVAL || !SENT_OK(c)) {
            fprintf(stderr, "rot_pose_curve_create kind %d n = %zu: status %d\n", k, n, st);
            ok = 0;
        }
    }
    return ok;
}

static int child_pose_curve_eval_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_pose_curve *c = NULL;
    if (rot_pose_curve_create(ROT_CURVE_SPLINE, s.t, s.pose, 3, &c) != ROT_OK)
        return 0;
    rot_pose *out = (rot_pose *)(void *)s.out; /* 96 bytes: one pose */
    rot_status st = rot_pose_curve_eval_n(c, s.t, n, out, NULL, NULL);
    rot_pose_curve_free(c);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_pose_curve_eval_n n = %zu: status %d\n", n, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_pose_curve_huge_create)
{
    CHECK_HUGE(child_pose_curve_create, sizeof(rot_pose));
    CHECK_HUGE(child_pose_curve_create, sizeof(rot_quat));
}
END_TEST

START_TEST(test_pose_curve_huge_eval_n)
{
    /* Header: an n whose byte count (of the poses) overflows size_t is
     * ROT_EINVAL, before t[] is read. */
    CHECK_HUGE(child_pose_curve_eval_n, sizeof(rot_pose));
}
END_TEST

/* ---- pose smoothing and mean ------------------------------------------------ */

START_TEST(test_pose_smooth)
{
    rot_pose in[NS], inc[NS], out[NS], ref[NS];
    for (int i = 0; i < NS; i++) {
        rot_quat a = rz(0.1 * i), b = rx(0.02 * (i % 2));
        rot_quat_mul(&a, &b, &in[i].q);
        in[i].t = V(0.1 * i, 0.01 * i * i, 1.0);
    }
    memcpy(inc, in, sizeof in);
    double w3[3] = {1, 2, 1};
    rot_vec3 bp = V(0.1, 0.2, 0.3);
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_smooth(me, NULL, NS, w3, 3, &bp, NULL, out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 3, &bp, NULL, NULL, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth(me, in, 0, w3, 3, &bp, NULL, out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 0, &bp, NULL, out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 2, &bp, NULL, out, &info), ROT_EINVAL);
        rot_smooth_options o;
        ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
        o.version = ROT_SMOOTH_OPTIONS_VERSION + 1;
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 3, &bp, &o, out, &info), ROT_EINVAL);
        for (int b = 0; b < 3; b++) {
            for (int i = 0; i < 3; i++) {
                rot_vec3 bb = bp;
                *vc(&bb, i) = BAD[b];
                ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 3, &bb, NULL, out, &info),
                                 ROT_EDOM);
                double w[3] = {1, 2, 1};
                w[i] = BAD[b];
                ck_assert_int_eq(rot_pose_smooth(me, in, NS, w, 3, &bp, NULL, out, &info),
                                 ROT_EDOM);
            }
            for (int k = 0; k < NS; k++) {
                for (int comp = 0; comp < 7; comp++) {
                    rot_pose x[NS];
                    memcpy(x, in, sizeof in);
                    *pc(&x[k], comp) = BAD[b];
                    ck_assert_msg(rot_pose_smooth(me, x, NS, w3, 3, &bp, NULL, out, &info) ==
                                      ROT_EDOM,
                                  "method %d pose %d comp %d bad %d", m, k, comp, b);
                }
            }
        }
        double wneg[3] = {1, -1, 1}, wz[3] = {0, 0, 0}, wl[3] = {1, 0, 0};
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, wneg, 3, NULL, NULL, out, &info), ROT_EDOM);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, wz, 3, NULL, NULL, out, &info), ROT_EDOM);
        rot_pose x[NS];
        memcpy(x, in, sizeof in);
        x[3].q = Q(0, 0, 0, 0);
        ck_assert_int_eq(rot_pose_smooth(me, x, NS, w3, 3, NULL, NULL, out, &info), ROT_EDOM);
        ck_assert(is_sent(out, sizeof out));
        /* a window of zero weight: nothing written to out (unlike
         * rot_smooth_ex), info->index names it */
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, wl, 3, NULL, NULL, out, &info), ROT_EDOM);
        ck_assert_uint_eq(info.index, 0);
        ck_assert(is_sent(out, sizeof out));
        ck_assert(memcmp(in, inc, sizeof in) == 0);
        /* out may alias in */
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 3, &bp, NULL, ref, NULL), ROT_OK);
        ck_assert(memcmp(in, inc, sizeof in) == 0);
        memcpy(x, in, sizeof in);
        ck_assert_int_eq(rot_pose_smooth(me, x, NS, w3, 3, &bp, NULL, x, NULL), ROT_OK);
        ck_assert(memcmp(x, ref, sizeof x) == 0);
    }
    sent(out, sizeof out);
    ck_assert_int_eq(rot_pose_smooth((rot_smooth_method)3, in, NS, w3, 3, NULL, NULL, out, NULL),
                     ROT_EINVAL);
    ck_assert(is_sent(out, sizeof out));
}
END_TEST

static int child_pose_smooth_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_pose *out = (rot_pose *)(void *)s.out;
    rot_status st = rot_pose_smooth(ROT_SMOOTH_QUAT, s.pose, n, NULL, 3, NULL, NULL, out, NULL);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_pose_smooth n = %zu: status %d\n", n, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

static int child_pose_smooth_width(size_t width)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    width = odd_huge(width);
    rot_pose *out = (rot_pose *)(void *)s.out;
    rot_status st = rot_pose_smooth(ROT_SMOOTH_QUAT, s.pose, 3, s.w, width, NULL, NULL, out, NULL);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_pose_smooth width = %zu: status %d\n", width, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_pose_smooth_huge)
{
    CHECK_HUGE(child_pose_smooth_n, sizeof(rot_pose));
    CHECK_HUGE(child_pose_smooth_n, sizeof(rot_quat));
    /* An odd width whose weights' byte count overflows: ROT_EINVAL before
     * the 3-element weights array is read past (through rot_smooth_ex). */
    CHECK_HUGE(child_pose_smooth_width, sizeof(double));
}
END_TEST

/* The header's error lists of rot_pose_smooth, rot_pose_smoother_create and
 * rot_pose_mean: options not initialised (a zeroed struct, version 0) are
 * ROT_ENOTINIT, with the outputs untouched and the inputs unchanged. */
START_TEST(test_pose_options_not_initialised)
{
    rot_pose in[NS], inc[NS], out[NS];
    for (int i = 0; i < NS; i++) {
        in[i].q = rz(0.1 * i);
        in[i].t = V(0.1 * i, 0.2, -0.3 * i);
    }
    memcpy(inc, in, sizeof in);
    double w3[3] = {1, 2, 1};
    rot_vec3 bp = V(0.1, 0.2, 0.3);
    rot_smooth_options zs;
    memset(&zs, 0, sizeof zs);
    rot_mean_options zm;
    memset(&zm, 0, sizeof zm);
    for (int m = 0; m < 3; m++) {
        rot_smooth_info info;
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_smooth(SMOOTHS[m], in, NS, w3, 3, &bp, &zs, out, &info),
                         ROT_ENOTINIT);
        ck_assert(is_sent(out, sizeof out));
        ck_assert(SENT_OK(info));
        rot_pose_smoother *const S0 = (rot_pose_smoother *)(uintptr_t)0x99;
        rot_pose_smoother *ps = S0;
        ck_assert_int_eq(rot_pose_smoother_create(SMOOTHS[m], w3, 3, &zs, &bp, &ps),
                         ROT_ENOTINIT);
        ck_assert_ptr_eq(ps, S0);
    }
    for (int m = 0; m < 4; m++) {
        rot_pose o1;
        rot_mean_info info;
        sent(&o1, sizeof o1);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_mean(MEANS[m], in, NULL, NM, &bp, &zm, &o1, &info),
                         ROT_ENOTINIT);
        ck_assert(SENT_OK(o1));
        ck_assert(SENT_OK(info));
    }
    ck_assert(memcmp(in, inc, sizeof in) == 0);
}
END_TEST

START_TEST(test_pose_mean)
{
    rot_pose p[NM], pcp[NM], out;
    for (int i = 0; i < NM; i++) {
        rot_quat a = rz(0.1 * i), b = rx(0.05 * i);
        rot_quat_mul(&a, &b, &p[i].q);
        p[i].t = V(i, -i, 0.5 * i);
    }
    memcpy(pcp, p, sizeof p);
    rot_vec3 bp = V(0.3, 0.0, -0.1);
    rot_mean_info info;
    for (int m = 0; m < 4; m++) {
        rot_mean_method me = MEANS[m];
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_mean(me, NULL, NULL, NM, &bp, NULL, &out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_mean(me, p, NULL, NM, &bp, NULL, NULL, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_mean(me, p, NULL, 0, &bp, NULL, &out, &info), ROT_EINVAL);
        rot_mean_options o;
        ck_assert_int_eq(rot_mean_options_init(&o, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
        o.max_iterations = 0;
        ck_assert_int_eq(rot_pose_mean(me, p, NULL, NM, &bp, &o, &out, &info), ROT_EINVAL);
        ck_assert(SENT_OK(info));
        for (int b = 0; b < 3; b++) {
            for (int i = 0; i < 3; i++) {
                rot_vec3 bb = bp;
                *vc(&bb, i) = BAD[b];
                ck_assert_int_eq(rot_pose_mean(me, p, NULL, NM, &bb, NULL, &out, &info),
                                 ROT_EDOM);
            }
            for (int k = 0; k < NM; k++) {
                double w[NM] = {1, 1, 1, 1};
                w[k] = BAD[b];
                ck_assert_int_eq(rot_pose_mean(me, p, w, NM, &bp, NULL, &out, &info), ROT_EDOM);
                for (int comp = 0; comp < 7; comp++) {
                    rot_pose x[NM];
                    memcpy(x, p, sizeof p);
                    *pc(&x[k], comp) = BAD[b];
                    ck_assert_msg(rot_pose_mean(me, x, NULL, NM, &bp, NULL, &out, &info) ==
                                      ROT_EDOM,
                                  "method %d pose %d comp %d bad %d", m, k, comp, b);
                }
            }
        }
        double wneg[NM] = {1, -1, 1, 1}, wz[NM] = {0, 0, 0, 0};
        ck_assert_int_eq(rot_pose_mean(me, p, wneg, NM, NULL, NULL, &out, NULL), ROT_EDOM);
        ck_assert_int_eq(rot_pose_mean(me, p, wz, NM, NULL, NULL, &out, NULL), ROT_EDOM);
        rot_pose x[NM];
        memcpy(x, p, sizeof p);
        x[2].q = Q(-0.0, 0, -0.0, 0);
        double w0[NM] = {1, 1, 0, 1};
        ck_assert_int_eq(rot_pose_mean(me, x, w0, NM, NULL, NULL, &out, NULL), ROT_EDOM);
        /* header: finite translations whose weighted sum overflows: ROT_EDOM */
        memcpy(x, p, sizeof p);
        x[0].t.x = DBL_MAX;
        x[1].t.x = DBL_MAX;
        ck_assert_int_eq(rot_pose_mean(me, x, NULL, NM, NULL, NULL, &out, NULL), ROT_EDOM);
        ck_assert(SENT_OK(out));
        ck_assert(memcmp(p, pcp, sizeof p) == 0);
        ck_assert_int_eq(rot_pose_mean(me, p, NULL, NM, &bp, NULL, &out, NULL), ROT_OK);
        ck_assert(memcmp(p, pcp, sizeof p) == 0);
    }
    sent(&out, sizeof out);
    ck_assert_int_eq(rot_pose_mean((rot_mean_method)4, p, NULL, NM, NULL, NULL, &out, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_mean((rot_mean_method)-1, p, NULL, NM, NULL, NULL, &out, NULL),
                     ROT_EINVAL);
    ck_assert(SENT_OK(out));
}
END_TEST

static int child_pose_mean(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_pose *out = (rot_pose *)(void *)s.out;
    rot_status st = rot_pose_mean(ROT_MEAN_QUAT, s.pose, NULL, n, NULL, NULL, out, NULL);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_pose_mean n = %zu: status %d\n", n, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_pose_mean_huge)
{
    /* Header: an n whose byte count overflows size_t is ROT_EINVAL, checked
     * before any array is read; both bounds (rot_pose and rot_quat) are
     * tried, since the rotations are copied into n quaternions. */
    CHECK_HUGE(child_pose_mean, sizeof(rot_pose));
    CHECK_HUGE(child_pose_mean, sizeof(rot_quat));
}
END_TEST

/* ======================================================================
 * Suite
 * ==================================================================== */

static Suite *contract_se3_suite(void)
{
    Suite *s = suite_create("contract_se3");
    ADD_CASE_T(s, test_se3_from_mat4, 120);
    ADD_CASE_T(s, test_se3_exp_log, 120);
    ADD_CASE_T(s, test_se3_screw, 120);
    ADD_CASE_T(s, test_pose_curve_create, 120);
    ADD_CASE_T(s, test_pose_curve_eval, 120);
    ADD_CASE_T(s, test_pose_curve_extend_far, 120);
    ADD_CASE_T(s, test_pose_curve_spacing, 120);
    ADD_CASE_T(s, test_pose_curve_huge_create, 120);
    ADD_CASE_T(s, test_pose_curve_huge_eval_n, 120);
    ADD_CASE_T(s, test_pose_smooth, 120);
    ADD_CASE_T(s, test_pose_smooth_huge, 120);
    ADD_CASE_T(s, test_pose_mean, 120);
    ADD_CASE_T(s, test_pose_options_not_initialised, 120);
    ADD_CASE_T(s, test_pose_mean_huge, 120);
    return s;
}

int main(void)
{
    return t_run_suite(contract_se3_suite());
}
