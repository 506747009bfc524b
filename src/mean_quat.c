/*
 * mean_quat.c -- the closed-form means: the sign-aligned quaternion average
 * (QUAT; Markley's eigenvector decides the signs where one pass cannot) and
 * the chordal SVD mean, with Markley's matrix and its eigenvector. The
 * rules every method follows (weights, q vs -q, degenerate input) are
 * stated in rotkit.h, section "averaging and smoothing"; the comments here
 * say how the code meets them.
 */
#include "mean_kernels.h"
#include "simd/mean_lanes.h"
#include "simd/quat4.h"

/* cos(pi/4): |q . r| above it means q is within a rotation of pi/2 of r. */
#define COS_QUARTER_PI 0.70710678118654752440

/* ---- 4x4 (and 3x3) symmetric eigenproblem by cyclic Jacobi ------------ */

/* Diagonalise the symmetric n x n (n <= 4) matrix a in place by cyclic
 * Jacobi rotations (Golub and Van Loan, Alg. 8.5.3): on return a[i][i] are
 * the eigenvalues and column i of v the matching unit eigenvector. The
 * sweeps stop when the off-diagonal part is below eps^2 of the whole, which
 * takes 3 to 6 sweeps for n = 4. */
void rot_i_jacobi_sym(int n, double a[4][4], double v[4][4])
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            v[i][j] = i == j ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 50; sweep++) {
        double off = 0.0, all = 0.0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double s = a[i][j] * a[i][j];
                all += s;
                if (i != j)
                    off += s;
            }
        if (!(off > 1e-32 * all))
            break;
        for (int p = 0; p < n - 1; p++)
            for (int q = p + 1; q < n; q++) {
                double apq = a[p][q];
                if (apq == 0.0)
                    continue;
                /* Rotation that zeroes a[p][q]: t = tan(phi) is the smaller
                 * root of t^2 + 2 theta t - 1 = 0. */
                double theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                double t;
                if (fabs(theta) > ROT_SAFE_NORM_MAX) /* theta^2 would overflow */
                    t = 0.5 / theta;
                else
                    t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < n; k++) {
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < n; k++) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < n; k++) {
                    double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
    }
}

/* Markley's eigenvector: the unit e maximising sum w_k (q^_k . e)^2, the top
 * eigenvector of M = sum w_k q^_k q^_k^T (Markley, Cheng, Crassidis, Oshman
 * 2007, eq. 13), q^ = q/|q|. ROT_EDEGENERATE when the top two eigenvalues
 * differ by at most ROT_MEAN_DEGENERATE_TOL times the top one; ROT_EDOM for
 * a zero or non-finite sample. */
rot_status rot_i_markley_eigenvector(const rot_quat *q, const double *w, size_t n, rot_quat *e)
{
    double m[10] = {0};
    for (size_t b = 0; b < n; b += ROT_I_MEAN_BLOCK) {
        size_t end = n - b > ROT_I_MEAN_BLOCK ? b + ROT_I_MEAN_BLOCK : n;
        double p[10] = {0};
        for (size_t k = b; k < end; k++) {
            rot_quat u;
            if (!rot_i_quat_normalize(q[k], &u))
                return ROT_EDOM;
            rot_i_markley_add(p, u, rot_i_weight_at(w, k));
        }
        for (int i = 0; i < 10; i++)
            m[i] += p[i];
    }
    double a[4][4] = {{m[0], m[1], m[2], m[3]},
                      {m[1], m[4], m[5], m[6]},
                      {m[2], m[5], m[7], m[8]},
                      {m[3], m[6], m[8], m[9]}};
    double v[4][4];
    rot_i_jacobi_sym(4, a, v);
    int i1 = 0;
    for (int i = 1; i < 4; i++)
        if (a[i][i] > a[i1][i1])
            i1 = i;
    double l1 = a[i1][i1], l2 = -(double)INFINITY;
    for (int i = 0; i < 4; i++)
        if (i != i1 && a[i][i] > l2)
            l2 = a[i][i];
    if (!(l1 > 0.0) || !(l1 - l2 > ROT_MEAN_DEGENERATE_TOL * l1))
        return ROT_EDEGENERATE;
    rot_quat r = rot_i_quat(v[0][i1], v[1][i1], v[2][i1], v[3][i1]);
    if (!rot_i_quat_normalize(r, e))
        return ROT_EDEGENERATE;
    return ROT_OK;
}

