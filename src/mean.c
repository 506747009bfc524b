/*
 * mean.c -- weighted means of rotations: the sign-aligned quaternion average
 * (Markley's eigenvector decides the signs where one pass cannot), the
 * chordal SVD mean, the geodesic L2 (Karcher) mean and the geodesic L1
 * median (Weiszfeld). The rules every method follows (weights, q vs -q,
 * degenerate input) are stated in rotkit.h, section "averaging and
 * smoothing"; the comments here say how the code meets them.
 */
#include "internal.h"
#include "options.h"

/* Sums over many samples are taken in blocks: the partial sum of a block is
 * added to the total, so the rounding error grows like (BLOCK + n/BLOCK)
 * eps instead of n eps, at no cost. */
#define MEAN_BLOCK 256


/* Rounding floor of the iterations: a step below this that no longer
 * decreases is the noise of the sums (a few eps times sqrt(n) times the
 * spread), not progress, and counts as converged. */
#define MEAN_STEP_FLOOR 1e-12

/* A MEDIAN estimate closer than this to a sample coincides with it: the
 * relative quaternion of a unit sample with itself has |Log| of a few eps. */
#define MEDIAN_AT_SAMPLE 1e-15
/* A MEDIAN estimate this close to a sample is moved onto it once, to test
 * whether that sample is the median (Vardi-Zhang test). */
#define MEDIAN_SNAP 1e-6
/* ... or closer than two steps; at most this many times per call. */
#define MEDIAN_MAX_SNAPS 16

/* cos(pi/4): |q . r| above it means q is within a rotation of pi/2 of r. */
#define COS_QUARTER_PI 0.70710678118654752440

static double weight_at(const double *w, size_t k)
{
    return w ? w[k] : 1.0;
}

static rot_quat quat_canonical(rot_quat q)
{
    return q.w < 0.0 ? rot_i_qneg(q) : q;
}

/* ---- 4x4 (and 3x3) symmetric eigenproblem by cyclic Jacobi ------------ */

/* Diagonalise the symmetric n x n (n <= 4) matrix a in place by cyclic
 * Jacobi rotations (Golub and Van Loan, Alg. 8.5.3): on return a[i][i] are
 * the eigenvalues and column i of v the matching unit eigenvector. The
 * sweeps stop when the off-diagonal part is below eps^2 of the whole, which
 * takes 3 to 6 sweeps for n = 4. */
