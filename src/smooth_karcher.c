/*
 * smooth_karcher.c -- the KARCHER window of the smoothers (the window
 * kernel of the KARCHER row, see mean_kernels.h) and a batch loop for
 * rot_smooth_ex that evaluates independent windows side by side.
 *
 * A window's geodesic L2 mean is the Riemannian gradient iteration of
 * rot_mean's KARCHER kernel (Manton 2004; Hartley et al. 2013, Alg. 1):
 * m <- m Exp(delta), delta = sum w_j Log(m^* q_j) / W, from the window's
 * centre-aligned weighted sum (the QUAT mean), stopped by the prediction of
 * the next step (rot_i_karcher_stop, the rule of src/mean_iter.c). The fast
 * path (simd/karcher_kernel.h) runs it one window per SIMD lane: the
 * rational Log's factor (simd/karcher_lanes.h: no libm call, no branch),
 * Exp by its series, the near-unit renormalisation; lanes stop one by one
 * (a stopped lane's estimate is kept by a select). Each lane performs the
 * same IEEE operations whatever the other lanes hold and whatever the
 * target, so a window gives the same bits alone (the window kernel: the
 * window in both lanes of one pair, for the streaming smoother and the
 * generic loop) or beside others (the batch loop: two vectors of two
 * lanes, or of four with AVX2, interleaved so that their latencies
 * overlap). A window the fast path cannot take (a sample of non-zero
 * weight farther than pi/8 from the centre sample, a Log beyond
 * ROT_I_KW_LOG_T, a step beyond the series of Exp, more than
 * ROT_I_KW_FAST_MAX_IT iterations or the iteration cap) is computed again
 * from the start by the general route (QUAT start with its window rule,
 * rot_mean's KARCHER kernel with its ball rule), which decides its status
 * exactly as before.
 */
#include "smooth_karcher.h"

#include "simd/dispatch.h"
#include "simd/karcher_lanes.h"
#include "simd/quat4.h"

/* windows per call of the two-lane kernel: two vectors of two lanes */
#define ROT_I_KW_PAIRS 2
#define ROT_I_KW_LANES (2 * ROT_I_KW_PAIRS)
#if ROT_I_BUILD_AVX2
/* the AVX2 kernel: two vectors of four lanes */
#define ROT_I_KW_LANES_AVX2 8
#define ROT_I_KW_LANES_MAX ROT_I_KW_LANES_AVX2
#else
#define ROT_I_KW_LANES_MAX ROT_I_KW_LANES
#endif

/* The general route: the window's QUAT mean (with its window rule) as the
 * start of rot_mean's KARCHER kernel (ball rule pi/2 - tol). */
static rot_status window_general(const rot_quat *win, const double *w, size_t m,
                                 const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info)
{
    rot_i_mean_params pq = *p;
    pq.chained = 0;
    pq.defer = NULL;
    rot_quat start;
    rot_status st = rot_i_window_quat(win, w, m, &pq, &start, info);
    if (st != ROT_OK)
        return st;
    pq.start = &start;
    rot_quat r;
    st = rot_i_mean_karcher_kernel(win, w, m, &pq, &r, info);
    if (st != ROT_OK)
        return st;
    *out = r;
    return ROT_OK;
}

static inline rot_i_m2 kw_mask2(unsigned bits)
{
    return rot_i_d2_gt(rot_i_d2_set((double)(bits & 1u), (double)((bits >> 1) & 1u)),
                       rot_i_d2_splat(0.0));
}

static inline unsigned kw_bits2(rot_i_m2 m)
{
    rot_i_d2 one = rot_i_d2_select(m, rot_i_d2_splat(1.0), rot_i_d2_splat(0.0));
    return (rot_i_d2_lane0(one) != 0.0 ? 1u : 0u) | (rot_i_d2_lane1(one) != 0.0 ? 2u : 0u);
}

/* The fast path in two lanes (simd/quat4.h): kw_fast2(pr, np, d, w, m,
 * wsum, centre, tol, max_iter, out, it, step) for np <= ROT_I_KW_PAIRS vectors
 * of windows; returns the mask of the lanes done (bit l: out[l], it[l],
 * step[l] written), the others need the general route. */
