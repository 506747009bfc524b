/*
 * smooth.c -- sliding-window smoothing of rotation sequences (QUAT, SVD and
 * KARCHER windows), the kernel helpers and the streaming smoother.
 *
 * rot_smooth_ex and the streaming smoother run the same engine: a ring of
 * the last `width` normalised samples, stored twice (slot i % width and
 * i % width + width) so that every window is one contiguous run, and one
 * window function. So the streaming outputs are bit-for-bit those of
 * rot_smooth_ex. rot_smooth_ex with QUAT and a width up to
 * 2 SMOOTH_CHAIN_H + 1 takes a faster route to the same bits
 * (smooth_quat_chain, see "QUAT with chained signs").
 */
#include "internal.h"
#include "options.h"

/* rot_smooth_ex keeps the ring on the stack up to this width. */
#define SMOOTH_STACK_WIDTH 32
/* Deferred QUAT renormalisations of rot_smooth_ex (see flush_pending). */
#define SMOOTH_PENDING 16

#if (defined(__GNUC__) || defined(__clang__)) && !defined(ROTKIT_NO_VECTOR_EXT)
/* (x, y) and (z, w) of a quaternion in the two lanes of a vector (GCC/Clang
 * vector extensions, SSE2 or NEON registers). Lane by lane the operations
 * are those of the scalar code, so the results are the same bits. */
#define SMOOTH_VEC 1
typedef double sm_v2d __attribute__((vector_size(16)));
#if defined(__SSE2__)
#include <emmintrin.h>
#define SMOOTH_SSE2 1
#endif
#endif

struct rot_smoother {
    rot_smooth_method method;
    size_t width, h;
    const double *kernel; /* width weights, or NULL for a box */
    double tol;
    int max_iter;
    rot_quat *ring;       /* 2 * cap normalised samples (QUAT: sign-chained) */
    uint64_t *sig;        /* QUAT: their chain signs (same slots), see below */
    size_t cap;           /* ring capacity: width, or n if smaller (batch) */
    size_t head;          /* pushed % cap, kept without a division */
    size_t pushed;        /* samples of this sequence */
    size_t emitted;       /* outputs of this sequence produced or skipped */
    size_t last_bad;      /* QUAT: last sample i >= 1 whose link to i - 1
                             fails the chain test (0 if none) */
    double chain_t;       /* QUAT: the chain test's threshold */
    int max_seen;         /* KARCHER: most iterations of a window */
    double *own_kernel;   /* the copy made by rot_smoother_create */
    /* rot_smooth_ex only (NULL pend_out in streaming): deferred QUAT
     * renormalisations, see flush_pending. */
    rot_quat *pend_out;
    rot_quat pend_sum[SMOOTH_PENDING];
    size_t pend_k[SMOOTH_PENDING];
    size_t npend;
};

/* |q . m| above COS_RULE = cos((pi/2 - tol)/2) (tol = 1e-9): q is less
 * than pi/2 - tol from m (the window rule). */
#define COS_RULE 0.7071067815401009149057
/* |q . c| above COS_QUICK = cos((pi/4 - tol/2)/2): q is less than
 * pi/4 - tol/2 from the centre c. If all samples are, the mean (inside
 * their convex cap) is less than pi/4 - tol/2 from c and every sample less
 * than pi/2 - tol from the mean: the window rule holds without a second
 * loop. */
#define COS_QUICK 0.9238795326069576141906

/* Window rule against the result m: every sample of non-zero weight less
 * than pi/2 - tol from m. */
static int window_rule(const rot_quat *win, const double *w, size_t m, rot_quat r)
{
    for (size_t j = 0; j < m; j++) {
        if (w && w[j] == 0.0)
            continue;
        if (!(fabs(rot_i_qdot(win[j], r)) > COS_RULE))
            return 0;
    }
    return 1;
}

/* QUAT window, first half: align each sample to the centre sample
 * c = win[ci] and convolve; returns the raw sum and, in *cmin, the smallest
 * |q_j . c| over the samples of non-zero weight (for the quick test).
 * boxed is a constant at each call (w == NULL), so the box loop is compiled
 * without the weight loads and tests. */
/* The sign that makes a quaternion canonical: that of w, or where w is
 * (+-)0 that of the first non-zero of x, y, z (+1 for zero). It is
 * invariant in the sense that canon_sign(-q) = -canon_sign(q), which the
 * sign-chained paths need: ties broken by it (an alignment dot product of
 * exactly 0, a sum with w = 0) come out the same whatever signs the
 * samples were stored with, and whatever the sign of a zero. */
static inline double canon_sign(rot_quat q)
{
    if (q.w != 0.0)
        return copysign(1.0, q.w);
    if (q.x != 0.0)
        return copysign(1.0, q.x);
    if (q.y != 0.0)
        return copysign(1.0, q.y);
    return q.z < 0.0 ? -1.0 : 1.0;
}

static inline rot_quat window_quat_sum_impl(const rot_quat *win, const double *w, size_t m,
                                            size_t ci, double *cmin_out, int boxed)
{
    rot_quat c = win[ci];
    double cmin = 1.0;
    rot_quat sum;
#if (defined(__GNUC__) || defined(__clang__)) && !defined(ROTKIT_NO_VECTOR_EXT)
    /* (x, y) and (z, w) in the two lanes of a vector (GCC/Clang vector
     * extensions): the same operations as the scalar loop below. */
    typedef double v2d __attribute__((vector_size(16)));
    v2d cxy = {c.x, c.y}, czw = {c.z, c.w};
    v2d sxy = {0, 0}, szw = {0, 0};
    for (size_t j = 0; j < m; j++) {
        v2d axy = {win[j].x, win[j].y}, azw = {win[j].z, win[j].w};
        v2d p = axy * cxy + azw * czw;
        double d = p[0] + p[1];
        double wj = boxed ? 1.0 : w[j];
        double f = copysign(wj, d);
        if (d == 0.0) /* a half turn from the centre: canonical tie-break */
            f = wj * canon_sign(win[j]) * canon_sign(c);
        sxy += f * axy;
        szw += f * azw;
        double ad = boxed || wj > 0.0 ? fabs(d) : 1.0;
        cmin = ad < cmin ? ad : cmin;
    }
    sum = rot_i_quat(sxy[0], sxy[1], szw[0], szw[1]);
#else
    double sx = 0, sy = 0, sz = 0, sw = 0;
    for (size_t j = 0; j < m; j++) {
        rot_quat a = win[j];
        double d = (a.x * c.x + a.y * c.y) + (a.z * c.z + a.w * c.w);
        double wj = boxed ? 1.0 : w[j];
        double f = copysign(wj, d);
        if (d == 0.0) /* a half turn from the centre: canonical tie-break */
            f = wj * canon_sign(a) * canon_sign(c);
        sx += f * a.x;
        sy += f * a.y;
        sz += f * a.z;
        sw += f * a.w;
        double ad = boxed || wj > 0.0 ? fabs(d) : 1.0;
        cmin = ad < cmin ? ad : cmin;
    }
    sum = rot_i_quat(sx, sy, sz, sw);
#endif
    *cmin_out = cmin;
    return sum;
}

