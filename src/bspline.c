/*
 * bspline.c -- the cumulative cubic B-spline on SO(3) (Kim, Kim and Shin
 * 1995): R(t) = P_0 prod_{j=1..3} Exp(Btilde_j(t) d_j) over the four
 * controls P_0..P_3 = ctrl[first..first+3] of the segment holding t, with
 * d_j = Log(P_{j-1}^-1 P_j) (the shorter way, |d_j| <= pi). The basis,
 * knots, segments and extrapolation are bspline_basis.h's; this file is
 * the group part: values, body rates, and the Jacobians of Sommer, Usenko,
 * Schubert, Demmel and Cremers (CVPR 2020).
 */
#include "bspline_basis.h"
#include "internal.h"
#include "so3_coefs.h"

struct rot_bspline {
    rot_i_bspline_grid g; /* knots, segments, extrapolation */
    size_t bytes;
    rot_quat *ctrl;       /* n_ctrl controls, unit, consecutive dots >= 0 */
    rot_vec3 *d;          /* n_ctrl - 1 steps d[i] = Log(ctrl[i]^* ctrl[i+1]) */
    rot_mat3 *jri;        /* n_ctrl - 1 matrices J_r^-1(d[i]) (the Jacobians') */
};

/* ---- creation ------------------------------------------------------------ */

static rot_status create_common(const double *knots, double t0, double dt, const rot_quat *ctrl,
                                size_t n_ctrl, rot_status grid_status, rot_bspline **out)
{
    if (grid_status == ROT_EINVAL)
        return ROT_EINVAL;
    for (size_t k = 0; k < n_ctrl; k++) {
        rot_quat u;
        if (!rot_i_quat_unit_as_given(ctrl[k], &u))
            return ROT_EDOM;
    }
    if (grid_status != ROT_OK)
        return grid_status;
    size_t head = (sizeof(rot_bspline) + 15u) & ~(size_t)15u;
    size_t gb = rot_i_bspline_grid_bytes(knots, n_ctrl);
    if (gb == 0 || !rot_i_size_ok(n_ctrl, sizeof(rot_quat) + sizeof(rot_vec3)))
        return ROT_EINVAL;
    if (!rot_i_size_ok(n_ctrl, sizeof(rot_quat) + sizeof(rot_vec3) + sizeof(rot_mat3)))
        return ROT_EINVAL;
    size_t cb = n_ctrl * sizeof(rot_quat), db = ((n_ctrl - 1) * sizeof(rot_vec3) + 15u) & ~(size_t)15u;
    size_t jb = (n_ctrl - 1) * sizeof(rot_mat3);
    jb = (jb + 15u) & ~(size_t)15u;
    if (gb > SIZE_MAX - head - cb - db - jb)
        return ROT_EINVAL;
    size_t bytes = head + cb + db + jb + gb;
    unsigned char *mem = malloc(bytes);
    if (!mem)
        return ROT_ENOMEM;
    rot_bspline *s = (rot_bspline *)(void *)mem;
    s->bytes = bytes;
    s->ctrl = (rot_quat *)(void *)(mem + head);
    s->d = (rot_vec3 *)(void *)(mem + head + cb);
    s->jri = (rot_mat3 *)(void *)(mem + head + cb + db);
    for (size_t k = 0; k < n_ctrl; k++) {
        rot_quat u = ctrl[k];
        (void)rot_i_quat_unit_as_given(ctrl[k], &u);
        if (k > 0 && rot_i_qdot(s->ctrl[k - 1], u) < 0.0)
            u = rot_i_qneg(u);
        s->ctrl[k] = u;
    }
    for (size_t k = 0; k + 1 < n_ctrl; k++) {
        s->d[k] = rot_i_quat_log(rot_i_qmul(rot_i_qconj(s->ctrl[k]), s->ctrl[k + 1]));
        rot_so3_jacobian_right_inverse(&s->d[k], &s->jri[k]);
    }
    rot_i_bspline_grid_init(&s->g, knots, t0, dt, n_ctrl, ROT_CURVE_EXTRAPOLATE_CLAMP,
                            mem + head + cb + db + jb);
    *out = s;
    return ROT_OK;
}

