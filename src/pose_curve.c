/*
 * pose_curve.c -- curves of rigid-body poses through key poses at given
 * times, in two modes:
 *
 *   DECOUPLED  the rotation is a rot_curve of the chosen kind, and the
 *              world position p = t + R c of a body point c (the centre of
 *              mass) follows its own piecewise cubic (cubic.h) by the
 *              translation rule of the options (by default the kind's:
 *              the table below). The pose is (q, p - R(q) c).
 *   SCREW      piecewise geodesic motion on SE(3): T_i exp(tau xi_i) with
 *              xi_i = log(T_i^-1 T_{i+1}) (SLERP kind only).
 *
 * Knots: a DECOUPLED curve uses its rotation curve's knots (knots.h: the
 * times are stored once, one time check and one segment search per
 * evaluation), and evaluates the rotation at the segment it found through
 * the kind's row (curve_kind.h); a SCREW curve keeps knots of its own.
 *
 * References: de Boor, "A Practical Guide to Splines" (1978/2001), ch. IV
 * (cubic interpolation through the knot slopes); Park and Ravani (1997) for
 * the rotation curves; Barfoot (2017) ch. 7 for the SE(3) exp/log.
 */
#include "curve_kind.h"

#include "cubic.h"
#include "options.h"
#include "so3_coefs.h"
#include "pose_curve_avx2.h"
#include "simd/dispatch.h"
#include "simd/quat4.h"
#include "simd/slerp_seg_setup.h"

/* Samples per run of the rotation's batch path in eval_n: the block of
 * rot_curve_eval_n (curve_kind.h), so the rotations are that function's bit
 * for bit; the run writes its rotations and rates into stack buffers of
 * this many (3.5 KiB). */
#define PC_CHUNK ROT_I_CURVE_RUN_BLOCK

/* 1 (the default): SLERP runs with the body point at the origin go under
 * AVX2 through the fused pass (pose_curve_avx2.c,
 * rot_i_pose_slerp_run_avx2: the same bits as the buffered path). With a
 * body point c the buffered path stays: the fused pass (which supports c,
 * and passes the tests with it) measured slower there (2.4x against 2.0x
 * of the rotation eval_n: two groups' R(q) in flight spill), while at the
 * origin it measured 1.46x against 1.66x. */
#ifndef PC_FUSED_SLERP
#define PC_FUSED_SLERP 1
#endif

struct rot_pose_curve {
    const rot_i_knots *k;  /* the knots: rotation->k (DECOUPLED) or own */
    rot_pose_mode mode;
    rot_curve_kind kind;
    rot_vec3 body_point;
    int has_body_point;    /* body_point != 0: the rotation enters t */
    /* DECOUPLED */
    rot_curve *rotation;
    rot_i_cubic_knot *seg; /* n records: the body point's key positions and
                              segment cubics (cubic.h), one record per
                              random evaluation */
    rot_i_cubic_rule rule; /* the translation rule */
    /* SCREW */
    rot_i_knots own;
    rot_pose *keys;        /* n, unit and sign-aligned */
    rot_twist *twist;      /* n - 1 */
    double *angle;         /* n - 1: |phi_i| of the twists */
};

/* ---- options --------------------------------------------------------------- */

static const rot_pose_curve_options pc_defaults = ROT_POSE_CURVE_OPTIONS_INIT;
/* sizes[v]: bytes of rot_pose_curve_options at version v (sizes[0] unused).
 * Version 1 embedded a version-1 rot_curve_options (its first
 * offsetof(rot_curve_options, periodic_tolerance) bytes, padded), so the
 * fields after `rotation` sat elsewhere: pc_options_read converts it. */
typedef struct pc_rotation_v1 {
    unsigned int version;
    rot_curve_end end;
    rot_vec3 omega_start, omega_end;
    rot_curve_tangent tangent;
    rot_curve_extrapolate extrapolate;
} pc_rotation_v1;
typedef struct pc_options_v1 {
    unsigned int version;
    rot_pose_mode mode;
    rot_pose_translation translation;
    rot_vec3 body_point;
    pc_rotation_v1 rotation;
    rot_vec3 velocity_start, velocity_end;
} pc_options_v1;
_Static_assert(sizeof(pc_rotation_v1) == offsetof(rot_curve_options, periodic_tolerance),
               "the version-1 rotation options are the prefix of today's");
static const size_t pc_options_sizes[] = {0, sizeof(pc_options_v1),
                                          sizeof(rot_pose_curve_options)};
_Static_assert(sizeof pc_options_sizes / sizeof pc_options_sizes[0] ==
                   ROT_POSE_CURVE_OPTIONS_VERSION + 1,
               "one size per options version");
static const rot_i_options_layout pc_options_layout = {&pc_defaults, pc_options_sizes,
                                                       ROT_POSE_CURVE_OPTIONS_VERSION};
_Static_assert(ROT_CURVE_OPTIONS_VERSION == 2 && ROT_POSE_CURVE_OPTIONS_VERSION == 2,
               "rot_curve_options grew again: bump ROT_POSE_CURVE_OPTIONS_VERSION and "
               "convert the older pose options field by field in pc_options_read");

/* The caller's pose options in today's layout (defaults for what its version
 * lacks). The embedded rotation options are read by their own version
 * through curve.c's layout (rot_curve_options_init semantics): a version-1
 * pose struct carries version-1 rotation options; a version-2 one any
 * rotation version (version 0 there stays 0 and is refused later). */
