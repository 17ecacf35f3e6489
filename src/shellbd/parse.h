/* shellbd/parse.h: strict number parsing for files and command lines.
 *
 * Every function consumes the whole string (leading/trailing blanks allowed),
 * refuses empty strings, trailing garbage, overflow (errno == ERANGE) and,
 * for doubles, NaN and infinities.  They return SHELLBD_OK or SHELLBD_EINVAL
 * and leave *out untouched on failure. */
#ifndef SHELLBD_PARSE_H
#define SHELLBD_PARSE_H

#include <stddef.h>

int shellbd_parse_double(const char *text, double *out);
int shellbd_parse_long(const char *text, long *out);
/* Non-negative integers only ("-1" is refused rather than wrapped). */
int shellbd_parse_size(const char *text, size_t *out);
int shellbd_parse_ulong(const char *text, unsigned long *out);

#endif
