/*
 * pose_bspline.c -- cumulative cubic B-splines of poses: the split
 * representation (an R3 cubic B-spline for the position + the SO(3)
 * rot_bspline for the orientation, same knots) and the cumulative B-spline
 * on SE(3), T(t) = T_i prod_{j=1..3} exp(Btilde_j(t) d_j),
 * d_j = log(T_{i+j-1}^-1 T_{i+j}) (Kim, Kim and Shin 1995 on a Lie group;
 * Sommer, Usenko, Schubert, Demmel, Cremers, CVPR 2020, sec. 4-5).
 *
 * Knots, segments, basis and extrapolation are bspline_basis.h's (one
 * copy, shared with rot_bspline); the SE(3) primitives are rot_se3_exp /
 * rot_se3_log and se3_jacobian.h's 6x6 blocks.
 *
 * Rates of the SE(3) product (the recursion of Sommer et al. eqs. 9-10
 * carried to SE(3): P_j = P_{j-1} A_j, A_j = exp(b_j d_j), A_j^-1 dA_j/dt =
 * b'_j d_j because d_j is fixed):
 *   w_j = Adj(A_j^-1) w_{j-1} + b'_j d_j
 *   a_j = Adj(A_j^-1) a_{j-1} + b'_j ad(w_j) d_j + b''_j d_j
 * (d/dt Adj(A^-1) x = -ad(A^-1 dA/dt) Adj(A^-1) x), w_0 = a_0 = 0; the body
 * twist is w_3 and its derivative a_3.
 *
 * Jacobians (SE(3) mode), right perturbations T_k exp(delta_k) of the four
 * controls: d_j moves by eps_j = J_r^-1(d_j) delta_j - J_l^-1(d_j)
 * delta_{j-1} (log(exp(-x) D exp(y)) = d + J_r^-1 y - J_l^-1 x to first
 * order), A_j by the right factor exp(M_j eps_j), M_j = b_j J_r(b_j d_j).
 * With E_j the 6x24 map delta -> eps_j, forward over j (Theta, Omega,
 * Lambda: 6x24 maps of the pose perturbation, w and a; G = Adj(A_j^-1),
 * v = G w_{j-1}, z = G a_{j-1}):
 *   Theta_j  = G Theta_{j-1} + M_j E_j                (Theta_0 = [I 0 0 0])
 *   Omega_j  = G Omega_{j-1} + ad(v) M_j E_j + b'_j E_j
 *   Lambda_j = G Lambda_{j-1} + ad(z) M_j E_j
 *              + b'_j (ad(w_j) E_j - ad(d_j) Omega_j) + b''_j E_j
 * (perturbing Adj(A^-1) x by exp(eta) on the right of A gives
 * Adj(A^-1) x + ad(Adj(A^-1) x) eta). Linear in the order, as Sommer et al.
 */
#include "bspline_basis.h"
#include "internal.h"
#include "se3_jacobian.h"

struct rot_pose_bspline {
    rot_i_bspline_grid g;      /* knots, segments, extrapolation */
    rot_pose_bspline_mode mode;
    rot_bspline *rot;          /* SPLIT: the orientation spline */
    rot_pose *ctrl;            /* n_ctrl controls (unit q, dots >= 0 in order) */
    rot_twist *d;              /* SE3: n_ctrl - 1 steps log(T_k^-1 T_{k+1}) */
    rot_vec3 *dp;              /* SPLIT: n_ctrl - 1 steps t_{k+1} - t_k */
};

/* ---- twists -------------------------------------------------------------- */

static rot_twist tw(rot_vec3 rho, rot_vec3 phi)
{
    rot_twist x = {rho, phi};
    return x;
}

static rot_twist tw_axpy(rot_twist y, double a, rot_twist x)
{
    return tw(rot_i_add(y.rho, rot_i_scale(x.rho, a)), rot_i_add(y.phi, rot_i_scale(x.phi, a)));
}

/* Adj(A^-1) x for A = (R, t): (R^T (rho - t x phi), R^T phi). */
static rot_twist tw_adj_inv(const rot_mat3 *r, rot_vec3 t, rot_twist x)
{
    return tw(rot_i_mat3_apply_t(r, rot_i_sub(x.rho, rot_i_cross(t, x.phi))),
              rot_i_mat3_apply_t(r, x.phi));
}