static rot_status pc_options_read(const rot_pose_curve_options *opt,
                                  rot_pose_curve_options *o)
{
    *o = pc_defaults;
    if (!opt)
        return ROT_OK;
    unsigned int version;
    rot_status st = rot_i_options_version(opt, ROT_POSE_CURVE_OPTIONS_VERSION, &version);
    if (st != ROT_OK)
        return st;
    rot_curve_options rot_in;
    if (version == 1) {
        pc_options_v1 v1;
        memcpy(&v1, opt, sizeof v1);
        o->mode = v1.mode;
        o->translation = v1.translation;
        o->body_point = v1.body_point;
        o->velocity_start = v1.velocity_start;
        o->velocity_end = v1.velocity_end;
        memset(&rot_in, 0, sizeof rot_in);
        memcpy(&rot_in, &v1.rotation, sizeof v1.rotation);
    } else {
        *o = *opt;
        rot_in = opt->rotation;
    }
    o->version = ROT_POSE_CURVE_OPTIONS_VERSION;
    if (rot_in.version == 0 || rot_in.version > ROT_CURVE_OPTIONS_VERSION) {
        o->rotation = rot_in; /* refused by the validator */
        return ROT_OK;
    }
    return rot_i_curve_options_copy(&rot_in, &o->rotation);
}

rot_status rot_pose_curve_options_init(rot_pose_curve_options *opt, unsigned int version)
{
    if (opt && version == 1) { /* the version-1 layout (see pc_options_v1) */
        pc_options_v1 v1;
        memset(&v1, 0, sizeof v1);
        v1.version = 1;
        v1.mode = pc_defaults.mode;
        v1.translation = pc_defaults.translation;
        v1.body_point = pc_defaults.body_point;
        memcpy(&v1.rotation, &pc_defaults.rotation, sizeof v1.rotation);
        v1.rotation.version = 1;
        v1.velocity_start = pc_defaults.velocity_start;
        v1.velocity_end = pc_defaults.velocity_end;
        memcpy(opt, &v1, sizeof v1);
        return ROT_OK;
    }
    return rot_i_options_init(opt, version, &pc_options_layout);
}

static int pc_mode_valid(rot_pose_mode m)
{
    switch (m) {
    case ROT_POSE_DECOUPLED:
    case ROT_POSE_SCREW:
        return 1;
    }
    return 0;
}

static int pc_translation_valid(rot_pose_translation tr)
{
    switch (tr) {
    case ROT_POSE_TRANSLATION_AUTO:
    case ROT_POSE_TRANSLATION_LINEAR:
    case ROT_POSE_TRANSLATION_HERMITE:
    case ROT_POSE_TRANSLATION_SPLINE:
        return 1;
    }
    return 0;
}

/* The options (the embedded rotation options through curve.c's validator:
 * the pose curve reads them before the rotation curve is built):
 * ROT_ENOTINIT for embedded rotation options of version 0, ROT_EINVAL for
 * a newer version or a bad enum value. */
