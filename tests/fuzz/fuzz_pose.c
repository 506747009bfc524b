/* fuzz_pose.c -- the SE(3) pose API from arbitrary bytes: pose curves
 * (every kind, an invalid one, both modes, every translation rule, end
 * conditions, extrapolation, body points) evaluated one time at a time and
 * in sorted runs; the batch pose smoother against the streaming one; and
 * the pose mean. The first byte picks the part. No crash or sanitizer
 * report in any part, and (see include/rotkit.h, SE(3) section):
 *   curves: an error leaves *out (create) and every output (eval, eval_n:
 *     sentinel-filled, compared with memcmp) untouched; on ROT_OK the pose
 *     is finite with | |q|^2 - 1 | < 1e-12, and the rates are finite when
 *     the inputs are sane; eval_n fails exactly when some eval fails, and
 *     its rotations equal eval's to the rounding documented for
 *     rot_curve_eval_n (4 DBL_EPSILON per component); identical keys give
 *     one constant pose with zero rates;
 *   smoothing: inputs never change; a batch error writes nothing; out may
 *     alias in; batch and stream give the same status (and info->index for
 *     a window error) and, on success, the same bits; a flushed (reset)
 *     stream repeats itself bit for bit;
 *   mean: an error other than ROT_ENOCONV leaves out untouched; success is
 *     a unit quaternion; flipping a sample's sign changes nothing (MEDIAN:
 *     where the header promises it). */
#include <float.h>

#include "fuzz_input.h"
#include "rotkit.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 48   /* keys / samples */
#define MAXE 48   /* evaluation times */
#define MAXW 15   /* smoothing width */
#define SANE 1e100 /* translations and body points below this: finite results */

/* The next rotation: raw component bits (mostly huge, tiny or odd scales,
 * normalised by the library), or a step of up to ~1.5 rad from prev (a
 * smooth sequence, so windows and curves are mostly well posed). */
static rot_quat fz_rotation(fz *f, int walk, const rot_quat *prev)
{
    rot_quat q;
    if (!walk) {
        q.x = fz_value(f);
        q.y = fz_value(f);
        q.z = fz_value(f);
        q.w = fz_value(f);
        return q;
    }
    double s = (double)fz_byte(f) / 170.0; /* rad per unit of the step below */
    rot_vec3 v;
    v.x = s * ((double)fz_byte(f) - 127.5) / 127.5;
    v.y = s * ((double)fz_byte(f) - 127.5) / 127.5;
    v.z = s * ((double)fz_byte(f) - 127.5) / 127.5;
    rot_quat e;
    rot_quat_from_rotvec(&v, &e);
    rot_quat_mul(prev, &e, &q);
    if (fz_byte(f) & 1) { /* any sign */
        q.x = -q.x;
        q.y = -q.y;
        q.z = -q.z;
        q.w = -q.w;
    }
    return q;
}

static rot_vec3 fz_vec3(fz *f)
{
    rot_vec3 v;
    v.x = fz_value(f);
    v.y = fz_value(f);
    v.z = fz_value(f);
    return v;
}

static double fz_vmax(const rot_vec3 *v)
{
    return fmax(fabs(v->x), fmax(fabs(v->y), fabs(v->z)));
}

static int fz_unit(const rot_quat *q)
{
    return fz_finite(&q->x, 4) &&
           fabs(q->x * q->x + q->y * q->y + q->z * q->z + q->w * q->w - 1) < 1e-12;
}

/* n poses into p[], reading a walk flag first. */
static void fz_poses(fz *f, rot_pose *p, size_t n)
{
    int walk = fz_byte(f) & 1;
    rot_quat prev = {0, 0, 0, 1};
    for (size_t i = 0; i < n; i++) {
        p[i].q = fz_rotation(f, walk, &prev);
        p[i].t = fz_vec3(f);
        if (walk)
            prev = p[i].q;
    }
}

/* ---- pose curves ---------------------------------------------------------- */

