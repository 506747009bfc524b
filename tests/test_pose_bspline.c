/* test_pose_bspline.c -- pose B-splines (split and SE(3) modes).
 *
 * References, independent of src/pose_bspline.c:
 *   - split positions: the matrix form of the uniform cubic B-spline,
 *     p(u) = [1 u u^2 u^3] M [p_i .. p_{i+3}]^T, M = (1/6)[1 4 1 0; -3 0 3 0;
 *     3 -6 3 0; -1 3 -3 1] (Qin 2000), transcribed here;
 *   - split rotations: rot_bspline of the same knots and rotations;
 *   - SE(3): the product T_i prod_j exp(Bt_j log(T_{i+j-1}^-1 T_{i+j})) with
 *     Bt_j = sum_{l >= j} of the matrix-form basis, composed here from the
 *     public rot_se3_exp / rot_se3_log / rot_pose_compose (checked against
 *     mpmath in test_se3.c);
 *   - every rate against central finite differences of the returned poses
 *     or rates; every Jacobian against central finite differences over
 *     perturbed control poses (a new spline per perturbation).
 */
#include "testutil.h"

#include "testutil_case.h"

static rot_vec3 v3(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

static const rot_pose_bspline_mode MODES[2] = {ROT_POSE_BSPLINE_SPLIT, ROT_POSE_BSPLINE_SE3};

/* n random control poses; `big` makes some relative rotations near pi. */
static void make_ctrl(rot_pose *c, size_t n, unsigned seed, int big)
{
    t_rng r = {seed};
    rot_quat q = t_rng_quat(&r);
    for (size_t k = 0; k < n; k++) {
        double ang = big && (k % 2) ? 3.0 : 0.8 * t_rng_uniform(&r);
        rot_vec3 ax = v3(t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r));
        double nn = t_vnorm(&ax);
        rot_vec3 phi = v3(ax.x / nn * ang, ax.y / nn * ang, ax.z / nn * ang);
        rot_quat e, qn;
        rot_quat_from_rotvec(&phi, &e);
        rot_quat_mul(&q, &e, &qn);
        q = qn;
        c[k].q = q;
        c[k].t = v3(2 * t_rng_normal(&r), 2 * t_rng_normal(&r), 2 * t_rng_normal(&r));
    }
}

/* The matrix form: non-cumulative basis B_0..B_3 at u, and its u-derivatives. */
static void matrix_basis(double u, double B[4], double dB[4], double ddB[4])
{
    static const double M[4][4] = {
        {1, 4, 1, 0}, {-3, 0, 3, 0}, {3, -6, 3, 0}, {-1, 3, -3, 1}};
    double uu[4] = {1, u, u * u, u * u * u}, du[4] = {0, 1, 2 * u, 3 * u * u},
           ddu[4] = {0, 0, 2, 6 * u};
    for (int j = 0; j < 4; j++) {
        B[j] = dB[j] = ddB[j] = 0;
        for (int r = 0; r < 4; r++) {
            B[j] += uu[r] * M[r][j] / 6;
            dB[j] += du[r] * M[r][j] / 6;
            ddB[j] += ddu[r] * M[r][j] / 6;
        }
    }
}

static double pose_err(const rot_pose *a, const rot_pose *b)
{
    return fmax(rot_quat_distance(&a->q, &b->q), t_vec_diff(&a->t, &b->t));
}

#define NC 9
#define T0 0.5
#define DT 0.25

