/*
 * test_scale.c -- curves, smoothing and means over 10^7 elements complete,
 * in the memory the header documents; the streaming smoother in O(width).
 *
 * Each operation runs in a child process, once at n = 10^6 and once at
 * n = 10^7. The child's peak resident set (getrusage RUSAGE_CHILDREN,
 * ru_maxrss) minus that of an empty child, divided by n, must stay within
 * the operation's budget in bytes per element, derived from
 * include/rotkit.h: the input arrays (allocated inside the child: 32 B per
 * quaternion, 8 B per time), the outputs (32 B per smoothed quaternion;
 * the curves are evaluated into their key array), the curve's storage (72
 * B per key for SLERP, 120 for BEZIER/SQUAD and the splines) and its
 * construction work area (24, 72 and 72 B per key: it is freed before
 * rot_curve_create returns, so it adds to the storage at the peak), plus a
 * 10% margin. The means and rot_smooth (width 21: its ring is on the stack)
 * document no O(n) working memory, so their budget is the inputs and
 * outputs + 10%: an O(n) buffer of a single quaternion per element would
 * fail them.
 *
 * The streaming smoother (rot_smoother_create / push / flush: O(width)
 * memory, no allocation in push) is run over 10^6 and over 10^7 samples
 * generated on the fly (no input array); the peak RSS of the two runs must
 * differ by less than 1 MiB.
 *
 * Quadratic steps would show as time (this is not a timed test: ctest's
 * timeout is the only clock) and deep recursion as a crash at 10^7.
 *
 * Set ROTKIT_SCALE_MAX=6 to run only the 10^6 size (the sanitizer build
 * does, its shadow memory makes 10^7 too heavy); the streaming smoother
 * then compares 10^5 with 10^6 samples. Under a sanitizer the peak RSS
 * includes shadow memory and quarantine, so the bytes-per-element budgets
 * are printed but not asserted there (the streaming bound still is).
 */
#define _POSIX_C_SOURCE 200809L
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"
#include "testutil_case.h"

typedef int (*scale_fn)(size_t n);

/* A smooth random walk (rotations that a smoother or a curve sees in
 * practice), sampled at unit spacing. */
static rot_quat *make_walk(size_t n, double step)
{
    rot_quat *q = malloc(n * sizeof *q);
    if (!q)
        return NULL;
    t_rng r = {11};
    rot_quat cur = {0, 0, 0, 1};
    for (size_t i = 0; i < n; i++) {
        rot_vec3 d = {step * t_rng_normal(&r), step * t_rng_normal(&r), step * t_rng_normal(&r)};
        rot_quat e;
        rot_quat_from_rotvec(&d, &e);
        rot_quat_mul(&cur, &e, &cur);
        q[i] = cur;
    }
    return q;
}

static double *make_times(size_t n)
{
    double *t = malloc(n * sizeof *t);
    if (t)
        for (size_t i = 0; i < n; i++)
            t[i] = (double)i;
    return t;
}

static int curve_case(size_t n, rot_curve_kind kind)
{
    rot_quat *q = make_walk(n, 0.05);
    double *t = make_times(n);
    if (!q || !t)
        return 1;
    rot_curve *c = NULL;
    if (rot_curve_create(kind, t, q, n, &c) != ROT_OK)
        return 2;
    /* evaluate at the midpoints, reusing the key array as output */
    for (size_t i = 0; i + 1 < n; i++)
        t[i] += 0.5;
    if (rot_curve_eval_n(c, t, n - 1, q, NULL, NULL) != ROT_OK)
        return 3;
    rot_curve_free(c);
    free(q);
    free(t);
    return 0;
}

static int curve_slerp(size_t n) { return curve_case(n, ROT_CURVE_SLERP); }
static int curve_squad(size_t n) { return curve_case(n, ROT_CURVE_SQUAD); }
static int curve_spline(size_t n) { return curve_case(n, ROT_CURVE_SPLINE); }

static int smooth_case(size_t n, rot_smooth_method m)
{
    rot_quat *q = make_walk(n, 0.01);
    rot_quat *out = malloc(n * sizeof *out);
    if (!q || !out)
        return 1;
    if (rot_smooth(m, q, n, NULL, 21, out) != ROT_OK)
        return 2;
    free(q);
    free(out);
    return 0;
}

static int smooth_quat(size_t n) { return smooth_case(n, ROT_SMOOTH_QUAT); }
static int smooth_svd(size_t n) { return smooth_case(n, ROT_SMOOTH_SVD); }
static int smooth_karcher(size_t n) { return smooth_case(n, ROT_SMOOTH_KARCHER); }

