/*
 * pose_curve.c -- curves of rigid-body poses through key poses at given
 * times, in two modes:
 *
 *   DECOUPLED  the rotation is a rot_curve of the chosen kind, and the
 *              world position p = t + R c of a body point c (the centre of
 *              mass) follows its own curve: linear for SLERP, a cubic
 *              Hermite spline with the rotation's tangent rule for BEZIER
 *              and SQUAD, the C2 cubic spline for SPLINE and
 *              SPLINE_RECURSIVE. The pose is (q, p - R(q) c).
 *   SCREW      piecewise geodesic motion on SE(3): T_i exp(tau xi_i) with
 *              xi_i = log(T_i^-1 T_{i+1}) (SLERP kind only).
 *
 * The translation splines are solved here (tridiagonal systems for the knot
 * velocities; cyclic ones by Sherman-Morrison for periodic curves), then
 * stored in power form per segment for evaluation.
 *
 * References: de Boor, "A Practical Guide to Splines" (1978/2001), ch. IV
 * (cubic spline interpolation through the knot slopes); Park and
 * Ravani (1997) for the rotation curves; Barfoot (2017) ch. 7 for exp/log.
 */
#include "internal.h"

#include "cubic.h"

/* Samples per chunk when eval_n calls rot_curve_eval_n into stack buffers
 * (one segment search per chunk, 3.5 KiB of stack). */
#define PC_CHUNK 64


struct rot_pose_curve {
    rot_pose_mode mode;
    rot_curve_kind kind;
    rot_curve_extrapolate extrapolate;
    size_t n;
    rot_vec3 body_point;
    int has_body_point;  /* body_point != 0: the rotation enters t */
    double seg_scale;    /* (n - 1) / (t_{n-1} - t_0): the bucket of a time */
    double *times;       /* n */
    size_t *bucket;      /* n - 1 buckets of equal length over the domain:
                            bucket[b] = the segment holding the bucket's
                            start, the first guess of a search */
    /* DECOUPLED */
    rot_curve *rotation;
    rot_i_cubic_knot *seg; /* n records: the body point's key positions and
                              segment cubics (cubic.h), one record per
                              random evaluation */
    rot_i_cubic_rule rule; /* the translation rule */
    /* SCREW */
    rot_pose *keys;      /* n, unit and sign-aligned */
    rot_twist *twist;    /* n - 1 */
    double *angle;       /* n - 1: |phi_i| of the twists */
};

/* R(u) v for a unit u (15 mul + 15 add). */
static inline rot_vec3 pc_rotate(rot_quat u, rot_vec3 v)
{
    rot_vec3 uv = rot_i_qvec(u);
    rot_vec3 c = rot_i_scale(rot_i_cross(uv, v), 2.0);
    return rot_i_add(rot_i_add(v, rot_i_scale(c, u.w)), rot_i_cross(uv, c));
}

/* R(q) v for any finite non-zero q without normalising it first:
 * v + (2/|q|^2) (w (u x v) + u x (u x v)), u = vec q, exact at every scale
 * where |q|^2 neither overflows nor underflows (else normalised first). */
static inline rot_vec3 pc_rotate_any(rot_quat q, rot_vec3 v)
{
    double n2 = rot_i_qdot(q, q);
    if (!(n2 > 1e-290 && n2 < 1e290)) {
        rot_quat u = q;
        (void)rot_i_quat_normalize(q, &u);
        return pc_rotate(u, v);
    }
    rot_vec3 uv = rot_i_qvec(q);
    rot_vec3 c = rot_i_cross(uv, v);
    rot_vec3 d = rot_i_add(rot_i_scale(c, q.w), rot_i_cross(uv, c));
    return rot_i_add(v, rot_i_scale(d, 2.0 / n2));
}

void rot_pose_curve_options_init(rot_pose_curve_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->version = ROT_POSE_CURVE_OPTIONS_VERSION;
    opt->mode = ROT_POSE_DECOUPLED;
    (void)rot_curve_options_init(&opt->rotation, ROT_CURVE_OPTIONS_VERSION);
}

/* The arrays live in the same allocation as the header (see create). */
void rot_pose_curve_free(rot_pose_curve *curve)
{
    if (!curve)
        return;
    rot_curve_free(curve->rotation);
    free(curve);
}

/* ---- the translation rule ------------------------------------------------ */

