/*
 * smooth_timed.c -- smoothing in time: the options, the engine shared by
 * every timed smoother (see smooth_timed.h), rot_smooth_timed and the
 * streaming rot_timed_smoother_*. The pose versions are in
 * src/pose_smooth_timed.c.
 *
 * A window is the run of samples of one segment within H of its centre,
 * weighted by the kernel of the time offset; its mean is that of the
 * method's row in the method table (the window kernels of rot_smooth_ex).
 * The streaming smoothers keep the samples in a ring (smooth_timed.h);
 * rot_smooth_timed reads the times in place and keeps the normalised
 * samples in a block buffer (see the batch loops below). Both hand every
 * window, as one contiguous run, to timed_window, a pure function of the
 * window's samples and times: so the streaming outputs are the batch
 * outputs bit for bit. rot_smooth_timed for QUAT has a loop of its own
 * (the QUAT batch loop below) that sums the chained windows itself, with
 * timed_window's arithmetic, and its weights from an even-segment table
 * or from rows (each pair of samples weighted once): K is a pure function
 * of the offset, so a weight found there has the bits timed_window would
 * compute, and the outputs are still those bits (the tests compare the
 * two smoothers on every path).
 */
#include "smooth_timed.h"

#include "options.h"
#include "pose_window.h"
#include "simd/quat4.h"

/* ---- options ---------------------------------------------------------- */

static const rot_timed_options timed_defaults = ROT_TIMED_OPTIONS_INIT;
/* sizes[v]: bytes of rot_timed_options at version v (sizes[0] unused) */
static const size_t timed_options_sizes[] = {0, sizeof(rot_timed_options)};
_Static_assert(sizeof timed_options_sizes / sizeof timed_options_sizes[0] ==
                   ROT_TIMED_OPTIONS_VERSION + 1,
               "one size per rot_timed_options version");
static const rot_i_options_layout timed_options_layout = {
    &timed_defaults, timed_options_sizes, ROT_TIMED_OPTIONS_VERSION};

rot_status rot_timed_options_init(rot_timed_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &timed_options_layout);
}

rot_status rot_i_timed_config(rot_smooth_method method, double half_width,
                              const rot_timed_options *opt, rot_i_timed_cfg *cfg)
{
    const rot_i_mean_method *row = rot_i_smooth_row(method);
    if (!row || !(half_width > 0.0) || !isfinite(half_width))
        return ROT_EINVAL;
    rot_timed_options o;
    rot_status st = rot_i_options_read(opt, &o, &timed_options_layout);
    if (st != ROT_OK)
        return st;
    if ((unsigned)o.kernel >= (unsigned)ROT_TIME_KERNEL_COUNT)
        return ROT_EINVAL;
    if (!(o.sigma >= 0.0) || !isfinite(o.sigma) ||
        (o.sigma != 0.0 && o.kernel != ROT_TIME_KERNEL_GAUSSIAN))
        return ROT_EINVAL;
    if (!(o.max_gap >= 0.0)) /* negative or NaN; +INFINITY is fine */
        return ROT_EINVAL;
    if (!(o.tolerance > 0.0) || !isfinite(o.tolerance) || o.max_iterations < 1)
        return ROT_EINVAL;
    cfg->row = row;
    cfg->kernel = o.kernel;
    cfg->h = half_width;
    cfg->scale = half_width;
    if (o.kernel == ROT_TIME_KERNEL_GAUSSIAN)
        cfg->scale = o.sigma > 0.0 ? o.sigma : half_width / 3.0;
    /* H/3 underflows to 0 for H below 3 x 2^-1074: then sigma is the
     * smallest positive double (a zero scale would make K(0) = exp(-0/0)) */
    if (!(cfg->scale > 0.0))
        cfg->scale = DBL_TRUE_MIN;
    /* d * (1/scale) instead of d / scale where 1/scale is a normal
     * number: within an ulp, and a division less per weight */
    cfg->inv = 1.0 / cfg->scale;
    if (!isfinite(cfg->inv) || cfg->inv < DBL_MIN)
        cfg->inv = 0.0;
    cfg->gap = o.max_gap > 0.0 ? o.max_gap : (double)INFINITY;
    cfg->tol = o.tolerance;
    cfg->max_iter = o.max_iterations;
    return ROT_OK;
}

/* ---- the exponential of the Gaussian kernel --------------------------------
 * exp(x) for x <= 0, within 1 ulp (measured against mpmath: below 0.54
 * ulp where exp(x) is a normal number, below 0.76 of the subnormal spacing
 * below that), in a form that takes two arguments at once in the lanes of
 * a pair: libm's exp, one call per weight, dominated the Gaussian windows
 * of uneven times. Tang's table-driven method (P. T. P. Tang,
 * "Table-driven implementation of the exponential function in IEEE
 * floating-point arithmetic", ACM TOMS 15(2), 1989) with N = 64:
 *   x = (k N + j) ln2 / N + r,   |r| <= ln2 / (2 N),   0 <= j < N,
 *   exp(x) = 2^k 2^(j/N) exp(r).
 * kd = k N + j = round(x N / ln2) by adding and subtracting 1.5 * 2^52
 * (|kd| < 2^17); r = (x - kd L1) - kd L2 with L1 = ln2/N to 36 bits, so
 * that kd L1 is exact and x - kd L1 too (Sterbenz); 2^(j/N) = T (1 + t),
 * T rounded to double and t the rest (table below, mpmath at 300 bits);
 * exp(r) - 1 ~ p = r + r^2 (c2 + c3 r + r^2 (c4 + c5 r)), error below
 * 2^-57.6 on |r| <= ln2/128 (c2..c5: mpmath.chebyfit of (exp(r) - 1 - r)/r^2
 * on that interval, degree 3, 200 bits, rounded to double; the error of
 * the rounded polynomial measured in mpmath at 4001 points). Result
 * s + s (t + p), s = 2^k T: 0.5 ulp from the last addition, the rest (t p
 * dropped, the polynomial, the products) below 0.04 ulp. Below x = -700,
 * where s (t + p) could be subnormal, the sum is taken 2^64 times larger
 * and scaled back (exact for normal results, one rounding into the
 * subnormals); below -745.2 exp(x) < 2^-1075 rounds to 0. Every step is one
 * IEEE operation in a fixed order, so the lanes of a pair (simd/quat4.h)
 * and the scalar code give the same bits. */
#define TEXP_N 64
#define TEXP_SHIFT 0x1.8p52               /* round to integer by adding it */
#define TEXP_INVL 0x1.71547652b82fep+6    /* N / ln2 */
#define TEXP_L1 0x1.62e42fefa0000p-7      /* ln2 / N, 36 bits */
#define TEXP_L2 0x1.cf79abc9e3b3ap-46     /* ln2 / N - L1 */
#define TEXP_C2 0x1.ffffffffff57fp-2
#define TEXP_C3 0x1.5555555555255p-3
#define TEXP_C4 0x1.55556b3307c9bp-5
#define TEXP_C5 0x1.11111d8fc019ap-7
#define TEXP_FAST_MIN (-700.0)           /* above: s (t + p) is normal */
#define TEXP_ZERO_BELOW (-745.2)          /* exp(-745.2) < 2^-1075 */

/* {T, t}: 2^(j/64) = T (1 + t), T rounded to nearest (mpmath, 300 bits) */
static const double texp_tab[TEXP_N][2] = {
    {0x1.0000000000000p+0, 0x0.0p+0},
    {0x1.02c9a3e778061p+0, -0x1.160139cd8dc5dp-56},
    {0x1.059b0d3158574p+0, 0x1.cd2523567f613p-55},
    {0x1.0874518759bc8p+0, 0x1.0f74e61e6c861p-57},
    {0x1.0b5586cf9890fp+0, 0x1.79aa65d837b6dp-54},
    {0x1.0e3ec32d3d1a2p+0, 0x1.ebe3d702f9cd1p-60},
    {0x1.11301d0125b51p+0, -0x1.556522a2fbd0ep-54},
    {0x1.1429aaea92de0p+0, -0x1.1c923b9d5f416p-54},
    {0x1.172b83c7d517bp+0, -0x1.01b15eaa59348p-55},
    {0x1.1a35beb6fcb75p+0, 0x1.b898c3f1353bfp-55},
    {0x1.1d4873168b9aap+0, 0x1.aecf73e3a2f60p-54},
    {0x1.2063b88628cd6p+0, 0x1.a6f4144a6c38dp-55},
    {0x1.2387a6e756238p+0, 0x1.68efde3a8a894p-54},
    {0x1.26b4565e27cddp+0, 0x1.0472b981fe7f2p-55},
    {0x1.29e9df51fdee1p+0, 0x1.2f7e16d09ab31p-55},
    {0x1.2d285a6e4030bp+0, 0x1.b3782720c0ab4p-55},
    {0x1.306fe0a31b715p+0, 0x1.34d754db0abb6p-55},
    {0x1.33c08b26416ffp+0, 0x1.fdd395dd3f84ap-55},
    {0x1.371a7373aa9cbp+0, -0x1.24aedcc4b5068p-54},
    {0x1.3a7db34e59ff7p+0, -0x1.1d1e83e9436d2p-56},
    {0x1.3dea64c123422p+0, 0x1.59f48a72a4c6dp-55},
    {0x1.4160a21f72e2ap+0, -0x1.8a78f4817895bp-58},
    {0x1.44e086061892dp+0, 0x1.363ed60c2ac11p-59},
    {0x1.486a2b5c13cd0p+0, 0x1.ecce1daa10379p-57},
    {0x1.4bfdad5362a27p+0, 0x1.690cebb7aafb0p-56},
    {0x1.4f9b2769d2ca7p+0, -0x1.f94340071a38ep-55},
    {0x1.5342b569d4f82p+0, -0x1.8dec6bd0f385fp-56},
    {0x1.56f4736b527dap+0, 0x1.3350518fdd78ep-54},
    {0x1.5ab07dd485429p+0, 0x1.063e1e21c5409p-54},
    {0x1.5e76f15ad2148p+0, 0x1.432e62b64c035p-54},
    {0x1.6247eb03a5585p+0, -0x1.c33c53bef4da8p-55},
    {0x1.6623882552225p+0, -0x1.3cedd78565858p-54},
    {0x1.6a09e667f3bcdp+0, -0x1.3b3efbf5e2228p-54},
    {0x1.6dfb23c651a2fp+0, -0x1.367efb86da9eep-57},
    {0x1.71f75e8ec5f74p+0, -0x1.81f647e5a3ecfp-56},
    {0x1.75feb564267c9p+0, -0x1.619321e55e68ap-55},
    {0x1.7a11473eb0187p+0, -0x1.b32dcb94da51dp-56},
    {0x1.7e2f336cf4e62p+0, 0x1.5ebe1abd66c55p-57},
    {0x1.82589994cce13p+0, -0x1.369b6f13b3734p-54},
    {0x1.868d99b4492edp+0, -0x1.4d450d872576ep-54},
    {0x1.8ace5422aa0dbp+0, 0x1.db72fc1f0eab4p-55},
    {0x1.8f1ae99157736p+0, 0x1.bf68359f35f44p-56},
    {0x1.93737b0cdc5e5p+0, -0x1.da9b88b6c1e29p-58},
    {0x1.97d829fde4e50p+0, -0x1.2434322f4f9aap-54},
    {0x1.9c49182a3f090p+0, 0x1.1affc2b91ce27p-56},
    {0x1.a0c667b5de565p+0, -0x1.7c50422622263p-55},
    {0x1.a5503b23e255dp+0, -0x1.1bbd1d3bcbb15p-54},
    {0x1.a9e6b5579fdbfp+0, 0x1.469846e735ab3p-55},
    {0x1.ae89f995ad3adp+0, 0x1.c1a7792cb3387p-55},
    {0x1.b33a2b84f15fbp+0, -0x1.5c3d956dcaebap-58},
    {0x1.b7f76f2fb5e47p+0, -0x1.8d6f438ad9334p-57},
    {0x1.bcc1e904bc1d2p+0, 0x1.4ffd70a5fddcdp-56},
    {0x1.c199bdd85529cp+0, 0x1.36eae30af0cb3p-56},
    {0x1.c67f12e57d14bp+0, 0x1.4e08fd10959acp-55},
    {0x1.cb720dcef9069p+0, 0x1.76b2c6c921968p-57},
    {0x1.d072d4a07897cp+0, -0x1.fad5d3ffffa6fp-55},
    {0x1.d5818dcfba487p+0, 0x1.4a385a63d07a7p-56},
    {0x1.da9e603db3285p+0, 0x1.e5a50d5c192acp-55},
    {0x1.dfc97337b9b5fp+0, -0x1.2d52107b43e1fp-55},
    {0x1.e502ee78b3ff6p+0, 0x1.4b604603a88d3p-56},
    {0x1.ea4afa2a490dap+0, -0x1.ff7128fd391f0p-55},
    {0x1.efa1bee615a27p+0, 0x1.ec3bc41aa2008p-55},
    {0x1.f50765b6e4540p+0, 0x1.a64a931d185eep-55},
    {0x1.fa7c1819e90d8p+0, 0x1.7893b4d91cd9dp-56},
};

