/*
 * simd/mean_avx2.c -- the means' block kernels on AVX2, four samples per
 * step (see simd/mean_lanes.h for what each one promises):
 *   QUAT     lane j of every accumulator is chain j of the portable kernel;
 *   KARCHER  likewise (the same four chains), the logs of a chunk first,
 *            then their sums.
 * Both give the portable kernels' bits. Compiled with -mavx2 -mfma
 * (CMake's ROTKIT_AVX2_SOURCES), called only when the dispatch chose AVX2.
 * No fused multiply-add (contraction is off and none is written).
 */
#include "internal.h"
#include "numerics.h"

#include "simd/karcher_lanes.h"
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
#define KA_SUB(a, b) _mm256_sub_pd(a, b)
#define KA_DIV(a, b) _mm256_div_pd(a, b)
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
    __m256d x, y, z, w, s, c, f;
    ROT_I_KARCHER_QMUL_OPS(KA_ADD, KA_SUB, KA_MUL, ax, ay, az, aw, bx, by, bz, bw, x, y, z, w);
    ROT_I_KARCHER_LOGF_OPS(__m256d, KA_ADD, KA_MUL, KA_DIV, KA_K, x, y, z, w, s, c, f);
    __m256d n2 = _mm256_add_pd(s, c);
    __m256d in = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(n2, _mm256_set1_pd(0.5), _CMP_GT_OQ),
                                             _mm256_cmp_pd(n2, _mm256_set1_pd(2.0), _CMP_LT_OQ)),
                               _mm256_cmp_pd(s, c, _CMP_LE_OQ));
    *t2 = _mm256_mul_pd(_mm256_mul_pd(f, f), s);
    *lx = _mm256_mul_pd(x, f);
    *ly = _mm256_mul_pd(y, f);
    *lz = _mm256_mul_pd(z, f);
    return _mm256_movemask_pd(in);
}

/* Samples per chunk of KARCHER's pass (a multiple of 4): the logs of a
 * chunk are computed first, into buffers on the stack (a loop without
 * calls, with every register for the arithmetic), the rare pairs out of
 * range replaced next, then the chunk summed in the chains' order. */
#define KA_CHUNK 64

void rot_i_karcher_block_avx2(const rot_quat *q, const double *w, size_t b, size_t end,
                              rot_quat mc, rot_i_karcher_log_fn slow, rot_vec3 *out,
                              double *bmax_out)
{
    const __m256d zero = _mm256_setzero_pd();
    /* the portable kernel's four chains, lane j = chain j */
    __m256d sx = zero, sy = zero, sz = zero, tm = zero;
    const double *p = &q[0].x;
    /* the pairs [b, pend), then an odd last sample */
    size_t pend = b + ((end - b) & ~(size_t)1);
    double lx[KA_CHUNK + 4], ly[KA_CHUNK + 4], lz[KA_CHUNK + 4], lt[KA_CHUNK + 4];
    int okm[KA_CHUNK / 4 + 1];
    for (size_t c = b; c < pend; c += KA_CHUNK) {
        size_t ce = pend - c > KA_CHUNK ? c + KA_CHUNK : pend;
        size_t k = c;
        int g = 0, all = 15;
        __m256d bx, by, bz, bw, vx, vy, vz, vt;
        for (; k + 4 <= ce; k += 4, g++) {
            load4(p + 4 * k, &bx, &by, &bz, &bw);
            okm[g] = karcher_log4(mc, bx, by, bz, bw, &vx, &vy, &vz, &vt);
            all &= okm[g];
            _mm256_storeu_pd(lx + (k - c), vx);
            _mm256_storeu_pd(ly + (k - c), vy);
            _mm256_storeu_pd(lz + (k - c), vz);
            _mm256_storeu_pd(lt + (k - c), vt);
        }
        if (k < ce) { /* one pair (lanes 2, 3 repeat it, unused) */
            load2(p + 4 * k, &bx, &by, &bz, &bw);
            okm[g] = karcher_log4(mc, bx, by, bz, bw, &vx, &vy, &vz, &vt) | 12;
            all &= okm[g];
            _mm256_storeu_pd(lx + (k - c), vx);
            _mm256_storeu_pd(ly + (k - c), vy);
            _mm256_storeu_pd(lz + (k - c), vz);
            _mm256_storeu_pd(lt + (k - c), vt);
        }
        if (all != 15) {
            /* a pair not both in range: both from slow, as the portable
             * kernel does */
            for (size_t j = 0; c + 2 * j < ce; j++) {
                int m = (okm[j / 2] >> (2 * (j % 2))) & 3;
                if (m == 3)
                    continue;
                for (size_t i = 2 * j; i < 2 * j + 2; i++) {
                    rot_vec3 v = slow(rot_i_qmul(mc, q[c + i]), &lt[i]);
                    lx[i] = v.x, ly[i] = v.y, lz[i] = v.z;
                }
            }
        }
        for (k = c; k < ce; k += 4) {
            vx = _mm256_loadu_pd(lx + (k - c));
            vy = _mm256_loadu_pd(ly + (k - c));
            vz = _mm256_loadu_pd(lz + (k - c));
            vt = _mm256_loadu_pd(lt + (k - c));
            int four = k + 4 <= ce;
            if (w) {
                __m256d wk = four ? _mm256_loadu_pd(w + k)
                                  : _mm256_broadcast_pd((const __m128d *)(const void *)(w + k));
                __m256d live = _mm256_cmp_pd(wk, zero, _CMP_GT_OQ);
                /* a zero weight adds nothing (the sums stay exact: 0 *
                 * finite); with no weights (all 1) the portable kernel's
                 * product by 1 and selection change no bit */
                vx = _mm256_mul_pd(wk, _mm256_blendv_pd(zero, vx, live));
                vy = _mm256_mul_pd(wk, _mm256_blendv_pd(zero, vy, live));
                vz = _mm256_mul_pd(wk, _mm256_blendv_pd(zero, vz, live));
                vt = _mm256_blendv_pd(zero, vt, live);
            }
            if (four) {
                sx = _mm256_add_pd(sx, vx);
                sy = _mm256_add_pd(sy, vy);
                sz = _mm256_add_pd(sz, vz);
            } else {
                /* the last pair into chains 0 and 1: a blend, not an
                 * addition of 0 (which would turn a -0 chain into +0) */
                sx = _mm256_blend_pd(sx, _mm256_add_pd(sx, vx), 3);
                sy = _mm256_blend_pd(sy, _mm256_add_pd(sy, vy), 3);
                sz = _mm256_blend_pd(sz, _mm256_add_pd(sz, vz), 3);
            }
            /* the portable select t2 > tm ? t2 : tm (maxpd, a NaN t2 is
             * dropped); two repeated lanes change no maximum */
            tm = _mm256_max_pd(vt, tm);
        }
    }
    rot_vec3 o = rot_i_vec3(chains_sum(sx), chains_sum(sy), chains_sum(sz));
    double tl[4], bmax = 0.0;
    _mm256_storeu_pd(tl, tm);
    for (int i = 0; i < 4; i++)
        bmax = tl[i] > bmax ? tl[i] : bmax;
    for (size_t k = pend; k < end; k++) {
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
