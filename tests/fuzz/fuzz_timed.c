/* fuzz_timed.c -- smoothing in time (issue 11): the timed smoothers (batch
 * and streaming, rotations and poses), exponential smoothing (both modes
 * and the streaming filter) and the bounded correction, with arbitrary
 * times, samples, half-widths, kernels, gaps, time constants and bounds.
 * No crash or sanitizer report; inputs never change; a successful call
 * writes unit quaternions (and finite positions); the streaming versions
 * give exactly the batch bits whenever both succeed; the bounded
 * correction never exceeds its bound. */
#include "fuzz_input.h"
#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 48

static int unit_ok(const rot_quat *q, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (!fz_finite(&q[i].x, 4))
            return 0;
        double s = q[i].x * q[i].x + q[i].y * q[i].y + q[i].z * q[i].z + q[i].w * q[i].w;
        if (!(fabs(s - 1.0) < 1e-12))
            return 0;
    }
    return 1;
}

/* Times: mostly non-decreasing steps (some repeated, some long gaps), the
 * raw bits now and then. */
static double next_time(fz *f, double prev)
{
    uint8_t mode = fz_byte(f);
    if (mode < 16)
        return fz_value(f);
    if (mode < 48)
        return prev;
    double step = fabs(fmod(fz_value(f), 1.0));
    if (!isfinite(step))
        step = 0.0;
    return prev + (mode > 240 ? 10.0 * (1.0 + step) : 0.01 + 0.02 * step);
}

static void fuzz_timed(fz *f, const double *t, const rot_quat *in, size_t n)
{
    int method = fz_byte(f) % (ROT_SMOOTH_METHOD_COUNT + 1); /* COUNT is bad */
    rot_timed_options o = ROT_TIMED_OPTIONS_INIT;
    o.kernel = (rot_time_kernel)(fz_byte(f) % (ROT_TIME_KERNEL_COUNT + 1));
    if (fz_byte(f) & 1)
        o.sigma = fz_value(f);
    if (fz_byte(f) & 1)
        o.max_gap = fz_value(f);
    double h = fz_value(f);
    size_t cap = fz_byte(f) % (MAXN + 2);
    rot_quat out[MAXN], out2[MAXN];
    double tout[MAXN];
    memset(out, 0x5a, sizeof out);
    rot_smooth_info info;
    rot_status st = rot_smooth_timed((rot_smooth_method)method, t, in, n, h, &o, out, &info);
    if (st == ROT_OK)
        FZ_REQUIRE(unit_ok(out, n) && info.index == n);
    rot_timed_smoother *s = NULL;
    if (rot_timed_smoother_create((rot_smooth_method)method, h, cap, &o, &s) != ROT_OK)
        return;
    size_t got = 0, k;
    int ok = 1;
    for (size_t i = 0; i < n && ok; i++) {
        rot_quat buf[MAXN + 2];
        double tb[MAXN + 2];
        if (rot_timed_smoother_push(s, t[i], &in[i], tb, buf, &k, NULL) != ROT_OK) {
            ok = 0;
        } else {
            FZ_REQUIRE(got + k <= n);
            memcpy(&out2[got], buf, k * sizeof buf[0]);
            memcpy(&tout[got], tb, k * sizeof tb[0]);
            got += k;
        }
    }
    if (ok) {
        rot_quat buf[MAXN + 2];
        double tb[MAXN + 2];
        if (rot_timed_smoother_flush(s, tb, buf, &k, NULL) == ROT_OK) {
            FZ_REQUIRE(got + k <= n);
            memcpy(&out2[got], buf, k * sizeof buf[0]);
            memcpy(&tout[got], tb, k * sizeof tb[0]);
            got += k;
            if (st == ROT_OK) {
                FZ_REQUIRE(got == n);
                FZ_REQUIRE(memcmp(out, out2, n * sizeof out[0]) == 0);
                FZ_REQUIRE(memcmp(t, tout, n * sizeof t[0]) == 0);
            }
        }
    }
    rot_timed_smoother_free(s);
}

/* Translations and body points of any finite size below SANE (as in
 * fuzz_pose.c): the position sums of every pose smoother are plain
 * weighted sums, which overflow for positions near DBL_MAX. */
#define SANE 1e100

static double sane(fz *f)
{
    double v = fz_value(f);
    return isfinite(v) && fabs(v) > SANE ? fmod(v, SANE) : v;
}

