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

shellbd_output *shellbd_output_open(const char *path, shellbd_error *err)
{
  struct stat st;
  if (path == NULL || *path == '\0') {
    shellbd_error_set(err, SHELLBD_EINVAL, "empty output path");
    return NULL;
  }
  if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
    shellbd_error_set(err, SHELLBD_EIO, "%s: is a directory", path);
    return NULL;
  }
  shellbd_output *out = calloc(1, sizeof *out);
  size_t n = strlen(path);
  if (out == NULL || (out->path = malloc(n + 1)) == NULL
      || (out->temporary = malloc(n + 16)) == NULL) {
    if (out != NULL)
      free(out->path);
    free(out);
    shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", path);
    return NULL;
  }
  memcpy(out->path, path, n + 1);
  snprintf(out->temporary, n + 16, "%s.tmp.XXXXXX", path);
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
  if (!failed && rename(out->temporary, out->path) != 0) {
    failed = 1;
    saved_errno = errno;
  }
  if (failed) {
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
  unlink(out->temporary);
  release(out);
}
