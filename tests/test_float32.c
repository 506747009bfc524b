/* test_float32.c -- float32 data: rot_slerp_n_f32 and rot_slerp's fast
 * path on float-precision unit inputs and for t outside [0, 1].
 *
 * References: an independent long-double transcription of
 * slerp(a, b; t) = a exp(t log(a^* b)) (shortest path) on the inputs
 * normalised in long double; the promised identity out = (float) of the
 * double result; sentinels for the bad-input contract. */
#include "testutil.h"
#include "testutil_case.h"

#include <float.h>
#include <stdint.h>

#define ROT_NAN ((double)NAN)

typedef struct lq {
    long double x, y, z, w;
} lq;

static lq lq_mul(lq a, lq b)
{
    lq r = {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y + a.y * b.w + a.z * b.x - a.x * b.z,
            a.w * b.z + a.z * b.w + a.x * b.y - a.y * b.x,
            a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
    return r;
}

static lq lq_unit(rot_quat q)
{
    lq r = {(long double)q.x, (long double)q.y, (long double)q.z, (long double)q.w};
    long double n = sqrtl(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w);
    r.x /= n;
    r.y /= n;
    r.z /= n;
    r.w /= n;
    return r;
}

/* a exp(t log(a^* b)) in long double, b flipped when a.b < 0 (ties at 0 keep
 * b, as rot_slerp). */
static rot_quat ref_slerp(rot_quat qa, rot_quat qb, double t)
{
    lq a = lq_unit(qa), b = lq_unit(qb);
    if (a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w < 0.0L) {
        b.x = -b.x;
        b.y = -b.y;
        b.z = -b.z;
        b.w = -b.w;
    }
    lq ac = {-a.x, -a.y, -a.z, a.w};
    lq d = lq_mul(ac, b);
    long double vn = sqrtl(d.x * d.x + d.y * d.y + d.z * d.z);
    long double half = atan2l(vn, d.w); /* half the angle */
    long double s = vn > 0.0L ? sinl((long double)t * half) / vn : (long double)t;
    lq e = {d.x * s, d.y * s, d.z * s, cosl((long double)t * half)};
    lq r = lq_mul(a, e);
    rot_quat o = {(double)r.x, (double)r.y, (double)r.z, (double)r.w};
    return o;
}

static void to_f(rot_quat q, float f[4])
{
    f[0] = (float)q.x;
    f[1] = (float)q.y;
    f[2] = (float)q.z;
    f[3] = (float)q.w;
}

static rot_quat from_f(const float f[4])
{
    rot_quat q = {(double)f[0], (double)f[1], (double)f[2], (double)f[3]};
    return q;
}

/* A pair at a random angle: about one in four close (down to 1e-7 rad),
 * the rest anywhere. */
static void rand_pair(t_rng *r, int i, rot_quat *a, rot_quat *b)
{
    *a = t_rng_quat(r);
    *b = t_rng_quat(r);
    if (i % 4 == 0) {
        rot_vec3 v = {t_rng_normal(r), t_rng_normal(r), t_rng_normal(r)};
        double s = pow(10.0, -7.0 * t_rng_uniform(r)) / t_vnorm(&v);
        v.x *= s;
        v.y *= s;
        v.z *= s;
        rot_quat e;
        rot_quat_from_rotvec(&v, &e);
        rot_quat_mul(a, &e, b);
    }
}

/* rot_slerp_n_f32 is the float rounding of rot_slerp on the widened inputs,
 * bit for bit; against the long-double reference each component is then
 * within half a float ulp of it (plus the double error). */
START_TEST(test_slerp_n_f32_rounding_of_double)
{
    t_rng r = {3201};
    enum { N = 4000 };
    static float a[4 * N], b[4 * N], t[N], out[4 * N];
    for (int i = 0; i < N; i++) {
        rot_quat qa, qb;
        rand_pair(&r, i, &qa, &qb);
        to_f(qa, a + 4 * i);
        to_f(qb, b + 4 * i);
        double tt = i % 3 == 0 ? -1.5 + 4.0 * t_rng_uniform(&r) : t_rng_uniform(&r);
        if (i % 97 == 0)
            tt = (double)(i % 2);
        t[i] = (float)tt;
    }
    ck_assert_int_eq(rot_slerp_n_f32(a, b, t, N, out), ROT_OK);
    double worst = 0.0;
    for (int i = 0; i < N; i++) {
        rot_quat qa = from_f(a + 4 * i), qb = from_f(b + 4 * i), o;
        rot_slerp(&qa, &qb, (double)t[i], &o);
        float e[4];
        to_f(o, e);
        ck_assert_msg(memcmp(e, out + 4 * i, sizeof e) == 0, "pair %d", i);
        rot_quat ref = ref_slerp(qa, qb, (double)t[i]);
        double tt = fabs((double)t[i]);
        const double *rp = &ref.x;
        for (int j = 0; j < 4; j++) {
            double ulpf = (double)nextafterf((float)fabs(rp[j]), (float)INFINITY) -
                          (double)(float)fabs(rp[j]);
            double err = fabs((double)out[4 * i + j] - rp[j]);
            double tol = 0.5 * ulpf * (1.0 + 1e-6) + 4.0 * (tt + 1.0) * DBL_EPSILON;
            worst = fmax(worst, err / ulpf);
            ck_assert_msg(err <= tol, "pair %d comp %d err %g (float ulp %g) t %g", i, j, err,
                          ulpf, (double)t[i]);
        }
    }
    /* in place (out aliasing a) */
    static float c[4 * N];
    memcpy(c, a, sizeof c);
    ck_assert_int_eq(rot_slerp_n_f32(c, b, t, N, c), ROT_OK);
    ck_assert(memcmp(c, out, sizeof c) == 0);
}
END_TEST

/* rot_slerp on float-precision unit inputs (widened to double): the
 * documented double accuracy against the reference on the normalised
 * inputs, unit output; the endpoints are the normalised inputs
 * (rot_quat_normalize), bit for bit. */
START_TEST(test_slerp_float_precision_inputs)
{
    t_rng r = {3202};
    for (int i = 0; i < 20000; i++) {
        rot_quat qa, qb, a, b, o;
        rand_pair(&r, i, &qa, &qb);
        float fa[4], fb[4];
        to_f(qa, fa);
        to_f(qb, fb);
        a = from_f(fa);
        b = from_f(fb);
        double t = i % 2 ? t_rng_uniform(&r) : -1.0 + 3.0 * t_rng_uniform(&r);
        rot_slerp(&a, &b, t, &o);
        rot_quat ref = ref_slerp(a, b, t);
        double tol = 4.0 * DBL_EPSILON * (t >= 0.0 && t <= 1.0 ? 1.0 : 1.0 + fabs(t));
        ck_assert_msg(t_quat_diff(&o, &ref) <= tol, "err %g at t %g", t_quat_diff(&o, &ref), t);
        ck_assert(fabs(rot_quat_norm(&o) - 1.0) <= 3.0 * DBL_EPSILON);
        if (i % 10 == 0) {
            rot_quat na, nb, nbs;
            rot_quat_normalize(&a, &na);
            rot_quat_normalize(&b, &nb);
            rot_slerp(&a, &b, 0.0, &o);
            ck_assert(memcmp(&o, &na, sizeof o) == 0);
            rot_slerp(&a, &b, 1.0, &o);
            nbs = rot_quat_dot(&na, &nb) < 0.0 ? (rot_quat){-nb.x, -nb.y, -nb.z, -nb.w} : nb;
            ck_assert(memcmp(&o, &nbs, sizeof o) == 0);
        }
    }
}
END_TEST

/* t outside [0, 1] on unit double inputs: the reference to (|t| + 1) x 4 eps
 * on both sides of the fast range's ends, continuity across them, and
 * a = b gives a exactly for every t. */
START_TEST(test_slerp_outside_unit_interval)
{
    t_rng r = {3203};
    double ends[4] = {-1.0, 2.0, 0.0, 1.0};
    for (int i = 0; i < 20000; i++) {
        rot_quat a, b, o, o2;
        rand_pair(&r, i, &a, &b);
        double t = -3.0 + 6.0 * t_rng_uniform(&r);
        if (i % 5 == 0) /* right at an end of the fast range or of [0, 1] */
            t = ends[i % 4] + (t_rng_uniform(&r) - 0.5) * 1e-12;
        rot_slerp(&a, &b, t, &o);
        rot_quat ref = ref_slerp(a, b, t);
        double tol = 4.0 * DBL_EPSILON * (1.0 + fabs(t));
        ck_assert_msg(t_quat_diff(&o, &ref) <= tol, "err %g at t %.17g", t_quat_diff(&o, &ref), t);
        ck_assert(fabs(rot_quat_norm(&o) - 1.0) <= 3.0 * DBL_EPSILON);
        if (i % 50 == 0) {
            for (int e = 0; e < 2; e++) { /* either side of -1 and of 2 */
                rot_slerp(&a, &b, ends[e], &o);
                rot_slerp(&a, &b, nextafter(ends[e], e ? (double)INFINITY : -(double)INFINITY), &o2);
                ck_assert(t_quat_diff(&o, &o2) <= 16.0 * DBL_EPSILON);
            }
        }
        rot_slerp(&a, &a, t, &o);
        ck_assert_msg(memcmp(&o, &a, sizeof o) == 0, "a = b at t %g", t);
        rot_quat na = {-a.x, -a.y, -a.z, -a.w};
        rot_slerp(&a, &na, t, &o);
        ck_assert(memcmp(&o, &a, sizeof o) == 0);
    }
}
END_TEST

START_TEST(test_slerp_n_f32_bad_input)
{
    float a[8] = {0, 0, 0, 1, 0, 0, 0.6f, 0.8f}, b[8] = {0.6f, 0, 0, 0.8f, 0, 0, 0, 1};
    float t[2] = {0.5f, 0.25f}, out[8], sent[8];
    memset(sent, 0x66, sizeof sent);
    memcpy(out, sent, sizeof out);
    ck_assert_int_eq(rot_slerp_n_f32(NULL, NULL, NULL, 0, NULL), ROT_OK);
    ck_assert_int_eq(rot_slerp_n_f32(NULL, b, t, 2, out), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n_f32(a, NULL, t, 2, out), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n_f32(a, b, NULL, 2, out), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n_f32(a, b, t, 2, NULL), ROT_EINVAL);
    /* an n whose byte count overflows: refused before anything is read */
    ck_assert_int_eq(rot_slerp_n_f32(a, b, t, SIZE_MAX / 16, out), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n_f32(a, b, t, SIZE_MAX, out), ROT_EINVAL);
    ck_assert(memcmp(out, sent, sizeof out) == 0);
    /* non-finite or zero values: NaN elements, the others computed */
    float an[8], tn[2] = {(float)NAN, 0.5f};
    memcpy(an, a, sizeof an);
    ck_assert_int_eq(rot_slerp_n_f32(an, b, tn, 2, out), ROT_OK);
    ck_assert(isnan(out[0]) && isnan(out[1]) && isnan(out[2]) && isnan(out[3]));
    ck_assert(!isnan(out[4]) && fabsf(out[4] * out[4] + out[5] * out[5] + out[6] * out[6] +
                                      out[7] * out[7] - 1.0f) < 4e-7f);
    an[1] = (float)INFINITY;
    ck_assert_int_eq(rot_slerp_n_f32(an, b, t, 1, out), ROT_OK);
    ck_assert(isnan(out[0]));
    memset(an, 0, 4 * sizeof(float));
    ck_assert_int_eq(rot_slerp_n_f32(an, b, t, 1, out), ROT_OK);
    ck_assert(isnan(out[3]));
}
END_TEST

/* rot_slerp_n_f32 over several blocks of mixed elements: exactly unit,
 * unit to float precision, far from unit (twice a unit, raw small
 * values), zero, NaN and Inf inputs, t inside, outside and far outside
 * [0, 1], at 0 and 1, NaN: each element is the float rounding of rot_slerp
 * on its widened inputs, bit for bit, whatever its neighbours are (the
 * batch normalises a block ahead and sends the others to rot_slerp's own
 * path), in place too (out = b). */
START_TEST(test_slerp_n_f32_mixed_blocks)
{
    t_rng r = {4711};
    enum { N = 203 };
    static float a[4 * N], b[4 * N], t[N], out[4 * N], c[4 * N];
    for (int i = 0; i < N; i++) {
        float *p[2] = {a + 4 * i, b + 4 * i};
        for (int s = 0; s < 2; s++) {
            rot_quat q = t_rng_quat(&r);
            int kind = (int)(t_rng_uniform(&r) * 9.0);
            double scale = kind == 3 ? 2.0 : kind == 4 ? 1e-3 : 1.0;
            to_f(q, p[s]);
            for (int j = 0; j < 4; j++)
                p[s][j] = (float)((double)p[s][j] * scale);
            if (kind == 5) { /* exactly unit (as given by the fast path) */
                p[s][0] = p[s][1] = p[s][2] = 0.0f;
                p[s][3] = s ? -1.0f : 1.0f;
                p[s][i % 3] = (i % 2) ? 0.0f : 1.0f;
                if (i % 2 == 0)
                    p[s][3] = 0.0f;
            } else if (kind == 6) {
                p[s][0] = p[s][1] = p[s][2] = p[s][3] = 0.0f;
            } else if (kind == 7) {
                p[s][1] = (i % 2) ? (float)NAN : (float)INFINITY;
            }
        }
        int tk = (int)(t_rng_uniform(&r) * 6.0);
        t[i] = tk == 0 ? (float)t_rng_uniform(&r)
             : tk == 1 ? (float)(-1.0 + 3.0 * t_rng_uniform(&r))
             : tk == 2 ? (float)(-50.0 + 100.0 * t_rng_uniform(&r))
             : tk == 3 ? (float)(i % 2)
             : tk == 4 ? (i % 7 == 0 ? (float)NAN : 0.25f)
             : 0.75f;
    }
    ck_assert_int_eq(rot_slerp_n_f32(a, b, t, N, out), ROT_OK);
    for (int i = 0; i < N; i++) {
        rot_quat qa = from_f(a + 4 * i), qb = from_f(b + 4 * i), o;
        rot_slerp(&qa, &qb, (double)t[i], &o);
        float e[4];
        to_f(o, e);
        ck_assert_msg(memcmp(e, out + 4 * i, sizeof e) == 0, "pair %d", i);
    }
    memcpy(c, b, sizeof c);
    ck_assert_int_eq(rot_slerp_n_f32(a, c, t, N, c), ROT_OK);
    ck_assert(memcmp(c, out, sizeof c) == 0);
}
END_TEST

static Suite *float32_suite(void)
{
    Suite *s = suite_create("float32");
    ADD_CASE(s, test_slerp_n_f32_rounding_of_double);
    ADD_CASE(s, test_slerp_float_precision_inputs);
    ADD_CASE(s, test_slerp_outside_unit_interval);
    ADD_CASE(s, test_slerp_n_f32_bad_input);
    ADD_CASE(s, test_slerp_n_f32_mixed_blocks);
    return s;
}

int main(void)
{
    return t_run_suite(float32_suite());
}