/* ad(a) b = (phi_a x rho_b + rho_a x phi_b, phi_a x phi_b). */
static rot_twist tw_ad(rot_twist a, rot_twist b)
{
    return tw(rot_i_add(rot_i_cross(a.phi, b.rho), rot_i_cross(a.rho, b.phi)),
              rot_i_cross(a.phi, b.phi));
}

/* ---- creation ------------------------------------------------------------ */

static double vmax(rot_vec3 v)
{
    return fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
}

/* A bound on |coefficient| * (1 + 1/h)^2 over the segments, for the
 * overflow checks: the position and its rates are sums of at most four
 * basis terms times a translation-sized coefficient. */
static double basis_scale(const rot_i_bspline_grid *g, size_t seg, double reach)
{
    const double *c = rot_i_bspline_coef(g, seg);
    double cm = 0.0;
    for (int k = 0; k < 12; k++)
        cm = fmax(cm, fabs(c[k]));
    double h = g->k.t[seg + 1] - g->k.t[seg];
    double ih = 1.0 / h, r1 = 1.0 + reach;
    return 24.0 * cm * r1 * r1 * r1 * (1.0 + ih) * (1.0 + ih);
}

/* S = a bound on the translation-sized coefficients; V(S, scale) must stay
 * below this for the position, its rates, and (SE3) the products of a
 * rotation-sized rate with a translation-sized one. */
#define PB_BOUND 1e290

static int pb_fits(double s, double scale)
{
    /* scale * s * (1 + scale * 4 pi): the rate products of SE3's
     * ad(w) d have one rotation factor (|phi| <= pi per step) */
    double x = scale * s;
    return isfinite(x) && x * (1.0 + 4.0 * ROT_PI * scale) < PB_BOUND;
}