/* The careful QUAT path: signs from Markley's eigenvector e, then the
 * aligned sum. Handles every scale of input (each sample normalised with
 * rescaling) and refuses bad samples. */
static rot_status mean_quat_eigen(const rot_quat *q, const double *w, size_t n, rot_quat *out)
{
    rot_quat e;
    rot_status st = rot_i_markley_eigenvector(q, w, n, &e);
    if (st != ROT_OK)
        return st;
    rot_quat s = {0, 0, 0, 0};
    for (size_t b = 0; b < n; b += ROT_I_MEAN_BLOCK) {
        size_t end = n - b > ROT_I_MEAN_BLOCK ? b + ROT_I_MEAN_BLOCK : n;
        rot_quat p = {0, 0, 0, 0};
        for (size_t k = b; k < end; k++) {
            rot_quat u;
            if (!rot_i_quat_normalize(q[k], &u))
                return ROT_EDOM;
            double wk = rot_i_weight_at(w, k);
            double d = rot_i_qdot(u, e);
            /* A sample a half turn from e has no defined sign. */
            if (wk > 0.0 && !(fabs(d) > ROT_MEAN_DEGENERATE_TOL))
                return ROT_EDEGENERATE;
            double f = d < 0.0 ? -wk : wk;
            p.x += f * u.x;
            p.y += f * u.y;
            p.z += f * u.z;
            p.w += f * u.w;
        }
        s.x += p.x;
        s.y += p.y;
        s.z += p.z;
        s.w += p.w;
    }
    rot_quat m;
    if (!rot_i_quat_normalize(s, &m))
        return ROT_EDEGENERATE;
    *out = rot_i_quat_canonical(m);
    return ROT_OK;
}

/* Accumulator of the one-pass QUAT sum. */
typedef struct quat_acc {
    double x, y, z, w;
    double cmin; /* smallest |q^ . r| over samples of non-zero weight */
    int ok;      /* every |q|^2 in the safe range */
} quat_acc;

/* Add w_k s_k q^_k, s_k = sign(q_k . r), q^ = q/|q|, exactly. */
static inline void quat_acc_add(quat_acc *acc, rot_quat a, double wk, rot_quat r)
{
    double n2 = a.x * a.x + a.y * a.y + a.z * a.z + a.w * a.w;
    double d = a.x * r.x + a.y * r.y + a.z * r.z + a.w * r.w;
    double e = n2 - 1.0;
    double inv;
    if (fabs(e) <= 0x1p-20) {
        /* 1/|q| by the series of rot_i_quat_normalize_near_unit */
        inv = 1.0 - e * (0.5 - 0.375 * e);
    } else {
        /* exact; NaN and 0 propagate into the sum */
        inv = 1.0 / sqrt(n2);
        acc->ok &= rot_i_sq_safe(n2);
    }
    double f = copysign(wk * inv, d);
    acc->x += f * a.x;
    acc->y += f * a.y;
    acc->z += f * a.z;
    acc->w += f * a.w;
    double c = wk > 0.0 ? fabs(d) * inv : 1.0;
    acc->cmin = c < acc->cmin ? c : acc->cmin;
}

/* One block of nearly unit samples, without branches: 1/|q| by the
 * series whatever |q| (the largest | |q|^2 - 1 | goes to emax; a block
 * where it exceeds 2^-20 is summed again with quat_acc_add), and instead of
 * min |q^ . r| the margin min (q.r)^2 - T^2 |q|^2, T = ROT_I_QUAT_COS_FAST,
 * which is > 0 exactly when every |q^ . r| > T. The pairs go through a
 * block kernel (simd/mean_lanes.h states its operations: four addition
 * chains, the same bits on every target); this portable one takes two
 * samples at a time, one per lane of the pair API (simd/quat4.h), two pairs
 * per step into two sets of sums (chains 0, 1 and 2, 3), the sets, then
 * the lanes, added at the end. quat_block_unit adds the odd last sample.
 * A NaN or Inf sample makes the sum non-finite, and emax then infinite. */
