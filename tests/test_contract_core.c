/* test_contract_core.c -- the bad-input contract of the Core (status strings and version, quaternions, SO(3), SVD, Euler angles):
 * README.md, section "Bad input: the contract", table "Core", one test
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
 * Status strings and version
 * ==================================================================== */

START_TEST(test_strerror_version)
{
    const rot_status all[] = {ROT_OK,      ROT_EINVAL,      ROT_EDOM,  ROT_ENOMEM,
                              ROT_ENOCONV, ROT_EDEGENERATE, ROT_ERANGE};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
        const char *s = rot_strerror(all[i]);
        ck_assert_ptr_nonnull(s);
        ck_assert_str_ne(s, "unknown status");
        for (size_t j = 0; j < i; j++)
            ck_assert_str_ne(s, rot_strerror(all[j])); /* each its own text */
    }
    ck_assert_str_eq(rot_strerror((rot_status)7), "unknown status");
    ck_assert_str_eq(rot_strerror((rot_status)-1000), "unknown status");
    ck_assert_int_eq(rot_version(), ROT_VERSION_NUMBER);
    char buf[64];
    snprintf(buf, sizeof buf, "%d.%d.%d", ROT_VERSION_MAJOR, ROT_VERSION_MINOR,
             ROT_VERSION_PATCH);
    ck_assert_str_eq(rot_version_string(), buf);
}
END_TEST

/* ======================================================================
 * Core: functions that cannot fail (void / double)
 * ==================================================================== */

/* rot_quat_rotate, rot_quat_to_rotvec, rot_quat_distance, rot_quat_to_mat3,
 * rot_quat_norm with zero and non-finite quaternions. */
START_TEST(test_core_void_bad_quat)
{
    rot_vec3 v = V(1.0, 2.0, 3.0), o;
    rot_quat z = Q(0, 0, 0, 0), zn = Q(-0.0, -0.0, -0.0, -0.0), one = rz(0.3);
    rot_mat3 m;
    /* Zero q (both signs of zero). */
    rot_quat zeros[2] = {z, zn};
    for (int k = 0; k < 2; k++) {
        rot_quat_rotate(&zeros[k], &v, &o);
        ck_assert_msg(all_nan_v(o), "rotate by zero q must be all NaN");
        ck_assert(isnan(rot_quat_distance(&zeros[k], &one)));
        ck_assert(isnan(rot_quat_distance(&one, &zeros[k])));
        ck_assert(rot_quat_norm(&zeros[k]) == 0.0);
        /* header: a zero q gives phi = 0 */
        rot_quat_to_rotvec(&zeros[k], &o);
        ck_assert(o.x == 0.0 && o.y == 0.0 && o.z == 0.0);
        /* header: a zero q gives an all-NaN matrix */
        rot_quat_to_mat3(&zeros[k], &m);
        ck_assert(all_nan_m(&m));
    }
    /* NaN / Inf in each component. */
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 4; i++) {
            rot_quat q = one;
            *qc(&q, i) = BAD[b];
            rot_quat qcopy = q;
            rot_quat_rotate(&q, &v, &o);
            ck_assert_msg(all_nan_v(o), "rotate: comp %d bad %d", i, b);
            rot_quat_to_rotvec(&q, &o);
            ck_assert_msg(all_nan_v(o), "to_rotvec: comp %d bad %d", i, b);
            ck_assert(isnan(rot_quat_distance(&q, &one)));
            ck_assert(isnan(rot_quat_distance(&one, &q)));
            /* header: a NaN gives NaN, otherwise an Inf gives +Inf */
            double nn = rot_quat_norm(&q);
            ck_assert(b == 0 ? isnan(nn) : nn == D_INF);
            rot_quat_to_mat3(&q, &m);
            ck_assert_msg(all_nan_m(&m), "to_mat3: comp %d bad %d", i, b);
            ck_assert(memcmp(&q, &qcopy, sizeof q) == 0);
        }
    }
    /* A NaN together with an Inf: NaN. */
    rot_quat qni = Q(D_NAN, D_INF, 0.0, 1.0);
    ck_assert(isnan(rot_quat_norm(&qni)));
}
END_TEST

