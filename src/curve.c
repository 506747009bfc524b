/*
 * curve.c -- curves through key rotations: piecewise slerp, Shoemake's
 * Bezier (1985) and squad (1987) with time-corrected tangents, and the
 * Park-Ravani cubic (1997), globally solved (C2) or by the paper's own
 * forward recursion.
 *
 * References:
 *   K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985.
 *   K. Shoemake, "Quaternion calculus and fast animation", SIGGRAPH course
 *     notes 1987 (squad).
 *   F. C. Park, B. Ravani, "Smooth invariant interpolation of rotations",
 *     ACM Trans. Graphics 16(3), 1997 (segments R_{i-1} exp([a t^3 + b t^2 +
 *     c t]x), velocity and acceleration continuity through dexp).
 *   Non-uniform Catmull-Rom tangents: the derivation in the documentation of
 *     the `splines` Python package (M. Geier), "Catmull-Rom, non-uniform".
 *
 * Notation. Segment i (1 <= i <= n-1) joins key i-1 to key i; h_i =
 * t_i - t_{i-1}, tau = (t - t_{i-1})/h_i, phi_i = log(q_{i-1}^* q_i). Body
 * angular velocity omega = 2 vec(q^* dq/dt), acceleration alpha =
 * d omega/dt = 2 vec(q^* d^2q/dt^2) (the product dq^* dq is real).
 *
 * Storage: one allocation; per key the time (8 bytes), the sign-aligned key
 * (32), the segment data that starts there (slerp: phi, 24; Bezier/squad:
 * two quaternions, 64; splines: phi, b, c, 72) and one entry of the time
 * index (8): at most 120 bytes per key.
 */
#include "internal.h"

struct rot_curve {
    rot_curve_kind kind;
    rot_curve_extrapolate extrapolate;
    size_t n;       /* keys */
    size_t stride;  /* doubles of segment data per segment */
    size_t bytes;   /* total allocation */
    double *t;      /* n times */
    rot_quat *q;    /* n keys, unit, consecutive dots >= 0 */
    double *seg;    /* (n-1) * stride: segment i at seg + (i-1)*stride */
    size_t *bucket; /* n entries (n >= 2): time index, see segment_of */
    double bucket_scale; /* (n - 1) / (t_{n-1} - t_0) */
};

/* ======================================================================
 * SO(3) coefficient functions with the derivatives the acceleration needs
 * ==================================================================== */

/* beta = (1 - cos th)/th^2, gamma = (th - sin th)/th^3 (rot_so3_coef_b/_c),
 * and their derivatives divided by th:
 *   dbeta  = beta'(th)/th  = (sinc(th) - 2 beta)/th^2,
 *   dgamma = gamma'(th)/th = (beta - 3 gamma)/th^2.
 * Both closed forms cancel like 1/th^2 near 0; below th = 2 we sum the
 * Taylor series sum_j (-1)^(j+1) 2(j+1) th^(2j) / (2j+4)! (resp. (2j+5)!),
 * whose 14 terms leave a truncation error under 1e-22 relative at th = 2;
 * at and above 2 the closed forms lose at most a few ulps (the numerators
 * are then >= 0.2 in size relative to their terms). Coefficients from
 * mpmath (40 digits). */
static const double dbeta_series[14] = {
    -8.3333333333333333333e-02, 5.5555555555555555556e-03, -1.4880952380952380952e-04,
    2.2045855379188712522e-06,  -2.0876756987868098979e-08, 1.3764894717275669657e-10,
    -6.6912682653423394164e-13, 2.4990731149737962340e-15, -7.3985717219618967453e-18,
    1.7793582784901146573e-20,  -3.5458226564114603679e-23, 5.9510310317395139042e-26,
    -8.5277120163815785664e-29, 1.0555965360684535803e-31,
};
static const double dgamma_series[14] = {
    -1.6666666666666666667e-02, 7.9365079365079365079e-04, -1.6534391534391534392e-05,
    2.0041686708353375020e-07,  -1.6059043836821614599e-09, 9.1765964781837797711e-12,
    -3.9360401560837290685e-14, 1.3153016394598927547e-16, -3.5231293914104270216e-19,
    7.7363403412613680754e-22,  -1.4183290625645841472e-24, 2.2040855673109310756e-27,
    -2.9405903504764064022e-30, 3.4051501163498502590e-33,
};

typedef struct so3_coefs {
    double beta, gamma, dbeta, dgamma;
} so3_coefs;

/* gamma = (th - sin th)/th^3 = sum_k (-1)^k th^(2k)/(2k+3)!: the first ten
 * terms (mpmath), used below th = 1 where the truncation error is under
 * 1e-22 relative. */
static const double gamma_series[10] = {
    1.6666666666666666667e-01,  -8.3333333333333333333e-03, 1.9841269841269841270e-04,
    -2.7557319223985890653e-06, 2.5052108385441718775e-08,  -1.6059043836821614599e-10,
    7.6471637318198164759e-13,  -2.8114572543455207632e-15, 8.2206352466243297170e-18,
    -1.9572941063391261231e-20,
};

/* sum_{k<10} c[k] x^k by Estrin's scheme (depth five instead of ten). */
static inline double estrin10(const double *c, double x)
{
    double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
    double p01 = c[0] + c[1] * x, p23 = c[2] + c[3] * x, p45 = c[4] + c[5] * x,
           p67 = c[6] + c[7] * x, p89 = c[8] + c[9] * x;
    return ((p01 + p23 * x2) + (p45 + p67 * x2) * x4) + p89 * x8;
}

/* The coefficients for curve evaluation, given beta and sinc(th) from the
 * exponential's own sin and cos. Below th = 1 the three series (ten terms
 * each, truncation < 1e-21 relative) by Estrin's scheme; at and above 1 the closed forms gamma = (1 - sinc th)/th^2,
 * dbeta = (sinc th - 2 beta)/th^2, dgamma = (beta - 3 gamma)/th^2 lose at
 * most ~12 eps to cancellation (at th = 1). */
static so3_coefs so3_coefs_from(double th, double beta, double sinc_th, int derivs)
{
    so3_coefs c;
    c.beta = beta;
    double t2 = th * th;
    if (th < 1.0) {
        c.gamma = estrin10(gamma_series, t2);
        c.dbeta = derivs ? estrin10(dbeta_series, t2) : 0.0;
        c.dgamma = derivs ? estrin10(dgamma_series, t2) : 0.0;
    } else {
        c.gamma = (1.0 - sinc_th) / t2;
        c.dbeta = derivs ? (sinc_th - 2.0 * beta) / t2 : 0.0;
        c.dgamma = derivs ? (beta - 3.0 * c.gamma) / t2 : 0.0;
    }
    return c;
}

/* beta = (1 - cos th)/th^2 = sum_k (-1)^k th^(2k)/(2k+2)! and
 * d = (1 - (th/2) cot(th/2))/th^2 = sum_k |B_(2k+2)| th^(2k)/(2k+2)!
 * (Bernoulli numbers; radius 2 pi), from mpmath: ten and thirteen terms,
 * truncation below 1e-19 relative for th < 1. */
static const double beta_series[10] = {
    5.0000000000000000000e-01,  -4.1666666666666666667e-02, 1.3888888888888888889e-03,
    -2.4801587301587301587e-05, 2.7557319223985890653e-07,  -2.0876756987868098979e-09,
    1.1470745597729724714e-11,  -4.7794773323873852974e-14, 1.5619206968586226462e-16,
    -4.1103176233121648585e-19,
};
static const double d_series[13] = {
    8.3333333333333333333e-02, 1.3888888888888888889e-03, 3.3068783068783068783e-05,
    8.2671957671957671958e-07, 2.0876756987868098979e-08, 5.2841901386874931848e-10,
    1.3382536530684678833e-11, 3.3896802963225828668e-13, 8.5860620562778445641e-15,
    2.1748686985580618730e-16, 5.5090028283602295152e-18, 1.3954464685812523341e-19,
    3.5347070396294674717e-21,
};

/* All coefficients a spline segment needs (beta, gamma, dbeta, dgamma and
 * d) in one pass: below th = 1 by the series above (interleaved, no libm
 * call), at and above 1 by the closed forms from one sin and cos of th/2
 * (cancellation at most ~12 eps there). */
