/*
 * curve_bezier.c -- the BEZIER and SQUAD curve kinds: Shoemake's cubic
 * Bezier through De Casteljau's construction with slerp (1985) and squad
 * (1987), with time-corrected (non-uniform Catmull-Rom) or Shoemake's
 * uniform tangents, evaluated with analytic omega and alpha through
 * quaternion jets.
 *
 * References:
 *   K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985.
 *   K. Shoemake, "Quaternion calculus and fast animation", SIGGRAPH course
 *     notes 1987 (squad).
 *   Non-uniform Catmull-Rom tangents: the derivation in the documentation of
 *     the `splines` Python package (M. Geier), "Catmull-Rom, non-uniform".
 *
 * Segment data: the two inner control points of segment i (Bezier: P1, P2;
 * squad: s_i^+, s_{i+1}^-), 8 doubles; the outer ones are the keys i, i+1.
 * Build work: the tangents (3 doubles per key) and spacings (1).
 */
#include "curve_kind.h"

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

/* slerp(A, B, u) = A exp(u log(A^* B)) without any sign flip, as a jet:
 * the arc of rot_i_no_flip_step (the long one when A.B < 0), with
 * numerics.h's near-antipodal policy: within ROT_I_ANTIPODAL_TH rad of
 * B = -A the long arc's axis n = vec(A^* B)/|vec(A^* B)| (the body x axis
 * when that is exactly 0) is set by rounding, and the derivatives of the
 * general form (through log) overflow; there the axis is held fixed and
 * the derivatives come from the angle alpha = 2 atan2(n.v, w) only, which
 * keeps omega and alpha finite, the value being the value form's arc.
 * The value part is the value form's own (rot_i_slerp_no_flip of the
 * values), not the jet's product: the series and cut-offs of the jet differ
 * from numerics.h's, so the jet's value would differ from it in the last
 * bits, and q would depend on whether omega or alpha were asked for; with
 * the value form's value, the chain of values is that of the value-only
 * evaluation, bit for bit (the derivatives still come from the jet, which
 * is consistent with it to rounding). */
/* qj_slerp in two parts: what depends only on the ends (D = A^* B, the
 * branch, log's factor L as a jet, or the antipodal branch's angle jet),
 * and the rest at u. An arc with constant ends (the first De Casteljau
 * level, squad's two arcs) is prepared once per run of samples; the
 * results are qj_slerp's bit for bit (the same operations). */
typedef struct qj_arc {
    int anti;            /* the near-antipodal branch */
    rot_vec3 v0, v1, v2; /* vec of D and of its derivatives */
    rot_vec3 n;          /* anti: the held axis */
    jet x, L;            /* general: |v|^2 and L as jets */
    jet ang;             /* anti: atan2(n.v, w) = alpha / 2 as a jet */
    rot_quat bv;         /* the value of B, for the value part */
} qj_arc;

static inline qj_arc qj_arc_prepare(const qjet *A, const qjet *B)
{
    qjet Ac = qj_conj(A);
    qjet D = qj_mul(&Ac, B);
    qj_arc r;
    r.bv = B->v;
    r.v0 = rot_i_qvec(D.v);
    r.v1 = rot_i_qvec(D.d);
    r.v2 = rot_i_qvec(D.dd);
    jet w = j_make(D.v.w, D.d.w, D.dd.w);
    r.anti = D.v.w < 0.0 && rot_i_dot3(r.v0, r.v0) < ROT_I_ANTIPODAL_X;
    if (r.anti) {
        double vn = rot_i_norm3(r.v0);
        /* component-wise: 1/vn would overflow for a subnormal vn */
        r.n = vn == 0.0 ? rot_i_vec3(1.0, 0.0, 0.0)
                        : rot_i_vec3(r.v0.x / vn, r.v0.y / vn, r.v0.z / vn);
        jet sj = j_make(vn, rot_i_dot3(r.n, r.v1), rot_i_dot3(r.n, r.v2));
        r.ang = j_atan2(sj, w);
        r.x = r.L = j_make(0.0, 0.0, 0.0);
        return r;
    }
    r.n = rot_i_vec3(0.0, 0.0, 0.0);
    r.ang = j_make(0.0, 0.0, 0.0);
    r.x = j_make(rot_i_dot3(r.v0, r.v0), 2.0 * rot_i_dot3(r.v0, r.v1),
                 2.0 * (rot_i_dot3(r.v1, r.v1) + rot_i_dot3(r.v0, r.v2)));
    r.L = j_logfactor(r.x, w);
    return r;
}

