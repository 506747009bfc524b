/* test_curve_many.c -- many curves at one time (rot_curve_eval_many and its
 * float32 form), the strided and float32 eval_n, and curves made from float
 * data.
 *
 * References: the double single-curve functions (rot_curve_eval,
 * rot_curve_eval_n, rot_curve_create_ex), whose results these entry points
 * promise bit for bit (or rounded to float, by a cast done here); the
 * bad-input contract with sentinels. */
#include "testutil.h"
#include "testutil_case.h"

#include <float.h>
#include <stdint.h>

#define ROT_NAN ((double)NAN)

/* A bone struct an engine might have: the results land inside it. */
typedef struct bone {
    double pad;
    rot_quat q;
    rot_vec3 w;
    int tag;
} bone;

typedef struct fbone {
    float pos[3];
    float q[4];
    float w[3];
    int tag;
} fbone;

#define NC 12

/* Every knot time of the curves of make_curves. */
static double knot_times[NC * 64];
static size_t n_knot_times;

/* Curves of every kind built from keys (and n = 1, SPLINE_RECURSIVE's few
 * keys), uneven spacings, different domains and extrapolation policies. */
static int make_curves(rot_curve **c, t_rng *r)
{
    int nc = 0;
    n_knot_times = 0;
    rot_curve_kind kinds[] = {ROT_CURVE_SLERP, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD,
                              ROT_CURVE_SPLINE, ROT_CURVE_SPLINE_RECURSIVE};
    rot_curve_extrapolate ex[] = {ROT_CURVE_EXTRAPOLATE_CLAMP, ROT_CURVE_EXTRAPOLATE_EXTEND,
                                  ROT_CURVE_EXTRAPOLATE_LOOP};
    for (int i = 0; i < NC; i++) {
        rot_curve_kind kind = kinds[i % 5];
        size_t n = kind == ROT_CURVE_SPLINE_RECURSIVE ? 4 : (size_t)(i == 7 ? 1 : 3 + i * 3);
        double times[64];
        rot_quat keys[64];
        double t = -1.0 + 0.3 * i;
        for (size_t k = 0; k < n; k++) {
            times[k] = t;
            knot_times[n_knot_times++] = t;
            t += 0.05 + 0.6 * t_rng_uniform(r);
            keys[k] = t_rng_quat(r);
        }
        rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
        o.extrapolate = ex[i % 3];
        ck_assert_int_eq(rot_curve_create_ex(kind, times, keys, n, &o, &c[nc]), ROT_OK);
        nc++;
    }
    return nc;
}

static void free_curves(rot_curve **c, int nc)
{
    for (int i = 0; i < nc; i++)
        rot_curve_free(c[i]);
}

/* eval_many at t into bones, against rot_curve_eval per curve, bit for bit;
 * the rest of each bone untouched. */
static void check_at(rot_curve *const *c, int nc, double t, size_t *cursor, int omega)
{
    bone b[NC];
    memset(b, 0x5a, sizeof b);
    for (int i = 0; i < nc; i++)
        b[i].tag = 1000 + i;
    ck_assert_int_eq(rot_curve_eval_many((const rot_curve *const *)c, (size_t)nc, t, cursor,
                                         &b[0].q, sizeof(bone), omega ? &b[0].w : NULL,
                                         sizeof(bone)),
                     ROT_OK);
    for (int i = 0; i < nc; i++) {
        rot_quat q;
        rot_vec3 w;
        ck_assert_int_eq(rot_curve_eval(c[i], t, &q, omega ? &w : NULL, NULL), ROT_OK);
        ck_assert_msg(memcmp(&q, &b[i].q, sizeof q) == 0, "curve %d q differs at t %.17g", i, t);
        if (omega)
            ck_assert_msg(memcmp(&w, &b[i].w, sizeof w) == 0, "curve %d omega differs", i);
        ck_assert_int_eq(b[i].tag, 1000 + i);
        unsigned char pad[sizeof(double)];
        memset(pad, 0x5a, sizeof pad);
        ck_assert(memcmp(&b[i].pad, pad, sizeof pad) == 0);
        if (!omega) {
            unsigned char ws[sizeof(rot_vec3)];
            memset(ws, 0x5a, sizeof ws);
            ck_assert(memcmp(&b[i].w, ws, sizeof ws) == 0);
        }
    }
}

