/* cli/validate.h: option helpers shared by the validation commands
 * (export, import, compare, reference; docs/validating.md).  Same
 * conventions as common.h: one line on stderr and CLI_EXIT_USAGE on bad
 * input. */
#ifndef SHELLBD_CLI_VALIDATE_H
#define SHELLBD_CLI_VALIDATE_H

#include <stddef.h>
#include "shellbd/status.h"

/* A comma list "0,0.5,2" or a range "start:step:end" (end included when
 * it is within 1e-9 step of a grid point) of finite numbers, at most max. */
int cli_value_list(const char *cmd, const char *opt, const char *text,
                   double *values, size_t max, size_t *n);

/* A frame of an XYZ file: a 0-based index, "last" (SHELLBD_XYZ_LAST) or,
 * when allow_all, "all" (CLI_FRAME_ALL). */
#define CLI_FRAME_ALL (-2L)

int cli_frame_spec(const char *cmd, const char *opt, const char *text,
                   int allow_all, long *frame);

#endif
