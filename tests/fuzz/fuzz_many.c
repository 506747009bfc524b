/* fuzz_many.c -- issue 12's engine entry points from arbitrary bytes: many
 * curves at one time (rot_curve_eval_many, rot_curve_eval_many_f32, with
 * and without cursors, any strides and base offsets), the strided and the
 * float32 eval_n (rot_curve_eval_n_strided, rot_curve_eval_n_f32), curve
 * creation from float data (rot_curve_create_f32) and the float32 batch
 * slerp (rot_slerp_n_f32). The first byte picks the part. No crash or
 * sanitizer report, and (include/rotkit.h, "Many curves at one time" and
 * "float32 batch slerp"):
 *   - rot_curve_create_f32 gives the status of rot_curve_create_ex on the
 *     widened arrays, and on success the same curve (key count, domain,
 *     memory, and rot_curve_eval bit for bit at fuzzed times); *out is
 *     untouched on error;
 *   - rot_curve_eval_many: ROT_EINVAL exactly for a bad stride, alignment or
 *     a NULL curve, else the first refusal of t by rot_curve_eval in curve
 *     order; on success every q (and omega) is rot_curve_eval's bit for bit,
 *     the bytes between elements are untouched, and a cursor is a segment
 *     holding t when t is in [t_0, t_{n-1}), unchanged otherwise; on error
 *     outputs and cursors are untouched; _f32 the same with each component
 *     the float rounding of the double result;
 *   - rot_curve_eval_n_strided: the status of rot_curve_eval_n (or
 *     ROT_EINVAL for a bad stride) and its results bit for bit, bytes
 *     between elements untouched; nothing written on error;
 *   - rot_curve_eval_n_f32: the status of rot_curve_eval_n on the widened
 *     times and the float rounding of its results bit for bit; nothing
 *     written on error; rot_curve_eval_n itself fails exactly when some
 *     rot_curve_eval fails, with rates bit for bit rot_curve_eval's;
 *   - rot_slerp_n_f32: the float rounding of rot_slerp on the widened
 *     inputs, bit for bit, for every input (raw bits, zeros, NaN, float
 *     precision unit quaternions, t anywhere), also in place (out = a or
 *     out = b); ROT_EINVAL for NULL arrays with nothing written. */
#include <float.h>
#ifdef FZ_DEBUG
#include <stdio.h>
#endif

#include "fuzz_input.h"
#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXK 6    /* curves */
#define MAXN 12   /* keys per curve */
#define MAXT 40   /* evaluation times */
#define MAXP 150  /* slerp pairs (more than two blocks of 64) */
#define SENT 0xA5 /* sentinel byte */

static const rot_curve_kind kinds[4] = {ROT_CURVE_SLERP, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD,
                                        ROT_CURVE_SPLINE};

static float fz_float_raw(fz *f)
{
    float v = 0.0f;
    for (int i = 0; i < 4; i++) {
        uint8_t b = fz_byte(f);
        memcpy((unsigned char *)&v + i, &b, 1);
    }
    return v;
}

/* A float quaternion: raw component bits, small values, or a unit
 * quaternion rounded to float (| |q|^2 - 1 | about 1e-7: the near-unit
 * series), or one of the special cases (zero, NaN, twice a unit). */
static void fz_fquat(fz *f, float q[4])
{
    uint8_t mode = fz_byte(f) % 8;
    if (mode == 0) {
        for (int i = 0; i < 4; i++)
            q[i] = fz_float_raw(f);
        return;
    }
    if (mode == 1) {
        for (int i = 0; i < 4; i++)
            q[i] = (float)fz_value(f);
        return;
    }
    double v[4], s = 0.0;
    for (int i = 0; i < 4; i++) {
        v[i] = ((double)fz_byte(f) - 127.5) / 127.5;
        s += v[i] * v[i];
    }
    if (s == 0.0)
        v[3] = s = 1.0;
    s = 1.0 / sqrt(s);
    double scale = mode == 7 ? 2.0 : 1.0;
    for (int i = 0; i < 4; i++)
        q[i] = (float)(scale * v[i] * s);
    if (mode == 6) {
        uint8_t which = fz_byte(f);
        if (which & 1)
            q[0] = q[1] = q[2] = q[3] = 0.0f;
        else
            q[which % 4 / 2 + 1] = NAN;
    }
}

