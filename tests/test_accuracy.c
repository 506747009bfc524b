/*
 * test_accuracy.c -- randomised accuracy sweep of the core (fixed seed).
 *
 * For each core function, 10^5 random cases (angles log-uniform over
 * [1e-12, pi] mixed with uniform ones, plus the exact edges) are compared
 * with an independent reference computed in double-double arithmetic
 * (tests/testutil_ext.h: about 106 significand bits on every platform, 53
 * more than double; it does not depend on long double), written from the
 * closed forms, with dd Taylor series where the closed form cancels. The
 * dd functions themselves are checked against mpmath values (test
 * dd_reference). The maximum error is reported in ulps and checked against
 * the bound the header states for the function; every sweep also fails if
 * a row evaluated no case, or if an error is NaN.
 *
 * Error measure for vector/matrix outputs: max_i |out_i - ref_i| divided by
 * the ulp of the largest |ref_j| (an error "relative to the output's size").
 * For scalars: plain ulps of the reference. Quaternion outputs whose sign
 * the header leaves open are compared up to sign. Exceptions, named in the
 * rows: rot_quat_distance (absolute, eps radians); rot_quat_to_euler (the
 * returned angles composed in dd against the unit q, in eps, plus the
 * angles against the ones q was made from, absolute, eps radians);
 * rot_mat3_svd (singular values, absolute error over s1, in eps).
 *
 * References written here, independent of src/: quaternion products of
 * the elementary rotations (Euler), Rodrigues' formula (so3_exp), Newton's
 * polar iteration X <- (X + X^-T)/2 (nearest rotation), one-sided Jacobi
 * (singular values) and a exp(t log(a^* b)) (slerp), all in double-double.
 * Inputs at extreme scales (1e-300 .. 1e300) are rescaled by an exact power
 * of two before the reference squares them, since dd has double's range.
 */
#include <float.h>

#include "testutil.h"
#include "testutil_case.h"
#include "testutil_ext.h"

#define N_CASES 100000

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

/* |got - ref|, the difference formed in dd (exact up to dd rounding). */
static double absdiff(double got, dd ref)
{
    return fabs(dd_to_d(dd_sub(dd_d(got), ref)));
}

static double err_scalar(double got, dd ref)
{
    return absdiff(got, ref) / ulp_of(dd_to_d(ref));
}

/* Euclidean norm of a dd vector as a double, rescaled by a power of two
 * so that no square overflows or underflows. */
static double norm_of(const dd *v, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(v[i].hi));
    if (m == 0)
        return 0.0;
    int e = ilogb(m);
    dd s = dd_d(0.0);
    for (int i = 0; i < n; i++)
        s = dd_add(s, dd_sqr(dd_ldexp(v[i], -e)));
    return ldexp(dd_to_d(dd_sqrt(s)), e);
}

/* Normwise error of a vector: max_i |got_i - ref_i| in ulps of |ref|_2. */
static double err_vec(const double *got, const dd *ref, int n)
{
    double e = 0;
    for (int i = 0; i < n; i++) {
        double d = absdiff(got[i], ref[i]);
        e = d > e || isnan(d) ? d : e;
    }
    double nrm = norm_of(ref, n);
    if (nrm == 0)
        return e == 0 ? 0.0 : (double)INFINITY;
    return e / ulp_of(nrm);
}

/* Error of a 3x3 matrix whose rows have norm about 1 (rotations and the
 * Jacobians near them): max entry error in ulps of 1. */
static double err_mat(const double *got, const dd *ref)
{
    double e = 0;
    for (int i = 0; i < 9; i++) {
        double d = absdiff(got[i], ref[i]);
        e = d > e || isnan(d) ? d : e;
    }
    return e / ulp_of(1.0);
}

/* ---- double-double references ----------------------------------------- */

static dd dv(double x)
{
    return dd_d(x);
}

static dd half_of(dd x)
{
    return dd_ldexp(x, -1);
}

static dd sum_sq(const dd *v, int n)
{
    dd s = dd_d(0.0);
    for (int i = 0; i < n; i++)
        s = dd_add(s, dd_sqr(v[i]));
    return s;
}

/* sin(x)/x (1 at 0): dd sin is relative-accurate at every size of x. */
static dd r_sinc(dd x)
{
    if (x.hi == 0.0)
        return dd_d(1.0);
    return dd_div(dd_sin(x), x);
}

/* (t - sin t)/t^3 */
static dd r_coef_c(dd t)
{
    t = dd_abs(t);
    dd t2 = dd_sqr(t);
    if (t.hi < 1.0) { /* sum (-1)^k t^2k/(2k+3)!, 20 terms */
        dd s = dd_d(0.0), term = dd_divd(dd_d(1.0), 6.0);
        for (int k = 0; k < 20; k++) {
            s = dd_add(s, term);
            term = dd_divd(dd_mul(term, dd_neg(t2)), (double)(2 * k + 4) * (double)(2 * k + 5));
        }
        return s;
    }
    return dd_div(dd_sub(t, dd_sin(t)), dd_mul(t2, t));
}

/* (1 - (t/2) cot(t/2))/t^2 */
static dd r_coef_d(dd t)
{
    t = dd_abs(t);
    dd t2 = dd_sqr(t);
    if (t.hi < 1.0) {
        /* (t/2) cot(t/2) = a/(2b) with a = sin(t)/t = sum (-t2)^k/(2k+1)!
         * and b = (1 - cos t)/t^2 = sum (-t2)^k/(2k+2)!, so
         * 1 - a/(2b) = (2b - a)/(2b); 2b - a = sum (2/(2k+2)! - 1/(2k+1)!)
         * (-t2)^k is summed directly to avoid the cancellation. */
        dd b = dd_d(0.0), tb = dd_d(0.5);
        for (int k = 0; k < 20; k++) {
            b = dd_add(b, tb);
            tb = dd_divd(dd_mul(tb, dd_neg(t2)), (double)(2 * k + 3) * (double)(2 * k + 4));
        }
        dd num = dd_d(0.0), fk1 = dd_d(1.0), pw = dd_d(1.0); /* fk1 = 1/(2k+1)! */
        for (int k = 0; k < 20; k++) {
            dd f2 = dd_divd(fk1, (double)(2 * k + 2)); /* 1/(2k+2)! */
            num = dd_add(num, dd_mul(dd_sub(dd_ldexp(f2, 1), fk1), pw));
            fk1 = dd_divd(f2, (double)(2 * k + 3));
            pw = dd_mul(pw, dd_neg(t2));
        }
        return dd_div(dd_div(num, dd_ldexp(b, 1)), t2);
    }
    dd h = half_of(t), s, c;
    dd_sincos(h, &s, &c);
    return dd_div(dd_sub(dd_d(1.0), dd_div(dd_mul(h, c), s)), t2);
}

