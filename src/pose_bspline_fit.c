/*
 * pose_bspline_fit.c -- least-squares fitting of a pose B-spline (split
 * mode) to timestamped poses (rot_pose_bspline_fit; the contract is in
 * rotkit.h, section "Fitting a pose B-spline").
 *
 * The objective, with R(t) the SO(3) part and p(t) the R3 cubic B-spline
 * of the control translations x_0 .. x_{m-1} (same knots):
 *   sum_k w_k [rho(r_k) + rho(sqrt(pw) e_k)]
 *     + lambda int |alpha|^2 dt + lambda_p int |p''|^2 dt,
 *   r_k = |Log(R(t_k)^-1 R_k)|, e_k = |p(t_k) - p_k|.
 * In split mode the two halves share no unknown, so the minimum is the
 * rotation fit of rot_bspline_fit (src/bspline_fit.c, called as is) and,
 * independently, the position fit below.
 *
 * Positions. p(t) = sum_j N_j(t) x_j with the ordinary cubic basis
 * N_{first+j} = Btilde_j - Btilde_{j+1} (Btilde_4 = 0) of the span
 * (bspline_basis.h): for the squared loss the minimum solves the linear
 * normal equations, one m x m system of half-bandwidth 3 for the three
 * coordinates,
 *   (pw sum_k w_k N(t_k) N(t_k)^T + lambda_p S) X = pw sum_k w_k N(t_k) p_k^T,
 *   S_ab = int N_a'' N_b'' dt,
 * S summed per non-empty span with 3-point Gauss-Legendre quadrature (exact:
 * N'' is linear in t on a span, the product quadratic). Robust losses by
 * iteratively reweighted least squares (Holland and Welsch, "Robust
 * regression using iteratively reweighted least-squares", 1977): sample k
 * gets the weight w_k rho'(s)/(2 s), s = sqrt(pw) e_k, from the previous
 * solution, starting from the squared-loss solution; each reweighted solve
 * is a majorise-minimise step for Huber and Cauchy, so the cost does not
 * increase.
 */
#include "internal.h"

#include "banded.h"
#include "bspline_basis.h"
#include "fit_common.h"
#include "options.h"

#include <string.h>

/* ---- Options ---------------------------------------------------------------- */

static const rot_pose_bspline_fit_options pfit_defaults = ROT_POSE_BSPLINE_FIT_OPTIONS_INIT;
static const size_t pfit_options_sizes[] = {0, sizeof(rot_pose_bspline_fit_options)};
_Static_assert(sizeof pfit_options_sizes / sizeof pfit_options_sizes[0] ==
                   ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION + 1,
               "one size per options version");
static const rot_i_options_layout pfit_options_layout = {
    &pfit_defaults, pfit_options_sizes, ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION};

rot_status rot_pose_bspline_fit_options_init(rot_pose_bspline_fit_options *opt,
                                             unsigned int version)
{
    return rot_i_options_init(opt, version, &pfit_options_layout);
}

/* ---- The position problem --------------------------------------------------------- */

#define PFIT_P 3 /* half-bandwidth: 4 controls per span */
/* A Cholesky pivot below this fraction of its row's diagonal counts as 0. */
#define PFIT_PIVOT_FLOOR 1e-13

typedef struct pfit_problem {
    const rot_i_bspline_grid *g;
    const double *t;      /* positive-weight samples: times */
    const rot_vec3 *p;    /* positions */
    const double *w;      /* weights (scaled) */
    size_t *first;        /* per sample: first control */
    double *nb;           /* per sample: its four basis values */
    size_t n, m;
    double pw, lambda_p;  /* position weight, lambda_p (scaled as w) */
    rot_robust_loss loss;
    double c;
} pfit_problem;

/* The ordinary basis N_{first+j}, j = 0..3, from the cumulative one. */
static void pfit_basis(const double b[4], double nb[4])
{
    nb[0] = b[0] - b[1];
    nb[1] = b[1] - b[2];
    nb[2] = b[2] - b[3];
    nb[3] = b[3];
}

/* The fitted position of sample k. */
static rot_vec3 pfit_value(const pfit_problem *pb, const rot_vec3 *x, size_t k)
{
    const double *nb = pb->nb + 4 * k;
    size_t f = pb->first[k];
    rot_vec3 v = rot_i_vec3(0.0, 0.0, 0.0);
    for (int j = 0; j < 4; j++)
        v = rot_i_add(v, rot_i_scale(x[f + (size_t)j], nb[j]));
    return v;
}

/* One weighted solve: a (m x (P+1) band), rhs (3 m, by coordinate) with
 * sample weights w_k * om[k] (om NULL: 1). Returns ROT_OK with x written,
 * ROT_EDEGENERATE for a singular system, ROT_ERANGE for an overflow. */
