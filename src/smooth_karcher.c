/*
 * smooth_karcher.c -- the KARCHER window of the smoothers (the window
 * kernel of the KARCHER row, see mean_kernels.h) and a batch loop for
 * rot_smooth_ex that evaluates independent windows side by side.
 *
 * A window's geodesic L2 mean is the Riemannian gradient iteration of
 * rot_mean's KARCHER kernel (Manton 2004; Hartley et al. 2013, Alg. 1):
 * m <- m Exp(delta), delta = sum w_j Log(m^* q_j) / W, from the window's
 * centre-aligned weighted sum (the QUAT mean), stopped by the prediction of
 * the next step (src/mean_iter.c's rule). The fast path below runs it one
 * window per SIMD lane: the rational Log (simd/karcher_lanes.h: no libm
 * call, no branch), Exp by its series, the near-unit renormalisation.
 * Lanes stop one by one (a stopped lane's estimate is kept by a select).
 * Each lane performs the same IEEE operations whatever the other lanes
 * hold, so a window gives the same bits alone (the streaming smoother:
 * the window in both lanes of one pair) or beside others (the batch loop:
 * two pairs, four windows, interleaved so that their latencies overlap).
 * A window the fast path cannot take (a sample farther than pi/8 from the
 * centre sample, a step beyond the series of Exp, more than
 * KW_FAST_MAX_IT iterations, the iteration cap, a failed ball rule) is
 * computed again from the start by the general route (QUAT start and
 * rot_mean's KARCHER kernel), which decides its status exactly as before.
 */
#include "smooth_karcher.h"

#include "simd/karcher_lanes.h"
#include "simd/quat4.h"

/* The fast path takes windows whose samples of non-zero weight are within
 * a rotation of pi/8 of the centre sample, |q_j . c| > cos(pi/16): then
 * the centre alignment of the start is unambiguous, every estimate (a mean
 * of the window) is within pi/8 of c and every sample within pi/4 of it,
 * inside the rational Log's range (pi/2) and far inside the ball rule. */
#define KW_COS_FAST 0.98078528040323044913
/* Iterations on the fast path (a window of spread 0.02 rad takes two or
 * three); a window that needs more takes the general route. */
#define KW_FAST_MAX_IT 8
/* rot_i_quat_exp takes its series for |delta|^2 <= 0.01. */
#define KW_EXP_SERIES_T2 0.01
/* windows per lane pair, and pairs per call at most */
#define KW_PAIRS 2
#define KW_LANES (2 * KW_PAIRS)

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

static inline rot_i_m2 lane_mask(unsigned bits, int pair)
{
    return rot_i_d2_gt(rot_i_d2_set((double)((bits >> (2 * pair)) & 1u),
                                    (double)((bits >> (2 * pair + 1)) & 1u)),
                       rot_i_d2_splat(0.0));
}

static inline unsigned mask_bits(rot_i_m2 m, int pair)
{
    rot_i_d2 one = rot_i_d2_select(m, rot_i_d2_splat(1.0), rot_i_d2_splat(0.0));
    return ((rot_i_d2_lane0(one) != 0.0 ? 1u : 0u) | (rot_i_d2_lane1(one) != 0.0 ? 2u : 0u))
           << (2 * pair);
}

/* The fast path for the windows win[0 .. 2 np - 1] (np <= KW_PAIRS pairs),
 * each of m normalised samples with the weights w (NULL: all 1, sum wsum)
 * and centre sample `centre`. Returns the mask of the lanes done (bit l:
 * out[l], it[l], step[l] written); the others need the general route. */
