/*
 * test_quat.c -- the quaternion core (src/quat.c and the quaternion helpers
 * of src/internal.h) against mpmath references (tests/gen_core_refs.py,
 * tests/data/core_*.txt) and closed forms.
 *
 * Error measures: componentwise ulps for results without cancellation
 * (normalise, norm, inverse, the vector part of Exp, Log); errors in units
 * of DBL_EPSILON relative to the norm of the result (|q| = 1, |R| = 1) for
 * the rest. Every bound below is a few units; the maxima are printed.
 */
#include "testutil.h"
#include "testutil_case.h"
#include "internal.h"

#include <float.h>

#define EPS DBL_EPSILON


/* |v| without underflow (test-side, independent of rot_i_norm3). */
static inline double safe_norm(rot_vec3 v)
{
    double m = fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
    if (m == 0.0)
        return 0.0;
    double a = v.x / m, b = v.y / m, c = v.z / m;
    return m * sqrt(a * a + b * b + c * c);
}

/* Sentinel written into outputs to check that failing calls leave them. */
#define SENT 12345.678

static inline double *load(const char *name, int cols, size_t *rows)
{
    double *d = t_read_table(name, cols, rows);
    ck_assert_msg(d != NULL && *rows > 0, "cannot read %s", name);
    return d;
}

static inline rot_quat qrow(const double *p)
{
    rot_quat q = {p[0], p[1], p[2], p[3]};
    return q;
}

static inline rot_vec3 vrow(const double *p)
{
    rot_vec3 v = {p[0], p[1], p[2]};
    return v;
}

static inline rot_quat qscale2(rot_quat q, int k)
{
    rot_quat r = {ldexp(q.x, k), ldexp(q.y, k), ldexp(q.z, k), ldexp(q.w, k)};
    return r;
}

static inline double qmaxabs(rot_quat q)
{
    return fmax(fmax(fabs(q.x), fabs(q.y)), fmax(fabs(q.z), fabs(q.w)));
}

/* ulps of each component, maximum. */
static inline double q_ulps(rot_quat a, rot_quat b)
{
    return fmax(fmax(t_ulps(a.x, b.x), t_ulps(a.y, b.y)),
                fmax(t_ulps(a.z, b.z), t_ulps(a.w, b.w)));
}

static inline double v_ulps(rot_vec3 a, rot_vec3 b)
{
    return fmax(t_ulps(a.x, b.x), fmax(t_ulps(a.y, b.y), t_ulps(a.z, b.z)));
}

static inline int is_sentinel_q(const rot_quat *q)
{
    return q->x == SENT && q->y == SENT && q->z == SENT && q->w == SENT;
}

static inline rot_quat sentinel_q(void)
{
    rot_quat q = {SENT, SENT, SENT, SENT};
    return q;
}

static inline void report(const char *what, double err, const char *unit)
{
    printf("  max error %-36s %8.3f %s\n", what, err, unit);
}

/* ---- Exp (rot_quat_from_rotvec) ---------------------------------------- */

START_TEST(test_from_rotvec_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_exp.txt", 34, &n);
    double worst_v = 0.0, worst_w = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + 34 * i;
        rot_vec3 phi = vrow(r);
        rot_quat ref = qrow(r + 3), q;
        rot_quat_from_rotvec(&phi, &q);
        /* The vector part is phi times sin(t/2)/t: componentwise ulps. The
         * scalar cos(t/2) is ill-conditioned near t = pi (cos of a rounded
         * |phi|), so it is measured absolutely against |q| = 1. */
        double ev = fmax(t_ulps(q.x, ref.x), fmax(t_ulps(q.y, ref.y), t_ulps(q.z, ref.z)));
        double ew = fabs(q.w - ref.w) / EPS;
        if (r[3 + 3] > 0.5)
            ew = t_ulps(q.w, ref.w); /* no conditioning problem away from pi */
        ck_assert_msg(ev <= 4.0, "row %zu: Exp vector part %.1f ulps", i, ev);
        ck_assert_msg(ew <= 2.0, "row %zu: Exp scalar part %.2f", i, ew);
        worst_v = fmax(worst_v, ev);
        worst_w = fmax(worst_w, ew);
    }
    report("rot_quat_from_rotvec vec (ulps)", worst_v, "ulps");
    report("rot_quat_from_rotvec w (ulps/eps)", worst_w, "ulps (w>1/2) or eps");
    free(d);
}
END_TEST

START_TEST(test_from_rotvec_special)
{
    rot_quat q;
    rot_vec3 z = {0.0, 0.0, 0.0};
    rot_quat_from_rotvec(&z, &q);
    ck_assert(q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 1.0);
    /* angles past pi wrap: |v| = 2 pi is the identity, up to sign */
    rot_vec3 v = {0.0, 2.0 * T_PI, 0.0};
    rot_quat_from_rotvec(&v, &q);
    ck_assert(fabs(q.w + 1.0) < 4 * EPS && fabs(q.y) < 4 * EPS);
    /* huge but finite vectors: |v| is computed without overflow */
    rot_vec3 big = {1e300, 1e300, 1e300};
    rot_quat_from_rotvec(&big, &q);
    ck_assert(rot_i_isfinite_quat(&q));
    ck_assert(fabs(rot_quat_norm(&q) - 1.0) < 4 * EPS);
    rot_vec3 nan = {ROT_NAN, 0.0, 0.0};
    rot_quat_from_rotvec(&nan, &q);
    ck_assert(!rot_i_isfinite_quat(&q));
    rot_vec3 inf = {(double)INFINITY, 0.0, 0.0};
    rot_quat_from_rotvec(&inf, &q);
    ck_assert(!rot_i_isfinite_quat(&q));
}
END_TEST

