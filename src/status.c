/* status.c: the error record of shellbd/status.h. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "shellbd/status.h"

int shellbd_error_set(shellbd_error *err, int status, const char *fmt, ...)
{
  if (err != NULL) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    err->status = status;
  }
  return status;
}

void shellbd_error_prefix(shellbd_error *err, const char *context)
{
  if (err == NULL || context == NULL)
    return;
  /* Shift the message right and copy "context: " in front, truncating the
   * old message at the end of the buffer. */
  size_t capacity = sizeof err->message;
  size_t head = strlen(context) + 2;
  if (head >= capacity)
    head = capacity - 1;
  size_t old = strnlen(err->message, capacity - 1);
  if (old > capacity - 1 - head)
    old = capacity - 1 - head;
  memmove(err->message + head, err->message, old);
  err->message[head + old] = '\0';
  memcpy(err->message, context, head >= 2 ? head - 2 : 0);
  if (head >= 2)
    memcpy(err->message + head - 2, ": ", 2);
}

const char *shellbd_strerror(int status)
{
  switch (status) {
  case SHELLBD_OK: return "success";
  case SHELLBD_EINVAL: return "invalid argument";
  case SHELLBD_ENOMEM: return "out of memory";
  case SHELLBD_EIO: return "input/output error";
  case SHELLBD_EFORMAT: return "malformed input";
  case SHELLBD_EBLOWUP: return "numerical blow-up";
  case SHELLBD_ENOCONV: return "no convergence";
  case SHELLBD_ESOLVER: return "solver failure";
  default: return "unknown status";
  }
}