#define COS_FAST ROT_I_QUAT_COS_FAST

typedef rot_i_quat_block quat_block;

/* weighted is a constant at each call, so each loop is compiled without
 * the tests of the other. */
static inline quat_block quat_block_lanes(const rot_quat *q, const double *w, size_t b,
                                          size_t end, rot_quat r, int weighted)
{
    const double t2 = COS_FAST * COS_FAST;
    const rot_i_d2 one = rot_i_d2_splat(1.0), zero = rot_i_d2_splat(0.0);
    const rot_i_d2 rx = rot_i_d2_splat(r.x), ry = rot_i_d2_splat(r.y);
    const rot_i_d2 rz = rot_i_d2_splat(r.z), rw = rot_i_d2_splat(r.w);
    const rot_i_d2 half = rot_i_d2_splat(0.5), c38 = rot_i_d2_splat(0.375);
    const rot_i_d2 t2v = rot_i_d2_splat(t2);
    rot_i_d2 sx = zero, sy = zero, sz = zero, sw = zero, mm = one, em = zero;
    /* a second set of sums for the second pair of each step of four: four
     * independent chains (the additions' latency, not the loads, bound
     * the loop otherwise); added to the first at the end */
    rot_i_d2 tx = zero, ty = zero, tz = zero, tw = zero;
    size_t k = b;
#define QUAT_PAIR(K, SX, SY, SZ, SW)                                                        \
    do {                                                                                    \
        rot_i_d2 x = rot_i_d2_set(q[K].x, q[K + 1].x), y = rot_i_d2_set(q[K].y, q[K + 1].y); \
        rot_i_d2 z = rot_i_d2_set(q[K].z, q[K + 1].z);                                      \
        rot_i_d2 ww = rot_i_d2_set(q[K].w, q[K + 1].w);                                     \
        rot_i_d2 wk = weighted ? rot_i_d2_set(w[K], w[K + 1]) : one;                        \
        rot_i_d2 n2 = rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(x, x),            \
                                                             rot_i_d2_mul(y, y)),           \
                                                rot_i_d2_mul(z, z)),                        \
                                   rot_i_d2_mul(ww, ww));                                   \
        rot_i_d2 d = rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(x, rx),            \
                                                            rot_i_d2_mul(y, ry)),           \
                                               rot_i_d2_mul(z, rz)),                        \
                                  rot_i_d2_mul(ww, rw));                                    \
        rot_i_d2 e = rot_i_d2_sub(n2, one);                                                 \
        rot_i_d2 ae = rot_i_d2_abs(e);                                                      \
        em = rot_i_d2_select(rot_i_d2_gt(ae, em), ae, em);                                  \
        rot_i_d2 f = rot_i_d2_mul(                                                          \
            wk, rot_i_d2_sub(one, rot_i_d2_mul(e, rot_i_d2_sub(half, rot_i_d2_mul(c38, e))))); \
        f = rot_i_d2_xorsign(f, d);                                                         \
        SX = rot_i_d2_add(SX, rot_i_d2_mul(f, x));                                          \
        SY = rot_i_d2_add(SY, rot_i_d2_mul(f, y));                                          \
        SZ = rot_i_d2_add(SZ, rot_i_d2_mul(f, z));                                          \
        SW = rot_i_d2_add(SW, rot_i_d2_mul(f, ww));                                         \
        rot_i_d2 g = rot_i_d2_sub(rot_i_d2_mul(d, d), rot_i_d2_mul(t2v, n2));               \
        if (weighted)                                                                       \
            g = rot_i_d2_select(rot_i_d2_gt(wk, zero), g, one);                             \
        mm = rot_i_d2_select(rot_i_d2_lt(g, mm), g, mm);                                    \
    } while (0)
    for (; k + 3 < end; k += 4) {
        QUAT_PAIR(k, sx, sy, sz, sw);
        QUAT_PAIR(k + 2, tx, ty, tz, tw);
    }
    for (; k + 1 < end; k += 2)
        QUAT_PAIR(k, sx, sy, sz, sw);
