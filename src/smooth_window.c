/*
 * smooth_window.c -- the SVD and KARCHER windows of the smoothers (the
 * window kernels of their rows; see mean_kernels.h). QUAT's is in
 * src/smooth_quat.c.
 */
#include "mean_kernels.h"
#include "simd/quat4.h"

/* SVD window. The nearest rotation U diag(1, 1, det U det V) V^T to
 * S = sum w_j R(q_j) is the unit quaternion e maximising tr(R(e)^T S) =
 * e^T (4 M - W I) e with M = sum w_j q_j q_j^T (tr(R(a)^T R(b)) =
 * 4 (a.b)^2 - 1), i.e. the top eigenvector of M (Davenport's q-method, the
 * same rotation as the SVD solution of Wahba's problem; Markley 1988).
 *
 * It is found by power iteration with A^4, A = M / W (W = p->wsum; Golub
 * and Van Loan, Sec. 8.2.1: A^4 shrinks tan of the angle to e by
 * (l2/l1)^4), from the window's centre sample x0, with a stopping rule
 * proven from x0's Rayleigh quotient mu = x0^T A x0 alone (no step is
 * spent confirming). The eigenvalues l1 >= l2 >= l3 >= l4 >= 0 of A sum
 * to tr = tr A and mu <= l1, so with g = tr - mu (plus a rounding margin
 * for M, 1/W and mu, and for eigenvalues of the rounded M a few eps below
 * 0):
 *   l2 <= tr - l1 <= g, hence rho = l2/l1 <= g / (tr - g);
 *   mu <= l1 cos^2 t + l2 sin^2 t (t the angle from x0 to e), hence
 *   sin^2 t <= (l1 - mu)/(l1 - l2) <= g / (tr - 2 g).
 * Each step x <- A^4 x / |A^4 x| (four products, one normalisation)
 * multiplies the bound on tan^2 t by rho^8; the iteration stops when
 * tan t <= 2^-56, below the rounding of the unit result. A window with
 * rho > 1/4 (a wide spread: l2 near l1) takes the SVD path of rot_mean
 * (rot_i_mean_svd_kernel), with its degeneracy rule. A window of the
 * bench (spread ~0.02 rad: g ~ 1e-4) takes one step.
 *
 * The window rule without its loop: tr - l1 = sum_j (w_j/W) |u_j|^2
 * sin^2 a_j (a_j the angle from u_j to e) and l1 >= mu, so every sample of
 * weight w_j > 0 has sin^2 a_j <= g W / w_j. When g <= SVD_RULE_G w_min / W
 * (w_min the smallest non-zero weight of the window, or a lower bound of
 * it), sin^2 a_j <= 1/4: a_j <= pi/6, far inside the rule's pi/4 - tol/2
 * (rounding of g and of the result is ~1e-15 against a margin of 0.25 in
 * sin^2), so the rule's test would pass and is skipped; the result is the
 * same.
 *
 * Lanes: the matrix A is kept as its 10 distinct entries (upper triangle,
 * the order of rot_i_markley_add: m_ab += (w u_a) u_b), each a rot_i_d2
 * holding the entries of two windows (simd/quat4.h: the same bits on every
 * target). rot_smooth_ex takes two neighbouring windows at once (their
 * dependent chains overlap); the streaming smoother puts one window in both
 * lanes. Either way each window gets exactly the same operations, so the
 * same bits. */
#define SVD_RHO_MAX 0.25
#define SVD_TAN2_STOP 0x1p-112
#define SVD_G_MARGIN 0x1p-48
#define SVD_MAX_STEPS 8
#define SVD_RULE_G 0.25

/* a quaternion of each of two windows, component by component */
typedef struct svd_q2 {
    rot_i_d2 x, y, z, w;
} svd_q2;

static inline svd_q2 svd_q2_set(const rot_quat *a, const rot_quat *b)
{
    svd_q2 r = {rot_i_d2_set(a->x, b->x), rot_i_d2_set(a->y, b->y), rot_i_d2_set(a->z, b->z),
                rot_i_d2_set(a->w, b->w)};
    return r;
}