/* s = 2^(k + e) T and t of the table row j, from the bits b of
 * x N/ln2 + SHIFT (b = bits(SHIFT) + k N + j): j = b mod N, and
 * k = floor(b / N) - bits(SHIFT) / N, whose multiple of 2^52 is added to
 * T's exponent field (mod 2^64: bits(SHIFT) / N * 2^52 is 0 mod 2^64). */
static inline double texp_scale(uint64_t b, uint64_t e, double *tail)
{
    size_t j = (size_t)(b & (TEXP_N - 1));
    *tail = texp_tab[j][1];
    return rot_i_from_bits(rot_i_bits(texp_tab[j][0]) + (((b >> 6) + e) << 52));
}

/* p = exp(r) - 1 by the polynomial, in the order the pair code uses */
static inline double texp_poly(double r)
{
    double r2 = r * r;
    double a = TEXP_C2 + r * TEXP_C3, b = TEXP_C4 + r * TEXP_C5;
    return r + r2 * (a + r2 * b);
}

/* exp(x), x <= 0 (or NaN: returned). */
double rot_i_timed_exp(double x)
{
    if (!(x >= TEXP_ZERO_BELOW))
        return isnan(x) ? x : 0.0; /* NaN, or below 2^-1075: 0 */
    double ks = x * TEXP_INVL + TEXP_SHIFT;
    double kd = ks - TEXP_SHIFT;
    double r = (x - kd * TEXP_L1) - kd * TEXP_L2;
    double p = texp_poly(r), t;
    if (x >= TEXP_FAST_MIN) {
        double s = texp_scale(rot_i_bits(ks), 0, &t);
        return s + s * (t + p);
    }
    double s = texp_scale(rot_i_bits(ks), 64, &t); /* 2^64 too large */
    return (s + s * (t + p)) * 0x1p-64;
}

/* rot_i_timed_exp of both lanes, x <= 0. */
static inline rot_i_d2 texp_pair(rot_i_d2 x)
{
    if (!rot_i_m2_all(rot_i_d2_le(rot_i_d2_splat(TEXP_FAST_MIN), x)))
        return rot_i_d2_set(rot_i_timed_exp(rot_i_d2_lane0(x)),
                            rot_i_timed_exp(rot_i_d2_lane1(x)));
    const rot_i_d2 shift = rot_i_d2_splat(TEXP_SHIFT);
    rot_i_d2 ks = rot_i_d2_add(rot_i_d2_mul(x, rot_i_d2_splat(TEXP_INVL)), shift);
    rot_i_d2 kd = rot_i_d2_sub(ks, shift);
    rot_i_d2 r = rot_i_d2_sub(rot_i_d2_sub(x, rot_i_d2_mul(kd, rot_i_d2_splat(TEXP_L1))),
                              rot_i_d2_mul(kd, rot_i_d2_splat(TEXP_L2)));
    rot_i_d2 r2 = rot_i_d2_mul(r, r);
    rot_i_d2 a = rot_i_d2_add(rot_i_d2_splat(TEXP_C2), rot_i_d2_mul(r, rot_i_d2_splat(TEXP_C3)));
    rot_i_d2 b = rot_i_d2_add(rot_i_d2_splat(TEXP_C4), rot_i_d2_mul(r, rot_i_d2_splat(TEXP_C5)));
    rot_i_d2 p = rot_i_d2_add(r, rot_i_d2_mul(r2, rot_i_d2_add(a, rot_i_d2_mul(r2, b))));
    double t0, t1;
    double s0 = texp_scale(rot_i_bits(rot_i_d2_lane0(ks)), 0, &t0);
    double s1 = texp_scale(rot_i_bits(rot_i_d2_lane1(ks)), 0, &t1);
    rot_i_d2 s = rot_i_d2_set(s0, s1);
    return rot_i_d2_add(s, rot_i_d2_mul(s, rot_i_d2_add(rot_i_d2_set(t0, t1), p)));
}

void rot_i_timed_exp2(const double x[2], double y[2])
{
    rot_i_d2 r = texp_pair(rot_i_d2_set(x[0], x[1]));
    y[0] = rot_i_d2_lane0(r);
    y[1] = rot_i_d2_lane1(r);
}

/* ---- the kernel ----------------------------------------------------------
 * K(d) at a time offset |d| <= H; K(0) = 1 exactly, so every weight is in
 * [0, 1] and the largest weight of a window (its centre's) is 1: no window
 * needs the scaled copy of extreme weights (rot_i_weights_need_scaling
 * fires only for a largest weight outside [2^-500, 2^500]), and weights
 * that underflow far from the centre are negligible next to it (rot_mean_ex
 * of the same weights does not scale them either). u = d/scale is taken as
 * d * (1/scale) (within an ulp of the quotient; the quotient itself where
 * 1/scale is not a normal number: H or sigma subnormal or above 2^1022),
 * so |u| may exceed 1 by an ulp at |d| = H: the triweight's 1 - u^2 is
 * clamped at 0. Gaussian: exp(-u^2/2) by rot_i_timed_exp (within an ulp
 * of exp; rot_smooth_kernel_gaussian's weights use the C library's). */
static inline double kernel_u(const rot_i_timed_cfg *c, double d)
{
    return c->inv != 0.0 ? d * c->inv : d / c->scale;
}

static inline double kernel_weight(const rot_i_timed_cfg *c, double d)
{
    switch (c->kernel) {
    case ROT_TIME_KERNEL_TRIWEIGHT: {
        double u = kernel_u(c, d), v = 1.0 - u * u;
        v = v > 0.0 ? v : 0.0;
        return v * v * v;
    }
    case ROT_TIME_KERNEL_GAUSSIAN: {
        double u = kernel_u(c, d);
        return rot_i_timed_exp(-0.5 * u * u);
    }
    case ROT_TIME_KERNEL_BOX:
        return 1.0;
    }
    return 1.0; /* not reached: the kernel was checked */
}

static void memo_init(rot_i_timed_memo *mo)
{
    for (size_t i = 0; i < ROT_I_TIMED_MEMO; i++) {
        mo->key[i] = UINT64_MAX; /* a NaN with the sign bit: never |d| */
        mo->val[i] = 0.0;
    }
}

static inline size_t memo_slot(uint64_t b)
{
    return (size_t)((b * UINT64_C(0x9E3779B97F4A7C15)) >> 56) & (ROT_I_TIMED_MEMO - 1);
}

/* kernel_weight's triweight and Gaussian of u = d/scale in the lanes of a
 * pair: the same operations in the same order, so the same bits (the one
 * copy of each for every pair loop below). */
static inline rot_i_d2 tri_of_u(rot_i_d2 u)
{
    const rot_i_d2 zero = rot_i_d2_splat(0.0);
    rot_i_d2 v = rot_i_d2_sub(rot_i_d2_splat(1.0), rot_i_d2_mul(u, u));
    v = rot_i_d2_select(rot_i_d2_gt(v, zero), v, zero);
    return rot_i_d2_mul(rot_i_d2_mul(v, v), v);
}

static inline rot_i_d2 gauss_of_u(rot_i_d2 u)
{
    return texp_pair(rot_i_d2_mul(rot_i_d2_mul(rot_i_d2_splat(-0.5), u), u));
}

/* K of two offsets d >= 0 in the lanes: kernel_weight's operations */
static inline rot_i_d2 gauss_pair(const rot_i_timed_cfg *c, rot_i_d2 d)
{
    rot_i_d2 u;
    if (c->inv != 0.0)
        u = rot_i_d2_mul(d, rot_i_d2_splat(c->inv));
    else /* H or sigma extreme: the quotient */
        u = rot_i_d2_set(kernel_u(c, rot_i_d2_lane0(d)), kernel_u(c, rot_i_d2_lane1(d)));
    return gauss_of_u(u);
}

