/*
 * smooth_timed.h -- the engine of the timed smoothers (not installed):
 * rot_smooth_timed, rot_timed_smoother_*, rot_pose_smooth_timed and
 * rot_pose_timed_smoother_* all run it and evaluate their windows by one
 * function, so the batch and the streaming results are the same bits.
 *
 * The streaming engine is a ring of `cap` slots, each sample stored twice
 * (slot i % cap and i % cap + cap) so that every window is one contiguous
 * run: its normalised rotation and its time (QUAT: its chain link and
 * sign; poses: its body-point position). A sample is stored first; then
 * every pending output whose window the new sample closes (its time is
 * past t[k] + H, or it starts a segment) is evaluated: the kernel weights
 * of the window's time offsets go into a scratch array of cap doubles, and
 * the row's window kernel (mean_kernels.h) computes the mean. The ring
 * holds the samples from the start of the oldest pending output's window
 * to the newest sample. The batch loops (rot_i_timed_batch, and
 * rot_smooth_timed's own for QUAT) keep a linear block buffer instead and
 * read the times where they are.
 */
#ifndef ROTKIT_SMOOTH_TIMED_H
#define ROTKIT_SMOOTH_TIMED_H

#include "input_checks.h" /* rot_i_times_ok, rot_i_bytes_overlap */
#include "mean_kernels.h"

typedef struct rot_i_timed_cfg {
    const rot_i_mean_method *row;
    rot_time_kernel kernel;
    double h;     /* the half-width H */
    double scale; /* TRIWEIGHT: H, GAUSSIAN: sigma (the divisor of d) */
    double inv;   /* 1 / scale, or 0 where that overflows (then d / scale) */
    double gap;   /* windows never cross a step > gap (+INFINITY: none) */
    double tol;   /* KARCHER */
    int max_iter; /* KARCHER */
} rot_i_timed_cfg;

/* Check method, half_width and opt (ROT_EINVAL / ROT_ENOTINIT as
 * documented for rot_smooth_timed) and fill *cfg. */
rot_status rot_i_timed_config(rot_smooth_method method, double half_width,
                              const rot_timed_options *opt, rot_i_timed_cfg *cfg);

/* GAUSSIAN: the weights of recent time offsets, K(d) by the bits of |d|
 * (K is even and a pure function of d, so a weight found here has the bits
 * it would be computed with). Evenly sampled recordings repeat their
 * offsets exactly (times on a clock grid, or far from 0 where a double's
 * spacing quantises them), which saves most exp calls; an offset not
 * found costs a table probe more. Keys start as a pattern no |d| has. */
#define ROT_I_TIMED_MEMO 256 /* a power of two */

typedef struct rot_i_timed_memo {
    uint64_t key[ROT_I_TIMED_MEMO];
    double val[ROT_I_TIMED_MEMO];
} rot_i_timed_memo;

typedef struct rot_i_timed {
    rot_i_timed_cfg c;
    rot_i_timed_memo memo; /* GAUSSIAN weights */
    size_t cap;
    rot_quat *q;                /* 2 cap normalised samples (SIGN_CHAIN rows:
                                   v_i = s_i u_i, see src/smooth_quat.c) */
    double *t;                  /* 2 cap times */
    double *link;               /* SIGN_CHAIN: 2 cap |u_i . v_(i-1)| */
    uint64_t *sig;              /* SIGN_CHAIN: cap chain signs s_i */
    rot_vec3 *p;                /* 2 cap body-point positions, or NULL */
    double *w;                  /* cap: weights of the window being evaluated */
    const rot_vec3 *body_point; /* poses: NULL (origin) or &bp */
    rot_vec3 bp;
    /* the sequence */
    size_t pushed;          /* samples stored */
    size_t emitted;         /* outputs produced or skipped */
    size_t head;            /* slot of sample `pushed` */
    size_t e_slot;          /* slot of sample `emitted` */
    size_t lo, lo_slot;     /* start of the window of output `emitted`
                               (while nothing is pending: a lower bound) */
    size_t hi;              /* end of the last window evaluated */
    size_t cur_seg;         /* first sample of the newest sample's segment */
    double t_last;          /* the newest sample's time */
    int max_seen;           /* the most KARCHER iterations of a window */
    size_t chain_h;         /* SIGN_CHAIN: the h of chain_t */
    double chain_t;         /* SIGN_CHAIN: rot_i_chain_threshold(chain_h) */
} rot_i_timed;

