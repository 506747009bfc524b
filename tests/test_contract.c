/* test_contract.c -- the written contract (README.md, section "Bad input:
 * the contract"), one test per row: for every public function, what it does with NULL pointers, n = 0,
 * NaN/Inf in each position of its input, zero and non-unit quaternions,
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
 * Every row tests what the header documents. A test that fails because the
 * library does not do what its header says is marked FINDING: it states the
 * documented behaviour and stays as it is until the library is fixed. */
#define _GNU_SOURCE 1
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

static void sent(void *p, size_t n)
{
    memset(p, SENT, n);
}

static int is_sent(const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; i++)
        if (c[i] != SENT)
            return 0;
    return 1;
}

#define SENT_OK(x) is_sent(&(x), sizeof(x))

static rot_quat Q(double x, double y, double z, double w)
{
    rot_quat q = {x, y, z, w};
    return q;
}

static rot_vec3 V(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

static rot_quat rz(double a)
{
    return Q(0.0, 0.0, sin(0.5 * a), cos(0.5 * a));
}

static rot_quat rx(double a)
{
    return Q(sin(0.5 * a), 0.0, 0.0, cos(0.5 * a));
}

/* Component i of a quaternion / vector / matrix, as an lvalue. */
static double *qc(rot_quat *q, int i)
{
    return i == 0 ? &q->x : i == 1 ? &q->y : i == 2 ? &q->z : &q->w;
}

static double *vc(rot_vec3 *v, int i)
{
    return i == 0 ? &v->x : i == 1 ? &v->y : &v->z;
}

static int all_nan_q(rot_quat q)
{
    return isnan(q.x) && isnan(q.y) && isnan(q.z) && isnan(q.w);
}

static int all_nan_v(rot_vec3 v)
{
    return isnan(v.x) && isnan(v.y) && isnan(v.z);
}

static int all_nan_m(const rot_mat3 *m)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            if (!isnan(m->m[r][c]))
                return 0;
    return 1;
}

static int any_nonfinite_q(rot_quat q)
{
    return !isfinite(q.x) || !isfinite(q.y) || !isfinite(q.z) || !isfinite(q.w);
}

static int any_nonfinite_v(rot_vec3 v)
{
    return !isfinite(v.x) || !isfinite(v.y) || !isfinite(v.z);
}

static int finite_q(rot_quat q)
{
    return isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w);
}

static int finite_v(rot_vec3 v)
{
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

static int unit_q(rot_quat q)
{
    return finite_q(q) && fabs(rot_quat_norm(&q) - 1.0) < 1e-12;
}

static rot_mat3 rot_of(rot_quat q)
{
    rot_mat3 m;
    rot_quat_to_mat3(&q, &m);
    return m;
}

/* q scaled up by 2^1074, exactly: the value a subnormal-scaled input really
 * holds (its low bits are lost when it is formed), at a normal scale. */
static rot_quat q_up(rot_quat q)
{
    return Q(ldexp(q.x, 1074), ldexp(q.y, 1074), ldexp(q.z, 1074), ldexp(q.w, 1074));
}

/* The quaternion whose normalisation a scaled input must reproduce: the
 * unit original u for normal scales, the exact value held otherwise. */
static rot_quat q_ref(rot_quat scaled, rot_quat u, double scale)
{
    return fabs(scale) < 1e-300 ? q_up(scaled) : u;
}

/* ---- guard pages and isolated calls --------------------------------------- */

typedef struct guarded {
    void *base;
    size_t len;
} guarded;

/* bytes of zeroed memory that end exactly at a PROT_NONE page. */
static void *guard_tail(size_t bytes, guarded *g)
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

static char child_msg[256];

static const char *in_child(child_fn fn, size_t n)
{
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
static size_t huge_n(int i, size_t size)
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

static int small_alloc(small_in *s)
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

/* ======================================================================
 * Status strings and version
 * ==================================================================== */

START_TEST(test_strerror_version)
{
    const rot_status all[] = {ROT_OK,      ROT_EINVAL,      ROT_EDOM,  ROT_ENOMEM,
                              ROT_ENOCONV, ROT_EDEGENERATE, ROT_ERANGE};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
        const char *s = rot_strerror(all[i]);
        ck_assert_ptr_nonnull(s);
        ck_assert_str_ne(s, "unknown status");
        for (size_t j = 0; j < i; j++)
            ck_assert_str_ne(s, rot_strerror(all[j])); /* each its own text */
    }
    ck_assert_str_eq(rot_strerror((rot_status)7), "unknown status");
    ck_assert_str_eq(rot_strerror((rot_status)-1000), "unknown status");
    ck_assert_int_eq(rot_version(), ROT_VERSION_NUMBER);
    char buf[64];
    snprintf(buf, sizeof buf, "%d.%d.%d", ROT_VERSION_MAJOR, ROT_VERSION_MINOR,
             ROT_VERSION_PATCH);
    ck_assert_str_eq(rot_version_string(), buf);
}
END_TEST

/* ======================================================================
 * Core: functions that cannot fail (void / double)
 * ==================================================================== */

/* rot_quat_rotate, rot_quat_to_rotvec, rot_quat_distance, rot_quat_to_mat3,
 * rot_quat_norm with zero and non-finite quaternions. */
START_TEST(test_core_void_bad_quat)
{
    rot_vec3 v = V(1.0, 2.0, 3.0), o;
    rot_quat z = Q(0, 0, 0, 0), zn = Q(-0.0, -0.0, -0.0, -0.0), one = rz(0.3);
    rot_mat3 m;
    /* Zero q (both signs of zero). */
    rot_quat zeros[2] = {z, zn};
    for (int k = 0; k < 2; k++) {
        rot_quat_rotate(&zeros[k], &v, &o);
        ck_assert_msg(all_nan_v(o), "rotate by zero q must be all NaN");
        ck_assert(isnan(rot_quat_distance(&zeros[k], &one)));
        ck_assert(isnan(rot_quat_distance(&one, &zeros[k])));
        ck_assert(rot_quat_norm(&zeros[k]) == 0.0);
        /* header: a zero q gives phi = 0 */
        rot_quat_to_rotvec(&zeros[k], &o);
        ck_assert(o.x == 0.0 && o.y == 0.0 && o.z == 0.0);
        /* header: a zero q gives an all-NaN matrix */
        rot_quat_to_mat3(&zeros[k], &m);
        ck_assert(all_nan_m(&m));
    }
    /* NaN / Inf in each component. */
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 4; i++) {
            rot_quat q = one;
            *qc(&q, i) = BAD[b];
            rot_quat qcopy = q;
            rot_quat_rotate(&q, &v, &o);
            ck_assert_msg(all_nan_v(o), "rotate: comp %d bad %d", i, b);
            rot_quat_to_rotvec(&q, &o);
            ck_assert_msg(all_nan_v(o), "to_rotvec: comp %d bad %d", i, b);
            ck_assert(isnan(rot_quat_distance(&q, &one)));
            ck_assert(isnan(rot_quat_distance(&one, &q)));
            /* header: a NaN gives NaN, otherwise an Inf gives +Inf */
            double nn = rot_quat_norm(&q);
            ck_assert(b == 0 ? isnan(nn) : nn == D_INF);
            rot_quat_to_mat3(&q, &m);
            ck_assert_msg(all_nan_m(&m), "to_mat3: comp %d bad %d", i, b);
            ck_assert(memcmp(&q, &qcopy, sizeof q) == 0);
        }
    }
    /* A NaN together with an Inf: NaN. */
    rot_quat qni = Q(D_NAN, D_INF, 0.0, 1.0);
    ck_assert(isnan(rot_quat_norm(&qni)));
}
END_TEST

/* Non-unit, huge, tiny and subnormal quaternions are normalised first. */
START_TEST(test_core_void_nonunit)
{
    const double scales[] = {3.0, 1e-200, 1e200, 1e-310, 0x1p-1074 * 0x1p50};
    rot_quat u = Q(0.2, -0.4, 0.1, 0.8);
    rot_vec3 v = V(1.0, -2.0, 0.5), r0, r1, p0, p1;
    for (size_t s = 0; s < sizeof scales / sizeof scales[0]; s++) {
        rot_quat q = Q(u.x * scales[s], u.y * scales[s], u.z * scales[s], u.w * scales[s]);
        rot_quat n0, r = q_ref(q, u, scales[s]);
        ck_assert_int_eq(rot_quat_normalize(&r, &n0), ROT_OK);
        rot_quat_rotate(&n0, &v, &r0);
        rot_quat_to_rotvec(&n0, &p0);
        rot_mat3 m0 = rot_of(n0), m1;
        rot_quat_rotate(&q, &v, &r1);
        ck_assert_msg(t_vec_diff(&r0, &r1) < 1e-13, "rotate scale %g", scales[s]);
        rot_quat_to_rotvec(&q, &p1);
        ck_assert_msg(t_vec_diff(&p0, &p1) < 1e-13, "to_rotvec scale %g", scales[s]);
        rot_quat_to_mat3(&q, &m1);
        ck_assert_msg(t_mat_diff(&m0, &m1) < 1e-13, "to_mat3 scale %g", scales[s]);
        ck_assert_msg(rot_quat_distance(&q, &n0) < 1e-7, "distance scale %g", scales[s]);
    }
    /* A subnormal single component: the rotation by pi about that axis. */
    rot_quat sub = Q(D_SUB, 0.0, 0.0, 0.0);
    rot_quat_rotate(&sub, &v, &r1);
    rot_vec3 want = V(1.0, 2.0, -0.5);
    ck_assert(t_vec_diff(&r1, &want) < 1e-15);
}
END_TEST

/* rot_quat_from_rotvec, rot_so3_exp, the four Jacobians and the
 * coefficients with NaN/Inf: all-NaN outputs (header). */
START_TEST(test_core_void_bad_rotvec)
{
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 3; i++) {
            rot_vec3 p = V(0.1, 0.2, 0.3);
            *vc(&p, i) = BAD[b];
            rot_vec3 pcopy = p;
            rot_quat q;
            rot_mat3 m;
            rot_quat_from_rotvec(&p, &q);
            ck_assert_msg(all_nan_q(q), "from_rotvec comp %d bad %d", i, b);
            rot_so3_exp(&p, &m);
            ck_assert_msg(all_nan_m(&m), "so3_exp comp %d bad %d", i, b);
            void (*jac[4])(const rot_vec3 *, rot_mat3 *) = {
                rot_so3_jacobian_left, rot_so3_jacobian_right, rot_so3_jacobian_left_inverse,
                rot_so3_jacobian_right_inverse};
            for (int j = 0; j < 4; j++) {
                jac[j](&p, &m);
                ck_assert_msg(all_nan_m(&m), "jacobian %d comp %d bad %d", j, i, b);
            }
            ck_assert(memcmp(&p, &pcopy, sizeof p) == 0);
        }
        ck_assert(isnan(rot_so3_coef_a(BAD[b])));
        ck_assert(isnan(rot_so3_coef_b(BAD[b])));
        ck_assert(isnan(rot_so3_coef_c(BAD[b])));
        ck_assert(isnan(rot_so3_coef_d(BAD[b])));
    }
    /* -0.0 and subnormal arguments: the values at 0. */
    const double zs[] = {-0.0, D_SUB, -D_SUB};
    for (int k = 0; k < 3; k++) {
        ck_assert(rot_so3_coef_a(zs[k]) == 1.0);
        ck_assert(rot_so3_coef_b(zs[k]) == 0.5);
        ck_assert(fabs(rot_so3_coef_c(zs[k]) - 1.0 / 6.0) <= DBL_EPSILON / 6.0);
        ck_assert(fabs(rot_so3_coef_d(zs[k]) - 1.0 / 12.0) <= DBL_EPSILON / 12.0);
        rot_vec3 p = V(zs[k], -0.0, zs[k]);
        rot_quat q;
        rot_quat_from_rotvec(&p, &q);
        ck_assert(finite_q(q) && q.w == 1.0);
        rot_mat3 m;
        rot_so3_exp(&p, &m);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                ck_assert(r == c ? m.m[r][c] == 1.0 : fabs(m.m[r][c]) <= 2.0 * D_SUB);
    }
}
END_TEST

/* The remaining void functions: no status, IEEE propagation (a NaN/Inf
 * input component gives a non-finite output somewhere); inputs unchanged. */
START_TEST(test_core_void_propagation)
{
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 4; i++) {
            rot_quat a = rz(0.3), c = rx(0.2), o;
            *qc(&a, i) = BAD[b];
            rot_quat ac = a;
            rot_quat_mul(&a, &c, &o);
            ck_assert(any_nonfinite_q(o));
            rot_quat_mul(&c, &a, &o);
            ck_assert(any_nonfinite_q(o));
            rot_quat_conj(&a, &o);
            ck_assert(!isfinite(*qc(&o, i)));
            ck_assert(!isfinite(rot_quat_dot(&a, &c)));
            ck_assert(memcmp(&a, &ac, sizeof a) == 0);
        }
        for (int k = 0; k < 9; k++) {
            rot_mat3 m = rot_of(rz(0.4)), r = rot_of(rx(0.1)), o;
            m.m[k / 3][k % 3] = BAD[b];
            rot_mat3 mc = m;
            rot_mat3_mul(&m, &r, &o);
            ck_assert(!isfinite(o.m[k / 3][0]) || !isfinite(o.m[k / 3][1]) ||
                      !isfinite(o.m[k / 3][2]));
            rot_mat3_transpose(&m, &o);
            ck_assert(!isfinite(o.m[k % 3][k / 3]));
            ck_assert(!isfinite(rot_mat3_det(&m)));
            rot_vec3 v = V(1, 1, 1), ov;
            rot_mat3_apply(&m, &v, &ov);
            ck_assert(!isfinite(*vc(&ov, k / 3)));
            ck_assert(memcmp(&m, &mc, sizeof m) == 0);
        }
        for (int i = 0; i < 3; i++) {
            rot_vec3 p = V(0.1, 0.2, 0.3);
            *vc(&p, i) = BAD[b];
            rot_mat3 o;
            rot_so3_hat(&p, &o);
            rot_vec3 back;
            rot_so3_vee(&o, &back);
            ck_assert(!isfinite(*vc(&back, i)));
        }
    }
}
END_TEST


/* NULL pointers never crash (header, top): every void function returns
 * without writing anything when any of its pointers is NULL, every double
 * one returns NaN; the getters return 0 (DECOUPLED) and write nothing. Each
 * pointer is made NULL in turn, the others valid, the output pre-filled. */