/* The Gaussian weights w[j] = K(tw[j] - tc) of the nm offsets j = miss[..]
 * that the memo did not have, two at a time (kernel_weight's operations in
 * the lanes of a pair: the same bits), into w and the memo. */
#define GAUSS_CHUNK 32

static void gaussian_misses(const rot_i_timed_cfg *c, rot_i_timed_memo *mo, const double *tw,
                            double tc, const size_t *miss, size_t nm, double *w)
{
    size_t q = 0;
    for (; q + 1 < nm; q += 2) {
        size_t j0 = miss[q], j1 = miss[q + 1];
        double a0 = fabs(tw[j0] - tc), a1 = fabs(tw[j1] - tc); /* K(|d|) = K(d) */
        rot_i_d2 e = gauss_pair(c, rot_i_d2_set(a0, a1));
        w[j0] = rot_i_d2_lane0(e);
        w[j1] = rot_i_d2_lane1(e);
        uint64_t b0 = rot_i_bits(a0), b1 = rot_i_bits(a1);
        size_t i0 = memo_slot(b0), i1 = memo_slot(b1);
        mo->key[i0] = b0;
        mo->val[i0] = w[j0];
        mo->key[i1] = b1;
        mo->val[i1] = w[j1];
    }
    if (q < nm) {
        size_t j = miss[q];
        double a = fabs(tw[j] - tc);
        uint64_t b = rot_i_bits(a);
        size_t i = memo_slot(b);
        w[j] = kernel_weight(c, a);
        mo->key[i] = b;
        mo->val[i] = w[j];
    }
}

/* ---- the engine ---------------------------------------------------------- */

static inline size_t next_slot(const rot_i_timed *s, size_t slot)
{
    return slot + 1 == s->cap ? 0 : slot + 1;
}

static int chained_row(const rot_i_timed_cfg *c)
{
    return (c->row->flags & ROT_I_MEAN_SIGN_CHAIN) != 0;
}

/* Per slot: the rotation and the time twice, the weight once; SIGN_CHAIN
 * rows the link twice and the sign once; poses the position twice. */
size_t rot_i_timed_bytes(const rot_i_timed_cfg *c, size_t cap, int positions)
{
    size_t b = 2 * sizeof(rot_quat) + 2 * sizeof(double) + sizeof(double);
    if (chained_row(c))
        b += 2 * sizeof(double) + sizeof(uint64_t);
    if (positions)
        b += 2 * sizeof(rot_vec3);
    return rot_i_size_ok(cap, b) ? cap * b : 0;
}

void rot_i_timed_init(rot_i_timed *s, const rot_i_timed_cfg *c, size_t cap, int positions,
                      void *mem)
{
    /* every array is made of 8-byte elements, so each stays aligned */
    unsigned char *m = mem;
    memset(s, 0, sizeof *s);
    s->c = *c;
    s->cap = cap;
    s->q = (rot_quat *)(void *)m;
    m += 2 * cap * sizeof(rot_quat);
    s->t = (double *)(void *)m;
    m += 2 * cap * sizeof(double);
    s->w = (double *)(void *)m;
    m += cap * sizeof(double);
    if (chained_row(c)) {
        s->link = (double *)(void *)m;
        m += 2 * cap * sizeof(double);
        s->sig = (uint64_t *)(void *)m;
        m += cap * sizeof(uint64_t);
    }
    s->p = positions ? (rot_vec3 *)(void *)m : NULL;
    s->chain_h = 0;
    s->chain_t = rot_i_chain_threshold(0);
    memo_init(&s->memo);
    rot_i_timed_reset(s);
}

void rot_i_timed_reset(rot_i_timed *s)
{
    s->pushed = 0;
    s->emitted = 0;
    s->head = 0;
    s->e_slot = 0;
    s->lo = 0;
    s->lo_slot = 0;
    s->hi = 0;
    s->cur_seg = 0;
    s->t_last = 0.0;
    s->max_seen = 0;
}

rot_status rot_i_timed_room(const rot_i_timed *s, double t, size_t *lo, size_t *lo_slot)
{
    size_t l = s->lo, ls = s->lo_slot;
    if (s->pushed == 0 || (s->emitted == s->pushed && t - s->t_last > s->c.gap)) {
        /* the new sample starts a sequence, or a segment with nothing
         * pending: its window starts at itself */
        l = s->pushed;
        ls = s->head;
    } else if (s->emitted == s->pushed) {
        /* nothing pending: the new sample's window starts at the first
         * sample of its segment within H of it */
        while (l < s->pushed && (l < s->cur_seg || t - s->t[ls] > s->c.h)) {
            l++;
            ls = next_slot(s, ls);
        }
    }
    /* otherwise the oldest pending output's window start */
    if (s->pushed + 1 - l > s->cap)
        return ROT_ERANGE;
    *lo = l;
    *lo_slot = ls;
    return ROT_OK;
}

void rot_i_timed_store(rot_i_timed *s, double t, rot_quat u, rot_vec3 p, size_t lo,
                       size_t lo_slot)
{
    size_t slot = s->head, cap = s->cap;
    if (s->pushed == 0 || t - s->t_last > s->c.gap)
        s->cur_seg = s->pushed;
    if (s->sig) {
        /* v_i = s_i u_i, s_i = sign(u_i . v_(i-1)) (s_0 = +1): as the
         * streaming rot_smoother stores them (src/smooth.c) */
        uint64_t si = 0;
        double link = 0.0;
        if (s->pushed > 0) {
            double d = rot_i_qdot(u, s->q[slot == 0 ? cap - 1 : slot - 1]);
            si = rot_i_sign_bit(d);
            link = fabs(d);
        }
        u = rot_i_q4_quat(rot_i_q4_flip(rot_i_q4_load(&u), si));
        s->sig[slot] = si;
        s->link[slot] = link;
        s->link[slot + cap] = link;
    }
    s->q[slot] = u;
    s->q[slot + cap] = u;
    s->t[slot] = t;
    s->t[slot + cap] = t;
    if (s->p) {
        s->p[slot] = p;
        s->p[slot + cap] = p;
    }
    s->lo = lo;
    s->lo_slot = lo_slot;
    s->head = next_slot(s, slot);
    s->pushed++;
    s->t_last = t;
}

/* ---- the window ------------------------------------------------------------ */

/* w[j] = K(tw[j] - tc), j < m. The triweight two weights at a time in
 * the lanes of a pair (simd/quat4.h: the same IEEE operations as
 * kernel_weight, so the same bits); the Gaussian through the memo, the
 * offsets it does not have two at a time (gaussian_misses). */
static void kernel_weights(const rot_i_timed_cfg *c, rot_i_timed_memo *mo, const double *tw,
                           size_t m, double tc, double *w)
{
    if (c->kernel == ROT_TIME_KERNEL_TRIWEIGHT && c->inv != 0.0) {
        const rot_i_d2 vi = rot_i_d2_splat(c->inv), vc = rot_i_d2_splat(tc);
        size_t j = 0;
        for (; j + 1 < m; j += 2) {
            rot_i_d2 u = rot_i_d2_mul(rot_i_d2_sub(rot_i_d2_set(tw[j], tw[j + 1]), vc), vi);
            rot_i_d2 v = tri_of_u(u);
            w[j] = rot_i_d2_lane0(v);
            w[j + 1] = rot_i_d2_lane1(v);
        }
        for (; j < m; j++)
            w[j] = kernel_weight(c, tw[j] - tc);
        return;
    }
    if (c->kernel == ROT_TIME_KERNEL_GAUSSIAN) {
        size_t miss[GAUSS_CHUNK], nm = 0;
        for (size_t j = 0; j < m; j++) {
            uint64_t b = rot_i_bits(fabs(tw[j] - tc));
            size_t i = memo_slot(b);
            if (mo->key[i] == b) {
                w[j] = mo->val[i];
                continue;
            }
            miss[nm++] = j;
            if (nm == GAUSS_CHUNK) {
                gaussian_misses(c, mo, tw, tc, miss, nm, w);
                nm = 0;
            }
        }
        gaussian_misses(c, mo, tw, tc, miss, nm, w);
        return;
    }
    for (size_t j = 0; j < m; j++)
        w[j] = kernel_weight(c, tw[j] - tc);
}

/* The one window evaluation of every timed smoother: the m normalised
 * samples q[0..m-1] (SIGN_CHAIN rows: stored as v_j = s_j u_j, the
 * centre's sign csign) at times tw[0..m-1], centre at ci; the kernel
 * weights of the time offsets tw[j] - tw[ci] into w (scratch of m
 * doubles), then the row's window kernel. `chained` (SIGN_CHAIN rows
 * only): the caller has checked that every link of the window passes the
 * chain test of the most links between the centre and a sample, so the
 * window may be summed without dot products (the same bits as the centre
 * alignment, see src/smooth_quat.c): whether it is set changes no result.
 * Poses: the positions pw[0..m-1] by the same weights relative to the
 * centre (src/pose_window.h) into *po, else the rotation into *qo. A pure
 * function of the window's contents: batch and streaming give the same
 * bits. */
static rot_status timed_window(const rot_i_timed_cfg *c, rot_i_timed_memo *mo,
                               const rot_quat *q, const double *tw, const rot_vec3 *pw,
                               size_t m, size_t ci, uint64_t csign,
                               int chained, double *w, const rot_vec3 *bp, rot_i_defer *defer,
                               rot_quat *qo, rot_pose *po, int *max_seen)
{
    rot_i_mean_params p = {(double)m, c->tol, c->max_iter, NULL, ci, csign, chained, defer};
    const double *wk = NULL; /* the box: all 1 */
    if (c->kernel != ROT_TIME_KERNEL_BOX) {
        kernel_weights(c, mo, tw, m, tw[ci], w);
        wk = w;
        /* w[ci] = K(0) = 1: the sum is >= 1 (a chained window needs none) */
        if (!chained)
            (void)rot_i_window_wsum(w, m, &p.wsum);
    }
    rot_mean_info info = {0, 0.0};
    if (defer) /* QUAT rotations: written (or deferred) on success only */
        return c->row->window(q, wk, m, &p, qo, &info);
    rot_quat r;
    rot_status st = c->row->window(q, wk, m, &p, &r, &info);
    if (info.iterations > *max_seen)
        *max_seen = info.iterations;
    if (st != ROT_OK)
        return st;
    if (!pw) {
        *qo = r;
        return ROT_OK;
    }
    rot_vec3 acc = rot_i_vec3(0.0, 0.0, 0.0);
    double ws = 0.0;
    rot_i_pose_window_add(pw, wk, m, pw[ci], &acc, &ws);
    *po = rot_i_pose_finish_rel(r, pw[ci], rot_i_pose_local_linear(pw, tw, wk, m, ci, acc, ws),
                                bp);
    return ROT_OK;
}

