/*
 * curve_spline.c -- the Park-Ravani cubic kinds: SPLINE (globally solved,
 * C2: knot rates from a block-tridiagonal Newton/Thomas solve) and
 * SPLINE_RECURSIVE (the paper's own forward recursion).
 *
 * Reference: F. C. Park, B. Ravani, "Smooth invariant interpolation of
 * rotations", ACM Trans. Graphics 16(3), 1997 (segments
 * R_{i-1} exp([a t^3 + b t^2 + c t]x), velocity and acceleration continuity
 * through dexp).
 *
 * Notation (the papers'): step k joins key k-1 to key k (it is segment
 * k - 1 of knots.h), h_k = t_k - t_{k-1}, phi_k = log(q_{k-1}^* q_k).
 * Body angular velocity omega = 2 vec(q^* dq/dt), acceleration alpha =
 * d omega/dt = 2 vec(q^* d^2q/dt^2) (the product dq^* dq is real).
 *
 * Segment data (both kinds): phi, b, c (9 doubles), a = phi - b - c.
 * Build work (SPLINE): the knot rates and the block solver's y_k (3
 * doubles per key each; PERIODIC 9 more for the border columns); the
 * solver's G_k blocks use the segment storage before the coefficients.
 */
#include "curve_kind.h"
#include "so3_coefs.h"
#include "simd/quat4.h"
#include "simd/trig_lanes.h"

/* The SO(3) coefficients beta, gamma, dbeta = beta'/th, dgamma = gamma'/th
 * and d come from the one family in so3_coefs.h (series and thresholds
 * there). */
typedef rot_i_so3_coefs so3_coefs;

/* J_r(phi) x and the quadratic term of the acceleration: so3_coefs.h's
 * rot_i_so3_jr_apply and rot_i_so3_jr_dir_quad (shared with squad). */

/* ======================================================================
 * Matrices 3x3 (small helpers for the block solver)
 * ==================================================================== */

typedef struct m3 { double a[9]; } m3;

static inline m3 m3_zero(void)
{
    m3 m;
    memset(&m, 0, sizeof m);
    return m;
}

/* Written out (the same sums in the same order as the loop form): -O2
 * does not fully unroll the nested loop, and its index arithmetic was a
 * visible part of the spline build. */
static inline m3 m3_mul(const m3 *x, const m3 *y)
{
    const double *a = x->a, *b = y->a;
    m3 r;
    r.a[0] = a[0] * b[0] + a[1] * b[3] + a[2] * b[6];
    r.a[1] = a[0] * b[1] + a[1] * b[4] + a[2] * b[7];
    r.a[2] = a[0] * b[2] + a[1] * b[5] + a[2] * b[8];
    r.a[3] = a[3] * b[0] + a[4] * b[3] + a[5] * b[6];
    r.a[4] = a[3] * b[1] + a[4] * b[4] + a[5] * b[7];
    r.a[5] = a[3] * b[2] + a[4] * b[5] + a[5] * b[8];
    r.a[6] = a[6] * b[0] + a[7] * b[3] + a[8] * b[6];
    r.a[7] = a[6] * b[1] + a[7] * b[4] + a[8] * b[7];
    r.a[8] = a[6] * b[2] + a[7] * b[5] + a[8] * b[8];
    return r;
}

static inline rot_vec3 m3_apply(const m3 *x, rot_vec3 v)
{
    return rot_i_vec3(x->a[0] * v.x + x->a[1] * v.y + x->a[2] * v.z,
                      x->a[3] * v.x + x->a[4] * v.y + x->a[5] * v.z,
                      x->a[6] * v.x + x->a[7] * v.y + x->a[8] * v.z);
}

static inline m3 m3_axpy(double s, const m3 *x, const m3 *y) /* s x + y */
{
    const double *a = x->a, *b = y->a;
    m3 r;
    r.a[0] = s * a[0] + b[0];
    r.a[1] = s * a[1] + b[1];
    r.a[2] = s * a[2] + b[2];
    r.a[3] = s * a[3] + b[3];
    r.a[4] = s * a[4] + b[4];
    r.a[5] = s * a[5] + b[5];
    r.a[6] = s * a[6] + b[6];
    r.a[7] = s * a[7] + b[7];
    r.a[8] = s * a[8] + b[8];
    return r;
}

static inline void m3_scale_to(double s, const m3 *x, m3 *out) /* out = s x */
{
    const double *a = x->a;
    out->a[0] = s * a[0];
    out->a[1] = s * a[1];
    out->a[2] = s * a[2];
    out->a[3] = s * a[3];
    out->a[4] = s * a[4];
    out->a[5] = s * a[5];
    out->a[6] = s * a[6];
    out->a[7] = s * a[7];
    out->a[8] = s * a[8];
}

/* Inverse by the adjugate; returns 0 if singular or not finite. */
static int m3_inverse(const m3 *x, m3 *out)
{
    const double *a = x->a;
    double c00 = a[4] * a[8] - a[5] * a[7];
    double c01 = a[5] * a[6] - a[3] * a[8];
    double c02 = a[3] * a[7] - a[4] * a[6];
    double det = a[0] * c00 + a[1] * c01 + a[2] * c02;
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return 0;
    double id = 1.0 / det;
    out->a[0] = c00 * id;
    out->a[1] = (a[2] * a[7] - a[1] * a[8]) * id;
    out->a[2] = (a[1] * a[5] - a[2] * a[4]) * id;
    out->a[3] = c01 * id;
    out->a[4] = (a[0] * a[8] - a[2] * a[6]) * id;
    out->a[5] = (a[2] * a[3] - a[0] * a[5]) * id;
    out->a[6] = c02 * id;
    out->a[7] = (a[1] * a[6] - a[0] * a[7]) * id;
    out->a[8] = (a[0] * a[4] - a[1] * a[3]) * id;
    return 1;
}