/* ---- Single-quaternion table: normalise, Log, matrix, norm, inverse ---- */

/* core_quat.txt: q(4) | q/|q|(4) | Log(3) | R(9) | |q| | q^-1(4) */
#define QCOLS 25

static inline int row_scalable(const double *r)
{
    /* every non-zero component of q at least 2^-300 (so 2^-720 q is normal) */
    for (int c = 0; c < 4; c++)
        if (r[c] != 0.0 && fabs(r[c]) < 0x1p-300)
            return 0;
    return 1;
}

static const int scales[] = {0, -720, -665, -530, -520, -500, -150, 150, 500, 520, 664, 1000};
#define NSCALES ((int)(sizeof scales / sizeof scales[0]))

START_TEST(test_normalize_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_quat.txt", QCOLS, &n);
    double worst = 0.0, worst_norm = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + QCOLS * i;
        for (int s = 0; s < NSCALES; s++) {
            if (scales[s] != 0 && !row_scalable(r))
                continue;
            rot_quat q = qscale2(qrow(r), scales[s]), u = sentinel_q();
            ck_assert_int_eq(rot_quat_normalize(&q, &u), ROT_OK);
            double e = q_ulps(u, qrow(r + 4));
            ck_assert_msg(e <= 3.0, "row %zu scale 2^%d: normalize %.1f ulps", i, scales[s], e);
            worst = fmax(worst, e);
            double nr = rot_quat_norm(&q);
            double en = t_ulps(nr, ldexp(r[20], scales[s]));
            ck_assert_msg(en <= 2.0, "row %zu scale 2^%d: norm %.1f ulps", i, scales[s], en);
            worst_norm = fmax(worst_norm, en);
            /* aliasing out == q */
            rot_quat a = q;
            ck_assert_int_eq(rot_quat_normalize(&a, &a), ROT_OK);
            ck_assert(a.x == u.x && a.y == u.y && a.z == u.z && a.w == u.w);
        }
    }
    report("rot_quat_normalize (2^-720..2^1000 q)", worst, "ulps");
    report("rot_quat_norm (2^-720..2^1000 q)", worst_norm, "ulps");
    free(d);
}
END_TEST

START_TEST(test_to_rotvec_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_quat.txt", QCOLS, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + QCOLS * i;
        rot_vec3 ref = vrow(r + 8);
        for (int s = 0; s < NSCALES; s++) {
            if (scales[s] != 0 && !row_scalable(r))
                continue;
            rot_quat q = qscale2(qrow(r), scales[s]);
            rot_vec3 phi;
            rot_quat_to_rotvec(&q, &phi);
            double e = v_ulps(phi, ref);
            ck_assert_msg(e <= 4.0, "row %zu scale 2^%d: Log %.1f ulps (%.17g %.17g %.17g)",
                          i, scales[s], e, phi.x, phi.y, phi.z);
            worst = fmax(worst, e);
            ck_assert(t_vnorm(&phi) <= T_PI * (1.0 + 2 * EPS));
        }
    }
    report("rot_quat_to_rotvec (all scales)", worst, "ulps");
    free(d);
}
END_TEST

START_TEST(test_to_mat3_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_quat.txt", QCOLS, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + QCOLS * i;
        rot_mat3 ref;
        memcpy(ref.m, r + 11, sizeof ref.m);
        for (int s = 0; s < NSCALES; s++) {
            if (scales[s] != 0 && !row_scalable(r))
                continue;
            rot_quat q = qscale2(qrow(r), scales[s]);
            rot_mat3 m;
            rot_quat_to_mat3(&q, &m);
            double e = t_mat_diff(&m, &ref) / EPS;
            ck_assert_msg(e <= 4.0, "row %zu scale 2^%d: to_mat3 %.2f eps", i, scales[s], e);
            worst = fmax(worst, e);
        }
    }
    report("rot_quat_to_mat3 (abs, |R| = 1)", worst, "eps");
    free(d);
}
END_TEST

START_TEST(test_inverse_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_quat.txt", QCOLS, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + QCOLS * i;
        for (int s = 0; s < NSCALES; s++) {
            if (scales[s] != 0 && !row_scalable(r))
                continue;
            rot_quat q = qscale2(qrow(r), scales[s]), inv = sentinel_q();
            ck_assert_int_eq(rot_quat_inverse(&q, &inv), ROT_OK);
            rot_quat ref = qscale2(qrow(r + 21), -scales[s]);
            double e = q_ulps(inv, ref);
            ck_assert_msg(e <= 3.0, "row %zu scale 2^%d: inverse %.1f ulps", i, scales[s], e);
            worst = fmax(worst, e);
        }
    }
    report("rot_quat_inverse (all scales)", worst, "ulps");
    free(d);
}
END_TEST

/* Decimal (inexact) scales 1e-200 .. 1e200: the scaled q is rounded, so
 * compare with the unscaled reference to a few eps. */
