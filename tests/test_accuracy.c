/*
 * test_accuracy.c -- randomised accuracy sweep of the core (fixed seed).
 *
 * For each core function, 10^5 random cases (angles log-uniform over
 * [1e-12, pi] mixed with uniform ones, plus the exact edges) are compared
 * with an independent reference computed in extended precision (x87 long
 * double: 64-bit significand, 11 bits more than double), written from the
 * closed forms, with long-double Taylor series where the closed form
 * cancels. The maximum error is reported in ulps and checked against the
 * bound the header states for the function.
 *
 * Error measure for vector/matrix outputs: max_i |out_i - ref_i| divided by
 * the ulp of the largest |ref_j| (an error "relative to the output's size").
 * For scalars: plain ulps of the reference.
 */
#include <float.h>

#include "testutil.h"

#define N_CASES 100000

typedef long double ld;


/* ulp of |x| as a double (spacing of doubles at x). */
static double ulp_of(double x)
{
    x = fabs(x);
    if (x < DBL_MIN)
        return DBL_TRUE_MIN;
    int e;
    (void)frexp(x, &e);
    return ldexp(1.0, e - 53);
}

static double err_scalar(double got, ld ref)
{
    return (double)fabsl((ld)got - ref) / ulp_of((double)ref);
}

/* Normwise error of a vector: max_i |got_i - ref_i| in ulps of |ref|_2. */
static double err_vec(const double *got, const ld *ref, int n)
{
    ld nrm = 0, e = 0;
    for (int i = 0; i < n; i++) {
        nrm += ref[i] * ref[i];
        e = fmaxl(e, fabsl((ld)got[i] - ref[i]));
    }
    if (nrm == 0)
        return e == 0 ? 0.0 : (double)INFINITY;
    return (double)e / ulp_of((double)sqrtl(nrm));
}

/* Error of a 3x3 matrix whose rows have norm about 1 (rotations and the
 * Jacobians near them): max entry error in ulps of 1. */
static double err_mat(const double *got, const ld *ref)
{
    ld e = 0;
    for (int i = 0; i < 9; i++)
        e = fmaxl(e, fabsl((ld)got[i] - ref[i]));
    return (double)e / ulp_of(1.0);
}

/* ---- long-double references ---------------------------------------- */

static ld l_sinc(ld x)
{
    if (fabsl(x) < 1e-3L) {
        ld x2 = x * x;
        return 1 - x2 / 6 * (1 - x2 / 20 * (1 - x2 / 42 * (1 - x2 / 72)));
    }
    return sinl(x) / x;
}

static ld l_coef_c(ld t)
{
    t = fabsl(t);
    if (t < 1.0L) { /* sum (-1)^k t^2k/(2k+3)!, 20 terms */
        ld s = 0, term = 1.0L / 6, t2 = t * t;
        for (int k = 0; k < 20; k++) {
            s += term;
            term *= -t2 / ((ld)(2 * k + 4) * (ld)(2 * k + 5));
        }
        return s;
    }
    return (t - sinl(t)) / (t * t * t);
}

static ld l_coef_d(ld t)
{
    t = fabsl(t);
    if (t < 1.0L) {
        /* (1/t^2)(1 - (t/2)cot(t/2)) from the series of x cot x written as
         * 1/t^2 * (1 - A/(2B)) with A, B as long-double series. */
        ld t2 = t * t;
        ld a = 0, b = 0, ta = 1, tb = 0.5L;
        for (int k = 0; k < 20; k++) {
            a += ta;
            b += tb;
            ta *= -t2 / ((ld)(2 * k + 2) * (ld)(2 * k + 3));
            tb *= -t2 / ((ld)(2 * k + 3) * (ld)(2 * k + 4));
        }
        /* 1 - a/(2b) = (2b - a)/(2b); 2b - a = sum of (2/(2k+2)! - 1/(2k+1)!)
         * (-t2)^k: compute it directly to avoid the cancellation. */
        ld num = 0, fk1 = 1; /* fk1 = 1/(2k+1)! */
        for (int k = 0; k < 20; k++) {
            ld f2 = fk1 / (ld)(2 * k + 2); /* 1/(2k+2)! */
            num += (2 * f2 - fk1) * powl(-t2, (ld)k);
            fk1 = f2 / (ld)(2 * k + 3);
        }
        return num / (2 * b) / t2;
    }
    ld h = t / 2;
    return (1 - h * cosl(h) / sinl(h)) / (t * t);
}