static void r_exp(const dd v[3], dd q[4])
{
    dd th = dd_sqrt(sum_sq(v, 3));
    dd k = half_of(r_sinc(half_of(th)));
    for (int i = 0; i < 3; i++)
        q[i] = dd_mul(v[i], k);
    q[3] = dd_cos(half_of(th));
}

/* Rotation matrix (row-major) of q, normalised first. */
static void r_mat(const dd q0[4], dd m[9])
{
    dd n = dd_sqrt(sum_sq(q0, 4));
    dd x = dd_div(q0[0], n), y = dd_div(q0[1], n), z = dd_div(q0[2], n), w = dd_div(q0[3], n);
    dd one = dd_d(1.0);
#define TWO(e) dd_ldexp((e), 1)
    m[0] = dd_sub(one, TWO(dd_add(dd_sqr(y), dd_sqr(z))));
    m[1] = TWO(dd_sub(dd_mul(x, y), dd_mul(w, z)));
    m[2] = TWO(dd_add(dd_mul(x, z), dd_mul(w, y)));
    m[3] = TWO(dd_add(dd_mul(x, y), dd_mul(w, z)));
    m[4] = dd_sub(one, TWO(dd_add(dd_sqr(x), dd_sqr(z))));
    m[5] = TWO(dd_sub(dd_mul(y, z), dd_mul(w, x)));
    m[6] = TWO(dd_sub(dd_mul(x, z), dd_mul(w, y)));
    m[7] = TWO(dd_add(dd_mul(y, z), dd_mul(w, x)));
    m[8] = dd_sub(one, TWO(dd_add(dd_sqr(x), dd_sqr(y))));
#undef TWO
}

/* Hamilton product in dd, scalar last. */
static void r_qmul(const dd a[4], const dd b[4], dd out[4])
{
    dd r[4];
    r[0] = dd_sub(dd_add(dd_add(dd_mul(a[3], b[0]), dd_mul(a[0], b[3])), dd_mul(a[1], b[2])),
                  dd_mul(a[2], b[1]));
    r[1] = dd_add(dd_add(dd_sub(dd_mul(a[3], b[1]), dd_mul(a[0], b[2])), dd_mul(a[1], b[3])),
                  dd_mul(a[2], b[0]));
    r[2] = dd_add(dd_sub(dd_add(dd_mul(a[3], b[2]), dd_mul(a[0], b[1])), dd_mul(a[1], b[0])),
                  dd_mul(a[2], b[3]));
    r[3] = dd_sub(dd_sub(dd_sub(dd_mul(a[3], b[3]), dd_mul(a[0], b[0])), dd_mul(a[1], b[1])),
                  dd_mul(a[2], b[2]));
    memcpy(out, r, sizeof r);
}

static void r_qnormalize(dd q[4])
{
    dd n = dd_sqrt(sum_sq(q, 4));
    for (int k = 0; k < 4; k++)
        q[k] = dd_div(q[k], n);
}

static void r_quat_of(rot_quat q, dd out[4])
{
    out[0] = dv(q.x);
    out[1] = dv(q.y);
    out[2] = dv(q.z);
    out[3] = dv(q.w);
}

/* Normwise error of a quaternion against ref, up to the sign of ref (q and
 * -q are the same rotation), in ulps of |ref|. */