/* ======================================================================
 * The globally solved Park-Ravani spline
 *
 * Unknowns: the body rates omega_k at the knots. On segment i, with
 * v_i = h_i J_r(phi_i)^-1 omega_i (rate at the end in tau units) and
 * c_i = h_i omega_{i-1}, the cubic through both keys with those end rates
 * (Park-Ravani's velocity conditions) is
 *   a_i = v_i + c_i - 2 phi_i,  b_i = 3 phi_i - 2 c_i - v_i,
 * and its accelerations at the ends are (using J_r(phi) phi = phi)
 *   alpha(t_{i-1}+) = 2 b_i / h_i^2
 *                   = 6 phi_i/h_i^2 - (4 omega_{i-1} + 2 J_r^-1 omega_i)/h_i,
 *   alpha(t_i-)     = (J_r (6 a_i + 2 b_i) + Q_i(v_i)) / h_i^2
 *                   = (2 J_r omega_{i-1} + 4 omega_i)/h_i - 6 phi_i/h_i^2
 *                     + Q_i(v_i)/h_i^2.
 * Row k of the system is F_k = alpha(t_k-) - alpha(t_k+) = 0 (natural ends:
 * the missing side is 0, so alpha = 0 there), block tridiagonal in omega:
 *   (2/h_k) J_k w_{k-1} + 4 (1/h_k + 1/h_{k+1}) w_k + (2/h_{k+1}) J_{k+1}^-1
 *   w_{k+1} + Q_k(h_k J_k^-1 w_k)/h_k^2 = 6 phi_k/h_k^2 + 6 phi_{k+1}/h_{k+1}^2,
 * the exact analogue of the scalar spline's slope equations (Q vanishes
 * when all steps share one axis). The linear part is strictly diagonally
 * dominant (|J_r| <= 1, |J_r^-1| <= pi/2 for |phi| <= pi, against 4/h), so
 * the block Thomas sweep needs no pivoting. Q is quadratic, so Newton's
 * method from omega = 0 (whose first step is the linearised solve)
 * converges quadratically; its Jacobian adds
 * (1/h_k) M_k(v_k) J_k^-1 to the diagonal block, M(v) d = dJ_r[d] v +
 * dJ_r[v] d.
 * ==================================================================== */

typedef struct seg_geom {
    rot_vec3 phi;
    double h, ih; /* h and 1/h (so a Newton step divides nothing) */
    so3_coefs c;  /* at |phi|, with d: J_r^-1 = I + [phi]/2 + d [phi]^2 */
} seg_geom;   /* 10 doubles, rebuilt from the step and the times when needed
                  (spline_geom; the 3x3 blocks too): computing them costs less
                  than storing them for long curves (memory, page faults) */

static inline rot_vec3 jri_apply(const seg_geom *g, rot_vec3 x)
{
    rot_vec3 px = rot_i_cross(g->phi, x);
    rot_vec3 ppx = rot_i_cross(g->phi, px);
    return rot_i_vec3(x.x + 0.5 * px.x + g->c.d * ppx.x, x.y + 0.5 * px.y + g->c.d * ppx.y,
                      x.z + 0.5 * px.z + g->c.d * ppx.z);
}

/* I + s1 [p]x + s2 [p]x^2. */
static m3 m3_series(rot_vec3 p, double s1, double s2)
{
    double xx = p.x * p.x, yy = p.y * p.y, zz = p.z * p.z;
    m3 j;
    j.a[0] = 1.0 - s2 * (yy + zz);
    j.a[4] = 1.0 - s2 * (xx + zz);
    j.a[8] = 1.0 - s2 * (xx + yy);
    j.a[1] = s2 * p.x * p.y - s1 * p.z;
    j.a[3] = s2 * p.x * p.y + s1 * p.z;
    j.a[2] = s2 * p.x * p.z + s1 * p.y;
    j.a[6] = s2 * p.x * p.z - s1 * p.y;
    j.a[5] = s2 * p.y * p.z - s1 * p.x;
    j.a[7] = s2 * p.y * p.z + s1 * p.x;
    return j;
}

/* M(v), the derivative of Q(v) (M(v) d = dJ_r[d] v + dJ_r[v] d):
 *   M = u phi^T + (phi.v)(-dbeta [phi]x + dgamma [phi]x^2)
 *       + gamma ([v]x [phi]x - [phi x v]x),
 * u = -dbeta phi x v + dgamma phi x (phi x v). With [v]x[phi]x =
 * phi v^T - (v.phi) I and [phi]x^2 = phi phi^T - |phi|^2 I, every term is a
 * rank-one or skew matrix, built entry by entry. */
static m3 jr_dir_quad_jacobian(const seg_geom *g, rot_vec3 v)
{
    rot_vec3 p = g->phi;
    const so3_coefs *c = &g->c;
    rot_vec3 pv = rot_i_cross(p, v);
    rot_vec3 ppv = rot_i_cross(p, pv);
    rot_vec3 u = rot_i_add(rot_i_scale(pv, -c->dbeta), rot_i_scale(ppv, c->dgamma));
    double pd = rot_i_dot3(p, v);
    double sk = -pd * c->dbeta;              /* coefficient of [phi]x */
    double pp = pd * c->dgamma;              /* coefficient of phi phi^T */
    double diag = -pp * rot_i_dot3(p, p) - c->gamma * pd;
    /* entry (i, j): u_i phi_j + (pp phi_i) phi_j + (gamma phi_i) v_j, row by
     * row (written out: the loop form was not unrolled) */
    double gm = c->gamma, ux = u.x, uy = u.y, uz = u.z;
    double px = pp * p.x, py = pp * p.y, pz = pp * p.z;
    double gx = gm * p.x, gy = gm * p.y, gz = gm * p.z;
    m3 m;
    m.a[0] = ux * p.x + px * p.x + gx * v.x;
    m.a[1] = ux * p.y + px * p.y + gx * v.y;
    m.a[2] = ux * p.z + px * p.z + gx * v.z;
    m.a[3] = uy * p.x + py * p.x + gy * v.x;
    m.a[4] = uy * p.y + py * p.y + gy * v.y;
    m.a[5] = uy * p.z + py * p.z + gy * v.z;
    m.a[6] = uz * p.x + pz * p.x + gz * v.x;
    m.a[7] = uz * p.y + pz * p.y + gz * v.y;
    m.a[8] = uz * p.z + pz * p.z + gz * v.z;
    /* skew part: sk [phi]x - gamma [phi x v]x */
    rot_vec3 sv = rot_i_sub(rot_i_scale(p, sk), rot_i_scale(pv, c->gamma));
    m.a[1] -= sv.z; m.a[3] += sv.z;
    m.a[2] += sv.y; m.a[6] -= sv.y;
    m.a[5] -= sv.x; m.a[7] += sv.x;
    m.a[0] += diag; m.a[4] += diag; m.a[8] += diag;
    return m;
}

