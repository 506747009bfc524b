/*
 * curve_kinds.h -- the kind loops of the curve tests (tests/test_curve.c,
 * tests/test_pose_curve.c): one copy.
 *
 * FOR_KEY_KINDS(k) runs over the kinds that rot_curve_create builds from
 * keys alone and that are continuous: STEP (piecewise constant), HERMITE
 * and GLTF_CUBICSPLINE (per-key data through their own creators) have tests
 * of their own. FOR_KINDS_WITH_STEP(k) adds STEP, where its behaviour fits
 * (bad input, options, identical keys, eval_n == eval, memory; not the
 * continuity checks, nor the pose translation-rule table, whose AUTO rule
 * for STEP is the internal step rule: tests/test_curve_gltf.c tests pose
 * curves of kind STEP).
 */
#ifndef ROTKIT_TEST_CURVE_KINDS_H
#define ROTKIT_TEST_CURVE_KINDS_H

#include "rotkit.h"

static inline int kind_from_keys(int k)
{
    return k != ROT_CURVE_STEP && k != ROT_CURVE_HERMITE && k != ROT_CURVE_GLTF_CUBICSPLINE;
}

static inline int kind_from_keys_or_step(int k)
{
    return kind_from_keys(k) || k == ROT_CURVE_STEP;
}

#define FOR_KEY_KINDS(k)                          \
    for (int k = 0; k < ROT_CURVE_KIND_COUNT; k++) \
        if (!kind_from_keys(k)) {                  \
        } else

#define FOR_KINDS_WITH_STEP(k)                     \
    for (int k = 0; k < ROT_CURVE_KIND_COUNT; k++) \
        if (!kind_from_keys_or_step(k)) {          \
        } else

#endif /* ROTKIT_TEST_CURVE_KINDS_H */
