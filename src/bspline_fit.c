/*
 * bspline_fit.c -- least-squares fitting of a cumulative cubic B-spline on
 * SO(3) to timestamped rotations (rot_bspline_fit; the contract is in
 * rotkit.h, section "Fitting a B-spline to timestamped rotations").
 *
 * The problem, with R(t) the spline of the control rotations C_0..C_{m-1}:
 *   min  sum_k w_k rho(|r_k|) + lambda int |alpha(t)|^2 dt,
 *   r_k = Log(R(t_k)^-1 R_k).
 * Unknowns are right-multiplied local perturbations C_j Exp(delta_j)
 * (rot_bspline_jacobian's convention). With R(t_k) -> R(t_k) Exp(J_k delta)
 * (J_k = jq, 3 x 12 over the four controls acting at t_k),
 *   r_k(delta) = Log(Exp(-J_k delta) Exp(r_k)) = r_k - J_l^-1(r_k) J_k delta
 * to first order (the BCH formula, e.g. Sola, Deray, Atchuthan, "A micro Lie
 * theory for state estimation in robotics", 2018, eq. (74)-(76)), and
 * alpha(t) -> alpha(t) + J_alpha delta. The robust losses enter by
 * iteratively reweighted least squares: sample k gets the weight
 * w_k rho'(r)/(2 r), so that the gradient of the quadratic model is the
 * gradient of the cost (Triggs, McLauchlan, Hartley, Fitzgibbon, "Bundle
 * adjustment -- a modern synthesis", 2000, Sec. 4.3). The Gauss-Newton
 * matrix H = sum w A^T A + lambda sum_q c_q J_alpha^T J_alpha couples only
 * controls that share a segment: a band of half-bandwidth 11 (src/banded.h).
 * Levenberg-Marquardt (Marquardt 1963; the damping update of Nielsen,
 * "Damping parameter in Marquardt's method", 1999): (H + mu D) delta = -g
 * with D = max(diag H, floor), accepted when the cost went down.
 *
 * The smoothness integral is summed segment by segment with 3-point
 * Gauss-Legendre quadrature (exact for polynomials of degree 5 in the
 * segment's parameter; |alpha|^2 of a Euclidean cubic spline has degree 2,
 * the SO(3) terms add products of rates, smooth but not polynomial).
 */
#include "internal.h"

#include "banded.h"
#include "bspline_basis.h"
#include "fit_common.h"
#include "input_checks.h"
#include "options.h"

#include <string.h>

/* ---- Options ---------------------------------------------------------------- */

static const rot_bspline_fit_options fit_defaults = ROT_BSPLINE_FIT_OPTIONS_INIT;
static const size_t fit_options_sizes[] = {0, sizeof(rot_bspline_fit_options)};
_Static_assert(sizeof fit_options_sizes / sizeof fit_options_sizes[0] ==
                   ROT_BSPLINE_FIT_OPTIONS_VERSION + 1,
               "one size per options version");
static const rot_i_options_layout fit_options_layout = {&fit_defaults, fit_options_sizes,
                                                        ROT_BSPLINE_FIT_OPTIONS_VERSION};

rot_status rot_bspline_fit_options_init(rot_bspline_fit_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &fit_options_layout);
}

/* Checks the fields of a read copy of the options. */
static rot_status fit_options_check(const rot_bspline_fit_options *o)
{
    if ((unsigned)o->loss > (unsigned)ROT_LOSS_CAUCHY)
        return ROT_EINVAL;
    if ((unsigned)o->extrapolate > (unsigned)ROT_CURVE_EXTRAPOLATE_LOOP)
        return ROT_EINVAL;
    if (o->max_iterations < 1)
        return ROT_EINVAL;
    if (o->knots == NULL && o->n_knots != 0)
        return ROT_EINVAL;
    if (o->knots != NULL && o->n_knots < 8)
        return ROT_EINVAL;
    if (!isfinite(o->lambda) || o->lambda < 0.0)
        return ROT_EDOM;
    if (!isfinite(o->loss_scale) || !(o->loss_scale > 0.0))
        return ROT_EDOM;
    if (!isfinite(o->tolerance) || !(o->tolerance > 0.0))
        return ROT_EDOM;
    return ROT_OK;
}