/* Non-unit, huge, tiny and subnormal quaternions are normalised first. */
START_TEST(test_core_void_nonunit)
{
    const double scales[] = {3.0, 1e-200, 1e200, 1e-310, 0x1p-1074 * 0x1p50};
    rot_quat u = Q(0.2, -0.4, 0.1, 0.8);
    rot_vec3 v = V(1.0, -2.0, 0.5), r0, r1, p0, p1;
    for (size_t s = 0; s < sizeof scales / sizeof scales[0]; s++) {
        rot_quat q = Q(u.x * scales[s], u.y * scales[s], u.z * scales[s], u.w * scales[s]);
        rot_quat n0, r = q_ref(q, u, scales[s]);
        ck_assert_int_eq(rot_quat_normalize(&r, &n0), ROT_OK);
        rot_quat_rotate(&n0, &v, &r0);
        rot_quat_to_rotvec(&n0, &p0);
        rot_mat3 m0 = rot_of(n0), m1;
        rot_quat_rotate(&q, &v, &r1);
        ck_assert_msg(t_vec_diff(&r0, &r1) < 1e-13, "rotate scale %g", scales[s]);
        rot_quat_to_rotvec(&q, &p1);
        ck_assert_msg(t_vec_diff(&p0, &p1) < 1e-13, "to_rotvec scale %g", scales[s]);
        rot_quat_to_mat3(&q, &m1);
        ck_assert_msg(t_mat_diff(&m0, &m1) < 1e-13, "to_mat3 scale %g", scales[s]);
        ck_assert_msg(rot_quat_distance(&q, &n0) < 1e-7, "distance scale %g", scales[s]);
    }
    /* A subnormal single component: the rotation by pi about that axis. */
    rot_quat sub = Q(D_SUB, 0.0, 0.0, 0.0);
    rot_quat_rotate(&sub, &v, &r1);
    rot_vec3 want = V(1.0, 2.0, -0.5);
    ck_assert(t_vec_diff(&r1, &want) < 1e-15);
}
END_TEST

/* rot_quat_from_rotvec, rot_so3_exp, the four Jacobians and the
 * coefficients with NaN/Inf: all-NaN outputs (header). */
START_TEST(test_core_void_bad_rotvec)
{
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 3; i++) {
            rot_vec3 p = V(0.1, 0.2, 0.3);
            *vc(&p, i) = BAD[b];
            rot_vec3 pcopy = p;
            rot_quat q;
            rot_mat3 m;
            rot_quat_from_rotvec(&p, &q);
            ck_assert_msg(all_nan_q(q), "from_rotvec comp %d bad %d", i, b);
            rot_so3_exp(&p, &m);
            ck_assert_msg(all_nan_m(&m), "so3_exp comp %d bad %d", i, b);
            void (*jac[4])(const rot_vec3 *, rot_mat3 *) = {
                rot_so3_jacobian_left, rot_so3_jacobian_right, rot_so3_jacobian_left_inverse,
                rot_so3_jacobian_right_inverse};
            for (int j = 0; j < 4; j++) {
                jac[j](&p, &m);
                ck_assert_msg(all_nan_m(&m), "jacobian %d comp %d bad %d", j, i, b);
            }
            ck_assert(memcmp(&p, &pcopy, sizeof p) == 0);
        }
        ck_assert(isnan(rot_so3_coef_a(BAD[b])));
        ck_assert(isnan(rot_so3_coef_b(BAD[b])));
        ck_assert(isnan(rot_so3_coef_c(BAD[b])));
        ck_assert(isnan(rot_so3_coef_d(BAD[b])));
    }
    /* -0.0 and subnormal arguments: the values at 0. */
    const double zs[] = {-0.0, D_SUB, -D_SUB};
    for (int k = 0; k < 3; k++) {
        ck_assert(rot_so3_coef_a(zs[k]) == 1.0);
        ck_assert(rot_so3_coef_b(zs[k]) == 0.5);
        ck_assert(fabs(rot_so3_coef_c(zs[k]) - 1.0 / 6.0) <= DBL_EPSILON / 6.0);
        ck_assert(fabs(rot_so3_coef_d(zs[k]) - 1.0 / 12.0) <= DBL_EPSILON / 12.0);
        rot_vec3 p = V(zs[k], -0.0, zs[k]);
        rot_quat q;
        rot_quat_from_rotvec(&p, &q);
        ck_assert(finite_q(q) && q.w == 1.0);
        rot_mat3 m;
        rot_so3_exp(&p, &m);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                ck_assert(r == c ? m.m[r][c] == 1.0 : fabs(m.m[r][c]) <= 2.0 * D_SUB);
    }
}
END_TEST

/* The remaining void functions: no status, IEEE propagation (a NaN/Inf
 * input component gives a non-finite output somewhere); inputs unchanged. */