static int mean_case(size_t n, rot_mean_method m)
{
    /* a cloud of rotations within 0.3 rad of a centre: the mean is unique */
    rot_quat *q = malloc(n * sizeof *q);
    if (!q)
        return 1;
    t_rng r = {12};
    for (size_t i = 0; i < n; i++) {
        rot_vec3 d = {0.1 * t_rng_normal(&r), 0.1 * t_rng_normal(&r), 0.1 * t_rng_normal(&r)};
        rot_quat_from_rotvec(&d, &q[i]);
    }
    rot_quat out;
    rot_status st = rot_mean(m, q, NULL, n, &out);
    free(q);
    return st == ROT_OK ? 0 : 2;
}

static int mean_karcher(size_t n) { return mean_case(n, ROT_MEAN_KARCHER); }
static int mean_quat(size_t n) { return mean_case(n, ROT_MEAN_QUAT); }
static int mean_svd(size_t n) { return mean_case(n, ROT_MEAN_SVD); }
static int mean_median(size_t n) { return mean_case(n, ROT_MEAN_MEDIAN); }

/* The streaming smoother over n samples of a random walk made on the fly:
 * no array of n anything exists in the process. */
static int stream_case(size_t n, rot_smooth_method m)
{
    rot_smoother *sm = NULL;
    if (rot_smoother_create(m, NULL, 21, NULL, &sm) != ROT_OK)
        return 1;
    t_rng r = {13};
    rot_quat cur = {0, 0, 0, 1}, out, tail[10];
    size_t n_out = 0, total = 0;
    for (size_t i = 0; i < n; i++) {
        rot_vec3 d = {0.01 * t_rng_normal(&r), 0.01 * t_rng_normal(&r), 0.01 * t_rng_normal(&r)};
        rot_quat e;
        rot_quat_from_rotvec(&d, &e);
        rot_quat_mul(&cur, &e, &cur);
        if (rot_smoother_push(sm, &cur, &out, &n_out, NULL) != ROT_OK)
            return 2;
        total += n_out;
    }
    if (rot_smoother_flush(sm, tail, &n_out, NULL) != ROT_OK)
        return 3;
    total += n_out;
    rot_smoother_free(sm);
    return total == n ? 0 : 4; /* every sample smoothed exactly once */
}

static int stream_quat(size_t n) { return stream_case(n, ROT_SMOOTH_QUAT); }
static int stream_svd(size_t n) { return stream_case(n, ROT_SMOOTH_SVD); }
static int stream_karcher(size_t n) { return stream_case(n, ROT_SMOOTH_KARCHER); }

static int nothing(size_t n)
{
    (void)n;
    return 0;
}

/* Run fn(n) in a child; return its peak RSS in KiB, or -status on failure. */
static long run_child(scale_fn fn, size_t n)
{
    pid_t pid = fork();
    if (pid == 0)
        _exit(fn(n));
    if (pid < 0)
        return -100;
    int status = 0;
    if (waitpid(pid, &status, 0) != pid)
        return -101;
    if (!WIFEXITED(status))
        return -102;
    if (WEXITSTATUS(status) != 0)
        return -(long)WEXITSTATUS(status);
    /* RUSAGE_CHILDREN is the maximum over all waited-for children of this
     * process; measure() gives every case a fresh process to run it from. */
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    return ru.ru_maxrss;
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define T_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define T_SANITIZER 1
#endif

/* Documented bytes per element (include/rotkit.h), before the margin. */
#define B_QUAT 32.0 /* an input or output quaternion */
#define B_TIME 8.0  /* an input time */
#define MARGIN 1.10 /* budget = documented bytes x 1.10 */

typedef struct scale_case {
    const char *name;
    scale_fn fn;
    double doc; /* documented peak bytes per element */
    const char *why;
} scale_case;

static const scale_case cases[] = {
    {"curve SLERP", curve_slerp, B_QUAT + B_TIME + 72 + 24, "keys 32 + times 8 + storage 72 + work 24"},
    {"curve SQUAD", curve_squad, B_QUAT + B_TIME + 120 + 72, "keys 32 + times 8 + storage 120 + work 72"},
    {"curve SPLINE", curve_spline, B_QUAT + B_TIME + 120 + 72, "keys 32 + times 8 + storage 120 + work 72"},
    {"smooth QUAT w21", smooth_quat, 2 * B_QUAT, "in 32 + out 32 (ring on the stack)"},
    {"smooth SVD w21", smooth_svd, 2 * B_QUAT, "in 32 + out 32 (ring on the stack)"},
    {"smooth KARCHER w21", smooth_karcher, 2 * B_QUAT, "in 32 + out 32 (ring on the stack)"},
    {"mean KARCHER", mean_karcher, B_QUAT, "samples 32 (no O(n) work)"},
    {"mean QUAT", mean_quat, B_QUAT, "samples 32 (no O(n) work)"},
    {"mean SVD", mean_svd, B_QUAT, "samples 32 (no O(n) work)"},
    {"mean MEDIAN", mean_median, B_QUAT, "samples 32 (no O(n) work)"},
};

#define N_CASES_SCALE ((int)(sizeof cases / sizeof cases[0]))

static const scale_case streams[] = {
    {"smoother QUAT w21", stream_quat, 0, "O(width)"},
    {"smoother SVD w21", stream_svd, 0, "O(width)"},
    {"smoother KARCHER w21", stream_karcher, 0, "O(width)"},
};

#define N_STREAMS ((int)(sizeof streams / sizeof streams[0]))

/* Each case needs its own RUSAGE_CHILDREN maximum: run it from a fresh
 * intermediate process that forks the empty baseline child, then the
 * measured child. Returns the measured child's peak RSS minus the
 * baseline's in KiB (at least 0), or a negative failure code. */
static long measure(scale_fn fn, size_t n)
{
    int fd[2];
    if (pipe(fd) != 0)
        return -103;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        long base = run_child(nothing, 0);
        long rss = run_child(fn, n);
        long res[2] = {base, rss};
        ssize_t w = write(fd[1], res, sizeof res);
        _exit(w == (ssize_t)sizeof res ? 0 : 1);
    }
    close(fd[1]);
    long res[2] = {-104, -104};
    ssize_t r = read(fd[0], res, sizeof res);
    close(fd[0]);
    int status;
    waitpid(pid, &status, 0);
    if (r != (ssize_t)sizeof res)
        return -105;
    if (res[0] < 0)
        return res[0];
    if (res[1] < 0)
        return res[1];
    return res[1] - res[0] > 0 ? res[1] - res[0] : 0;
}