/* ---- Robust losses ------------------------------------------------------------ */

/* max(rho''(r), 0) / 2: the radial curvature of the loss (1 for SQUARED
 * and inside Huber's quadratic zone). */
static double fit_rho_curv_half(rot_robust_loss loss, double c, double r)
{
    switch (loss) {
    case ROT_LOSS_SQUARED:
        return 1.0;
    case ROT_LOSS_HUBER:
        return r <= c ? 1.0 : 0.0;
    case ROT_LOSS_CAUCHY: {
        double x2 = (r / c) * (r / c), d = 1.0 + x2;
        return fmax((1.0 - x2) / (d * d), 0.0);
    }
    }
    return 1.0;
}

/* ---- The problem ---------------------------------------------------------------- */

typedef struct fit_problem {
    const double *t;
    const rot_quat *q;   /* unit copies of the samples of positive weight */
    const double *w;     /* their weights */
    size_t n;            /* samples of positive weight */
    double wsum;
    const double *knots; /* n_ctrl + 4 knots */
    size_t n_ctrl;
    int uniform;         /* create with rot_bspline_create_uniform(t0, dt) */
    double t0, dt;
    double lambda;
    rot_robust_loss loss;
    double c;
    size_t nu;           /* unknowns: 3 n_ctrl */
} fit_problem;

#define FIT_P 11 /* half-bandwidth: 3 * 4 - 1 */

static rot_status fit_make_spline(const fit_problem *pb, const rot_quat *ctrl, rot_bspline **s)
{
    if (pb->uniform)
        return rot_bspline_create_uniform(pb->t0, pb->dt, ctrl, pb->n_ctrl, s);
    return rot_bspline_create(pb->knots, pb->n_ctrl + 4, ctrl, s);
}

/* Sums of one linearisation. */
typedef struct fit_eval {
    double cost, sum_wr2, max_r;
} fit_eval;

/* Evaluate the cost at spline s and, when h and g are not NULL, the
 * Gauss-Newton band h (nu x (FIT_P + 1)) and gradient half g = sum w A^T r
 * (the cost's gradient is 2 g). */
