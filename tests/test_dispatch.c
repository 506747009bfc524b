/* test_dispatch.c -- the run-time choice of the SIMD target
 * (src/simd/dispatch.h) and the batch kernels under each forced target,
 * against the scalar reference (bit for bit where the header promises it)
 * and against a long-double transcription of Shoemake's formula. */
#include "testutil.h"
#include "testutil_case.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "simd/dispatch.h"

/* The CPU's own answer, independent of the library's detection (x86 GCC /
 * Clang only; elsewhere AVX2 must be unavailable). */
static int cpu_avx2_fma(void)
{
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
    return 0;
#endif
}

START_TEST(test_targets_and_names)
{
    ck_assert(rot_i_isa_available(ROT_I_ISA_SCALAR));
    ck_assert(!rot_i_isa_available(ROT_I_ISA_COUNT));
    ck_assert_str_eq(rot_i_isa_name(ROT_I_ISA_SCALAR), "scalar");
    ck_assert_str_eq(rot_i_isa_name(ROT_I_ISA_SSE2), "sse2");
    ck_assert_str_eq(rot_i_isa_name(ROT_I_ISA_AVX2), "avx2");
    ck_assert_ptr_null(rot_i_isa_name(ROT_I_ISA_COUNT));
    /* AVX2 is offered only where the CPU has it */
    if (rot_i_isa_available(ROT_I_ISA_AVX2))
        ck_assert(cpu_avx2_fma());
#if defined(__x86_64__)
    /* SSE2 is offered exactly when it is built (not with ROTKIT_NO_SIMD or
     * ROTKIT_NO_SSE2, the generic-vector leg of CI) */
    ck_assert_int_eq(!!rot_i_isa_available(ROT_I_ISA_SSE2), ROT_I_BUILD_SSE2);
#endif
    /* the default is the best available target below the ROTKIT_ISA cap */
    rot_i_isa_reset();
    const char *env = getenv("ROTKIT_ISA");
    rot_i_isa_t cap = ROT_I_ISA_AVX2;
    if (env && !strcmp(env, "scalar"))
        cap = ROT_I_ISA_SCALAR;
    else if (env && !strcmp(env, "sse2"))
        cap = ROT_I_ISA_SSE2;
    rot_i_isa_t want = ROT_I_ISA_SCALAR;
    for (int i = (int)cap; i > 0; i--)
        if (rot_i_isa_available((rot_i_isa_t)i)) {
            want = (rot_i_isa_t)i;
            break;
        }
    ck_assert_int_eq((int)rot_i_isa(), (int)want);
    ck_assert_str_eq(rot_simd_target(), rot_i_isa_name(want));
}
END_TEST

START_TEST(test_force_hook)
{
    for (int i = 0; i < (int)ROT_I_ISA_COUNT; i++) {
        rot_i_isa_t prev = rot_i_isa();
        int ok = rot_i_isa_force((rot_i_isa_t)i);
        ck_assert_int_eq(ok, rot_i_isa_available((rot_i_isa_t)i));
        ck_assert_int_eq((int)rot_i_isa(), ok ? i : (int)prev);
    }
    ck_assert(!rot_i_isa_force(ROT_I_ISA_COUNT));
    ck_assert(!rot_i_isa_force((rot_i_isa_t)-1));
    rot_i_isa_reset();
}
END_TEST

/* Shoemake's formula in long double, transcribed independently of the
 * library (acos form; the 4-D angle from a to the flipped b): the
 * reference of the batch kernels. */
static void slerp_ld(const rot_quat *a, const rot_quat *b, double t, long double o[4])
{
    long double A[4] = {(long double)a->x, (long double)a->y, (long double)a->z, (long double)a->w};
    long double B[4] = {(long double)b->x, (long double)b->y, (long double)b->z, (long double)b->w};
    long double na = 0, nb = 0, d = 0;
    for (int k = 0; k < 4; k++) {
        na += A[k] * A[k];
        nb += B[k] * B[k];
    }
    na = sqrtl(na);
    nb = sqrtl(nb);
    for (int k = 0; k < 4; k++) {
        A[k] /= na;
        B[k] /= nb;
        d += A[k] * B[k];
    }
    if (d < 0) {
        for (int k = 0; k < 4; k++)
            B[k] = -B[k];
        d = -d;
    }
    /* the angle from |B - A| and |B + A| (accurate at every angle) */
    long double m = 0, p = 0;
    for (int k = 0; k < 4; k++) {
        m += (B[k] - A[k]) * (B[k] - A[k]);
        p += (B[k] + A[k]) * (B[k] + A[k]);
    }
    long double W = 2.0L * atan2l(sqrtl(m), sqrtl(p)), T = (long double)t;
    long double wa, wb;
    if (W < 1e-300L) {
        wa = 1.0L - T;
        wb = T;
    } else {
        wa = sinl((1.0L - T) * W) / sinl(W);
        wb = sinl(T * W) / sinl(W);
    }
    for (int k = 0; k < 4; k++)
        o[k] = wa * A[k] + wb * B[k];
}