/* The geometry of the last few segments used (direct mapped by i mod 4:
 * the two segments of a row, k and k + 1, never evict each other). */
#define SPLINE_GEOM_SLOTS 4
typedef struct geom_cache {
    size_t idx[SPLINE_GEOM_SLOTS]; /* segment held, 0 for none */
    seg_geom g[SPLINE_GEOM_SLOTS];
} geom_cache;

typedef struct spline_sys {
    size_t n;              /* keys */
    size_t rows;           /* unknown knot rates: n, or n-1 when periodic */
    rot_curve_end end;
    rot_vec3 w_start, w_end;
    const double *t;       /* the knot times */
    const rot_vec3 *phi;   /* phi[i], the step of segment i = 1..n-1 */
    geom_cache *cache;     /* spline_geom's */
    double lambda;         /* weight of the quadratic term (homotopy), 1 at the end */
    m3 *G;                 /* n-1 blocks G_k of the Thomas sweep (the curve's own
                              segment storage, free until the coefficients are
                              written) */
    m3 *Sx;                /* S_k^-1 of the (at most two) chain rows without a
                              C_k block: Sx[0] row 0, Sx[1] the last row */
    m3 *Z;                 /* PERIODIC: the border columns Z_k (9 doubles per row) */
} spline_sys;

/* Segment i's geometry (1 <= i <= n-1): phi_i, h_i = t_i - t_{i-1}, 1/h_i
 * and the coefficients at |phi_i|, computed on a cache miss. The pointer
 * stays valid until the next call. */
static const seg_geom *spline_geom(const spline_sys *s, size_t i)
{
    geom_cache *gc = s->cache;
    size_t j = i % SPLINE_GEOM_SLOTS;
    seg_geom *g = &gc->g[j];
    if (gc->idx[j] != i) {
        g->phi = s->phi[i];
        g->h = s->t[i] - s->t[i - 1];
        g->ih = 1.0 / g->h;
        g->c = rot_i_so3_coefs_vec(g->phi, ROT_I_SO3_GAMMA | ROT_I_SO3_DERIV | ROT_I_SO3_D);
        gc->idx[j] = i;
    }
    return g;
}

/* Row k's neighbours: the segment ending at knot k (lseg, 0 if none), the
 * one starting there (rseg, 0 if none), and the unknowns they couple to
 * (cyclic for PERIODIC). clamped: row k is w_k = given. */
typedef struct row_info {
    size_t lseg, rseg, kl, kr;
    int clamped;
} row_info;

static inline row_info spline_row_info(const spline_sys *s, size_t k)
{
    size_t n = s->n, rows = s->rows;
    row_info r;
    r.clamped = s->end == ROT_CURVE_END_CLAMPED && (k == 0 || k == n - 1);
    if (s->end == ROT_CURVE_END_PERIODIC) {
        r.lseg = k == 0 ? n - 1 : k;
        r.rseg = k + 1;
        r.kl = k == 0 ? rows - 1 : k - 1;
        r.kr = k + 1 == rows ? 0 : k + 1;
    } else {
        r.lseg = k;
        r.rseg = k + 1 <= n - 1 ? k + 1 : 0;
        r.kl = k > 0 ? k - 1 : 0;
        r.kr = k + 1;
    }
    return r;
}

/* Residual F_k of row k at the rates w (and, if B is not NULL, the
 * diagonal Jacobian block B_k; the off-diagonal blocks are constant:
 * A_k = (2/h) J_r(phi_lseg), C_k = (2/h) J_r^-1(phi_rseg)). */
/* J_r^-1(phi_seg) w_widx from the previous row (rows are visited in
 * order: row k's right product is row k+1's left one). */
typedef struct row_cache {
    size_t seg, widx;
    rot_vec3 u;
    int valid;
} row_cache;

static rot_vec3 spline_row(const spline_sys *s, size_t k, const rot_vec3 *w, m3 *B,
                           row_cache *cache)
{
    row_info r = spline_row_info(s, k);
    if (r.clamped) {
        if (B) {
            memset(B, 0, sizeof *B);
            B->a[0] = B->a[4] = B->a[8] = 1.0;
        }
        cache->valid = 0;
        return rot_i_sub(w[k], k == 0 ? s->w_start : s->w_end);
    }
    rot_vec3 f = rot_i_vec3(0.0, 0.0, 0.0);
    double diag = 0.0;
    if (B)
        memset(B, 0, sizeof *B);
    if (r.lseg) {
        const seg_geom *g = spline_geom(s, r.lseg);
        double ih = g->ih;
        rot_vec3 jw = (cache->valid && cache->seg == r.lseg && cache->widx == k)
                          ? cache->u
                          : jri_apply(g, w[k]);
        rot_vec3 v = rot_i_scale(jw, g->h);
        /* (2/h) J w_{k-1} + (4/h) w_k + (lambda Q(v) - 6 phi)/h^2 */
        f = rot_i_add(rot_i_scale(rot_i_so3_jr_apply(g->phi, &g->c, w[r.kl]), 2.0 * ih),
                      rot_i_scale(w[k], 4.0 * ih));
        f = rot_i_add(f, rot_i_scale(rot_i_sub(rot_i_scale(rot_i_so3_jr_dir_quad(g->phi, &g->c, v), s->lambda),
                                               rot_i_scale(g->phi, 6.0)), ih * ih));
        /* M(0) = 0 (the first step, from w = 0): nothing to add */
        if (B && s->lambda != 0.0 && (v.x != 0.0 || v.y != 0.0 || v.z != 0.0)) {
            m3 M = jr_dir_quad_jacobian(g, v);
            m3 Ji = m3_series(g->phi, 0.5, g->c.d);
            m3 MJi = m3_mul(&M, &Ji);
            *B = m3_axpy(ih * s->lambda, &MJi, B);
        }
        diag += 4.0 * ih;
    }
    if (r.rseg) {
        const seg_geom *g = spline_geom(s, r.rseg);
        double ih = g->ih;
        /* (4/h) w_k + (2/h) J^-1 w_{k+1} - 6 phi/h^2 */
        f = rot_i_add(f, rot_i_scale(w[k], 4.0 * ih));
        rot_vec3 jw = jri_apply(g, w[r.kr]);
        cache->seg = r.rseg;
        cache->widx = r.kr;
        cache->u = jw;
        cache->valid = 1;
        f = rot_i_add(f, rot_i_scale(jw, 2.0 * ih));
        f = rot_i_sub(f, rot_i_scale(g->phi, 6.0 * ih * ih));
        diag += 4.0 * ih;
    }
    if (B) {
        B->a[0] += diag;
        B->a[4] += diag;
        B->a[8] += diag;
    }
    return f;
}

