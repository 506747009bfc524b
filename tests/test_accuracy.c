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
 * For scalars: plain ulps of the reference. Quaternion outputs whose sign
 * the header leaves open are compared up to sign. Exceptions, named in the
 * rows: rot_quat_distance (absolute, eps radians); rot_quat_to_euler (the
 * returned angles composed in long double against the unit q, in eps, plus
 * the angles against the ones q was made from, absolute, eps radians);
 * rot_mat3_svd (singular values, absolute error over s1, in eps).
 *
 * References written here, independent of src/: quaternion products of
 * the elementary rotations (Euler), Rodrigues' formula (so3_exp), Newton's
 * polar iteration X <- (X + X^-T)/2 (nearest rotation), one-sided Jacobi
 * (singular values) and a exp(t log(a^* b)) (slerp), all in long double.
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
         * 1/t^2 * (1 - A/(2B)) with A, B as long-double series (B summed
         * here; 2B - A is summed directly below). */
        ld t2 = t * t;
        ld b = 0, tb = 0.5L;
        for (int k = 0; k < 20; k++) {
            b += tb;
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
        printf("accuracy: %-44s max %7.3f ulp (bound %4.1f) over %d cases\n", rows[i].name,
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
        ld lv[3] = {(ld)v.x, (ld)v.y, (ld)v.z}, lq[4], lm[9];
        l_exp(lv, lq);
        rot_quat q;
        rot_quat_from_rotvec(&v, &q);
        double qd[4] = {q.x, q.y, q.z, q.w};
        e_exp = fmax(e_exp, err_vec(qd, lq, 4));

        /* Log of the correctly rounded quaternion of v: reference is the
         * long-double log of that same double quaternion. */
        ld qq[4] = {(ld)q.x, (ld)q.y, (ld)q.z, (ld)q.w};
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
        ld qs[4] = {(ld)q.x, (ld)q.y, (ld)q.z, (ld)q.w};
        l_mat(qs, lm);
        e_mat = fmax(e_mat, err_mat(&m.m[0][0], lm));

        /* so3_log and from_mat3 of the double matrix m: reference from the
         * long-double quaternion of the same matrix (Shepperd in ld). */
        ld a[9];
        for (int k = 0; k < 9; k++)
            a[k] = (ld)(&m.m[0][0])[k];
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
        ld lt = (ld)t;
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
        ld p[3] = {(ld)v.x, (ld)v.y, (ld)v.z};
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
        ld A[4] = {(ld)a.x, (ld)a.y, (ld)a.z, (ld)a.w}, Bq[4] = {(ld)b.x, (ld)b.y, (ld)b.z, (ld)b.w}, D[4] = {(ld)dq.x, (ld)dq.y, (ld)dq.z, (ld)dq.w};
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
        ld lx[3] = {(ld)x.x, (ld)x.y, (ld)x.z};
        ld ry3[3] = {m[0] * lx[0] + m[1] * lx[1] + m[2] * lx[2],
                     m[3] * lx[0] + m[4] * lx[1] + m[5] * lx[2],
                     m[6] * lx[0] + m[7] * lx[1] + m[8] * lx[2]};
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

/* ---- further long-double helpers --------------------------------------- */

/* Hamilton product in long double, scalar last. */
static void l_qmul(const ld a[4], const ld b[4], ld out[4])
{
    ld r[4] = {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
               a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
               a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
               a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]};
    memcpy(out, r, sizeof r);
}

static void l_qnormalize(ld q[4])
{
    ld n = sqrtl(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int k = 0; k < 4; k++)
        q[k] /= n;
}

/* Normwise error of a quaternion against ref, up to the sign of ref (q and
 * -q are the same rotation), in ulps of |ref|. */
static double err_quat_pm(const double got[4], const ld ref[4])
{
    ld neg[4] = {-ref[0], -ref[1], -ref[2], -ref[3]};
    return fmin(err_vec(got, ref, 4), err_vec(got, neg, 4));
}

/* Axes of the 12 sequences in the order of rot_euler_seq (from the names in
 * the header, not from src/euler.c). */
static const int l_seq_axes[12][3] = {
    {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0},
    {0, 1, 0}, {0, 2, 0}, {1, 0, 1}, {1, 2, 1}, {2, 0, 2}, {2, 1, 2},
};
static const char *const l_seq_names[12] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
                                            "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"};

