/* test_contract_curve.c -- the bad-input contract of the Curves (the kinds built from keys, STEP included):
 * README.md, section "Bad input: the contract", table "Curves (all five kinds)", one test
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
 * Curves
 * ==================================================================== */

static void curve_data(double *t, rot_quat *q)
{
    for (int i = 0; i < NK; i++) {
        t[i] = 0.5 * i;
        rot_quat a = rz(0.3 * i), b = rx(0.1 * i);
        rot_quat_mul(&a, &b, &q[i]);
    }
}

START_TEST(test_curve_create_args)
{
    double t[NK];
    rot_quat q[NK];
    curve_data(t, q);
    rot_curve *c;
    for (int k = 0; k < N_KINDS; k++) {
        rot_curve_kind kind = KINDS[k];
        sent(&c, sizeof c);
        ck_assert_int_eq(rot_curve_create(kind, NULL, q, NK, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create(kind, t, NULL, NK, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create(kind, t, q, NK, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create(kind, t, q, 0, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create_ex(kind, t, q, 0, NULL, &c), ROT_EINVAL);
        rot_curve_options o;
        ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
        o.version = 0;
        ck_assert_int_eq(rot_curve_create_ex(kind, t, q, NK, &o, &c), ROT_ENOTINIT);
        const int bad_end[2] = {-1, 3}, bad_tan[2] = {-1, 3}, bad_ext[2] = {-1, 4};
        for (int j = 0; j < 2; j++) {
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            o.end = (rot_curve_end)bad_end[j];
            ck_assert_msg(rot_curve_create_ex(kind, t, q, NK, &o, &c) == ROT_EINVAL,
                          "kind %d end %d", kind, bad_end[j]);
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            o.tangent = (rot_curve_tangent)bad_tan[j];
            ck_assert_int_eq(rot_curve_create_ex(kind, t, q, NK, &o, &c), ROT_EINVAL);
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            o.extrapolate = (rot_curve_extrapolate)bad_ext[j];
            ck_assert_int_eq(rot_curve_create_ex(kind, t, q, NK, &o, &c), ROT_EINVAL);
        }
        if (kind == ROT_CURVE_BEZIER || kind == ROT_CURVE_SQUAD || kind == ROT_CURVE_SPLINE) {
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            o.end = ROT_CURVE_END_PERIODIC;
            rot_quat qp[2] = {q[0], q[0]};
            ck_assert_int_eq(rot_curve_create_ex(kind, t, qp, 2, &o, &c), ROT_EINVAL);
            ck_assert_int_eq(rot_curve_create_ex(kind, t, qp, 1, &o, &c), ROT_EINVAL);
        }
        ck_assert(SENT_OK(c));
    }
    const int bad_kind[2] = {-1, ROT_CURVE_KIND_COUNT};
    for (int j = 0; j < 2; j++) {
        sent(&c, sizeof c);
        ck_assert_int_eq(rot_curve_create((rot_curve_kind)bad_kind[j], t, q, NK, &c), ROT_EINVAL);
        ck_assert(SENT_OK(c));
    }
}
END_TEST

/* NaN/Inf at each position of times; unsorted; duplicate (also -0.0 vs
 * 0.0); a spacing that overflows. */
START_TEST(test_curve_create_times)
{
    double t[NK], tc[NK];
    rot_quat q[NK], qcp[NK];
    curve_data(t, q);
    memcpy(qcp, q, sizeof q);
    rot_curve *c;
    for (int k = 0; k < N_KINDS; k++) {
        for (int i = 0; i < NK; i++) {
            for (int b = 0; b < 3; b++) {
                double tt[NK];
                memcpy(tt, t, sizeof t);
                tt[i] = BAD[b];
                memcpy(tc, tt, sizeof tt);
                sent(&c, sizeof c);
                ck_assert_msg(rot_curve_create(KINDS[k], tt, q, NK, &c) == ROT_EDOM,
                              "kind %d pos %d bad %d", k, i, b);
                ck_assert(SENT_OK(c));
                ck_assert(memcmp(tt, tc, sizeof tt) == 0 && memcmp(q, qcp, sizeof q) == 0);
            }
        }
        for (int i = 0; i + 1 < NK; i++) {
            double tt[NK];
            memcpy(tt, t, sizeof t);
            tt[i + 1] = tt[i]; /* duplicate */
            sent(&c, sizeof c);
            ck_assert_int_eq(rot_curve_create(KINDS[k], tt, q, NK, &c), ROT_EDOM);
            memcpy(tt, t, sizeof t);
            double x = tt[i];
            tt[i] = tt[i + 1];
            tt[i + 1] = x; /* swapped */
            ck_assert_int_eq(rot_curve_create(KINDS[k], tt, q, NK, &c), ROT_EDOM);
            ck_assert(SENT_OK(c));
        }
        double tz[2] = {-0.0, 0.0}, tz2[2] = {0.0, -0.0};
        sent(&c, sizeof c);
        ck_assert_int_eq(rot_curve_create(KINDS[k], tz, q, 2, &c), ROT_EDOM);
        ck_assert_int_eq(rot_curve_create(KINDS[k], tz2, q, 2, &c), ROT_EDOM);
        /* the spacing t1 - t0 overflows: ROT_EDOM */
        double tb[2] = {-1e308, 1e308};
        ck_assert_int_eq(rot_curve_create(KINDS[k], tb, q, 2, &c), ROT_EDOM);
        ck_assert(SENT_OK(c));
        /* -0.0 as a first time is an ordinary 0 */
        double tm[3] = {-0.0, 1.0, 2.0};
        ck_assert_int_eq(rot_curve_create(KINDS[k], tm, q, 3, &c), ROT_OK);
        rot_curve_free(c);
    }
}
END_TEST

START_TEST(test_curve_create_keys)
{
    double t[NK];
    rot_quat q[NK];
    curve_data(t, q);
    rot_curve *c;
    for (int k = 0; k < N_KINDS; k++) {
        for (int i = 0; i < NK; i++) {
            for (int b = 0; b < 4; b++) {
                for (int comp = 0; comp < 4; comp++) {
                    rot_quat qq[NK], qcp[NK];
                    memcpy(qq, q, sizeof q);
                    if (b == 3)
                        qq[i] = comp % 2 ? Q(0, 0, 0, 0) : Q(-0.0, -0.0, -0.0, -0.0);
                    else
                        *qc(&qq[i], comp) = BAD[b];
                    memcpy(qcp, qq, sizeof qq);
                    sent(&c, sizeof c);
                    ck_assert_msg(rot_curve_create(KINDS[k], t, qq, NK, &c) == ROT_EDOM,
                                  "kind %d key %d bad %d comp %d", k, i, b, comp);
                    ck_assert(SENT_OK(c));
                    ck_assert(memcmp(qq, qcp, sizeof qq) == 0);
                }
            }
        }
        /* Non-unit keys at any scale (and either sign): the curve passes
         * through the normalised keys (up to sign). */
        const double scales[] = {1e-300, -3.0, 1e300, 1e-310};
        rot_quat qs[NK], qcp[NK];
        for (int i = 0; i < NK; i++) {
            double s = scales[i % 4];
            qs[i] = Q(q[i].x * s, q[i].y * s, q[i].z * s, q[i].w * s);
        }
        memcpy(qcp, qs, sizeof qs);
        ck_assert_int_eq(rot_curve_create(KINDS[k], t, qs, NK, &c), ROT_OK);
        ck_assert(memcmp(qs, qcp, sizeof qs) == 0);
        for (int i = 0; i < NK; i++) {
            rot_quat o, r = q_ref(qs[i], q[i], scales[i % 4]), u;
            ck_assert_int_eq(rot_quat_normalize(&r, &u), ROT_OK);
            ck_assert_int_eq(rot_curve_eval(c, t[i], &o, NULL, NULL), ROT_OK);
            ck_assert_msg(t_quat_diff(&o, &u) < 1e-14, "kind %d key %d", k, i);
        }
        rot_curve_free(c);
    }
}
END_TEST

START_TEST(test_curve_create_end_conditions)
{
    double t[NK];
    rot_quat q[NK];
    curve_data(t, q);
    rot_curve *c;
    rot_curve_options o;
    for (int k = 0; k < N_KINDS; k++) {
        int uses_end = k == 1 || k == 2 || k == 3;
        for (int b = 0; b < 3; b++) {
            for (int i = 0; i < 6; i++) {
                ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
                o.end = ROT_CURVE_END_CLAMPED;
                *vc(i < 3 ? &o.omega_start : &o.omega_end, i % 3) = BAD[b];
                rot_curve_options ocp = o;
                sent(&c, sizeof c);
                rot_status st = rot_curve_create_ex(KINDS[k], t, q, NK, &o, &c);
                ck_assert(memcmp(&o, &ocp, sizeof o) == 0);
                if (uses_end) {
                    ck_assert_msg(st == ROT_EDOM, "kind %d clamped comp %d", k, i);
                    ck_assert(SENT_OK(c));
                } else {
                    /* SLERP and SPLINE_RECURSIVE ignore the end condition */
                    ck_assert_int_eq(st, ROT_OK);
                    rot_curve_free(c);
                }
            }
        }
        /* PERIODIC keys that do not close */
        ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
        o.end = ROT_CURVE_END_PERIODIC;
        sent(&c, sizeof c);
        rot_status st = rot_curve_create_ex(KINDS[k], t, q, NK, &o, &c);
        if (uses_end) {
            ck_assert_int_eq(st, ROT_EDOM);
            ck_assert(SENT_OK(c));
        } else {
            ck_assert_int_eq(st, ROT_OK);
            rot_curve_free(c);
        }
    }
}
END_TEST

/* Knot spacings: below ROT_CURVE_MIN_SPACING (a subnormal one too) the
 * header says ROT_ERANGE with *out untouched; just above it the curve is
 * built and evaluates to a unit quaternion with finite rates, or refuses
 * with ROT_ERANGE (rates that overflow). */
START_TEST(test_curve_spacing)
{
    rot_quat q[3] = {rz(0.0), rz(0.2), rz(0.4)};
    const double small[3] = {D_SUB, 1e-300, 0.5 * ROT_CURVE_MIN_SPACING};
    for (int k = 0; k < N_KINDS; k++) {
        for (int j = 0; j < 3; j++) {
            double t[3] = {0.0, small[j], 1.0};
            rot_curve *c;
            sent(&c, sizeof c);
            ck_assert_msg(rot_curve_create(KINDS[k], t, q, 3, &c) == ROT_ERANGE,
                          "kind %d spacing %g", k, small[j]);
            ck_assert(SENT_OK(c));
        }
        double t[3] = {0.0, 2.0 * ROT_CURVE_MIN_SPACING, 1.0};
        rot_curve *c;
        sent(&c, sizeof c);
        rot_status st = rot_curve_create(KINDS[k], t, q, 3, &c);
        if (st != ROT_OK) {
            /* ROT_ENOCONV is a documented status of SPLINE (observed here:
             * spacing ratio 5e149) */
            ck_assert_msg(st == ROT_ERANGE || (KINDS[k] == ROT_CURVE_SPLINE && st == ROT_ENOCONV),
                          "kind %d: status %d", k, st);
            ck_assert(SENT_OK(c));
            continue;
        }
        const double ts[] = {0.0, ROT_CURVE_MIN_SPACING, 0.5, 1.0};
        for (int j = 0; j < 4; j++) {
            rot_quat o;
            rot_vec3 w, a;
            ck_assert_int_eq(rot_curve_eval(c, ts[j], &o, &w, &a), ROT_OK);
            ck_assert_msg(unit_q(o) && finite_v(w) && finite_v(a),
                          "kind %d at t = %g: q = (%g %g %g %g), omega.z = %g, alpha.z = %g",
                          k, ts[j], o.x, o.y, o.z, o.w, w.z, a.z);
        }
        rot_curve_free(c);
    }
}
END_TEST

static rot_curve *make_curve(rot_curve_kind kind, rot_curve_extrapolate ex, size_t n)
{
    double t[NK];
    rot_quat q[NK];
    curve_data(t, q);
    rot_curve_options o;
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.extrapolate = ex;
    rot_curve *c = NULL;
    ck_assert_int_eq(rot_curve_create_ex(kind, t, q, n, &o, &c), ROT_OK);
    return c;
}

START_TEST(test_curve_eval)
{
    for (int k = 0; k < N_KINDS; k++) {
        for (int ex = 0; ex < 4; ex++) { /* CLAMP, EXTEND, ERROR, LOOP */
            rot_curve *c = make_curve(KINDS[k], (rot_curve_extrapolate)ex, NK);
            rot_quat q;
            rot_vec3 w, a;
            sent(&q, sizeof q);
            sent(&w, sizeof w);
            sent(&a, sizeof a);
            ck_assert_int_eq(rot_curve_eval(NULL, 0.5, &q, &w, &a), ROT_EINVAL);
            ck_assert_int_eq(rot_curve_eval(c, 0.5, NULL, &w, &a), ROT_EINVAL);
            for (int b = 0; b < 3; b++)
                ck_assert_int_eq(rot_curve_eval(c, BAD[b], &q, &w, &a), ROT_EDOM);
            double t0, t1;
            rot_curve_domain(c, &t0, &t1);
            /* the end segments are 0.5 long */
            const double far = 0.5 * ROT_CURVE_EXTEND_MAX;
            const double outside[6] = {t0 - 1.0, nextafter(t0, -1.0), nextafter(t1, 10.0),
                                       t1 + 1e300, t0 - 2.0 * far, t1 + 2.0 * far};
            for (int j = 0; j < 6; j++) {
                rot_status st = rot_curve_eval(c, outside[j], &q, &w, &a);
                if (ex == ROT_CURVE_EXTRAPOLATE_ERROR) {
                    ck_assert_int_eq(st, ROT_EDOM);
                } else if (ex == ROT_CURVE_EXTRAPOLATE_EXTEND && j >= 3) {
                    ck_assert_msg(st == ROT_ERANGE, "kind %d t = %g: status %d", k,
                                  outside[j], st);
                } else {
                    ck_assert_int_eq(st, ROT_OK);
                    ck_assert(unit_q(q));
                    sent(&q, sizeof q);
                    sent(&w, sizeof w);
                    sent(&a, sizeof a);
                }
            }
            ck_assert(SENT_OK(q) && SENT_OK(w) && SENT_OK(a));
            /* -0.0 at t0 = 0 is inside the domain; omega/alpha may be NULL */
            ck_assert_int_eq(rot_curve_eval(c, -0.0, &q, NULL, NULL), ROT_OK);
            ck_assert(unit_q(q));
            rot_curve_free(c);
        }
        /* one key: constant; under ERROR only t0 is accepted */
        rot_curve *c1 = make_curve(KINDS[k], ROT_CURVE_EXTRAPOLATE_ERROR, 1);
        rot_quat q;
        sent(&q, sizeof q);
        ck_assert_int_eq(rot_curve_eval(c1, 0.5, &q, NULL, NULL), ROT_EDOM);
        ck_assert(SENT_OK(q));
        ck_assert_int_eq(rot_curve_eval(c1, 0.0, &q, NULL, NULL), ROT_OK);
        rot_curve_free(c1);
    }
}
END_TEST

START_TEST(test_curve_eval_n)
{
    for (int k = 0; k < N_KINDS; k++) {
        rot_curve *c = make_curve(KINDS[k], ROT_CURVE_EXTRAPOLATE_ERROR, NK);
        double t[6] = {0.1, 0.7, 1.3, 1.9, 0.2, 0.2}; /* unsorted, duplicate */
        double tc[6];
        memcpy(tc, t, sizeof t);
        rot_quat q[6];
        rot_vec3 w[6], a[6];
        ck_assert_int_eq(rot_curve_eval_n(NULL, NULL, 0, NULL, NULL, NULL), ROT_OK);
        sent(q, sizeof q);
        sent(w, sizeof w);
        sent(a, sizeof a);
        ck_assert_int_eq(rot_curve_eval_n(c, t, 0, q, w, a), ROT_OK);
        ck_assert_int_eq(rot_curve_eval_n(NULL, t, 6, q, w, a), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_eval_n(c, NULL, 6, q, w, a), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_eval_n(c, t, 6, NULL, w, a), ROT_EINVAL);
        for (int i = 0; i < 6; i++) {
            for (int b = 0; b < 4; b++) {
                double tt[6];
                memcpy(tt, t, sizeof t);
                tt[i] = b < 3 ? BAD[b] : 5.0; /* 5.0: outside under ERROR */
                ck_assert_int_eq(rot_curve_eval_n(c, tt, 6, q, w, a), ROT_EDOM);
            }
        }
        ck_assert(is_sent(q, sizeof q) && is_sent(w, sizeof w) && is_sent(a, sizeof a));
        ck_assert_int_eq(rot_curve_eval_n(c, t, 6, q, w, a), ROT_OK);
        ck_assert(memcmp(t, tc, sizeof t) == 0);
        for (int i = 0; i < 6; i++) {
            rot_quat q1;
            rot_vec3 w1, a1;
            ck_assert_int_eq(rot_curve_eval(c, t[i], &q1, &w1, &a1), ROT_OK);
            ck_assert(t_quat_diff(&q1, &q[i]) < 1e-15 && t_vec_diff(&w1, &w[i]) < 1e-12 &&
                      t_vec_diff(&a1, &a[i]) < 1e-9);
        }
        rot_curve_free(c);
    }
}
END_TEST

START_TEST(test_curve_null_getters)
{
    rot_curve_free(NULL);
    ck_assert_int_eq(rot_curve_options_init(NULL, ROT_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_get_kind(NULL), 0);
    ck_assert_uint_eq(rot_curve_key_count(NULL), 0);
    ck_assert_uint_eq(rot_curve_memory(NULL), 0);
    double t0, t1;
    sent(&t0, sizeof t0);
    sent(&t1, sizeof t1);
    rot_curve_domain(NULL, &t0, &t1);
    ck_assert(SENT_OK(t0) && SENT_OK(t1));
    rot_curve *c = make_curve(ROT_CURVE_SPLINE, ROT_CURVE_EXTRAPOLATE_CLAMP, NK);
    rot_curve_domain(c, NULL, &t1);
    ck_assert(t1 == 2.0);
    rot_curve_domain(c, &t0, NULL);
    ck_assert(t0 == 0.0);
    rot_curve_domain(c, NULL, NULL);
    rot_curve_free(c);
    /* On real curves: the kind, n, the domain, and the memory bound of the
     * implementation notes (a 96-byte header, then 72 bytes per key for
     * SLERP, 120 for BEZIER/SQUAD and the splines; STEP stores the knots
     * and keys only, 48 bytes per key). */
    const size_t per_key[N_KINDS] = {72, 120, 120, 120, 120, 48};
    for (int k = 0; k < N_KINDS; k++) {
        for (size_t n = 1; n <= NK; n += 2) {
            c = make_curve(KINDS[k], ROT_CURVE_EXTRAPOLATE_CLAMP, n);
            ck_assert_int_eq(rot_curve_get_kind(c), KINDS[k]);
            ck_assert_uint_eq(rot_curve_key_count(c), n);
            rot_curve_domain(c, &t0, &t1);
            ck_assert(t0 == 0.0 && t1 == 0.5 * (double)(n - 1));
            size_t mem = rot_curve_memory(c);
            ck_assert_msg(mem > 0 && mem <= 96 + per_key[k] * n, "kind %d n %zu: %zu bytes", k,
                          n, mem);
            rot_curve_free(c);
        }
    }
}
END_TEST

static int child_curve_create(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int k = 0; k < N_KINDS; k++) {
        rot_curve *c;
        sent(&c, sizeof c);
        rot_status st = rot_curve_create(KINDS[k], s.t, s.q, n, &c);
        if (st != ROT_EINVAL || !SENT_OK(c)) {
            fprintf(stderr, "rot_curve_create kind %d n = %zu: status %d\n", k, n, st);
            ok = 0;
        }
    }
    return ok;
}

static int child_curve_eval_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_curve *c = NULL;
    if (rot_curve_create(ROT_CURVE_SPLINE, s.t, s.q, 3, &c) != ROT_OK)
        return 0;
    rot_status st = rot_curve_eval_n(c, s.t, n, s.out, NULL, NULL);
    rot_curve_free(c);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_curve_eval_n n = %zu: status %d\n", n, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

/* The other creators check the curve's own size before reading anything:
 * rot_curve_create_hermite read its rates first (48 n bytes checked, 168 n
 * needed: a crash in guarded memory), rot_curve_create_f32 allocated its
 * copy first (ROT_ENOMEM instead of ROT_EINVAL). */
static int child_curve_huge_others(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    guarded gr, gf, gk;
    rot_vec3 *rates = guard_tail(3 * sizeof(rot_vec3), &gr);
    float *ft = guard_tail(3 * sizeof(float), &gf);
    float *fk = guard_tail(12 * sizeof(float), &gk);
    if (!rates || !ft || !fk)
        return 0;
    int ok = 1;
    rot_curve *c;
    sent(&c, sizeof c);
    rot_status st = rot_curve_create_hermite(s.t, s.q, rates, rates, n, NULL, &c);
    if (st != ROT_EINVAL || !SENT_OK(c)) {
        fprintf(stderr, "rot_curve_create_hermite n = %zu: status %d\n", n, st);
        ok = 0;
    }
    /* f32: only where the curve's 120 n bytes overflow (below, 40 n bytes
     * of copy may simply not be available: ROT_ENOMEM is right there) */
    st = n > SIZE_MAX / 120 ? rot_curve_create_f32(ROT_CURVE_SPLINE, ft, fk, n, NULL, &c)
                            : ROT_EINVAL;
    if (st != ROT_EINVAL || !SENT_OK(c)) {
        fprintf(stderr, "rot_curve_create_f32 n = %zu: status %d\n", n, st);
        ok = 0;
    }
    return ok;
}

START_TEST(test_curve_huge_create_others)
{
    CHECK_HUGE(child_curve_huge_others, 160);
    CHECK_HUGE(child_curve_huge_others, 100);
}
END_TEST

START_TEST(test_curve_huge_create)
{
    /* Header: "an n whose storage overflows size_t (checked before the
     * arrays are read)" is ROT_EINVAL. */
    CHECK_HUGE(child_curve_create, sizeof(rot_quat));
}
END_TEST

START_TEST(test_curve_huge_eval_n)
{
    /* Header: an n whose byte count overflows size_t is ROT_EINVAL. */
    CHECK_HUGE(child_curve_eval_n, sizeof(rot_quat));
}
END_TEST

/* EXTEND with absurd clamped rates (1e154 and 1e304 rad per time unit, the
 * fuzzer's find): the continued cubic overflows long before
 * ROT_CURVE_EXTEND_MAX lengths. Wherever eval returns ROT_OK the rotation is
 * unit; beyond the reach it is ROT_ERANGE with outputs untouched, never a
 * NaN rotation. eval_n refuses the same times. */
START_TEST(test_curve_extend_overflow)
{
    const double t[3] = {9.0926826211441961e-304, 3.125e-05, 0.06253125};
    rot_quat q[3];
    for (int i = 0; i < 3; i++)
        q[i] = (rot_quat){0.0711144211259522, 0.0545440705723323, 0.0766378713104922,
                          -0.99302281955366845};
    rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
    o.end = ROT_CURVE_END_CLAMPED;
    o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
    o.omega_start = (rot_vec3){-2.68156e+154, 1.43299e-279, 3.22571e-319};
    o.omega_end = (rot_vec3){7.74518e-121, 2.11992e-314, -3.58205e+304};
    const rot_curve_kind kinds[3] = {ROT_CURVE_SPLINE, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};
    int refused = 0;
    for (int k = 0; k < 3; k++) {
        rot_curve *c = NULL;
        rot_status st = rot_curve_create_ex(kinds[k], t, q, 3, &o, &c);
        if (st != ROT_OK) {
            ck_assert_int_eq(st, ROT_ERANGE);
            continue;
        }
        for (int j = -40; j <= 40; j++) {
            double tt = j < 0 ? t[0] - ldexp(1.0, -j) * 1e-6 : t[2] + ldexp(1.0, j) * 1e-6;
            rot_quat r;
            rot_vec3 w, a;
            sent(&r, sizeof r);
            sent(&w, sizeof w);
            sent(&a, sizeof a);
            st = rot_curve_eval(c, tt, &r, &w, &a);
            rot_quat rn;
            sent(&rn, sizeof rn);
            rot_status stn = rot_curve_eval_n(c, &tt, 1, &rn, NULL, NULL);
            ck_assert_int_eq(stn, st);
            if (st == ROT_OK) {
                ck_assert(unit_q(r) && unit_q(rn));
            } else {
                ck_assert_int_eq(st, ROT_ERANGE);
                ck_assert(SENT_OK(r) && SENT_OK(w) && SENT_OK(a) && SENT_OK(rn));
                refused++;
            }
        }
        rot_curve_free(c);
    }
    ck_assert_int_gt(refused, 0);
}
END_TEST

/* The version-2 option values are checked where they apply: tension,
 * continuity and bias with the TCB rule, periodic_tolerance with PERIODIC
 * ends (ROT_EDOM, *out untouched); elsewhere they are ignored. */
START_TEST(test_curve_v2_option_values)
{
    const double t[4] = {0, 1, 2, 3};
    rot_quat q[4];
    for (int i = 0; i < 4; i++)
        q[i] = (rot_quat){0, 0, sin(0.2 * i), cos(0.2 * i)};
    q[3] = q[0];
    const double bad[3] = {2.0, -1.5, (double)NAN};
    for (int j = 0; j < 3; j++)
        for (int f = 0; f < 3; f++) {
            rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
            double *field = f == 0 ? &o.tension : f == 1 ? &o.continuity : &o.bias;
            *field = bad[j];
            rot_curve *c = NULL;
            ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_BEZIER, t, q, 4, &o, &c), ROT_OK);
            rot_curve_free(c);
            o.tangent = ROT_CURVE_TANGENT_TCB;
            c = (rot_curve *)&o;
            ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_BEZIER, t, q, 4, &o, &c), ROT_EDOM);
            ck_assert_ptr_eq(c, (rot_curve *)&o);
        }
    const double badtol[3] = {-1e-9, (double)INFINITY, (double)NAN};
    for (int j = 0; j < 3; j++) {
        rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
        o.periodic_tolerance = badtol[j];
        rot_curve *c = NULL;
        ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SPLINE, t, q, 4, &o, &c), ROT_OK);
        rot_curve_free(c);
        o.end = ROT_CURVE_END_PERIODIC;
        c = (rot_curve *)&o;
        ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SPLINE, t, q, 4, &o, &c), ROT_EDOM);
        ck_assert_ptr_eq(c, (rot_curve *)&o);
    }
}
END_TEST

/* ======================================================================
 * Suite
 * ==================================================================== */

static Suite *contract_curve_suite(void)
{
    Suite *s = suite_create("contract_curve");
    ADD_CASE_T(s, test_curve_create_args, 120);
    ADD_CASE_T(s, test_curve_extend_overflow, 120);
    ADD_CASE_T(s, test_curve_v2_option_values, 120);
    ADD_CASE_T(s, test_curve_huge_create_others, 120);
    ADD_CASE_T(s, test_curve_create_times, 120);
    ADD_CASE_T(s, test_curve_create_keys, 120);
    ADD_CASE_T(s, test_curve_create_end_conditions, 120);
    ADD_CASE_T(s, test_curve_spacing, 120);
    ADD_CASE_T(s, test_curve_eval, 120);
    ADD_CASE_T(s, test_curve_eval_n, 120);
    ADD_CASE_T(s, test_curve_null_getters, 120);
    ADD_CASE_T(s, test_curve_huge_create, 120);
    ADD_CASE_T(s, test_curve_huge_eval_n, 120);
    return s;
}

int main(void)
{
    return t_run_suite(contract_curve_suite());
}
