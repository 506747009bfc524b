/*
 * simd/dispatch.c -- the run-time choice of the batch kernels' target (see
 * simd/dispatch.h).
 *
 * The choice is a pure function of the CPU and of ROTKIT_ISA, so threads
 * racing through the first call all compute the same value and store it:
 * a relaxed atomic int is enough (no lock, no once-flag). 0 means "not
 * chosen yet"; the stored value is the target + 1.
 */
#include "fpenv.h"

#include "rotkit.h"
#include "simd/dispatch.h"

#include <stdlib.h>
#include <string.h>

#if defined(__STDC_NO_ATOMICS__)
/* No C11 atomics (old MSVC): a plain int; the race is benign there (an
 * aligned int store is atomic on every platform rotkit builds for, and
 * every racer stores the same value). */
static volatile int isa_state;
#define ISA_LOAD() (isa_state)
#define ISA_STORE(v) (isa_state = (v))
#else
#include <stdatomic.h>
static atomic_int isa_state;
#define ISA_LOAD() atomic_load_explicit(&isa_state, memory_order_relaxed)
#define ISA_STORE(v) atomic_store_explicit(&isa_state, (v), memory_order_relaxed)
#endif

static const char *const isa_names[ROT_I_ISA_COUNT] = {"scalar", "sse2", "avx2"};

const char *rot_i_isa_name(rot_i_isa_t isa)
{
    if ((int)isa < 0 || (int)isa >= (int)ROT_I_ISA_COUNT)
        return NULL;
    return isa_names[isa];
}

/* The CPU side: AVX2 and FMA supported by the processor and the OS (the
 * compiler's cpu-model support checks OSXSAVE/XCR0 for the AVX state). */
static int cpu_has_avx2_fma(void)
{
#if ROT_I_BUILD_AVX2 && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
    return 0;
#endif
}

int rot_i_isa_available(rot_i_isa_t isa)
{
    switch (isa) {
    case ROT_I_ISA_SCALAR:
        return 1;
    case ROT_I_ISA_SSE2:
        return ROT_I_BUILD_SSE2;
    case ROT_I_ISA_AVX2:
        return cpu_has_avx2_fma();
    case ROT_I_ISA_COUNT:
        return 0;
    }
    return 0;
}

static rot_i_isa_t isa_best_up_to(rot_i_isa_t cap)
{
    for (int i = (int)cap; i > 0; i--)
        if (rot_i_isa_available((rot_i_isa_t)i))
            return (rot_i_isa_t)i;
    return ROT_I_ISA_SCALAR;
}

static rot_i_isa_t isa_choose(void)
{
    rot_i_isa_t cap = ROT_I_ISA_AVX2;
    const char *env = getenv("ROTKIT_ISA");
    if (env) {
        for (int i = 0; i < (int)ROT_I_ISA_COUNT; i++)
            if (!strcmp(env, isa_names[i]))
                cap = (rot_i_isa_t)i;
    }
    return isa_best_up_to(cap);
}

rot_i_isa_t rot_i_isa(void)
{
    int s = ISA_LOAD();
    if (s == 0) {
        s = (int)isa_choose() + 1;
        ISA_STORE(s);
    }
    return (rot_i_isa_t)(s - 1);
}

int rot_i_isa_force(rot_i_isa_t isa)
{
    if ((int)isa < 0 || (int)isa >= (int)ROT_I_ISA_COUNT || !rot_i_isa_available(isa))
        return 0;
    ISA_STORE((int)isa + 1);
    return 1;
}

void rot_i_isa_reset(void)
{
    ISA_STORE(0);
}

const char *rot_simd_target(void)
{
    return isa_names[rot_i_isa()];
}
