/* shellbd/status.h: status codes and the error record every fallible call fills.
 *
 * Library functions return an int status (SHELLBD_OK = 0 on success) and, when
 * given a non-NULL shellbd_error, write a one-line human-readable message into
 * it.  The library never prints and never exits; the caller decides.
 *
 * The _alloc convention: every shellbd_<module>_alloc returns the new
 * object, or NULL on failure.  One whose failure can have a cause other
 * than memory or a size (a name, a parameter, what a network holds) takes a
 * shellbd_error *err as its last argument (NULL allowed) and names the
 * cause there, so that a bad parameter is never reported as a lack of
 * memory; one that can fail only for memory or a documented size (0, or too
 * large for the workspace) takes none, and its NULL means that.  A
 * function that fills a caller's struct instead returns a status (e.g.
 * shellbd_export_bond_types_alloc). */
#ifndef SHELLBD_STATUS_H
#define SHELLBD_STATUS_H

#include <stddef.h>

enum {
  SHELLBD_OK = 0,
  SHELLBD_EINVAL = 1,   /* an argument or parameter out of range */
  SHELLBD_ENOMEM = 2,   /* an allocation failed (or would exceed a limit) */
  SHELLBD_EIO = 3,      /* open, write, close or rename failed */
  SHELLBD_EFORMAT = 4,  /* a malformed input file */
  SHELLBD_EBLOWUP = 5,  /* a non-finite coordinate or an oversized BD step */
  SHELLBD_ENOCONV = 6,  /* an iterative solver did not converge */
  SHELLBD_ESOLVER = 7   /* an external solver (SUNDIALS, GSL) reported an error */
};

/* message: one line, no trailing newline.  status: the code last set. */
typedef struct {
  int status;
  char message[512];
} shellbd_error;

/* Record status and a printf-style message in err (a no-op when err is NULL).
 * Returns status, so that `return shellbd_error_set(err, ...)` reads well. */
int shellbd_error_set(shellbd_error *err, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Prepend "context: " to the message already in err (no-op for NULL). */
void shellbd_error_prefix(shellbd_error *err, const char *context);

/* A static English name for a status code ("invalid argument", ...). */
const char *shellbd_strerror(int status);

#endif