static so3_coefs so3_coefs_all(double th, double *d)
{
    if (th < 1.0) {
        double t2 = th * th, sb = 0.0, sc = 0.0, sdb = 0.0, sdg = 0.0, sd = 0.0;
        for (int k = 12; k >= 10; k--)
            sd = sd * t2 + d_series[k];
        for (int k = 9; k >= 0; k--) {
            sb = sb * t2 + beta_series[k];
            sc = sc * t2 + gamma_series[k];
            sdb = sdb * t2 + dbeta_series[k];
            sdg = sdg * t2 + dgamma_series[k];
            sd = sd * t2 + d_series[k];
        }
        so3_coefs c = {sb, sc, sdb, sdg};
        *d = sd;
        return c;
    }
    double h = 0.5 * th, sh = sin(h), ch = cos(h);
    double sinch = sh / h;
    *d = (1.0 - h * ch / sh) / (th * th);
    return so3_coefs_from(th, 0.5 * sinch * sinch, sinch * ch, 1);
}

static so3_coefs so3_coefs_at(double th, int derivs)
{
    so3_coefs c;
    c.beta = rot_so3_coef_b(th);
    c.gamma = rot_so3_coef_c(th);
    c.dbeta = c.dgamma = 0.0;
    if (!derivs)
        return c;
    if (th < 2.0) {
        double t2 = th * th, sb = 0.0, sg = 0.0;
        for (int k = 13; k >= 0; k--) {
            sb = sb * t2 + dbeta_series[k];
            sg = sg * t2 + dgamma_series[k];
        }
        c.dbeta = sb;
        c.dgamma = sg;
    } else {
        double t2 = th * th;
        c.dbeta = (rot_i_sinc(th) - 2.0 * c.beta) / t2;
        c.dgamma = (c.beta - 3.0 * c.gamma) / t2;
    }
    return c;
}

/* J_r(phi) x = x - beta phi x x + gamma phi x (phi x x). */
static inline rot_vec3 jr_apply(rot_vec3 phi, const so3_coefs *c, rot_vec3 x)
{
    rot_vec3 px = rot_i_cross(phi, x);
    rot_vec3 ppx = rot_i_cross(phi, px);
    return rot_i_vec3(x.x - c->beta * px.x + c->gamma * ppx.x,
                      x.y - c->beta * px.y + c->gamma * ppx.y,
                      x.z - c->beta * px.z + c->gamma * ppx.z);
}

/* Q_phi(v) = (d/ds J_r(phi + s v))|_{s=0} v, the quadratic term of the
 * acceleration: with dJ_r[x] = -dbeta (phi.x)[phi]x - beta [x]x +
 * dgamma (phi.x)[phi]x^2 + gamma ([x]x[phi]x + [phi]x[x]x),
 *   Q(v) = (phi.v) (-dbeta phi x v + dgamma phi x (phi x v))
 *          + gamma v x (phi x v). */
static inline rot_vec3 jr_dir_quad(rot_vec3 phi, const so3_coefs *c, rot_vec3 v)
{
    rot_vec3 pv = rot_i_cross(phi, v);
    rot_vec3 ppv = rot_i_cross(phi, pv);
    rot_vec3 vpv = rot_i_cross(v, pv);
    double d = rot_i_dot3(phi, v);
    return rot_i_vec3(d * (-c->dbeta * pv.x + c->dgamma * ppv.x) + c->gamma * vpv.x,
                      d * (-c->dbeta * pv.y + c->dgamma * ppv.y) + c->gamma * vpv.y,
                      d * (-c->dbeta * pv.z + c->dgamma * ppv.z) + c->gamma * vpv.z);
}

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
    so3_coefs c;  /* at |phi| */
    double d;     /* rot_so3_coef_d(|phi|): J_r^-1 = I + [phi]/2 + d [phi]^2 */
} seg_geom;   /* 10 doubles: the 3x3 blocks are rebuilt when needed, which
                  costs less than streaming them from memory for long curves */

