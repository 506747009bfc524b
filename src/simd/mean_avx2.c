/*
 * simd/mean_avx2.c -- the means' block kernels on AVX2, four samples per
 * step (see simd/mean_lanes.h for what each one promises):
 *   QUAT     lane j of every accumulator is chain j of the portable kernel;
 *   KARCHER  the portable kernel's two chains (even and odd offsets), each
 *            step adding its first pair, then its second.
 * Both give the portable kernels' bits. Compiled with -mavx2 -mfma
 * (CMake's ROTKIT_AVX2_SOURCES), called only when the dispatch chose AVX2.
 * No fused multiply-add (contraction is off and none is written).
 */
#include "internal.h"
#include "numerics.h"

#include "simd/mean_lanes.h"

#if ROT_I_BUILD_AVX2
#include <immintrin.h>

/* Four quaternions q[0..3] as lanes x, y, z, w: two 128-bit halves per
 * register (q0 | q2 and q1 | q3), then one unpack per component. */
static inline void load4(const double *p, __m256d *x, __m256d *y, __m256d *z, __m256d *w)
{
    __m256d a02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p)),
                                       _mm_loadu_pd(p + 8), 1);
    __m256d a13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + 4)),
                                       _mm_loadu_pd(p + 12), 1);
    __m256d b02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + 2)),
                                       _mm_loadu_pd(p + 10), 1);
    __m256d b13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + 6)),
                                       _mm_loadu_pd(p + 14), 1);
    *x = _mm256_unpacklo_pd(a02, a13);
    *y = _mm256_unpackhi_pd(a02, a13);
    *z = _mm256_unpacklo_pd(b02, b13);
    *w = _mm256_unpackhi_pd(b02, b13);
}

/* Two quaternions q[0..1] in lanes 0, 1 (lanes 2, 3 repeat them). */
static inline void load2(const double *p, __m256d *x, __m256d *y, __m256d *z, __m256d *w)
{
    __m256d a = _mm256_broadcast_pd((const __m128d *)(const void *)p);
    __m256d b = _mm256_broadcast_pd((const __m128d *)(const void *)(p + 4));
    __m256d c = _mm256_broadcast_pd((const __m128d *)(const void *)(p + 2));
    __m256d d = _mm256_broadcast_pd((const __m128d *)(const void *)(p + 6));
    *x = _mm256_unpacklo_pd(a, b);
    *y = _mm256_unpackhi_pd(a, b);
    *z = _mm256_unpacklo_pd(c, d);
    *w = _mm256_unpackhi_pd(c, d);
}

typedef struct acc4 {
    __m256d sx, sy, sz, sw, h;
} acc4;

/* 2^-20 rounded up to the next double: for a double a >= 0, LIM - a > 0
 * exactly when a <= 2^-20 (a rounded difference has the sign of the exact
 * one). */
#define LIM (0x1p-20 + 0x1p-72)

/* One step: the four (or, with pair, the first two) samples in x..w with
 * weights wk into a (other lanes unchanged). The sums: the operations of
 * the portable kernel in src/mean_quat.c, in its order. The decisions in
 * one accumulator h = min(margin, LIM - | |q|^2 - 1 |) (one register, not
 * two: the loop has too few), which is > 0 exactly when the portable
 * kernel would find margin > 0 and emax <= 2^-20 (NaN aside: a NaN
 * sample makes the sums non-finite, and the caller checks them). */