/* Quaternion of three elementary rotations, as the header defines them:
 * intrinsic q1(a0) q2(a1) q3(a2), extrinsic q3(a2) q2(a1) q1(a0). */
static void l_euler(const ld ang[3], int seq, int extrinsic, ld q[4])
{
    ld e[3][4];
    for (int k = 0; k < 3; k++) {
        memset(e[k], 0, sizeof e[k]);
        e[k][l_seq_axes[seq][k]] = sinl(ang[k] / 2);
        e[k][3] = cosl(ang[k] / 2);
    }
    ld t[4];
    if (extrinsic) {
        l_qmul(e[2], e[1], t);
        l_qmul(t, e[0], q);
    } else {
        l_qmul(e[0], e[1], t);
        l_qmul(t, e[2], q);
    }
}

/* ---- Euler angles ------------------------------------------------------ */

START_TEST(sweep_euler)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return;
    t_rng r = {5};
    double e_from = 0, e_to = 0, e_to_fwd = 0, e_from_c[24] = {0}, e_to_c[24] = {0};
    for (int i = 0; i < N_CASES; i++) {
        int combo = i % 24, seq = combo / 2, ext = combo % 2;
        rot_euler_frame fr = ext ? ROT_EULER_EXTRINSIC : ROT_EULER_INTRINSIC;
        int proper = seq >= 6;

        /* from_euler: any angles; mostly (-pi, pi], some tiny, some large. */
        double a[3];
        for (int k = 0; k < 3; k++) {
            switch ((i / 24 + k) % 4) {
            case 0: a[k] = T_PI * (2 * t_rng_uniform(&r) - 1); break;
            case 1: a[k] = T_PI * (2 * t_rng_uniform(&r) - 1); break;
            case 2: a[k] = (t_rng_uniform(&r) < 0.5 ? -1 : 1) *
                           exp(log(1e-12) + (log(1.0) - log(1e-12)) * t_rng_uniform(&r));
                    break;
            default: a[k] = 20.0 * (2 * t_rng_uniform(&r) - 1); break;
            }
        }
        ld la[3] = {(ld)a[0], (ld)a[1], (ld)a[2]}, lq[4];
        l_euler(la, seq, ext, lq);
        rot_quat q;
        ck_assert_int_eq(rot_quat_from_euler(a, (rot_euler_seq)seq, fr, &q), ROT_OK);
        double qd[4] = {q.x, q.y, q.z, q.w};
        double e = err_quat_pm(qd, lq);
        e_from = fmax(e_from, e);
        e_from_c[combo] = fmax(e_from_c[combo], e);

        /* to_euler: middle angle at least 0.1 rad from its singular values,
         * q = the long-double quaternion rounded to double. Measure: the
         * returned angles composed in long double must give back q
         * (normalised in long double), up to sign, in units of eps. */
        double b[3];
        b[0] = T_PI * (2 * t_rng_uniform(&r) - 1);
        b[2] = T_PI * (2 * t_rng_uniform(&r) - 1);
        b[1] = proper ? 0.1 + (T_PI - 0.2) * t_rng_uniform(&r)
                      : (T_PI / 2 - 0.1) * (2 * t_rng_uniform(&r) - 1);
        ld lb[3] = {(ld)b[0], (ld)b[1], (ld)b[2]}, lp[4];
        l_euler(lb, seq, ext, lp);
        rot_quat p = {(double)lp[0], (double)lp[1], (double)lp[2], (double)lp[3]};
        ld pu[4] = {(ld)p.x, (ld)p.y, (ld)p.z, (ld)p.w};
        l_qnormalize(pu);
        double out[3];
        int lock = -1;
        ck_assert_int_eq(rot_quat_to_euler(&p, (rot_euler_seq)seq, fr, out, &lock), ROT_OK);
        ck_assert_int_eq(lock, 0);
        ck_assert(out[0] > -T_PI && out[0] <= T_PI && out[2] > -T_PI && out[2] <= T_PI);
        if (proper)
            ck_assert(out[1] >= 0 && out[1] <= T_PI);
        else
            ck_assert(out[1] >= -T_PI / 2 && out[1] <= T_PI / 2);
        ld lo[3] = {(ld)out[0], (ld)out[1], (ld)out[2]}, lr[4];
        l_euler(lo, seq, ext, lr);
        ld d1 = 0, d2 = 0;
        for (int k = 0; k < 4; k++) {
            d1 = fmaxl(d1, fabsl(lr[k] - pu[k]));
            d2 = fmaxl(d2, fabsl(lr[k] + pu[k]));
        }
        e = (double)fminl(d1, d2) / DBL_EPSILON;
        e_to = fmax(e_to, e);
        e_to_c[combo] = fmax(e_to_c[combo], e);
        /* Secondary (forward) measure: the angles against the ones q was
         * made from, absolute, in eps radians. It includes the rounding of
         * q to double amplified by the conditioning of the angles (about
         * 1/sin of the middle angle's distance to its singular values, at
         * most 1/sin(0.1) = 10 here), so it is looser than the round trip. */
        for (int k = 0; k < 3; k++) {
            ld dk = (ld)out[k] - lb[k];
            if (dk > 3.14159265358979323846L)
                dk -= 2 * 3.14159265358979323846L;
            else if (dk < -3.14159265358979323846L)
                dk += 2 * 3.14159265358979323846L;
            e_to_fwd = fmax(e_to_fwd, (double)fabsl(dk) / DBL_EPSILON);
        }
    }
    int wf = 0, wt = 0;
    for (int c = 1; c < 24; c++) {
        if (e_from_c[c] > e_from_c[wf])
            wf = c;
        if (e_to_c[c] > e_to_c[wt])
            wt = c;
    }
    printf("accuracy: euler worst cases: from %s %s (%.3f), to %s %s (%.3f)\n",
           l_seq_names[wf / 2], wf % 2 ? "extrinsic" : "intrinsic", e_from_c[wf],
           l_seq_names[wt / 2], wt % 2 ? "extrinsic" : "intrinsic", e_to_c[wt]);
    acc_row rows[] = {
        {"rot_quat_from_euler (24 conventions)", e_from, 2.0},
        {"rot_quat_to_euler (round trip, eps)", e_to, 2.0},
        {"rot_quat_to_euler (angles, abs eps rad)", e_to_fwd, 7.0},
    };
    report_all(rows, (int)(sizeof rows / sizeof rows[0]));
}
END_TEST

