/*
 * smooth_exp.c -- exponential smoothing of timed rotations and poses: the
 * first-order low-pass filter on SO(3) of video-stabilisation tools (as
 * Gyroflow's "Plain 3D" smoother), causal (batch and streaming) and
 * zero-phase (forward, then backward: batch).
 *
 * The filter is the discretisation of df/dt = (x - f)/tau over a step dt
 * with the input held over the step, f <- f + (1 - exp(-dt/tau)) (x - f)
 * (the exact solution of the ODE for a constant x; the first-order "exponential
 * moving average" with a time constant), written on SO(3) as a geodesic step
 * f <- slerp(f, x, a), a = 1 - exp(-dt/tau) = -expm1(-dt/tau) (expm1 keeps
 * the digits of a when dt << tau). Zero phase: the same filter run again
 * backward in time over the forward result (Gustafsson's forward-backward
 * filtering, as scipy.signal.filtfilt), so the squared magnitude response
 * and no lag.
 *
 * One step function (exp_step) serves the batch forward pass, the backward
 * pass, the streaming filter and the pose filter, so the streaming outputs
 * are bit for bit those of the batch CAUSAL mode.
 */
#include "input_checks.h"
#include "options.h"

/* ---- options --------------------------------------------------------------- */

static const rot_exp_options exp_defaults = ROT_EXP_OPTIONS_INIT;
/* sizes[v]: bytes of rot_exp_options at version v (sizes[0] unused) */
static const size_t exp_options_sizes[] = {0, sizeof(rot_exp_options)};
_Static_assert(sizeof exp_options_sizes / sizeof exp_options_sizes[0] ==
                   ROT_EXP_OPTIONS_VERSION + 1,
               "one size per rot_exp_options version");
static const rot_i_options_layout exp_options_layout = {&exp_defaults, exp_options_sizes,
                                                         ROT_EXP_OPTIONS_VERSION};

/* The filter's parameters: the time constant and the largest step that
 * does not restart the filter (+INFINITY for no limit). */
typedef struct exp_params {
    double tau;
    double max_gap;
    rot_exp_mode mode;
} exp_params;

/* Read and check the options (ROT_ENOTINIT, ROT_EINVAL). */
static rot_status exp_read_options(const rot_exp_options *opt, exp_params *p)
{
    rot_exp_options o;
    rot_status st = rot_i_options_read(opt, &o, &exp_options_layout);
    if (st != ROT_OK)
        return st;
    if ((unsigned)o.mode >= (unsigned)ROT_EXP_MODE_COUNT)
        return ROT_EINVAL;
    if (!(o.max_gap >= 0.0)) /* negative or NaN */
        return ROT_EINVAL;
    p->mode = o.mode;
    p->max_gap = o.max_gap == 0.0 ? (double)INFINITY : o.max_gap;
    return ROT_OK;
}

static int exp_tau_ok(double tau)
{
    return tau > 0.0 && isfinite(tau);
}

rot_status rot_exp_options_init(rot_exp_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &exp_options_layout);
}

/* ---- the step -------------------------------------------------------------- */

/* The gain of a step dt >= 0 within a segment, a = 1 - exp(-dt/tau) in
 * [0, 1] (a = +0 for dt = 0: the sample does not move the filter; a = 1
 * once exp(-dt/tau) rounds below half an ulp of 1). Returns 0 when the step
 * is a gap (dt > max_gap): the filter restarts. */
static inline int exp_gain(const exp_params *p, double dt, double *a)
{
    if (dt > p->max_gap)
        return 0;
    *a = -expm1(-dt / p->tau);
    return 1;
}

/* The gains of the steps into samples k .. k + m - 1 (g[i]: from t[k + i - 1]
 * to t[k + i]), -1 where the step is a gap (the filter restarts). The batch
 * passes take them a block ahead of the recurrence, in a loop of their own:
 * the expm1 calls and divisions then overlap each other instead of waiting
 * in the recurrence loop for the out-of-order window to reach them (about
 * 0.2 of a slerp per sample and pass measured). The values are those
 * exp_gain gives the streaming filter. */
