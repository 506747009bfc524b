/*
 * convert_n.c -- batch forms of the core conversions (rot_quat_*_n), for
 * callers that hold arrays (the Python package, FFI users): one call per
 * array instead of one per rotation.
 *
 * Each element's result is, bit for bit, the per-element public function's:
 * the loops call those functions (or, for rot_quat_from_mat3_n, the same
 * internal check and conversion rot_quat_from_mat3 is made of), so there is
 * one copy of every formula. No allocation.
 */
#include "internal.h"

rot_status rot_quat_from_rotvec_n(const rot_vec3 *v, size_t n, rot_quat *out)
{
    if (n == 0)
        return ROT_OK;
    if (!v || !out)
        return ROT_EINVAL;
    for (size_t i = 0; i < n; i++)
        rot_quat_from_rotvec(&v[i], &out[i]);
    return ROT_OK;
}

rot_status rot_quat_to_rotvec_n(const rot_quat *q, size_t n, rot_vec3 *out)
{
    if (n == 0)
        return ROT_OK;
    if (!q || !out)
        return ROT_EINVAL;
    for (size_t i = 0; i < n; i++)
        rot_quat_to_rotvec(&q[i], &out[i]);
    return ROT_OK;
}

rot_status rot_quat_to_mat3_n(const rot_quat *q, size_t n, rot_mat3 *out)
{
    if (n == 0)
        return ROT_OK;
    if (!q || !out)
        return ROT_EINVAL;
    for (size_t i = 0; i < n; i++)
        rot_quat_to_mat3(&q[i], &out[i]);
    return ROT_OK;
}

rot_status rot_quat_from_mat3_n(const rot_mat3 *m, size_t n, rot_quat *out, size_t *bad_index)
{
    if (n == 0)
        return ROT_OK;
    if (!m || !out)
        return ROT_EINVAL;
    /* Check every matrix before writing anything (outputs untouched on
     * error), with rot_quat_from_mat3's own test. */
    for (size_t i = 0; i < n; i++) {
        if (!rot_i_mat3_is_rotation(&m[i])) {
            if (bad_index)
                *bad_index = i;
            return ROT_EDOM;
        }
    }
    for (size_t i = 0; i < n; i++)
        out[i] = rot_i_quat_from_rotation(&m[i]);
    return ROT_OK;
}

rot_status rot_quat_mul_n(const rot_quat *a, const rot_quat *b, size_t n, rot_quat *out)
{
    if (n == 0)
        return ROT_OK;
    if (!a || !b || !out)
        return ROT_EINVAL;
    for (size_t i = 0; i < n; i++)
        rot_quat_mul(&a[i], &b[i], &out[i]);
    return ROT_OK;
}

rot_status rot_quat_rotate_n(const rot_quat *q, const rot_vec3 *v, size_t n, rot_vec3 *out)
{
    if (n == 0)
        return ROT_OK;
    if (!q || !v || !out)
        return ROT_EINVAL;
    for (size_t i = 0; i < n; i++)
        rot_quat_rotate(&q[i], &v[i], &out[i]);
    return ROT_OK;
}