static double err_quat_pm(const double got[4], const dd ref[4])
{
    dd neg[4] = {dd_neg(ref[0]), dd_neg(ref[1]), dd_neg(ref[2]), dd_neg(ref[3])};
    return fmin(err_vec(got, ref, 4), err_vec(got, neg, 4));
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

/* ---- the largest error of a row, and the cases it saw --------------------- */

typedef struct acc_stat { double err; long n; } acc_stat;

/* Record one case's error; a NaN error sticks (and then fails the bound). */
static void acc_add(acc_stat *s, double e)
{
    if (!(e <= s->err) && !isnan(s->err))
        s->err = e;
    s->n++;
}

/* Print every figure first, then fail on the first row over its bound or
 * with no case evaluated, so a failing run still shows the whole table. */
typedef struct acc_row { const char *name; const acc_stat *st; double bound; } acc_row;

static void report_all(const acc_row *rows, int n)
{
    for (int i = 0; i < n; i++)
        printf("accuracy: %-44s max %7.3f ulp (bound %4.1f) over %ld cases\n", rows[i].name,
               rows[i].st->err, rows[i].bound, rows[i].st->n);
    fflush(stdout);
    for (int i = 0; i < n; i++) {
        ck_assert_msg(rows[i].st->n > 0, "%s: no case evaluated", rows[i].name);
        ck_assert_msg(rows[i].st->err <= rows[i].bound, "%s: %.3f ulp exceeds the bound %.1f",
                      rows[i].name, rows[i].st->err, rows[i].bound);
    }
}

#define N_ROWS(rows) ((int)(sizeof(rows) / sizeof((rows)[0])))

/* ---- the reference arithmetic itself ----------------------------------------- */

/* dd results against mpmath (300-bit) values split into two doubles
 * (python3: mpmath.mp.prec = 300; hi = float(v); lo = float(v - hi)). The
 * reference must be within 2^-100 of each, relatively: 47 bits more than
 * the double results the sweeps measure. sin at the double nearest pi
 * checks the triple-double argument reduction. */
START_TEST(test_dd_reference)
{
    struct { const char *what; dd got; double hi, lo; } c[] = {
        {"sin(1)", dd_sin(dv(1.0)), 0x1.aed548f090ceep-1, 0x1.06374f484e288p-59},
        {"cos(1)", dd_cos(dv(1.0)), 0x1.14a280fb5068cp-1, -0x1.b71edcc9344bcp-55},
        {"sin(double pi)", dd_sin(dv(0x1.921fb54442d18p+1)), 0x1.1a62633145c07p-53,
         -0x1.f1976b7ed8fbdp-109},
        {"cos(10)", dd_cos(dv(10.0)), -0x1.ad9ac890c6b1fp-1, -0x1.04f7e2a0b9995p-56},
        {"sin(-20/3)", dd_sin(dv(-20.0 / 3)), -0x1.7f21800c3f05bp-2, 0x1.724937ae7b1ccp-56},
        {"sin(1e-12)", dd_sin(dv(1e-12)), 0x1.19799812dea11p-40, -0x1.c5b5b6ee6e898p-123},
        {"cos(double pi/4)", dd_cos(dv(0.7853981633974483)), 0x1.6a09e667f3bcdp-1,
         -0x1.ec4c7696139d5p-56},
        {"atan2(1, 3)", dd_atan2(dv(1.0), dv(3.0)), 0x1.4978fa3269ee1p-2, 0x1.2419a87f2a458p-57},
        {"atan2(1e-12, 1)", dd_atan2(dv(1e-12), dv(1.0)), 0x1.19799812dea11p-40,
         -0x1.c5b5b6ee6e898p-122},
        {"atan2(1e-3, -1)", dd_atan2(dv(1e-3), dv(-1.0)), 0x1.91fef0a9542ebp+1,
         -0x1.f0611f286973ap-53},
        {"sqrt(2)", dd_sqrt(dv(2.0)), 0x1.6a09e667f3bcdp+0, -0x1.bdd3413b26456p-54},
        {"sqrt(3e-5)", dd_sqrt(dv(3e-5)), 0x1.66f498b7b8ad0p-8, -0x1.c25e5f1303fc4p-64},
        {"pi", dd_pi(), 0x1.921fb54442d18p+1, 0x1.1a62633145c07p-53},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        dd d = dd_sub(c[i].got, dd_make(c[i].hi, c[i].lo));
        double rel = fabs(dd_to_d(d)) / fabs(c[i].hi);
        ck_assert_msg(rel <= 0x1p-100, "dd %s: relative error %g", c[i].what, rel);
    }
    /* closed forms: (1/3) 3 = 1, sqrt(x)^2 = x, atan2(1, 1) = pi/4 */
    dd third = dd_div(dv(1.0), dv(3.0));
    ck_assert(fabs(dd_to_d(dd_sub(dd_muld(third, 3.0), dv(1.0)))) <= 0x1p-104);
    dd r = dd_sqrt(dv(0.3));
    ck_assert(fabs(dd_to_d(dd_sub(dd_sqr(r), dv(0.3)))) <= 0x1p-104);
    dd q = dd_atan2(dv(1.0), dv(1.0));
    ck_assert(fabs(dd_to_d(dd_sub(dd_ldexp(q, 2), dd_pi()))) <= 0x1p-102);
}
END_TEST

/* ---- the sweeps -------------------------------------------------------- */

/* The dd rotation vector of a unit dd quaternion (w >= 0 made first):
 * 2 atan2(|v|, w) v/|v|, or 2 v / w at |v| = 0. */
static void r_log(const dd q0[4], dd out[3])
{
    dd q[4];
    memcpy(q, q0, sizeof q);
    if (dd_lt(q[3], dv(0.0)))
        for (int k = 0; k < 4; k++)
            q[k] = dd_neg(q[k]);
    dd vn = dd_sqrt(sum_sq(q, 3));
    dd th = dd_ldexp(dd_atan2(vn, q[3]), 1);
    dd f = vn.hi > 0 ? dd_div(th, vn) : dd_div(dv(2.0), q[3]);
    for (int k = 0; k < 3; k++)
        out[k] = dd_mul(q[k], f);
}

START_TEST(sweep_exp_log)
{
    t_rng r = {1};
    acc_stat e_exp = {0, 0}, e_log = {0, 0}, e_mat = {0, 0}, e_so3log = {0, 0},
             e_frommat = {0, 0};
    for (int i = 0; i < N_CASES; i++) {
        rot_vec3 v = random_rotvec(&r, i);
        dd lv[3] = {dv(v.x), dv(v.y), dv(v.z)}, lq[4], lm[9];
        r_exp(lv, lq);
        rot_quat q;
        rot_quat_from_rotvec(&v, &q);
        double qd[4] = {q.x, q.y, q.z, q.w};
        acc_add(&e_exp, err_vec(qd, lq, 4));

        /* Log of the correctly rounded quaternion of v: reference is the
         * dd log of that same double quaternion. */
        dd qq[4], lr[3];
        r_quat_of(q, qq);
        r_log(qq, lr);
        rot_vec3 back;
        rot_quat_to_rotvec(&q, &back);
        double bd[3] = {back.x, back.y, back.z};
        acc_add(&e_log, err_vec(bd, lr, 3));

        rot_mat3 m;
        rot_quat_to_mat3(&q, &m);
        r_mat(qq, lm);
        acc_add(&e_mat, err_mat(&m.m[0][0], lm));

        /* so3_log and from_mat3 of the double matrix m: reference from the
         * dd quaternion of the same matrix (Shepperd in dd). */
        dd a[9];
        for (int k = 0; k < 9; k++)
            a[k] = dv((&m.m[0][0])[k]);
        dd tr = dd_add(dd_add(a[0], a[4]), a[8]), rq[4], one = dv(1.0);
        if (!dd_lt(tr, a[0]) && !dd_lt(tr, a[4]) && !dd_lt(tr, a[8])) {
            dd s = dd_sqrt(dd_add(one, tr)), s2 = dd_ldexp(s, 1);
            rq[3] = half_of(s);
            rq[0] = dd_div(dd_sub(a[7], a[5]), s2);
            rq[1] = dd_div(dd_sub(a[2], a[6]), s2);
            rq[2] = dd_div(dd_sub(a[3], a[1]), s2);
        } else if (!dd_lt(a[0], a[4]) && !dd_lt(a[0], a[8])) {
            dd s = dd_sqrt(dd_sub(dd_sub(dd_add(one, a[0]), a[4]), a[8])), s2 = dd_ldexp(s, 1);
            rq[0] = half_of(s);
            rq[1] = dd_div(dd_add(a[1], a[3]), s2);
            rq[2] = dd_div(dd_add(a[2], a[6]), s2);
            rq[3] = dd_div(dd_sub(a[7], a[5]), s2);
        } else if (!dd_lt(a[4], a[8])) {
            dd s = dd_sqrt(dd_sub(dd_add(dd_sub(one, a[0]), a[4]), a[8])), s2 = dd_ldexp(s, 1);
            rq[1] = half_of(s);
            rq[0] = dd_div(dd_add(a[1], a[3]), s2);
            rq[2] = dd_div(dd_add(a[5], a[7]), s2);
            rq[3] = dd_div(dd_sub(a[2], a[6]), s2);
        } else {
            dd s = dd_sqrt(dd_add(dd_sub(dd_sub(one, a[0]), a[4]), a[8])), s2 = dd_ldexp(s, 1);
            rq[2] = half_of(s);
            rq[0] = dd_div(dd_add(a[2], a[6]), s2);
            rq[1] = dd_div(dd_add(a[5], a[7]), s2);
            rq[3] = dd_div(dd_sub(a[3], a[1]), s2);
        }
        if (dd_lt(rq[3], dv(0.0)))
            for (int k = 0; k < 4; k++)
                rq[k] = dd_neg(rq[k]);
        r_qnormalize(rq);
        rot_quat qm;
        ck_assert_int_eq(rot_quat_from_mat3(&m, &qm), ROT_OK);
        double qmd[4] = {qm.x, qm.y, qm.z, qm.w};
        acc_add(&e_frommat, err_vec(qmd, rq, 4));
        dd rl[3];
        r_log(rq, rl);
        rot_vec3 lg;
        ck_assert_int_eq(rot_so3_log(&m, &lg), ROT_OK);
        double lgd[3] = {lg.x, lg.y, lg.z};
        acc_add(&e_so3log, err_vec(lgd, rl, 3));
    }
    acc_row rows[] = {
        {"rot_quat_from_rotvec", &e_exp, 2.0},
        {"rot_quat_to_rotvec", &e_log, 3.0},
        {"rot_quat_to_mat3", &e_mat, 2.5},
        {"rot_quat_from_mat3", &e_frommat, 2.5},
        {"rot_so3_log", &e_so3log, 5.0},
    };
    report_all(rows, N_ROWS(rows));
}
END_TEST

START_TEST(sweep_coefficients)
{
    t_rng r = {2};
    acc_stat ea = {0, 0}, eb = {0, 0}, ec = {0, 0}, ed = {0, 0};
    for (int i = 0; i < N_CASES; i++) {
        double t = random_angle(&r, i);
        dd lt = dv(t);
        acc_add(&ea, err_scalar(rot_so3_coef_a(t), r_sinc(lt)));
        dd s = r_sinc(half_of(lt));
        acc_add(&eb, err_scalar(rot_so3_coef_b(t), half_of(dd_sqr(s))));
        acc_add(&ec, err_scalar(rot_so3_coef_c(t), r_coef_c(lt)));
        acc_add(&ed, err_scalar(rot_so3_coef_d(t), r_coef_d(lt)));
    }
    acc_row rows[] = {
        {"rot_so3_coef_a", &ea, 2.0},
        {"rot_so3_coef_b", &eb, 4.0},
        {"rot_so3_coef_c", &ec, 3.0},
        {"rot_so3_coef_d", &ed, 3.0},
    };
    report_all(rows, N_ROWS(rows));
}
END_TEST

/* [p]x (row-major) and [p]x^2 = p p^T - |p|^2 I in dd. */
static void r_hat2(const dd p[3], dd K[9], dd K2[9])
{
    dd z = dv(0.0), t2 = sum_sq(p, 3);
    dd k[9] = {z, dd_neg(p[2]), p[1], p[2], z, dd_neg(p[0]), dd_neg(p[1]), p[0], z};
    memcpy(K, k, sizeof k);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            K2[a * 3 + b] = dd_mul(p[a], p[b]);
            if (a == b)
                K2[a * 3 + b] = dd_sub(K2[a * 3 + b], t2);
        }
}