START_TEST(test_split_matches_references)
{
    rot_pose c[NC];
    make_ctrl(c, NC, 7, 0);
    rot_quat q[NC];
    for (int k = 0; k < NC; k++)
        q[k] = c[k].q;
    rot_pose_bspline *s;
    rot_bspline *rs;
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, ROT_POSE_BSPLINE_SPLIT, &s),
                     ROT_OK);
    ck_assert_int_eq(rot_bspline_create_uniform(T0, DT, q, NC, &rs), ROT_OK);
    for (int k = 0; k <= 120; k++) {
        double t = T0 + (NC - 3) * DT * k / 120.0;
        rot_pose p;
        rot_pose_bspline_rates r;
        ck_assert_int_eq(rot_pose_bspline_eval(s, t, &p, &r), ROT_OK);
        rot_quat rq;
        rot_vec3 w, a;
        ck_assert_int_eq(rot_bspline_eval(rs, t, &rq, &w, &a), ROT_OK);
        ck_assert(t_quat_diff(&p.q, &rq) == 0.0);
        ck_assert(t_vec_diff(&r.body_velocity.phi, &w) == 0.0);
        ck_assert(t_vec_diff(&r.body_acceleration.phi, &a) == 0.0);
        /* matrix form */
        double uf = (t - T0) / DT;
        int i = (int)floor(uf);
        if (i > NC - 4)
            i = NC - 4;
        double u = uf - i, B[4], dB[4], ddB[4];
        matrix_basis(u, B, dB, ddB);
        rot_vec3 x = v3(0, 0, 0), v = x, ac = x;
        for (int j = 0; j < 4; j++) {
            const rot_vec3 *pj = &c[i + j].t;
            x = v3(x.x + B[j] * pj->x, x.y + B[j] * pj->y, x.z + B[j] * pj->z);
            v = v3(v.x + dB[j] / DT * pj->x, v.y + dB[j] / DT * pj->y, v.z + dB[j] / DT * pj->z);
            ac = v3(ac.x + ddB[j] / (DT * DT) * pj->x, ac.y + ddB[j] / (DT * DT) * pj->y,
                    ac.z + ddB[j] / (DT * DT) * pj->z);
        }
        ck_assert_msg(t_vec_diff(&p.t, &x) < 1e-14, "position at %g", t);
        ck_assert(t_vec_diff(&r.world_velocity, &v) < 1e-12);
        ck_assert(t_vec_diff(&r.world_acceleration, &ac) < 1e-10);
    }
    rot_pose_bspline_free(s);
    rot_bspline_free(rs);
}
END_TEST

/* The SE(3) product transcribed with the public group functions. */
static void se3_reference(const rot_pose *c, double t, rot_pose *out)
{
    double uf = (t - T0) / DT;
    int i = (int)floor(uf);
    if (i > NC - 4)
        i = NC - 4;
    double u = uf - i, B[4], dB[4], ddB[4];
    matrix_basis(u, B, dB, ddB);
    rot_pose T = c[i];
    for (int j = 1; j <= 3; j++) {
        double bt = 0;
        for (int l = j; l < 4; l++)
            bt += B[l];
        rot_pose inv, rel, e;
        rot_twist d;
        rot_pose_inverse(&c[i + j - 1], &inv);
        rot_pose_compose(&inv, &c[i + j], &rel);
        ck_assert_int_eq(rot_se3_log(&rel, &d), ROT_OK);
        d.rho = v3(d.rho.x * bt, d.rho.y * bt, d.rho.z * bt);
        d.phi = v3(d.phi.x * bt, d.phi.y * bt, d.phi.z * bt);
        ck_assert_int_eq(rot_se3_exp(&d, &e), ROT_OK);
        rot_pose_compose(&T, &e, &T);
    }
    *out = T;
}

START_TEST(test_se3_matches_product)
{
    for (int big = 0; big < 2; big++) {
        rot_pose c[NC];
        make_ctrl(c, NC, 11 + (unsigned)big, big);
        rot_quat q[NC];
        for (int k = 0; k < NC; k++)
            q[k] = c[k].q;
        rot_pose_bspline *s;
        rot_bspline *rs;
        ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, ROT_POSE_BSPLINE_SE3, &s),
                         ROT_OK);
        ck_assert_int_eq(rot_bspline_create_uniform(T0, DT, q, NC, &rs), ROT_OK);
        for (int k = 0; k <= 120; k++) {
            double t = T0 + (NC - 3) * DT * k / 120.0;
            rot_pose p, ref;
            rot_pose_bspline_rates r;
            ck_assert_int_eq(rot_pose_bspline_eval(s, t, &p, &r), ROT_OK);
            se3_reference(c, t, &ref);
            ck_assert_msg(pose_err(&p, &ref) < 1e-13, "SE3 at %g: %g", t, pose_err(&p, &ref));
            rot_quat rq;
            rot_vec3 w, a;
            ck_assert_int_eq(rot_bspline_eval(rs, t, &rq, &w, &a), ROT_OK);
            ck_assert(t_quat_diff(&p.q, &rq) < 1e-14);
            ck_assert(t_vec_diff(&r.body_velocity.phi, &w) < 1e-12);
            ck_assert(t_vec_diff(&r.body_acceleration.phi, &a) < 1e-10);
        }
        rot_pose_bspline_free(s);
        rot_bspline_free(rs);
    }
}
END_TEST