START_TEST(test_core_void_propagation)
{
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 4; i++) {
            rot_quat a = rz(0.3), c = rx(0.2), o;
            *qc(&a, i) = BAD[b];
            rot_quat ac = a;
            rot_quat_mul(&a, &c, &o);
            ck_assert(any_nonfinite_q(o));
            rot_quat_mul(&c, &a, &o);
            ck_assert(any_nonfinite_q(o));
            rot_quat_conj(&a, &o);
            ck_assert(!isfinite(*qc(&o, i)));
            ck_assert(!isfinite(rot_quat_dot(&a, &c)));
            ck_assert(memcmp(&a, &ac, sizeof a) == 0);
        }
        for (int k = 0; k < 9; k++) {
            rot_mat3 m = rot_of(rz(0.4)), r = rot_of(rx(0.1)), o;
            m.m[k / 3][k % 3] = BAD[b];
            rot_mat3 mc = m;
            rot_mat3_mul(&m, &r, &o);
            ck_assert(!isfinite(o.m[k / 3][0]) || !isfinite(o.m[k / 3][1]) ||
                      !isfinite(o.m[k / 3][2]));
            rot_mat3_transpose(&m, &o);
            ck_assert(!isfinite(o.m[k % 3][k / 3]));
            ck_assert(!isfinite(rot_mat3_det(&m)));
            rot_vec3 v = V(1, 1, 1), ov;
            rot_mat3_apply(&m, &v, &ov);
            ck_assert(!isfinite(*vc(&ov, k / 3)));
            ck_assert(memcmp(&m, &mc, sizeof m) == 0);
        }
        for (int i = 0; i < 3; i++) {
            rot_vec3 p = V(0.1, 0.2, 0.3);
            *vc(&p, i) = BAD[b];
            rot_mat3 o;
            rot_so3_hat(&p, &o);
            rot_vec3 back;
            rot_so3_vee(&o, &back);
            ck_assert(!isfinite(*vc(&back, i)));
        }
    }
}
END_TEST


/* NULL pointers never crash (header, top): every void function returns
 * without writing anything when any of its pointers is NULL, every double
 * one returns NaN; the getters return 0 (DECOUPLED) and write nothing. Each
 * pointer is made NULL in turn, the others valid, the output pre-filled. */