static inline rot_i_d2 svd_q2_dot(svd_q2 a, svd_q2 b) /* the order of rot_i_qdot */
{
    return rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(a.x, b.x), rot_i_d2_mul(a.y, b.y)),
                                     rot_i_d2_mul(a.z, b.z)),
                        rot_i_d2_mul(a.w, b.w));
}

static inline rot_quat svd_q2_lane(svd_q2 a, int lane)
{
    return lane ? rot_i_quat(rot_i_d2_lane1(a.x), rot_i_d2_lane1(a.y), rot_i_d2_lane1(a.z),
                             rot_i_d2_lane1(a.w))
                : rot_i_quat(rot_i_d2_lane0(a.x), rot_i_d2_lane0(a.y), rot_i_d2_lane0(a.z),
                             rot_i_d2_lane0(a.w));
}

/* A = sum_j (w_j / W) u_j u_j^T of windows qa and qb (m samples, the same
 * weights w and iw = 1/W): entries 0..9 = A00 A01 A02 A03 A11 A12 A13 A22
 * A23 A33, as rot_i_markley_add (with the weight w_j iw). */
static inline void svd_build(const rot_quat *qa, const rot_quat *qb, const double *w, size_t m,
                             double iw, rot_i_d2 a[10])
{
    for (int e = 0; e < 10; e++)
        a[e] = rot_i_d2_splat(0.0);
    for (size_t j = 0; j < m; j++) {
        svd_q2 u = svd_q2_set(&qa[j], &qb[j]);
        rot_i_d2 wj = rot_i_d2_splat((w ? w[j] : 1.0) * iw);
        rot_i_d2 x = rot_i_d2_mul(wj, u.x), y = rot_i_d2_mul(wj, u.y);
        rot_i_d2 z = rot_i_d2_mul(wj, u.z), ww = rot_i_d2_mul(wj, u.w);
        a[0] = rot_i_d2_add(a[0], rot_i_d2_mul(x, u.x));
        a[1] = rot_i_d2_add(a[1], rot_i_d2_mul(x, u.y));
        a[2] = rot_i_d2_add(a[2], rot_i_d2_mul(x, u.z));
        a[3] = rot_i_d2_add(a[3], rot_i_d2_mul(x, u.w));
        a[4] = rot_i_d2_add(a[4], rot_i_d2_mul(y, u.y));
        a[5] = rot_i_d2_add(a[5], rot_i_d2_mul(y, u.z));
        a[6] = rot_i_d2_add(a[6], rot_i_d2_mul(y, u.w));
        a[7] = rot_i_d2_add(a[7], rot_i_d2_mul(z, u.z));
        a[8] = rot_i_d2_add(a[8], rot_i_d2_mul(z, u.w));
        a[9] = rot_i_d2_add(a[9], rot_i_d2_mul(ww, u.w));
    }
}

/* one component of A x: ((A_c0 x0 + A_c1 x1) + A_c2 x2) + A_c3 x3 */
static inline rot_i_d2 svd_row(rot_i_d2 a0, rot_i_d2 a1, rot_i_d2 a2, rot_i_d2 a3, svd_q2 x)
{
    return rot_i_d2_add(
        rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(a0, x.x), rot_i_d2_mul(a1, x.y)),
                     rot_i_d2_mul(a2, x.z)),
        rot_i_d2_mul(a3, x.w));
}

static inline svd_q2 svd_apply(const rot_i_d2 a[10], svd_q2 x)
{
    svd_q2 y = {svd_row(a[0], a[1], a[2], a[3], x), svd_row(a[1], a[4], a[5], a[6], x),
                svd_row(a[2], a[5], a[7], a[8], x), svd_row(a[3], a[6], a[8], a[9], x)};
    return y;
}

/* The start: y = A x0, and g = (tr - mu) + margin (see above). */
static inline rot_i_d2 svd_start(const rot_i_d2 a[10], svd_q2 x0, svd_q2 *y, rot_i_d2 *tr)
{
    *tr = rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(a[0], a[4]), a[7]), a[9]);
    *y = svd_apply(a, x0);
    rot_i_d2 mu = svd_q2_dot(x0, *y);
    return rot_i_d2_add(rot_i_d2_sub(*tr, mu), rot_i_d2_mul(rot_i_d2_splat(SVD_G_MARGIN), *tr));
}

