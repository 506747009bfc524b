/* fuzz_curve.c -- curve creation plus evaluation with arbitrary kinds,
 * options (LOOP among the extrapolation modes), times, keys and evaluation
 * times, and glTF samplers (rot_curve_create_gltf) with fuzzed values and
 * tangents. No crash or sanitizer report; a curve that was created
 * evaluates without error inside its domain, to a unit quaternion, and to
 * finite rates when the knot spacing is sane (always for CUBICSPLINE and
 * STEP); under LOOP every finite time evaluates. */
#include "fuzz_input.h"
#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 48

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f = {data, size};
    uint8_t sel = fz_byte(&f);
    int kind = sel % (ROT_CURVE_KIND_COUNT + 1); /* the last is a bad kind */
    /* one input in four: a glTF sampler (interp 3 is a bad one) */
    int gltf = (sel & 0x30) == 0x30, interp = (sel >> 6) % 4;
    size_t n = fz_byte(&f) % MAXN;
    rot_curve_options opt;
    (void)rot_curve_options_init(&opt, ROT_CURVE_OPTIONS_VERSION);
    uint8_t o = fz_byte(&f);
    opt.end = (rot_curve_end)(o % 4); /* 3 is invalid */
    opt.tangent = (rot_curve_tangent)((o >> 2) % 2);
    opt.extrapolate = (rot_curve_extrapolate)((o >> 3) % 5); /* LOOP; 4 is invalid */
    double times[MAXN];
    rot_quat keys[MAXN];
    double values[12 * MAXN];
    size_t per = gltf && interp == ROT_GLTF_CUBICSPLINE ? 12 : 4;
    double t = 0;
    for (size_t i = 0; i < n; i++) {
        /* mostly increasing times, sometimes raw */
        double d = fz_value(&f);
        t = (fz_byte(&f) & 1) ? t + fabs(d) + 1e-3 : d;
        times[i] = t;
        keys[i].x = fz_value(&f);
        keys[i].y = fz_value(&f);
        keys[i].z = fz_value(&f);
        keys[i].w = fz_value(&f);
        double *v = values + per * i;
        const double kv[4] = {keys[i].x, keys[i].y, keys[i].z, keys[i].w};
        for (size_t j = 0; j < per; j++)
            v[j] = per == 12 && (j < 4 || j >= 8) ? fz_value(&f) : kv[j % 4];
    }
    rot_curve *c = (rot_curve *)&f; /* sentinel: must stay untouched on error */
    rot_status st = gltf ? rot_curve_create_gltf((rot_gltf_interpolation)interp, times, values,
                                                 n, &c)
                         : rot_curve_create_ex((rot_curve_kind)kind, times, keys, n, &opt, &c);
    if (st != ROT_OK) {
        FZ_REQUIRE(c == (rot_curve *)&f);
        return 0;
    }
    FZ_REQUIRE(gltf ? interp <= ROT_GLTF_CUBICSPLINE : kind < ROT_CURVE_KIND_COUNT);
    rot_curve_kind got = rot_curve_get_kind(c);
    FZ_REQUIRE(got != ROT_CURVE_GLTF_CUBICSPLINE || gltf);
    int always_finite = got == ROT_CURVE_GLTF_CUBICSPLINE || got == ROT_CURVE_STEP;
    int loop = !gltf && opt.extrapolate == ROT_CURVE_EXTRAPOLATE_LOOP;
    double t0, t1;
    rot_curve_domain(c, &t0, &t1);
    double hmin = (double)INFINITY;
    for (size_t i = 1; i < n; i++)
        hmin = fmin(hmin, times[i] - times[i - 1]);
    int sane = n < 2 || (hmin > 1e-6 * fmax(1.0, fabs(t1 - t0)) && fabs(t0) < 1e12 && fabs(t1) < 1e12);
    double ts[16];
    for (int k = 0; k < 16; k++) {
        double u = (double)fz_byte(&f) / 255.0;
        ts[k] = t0 + (t1 - t0) * u;
        /* t0 + (t1 - t0) u can round past t1 (or overflow): keep it inside */
        if (!isfinite(ts[k]) || ts[k] < t0)
            ts[k] = t0;
        if (ts[k] > t1)
            ts[k] = t1;
        rot_quat q;
        rot_vec3 w, a;
        st = rot_curve_eval(c, ts[k], &q, &w, &a);
        FZ_REQUIRE(st == ROT_OK);
        FZ_REQUIRE(fz_finite(&q.x, 4));
        FZ_REQUIRE(fabs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1) < 1e-12);
        if (sane || always_finite)
            FZ_REQUIRE(fz_finite(&w.x, 3) && fz_finite(&a.x, 3));
    }
    rot_quat qs[16];
    rot_vec3 ws[16];
    st = rot_curve_eval_n(c, ts, 16, qs, ws, NULL);
    FZ_REQUIRE(st == ROT_OK);
    for (int k = 0; k < 16; k++)
        FZ_REQUIRE(fz_finite(&qs[k].x, 4));
    /* arbitrary times: errors allowed, crashes not; under LOOP every
     * finite time evaluates, and eval_n agrees with eval outside the
     * domain bit for bit */
    rot_quat q;
    double ta = fz_double(&f);
    st = rot_curve_eval(c, ta, &q, NULL, NULL);
    if (loop && isfinite(ta)) {
        FZ_REQUIRE(st == ROT_OK);
        FZ_REQUIRE(fz_finite(&q.x, 4));
        FZ_REQUIRE(fabs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1) < 1e-12);
        rot_quat qn;
        FZ_REQUIRE(rot_curve_eval_n(c, &ta, 1, &qn, NULL, NULL) == ROT_OK);
        if (ta < t0 || ta >= t1)
            FZ_REQUIRE(memcmp(&q, &qn, sizeof q) == 0);
    }
    rot_curve_free(c);
    return 0;
}