/* The streaming ring's window of m samples from slot ls, centre at offset
 * ci in slot cs. The chain test: the weakest link of the window against
 * the threshold of h = max(ci, m - 1 - ci) links. */
static rot_status window_eval(rot_i_timed *s, size_t ls, size_t m, size_t ci, size_t cs,
                              rot_quat *qo, rot_pose *po)
{
    uint64_t csign = 0;
    int chained = 0;
    if (s->sig) {
        size_t h = ci > m - 1 - ci ? ci : m - 1 - ci;
        if (h != s->chain_h) {
            s->chain_h = h;
            s->chain_t = rot_i_chain_threshold(h);
        }
        const double *lk = s->link + ls;
        double weakest = 2.0; /* links are <= 1 + rounding */
        for (size_t j = 1; j < m; j++)
            weakest = lk[j] < weakest ? lk[j] : weakest;
        csign = s->sig[cs];
        chained = weakest > s->chain_t;
    }
    return timed_window(&s->c, &s->memo, s->q + ls, s->t + ls, s->p ? s->p + ls : NULL, m, ci,
                        csign, chained, s->w, s->body_point, NULL, qo, po, &s->max_seen);
}

rot_status rot_i_timed_emit(rot_i_timed *s, int all, rot_quat *qo, rot_pose *po, double *to,
                            size_t *count, size_t *index)
{
    const double h = s->c.h;
    size_t n = *count;
    rot_status st = ROT_OK;
    while (s->emitted < s->pushed) {
        size_t k = s->emitted, ks = s->e_slot;
        const double tk = s->t[ks];
        /* due: the newest sample is outside k's window (in a later
         * segment, or past t[k] + H) */
        if (!all && k >= s->cur_seg && !(s->t_last - tk > h))
            break;
        /* the window's end: the last sample of k's segment within H. An
         * hi >= k is in k's segment (it ended an earlier window of it);
         * the window lo .. hi is one run of the doubled ring from lo_slot. */
        if (s->hi < k)
            s->hi = k;
        const double *tw = s->t + s->lo_slot; /* tw[j - lo]: the time of sample j */
        while (s->hi + 1 < s->pushed) {
            double tn = tw[s->hi + 1 - s->lo];
            if (tn - tw[s->hi - s->lo] > s->c.gap || !(tn - tk <= h))
                break;
            s->hi++;
        }
        st = window_eval(s, s->lo_slot, s->hi - s->lo + 1, k - s->lo, ks, qo ? &qo[n] : NULL,
                         po ? &po[n] : NULL);
        *index = k;
        s->emitted = k + 1;
        s->e_slot = next_slot(s, ks);
        if (s->emitted < s->pushed) {
            /* the next output's window start (all of lo .. emitted are in
             * the ring) */
            const double te = s->t[s->e_slot];
            if (te - tk > s->c.gap) { /* it starts a segment */
                s->lo = s->emitted;
                s->lo_slot = s->e_slot;
            }
            while (te - s->t[s->lo_slot] > h) {
                s->lo++;
                s->lo_slot = next_slot(s, s->lo_slot);
            }
        }
        if (st != ROT_OK)
            break;
        if (to)
            to[n] = tk;
        n++;
    }
    *count = n;
    return st;
}

/* The most samples after a sample within H of it (the most links between
 * a window's centre and its ends, counted as if there were no gaps; by
 * symmetry also the most before it): one pointer that only grows. */
/* What the batch loops need to know of the times before they start: the
 * most samples after a sample within H of it (hmax: the most links between
 * a window's centre and its ends, counted as if there were no gaps; by
 * symmetry also the most before it), whether any step exceeds max_gap, and
 * the smallest and largest step. */
typedef struct timed_scan {
    size_t hmax;
    int gaps;
    double dmin, dmax;
} timed_scan;

/* rot_i_times_ok and the scan in one pass (the hmax pointer only
 * grows and may read a time not checked yet: a bad time ends the call
 * anyway): 0 for bad times. */
static int times_scan(const rot_i_timed_cfg *c, const double *t, size_t n, timed_scan *sc)
{
    size_t f = 0;
    double lo = (double)INFINITY, hi = 0.0;
    const double h = c->h;
    if (!isfinite(t[0]))
        return 0;
    for (size_t k = 1; k < n; k++) {
        double d = t[k] - t[k - 1];
        if (!isfinite(t[k]) || !(d >= 0.0))
            return 0;
        lo = d < lo ? d : lo;
        hi = d > hi ? d : hi;
        while (f < k && t[k] - t[k - 1 - f] <= h) /* hmax: k - 1 - f .. k within H */
            f++;
    }
    sc->hmax = f;
    sc->dmin = lo;
    sc->dmax = hi;
    sc->gaps = hi > c->gap;
    return 1;
}

/* ---- the QUAT batch loop ----------------------------------------------------
 * rot_smooth_timed for QUAT when no window has more than TIMED_ROW_MAX
 * samples on either side of its centre. The samples are normalised (two
 * at a time: rot_i_quat_normalize_near_unit's operations in the lanes of a
 * pair, as rot_i_smooth_quat_chain does) and sign-chained block by block
 * into a linear buffer, and the chained windows are summed here, two at a
 * time (two independent chains of additions), rather than through
 * timed_window. The weights of each pair of samples are computed once: K
 * is even bit for bit (fl(t_j - t_k) = -fl(t_k - t_j), and u^2 drops the
 * sign), so sample j's weight in k's window is k's weight in j's window.
 * Each output k has a row of S >= 2 hmax + 1 weights in a ring of rr rows
 * (powers of two, rr >= hmax + 2): column hmax + d is the weight of sample
 * k + d. Output k computes K(t[k + i] - t[k]), i = 1 .. f (f = hi - k, hi
 * the end of k's window), into columns hmax + i of its row, and copies each
 * into column hmax - i of row k + i: a sample j < k of k's window has
 * t[k] - t[j] <= H in k's segment, so k is in j's window and j has written
 * that weight. Column hmax is K(0) = 1. A ring row is rewritten only by the
 * outputs from k + rr - hmax >= k + 2 on, after k's sum (a window waits
 * for its partner only while that is the next output). In an evenly
 * sampled segment the weights come from the even cache instead (below),
 * and no rows are kept. The sum is that
 * of rot_i_window_quat's chained path (chain_sum in src/smooth_quat.c,
 * which the streaming smoother runs), w_0 v_0 then + w_j v_j in sample
 * order by rot_i_q4_madd (the box: + v_j), then the centre's chain sign and
 * the renormalisation of rot_i_defer: each output has the bits
 * timed_window gives it. Windows that are not chained go to timed_window. */
#define TIMED_BLOCK 256
#define TIMED_ROW_MAX 64

/* GAUSSIAN rows: per entry i the last two offsets seen there and their
 * weights (on a clock grid the offset i dt takes two values, rounded up
 * or down), compared two entries at a time in the lanes of a pair; the
 * weights of offsets not found are computed two at a time. While most
 * offsets are new (uneven times) the cache is skipped for a while. None
 * of this changes a bit of any weight: K is a pure function of d. */
typedef struct gauss_rows {
    double *k0, *k1, *v0, *v1; /* hmax + 1 each: offsets (NaN: none), weights */
    unsigned rows, pairs, misses; /* rows, pairs and missed pairs since the last check */
    unsigned skip, backoff;       /* rows left to compute without the cache */
} gauss_rows;

static inline rot_i_m2 d2_eq(rot_i_d2 a, rot_i_d2 b)
{
    return rot_i_m2_and(rot_i_d2_le(a, b), rot_i_d2_le(b, a));
}

/* entry i of the cache after a miss with offset d, weight w */
static inline void gauss_put(gauss_rows *g, size_t i, double d, double w)
{
    if (d == g->k0[i] || d == g->k1[i])
        return;
    g->k1[i] = g->k0[i];
    g->v1[i] = g->v0[i];
    g->k0[i] = d;
    g->v0[i] = w;
}

/* GAUSSIAN row: fw[i] = K(tk[i + 1] - tk[0]), i < f, each also into
 * ring[p_i] as tri_row does; two at a time (the last lane of an odd f
 * repeats the one before), through the cache unless it is being skipped. */
static void gauss_row(const rot_i_timed_cfg *c, gauss_rows *g, const double *tk, size_t f,
                      double *fw, double *ring, size_t p, size_t step, size_t rmask)
{
    const rot_i_d2 tc = rot_i_d2_splat(tk[0]);
    if (g->skip > 0 && c->inv != 0.0) { /* the loop below without the cache */
        g->skip--;
        /* gauss_pair with 1/scale kept out of the loop (the stores could
         * alias c->inv for all the compiler knows) */
        const rot_i_d2 vi = rot_i_d2_splat(c->inv);
        for (size_t i = 0; i < f; i += 2) {
            double b = i + 1 < f ? tk[i + 2] : tk[i + 1];
            rot_i_d2 u = rot_i_d2_mul(rot_i_d2_sub(rot_i_d2_set(tk[i + 1], b), tc), vi);
            rot_i_d2 w = gauss_of_u(u);
            fw[i] = rot_i_d2_lane0(w);
            p = (p + step) & rmask;
            ring[p] = fw[i];
            if (i + 1 < f) {
                fw[i + 1] = rot_i_d2_lane1(w);
                p = (p + step) & rmask;
                ring[p] = fw[i + 1];
            }
        }
        return;
    }
    unsigned missed = 0;
    for (size_t i = 0; i < f; i += 2) {
        const int two = i + 1 < f;
        size_t i1 = two ? i + 1 : i;
        rot_i_d2 d = rot_i_d2_sub(rot_i_d2_set(tk[i + 1], tk[i1 + 1]), tc), w;
        rot_i_d2 k0 = rot_i_d2_set(g->k0[i], g->k0[i1]);
        rot_i_d2 k1 = rot_i_d2_set(g->k1[i], g->k1[i1]);
        rot_i_m2 e0 = d2_eq(d, k0);
        rot_i_d2 x = rot_i_d2_select(e0, k1, d); /* == k1: found in k0 or k1 */
        if (rot_i_m2_all(d2_eq(x, k1))) {
            w = rot_i_d2_select(e0, rot_i_d2_set(g->v0[i], g->v0[i1]),
                                rot_i_d2_set(g->v1[i], g->v1[i1]));
        } else {
            w = gauss_pair(c, d);
            gauss_put(g, i, rot_i_d2_lane0(d), rot_i_d2_lane0(w));
            if (two)
                gauss_put(g, i1, rot_i_d2_lane1(d), rot_i_d2_lane1(w));
            missed++;
        }
        fw[i] = rot_i_d2_lane0(w);
        p = (p + step) & rmask;
        ring[p] = fw[i];
        if (two) {
            fw[i1] = rot_i_d2_lane1(w);
            p = (p + step) & rmask;
            ring[p] = fw[i1];
        }
    }
    /* 32 rows with more than half of their pairs missed: skip the cache
     * for 32 rows, twice as many each time it fails again (up to 4096) */
    g->pairs += (unsigned)(f + 1) / 2;
    g->misses += missed;
    if (++g->rows == 32) {
        if (2 * g->misses > g->pairs) {
            g->backoff = g->backoff ? (g->backoff < 4096 ? 2 * g->backoff : 4096) : 32;
            g->skip = g->backoff;
        } else {
            g->backoff = 0;
        }
        g->rows = g->pairs = g->misses = 0;
    }
}