static rot_status create_common(const double *knots, double t0, double dt, const rot_pose *ctrl,
                                size_t n_ctrl, rot_pose_bspline_mode mode, rot_status grid_status,
                                rot_pose_bspline **out)
{
    if (grid_status == ROT_EINVAL)
        return ROT_EINVAL;
    if (mode != ROT_POSE_BSPLINE_SPLIT && mode != ROT_POSE_BSPLINE_SE3)
        return ROT_EINVAL;
    for (size_t k = 0; k < n_ctrl; k++) {
        rot_quat u;
        if (!rot_i_isfinite_quat(&ctrl[k].q) || !rot_i_quat_unit_as_given(ctrl[k].q, &u) ||
            !rot_i_isfinite_vec3(&ctrl[k].t))
            return ROT_EDOM;
    }
    if (grid_status != ROT_OK)
        return grid_status;
    size_t head = (sizeof(rot_pose_bspline) + 15u) & ~(size_t)15u;
    size_t gb = rot_i_bspline_grid_bytes(knots, n_ctrl);
    size_t step = mode == ROT_POSE_BSPLINE_SE3 ? sizeof(rot_twist) : sizeof(rot_vec3);
    if (gb == 0 || !rot_i_size_ok(n_ctrl, sizeof(rot_pose) + step))
        return ROT_EINVAL;
    size_t cb = (n_ctrl * sizeof(rot_pose) + 15u) & ~(size_t)15u;
    size_t db = ((n_ctrl - 1) * step + 15u) & ~(size_t)15u;
    if (gb > SIZE_MAX - head - cb - db)
        return ROT_EINVAL;
    unsigned char *mem = malloc(head + cb + db + gb);
    if (!mem)
        return ROT_ENOMEM;
    rot_pose_bspline *s = (rot_pose_bspline *)(void *)mem;
    s->mode = mode;
    s->rot = NULL;
    s->ctrl = (rot_pose *)(void *)(mem + head);
    s->d = NULL;
    s->dp = NULL;
    double tmax = 0.0;
    for (size_t k = 0; k < n_ctrl; k++) {
        rot_quat u = ctrl[k].q;
        (void)rot_i_quat_unit_as_given(ctrl[k].q, &u);
        if (k > 0 && rot_i_qdot(s->ctrl[k - 1].q, u) < 0.0)
            u = rot_i_qneg(u);
        s->ctrl[k].q = u;
        s->ctrl[k].t = ctrl[k].t;
        tmax = fmax(tmax, vmax(ctrl[k].t));
    }
    rot_i_bspline_grid_init(&s->g, knots, t0, dt, n_ctrl, ROT_CURVE_EXTRAPOLATE_CLAMP,
                            mem + head + cb + db);
    /* Steps, and the size S of everything translation-sized. */
    double smax = tmax;
    rot_status st = ROT_OK;
    if (mode == ROT_POSE_BSPLINE_SE3) {
        s->d = (rot_twist *)(void *)(mem + head + cb);
        for (size_t k = 0; k + 1 < n_ctrl && st == ROT_OK; k++) {
            rot_pose inv, rel;
            rot_pose_inverse(&s->ctrl[k], &inv);
            rot_pose_compose(&inv, &s->ctrl[k + 1], &rel);
            if (!rot_i_isfinite_vec3(&rel.t) || rot_se3_log(&rel, &s->d[k]) != ROT_OK ||
                !rot_i_isfinite_vec3(&s->d[k].rho))
                st = ROT_ERANGE;
            else
                smax = fmax(smax, vmax(s->d[k].rho));
        }
    } else {
        s->dp = (rot_vec3 *)(void *)(mem + head + cb);
        for (size_t k = 0; k + 1 < n_ctrl && st == ROT_OK; k++) {
            s->dp[k] = rot_i_sub(ctrl[k + 1].t, ctrl[k].t);
            if (!rot_i_isfinite_vec3(&s->dp[k]))
                st = ROT_ERANGE;
            else
                smax = fmax(smax, vmax(s->dp[k]));
        }
    }
    /* Inside the domain every segment must evaluate without overflow. */
    for (size_t seg = 0; seg < s->g.n_seg && st == ROT_OK; seg++)
        if (!pb_fits(smax, basis_scale(&s->g, seg, 0.0)))
            st = ROT_ERANGE;
    /* EXTEND's reach: halve until the continued cubic stays bounded. */
    for (int side = 0; side < 2 && st == ROT_OK; side++) {
        size_t seg = side ? s->g.n_seg - 1 : 0;
        double reach = s->g.k.extend_max[side];
        while (reach > 1e-300 && !pb_fits(smax, basis_scale(&s->g, seg, reach)))
            reach *= 0.5;
        if (reach <= 1e-300)
            reach = 0.0;
        rot_i_knots_limit_extension(&s->g.k, side, reach);
    }
    if (st == ROT_OK && mode == ROT_POSE_BSPLINE_SPLIT) {
        /* The orientation: the rot_bspline of the same knots (its checks
         * already passed here: same knots, same quaternions). */
        rot_quat *q = malloc(n_ctrl * sizeof *q);
        if (!q)
            st = ROT_ENOMEM;
        else {
            for (size_t k = 0; k < n_ctrl; k++)
                q[k] = s->ctrl[k].q;
            st = knots ? rot_bspline_create(knots, n_ctrl + 4, q, &s->rot)
                       : rot_bspline_create_uniform(t0, dt, q, n_ctrl, &s->rot);
            free(q);
        }
    }
    if (st != ROT_OK) {
        rot_bspline_free(s->rot);
        free(mem);
        return st;
    }
    *out = s;
    return ROT_OK;
}

rot_status rot_pose_bspline_create_uniform(double t0, double dt, const rot_pose *ctrl,
                                           size_t n_ctrl, rot_pose_bspline_mode mode,
                                           rot_pose_bspline **out)
{
    if (!ctrl || !out)
        return ROT_EINVAL;
    rot_status st = rot_i_bspline_check_uniform(t0, dt, n_ctrl);
    return create_common(NULL, t0, dt, ctrl, n_ctrl, mode, st, out);
}

rot_status rot_pose_bspline_create(const double *knots, size_t n_knots, const rot_pose *ctrl,
                                   rot_pose_bspline_mode mode, rot_pose_bspline **out)
{
    if (!knots || !ctrl || !out)
        return ROT_EINVAL;
    rot_status st = rot_i_bspline_check_knots(knots, n_knots);
    return create_common(knots, 0.0, 0.0, ctrl, st == ROT_EINVAL ? 0 : n_knots - 4, mode, st,
                         out);
}