#undef QUAT_PAIR
    sx = rot_i_d2_add(sx, tx);
    sy = rot_i_d2_add(sy, ty);
    sz = rot_i_d2_add(sz, tz);
    sw = rot_i_d2_add(sw, tw);
    double m0 = rot_i_d2_lane0(mm), m1 = rot_i_d2_lane1(mm);
    double e0 = rot_i_d2_lane0(em), e1 = rot_i_d2_lane1(em);
    quat_block o = {rot_i_d2_lane0(sx) + rot_i_d2_lane1(sx),
                    rot_i_d2_lane0(sy) + rot_i_d2_lane1(sy),
                    rot_i_d2_lane0(sz) + rot_i_d2_lane1(sz),
                    rot_i_d2_lane0(sw) + rot_i_d2_lane1(sw),
                    m0 < m1 ? m0 : m1,
                    e0 > e1 ? e0 : e1};
    return o;
}

/* The block kernel of the dispatch target, then the odd last sample. */
static quat_block quat_block_unit(const rot_quat *q, const double *w, size_t b, size_t end,
                                  rot_quat r, rot_i_isa_t isa)
{
    quat_block o;
    switch (isa) {
    case ROT_I_ISA_AVX2:
#if ROT_I_BUILD_AVX2
        if (rot_i_quat_block_avx2(q, w, b, end, r, &o))
            break;
        /* not clean: the portable kernel decides (same sums) */
#endif
        /* fall through */
    case ROT_I_ISA_SSE2: /* the pair API is SSE2 in such a build */
    case ROT_I_ISA_SCALAR:
    case ROT_I_ISA_COUNT:
        o = w ? quat_block_lanes(q, w, b, end, r, 1) : quat_block_lanes(q, NULL, b, end, r, 0);
        break;
    }
    size_t k = b + ((end - b) & ~(size_t)1);
    if (k < end) {
        const double t2 = COS_FAST * COS_FAST;
        rot_quat a = q[k];
        double wk = rot_i_weight_at(w, k);
        double n2 = a.x * a.x + a.y * a.y + a.z * a.z + a.w * a.w;
        double d = a.x * r.x + a.y * r.y + a.z * r.z + a.w * r.w;
        double e = n2 - 1.0, ae = fabs(e);
        o.emax = ae > o.emax ? ae : o.emax;
        double f = copysign(wk * (1.0 - e * (0.5 - 0.375 * e)), d);
        o.x += f * a.x;
        o.y += f * a.y;
        o.z += f * a.z;
        o.w += f * a.w;
        double g = wk > 0.0 ? d * d - t2 * n2 : 1.0;
        o.margin = g < o.margin ? g : o.margin;
    }
    /* A NaN in the lanes does not reach em through the comparison: check
     * the sums (a NaN or Inf sample makes them non-finite). */
    if (!(isfinite(o.x) && isfinite(o.y) && isfinite(o.z) && isfinite(o.w)))
        o.emax = (double)INFINITY;
    return o;
}

