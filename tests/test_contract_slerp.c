/* test_contract_slerp.c -- the bad-input contract of the Interpolation (rot_slerp, rot_slerp_no_flip, rot_slerp_mat3, rot_slerp_n):
 * README.md, section "Bad input: the contract", table "Interpolation", one test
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
 * Interpolation: slerp
 * ==================================================================== */

START_TEST(test_slerp_bad_values)
{
    rot_quat a = rz(0.2), b = rx(1.0), o;
    for (int nf = 0; nf < 2; nf++) {
        void (*f)(const rot_quat *, const rot_quat *, double, rot_quat *) =
            nf ? rot_slerp_no_flip : rot_slerp;
        /* NaN/Inf in each component of a and of b */
        for (int bb = 0; bb < 3; bb++) {
            for (int i = 0; i < 8; i++) {
                rot_quat x = a, y = b;
                *qc(i < 4 ? &x : &y, i % 4) = BAD[bb];
                rot_quat xc = x, yc = y;
                f(&x, &y, 0.3, &o);
                ck_assert_msg(all_nan_q(o), "slerp nf=%d comp %d bad %d", nf, i, bb);
                f(&x, &y, 0.0, &o); /* even at the endpoints */
                ck_assert(all_nan_q(o));
                ck_assert(memcmp(&x, &xc, sizeof x) == 0 && memcmp(&y, &yc, sizeof y) == 0);
            }
            f(&a, &b, BAD[bb], &o);
            ck_assert(all_nan_q(o));
        }
        /* zero a or b */
        rot_quat z = Q(0, 0, 0, 0), zn = Q(-0.0, -0.0, -0.0, -0.0);
        f(&z, &b, 0.5, &o);
        ck_assert(all_nan_q(o));
        f(&a, &zn, 0.5, &o);
        ck_assert(all_nan_q(o));
        /* non-unit and subnormal inputs are normalised */
        rot_quat a2 = Q(a.x * 1e-300, a.y * 1e-300, a.z * 1e-300, a.w * 1e-300);
        rot_quat b2 = Q(b.x * 1e300, b.y * 1e300, b.z * 1e300, b.w * 1e300), o1, o2;
        f(&a, &b, 0.3, &o1);
        f(&a2, &b2, 0.3, &o2);
        ck_assert(t_quat_diff(&o1, &o2) < 1e-15);
        rot_quat s1 = Q(D_SUB, 0, 0, 0), s2 = Q(1, 0, 0, 0);
        f(&s1, &b, 0.3, &o1);
        f(&s2, &b, 0.3, &o2);
        ck_assert(t_quat_diff(&o1, &o2) < 1e-15);
        /* t = -0.0 gives a exactly */
        f(&a, &b, -0.0, &o);
        ck_assert(memcmp(&o, &a, sizeof a) == 0);
    }
}
END_TEST