/* Pairs over the hard classes: random, tiny angles (1e-12 .. 1e-2), near
 * the half turn (a.b near 0, both signs), b = a and b = -a, float-rounded
 * (not unit to 8 eps: the scalar fallback inside a group), t in (0, 1),
 * at the endpoints, outside [0, 1] and one NaN, so that every group of 2
 * and 4 mixes lane and fallback elements. */
#define NP 4099 /* not a multiple of 4: the tail too */
static void make_pairs(rot_quat *a, rot_quat *b, double *t)
{
    t_rng r = {99};
    for (int i = 0; i < NP; i++) {
        a[i] = t_rng_quat(&r);
        int cls = (int)(t_rng_next(&r) % 8);
        rot_vec3 ax = {t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r)};
        rot_quat d;
        switch (cls) {
        case 0:
        case 1:
        case 2:
            b[i] = t_rng_quat(&r);
            break;
        case 3:
            (void)rot_quat_from_axis_angle(&ax, pow(10.0, -12.0 + 10.0 * t_rng_uniform(&r)), &d);
            rot_quat_mul(&a[i], &d, &b[i]);
            break;
        case 4: /* rotation angle near pi: a.b near 0 */
            (void)rot_quat_from_axis_angle(&ax, T_PI + 1e-6 * (t_rng_uniform(&r) - 0.5), &d);
            rot_quat_mul(&a[i], &d, &b[i]);
            break;
        case 5:
            b[i] = a[i];
            if (i % 2)
                b[i].x = -a[i].x, b[i].y = -a[i].y, b[i].z = -a[i].z, b[i].w = -a[i].w;
            break;
        case 6:
            b[i] = t_rng_quat(&r);
            b[i].x = (double)(float)b[i].x, b[i].y = (double)(float)b[i].y;
            break;
        default:
            (void)rot_quat_from_axis_angle(&ax, 3.0 * t_rng_uniform(&r), &d);
            rot_quat_mul(&a[i], &d, &b[i]);
            b[i].x = -b[i].x, b[i].y = -b[i].y, b[i].z = -b[i].z, b[i].w = -b[i].w;
            break;
        }
        double u = t_rng_uniform(&r);
        t[i] = i % 97 == 0 ? 0.0 : i % 89 == 0 ? 1.0 : i % 83 == 0 ? -0.5 - u : u;
    }
    t[NP / 2] = (double)NAN;
}

/* Under every available target: rot_slerp_n equals rot_slerp element by
 * element, bit for bit (NaN elements included), the whole batch equals the
 * scalar target's; and each element is within 2 ulps (of the unit norm)
 * of the long-double formula for t in [0, 1]. */
START_TEST(test_slerp_n_each_target)
{
    static rot_quat a[NP], b[NP], ref[NP], o[NP], one;
    static double t[NP];
    make_pairs(a, b, t);
    ck_assert(rot_i_isa_force(ROT_I_ISA_SCALAR));
    ck_assert_int_eq(rot_slerp_n(a, b, t, NP, ref), ROT_OK);
    int tested = 0;
    for (int isa = 0; isa < (int)ROT_I_ISA_COUNT; isa++) {
        if (!rot_i_isa_force((rot_i_isa_t)isa))
            continue;
        tested++;
        ck_assert_int_eq(rot_slerp_n(a, b, t, NP, o), ROT_OK);
        ck_assert_msg(memcmp(o, ref, sizeof o) == 0, "target %s differs from scalar",
                      rot_i_isa_name((rot_i_isa_t)isa));
        double worst = 0;
        for (int i = 0; i < NP; i++) {
            rot_slerp(&a[i], &b[i], t[i], &one);
            ck_assert_msg(memcmp(&one, &o[i], sizeof one) == 0, "%s: element %d",
                          rot_i_isa_name((rot_i_isa_t)isa), i);
            if (!(t[i] >= 0.0 && t[i] <= 1.0))
                continue;
            long double L[4];
            slerp_ld(&a[i], &b[i], t[i], L);
            const double *po = &o[i].x;
            for (int k = 0; k < 4; k++) {
                double e = (double)fabsl((long double)po[k] - L[k]) / DBL_EPSILON;
                worst = e > worst ? e : worst;
            }
        }
        ck_assert_msg(worst <= 2.0, "%s: %.3f ulp", rot_i_isa_name((rot_i_isa_t)isa), worst);
    }
    ck_assert_int_ge(tested, 1);
    rot_i_isa_reset();
}
END_TEST