static rot_status fit_linearise(const fit_problem *pb, const rot_bspline *s, double *h,
                                double *g, fit_eval *ev)
{
    double cost = 0.0, swr2 = 0.0, rmax = 0.0;
    if (h) {
        memset(h, 0, pb->nu * (FIT_P + 1) * sizeof *h);
        memset(g, 0, pb->nu * sizeof *g);
    }
    double jq[3][12], ja[3][12], a[36];
    for (size_t k = 0; k < pb->n; k++) {
        rot_quat rq;
        rot_status st = rot_bspline_eval(s, pb->t[k], &rq, NULL, NULL);
        if (st != ROT_OK)
            return st;
        rot_vec3 r = rot_i_quat_log(rot_i_qmul(rot_i_qconj(rq), pb->q[k]));
        double rn = rot_i_norm3(r);
        if (!isfinite(rn))
            return ROT_EDOM;
        double wk = pb->w[k];
        cost += wk * rot_i_fit_rho(pb->loss, pb->c, rn);
        swr2 += wk * rn * rn;
        if (rn > rmax)
            rmax = rn;
        if (!h)
            continue;
        size_t first;
        st = rot_bspline_jacobian(s, pb->t[k], &first, jq, NULL, NULL);
        if (st != ROT_OK)
            return st;
        rot_mat3 jli;
        rot_so3_jacobian_left_inverse(&r, &jli);
        /* A = -J_l^-1(r) jq */
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 12; j++)
                a[i * 12 + j] = -(jli.m[i][0] * jq[0][j] + jli.m[i][1] * jq[1][j] +
                                  jli.m[i][2] * jq[2][j]);
        double om = wk * rot_i_fit_irls_weight(pb->loss, pb->c, rn);
        double rv[3] = {r.x, r.y, r.z};
        rot_i_band_add_btv(g, 3 * first, a, 3, 12, rv, om);
        /* Gauss-Newton weight of the sample: half the Hessian of
         * rho(|r|) in r, om (I - u u^T) + max(rho''/2, 0) u u^T (u = r/|r|;
         * Triggs et al. 2000, Sec. 4.3, the curvature clamped at 0): for
         * SQUARED it is om I; the radial term makes the robust losses
         * converge faster than plain reweighting. Applied as
         * A' = W^(1/2) A = sqrt(om) A + (sqrt(kappa) - sqrt(om)) u (u^T A). */
        double kappa = wk * fit_rho_curv_half(pb->loss, pb->c, rn);
        if (kappa != om && rn > 0.0) {
            double so = sqrt(om), f = sqrt(kappa) - so;
            double u[3] = {r.x / rn, r.y / rn, r.z / rn};
            for (int j = 0; j < 12; j++) {
                double ua = f * (u[0] * a[j] + u[1] * a[12 + j] + u[2] * a[24 + j]);
                for (int i = 0; i < 3; i++)
                    a[i * 12 + j] = so * a[i * 12 + j] + u[i] * ua;
            }
            rot_i_band_add_btb(h, FIT_P, 3 * first, a, 3, 12, 1.0);
        } else {
            rot_i_band_add_btb(h, FIT_P, 3 * first, a, 3, 12, om);
        }
    }
    if (pb->lambda > 0.0) {
        for (size_t i = 0; i + 3 < pb->n_ctrl; i++) {
            double ta = pb->knots[i + 3], tb = pb->knots[i + 4], len = tb - ta;
            if (!(len > 0.0))
                continue;
            for (int qd = 0; qd < ROT_I_FIT_GL_POINTS; qd++) {
                double tq = ta + len * rot_i_fit_gl_u[qd];
                double cq = pb->lambda * len * rot_i_fit_gl_w[qd];
                rot_vec3 al;
                rot_quat rq;
                rot_status st = rot_bspline_eval(s, tq, &rq, NULL, &al);
                if (st != ROT_OK)
                    return st;
                cost += cq * rot_i_dot3(al, al);
                if (!h)
                    continue;
                size_t first;
                st = rot_bspline_jacobian(s, tq, &first, NULL, NULL, ja);
                if (st != ROT_OK)
                    return st;
                double av[3] = {al.x, al.y, al.z};
                rot_i_band_add_btb(h, FIT_P, 3 * first, &ja[0][0], 3, 12, cq);
                rot_i_band_add_btv(g, 3 * first, &ja[0][0], 3, 12, av, cq);
            }
        }
    }
    if (!isfinite(cost))
        return ROT_EDOM;
    ev->cost = cost;
    ev->sum_wr2 = swr2;
    ev->max_r = rmax;
    return ROT_OK;
}

/* ---- Initialisation from windowed means ------------------------------------------ */

/* The segment i (0 .. n_ctrl - 4) holding t: the last i with knots[i+3] <= t
 * (clamped), by bisection. */
