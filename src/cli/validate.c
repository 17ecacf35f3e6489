/* cli/validate.c: option helpers of the validation commands (validate.h). */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"
#include "validate.h"

int cli_value_list(const char *cmd, const char *opt, const char *text,
                   double *values, size_t max, size_t *n)
{
  char buffer[4096];
  if (strlen(text) >= sizeof buffer)
    return cli_usage_error(cmd, "%s: list too long", opt);
  strcpy(buffer, text);
  *n = 0;
  if (strchr(buffer, ':') != NULL) {
    char *first = buffer, *second = strchr(buffer, ':');
    *second++ = '\0';
    char *third = strchr(second, ':');
    if (third == NULL)
      return cli_usage_error(cmd, "%s: expected start:step:end, got '%s'",
                             opt, text);
    *third++ = '\0';
    double start, step, end;
    if (shellbd_parse_double(first, &start) != SHELLBD_OK
        || shellbd_parse_double(second, &step) != SHELLBD_OK
        || shellbd_parse_double(third, &end) != SHELLBD_OK || !(step > 0.0)
        || end < start)
      return cli_usage_error(cmd, "%s: expected start:step:end with step > 0 "
                             "and end >= start, got '%s'", opt, text);
    /* k * step from start, not repeated addition: no drift of the grid. */
    double count = floor((end - start) / step + 1e-9) + 1.0;
    if (count > (double) max)
      return cli_usage_error(cmd, "%s: '%s' has %.0f values, at most %zu",
                             opt, text, count, max);
    for (size_t k = 0; k < (size_t) count; k++)
      values[(*n)++] = start + (double) k * step;
    return CLI_EXIT_OK;
  }
  char *save = NULL;
  for (char *tok = strtok_r(buffer, ",", &save); tok != NULL;
       tok = strtok_r(NULL, ",", &save)) {
    if (*n == max)
      return cli_usage_error(cmd, "%s: more than %zu values", opt, max);
    if (shellbd_parse_double(tok, &values[*n]) != SHELLBD_OK)
      return cli_usage_error(cmd, "%s: expected a finite number, got '%s'",
                             opt, tok);
    (*n)++;
  }
  if (*n == 0)
    return cli_usage_error(cmd, "%s: empty list", opt);
  return CLI_EXIT_OK;
}

int cli_frame_spec(const char *cmd, const char *opt, const char *text,
                   int allow_all, long *frame)
{
  if (strcmp(text, "last") == 0) {
    *frame = SHELLBD_XYZ_LAST;
    return CLI_EXIT_OK;
  }
  if (allow_all && strcmp(text, "all") == 0) {
    *frame = CLI_FRAME_ALL;
    return CLI_EXIT_OK;
  }
  long v;
  if (shellbd_parse_long(text, &v) != SHELLBD_OK || v < 0)
    return cli_usage_error(cmd, "%s: expected a frame index >= 0, 'last'%s, "
                           "got '%s'", opt, allow_all ? " or 'all'" : "",
                           text);
  *frame = v;
  return CLI_EXIT_OK;
}