static rot_status pfit_solve(const pfit_problem *pb, const double *om, double *a, double *rhs,
                             rot_vec3 *x)
{
    size_t m = pb->m;
    memset(a, 0, m * (PFIT_P + 1) * sizeof *a);
    memset(rhs, 0, 3 * m * sizeof *rhs);
    for (size_t k = 0; k < pb->n; k++) {
        double wk = pb->pw * pb->w[k] * (om ? om[k] : 1.0);
        if (!(wk > 0.0))
            continue;
        const double *nb = pb->nb + 4 * k;
        size_t f = pb->first[k];
        rot_i_band_add_btb(a, PFIT_P, f, nb, 1, 4, wk);
        double pv[3] = {pb->p[k].x, pb->p[k].y, pb->p[k].z};
        for (int i = 0; i < 4; i++)
            for (int c = 0; c < 3; c++)
                rhs[(size_t)c * m + f + (size_t)i] += wk * nb[i] * pv[c];
    }
    if (pb->lambda_p > 0.0) {
        const rot_i_bspline_grid *g = pb->g;
        for (size_t sg = 0; sg < g->n_seg; sg++) {
            double h = g->k.t[sg + 1] - g->k.t[sg];
            size_t f = g->first ? g->first[sg] : sg;
            for (int q = 0; q < 3; q++) {
                double b[4], db[4], ddb[4], nn[4];
                rot_i_bspline_basis(g, sg, rot_i_fit_gl_u[q], h, b, db, ddb);
                pfit_basis(ddb, nn);
                rot_i_band_add_btb(a, PFIT_P, f, nn, 1, 4, pb->lambda_p * h * rot_i_fit_gl_w[q]);
            }
        }
    }
    for (size_t i = 0; i < m * (PFIT_P + 1); i++)
        if (!isfinite(a[i]))
            return ROT_ERANGE;
    if (!rot_i_band_cholesky(a, m, PFIT_P, PFIT_PIVOT_FLOOR))
        return ROT_EDEGENERATE;
    for (int c = 0; c < 3; c++)
        rot_i_band_solve(a, m, PFIT_P, rhs + (size_t)c * m);
    for (size_t j = 0; j < m; j++) {
        x[j] = rot_i_vec3(rhs[j], rhs[m + j], rhs[2 * m + j]);
        if (!isfinite(x[j].x) || !isfinite(x[j].y) || !isfinite(x[j].z))
            return ROT_ERANGE;
    }
    return ROT_OK;
}

typedef struct pfit_eval {
    double cost, sum_we2, max_e;
} pfit_eval;

/* Cost (data and smoothness) of controls x; om (if not NULL) gets the IRLS
 * weights of the residuals. */
static pfit_eval pfit_cost(const pfit_problem *pb, const rot_vec3 *x, double *om)
{
    pfit_eval ev = {0.0, 0.0, 0.0};
    double sp = sqrt(pb->pw);
    for (size_t k = 0; k < pb->n; k++) {
        rot_vec3 d = rot_i_sub(pfit_value(pb, x, k), pb->p[k]);
        double e = rot_i_norm3(d);
        ev.cost += pb->w[k] * rot_i_fit_rho(pb->loss, pb->c, sp * e);
        ev.sum_we2 += pb->w[k] * e * e;
        if (e > ev.max_e)
            ev.max_e = e;
        if (om)
            om[k] = rot_i_fit_irls_weight(pb->loss, pb->c, sp * e);
    }
    if (pb->lambda_p > 0.0) {
        const rot_i_bspline_grid *g = pb->g;
        for (size_t sg = 0; sg < g->n_seg; sg++) {
            double h = g->k.t[sg + 1] - g->k.t[sg];
            size_t f = g->first ? g->first[sg] : sg;
            for (int q = 0; q < 3; q++) {
                double b[4], db[4], ddb[4], nn[4];
                rot_i_bspline_basis(g, sg, rot_i_fit_gl_u[q], h, b, db, ddb);
                pfit_basis(ddb, nn);
                rot_vec3 acc = rot_i_vec3(0.0, 0.0, 0.0);
                for (int j = 0; j < 4; j++)
                    acc = rot_i_add(acc, rot_i_scale(x[f + (size_t)j], nn[j]));
                ev.cost += pb->lambda_p * h * rot_i_fit_gl_w[q] * rot_i_dot3(acc, acc);
            }
        }
    }
    return ev;
}

/* ---- The fit ------------------------------------------------------------------------ */

