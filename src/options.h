/*
 * options.h -- the one options scheme of rotkit (libgit2 style); not
 * installed.
 *
 * Every public options struct starts with `unsigned int version`. The
 * caller states the version it was compiled against, either through
 * rot_X_options_init(&opt, ROT_X_OPTIONS_VERSION) or the initialiser
 * ROT_X_OPTIONS_INIT. Each module keeps a table sizes[1..nver] of the byte
 * size of its struct at every version it has ever had (sizes[0] unused), so
 * the library writes and reads only the bytes the caller's version had:
 * a struct that grows in a later version never overwrites an older
 * caller's stack, and fields the caller does not know take their defaults.
 */
#ifndef ROTKIT_OPTIONS_H
#define ROTKIT_OPTIONS_H

#include "rotkit.h"

#include <stddef.h>

typedef struct rot_i_options_layout {
    const void *defaults;  /* the current version's defaults (version set) */
    const size_t *sizes;   /* sizes[v], v = 1..nver: bytes at version v */
    unsigned int nver;     /* the current version */
} rot_i_options_layout;

/* rot_X_options_init: write the defaults of `version` into *opt, no more
 * than sizes[version] bytes. ROT_EINVAL for NULL opt or an unknown version
 * (0 or newer than the library). */
rot_status rot_i_options_init(void *opt, unsigned int version, const rot_i_options_layout *l);

/* The version field of a caller's options struct (not NULL) into *version:
 * ROT_ENOTINIT for 0, ROT_EINVAL for one newer than nver, else ROT_OK. */
rot_status rot_i_options_version(const void *opt, unsigned int nver, unsigned int *version);

/* Read the caller's options into *copy (the current layout): the defaults,
 * overwritten by the first sizes[opt->version] bytes of *opt, with the
 * version field set to the current one. opt NULL: the defaults.
 * ROT_ENOTINIT for version 0 (a zero-initialised struct), ROT_EINVAL for a
 * version newer than the library's. Validation of the fields is the
 * module's. */
rot_status rot_i_options_read(const void *opt, void *copy, const rot_i_options_layout *l);

#endif /* ROTKIT_OPTIONS_H */
