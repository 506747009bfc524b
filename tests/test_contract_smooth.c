/* test_contract_smooth.c -- the bad-input contract of the Smoothing (rot_smooth, rot_smooth_ex, the kernels, the streaming smoother):
 * README.md, section "Bad input: the contract", table "Smoothing", one test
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
 * Smoothing
 * ==================================================================== */

static void smooth_data(rot_quat *q)
{
    for (int i = 0; i < NS; i++) {
        rot_quat a = rz(0.1 * i), b = rx(0.02 * (i % 2));
        rot_quat_mul(&a, &b, &q[i]);
    }
}

START_TEST(test_smooth_args)
{
    rot_quat in[NS], inc[NS], out[NS];
    smooth_data(in);
    memcpy(inc, in, sizeof in);
    double w3[3] = {1, 2, 1};
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smooth(me, NULL, NS, w3, 3, out), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, NS, w3, 3, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, 0, w3, 3, out), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_ex(me, in, 0, NULL, 3, NULL, out, &info), ROT_EINVAL);
        const size_t bad_w[3] = {0, 2, 4};
        for (int j = 0; j < 3; j++) {
            ck_assert_int_eq(rot_smooth(me, in, NS, NULL, bad_w[j], out), ROT_EINVAL);
            ck_assert_int_eq(rot_smooth_ex(me, in, NS, w3, bad_w[j], NULL, out, &info),
                             ROT_EINVAL);
        }
        /* overlapping in/out */
        rot_quat buf[NS + 1];
        memcpy(buf, in, sizeof in);
        rot_quat bcp[NS + 1];
        memcpy(bcp, buf, sizeof buf);
        ck_assert_int_eq(rot_smooth(me, buf, NS, w3, 3, buf), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, buf, NS, w3, 3, buf + 1), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, buf + 1, NS, w3, 3, buf), ROT_EINVAL);
        ck_assert(memcmp(buf, bcp, sizeof(rot_quat) * NS) == 0);
        rot_smooth_options o;
        ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
        o.version = ROT_SMOOTH_OPTIONS_VERSION + 1;
        ck_assert_int_eq(rot_smooth_ex(me, in, NS, w3, 3, &o, out, &info), ROT_EINVAL);
        const double bad_tol[4] = {0.0, -1.0, D_NAN, D_INF};
        for (int j = 0; j < 4; j++) {
            ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
            o.tolerance = bad_tol[j];
            ck_assert_int_eq(rot_smooth_ex(me, in, NS, w3, 3, &o, out, &info), ROT_EINVAL);
        }
        ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
        o.max_iterations = 0;
        ck_assert_int_eq(rot_smooth_ex(me, in, NS, w3, 3, &o, out, &info), ROT_EINVAL);
        ck_assert(is_sent(out, sizeof out) && SENT_OK(info));
        ck_assert(memcmp(in, inc, sizeof in) == 0);
    }
    const int bad_m[2] = {-1, 3};
    for (int j = 0; j < 2; j++) {
        sent(out, sizeof out);
        ck_assert_int_eq(rot_smooth((rot_smooth_method)bad_m[j], in, NS, NULL, 3, out),
                         ROT_EINVAL);
        ck_assert(is_sent(out, sizeof out));
    }
    ck_assert_int_eq(rot_smooth_options_init(NULL, ROT_SMOOTH_OPTIONS_VERSION), ROT_EINVAL);
}
END_TEST

