/*
 * test_numerics.c -- the one numerics layer (src/numerics.h): the
 * properties the rest of the library builds on, checked against closed
 * forms.
 *   - conj(q) q and q conj(q) are EXACTLY the identity (times |q|^2), so
 *     curves through identical keys are exactly constant;
 *   - the no-flip slerp near and at antipodal inputs is finite, unit and on
 *     its arc (the great circle from a to b at uniform speed), for t inside
 *     and outside [0, 1] (the regression of issue 10: NaN at t = 1.5 and
 *     `a` at t = 0.5 for b = -(1 - 2^-52) a);
 *   - the canonical sign is odd under negation, signed zeros included;
 *   - Exp of a rotation vector and Log of the result round-trip, and Exp
 *     matches the closed form (sin(theta/2) n, cos(theta/2)) on both sides
 *     of the polynomial/libm switch at theta = pi.
 */
#include "testutil.h"

#include <float.h>
#include "numerics.h"
#include "testutil_case.h"

static rot_quat rand_quat(t_rng *r, double scale)
{
    rot_quat q = {t_rng_normal(r), t_rng_normal(r), t_rng_normal(r), t_rng_normal(r)};
    double n = sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) / scale;
    q.x /= n; q.y /= n; q.z /= n; q.w /= n;
    return q;
}

START_TEST(conj_times_q_is_exactly_identity)
{
    t_rng r = {101};
    static const double scales[] = {1.0, 1e-3, 7.5, 1e100, 1e-100};
    for (int i = 0; i < 20000; i++) {
        rot_quat q = rand_quat(&r, scales[i % 5]), c, p1, p2;
        rot_quat_conj(&q, &c);
        rot_quat_mul(&c, &q, &p1);
        rot_quat_mul(&q, &c, &p2);
        ck_assert_msg(p1.x == 0.0 && p1.y == 0.0 && p1.z == 0.0, "conj(q) q vec (%g %g %g)",
                      p1.x, p1.y, p1.z);
        ck_assert_msg(p2.x == 0.0 && p2.y == 0.0 && p2.z == 0.0, "q conj(q) vec (%g %g %g)",
                      p2.x, p2.y, p2.z);
        ck_assert(p1.w > 0.0 && p2.w > 0.0);
        /* and so Log of it is exactly the zero vector */
        rot_vec3 v;
        rot_quat_to_rotvec(&p1, &v);
        ck_assert(v.x == 0.0 && v.y == 0.0 && v.z == 0.0);
    }
}
END_TEST

/* The no-flip arc from unit a to unit b = -a (1 - 2^-52): the same rotation
 * as -a, so the arc from a to b is a half great circle of S^3 (a full turn
 * of the rotation); at parameter t the result is at angle pi t from a on
 * it: a . r = cos(pi t), |r| = 1, for every finite t. */
START_TEST(no_flip_near_antipodal_on_its_arc)
{
    t_rng r = {7};
    static const double ts[] = {-0.5, 0.0, 1e-9, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.25};
    for (int i = 0; i < 200; i++) {
        rot_quat a = rand_quat(&r, 1.0);
        double k = -(1.0 - 0x1p-52);
        rot_quat b = {k * a.x, k * a.y, k * a.z, k * a.w};
        if (i == 0) { /* the exact antipode too */
            b.x = -a.x; b.y = -a.y; b.z = -a.z; b.w = -a.w;
        }
        for (size_t j = 0; j < sizeof ts / sizeof ts[0]; j++) {
            double t = ts[j];
            rot_quat o;
            rot_slerp_no_flip(&a, &b, t, &o);
            ck_assert_msg(isfinite(o.x) && isfinite(o.y) && isfinite(o.z) && isfinite(o.w),
                          "no-flip NaN at t %g", t);
            double n = sqrt(o.x * o.x + o.y * o.y + o.z * o.z + o.w * o.w);
            if (t != 1.0) /* t = 1 returns b as given, |b| = 1 - 2^-52 */
                ck_assert_msg(fabs(n - 1.0) <= 4e-16, "norm %.17g at t %g", n, t);
            double d = a.x * o.x + a.y * o.y + a.z * o.z + a.w * o.w;
            ck_assert_msg(fabs(d - cos(T_PI * t)) <= 2e-15, "a.r %.17g, want cos(pi %g) = %.17g",
                          d, t, cos(T_PI * t));
        }
        rot_quat o;
        rot_slerp_no_flip(&a, &b, 0.0, &o);
        ck_assert(memcmp(&o, &a, sizeof o) == 0);
        rot_slerp_no_flip(&a, &b, 1.0, &o);
        ck_assert(memcmp(&o, &b, sizeof o) == 0);
    }
}
END_TEST

