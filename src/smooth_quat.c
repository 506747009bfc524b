/*
 * smooth_quat.c -- the QUAT window of the smoothers: the window kernel (the
 * centre-aligned weighted sum, renormalised, and the window rule), its
 * sign-chained fast path, and rot_smooth_ex's QUAT loop for widths up to
 * 2 ROT_I_CHAIN_H + 1 (the `batch` of the QUAT row). The window rule and
 * the canonical renormalisation are shared with src/smooth_window.c.
 * Lane code only through simd/quat4.h.
 */
#include "mean_kernels.h"
#include "simd/dispatch.h"
#include "simd/quat4.h"
#include "simd/smooth_quat_avx2.h"

/* |q . m| above COS_RULE = cos((pi/2 - tol)/2) (tol = 1e-9): q is less
 * than pi/2 - tol from m (the window rule). */
#define COS_RULE 0.7071067815401009149057
/* |q . c| above COS_QUICK = cos((pi/4 - tol/2)/2): q is less than
 * pi/4 - tol/2 from the centre c. If all samples are, the mean (inside
 * their convex cap) is less than pi/4 - tol/2 from c and every sample less
 * than pi/2 - tol from the mean: the window rule holds without a second
 * loop. */
#define COS_QUICK 0.9238795326069576141906

/* Window rule against the result r: every sample of non-zero weight less
 * than pi/2 - tol from r. */
int rot_i_window_rule(const rot_quat *win, const double *w, size_t m, rot_quat r)
{
    for (size_t j = 0; j < m; j++) {
        if (w && w[j] == 0.0)
            continue;
        if (!(fabs(rot_i_qdot(win[j], r)) > COS_RULE))
            return 0;
    }
    return 1;
}

/* sum / |sum| with the canonical sign, without a branch on the sign of w
 * in the common case (the centre sample's sign is arbitrary, so such a
 * branch would be mispredicted half the time, right after the square root
 * and the division). Returns 0 for a zero sum. */
static inline int normalize_canonical(rot_quat sum, rot_quat *out)
{
    double s2 = rot_i_qdot(sum, sum);
    if (rot_i_sq_safe(s2)) {
        double k = (1.0 / sqrt(s2)) * rot_i_canon_sign(sum);
        *out = rot_i_quat(sum.x * k, sum.y * k, sum.z * k, sum.w * k);
        return 1;
    }
    rot_quat r;
    if (!rot_i_quat_normalize(sum, &r))
        return 0;
    *out = rot_i_quat_canonical(r);
    return 1;
}

/* normalize_canonical of two sums at once, into oa and ob: the square
 * roots and divisions of both in the lanes of one pair (the same correctly
 * rounded operations, so the same bits). Sums that are not both in the safe
 * range with w != 0 take normalize_canonical. */
static inline void normalize_pair(rot_i_q4 a4, rot_i_q4 b4, rot_quat *oa, rot_quat *ob)
{
    rot_i_d2 x, y, z, w;
    rot_i_q4_transpose2(a4, b4, &x, &y, &z, &w);
    /* the order of rot_i_qdot */
    rot_i_d2 s2 = rot_i_d2_add(
        rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(x, x), rot_i_d2_mul(y, y)), rot_i_d2_mul(z, z)),
        rot_i_d2_mul(w, w));
    rot_i_m2 ok = rot_i_m2_and(rot_i_d2_gt(s2, rot_i_d2_splat(ROT_SAFE_SQ_MIN)),
                               rot_i_d2_lt(s2, rot_i_d2_splat(ROT_SAFE_SQ_MAX)));
    if (rot_i_m2_all(ok) && rot_i_d2_lane0(w) != 0.0 && rot_i_d2_lane1(w) != 0.0) {
        rot_i_d2 inv = rot_i_d2_div(rot_i_d2_splat(1.0), rot_i_d2_sqrt(s2));
        rot_i_d2 k = rot_i_d2_xorsign(inv, w); /* copysign(inv, w), inv > 0 */
        rot_i_q4_store(oa, rot_i_q4_scale(a4, rot_i_d2_lane0(k)));
        rot_i_q4_store(ob, rot_i_q4_scale(b4, rot_i_d2_lane1(k)));
        return;
    }
    (void)normalize_canonical(rot_i_q4_quat(a4), oa); /* |sum| > 0.92 W: never 0 */
    (void)normalize_canonical(rot_i_q4_quat(b4), ob);
}