/* ---- axis-angle, inverse, norm ------------------------------------------ */

/* A log-uniform scale in [1e-300, 1e300]. */
static double random_scale(t_rng *r)
{
    return exp(log(10.0) * (600 * t_rng_uniform(r) - 300));
}

START_TEST(sweep_axis_angle_inverse_norm)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return;
    t_rng r = {6};
    double e_fa = 0, e_ta_ang = 0, e_ta_ax = 0, e_inv = 0, e_norm = 0, e_nz = 0;
    for (int i = 0; i < N_CASES; i++) {
        /* from_axis_angle: a non-unit axis (length 1e-3 .. 1e3) and any
         * angle; every fourth case past pi, up to 4 pi. */
        rot_vec3 ax = random_axis(&r);
        double sc = exp(log(10.0) * (6 * t_rng_uniform(&r) - 3));
        rot_vec3 axs = {ax.x * sc, ax.y * sc, ax.z * sc};
        double ang = i % 4 == 3 ? 4 * T_PI * (2 * t_rng_uniform(&r) - 1) : random_angle(&r, i);
        ld la[3] = {(ld)axs.x, (ld)axs.y, (ld)axs.z};
        ld an = sqrtl(la[0] * la[0] + la[1] * la[1] + la[2] * la[2]);
        ld sh = sinl((ld)ang / 2);
        ld lq[4] = {la[0] / an * sh, la[1] / an * sh, la[2] / an * sh, cosl((ld)ang / 2)};
        rot_quat q;
        ck_assert_int_eq(rot_quat_from_axis_angle(&axs, ang, &q), ROT_OK);
        double qd[4] = {q.x, q.y, q.z, q.w};
        e_fa = fmax(e_fa, err_quat_pm(qd, lq));

        /* to_axis_angle of a double quaternion: reference from the same
         * double q in long double (normalised, w >= 0). Half the cases are
         * random rotations, half the quaternion of a rotation vector (tiny
         * and near-pi angles). */
        rot_quat p;
        if (i % 2) {
            p = t_rng_quat(&r);
        } else {
            rot_vec3 v = random_rotvec(&r, i / 2);
            rot_quat_from_rotvec(&v, &p);
        }
        ld lp[4] = {(ld)p.x, (ld)p.y, (ld)p.z, (ld)p.w};
        l_qnormalize(lp);
        if (lp[3] < 0)
            for (int k = 0; k < 4; k++)
                lp[k] = -lp[k];
        ld vn = sqrtl(lp[0] * lp[0] + lp[1] * lp[1] + lp[2] * lp[2]);
        rot_vec3 axis;
        double angle;
        ck_assert_int_eq(rot_quat_to_axis_angle(&p, &axis, &angle), ROT_OK);
        if (vn > 0) {
            ld lax[3] = {lp[0] / vn, lp[1] / vn, lp[2] / vn};
            double axd[3] = {axis.x, axis.y, axis.z};
            e_ta_ax = fmax(e_ta_ax, err_vec(axd, lax, 3));
            e_ta_ang = fmax(e_ta_ang, err_scalar(angle, 2 * atan2l(vn, lp[3])));
        } else {
            ck_assert(angle == 0.0);
        }

        /* inverse and norm at scales 1e-300 .. 1e300, components of mixed
         * sizes. */
        double s = random_scale(&r);
        rot_quat g = {t_rng_normal(&r) * s, t_rng_normal(&r) * s, t_rng_normal(&r) * s,
                      t_rng_normal(&r) * s};
        ld lg[4] = {(ld)g.x, (ld)g.y, (ld)g.z, (ld)g.w};
        ld n2 = lg[0] * lg[0] + lg[1] * lg[1] + lg[2] * lg[2] + lg[3] * lg[3];
        ld li[4] = {-lg[0] / n2, -lg[1] / n2, -lg[2] / n2, lg[3] / n2};
        rot_quat gi;
        ck_assert_int_eq(rot_quat_inverse(&g, &gi), ROT_OK);
        double gid[4] = {gi.x, gi.y, gi.z, gi.w};
        e_inv = fmax(e_inv, err_vec(gid, li, 4));
        e_norm = fmax(e_norm, err_scalar(rot_quat_norm(&g), sqrtl(n2)));
        rot_quat gu;
        ck_assert_int_eq(rot_quat_normalize(&g, &gu), ROT_OK);
        ld lu[4] = {lg[0], lg[1], lg[2], lg[3]};
        l_qnormalize(lu);
        double gud[4] = {gu.x, gu.y, gu.z, gu.w};
        e_nz = fmax(e_nz, err_vec(gud, lu, 4));
    }
    acc_row rows[] = {
        {"rot_quat_from_axis_angle", e_fa, 2.0},
        {"rot_quat_to_axis_angle (angle)", e_ta_ang, 2.5},
        {"rot_quat_to_axis_angle (axis)", e_ta_ax, 2.0},
        {"rot_quat_inverse (scales 1e-300..1e300)", e_inv, 3.5},
        {"rot_quat_norm (scales 1e-300..1e300)", e_norm, 2.0},
        {"rot_quat_normalize (scales 1e-300..1e300)", e_nz, 2.0},
    };
    report_all(rows, (int)(sizeof rows / sizeof rows[0]));
}
END_TEST