rot_status rot_pose_bspline_fit(const double *times, const rot_pose *samples,
                                const double *weights, size_t n, double dt,
                                rot_pose_bspline_mode mode,
                                const rot_pose_bspline_fit_options *opt, rot_pose_bspline **out,
                                rot_pose_bspline_fit_info *info)
{
    if (!times || !samples || !out || n == 0)
        return ROT_EINVAL;
    rot_pose_bspline_fit_options o;
    rot_status st = rot_i_options_read(opt, &o, &pfit_options_layout);
    if (st != ROT_OK)
        return st;
    if ((unsigned)mode > (unsigned)ROT_POSE_BSPLINE_SE3 || mode == ROT_POSE_BSPLINE_SE3)
        return ROT_EINVAL; /* SE3: not implemented in this version (header) */
    if (!isfinite(o.position_weight) || !(o.position_weight > 0.0))
        return ROT_EDOM;
    if (!isfinite(o.position_lambda) || o.position_lambda < 0.0)
        return ROT_EDOM;
    /* Storage: the rotation copies inside rot_bspline_fit, here positions,
     * times, weights, IRLS weights, basis values and first indices. */
    if (!rot_i_size_ok(n, sizeof(rot_quat) + sizeof(rot_vec3) + 8 * sizeof(double) +
                              sizeof(size_t)))
        return ROT_EINVAL;
    for (size_t k = 0; k < n; k++)
        if (!isfinite(samples[k].t.x) || !isfinite(samples[k].t.y) ||
            !isfinite(samples[k].t.z))
            return ROT_EDOM;

    /* the rotations: their own fit (checks times, weights, quaternions and
     * the rotation options, builds the knots) */
    rot_quat *rq = malloc(n * sizeof *rq);
    if (!rq)
        return ROT_ENOMEM;
    for (size_t k = 0; k < n; k++)
        rq[k] = samples[k].q;
    rot_bspline *rs = NULL;
    rot_bspline_fit_info rinfo;
    st = rot_bspline_fit(times, rq, weights, n, dt, &o.rotation, &rs, &rinfo);
    free(rq);
    if (st != ROT_OK && st != ROT_ENOCONV)
        return st;
    rot_status rot_st = st;

    size_t m = rot_bspline_control_count(rs), npos = rinfo.n_samples;
    int uniform = o.rotation.knots == NULL;
    size_t gbytes = rot_i_bspline_grid_bytes(uniform ? NULL : o.rotation.knots, m);
    /* m <= SIZE_MAX / 256 (rot_bspline_fit's limit) and npos <= n (checked
     * above), so m + 4, 3 m, 4 npos and m (PFIT_P + 1) do not wrap; every
     * product and sum below is checked */
    size_t bytes = 0;
    int size_ok = 1;
#define PFIT_CARVE(off, count, type)                                                         \
    size_t off = rot_i_fit_carve(&bytes, &size_ok, (count), sizeof(type))
    PFIT_CARVE(off_knots, m + 4, double);
    PFIT_CARVE(off_grid, gbytes, unsigned char);
    PFIT_CARVE(off_t, npos, double);
    PFIT_CARVE(off_p, npos, rot_vec3);
    PFIT_CARVE(off_w, npos, double);
    PFIT_CARVE(off_om, npos, double);
    PFIT_CARVE(off_first, npos, size_t);
    PFIT_CARVE(off_nb, 4 * npos, double);
    PFIT_CARVE(off_a, m * (PFIT_P + 1), double);
    PFIT_CARVE(off_rhs, 3 * m, double);
    PFIT_CARVE(off_x, m, rot_vec3);
    PFIT_CARVE(off_x2, m, rot_vec3);
    PFIT_CARVE(off_ctrl, m, rot_quat);
    PFIT_CARVE(off_pose, m, rot_pose);
#undef PFIT_CARVE
    if (gbytes == 0 || !size_ok) {
        rot_bspline_free(rs);
        return ROT_EINVAL; /* n too large */
    }
    unsigned char *mem = malloc(bytes);
    if (!mem) {
        rot_bspline_free(rs);
        return ROT_ENOMEM;
    }
    double *knots = (double *)(void *)(mem + off_knots);
    double *st_t = (double *)(void *)(mem + off_t), *st_w = (double *)(void *)(mem + off_w);
    double *om = (double *)(void *)(mem + off_om), *nb = (double *)(void *)(mem + off_nb);
    double *a = (double *)(void *)(mem + off_a), *rhs = (double *)(void *)(mem + off_rhs);
    rot_vec3 *st_p = (rot_vec3 *)(void *)(mem + off_p);
    size_t *first = (size_t *)(void *)(mem + off_first);
    rot_vec3 *x = (rot_vec3 *)(void *)(mem + off_x), *x2 = (rot_vec3 *)(void *)(mem + off_x2);
    rot_quat *ctrl = (rot_quat *)(void *)(mem + off_ctrl);
    rot_pose *cp = (rot_pose *)(void *)(mem + off_pose);
    rot_pose_bspline *ps = NULL;

    (void)rot_bspline_get_knots(rs, knots);
    (void)rot_bspline_get_control(rs, ctrl);
    double t0 = knots[3];
    rot_i_bspline_grid grid;
    rot_i_bspline_grid_init(&grid, uniform ? NULL : knots, t0, dt, m, ROT_CURVE_EXTRAPOLATE_CLAMP,
                            mem + off_grid);

    /* the positive-weight samples (weights scaled by a power of 2 as the
     * rotation fit does: only ratios matter) */
    double wmax = 0.0;
    for (size_t k = 0; k < n; k++)
        wmax = fmax(wmax, weights ? weights[k] : 1.0);
    double wscale = rot_i_fit_weight_scale(wmax);
    double wsum = 0.0;
    size_t i = 0;
    for (size_t k = 0; k < n; k++) {
        double w = weights ? weights[k] : 1.0;
        if (!(w > 0.0))
            continue;
        st_t[i] = times[k];
        st_p[i] = samples[k].t;
        st_w[i] = w * wscale;
        wsum += st_w[i];
        rot_i_bspline_pos ps_at;
        st = rot_i_bspline_locate(&grid, times[k], &ps_at);
        if (st != ROT_OK)
            goto done; /* cannot happen: every sample is in the domain */
        double b[4];
        rot_i_bspline_basis(&grid, ps_at.seg, ps_at.u, ps_at.h, b, NULL, NULL);
        pfit_basis(b, nb + 4 * i);
        first[i] = ps_at.first;
        i++;
    }
    pfit_problem pb = {&grid, st_t, st_p, st_w, first, nb, npos, m, o.position_weight,
                       o.position_lambda * wscale, o.rotation.loss, o.rotation.loss_scale};
    if (!isfinite(pb.lambda_p)) {
        st = ROT_ERANGE;
        goto done;
    }

    /* squared-loss solution, then IRLS */
    st = pfit_solve(&pb, NULL, a, rhs, x);
    if (st != ROT_OK)
        goto done;
    pfit_eval ev = pfit_cost(&pb, x, om);
    unsigned int it = 1;
    int pconv = 1;
    if (pb.loss != ROT_LOSS_SQUARED && ev.cost > 0.0) {
        pconv = 0;
        while (it < o.rotation.max_iterations) {
            it++;
            st = pfit_solve(&pb, om, a, rhs, x2);
            if (st != ROT_OK)
                goto done;
            double step = 0.0, size = 0.0;
            for (size_t j = 0; j < m; j++) {
                rot_vec3 d = rot_i_sub(x2[j], x[j]);
                step = fmax(step, fmax(fabs(d.x), fmax(fabs(d.y), fabs(d.z))));
                size = fmax(size, fmax(fabs(x2[j].x), fmax(fabs(x2[j].y), fabs(x2[j].z))));
            }
            pfit_eval ev2 = pfit_cost(&pb, x2, om);
            double decrease = ev.cost - ev2.cost;
            if (ev2.cost <= ev.cost) {
                memcpy(x, x2, m * sizeof *x);
                ev = ev2;
            }
            /* the MM step did not lower the cost beyond rounding, or the
             * relative change of cost and controls is below tolerance */
            if ((decrease <= o.rotation.tolerance * ev.cost &&
                 step <= o.rotation.tolerance * fmax(size, 1.0)) ||
                decrease <= 0.0 || ev.cost == 0.0) {
                pconv = 1;
                break;
            }
        }
    }

    for (size_t j = 0; j < m; j++) {
        cp[j].q = ctrl[j];
        cp[j].t = x[j];
    }
    if (uniform)
        st = rot_pose_bspline_create_uniform(t0, dt, cp, m, mode, &ps);
    else
        st = rot_pose_bspline_create(knots, m + 4, cp, mode, &ps);
    if (st == ROT_OK)
        st = rot_pose_bspline_set_extrapolate(ps, o.rotation.extrapolate);
    if (st != ROT_OK)
        goto done;
    if (info) {
        info->rotation = rinfo;
        info->position_iterations = it;
        info->position_converged = pconv;
        info->position_cost = ev.cost / wscale;
        info->rms_position = sqrt(ev.sum_we2 / wsum);
        info->max_position = ev.max_e;
        info->cost = rinfo.cost + info->position_cost;
        info->converged = rinfo.converged && pconv;
    }
    *out = ps;
    ps = NULL;
    st = (rot_st == ROT_OK && pconv) ? ROT_OK : ROT_ENOCONV;

done:
    rot_pose_bspline_free(ps);
    rot_bspline_free(rs);
    free(mem);
    return st;
}
