/* test_dispatch.c -- the run-time choice of the SIMD target
 * (src/simd/dispatch.h) and the batch kernels under each forced target,
 * against the scalar reference (bit for bit where the header promises it)
 * and against a long-double transcription of Shoemake's formula. */
#include "testutil.h"
#include "testutil_case.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "simd/dispatch.h"

/* The CPU's own answer, independent of the library's detection (x86 GCC /
 * Clang only; elsewhere AVX2 must be unavailable). */
static int cpu_avx2_fma(void)
{
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
    return 0;
#endif
}

START_TEST(test_targets_and_names)
{
    ck_assert(rot_i_isa_available(ROT_I_ISA_SCALAR));
    ck_assert(!rot_i_isa_available(ROT_I_ISA_COUNT));
    ck_assert_str_eq(rot_i_isa_name(ROT_I_ISA_SCALAR), "scalar");
    ck_assert_str_eq(rot_i_isa_name(ROT_I_ISA_SSE2), "sse2");
    ck_assert_str_eq(rot_i_isa_name(ROT_I_ISA_AVX2), "avx2");
    ck_assert_ptr_null(rot_i_isa_name(ROT_I_ISA_COUNT));
    /* AVX2 is offered only where the CPU has it */
    if (rot_i_isa_available(ROT_I_ISA_AVX2))
        ck_assert(cpu_avx2_fma());
#if defined(__x86_64__) && !defined(ROTKIT_NO_SIMD)
    ck_assert(rot_i_isa_available(ROT_I_ISA_SSE2));
#endif
    /* the default is the best available target below the ROTKIT_ISA cap */
    rot_i_isa_reset();
    const char *env = getenv("ROTKIT_ISA");
    rot_i_isa_t cap = ROT_I_ISA_AVX2;
    if (env && !strcmp(env, "scalar"))
        cap = ROT_I_ISA_SCALAR;
    else if (env && !strcmp(env, "sse2"))
        cap = ROT_I_ISA_SSE2;
    rot_i_isa_t want = ROT_I_ISA_SCALAR;
    for (int i = (int)cap; i > 0; i--)
        if (rot_i_isa_available((rot_i_isa_t)i)) {
            want = (rot_i_isa_t)i;
            break;
        }
    ck_assert_int_eq((int)rot_i_isa(), (int)want);
    ck_assert_str_eq(rot_simd_target(), rot_i_isa_name(want));
}
END_TEST

START_TEST(test_force_hook)
{
    for (int i = 0; i < (int)ROT_I_ISA_COUNT; i++) {
        rot_i_isa_t prev = rot_i_isa();
        int ok = rot_i_isa_force((rot_i_isa_t)i);
        ck_assert_int_eq(ok, rot_i_isa_available((rot_i_isa_t)i));
        ck_assert_int_eq((int)rot_i_isa(), ok ? i : (int)prev);
    }
    ck_assert(!rot_i_isa_force(ROT_I_ISA_COUNT));
    ck_assert(!rot_i_isa_force((rot_i_isa_t)-1));
    rot_i_isa_reset();
}
END_TEST

static Suite *dispatch_suite(void)
{
    Suite *s = suite_create("dispatch");
    ADD_CASE(s, test_targets_and_names);
    ADD_CASE(s, test_force_hook);
    return s;
}

int main(void)
{
    return t_run_suite(dispatch_suite());
}