#define NULL_OUT(call, out)                                                            \
    do {                                                                              \
        sent(&(out), sizeof(out));                                                    \
        call;                                                                         \
        ck_assert_msg(SENT_OK(out), "%s wrote its output", #call);                    \
    } while (0)

START_TEST(test_null_void_double)
{
    rot_quat q = rz(0.3), q2 = rx(0.2), oq;
    rot_vec3 v = V(0.1, 0.2, 0.3), ov;
    rot_mat3 m = rot_of(q), om;
    rot_pose p = {q, V(1, 2, 3)}, p2 = {q2, V(0, 1, 0)}, op;
    rot_mat4 om4;
    double t0, t1;
    const rot_quat q0 = q;
    const rot_vec3 v0 = v;
    const rot_mat3 m0 = m;
    const rot_pose p0 = p;
    /* quaternions */
    rot_quat_identity(NULL);
    NULL_OUT(rot_quat_mul(NULL, &q2, &oq), oq);
    NULL_OUT(rot_quat_mul(&q, NULL, &oq), oq);
    rot_quat_mul(&q, &q2, NULL);
    NULL_OUT(rot_quat_conj(NULL, &oq), oq);
    rot_quat_conj(&q, NULL);
    NULL_OUT(rot_quat_rotate(NULL, &v, &ov), ov);
    NULL_OUT(rot_quat_rotate(&q, NULL, &ov), ov);
    rot_quat_rotate(&q, &v, NULL);
    NULL_OUT(rot_quat_from_rotvec(NULL, &oq), oq);
    rot_quat_from_rotvec(&v, NULL);
    NULL_OUT(rot_quat_to_rotvec(NULL, &ov), ov);
    rot_quat_to_rotvec(&q, NULL);
    NULL_OUT(rot_quat_to_mat3(NULL, &om), om);
    rot_quat_to_mat3(&q, NULL);
    ck_assert(isnan(rot_quat_dot(NULL, &q2)) && isnan(rot_quat_dot(&q, NULL)));
    ck_assert(isnan(rot_quat_norm(NULL)));
    ck_assert(isnan(rot_quat_distance(NULL, &q2)) && isnan(rot_quat_distance(&q, NULL)));
    /* matrices, SO(3) */
    rot_mat3_identity(NULL);
    NULL_OUT(rot_mat3_mul(NULL, &m, &om), om);
    NULL_OUT(rot_mat3_mul(&m, NULL, &om), om);
    rot_mat3_mul(&m, &m, NULL);
    NULL_OUT(rot_mat3_transpose(NULL, &om), om);
    rot_mat3_transpose(&m, NULL);
    NULL_OUT(rot_mat3_apply(NULL, &v, &ov), ov);
    NULL_OUT(rot_mat3_apply(&m, NULL, &ov), ov);
    rot_mat3_apply(&m, &v, NULL);
    ck_assert(isnan(rot_mat3_det(NULL)));
    NULL_OUT(rot_so3_hat(NULL, &om), om);
    rot_so3_hat(&v, NULL);
    NULL_OUT(rot_so3_vee(NULL, &ov), ov);
    rot_so3_vee(&m, NULL);
    NULL_OUT(rot_so3_exp(NULL, &om), om);
    rot_so3_exp(&v, NULL);
    void (*jac[4])(const rot_vec3 *, rot_mat3 *) = {rot_so3_jacobian_left,
                                                    rot_so3_jacobian_right,
                                                    rot_so3_jacobian_left_inverse,
                                                    rot_so3_jacobian_right_inverse};
    for (int j = 0; j < 4; j++) {
        NULL_OUT(jac[j](NULL, &om), om);
        jac[j](&v, NULL);
    }
    /* rot_slerp, rot_slerp_no_flip: test_slerp_null (in a child process) */
    /* curves, means, smoothing: init / free / reset / getters */
    ck_assert_int_eq(rot_curve_options_init(NULL, ROT_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    rot_curve_free(NULL);
    ck_assert_int_eq(rot_curve_get_kind(NULL), 0);
    ck_assert_uint_eq(rot_curve_key_count(NULL), 0);
    ck_assert_uint_eq(rot_curve_memory(NULL), 0);
    sent(&t0, sizeof t0);
    sent(&t1, sizeof t1);
    rot_curve_domain(NULL, &t0, &t1);
    rot_curve_domain(NULL, NULL, NULL);
    ck_assert(SENT_OK(t0) && SENT_OK(t1));
    rot_mean_options_init(NULL);
    rot_smooth_options_init(NULL);
    rot_smoother_free(NULL);
    rot_smoother_reset(NULL);
    /* SE(3) */
    rot_pose_identity(NULL);
    NULL_OUT(rot_pose_compose(NULL, &p2, &op), op);
    NULL_OUT(rot_pose_compose(&p, NULL, &op), op);
    rot_pose_compose(&p, &p2, NULL);
    NULL_OUT(rot_pose_inverse(NULL, &op), op);
    rot_pose_inverse(&p, NULL);
    NULL_OUT(rot_pose_apply(NULL, &v, &ov), ov);
    NULL_OUT(rot_pose_apply(&p, NULL, &ov), ov);
    rot_pose_apply(&p, &v, NULL);
    NULL_OUT(rot_pose_to_mat4(NULL, &om4), om4);
    rot_pose_to_mat4(&p, NULL);
    ck_assert_int_eq(rot_pose_curve_options_init(NULL, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    rot_pose_curve_free(NULL);
    ck_assert_int_eq(rot_pose_curve_get_mode(NULL), ROT_POSE_DECOUPLED);
    ck_assert_uint_eq(rot_pose_curve_key_count(NULL), 0);
    sent(&t0, sizeof t0);
    sent(&t1, sizeof t1);
    rot_pose_curve_domain(NULL, &t0, &t1);
    rot_pose_curve_domain(NULL, NULL, NULL);
    ck_assert(SENT_OK(t0) && SENT_OK(t1));
    /* inputs unchanged */
    ck_assert(memcmp(&q, &q0, sizeof q) == 0 && memcmp(&v, &v0, sizeof v) == 0);
    ck_assert(memcmp(&m, &m0, sizeof m) == 0 && memcmp(&p, &p0, sizeof p) == 0);
}
END_TEST

/* The identities, and the void functions of SE(3): a NaN/Inf component of
 * the input gives a non-finite result (the general rule); a zero or
 * non-finite q in rot_pose_apply gives an all-NaN point (it rotates as
 * rot_quat_rotate). */
START_TEST(test_void_identities_and_poses)
{
    rot_quat oq;
    rot_mat3 om;
    rot_pose op;
    sent(&oq, sizeof oq);
    rot_quat_identity(&oq);
    ck_assert(oq.x == 0.0 && oq.y == 0.0 && oq.z == 0.0 && oq.w == 1.0);
    sent(&om, sizeof om);
    rot_mat3_identity(&om);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            ck_assert(om.m[r][c] == (r == c ? 1.0 : 0.0));
    sent(&op, sizeof op);
    rot_pose_identity(&op);
    ck_assert(op.q.x == 0.0 && op.q.y == 0.0 && op.q.z == 0.0 && op.q.w == 1.0);
    ck_assert(op.t.x == 0.0 && op.t.y == 0.0 && op.t.z == 0.0);
    rot_pose a = {rz(0.3), V(1, 2, 3)}, b = {rx(0.2), V(0, 1, 0)};
    rot_vec3 x = V(0.5, -1.0, 2.0), ox;
    rot_mat4 m4;
    for (int bb = 0; bb < 3; bb++) {
        for (int i = 0; i < 7; i++) {
            rot_pose pa = a, pcopy;
            *(i < 4 ? qc(&pa.q, i) : vc(&pa.t, i - 4)) = BAD[bb];
            pcopy = pa;
            rot_pose_compose(&pa, &b, &op);
            ck_assert(any_nonfinite_q(op.q) || any_nonfinite_v(op.t));
            rot_pose_compose(&b, &pa, &op);
            ck_assert(any_nonfinite_q(op.q) || any_nonfinite_v(op.t));
            rot_pose_inverse(&pa, &op);
            ck_assert(any_nonfinite_q(op.q) || any_nonfinite_v(op.t));
            rot_pose_apply(&pa, &x, &ox);
            if (i < 4)
                ck_assert_msg(all_nan_v(ox), "pose_apply comp %d bad %d", i, bb);
            else
                ck_assert(any_nonfinite_v(ox));
            rot_pose_to_mat4(&pa, &m4);
            int bad = 0;
            for (int k = 0; k < 16; k++)
                bad |= !isfinite(m4.m[k / 4][k % 4]);
            ck_assert(bad);
            ck_assert(memcmp(&pa, &pcopy, sizeof pa) == 0);
        }
    }
    rot_pose z = {Q(0, 0, 0, 0), V(1, 2, 3)};
    rot_pose_apply(&z, &x, &ox);
    ck_assert(all_nan_v(ox));
}
END_TEST

/* ======================================================================
 * Core: functions that return a status
 * ==================================================================== */

START_TEST(test_core_null)
{
    rot_quat q = rz(0.4), oq;
    rot_vec3 ax = V(0, 0, 1), ov;
    rot_mat3 m = rot_of(q), om, om2;
    double ang, angles[3] = {0.1, 0.2, 0.3};
    int lock;
    sent(&oq, sizeof oq);
    ck_assert_int_eq(rot_quat_inverse(NULL, &oq), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_inverse(&q, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_normalize(NULL, &oq), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_normalize(&q, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_axis_angle(NULL, 1.0, &oq), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_axis_angle(&ax, 1.0, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_mat3(NULL, &oq), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_mat3(&m, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_euler(NULL, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, &oq),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_euler(angles, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, NULL),
                     ROT_EINVAL);
    ck_assert(SENT_OK(oq));

    sent(&ov, sizeof ov);
    sent(&ang, sizeof ang);
    ck_assert_int_eq(rot_quat_to_axis_angle(NULL, &ov, &ang), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_axis_angle(&q, NULL, &ang), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_axis_angle(&q, &ov, NULL), ROT_EINVAL);
    ck_assert(SENT_OK(ov) && SENT_OK(ang));
    ck_assert_int_eq(rot_so3_log(NULL, &ov), ROT_EINVAL);
    ck_assert_int_eq(rot_so3_log(&m, NULL), ROT_EINVAL);
    ck_assert(SENT_OK(ov));

    sent(angles, sizeof angles);
    sent(&lock, sizeof lock);
    ck_assert_int_eq(rot_quat_to_euler(NULL, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, angles, &lock),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, NULL, &lock),
                     ROT_EINVAL);
    ck_assert(is_sent(angles, sizeof angles) && SENT_OK(lock));
    /* gimbal_lock may be NULL */
    ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, angles, NULL),
                     ROT_OK);

    sent(&om, sizeof om);
    sent(&om2, sizeof om2);
    sent(&ov, sizeof ov);
    ck_assert_int_eq(rot_mat3_svd(NULL, &om, &ov, &om2), ROT_EINVAL);
    ck_assert(SENT_OK(om) && SENT_OK(ov) && SENT_OK(om2));
    ck_assert_int_eq(rot_mat3_nearest_rotation(NULL, &om), ROT_EINVAL);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&m, NULL), ROT_EINVAL);
    ck_assert(SENT_OK(om));
    /* Any of u, s, v may be NULL. */
    ck_assert_int_eq(rot_mat3_svd(&m, NULL, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_mat3_svd(&m, NULL, &ov, NULL), ROT_OK);
    ck_assert(fabs(ov.x - 1.0) < 1e-15 && fabs(ov.z - 1.0) < 1e-15);
}
END_TEST

/* NaN, +Inf, -Inf in each component of each input. */
START_TEST(test_core_nonfinite)
{
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 4; i++) {
            rot_quat q = Q(0.1, 0.2, 0.3, 0.9), qcopy, oq;
            *qc(&q, i) = BAD[b];
            qcopy = q;
            rot_vec3 ov;
            double ang, angles[3];
            int lock;
            sent(&oq, sizeof oq);
            sent(&ov, sizeof ov);
            sent(&ang, sizeof ang);
            sent(angles, sizeof angles);
            sent(&lock, sizeof lock);
            ck_assert_int_eq(rot_quat_inverse(&q, &oq), ROT_EDOM);
            ck_assert_int_eq(rot_quat_normalize(&q, &oq), ROT_EDOM);
            ck_assert_int_eq(rot_quat_to_axis_angle(&q, &ov, &ang), ROT_EDOM);
            ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_XYZ, ROT_EULER_EXTRINSIC, angles,
                                               &lock),
                             ROT_EDOM);
            ck_assert(SENT_OK(oq) && SENT_OK(ov) && SENT_OK(ang) && SENT_OK(lock));
            ck_assert(is_sent(angles, sizeof angles));
            ck_assert(memcmp(&q, &qcopy, sizeof q) == 0);
        }
        for (int i = 0; i < 3; i++) {
            rot_vec3 ax = V(0.0, 0.6, 0.8);
            *vc(&ax, i) = BAD[b];
            rot_quat oq;
            sent(&oq, sizeof oq);
            ck_assert_int_eq(rot_quat_from_axis_angle(&ax, 0.5, &oq), ROT_EDOM);
            rot_vec3 ax2 = V(0.0, 0.6, 0.8);
            ck_assert_int_eq(rot_quat_from_axis_angle(&ax2, BAD[b], &oq), ROT_EDOM);
            double angles[3] = {0.1, 0.2, 0.3};
            angles[i] = BAD[b];
            ck_assert_int_eq(rot_quat_from_euler(angles, ROT_EULER_ZXZ, ROT_EULER_INTRINSIC, &oq),
                             ROT_EDOM);
            ck_assert(SENT_OK(oq));
        }
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++) {
                rot_mat3 m = rot_of(rz(0.7)), mcopy, om, om2;
                m.m[r][c] = BAD[b];
                mcopy = m;
                rot_quat oq;
                rot_vec3 ov;
                sent(&oq, sizeof oq);
                sent(&ov, sizeof ov);
                sent(&om, sizeof om);
                sent(&om2, sizeof om2);
                ck_assert_int_eq(rot_quat_from_mat3(&m, &oq), ROT_EDOM);
                ck_assert_int_eq(rot_so3_log(&m, &ov), ROT_EDOM);
                ck_assert_int_eq(rot_mat3_nearest_rotation(&m, &om), ROT_EDOM);
                ck_assert(SENT_OK(oq) && SENT_OK(ov) && SENT_OK(om));
                sent(&ov, sizeof ov);
                ck_assert_int_eq(rot_mat3_svd(&m, &om, &ov, &om2), ROT_EDOM);
                ck_assert(SENT_OK(om) && SENT_OK(ov) && SENT_OK(om2));
                ck_assert(memcmp(&m, &mcopy, sizeof m) == 0);
            }
        }
    }
}
END_TEST

/* Zero quaternions / axes (both signs of zero). */
START_TEST(test_core_zero)
{
    rot_quat zs[2] = {Q(0, 0, 0, 0), Q(-0.0, -0.0, -0.0, -0.0)};
    for (int k = 0; k < 2; k++) {
        rot_quat oq;
        rot_vec3 ov;
        double ang, angles[3];
        sent(&oq, sizeof oq);
        sent(&ov, sizeof ov);
        sent(&ang, sizeof ang);
        sent(angles, sizeof angles);
        ck_assert_int_eq(rot_quat_inverse(&zs[k], &oq), ROT_EDOM);
        ck_assert_int_eq(rot_quat_normalize(&zs[k], &oq), ROT_EDOM);
        ck_assert_int_eq(rot_quat_to_axis_angle(&zs[k], &ov, &ang), ROT_EDOM);
        ck_assert_int_eq(rot_quat_to_euler(&zs[k], ROT_EULER_ZYX, ROT_EULER_INTRINSIC, angles,
                                           NULL),
                         ROT_EDOM);
        rot_vec3 ax = V(zs[k].x, zs[k].y, zs[k].z);
        ck_assert_int_eq(rot_quat_from_axis_angle(&ax, 1.0, &oq), ROT_EDOM);
        ck_assert(SENT_OK(oq) && SENT_OK(ov) && SENT_OK(ang) && is_sent(angles, sizeof angles));
    }
    /* rot_quat_inverse: |q| < 1/DBL_MAX overflows: ROT_ERANGE, out untouched. */
    rot_quat sub = Q(0.0, 0.0, 0.0, D_SUB), oq;
    sent(&oq, sizeof oq);
    ck_assert_int_eq(rot_quat_inverse(&sub, &oq), ROT_ERANGE);
    ck_assert(SENT_OK(oq));
}
END_TEST

/* Non-unit (any scale, subnormal, -0.0 components) is fine where the header
 * says so; results equal those of the normalised input. */
START_TEST(test_core_nonunit)
{
    const double scales[] = {2.0, 1e-150, 1e150, 1e-300, 1e300, 1e-310};
    rot_quat u0 = Q(-0.0, 0.6, 0.0, 0.8); /* unit, with a -0.0 */
    rot_vec3 ax0, ax1;
    double a0, a1, e0[3], e1[3];
    for (size_t s = 0; s < sizeof scales / sizeof scales[0]; s++) {
        double k = scales[s];
        rot_quat q = Q(u0.x * k, u0.y * k, u0.z * k, u0.w * k), qcopy = q, n, inv, prod, u;
        rot_quat r = q_ref(q, u0, k);
        ck_assert_int_eq(rot_quat_normalize(&r, &u), ROT_OK);
        ck_assert_int_eq(rot_quat_to_axis_angle(&u, &ax0, &a0), ROT_OK);
        ck_assert_int_eq(rot_quat_to_euler(&u, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, e0, NULL),
                         ROT_OK);
        ck_assert_int_eq(rot_quat_normalize(&q, &n), ROT_OK);
        ck_assert_msg(t_quat_diff(&n, &u) <= 4 * DBL_EPSILON, "normalize scale %g", k);
        ck_assert_int_eq(rot_quat_to_axis_angle(&q, &ax1, &a1), ROT_OK);
        ck_assert(t_vec_diff(&ax0, &ax1) < 1e-15 && fabs(a0 - a1) < 1e-15);
        ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, e1, NULL),
                         ROT_OK);
        for (int i = 0; i < 3; i++)
            ck_assert(fabs(e0[i] - e1[i]) < 1e-15);
        if (k < 1.0 / DBL_MAX) {
            /* |q| < 1/DBL_MAX: q^-1 overflows, ROT_ERANGE, out untouched */
            sent(&inv, sizeof inv);
            ck_assert_int_eq(rot_quat_inverse(&q, &inv), ROT_ERANGE);
            ck_assert(SENT_OK(inv));
        } else {
            ck_assert_int_eq(rot_quat_inverse(&q, &inv), ROT_OK);
            /* q^-1 q = 1 up to rounding, without overflow at these scales */
            rot_quat_mul(&inv, &q, &prod);
            ck_assert_msg(fabs(prod.w - 1.0) < 1e-14 && fabs(prod.x) < 1e-14,
                          "inverse scale %g", k);
        }
        ck_assert(memcmp(&q, &qcopy, sizeof q) == 0);
    }
    /* Subnormal quaternions normalise to the unit one of the same direction. */
    rot_quat sq = Q(-D_SUB, 0.0, 0.0, 0.0), n;
    ck_assert_int_eq(rot_quat_normalize(&sq, &n), ROT_OK);
    ck_assert(n.x == -1.0 && n.y == 0.0 && n.z == 0.0 && n.w == 0.0);
    /* Huge axis and subnormal axis for from_axis_angle. */
    rot_vec3 big = V(0.0, 0.0, 1e308), tiny = V(0.0, 0.0, D_SUB);
    rot_quat o1, o2;
    ck_assert_int_eq(rot_quat_from_axis_angle(&big, 1.0, &o1), ROT_OK);
    ck_assert_int_eq(rot_quat_from_axis_angle(&tiny, 1.0, &o2), ROT_OK);
    rot_quat want = rz(1.0);
    ck_assert(t_quat_diff(&o1, &want) < 1e-15 && t_quat_diff(&o2, &want) < 1e-15);
}
END_TEST