static rot_twist tw_sub_scale(const rot_twist *a, const rot_twist *b, double s)
{
    rot_twist r = {v3((a->rho.x - b->rho.x) * s, (a->rho.y - b->rho.y) * s,
                      (a->rho.z - b->rho.z) * s),
                   v3((a->phi.x - b->phi.x) * s, (a->phi.y - b->phi.y) * s,
                      (a->phi.z - b->phi.z) * s)};
    return r;
}

static double tw_diff(const rot_twist *a, const rot_twist *b)
{
    return fmax(t_vec_diff(&a->rho, &b->rho), t_vec_diff(&a->phi, &b->phi));
}

static rot_vec3 vsub_scale(rot_vec3 a, rot_vec3 b, double s)
{
    return v3((a.x - b.x) * s, (a.y - b.y) * s, (a.z - b.z) * s);
}

/* Rates vs central differences, both modes, uniform and non-uniform. */
START_TEST(test_rates_vs_finite_differences)
{
    const double h = 1e-5;
    double knots[NC + 4];
    for (int k = 0; k < NC + 4; k++)
        knots[k] = 0.3 * k + 0.05 * (k % 3) + 0.02 * k * k;
    for (int m = 0; m < 2; m++)
        for (int nonuni = 0; nonuni < 2; nonuni++) {
            rot_pose c[NC];
            make_ctrl(c, NC, 21, 0);
            rot_pose_bspline *s;
            ck_assert_int_eq(nonuni ? rot_pose_bspline_create(knots, NC + 4, c, MODES[m], &s)
                                    : rot_pose_bspline_create_uniform(T0, DT, c, NC, MODES[m], &s),
                             ROT_OK);
            double a0, a1;
            rot_pose_bspline_domain(s, &a0, &a1);
            for (int k = 1; k < 40; k++) {
                double t = a0 + (a1 - a0) * (k + 0.37) / 40.5;
                rot_pose p, pp, pm;
                rot_pose_bspline_rates r, rp, rm;
                ck_assert_int_eq(rot_pose_bspline_eval(s, t, &p, &r), ROT_OK);
                ck_assert_int_eq(rot_pose_bspline_eval(s, t + h, &pp, &rp), ROT_OK);
                ck_assert_int_eq(rot_pose_bspline_eval(s, t - h, &pm, &rm), ROT_OK);
                /* body twist: log(T^-1 T(t +- h)) / 2h */
                rot_pose inv, d;
                rot_twist lp, lm;
                rot_pose_inverse(&p, &inv);
                rot_pose_compose(&inv, &pp, &d);
                rot_se3_log(&d, &lp);
                rot_pose_compose(&inv, &pm, &d);
                rot_se3_log(&d, &lm);
                rot_twist fv = tw_sub_scale(&lp, &lm, 0.5 / h);
                double sc = 1 + tw_diff(&r.body_velocity, &(rot_twist){{0, 0, 0}, {0, 0, 0}});
                ck_assert_msg(tw_diff(&fv, &r.body_velocity) < 1e-7 * sc, "mode %d vel", m);
                rot_twist fa = tw_sub_scale(&rp.body_velocity, &rm.body_velocity, 0.5 / h);
                ck_assert_msg(tw_diff(&fa, &r.body_acceleration) < 1e-6 * sc * sc,
                              "mode %d acc %g", m, tw_diff(&fa, &r.body_acceleration));
                rot_vec3 wv = vsub_scale(pp.t, pm.t, 0.5 / h);
                ck_assert(t_vec_diff(&wv, &r.world_velocity) < 1e-7 * sc);
                rot_vec3 wa = vsub_scale(rp.world_velocity, rm.world_velocity, 0.5 / h);
                ck_assert(t_vec_diff(&wa, &r.world_acceleration) < 1e-6 * sc * sc);
                rot_vec3 wal = vsub_scale(rp.world_omega, rm.world_omega, 0.5 / h);
                ck_assert(t_vec_diff(&wal, &r.world_alpha) < 1e-6 * sc * sc);
                rot_vec3 wo;
                rot_quat_rotate(&p.q, &r.body_velocity.phi, &wo);
                ck_assert(t_vec_diff(&wo, &r.world_omega) < 1e-13 * sc);
            }
            rot_pose_bspline_free(s);
        }
}
END_TEST