START_TEST(test_decimal_scales)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_quat.txt", QCOLS, &n);
    static const double sc[] = {1e-200, 1e-100, 1e-10, 1e10, 1e100, 1e200};
    for (size_t i = 0; i < n; i++) {
        const double *r = d + QCOLS * i;
        if (!row_scalable(r) || qmaxabs(qrow(r)) > 4.0)
            continue;
        for (size_t s = 0; s < sizeof sc / sizeof sc[0]; s++) {
            rot_quat q = qrow(r);
            q.x *= sc[s];
            q.y *= sc[s];
            q.z *= sc[s];
            q.w *= sc[s];
            rot_quat u, ref = qrow(r + 4);
            ck_assert_int_eq(rot_quat_normalize(&q, &u), ROT_OK);
            ck_assert_msg(t_quat_diff(&u, &ref) <= 4 * EPS, "row %zu scale %g", i, sc[s]);
            rot_mat3 m, mref;
            memcpy(mref.m, r + 11, sizeof mref.m);
            rot_quat_to_mat3(&q, &m);
            ck_assert(t_mat_diff(&m, &mref) <= 6 * EPS);
            rot_vec3 phi, pref = vrow(r + 8);
            rot_quat_to_rotvec(&q, &phi);
            /* the rounding of q moves the axis by ~eps; near pi |w| tiny */
            ck_assert_msg(t_vec_diff(&phi, &pref) <= 8 * EPS * fmax(1.0, t_vnorm(&pref)) ||
                              fabs(r[7]) < 1e-8,
                          "row %zu scale %g: Log", i, sc[s]);
            double nr = rot_quat_norm(&q);
            ck_assert(t_relerr(nr, r[20] * sc[s], 1e-300) <= 4 * EPS);
            ck_assert(rot_quat_distance(&q, &ref) <= 4 * EPS);
            rot_quat qneg = rot_i_qneg(q);
            ck_assert(rot_quat_distance(&qneg, &ref) <= 4 * EPS);
            rot_quat inv;
            ck_assert_int_eq(rot_quat_inverse(&q, &inv), ROT_OK);
            rot_quat p;
            rot_quat_mul(&q, &inv, &p);
            ck_assert(fabs(p.w - 1.0) <= 8 * EPS && fabs(p.x) <= 8 * EPS &&
                      fabs(p.y) <= 8 * EPS && fabs(p.z) <= 8 * EPS);
        }
    }
    free(d);
}
END_TEST

/* Subnormal quaternions, closed form: q = (3, 4, 0, 12) 2^-1074, |q| = 13
 * 2^-1074, q/|q| = (3, 4, 0, 12)/13, R = integer matrix / 169. */
