/* contract_util.h -- shared machinery of the bad-input contract tests
 * (tests/test_contract_*.c: README.md, section "Bad input: the contract",
 * one test per row; one file per module of include/rotkit.h). The tests
 * check, for every public function, what it does with NULL pointers,
 * n = 0, NaN/Inf in each position of its input, zero and non-unit quaternions,
 * non-rotation matrices, unsorted/duplicate/NaN times, zero or negative
 * weights, even or zero widths, and sizes whose byte count overflows size_t.
 *
 * What every test checks, besides the documented status:
 *   - outputs are untouched on error: they are pre-filled with the byte
 *     pattern 0xA5 and compared with memcmp;
 *   - caller input arrays are never modified (compared with a copy after the
 *     call, on success too);
 *   - huge counts (SIZE_MAX / sizeof(element) + 1, SIZE_MAX / 2, SIZE_MAX)
 *     passed with a small valid array are refused with ROT_EINVAL without
 *     reading past the array and without allocating. These calls run in a
 *     forked child (so a crash fails one test instead of ending the suite,
 *     which runs with CK_FORK=no), with the array placed right before a
 *     PROT_NONE guard page: any read past the array is a SIGSEGV in the
 *     plain build and an ASan report in the sanitizer build, and an attempt
 *     to allocate the byte count fails (ROT_ENOMEM, or ASan's
 *     allocation-size-too-big abort), which is not ROT_EINVAL either.
 *
 * Reference values are not needed here: where a test compares results it
 * compares the library with itself on an equivalent input that the contract
 * says must give the same answer (a scaled quaternion, a shuffled time
 * list), or with a closed form.

 *
 * Every helper here is static inline (each test file uses a different
 * subset). Include this header first: it sets _GNU_SOURCE. */
#ifndef ROTKIT_CONTRACT_UTIL_H
#define ROTKIT_CONTRACT_UTIL_H

/* strsignal, MAP_ANONYMOUS: include this header first. */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE 1
#endif
#include "testutil.h"

#include <float.h>
#include <signal.h>
#include <stdint.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define T_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define T_ASAN 1
#endif
#ifdef T_ASAN
#include <sanitizer/lsan_interface.h>
#endif

#define D_NAN ((double)NAN)
#define D_INF ((double)INFINITY)
#define D_SUB 4.9406564584124654e-324 /* the smallest subnormal */

/* The values put in each position of an input in turn. */
static const double BAD[3] = {D_NAN, D_INF, -D_INF};

/* ---- sentinels and copies ------------------------------------------------- */

#define SENT 0xA5

static inline void sent(void *p, size_t n)
{
    memset(p, SENT, n);
}

static inline int is_sent(const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; i++)
        if (c[i] != SENT)
            return 0;
    return 1;
}

#define SENT_OK(x) is_sent(&(x), sizeof(x))

static inline rot_quat Q(double x, double y, double z, double w)
{
    rot_quat q = {x, y, z, w};
    return q;
}

static inline rot_vec3 V(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

static inline rot_quat rz(double a)
{
    return Q(0.0, 0.0, sin(0.5 * a), cos(0.5 * a));
}

static inline rot_quat rx(double a)
{
    return Q(sin(0.5 * a), 0.0, 0.0, cos(0.5 * a));
}

/* Component i of a quaternion / vector / matrix, as an lvalue. */
static inline double *qc(rot_quat *q, int i)
{
    return i == 0 ? &q->x : i == 1 ? &q->y : i == 2 ? &q->z : &q->w;
}

static inline double *vc(rot_vec3 *v, int i)
{
    return i == 0 ? &v->x : i == 1 ? &v->y : &v->z;
}

static inline int all_nan_q(rot_quat q)
{
    return isnan(q.x) && isnan(q.y) && isnan(q.z) && isnan(q.w);
}

static inline int all_nan_v(rot_vec3 v)
{
    return isnan(v.x) && isnan(v.y) && isnan(v.z);
}

static inline int all_nan_m(const rot_mat3 *m)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            if (!isnan(m->m[r][c]))
                return 0;
    return 1;
}

static inline int any_nonfinite_q(rot_quat q)
{
    return !isfinite(q.x) || !isfinite(q.y) || !isfinite(q.z) || !isfinite(q.w);
}

static inline int any_nonfinite_v(rot_vec3 v)
{
    return !isfinite(v.x) || !isfinite(v.y) || !isfinite(v.z);
}

static inline int finite_q(rot_quat q)
{
    return isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w);
}