rot_status rot_bspline_create_uniform(double t0, double dt, const rot_quat *ctrl, size_t n_ctrl,
                                      rot_bspline **out)
{
    if (!ctrl || !out)
        return ROT_EINVAL;
    rot_status st = rot_i_bspline_check_uniform(t0, dt, n_ctrl);
    return create_common(NULL, t0, dt, ctrl, n_ctrl, st, out);
}

rot_status rot_bspline_create(const double *knots, size_t n_knots, const rot_quat *ctrl,
                              rot_bspline **out)
{
    if (!knots || !ctrl || !out)
        return ROT_EINVAL;
    rot_status st = rot_i_bspline_check_knots(knots, n_knots);
    return create_common(knots, 0.0, 0.0, ctrl, n_knots - 4, st, out);
}

void rot_bspline_free(rot_bspline *s)
{
    free(s);
}

/* ---- evaluation ------------------------------------------------------------
 * With A_j = Exp(b_j d_j) (b_j = Btilde_j) and the body rates of the
 * partial products P_0 A_1 .. A_j (Sommer et al. 2020, eqs. 9-10; the
 * recursion of Kim-Kim-Shin differentiated):
 *   omega_j = A_j^T omega_{j-1} + b'_j d_j,
 *   alpha_j = A_j^T alpha_{j-1} + b''_j d_j + omega_j x (b'_j d_j),
 * omega_0 = alpha_0 = 0; omega = omega_3, alpha = alpha_3 (d/dt Exp(b d) =
 * Exp(b d) [b' d]x since d is fixed). */
static void seg_eval(const rot_bspline *s, const rot_i_bspline_pos *p, rot_quat *q,
                     rot_vec3 *omega, rot_vec3 *alpha)
{
    if (p->clamped)
        omega = alpha = NULL;
    double b[4], db[4], ddb[4];
    rot_i_bspline_basis(&s->g, p->seg, p->u, p->h, b, (omega || alpha) ? db : NULL,
                        alpha ? ddb : NULL);
    size_t i = p->first;
    rot_quat r = s->ctrl[i];
    rot_vec3 w = rot_i_vec3(0.0, 0.0, 0.0), a = w;
    for (int j = 1; j <= 3; j++) {
        rot_vec3 dj = s->d[i + (size_t)j - 1];
        rot_quat A = rot_i_quat_exp(rot_i_scale(dj, b[j]));
        r = rot_i_qmul(r, A);
        if (omega || alpha) {
            rot_vec3 v = rot_i_scale(dj, db[j]);
            if (j == 1) {
                w = v;
                if (alpha)
                    a = rot_i_scale(dj, ddb[j]);
                continue;
            }
            rot_mat3 M = rot_i_mat3_from_quat_unit(A);
            w = rot_i_add(rot_i_mat3_apply_t(&M, w), v);
            if (alpha)
                a = rot_i_add(rot_i_add(rot_i_mat3_apply_t(&M, a), rot_i_scale(dj, ddb[j])),
                              rot_i_cross(w, v));
        }
    }
    (void)rot_i_quat_normalize_near_unit(r, q);
    if (omega)
        *omega = w;
    if (alpha)
        *alpha = a;
}

rot_status rot_bspline_eval(const rot_bspline *s, double t, rot_quat *q, rot_vec3 *omega,
                            rot_vec3 *alpha)
{
    if (!s || !q)
        return ROT_EINVAL;
    rot_i_bspline_pos p;
    rot_status st = rot_i_bspline_locate(&s->g, t, &p);
    if (st != ROT_OK)
        return st;
    rot_quat qq;
    rot_vec3 w, a;
    seg_eval(s, &p, &qq, omega ? &w : NULL, alpha ? &a : NULL);
    if (p.clamped)
        w = a = rot_i_vec3(0.0, 0.0, 0.0);
    *q = qq;
    if (omega)
        *omega = w;
    if (alpha)
        *alpha = a;
    return ROT_OK;
}