void rot_pose_bspline_free(rot_pose_bspline *s)
{
    if (!s)
        return;
    rot_bspline_free(s->rot);
    free(s);
}

/* ---- evaluation ------------------------------------------------------------ */

static void fill_rates(rot_quat q, rot_twist w, rot_twist a, rot_vec3 v_world, rot_vec3 a_world,
                       rot_pose_bspline_rates *r)
{
    rot_mat3 m = rot_i_mat3_from_quat_unit(q);
    r->body_velocity = w;
    r->body_acceleration = a;
    r->world_velocity = v_world;
    r->world_acceleration = a_world;
    r->world_omega = rot_i_mat3_apply(&m, w.phi);
    r->world_alpha = rot_i_mat3_apply(&m, a.phi);
}

static void eval_se3(const rot_pose_bspline *s, const rot_i_bspline_pos *p, rot_pose *pose,
                     rot_pose_bspline_rates *rates)
{
    double b[4], db[4], ddb[4];
    rot_i_bspline_basis(&s->g, p->seg, p->u, p->h, b, db, ddb);
    if (p->clamped)
        for (int j = 0; j < 4; j++)
            db[j] = ddb[j] = 0.0;
    size_t i = p->first;
    rot_pose T = s->ctrl[i];
    rot_vec3 z = rot_i_vec3(0.0, 0.0, 0.0);
    rot_twist w = tw(z, z), a = w;
    for (int j = 1; j <= 3; j++) {
        rot_twist dj = s->d[i + (size_t)j - 1];
        rot_twist x = tw(rot_i_scale(dj.rho, b[j]), rot_i_scale(dj.phi, b[j]));
        rot_pose A;
        (void)rot_se3_exp(&x, &A);
        rot_pose_compose(&T, &A, &T);
        if (rates) {
            rot_mat3 ra = rot_i_mat3_from_quat_unit(A.q);
            w = tw_axpy(tw_adj_inv(&ra, A.t, w), db[j], dj);
            a = tw_axpy(tw_axpy(tw_adj_inv(&ra, A.t, a), db[j], tw_ad(w, dj)), ddb[j], dj);
        }
    }
    rot_quat q;
    (void)rot_i_quat_normalize_near_unit(T.q, &q);
    if (rates) {
        rot_mat3 m = rot_i_mat3_from_quat_unit(q);
        rot_vec3 vw = rot_i_mat3_apply(&m, w.rho);
        rot_vec3 aw = rot_i_mat3_apply(&m, rot_i_add(a.rho, rot_i_cross(w.phi, w.rho)));
        fill_rates(q, w, a, vw, aw, rates);
    }
    if (pose) {
        pose->q = q;
        pose->t = T.t;
    }
}

/* The split position: p = t_i + sum_j b_j dp_j and its time derivatives. */
static void split_position(const rot_pose_bspline *s, const rot_i_bspline_pos *p,
                           const double b[4], const double db[4], const double ddb[4],
                           rot_vec3 *pos, rot_vec3 *vel, rot_vec3 *acc)
{
    size_t i = p->first;
    rot_vec3 x = s->ctrl[i].t, v = rot_i_vec3(0.0, 0.0, 0.0), ac = v;
    for (int j = 1; j <= 3; j++) {
        rot_vec3 dj = s->dp[i + (size_t)j - 1];
        x = rot_i_add(x, rot_i_scale(dj, b[j]));
        v = rot_i_add(v, rot_i_scale(dj, db[j]));
        ac = rot_i_add(ac, rot_i_scale(dj, ddb[j]));
    }
    *pos = x;
    *vel = v;
    *acc = ac;
}

