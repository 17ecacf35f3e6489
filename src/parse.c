/* parse.c: strict number parsing (shellbd/parse.h).  strtod/strtol with
 * errno and end-pointer checks; blanks around the number are allowed. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>

#include "shellbd/parse.h"
#include "shellbd/status.h"

static int only_blanks(const char *s)
{
  while (*s != '\0') {
    if (!isspace((unsigned char) *s))
      return 0;
    s++;
  }
  return 1;
}

static int empty(const char *s)
{
  return s == NULL || only_blanks(s);
}

int shellbd_parse_double(const char *text, double *out)
{
  if (empty(text))
    return SHELLBD_EINVAL;
  char *end;
  errno = 0;
  double value = strtod(text, &end);
  /* ERANGE on underflow to a subnormal is acceptable; overflow is not. */
  if (end == text || !only_blanks(end) || !isfinite(value))
    return SHELLBD_EINVAL;
  if (errno == ERANGE && fabs(value) > 1.0)
    return SHELLBD_EINVAL;
  *out = value;
  return SHELLBD_OK;
}

int shellbd_parse_long(const char *text, long *out)
{
  if (empty(text))
    return SHELLBD_EINVAL;
  char *end;
  errno = 0;
  long value = strtol(text, &end, 10);
  if (end == text || !only_blanks(end) || errno == ERANGE)
    return SHELLBD_EINVAL;
  *out = value;
  return SHELLBD_OK;
}

static int parse_unsigned(const char *text, unsigned long long max,
                          unsigned long long *out)
{
  if (empty(text))
    return SHELLBD_EINVAL;
  const char *p = text;
  while (isspace((unsigned char) *p))
    p++;
  if (!isdigit((unsigned char) *p)) /* refuses '-' and '+' signs */
    return SHELLBD_EINVAL;
  char *end;
  errno = 0;
  unsigned long long value = strtoull(p, &end, 10);
  if (!only_blanks(end) || errno == ERANGE || value > max)
    return SHELLBD_EINVAL;
  *out = value;
  return SHELLBD_OK;
}

int shellbd_parse_size(const char *text, size_t *out)
{
  unsigned long long value;
  int status = parse_unsigned(text, SIZE_MAX, &value);
  if (status == SHELLBD_OK)
    *out = (size_t) value;
  return status;
}

int shellbd_parse_ulong(const char *text, unsigned long *out)
{
  unsigned long long value;
  int status = parse_unsigned(text, ULONG_MAX, &value);
  if (status == SHELLBD_OK)
    *out = (unsigned long) value;
  return status;
}