static inline void step4(acc4 *a, __m256d x, __m256d y, __m256d z, __m256d ww, __m256d wk,
                         int weighted, int pair, __m256d rx, __m256d ry, __m256d rz,
                         __m256d rw)
{
    const __m256d one = _mm256_set1_pd(1.0), sign = _mm256_set1_pd(-0.0);
    const __m256d half = _mm256_set1_pd(0.5), c38 = _mm256_set1_pd(0.375);
    const __m256d t2v = _mm256_set1_pd(ROT_I_QUAT_COS_FAST * ROT_I_QUAT_COS_FAST);
    __m256d n2 = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, x),
                                                           _mm256_mul_pd(y, y)),
                                             _mm256_mul_pd(z, z)),
                               _mm256_mul_pd(ww, ww));
    __m256d d = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, rx),
                                                          _mm256_mul_pd(y, ry)),
                                            _mm256_mul_pd(z, rz)),
                              _mm256_mul_pd(ww, rw));
    __m256d e = _mm256_sub_pd(n2, one);
    __m256d g = _mm256_sub_pd(_mm256_mul_pd(d, d), _mm256_mul_pd(t2v, n2));
    if (weighted)
        g = _mm256_blendv_pd(one, g, _mm256_cmp_pd(wk, _mm256_setzero_pd(), _CMP_GT_OQ));
    /* minpd(a, b) is a < b ? a : b */
    __m256d h = _mm256_min_pd(_mm256_min_pd(g, _mm256_sub_pd(_mm256_set1_pd(LIM),
                                                             _mm256_andnot_pd(sign, e))),
                              a->h);
    __m256d f = _mm256_sub_pd(one, _mm256_mul_pd(e, _mm256_sub_pd(half, _mm256_mul_pd(c38, e))));
    if (weighted)
        f = _mm256_mul_pd(wk, f);
    f = _mm256_xor_pd(f, _mm256_and_pd(d, sign));
    __m256d sx = _mm256_add_pd(a->sx, _mm256_mul_pd(f, x));
    __m256d sy = _mm256_add_pd(a->sy, _mm256_mul_pd(f, y));
    __m256d sz = _mm256_add_pd(a->sz, _mm256_mul_pd(f, z));
    __m256d sw = _mm256_add_pd(a->sw, _mm256_mul_pd(f, ww));
    if (pair) {
        /* lanes 0 and 1 only: a blend, not an addition of 0 (which would
         * turn a -0 chain into +0) */
        sx = _mm256_blend_pd(a->sx, sx, 3);
        sy = _mm256_blend_pd(a->sy, sy, 3);
        sz = _mm256_blend_pd(a->sz, sz, 3);
        sw = _mm256_blend_pd(a->sw, sw, 3);
        h = _mm256_blend_pd(a->h, h, 3);
    }
    a->sx = sx, a->sy = sy, a->sz = sz, a->sw = sw, a->h = h;
}

/* (c0 + c2) + (c1 + c3) */
static inline double chains_sum(__m256d c)
{
    __m128d s = _mm_add_pd(_mm256_castpd256_pd128(c), _mm256_extractf128_pd(c, 1));
    return _mm_cvtsd_f64(s) + _mm_cvtsd_f64(_mm_unpackhi_pd(s, s));
}

static inline int block4(const rot_quat *q, const double *w, size_t b, size_t end, rot_quat r,
                         int weighted, rot_i_quat_block *o)
{
    const __m256d rx = _mm256_set1_pd(r.x), ry = _mm256_set1_pd(r.y);
    const __m256d rz = _mm256_set1_pd(r.z), rw = _mm256_set1_pd(r.w);
    const __m256d one = _mm256_set1_pd(1.0);
    acc4 a = {_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd(),
              _mm256_setzero_pd(), one};
    const double *p = &q[0].x;
    size_t k = b;
    __m256d x, y, z, ww, wk = one;
    for (; k + 3 < end; k += 4) {
        load4(p + 4 * k, &x, &y, &z, &ww);
        if (weighted)
            wk = _mm256_loadu_pd(w + k);
        step4(&a, x, y, z, ww, wk, weighted, 0, rx, ry, rz, rw);
    }
    if (k + 1 < end) {
        load2(p + 4 * k, &x, &y, &z, &ww);
        if (weighted)
            wk = _mm256_broadcast_pd((const __m128d *)(const void *)(w + k));
        step4(&a, x, y, z, ww, wk, weighted, 1, rx, ry, rz, rw);
    }
    /* every lane of h > 0 (a NaN lane fails too) */
    int clean = _mm256_movemask_pd(_mm256_cmp_pd(a.h, _mm256_setzero_pd(), _CMP_GT_OQ)) == 15;
    o->x = chains_sum(a.sx);
    o->y = chains_sum(a.sy);
    o->z = chains_sum(a.sz);
    o->w = chains_sum(a.sw);
    o->margin = 1.0;
    o->emax = 0.0;
    return clean;
}