static rot_status pc_options_check(const rot_pose_curve_options *o)
{
    rot_status st = rot_i_curve_options_check(&o->rotation);
    if (st != ROT_OK)
        return st;
    if (!pc_mode_valid(o->mode) || !pc_translation_valid(o->translation))
        return ROT_EINVAL;
    return ROT_OK;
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

/* The cubic rule of a translation option for a kind's row: AUTO stands
 * for the row's pose_translation (curve_kind.h). Whether the rotation
 * options' end condition shapes the translation is the row's uses_end
 * (else natural ends, no periodic closure or clamped velocities). */
static rot_i_cubic_rule pc_rule(rot_pose_translation tr, const rot_i_curve_kind *row)
{
    if (tr == ROT_POSE_TRANSLATION_AUTO) {
        /* the STEP kind: the position steps with the rotation (an
         * explicitly chosen rule is honoured as asked) */
        if (row->pose_translation == ROT_I_POSE_TRANSLATION_STEP)
            return ROT_I_CUBIC_STEP;
        tr = row->pose_translation;
    }
    switch (tr) {
    case ROT_POSE_TRANSLATION_LINEAR:
        return ROT_I_CUBIC_LINEAR;
    case ROT_POSE_TRANSLATION_HERMITE:
        return ROT_I_CUBIC_HERMITE;
    case ROT_POSE_TRANSLATION_AUTO: /* not reached: no row names AUTO */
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

/* One allocation holds the header and every array (all made of doubles or
 * size_t, so the header size rounded to 8 keeps them aligned; the caller
 * checked that 16 doubles per key fit in size_t). A SCREW curve's knots
 * are set up here. */
static rot_pose_curve *pc_alloc(rot_pose_mode mode, size_t n, const double *times,
                                rot_curve_extrapolate extrapolate)
{
    size_t head = (sizeof(rot_pose_curve) + 7) / 8 * 8, segs = n - 1, bytes = head;
    if (mode == ROT_POSE_SCREW)
        bytes += rot_i_knots_bytes(n) + n * sizeof(rot_pose) +
                 segs * (sizeof(rot_twist) + sizeof(double));
    else
        bytes += n * sizeof(rot_i_cubic_knot);
    unsigned char *m = malloc(bytes);
    if (!m)
        return NULL;
    rot_pose_curve *c = (rot_pose_curve *)(void *)m;
    memset(c, 0, sizeof *c); /* the arrays are all written by create */
    unsigned char *q = m + head;
    if (mode == ROT_POSE_SCREW) {
        c->k = &c->own;
        rot_i_knots_init(&c->own, times, n, extrapolate, q);
        q += rot_i_knots_bytes(n);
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

static rot_status pc_fail(rot_pose_curve *c, double *scratch, rot_status st)
{
    free(scratch);
    rot_pose_curve_free(c);
    return st;
}

static rot_status pc_build_screw(rot_pose_curve *c, const double *times, const rot_pose *keys,
                                 size_t n)
{
    for (size_t k = 0; k < n; k++) {
        c->keys[k].q = keys[k].q;
        (void)rot_i_quat_normalize(keys[k].q, &c->keys[k].q); /* checked */
        c->keys[k].t = keys[k].t;
        if (k > 0 && rot_i_qdot(c->keys[k - 1].q, c->keys[k].q) < 0.0)
            c->keys[k].q = rot_i_qneg(c->keys[k].q);
    }
    for (size_t k = 0; k + 1 < n; k++) {
        rot_pose inv, d;
        rot_pose_inverse(&c->keys[k], &inv);
        rot_pose_compose(&inv, &c->keys[k + 1], &d);
        rot_status st = rot_se3_log(&d, &c->twist[k]);
        if (st != ROT_OK || !rot_i_isfinite_vec3(&c->twist[k].rho))
            return st != ROT_OK ? st : ROT_EDOM;
        c->angle[k] = rot_i_norm3(c->twist[k].phi);
        /* the rates phi/h and rho/h must be finite */
        double ih = 1.0 / (times[k + 1] - times[k]);
        rot_vec3 w = rot_i_scale(c->twist[k].phi, ih), v = rot_i_scale(c->twist[k].rho, ih);
        if (!rot_i_isfinite_vec3(&w) || !rot_i_isfinite_vec3(&v))
            return ROT_ERANGE;
    }
    return ROT_OK;
}

rot_status rot_pose_curve_create_ex(rot_curve_kind kind, const double *times,
                                    const rot_pose *keys, size_t n,
                                    const rot_pose_curve_options *opt, rot_pose_curve **out)
{
    if (!times || !keys || !out || n == 0)
        return ROT_EINVAL;
    const rot_i_curve_kind *row = rot_i_curve_kind_row(kind);
    /* a kind built from per-key data beyond the keys (GLTF_CUBICSPLINE's
     * tangents, HERMITE's rates) cannot be made from poses */
    if (!row || row->key_doubles > 0)
        return ROT_EINVAL;
    rot_pose_curve_options o;
    rot_status st = pc_options_read(opt, &o);
    if (st != ROT_OK)
        return st;
    /* the embedded rotation options too: version 0 (a struct set up by
     * hand) is ROT_ENOTINIT */
    st = pc_options_check(&o);
    if (st != ROT_OK)
        return st;
    if (o.mode == ROT_POSE_SCREW && kind != ROT_CURVE_SLERP)
        return ROT_EINVAL;
    int cubic_ends = o.mode == ROT_POSE_DECOUPLED && row->uses_end;
    int periodic = cubic_ends && o.rotation.end == ROT_CURVE_END_PERIODIC;
    int clamped = cubic_ends && o.rotation.end == ROT_CURVE_END_CLAMPED;
    if (periodic && n < 3)
        return ROT_EINVAL;
    /* the largest per-key footprint: scratch of 15 doubles, arrays of 12 */
    if (!rot_i_size_ok(n, 16 * sizeof(double)))
        return ROT_EINVAL;
    /* times: ROT_EDOM now, ROT_ERANGE (spacing) after the other ROT_EDOM
     * checks */
    rot_status tst = rot_i_knots_check(times, n);
    if (tst == ROT_EDOM)
        return tst;
    for (size_t k = 0; k < n; k++) {
        /* rot_i_quat_normalize succeeds exactly for finite non-zero q */
        const rot_quat *q = &keys[k].q;
        if (!rot_i_isfinite_vec3(&keys[k].t) || !rot_i_isfinite_quat(q) ||
            (q->x == 0.0 && q->y == 0.0 && q->z == 0.0 && q->w == 0.0))
            return ROT_EDOM;
    }
    if (!rot_i_isfinite_vec3(&o.body_point) ||
        (clamped && (!rot_i_isfinite_vec3(&o.velocity_start) ||
                     !rot_i_isfinite_vec3(&o.velocity_end))))
        return ROT_EDOM;
    if (tst != ROT_OK)
        return tst;

    rot_pose_curve *c = pc_alloc(o.mode, n, times, o.rotation.extrapolate);
    if (!c)
        return ROT_ENOMEM;
    c->mode = o.mode;
    c->kind = kind;
    c->body_point = o.body_point;
    c->has_body_point = c->mode == ROT_POSE_DECOUPLED &&
                        (o.body_point.x != 0.0 || o.body_point.y != 0.0 ||
                         o.body_point.z != 0.0);
    if (c->mode == ROT_POSE_SCREW) {
        st = pc_build_screw(c, times, keys, n);
        if (st != ROT_OK)
            return pc_fail(c, NULL, st);
        *out = c;
        return ROT_OK;
    }

    /* DECOUPLED. Scratch: the key rotations for rot_curve, then the
     * translation solve; after them the n key positions. */
    c->rule = pc_rule(o.translation, row);
    size_t nwork = (c->rule == ROT_I_CUBIC_LINEAR || c->rule == ROT_I_CUBIC_STEP)
                       ? 4 * n
                       : rot_i_cubic_scratch_doubles(n);
    double *scratch = malloc((nwork + 3 * n) * sizeof(double));
    if (!scratch)
        return pc_fail(c, NULL, ROT_ENOMEM);
    rot_vec3 *pos = (rot_vec3 *)(void *)(scratch + nwork);
    rot_quat *q = (rot_quat *)(void *)scratch;
    for (size_t k = 0; k < n; k++)
        q[k] = keys[k].q;
    /* The rotation curve checks the rotation options, periodic closure of
     * the rotations, recursive growth ...; its knots are the pose curve's. */
    st = rot_curve_create_ex(kind, times, q, n, &o.rotation, &c->rotation);
    if (st != ROT_OK)
        return pc_fail(c, scratch, st);
    c->k = &c->rotation->k;
    double pmax = 0.0;
    for (size_t k = 0; k < n; k++) {
        if (c->has_body_point) {
            pos[k] = rot_i_add(keys[k].t, rot_i_rotate(keys[k].q, c->body_point));
            if (!rot_i_isfinite_vec3(&pos[k]))
                return pc_fail(c, scratch, ROT_EDOM);
        } else {
            pos[k] = keys[k].t;
        }
        c->seg[k].p = pos[k];
        if (periodic)
            pmax = fmax(pmax, rot_i_norm3(pos[k]));
    }
    if (periodic && rot_i_norm3(rot_i_sub(pos[n - 1], pos[0])) >
                        o.rotation.periodic_tolerance * fmax(1.0, pmax))
        return pc_fail(c, scratch, ROT_EDOM);
    /* Clamped end velocities are those of the pose translation; the body
     * point moves at v + R(q) (omega x c) (omega in the body). */
    rot_vec3 ms = o.velocity_start, me = o.velocity_end;
    if (clamped && c->has_body_point) {
        ms = rot_i_add(ms, rot_i_rotate(keys[0].q,
                                        rot_i_cross(o.rotation.omega_start, c->body_point)));
        me = rot_i_add(me, rot_i_rotate(keys[n - 1].q,
                                        rot_i_cross(o.rotation.omega_end, c->body_point)));
    }
    rot_curve_options ro = o.rotation; /* the translation's rule and ends */
    if (!cubic_ends)
        ro.end = ROT_CURVE_END_NATURAL;
    rot_i_cubic_build(c->rule, times, c->seg, n, &ro, ms, me, scratch);
    /* positions and rates that overflow (huge steps over short spacings) */
    for (size_t k = 0; k + 1 < n; k++)
        for (int j = 0; j < 3; j++)
            if (!rot_i_isfinite_vec3(&c->seg[k].c[j]))
                return pc_fail(c, scratch, ROT_ERANGE);
    free(scratch);
    *out = c;
    return ROT_OK;
}

/* ---- evaluation --------------------------------------------------------- */

/* The body point's position on segment seg at t (inside the segment, or
 * beyond an end under EXTEND), and (dp not NULL) its velocity: the last key
 * exactly at t_{n-1}. */
static inline rot_vec3 pc_position(const rot_pose_curve *c, size_t seg, double t, rot_vec3 *dp)
{
    const rot_i_knots *k = c->k;
    const rot_i_cubic_knot *s = &c->seg[seg];
    double u = t - k->t[seg];
    if (c->rule == ROT_I_CUBIC_STEP) {
        /* the STEP row's switch (curve_step.c): the next key only at the
         * end of the last segment, with the same tau */
        if (dp)
            *dp = rot_i_vec3(0.0, 0.0, 0.0);
        int next = seg + 2 == k->n && u / (k->t[seg + 1] - k->t[seg]) >= 1.0;
        return next ? c->seg[seg + 1].p : s->p;
    }
    int linear = c->rule == ROT_I_CUBIC_LINEAR;
    if (dp)
        *dp = linear ? s->c[0] : rot_i_cubic_velocity(s, u);
    if (seg + 2 == k->n && t == k->t[seg + 1])
        return c->seg[seg + 1].p;
    return linear ? rot_i_cubic_value_linear(s, u) : rot_i_cubic_value(s, u);
}

/* The pose from rotation q (rate w) and body-point motion p (rate dp). */
static inline void pc_combine(const rot_pose_curve *c, rot_quat q, rot_vec3 w, rot_vec3 p,
                              rot_vec3 dp, rot_pose *pose, rot_vec3 *velocity)
{
    if (c->has_body_point) {
        /* R(q) (rot_i_rotate's matrix, formed once for both products; q is
         * unit to rounding, inside the safe range) */
        if (!rot_i_sq_safe(rot_i_qdot(q, q))) {
            pose->t = rot_i_sub(p, rot_i_rotate(q, c->body_point));
            if (velocity)
                *velocity = rot_i_sub(dp, rot_i_rotate(q, rot_i_cross(w, c->body_point)));
        } else {
            rot_mat3 r = rot_i_mat3_from_quat_unit(q);
            pose->t = rot_i_sub(p, rot_i_mat3_apply(&r, c->body_point));
            if (velocity)
                *velocity = rot_i_sub(dp, rot_i_mat3_apply(&r, rot_i_cross(w, c->body_point)));
        }
    } else {
        pose->t = p;
        if (velocity)
            *velocity = dp;
    }
    pose->q = q;
}

/* A DECOUPLED curve at t, located at pos (the one search): the rotation
 * through its kind's row at the known segment. */
static inline void pc_decoupled(const rot_pose_curve *c, const rot_i_knot_pos *pos, double t,
                                rot_pose *pose, rot_vec3 *velocity, rot_vec3 *omega)
{
    const rot_curve *r = c->rotation;
    rot_vec3 zero = {0.0, 0.0, 0.0}, w = zero, dp = zero, p;
    rot_quat q;
    if (pos->clamped) {
        /* held end key (CLAMP outside, or one key): zero rates */
        q = r->q[pos->key];
        p = c->seg[pos->key].p;
    } else {
        int need_w = omega || (velocity && c->has_body_point);
        r->ops->eval(r, pos->seg, pos->tau, pos->h, &q, need_w ? &w : NULL, NULL);
        p = pc_position(c, pos->seg, t, velocity ? &dp : NULL);
    }
    pc_combine(c, q, w, p, dp, pose, velocity);
    if (omega)
        *omega = w;
}

/* A SCREW curve at t, located at pos. */
static void pc_screw(const rot_pose_curve *c, const rot_i_knot_pos *pos, double t,
                     rot_pose *pose, rot_vec3 *velocity, rot_vec3 *omega)
{
    if (pos->clamped) {
        *pose = c->keys[pos->key];
        *velocity = *omega = rot_i_vec3(0.0, 0.0, 0.0);
        return;
    }
    size_t i = pos->seg;
    double h = pos->h, tau = pos->tau;
    const rot_pose *k = &c->keys[i];
    const rot_twist *xi = &c->twist[i];
    if (t == c->k->t[i]) {
        *pose = *k;
    } else if (t == c->k->t[i + 1]) {
        *pose = c->keys[i + 1];
    } else {
        /* exp(tau xi) = (Exp(tau phi), V(tau phi) tau rho) (Barfoot 2017,
         * ch. 7) with theta = tau |phi| (signed under EXTEND), k =
         * sin(theta/2)/theta = sinc(theta/2)/2 (numerics.h), Exp = (k tau
         * phi, cos(theta/2)), V x = x + B phi' x x + C phi' x (phi' x x),
         * B = (1 - cos theta)/theta^2 and C = (theta - sin theta)/theta^3:
         * beta and gamma of the one coefficient family (so3_coefs.h) from
         * the same half-angle pair (B = sh^2/2 = 2 k^2; C a series below 3,
         * no cancellation). */
        double theta = fabs(tau * c->angle[i]);
        rot_vec3 phi = rot_i_scale(xi->phi, tau), rho = rot_i_scale(xi->rho, tau);
        double sh, ch;
        rot_i_half_sinc_cos(phi, &sh, &ch);
        double kk = 0.5 * sh;
        rot_i_so3_coefs co = rot_i_so3_coefs_half(theta, sh, ch, ROT_I_SO3_GAMMA);
        double b = co.beta, cc = co.gamma;
        rot_vec3 pr = rot_i_cross(phi, rho);
        rot_vec3 vr = rot_i_add(rho, rot_i_add(rot_i_scale(pr, b),
                                               rot_i_scale(rot_i_cross(phi, pr), cc)));
        rot_quat e = rot_i_quat(phi.x * kk, phi.y * kk, phi.z * kk, ch);
        pose->q = rot_i_qmul(k->q, e);
        pose->t = rot_i_add(rot_i_rotate(k->q, vr), k->t);
    }
    /* dT/dt = T [xi]^ / h: omega = phi / h (body), dt/dt = R rho / h. */
    *omega = rot_i_scale(xi->phi, 1.0 / h);
    *velocity = rot_i_scale(rot_i_rotate(pose->q, xi->rho), 1.0 / h);
}

rot_status rot_pose_curve_eval(const rot_pose_curve *curve, double t, rot_pose *pose,
                               rot_vec3 *velocity, rot_vec3 *omega)
{
    if (!curve || !pose)
        return ROT_EINVAL;
    rot_i_knot_pos pos;
    rot_status st = rot_i_knots_locate(curve->k, t, &pos);
    if (st != ROT_OK)
        return st;
    rot_pose r;
    rot_vec3 v, w;
    if (curve->mode == ROT_POSE_SCREW)
        pc_screw(curve, &pos, pos.t, &r, &v, &w);
    else
        pc_decoupled(curve, &pos, pos.t, &r, velocity ? &v : NULL, omega ? &w : NULL);
    *pose = r;
    if (velocity)
        *velocity = v;
    if (omega)
        *omega = w;
    return ROT_OK;
}

/* ---- R(q) c for two samples in lanes ------------------------------------- */

/* Two quaternions' rotation matrices and their products with two vectors,
 * one lane per sample (simd/quat4.h's pair API: each lane one IEEE
 * operation in the order written, no fused multiply-add): the operations
 * of rot_i_mat3_from_quat_unit and rot_i_mat3_apply (numerics.h) in their
 * order, so each lane has the bits of rot_i_rotate's matrix path. */
typedef struct pc_mat2 {
    rot_i_d2 m[3][3];
} pc_mat2;

typedef struct pc_vec2 {
    rot_i_d2 x, y, z;
} pc_vec2;

/* The matrices of qa, qb, and whether both squared norms are in the safe
 * range (rot_i_sq_safe of rot_i_qdot, whose sum n2 is: the same order). */
static inline int pc_mat2_from_quats(rot_quat qa, rot_quat qb, pc_mat2 *r)
{
    rot_i_d2 x, y, z, w;
    rot_i_q4_transpose2(rot_i_q4_load(&qa), rot_i_q4_load(&qb), &x, &y, &z, &w);
    rot_i_d2 xx = rot_i_d2_mul(x, x), yy = rot_i_d2_mul(y, y), zz = rot_i_d2_mul(z, z),
             ww = rot_i_d2_mul(w, w);
    rot_i_d2 n2 = rot_i_d2_add(rot_i_d2_add(rot_i_d2_add(xx, yy), zz), ww);
    rot_i_m2 safe = rot_i_m2_and(rot_i_d2_gt(n2, rot_i_d2_splat(ROT_SAFE_SQ_MIN)),
                                 rot_i_d2_lt(n2, rot_i_d2_splat(ROT_SAFE_SQ_MAX)));
    if (!rot_i_m2_all(safe))
        return 0;
    rot_i_d2 inv = rot_i_d2_div(rot_i_d2_splat(1.0), n2),
             s = rot_i_d2_mul(rot_i_d2_splat(2.0), inv);
    rot_i_d2 xy = rot_i_d2_mul(x, y), xz = rot_i_d2_mul(x, z), yz = rot_i_d2_mul(y, z);
    rot_i_d2 wx = rot_i_d2_mul(w, x), wy = rot_i_d2_mul(w, y), wz = rot_i_d2_mul(w, z);
    r->m[0][0] = rot_i_d2_mul(rot_i_d2_sub(rot_i_d2_sub(rot_i_d2_add(ww, xx), yy), zz), inv);
    r->m[1][1] = rot_i_d2_mul(rot_i_d2_sub(rot_i_d2_add(rot_i_d2_sub(ww, xx), yy), zz), inv);
    r->m[2][2] = rot_i_d2_mul(rot_i_d2_add(rot_i_d2_sub(rot_i_d2_sub(ww, xx), yy), zz), inv);
    r->m[0][1] = rot_i_d2_mul(s, rot_i_d2_sub(xy, wz));
    r->m[0][2] = rot_i_d2_mul(s, rot_i_d2_add(xz, wy));
    r->m[1][0] = rot_i_d2_mul(s, rot_i_d2_add(xy, wz));
    r->m[1][2] = rot_i_d2_mul(s, rot_i_d2_sub(yz, wx));
    r->m[2][0] = rot_i_d2_mul(s, rot_i_d2_sub(xz, wy));
    r->m[2][1] = rot_i_d2_mul(s, rot_i_d2_add(yz, wx));
    return 1;
}

static inline pc_vec2 pc_mat2_apply(const pc_mat2 *a, pc_vec2 v)
{
    pc_vec2 r;
    r.x = rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(a->m[0][0], v.x), rot_i_d2_mul(a->m[0][1], v.y)),
                       rot_i_d2_mul(a->m[0][2], v.z));
    r.y = rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(a->m[1][0], v.x), rot_i_d2_mul(a->m[1][1], v.y)),
                       rot_i_d2_mul(a->m[1][2], v.z));
    r.z = rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(a->m[2][0], v.x), rot_i_d2_mul(a->m[2][1], v.y)),
                       rot_i_d2_mul(a->m[2][2], v.z));
    return r;
}