/* In place (out = a, out = b) under every target: the same bits. */
START_TEST(test_slerp_n_aliasing_each_target)
{
    static rot_quat a[NP], b[NP], ref[NP], io[NP];
    static double t[NP];
    make_pairs(a, b, t);
    for (int isa = 0; isa < (int)ROT_I_ISA_COUNT; isa++) {
        if (!rot_i_isa_force((rot_i_isa_t)isa))
            continue;
        ck_assert_int_eq(rot_slerp_n(a, b, t, NP, ref), ROT_OK);
        memcpy(io, a, sizeof io);
        ck_assert_int_eq(rot_slerp_n(io, b, t, NP, io), ROT_OK);
        ck_assert(memcmp(io, ref, sizeof io) == 0);
        memcpy(io, b, sizeof io);
        ck_assert_int_eq(rot_slerp_n(a, io, t, NP, io), ROT_OK);
        ck_assert(memcmp(io, ref, sizeof io) == 0);
    }
    rot_i_isa_reset();
}
END_TEST

/* rot_slerp per call in place (out = a, out = b) under every target (the
 * AVX2 target runs its own build of the common case, simd/slerp_one.h):
 * the bits of a separate output, for every class of make_pairs (the
 * common case, which writes out after reading both inputs, and the rest). */
START_TEST(test_slerp_aliasing_each_target)
{
    static rot_quat a[NP], b[NP];
    static double t[NP];
    make_pairs(a, b, t);
    int tested = 0;
    for (int isa = 0; isa < (int)ROT_I_ISA_COUNT; isa++) {
        if (!rot_i_isa_force((rot_i_isa_t)isa))
            continue;
        tested++;
        for (int i = 0; i < NP; i++) {
            rot_quat ref, io = a[i];
            rot_slerp(&a[i], &b[i], t[i], &ref);
            rot_slerp(&io, &b[i], t[i], &io);
            ck_assert_msg(memcmp(&io, &ref, sizeof io) == 0, "%s: out = a, element %d",
                          rot_i_isa_name((rot_i_isa_t)isa), i);
            io = b[i];
            rot_slerp(&a[i], &io, t[i], &io);
            ck_assert_msg(memcmp(&io, &ref, sizeof io) == 0, "%s: out = b, element %d",
                          rot_i_isa_name((rot_i_isa_t)isa), i);
        }
    }
    ck_assert_int_ge(tested, 1);
    rot_i_isa_reset();
}
END_TEST

/* SLERP curve eval_n under every target: the same bits as the scalar
 * target, and within the header's 4 eps of rot_curve_eval. */
START_TEST(test_curve_eval_n_each_target)
{
    enum { NK = 40, NS = 1003 };
    static double kt[NK], ts[NS];
    static rot_quat keys[NK], ref[NS], q[NS];
    t_rng r = {5};
    for (int i = 0; i < NK; i++) {
        kt[i] = i == 0 ? 0.0 : kt[i - 1] + 0.05 + t_rng_uniform(&r);
        keys[i] = t_rng_quat(&r);
    }
    for (int i = 0; i < NS; i++)
        ts[i] = kt[NK - 1] * (double)i / (NS - 1);
    rot_curve *c = NULL;
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SLERP, kt, keys, NK, &c), ROT_OK);
    ck_assert(rot_i_isa_force(ROT_I_ISA_SCALAR));
    ck_assert_int_eq(rot_curve_eval_n(c, ts, NS, ref, NULL, NULL), ROT_OK);
    for (int isa = 0; isa < (int)ROT_I_ISA_COUNT; isa++) {
        if (!rot_i_isa_force((rot_i_isa_t)isa))
            continue;
        ck_assert_int_eq(rot_curve_eval_n(c, ts, NS, q, NULL, NULL), ROT_OK);
        ck_assert(memcmp(q, ref, sizeof q) == 0);
        for (int i = 0; i < NS; i++) {
            rot_quat e;
            ck_assert_int_eq(rot_curve_eval(c, ts[i], &e, NULL, NULL), ROT_OK);
            ck_assert(t_quat_diff(&e, &q[i]) <= 4.0 * DBL_EPSILON);
        }
    }
    rot_curve_free(c);
    rot_i_isa_reset();
}
END_TEST

