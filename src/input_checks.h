/*
 * input_checks.h -- argument checks shared by the timed smoothers (not
 * installed): byte ranges that overlap, rotations a smoother can take,
 * timestamps in order. One copy, so that every function refuses the same
 * inputs with the same code.
 */
#ifndef ROTKIT_INPUT_CHECKS_H
#define ROTKIT_INPUT_CHECKS_H

#include "internal.h"

/* The byte ranges [a, a + na) and [b, b + nb) share a byte. */
static inline int rot_i_bytes_overlap(const void *a, size_t na, const void *b, size_t nb)
{
    uintptr_t a0 = (uintptr_t)a, a1 = a0 + na, b0 = (uintptr_t)b, b1 = b0 + nb;
    return a0 < b1 && b0 < a1;
}

/* q is finite and not zero (exactly what rot_i_quat_normalize accepts). */
static inline int rot_i_quat_usable(const rot_quat *q)
{
    return rot_i_isfinite_quat(q) && !(q->x == 0.0 && q->y == 0.0 && q->z == 0.0 && q->w == 0.0);
}

/* t[0 .. n-1] finite and non-decreasing (repeated times allowed). */
static inline int rot_i_times_ok(const double *t, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(t[k]))
            return 0;
        if (k > 0 && t[k] < t[k - 1])
            return 0;
    }
    return 1;
}

#endif /* ROTKIT_INPUT_CHECKS_H */