/* C2 at the interior knots: pose, velocities and accelerations agree from
 * both sides (limits at +- eps). */
START_TEST(test_c2_at_knots)
{
    double knots[NC + 4];
    for (int k = 0; k < NC + 4; k++)
        knots[k] = 0.3 * k + 0.07 * (k % 2);
    const double eps = 1e-9;
    for (int m = 0; m < 2; m++) {
        rot_pose c[NC];
        make_ctrl(c, NC, 31, 0);
        rot_pose_bspline *s;
        ck_assert_int_eq(rot_pose_bspline_create(knots, NC + 4, c, MODES[m], &s), ROT_OK);
        for (int k = 4; k < NC; k++) {
            rot_pose pa, pb;
            rot_pose_bspline_rates ra, rb;
            ck_assert_int_eq(rot_pose_bspline_eval(s, knots[k] - eps, &pa, &ra), ROT_OK);
            ck_assert_int_eq(rot_pose_bspline_eval(s, knots[k] + eps, &pb, &rb), ROT_OK);
            ck_assert(pose_err(&pa, &pb) < 1e-7);
            ck_assert(tw_diff(&ra.body_velocity, &rb.body_velocity) < 1e-6);
            ck_assert_msg(tw_diff(&ra.body_acceleration, &rb.body_acceleration) < 1e-5,
                          "mode %d knot %d: %g", m, k,
                          tw_diff(&ra.body_acceleration, &rb.body_acceleration));
        }
        rot_pose_bspline_free(s);
    }
}
END_TEST

START_TEST(test_nonuniform_equals_uniform)
{
    double knots[NC + 4];
    for (int k = 0; k < NC + 4; k++)
        knots[k] = T0 + (k - 3) * DT;
    for (int m = 0; m < 2; m++) {
        rot_pose c[NC];
        make_ctrl(c, NC, 41, 0);
        rot_pose_bspline *s, *u;
        ck_assert_int_eq(rot_pose_bspline_create(knots, NC + 4, c, MODES[m], &s), ROT_OK);
        ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, MODES[m], &u), ROT_OK);
        for (int k = 0; k <= 50; k++) {
            double t = T0 + (NC - 3) * DT * k / 50.0;
            rot_pose a, b;
            rot_pose_bspline_rates ra, rb;
            ck_assert_int_eq(rot_pose_bspline_eval(s, t, &a, &ra), ROT_OK);
            ck_assert_int_eq(rot_pose_bspline_eval(u, t, &b, &rb), ROT_OK);
            ck_assert(pose_err(&a, &b) < 1e-13);
            ck_assert(tw_diff(&ra.body_acceleration, &rb.body_acceleration) < 1e-10);
        }
        rot_pose_bspline_free(s);
        rot_pose_bspline_free(u);
    }
}
END_TEST

/* Per-mode perturbation of control k along direction e (0..5). */
static void perturb(rot_pose_bspline_mode mode, rot_pose *c, int e, double h)
{
    rot_twist x = {{0, 0, 0}, {0, 0, 0}};
    double *comp[6] = {&x.rho.x, &x.rho.y, &x.rho.z, &x.phi.x, &x.phi.y, &x.phi.z};
    *comp[e] = h;
    if (mode == ROT_POSE_BSPLINE_SE3) {
        rot_pose d;
        rot_se3_exp(&x, &d);
        rot_pose_compose(c, &d, c);
    } else {
        rot_quat d, q;
        rot_quat_from_rotvec(&x.phi, &d);
        rot_quat_mul(&c->q, &d, &q);
        c->q = q;
        c->t = v3(c->t.x + x.rho.x, c->t.y + x.rho.y, c->t.z + x.rho.z);
    }
}

/* The quantities a Jacobian row block is of: pose difference (mode's
 * chart), velocity, acceleration as 6-vectors. */
static void pose_chart(rot_pose_bspline_mode mode, const rot_pose *p, const rot_pose *q,
                       double out[6])
{
    if (mode == ROT_POSE_BSPLINE_SE3) {
        rot_pose inv, d;
        rot_twist l;
        rot_pose_inverse(p, &inv);
        rot_pose_compose(&inv, q, &d);
        rot_se3_log(&d, &l);
        double v[6] = {l.rho.x, l.rho.y, l.rho.z, l.phi.x, l.phi.y, l.phi.z};
        memcpy(out, v, sizeof v);
    } else {
        rot_quat ci, d;
        rot_vec3 r;
        rot_quat_conj(&p->q, &ci);
        rot_quat_mul(&ci, &q->q, &d);
        rot_quat_to_rotvec(&d, &r);
        double v[6] = {q->t.x - p->t.x, q->t.y - p->t.y, q->t.z - p->t.z, r.x, r.y, r.z};
        memcpy(out, v, sizeof v);
    }
}

