/* test_stabilize.c -- rot_stabilize_bound: the property of issue 11 (the
 * correction never exceeds its bound, as rot_quat_distance computes it)
 * over random bounds, noise levels, transitions, uneven times and two
 * smoothers (rot_smooth and a moving average computed here); the smoothed
 * path kept bit for bit where the bound does not bind within 2T; out =
 * raw correction; the fraction continuous with a step bound derived below;
 * the plain clamp at T = 0; signs, scales, in place, single outputs; edge
 * bounds; every error of the contract with the outputs untouched. */
#include "contract_util.h"

#include "testutil_case.h"

#define DEG (T_PI / 180.0)

static rot_quat qmulq(rot_quat a, rot_quat b)
{
    rot_quat o;
    rot_quat_mul(&a, &b, &o);
    return o;
}

static rot_quat qconj(rot_quat q)
{
    return Q(-q.x, -q.y, -q.z, q.w);
}

static rot_quat qscale(rot_quat q, double s)
{
    return Q(s * q.x, s * q.y, s * q.z, s * q.w);
}

static rot_quat unit(rot_quat q)
{
    rot_quat u;
    ck_assert_int_eq(rot_quat_normalize(&q, &u), ROT_OK);
    return u;
}

static rot_vec3 logq(rot_quat q)
{
    rot_vec3 v;
    rot_quat_to_rotvec(&q, &v);
    return v;
}

static rot_quat expv(rot_vec3 v)
{
    rot_quat q;
    rot_quat_from_rotvec(&v, &q);
    return q;
}