static inline rot_vec3 jri_apply(const seg_geom *g, rot_vec3 x)
{
    rot_vec3 px = rot_i_cross(g->phi, x);
    rot_vec3 ppx = rot_i_cross(g->phi, px);
    return rot_i_vec3(x.x + 0.5 * px.x + g->d * ppx.x, x.y + 0.5 * px.y + g->d * ppx.y,
                      x.z + 0.5 * px.z + g->d * ppx.z);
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

typedef struct spline_sys {
    size_t n;              /* keys */
    size_t rows;           /* unknown knot rates: n, or n-1 when periodic */
    rot_curve_end end;
    rot_vec3 w_start, w_end;
    const seg_geom *g;     /* g[i] for segment i = 1..n-1 (g[0] unused) */
    double lambda;         /* weight of the quadratic term (homotopy), 1 at the end */
    m3 *G;                 /* n-1 blocks G_k of the Thomas sweep (the curve's own
                              segment storage, free until the coefficients are
                              written) */
} spline_sys;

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
        const seg_geom *g = &s->g[r.lseg];
        double ih = g->ih;
        rot_vec3 jw = (cache->valid && cache->seg == r.lseg && cache->widx == k)
                          ? cache->u
                          : jri_apply(g, w[k]);
        rot_vec3 v = rot_i_scale(jw, g->h);
        /* (2/h) J w_{k-1} + (4/h) w_k + (lambda Q(v) - 6 phi)/h^2 */
        f = rot_i_add(rot_i_scale(jr_apply(g->phi, &g->c, w[r.kl]), 2.0 * ih),
                      rot_i_scale(w[k], 4.0 * ih));
        f = rot_i_add(f, rot_i_scale(rot_i_sub(rot_i_scale(jr_dir_quad(g->phi, &g->c, v), s->lambda),
                                               rot_i_scale(g->phi, 6.0)), ih * ih));
        /* M(0) = 0 (the first step, from w = 0): nothing to add */
        if (B && s->lambda != 0.0 && (v.x != 0.0 || v.y != 0.0 || v.z != 0.0)) {
            m3 M = jr_dir_quad_jacobian(g, v);
            m3 Ji = m3_series(g->phi, 0.5, g->d);
            m3 MJi = m3_mul(&M, &Ji);
            *B = m3_axpy(ih * s->lambda, &MJi, B);
        }
        diag += 4.0 * ih;
    }
    if (r.rseg) {
        const seg_geom *g = &s->g[r.rseg];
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
    const seg_geom *g = &s->g[r->lseg];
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
    const seg_geom *g = &s->g[r->rseg];
    m3 Ji = m3_series(g->phi, 0.5, g->d);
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
 * Jacobian is evaluated at w and its factors (S_k^-1, G_k) are stored in
 * work; without, the stored factors are reused (a simplified Newton step:
 * only the residual is new). work: 12 doubles per row (S_k^-1, y_k); the
 * G_k live in s->G. Returns 0 on a singular block or a non-finite step. */
static int spline_step_chain(const spline_sys *s, rot_vec3 *w, double *work, int refactor,
                             double *step)
{
    size_t rows = s->rows;
    m3 *G = s->G; /* G[k] for k < rows - 1 (the last row has no C) */
    m3 *Si = (m3 *)(void *)work;
    rot_vec3 *y = (rot_vec3 *)(void *)(work + 9 * rows);
    row_cache cache = {0, 0, {0.0, 0.0, 0.0}, 0};
    for (size_t k = 0; k < rows; k++) {
        row_info ri = spline_row_info(s, k);
        int has_a = k > 0 && !ri.clamped && ri.lseg;
        m3 B;
        rot_vec3 r = rot_i_scale(spline_row(s, k, w, refactor ? &B : NULL, &cache), -1.0);
        if (has_a) { /* r -= A_k y_{k-1}, A_k = (2/h) J_r(phi) */
            const seg_geom *g = &s->g[ri.lseg];
            r = rot_i_sub(r, rot_i_scale(jr_apply(g->phi, &g->c, y[k - 1]), 2.0 * g->ih));
        }
        if (refactor) {
            m3 Am, Cm;
            const m3 *C = row_C(s, &ri, &Cm);
            if (has_a) {
                row_A(s, &ri, &Am);
                m3 AG = m3_mul(&Am, &G[k - 1]);
                B = m3_axpy(-1.0, &AG, &B);
            }
            if (!m3_inverse(&B, &Si[k]))
                return 0;
            if (k + 1 < rows)
                G[k] = C ? m3_mul(&Si[k], C) : m3_zero();
        }
        y[k] = m3_apply(&Si[k], r);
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
 * dw_k = y_k + Z_k dw_0; row 0 then is a 3x3 system for dw_0. work: 12
 * doubles per row (Z_k, y_k); the G_k live in s->G. */
static int spline_step_cyclic(const spline_sys *s, rot_vec3 *w, double *work, double *step)
{
    size_t N = s->rows;
    m3 *G = s->G; /* G[k], 1 <= k < N */
    m3 *Z = (m3 *)(void *)work;
    rot_vec3 *y = (rot_vec3 *)(void *)(work + 9 * N);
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
 * Quaternion jets: value and first two derivatives, for the analytic
 * omega and alpha of the De Casteljau (Bezier) and squad constructions.
 * slerp(A, B, u) = A exp(u log(A^* B)) is written through smooth functions
 * of squared norms only, so nothing is singular when A = B:
 *   D = A^* B = (v, w), x = |v|^2, log D = L v with L = atan2(|v|, w)/|v|
 *     = G(x/w^2)/w for w > 0 (G(y) = atan(sqrt y)/sqrt y),
 *   exp(u L v) = (u S(z) L v, C(z)), z = u^2 L^2 x,
 *     S(z) = sin(sqrt z)/sqrt z, C(z) = cos(sqrt z).
 * ==================================================================== */

typedef struct jet { double v, d, dd; } jet;
typedef struct qjet { rot_quat v, d, dd; } qjet;

static jet j_make(double v, double d, double dd)
{
    jet r = {v, d, dd};
    return r;
}

static jet j_mul(jet a, jet b)
{
    return j_make(a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd);
}

static jet j_div(jet a, jet b)
{
    double q = a.v / b.v;
    double qd = (a.d - q * b.d) / b.v;
    double qdd = (a.dd - 2.0 * qd * b.d - q * b.dd) / b.v;
    return j_make(q, qd, qdd);
}

/* f(x) given f, f', f'' at x.v (chain rule to second order). */
static jet j_compose(jet x, double f, double f1, double f2)
{
    return j_make(f, f1 * x.d, f2 * x.d * x.d + f1 * x.dd);
}

static jet j_sqrt(jet x)
{
    double r = sqrt(x.v);
    return j_compose(x, r, 0.5 / r, -0.25 / (r * x.v));
}

static jet j_atan2(jet y, jet x)
{
    double den = x.v * x.v + y.v * y.v;
    double num = x.v * y.d - y.v * x.d;
    double d1 = num / den;
    double numd = x.v * y.dd - y.v * x.dd;
    double dend = 2.0 * (x.v * x.d + y.v * y.d);
    return j_make(atan2(y.v, x.v), d1, (numd - d1 * dend) / den);
}

/* G(y) = atan(sqrt y)/sqrt y and derivatives. Series sum (-1)^k y^k/(2k+1)
 * below y = 0.1 (18 terms: truncation < 1e-19); above, G' = (1/(1+y) -
 * G)/(2y) and G'' = (-1/(1+y)^2 - 3 G')/(2y) lose at most ~eps/y^2. */
static jet j_G(jet y)
{
    double g, g1, g2;
    if (y.v < 0.1) {
        g = g1 = g2 = 0.0;
        for (int k = 17; k >= 0; k--) {
            double sg = (k & 1) ? -1.0 : 1.0, den = 2.0 * k + 1.0;
            g = g * y.v + sg / den;
            if (k >= 1)
                g1 = g1 * y.v + sg * k / den;
            if (k >= 2)
                g2 = g2 * y.v + sg * k * (k - 1) / den;
        }
    } else {
        double r = sqrt(y.v), op = 1.0 + y.v;
        g = atan(r) / r;
        g1 = (1.0 / op - g) / (2.0 * y.v);
        g2 = (-1.0 / (op * op) - 3.0 * g1) / (2.0 * y.v);
    }
    return j_compose(y, g, g1, g2);
}

/* S(z) = sin(sqrt z)/sqrt z and C(z) = cos(sqrt z) with derivatives:
 * C' = -S/2, C'' = -S'/2, S' = (C - S)/(2z), S'' = (-S/2 - 3 S')/(2z);
 * series below z = 1 (14 terms, truncation < 1e-25). */
static void j_SC(jet z, jet *S, jet *C)
{
    double s, s1, s2, c;
    if (z.v < 1.0) {
        s = s1 = s2 = c = 0.0;
        /* 1/(2k+1)! and 1/(2k)! built downwards from k = 13. */
        double fs[14], fc[14];
        fs[0] = 1.0;
        fc[0] = 1.0;
        for (int k = 1; k < 14; k++) {
            fc[k] = fs[k - 1] / (2.0 * k);
            fs[k] = fc[k] / (2.0 * k + 1.0);
        }
        for (int k = 13; k >= 0; k--) {
            double sg = (k & 1) ? -1.0 : 1.0;
            s = s * z.v + sg * fs[k];
            c = c * z.v + sg * fc[k];
            if (k >= 1)
                s1 = s1 * z.v + sg * k * fs[k];
            if (k >= 2)
                s2 = s2 * z.v + sg * k * (k - 1) * fs[k];
        }
    } else {
        double r = sqrt(z.v);
        s = sin(r) / r;
        c = cos(r);
        s1 = (c - s) / (2.0 * z.v);
        s2 = (-0.5 * s - 3.0 * s1) / (2.0 * z.v);
    }
    *S = j_compose(z, s, s1, s2);
    *C = j_compose(z, c, -0.5 * s, -0.5 * s1);
}

static qjet qj_const(rot_quat q)
{
    qjet r;
    r.v = q;
    r.d = r.dd = rot_i_quat(0.0, 0.0, 0.0, 0.0);
    return r;
}

static rot_quat q_add(rot_quat a, rot_quat b)
{
    return rot_i_quat(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w);
}

static rot_quat q_scale(rot_quat a, double s)
{
    return rot_i_quat(a.x * s, a.y * s, a.z * s, a.w * s);
}

static qjet qj_mul(const qjet *a, const qjet *b)
{
    qjet r;
    r.v = rot_i_qmul(a->v, b->v);
    r.d = q_add(rot_i_qmul(a->d, b->v), rot_i_qmul(a->v, b->d));
    r.dd = q_add(q_add(rot_i_qmul(a->dd, b->v), q_scale(rot_i_qmul(a->d, b->d), 2.0)),
                 rot_i_qmul(a->v, b->dd));
    return r;
}

static qjet qj_conj(const qjet *a)
{
    qjet r = {rot_i_qconj(a->v), rot_i_qconj(a->d), rot_i_qconj(a->dd)};
    return r;
}

/* L = atan2(|v|, w)/|v| for the unit D = (v, w), as a jet in x = |v|^2 and w. */
static jet j_logfactor(jet x, jet w)
{
    if (w.v > 0.0 && x.v < 0.25) {
        jet y = j_div(x, j_mul(w, w));
        return j_div(j_G(y), w);
    }
    jet nv = j_sqrt(x);
    return j_div(j_atan2(nv, w), nv);
}

/* The no-flip slerps of the Bezier/squad constructions follow the long arc
 * when the dot product is negative, except for ends within
 * CURVE_ANTIPODAL_TH = 2e-10 rad (|vec(A^* B)|^2 < 1e-20) of exactly
 * antipodal: there the long arc is a full turn about an axis that rounding
 * decides, with derivatives that overflow, and the short one (no motion at
 * B = -A, the same rotation) is taken. */
#define CURVE_ANTIPODAL_X 1e-20
#define CURVE_ANTIPODAL_TH 2e-10

/* slerp(A, B, u) = A exp(u log(A^* B)) without any sign flip, as a jet. */
static qjet qj_slerp(const qjet *A, const qjet *B, jet u)
{
    qjet Ac = qj_conj(A);
    qjet D = qj_mul(&Ac, B);
    rot_vec3 dv = rot_i_qvec(D.v);
    if (D.v.w < 0.0 && rot_i_dot3(dv, dv) < CURVE_ANTIPODAL_X) {
        /* B within 2e-10 rad of -A: without the flip nearly a full turn
         * about an axis that rounding decides, with derivatives of log that
         * overflow as the axis degenerates. Take the short path (no motion
         * at B = -A), as q_slerp_nf does: D -> -D. */
        D.v = rot_i_qneg(D.v);
        D.d = rot_i_qneg(D.d);
        D.dd = rot_i_qneg(D.dd);
    }
    rot_vec3 v0 = rot_i_qvec(D.v), v1 = rot_i_qvec(D.d), v2 = rot_i_qvec(D.dd);
    jet x = j_make(rot_i_dot3(v0, v0), 2.0 * rot_i_dot3(v0, v1),
                   2.0 * (rot_i_dot3(v1, v1) + rot_i_dot3(v0, v2)));
    jet w = j_make(D.v.w, D.d.w, D.dd.w);
    jet L = j_logfactor(x, w);
    jet uL = j_mul(u, L);
    jet z = j_mul(j_mul(uL, uL), x);
    jet S, C;
    j_SC(z, &S, &C);
    jet k = j_mul(uL, S);
    qjet E;
    E.v = rot_i_quat(k.v * v0.x, k.v * v0.y, k.v * v0.z, C.v);
    E.d = rot_i_quat(k.d * v0.x + k.v * v1.x, k.d * v0.y + k.v * v1.y,
                     k.d * v0.z + k.v * v1.z, C.d);
    E.dd = rot_i_quat(k.dd * v0.x + 2.0 * k.d * v1.x + k.v * v2.x,
                      k.dd * v0.y + 2.0 * k.d * v1.y + k.v * v2.y,
                      k.dd * v0.z + 2.0 * k.d * v1.z + k.v * v2.z, C.dd);
    return qj_mul(A, &E);
}

static inline rot_quat quat_exp_fast(rot_vec3 r);

/* Plain (value only) slerp without flip: a exp(u log(a^* b)). */
static rot_quat q_slerp_nf(rot_quat a, rot_quat b, double u)
{
    rot_vec3 phi = rot_i_quat_log(rot_i_qmul(rot_i_qconj(a), b));
    if (rot_i_qdot(a, b) < 0.0) { /* follow the arc as given (long way) */
        double th = rot_i_norm3(phi);
        /* except within 2e-10 rad of b = -a (as qj_slerp): the short path */
        if (th >= CURVE_ANTIPODAL_TH)
            phi = rot_i_scale(phi, (th - 2.0 * ROT_PI) / th);
    }
    return rot_i_qmul(a, quat_exp_fast(rot_i_scale(phi, u)));
}

/* omega = 2 vec(q^* q') / h, alpha = 2 vec(q^* q'') / h^2 for the jet in tau. */
static void qj_rates(const qjet *j, double h, rot_vec3 *omega, rot_vec3 *alpha)
{
    rot_quat qc = rot_i_qconj(j->v);
    if (omega)
        *omega = rot_i_scale(rot_i_qvec(rot_i_qmul(qc, j->d)), 2.0 / h);
    if (alpha)
        *alpha = rot_i_scale(rot_i_qvec(rot_i_qmul(qc, j->dd)), 2.0 / (h * h));
}

/* ======================================================================
 * Segment evaluation
 * ==================================================================== */

/* sin(x)/x and cos(x) as polynomials in z = x^2 for x in [0, pi/2]
 * (mpmath.chebyfit, 50 digits, on [0, (pi/2)^2]: errors 2.1e-19 relative
 * and 6.4e-21 absolute, far under an ulp), evaluated by Estrin's scheme;
 * the curve's exponential then needs no libm call for rotations up to pi,
 * the usual case. Coefficients from the highest power down. */
static const double sinc_z[9] = {
    2.7215660921125597e-15, -7.643025738964345e-13, 1.6058940847832492e-10,
    -2.505210688997513e-08, 2.7557319211223257e-06, -0.00019841269841208638,
    0.008333333333333186,   -0.16666666666666666,   1.0,
};
static const double cos_z[10] = {
    -1.51197786600161e-16, 4.776871733415368e-14,  -1.1470670142864075e-11,
    2.087675566605353e-09, -2.755731920964734e-07, 2.4801587301492586e-05,
    -0.001388888888888853, 0.04166666666666666,    -0.5,
    1.0,
};
#define HALF_PI_SQ 2.4674011002723395 /* (pi/2)^2 */

static inline double poly_sinc_z(double z)
{
    const double *c = sinc_z;
    double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    double e0 = c[8] + c[7] * z, e1 = c[6] + c[5] * z, e2 = c[4] + c[3] * z,
           e3 = c[2] + c[1] * z;
    return ((e0 + e1 * z2) + (e2 + e3 * z2) * z4) + c[0] * z8;
}

static inline double poly_cos_z(double z)
{
    const double *c = cos_z;
    double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    double e0 = c[9] + c[8] * z, e1 = c[7] + c[6] * z, e2 = c[5] + c[4] * z,
           e3 = c[3] + c[2] * z, e4 = c[1] + c[0] * z;
    return ((e0 + e1 * z2) + (e2 + e3 * z2) * z4) + e4 * z8;
}

/* sinc(theta/2) and cos(theta/2) of the rotation vector r, theta = |r|:
 * polynomials for theta <= pi (z = theta^2/4 <= (pi/2)^2, no sqrt), libm
 * beyond. */
static inline void half_sinc_cos(rot_vec3 r, double *sh, double *ch)
{
    double z = 0.25 * rot_i_dot3(r, r);
    if (z <= HALF_PI_SQ) {
        *sh = poly_sinc_z(z);
        *ch = poly_cos_z(z);
        return;
    }
    double h = 0.5 * rot_i_norm3(r);
    *sh = rot_i_sinc(h);
    *ch = cos(h);
}

/* Exp: the unit quaternion (sinc(theta/2) r/2, cos(theta/2)). Non-finite r
 * gives NaN. */
static inline rot_quat quat_exp_fast(rot_vec3 r)
{
    double sh, ch;
    half_sinc_cos(r, &sh, &ch);
    double k = 0.5 * sh;
    return rot_i_quat(k * r.x, k * r.y, k * r.z, ch);
}

static rot_quat seg_quat(const double *p)
{
    return rot_i_quat(p[0], p[1], p[2], p[3]);
}

static void eval_segment(const rot_curve *c, size_t i, double t, rot_quat *q, rot_vec3 *omega,
                         rot_vec3 *alpha)
{
    double t0 = c->t[i - 1], h = c->t[i] - t0;
    double tau = (t - t0) / h;
    const double *p = c->seg + (i - 1) * c->stride;
    rot_quat q0 = c->q[i - 1];
    switch (c->kind) {
    case ROT_CURVE_SLERP: {
        rot_vec3 phi = rot_i_vec3(p[0], p[1], p[2]);
        *q = rot_i_qmul(q0, quat_exp_fast(rot_i_scale(phi, tau)));
        if (omega)
            *omega = rot_i_scale(phi, 1.0 / h);
        if (alpha)
            *alpha = rot_i_vec3(0.0, 0.0, 0.0);
        return;
    }
    case ROT_CURVE_BEZIER:
    case ROT_CURVE_SQUAD: {
        rot_quat q1 = c->q[i], s0 = seg_quat(p), s1 = seg_quat(p + 4);
        if (!omega && !alpha) {
            if (c->kind == ROT_CURVE_BEZIER) {
                rot_quat a = q_slerp_nf(q0, s0, tau), b = q_slerp_nf(s0, s1, tau),
                         e = q_slerp_nf(s1, q1, tau);
                rot_quat d = q_slerp_nf(a, b, tau), f = q_slerp_nf(b, e, tau);
                *q = q_slerp_nf(d, f, tau);
            } else {
                *q = q_slerp_nf(q_slerp_nf(q0, q1, tau), q_slerp_nf(s0, s1, tau),
                                2.0 * tau * (1.0 - tau));
            }
        } else {
            jet u = j_make(tau, 1.0, 0.0);
            qjet P0 = qj_const(q0), P1 = qj_const(s0), P2 = qj_const(s1), P3 = qj_const(q1);
            qjet r;
            if (c->kind == ROT_CURVE_BEZIER) {
                qjet a = qj_slerp(&P0, &P1, u), b = qj_slerp(&P1, &P2, u),
                     e = qj_slerp(&P2, &P3, u);
                qjet d = qj_slerp(&a, &b, u), f = qj_slerp(&b, &e, u);
                r = qj_slerp(&d, &f, u);
            } else {
                qjet a = qj_slerp(&P0, &P3, u), b = qj_slerp(&P1, &P2, u);
                r = qj_slerp(&a, &b, j_make(2.0 * tau * (1.0 - tau), 2.0 - 4.0 * tau, -4.0));
            }
            *q = r.v;
            qj_rates(&r, h, omega, alpha);
        }
        rot_quat u;
        if (rot_i_quat_normalize(*q, &u))
            *q = u;
        return;
    }
    case ROT_CURVE_SPLINE:
    case ROT_CURVE_SPLINE_RECURSIVE:
    default: {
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
            *q = rot_i_qmul(q0, quat_exp_fast(r));
            return;
        }
        /* Exp and the Jacobian coefficients from one sin and one cos of
         * theta/2: with s = sinc(theta/2), c = cos(theta/2),
         * exp(r) = (s r / 2, c), beta = s^2 / 2, sinc(theta) = s c. */
        double th = rot_i_norm3(r), sh, ch;
        half_sinc_cos(r, &sh, &ch);
        *q = rot_i_qmul(q0, rot_i_quat(0.5 * sh * r.x, 0.5 * sh * r.y, 0.5 * sh * r.z, ch));
        rot_vec3 rp = rot_i_add(rot_i_add(rot_i_scale(phi, 3.0 * t2),
                                          rot_i_scale(b, 2.0 * tau - 3.0 * t2)),
                                rot_i_scale(cc, 1.0 - 3.0 * t2));
        so3_coefs k = so3_coefs_from(th, 0.5 * sh * sh, sh * ch, alpha != NULL);
        /* Park-Ravani: omega = J_r(r) r' / h; alpha = (J_r(r) r'' +
         * dJ_r[r'] r') / h^2. */
        if (omega)
            *omega = rot_i_scale(jr_apply(r, &k, rp), 1.0 / h);
        if (alpha) {
            rot_vec3 rpp = rot_i_add(rot_i_add(rot_i_scale(phi, 6.0 * tau),
                                               rot_i_scale(b, 2.0 - 6.0 * tau)),
                                     rot_i_scale(cc, -6.0 * tau));
            *alpha = rot_i_scale(rot_i_add(jr_apply(r, &k, rpp), jr_dir_quad(r, &k, rp)),
                                 1.0 / (h * h));
        }
        return;
    }
    }
}

/* Segment holding t among segments lo..hi (1 <= lo <= hi <= n-1): the
 * smallest i in [lo, hi] with t < t_i, or hi if there is none (so
 * t_{i-1} <= t < t_i, the last segment also holding t >= t_{n-1}, and
 * t < t_0 giving the first). Branch-free halving (the comparison becomes a
 * conditional move): random times cost no branch mispredictions. */
static size_t find_segment(const double *tk, size_t lo, size_t hi, double t)
{
    const double *base = tk + lo;
    size_t len = hi - lo + 1;
    while (len > 1) {
        size_t half = len / 2;
        base = (base[half - 1] <= t) ? base + half : base;
        len -= half;
    }
    size_t i = (size_t)(base - tk) + (*base <= t);
    return i > hi ? hi : i;
}

/* Segment of t through the time index: [t_0, t_{n-1}] is cut into n-1
 * equal buckets and bucket[j] is the segment holding the start of bucket j
 * (bucket[n-1] = n-1). The answer for t in bucket j lies in
 * [bucket[j], bucket[j+1]]; one segment of margin on each side absorbs the
 * rounding of j, and the exact comparisons of find_segment decide. For
 * evenly spread knots the range holds one or two segments: no search. */
static size_t segment_of(const rot_curve *c, double t)
{
    size_t n = c->n, nb = n - 1;
    double x = (t - c->t[0]) * c->bucket_scale;
    size_t j = x > 0.0 ? (x < (double)(nb - 1) ? (size_t)x : nb - 1) : 0; /* NaN: 0 */
    size_t lo = c->bucket[j], hi = c->bucket[j + 1];
    lo = lo > 1 ? lo - 1 : 1;
    hi = hi + 1 < n - 1 ? hi + 1 : n - 1;
    return find_segment(c->t, lo, hi, t);
}

static void build_bucket_index(rot_curve *c)
{
    size_t n = c->n, nb = n - 1, i = 1;
    double t0 = c->t[0], span = c->t[n - 1] - t0;
    c->bucket_scale = (double)nb / span;
    if (!(isfinite(span) && isfinite(c->bucket_scale) && c->bucket_scale > 0.0)) {
        /* span overflows: one bucket holding everything (plain search) */
        c->bucket_scale = 0.0;
        c->bucket[0] = 1;
        for (size_t j = 1; j <= nb; j++)
            c->bucket[j] = n - 1;
        return;
    }
    for (size_t j = 0; j < nb; j++) {
        double tj = t0 + span * ((double)j / (double)nb);
        while (i < n - 1 && tj >= c->t[i])
            i++;
        c->bucket[j] = i;
    }
    c->bucket[nb] = n - 1;
}

static void eval_at(const rot_curve *c, double t, size_t i, rot_quat *q, rot_vec3 *omega,
                    rot_vec3 *alpha)
{
    size_t n = c->n;
    if (n == 1 || (c->extrapolate != ROT_CURVE_EXTRAPOLATE_EXTEND &&
                   (t < c->t[0] || t > c->t[n - 1]))) {
        *q = (n == 1 || t < c->t[0]) ? c->q[0] : c->q[n - 1];
        if (omega)
            *omega = rot_i_vec3(0.0, 0.0, 0.0);
        if (alpha)
            *alpha = rot_i_vec3(0.0, 0.0, 0.0);
        return;
    }
    eval_segment(c, i, t, q, omega, alpha);
}

/* ROT_OK if t may be evaluated: finite; inside the domain under ERROR;
 * within ROT_CURVE_EXTEND_MAX end-segment lengths of the domain under
 * EXTEND (ROT_ERANGE beyond). */
static rot_status time_ok(const rot_curve *c, double t)
{
    if (!isfinite(t))
        return ROT_EDOM;
    double t0 = c->t[0], t1 = c->t[c->n - 1];
    if (t >= t0 && t <= t1)
        return ROT_OK;
    if (c->extrapolate == ROT_CURVE_EXTRAPOLATE_ERROR)
        return ROT_EDOM;
    if (c->extrapolate == ROT_CURVE_EXTRAPOLATE_EXTEND && c->n > 1) {
        double h = t < t0 ? c->t[1] - t0 : t1 - c->t[c->n - 2];
        double d = t < t0 ? t0 - t : t - t1;
        if (!(d <= ROT_CURVE_EXTEND_MAX * h))
            return ROT_ERANGE;
    }
    return ROT_OK;
}

rot_status rot_curve_eval(const rot_curve *curve, double t, rot_quat *q, rot_vec3 *omega,
                          rot_vec3 *alpha)
{
    if (!curve || !q)
        return ROT_EINVAL;
    rot_status st = time_ok(curve, t);
    if (st != ROT_OK)
        return st;
    size_t i = curve->n > 1 ? segment_of(curve, t) : 0;
    rot_quat qq;
    rot_vec3 w, a;
    eval_at(curve, t, i, &qq, omega ? &w : NULL, alpha ? &a : NULL);
    *q = qq;
    if (omega)
        *omega = w;
    if (alpha)
        *alpha = a;
    return ROT_OK;
}

/* ======================================================================
 * Runs of sorted samples inside one segment (rot_curve_eval_n)
 *
 * SLERP: q(tau) = q0 exp(tau phi) = cos(x) q0 + sin(x) q0 (n, 0) with
 * x = tau theta/2, n = phi/theta. Along a run of samples whose times
 * advance by a constant step dt, (cos x, sin x) turns by the same angle
 * d = dt theta/(2h) from one sample to the next, so it is carried by the
 * angle-addition recurrence in its modified form
 *   c' = c - (A c + S s),  s' = s + (S c - A s),  A = 1 - cos d, S = sin d
 * (A and S from the polynomials below, so small steps keep full relative
 * accuracy; the increments are O(d), so each step rounds by about half an
 * ulp of c and s, not more). Real sample times are rarely an exact
 * arithmetic progression (t_k = k/100 rounds each one): the phase of
 * sample r + p is corrected to first order by e = ((t - t_r) - p dt)
 * theta/(2h), while |e| <= RUN_JITTER (the neglected e^2/2 <= 2^-55 is
 * under a quarter of an ulp); a larger e (times not uniform) restarts from
 * an exact evaluation, and so does every RUN_RESTART-th sample, which
 * bounds the accumulated rounding. Each emitted (c, s) gets one Newton step
 * towards unit norm, g = (3 - c^2 - s^2)/2 (off the recurrence's chain), so
 * |q| - 1 stays at the rounding of the final combination. Measured against
 * rot_curve_eval sample by sample (test_eval_n_uniform_fast_path): at most
 * 3 eps per component with RUN_RESTART = 16 (2.75 with 4, 4 with 16 and no
 * Newton step, whose norm error then reached 5 eps). omega = phi/h and
 * alpha = 0 are exact.
 *
 * SPLINE (value only): q0 exp(r(tau)) = cos(|r|/2) q0 + (sinc(|r|/2)/2)
 * q0 (r, 0), and q0 (r, 0) is the same cubic in tau with quaternion
 * coefficients q0 (phi, 0), q0 (b, 0), q0 (c, 0), formed once per run: no
 * quaternion product per sample.
 * ==================================================================== */

#define RUN_RESTART 16
#define RUN_JITTER 0x1p-27

/* 1 - cos(sqrt z) from the cos_z polynomial: -z times its terms of degree
 * >= 1 divided by z (no cancellation for small z). */
static inline double poly_omc_z(double z)
{
    const double *c = cos_z;
    double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    double e0 = c[8] + c[7] * z, e1 = c[6] + c[5] * z, e2 = c[4] + c[3] * z,
           e3 = c[2] + c[1] * z;
    return -z * ((((e0 + e1 * z2) + (e2 + e3 * z2) * z4)) + c[0] * z8);
}

static inline rot_quat quat_comb(double a, rot_quat p, double b, rot_quat r)
{
    return rot_i_quat(a * p.x + b * r.x, a * p.y + b * r.y, a * p.z + b * r.z,
                      a * p.w + b * r.w);
}

/* The samples t[0], t[1], ... (at most m) that lie in segment i, i.e. in
 * [lo, lim) with lo = t_{i-1} and lim = t_i (just above t_i for the last
 * segment); t[0] must. Returns how many were evaluated (>= 1). */
static size_t run_slerp(const rot_curve *c, size_t i, double lim, const double *t, size_t m,
                        rot_quat *q)
{
    const double *p = c->seg + (i - 1) * c->stride;
    rot_vec3 phi = rot_i_vec3(p[0], p[1], p[2]);
    double t0 = c->t[i - 1], h = c->t[i] - t0;
    rot_quat q0 = c->q[i - 1];
    double th = rot_i_norm3(phi), hth = 0.5 * th, rate = hth / h;
    /* phi/th component-wise: 1/th overflows for a subnormal step */
    rot_vec3 nv = th > 0.0 ? rot_i_vec3(phi.x / th, phi.y / th, phi.z / th) : rot_i_vec3(0.0, 0.0, 0.0);
    rot_quat qn = rot_i_qmul(q0, rot_i_quat(nv.x, nv.y, nv.z, 0.0));
    size_t j = 0;
    for (;;) {
        /* exact evaluation at t[j] (in the segment) */
        double tr = t[j];
        double x = (tr - t0) / h * hth, z = x * x;
        double cs = poly_cos_z(z), sn = x * poly_sinc_z(z);
        q[j] = quat_comb(cs, q0, sn, qn);
        size_t end = m - j > RUN_RESTART ? j + RUN_RESTART : m, k = j + 1;
        if (k >= m || !(t[k] >= t0 && t[k] < lim))
            return k;
        if (k >= end) { /* RUN_RESTART == 1 */
            j = k;
            continue;
        }
        double dt = t[k] - tr, d = dt * rate, dz = d * d;
        double A = poly_omc_z(dz), S = d * poly_sinc_z(dz), pk = 0.0;
        for (; k < end; k++) {
            double tk = t[k];
            if (!(tk >= t0 && tk < lim))
                return k; /* left the segment */
            pk += 1.0;
            double e = ((tk - tr) - pk * dt) * rate;
            if (!(fabs(e) <= RUN_JITTER))
                break; /* not uniform: restart here */
            double c1 = cs - (A * cs + S * sn), s1 = sn + (S * cs - A * sn);
            cs = c1;
            sn = s1;
            /* the phase correction, then one Newton step for 1/|(c, s)|
             * (its drift is a few eps at most): |q| stays 1 to rounding */
            double ce = cs - e * sn, se = sn + e * cs;
            double g = 1.5 - 0.5 * (ce * ce + se * se);
            q[k] = quat_comb(g * ce, q0, g * se, qn);
        }
        if (k >= m || !(t[k] >= t0 && t[k] < lim))
            return k;
        j = k;
    }
}

static size_t run_spline(const rot_curve *c, size_t i, double lim, const double *t, size_t m,
                         rot_quat *q)
{
    const double *p = c->seg + (i - 1) * c->stride;
    double t0 = c->t[i - 1], h = c->t[i] - t0;
    rot_quat q0 = c->q[i - 1];
    rot_quat P = rot_i_qmul(q0, rot_i_quat(p[0], p[1], p[2], 0.0)),
             B = rot_i_qmul(q0, rot_i_quat(p[3], p[4], p[5], 0.0)),
             C = rot_i_qmul(q0, rot_i_quat(p[6], p[7], p[8], 0.0));
    size_t k = 0;
    for (; k < m; k++) {
        double tk = t[k];
        if (!(tk >= t0 && tk < lim))
            break;
        double tau = (tk - t0) / h, t2 = tau * tau, t3 = t2 * tau;
        double u2 = t2 - t3, u1 = tau - t3;
        rot_quat R = rot_i_quat(P.x * t3 + B.x * u2 + C.x * u1, P.y * t3 + B.y * u2 + C.y * u1,
                                P.z * t3 + B.z * u2 + C.z * u1, P.w * t3 + B.w * u2 + C.w * u1);
        double z = 0.25 * rot_i_qdot(R, R);
        if (!(z <= HALF_PI_SQ)) { /* |r| > pi: the libm path */
            eval_segment(c, i, tk, &q[k], NULL, NULL);
            continue;
        }
        q[k] = quat_comb(poly_cos_z(z), q0, 0.5 * poly_sinc_z(z), R);
    }
    return k;
}

rot_status rot_curve_eval_n(const rot_curve *curve, const double *t, size_t n, rot_quat *q,
                            rot_vec3 *omega, rot_vec3 *alpha)
{
    if (n == 0)
        return ROT_OK;
    if (!curve || !t || !q || !rot_i_size_ok(n, sizeof(rot_quat)))
        return ROT_EINVAL;
    double dom0 = curve->t[0], dom1 = curve->t[curve->n - 1];
    for (size_t k = 0; k < n; k++) {
        if (t[k] >= dom0 && t[k] <= dom1)
            continue; /* the common case, inside the domain */
        rot_status st = time_ok(curve, t[k]);
        if (st != ROT_OK)
            return st;
    }
    size_t nk = curve->n, i = 1;
    double prev = (double)INFINITY;
    int runs = nk > 1 && (curve->kind == ROT_CURVE_SLERP ||
                          ((curve->kind == ROT_CURVE_SPLINE ||
                            curve->kind == ROT_CURVE_SPLINE_RECURSIVE) &&
                           !omega && !alpha));
    for (size_t k = 0; k < n; k++) {
        double tk = t[k];
        if (nk > 1) {
            if (tk >= prev) {
                /* Walk forward a few segments, then fall back to a search
                 * over the rest. */
                int steps = 0;
                while (i < nk - 1 && tk >= curve->t[i] && steps < 8) {
                    i++;
                    steps++;
                }
                if (i < nk - 1 && tk >= curve->t[i])
                    i = find_segment(curve->t, i, nk - 1, tk);
            } else {
                i = segment_of(curve, tk);
            }
        }
        prev = tk;
        double lo = curve->t[i - 1], hi = curve->t[i];
        /* the segment is [lo, hi), the last one [lo, hi] */
        double lim = i == nk - 1 ? nextafter(hi, (double)INFINITY) : hi;
        if (runs && tk >= lo && tk < lim) {
            /* the samples that follow in segment i, in one go */
            size_t e;
            if (curve->kind == ROT_CURVE_SLERP) {
                e = k + run_slerp(curve, i, lim, t + k, n - k, q + k);
                if (omega || alpha) { /* constant on the segment: exact */
                    const double *p = curve->seg + (i - 1) * curve->stride;
                    rot_vec3 w = rot_i_scale(rot_i_vec3(p[0], p[1], p[2]), 1.0 / (hi - lo));
                    for (size_t j = k; j < e; j++) {
                        if (omega)
                            omega[j] = w;
                        if (alpha)
                            alpha[j] = rot_i_vec3(0.0, 0.0, 0.0);
                    }
                }
            } else {
                e = k + run_spline(curve, i, lim, t + k, n - k, q + k);
            }
            prev = t[e - 1];
            k = e - 1;
            continue;
        }
        eval_at(curve, tk, i, &q[k], omega ? &omega[k] : NULL, alpha ? &alpha[k] : NULL);
    }
    return ROT_OK;
}

/* ======================================================================
 * Construction
 * ==================================================================== */

void rot_curve_options_init(rot_curve_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->version = ROT_CURVE_OPTIONS_VERSION;
    opt->end = ROT_CURVE_END_NATURAL;
    opt->omega_start = rot_i_vec3(0.0, 0.0, 0.0);
    opt->omega_end = rot_i_vec3(0.0, 0.0, 0.0);
    opt->tangent = ROT_CURVE_TANGENT_CATMULL_ROM;
    opt->extrapolate = ROT_CURVE_EXTRAPOLATE_CLAMP;
}

/* Non-uniform Catmull-Rom tangent at a key between steps (hl, pl), (hr, pr). */
static rot_vec3 catmull_rom(double hl, rot_vec3 pl, double hr, rot_vec3 pr)
{
    return rot_i_scale(rot_i_add(rot_i_scale(pl, hr / hl), rot_i_scale(pr, hl / hr)),
                       1.0 / (hl + hr));
}

/* Knot tangents (body rates) for Bezier/squad, with effective spacings he
 * (h_i, or 1 for the uniform Shoemake rule). phi[i], he[i] for segment i. */
static void bezier_tangents(size_t n, const rot_vec3 *phi, const double *he,
                            const rot_curve_options *o, rot_vec3 *w)
{
    for (size_t k = 1; k + 1 < n; k++)
        w[k] = catmull_rom(he[k], phi[k], he[k + 1], phi[k + 1]);
    if (o->end == ROT_CURVE_END_PERIODIC) {
        w[0] = w[n - 1] = catmull_rom(he[n - 1], phi[n - 1], he[1], phi[1]);
    } else if (o->end == ROT_CURVE_END_CLAMPED) {
        /* Given in time units; he/h converts for the uniform rule. */
        w[0] = o->omega_start;
        w[n - 1] = o->omega_end;
    } else if (n == 2) {
        w[0] = w[1] = rot_i_scale(phi[1], 1.0 / he[1]);
    } else {
        w[0] = rot_i_scale(rot_i_sub(rot_i_scale(phi[1], 3.0 / he[1]), w[1]), 0.5);
        w[n - 1] = rot_i_scale(rot_i_sub(rot_i_scale(phi[n - 1], 3.0 / he[n - 1]), w[n - 2]),
                               0.5);
    }
}

static void put_quat(double *p, rot_quat q)
{
    p[0] = q.x;
    p[1] = q.y;
    p[2] = q.z;
    p[3] = q.w;
}

static double vmax(rot_vec3 v)
{
    return fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
}

static rot_status build_bezier_squad(rot_curve *c, const rot_curve_options *o, rot_vec3 *phi,
                                     double *he, rot_vec3 *w)
{
    size_t n = c->n;
    int uniform = o->tangent == ROT_CURVE_TANGENT_SHOEMAKE;
    for (size_t i = 1; i < n; i++)
        he[i] = uniform ? 1.0 : c->t[i] - c->t[i - 1];
    bezier_tangents(n, phi, he, o, w);
    if (uniform && o->end == ROT_CURVE_END_CLAMPED) {
        /* The end rates are in time units: in tau units they are h w. */
        w[0] = rot_i_scale(w[0], c->t[1] - c->t[0]);
        w[n - 1] = rot_i_scale(w[n - 1], c->t[n - 1] - c->t[n - 2]);
    }
    for (size_t i = 1; i < n; i++) {
        double *p = c->seg + (i - 1) * c->stride;
        rot_quat qa = c->q[i - 1], qb = c->q[i];
        rot_vec3 ta = rot_i_scale(w[i - 1], he[i]), tb = rot_i_scale(w[i], he[i]);
        if (c->kind == ROT_CURVE_BEZIER) {
            /* The Bezier's rate at tau = 0 is 3 log(P0^-1 P1) (De Casteljau). */
            put_quat(p, rot_i_qmul(qa, rot_i_quat_exp(rot_i_scale(ta, 1.0 / 3.0))));
            put_quat(p + 4, rot_i_qmul(qb, rot_i_quat_exp(rot_i_scale(tb, -1.0 / 3.0))));
        } else {
            /* squad's rate at tau = 0 is phi_i + 2 log(q_{i-1}^-1 s^+), at
             * tau = 1 it is phi_i - 2 log(q_i^-1 s^-). */
            put_quat(p, rot_i_qmul(qa, rot_i_quat_exp(rot_i_scale(rot_i_sub(ta, phi[i]), 0.5))));
            put_quat(p + 4,
                     rot_i_qmul(qb, rot_i_quat_exp(rot_i_scale(rot_i_sub(phi[i], tb), 0.5))));
        }
    }
    return ROT_OK;
}

static rot_status build_spline(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                               seg_geom *g, rot_vec3 *w, double *work)
{
    size_t n = c->n;
    for (size_t i = 1; i < n; i++) {
        g[i].phi = phi[i];
        g[i].h = c->t[i] - c->t[i - 1];
        g[i].ih = 1.0 / g[i].h;
        double th = rot_i_norm3(phi[i]);
        g[i].c = so3_coefs_all(th, &g[i].d);
    }
    spline_sys s;
    s.n = n;
    s.end = o->end;
    s.rows = o->end == ROT_CURVE_END_PERIODIC ? n - 1 : n;
    s.w_start = o->omega_start;
    s.w_end = o->omega_end;
    s.g = g;
    s.G = (m3 *)(void *)c->seg;
    rot_status st = spline_solve(&s, w, work);
    if (st != ROT_OK)
        return st;
    for (size_t i = 1; i < n; i++) {
        double *p = c->seg + (i - 1) * c->stride;
        rot_vec3 cc = rot_i_scale(w[i - 1], g[i].h);
        rot_vec3 v = rot_i_scale(jri_apply(&g[i], w[i]), g[i].h);
        rot_vec3 b = rot_i_sub(rot_i_sub(rot_i_scale(phi[i], 3.0), rot_i_scale(cc, 2.0)), v);
        p[0] = phi[i].x; p[1] = phi[i].y; p[2] = phi[i].z;
        p[3] = b.x; p[4] = b.y; p[5] = b.z;
        p[6] = cc.x; p[7] = cc.y; p[8] = cc.z;
    }
    return ROT_OK;
}

/* Park and Ravani's recursion: the first segment starts at rest (b = c = 0),
 * each next one takes c and b from omega and alpha at the end of the
 * previous: c_{i+1} = h_{i+1} omega_i, b_{i+1} = h_{i+1}^2 alpha_i / 2,
 * a_{i+1} = phi_{i+1} - b_{i+1} - c_{i+1}. */
static rot_status build_recursive(rot_curve *c, const rot_vec3 *phi)
{
    size_t n = c->n;
    double phimax = 0.0;
    for (size_t i = 1; i < n; i++)
        phimax = fmax(phimax, rot_i_norm3(phi[i]));
    double bound = ROT_CURVE_RECURSIVE_GROWTH * phimax;
    rot_vec3 b = rot_i_vec3(0.0, 0.0, 0.0), cc = b;
    for (size_t i = 1; i < n; i++) {
        if (i > 1) {
            /* End of segment i-1: r'(1) = 3 phi - b - 2c, r''(1) = 6 phi -
             * 4b - 6c (= 3a + 2b + c and 6a + 2b with a = phi - b - c). */
            double hp = c->t[i - 1] - c->t[i - 2], h = c->t[i] - c->t[i - 1];
            rot_vec3 pp = phi[i - 1];
            so3_coefs k = so3_coefs_at(rot_i_norm3(pp), 1);
            rot_vec3 v = rot_i_sub(rot_i_sub(rot_i_scale(pp, 3.0), b), rot_i_scale(cc, 2.0));
            rot_vec3 acc = rot_i_sub(rot_i_sub(rot_i_scale(pp, 6.0), rot_i_scale(b, 4.0)),
                                     rot_i_scale(cc, 6.0));
            rot_vec3 omega = rot_i_scale(jr_apply(pp, &k, v), 1.0 / hp);
            rot_vec3 alpha = rot_i_scale(rot_i_add(jr_apply(pp, &k, acc), jr_dir_quad(pp, &k, v)),
                                         1.0 / (hp * hp));
            cc = rot_i_scale(omega, h);
            b = rot_i_scale(alpha, 0.5 * h * h);
        }
        rot_vec3 a = rot_i_sub(rot_i_sub(phi[i], b), cc);
        double m = fmax(vmax(a), fmax(vmax(b), vmax(cc)));
        if (!(m <= bound))
            return ROT_ERANGE;
        double *p = c->seg + (i - 1) * c->stride;
        p[0] = phi[i].x; p[1] = phi[i].y; p[2] = phi[i].z;
        p[3] = b.x; p[4] = b.y; p[5] = b.z;
        p[6] = cc.x; p[7] = cc.y; p[8] = cc.z;
    }
    return ROT_OK;
}

static size_t kind_stride(rot_curve_kind kind)
{
    switch (kind) {
    case ROT_CURVE_SLERP:
        return 3;
    case ROT_CURVE_BEZIER:
    case ROT_CURVE_SQUAD:
        return 8;
    case ROT_CURVE_SPLINE:
    case ROT_CURVE_SPLINE_RECURSIVE:
        return 9;
    default:
        return 0;
    }
}

rot_status rot_curve_create(rot_curve_kind kind, const double *times, const rot_quat *keys,
                            size_t n, rot_curve **out)
{
    return rot_curve_create_ex(kind, times, keys, n, NULL, out);
}

rot_status rot_curve_create_ex(rot_curve_kind kind, const double *times, const rot_quat *keys,
                               size_t n, const rot_curve_options *opt, rot_curve **out)
{
    if (!times || !keys || !out || n == 0)
        return ROT_EINVAL;
    size_t stride = kind_stride(kind);
    if (stride == 0)
        return ROT_EINVAL;
    rot_curve_options o;
    if (opt) {
        if (opt->version != ROT_CURVE_OPTIONS_VERSION)
            return ROT_EINVAL;
        o = *opt;
    } else {
        rot_curve_options_init(&o);
    }
    if ((int)o.end < 0 || (int)o.end > 2 || (int)o.tangent < 0 || (int)o.tangent > 1 ||
        (int)o.extrapolate < 0 || (int)o.extrapolate > 2)
        return ROT_EINVAL;
    int uses_end = kind == ROT_CURVE_BEZIER || kind == ROT_CURVE_SQUAD || kind == ROT_CURVE_SPLINE;
    if (!uses_end)
        o.end = ROT_CURVE_END_NATURAL;
    if (o.end == ROT_CURVE_END_PERIODIC && n < 3)
        return ROT_EINVAL;
    if (o.end == ROT_CURVE_END_CLAMPED &&
        (!rot_i_isfinite_vec3(&o.omega_start) || !rot_i_isfinite_vec3(&o.omega_end)))
        return ROT_EDOM;
    /* Sizes first (before reading the arrays): header, n times, n keys,
     * (n-1) segments. */
    size_t head = (sizeof(rot_curve) + 7) / 8 * 8;
    if (!rot_i_size_ok(n, sizeof(double) * (1 + 4 + stride) + sizeof(size_t)))
        return ROT_EINVAL;
    size_t body = n * sizeof(double) * (1 + 4) + (n - 1) * stride * sizeof(double) +
                  (n > 1 ? n * sizeof(size_t) : 0);
    if (body > SIZE_MAX - head)
        return ROT_EINVAL;
    /* Work space of the construction (freed before returning): phi for
     * every kind; the tangents and spacings for BEZIER/SQUAD; the knot
     * rates, the block solver's 12 doubles per row and the segment
     * geometry (10) for SPLINE. */
    size_t work_doubles = kind == ROT_CURVE_SPLINE ? 6 + 12 + sizeof(seg_geom) / sizeof(double)
                        : kind == ROT_CURVE_BEZIER || kind == ROT_CURVE_SQUAD ? 7
                                                                              : 3;
    if (!rot_i_size_ok(n, work_doubles * sizeof(double)))
        return ROT_EINVAL;
    int range = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(times[i]) || (i > 0 && !(times[i] > times[i - 1])))
            return ROT_EDOM;
        if (i > 0 && !isfinite(times[i] - times[i - 1]))
            return ROT_EDOM; /* spacing overflows */
        if (i > 0 && times[i] - times[i - 1] < ROT_CURVE_MIN_SPACING)
            range = 1; /* reported after the EDOM checks */
        /* exactly the keys rot_i_quat_normalize refuses (zero or not
         * finite); they are normalised once, below */
        const rot_quat *kq = &keys[i];
        if (!rot_i_isfinite_quat(kq) ||
            (kq->x == 0.0 && kq->y == 0.0 && kq->z == 0.0 && kq->w == 0.0))
            return ROT_EDOM;
    }
    if (range)
        return ROT_ERANGE;
    unsigned char *mem = malloc(head + body);
    double *work = malloc(n * work_doubles * sizeof(double));
    if (!mem || !work) {
        free(mem);
        free(work);
        return ROT_ENOMEM;
    }
    rot_curve *c = (rot_curve *)(void *)mem;
    c->kind = kind;
    c->extrapolate = o.extrapolate;
    c->n = n;
    c->stride = stride;
    c->bytes = head + body;
    c->t = (double *)(void *)(mem + head);
    c->q = (rot_quat *)(void *)(c->t + n);
    c->seg = (double *)(void *)(c->q + n);
    c->bucket = n > 1 ? (size_t *)(void *)(c->seg + (n - 1) * stride) : NULL;
    c->bucket_scale = 0.0;
    /* work: phi (3n doubles); then for BEZIER/SQUAD the tangents (3n) and
     * spacings (n), for SPLINE the knot rates (3n), the solver's 12n and the
     * segment geometry (10n). */
    rot_vec3 *phi = (rot_vec3 *)(void *)work;
    for (size_t i = 0; i < n; i++) {
        c->t[i] = times[i];
        rot_quat u = keys[i];
        (void)rot_i_quat_normalize(keys[i], &u);
        if (i > 0 && rot_i_qdot(c->q[i - 1], u) < 0.0)
            u = rot_i_qneg(u);
        c->q[i] = u;
        phi[i] = i > 0 ? rot_i_quat_log(rot_i_qmul(rot_i_qconj(c->q[i - 1]), u))
                       : rot_i_vec3(0.0, 0.0, 0.0);
    }
    if (n > 1)
        build_bucket_index(c);
    rot_status st = ROT_OK;
    if (o.end == ROT_CURVE_END_PERIODIC && rot_quat_distance(&c->q[0], &c->q[n - 1]) >
                                               ROT_CURVE_PERIODIC_TOLERANCE)
        st = ROT_EDOM;
    if (st == ROT_OK && n > 1) {
        switch (kind) {
        case ROT_CURVE_SLERP:
            for (size_t i = 1; i < n; i++) {
                double *p = c->seg + (i - 1) * stride;
                p[0] = phi[i].x;
                p[1] = phi[i].y;
                p[2] = phi[i].z;
            }
            break;
        case ROT_CURVE_BEZIER:
        case ROT_CURVE_SQUAD:
            st = build_bezier_squad(c, &o, phi, work + 6 * n, phi + n);
            break;
        case ROT_CURVE_SPLINE:
            st = build_spline(c, &o, phi, (seg_geom *)(void *)(work + 18 * n), phi + n,
                              work + 6 * n);
            break;
        case ROT_CURVE_SPLINE_RECURSIVE:
        default:
            st = build_recursive(c, phi);
            break;
        }
    }
    free(work);
    if (st == ROT_OK) {
        /* Rates or coefficients that overflowed (extreme steps over tiny
         * spacings) make a curve that cannot be evaluated: refuse it. */
        const double *p = c->seg;
        for (size_t i = 0; i + 1 < n && st == ROT_OK; i++)
            for (size_t j = 0; j < stride; j++)
                if (!isfinite(p[i * stride + j]))
                    st = ROT_ERANGE;
    }
    if (st != ROT_OK) {
        free(mem);
        return st;
    }
    *out = c;
    return ROT_OK;
}

void rot_curve_free(rot_curve *curve)
{
    free(curve);
}

rot_curve_kind rot_curve_get_kind(const rot_curve *curve)
{
    return curve ? curve->kind : ROT_CURVE_SLERP;
}

size_t rot_curve_key_count(const rot_curve *curve)
{
    return curve ? curve->n : 0;
}

void rot_curve_domain(const rot_curve *curve, double *t0, double *t1)
{
    if (!curve)
        return;
    if (t0)
        *t0 = curve->t[0];
    if (t1)
        *t1 = curve->t[curve->n - 1];
}

size_t rot_curve_memory(const rot_curve *curve)
{
    return curve ? curve->bytes : 0;
}
