/* test_smooth_karcher.c -- the KARCHER window kernel of the smoothers and
 * its batch loop (src/smooth_karcher.c): under every dispatch target, the
 * batch loop (rot_i_smooth_karcher_batch), rot_smooth_ex and the streaming
 * smoother give the same bits, statuses, failing index and iteration
 * counts, for widths 1 .. 129, box / binomial / Gaussian kernels and
 * kernels with zero weights, sequences shorter than the window, windows
 * on the fast path and windows that leave it (spreads beyond pi/8, steps
 * beyond the series, iteration caps), degenerate windows; and the result
 * is the Karcher mean: the weighted sum of the logs at the result,
 * computed here independently (2 atan2(|v|, w) v/|v| from libm), vanishes,
 * and it agrees with rot_mean_ex's KARCHER mean of the window. */
#include "testutil.h"

#include "internal.h"
#include "simd/dispatch.h"
#include "smooth_karcher.h"

#include "testutil_case.h"

#define NMAX 700

/* A smooth random walk (rate itself a random walk of about `rate` rad per
 * sample) with normal noise of rms angle `noise` and random signs. */
static void make_walk(t_rng *g, rot_quat *q, size_t n, double rate, double noise)
{
    rot_quat walk = {0, 0, 0, 1};
    rot_vec3 r = {rate, -0.7 * rate, 0.8 * rate};
    double sig = noise / sqrt(3.0);
    for (size_t k = 0; k < n; k++) {
        r.x = 0.98 * r.x + 0.3 * rate * t_rng_normal(g);
        r.y = 0.98 * r.y + 0.3 * rate * t_rng_normal(g);
        r.z = 0.98 * r.z + 0.3 * rate * t_rng_normal(g);
        rot_quat s, e;
        rot_quat_from_rotvec(&r, &s);
        rot_quat_mul(&walk, &s, &walk);
        rot_vec3 v = {sig * t_rng_normal(g), sig * t_rng_normal(g), sig * t_rng_normal(g)};
        rot_quat_from_rotvec(&v, &e);
        rot_quat_mul(&walk, &e, &q[k]);
        /* random signs and a scale off 1 (the samples are normalised) */
        double sc = (t_rng_uniform(g) < 0.5 ? -1.0 : 1.0) * (1.0 + 1e-9 * t_rng_normal(g));
        q[k].x *= sc;
        q[k].y *= sc;
        q[k].z *= sc;
        q[k].w *= sc;
    }
}

typedef struct run_result {
    rot_status st;
    size_t index;
    int max_iter;
    rot_quat out[NMAX];
} run_result;

static const rot_quat SENTINEL = {7.0, 7.0, 7.0, 7.0};

static void fill_sentinel(rot_quat *o, size_t n)
{
    for (size_t k = 0; k < n; k++)
        o[k] = SENTINEL;
}

static void run_batch(const rot_quat *in, size_t n, const double *w, size_t width,
                      const rot_smooth_options *opt, run_result *r)
{
    fill_sentinel(r->out, n);
    r->st = rot_i_smooth_karcher_batch(in, n, w, width, opt->tolerance, opt->max_iterations,
                                       r->out, &r->index, &r->max_iter);
}

static void run_ex(const rot_quat *in, size_t n, const double *w, size_t width,
                   const rot_smooth_options *opt, run_result *r)
{
    fill_sentinel(r->out, n);
    rot_smooth_info info = {0, 0};
    r->st = rot_smooth_ex(ROT_SMOOTH_KARCHER, in, n, w, width, opt, r->out, &info);
    r->index = info.index;
    r->max_iter = info.max_iterations;
}

/* the streaming smoother: push all, flush; stops at the first error */
static void run_stream(const rot_quat *in, size_t n, const double *w, size_t width,
                       const rot_smooth_options *opt, run_result *r)
{
    fill_sentinel(r->out, n);
    rot_smoother *s = NULL;
    ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_KARCHER, w, width, opt, &s), ROT_OK);
    size_t got = 0;
    rot_smooth_info info = {0, 0};
    r->st = ROT_OK;
    r->index = n;
    for (size_t k = 0; k < n; k++) {
        size_t c = 0;
        rot_status st = rot_smoother_push(s, &in[k], &r->out[got], &c, &info);
        if (st != ROT_OK) {
            r->st = st;
            r->index = info.index;
            break;
        }
        got += c;
    }
    if (r->st == ROT_OK) {
        size_t c = 0;
        rot_status st = rot_smoother_flush(s, &r->out[got], &c, &info);
        if (st != ROT_OK) {
            r->st = st;
            r->index = info.index;
        } else {
            got += c;
        }
    }
    r->max_iter = info.max_iterations;
    if (r->st == ROT_OK)
        ck_assert_uint_eq(got, n);
    rot_smoother_free(s);
}