#define ROT_I_KW_FN kw_fast2
#define ROT_I_KW_V rot_i_d2
#define ROT_I_KW_M rot_i_m2
#define ROT_I_KW_N 2
#define ROT_I_KW_NV ROT_I_KW_PAIRS
#define ROT_I_KW_ADD(a, b) rot_i_d2_add(a, b)
#define ROT_I_KW_SUB(a, b) rot_i_d2_sub(a, b)
#define ROT_I_KW_MUL(a, b) rot_i_d2_mul(a, b)
#define ROT_I_KW_DIV(a, b) rot_i_d2_div(a, b)
#define ROT_I_KW_SQRT(a) rot_i_d2_sqrt(a)
#define ROT_I_KW_ABS(a) rot_i_d2_abs(a)
#define ROT_I_KW_K(c) rot_i_d2_splat(c)
#define ROT_I_KW_XORSIGN(a, b) rot_i_d2_xorsign(a, b)
#define ROT_I_KW_GT(a, b) rot_i_d2_gt(a, b)
#define ROT_I_KW_LT(a, b) rot_i_d2_lt(a, b)
#define ROT_I_KW_LE(a, b) rot_i_d2_le(a, b)
#define ROT_I_KW_AND(a, b) rot_i_m2_and(a, b)
#define ROT_I_KW_TRUE() rot_i_m2_true()
#define ROT_I_KW_SELECT(m, a, b) rot_i_d2_select(m, a, b)
#define ROT_I_KW_LD(p, d) rot_i_d2_set((p)[0], (p)[d])
#define ROT_I_KW_BITS(m) kw_bits2(m)
#define ROT_I_KW_MASK(b) kw_mask2(b)
#define ROT_I_KW_LANE(v, h) ((h) ? rot_i_d2_lane1(v) : rot_i_d2_lane0(v))
#include "simd/karcher_kernel.h"

/* The longest window the fast path takes (its components are copied to
 * the stack): the widest of the batch loop. Longer ones take the general
 * route, in the batch loop and the generic loop alike. */
#define ROT_I_KW_FAST_MAX_M (2 * ROT_I_KW_BATCH_MAX_H + 1)

/* KARCHER window kernel: the window in both lanes of one pair (the bits
 * of a lane do not depend on the other), else the general route. */
rot_status rot_i_window_karcher(const rot_quat *win, const double *w, size_t m,
                                const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info)
{
    if (m <= ROT_I_KW_FAST_MAX_M) {
        double c[4][ROT_I_KW_FAST_MAX_M];
        for (size_t j = 0; j < m; j++) {
            c[0][j] = win[j].x;
            c[1][j] = win[j].y;
            c[2][j] = win[j].z;
            c[3][j] = win[j].w;
        }
        const rot_i_kw_pair pr = {c[0], c[1], c[2], c[3]};
        rot_quat r[2];
        int it[2];
        double step[2];
        if (kw_fast2(&pr, 1, 0, w, m, p->wsum, p->centre, p->tol, p->max_iter, r, it, step) &
            1u) {
            info->iterations = it[0];
            info->final_step = step[0];
            *out = r[0];
            return ROT_OK;
        }
    }
    return window_general(win, w, m, p, out, info);
}

/* The batch loop normalises the samples of ROT_I_KW_BLOCK outputs at a time
 * (with the h samples on either side) into components on the stack (8 KB),
 * up to half-width ROT_I_KW_BATCH_MAX_H. */
#define ROT_I_KW_BLOCK 128

/* The m samples from offset o of the components c, as quaternions. */
static void gather(const double *const c[4], size_t o, size_t m, rot_quat *win)
{
    for (size_t j = 0; j < m; j++)
        win[j] = rot_i_quat(c[0][o + j], c[1][o + j], c[2][o + j], c[3][o + j]);
}

/* A full window of a lane the fast path left: the general route. */
static rot_status batch_general(const double *const c[4], size_t o, const double *w,
                                size_t width, double wsum, double tol, int max_iter,
                                rot_quat *out, int *iters)
{
    rot_quat win[ROT_I_KW_FAST_MAX_M];
    gather(c, o, width, win);
    rot_i_mean_params p = {wsum, tol, max_iter, NULL, width / 2, 0, 0, NULL};
    rot_mean_info info = {0, 0.0};
    rot_status st = window_general(win, w, width, &p, out, &info);
    *iters = info.iterations;
    return st;
}

/* One window the way the generic loop takes it: the truncated kernel's sum
 * (ROT_EDOM if not > 0), then rot_i_window_karcher. */
