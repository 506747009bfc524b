/*
 * simd/dispatch.h -- run-time choice of the instruction-set target of the
 * batch kernels (not installed). One choice per process, made once at the
 * first call of rot_i_isa() (thread-safe), read by every kernel table.
 *
 * Targets (ordered: each one's CPU requirements include the previous'):
 *   ROT_I_ISA_SCALAR  portable C, always built and always available: the
 *                     reference every other target is tested against
 *   ROT_I_ISA_SSE2    x86-64 baseline (2 double lanes); built when the
 *                     library is compiled for x86 with SIMD on
 *   ROT_I_ISA_AVX2    AVX2 + FMA (4 double lanes); built on x86-64 with GCC
 *                     or Clang (files in ROTKIT_AVX2_SOURCES get -mavx2
 *                     -mfma), chosen when the CPU (and OS) supports both
 *
 * How it is chosen: the best available target, unless the environment
 * variable ROTKIT_ISA (read once, at the first call) names one of
 * "scalar", "sse2", "avx2": then that one, or the best available below it
 * when it is not available on this build/CPU. Any other value (or
 * "auto") means the default. rot_i_isa_force() (the test hook) overrides
 * both until the next force.
 *
 * Rules for a kernel file of a target (src/simd/<module>_<isa>.c):
 *  - it may only be called when rot_i_isa() returns that target (or a
 *    later one);
 *  - headers it includes must only define static inline functions (a
 *    non-static inline compiled with -mavx2 could be picked by the linker
 *    for every caller);
 *  - contraction stays off (-ffp-contract=off comes from rotkit_fp): an FMA
 *    is only where the source writes one with an intrinsic, and then the
 *    result differs from the scalar reference, which the module's header
 *    contract must say (the slerp kernels use none: their bits are the
 *    scalar reference's on every target).
 *
 * Usage, for a module with a batch kernel:
 *     switch (rot_i_isa()) {
 *     case ROT_I_ISA_AVX2: rot_i_foo_avx2(...); break;
 *     case ROT_I_ISA_SSE2: rot_i_foo_sse2(...); break;
 *     case ROT_I_ISA_SCALAR: case ROT_I_ISA_COUNT: rot_i_foo_scalar(...); break;
 *     }
 * with the _avx2 / _sse2 calls (and declarations) under #if
 * ROT_I_BUILD_AVX2 / ROT_I_BUILD_SSE2, falling through to the scalar call
 * otherwise: rot_i_isa() never returns a target that is not built.
 */
#ifndef ROTKIT_SIMD_DISPATCH_H
#define ROTKIT_SIMD_DISPATCH_H

/* Which targets' files are compiled into this build. ROT_I_BUILD_AVX2 is
 * set by CMake (ROTKIT_HAVE_AVX2 on the library's objects) because it
 * needs the per-file flags; SSE2 follows the compiler's own baseline. */
#if !defined(ROTKIT_NO_SIMD) && !defined(ROTKIT_NO_SSE2) && \
    (defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2))
#define ROT_I_BUILD_SSE2 1
#else
#define ROT_I_BUILD_SSE2 0
#endif
#if !defined(ROTKIT_NO_SIMD) && defined(ROTKIT_HAVE_AVX2) && ROT_I_BUILD_SSE2
#define ROT_I_BUILD_AVX2 1
#else
#define ROT_I_BUILD_AVX2 0
#endif

typedef enum rot_i_isa_t {
    ROT_I_ISA_SCALAR = 0,
    ROT_I_ISA_SSE2 = 1,
    ROT_I_ISA_AVX2 = 2,
    ROT_I_ISA_COUNT = 3 /* not a target */
} rot_i_isa_t;

/* The target in use (chosen at the first call; thread-safe, cheap: one
 * relaxed atomic load after that). */
rot_i_isa_t rot_i_isa(void);

/* 1 when target isa is built into the library and the CPU supports it. */
int rot_i_isa_available(rot_i_isa_t isa);

/* Test hook: use isa from now on (every thread). Returns 0 and changes
 * nothing when isa is not available (or not a target). Not for concurrent
 * use with running kernels of other threads (they may see either target,
 * each call one of them). */
int rot_i_isa_force(rot_i_isa_t isa);

/* Back to the default choice (ROTKIT_ISA re-read), for tests. */
void rot_i_isa_reset(void);

/* "scalar", "sse2", "avx2" (NULL for ROT_I_ISA_COUNT or out of range). */
const char *rot_i_isa_name(rot_i_isa_t isa);

#endif /* ROTKIT_SIMD_DISPATCH_H */