START_TEST(sweep_jacobians)
{
    t_rng r = {3};
    acc_stat er = {0, 0}, el = {0, 0}, eri = {0, 0}, eli = {0, 0};
    for (int i = 0; i < N_CASES; i++) {
        rot_vec3 v = random_rotvec(&r, i);
        dd p[3] = {dv(v.x), dv(v.y), dv(v.z)};
        dd t = dd_sqrt(sum_sq(p, 3));
        dd s = r_sinc(half_of(t)), B = half_of(dd_sqr(s)), C = r_coef_c(t), D = r_coef_d(t);
        dd K[9], K2[9];
        r_hat2(p, K, K2);
        dd jr[9], jl[9], jri[9], jli[9];
        for (int k = 0; k < 9; k++) {
            dd id = dv((k % 4 == 0) ? 1 : 0);
            dd bk = dd_mul(B, K[k]), ck = dd_mul(C, K2[k]), hk = half_of(K[k]),
               dk = dd_mul(D, K2[k]);
            jr[k] = dd_add(dd_sub(id, bk), ck);
            jl[k] = dd_add(dd_add(id, bk), ck);
            jri[k] = dd_add(dd_add(id, hk), dk);
            jli[k] = dd_add(dd_sub(id, hk), dk);
        }
        rot_mat3 m;
        rot_so3_jacobian_right(&v, &m);
        acc_add(&er, err_vec(&m.m[0][0], jr, 9));
        rot_so3_jacobian_left(&v, &m);
        acc_add(&el, err_vec(&m.m[0][0], jl, 9));
        rot_so3_jacobian_right_inverse(&v, &m);
        acc_add(&eri, err_vec(&m.m[0][0], jri, 9));
        rot_so3_jacobian_left_inverse(&v, &m);
        acc_add(&eli, err_vec(&m.m[0][0], jli, 9));
    }
    acc_row rows[] = {
        {"rot_so3_jacobian_right", &er, 3.0},
        {"rot_so3_jacobian_left", &el, 3.0},
        {"rot_so3_jacobian_right_inverse", &eri, 2.0},
        {"rot_so3_jacobian_left_inverse", &eli, 2.0},
    };
    report_all(rows, N_ROWS(rows));
}
END_TEST

