/* fuzz_fit.c -- rot_bspline_fit (fuzzed times in any order, repeats,
 * weights, spacing, lambda, loss and its scale, a short iteration cap),
 * rot_align_vectors and rot_align_umeyama, and the pose B-splines of both
 * modes (creation, eval, eval_n, Jacobians). No crash or sanitizer report;
 * refused input leaves every output untouched; accepted input gives unit
 * quaternions and finite figures; a fitted spline evaluates over its domain;
 * the pose splines' eval_n equals eval bit for bit. */
#include "fuzz_input.h"
#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 40

static int unit(const rot_quat *q)
{
    double n2 = q->x * q->x + q->y * q->y + q->z * q->z + q->w * q->w;
    return fz_finite(&q->x, 4) && fabs(n2 - 1.0) < 1e-12;
}

static void fuzz_bspline_fit(fz *f)
{
    size_t n = fz_byte(f) % MAXN;
    double times[MAXN], weights[MAXN];
    rot_quat q[MAXN];
    uint8_t flags = fz_byte(f);
    double t = 0;
    for (size_t i = 0; i < n; i++) {
        uint8_t b = fz_byte(f);
        /* mostly increasing with repeats, sometimes raw or backwards */
        double d = fz_value(f);
        t = (b & 7) == 0 ? d : ((b & 7) == 1 ? t : t + fabs(fmod(d, 1.0)) + 1e-3);
        times[i] = t;
        weights[i] = (b & 0x30) == 0x30 ? fz_value(f) : (double)((b >> 4) & 3);
        q[i].x = fz_value(f);
        q[i].y = fz_value(f);
        q[i].z = fz_value(f);
        q[i].w = fz_value(f);
    }
    double dt = fz_value(f);
    /* A valid request for millions of segments allocates in proportion
     * (up to 2^31 segments are allowed): beyond the fuzzer's memory, not a
     * bug. Keep the spans the harness asks for small. */
    double tlo = HUGE_VAL, thi = -HUGE_VAL;
    for (size_t i = 0; i < n; i++)
        if (isfinite(times[i])) {
            tlo = times[i] < tlo ? times[i] : tlo;
            thi = times[i] > thi ? times[i] : thi;
        }
    if (n > 0 && isfinite(dt) && dt > 0 && thi >= tlo && !((thi - tlo) / dt <= 4096.0))
        return;
    rot_bspline_fit_options opt = ROT_BSPLINE_FIT_OPTIONS_INIT;
    opt.lambda = (flags & 1) ? fabs(fz_value(f)) * 1e-3 : 0.0;
    opt.loss = (rot_robust_loss)((flags >> 1) % 4); /* 3 is invalid */
    opt.loss_scale = (flags & 8) ? fz_value(f) : 0.05;
    opt.max_iterations = 1u + (unsigned)(fz_byte(f) % 8u);
    opt.extrapolate = (rot_curve_extrapolate)((flags >> 4) % 5); /* 4 is invalid */
    rot_bspline *s = (rot_bspline *)f; /* sentinel */
    rot_bspline_fit_info info;
    memset(&info, 0xA5, sizeof info);
    rot_bspline_fit_info sentinel = info;
    rot_status st = rot_bspline_fit(times, q, (flags & 0x80) ? weights : NULL, n, dt, &opt, &s, &info);
    if (st != ROT_OK && st != ROT_ENOCONV) {
        FZ_REQUIRE(st < 0);
        FZ_REQUIRE(s == (rot_bspline *)f);
        FZ_REQUIRE(memcmp(&info, &sentinel, sizeof info) == 0);
        return;
    }
    FZ_REQUIRE(s != (rot_bspline *)f && s != NULL);
    FZ_REQUIRE(isfinite(info.cost) && info.cost >= 0);
    FZ_REQUIRE(isfinite(info.rms_residual) && info.rms_residual >= 0 && info.rms_residual <= 3.15);
    FZ_REQUIRE(info.n_ctrl == rot_bspline_control_count(s) && info.n_ctrl >= 4);
    FZ_REQUIRE(info.converged == (st == ROT_OK));
    double t0, t1;
    rot_bspline_domain(s, &t0, &t1);
    FZ_REQUIRE(t0 < t1);
    for (int k = 0; k <= 8; k++) {
        double tk = t0 + (t1 - t0) * k / 8.0;
        if (tk > t1)
            tk = t1;
        rot_quat r;
        rot_vec3 w, a;
        FZ_REQUIRE(rot_bspline_eval(s, tk, &r, &w, &a) == ROT_OK);
        FZ_REQUIRE(unit(&r) && fz_finite(&w.x, 3) && fz_finite(&a.x, 3));
    }
    rot_bspline_free(s);
}