static rot_status eval_split(const rot_pose_bspline *s, const rot_i_bspline_pos *p, double t,
                             rot_pose *pose, rot_pose_bspline_rates *rates)
{
    double b[4], db[4], ddb[4];
    rot_i_bspline_basis(&s->g, p->seg, p->u, p->h, b, db, ddb);
    if (p->clamped)
        for (int j = 0; j < 4; j++)
            db[j] = ddb[j] = 0.0;
    rot_vec3 x, v, ac, om, al;
    split_position(s, p, b, db, ddb, &x, &v, &ac);
    rot_quat q;
    rot_status st = rot_bspline_eval(s->rot, t, &q, rates ? &om : NULL, rates ? &al : NULL);
    if (st != ROT_OK)
        return st;
    if (rates) {
        rot_mat3 m = rot_i_mat3_from_quat_unit(q);
        rot_vec3 vb = rot_i_mat3_apply_t(&m, v);
        rot_vec3 ab = rot_i_sub(rot_i_mat3_apply_t(&m, ac), rot_i_cross(om, vb));
        fill_rates(q, tw(vb, om), tw(ab, al), v, ac, rates);
    }
    if (pose) {
        pose->q = q;
        pose->t = x;
    }
    return ROT_OK;
}

static rot_status eval_at(const rot_pose_bspline *s, const rot_i_bspline_pos *p, double t,
                          rot_pose *pose, rot_pose_bspline_rates *rates)
{
    if (s->mode == ROT_POSE_BSPLINE_SE3) {
        eval_se3(s, p, pose, rates);
        return ROT_OK;
    }
    return eval_split(s, p, t, pose, rates);
}

rot_status rot_pose_bspline_eval(const rot_pose_bspline *s, double t, rot_pose *pose,
                                 rot_pose_bspline_rates *rates)
{
    if (!s)
        return ROT_EINVAL;
    rot_i_bspline_pos p;
    rot_status st = rot_i_bspline_locate(&s->g, t, &p);
    if (st != ROT_OK)
        return st;
    rot_pose x;
    rot_pose_bspline_rates r;
    st = eval_at(s, &p, t, &x, rates ? &r : NULL);
    if (st != ROT_OK)
        return st;
    if (pose)
        *pose = x;
    if (rates)
        *rates = r;
    return ROT_OK;
}

rot_status rot_pose_bspline_eval_n(const rot_pose_bspline *s, const double *t, size_t n,
                                   rot_pose *pose, rot_pose_bspline_rates *rates)
{
    if (!s)
        return ROT_EINVAL;
    if (n == 0)
        return ROT_OK;
    if (!t || !rot_i_size_ok(n, sizeof(rot_pose_bspline_rates)))
        return ROT_EINVAL;
    rot_status st = rot_i_knots_check_n(&s->g.k, t, n);
    if (st != ROT_OK)
        return st;
    rot_i_knots_cursor c;
    rot_i_knots_cursor_init(&c);
    for (size_t k = 0; k < n; k++) {
        rot_i_bspline_pos p;
        size_t seg = rot_i_knots_cursor_seek(&s->g.k, &c, t[k]);
        rot_i_bspline_pos_at(&s->g, seg, t[k], &p);
        rot_pose x;
        rot_pose_bspline_rates r;
        st = eval_at(s, &p, t[k], &x, rates ? &r : NULL);
        if (st != ROT_OK)
            return st; /* not reached: the times were checked */
        if (pose)
            pose[k] = x;
        if (rates)
            rates[k] = r;
    }
    return ROT_OK;
}

/* ---- Jacobians ------------------------------------------------------------- */

typedef struct { double m[6][24]; } pb_m624;

/* c += a x (6x6 times 6x24); c may not alias x. */
static void m6_mul_acc(const rot_i_mat6 *a, const pb_m624 *x, double scale, pb_m624 *c)
{
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 24; j++) {
            double sum = 0.0;
            for (int k = 0; k < 6; k++)
                sum += a->m[i][k] * x->m[k][j];
            c->m[i][j] += scale * sum;
        }
}

static rot_i_mat6 m6_scale(const rot_i_mat6 *a, double s)
{
    rot_i_mat6 r;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            r.m[i][j] = s * a->m[i][j];
    return r;
}