static void rates6(rot_pose_bspline_mode mode, const rot_pose_bspline_rates *r, int acc,
                   double out[6])
{
    const rot_twist *x = acc ? &r->body_acceleration : &r->body_velocity;
    rot_vec3 lin = mode == ROT_POSE_BSPLINE_SE3 ? x->rho
                                                : (acc ? r->world_acceleration : r->world_velocity);
    double v[6] = {lin.x, lin.y, lin.z, x->phi.x, x->phi.y, x->phi.z};
    memcpy(out, v, sizeof v);
}

START_TEST(test_jacobians_vs_finite_differences)
{
    const double h = 1e-6;
    for (int m = 0; m < 2; m++)
        for (int big = 0; big < 2; big++) {
            rot_pose c[NC];
            make_ctrl(c, NC, 51 + (unsigned)big, big);
            rot_pose_bspline *s;
            ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, MODES[m], &s), ROT_OK);
            const double ts[4] = {T0 + 0.1 * DT, T0 + 1.5 * DT, T0 + 3.77 * DT, T0 + 6 * DT};
            for (int it = 0; it < 4; it++) {
                double t = ts[it];
                size_t first = 999;
                double jp[6][24], jv[6][24], ja[6][24];
                ck_assert_int_eq(rot_pose_bspline_jacobian(s, t, &first, jp, jv, ja), ROT_OK);
                ck_assert(first <= NC - 4);
                rot_pose p0;
                rot_pose_bspline_rates r0;
                rot_pose_bspline_eval(s, t, &p0, &r0);
                for (int k = 0; k < 4; k++)
                    for (int e = 0; e < 6; e++) {
                        rot_pose cp[NC], cm[NC];
                        memcpy(cp, c, sizeof c);
                        memcpy(cm, c, sizeof c);
                        perturb(MODES[m], &cp[first + (size_t)k], e, h);
                        perturb(MODES[m], &cm[first + (size_t)k], e, -h);
                        rot_pose_bspline *sp, *sm;
                        ck_assert_int_eq(
                            rot_pose_bspline_create_uniform(T0, DT, cp, NC, MODES[m], &sp), ROT_OK);
                        ck_assert_int_eq(
                            rot_pose_bspline_create_uniform(T0, DT, cm, NC, MODES[m], &sm), ROT_OK);
                        rot_pose pp, pm;
                        rot_pose_bspline_rates rp, rm;
                        rot_pose_bspline_eval(sp, t, &pp, &rp);
                        rot_pose_bspline_eval(sm, t, &pm, &rm);
                        double dp[6], dm[6], vp[6], vm[6], ap[6], am[6];
                        pose_chart(MODES[m], &p0, &pp, dp);
                        pose_chart(MODES[m], &p0, &pm, dm);
                        rates6(MODES[m], &rp, 0, vp);
                        rates6(MODES[m], &rm, 0, vm);
                        rates6(MODES[m], &rp, 1, ap);
                        rates6(MODES[m], &rm, 1, am);
                        int col = 6 * k + e;
                        for (int r = 0; r < 6; r++) {
                            double fp = (dp[r] - dm[r]) / (2 * h);
                            double fv = (vp[r] - vm[r]) / (2 * h);
                            double fa = (ap[r] - am[r]) / (2 * h);
                            ck_assert_msg(fabs(fp - jp[r][col]) < 1e-7 * (1 + fabs(fp)),
                                          "mode %d big %d t %g jpose[%d][%d] %g vs fd %g", m, big,
                                          t, r, col, jp[r][col], fp);
                            ck_assert_msg(fabs(fv - jv[r][col]) < 1e-6 * (1 + fabs(fv)),
                                          "mode %d big %d t %g jvel[%d][%d] %g vs fd %g", m, big,
                                          t, r, col, jv[r][col], fv);
                            ck_assert_msg(fabs(fa - ja[r][col]) < 1e-5 * (1 + fabs(fa)),
                                          "mode %d big %d t %g jacc[%d][%d] %g vs fd %g", m, big,
                                          t, r, col, ja[r][col], fa);
                        }
                        rot_pose_bspline_free(sp);
                        rot_pose_bspline_free(sm);
                    }
            }
            rot_pose_bspline_free(s);
        }
}
END_TEST