rot_status rot_bspline_eval_n(const rot_bspline *s, const double *t, size_t n, rot_quat *q,
                              rot_vec3 *omega, rot_vec3 *alpha)
{
    if (!s)
        return ROT_EINVAL;
    if (n == 0)
        return ROT_OK;
    if (!t || !q || !rot_i_size_ok(n, sizeof(rot_quat)))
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
        rot_vec3 w, a;
        seg_eval(s, &p, &q[k], omega ? &w : NULL, alpha ? &a : NULL);
        if (p.clamped)
            w = a = rot_i_vec3(0.0, 0.0, 0.0);
        if (omega)
            omega[k] = w;
        if (alpha)
            alpha[k] = a;
    }
    return ROT_OK;
}

/* ---- Jacobians ----------------------------------------------------------- */

/* rot_mat3 itself, so that rot_i_mat3_mul (numerics.h) applies */
typedef rot_mat3 m3;

static m3 m3_of(const rot_mat3 *r)
{
    m3 o;
    memcpy(o.m, r->m, sizeof o.m);
    return o;
}

/* a^T b */
static m3 m3_tmul(const m3 *a, const m3 *b)
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a->m[0][i] * b->m[0][j] + a->m[1][i] * b->m[1][j] + a->m[2][i] * b->m[2][j];
    return r;
}

/* a b^T */
static m3 m3_mult(const m3 *a, const m3 *b)
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a->m[i][0] * b->m[j][0] + a->m[i][1] * b->m[j][1] + a->m[i][2] * b->m[j][2];
    return r;
}

/* [v]x a */
static m3 m3_skew_mul(rot_vec3 v, const m3 *a)
{
    m3 r;
    for (int j = 0; j < 3; j++) {
        rot_vec3 c = rot_i_cross(v, rot_i_vec3(a->m[0][j], a->m[1][j], a->m[2][j]));
        r.m[0][j] = c.x;
        r.m[1][j] = c.y;
        r.m[2][j] = c.z;
    }
    return r;
}

/* s a + t b */
static m3 m3_comb(double s, const m3 *a, double t, const m3 *b)
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = s * a->m[i][j] + t * b->m[i][j];
    return r;
}

static void m3_store(const m3 *a, double out[3][12], int block)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[i][3 * block + j] = a->m[i][j];
}

/* The derivatives, written out for right perturbations P_k Exp(delta_k)
 * (the scheme of Sommer et al. 2020, Sec. 4: one forward pass for the
 * rates, one backward pass for the suffix rotations, so the cost is linear
 * in the order). With S_m = A_{m+1} .. A_3 (S_3 = I), W_m = A_m^T
 * omega_{m-1}, X_m = A_m^T alpha_{m-1}:
 *   d_m moves by J_r^-1(d_m) delta_m - J_l^-1(d_m) delta_{m-1}, and
 *   J_l^-1(d) = J_r^-1(d) Exp(d)^T;
 *   R(t) moves by R Exp(eps), eps = S_0^T delta_0
 *       + sum_m S_m^T b_m J_r(b_m d_m) (d_m's move);
 *   d omega / d d_m = S_m^T G_m, G_m = b'_m I + b_m [W_m]x J_r(b_m d_m);
 *   d alpha / d d_m = S_m^T (b''_m I + b'_m [omega_m]x
 *       + b_m [X_m]x J_r(b_m d_m)) - [omega - S_m^T W_m]x S_m^T G_m
 * (the last term collects the omega_j x b'_j d_j of every later factor:
 * sum_{j >= m} b'_j S_j^T d_j = omega - S_m^T W_m). H_m = (d . / d d_m)
 * J_r^-1(d_m); block k of the result is H_k - H_{k+1} Exp(d_{k+1})^T
 * (plus S_0^T for R at k = 0). */
