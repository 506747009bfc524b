/* test_curve_gltf.c -- glTF 2.0 rotation samplers (rot_curve_create_gltf)
 * and the STEP kind.
 *
 * Independent reference: the formulas of the glTF 2.0 specification,
 * Appendix C ("Animation Sampler Interpolation Modes"), transcribed below
 * as written there (step, the slerp with a = arccos|v_k . v_{k+1}| and
 * s = sign(v_k . v_{k+1}), the cubic Hermite with tangents scaled by t_d,
 * then normalised), in long double, with the clamping of section 3.11.
 * Rates against central finite differences of the evaluated rotations. */
#include "contract_util.h" /* first: it sets _GNU_SOURCE (fork, guard pages) */
#include "testutil_case.h"

#include <float.h>
#include <string.h>

typedef long double ld;

/* ---- the specification's formulas (Appendix C) --------------------------- */

/* the segment of tc: the k with t_k <= tc < t_{k+1} (the last segment holds
 * t_{n-1}); -1 before t_0, n - 1 after t_{n-1} */
static long spec_segment(const double *t, size_t n, double tc)
{
    if (tc < t[0])
        return -1;
    if (tc > t[n - 1])
        return (long)n - 1;
    size_t k = 0;
    while (k + 2 < n && tc >= t[k + 1])
        k++;
    return (long)k;
}

static void spec_step(const double *t, const double *v, size_t n, double tc, ld out[4])
{
    long k = spec_segment(t, n, tc);
    size_t key = k < 0 ? 0 : (size_t)k;
    if (n > 1 && k == (long)n - 2 && tc == t[n - 1])
        key = n - 1; /* "the requested timestamp exists in the data: used as-is" */
    for (int j = 0; j < 4; j++)
        out[j] = (ld)v[4 * key + (size_t)j];
}

static void spec_slerp(const double *t, const double *v, size_t n, double tc, ld out[4])
{
    long k = spec_segment(t, n, tc);
    if (n == 1 || k < 0 || k == (long)n - 1) {
        size_t key = (n == 1 || k < 0) ? 0 : n - 1;
        for (int j = 0; j < 4; j++)
            out[j] = (ld)v[4 * key + (size_t)j];
        return;
    }
    const double *a = v + 4 * k, *b = a + 4;
    ld tt = ((ld)tc - (ld)t[k]) / ((ld)t[k + 1] - (ld)t[k]);
    ld d = 0;
    for (int j = 0; j < 4; j++)
        d += (ld)a[j] * (ld)b[j];
    ld ang = acosl(fabsl(d)), s = d / fabsl(d);
    for (int j = 0; j < 4; j++)
        out[j] = sinl(ang * (1 - tt)) / sinl(ang) * (ld)a[j] + s * sinl(ang * tt) / sinl(ang) * (ld)b[j];
}

/* values: 12 per key (a, v, b). Returns |p| before normalising. */
static ld spec_cubic(const double *t, const double *v, size_t n, double tc, ld out[4])
{
    long k = spec_segment(t, n, tc);
    if (n == 1 || k < 0 || k == (long)n - 1) {
        size_t key = (n == 1 || k < 0) ? 0 : n - 1;
        ld m = 0;
        for (int j = 0; j < 4; j++)
            m += (ld)v[12 * key + 4 + (size_t)j] * (ld)v[12 * key + 4 + (size_t)j];
        for (int j = 0; j < 4; j++)
            out[j] = (ld)v[12 * key + 4 + (size_t)j] / sqrtl(m);
        return sqrtl(m);
    }
    ld td = (ld)t[k + 1] - (ld)t[k], tt = ((ld)tc - (ld)t[k]) / td;
    ld t2 = tt * tt, t3 = t2 * tt, m = 0;
    const double *vk = v + 12 * k + 4, *bk = v + 12 * k + 8, *ak1 = v + 12 * (k + 1),
                 *vk1 = v + 12 * (k + 1) + 4;
    for (int j = 0; j < 4; j++) {
        out[j] = (2 * t3 - 3 * t2 + 1) * (ld)vk[j] + td * (t3 - 2 * t2 + tt) * (ld)bk[j] +
                 (-2 * t3 + 3 * t2) * (ld)vk1[j] + td * (t3 - t2) * (ld)ak1[j];
        m += out[j] * out[j];
    }
    m = sqrtl(m);
    for (int j = 0; j < 4; j++)
        out[j] /= m;
    return m;
}

/* |q - r| (signed = 1) or min(|q - r|, |q + r|) (the same rotation) */
static double qdiff(const rot_quat *q, const ld r[4], int signed_)
{
    ld a = 0, b = 0;
    const double *x = &q->x;
    for (int j = 0; j < 4; j++) {
        a += ((ld)x[j] - r[j]) * ((ld)x[j] - r[j]);
        b += ((ld)x[j] + r[j]) * ((ld)x[j] + r[j]);
    }
    return (double)sqrtl(signed_ ? a : fminl(a, b));
}

