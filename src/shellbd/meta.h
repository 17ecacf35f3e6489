/* shellbd/meta.h: ordered key = value metadata, the provenance header of every
 * file shellbd writes ("# key = value" lines) and of the network format.
 *
 * Keys are unique; setting an existing key replaces its value in place, so
 * the order of first insertion is kept and a round trip is exact. */
#ifndef SHELLBD_META_H
#define SHELLBD_META_H

#include <stdio.h>
#include <stddef.h>
#include "shellbd/status.h"

typedef struct shellbd_meta shellbd_meta;

/* Returns NULL when out of memory.  shellbd_meta_free(NULL) is a no-op. */
shellbd_meta *shellbd_meta_alloc(void);
void shellbd_meta_free(shellbd_meta *meta);
/* A deep copy, or NULL when out of memory. */
shellbd_meta *shellbd_meta_clone(const shellbd_meta *meta);

/* Copies key and value.  Keys: non-empty, no '=', no whitespace, no '#';
 * values: no newline.  Returns SHELLBD_EINVAL or SHELLBD_ENOMEM on failure. */
int shellbd_meta_set(shellbd_meta *meta, const char *key, const char *value);
int shellbd_meta_setf(shellbd_meta *meta, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Values of doubles are written with %.17g so they read back exactly. */
int shellbd_meta_set_double(shellbd_meta *meta, const char *key, double value);

/* The stored value (owned by meta), or NULL when the key is absent. */
const char *shellbd_meta_get(const shellbd_meta *meta, const char *key);
size_t shellbd_meta_count(const shellbd_meta *meta);
const char *shellbd_meta_key(const shellbd_meta *meta, size_t index);
const char *shellbd_meta_value(const shellbd_meta *meta, size_t index);

/* Writes every entry as "<prefix>key = value\n".  Returns SHELLBD_EIO when a
 * write fails. */
int shellbd_meta_write(FILE *stream, const shellbd_meta *meta,
                       const char *prefix);

/* Splits a line "key = value" (spaces around '=' optional, trailing newline
 * and spaces stripped) into meta.  Returns SHELLBD_EFORMAT when the line has
 * no '=' or an invalid key. */
int shellbd_meta_parse_line(shellbd_meta *meta, const char *line);

#endif