static void assert_same(const run_result *a, const run_result *b, size_t n, const char *what)
{
    ck_assert_msg(a->st == b->st, "%s: status %d vs %d", what, a->st, b->st);
    ck_assert_msg(a->index == b->index, "%s: index %zu vs %zu", what, a->index, b->index);
    ck_assert_msg(a->max_iter == b->max_iter, "%s: iterations %d vs %d", what, a->max_iter,
                  b->max_iter);
    for (size_t k = 0; k < n; k++)
        ck_assert_msg(memcmp(&a->out[k], &b->out[k], sizeof a->out[k]) == 0,
                      "%s: output %zu differs", what, k);
}

/* Outputs from the failing window on are untouched. */
static void assert_untouched_from(const run_result *r, size_t n)
{
    if (r->st == ROT_OK)
        return;
    for (size_t k = r->index; k < n; k++)
        ck_assert(memcmp(&r->out[k], &SENTINEL, sizeof SENTINEL) == 0);
}

static run_result ra, rb, rc;

/* batch == rot_smooth_ex == streaming under every available target */
static void check_all_paths(const rot_quat *in, size_t n, const double *w, size_t width,
                            const rot_smooth_options *opt, const char *what)
{
    int ran = 0;
    run_result ref;
    for (int isa = 0; isa < ROT_I_ISA_COUNT; isa++) {
        if (!rot_i_isa_force((rot_i_isa_t)isa))
            continue;
        run_batch(in, n, w, width, opt, &ra);
        run_ex(in, n, w, width, opt, &rb);
        run_stream(in, n, w, width, opt, &rc);
        assert_same(&ra, &rb, n, what);
        assert_same(&ra, &rc, n, what);
        assert_untouched_from(&ra, n);
        if (ran++ == 0)
            ref = ra;
        else
            assert_same(&ra, &ref, n, what); /* the same bits on every target */
    }
    rot_i_isa_reset();
    ck_assert_int_ge(ran, 1);
}

static void kernel_of(int kind, size_t width, double *w)
{
    switch (kind) {
    case 0:
        break; /* box: NULL */
    case 1:
        ck_assert_int_eq(rot_smooth_kernel_binomial(width, w), ROT_OK);
        break;
    case 2:
        ck_assert_int_eq(rot_smooth_kernel_gaussian(width, 0.3 * (double)width + 0.5, w),
                         ROT_OK);
        break;
    default:
        /* binomial with every third weight zero (the centre kept) */
        ck_assert_int_eq(rot_smooth_kernel_binomial(width, w), ROT_OK);
        for (size_t j = 0; j < width; j++)
            if (j % 3 == 1 && j != width / 2)
                w[j] = 0.0;
        break;
    }
}

START_TEST(test_paths_agree_smooth_data)
{
    static const size_t widths[] = {1, 3, 5, 7, 9, 15, 21, 33, 129};
    static const size_t lens[] = {1, 2, 4, 11, 300, 661};
    rot_quat *in = malloc(NMAX * sizeof *in);
    double w[129];
    ck_assert_ptr_nonnull(in);
    t_rng g = {2024};
    rot_smooth_options opt = ROT_SMOOTH_OPTIONS_INIT;
    for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++) {
        size_t n = lens[li];
        make_walk(&g, in, n, 0.01, 0.5 * T_PI / 180.0);
        for (size_t wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
            for (int kind = 0; kind < 4; kind++) {
                kernel_of(kind, widths[wi], w);
                char what[96];
                snprintf(what, sizeof what, "n %zu width %zu kernel %d", n, widths[wi], kind);
                check_all_paths(in, n, kind ? w : NULL, widths[wi], &opt, what);
                /* up to width 33 the windows span < 0.5 rad (wider ones
                 * may fail the window rule, alike on every path) */
                if (widths[wi] <= 33)
                    ck_assert_msg(ra.st == ROT_OK, "%s: status %d", what, ra.st);
                if (n >= 11 && widths[wi] >= 3)
                    ck_assert_int_ge(ra.max_iter, 1);
            }
        }
    }
    free(in);
}
END_TEST