/* rho <= g / (tr - g) <= 1/4 and tr finite (NaN, from a bad W, fails) */
static inline rot_i_m2 svd_gapped(rot_i_d2 g, rot_i_d2 tr)
{
    rot_i_d2 lim = rot_i_d2_mul(rot_i_d2_splat(SVD_RHO_MAX / (1.0 + SVD_RHO_MAX)), tr);
    return rot_i_m2_and(rot_i_d2_lt(g, lim), rot_i_d2_lt(rot_i_d2_abs(tr), rot_i_d2_splat(HUGE_VAL)));
}

/* The bounds of a gapped window: rho^8 into *rho8, the bound on tan^2 t
 * returned. */
static inline rot_i_d2 svd_bounds(rot_i_d2 g, rot_i_d2 tr, rot_i_d2 *rho8)
{
    rot_i_d2 one = rot_i_d2_splat(1.0);
    rot_i_d2 rho = rot_i_d2_div(g, rot_i_d2_sub(tr, g));
    rot_i_d2 rho2 = rot_i_d2_mul(rho, rho), rho4 = rot_i_d2_mul(rho2, rho2);
    *rho8 = rot_i_d2_mul(rho4, rho4);
    rot_i_d2 s2 = rot_i_d2_div(g, rot_i_d2_sub(tr, rot_i_d2_add(g, g))); /* >= sin^2 t, < 1/3 */
    return rot_i_d2_div(s2, rot_i_d2_sub(one, s2));                    /* >= tan^2 t, < 1/2 */
}

/* The steps window lane's bound needs: the first k >= 1 with
 * tan2 rho8^k <= SVD_TAN2_STOP (the products in this order), or
 * SVD_MAX_STEPS + 1 when none up to SVD_MAX_STEPS. */
static inline int svd_steps(double tan2, double rho8)
{
    for (int k = 1; k <= SVD_MAX_STEPS; k++) {
        tan2 *= rho8;
        if (tan2 <= SVD_TAN2_STOP)
            return k;
    }
    return SVD_MAX_STEPS + 1;
}

/* x = y / |y| in both lanes (rot_i_quat_normalize's fast path, valid
 * where |y|^2, returned, is in its safe range: rot_i_sq_safe) */
static inline rot_i_d2 svd_normalize(svd_q2 y, svd_q2 *x)
{
    rot_i_d2 s = svd_q2_dot(y, y);
    rot_i_d2 inv = rot_i_d2_div(rot_i_d2_splat(1.0), rot_i_d2_sqrt(s));
    svd_q2 r = {rot_i_d2_mul(y.x, inv), rot_i_d2_mul(y.y, inv), rot_i_d2_mul(y.z, inv),
                rot_i_d2_mul(y.w, inv)};
    *x = r;
    return s;
}

/* Windows qa and qb at once (the same weights w, m, centre and iw = 1/W),
 * each lane its own window's power iteration: the steps its own bound
 * needs (the lane that needs fewer keeps its result of that step), so a
 * lane's bits do not depend on the other window. Then 1 with the
 * canonical results in ra, rb and *rule = 1 when g <= rule_g (=
 * SVD_RULE_G w_min / W) for both (the window rule holds); 0 with nothing
 * written when a window is not gapped, needs more than SVD_MAX_STEPS
 * steps, or a normalisation it needs leaves the safe range (that window
 * takes the SVD path: see rot_i_window_svd). */