/* A_k = (2/h_k) J_r(phi_k) into *A; returns A, or NULL if the row has no
 * left neighbour. */
static inline const m3 *row_A(const spline_sys *s, const row_info *r, m3 *A)
{
    if (r->clamped || !r->lseg)
        return NULL;
    const seg_geom *g = spline_geom(s, r->lseg);
    m3 J = m3_series(g->phi, -g->c.beta, g->c.gamma);
    m3_scale_to(2.0 * g->ih, &J, A); /* 2 (1/h) = 2/h exactly */
    return A;
}

/* C_k = (2/h_{k+1}) J_r^-1(phi_{k+1}) into *C; returns C, or NULL if the
 * row has no right neighbour. */
static inline const m3 *row_C(const spline_sys *s, const row_info *r, m3 *C)
{
    if (r->clamped || !r->rseg)
        return NULL;
    const seg_geom *g = spline_geom(s, r->rseg);
    m3 Ji = m3_series(g->phi, 0.5, g->c.d);
    m3_scale_to(2.0 * g->ih, &Ji, C);
    return C;
}

static inline double vec_maxabs(rot_vec3 d)
{
    double a = fabs(d.x), b = fabs(d.y), c = fabs(d.z);
    double m = a > b ? a : b;
    return m > c ? m : c; /* a NaN propagates through the isfinite check of the caller */
}

/* One step for the non-periodic system: solve J dw = -F by the block
 * Thomas sweep (S_k = B_k - A_k G_{k-1}, G_k = S_k^-1 C_k, y_k = S_k^-1
 * (r_k - A_k y_{k-1})), then w += dw; *step = max |dw|. With refactor the
 * Jacobian is evaluated at w and its factors G_k are stored in s->G;
 * without, the stored factors are reused (a simplified Newton step: only
 * the residual is new), S_k^-1 applied as G_k C_k^-1, C_k^-1 = (h/2)
 * J_r(phi) (no S_k^-1 is stored but the two of rows without C_k, s->Sx).
 * work: 3 doubles per row (y_k). Returns 0 on a singular block or a
 * non-finite step. */
static int spline_step_chain(const spline_sys *s, rot_vec3 *w, double *work, int refactor,
                             double *step)
{
    size_t rows = s->rows;
    m3 *G = s->G; /* G[k] for k < rows - 1 (the last row has no C) */
    rot_vec3 *y = (rot_vec3 *)(void *)work;
    row_cache cache = {0, 0, {0.0, 0.0, 0.0}, 0};
    for (size_t k = 0; k < rows; k++) {
        row_info ri = spline_row_info(s, k);
        int has_a = k > 0 && !ri.clamped && ri.lseg;
        m3 B;
        rot_vec3 r = rot_i_scale(spline_row(s, k, w, refactor ? &B : NULL, &cache), -1.0);
        if (has_a) { /* r -= A_k y_{k-1}, A_k = (2/h) J_r(phi) */
            const seg_geom *g = spline_geom(s, ri.lseg);
            r = rot_i_sub(r, rot_i_scale(rot_i_so3_jr_apply(g->phi, &g->c, y[k - 1]), 2.0 * g->ih));
        }
        int has_c = !ri.clamped && ri.rseg;
        if (refactor) {
            m3 Am, Cm, Si;
            const m3 *C = row_C(s, &ri, &Cm);
            if (has_a) {
                row_A(s, &ri, &Am);
                m3 AG = m3_mul(&Am, &G[k - 1]);
                B = m3_axpy(-1.0, &AG, &B);
            }
            if (!m3_inverse(&B, &Si))
                return 0;
            if (k + 1 < rows)
                G[k] = C ? m3_mul(&Si, C) : m3_zero();
            if (!C)
                s->Sx[k == 0 ? 0 : 1] = Si;
            y[k] = m3_apply(&Si, r);
        } else if (has_c) {
            const seg_geom *g = spline_geom(s, ri.rseg);
            y[k] = m3_apply(&G[k], rot_i_scale(rot_i_so3_jr_apply(g->phi, &g->c, r), 0.5 * g->h));
        } else {
            y[k] = m3_apply(&s->Sx[k == 0 ? 0 : 1], r);
        }
    }
    double mx = 0.0;
    rot_vec3 next = rot_i_vec3(0.0, 0.0, 0.0);
    for (size_t k = rows; k-- > 0;) {
        rot_vec3 d = y[k];
        if (k + 1 < rows)
            d = rot_i_sub(d, m3_apply(&G[k], next));
        next = d;
        w[k] = rot_i_add(w[k], d);
        double m = vec_maxabs(d);
        mx = (m > mx || m != m) ? m : mx;
    }
    *step = mx;
    return isfinite(mx);
}

/* One full Newton step for the cyclic (periodic) system. Unknown 0 is the
 * border: rows 1..N-1 form a block-tridiagonal chain whose couplings to
 * w_0 (A_1 and C_{N-1}) move to the right-hand side, so the chain gives
 * dw_k = y_k + Z_k dw_0; row 0 then is a 3x3 system for dw_0. work: 3
 * doubles per row (y_k); the G_k live in s->G, the Z_k in s->Z. */