static rot_status batch_single(const double *const c[4], size_t o, const double *w, size_t m,
                               size_t centre, double tol, int max_iter, rot_quat *out,
                               int *iters)
{
    rot_i_mean_params p = {(double)m, tol, max_iter, NULL, centre, 0, 0, NULL};
    if (w && rot_i_window_wsum(w, m, &p.wsum) != ROT_OK)
        return ROT_EDOM;
    rot_quat win[ROT_I_KW_FAST_MAX_M];
    gather(c, o, m, win);
    rot_mean_info info = {0, 0.0};
    rot_status st = rot_i_window_karcher(win, w, m, &p, out, &info);
    *iters = info.iterations;
    return st;
}

rot_status rot_i_smooth_karcher_batch(const rot_quat *in, size_t n, const double *w,
                                      size_t width, double tol, int max_iter, rot_quat *out,
                                      size_t *index, int *max_seen)
{
    const size_t h = width / 2;
    enum { CAP = ROT_I_KW_BLOCK + 2 * ROT_I_KW_BATCH_MAX_H };
    double c[4][CAP];
    const double *const cc[4] = {c[0], c[1], c[2], c[3]};
    int seen = 0;
    rot_status st = ROT_OK;
    size_t k = 0;
    if (h > ROT_I_KW_BATCH_MAX_H) {
        *index = 0;
        *max_seen = 0;
        return ROT_EINVAL;
    }
    double wfull = (double)width;
    if (w && rot_i_window_wsum(w, width, &wfull) != ROT_OK)
        wfull = 0.0; /* no full window can be evaluated: the singles say EDOM */
    const size_t per = ROT_I_KW_BLOCK;
    size_t lanes = ROT_I_KW_LANES;
#if ROT_I_BUILD_AVX2
    if (rot_i_isa() == ROT_I_ISA_AVX2)
        lanes = ROT_I_KW_LANES_AVX2;
#endif
    for (size_t k0 = 0; k0 < n && st == ROT_OK; k0 += per) {
        size_t k1 = n - k0 > per ? k0 + per : n;
        size_t base = k0 >= h ? k0 - h : 0;
        size_t top = k1 - 1 + h < n ? k1 - 1 + h : n - 1;
        for (size_t i = base; i <= top; i++) {
            rot_quat u = {0, 0, 0, 1};
            (void)rot_i_quat_normalize_near_unit(in[i], &u);
            c[0][i - base] = u.x;
            c[1][i - base] = u.y;
            c[2][i - base] = u.z;
            c[3][i - base] = u.w;
        }
        for (k = k0; k < k1;) {
            size_t lo = k >= h ? k - h : 0;
            /* lanes full windows side by side (eight with AVX2, else four) */
            if (wfull > 0.0 && k >= h && k + lanes - 1 < k1 && k + lanes - 1 + h < n) {
                rot_quat r[ROT_I_KW_LANES_MAX];
                int it[ROT_I_KW_LANES_MAX];
                double step[ROT_I_KW_LANES_MAX];
                rot_i_kw_pair pr[ROT_I_KW_PAIRS];
                unsigned done;
                size_t per_v = lanes / ROT_I_KW_PAIRS;
                for (int g = 0; g < ROT_I_KW_PAIRS; g++) {
                    size_t o = lo + per_v * (size_t)g - base;
                    pr[g] = (rot_i_kw_pair){c[0] + o, c[1] + o, c[2] + o, c[3] + o};
                }
#if ROT_I_BUILD_AVX2
                if (lanes == ROT_I_KW_LANES_AVX2)
                    done = rot_i_karcher_fast_avx2(pr, ROT_I_KW_PAIRS, w, width, wfull, h, tol,
                                                   max_iter, r, it, step);
                else
#endif
                    done = kw_fast2(pr, ROT_I_KW_PAIRS, 1, w, width, wfull, h, tol, max_iter, r, it,
                                    step);
                for (unsigned l = 0; l < lanes; l++, k++) {
                    if (done & (1u << l)) {
                        out[k] = r[l];
                        seen = it[l] > seen ? it[l] : seen;
                        continue;
                    }
                    int iters = 0;
                    st = batch_general(cc, k - h - base, w, width, wfull, tol, max_iter, &out[k],
                                       &iters);
                    seen = iters > seen ? iters : seen;
                    if (st != ROT_OK)
                        break;
                }
                if (st != ROT_OK)
                    break;
                continue;
            }
            size_t hi = k + h < n ? k + h : n - 1;
            int iters = 0;
            st = batch_single(cc, lo - base, w ? w + (lo + h - k) : NULL, hi - lo + 1, k - lo, tol,
                              max_iter, &out[k], &iters);
            seen = iters > seen ? iters : seen;
            if (st != ROT_OK)
                break;
            k++;
        }
    }
    *index = st == ROT_OK ? n : k;
    *max_seen = seen;
    return st;
}