#define NULL_OUT(call, out)                                                            \
    do {                                                                              \
        sent(&(out), sizeof(out));                                                    \
        call;                                                                         \
        ck_assert_msg(SENT_OK(out), "%s wrote its output", #call);                    \
    } while (0)

START_TEST(test_null_void_double)
{
    rot_quat q = rz(0.3), q2 = rx(0.2), oq;
    rot_vec3 v = V(0.1, 0.2, 0.3), ov;
    rot_mat3 m = rot_of(q), om;
    rot_pose p = {q, V(1, 2, 3)}, p2 = {q2, V(0, 1, 0)}, op;
    rot_mat4 om4;
    double t0, t1;
    const rot_quat q0 = q;
    const rot_vec3 v0 = v;
    const rot_mat3 m0 = m;
    const rot_pose p0 = p;
    /* quaternions */
    rot_quat_identity(NULL);
    NULL_OUT(rot_quat_mul(NULL, &q2, &oq), oq);
    NULL_OUT(rot_quat_mul(&q, NULL, &oq), oq);
    rot_quat_mul(&q, &q2, NULL);
    NULL_OUT(rot_quat_conj(NULL, &oq), oq);
    rot_quat_conj(&q, NULL);
    NULL_OUT(rot_quat_rotate(NULL, &v, &ov), ov);
    NULL_OUT(rot_quat_rotate(&q, NULL, &ov), ov);
    rot_quat_rotate(&q, &v, NULL);
    NULL_OUT(rot_quat_from_rotvec(NULL, &oq), oq);
    rot_quat_from_rotvec(&v, NULL);
    NULL_OUT(rot_quat_to_rotvec(NULL, &ov), ov);
    rot_quat_to_rotvec(&q, NULL);
    NULL_OUT(rot_quat_to_mat3(NULL, &om), om);
    rot_quat_to_mat3(&q, NULL);
    ck_assert(isnan(rot_quat_dot(NULL, &q2)) && isnan(rot_quat_dot(&q, NULL)));
    ck_assert(isnan(rot_quat_norm(NULL)));
    ck_assert(isnan(rot_quat_distance(NULL, &q2)) && isnan(rot_quat_distance(&q, NULL)));
    /* matrices, SO(3) */
    rot_mat3_identity(NULL);
    NULL_OUT(rot_mat3_mul(NULL, &m, &om), om);
    NULL_OUT(rot_mat3_mul(&m, NULL, &om), om);
    rot_mat3_mul(&m, &m, NULL);
    NULL_OUT(rot_mat3_transpose(NULL, &om), om);
    rot_mat3_transpose(&m, NULL);
    NULL_OUT(rot_mat3_apply(NULL, &v, &ov), ov);
    NULL_OUT(rot_mat3_apply(&m, NULL, &ov), ov);
    rot_mat3_apply(&m, &v, NULL);
    ck_assert(isnan(rot_mat3_det(NULL)));
    NULL_OUT(rot_so3_hat(NULL, &om), om);
    rot_so3_hat(&v, NULL);
    NULL_OUT(rot_so3_vee(NULL, &ov), ov);
    rot_so3_vee(&m, NULL);
    NULL_OUT(rot_so3_exp(NULL, &om), om);
    rot_so3_exp(&v, NULL);
    void (*jac[4])(const rot_vec3 *, rot_mat3 *) = {rot_so3_jacobian_left,
                                                    rot_so3_jacobian_right,
                                                    rot_so3_jacobian_left_inverse,
                                                    rot_so3_jacobian_right_inverse};
    for (int j = 0; j < 4; j++) {
        NULL_OUT(jac[j](NULL, &om), om);
        jac[j](&v, NULL);
    }
    /* rot_slerp, rot_slerp_no_flip: test_slerp_null (in a child process) */
    /* curves, means, smoothing: init / free / reset / getters */
    ck_assert_int_eq(rot_curve_options_init(NULL, ROT_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    rot_curve_free(NULL);
    ck_assert_int_eq(rot_curve_get_kind(NULL), 0);
    ck_assert_uint_eq(rot_curve_key_count(NULL), 0);
    ck_assert_uint_eq(rot_curve_memory(NULL), 0);
    sent(&t0, sizeof t0);
    sent(&t1, sizeof t1);
    rot_curve_domain(NULL, &t0, &t1);
    rot_curve_domain(NULL, NULL, NULL);
    ck_assert(SENT_OK(t0) && SENT_OK(t1));
    ck_assert_int_eq(rot_mean_options_init(NULL, ROT_MEAN_OPTIONS_VERSION), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_options_init(NULL, ROT_SMOOTH_OPTIONS_VERSION), ROT_EINVAL);
    rot_smoother_free(NULL);
    rot_smoother_reset(NULL);
    /* SE(3) */
    rot_pose_identity(NULL);
    NULL_OUT(rot_pose_compose(NULL, &p2, &op), op);
    NULL_OUT(rot_pose_compose(&p, NULL, &op), op);
    rot_pose_compose(&p, &p2, NULL);
    NULL_OUT(rot_pose_inverse(NULL, &op), op);
    rot_pose_inverse(&p, NULL);
    NULL_OUT(rot_pose_apply(NULL, &v, &ov), ov);
    NULL_OUT(rot_pose_apply(&p, NULL, &ov), ov);
    rot_pose_apply(&p, &v, NULL);
    NULL_OUT(rot_pose_to_mat4(NULL, &om4), om4);
    rot_pose_to_mat4(&p, NULL);
    ck_assert_int_eq(rot_pose_curve_options_init(NULL, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    rot_pose_curve_free(NULL);
    ck_assert_int_eq(rot_pose_curve_get_mode(NULL), ROT_POSE_DECOUPLED);
    ck_assert_uint_eq(rot_pose_curve_key_count(NULL), 0);
    sent(&t0, sizeof t0);
    sent(&t1, sizeof t1);
    rot_pose_curve_domain(NULL, &t0, &t1);
    rot_pose_curve_domain(NULL, NULL, NULL);
    ck_assert(SENT_OK(t0) && SENT_OK(t1));
    /* inputs unchanged */
    ck_assert(memcmp(&q, &q0, sizeof q) == 0 && memcmp(&v, &v0, sizeof v) == 0);
    ck_assert(memcmp(&m, &m0, sizeof m) == 0 && memcmp(&p, &p0, sizeof p) == 0);
}
END_TEST

/* The identities, and the void functions of SE(3): a NaN/Inf component of
 * the input gives a non-finite result (the general rule); a zero or
 * non-finite q in rot_pose_apply gives an all-NaN point (it rotates as
 * rot_quat_rotate). */
START_TEST(test_void_identities_and_poses)
{
    rot_quat oq;
    rot_mat3 om;
    rot_pose op;
    sent(&oq, sizeof oq);
    rot_quat_identity(&oq);
    ck_assert(oq.x == 0.0 && oq.y == 0.0 && oq.z == 0.0 && oq.w == 1.0);
    sent(&om, sizeof om);
    rot_mat3_identity(&om);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            ck_assert(om.m[r][c] == (r == c ? 1.0 : 0.0));
    sent(&op, sizeof op);
    rot_pose_identity(&op);
    ck_assert(op.q.x == 0.0 && op.q.y == 0.0 && op.q.z == 0.0 && op.q.w == 1.0);
    ck_assert(op.t.x == 0.0 && op.t.y == 0.0 && op.t.z == 0.0);
    rot_pose a = {rz(0.3), V(1, 2, 3)}, b = {rx(0.2), V(0, 1, 0)};
    rot_vec3 x = V(0.5, -1.0, 2.0), ox;
    rot_mat4 m4;
    for (int bb = 0; bb < 3; bb++) {
        for (int i = 0; i < 7; i++) {
            rot_pose pa = a, pcopy;
            *(i < 4 ? qc(&pa.q, i) : vc(&pa.t, i - 4)) = BAD[bb];
            pcopy = pa;
            rot_pose_compose(&pa, &b, &op);
            ck_assert(any_nonfinite_q(op.q) || any_nonfinite_v(op.t));
            rot_pose_compose(&b, &pa, &op);
            ck_assert(any_nonfinite_q(op.q) || any_nonfinite_v(op.t));
            rot_pose_inverse(&pa, &op);
            ck_assert(any_nonfinite_q(op.q) || any_nonfinite_v(op.t));
            rot_pose_apply(&pa, &x, &ox);
            if (i < 4)
                ck_assert_msg(all_nan_v(ox), "pose_apply comp %d bad %d", i, bb);
            else
                ck_assert(any_nonfinite_v(ox));
            rot_pose_to_mat4(&pa, &m4);
            int bad = 0;
            for (int k = 0; k < 16; k++)
                bad |= !isfinite(m4.m[k / 4][k % 4]);
            ck_assert(bad);
            ck_assert(memcmp(&pa, &pcopy, sizeof pa) == 0);
        }
    }
    rot_pose z = {Q(0, 0, 0, 0), V(1, 2, 3)};
    rot_pose_apply(&z, &x, &ox);
    ck_assert(all_nan_v(ox));
}
END_TEST

/* ======================================================================
 * Core: functions that return a status
 * ==================================================================== */

START_TEST(test_core_null)
{
    rot_quat q = rz(0.4), oq;
    rot_vec3 ax = V(0, 0, 1), ov;
    rot_mat3 m = rot_of(q), om, om2;
    double ang, angles[3] = {0.1, 0.2, 0.3};
    int lock;
    sent(&oq, sizeof oq);
    ck_assert_int_eq(rot_quat_inverse(NULL, &oq), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_inverse(&q, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_normalize(NULL, &oq), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_normalize(&q, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_axis_angle(NULL, 1.0, &oq), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_axis_angle(&ax, 1.0, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_mat3(NULL, &oq), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_mat3(&m, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_euler(NULL, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, &oq),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_euler(angles, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, NULL),
                     ROT_EINVAL);
    ck_assert(SENT_OK(oq));

    sent(&ov, sizeof ov);
    sent(&ang, sizeof ang);
    ck_assert_int_eq(rot_quat_to_axis_angle(NULL, &ov, &ang), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_axis_angle(&q, NULL, &ang), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_axis_angle(&q, &ov, NULL), ROT_EINVAL);
    ck_assert(SENT_OK(ov) && SENT_OK(ang));
    ck_assert_int_eq(rot_so3_log(NULL, &ov), ROT_EINVAL);
    ck_assert_int_eq(rot_so3_log(&m, NULL), ROT_EINVAL);
    ck_assert(SENT_OK(ov));

    sent(angles, sizeof angles);
    sent(&lock, sizeof lock);
    ck_assert_int_eq(rot_quat_to_euler(NULL, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, angles, &lock),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, NULL, &lock),
                     ROT_EINVAL);
    ck_assert(is_sent(angles, sizeof angles) && SENT_OK(lock));
    /* gimbal_lock may be NULL */
    ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, angles, NULL),
                     ROT_OK);

    sent(&om, sizeof om);
    sent(&om2, sizeof om2);
    sent(&ov, sizeof ov);
    ck_assert_int_eq(rot_mat3_svd(NULL, &om, &ov, &om2), ROT_EINVAL);
    ck_assert(SENT_OK(om) && SENT_OK(ov) && SENT_OK(om2));
    ck_assert_int_eq(rot_mat3_nearest_rotation(NULL, &om), ROT_EINVAL);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&m, NULL), ROT_EINVAL);
    ck_assert(SENT_OK(om));
    /* Any of u, s, v may be NULL. */
    ck_assert_int_eq(rot_mat3_svd(&m, NULL, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_mat3_svd(&m, NULL, &ov, NULL), ROT_OK);
    ck_assert(fabs(ov.x - 1.0) < 1e-15 && fabs(ov.z - 1.0) < 1e-15);
}
END_TEST

/* NaN, +Inf, -Inf in each component of each input. */
START_TEST(test_core_nonfinite)
{
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 4; i++) {
            rot_quat q = Q(0.1, 0.2, 0.3, 0.9), qcopy, oq;
            *qc(&q, i) = BAD[b];
            qcopy = q;
            rot_vec3 ov;
            double ang, angles[3];
            int lock;
            sent(&oq, sizeof oq);
            sent(&ov, sizeof ov);
            sent(&ang, sizeof ang);
            sent(angles, sizeof angles);
            sent(&lock, sizeof lock);
            ck_assert_int_eq(rot_quat_inverse(&q, &oq), ROT_EDOM);
            ck_assert_int_eq(rot_quat_normalize(&q, &oq), ROT_EDOM);
            ck_assert_int_eq(rot_quat_to_axis_angle(&q, &ov, &ang), ROT_EDOM);
            ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_XYZ, ROT_EULER_EXTRINSIC, angles,
                                               &lock),
                             ROT_EDOM);
            ck_assert(SENT_OK(oq) && SENT_OK(ov) && SENT_OK(ang) && SENT_OK(lock));
            ck_assert(is_sent(angles, sizeof angles));
            ck_assert(memcmp(&q, &qcopy, sizeof q) == 0);
        }
        for (int i = 0; i < 3; i++) {
            rot_vec3 ax = V(0.0, 0.6, 0.8);
            *vc(&ax, i) = BAD[b];
            rot_quat oq;
            sent(&oq, sizeof oq);
            ck_assert_int_eq(rot_quat_from_axis_angle(&ax, 0.5, &oq), ROT_EDOM);
            rot_vec3 ax2 = V(0.0, 0.6, 0.8);
            ck_assert_int_eq(rot_quat_from_axis_angle(&ax2, BAD[b], &oq), ROT_EDOM);
            double angles[3] = {0.1, 0.2, 0.3};
            angles[i] = BAD[b];
            ck_assert_int_eq(rot_quat_from_euler(angles, ROT_EULER_ZXZ, ROT_EULER_INTRINSIC, &oq),
                             ROT_EDOM);
            ck_assert(SENT_OK(oq));
        }
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++) {
                rot_mat3 m = rot_of(rz(0.7)), mcopy, om, om2;
                m.m[r][c] = BAD[b];
                mcopy = m;
                rot_quat oq;
                rot_vec3 ov;
                sent(&oq, sizeof oq);
                sent(&ov, sizeof ov);
                sent(&om, sizeof om);
                sent(&om2, sizeof om2);
                ck_assert_int_eq(rot_quat_from_mat3(&m, &oq), ROT_EDOM);
                ck_assert_int_eq(rot_so3_log(&m, &ov), ROT_EDOM);
                ck_assert_int_eq(rot_mat3_nearest_rotation(&m, &om), ROT_EDOM);
                ck_assert(SENT_OK(oq) && SENT_OK(ov) && SENT_OK(om));
                sent(&ov, sizeof ov);
                ck_assert_int_eq(rot_mat3_svd(&m, &om, &ov, &om2), ROT_EDOM);
                ck_assert(SENT_OK(om) && SENT_OK(ov) && SENT_OK(om2));
                ck_assert(memcmp(&m, &mcopy, sizeof m) == 0);
            }
        }
    }
}
END_TEST