/* An evaluation time for a domain [t0, t1]: inside, a knot, just outside,
 * far outside, NaN or Inf, or raw. */
static double fz_time(fz *f, const double *knots, size_t n)
{
    double t0 = knots[0], t1 = knots[n - 1];
    uint8_t mode = fz_byte(f) % 8;
    double u = (double)fz_byte(f) / 255.0;
    switch (mode) {
    case 0:
    case 1:
    case 2: {
        double t = t0 + (t1 - t0) * u;
        return t > t1 ? t1 : t;
    }
    case 3:
        return knots[fz_byte(f) % n];
    case 4:
        return (fz_byte(f) & 1) ? t0 - u * (1.0 + t1 - t0) : t1 + u * (1.0 + t1 - t0);
    case 5:
        return (fz_byte(f) & 1) ? t0 - 1e6 * (1.0 + u) : t1 + 1e6 * (1.0 + u);
    case 6:
        return (fz_byte(f) & 1) ? (double)NAN : ((fz_byte(f) & 1) ? 1.0 : -1.0) * (double)INFINITY;
    default:
        return fz_value(f);
    }
}

typedef struct fcurve {
    rot_curve *c;
    size_t n;
    float ft[MAXN], fk[4 * MAXN];
    double t[MAXN];
} fcurve;

/* A curve from float data through rot_curve_create_f32, checked against
 * rot_curve_create_ex on the widened arrays. Returns 0 if creation failed
 * (c is NULL then). */
static int fz_curve(fz *f, fcurve *fc)
{
    uint8_t o = fz_byte(f);
    rot_curve_kind kind = kinds[o % 4];
    rot_curve_options opt;
    FZ_REQUIRE(rot_curve_options_init(&opt, ROT_CURVE_OPTIONS_VERSION) == ROT_OK);
    opt.extrapolate = (rot_curve_extrapolate)((o >> 2) % 3); /* CLAMP, EXTEND, ERROR */
    opt.end = (rot_curve_end)((o >> 4) % 2);                 /* NATURAL, CLAMPED */
    opt.tangent = (rot_curve_tangent)((o >> 5) % 2);
    if (opt.end == ROT_CURVE_END_CLAMPED) {
        opt.omega_start.z = ((double)fz_byte(f) - 127.5) / 16.0;
        opt.omega_end.x = ((double)fz_byte(f) - 127.5) / 16.0;
    }
    size_t n = 1 + fz_byte(f) % MAXN;
    int raw_times = (fz_byte(f) & 7) == 7;
    float t = (float)(((double)fz_byte(f) - 127.5) / 8.0);
    for (size_t i = 0; i < n; i++) {
        if (raw_times) {
            fc->ft[i] = fz_float_raw(f);
        } else {
            /* increasing by 1/64 .. 4 (exact in float), sometimes repeated */
            uint8_t b = fz_byte(f);
            if (i > 0)
                t += b == 0 ? 0.0f : (float)b / 64.0f;
            fc->ft[i] = t;
        }
        fz_fquat(f, fc->fk + 4 * i);
    }
    fc->n = n;
    double dk[4 * MAXN];
    for (size_t i = 0; i < n; i++)
        fc->t[i] = (double)fc->ft[i];
    for (size_t i = 0; i < 4 * n; i++)
        dk[i] = (double)fc->fk[i];
    rot_curve *sent = (rot_curve *)(void *)fc, *c = sent, *d = NULL;
    rot_status st = rot_curve_create_f32(kind, fc->ft, fc->fk, n, &opt, &c);
    rot_status sd = rot_curve_create_ex(kind, fc->t, (const rot_quat *)(void *)dk, n, &opt, &d);
    FZ_REQUIRE(st == sd);
    if (st != ROT_OK) {
        FZ_REQUIRE(c == sent);
        fc->c = NULL;
        return 0;
    }
    FZ_REQUIRE(rot_curve_key_count(c) == n && rot_curve_memory(c) == rot_curve_memory(d) &&
               rot_curve_get_kind(c) == kind);
    double a0, a1, b0, b1;
    rot_curve_domain(c, &a0, &a1);
    rot_curve_domain(d, &b0, &b1);
    FZ_REQUIRE(a0 == b0 && a1 == b1 && a0 == fc->t[0] && a1 == fc->t[n - 1]);
    for (int k = 0; k < 4; k++) {
        double tt = fz_time(f, fc->t, n);
        rot_quat q1, q2;
        rot_vec3 w1, w2, al1, al2;
        memset(&q1, 0, sizeof q1);
        memset(&q2, 0, sizeof q2);
        memset(&w1, 0, sizeof w1);
        memset(&w2, 0, sizeof w2);
        memset(&al1, 0, sizeof al1);
        memset(&al2, 0, sizeof al2);
        rot_status s1 = rot_curve_eval(c, tt, &q1, &w1, &al1);
        rot_status s2 = rot_curve_eval(d, tt, &q2, &w2, &al2);
        FZ_REQUIRE(s1 == s2);
        FZ_REQUIRE(memcmp(&q1, &q2, sizeof q1) == 0 && memcmp(&w1, &w2, sizeof w1) == 0 &&
                   memcmp(&al1, &al2, sizeof al1) == 0);
    }
    rot_curve_free(d);
    fc->c = c;
    return 1;
}