/* n keys at increasing random times with random signs; per = 4 or 12 */
static void make_sampler(t_rng *r, size_t n, size_t per, double tscale, double *t, double *v)
{
    double tt = -1.0 + 2.0 * t_rng_uniform(r);
    for (size_t i = 0; i < n; i++) {
        t[i] = tt;
        tt += tscale * (0.05 + t_rng_uniform(r));
        rot_quat q = t_rng_quat(r);
        double sg = t_rng_uniform(r) < 0.5 ? -1.0 : 1.0;
        double *o = v + per * i;
        if (per == 12) {
            for (int j = 0; j < 4; j++) {
                o[j] = 0.8 * t_rng_normal(r);     /* a_k */
                o[8 + j] = 0.8 * t_rng_normal(r); /* b_k */
            }
            o += 4;
        }
        o[0] = sg * q.x;
        o[1] = sg * q.y;
        o[2] = sg * q.z;
        o[3] = sg * q.w;
    }
}

static rot_curve *gltf(rot_gltf_interpolation in, const double *t, const double *v, size_t n)
{
    rot_curve *c = NULL;
    ck_assert_int_eq(rot_curve_create_gltf(in, t, v, n, &c), ROT_OK);
    ck_assert_ptr_nonnull(c);
    return c;
}

/* ---- values against the specification ------------------------------------ */

START_TEST(test_samplers_match_spec)
{
    t_rng r = {901};
    enum { N = 9 };
    double t[N], v4[4 * N], v12[12 * N];
    int mixed = 0;
    for (int trial = 0; trial < 20; trial++) {
        make_sampler(&r, N, 4, 1.0 + trial, t, v4);
        make_sampler(&r, N, 12, 1.0 + trial, t, v12);
        for (size_t i = 0; i + 1 < N; i++) {
            const double *a = v12 + 12 * i + 4, *b = a + 12;
            mixed += (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]) < 0.0;
        }
        rot_curve *cl = gltf(ROT_GLTF_LINEAR, t, v4, N), *cs = gltf(ROT_GLTF_STEP, t, v4, N),
                  *cc = gltf(ROT_GLTF_CUBICSPLINE, t, v12, N);
        ck_assert_int_eq(rot_curve_get_kind(cl), ROT_CURVE_SLERP);
        ck_assert_int_eq(rot_curve_get_kind(cs), ROT_CURVE_STEP);
        ck_assert_int_eq(rot_curve_get_kind(cc), ROT_CURVE_GLTF_CUBICSPLINE);
        double span = t[N - 1] - t[0];
        for (int s = 0; s < 400; s++) {
            double tc;
            if (s < (int)N)
                tc = t[s]; /* at the keys */
            else if (s < 2 * (int)N)
                tc = nextafter(t[s - N], -(double)INFINITY); /* just before them */
            else
                tc = t[0] - 0.1 * span + 1.2 * span * t_rng_uniform(&r);
            rot_quat q;
            ld ref[4];
            ck_assert_int_eq(rot_curve_eval(cl, tc, &q, NULL, NULL), ROT_OK);
            spec_slerp(t, v4, N, tc, ref);
            ck_assert_msg(qdiff(&q, ref, 0) <= 1e-14, "linear t=%.17g: %g", tc, qdiff(&q, ref, 0));
            ck_assert_int_eq(rot_curve_eval(cs, tc, &q, NULL, NULL), ROT_OK);
            spec_step(t, v4, N, tc, ref);
            ck_assert_msg(qdiff(&q, ref, 0) <= 3e-16, "step t=%.17g", tc);
            ck_assert_int_eq(rot_curve_eval(cc, tc, &q, NULL, NULL), ROT_OK);
            ld pm = spec_cubic(t, v12, N, tc, ref);
            if (pm < 0.05L)
                continue; /* near a zero of p: the direction is ill-conditioned */
            /* no sign alignment: the spec's quaternion itself */
            ck_assert_msg(qdiff(&q, ref, 1) <= 1e-14 / (double)pm, "cubic t=%.17g: %g", tc,
                          qdiff(&q, ref, 1));
        }
        rot_curve_free(cl);
        rot_curve_free(cs);
        rot_curve_free(cc);
    }
    ck_assert(mixed > 20); /* the keys did come with mixed signs */
}
END_TEST

/* At the keys the CUBICSPLINE value is v_k/|v_k| with the key's own sign;
 * at exactly 180 degrees LINEAR turns by +pi about vec(v_k^* v_{k+1}). */
START_TEST(test_keys_as_given_and_half_turn)
{
    double t[3] = {0.0, 1.0, 2.5};
    double v[36] = {0};
    /* v_0 = identity, v_1 = -identity-ish (dot < 0), v_2 = x half-turn */
    double vals[3][4] = {{0, 0, 0, 1}, {0.1, 0, 0, -0.99498743710662}, {0.6, 0.8, 0, 0}};
    for (int i = 0; i < 3; i++)
        memcpy(v + 12 * i + 4, vals[i], sizeof vals[i]);
    rot_curve *c = gltf(ROT_GLTF_CUBICSPLINE, t, v, 3);
    for (int i = 0; i < 3; i++) {
        rot_quat q;
        ck_assert_int_eq(rot_curve_eval(c, t[i], &q, NULL, NULL), ROT_OK);
        ld ref[4];
        ld m = sqrtl((ld)vals[i][0] * (ld)vals[i][0] + (ld)vals[i][1] * (ld)vals[i][1] +
                     (ld)vals[i][2] * (ld)vals[i][2] + (ld)vals[i][3] * (ld)vals[i][3]);
        for (int j = 0; j < 4; j++)
            ref[j] = (ld)vals[i][j] / m;
        ck_assert(qdiff(&q, ref, 1) <= 2e-16);
    }
    /* CLAMP beyond the last key: its value with its own sign */
    rot_quat q;
    ck_assert_int_eq(rot_curve_eval(c, 9.0, &q, NULL, NULL), ROT_OK);
    ck_assert(q.x == 0.6 && q.y == 0.8 && q.z == 0 && q.w == 0);
    rot_curve_free(c);

    double tl[2] = {0.0, 2.0}, vl[8] = {0, 0, 0, 1, 1, 0, 0, 0}; /* dot = 0 */
    c = gltf(ROT_GLTF_LINEAR, tl, vl, 2);
    for (int s = 0; s <= 8; s++) {
        double u = s / 8.0;
        rot_vec3 w;
        ck_assert_int_eq(rot_curve_eval(c, 2.0 * u, &q, &w, NULL), ROT_OK);
        ld ref[4] = {sinl((ld)(T_PI / 2 * u)), 0, 0, cosl((ld)(T_PI / 2 * u))};
        ck_assert(qdiff(&q, ref, 0) <= 4e-16);
        ck_assert(fabs(w.x - T_PI / 2) <= 1e-15 && w.y == 0 && w.z == 0);
    }
    rot_curve_free(c);
}
END_TEST