/* ---- deferred renormalisation (rot_smooth_ex) ----------------------------
 * rot_smooth_ex lets QUAT windows that pass the quick test leave their sum
 * here and renormalises ROT_I_DEFER_CAP of them at a time: the square roots
 * and divisions of independent windows then overlap instead of each
 * waiting for the last. The arithmetic is that of the window kernel, so
 * the outputs are the same bits as the streaming smoother's. */
void rot_i_defer_flush(rot_i_defer *d)
{
    for (size_t i = 0; i < d->n; i++) {
        rot_quat r = {0, 0, 0, 1};
        (void)normalize_canonical(d->sum[i], &r); /* |sum| > 0.92 W */
        *d->dst[i] = r;
    }
    d->n = 0;
}

static inline void defer_push(rot_i_defer *d, rot_quat sum, rot_quat *out)
{
    d->sum[d->n] = sum;
    d->dst[d->n] = out;
    if (++d->n == ROT_I_DEFER_CAP)
        rot_i_defer_flush(d);
}

/* ---- the centre-aligned window sum ---------------------------------------
 * Each sample aligned to the centre sample c = win[ci] (the sign of
 * a . c; a dot product of exactly 0, a sample a half turn from the centre,
 * aligns by the product of the canonical signs) and convolved; returns the
 * raw sum and, in *cmin, the smallest |a . c| over the samples of non-zero
 * weight (for the quick test). boxed is a constant at each call
 * (w == NULL), so the box loop is compiled without the weight loads. */
static inline rot_i_q4 window_sum_impl(const rot_quat *win, const double *w, size_t m,
                                       size_t ci, double *cmin_out, int boxed)
{
    rot_i_q4 c = rot_i_q4_load(&win[ci]);
    double cs = rot_i_canon_sign(win[ci]);
    double cmin = 1.0;
    rot_i_q4 s = rot_i_q4_zero();
    for (size_t j = 0; j < m; j++) {
        rot_i_q4 a = rot_i_q4_load(&win[j]);
        double d = rot_i_q4_dot(a, c);
        double wj = boxed ? 1.0 : w[j];
        double f = copysign(wj, d);
        if (d == 0.0)
            f = wj * rot_i_canon_sign(win[j]) * cs;
        s = rot_i_q4_madd(s, f, a);
        double ad = boxed || wj > 0.0 ? fabs(d) : 1.0;
        cmin = ad < cmin ? ad : cmin;
    }
    *cmin_out = cmin;
    return s;
}

static rot_i_q4 window_sum(const rot_quat *win, const double *w, size_t m, size_t ci,
                           double *cmin)
{
    return w ? window_sum_impl(win, w, m, ci, cmin, 0) : window_sum_impl(win, NULL, m, ci, cmin, 1);
}