/* TRIWEIGHT row (c->inv != 0): fw[i] = K(tk[i + 1] - tk[0]), i < f, each
 * also into ring[p_i], p_i = p + (i + 1) step modulo rmask + 1: kernel_weights'
 * pair operations (the last lane of an odd f repeats the one before). */
static inline void tri_row(const rot_i_timed_cfg *c, const double *tk, size_t f, double *fw,
                           double *ring, size_t p, size_t step, size_t rmask)
{
    const rot_i_d2 vi = rot_i_d2_splat(c->inv), tc = rot_i_d2_splat(tk[0]);
    for (size_t i = 0; i < f; i += 2) {
        double b = i + 1 < f ? tk[i + 2] : tk[i + 1];
        rot_i_d2 v = tri_of_u(rot_i_d2_mul(rot_i_d2_sub(rot_i_d2_set(tk[i + 1], b), tc), vi));
        fw[i] = rot_i_d2_lane0(v);
        p = (p + step) & rmask;
        ring[p] = fw[i];
        if (i + 1 < f) {
            fw[i + 1] = rot_i_d2_lane1(v);
            p = (p + step) & rmask;
            ring[p] = fw[i + 1];
        }
    }
}

/* Whether the segment k .. e (steps dmin .. dmax) is evenly sampled in
 * the sense of the even cache (below): more than one sample, all in one
 * binade (so that every difference of two is exact), every step dmin or
 * dmin + one ulp of that binade. */
static int segment_even(const double *t, size_t k, size_t e, double dmin, double dmax)
{
    if (e == k || t[k] == 0.0 || t[e] == 0.0 || (t[k] > 0.0) != (t[e] > 0.0))
        return 0;
    int ea, eb;
    (void)frexp(t[k], &ea);
    (void)frexp(t[e], &eb);
    return ea == eb && dmax - dmin <= ldexp(1.0, ea - 53); /* exact: multiples of it */
}

/* The last sample of the segment that starts at k, whether it is even,
 * its smallest and largest step. */
static size_t segment_scan(const double *t, size_t n, size_t k, double gap, int *even,
                           double *dmin, double *dmax)
{
    size_t e = k;
    double lo = (double)INFINITY, hi = 0.0;
    while (e + 1 < n) {
        double d = t[e + 1] - t[e];
        if (d > gap)
            break;
        lo = d < lo ? d : lo;
        hi = d > hi ? d : hi;
        e++;
    }
    *even = segment_even(t, k, e, lo, hi);
    *dmin = lo;
    *dmax = hi;
    return e;
}

/* The even cache: in an evenly sampled segment (segment_scan) the time
 * offsets of a window are sums of its steps, exactly, and each step is
 * dmin or dmin + u: so they are a function of the window's shape (m, ci)
 * and the bit mask of its steps that are not dmin, a key of m - 1 <= 62
 * bits (hmax <= EVEN_HMAX). The weights of every key met are kept (a
 * 64-slot table, found by a hash of the key, checked in full), so an
 * evenly sampled recording computes a few dozen weight vectors in all. A
 * weight kept here has the bits it would be computed with: K is a pure
 * function of d. */
#define EVEN_HMAX 31
#define EVEN_SETS 32 /* of two slots */

typedef struct even_cache {
    uint64_t key[2 * EVEN_SETS];
    uint32_t shape[2 * EVEN_SETS]; /* m << 8 | ci; 0: empty */
    unsigned char victim[EVEN_SETS];
    double *w;                     /* 2 EVEN_SETS rows of 2 EVEN_HMAX + 1 */
} even_cache;

static inline size_t even_set(uint64_t key, uint32_t shape)
{
    return (size_t)(((key ^ ((uint64_t)shape << 40)) * UINT64_C(0x9E3779B97F4A7C15)) >> 59);
}

static inline void defer_sum(rot_i_defer *d, rot_i_q4 sum, uint64_t csign, rot_quat *out)
{
    d->sum[d->n] = rot_i_q4_quat(rot_i_q4_unflip(sum, csign));
    d->dst[d->n] = out;
    if (++d->n == ROT_I_DEFER_CAP)
        rot_i_defer_flush(d);
}

/* A chained window: samples v[0 .. m-1] (buffered), weights w[0 .. m-1]
 * (NULL: the box), the centre's sign. */
typedef struct quat_win {
    const rot_quat *v;
    const double *w;
    size_t m;
    uint64_t sign;
    rot_quat *out;
} quat_win;

/* chain_sum's arithmetic; boxed is a constant at each call */
static inline void win_sum1(const quat_win *a, rot_i_defer *d, int boxed)
{
    rot_i_q4 s = rot_i_q4_load(&a->v[0]);
    if (!boxed)
        s = rot_i_q4_scale(s, a->w[0]);
    for (size_t j = 1; j < a->m; j++)
        s = boxed ? rot_i_q4_add(s, rot_i_q4_load(&a->v[j]))
                  : rot_i_q4_madd(s, a->w[j], rot_i_q4_load(&a->v[j]));
    defer_sum(d, s, a->sign, a->out);
}

/* two windows' sums side by side (each in its own order) */
static inline void win_sum2(const quat_win *a, const quat_win *b, rot_i_defer *d, int boxed)
{
    rot_i_q4 sa = rot_i_q4_load(&a->v[0]), sb = rot_i_q4_load(&b->v[0]);
    if (!boxed) {
        sa = rot_i_q4_scale(sa, a->w[0]);
        sb = rot_i_q4_scale(sb, b->w[0]);
    }
    size_t m = a->m < b->m ? a->m : b->m, j = 1;
    if (!boxed && a->w == b->w) /* the same weights (an even segment's table) */
        for (; j < m; j++) {
            const double wj = a->w[j];
            sa = rot_i_q4_madd(sa, wj, rot_i_q4_load(&a->v[j]));
            sb = rot_i_q4_madd(sb, wj, rot_i_q4_load(&b->v[j]));
        }
    for (; j < m; j++) {
        if (boxed) {
            sa = rot_i_q4_add(sa, rot_i_q4_load(&a->v[j]));
            sb = rot_i_q4_add(sb, rot_i_q4_load(&b->v[j]));
        } else {
            sa = rot_i_q4_madd(sa, a->w[j], rot_i_q4_load(&a->v[j]));
            sb = rot_i_q4_madd(sb, b->w[j], rot_i_q4_load(&b->v[j]));
        }
    }
    for (size_t i = j; i < a->m; i++)
        sa = boxed ? rot_i_q4_add(sa, rot_i_q4_load(&a->v[i]))
                   : rot_i_q4_madd(sa, a->w[i], rot_i_q4_load(&a->v[i]));
    for (size_t i = j; i < b->m; i++)
        sb = boxed ? rot_i_q4_add(sb, rot_i_q4_load(&b->v[i]))
                   : rot_i_q4_madd(sb, b->w[i], rot_i_q4_load(&b->v[i]));
    sa = rot_i_q4_unflip(sa, a->sign);
    sb = rot_i_q4_unflip(sb, b->sign);
    /* normalize_canonical of both (src/smooth_quat.c) in the lanes of a
     * pair, as its normalize_pair: |sum| in rot_i_qdot's order, then
     * sum (1/|sum|) with the sign of w (the same operations, so the same
     * bits); sums outside the safe range or with w = 0 take rot_i_defer */
    rot_i_d2 x, y, z, ww;
    rot_i_q4_transpose2(sa, sb, &x, &y, &z, &ww);
    rot_i_d2 s2 = rot_i_d2_add(
        rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(x, x), rot_i_d2_mul(y, y)), rot_i_d2_mul(z, z)),
        rot_i_d2_mul(ww, ww));
    rot_i_m2 ok = rot_i_m2_and(rot_i_d2_gt(s2, rot_i_d2_splat(ROT_SAFE_SQ_MIN)),
                               rot_i_d2_lt(s2, rot_i_d2_splat(ROT_SAFE_SQ_MAX)));
    if (rot_i_m2_all(ok) && rot_i_d2_lane0(ww) != 0.0 && rot_i_d2_lane1(ww) != 0.0) {
        rot_i_d2 k = rot_i_d2_xorsign(
            rot_i_d2_div(rot_i_d2_splat(1.0), rot_i_d2_sqrt(s2)), ww); /* copysign */
        rot_i_q4_store(a->out, rot_i_q4_scale(sa, rot_i_d2_lane0(k)));
        rot_i_q4_store(b->out, rot_i_q4_scale(sb, rot_i_d2_lane1(k)));
        return;
    }
    defer_sum(d, sa, 0, a->out);
    defer_sum(d, sb, 0, b->out);
}

static void win_flush(quat_win *pend, int *have, rot_i_defer *d)
{
    if (*have) {
        if (pend->w)
            win_sum1(pend, d, 0);
        else
            win_sum1(pend, d, 1);
    }
    *have = 0;
}

static void win_add(quat_win *pend, int *have, const quat_win *x, rot_i_defer *d)
{
    if (!*have) {
        *pend = *x;
        *have = 1;
        return;
    }
    if (x->w)
        win_sum2(pend, x, d, 0);
    else
        win_sum2(pend, x, d, 1);
    *have = 0;
}

/* Chain state of the fill: u_(i-1), s_(i-1), the last failing link. */
typedef struct quat_chain {
    rot_i_q4 up;
    uint64_t s;
    size_t last_bad;
    double thr;
} quat_chain;