static void l_exp(const ld v[3], ld q[4])
{
    ld th = sqrtl(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    ld k = 0.5L * l_sinc(th / 2);
    q[0] = v[0] * k;
    q[1] = v[1] * k;
    q[2] = v[2] * k;
    q[3] = cosl(th / 2);
}

static void l_mat(const ld q0[4], ld m[9])
{
    ld n = sqrtl(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
    ld x = q0[0] / n, y = q0[1] / n, z = q0[2] / n, w = q0[3] / n;
    m[0] = 1 - 2 * (y * y + z * z); m[1] = 2 * (x * y - w * z); m[2] = 2 * (x * z + w * y);
    m[3] = 2 * (x * y + w * z); m[4] = 1 - 2 * (x * x + z * z); m[5] = 2 * (y * z - w * x);
    m[6] = 2 * (x * z - w * y); m[7] = 2 * (y * z + w * x); m[8] = 1 - 2 * (x * x + y * y);
}

/* ---- case generator --------------------------------------------------- */

static double random_angle(t_rng *r, int i)
{
    switch (i % 4) {
    case 0: return exp(log(1e-12) + (log(T_PI) - log(1e-12)) * t_rng_uniform(r));
    case 1: return T_PI * t_rng_uniform(r);
    case 2: return T_PI - exp(log(1e-12) + (log(1.0) - log(1e-12)) * t_rng_uniform(r));
    default: return 3.5 * t_rng_uniform(r); /* crosses the series thresholds */
    }
}

static rot_vec3 random_axis(t_rng *r)
{
    rot_vec3 a;
    double n;
    do {
        a.x = 2 * t_rng_uniform(r) - 1;
        a.y = 2 * t_rng_uniform(r) - 1;
        a.z = 2 * t_rng_uniform(r) - 1;
        n = t_vnorm(&a);
    } while (n < 0.1 || n > 1.0);
    a.x /= n;
    a.y /= n;
    a.z /= n;
    return a;
}

static rot_vec3 random_rotvec(t_rng *r, int i)
{
    rot_vec3 a = random_axis(r);
    double th = random_angle(r, i);
    rot_vec3 v = {a.x * th, a.y * th, a.z * th};
    return v;
}

/* Print every figure first, then fail on the first one over its bound, so
 * a failing run still shows the whole table. */
typedef struct acc_row { const char *name; double err, bound; } acc_row;

static void report_all(const acc_row *rows, int n)
{
    for (int i = 0; i < n; i++)
        printf("accuracy: %-40s max %7.3f ulp (bound %4.1f) over %d cases\n", rows[i].name,
               rows[i].err, rows[i].bound, N_CASES);
    fflush(stdout);
    for (int i = 0; i < n; i++)
        ck_assert_msg(rows[i].err <= rows[i].bound, "%s: %.3f ulp exceeds the bound %.1f",
                      rows[i].name, rows[i].err, rows[i].bound);
}

/* ---- the sweeps -------------------------------------------------------- */

START_TEST(sweep_exp_log)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return; /* no extended precision on this platform */
    t_rng r = {1};
    double e_exp = 0, e_log = 0, e_mat = 0, e_so3log = 0, e_frommat = 0;
    for (int i = 0; i < N_CASES; i++) {
        rot_vec3 v = random_rotvec(&r, i);
        ld lv[3] = {v.x, v.y, v.z}, lq[4], lm[9];
        l_exp(lv, lq);
        rot_quat q;
        rot_quat_from_rotvec(&v, &q);
        double qd[4] = {q.x, q.y, q.z, q.w};
        e_exp = fmax(e_exp, err_vec(qd, lq, 4));

        /* Log of the correctly rounded quaternion of v: reference is the
         * long-double log of that same double quaternion. */
        ld qq[4] = {q.x, q.y, q.z, q.w};
        ld vn = sqrtl(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2]);
        if (qq[3] < 0)
            for (int k = 0; k < 4; k++)
                qq[k] = -qq[k];
        ld th = 2 * atan2l(vn, qq[3]);
        ld f = vn > 0 ? th / vn : 2 / qq[3];
        ld lr[3] = {qq[0] * f, qq[1] * f, qq[2] * f};
        rot_vec3 back;
        rot_quat_to_rotvec(&q, &back);
        double bd[3] = {back.x, back.y, back.z};
        e_log = fmax(e_log, err_vec(bd, lr, 3));

        rot_mat3 m;
        rot_quat_to_mat3(&q, &m);
        ld qs[4] = {q.x, q.y, q.z, q.w};
        l_mat(qs, lm);
        e_mat = fmax(e_mat, err_mat(&m.m[0][0], lm));

        /* so3_log and from_mat3 of the double matrix m: reference from the
         * long-double quaternion of the same matrix (Shepperd in ld). */
        ld a[9];
        for (int k = 0; k < 9; k++)
            a[k] = (&m.m[0][0])[k];
        ld tr = a[0] + a[4] + a[8], rq[4];
        if (tr >= a[0] && tr >= a[4] && tr >= a[8]) {
            ld s = sqrtl(1 + tr);
            rq[3] = s / 2; rq[0] = (a[7] - a[5]) / (2 * s); rq[1] = (a[2] - a[6]) / (2 * s);
            rq[2] = (a[3] - a[1]) / (2 * s);
        } else if (a[0] >= a[4] && a[0] >= a[8]) {
            ld s = sqrtl(1 + a[0] - a[4] - a[8]);
            rq[0] = s / 2; rq[1] = (a[1] + a[3]) / (2 * s); rq[2] = (a[2] + a[6]) / (2 * s);
            rq[3] = (a[7] - a[5]) / (2 * s);
        } else if (a[4] >= a[8]) {
            ld s = sqrtl(1 - a[0] + a[4] - a[8]);
            rq[1] = s / 2; rq[0] = (a[1] + a[3]) / (2 * s); rq[2] = (a[5] + a[7]) / (2 * s);
            rq[3] = (a[2] - a[6]) / (2 * s);
        } else {
            ld s = sqrtl(1 - a[0] - a[4] + a[8]);
            rq[2] = s / 2; rq[0] = (a[2] + a[6]) / (2 * s); rq[1] = (a[5] + a[7]) / (2 * s);
            rq[3] = (a[3] - a[1]) / (2 * s);
        }
        if (rq[3] < 0)
            for (int k = 0; k < 4; k++)
                rq[k] = -rq[k];
        ld rn = sqrtl(rq[0] * rq[0] + rq[1] * rq[1] + rq[2] * rq[2] + rq[3] * rq[3]);
        for (int k = 0; k < 4; k++)
            rq[k] /= rn;
        rot_quat qm;
        ck_assert_int_eq(rot_quat_from_mat3(&m, &qm), ROT_OK);
        double qmd[4] = {qm.x, qm.y, qm.z, qm.w};
        e_frommat = fmax(e_frommat, err_vec(qmd, rq, 4));
        ld rvn = sqrtl(rq[0] * rq[0] + rq[1] * rq[1] + rq[2] * rq[2]);
        ld rth = 2 * atan2l(rvn, rq[3]);
        ld rf = rvn > 0 ? rth / rvn : 2 / rq[3];
        ld rl[3] = {rq[0] * rf, rq[1] * rf, rq[2] * rf};
        rot_vec3 lg;
        ck_assert_int_eq(rot_so3_log(&m, &lg), ROT_OK);
        double lgd[3] = {lg.x, lg.y, lg.z};
        e_so3log = fmax(e_so3log, err_vec(lgd, rl, 3));
    }
    acc_row rows[] = {
        {"rot_quat_from_rotvec", e_exp, 2.0},
        {"rot_quat_to_rotvec", e_log, 3.0},
        {"rot_quat_to_mat3", e_mat, 2.5},
        {"rot_quat_from_mat3", e_frommat, 2.5},
        {"rot_so3_log", e_so3log, 5.0},
    };
    report_all(rows, (int)(sizeof rows / sizeof rows[0]));
}
END_TEST