/* ---- QUAT with chained signs -------------------------------------------
 * The QUAT window aligns each sample to its centre u_k: a dot product per
 * (sample, window) pair. Instead each sample u_i is stored once as
 * v_i = s_i u_i, its sign chained to its predecessor's,
 * s_i = s_(i-1) sign(u_i . u_(i-1)) (s_0 = +1; kept as a sign bit), and the
 * window sum is taken over the v_j:
 *  - Exact. Where the centre alignment gives the sign s_j s_k to v_j, its
 *    sum (started from 0) and sum_j w_j v_j in the same order are equal up
 *    to the factor s_k, bit for bit (rounding to nearest is symmetric), but
 *    for the sign of a component that is zero; rot_i_q4_unflip multiplies
 *    by s_k and adds +0.0, which turns the -0 into the +0 of the sum started
 *    from 0. So the result has the bits of the centre-aligned sum. This
 *    holds for any signs s_i, with window_sum aligning the v_j to v_k as it
 *    did the u_j to u_k (the signs of its dot products flip with s_j s_k).
 *  - Signs. The chain gives the centre's signs, and the quick test
 *    (|u_j . u_k| > COS_QUICK for all j) holds, when every link of the
 *    window passes the chain test |u_i . u_(i-1)| > T_h,
 *    T_h = 1 - 0.99 (1 - COS_QUICK) / h^2: for the unit a_i = v_i/|v_i| the
 *    chord |a_i - a_(i-1)|^2 = 2 - 2 a_i . a_(i-1) < 2 (1 - T_h + 1e-14)
 *    (1e-14 covers the rounding of the dot product and of |u_i| = 1), so
 *    the triangle inequality over at most h links gives
 *    a_j . a_k = 1 - |a_j - a_k|^2 / 2 > 1 - 0.99 (1 - COS_QUICK) - 1e-14 h^2
 *    > COS_QUICK + 7e-4 for h <= CHAIN_HMAX: positive (the signs agree) and
 *    far above COS_QUICK (so the centre-aligned window takes its quick path
 *    too, where the only other check is the sum's norm). Such a window
 *    needs no dot product: sum_j w_j v_j. Any other window (a link that
 *    fails, a truncated window) goes through window_sum.
 * For the bench trajectory (0.02 rad steps) every full window of width 5
 * and 21 passes (T_2 allows links up to 0.39 rad, T_10 up to 0.078 rad). */
#define CHAIN_HMAX 4096
#define CHAIN_BLOCK 128

double rot_i_chain_threshold(size_t h)
{
    if (h == 0)
        return 0.0; /* no links in a window */
    if (h > CHAIN_HMAX)
        return 2.0; /* never passes */
    double hh = (double)h * (double)h;
    return 1.0 - 0.99 * (1.0 - COS_QUICK) / hh;
}

/* sum_j w_j v_j over a full window of a chain-tested run, in the order of
 * window_sum_impl. boxed and m are constants at the calls that matter, so
 * the loop is unrolled. */
static inline rot_i_q4 chain_sum(const rot_quat *win, const double *w, size_t m, int boxed)
{
    rot_i_q4 s = rot_i_q4_load(&win[0]);
    if (!boxed)
        s = rot_i_q4_scale(s, w[0]);
    for (size_t j = 1; j < m; j++) {
        rot_i_q4 a = rot_i_q4_load(&win[j]);
        s = boxed ? rot_i_q4_add(s, a) : rot_i_q4_madd(s, w[j], a);
    }
    return s;
}

/* chain_sum with the width as a constant for the common small ones. */
static inline rot_i_q4 chain_sum_any(const rot_quat *win, const double *w, size_t m)
{
    switch (m) {
    case 3:
        return w ? chain_sum(win, w, 3, 0) : chain_sum(win, NULL, 3, 1);
    case 5:
        return w ? chain_sum(win, w, 5, 0) : chain_sum(win, NULL, 5, 1);
    default:
        return w ? chain_sum(win, w, m, 0) : chain_sum(win, NULL, m, 1);
    }
}

/* count consecutive outputs whose full windows passed the chain test:
 * output t has its window at win + t and its centre's sign at sg[t]. */
static inline void chain_run_impl(const rot_quat *win, const uint64_t *sg, const double *w,
                                  size_t m, int boxed, size_t count, rot_quat *out)
{
    size_t t = 0;
    for (; t + 1 < count; t += 2) {
        rot_i_q4 a = rot_i_q4_unflip(chain_sum(win + t, w, m, boxed), sg[t]);
        rot_i_q4 b = rot_i_q4_unflip(chain_sum(win + t + 1, w, m, boxed), sg[t + 1]);
        normalize_pair(a, b, &out[t], &out[t + 1]);
    }
    if (t < count)
        (void)normalize_canonical(
            rot_i_q4_quat(rot_i_q4_unflip(chain_sum(win + t, w, m, boxed), sg[t])), &out[t]);
}