static rot_quat window_quat_sum(const rot_quat *win, const double *w, size_t m, size_t ci,
                                double *cmin)
{
    return w ? window_quat_sum_impl(win, w, m, ci, cmin, 0)
             : window_quat_sum_impl(win, NULL, m, ci, cmin, 1);
}

/* sum / |sum| with w >= 0, without a branch on the sign of w (the centre
 * sample's sign is arbitrary, so such a branch would be mispredicted half
 * the time, right after the square root and the division). Returns 0 for
 * a zero sum. */
static inline int quat_normalize_canonical(rot_quat sum, rot_quat *out)
{
    double s2 = rot_i_qdot(sum, sum);
    if (s2 > 1e-290 && s2 < 1e290) {
        double k = (1.0 / sqrt(s2)) * canon_sign(sum); /* w >= 0; w = 0: canonical */
        *out = rot_i_quat(sum.x * k, sum.y * k, sum.z * k, sum.w * k);
        return 1;
    }
    rot_quat r;
    if (!rot_i_quat_normalize(sum, &r))
        return 0;
    *out = canon_sign(r) < 0.0 ? rot_i_qneg(r) : r;
    return 1;
}

/* QUAT window, second half: renormalise; the window rule (the quick test
 * against the centre, else the test against the result). */
static rot_status window_quat_finish(rot_quat sum, double cmin, const rot_quat *win,
                                     const double *w, size_t m, rot_quat *out)
{
    rot_quat r;
    if (!quat_normalize_canonical(sum, &r))
        return ROT_EDEGENERATE;
    if (!(cmin > COS_QUICK) && !window_rule(win, w, m, r))
        return ROT_EDEGENERATE;
    *out = r;
    return ROT_OK;
}