static double dot3(rot_vec3 a, rot_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

/* The wanted correction v_k = Log(raw^-1 smooth), computed here. */
static rot_vec3 wanted(rot_quat raw, rot_quat smooth)
{
    return logq(qmulq(qconj(unit(raw)), unit(smooth)));
}

/* The triweight kernel of half-width T at offset d (0 outside). */
static double triweight(double d, double T)
{
    double u = d / T;
    return fabs(d) <= T ? (1 - u * u) * (1 - u * u) * (1 - u * u) : 0.0;
}

/* ---- test data ---------------------------------------------------------------- */

typedef struct traj {
    size_t n;
    double *t;
    rot_quat *raw, *smooth, *out, *corr;
} traj;

static void traj_alloc(traj *d, size_t n)
{
    d->n = n;
    d->t = malloc(n * sizeof *d->t);
    d->raw = malloc(n * sizeof *d->raw);
    d->smooth = malloc(n * sizeof *d->smooth);
    d->out = malloc(n * sizeof *d->out);
    d->corr = malloc(n * sizeof *d->corr);
    ck_assert(d->t && d->raw && d->smooth && d->out && d->corr);
}

static void traj_free(traj *d)
{
    free(d->t);
    free(d->raw);
    free(d->smooth);
    free(d->out);
    free(d->corr);
}

/* A camera path: an angular velocity that wanders smoothly (a random walk
 * of the rate, up to about `rate` rad per step), plus white noise of
 * `noise` rad per axis; random signs and norms. Times: steps h (0.4 .. 1.6
 * h), 3% repeated, when uneven; k h otherwise. */
static void make_path(t_rng *r, traj *d, double h, int uneven, double rate, double noise)
{
    rot_quat w = Q(0, 0, 0, 1);
    rot_vec3 om = V(0, 0, 0);
    double tt = 50.0;
    for (size_t k = 0; k < d->n; k++) {
        om.x = 0.98 * om.x + 0.2 * rate * t_rng_normal(r);
        om.y = 0.98 * om.y + 0.2 * rate * t_rng_normal(r);
        om.z = 0.98 * om.z + 0.2 * rate * t_rng_normal(r);
        w = unit(qmulq(w, expv(om)));
        rot_vec3 e = V(noise * t_rng_normal(r), noise * t_rng_normal(r), noise * t_rng_normal(r));
        double s = (t_rng_uniform(r) < 0.5 ? -1.0 : 1.0) * (0.5 + t_rng_uniform(r));
        d->raw[k] = qscale(qmulq(w, expv(e)), s);
        if (uneven) {
            d->t[k] = tt;
            tt += t_rng_uniform(r) < 0.03 ? 0.0 : h * (0.4 + 1.2 * t_rng_uniform(r));
        } else {
            d->t[k] = 50.0 + (double)k * h;
        }
    }
}

/* An independent smoother: the moving average of the 2 hw + 1 samples
 * around k (fewer at the ends), each aligned to the centre's sign,
 * normalised. */
static void moving_average(const rot_quat *in, size_t n, size_t hw, rot_quat *out)
{
    for (size_t k = 0; k < n; k++) {
        rot_quat c = unit(in[k]), s = Q(0, 0, 0, 0);
        size_t lo = k >= hw ? k - hw : 0, hi = k + hw < n ? k + hw : n - 1;
        for (size_t j = lo; j <= hi; j++) {
            rot_quat u = unit(in[j]);
            double sg = u.x * c.x + u.y * c.y + u.z * c.z + u.w * c.w < 0 ? -1.0 : 1.0;
            s = Q(s.x + sg * u.x, s.y + sg * u.y, s.z + sg * u.z, s.w + sg * u.w);
        }
        out[k] = unit(s);
    }
}

/* The fraction l_k = |Log correction_k| / |v_k| along v_k. */
static double fraction(rot_quat corr, rot_vec3 v)
{
    return dot3(logq(corr), v) / dot3(v, v);
}

/* ---- the checks every call must pass ------------------------------------------ */

typedef struct check_stats {
    size_t kept;     /* samples where out == smooth bit for bit was required */
    size_t limited;  /* n_limited */
    double max_step; /* largest |l_k - l_{k-1}| between samples whose v is not tiny */
} check_stats;

/* Runs rot_stabilize_bound on d and checks: the bound at every sample (the
 * computed distance), info (max, index, n_limited), out = raw correction,
 * canonical unit corrections, out == normalised smooth where no sample
 * within 2T binds, the plain clamp for T = 0, and for T > 0 the step
 * bound on the fraction:
 *   l_k = sum_j K_kj m_j / W_k, W_k = sum_j K_kj, K_kj = K(t_j - t_k),
 * with m_j in [0, 1]. The differences a_j = K_kj / W_k - K_(k-1)j / W_(k-1)
 * sum to 0, so |l_k - l_(k-1)| = |sum a_j (m_j - 1/2)| <= (1/2) sum |a_j|,
 * and sum |a_j| <= D_k / W_k + |W_(k-1) - W_k| / W_k <= 2 D_k / W_k with
 * D_k = sum_j |K_kj - K_(k-1)j|. Hence |l_k - l_(k-1)| <= D_k / W_k. On
 * even steps h, D_k is the total variation 2 K(0) = 2 of the sampled
 * unimodal kernel and W_k is about (32/35) T/h (the kernel's integral), so
 * the bound is about 2.2 h / T (0.73 at T = 3 h, 0.22 at T = 10 h); for
 * the plain clamp the step is anything in [0, 1]. */
static void run_checks(traj *d, double theta, double T, check_stats *cs)
{
    size_t n = d->n;
    rot_stabilize_info info;
    memset(&info, 0xA5, sizeof info);
    ck_assert_int_eq(
        rot_stabilize_bound(d->t, d->raw, d->smooth, n, theta, T, d->out, d->corr, &info),
        ROT_OK);
    double best = -1.0;
    size_t best_k = 0, changed = 0;
    rot_vec3 *v = malloc(n * sizeof *v);
    ck_assert_ptr_nonnull(v);
    for (size_t k = 0; k < n; k++) {
        v[k] = wanted(d->raw[k], d->smooth[k]);
        double dist = rot_quat_distance(&d->raw[k], &d->out[k]);
        ck_assert_msg(dist <= theta, "k %zu: distance %.17g > theta_max %.17g", k, dist, theta);
        if (dist > best) {
            best = dist;
            best_k = k;
        }
        /* out = raw correction (up to the sign, which follows smooth) */
        rot_quat rc = qmulq(unit(d->raw[k]), d->corr[k]);
        ck_assert_double_le(t_quat_diff(&rc, &d->out[k]), 1e-15);
        ck_assert(d->corr[k].w >= 0.0);
        ck_assert_double_le(fabs(rot_quat_norm(&d->corr[k]) - 1.0), 4 * DBL_EPSILON);
        ck_assert_double_le(fabs(rot_quat_norm(&d->out[k]) - 1.0), 4 * DBL_EPSILON);
        /* the sign of out is that of smooth */
        rot_quat su = unit(d->smooth[k]);
        ck_assert_double_ge(rot_quat_dot(&su, &d->out[k]), 0.0);
        if (memcmp(&su, &d->out[k], sizeof su) != 0)
            changed++;
        if (T == 0.0) { /* plain clamp: at the bound exactly where it binds */
            double a = sqrt(dot3(v[k], v[k]));
            ck_assert_double_le(fabs(dist - fmin(a, theta)), 1e-13);
        }
    }
    ck_assert_double_eq(info.max_correction, best);
    ck_assert_uint_eq(info.index, best_k);
    ck_assert_uint_eq(info.n_limited, changed);
    ck_assert_double_le(info.max_correction, theta);
    cs->limited = info.n_limited;
    /* kept bit for bit where nothing within 2T binds (with a margin for the
     * rounding of |v| and of the time differences) */
    cs->kept = 0;
    size_t lo = 0, hi = 0;
    for (size_t k = 0; k < n; k++) {
        double reach = 2.0 * T * (1 + 1e-12) + 1e-12;
        while (d->t[k] - d->t[lo] > reach)
            lo++;
        while (hi < n && d->t[hi] - d->t[k] <= reach)
            hi++;
        int binds = 0;
        for (size_t j = lo; j < hi && !binds; j++)
            binds = sqrt(dot3(v[j], v[j])) >= theta * (1 - 1e-9);
        if (binds)
            continue;
        rot_quat su = unit(d->smooth[k]);
        ck_assert_msg(memcmp(&su, &d->out[k], sizeof su) == 0, "k %zu: not kept", k);
        cs->kept++;
    }
    /* the fraction against the definition, by brute force: c_k, the
     * erosion m_k and the triweight average l_k (l_k = c_k for T = 0) */
    double *c = malloc(n * sizeof *c), *m = malloc(n * sizeof *m);
    ck_assert(c && m);
    for (size_t k = 0; k < n; k++) {
        double a = sqrt(dot3(v[k], v[k]));
        c[k] = a > theta ? theta / a : 1.0;
    }
    for (size_t k = 0; k < n; k++) {
        m[k] = 1.0;
        for (size_t j = 0; j < n; j++)
            if (fabs(d->t[j] - d->t[k]) <= T)
                m[k] = fmin(m[k], c[j]);
    }
    for (size_t k = 0; k < n; k++) {
        double l = c[k];
        if (T > 0.0) {
            double sw = 0.0, sm = 0.0;
            for (size_t j = 0; j < n; j++) {
                double kw = triweight(d->t[j] - d->t[k], T);
                sw += kw;
                sm += kw * m[j];
            }
            l = sm / sw;
        }
        ck_assert_double_le(l, c[k] * (1 + 1e-12)); /* the erosion argument */
        if (dot3(v[k], v[k]) >= 1e-10)
            ck_assert_msg(fabs(fraction(d->corr[k], v[k]) - l) <= 1e-9, "k %zu: l %.17g, ref %.17g",
                          k, fraction(d->corr[k], v[k]), l);
    }
    free(c);
    free(m);
    /* the fraction's step */
    cs->max_step = 0.0;
    for (size_t k = 1; k < n; k++) {
        if (dot3(v[k], v[k]) < 1e-10 || dot3(v[k - 1], v[k - 1]) < 1e-10)
            continue;
        double step = fabs(fraction(d->corr[k], v[k]) - fraction(d->corr[k - 1], v[k - 1]));
        cs->max_step = fmax(cs->max_step, step);
        if (T == 0.0)
            continue;
        double D = 0.0, W = 0.0;
        for (size_t j = 0; j < n; j++) {
            if (fabs(d->t[j] - d->t[k]) > T && fabs(d->t[j] - d->t[k - 1]) > T)
                continue;
            double kk = triweight(d->t[j] - d->t[k], T), kp = triweight(d->t[j] - d->t[k - 1], T);
            D += fabs(kk - kp);
            W += kk;
        }
        ck_assert_msg(step <= D / W + 1e-8, "k %zu: step %g > bound %g", k, step, D / W);
    }
    free(v);
}

/* ---- the property test ------------------------------------------------------------ */

START_TEST(test_bound_property)
{
    t_rng r = {1001};
    traj d;
    traj_alloc(&d, 600);
    size_t kept = 0, limited = 0, cases = 0;
    for (int rep = 0; rep < 48; rep++) {
        double theta = 0.1 * DEG * pow(100.0, t_rng_uniform(&r));  /* 0.1 .. 10 deg */
        double noise = 0.01 * DEG * pow(500.0, t_rng_uniform(&r)); /* 0.01 .. 5 deg */
        double h = 0.01;
        make_path(&r, &d, h, rep % 4 != 0, 0.01, noise);
        if (rep % 2 == 0) {
            double w[41];
            size_t width = 3 + 2 * (t_rng_next(&r) % 19);
            ck_assert_int_eq(rot_smooth_kernel_binomial(width, w), ROT_OK);
            ck_assert_int_eq(rot_smooth(ROT_SMOOTH_QUAT, d.raw, d.n, w, width, d.smooth), ROT_OK);
        } else {
            moving_average(d.raw, d.n, 1 + t_rng_next(&r) % 15, d.smooth);
        }
        double T = rep % 3 == 0 ? 0.0 : h * 30.0 * t_rng_uniform(&r);
        check_stats cs;
        run_checks(&d, theta, T, &cs);
        kept += cs.kept;
        limited += cs.limited;
        cases++;
    }
    /* both regimes occurred */
    ck_assert_uint_gt(kept, 1000);
    ck_assert_uint_gt(limited, 1000);
    ck_assert_uint_eq(cases, 48);
    traj_free(&d);
}
END_TEST

/* The transition makes the fraction continuous: on even steps h its step
 * stays under the derived bound (checked per sample in run_checks; here
 * also against 2.3 h / T, see there) and far under that of the plain clamp
 * on the same data. */
START_TEST(test_fraction_continuous)
{
    t_rng r = {2002};
    traj d;
    traj_alloc(&d, 1500);
    const double h = 0.01;
    make_path(&r, &d, h, 0, 0.01, 1.5 * DEG);
    moving_average(d.raw, d.n, 12, d.smooth);
    check_stats clamp, soft;
    run_checks(&d, 0.6 * DEG, 0.0, &clamp);
    const double Ts[3] = {3 * h, 10 * h, 40 * h};
    for (int i = 0; i < 3; i++) {
        run_checks(&d, 0.6 * DEG, Ts[i], &soft);
        ck_assert_uint_gt(soft.limited, 100);
        ck_assert_msg(soft.max_step <= 2.3 * h / Ts[i], "T %g: step %g", Ts[i], soft.max_step);
        fprintf(stderr, "T = %g h: max step %g (clamp %g)\n", Ts[i] / h, soft.max_step,
                clamp.max_step);
        ck_assert_double_lt(soft.max_step, clamp.max_step / 3.0);
    }
    ck_assert_double_gt(clamp.max_step, 0.3);
    traj_free(&d);
}
END_TEST

/* ---- edge cases ------------------------------------------------------------------ */

START_TEST(test_edge_bounds)
{
    t_rng r = {3003};
    traj d;
    traj_alloc(&d, 400);
    make_path(&r, &d, 0.01, 1, 0.02, 2 * DEG);
    moving_average(d.raw, d.n, 6, d.smooth);
    check_stats cs;
    /* bounds that never bind: the smoothed path, normalised, bit for bit */
    const double never[3] = {T_PI, 4.0, (double)INFINITY};
    for (int i = 0; i < 3; i++) {
        run_checks(&d, never[i], 0.05, &cs);
        ck_assert_uint_eq(cs.limited, 0);
        ck_assert_uint_eq(cs.kept, d.n);
    }
    /* tiny bounds still hold exactly (the rounding of a unit quaternion is
     * about 1e-16 rad) */
    /* (the smoothed samples with signs unlike the raw ones') */
    for (size_t k = 1; k < d.n; k += 2)
        d.smooth[k] = qscale(d.smooth[k], -1.0);
    const double tiny[4] = {1e-9, 1e-14, 1e-17, 1e-300};
    for (int i = 0; i < 4; i++) {
        for (int ti = 0; ti < 2; ti++) {
            rot_stabilize_info info;
            ck_assert_int_eq(rot_stabilize_bound(d.t, d.raw, d.smooth, d.n, tiny[i],
                                                 ti ? 0.05 : 0.0, d.out, d.corr, &info),
                             ROT_OK);
            for (size_t k = 0; k < d.n; k++) {
                ck_assert_double_le(rot_quat_distance(&d.raw[k], &d.out[k]), tiny[i]);
                ck_assert_double_gt(rot_quat_dot(&d.smooth[k], &d.out[k]), 0.0);
            }
            ck_assert_double_le(info.max_correction, tiny[i]);
            ck_assert_uint_eq(info.n_limited, d.n);
        }
    }
    /* smooth == raw: nothing to correct */
    rot_stabilize_info info;
    ck_assert_int_eq(
        rot_stabilize_bound(d.t, d.raw, d.raw, d.n, 0.01, 0.05, d.out, d.corr, &info), ROT_OK);
    double dmax = -1.0;
    size_t kmax = 0;
    for (size_t k = 0; k < d.n; k++) {
        rot_quat u = unit(d.raw[k]), id = Q(0, 0, 0, 1);
        ck_assert(memcmp(&u, &d.out[k], sizeof u) == 0);
        ck_assert(memcmp(&id, &d.corr[k], sizeof id) == 0);
        double dist = rot_quat_distance(&d.raw[k], &d.out[k]);
        if (dist > dmax) {
            dmax = dist;
            kmax = k;
        }
    }
    /* the computed distances: the rounding of normalising raw again */
    ck_assert_double_eq(info.max_correction, dmax);
    ck_assert_double_le(info.max_correction, 4 * DBL_EPSILON);
    ck_assert_uint_eq(info.index, kmax);
    ck_assert_uint_eq(info.n_limited, 0);
    /* corrections near pi */
    for (size_t k = 0; k < d.n; k++) {
        rot_vec3 ax = V(t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r));
        double a = sqrt(dot3(ax, ax));
        double ang = T_PI - 1e-9 * t_rng_uniform(&r);
        ax = V(ax.x * ang / a, ax.y * ang / a, ax.z * ang / a);
        d.smooth[k] = qmulq(d.raw[k], expv(ax));
    }
    run_checks(&d, 0.5, 0.0, &cs);
    run_checks(&d, 0.5, 0.1, &cs);
    ck_assert_uint_eq(cs.limited, d.n);
    /* extreme transitions: subnormal (1/T overflows: the kernel must not
     * see 0 * inf at d = 0) and huge T; the bound still holds and the
     * results are finite (a fuzz input once gave NaN corrections here) */
    const double trs[3] = {1e-320, 5e-324, 1e300};
    for (int i = 0; i < 3; i++) {
        ck_assert_int_eq(rot_stabilize_bound(d.t, d.raw, d.smooth, d.n, 0.2, trs[i], d.out,
                                             d.corr, &info),
                         ROT_OK);
        for (size_t k = 0; k < d.n; k++) {
            ck_assert(isfinite(d.corr[k].x) && isfinite(d.corr[k].y) &&
                      isfinite(d.corr[k].z) && isfinite(d.corr[k].w));
            ck_assert_double_le(rot_quat_distance(&d.raw[k], &d.out[k]), 0.2);
        }
    }
    /* one sample */
    rot_quat o, c;
    rot_quat raw1 = rz(0.3), sm1 = rz(0.5);
    ck_assert_int_eq(rot_stabilize_bound(d.t, &raw1, &sm1, 1, 0.1, 1.0, &o, &c, &info), ROT_OK);
    ck_assert_double_le(rot_quat_distance(&raw1, &o), 0.1);
    ck_assert_double_gt(rot_quat_distance(&raw1, &o), 0.1 - 1e-13); /* held 8 eps inside */
    ck_assert_uint_eq(info.n_limited, 1);
    traj_free(&d);
}
END_TEST