START_TEST(sweep_coefficients)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return;
    t_rng r = {2};
    double ea = 0, eb = 0, ec = 0, ed = 0;
    for (int i = 0; i < N_CASES; i++) {
        double t = random_angle(&r, i);
        ld lt = t;
        ea = fmax(ea, err_scalar(rot_so3_coef_a(t), l_sinc(lt)));
        ld s = l_sinc(lt / 2);
        eb = fmax(eb, err_scalar(rot_so3_coef_b(t), s * s / 2));
        ec = fmax(ec, err_scalar(rot_so3_coef_c(t), l_coef_c(lt)));
        ed = fmax(ed, err_scalar(rot_so3_coef_d(t), l_coef_d(lt)));
    }
    acc_row rows[] = {
        {"rot_so3_coef_a", ea, 2.0},
        {"rot_so3_coef_b", eb, 4.0},
        {"rot_so3_coef_c", ec, 3.0},
        {"rot_so3_coef_d", ed, 3.0},
    };
    report_all(rows, (int)(sizeof rows / sizeof rows[0]));
}
END_TEST

START_TEST(sweep_jacobians)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return;
    t_rng r = {3};
    double er = 0, el = 0, eri = 0, eli = 0;
    for (int i = 0; i < N_CASES; i++) {
        rot_vec3 v = random_rotvec(&r, i);
        ld p[3] = {v.x, v.y, v.z};
        ld t = sqrtl(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        ld s = l_sinc(t / 2), B = s * s / 2, C = l_coef_c(t), D = l_coef_d(t);
        /* [p]x and [p]x^2 in long double */
        ld K[9] = {0, -p[2], p[1], p[2], 0, -p[0], -p[1], p[0], 0}, K2[9];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                K2[a * 3 + b] = p[a] * p[b] - (a == b ? t * t : 0);
        ld jr[9], jl[9], jri[9], jli[9];
        for (int k = 0; k < 9; k++) {
            ld id = (k % 4 == 0) ? 1 : 0;
            jr[k] = id - B * K[k] + C * K2[k];
            jl[k] = id + B * K[k] + C * K2[k];
            jri[k] = id + K[k] / 2 + D * K2[k];
            jli[k] = id - K[k] / 2 + D * K2[k];
        }
        rot_mat3 m;
        rot_so3_jacobian_right(&v, &m);
        er = fmax(er, err_vec(&m.m[0][0], jr, 9));
        rot_so3_jacobian_left(&v, &m);
        el = fmax(el, err_vec(&m.m[0][0], jl, 9));
        rot_so3_jacobian_right_inverse(&v, &m);
        eri = fmax(eri, err_vec(&m.m[0][0], jri, 9));
        rot_so3_jacobian_left_inverse(&v, &m);
        eli = fmax(eli, err_vec(&m.m[0][0], jli, 9));
    }
    acc_row rows[] = {
        {"rot_so3_jacobian_right", er, 3.0},
        {"rot_so3_jacobian_left", el, 3.0},
        {"rot_so3_jacobian_right_inverse", eri, 2.0},
        {"rot_so3_jacobian_left_inverse", eli, 2.0},
    };
    report_all(rows, (int)(sizeof rows / sizeof rows[0]));
}
END_TEST