rot_status rot_bspline_jacobian(const rot_bspline *s, double t, size_t *first, double jq[3][12],
                                double jomega[3][12], double jalpha[3][12])
{
    if (!s || !first)
        return ROT_EINVAL;
    rot_i_bspline_pos p;
    rot_status st = rot_i_bspline_locate(&s->g, t, &p);
    if (st != ROT_OK)
        return st;
    double b[4], db[4], ddb[4];
    rot_i_bspline_basis(&s->g, p.seg, p.u, p.h, b, db, ddb);
    if (p.clamped)
        for (int j = 0; j < 4; j++)
            db[j] = ddb[j] = 0.0;
    size_t i = p.first;
    rot_vec3 d[4], W[4], X[4], om[4];
    m3 A[4], JJ[4], Jri[4], E[4];
    rot_vec3 w = rot_i_vec3(0.0, 0.0, 0.0), a = w;
    for (int m = 1; m <= 3; m++) {
        d[m] = s->d[i + (size_t)m - 1];
        rot_vec3 v = rot_i_scale(d[m], b[m]);
        /* Exp(v) and the coefficients of J_r(v) from one half-angle pair */
        double sh, ch;
        rot_i_half_sinc_cos(v, &sh, &ch);
        rot_quat Aq = rot_i_quat(0.5 * sh * v.x, 0.5 * sh * v.y, 0.5 * sh * v.z, ch);
        rot_mat3 R = rot_i_mat3_from_quat_unit(Aq);
        A[m] = m3_of(&R);
        /* Exp(d_m) = P_{m-1}^-1 P_m (to rounding) */
        rot_mat3 Re = rot_i_mat3_from_quat_unit(
            rot_i_qmul(rot_i_qconj(s->ctrl[i + (size_t)m - 1]), s->ctrl[i + (size_t)m]));
        E[m] = m3_of(&Re);
        const rot_mat3 Ji = s->jri[i + (size_t)m - 1];
        Jri[m] = m3_of(&Ji);
        /* J_r(b_m d_m) J_r^-1(d_m), column by column */
        rot_i_so3_coefs c = rot_i_so3_coefs_half(rot_i_norm3(v), sh, ch, ROT_I_SO3_GAMMA);
        for (int col = 0; col < 3; col++) {
            rot_vec3 x = rot_i_vec3(Ji.m[0][col], Ji.m[1][col], Ji.m[2][col]);
            rot_vec3 y = rot_i_so3_jr_apply(v, &c, x);
            JJ[m].m[0][col] = y.x;
            JJ[m].m[1][col] = y.y;
            JJ[m].m[2][col] = y.z;
        }
        rot_vec3 dv = rot_i_scale(d[m], db[m]);
        W[m] = rot_i_mat3_apply_t(&R, w);
        X[m] = rot_i_mat3_apply_t(&R, a);
        w = rot_i_add(W[m], dv);
        a = rot_i_add(rot_i_add(X[m], rot_i_scale(d[m], ddb[m])), rot_i_cross(w, dv));
        om[m] = w;
    }
    /* suffix rotations: St[m] = S_m^T */
    m3 S[4];
    memset(&S[3], 0, sizeof S[3]);
    S[3].m[0][0] = S[3].m[1][1] = S[3].m[2][2] = 1.0;
    for (int m = 2; m >= 0; m--)
        S[m] = rot_i_mat3_mul(&A[m + 1], &S[m + 1]);
    m3 Hq[4], Hw[4], Ha[4];
    for (int m = 1; m <= 3; m++) {
        m3 t1 = m3_tmul(&S[m], &JJ[m]);
        Hq[m] = m3_comb(b[m], &t1, 0.0, &t1);
        if (jomega || jalpha) {
            m3 sk = m3_skew_mul(W[m], &JJ[m]);
            m3 G = m3_comb(db[m], &Jri[m], b[m], &sk);
            Hw[m] = m3_tmul(&S[m], &G);
        }
        if (jalpha) {
            m3 s1 = m3_skew_mul(om[m], &Jri[m]);
            m3 s2 = m3_skew_mul(X[m], &JJ[m]);
            m3 inner = m3_comb(ddb[m], &Jri[m], db[m], &s1);
            inner = m3_comb(1.0, &inner, b[m], &s2);
            m3 t2 = m3_tmul(&S[m], &inner);
            /* S_m^T W_m */
            rot_vec3 stw = rot_i_vec3(
                S[m].m[0][0] * W[m].x + S[m].m[1][0] * W[m].y + S[m].m[2][0] * W[m].z,
                S[m].m[0][1] * W[m].x + S[m].m[1][1] * W[m].y + S[m].m[2][1] * W[m].z,
                S[m].m[0][2] * W[m].x + S[m].m[1][2] * W[m].y + S[m].m[2][2] * W[m].z);
            m3 t3 = m3_skew_mul(rot_i_sub(om[3], stw), &Hw[m]);
            Ha[m] = m3_comb(1.0, &t2, -1.0, &t3);
        }
    }
    m3 *H[3] = {Hq, Hw, Ha};
    double (*outs[3])[12] = {jq, jomega, jalpha};
    for (int y = 0; y < 3; y++) {
        if (!outs[y])
            continue;
        for (int k = 0; k <= 3; k++) {
            m3 J;
            if (k >= 1)
                J = H[y][k];
            else
                memset(&J, 0, sizeof J);
            if (k <= 2) {
                m3 tk = m3_mult(&H[y][k + 1], &E[k + 1]);
                J = m3_comb(1.0, &J, -1.0, &tk);
            }
            if (y == 0 && k == 0) {
                m3 st0;
                for (int r = 0; r < 3; r++)
                    for (int c = 0; c < 3; c++)
                        st0.m[r][c] = S[0].m[c][r];
                J = m3_comb(1.0, &J, 1.0, &st0);
            }
            m3_store(&J, outs[y], k);
        }
    }
    *first = i;
    return ROT_OK;
}

