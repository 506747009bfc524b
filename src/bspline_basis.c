/*
 * bspline_basis.c -- knot vectors, segments and the cumulative cubic basis
 * of the B-splines (see bspline_basis.h for the conventions).
 */
#include "bspline_basis.h"

rot_status rot_i_bspline_check_uniform(double t0, double dt, size_t n_ctrl)
{
    if (n_ctrl < 4 || n_ctrl > SIZE_MAX / 256)
        return ROT_EINVAL;
    if (!isfinite(t0) || !isfinite(dt) || !(dt > 0.0))
        return ROT_EDOM;
    /* the implied knots, first and last (the others lie between) */
    if (!isfinite(t0 - 3.0 * dt) || !isfinite(t0 + (double)n_ctrl * dt))
        return ROT_EDOM;
    if (dt < ROT_CURVE_MIN_SPACING)
        return ROT_ERANGE;
    /* The knots as rot_i_bspline_grid_init computes them must be strictly
     * increasing: a dt below the resolution of the times near t0 (e.g.
     * t0 = 1e300, dt = 1) would give empty spans and an empty domain. */
    double prev = t0 - 3.0 * dt;
    for (size_t k = 1; k < n_ctrl + 4; k++) {
        double kv = t0 + ((double)k - 3.0) * dt;
        if (!(kv > prev))
            return ROT_ERANGE;
        prev = kv;
    }
    return ROT_OK;
}

rot_status rot_i_bspline_check_knots(const double *knots, size_t n_knots)
{
    if (!knots || n_knots < 8 || n_knots > SIZE_MAX / 256)
        return ROT_EINVAL;
    size_t n_ctrl = n_knots - 4;
    for (size_t k = 0; k < n_knots; k++) {
        if (!isfinite(knots[k]))
            return ROT_EDOM;
        if (k > 0 && (!(knots[k] >= knots[k - 1]) || !isfinite(knots[k] - knots[k - 1])))
            return ROT_EDOM;
    }
    if (!(knots[3] < knots[4]) || !(knots[n_ctrl - 1] < knots[n_ctrl]))
        return ROT_EDOM;
    /* interior multiplicity: k_j = k_{j+3} with k_3 < k_j < k_{n_ctrl} */
    for (size_t j = 4; j + 3 <= n_ctrl - 1; j++)
        if (knots[j] == knots[j + 3])
            return ROT_EDOM;
    for (size_t m = 3; m < n_ctrl; m++)
        if (knots[m + 1] > knots[m] && knots[m + 1] - knots[m] < ROT_CURVE_MIN_SPACING)
            return ROT_ERANGE;
    return ROT_OK;
}

/* Distinct knot values in [k_3, k_{n_ctrl}]. */
static size_t breakpoint_count(const double *knots, size_t n_ctrl)
{
    size_t nb = 1;
    for (size_t m = 3; m < n_ctrl; m++)
        if (knots[m + 1] > knots[m])
            nb++;
    return nb;
}

/* Layout: [knots: n_ctrl + 4 doubles][knots.h arrays of nb breakpoints]
 * [non-uniform: coef 12 (nb - 1) doubles][first: nb - 1 size_t]. */
static size_t grid_layout(size_t n_ctrl, size_t nb, int uniform, size_t *off_kn, size_t *off_coef,
                          size_t *off_first)
{
    size_t kb = rot_i_knots_bytes(nb);
    if (kb == 0 || !rot_i_size_ok(n_ctrl + 4, sizeof(double)))
        return 0;
    size_t bytes = (n_ctrl + 4) * sizeof(double);
    *off_kn = bytes;
    if (bytes > SIZE_MAX - kb)
        return 0;
    bytes += kb;
    bytes = (bytes + 7u) & ~(size_t)7u;
    *off_coef = bytes;
    *off_first = bytes;
    if (uniform)
        return bytes;
    size_t ns = nb - 1;
    if (!rot_i_size_ok(ns, 12 * sizeof(double)) || !rot_i_size_ok(ns, sizeof(size_t)))
        return 0;
    size_t cb = ns * 12 * sizeof(double), fb = ns * sizeof(size_t);
    if (bytes > SIZE_MAX - cb - fb || cb > SIZE_MAX - fb)
        return 0;
    *off_first = bytes + cb;
    return bytes + cb + fb;
}