enum { EXP_BLOCK = 64 };

static void exp_gains(const exp_params *p, const double *t, size_t k, size_t m, double *g)
{
    for (size_t i = 0; i < m; i++) {
        double a;
        g[i] = exp_gain(p, t[k + i] - t[k + i - 1], &a) ? a : -1.0;
    }
}

/* One step of the filter: slerp(f, u, a) along the shortest path, with the
 * canonical sign (w >= 0). f and u are unit and canonical (u normalised by
 * exp_unit, f a previous output); a is in [0, 1]. a = 0 gives f and a = 1
 * gives u bit for bit.
 *
 * The filter is a recurrence, so what a step costs is the latency from f
 * to the next f. When f and u are close (m = |u - f|^2 <=
 * ROT_I_SLERP_NEAR_M, a rotation of up to 20 degrees between the state
 * and the sample: the filter's usual case) the weights come from
 * rot_i_slerp_near_weights, whose coefficients depend on a alone (off the
 * chain); on the chain are m, three multiply-adds, the weighted sum and one
 * Newton step for 1/|o| (|o|^2 = 1 + e with |e| of a few eps: (3 - |o|^2)/2
 * errs by (3/8) e^2), with the canonical sign folded into that factor
 * (sign(o) = sign(k o) for k > 0, and scaling by -1/2 is exact, so this is
 * rot_i_quat_canonical of the normalised o bit for bit). Farther apart,
 * or with u nearer -f, rot_slerp (its libm-free fast path). */
static inline rot_quat exp_step(rot_quat f, rot_quat u, double a)
{
    if (!(a > 0.0 && a < 1.0))
        return a > 0.0 ? u : f;
    rot_quat d = rot_i_quat(u.x - f.x, u.y - f.y, u.z - f.z, u.w - f.w);
    double m = (d.x * d.x + d.y * d.y) + (d.z * d.z + d.w * d.w);
    if (!(m <= ROT_I_SLERP_NEAR_M)) {
        rot_quat r;
        rot_slerp(&f, &u, a, &r);
        return rot_i_quat_canonical(r);
    }
    double wa, wb;
    rot_i_slerp_near_weights(m, a, &wa, &wb);
    rot_quat o = rot_i_quat(wa * f.x + wb * u.x, wa * f.y + wb * u.y, wa * f.z + wb * u.z,
                            wa * f.w + wb * u.w);
    double n2 = (o.x * o.x + o.y * o.y) + (o.z * o.z + o.w * o.w);
    double k = (0.5 * rot_i_canon_sign(o)) * (3.0 - n2);
    return rot_i_quat(o.x * k, o.y * k, o.z * k, o.w * k);
}

/* A sample as the filter takes it: normalised, with the canonical sign.
 * (Zero and non-finite samples were refused.) The sign changes no bit of a
 * shortest-path slerp except at the tie f.u == 0, which canonical(q) =
 * canonical(-q) settles alike for q and -q; and with f canonical too, f.u
 * is >= 0 for nearly every step, so rot_slerp's shortest-path branch is
 * predictable even when the recorded samples come with random signs (a
 * mispredicted branch in the recurrence costs about a tenth of a step). */
static inline rot_quat exp_unit(rot_quat q)
{
    rot_quat u = rot_i_quat(0.0, 0.0, 0.0, 1.0);
    (void)rot_i_quat_normalize_near_unit(q, &u);
    return rot_i_quat_canonical(u);
}

/* ---- rotations, batch ------------------------------------------------------ */

/* The checks both batch calls share, in the documented order: NULL t, n
 * = 0 or too large, out overlapping in (other than out == in) or t:
 * ROT_EINVAL; the options (ROT_ENOTINIT / ROT_EINVAL); tau, then the
 * times: ROT_EDOM. On success *p holds the options and tau. `elem` is
 * the size of one sample of in and out (a rotation or a pose). */