static void fuzz_pose_timed(fz *f, const double *t, const rot_quat *in, size_t n)
{
    rot_pose p[MAXN], copy[MAXN], out[MAXN], out2[MAXN];
    for (size_t i = 0; i < n; i++) {
        p[i].q = in[i];
        p[i].t.x = sane(f);
        p[i].t.y = sane(f);
        p[i].t.z = sane(f);
    }
    if (n)
        memcpy(copy, p, n * sizeof p[0]);
    rot_vec3 c = {sane(f), sane(f), sane(f)};
    const rot_vec3 *cp = (fz_byte(f) & 1) ? &c : NULL;
    int method = fz_byte(f) % ROT_SMOOTH_METHOD_COUNT;
    rot_timed_options o = ROT_TIMED_OPTIONS_INIT;
    o.kernel = (rot_time_kernel)(fz_byte(f) % ROT_TIME_KERNEL_COUNT);
    o.max_gap = 1.0;
    double h = 0.05;
    rot_status st = rot_pose_smooth_timed((rot_smooth_method)method, t, p, n, h, cp, &o, out, NULL);
    FZ_REQUIRE(n == 0 || memcmp(copy, p, n * sizeof p[0]) == 0);
    if (st == ROT_OK)
        for (size_t i = 0; i < n; i++)
            FZ_REQUIRE(unit_ok(&out[i].q, 1) && fz_finite(&out[i].t.x, 3));
    rot_pose_timed_smoother *s = NULL;
    if (rot_pose_timed_smoother_create((rot_smooth_method)method, h, MAXN, &o, cp, &s) != ROT_OK)
        return;
    size_t got = 0, k;
    int ok = 1;
    for (size_t i = 0; i < n && ok; i++) {
        rot_pose buf[MAXN];
        if (rot_pose_timed_smoother_push(s, t[i], &p[i], NULL, buf, &k, NULL) != ROT_OK) {
            ok = 0;
        } else {
            FZ_REQUIRE(got + k <= n);
            memcpy(&out2[got], buf, k * sizeof buf[0]);
            got += k;
        }
    }
    rot_pose buf[MAXN];
    if (ok && rot_pose_timed_smoother_flush(s, NULL, buf, &k, NULL) == ROT_OK) {
        FZ_REQUIRE(got + k <= n);
        memcpy(&out2[got], buf, k * sizeof buf[0]);
        got += k;
        if (st == ROT_OK) {
            FZ_REQUIRE(got == n);
            FZ_REQUIRE(memcmp(out, out2, n * sizeof out[0]) == 0);
        }
    }
    rot_pose_timed_smoother_free(s);
}

static void fuzz_exp(fz *f, const double *t, const rot_quat *in, size_t n)
{
    rot_exp_options o = ROT_EXP_OPTIONS_INIT;
    o.mode = (rot_exp_mode)(fz_byte(f) % (ROT_EXP_MODE_COUNT + 1));
    if (fz_byte(f) & 1)
        o.max_gap = fz_value(f);
    double tau = fz_value(f);
    rot_quat out[MAXN];
    rot_status st = rot_smooth_exp(t, in, n, tau, &o, out);
    if (st == ROT_OK)
        FZ_REQUIRE(unit_ok(out, n));
    if (st != ROT_OK || o.mode != ROT_EXP_CAUSAL)
        return;
    rot_exp_smoother *s = NULL;
    if (rot_exp_smoother_create(tau, &o, &s) != ROT_OK)
        return;
    for (size_t i = 0; i < n; i++) {
        rot_quat r;
        FZ_REQUIRE(rot_exp_smoother_push(s, t[i], &in[i], &r) == ROT_OK);
        FZ_REQUIRE(memcmp(&r, &out[i], sizeof r) == 0);
    }
    rot_exp_smoother_free(s);
}

static void fuzz_bound(fz *f, const double *t, const rot_quat *raw, size_t n)
{
    rot_quat sm[MAXN], copy[MAXN], out[MAXN], corr[MAXN];
    for (size_t i = 0; i < n; i++) {
        sm[i].x = raw[i].x + 0.1 * fmod(fz_value(f), 1.0);
        sm[i].y = raw[i].y + 0.1 * fmod(fz_value(f), 1.0);
        sm[i].z = raw[i].z;
        sm[i].w = raw[i].w;
    }
    if (n)
        memcpy(copy, sm, n * sizeof sm[0]);
    double theta = fz_value(f), tr = fz_value(f);
    rot_stabilize_info info;
    rot_status st = rot_stabilize_bound(t, raw, sm, n, theta, tr, out, corr, &info);
    FZ_REQUIRE(n == 0 || memcmp(copy, sm, n * sizeof sm[0]) == 0);
    if (st != ROT_OK)
        return;
    FZ_REQUIRE(unit_ok(corr, n));
    FZ_REQUIRE(info.max_correction <= theta);
    for (size_t i = 0; i < n; i++) {
        FZ_REQUIRE(fz_finite(&out[i].x, 4));
        FZ_REQUIRE(rot_quat_distance(&raw[i], &out[i]) <= theta);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f = {data, size};
    uint8_t which = fz_byte(&f);
    size_t n = fz_byte(&f) % (MAXN + 1);
    double t[MAXN], tcopy[MAXN];
    rot_quat in[MAXN] = {{0, 0, 0, 0}}, copy[MAXN];
    double prev = 0.0;
    for (size_t i = 0; i < n; i++) {
        t[i] = prev = next_time(&f, prev);
        uint8_t mode = fz_byte(&f);
        if (mode < 200) { /* a nearby rotation: smoothing has work to do */
            double a = fmod(fz_value(&f), 0.3), b = fmod(fz_value(&f), 0.3);
            in[i].x = isfinite(a) ? a : 0.0;
            in[i].y = isfinite(b) ? b : 0.0;
            in[i].z = 0.0;
            in[i].w = 1.0;
        } else {
            in[i].x = fz_value(&f);
            in[i].y = fz_value(&f);
            in[i].z = fz_value(&f);
            in[i].w = fz_value(&f);
        }
    }
    if (n) {
        memcpy(tcopy, t, n * sizeof t[0]);
        memcpy(copy, in, n * sizeof in[0]);
    }
    switch (which % 4) {
    case 0: fuzz_timed(&f, t, in, n); break;
    case 1: fuzz_pose_timed(&f, t, in, n); break;
    case 2: fuzz_exp(&f, t, in, n); break;
    default: fuzz_bound(&f, t, in, n); break;
    }
    FZ_REQUIRE(n == 0 || (memcmp(tcopy, t, n * sizeof t[0]) == 0 &&
                          memcmp(copy, in, n * sizeof in[0]) == 0));
    return 0;
}
