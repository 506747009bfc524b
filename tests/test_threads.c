/*
 * test_threads.c -- curves, smoothing and means from several threads at once
 * on shared read-only inputs give results bit-identical to a single-threaded
 * run (no global state, no static buffers), and leave the inputs untouched.
 *
 * One TCase per behaviour: curves, smoothing and means each on their own
 * (threads_curves, threads_smooth, threads_mean), and all three in every
 * thread at once (threads_identical). Runs clean under
 * -fsanitize=thread with CK_FORK=no.
 */
#include <pthread.h>

#include "testutil.h"
#include "testutil_case.h"

#define N_KEYS 400
#define N_EVAL 2000
#define N_SMOOTH 1500
#define N_THREADS 4
#define N_REPEAT 3

typedef struct shared_input {
    double times[N_KEYS];
    rot_quat keys[N_KEYS];
    double eval_t[N_EVAL];
    rot_quat noisy[N_SMOOTH];
    double kernel[21];
} shared_input;

typedef struct results {
    rot_quat curve_q[5][N_EVAL];
    rot_vec3 curve_w[5][N_EVAL];
    rot_quat smooth_q[3][N_SMOOTH];
    rot_quat mean_q[4];
    rot_status status;
} results;

static shared_input g_in; /* written once before the threads start */

/* What compute() runs. */
enum { DO_CURVES = 1, DO_SMOOTH = 2, DO_MEAN = 4, DO_ALL = 7 };

static rot_status compute(const shared_input *in, results *r, int what)
{
    rot_status st;
    for (int k = 0; k < 5 && (what & DO_CURVES); k++) {
        rot_curve *c = NULL;
        int nk = k == ROT_CURVE_SPLINE_RECURSIVE ? 5 : N_KEYS; /* recursion: few keys */
        st = rot_curve_create((rot_curve_kind)k, in->times, in->keys, (size_t)nk, &c);
        if (st != ROT_OK)
            return st;
        st = rot_curve_eval_n(c, in->eval_t, N_EVAL, r->curve_q[k], r->curve_w[k], NULL);
        rot_curve_free(c);
        if (st != ROT_OK)
            return st;
    }
    for (int m = 0; m < 3 && (what & DO_SMOOTH); m++) {
        st = rot_smooth((rot_smooth_method)m, in->noisy, N_SMOOTH, in->kernel, 21, r->smooth_q[m]);
        if (st != ROT_OK)
            return st;
    }
    for (int m = 0; m < 4 && (what & DO_MEAN); m++) {
        st = rot_mean((rot_mean_method)m, in->noisy, NULL, 200, &r->mean_q[m]);
        if (st != ROT_OK)
            return st;
    }
    return ROT_OK;
}

typedef struct job { results *r; int what; } job;

static void *worker(void *arg)
{
    job *j = arg;
    results *r = j->r;
    for (int rep = 0; rep < N_REPEAT && r->status == ROT_OK; rep++)
        r->status = compute(&g_in, r, j->what);
    return NULL;
}

/* The shared inputs, made before any thread starts. */
static void make_inputs(void)
{
    t_rng rng = {99};
    rot_quat q = {0, 0, 0, 1};
    for (int i = 0; i < N_KEYS; i++) {
        g_in.times[i] = i == 0 ? 0.0 : g_in.times[i - 1] + 0.05 + 0.1 * t_rng_uniform(&rng);
        rot_vec3 step = {0.3 * t_rng_normal(&rng), 0.3 * t_rng_normal(&rng), 0.3 * t_rng_normal(&rng)};
        rot_quat d;
        rot_quat_from_rotvec(&step, &d);
        rot_quat_mul(&q, &d, &q);
        g_in.keys[i] = q;
    }
    for (int i = 0; i < N_EVAL; i++)
        g_in.eval_t[i] = g_in.times[N_KEYS - 1] * (double)i / (N_EVAL - 1);
    rot_quat base = {0, 0, 0, 1};
    for (int i = 0; i < N_SMOOTH; i++) {
        rot_vec3 drift = {0.002 * i, 0.001 * i, 0.0}, noise = {0.01 * t_rng_normal(&rng),
                                                              0.01 * t_rng_normal(&rng),
                                                              0.01 * t_rng_normal(&rng)};
        rot_quat a, b;
        rot_quat_from_rotvec(&drift, &a);
        rot_quat_from_rotvec(&noise, &b);
        rot_quat_mul(&a, &b, &g_in.noisy[i]);
        rot_quat_mul(&base, &g_in.noisy[i], &g_in.noisy[i]);
    }
    ck_assert_int_eq(rot_smooth_kernel_gaussian(21, 3.0, g_in.kernel), ROT_OK);
}

/* Run `what` single-threaded for the reference, then in N_THREADS threads
 * at once (each N_REPEAT times); every thread's results must equal the
 * reference byte for byte and the shared inputs must be unchanged. */
static void run_threads(int what)
{
    make_inputs();
    shared_input *copy = malloc(sizeof *copy);
    ck_assert_ptr_nonnull(copy);
    memcpy(copy, &g_in, sizeof *copy);

    results *ref = calloc(1, sizeof *ref);
    ck_assert_ptr_nonnull(ref);
    ck_assert_int_eq(compute(&g_in, ref, what), ROT_OK);

    results *r = calloc(N_THREADS, sizeof *r);
    ck_assert_ptr_nonnull(r);
    pthread_t th[N_THREADS];
    job jobs[N_THREADS];
    for (int i = 0; i < N_THREADS; i++) {
        jobs[i].r = &r[i];
        jobs[i].what = what;
        ck_assert_int_eq(pthread_create(&th[i], NULL, worker, &jobs[i]), 0);
    }
    for (int i = 0; i < N_THREADS; i++)
        ck_assert_int_eq(pthread_join(th[i], NULL), 0);
    for (int i = 0; i < N_THREADS; i++) {
        ck_assert_int_eq(r[i].status, ROT_OK);
        /* bit-identical: compare the bytes (no tolerance) */
        ck_assert_msg(memcmp(r[i].curve_q, ref->curve_q, sizeof ref->curve_q) == 0,
                      "thread %d: curve rotations differ", i);
        ck_assert_msg(memcmp(r[i].curve_w, ref->curve_w, sizeof ref->curve_w) == 0,
                      "thread %d: curve rates differ", i);
        ck_assert_msg(memcmp(r[i].smooth_q, ref->smooth_q, sizeof ref->smooth_q) == 0,
                      "thread %d: smoothing differs", i);
        ck_assert_msg(memcmp(r[i].mean_q, ref->mean_q, sizeof ref->mean_q) == 0,
                      "thread %d: means differ", i);
    }
    ck_assert_msg(memcmp(copy, &g_in, sizeof *copy) == 0, "shared inputs were modified");
    free(copy);
    free(ref);
    free(r);
}

START_TEST(threads_curves)
{
    run_threads(DO_CURVES);
}
END_TEST

START_TEST(threads_smooth)
{
    run_threads(DO_SMOOTH);
}
END_TEST

START_TEST(threads_mean)
{
    run_threads(DO_MEAN);
}
END_TEST

START_TEST(threads_identical)
{
    run_threads(DO_ALL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("threads");
    ADD_CASE_T(s, threads_curves, 300);
    ADD_CASE_T(s, threads_smooth, 300);
    ADD_CASE_T(s, threads_mean, 300);
    ADD_CASE_T(s, threads_identical, 300);
    return t_run_suite(s);
}