/* Matrices that are not rotations. */
START_TEST(test_core_nonrotation)
{
    rot_mat3 good = rot_of(Q(0.1, -0.3, 0.5, 0.8));
    rot_mat3 bad[6];
    for (int k = 0; k < 6; k++)
        bad[k] = good;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            bad[0].m[i][j] *= 2.0; /* scale */
    for (int j = 0; j < 3; j++)
        bad[1].m[0][j] = -bad[1].m[0][j]; /* reflection, orthogonal, det -1 */
    bad[2].m[0][1] += 1e-5;               /* drift past ROT_MAT3_TOLERANCE */
    memset(&bad[3], 0, sizeof bad[3]);    /* zero */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            bad[4].m[i][j] = -0.0;         /* -0 */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            bad[5].m[i][j] = D_SUB;        /* subnormal rank 1 */
    for (int k = 0; k < 6; k++) {
        rot_mat3 copy = bad[k];
        rot_quat oq;
        rot_vec3 ov;
        rot_mat3 om;
        sent(&oq, sizeof oq);
        sent(&ov, sizeof ov);
        ck_assert_msg(rot_quat_from_mat3(&bad[k], &oq) == ROT_EDOM, "from_mat3 case %d", k);
        ck_assert_msg(rot_so3_log(&bad[k], &ov) == ROT_EDOM, "so3_log case %d", k);
        rot_mat3 r2 = rot_of(rz(0.1));
        sent(&om, sizeof om);
        ck_assert_int_eq(rot_slerp_mat3(&bad[k], &r2, 0.5, &om), ROT_EDOM);
        ck_assert_int_eq(rot_slerp_mat3(&r2, &bad[k], 0.5, &om), ROT_EDOM);
        ck_assert(SENT_OK(oq) && SENT_OK(ov) && SENT_OK(om));
        ck_assert(memcmp(&bad[k], &copy, sizeof copy) == 0);
    }
    /* Within the tolerance: accepted. */
    rot_mat3 near = good;
    near.m[0][1] += 1e-8;
    rot_quat oq;
    ck_assert_int_eq(rot_quat_from_mat3(&near, &oq), ROT_OK);
    ck_assert(unit_q(oq) && oq.w >= 0.0);
    /* nearest_rotation: zero -> EDOM; rank 1 -> EDEGENERATE; scaled and
     * reflected -> OK; out untouched on error. */
    rot_mat3 om;
    sent(&om, sizeof om);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&bad[3], &om), ROT_EDOM);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&bad[4], &om), ROT_EDOM);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&bad[5], &om), ROT_EDEGENERATE);
    ck_assert(SENT_OK(om));
    ck_assert_int_eq(rot_mat3_nearest_rotation(&bad[0], &om), ROT_OK);
    ck_assert(t_mat_diff(&om, &good) < 1e-15);
    /* svd of zero: s = 0, U, V orthogonal */
    rot_vec3 s;
    ck_assert_int_eq(rot_mat3_svd(&bad[3], NULL, &s, NULL), ROT_OK);
    ck_assert(s.x == 0.0 && s.y == 0.0 && s.z == 0.0);
}
END_TEST

START_TEST(test_core_euler_enums)
{
    double angles[3] = {0.1, 0.2, 0.3};
    rot_quat q = rz(0.2), oq;
    const int seqs[2] = {-1, 12};
    for (int k = 0; k < 2; k++) {
        sent(&oq, sizeof oq);
        ck_assert_int_eq(rot_quat_from_euler(angles, (rot_euler_seq)seqs[k], ROT_EULER_INTRINSIC,
                                             &oq),
                         ROT_EINVAL);
        ck_assert(SENT_OK(oq));
        double a[3];
        sent(a, sizeof a);
        ck_assert_int_eq(rot_quat_to_euler(&q, (rot_euler_seq)seqs[k], ROT_EULER_INTRINSIC, a,
                                           NULL),
                         ROT_EINVAL);
        ck_assert(is_sent(a, sizeof a));
    }
    sent(&oq, sizeof oq);
    ck_assert_int_eq(rot_quat_from_euler(angles, ROT_EULER_XYZ, (rot_euler_frame)2, &oq),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_euler(angles, ROT_EULER_XYZ, (rot_euler_frame)-1, &oq),
                     ROT_EINVAL);
    ck_assert(SENT_OK(oq));
    double a[3];
    sent(a, sizeof a);
    ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_XYZ, (rot_euler_frame)2, a, NULL),
                     ROT_EINVAL);
    ck_assert(is_sent(a, sizeof a));
    /* -0.0 and subnormal angles: the identity. */
    double za[3] = {-0.0, D_SUB, -D_SUB};
    ck_assert_int_eq(rot_quat_from_euler(za, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, &oq), ROT_OK);
    ck_assert(oq.w == 1.0 && fabs(oq.x) <= D_SUB && fabs(oq.y) <= D_SUB);
}
END_TEST

/* ======================================================================
 * Interpolation: slerp
 * ==================================================================== */

START_TEST(test_slerp_bad_values)
{
    rot_quat a = rz(0.2), b = rx(1.0), o;
    for (int nf = 0; nf < 2; nf++) {
        void (*f)(const rot_quat *, const rot_quat *, double, rot_quat *) =
            nf ? rot_slerp_no_flip : rot_slerp;
        /* NaN/Inf in each component of a and of b */
        for (int bb = 0; bb < 3; bb++) {
            for (int i = 0; i < 8; i++) {
                rot_quat x = a, y = b;
                *qc(i < 4 ? &x : &y, i % 4) = BAD[bb];
                rot_quat xc = x, yc = y;
                f(&x, &y, 0.3, &o);
                ck_assert_msg(all_nan_q(o), "slerp nf=%d comp %d bad %d", nf, i, bb);
                f(&x, &y, 0.0, &o); /* even at the endpoints */
                ck_assert(all_nan_q(o));
                ck_assert(memcmp(&x, &xc, sizeof x) == 0 && memcmp(&y, &yc, sizeof y) == 0);
            }
            f(&a, &b, BAD[bb], &o);
            ck_assert(all_nan_q(o));
        }
        /* zero a or b */
        rot_quat z = Q(0, 0, 0, 0), zn = Q(-0.0, -0.0, -0.0, -0.0);
        f(&z, &b, 0.5, &o);
        ck_assert(all_nan_q(o));
        f(&a, &zn, 0.5, &o);
        ck_assert(all_nan_q(o));
        /* non-unit and subnormal inputs are normalised */
        rot_quat a2 = Q(a.x * 1e-300, a.y * 1e-300, a.z * 1e-300, a.w * 1e-300);
        rot_quat b2 = Q(b.x * 1e300, b.y * 1e300, b.z * 1e300, b.w * 1e300), o1, o2;
        f(&a, &b, 0.3, &o1);
        f(&a2, &b2, 0.3, &o2);
        ck_assert(t_quat_diff(&o1, &o2) < 1e-15);
        rot_quat s1 = Q(D_SUB, 0, 0, 0), s2 = Q(1, 0, 0, 0);
        f(&s1, &b, 0.3, &o1);
        f(&s2, &b, 0.3, &o2);
        ck_assert(t_quat_diff(&o1, &o2) < 1e-15);
        /* t = -0.0 gives a exactly */
        f(&a, &b, -0.0, &o);
        ck_assert(memcmp(&o, &a, sizeof a) == 0);
    }
}
END_TEST