START_TEST(test_smooth_bad_values)
{
    rot_quat in[NS], out[NS];
    smooth_data(in);
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        /* weights: bad value at each position, all zero */
        for (int i = 0; i < 3; i++) {
            const double bad[4] = {-1.0, D_NAN, D_INF, -D_INF};
            for (int b = 0; b < 4; b++) {
                double w[3] = {1, 2, 1}, wc[3];
                w[i] = bad[b];
                memcpy(wc, w, sizeof w);
                sent(out, sizeof out);
                sent(&info, sizeof info);
                ck_assert_int_eq(rot_smooth_ex(me, in, NS, w, 3, NULL, out, &info), ROT_EDOM);
                ck_assert(is_sent(out, sizeof out) && SENT_OK(info));
                ck_assert(memcmp(w, wc, sizeof w) == 0);
            }
        }
        double wz[3] = {0, -0.0, 0};
        sent(out, sizeof out);
        ck_assert_int_eq(rot_smooth(me, in, NS, wz, 3, out), ROT_EDOM);
        ck_assert(is_sent(out, sizeof out));
        /* samples: NaN/Inf in each component, zero, at each position */
        for (int i = 0; i < NS; i++) {
            for (int b = 0; b < 4; b++) {
                for (int comp = 0; comp < 4; comp++) {
                    rot_quat qq[NS], qcp[NS];
                    memcpy(qq, in, sizeof in);
                    if (b == 3)
                        qq[i] = comp % 2 ? Q(0, 0, 0, 0) : Q(-0.0, -0.0, -0.0, -0.0);
                    else
                        *qc(&qq[i], comp) = BAD[b];
                    memcpy(qcp, qq, sizeof qq);
                    sent(out, sizeof out);
                    sent(&info, sizeof info);
                    ck_assert_msg(rot_smooth_ex(me, qq, NS, NULL, 3, NULL, out, &info) ==
                                      ROT_EDOM,
                                  "method %d sample %d bad %d comp %d", m, i, b, comp);
                    ck_assert(is_sent(out, sizeof out) && SENT_OK(info));
                    ck_assert(memcmp(qq, qcp, sizeof qq) == 0);
                }
            }
        }
        /* non-unit and subnormal samples are normalised first */
        rot_quat ref[NS], qs[NS], qr[NS];
        for (int i = 0; i < NS; i++) {
            double s = i % 3 == 0 ? 1e-300 : i % 3 == 1 ? -1e300 : 1e-310;
            qs[i] = Q(in[i].x * s, in[i].y * s, in[i].z * s, in[i].w * s);
            qr[i] = q_ref(qs[i], in[i], s);
        }
        ck_assert_int_eq(rot_smooth(me, qr, NS, NULL, 3, ref), ROT_OK);
        ck_assert_int_eq(rot_smooth(me, qs, NS, NULL, 3, out), ROT_OK);
        for (int i = 0; i < NS; i++)
            ck_assert_msg(t_quat_diff(&out[i], &ref[i]) < 1e-13, "method %d sample %d", m, i);
    }
}
END_TEST

/* A window whose truncated kernel has zero weight: ROT_EDOM at that window,
 * out[0 .. index-1] written, the rest untouched. */
START_TEST(test_smooth_zero_window)
{
    rot_quat in[NS], out[NS], ref[NS];
    smooth_data(in);
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        double w_left[3] = {1, 0, 0}; /* out[0] uses weights[1..2] = 0 */
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smooth_ex(me, in, NS, w_left, 3, NULL, out, &info), ROT_EDOM);
        ck_assert_uint_eq(info.index, 0);
        ck_assert(is_sent(out, sizeof out));
        double w_right[3] = {0, 0, 1}; /* out[NS-1] uses weights[0..1] = 0 */
        sent(out, sizeof out);
        ck_assert_int_eq(rot_smooth_ex(me, in, NS, w_right, 3, NULL, out, &info), ROT_EDOM);
        ck_assert_uint_eq(info.index, NS - 1);
        ck_assert(is_sent(&out[NS - 1], sizeof out[0]));
        for (int k = 0; k + 1 < NS; k++) {
            /* out[k] = in[k+1] (weight 1 on the right neighbour) */
            rot_quat u = in[k + 1];
            if (u.w < 0.0)
                u = Q(-u.x, -u.y, -u.z, -u.w);
            ck_assert_msg(t_quat_diff(&out[k], &u) < 1e-14, "method %d k %d", m, k);
        }
        /* widths larger than n are fine */
        ck_assert_int_eq(rot_smooth(me, in, NS, NULL, 2 * NS + 1, ref), ROT_OK);
        ck_assert_int_eq(rot_smooth(me, in, NS, NULL, 101, out), ROT_OK);
        ck_assert(memcmp(out, ref, sizeof out) == 0);
    }
}
END_TEST

/* Window rule and KARCHER non-convergence: out[0 .. index-1] written, the
 * rest (out[index] too) untouched. */