START_TEST(test_subnormal)
{
    rot_quat q = {3 * 0x1p-1074, 4 * 0x1p-1074, 0.0, 12 * 0x1p-1074}, u;
    ck_assert(q.x > 0.0 && q.x < DBL_MIN);
    ck_assert(rot_quat_norm(&q) == 13 * 0x1p-1074);
    ck_assert_int_eq(rot_quat_normalize(&q, &u), ROT_OK);
    rot_quat ref = {3.0 / 13.0, 4.0 / 13.0, 0.0, 12.0 / 13.0};
    ck_assert_msg(q_ulps(u, ref) <= 2.0, "normalize subnormal %.1f ulps", q_ulps(u, ref));
    rot_mat3 m;
    rot_quat_to_mat3(&q, &m);
    static const double num[3][3] = {{137, 24, 96}, {24, 151, -72}, {-96, 72, 119}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            ck_assert_msg(fabs(m.m[i][j] - num[i][j] / 169.0) <= 2 * EPS, "R[%d][%d]", i, j);
    rot_vec3 phi;
    rot_quat_to_rotvec(&q, &phi);
    double th = 2.0 * atan2(5.0, 12.0);
    rot_vec3 pref = {th * 0.6, th * 0.8, 0.0};
    ck_assert_msg(v_ulps(phi, pref) <= 4.0, "Log subnormal %.1f ulps", v_ulps(phi, pref));
    rot_quat one = {3.0, 4.0, 0.0, 12.0};
    ck_assert(rot_quat_distance(&q, &one) <= 2 * EPS);
    rot_vec3 axis;
    double ang;
    ck_assert_int_eq(rot_quat_to_axis_angle(&q, &axis, &ang), ROT_OK);
    ck_assert(t_ulps(ang, th) <= 2.0);
    ck_assert(fabs(axis.x - 0.6) <= 2 * EPS && fabs(axis.y - 0.8) <= 2 * EPS && axis.z == 0.0);
    /* the smallest subnormal of all */
    rot_quat tiny = {0.0, 0.0, 0x1p-1074, 0.0};
    ck_assert_int_eq(rot_quat_normalize(&tiny, &u), ROT_OK);
    ck_assert(u.x == 0.0 && u.y == 0.0 && u.z == 1.0 && u.w == 0.0);
    ck_assert(rot_quat_norm(&tiny) == 0x1p-1074);
    rot_quat_to_rotvec(&tiny, &phi);
    ck_assert(phi.x == 0.0 && phi.y == 0.0 && fabs(phi.z - T_PI) <= 2 * EPS);
    /* The inverse of a subnormal q is not representable (|q^-1| > DBL_MAX). */
    rot_quat inv = sentinel_q();
    ck_assert_int_eq(rot_quat_inverse(&tiny, &inv), ROT_ERANGE);
    ck_assert(is_sentinel_q(&inv));
    /* ... but 2^-1000 q is fine: its inverse is 2^1000 q^-1 */
    rot_quat small = {0x1p-1000, 0.0, 0.0, 0x1p-1000};
    ck_assert_int_eq(rot_quat_inverse(&small, &inv), ROT_OK);
    ck_assert(inv.x == -0x1p999 && inv.w == 0x1p999 && inv.y == 0.0 && inv.z == 0.0);
}
END_TEST

START_TEST(test_norm_extremes)
{
    rot_quat big = {1e300, 1e300, 1e300, 1e300}, small = {1e-300, 1e-300, 1e-300, 1e-300};
    ck_assert(t_ulps(rot_quat_norm(&big), 2e300) <= 2.0);
    ck_assert(t_ulps(rot_quat_norm(&small), 2e-300) <= 2.0);
    rot_quat huge = {DBL_MAX / 2, 0.0, 0.0, DBL_MAX / 4};
    ck_assert(t_relerr(rot_quat_norm(&huge), DBL_MAX / 4 * 2.23606797749979, 1.0) <= 2 * EPS);
    rot_quat u;
    ck_assert_int_eq(rot_quat_normalize(&huge, &u), ROT_OK);
    ck_assert(fabs(u.x - 0.8944271909999159) <= 2 * EPS && fabs(u.w - 0.4472135954999579) <= 2 * EPS);
    rot_quat z = {0.0, 0.0, 0.0, 0.0};
    ck_assert(rot_quat_norm(&z) == 0.0);
    rot_quat inf = {(double)INFINITY, 1.0, 0.0, 0.0}, nan = {ROT_NAN, 1.0, 0.0, 0.0};
    ck_assert(isinf(rot_quat_norm(&inf)));
    ck_assert(isnan(rot_quat_norm(&nan)));
}
END_TEST

/* ---- Errors: NULL, zero, NaN/Inf; outputs untouched ------------------- */

START_TEST(test_errors)
{
    rot_quat q = {0.1, 0.2, 0.3, 0.9}, out = sentinel_q();
    rot_quat zero = {0.0, 0.0, 0.0, 0.0};
    rot_quat nanq = {ROT_NAN, 0.0, 0.0, 1.0}, infq = {0.0, (double)INFINITY, 0.0, 1.0};
    rot_quat bad[3] = {zero, nanq, infq};

    ck_assert_int_eq(rot_quat_normalize(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_normalize(&q, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_inverse(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_inverse(&q, NULL), ROT_EINVAL);
    for (int k = 0; k < 3; k++) {
        ck_assert_int_eq(rot_quat_normalize(&bad[k], &out), ROT_EDOM);
        ck_assert_int_eq(rot_quat_inverse(&bad[k], &out), ROT_EDOM);
        ck_assert(is_sentinel_q(&out));
    }

    rot_vec3 axis = {0.0, 0.0, 2.0}, vs = {SENT, SENT, SENT};
    double ang = SENT;
    ck_assert_int_eq(rot_quat_from_axis_angle(NULL, 1.0, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_axis_angle(&axis, 1.0, NULL), ROT_EINVAL);
    rot_vec3 zaxis = {0.0, 0.0, 0.0}, naxis = {ROT_NAN, 0.0, 1.0}, iaxis = {(double)INFINITY, 0, 0};
    ck_assert_int_eq(rot_quat_from_axis_angle(&zaxis, 1.0, &out), ROT_EDOM);
    ck_assert_int_eq(rot_quat_from_axis_angle(&naxis, 1.0, &out), ROT_EDOM);
    ck_assert_int_eq(rot_quat_from_axis_angle(&iaxis, 1.0, &out), ROT_EDOM);
    ck_assert_int_eq(rot_quat_from_axis_angle(&axis, ROT_NAN, &out), ROT_EDOM);
    ck_assert_int_eq(rot_quat_from_axis_angle(&axis, (double)INFINITY, &out), ROT_EDOM);
    ck_assert(is_sentinel_q(&out));

    ck_assert_int_eq(rot_quat_to_axis_angle(NULL, &vs, &ang), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_axis_angle(&q, NULL, &ang), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_axis_angle(&q, &vs, NULL), ROT_EINVAL);
    for (int k = 0; k < 3; k++)
        ck_assert_int_eq(rot_quat_to_axis_angle(&bad[k], &vs, &ang), ROT_EDOM);
    ck_assert(vs.x == SENT && vs.y == SENT && vs.z == SENT && ang == SENT);

    rot_mat3 r;
    rot_quat_to_mat3(&q, &r);
    ck_assert_int_eq(rot_quat_from_mat3(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_mat3(&r, NULL), ROT_EINVAL);
    ck_assert(is_sentinel_q(&out));

    /* void functions: documented non-finite / zero results */
    rot_vec3 phi;
    rot_quat_to_rotvec(&zero, &phi);
    ck_assert(phi.x == 0.0 && phi.y == 0.0 && phi.z == 0.0);
    rot_quat_to_rotvec(&nanq, &phi);
    ck_assert(!rot_i_isfinite_vec3(&phi));
    rot_quat_to_rotvec(&infq, &phi);
    ck_assert(!rot_i_isfinite_vec3(&phi));
    rot_quat_to_mat3(&zero, &r);
    ck_assert(!rot_i_isfinite_mat3(&r));
    rot_quat_to_mat3(&nanq, &r);
    ck_assert(!rot_i_isfinite_mat3(&r));
    rot_vec3 v = {1, 2, 3}, w;
    rot_quat_rotate(&zero, &v, &w);
    ck_assert(!rot_i_isfinite_vec3(&w));
    ck_assert(isnan(rot_quat_distance(&zero, &q)));
    ck_assert(isnan(rot_quat_distance(&q, &nanq)));
    ck_assert(isnan(rot_quat_distance(&infq, &q)));
}
END_TEST

START_TEST(test_strings)
{
    static const rot_status all[] = {ROT_OK,     ROT_EINVAL,      ROT_EDOM,  ROT_ENOMEM,
                                     ROT_ENOCONV, ROT_EDEGENERATE, ROT_ERANGE};
    const char *unknown = rot_strerror((rot_status)42);
    ck_assert_str_eq(unknown, "unknown status");
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
        const char *s = rot_strerror(all[i]);
        ck_assert(s != NULL && strlen(s) > 0 && strcmp(s, unknown) != 0);
        for (size_t j = 0; j < i; j++)
            ck_assert(strcmp(s, rot_strerror(all[j])) != 0);
    }
    ck_assert_int_eq(rot_version(), ROT_VERSION_NUMBER);
    char buf[32];
    snprintf(buf, sizeof buf, "%d.%d.%d", ROT_VERSION_MAJOR, ROT_VERSION_MINOR, ROT_VERSION_PATCH);
    ck_assert_str_eq(rot_version_string(), buf);
}
END_TEST

/* ---- Products, conjugate, dot, identity --------------------------------- */

START_TEST(test_mul_closed_forms)
{
    rot_quat i = {1, 0, 0, 0}, j = {0, 1, 0, 0}, k = {0, 0, 1, 0}, one, p;
    rot_quat_identity(&one);
    ck_assert(one.x == 0.0 && one.y == 0.0 && one.z == 0.0 && one.w == 1.0);
    rot_quat_mul(&i, &j, &p); /* i j = k */
    ck_assert(p.x == 0 && p.y == 0 && p.z == 1 && p.w == 0);
    rot_quat_mul(&j, &k, &p); /* j k = i */
    ck_assert(p.x == 1 && p.y == 0 && p.z == 0 && p.w == 0);
    rot_quat_mul(&k, &i, &p); /* k i = j */
    ck_assert(p.x == 0 && p.y == 1 && p.z == 0 && p.w == 0);
    rot_quat_mul(&j, &i, &p); /* j i = -k */
    ck_assert(p.x == 0 && p.y == 0 && p.z == -1 && p.w == 0);
    rot_quat_mul(&i, &i, &p); /* i^2 = -1 */
    ck_assert(p.x == 0 && p.y == 0 && p.z == 0 && p.w == -1);
    rot_quat_mul(&i, &j, &p); /* i j k = -1 */
    rot_quat_mul(&p, &k, &p);
    ck_assert(p.x == 0 && p.y == 0 && p.z == 0 && p.w == -1);
    /* exact non-unit products: norms multiply */
    rot_quat a = {1, 2, 3, 4}, b = {-2, 1, 0.5, 3};
    rot_quat_mul(&a, &b, &p);
    /* (4 + i + 2j + 3k)(3 - 2i + j + 0.5k) by hand */
    ck_assert(p.x == 4 * -2 + 1 * 3 + 2 * 0.5 - 3 * 1);
    ck_assert(p.y == 4 * 1 - 1 * 0.5 + 2 * 3 + 3 * -2);
    ck_assert(p.z == 4 * 0.5 + 1 * 1 - 2 * -2 + 3 * 3);
    ck_assert(p.w == 4 * 3 - 1 * -2 - 2 * 1 - 3 * 0.5);
    ck_assert(rot_quat_dot(&p, &p) == rot_quat_dot(&a, &a) * rot_quat_dot(&b, &b));
    /* same axis: angles add (up to rounding of sin/cos) */
    rot_vec3 z = {0, 0, 1};
    rot_quat qa, qb, qab;
    ck_assert_int_eq(rot_quat_from_axis_angle(&z, 0.3, &qa), ROT_OK);
    ck_assert_int_eq(rot_quat_from_axis_angle(&z, 1.1, &qb), ROT_OK);
    rot_quat_mul(&qa, &qb, &p);
    ck_assert_int_eq(rot_quat_from_axis_angle(&z, 1.4, &qab), ROT_OK);
    ck_assert(t_quat_diff(&p, &qab) <= 2 * EPS);
    /* conjugate, dot */
    rot_quat c;
    rot_quat_conj(&a, &c);
    ck_assert(c.x == -1 && c.y == -2 && c.z == -3 && c.w == 4);
    rot_quat_mul(&a, &c, &p);
    ck_assert(p.x == 0 && p.y == 0 && p.z == 0 && p.w == 30);
    rot_quat_conj(&a, &a); /* alias */
    ck_assert(a.x == -1 && a.y == -2 && a.z == -3 && a.w == 4);
    ck_assert(rot_quat_dot(&a, &b) == 2 - 2 - 1.5 + 12);
}
END_TEST

START_TEST(test_mul_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_pair.txt", 19, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + 19 * i;
        rot_quat a = qrow(r), b = qrow(r + 4), ref = qrow(r + 8), p;
        rot_quat_mul(&a, &b, &p);
        /* error relative to |a||b| (the components may cancel) */
        double scale = rot_quat_norm(&a) * rot_quat_norm(&b);
        double e = fmax(fmax(fabs(p.x - ref.x), fabs(p.y - ref.y)),
                        fmax(fabs(p.z - ref.z), fabs(p.w - ref.w))) / (EPS * scale);
        ck_assert_msg(e <= 4.0, "row %zu: mul %.2f eps", i, e);
        worst = fmax(worst, e);
        /* aliasing: out == a, out == b, all three the same */
        rot_quat x = a;
        rot_quat_mul(&x, &b, &x);
        ck_assert(memcmp(&x, &p, sizeof x) == 0);
        x = b;
        rot_quat_mul(&a, &x, &x);
        ck_assert(memcmp(&x, &p, sizeof x) == 0);
        rot_quat sq, y = a;
        rot_quat_mul(&a, &a, &sq);
        rot_quat_mul(&y, &y, &y);
        ck_assert(memcmp(&y, &sq, sizeof y) == 0);
    }
    report("rot_quat_mul (rel. |a||b|)", worst, "eps");
    free(d);
}
END_TEST

START_TEST(test_mul_associative)
{
    t_rng g = {7};
    double worst = 0.0;
    for (int k = 0; k < 500; k++) {
        rot_quat a = t_rng_quat(&g), b = t_rng_quat(&g), c = t_rng_quat(&g), ab, bc, l, r;
        rot_quat_mul(&a, &b, &ab);
        rot_quat_mul(&ab, &c, &l);
        rot_quat_mul(&b, &c, &bc);
        rot_quat_mul(&a, &bc, &r);
        double e = fmax(fmax(fabs(l.x - r.x), fabs(l.y - r.y)), fmax(fabs(l.z - r.z), fabs(l.w - r.w)));
        worst = fmax(worst, e / EPS);
        ck_assert_msg(e <= 6 * EPS, "associativity %.2f eps", e / EPS);
        /* matrix of the product = product of the matrices */
        rot_mat3 ma, mb, mab, m;
        rot_quat_to_mat3(&a, &ma);
        rot_quat_to_mat3(&b, &mb);
        rot_quat_to_mat3(&ab, &mab);
        rot_mat3_mul(&ma, &mb, &m);
        ck_assert(t_mat_diff(&m, &mab) <= 8 * EPS);
    }
    report("rot_quat_mul associativity", worst, "eps");
}
END_TEST

/* ---- Rotate, distance ------------------------------------------------- */

START_TEST(test_rotate_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_pair.txt", 19, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + 19 * i;
        rot_quat a = qrow(r);
        rot_vec3 v = vrow(r + 13), ref = vrow(r + 16), w;
        rot_quat_rotate(&a, &v, &w);
        double e = t_vec_diff(&w, &ref) / (EPS * t_vnorm(&v));
        ck_assert_msg(e <= 6.0, "row %zu: rotate %.2f eps", i, e);
        worst = fmax(worst, e);
        /* aliasing out == v, and -a gives the same result */
        rot_vec3 x = v;
        rot_quat_rotate(&a, &x, &x);
        ck_assert(memcmp(&x, &w, sizeof x) == 0);
        rot_quat na = {-a.x, -a.y, -a.z, -a.w};
        rot_quat_rotate(&na, &v, &x);
        ck_assert(t_vec_diff(&x, &w) <= 2 * EPS * t_vnorm(&v));
        /* non-unit q at any scale: normalised first */
        static const int ks[] = {-700, -300, 300, 700, 1000};
        for (size_t s = 0; s < sizeof ks / sizeof ks[0]; s++) {
            rot_quat as = qscale2(a, ks[s]);
            rot_quat_rotate(&as, &v, &x);
            double es = t_vec_diff(&x, &ref) / (EPS * t_vnorm(&v));
            ck_assert_msg(es <= 6.0, "row %zu scale 2^%d: rotate %.2f eps", i, ks[s], es);
        }
    }
    report("rot_quat_rotate (rel. |v|)", worst, "eps");
    free(d);
}
END_TEST

START_TEST(test_distance_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_pair.txt", 19, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + 19 * i;
        rot_quat a = qrow(r), b = qrow(r + 4);
        double ref = r[12];
        for (int s = 0; s < 3; s++) {
            int k = s == 0 ? 0 : (s == 1 ? -700 : 700);
            rot_quat as = qscale2(a, k), bs = qscale2(b, -k);
            double dist = rot_quat_distance(&as, &bs);
            /* a* b is formed from rounded unit quaternions, so the error
             * is a few eps absolute (not relative for tiny distances). */
            double e = fabs(dist - ref) / EPS;
            ck_assert_msg(e <= 6.0, "row %zu scale %d: distance %.17g vs %.17g", i, k, dist, ref);
            ck_assert(dist >= 0.0 && dist <= T_PI);
            worst = fmax(worst, e);
            ck_assert(rot_quat_distance(&bs, &as) == dist || fabs(rot_quat_distance(&bs, &as) - dist) <= 4 * EPS);
        }
    }
    report("rot_quat_distance (absolute)", worst, "eps");
    free(d);
}
END_TEST

START_TEST(test_distance_special)
{
    t_rng g = {11};
    for (int k = 0; k < 100; k++) {
        rot_quat q = t_rng_quat(&g), nq = {-q.x, -q.y, -q.z, -q.w};
        ck_assert(rot_quat_distance(&q, &q) <= 2 * EPS);
        ck_assert(rot_quat_distance(&q, &nq) <= 2 * EPS);
        /* pi apart: b = a (n, 0) */
        rot_quat pi_q = {0.48, 0.6, 0.64, 0.0}, b;
        rot_quat_mul(&q, &pi_q, &b);
        ck_assert(fabs(rot_quat_distance(&q, &b) - T_PI) <= 8 * EPS);
    }
    rot_quat one = {0, 0, 0, 1}, xpi = {1, 0, 0, 0};
    ck_assert(rot_quat_distance(&one, &xpi) == T_PI);
    /* tiny: exactly representable rotation by 2 atan(2^-40) about x */
    rot_quat t = {0x1p-40, 0.0, 0.0, 1.0};
    double ref = 2.0 * atan(0x1p-40);
    ck_assert(t_ulps(rot_quat_distance(&one, &t), ref) <= 2.0);
}
END_TEST

/* ---- Axis-angle -------------------------------------------------------- */

START_TEST(test_axis_angle)
{
    static const double angles[] = {0.0, 1e-300, 1e-8, 0.5, -0.5, 2.0, T_PI, -T_PI, 4.0, 7.0};
    static const double axes[][3] = {{0, 0, 2}, {0, 1e-200, 0}, {1e200, 0, 0}, {3e-320, 0, 0},
                                     {1, 2, 2}, {-3e150, 4e150, 0}};
    for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++) {
        for (size_t j = 0; j < sizeof axes / sizeof axes[0]; j++) {
            rot_vec3 ax = {axes[j][0], axes[j][1], axes[j][2]};
            double nrm = fmax(fabs(ax.x), fmax(fabs(ax.y), fabs(ax.z)));
            rot_vec3 u = {ax.x / nrm, ax.y / nrm, ax.z / nrm}; /* exact: one entry is +-1 or easy */
            double un = sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
            double s = sin(0.5 * angles[i]), c = cos(0.5 * angles[i]);
            rot_quat ref = {u.x / un * s, u.y / un * s, u.z / un * s, c}, q;
            ck_assert_int_eq(rot_quat_from_axis_angle(&ax, angles[i], &q), ROT_OK);
            /* vector part relative to sin(angle/2) (tiny angles keep their
             * relative accuracy), scalar part absolute */
            double ev = fmax(fabs(q.x - ref.x), fmax(fabs(q.y - ref.y), fabs(q.z - ref.z)));
            ck_assert_msg(ev <= 4 * EPS * fabs(s) && fabs(q.w - ref.w) <= EPS * fabs(c),
                          "axis %zu angle %g", j, angles[i]);
            /* and back: angle in [0, pi], axis unit, same rotation */
            rot_vec3 ax2;
            double a2;
            ck_assert_int_eq(rot_quat_to_axis_angle(&q, &ax2, &a2), ROT_OK);
            ck_assert(a2 >= 0.0 && a2 <= T_PI);
            if (a2 == 0.0) {
                ck_assert(ax2.x == 1.0 && ax2.y == 0.0 && ax2.z == 0.0);
                continue;
            }
            ck_assert(fabs(t_vnorm(&ax2) - 1.0) <= 2 * EPS);
            rot_quat q2;
            ck_assert_int_eq(rot_quat_from_axis_angle(&ax2, a2, &q2), ROT_OK);
            ck_assert_msg(t_quat_diff(&q, &q2) <= 4 * EPS, "axis %zu angle %g round trip", j, angles[i]);
        }
    }
    /* q and -q: same axis and angle; non-unit input */
    rot_quat q = {0.3, -0.4, 1.2, -2.0}, nq = {-0.3, 0.4, -1.2, 2.0};
    rot_vec3 a1, a2;
    double t1, t2;
    ck_assert_int_eq(rot_quat_to_axis_angle(&q, &a1, &t1), ROT_OK);
    ck_assert_int_eq(rot_quat_to_axis_angle(&nq, &a2, &t2), ROT_OK);
    ck_assert(t1 == t2 && a1.x == a2.x && a1.y == a2.y && a1.z == a2.z);
    ck_assert(t_ulps(t1, 2.0 * atan2(1.3, 2.0)) <= 2.0);
    ck_assert(fabs(a1.x + 0.3 / 1.3) <= 2 * EPS && fabs(a1.z + 1.2 / 1.3) <= 2 * EPS);
}
END_TEST

START_TEST(test_to_axis_angle_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_quat.txt", QCOLS, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + QCOLS * i;
        rot_quat q = qrow(r);
        rot_vec3 ref = vrow(r + 8), ax;
        double ang, aref = safe_norm(ref);
        ck_assert_int_eq(rot_quat_to_axis_angle(&q, &ax, &ang), ROT_OK);
        /* aref is the rounded norm of a rounded vector: 2 ulps of slack */
        double e = t_ulps(ang, aref);
        ck_assert_msg(e <= 4.0, "row %zu: angle %.17g vs %.17g", i, ang, aref);
        worst = fmax(worst, e);
        if (aref > 0.0) {
            rot_vec3 axr = rot_i_scale(ref, 1.0 / aref);
            ck_assert(t_vec_diff(&ax, &axr) <= 4 * EPS);
        }
    }
    report("rot_quat_to_axis_angle angle", worst, "ulps");
    free(d);
}
END_TEST