START_TEST(sweep_products_distance)
{
    t_rng r = {4};
    acc_stat em = {0, 0}, erot = {0, 0}, ed = {0, 0}, en = {0, 0};
    for (int i = 0; i < N_CASES; i++) {
        rot_quat a = t_rng_quat(&r), b;
        rot_vec3 d = random_rotvec(&r, i);
        rot_quat dq;
        rot_quat_from_rotvec(&d, &dq);
        rot_quat_mul(&a, &dq, &b); /* b = a * Exp(d): distance |d| */
        dd A[4], Bq[4], D[4], P[4];
        r_quat_of(a, A);
        r_quat_of(b, Bq);
        r_quat_of(dq, D);
        r_qmul(A, D, P);
        double bd[4] = {b.x, b.y, b.z, b.w};
        acc_add(&em, err_vec(bd, P, 4));

        /* distance of the double pair (a, b), in dd */
        dd ua[4], ub[4];
        memcpy(ua, A, sizeof ua);
        memcpy(ub, Bq, sizeof ub);
        r_qnormalize(ua);
        r_qnormalize(ub);
        dd uac[4] = {dd_neg(ua[0]), dd_neg(ua[1]), dd_neg(ua[2]), ua[3]}, rel[4];
        r_qmul(uac, ub, rel);
        dd dist = dd_ldexp(dd_atan2(dd_sqrt(sum_sq(rel, 3)), dd_abs(rel[3])), 1);
        /* a^* b is formed in double, so a small distance carries an
         * absolute (not relative) error of a few eps: measured in units of
         * DBL_EPSILON radians. */
        double got = rot_quat_distance(&a, &b);
        acc_add(&ed, absdiff(got, dist) / DBL_EPSILON);

        rot_vec3 x = random_axis(&r), y;
        rot_quat_rotate(&a, &x, &y);
        dd m[9];
        r_mat(A, m);
        dd lx[3] = {dv(x.x), dv(x.y), dv(x.z)}, ry3[3];
        for (int k = 0; k < 3; k++)
            ry3[k] = dd_add(dd_add(dd_mul(m[3 * k], lx[0]), dd_mul(m[3 * k + 1], lx[1])),
                            dd_mul(m[3 * k + 2], lx[2]));
        double yd[3] = {y.x, y.y, y.z};
        acc_add(&erot, err_vec(yd, ry3, 3));

        rot_quat big = {a.x * 1e200, a.y * 1e200, a.z * 1e200, a.w * 1e200}, un;
        ck_assert_int_eq(rot_quat_normalize(&big, &un), ROT_OK);
        double und[4] = {un.x, un.y, un.z, un.w};
        acc_add(&en, err_vec(und, ua, 4));
    }
    acc_row rows[] = {
        {"rot_quat_mul", &em, 2.5},
        {"rot_quat_rotate", &erot, 5.0},
        {"rot_quat_normalize (scale 1e200)", &en, 2.0},
        {"rot_quat_distance (abs, units of eps rad)", &ed, 4.0},
    };
    report_all(rows, N_ROWS(rows));
}
END_TEST

/* ---- Euler angles ------------------------------------------------------ */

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
static void r_euler(const dd ang[3], int seq, int extrinsic, dd q[4])
{
    dd e[3][4];
    for (int k = 0; k < 3; k++) {
        for (int j = 0; j < 4; j++)
            e[k][j] = dv(0.0);
        dd_sincos(half_of(ang[k]), &e[k][l_seq_axes[seq][k]], &e[k][3]);
    }
    dd t[4];
    if (extrinsic) {
        r_qmul(e[2], e[1], t);
        r_qmul(t, e[0], q);
    } else {
        r_qmul(e[0], e[1], t);
        r_qmul(t, e[2], q);
    }
}