/* Per rotation kind: the translation rule AUTO stands for, and whether the
 * rotation options' end condition applies (else the translation has natural
 * ends and no periodic closure or clamped velocities). A kind without a row
 * is a build error. */
typedef struct pc_kind_row {
    rot_pose_translation auto_rule;
    int ends;
} pc_kind_row;

#ifdef ROT_CURVE_KIND_COUNT
#define PC_KIND_COUNT ROT_CURVE_KIND_COUNT
#else
/* Until the header defines ROT_CURVE_KIND_COUNT: the kinds 0..4. */
#define PC_KIND_COUNT ((size_t)ROT_CURVE_SPLINE_RECURSIVE + 1)
#endif

static const pc_kind_row PC_KINDS[] = {
    [ROT_CURVE_SLERP] = {ROT_POSE_TRANSLATION_LINEAR, 0},
    [ROT_CURVE_BEZIER] = {ROT_POSE_TRANSLATION_HERMITE, 1},
    [ROT_CURVE_SQUAD] = {ROT_POSE_TRANSLATION_HERMITE, 1},
    [ROT_CURVE_SPLINE] = {ROT_POSE_TRANSLATION_SPLINE, 1},
    /* the translation analogue of Park-Ravani's recursion is unstable: the
     * natural C2 spline instead (the rotation ignores end conditions) */
    [ROT_CURVE_SPLINE_RECURSIVE] = {ROT_POSE_TRANSLATION_SPLINE, 0},
};

_Static_assert(sizeof PC_KINDS / sizeof PC_KINDS[0] == PC_KIND_COUNT,
               "every rot_curve_kind needs a row in PC_KINDS (pose_curve.c)");

/* The cubic rule of a translation option for a kind (kind valid). */
static rot_i_cubic_rule pc_rule(rot_pose_translation tr, rot_curve_kind kind)
{
    if (tr == ROT_POSE_TRANSLATION_AUTO)
        tr = PC_KINDS[kind].auto_rule;
    switch (tr) {
    case ROT_POSE_TRANSLATION_LINEAR:
        return ROT_I_CUBIC_LINEAR;
    case ROT_POSE_TRANSLATION_HERMITE:
        return ROT_I_CUBIC_HERMITE;
    case ROT_POSE_TRANSLATION_AUTO: /* not reached: every row names a rule */
    case ROT_POSE_TRANSLATION_SPLINE:
        return ROT_I_CUBIC_SPLINE;
    }
    return ROT_I_CUBIC_SPLINE;
}

/* ---- creation ----------------------------------------------------------- */

rot_status rot_pose_curve_create(rot_curve_kind kind, const double *times, const rot_pose *keys,
                                 size_t n, rot_pose_curve **out)
{
    return rot_pose_curve_create_ex(kind, times, keys, n, NULL, out);
}

static int pc_options_ok(const rot_pose_curve_options *o)
{
    const rot_curve_options *r = &o->rotation;
    if (o->version != ROT_POSE_CURVE_OPTIONS_VERSION || r->version != ROT_CURVE_OPTIONS_VERSION)
        return 0;
    if (o->mode != ROT_POSE_DECOUPLED && o->mode != ROT_POSE_SCREW)
        return 0;
    if ((unsigned)r->end > (unsigned)ROT_CURVE_END_PERIODIC ||
        (unsigned)r->tangent > (unsigned)ROT_CURVE_TANGENT_SHOEMAKE ||
        (unsigned)r->extrapolate > (unsigned)ROT_CURVE_EXTRAPOLATE_ERROR)
        return 0;
    if ((unsigned)o->translation >= (unsigned)ROT_POSE_TRANSLATION_COUNT)
        return 0;
    return 1;
}

/* One allocation holds the header and every array (all made of doubles, so
 * the header size, a multiple of 8, keeps them aligned). */