static inline pc_vec2 pc_vec2_splat(rot_vec3 v)
{
    pc_vec2 r = {rot_i_d2_splat(v.x), rot_i_d2_splat(v.y), rot_i_d2_splat(v.z)};
    return r;
}

static inline pc_vec2 pc_vec2_set(rot_vec3 a, rot_vec3 b)
{
    pc_vec2 r = {rot_i_d2_set(a.x, b.x), rot_i_d2_set(a.y, b.y), rot_i_d2_set(a.z, b.z)};
    return r;
}

static inline pc_vec2 pc_vec2_sub(pc_vec2 a, pc_vec2 b)
{
    pc_vec2 r = {rot_i_d2_sub(a.x, b.x), rot_i_d2_sub(a.y, b.y), rot_i_d2_sub(a.z, b.z)};
    return r;
}

/* rot_i_cross's operations, per lane */
static inline pc_vec2 pc_vec2_cross(pc_vec2 a, pc_vec2 b)
{
    pc_vec2 r = {rot_i_d2_sub(rot_i_d2_mul(a.y, b.z), rot_i_d2_mul(a.z, b.y)),
                 rot_i_d2_sub(rot_i_d2_mul(a.z, b.x), rot_i_d2_mul(a.x, b.z)),
                 rot_i_d2_sub(rot_i_d2_mul(a.x, b.y), rot_i_d2_mul(a.y, b.x))};
    return r;
}