/* chain_run_impl with the width as a constant for the common small ones. */
static void chain_run_lanes(const rot_quat *win, const uint64_t *sg, const double *w, size_t m,
                            size_t count, rot_quat *out)
{
    if (!w) {
        switch (m) {
        case 3:
            chain_run_impl(win, sg, NULL, 3, 1, count, out);
            return;
        case 5:
            chain_run_impl(win, sg, NULL, 5, 1, count, out);
            return;
        case 7:
            chain_run_impl(win, sg, NULL, 7, 1, count, out);
            return;
        default:
            chain_run_impl(win, sg, NULL, m, 1, count, out);
            return;
        }
    }
    switch (m) {
    case 3:
        chain_run_impl(win, sg, w, 3, 0, count, out);
        return;
    case 5:
        chain_run_impl(win, sg, w, 5, 0, count, out);
        return;
    case 7:
        chain_run_impl(win, sg, w, 7, 0, count, out);
        return;
    default:
        chain_run_impl(win, sg, w, m, 0, count, out);
        return;
    }
}

/* A chained run: on AVX2, 4 outputs at a time (simd/smooth_quat_avx2.c:
 * the same operations per lane, so the same bits); the groups it leaves
 * (a sum out of the safe range or with w = 0, the last < 4) and other
 * targets by chain_run_lanes. */
static void chain_run(const rot_quat *win, const uint64_t *sg, const double *w, size_t m,
                      size_t count, rot_quat *out)
{
#if ROT_I_BUILD_AVX2
    if (rot_i_isa() == ROT_I_ISA_AVX2) {
        size_t t = 0;
        while (t < count) {
            t += rot_i_smooth_quat_run_avx2(win + t, sg + t, w, m, count - t, out + t);
            size_t r = count - t < 4 ? count - t : 4;
            chain_run_lanes(win + t, sg + t, w, m, r, out + t);
            t += r;
        }
        return;
    }
#endif
    chain_run_lanes(win, sg, w, m, count, out);
}

/* ---- the window kernel of the QUAT row ----------------------------------- */

/* q: the window's normalised samples (in a sign-chained ring: v_j, with the
 * centre's chain sign p->centre_sign; else the samples with sign 0).
 * p->chained: a full window whose links all pass the chain test (see
 * above): the plain sum, whose kernel sum is the whole kernel's, > 0.
 * Otherwise the centre-aligned sum, renormalised; then the window rule (the
 * quick test against the centre, else the test against the result). */
rot_status rot_i_window_quat(const rot_quat *q, const double *w, size_t n,
                             const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info)
{
    (void)info;
    rot_quat sum;
    if (p->chained) {
        sum = rot_i_q4_quat(rot_i_q4_unflip(chain_sum_any(q, w, n), p->centre_sign));
        if (p->defer) {
            defer_push(p->defer, sum, out);
            return ROT_OK;
        }
        (void)normalize_canonical(sum, out); /* |sum| > 0.92 W: never 0 */
        return ROT_OK;
    }
    double cmin;
    sum = rot_i_q4_quat(rot_i_q4_unflip(window_sum(q, w, n, p->centre, &cmin), p->centre_sign));
    if (p->defer && cmin > COS_QUICK) {
        defer_push(p->defer, sum, out);
        return ROT_OK;
    }
    rot_quat r;
    if (!normalize_canonical(sum, &r))
        return ROT_EDEGENERATE;
    if (!(cmin > COS_QUICK) && !rot_i_window_rule(q, w, n, r))
        return ROT_EDEGENERATE;
    *out = r;
    return ROT_OK;
}