/* Zero quaternions / axes (both signs of zero). */
START_TEST(test_core_zero)
{
    rot_quat zs[2] = {Q(0, 0, 0, 0), Q(-0.0, -0.0, -0.0, -0.0)};
    for (int k = 0; k < 2; k++) {
        rot_quat oq;
        rot_vec3 ov;
        double ang, angles[3];
        sent(&oq, sizeof oq);
        sent(&ov, sizeof ov);
        sent(&ang, sizeof ang);
        sent(angles, sizeof angles);
        ck_assert_int_eq(rot_quat_inverse(&zs[k], &oq), ROT_EDOM);
        ck_assert_int_eq(rot_quat_normalize(&zs[k], &oq), ROT_EDOM);
        ck_assert_int_eq(rot_quat_to_axis_angle(&zs[k], &ov, &ang), ROT_EDOM);
        ck_assert_int_eq(rot_quat_to_euler(&zs[k], ROT_EULER_ZYX, ROT_EULER_INTRINSIC, angles,
                                           NULL),
                         ROT_EDOM);
        rot_vec3 ax = V(zs[k].x, zs[k].y, zs[k].z);
        ck_assert_int_eq(rot_quat_from_axis_angle(&ax, 1.0, &oq), ROT_EDOM);
        ck_assert(SENT_OK(oq) && SENT_OK(ov) && SENT_OK(ang) && is_sent(angles, sizeof angles));
    }
    /* rot_quat_inverse: |q| < 1/DBL_MAX overflows: ROT_ERANGE, out untouched. */
    rot_quat sub = Q(0.0, 0.0, 0.0, D_SUB), oq;
    sent(&oq, sizeof oq);
    ck_assert_int_eq(rot_quat_inverse(&sub, &oq), ROT_ERANGE);
    ck_assert(SENT_OK(oq));
}
END_TEST