/* The cubic's value (rot_i_cubic_value / _linear's operations) at the
 * lanes' u. */
static inline pc_vec2 pc_vec2_cubic(const rot_i_cubic_knot *k, rot_i_d2 u, int linear)
{
    const rot_vec3 *c = k->c;
    pc_vec2 r;
    if (linear) {
        r.x = rot_i_d2_add(rot_i_d2_splat(k->p.x), rot_i_d2_mul(u, rot_i_d2_splat(c[0].x)));
        r.y = rot_i_d2_add(rot_i_d2_splat(k->p.y), rot_i_d2_mul(u, rot_i_d2_splat(c[0].y)));
        r.z = rot_i_d2_add(rot_i_d2_splat(k->p.z), rot_i_d2_mul(u, rot_i_d2_splat(c[0].z)));
        return r;
    }
#define PC_HORNER(f)                                                                         \
    rot_i_d2_add(rot_i_d2_splat(k->p.f),                                                    \
                 rot_i_d2_mul(u, rot_i_d2_add(rot_i_d2_splat(c[0].f),                       \
                                              rot_i_d2_mul(u, rot_i_d2_add(                 \
                                                                  rot_i_d2_splat(c[1].f),   \
                                                                  rot_i_d2_mul(             \
                                                                      u, rot_i_d2_splat(    \
                                                                             c[2].f)))))))
    r.x = PC_HORNER(x);
    r.y = PC_HORNER(y);
    r.z = PC_HORNER(z);
#undef PC_HORNER
    return r;
}