static inline unsigned kw_fast(const rot_quat *const *win, int np, const double *w, size_t m,
                               double wsum, size_t centre, double tol, int max_iter,
                               rot_quat *out, int *it, double *step)
{
    const rot_i_d2 zero = rot_i_d2_splat(0.0), one = rot_i_d2_splat(1.0);
    rot_i_d2 mx[KW_PAIRS], my[KW_PAIRS], mz[KW_PAIRS], mw[KW_PAIRS];
    rot_i_m2 ok[KW_PAIRS];
    const unsigned all = (1u << (2 * np)) - 1u;
    /* start: normalise(sum w_j sign(q_j . c) q_j), c the centre sample */
    for (int g = 0; g < np; g++) {
        const rot_quat *wa = win[2 * g], *wb = win[2 * g + 1];
        rot_i_d2 cx, cy, cz, cw;
        rot_i_q4_transpose2(rot_i_q4_load(&wa[centre]), rot_i_q4_load(&wb[centre]), &cx, &cy,
                            &cz, &cw);
        rot_i_d2 sx = zero, sy = zero, sz = zero, sw = zero;
        rot_i_m2 good = rot_i_m2_true();
        for (size_t j = 0; j < m; j++) {
            double wj = w ? w[j] : 1.0;
            if (!(wj > 0.0))
                continue;
            rot_i_d2 bx, by, bz, bw;
            rot_i_q4_transpose2(rot_i_q4_load(&wa[j]), rot_i_q4_load(&wb[j]), &bx, &by, &bz, &bw);
            rot_i_d2 d = rot_i_d2_add(
                rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(bx, cx), rot_i_d2_mul(by, cy)),
                             rot_i_d2_mul(bz, cz)),
                rot_i_d2_mul(bw, cw));
            good = rot_i_m2_and(good, rot_i_d2_gt(rot_i_d2_abs(d), rot_i_d2_splat(KW_COS_FAST)));
            rot_i_d2 ws = rot_i_d2_xorsign(rot_i_d2_splat(wj), d);
            sx = rot_i_d2_add(sx, rot_i_d2_mul(ws, bx));
            sy = rot_i_d2_add(sy, rot_i_d2_mul(ws, by));
            sz = rot_i_d2_add(sz, rot_i_d2_mul(ws, bz));
            sw = rot_i_d2_add(sw, rot_i_d2_mul(ws, bw));
        }
        rot_i_d2 n2 = rot_i_d2_add(
            rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(sx, sx), rot_i_d2_mul(sy, sy)),
                         rot_i_d2_mul(sz, sz)),
            rot_i_d2_mul(sw, sw));
        good = rot_i_m2_and(good, rot_i_m2_and(rot_i_d2_gt(n2, rot_i_d2_splat(ROT_SAFE_SQ_MIN)),
                                               rot_i_d2_lt(n2, rot_i_d2_splat(ROT_SAFE_SQ_MAX))));
        rot_i_d2 inv = rot_i_d2_div(one, rot_i_d2_sqrt(n2));
        mx[g] = rot_i_d2_mul(sx, inv);
        my[g] = rot_i_d2_mul(sy, inv);
        mz[g] = rot_i_d2_mul(sz, inv);
        mw[g] = rot_i_d2_mul(sw, inv);
        ok[g] = good;
    }
    unsigned active = 0;
    for (int g = 0; g < np; g++)
        active |= mask_bits(ok[g], g);
    unsigned failed = all & ~active;
    double prev[KW_LANES], tmax2[KW_LANES];
    for (int l = 0; l < 2 * np; l++) {
        it[l] = 0;
        prev[l] = HUGE_VAL;
        step[l] = 0.0;
        tmax2[l] = 0.0;
    }
    const rot_i_d2 iw = rot_i_d2_splat(1.0 / wsum), neg = rot_i_d2_splat(-1.0);
    while (active) {
        rot_i_d2 stp[KW_PAIRS], tmx[KW_PAIRS];
        rot_i_m2 good[KW_PAIRS];
        for (int g = 0; g < np; g++) {
            const rot_quat *wa = win[2 * g], *wb = win[2 * g + 1];
            /* m^* (the conjugate: vector part negated) */
            rot_i_d2 ax = rot_i_d2_mul(mx[g], neg), ay = rot_i_d2_mul(my[g], neg);
            rot_i_d2 az = rot_i_d2_mul(mz[g], neg), aw = mw[g];
            rot_i_d2 gx = zero, gy = zero, gz = zero, tm = zero;
            rot_i_m2 in_all = rot_i_m2_true();
            for (size_t j = 0; j < m; j++) {
                double wj = w ? w[j] : 1.0;
                if (!(wj > 0.0))
                    continue;
                rot_i_d2 bx, by, bz, bw, rx, ry, rz, rw, lx, ly, lz, t2;
                rot_i_q4_transpose2(rot_i_q4_load(&wa[j]), rot_i_q4_load(&wb[j]), &bx, &by, &bz,
                                    &bw);
                rot_i_karcher_qmul2(ax, ay, az, aw, bx, by, bz, bw, &rx, &ry, &rz, &rw);
                rot_i_m2 in;
                rot_i_karcher_log2(rx, ry, rz, rw, &lx, &ly, &lz, &t2, &in);
                in_all = rot_i_m2_and(in_all, in);
                rot_i_d2 wk = rot_i_d2_splat(wj);
                gx = rot_i_d2_add(gx, rot_i_d2_mul(wk, lx));
                gy = rot_i_d2_add(gy, rot_i_d2_mul(wk, ly));
                gz = rot_i_d2_add(gz, rot_i_d2_mul(wk, lz));
                tm = rot_i_d2_select(rot_i_d2_gt(t2, tm), t2, tm);
            }
            /* delta = g / W; Exp(delta) by rot_i_quat_exp's series */
            rot_i_d2 dx = rot_i_d2_mul(gx, iw), dy = rot_i_d2_mul(gy, iw);
            rot_i_d2 dz = rot_i_d2_mul(gz, iw);
            rot_i_d2 dd = rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(dx, dx), rot_i_d2_mul(dy, dy)),
                                       rot_i_d2_mul(dz, dz));
            stp[g] = rot_i_d2_sqrt(dd);
            tmx[g] = tm;
            rot_i_d2 x2 = rot_i_d2_mul(rot_i_d2_splat(0.25), dd);
            rot_i_d2 c = rot_i_d2_sub(rot_i_d2_splat(1.0 / 720.0),
                                      rot_i_d2_mul(x2, rot_i_d2_splat(1.0 / 40320.0)));
            c = rot_i_d2_sub(rot_i_d2_splat(1.0 / 24.0), rot_i_d2_mul(x2, c));
            c = rot_i_d2_sub(rot_i_d2_splat(0.5), rot_i_d2_mul(x2, c));
            c = rot_i_d2_sub(one, rot_i_d2_mul(x2, c));
            rot_i_d2 k = rot_i_d2_sub(rot_i_d2_splat(1.0 / 5040.0),
                                      rot_i_d2_mul(x2, rot_i_d2_splat(1.0 / 362880.0)));
            k = rot_i_d2_sub(rot_i_d2_splat(1.0 / 120.0), rot_i_d2_mul(x2, k));
            k = rot_i_d2_sub(rot_i_d2_splat(1.0 / 6.0), rot_i_d2_mul(x2, k));
            k = rot_i_d2_mul(rot_i_d2_splat(0.5), rot_i_d2_sub(one, rot_i_d2_mul(x2, k)));
            rot_i_d2 ex = rot_i_d2_mul(dx, k), ey = rot_i_d2_mul(dy, k), ez = rot_i_d2_mul(dz, k);
            /* m Exp(delta), renormalised by the near-unit series */
            rot_i_d2 rx, ry, rz, rw;
            rot_i_karcher_qmul2(mx[g], my[g], mz[g], mw[g], ex, ey, ez, c, &rx, &ry, &rz, &rw);
            rot_i_d2 e = rot_i_d2_sub(
                rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(rx, rx), rot_i_d2_mul(ry, ry)),
                                          rot_i_d2_mul(rz, rz)),
                             rot_i_d2_mul(rw, rw)),
                one);
            rot_i_d2 inv = rot_i_d2_sub(
                one, rot_i_d2_mul(e, rot_i_d2_sub(rot_i_d2_splat(0.5),
                                                  rot_i_d2_mul(rot_i_d2_splat(0.375), e))));
            good[g] = rot_i_m2_and(
                in_all, rot_i_m2_and(rot_i_d2_le(dd, rot_i_d2_splat(KW_EXP_SERIES_T2)),
                                     rot_i_d2_le(rot_i_d2_abs(e),
                                                 rot_i_d2_splat(ROT_I_NEAR_UNIT))));
            /* lanes already stopped keep their estimate */
            rot_i_m2 act = lane_mask(active, g);
            mx[g] = rot_i_d2_select(act, rot_i_d2_mul(rx, inv), mx[g]);
            my[g] = rot_i_d2_select(act, rot_i_d2_mul(ry, inv), my[g]);
            mz[g] = rot_i_d2_select(act, rot_i_d2_mul(rz, inv), mz[g]);
            mw[g] = rot_i_d2_select(act, rot_i_d2_mul(rw, inv), mw[g]);
        }
        for (int g = 0; g < np; g++) {
            unsigned gbits = mask_bits(good[g], g);
            double sl[2] = {rot_i_d2_lane0(stp[g]), rot_i_d2_lane1(stp[g])};
            double tl[2] = {rot_i_d2_lane0(tmx[g]), rot_i_d2_lane1(tmx[g])};
            for (int h = 0; h < 2; h++) {
                int l = 2 * g + h;
                unsigned bit = 1u << l;
                if (!(active & bit))
                    continue;
                if (!(gbits & bit)) {
                    failed |= bit;
                    active &= ~bit;
                    continue;
                }
                it[l]++;
                step[l] = sl[h];
                tmax2[l] = tl[h];
                if (rot_i_karcher_stop(sl[h], prev[l], tol)) {
                    active &= ~bit;
                } else if (it[l] >= max_iter || it[l] >= KW_FAST_MAX_IT) {
                    failed |= bit; /* the general route decides */
                    active &= ~bit;
                }
                prev[l] = sl[h];
            }
        }
    }
    unsigned done = all & ~failed;
    for (int g = 0; g < np; g++) {
        for (int h = 0; h < 2; h++) {
            int l = 2 * g + h;
            if (!(done & (1u << l)))
                continue;
            /* ball rule as rot_mean's KARCHER kernel: tmax was measured
             * before the last step (never fails here: see KW_COS_FAST) */
            if (!(sqrt(tmax2[l]) + step[l] < 0.5 * ROT_PI - ROT_MEAN_DEGENERATE_TOL)) {
                done &= ~(1u << l);
                continue;
            }
            rot_quat q = h == 0 ? rot_i_quat(rot_i_d2_lane0(mx[g]), rot_i_d2_lane0(my[g]),
                                             rot_i_d2_lane0(mz[g]), rot_i_d2_lane0(mw[g]))
                                : rot_i_quat(rot_i_d2_lane1(mx[g]), rot_i_d2_lane1(my[g]),
                                             rot_i_d2_lane1(mz[g]), rot_i_d2_lane1(mw[g]));
            out[l] = rot_i_quat_canonical(q);
        }
    }
    return done;
}

