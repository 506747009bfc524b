/*
 * test_scale.c -- curves, smoothing and means over 10^7 elements complete,
 * in memory linear in n.
 *
 * Each operation runs in a child process, once at n = 10^6 and once at
 * n = 10^7; the child's peak resident set (getrusage RUSAGE_CHILDREN,
 * ru_maxrss) must grow at most about tenfold (we allow 12x, plus the
 * baseline of an empty child), and the operation must succeed. Input arrays
 * are allocated inside the child, so the figure is input + library working
 * memory. Quadratic steps would show as time (this is not a timed test:
 * ctest's timeout is the only clock) and deep recursion as a crash at 10^7.
 *
 * Set ROTKIT_SCALE_MAX=6 to run only the 10^6 size (the sanitizer build
 * does, its shadow memory makes 10^7 too heavy).
 */
#define _POSIX_C_SOURCE 200809L
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"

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

typedef struct scale_case { const char *name; scale_fn fn; } scale_case;

static const scale_case cases[] = {
    {"curve SLERP", curve_slerp},       {"curve SQUAD", curve_squad},
    {"curve SPLINE", curve_spline},     {"smooth QUAT w21", smooth_quat},
    {"smooth SVD w21", smooth_svd},     {"smooth KARCHER w21", smooth_karcher},
    {"mean KARCHER", mean_karcher},     {"mean QUAT", mean_quat},
    {"mean SVD", mean_svd},             {"mean MEDIAN", mean_median},
};

/* Each case needs its own RUSAGE_CHILDREN maximum: run it from a fresh
 * intermediate process that forks the measured child. */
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
    if (res[1] < 0)
        return res[1];
    return res[1] - res[0] > 0 ? res[1] - res[0] : 1;
}

START_TEST(memory_linear)
{
    const char *mx = getenv("ROTKIT_SCALE_MAX");
    int big = !(mx && atoi(mx) < 7);
    const scale_case *c = &cases[_i];
    long small = measure(c->fn, 1000000);
    ck_assert_msg(small > 0, "%s at n = 10^6 failed (%ld)", c->name, small);
    if (!big) {
        printf("scale: %-20s n=1e6 %8ld KiB (10^7 skipped)\n", c->name, small);
        return;
    }
    long large = measure(c->fn, 10000000);
    ck_assert_msg(large > 0, "%s at n = 10^7 failed (%ld)", c->name, large);
    double ratio = (double)large / (double)small;
    printf("scale: %-20s n=1e6 %8ld KiB, n=1e7 %9ld KiB, ratio %.2f\n", c->name, small, large,
           ratio);
    fflush(stdout);
    ck_assert_msg(ratio <= 12.0, "%s: memory grew %.1fx for 10x the elements", c->name, ratio);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scale");
    TCase *tc = tcase_create("linear-memory");
    tcase_set_timeout(tc, 1200);
    tcase_add_loop_test(tc, memory_linear, 0, (int)(sizeof cases / sizeof cases[0]));
    suite_add_tcase(s, tc);
    return t_run_suite(s);
}