/* Sample i (normalised: u) into the chain at v, sg, lb: s_i = s_(i-1)
 * xor sign(u_i . u_(i-1)) (the same sign as that of u_i . v_(i-1), but a
 * chain of XORs rather than of dot products; a link with a dot product
 * near 0 fails the test, so which sign it gets does not matter). */
static inline void chain_put(quat_chain *ch, rot_i_q4 u, size_t i, rot_quat *v, uint64_t *sg,
                             size_t *lb)
{
    if (i > 0) {
        double r = rot_i_q4_dot(u, ch->up);
        ch->s ^= rot_i_sign_bit(r);
        ch->last_bad = fabs(r) > ch->thr ? ch->last_bad : i;
    }
    rot_i_q4_store(v, rot_i_q4_flip(u, ch->s));
    *sg = ch->s;
    *lb = ch->last_bad;
    ch->up = u;
}

/* The state of the QUAT batch loop. */
typedef struct quat_batch {
    const rot_i_timed_cfg *c;
    const double *t;
    size_t n, hmax;
    rot_quat *qo;
    rot_quat *v; /* buffer: samples base .. next - 1 (v_i), their signs and
                    last failing links */
    uint64_t *sg;
    size_t *lb;
    size_t base, next;
    size_t k, lo, hi, seg_end; /* output k's window lo .. hi, its segment's end */
    int need_more;             /* k's window may go on past the buffer */
    double *w;                 /* timed_window's scratch */
    rot_i_timed_memo memo;     /* timed_window's */
    rot_i_defer defer;
    int max_seen;
    int weighted, gauss, tri;
    double *ring; /* rows */
    size_t rr, cols, rmask;
    gauss_rows g;
    even_cache ec; /* even segments */
    uint64_t steps;
    double dmin;
    size_t seg_start, fixed; /* fixed: windows of k - fixed + 1 .. k + fixed - 1 */
} quat_batch;

/* An even segment's windows without a search: 1 + the i such that every
 * offset of i steps is <= H and every offset of i + 1 steps is > H (0 if
 * there is none, or it is above hmax). An offset of i steps is exactly a
 * sum of i steps, between i dmin and i dmax; those products are rounded,
 * so they are taken with a margin of 2^-49 (offsets that close to H are
 * left to the search). */
static size_t even_fixed(double h, double dmin, double dmax, size_t hmax)
{
    if (!(dmin > 0.0))
        return 0;
    const double up = 1.0 + 0x1p-49, down = 1.0 - 0x1p-49;
    for (size_t i = 0; i <= hmax; i++) {
        double di = (double)i, dn = (double)(i + 1);
        if (di * dmax * up <= h && dn * dmin * down > h)
            return i + 1;
        if (dn * dmin * down > h)
            break;
    }
    return 0;
}

/* output k's window that is not chained: timed_window */
static rot_status quat_general(quat_batch *b, size_t m, size_t ci)
{
    return timed_window(b->c, &b->memo, b->v + (b->lo - b->base), b->t + b->lo, NULL, m, ci,
                        b->sg[b->k - b->base], 0, b->w, NULL, &b->defer, &b->qo[b->k], NULL,
                        &b->max_seen);
}

/* The windows of an even segment in the buffer, weights from the even
 * cache; the step bits are those of the steps up to hi. */
/* The weights of an even window (key, shape) from the cache, computed
 * into the set's older slot (not `keep`, a slot still in use) if it is not
 * kept there. */
static inline const double *even_weights(quat_batch *b, uint64_t key, uint32_t shape,
                                         const double *tw, size_t m, double tc, size_t keep,
                                         size_t *slot)
{
    size_t set = even_set(key, shape), i = 2 * set;
    if (b->ec.key[i] != key || b->ec.shape[i] != shape) {
        i++;
        if (b->ec.key[i] != key || b->ec.shape[i] != shape) {
            i = 2 * set + b->ec.victim[set];
            if (i == keep)
                i ^= 1;
            b->ec.victim[set] = (unsigned char)((i & 1) ^ 1);
            kernel_weights(b->c, &b->memo, tw, m, tc, b->ec.w + i * (2 * EVEN_HMAX + 1));
            b->ec.key[i] = key;
            b->ec.shape[i] = shape;
        }
    }
    *slot = i;
    return b->ec.w + i * (2 * EVEN_HMAX + 1);
}

/* even_run when the bounds are certain (b->fixed): windows k - r .. k + r
 * clamped to the segment. Away from the segment's ends the windows of k
 * and k + 1 are taken together (their step bits are those up to k + 1 + r
 * and the same shifted by one); the others, and windows whose links fail,
 * one at a time. */
static rot_status even_fixed_run(quat_batch *b)
{
    const double *t = b->t, dmin = b->dmin;
    const size_t seg_end = b->seg_end, last = b->next - 1, base = b->base;
    const size_t seg_start = b->seg_start, r = b->fixed - 1, m = 2 * r + 1;
    const size_t hlim = seg_end < last ? seg_end : last;
    const uint32_t full = (uint32_t)(m << 8 | r);
    const uint64_t fmask = ((uint64_t)1 << (m - 1)) - 1;
    const size_t *lb = b->lb;
    size_t k = b->k, hi = b->hi;
    uint64_t steps = b->steps;
    rot_status st = ROT_OK;
    while (k <= hlim) {
        while (k >= seg_start + r && k + 1 + r <= hlim) { /* interior pairs */
            for (; hi < k + 1 + r; hi++)
                steps = steps << 1 | (uint64_t)(t[hi + 1] - t[hi] != dmin);
            if (lb[k + r - base] > k - r || lb[k + 1 + r - base] > k + 1 - r)
                break;
            size_t ia, ib;
            const double *wa = even_weights(b, (steps >> 1) & fmask, full, t + (k - r), m, t[k],
                                            SIZE_MAX, &ia);
            const double *wb = even_weights(b, steps & fmask, full, t + (k + 1 - r), m, t[k + 1],
                                            ia, &ib);
            const quat_win xa = {b->v + (k - r - base), wa, m, b->sg[k - base], &b->qo[k]};
            const quat_win xb = {b->v + (k + 1 - r - base), wb, m, b->sg[k + 1 - base],
                                 &b->qo[k + 1]};
            win_sum2(&xa, &xb, &b->defer, 0);
            k += 2;
        }
        if (k > hlim)
            break;
        /* one window alone */
        size_t lo = k - seg_start > r ? k - r : seg_start, e = seg_end - k > r ? k + r : seg_end;
        if (e > last) {
            b->need_more = 1;
            break;
        }
        for (; hi < e; hi++)
            steps = steps << 1 | (uint64_t)(t[hi + 1] - t[hi] != dmin);
        /* the steps after e (a pair's) are not this window's */
        const size_t mm = e - lo + 1, ci = k - lo;
        b->k = k;
        b->lo = lo;
        if (lb[e - base] > lo) {
            st = quat_general(b, mm, ci);
            if (st != ROT_OK)
                break;
        } else {
            size_t ia;
            uint64_t key = (steps >> (hi - e)) & (((uint64_t)1 << (mm - 1)) - 1);
            const quat_win x = {b->v + (lo - base),
                                even_weights(b, key, (uint32_t)(mm << 8 | ci), t + lo, mm, t[k],
                                             SIZE_MAX, &ia),
                                mm, b->sg[k - base], &b->qo[k]};
            win_sum1(&x, &b->defer, 0);
        }
        k++;
    }
    b->k = k;
    b->lo = k - seg_start > r ? k - r : seg_start;
    b->hi = hi;
    b->steps = steps;
    return st;
}

static rot_status even_run(quat_batch *b)
{
    const double *t = b->t, h = b->c->h, dmin = b->dmin;
    const size_t seg_end = b->seg_end, last = b->next - 1;
    const size_t hlim = seg_end < last ? seg_end : last;
    size_t k = b->k, lo = b->lo, hi = b->hi;
    uint64_t steps = b->steps;
    quat_win pend; /* a chained window waiting for a partner (k - 1) */
    int have = 0;
    rot_status st = ROT_OK;
    const size_t fx = b->fixed, seg_start = b->seg_start;
    while (k <= hlim) {
        const double tk = t[k];
        if (fx) { /* lo, hi: as the search would find them */
            size_t r = fx - 1, e = seg_end - k > r ? k + r : seg_end;
            lo = k - seg_start > r ? k - r : seg_start;
            if (e > last) {
                b->need_more = 1;
                break;
            }
            for (; hi < e; hi++)
                steps = steps << 1 | (uint64_t)(t[hi + 1] - t[hi] != dmin);
        } else {
            while (tk - t[lo] > h)
                lo++;
            while (hi < hlim && t[hi + 1] - tk <= h) {
                steps = steps << 1 | (uint64_t)(t[hi + 1] - t[hi] != dmin);
                hi++;
            }
            if (hi == last && hi < seg_end) {
                b->need_more = 1;
                break;
            }
        }
        const size_t m = hi - lo + 1, ci = k - lo;
        if (b->lb[hi - b->base] > lo) {
            win_flush(&pend, &have, &b->defer);
            b->k = k;
            b->lo = lo;
            st = quat_general(b, m, ci);
            if (st != ROT_OK)
                break;
            k++;
            continue;
        }
        uint64_t key = steps & (((uint64_t)1 << (m - 1)) - 1);
        uint32_t shape = (uint32_t)(m << 8 | ci);
        size_t set = even_set(key, shape), i = 2 * set;
        if (b->ec.key[i] != key || b->ec.shape[i] != shape) {
            i++;
            if (b->ec.key[i] != key || b->ec.shape[i] != shape) {
                /* not kept: into the set's older slot */
                i = 2 * set + b->ec.victim[set];
                b->ec.victim[set] ^= 1;
                win_flush(&pend, &have, &b->defer); /* it may use slot i */
                kernel_weights(b->c, &b->memo, t + lo, m, tk,
                               b->ec.w + i * (2 * EVEN_HMAX + 1));
                b->ec.key[i] = key;
                b->ec.shape[i] = shape;
            }
        }
        quat_win x = {b->v + (lo - b->base), b->ec.w + i * (2 * EVEN_HMAX + 1), m,
                      b->sg[k - b->base], &b->qo[k]};
        if (have) {
            win_sum2(&pend, &x, &b->defer, 0);
            have = 0;
        } else {
            pend = x;
            have = 1;
        }
        k++;
    }
    win_flush(&pend, &have, &b->defer);
    b->k = k;
    b->lo = lo;
    b->hi = hi;
    b->steps = steps;
    return st;
}

/* The windows of any other segment in the buffer: rows (weighted
 * kernels) or none (the box). */