static void jacobi_sym(int n, double a[4][4], double v[4][4])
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
                if (fabs(theta) > 1e150)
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
static rot_status markley_eigenvector(const rot_quat *q, const double *w, size_t n, rot_quat *e)
{
    double m[10] = {0};
    for (size_t b = 0; b < n; b += MEAN_BLOCK) {
        size_t end = n - b > MEAN_BLOCK ? b + MEAN_BLOCK : n;
        double p[10] = {0};
        for (size_t k = b; k < end; k++) {
            rot_quat u;
            if (!rot_i_quat_normalize(q[k], &u))
                return ROT_EDOM;
            double wk = weight_at(w, k);
            double x = wk * u.x, y = wk * u.y, z = wk * u.z, ww = wk * u.w;
            p[0] += x * u.x;
            p[1] += x * u.y;
            p[2] += x * u.z;
            p[3] += x * u.w;
            p[4] += y * u.y;
            p[5] += y * u.z;
            p[6] += y * u.w;
            p[7] += z * u.z;
            p[8] += z * u.w;
            p[9] += ww * u.w;
        }
        for (int i = 0; i < 10; i++)
            m[i] += p[i];
    }
    double a[4][4] = {{m[0], m[1], m[2], m[3]},
                      {m[1], m[4], m[5], m[6]},
                      {m[2], m[5], m[7], m[8]},
                      {m[3], m[6], m[8], m[9]}};
    double v[4][4];
    jacobi_sym(4, a, v);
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

/* ---- QUAT ---------------------------------------------------------------- */

/* The careful QUAT path: signs from Markley's eigenvector e, then the
 * aligned sum. Handles every scale of input (each sample normalised with
 * rescaling) and refuses bad samples. */
static rot_status mean_quat_eigen(const rot_quat *q, const double *w, size_t n, rot_quat *out)
{
    rot_quat e;
    rot_status st = markley_eigenvector(q, w, n, &e);
    if (st != ROT_OK)
        return st;
    rot_quat s = {0, 0, 0, 0};
    for (size_t b = 0; b < n; b += MEAN_BLOCK) {
        size_t end = n - b > MEAN_BLOCK ? b + MEAN_BLOCK : n;
        rot_quat p = {0, 0, 0, 0};
        for (size_t k = b; k < end; k++) {
            rot_quat u;
            if (!rot_i_quat_normalize(q[k], &u))
                return ROT_EDOM;
            double wk = weight_at(w, k);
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
    *out = quat_canonical(m);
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
        acc->ok &= (n2 > 1e-290) & (n2 < 1e290);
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
 * series whatever |q| (the largest | |q|^2 - 1 | goes to *emax; a block
 * where it exceeds 2^-20 is summed again with quat_acc_add), and instead of
 * min |q^ . r| the margin min (q.r)^2 - T^2 |q|^2, T = COS_FAST, which is
 * > 0 exactly when every |q^ . r| > T. Two interleaved accumulator sets
 * keep the additions from forming one dependency chain. A NaN or Inf
 * sample makes the sum non-finite either way. */
#define COS_FAST (COS_QUARTER_PI + 1e-12)

typedef struct quat_block {
    double x, y, z, w, margin, emax;
} quat_block;

#if (defined(__GNUC__) || defined(__clang__)) && !defined(ROTKIT_NO_VECTOR_EXT)
/* Two samples at a time in the lanes of a 2-double vector (GCC/Clang
 * vector extensions; SSE2 or NEON registers): the same operations as the
 * scalar loop below, lane by lane, so the same results up to the order of
 * the final additions. */
typedef double quat_v2d __attribute__((vector_size(16)));
typedef long long quat_v2i __attribute__((vector_size(16)));

static quat_v2d v2_select(quat_v2i mask, quat_v2d a, quat_v2d b)
{
    return (quat_v2d)(((quat_v2i)a & mask) | ((quat_v2i)b & ~mask));
}

/* weighted is a constant at each call, so each loop is compiled without
 * the tests of the other. */
static inline quat_block quat_block_lanes(const rot_quat *q, const double *w, size_t b,
                                          size_t end, rot_quat r, int weighted)
{
    const double t2 = COS_FAST * COS_FAST;
    const quat_v2i sign = {(long long)(-0x7fffffffffffffffLL - 1), (long long)(-0x7fffffffffffffffLL - 1)};
    const quat_v2d one = {1.0, 1.0};
    quat_v2d sx = {0, 0}, sy = {0, 0}, sz = {0, 0}, sw = {0, 0}, mm = one, em = {0, 0};
    size_t k = b;
    for (; k + 1 < end; k += 2) {
        quat_v2d x = {q[k].x, q[k + 1].x}, y = {q[k].y, q[k + 1].y};
        quat_v2d z = {q[k].z, q[k + 1].z}, ww = {q[k].w, q[k + 1].w};
        quat_v2d wk = one;
        if (weighted) {
            quat_v2d t = {w[k], w[k + 1]};
            wk = t;
        }
        quat_v2d n2 = x * x + y * y + z * z + ww * ww;
        quat_v2d d = x * r.x + y * r.y + z * r.z + ww * r.w;
        quat_v2d e = n2 - 1.0;
        quat_v2d ae = (quat_v2d)((quat_v2i)e & ~sign);
        em = v2_select(ae > em, ae, em);
        quat_v2d f = wk * (1.0 - e * (0.5 - 0.375 * e));
        f = (quat_v2d)((quat_v2i)f ^ ((quat_v2i)d & sign)); /* copysign(f, d), f >= 0 */
        sx += f * x;
        sy += f * y;
        sz += f * z;
        sw += f * ww;
        quat_v2d g = d * d - t2 * n2;
        if (weighted)
            g = v2_select(wk > 0.0, g, one);
        mm = v2_select(g < mm, g, mm);
    }
    quat_block o = {sx[0] + sx[1], sy[0] + sy[1], sz[0] + sz[1], sw[0] + sw[1],
                    mm[0] < mm[1] ? mm[0] : mm[1], em[0] > em[1] ? em[0] : em[1]};
    if (k < end) {
        rot_quat a = q[k];
        double wk = weight_at(w, k);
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

static quat_block quat_block_unit(const rot_quat *q, const double *w, size_t b, size_t end,
                                  rot_quat r)
{
    return w ? quat_block_lanes(q, w, b, end, r, 1) : quat_block_lanes(q, NULL, b, end, r, 0);
}
#else
static quat_block quat_block_unit(const rot_quat *q, const double *w, size_t b, size_t end,
                                  rot_quat r)
{
    const double t2 = COS_FAST * COS_FAST;
    double x0 = 0, y0 = 0, z0 = 0, w0 = 0, x1 = 0, y1 = 0, z1 = 0, w1 = 0;
    double m0 = 1.0, m1 = 1.0, e0 = 0.0, e1 = 0.0;
    size_t k = b;
#define QUAT_BLOCK_STEP(A, WK, X, Y, Z, W, M, E)                                     \
    do {                                                                              \
        rot_quat a_ = (A);                                                            \
        double wk_ = (WK);                                                            \
        double n2_ = a_.x * a_.x + a_.y * a_.y + a_.z * a_.z + a_.w * a_.w;           \
        double d_ = a_.x * r.x + a_.y * r.y + a_.z * r.z + a_.w * r.w;                \
        double e_ = n2_ - 1.0, ae_ = fabs(e_);                                        \
        E = ae_ > E ? ae_ : E;                                                        \
        double f_ = copysign(wk_ * (1.0 - e_ * (0.5 - 0.375 * e_)), d_);              \
        X += f_ * a_.x;                                                               \
        Y += f_ * a_.y;                                                               \
        Z += f_ * a_.z;                                                               \
        W += f_ * a_.w;                                                               \
        double g_ = wk_ > 0.0 ? d_ * d_ - t2 * n2_ : 1.0;                             \
        M = g_ < M ? g_ : M;                                                          \
    } while (0)
    if (!w) {
        for (; k + 1 < end; k += 2) {
            QUAT_BLOCK_STEP(q[k], 1.0, x0, y0, z0, w0, m0, e0);
            QUAT_BLOCK_STEP(q[k + 1], 1.0, x1, y1, z1, w1, m1, e1);
        }
        if (k < end)
            QUAT_BLOCK_STEP(q[k], 1.0, x0, y0, z0, w0, m0, e0);
    } else {
        for (; k + 1 < end; k += 2) {
            QUAT_BLOCK_STEP(q[k], w[k], x0, y0, z0, w0, m0, e0);
            QUAT_BLOCK_STEP(q[k + 1], w[k + 1], x1, y1, z1, w1, m1, e1);
        }
        if (k < end)
            QUAT_BLOCK_STEP(q[k], w[k], x0, y0, z0, w0, m0, e0);
    }
#undef QUAT_BLOCK_STEP
    quat_block o = {x0 + x1, y0 + y1, z0 + z1, w0 + w1, m0 < m1 ? m0 : m1, e0 > e1 ? e0 : e1};
    return o;
}
#endif

rot_status rot_i_mean_quat(const rot_quat *q, const double *w, size_t n, rot_quat *out)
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
    for (size_t b = 0; b < n; b += MEAN_BLOCK) {
        size_t end = n - b > MEAN_BLOCK ? b + MEAN_BLOCK : n;
        quat_block qb = quat_block_unit(q, w, b, end, r);
        if (qb.emax <= 0x1p-20) {
            fast_ok &= qb.margin > 0.0;
        } else {
            /* some sample not nearly unit (or NaN): this block exactly */
            quat_acc a0 = {0, 0, 0, 0, 1.0, 1};
            for (size_t k = b; k < end; k++)
                quat_acc_add(&a0, q[k], weight_at(w, k), r);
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
            *out = quat_canonical(m);
            return ROT_OK;
        }
    }
    return mean_quat_eigen(q, w, n, out);
}

/* ---- SVD ----------------------------------------------------------------- */

rot_status rot_i_mean_svd(const rot_quat *q, const double *w, size_t n, rot_quat *out)
{
    double acc[9] = {0};
    for (size_t b = 0; b < n; b += MEAN_BLOCK) {
        size_t end = n - b > MEAN_BLOCK ? b + MEAN_BLOCK : n;
        double p[9] = {0};
        for (size_t k = b; k < end; k++) {
            rot_quat u;
            if (!rot_i_quat_normalize(q[k], &u))
                return ROT_EDOM;
            double wk = weight_at(w, k);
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
    *out = rot_i_quat_from_rotation(&r);
    return ROT_OK;
}

/* ---- KARCHER ------------------------------------------------------------- */

/* Log of p (of any sign; |p| about 1) for the iteration loops, and |Log|^2
 * in *t2. For small angles, r = |vec p| / |w| <= 0.05 (below 0.1 rad),
 * theta / |vec p| = (2/|w|) atan(r)/r by its series to r^10 (the omitted
 * terms are below r^12/13 < 2e-17 relative): no atan, no sqrt. Elsewhere
 * rot_i_quat_log. */
static inline rot_vec3 log_fast(rot_quat p, double *t2)
{
    double vv = p.x * p.x + p.y * p.y + p.z * p.z, ww = p.w * p.w;
    double n2 = vv + ww;
    if (n2 > 0.5 && n2 < 2.0 && vv <= 0.0025 * ww) {
        double iw = 1.0 / p.w;
        double r2 = vv * (iw * iw);
        double s = 1.0 - r2 * (1.0 / 3.0 -
                               r2 * (1.0 / 5.0 - r2 * (1.0 / 7.0 - r2 * (1.0 / 9.0 - r2 / 11.0))));
        double f = 2.0 * s * iw; /* the sign of w flips p to w > 0 */
        *t2 = vv * f * f;
        return rot_i_vec3(p.x * f, p.y * f, p.z * f);
    }
    rot_vec3 v = rot_i_quat_log(p);
    *t2 = v.x * v.x + v.y * v.y + v.z * v.z;
    return v;
}

/* The stopping rule of KARCHER and MEDIAN. step = |delta| of this
 * iteration, prev that of the previous one (infinity at the first). With
 * the observed contraction rho = step / prev, the distance still to go
 * after this step is about step rho / (1 - rho); converged when both step
 * and that are <= tol. A step that does not shrink any more while below
 * MEAN_STEP_FLOOR is rounding noise: converged too. */
static int stop_rule(double step, double prev, double tol)
{
    if (!(step > 0.0))
        return 1;
    double rho = step / prev;
    if (rho >= 1.0)
        return step <= MEAN_STEP_FLOOR;
    return step <= tol && step * rho <= tol * (1.0 - rho);
}

/* Exp of a small rotation vector: for half angles x = |delta|/2 <= 0.05,
 * cos x and sin(x)/x by their series to x^8 (omitted terms below
 * x^10/3628800 < 3e-20); rot_i_quat_exp otherwise. The iterations end with
 * steps far below that. */
static inline rot_quat exp_fast(rot_vec3 d)
{
    double t2 = d.x * d.x + d.y * d.y + d.z * d.z;
    if (t2 <= 0.01) {
        double x2 = 0.25 * t2;
        double c = 1.0 - x2 * (1.0 / 2.0 - x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0 - x2 / 40320.0)));
        double sc = 1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0 - x2 / 362880.0)));
        double k = 0.5 * sc; /* sin(x)/(2x): the factor of delta */
        return rot_i_quat(d.x * k, d.y * k, d.z * k, c);
    }
    return rot_i_quat_exp(d);
}

/* m Exp(delta), renormalised. */
static inline rot_quat quat_step(rot_quat m, rot_vec3 delta)
{
    rot_quat r = rot_i_qmul(m, exp_fast(delta));
    rot_quat u;
    if (!rot_i_quat_normalize_near_unit(r, &u))
        return m;
    return u;
}

rot_status rot_i_mean_karcher(const rot_quat *q, const double *w, size_t n, double wsum,
                              rot_quat start, double tol, int max_iter, rot_quat *out,
                              rot_mean_info *info)
{
    rot_quat m = start;
    double step = 0.0, prev = (double)INFINITY, tmax = 0.0;
    int it = 0, converged = 0;
    double inv_w = 1.0 / wsum;
    while (it < max_iter) {
        rot_quat mc = rot_i_qconj(m);
        rot_vec3 g = {0, 0, 0};
        tmax = 0.0;
        for (size_t b = 0; b < n; b += MEAN_BLOCK) {
            size_t end = n - b > MEAN_BLOCK ? b + MEAN_BLOCK : n;
            rot_vec3 p = {0, 0, 0};
            double bmax = 0.0;
            for (size_t k = b; k < end; k++) {
                double wk = weight_at(w, k);
                if (wk == 0.0)
                    continue;
                double t2;
                rot_vec3 v = log_fast(rot_i_qmul(mc, q[k]), &t2);
                p.x += wk * v.x;
                p.y += wk * v.y;
                p.z += wk * v.z;
                bmax = t2 > bmax ? t2 : bmax;
            }
            g = rot_i_add(g, p);
            tmax = bmax > tmax ? bmax : tmax;
        }
        tmax = sqrt(tmax);
        /* Riemannian gradient step (Manton 2004): delta = mean of the logs. */
        rot_vec3 delta = rot_i_scale(g, inv_w);
        step = rot_i_norm3(delta);
        m = quat_step(m, delta);
        it++;
        if (stop_rule(step, prev, tol)) {
            converged = 1;
            break;
        }
        prev = step;
    }
    if (info) {
        info->iterations = it;
        info->final_step = step;
    }
    /* Ball rule: tmax was measured at the estimate before the last step, so
     * the distances from the final estimate are at most tmax + step. */
    if (!(tmax + step < 0.5 * ROT_PI - ROT_MEAN_DEGENERATE_TOL))
        return ROT_EDEGENERATE;
    *out = quat_canonical(m);
    return converged ? ROT_OK : ROT_ENOCONV;
}

/* ---- MEDIAN -------------------------------------------------------------- */

typedef struct median_pass {
    rot_vec3 num;    /* sum over samples away from m of (w/t) v: the
                        negative gradient of the cost */
    double den;      /* sum of w/t */
    double cost;     /* sum w t */
    double w_at;     /* weight of the samples at m (t <= MEDIAN_AT_SAMPLE) */
    double w_in;     /* weight within pi/2 - tol of m */
    size_t nearest;  /* index of the nearest sample of non-zero weight */
    double t_near;
} median_pass;

/* (t/2) cot(t/2): its series 1 - t^2/12 - t^4/720 - t^6/30240 - t^8/1209600
 * below t = 0.5 (omitted terms < 3e-11: it only shapes the Newton steps,
 * not the fixed point), the closed form above. */
static double half_cot_factor(double t)
{
    if (t < 0.5) {
        double t2 = t * t;
        return 1.0 - t2 * (1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 / 1209600.0)));
    }
    return 0.5 * t / tan(0.5 * t);
}

