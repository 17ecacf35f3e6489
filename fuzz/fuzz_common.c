/* fuzz/fuzz_common.c: the helpers of fuzz/fuzz.h. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "fuzz.h"

void fuzz_setup(void)
{
  setenv("SHELLBD_MEMORY_LIMIT", FUZZ_MEMORY_LIMIT, 1);
}

int fuzz_stream_open(fuzz_stream *s, const uint8_t *data, size_t size)
{
  s->copy = malloc(size > 0 ? size : 1);
  s->stream = NULL;
  if (s->copy == NULL)
    return -1;
  if (size > 0)
    memcpy(s->copy, data, size);
  s->stream = fmemopen(s->copy, size, "r");
  if (s->stream == NULL) {
    free(s->copy);
    s->copy = NULL;
    return -1;
  }
  return 0;
}

void fuzz_stream_close(fuzz_stream *s)
{
  if (s->stream != NULL)
    fclose(s->stream);
  free(s->copy);
  s->stream = NULL;
  s->copy = NULL;
}

int fuzz_file_open(fuzz_file *f, const uint8_t *data, size_t size)
{
  f->fd = memfd_create("shellbd-fuzz", 0);
  if (f->fd < 0)
    return -1;
  size_t done = 0;
  while (done < size) {
    ssize_t n = write(f->fd, data + done, size - done);
    if (n <= 0) {
      close(f->fd);
      f->fd = -1;
      return -1;
    }
    done += (size_t) n;
  }
  snprintf(f->path, sizeof f->path, "/proc/self/fd/%d", f->fd);
  return 0;
}

void fuzz_file_close(fuzz_file *f)
{
  if (f->fd >= 0)
    close(f->fd);
  f->fd = -1;
}

void fuzz_fail(const char *target, const char *what)
{
  fprintf(stderr, "fuzz %s: %s\n", target, what);
  abort();
}