START_TEST(sweep_products_distance)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return;
    t_rng r = {4};
    double em = 0, erot = 0, ed = 0, en = 0;
    for (int i = 0; i < N_CASES; i++) {
        rot_quat a = t_rng_quat(&r), b;
        rot_vec3 d = random_rotvec(&r, i);
        rot_quat dq;
        rot_quat_from_rotvec(&d, &dq);
        rot_quat_mul(&a, &dq, &b); /* b = a * Exp(d): distance |d| */
        ld A[4] = {a.x, a.y, a.z, a.w}, Bq[4] = {b.x, b.y, b.z, b.w}, D[4] = {dq.x, dq.y, dq.z, dq.w};
        ld P[4] = {A[3] * D[0] + A[0] * D[3] + A[1] * D[2] - A[2] * D[1],
                   A[3] * D[1] - A[0] * D[2] + A[1] * D[3] + A[2] * D[0],
                   A[3] * D[2] + A[0] * D[1] - A[1] * D[0] + A[2] * D[3],
                   A[3] * D[3] - A[0] * D[0] - A[1] * D[1] - A[2] * D[2]};
        double bd[4] = {b.x, b.y, b.z, b.w};
        em = fmax(em, err_vec(bd, P, 4));

        /* distance of the double pair (a, b), in long double */
        ld na = sqrtl(A[0] * A[0] + A[1] * A[1] + A[2] * A[2] + A[3] * A[3]);
        ld nb = sqrtl(Bq[0] * Bq[0] + Bq[1] * Bq[1] + Bq[2] * Bq[2] + Bq[3] * Bq[3]);
        ld ua[4], ub[4];
        for (int k = 0; k < 4; k++) {
            ua[k] = A[k] / na;
            ub[k] = Bq[k] / nb;
        }
        ld rx = ua[3] * ub[0] - ua[0] * ub[3] - ua[1] * ub[2] + ua[2] * ub[1];
        ld ry = ua[3] * ub[1] + ua[0] * ub[2] - ua[1] * ub[3] - ua[2] * ub[0];
        ld rz = ua[3] * ub[2] - ua[0] * ub[1] + ua[1] * ub[0] - ua[2] * ub[3];
        ld rw = ua[3] * ub[3] + ua[0] * ub[0] + ua[1] * ub[1] + ua[2] * ub[2];
        ld dist = 2 * atan2l(sqrtl(rx * rx + ry * ry + rz * rz), fabsl(rw));
        /* a^* b is formed in double, so a small distance carries an
         * absolute (not relative) error of a few eps: measured in units of
         * DBL_EPSILON radians. */
        double got = rot_quat_distance(&a, &b);
        ed = fmax(ed, (double)fabsl((ld)got - dist) / DBL_EPSILON);

        rot_vec3 x = random_axis(&r), y;
        rot_quat_rotate(&a, &x, &y);
        ld m[9];
        l_mat(A, m);
        ld ry3[3] = {m[0] * x.x + m[1] * x.y + m[2] * x.z, m[3] * x.x + m[4] * x.y + m[5] * x.z,
                     m[6] * x.x + m[7] * x.y + m[8] * x.z};
        double yd[3] = {y.x, y.y, y.z};
        erot = fmax(erot, err_vec(yd, ry3, 3));

        rot_quat big = {a.x * 1e200, a.y * 1e200, a.z * 1e200, a.w * 1e200}, un;
        ck_assert_int_eq(rot_quat_normalize(&big, &un), ROT_OK);
        double und[4] = {un.x, un.y, un.z, un.w};
        en = fmax(en, err_vec(und, ua, 4));
    }
    acc_row rows[] = {
        {"rot_quat_mul", em, 2.5},
        {"rot_quat_rotate", erot, 5.0},
        {"rot_quat_normalize (scale 1e200)", en, 2.0},
        {"rot_quat_distance (abs, units of eps rad)", ed, 4.0},
    };
    report_all(rows, (int)(sizeof rows / sizeof rows[0]));
}
END_TEST

static Suite *accuracy_suite(void)
{
    Suite *s = suite_create("accuracy");
    TCase *tc = tcase_create("sweep");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, sweep_exp_log);
    tcase_add_test(tc, sweep_coefficients);
    tcase_add_test(tc, sweep_jacobians);
    tcase_add_test(tc, sweep_products_distance);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return t_run_suite(accuracy_suite());
}