static void fuzz_curve(fz *f)
{
    int kind = fz_byte(f) % (ROT_CURVE_KIND_COUNT + 1); /* the last is a bad kind */
    size_t n = fz_byte(f) % MAXN;
    rot_pose_curve_options opt;
    FZ_REQUIRE(rot_pose_curve_options_init(&opt, ROT_POSE_CURVE_OPTIONS_VERSION) == ROT_OK);
    uint8_t o1 = fz_byte(f), o2 = fz_byte(f), o3 = fz_byte(f);
    opt.mode = (rot_pose_mode)(o1 & 1);
    /* translation rule: mostly valid, COUNT is a bad one */
    opt.translation = (rot_pose_translation)((o1 >> 1) % (ROT_POSE_TRANSLATION_COUNT + 1));
    opt.rotation.end = (rot_curve_end)(o2 % 4); /* 3 is invalid */
    opt.rotation.tangent = (rot_curve_tangent)((o2 >> 2) % 2);
    opt.rotation.extrapolate = (rot_curve_extrapolate)((o2 >> 3) % 4); /* LOOP included */
    int has_body = o3 & 1, clamped_rates = o3 & 2, same_keys = o3 & 4, close_loop = o3 & 8;
    int raw_times = (o3 & 0x70) == 0x70; /* one in eight: times from raw values */
    if (has_body)
        opt.body_point = fz_vec3(f);
    if (clamped_rates && !same_keys) {
        opt.rotation.omega_start = fz_vec3(f);
        opt.rotation.omega_end = fz_vec3(f);
        opt.velocity_start = fz_vec3(f);
        opt.velocity_end = fz_vec3(f);
    }
    double times[MAXN];
    rot_pose keys[MAXN];
    fz_poses(f, keys, n);
    double t = fz_value(f);
    if (!isfinite(t))
        t = 0;
    for (size_t i = 0; i < n; i++) {
        uint8_t s = fz_byte(f);
        if (raw_times && s >= 192)
            t = fz_value(f); /* anything: unsorted, equal, huge, NaN */
        else if (i > 0)
            t += (double)(s % 64 + 1) / 32.0 * (s >= 128 ? 1e-3 : 1.0); /* 1e-3/32 .. 2 */
        times[i] = t;
        if (same_keys)
            keys[i] = keys[0];
    }
    if (close_loop && n > 1)
        keys[n - 1] = keys[0];
    rot_pose_curve *c = (rot_pose_curve *)f; /* sentinel: must stay untouched on error */
    rot_status st = rot_pose_curve_create_ex((rot_curve_kind)kind, times, keys, n, &opt, &c);
    if (st != ROT_OK) {
        FZ_REQUIRE(c == (rot_pose_curve *)f);
        return;
    }
    FZ_REQUIRE(kind < ROT_CURVE_KIND_COUNT && n > 0);
    FZ_REQUIRE(opt.translation < ROT_POSE_TRANSLATION_COUNT);
    FZ_REQUIRE(rot_pose_curve_get_mode(c) == opt.mode);
    FZ_REQUIRE(rot_pose_curve_key_count(c) == n);
    double t0, t1;
    rot_pose_curve_domain(c, &t0, &t1);
    FZ_REQUIRE(t0 == times[0] && t1 == times[n - 1]);
    double hmin = (double)INFINITY, scale = has_body ? fz_vmax(&opt.body_point) : 0;
    for (size_t i = 1; i < n; i++)
        hmin = fmin(hmin, times[i] - times[i - 1]);
    for (size_t i = 0; i < n; i++)
        scale = fmax(scale, fz_vmax(&keys[i].t));
    int sane = (n < 2 || (hmin > 1e-6 * fmax(1.0, t1 - t0) && fabs(t0) < 1e12 &&
                          fabs(t1) < 1e12)) &&
               scale < SANE && fz_vmax(&opt.velocity_start) < SANE &&
               fz_vmax(&opt.velocity_end) < SANE &&
               fmax(fz_vmax(&opt.rotation.omega_start), fz_vmax(&opt.rotation.omega_end)) < 1e6;
    double span = n > 1 ? t1 - t0 : 1.0;

    /* Times: a sorted run inside, and (with the extrapolation policy's
     * errors allowed) before and after the domain; then arbitrary ones. */
    size_t m = fz_byte(f) % (MAXE + 1);
    double ts[MAXE];
    uint8_t outside = fz_byte(f);
    for (size_t k = 0; k < m; k++) {
        double u = (double)fz_byte(f) / 255.0;
        ts[k] = t0 + span * u;
        if (!isfinite(ts[k]) || ts[k] < t0)
            ts[k] = t0;
        if (ts[k] > t1)
            ts[k] = t1;
    }
    for (size_t k = 1; k < m; k++) /* insertion sort: a sorted run */
        for (size_t j = k; j > 0 && ts[j - 1] > ts[j]; j--) {
            double x = ts[j];
            ts[j] = ts[j - 1];
            ts[j - 1] = x;
        }
    if (m > 0 && (outside & 1))
        ts[0] = t0 - span * (double)(outside >> 1) / 16.0; /* up to 8 spans before */
    if (m > 1 && (outside & 2))
        ts[m - 1] = t1 + span * (double)(outside >> 2) / 8.0; /* up to 8 spans after */
    if (m > 2 && (outside & 0xfc) == 0xfc)
        ts[m / 2] = fz_double(f); /* anything, in the middle of the run */

    rot_pose pe[MAXE];
    rot_vec3 ve[MAXE], we[MAXE];
    rot_status se[MAXE];
    int need_v = fz_byte(f) & 3; /* 0: neither rate, 1: velocity, 2: omega, 3: both */
    rot_status first_err = ROT_OK;
    for (size_t k = 0; k < m; k++) {
        rot_pose p;
        rot_vec3 v, w;
        memset(&p, 0x5a, sizeof p);
        memset(&v, 0x5a, sizeof v);
        memset(&w, 0x5a, sizeof w);
        rot_pose p0 = p;
        rot_vec3 v0 = v, w0 = w;
        se[k] = rot_pose_curve_eval(c, ts[k], &p, (need_v & 1) ? &v : NULL,
                                    (need_v & 2) ? &w : NULL);
        int inside = ts[k] >= t0 && ts[k] <= t1;
        if (inside)
            FZ_REQUIRE(se[k] == ROT_OK);
        if (se[k] != ROT_OK) {
            FZ_REQUIRE(se[k] == ROT_EDOM || se[k] == ROT_ERANGE);
            FZ_REQUIRE(memcmp(&p, &p0, sizeof p) == 0 && memcmp(&v, &v0, sizeof v) == 0 &&
                       memcmp(&w, &w0, sizeof w) == 0);
            if (first_err == ROT_OK)
                first_err = se[k];
            continue;
        }
        FZ_REQUIRE(fz_unit(&p.q));
        if (sane && inside) {
            FZ_REQUIRE(fz_finite(&p.t.x, 3));
            if (need_v & 1)
                FZ_REQUIRE(fz_finite(&v.x, 3));
            if (need_v & 2)
                FZ_REQUIRE(fz_finite(&w.x, 3));
        }
        pe[k] = p;
        ve[k] = v;
        we[k] = w;
    }

    /* Identical keys: one constant pose (q up to sign), zero rates, as long
     * as no clamped rate asks for motion (they are zero here). */
    if (same_keys) {
        int have = 0;
        rot_pose ref = {{0, 0, 0, 1}, {0, 0, 0}};
        for (size_t k = 0; k < m; k++) {
            if (se[k] != ROT_OK || !(ts[k] >= t0 && ts[k] <= t1))
                continue;
            if (!have) {
                ref = pe[k];
                have = 1;
            }
            const rot_quat *a = &pe[k].q, *b = &ref.q;
            FZ_REQUIRE((a->x == b->x && a->y == b->y && a->z == b->z && a->w == b->w) ||
                       (a->x == -b->x && a->y == -b->y && a->z == -b->z && a->w == -b->w));
            FZ_REQUIRE(pe[k].t.x == ref.t.x && pe[k].t.y == ref.t.y && pe[k].t.z == ref.t.z);
            if (need_v & 1)
                FZ_REQUIRE(ve[k].x == 0 && ve[k].y == 0 && ve[k].z == 0);
            if (need_v & 2)
                FZ_REQUIRE(we[k].x == 0 && we[k].y == 0 && we[k].z == 0);
        }
    }

    /* eval_n over the same run: all times are checked first, nothing is
     * written on error; on success each rotation is eval's to 4 eps per
     * component (the rounding of rot_curve_eval_n), and the pose the same
     * motion (translation to a loose relative bound: not bit-exact by
     * contract, but any real disagreement is far larger). */
    rot_pose pn[MAXE];
    rot_vec3 vn[MAXE], wn[MAXE];
    memset(pn, 0xa5, sizeof pn);
    memset(vn, 0xa5, sizeof vn);
    memset(wn, 0xa5, sizeof wn);
    rot_pose pn0[MAXE];
    rot_vec3 vn0[MAXE];
    memcpy(pn0, pn, sizeof pn);
    memcpy(vn0, vn, sizeof vn);
    st = rot_pose_curve_eval_n(c, ts, m, m ? pn : NULL, (need_v & 1) ? vn : NULL,
                               (need_v & 2) ? wn : NULL);
    if (first_err != ROT_OK) {
        FZ_REQUIRE(st != ROT_OK);
        int seen = 0; /* the status of one of the times eval refused */
        for (size_t k = 0; k < m; k++)
            seen |= se[k] == st;
        FZ_REQUIRE(seen);
        FZ_REQUIRE(memcmp(pn, pn0, sizeof pn) == 0 && memcmp(vn, vn0, sizeof vn) == 0 &&
                   memcmp(wn, vn0, sizeof wn) == 0);
    } else {
        FZ_REQUIRE(st == ROT_OK);
        const double qtol = 4 * DBL_EPSILON;
        for (size_t k = 0; k < m; k++) {
            FZ_REQUIRE(fz_unit(&pn[k].q));
            FZ_REQUIRE(fabs(pn[k].q.x - pe[k].q.x) <= qtol && fabs(pn[k].q.y - pe[k].q.y) <= qtol &&
                       fabs(pn[k].q.z - pe[k].q.z) <= qtol && fabs(pn[k].q.w - pe[k].q.w) <= qtol);
            if (sane && ts[k] >= t0 && ts[k] <= t1) {
                double tt = 1e-9 * (1 + scale + fz_vmax(&pe[k].t));
                FZ_REQUIRE(fabs(pn[k].t.x - pe[k].t.x) <= tt && fabs(pn[k].t.y - pe[k].t.y) <= tt &&
                           fabs(pn[k].t.z - pe[k].t.z) <= tt);
                if (need_v & 1)
                    FZ_REQUIRE(fz_finite(&vn[k].x, 3));
                if (need_v & 2)
                    FZ_REQUIRE(fz_finite(&wn[k].x, 3));
            }
        }
    }
    /* arbitrary times: errors allowed, crashes not */
    rot_pose p;
    rot_vec3 v, w;
    (void)rot_pose_curve_eval(c, fz_double(f), &p, &v, &w);
    rot_pose_curve_free(c);
}