static inline qjet qj_arc_at(const qj_arc *r, const qjet *A, jet u)
{
    qjet E;
    if (r->anti) {
        rot_vec3 n = r->n;
        jet half = j_mul(u, r->ang); /* u alpha / 2 */
        double sn = sin(half.v), cs = cos(half.v);
        jet S = j_compose(half, sn, cs, -sn), C = j_compose(half, cs, -sn, -cs);
        E.v = rot_i_quat(S.v * n.x, S.v * n.y, S.v * n.z, C.v);
        E.d = rot_i_quat(S.d * n.x, S.d * n.y, S.d * n.z, C.d);
        E.dd = rot_i_quat(S.dd * n.x, S.dd * n.y, S.dd * n.z, C.dd);
        qjet res = qj_mul(A, &E);
        res.v = rot_i_slerp_no_flip(A->v, r->bv, u.v);
        return res;
    }
    rot_vec3 v0 = r->v0, v1 = r->v1, v2 = r->v2;
    jet uL = j_mul(u, r->L);
    jet z = j_mul(j_mul(uL, uL), r->x);
    jet S, C;
    j_SC(z, &S, &C);
    jet k = j_mul(uL, S);
    E.v = rot_i_quat(k.v * v0.x, k.v * v0.y, k.v * v0.z, C.v);
    E.d = rot_i_quat(k.d * v0.x + k.v * v1.x, k.d * v0.y + k.v * v1.y,
                     k.d * v0.z + k.v * v1.z, C.d);
    E.dd = rot_i_quat(k.dd * v0.x + 2.0 * k.d * v1.x + k.v * v2.x,
                      k.dd * v0.y + 2.0 * k.d * v1.y + k.v * v2.y,
                      k.dd * v0.z + 2.0 * k.d * v1.z + k.v * v2.z, C.dd);
    qjet res = qj_mul(A, &E);
    res.v = rot_i_slerp_no_flip(A->v, r->bv, u.v);
    return res;
}

static qjet qj_slerp(const qjet *A, const qjet *B, jet u)
{
    qj_arc r = qj_arc_prepare(A, B);
    return qj_arc_at(&r, A, u);
}

/* Plain (value only) slerp without flip: the library's one
 * (rot_i_slerp_no_flip, same arc and near-antipodal policy as qj_slerp). */
static rot_quat q_slerp_nf(rot_quat a, rot_quat b, double u)
{
    return rot_i_slerp_no_flip(a, b, u);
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
 * Tangents and control points
 * ==================================================================== */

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


/* The knot tangents of both kinds in tau units of each side: he[i] (the
 * spacing, or 1 for the uniform Shoemake rule) and w[k] (body rates). */
static void knot_rates(const rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                       double *he, rot_vec3 *w)
{
    size_t n = c->k.n;
    const double *t = c->k.t;
    int uniform = o->tangent == ROT_CURVE_TANGENT_SHOEMAKE;
    for (size_t i = 1; i < n; i++)
        he[i] = uniform ? 1.0 : t[i] - t[i - 1];
    bezier_tangents(n, phi, he, o, w);
    if (uniform && o->end == ROT_CURVE_END_CLAMPED) {
        /* The end rates are in time units: in tau units they are h w. */
        w[0] = rot_i_scale(w[0], t[1] - t[0]);
        w[n - 1] = rot_i_scale(w[n - 1], t[n - 1] - t[n - 2]);
    }
}

/* The two inner control points of every segment from the knot rates.
 * work: he (n doubles), then w (3n). */
static void control_points_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                                 double *work, int squad)
{
    size_t n = c->k.n;
    double *he = work;
    rot_vec3 *w = (rot_vec3 *)(void *)(work + n);
    knot_rates(c, o, phi, he, w);
    for (size_t i = 1; i < n; i++) {
        double *p = rot_i_curve_seg_w(c, i - 1);
        rot_quat qa = c->q[i - 1], qb = c->q[i];
        rot_vec3 ta = rot_i_scale(w[i - 1], he[i]), tb = rot_i_scale(w[i], he[i]);
        rot_vec3 va, vb;
        if (squad) {
            /* squad's rate at tau = 0 is phi_i + 2 log(q_{i-1}^-1 s^+), at
             * tau = 1 it is phi_i - 2 log(q_i^-1 s^-). */
            va = rot_i_scale(rot_i_sub(ta, phi[i]), 0.5);
            vb = rot_i_scale(rot_i_sub(phi[i], tb), 0.5);
        } else {
            /* The Bezier's rate at tau = 0 is 3 log(P0^-1 P1) (De Casteljau). */
            va = rot_i_scale(ta, 1.0 / 3.0);
            vb = rot_i_scale(tb, -1.0 / 3.0);
        }
        put_quat(p, rot_i_qmul(qa, rot_i_quat_exp(va)));
        put_quat(p + 4, rot_i_qmul(qb, rot_i_quat_exp(vb)));
    }
}