START_TEST(test_smooth_window_errors)
{
    rot_quat in[30], out[30];
    for (int i = 0; i < 30; i++)
        in[i] = rz(0.3 * i);
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        /* a box of 21 over a spin of 0.3 rad per sample fails at k = 1 */
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smooth_ex(SMOOTHS[m], in, 30, NULL, 21, NULL, out, &info),
                         ROT_EDEGENERATE);
        ck_assert_uint_eq(info.index, 1);
        ck_assert(unit_q(out[0]));
        ck_assert(is_sent(&out[1], sizeof out - sizeof out[0]));
    }
    rot_quat in2[NS];
    smooth_data(in2);
    rot_smooth_options o;
    ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
    o.max_iterations = 1;
    sent(out, sizeof out);
    sent(&info, sizeof info);
    rot_status st = rot_smooth_ex(ROT_SMOOTH_KARCHER, in2, NS, NULL, 5, &o, out, &info);
    ck_assert_int_eq(st, ROT_ENOCONV);
    ck_assert(info.index < NS);
    for (size_t k = 0; k < info.index; k++)
        ck_assert(unit_q(out[k]));
    ck_assert(is_sent(&out[info.index], (NS - info.index) * sizeof out[0]));
}
END_TEST

START_TEST(test_smooth_huge_width_box)
{
    /* Header: a box (weights NULL) of any width above 2n - 1, up to
     * SIZE_MAX, gives exactly the outputs of width 2n - 1 (here 2n + 1,
     * the same fully truncated windows); no allocation of that size. */
    rot_quat in[NS], out[NS], ref[NS];
    smooth_data(in);
    ck_assert_int_eq(rot_smooth(ROT_SMOOTH_QUAT, in, NS, NULL, 2 * NS + 1, ref), ROT_OK);
    const size_t widths[3] = {(SIZE_MAX / sizeof(rot_quat) + 1) | 1, SIZE_MAX / 2, SIZE_MAX};
    for (int j = 0; j < 3; j++) {
        ck_assert(widths[j] % 2 == 1);
        sent(out, sizeof out);
        rot_status st = rot_smooth(ROT_SMOOTH_QUAT, in, NS, NULL, widths[j], out);
        ck_assert_msg(st == ROT_OK, "width %zu: status %d", widths[j], st);
        ck_assert(memcmp(out, ref, sizeof out) == 0);
    }
}
END_TEST

static int child_smooth_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int m = 0; m < 3; m++) {
        rot_status st = rot_smooth(SMOOTHS[m], s.q, n, NULL, 3, s.out);
        if (st != ROT_EINVAL || !is_sent(s.out, 3 * sizeof(rot_quat))) {
            fprintf(stderr, "rot_smooth method %d n = %zu: status %d\n", m, n, st);
            ok = 0;
        }
    }
    return ok;
}

static int child_smooth_width(size_t width)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    width = odd_huge(width);
    int ok = 1;
    for (int m = 0; m < 3; m++) {
        rot_status st = rot_smooth(SMOOTHS[m], s.q, 3, s.w, width, s.out);
        if (st != ROT_EINVAL || !is_sent(s.out, 3 * sizeof(rot_quat))) {
            fprintf(stderr, "rot_smooth method %d width = %zu: status %d\n", m, width, st);
            ok = 0;
        }
    }
    return ok;
}

START_TEST(test_smooth_huge)
{
    CHECK_HUGE(child_smooth_n, sizeof(rot_quat));
    /* Header: weights given with width * sizeof(double) overflowing is
     * ROT_EINVAL, before weights[] is read. */
    CHECK_HUGE(child_smooth_width, sizeof(double));
}
END_TEST