/* Non-unit (any scale, subnormal, -0.0 components) is fine where the header
 * says so; results equal those of the normalised input. */
START_TEST(test_core_nonunit)
{
    const double scales[] = {2.0, 1e-150, 1e150, 1e-300, 1e300, 1e-310};
    rot_quat u0 = Q(-0.0, 0.6, 0.0, 0.8); /* unit, with a -0.0 */
    rot_vec3 ax0, ax1;
    double a0, a1, e0[3], e1[3];
    for (size_t s = 0; s < sizeof scales / sizeof scales[0]; s++) {
        double k = scales[s];
        rot_quat q = Q(u0.x * k, u0.y * k, u0.z * k, u0.w * k), qcopy = q, n, inv, prod, u;
        rot_quat r = q_ref(q, u0, k);
        ck_assert_int_eq(rot_quat_normalize(&r, &u), ROT_OK);
        ck_assert_int_eq(rot_quat_to_axis_angle(&u, &ax0, &a0), ROT_OK);
        ck_assert_int_eq(rot_quat_to_euler(&u, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, e0, NULL),
                         ROT_OK);
        ck_assert_int_eq(rot_quat_normalize(&q, &n), ROT_OK);
        ck_assert_msg(t_quat_diff(&n, &u) <= 4 * DBL_EPSILON, "normalize scale %g", k);
        ck_assert_int_eq(rot_quat_to_axis_angle(&q, &ax1, &a1), ROT_OK);
        ck_assert(t_vec_diff(&ax0, &ax1) < 1e-15 && fabs(a0 - a1) < 1e-15);
        ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, e1, NULL),
                         ROT_OK);
        for (int i = 0; i < 3; i++)
            ck_assert(fabs(e0[i] - e1[i]) < 1e-15);
        if (k < 1.0 / DBL_MAX) {
            /* |q| < 1/DBL_MAX: q^-1 overflows, ROT_ERANGE, out untouched */
            sent(&inv, sizeof inv);
            ck_assert_int_eq(rot_quat_inverse(&q, &inv), ROT_ERANGE);
            ck_assert(SENT_OK(inv));
        } else {
            ck_assert_int_eq(rot_quat_inverse(&q, &inv), ROT_OK);
            /* q^-1 q = 1 up to rounding, without overflow at these scales */
            rot_quat_mul(&inv, &q, &prod);
            ck_assert_msg(fabs(prod.w - 1.0) < 1e-14 && fabs(prod.x) < 1e-14,
                          "inverse scale %g", k);
        }
        ck_assert(memcmp(&q, &qcopy, sizeof q) == 0);
    }
    /* Subnormal quaternions normalise to the unit one of the same direction. */
    rot_quat sq = Q(-D_SUB, 0.0, 0.0, 0.0), n;
    ck_assert_int_eq(rot_quat_normalize(&sq, &n), ROT_OK);
    ck_assert(n.x == -1.0 && n.y == 0.0 && n.z == 0.0 && n.w == 0.0);
    /* Huge axis and subnormal axis for from_axis_angle. */
    rot_vec3 big = V(0.0, 0.0, 1e308), tiny = V(0.0, 0.0, D_SUB);
    rot_quat o1, o2;
    ck_assert_int_eq(rot_quat_from_axis_angle(&big, 1.0, &o1), ROT_OK);
    ck_assert_int_eq(rot_quat_from_axis_angle(&tiny, 1.0, &o2), ROT_OK);
    rot_quat want = rz(1.0);
    ck_assert(t_quat_diff(&o1, &want) < 1e-15 && t_quat_diff(&o2, &want) < 1e-15);
}
END_TEST