size_t rot_i_bspline_grid_bytes(const double *knots, size_t n_ctrl)
{
    size_t a, b, c;
    if (!knots)
        return grid_layout(n_ctrl, n_ctrl - 2, 1, &a, &b, &c);
    return grid_layout(n_ctrl, breakpoint_count(knots, n_ctrl), 0, &a, &b, &c);
}

/* de Boor-Cox (de Boor 1978; Piegl and Tiller, The NURBS Book, eq. 2.5)
 * on polynomials in u over the span [k_m, k_{m+1}), t = k_m + h u:
 *   N_{j,p} = (t - k_j)/(k_{j+p} - k_j) N_{j,p-1}
 *           + (k_{j+p+1} - t)/(k_{j+p+1} - k_{j+1}) N_{j+1,p-1},
 * a zero denominator giving a zero term (its N is zero on the span). Each
 * factor is a0 + a1 u with |a0|, |a1| <= 1 (the denominators contain the
 * span). Then the cumulative rows Btilde_3 = N_m, Btilde_2 = N_{m-1} +
 * Btilde_3, Btilde_1 = N_{m-2} + Btilde_2. */
static void span_coef(const double *k, size_t m, double out[12])
{
    double N[4][4]; /* N[i]: N_{m-p+i, p} coefficients of u^0..u^3 */
    double h = k[m + 1] - k[m];
    memset(N, 0, sizeof N);
    N[0][0] = 1.0;
    for (size_t p = 1; p <= 3; p++) {
        double M[4][4];
        memset(M, 0, sizeof M);
        for (size_t i = 0; i <= p; i++) {
            size_t j = m - p + i;
            /* left: N_{j,p-1} is entry i-1 of the previous level (i >= 1) */
            if (i >= 1) {
                double den = k[j + p] - k[j];
                if (den > 0.0) {
                    double a0 = (k[m] - k[j]) / den, a1 = h / den;
                    for (int e = 3; e >= 0; e--)
                        M[i][e] += a0 * N[i - 1][e] + (e > 0 ? a1 * N[i - 1][e - 1] : 0.0);
                }
            }
            /* right: N_{j+1,p-1} is entry i of the previous level (i <= p-1) */
            if (i + 1 <= p) {
                double den = k[j + p + 1] - k[j + 1];
                if (den > 0.0) {
                    double a0 = (k[j + p + 1] - k[m]) / den, a1 = -h / den;
                    for (int e = 3; e >= 0; e--)
                        M[i][e] += a0 * N[i][e] + (e > 0 ? a1 * N[i][e - 1] : 0.0);
                }
            }
        }
        memcpy(N, M, sizeof N);
    }
    /* N[0..3] = N_{m-3..m} */
    for (int e = 0; e < 4; e++) {
        double b3 = N[3][e], b2 = N[2][e] + b3, b1 = N[1][e] + b2;
        out[e] = b1;
        out[4 + e] = b2;
        out[8 + e] = b3;
    }
}

double rot_i_bspline_extend_reach(double h)
{
    /* |d^r Btilde/du^r| <= 100 L^(3-r) for |u| <= L >= 1 (coefficients of
     * magnitude below 8, see span_coef); with steps up to pi the rates
     * are below 1e3 L^2/h and the accelerations below 1e3 L/h^2 +
     * 3 (1e3 L^2/h)^2: both stay under 1e300 for L <= sqrt(3e148 h) and
     * L <= 1e296 h^2. */
    double L = ROT_CURVE_EXTEND_MAX;
    double a = sqrt(3e148 * h), b = 1e296 * h * h;
    if (a < L)
        L = a;
    if (b < L)
        L = b;
    return L;
}