static rot_pose_curve *pc_alloc(rot_pose_mode mode, size_t n)
{
    size_t segs = n - 1;
    size_t bytes = sizeof(rot_pose_curve) + n * sizeof(double) + segs * sizeof(size_t);
    if (mode == ROT_POSE_SCREW)
        bytes += n * sizeof(rot_pose) + segs * (sizeof(rot_twist) + sizeof(double));
    else
        bytes += n * sizeof(rot_i_cubic_knot);
    unsigned char *m = malloc(bytes);
    if (!m)
        return NULL;
    rot_pose_curve *c = (rot_pose_curve *)(void *)m;
    memset(c, 0, sizeof *c); /* the arrays are all written by create */
    unsigned char *q = m + sizeof(rot_pose_curve);
    c->times = (double *)(void *)q;
    q += n * sizeof(double);
    c->bucket = (size_t *)(void *)q;
    q += segs * sizeof(size_t);
    if (mode == ROT_POSE_SCREW) {
        c->keys = (rot_pose *)(void *)q;
        q += n * sizeof(rot_pose);
        c->twist = (rot_twist *)(void *)q;
        q += segs * sizeof(rot_twist);
        c->angle = (double *)(void *)q;
    } else {
        c->seg = (rot_i_cubic_knot *)(void *)q;
    }
    return c;
}