/* Matrices that are not rotations. */
START_TEST(test_core_nonrotation)
{
    rot_mat3 good = rot_of(Q(0.1, -0.3, 0.5, 0.8));
    rot_mat3 bad[6];
    for (int k = 0; k < 6; k++)
        bad[k] = good;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            bad[0].m[i][j] *= 2.0; /* scale */
    for (int j = 0; j < 3; j++)
        bad[1].m[0][j] = -bad[1].m[0][j]; /* reflection, orthogonal, det -1 */
    bad[2].m[0][1] += 1e-5;               /* drift past ROT_MAT3_TOLERANCE */
    memset(&bad[3], 0, sizeof bad[3]);    /* zero */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            bad[4].m[i][j] = -0.0;         /* -0 */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            bad[5].m[i][j] = D_SUB;        /* subnormal rank 1 */
    for (int k = 0; k < 6; k++) {
        rot_mat3 copy = bad[k];
        rot_quat oq;
        rot_vec3 ov;
        rot_mat3 om;
        sent(&oq, sizeof oq);
        sent(&ov, sizeof ov);
        ck_assert_msg(rot_quat_from_mat3(&bad[k], &oq) == ROT_EDOM, "from_mat3 case %d", k);
        ck_assert_msg(rot_so3_log(&bad[k], &ov) == ROT_EDOM, "so3_log case %d", k);
        rot_mat3 r2 = rot_of(rz(0.1));
        sent(&om, sizeof om);
        ck_assert_int_eq(rot_slerp_mat3(&bad[k], &r2, 0.5, &om), ROT_EDOM);
        ck_assert_int_eq(rot_slerp_mat3(&r2, &bad[k], 0.5, &om), ROT_EDOM);
        ck_assert(SENT_OK(oq) && SENT_OK(ov) && SENT_OK(om));
        ck_assert(memcmp(&bad[k], &copy, sizeof copy) == 0);
    }
    /* Within the tolerance: accepted. */
    rot_mat3 near = good;
    near.m[0][1] += 1e-8;
    rot_quat oq;
    ck_assert_int_eq(rot_quat_from_mat3(&near, &oq), ROT_OK);
    ck_assert(unit_q(oq) && oq.w >= 0.0);
    /* nearest_rotation: zero -> EDOM; rank 1 -> EDEGENERATE; scaled and
     * reflected -> OK; out untouched on error. */
    rot_mat3 om;
    sent(&om, sizeof om);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&bad[3], &om), ROT_EDOM);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&bad[4], &om), ROT_EDOM);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&bad[5], &om), ROT_EDEGENERATE);
    ck_assert(SENT_OK(om));
    ck_assert_int_eq(rot_mat3_nearest_rotation(&bad[0], &om), ROT_OK);
    ck_assert(t_mat_diff(&om, &good) < 1e-15);
    /* svd of zero: s = 0, U, V orthogonal */
    rot_vec3 s;
    ck_assert_int_eq(rot_mat3_svd(&bad[3], NULL, &s, NULL), ROT_OK);
    ck_assert(s.x == 0.0 && s.y == 0.0 && s.z == 0.0);
}
END_TEST

