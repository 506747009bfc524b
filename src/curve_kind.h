/*
 * curve_kind.h -- the table of rotation-curve kinds (internal; not
 * installed).
 *
 * A kind is one row (rot_i_curve_kind) in its own file plus one entry of
 * the table in curve.c, indexed by the public rot_curve_kind value. The
 * generic code (curve.c) owns the storage, the knots (knots.h), the key
 * normalisation and sign alignment, the option checks, the extrapolation
 * policy and the eval_n loop; the pose curve (pose_curve.c) reads the row
 * too (its eval and run, uses_end, pose_translation). A row supplies what
 * is particular to the kind:
 *   - kind, name    its public value (the row's index in the table) and its
 *                   user-facing name, as the command and the Python
 *                   bindings spell it ("spline-recursive")
 *   - seg_doubles   per-segment data (stored for segments 0 .. n-2)
 *   - key_doubles   per-key extra data copied at creation from the caller's
 *                   key_data (e.g. user tangents; 0 for today's kinds)
 *   - work_doubles  per-key build work beyond the steps phi
 *   - uses_end      whether rot_curve_options.end applies (otherwise it is
 *                   reset to NATURAL; the pose curve's translation then has
 *                   natural ends too)
 *   - keys_per_segment  2: segment i reads keys i and i+1; 4: keys i-1 ..
 *                   i+2 (B-spline-like; the row handles the ends, e.g.
 *                   with phantom keys in its segment data). The evaluators
 *                   receive the whole curve and the segment index, so
 *                   either works. rot_i_curve_create refuses (ROT_EINVAL)
 *                   1 < n < keys_per_segment.
 *   - pose_translation  the rule ROT_POSE_TRANSLATION_AUTO stands for in a
 *                   pose curve of this kind (LINEAR, HERMITE or SPLINE;
 *                   never AUTO), or ROT_I_POSE_TRANSLATION_STEP (below)
 *   - build, eval, run (the batch path of eval_n, optional).
 *
 * A new kind touches: its enum value and ROT_CURVE_KIND_COUNT in rotkit.h,
 * one extern below plus one entry of kind_table in curve.c, its own file
 * (the row and its functions), and the CMake source list. The user-facing
 * name lists (the command's --method parser in examples/rotkit/ and the
 * Python bindings) are separate programs on the public API: add the name
 * there too, spelt as the row's name.
 *
 * Segment index: knots.h's convention (segment i joins knots i and i+1).
 * Steps: phi[i] = log(q_{i-1}^* q_i) for i = 1 .. n-1 (phi[0] = 0), the
 * step of segment i - 1, indexed by the knot it ends at (as in the
 * papers: h_i = t_i - t_{i-1}).
 */
#ifndef ROTKIT_CURVE_KIND_H
#define ROTKIT_CURVE_KIND_H

#include "internal.h"
#include "knots.h"

typedef struct rot_i_curve_kind rot_i_curve_kind;

struct rot_curve {
    rot_i_knots k;               /* times, time index, extrapolation */
    const rot_i_curve_kind *ops; /* the kind's row */
    size_t bytes;                /* total allocation */
    rot_quat *q;                 /* n keys, unit, consecutive dots >= 0 */
    double *seg;                 /* (n-1) * seg_doubles: segment i at seg + i * seg_doubles */
    double *key_data;            /* n * key_doubles (NULL when 0): the caller's per-key data */
};

/* Build the segment data of a curve of n >= 2 keys (c->q, c->k and, when
 * the row has key_doubles, c->key_data are set). phi: the steps (above);
 * o: validated options (end reset to NATURAL unless uses_end); work:
 * n * work_doubles doubles; key_data: the caller's per-key input as given
 * (NULL for today's kinds; already copied into c->key_data). The segment
 * storage may serve as scratch until it is written. Returns ROT_OK or an
 * error status (the curve is then discarded); non-finite segment data is
 * refused by the caller with ROT_ERANGE. */
typedef rot_status (*rot_i_curve_build_fn)(rot_curve *c, const rot_curve_options *o,
                                           const rot_vec3 *phi, double *work,
                                           const void *key_data);

/* Evaluate segment seg (0 <= seg <= n-2) at local parameter tau (any real
 * under EXTEND) of a segment of length h: q (unit), and omega / alpha when
 * not NULL (per time unit). */
typedef void (*rot_i_curve_eval_fn)(const rot_curve *c, size_t seg, double tau, double h,
                                    rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha);

/* Batch path of eval_n: the samples t[0 ..] (at most m) that lie in
 * [t_seg, lim) (lim from rot_i_knots_seg_limit), t[0] among them, written to
 * q[0 ..] (and omega, alpha when not NULL). Returns how many were
 * evaluated, or 0 to decline (e.g. rates asked for where the row has no
 * fast path): the generic loop then evaluates sample by sample. */
typedef size_t (*rot_i_curve_run_fn)(const rot_curve *c, size_t seg, double lim,
                                     const double *t, size_t m, rot_quat *q,
                                     rot_vec3 *omega, rot_vec3 *alpha);

struct rot_i_curve_kind {
    rot_curve_kind kind;
    const char *name;
    size_t seg_doubles;
    size_t key_doubles;
    size_t work_doubles;
    int uses_end;
    int keys_per_segment;
    rot_pose_translation pose_translation; /* AUTO's rule for pose curves */
    rot_i_curve_build_fn build;
    rot_i_curve_eval_fn eval;
    rot_i_curve_run_fn run; /* NULL: no batch path */
};