START_TEST(test_slerp_mat3)
{
    rot_mat3 r1 = rot_of(rz(0.3)), r2 = rot_of(rx(0.5)), o;
    sent(&o, sizeof o);
    ck_assert_int_eq(rot_slerp_mat3(NULL, &r2, 0.5, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_mat3(&r1, NULL, 0.5, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_mat3(&r1, &r2, 0.5, NULL), ROT_EINVAL);
    for (int b = 0; b < 3; b++) {
        ck_assert_int_eq(rot_slerp_mat3(&r1, &r2, BAD[b], &o), ROT_EDOM);
        for (int k = 0; k < 18; k++) {
            rot_mat3 x = r1, y = r2;
            (k < 9 ? &x : &y)->m[(k % 9) / 3][k % 3] = BAD[b];
            ck_assert_int_eq(rot_slerp_mat3(&x, &y, 0.5, &o), ROT_EDOM);
        }
    }
    ck_assert(SENT_OK(o));
    /* t = -0.0: R1 */
    rot_mat3 c1 = r1, c2 = r2;
    ck_assert_int_eq(rot_slerp_mat3(&r1, &r2, -0.0, &o), ROT_OK);
    ck_assert(t_mat_diff(&o, &r1) < 1e-15);
    ck_assert(memcmp(&c1, &r1, sizeof r1) == 0 && memcmp(&c2, &r2, sizeof r2) == 0);
}
END_TEST

START_TEST(test_slerp_n)
{
    rot_quat a[4], b[4], o[4];
    double t[4] = {0.0, 0.25, 0.5, 1.0};
    for (int i = 0; i < 4; i++) {
        a[i] = rz(0.1 * i);
        b[i] = rx(0.3 + 0.1 * i);
    }
    /* n = 0: a no-op, NULL allowed */
    ck_assert_int_eq(rot_slerp_n(NULL, NULL, NULL, 0, NULL), ROT_OK);
    sent(o, sizeof o);
    ck_assert_int_eq(rot_slerp_n(a, b, t, 0, o), ROT_OK);
    ck_assert(is_sent(o, sizeof o));
    ck_assert_int_eq(rot_slerp_n(NULL, b, t, 4, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, NULL, t, 4, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, b, NULL, 4, o), ROT_EINVAL);
    ck_assert_int_eq(rot_slerp_n(a, b, t, 4, NULL), ROT_EINVAL);
    ck_assert(is_sent(o, sizeof o));
    /* A bad value in element i: element i NaN, the others as rot_slerp. */
    for (int i = 0; i < 4; i++) {
        for (int which = 0; which < 4; which++) {
            rot_quat x[4], y[4];
            double tt[4];
            memcpy(x, a, sizeof a);
            memcpy(y, b, sizeof b);
            memcpy(tt, t, sizeof t);
            if (which == 0)
                x[i].y = D_NAN;
            else if (which == 1)
                y[i] = Q(0, 0, 0, 0);
            else if (which == 2)
                tt[i] = D_INF;
            else
                x[i].w = -D_INF;
            rot_quat xc[4], yc[4];
            double tc[4];
            memcpy(xc, x, sizeof x);
            memcpy(yc, y, sizeof y);
            memcpy(tc, tt, sizeof tt);
            ck_assert_int_eq(rot_slerp_n(x, y, tt, 4, o), ROT_OK);
            for (int k = 0; k < 4; k++) {
                if (k == i) {
                    ck_assert(all_nan_q(o[k]));
                } else {
                    rot_quat r;
                    rot_slerp(&x[k], &y[k], tt[k], &r);
                    ck_assert(memcmp(&r, &o[k], sizeof r) == 0);
                }
            }
            ck_assert(memcmp(x, xc, sizeof x) == 0 && memcmp(y, yc, sizeof y) == 0 &&
                      memcmp(tt, tc, sizeof tt) == 0);
        }
    }
}
END_TEST

/* NULL pointers given to rot_slerp / rot_slerp_no_flip: no crash, nothing
 * written (header, top). Run in a child: a crash fails this test only. */
static int child_slerp_null(size_t which)
{
    rot_quat a = rz(0.2), b = rx(1.0), o;
    void (*f)(const rot_quat *, const rot_quat *, double, rot_quat *) =
        which ? rot_slerp_no_flip : rot_slerp;
    sent(&o, sizeof o);
    f(NULL, &b, 0.5, &o);
    f(&a, NULL, 0.5, &o);
    f(NULL, NULL, 0.5, &o);
    f(&a, &b, 0.5, NULL);
    return SENT_OK(o);
}

START_TEST(test_slerp_null)
{
    /* Found by this test and fixed: both used to dereference a, b and out
     * without a check (a SIGSEGV for each call). */
    for (size_t which = 0; which < 2; which++) {
        const char *m = in_child(child_slerp_null, which);
        ck_assert_msg(m == NULL, "%s: %s", which ? "rot_slerp_no_flip" : "rot_slerp",
                      m ? m : "");
    }
}
END_TEST

static int child_slerp_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_status st = rot_slerp_n(s.q, s.q, s.t, n, s.out);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_slerp_n_huge)
{
    /* Header: an n whose byte count overflows size_t is ROT_EINVAL, nothing
     * read or written. */
    CHECK_HUGE(child_slerp_n, sizeof(rot_quat));
}
END_TEST

/* ======================================================================
 * Curves
 * ==================================================================== */

#define NK 5
static const rot_curve_kind KINDS[5] = {ROT_CURVE_SLERP, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD,
                                        ROT_CURVE_SPLINE, ROT_CURVE_SPLINE_RECURSIVE};

static void curve_data(double *t, rot_quat *q)
{
    for (int i = 0; i < NK; i++) {
        t[i] = 0.5 * i;
        rot_quat a = rz(0.3 * i), b = rx(0.1 * i);
        rot_quat_mul(&a, &b, &q[i]);
    }
}

START_TEST(test_curve_create_args)
{
    double t[NK];
    rot_quat q[NK];
    curve_data(t, q);
    rot_curve *c;
    for (int k = 0; k < 5; k++) {
        rot_curve_kind kind = KINDS[k];
        sent(&c, sizeof c);
        ck_assert_int_eq(rot_curve_create(kind, NULL, q, NK, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create(kind, t, NULL, NK, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create(kind, t, q, NK, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create(kind, t, q, 0, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_create_ex(kind, t, q, 0, NULL, &c), ROT_EINVAL);
        rot_curve_options o;
        ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
        o.version = 0;
        ck_assert_int_eq(rot_curve_create_ex(kind, t, q, NK, &o, &c), ROT_ENOTINIT);
        const int bad_end[2] = {-1, 3}, bad_tan[2] = {-1, 2}, bad_ext[2] = {-1, 3};
        for (int j = 0; j < 2; j++) {
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            o.end = (rot_curve_end)bad_end[j];
            ck_assert_msg(rot_curve_create_ex(kind, t, q, NK, &o, &c) == ROT_EINVAL,
                          "kind %d end %d", kind, bad_end[j]);
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            o.tangent = (rot_curve_tangent)bad_tan[j];
            ck_assert_int_eq(rot_curve_create_ex(kind, t, q, NK, &o, &c), ROT_EINVAL);
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            o.extrapolate = (rot_curve_extrapolate)bad_ext[j];
            ck_assert_int_eq(rot_curve_create_ex(kind, t, q, NK, &o, &c), ROT_EINVAL);
        }
        if (kind == ROT_CURVE_BEZIER || kind == ROT_CURVE_SQUAD || kind == ROT_CURVE_SPLINE) {
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            o.end = ROT_CURVE_END_PERIODIC;
            rot_quat qp[2] = {q[0], q[0]};
            ck_assert_int_eq(rot_curve_create_ex(kind, t, qp, 2, &o, &c), ROT_EINVAL);
            ck_assert_int_eq(rot_curve_create_ex(kind, t, qp, 1, &o, &c), ROT_EINVAL);
        }
        ck_assert(SENT_OK(c));
    }
    const int bad_kind[2] = {-1, 5};
    for (int j = 0; j < 2; j++) {
        sent(&c, sizeof c);
        ck_assert_int_eq(rot_curve_create((rot_curve_kind)bad_kind[j], t, q, NK, &c), ROT_EINVAL);
        ck_assert(SENT_OK(c));
    }
}
END_TEST

/* NaN/Inf at each position of times; unsorted; duplicate (also -0.0 vs
 * 0.0); a spacing that overflows. */
START_TEST(test_curve_create_times)
{
    double t[NK], tc[NK];
    rot_quat q[NK], qcp[NK];
    curve_data(t, q);
    memcpy(qcp, q, sizeof q);
    rot_curve *c;
    for (int k = 0; k < 5; k++) {
        for (int i = 0; i < NK; i++) {
            for (int b = 0; b < 3; b++) {
                double tt[NK];
                memcpy(tt, t, sizeof t);
                tt[i] = BAD[b];
                memcpy(tc, tt, sizeof tt);
                sent(&c, sizeof c);
                ck_assert_msg(rot_curve_create(KINDS[k], tt, q, NK, &c) == ROT_EDOM,
                              "kind %d pos %d bad %d", k, i, b);
                ck_assert(SENT_OK(c));
                ck_assert(memcmp(tt, tc, sizeof tt) == 0 && memcmp(q, qcp, sizeof q) == 0);
            }
        }
        for (int i = 0; i + 1 < NK; i++) {
            double tt[NK];
            memcpy(tt, t, sizeof t);
            tt[i + 1] = tt[i]; /* duplicate */
            sent(&c, sizeof c);
            ck_assert_int_eq(rot_curve_create(KINDS[k], tt, q, NK, &c), ROT_EDOM);
            memcpy(tt, t, sizeof t);
            double x = tt[i];
            tt[i] = tt[i + 1];
            tt[i + 1] = x; /* swapped */
            ck_assert_int_eq(rot_curve_create(KINDS[k], tt, q, NK, &c), ROT_EDOM);
            ck_assert(SENT_OK(c));
        }
        double tz[2] = {-0.0, 0.0}, tz2[2] = {0.0, -0.0};
        sent(&c, sizeof c);
        ck_assert_int_eq(rot_curve_create(KINDS[k], tz, q, 2, &c), ROT_EDOM);
        ck_assert_int_eq(rot_curve_create(KINDS[k], tz2, q, 2, &c), ROT_EDOM);
        /* the spacing t1 - t0 overflows: ROT_EDOM */
        double tb[2] = {-1e308, 1e308};
        ck_assert_int_eq(rot_curve_create(KINDS[k], tb, q, 2, &c), ROT_EDOM);
        ck_assert(SENT_OK(c));
        /* -0.0 as a first time is an ordinary 0 */
        double tm[3] = {-0.0, 1.0, 2.0};
        ck_assert_int_eq(rot_curve_create(KINDS[k], tm, q, 3, &c), ROT_OK);
        rot_curve_free(c);
    }
}
END_TEST

START_TEST(test_curve_create_keys)
{
    double t[NK];
    rot_quat q[NK];
    curve_data(t, q);
    rot_curve *c;
    for (int k = 0; k < 5; k++) {
        for (int i = 0; i < NK; i++) {
            for (int b = 0; b < 4; b++) {
                for (int comp = 0; comp < 4; comp++) {
                    rot_quat qq[NK], qcp[NK];
                    memcpy(qq, q, sizeof q);
                    if (b == 3)
                        qq[i] = comp % 2 ? Q(0, 0, 0, 0) : Q(-0.0, -0.0, -0.0, -0.0);
                    else
                        *qc(&qq[i], comp) = BAD[b];
                    memcpy(qcp, qq, sizeof qq);
                    sent(&c, sizeof c);
                    ck_assert_msg(rot_curve_create(KINDS[k], t, qq, NK, &c) == ROT_EDOM,
                                  "kind %d key %d bad %d comp %d", k, i, b, comp);
                    ck_assert(SENT_OK(c));
                    ck_assert(memcmp(qq, qcp, sizeof qq) == 0);
                }
            }
        }
        /* Non-unit keys at any scale (and either sign): the curve passes
         * through the normalised keys (up to sign). */
        const double scales[] = {1e-300, -3.0, 1e300, 1e-310};
        rot_quat qs[NK], qcp[NK];
        for (int i = 0; i < NK; i++) {
            double s = scales[i % 4];
            qs[i] = Q(q[i].x * s, q[i].y * s, q[i].z * s, q[i].w * s);
        }
        memcpy(qcp, qs, sizeof qs);
        ck_assert_int_eq(rot_curve_create(KINDS[k], t, qs, NK, &c), ROT_OK);
        ck_assert(memcmp(qs, qcp, sizeof qs) == 0);
        for (int i = 0; i < NK; i++) {
            rot_quat o, r = q_ref(qs[i], q[i], scales[i % 4]), u;
            ck_assert_int_eq(rot_quat_normalize(&r, &u), ROT_OK);
            ck_assert_int_eq(rot_curve_eval(c, t[i], &o, NULL, NULL), ROT_OK);
            ck_assert_msg(t_quat_diff(&o, &u) < 1e-14, "kind %d key %d", k, i);
        }
        rot_curve_free(c);
    }
}
END_TEST

START_TEST(test_curve_create_end_conditions)
{
    double t[NK];
    rot_quat q[NK];
    curve_data(t, q);
    rot_curve *c;
    rot_curve_options o;
    for (int k = 0; k < 5; k++) {
        int uses_end = k == 1 || k == 2 || k == 3;
        for (int b = 0; b < 3; b++) {
            for (int i = 0; i < 6; i++) {
                ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
                o.end = ROT_CURVE_END_CLAMPED;
                *vc(i < 3 ? &o.omega_start : &o.omega_end, i % 3) = BAD[b];
                rot_curve_options ocp = o;
                sent(&c, sizeof c);
                rot_status st = rot_curve_create_ex(KINDS[k], t, q, NK, &o, &c);
                ck_assert(memcmp(&o, &ocp, sizeof o) == 0);
                if (uses_end) {
                    ck_assert_msg(st == ROT_EDOM, "kind %d clamped comp %d", k, i);
                    ck_assert(SENT_OK(c));
                } else {
                    /* SLERP and SPLINE_RECURSIVE ignore the end condition */
                    ck_assert_int_eq(st, ROT_OK);
                    rot_curve_free(c);
                }
            }
        }
        /* PERIODIC keys that do not close */
        ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
        o.end = ROT_CURVE_END_PERIODIC;
        sent(&c, sizeof c);
        rot_status st = rot_curve_create_ex(KINDS[k], t, q, NK, &o, &c);
        if (uses_end) {
            ck_assert_int_eq(st, ROT_EDOM);
            ck_assert(SENT_OK(c));
        } else {
            ck_assert_int_eq(st, ROT_OK);
            rot_curve_free(c);
        }
    }
}
END_TEST

/* Knot spacings: below ROT_CURVE_MIN_SPACING (a subnormal one too) the
 * header says ROT_ERANGE with *out untouched; just above it the curve is
 * built and evaluates to a unit quaternion with finite rates, or refuses
 * with ROT_ERANGE (rates that overflow). */
START_TEST(test_curve_spacing)
{
    rot_quat q[3] = {rz(0.0), rz(0.2), rz(0.4)};
    const double small[3] = {D_SUB, 1e-300, 0.5 * ROT_CURVE_MIN_SPACING};
    for (int k = 0; k < 5; k++) {
        for (int j = 0; j < 3; j++) {
            double t[3] = {0.0, small[j], 1.0};
            rot_curve *c;
            sent(&c, sizeof c);
            ck_assert_msg(rot_curve_create(KINDS[k], t, q, 3, &c) == ROT_ERANGE,
                          "kind %d spacing %g", k, small[j]);
            ck_assert(SENT_OK(c));
        }
        double t[3] = {0.0, 2.0 * ROT_CURVE_MIN_SPACING, 1.0};
        rot_curve *c;
        sent(&c, sizeof c);
        rot_status st = rot_curve_create(KINDS[k], t, q, 3, &c);
        if (st != ROT_OK) {
            /* ROT_ENOCONV is a documented status of SPLINE (observed here:
             * spacing ratio 5e149) */
            ck_assert_msg(st == ROT_ERANGE || (KINDS[k] == ROT_CURVE_SPLINE && st == ROT_ENOCONV),
                          "kind %d: status %d", k, st);
            ck_assert(SENT_OK(c));
            continue;
        }
        const double ts[] = {0.0, ROT_CURVE_MIN_SPACING, 0.5, 1.0};
        for (int j = 0; j < 4; j++) {
            rot_quat o;
            rot_vec3 w, a;
            ck_assert_int_eq(rot_curve_eval(c, ts[j], &o, &w, &a), ROT_OK);
            ck_assert_msg(unit_q(o) && finite_v(w) && finite_v(a),
                          "kind %d at t = %g: q = (%g %g %g %g), omega.z = %g, alpha.z = %g",
                          k, ts[j], o.x, o.y, o.z, o.w, w.z, a.z);
        }
        rot_curve_free(c);
    }
}
END_TEST

static rot_curve *make_curve(rot_curve_kind kind, rot_curve_extrapolate ex, size_t n)
{
    double t[NK];
    rot_quat q[NK];
    curve_data(t, q);
    rot_curve_options o;
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.extrapolate = ex;
    rot_curve *c = NULL;
    ck_assert_int_eq(rot_curve_create_ex(kind, t, q, n, &o, &c), ROT_OK);
    return c;
}

START_TEST(test_curve_eval)
{
    for (int k = 0; k < 5; k++) {
        for (int ex = 0; ex < 3; ex++) {
            rot_curve *c = make_curve(KINDS[k], (rot_curve_extrapolate)ex, NK);
            rot_quat q;
            rot_vec3 w, a;
            sent(&q, sizeof q);
            sent(&w, sizeof w);
            sent(&a, sizeof a);
            ck_assert_int_eq(rot_curve_eval(NULL, 0.5, &q, &w, &a), ROT_EINVAL);
            ck_assert_int_eq(rot_curve_eval(c, 0.5, NULL, &w, &a), ROT_EINVAL);
            for (int b = 0; b < 3; b++)
                ck_assert_int_eq(rot_curve_eval(c, BAD[b], &q, &w, &a), ROT_EDOM);
            double t0, t1;
            rot_curve_domain(c, &t0, &t1);
            /* the end segments are 0.5 long */
            const double far = 0.5 * ROT_CURVE_EXTEND_MAX;
            const double outside[6] = {t0 - 1.0, nextafter(t0, -1.0), nextafter(t1, 10.0),
                                       t1 + 1e300, t0 - 2.0 * far, t1 + 2.0 * far};
            for (int j = 0; j < 6; j++) {
                rot_status st = rot_curve_eval(c, outside[j], &q, &w, &a);
                if (ex == ROT_CURVE_EXTRAPOLATE_ERROR) {
                    ck_assert_int_eq(st, ROT_EDOM);
                } else if (ex == ROT_CURVE_EXTRAPOLATE_EXTEND && j >= 3) {
                    ck_assert_msg(st == ROT_ERANGE, "kind %d t = %g: status %d", k,
                                  outside[j], st);
                } else {
                    ck_assert_int_eq(st, ROT_OK);
                    ck_assert(unit_q(q));
                    sent(&q, sizeof q);
                    sent(&w, sizeof w);
                    sent(&a, sizeof a);
                }
            }
            ck_assert(SENT_OK(q) && SENT_OK(w) && SENT_OK(a));
            /* -0.0 at t0 = 0 is inside the domain; omega/alpha may be NULL */
            ck_assert_int_eq(rot_curve_eval(c, -0.0, &q, NULL, NULL), ROT_OK);
            ck_assert(unit_q(q));
            rot_curve_free(c);
        }
        /* one key: constant; under ERROR only t0 is accepted */
        rot_curve *c1 = make_curve(KINDS[k], ROT_CURVE_EXTRAPOLATE_ERROR, 1);
        rot_quat q;
        sent(&q, sizeof q);
        ck_assert_int_eq(rot_curve_eval(c1, 0.5, &q, NULL, NULL), ROT_EDOM);
        ck_assert(SENT_OK(q));
        ck_assert_int_eq(rot_curve_eval(c1, 0.0, &q, NULL, NULL), ROT_OK);
        rot_curve_free(c1);
    }
}
END_TEST

START_TEST(test_curve_eval_n)
{
    for (int k = 0; k < 5; k++) {
        rot_curve *c = make_curve(KINDS[k], ROT_CURVE_EXTRAPOLATE_ERROR, NK);
        double t[6] = {0.1, 0.7, 1.3, 1.9, 0.2, 0.2}; /* unsorted, duplicate */
        double tc[6];
        memcpy(tc, t, sizeof t);
        rot_quat q[6];
        rot_vec3 w[6], a[6];
        ck_assert_int_eq(rot_curve_eval_n(NULL, NULL, 0, NULL, NULL, NULL), ROT_OK);
        sent(q, sizeof q);
        sent(w, sizeof w);
        sent(a, sizeof a);
        ck_assert_int_eq(rot_curve_eval_n(c, t, 0, q, w, a), ROT_OK);
        ck_assert_int_eq(rot_curve_eval_n(NULL, t, 6, q, w, a), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_eval_n(c, NULL, 6, q, w, a), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_eval_n(c, t, 6, NULL, w, a), ROT_EINVAL);
        for (int i = 0; i < 6; i++) {
            for (int b = 0; b < 4; b++) {
                double tt[6];
                memcpy(tt, t, sizeof t);
                tt[i] = b < 3 ? BAD[b] : 5.0; /* 5.0: outside under ERROR */
                ck_assert_int_eq(rot_curve_eval_n(c, tt, 6, q, w, a), ROT_EDOM);
            }
        }
        ck_assert(is_sent(q, sizeof q) && is_sent(w, sizeof w) && is_sent(a, sizeof a));
        ck_assert_int_eq(rot_curve_eval_n(c, t, 6, q, w, a), ROT_OK);
        ck_assert(memcmp(t, tc, sizeof t) == 0);
        for (int i = 0; i < 6; i++) {
            rot_quat q1;
            rot_vec3 w1, a1;
            ck_assert_int_eq(rot_curve_eval(c, t[i], &q1, &w1, &a1), ROT_OK);
            ck_assert(t_quat_diff(&q1, &q[i]) < 1e-15 && t_vec_diff(&w1, &w[i]) < 1e-12 &&
                      t_vec_diff(&a1, &a[i]) < 1e-9);
        }
        rot_curve_free(c);
    }
}
END_TEST

START_TEST(test_curve_null_getters)
{
    rot_curve_free(NULL);
    ck_assert_int_eq(rot_curve_options_init(NULL, ROT_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_get_kind(NULL), 0);
    ck_assert_uint_eq(rot_curve_key_count(NULL), 0);
    ck_assert_uint_eq(rot_curve_memory(NULL), 0);
    double t0, t1;
    sent(&t0, sizeof t0);
    sent(&t1, sizeof t1);
    rot_curve_domain(NULL, &t0, &t1);
    ck_assert(SENT_OK(t0) && SENT_OK(t1));
    rot_curve *c = make_curve(ROT_CURVE_SPLINE, ROT_CURVE_EXTRAPOLATE_CLAMP, NK);
    rot_curve_domain(c, NULL, &t1);
    ck_assert(t1 == 2.0);
    rot_curve_domain(c, &t0, NULL);
    ck_assert(t0 == 0.0);
    rot_curve_domain(c, NULL, NULL);
    rot_curve_free(c);
    /* On real curves: the kind, n, the domain, and the memory bound of the
     * header (72 bytes + 72 per key for SLERP, 112 for BEZIER/SQUAD, 120
     * for the splines). */
    const size_t per_key[5] = {72, 112, 112, 120, 120};
    for (int k = 0; k < 5; k++) {
        for (size_t n = 1; n <= NK; n += 2) {
            c = make_curve(KINDS[k], ROT_CURVE_EXTRAPOLATE_CLAMP, n);
            ck_assert_int_eq(rot_curve_get_kind(c), KINDS[k]);
            ck_assert_uint_eq(rot_curve_key_count(c), n);
            rot_curve_domain(c, &t0, &t1);
            ck_assert(t0 == 0.0 && t1 == 0.5 * (double)(n - 1));
            size_t mem = rot_curve_memory(c);
            ck_assert_msg(mem > 0 && mem <= 72 + per_key[k] * n, "kind %d n %zu: %zu bytes", k,
                          n, mem);
            rot_curve_free(c);
        }
    }
}
END_TEST

static int child_curve_create(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int k = 0; k < 5; k++) {
        rot_curve *c;
        sent(&c, sizeof c);
        rot_status st = rot_curve_create(KINDS[k], s.t, s.q, n, &c);
        if (st != ROT_EINVAL || !SENT_OK(c)) {
            fprintf(stderr, "rot_curve_create kind %d n = %zu: status %d\n", k, n, st);
            ok = 0;
        }
    }
    return ok;
}

static int child_curve_eval_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_curve *c = NULL;
    if (rot_curve_create(ROT_CURVE_SPLINE, s.t, s.q, 3, &c) != ROT_OK)
        return 0;
    rot_status st = rot_curve_eval_n(c, s.t, n, s.out, NULL, NULL);
    rot_curve_free(c);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_curve_eval_n n = %zu: status %d\n", n, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_curve_huge_create)
{
    /* Header: "an n whose storage overflows size_t (checked before the
     * arrays are read)" is ROT_EINVAL. */
    CHECK_HUGE(child_curve_create, sizeof(rot_quat));
}
END_TEST

START_TEST(test_curve_huge_eval_n)
{
    /* Header: an n whose byte count overflows size_t is ROT_EINVAL. */
    CHECK_HUGE(child_curve_eval_n, sizeof(rot_quat));
}
END_TEST

/* ======================================================================
 * Averaging
 * ==================================================================== */

static const rot_mean_method MEANS[4] = {ROT_MEAN_KARCHER, ROT_MEAN_QUAT, ROT_MEAN_SVD,
                                         ROT_MEAN_MEDIAN};
#define NM 4

static void mean_data(rot_quat *q)
{
    q[0] = rz(0.1);
    q[1] = rx(0.2);
    q[2] = Q(0.05, 0.1, -0.02, 0.99);
    q[3] = rz(-0.15);
}

START_TEST(test_mean_args)
{
    rot_quat q[NM], qcp[NM], out;
    mean_data(q);
    memcpy(qcp, q, sizeof q);
    rot_mean_info info;
    for (int m = 0; m < 4; m++) {
        rot_mean_method me = MEANS[m];
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_mean(me, NULL, NULL, NM, &out), ROT_EINVAL);
        ck_assert_int_eq(rot_mean(me, q, NULL, NM, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_mean(me, q, NULL, 0, &out), ROT_EINVAL);
        ck_assert_int_eq(rot_mean_ex(me, q, NULL, 0, NULL, &out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_mean_ex(me, NULL, NULL, NM, NULL, &out, &info), ROT_EINVAL);
        rot_mean_options o;
        rot_mean_options_init(&o);
        o.size = 0;
        ck_assert_int_eq(rot_mean_ex(me, q, NULL, NM, &o, &out, &info), ROT_EINVAL);
        const double bad_tol[5] = {0.0, -0.0, -1.0, D_NAN, D_INF};
        for (int j = 0; j < 5; j++) {
            rot_mean_options_init(&o);
            o.tolerance = bad_tol[j];
            ck_assert_msg(rot_mean_ex(me, q, NULL, NM, &o, &out, &info) == ROT_EINVAL,
                          "method %d tolerance %g", m, bad_tol[j]);
        }
        const int bad_it[2] = {0, -1};
        for (int j = 0; j < 2; j++) {
            rot_mean_options_init(&o);
            o.max_iterations = bad_it[j];
            ck_assert_int_eq(rot_mean_ex(me, q, NULL, NM, &o, &out, &info), ROT_EINVAL);
        }
        ck_assert(SENT_OK(out) && SENT_OK(info));
        ck_assert(memcmp(q, qcp, sizeof q) == 0);
        /* a subnormal tolerance is > 0 and finite: accepted */
        rot_mean_options_init(&o);
        o.tolerance = D_SUB;
        o.max_iterations = 50;
        rot_status st = rot_mean_ex(me, q, NULL, NM, &o, &out, &info);
        ck_assert(st == ROT_OK || st == ROT_ENOCONV);
        ck_assert(unit_q(out));
    }
    const int bad_m[2] = {-1, 4};
    for (int j = 0; j < 2; j++) {
        sent(&out, sizeof out);
        ck_assert_int_eq(rot_mean((rot_mean_method)bad_m[j], q, NULL, NM, &out), ROT_EINVAL);
        ck_assert(SENT_OK(out));
    }
    rot_mean_options_init(NULL);
}
END_TEST

START_TEST(test_mean_weights)
{
    rot_quat q[NM], out, ref;
    mean_data(q);
    rot_mean_info info;
    for (int m = 0; m < 4; m++) {
        rot_mean_method me = MEANS[m];
        for (int i = 0; i < NM; i++) {
            const double bad[4] = {-1.0, D_NAN, D_INF, -D_INF};
            for (int b = 0; b < 4; b++) {
                double w[NM] = {1, 2, 3, 4}, wc[NM];
                w[i] = bad[b];
                memcpy(wc, w, sizeof w);
                sent(&out, sizeof out);
                sent(&info, sizeof info);
                ck_assert_msg(rot_mean_ex(me, q, w, NM, NULL, &out, &info) == ROT_EDOM,
                              "method %d weight %d bad %d", m, i, b);
                ck_assert(SENT_OK(out) && SENT_OK(info));
                ck_assert(memcmp(w, wc, sizeof w) == 0);
            }
        }
        double wz[NM] = {0, 0, 0, 0}, wnz[NM] = {-0.0, -0.0, -0.0, -0.0};
        sent(&out, sizeof out);
        ck_assert_int_eq(rot_mean(me, q, wz, NM, &out), ROT_EDOM);
        ck_assert_int_eq(rot_mean(me, q, wnz, NM, &out), ROT_EDOM);
        ck_assert(SENT_OK(out));
        /* -0.0 is a zero weight: only sample 2 counts */
        double w1[NM] = {-0.0, 0.0, 5.0, -0.0};
        ck_assert_int_eq(rot_mean(me, q, w1, NM, &out), ROT_OK);
        rot_quat u2;
        rot_quat_normalize(&q[2], &u2);
        ck_assert(t_quat_diff(&out, &u2) < 1e-15 && out.w >= 0.0);
        /* tiny and huge equal weights that are still safe: = equal weights */
        ck_assert_int_eq(rot_mean(me, q, NULL, NM, &ref), ROT_OK);
        const double safe[2] = {1e-200, 1e200};
        for (int j = 0; j < 2; j++) {
            double ws[NM] = {safe[j], safe[j], safe[j], safe[j]};
            ck_assert_int_eq(rot_mean(me, q, ws, NM, &out), ROT_OK);
            ck_assert_msg(t_quat_diff(&out, &ref) < 1e-12, "method %d weights %g", m, safe[j]);
        }
    }
}
END_TEST

START_TEST(test_mean_weight_scale)
{
    /* Header: only the ratios matter; weights whose largest is outside
     * [2^-500, 2^500] are rescaled by a power of two, so subnormal weights
     * and weights whose sum overflows give the equal-weight mean. */
    rot_quat q[NM], out, ref;
    mean_data(q);
    const double scale[5] = {D_SUB, 1e-310, 0.25 * DBL_MAX, 0.5 * DBL_MAX, DBL_MAX};
    for (int m = 0; m < 4; m++) {
        ck_assert_int_eq(rot_mean(MEANS[m], q, NULL, NM, &ref), ROT_OK);
        for (int j = 0; j < 5; j++) {
            double w[NM] = {scale[j], scale[j], scale[j], scale[j]};
            sent(&out, sizeof out);
            rot_status st = rot_mean(MEANS[m], q, w, NM, &out);
            ck_assert_msg(st == ROT_OK && t_quat_diff(&out, &ref) < 1e-12,
                          "method %d: 4 equal weights %g: status %d, distance to the "
                          "equal-weight mean %g",
                          m, scale[j], st, st == ROT_OK ? t_quat_diff(&out, &ref) : -1.0);
        }
    }
}
END_TEST

START_TEST(test_mean_samples)
{
    rot_quat q[NM], out, ref;
    mean_data(q);
    for (int m = 0; m < 4; m++) {
        rot_mean_method me = MEANS[m];
        for (int i = 0; i < NM; i++) {
            for (int b = 0; b < 4; b++) {
                for (int comp = 0; comp < 4; comp++) {
                    rot_quat qq[NM], qcp[NM];
                    memcpy(qq, q, sizeof q);
                    if (b == 3)
                        qq[i] = comp % 2 ? Q(0, 0, 0, 0) : Q(-0.0, -0.0, -0.0, -0.0);
                    else
                        *qc(&qq[i], comp) = BAD[b];
                    memcpy(qcp, qq, sizeof qq);
                    sent(&out, sizeof out);
                    ck_assert_msg(rot_mean(me, qq, NULL, NM, &out) == ROT_EDOM,
                                  "method %d sample %d bad %d comp %d", m, i, b, comp);
                    /* even with weight 0 */
                    double w[NM] = {1, 1, 1, 1};
                    w[i] = 0.0;
                    ck_assert_msg(rot_mean(me, qq, w, NM, &out) == ROT_EDOM,
                                  "method %d sample %d (weight 0) bad %d comp %d", m, i, b,
                                  comp);
                    ck_assert(SENT_OK(out));
                    ck_assert(memcmp(qq, qcp, sizeof qq) == 0);
                }
            }
        }
        /* non-unit samples at any scale (and sign): the same mean */
        const double scales[NM] = {1e-300, -1e300, 1e-310, 7.0};
        rot_quat qs[NM], qr[NM];
        for (int i = 0; i < NM; i++) {
            qs[i] = Q(q[i].x * scales[i], q[i].y * scales[i], q[i].z * scales[i],
                      q[i].w * scales[i]);
            qr[i] = q_ref(qs[i], q[i], scales[i]);
        }
        ck_assert_int_eq(rot_mean(me, qr, NULL, NM, &ref), ROT_OK);
        ck_assert_int_eq(rot_mean(me, qs, NULL, NM, &out), ROT_OK);
        ck_assert_msg(t_quat_diff(&out, &ref) < 1e-13, "method %d scaled samples", m);
        ck_assert(out.w >= 0.0);
    }
}
END_TEST

START_TEST(test_mean_initial)
{
    rot_quat q[NM], out;
    mean_data(q);
    rot_mean_options o;
    rot_mean_info info;
    rot_quat bad[4] = {Q(0, 0, 0, 0), Q(D_NAN, 0, 0, 1), Q(0, D_INF, 0, 1),
                       Q(-0.0, -0.0, -0.0, -0.0)};
    for (int m = 0; m < 4; m++) {
        for (int b = 0; b < 4; b++) {
            rot_mean_options_init(&o);
            o.initial = &bad[b];
            sent(&out, sizeof out);
            sent(&info, sizeof info);
            rot_status st = rot_mean_ex(MEANS[m], q, NULL, NM, &o, &out, &info);
            if (MEANS[m] == ROT_MEAN_KARCHER || MEANS[m] == ROT_MEAN_MEDIAN) {
                ck_assert_msg(st == ROT_EDOM, "method %d initial %d", m, b);
                ck_assert(SENT_OK(out) && SENT_OK(info));
            } else {
                /* header: QUAT and SVD ignore opt->initial (not read) */
                ck_assert_int_eq(st, ROT_OK);
                rot_quat ref;
                ck_assert_int_eq(rot_mean(MEANS[m], q, NULL, NM, &ref), ROT_OK);
                ck_assert(memcmp(&out, &ref, sizeof out) == 0);
            }
        }
    }
}
END_TEST

START_TEST(test_mean_degenerate)
{
    /* {I, Rx(pi)}: QUAT and SVD have no unique answer: out untouched. */
    rot_quat q[2] = {Q(0, 0, 0, 1), Q(1, 0, 0, 0)}, out;
    const rot_mean_method me[2] = {ROT_MEAN_QUAT, ROT_MEAN_SVD};
    rot_mean_info info;
    for (int m = 0; m < 2; m++) {
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_mean_ex(me[m], q, NULL, 2, NULL, &out, &info), ROT_EDEGENERATE);
        ck_assert(SENT_OK(out) && SENT_OK(info)); /* info untouched for QUAT, SVD */
    }
    /* KARCHER and MEDIAN too (their start is the degenerate QUAT one);
     * info is filled for the iterative methods */
    for (int m = 0; m < 2; m++) {
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_mean_ex(m ? ROT_MEAN_MEDIAN : ROT_MEAN_KARCHER, q, NULL, 2, NULL,
                                     &out, &info),
                         ROT_EDEGENERATE);
        ck_assert(SENT_OK(out));
        ck_assert(!SENT_OK(info) && info.iterations >= 0);
    }
}
END_TEST

/* ROT_ENOCONV: the last estimate IS written to out and info is filled. */
START_TEST(test_mean_enoconv)
{
    rot_quat q[3] = {rz(0.0), rz(0.8), rx(0.9)}, out;
    rot_mean_options o;
    rot_mean_options_init(&o);
    o.max_iterations = 1;
    rot_mean_info info;
    for (int m = 0; m < 2; m++) {
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        rot_status st = rot_mean_ex(m ? ROT_MEAN_MEDIAN : ROT_MEAN_KARCHER, q, NULL, 3, &o, &out,
                                    &info);
        ck_assert_int_eq(st, ROT_ENOCONV);
        ck_assert(unit_q(out) && out.w >= 0.0);
        ck_assert_int_eq(info.iterations, 1);
        ck_assert(info.final_step > 0.0 && isfinite(info.final_step));
        /* rot_pose_mean: the same */
        rot_pose p[3], po;
        for (int i = 0; i < 3; i++)
            p[i] = (rot_pose){q[i], V(i, 0, 0)};
        sent(&po, sizeof po);
        st = rot_pose_mean(m ? ROT_MEAN_MEDIAN : ROT_MEAN_KARCHER, p, NULL, 3, NULL, &o, &po,
                           NULL);
        ck_assert_int_eq(st, ROT_ENOCONV);
        ck_assert(unit_q(po.q) && fabs(po.t.x - 1.0) < 1e-15);
    }
}
END_TEST

static int child_mean(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int m = 0; m < 4; m++) {
        for (int wn = 0; wn < 2; wn++) {
            rot_status st = rot_mean(MEANS[m], s.q, wn ? s.w : NULL, n, s.out);
            if (st != ROT_EINVAL || !is_sent(s.out, sizeof(rot_quat))) {
                fprintf(stderr, "rot_mean method %d n = %zu: status %d\n", m, n, st);
                ok = 0;
            }
        }
    }
    return ok;
}

START_TEST(test_mean_huge)
{
    /* Header: n * sizeof(rot_quat) overflowing size_t is ROT_EINVAL,
     * before weights[] or q[] is read. */
    CHECK_HUGE(child_mean, sizeof(rot_quat));
}
END_TEST

/* ======================================================================
 * Smoothing
 * ==================================================================== */

#define NS 7
static const rot_smooth_method SMOOTHS[3] = {ROT_SMOOTH_QUAT, ROT_SMOOTH_SVD,
                                             ROT_SMOOTH_KARCHER};

static void smooth_data(rot_quat *q)
{
    for (int i = 0; i < NS; i++) {
        rot_quat a = rz(0.1 * i), b = rx(0.02 * (i % 2));
        rot_quat_mul(&a, &b, &q[i]);
    }
}

START_TEST(test_smooth_args)
{
    rot_quat in[NS], inc[NS], out[NS];
    smooth_data(in);
    memcpy(inc, in, sizeof in);
    double w3[3] = {1, 2, 1};
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smooth(me, NULL, NS, w3, 3, out), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, NS, w3, 3, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, 0, w3, 3, out), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_ex(me, in, 0, NULL, 3, NULL, out, &info), ROT_EINVAL);
        const size_t bad_w[3] = {0, 2, 4};
        for (int j = 0; j < 3; j++) {
            ck_assert_int_eq(rot_smooth(me, in, NS, NULL, bad_w[j], out), ROT_EINVAL);
            ck_assert_int_eq(rot_smooth_ex(me, in, NS, w3, bad_w[j], NULL, out, &info),
                             ROT_EINVAL);
        }
        /* overlapping in/out */
        rot_quat buf[NS + 1];
        memcpy(buf, in, sizeof in);
        rot_quat bcp[NS + 1];
        memcpy(bcp, buf, sizeof buf);
        ck_assert_int_eq(rot_smooth(me, buf, NS, w3, 3, buf), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, buf, NS, w3, 3, buf + 1), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, buf + 1, NS, w3, 3, buf), ROT_EINVAL);
        ck_assert(memcmp(buf, bcp, sizeof(rot_quat) * NS) == 0);
        rot_smooth_options o;
        rot_smooth_options_init(&o);
        o.size = 1;
        ck_assert_int_eq(rot_smooth_ex(me, in, NS, w3, 3, &o, out, &info), ROT_EINVAL);
        const double bad_tol[4] = {0.0, -1.0, D_NAN, D_INF};
        for (int j = 0; j < 4; j++) {
            rot_smooth_options_init(&o);
            o.tolerance = bad_tol[j];
            ck_assert_int_eq(rot_smooth_ex(me, in, NS, w3, 3, &o, out, &info), ROT_EINVAL);
        }
        rot_smooth_options_init(&o);
        o.max_iterations = 0;
        ck_assert_int_eq(rot_smooth_ex(me, in, NS, w3, 3, &o, out, &info), ROT_EINVAL);
        ck_assert(is_sent(out, sizeof out) && SENT_OK(info));
        ck_assert(memcmp(in, inc, sizeof in) == 0);
    }
    const int bad_m[2] = {-1, 3};
    for (int j = 0; j < 2; j++) {
        sent(out, sizeof out);
        ck_assert_int_eq(rot_smooth((rot_smooth_method)bad_m[j], in, NS, NULL, 3, out),
                         ROT_EINVAL);
        ck_assert(is_sent(out, sizeof out));
    }
    rot_smooth_options_init(NULL);
}
END_TEST

