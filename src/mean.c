/*
 * mean.c -- rot_mean / rot_mean_ex: argument checks, weights, options, and
 * the dispatch through the method table (src/mean_table.c). The kernels are
 * in src/mean_quat.c (QUAT, SVD) and src/mean_iter.c (KARCHER, MEDIAN).
 */
#include "mean_kernels.h"
#include "options.h"

/* ---- public entry points -------------------------------------------------- */

static const rot_mean_options mean_defaults = ROT_MEAN_OPTIONS_INIT;
/* sizes[v]: bytes of rot_mean_options at version v (sizes[0] unused) */
static const size_t mean_options_sizes[] = {0, sizeof(rot_mean_options)};
_Static_assert(sizeof mean_options_sizes / sizeof mean_options_sizes[0] ==
                   ROT_MEAN_OPTIONS_VERSION + 1,
               "one size per rot_mean_options version");
static const rot_i_options_layout mean_options_layout = {&mean_defaults, mean_options_sizes,
                                                         ROT_MEAN_OPTIONS_VERSION};

rot_status rot_mean_options_init(rot_mean_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &mean_options_layout);
}

rot_status rot_mean(rot_mean_method method, const rot_quat *q, const double *weights, size_t n,
                    rot_quat *out)
{
    return rot_mean_ex(method, q, weights, n, NULL, out, NULL);
}

rot_status rot_mean_ex(rot_mean_method method, const rot_quat *q, const double *weights,
                       size_t n, const rot_mean_options *opt, rot_quat *out,
                       rot_mean_info *info)
{
    if (!q || !out || n == 0 || !rot_i_size_ok(n, sizeof(rot_quat)))
        return ROT_EINVAL;
    if ((unsigned)method >= (unsigned)ROT_MEAN_METHOD_COUNT)
        return ROT_EINVAL;
    const rot_i_mean_method *row = &rot_i_mean_methods[method];
    rot_mean_options o;
    rot_status ost = rot_i_options_read(opt, &o, &mean_options_layout);
    if (ost != ROT_OK)
        return ost;
    if (!(o.tolerance > 0.0) || !isfinite(o.tolerance) || o.max_iterations < 1)
        return ROT_EINVAL;
    double tol = o.tolerance;
    int max_iter = o.max_iterations;
    /* QUAT and SVD do not even read opt->initial */
    const rot_quat *initial = (row->flags & ROT_I_MEAN_ITERATIVE) ? o.initial : NULL;

    /* Weights: finite, >= 0, not all zero. Count the samples that take
     * part. */
    double wsum = 0.0, wmax = 0.0;
    size_t active = 0, last = 0;
    if (weights) {
        for (size_t k = 0; k < n; k++) {
            double wk = weights[k];
            if (!(wk >= 0.0) || !isfinite(wk))
                return ROT_EDOM;
            if (wk > 0.0) {
                active++;
                last = k;
            }
            wmax = wk > wmax ? wk : wmax;
            wsum += wk;
        }
        if (!(wmax > 0.0))
            return ROT_EDOM;
    } else {
        wsum = (double)n;
        active = n;
        last = 0;
    }

    rot_quat start = {0, 0, 0, 1};
    if (initial && (row->flags & ROT_I_MEAN_ITERATIVE)) {
        if (!rot_i_quat_normalize(*initial, &start))
            return ROT_EDOM;
    }

    if (!(row->flags & ROT_I_MEAN_OWN_CHECK) || active == 1) {
        /* Every sample must be a rotation, even those of weight 0. (QUAT
         * finds bad samples inside its single pass.) One branch-free pass
         * over the squared norms (src/smooth.c), not a normalisation of
         * each sample: it refuses exactly what rot_i_quat_normalize
         * refuses. */
        if (!rot_i_samples_ok(q, n))
            return ROT_EDOM;
    }
    if (active == 1) {
        /* One sample that counts: it is the mean for every method. */
        rot_quat u = {0, 0, 0, 1};
        (void)rot_i_quat_normalize(q[last], &u);
        if (info) {
            info->iterations = 0;
            info->final_step = 0.0;
        }
        *out = rot_i_quat_canonical(u);
        return ROT_OK;
    }

    /* Weights far from 1: a scaled copy (see rot_i_weights_scale). */
    double *scaled = NULL;
    if (weights && (row->flags & ROT_I_MEAN_SCALE_W) && rot_i_weights_need_scaling(wmax)) {
        scaled = malloc(n * sizeof *scaled);
        if (!scaled)
            return ROT_ENOMEM;
        rot_i_weights_scale(weights, n, wmax, scaled);
        weights = scaled;
        wsum = 0.0;
        for (size_t k = 0; k < n; k++)
            wsum += scaled[k];
    }

    rot_i_mean_params p = {wsum, tol, max_iter, NULL, 0, 0, 0, NULL};
    if (initial && (row->flags & ROT_I_MEAN_ITERATIVE))
        p.start = &start;
    rot_quat r;
    rot_status st = row->mean(q, weights, n, &p, &r, info);
    free(scaled);
    if (st == ROT_OK || st == ROT_ENOCONV)
        *out = r;
    return st;
}