rot_status rot_pose_curve_create_ex(rot_curve_kind kind, const double *times,
                                    const rot_pose *keys, size_t n,
                                    const rot_pose_curve_options *opt, rot_pose_curve **out)
{
    rot_pose_curve_options defaults;
    if (!times || !keys || !out || n == 0)
        return ROT_EINVAL;
    if ((size_t)kind >= PC_KIND_COUNT)
        return ROT_EINVAL;
    if (!opt) {
        rot_pose_curve_options_init(&defaults);
        opt = &defaults;
    }
    if (!pc_options_ok(opt))
        return ROT_EINVAL;
    if (opt->mode == ROT_POSE_SCREW && kind != ROT_CURVE_SLERP)
        return ROT_EINVAL;
    int cubic_ends = opt->mode == ROT_POSE_DECOUPLED && PC_KINDS[kind].ends;
    int periodic = cubic_ends && opt->rotation.end == ROT_CURVE_END_PERIODIC;
    int clamped = cubic_ends && opt->rotation.end == ROT_CURVE_END_CLAMPED;
    if (periodic && n < 3)
        return ROT_EINVAL;
    /* the largest per-key footprint: scratch of 15 doubles, arrays of 12 */
    if (!rot_i_size_ok(n, 16 * sizeof(double)))
        return ROT_EINVAL;
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1])))
            return ROT_EDOM;
        /* rot_i_quat_normalize succeeds exactly for finite non-zero q */
        const rot_quat *q = &keys[k].q;
        if (!rot_i_isfinite_vec3(&keys[k].t) || !rot_i_isfinite_quat(q) ||
            (q->x == 0.0 && q->y == 0.0 && q->z == 0.0 && q->w == 0.0))
            return ROT_EDOM;
    }
    /* differences of times must be finite (e.g. -1e308 .. 1e308) */
    if (n > 1 && !isfinite(times[n - 1] - times[0]))
        return ROT_EDOM;
    if (!rot_i_isfinite_vec3(&opt->body_point) ||
        (clamped && (!rot_i_isfinite_vec3(&opt->velocity_start) ||
                     !rot_i_isfinite_vec3(&opt->velocity_end))))
        return ROT_EDOM;
    /* as rot_curve: spacings below ROT_CURVE_MIN_SPACING are refused (the
     * rates 1/h and coefficients 1/h^2 would approach overflow), after the
     * ROT_EDOM checks */
    for (size_t k = 1; k < n; k++)
        if (times[k] - times[k - 1] < ROT_CURVE_MIN_SPACING)
            return ROT_ERANGE;

    rot_pose_curve *c = pc_alloc(opt->mode, n);
    if (!c)
        return ROT_ENOMEM;
    c->mode = opt->mode;
    c->kind = kind;
    c->extrapolate = opt->rotation.extrapolate;
    c->n = n;
    c->body_point = opt->body_point;
    c->has_body_point = c->mode == ROT_POSE_DECOUPLED &&
                        (opt->body_point.x != 0.0 || opt->body_point.y != 0.0 ||
                         opt->body_point.z != 0.0);
    memcpy(c->times, times, n * sizeof *times);
    c->seg_scale = n > 1 ? (double)(n - 1) / (times[n - 1] - times[0]) : 0.0;
    if (!isfinite(c->seg_scale))
        c->seg_scale = 0.0; /* the guess is only a hint: bucket 0 */
    if (n > 1) {
        /* bucket b starts at t_0 + b (t_{n-1} - t_0)/(n - 1) */
        size_t i = 0, nb = n - 1;
        double w = (times[n - 1] - times[0]) / (double)nb;
        for (size_t b = 0; b < nb; b++) {
            double tb = times[0] + (double)b * w;
            while (i < n - 2 && times[i + 1] <= tb)
                i++;
            c->bucket[b] = i;
        }
    }

    if (c->mode == ROT_POSE_SCREW) {
        for (size_t k = 0; k < n; k++) {
            c->keys[k].q = keys[k].q;
            (void)rot_i_quat_normalize(keys[k].q, &c->keys[k].q); /* checked above */
            c->keys[k].t = keys[k].t;
            if (k > 0 && rot_i_qdot(c->keys[k - 1].q, c->keys[k].q) < 0.0)
                c->keys[k].q = rot_i_qneg(c->keys[k].q);
        }
        for (size_t k = 0; k + 1 < n; k++) {
            rot_pose inv, d;
            rot_pose_inverse(&c->keys[k], &inv);
            rot_pose_compose(&inv, &c->keys[k + 1], &d);
            rot_status st = rot_se3_log(&d, &c->twist[k]);
            if (st != ROT_OK || !rot_i_isfinite_vec3(&c->twist[k].rho)) {
                rot_pose_curve_free(c);
                return st != ROT_OK ? st : ROT_EDOM;
            }
            c->angle[k] = rot_i_norm3(c->twist[k].phi);
            /* the rates phi/h and rho/h must be finite */
            double ih = 1.0 / (times[k + 1] - times[k]);
            rot_vec3 w = rot_i_scale(c->twist[k].phi, ih), v = rot_i_scale(c->twist[k].rho, ih);
            if (!rot_i_isfinite_vec3(&w) || !rot_i_isfinite_vec3(&v)) {
                rot_pose_curve_free(c);
                return ROT_ERANGE;
            }
        }
        *out = c;
        return ROT_OK;
    }

    /* DECOUPLED. Scratch: the key rotations for rot_curve, then the
     * translation solve; after them the n key positions. */
    c->rule = pc_rule(opt->translation, kind);
    /* the n key rotations (4 n doubles) or the cubic's scratch */
    size_t nwork = c->rule == ROT_I_CUBIC_LINEAR ? 4 * n : rot_i_cubic_scratch_doubles(n);
    double *scratch = malloc((nwork + 3 * n) * sizeof(double));
    if (!scratch) {
        rot_pose_curve_free(c);
        return ROT_ENOMEM;
    }
    rot_vec3 *pos = (rot_vec3 *)(void *)(scratch + nwork);
    rot_quat *q = (rot_quat *)(void *)scratch;
    for (size_t k = 0; k < n; k++)
        q[k] = keys[k].q;
    /* The rotation curve checks the rotation options, periodic closure of
     * the rotations, recursive growth ... */
    rot_status st = rot_curve_create_ex(kind, times, q, n, &opt->rotation, &c->rotation);
    if (st != ROT_OK) {
        free(scratch);
        rot_pose_curve_free(c);
        return st;
    }
    double pmax = 0.0;
    for (size_t k = 0; k < n; k++) {
        if (c->has_body_point) {
            pos[k] = rot_i_add(keys[k].t, pc_rotate_any(keys[k].q, c->body_point));
            if (!rot_i_isfinite_vec3(&pos[k])) {
                free(scratch);
                rot_pose_curve_free(c);
                return ROT_EDOM;
            }
        } else {
            pos[k] = keys[k].t;
        }
        c->seg[k].p = pos[k];
        if (periodic)
            pmax = fmax(pmax, rot_i_norm3(pos[k]));
    }
    if (periodic && rot_i_norm3(rot_i_sub(pos[n - 1], pos[0])) >
                        ROT_CURVE_PERIODIC_TOLERANCE * fmax(1.0, pmax)) {
        free(scratch);
        rot_pose_curve_free(c);
        return ROT_EDOM;
    }
    c->seg[n - 1].c[0] = c->seg[n - 1].c[1] = c->seg[n - 1].c[2] = rot_i_vec3(0.0, 0.0, 0.0);
    if (n > 1) {
        /* Clamped end velocities are those of the pose translation; the
         * body point moves at v + R(q) (omega x c) (omega in the body). */
        rot_vec3 ms = opt->velocity_start, me = opt->velocity_end;
        if (clamped && c->has_body_point) {
            ms = rot_i_add(ms, pc_rotate_any(keys[0].q, rot_i_cross(opt->rotation.omega_start,
                                                                    c->body_point)));
            me = rot_i_add(me, pc_rotate_any(keys[n - 1].q,
                                             rot_i_cross(opt->rotation.omega_end,
                                                         c->body_point)));
        }
        rot_i_cubic_build(c->rule, times, c->seg, n,
                          cubic_ends ? opt->rotation.end : ROT_CURVE_END_NATURAL,
                          opt->rotation.tangent, ms, me, scratch);
        /* positions and rates that overflow (huge steps over short spacings) */
        for (size_t k = 0; k + 1 < n; k++)
            for (int j = 0; j < 3; j++)
                if (!rot_i_isfinite_vec3(&c->seg[k].c[j])) {
                    free(scratch);
                    rot_pose_curve_free(c);
                    return ROT_ERANGE;
                }
    }
    free(scratch);
    *out = c;
    return ROT_OK;
}