static void fuzz_align(fz *f)
{
    size_t n = fz_byte(f) % 12;
    rot_vec3 a[12], b[12];
    double w[12];
    uint8_t flags = fz_byte(f);
    for (size_t i = 0; i < n; i++) {
        a[i].x = fz_value(f);
        a[i].y = fz_value(f);
        a[i].z = fz_value(f);
        b[i].x = fz_value(f);
        b[i].y = fz_value(f);
        b[i].z = fz_value(f);
        w[i] = (flags & 2) ? fz_value(f) : 1.0;
    }
    const double *wp = (flags & 1) ? w : NULL;
    rot_quat out = {7, 7, 7, 7};
    double rssd = 7;
    rot_mat3 sens;
    memset(&sens, 0x5A, sizeof sens);
    rot_mat3 sens0 = sens;
    rot_status st = rot_align_vectors(a, b, wp, n, &out, &rssd, (flags & 4) ? &sens : NULL);
    if (st != ROT_OK) {
        FZ_REQUIRE(st < 0 && out.x == 7 && rssd == 7 && memcmp(&sens, &sens0, sizeof sens) == 0);
    } else {
        FZ_REQUIRE(unit(&out) && out.w >= 0);
        FZ_REQUIRE(!isnan(rssd) && rssd >= 0);
    }
    rot_pose p = {{7, 7, 7, 7}, {7, 7, 7}};
    double scale = 7, rmsd = 7;
    st = rot_align_umeyama(a, b, wp, n, (flags >> 3) & 1, &p, &scale, &rmsd);
    if (st != ROT_OK) {
        FZ_REQUIRE(st < 0 && p.q.x == 7 && p.t.x == 7 && scale == 7 && rmsd == 7);
    } else {
        FZ_REQUIRE(unit(&p.q) && fz_finite(&p.t.x, 3));
        FZ_REQUIRE(isfinite(scale) && scale > 0 && !isnan(rmsd) && rmsd >= 0);
    }
}

static void fuzz_pose_bspline(fz *f)
{
    uint8_t sel = fz_byte(f);
    int nonuniform = sel & 1;
    rot_pose_bspline_mode mode = (rot_pose_bspline_mode)((sel >> 1) % 3); /* 2 is invalid */
    int extrap = (sel >> 3) % 5;                                       /* 4 is invalid */
    size_t n = fz_byte(f) % 16;
    rot_pose ctrl[16];
    double knots[20];
    for (size_t i = 0; i < n; i++) {
        ctrl[i].q.x = fz_value(f);
        ctrl[i].q.y = fz_value(f);
        ctrl[i].q.z = fz_value(f);
        ctrl[i].q.w = fz_value(f);
        ctrl[i].t.x = fz_value(f);
        ctrl[i].t.y = fz_value(f);
        ctrl[i].t.z = fz_value(f);
    }
    double t = fz_value(f), dt = fz_value(f);
    for (size_t i = 0; i < n + 4; i++) {
        uint8_t b = fz_byte(f);
        double d = fz_value(f);
        t = (b & 3) == 0 ? d : ((b & 3) == 1 ? t : t + fabs(d) + 1e-3);
        knots[i] = t;
    }
    rot_pose_bspline *s = (rot_pose_bspline *)f; /* sentinel */
    rot_status st = nonuniform ? rot_pose_bspline_create(knots, n + 4, ctrl, mode, &s)
                               : rot_pose_bspline_create_uniform(knots[0], dt, ctrl, n, mode, &s);
    if (st != ROT_OK) {
        FZ_REQUIRE(st < 0 && s == (rot_pose_bspline *)f);
        return;
    }
    FZ_REQUIRE(n >= 4 && mode != 2 && rot_pose_bspline_control_count(s) == n);
    st = rot_pose_bspline_set_extrapolate(s, (rot_curve_extrapolate)extrap);
    FZ_REQUIRE((st == ROT_OK) == (extrap < 4));
    double t0, t1;
    rot_pose_bspline_domain(s, &t0, &t1);
    FZ_REQUIRE(t0 < t1);
    double ts[8];
    rot_pose p[8];
    rot_pose_bspline_rates r[8];
    for (int k = 0; k < 8; k++) {
        double u = (double)(fz_byte(f) % 101) / 100.0;
        ts[k] = t0 + (t1 - t0) * u;
        if (!(ts[k] >= t0))
            ts[k] = t0;
        if (ts[k] > t1)
            ts[k] = t1;
        FZ_REQUIRE(rot_pose_bspline_eval(s, ts[k], &p[k], &r[k]) == ROT_OK);
        FZ_REQUIRE(unit(&p[k].q) && fz_finite(&p[k].t.x, 3));
        size_t first;
        static double jp[6][24], jv[6][24], ja[6][24];
        FZ_REQUIRE(rot_pose_bspline_jacobian(s, ts[k], &first, jp, jv, ja) == ROT_OK);
        FZ_REQUIRE(first + 4 <= n);
    }
    rot_pose pn[8];
    rot_pose_bspline_rates rn[8];
    FZ_REQUIRE(rot_pose_bspline_eval_n(s, ts, 8, pn, rn) == ROT_OK);
    FZ_REQUIRE(memcmp(pn, p, sizeof p) == 0 && memcmp(rn, r, sizeof r) == 0);
    rot_pose keep = {{5, 5, 5, 5}, {5, 5, 5}};
    FZ_REQUIRE(rot_pose_bspline_eval(s, (double)NAN, &keep, NULL) == ROT_EDOM && keep.q.x == 5);
    rot_pose_bspline_free(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f = {data, size};
    switch (fz_byte(&f) % 3) {
    case 0: fuzz_bspline_fit(&f); break;
    case 1: fuzz_align(&f); break;
    default: fuzz_pose_bspline(&f); break;
    }
    return 0;
}