static rot_status mean_quat(const rot_quat *q, const double *w, size_t n, rot_quat *out)
{
    /* Reference: the first sample of non-zero weight (one exists). */
    size_t r0 = 0;
    if (w)
        while (r0 < n && !(w[r0] > 0.0))
            r0++;
    rot_quat r;
    if (r0 == n || !rot_i_quat_normalize(q[r0], &r))
        return ROT_EDOM;

    /* One pass, block by block: align each sample to r, sum w q / |q|, and
     * check that every sample that counts is within pi/2 of r
     * (|q^ . r| > COS_FAST). Blocks of nearly unit samples take the
     * branch-free quat_block_unit; any other block is summed again with
     * the exact quat_acc_add, which also notes squared norms outside the
     * safe range (those go to the careful path). */
    rot_quat s = {0, 0, 0, 0};
    int fast_ok = 1, scale_ok = 1;
    const rot_i_isa_t isa = rot_i_isa();
    for (size_t b = 0; b < n; b += ROT_I_MEAN_BLOCK) {
        size_t end = n - b > ROT_I_MEAN_BLOCK ? b + ROT_I_MEAN_BLOCK : n;
        quat_block qb = quat_block_unit(q, w, b, end, r, isa);
        if (qb.emax <= 0x1p-20) {
            fast_ok &= qb.margin > 0.0;
        } else {
            /* some sample not nearly unit (or NaN): this block exactly */
            quat_acc a0 = {0, 0, 0, 0, 1.0, 1};
            for (size_t k = b; k < end; k++)
                quat_acc_add(&a0, q[k], rot_i_weight_at(w, k), r);
            qb.x = a0.x;
            qb.y = a0.y;
            qb.z = a0.z;
            qb.w = a0.w;
            fast_ok &= a0.cmin > COS_FAST;
            scale_ok &= a0.ok;
        }
        s.x += qb.x;
        s.y += qb.y;
        s.z += qb.z;
        s.w += qb.w;
    }
    /* Every sample within pi/2 of r (margin for rounding): the data are
     * pairwise less than pi apart, so these signs are the only consistent
     * ones, the same for any reference (Perron-Frobenius: also those of
     * Markley's eigenvector), and the sum is the QUAT mean. A NaN anywhere
     * (bad sample) makes the sum non-finite and takes the careful path,
     * which reports it. */
    if (fast_ok && scale_ok && rot_i_isfinite_quat(&s)) {
        rot_quat m;
        if (rot_i_quat_normalize(s, &m)) {
            *out = rot_i_quat_canonical(m);
            return ROT_OK;
        }
    }
    return mean_quat_eigen(q, w, n, out);
}

/* ---- SVD ----------------------------------------------------------------- */

static rot_status mean_svd(const rot_quat *q, const double *w, size_t n, rot_quat *out)
{
    double acc[9] = {0};
    for (size_t b = 0; b < n; b += ROT_I_MEAN_BLOCK) {
        size_t end = n - b > ROT_I_MEAN_BLOCK ? b + ROT_I_MEAN_BLOCK : n;
        double p[9] = {0};
        for (size_t k = b; k < end; k++) {
            rot_quat u;
            if (!rot_i_quat_normalize(q[k], &u))
                return ROT_EDOM;
            double wk = rot_i_weight_at(w, k);
            rot_mat3 r = rot_i_mat3_from_quat_unit(u);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    p[3 * i + j] += wk * r.m[i][j];
        }
        for (int i = 0; i < 9; i++)
            acc[i] += p[i];
    }
    rot_mat3 sm;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            sm.m[i][j] = acc[3 * i + j];
    rot_mat3 r;
    rot_status st = rot_i_procrustes(&sm, ROT_MEAN_DEGENERATE_TOL, &r);
    if (st != ROT_OK)
        return st;
    *out = rot_i_quat_canonical(rot_i_quat_from_rotation(&r));
    return ROT_OK;
}

/* ---- the kernels of the table ------------------------------------------ */

rot_status rot_i_mean_quat_kernel(const rot_quat *q, const double *w, size_t n,
                                  const rot_i_mean_params *p, rot_quat *out,
                                  rot_mean_info *info)
{
    (void)p;
    rot_status st = mean_quat(q, w, n, out);
    if (st == ROT_OK && info) {
        info->iterations = 0;
        info->final_step = 0.0;
    }
    return st;
}

rot_status rot_i_mean_svd_kernel(const rot_quat *q, const double *w, size_t n,
                                 const rot_i_mean_params *p, rot_quat *out,
                                 rot_mean_info *info)
{
    (void)p;
    rot_status st = mean_svd(q, w, n, out);
    if (st == ROT_OK && info) {
        info->iterations = 0;
        info->final_step = 0.0;
    }
    return st;
}