/* ---- SO(3) exp, hat, vee ------------------------------------------------ */

START_TEST(sweep_so3_exp_hat_vee)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return;
    t_rng r = {7};
    double e_exp = 0, e_hat = 0, e_vh = 0, e_vee = 0;
    for (int i = 0; i < N_CASES; i++) {
        rot_vec3 v = random_rotvec(&r, i);
        /* Rodrigues in long double: I + A K + B K^2, A = sinc t,
         * B = (1 - cos t)/t^2 = sinc(t/2)^2 / 2 (no cancellation). */
        ld p[3] = {(ld)v.x, (ld)v.y, (ld)v.z};
        ld t = sqrtl(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        ld A = l_sinc(t), s = l_sinc(t / 2), B = s * s / 2;
        ld K[9] = {0, -p[2], p[1], p[2], 0, -p[0], -p[1], p[0], 0}, R[9];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                ld k2 = p[a] * p[b] - (a == b ? t * t : 0);
                R[a * 3 + b] = (a == b ? 1 : 0) + A * K[a * 3 + b] + B * k2;
            }
        rot_mat3 m;
        rot_so3_exp(&v, &m);
        e_exp = fmax(e_exp, err_mat(&m.m[0][0], R));

        /* hat is exact; vee(hat(v)) == v exactly. */
        rot_mat3 h;
        rot_so3_hat(&v, &h);
        double hk[9] = {0, -v.z, v.y, v.z, 0, -v.x, -v.y, v.x, 0};
        for (int k = 0; k < 9; k++)
            e_hat = fmax(e_hat, t_ulps((&h.m[0][0])[k], hk[k]));
        rot_vec3 back;
        rot_so3_vee(&h, &back);
        e_vh = fmax(e_vh, fmax(t_ulps(back.x, v.x), fmax(t_ulps(back.y, v.y), t_ulps(back.z, v.z))));

        /* vee of a general matrix: one rounded subtraction and an exact
         * halving, so each component is correctly rounded (<= 0.5 ulp). */
        rot_mat3 g;
        for (int k = 0; k < 9; k++)
            (&g.m[0][0])[k] = t_rng_normal(&r);
        rot_vec3 w;
        rot_so3_vee(&g, &w);
        ld lw[3] = {((ld)g.m[2][1] - (ld)g.m[1][2]) / 2, ((ld)g.m[0][2] - (ld)g.m[2][0]) / 2,
                    ((ld)g.m[1][0] - (ld)g.m[0][1]) / 2};
        e_vee = fmax(e_vee, fmax(err_scalar(w.x, lw[0]),
                                 fmax(err_scalar(w.y, lw[1]), err_scalar(w.z, lw[2]))));
    }
    acc_row rows[] = {
        {"rot_so3_exp", e_exp, 3.0},
        {"rot_so3_hat (exact)", e_hat, 0.0},
        {"rot_so3_vee of hat (exact)", e_vh, 0.0},
        {"rot_so3_vee (general m, componentwise)", e_vee, 0.5},
    };
    report_all(rows, (int)(sizeof rows / sizeof rows[0]));
}
END_TEST