/* Monotone playback at 60 fps across every domain (knots and ends included),
 * then random times, with cursors from 0, without, and garbage cursors. */
START_TEST(test_many_equals_eval)
{
    t_rng r = {1201};
    rot_curve *c[NC];
    int nc = make_curves(c, &r);
    size_t cur[NC] = {0};
    for (int omega = 0; omega < 2; omega++) {
        memset(cur, 0, sizeof cur);
        for (int f = 0; f < 700; f++) {
            double t = -1.5 + f / 60.0;
            check_at(c, nc, t, cur, omega);
            check_at(c, nc, t, NULL, omega);
        }
        for (int f = 0; f < 2000; f++) {
            double t = -1.5 + 11.0 * t_rng_uniform(&r);
            check_at(c, nc, t, cur, omega); /* stale cursors from the last call */
            size_t garbage[NC];
            for (int i = 0; i < NC; i++)
                garbage[i] = (size_t)t_rng_next(&r) >> (t_rng_next(&r) % 64);
            if (f % 3 == 0)
                garbage[f % NC] = SIZE_MAX;
            check_at(c, nc, t, garbage, omega);
        }
        /* exactly at every knot of every curve, and just below it */
        for (size_t j = 0; j < n_knot_times; j++) {
            check_at(c, nc, knot_times[j], cur, omega);
            check_at(c, nc, nextafter(knot_times[j], -(double)INFINITY), cur, omega);
            check_at(c, nc, knot_times[j], cur, omega);
        }
        for (int i = 0; i < nc; i++) {
            double t0, t1;
            rot_curve_domain(c[i], &t0, &t1);
            check_at(c, nc, t0, cur, omega);
            check_at(c, nc, t1, cur, omega);
            check_at(c, nc, nextafter(t1, -(double)INFINITY), cur, omega);
            check_at(c, nc, nextafter(t0, -(double)INFINITY), cur, omega);
        }
    }
    /* a curve may repeat in the list */
    rot_curve *rep[3] = {c[3], c[3], c[0]};
    check_at(rep, 3, 0.7, NULL, 1);
    free_curves(c, nc);
}
END_TEST

/* The cursor is the segment for monotone playback: after a call inside a
 * curve's domain its entry is the segment of t (segment-index convention),
 * so a stale one is corrected. */
START_TEST(test_many_cursor_value)
{
    double times[5] = {0, 1, 2.5, 3, 7};
    rot_quat keys[5];
    t_rng r = {77};
    for (int i = 0; i < 5; i++)
        keys[i] = t_rng_quat(&r);
    rot_curve *c;
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SLERP, times, keys, 5, &c), ROT_OK);
    const rot_curve *cs[1] = {c};
    double ts[8] = {0.0, 0.5, 1.0, 2.4999, 2.5, 6.9, 0.2, 3.0};
    size_t segs[8] = {0, 0, 1, 1, 2, 3, 0, 3};
    size_t cur = 12345;
    rot_quat q;
    for (int k = 0; k < 8; k++) {
        ck_assert_int_eq(rot_curve_eval_many(cs, 1, ts[k], &cur, &q, sizeof q, NULL, 0), ROT_OK);
        ck_assert_uint_eq(cur, segs[k]);
    }
    /* outside [t_0, t_{n-1}) (the end knot included) it is left alone */
    cur = 99;
    ck_assert_int_eq(rot_curve_eval_many(cs, 1, 7.0, &cur, &q, sizeof q, NULL, 0), ROT_OK);
    ck_assert_uint_eq(cur, 99);
    ck_assert_int_eq(rot_curve_eval_many(cs, 1, -3.0, &cur, &q, sizeof q, NULL, 0), ROT_OK);
    ck_assert_uint_eq(cur, 99);
    rot_curve_free(c);
}
END_TEST