void rot_i_bspline_grid_init(rot_i_bspline_grid *g, const double *knots, double t0, double dt,
                             size_t n_ctrl, rot_curve_extrapolate extrapolate, void *memory)
{
    int uniform = knots == NULL;
    size_t nb = uniform ? n_ctrl - 2 : breakpoint_count(knots, n_ctrl);
    size_t off_kn = 0, off_coef = 0, off_first = 0;
    (void)grid_layout(n_ctrl, nb, uniform, &off_kn, &off_coef, &off_first);
    unsigned char *mem = memory;
    double *kv = (double *)(void *)mem;
    double *bp = (double *)(void *)(mem + off_coef); /* scratch: before coef is written */
    g->n_ctrl = n_ctrl;
    g->n_seg = nb - 1;
    g->first = NULL;
    g->coef = NULL;
    g->dt = uniform ? dt : 0.0;
    if (uniform) {
        for (size_t k = 0; k < n_ctrl + 4; k++)
            kv[k] = t0 + ((double)k - 3.0) * dt;
        rot_i_knots_init(&g->k, kv + 3, nb, extrapolate, mem + off_kn);
    } else {
        memcpy(kv, knots, (n_ctrl + 4) * sizeof(double));
        double *coef = (double *)(void *)(mem + off_coef);
        size_t *first = (size_t *)(void *)(mem + off_first);
        /* breakpoints: into the knots.h block directly (rot_i_knots_init
         * copies them; build them in the coefficient area first, which is
         * at least as large as nb doubles: 12 (nb-1) >= nb for nb >= 2) */
        size_t s = 0;
        bp[s++] = kv[3];
        for (size_t m = 3; m < n_ctrl; m++)
            if (kv[m + 1] > kv[m])
                bp[s++] = kv[m + 1];
        rot_i_knots_init(&g->k, bp, nb, extrapolate, mem + off_kn);
        s = 0;
        for (size_t m = 3; m < n_ctrl; m++) {
            if (kv[m + 1] > kv[m]) {
                first[s] = m - 3;
                span_coef(kv, m, coef + 12 * s);
                s++;
            }
        }
        g->first = first;
        g->coef = coef;
    }
    g->knots = kv;
    size_t n = g->k.n;
    rot_i_knots_limit_extension(&g->k, 0, rot_i_bspline_extend_reach(g->k.t[1] - g->k.t[0]));
    rot_i_knots_limit_extension(&g->k, 1,
                                rot_i_bspline_extend_reach(g->k.t[n - 1] - g->k.t[n - 2]));
}

void rot_i_bspline_pos_at(const rot_i_bspline_grid *g, size_t seg, double t,
                          rot_i_bspline_pos *pos)
{
    rot_i_knot_pos kp;
    rot_i_knots_pos(&g->k, seg, t, &kp);
    pos->t = kp.t;
    if (kp.clamped) {
        int end = kp.key != 0;
        pos->seg = end ? g->n_seg - 1 : 0;
        pos->u = end ? 1.0 : 0.0;
        pos->h = g->k.t[pos->seg + 1] - g->k.t[pos->seg];
        pos->clamped = 1;
    } else {
        pos->seg = kp.seg;
        pos->u = kp.tau;
        pos->h = kp.h;
        pos->clamped = 0;
    }
    pos->first = g->first ? g->first[pos->seg] : pos->seg;
}

rot_status rot_i_bspline_locate(const rot_i_bspline_grid *g, double t, rot_i_bspline_pos *pos)
{
    rot_i_knot_pos kp;
    rot_status st = rot_i_knots_locate(&g->k, t, &kp);
    if (st != ROT_OK)
        return st;
    rot_i_bspline_pos_at(g, kp.seg, t, pos);
    return ROT_OK;
}