/* b a tiny rotation delta past the antipode of a: b = -(a Exp(delta)) =
 * a Exp(delta - 2 pi delta/|delta|). The no-flip arc then turns by
 * 2 pi - |delta| in all, so a . r = cos(t (pi - |delta|/2)); its axis is
 * ill-conditioned (set by the rounding of vec(a^* b)), which this does not
 * test. */
START_TEST(no_flip_just_past_antipodal)
{
    t_rng r = {8};
    static const double ds[] = {1e-15, 1e-12, 1.9e-10, 2.1e-10, 1e-8, 1e-4};
    static const double ts[] = {-0.5, 0.3, 0.5, 0.9, 1.5};
    for (int i = 0; i < 100; i++) {
        rot_quat a = rand_quat(&r, 1.0);
        for (size_t k = 0; k < sizeof ds / sizeof ds[0]; k++) {
            rot_vec3 dl = {t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r)};
            double s = ds[k] / t_vnorm(&dl);
            dl.x *= s; dl.y *= s; dl.z *= s;
            rot_quat e, b;
            rot_quat_from_rotvec(&dl, &e);
            rot_quat_mul(&a, &e, &b);
            b.x = -b.x; b.y = -b.y; b.z = -b.z; b.w = -b.w;
            for (size_t j = 0; j < sizeof ts / sizeof ts[0]; j++) {
                double t = ts[j];
                rot_quat o;
                rot_slerp_no_flip(&a, &b, t, &o);
                double n = sqrt(o.x * o.x + o.y * o.y + o.z * o.z + o.w * o.w);
                ck_assert_msg(fabs(n - 1.0) <= 4e-16, "norm %.17g", n);
                double d = a.x * o.x + a.y * o.y + a.z * o.z + a.w * o.w;
                double want = cos(t * (T_PI - 0.5 * ds[k]));
                ck_assert_msg(fabs(d - want) <= 4e-15, "delta %g t %g: a.r %.17g want %.17g",
                              ds[k], t, d, want);
            }
        }
    }
}
END_TEST

START_TEST(canonical_sign_is_odd)
{
    static const double vals[] = {0.0, -0.0, 1.0, -1.0, 1e-300, -2.5};
    int nv = (int)(sizeof vals / sizeof vals[0]);
    for (int i = 0; i < nv; i++)
        for (int j = 0; j < nv; j++)
            for (int k = 0; k < nv; k++)
                for (int l = 0; l < nv; l++) {
                    rot_quat q = {vals[i], vals[j], vals[k], vals[l]};
                    rot_quat m = {-q.x, -q.y, -q.z, -q.w};
                    int zero = q.x == 0 && q.y == 0 && q.z == 0 && q.w == 0;
                    if (zero)
                        continue;
                    ck_assert(rot_i_canon_sign(m) == -rot_i_canon_sign(q));
                    rot_quat c1 = rot_i_quat_canonical(q), c2 = rot_i_quat_canonical(m);
                    ck_assert(c1.x == c2.x && c1.y == c2.y && c1.z == c2.z && c1.w == c2.w);
                    ck_assert(!(c1.w < 0.0));
                }
}
END_TEST

/* Exp against (sin(theta/2) n, cos(theta/2)) with libm, across theta = pi
 * (the switch from polynomials to libm) and at 0, tiny and huge angles. */