/* SLERP curve eval_n with runs of every length (1 to 9 samples per
 * segment: shorter than the lanes, exact multiples, a last group that
 * overlaps), times that go back, and constant segments: under every
 * target the same bits as the scalar target; each sample's value depends
 * on its time alone (one-sample calls give the batch's bits); within the
 * header's 4 eps of rot_curve_eval, and rot_curve_eval's bits (the key)
 * on constant segments. */
START_TEST(test_curve_eval_n_runs_each_target)
{
    enum { NK = 30, NS = 700 };
    static double kt[NK], ts[NS];
    static rot_quat keys[NK], ref[NS], q[NS];
    t_rng r = {17};
    for (int i = 0; i < NK; i++) {
        kt[i] = i == 0 ? 0.0 : kt[i - 1] + 0.05 + t_rng_uniform(&r);
        keys[i] = (i % 7 == 3) ? keys[i - 1] : t_rng_quat(&r); /* some constant segments */
    }
    int ns = 0;
    for (int sgm = 0; sgm + 1 < NK && ns < NS - 12; sgm++) {
        int per = 1 + sgm % 9;
        for (int j = 0; j < per; j++)
            ts[ns++] = kt[sgm] + (kt[sgm + 1] - kt[sgm]) * (double)j / (double)per;
        if (sgm % 5 == 4) /* back in time: a restart inside the block */
            ts[ns++] = kt[sgm] + 0.25 * (kt[sgm + 1] - kt[sgm]);
    }
    ts[ns++] = kt[NK - 1];
    rot_curve *c = NULL;
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SLERP, kt, keys, NK, &c), ROT_OK);
    ck_assert(rot_i_isa_force(ROT_I_ISA_SCALAR));
    ck_assert_int_eq(rot_curve_eval_n(c, ts, (size_t)ns, ref, NULL, NULL), ROT_OK);
    for (int isa = 0; isa < (int)ROT_I_ISA_COUNT; isa++) {
        if (!rot_i_isa_force((rot_i_isa_t)isa))
            continue;
        ck_assert_int_eq(rot_curve_eval_n(c, ts, (size_t)ns, q, NULL, NULL), ROT_OK);
        ck_assert(memcmp(q, ref, (size_t)ns * sizeof q[0]) == 0);
        for (int i = 0; i < ns; i++) {
            rot_quat one, e;
            ck_assert_int_eq(rot_curve_eval_n(c, &ts[i], 1, &one, NULL, NULL), ROT_OK);
            ck_assert(memcmp(&one, &q[i], sizeof one) == 0);
            ck_assert_int_eq(rot_curve_eval(c, ts[i], &e, NULL, NULL), ROT_OK);
            ck_assert_msg(t_quat_diff(&e, &q[i]) <= 4.0 * DBL_EPSILON, "sample %d: %g eps", i,
                          t_quat_diff(&e, &q[i]) / DBL_EPSILON);
            /* a constant segment's samples are its (stored) key, as
             * rot_curve_eval's, bit for bit */
            for (int k = 0; k + 1 < NK; k++)
                if (ts[i] >= kt[k] && ts[i] < kt[k + 1] && k % 7 == 2)
                    ck_assert(memcmp(&q[i], &e, sizeof e) == 0);
        }
    }
    rot_curve_free(c);
    rot_i_isa_reset();
}
END_TEST

static Suite *dispatch_suite(void)
{
    Suite *s = suite_create("dispatch");
    ADD_CASE(s, test_targets_and_names);
    ADD_CASE(s, test_force_hook);
    ADD_CASE(s, test_slerp_n_each_target);
    ADD_CASE(s, test_slerp_n_aliasing_each_target);
    ADD_CASE(s, test_slerp_aliasing_each_target);
    ADD_CASE(s, test_curve_eval_n_each_target);
    ADD_CASE(s, test_curve_eval_n_runs_each_target);
    return s;
}

int main(void)
{
    return t_run_suite(dispatch_suite());
}