/* Bytes of the arrays of a ring of cap slots for c's method (with
 * positions or not), 0 if that count overflows size_t. */
size_t rot_i_timed_bytes(const rot_i_timed_cfg *c, size_t cap, int positions);

/* Set up *s on mem (rot_i_timed_bytes(c, cap, positions) bytes, aligned
 * for doubles) with the configuration c; an empty sequence. */
void rot_i_timed_init(rot_i_timed *s, const rot_i_timed_cfg *c, size_t cap, int positions,
                      void *mem);

/* Start a new sequence. */
void rot_i_timed_reset(rot_i_timed *s);

/* Whether a sample at time t (finite, >= the newest) can be stored:
 * ROT_ERANGE when the ring would have to hold more than cap samples. On
 * ROT_OK, *lo and *lo_slot are for rot_i_timed_store. Changes nothing. */
rot_status rot_i_timed_room(const rot_i_timed *s, double t, size_t *lo, size_t *lo_slot);

/* Store the sample (t, u normalised, position p for poses) after
 * rot_i_timed_room said ROT_OK with *lo, *lo_slot. */
void rot_i_timed_store(rot_i_timed *s, double t, rot_quat u, rot_vec3 p, size_t lo,
                       size_t lo_slot);

/* Evaluate the due outputs (all pending ones if `all`), in order, into
 * qo[*count ..] (rotations) or po[*count ..] (poses: s->p set) and their
 * times into to[*count ..] (may be NULL), *count counting them. On a window
 * error that output is skipped, the evaluation stops, and the error is
 * returned. *index: the last output evaluated (written or failed);
 * untouched if there was none. */
rot_status rot_i_timed_emit(rot_i_timed *s, int all, rot_quat *qo, rot_pose *po, double *to,
                            size_t *count, size_t *index);

/* The pose checks: a finite translation, a non-zero finite quaternion
 * (normalised into *u), a finite body-point position (into *p). */
int rot_i_timed_pose_ok(const rot_pose *pose, const rot_vec3 *body_point, rot_quat *u,
                        rot_vec3 *p);

/* The whole batch call on checked arguments: rotations qin (or poses pin
 * with the body point) at times t[0..n-1] into qo (or po); info as
 * rot_smooth_timed. ROT_ENOMEM or the first window error. */
rot_status rot_i_timed_batch(const rot_i_timed_cfg *c, const double *t, const rot_quat *qin,
                             const rot_pose *pin, size_t n, const rot_vec3 *body_point,
                             rot_quat *qo, rot_pose *po, rot_smooth_info *info);

/* A streaming push of a checked sample (u normalised, p its position) and
 * a flush, with the rules of rot_timed_smoother_push / _flush, into qo (or
 * po for poses). */
rot_status rot_i_timed_push(rot_i_timed *e, double t, rot_quat u, rot_vec3 p, double *t_out,
                            rot_quat *qo, rot_pose *po, size_t *n_out, rot_smooth_info *info);
rot_status rot_i_timed_flush(rot_i_timed *e, double *t_out, rot_quat *qo, rot_pose *po,
                             size_t *n_out, rot_smooth_info *info);

/* exp(x) for x <= 0 within 1 ulp (NaN: returned), the exponential of the
 * Gaussian kernel (src/smooth_timed.c); and two at once by the lanes of a
 * pair, as the smoothers compute most weights (the same bits: the tests
 * compare them). */
double rot_i_timed_exp(double x);
void rot_i_timed_exp2(const double x[2], double y[2]);

#endif /* ROTKIT_SMOOTH_TIMED_H */