/* ---- evaluation --------------------------------------------------------- */

/* Segment of t: the largest i <= n - 2 with t_i <= t (0 below t_0). From a
 * starting guess g (the previous segment in a sorted run, or where t would
 * fall if the knots were uniform), walk up to four steps either way, then
 * bisect what is left. */
static inline size_t pc_segment(const double *times, size_t n, double t, size_t g)
{
    size_t last = n - 2, lo, hi;
    if (g > last)
        g = last;
    if (t >= times[g]) {
        for (int k = 0; k < 4; k++) {
            if (g == last || t < times[g + 1])
                return g;
            g++;
        }
        lo = g; /* times[g] <= t */
        hi = last;
    } else {
        for (int k = 0; k < 4; k++) {
            if (g == 0)
                return 0;
            g--;
            if (t >= times[g])
                return g;
        }
        if (g == 0)
            return 0;
        lo = 0;
        hi = g - 1; /* t < times[g] */
    }
    while (lo < hi) {
        size_t mid = lo + (hi - lo + 1) / 2;
        if (t >= times[mid])
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

/* First guess of t's segment (t finite, n >= 2): the segment at the start
 * of t's bucket (off by at most the knots inside one bucket, and by one at
 * a bucket edge; pc_segment walks from there either way). */
static inline size_t pc_guess(const rot_pose_curve *c, double t)
{
    double g = (t - c->times[0]) * c->seg_scale;
    if (!(g > 0.0))
        return 0;
    size_t nb = c->n - 1;
    if (g >= (double)(nb - 1))
        return c->bucket[nb - 1];
    return c->bucket[(size_t)g];
}

/* Segment of a single t (n >= 2) from its bucket: four branch-free steps
 * forward cover every bucket holding up to four knots (the search of random
 * times is otherwise dominated by mispredicted branches); a guess past t
 * (at a bucket edge) or a crowded bucket falls back to pc_segment. */
static inline size_t pc_find(const rot_pose_curve *c, double t)
{
    const double *tk = c->times;
    size_t last = c->n - 2, g = pc_guess(c, t);
    if (t < tk[g])
        return pc_segment(tk, c->n, t, g);
    for (int k = 0; k < 4; k++)
        g += (size_t)((g < last) & (t >= tk[g + 1]));
    if (g < last && t >= tk[g + 1])
        return pc_segment(tk, c->n, t, g);
    return g;
}

/* ROT_OK if t may be evaluated, as rot_curve's rule: finite (else
 * ROT_EDOM); inside the domain under ERROR (else ROT_EDOM; a one-key curve
 * only at t_0); within ROT_CURVE_EXTEND_MAX end-segment lengths of the
 * domain under EXTEND (else ROT_ERANGE). */
static rot_status pc_time_ok(const rot_pose_curve *c, double t)
{
    if (!isfinite(t))
        return ROT_EDOM;
    double t0 = c->times[0], t1 = c->times[c->n - 1];
    if (t >= t0 && t <= t1)
        return ROT_OK;
    if (c->extrapolate == ROT_CURVE_EXTRAPOLATE_ERROR)
        return ROT_EDOM;
    if (c->extrapolate == ROT_CURVE_EXTRAPOLATE_EXTEND && c->n > 1) {
        double h = t < t0 ? c->times[1] - t0 : t1 - c->times[c->n - 2];
        double d = t < t0 ? t0 - t : t - t1;
        if (!(d <= ROT_CURVE_EXTEND_MAX * h))
            return ROT_ERANGE;
    }
    return ROT_OK;
}

/* Translation part of a DECOUPLED curve at t (segment i): the body point's
 * position and (dp not NULL) velocity. */
static inline void pc_position(const rot_pose_curve *c, double t, size_t i, rot_vec3 *p,
                               rot_vec3 *dp)
{
    size_t n = c->n;
    if (n == 1 || (c->extrapolate == ROT_CURVE_EXTRAPOLATE_CLAMP &&
                   (t < c->times[0] || t > c->times[n - 1]))) {
        *p = (n == 1 || t < c->times[0]) ? c->seg[0].p : c->seg[n - 1].p;
        if (dp)
            *dp = rot_i_vec3(0.0, 0.0, 0.0);
        return;
    }
    /* Horner in u = t - t_i (u < 0 or > h_i only under EXTEND). */
    const rot_vec3 *k = c->seg[i].c;
    double u = t - c->times[i];
    rot_vec3 pi = c->seg[i].p;
    if (i == n - 2 && t == c->times[n - 1])
        *p = c->seg[n - 1].p; /* the last key exactly */
    else
        *p = rot_i_vec3(pi.x + u * (k[0].x + u * (k[1].x + u * k[2].x)),
                        pi.y + u * (k[0].y + u * (k[1].y + u * k[2].y)),
                        pi.z + u * (k[0].z + u * (k[1].z + u * k[2].z)));
    if (dp)
        *dp = rot_i_vec3(k[0].x + u * (2.0 * k[1].x + 3.0 * u * k[2].x),
                     k[0].y + u * (2.0 * k[1].y + 3.0 * u * k[2].y),
                     k[0].z + u * (2.0 * k[1].z + 3.0 * u * k[2].z));
}

/* A SCREW curve at t (segment i). */
static void pc_screw(const rot_pose_curve *c, double t, size_t i, rot_pose *pose,
                     rot_vec3 *velocity, rot_vec3 *omega)
{
    size_t n = c->n;
    if (n == 1 || (c->extrapolate == ROT_CURVE_EXTRAPOLATE_CLAMP &&
                   (t < c->times[0] || t > c->times[n - 1]))) {
        *pose = (n == 1 || t < c->times[0]) ? c->keys[0] : c->keys[n - 1];
        *velocity = *omega = rot_i_vec3(0.0, 0.0, 0.0);
        return;
    }
    double h = c->times[i + 1] - c->times[i];
    double tau = (t - c->times[i]) / h;
    const rot_pose *k = &c->keys[i];
    const rot_twist *xi = &c->twist[i];
    if (t == c->times[i]) {
        *pose = *k;
    } else if (t == c->times[i + 1]) {
        *pose = c->keys[i + 1];
    } else {
        /* exp(tau xi) = (Exp(tau phi), V(tau phi) tau rho) with one sin and
         * one cos: theta = tau |phi| (signed under EXTEND), k = sin(theta/2)/
         * theta, Exp = (k tau phi, cos(theta/2)), V x = x + B phi' x x +
         * C phi' x (phi' x x), B = (1 - cos theta)/theta^2 = 2 k^2,
         * C = rot_so3_coef_c(theta) (series below 3, no cancellation). */
        double theta = tau * c->angle[i];
        double half = 0.5 * theta, sh = sin(half), ch = cos(half);
        double kk;
        if (fabs(half) < 1e-4) /* sin(x)/(2x): series error < x^6/10080 */
            kk = 0.5 * (1.0 - half * half / 6.0 * (1.0 - half * half / 20.0));
        else
            kk = sh / theta;
        double b = 2.0 * kk * kk, cc = rot_so3_coef_c(theta);
        rot_vec3 phi = rot_i_scale(xi->phi, tau), rho = rot_i_scale(xi->rho, tau);
        rot_vec3 pr = rot_i_cross(phi, rho);
        rot_vec3 vr = rot_i_add(rho, rot_i_add(rot_i_scale(pr, b),
                                               rot_i_scale(rot_i_cross(phi, pr), cc)));
        rot_quat e = rot_i_quat(phi.x * kk, phi.y * kk, phi.z * kk, ch);
        pose->q = rot_i_qmul(k->q, e);
        pose->t = rot_i_add(pc_rotate(k->q, vr), k->t);
    }
    /* dT/dt = T [xi]^ / h: omega = phi / h (body), dt/dt = R rho / h. */
    *omega = rot_i_scale(xi->phi, 1.0 / h);
    *velocity = rot_i_scale(pc_rotate(pose->q, xi->rho), 1.0 / h);
}

/* Combine rotation and body-point motion into the pose and its rates. */
static inline void pc_combine(const rot_pose_curve *c, rot_quat q, rot_vec3 w, rot_vec3 p,
                              rot_vec3 dp, rot_pose *pose, rot_vec3 *velocity)
{
    if (c->has_body_point) {
        pose->t = rot_i_sub(p, pc_rotate(q, c->body_point));
        if (velocity)
            *velocity = rot_i_sub(dp, pc_rotate(q, rot_i_cross(w, c->body_point)));
    } else {
        pose->t = p;
        if (velocity)
            *velocity = dp;
    }
    pose->q = q;
}

rot_status rot_pose_curve_eval(const rot_pose_curve *curve, double t, rot_pose *pose,
                               rot_vec3 *velocity, rot_vec3 *omega)
{
    if (!curve || !pose)
        return ROT_EINVAL;
    rot_status st = pc_time_ok(curve, t);
    if (st != ROT_OK)
        return st;
    size_t i = curve->n > 1 ? pc_find(curve, t) : 0;
    if (curve->mode == ROT_POSE_SCREW) {
        rot_pose r;
        rot_vec3 v, w;
        pc_screw(curve, t, i, &r, &v, &w);
        *pose = r;
        if (velocity)
            *velocity = v;
        if (omega)
            *omega = w;
        return ROT_OK;
    }
    rot_quat q;
    rot_vec3 w = {0.0, 0.0, 0.0};
    int need_w = omega || (velocity && curve->has_body_point);
    st = rot_curve_eval(curve->rotation, t, &q, need_w ? &w : NULL, NULL);
    if (st != ROT_OK)
        return st;
    rot_vec3 p, dp = {0.0, 0.0, 0.0};
    pc_position(curve, t, i, &p, velocity ? &dp : NULL);
    pc_combine(curve, q, w, p, dp, pose, velocity); /* nothing fails now */
    if (omega)
        *omega = w;
    return ROT_OK;
}

rot_status rot_pose_curve_eval_n(const rot_pose_curve *curve, const double *t, size_t n,
                                 rot_pose *pose, rot_vec3 *velocity, rot_vec3 *omega)
{
    if (n == 0)
        return ROT_OK;
    if (!curve || !t || !pose)
        return ROT_EINVAL;
    /* the largest element written per time is a rot_pose */
    if (!rot_i_size_ok(n, sizeof(rot_pose)))
        return ROT_EINVAL;
    /* All times first (nothing is written on error). Fast pass: every t in
     * [lo, hi], the widest interval pc_time_ok accepts (NaN fails the
     * comparisons); only if that fails, find the first bad one. */
    {
        double lo = -DBL_MAX, hi = DBL_MAX, t0 = curve->times[0],
               t1 = curve->times[curve->n - 1];
        if (curve->extrapolate == ROT_CURVE_EXTRAPOLATE_ERROR) {
            lo = t0;
            hi = t1;
        } else if (curve->extrapolate == ROT_CURVE_EXTRAPOLATE_EXTEND && curve->n > 1) {
            /* strictly inside the bound, so rounding never lets a refused t
             * through */
            lo = t0 - 0.5 * ROT_CURVE_EXTEND_MAX * (curve->times[1] - t0);
            hi = t1 + 0.5 * ROT_CURVE_EXTEND_MAX * (t1 - curve->times[curve->n - 2]);
        }
        int ok = 1;
        for (size_t k = 0; k < n; k++)
            ok &= (t[k] >= lo) & (t[k] <= hi);
        if (!ok)
            for (size_t k = 0; k < n; k++) {
                rot_status st = pc_time_ok(curve, t[k]);
                if (st != ROT_OK)
                    return st;
            }
    }
    size_t seg = 0;
    if (curve->mode == ROT_POSE_SCREW) {
        for (size_t k = 0; k < n; k++) {
            if (curve->n > 1)
                seg = pc_segment(curve->times, curve->n, t[k],
                                 k > 0 && t[k] >= t[k - 1] ? seg : pc_guess(curve, t[k]));
            rot_vec3 v, w;
            pc_screw(curve, t[k], seg, &pose[k], &v, &w);
            if (velocity)
                velocity[k] = v;
            if (omega)
                omega[k] = w;
        }
        return ROT_OK;
    }
    int need_w = omega || (velocity && curve->has_body_point);
    const double *tk = curve->times;
    const size_t nk = curve->n, last = nk > 1 ? nk - 2 : 0;
    const int clamp = curve->extrapolate == ROT_CURVE_EXTRAPOLATE_CLAMP || nk == 1;
    const int has_c = curve->has_body_point;
    const int linear = curve->rule == ROT_I_CUBIC_LINEAR; /* c2 = c3 = 0 */
    const rot_vec3 c = curve->body_point;
    const double t_first = tk[0], t_last = tk[nk - 1];
    rot_quat qb[PC_CHUNK];
    rot_vec3 wb[PC_CHUNK];
    for (size_t k0 = 0; k0 < n; k0 += PC_CHUNK) {
        size_t m = n - k0 < PC_CHUNK ? n - k0 : PC_CHUNK;
        rot_status st = rot_curve_eval_n(curve->rotation, t + k0, m, qb, need_w ? wb : NULL,
                                         NULL);
        if (st != ROT_OK)
            return st; /* not reached: the times were checked above with the
                          same rule as rot_curve_eval_n's */
        for (size_t j = 0; j < m; j++) {
            size_t k = k0 + j;
            double tt = t[k];
            rot_vec3 p, dp = {0.0, 0.0, 0.0};
            int inside = (tt >= t_first) & (tt <= t_last) & (nk > 1);
            if (!inside && clamp) {
                p = (nk == 1 || tt < t_first) ? curve->seg[0].p : curve->seg[nk - 1].p;
            } else {
                /* a sorted run merges with the knots (O(keys + samples) in
                 * all); a step back searches from the uniform guess */
                if (tt >= tk[seg])
                    while (seg < last && tt >= tk[seg + 1])
                        seg++;
                else
                    seg = pc_segment(tk, nk, tt, pc_guess(curve, tt));
                const rot_vec3 *co = curve->seg[seg].c;
                double u = tt - tk[seg];
                rot_vec3 pi = curve->seg[seg].p;
                if (seg == last && tt == t_last)
                    p = curve->seg[nk - 1].p;
                else if (linear)
                    p = rot_i_vec3(pi.x + u * co[0].x, pi.y + u * co[0].y, pi.z + u * co[0].z);
                else
                    p = rot_i_vec3(pi.x + u * (co[0].x + u * (co[1].x + u * co[2].x)),
                                   pi.y + u * (co[0].y + u * (co[1].y + u * co[2].y)),
                                   pi.z + u * (co[0].z + u * (co[1].z + u * co[2].z)));
                if (velocity && linear)
                    dp = co[0];
                else if (velocity)
                    dp = rot_i_vec3(co[0].x + u * (2.0 * co[1].x + 3.0 * u * co[2].x),
                                    co[0].y + u * (2.0 * co[1].y + 3.0 * u * co[2].y),
                                    co[0].z + u * (2.0 * co[1].z + 3.0 * u * co[2].z));
            }
            rot_quat q = qb[j];
            pose[k].q = q;
            if (has_c) {
                pose[k].t = rot_i_sub(p, pc_rotate(q, c));
                if (velocity)
                    velocity[k] = rot_i_sub(dp, pc_rotate(q, rot_i_cross(wb[j], c)));
            } else {
                pose[k].t = p;
                if (velocity)
                    velocity[k] = dp;
            }
            if (omega)
                omega[k] = wb[j];
        }
    }
    return ROT_OK;
}

rot_pose_mode rot_pose_curve_get_mode(const rot_pose_curve *curve)
{
    return curve ? curve->mode : ROT_POSE_DECOUPLED;
}

size_t rot_pose_curve_key_count(const rot_pose_curve *curve)
{
    return curve ? curve->n : 0;
}

void rot_pose_curve_domain(const rot_pose_curve *curve, double *t0, double *t1)
{
    if (!curve)
        return;
    if (t0)
        *t0 = curve->times[0];
    if (t1)
        *t1 = curve->times[curve->n - 1];
}
