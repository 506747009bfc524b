/* testutil_ext.h -- double-double arithmetic for reference computations.
 *
 * A dd is an unevaluated sum hi + lo of two doubles with |lo| <= ulp(hi)/2:
 * about 106 bits of significand on every platform (no long double needed).
 * The building blocks are error-free transformations: two_sum (Knuth) and
 * two_prod through fma(), which is exact by definition (one rounding of
 * the exact a*b + c), so they hold under any -ffp-contract setting. The
 * algorithms are those of Dekker (1971), Hida, Li and Bailey's QD library
 * (the "accurate" addition and division) and Muller et al., "Handbook of
 * Floating-Point Arithmetic".
 *
 * Relative error of one operation: add/sub/mul/div/sqrt within a few units
 * of 2^-104; sin and cos after a reduction by a triple-double pi/2 (so that
 * sin near a multiple of pi keeps its relative accuracy) and a Taylor
 * series in dd; atan2 by Newton's method on x sin(t) - y cos(t) = 0 from
 * libm's double atan2, with dd sin and cos (two steps: 53 -> 106 bits; the
 * result depends on the dd sin/cos only, not on the starting point).
 * Every function is checked against mpmath values in test_accuracy.c
 * (test dd_reference).
 *
 * Range: as double (no rescaling inside): callers keep squares of their
 * values within the double range (see dd_ldexp). */
#ifndef ROTKIT_TESTUTIL_EXT_H
#define ROTKIT_TESTUTIL_EXT_H

#include <math.h>

typedef struct dd { double hi, lo; } dd;

static inline dd dd_make(double hi, double lo)
{
    dd r = {hi, lo};
    return r;
}

static inline dd dd_d(double x)
{
    return dd_make(x, 0.0);
}

/* s + e = a + b exactly (any a, b). */
static inline dd dd_two_sum(double a, double b)
{
    double s = a + b, bb = s - a;
    return dd_make(s, (a - (s - bb)) + (b - bb));
}

/* s + e = a + b exactly, for |a| >= |b| (or a == 0). */
static inline dd dd_fast_two_sum(double a, double b)
{
    double s = a + b;
    return dd_make(s, b - (s - a));
}

/* p + e = a * b exactly (barring underflow of e). */
static inline dd dd_two_prod(double a, double b)
{
    double p = a * b;
    return dd_make(p, fma(a, b, -p));
}

static inline dd dd_neg(dd a)
{
    return dd_make(-a.hi, -a.lo);
}

static inline dd dd_add(dd a, dd b)
{
    dd s = dd_two_sum(a.hi, b.hi), t = dd_two_sum(a.lo, b.lo);
    s.lo += t.hi;
    s = dd_fast_two_sum(s.hi, s.lo);
    s.lo += t.lo;
    return dd_fast_two_sum(s.hi, s.lo);
}

static inline dd dd_sub(dd a, dd b)
{
    return dd_add(a, dd_neg(b));
}

static inline dd dd_mul(dd a, dd b)
{
    dd p = dd_two_prod(a.hi, b.hi);
    p.lo += a.hi * b.lo + a.lo * b.hi;
    return dd_fast_two_sum(p.hi, p.lo);
}

static inline dd dd_sqr(dd a)
{
    return dd_mul(a, a);
}

/* a * b for a double b. */
static inline dd dd_muld(dd a, double b)
{
    return dd_mul(a, dd_d(b));
}

/* a * 2^e, exact (barring overflow and underflow). */
static inline dd dd_ldexp(dd a, int e)
{
    return dd_make(ldexp(a.hi, e), ldexp(a.lo, e));
}

static inline dd dd_div(dd a, dd b)
{
    double q1 = a.hi / b.hi;
    dd r = dd_sub(a, dd_muld(b, q1));
    double q2 = r.hi / b.hi;
    r = dd_sub(r, dd_muld(b, q2));
    double q3 = r.hi / b.hi;
    dd q = dd_fast_two_sum(q1, q2);
    return dd_add(q, dd_d(q3));
}

static inline dd dd_divd(dd a, double b)
{
    return dd_div(a, dd_d(b));
}

/* sqrt(a) for a >= 0: one Newton step from the double square root. */
static inline dd dd_sqrt(dd a)
{
    if (a.hi <= 0.0)
        return dd_d(0.0);
    double q = sqrt(a.hi);
    dd r = dd_sub(a, dd_two_prod(q, q));
    return dd_add(dd_d(q), dd_d(r.hi / (2.0 * q)));
}