START_TEST(test_smooth_bad_values)
{
    rot_quat in[NS], out[NS];
    smooth_data(in);
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        /* weights: bad value at each position, all zero */
        for (int i = 0; i < 3; i++) {
            const double bad[4] = {-1.0, D_NAN, D_INF, -D_INF};
            for (int b = 0; b < 4; b++) {
                double w[3] = {1, 2, 1}, wc[3];
                w[i] = bad[b];
                memcpy(wc, w, sizeof w);
                sent(out, sizeof out);
                sent(&info, sizeof info);
                ck_assert_int_eq(rot_smooth_ex(me, in, NS, w, 3, NULL, out, &info), ROT_EDOM);
                ck_assert(is_sent(out, sizeof out) && SENT_OK(info));
                ck_assert(memcmp(w, wc, sizeof w) == 0);
            }
        }
        double wz[3] = {0, -0.0, 0};
        sent(out, sizeof out);
        ck_assert_int_eq(rot_smooth(me, in, NS, wz, 3, out), ROT_EDOM);
        ck_assert(is_sent(out, sizeof out));
        /* samples: NaN/Inf in each component, zero, at each position */
        for (int i = 0; i < NS; i++) {
            for (int b = 0; b < 4; b++) {
                for (int comp = 0; comp < 4; comp++) {
                    rot_quat qq[NS], qcp[NS];
                    memcpy(qq, in, sizeof in);
                    if (b == 3)
                        qq[i] = comp % 2 ? Q(0, 0, 0, 0) : Q(-0.0, -0.0, -0.0, -0.0);
                    else
                        *qc(&qq[i], comp) = BAD[b];
                    memcpy(qcp, qq, sizeof qq);
                    sent(out, sizeof out);
                    sent(&info, sizeof info);
                    ck_assert_msg(rot_smooth_ex(me, qq, NS, NULL, 3, NULL, out, &info) ==
                                      ROT_EDOM,
                                  "method %d sample %d bad %d comp %d", m, i, b, comp);
                    ck_assert(is_sent(out, sizeof out) && SENT_OK(info));
                    ck_assert(memcmp(qq, qcp, sizeof qq) == 0);
                }
            }
        }
        /* non-unit and subnormal samples are normalised first */
        rot_quat ref[NS], qs[NS], qr[NS];
        for (int i = 0; i < NS; i++) {
            double s = i % 3 == 0 ? 1e-300 : i % 3 == 1 ? -1e300 : 1e-310;
            qs[i] = Q(in[i].x * s, in[i].y * s, in[i].z * s, in[i].w * s);
            qr[i] = q_ref(qs[i], in[i], s);
        }
        ck_assert_int_eq(rot_smooth(me, qr, NS, NULL, 3, ref), ROT_OK);
        ck_assert_int_eq(rot_smooth(me, qs, NS, NULL, 3, out), ROT_OK);
        for (int i = 0; i < NS; i++)
            ck_assert_msg(t_quat_diff(&out[i], &ref[i]) < 1e-13, "method %d sample %d", m, i);
    }
}
END_TEST

/* A window whose truncated kernel has zero weight: ROT_EDOM at that window,
 * out[0 .. index-1] written, the rest untouched. */