/* float results: each component is the float rounding of the double one. */
START_TEST(test_many_f32)
{
    t_rng r = {1202};
    rot_curve *c[NC];
    int nc = make_curves(c, &r);
    size_t cur[NC] = {0}, cur2[NC] = {0};
    for (int f = 0; f < 1500; f++) {
        double t = f < 700 ? -1.5 + f / 60.0 : -1.5 + 11.0 * t_rng_uniform(&r);
        fbone fb[NC];
        memset(fb, 0x33, sizeof fb);
        rot_quat q[NC];
        rot_vec3 w[NC];
        int om = f % 2;
        ck_assert_int_eq(rot_curve_eval_many_f32((const rot_curve *const *)c, (size_t)nc, t, cur,
                                                 fb[0].q, sizeof(fbone), om ? fb[0].w : NULL,
                                                 sizeof(fbone)),
                         ROT_OK);
        ck_assert_int_eq(rot_curve_eval_many((const rot_curve *const *)c, (size_t)nc, t, cur2, q,
                                             sizeof(rot_quat), om ? w : NULL, sizeof(rot_vec3)),
                         ROT_OK);
        ck_assert(memcmp(cur, cur2, sizeof cur) == 0);
        for (int i = 0; i < nc; i++) {
            float e[4] = {(float)q[i].x, (float)q[i].y, (float)q[i].z, (float)q[i].w};
            ck_assert(memcmp(e, fb[i].q, sizeof e) == 0);
            float ew[3] = {(float)w[i].x, (float)w[i].y, (float)w[i].z};
            unsigned char s33[sizeof ew];
            memset(s33, 0x33, sizeof s33);
            ck_assert(memcmp(om ? (const void *)ew : (const void *)s33, fb[i].w, sizeof ew) == 0);
            ck_assert(memcmp(fb[i].pos, s33, sizeof fb[i].pos) == 0);
        }
    }
    free_curves(c, nc);
}
END_TEST

/* Times for eval_n: a 600 Hz sweep with jitter, a backwards jump, random
 * times, repeats, ends and outside the domain. */
static size_t make_times(t_rng *r, double t0, double t1, double *t, size_t cap)
{
    size_t n = 0;
    for (int k = 0; k < 700 && n < cap; k++)
        t[n++] = t0 - 0.1 + k * (t1 - t0 + 0.2) / 700.0;
    for (int k = 0; k < 300 && n < cap; k++)
        t[n++] = t0 + (t1 - t0) * t_rng_uniform(r);
    for (int k = 0; k < 200 && n < cap; k++)
        t[n++] = t0 + k / 600.0;
    t[n++] = t1;
    t[n++] = t0;
    t[n++] = t1;
    return n;
}

START_TEST(test_eval_n_strided_equals_eval_n)
{
    t_rng r = {1203};
    rot_curve *c[NC];
    int nc = make_curves(c, &r);
    enum { CAP = 1300 };
    static double t[CAP];
    static rot_quat q[CAP];
    static rot_vec3 w[CAP], a[CAP];
    static bone b[CAP];
    static rot_vec3 alpha_s[2 * CAP];
    for (int i = 0; i < nc; i++) {
        double t0, t1;
        rot_curve_domain(c[i], &t0, &t1);
        if (t1 == t0)
            t1 = t0 + 1.0;
        size_t n = make_times(&r, t0, t1, t, CAP);
        for (int mode = 0; mode < 4; mode++) {
            int om = mode & 1, al = mode >> 1;
            memset(b, 0x5a, sizeof b);
            memset(alpha_s, 0x5a, sizeof alpha_s);
            ck_assert_int_eq(rot_curve_eval_n(c[i], t, n, q, om ? w : NULL, al ? a : NULL), ROT_OK);
            /* alpha into every other element of a vector array */
            ck_assert_int_eq(rot_curve_eval_n_strided(c[i], t, n, &b[0].q, sizeof(bone),
                                                      om ? &b[0].w : NULL, sizeof(bone),
                                                      al ? alpha_s : NULL, 2 * sizeof(rot_vec3)),
                             ROT_OK);
            for (size_t k = 0; k < n; k++) {
                ck_assert_msg(memcmp(&q[k], &b[k].q, sizeof q[k]) == 0, "curve %d sample %zu", i, k);
                if (om)
                    ck_assert(memcmp(&w[k], &b[k].w, sizeof w[k]) == 0);
                if (al) {
                    ck_assert(memcmp(&a[k], &alpha_s[2 * k], sizeof a[k]) == 0);
                    unsigned char s5[sizeof(rot_vec3)];
                    memset(s5, 0x5a, sizeof s5);
                    ck_assert(memcmp(&alpha_s[2 * k + 1], s5, sizeof s5) == 0);
                }
            }
            /* packed strides take the same path */
            static rot_quat q2[CAP];
            ck_assert_int_eq(rot_curve_eval_n_strided(c[i], t, n, q2, sizeof(rot_quat), NULL, 0,
                                                      NULL, 0),
                             ROT_OK);
            ck_assert_int_eq(rot_curve_eval_n(c[i], t, n, q, NULL, NULL), ROT_OK);
            ck_assert(memcmp(q, q2, n * sizeof q[0]) == 0);
        }
    }
    free_curves(c, nc);
}
END_TEST