/* Strides: valid ones and bad ones (0, below the element, not a multiple
 * of the alignment). */
static size_t fz_stride(fz *f, size_t elem, size_t align)
{
    static const size_t mult[8] = {0, 0, 1, 2, 3, 4, 0, 1};
    uint8_t b = fz_byte(f) % 16;
    if (b < 8)
        return elem + mult[b] * align; /* at most elem + 32 bytes */
    switch (b) {
    case 8:
        return 0;
    case 9:
        return elem - align;
    case 10:
        return elem + align / 2; /* misaligned (align > 1) */
    case 11:
        return elem + 1;
    default:
        return elem + (size_t)(b - 11) * align; /* 1 .. 4 alignments more */
    }
}

static int stride_valid(size_t s, size_t elem, size_t align)
{
    return s >= elem && s % align == 0;
}

/* ---- many curves at one time ------------------------------------------- */

static void fuzz_eval_many(fz *f)
{
    fcurve fc[MAXK];
    const rot_curve *cv[MAXK];
    size_t k = 1 + fz_byte(f) % MAXK;
    int null_curve = 0;
    for (size_t i = 0; i < k; i++) {
        if (i > 0 && (fz_byte(f) % 4) == 0) { /* repeat a curve */
            fc[i] = fc[i - 1];
            fc[i].c = NULL; /* not freed twice */
            cv[i] = cv[i - 1];
            continue;
        }
        fz_curve(f, &fc[i]);
        cv[i] = fc[i].c;
        if (!cv[i])
            null_curve = 1;
    }
    uint8_t cfg = fz_byte(f);
    int use_cursor = cfg & 1, use_omega = (cfg >> 1) & 1, misalign = ((cfg >> 2) & 7) == 7;
    size_t qs = fz_stride(f, sizeof(rot_quat), _Alignof(rot_quat));
    size_t ws = fz_stride(f, sizeof(rot_vec3), _Alignof(rot_vec3));
    size_t fqs = fz_stride(f, 4 * sizeof(float), _Alignof(float));
    size_t fws = fz_stride(f, 3 * sizeof(float), _Alignof(float));
    size_t cursor[MAXK];
    for (size_t i = 0; i < k; i++) {
        if (fz_byte(f) < 200) {
            cursor[i] = (size_t)fz_byte(f) % MAXN;
        } else { /* garbage */
            double d = fz_double(f);
            memcpy(&cursor[i], &d, sizeof cursor[i] < sizeof d ? sizeof cursor[i] : sizeof d);
        }
    }
    int frames = 1 + fz_byte(f) % 8;
    double t = 0.0;
    for (int fr = 0; fr < frames; fr++) {
        /* monotone playback mostly, any time sometimes */
        /* (fc[0].t is set even when the creation failed) */
        t = (fr > 0 && (fz_byte(f) & 3)) ? t + (double)fz_byte(f) / 128.0
                                           : fz_time(f, fc[0].t, fc[0].n);
        /* the expectation from rot_curve_eval */
        rot_quat eq[MAXK];
        rot_vec3 ew[MAXK];
        rot_status times = ROT_OK; /* the first refusal in curve order */
        for (size_t i = 0; i < k && !null_curve; i++) {
            /* omega asked for or not, as eval_many will (the splines' q
             * may differ in the last bit between the two) */
            rot_status s = rot_curve_eval(cv[i], t, &eq[i], use_omega ? &ew[i] : NULL, NULL);
            if (s != ROT_OK) {
                times = s;
                break;
            }
        }
        int strides_ok = stride_valid(qs, sizeof(rot_quat), 8) &&
                         (!use_omega || stride_valid(ws, sizeof(rot_vec3), 8)) && !misalign;
        rot_status expect = (!strides_ok || null_curve) ? ROT_EINVAL : times;
        /* double outputs */
        _Alignas(16) unsigned char qb[MAXK * 64 + 16], wb[MAXK * 64 + 16], ref[MAXK * 64 + 16];
        memset(qb, SENT, sizeof qb);
        memset(wb, SENT, sizeof wb);
        size_t off = misalign ? 4 : 0;
        size_t cur0[MAXK];
        memcpy(cur0, cursor, sizeof cursor);
        rot_status st = rot_curve_eval_many(cv, k, t, use_cursor ? cursor : NULL,
                                            (rot_quat *)(void *)(qb + off), qs,
                                            use_omega ? (rot_vec3 *)(void *)(wb + off) : NULL, ws);
        FZ_REQUIRE(st == expect);
        if (st != ROT_OK) {
            memset(ref, SENT, sizeof ref);
            FZ_REQUIRE(memcmp(qb, ref, sizeof qb) == 0 && memcmp(wb, ref, sizeof wb) == 0);
            FZ_REQUIRE(memcmp(cur0, cursor, sizeof cursor) == 0);
        } else {
            memset(ref, SENT, sizeof ref);
            for (size_t i = 0; i < k; i++)
                memcpy(ref + i * qs, &eq[i], sizeof(rot_quat));
#ifdef FZ_DEBUG
            for (size_t i = 0; i < k; i++) {
                rot_quat g;
                memcpy(&g, qb + i * qs, sizeof g);
                if (memcmp(&g, &eq[i], sizeof g))
                    fprintf(stderr, "curve %zu kind %d n %zu t %.17g cursor %d %zu->%zu: %.17g %.17g %.17g %.17g vs %.17g %.17g %.17g %.17g\n",
                            i, (int)rot_curve_get_kind(cv[i]), fc[i].n, t, use_cursor, cur0[i], cursor[i], g.x, g.y, g.z, g.w,
                            eq[i].x, eq[i].y, eq[i].z, eq[i].w);
            }
#endif
            FZ_REQUIRE(memcmp(qb, ref, sizeof qb) == 0);
            memset(ref, SENT, sizeof ref);
            if (use_omega)
                for (size_t i = 0; i < k; i++)
                    memcpy(ref + i * ws, &ew[i], sizeof(rot_vec3));
            FZ_REQUIRE(memcmp(wb, ref, sizeof wb) == 0);
            for (size_t i = 0; i < k; i++) {
                const double *tk = fc[i].t; /* a repeated curve's copy of the times */
                size_t n = fc[i].n;
                if (!use_cursor)
                    break;
                if (n >= 2 && t >= tk[0] && t < tk[n - 1]) {
                    /* repeated curves share one time array; each cursor
                     * entry is its own */
                    FZ_REQUIRE(cursor[i] <= n - 2 && tk[cursor[i]] <= t &&
                               t < tk[cursor[i] + 1]);
                } else {
                    FZ_REQUIRE(cursor[i] == cur0[i]);
                }
            }
        }
        /* float outputs (the cursors continue from where they are) */
        int fstrides_ok = stride_valid(fqs, 16, 4) && (!use_omega || stride_valid(fws, 12, 4)) &&
                          !misalign;
        rot_status fexpect = (!fstrides_ok || null_curve) ? ROT_EINVAL : times;
        memset(qb, SENT, sizeof qb);
        memset(wb, SENT, sizeof wb);
        memcpy(cur0, cursor, sizeof cursor);
        size_t foff = misalign ? 2 : 0;
        st = rot_curve_eval_many_f32(cv, k, t, use_cursor ? cursor : NULL,
                                     (float *)(void *)(qb + foff), fqs,
                                     use_omega ? (float *)(void *)(wb + foff) : NULL, fws);
        FZ_REQUIRE(st == fexpect);
        memset(ref, SENT, sizeof ref);
        if (st != ROT_OK) {
            FZ_REQUIRE(memcmp(qb, ref, sizeof qb) == 0 && memcmp(wb, ref, sizeof wb) == 0);
            FZ_REQUIRE(memcmp(cur0, cursor, sizeof cursor) == 0);
        } else {
            for (size_t i = 0; i < k; i++) {
                float v[4] = {(float)eq[i].x, (float)eq[i].y, (float)eq[i].z, (float)eq[i].w};
                memcpy(ref + i * fqs, v, sizeof v);
            }
            FZ_REQUIRE(memcmp(qb, ref, sizeof qb) == 0);
            memset(ref, SENT, sizeof ref);
            if (use_omega)
                for (size_t i = 0; i < k; i++) {
                    float v[3] = {(float)ew[i].x, (float)ew[i].y, (float)ew[i].z};
                    memcpy(ref + i * fws, v, sizeof v);
                }
            FZ_REQUIRE(memcmp(wb, ref, sizeof wb) == 0);
        }
    }
    /* k = 0 is a no-op, NULLs allowed */
    FZ_REQUIRE(rot_curve_eval_many(NULL, 0, t, NULL, NULL, 0, NULL, 0) == ROT_OK);
    FZ_REQUIRE(rot_curve_eval_many_f32(NULL, 0, t, NULL, NULL, 0, NULL, 0) == ROT_OK);
    for (size_t i = 0; i < k; i++)
        rot_curve_free(fc[i].c);
}

