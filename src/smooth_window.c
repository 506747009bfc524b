/*
 * smooth_window.c -- the SVD window of the smoothers (the window kernel
 * of its row and its batch loop; see mean_kernels.h). QUAT's is in
 * src/smooth_quat.c, KARCHER's in src/smooth_karcher.c.
 */
#include "mean_kernels.h"
#include "simd/dispatch.h"
#include "simd/quat4.h"
#include "simd/smooth_svd_lanes.h"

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
 * the order of rot_i_markley_add: m_ab += (w u_a) u_b), each a lane
 * vector holding the entries of several windows; the iteration is one
 * lane-generic kernel (simd/smooth_svd_kernel.h), here with rot_i_d2 (two
 * windows; simd/quat4.h: the same bits on every target), in
 * simd/smooth_svd_avx2.c with four AVX2 lanes. Each lane takes the steps
 * its own window's bound needs. rot_smooth_ex takes four neighbouring
 * windows at once under AVX2, else two (their dependent chains overlap);
 * the streaming smoother puts one window in both lanes. Either way each
 * window gets exactly the same operations, so the same bits. */
#define SV rot_i_d2
#define SV_W 2
#define SV_SPLAT(x) rot_i_d2_splat(x)
#define SV_ADD(a, b) rot_i_d2_add(a, b)
#define SV_SUB(a, b) rot_i_d2_sub(a, b)
#define SV_MUL(a, b) rot_i_d2_mul(a, b)
#define SV_DIV(a, b) rot_i_d2_div(a, b)
#define SV_SQRT(a) rot_i_d2_sqrt(a)
#define SV_ABS(a) rot_i_d2_abs(a)
#define SV_XORSIGN(a, b) rot_i_d2_xorsign(a, b)
#define SV_LT(a, b) rot_i_d2_lt(a, b)
#define SV_LE(a, b) rot_i_d2_le(a, b)
#define SV_GT(a, b) rot_i_d2_gt(a, b)
#define SV_AND(m, n) rot_i_m2_and(m, n)
#define SV_ALL(m) rot_i_m2_all(m)
#define SV_LANE(v, i) ((i) ? rot_i_d2_lane1(v) : rot_i_d2_lane0(v))
#define SV_LOADQ(q, stride, ox, oy, oz, ow)                                                     \
    do {                                                                                     \
        const rot_quat *q0_ = (q), *q1_ = (q) + (stride);                                    \
        ox = rot_i_d2_set(q0_->x, q1_->x);                                                   \
        oy = rot_i_d2_set(q0_->y, q1_->y);                                                   \
        oz = rot_i_d2_set(q0_->z, q1_->z);                                                   \
        ow = rot_i_d2_set(q0_->w, q1_->w);                                                   \
    } while (0)
#define SV_GROUP svd_pair /* windows q and q + 1 (stride 1), or q in both lanes (0) */
#include "simd/smooth_svd_kernel.h"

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
    rot_quat r[2];
    int rule;
    if (svd_pair(win, 0, w, m, p->centre, iw, SVD_RULE_G * svd_wmin(w, m) * iw, r, &rule)) {
        if (!rule && !rot_i_window_rule(win, w, m, r[0]))
            return ROT_EDEGENERATE;
        *out = r[0];
        return ROT_OK;
    }
    return svd_general(win, w, m, p, out);
}

/* ---- rot_smooth_ex's SVD loop (the batch of the SVD row) ------------------
 * Samples normalised block by block into a linear buffer that keeps the
 * last 2h of the previous block in front (each window one contiguous run);
 * full windows four at a time in AVX2 lanes when the dispatch chose AVX2
 * (rot_i_smooth_svd_quad_avx2, the same kernel: simd/smooth_svd_kernel.h),
 * else two at a time (svd_pair), the rest by rot_i_window_svd with the
 * truncated kernel. The same outputs, bits and first failing window as
 * the generic loop. */
#define SVD_BLOCK 128

/* The window of output k by the generic route (rot_i_window_svd, the
 * streaming smoother's kernel), the samples k - h .. end - 1 (clipped at
 * 0) from v, which holds sample i at v[i - base]. */
static rot_status svd_one_window(const rot_quat *v, size_t base, const double *w, size_t h,
                                 size_t k, size_t end, rot_quat *out)
{
    size_t lo = k >= h ? k - h : 0;
    size_t m = end - lo;
    const double *wk = w ? w + (lo + h - k) : NULL;
    rot_i_mean_params p = {(double)m, 0.0, 0, NULL, k - lo, 0, 0, NULL};
    if (wk && rot_i_window_wsum(wk, m, &p.wsum) != ROT_OK)
        return ROT_EDOM;
    rot_mean_info info = {0, 0.0};
    return rot_i_window_svd(v + (lo - base), wk, m, &p, out, &info);
}

rot_status rot_i_smooth_svd_batch(const rot_quat *in, size_t n, const double *w, size_t width,
                                  double tol, int max_iter, rot_quat *out, size_t *index,
                                  int *max_seen)
{
    (void)tol, (void)max_iter, (void)max_seen; /* not iterative */
    enum { CAP = 2 * ROT_I_SVD_BATCH_H + SVD_BLOCK };
    rot_quat v[CAP];
    const size_t h = width / 2;
    double wfull = (double)width, wmin = svd_wmin(w, width);
    if (w && rot_i_window_wsum(w, width, &wfull) != ROT_OK)
        wfull = 0.0; /* (not for a checked kernel) every window the general route */
    const double iw = 1.0 / wfull, rule_g = SVD_RULE_G * wmin * iw;
#if ROT_I_BUILD_AVX2
    const int quad = rot_i_isa() == ROT_I_ISA_AVX2;
#endif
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
#if ROT_I_BUILD_AVX2
            /* four full windows at a time in AVX2 lanes (the same bits) */
            if (quad && k >= h && k + 3 + h < i1 && wfull > 0.0) {
                rot_quat r4[4];
                const rot_quat *wq = v + (k - h - base);
                if (rot_i_smooth_svd_quad_avx2(wq, w, width, h, iw, rule_g, r4, &rule)) {
                    int ok = 1;
                    for (int i = 0; i < 4 && ok && !rule; i++)
                        ok = rot_i_window_rule(wq + i, w, width, r4[i]);
                    if (ok) {
                        memcpy(out + k, r4, sizeof r4);
                        k += 4;
                        continue;
                    }
                }
            }
#endif
            rot_quat r2[2];
            /* (a full window's start is formed only once k >= h) */
            const rot_quat *wa = k >= h ? v + (k - h - base) : v;
            if (k >= h && k + 1 + h < i1 && wfull > 0.0 &&
                svd_pair(wa, 1, w, width, h, iw, rule_g, r2, &rule) &&
                (rule || (rot_i_window_rule(wa, w, width, r2[0]) &&
                          rot_i_window_rule(wa + 1, w, width, r2[1])))) {
                out[k] = r2[0];
                out[k + 1] = r2[1];
                k += 2;
                continue;
            }
            /* one window by the general route */
            rot_status st = svd_one_window(v, base, w, h, k, k + h + 1, &out[k]);
            if (st != ROT_OK) {
                *index = k;
                return st;
            }
            k++;
        }
    }
    for (; k < n; k++) { /* truncated at the end */
        rot_status st = svd_one_window(v, base, w, h, k, n, &out[k]);
        if (st != ROT_OK) {
            *index = k;
            return st;
        }
    }
    *index = n;
    return ROT_OK;
}
