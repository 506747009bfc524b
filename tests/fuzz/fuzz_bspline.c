/* fuzz_bspline.c -- rot_bspline creation (uniform and knot vectors, fuzzed
 * controls, spacing and knots), every extrapolation mode, eval, eval_n and
 * the Jacobians. No crash or sanitizer report; refused input leaves *out
 * untouched; a created spline evaluates inside its domain without error to
 * a unit quaternion and finite rates and Jacobians; eval_n equals eval bit
 * for bit; bad modes and NaN times get error codes. */
#include "fuzz_input.h"
#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 24

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f = {data, size};
    uint8_t sel = fz_byte(&f);
    int nonuniform = sel & 1;
    int mode = (sel >> 1) % 5; /* 4 is invalid */
    size_t n = fz_byte(&f) % MAXN;
    rot_quat ctrl[MAXN];
    double knots[MAXN + 4];
    for (size_t i = 0; i < n; i++) {
        ctrl[i].x = fz_value(&f);
        ctrl[i].y = fz_value(&f);
        ctrl[i].z = fz_value(&f);
        ctrl[i].w = fz_value(&f);
    }
    double t = fz_value(&f), dt = fz_value(&f);
    for (size_t i = 0; i < n + 4; i++) {
        /* mostly non-decreasing, sometimes repeated or raw */
        uint8_t b = fz_byte(&f);
        double d = fz_value(&f);
        t = (b & 3) == 0 ? d : ((b & 3) == 1 ? t : t + fabs(d) + 1e-3);
        knots[i] = t;
    }
    rot_bspline *s = (rot_bspline *)&f; /* sentinel */
    rot_status st = nonuniform ? rot_bspline_create(knots, n + 4, ctrl, &s)
                               : rot_bspline_create_uniform(knots[0], dt, ctrl, n, &s);
    if (st != ROT_OK) {
        FZ_REQUIRE(s == (rot_bspline *)&f);
        FZ_REQUIRE(st < 0);
        return 0;
    }
    FZ_REQUIRE(n >= 4 && rot_bspline_control_count(s) == n);
    st = rot_bspline_set_extrapolate(s, (rot_curve_extrapolate)mode);
    FZ_REQUIRE((st == ROT_OK) == (mode < 4));
    double t0, t1;
    rot_bspline_domain(s, &t0, &t1);
    FZ_REQUIRE(t0 < t1);
    double ts[16];
    rot_quat q[16];
    rot_vec3 w[16], a[16];
    int inside = 1;
    for (int k = 0; k < 16; k++) {
        uint8_t b = fz_byte(&f);
        double u = (double)(b & 0x7f) / 127.0;
        ts[k] = t0 + (t1 - t0) * u;
        if (!isfinite(ts[k]) || ts[k] < t0)
            ts[k] = t0;
        if (ts[k] > t1)
            ts[k] = t1;
        if (b & 0x80) { /* outside, one span's worth */
            ts[k] = (b & 1) ? t1 + (t1 - t0) * u : t0 - (t1 - t0) * u;
            inside = 0;
        }
        rot_vec3 wk, ak;
        st = rot_bspline_eval(s, ts[k], &q[k], &wk, &ak);
        if (ts[k] >= t0 && ts[k] <= t1)
            FZ_REQUIRE(st == ROT_OK);
        if (st != ROT_OK) {
            inside = 0;
            continue;
        }
        FZ_REQUIRE(fz_finite(&q[k].x, 4));
        FZ_REQUIRE(fabs(q[k].x * q[k].x + q[k].y * q[k].y + q[k].z * q[k].z + q[k].w * q[k].w - 1) < 1e-12);
        FZ_REQUIRE(fz_finite(&wk.x, 3) && fz_finite(&ak.x, 3));
        w[k] = wk;
        a[k] = ak;
        size_t first;
        double jq[3][12], jw[3][12], ja[3][12];
        FZ_REQUIRE(rot_bspline_jacobian(s, ts[k], &first, jq, jw, ja) == ROT_OK);
        FZ_REQUIRE(first + 4 <= n);
        FZ_REQUIRE(fz_finite(&jq[0][0], 36) && fz_finite(&jw[0][0], 36) && fz_finite(&ja[0][0], 36));
    }
    if (inside) {
        rot_quat qn[16];
        rot_vec3 wn[16], an[16];
        FZ_REQUIRE(rot_bspline_eval_n(s, ts, 16, qn, wn, an) == ROT_OK);
        FZ_REQUIRE(memcmp(qn, q, sizeof q) == 0);
        FZ_REQUIRE(memcmp(wn, w, sizeof w) == 0);
        FZ_REQUIRE(memcmp(an, a, sizeof a) == 0);
    }
    rot_quat qq = {5, 5, 5, 5};
    FZ_REQUIRE(rot_bspline_eval(s, (double)NAN, &qq, NULL, NULL) == ROT_EDOM && qq.x == 5);
    rot_bspline_free(s);
    return 0;
}