/* rot_i_cubic_velocity's operations at the lanes' u. */
static inline pc_vec2 pc_vec2_cubic_velocity(const rot_i_cubic_knot *k, rot_i_d2 u)
{
    const rot_vec3 *c = k->c;
    pc_vec2 r;
#define PC_VEL(f)                                                                            \
    rot_i_d2_add(rot_i_d2_splat(c[0].f),                                                     \
                 rot_i_d2_mul(u, rot_i_d2_add(rot_i_d2_splat(2.0 * c[1].f),                  \
                                              rot_i_d2_mul(u, rot_i_d2_splat(3.0 * c[2].f)))))
    r.x = PC_VEL(x);
    r.y = PC_VEL(y);
    r.z = PC_VEL(z);
#undef PC_VEL
    return r;
}

static inline void pc_vec2_store(pc_vec2 v, rot_vec3 *a, rot_vec3 *b)
{
    a->x = rot_i_d2_lane0(v.x);
    a->y = rot_i_d2_lane0(v.y);
    a->z = rot_i_d2_lane0(v.z);
    b->x = rot_i_d2_lane1(v.x);
    b->y = rot_i_d2_lane1(v.y);
    b->z = rot_i_d2_lane1(v.z);
}

/* One sample of a run by the per-sample path (pc_position, pc_combine). */
static inline void pc_run_one(const rot_pose_curve *curve, size_t seg, double t, rot_quat q,
                              rot_vec3 w, rot_pose *pose, rot_vec3 *velocity, rot_vec3 *omega)
{
    rot_vec3 dp = {0.0, 0.0, 0.0};
    rot_vec3 p = pc_position(curve, seg, t, velocity ? &dp : NULL);
    pc_combine(curve, q, w, p, dp, pose, velocity);
    if (omega)
        *omega = w;
}