/* ---- Matrix -> quaternion (Shepperd) ----------------------------------- */

START_TEST(test_from_mat3_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_quat.txt", QCOLS, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + QCOLS * i;
        rot_mat3 m;
        memcpy(m.m, r + 11, sizeof m.m);
        rot_quat q, ref = qrow(r + 4);
        ck_assert_int_eq(rot_quat_from_mat3(&m, &q), ROT_OK);
        ck_assert(q.w >= 0.0);
        /* m is the rounded R(ref): a few eps absolute (the pivot keeps
         * every component well conditioned, also at and near pi) */
        double e = t_quat_diff(&q, &ref) / EPS;
        ck_assert_msg(e <= 3.0, "row %zu: from_mat3 %.2f eps", i, e);
        worst = fmax(worst, e);
        ck_assert(fabs(rot_quat_norm(&q) - 1.0) <= 2 * EPS);
    }
    report("rot_quat_from_mat3 (abs)", worst, "eps");
    free(d);
}
END_TEST

START_TEST(test_from_mat3_refuses)
{
    rot_quat q0 = {0.2, -0.5, 0.4, 0.74}; /* |q0|^2 = 0.9976 */
    ck_assert_int_eq(rot_quat_normalize(&q0, &q0), ROT_OK);
    rot_mat3 r, m;
    rot_quat_to_mat3(&q0, &r);
    rot_quat out = sentinel_q();
    /* uniform scale 1 + delta: M^T M - I = (2 delta + delta^2) I */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m.m[i][j] = r.m[i][j] * (1.0 + 0.4 * ROT_MAT3_TOLERANCE);
    ck_assert_int_eq(rot_quat_from_mat3(&m, &out), ROT_OK);
    /* Shepperd's pivot sqrt(1 + tr) does not scale with M, so the slack
     * shows in the answer at the order of the tolerance */
    ck_assert(t_quat_diff(&out, &q0) <= ROT_MAT3_TOLERANCE);
    out = sentinel_q();
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m.m[i][j] = r.m[i][j] * (1.0 + 0.6 * ROT_MAT3_TOLERANCE);
    ck_assert_int_eq(rot_quat_from_mat3(&m, &out), ROT_EDOM);
    ck_assert(is_sentinel_q(&out));
    /* one entry off by 2 tolerances */
    m = r;
    m.m[1][2] += 2.0 * ROT_MAT3_TOLERANCE;
    ck_assert_int_eq(rot_quat_from_mat3(&m, &out), ROT_EDOM);
    ck_assert(is_sentinel_q(&out));
    /* one entry off by a tenth of it: accepted, answer within ~1e-7 */
    m = r;
    m.m[1][2] += 0.1 * ROT_MAT3_TOLERANCE;
    ck_assert_int_eq(rot_quat_from_mat3(&m, &out), ROT_OK);
    ck_assert(t_quat_diff(&out, &q0) <= ROT_MAT3_TOLERANCE);
    out = sentinel_q();
    /* det < 0: -R and a reflection */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m.m[i][j] = -r.m[i][j];
    ck_assert_int_eq(rot_quat_from_mat3(&m, &out), ROT_EDOM);
    rot_mat3 refl = {{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}};
    ck_assert_int_eq(rot_quat_from_mat3(&refl, &out), ROT_EDOM);
    rot_mat3 swap = {{{0, 1, 0}, {1, 0, 0}, {0, 0, 1}}};
    ck_assert_int_eq(rot_quat_from_mat3(&swap, &out), ROT_EDOM);
    rot_mat3 zero = {{{0}}};
    ck_assert_int_eq(rot_quat_from_mat3(&zero, &out), ROT_EDOM);
    /* NaN / Inf anywhere */
    for (int k = 0; k < 9; k++) {
        m = r;
        m.m[k / 3][k % 3] = ROT_NAN;
        ck_assert_int_eq(rot_quat_from_mat3(&m, &out), ROT_EDOM);
        m.m[k / 3][k % 3] = -(double)INFINITY;
        ck_assert_int_eq(rot_quat_from_mat3(&m, &out), ROT_EDOM);
    }
    ck_assert(is_sentinel_q(&out));
}
END_TEST