/* ---- eval_n: strided and float32 ---------------------------------------- */

static void fuzz_eval_n(fz *f)
{
    fcurve fc;
    if (!fz_curve(f, &fc))
        return;
    rot_curve *c = fc.c;
    size_t m = 1 + fz_byte(f) % MAXT;
    uint8_t cfg = fz_byte(f);
    int sorted = cfg & 1, use_w = (cfg >> 1) & 1, use_a = (cfg >> 2) & 1,
        misalign = ((cfg >> 3) & 7) == 7;
    double t[MAXT];
    float ft[MAXT];
    for (size_t i = 0; i < m; i++) {
        double x = fz_time(f, fc.t, fc.n);
        if (sorted && i > 0 && !(x >= t[i - 1]) && isfinite(t[i - 1]))
            x = t[i - 1] + fabs(fmod(isfinite(x) ? x : 0.0, 0.5));
        ft[i] = (float)x; /* the float times, widened below: the double times of the check */
        t[i] = (fz_byte(f) & 1) ? x : (double)ft[i];
    }
    /* the reference: rot_curve_eval_n, and rot_curve_eval sample by sample */
    static rot_quat q[MAXT];
    static rot_vec3 w[MAXT], a[MAXT];
    memset(q, SENT, sizeof q);
    memset(w, SENT, sizeof w);
    memset(a, SENT, sizeof a);
    rot_status expect = rot_curve_eval_n(c, t, m, q, use_w ? w : NULL, use_a ? a : NULL);
    if (expect != ROT_OK) { /* nothing written */
        static unsigned char s0[sizeof q];
        memset(s0, SENT, sizeof s0);
        FZ_REQUIRE(memcmp(q, s0, sizeof q) == 0 && memcmp(w, s0, sizeof w) == 0 &&
                   memcmp(a, s0, sizeof a) == 0);
    }
    rot_status first = ROT_OK;
    for (size_t i = 0; i < m && first == ROT_OK; i++) {
        rot_quat qq;
        rot_vec3 ww, aa;
        first = rot_curve_eval(c, t[i], &qq, &ww, &aa);
        if (first == ROT_OK && expect == ROT_OK) {
            if (use_w)
                FZ_REQUIRE(memcmp(&ww, &w[i], sizeof ww) == 0);
            if (use_a)
                FZ_REQUIRE(memcmp(&aa, &a[i], sizeof aa) == 0);
            const double *p = &qq.x, *r = &q[i].x;
            for (int j = 0; j < 4; j++)
                FZ_REQUIRE(fabs(p[j] - r[j]) <= 4.0 * DBL_EPSILON);
        }
    }
    FZ_REQUIRE(first == expect);
    /* strided */
    size_t qs = fz_stride(f, sizeof(rot_quat), 8), ws = fz_stride(f, sizeof(rot_vec3), 8),
           as = fz_stride(f, sizeof(rot_vec3), 8);
    int ok = stride_valid(qs, 32, 8) && (!use_w || stride_valid(ws, 24, 8)) &&
             (!use_a || stride_valid(as, 24, 8)) && !misalign;
    static _Alignas(16) unsigned char qb[MAXT * 64 + 16], wb[MAXT * 64 + 16], ab[MAXT * 64 + 16],
        ref[MAXT * 64 + 16];
    memset(qb, SENT, sizeof qb);
    memset(wb, SENT, sizeof wb);
    memset(ab, SENT, sizeof ab);
    size_t off = misalign ? 4 : 0;
    rot_status st = rot_curve_eval_n_strided(c, t, m, (rot_quat *)(void *)(qb + off), qs,
                                             use_w ? (rot_vec3 *)(void *)(wb + off) : NULL, ws,
                                             use_a ? (rot_vec3 *)(void *)(ab + off) : NULL, as);
    FZ_REQUIRE(st == (ok ? expect : ROT_EINVAL));
    memset(ref, SENT, sizeof ref);
    if (st != ROT_OK) {
        FZ_REQUIRE(memcmp(qb, ref, sizeof qb) == 0 && memcmp(wb, ref, sizeof wb) == 0 &&
                   memcmp(ab, ref, sizeof ab) == 0);
    } else {
        for (size_t i = 0; i < m; i++)
            memcpy(ref + i * qs, &q[i], sizeof q[i]);
        FZ_REQUIRE(memcmp(qb, ref, sizeof qb) == 0);
        memset(ref, SENT, sizeof ref);
        if (use_w)
            for (size_t i = 0; i < m; i++)
                memcpy(ref + i * ws, &w[i], sizeof w[i]);
        FZ_REQUIRE(memcmp(wb, ref, sizeof wb) == 0);
        memset(ref, SENT, sizeof ref);
        if (use_a)
            for (size_t i = 0; i < m; i++)
                memcpy(ref + i * as, &a[i], sizeof a[i]);
        FZ_REQUIRE(memcmp(ab, ref, sizeof ab) == 0);
    }
    /* float32: the reference on the widened float times */
    double tw[MAXT];
    for (size_t i = 0; i < m; i++)
        tw[i] = (double)ft[i];
    expect = rot_curve_eval_n(c, tw, m, q, use_w ? w : NULL, use_a ? a : NULL);
    static float fq[4 * MAXT + 4], fw[3 * MAXT + 4], fa[3 * MAXT + 4];
    memset(fq, SENT, sizeof fq);
    memset(fw, SENT, sizeof fw);
    memset(fa, SENT, sizeof fa);
    st = rot_curve_eval_n_f32(c, ft, m, fq, use_w ? fw : NULL, use_a ? fa : NULL);
    FZ_REQUIRE(st == expect);
    memset(ref, SENT, sizeof ref);
    if (st != ROT_OK) {
        FZ_REQUIRE(memcmp(fq, ref, sizeof fq) == 0 && memcmp(fw, ref, sizeof fw) == 0 &&
                   memcmp(fa, ref, sizeof fa) == 0);
    } else {
        for (size_t i = 0; i < m; i++) {
            const double *p = &q[i].x;
            for (size_t j = 0; j < 4; j++) {
                float v = (float)p[j];
                FZ_REQUIRE(memcmp(&v, &fq[4 * i + j], sizeof v) == 0);
            }
            for (size_t j = 0; j < 3; j++) {
                float vw = (float)(&w[i].x)[j], va = (float)(&a[i].x)[j];
                if (use_w)
                    FZ_REQUIRE(memcmp(&vw, &fw[3 * i + j], sizeof vw) == 0);
                if (use_a)
                    FZ_REQUIRE(memcmp(&va, &fa[3 * i + j], sizeof va) == 0);
            }
        }
        FZ_REQUIRE(memcmp(fq + 4 * m, ref, sizeof(float) * 4) == 0);
        FZ_REQUIRE(memcmp(fw + 3 * m, ref, sizeof(float) * 4) == 0);
        FZ_REQUIRE(memcmp(fa + 3 * m, ref, sizeof(float) * 4) == 0);
        if (!use_w)
            FZ_REQUIRE(memcmp(fw, ref, sizeof fw) == 0);
        if (!use_a)
            FZ_REQUIRE(memcmp(fa, ref, sizeof fa) == 0);
    }
    /* bad input: NULL t or q with m > 0; n = 0 is a no-op */
    FZ_REQUIRE(rot_curve_eval_n_f32(c, NULL, m, fq, NULL, NULL) == ROT_EINVAL);
    FZ_REQUIRE(rot_curve_eval_n_f32(c, ft, m, NULL, NULL, NULL) == ROT_EINVAL);
    FZ_REQUIRE(rot_curve_eval_n_f32(NULL, ft, m, fq, NULL, NULL) == ROT_EINVAL);
    FZ_REQUIRE(rot_curve_eval_n_f32(c, NULL, 0, NULL, NULL, NULL) == ROT_OK);
    FZ_REQUIRE(rot_curve_eval_n_strided(c, NULL, m, (rot_quat *)(void *)qb, 32, NULL, 0, NULL,
                                        0) == ROT_EINVAL);
    FZ_REQUIRE(rot_curve_eval_n_f32(c, ft, SIZE_MAX / 8, fq, NULL, NULL) == ROT_EINVAL);
    rot_curve_free(c);
}