START_TEST(test_extrapolation)
{
    for (int m = 0; m < 2; m++) {
        rot_pose c[NC];
        make_ctrl(c, NC, 61, 0);
        rot_pose_bspline *s;
        ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, MODES[m], &s), ROT_OK);
        double t1 = T0 + (NC - 3) * DT;
        rot_pose a, b;
        rot_pose_bspline_rates r;
        ck_assert_int_eq(rot_pose_bspline_eval(s, t1, &a, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_bspline_eval(s, t1 + 1.0, &b, &r), ROT_OK); /* CLAMP */
        ck_assert(pose_err(&a, &b) < 1e-15);
        ck_assert(r.world_velocity.x == 0 && r.body_acceleration.phi.z == 0);
        size_t first;
        double jv[6][24];
        ck_assert_int_eq(rot_pose_bspline_jacobian(s, t1 + 1.0, &first, NULL, jv, NULL), ROT_OK);
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 24; j++)
                ck_assert(jv[i][j] == 0.0);
        ck_assert_int_eq(rot_pose_bspline_set_extrapolate(s, ROT_CURVE_EXTRAPOLATE_ERROR), ROT_OK);
        rot_pose sent = {{9, 9, 9, 9}, {9, 9, 9}};
        b = sent;
        ck_assert_int_eq(rot_pose_bspline_eval(s, t1 + 0.1, &b, NULL), ROT_EDOM);
        ck_assert(b.q.x == 9 && b.t.z == 9);
        ck_assert_int_eq(rot_pose_bspline_set_extrapolate(s, ROT_CURVE_EXTRAPOLATE_EXTEND), ROT_OK);
        /* EXTEND continues the end cubic: C2 at the domain end */
        rot_pose_bspline_rates ra, rb;
        ck_assert_int_eq(rot_pose_bspline_eval(s, t1 - 1e-9, &a, &ra), ROT_OK);
        ck_assert_int_eq(rot_pose_bspline_eval(s, t1 + 1e-9, &b, &rb), ROT_OK);
        ck_assert(pose_err(&a, &b) < 1e-7);
        ck_assert(tw_diff(&ra.body_acceleration, &rb.body_acceleration) < 1e-5);
        ck_assert_int_eq(rot_pose_bspline_set_extrapolate(s, (rot_curve_extrapolate)77),
                         ROT_EINVAL);
        rot_pose_bspline_free(s);
    }
}
END_TEST

START_TEST(test_eval_n_and_accessors)
{
    for (int m = 0; m < 2; m++) {
        rot_pose c[NC];
        make_ctrl(c, NC, 71, 0);
        rot_pose_bspline *s;
        ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, MODES[m], &s), ROT_OK);
        ck_assert_uint_eq(rot_pose_bspline_control_count(s), NC);
        ck_assert(rot_pose_bspline_get_mode(s) == MODES[m]);
        double a0, a1, kn[NC + 4];
        rot_pose_bspline_domain(s, &a0, &a1);
        ck_assert(a0 == T0 && fabs(a1 - (T0 + (NC - 3) * DT)) < 1e-15);
        ck_assert_int_eq(rot_pose_bspline_get_knots(s, kn), ROT_OK);
        ck_assert(fabs(kn[0] - (T0 - 3 * DT)) < 1e-15);
        rot_pose got[NC];
        ck_assert_int_eq(rot_pose_bspline_get_control(s, got), ROT_OK);
        for (int k = 0; k < NC; k++)
            ck_assert(pose_err(&got[k], &c[k]) < 1e-15);
        double ts[7] = {T0 - 1, T0, T0 + 0.3, T0 + 0.2, a1, a1 + 2, T0 + 1.01};
        rot_pose p[7];
        rot_pose_bspline_rates r[7];
        ck_assert_int_eq(rot_pose_bspline_eval_n(s, ts, 7, p, r), ROT_OK);
        for (int k = 0; k < 7; k++) {
            rot_pose q;
            rot_pose_bspline_rates rq;
            ck_assert_int_eq(rot_pose_bspline_eval(s, ts[k], &q, &rq), ROT_OK);
            ck_assert(memcmp(&q, &p[k], sizeof q) == 0);
            ck_assert(memcmp(&rq, &r[k], sizeof rq) == 0);
        }
        rot_pose_bspline_free(s);
    }
}
END_TEST

