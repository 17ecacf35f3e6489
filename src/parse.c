/* parse.c: strict number parsing (shellbd/parse.h).  strtod/strtol with
 * errno and end-pointer checks; blanks around the number are allowed. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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

/* strtod also reads hexadecimal ("0x10" = 16, "0x1p3" = 8): no file or
 * option of shellbd means that, so it is refused like any other text that
 * is not a decimal number. */
static int hexadecimal(const char *s)
{
  while (isspace((unsigned char) *s))
    s++;
  if (*s == '+' || *s == '-')
    s++;
  return s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
}

int shellbd_parse_double(const char *text, double *out)
{
  if (empty(text) || hexadecimal(text))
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

/* ---- bounded line reading --------------------------------------------- */

static int grow(char **line, size_t *capacity, size_t needed)
{
  if (needed <= *capacity)
    return 1;
  size_t grown = *capacity ? *capacity : 128;
  while (grown < needed)
    grown *= 2;
  if (grown > (size_t) SHELLBD_LINE_MAX + 2)
    grown = (size_t) SHELLBD_LINE_MAX + 2;
  char *bigger = realloc(*line, grown);
  if (bigger == NULL)
    return 0;
  *line = bigger;
  *capacity = grown;
  return 1;
}

int shellbd_read_line(FILE *stream, char **line, size_t *capacity,
                      size_t *length)
{
  size_t n = 0;
  int c;
  /* room for the longest line, a '\r' and the terminating NUL */
  while ((c = getc(stream)) != EOF && c != '\n') {
    if (c == '\0')
      return SHELLBD_LINE_ENUL;
    if (n >= (size_t) SHELLBD_LINE_MAX + 1)
      return SHELLBD_LINE_ETOOLONG;
    if (!grow(line, capacity, n + 2))
      return SHELLBD_LINE_ENOMEM;
    (*line)[n++] = (char) c;
  }
  if (c == EOF) {
    if (ferror(stream))
      return SHELLBD_LINE_EREAD;
    if (n == 0)
      return SHELLBD_LINE_EOF;
  }
  if (n > 0 && (*line)[n - 1] == '\r')
    n--;
  if (n > (size_t) SHELLBD_LINE_MAX)
    return SHELLBD_LINE_ETOOLONG;
  if (!grow(line, capacity, n + 1))
    return SHELLBD_LINE_ENOMEM;
  (*line)[n] = '\0';
  *length = n;
  return SHELLBD_LINE_OK;
}

int shellbd_line_error(shellbd_error *err, int code, const char *name,
                       size_t number)
{
  const int saved = errno;
  switch (code) {
  case SHELLBD_LINE_EREAD:
    if (number <= 1) /* nothing read: a directory, an unreadable device */
      return shellbd_error_set(err, SHELLBD_EIO, "%s: cannot read: %s", name,
                               strerror(saved));
    return shellbd_error_set(err, SHELLBD_EIO, "%s:%zu: read error: %s", name,
                             number, strerror(saved));
  case SHELLBD_LINE_ENUL:
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: a NUL byte: not a text file", name,
                             number);
  case SHELLBD_LINE_ETOOLONG:
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: a line longer than %d bytes (the limit "
                             "of a line): not a text file?", name, number,
                             SHELLBD_LINE_MAX);
  case SHELLBD_LINE_ENOMEM:
    return shellbd_error_set(err, SHELLBD_ENOMEM, "%s:%zu: out of memory",
                             name, number);
  default:
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%s:%zu: line reader: unknown code %d", name,
                             number, code);
  }
}