static rot_status bezier_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                               double *work, const void *key_data)
{
    (void)key_data;
    control_points_build(c, o, phi, work, 0);
    return ROT_OK;
}

static rot_status squad_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                              double *work, const void *key_data)
{
    (void)key_data;
    control_points_build(c, o, phi, work, 1);
    return ROT_OK;
}

/* ======================================================================
 * Evaluation
 * ==================================================================== */

static rot_quat seg_quat(const double *p)
{
    return rot_i_quat(p[0], p[1], p[2], p[3]);
}

static int q_same(rot_quat a, rot_quat b)
{
    return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}

/* A segment whose four control points coincide (identical keys with zero
 * tangents) is constant: the key and exactly zero rates, for every tau (the
 * slerps would reproduce the point only to rounding, and the final
 * normalisation is not idempotent). */
static int constant_segment(rot_quat q0, rot_quat s0, rot_quat s1, rot_quat q1, rot_quat *q,
                            rot_vec3 *omega, rot_vec3 *alpha)
{
    if (!(q_same(q0, s0) && q_same(q0, s1) && q_same(q0, q1)))
        return 0;
    *q = q0;
    if (omega)
        *omega = rot_i_vec3(0.0, 0.0, 0.0);
    if (alpha)
        *alpha = rot_i_vec3(0.0, 0.0, 0.0);
    return 1;
}

static void finish(rot_quat *q)
{
    rot_quat u;
    if (rot_i_quat_normalize(*q, &u))
        *q = u;
}

/* The jet paths (rates asked for), split so that a run of samples
 * prepares the constant-ended arcs once (qj_arc_prepare). */
typedef struct bezier_arcs {
    qjet P[4];    /* the control points as constant jets */
    qj_arc a[3];  /* Bezier: P0 P1, P1 P2, P2 P3; squad: P0 P3, P1 P2 */
} bezier_arcs;

static void bezier_arcs_prepare(rot_quat q0, rot_quat s0, rot_quat s1, rot_quat q1,
                                bezier_arcs *r)
{
    r->P[0] = qj_const(q0);
    r->P[1] = qj_const(s0);
    r->P[2] = qj_const(s1);
    r->P[3] = qj_const(q1);
    for (int i = 0; i < 3; i++)
        r->a[i] = qj_arc_prepare(&r->P[i], &r->P[i + 1]);
}

static void squad_arcs_prepare(rot_quat q0, rot_quat s0, rot_quat s1, rot_quat q1,
                               bezier_arcs *r)
{
    r->P[0] = qj_const(q0);
    r->P[1] = qj_const(s0);
    r->P[2] = qj_const(s1);
    r->P[3] = qj_const(q1);
    r->a[0] = qj_arc_prepare(&r->P[0], &r->P[3]);
    r->a[1] = qj_arc_prepare(&r->P[1], &r->P[2]);
}

