/* fuzz_input.h -- reading typed values off the fuzzer's byte string. */
#ifndef ROTKIT_FUZZ_INPUT_H
#define ROTKIT_FUZZ_INPUT_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct fz { const uint8_t *p; size_t left; } fz;

static inline uint8_t fz_byte(fz *f)
{
    if (!f->left)
        return 0;
    f->left--;
    return *f->p++;
}

static inline double fz_double(fz *f)
{
    double d = 0;
    size_t k = f->left < 8 ? f->left : 8;
    memcpy(&d, f->p, k);
    f->p += k;
    f->left -= k;
    return d;
}

/* A double that is finite more often than not: one byte picks raw bits or
 * a value in a range that matters to the library. */
static inline double fz_value(fz *f)
{
    uint8_t mode = fz_byte(f);
    double d = fz_double(f);
    if (mode < 128 || !isfinite(d))
        return d;
    return fmod(d, 8.0);
}

static inline int fz_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

#define FZ_REQUIRE(c) \
    do {              \
        if (!(c))     \
            abort();  \
    } while (0)

#endif