static int spline_step_cyclic(const spline_sys *s, rot_vec3 *w, double *work, double *step)
{
    size_t N = s->rows;
    m3 *G = s->G; /* G[k], 1 <= k < N */
    m3 *Z = s->Z;
    rot_vec3 *y = (rot_vec3 *)(void *)work;
    m3 B0, A0m, C0m;
    row_cache cache = {0, 0, {0.0, 0.0, 0.0}, 0};
    rot_vec3 F0 = spline_row(s, 0, w, &B0, &cache);
    row_info r0 = spline_row_info(s, 0);
    const m3 *A0 = row_A(s, &r0, &A0m), *C0 = row_C(s, &r0, &C0m);
    for (size_t k = 1; k < N; k++) {
        row_info ri = spline_row_info(s, k);
        m3 Am, Cm;
        const m3 *A = row_A(s, &ri, &Am), *C = row_C(s, &ri, &Cm);
        m3 B, Si;
        rot_vec3 r = rot_i_scale(spline_row(s, k, w, &B, &cache), -1.0);
        m3 E = m3_zero(); /* coefficient of dw_0 on the right-hand side */
        if (k == 1)
            E = m3_axpy(-1.0, A, &E);
        if (k == N - 1)
            E = m3_axpy(-1.0, C, &E);
        if (k > 1) {
            m3 AG = m3_mul(A, &G[k - 1]);
            B = m3_axpy(-1.0, &AG, &B);
            r = rot_i_sub(r, m3_apply(A, y[k - 1]));
            m3 AZ = m3_mul(A, &Z[k - 1]);
            E = m3_axpy(-1.0, &AZ, &E);
        }
        if (!m3_inverse(&B, &Si))
            return 0;
        if (k + 1 < N)
            G[k] = m3_mul(&Si, C);
        y[k] = m3_apply(&Si, r);
        Z[k] = m3_mul(&Si, &E);
    }
    /* Back substitution of y and Z (both columns of the chain's solution). */
    for (size_t k = N - 1; k >= 1; k--) {
        if (k + 1 < N) {
            y[k] = rot_i_sub(y[k], m3_apply(&G[k], y[k + 1]));
            m3 GZ = m3_mul(&G[k], &Z[k + 1]);
            Z[k] = m3_axpy(-1.0, &GZ, &Z[k]);
        }
        if (k == 1)
            break;
    }
    /* Row 0: A0 dw_{N-1} + B0 dw_0 + C0 dw_1 = -F0. */
    m3 AZ = m3_mul(A0, &Z[N - 1]), CZ = m3_mul(C0, &Z[1]), S, Si;
    S = m3_axpy(1.0, &AZ, &B0);
    S = m3_axpy(1.0, &CZ, &S);
    rot_vec3 r0v = rot_i_sub(rot_i_scale(F0, -1.0),
                             rot_i_add(m3_apply(A0, y[N - 1]), m3_apply(C0, y[1])));
    if (!m3_inverse(&S, &Si))
        return 0;
    rot_vec3 d0 = m3_apply(&Si, r0v);
    double mx = vec_maxabs(d0);
    w[0] = rot_i_add(w[0], d0);
    for (size_t k = 1; k < N; k++) {
        rot_vec3 d = rot_i_add(y[k], m3_apply(&Z[k], d0));
        w[k] = rot_i_add(w[k], d);
        mx = fmax(mx, vec_maxabs(d));
    }
    *step = mx;
    return isfinite(mx);
}

#define SPLINE_MAX_NEWTON 40

/* Newton's method from the current w at the current lambda. The
 * non-periodic system reuses its last factorisation while that keeps
 * shrinking the step by at least 4x (Shamanskii's simplified Newton: after
 * two full steps the frozen Jacobian is already accurate to ~1e-3, and a
 * reuse costs a residual and two triangular sweeps instead of a
 * refactorisation), and refactors otherwise. tol: relative step that counts
 * as converged (4 eps for the final solve); a step that stops shrinking
 * once below 1e-10 relative is at rounding level and also ends the
 * iteration. Returns 1 when converged. */
static int spline_newton(const spline_sys *s, rot_vec3 *w, double *work, double tol)
{
    double prev = (double)INFINITY;
    int periodic = s->end == ROT_CURVE_END_PERIODIC, full = 0, refactor = 1;
    for (int it = 0; it < SPLINE_MAX_NEWTON; it++) {
        double step;
        int ok = periodic ? spline_step_cyclic(s, w, work, &step)
                          : spline_step_chain(s, w, work, refactor, &step);
        if (!ok)
            return 0;
        if (refactor)
            full++;
        double scale = 0.0;
        for (size_t k = 0; k < s->rows; k++) {
            double m = vec_maxabs(w[k]);
            scale = m > scale ? m : scale;
        }
        if (step <= tol * scale || (step <= 1e-10 * scale && step >= 0.5 * prev))
            return 1;
        /* Converging by a factor rho = step/prev < 0.01 per step: the error
         * left is about rho * step; below a quarter of the tolerance the next
         * step would only confirm it. */
        double rho = step / prev; /* 0 on the first step: prev = inf */
        if (it > 0 && rho < 0.01 && rho * step <= 0.25 * tol * scale)
            return 1;
        /* keep the factors after two full steps while they work */
        refactor = full < 2 || step > 0.25 * prev;
        prev = step;
    }
    return 0;
}

/* Solve for the knot rates w[0..n-1] (n >= 2). Newton from w = 0: the first
 * step is the linearised solve. For extreme data (steps near pi next to
 * knot spacing jumps of 100 or more, where one segment turns by hundreds of
 * radians and the quadratic term dominates) plain Newton can wander; then
 * the quadratic term is switched on gradually (homotopy lambda: 0 -> 1,
 * step halved on failure), each stage solved by Newton from the previous
 * one. The copy of the rates this needs is allocated only then. */