START_TEST(test_eval_n_f32)
{
    t_rng r = {1204};
    rot_curve *c[NC];
    int nc = make_curves(c, &r);
    enum { CAP = 1300 };
    static double t[CAP], td[CAP];
    static float tf[CAP], fq[4 * CAP], fw[3 * CAP], fa[3 * CAP];
    static rot_quat q[CAP];
    static rot_vec3 w[CAP], a[CAP];
    for (int i = 0; i < nc; i++) {
        double t0, t1;
        rot_curve_domain(c[i], &t0, &t1);
        if (t1 == t0)
            t1 = t0 + 1.0;
        size_t n = make_times(&r, t0, t1, t, CAP);
        for (size_t k = 0; k < n; k++) {
            tf[k] = (float)t[k];
            td[k] = (double)tf[k];
            if (td[k] > t1 && td[k] - t1 < 1e-6)
                td[k] = t1; /* keep the rounded end inside (ERROR-free data) */
            tf[k] = (float)td[k];
            td[k] = (double)tf[k];
        }
        for (int mode = 0; mode < 4; mode++) {
            int om = mode & 1, al = mode >> 1;
            ck_assert_int_eq(rot_curve_eval_n(c[i], td, n, q, om ? w : NULL, al ? a : NULL), ROT_OK);
            ck_assert_int_eq(rot_curve_eval_n_f32(c[i], tf, n, fq, om ? fw : NULL, al ? fa : NULL),
                             ROT_OK);
            for (size_t k = 0; k < n; k++) {
                float e[4] = {(float)q[k].x, (float)q[k].y, (float)q[k].z, (float)q[k].w};
                ck_assert_msg(memcmp(e, &fq[4 * k], sizeof e) == 0, "curve %d sample %zu", i, k);
                if (om) {
                    float ew[3] = {(float)w[k].x, (float)w[k].y, (float)w[k].z};
                    ck_assert(memcmp(ew, &fw[3 * k], sizeof ew) == 0);
                }
                if (al) {
                    float ea[3] = {(float)a[k].x, (float)a[k].y, (float)a[k].z};
                    ck_assert(memcmp(ea, &fa[3 * k], sizeof ea) == 0);
                }
            }
        }
    }
    free_curves(c, nc);
}
END_TEST

/* A curve from float data is the curve of the widened data: same memory,
 * same values everywhere. */
