/* fuzz/fuzz_numbers.c: the strict number parsers behind every numeric
 * field and argument (shellbd_parse_double, _long, _size, _ulong; the
 * CLI's option parsers add a range check to them), the step count of a
 * duration (shellbd_trajectory_steps, behind `run --time`) and
 * shellbd_units_parse.  Each input line is one text.
 *
 * Promises checked against the C library as reference: an accepted double
 * is finite, decimal (no 'x': hexadecimal is refused) and is strtod's
 * value; an accepted integer is strtol's or
 * strtoull's and its text (blanks aside) is digits only, with a sign only
 * for _long; a refused text leaves the output untouched; a step count is
 * between 1 and 2^53. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "shellbd.h"

/* The text without surrounding blanks is [sign] digits. */
static int integer_text(const char *text, int sign_allowed)
{
  const char *p = text;
  while (isspace((unsigned char) *p))
    p++;
  if (sign_allowed && (*p == '+' || *p == '-'))
    p++;
  if (!isdigit((unsigned char) *p))
    return 0;
  while (isdigit((unsigned char) *p))
    p++;
  while (isspace((unsigned char) *p))
    p++;
  return *p == '\0';
}

static void library_parsers(const char *text)
{
  const double sentinel = 2.385;
  double d = sentinel;
  if (shellbd_parse_double(text, &d) == SHELLBD_OK) {
    if (!isfinite(d) || d != strtod(text, NULL))
      fuzz_fail("numbers", "parse_double accepted a value strtod disagrees with");
    if (strchr(text, 'x') != NULL || strchr(text, 'X') != NULL)
      fuzz_fail("numbers", "parse_double accepted a hexadecimal number");
  } else if (memcmp(&d, &sentinel, sizeof d) != 0) {
    fuzz_fail("numbers", "parse_double changed *out on failure");
  }

  long l = -7;
  if (shellbd_parse_long(text, &l) == SHELLBD_OK) {
    if (!integer_text(text, 1) || l != strtol(text, NULL, 10))
      fuzz_fail("numbers", "parse_long accepted a non-integer");
  } else if (l != -7) {
    fuzz_fail("numbers", "parse_long changed *out on failure");
  }

  size_t z = 7;
  if (shellbd_parse_size(text, &z) == SHELLBD_OK) {
    if (!integer_text(text, 0) || z != (size_t) strtoull(text, NULL, 10))
      fuzz_fail("numbers", "parse_size accepted a non-integer");
  } else if (z != 7) {
    fuzz_fail("numbers", "parse_size changed *out on failure");
  }

  unsigned long u = 7;
  if (shellbd_parse_ulong(text, &u) == SHELLBD_OK) {
    if (!integer_text(text, 0) || u != strtoul(text, NULL, 10))
      fuzz_fail("numbers", "parse_ulong accepted a non-integer");
  } else if (u != 7) {
    fuzz_fail("numbers", "parse_ulong changed *out on failure");
  }

  for (int q = SHELLBD_UNITS_LENGTH; q <= SHELLBD_UNITS_VISCOSITY; q++) {
    double si;
    shellbd_error err = { 0 };
    if (shellbd_units_parse(text, q, &si, &err) == SHELLBD_OK
        && !(si > 0 && isfinite(si)))
      fuzz_fail("numbers", "units_parse accepted a non-positive value");
  }
}

/* A positive duration against the default step, as `run --time` counts
 * it. */
static void step_count(const char *text)
{
  double t;
  if (shellbd_parse_double(text, &t) != SHELLBD_OK || !(t > 0))
    return;
  unsigned long long steps = 7;
  shellbd_error err = { 0 };
  if (shellbd_trajectory_steps(t, SHELLBD_DT_DEFAULT, 0, &steps, &err)
      == SHELLBD_OK) {
    if (steps < 1 || (double) steps > 9007199254740992.0)
      fuzz_fail("numbers", "trajectory_steps returned an impossible count");
  } else if (steps != 7) {
    fuzz_fail("numbers", "trajectory_steps changed *steps on failure");
  }
}

static int fuzz_numbers(const uint8_t *data, size_t size)
{
  char *text = malloc(size + 1);
  if (text == NULL)
    return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  for (char *line = text; line <= text + size;) {
    char *end = line;
    while (end < text + size && *end != '\n' && *end != '\0')
      end++;
    *end = '\0';
    library_parsers(line);
    step_count(line);
    line = end + 1;
  }
  free(text);
  return 0;
}

SHELLBD_FUZZ_ENTRY(numbers)