static rot_status rows_run(quat_batch *b)
{
    const rot_i_timed_cfg *c = b->c;
    const double *t = b->t, h = c->h;
    const size_t seg_end = b->seg_end, last = b->next - 1, hmax = b->hmax;
    const size_t hlim = seg_end < last ? seg_end : last;
    const size_t cols = b->cols, rmask = b->rmask, rr = b->rr;
    double *ring = b->ring;
    size_t k = b->k, lo = b->lo, hi = b->hi;
    quat_win pend; /* a chained window waiting for a partner (k - 1: its ring row) */
    int have = 0;
    rot_status st = ROT_OK;
    while (k <= hlim) {
        const double tk = t[k];
        while (tk - t[lo] > h)
            lo++;
        while (hi < hlim && t[hi + 1] - tk <= h)
            hi++;
        if (hi == last && hi < seg_end) {
            b->need_more = 1;
            break;
        }
        const size_t m = hi - lo + 1, ci = k - lo, f = hi - k;
        double *row = ring + (k & (rr - 1)) * cols; /* row k: column hmax + d */
        if (b->weighted && f > 0) {
            double *fw = row + hmax + 1;
            size_t p = (k * cols + hmax) & rmask;
            if (b->tri) {
                tri_row(c, t + k, f, fw, ring, p, cols - 1, rmask);
            } else {
                if (b->gauss) {
                    gauss_row(c, &b->g, t + k, f, fw, ring, p, cols - 1, rmask);
                } else {
                    kernel_weights(c, NULL, t + k + 1, f, tk, fw);
                    for (size_t i = 0; i < f; i++) {
                        p = (p + cols - 1) & rmask; /* row k + i + 1, column hmax - i - 1 */
                        ring[p] = fw[i];
                    }
                }
            }
        }
        if (b->lb[hi - b->base] > lo) {
            win_flush(&pend, &have, &b->defer);
            b->k = k;
            b->lo = lo;
            st = quat_general(b, m, ci);
            if (st != ROT_OK)
                break;
        } else {
            quat_win x = {b->v + (lo - b->base), b->weighted ? row + hmax - ci : NULL, m,
                          b->sg[k - b->base], &b->qo[k]};
            win_add(&pend, &have, &x, &b->defer);
        }
        k++;
    }
    win_flush(&pend, &have, &b->defer);
    b->k = k;
    b->lo = lo;
    b->hi = hi;
    return st;
}

static rot_status timed_batch_quat(const rot_i_timed_cfg *c, const double *t,
                                   const rot_quat *qin, size_t n, const timed_scan *sc,
                                   rot_quat *qo, rot_smooth_info *info)
{
    const size_t hmax = sc->hmax;
    quat_batch b;
    memset(&b, 0, sizeof b);
    b.c = c;
    b.t = t;
    b.n = n;
    b.hmax = hmax;
    b.qo = qo;
    b.weighted = c->kernel != ROT_TIME_KERNEL_BOX;
    b.gauss = c->kernel == ROT_TIME_KERNEL_GAUSSIAN;
    b.tri = c->kernel == ROT_TIME_KERNEL_TRIWEIGHT && c->inv != 0.0;
    const int even_ok = b.weighted && hmax <= EVEN_HMAX;
    size_t big = 2 * hmax + 1 < n ? 2 * hmax + 1 : n;
    size_t cap = n - big > TIMED_BLOCK ? big + TIMED_BLOCK : n;
    b.cols = 1;
    b.rr = 2;
    while (b.cols < 2 * hmax + 1)
        b.cols *= 2;
    while (b.rr < hmax + 2)
        b.rr *= 2;
    b.rmask = b.rr * b.cols - 1; /* rr cols <= 2^15 */
    size_t nring = b.weighted ? b.rr * b.cols : 0, ngauss = b.gauss ? 4 * (hmax + 1) : 0;
    size_t neven = even_ok ? 2 * EVEN_SETS * (2 * EVEN_HMAX + 1) : 0;
    /* per buffered sample: the rotation, the last failing link, the sign */
    unsigned char *mem = malloc(cap * (sizeof(rot_quat) + sizeof(size_t) + sizeof(uint64_t)) +
                                (big + nring + ngauss + neven) * sizeof(double));
    if (!mem)
        return ROT_ENOMEM;
    b.v = (rot_quat *)(void *)mem;
    b.lb = (size_t *)(void *)(mem + cap * sizeof(rot_quat));
    b.sg = (uint64_t *)(void *)(b.lb + cap);
    b.w = (double *)(void *)(b.sg + cap);
    b.ring = b.w + big;
    for (size_t i = 0; i < nring; i++)
        b.ring[i] = (i & (b.cols - 1)) == hmax ? 1.0 : 0.0; /* column hmax: K(0) */
    if (b.gauss) {
        b.g.k0 = b.ring + nring;
        b.g.k1 = b.g.k0 + hmax + 1;
        b.g.v0 = b.g.k1 + hmax + 1;
        b.g.v1 = b.g.v0 + hmax + 1;
        for (size_t i = 0; i <= hmax; i++)
            b.g.k0[i] = b.g.k1[i] = b.g.v0[i] = b.g.v1[i] = ROT_NAN;
    }
    b.ec.w = b.ring + nring + ngauss;
    memo_init(&b.memo);
    quat_chain ch = {rot_i_q4_zero(), 0, 0, rot_i_chain_threshold(hmax)};
    const rot_i_d2 one = rot_i_d2_splat(1.0), lim = rot_i_d2_splat(0x1p-20);
    const rot_i_d2 half = rot_i_d2_splat(0.5), c38 = rot_i_d2_splat(0.375);
    size_t len = 0;
    int even = 0;
    b.seg_end = SIZE_MAX;
    rot_status st = ROT_OK;
    while (b.k < n && st == ROT_OK) {
        /* keep the samples from lo on */
        if (b.lo > b.base) {
            size_t drop = b.lo - b.base;
            len -= drop;
            memmove(b.v, b.v + drop, len * sizeof *b.v);
            memmove(b.lb, b.lb + drop, len * sizeof *b.lb);
            memmove(b.sg, b.sg + drop, len * sizeof *b.sg);
            b.base = b.lo;
        }
        size_t next = b.next, end = n - next > cap - len ? next + (cap - len) : n;
        /* two at a time: |q|^2 - 1 and the series for 1/|q| of
         * rot_i_quat_normalize_near_unit in the lanes (the same operations
         * in the same order); samples further from unit one at a time */
        while (next < end) {
            if (next + 1 < end) {
                const rot_quat *qa = &qin[next], *qb = &qin[next + 1];
                rot_i_d2 x = rot_i_d2_set(qa->x, qb->x), y = rot_i_d2_set(qa->y, qb->y);
                rot_i_d2 z = rot_i_d2_set(qa->z, qb->z), ww = rot_i_d2_set(qa->w, qb->w);
                rot_i_d2 e = rot_i_d2_sub(
                    rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(x, x), rot_i_d2_mul(y, y)),
                                              rot_i_d2_mul(z, z)),
                                 rot_i_d2_mul(ww, ww)),
                    one);
                if (rot_i_m2_all(rot_i_d2_le(rot_i_d2_abs(e), lim))) {
                    rot_i_d2 inv = rot_i_d2_sub(
                        one, rot_i_d2_mul(e, rot_i_d2_sub(half, rot_i_d2_mul(c38, e))));
                    chain_put(&ch, rot_i_q4_scale(rot_i_q4_load(qa), rot_i_d2_lane0(inv)), next,
                              b.v + len, b.sg + len, b.lb + len);
                    chain_put(&ch, rot_i_q4_scale(rot_i_q4_load(qb), rot_i_d2_lane1(inv)),
                              next + 1, b.v + len + 1, b.sg + len + 1, b.lb + len + 1);
                    next += 2;
                    len += 2;
                    continue;
                }
            }
            rot_quat u = {0, 0, 0, 1};
            (void)rot_i_quat_normalize_near_unit(qin[next], &u);
            chain_put(&ch, rot_i_q4_load(&u), next, b.v + len, b.sg + len, b.lb + len);
            next++;
            len++;
        }
        b.next = next;
        b.need_more = 0;
        while (b.k < next && !b.need_more && st == ROT_OK) {
            if (b.seg_end == SIZE_MAX || b.k > b.seg_end) { /* k starts a segment */
                b.lo = b.hi = b.seg_start = b.k;
                double dmax;
                if (sc->gaps) {
                    b.seg_end = segment_scan(t, n, b.k, c->gap, &even, &b.dmin, &dmax);
                } else { /* one segment: the scan's steps */
                    b.seg_end = n - 1;
                    even = segment_even(t, 0, n - 1, sc->dmin, sc->dmax);
                    b.dmin = sc->dmin;
                    dmax = sc->dmax;
                }
                b.fixed = even ? even_fixed(c->h, b.dmin, dmax, hmax) : 0;
                even = even && even_ok;
                if (even) {
                    memset(b.ec.shape, 0, sizeof b.ec.shape);
                    b.steps = 0;
                }
            }
            st = !even ? rows_run(&b) : b.fixed ? even_fixed_run(&b) : even_run(&b);
        }
    }
    rot_i_defer_flush(&b.defer); /* the windows before k */
    if (info) {
        info->index = st == ROT_OK ? n : b.k;
        info->max_iterations = b.max_seen;
    }
    free(mem);
    return st;
}

/* ---- the general batch loop ------------------------------------------------
 * rot_smooth_timed (other methods, and QUAT with wider windows) and
 * rot_pose_smooth_timed: the times are read where they are; the normalised
 * samples (and positions) go block by block into a linear buffer that
 * keeps, in front, the samples from the start of the oldest open window
 * (at most the largest window), so every window is one contiguous run;
 * each window is evaluated by timed_window once the sample after its end
 * is buffered (or the data end). The chain test of QUAT uses one
 * threshold, that of the most links any window has (hmax), and the index
 * of the last link that fails it as of each sample: a window is chained
 * when no link after its first sample fails. */