START_TEST(test_bad_input)
{
    rot_pose c[NC];
    make_ctrl(c, NC, 81, 0);
    rot_pose_bspline *sent = (rot_pose_bspline *)(uintptr_t)0x1234, *s = sent;
    rot_pose_bspline_mode sp = ROT_POSE_BSPLINE_SPLIT;
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, NULL, NC, sp, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, sp, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, 3, sp, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, (rot_pose_bspline_mode)5, &s),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, 0.0, c, NC, sp, &s), ROT_EDOM);
    ck_assert_int_eq(rot_pose_bspline_create_uniform((double)NAN, DT, c, NC, sp, &s), ROT_EDOM);
    rot_pose bad[NC];
    memcpy(bad, c, sizeof c);
    bad[3].q = (rot_quat){0, 0, 0, 0};
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, bad, NC, sp, &s), ROT_EDOM);
    memcpy(bad, c, sizeof c);
    bad[5].t.y = (double)INFINITY;
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, bad, NC, ROT_POSE_BSPLINE_SE3, &s),
                     ROT_EDOM);
    memcpy(bad, c, sizeof c);
    bad[1].t.x = 1.7e308;
    bad[2].t.x = -1.7e308;
    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, bad, NC, sp, &s), ROT_ERANGE);
    double kn[NC + 4];
    for (int k = 0; k < NC + 4; k++)
        kn[k] = k;
    ck_assert_int_eq(rot_pose_bspline_create(kn, 7, c, sp, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_create(NULL, NC + 4, c, sp, &s), ROT_EINVAL);
    kn[5] = 1.0; /* decreasing */
    ck_assert_int_eq(rot_pose_bspline_create(kn, NC + 4, c, sp, &s), ROT_EDOM);
    ck_assert(s == sent);

    ck_assert_int_eq(rot_pose_bspline_create_uniform(T0, DT, c, NC, ROT_POSE_BSPLINE_SE3, &s),
                     ROT_OK);
    rot_pose ps = {{9, 9, 9, 9}, {9, 9, 9}}, p = ps;
    ck_assert_int_eq(rot_pose_bspline_eval(NULL, 1.0, &p, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_eval(s, (double)NAN, &p, NULL), ROT_EDOM);
    ck_assert(memcmp(&p, &ps, sizeof p) == 0);
    double ts[3] = {1.0, (double)NAN, 1.2};
    rot_pose pn[3] = {ps, ps, ps};
    ck_assert_int_eq(rot_pose_bspline_eval_n(s, ts, 3, pn, NULL), ROT_EDOM);
    ck_assert(memcmp(&pn[0], &ps, sizeof ps) == 0);
    ck_assert_int_eq(rot_pose_bspline_eval_n(s, NULL, 3, pn, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_eval_n(s, NULL, 0, NULL, NULL), ROT_OK);
    size_t first = 77;
    double jp[6][24];
    jp[0][0] = 5.0;
    ck_assert_int_eq(rot_pose_bspline_jacobian(s, 1.0, NULL, jp, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_jacobian(s, (double)INFINITY, &first, jp, NULL, NULL), ROT_EDOM);
    ck_assert(first == 77 && jp[0][0] == 5.0);
    ck_assert_int_eq(rot_pose_bspline_get_control(s, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_get_knots(NULL, kn), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_bspline_set_extrapolate(NULL, ROT_CURVE_EXTRAPOLATE_CLAMP),
                     ROT_EINVAL);
    ck_assert_uint_eq(rot_pose_bspline_control_count(NULL), 0);
    rot_pose_bspline_free(s);
    rot_pose_bspline_free(NULL);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("pose_bspline");
    ADD_CASE(s, test_split_matches_references);
    ADD_CASE(s, test_se3_matches_product);
    ADD_CASE(s, test_rates_vs_finite_differences);
    ADD_CASE(s, test_c2_at_knots);
    ADD_CASE(s, test_nonuniform_equals_uniform);
    ADD_CASE_T(s, test_jacobians_vs_finite_differences, 120);
    ADD_CASE(s, test_extrapolation);
    ADD_CASE(s, test_eval_n_and_accessors);
    ADD_CASE(s, test_bad_input);
    return s;
}

int main(void)
{
    return t_run_suite(suite());
}