START_TEST(test_smooth_zero_window)
{
    rot_quat in[NS], out[NS], ref[NS];
    smooth_data(in);
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        double w_left[3] = {1, 0, 0}; /* out[0] uses weights[1..2] = 0 */
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smooth_ex(me, in, NS, w_left, 3, NULL, out, &info), ROT_EDOM);
        ck_assert_uint_eq(info.index, 0);
        ck_assert(is_sent(out, sizeof out));
        double w_right[3] = {0, 0, 1}; /* out[NS-1] uses weights[0..1] = 0 */
        sent(out, sizeof out);
        ck_assert_int_eq(rot_smooth_ex(me, in, NS, w_right, 3, NULL, out, &info), ROT_EDOM);
        ck_assert_uint_eq(info.index, NS - 1);
        ck_assert(is_sent(&out[NS - 1], sizeof out[0]));
        for (int k = 0; k + 1 < NS; k++) {
            /* out[k] = in[k+1] (weight 1 on the right neighbour) */
            rot_quat u = in[k + 1];
            if (u.w < 0.0)
                u = Q(-u.x, -u.y, -u.z, -u.w);
            ck_assert_msg(t_quat_diff(&out[k], &u) < 1e-14, "method %d k %d", m, k);
        }
        /* widths larger than n are fine */
        ck_assert_int_eq(rot_smooth(me, in, NS, NULL, 2 * NS + 1, ref), ROT_OK);
        ck_assert_int_eq(rot_smooth(me, in, NS, NULL, 101, out), ROT_OK);
        ck_assert(memcmp(out, ref, sizeof out) == 0);
    }
}
END_TEST

/* Window rule and KARCHER non-convergence: out[0 .. index-1] written, the
 * rest (out[index] too) untouched. */
START_TEST(test_smooth_window_errors)
{
    rot_quat in[30], out[30];
    for (int i = 0; i < 30; i++)
        in[i] = rz(0.3 * i);
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        /* a box of 21 over a spin of 0.3 rad per sample fails at k = 1 */
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smooth_ex(SMOOTHS[m], in, 30, NULL, 21, NULL, out, &info),
                         ROT_EDEGENERATE);
        ck_assert_uint_eq(info.index, 1);
        ck_assert(unit_q(out[0]));
        ck_assert(is_sent(&out[1], sizeof out - sizeof out[0]));
    }
    rot_quat in2[NS];
    smooth_data(in2);
    rot_smooth_options o;
    rot_smooth_options_init(&o);
    o.max_iterations = 1;
    sent(out, sizeof out);
    sent(&info, sizeof info);
    rot_status st = rot_smooth_ex(ROT_SMOOTH_KARCHER, in2, NS, NULL, 5, &o, out, &info);
    ck_assert_int_eq(st, ROT_ENOCONV);
    ck_assert(info.index < NS);
    for (size_t k = 0; k < info.index; k++)
        ck_assert(unit_q(out[k]));
    ck_assert(is_sent(&out[info.index], (NS - info.index) * sizeof out[0]));
}
END_TEST

START_TEST(test_smooth_huge_width_box)
{
    /* Header: a box (weights NULL) of any width above 2n - 1, up to
     * SIZE_MAX, gives exactly the outputs of width 2n - 1 (here 2n + 1,
     * the same fully truncated windows); no allocation of that size. */
    rot_quat in[NS], out[NS], ref[NS];
    smooth_data(in);
    ck_assert_int_eq(rot_smooth(ROT_SMOOTH_QUAT, in, NS, NULL, 2 * NS + 1, ref), ROT_OK);
    const size_t widths[3] = {(SIZE_MAX / sizeof(rot_quat) + 1) | 1, SIZE_MAX / 2, SIZE_MAX};
    for (int j = 0; j < 3; j++) {
        ck_assert(widths[j] % 2 == 1);
        sent(out, sizeof out);
        rot_status st = rot_smooth(ROT_SMOOTH_QUAT, in, NS, NULL, widths[j], out);
        ck_assert_msg(st == ROT_OK, "width %zu: status %d", widths[j], st);
        ck_assert(memcmp(out, ref, sizeof out) == 0);
    }
}
END_TEST

static int child_smooth_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int m = 0; m < 3; m++) {
        rot_status st = rot_smooth(SMOOTHS[m], s.q, n, NULL, 3, s.out);
        if (st != ROT_EINVAL || !is_sent(s.out, 3 * sizeof(rot_quat))) {
            fprintf(stderr, "rot_smooth method %d n = %zu: status %d\n", m, n, st);
            ok = 0;
        }
    }
    return ok;
}

/* Odd widths whose weight array's byte count overflows. */
static size_t odd_huge(size_t n)
{
    return n % 2 ? n : n + 1;
}

static int child_smooth_width(size_t width)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    width = odd_huge(width);
    int ok = 1;
    for (int m = 0; m < 3; m++) {
        rot_status st = rot_smooth(SMOOTHS[m], s.q, 3, s.w, width, s.out);
        if (st != ROT_EINVAL || !is_sent(s.out, 3 * sizeof(rot_quat))) {
            fprintf(stderr, "rot_smooth method %d width = %zu: status %d\n", m, width, st);
            ok = 0;
        }
    }
    return ok;
}

START_TEST(test_smooth_huge)
{
    CHECK_HUGE(child_smooth_n, sizeof(rot_quat));
    /* Header: weights given with width * sizeof(double) overflowing is
     * ROT_EINVAL, before weights[] is read. */
    CHECK_HUGE(child_smooth_width, sizeof(double));
}
END_TEST

START_TEST(test_smooth_kernels)
{
    double w[5], wc[5];
    sent(w, sizeof w);
    ck_assert_int_eq(rot_smooth_kernel_box(5, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_binomial(5, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(5, 1.0, NULL), ROT_EINVAL);
    const size_t bad_w[3] = {0, 2, 4};
    for (int j = 0; j < 3; j++) {
        ck_assert_int_eq(rot_smooth_kernel_box(bad_w[j], w), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_kernel_binomial(bad_w[j], w), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_kernel_gaussian(bad_w[j], 1.0, w), ROT_EINVAL);
    }
    const double bad_s[5] = {0.0, -0.0, -1.0, D_NAN, D_INF};
    for (int j = 0; j < 5; j++)
        ck_assert_int_eq(rot_smooth_kernel_gaussian(5, bad_s[j], w), ROT_EDOM);
    ck_assert(is_sent(w, sizeof w));
    /* -Inf sigma too */
    ck_assert_int_eq(rot_smooth_kernel_gaussian(5, -D_INF, w), ROT_EDOM);
    ck_assert(is_sent(w, sizeof w));
    /* subnormal sigma: a delta at the centre, finite, sums to 1 */
    ck_assert_int_eq(rot_smooth_kernel_gaussian(5, D_SUB, w), ROT_OK);
    ck_assert(w[2] == 1.0 && w[0] == 0.0 && w[1] == 0.0 && w[3] == 0.0 && w[4] == 0.0);
    /* huge sigma: the box */
    ck_assert_int_eq(rot_smooth_kernel_gaussian(5, DBL_MAX, w), ROT_OK);
    for (int j = 0; j < 5; j++)
        ck_assert(fabs(w[j] - 0.2) < 1e-16);
    memcpy(wc, w, sizeof w);
    (void)wc;
}
END_TEST

static int child_kernel(size_t width)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    width = odd_huge(width);
    int ok = 1;
    sent(s.w, 3 * sizeof(double));
    rot_status st1 = rot_smooth_kernel_box(width, s.w);
    rot_status st2 = rot_smooth_kernel_binomial(width, s.w);
    rot_status st3 = rot_smooth_kernel_gaussian(width, 1.0, s.w);
    if (st1 != ROT_EINVAL || st2 != ROT_EINVAL || st3 != ROT_EINVAL ||
        !is_sent(s.w, 3 * sizeof(double))) {
        fprintf(stderr, "kernels width %zu: %d %d %d\n", width, st1, st2, st3);
        ok = 0;
    }
    return ok;
}

START_TEST(test_smooth_kernels_huge)
{
    /* Header: width * sizeof(double) overflowing size_t is ROT_EINVAL,
     * nothing written. */
    CHECK_HUGE(child_kernel, sizeof(double));
}
END_TEST

START_TEST(test_smoother_create)
{
    rot_smoother *s;
    double w3[3] = {1, 2, 1}, wc[3];
    memcpy(wc, w3, sizeof w3);
    rot_smooth_options o;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        sent(&s, sizeof s);
        ck_assert_int_eq(rot_smoother_create(me, w3, 3, NULL, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_create(me, w3, 0, NULL, &s), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_create(me, NULL, 2, NULL, &s), ROT_EINVAL);
        rot_smooth_options_init(&o);
        o.size = 0;
        ck_assert_int_eq(rot_smoother_create(me, w3, 3, &o, &s), ROT_EINVAL);
        rot_smooth_options_init(&o);
        o.tolerance = D_NAN;
        ck_assert_int_eq(rot_smoother_create(me, w3, 3, &o, &s), ROT_EINVAL);
        rot_smooth_options_init(&o);
        o.max_iterations = -3;
        ck_assert_int_eq(rot_smoother_create(me, w3, 3, &o, &s), ROT_EINVAL);
        for (int i = 0; i < 3; i++) {
            const double bad[4] = {-1.0, D_NAN, D_INF, -D_INF};
            for (int b = 0; b < 4; b++) {
                double w[3] = {1, 2, 1};
                w[i] = bad[b];
                ck_assert_int_eq(rot_smoother_create(me, w, 3, NULL, &s), ROT_EDOM);
            }
        }
        double wz[3] = {0, 0, 0};
        ck_assert_int_eq(rot_smoother_create(me, wz, 3, NULL, &s), ROT_EDOM);
        ck_assert(SENT_OK(s));
    }
    sent(&s, sizeof s);
    ck_assert_int_eq(rot_smoother_create((rot_smooth_method)3, w3, 3, NULL, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_create((rot_smooth_method)-1, w3, 3, NULL, &s), ROT_EINVAL);
    ck_assert(SENT_OK(s));
    ck_assert(memcmp(w3, wc, sizeof w3) == 0);
    rot_smoother_free(NULL);
    rot_smoother_reset(NULL);
}
END_TEST

START_TEST(test_smoother_push_flush)
{
    rot_quat in[NS];
    smooth_data(in);
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        rot_smoother *s, *ref;
        ck_assert_int_eq(rot_smoother_create(me, NULL, 3, NULL, &s), ROT_OK);
        ck_assert_int_eq(rot_smoother_create(me, NULL, 3, NULL, &ref), ROT_OK);
        rot_quat o, o2;
        size_t no, no2;
        rot_smooth_info info;
        sent(&o, sizeof o);
        sent(&no, sizeof no);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smoother_push(NULL, &in[0], &o, &no, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_push(s, NULL, &o, &no, &info), ROT_EINVAL);
        ck_assert(SENT_OK(info));
        ck_assert_int_eq(rot_smoother_push(s, NULL, &o, &no, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_push(s, &in[0], NULL, &no, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_push(s, &in[0], &o, NULL, NULL), ROT_EINVAL);
        ck_assert(SENT_OK(o) && SENT_OK(no));
        /* Interleave bad samples; they are not taken: the outputs equal
         * those of a smoother that never saw them. */
        for (int i = 0; i < NS; i++) {
            for (int b = 0; b < 4; b++) {
                rot_quat bad = b < 3 ? Q(0.1, BAD[b], 0.0, 1.0) : Q(-0.0, 0.0, -0.0, 0.0);
                rot_quat bc = bad;
                sent(&o, sizeof o);
                sent(&no, sizeof no);
                sent(&info, sizeof info);
                ck_assert_int_eq(rot_smoother_push(s, &bad, &o, &no, &info), ROT_EDOM);
                ck_assert(SENT_OK(o) && SENT_OK(no) && SENT_OK(info));
                ck_assert(memcmp(&bad, &bc, sizeof bad) == 0);
            }
            rot_quat qcopy = in[i];
            ck_assert_int_eq(rot_smoother_push(s, &in[i], &o, &no, NULL), ROT_OK);
            ck_assert_int_eq(rot_smoother_push(ref, &in[i], &o2, &no2, NULL), ROT_OK);
            ck_assert(memcmp(&qcopy, &in[i], sizeof qcopy) == 0);
            ck_assert_uint_eq(no, no2);
            if (no)
                ck_assert(memcmp(&o, &o2, sizeof o) == 0);
        }
        rot_quat fo[2], fo2[2];
        sent(&no, sizeof no);
        ck_assert_int_eq(rot_smoother_flush(NULL, fo, &no, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_flush(s, fo, NULL, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smoother_flush(s, NULL, &no, NULL), ROT_EINVAL); /* pending */
        ck_assert(SENT_OK(no));
        ck_assert_int_eq(rot_smoother_flush(s, fo, &no, NULL), ROT_OK);
        ck_assert_int_eq(rot_smoother_flush(ref, fo2, &no2, NULL), ROT_OK);
        ck_assert_uint_eq(no, 1);
        ck_assert(memcmp(fo, fo2, sizeof fo[0]) == 0);
        /* nothing pending: out may be NULL */
        ck_assert_int_eq(rot_smoother_flush(s, NULL, &no, NULL), ROT_OK);
        ck_assert_uint_eq(no, 0);
        rot_smoother_free(s);
        rot_smoother_free(ref);

        /* window error on push: weights {1, 0, 0} fail at output 0; the
         * sample is taken, the output skipped, out untouched. */
        double wl[3] = {1, 0, 0};
        ck_assert_int_eq(rot_smoother_create(me, wl, 3, NULL, &s), ROT_OK);
        ck_assert_int_eq(rot_smoother_push(s, &in[0], &o, &no, NULL), ROT_OK);
        ck_assert_uint_eq(no, 0);
        sent(&o, sizeof o);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_smoother_push(s, &in[1], &o, &no, &info), ROT_EDOM);
        ck_assert_uint_eq(no, 0);
        ck_assert_uint_eq(info.index, 0);
        ck_assert(SENT_OK(o));
        ck_assert_int_eq(rot_smoother_push(s, &in[2], &o, &no, &info), ROT_OK);
        ck_assert_uint_eq(no, 1);
        rot_smoother_free(s);
    }
}
END_TEST

/* rot_smoother_reset forgets the pushed samples: the outputs after a reset
 * are those of a new smoother; NULL is a no-op. */
START_TEST(test_smoother_reset)
{
    rot_quat in[NS];
    smooth_data(in);
    rot_smoother_reset(NULL);
    for (int m = 0; m < 3; m++) {
        rot_smoother *s, *ref;
        ck_assert_int_eq(rot_smoother_create(SMOOTHS[m], NULL, 5, NULL, &s), ROT_OK);
        ck_assert_int_eq(rot_smoother_create(SMOOTHS[m], NULL, 5, NULL, &ref), ROT_OK);
        rot_quat o, o2, junk = rx(2.5), fo[2], fo2[2];
        size_t no, no2;
        for (int i = 0; i < 4; i++)
            ck_assert_int_eq(rot_smoother_push(s, &junk, &o, &no, NULL), ROT_OK);
        rot_smoother_reset(s);
        for (int i = 0; i < NS; i++) {
            ck_assert_int_eq(rot_smoother_push(s, &in[i], &o, &no, NULL), ROT_OK);
            ck_assert_int_eq(rot_smoother_push(ref, &in[i], &o2, &no2, NULL), ROT_OK);
            ck_assert_uint_eq(no, no2);
            if (no)
                ck_assert(memcmp(&o, &o2, sizeof o) == 0);
        }
        ck_assert_int_eq(rot_smoother_flush(s, fo, &no, NULL), ROT_OK);
        ck_assert_int_eq(rot_smoother_flush(ref, fo2, &no2, NULL), ROT_OK);
        ck_assert_uint_eq(no, 2);
        ck_assert_uint_eq(no2, 2);
        ck_assert(memcmp(fo, fo2, sizeof fo) == 0);
        /* reset with nothing pushed: nothing pending afterwards */
        rot_smoother_reset(s);
        ck_assert_int_eq(rot_smoother_flush(s, NULL, &no, NULL), ROT_OK);
        ck_assert_uint_eq(no, 0);
        rot_smoother_free(s);
        rot_smoother_free(ref);
    }
}
END_TEST

static int child_smoother_width(size_t width)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    width = odd_huge(width);
    int ok = 1;
    for (int wn = 0; wn < 2; wn++) {
        rot_smoother *sm;
        sent(&sm, sizeof sm);
        rot_status st = rot_smoother_create(ROT_SMOOTH_QUAT, wn ? s.w : NULL, width, NULL, &sm);
        if (st != ROT_EINVAL || !SENT_OK(sm)) {
            fprintf(stderr, "rot_smoother_create weights %s width %zu: status %d\n",
                    wn ? "given" : "NULL", width, st);
            ok = 0;
        }
    }
    return ok;
}

START_TEST(test_smoother_huge)
{
    /* Header: a ring of 2 width quaternions whose byte count overflows is
     * ROT_EINVAL (weights NULL or given; weights[] not read). */
    CHECK_HUGE(child_smoother_width, sizeof(double));
}
END_TEST

/* ======================================================================
 * SE(3)
 * ==================================================================== */

static rot_pose P(rot_quat q, rot_vec3 t)
{
    rot_pose p = {q, t};
    return p;
}

/* Component i (0..6) of a pose. */
static double *pc(rot_pose *p, int i)
{
    return i < 4 ? qc(&p->q, i) : vc(&p->t, i - 4);
}

START_TEST(test_se3_from_mat4)
{
    rot_pose p0 = P(Q(0.1, 0.2, -0.3, 0.9), V(1, 2, 3)), out;
    rot_quat_normalize(&p0.q, &p0.q);
    rot_mat4 m0;
    rot_pose_to_mat4(&p0, &m0);
    sent(&out, sizeof out);
    ck_assert_int_eq(rot_pose_from_mat4(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_from_mat4(&m0, NULL), ROT_EINVAL);
    for (int b = 0; b < 3; b++) {
        for (int k = 0; k < 16; k++) {
            rot_mat4 m = m0, mc;
            m.m[k / 4][k % 4] = BAD[b];
            mc = m;
            ck_assert_msg(rot_pose_from_mat4(&m, &out) == ROT_EDOM, "entry %d bad %d", k, b);
            ck_assert(memcmp(&m, &mc, sizeof m) == 0);
        }
    }
    const double last[4][4] = {{0, 0, 0, 2}, {D_SUB, 0, 0, 1}, {0, 0, 1e-300, 1}, {0, 0, 0, 0}};
    for (int k = 0; k < 4; k++) {
        rot_mat4 m = m0;
        for (int j = 0; j < 4; j++)
            m.m[3][j] = last[k][j];
        ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
    }
    rot_mat4 ms = m0; /* scaled block */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            ms.m[i][j] *= 1.5;
    ck_assert_int_eq(rot_pose_from_mat4(&ms, &out), ROT_EDOM);
    ck_assert(SENT_OK(out));
    /* -0.0 in the last row is 0 */
    rot_mat4 mz = m0;
    mz.m[3][0] = mz.m[3][1] = mz.m[3][2] = -0.0;
    ck_assert_int_eq(rot_pose_from_mat4(&mz, &out), ROT_OK);
    ck_assert(t_quat_diff(&out.q, &p0.q) < 1e-15);
}
END_TEST

START_TEST(test_se3_exp_log)
{
    rot_twist xi = {V(1, 2, 3), V(0.1, -0.2, 0.3)}, ox;
    rot_pose p = P(Q(0.1, 0.2, -0.3, 0.9), V(1, 2, 3)), op;
    sent(&op, sizeof op);
    sent(&ox, sizeof ox);
    ck_assert_int_eq(rot_se3_exp(NULL, &op), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_exp(&xi, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_log(NULL, &ox), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_log(&p, NULL), ROT_EINVAL);
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 6; i++) {
            rot_twist x = xi, xc;
            *vc(i < 3 ? &x.rho : &x.phi, i % 3) = BAD[b];
            xc = x;
            ck_assert_int_eq(rot_se3_exp(&x, &op), ROT_EDOM);
            ck_assert(memcmp(&x, &xc, sizeof x) == 0);
        }
        for (int i = 0; i < 7; i++) {
            rot_pose pp = p, ppc;
            *pc(&pp, i) = BAD[b];
            ppc = pp;
            ck_assert_int_eq(rot_se3_log(&pp, &ox), ROT_EDOM);
            ck_assert(memcmp(&pp, &ppc, sizeof pp) == 0);
        }
    }
    rot_pose pz = P(Q(0, 0, 0, 0), V(1, 2, 3));
    ck_assert_int_eq(rot_se3_log(&pz, &ox), ROT_EDOM);
    pz.q = Q(-0.0, -0.0, -0.0, -0.0);
    ck_assert_int_eq(rot_se3_log(&pz, &ox), ROT_EDOM);
    ck_assert(SENT_OK(op) && SENT_OK(ox));
    /* non-unit q: normalised (any scale) */
    rot_twist r0, r1;
    const double scales[3] = {1e-300, -1e300, 1e-310};
    for (int s = 0; s < 3; s++) {
        rot_pose ps = p, pr = p;
        for (int i = 0; i < 4; i++)
            *pc(&ps, i) *= scales[s];
        pr.q = q_ref(ps.q, p.q, scales[s]);
        ck_assert_int_eq(rot_se3_log(&pr, &r0), ROT_OK);
        ck_assert_int_eq(rot_se3_log(&ps, &r1), ROT_OK);
        ck_assert(t_vec_diff(&r0.phi, &r1.phi) < 1e-14 && t_vec_diff(&r0.rho, &r1.rho) < 1e-13);
    }
    /* -0.0 / subnormal twist: identity rotation, t = rho bit for bit */
    rot_twist xz = {V(D_SUB, -0.0, 1.0), V(-0.0, D_SUB, 0.0)};
    ck_assert_int_eq(rot_se3_exp(&xz, &op), ROT_OK);
    ck_assert(op.q.w == 1.0 && op.t.x == D_SUB && op.t.z == 1.0);
}
END_TEST

START_TEST(test_se3_screw)
{
    rot_pose a = P(rz(0.2), V(1, 0, 0)), b = P(rx(0.5), V(0, 2, 0)), o;
    sent(&o, sizeof o);
    ck_assert_int_eq(rot_pose_interpolate_screw(NULL, &b, 0.5, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, NULL, 0.5, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, 0.5, NULL), ROT_EINVAL);
    for (int bb = 0; bb < 3; bb++) {
        ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, BAD[bb], &o), ROT_EDOM);
        for (int i = 0; i < 14; i++) {
            rot_pose x = a, y = b, xc, yc;
            *pc(i < 7 ? &x : &y, i % 7) = BAD[bb];
            xc = x;
            yc = y;
            /* at s = 0 and s = 1 too (the endpoint shortcuts) */
            const double ss[3] = {0.0, 0.5, 1.0};
            for (int k = 0; k < 3; k++)
                ck_assert_msg(rot_pose_interpolate_screw(&x, &y, ss[k], &o) == ROT_EDOM,
                              "comp %d bad %d s %g", i, bb, ss[k]);
            ck_assert(memcmp(&x, &xc, sizeof x) == 0 && memcmp(&y, &yc, sizeof y) == 0);
        }
    }
    rot_pose z = P(Q(0, 0, 0, 0), V(0, 0, 0));
    ck_assert_int_eq(rot_pose_interpolate_screw(&z, &b, 0.5, &o), ROT_EDOM);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &z, 0.0, &o), ROT_EDOM);
    ck_assert(SENT_OK(o));
}
END_TEST