static rot_status spline_solve(spline_sys *s, rot_vec3 *w, double *work)
{
    size_t n = s->n;
    for (size_t k = 0; k < n; k++)
        w[k] = rot_i_vec3(0.0, 0.0, 0.0);
    s->lambda = 1.0;
    int ok = spline_newton(s, w, work, 4.0 * DBL_EPSILON);
    if (!ok) {
        for (size_t k = 0; k < n; k++)
            w[k] = rot_i_vec3(0.0, 0.0, 0.0);
        s->lambda = 0.0;
        if (!spline_newton(s, w, work, 1e-12))
            return ROT_ENOCONV;
        rot_vec3 *save = malloc(n * sizeof *save);
        if (!save)
            return ROT_ENOMEM;
        double lam = 0.0, dl = 0.125;
        while (lam < 1.0) {
            double next = fmin(1.0, lam + dl);
            memcpy(save, w, s->rows * sizeof *w);
            s->lambda = next;
            if (spline_newton(s, w, work, 1e-9)) {
                lam = next;
                dl = fmin(2.0 * dl, 0.5);
            } else {
                memcpy(w, save, s->rows * sizeof *w);
                dl *= 0.25;
                if (dl < 1e-6) {
                    free(save);
                    return ROT_ENOCONV;
                }
            }
        }
        free(save);
        s->lambda = 1.0;
        ok = spline_newton(s, w, work, 4.0 * DBL_EPSILON);
    }
    if (!ok)
        return ROT_ENOCONV;
    if (s->end == ROT_CURVE_END_PERIODIC)
        w[n - 1] = w[0];
    return ROT_OK;
}


/* ======================================================================
 * Construction
 * ==================================================================== */

static void put_seg(double *p, rot_vec3 phi, rot_vec3 b, rot_vec3 cc)
{
    p[0] = phi.x; p[1] = phi.y; p[2] = phi.z;
    p[3] = b.x; p[4] = b.y; p[5] = b.z;
    p[6] = cc.x; p[7] = cc.y; p[8] = cc.z;
}

/* work: the knot rates w and the solver's y_k (3n doubles each). The
 * segment geometry is recomputed where needed (spline_geom), the Thomas
 * factors G_k live in the curve's segment storage until the coefficients
 * are written over them; PERIODIC allocates its border columns Z_k (9
 * doubles per row) here. */
static rot_status spline_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                               double *work, const void *key_data)
{
    (void)key_data;
    size_t n = c->k.n;
    const double *t = c->k.t;
    rot_vec3 *w = (rot_vec3 *)(void *)work;
    double *solver = work + 3 * n;
    geom_cache gc;
    memset(&gc, 0, sizeof gc);
    m3 sx[2];
    spline_sys s;
    s.n = n;
    s.end = o->end;
    s.rows = o->end == ROT_CURVE_END_PERIODIC ? n - 1 : n;
    s.w_start = o->omega_start;
    s.w_end = o->omega_end;
    s.t = t;
    s.phi = phi;
    s.cache = &gc;
    s.G = (m3 *)(void *)c->seg; /* scratch until the coefficients are written */
    s.Sx = sx;
    s.Z = NULL;
    if (o->end == ROT_CURVE_END_PERIODIC) {
        s.Z = malloc(s.rows * sizeof *s.Z); /* n >= 3; 9 doubles per key fit (the
                                               caller's size check is larger) */
        if (!s.Z)
            return ROT_ENOMEM;
    }
    rot_status st = spline_solve(&s, w, solver);
    free(s.Z);
    if (st != ROT_OK)
        return st;
    for (size_t i = 1; i < n; i++) {
        const seg_geom *g = spline_geom(&s, i);
        rot_vec3 cc = rot_i_scale(w[i - 1], g->h);
        rot_vec3 v = rot_i_scale(jri_apply(g, w[i]), g->h);
        rot_vec3 b = rot_i_sub(rot_i_sub(rot_i_scale(phi[i], 3.0), rot_i_scale(cc, 2.0)), v);
        put_seg(rot_i_curve_seg_w(c, i - 1), phi[i], b, cc);
    }
    return ROT_OK;
}

static double vmax(rot_vec3 v)
{
    return fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
}

/* Park and Ravani's recursion: the first segment starts at rest (b = c = 0),
 * each next one takes c and b from omega and alpha at the end of the
 * previous: c_{i+1} = h_{i+1} omega_i, b_{i+1} = h_{i+1}^2 alpha_i / 2,
 * a_{i+1} = phi_{i+1} - b_{i+1} - c_{i+1}. */
static rot_status recursive_build(rot_curve *c, const rot_curve_options *o,
                                  const rot_vec3 *phi, double *work, const void *key_data)
{
    (void)o;
    (void)work;
    (void)key_data;
    size_t n = c->k.n;
    const double *t = c->k.t;
    double phimax = 0.0;
    for (size_t i = 1; i < n; i++)
        phimax = fmax(phimax, rot_i_norm3(phi[i]));
    double bound = ROT_CURVE_RECURSIVE_GROWTH * phimax;
    rot_vec3 b = rot_i_vec3(0.0, 0.0, 0.0), cc = b;
    for (size_t i = 1; i < n; i++) {
        if (i > 1) {
            /* End of segment i-1: r'(1) = 3 phi - b - 2c, r''(1) = 6 phi -
             * 4b - 6c (= 3a + 2b + c and 6a + 2b with a = phi - b - c). */
            double hp = t[i - 1] - t[i - 2], h = t[i] - t[i - 1];
            rot_vec3 pp = phi[i - 1];
            so3_coefs k = rot_i_so3_coefs_vec(pp, ROT_I_SO3_GAMMA | ROT_I_SO3_DERIV);
            rot_vec3 v = rot_i_sub(rot_i_sub(rot_i_scale(pp, 3.0), b), rot_i_scale(cc, 2.0));
            rot_vec3 acc = rot_i_sub(rot_i_sub(rot_i_scale(pp, 6.0), rot_i_scale(b, 4.0)),
                                     rot_i_scale(cc, 6.0));
            rot_vec3 omega = rot_i_scale(rot_i_so3_jr_apply(pp, &k, v), 1.0 / hp);
            rot_vec3 alpha = rot_i_scale(rot_i_add(rot_i_so3_jr_apply(pp, &k, acc), rot_i_so3_jr_dir_quad(pp, &k, v)),
                                         1.0 / (hp * hp));
            cc = rot_i_scale(omega, h);
            b = rot_i_scale(alpha, 0.5 * h * h);
        }
        rot_vec3 a = rot_i_sub(rot_i_sub(phi[i], b), cc);
        double m = fmax(vmax(a), fmax(vmax(b), vmax(cc)));
        if (!(m <= bound))
            return ROT_ERANGE;
        put_seg(rot_i_curve_seg_w(c, i - 1), phi[i], b, cc);
    }
    return ROT_OK;
}

