/*
 * mean_table.c -- the averaging and smoothing methods, one row each (see
 * mean_kernels.h), indexed by the rot_mean_method value; a method that
 * smooths has the same value in rot_smooth_method and a window kernel.
 */
#include "mean_kernels.h"
#include "smooth_karcher.h"

_Static_assert((int)ROT_SMOOTH_KARCHER == (int)ROT_MEAN_KARCHER &&
                   (int)ROT_SMOOTH_QUAT == (int)ROT_MEAN_QUAT &&
                   (int)ROT_SMOOTH_SVD == (int)ROT_MEAN_SVD,
               "a method has the same value in rot_mean_method and rot_smooth_method");
_Static_assert(ROT_SMOOTH_METHOD_COUNT <= ROT_MEAN_METHOD_COUNT,
               "every smoothing method is an averaging method");

const rot_i_mean_method rot_i_mean_methods[ROT_MEAN_METHOD_COUNT] = {
    [ROT_MEAN_KARCHER] = {"karcher", rot_i_mean_karcher_kernel, rot_i_window_karcher,
                          ROT_I_MEAN_ITERATIVE | ROT_I_MEAN_SCALE_W, 0, rot_i_smooth_karcher_batch,
                          2 * ROT_I_KW_BATCH_MAX_H + 1},
    [ROT_MEAN_QUAT] = {"quat", rot_i_mean_quat_kernel, rot_i_window_quat,
                       ROT_I_MEAN_OWN_CHECK | ROT_I_MEAN_SCALE_W | ROT_I_MEAN_SIGN_CHAIN,
                       sizeof(uint64_t), rot_i_smooth_quat_chain, 2 * ROT_I_CHAIN_H + 1},
    [ROT_MEAN_SVD] = {"svd", rot_i_mean_svd_kernel, rot_i_window_svd, ROT_I_MEAN_SCALE_W, 0,
                      rot_i_smooth_svd_batch, 2 * ROT_I_SVD_BATCH_H + 1},
    [ROT_MEAN_MEDIAN] = {"median", rot_i_mean_median_kernel, NULL,
                         ROT_I_MEAN_ITERATIVE | ROT_I_MEAN_SCALE_W, 0, NULL, 0},
};