START_TEST(sweep_euler)
{
    t_rng r = {5};
    acc_stat e_from = {0, 0}, e_to = {0, 0}, e_to_fwd = {0, 0};
    double e_from_c[24] = {0}, e_to_c[24] = {0};
    dd pi = dd_pi(), two_pi = dd_ldexp(pi, 1);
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
        dd la[3] = {dv(a[0]), dv(a[1]), dv(a[2])}, lq[4];
        r_euler(la, seq, ext, lq);
        rot_quat q;
        ck_assert_int_eq(rot_quat_from_euler(a, (rot_euler_seq)seq, fr, &q), ROT_OK);
        double qd[4] = {q.x, q.y, q.z, q.w};
        double e = err_quat_pm(qd, lq);
        acc_add(&e_from, e);
        e_from_c[combo] = fmax(e_from_c[combo], e);

        /* to_euler: middle angle at least 0.1 rad from its singular values,
         * q = the dd quaternion rounded to double. Measure: the returned
         * angles composed in dd must give back q (normalised in dd), up to
         * sign, in units of eps. */
        double b[3];
        b[0] = T_PI * (2 * t_rng_uniform(&r) - 1);
        b[2] = T_PI * (2 * t_rng_uniform(&r) - 1);
        b[1] = proper ? 0.1 + (T_PI - 0.2) * t_rng_uniform(&r)
                      : (T_PI / 2 - 0.1) * (2 * t_rng_uniform(&r) - 1);
        dd lb[3] = {dv(b[0]), dv(b[1]), dv(b[2])}, lp[4];
        r_euler(lb, seq, ext, lp);
        rot_quat p = {dd_to_d(lp[0]), dd_to_d(lp[1]), dd_to_d(lp[2]), dd_to_d(lp[3])};
        dd pu[4];
        r_quat_of(p, pu);
        r_qnormalize(pu);
        double out[3];
        int lock = -1;
        ck_assert_int_eq(rot_quat_to_euler(&p, (rot_euler_seq)seq, fr, out, &lock), ROT_OK);
        ck_assert_int_eq(lock, 0);
        ck_assert(out[0] > -T_PI && out[0] <= T_PI && out[2] > -T_PI && out[2] <= T_PI);
        if (proper)
            ck_assert(out[1] >= 0 && out[1] <= T_PI);
        else
            ck_assert(out[1] >= -T_PI / 2 && out[1] <= T_PI / 2);
        dd lo[3] = {dv(out[0]), dv(out[1]), dv(out[2])}, lr[4];
        r_euler(lo, seq, ext, lr);
        dd d1 = dv(0.0), d2 = dv(0.0);
        for (int k = 0; k < 4; k++) {
            d1 = dd_max(d1, dd_abs(dd_sub(lr[k], pu[k])));
            d2 = dd_max(d2, dd_abs(dd_add(lr[k], pu[k])));
        }
        e = dd_to_d(dd_min(d1, d2)) / DBL_EPSILON;
        acc_add(&e_to, e);
        e_to_c[combo] = fmax(e_to_c[combo], e);
        /* Secondary (forward) measure: the angles against the ones q was
         * made from, absolute, in eps radians. It includes the rounding of
         * q to double amplified by the conditioning of the angles (about
         * 1/sin of the middle angle's distance to its singular values, at
         * most 1/sin(0.1) = 10 here), so it is looser than the round trip. */
        double fwd = 0;
        for (int k = 0; k < 3; k++) {
            dd dk = dd_sub(lo[k], lb[k]);
            if (dd_lt(pi, dk))
                dk = dd_sub(dk, two_pi);
            else if (dd_lt(dk, dd_neg(pi)))
                dk = dd_add(dk, two_pi);
            fwd = fmax(fwd, fabs(dd_to_d(dk)) / DBL_EPSILON);
        }
        acc_add(&e_to_fwd, fwd);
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
        {"rot_quat_from_euler (24 conventions)", &e_from, 2.0},
        {"rot_quat_to_euler (round trip, eps)", &e_to, 2.0},
        {"rot_quat_to_euler (angles, abs eps rad)", &e_to_fwd, 7.0},
    };
    report_all(rows, N_ROWS(rows));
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
    t_rng r = {6};
    acc_stat e_fa = {0, 0}, e_ta_ang = {0, 0}, e_ta_ax = {0, 0}, e_inv = {0, 0},
             e_norm = {0, 0}, e_nz = {0, 0};
    long n_identity = 0;
    for (int i = 0; i < N_CASES; i++) {
        /* from_axis_angle: a non-unit axis (length 1e-3 .. 1e3) and any
         * angle; every fourth case past pi, up to 4 pi. */
        rot_vec3 ax = random_axis(&r);
        double sc = exp(log(10.0) * (6 * t_rng_uniform(&r) - 3));
        rot_vec3 axs = {ax.x * sc, ax.y * sc, ax.z * sc};
        double ang = i % 4 == 3 ? 4 * T_PI * (2 * t_rng_uniform(&r) - 1) : random_angle(&r, i);
        dd la[3] = {dv(axs.x), dv(axs.y), dv(axs.z)};
        dd an = dd_sqrt(sum_sq(la, 3)), sh, ch;
        dd_sincos(half_of(dv(ang)), &sh, &ch);
        dd lq[4] = {dd_mul(dd_div(la[0], an), sh), dd_mul(dd_div(la[1], an), sh),
                    dd_mul(dd_div(la[2], an), sh), ch};
        rot_quat q;
        ck_assert_int_eq(rot_quat_from_axis_angle(&axs, ang, &q), ROT_OK);
        double qd[4] = {q.x, q.y, q.z, q.w};
        acc_add(&e_fa, err_quat_pm(qd, lq));

        /* to_axis_angle of a double quaternion: reference from the same
         * double q in dd (normalised, w >= 0). Half the cases are random
         * rotations, half the quaternion of a rotation vector (tiny and
         * near-pi angles). */
        rot_quat p;
        if (i % 2) {
            p = t_rng_quat(&r);
        } else {
            rot_vec3 v = random_rotvec(&r, i / 2);
            rot_quat_from_rotvec(&v, &p);
        }
        dd lp[4];
        r_quat_of(p, lp);
        r_qnormalize(lp);
        if (dd_lt(lp[3], dv(0.0)))
            for (int k = 0; k < 4; k++)
                lp[k] = dd_neg(lp[k]);
        dd vn = dd_sqrt(sum_sq(lp, 3));
        rot_vec3 axis;
        double angle;
        ck_assert_int_eq(rot_quat_to_axis_angle(&p, &axis, &angle), ROT_OK);
        if (vn.hi > 0) {
            dd lax[3] = {dd_div(lp[0], vn), dd_div(lp[1], vn), dd_div(lp[2], vn)};
            double axd[3] = {axis.x, axis.y, axis.z};
            acc_add(&e_ta_ax, err_vec(axd, lax, 3));
            acc_add(&e_ta_ang, err_scalar(angle, dd_ldexp(dd_atan2(vn, lp[3]), 1)));
        } else {
            ck_assert(angle == 0.0);
            n_identity++;
        }

        /* inverse and norm at scales 1e-300 .. 1e300, components of mixed
         * sizes. The reference works on g 2^-e (exact), |g 2^-e| near 1,
         * and scales back: g^-1 = conj(g 2^-e) / |g 2^-e|^2 2^-e. */
        double s = random_scale(&r);
        rot_quat g = {t_rng_normal(&r) * s, t_rng_normal(&r) * s, t_rng_normal(&r) * s,
                      t_rng_normal(&r) * s};
        int ge = ilogb(fmax(fmax(fabs(g.x), fabs(g.y)), fmax(fabs(g.z), fabs(g.w))));
        dd lg[4];
        r_quat_of(g, lg);
        for (int k = 0; k < 4; k++)
            lg[k] = dd_ldexp(lg[k], -ge);
        dd n2 = sum_sq(lg, 4);
        dd li[4] = {dd_ldexp(dd_div(dd_neg(lg[0]), n2), -ge),
                    dd_ldexp(dd_div(dd_neg(lg[1]), n2), -ge),
                    dd_ldexp(dd_div(dd_neg(lg[2]), n2), -ge), dd_ldexp(dd_div(lg[3], n2), -ge)};
        rot_quat gi;
        ck_assert_int_eq(rot_quat_inverse(&g, &gi), ROT_OK);
        double gid[4] = {gi.x, gi.y, gi.z, gi.w};
        acc_add(&e_inv, err_vec(gid, li, 4));
        acc_add(&e_norm, err_scalar(rot_quat_norm(&g), dd_ldexp(dd_sqrt(n2), ge)));
        rot_quat gu;
        ck_assert_int_eq(rot_quat_normalize(&g, &gu), ROT_OK);
        r_qnormalize(lg);
        double gud[4] = {gu.x, gu.y, gu.z, gu.w};
        acc_add(&e_nz, err_vec(gud, lg, 4));
    }
    printf("accuracy: rot_quat_to_axis_angle: %ld identity cases (angle 0 checked)\n",
           n_identity);
    acc_row rows[] = {
        {"rot_quat_from_axis_angle", &e_fa, 2.0},
        {"rot_quat_to_axis_angle (angle)", &e_ta_ang, 2.5},
        {"rot_quat_to_axis_angle (axis)", &e_ta_ax, 2.0},
        {"rot_quat_inverse (scales 1e-300..1e300)", &e_inv, 3.5},
        {"rot_quat_norm (scales 1e-300..1e300)", &e_norm, 2.0},
        {"rot_quat_normalize (scales 1e-300..1e300)", &e_nz, 2.0},
    };
    report_all(rows, N_ROWS(rows));
}
END_TEST

/* ---- SO(3) exp, hat, vee ------------------------------------------------ */