int rot_i_quat_block_avx2(const rot_quat *q, const double *w, size_t b, size_t end, rot_quat r,
                          rot_i_quat_block *o)
{
    return w ? block4(q, w, b, end, r, 1, o) : block4(q, NULL, b, end, r, 0, o);
}

/* ---- KARCHER: w_k Log(mc q_k) summed, max |Log|^2 ------------------------ */

#define KA_MUL(a, b) _mm256_mul_pd(a, b)
#define KA_ADD(a, b) _mm256_add_pd(a, b)
#define KA_K(a) _mm256_set1_pd(a)

/* The logs of mc q_k for the four (or two, repeated) samples in bx..bw:
 * the Hamilton product as rot_i_qmul and the rational Log as
 * rot_i_quat_log_rat, lane by lane (the portable lanes' operations, in
 * their order). Returns the lanes' range mask (rot_i_quat_log_rat_ok) as
 * 4 bits. */
static inline int karcher_log4(rot_quat mc, __m256d bx, __m256d by, __m256d bz, __m256d bw,
                               __m256d *lx, __m256d *ly, __m256d *lz, __m256d *t2)
{
    const __m256d ax = _mm256_set1_pd(mc.x), ay = _mm256_set1_pd(mc.y);
    const __m256d az = _mm256_set1_pd(mc.z), aw = _mm256_set1_pd(mc.w);
    __m256d x = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(aw, bx), _mm256_mul_pd(ax, bw)),
                              _mm256_sub_pd(_mm256_mul_pd(ay, bz), _mm256_mul_pd(az, by)));
    __m256d y = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(aw, by), _mm256_mul_pd(ay, bw)),
                              _mm256_sub_pd(_mm256_mul_pd(az, bx), _mm256_mul_pd(ax, bz)));
    __m256d z = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(aw, bz), _mm256_mul_pd(az, bw)),
                              _mm256_sub_pd(_mm256_mul_pd(ax, by), _mm256_mul_pd(ay, bx)));
    __m256d w = _mm256_sub_pd(_mm256_sub_pd(_mm256_mul_pd(aw, bw), _mm256_mul_pd(ax, bx)),
                              _mm256_add_pd(_mm256_mul_pd(ay, by), _mm256_mul_pd(az, bz)));
    __m256d s = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y)),
                              _mm256_mul_pd(z, z));
    __m256d c = _mm256_mul_pd(w, w);
    __m256d n2 = _mm256_add_pd(s, c);
    __m256d in = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(n2, _mm256_set1_pd(0.5), _CMP_GT_OQ),
                                             _mm256_cmp_pd(n2, _mm256_set1_pd(2.0), _CMP_LT_OQ)),
                               _mm256_cmp_pd(s, c, _CMP_LE_OQ));
    __m256d pt, qt;
    ROT_I_ATANC_RAT_HOM_OPS(__m256d, KA_MUL, KA_ADD, KA_K, s, c, pt, qt);
    __m256d f = _mm256_div_pd(_mm256_mul_pd(_mm256_set1_pd(2.0), pt), _mm256_mul_pd(w, qt));
    *t2 = _mm256_mul_pd(_mm256_mul_pd(f, f), s);
    *lx = _mm256_mul_pd(x, f);
    *ly = _mm256_mul_pd(y, f);
    *lz = _mm256_mul_pd(z, f);
    return _mm256_movemask_pd(in);
}

static inline double lane_of(__m256d v, int i)
{
    double a[4];
    _mm256_storeu_pd(a, v);
    return a[i];
}

/* A pair (lanes 2j, 2j + 1) not both in range: both from slow, as the
 * portable kernel does. */
static void karcher_fix_pair(const rot_quat *q, size_t k, int j, rot_quat mc,
                             rot_i_karcher_log_fn slow, __m256d *lx, __m256d *ly, __m256d *lz,
                             __m256d *t2)
{
    double x[4], y[4], z[4], t[4];
    _mm256_storeu_pd(x, *lx);
    _mm256_storeu_pd(y, *ly);
    _mm256_storeu_pd(z, *lz);
    _mm256_storeu_pd(t, *t2);
    for (int i = 2 * j; i < 2 * j + 2; i++) {
        rot_vec3 v = slow(rot_i_qmul(mc, q[k + (size_t)i]), &t[i]);
        x[i] = v.x, y[i] = v.y, z[i] = v.z;
    }
    *lx = _mm256_loadu_pd(x);
    *ly = _mm256_loadu_pd(y);
    *lz = _mm256_loadu_pd(z);
    *t2 = _mm256_loadu_pd(t);
}