START_TEST(test_smooth_kernels)
{
    double w[5], wc[5];
    sent(w, sizeof w);
    ck_assert_int_eq(rot_smooth_kernel_box(5, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_binomial(5, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(5, 1.0, NULL), ROT_EINVAL);
    const size_t bad_w[3] = {0, 2, 4};
    for (int j = 0; j < 3; j++) {
        ck_assert_int_eq(rot_smooth_kernel_box(bad_w[j], w), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_kernel_binomial(bad_w[j], w), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_kernel_gaussian(bad_w[j], 1.0, w), ROT_EINVAL);
    }
    const double bad_s[5] = {0.0, -0.0, -1.0, D_NAN, D_INF};
    for (int j = 0; j < 5; j++)
        ck_assert_int_eq(rot_smooth_kernel_gaussian(5, bad_s[j], w), ROT_EDOM);
    ck_assert(is_sent(w, sizeof w));
    /* -Inf sigma too */
    ck_assert_int_eq(rot_smooth_kernel_gaussian(5, -D_INF, w), ROT_EDOM);
    ck_assert(is_sent(w, sizeof w));
    /* subnormal sigma: a delta at the centre, finite, sums to 1 */
    ck_assert_int_eq(rot_smooth_kernel_gaussian(5, D_SUB, w), ROT_OK);
    ck_assert(w[2] == 1.0 && w[0] == 0.0 && w[1] == 0.0 && w[3] == 0.0 && w[4] == 0.0);
    /* huge sigma: the box */
    ck_assert_int_eq(rot_smooth_kernel_gaussian(5, DBL_MAX, w), ROT_OK);
    for (int j = 0; j < 5; j++)
        ck_assert(fabs(w[j] - 0.2) < 1e-16);
    memcpy(wc, w, sizeof w);
    (void)wc;
}
END_TEST

static int child_kernel(size_t width)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    width = odd_huge(width);
    int ok = 1;
    sent(s.w, 3 * sizeof(double));
    rot_status st1 = rot_smooth_kernel_box(width, s.w);
    rot_status st2 = rot_smooth_kernel_binomial(width, s.w);
    rot_status st3 = rot_smooth_kernel_gaussian(width, 1.0, s.w);
    if (st1 != ROT_EINVAL || st2 != ROT_EINVAL || st3 != ROT_EINVAL ||
        !is_sent(s.w, 3 * sizeof(double))) {
        fprintf(stderr, "kernels width %zu: %d %d %d\n", width, st1, st2, st3);
        ok = 0;
    }
    return ok;
}

START_TEST(test_smooth_kernels_huge)
{
    /* Header: width * sizeof(double) overflowing size_t is ROT_EINVAL,
     * nothing written. */
    CHECK_HUGE(child_kernel, sizeof(double));
}
END_TEST

START_TEST(test_smoother_create)
{
    rot_smoother *s;
    double w3[3] = {1, 2, 1}, wc[3];
    memcpy(wc, w3, sizeof w3);
    rot_smooth_options o;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        sent(&s, sizeof s);
        ck_assert_int_eq(rot_smoother_create(me, w3, 3, NULL, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_create(me, w3, 0, NULL, &s), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_create(me, NULL, 2, NULL, &s), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
        o.version = 0;
        ck_assert_int_eq(rot_smoother_create(me, w3, 3, &o, &s), ROT_ENOTINIT);
        ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
        o.tolerance = D_NAN;
        ck_assert_int_eq(rot_smoother_create(me, w3, 3, &o, &s), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
        o.max_iterations = -3;
        ck_assert_int_eq(rot_smoother_create(me, w3, 3, &o, &s), ROT_EINVAL);
        for (int i = 0; i < 3; i++) {
            const double bad[4] = {-1.0, D_NAN, D_INF, -D_INF};
            for (int b = 0; b < 4; b++) {
                double w[3] = {1, 2, 1};
                w[i] = bad[b];
                ck_assert_int_eq(rot_smoother_create(me, w, 3, NULL, &s), ROT_EDOM);
            }
        }
        double wz[3] = {0, 0, 0};
        ck_assert_int_eq(rot_smoother_create(me, wz, 3, NULL, &s), ROT_EDOM);
        ck_assert(SENT_OK(s));
    }
    sent(&s, sizeof s);
    ck_assert_int_eq(rot_smoother_create((rot_smooth_method)3, w3, 3, NULL, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_create((rot_smooth_method)-1, w3, 3, NULL, &s), ROT_EINVAL);
    ck_assert(SENT_OK(s));
    ck_assert(memcmp(w3, wc, sizeof w3) == 0);
    rot_smoother_free(NULL);
    rot_smoother_reset(NULL);
}
END_TEST

START_TEST(test_smoother_push_flush)
{
    rot_quat in[NS];
    smooth_data(in);
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        rot_smoother *s, *ref;
        ck_assert_int_eq(rot_smoother_create(me, NULL, 3, NULL, &s), ROT_OK);
        ck_assert_int_eq(rot_smoother_create(me, NULL, 3, NULL, &ref), ROT_OK);
        rot_quat o, o2;
        size_t no, no2;
        rot_smooth_info info;
        sent(&o, sizeof o);
        sent(&no, sizeof no);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smoother_push(NULL, &in[0], &o, &no, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_push(s, NULL, &o, &no, &info), ROT_EINVAL);
        ck_assert(SENT_OK(info));
        ck_assert_int_eq(rot_smoother_push(s, NULL, &o, &no, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_push(s, &in[0], NULL, &no, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_push(s, &in[0], &o, NULL, NULL), ROT_EINVAL);
        ck_assert(SENT_OK(o) && SENT_OK(no));
        /* Interleave bad samples; they are not taken: the outputs equal
         * those of a smoother that never saw them. */
        for (int i = 0; i < NS; i++) {
            for (int b = 0; b < 4; b++) {
                rot_quat bad = b < 3 ? Q(0.1, BAD[b], 0.0, 1.0) : Q(-0.0, 0.0, -0.0, 0.0);
                rot_quat bc = bad;
                sent(&o, sizeof o);
                sent(&no, sizeof no);
                sent(&info, sizeof info);
                ck_assert_int_eq(rot_smoother_push(s, &bad, &o, &no, &info), ROT_EDOM);
                ck_assert(SENT_OK(o) && SENT_OK(no) && SENT_OK(info));
                ck_assert(memcmp(&bad, &bc, sizeof bad) == 0);
            }
            rot_quat qcopy = in[i];
            ck_assert_int_eq(rot_smoother_push(s, &in[i], &o, &no, NULL), ROT_OK);
            ck_assert_int_eq(rot_smoother_push(ref, &in[i], &o2, &no2, NULL), ROT_OK);
            ck_assert(memcmp(&qcopy, &in[i], sizeof qcopy) == 0);
            ck_assert_uint_eq(no, no2);
            if (no)
                ck_assert(memcmp(&o, &o2, sizeof o) == 0);
        }
        rot_quat fo[2], fo2[2];
        sent(&no, sizeof no);
        ck_assert_int_eq(rot_smoother_flush(NULL, fo, &no, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_flush(s, fo, NULL, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_flush(s, NULL, &no, NULL), ROT_EINVAL); /* pending */
        ck_assert(SENT_OK(no));
        ck_assert_int_eq(rot_smoother_flush(s, fo, &no, NULL), ROT_OK);
        ck_assert_int_eq(rot_smoother_flush(ref, fo2, &no2, NULL), ROT_OK);
        ck_assert_uint_eq(no, 1);
        ck_assert(memcmp(fo, fo2, sizeof fo[0]) == 0);
        /* nothing pending: out may be NULL */
        ck_assert_int_eq(rot_smoother_flush(s, NULL, &no, NULL), ROT_OK);
        ck_assert_uint_eq(no, 0);
        rot_smoother_free(s);
        rot_smoother_free(ref);

        /* window error on push: weights {1, 0, 0} fail at output 0; the
         * sample is taken, the output skipped, out untouched. */
        double wl[3] = {1, 0, 0};
        ck_assert_int_eq(rot_smoother_create(me, wl, 3, NULL, &s), ROT_OK);
        ck_assert_int_eq(rot_smoother_push(s, &in[0], &o, &no, NULL), ROT_OK);
        ck_assert_uint_eq(no, 0);
        sent(&o, sizeof o);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smoother_push(s, &in[1], &o, &no, &info), ROT_EDOM);
        ck_assert_uint_eq(no, 0);
        ck_assert_uint_eq(info.index, 0);
        ck_assert(SENT_OK(o));
        ck_assert_int_eq(rot_smoother_push(s, &in[2], &o, &no, &info), ROT_OK);
        ck_assert_uint_eq(no, 1);
        rot_smoother_free(s);
    }
}
END_TEST

/* rot_smoother_reset forgets the pushed samples: the outputs after a reset
 * are those of a new smoother; NULL is a no-op. */
START_TEST(test_smoother_reset)
{
    rot_quat in[NS];
    smooth_data(in);
    rot_smoother_reset(NULL);
    for (int m = 0; m < 3; m++) {
        rot_smoother *s, *ref;
        ck_assert_int_eq(rot_smoother_create(SMOOTHS[m], NULL, 5, NULL, &s), ROT_OK);
        ck_assert_int_eq(rot_smoother_create(SMOOTHS[m], NULL, 5, NULL, &ref), ROT_OK);
        rot_quat o, o2, junk = rx(2.5), fo[2], fo2[2];
        size_t no, no2;
        for (int i = 0; i < 4; i++)
            ck_assert_int_eq(rot_smoother_push(s, &junk, &o, &no, NULL), ROT_OK);
        rot_smoother_reset(s);
        for (int i = 0; i < NS; i++) {
            ck_assert_int_eq(rot_smoother_push(s, &in[i], &o, &no, NULL), ROT_OK);
            ck_assert_int_eq(rot_smoother_push(ref, &in[i], &o2, &no2, NULL), ROT_OK);
            ck_assert_uint_eq(no, no2);
            if (no)
                ck_assert(memcmp(&o, &o2, sizeof o) == 0);
        }
        ck_assert_int_eq(rot_smoother_flush(s, fo, &no, NULL), ROT_OK);
        ck_assert_int_eq(rot_smoother_flush(ref, fo2, &no2, NULL), ROT_OK);
        ck_assert_uint_eq(no, 2);
        ck_assert_uint_eq(no2, 2);
        ck_assert(memcmp(fo, fo2, sizeof fo) == 0);
        /* reset with nothing pushed: nothing pending afterwards */
        rot_smoother_reset(s);
        ck_assert_int_eq(rot_smoother_flush(s, NULL, &no, NULL), ROT_OK);
        ck_assert_uint_eq(no, 0);
        rot_smoother_free(s);
        rot_smoother_free(ref);
    }
}
END_TEST

static int child_smoother_width(size_t width)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    width = odd_huge(width);
    int ok = 1;
    for (int wn = 0; wn < 2; wn++) {
        rot_smoother *sm;
        sent(&sm, sizeof sm);
        rot_status st = rot_smoother_create(ROT_SMOOTH_QUAT, wn ? s.w : NULL, width, NULL, &sm);
        if (st != ROT_EINVAL || !SENT_OK(sm)) {
            fprintf(stderr, "rot_smoother_create weights %s width %zu: status %d\n",
                    wn ? "given" : "NULL", width, st);
            ok = 0;
        }
    }
    return ok;
}

START_TEST(test_smoother_huge)
{
    /* Header: a ring of 2 width quaternions whose byte count overflows is
     * ROT_EINVAL (weights NULL or given; weights[] not read). */
    CHECK_HUGE(child_smoother_width, sizeof(double));
}
END_TEST

/* ======================================================================
 * Suite
 * ==================================================================== */

static Suite *contract_smooth_suite(void)
{
    Suite *s = suite_create("contract_smooth");
    ADD_CASE_T(s, test_smooth_args, 120);
    ADD_CASE_T(s, test_smooth_bad_values, 120);
    ADD_CASE_T(s, test_smooth_zero_window, 120);
    ADD_CASE_T(s, test_smooth_window_errors, 120);
    ADD_CASE_T(s, test_smooth_huge_width_box, 120);
    ADD_CASE_T(s, test_smooth_huge, 120);
    ADD_CASE_T(s, test_smooth_kernels, 120);
    ADD_CASE_T(s, test_smooth_kernels_huge, 120);
    ADD_CASE_T(s, test_smoother_create, 120);
    ADD_CASE_T(s, test_smoother_push_flush, 120);
    ADD_CASE_T(s, test_smoother_reset, 120);
    ADD_CASE_T(s, test_smoother_huge, 120);
    return s;
}

int main(void)
{
    return t_run_suite(contract_smooth_suite());
}