static rot_status exp_check_batch(const double *t, const void *in, const void *out, size_t n,
                                  size_t elem, double tau, const rot_exp_options *opt,
                                  exp_params *p)
{
    if (!t || n == 0 || !rot_i_size_ok(n, elem))
        return ROT_EINVAL;
    size_t ob = n * elem, tb = n * sizeof(double);
    if ((out != in && rot_i_bytes_overlap(out, ob, in, ob)) || rot_i_bytes_overlap(out, ob, t, tb))
        return ROT_EINVAL;
    rot_status st = exp_read_options(opt, p);
    if (st != ROT_OK)
        return st;
    if (!exp_tau_ok(tau))
        return ROT_EDOM;
    p->tau = tau;
    return rot_i_times_ok(t, n) ? ROT_OK : ROT_EDOM;
}

rot_status rot_smooth_exp(const double *t, const rot_quat *in, size_t n, double tau,
                          const rot_exp_options *opt, rot_quat *out)
{
    if (!in || !out)
        return ROT_EINVAL;
    exp_params p;
    rot_status st = exp_check_batch(t, in, out, n, sizeof *in, tau, opt, &p);
    if (st != ROT_OK)
        return st;
    for (size_t k = 0; k < n; k++)
        if (!rot_i_quat_usable(&in[k]))
            return ROT_EDOM;
    /* Forward: in[k] is read before out[k] is written (in place works). */
    double g[EXP_BLOCK];
    rot_quat f = exp_unit(in[0]);
    out[0] = f;
    for (size_t k0 = 1; k0 < n; k0 += EXP_BLOCK) {
        size_t m = n - k0 < EXP_BLOCK ? n - k0 : EXP_BLOCK;
        exp_gains(&p, t, k0, m, g);
        for (size_t i = 0; i < m; i++) {
            rot_quat u = exp_unit(in[k0 + i]);
            f = g[i] >= 0.0 ? exp_step(f, u, g[i]) : u;
            out[k0 + i] = f;
        }
    }
    if (p.mode == ROT_EXP_CAUSAL)
        return ROT_OK;
    /* Backward over the forward result, restarting at every gap (where
     * sample k ends its segment, b[k] = f[k]): k = hi - 1 down to lo in
     * blocks, g[i] the gain of the step from t[lo + i] to t[lo + i + 1]. */
    rot_quat b = out[n - 1];
    for (size_t hi = n - 1; hi > 0;) {
        size_t m = hi < EXP_BLOCK ? hi : EXP_BLOCK, lo = hi - m;
        exp_gains(&p, t, lo + 1, m, g);
        for (size_t i = m; i-- > 0;) {
            b = g[i] >= 0.0 ? exp_step(b, out[lo + i], g[i]) : out[lo + i];
            out[lo + i] = b;
        }
        hi = lo;
    }
    return ROT_OK;
}

/* ---- rotations, streaming -------------------------------------------------- */

struct rot_exp_smoother {
    exp_params p;
    rot_quat f;  /* the last output */
    double t;    /* the last sample's time */
    int started; /* a sample of this sequence was taken */
};

rot_status rot_exp_smoother_create(double tau, const rot_exp_options *opt,
                                   rot_exp_smoother **out)
{
    if (!out)
        return ROT_EINVAL;
    exp_params p;
    rot_status st = exp_read_options(opt, &p);
    if (st != ROT_OK)
        return st;
    if (!exp_tau_ok(tau))
        return ROT_EDOM;
    p.tau = tau;
    rot_exp_smoother *s = calloc(1, sizeof *s);
    if (!s)
        return ROT_ENOMEM;
    s->p = p;
    *out = s;
    return ROT_OK;
}

void rot_exp_smoother_free(rot_exp_smoother *s)
{
    free(s);
}

void rot_exp_smoother_reset(rot_exp_smoother *s)
{
    if (s)
        s->started = 0;
}