void rot_i_karcher_block_avx2(const rot_quat *q, const double *w, size_t b, size_t end,
                              rot_quat mc, rot_i_karcher_log_fn slow, rot_vec3 *out,
                              double *bmax_out)
{
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    /* the portable kernel's two chains: lane 0 even offsets, lane 1 odd */
    __m128d sx = _mm_setzero_pd(), sy = sx, sz = sx;
    __m256d tm = zero;
    const double *p = &q[0].x;
    size_t k = b;
    while (k + 2 <= end) {
        int four = k + 4 <= end;
        __m256d bx, by, bz, bw, lx, ly, lz, t2, wk;
        if (four)
            load4(p + 4 * k, &bx, &by, &bz, &bw);
        else
            load2(p + 4 * k, &bx, &by, &bz, &bw);
        int ok = karcher_log4(mc, bx, by, bz, bw, &lx, &ly, &lz, &t2);
        if ((ok & 3) != 3)
            karcher_fix_pair(q, k, 0, mc, slow, &lx, &ly, &lz, &t2);
        if (four && (ok & 12) != 12)
            karcher_fix_pair(q, k, 1, mc, slow, &lx, &ly, &lz, &t2);
        if (!w)
            wk = one;
        else if (four)
            wk = _mm256_loadu_pd(w + k);
        else
            wk = _mm256_broadcast_pd((const __m128d *)(const void *)(w + k));
        __m256d live = _mm256_cmp_pd(wk, zero, _CMP_GT_OQ);
        /* a zero weight adds nothing (the sums stay exact: 0 * finite) */
        lx = _mm256_blendv_pd(zero, lx, live);
        ly = _mm256_blendv_pd(zero, ly, live);
        lz = _mm256_blendv_pd(zero, lz, live);
        t2 = _mm256_blendv_pd(zero, t2, live);
        __m256d vx = _mm256_mul_pd(wk, lx), vy = _mm256_mul_pd(wk, ly);
        __m256d vz = _mm256_mul_pd(wk, lz);
        sx = _mm_add_pd(sx, _mm256_castpd256_pd128(vx));
        sy = _mm_add_pd(sy, _mm256_castpd256_pd128(vy));
        sz = _mm_add_pd(sz, _mm256_castpd256_pd128(vz));
        if (four) {
            sx = _mm_add_pd(sx, _mm256_extractf128_pd(vx, 1));
            sy = _mm_add_pd(sy, _mm256_extractf128_pd(vy, 1));
            sz = _mm_add_pd(sz, _mm256_extractf128_pd(vz, 1));
        }
        /* the portable select t2 > tm ? t2 : tm (maxpd, a NaN t2 is
         * dropped); two repeated lanes change no maximum */
        tm = _mm256_max_pd(t2, tm);
        k += four ? 4 : 2;
    }
    rot_vec3 o = rot_i_vec3(_mm_cvtsd_f64(sx) + _mm_cvtsd_f64(_mm_unpackhi_pd(sx, sx)),
                            _mm_cvtsd_f64(sy) + _mm_cvtsd_f64(_mm_unpackhi_pd(sy, sy)),
                            _mm_cvtsd_f64(sz) + _mm_cvtsd_f64(_mm_unpackhi_pd(sz, sz)));
    double bmax = 0.0;
    for (int i = 0; i < 4; i++) {
        double t = lane_of(tm, i);
        bmax = t > bmax ? t : bmax;
    }
    for (; k < end; k++) {
        double wk = w ? w[k] : 1.0;
        if (wk == 0.0)
            continue;
        double t2;
        rot_vec3 v = slow(rot_i_qmul(mc, q[k]), &t2);
        o.x += wk * v.x;
        o.y += wk * v.y;
        o.z += wk * v.z;
        bmax = t2 > bmax ? t2 : bmax;
    }
    *out = o;
    *bmax_out = bmax;
}
#undef KA_MUL
#undef KA_ADD
#undef KA_K

#else
typedef int rot_i_mean_avx2_unused;
#endif