START_TEST(sweep_so3_exp_hat_vee)
{
    t_rng r = {7};
    acc_stat e_exp = {0, 0}, e_hat = {0, 0}, e_vh = {0, 0}, e_vee = {0, 0};
    for (int i = 0; i < N_CASES; i++) {
        rot_vec3 v = random_rotvec(&r, i);
        /* Rodrigues in dd: I + A K + B K^2, A = sinc t,
         * B = (1 - cos t)/t^2 = sinc(t/2)^2 / 2 (no cancellation). */
        dd p[3] = {dv(v.x), dv(v.y), dv(v.z)};
        dd t = dd_sqrt(sum_sq(p, 3));
        dd A = r_sinc(t), s = r_sinc(half_of(t)), B = half_of(dd_sqr(s));
        dd K[9], K2[9], R[9];
        r_hat2(p, K, K2);
        for (int k = 0; k < 9; k++)
            R[k] = dd_add(dd_add(dv(k % 4 == 0 ? 1 : 0), dd_mul(A, K[k])), dd_mul(B, K2[k]));
        rot_mat3 m;
        rot_so3_exp(&v, &m);
        acc_add(&e_exp, err_mat(&m.m[0][0], R));

        /* hat is exact; vee(hat(v)) == v exactly. */
        rot_mat3 h;
        rot_so3_hat(&v, &h);
        double hk[9] = {0, -v.z, v.y, v.z, 0, -v.x, -v.y, v.x, 0}, eh = 0;
        for (int k = 0; k < 9; k++)
            eh = fmax(eh, t_ulps((&h.m[0][0])[k], hk[k]));
        acc_add(&e_hat, eh);
        rot_vec3 back;
        rot_so3_vee(&h, &back);
        acc_add(&e_vh, fmax(t_ulps(back.x, v.x), fmax(t_ulps(back.y, v.y), t_ulps(back.z, v.z))));

        /* vee of a general matrix: one rounded subtraction and an exact
         * halving, so each component is correctly rounded (<= 0.5 ulp). */
        rot_mat3 g;
        for (int k = 0; k < 9; k++)
            (&g.m[0][0])[k] = t_rng_normal(&r);
        rot_vec3 w;
        rot_so3_vee(&g, &w);
        dd lw[3] = {half_of(dd_sub(dv(g.m[2][1]), dv(g.m[1][2]))),
                    half_of(dd_sub(dv(g.m[0][2]), dv(g.m[2][0]))),
                    half_of(dd_sub(dv(g.m[1][0]), dv(g.m[0][1])))};
        acc_add(&e_vee, fmax(err_scalar(w.x, lw[0]),
                             fmax(err_scalar(w.y, lw[1]), err_scalar(w.z, lw[2]))));
    }
    acc_row rows[] = {
        {"rot_so3_exp", &e_exp, 3.0},
        {"rot_so3_hat (exact)", &e_hat, 0.0},
        {"rot_so3_vee of hat (exact)", &e_vh, 0.0},
        {"rot_so3_vee (general m, componentwise)", &e_vee, 0.5},
    };
    report_all(rows, N_ROWS(rows));
}
END_TEST

/* ---- SVD and the nearest rotation ---------------------------------------- */

/* Singular values of a (row-major, entries of size about 1) in dd by
 * one-sided Jacobi (Hestenes): rotate column pairs until all are
 * orthogonal to dd rounding (|a_p . a_q| <= 1e-30 |a_p| |a_q|, about 20 dd
 * ulps); the singular values are then the column norms, sorted down. */
static void r_svd_values(const dd a0[9], dd sv[3])
{
    dd a[9];
    memcpy(a, a0, sizeof a);
    for (int sweep = 0; sweep < 60; sweep++) {
        int rotated = 0;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                dd al = dv(0.0), be = dv(0.0), ga = dv(0.0);
                for (int k = 0; k < 3; k++) {
                    al = dd_add(al, dd_sqr(a[k * 3 + p]));
                    be = dd_add(be, dd_sqr(a[k * 3 + q]));
                    ga = dd_add(ga, dd_mul(a[k * 3 + p], a[k * 3 + q]));
                }
                if (fabs(ga.hi) <= 1e-30 * sqrt(al.hi) * sqrt(be.hi))
                    continue;
                rotated = 1;
                dd zeta = dd_div(dd_sub(be, al), dd_ldexp(ga, 1));
                dd tn = dd_div(dv(zeta.hi >= 0 ? 1 : -1),
                               dd_add(dd_abs(zeta), dd_sqrt(dd_add(dv(1.0), dd_sqr(zeta)))));
                dd c = dd_div(dv(1.0), dd_sqrt(dd_add(dv(1.0), dd_sqr(tn)))), s = dd_mul(c, tn);
                for (int k = 0; k < 3; k++) {
                    dd x = a[k * 3 + p], y = a[k * 3 + q];
                    a[k * 3 + p] = dd_sub(dd_mul(c, x), dd_mul(s, y));
                    a[k * 3 + q] = dd_add(dd_mul(s, x), dd_mul(c, y));
                }
            }
        if (!rotated)
            break;
    }
    for (int c = 0; c < 3; c++) {
        dd col[3] = {a[c], a[3 + c], a[6 + c]};
        sv[c] = dd_sqrt(sum_sq(col, 3));
    }
    for (int i = 0; i < 2; i++) /* sort descending */
        for (int j = 0; j < 2 - i; j++)
            if (dd_lt(sv[j], sv[j + 1])) {
                dd tmp = sv[j];
                sv[j] = sv[j + 1];
                sv[j + 1] = tmp;
            }
}

static dd r_det3(const dd m[9])
{
    dd c0 = dd_sub(dd_mul(m[4], m[8]), dd_mul(m[5], m[7]));
    dd c1 = dd_sub(dd_mul(m[3], m[8]), dd_mul(m[5], m[6]));
    dd c2 = dd_sub(dd_mul(m[3], m[7]), dd_mul(m[4], m[6]));
    return dd_add(dd_sub(dd_mul(m[0], c0), dd_mul(m[1], c1)), dd_mul(m[2], c2));
}

/* Orthogonal polar factor of m (det > 0) by Newton's iteration
 * X <- (X + X^-T)/2, run in dd until a step changes no entry by more than
 * 1e-30 (quadratic convergence: the error is then far below double
 * rounding), plus one more step. */