/* Signs and scales: a raw sample's sign changes nothing; a smoothed
 * sample's sign is the output's (the correction is unchanged); scaled
 * inputs are the same rotations. Repeated times, with and without a
 * transition. */
START_TEST(test_signs_scales)
{
    t_rng r = {4004};
    traj d, e;
    traj_alloc(&d, 500);
    traj_alloc(&e, 500);
    make_path(&r, &d, 0.01, 1, 0.01, 1 * DEG);
    moving_average(d.raw, d.n, 8, d.smooth);
    memcpy(e.t, d.t, d.n * sizeof *d.t);
    for (int ti = 0; ti < 2; ti++) {
        double T = ti ? 0.08 : 0.0;
        ck_assert_int_eq(
            rot_stabilize_bound(d.t, d.raw, d.smooth, d.n, 0.4 * DEG, T, d.out, d.corr, NULL),
            ROT_OK);
        for (size_t k = 0; k < d.n; k++) {
            e.raw[k] = k % 3 ? qscale(d.raw[k], -1.0) : d.raw[k];
            e.smooth[k] = k % 2 ? qscale(d.smooth[k], -1.0) : d.smooth[k];
        }
        ck_assert_int_eq(
            rot_stabilize_bound(e.t, e.raw, e.smooth, d.n, 0.4 * DEG, T, e.out, e.corr, NULL),
            ROT_OK);
        for (size_t k = 0; k < d.n; k++) {
            rot_quat o = k % 2 ? qscale(d.out[k], -1.0) : d.out[k];
            ck_assert(memcmp(&o, &e.out[k], sizeof o) == 0);
            ck_assert(memcmp(&d.corr[k], &e.corr[k], sizeof o) == 0);
        }
        /* scaled by powers of two: normalisation gives the same bits */
        for (size_t k = 0; k < d.n; k++) {
            e.raw[k] = qscale(d.raw[k], 0x1p-300);
            e.smooth[k] = qscale(d.smooth[k], 0x1p200);
        }
        ck_assert_int_eq(
            rot_stabilize_bound(e.t, e.raw, e.smooth, d.n, 0.4 * DEG, T, e.out, e.corr, NULL),
            ROT_OK);
        check_stats cs;
        run_checks(&e, 0.4 * DEG, T, &cs);
        for (size_t k = 0; k < d.n; k++)
            ck_assert_double_le(t_quat_diff(&d.out[k], &e.out[k]), 4 * DBL_EPSILON);
    }
    traj_free(&d);
    traj_free(&e);
}
END_TEST