/* ---- SVD and the nearest rotation ---------------------------------------- */

/* Singular values of a (row-major) in long double by one-sided Jacobi
 * (Hestenes): rotate column pairs until all are orthogonal to long-double
 * rounding; the singular values are then the column norms, sorted down. */
static void l_svd_values(const ld a0[9], ld sv[3])
{
    ld a[9];
    memcpy(a, a0, sizeof a);
    for (int sweep = 0; sweep < 60; sweep++) {
        int rotated = 0;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                ld al = 0, be = 0, ga = 0;
                for (int k = 0; k < 3; k++) {
                    al += a[k * 3 + p] * a[k * 3 + p];
                    be += a[k * 3 + q] * a[k * 3 + q];
                    ga += a[k * 3 + p] * a[k * 3 + q];
                }
                if (fabsl(ga) <= 4 * LDBL_EPSILON * sqrtl(al * be))
                    continue;
                rotated = 1;
                ld zeta = (be - al) / (2 * ga);
                ld tn = (zeta >= 0 ? 1 : -1) / (fabsl(zeta) + sqrtl(1 + zeta * zeta));
                ld c = 1 / sqrtl(1 + tn * tn), s = c * tn;
                for (int k = 0; k < 3; k++) {
                    ld x = a[k * 3 + p], y = a[k * 3 + q];
                    a[k * 3 + p] = c * x - s * y;
                    a[k * 3 + q] = s * x + c * y;
                }
            }
        if (!rotated)
            break;
    }
    for (int c = 0; c < 3; c++)
        sv[c] = sqrtl(a[c] * a[c] + a[3 + c] * a[3 + c] + a[6 + c] * a[6 + c]);
    for (int i = 0; i < 2; i++) /* sort descending */
        for (int j = 0; j < 2 - i; j++)
            if (sv[j] < sv[j + 1]) {
                ld tmp = sv[j];
                sv[j] = sv[j + 1];
                sv[j + 1] = tmp;
            }
}