/* Spreads that leave the fast path in some windows (samples farther than
 * pi/8 from the centre, steps beyond the Exp series) and degenerate
 * windows (the window rule fires): the paths still agree, also on the
 * failing index and the untouched outputs. */
START_TEST(test_paths_agree_wide_spreads)
{
    static const double rates[] = {0.05, 0.12, 0.2, 0.35};
    static const double noises[] = {0.0, 0.05, 0.3};
    static const size_t widths[] = {3, 5, 9, 21};
    rot_quat *in = malloc(NMAX * sizeof *in);
    double w[21];
    ck_assert_ptr_nonnull(in);
    t_rng g = {77};
    rot_smooth_options opt = ROT_SMOOTH_OPTIONS_INIT;
    int failures = 0, oks = 0;
    for (size_t ri = 0; ri < 4; ri++)
        for (size_t ni = 0; ni < 3; ni++) {
            size_t n = 200;
            make_walk(&g, in, n, rates[ri], noises[ni]);
            for (size_t wi = 0; wi < 4; wi++)
                for (int kind = 0; kind < 4; kind++) {
                    kernel_of(kind, widths[wi], w);
                    char what[96];
                    snprintf(what, sizeof what, "rate %g noise %g width %zu kernel %d",
                             rates[ri], noises[ni], widths[wi], kind);
                    check_all_paths(in, n, kind ? w : NULL, widths[wi], &opt, what);
                    if (ra.st == ROT_OK)
                        oks++;
                    else
                        failures++;
                }
        }
    /* both outcomes were exercised */
    ck_assert_int_gt(oks, 0);
    ck_assert_int_gt(failures, 0);
    free(in);
}
END_TEST

/* Iteration caps (ROT_ENOCONV at the first window, out untouched from
 * there), a looser tolerance, and a zero-weight truncated window
 * (ROT_EDOM at k = 0). */
START_TEST(test_paths_agree_options_and_errors)
{
    rot_quat *in = malloc(NMAX * sizeof *in);
    ck_assert_ptr_nonnull(in);
    t_rng g = {5};
    size_t n = 120;
    make_walk(&g, in, n, 0.02, 0.02);
    rot_smooth_options opt = ROT_SMOOTH_OPTIONS_INIT;
    double w[9];
    ck_assert_int_eq(rot_smooth_kernel_binomial(9, w), ROT_OK);
    opt.max_iterations = 1;
    check_all_paths(in, n, w, 9, &opt, "max_iter 1");
    ck_assert_int_eq(ra.st, ROT_ENOCONV);
    ck_assert_uint_eq(ra.index, 0);
    ck_assert_int_eq(ra.max_iter, 1);
    opt.max_iterations = 2;
    check_all_paths(in, n, w, 9, &opt, "max_iter 2");
    opt.max_iterations = 1000;
    opt.tolerance = 1e-6;
    check_all_paths(in, n, w, 9, &opt, "tol 1e-6");
    ck_assert_int_eq(ra.st, ROT_OK);
    opt.tolerance = 1e-14;
    /* the last output's truncated window sees the weights 0 0 0 */
    double w0[5] = {0.0, 0.0, 0.0, 1.0, 1.0};
    check_all_paths(in, n, w0, 5, &opt, "zero-weight window");
    ck_assert_int_eq(ra.st, ROT_EDOM);
    ck_assert_uint_eq(ra.index, n - 1);
    /* a half turn within the window: degenerate */
    make_walk(&g, in, n, 0.001, 0.001);
    rot_quat flip = {1.0, 0.0, 0.0, 0.0};
    rot_quat_mul(&in[60], &flip, &in[60]);
    check_all_paths(in, n, NULL, 5, &opt, "half turn");
    ck_assert_int_eq(ra.st, ROT_EDEGENERATE);
    ck_assert_uint_eq(ra.index, 58);
    free(in);
}
END_TEST

/* Log of a unit quaternion by libm (independent of the library's rational
 * and series): 2 atan2(|v|, |w|) v/|v| with the sign of w. */