/* ---- rot_smooth_ex's QUAT loop (the batch of the QUAT row) --------------- */

typedef struct chain_state {
    rot_i_q4 up;      /* u_(i-1) */
    uint64_t s;       /* s_(i-1) */
    size_t last_bad;  /* last sample whose link failed the test (0: none) */
    double t_h;       /* the test's threshold */
} chain_state;

/* Sample i (normalised: u) into the chain: v_i, s_i and last_bad as of i.
 * sign(u_i . u_(i-1)) rather than that of u_i . v_(i-1): the chain is one
 * XOR per sample, not a dot product after the last. (Only the sign of r
 * and the chain test use it, and a link with |r| near 0 fails the test.) */
static inline void chain_link(chain_state *cs, rot_i_q4 u, size_t i, rot_quat *v, uint64_t *sg,
                              size_t *lb)
{
    double r = rot_i_q4_dot(u, cs->up);
    cs->s ^= rot_i_sign_bit(r);
    rot_i_q4_store(v, rot_i_q4_flip(u, cs->s));
    *sg = cs->s;
    cs->last_bad = fabs(r) > cs->t_h ? cs->last_bad : i;
    *lb = cs->last_bad;
    cs->up = u;
}

/* A QUAT window over sign-chained samples by the general route: the
 * truncated kernel's sum (ROT_EDOM if zero), then the kernel. */
static rot_status window_chained_general(const rot_quat *win, const double *w, size_t m,
                                         size_t ci, uint64_t sk, rot_quat *out)
{
    rot_i_mean_params p = {(double)m, 0.0, 0, NULL, ci, sk, 0, NULL};
    if (w && rot_i_window_wsum(w, m, &p.wsum) != ROT_OK)
        return ROT_EDOM;
    rot_mean_info info = {0, 0.0};
    return rot_i_window_quat(win, w, m, &p, out, &info);
}

/* rot_smooth_ex for QUAT, width <= 2 ROT_I_CHAIN_H + 1, samples already
 * checked: the same outputs as the generic loop. The samples are
 * normalised and sign-chained block by block into a linear buffer that
 * keeps the last 2h of the previous block in front (each window one
 * contiguous run); the windows are then taken in runs. On a window error
 * *index is that window's output sample and the outputs before it are
 * written. */