START_TEST(test_core_euler_enums)
{
    double angles[3] = {0.1, 0.2, 0.3};
    rot_quat q = rz(0.2), oq;
    const int seqs[2] = {-1, 12};
    for (int k = 0; k < 2; k++) {
        sent(&oq, sizeof oq);
        ck_assert_int_eq(rot_quat_from_euler(angles, (rot_euler_seq)seqs[k], ROT_EULER_INTRINSIC,
                                             &oq),
                         ROT_EINVAL);
        ck_assert(SENT_OK(oq));
        double a[3];
        sent(a, sizeof a);
        ck_assert_int_eq(rot_quat_to_euler(&q, (rot_euler_seq)seqs[k], ROT_EULER_INTRINSIC, a,
                                           NULL),
                         ROT_EINVAL);
        ck_assert(is_sent(a, sizeof a));
    }
    sent(&oq, sizeof oq);
    ck_assert_int_eq(rot_quat_from_euler(angles, ROT_EULER_XYZ, (rot_euler_frame)2, &oq),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_euler(angles, ROT_EULER_XYZ, (rot_euler_frame)-1, &oq),
                     ROT_EINVAL);
    ck_assert(SENT_OK(oq));
    double a[3];
    sent(a, sizeof a);
    ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_XYZ, (rot_euler_frame)2, a, NULL),
                     ROT_EINVAL);
    ck_assert(is_sent(a, sizeof a));
    /* -0.0 and subnormal angles: the identity. */
    double za[3] = {-0.0, D_SUB, -D_SUB};
    ck_assert_int_eq(rot_quat_from_euler(za, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, &oq), ROT_OK);
    ck_assert(oq.w == 1.0 && fabs(oq.x) <= D_SUB && fabs(oq.y) <= D_SUB);
}
END_TEST

/* ======================================================================
 * Suite
 * ==================================================================== */

static Suite *contract_core_suite(void)
{
    Suite *s = suite_create("contract_core");
    ADD_CASE(s, test_strerror_version);
    ADD_CASE(s, test_core_void_bad_quat);
    ADD_CASE(s, test_core_void_nonunit);
    ADD_CASE(s, test_core_void_bad_rotvec);
    ADD_CASE(s, test_core_void_propagation);
    ADD_CASE(s, test_null_void_double);
    ADD_CASE(s, test_void_identities_and_poses);
    ADD_CASE(s, test_core_null);
    ADD_CASE(s, test_core_nonfinite);
    ADD_CASE(s, test_core_zero);
    ADD_CASE(s, test_core_nonunit);
    ADD_CASE(s, test_core_nonrotation);
    ADD_CASE(s, test_core_euler_enums);
    return s;
}

int main(void)
{
    return t_run_suite(contract_core_suite());
}