/* The common case of a run in one tight pass: a cubic (or linear) position
 * away from the last knot (whose exact key pc_position returns), the
 * segment's record and t_i read once, the position (and velocity) by the
 * cubic.h Horner forms, with a body point R(q) c and R(q) (omega x c): the
 * operations of pc_position and pc_combine, so the same bits as the
 * per-sample path. Under AVX2 the whole run four samples at a time
 * (pose_curve_avx2.c, with or without a body point), else two at a time
 * in the pair lanes with a body point, one at a time without. wb: the
 * rates (the caller's omega when asked), needed with velocity and a body
 * point. */
static void pc_run_tight(const rot_pose_curve *curve, size_t seg, const double *t, size_t e,
                         const rot_quat *qb, const rot_vec3 *wb, rot_pose *pose,
                         rot_vec3 *velocity, rot_vec3 *omega)
{
    const rot_i_cubic_knot *sk = &curve->seg[seg];
    const double ti = curve->k->t[seg];
    const int linear = curve->rule == ROT_I_CUBIC_LINEAR;
    size_t j = 0;
#if ROT_I_BUILD_AVX2
    if (rot_i_isa() == ROT_I_ISA_AVX2) { /* four at a time, the same bits */
        j = rot_i_pose_run_avx2(sk, ti, linear, curve->has_body_point, curve->body_point, t,
                                qb, wb, e, pose, velocity);
        if (j == e)
            return;
    }
#endif
    if (!curve->has_body_point) {
        if (!velocity) {
            for (; j < e; j++) {
                double u = t[j] - ti;
                pose[j].q = qb[j];
                pose[j].t = linear ? rot_i_cubic_value_linear(sk, u) : rot_i_cubic_value(sk, u);
            }
        } else {
            for (; j < e; j++) {
                double u = t[j] - ti;
                pose[j].q = qb[j];
                pose[j].t = linear ? rot_i_cubic_value_linear(sk, u) : rot_i_cubic_value(sk, u);
                velocity[j] = linear ? sk->c[0] : rot_i_cubic_velocity(sk, u);
            }
        }
        return;
    }
    const pc_vec2 bp = pc_vec2_splat(curve->body_point);
    const pc_vec2 c0 = pc_vec2_splat(sk->c[0]);
    for (; j + 1 < e; j += 2) {
        pc_mat2 r;
        if (!pc_mat2_from_quats(qb[j], qb[j + 1], &r)) { /* not reached for unit q */
            for (size_t i = j; i < j + 2; i++)
                pc_run_one(curve, seg, t[i], qb[i], wb ? wb[i] : rot_i_vec3(0.0, 0.0, 0.0),
                           &pose[i], velocity ? &velocity[i] : NULL, omega ? &omega[i] : NULL);
            continue;
        }
        rot_i_d2 u = rot_i_d2_sub(rot_i_d2_set(t[j], t[j + 1]), rot_i_d2_splat(ti));
        pc_vec2 p = pc_vec2_cubic(sk, u, linear);
        pc_vec2_store(pc_vec2_sub(p, pc_mat2_apply(&r, bp)), &pose[j].t, &pose[j + 1].t);
        pose[j].q = qb[j];
        pose[j + 1].q = qb[j + 1];
        if (velocity) { /* wb holds the rates (velocity with a body point) */
            pc_vec2 dp = linear ? c0 : pc_vec2_cubic_velocity(sk, u);
            pc_vec2 wc = pc_vec2_cross(pc_vec2_set(wb[j], wb[j + 1]), bp);
            pc_vec2_store(pc_vec2_sub(dp, pc_mat2_apply(&r, wc)), &velocity[j], &velocity[j + 1]);
        }
    }
    if (j < e)
        pc_run_one(curve, seg, t[j], qb[j], wb ? wb[j] : rot_i_vec3(0.0, 0.0, 0.0), &pose[j],
                   velocity ? &velocity[j] : NULL, omega ? &omega[j] : NULL);
}

/* The rotation's batch path over the samples t[0 .. m-1] (m <= PC_CHUNK)
 * of segment seg (below lim, t[0] among them): rotations and rates into
 * stack buffers, then the poses. Returns how many were evaluated (0: the
 * row declined). */
static size_t pc_run_buffered(const rot_pose_curve *curve, rot_i_curve_run_fn run, size_t seg,
                              double lim, const double *t, size_t m, rot_pose *pose,
                              rot_vec3 *velocity, rot_vec3 *omega);

static size_t pc_run(const rot_pose_curve *curve, rot_i_curve_run_fn run, size_t seg,
                     double lim, const double *t, size_t m, rot_pose *pose, rot_vec3 *velocity,
                     rot_vec3 *omega)
{
#if ROT_I_BUILD_AVX2 && PC_FUSED_SLERP
    /* SLERP under AVX2, body point at the origin, the tight case: the
     * fused pass (the rotations kept in lanes, no buffer): the same bits
     * as below */
    if (curve->rotation->ops == &rot_i_curve_slerp && !curve->has_body_point &&
        curve->rule != ROT_I_CUBIC_STEP &&
        seg + 2 < curve->k->n && m >= 4 && rot_i_isa() == ROT_I_ISA_AVX2) {
        rot_i_slerp_seg s;
        rot_vec3 w;
        w = rot_i_vec3(0.0, 0.0, 0.0); /* read only with omega, or velocity and c */
        if (rot_i_slerp_seg_setup(curve->rotation, seg, lim, &s,
                                  omega || (velocity && curve->has_body_point) ? &w : NULL) > 0) {
            int complete;
            size_t e = rot_i_pose_slerp_run_avx2(
                &s, &curve->seg[seg], curve->rule == ROT_I_CUBIC_LINEAR,
                curve->has_body_point, curve->body_point, w, t, m, pose, velocity, &complete);
            if (!complete) /* not reached for unit keys: the rest below */
                e += pc_run_buffered(curve, run, seg, lim, t + e, m - e, pose + e,
                                     velocity ? velocity + e : NULL, omega ? omega + e : NULL);
            if (omega) /* slerp_run's rate, constant on the segment */
                for (size_t j = 0; j < e; j++)
                    omega[j] = w;
            return e;
        }
    }
#endif
    return pc_run_buffered(curve, run, seg, lim, t, m, pose, velocity, omega);
}