static void jac_se3(const rot_pose_bspline *s, const rot_i_bspline_pos *p, double jpose[6][24],
                    double jvel[6][24], double jacc[6][24])
{
    double b[4], db[4], ddb[4];
    rot_i_bspline_basis(&s->g, p->seg, p->u, p->h, b, db, ddb);
    if (p->clamped)
        for (int j = 0; j < 4; j++)
            db[j] = ddb[j] = 0.0;
    size_t i = p->first;
    pb_m624 th, om, la, nt, no, nl, E, ME;
    memset(&th, 0, sizeof th);
    memset(&om, 0, sizeof om);
    memset(&la, 0, sizeof la);
    for (int k = 0; k < 6; k++)
        th.m[k][k] = 1.0;
    rot_vec3 z = rot_i_vec3(0.0, 0.0, 0.0);
    rot_twist w = tw(z, z), a = w;
    for (int j = 1; j <= 3; j++) {
        rot_twist dj = s->d[i + (size_t)j - 1];
        rot_twist x = tw(rot_i_scale(dj.rho, b[j]), rot_i_scale(dj.phi, b[j]));
        rot_pose A;
        (void)rot_se3_exp(&x, &A);
        rot_mat3 ra = rot_i_mat3_from_quat_unit(A.q);
        rot_mat3 rt = rot_i_mat3_transpose(&ra);
        rot_i_mat6 G = rot_i_se3_adjoint_mat(&rt, rot_i_scale(rot_i_mat3_apply(&rt, A.t), -1.0));
        rot_i_mat6 jri = rot_i_se3_jacobian_left(rot_i_scale(dj.rho, -1.0),
                                                 rot_i_scale(dj.phi, -1.0), 1);
        rot_i_mat6 jli = rot_i_se3_jacobian_left(dj.rho, dj.phi, 1);
        rot_i_mat6 jrb = rot_i_se3_jacobian_left(rot_i_scale(x.rho, -1.0),
                                                 rot_i_scale(x.phi, -1.0), 0);
        rot_i_mat6 M = m6_scale(&jrb, b[j]);
        memset(&E, 0, sizeof E);
        int c0 = 6 * (j - 1), c1 = 6 * j;
        for (int r = 0; r < 6; r++)
            for (int c = 0; c < 6; c++) {
                E.m[r][c0 + c] = -jli.m[r][c];
                E.m[r][c1 + c] = jri.m[r][c];
            }
        memset(&ME, 0, sizeof ME);
        m6_mul_acc(&M, &E, 1.0, &ME);
        /* pose */
        nt = ME;
        m6_mul_acc(&G, &th, 1.0, &nt);
        th = nt;
        /* velocity */
        rot_twist v = tw_adj_inv(&ra, A.t, w);
        rot_twist zz = tw_adj_inv(&ra, A.t, a);
        rot_twist wn = tw_axpy(v, db[j], dj);
        rot_i_mat6 adv = rot_i_se3_ad(v.rho, v.phi);
        memset(&no, 0, sizeof no);
        m6_mul_acc(&G, &om, 1.0, &no);
        m6_mul_acc(&adv, &ME, 1.0, &no);
        for (int r = 0; r < 6; r++)
            for (int c = 0; c < 24; c++)
                no.m[r][c] += db[j] * E.m[r][c];
        /* acceleration */
        rot_i_mat6 adz = rot_i_se3_ad(zz.rho, zz.phi);
        rot_i_mat6 adw = rot_i_se3_ad(wn.rho, wn.phi);
        rot_i_mat6 add = rot_i_se3_ad(dj.rho, dj.phi);
        memset(&nl, 0, sizeof nl);
        m6_mul_acc(&G, &la, 1.0, &nl);
        m6_mul_acc(&adz, &ME, 1.0, &nl);
        m6_mul_acc(&adw, &E, db[j], &nl);
        m6_mul_acc(&add, &no, -db[j], &nl);
        for (int r = 0; r < 6; r++)
            for (int c = 0; c < 24; c++)
                nl.m[r][c] += ddb[j] * E.m[r][c];
        om = no;
        la = nl;
        w = wn;
        a = tw_axpy(tw_axpy(zz, db[j], tw_ad(wn, dj)), ddb[j], dj);
    }
    if (jpose)
        memcpy(jpose, th.m, sizeof th.m);
    if (jvel)
        memcpy(jvel, om.m, sizeof om.m);
    if (jacc)
        memcpy(jacc, la.m, sizeof la.m);
}

