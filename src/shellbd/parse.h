/* shellbd/parse.h: strict number parsing for files and command lines.
 *
 * Every function consumes the whole string (leading/trailing blanks allowed),
 * refuses empty strings, trailing garbage, overflow (errno == ERANGE) and,
 * for doubles, NaN and infinities.  They return SHELLBD_OK or SHELLBD_EINVAL
 * and leave *out untouched on failure. */
#ifndef SHELLBD_PARSE_H
#define SHELLBD_PARSE_H

#include <stddef.h>
#include <stdio.h>

#include "shellbd/status.h"

int shellbd_parse_double(const char *text, double *out);
int shellbd_parse_long(const char *text, long *out);
/* Non-negative integers only ("-1" is refused rather than wrapped). */
int shellbd_parse_size(const char *text, size_t *out);
int shellbd_parse_ulong(const char *text, unsigned long *out);

/* ---- bounded line reading: every text input (networks, CSV tables, line
 * scans, XYZ and bond lists) is read through this, so that memory is
 * bounded by what a file describes and not by its size: a line may hold at
 * most SHELLBD_LINE_MAX bytes (newline excluded; 1 MiB, far above any line
 * shellbd writes), and a NUL byte ends the reading at once (a text file has
 * none; a binary or sparse file is refused at its first NUL, without
 * reading it whole). */
#define SHELLBD_LINE_MAX 1048576

enum {
  SHELLBD_LINE_OK = 1,        /* a line, in *line without its "\n" or "\r\n" */
  SHELLBD_LINE_EOF = 0,       /* end of file, nothing read */
  SHELLBD_LINE_EREAD = -1,    /* the read failed (errno says why) */
  SHELLBD_LINE_ENUL = -2,     /* a NUL byte in the line */
  SHELLBD_LINE_ETOOLONG = -3, /* more than SHELLBD_LINE_MAX bytes */
  SHELLBD_LINE_ENOMEM = -4    /* the line buffer could not grow */
};

/* Reads the next line into *line (grown as getline(3) does; free it after
 * the last call); *length is its length.  Returns one of the codes above;
 * on SHELLBD_LINE_EREAD errno is the read's. */
int shellbd_read_line(FILE *stream, char **line, size_t *capacity,
                      size_t *length);

/* Sets err for a code below SHELLBD_LINE_EOF met on line `number` (1-based)
 * of the file `name`, and returns its status: SHELLBD_EIO for a read error
 * ("NAME: cannot read: Is a directory" on the first line, "NAME:N: read
 * error: <strerror>" after it; call it before anything changes errno),
 * SHELLBD_EFORMAT for a NUL byte or an overlong line, SHELLBD_ENOMEM. */
int shellbd_line_error(shellbd_error *err, int code, const char *name,
                       size_t number);

#endif