/* ---- rates against central differences ------------------------------------ */

static rot_vec3 fd_omega(const rot_curve *c, double tc, double d)
{
    rot_quat qm, qp, q0;
    ck_assert_int_eq(rot_curve_eval(c, tc - d, &qm, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_curve_eval(c, tc + d, &qp, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_curve_eval(c, tc, &q0, NULL, NULL), ROT_OK);
    /* omega = 2 vec(q^* dq/dt) (q continuous: no sign changes here) */
    rot_quat dq = {(qp.x - qm.x) / (2 * d), (qp.y - qm.y) / (2 * d), (qp.z - qm.z) / (2 * d),
                   (qp.w - qm.w) / (2 * d)};
    rot_quat cq = {-q0.x, -q0.y, -q0.z, q0.w}, m;
    rot_quat_mul(&cq, &dq, &m);
    rot_vec3 w = {2 * m.x, 2 * m.y, 2 * m.z};
    return w;
}

START_TEST(test_rates_finite_differences)
{
    t_rng r = {902};
    enum { N = 7 };
    double t[N], v12[12 * N], v4[4 * N];
    for (int trial = 0; trial < 10; trial++) {
        make_sampler(&r, N, 12, 2.0, t, v12);
        make_sampler(&r, N, 4, 2.0, t, v4);
        rot_curve *cc = gltf(ROT_GLTF_CUBICSPLINE, t, v12, N),
                  *cl = gltf(ROT_GLTF_LINEAR, t, v4, N), *cs = gltf(ROT_GLTF_STEP, t, v4, N);
        for (int s = 0; s < 60; s++) {
            size_t k = (size_t)(t_rng_uniform(&r) * (N - 1));
            double h = t[k + 1] - t[k], tc = t[k] + h * (0.05 + 0.9 * t_rng_uniform(&r));
            ld ref[4];
            if (spec_cubic(t, v12, N, tc, ref) < 0.2L)
                continue;
            double d = 1e-5 * h;
            rot_quat q;
            rot_vec3 w, a, wm, wp;
            ck_assert_int_eq(rot_curve_eval(cc, tc, &q, &w, &a), ROT_OK);
            rot_vec3 wf = fd_omega(cc, tc, d);
            double sc = fmax(1.0, t_vnorm(&w));
            ck_assert_msg(t_vec_diff(&w, &wf) <= 1e-6 * sc, "cubic omega %g",
                          t_vec_diff(&w, &wf));
            ck_assert_int_eq(rot_curve_eval(cc, tc - d, &q, &wm, NULL), ROT_OK);
            ck_assert_int_eq(rot_curve_eval(cc, tc + d, &q, &wp, NULL), ROT_OK);
            rot_vec3 af = {(wp.x - wm.x) / (2 * d), (wp.y - wm.y) / (2 * d),
                           (wp.z - wm.z) / (2 * d)};
            double sa = fmax(1.0, t_vnorm(&a)) + sc * sc;
            ck_assert_msg(t_vec_diff(&a, &af) <= 1e-5 * sa, "cubic alpha %g",
                          t_vec_diff(&a, &af));
            /* LINEAR: the constant rate of the segment, alpha = 0 */
            ck_assert_int_eq(rot_curve_eval(cl, tc, &q, &w, &a), ROT_OK);
            wf = fd_omega(cl, tc, d);
            ck_assert(t_vec_diff(&w, &wf) <= 1e-6 * fmax(1.0, t_vnorm(&w)));
            ck_assert(t_vnorm(&a) == 0.0);
            /* STEP: zero rates */
            ck_assert_int_eq(rot_curve_eval(cs, tc, &q, &w, &a), ROT_OK);
            ck_assert(t_vnorm(&w) == 0.0 && t_vnorm(&a) == 0.0);
        }
        rot_curve_free(cc);
        rot_curve_free(cl);
        rot_curve_free(cs);
    }
}
END_TEST

/* ---- zeros of p, scale, eval_n -------------------------------------------- */

START_TEST(test_cubic_zero_of_p)
{
    /* p(1/2) = 0.5 v_0 + 0.125 b_0 + 0.5 v_1 - 0.125 a_1 = 0 exactly */
    double t[2] = {0.0, 1.0};
    double v[24] = {0, 0.3, 0, 0,   0.6, 0, 0, 0.8,   0.8, 0.3, 0, -0.8,
                    0, 0.3, 0, 0,   -0.8, 0, 0, -0.6, 0, 0, 0, 0};
    rot_curve *c = gltf(ROT_GLTF_CUBICSPLINE, t, v, 2);
    rot_quat q, ql, qr;
    rot_vec3 w, a;
    ck_assert_int_eq(rot_curve_eval(c, 0.5, &q, &w, &a), ROT_OK);
    ck_assert(isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w));
    ck_assert(fabs(rot_quat_norm(&q) - 1.0) <= 1e-15);
    ck_assert(t_vnorm(&w) == 0.0 && t_vnorm(&a) == 0.0);
    /* the limit from both sides is the same rotation */
    ck_assert_int_eq(rot_curve_eval(c, 0.5 - 1e-7, &ql, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_curve_eval(c, 0.5 + 1e-7, &qr, NULL, NULL), ROT_OK);
    ck_assert_msg(rot_quat_distance(&q, &ql) <= 1e-5, "%g", rot_quat_distance(&q, &ql));
    ck_assert(rot_quat_distance(&q, &qr) <= 1e-5);
    rot_curve_free(c);
    /* v_1 = -v_0, zero tangents: p = (1 - 2 f2) v_0 vanishes at s = 1/2 */
    double v2[24] = {0};
    v2[4 + 3] = 1.0;
    v2[16 + 3] = -1.0;
    c = gltf(ROT_GLTF_CUBICSPLINE, t, v2, 2);
    for (int s = 0; s <= 100; s++) {
        ck_assert_int_eq(rot_curve_eval(c, s / 100.0, &q, &w, &a), ROT_OK);
        ck_assert(fabs(fabs(q.w) - 1.0) <= DBL_EPSILON && q.x == 0 && q.y == 0 && q.z == 0);
        ck_assert(isfinite(w.x) && isfinite(a.x));
    }
    rot_curve_free(c);
    /* wild tangents: finite unit results with ROT_OK everywhere */
    t_rng r = {903};
    for (int trial = 0; trial < 200; trial++) {
        double tw[2] = {0.0, 1e-3 + t_rng_uniform(&r)}, vw[24];
        for (int j = 0; j < 24; j++)
            vw[j] = t_rng_normal(&r) * pow(10.0, (double)(int)(t_rng_uniform(&r) * 40) - 20);
        vw[4] = 1.0;
        rot_curve *cw = NULL;
        rot_status st = rot_curve_create_gltf(ROT_GLTF_CUBICSPLINE, tw, vw, 2, &cw);
        ck_assert_int_eq(st, ROT_OK);
        for (int s = 0; s <= 50; s++) {
            ck_assert_int_eq(rot_curve_eval(cw, tw[1] * s / 50.0, &q, &w, &a), ROT_OK);
            ck_assert(fabs(rot_quat_norm(&q) - 1.0) <= 1e-14);
            ck_assert(isfinite(w.x) && isfinite(w.y) && isfinite(w.z));
            ck_assert(isfinite(a.x) && isfinite(a.y) && isfinite(a.z));
        }
        rot_curve_free(cw);
    }
}
END_TEST

START_TEST(test_cubic_scale_invariant_and_eval_n)
{
    t_rng r = {904};
    enum { N = 6, M = 300 };
    double t[N], v[12 * N], vb[12 * N], vs[12 * N];
    make_sampler(&r, N, 12, 1.0, t, v);
    for (int j = 0; j < 12 * N; j++) {
        vb[j] = v[j] * 0x1p1000; /* beyond the 2^500 scaling threshold */
        vs[j] = v[j] * 0x1p-1000;
    }
    rot_curve *c = gltf(ROT_GLTF_CUBICSPLINE, t, v, N), *cb = gltf(ROT_GLTF_CUBICSPLINE, t, vb, N),
              *cs = gltf(ROT_GLTF_CUBICSPLINE, t, vs, N);
    double ts[M];
    rot_quat qn[M];
    rot_vec3 wn[M], an[M];
    for (int s = 0; s < M; s++)
        ts[s] = t[0] - 0.5 + (t[N - 1] - t[0] + 1.0) * t_rng_uniform(&r);
    ck_assert_int_eq(rot_curve_eval_n(c, ts, M, qn, wn, an), ROT_OK);
    for (int s = 0; s < M; s++) {
        rot_quat q, qb, qs;
        rot_vec3 w, a, wb, ab;
        ck_assert_int_eq(rot_curve_eval(c, ts[s], &q, &w, &a), ROT_OK);
        /* eval_n is eval, bit for bit */
        ck_assert(memcmp(&q, &qn[s], sizeof q) == 0 && memcmp(&w, &wn[s], sizeof w) == 0 &&
                  memcmp(&a, &an[s], sizeof a) == 0);
        ck_assert_int_eq(rot_curve_eval(cb, ts[s], &qb, &wb, &ab), ROT_OK);
        ck_assert_int_eq(rot_curve_eval(cs, ts[s], &qs, NULL, NULL), ROT_OK);
        ck_assert(t_quat_diff(&q, &qb) <= 1e-15 && t_quat_diff(&q, &qs) <= 1e-15);
        ck_assert(t_vec_diff(&w, &wb) <= 1e-13 * fmax(1.0, t_vnorm(&w)));
        ck_assert(t_vec_diff(&a, &ab) <= 1e-12 * fmax(1.0, t_vnorm(&a)));
    }
    rot_curve_free(c);
    rot_curve_free(cb);
    rot_curve_free(cs);
}
END_TEST

/* A curve with one segment of huge tangents (beyond 2^500, the scaling
 * threshold) evaluates every segment with the exact size test of p's
 * terms; curves without evaluate with a cheap bound first (curve_gltf.c).
 * The two must decide alike: on the segments they share, including around
 * an exact zero of p, the rotation and both rates are the same bits. The
 * huge segment itself against the specification. */
START_TEST(test_cubic_mixed_scales_same_bits)
{
    /* segment 0: p(1/2) = 0 exactly (as in test_cubic_zero_of_p) */
    double t[3] = {0.0, 1.0, 2.0};
    double v[36] = {0, 0.3, 0, 0,   0.6, 0, 0, 0.8,   0.8, 0.3, 0, -0.8,
                    0, 0.3, 0, 0,   -0.8, 0, 0, -0.6, 0.1, 0.2, 0.3, 0.4,
                    0.2, 0.1, 0.0, -0.3, 0, 0.6, 0, 0.8, 0, 0, 0, 0};
    double vw[36];
    memcpy(vw, v, sizeof v);
    for (int j = 0; j < 4; j++) {
        vw[20 + j] *= 0x1p600; /* b_1 */
        vw[24 + j] *= 0x1p600; /* a_2 */
    }
    rot_curve *c = gltf(ROT_GLTF_CUBICSPLINE, t, v, 3), *cw = gltf(ROT_GLTF_CUBICSPLINE, t, vw, 3);
    t_rng r = {907};
    int fallback = 0;
    for (int s = 0; s < 400; s++) {
        double tc;
        if (s < 100) /* ulps around the zero at 1/2 */
            tc = 0.5 + (s - 50) * 0x1p-53;
        else if (s < 200) /* around it at growing distances */
            tc = 0.5 + ldexp(s % 2 ? 1.0 : -1.0, -2 - (s - 100) / 2);
        else
            tc = t_rng_uniform(&r);
        rot_quat q, qw;
        rot_vec3 w, ww, a, aw;
        ck_assert_int_eq(rot_curve_eval(c, tc, &q, &w, &a), ROT_OK);
        ck_assert_int_eq(rot_curve_eval(cw, tc, &qw, &ww, &aw), ROT_OK);
        ck_assert_msg(memcmp(&q, &qw, sizeof q) == 0 && memcmp(&w, &ww, sizeof w) == 0 &&
                          memcmp(&a, &aw, sizeof a) == 0,
                      "t = %.17g", tc);
        fallback += w.x == 0.0 && w.y == 0.0 && w.z == 0.0;
        ck_assert_int_eq(rot_curve_eval(c, tc, &q, NULL, NULL), ROT_OK);
        ck_assert(memcmp(&q, &qw, sizeof q) == 0); /* q alone: the same bits */
    }
    ck_assert(fallback > 0); /* the zero's fallback was reached */
    for (int s = 0; s <= 40; s++) {
        double tc = 1.0 + s / 40.0;
        rot_quat q;
        ld ref[4];
        ck_assert_int_eq(rot_curve_eval(cw, tc, &q, NULL, NULL), ROT_OK);
        ld pm = spec_cubic(t, vw, 3, tc, ref);
        ck_assert(pm > 0);
        ck_assert_msg(qdiff(&q, ref, 1) <= 1e-14, "t=%.17g: %g", tc, qdiff(&q, ref, 1));
    }
    rot_curve_free(c);
    rot_curve_free(cw);
}
END_TEST

/* Tiny spacings (rates near 1/h, alpha near 1/h^2 = 1e280): finite, and
 * against central differences at that scale (the power-of-two scaling of
 * p keeps h^2 |p|^2 normal). */
START_TEST(test_cubic_tiny_spacing_rates)
{
    t_rng r = {908};
    enum { N = 4 };
    double t[N], v[12 * N];
    for (int trial = 0; trial < 10; trial++) {
        make_sampler(&r, N, 12, 1.0, t, v);
        /* spacings 5e-147 .. 1e-145, above ROT_CURVE_MIN_SPACING; every other
         * trial with all values scaled by 2^-100 (|p| near 2^-100: without
         * the scaling h^2 |p|^2 would underflow) */
        double hs = 1e-145, vs = trial % 2 ? 0x1p-100 : 1.0;
        for (int i = 0; i < N; i++)
            t[i] *= hs;
        for (int i = 0; i < N; i++)
            for (int j = 0; j < 4; j++) { /* tangents in rad per time: scaled by 1/hs */
                v[12 * i + j] *= vs / hs;
                v[12 * i + 4 + j] *= vs;
                v[12 * i + 8 + j] *= vs / hs;
            }
        rot_curve *c = gltf(ROT_GLTF_CUBICSPLINE, t, v, N);
        for (int s = 0; s < 30; s++) {
            size_t k = (size_t)(t_rng_uniform(&r) * (N - 1));
            double h = t[k + 1] - t[k], tc = t[k] + h * (0.05 + 0.9 * t_rng_uniform(&r));
            ld ref[4];
            if (spec_cubic(t, v, N, tc, ref) < 0.2L * (ld)vs)
                continue;
            rot_quat q;
            rot_vec3 w, a, wm, wp;
            double d = 1e-5 * h;
            ck_assert_int_eq(rot_curve_eval(c, tc, &q, &w, &a), ROT_OK);
            /* in units of h (|w| h, |a| h^2 near 1: their norms do not overflow) */
            rot_vec3 wh = {w.x * h, w.y * h, w.z * h}, ah = {a.x * h * h, a.y * h * h, a.z * h * h};
            ck_assert(t_vnorm(&wh) > 0 && isfinite(t_vnorm(&ah)));
            rot_vec3 wf = fd_omega(c, tc, d);
            rot_vec3 wfh = {wf.x * h, wf.y * h, wf.z * h};
            ck_assert_msg(t_vec_diff(&wh, &wfh) <= 1e-6 * t_vnorm(&wh), "omega h %g of %g",
                          t_vec_diff(&wh, &wfh), t_vnorm(&wh));
            ck_assert_int_eq(rot_curve_eval(c, tc - d, &q, &wm, NULL), ROT_OK);
            ck_assert_int_eq(rot_curve_eval(c, tc + d, &q, &wp, NULL), ROT_OK);
            /* (wp - wm)/(2d) h^2 with d = 1e-5 h */
            double f = h / 2e-5;
            rot_vec3 afh = {(wp.x - wm.x) * f, (wp.y - wm.y) * f, (wp.z - wm.z) * f};
            double sa = t_vnorm(&ah) + t_vnorm(&wh) * t_vnorm(&wh);
            ck_assert_msg(t_vec_diff(&ah, &afh) <= 1e-5 * sa, "alpha h^2 %g of %g",
                          t_vec_diff(&ah, &afh), sa);
        }
        rot_curve_free(c);
    }
}
END_TEST

/* n = 1: constant, for every sampler; STEP at and around knots. */
START_TEST(test_one_key_and_step_knots)
{
    double t1[1] = {2.0}, v4[4] = {0, 0, 2, 0}, v12[12] = {5, 5, 5, 5, 0, 0, 2, 0, 7, 7, 7, 7};
    for (int in = 0; in < 3; in++) {
        rot_curve *c = gltf((rot_gltf_interpolation)in, t1, in == 2 ? v12 : v4, 1);
        double ts[3] = {-5.0, 2.0, 40.0};
        for (int s = 0; s < 3; s++) {
            rot_quat q;
            rot_vec3 w, a;
            ck_assert_int_eq(rot_curve_eval(c, ts[s], &q, &w, &a), ROT_OK);
            ck_assert(q.x == 0 && q.y == 0 && q.z == 1 && q.w == 0);
            ck_assert(t_vnorm(&w) == 0 && t_vnorm(&a) == 0);
        }
        rot_curve_free(c);
    }
    t_rng r = {905};
    enum { N = 8 };
    double t[N], v[4 * N];
    make_sampler(&r, N, 4, 1.0, t, v);
    rot_curve *c = gltf(ROT_GLTF_STEP, t, v, N);
    for (size_t k = 0; k < N; k++) {
        rot_quat q, qb;
        ck_assert_int_eq(rot_curve_eval(c, t[k], &q, NULL, NULL), ROT_OK);
        rot_quat key = {v[4 * k], v[4 * k + 1], v[4 * k + 2], v[4 * k + 3]};
        ck_assert(t_quat_diff(&q, &key) <= 2.3e-16);
        if (k > 0) {
            rot_quat prev = {v[4 * k - 4], v[4 * k - 3], v[4 * k - 2], v[4 * k - 1]};
            ck_assert_int_eq(rot_curve_eval(c, nextafter(t[k], -(double)INFINITY), &qb, NULL, NULL),
                             ROT_OK);
            ck_assert(t_quat_diff(&qb, &prev) <= 2.3e-16);
        }
    }
    rot_curve_free(c);
}
END_TEST

/* ---- bad input -------------------------------------------------------------- */

START_TEST(test_gltf_bad_input)
{
    double t[3] = {0.0, 1.0, 2.0};
    double v4[12] = {0, 0, 0, 1, 0.1, 0, 0, 1, 0, 0.2, 0, 1};
    double v12[36];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 12; j++)
            v12[12 * i + j] = j >= 4 && j < 8 ? v4[4 * i + (j - 4)] : 0.1 * (j + 1);
    double tc[3], v4c[12], v12c[36];
    memcpy(tc, t, sizeof t);
    memcpy(v4c, v4, sizeof v4);
    memcpy(v12c, v12, sizeof v12);
    rot_curve *sentinel = (rot_curve *)(void *)t, *c = sentinel;
    const int bad_interp[3] = {-1, 3, 1000};
    for (int j = 0; j < 3; j++)
        ck_assert_int_eq(rot_curve_create_gltf((rot_gltf_interpolation)bad_interp[j], t, v4, 3, &c),
                         ROT_EINVAL);
    for (int in = 0; in < 3; in++) {
        rot_gltf_interpolation g = (rot_gltf_interpolation)in;
        double *v = in == 2 ? v12 : v4;
        size_t per = in == 2 ? 12 : 4, off = in == 2 ? 4 : 0;
        ck_assert_int_eq(rot_curve_create_gltf(g, NULL, v, 3, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create_gltf(g, t, NULL, 3, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create_gltf(g, t, v, 3, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create_gltf(g, t, v, 0, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create_gltf(g, t, v, SIZE_MAX / 16, &c), ROT_EINVAL);
        /* times: NaN, Inf, unsorted, equal */
        double badt[4][3] = {{0, (double)NAN, 2}, {0, 1, (double)INFINITY}, {0, 2, 1}, {0, 1, 1}};
        for (int b = 0; b < 4; b++)
            ck_assert_int_eq(rot_curve_create_gltf(g, badt[b], v, 3, &c), ROT_EDOM);
        /* every component of every key (values and tangents) non-finite */
        double vb[36];
        for (size_t i = 0; i < 3 * per; i++) {
            memcpy(vb, v, 3 * per * sizeof(double));
            vb[i] = (i % 2) ? (double)NAN : -(double)INFINITY;
            ck_assert_int_eq(rot_curve_create_gltf(g, t, vb, 3, &c), ROT_EDOM);
        }
        /* a zero value quaternion (a zero tangent is fine) */
        memcpy(vb, v, 3 * per * sizeof(double));
        for (int j = 0; j < 4; j++)
            vb[per + off + (size_t)j] = 0.0;
        ck_assert_int_eq(rot_curve_create_gltf(g, t, vb, 3, &c), ROT_EDOM);
        /* EDOM wins over ERANGE */
        double ts[3] = {0.0, 1e-200, 1.0};
        ck_assert_int_eq(rot_curve_create_gltf(g, ts, vb, 3, &c), ROT_EDOM);
        ck_assert_int_eq(rot_curve_create_gltf(g, ts, v, 3, &c), ROT_ERANGE);
    }
    /* scaled tangents that overflow */
    double tl[2] = {0.0, 1e10}, vl[24] = {0, 0, 0, 0, 0, 0, 0, 1, 1e300, 0, 0, 0,
                                          0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0};
    ck_assert_int_eq(rot_curve_create_gltf(ROT_GLTF_CUBICSPLINE, tl, vl, 2, &c), ROT_ERANGE);
    /* the kind without tangents: refused by the other creators */
    rot_quat q[3] = {{0, 0, 0, 1}, {0.1, 0, 0, 1}, {0, 0.2, 0, 1}};
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_GLTF_CUBICSPLINE, t, q, 3, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_GLTF_CUBICSPLINE, t, q, 3, NULL, &c),
                     ROT_EINVAL);
    rot_pose pk[3];
    for (int i = 0; i < 3; i++) {
        pk[i].q = q[i];
        pk[i].t = (rot_vec3){(double)i, 0, 0};
    }
    rot_pose_curve *pc = (rot_pose_curve *)(void *)t;
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_GLTF_CUBICSPLINE, t, pk, 3, &pc), ROT_EINVAL);
    ck_assert_ptr_eq(pc, (rot_pose_curve *)(void *)t);
    ck_assert_ptr_eq(c, sentinel);
    /* caller data untouched */
    ck_assert(memcmp(t, tc, sizeof t) == 0 && memcmp(v4, v4c, sizeof v4) == 0 &&
              memcmp(v12, v12c, sizeof v12) == 0);
    /* and the good input works */
    c = gltf(ROT_GLTF_CUBICSPLINE, t, v12, 3);
    rot_curve_free(c);
}
END_TEST

/* Huge n (header: "ROT_EINVAL for ... an n whose storage overflows size_t"),
 * with valid arrays of 3 keys that end at a guard page: refused before
 * either array is read (a read past them is a SIGSEGV, or an ASan report
 * in the sanitizer build) and without allocating. The counts: those whose
 * values array itself overflows (SIZE_MAX / 2, SIZE_MAX), those whose
 * values fit in size_t but whose curve does not (the implementation notes:
 * a CUBICSPLINE curve keeps 96 bytes of values plus the 8-byte time, the
 * 8-byte time-index entry and the 32-byte key, 144 bytes a key; every
 * curve keeps at least the time and the key, 40 bytes): SIZE_MAX / 120
 * (the review's case, 96 n fits), SIZE_MAX / 144 + 1 and SIZE_MAX / 96 for
 * CUBICSPLINE, SIZE_MAX / 32 and SIZE_MAX / 40 + 1 (4 n doubles fit) for
 * all three. */
static int child_gltf_huge(size_t n)
{
    guarded gt, gv;
    double *t = guard_tail(3 * sizeof(double), &gt), *v = guard_tail(36 * sizeof(double), &gv);
    if (!t || !v)
        return 0;
    for (int i = 0; i < 3; i++) {
        t[i] = (double)i;
        v[12 * i + 7] = 1.0; /* v_i = identity (CUBICSPLINE); LINEAR/STEP read v[4 i ..] */
        v[4 * i + 3] = 1.0;
    }
    double tc[3], vc[36];
    memcpy(tc, t, sizeof tc);
    memcpy(vc, v, sizeof vc);
    int ok = 1;
    for (int in = 0; in < 3; in++) {
        rot_curve *c;
        sent(&c, sizeof c);
        rot_status st = rot_curve_create_gltf((rot_gltf_interpolation)in, t, v, n, &c);
        if (st != ROT_EINVAL || !SENT_OK(c)) {
            fprintf(stderr, "rot_curve_create_gltf interp %d n = %zu: status %d\n", in, n, st);
            ok = 0;
        }
    }
    if (memcmp(t, tc, sizeof tc) != 0 || memcmp(v, vc, sizeof vc) != 0)
        ok = 0;
    return ok;
}

/* Only CUBICSPLINE's storage overflows at these (LINEAR's and STEP's
 * values and curves fit): run that sampler alone. */
static int child_gltf_huge_cubic(size_t n)
{
    guarded gt, gv;
    double *t = guard_tail(3 * sizeof(double), &gt), *v = guard_tail(36 * sizeof(double), &gv);
    if (!t || !v)
        return 0;
    for (int i = 0; i < 3; i++) {
        t[i] = (double)i;
        v[12 * i + 7] = 1.0;
    }
    rot_curve *c;
    sent(&c, sizeof c);
    rot_status st = rot_curve_create_gltf(ROT_GLTF_CUBICSPLINE, t, v, n, &c);
    if (st != ROT_EINVAL || !SENT_OK(c)) {
        fprintf(stderr, "rot_curve_create_gltf CUBICSPLINE n = %zu: status %d\n", n, st);
        return 0;
    }
    return 1;
}

START_TEST(test_gltf_huge_n)
{
    const size_t all[4] = {SIZE_MAX / 2, SIZE_MAX, SIZE_MAX / 32, SIZE_MAX / 40 + 1};
    for (int i = 0; i < 4; i++) {
        const char *m = in_child(child_gltf_huge, all[i]);
        ck_assert_msg(m == NULL, "%s", m ? m : "");
    }
    const size_t cubic[3] = {SIZE_MAX / 120, SIZE_MAX / 144 + 1, SIZE_MAX / 96};
    for (int i = 0; i < 3; i++) {
        const char *m = in_child(child_gltf_huge_cubic, cubic[i]);
        ck_assert_msg(m == NULL, "%s", m ? m : "");
    }
}
END_TEST

/* ---- pose curves of kind STEP ------------------------------------------------ */

START_TEST(test_pose_step)
{
    double t[4] = {0.0, 1.0, 2.5, 3.0};
    rot_pose k[4];
    t_rng r = {906};
    for (int i = 0; i < 4; i++) {
        k[i].q = t_rng_quat(&r);
        k[i].t = (rot_vec3){t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r)};
    }
    rot_pose_curve *c = NULL;
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_STEP, t, k, 4, &c), ROT_OK);
    double ts[9] = {-1.0, 0.0, 0.5, nextafter(1.0, 0.0), 1.0, 2.0, 2.9, 3.0, 7.0};
    size_t key[9] = {0, 0, 0, 0, 1, 1, 2, 3, 3};
    rot_pose pn[9];
    rot_vec3 vn[9], wn[9];
    ck_assert_int_eq(rot_pose_curve_eval_n(c, ts, 9, pn, vn, wn), ROT_OK);
    for (int s = 0; s < 9; s++) {
        rot_pose p;
        rot_vec3 v, w;
        ck_assert_int_eq(rot_pose_curve_eval(c, ts[s], &p, &v, &w), ROT_OK);
        ck_assert(memcmp(&p, &pn[s], sizeof p) == 0);
        ck_assert(p.t.x == k[key[s]].t.x && p.t.y == k[key[s]].t.y && p.t.z == k[key[s]].t.z);
        ck_assert(t_quat_diff(&p.q, &k[key[s]].q) <= 3e-16);
        ck_assert(t_vnorm(&v) == 0 && t_vnorm(&w) == 0);
    }
    rot_pose_curve_free(c);
    /* an explicit LINEAR translation is honoured: the position moves */
    rot_pose_curve_options o;
    ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
    o.translation = ROT_POSE_TRANSLATION_LINEAR;
    ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_STEP, t, k, 4, &o, &c), ROT_OK);
    rot_pose p;
    ck_assert_int_eq(rot_pose_curve_eval(c, 0.5, &p, NULL, NULL), ROT_OK);
    ck_assert(fabs(p.t.x - 0.5 * (k[0].t.x + k[1].t.x)) <= 1e-15 * (1 + fabs(p.t.x)));
    ck_assert(t_quat_diff(&p.q, &k[0].q) <= 3e-16);
    rot_pose_curve_free(c);
}
END_TEST

static Suite *gltf_suite(void)
{
    Suite *s = suite_create("curve_gltf");
    ADD_CASE_T(s, test_samplers_match_spec, 600);
    ADD_CASE_T(s, test_keys_as_given_and_half_turn, 600);
    ADD_CASE_T(s, test_rates_finite_differences, 600);
    ADD_CASE_T(s, test_cubic_zero_of_p, 600);
    ADD_CASE_T(s, test_cubic_scale_invariant_and_eval_n, 600);
    ADD_CASE_T(s, test_cubic_mixed_scales_same_bits, 600);
    ADD_CASE_T(s, test_cubic_tiny_spacing_rates, 600);
    ADD_CASE_T(s, test_one_key_and_step_knots, 600);
    ADD_CASE_T(s, test_gltf_bad_input, 600);
    ADD_CASE_T(s, test_gltf_huge_n, 120);
    ADD_CASE_T(s, test_pose_step, 600);
    return s;
}

int main(void)
{
    return t_run_suite(gltf_suite());
}