START_TEST(test_create_f32_equals_double)
{
    t_rng r = {1205};
    enum { N = 30 };
    float tf[N], kf[4 * N];
    double td[N];
    rot_quat kd[N];
    double t = 0.0;
    for (int k = 0; k < N; k++) {
        tf[k] = (float)t;
        td[k] = (double)tf[k];
        t += 0.01 + t_rng_uniform(&r);
        rot_quat q = t_rng_quat(&r);
        kf[4 * k] = (float)q.x;
        kf[4 * k + 1] = (float)q.y;
        kf[4 * k + 2] = (float)q.z;
        kf[4 * k + 3] = (float)q.w;
        rot_quat w = {(double)kf[4 * k], (double)kf[4 * k + 1], (double)kf[4 * k + 2],
                      (double)kf[4 * k + 3]};
        kd[k] = w;
    }
    for (int kind = 0; kind < 4; kind++) {
        for (int end = 0; end < 2; end++) {
            rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
            o.end = end ? ROT_CURVE_END_CLAMPED : ROT_CURVE_END_NATURAL;
            o.omega_start.x = 0.3;
            rot_curve *cf = NULL, *cd = NULL;
            ck_assert_int_eq(rot_curve_create_f32((rot_curve_kind)kind, tf, kf, N, &o, &cf), ROT_OK);
            ck_assert_int_eq(rot_curve_create_ex((rot_curve_kind)kind, td, kd, N, &o, &cd), ROT_OK);
            ck_assert_uint_eq(rot_curve_memory(cf), rot_curve_memory(cd));
            ck_assert_int_eq(rot_curve_get_kind(cf), kind);
            for (int s = 0; s < 500; s++) {
                double ts = td[0] + (td[N - 1] - td[0]) * t_rng_uniform(&r);
                rot_quat qf, qd;
                rot_vec3 wf, wd, af, ad;
                ck_assert_int_eq(rot_curve_eval(cf, ts, &qf, &wf, &af), ROT_OK);
                ck_assert_int_eq(rot_curve_eval(cd, ts, &qd, &wd, &ad), ROT_OK);
                ck_assert(memcmp(&qf, &qd, sizeof qf) == 0 && memcmp(&wf, &wd, sizeof wf) == 0 &&
                          memcmp(&af, &ad, sizeof af) == 0);
            }
            rot_curve_free(cf);
            rot_curve_free(cd);
        }
    }
    /* NULL options are the defaults */
    rot_curve *c1, *c2;
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SPLINE, tf, kf, N, NULL, &c1), ROT_OK);
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SPLINE, td, kd, N, &c2), ROT_OK);
    rot_quat q1, q2;
    ck_assert_int_eq(rot_curve_eval(c1, 3.3, &q1, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_curve_eval(c2, 3.3, &q2, NULL, NULL), ROT_OK);
    ck_assert(memcmp(&q1, &q2, sizeof q1) == 0);
    rot_curve_free(c1);
    rot_curve_free(c2);
}
END_TEST

/* ---- bad input: documented codes, nothing written ---------------------- */

START_TEST(test_many_bad_input)
{
    double times[3] = {0, 1, 2};
    rot_quat keys[3] = {{0, 0, 0, 1}, {0, 0, 0.6, 0.8}, {0.6, 0, 0, 0.8}};
    rot_curve *ok, *err, *ext;
    rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SPLINE, times, keys, 3, &ok), ROT_OK);
    o.extrapolate = ROT_CURVE_EXTRAPOLATE_ERROR;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SLERP, times, keys, 3, &o, &err), ROT_OK);
    o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_BEZIER, times, keys, 3, &o, &ext), ROT_OK);
    const rot_curve *cs[3] = {ok, ok, err};
    bone b[3], sb[3];
    memset(sb, 0x77, sizeof sb);
    size_t cur[3] = {5, 6, 7};
    const size_t cur0[3] = {5, 6, 7};
    fbone fb[3], sfb[3];
    memset(sfb, 0x77, sizeof sfb);
#define RESET() (memcpy(b, sb, sizeof b), memcpy(fb, sfb, sizeof fb), cur[0] = 5, cur[1] = 6, cur[2] = 7)
#define UNTOUCHED() (memcmp(b, sb, sizeof b) == 0 && memcmp(fb, sfb, sizeof fb) == 0 && \
                     memcmp(cur, cur0, sizeof cur) == 0)