/* pc_run through the rotation's batch path into stack buffers. */
static size_t pc_run_buffered(const rot_pose_curve *curve, rot_i_curve_run_fn run, size_t seg,
                              double lim, const double *t, size_t m, rot_pose *pose,
                              rot_vec3 *velocity, rot_vec3 *omega)
{
    rot_quat qb[PC_CHUNK];
    rot_vec3 wb[PC_CHUNK];
    /* the rates straight into the caller's omega when asked (the same
     * layout; the batch path may write past the run's end there, within
     * the m samples, which the later runs overwrite), else into wb when
     * the velocity with a body point needs them */
    rot_vec3 *w = omega ? omega : velocity && curve->has_body_point ? wb : NULL;
    size_t e = run(curve->rotation, seg, lim, t, m, qb, w, NULL);
    if (curve->rule != ROT_I_CUBIC_STEP && seg + 2 < curve->k->n) {
        pc_run_tight(curve, seg, t, e, qb, w, pose, velocity, omega);
        return e;
    }
    rot_vec3 zero = {0.0, 0.0, 0.0};
    for (size_t j = 0; j < e; j++)
        pc_run_one(curve, seg, t[j], qb[j], w ? w[j] : zero, &pose[j],
                   velocity ? &velocity[j] : NULL, omega ? &omega[j] : NULL);
    return e;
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
    const rot_i_knots *kn = curve->k;
    /* all times first: nothing is written on error */
    rot_status st = rot_i_knots_check_n(kn, t, n);
    if (st != ROT_OK)
        return st;
    const int screw = curve->mode == ROT_POSE_SCREW;
    const size_t nk = kn->n;
    rot_i_curve_run_fn run = !screw && nk > 1 ? curve->rotation->ops->run : NULL;
    rot_i_knots_cursor cur;
    rot_i_knots_cursor_init(&cur);
    size_t seg = 0;
    /* STEP: the pose is constant on [t_i, t_{i+1}) before the last segment
     * (the rotation key i, rot_curve_create's STEP rule, rate zero; the
     * position p_i, cubic.h's STEP rule, which AUTO gives the kind):
     * evaluated once per run of samples there and copied (the same bits as
     * evaluating each) */
    const int step_runs = !screw && nk > 1 && curve->kind == ROT_CURVE_STEP &&
                          curve->rule == ROT_I_CUBIC_STEP;
    for (size_t k = 0; k < n; k++) {
        double tk = t[k];
        if (nk > 1)
            seg = rot_i_knots_cursor_seek(kn, &cur, tk);
        if (run) {
            /* the segment is [lo, lim): the samples that follow in it */
            double lo = kn->t[seg], lim = rot_i_knots_seg_limit(kn, seg);
            if (tk >= lo && tk < lim) {
                /* runs end at multiples of PC_CHUNK samples too (where the
                 * batch path restarts from an exact evaluation: the same
                 * rounding for any n and any run of the caller's calls) */
                size_t m = PC_CHUNK - k % PC_CHUNK;
                if (m > n - k)
                    m = n - k;
                size_t e = pc_run(curve, run, seg, lim, t + k, m, pose + k,
                                  velocity ? velocity + k : NULL, omega ? omega + k : NULL);
                if (e > 0) {
                    k += e - 1;
                    rot_i_knots_cursor_set(&cur, seg, t[k]);
                    continue;
                }
            }
        }
        rot_i_knot_pos pos;
        rot_i_knots_pos(kn, seg, tk, &pos);
        if (step_runs && seg + 2 < nk) {
            double lo = kn->t[seg], lim = rot_i_knots_seg_limit(kn, seg);
            if (tk >= lo && tk < lim) {
                pc_decoupled(curve, &pos, pos.t, &pose[k], velocity ? &velocity[k] : NULL,
                             omega ? &omega[k] : NULL);
                size_t j = k + 1;
                for (; j < n && t[j] >= lo && t[j] < lim; j++) {
                    pose[j] = pose[k];
                    if (velocity)
                        velocity[j] = velocity[k];
                    if (omega)
                        omega[j] = omega[k];
                }
                k = j - 1;
                rot_i_knots_cursor_set(&cur, seg, t[k]);
                continue;
            }
        }
        if (screw) {
            rot_vec3 v, w;
            pc_screw(curve, &pos, pos.t, &pose[k], &v, &w);
            if (velocity)
                velocity[k] = v;
            if (omega)
                omega[k] = w;
        } else {
            pc_decoupled(curve, &pos, pos.t, &pose[k], velocity ? &velocity[k] : NULL,
                         omega ? &omega[k] : NULL);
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
    return curve ? curve->k->n : 0;
}

void rot_pose_curve_domain(const rot_pose_curve *curve, double *t0, double *t1)
{
    if (!curve)
        return;
    if (t0)
        *t0 = rot_i_knots_t0(curve->k);
    if (t1)
        *t1 = rot_i_knots_t1(curve->k);
}