/* ---- pose curves ---------------------------------------------------------- */

static void pose_data(double *t, rot_pose *k)
{
    for (int i = 0; i < NK; i++) {
        t[i] = 0.5 * i;
        rot_quat a = rz(0.3 * i), b = rx(0.1 * i);
        rot_quat_mul(&a, &b, &k[i].q);
        k[i].t = V(0.1 * i, 0.2 * i * i, -0.3 * i);
    }
}

START_TEST(test_pose_curve_create)
{
    double t[NK];
    rot_pose k[NK], kc[NK];
    pose_data(t, k);
    memcpy(kc, k, sizeof k);
    rot_pose_curve *c;
    rot_pose_curve_options o;
    for (int kk = 0; kk < 5; kk++) {
        rot_curve_kind kind = KINDS[kk];
        for (int mode = 0; mode < 2; mode++) {
            if (mode == ROT_POSE_SCREW && kind != ROT_CURVE_SLERP)
                continue;
            ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
            o.mode = (rot_pose_mode)mode;
            sent(&c, sizeof c);
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, NULL, k, NK, &o, &c), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, NULL, NK, &o, &c), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, NULL), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, 0, &o, &c), ROT_EINVAL);
            /* times: bad value at each position, duplicate, swapped */
            for (int i = 0; i < NK; i++) {
                for (int b = 0; b < 3; b++) {
                    double tt[NK];
                    memcpy(tt, t, sizeof t);
                    tt[i] = BAD[b];
                    ck_assert_msg(rot_pose_curve_create_ex(kind, tt, k, NK, &o, &c) == ROT_EDOM,
                                  "kind %d mode %d time %d bad %d", kk, mode, i, b);
                }
                if (i + 1 < NK) {
                    double tt[NK];
                    memcpy(tt, t, sizeof t);
                    tt[i + 1] = tt[i];
                    ck_assert_int_eq(rot_pose_curve_create_ex(kind, tt, k, NK, &o, &c), ROT_EDOM);
                    memcpy(tt, t, sizeof t);
                    tt[i] = t[i + 1];
                    tt[i + 1] = t[i];
                    ck_assert_int_eq(rot_pose_curve_create_ex(kind, tt, k, NK, &o, &c), ROT_EDOM);
                }
            }
            /* keys: bad value in each of the 7 components, zero q */
            for (int i = 0; i < NK; i++) {
                for (int b = 0; b < 4; b++) {
                    for (int comp = 0; comp < 7; comp++) {
                        rot_pose kk2[NK];
                        memcpy(kk2, k, sizeof k);
                        if (b == 3) {
                            if (comp > 1)
                                continue;
                            kk2[i].q = comp ? Q(0, 0, 0, 0) : Q(-0.0, -0.0, -0.0, -0.0);
                        } else {
                            *pc(&kk2[i], comp) = BAD[b];
                        }
                        ck_assert_msg(rot_pose_curve_create_ex(kind, t, kk2, NK, &o, &c) ==
                                          ROT_EDOM,
                                      "kind %d mode %d key %d bad %d comp %d", kk, mode, i, b,
                                      comp);
                    }
                }
            }
            ck_assert(SENT_OK(c));
            ck_assert(memcmp(k, kc, sizeof k) == 0);
        }
        /* options */
        sent(&c, sizeof c);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.version = 0;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_ENOTINIT);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.version = 0;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_ENOTINIT);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)2;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.end = (rot_curve_end)3;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.tangent = (rot_curve_tangent)-1;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.rotation.extrapolate = (rot_curve_extrapolate)7;
        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        if (kind != ROT_CURVE_SLERP) {
            ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
            o.mode = ROT_POSE_SCREW;
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EINVAL);
        }
        int uses_end = kind == ROT_CURVE_BEZIER || kind == ROT_CURVE_SQUAD ||
                       kind == ROT_CURVE_SPLINE;
        if (uses_end) {
            ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
            o.rotation.end = ROT_CURVE_END_PERIODIC;
            rot_pose k2[2] = {k[0], k[0]};
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k2, 2, &o, &c), ROT_EINVAL);
            /* periodic keys that do not close */
            ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EDOM);
        }
        for (int b = 0; b < 3; b++) {
            for (int i = 0; i < 3; i++) {
                ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
                *vc(&o.body_point, i) = BAD[b];
                ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c), ROT_EDOM);
                if (uses_end) {
                    for (int e = 0; e < 2; e++) {
                        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
                        o.rotation.end = ROT_CURVE_END_CLAMPED;
                        *vc(e ? &o.velocity_end : &o.velocity_start, i) = BAD[b];
                        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c),
                                         ROT_EDOM);
                        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
                        o.rotation.end = ROT_CURVE_END_CLAMPED;
                        *vc(e ? &o.rotation.omega_end : &o.rotation.omega_start, i) = BAD[b];
                        ck_assert_int_eq(rot_pose_curve_create_ex(kind, t, k, NK, &o, &c),
                                         ROT_EDOM);
                    }
                }
            }
        }
        ck_assert(SENT_OK(c));
    }
    sent(&c, sizeof c);
    ck_assert_int_eq(rot_pose_curve_create((rot_curve_kind)5, t, k, NK, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_curve_create((rot_curve_kind)-1, t, k, NK, &c), ROT_EINVAL);
    ck_assert(SENT_OK(c));
    ck_assert_int_eq(rot_pose_curve_options_init(NULL, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_EINVAL);
}
END_TEST

START_TEST(test_pose_curve_eval)
{
    double t[NK];
    rot_pose k[NK];
    pose_data(t, k);
    for (int mode = 0; mode < 2; mode++) {
        rot_pose_curve_options o;
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)mode;
        o.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_ERROR;
        rot_pose_curve *c;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, t, k, NK, &o, &c), ROT_OK);
        rot_pose p;
        rot_vec3 v, w;
        sent(&p, sizeof p);
        sent(&v, sizeof v);
        sent(&w, sizeof w);
        ck_assert_int_eq(rot_pose_curve_eval(NULL, 0.5, &p, &v, &w), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_eval(c, 0.5, NULL, &v, &w), ROT_EINVAL);
        for (int b = 0; b < 3; b++)
            ck_assert_int_eq(rot_pose_curve_eval(c, BAD[b], &p, &v, &w), ROT_EDOM);
        ck_assert_int_eq(rot_pose_curve_eval(c, nextafter(0.0, -1.0), &p, &v, &w), ROT_EDOM);
        ck_assert_int_eq(rot_pose_curve_eval(c, nextafter(2.0, 3.0), &p, &v, &w), ROT_EDOM);
        ck_assert(SENT_OK(p) && SENT_OK(v) && SENT_OK(w));
        ck_assert_int_eq(rot_pose_curve_eval(c, -0.0, &p, NULL, NULL), ROT_OK);

        /* eval_n */
        double tt[6] = {0.1, 1.9, 0.7, 0.7, 0.0, 2.0}, tc[6];
        memcpy(tc, tt, sizeof tt);
        rot_pose ps[6];
        rot_vec3 vs[6], ws[6];
        ck_assert_int_eq(rot_pose_curve_eval_n(NULL, NULL, 0, NULL, NULL, NULL), ROT_OK);
        sent(ps, sizeof ps);
        sent(vs, sizeof vs);
        sent(ws, sizeof ws);
        ck_assert_int_eq(rot_pose_curve_eval_n(NULL, tt, 6, ps, vs, ws), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_eval_n(c, NULL, 6, ps, vs, ws), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_curve_eval_n(c, tt, 6, NULL, vs, ws), ROT_EINVAL);
        for (int i = 0; i < 6; i++) {
            for (int b = 0; b < 4; b++) {
                double t2[6];
                memcpy(t2, tt, sizeof tt);
                t2[i] = b < 3 ? BAD[b] : -1.0;
                ck_assert_int_eq(rot_pose_curve_eval_n(c, t2, 6, ps, vs, ws), ROT_EDOM);
            }
        }
        ck_assert(is_sent(ps, sizeof ps) && is_sent(vs, sizeof vs) && is_sent(ws, sizeof ws));
        ck_assert_int_eq(rot_pose_curve_eval_n(c, tt, 6, ps, vs, ws), ROT_OK);
        ck_assert(memcmp(tt, tc, sizeof tt) == 0);
        for (int i = 0; i < 6; i++) {
            ck_assert_int_eq(rot_pose_curve_eval(c, tt[i], &p, &v, &w), ROT_OK);
            ck_assert(t_quat_diff(&p.q, &ps[i].q) < 1e-15 && t_vec_diff(&p.t, &ps[i].t) < 1e-14);
        }
        /* getters on a real curve */
        ck_assert_int_eq(rot_pose_curve_get_mode(c), mode);
        ck_assert_uint_eq(rot_pose_curve_key_count(c), NK);
        double d0, d1;
        rot_pose_curve_domain(c, &d0, &d1);
        ck_assert(d0 == 0.0 && d1 == 2.0);
        sent(&d0, sizeof d0);
        rot_pose_curve_domain(c, &d0, NULL);
        ck_assert(d0 == 0.0);
        rot_pose_curve_domain(c, NULL, &d1);
        ck_assert(d1 == 2.0);
        rot_pose_curve_free(c);
    }
    rot_pose_curve_free(NULL);
    ck_assert_int_eq(rot_pose_curve_get_mode(NULL), ROT_POSE_DECOUPLED);
    ck_assert_uint_eq(rot_pose_curve_key_count(NULL), 0);
    double t0, t1;
    sent(&t0, sizeof t0);
    sent(&t1, sizeof t1);
    rot_pose_curve_domain(NULL, &t0, &t1);
    ck_assert(SENT_OK(t0) && SENT_OK(t1));
}
END_TEST

/* EXTEND far outside the domain: ROT_ERANGE in both modes beyond
 * ROT_CURVE_EXTEND_MAX end-segment lengths (the rule of rot_curve_eval),
 * outputs untouched; eval_n checks all times first and writes nothing. */
START_TEST(test_pose_curve_extend_far)
{
    double t[NK];
    rot_pose k[NK];
    pose_data(t, k);
    for (int mode = 0; mode < 2; mode++) {
        rot_pose_curve_options o;
        ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
        o.mode = (rot_pose_mode)mode;
        o.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
        rot_pose_curve *c;
        ck_assert_int_eq(rot_pose_curve_create_ex(ROT_CURVE_SLERP, t, k, NK, &o, &c), ROT_OK);
        const double far = 2.0 + 1e9; /* 2e9 end-segment lengths */
        rot_pose p;
        rot_vec3 v, w;
        sent(&p, sizeof p);
        sent(&v, sizeof v);
        sent(&w, sizeof w);
        rot_status st1 = rot_pose_curve_eval(c, far, &p, &v, &w);
        ck_assert_msg(st1 == ROT_ERANGE, "mode %d: status %d", mode, st1);
        ck_assert(SENT_OK(p) && SENT_OK(v) && SENT_OK(w));
        ck_assert_int_eq(rot_pose_curve_eval(c, -far, &p, &v, &w), ROT_ERANGE);
        ck_assert(SENT_OK(p) && SENT_OK(v) && SENT_OK(w));
        /* within the bound: evaluated */
        ck_assert_int_eq(rot_pose_curve_eval(c, 2.0 + 0.25 * ROT_CURVE_EXTEND_MAX, &p, &v, &w),
                         ROT_OK);
        ck_assert(unit_q(p.q));
        /* eval_n with the far time after more than one internal chunk */
        double tt[70];
        rot_pose ps[70];
        rot_vec3 vs[70], ws[70];
        for (int i = 0; i < 70; i++)
            tt[i] = 0.02 * i;
        tt[69] = far;
        sent(ps, sizeof ps);
        sent(vs, sizeof vs);
        sent(ws, sizeof ws);
        rot_status st = rot_pose_curve_eval_n(c, tt, 70, ps, vs, ws);
        rot_pose_curve_free(c); /* before the assertions: no leak when they fail */
        ck_assert_int_eq(st, ROT_ERANGE);
        ck_assert_msg(is_sent(ps, sizeof ps) && is_sent(vs, sizeof vs) && is_sent(ws, sizeof ws),
                      "mode %d: status %d but outputs written", mode, st);
    }
}
END_TEST