/* ---- float32 batch slerp ------------------------------------------------- */

static void fuzz_slerp_f32(fz *f)
{
    size_t n = fz_byte(f) % (MAXP + 1);
    if (fz_byte(f) & 1)
        n = n % 8;
    static float a[4 * MAXP], b[4 * MAXP], t[MAXP], out[4 * MAXP], ref[4 * MAXP], c[4 * MAXP];
    int same = fz_byte(f) % 4 == 0; /* runs of one pair: a = b now and then */
    for (size_t i = 0; i < n; i++) {
        fz_fquat(f, a + 4 * i);
        if (same && (fz_byte(f) & 1))
            memcpy(b + 4 * i, a + 4 * i, 4 * sizeof(float));
        else
            fz_fquat(f, b + 4 * i);
        uint8_t tm = fz_byte(f) % 8;
        if (tm < 4)
            t[i] = (float)fz_byte(f) / 255.0f;
        else if (tm == 4)
            t[i] = (float)(fz_byte(f) % 2);
        else if (tm == 5)
            t[i] = ((float)fz_byte(f) - 127.5f) / 32.0f; /* about [-4, 4] */
        else
            t[i] = fz_float_raw(f);
    }
    for (size_t i = 0; i < n; i++) {
        rot_quat qa = {(double)a[4 * i], (double)a[4 * i + 1], (double)a[4 * i + 2],
                       (double)a[4 * i + 3]};
        rot_quat qb = {(double)b[4 * i], (double)b[4 * i + 1], (double)b[4 * i + 2],
                       (double)b[4 * i + 3]};
        rot_quat o;
        rot_slerp(&qa, &qb, (double)t[i], &o);
        ref[4 * i] = (float)o.x;
        ref[4 * i + 1] = (float)o.y;
        ref[4 * i + 2] = (float)o.z;
        ref[4 * i + 3] = (float)o.w;
    }
    memset(out, SENT, sizeof out);
    FZ_REQUIRE(rot_slerp_n_f32(a, b, t, n, out) == ROT_OK);
    FZ_REQUIRE(memcmp(out, ref, 4 * n * sizeof(float)) == 0);
    unsigned char sent[sizeof out];
    memset(sent, SENT, sizeof sent);
    FZ_REQUIRE(memcmp(out + 4 * n, sent, (4 * MAXP - 4 * n) * sizeof(float)) == 0);
    /* in place: out = a, then out = b */
    memcpy(c, a, 4 * n * sizeof(float));
    FZ_REQUIRE(rot_slerp_n_f32(c, b, t, n, c) == ROT_OK);
    FZ_REQUIRE(memcmp(c, ref, 4 * n * sizeof(float)) == 0);
    memcpy(c, b, 4 * n * sizeof(float));
    FZ_REQUIRE(rot_slerp_n_f32(a, c, t, n, c) == ROT_OK);
    FZ_REQUIRE(memcmp(c, ref, 4 * n * sizeof(float)) == 0);
    /* bad input writes nothing */
    if (n > 0) {
        memset(out, SENT, sizeof out);
        FZ_REQUIRE(rot_slerp_n_f32(NULL, b, t, n, out) == ROT_EINVAL);
        FZ_REQUIRE(rot_slerp_n_f32(a, NULL, t, n, out) == ROT_EINVAL);
        FZ_REQUIRE(rot_slerp_n_f32(a, b, NULL, n, out) == ROT_EINVAL);
        FZ_REQUIRE(rot_slerp_n_f32(a, b, t, SIZE_MAX / 16, out) == ROT_EINVAL);
        FZ_REQUIRE(memcmp(out, sent, sizeof out) == 0);
        FZ_REQUIRE(rot_slerp_n_f32(a, b, t, n, NULL) == ROT_EINVAL);
    }
    FZ_REQUIRE(rot_slerp_n_f32(NULL, NULL, NULL, 0, NULL) == ROT_OK);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f = {data, size};
    switch (fz_byte(&f) % 3) {
    case 0:
        fuzz_eval_many(&f);
        break;
    case 1:
        fuzz_eval_n(&f);
        break;
    default:
        fuzz_slerp_f32(&f);
        break;
    }
    return 0;
}