/* De Casteljau's jets at tau (before finish). */
static inline void bezier_jet(const bezier_arcs *r, double tau, double h, rot_quat *q,
                              rot_vec3 *omega, rot_vec3 *alpha)
{
    jet u = j_make(tau, 1.0, 0.0);
    qjet a = qj_arc_at(&r->a[0], &r->P[0], u), b = qj_arc_at(&r->a[1], &r->P[1], u),
         e = qj_arc_at(&r->a[2], &r->P[2], u);
    qjet d = qj_slerp(&a, &b, u), f = qj_slerp(&b, &e, u);
    qjet j = qj_slerp(&d, &f, u);
    *q = j.v;
    qj_rates(&j, h, omega, alpha);
}

/* squad's jets at tau (before finish). */
static inline void squad_jet(const bezier_arcs *r, double tau, double h, rot_quat *q,
                             rot_vec3 *omega, rot_vec3 *alpha)
{
    jet u = j_make(tau, 1.0, 0.0);
    qjet a = qj_arc_at(&r->a[0], &r->P[0], u), b = qj_arc_at(&r->a[1], &r->P[1], u);
    qjet j = qj_slerp(&a, &b, j_make(2.0 * tau * (1.0 - tau), 2.0 - 4.0 * tau, -4.0));
    *q = j.v;
    qj_rates(&j, h, omega, alpha);
}

static void bezier_eval(const rot_curve *c, size_t seg, double tau, double h, rot_quat *q,
                        rot_vec3 *omega, rot_vec3 *alpha)
{
    const double *p = rot_i_curve_seg(c, seg);
    rot_quat q0 = c->q[seg], q1 = c->q[seg + 1], s0 = seg_quat(p), s1 = seg_quat(p + 4);
    if (constant_segment(q0, s0, s1, q1, q, omega, alpha))
        return;
    if (!omega && !alpha) {
        rot_quat a = q_slerp_nf(q0, s0, tau), b = q_slerp_nf(s0, s1, tau),
                 e = q_slerp_nf(s1, q1, tau);
        rot_quat d = q_slerp_nf(a, b, tau), f = q_slerp_nf(b, e, tau);
        *q = q_slerp_nf(d, f, tau);
    } else {
        bezier_arcs arcs;
        bezier_arcs_prepare(q0, s0, s1, q1, &arcs);
        bezier_jet(&arcs, tau, h, q, omega, alpha);
    }
    finish(q);
}

static void squad_eval(const rot_curve *c, size_t seg, double tau, double h, rot_quat *q,
                       rot_vec3 *omega, rot_vec3 *alpha)
{
    const double *p = rot_i_curve_seg(c, seg);
    rot_quat q0 = c->q[seg], q1 = c->q[seg + 1], s0 = seg_quat(p), s1 = seg_quat(p + 4);
    if (constant_segment(q0, s0, s1, q1, q, omega, alpha))
        return;
    if (!omega && !alpha) {
        *q = q_slerp_nf(q_slerp_nf(q0, q1, tau), q_slerp_nf(s0, s1, tau),
                        2.0 * tau * (1.0 - tau));
    } else {
        bezier_arcs arcs;
        squad_arcs_prepare(q0, s0, s1, q1, &arcs);
        squad_jet(&arcs, tau, h, q, omega, alpha);
    }
    finish(q);
}

/* ======================================================================
 * Runs of sorted samples inside one segment (rot_curve_eval_n)
 *
 * The arcs whose ends are fixed on the segment (the first De Casteljau
 * level of the Bezier: q0 s0, s0 s1, s1 q1; squad's q0 q1 and s0 s1) take
 * their angle once per run (rot_i_slerp_arc_prepare): the samples are those
 * of bezier_eval / squad_eval bit for bit. With rates (jet_run) the
 * same for the jets' arcs (qj_arc_prepare).
 * ==================================================================== */

/* With rates: the jets, the constant-ended arcs prepared once per run. */
static size_t jet_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                      rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha, int squad)
{
    const double *p = rot_i_curve_seg(c, seg);
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    rot_quat q0 = c->q[seg], q1 = c->q[seg + 1], s0 = seg_quat(p), s1 = seg_quat(p + 4);
    rot_quat cq;
    rot_vec3 cw, ca;
    int constant = constant_segment(q0, s0, s1, q1, &cq, &cw, &ca);
    bezier_arcs arcs;
    if (!constant) {
        if (squad)
            squad_arcs_prepare(q0, s0, s1, q1, &arcs);
        else
            bezier_arcs_prepare(q0, s0, s1, q1, &arcs);
    }
    size_t k = 0;
    for (; k < m; k++) {
        double tk = t[k];
        if (!(tk >= t0 && tk < lim))
            break;
        rot_vec3 *w = omega ? &omega[k] : NULL, *a = alpha ? &alpha[k] : NULL;
        if (constant) {
            q[k] = cq;
            if (w)
                *w = cw;
            if (a)
                *a = ca;
            continue;
        }
        double tau = (tk - t0) / h;
        if (squad)
            squad_jet(&arcs, tau, h, &q[k], w, a);
        else
            bezier_jet(&arcs, tau, h, &q[k], w, a);
        finish(&q[k]);
    }
    return k;
}