static ld l_det3(const ld m[9])
{
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
           m[2] * (m[3] * m[7] - m[4] * m[6]);
}

/* Orthogonal polar factor of m (det > 0) by Newton's iteration
 * X <- (X + X^-T)/2, run in long double until a step changes no entry by
 * more than 1e-18 (quadratic convergence: the error is then far below
 * long-double rounding), plus one more step. */
static void l_polar(const ld m[9], ld x[9])
{
    memcpy(x, m, 9 * sizeof *x);
    int done = 0;
    for (int it = 0; it < 100 && done < 2; it++) {
        ld d = l_det3(x), c[9]; /* c = cofactor matrix = det * X^-T */
        c[0] = x[4] * x[8] - x[5] * x[7]; c[1] = x[5] * x[6] - x[3] * x[8];
        c[2] = x[3] * x[7] - x[4] * x[6]; c[3] = x[2] * x[7] - x[1] * x[8];
        c[4] = x[0] * x[8] - x[2] * x[6]; c[5] = x[1] * x[6] - x[0] * x[7];
        c[6] = x[1] * x[5] - x[2] * x[4]; c[7] = x[2] * x[3] - x[0] * x[5];
        c[8] = x[0] * x[4] - x[1] * x[3];
        ld step = 0;
        for (int k = 0; k < 9; k++) {
            ld nx = (x[k] + c[k] / d) / 2;
            step = fmaxl(step, fabsl(nx - x[k]));
            x[k] = nx;
        }
        if (step < 1e-18L || done)
            done++;
    }
}

START_TEST(sweep_svd_nearest_rotation)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return;
    t_rng r = {8};
    double e_sv = 0, e_nr = 0;
    for (int i = 0; i < N_CASES; i++) {
        /* SVD: Gaussian matrices at scales 1e-100 .. 1e100, kept when the
         * reference condition number s1/s3 is at most 1e3. */
        rot_mat3 a;
        ld la[9], sv[3];
        double sc = exp(log(10.0) * (200 * t_rng_uniform(&r) - 100));
        do {
            for (int k = 0; k < 9; k++) {
                (&a.m[0][0])[k] = t_rng_normal(&r) * sc;
                la[k] = (ld)(&a.m[0][0])[k];
            }
            l_svd_values(la, sv);
        } while (!(sv[2] * 1e3L >= sv[0]));
        rot_vec3 s;
        ck_assert_int_eq(rot_mat3_svd(&a, NULL, &s, NULL), ROT_OK);
        ld es = fmaxl(fabsl((ld)s.x - sv[0]),
                      fmaxl(fabsl((ld)s.y - sv[1]), fabsl((ld)s.z - sv[2])));
        e_sv = fmax(e_sv, (double)(es / sv[0]) / DBL_EPSILON);

        /* nearest rotation of R + E, E uniform in [-e, e] entrywise with e
         * log-uniform in [1e-3, 1e-1] (||E||_2 <= 0.3: det > 0, singular
         * values in [0.7, 1.3]). */
        rot_quat q = t_rng_quat(&r);
        ld lq[4] = {(ld)q.x, (ld)q.y, (ld)q.z, (ld)q.w}, lr[9];
        l_mat(lq, lr);
        double e = exp(log(1e-3) + (log(1e-1) - log(1e-3)) * t_rng_uniform(&r));
        rot_mat3 m;
        ld lm[9], lp[9];
        for (int k = 0; k < 9; k++) {
            (&m.m[0][0])[k] = (double)lr[k] + e * (2 * t_rng_uniform(&r) - 1);
            lm[k] = (ld)(&m.m[0][0])[k];
        }
        ck_assert(l_det3(lm) > 0);
        l_polar(lm, lp);
        rot_mat3 o;
        ck_assert_int_eq(rot_mat3_nearest_rotation(&m, &o), ROT_OK);
        e_nr = fmax(e_nr, err_mat(&o.m[0][0], lp));
    }
    acc_row rows[] = {
        {"rot_mat3_svd (values, eps rel. to s1)", e_sv, 5.0},
        {"rot_mat3_nearest_rotation", e_nr, 4.5},
    };
    report_all(rows, (int)(sizeof rows / sizeof rows[0]));
}
END_TEST

