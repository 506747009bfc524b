/*
 * options.c -- versioned options structs (see options.h).
 */
#include "options.h"

#include <string.h>

rot_status rot_i_options_init(void *opt, unsigned int version, const rot_i_options_layout *l)
{
    if (!opt || version == 0 || version > l->nver)
        return ROT_EINVAL;
    memcpy(opt, l->defaults, l->sizes[version]);
    memcpy(opt, &version, sizeof version); /* the version field comes first */
    return ROT_OK;
}

rot_status rot_i_options_version(const void *opt, unsigned int nver, unsigned int *version)
{
    memcpy(version, opt, sizeof *version);
    if (*version == 0)
        return ROT_ENOTINIT;
    if (*version > nver)
        return ROT_EINVAL;
    return ROT_OK;
}

rot_status rot_i_options_read(const void *opt, void *copy, const rot_i_options_layout *l)
{
    memcpy(copy, l->defaults, l->sizes[l->nver]);
    if (!opt)
        return ROT_OK;
    unsigned int version;
    rot_status st = rot_i_options_version(opt, l->nver, &version);
    if (st != ROT_OK)
        return st;
    memcpy(copy, opt, l->sizes[version]);
    memcpy(copy, &l->nver, sizeof l->nver);
    return ROT_OK;
}