/* One pass of the Weiszfeld iteration at m, with the Hessian of the cost at
 * m restricted to the samples away from m,
 * H = sum w_k (1/2) cot(t_k/2) (I - u_k u_k^T), u_k = v_k/t_k (the Hessian of
 * the distance on SO(3), of sectional curvature 1/4 in the angle metric),
 * in hess[0..2][0..2]. */
static void median_eval(const rot_quat *q, const double *w, size_t n, rot_quat m,
                        median_pass *mp, double hess[4][4])
{
    rot_quat mc = rot_i_qconj(m);
    median_pass r = {{0, 0, 0}, 0.0, 0.0, 0.0, 0.0, 0, (double)INFINITY};
    double h6[6] = {0};
    for (size_t k = 0; k < n; k++) {
        double wk = weight_at(w, k);
        if (wk == 0.0)
            continue;
        double t2;
        rot_vec3 v = log_fast(rot_i_qmul(mc, q[k]), &t2);
        double t = sqrt(t2);
        if (t < r.t_near) {
            r.t_near = t;
            r.nearest = k;
        }
        r.cost += wk * t;
        if (t < 0.5 * ROT_PI - ROT_MEAN_DEGENERATE_TOL)
            r.w_in += wk;
        if (t <= MEDIAN_AT_SAMPLE) {
            r.w_at += wk;
            continue;
        }
        double f = wk / t;
        r.num = rot_i_add(r.num, rot_i_scale(v, f));
        r.den += f;
        double g = f * half_cot_factor(t);
        rot_vec3 u = rot_i_scale(v, 1.0 / t);
        h6[0] += g * (1.0 - u.x * u.x);
        h6[1] -= g * u.x * u.y;
        h6[2] -= g * u.x * u.z;
        h6[3] += g * (1.0 - u.y * u.y);
        h6[4] -= g * u.y * u.z;
        h6[5] += g * (1.0 - u.z * u.z);
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            hess[i][j] = 0.0;
    hess[0][0] = h6[0];
    hess[0][1] = hess[1][0] = h6[1];
    hess[0][2] = hess[2][0] = h6[2];
    hess[1][1] = h6[3];
    hess[1][2] = hess[2][1] = h6[4];
    hess[2][2] = h6[5];
    *mp = r;
}

/* Solve H x = b for the symmetric 3x3 H by Cramer's rule; 0 if H is not
 * safely positive definite (det <= 1e-12 (trace/3)^3). */
static int solve_sym3(double h[4][4], rot_vec3 b, rot_vec3 *x)
{
    double c00 = h[1][1] * h[2][2] - h[1][2] * h[2][1];
    double c01 = h[1][2] * h[2][0] - h[1][0] * h[2][2];
    double c02 = h[1][0] * h[2][1] - h[1][1] * h[2][0];
    double det = h[0][0] * c00 + h[0][1] * c01 + h[0][2] * c02;
    double tr = (h[0][0] + h[1][1] + h[2][2]) / 3.0;
    if (!(tr > 0.0) || !(det > 1e-12 * tr * tr * tr) || !isfinite(det))
        return 0;
    double c11 = h[0][0] * h[2][2] - h[0][2] * h[2][0];
    double c12 = h[0][1] * h[2][0] - h[0][0] * h[2][1];
    double c22 = h[0][0] * h[1][1] - h[0][1] * h[1][0];
    double id = 1.0 / det;
    *x = rot_i_vec3((c00 * b.x + c01 * b.y + c02 * b.z) * id,
                    (c01 * b.x + c11 * b.y + c12 * b.z) * id,
                    (c02 * b.x + c12 * b.y + c22 * b.z) * id);
    return 1;
}

/* MEDIAN: Weiszfeld steps (Hartley, Aftab, Trumpf 2011) with the Vardi-Zhang
 * step at a sample, accelerated three ways, none of which changes the fixed
 * point: (1) a safeguarded Newton step delta = H^-1 num, kept only if the
 * cost went down (else back to the Weiszfeld step from the same point);
 * (2) where Newton is not available (H singular), Aitken's extrapolation of
 * steady linear steps; (3) moving onto a sample the iteration approaches,
 * so that the exact Vardi-Zhang test decides whether it is the median. */
static rot_status mean_median(const rot_quat *q, const double *w, size_t n, double wsum,
                              rot_quat start, double tol, int max_iter, rot_quat *out,
                              rot_mean_info *info)
{
    rot_quat m = start, m_prev = start;
    double step = 0.0, prev = (double)INFINITY, prev_rho = 0.0, cost_prev = 0.0;
    rot_vec3 prev_delta = {0, 0, 0}, weisz_prev = {0, 0, 0};
    int it = 0, converged = 0, on_sample = 0, tried_newton = 0, newton_off = 0;
    size_t snapped = (size_t)-1, at = 0, near_prev = 0;
    int snaps = 0, slow = 0;
    median_pass mp;
    double h[4][4];
    while (it < max_iter) {
        median_eval(q, w, n, m, &mp, h);
        if (tried_newton && !(mp.cost <= cost_prev)) {
            /* The Newton step went uphill (a kink of the cost: the median
             * may be a sample). Test the nearest sample if not done yet,
             * else take the Weiszfeld step from the previous point. */
            tried_newton = 0;
            newton_off = 4;
            prev = (double)INFINITY;
            it++;
            rot_quat u;
            if (near_prev != snapped && snaps < MEDIAN_MAX_SNAPS &&
                rot_i_quat_normalize(q[near_prev], &u)) {
                snapped = near_prev;
                snaps++;
                m = u;
                continue;
            }
            m = quat_step(m_prev, weisz_prev);
            continue;
        }
        tried_newton = 0;
        rot_vec3 delta = {0, 0, 0};
        if (mp.w_at > 0.0) {
            /* At a sample: Vardi and Zhang (2000). The others pull with the
             * resultant r; if it does not beat the weight here, this sample
             * is the median. */
            double rn = rot_i_norm3(mp.num);
            if (rn <= mp.w_at) {
                on_sample = 1;
                at = mp.nearest;
                step = 0.0;
                converged = 1;
                break;
            }
            delta = rot_i_scale(mp.num, (1.0 - mp.w_at / rn) / mp.den);
        } else {
            delta = rot_i_scale(mp.num, 1.0 / mp.den);
        }
        step = rot_i_norm3(delta);
        it++;
        if (stop_rule(step, prev, tol)) {
            m = quat_step(m, delta);
            converged = 1;
            break;
        }
        /* Aitken: when the last steps point the same way and shrink by a
         * steady ratio rho, the rest of the geometric series is about
         * step rho / (1 - rho). */
        double rho = step / prev;
        double reach = step;
        int steady = it >= 3 && rho > 0.3 && rho < 0.999 && fabs(rho - prev_rho) < 0.1 &&
                     rot_i_dot3(delta, prev_delta) > 0.99 * step * prev;
        if (steady)
            reach = step / (1.0 - rho);
        prev_rho = rho;
        prev_delta = delta;
        prev = step;
        slow = rho > 0.9 ? slow + 1 : (rho > 0.0 ? 0 : slow);
        if ((mp.t_near <= fmax(MEDIAN_SNAP, 2.0 * reach) || slow >= 8) &&
            mp.t_near > MEDIAN_AT_SAMPLE && mp.nearest != snapped && snaps < MEDIAN_MAX_SNAPS) {
            /* Near a sample, heading for it, or crawling (8 steps each
             * above 0.9 of the last: typical of a median at a data point
             * whose pull nearly balances, which Weiszfeld approaches only
             * sublinearly): move onto the nearest sample and let the next
             * pass test it exactly. */
            snapped = mp.nearest;
            snaps++;
            slow = 0;
            prev = (double)INFINITY;
            rot_quat u;
            if (rot_i_quat_normalize(q[snapped], &u)) {
                m = u;
                continue;
            }
        }
        rot_vec3 dn;
        if (mp.w_at == 0.0 && newton_off == 0 && solve_sym3(h, mp.num, &dn)) {
            double nn = rot_i_norm3(dn);
            if (nn > 0.25)
                dn = rot_i_scale(dn, 0.25 / nn); /* trust region */
            m_prev = m;
            cost_prev = mp.cost;
            weisz_prev = delta;
            near_prev = mp.nearest;
            tried_newton = 1;
            m = quat_step(m, dn);
            continue;
        }
        if (newton_off > 0)
            newton_off--;
        if (steady) {
            delta = rot_i_scale(delta, reach / step);
            prev = (double)INFINITY; /* the next ratio starts afresh */
            prev_rho = 0.0;
        }
        m = quat_step(m, delta);
    }
    if (info) {
        info->iterations = it;
        info->final_step = step;
    }
    if (on_sample) {
        rot_quat u;
        if (!rot_i_quat_normalize(q[at], &u))
            return ROT_EDOM;
        /* Majority rule at the sample (mp was evaluated there). */
        if (!(mp.w_in > 0.5 * wsum))
            return ROT_EDEGENERATE;
        *out = quat_canonical(u);
        return ROT_OK;
    }
    /* Degeneracy rules at the final estimate. */
    double v[4][4];
    median_eval(q, w, n, m, &mp, h);
    if (!(mp.w_in > 0.5 * wsum))
        return ROT_EDEGENERATE;
    if (mp.w_at == 0.0) {
        jacobi_sym(3, h, v);
        double lmin = fmin(h[0][0], fmin(h[1][1], h[2][2]));
        double lmax = fmax(h[0][0], fmax(h[1][1], h[2][2]));
        if (!(lmin > ROT_MEAN_DEGENERATE_TOL * lmax))
            return ROT_EDEGENERATE;
    }
    *out = quat_canonical(m);
    return converged ? ROT_OK : ROT_ENOCONV;
}

/* ---- public entry points -------------------------------------------------- */

static const rot_mean_options mean_defaults = ROT_MEAN_OPTIONS_INIT;
static const size_t mean_options_sizes[] = {0, sizeof(rot_mean_options)};
static const rot_i_options_layout mean_options_layout = {&mean_defaults, mean_options_sizes,
                                                         ROT_MEAN_OPTIONS_VERSION};

rot_status rot_mean_options_init(rot_mean_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &mean_options_layout);
}