/* ======================================================================
 * Evaluation (both kinds)
 * ==================================================================== */

static void cubic_eval(const rot_curve *c, size_t seg, double tau, double h, rot_quat *q,
                       rot_vec3 *omega, rot_vec3 *alpha)
{
    const double *p = rot_i_curve_seg(c, seg);
    rot_quat q0 = c->q[seg];
    /* Stored as (phi, b, c), a = phi - b - c: r = phi tau^3 +
     * b tau^2 (1 - tau) + c tau (1 - tau^2), which is exactly phi at
     * tau = 1 however large b and c are (so the keys are met to
     * rounding of phi itself). Derivatives in tau:
     * r' = 3 phi tau^2 + b (2 tau - 3 tau^2) + c (1 - 3 tau^2),
     * r'' = 6 phi tau + b (2 - 6 tau) - 6 c tau. */
    rot_vec3 phi = rot_i_vec3(p[0], p[1], p[2]), b = rot_i_vec3(p[3], p[4], p[5]),
             cc = rot_i_vec3(p[6], p[7], p[8]);
    double t2 = tau * tau, t3 = t2 * tau;
    rot_vec3 r = rot_i_add(rot_i_add(rot_i_scale(phi, t3), rot_i_scale(b, t2 - t3)),
                           rot_i_scale(cc, tau - t3));
    if (!omega && !alpha) {
        *q = rot_i_qmul(q0, rot_i_quat_exp(r));
        return;
    }
    /* Exp and the Jacobian coefficients from one sin and one cos of
     * theta/2: with s = sinc(theta/2), c = cos(theta/2),
     * exp(r) = (s r / 2, c), beta = s^2 / 2, sinc(theta) = s c. */
    double th = rot_i_norm3(r), sh, ch;
    rot_i_half_sinc_cos(r, &sh, &ch);
    *q = rot_i_qmul(q0, rot_i_quat(0.5 * sh * r.x, 0.5 * sh * r.y, 0.5 * sh * r.z, ch));
    rot_vec3 rp = rot_i_add(rot_i_add(rot_i_scale(phi, 3.0 * t2),
                                      rot_i_scale(b, 2.0 * tau - 3.0 * t2)),
                            rot_i_scale(cc, 1.0 - 3.0 * t2));
    so3_coefs k = rot_i_so3_coefs_half(th, sh, ch, alpha ? ROT_I_SO3_DERIV : ROT_I_SO3_GAMMA);
    /* Park-Ravani: omega = J_r(r) r' / h; alpha = (J_r(r) r'' +
     * dJ_r[r'] r') / h^2. */
    if (omega)
        *omega = rot_i_scale(rot_i_so3_jr_apply(r, &k, rp), 1.0 / h);
    if (alpha) {
        rot_vec3 rpp = rot_i_add(rot_i_add(rot_i_scale(phi, 6.0 * tau),
                                           rot_i_scale(b, 2.0 - 6.0 * tau)),
                                 rot_i_scale(cc, -6.0 * tau));
        *alpha = rot_i_scale(rot_i_add(rot_i_so3_jr_apply(r, &k, rpp), rot_i_so3_jr_dir_quad(r, &k, rp)),
                             1.0 / (h * h));
    }
}

/* Runs of sorted samples inside one segment with rates: cubic_eval (the
 * samples of rot_curve_eval, bit for bit) without the per-sample search,
 * policy and indirect call of the generic loop. The two loops let the
 * compiler specialise it for omega only and for alpha. */
static size_t cubic_run_rates(const rot_curve *c, size_t seg, double lim, const double *t,
                              size_t m, rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    size_t k = 0;
    if (!alpha) {
        for (; k < m; k++) {
            double tk = t[k];
            if (!(tk >= t0 && tk < lim))
                break;
            cubic_eval(c, seg, (tk - t0) / h, h, &q[k], &omega[k], NULL);
        }
        return k;
    }
    for (; k < m; k++) {
        double tk = t[k];
        if (!(tk >= t0 && tk < lim))
            break;
        cubic_eval(c, seg, (tk - t0) / h, h, &q[k], omega ? &omega[k] : NULL, &alpha[k]);
    }
    return k;
}

/* Runs of sorted samples inside one segment (rot_curve_eval_n), value
 * only: q0 exp(r(tau)) = cos(|r|/2) q0 + (sinc(|r|/2)/2) q0 (r, 0), and
 * q0 (r, 0) is the same cubic in tau with quaternion coefficients
 * q0 (phi, 0), q0 (b, 0), q0 (c, 0), formed once per run: no quaternion
 * product per sample. With rates: cubic_run_rates. */
/* Largest |phi| + |b| + |c| of a segment evaluated by the fast form. */
#define CUBIC_RUN_FAST_MAX 4.0

#if defined(__GNUC__) || defined(__clang__)
#define SPL_COLD __attribute__((noinline, cold))
#else
#define SPL_COLD
#endif

/* ---- Two samples in lanes (simd/quat4.h's pair API) ----------------- */
typedef rot_i_d2 d2;

static inline d2 d2k(double a)
{
    return rot_i_d2_splat(a);
}

static inline d2 d2add(d2 a, d2 b)
{
    return rot_i_d2_add(a, b);
}

static inline d2 d2sub(d2 a, d2 b)
{
    return rot_i_d2_sub(a, b);
}

static inline d2 d2mul(d2 a, d2 b)
{
    return rot_i_d2_mul(a, b);
}

/* Samples of a run taken by rot_curve_eval's own formula (bit for bit):
 * the whole run of a segment with large coefficients, or the rare sample
 * of the fast form whose |r| passes pi. Out of line: inlined into the fast
 * loop, its registers spilled the loop's (a hint only; no effect on
 * results). */
SPL_COLD static size_t cubic_run_exact(const rot_curve *c, size_t seg, double lim,
                                       const double *t, size_t m, rot_quat *q)
{
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    size_t k = 0;
    for (; k < m; k++) {
        double tk = t[k];
        if (!(tk >= t0 && tk < lim))
            break;
        cubic_eval(c, seg, (tk - t0) / h, h, &q[k], NULL, NULL);
    }
    return k;
}

SPL_COLD static void cubic_sample_exact(const rot_curve *c, size_t seg, double tau, double h,
                                        rot_quat *q)
{
    cubic_eval(c, seg, tau, h, q, NULL, NULL);
}