static inline int svd_pair(const rot_quat *qa, const rot_quat *qb, const double *w, size_t m,
                           size_t centre, double iw, double rule_g, rot_quat *ra, rot_quat *rb,
                           int *rule)
{
    rot_i_d2 a[10], tr, rho8;
    svd_build(qa, qb, w, m, iw, a);
    svd_q2 y, x;
    rot_i_d2 g = svd_start(a, svd_q2_set(&qa[centre], &qb[centre]), &y, &tr);
    if (!rot_i_m2_all(svd_gapped(g, tr)))
        return 0;
    rot_i_d2 tan2 = svd_bounds(g, tr, &rho8);
    y = svd_apply(a, y);
    y = svd_apply(a, y);
    y = svd_apply(a, y);
    rot_i_d2 s = svd_normalize(y, &x);
    if (rot_i_m2_all(rot_i_d2_le(rot_i_d2_mul(tan2, rho8), rot_i_d2_splat(SVD_TAN2_STOP)))) {
        /* the common case: one step for both */
        if (!rot_i_m2_all(rot_i_m2_and(rot_i_d2_gt(s, rot_i_d2_splat(ROT_SAFE_SQ_MIN)),
                                       rot_i_d2_lt(s, rot_i_d2_splat(ROT_SAFE_SQ_MAX)))))
            return 0;
        /* rot_i_quat_canonical: the factor +-1 of the canonical sign is
         * the sign of w (when w != 0) */
        if (rot_i_d2_lane0(x.w) != 0.0 && rot_i_d2_lane1(x.w) != 0.0) {
            svd_q2 c = {rot_i_d2_xorsign(x.x, x.w), rot_i_d2_xorsign(x.y, x.w),
                        rot_i_d2_xorsign(x.z, x.w), rot_i_d2_abs(x.w)};
            *ra = svd_q2_lane(c, 0);
            *rb = svd_q2_lane(c, 1);
        } else {
            *ra = rot_i_quat_canonical(svd_q2_lane(x, 0));
            *rb = rot_i_quat_canonical(svd_q2_lane(x, 1));
        }
    } else {
        /* each lane its own number of steps (x = A^(4k) x0 normalised
         * after each step k) */
        int k0 = svd_steps(rot_i_d2_lane0(tan2), rot_i_d2_lane0(rho8));
        int k1 = svd_steps(rot_i_d2_lane1(tan2), rot_i_d2_lane1(rho8));
        int kmax = k0 > k1 ? k0 : k1;
        if (kmax > SVD_MAX_STEPS)
            return 0;
        rot_quat r0 = {0, 0, 0, 1}, r1 = {0, 0, 0, 1};
        for (int k = 1;; k++) {
            if ((k <= k0 && !rot_i_sq_safe(rot_i_d2_lane0(s))) ||
                (k <= k1 && !rot_i_sq_safe(rot_i_d2_lane1(s))))
                return 0;
            if (k == k0)
                r0 = svd_q2_lane(x, 0);
            if (k == k1)
                r1 = svd_q2_lane(x, 1);
            if (k == kmax)
                break;
            y = svd_apply(a, x);
            y = svd_apply(a, y);
            y = svd_apply(a, y);
            y = svd_apply(a, y);
            s = svd_normalize(y, &x);
        }
        *ra = rot_i_quat_canonical(r0);
        *rb = rot_i_quat_canonical(r1);
    }
    *rule = rot_i_m2_all(rot_i_d2_le(g, rot_i_d2_splat(rule_g)));
    return 1;
}

/* A window the power iteration does not take: the SVD itself (the SVD
 * path of rot_mean, with its degeneracy rule). */
static rot_status svd_general(const rot_quat *win, const double *w, size_t m,
                              const rot_i_mean_params *p, rot_quat *out)
{
    rot_quat r_out;
    rot_status st = rot_i_mean_svd_kernel(win, w, m, p, &r_out, NULL);
    if (st != ROT_OK)
        return st;
    if (!rot_i_window_rule(win, w, m, r_out))
        return ROT_EDEGENERATE;
    *out = r_out;
    return ROT_OK;
}

/* The smallest non-zero weight of a window (1 for a box). */
static inline double svd_wmin(const double *w, size_t m)
{
    if (!w)
        return 1.0;
    double mn = HUGE_VAL;
    for (size_t j = 0; j < m; j++)
        mn = w[j] > 0.0 && w[j] < mn ? w[j] : mn;
    return mn;
}

rot_status rot_i_window_svd(const rot_quat *win, const double *w, size_t m,
                            const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info)
{
    (void)info;
    double iw = 1.0 / p->wsum;
    rot_quat r, r2;
    int rule;
    if (svd_pair(win, win, w, m, p->centre, iw, SVD_RULE_G * svd_wmin(w, m) * iw, &r, &r2,
                 &rule)) {
        if (!rule && !rot_i_window_rule(win, w, m, r))
            return ROT_EDEGENERATE;
        *out = r;
        return ROT_OK;
    }
    return svd_general(win, w, m, p, out);
}