/* ---- smoothing: batch against stream -------------------------------------- */

/* One pass of the stream over in[0..n-1]: outputs into out[] (count *got),
 * whether a sample was refused (ROT_EDOM with *n_out untouched), and the
 * first window error (status, info->index). */
typedef struct stream_result {
    size_t got;
    int refused;
    rot_status err;
    size_t err_index;
    rot_status statuses[MAXN + 1];
} stream_result;

static void stream_pass(rot_pose_smoother *s, const rot_pose *in, size_t n, rot_pose *out,
                        stream_result *r)
{
    memset(r, 0, sizeof *r);
    r->err = ROT_OK;
    for (size_t i = 0; i < n; i++) {
        size_t k = 777;
        rot_smooth_info info = {999, -1};
        rot_pose o;
        memset(&o, 0x5a, sizeof o);
        rot_pose o0 = o;
        rot_status st = rot_pose_smoother_push(s, &in[i], &o, &k, &info);
        r->statuses[i] = st;
        if (st == ROT_OK) {
            FZ_REQUIRE(k <= 1);
            if (k) {
                FZ_REQUIRE(r->got < MAXN);
                out[r->got++] = o;
            } else {
                FZ_REQUIRE(memcmp(&o, &o0, sizeof o) == 0);
            }
            continue;
        }
        FZ_REQUIRE(memcmp(&o, &o0, sizeof o) == 0);
        if (k == 777) { /* the sample was refused: nothing changed */
            FZ_REQUIRE(st == ROT_EDOM);
            FZ_REQUIRE(info.index == 999 && info.max_iterations == -1);
            r->refused = 1;
            continue;
        }
        FZ_REQUIRE(k == 0);
        FZ_REQUIRE(st == ROT_EDOM || st == ROT_EDEGENERATE || st == ROT_ENOCONV);
        if (r->err == ROT_OK) {
            r->err = st;
            r->err_index = info.index;
        }
    }
    size_t k = 777;
    rot_smooth_info info = {999, -1};
    FZ_REQUIRE(r->got + MAXW / 2 <= MAXN + MAXW);
    rot_status st = rot_pose_smoother_flush(s, out + r->got, &k, &info);
    r->statuses[n] = st;
    FZ_REQUIRE(k != 777 && k <= MAXW / 2);
    r->got += k;
    if (st != ROT_OK) {
        FZ_REQUIRE(st == ROT_EDOM || st == ROT_EDEGENERATE || st == ROT_ENOCONV);
        if (r->err == ROT_OK) {
            r->err = st;
            r->err_index = info.index;
        }
    }
}