static size_t cubic_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                        rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    if (omega || alpha)
        return cubic_run_rates(c, seg, lim, t, m, q, omega, alpha);
    const double *p = rot_i_curve_seg(c, seg);
    /* The quaternion coefficients carry the rounding of q0 (v, 0) for each
     * of phi, b, c; when b and c are large and cancel (uneven spacing: a
     * short segment next to a long one), that rounding, relative to |b| and
     * |c|, exceeds the documented 4 DBL_EPSILON against rot_curve_eval
     * (13 to 33 eps were seen). Such segments take rot_curve_eval's own
     * formula per sample (bit for bit); below the bound the fast form stays
     * within it (tests: test_eval_n_uneven_spacing_bound, fuzz_pose). */
    double size = rot_i_norm3(rot_i_vec3(p[0], p[1], p[2])) +
                  rot_i_norm3(rot_i_vec3(p[3], p[4], p[5])) +
                  rot_i_norm3(rot_i_vec3(p[6], p[7], p[8]));
    if (!(size <= CUBIC_RUN_FAST_MAX))
        return cubic_run_exact(c, seg, lim, t, m, q);
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    /* tau by a product with 1/h (one division per run, not per sample):
     * tau within an ulp of rot_curve_eval's quotient, inside the 4 eps
     * bound above (test_eval_n_uneven_spacing_bound) */
    double ih = 1.0 / h;
    rot_quat q0 = c->q[seg];
    rot_quat P = rot_i_qmul(q0, rot_i_quat(p[0], p[1], p[2], 0.0)),
             B = rot_i_qmul(q0, rot_i_quat(p[3], p[4], p[5], 0.0)),
             C = rot_i_qmul(q0, rot_i_quat(p[6], p[7], p[8], 0.0));
    /* Two samples a pass, one per lane (a lone sample takes both lanes):
     * every lane operation is the one IEEE operation of the scalar form,
     * in its order, so a sample gets the same bits in either lane. */
    size_t k = 0;
    while (k < m) {
        double ta = t[k];
        if (!(ta >= t0 && ta < lim))
            break;
        double tb = ta;
        int two = k + 1 < m && t[k + 1] >= t0 && t[k + 1] < lim;
        if (two)
            tb = t[k + 1];
        d2 tau = d2mul(d2sub(rot_i_d2_set(ta, tb), d2k(t0)), d2k(ih));
        d2 t2 = d2mul(tau, tau), t3 = d2mul(t2, tau);
        d2 u2 = d2sub(t2, t3), u1 = d2sub(tau, t3);
        d2 rx = d2add(d2add(d2mul(d2k(P.x), t3), d2mul(d2k(B.x), u2)), d2mul(d2k(C.x), u1));
        d2 ry = d2add(d2add(d2mul(d2k(P.y), t3), d2mul(d2k(B.y), u2)), d2mul(d2k(C.y), u1));
        d2 rz = d2add(d2add(d2mul(d2k(P.z), t3), d2mul(d2k(B.z), u2)), d2mul(d2k(C.z), u1));
        d2 rw = d2add(d2add(d2mul(d2k(P.w), t3), d2mul(d2k(B.w), u2)), d2mul(d2k(C.w), u1));
        d2 z = d2mul(d2k(0.25), d2add(d2add(d2add(d2mul(rx, rx), d2mul(ry, ry)), d2mul(rz, rz)),
                                      d2mul(rw, rw)));
        d2 sh, ch;
        rot_i_d2_sinc_cos_z(z, &sh, &ch);
        sh = d2mul(d2k(0.5), sh);
        d2 ox = d2add(d2mul(ch, d2k(q0.x)), d2mul(sh, rx));
        d2 oy = d2add(d2mul(ch, d2k(q0.y)), d2mul(sh, ry));
        d2 oz = d2add(d2mul(ch, d2k(q0.z)), d2mul(sh, rz));
        d2 ow = d2add(d2mul(ch, d2k(q0.w)), d2mul(sh, rw));
        q[k] = rot_i_quat(rot_i_d2_lane0(ox), rot_i_d2_lane0(oy), rot_i_d2_lane0(oz),
                          rot_i_d2_lane0(ow));
        if (two)
            q[k + 1] = rot_i_quat(rot_i_d2_lane1(ox), rot_i_d2_lane1(oy), rot_i_d2_lane1(oz),
                                  rot_i_d2_lane1(ow));
        if (!rot_i_m2_all(rot_i_d2_le(z, d2k(ROT_HALF_PI_SQ)))) {
            /* |r| > pi in a lane (or NaN): the libm path there */
            if (!(rot_i_d2_lane0(z) <= ROT_HALF_PI_SQ))
                cubic_sample_exact(c, seg, rot_i_d2_lane0(tau), h, &q[k]);
            if (two && !(rot_i_d2_lane1(z) <= ROT_HALF_PI_SQ))
                cubic_sample_exact(c, seg, rot_i_d2_lane1(tau), h, &q[k + 1]);
        }
        k += two ? 2 : 1;
    }
    return k;
}

const rot_i_curve_kind rot_i_curve_spline = {
    ROT_CURVE_SPLINE, "spline",
    9,  /* seg_doubles: phi, b, c */
    0,  /* key_doubles */
    3 + 3, /* work_doubles: the rates and the solver's y (PERIODIC: + 9 of its own) */
    1,  /* uses_end */
    2,  /* keys_per_segment */
    ROT_POSE_TRANSLATION_SPLINE, /* pose_translation */
    spline_build, cubic_eval, cubic_run,
};

const rot_i_curve_kind rot_i_curve_spline_recursive = {
    ROT_CURVE_SPLINE_RECURSIVE, "spline-recursive",
    9, /* seg_doubles: phi, b, c */
    0, /* key_doubles */
    0, /* work_doubles */
    0, /* uses_end (always starts at rest) */
    2, /* keys_per_segment */
    /* pose_translation: the translation analogue of Park-Ravani's
     * recursion is unstable, so the natural C2 spline (natural ends, as
     * uses_end is 0) */
    ROT_POSE_TRANSLATION_SPLINE,
    recursive_build, cubic_eval, cubic_run,
};