/* A row's pose_translation beyond the public enum: the position is
 * piecewise constant too (cubic.h's STEP rule; the STEP kind). */
#define ROT_I_POSE_TRANSLATION_STEP ((rot_pose_translation)ROT_POSE_TRANSLATION_COUNT)

/* The rows (one per file). */
extern const rot_i_curve_kind rot_i_curve_slerp;            /* curve_slerp.c */
extern const rot_i_curve_kind rot_i_curve_bezier;           /* curve_bezier.c */
extern const rot_i_curve_kind rot_i_curve_squad;            /* curve_bezier.c */
extern const rot_i_curve_kind rot_i_curve_hermite;          /* curve_bezier.c */
extern const rot_i_curve_kind rot_i_curve_spline;           /* curve_spline.c */
extern const rot_i_curve_kind rot_i_curve_spline_recursive; /* curve_spline.c */
extern const rot_i_curve_kind rot_i_curve_step;             /* curve_step.c */
extern const rot_i_curve_kind rot_i_curve_gltf_cubicspline; /* curve_gltf.c */

/* The row of a public kind value, NULL for a value outside the enum. */
const rot_i_curve_kind *rot_i_curve_kind_row(rot_curve_kind kind);

/* The one validator of a rot_curve_options (rot_curve_create_ex and the
 * pose curve's embedded rotation options): ROT_ENOTINIT for version 0,
 * ROT_EINVAL for a version newer than the library's or an end, tangent or
 * extrapolate value outside its enum, else ROT_OK. The checks that depend
 * on the keys (PERIODIC with n < 3, finite clamped rates) are the
 * creator's. */
rot_status rot_i_curve_options_check(const rot_curve_options *o);

/* A caller's rotation options of any version (not NULL) in today's layout
 * (rot_i_options_read with the curve layout: defaults for the fields its
 * version lacks): ROT_ENOTINIT for version 0, ROT_EINVAL for a newer one. */
rot_status rot_i_curve_options_copy(const rot_curve_options *in, rot_curve_options *out);

/* The tangent rules (src/curve_bezier.c): the rates at n >= 2 knots at
 * times t with steps phi[1..n-1] (phi[k] the displacement over
 * [t_{k-1}, t_k]: a rotation vector for BEZIER/SQUAD, a position difference
 * for the pose curves' HERMITE translation): win[k] arriving at knot k,
 * wout[k] leaving it, by o->tangent (Catmull-Rom, Shoemake, TCB with o's
 * values) at interior knots and o->end at the ends (CLAMPED: start, end;
 * NATURAL: the Euclidean natural-end rule; PERIODIC: wrapped, n >= 3).
 * o validated, its per-key TCB values too. */
void rot_i_tangent_rates(const double *t, const rot_vec3 *phi, size_t n,
                         const rot_curve_options *o, rot_vec3 start, rot_vec3 end,
                         rot_vec3 *win, rot_vec3 *wout);

/* Whether a curve of n >= 1 keys of this row has a representable size
 * (header, knots, keys, segments and per-key data within SIZE_MAX): the
 * creators' first size check, before any caller array is read. */
int rot_i_curve_size_ok(const rot_i_curve_kind *ops, size_t n);

/* Creation with per-key data (the public rot_curve_create_ex passes NULL;
 * rot_curve_create_hermite of issue 12 will pass its tangents): key_data
 * holds n * key_doubles doubles of the row, copied into the curve. */
rot_status rot_i_curve_create(rot_curve_kind kind, const double *times, const rot_quat *keys,
                              const double *key_data, size_t n, const rot_curve_options *opt,
                              rot_curve **out);

/* Samples per call of a row's batch path in the eval_n loops: rot_curve_eval_n
 * and rot_pose_curve_eval_n both end runs at multiples of this many samples
 * of their call (where the batch path restarts from an exact evaluation),
 * so they make the same run calls and their rotations are bit-identical.
 * The pose curve's stack buffers hold this many rotations and rates. */
#define ROT_I_CURVE_RUN_BLOCK 64

/* The loop of rot_curve_eval_n after its checks (n >= 1, curve, t and q
 * not NULL, every t[i] passed rot_i_knots_time_ok): the same results, bit
 * for bit, for callers that have checked the times themselves (the strided
 * and float32 entry points, curve_many.c), so no time is checked twice. A
 * caller that splits its samples into calls must start each call at a
 * multiple of ROT_I_CURVE_RUN_BLOCK samples of its own to get the results
 * of one call. */
void rot_i_curve_eval_n_checked(const rot_curve *curve, const double *t, size_t n, rot_quat *q,
                                rot_vec3 *omega, rot_vec3 *alpha);

/* Segment data of segment i. */
static inline const double *rot_i_curve_seg(const rot_curve *c, size_t i)
{
    return c->seg + i * c->ops->seg_doubles;
}

static inline double *rot_i_curve_seg_w(rot_curve *c, size_t i)
{
    return c->seg + i * c->ops->seg_doubles;
}

/* ---- Shared helper of the kinds (the primitives are numerics.h's) ---- */

/* a p + b r. */
static inline rot_quat rot_i_curve_comb(double a, rot_quat p, double b, rot_quat r)
{
    return rot_i_quat(a * p.x + b * r.x, a * p.y + b * r.y, a * p.z + b * r.z,
                      a * p.w + b * r.w);
}

#endif /* ROTKIT_CURVE_KIND_H */