START_TEST(exp_closed_form_and_log_round_trip)
{
    t_rng r = {9};
    static const double ths[] = {0.0, 1e-300, 1e-12, 1e-4, 0.5, 3.1, T_PI - 1e-12, T_PI,
                                 T_PI + 1e-12, 3.2, 6.0, 1e6};
    for (int i = 0; i < 2000; i++) {
        rot_vec3 n = {t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r)};
        double nn = t_vnorm(&n);
        n.x /= nn; n.y /= nn; n.z /= nn;
        double th = ths[i % (int)(sizeof ths / sizeof ths[0])];
        rot_vec3 v = {th * n.x, th * n.y, th * n.z};
        rot_quat q = rot_i_quat_exp(v);
        /* reference from the double v itself, in long double (80-bit on
         * x86-64, 128-bit on aarch64 Linux; test_accuracy has the sweep
         * that does not depend on long double) */
        long double lx = (long double)v.x, ly = (long double)v.y, lz = (long double)v.z;
        long double tl = sqrtl(lx * lx + ly * ly + lz * lz);
        long double sl = tl > 0 ? sinl(tl / 2) / tl : 0.5L, cl = cosl(tl / 2);
        long double rx = sl * lx, ry = sl * ly, rz = sl * lz;
        double e = (double)fmaxl(fmaxl(fabsl((long double)q.x - rx), fabsl((long double)q.y - ry)),
                                 fmaxl(fabsl((long double)q.z - rz), fabsl((long double)q.w - cl)));
        ck_assert_msg(e <= (th > 10 ? 1e-9 : 2 * DBL_EPSILON), "Exp theta %g err %g", th, e);
        if (th <= T_PI - 1e-9) {
            rot_vec3 b = rot_i_quat_log(q);
            ck_assert_msg(t_vec_diff(&b, &v) <= 4e-16 * fmax(th, 1e-300) + 1e-320,
                          "Log(Exp) theta %g err %g", th, t_vec_diff(&b, &v));
        }
    }
}
END_TEST

/* rot_i_inv_sqrt_near_unit(e) = 1 - e/2 + 3e^2/8 against 1/sqrt(1 + e) in
 * long double (independent: libm's sqrtl), over |e| <= ROT_I_NEAR_UNIT:
 * the truncated series (an alternating series with decreasing terms: the
 * tail is below 5|e|^3/16 <= 2.8e-19) plus the evaluation's rounding stay
 * within 0.51 ulp of the result, so the normalisation is as good as
 * 1/sqrt(s) correctly rounded up to a hundredth of an ulp. Where long
 * double is no wider than double the reference cannot resolve this and
 * the test only checks 1 ulp. */
START_TEST(inv_sqrt_near_unit_within_half_ulp)
{
    t_rng r = {77};
    double lim = LDBL_MANT_DIG >= 64 ? 0.51 : 1.0, worst = 0.0;
    for (int k = 0; k < 200000; k++) {
        double e;
        if (k < 8) {
            static const double edge[8] = {0.0, ROT_I_NEAR_UNIT, -ROT_I_NEAR_UNIT,
                                           8 * DBL_EPSILON, -8 * DBL_EPSILON, DBL_EPSILON,
                                           0x1p-21, -0x1p-21};
            e = edge[k];
        } else {
            /* uniform in [-2^-20, 2^-20], and log-uniform magnitudes */
            double u = 2.0 * t_rng_uniform(&r) - 1.0;
            e = (k % 2) ? u * ROT_I_NEAR_UNIT
                        : copysign(ROT_I_NEAR_UNIT * pow(2.0, -33.0 * t_rng_uniform(&r)), u);
        }
        double y = rot_i_inv_sqrt_near_unit(e);
        long double ref = 1.0L / sqrtl(1.0L + (long double)e);
        double ulp = nextafter(y, 2.0) - y;
        double err = (double)fabsl((long double)y - ref) / ulp;
        worst = fmax(worst, err);
        ck_assert_msg(err <= lim, "e = %a: %.3f ulp", e, err);
    }
    ck_assert(worst > 0.0); /* the reference resolves below an ulp */
}
END_TEST

static Suite *numerics_suite(void)
{
    Suite *s = suite_create("numerics");
    ADD_CASE(s, conj_times_q_is_exactly_identity);
    ADD_CASE(s, no_flip_near_antipodal_on_its_arc);
    ADD_CASE(s, no_flip_just_past_antipodal);
    ADD_CASE(s, canonical_sign_is_odd);
    ADD_CASE(s, exp_closed_form_and_log_round_trip);
    ADD_CASE(s, inv_sqrt_near_unit_within_half_ulp);
    return s;
}

int main(void)
{
    return t_run_suite(numerics_suite());
}