/* ---- accessors ------------------------------------------------------------ */

void rot_bspline_domain(const rot_bspline *s, double *t0, double *t1)
{
    if (!s)
        return;
    if (t0)
        *t0 = rot_i_bspline_t0(&s->g);
    if (t1)
        *t1 = rot_i_bspline_t1(&s->g);
}

size_t rot_bspline_control_count(const rot_bspline *s)
{
    return s ? s->g.n_ctrl : 0;
}

rot_status rot_bspline_get_control(const rot_bspline *s, rot_quat *ctrl)
{
    if (!s || !ctrl)
        return ROT_EINVAL;
    memcpy(ctrl, s->ctrl, s->g.n_ctrl * sizeof(rot_quat));
    return ROT_OK;
}

rot_status rot_bspline_get_knots(const rot_bspline *s, double *knots)
{
    if (!s || !knots)
        return ROT_EINVAL;
    memcpy(knots, s->g.knots, (s->g.n_ctrl + 4) * sizeof(double));
    return ROT_OK;
}

rot_status rot_bspline_set_extrapolate(rot_bspline *s, rot_curve_extrapolate mode)
{
    if (!s)
        return ROT_EINVAL;
    switch (mode) {
    case ROT_CURVE_EXTRAPOLATE_CLAMP:
    case ROT_CURVE_EXTRAPOLATE_EXTEND:
    case ROT_CURVE_EXTRAPOLATE_ERROR:
    case ROT_CURVE_EXTRAPOLATE_LOOP:
        s->g.k.extrapolate = mode;
        return ROT_OK;
    }
    return ROT_EINVAL;
}
