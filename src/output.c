/* output.c: atomic output files (shellbd/output.h).  The temporary lives in
 * the destination's directory so that rename(2) is atomic. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "shellbd/output.h"

struct shellbd_output {
  FILE *stream;
  char *path;
  char *temporary;
};

/* A destination that is not a regular file (/dev/null, /dev/stdout, a FIFO)
 * is written in place: renaming a temporary over it would replace the
 * device node (as root) or fail, and atomicity means nothing for it.
 * temporary stays NULL. */
static shellbd_output *open_direct(const char *path, shellbd_error *err)
{
  shellbd_output *out = calloc(1, sizeof *out);
  size_t n = strlen(path);
  if (out == NULL || (out->path = malloc(n + 1)) == NULL) {
    free(out);
    shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", path);
    return NULL;
  }
  memcpy(out->path, path, n + 1);
  if ((out->stream = fopen(path, "w")) == NULL) {
    shellbd_error_set(err, SHELLBD_EIO, "%s: cannot open: %s", path,
                      strerror(errno));
    free(out->path);
    free(out);
    return NULL;
  }
  return out;
}

shellbd_output *shellbd_output_open(const char *path, shellbd_error *err)
{
  struct stat st;
  if (path == NULL || *path == '\0') {
    shellbd_error_set(err, SHELLBD_EINVAL, "empty output path");
    return NULL;
  }
  int exists = stat(path, &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) {
    shellbd_error_set(err, SHELLBD_EIO, "%s: is a directory", path);
    return NULL;
  }
  if (exists && !S_ISREG(st.st_mode))
    return open_direct(path, err);
  /* A symbolic link to a file: replace the file it names, keep the link. */
  char *resolved = NULL;
  struct stat lst;
  if (exists && lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)
      && (resolved = realpath(path, NULL)) != NULL)
    path = resolved;
  shellbd_output *out = calloc(1, sizeof *out);
  size_t n = strlen(path);
  if (out == NULL || (out->path = malloc(n + 1)) == NULL
      || (out->temporary = malloc(n + 16)) == NULL) {
    if (out != NULL)
      free(out->path);
    free(out);
    shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", path);
    free(resolved);
    return NULL;
  }
  memcpy(out->path, path, n + 1);
  snprintf(out->temporary, n + 16, "%s.tmp.XXXXXX", path);
  free(resolved);
  path = out->path;
  int fd = mkstemp(out->temporary);
  if (fd < 0) {
    shellbd_error_set(err, SHELLBD_EIO, "%s: cannot create: %s", path,
                      strerror(errno));
    free(out->temporary);
    free(out->path);
    free(out);
    return NULL;
  }
  /* mkstemp creates mode 0600; results are ordinary files. */
  mode_t mask = umask(0);
  umask(mask);
  if (fchmod(fd, 0666 & ~mask) != 0 || (out->stream = fdopen(fd, "w")) == NULL) {
    shellbd_error_set(err, SHELLBD_EIO, "%s: cannot open: %s", path,
                      strerror(errno));
    close(fd);
    unlink(out->temporary);
    free(out->temporary);
    free(out->path);
    free(out);
    return NULL;
  }
  return out;
}

FILE *shellbd_output_stream(shellbd_output *out)
{
  return out->stream;
}

const char *shellbd_output_temporary(const shellbd_output *out)
{
  return out->temporary;
}

static void release(shellbd_output *out)
{
  free(out->temporary);
  free(out->path);
  free(out);
}

int shellbd_output_commit(shellbd_output *out, shellbd_error *err)
{
  if (out == NULL)
    return shellbd_error_set(err, SHELLBD_EINVAL, "no output to commit");
  int failed = ferror(out->stream);
  int saved_errno = errno;
  if (fflush(out->stream) != 0) {
    failed = 1;
    saved_errno = errno;
  }
  if (fclose(out->stream) != 0 && !failed) {
    failed = 1;
    saved_errno = errno;
  }
  if (!failed && out->temporary != NULL
      && rename(out->temporary, out->path) != 0) {
    failed = 1;
    saved_errno = errno;
  }
  if (failed) {
    if (out->temporary != NULL)
      unlink(out->temporary);
    shellbd_error_set(err, SHELLBD_EIO, "%s: write failed: %s", out->path,
                      strerror(saved_errno));
    release(out);
    return SHELLBD_EIO;
  }
  release(out);
  return SHELLBD_OK;
}

void shellbd_output_abort(shellbd_output *out)
{
  if (out == NULL)
    return;
  fclose(out->stream);
  if (out->temporary != NULL)
    unlink(out->temporary);
  release(out);
}