/* ---- SLERP ----------------------------------------------------------------- */

START_TEST(sweep_slerp)
{
    if (LDBL_MANT_DIG <= DBL_MANT_DIG)
        return;
    t_rng r = {9};
    double e_sl = 0;
    for (int i = 0; i < N_CASES; i++) {
        /* b = a Exp(d): relative rotation angles from 1e-12 to pi - 1e-12
         * and past pi up to 3.5 (where the shortest path flips b). */
        rot_quat a = t_rng_quat(&r), dq, b;
        rot_vec3 d = random_rotvec(&r, i);
        rot_quat_from_rotvec(&d, &dq);
        rot_quat_mul(&a, &dq, &b);
        double t = t_rng_uniform(&r);
        if (i % 50 == 0)
            t = 0.0;
        else if (i % 50 == 1)
            t = 1.0;
        /* reference: a exp(t log(a^* b)) in long double on the normalised
         * double inputs, with b -> -b when a.b < 0. */
        ld la[4] = {(ld)a.x, (ld)a.y, (ld)a.z, (ld)a.w}, lb[4] = {(ld)b.x, (ld)b.y, (ld)b.z, (ld)b.w};
        l_qnormalize(la);
        l_qnormalize(lb);
        if (la[0] * lb[0] + la[1] * lb[1] + la[2] * lb[2] + la[3] * lb[3] < 0)
            for (int k = 0; k < 4; k++)
                lb[k] = -lb[k];
        ld ac[4] = {-la[0], -la[1], -la[2], la[3]}, rel[4], ex[4], ref[4];
        l_qmul(ac, lb, rel);
        ld vn = sqrtl(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]);
        ld half = atan2l(vn, rel[3]); /* half the rotation angle, >= 0 */
        if (vn > 0) {
            ld f = sinl((ld)t * half) / vn;
            ex[0] = rel[0] * f; ex[1] = rel[1] * f; ex[2] = rel[2] * f;
        } else {
            ex[0] = ex[1] = ex[2] = 0;
        }
        ex[3] = cosl((ld)t * half);
        l_qmul(la, ex, ref);
        rot_quat o;
        rot_slerp(&a, &b, t, &o);
        double od[4] = {o.x, o.y, o.z, o.w};
        e_sl = fmax(e_sl, err_vec(od, ref, 4));
    }
    acc_row rows[] = {
        {"rot_slerp (t in [0, 1])", e_sl, 2.0},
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
    tcase_add_test(tc, sweep_euler);
    tcase_add_test(tc, sweep_axis_angle_inverse_norm);
    tcase_add_test(tc, sweep_so3_exp_hat_vee);
    tcase_add_test(tc, sweep_svd_nearest_rotation);
    tcase_add_test(tc, sweep_slerp);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return t_run_suite(accuracy_suite());
}
