/*
 * fpenv.h -- floating-point build settings the rotkit sources rely on; not
 * installed. Included first by internal.h, so every library source sees it.
 *
 * Contraction. A fused multiply-add rounds once where the source rounds
 * twice, so whether a*b+c is contracted changes results in the last bits,
 * and differently per compiler, flags and target (-march=native on an FMA
 * machine). The build passes -ffp-contract=off (GCC, Clang) or /fp:precise
 * (MSVC) to the library; the pragma below says the same to compilers that
 * honour it. GCC ignores the standard pragma (and warns about it under
 * -Wall), so it is given to Clang only and GCC relies on the flag.
 *
 * Fast math. -ffast-math (or -ffinite-math-only alone) is refused: it
 *  - lets the compiler assume there are no NaNs or infinities, so the
 *    library's isfinite()/isnan() input checks fold to "true" and
 *    non-finite input is no longer reported as ROT_EDOM;
 *  - reassociates and contracts arithmetic, which breaks the exact
 *    guarantees (curves pass through their keys at the endpoints,
 *    identity in gives identity out) and makes batch evaluation
 *    bit-different from the streaming/one-at-a-time paths.
 *
 * SIMD. The build defines ROTKIT_NO_SIMD (CMake option ROTKIT_SIMD=OFF) to
 * ask for the portable scalar code paths only: SIMD code must be guarded by
 * #if !defined(ROTKIT_NO_SIMD) in addition to its ISA test (__SSE2__,
 * __ARM_NEON, ...). Results must not depend on the choice. Nothing is
 * defined here for it.
 */
#ifndef ROTKIT_FPENV_H
#define ROTKIT_FPENV_H

#if defined(__FAST_MATH__)
#error "rotkit must not be built with -ffast-math: it folds away the NaN/Inf input checks, breaks the exact endpoint and identity guarantees, and makes batch results differ from the streaming ones (see src/fpenv.h)"
#endif
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "rotkit must not be built with -ffinite-math-only (part of -ffast-math): it folds away the NaN/Inf input checks the API promises (see src/fpenv.h)"
#endif

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

#endif /* ROTKIT_FPENV_H */