START_TEST(test_random_round_trips)
{
    t_rng g = {3};
    for (int k = 0; k < 2000; k++) {
        rot_quat q = t_rng_quat(&g), q2;
        rot_mat3 m;
        rot_quat_to_mat3(&q, &m);
        ck_assert_int_eq(rot_quat_from_mat3(&m, &q2), ROT_OK);
        ck_assert(t_quat_diff(&q, &q2) <= 4 * EPS);
        rot_vec3 phi;
        rot_quat_to_rotvec(&q, &phi);
        ck_assert(t_vnorm(&phi) <= T_PI);
        rot_quat_from_rotvec(&phi, &q2);
        ck_assert(t_quat_diff(&q, &q2) <= 4 * EPS);
        rot_vec3 v = {t_rng_normal(&g), t_rng_normal(&g), t_rng_normal(&g)}, w1, w2;
        rot_quat_rotate(&q, &v, &w1);
        rot_mat3_apply(&m, &v, &w2);
        ck_assert(t_vec_diff(&w1, &w2) <= 8 * EPS * t_vnorm(&v));
    }
}
END_TEST

/* A subnormal vector part: the axis is the exact direction, not an
 * overflow (1/|v| is not representable; found in review). */
START_TEST(test_axis_angle_subnormal)
{
    const double tiny[] = {1e-320, 5e-324, 3e-310};
    for (int k = 0; k < 3; k++) {
        rot_quat q = {0.0, tiny[k], 0.0, 1.0};
        rot_vec3 axis;
        double angle;
        ck_assert_int_eq(rot_quat_to_axis_angle(&q, &axis, &angle), ROT_OK);
        ck_assert(axis.x == 0.0 && axis.y == 1.0 && axis.z == 0.0);
        /* angle = 2 atan(tiny) = 2 tiny exactly (tiny is far below ulp) */
        ck_assert(angle == 2.0 * tiny[k]);
    }
}
END_TEST