static inline int finite_v(rot_vec3 v)
{
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

static inline int unit_q(rot_quat q)
{
    return finite_q(q) && fabs(rot_quat_norm(&q) - 1.0) < 1e-12;
}

static inline rot_mat3 rot_of(rot_quat q)
{
    rot_mat3 m;
    rot_quat_to_mat3(&q, &m);
    return m;
}

/* q scaled up by 2^1074, exactly: the value a subnormal-scaled input really
 * holds (its low bits are lost when it is formed), at a normal scale. */
static inline rot_quat q_up(rot_quat q)
{
    return Q(ldexp(q.x, 1074), ldexp(q.y, 1074), ldexp(q.z, 1074), ldexp(q.w, 1074));
}

/* The quaternion whose normalisation a scaled input must reproduce: the
 * unit original u for normal scales, the exact value held otherwise. */
static inline rot_quat q_ref(rot_quat scaled, rot_quat u, double scale)
{
    return fabs(scale) < 1e-300 ? q_up(scaled) : u;
}

/* ---- guard pages and isolated calls --------------------------------------- */

typedef struct guarded {
    void *base;
    size_t len;
} guarded;

/* bytes of zeroed memory that end exactly at a PROT_NONE page. */
static inline void *guard_tail(size_t bytes, guarded *g)
{
    size_t pg = (size_t)sysconf(_SC_PAGESIZE);
    size_t data = (bytes + pg - 1) / pg;
    if (data == 0)
        data = 1;
    g->len = (data + 1) * pg;
    g->base = mmap(NULL, g->len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (g->base == MAP_FAILED)
        return NULL;
    if (mprotect((char *)g->base + data * pg, pg, PROT_NONE) != 0)
        return NULL;
    return (char *)g->base + data * pg - bytes;
}

/* Run fn(n) in a child process; the child exits 0 iff fn returns 1. Returns
 * a description of what happened (NULL when the child passed). */
typedef int (*child_fn)(size_t n);

static inline const char *in_child(child_fn fn, size_t n)
{
    static char child_msg[256];

    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0)
        return "fork failed";
    if (pid == 0) {
        alarm(30);
        int ok = fn(n);
#ifdef T_ASAN
        /* Under ASan, also no allocation left behind by the refused call. */
        if (__lsan_do_recoverable_leak_check() != 0)
            _exit(2);
#endif
        _exit(ok ? 0 : 1);
    }
    int st = 0;
    if (waitpid(pid, &st, 0) != pid)
        return "waitpid failed";
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0)
        return NULL;
    if (WIFSIGNALED(st))
        snprintf(child_msg, sizeof child_msg, "n = %zu: child killed by signal %d (%s)", n,
                 WTERMSIG(st), strsignal(WTERMSIG(st)));
    else
        snprintf(child_msg, sizeof child_msg,
                 "n = %zu: child exited with %d (1 = wrong status or output touched, "
                 "or an ASan report: see stderr; 2 = memory leaked)",
                 n, WEXITSTATUS(st));
    return child_msg;
}

/* The huge counts for arrays of elements of `size` bytes. */
static inline size_t huge_n(int i, size_t size)
{
    return i == 0 ? SIZE_MAX / size + 1 : i == 1 ? SIZE_MAX / 2 : SIZE_MAX;
}

#define CHECK_HUGE(fn, size)                                                              \
    do {                                                                                  \
        for (int hi_ = 0; hi_ < 3; hi_++) {                                               \
            const char *m_ = in_child(fn, huge_n(hi_, size));                             \
            ck_assert_msg(m_ == NULL, "%s: %s", #fn, m_ ? m_ : "");                       \
        }                                                                                 \
    } while (0)

/* Three valid unit quaternions / times at the end of guarded memory. */
typedef struct small_in {
    guarded gq, gt, gw, go, gp;
    rot_quat *q;
    double *t;
    double *w;
    rot_quat *out;
    rot_pose *pose;
} small_in;

static inline int small_alloc(small_in *s)
{
    memset(s, 0, sizeof *s);
    s->q = guard_tail(3 * sizeof(rot_quat), &s->gq);
    s->t = guard_tail(3 * sizeof(double), &s->gt);
    s->w = guard_tail(3 * sizeof(double), &s->gw);
    s->out = guard_tail(3 * sizeof(rot_quat), &s->go);
    s->pose = guard_tail(3 * sizeof(rot_pose), &s->gp);
    if (!s->q || !s->t || !s->w || !s->out || !s->pose)
        return 0;
    for (int i = 0; i < 3; i++) {
        s->q[i] = rz(0.1 * i);
        s->t[i] = (double)i;
        s->w[i] = 1.0;
        s->pose[i].q = rz(0.1 * i);
        s->pose[i].t = V((double)i, 0.0, 0.0);
    }
    sent(s->out, 3 * sizeof(rot_quat));
    return 1;
}

/* ---- what the modules share ----------------------------------------------- */

/* The curve kinds (test_contract_curve.c, and the pose curves of
 * test_contract_se3.c). */
#define NK 5
/* The kinds built from keys alone (the first five also as pose curves);
 * N_KINDS with STEP (issue 12); HERMITE and GLTF_CUBICSPLINE have their
 * own creators and contract tests. */
#define N_KINDS 6
static const rot_curve_kind KINDS[N_KINDS] = {ROT_CURVE_SLERP,  ROT_CURVE_BEZIER,
                                              ROT_CURVE_SQUAD,  ROT_CURVE_SPLINE,
                                              ROT_CURVE_SPLINE_RECURSIVE, ROT_CURVE_STEP};

/* The mean methods (test_contract_mean.c, and rot_pose_mean). */
static const rot_mean_method MEANS[4] = {ROT_MEAN_KARCHER, ROT_MEAN_QUAT, ROT_MEAN_SVD,
                                         ROT_MEAN_MEDIAN};
#define NM 4

/* The smoothing methods and the sample count (test_contract_smooth.c, and
 * rot_pose_smooth). */
#define NS 7
static const rot_smooth_method SMOOTHS[3] = {ROT_SMOOTH_QUAT, ROT_SMOOTH_SVD,
                                             ROT_SMOOTH_KARCHER};

/* Odd widths whose weight array's byte count overflows. */
static inline size_t odd_huge(size_t n)
{
    return n % 2 ? n : n + 1;
}

#endif