/* The nearest double (hi is that for a normalised dd). */
static inline double dd_to_d(dd a)
{
    return a.hi + a.lo;
}

static inline int dd_lt(dd a, dd b)
{
    return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo);
}

static inline dd dd_abs(dd a)
{
    return a.hi < 0.0 || (a.hi == 0.0 && a.lo < 0.0) ? dd_neg(a) : a;
}

static inline dd dd_max(dd a, dd b)
{
    return dd_lt(a, b) ? b : a;
}

static inline dd dd_min(dd a, dd b)
{
    return dd_lt(b, a) ? b : a;
}

/* pi and pi/2 (mpmath, 300 bits): the triple-double pi/2 reduces arguments
 * to sin/cos without losing the relative accuracy near multiples of pi. */
#define DD_PI_2_HI 0x1.921fb54442d18p+0
#define DD_PI_2_MID 0x1.1a62633145c07p-54
#define DD_PI_2_LO (-0x1.f1976b7ed8fbcp-110)

static inline dd dd_pi(void)
{
    return dd_make(0x1.921fb54442d18p+1, 0x1.1a62633145c07p-53);
}

/* sin(r) and cos(r) for |r| <= pi/4 + a little, Taylor series in Horner
 * form to r^29 / r^28 (truncation below 2^-120 relative). */
static inline void dd_sincos_small(dd r, dd *s, dd *c)
{
    dd r2 = dd_sqr(r);
    /* sin: r (1 - r2/(2.3) (1 - r2/(4.5) (1 - ...))): nested, exact
     * denominators (small integers). */
    dd ps = dd_d(1.0), pc = dd_d(1.0);
    for (int k = 14; k >= 1; k--) {
        /* sin term ratio: r2 / ((2k)(2k+1)); cos: r2 / ((2k-1)(2k)) */
        ps = dd_sub(dd_d(1.0), dd_divd(dd_mul(r2, ps), (double)(2 * k) * (double)(2 * k + 1)));
        pc = dd_sub(dd_d(1.0), dd_divd(dd_mul(r2, pc), (double)(2 * k - 1) * (double)(2 * k)));
    }
    *s = dd_mul(r, ps);
    *c = pc;
}

/* sin and cos of a dd argument (|x| up to about 1e6). */
static inline void dd_sincos(dd x, dd *s, dd *c)
{
    double k = nearbyint(x.hi / DD_PI_2_HI);
    /* r = x - k pi/2, each product k * P exact as a dd (k is a small
     * integer), the last one rounded (far below 2^-106 |r|). */
    dd r = dd_sub(x, dd_two_prod(k, DD_PI_2_HI));
    r = dd_sub(r, dd_two_prod(k, DD_PI_2_MID));
    r = dd_sub(r, dd_d(k * DD_PI_2_LO));
    dd sr, cr;
    dd_sincos_small(r, &sr, &cr);
    long q = (long)fmod(k, 4.0);
    if (q < 0)
        q += 4;
    switch (q) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = dd_neg(sr); break;
    case 2: *s = dd_neg(sr); *c = dd_neg(cr); break;
    default: *s = dd_neg(cr); *c = sr; break;
    }
}

static inline dd dd_sin(dd x)
{
    dd s, c;
    dd_sincos(x, &s, &c);
    return s;
}

static inline dd dd_cos(dd x)
{
    dd s, c;
    dd_sincos(x, &s, &c);
    return c;
}

/* atan2(y, x) in (-pi, pi] (0 for x = y = 0). */
static inline dd dd_atan2(dd y, dd x)
{
    if (y.hi == 0.0 && x.hi == 0.0)
        return dd_d(0.0);
    dd t = dd_d(atan2(y.hi, x.hi));
    for (int it = 0; it < 2; it++) {
        dd s, c;
        dd_sincos(t, &s, &c);
        dd f = dd_sub(dd_mul(y, c), dd_mul(x, s));  /* r sin(theta* - t) */
        dd fp = dd_add(dd_mul(x, c), dd_mul(y, s)); /* r cos(theta* - t) */
        t = dd_add(t, dd_div(f, fp));
    }
    return t;
}

#endif