/* out == smooth (in place), and either output alone, give the same bits. */
START_TEST(test_in_place_and_single_outputs)
{
    t_rng r = {5005};
    traj d;
    traj_alloc(&d, 700);
    make_path(&r, &d, 0.01, 1, 0.01, 2 * DEG);
    moving_average(d.raw, d.n, 10, d.smooth);
    rot_quat *buf = malloc(d.n * sizeof *buf), *c2 = malloc(d.n * sizeof *c2);
    ck_assert(buf && c2);
    rot_stabilize_info i1, i2, i3;
    ck_assert_int_eq(
        rot_stabilize_bound(d.t, d.raw, d.smooth, d.n, 0.5 * DEG, 0.1, d.out, d.corr, &i1),
        ROT_OK);
    ck_assert_uint_gt(i1.n_limited, 50);
    memcpy(buf, d.smooth, d.n * sizeof *buf);
    ck_assert_int_eq(rot_stabilize_bound(d.t, d.raw, buf, d.n, 0.5 * DEG, 0.1, buf, c2, &i2),
                     ROT_OK);
    ck_assert(memcmp(buf, d.out, d.n * sizeof *buf) == 0);
    ck_assert(memcmp(c2, d.corr, d.n * sizeof *c2) == 0);
    ck_assert(memcmp(&i1, &i2, sizeof i1) == 0);
    ck_assert_int_eq(
        rot_stabilize_bound(d.t, d.raw, d.smooth, d.n, 0.5 * DEG, 0.1, NULL, c2, &i3), ROT_OK);
    ck_assert(memcmp(c2, d.corr, d.n * sizeof *c2) == 0);
    ck_assert(memcmp(&i1, &i3, sizeof i1) == 0);
    ck_assert_int_eq(
        rot_stabilize_bound(d.t, d.raw, d.smooth, d.n, 0.5 * DEG, 0.1, buf, NULL, NULL), ROT_OK);
    ck_assert(memcmp(buf, d.out, d.n * sizeof *buf) == 0);
    free(buf);
    free(c2);
    traj_free(&d);
}
END_TEST

