/*
 * simd/smooth_svd_kernel.h -- the SVD window's power iteration for SV_W
 * windows at once, one window per lane (not installed; a template by
 * include, once per kernel file: src/smooth_window.c with the 2-lane
 * rot_i_d2 of simd/quat4.h, src/simd/smooth_svd_avx2.c with 4 AVX2 lanes).
 * The method, its bounds and the stopping rule are described at the SVD
 * part of src/smooth_window.c. Every lane does the same IEEE operations in
 * the same order (no fused multiply-add, contraction off), so a window's
 * result has the same bits whichever instantiation, lane and neighbours
 * it gets. Define first:
 *   SV            the lane vector type; SM its comparison mask type
 *   SV_W          the number of lanes
 *   SV_SPLAT(x) SV_ADD(a, b) SV_SUB SV_MUL SV_DIV SV_SQRT(a) SV_ABS(a)
 *   SV_XORSIGN(a, b)  a with its sign flipped where b's sign bit is set
 *   SV_LT(a, b) SV_LE SV_GT  masks; SV_AND(m, n); SV_ALL(m) 1 when all set
 *   SV_LANE(v, i) lane i of v as a double
 *   SV_LOADQ(q, stride, ox, oy, oz, ow)  the quaternions q[i stride],
 *                 i < SV_W, component by component into lanes ox .. ow
 *   SV_GROUP      the name of the group function to define
 */
#include "mean_kernels.h"

#define SVD_RHO_MAX 0.25
#define SVD_TAN2_STOP 0x1p-112
#define SVD_G_MARGIN 0x1p-48
#define SVD_MAX_STEPS 8
#define SVD_RULE_G 0.25

/* a quaternion of each of SV_W windows, component by component */
typedef struct svd_qv {
    SV x, y, z, w;
} svd_qv;

static inline SV svd_qv_dot(svd_qv a, svd_qv b) /* the order of rot_i_qdot */
{
    return SV_ADD(SV_ADD(SV_ADD(SV_MUL(a.x, b.x), SV_MUL(a.y, b.y)), SV_MUL(a.z, b.z)),
                  SV_MUL(a.w, b.w));
}

static inline rot_quat svd_qv_lane(svd_qv a, int i)
{
    return rot_i_quat(SV_LANE(a.x, i), SV_LANE(a.y, i), SV_LANE(a.z, i), SV_LANE(a.w, i));
}

/* A = sum_j (w_j / W) u_j u_j^T of the windows q + i stride (m samples,
 * the same weights w and iw = 1/W): entries 0..9 = A00 A01 A02 A03 A11
 * A12 A13 A22 A23 A33, as rot_i_markley_add (with the weight w_j iw). */
static inline void svd_build(const rot_quat *q, size_t stride, const double *w, size_t m,
                             double iw, SV a[10])
{
    for (int e = 0; e < 10; e++)
        a[e] = SV_SPLAT(0.0);
    for (size_t j = 0; j < m; j++) {
        svd_qv u;
        SV_LOADQ(q + j, stride, u.x, u.y, u.z, u.w);
        SV wj = SV_SPLAT((w ? w[j] : 1.0) * iw);
        SV x = SV_MUL(wj, u.x), y = SV_MUL(wj, u.y), z = SV_MUL(wj, u.z), ww = SV_MUL(wj, u.w);
        a[0] = SV_ADD(a[0], SV_MUL(x, u.x));
        a[1] = SV_ADD(a[1], SV_MUL(x, u.y));
        a[2] = SV_ADD(a[2], SV_MUL(x, u.z));
        a[3] = SV_ADD(a[3], SV_MUL(x, u.w));
        a[4] = SV_ADD(a[4], SV_MUL(y, u.y));
        a[5] = SV_ADD(a[5], SV_MUL(y, u.z));
        a[6] = SV_ADD(a[6], SV_MUL(y, u.w));
        a[7] = SV_ADD(a[7], SV_MUL(z, u.z));
        a[8] = SV_ADD(a[8], SV_MUL(z, u.w));
        a[9] = SV_ADD(a[9], SV_MUL(ww, u.w));
    }
}

/* one component of A x: ((A_c0 x0 + A_c1 x1) + A_c2 x2) + A_c3 x3 */
static inline SV svd_row(SV a0, SV a1, SV a2, SV a3, svd_qv x)
{
    return SV_ADD(SV_ADD(SV_ADD(SV_MUL(a0, x.x), SV_MUL(a1, x.y)), SV_MUL(a2, x.z)),
                  SV_MUL(a3, x.w));
}

static inline svd_qv svd_apply(const SV a[10], svd_qv x)
{
    svd_qv y = {svd_row(a[0], a[1], a[2], a[3], x), svd_row(a[1], a[4], a[5], a[6], x),
                svd_row(a[2], a[5], a[7], a[8], x), svd_row(a[3], a[6], a[8], a[9], x)};
    return y;
}

/* x = y / |y| (rot_i_quat_normalize's fast path, valid where |y|^2,
 * returned, is in its safe range: rot_i_sq_safe) */
static inline SV svd_normalize(svd_qv y, svd_qv *x)
{
    SV s = svd_qv_dot(y, y);
    SV inv = SV_DIV(SV_SPLAT(1.0), SV_SQRT(s));
    svd_qv r = {SV_MUL(y.x, inv), SV_MUL(y.y, inv), SV_MUL(y.z, inv), SV_MUL(y.w, inv)};
    *x = r;
    return s;
}