#define BOTH(st, curves, k, t, qs, ws)                                                              \
    do {                                                                                           \
        RESET();                                                                                   \
        ck_assert_int_eq(rot_curve_eval_many(curves, k, t, cur, &b[0].q, qs, &b[0].w, ws), st);   \
        ck_assert_int_eq(rot_curve_eval_many_f32(curves, k, t, cur, fb[0].q, qs, fb[0].w, ws), st); \
        ck_assert(UNTOUCHED());                                                                    \
    } while (0)
    /* k = 0: a no-op, NULLs allowed */
    ck_assert_int_eq(rot_curve_eval_many(NULL, 0, 0.5, NULL, NULL, 0, NULL, 0), ROT_OK);
    ck_assert_int_eq(rot_curve_eval_many_f32(NULL, 0, 0.5, NULL, NULL, 0, NULL, 0), ROT_OK);
    /* NULLs */
    RESET();
    ck_assert_int_eq(rot_curve_eval_many(NULL, 2, 0.5, cur, &b[0].q, sizeof(bone), NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many(cs, 2, 0.5, cur, NULL, sizeof(bone), NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many_f32(NULL, 2, 0.5, cur, fb[0].q, sizeof(fbone), NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many_f32(cs, 2, 0.5, cur, NULL, sizeof(fbone), NULL, 0), ROT_EINVAL);
    ck_assert(UNTOUCHED());
    const rot_curve *withnull[3] = {ok, NULL, ok};
    BOTH(ROT_EINVAL, withnull, 3, 0.5, sizeof(bone), sizeof(bone));
    /* strides: 0, smaller than the element, not a multiple of the
     * alignment; a misaligned pointer */
    RESET();
    ck_assert_int_eq(rot_curve_eval_many(cs, 2, 0.5, cur, &b[0].q, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many(cs, 2, 0.5, cur, &b[0].q, sizeof(rot_quat) - 8, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many(cs, 2, 0.5, cur, &b[0].q, sizeof(rot_quat) + 4, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many(cs, 2, 0.5, cur, &b[0].q, sizeof(bone), &b[0].w, 16), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many(cs, 2, 0.5, cur, &b[0].q, sizeof(bone), &b[0].w, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many_f32(cs, 2, 0.5, cur, fb[0].q, 12, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many_f32(cs, 2, 0.5, cur, fb[0].q, 18, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many_f32(cs, 2, 0.5, cur, fb[0].q, sizeof(fbone), fb[0].w, 8), ROT_EINVAL);
    unsigned char raw[256];
    memset(raw, 0, sizeof raw);
    rot_quat *mis = (rot_quat *)(void *)(raw + 1 + (8 - (uintptr_t)raw % 8) % 8); /* never dereferenced */
    ck_assert_int_eq(rot_curve_eval_many(cs, 1, 0.5, cur, mis, sizeof(rot_quat), NULL, 0), ROT_EINVAL);
    float *fmis = (float *)(void *)(raw + 2 + (4 - (uintptr_t)raw % 4) % 4);
    ck_assert_int_eq(rot_curve_eval_many_f32(cs, 1, 0.5, cur, fmis, 16, NULL, 0), ROT_EINVAL);
    /* omega's stride is ignored without omega */
    ck_assert(UNTOUCHED());
    ck_assert_int_eq(rot_curve_eval_many(cs, 1, 0.5, NULL, &b[0].q, sizeof(bone), NULL, 3), ROT_OK);
    /* k strides overflowing size_t: refused before the curves are read */
    RESET();
    ck_assert_int_eq(rot_curve_eval_many(cs, SIZE_MAX / 32 + 2, 0.5, NULL, &b[0].q, 64, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_many_f32(cs, SIZE_MAX / 16 + 2, 0.5, NULL, fb[0].q, 32, NULL, 0), ROT_EINVAL);
    ck_assert(UNTOUCHED());
    /* times: each curve's refusal, the last curve's too, nothing written */
    BOTH(ROT_EDOM, cs, 3, ROT_NAN, sizeof(bone), sizeof(bone));
    BOTH(ROT_EDOM, cs, 3, (double)INFINITY, sizeof(bone), sizeof(bone));
    BOTH(ROT_EDOM, cs, 3, 2.5, sizeof(bone), sizeof(bone)); /* ERROR outside its domain */
    const rot_curve *ce[3] = {ok, ext, ok};
    BOTH(ROT_ERANGE, ce, 3, 2.0 + 2e6, sizeof(bone), sizeof(bone)); /* beyond EXTEND_MAX */
    BOTH(ROT_ERANGE, ce, 3, -2e6, sizeof(bone), sizeof(bone));
    /* EINVAL wins over a time refusal */
    BOTH(ROT_EINVAL, cs, 3, ROT_NAN, sizeof(bone), 8);
    /* the first refusal in the order of the curves */
    const rot_curve *mix[3] = {ext, err, ok};
    BOTH(ROT_ERANGE, mix, 3, 3e6, sizeof(bone), sizeof(bone));
    /* the same times are fine where the curves accept them */
    RESET();
    ck_assert_int_eq(rot_curve_eval_many(ce, 3, 2.5, cur, &b[0].q, sizeof(bone), &b[0].w, sizeof(bone)), ROT_OK);
    ck_assert(memcmp(b, sb, sizeof b) != 0);
    rot_curve_free(ok);
    rot_curve_free(err);
    rot_curve_free(ext);
}
END_TEST

START_TEST(test_eval_n_strided_f32_bad_input)
{
    double times[3] = {0, 1, 2};
    rot_quat keys[3] = {{0, 0, 0, 1}, {0, 0, 0.6, 0.8}, {0.6, 0, 0, 0.8}};
    rot_curve *c, *err;
    rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SPLINE, times, keys, 3, &c), ROT_OK);
    o.extrapolate = ROT_CURVE_EXTRAPOLATE_ERROR;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SLERP, times, keys, 3, &o, &err), ROT_OK);
    enum { M = 200 };
    static double t[M];
    static float tf[M];
    static bone b[M], sb[M];
    static float fq[4 * M], fw[3 * M], fa[3 * M], sfq[4 * M], sfw[3 * M], sfa[3 * M];
    for (int k = 0; k < M; k++) {
        t[k] = 2.0 * k / M;
        tf[k] = (float)t[k];
    }
    memset(sb, 0x44, sizeof sb);
    memset(sfq, 0x44, sizeof sfq);
    memset(sfw, 0x44, sizeof sfw);
    memset(sfa, 0x44, sizeof sfa);
#define RESET2() (memcpy(b, sb, sizeof b), memcpy(fq, sfq, sizeof fq), memcpy(fw, sfw, sizeof fw), \
                  memcpy(fa, sfa, sizeof fa))
#define UNTOUCHED2() (memcmp(b, sb, sizeof b) == 0 && memcmp(fq, sfq, sizeof fq) == 0 && \
                      memcmp(fw, sfw, sizeof fw) == 0 && memcmp(fa, sfa, sizeof fa) == 0)
    const size_t bs = sizeof(bone);
    RESET2();
    /* n = 0: no-op with NULLs */
    ck_assert_int_eq(rot_curve_eval_n_strided(NULL, NULL, 0, NULL, 0, NULL, 0, NULL, 0), ROT_OK);
    ck_assert_int_eq(rot_curve_eval_n_f32(NULL, NULL, 0, NULL, NULL, NULL), ROT_OK);
    /* NULLs */
    ck_assert_int_eq(rot_curve_eval_n_strided(NULL, t, M, &b[0].q, bs, NULL, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_strided(c, NULL, M, &b[0].q, bs, NULL, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_strided(c, t, M, NULL, bs, NULL, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_f32(NULL, tf, M, fq, fw, fa), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_f32(c, NULL, M, fq, fw, fa), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_f32(c, tf, M, NULL, fw, fa), ROT_EINVAL);
    /* strides */
    ck_assert_int_eq(rot_curve_eval_n_strided(c, t, M, &b[0].q, 0, NULL, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_strided(c, t, M, &b[0].q, 24, NULL, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_strided(c, t, M, &b[0].q, bs + 1, NULL, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_strided(c, t, M, &b[0].q, bs, &b[0].w, 16, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_strided(c, t, M, &b[0].q, bs, &b[0].w, bs, &b[0].w, 20), ROT_EINVAL);
    /* overflow of n */
    ck_assert_int_eq(rot_curve_eval_n_strided(c, t, SIZE_MAX / 16, &b[0].q, 32, NULL, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_strided(c, t, SIZE_MAX / 64 + 2, &b[0].q, 64, NULL, 0, NULL, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval_n_f32(c, tf, SIZE_MAX / 16, fq, fw, fa), ROT_EINVAL);
    ck_assert(UNTOUCHED2());
    /* non-finite times and times a curve refuses, at the last sample (in a
     * later block than the first): nothing written */
    double keep = t[M - 1];
    float keepf = tf[M - 1];
    double bad[3] = {ROT_NAN, (double)INFINITY, 5.0};
    for (int j = 0; j < 3; j++) {
        t[M - 1] = bad[j];
        tf[M - 1] = (float)bad[j];
        rot_curve *cc = j == 2 ? err : c;
        ck_assert_int_eq(rot_curve_eval_n_strided(cc, t, M, &b[0].q, bs, &b[0].w, bs, NULL, 0), ROT_EDOM);
        ck_assert_int_eq(rot_curve_eval_n_f32(cc, tf, M, fq, fw, fa), ROT_EDOM);
        ck_assert(UNTOUCHED2());
    }
    t[M - 1] = keep;
    tf[M - 1] = keepf;
    ck_assert_int_eq(rot_curve_eval_n_f32(err, tf, M, fq, NULL, NULL), ROT_OK);
    ck_assert(memcmp(fw, sfw, sizeof fw) == 0 && memcmp(fa, sfa, sizeof fa) == 0);
    rot_curve_free(c);
    rot_curve_free(err);
}
END_TEST

START_TEST(test_create_f32_bad_input)
{
    float tf[3] = {0, 1, 2}, kf[12] = {0, 0, 0, 1, 0, 0, 0.6f, 0.8f, 0.6f, 0, 0, 0.8f};
    rot_curve *sent = (rot_curve *)(void *)tf, *out = sent;
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, NULL, kf, 3, NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tf, NULL, 3, NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tf, kf, 3, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tf, kf, 0, NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tf, kf, SIZE_MAX / 8, NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_f32((rot_curve_kind)ROT_CURVE_KIND_COUNT, tf, kf, 3, NULL, &out), ROT_EINVAL);
    rot_curve_options zero;
    memset(&zero, 0, sizeof zero);
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tf, kf, 3, &zero, &out), ROT_ENOTINIT);
    float kb[12];
    memcpy(kb, kf, sizeof kb);
    kb[5] = (float)NAN;
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tf, kb, 3, NULL, &out), ROT_EDOM);
    memset(kb, 0, 4 * sizeof(float));
    kb[5] = 0.0f;
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tf, kb, 3, NULL, &out), ROT_EDOM);
    float tb[3] = {0, 1, 1};
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tb, kf, 3, NULL, &out), ROT_EDOM);
    tb[2] = (float)INFINITY;
    ck_assert_int_eq(rot_curve_create_f32(ROT_CURVE_SLERP, tb, kf, 3, NULL, &out), ROT_EDOM);
    ck_assert(out == sent);
}
END_TEST

static Suite *curve_many_suite(void)
{
    Suite *s = suite_create("curve_many");
    ADD_CASE_T(s, test_many_equals_eval, 120);
    ADD_CASE(s, test_many_cursor_value);
    ADD_CASE(s, test_many_f32);
    ADD_CASE_T(s, test_eval_n_strided_equals_eval_n, 120);
    ADD_CASE_T(s, test_eval_n_f32, 120);
    ADD_CASE(s, test_create_f32_equals_double);
    ADD_CASE(s, test_many_bad_input);
    ADD_CASE(s, test_eval_n_strided_f32_bad_input);
    ADD_CASE(s, test_create_f32_bad_input);
    return s;
}

int main(void)
{
    return t_run_suite(curve_many_suite());
}