static void fuzz_smooth(fz *f)
{
    int method = fz_byte(f) % (ROT_SMOOTH_METHOD_COUNT + 1); /* COUNT is a bad method */
    size_t n = fz_byte(f) % MAXN;
    size_t width = fz_byte(f) % (MAXW + 1); /* includes 0 and even widths */
    uint8_t o = fz_byte(f);
    int use_weights = o & 1, has_body = o & 2, use_opt = o & 4, junk = o & 8, alias = o & 16;
    double w[MAXW + 1];
    for (size_t i = 0; i < width; i++)
        w[i] = (o & 32) ? fz_value(f) : (double)fz_byte(f) / 16.0; /* raw, or sane (zeros too) */
    rot_vec3 body = {0, 0, 0};
    if (has_body)
        body = fz_vec3(f);
    rot_smooth_options opt;
    FZ_REQUIRE(rot_smooth_options_init(&opt, ROT_SMOOTH_OPTIONS_VERSION) == ROT_OK);
    if (use_opt) {
        uint8_t b = fz_byte(f);
        opt.max_iterations = b % 8; /* 0 is invalid; small caps reach ROT_ENOCONV */
        if (b & 8)
            opt.tolerance = fz_value(f);
    }
    rot_pose in[MAXN], copy[MAXN], out[MAXN], buf[MAXN], out2[MAXN + MAXW], out3[MAXN + MAXW];
    memset(in, 0, sizeof in);
    fz_poses(f, in, n);
    memcpy(copy, in, sizeof in);
    memset(out, 0x5a, sizeof out);
    memcpy(buf, out, sizeof out);
    rot_smooth_info info = {999, -1};
    const double *wp = use_weights ? w : NULL;
    const rot_vec3 *bp = has_body ? &body : NULL;
    const rot_smooth_options *op = use_opt ? &opt : NULL;
    rot_status st = rot_pose_smooth((rot_smooth_method)method, in, n, wp, width, bp, op, out, &info);
    FZ_REQUIRE(memcmp(copy, in, sizeof in) == 0);
    double scale = has_body ? fz_vmax(&body) : 0;
    for (size_t i = 0; i < n; i++)
        scale = fmax(scale, fz_vmax(&in[i].t));
    if (st == ROT_OK) {
        FZ_REQUIRE(info.index == n);
        for (size_t i = 0; i < n; i++) {
            FZ_REQUIRE(fz_unit(&out[i].q));
            if (scale < SANE)
                FZ_REQUIRE(fz_finite(&out[i].t.x, 3));
        }
    } else {
        FZ_REQUIRE(memcmp(out, buf, sizeof out) == 0); /* nothing written */
    }
    if (alias && n > 0) { /* out may alias in: the same status and bits */
        memcpy(buf, in, sizeof in);
        rot_status st2 = rot_pose_smooth((rot_smooth_method)method, buf, n, wp, width, bp, op, buf, NULL);
        FZ_REQUIRE(st2 == st);
        FZ_REQUIRE(memcmp(buf, st == ROT_OK ? out : in, n * sizeof buf[0]) == 0);
    }

    rot_pose_smoother *s = (rot_pose_smoother *)f;
    rot_status sc = rot_pose_smoother_create((rot_smooth_method)method, wp, width, op, bp, &s);
    if (sc != ROT_OK) {
        FZ_REQUIRE(s == (rot_pose_smoother *)f);
        FZ_REQUIRE(st != ROT_OK); /* what create refuses, the batch refuses */
        return;
    }
    if (junk) { /* a sequence started and abandoned: reset forgets it */
        size_t k;
        for (size_t i = 0; i < n && i < 5; i++)
            (void)rot_pose_smoother_push(s, &in[n - 1 - i], &out2[0], &k, NULL);
        rot_pose_smoother_reset(s);
    }
    stream_result r1, r2;
    stream_pass(s, in, n, out2, &r1);
    stream_pass(s, in, n, out3, &r2); /* flush reset the smoother: the same again */
    FZ_REQUIRE(r1.got == r2.got && r1.refused == r2.refused && r1.err == r2.err &&
               r1.err_index == r2.err_index);
    FZ_REQUIRE(memcmp(r1.statuses, r2.statuses, (n + 1) * sizeof r1.statuses[0]) == 0);
    FZ_REQUIRE(r1.got == 0 || memcmp(out2, out3, r1.got * sizeof out2[0]) == 0);
    rot_pose_smoother_free(s);
    if (n == 0) {
        FZ_REQUIRE(st == ROT_EINVAL && r1.got == 0);
        return;
    }
    if (r1.refused) {
        /* a sample the stream refuses (bad quaternion or translation, or a
         * body-point position that overflows) the batch refuses too */
        FZ_REQUIRE(st != ROT_OK);
        return;
    }
    /* every sample taken: the same status, the same failing window, and on
     * success the same bits */
    FZ_REQUIRE(st == r1.err);
    if (st == ROT_OK) {
        FZ_REQUIRE(r1.got == n);
        FZ_REQUIRE(memcmp(out, out2, n * sizeof out[0]) == 0);
    } else {
        FZ_REQUIRE(info.index == r1.err_index);
    }
}