static rot_status timed_batch(const rot_i_timed_cfg *c, const double *t, const rot_quat *qin,
                              const rot_pose *pin, size_t n, const timed_scan *sc,
                              const rot_vec3 *body_point, rot_quat *qo, rot_pose *po,
                              rot_smooth_info *info)
{
    int chain = chained_row(c), poses = pin != NULL;
    const size_t hmax = sc->hmax;
    if (chain && qo && hmax <= TIMED_ROW_MAX)
        return timed_batch_quat(c, t, qin, n, sc, qo, info);
    /* the largest window: at most 2 hmax + 1 samples */
    size_t big = hmax < (n - 1) / 2 ? 2 * hmax + 1 : n;
    size_t cap = n - big > TIMED_BLOCK ? big + TIMED_BLOCK : n;
    /* per buffered sample: the rotation, (chain) the last failing link and
     * the sign, (poses) the position; and big weights */
    size_t per = sizeof(rot_quat) + (chain ? sizeof(size_t) + sizeof(uint64_t) : 0) +
                 (poses ? sizeof(rot_vec3) : 0);
    if (!rot_i_size_ok(cap, per) || cap * per > SIZE_MAX - big * sizeof(double))
        return ROT_EINVAL; /* a buffer larger than memory: not for real inputs */
    unsigned char *mem = malloc(cap * per + big * sizeof(double));
    if (!mem)
        return ROT_ENOMEM;
    rot_quat *v = (rot_quat *)(void *)mem;
    unsigned char *m = mem + cap * sizeof(rot_quat);
    size_t *lb = NULL;
    uint64_t *sg = NULL;
    rot_vec3 *pv = NULL;
    if (chain) {
        lb = (size_t *)(void *)m;
        m += cap * sizeof(size_t);
        sg = (uint64_t *)(void *)m;
        m += cap * sizeof(uint64_t);
    }
    if (poses) {
        pv = (rot_vec3 *)(void *)m;
        m += cap * sizeof(rot_vec3);
    }
    double *w = (double *)(void *)m;
    const double thr = rot_i_chain_threshold(hmax), h = c->h, gap = c->gap;
    size_t base = 0, len = 0, next = 0; /* buffer: samples base .. next - 1 */
    size_t k = 0, lo = 0, hi = 0, lo_for = 0, last_bad = 0;
    int max_seen = 0;
    rot_i_timed_memo memo;
    memo_init(&memo);
    /* QUAT rotations: renormalisations batched (rot_i_defer, the same bits) */
    rot_i_defer dbuf, *defer = chain && qo ? &dbuf : NULL;
    dbuf.n = 0;
    rot_status st = ROT_OK;
    while (k < n && st == ROT_OK) {
        /* keep the samples from lo (the start of output k's window, or a
         * lower bound of it), and at least the last one (the chain link) */
        size_t keep = next > 0 && lo > next - 1 ? next - 1 : lo;
        if (keep > base) {
            size_t drop = keep - base;
            len -= drop;
            memmove(v, v + drop, len * sizeof *v);
            if (chain) {
                memmove(lb, lb + drop, len * sizeof *lb);
                memmove(sg, sg + drop, len * sizeof *sg);
            }
            if (poses)
                memmove(pv, pv + drop, len * sizeof *pv);
            base = keep;
        }
        size_t end = n - next > cap - len ? next + (cap - len) : n;
        for (; next < end; next++, len++) {
            rot_quat u = {0, 0, 0, 1};
            rot_vec3 p = {0, 0, 0};
            if (poses) {
                (void)rot_i_timed_pose_ok(&pin[next], body_point, &u, &p);
                pv[len] = p;
            } else {
                (void)rot_i_quat_normalize_near_unit(qin[next], &u);
            }
            if (chain) {
                /* v_i = s_i u_i, s_i = sign(u_i . v_(i-1)), as the ring */
                uint64_t si = 0;
                if (next > 0) {
                    double d = rot_i_qdot(u, v[len - 1]);
                    si = rot_i_sign_bit(d);
                    last_bad = fabs(d) > thr ? last_bad : next;
                    u = rot_i_q4_quat(rot_i_q4_flip(rot_i_q4_load(&u), si));
                }
                sg[len] = si;
                lb[len] = last_bad;
            }
            v[len] = u;
        }
        /* the windows that end before the last buffered sample (or at the
         * data end) */
        while (k < next) {
            if (lo_for != k) { /* output k's window start */
                if (t[k] - t[k - 1] > gap)
                    lo = k;
                while (t[k] - t[lo] > h)
                    lo++;
                lo_for = k;
            }
            if (hi < k)
                hi = k;
            while (hi + 1 < next && !(t[hi + 1] - t[hi] > gap) && t[hi + 1] - t[k] <= h)
                hi++;
            if (hi + 1 == next && next < n)
                break; /* it may go on past the buffer */
            size_t mm = hi - lo + 1, b0 = lo - base;
            st = timed_window(c, &memo, v + b0, t + lo, poses ? pv + b0 : NULL, mm, k - lo,
                              chain ? sg[k - base] : 0, chain && lb[hi - base] <= lo, w,
                              body_point, defer, qo ? &qo[k] : NULL, po ? &po[k] : NULL,
                              &max_seen);
            if (st != ROT_OK)
                break;
            k++;
        }
    }
    if (defer)
        rot_i_defer_flush(defer); /* the windows before k */
    if (info) {
        info->index = st == ROT_OK ? n : k;
        info->max_iterations = max_seen;
    }
    free(mem);
    return st;
}

rot_status rot_i_timed_batch(const rot_i_timed_cfg *c, const double *t, const rot_quat *qin,
                             const rot_pose *pin, size_t n, const rot_vec3 *body_point,
                             rot_quat *qo, rot_pose *po, rot_smooth_info *info)
{
    timed_scan sc;
    (void)times_scan(c, t, n, &sc); /* the times were checked */
    return timed_batch(c, t, qin, pin, n, &sc, body_point, qo, po, info);
}

int rot_i_timed_pose_ok(const rot_pose *pose, const rot_vec3 *body_point, rot_quat *u,
                        rot_vec3 *p)
{
    if (!rot_i_isfinite_vec3(&pose->t) || !rot_i_quat_normalize_near_unit(pose->q, u))
        return 0;
    *p = rot_i_pose_body_point(*u, pose->t, body_point);
    return rot_i_isfinite_vec3(p);
}

rot_status rot_i_timed_push(rot_i_timed *e, double t, rot_quat u, rot_vec3 p, double *t_out,
                            rot_quat *qo, rot_pose *po, size_t *n_out, rot_smooth_info *info)
{
    size_t lo, ls;
    rot_status st = rot_i_timed_room(e, t, &lo, &ls);
    if (st != ROT_OK)
        return st;
    rot_i_timed_store(e, t, u, p, lo, ls);
    size_t count = 0, index = SIZE_MAX;
    st = rot_i_timed_emit(e, 0, qo, po, t_out, &count, &index);
    *n_out = count;
    if (info && index != SIZE_MAX) {
        info->index = index;
        info->max_iterations = e->max_seen;
    }
    return st;
}

rot_status rot_i_timed_flush(rot_i_timed *e, double *t_out, rot_quat *qo, rot_pose *po,
                             size_t *n_out, rot_smooth_info *info)
{
    size_t count = 0, index = 0;
    rot_status st = rot_i_timed_emit(e, 1, qo, po, t_out, &count, &index);
    *n_out = count;
    if (info) {
        info->index = st == ROT_OK ? e->pushed : index;
        info->max_iterations = e->max_seen;
    }
    rot_i_timed_reset(e);
    return st;
}

/* ---- rot_smooth_timed ---------------------------------------------------- */

rot_status rot_smooth_timed(rot_smooth_method method, const double *t, const rot_quat *in,
                            size_t n, double half_width, const rot_timed_options *opt,
                            rot_quat *out, rot_smooth_info *info)
{
    if (!t || !in || !out || n == 0 || !rot_i_size_ok(n, sizeof *in))
        return ROT_EINVAL;
    if (rot_i_bytes_overlap(out, n * sizeof *out, in, n * sizeof *in) ||
        rot_i_bytes_overlap(out, n * sizeof *out, t, n * sizeof *t))
        return ROT_EINVAL;
    rot_i_timed_cfg cfg;
    rot_status st = rot_i_timed_config(method, half_width, opt, &cfg);
    if (st != ROT_OK)
        return st;
    timed_scan sc;
    if (!times_scan(&cfg, t, n, &sc) || !rot_i_samples_ok(in, n))
        return ROT_EDOM;
    return timed_batch(&cfg, t, in, NULL, n, &sc, NULL, out, NULL, info);
}

/* ---- streaming ------------------------------------------------------------ */

struct rot_timed_smoother {
    rot_i_timed e;
};

/* The header rounded up so the arrays behind it are aligned for doubles. */
#define TIMED_HEAD ((sizeof(rot_timed_smoother) + 15) / 16 * 16)

rot_status rot_timed_smoother_create(rot_smooth_method method, double half_width,
                                     size_t capacity, const rot_timed_options *opt,
                                     rot_timed_smoother **out)
{
    if (!out)
        return ROT_EINVAL;
    rot_i_timed_cfg cfg;
    rot_status st = rot_i_timed_config(method, half_width, opt, &cfg);
    if (st != ROT_OK)
        return st;
    size_t bytes = rot_i_timed_bytes(&cfg, capacity, 0);
    if (capacity == 0 || bytes == 0 || bytes > SIZE_MAX - TIMED_HEAD)
        return ROT_EINVAL;
    unsigned char *m = malloc(TIMED_HEAD + bytes);
    if (!m)
        return ROT_ENOMEM;
    rot_timed_smoother *s = (rot_timed_smoother *)(void *)m;
    rot_i_timed_init(&s->e, &cfg, capacity, 0, m + TIMED_HEAD);
    *out = s;
    return ROT_OK;
}

void rot_timed_smoother_free(rot_timed_smoother *s)
{
    free(s);
}

void rot_timed_smoother_reset(rot_timed_smoother *s)
{
    if (s)
        rot_i_timed_reset(&s->e);
}

rot_status rot_timed_smoother_push(rot_timed_smoother *s, double t, const rot_quat *q,
                                   double *t_out, rot_quat *out, size_t *n_out,
                                   rot_smooth_info *info)
{
    if (!s || !q || !out || !n_out)
        return ROT_EINVAL;
    rot_quat u;
    if (!isfinite(t) || (s->e.pushed > 0 && t < s->e.t_last) ||
        !rot_i_quat_normalize_near_unit(*q, &u))
        return ROT_EDOM;
    const rot_vec3 zero = {0.0, 0.0, 0.0};
    return rot_i_timed_push(&s->e, t, u, zero, t_out, out, NULL, n_out, info);
}

rot_status rot_timed_smoother_flush(rot_timed_smoother *s, double *t_out, rot_quat *out,
                                    size_t *n_out, rot_smooth_info *info)
{
    if (!s || !n_out || (s->e.emitted < s->e.pushed && !out))
        return ROT_EINVAL;
    return rot_i_timed_flush(&s->e, t_out, out, NULL, n_out, info);
}