rot_status rot_exp_smoother_push(rot_exp_smoother *s, double t, const rot_quat *q, rot_quat *out)
{
    if (!s || !q || !out)
        return ROT_EINVAL;
    if (!isfinite(t) || (s->started && t < s->t) || !rot_i_quat_usable(q))
        return ROT_EDOM;
    rot_quat u = exp_unit(*q);
    double a;
    if (s->started && exp_gain(&s->p, t - s->t, &a))
        s->f = exp_step(s->f, u, a);
    else
        s->f = u;
    s->t = t;
    s->started = 1;
    *out = s->f;
    return ROT_OK;
}

/* ---- poses ----------------------------------------------------------------- */

/* The world position of the body point c (NULL: the origin) of a pose
 * whose rotation is the unit u. */
static inline rot_vec3 exp_body_point(rot_quat u, rot_vec3 t, const rot_vec3 *c)
{
    return c ? rot_i_add(t, rot_i_rotate(u, *c)) : t;
}

/* The scalar first-order step on each coordinate: p + a (x - p). */
static inline rot_vec3 exp_step_vec(rot_vec3 p, rot_vec3 x, double a)
{
    return rot_i_vec3(p.x + a * (x.x - p.x), p.y + a * (x.y - p.y), p.z + a * (x.z - p.z));
}

rot_status rot_pose_smooth_exp(const double *t, const rot_pose *in, size_t n, double tau,
                               const rot_vec3 *body_point, const rot_exp_options *opt,
                               rot_pose *out)
{
    if (!in || !out)
        return ROT_EINVAL;
    exp_params p;
    rot_status st = exp_check_batch(t, in, out, n, sizeof *in, tau, opt, &p);
    if (st != ROT_OK)
        return st;
    if (body_point && !rot_i_isfinite_vec3(body_point))
        return ROT_EDOM;
    for (size_t k = 0; k < n; k++) {
        if (!rot_i_quat_usable(&in[k].q) || !rot_i_isfinite_vec3(&in[k].t))
            return ROT_EDOM;
        /* the body point's position must not overflow */
        rot_vec3 c = exp_body_point(exp_unit(in[k].q), in[k].t, body_point);
        if (!rot_i_isfinite_vec3(&c))
            return ROT_EDOM;
    }
    /* Forward: out[k] holds (f_k, position filter p_f[k]) until the end;
     * in[k] is read before out[k] is written (out may alias in). */
    rot_quat u = exp_unit(in[0].q);
    rot_quat f = u;
    rot_vec3 pf = exp_body_point(u, in[0].t, body_point);
    out[0].q = f;
    out[0].t = pf;
    for (size_t k = 1; k < n; k++) {
        u = exp_unit(in[k].q);
        rot_vec3 x = exp_body_point(u, in[k].t, body_point);
        double a;
        if (exp_gain(&p, t[k] - t[k - 1], &a)) {
            f = exp_step(f, u, a);
            pf = exp_step_vec(pf, x, a);
        } else {
            f = u;
            pf = x;
        }
        out[k].q = f;
        out[k].t = pf;
    }
    if (p.mode == ROT_EXP_ZERO_PHASE) {
        rot_quat b = out[n - 1].q;
        rot_vec3 pbk = out[n - 1].t;
        for (size_t k = n - 1; k-- > 0;) {
            double a;
            if (exp_gain(&p, t[k + 1] - t[k], &a)) {
                b = exp_step(b, out[k].q, a);
                pbk = exp_step_vec(pbk, out[k].t, a);
            } else {
                b = out[k].q;
                pbk = out[k].t;
            }
            out[k].q = b;
            out[k].t = pbk;
        }
    }
    /* From the body point's smoothed position back to the pose's. */
    if (body_point)
        for (size_t k = 0; k < n; k++)
            out[k].t = rot_i_sub(out[k].t, rot_i_rotate(out[k].q, *body_point));
    return ROT_OK;
}