/* ---- mean ----------------------------------------------------------------- */

static void fuzz_mean(fz *f)
{
    int method = fz_byte(f) % (ROT_MEAN_METHOD_COUNT + 1); /* COUNT is a bad method */
    size_t n = fz_byte(f) % 40;
    uint8_t o = fz_byte(f);
    int use_weights = o & 1, has_body = o & 2, use_opt = o & 4;
    rot_vec3 body = {0, 0, 0};
    if (has_body)
        body = fz_vec3(f);
    rot_mean_options opt;
    FZ_REQUIRE(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION) == ROT_OK);
    rot_quat init = {0, 0, 0, 1};
    if (use_opt) {
        uint8_t b = fz_byte(f);
        opt.max_iterations = (b & 7) ? (int)(b & 7) : 1000;
        if (b & 8)
            opt.tolerance = fz_value(f);
        if (b & 16) {
            init.x = fz_value(f);
            init.y = fz_value(f);
            init.z = fz_value(f);
            init.w = fz_value(f);
            opt.initial = &init;
        }
    }
    rot_pose p[40], copy[40];
    double w[40];
    memset(p, 0, sizeof p);
    fz_poses(f, p, n);
    for (size_t i = 0; i < n; i++)
        w[i] = (o & 8) ? fz_value(f) : (double)fz_byte(f) / 16.0;
    memcpy(copy, p, sizeof p);
    const double *wp = use_weights ? w : NULL;
    const rot_vec3 *bp = has_body ? &body : NULL;
    const rot_mean_options *op = use_opt ? &opt : NULL;
    double scale = has_body ? fz_vmax(&body) : 0;
    for (size_t i = 0; i < n; i++)
        scale = fmax(scale, fz_vmax(&p[i].t));
    rot_pose out;
    memset(&out, 0x5a, sizeof out);
    rot_pose out0 = out;
    rot_status st = rot_pose_mean((rot_mean_method)method, p, wp, n, bp, op, &out, NULL);
    FZ_REQUIRE(memcmp(copy, p, sizeof p) == 0);
    if (st == ROT_OK || st == ROT_ENOCONV) {
        FZ_REQUIRE(fz_unit(&out.q));
        if (scale < SANE)
            FZ_REQUIRE(fz_finite(&out.t.x, 3));
    } else {
        FZ_REQUIRE(memcmp(&out, &out0, sizeof out) == 0);
    }
    if (st != ROT_OK || n == 0)
        return;
    /* flip one sample's sign: the same pose, so the same mean */
    size_t k = fz_byte(f) % n;
    p[k].q.x = -p[k].q.x;
    p[k].q.y = -p[k].q.y;
    p[k].q.z = -p[k].q.z;
    p[k].q.w = -p[k].q.w;
    rot_pose out2;
    rot_status st2 = rot_pose_mean((rot_mean_method)method, p, wp, n, bp, op, &out2, NULL);
    /* MEDIAN is only unique (so sign-invariant) when every sample of
     * non-zero weight lies within pi/2 of it (see rotkit.h). */
    int unique = 1;
    if (method == ROT_MEAN_MEDIAN)
        for (size_t i = 0; i < n; i++) {
            if ((!wp || w[i] > 0) && rot_quat_distance(&out.q, &p[i].q) >= 1.5707963)
                unique = 0;
        }
    if (st2 != ROT_OK || !unique)
        return;
    double d = rot_quat_distance(&out.q, &out2.q);
    FZ_REQUIRE(d < 1e-6);
    /* the positions' mean is the same bits (R(-q) = R(q)); the translation
     * differs by R(q') c - R(q'') c at most */
    double bmax = has_body ? fz_vmax(&body) : 0;
    double tt = 2 * d * 1.7320508075688772 * bmax + 1e-12 * (1 + fz_vmax(&out.t) + bmax);
    FZ_REQUIRE(fabs(out.t.x - out2.t.x) <= tt && fabs(out.t.y - out2.t.y) <= tt &&
               fabs(out.t.z - out2.t.z) <= tt);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f = {data, size};
    switch (fz_byte(&f) % 3) {
    case 0:
        fuzz_curve(&f);
        break;
    case 1:
        fuzz_smooth(&f);
        break;
    case 2:
        fuzz_mean(&f);
        break;
    }
    return 0;
}
