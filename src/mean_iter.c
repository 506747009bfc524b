/*
 * mean_iter.c -- the iterative means: the geodesic L2 (Karcher) mean and the
 * geodesic L1 median (Weiszfeld). The rules every method follows are
 * stated in rotkit.h, section "averaging and smoothing".
 */
#include "mean_kernels.h"
#include "simd/karcher_lanes.h"
#include "simd/mean_lanes.h"
#include "simd/quat4.h"
#include "so3_coefs.h"

/* Rounding floor of the iterations: a step below this that no longer
 * decreases is the noise of the sums (a few eps times sqrt(n) times the
 * spread), not progress, and counts as converged. */
#define MEAN_STEP_FLOOR ROT_I_MEAN_STEP_FLOOR

/* A MEDIAN estimate closer than this to a sample coincides with it: the
 * relative quaternion of a unit sample with itself has |Log| of a few eps. */
#define MEDIAN_AT_SAMPLE 1e-15
/* A MEDIAN estimate this close to a sample is moved onto it once, to test
 * whether that sample is the median (Vardi-Zhang test). */
#define MEDIAN_SNAP 1e-6
/* ... or closer than two steps; at most this many times per call. */
#define MEDIAN_MAX_SNAPS 16

/* ---- KARCHER ------------------------------------------------------------- */

/* Log of p (of any sign and scale) for the iteration loops: numerics.h's
 * one Log, and |Log|^2 in *t2. At exactly a half turn (p.w == 0) phi and
 * -phi are both logs and rot_i_quat_log follows the sign of p; the
 * canonical sign makes the choice one of the rotation, so that a sample
 * exactly pi from the estimate pulls the same way whichever sign it (or
 * the estimate) has: the iterations stay sign-invariant step by step. */