/* ---- rot_smooth_ex's SVD loop (the batch of the SVD row) ------------------
 * Samples normalised block by block into a linear buffer that keeps the
 * last 2h of the previous block in front (each window one contiguous run);
 * full windows two at a time (svd_pair), the rest by rot_i_window_svd with
 * the truncated kernel. The same outputs, bits and first failing window as
 * the generic loop. */
#define SVD_BLOCK 128

rot_status rot_i_smooth_svd_batch(const rot_quat *in, size_t n, const double *w, size_t width,
                                  rot_quat *out, size_t *index)
{
    enum { CAP = 2 * ROT_I_SVD_BATCH_H + SVD_BLOCK };
    rot_quat v[CAP];
    const size_t h = width / 2;
    double wfull = (double)width, wmin = svd_wmin(w, width);
    if (w && rot_i_window_wsum(w, width, &wfull) != ROT_OK)
        wfull = 0.0; /* (not for a checked kernel) every window the general route */
    const double iw = 1.0 / wfull, rule_g = SVD_RULE_G * wmin * iw;
    size_t base = 0, len = 0, k = 0;
    for (size_t i0 = 0; i0 < n; i0 += SVD_BLOCK) {
        size_t i1 = n - i0 > SVD_BLOCK ? i0 + SVD_BLOCK : n;
        if (len > 2 * h) { /* keep samples i0 - 2h .. i0 - 1 */
            size_t drop = len - 2 * h;
            memmove(v, v + drop, 2 * h * sizeof *v);
            base += drop;
            len = 2 * h;
        }
        for (size_t i = i0; i < i1; i++, len++) {
            rot_quat u = {0, 0, 0, 1};
            (void)rot_i_quat_normalize_near_unit(in[i], &u);
            v[len] = u;
        }
        while (k + h < i1) {
            int rule = 0;
            rot_quat ra, rb;
            /* (a full window's start is formed only once k >= h) */
            const rot_quat *wa = k >= h ? v + (k - h - base) : v, *wb = wa + 1;
            if (k >= h && k + 1 + h < i1 && wfull > 0.0 &&
                svd_pair(wa, wb, w, width, h, iw, rule_g, &ra, &rb, &rule) &&
                (rule ||
                 (rot_i_window_rule(wa, w, width, ra) && rot_i_window_rule(wb, w, width, rb)))) {
                out[k] = ra;
                out[k + 1] = rb;
                k += 2;
                continue;
            }
            /* one window by the general route */
            size_t lo = k >= h ? k - h : 0;
            size_t m = k + h - lo + 1;
            const double *wk = w ? w + (lo + h - k) : NULL;
            rot_i_mean_params p = {(double)m, 0.0, 0, NULL, k - lo, 0, 0, NULL};
            if (wk && rot_i_window_wsum(wk, m, &p.wsum) != ROT_OK) {
                *index = k;
                return ROT_EDOM;
            }
            rot_mean_info info = {0, 0.0};
            rot_status st = rot_i_window_svd(v + (lo - base), wk, m, &p, &out[k], &info);
            if (st != ROT_OK) {
                *index = k;
                return st;
            }
            k++;
        }
    }
    for (; k < n; k++) { /* truncated at the end */
        size_t lo = k >= h ? k - h : 0;
        size_t m = n - lo;
        const double *wk = w ? w + (lo + h - k) : NULL;
        rot_i_mean_params p = {(double)m, 0.0, 0, NULL, k - lo, 0, 0, NULL};
        if (wk && rot_i_window_wsum(wk, m, &p.wsum) != ROT_OK) {
            *index = k;
            return ROT_EDOM;
        }
        rot_mean_info info = {0, 0.0};
        rot_status st = rot_i_window_svd(v + (lo - base), wk, m, &p, &out[k], &info);
        if (st != ROT_OK) {
            *index = k;
            return st;
        }
    }
    *index = n;
    return ROT_OK;
}

/* KARCHER window: the geodesic L2 mean of the window, started from the
 * window's QUAT mean (the centre-aligned sum, with its window rule);
 * rot_mean's KARCHER kernel applies the same rule (ball of pi/2 - tol). */
rot_status rot_i_window_karcher(const rot_quat *win, const double *w, size_t m,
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