START_TEST(test_slerp_mat3)
{
    rot_mat3 r1 = rot_of(rz(0.3)), r2 = rot_of(rx(0.5)), o;
    sent(&o, sizeof o);
    ck_assert_int_eq(rot_slerp_mat3(NULL, &r2, 0.5, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_mat3(&r1, NULL, 0.5, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_mat3(&r1, &r2, 0.5, NULL), ROT_EINVAL);
    for (int b = 0; b < 3; b++) {
        ck_assert_int_eq(rot_slerp_mat3(&r1, &r2, BAD[b], &o), ROT_EDOM);
        for (int k = 0; k < 18; k++) {
            rot_mat3 x = r1, y = r2;
            (k < 9 ? &x : &y)->m[(k % 9) / 3][k % 3] = BAD[b];
            ck_assert_int_eq(rot_slerp_mat3(&x, &y, 0.5, &o), ROT_EDOM);
        }
    }
    ck_assert(SENT_OK(o));
    /* t = -0.0: R1 */
    rot_mat3 c1 = r1, c2 = r2;
    ck_assert_int_eq(rot_slerp_mat3(&r1, &r2, -0.0, &o), ROT_OK);
    ck_assert(t_mat_diff(&o, &r1) < 1e-15);
    ck_assert(memcmp(&c1, &r1, sizeof r1) == 0 && memcmp(&c2, &r2, sizeof r2) == 0);
}
END_TEST

START_TEST(test_slerp_n)
{
    rot_quat a[4], b[4], o[4];
    double t[4] = {0.0, 0.25, 0.5, 1.0};
    for (int i = 0; i < 4; i++) {
        a[i] = rz(0.1 * i);
        b[i] = rx(0.3 + 0.1 * i);
    }
    /* n = 0: a no-op, NULL allowed */
    ck_assert_int_eq(rot_slerp_n(NULL, NULL, NULL, 0, NULL), ROT_OK);
    sent(o, sizeof o);
    ck_assert_int_eq(rot_slerp_n(a, b, t, 0, o), ROT_OK);
    ck_assert(is_sent(o, sizeof o));
    ck_assert_int_eq(rot_slerp_n(NULL, b, t, 4, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, NULL, t, 4, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, b, NULL, 4, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, b, t, 4, NULL), ROT_EINVAL);
    ck_assert(is_sent(o, sizeof o));
    /* A bad value in element i: element i NaN, the others as rot_slerp. */
    for (int i = 0; i < 4; i++) {
        for (int which = 0; which < 4; which++) {
            rot_quat x[4], y[4];
            double tt[4];
            memcpy(x, a, sizeof a);
            memcpy(y, b, sizeof b);
            memcpy(tt, t, sizeof t);
            if (which == 0)
                x[i].y = D_NAN;
            else if (which == 1)
                y[i] = Q(0, 0, 0, 0);
            else if (which == 2)
                tt[i] = D_INF;
            else
                x[i].w = -D_INF;
            rot_quat xc[4], yc[4];
            double tc[4];
            memcpy(xc, x, sizeof x);
            memcpy(yc, y, sizeof y);
            memcpy(tc, tt, sizeof tt);
            ck_assert_int_eq(rot_slerp_n(x, y, tt, 4, o), ROT_OK);
            for (int k = 0; k < 4; k++) {
                if (k == i) {
                    ck_assert(all_nan_q(o[k]));
                } else {
                    rot_quat r;
                    rot_slerp(&x[k], &y[k], tt[k], &r);
                    ck_assert(memcmp(&r, &o[k], sizeof r) == 0);
                }
            }
            ck_assert(memcmp(x, xc, sizeof x) == 0 && memcmp(y, yc, sizeof y) == 0 &&
                      memcmp(tt, tc, sizeof tt) == 0);
        }
    }
}
END_TEST

/* NULL pointers given to rot_slerp / rot_slerp_no_flip: no crash, nothing
 * written (header, top). Run in a child: a crash fails this test only. */
static int child_slerp_null(size_t which)
{
    rot_quat a = rz(0.2), b = rx(1.0), o;
    void (*f)(const rot_quat *, const rot_quat *, double, rot_quat *) =
        which ? rot_slerp_no_flip : rot_slerp;
    sent(&o, sizeof o);
    f(NULL, &b, 0.5, &o);
    f(&a, NULL, 0.5, &o);
    f(NULL, NULL, 0.5, &o);
    f(&a, &b, 0.5, NULL);
    return SENT_OK(o);
}

START_TEST(test_slerp_null)
{
    /* Found by this test and fixed: both used to dereference a, b and out
     * without a check (a SIGSEGV for each call). */
    for (size_t which = 0; which < 2; which++) {
        const char *m = in_child(child_slerp_null, which);
        ck_assert_msg(m == NULL, "%s: %s", which ? "rot_slerp_no_flip" : "rot_slerp",
                      m ? m : "");
    }
}
END_TEST

static int child_slerp_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_status st = rot_slerp_n(s.q, s.q, s.t, n, s.out);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_slerp_n_huge)
{
    /* Header: an n whose byte count overflows size_t is ROT_EINVAL, nothing
     * read or written. */
    CHECK_HUGE(child_slerp_n, sizeof(rot_quat));
}
END_TEST

/* ======================================================================
 * Suite
 * ==================================================================== */

static Suite *contract_slerp_suite(void)
{
    Suite *s = suite_create("contract_slerp");
    ADD_CASE(s, test_slerp_bad_values);
    ADD_CASE(s, test_slerp_null);
    ADD_CASE(s, test_slerp_mat3);
    ADD_CASE(s, test_slerp_n);
    ADD_CASE(s, test_slerp_n_huge);
    return s;
}

int main(void)
{
    return t_run_suite(contract_slerp_suite());
}