static rot_status window_quat(const rot_quat *win, const double *w, size_t m, size_t ci,
                              rot_quat *out)
{
    double cmin;
    rot_quat sum = window_quat_sum(win, w, m, ci, &cmin);
    return window_quat_finish(sum, cmin, win, w, m, out);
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
 *    for the sign of a component that is zero; unflip_sum multiplies by s_k
 *    and adds +0.0, which turns the -0 into the +0 of the sum started from
 *    0. So the result has the bits of the centre-aligned sum. This holds for
 *    any signs s_i, with window_quat_sum aligning the v_j to v_k as it did
 *    the u_j to u_k (the signs of its dot products flip with s_j s_k).
 *  - Signs. The chain gives the centre's signs, and the quick test
 *    (|u_j . u_k| > COS_QUICK for all j) holds, when every link of the
 *    window passes the chain test |u_i . u_(i-1)| > T_h,
 *    T_h = 1 - 0.99 (1 - COS_QUICK) / h^2: for the unit a_i = v_i/|v_i| the
 *    chord |a_i - a_(i-1)|^2 = 2 - 2 a_i . a_(i-1) < 2 (1 - T_h + 1e-14)
 *    (1e-14 covers the rounding of the dot product and of |u_i| = 1), so
 *    the triangle inequality over at most h links gives
 *    a_j . a_k = 1 - |a_j - a_k|^2 / 2 > 1 - 0.99 (1 - COS_QUICK) - 1e-14 h^2
 *    > COS_QUICK + 7e-4 for h <= SMOOTH_CHAIN_HMAX: positive (the signs
 *    agree) and far above COS_QUICK (so the centre-aligned window takes its
 *    quick path too, where the only other check is the sum's norm). Such a
 *    window needs no dot product: sum_j w_j v_j. Any other window (a link
 *    that fails, a truncated window) goes through window_quat_sum.
 * For the bench trajectory (0.02 rad steps) every full window of width 5
 * and 21 passes (T_2 allows links up to 0.39 rad, T_10 up to 0.078 rad). */
#define SMOOTH_CHAIN_HMAX 4096
/* rot_smooth_ex takes smooth_quat_chain up to width 2 SMOOTH_CHAIN_H + 1. */
#define SMOOTH_CHAIN_H 15
#define SMOOTH_CHAIN_BLOCK 128
#define SMOOTH_SIGN_BIT ((uint64_t)1 << 63)

static double chain_threshold(size_t h)
{
    if (h == 0)
        return 0.0; /* no links in a window */
    if (h > SMOOTH_CHAIN_HMAX)
        return 2.0; /* never passes */
    double hh = (double)h * (double)h;
    return 1.0 - 0.99 * (1.0 - COS_QUICK) / hh;
}

static inline uint64_t sign_bit(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b & SMOOTH_SIGN_BIT;
}

/* A quaternion, or a window sum, as the chain code holds it: in two
 * vectors (x, y) and (z, w) where the vector extensions exist. */
#if SMOOTH_VEC
typedef unsigned long long sm_v2u __attribute__((vector_size(16)));
typedef struct sm_quat {
    sm_v2d xy, zw;
} sm_quat;

static inline sm_quat sm_load(const rot_quat *q)
{
    sm_quat r = {{q->x, q->y}, {q->z, q->w}};
    return r;
}

static inline void sm_store(rot_quat *q, sm_quat a)
{
    memcpy(&q->x, &a.xy, sizeof a.xy);
    memcpy(&q->z, &a.zw, sizeof a.zw);
}

static inline rot_quat sm_quat_of(sm_quat a)
{
    return rot_i_quat(a.xy[0], a.xy[1], a.zw[0], a.zw[1]);
}

static inline sm_quat sm_flip(sm_quat a, uint64_t s)
{
    sm_v2u m = {s, s};
    sm_quat r = {(sm_v2d)((sm_v2u)a.xy ^ m), (sm_v2d)((sm_v2u)a.zw ^ m)};
    return r;
}

/* The window sum over the v_j back to the alignment to u_k (see above). */
static inline sm_quat sm_unflip(sm_quat a, uint64_t sk)
{
    sm_quat r = sm_flip(a, sk);
    r.xy += 0.0;
    r.zw += 0.0;
    return r;
}
#else
typedef rot_quat sm_quat;

static inline double flip_sign(double x, uint64_t s)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    b ^= s;
    memcpy(&x, &b, sizeof x);
    return x;
}

static inline sm_quat sm_load(const rot_quat *q)
{
    return *q;
}

static inline void sm_store(rot_quat *q, sm_quat a)
{
    *q = a;
}

static inline rot_quat sm_quat_of(sm_quat a)
{
    return a;
}

static inline sm_quat sm_flip(sm_quat q, uint64_t s)
{
    return rot_i_quat(flip_sign(q.x, s), flip_sign(q.y, s), flip_sign(q.z, s),
                      flip_sign(q.w, s));
}

static inline sm_quat sm_unflip(sm_quat a, uint64_t sk)
{
    sm_quat r = sm_flip(a, sk);
    return rot_i_quat(r.x + 0.0, r.y + 0.0, r.z + 0.0, r.w + 0.0);
}
#endif

static inline rot_quat quat_flip(rot_quat q, uint64_t s)
{
    return sm_quat_of(sm_flip(sm_load(&q), s));
}

static inline rot_quat unflip_sum(rot_quat sum, uint64_t sk)
{
    return sm_quat_of(sm_unflip(sm_load(&sum), sk));
}

/* sum_j w_j v_j over a full window of a chain-tested run, in the order of
 * window_quat_sum_impl (lane by lane). boxed and m are constants at the
 * calls that matter, so the loop is unrolled. */
static inline sm_quat chain_sum(const rot_quat *win, const double *w, size_t m, int boxed)
{
#if SMOOTH_VEC
    sm_quat s = sm_load(&win[0]);
    if (!boxed) {
        s.xy *= w[0];
        s.zw *= w[0];
    }
    for (size_t j = 1; j < m; j++) {
        sm_quat a = sm_load(&win[j]);
        if (boxed) {
            s.xy += a.xy;
            s.zw += a.zw;
        } else {
            s.xy += w[j] * a.xy;
            s.zw += w[j] * a.zw;
        }
    }
    return s;
#else
    double wj = boxed ? 1.0 : w[0];
    double sx = wj * win[0].x, sy = wj * win[0].y, sz = wj * win[0].z, sw = wj * win[0].w;
    for (size_t j = 1; j < m; j++) {
        wj = boxed ? 1.0 : w[j];
        sx += wj * win[j].x;
        sy += wj * win[j].y;
        sz += wj * win[j].z;
        sw += wj * win[j].w;
    }
    return rot_i_quat(sx, sy, sz, sw);
#endif
}

/* quat_normalize_canonical of two sums at once, into oa and ob: the square
 * roots and divisions of both in the lanes of one instruction (the same
 * correctly rounded operations, so the same bits). */
static inline void normalize_pair(sm_quat a, sm_quat b, rot_quat *oa, rot_quat *ob)
{
#if SMOOTH_SSE2
    sm_v2d x = {a.xy[0], b.xy[0]}, y = {a.xy[1], b.xy[1]};
    sm_v2d z = {a.zw[0], b.zw[0]}, w = {a.zw[1], b.zw[1]};
    sm_v2d s2 = x * x + y * y + z * z + w * w; /* the order of rot_i_qdot */
    __m128d ok = _mm_and_pd(_mm_cmpgt_pd((__m128d)s2, _mm_set1_pd(1e-290)),
                            _mm_cmplt_pd((__m128d)s2, _mm_set1_pd(1e290)));
    if (_mm_movemask_pd(ok) == 3 && a.zw[1] != 0.0 && b.zw[1] != 0.0) {
        const sm_v2d one = {1.0, 1.0};
        const sm_v2u sign = {SMOOTH_SIGN_BIT, SMOOTH_SIGN_BIT};
        sm_v2d inv = one / (sm_v2d)_mm_sqrt_pd((__m128d)s2);
        sm_v2d k = (sm_v2d)((sm_v2u)inv | ((sm_v2u)w & sign)); /* copysign, inv > 0 */
        sm_v2d ka = {k[0], k[0]}, kb = {k[1], k[1]};
        sm_quat ra = {a.xy * ka, a.zw * ka}, rb = {b.xy * kb, b.zw * kb};
        sm_store(oa, ra);
        sm_store(ob, rb);
        return;
    }
#endif
    (void)quat_normalize_canonical(sm_quat_of(a), oa); /* |sum| > 0.92 W: never 0 */
    (void)quat_normalize_canonical(sm_quat_of(b), ob);
}

/* count consecutive outputs whose full windows passed the chain test:
 * output t has its window at win + t and its centre's sign at sg[t]. */
static inline void chain_run_impl(const rot_quat *win, const uint64_t *sg, const double *w,
                                  size_t m, int boxed, size_t count, rot_quat *out)
{
    size_t t = 0;
    for (; t + 1 < count; t += 2) {
        sm_quat a = sm_unflip(chain_sum(win + t, w, m, boxed), sg[t]);
        sm_quat b = sm_unflip(chain_sum(win + t + 1, w, m, boxed), sg[t + 1]);
        normalize_pair(a, b, &out[t], &out[t + 1]);
    }
    if (t < count)
        (void)quat_normalize_canonical(
            sm_quat_of(sm_unflip(chain_sum(win + t, w, m, boxed), sg[t])), &out[t]);
}

/* chain_run_impl with the width as a constant for the common small ones. */
static void chain_run(const rot_quat *win, const uint64_t *sg, const double *w, size_t m,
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

/* One full window that passed the chain test (the streaming smoother's
 * chain_run): sk is its centre's chain sign. */
static inline rot_quat chain_window(const rot_quat *win, const double *w, size_t m, uint64_t sk)
{
    sm_quat s;
    switch (m) {
    case 3:
        s = w ? chain_sum(win, w, 3, 0) : chain_sum(win, NULL, 3, 1);
        break;
    case 5:
        s = w ? chain_sum(win, w, 5, 0) : chain_sum(win, NULL, 5, 1);
        break;
    default:
        s = w ? chain_sum(win, w, m, 0) : chain_sum(win, NULL, m, 1);
        break;
    }
    rot_quat r = {0, 0, 0, 1};
    (void)quat_normalize_canonical(sm_quat_of(sm_unflip(s, sk)), &r); /* never 0 */
    return r;
}

/* A QUAT window over sign-chained samples by the general route: the
 * truncated kernel's sum (ROT_EDOM if zero), the centre alignment, the
 * window rule. sk: the centre's chain sign. */
static rot_status window_quat_chained(const rot_quat *win, const double *w, size_t m,
                                      size_t ci, uint64_t sk, rot_quat *out)
{
    if (w) {
        double wsum = 0.0;
        for (size_t j = 0; j < m; j++)
            wsum += w[j];
        if (!(wsum > 0.0))
            return ROT_EDOM;
    }
    double cmin;
    rot_quat sum = unflip_sum(window_quat_sum(win, w, m, ci, &cmin), sk);
    return window_quat_finish(sum, cmin, win, w, m, out);
}

typedef struct chain_state {
    sm_quat up;       /* u_(i-1) */
    uint64_t s;       /* s_(i-1) */
    size_t last_bad;  /* last sample whose link failed the test (0: none) */
    double t_h;       /* the test's threshold */
} chain_state;

/* Sample i (normalised: u) into the chain: v_i, s_i and last_bad as of i. */
static inline void chain_link(chain_state *cs, sm_quat u, size_t i, rot_quat *v, uint64_t *sg,
                              size_t *lb)
{
    /* sign(u_i . u_(i-1)) rather than that of u_i . v_(i-1): the chain is
     * one XOR per sample, not a dot product after the last. (The order of
     * the sum does not matter: only its sign and the chain test use r, and
     * a link with |r| near 0 fails the test.) */
#if SMOOTH_VEC
    sm_v2d p = u.xy * cs->up.xy + u.zw * cs->up.zw;
    double r = p[0] + p[1];
#else
    double r = rot_i_qdot(u, cs->up);
#endif
    cs->s ^= sign_bit(r);
    sm_store(v, sm_flip(u, cs->s));
    *sg = cs->s;
    cs->last_bad = fabs(r) > cs->t_h ? cs->last_bad : i;
    *lb = cs->last_bad;
    cs->up = u;
}

/* rot_smooth_ex for QUAT, width <= 2 SMOOTH_CHAIN_H + 1, samples already
 * checked. The samples are normalised and sign-chained block by block into
 * a linear buffer that keeps the last 2h of the previous block in front
 * (each window one contiguous run); the windows are then taken in runs.
 * On a window error *index is that window's output sample and the outputs
 * before it are written. */
static rot_status smooth_quat_chain(const rot_quat *in, size_t n, const double *w,
                                    size_t width, rot_quat *out, size_t *index)
{
    enum { CAP = 2 * SMOOTH_CHAIN_H + SMOOTH_CHAIN_BLOCK };
    rot_quat v[CAP];
    uint64_t sg[CAP];
    size_t lb[CAP]; /* last_bad as of each sample */
    const size_t h = width / 2;
    const double t_h = chain_threshold(h);
    size_t base = 0, len = 0, k = 0;
    rot_quat u0 = {0, 0, 0, 1};
    (void)rot_i_quat_normalize_near_unit(in[0], &u0); /* u_0: s_0 = +1 */
    chain_state cs = {sm_load(&u0), 0, 0, t_h};
    for (size_t i0 = 0; i0 < n; i0 += SMOOTH_CHAIN_BLOCK) {
        size_t i1 = n - i0 > SMOOTH_CHAIN_BLOCK ? i0 + SMOOTH_CHAIN_BLOCK : n;
        if (len > 2 * h) { /* keep samples i0 - 2h .. i0 - 1 */
            size_t drop = len - 2 * h;
            memmove(v, v + drop, 2 * h * sizeof *v);
            memmove(sg, sg + drop, 2 * h * sizeof *sg);
            memmove(lb, lb + drop, 2 * h * sizeof *lb);
            base += drop;
            len = 2 * h;
        }
        size_t i = i0;
#if SMOOTH_SSE2
        /* two samples at a time: |q|^2 - 1 and the series for 1/|q| of
         * rot_i_quat_normalize_near_unit in the lanes (the same operations
         * in the same order) */
        for (; i + 1 < i1; i += 2) {
            sm_quat a = sm_load(&in[i]), b = sm_load(&in[i + 1]);
            sm_v2d x = {a.xy[0], b.xy[0]}, y = {a.xy[1], b.xy[1]};
            sm_v2d z = {a.zw[0], b.zw[0]}, w2 = {a.zw[1], b.zw[1]};
            sm_v2d e = x * x + y * y + z * z + w2 * w2 - 1.0;
            __m128d ae = _mm_andnot_pd(_mm_set1_pd(-0.0), (__m128d)e);
            if (_mm_movemask_pd(_mm_cmple_pd(ae, _mm_set1_pd(0x1p-20))) != 3)
                break; /* the scalar loop takes these */
            sm_v2d inv = 1.0 - e * (0.5 - 0.375 * e);
            sm_v2d ia = {inv[0], inv[0]}, ib = {inv[1], inv[1]};
            a.xy *= ia;
            a.zw *= ia;
            b.xy *= ib;
            b.zw *= ib;
            chain_link(&cs, a, i, v + len, sg + len, lb + len);
            chain_link(&cs, b, i + 1, v + len + 1, sg + len + 1, lb + len + 1);
            len += 2;
        }
#endif
        for (; i < i1; i++, len++) {
            rot_quat u = {0, 0, 0, 1};
            (void)rot_i_quat_normalize_near_unit(in[i], &u);
            chain_link(&cs, sm_load(&u), i, v + len, sg + len, lb + len);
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
            rot_status st = window_quat_chained(v + (lo - base), w ? w + (lo + h - k) : NULL,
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
        rot_status st = window_quat_chained(v + (lo - base), w ? w + (lo + h - k) : NULL,
                                            n - lo, k - lo, sg[k - base], &out[k]);
        if (st != ROT_OK) {
            *index = k;
            return st;
        }
    }
    *index = n;
    return ROT_OK;
}

/* rot_smooth_ex defers the renormalisation of QUAT windows that pass the
 * quick test and does it for SMOOTH_PENDING windows at a time: the square
 * roots and divisions of independent windows then overlap instead of
 * each waiting for the last. The arithmetic is that of window_quat_finish,
 * so the outputs are the same bits as the streaming smoother's. */
static void flush_pending(rot_smoother *s)
{
    for (size_t i = 0; i < s->npend; i++) {
        rot_quat r = {0, 0, 0, 1};
        (void)quat_normalize_canonical(s->pend_sum[i], &r); /* |sum| > 0.92 W */
        s->pend_out[s->pend_k[i]] = r;
    }
    s->npend = 0;
}

/* SVD window. The nearest rotation U diag(1, 1, det U det V) V^T to
 * S = sum w_j R(q_j) is the unit quaternion e maximising tr(R(e)^T S) =
 * e^T (4 M - W I) e with M = sum w_j q_j q_j^T (tr(R(a)^T R(b)) =
 * 4 (a.b)^2 - 1), i.e. the top eigenvector of M (Davenport's q-method, the
 * same rotation as the SVD solution of Wahba's problem; Markley 1988). It
 * is found by power iteration on M from the window's aligned sum, which is
 * within O(spread^3) of it; the ratio l2/l1 of the window's eigenvalues is
 * about spread^2/4, so each step gains several digits. Accepted when the
 * step is below 1e-15 with an observed contraction below 0.1 (so the
 * remaining error is ~1e-16 and the eigenvalue gap far above the
 * degeneracy tolerance); otherwise, and for wide windows, the SVD path of
 * rot_mean (rot_i_mean_svd) decides, with its degeneracy rule. */
static rot_status window_svd(const rot_quat *win, const double *w, size_t m, size_t ci,
                             rot_quat *out)
{
    rot_quat c = win[ci];
    double sx = 0, sy = 0, sz = 0, sw = 0;
    double m00 = 0, m01 = 0, m02 = 0, m03 = 0, m11 = 0, m12 = 0, m13 = 0, m22 = 0, m23 = 0,
           m33 = 0;
    for (size_t j = 0; j < m; j++) {
        rot_quat a = win[j];
        double wj = w ? w[j] : 1.0;
        double d = a.x * c.x + a.y * c.y + a.z * c.z + a.w * c.w;
        double f = copysign(wj, d);
        if (d == 0.0)
            f = wj * canon_sign(a) * canon_sign(c);
        sx += f * a.x;
        sy += f * a.y;
        sz += f * a.z;
        sw += f * a.w;
        double bx = wj * a.x, by = wj * a.y, bz = wj * a.z, bw = wj * a.w;
        m00 += bx * a.x;
        m01 += bx * a.y;
        m02 += bx * a.z;
        m03 += bx * a.w;
        m11 += by * a.y;
        m12 += by * a.z;
        m13 += by * a.w;
        m22 += bz * a.z;
        m23 += bz * a.w;
        m33 += bw * a.w;
    }
    rot_quat x;
    int ok = 0;
    if (rot_i_quat_normalize(rot_i_quat(sx, sy, sz, sw), &x)) {
        double prev = (double)INFINITY;
        for (int it = 0; it < 12; it++) {
            rot_quat y = rot_i_quat(m00 * x.x + m01 * x.y + m02 * x.z + m03 * x.w,
                                    m01 * x.x + m11 * x.y + m12 * x.z + m13 * x.w,
                                    m02 * x.x + m12 * x.y + m22 * x.z + m23 * x.w,
                                    m03 * x.x + m13 * x.y + m23 * x.z + m33 * x.w);
            double mu = rot_i_qdot(x, y); /* Rayleigh quotient x^T M x */
            if (!rot_i_quat_normalize(y, &y))
                break;
            double dx = y.x - x.x, dy = y.y - x.y, dz = y.z - x.z, dw = y.w - x.w;
            double step = sqrt(dx * dx + dy * dy + dz * dz + dw * dw);
            x = y;
            /* Accepted only after an observed contraction, and only with a
             * Rayleigh quotient above half the trace W of M: an eigenvalue
             * above W/2 can only be the largest (the eigenvalues are >= 0
             * and sum to W), so a start that happened to be another
             * eigenvector is never taken. */
            if (step <= 1e-15 && step <= 0.1 * prev && isfinite(prev) &&
                mu > 0.5 * (m00 + m11 + m22 + m33)) {
                ok = 1;
                break;
            }
            if (it >= 2 && step > 0.1 * prev)
                break; /* slow: l2/l1 not small */
            prev = step;
        }
    }
    rot_quat r;
    if (ok) {
        r = x.w < 0.0 ? rot_i_qneg(x) : x;
    } else {
        rot_status st = rot_i_mean_svd(win, w, m, &r);
        if (st != ROT_OK)
            return st;
    }
    if (!window_rule(win, w, m, r))
        return ROT_EDEGENERATE;
    *out = r;
    return ROT_OK;
}

/* The output for sample k of the current sequence; samples lo .. hi of it
 * are in the ring, sample lo at slot `slot` (lo % width). */
static rot_status window_eval(rot_smoother *s, size_t k, size_t hi, size_t slot, rot_quat *out)
{
    size_t lo = k >= s->h ? k - s->h : 0;
    size_t m = hi - lo + 1;
    const rot_quat *win = s->ring + slot;
    const double *w = s->kernel ? s->kernel + (lo + s->h - k) : NULL;
    size_t ci = k - lo;
    if (s->method == ROT_SMOOTH_QUAT && m == s->width && s->last_bad + s->h <= k) {
        /* a full window whose links all pass the chain test (see "QUAT
         * with chained signs"); its kernel sum is that of the whole
         * kernel, > 0 */
        if (!s->pend_out) {
            *out = chain_window(win, w, m, s->sig[slot + ci]);
            return ROT_OK;
        }
        s->pend_sum[s->npend] =
            sm_quat_of(sm_unflip(chain_sum(win, w, m, w == NULL), s->sig[slot + ci]));
        s->pend_k[s->npend] = k;
        if (++s->npend == SMOOTH_PENDING)
            flush_pending(s);
        return ROT_OK;
    }
    double wsum = (double)m;
    if (w) {
        wsum = 0.0;
        for (size_t j = 0; j < m; j++)
            wsum += w[j];
        if (!(wsum > 0.0))
            return ROT_EDOM;
    }
    rot_status st;
    rot_quat r;
    switch (s->method) {
    case ROT_SMOOTH_QUAT: {
        double cmin;
        rot_quat sum = unflip_sum(window_quat_sum(win, w, m, ci, &cmin), s->sig[slot + ci]);
        if (s->pend_out && cmin > COS_QUICK) {
            s->pend_sum[s->npend] = sum;
            s->pend_k[s->npend] = k;
            if (++s->npend == SMOOTH_PENDING)
                flush_pending(s);
            return ROT_OK;
        }
        return window_quat_finish(sum, cmin, win, w, m, out);
    }
    case ROT_SMOOTH_SVD:
        return window_svd(win, w, m, ci, out);
    default: { /* ROT_SMOOTH_KARCHER */
        rot_quat start;
        st = window_quat(win, w, m, ci, &start);
        if (st != ROT_OK)
            return st;
        rot_mean_info info = {0, 0.0};
        /* rot_i_mean_karcher applies the same rule (ball of pi/2 - tol). */
        st = rot_i_mean_karcher(win, w, m, wsum, start, s->tol, s->max_iter, &r, &info);
        if (info.iterations > s->max_seen)
            s->max_seen = info.iterations;
        if (st != ROT_OK)
            return st;
        *out = r;
        return ROT_OK;
    }
    }
}

/* Append the normalised sample u. QUAT: stored as v_i = s_i u_i with
 * s_i = sign(u_i . v_(i-1)) (so v_i . v_(i-1) >= 0; s_0 = +1), and the
 * chain test of the link (i - 1, i) noted in last_bad. */
static void ring_store(rot_smoother *s, rot_quat u)
{
    size_t slot = s->head;
    if (s->method == ROT_SMOOTH_QUAT) {
        uint64_t si = 0;
        if (s->pushed > 0) {
            double d = rot_i_qdot(u, s->ring[slot == 0 ? s->cap - 1 : slot - 1]);
            si = sign_bit(d);
            if (!(fabs(d) > s->chain_t))
                s->last_bad = s->pushed;
        }
        u = quat_flip(u, si);
        s->sig[slot] = si;
        s->sig[slot + s->cap] = si;
    }
    s->ring[slot] = u;
    s->ring[slot + s->cap] = u;
    s->head = slot + 1 == s->cap ? 0 : slot + 1;
    s->pushed++;
}

/* The window of output k once sample k + h is the newest: it starts at
 * sample k - h = pushed - width, whose slot is head (or at sample 0). (A
 * window with k >= h at a push needs pushed >= width samples, so then
 * cap = width.) */
static rot_status window_at_push(rot_smoother *s, size_t k, rot_quat *out)
{
    size_t slot = k >= s->h ? s->head : 0;
    return window_eval(s, k, s->pushed - 1, slot, out);
}

/* A window at the end of the sequence (the last h outputs; rare, so the
 * division is fine). */
static rot_status window_at_end(rot_smoother *s, size_t k, rot_quat *out)
{
    size_t lo = k >= s->h ? k - s->h : 0;
    return window_eval(s, k, s->pushed - 1, lo % s->cap, out);
}

/* ---- argument checks -------------------------------------------------- */

/* width odd >= 1; the byte counts of the weights (if given) and of a ring
 * of ring_bytes per unit of width (0: no such ring) fit in size_t; weights
 * finite, >= 0, not all zero. *wmax gets the largest weight (1 for a
 * box). */
static rot_status check_kernel(const double *weights, size_t width, size_t ring_bytes,
                               double *wmax)
{
    if (width == 0 || width % 2 == 0 || (weights && !rot_i_size_ok(width, sizeof(double))) ||
        !rot_i_size_ok(width, ring_bytes))
        return ROT_EINVAL;
    *wmax = 1.0;
    if (!weights)
        return ROT_OK;
    double mx = 0.0;
    for (size_t j = 0; j < width; j++) {
        if (!(weights[j] >= 0.0) || !isfinite(weights[j]))
            return ROT_EDOM;
        mx = weights[j] > mx ? weights[j] : mx;
    }
    *wmax = mx;
    return mx > 0.0 ? ROT_OK : ROT_EDOM;
}

static const rot_smooth_options smooth_defaults = ROT_SMOOTH_OPTIONS_INIT;
static const size_t smooth_options_sizes[] = {0, sizeof(rot_smooth_options)};
static const rot_i_options_layout smooth_options_layout = {
    &smooth_defaults, smooth_options_sizes, ROT_SMOOTH_OPTIONS_VERSION};

static rot_status read_options(const rot_smooth_options *opt, double *tol, int *max_iter)
{
    rot_smooth_options o;
    rot_status st = rot_i_options_read(opt, &o, &smooth_options_layout);
    if (st != ROT_OK)
        return st;
    if (!(o.tolerance > 0.0) || !isfinite(o.tolerance) || o.max_iterations < 1)
        return ROT_EINVAL;
    *tol = o.tolerance;
    *max_iter = o.max_iterations;
    return ROT_OK;
}

/* No sample zero or non-finite (exactly the samples rot_i_quat_normalize
 * refuses). A squared norm in the safe range says so for most samples in
 * one branch-free pass; otherwise each sample is looked at. */
static int samples_ok(const rot_quat *in, size_t n)
{
    int fast = 1;
    size_t k = 0;
#if SMOOTH_SSE2
    /* two samples in the lanes; a NaN fails both comparisons */
    const __m128d lo = _mm_set1_pd(1e-290), hi = _mm_set1_pd(1e290);
    __m128d good = _mm_cmpeq_pd(lo, lo); /* all ones */
    for (; k + 1 < n; k += 2) {
        sm_v2d x = {in[k].x, in[k + 1].x}, y = {in[k].y, in[k + 1].y};
        sm_v2d z = {in[k].z, in[k + 1].z}, w = {in[k].w, in[k + 1].w};
        __m128d n2 = (__m128d)(x * x + y * y + z * z + w * w);
        good = _mm_and_pd(good, _mm_and_pd(_mm_cmpgt_pd(n2, lo), _mm_cmplt_pd(n2, hi)));
    }
    fast = _mm_movemask_pd(good) == 3;
#endif
    for (; k < n; k++) {
        double n2 = rot_i_qdot(in[k], in[k]);
        fast &= (n2 > 1e-290) & (n2 < 1e290);
    }
    if (fast)
        return 1;
    for (k = 0; k < n; k++) {
        const rot_quat *a = &in[k];
        if (!rot_i_isfinite_quat(a) || (a->x == 0.0 && a->y == 0.0 && a->z == 0.0 && a->w == 0.0))
            return 0;
    }
    return 1;
}

static int method_ok(rot_smooth_method method)
{
    int mi = (int)method;
    return mi >= 0 && mi < ROT_SMOOTH_METHOD_COUNT;
}

/* ---- public -------------------------------------------------------------- */

rot_status rot_smooth_options_init(rot_smooth_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &smooth_options_layout);
}

rot_status rot_smooth(rot_smooth_method method, const rot_quat *in, size_t n,
                      const double *weights, size_t width, rot_quat *out)
{
    return rot_smooth_ex(method, in, n, weights, width, NULL, out, NULL);
}

rot_status rot_smooth_ex(rot_smooth_method method, const rot_quat *in, size_t n,
                         const double *weights, size_t width, const rot_smooth_options *opt,
                         rot_quat *out, rot_smooth_info *info)
{
    if (!in || !out || n == 0 || !method_ok(method) || !rot_i_size_ok(n, sizeof *in))
        return ROT_EINVAL;
    uintptr_t a0 = (uintptr_t)in, a1 = a0 + n * sizeof *in;
    uintptr_t b0 = (uintptr_t)out, b1 = b0 + n * sizeof *out;
    if (a0 < b1 && b0 < a1)
        return ROT_EINVAL;
    rot_smoother s;
    memset(&s, 0, sizeof s);
    rot_status st = read_options(opt, &s.tol, &s.max_iter);
    if (st != ROT_OK)
        return st;
    double wmax;
    st = check_kernel(weights, width, 0, &wmax);
    if (st != ROT_OK)
        return st;
    if (!samples_ok(in, n))
        return ROT_EDOM;
    /* A box wider than 2n - 1 has the same (fully truncated) windows as
     * one of 2n - 1. */
    if (!weights && width > 2 * n - 1)
        width = 2 * n - 1;
    /* The ring holds a window: at most min(width, n) samples. */
    size_t cap = width < n ? width : n;
    rot_quat stack_ring[2 * SMOOTH_STACK_WIDTH];
    uint64_t stack_sig[2 * SMOOTH_STACK_WIDTH];
    double stack_kernel[SMOOTH_STACK_WIDTH];
    double *scaled = NULL;
    int chain = method == ROT_SMOOTH_QUAT && width <= 2 * SMOOTH_CHAIN_H + 1;
    int quat = method == ROT_SMOOTH_QUAT;
    s.method = method;
    s.width = width;
    s.h = width / 2;
    s.cap = cap;
    s.kernel = weights;
    s.chain_t = chain_threshold(s.h);
    if (!chain) {
        s.ring = cap <= SMOOTH_STACK_WIDTH ? stack_ring : malloc(2 * cap * sizeof *s.ring);
        if (quat) /* a quarter of the ring's bytes */
            s.sig = cap <= SMOOTH_STACK_WIDTH ? stack_sig : malloc(2 * cap * sizeof *s.sig);
    }
    if (weights && rot_i_weights_need_scaling(wmax)) {
        scaled = width <= SMOOTH_STACK_WIDTH ? stack_kernel : malloc(width * sizeof *scaled);
        if (scaled)
            rot_i_weights_scale(weights, width, wmax, scaled);
        s.kernel = scaled;
    }
    if ((!chain && !s.ring) || (!chain && quat && !s.sig) || (weights && !s.kernel)) {
        if (s.ring != stack_ring)
            free(s.ring);
        if (s.sig != stack_sig)
            free(s.sig);
        if (scaled != stack_kernel)
            free(scaled);
        return ROT_ENOMEM;
    }
    size_t k = 0;
    if (chain) {
        st = smooth_quat_chain(in, n, s.kernel, width, out, &k);
    } else {
        s.pend_out = out;
        st = ROT_OK;
        for (size_t i = 0; i < n && st == ROT_OK; i++) {
            rot_quat u = {0, 0, 0, 1};
            (void)rot_i_quat_normalize_near_unit(in[i], &u);
            ring_store(&s, u);
            if (i >= s.h) {
                st = window_at_push(&s, k, &out[k]);
                if (st == ROT_OK)
                    k++;
            }
        }
        for (; k < n && st == ROT_OK; k++) {
            st = window_at_end(&s, k, &out[k]);
            if (st != ROT_OK)
                break;
        }
        flush_pending(&s); /* all pending windows are before any failing one */
    }
    if (s.ring != stack_ring)
        free(s.ring);
    if (s.sig != stack_sig)
        free(s.sig);
    if (scaled != stack_kernel)
        free(scaled);
    if (info) {
        info->index = st == ROT_OK ? n : k;
        info->max_iterations = s.max_seen;
    }
    return st;
}

/* ---- kernels ------------------------------------------------------------- */

static void normalise_kernel(double *w, size_t width)
{
    double sum = 0.0;
    for (size_t j = 0; j < width; j++)
        sum += w[j];
    for (size_t j = 0; j < width; j++)
        w[j] /= sum;
}

rot_status rot_smooth_kernel_box(size_t width, double *weights)
{
    if (!weights || width == 0 || width % 2 == 0 || !rot_i_size_ok(width, sizeof(double)))
        return ROT_EINVAL;
    for (size_t j = 0; j < width; j++)
        weights[j] = 1.0 / (double)width;
    return ROT_OK;
}

rot_status rot_smooth_kernel_binomial(size_t width, double *weights)
{
    if (!weights || width == 0 || width % 2 == 0 || !rot_i_size_ok(width, sizeof(double)))
        return ROT_EINVAL;
    size_t nn = width - 1, h = width / 2;
    /* C(N, j) / C(N, h) outward from the centre: decreasing, never
     * overflowing; C(N, j+1) = C(N, j) (N - j) / (j + 1). */
    weights[h] = 1.0;
    for (size_t j = h; j < nn; j++) {
        weights[j + 1] = weights[j] * (double)(nn - j) / (double)(j + 1);
        weights[nn - j - 1] = weights[j + 1];
    }
    normalise_kernel(weights, width);
    return ROT_OK;
}

rot_status rot_smooth_kernel_gaussian(size_t width, double sigma, double *weights)
{
    if (!weights || width == 0 || width % 2 == 0 || !rot_i_size_ok(width, sizeof(double)))
        return ROT_EINVAL;
    if (!(sigma > 0.0) || !isfinite(sigma))
        return ROT_EDOM;
    size_t h = width / 2;
    for (size_t j = 0; j <= h; j++) {
        double x = (double)j / sigma;
        double g = exp(-0.5 * x * x);
        weights[h + j] = g;
        weights[h - j] = g;
    }
    /* The centre weight is 1, so the sum is >= 1 and never zero. */
    normalise_kernel(weights, width);
    return ROT_OK;
}

/* ---- streaming smoother -------------------------------------------------- */

rot_status rot_smoother_create(rot_smooth_method method, const double *weights, size_t width,
                               const rot_smooth_options *opt, rot_smoother **out)
{
    if (!out || !method_ok(method))
        return ROT_EINVAL;
    double tol;
    int max_iter;
    rot_status st = read_options(opt, &tol, &max_iter);
    if (st != ROT_OK)
        return st;
    double wmax;
    st = check_kernel(weights, width, 2 * sizeof(rot_quat), &wmax);
    if (st != ROT_OK)
        return st;
    rot_smoother *s = calloc(1, sizeof *s);
    if (!s)
        return ROT_ENOMEM;
    s->ring = malloc(2 * width * sizeof *s->ring);
    if (method == ROT_SMOOTH_QUAT) /* a quarter of the ring's bytes */
        s->sig = malloc(2 * width * sizeof *s->sig);
    if (weights)
        s->own_kernel = malloc(width * sizeof *s->own_kernel);
    if (!s->ring || (method == ROT_SMOOTH_QUAT && !s->sig) || (weights && !s->own_kernel)) {
        free(s->ring);
        free(s->sig);
        free(s->own_kernel);
        free(s);
        return ROT_ENOMEM;
    }
    if (weights) {
        /* scaled exactly as rot_smooth_ex scales it, so the bits agree */
        if (rot_i_weights_need_scaling(wmax))
            rot_i_weights_scale(weights, width, wmax, s->own_kernel);
        else
            memcpy(s->own_kernel, weights, width * sizeof *weights);
    }
    s->method = method;
    s->width = width;
    s->h = width / 2;
    s->cap = width;
    s->kernel = s->own_kernel;
    s->tol = tol;
    s->max_iter = max_iter;
    s->chain_t = chain_threshold(s->h);
    *out = s;
    return ROT_OK;
}

void rot_smoother_free(rot_smoother *s)
{
    if (!s)
        return;
    free(s->ring);
    free(s->sig);
    free(s->own_kernel);
    free(s);
}

void rot_smoother_reset(rot_smoother *s)
{
    if (!s)
        return;
    s->pushed = 0;
    s->head = 0;
    s->emitted = 0;
    s->last_bad = 0;
    s->max_seen = 0;
}

rot_status rot_smoother_push(rot_smoother *s, const rot_quat *q, rot_quat *out,
                             size_t *n_out, rot_smooth_info *info)
{
    if (!s || !q || !out || !n_out)
        return ROT_EINVAL;
    rot_quat u;
    if (!rot_i_quat_normalize_near_unit(*q, &u))
        return ROT_EDOM;
    *n_out = 0;
    ring_store(s, u);
    if (s->pushed <= s->h)
        return ROT_OK;
    size_t k = s->emitted++;
    rot_quat r;
    rot_status st;
    if (s->method == ROT_SMOOTH_QUAT && k >= s->h && s->last_bad + s->h <= k) {
        /* the common case of window_eval, inline: a full window whose links
         * pass the chain test; it starts at slot head */
        r = chain_window(s->ring + s->head, s->kernel, s->width, s->sig[s->head + s->h]);
        st = ROT_OK;
    } else {
        st = window_at_push(s, k, &r);
    }
    if (info) {
        info->index = k;
        info->max_iterations = s->max_seen;
    }
    if (st != ROT_OK)
        return st;
    *out = r;
    *n_out = 1;
    return ROT_OK;
}

rot_status rot_smoother_flush(rot_smoother *s, rot_quat *out, size_t *n_out,
                              rot_smooth_info *info)
{
    if (!s || !n_out)
        return ROT_EINVAL;
    size_t pending = s->pushed - s->emitted;
    if (pending > 0 && !out)
        return ROT_EINVAL;
    rot_status st = ROT_OK;
    size_t j = 0;
    while (s->emitted < s->pushed) {
        size_t k = s->emitted++;
        st = window_at_end(s, k, &out[j]);
        if (st != ROT_OK) {
            if (info)
                info->index = k;
            break;
        }
        j++;
    }
    if (st == ROT_OK && info)
        info->index = s->pushed;
    if (info)
        info->max_iterations = s->max_seen;
    *n_out = j;
    rot_smoother_reset(s);
    return st;
}