/* The steps a window's bound needs: the first k >= 1 with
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

/* The windows q + i stride, i < SV_W (the same weights w, m, centre and
 * iw = 1/W), each lane its own window's power iteration from its centre
 * sample x0: y = A x0, g = (tr - mu) + margin, the bounds on rho^8 and on
 * tan^2 t, then the steps x <- A^4 x / |A^4 x| its own bound needs (a lane
 * that needs fewer keeps its result of that step). Then 1 with the
 * canonical results in r[0 .. SV_W-1] and *rule = 1 when g <= rule_g (=
 * SVD_RULE_G w_min / W) for all (the window rule holds); 0 with nothing
 * written when a window is not gapped (rho > 1/4 or tr not finite), needs
 * more than SVD_MAX_STEPS steps, or a normalisation it needs leaves the
 * safe range. */
static inline int SV_GROUP(const rot_quat *q, size_t stride, const double *w, size_t m,
                           size_t centre, double iw, double rule_g, rot_quat *r, int *rule)
{
    SV a[10];
    svd_build(q, stride, w, m, iw, a);
    svd_qv x0, y, x;
    SV_LOADQ(q + centre, stride, x0.x, x0.y, x0.z, x0.w);
    SV tr = SV_ADD(SV_ADD(SV_ADD(a[0], a[4]), a[7]), a[9]);
    y = svd_apply(a, x0);
    SV mu = svd_qv_dot(x0, y);
    SV g = SV_ADD(SV_SUB(tr, mu), SV_MUL(SV_SPLAT(SVD_G_MARGIN), tr));
    /* gapped: rho <= g / (tr - g) <= 1/4, and tr finite (NaN fails) */
    SV lim = SV_MUL(SV_SPLAT(SVD_RHO_MAX / (1.0 + SVD_RHO_MAX)), tr);
    if (!SV_ALL(SV_AND(SV_LT(g, lim), SV_LT(SV_ABS(tr), SV_SPLAT(HUGE_VAL)))))
        return 0;
    SV one = SV_SPLAT(1.0);
    SV rho = SV_DIV(g, SV_SUB(tr, g));
    SV rho2 = SV_MUL(rho, rho), rho4 = SV_MUL(rho2, rho2), rho8 = SV_MUL(rho4, rho4);
    SV s2 = SV_DIV(g, SV_SUB(tr, SV_ADD(g, g))); /* >= sin^2 t, < 1/3 */
    SV tan2 = SV_DIV(s2, SV_SUB(one, s2));      /* >= tan^2 t, < 1/2 */
    y = svd_apply(a, y);
    y = svd_apply(a, y);
    y = svd_apply(a, y);
    SV s = svd_normalize(y, &x);
    if (SV_ALL(SV_LE(SV_MUL(tan2, rho8), SV_SPLAT(SVD_TAN2_STOP)))) {
        /* the common case: one step for all */
        if (!SV_ALL(SV_AND(SV_GT(s, SV_SPLAT(ROT_SAFE_SQ_MIN)), SV_LT(s, SV_SPLAT(ROT_SAFE_SQ_MAX)))))
            return 0;
        /* rot_i_quat_canonical: the factor +-1 of the canonical sign is
         * the sign of w (when w != 0) */
        int wnz = 1;
        for (int i = 0; i < SV_W; i++)
            wnz &= SV_LANE(x.w, i) != 0.0;
        if (wnz) {
            svd_qv c = {SV_XORSIGN(x.x, x.w), SV_XORSIGN(x.y, x.w), SV_XORSIGN(x.z, x.w),
                        SV_ABS(x.w)};
            for (int i = 0; i < SV_W; i++)
                r[i] = svd_qv_lane(c, i);
        } else {
            for (int i = 0; i < SV_W; i++)
                r[i] = rot_i_quat_canonical(svd_qv_lane(x, i));
        }
    } else {
        /* each lane its own number of steps */
        int ks[SV_W], kmax = 0;
        for (int i = 0; i < SV_W; i++) {
            ks[i] = svd_steps(SV_LANE(tan2, i), SV_LANE(rho8, i));
            kmax = ks[i] > kmax ? ks[i] : kmax;
        }
        if (kmax > SVD_MAX_STEPS)
            return 0;
        rot_quat res[SV_W];
        for (int i = 0; i < SV_W; i++)
            res[i] = rot_i_quat(0.0, 0.0, 0.0, 1.0);
        for (int k = 1;; k++) {
            for (int i = 0; i < SV_W; i++) {
                if (k <= ks[i] && !rot_i_sq_safe(SV_LANE(s, i)))
                    return 0;
                if (k == ks[i])
                    res[i] = svd_qv_lane(x, i);
            }
            if (k == kmax)
                break;
            y = svd_apply(a, x);
            y = svd_apply(a, y);
            y = svd_apply(a, y);
            y = svd_apply(a, y);
            s = svd_normalize(y, &x);
        }
        for (int i = 0; i < SV_W; i++)
            r[i] = rot_i_quat_canonical(res[i]);
    }
    *rule = SV_ALL(SV_LE(g, SV_SPLAT(rule_g)));
    return 1;
}