static size_t fit_segment(const double *knots, size_t n_ctrl, double t)
{
    size_t lo = 0, hi = n_ctrl - 4; /* answer in [lo, hi] */
    while (lo < hi) {
        size_t mid = lo + (hi - lo + 1) / 2;
        if (knots[mid + 3] <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

/* Greville abscissa of control j: the mean of its three interior knots
 * (for uniform knots the centre of its basis function, t0 + (j - 1) dt). */
static double fit_greville(const double *knots, size_t j)
{
    return (knots[j + 1] + knots[j + 2] + knots[j + 3]) / 3.0;
}

/* Control rotations from windowed means: control j is the QUAT mean of the
 * samples between the Greville abscissae of its neighbours, weighted by
 * w_k times a hat that is 1 at its own abscissa. Controls whose window holds
 * no sample (gaps, ends) are slerped between the nearest controls that have
 * one (copied past the last). seg_start/order: the samples bucketed by
 * segment (counting sort). */
static rot_status fit_init(const fit_problem *pb, const size_t *seg_start, const size_t *order,
                           rot_quat *buf_q, double *buf_w, rot_quat *ctrl, unsigned char *have)
{
    size_t m = pb->n_ctrl, nseg = m - 3;
    for (size_t j = 0; j < m; j++) {
        double g = fit_greville(pb->knots, j);
        double gl = j > 0 ? fit_greville(pb->knots, j - 1) : g - (fit_greville(pb->knots, 1) - g);
        double gr = j + 1 < m ? fit_greville(pb->knots, j + 1)
                              : g + (g - fit_greville(pb->knots, m - 2));
        size_t s0 = j >= 3 ? j - 3 : 0, s1 = j < nseg ? j : nseg - 1, cnt = 0;
        for (size_t sg = s0; sg <= s1; sg++) {
            for (size_t e = seg_start[sg]; e < seg_start[sg + 1]; e++) {
                size_t k = order[e];
                double t = pb->t[k], hat = 0.0;
                if (t <= g && t > gl)
                    hat = (t - gl) / (g - gl);
                else if (t > g && t < gr)
                    hat = (gr - t) / (gr - g);
                if (t == g)
                    hat = 1.0;
                if (hat > 0.0) {
                    buf_q[cnt] = pb->q[k];
                    buf_w[cnt] = hat * pb->w[k];
                    cnt++;
                }
            }
        }
        have[j] = 0;
        if (cnt > 0) {
            rot_quat mq;
            if (rot_mean_ex(ROT_MEAN_QUAT, buf_q, buf_w, cnt, NULL, &mq, NULL) == ROT_OK) {
                ctrl[j] = mq;
                have[j] = 1;
            }
        }
    }
    /* fill the controls without samples */
    size_t prev = SIZE_MAX;
    for (size_t j = 0; j < m; j++) {
        if (!have[j])
            continue;
        if (prev == SIZE_MAX) {
            for (size_t i = 0; i < j; i++)
                ctrl[i] = ctrl[j];
        } else if (j > prev + 1) {
            rot_quat a = ctrl[prev], b = ctrl[j];
            if (rot_i_qdot(a, b) < 0.0)
                b = rot_i_qneg(b);
            double ga = fit_greville(pb->knots, prev), gb = fit_greville(pb->knots, j);
            for (size_t i = prev + 1; i < j; i++) {
                double u = gb > ga ? (fit_greville(pb->knots, i) - ga) / (gb - ga)
                                   : (double)(i - prev) / (double)(j - prev);
                rot_quat si = rot_i_slerp_arc(a, b, u), un = si;
                (void)rot_i_quat_normalize(si, &un);
                ctrl[i] = un;
            }
        }
        prev = j;
    }
    if (prev == SIZE_MAX)
        return ROT_EDEGENERATE; /* no window had a usable mean */
    for (size_t i = prev + 1; i < m; i++)
        ctrl[i] = ctrl[prev];
    /* consecutive controls on the same side (cosmetic: the spline uses
     * Log of their relative rotations, which does not see the sign) */
    for (size_t j = 1; j < m; j++)
        if (rot_i_qdot(ctrl[j - 1], ctrl[j]) < 0.0)
            ctrl[j] = rot_i_qneg(ctrl[j]);
    return ROT_OK;
}

/* ---- The fit --------------------------------------------------------------------------- */

/* Relative floor of the Marquardt scaling D = max(diag H, floor * max diag H):
 * directions that no sample and no smoothness term reaches get a tiny
 * positive D, so the damped system stays definite and their step is 0. */
#define FIT_DIAG_FLOOR 1e-12
/* A Cholesky pivot below this fraction of its row's diagonal counts as 0. */
#define FIT_PIVOT_FLOOR 1e-14
/* Damping start (Nielsen: tau * max diag H) and bounds. */
#define FIT_MU_START 1e-4
#define FIT_MU_MAX 1e30

static void fit_apply_step(const rot_quat *ctrl, const double *delta, size_t m, rot_quat *out)
{
    for (size_t j = 0; j < m; j++) {
        rot_vec3 d = rot_i_vec3(delta[3 * j], delta[3 * j + 1], delta[3 * j + 2]);
        rot_quat c = rot_i_qmul(ctrl[j], rot_i_quat_exp(d)), u = c;
        (void)rot_i_quat_normalize(c, &u);
        out[j] = u;
    }
}

rot_status rot_bspline_fit(const double *times, const rot_quat *samples, const double *weights,
                           size_t n, double dt, const rot_bspline_fit_options *opt,
                           rot_bspline **out, rot_bspline_fit_info *info)
{
    if (!times || !samples || !out || n == 0)
        return ROT_EINVAL;
    rot_bspline_fit_options o;
    rot_status st = rot_i_options_read(opt, &o, &fit_options_layout);
    if (st != ROT_OK)
        return st;
    st = fit_options_check(&o);
    if (st != ROT_OK)
        return st;
    if (!rot_i_size_ok(n, sizeof(rot_quat) + 2 * sizeof(double) + 2 * sizeof(size_t)))
        return ROT_EINVAL;

    /* samples, times and weights */
    size_t npos = 0;
    double tmin = (double)INFINITY, tmax = -(double)INFINITY, wmax = 0.0;
    for (size_t k = 0; k < n; k++) {
        double w = weights ? weights[k] : 1.0;
        if (!isfinite(w) || w < 0.0 || !isfinite(times[k]) || !rot_i_quat_usable(&samples[k]))
            return ROT_EDOM;
        if (w > 0.0) {
            npos++;
            tmin = fmin(tmin, times[k]);
            tmax = fmax(tmax, times[k]);
            wmax = fmax(wmax, w);
        }
    }
    if (npos == 0)
        return ROT_EDOM;
    if (o.knots == NULL && (!isfinite(dt) || !(dt > 0.0)))
        return ROT_EDOM;

    /* the knot vector */
    size_t n_ctrl;
    int uniform = o.knots == NULL;
    double t0 = tmin;
    if (uniform) {
        double span = (tmax - tmin) / dt;
        if (!isfinite(span) || span > 2147483648.0)
            return ROT_ERANGE;
        size_t nseg = (size_t)ceil(span);
        if (nseg < 1)
            nseg = 1;
        while (t0 + (double)nseg * dt < tmax)
            nseg++; /* rounding of the product */
        if (nseg > SIZE_MAX / 256)
            return ROT_ERANGE; /* 32-bit size_t: the storage could not be indexed */
        n_ctrl = nseg + 3;
    } else {
        /* validated before any size is formed: n_knots <= SIZE_MAX / 256 */
        st = rot_i_bspline_check_knots(o.knots, o.n_knots);
        if (st != ROT_OK)
            return st;
        n_ctrl = o.n_knots - 4;
        if (!(tmin >= o.knots[3] && tmax <= o.knots[n_ctrl]))
            return ROT_EDOM;
    }
    size_t m = n_ctrl, nu = 3 * m, nseg = m - 3;

    /* one block for everything: sample copies, knots, band twice, vectors */
    /* m <= SIZE_MAX / 256 here, so m + 4, nu = 3 m and nu (FIT_P + 1) do not
     * wrap; every product and sum below is checked */
    size_t bytes = 0;
    int size_ok = 1;
#define FIT_CARVE(off, count, type)                                                          \
    size_t off = rot_i_fit_carve(&bytes, &size_ok, (count), sizeof(type))
    FIT_CARVE(off_q, npos, rot_quat);
    FIT_CARVE(off_t, npos, double);
    FIT_CARVE(off_w, npos, double);
    FIT_CARVE(off_knots, m + 4, double);
    FIT_CARVE(off_h, nu * (FIT_P + 1), double);
    FIT_CARVE(off_h2, nu * (FIT_P + 1), double);
    FIT_CARVE(off_g, nu, double);
    FIT_CARVE(off_g2, nu, double);
    FIT_CARVE(off_d, nu, double);
    FIT_CARVE(off_ctrl, m, rot_quat);
    FIT_CARVE(off_ctrl2, m, rot_quat);
    FIT_CARVE(off_segs, nseg + 1, size_t);
    FIT_CARVE(off_order, npos, size_t);
    FIT_CARVE(off_bq, npos, rot_quat);
    FIT_CARVE(off_bw, npos, double);
    FIT_CARVE(off_have, m, unsigned char);
    FIT_CARVE(off_cur, nseg, size_t);
#undef FIT_CARVE
    if (!size_ok)
        return ROT_EINVAL; /* n too large */
    unsigned char *mem = malloc(bytes);
    if (!mem)
        return ROT_ENOMEM;
    rot_quat *sq = (rot_quat *)(void *)(mem + off_q);
    double *stt = (double *)(void *)(mem + off_t), *sw = (double *)(void *)(mem + off_w);
    double *knots = (double *)(void *)(mem + off_knots);
    double *h = (double *)(void *)(mem + off_h), *h2 = (double *)(void *)(mem + off_h2);
    double *g = (double *)(void *)(mem + off_g), *g2 = (double *)(void *)(mem + off_g2);
    double *delta = (double *)(void *)(mem + off_d);
    rot_quat *ctrl = (rot_quat *)(void *)(mem + off_ctrl);
    rot_quat *ctrl2 = (rot_quat *)(void *)(mem + off_ctrl2);
    size_t *segs = (size_t *)(void *)(mem + off_segs);
    size_t *order = (size_t *)(void *)(mem + off_order);
    rot_quat *bq = (rot_quat *)(void *)(mem + off_bq);
    double *bw = (double *)(void *)(mem + off_bw);
    unsigned char *have = mem + off_have;
    rot_bspline *s = NULL, *s2 = NULL;

    /* weights: only ratios matter; extreme ones are scaled by a power of 2 */
    double wscale = rot_i_fit_weight_scale(wmax);
    double wsum = 0.0;
    for (size_t k = 0, i = 0; k < n; k++) {
        double w = weights ? weights[k] : 1.0;
        if (!(w > 0.0))
            continue;
        rot_quat u = samples[k];
        (void)rot_i_quat_normalize(samples[k], &u);
        sq[i] = u;
        stt[i] = times[k];
        sw[i] = w * wscale;
        wsum += sw[i];
        i++;
    }
    if (uniform)
        for (size_t j = 0; j < m + 4; j++)
            knots[j] = t0 + ((double)j - 3.0) * dt;
    else
        memcpy(knots, o.knots, (m + 4) * sizeof *knots);

    /* lambda scaled with the weights, so that the balance is unchanged */
    fit_problem pb = {stt, sq, sw, npos, wsum, knots, m, uniform, t0, dt,
                      o.lambda * wscale, o.loss, o.loss_scale, nu};
    if (!isfinite(pb.lambda)) {
        st = ROT_ERANGE;
        goto done;
    }

    /* the knot vector (and the extrapolation mode) are checked by creating
     * the spline once with identity controls */
    for (size_t j = 0; j < m; j++)
        ctrl[j] = rot_i_quat(0.0, 0.0, 0.0, 1.0);
    st = fit_make_spline(&pb, ctrl, &s);
    if (st == ROT_OK)
        st = rot_bspline_set_extrapolate(s, o.extrapolate);
    rot_bspline_free(s);
    s = NULL;
    if (st != ROT_OK)
        goto done;

    /* bucket the samples by segment (counting sort, stable) */
    memset(segs, 0, (nseg + 1) * sizeof *segs);
    for (size_t k = 0; k < npos; k++)
        segs[fit_segment(knots, m, stt[k]) + 1]++;
    for (size_t i = 0; i < nseg; i++)
        segs[i + 1] += segs[i];
    {
        size_t *cur = (size_t *)(void *)(mem + off_cur);
        memcpy(cur, segs, nseg * sizeof *cur);
        for (size_t k = 0; k < npos; k++)
            order[cur[fit_segment(knots, m, stt[k])]++] = k;
    }

    /* with lambda = 0 every control must be reached by a sample: control j
     * acts on the open interval (knots[j], knots[j+4]) */
    if (o.lambda == 0.0) {
        memset(have, 0, m);
        for (size_t k = 0; k < npos; k++) {
            size_t i = fit_segment(knots, m, stt[k]);
            for (size_t j = i; j < i + 4; j++)
                if (knots[j] < stt[k] && stt[k] < knots[j + 4])
                    have[j] = 1;
        }
        for (size_t j = 0; j < m; j++)
            if (!have[j]) {
                st = ROT_EDEGENERATE;
                goto done;
            }
    }

    st = fit_init(&pb, segs, order, bq, bw, ctrl, have);
    if (st != ROT_OK)
        goto done;

    /* Levenberg-Marquardt */
    fit_eval ev, ev2;
    st = fit_make_spline(&pb, ctrl, &s);
    if (st == ROT_OK)
        st = fit_linearise(&pb, s, h, g, &ev);
    if (st != ROT_OK)
        goto done;
    double dmax = 0.0;
    for (size_t i = 0; i < nu; i++)
        dmax = fmax(dmax, ROT_I_BAND(h, FIT_P, i, 0));
    double mu = FIT_MU_START, nu_f = 2.0;
    unsigned int it = 0;
    int converged = ev.cost == 0.0;
    while (!converged && it < o.max_iterations) {
        it++;
        /* damped system into h2 (h2 is the scratch factor), rhs -g */
        memcpy(h2, h, nu * (FIT_P + 1) * sizeof *h);
        double floor_d = FIT_DIAG_FLOOR * (dmax > 0.0 ? dmax : 1.0);
        for (size_t i = 0; i < nu; i++) {
            double di = ROT_I_BAND(h, FIT_P, i, 0);
            ROT_I_BAND(h2, FIT_P, i, 0) = di + mu * fmax(di, floor_d);
            delta[i] = -g[i];
        }
        if (!rot_i_band_cholesky(h2, nu, FIT_P, FIT_PIVOT_FLOOR)) {
            mu *= nu_f;
            nu_f *= 2.0;
            if (mu > FIT_MU_MAX)
                break;
            continue;
        }
        rot_i_band_solve(h2, nu, FIT_P, delta);
        double step = 0.0, pred = 0.0;
        for (size_t i = 0; i < nu; i++) {
            step = fmax(step, fabs(delta[i]));
            pred -= 2.0 * g[i] * delta[i];
        }
        /* pred = -(2 g.d + d^T H d) = mu d^T D d - g.d: positive */
        {
            double dhd = 0.0;
            for (size_t i = 0; i < nu; i++) {
                double acc = ROT_I_BAND(h, FIT_P, i, 0) * delta[i];
                size_t jm = nu - 1 - i < FIT_P ? nu - 1 - i : FIT_P;
                for (size_t jj = 1; jj <= jm; jj++)
                    acc += 2.0 * ROT_I_BAND(h, FIT_P, i, jj) * delta[i + jj];
                dhd += delta[i] * acc;
            }
            pred -= dhd;
        }
        fit_apply_step(ctrl, delta, m, ctrl2);
        st = fit_make_spline(&pb, ctrl2, &s2);
        if (st != ROT_OK)
            goto done;
        st = fit_linearise(&pb, s2, h2, g2, &ev2);
        if (st == ROT_EDOM) {
            /* a step so large the candidate is not finite: reject it */
            ev2.cost = (double)INFINITY;
            st = ROT_OK;
        }
        if (st != ROT_OK)
            goto done;
        double decrease = ev.cost - ev2.cost;
        if (decrease > 0.0) {
            double rho = pred > 0.0 ? decrease / pred : 1.0;
            double f = 2.0 * rho - 1.0;
            mu *= fmax(1.0 / 3.0, 1.0 - f * f * f);
            nu_f = 2.0;
            converged = decrease <= o.tolerance * ev.cost && step <= o.tolerance;
            /* accept: swap */
            double *tmp = h;
            h = h2;
            h2 = tmp;
            tmp = g;
            g = g2;
            g2 = tmp;
            rot_quat *tq = ctrl;
            ctrl = ctrl2;
            ctrl2 = tq;
            rot_bspline_free(s);
            s = s2;
            s2 = NULL;
            ev = ev2;
            dmax = 0.0;
            for (size_t i = 0; i < nu; i++)
                dmax = fmax(dmax, ROT_I_BAND(h, FIT_P, i, 0));
            if (ev.cost == 0.0)
                converged = 1;
        } else {
            rot_bspline_free(s2);
            s2 = NULL;
            /* no decrease from a step at the tolerance: the cost is at its
             * rounding floor */
            if (step <= o.tolerance) {
                converged = 1;
                break;
            }
            mu *= nu_f;
            nu_f *= 2.0;
            if (mu > FIT_MU_MAX)
                break;
        }
    }
    st = rot_bspline_set_extrapolate(s, o.extrapolate);
    if (st != ROT_OK)
        goto done;
    if (info) {
        info->iterations = it;
        info->converged = converged;
        info->cost = ev.cost / wscale;
        info->rms_residual = sqrt(ev.sum_wr2 / wsum);
        info->max_residual = ev.max_r;
        info->n_samples = npos;
        info->n_ctrl = m;
    }
    *out = s;
    s = NULL;
    st = converged ? ROT_OK : ROT_ENOCONV;

done:
    rot_bspline_free(s);
    rot_bspline_free(s2);
    free(mem);
    return st;
}