rot_status rot_mean(rot_mean_method method, const rot_quat *q, const double *weights, size_t n,
                    rot_quat *out)
{
    return rot_mean_ex(method, q, weights, n, NULL, out, NULL);
}

rot_status rot_mean_ex(rot_mean_method method, const rot_quat *q, const double *weights,
                       size_t n, const rot_mean_options *opt, rot_quat *out,
                       rot_mean_info *info)
{
    if (!q || !out || n == 0 || !rot_i_size_ok(n, sizeof(rot_quat)))
        return ROT_EINVAL;
    int mi = (int)method;
    if (mi < 0 || mi >= ROT_MEAN_METHOD_COUNT)
        return ROT_EINVAL;
    rot_mean_options o;
    rot_status ost = rot_i_options_read(opt, &o, &mean_options_layout);
    if (ost != ROT_OK)
        return ost;
    if (!(o.tolerance > 0.0) || !isfinite(o.tolerance) || o.max_iterations < 1)
        return ROT_EINVAL;
    double tol = o.tolerance;
    int max_iter = o.max_iterations;
    const rot_quat *initial = o.initial;

    /* Weights: finite, >= 0, not all zero. Count the samples that take
     * part. */
    double wsum = 0.0, wmax = 0.0;
    size_t active = 0, last = 0;
    if (weights) {
        for (size_t k = 0; k < n; k++) {
            double wk = weights[k];
            if (!(wk >= 0.0) || !isfinite(wk))
                return ROT_EDOM;
            if (wk > 0.0) {
                active++;
                last = k;
            }
            wmax = wk > wmax ? wk : wmax;
            wsum += wk;
        }
        if (!(wmax > 0.0))
            return ROT_EDOM;
    } else {
        wsum = (double)n;
        active = n;
        last = 0;
    }

    rot_quat start = {0, 0, 0, 1};
    if (initial && (mi == ROT_MEAN_KARCHER || mi == ROT_MEAN_MEDIAN)) {
        if (!rot_i_quat_normalize(*initial, &start))
            return ROT_EDOM;
    }

    if (mi != ROT_MEAN_QUAT || active == 1) {
        /* Every sample must be a rotation, even those of weight 0. (QUAT
         * finds bad samples inside its single pass.) */
        for (size_t k = 0; k < n; k++) {
            rot_quat u;
            if (!rot_i_quat_normalize(q[k], &u))
                return ROT_EDOM;
        }
    }
    if (active == 1) {
        /* One sample that counts: it is the mean for every method. */
        rot_quat u = {0, 0, 0, 1};
        (void)rot_i_quat_normalize(q[last], &u);
        if (info) {
            info->iterations = 0;
            info->final_step = 0.0;
        }
        *out = quat_canonical(u);
        return ROT_OK;
    }

    /* Weights far from 1: a scaled copy (see rot_i_weights_scale). */
    double *scaled = NULL;
    if (weights && rot_i_weights_need_scaling(wmax)) {
        scaled = malloc(n * sizeof *scaled);
        if (!scaled)
            return ROT_ENOMEM;
        rot_i_weights_scale(weights, n, wmax, scaled);
        weights = scaled;
        wsum = 0.0;
        for (size_t k = 0; k < n; k++)
            wsum += scaled[k];
    }

    rot_quat r;
    rot_status st;
    switch (mi) {
    case ROT_MEAN_QUAT:
        st = rot_i_mean_quat(q, weights, n, &r);
        if (st == ROT_OK && info) {
            info->iterations = 0;
            info->final_step = 0.0;
        }
        break;
    case ROT_MEAN_SVD:
        st = rot_i_mean_svd(q, weights, n, &r);
        if (st == ROT_OK && info) {
            info->iterations = 0;
            info->final_step = 0.0;
        }
        break;
    case ROT_MEAN_KARCHER:
        st = initial ? ROT_OK : rot_i_mean_quat(q, weights, n, &start);
        if (st == ROT_OK) {
            st = rot_i_mean_karcher(q, weights, n, wsum, start, tol, max_iter, &r, info);
        } else if (info) {
            info->iterations = 0;
            info->final_step = 0.0;
        }
        break;
    default: /* ROT_MEAN_MEDIAN */
        st = initial ? ROT_OK : markley_eigenvector(q, weights, n, &start);
        if (st == ROT_OK) {
            st = mean_median(q, weights, n, wsum, start, tol, max_iter, &r, info);
        } else if (info) {
            info->iterations = 0;
            info->final_step = 0.0;
        }
        break;
    }
    free(scaled);
    if (st == ROT_OK || st == ROT_ENOCONV)
        *out = r;
    return st;
}