/* Runs of sorted samples inside one segment, values only: the arcs whose
 * ends are fixed for the segment (BEZIER's first De Casteljau level,
 * squad's two outer arcs) are prepared once per run; the results are those
 * of bezier_eval / squad_eval bit for bit. With rates: jet_run. */
static size_t value_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                        rot_quat *q, int squad)
{
    const double *p = rot_i_curve_seg(c, seg);
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    rot_quat q0 = c->q[seg], q1 = c->q[seg + 1], s0 = seg_quat(p), s1 = seg_quat(p + 4);
    rot_quat cq;
    int constant = constant_segment(q0, s0, s1, q1, &cq, NULL, NULL);
    rot_i_slerp_arc_prep p0 = {0.0, 0.0, 0}, p1 = p0, p2 = p0;
    if (!constant && squad) {
        p0 = rot_i_slerp_arc_prepare(q0, q1);
        p1 = rot_i_slerp_arc_prepare(s0, s1);
    } else if (!constant) {
        p0 = rot_i_slerp_arc_prepare(q0, s0);
        p1 = rot_i_slerp_arc_prepare(s0, s1);
        p2 = rot_i_slerp_arc_prepare(s1, q1);
    }
    size_t k = 0;
    for (; k < m; k++) {
        double tk = t[k];
        if (!(tk >= t0 && tk < lim))
            break;
        if (constant) {
            q[k] = cq;
            continue;
        }
        double tau = (tk - t0) / h;
        if (squad) {
            q[k] = q_slerp_nf(rot_i_slerp_arc_at(q0, q1, &p0, tau),
                              rot_i_slerp_arc_at(s0, s1, &p1, tau), 2.0 * tau * (1.0 - tau));
        } else {
            rot_quat a = rot_i_slerp_arc_at(q0, s0, &p0, tau),
                     b = rot_i_slerp_arc_at(s0, s1, &p1, tau),
                     e = rot_i_slerp_arc_at(s1, q1, &p2, tau);
            rot_quat d = q_slerp_nf(a, b, tau), f = q_slerp_nf(b, e, tau);
            q[k] = q_slerp_nf(d, f, tau);
        }
        finish(&q[k]);
    }
    return k;
}

static size_t bezier_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                         rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    if (omega || alpha)
        return jet_run(c, seg, lim, t, m, q, omega, alpha, 0);
    return value_run(c, seg, lim, t, m, q, 0);
}

static size_t squad_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                        rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    if (omega || alpha)
        return jet_run(c, seg, lim, t, m, q, omega, alpha, 1);
    return value_run(c, seg, lim, t, m, q, 1);
}

const rot_i_curve_kind rot_i_curve_bezier = {
    ROT_CURVE_BEZIER, "bezier",
    8, /* seg_doubles: two control points */
    0, /* key_doubles */
    4, /* work_doubles: spacing and tangent per key */
    1, /* uses_end */
    2, /* keys_per_segment */
    ROT_POSE_TRANSLATION_HERMITE, /* pose_translation */
    bezier_build, bezier_eval, bezier_run,
};

const rot_i_curve_kind rot_i_curve_squad = {
    ROT_CURVE_SQUAD, "squad",
    8, /* seg_doubles: s_i^+, s_{i+1}^- */
    0, /* key_doubles */
    4, /* work_doubles: spacing and tangent per key */
    1, /* uses_end */
    2, /* keys_per_segment */
    ROT_POSE_TRANSLATION_HERMITE, /* pose_translation */
    squad_build, squad_eval, squad_run,
};