rot_status rot_i_smooth_quat_chain(const rot_quat *in, size_t n, const double *w, size_t width,
                                   double tol, int max_iter, rot_quat *out, size_t *index,
                                   int *max_seen)
{
    (void)tol, (void)max_iter, (void)max_seen; /* not iterative */
    enum { CAP = 2 * ROT_I_CHAIN_H + CHAIN_BLOCK };
    rot_quat v[CAP];
    uint64_t sg[CAP];
    size_t lb[CAP]; /* last_bad as of each sample */
    const size_t h = width / 2;
    const double t_h = rot_i_chain_threshold(h);
    const rot_i_d2 one = rot_i_d2_splat(1.0), lim = rot_i_d2_splat(0x1p-20);
    const rot_i_d2 half = rot_i_d2_splat(0.5), c38 = rot_i_d2_splat(0.375);
    size_t base = 0, len = 0, k = 0;
    rot_quat u0 = {0, 0, 0, 1};
    (void)rot_i_quat_normalize_near_unit(in[0], &u0); /* u_0: s_0 = +1 */
    chain_state cs = {rot_i_q4_load(&u0), 0, 0, t_h};
    for (size_t i0 = 0; i0 < n; i0 += CHAIN_BLOCK) {
        size_t i1 = n - i0 > CHAIN_BLOCK ? i0 + CHAIN_BLOCK : n;
        if (len > 2 * h) { /* keep samples i0 - 2h .. i0 - 1 */
            size_t drop = len - 2 * h;
            memmove(v, v + drop, 2 * h * sizeof *v);
            memmove(sg, sg + drop, 2 * h * sizeof *sg);
            memmove(lb, lb + drop, 2 * h * sizeof *lb);
            base += drop;
            len = 2 * h;
        }
        size_t i = i0;
#if ROT_I_BUILD_AVX2
        if (rot_i_isa() == ROT_I_ISA_AVX2) {
            rot_i_smooth_quat_chain_state c4 = {rot_i_q4_quat(cs.up), cs.s, cs.last_bad, t_h};
            size_t d = rot_i_smooth_quat_link_avx2(in + i, i1 - i, i, &c4, v + len, sg + len,
                                                   lb + len);
            if (d > 0) {
                cs.up = rot_i_q4_load(&c4.up);
                cs.s = c4.s;
                cs.last_bad = c4.last_bad;
                i += d;
                len += d;
            }
        }
#endif
        /* two samples at a time: |q|^2 - 1 and the series for 1/|q| of
         * rot_i_quat_normalize_near_unit in the lanes (the same operations
         * in the same order) */
        for (; i + 1 < i1; i += 2) {
            const rot_quat *a = &in[i], *b = &in[i + 1];
            rot_i_d2 x = rot_i_d2_set(a->x, b->x), y = rot_i_d2_set(a->y, b->y);
            rot_i_d2 z = rot_i_d2_set(a->z, b->z), ww = rot_i_d2_set(a->w, b->w);
            rot_i_d2 e = rot_i_d2_sub(
                rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(x, x), rot_i_d2_mul(y, y)),
                                          rot_i_d2_mul(z, z)),
                             rot_i_d2_mul(ww, ww)),
                one);
            if (!rot_i_m2_all(rot_i_d2_le(rot_i_d2_abs(e), lim)))
                break; /* the one-at-a-time loop takes these */
            rot_i_d2 inv =
                rot_i_d2_sub(one, rot_i_d2_mul(e, rot_i_d2_sub(half, rot_i_d2_mul(c38, e))));
            rot_i_q4 ua = rot_i_q4_scale(rot_i_q4_load(a), rot_i_d2_lane0(inv));
            rot_i_q4 ub = rot_i_q4_scale(rot_i_q4_load(b), rot_i_d2_lane1(inv));
            chain_link(&cs, ua, i, v + len, sg + len, lb + len);
            chain_link(&cs, ub, i + 1, v + len + 1, sg + len + 1, lb + len + 1);
            len += 2;
        }
        for (; i < i1; i++, len++) {
            rot_quat u = {0, 0, 0, 1};
            (void)rot_i_quat_normalize_near_unit(in[i], &u);
            chain_link(&cs, rot_i_q4_load(&u), i, v + len, sg + len, lb + len);
        }
        size_t last_bad = cs.last_bad;
        /* the outputs whose windows end in this block; from kf on all
         * pass the chain test (the last bad link is before their windows) */
        size_t kf = last_bad > 0 ? last_bad + h : h;
        while (k + h < i1) {
            if (k >= h && lb[k + h - base] + h <= k) {
                size_t e = k + 1;
                if (e >= kf)
                    e = i1 - h;
                while (e + h < i1 && lb[e + h - base] + h <= e)
                    e++;
                chain_run(v + (k - h - base), sg + (k - base), w, width, e - k, out + k);
                k = e;
                continue;
            }
            size_t lo = k >= h ? k - h : 0;
            rot_status st = window_chained_general(v + (lo - base), w ? w + (lo + h - k) : NULL,
                                                   k + h - lo + 1, k - lo, sg[k - base], &out[k]);
            if (st != ROT_OK) {
                *index = k;
                return st;
            }
            k++;
        }
    }
    for (; k < n; k++) { /* truncated at the end */
        size_t lo = k >= h ? k - h : 0;
        rot_status st = window_chained_general(v + (lo - base), w ? w + (lo + h - k) : NULL,
                                               n - lo, k - lo, sg[k - base], &out[k]);
        if (st != ROT_OK) {
            *index = k;
            return st;
        }
    }
    *index = n;
    return ROT_OK;
}