static inline rot_vec3 log_t2(rot_quat p, double *t2)
{
    if (p.w == 0.0)
        p = rot_i_quat_canonical(p);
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

/* Log of p and |Log|^2 for the KARCHER passes: the rational Log
 * (numerics.h: no libm call, no branch) within its range (rotation angle
 * <= pi/2, |p|^2 in (1/2, 2): every sample of a window or set that passes
 * the ball rule, once the estimate is near), else log_t2. */
static inline rot_vec3 karcher_log(rot_quat p, double *t2)
{
    double vv = p.x * p.x + p.y * p.y + p.z * p.z, ww = p.w * p.w;
    if (rot_i_quat_log_rat_ok(vv, ww))
        return rot_i_quat_log_rat(p, t2);
    return log_t2(p, t2);
}

/* p += sum over k in [b, end) of w_k Log(mc q_k), *bmax = max |Log|^2 over
 * the samples of non-zero weight. Two samples at a time in lanes; a pair
 * with a sample outside the rational's range takes karcher_log for both.
 * Four partial sums (simd/mean_lanes.h: sample b + j in chain j % 4, a last
 * pair in chains 0 and 1, added (c0 + c2) + (c1 + c3)): the pairs
 * alternate between two sets of lanes. The AVX2 kernel gives the same
 * bits. */
static void karcher_block(const rot_quat *q, const double *w, size_t b, size_t end,
                          rot_quat mc, rot_vec3 *out, double *bmax_out)
{
    switch (rot_i_isa()) {
    case ROT_I_ISA_AVX2:
#if ROT_I_BUILD_AVX2
        /* four at a time, the same bits (simd/mean_lanes.h) */
        rot_i_karcher_block_avx2(q, w, b, end, mc, karcher_log, out, bmax_out);
        return;
#endif
    case ROT_I_ISA_SSE2:
    case ROT_I_ISA_SCALAR:
    case ROT_I_ISA_COUNT:
        break;
    }
    rot_i_d2 ax = rot_i_d2_splat(mc.x), ay = rot_i_d2_splat(mc.y);
    rot_i_d2 az = rot_i_d2_splat(mc.z), aw = rot_i_d2_splat(mc.w);
    rot_i_d2 sx = rot_i_d2_splat(0.0), sy = sx, sz = sx, tm = sx;
    rot_i_d2 tx = sx, ty = sx, tz = sx; /* the second set: chains 2, 3 */
    const rot_i_d2 zero = sx;
    size_t k = b;
    for (; k + 2 <= end; k += 2) {
        rot_i_d2 bx, by, bz, bw;
        rot_i_q4_transpose2(rot_i_q4_load(&q[k]), rot_i_q4_load(&q[k + 1]), &bx, &by, &bz, &bw);
        /* mc q_k as rot_i_qmul */
        rot_i_d2 rx, ry, rz, rw;
        rot_i_karcher_qmul2(ax, ay, az, aw, bx, by, bz, bw, &rx, &ry, &rz, &rw);
        rot_i_d2 lx, ly, lz, t2;
        rot_i_m2 in;
        rot_i_karcher_log2(rx, ry, rz, rw, &lx, &ly, &lz, &t2, &in);
        int ok = rot_i_m2_all(in);
        if (!ok) {
            double sa, sb;
            rot_vec3 ra = karcher_log(rot_i_qmul(mc, q[k]), &sa);
            rot_vec3 rb = karcher_log(rot_i_qmul(mc, q[k + 1]), &sb);
            lx = rot_i_d2_set(ra.x, rb.x);
            ly = rot_i_d2_set(ra.y, rb.y);
            lz = rot_i_d2_set(ra.z, rb.z);
            t2 = rot_i_d2_set(sa, sb);
        }
        rot_i_d2 wk = rot_i_d2_set(rot_i_weight_at(w, k), rot_i_weight_at(w, k + 1));
        rot_i_m2 live = rot_i_d2_gt(wk, zero);
        /* a zero weight adds nothing (the sums stay exact: 0 * finite) */
        lx = rot_i_d2_select(live, lx, zero);
        ly = rot_i_d2_select(live, ly, zero);
        lz = rot_i_d2_select(live, lz, zero);
        t2 = rot_i_d2_select(live, t2, zero);
        if ((k - b) & 2) {
            tx = rot_i_d2_add(tx, rot_i_d2_mul(wk, lx));
            ty = rot_i_d2_add(ty, rot_i_d2_mul(wk, ly));
            tz = rot_i_d2_add(tz, rot_i_d2_mul(wk, lz));
        } else {
            sx = rot_i_d2_add(sx, rot_i_d2_mul(wk, lx));
            sy = rot_i_d2_add(sy, rot_i_d2_mul(wk, ly));
            sz = rot_i_d2_add(sz, rot_i_d2_mul(wk, lz));
        }
        tm = rot_i_d2_select(rot_i_d2_gt(t2, tm), t2, tm);
    }
    sx = rot_i_d2_add(sx, tx);
    sy = rot_i_d2_add(sy, ty);
    sz = rot_i_d2_add(sz, tz);
    rot_vec3 p = rot_i_vec3(rot_i_d2_lane0(sx) + rot_i_d2_lane1(sx),
                            rot_i_d2_lane0(sy) + rot_i_d2_lane1(sy),
                            rot_i_d2_lane0(sz) + rot_i_d2_lane1(sz));
    double bmax = fmax(rot_i_d2_lane0(tm), rot_i_d2_lane1(tm));
    for (; k < end; k++) {
        double wk = rot_i_weight_at(w, k);
        if (wk == 0.0)
            continue;
        double t2;
        rot_vec3 v = karcher_log(rot_i_qmul(mc, q[k]), &t2);
        p.x += wk * v.x;
        p.y += wk * v.y;
        p.z += wk * v.z;
        bmax = t2 > bmax ? t2 : bmax;
    }
    *out = p;
    *bmax_out = bmax;
}

/* m Exp(delta), renormalised. */
static inline rot_quat quat_step(rot_quat m, rot_vec3 delta)
{
    rot_quat r = rot_i_qmul(m, rot_i_quat_exp(delta));
    rot_quat u;
    if (!rot_i_quat_normalize_near_unit(r, &u))
        return m;
    return u;
}

static rot_status mean_karcher(const rot_quat *q, const double *w, size_t n, double wsum,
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
        for (size_t b = 0; b < n; b += ROT_I_MEAN_BLOCK) {
            size_t end = n - b > ROT_I_MEAN_BLOCK ? b + ROT_I_MEAN_BLOCK : n;
            rot_vec3 p;
            double bmax;
            karcher_block(q, w, b, end, mc, &p, &bmax);
            g = rot_i_add(g, p);
            tmax = bmax > tmax ? bmax : tmax;
        }
        tmax = sqrt(tmax);
        /* Riemannian gradient step (Manton 2004): delta = mean of the logs. */
        rot_vec3 delta = rot_i_scale(g, inv_w);
        step = rot_i_norm3(delta);
        m = quat_step(m, delta);
        it++;
        if (rot_i_karcher_stop(step, prev, tol)) {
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
    *out = rot_i_quat_canonical(m);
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

/* (t/2) cot(t/2) = 1 - t^2 d(t), d the SO(3) coefficient of the inverse
 * Jacobians (the one family, src/so3_coefs.h); t <= pi here. It only shapes
 * the Newton steps, not the fixed point. */
static double half_cot_factor(double t)
{
    return 1.0 - t * t * rot_i_so3_d(t);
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
        double wk = rot_i_weight_at(w, k);
        if (wk == 0.0)
            continue;
        double t2;
        rot_vec3 v = log_t2(rot_i_qmul(mc, q[k]), &t2);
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

/* At a sample that passes the Vardi-Zhang test (rn = |num| <= w_at): is the
 * median still not unique? The cost's slope from the sample along a unit u
 * is w_at - num.u, zero only along u = num/rn when rn = w_at (balance, up
 * to rounding of the sums), and its curvature along u is u^T H u (H of the
 * other samples), zero only when they all lie on the geodesic through the
 * sample along u. Both at once: the cost is flat along u, every point on
 * that arc up to the next sample is a median (e.g. two samples of equal
 * weight), the rule of rotkit.h's degeneracy list. */
static int median_flat_at_sample(const median_pass *mp, double rn, double h[4][4])
{
    if (!(rn >= (1.0 - ROT_MEAN_DEGENERATE_TOL) * mp->w_at) || !(rn > 0.0))
        return 0;
    rot_vec3 u = rot_i_scale(mp->num, 1.0 / rn);
    double hu[3] = {h[0][0] * u.x + h[0][1] * u.y + h[0][2] * u.z,
                    h[1][0] * u.x + h[1][1] * u.y + h[1][2] * u.z,
                    h[2][0] * u.x + h[2][1] * u.y + h[2][2] * u.z};
    double huu = u.x * hu[0] + u.y * hu[1] + u.z * hu[2];
    double tr = h[0][0] + h[1][1] + h[2][2];
    return !(huu > ROT_MEAN_DEGENERATE_TOL * tr);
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
                if (median_flat_at_sample(&mp, rn, h)) {
                    if (info) {
                        info->iterations = it;
                        info->final_step = 0.0;
                    }
                    return ROT_EDEGENERATE;
                }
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
        *out = rot_i_quat_canonical(u);
        return ROT_OK;
    }
    /* Degeneracy rules at the final estimate. */
    double v[4][4];
    median_eval(q, w, n, m, &mp, h);
    if (!(mp.w_in > 0.5 * wsum))
        return ROT_EDEGENERATE;
    if (mp.w_at == 0.0) {
        rot_i_jacobi_sym(3, h, v);
        double lmin = fmin(h[0][0], fmin(h[1][1], h[2][2]));
        double lmax = fmax(h[0][0], fmax(h[1][1], h[2][2]));
        if (!(lmin > ROT_MEAN_DEGENERATE_TOL * lmax))
            return ROT_EDEGENERATE;
    }
    *out = rot_i_quat_canonical(m);
    return converged ? ROT_OK : ROT_ENOCONV;
}

/* ---- the kernels of the table ------------------------------------------ */

/* Start: p->start, else the QUAT mean. info is filled on every outcome but
 * a bad start (which is not degenerate: never, the samples are checked). */
rot_status rot_i_mean_karcher_kernel(const rot_quat *q, const double *w, size_t n,
                                     const rot_i_mean_params *p, rot_quat *out,
                                     rot_mean_info *info)
{
    rot_quat start;
    rot_status st = ROT_OK;
    if (p->start)
        start = *p->start;
    else
        st = rot_i_mean_quat_kernel(q, w, n, p, &start, NULL);
    if (st != ROT_OK) {
        if (info) {
            info->iterations = 0;
            info->final_step = 0.0;
        }
        return st;
    }
    return mean_karcher(q, w, n, p->wsum, start, p->tol, p->max_iter, out, info);
}

/* Start: p->start, else Markley's eigenvector. */
rot_status rot_i_mean_median_kernel(const rot_quat *q, const double *w, size_t n,
                                    const rot_i_mean_params *p, rot_quat *out,
                                    rot_mean_info *info)
{
    rot_quat start;
    rot_status st = ROT_OK;
    if (p->start)
        start = *p->start;
    else
        st = rot_i_markley_eigenvector(q, w, n, &start);
    if (st != ROT_OK) {
        if (info) {
            info->iterations = 0;
            info->final_step = 0.0;
        }
        return st;
    }
    return mean_median(q, w, n, p->wsum, start, p->tol, p->max_iter, out, info);
}