static void r_polar(const dd m[9], dd x[9])
{
    memcpy(x, m, 9 * sizeof *x);
    int done = 0;
    for (int it = 0; it < 100 && done < 2; it++) {
        dd d = r_det3(x), c[9]; /* c = cofactor matrix = det * X^-T */
#define CF(i, j, k, l) dd_sub(dd_mul(x[i], x[j]), dd_mul(x[k], x[l]))
        c[0] = CF(4, 8, 5, 7); c[1] = CF(5, 6, 3, 8); c[2] = CF(3, 7, 4, 6);
        c[3] = CF(2, 7, 1, 8); c[4] = CF(0, 8, 2, 6); c[5] = CF(1, 6, 0, 7);
        c[6] = CF(1, 5, 2, 4); c[7] = CF(2, 3, 0, 5); c[8] = CF(0, 4, 1, 3);
#undef CF
        double step = 0;
        for (int k = 0; k < 9; k++) {
            dd nx = half_of(dd_add(x[k], dd_div(c[k], d)));
            step = fmax(step, fabs(dd_to_d(dd_sub(nx, x[k]))));
            x[k] = nx;
        }
        if (step < 1e-30 || done)
            done++;
    }
}

START_TEST(sweep_svd_nearest_rotation)
{
    t_rng r = {8};
    acc_stat e_sv = {0, 0}, e_nr = {0, 0};
    for (int i = 0; i < N_CASES; i++) {
        /* SVD: Gaussian matrices at scales 1e-100 .. 1e100, kept when the
         * reference condition number s1/s3 is at most 1e3. The reference
         * works on a 2^-e (exact; entries near 1) and scales back. */
        rot_mat3 a;
        dd la[9], sv[3];
        double sc = exp(log(10.0) * (200 * t_rng_uniform(&r) - 100));
        int se;
        do {
            double mx = 0;
            for (int k = 0; k < 9; k++) {
                (&a.m[0][0])[k] = t_rng_normal(&r) * sc;
                mx = fmax(mx, fabs((&a.m[0][0])[k]));
            }
            se = ilogb(mx);
            for (int k = 0; k < 9; k++)
                la[k] = dd_ldexp(dv((&a.m[0][0])[k]), -se);
            r_svd_values(la, sv);
        } while (!(sv[2].hi * 1e3 >= sv[0].hi));
        for (int k = 0; k < 3; k++)
            sv[k] = dd_ldexp(sv[k], se);
        rot_vec3 s;
        ck_assert_int_eq(rot_mat3_svd(&a, NULL, &s, NULL), ROT_OK);
        double es = fmax(absdiff(s.x, sv[0]), fmax(absdiff(s.y, sv[1]), absdiff(s.z, sv[2])));
        acc_add(&e_sv, es / dd_to_d(sv[0]) / DBL_EPSILON);

        /* nearest rotation of R + E, E uniform in [-e, e] entrywise with e
         * log-uniform in [1e-3, 1e-1] (||E||_2 <= 0.3: det > 0, singular
         * values in [0.7, 1.3]). */
        rot_quat q = t_rng_quat(&r);
        dd lq[4], lr[9];
        r_quat_of(q, lq);
        r_mat(lq, lr);
        double e = exp(log(1e-3) + (log(1e-1) - log(1e-3)) * t_rng_uniform(&r));
        rot_mat3 m;
        dd lm[9], lp[9];
        for (int k = 0; k < 9; k++) {
            (&m.m[0][0])[k] = dd_to_d(lr[k]) + e * (2 * t_rng_uniform(&r) - 1);
            lm[k] = dv((&m.m[0][0])[k]);
        }
        ck_assert(r_det3(lm).hi > 0);
        r_polar(lm, lp);
        rot_mat3 o;
        ck_assert_int_eq(rot_mat3_nearest_rotation(&m, &o), ROT_OK);
        acc_add(&e_nr, err_mat(&o.m[0][0], lp));
    }
    acc_row rows[] = {
        {"rot_mat3_svd (values, eps rel. to s1)", &e_sv, 5.0},
        {"rot_mat3_nearest_rotation", &e_nr, 4.5},
    };
    report_all(rows, N_ROWS(rows));
}
END_TEST

/* ---- SLERP ----------------------------------------------------------------- */

START_TEST(sweep_slerp)
{
    t_rng r = {9};
    acc_stat e_sl = {0, 0};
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
        /* reference: a exp(t log(a^* b)) in dd on the normalised double
         * inputs, with b -> -b when a.b < 0. */
        dd la[4], lb[4];
        r_quat_of(a, la);
        r_quat_of(b, lb);
        r_qnormalize(la);
        r_qnormalize(lb);
        dd dot = dv(0.0);
        for (int k = 0; k < 4; k++)
            dot = dd_add(dot, dd_mul(la[k], lb[k]));
        if (dd_lt(dot, dv(0.0)))
            for (int k = 0; k < 4; k++)
                lb[k] = dd_neg(lb[k]);
        dd ac[4] = {dd_neg(la[0]), dd_neg(la[1]), dd_neg(la[2]), la[3]}, rel[4], ex[4], ref[4];
        r_qmul(ac, lb, rel);
        dd vn = dd_sqrt(sum_sq(rel, 3));
        dd half = dd_atan2(vn, rel[3]); /* half the rotation angle, >= 0 */
        dd sh, ch;
        dd_sincos(dd_muld(half, t), &sh, &ch);
        if (vn.hi > 0) {
            dd f = dd_div(sh, vn);
            for (int k = 0; k < 3; k++)
                ex[k] = dd_mul(rel[k], f);
        } else {
            ex[0] = ex[1] = ex[2] = dv(0.0);
        }
        ex[3] = ch;
        r_qmul(la, ex, ref);
        rot_quat o;
        rot_slerp(&a, &b, t, &o);
        double od[4] = {o.x, o.y, o.z, o.w};
        acc_add(&e_sl, err_vec(od, ref, 4));
    }
    acc_row rows[] = {
        {"rot_slerp (t in [0, 1])", &e_sl, 2.0},
    };
    report_all(rows, N_ROWS(rows));
}
END_TEST

static Suite *accuracy_suite(void)
{
    Suite *s = suite_create("accuracy");
    ADD_CASE(s, test_dd_reference);
    ADD_CASE_T(s, sweep_exp_log, 300);
    ADD_CASE_T(s, sweep_coefficients, 300);
    ADD_CASE_T(s, sweep_jacobians, 300);
    ADD_CASE_T(s, sweep_products_distance, 300);
    ADD_CASE_T(s, sweep_euler, 300);
    ADD_CASE_T(s, sweep_axis_angle_inverse_norm, 300);
    ADD_CASE_T(s, sweep_so3_exp_hat_vee, 300);
    ADD_CASE_T(s, sweep_svd_nearest_rotation, 300);
    ADD_CASE_T(s, sweep_slerp, 300);
    return s;
}

int main(void)
{
    return t_run_suite(accuracy_suite());
}
