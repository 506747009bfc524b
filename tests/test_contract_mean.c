/* test_contract_mean.c -- the bad-input contract of the Averaging (rot_mean, rot_mean_ex, all four methods):
 * README.md, section "Bad input: the contract", table "Averaging", one test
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
 * Averaging
 * ==================================================================== */

static void mean_data(rot_quat *q)
{
    q[0] = rz(0.1);
    q[1] = rx(0.2);
    q[2] = Q(0.05, 0.1, -0.02, 0.99);
    q[3] = rz(-0.15);
}

START_TEST(test_mean_args)
{
    rot_quat q[NM], qcp[NM], out;
    mean_data(q);
    memcpy(qcp, q, sizeof q);
    rot_mean_info info;
    for (int m = 0; m < 4; m++) {
        rot_mean_method me = MEANS[m];
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_mean(me, NULL, NULL, NM, &out), ROT_EINVAL);
        ck_assert_int_eq(rot_mean(me, q, NULL, NM, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_mean(me, q, NULL, 0, &out), ROT_EINVAL);
        ck_assert_int_eq(rot_mean_ex(me, q, NULL, 0, NULL, &out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_mean_ex(me, NULL, NULL, NM, NULL, &out, &info), ROT_EINVAL);
        rot_mean_options o;
        ck_assert_int_eq(rot_mean_options_init(&o, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
        o.version = 0;
        ck_assert_int_eq(rot_mean_ex(me, q, NULL, NM, &o, &out, &info), ROT_ENOTINIT);
        const double bad_tol[5] = {0.0, -0.0, -1.0, D_NAN, D_INF};
        for (int j = 0; j < 5; j++) {
            ck_assert_int_eq(rot_mean_options_init(&o, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
            o.tolerance = bad_tol[j];
            ck_assert_msg(rot_mean_ex(me, q, NULL, NM, &o, &out, &info) == ROT_EINVAL,
                          "method %d tolerance %g", m, bad_tol[j]);
        }
        const int bad_it[2] = {0, -1};
        for (int j = 0; j < 2; j++) {
            ck_assert_int_eq(rot_mean_options_init(&o, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
            o.max_iterations = bad_it[j];
            ck_assert_int_eq(rot_mean_ex(me, q, NULL, NM, &o, &out, &info), ROT_EINVAL);
        }
        ck_assert(SENT_OK(out) && SENT_OK(info));
        ck_assert(memcmp(q, qcp, sizeof q) == 0);
        /* a subnormal tolerance is > 0 and finite: accepted */
        ck_assert_int_eq(rot_mean_options_init(&o, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
        o.tolerance = D_SUB;
        o.max_iterations = 50;
        rot_status st = rot_mean_ex(me, q, NULL, NM, &o, &out, &info);
        ck_assert(st == ROT_OK || st == ROT_ENOCONV);
        ck_assert(unit_q(out));
    }
    const int bad_m[2] = {-1, 4};
    for (int j = 0; j < 2; j++) {
        sent(&out, sizeof out);
        ck_assert_int_eq(rot_mean((rot_mean_method)bad_m[j], q, NULL, NM, &out), ROT_EINVAL);
        ck_assert(SENT_OK(out));
    }
    ck_assert_int_eq(rot_mean_options_init(NULL, ROT_MEAN_OPTIONS_VERSION), ROT_EINVAL);
}
END_TEST

START_TEST(test_mean_weights)
{
    rot_quat q[NM], out, ref;
    mean_data(q);
    rot_mean_info info;
    for (int m = 0; m < 4; m++) {
        rot_mean_method me = MEANS[m];
        for (int i = 0; i < NM; i++) {
            const double bad[4] = {-1.0, D_NAN, D_INF, -D_INF};
            for (int b = 0; b < 4; b++) {
                double w[NM] = {1, 2, 3, 4}, wc[NM];
                w[i] = bad[b];
                memcpy(wc, w, sizeof w);
                sent(&out, sizeof out);
                sent(&info, sizeof info);
                ck_assert_msg(rot_mean_ex(me, q, w, NM, NULL, &out, &info) == ROT_EDOM,
                              "method %d weight %d bad %d", m, i, b);
                ck_assert(SENT_OK(out) && SENT_OK(info));
                ck_assert(memcmp(w, wc, sizeof w) == 0);
            }
        }
        double wz[NM] = {0, 0, 0, 0}, wnz[NM] = {-0.0, -0.0, -0.0, -0.0};
        sent(&out, sizeof out);
        ck_assert_int_eq(rot_mean(me, q, wz, NM, &out), ROT_EDOM);
        ck_assert_int_eq(rot_mean(me, q, wnz, NM, &out), ROT_EDOM);
        ck_assert(SENT_OK(out));
        /* -0.0 is a zero weight: only sample 2 counts */
        double w1[NM] = {-0.0, 0.0, 5.0, -0.0};
        ck_assert_int_eq(rot_mean(me, q, w1, NM, &out), ROT_OK);
        rot_quat u2;
        rot_quat_normalize(&q[2], &u2);
        ck_assert(t_quat_diff(&out, &u2) < 1e-15 && out.w >= 0.0);
        /* tiny and huge equal weights that are still safe: = equal weights */
        ck_assert_int_eq(rot_mean(me, q, NULL, NM, &ref), ROT_OK);
        const double safe[2] = {1e-200, 1e200};
        for (int j = 0; j < 2; j++) {
            double ws[NM] = {safe[j], safe[j], safe[j], safe[j]};
            ck_assert_int_eq(rot_mean(me, q, ws, NM, &out), ROT_OK);
            ck_assert_msg(t_quat_diff(&out, &ref) < 1e-12, "method %d weights %g", m, safe[j]);
        }
    }
}
END_TEST

START_TEST(test_mean_weight_scale)
{
    /* Header: only the ratios matter; weights whose largest is outside
     * [2^-500, 2^500] are rescaled by a power of two, so subnormal weights
     * and weights whose sum overflows give the equal-weight mean. */
    rot_quat q[NM], out, ref;
    mean_data(q);
    const double scale[5] = {D_SUB, 1e-310, 0.25 * DBL_MAX, 0.5 * DBL_MAX, DBL_MAX};
    for (int m = 0; m < 4; m++) {
        ck_assert_int_eq(rot_mean(MEANS[m], q, NULL, NM, &ref), ROT_OK);
        for (int j = 0; j < 5; j++) {
            double w[NM] = {scale[j], scale[j], scale[j], scale[j]};
            sent(&out, sizeof out);
            rot_status st = rot_mean(MEANS[m], q, w, NM, &out);
            ck_assert_msg(st == ROT_OK && t_quat_diff(&out, &ref) < 1e-12,
                          "method %d: 4 equal weights %g: status %d, distance to the "
                          "equal-weight mean %g",
                          m, scale[j], st, st == ROT_OK ? t_quat_diff(&out, &ref) : -1.0);
        }
    }
}
END_TEST

START_TEST(test_mean_samples)
{
    rot_quat q[NM], out, ref;
    mean_data(q);
    for (int m = 0; m < 4; m++) {
        rot_mean_method me = MEANS[m];
        for (int i = 0; i < NM; i++) {
            for (int b = 0; b < 4; b++) {
                for (int comp = 0; comp < 4; comp++) {
                    rot_quat qq[NM], qcp[NM];
                    memcpy(qq, q, sizeof q);
                    if (b == 3)
                        qq[i] = comp % 2 ? Q(0, 0, 0, 0) : Q(-0.0, -0.0, -0.0, -0.0);
                    else
                        *qc(&qq[i], comp) = BAD[b];
                    memcpy(qcp, qq, sizeof qq);
                    sent(&out, sizeof out);
                    ck_assert_msg(rot_mean(me, qq, NULL, NM, &out) == ROT_EDOM,
                                  "method %d sample %d bad %d comp %d", m, i, b, comp);
                    /* even with weight 0 */
                    double w[NM] = {1, 1, 1, 1};
                    w[i] = 0.0;
                    ck_assert_msg(rot_mean(me, qq, w, NM, &out) == ROT_EDOM,
                                  "method %d sample %d (weight 0) bad %d comp %d", m, i, b,
                                  comp);
                    ck_assert(SENT_OK(out));
                    ck_assert(memcmp(qq, qcp, sizeof qq) == 0);
                }
            }
        }
        /* non-unit samples at any scale (and sign): the same mean */
        const double scales[NM] = {1e-300, -1e300, 1e-310, 7.0};
        rot_quat qs[NM], qr[NM];
        for (int i = 0; i < NM; i++) {
            qs[i] = Q(q[i].x * scales[i], q[i].y * scales[i], q[i].z * scales[i],
                      q[i].w * scales[i]);
            qr[i] = q_ref(qs[i], q[i], scales[i]);
        }
        ck_assert_int_eq(rot_mean(me, qr, NULL, NM, &ref), ROT_OK);
        ck_assert_int_eq(rot_mean(me, qs, NULL, NM, &out), ROT_OK);
        ck_assert_msg(t_quat_diff(&out, &ref) < 1e-13, "method %d scaled samples", m);
        ck_assert(out.w >= 0.0);
    }
}
END_TEST

START_TEST(test_mean_initial)
{
    rot_quat q[NM], out;
    mean_data(q);
    rot_mean_options o;
    rot_mean_info info;
    rot_quat bad[4] = {Q(0, 0, 0, 0), Q(D_NAN, 0, 0, 1), Q(0, D_INF, 0, 1),
                       Q(-0.0, -0.0, -0.0, -0.0)};
    for (int m = 0; m < 4; m++) {
        for (int b = 0; b < 4; b++) {
            ck_assert_int_eq(rot_mean_options_init(&o, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
            o.initial = &bad[b];
            sent(&out, sizeof out);
            sent(&info, sizeof info);
            rot_status st = rot_mean_ex(MEANS[m], q, NULL, NM, &o, &out, &info);
            if (MEANS[m] == ROT_MEAN_KARCHER || MEANS[m] == ROT_MEAN_MEDIAN) {
                ck_assert_msg(st == ROT_EDOM, "method %d initial %d", m, b);
                ck_assert(SENT_OK(out) && SENT_OK(info));
            } else {
                /* header: QUAT and SVD ignore opt->initial (not read) */
                ck_assert_int_eq(st, ROT_OK);
                rot_quat ref;
                ck_assert_int_eq(rot_mean(MEANS[m], q, NULL, NM, &ref), ROT_OK);
                ck_assert(memcmp(&out, &ref, sizeof out) == 0);
            }
        }
    }
}
END_TEST

START_TEST(test_mean_degenerate)
{
    /* {I, Rx(pi)}: QUAT and SVD have no unique answer: out untouched. */
    rot_quat q[2] = {Q(0, 0, 0, 1), Q(1, 0, 0, 0)}, out;
    const rot_mean_method me[2] = {ROT_MEAN_QUAT, ROT_MEAN_SVD};
    rot_mean_info info;
    for (int m = 0; m < 2; m++) {
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_mean_ex(me[m], q, NULL, 2, NULL, &out, &info), ROT_EDEGENERATE);
        ck_assert(SENT_OK(out) && SENT_OK(info)); /* info untouched for QUAT, SVD */
    }
    /* KARCHER and MEDIAN too (their start is the degenerate QUAT one);
     * info is filled for the iterative methods */
    for (int m = 0; m < 2; m++) {
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_mean_ex(m ? ROT_MEAN_MEDIAN : ROT_MEAN_KARCHER, q, NULL, 2, NULL,
                                     &out, &info),
                         ROT_EDEGENERATE);
        ck_assert(SENT_OK(out));
        ck_assert(!SENT_OK(info) && info.iterations >= 0);
    }
}
END_TEST

/* ROT_ENOCONV: the last estimate IS written to out and info is filled. */
START_TEST(test_mean_enoconv)
{
    rot_quat q[3] = {rz(0.0), rz(0.8), rx(0.9)}, out;
    rot_mean_options o;
    ck_assert_int_eq(rot_mean_options_init(&o, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
    o.max_iterations = 1;
    rot_mean_info info;
    for (int m = 0; m < 2; m++) {
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        rot_status st = rot_mean_ex(m ? ROT_MEAN_MEDIAN : ROT_MEAN_KARCHER, q, NULL, 3, &o, &out,
                                    &info);
        ck_assert_int_eq(st, ROT_ENOCONV);
        ck_assert(unit_q(out) && out.w >= 0.0);
        ck_assert_int_eq(info.iterations, 1);
        ck_assert(info.final_step > 0.0 && isfinite(info.final_step));
        /* rot_pose_mean: the same */
        rot_pose p[3], po;
        for (int i = 0; i < 3; i++)
            p[i] = (rot_pose){q[i], V(i, 0, 0)};
        sent(&po, sizeof po);
        st = rot_pose_mean(m ? ROT_MEAN_MEDIAN : ROT_MEAN_KARCHER, p, NULL, 3, NULL, &o, &po,
                           NULL);
        ck_assert_int_eq(st, ROT_ENOCONV);
        ck_assert(unit_q(po.q) && fabs(po.t.x - 1.0) < 1e-15);
    }
}
END_TEST

static int child_mean(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int m = 0; m < 4; m++) {
        for (int wn = 0; wn < 2; wn++) {
            rot_status st = rot_mean(MEANS[m], s.q, wn ? s.w : NULL, n, s.out);
            if (st != ROT_EINVAL || !is_sent(s.out, sizeof(rot_quat))) {
                fprintf(stderr, "rot_mean method %d n = %zu: status %d\n", m, n, st);
                ok = 0;
            }
        }
    }
    return ok;
}

START_TEST(test_mean_huge)
{
    /* Header: n * sizeof(rot_quat) overflowing size_t is ROT_EINVAL,
     * before weights[] or q[] is read. */
    CHECK_HUGE(child_mean, sizeof(rot_quat));
}
END_TEST

/* ======================================================================
 * Suite
 * ==================================================================== */

static Suite *contract_mean_suite(void)
{
    Suite *s = suite_create("contract_mean");
    ADD_CASE_T(s, test_mean_args, 120);
    ADD_CASE_T(s, test_mean_weights, 120);
    ADD_CASE_T(s, test_mean_weight_scale, 120);
    ADD_CASE_T(s, test_mean_samples, 120);
    ADD_CASE_T(s, test_mean_initial, 120);
    ADD_CASE_T(s, test_mean_degenerate, 120);
    ADD_CASE_T(s, test_mean_enoconv, 120);
    ADD_CASE_T(s, test_mean_huge, 120);
    return s;
}

int main(void)
{
    return t_run_suite(contract_mean_suite());
}