static Suite *quat_suite(void)
{
    Suite *s = suite_create("quat");
    ADD_CASE(s, test_from_rotvec_ref);
    ADD_CASE(s, test_from_rotvec_special);
    ADD_CASE(s, test_normalize_ref);
    ADD_CASE(s, test_to_rotvec_ref);
    ADD_CASE(s, test_to_mat3_ref);
    ADD_CASE(s, test_inverse_ref);
    ADD_CASE(s, test_decimal_scales);
    ADD_CASE(s, test_subnormal);
    ADD_CASE(s, test_norm_extremes);
    ADD_CASE(s, test_errors);
    ADD_CASE(s, test_strings);
    ADD_CASE(s, test_mul_closed_forms);
    ADD_CASE(s, test_mul_ref);
    ADD_CASE(s, test_mul_associative);
    ADD_CASE(s, test_rotate_ref);
    ADD_CASE(s, test_distance_ref);
    ADD_CASE(s, test_distance_special);
    ADD_CASE(s, test_axis_angle);
    ADD_CASE(s, test_to_axis_angle_ref);
    ADD_CASE(s, test_from_mat3_ref);
    ADD_CASE(s, test_from_mat3_refuses);
    ADD_CASE(s, test_random_round_trips);
    ADD_CASE(s, test_axis_angle_subnormal);
    return s;
}

int main(void)
{
    return t_run_suite(quat_suite());
}