static rot_status jac_split(const rot_pose_bspline *s, const rot_i_bspline_pos *p, double t,
                            double jpose[6][24], double jvel[6][24], double jacc[6][24])
{
    double jq[3][12], jw[3][12], ja[3][12];
    size_t first;
    rot_status st = rot_bspline_jacobian(s->rot, t, &first, jq, jw, ja);
    if (st != ROT_OK)
        return st;
    double b[5], db[5], ddb[5];
    rot_i_bspline_basis(&s->g, p->seg, p->u, p->h, b, db, ddb);
    if (p->clamped)
        for (int j = 0; j < 4; j++)
            db[j] = ddb[j] = 0.0;
    b[4] = db[4] = ddb[4] = 0.0;
    double (*outs[3])[24] = {jpose, jvel, jacc};
    double (*rots[3])[12] = {jq, jw, ja};
    const double *bas[3] = {b, db, ddb};
    for (int o = 0; o < 3; o++) {
        if (!outs[o])
            continue;
        double (*J)[24] = outs[o];
        for (int r = 0; r < 6; r++)
            for (int c = 0; c < 24; c++)
                J[r][c] = 0.0;
        for (int k = 0; k < 4; k++) {
            double bk = bas[o][k] - bas[o][k + 1]; /* B_{first+k} or its derivative */
            for (int r = 0; r < 3; r++) {
                J[r][6 * k + r] = bk;
                for (int c = 0; c < 3; c++)
                    J[3 + r][6 * k + 3 + c] = rots[o][r][3 * k + c];
            }
        }
    }
    return ROT_OK;
}

rot_status rot_pose_bspline_jacobian(const rot_pose_bspline *s, double t, size_t *first,
                                     double jpose[6][24], double jvel[6][24], double jacc[6][24])
{
    if (!s || !first)
        return ROT_EINVAL;
    rot_i_bspline_pos p;
    rot_status st = rot_i_bspline_locate(&s->g, t, &p);
    if (st != ROT_OK)
        return st;
    if (s->mode == ROT_POSE_BSPLINE_SE3)
        jac_se3(s, &p, jpose, jvel, jacc);
    else if ((st = jac_split(s, &p, t, jpose, jvel, jacc)) != ROT_OK)
        return st;
    *first = p.first;
    return ROT_OK;
}

/* ---- accessors ------------------------------------------------------------- */

void rot_pose_bspline_domain(const rot_pose_bspline *s, double *t0, double *t1)
{
    if (!s)
        return;
    if (t0)
        *t0 = rot_i_bspline_t0(&s->g);
    if (t1)
        *t1 = rot_i_bspline_t1(&s->g);
}

size_t rot_pose_bspline_control_count(const rot_pose_bspline *s)
{
    return s ? s->g.n_ctrl : 0;
}

rot_pose_bspline_mode rot_pose_bspline_get_mode(const rot_pose_bspline *s)
{
    return s ? s->mode : ROT_POSE_BSPLINE_SPLIT;
}

rot_status rot_pose_bspline_get_control(const rot_pose_bspline *s, rot_pose *ctrl)
{
    if (!s || !ctrl)
        return ROT_EINVAL;
    memcpy(ctrl, s->ctrl, s->g.n_ctrl * sizeof(rot_pose));
    return ROT_OK;
}

rot_status rot_pose_bspline_get_knots(const rot_pose_bspline *s, double *knots)
{
    if (!s || !knots)
        return ROT_EINVAL;
    memcpy(knots, s->g.knots, (s->g.n_ctrl + 4) * sizeof(double));
    return ROT_OK;
}

rot_status rot_pose_bspline_set_extrapolate(rot_pose_bspline *s, rot_curve_extrapolate mode)
{
    if (!s)
        return ROT_EINVAL;
    switch (mode) {
    case ROT_CURVE_EXTRAPOLATE_CLAMP:
    case ROT_CURVE_EXTRAPOLATE_EXTEND:
    case ROT_CURVE_EXTRAPOLATE_ERROR:
    case ROT_CURVE_EXTRAPOLATE_LOOP:
        if (s->rot) {
            rot_status st = rot_bspline_set_extrapolate(s->rot, mode);
            if (st != ROT_OK)
                return st;
        }
        s->g.k.extrapolate = mode;
        return ROT_OK;
    }
    return ROT_EINVAL;
}