/* ---- errors ------------------------------------------------------------------------ */

static void expect_error(const double *t, const rot_quat *raw, const rot_quat *smooth, size_t n,
                         double theta, double T, rot_status st)
{
    rot_quat out[8], corr[8], raw_c[8], sm_c[8];
    double t_c[8];
    rot_stabilize_info info;
    memcpy(raw_c, raw, n * sizeof *raw);
    memcpy(sm_c, smooth, n * sizeof *smooth);
    memcpy(t_c, t, n * sizeof *t);
    sent(out, sizeof out);
    sent(corr, sizeof corr);
    sent(&info, sizeof info);
    ck_assert_int_eq(rot_stabilize_bound(t, raw, smooth, n, theta, T, out, corr, &info), st);
    ck_assert(is_sent(out, sizeof out) && is_sent(corr, sizeof corr) && SENT_OK(info));
    ck_assert(memcmp(raw_c, raw, n * sizeof *raw) == 0);
    ck_assert(memcmp(sm_c, smooth, n * sizeof *smooth) == 0);
    ck_assert(memcmp(t_c, t, n * sizeof *t) == 0);
}

START_TEST(test_errors)
{
    double t[4] = {0.0, 0.1, 0.1, 0.3};
    rot_quat raw[4] = {rz(0.1), rz(0.2), rx(0.3), rz(0.4)};
    rot_quat sm[4] = {rz(0.12), rz(0.18), rx(0.2), rz(0.5)};
    rot_quat out[4], corr[4];
    rot_stabilize_info info;
    sent(out, sizeof out);
    sent(corr, sizeof corr);
    sent(&info, sizeof info);
    ck_assert_int_eq(rot_stabilize_bound(NULL, raw, sm, 4, 0.1, 0.1, out, corr, &info),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, NULL, sm, 4, 0.1, 0.1, out, corr, &info),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, raw, NULL, 4, 0.1, 0.1, out, corr, &info),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, raw, sm, 4, 0.1, 0.1, NULL, NULL, &info),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, raw, sm, 0, 0.1, 0.1, out, corr, &info),
                     ROT_EINVAL);
    ck_assert(is_sent(out, sizeof out) && is_sent(corr, sizeof corr) && SENT_OK(info));
    /* overlaps */
    rot_quat buf[12];
    memcpy(buf, sm, sizeof sm);
    memcpy(buf + 4, raw, sizeof raw);
    sent(buf + 8, 4 * sizeof *buf);
    rot_quat keep[12];
    memcpy(keep, buf, sizeof buf);
    rot_quat *bs = buf, *br = buf + 4;
    ck_assert_int_eq(rot_stabilize_bound(t, br, bs, 4, 0.1, 0.1, bs + 1, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, br, bs, 4, 0.1, 0.1, br, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, br, bs, 4, 0.1, 0.1, br + 2, NULL, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, br, bs, 4, 0.1, 0.1, NULL, bs, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, br, bs, 4, 0.1, 0.1, NULL, br + 3, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, br, bs, 4, 0.1, 0.1, buf + 8, buf + 9, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(t, br, bs, 4, 0.1, 0.1, bs, bs, NULL), ROT_EINVAL);
    ck_assert(memcmp(keep, buf, sizeof buf) == 0);
    double tq[24];
    memcpy(tq, t, sizeof t);
    rot_quat *over_t = (rot_quat *)(void *)(tq + 2);
    ck_assert_int_eq(rot_stabilize_bound(tq, raw, sm, 4, 0.1, 0.1, over_t, NULL, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_stabilize_bound(tq, raw, sm, 4, 0.1, 0.1, NULL, over_t, NULL),
                     ROT_EINVAL);
    ck_assert(memcmp(tq, t, sizeof t) == 0);
    /* bad bound, transition */
    const double bad_theta[5] = {0.0, -0.0, -1.0, D_NAN, -D_INF};
    for (int i = 0; i < 5; i++)
        expect_error(t, raw, sm, 4, bad_theta[i], 0.1, ROT_EDOM);
    const double bad_T[5] = {-1.0, -1e-300, D_NAN, D_INF, -D_INF};
    for (int i = 0; i < 5; i++)
        expect_error(t, raw, sm, 4, 0.1, bad_T[i], ROT_EDOM);
    /* times */
    for (int k = 0; k < 4; k++)
        for (int b = 0; b < 3; b++) {
            double tb[4];
            memcpy(tb, t, sizeof t);
            tb[k] = BAD[b];
            expect_error(tb, raw, sm, 4, 0.1, 0.1, ROT_EDOM);
        }
    double dec[4] = {0.0, 0.2, 0.1, 0.3};
    expect_error(dec, raw, sm, 4, 0.1, 0.1, ROT_EDOM);
    expect_error(dec, raw, sm, 4, 0.1, 0.0, ROT_EDOM);
    /* rotations: zero or non-finite, raw or smooth */
    for (int k = 0; k < 4; k++) {
        rot_quat qb[4];
        for (int which = 0; which < 2; which++) {
            memcpy(qb, which ? sm : raw, sizeof raw);
            qb[k] = Q(0, 0, 0, 0);
            expect_error(t, which ? raw : qb, which ? qb : sm, 4, 0.1, 0.1, ROT_EDOM);
            for (int c = 0; c < 4; c++)
                for (int b = 0; b < 3; b++) {
                    memcpy(qb, which ? sm : raw, sizeof raw);
                    *qc(&qb[k], c) = BAD[b];
                    expect_error(t, which ? raw : qb, which ? qb : sm, 4, 0.1, 0.1, ROT_EDOM);
                }
        }
    }
}
END_TEST

static int child_stab_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    guarded gc;
    rot_quat *corr = guard_tail(3 * sizeof(rot_quat), &gc);
    if (!corr)
        return 0;
    sent(corr, 3 * sizeof(rot_quat));
    rot_stabilize_info info;
    sent(&info, sizeof info);
    rot_status st = rot_stabilize_bound(s.t, s.q, s.q, n, 0.1, 1.0, s.out, corr, &info);
    if (st != ROT_EINVAL || !is_sent(s.out, 3 * sizeof(rot_quat)) ||
        !is_sent(corr, 3 * sizeof(rot_quat)) || !SENT_OK(info)) {
        fprintf(stderr, "rot_stabilize_bound n = %zu: status %d\n", n, st);
        return 0;
    }
    return 1;
}

START_TEST(test_huge_n)
{
    CHECK_HUGE(child_stab_n, sizeof(rot_quat));
}
END_TEST

static Suite *stabilize_suite(void)
{
    Suite *s = suite_create("stabilize");
    ADD_CASE_T(s, test_bound_property, 120);
    ADD_CASE_T(s, test_fraction_continuous, 60);
    ADD_CASE(s, test_edge_bounds);
    ADD_CASE(s, test_signs_scales);
    ADD_CASE(s, test_in_place_and_single_outputs);
    ADD_CASE(s, test_errors);
    ADD_CASE_T(s, test_huge_n, 60);
    return s;
}

int main(void)
{
    return t_run_suite(stabilize_suite());
}