/* KARCHER window kernel: the window in both lanes of one pair (the bits
 * of a lane do not depend on the other), else the general route. */
rot_status rot_i_window_karcher(const rot_quat *win, const double *w, size_t m,
                                const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info)
{
    const rot_quat *wins[2] = {win, win};
    rot_quat r[2];
    int it[2];
    double step[2];
    if (kw_fast(wins, 1, w, m, p->wsum, p->centre, p->tol, p->max_iter, r, it, step) & 1u) {
        info->iterations = it[0];
        info->final_step = step[0];
        *out = r[0];
        return ROT_OK;
    }
    return window_general(win, w, m, p, out, info);
}

/* The batch loop normalises the samples of KW_BLOCK outputs at a time
 * (with the h samples on either side) into a buffer on the stack, up to
 * half-width KW_BATCH_MAX_H (width 2 KW_BATCH_MAX_H + 1: about 12 KB). */
#define KW_BLOCK 256

/* One window the way the generic loop takes it: the truncated kernel's sum
 * (ROT_EDOM if not > 0), then rot_i_window_karcher. */
static rot_status batch_single(const rot_quat *win, const double *w, size_t m, size_t centre,
                               double tol, int max_iter, rot_quat *out, int *iters)
{
    rot_i_mean_params p = {(double)m, tol, max_iter, NULL, centre, 0, 0, NULL};
    if (w && rot_i_window_wsum(w, m, &p.wsum) != ROT_OK)
        return ROT_EDOM;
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
    rot_quat buf[KW_BLOCK + 2 * KW_BATCH_MAX_H];
    int seen = 0;
    rot_status st = ROT_OK;
    size_t k = 0;
    if (h > KW_BATCH_MAX_H) {
        *index = 0;
        *max_seen = 0;
        return ROT_EINVAL;
    }
    double wfull = (double)width;
    if (w && rot_i_window_wsum(w, width, &wfull) != ROT_OK)
        wfull = 0.0; /* no full window can be evaluated: the singles say EDOM */
    rot_quat *b = buf;
    const size_t per = KW_BLOCK;
    for (size_t k0 = 0; k0 < n && st == ROT_OK; k0 += per) {
        size_t k1 = n - k0 > per ? k0 + per : n;
        size_t base = k0 >= h ? k0 - h : 0;
        size_t top = k1 - 1 + h < n ? k1 - 1 + h : n - 1;
        for (size_t i = base; i <= top; i++) {
            rot_quat u = {0, 0, 0, 1};
            (void)rot_i_quat_normalize_near_unit(in[i], &u);
            b[i - base] = u;
        }
        for (k = k0; k < k1;) {
            size_t lo = k >= h ? k - h : 0;
            /* four full windows side by side */
            if (wfull > 0.0 && k >= h && k + 3 < k1 && k + 3 + h < n) {
                const rot_quat *wins[KW_LANES];
                for (int l = 0; l < KW_LANES; l++)
                    wins[l] = b + (lo + (size_t)l - base);
                rot_quat r[KW_LANES];
                int it[KW_LANES];
                double step[KW_LANES];
                unsigned done =
                    kw_fast(wins, KW_PAIRS, w, width, wfull, h, tol, max_iter, r, it, step);
                for (int l = 0; l < KW_LANES; l++, k++) {
                    if (done & (1u << l)) {
                        out[k] = r[l];
                        seen = it[l] > seen ? it[l] : seen;
                        continue;
                    }
                    rot_i_mean_params p = {wfull, tol, max_iter, NULL, h, 0, 0, NULL};
                    rot_mean_info info = {0, 0.0};
                    st = window_general(wins[l], w, width, &p, &out[k], &info);
                    seen = info.iterations > seen ? info.iterations : seen;
                    if (st != ROT_OK)
                        break;
                }
                if (st != ROT_OK)
                    break;
                continue;
            }
            size_t hi = k + h < n ? k + h : n - 1;
            int iters = 0;
            st = batch_single(b + (lo - base), w ? w + (lo + h - k) : NULL, hi - lo + 1, k - lo,
                              tol, max_iter, &out[k], &iters);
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