/* Knot spacings below ROT_CURVE_MIN_SPACING: ROT_ERANGE in both modes,
 * *out untouched (header). */
START_TEST(test_pose_curve_spacing)
{
    rot_pose k[3];
    for (int i = 0; i < 3; i++) {
        k[i].q = rz(0.2 * i);
        k[i].t = V(i, 0, 0);
    }
    const double small[3] = {D_SUB, 1e-300, 0.5 * ROT_CURVE_MIN_SPACING};
    for (int kk = 0; kk < 5; kk++) {
        for (int mode = 0; mode < 2; mode++) {
            if (mode == ROT_POSE_SCREW && KINDS[kk] != ROT_CURVE_SLERP)
                continue;
            for (int j = 0; j < 3; j++) {
                double t[3] = {0.0, small[j], 1.0};
                rot_pose_curve_options o;
                ck_assert_int_eq(rot_pose_curve_options_init(&o, ROT_POSE_CURVE_OPTIONS_VERSION), ROT_OK);
                o.mode = (rot_pose_mode)mode;
                rot_pose_curve *c;
                sent(&c, sizeof c);
                rot_status st = rot_pose_curve_create_ex(KINDS[kk], t, k, 3, &o, &c);
                if (st == ROT_OK)
                    rot_pose_curve_free(c); /* before the assertion: no leak */
                ck_assert_msg(st == ROT_ERANGE, "kind %d mode %d spacing %g: status %d", kk,
                              mode, small[j], st);
                ck_assert(SENT_OK(c));
            }
        }
    }
}
END_TEST

static int child_pose_curve_create(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int k = 0; k < 5; k++) {
        rot_pose_curve *c;
        sent(&c, sizeof c);
        rot_status st = rot_pose_curve_create(KINDS[k], s.t, s.pose, n, &c);
        if (st != ROT_EINVAL || !SENT_OK(c)) {
            fprintf(stderr, "rot_pose_curve_create kind %d n = %zu: status %d\n", k, n, st);
            ok = 0;
        }
    }
    return ok;
}

static int child_pose_curve_eval_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_pose_curve *c = NULL;
    if (rot_pose_curve_create(ROT_CURVE_SPLINE, s.t, s.pose, 3, &c) != ROT_OK)
        return 0;
    rot_pose *out = (rot_pose *)(void *)s.out; /* 96 bytes: one pose */
    rot_status st = rot_pose_curve_eval_n(c, s.t, n, out, NULL, NULL);
    rot_pose_curve_free(c);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_pose_curve_eval_n n = %zu: status %d\n", n, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_pose_curve_huge_create)
{
    CHECK_HUGE(child_pose_curve_create, sizeof(rot_pose));
    CHECK_HUGE(child_pose_curve_create, sizeof(rot_quat));
}
END_TEST

START_TEST(test_pose_curve_huge_eval_n)
{
    /* Header: an n whose byte count (of the poses) overflows size_t is
     * ROT_EINVAL, before t[] is read. */
    CHECK_HUGE(child_pose_curve_eval_n, sizeof(rot_pose));
}
END_TEST

/* ---- pose smoothing and mean ------------------------------------------------ */

START_TEST(test_pose_smooth)
{
    rot_pose in[NS], inc[NS], out[NS], ref[NS];
    for (int i = 0; i < NS; i++) {
        rot_quat a = rz(0.1 * i), b = rx(0.02 * (i % 2));
        rot_quat_mul(&a, &b, &in[i].q);
        in[i].t = V(0.1 * i, 0.01 * i * i, 1.0);
    }
    memcpy(inc, in, sizeof in);
    double w3[3] = {1, 2, 1};
    rot_vec3 bp = V(0.1, 0.2, 0.3);
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = SMOOTHS[m];
        sent(out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_smooth(me, NULL, NS, w3, 3, &bp, NULL, out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 3, &bp, NULL, NULL, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth(me, in, 0, w3, 3, &bp, NULL, out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 0, &bp, NULL, out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 2, &bp, NULL, out, &info), ROT_EINVAL);
        rot_smooth_options o;
        rot_smooth_options_init(&o);
        o.size = 3;
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 3, &bp, &o, out, &info), ROT_EINVAL);
        for (int b = 0; b < 3; b++) {
            for (int i = 0; i < 3; i++) {
                rot_vec3 bb = bp;
                *vc(&bb, i) = BAD[b];
                ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 3, &bb, NULL, out, &info),
                                 ROT_EDOM);
                double w[3] = {1, 2, 1};
                w[i] = BAD[b];
                ck_assert_int_eq(rot_pose_smooth(me, in, NS, w, 3, &bp, NULL, out, &info),
                                 ROT_EDOM);
            }
            for (int k = 0; k < NS; k++) {
                for (int comp = 0; comp < 7; comp++) {
                    rot_pose x[NS];
                    memcpy(x, in, sizeof in);
                    *pc(&x[k], comp) = BAD[b];
                    ck_assert_msg(rot_pose_smooth(me, x, NS, w3, 3, &bp, NULL, out, &info) ==
                                      ROT_EDOM,
                                  "method %d pose %d comp %d bad %d", m, k, comp, b);
                }
            }
        }
        double wneg[3] = {1, -1, 1}, wz[3] = {0, 0, 0}, wl[3] = {1, 0, 0};
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, wneg, 3, NULL, NULL, out, &info), ROT_EDOM);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, wz, 3, NULL, NULL, out, &info), ROT_EDOM);
        rot_pose x[NS];
        memcpy(x, in, sizeof in);
        x[3].q = Q(0, 0, 0, 0);
        ck_assert_int_eq(rot_pose_smooth(me, x, NS, w3, 3, NULL, NULL, out, &info), ROT_EDOM);
        ck_assert(is_sent(out, sizeof out));
        /* a window of zero weight: nothing written to out (unlike
         * rot_smooth_ex), info->index names it */
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, wl, 3, NULL, NULL, out, &info), ROT_EDOM);
        ck_assert_uint_eq(info.index, 0);
        ck_assert(is_sent(out, sizeof out));
        ck_assert(memcmp(in, inc, sizeof in) == 0);
        /* out may alias in */
        ck_assert_int_eq(rot_pose_smooth(me, in, NS, w3, 3, &bp, NULL, ref, NULL), ROT_OK);
        ck_assert(memcmp(in, inc, sizeof in) == 0);
        memcpy(x, in, sizeof in);
        ck_assert_int_eq(rot_pose_smooth(me, x, NS, w3, 3, &bp, NULL, x, NULL), ROT_OK);
        ck_assert(memcmp(x, ref, sizeof x) == 0);
    }
    sent(out, sizeof out);
    ck_assert_int_eq(rot_pose_smooth((rot_smooth_method)3, in, NS, w3, 3, NULL, NULL, out, NULL),
                     ROT_EINVAL);
    ck_assert(is_sent(out, sizeof out));
}
END_TEST

static int child_pose_smooth_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_pose *out = (rot_pose *)(void *)s.out;
    rot_status st = rot_pose_smooth(ROT_SMOOTH_QUAT, s.pose, n, NULL, 3, NULL, NULL, out, NULL);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_pose_smooth n = %zu: status %d\n", n, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

static int child_pose_smooth_width(size_t width)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    width = odd_huge(width);
    rot_pose *out = (rot_pose *)(void *)s.out;
    rot_status st = rot_pose_smooth(ROT_SMOOTH_QUAT, s.pose, 3, s.w, width, NULL, NULL, out, NULL);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_pose_smooth width = %zu: status %d\n", width, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_pose_smooth_huge)
{
    CHECK_HUGE(child_pose_smooth_n, sizeof(rot_pose));
    CHECK_HUGE(child_pose_smooth_n, sizeof(rot_quat));
    /* An odd width whose weights' byte count overflows: ROT_EINVAL before
     * the 3-element weights array is read past (through rot_smooth_ex). */
    CHECK_HUGE(child_pose_smooth_width, sizeof(double));
}
END_TEST

START_TEST(test_pose_mean)
{
    rot_pose p[NM], pcp[NM], out;
    for (int i = 0; i < NM; i++) {
        rot_quat a = rz(0.1 * i), b = rx(0.05 * i);
        rot_quat_mul(&a, &b, &p[i].q);
        p[i].t = V(i, -i, 0.5 * i);
    }
    memcpy(pcp, p, sizeof p);
    rot_vec3 bp = V(0.3, 0.0, -0.1);
    rot_mean_info info;
    for (int m = 0; m < 4; m++) {
        rot_mean_method me = MEANS[m];
        sent(&out, sizeof out);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_mean(me, NULL, NULL, NM, &bp, NULL, &out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_mean(me, p, NULL, NM, &bp, NULL, NULL, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_mean(me, p, NULL, 0, &bp, NULL, &out, &info), ROT_EINVAL);
        rot_mean_options o;
        rot_mean_options_init(&o);
        o.max_iterations = 0;
        ck_assert_int_eq(rot_pose_mean(me, p, NULL, NM, &bp, &o, &out, &info), ROT_EINVAL);
        ck_assert(SENT_OK(info));
        for (int b = 0; b < 3; b++) {
            for (int i = 0; i < 3; i++) {
                rot_vec3 bb = bp;
                *vc(&bb, i) = BAD[b];
                ck_assert_int_eq(rot_pose_mean(me, p, NULL, NM, &bb, NULL, &out, &info),
                                 ROT_EDOM);
            }
            for (int k = 0; k < NM; k++) {
                double w[NM] = {1, 1, 1, 1};
                w[k] = BAD[b];
                ck_assert_int_eq(rot_pose_mean(me, p, w, NM, &bp, NULL, &out, &info), ROT_EDOM);
                for (int comp = 0; comp < 7; comp++) {
                    rot_pose x[NM];
                    memcpy(x, p, sizeof p);
                    *pc(&x[k], comp) = BAD[b];
                    ck_assert_msg(rot_pose_mean(me, x, NULL, NM, &bp, NULL, &out, &info) ==
                                      ROT_EDOM,
                                  "method %d pose %d comp %d bad %d", m, k, comp, b);
                }
            }
        }
        double wneg[NM] = {1, -1, 1, 1}, wz[NM] = {0, 0, 0, 0};
        ck_assert_int_eq(rot_pose_mean(me, p, wneg, NM, NULL, NULL, &out, NULL), ROT_EDOM);
        ck_assert_int_eq(rot_pose_mean(me, p, wz, NM, NULL, NULL, &out, NULL), ROT_EDOM);
        rot_pose x[NM];
        memcpy(x, p, sizeof p);
        x[2].q = Q(-0.0, 0, -0.0, 0);
        double w0[NM] = {1, 1, 0, 1};
        ck_assert_int_eq(rot_pose_mean(me, x, w0, NM, NULL, NULL, &out, NULL), ROT_EDOM);
        /* header: finite translations whose weighted sum overflows: ROT_EDOM */
        memcpy(x, p, sizeof p);
        x[0].t.x = DBL_MAX;
        x[1].t.x = DBL_MAX;
        ck_assert_int_eq(rot_pose_mean(me, x, NULL, NM, NULL, NULL, &out, NULL), ROT_EDOM);
        ck_assert(SENT_OK(out));
        ck_assert(memcmp(p, pcp, sizeof p) == 0);
        ck_assert_int_eq(rot_pose_mean(me, p, NULL, NM, &bp, NULL, &out, NULL), ROT_OK);
        ck_assert(memcmp(p, pcp, sizeof p) == 0);
    }
    sent(&out, sizeof out);
    ck_assert_int_eq(rot_pose_mean((rot_mean_method)4, p, NULL, NM, NULL, NULL, &out, NULL),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_mean((rot_mean_method)-1, p, NULL, NM, NULL, NULL, &out, NULL),
                     ROT_EINVAL);
    ck_assert(SENT_OK(out));
}
END_TEST

static int child_pose_mean(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    rot_pose *out = (rot_pose *)(void *)s.out;
    rot_status st = rot_pose_mean(ROT_MEAN_QUAT, s.pose, NULL, n, NULL, NULL, out, NULL);
    if (st != ROT_EINVAL)
        fprintf(stderr, "rot_pose_mean n = %zu: status %d\n", n, st);
    return st == ROT_EINVAL && is_sent(s.out, 3 * sizeof(rot_quat));
}

START_TEST(test_pose_mean_huge)
{
    /* Header: an n whose byte count overflows size_t is ROT_EINVAL, checked
     * before any array is read; both bounds (rot_pose and rot_quat) are
     * tried, since the rotations are copied into n quaternions. */
    CHECK_HUGE(child_pose_mean, sizeof(rot_pose));
    CHECK_HUGE(child_pose_mean, sizeof(rot_quat));
}
END_TEST

/* ======================================================================
 * Suite
 * ==================================================================== */

static Suite *contract_suite(void)
{
    Suite *s = suite_create("contract");
    TCase *tc;

    tc = tcase_create("core");
    tcase_add_test(tc, test_strerror_version);
    tcase_add_test(tc, test_core_void_bad_quat);
    tcase_add_test(tc, test_core_void_nonunit);
    tcase_add_test(tc, test_core_void_bad_rotvec);
    tcase_add_test(tc, test_core_void_propagation);
    tcase_add_test(tc, test_null_void_double);
    tcase_add_test(tc, test_void_identities_and_poses);
    tcase_add_test(tc, test_core_null);
    tcase_add_test(tc, test_core_nonfinite);
    tcase_add_test(tc, test_core_zero);
    tcase_add_test(tc, test_core_nonunit);
    tcase_add_test(tc, test_core_nonrotation);
    tcase_add_test(tc, test_core_euler_enums);
    suite_add_tcase(s, tc);

    tc = tcase_create("slerp");
    tcase_add_test(tc, test_slerp_bad_values);
    tcase_add_test(tc, test_slerp_null);
    tcase_add_test(tc, test_slerp_mat3);
    tcase_add_test(tc, test_slerp_n);
    tcase_add_test(tc, test_slerp_n_huge);
    suite_add_tcase(s, tc);

    tc = tcase_create("curve");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_curve_create_args);
    tcase_add_test(tc, test_curve_create_times);
    tcase_add_test(tc, test_curve_create_keys);
    tcase_add_test(tc, test_curve_create_end_conditions);
    tcase_add_test(tc, test_curve_spacing);
    tcase_add_test(tc, test_curve_eval);
    tcase_add_test(tc, test_curve_eval_n);
    tcase_add_test(tc, test_curve_null_getters);
    tcase_add_test(tc, test_curve_huge_create);
    tcase_add_test(tc, test_curve_huge_eval_n);
    suite_add_tcase(s, tc);

    tc = tcase_create("mean");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_mean_args);
    tcase_add_test(tc, test_mean_weights);
    tcase_add_test(tc, test_mean_weight_scale);
    tcase_add_test(tc, test_mean_samples);
    tcase_add_test(tc, test_mean_initial);
    tcase_add_test(tc, test_mean_degenerate);
    tcase_add_test(tc, test_mean_enoconv);
    tcase_add_test(tc, test_mean_huge);
    suite_add_tcase(s, tc);

    tc = tcase_create("smooth");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_smooth_args);
    tcase_add_test(tc, test_smooth_bad_values);
    tcase_add_test(tc, test_smooth_zero_window);
    tcase_add_test(tc, test_smooth_window_errors);
    tcase_add_test(tc, test_smooth_huge_width_box);
    tcase_add_test(tc, test_smooth_huge);
    tcase_add_test(tc, test_smooth_kernels);
    tcase_add_test(tc, test_smooth_kernels_huge);
    tcase_add_test(tc, test_smoother_create);
    tcase_add_test(tc, test_smoother_push_flush);
    tcase_add_test(tc, test_smoother_reset);
    tcase_add_test(tc, test_smoother_huge);
    suite_add_tcase(s, tc);

    tc = tcase_create("se3");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_se3_from_mat4);
    tcase_add_test(tc, test_se3_exp_log);
    tcase_add_test(tc, test_se3_screw);
    tcase_add_test(tc, test_pose_curve_create);
    tcase_add_test(tc, test_pose_curve_eval);
    tcase_add_test(tc, test_pose_curve_extend_far);
    tcase_add_test(tc, test_pose_curve_spacing);
    tcase_add_test(tc, test_pose_curve_huge_create);
    tcase_add_test(tc, test_pose_curve_huge_eval_n);
    tcase_add_test(tc, test_pose_smooth);
    tcase_add_test(tc, test_pose_smooth_huge);
    tcase_add_test(tc, test_pose_mean);
    tcase_add_test(tc, test_pose_mean_huge);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return t_run_suite(contract_suite());
}