static rot_vec3 ref_log(rot_quat q)
{
    if (q.w < 0.0) {
        q.x = -q.x;
        q.y = -q.y;
        q.z = -q.z;
        q.w = -q.w;
    }
    double vn = sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
    double f = vn > 0.0 ? 2.0 * atan2(vn, q.w) / vn : 2.0;
    rot_vec3 r = {q.x * f, q.y * f, q.z * f};
    return r;
}

/* The result is the Karcher mean of its window: the gradient
 * sum w_j Log(r^* q_j) / W vanishes (to the tolerance and rounding), and it
 * agrees with rot_mean_ex KARCHER of the window. */
START_TEST(test_result_is_karcher_mean)
{
    rot_quat *in = malloc(NMAX * sizeof *in), *out = malloc(NMAX * sizeof *out);
    ck_assert_ptr_nonnull(in);
    ck_assert_ptr_nonnull(out);
    t_rng g = {99};
    static const double spreads[] = {0.0087, 0.05, 0.2};
    for (int si = 0; si < 3; si++) {
        size_t n = 400, width = 7, h = 3;
        make_walk(&g, in, n, 0.01, spreads[si]);
        double w[7];
        ck_assert_int_eq(rot_smooth_kernel_binomial(width, w), ROT_OK);
        size_t idx;
        int its;
        ck_assert_int_eq(
            rot_i_smooth_karcher_batch(in, n, w, width, 1e-14, 1000, out, &idx, &its), ROT_OK);
        double worst = 0.0, worst_mean = 0.0;
        for (size_t k = h; k + h < n; k++) {
            rot_quat oc = {-out[k].x, -out[k].y, -out[k].z, out[k].w};
            rot_vec3 gsum = {0, 0, 0};
            for (size_t j = 0; j < width; j++) {
                rot_quat u = in[k - h + j], p;
                double nu = sqrt(u.x * u.x + u.y * u.y + u.z * u.z + u.w * u.w);
                u.x /= nu;
                u.y /= nu;
                u.z /= nu;
                u.w /= nu;
                rot_quat_mul(&oc, &u, &p);
                rot_vec3 l = ref_log(p);
                gsum.x += w[j] * l.x;
                gsum.y += w[j] * l.y;
                gsum.z += w[j] * l.z;
            }
            double gn = t_vnorm(&gsum);
            worst = gn > worst ? gn : worst;
            rot_quat m;
            rot_mean_options mo = ROT_MEAN_OPTIONS_INIT;
            ck_assert_int_eq(rot_mean_ex(ROT_MEAN_KARCHER, &in[k - h], w, width, &mo, &m, NULL),
                             ROT_OK);
            double dm = t_quat_diff(&m, &out[k]);
            worst_mean = dm > worst_mean ? dm : worst_mean;
        }
        /* the stopping rule stops when its prediction of the distance
         * still to go is <= tol = 1e-14, a prediction from the observed
         * contraction ("about", rotkit.h): the general route (rot_mean's
         * kernel) leaves up to ~1e-13 on these windows too */
        ck_assert_msg(worst < 2e-13, "gradient %g (spread %g)",
                      worst, spreads[si]);
        ck_assert_msg(worst_mean < 4e-14, "vs rot_mean_ex %g (spread %g)", worst_mean,
                      spreads[si]);
    }
    free(in);
    free(out);
}
END_TEST

/* Widths beyond the batch loop's limit are refused, nothing written. */
START_TEST(test_batch_width_limit)
{
    rot_quat in[4] = {{0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}}, out[4];
    fill_sentinel(out, 4);
    size_t idx = 123;
    int its = -1;
    ck_assert_int_eq(rot_i_smooth_karcher_batch(in, 4, NULL, 2 * ROT_I_KW_BATCH_MAX_H + 3, 1e-14,
                                                1000, out, &idx, &its),
                     ROT_EINVAL);
    for (int k = 0; k < 4; k++)
        ck_assert(memcmp(&out[k], &SENTINEL, sizeof SENTINEL) == 0);
}
END_TEST

static Suite *smooth_karcher_suite(void)
{
    Suite *s = suite_create("smooth_karcher");
    ADD_CASE_T(s, test_paths_agree_smooth_data, 300);
    ADD_CASE_T(s, test_paths_agree_wide_spreads, 300);
    ADD_CASE(s, test_paths_agree_options_and_errors);
    ADD_CASE(s, test_result_is_karcher_mean);
    ADD_CASE(s, test_batch_width_limit);
    return s;
}

int main(void)
{
    return t_run_suite(smooth_karcher_suite());
}