static int big_size(void)
{
    const char *mx = getenv("ROTKIT_SCALE_MAX");
    return !(mx && atoi(mx) < 7);
}

/* Bytes per element at n, asserted against the case's budget. */
static void check_budget(const scale_case *c, size_t n, const char *n_name)
{
    long kib = measure(c->fn, n);
    ck_assert_msg(kib >= 0, "%s at n = %s failed (%ld)", c->name, n_name, kib);
    double per = (double)kib * 1024.0 / (double)n, budget = c->doc * MARGIN;
    printf("scale: %-20s n=%s %9ld KiB  %6.1f B/element  (budget %6.1f = (%s) x %.2f)\n",
           c->name, n_name, kib, per, budget, c->why, MARGIN);
    fflush(stdout);
#ifndef T_SANITIZER
    ck_assert_msg(per <= budget, "%s at n = %s: %.1f bytes per element, budget %.1f (%s + 10%%)",
                  c->name, n_name, per, budget, c->why);
#endif
}

START_TEST(memory_per_element)
{
    const scale_case *c = &cases[_i];
    check_budget(c, 1000000, "1e6");
    if (!big_size()) {
        printf("scale: %-20s n=1e7 skipped (ROTKIT_SCALE_MAX)\n", c->name);
        return;
    }
    check_budget(c, 10000000, "1e7");
}
END_TEST

/* The streaming smoother's working memory does not grow with n. */
START_TEST(smoother_memory_constant)
{
    const scale_case *c = &streams[_i];
    int big = big_size();
    size_t n_small = big ? 1000000 : 100000, n_large = big ? 10000000 : 1000000;
    long small = measure(c->fn, n_small);
    ck_assert_msg(small >= 0, "%s over %zu samples failed (%ld)", c->name, n_small, small);
    long large = measure(c->fn, n_large);
    ck_assert_msg(large >= 0, "%s over %zu samples failed (%ld)", c->name, n_large, large);
    long diff = large - small;
    printf("scale: %-20s %zu samples %6ld KiB, %zu samples %6ld KiB: growth %ld KiB "
           "(%.4f B/sample; bound 1024 KiB)\n",
           c->name, n_small, small, n_large, large, diff,
           (double)diff * 1024.0 / (double)(n_large - n_small));
    fflush(stdout);
    ck_assert_msg(diff < 1024, "%s: peak RSS grew by %ld KiB from %zu to %zu samples (O(width) "
                  "memory promised)", c->name, diff, n_small, n_large);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scale");
    ADD_LOOP_CASE_T(s, memory_per_element, 0, N_CASES_SCALE, 1200);
    ADD_LOOP_CASE_T(s, smoother_memory_constant, 0, N_STREAMS, 1200);
    return t_run_suite(s);
}
