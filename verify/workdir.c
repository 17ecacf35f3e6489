/* verify/workdir.c: the work directory of a resumable verification group
 * (workdir.h). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "workdir.h"

int verify_workdir_slurp(const char *path, char *buf, size_t size)
{
  FILE *f = fopen(path, "r");
  if (f == NULL)
    return errno == ENOENT ? -1 : -2;
  size_t n = fread(buf, 1, size - 1, f);
  int bad = ferror(f) || !feof(f);
  if (!bad && n == size - 1) {
    int c = fgetc(f);
    bad = c != EOF;
  }
  buf[n] = '\0';
  if (fclose(f) != 0)
    bad = 1;
  return bad ? -2 : 0;
}

int verify_workdir_same_plan(const char *a, const char *b)
{
  for (;;) {
    while (*a == '#')
      a = strchr(a, '\n') ? strchr(a, '\n') + 1 : a + strlen(a);
    while (*b == '#')
      b = strchr(b, '\n') ? strchr(b, '\n') + 1 : b + strlen(b);
    if (*a == '\0' || *b == '\0')
      return *a == *b;
    const char *ea = strchr(a, '\n'), *eb = strchr(b, '\n');
    size_t la = ea ? (size_t) (ea - a) + 1 : strlen(a);
    size_t lb = eb ? (size_t) (eb - b) + 1 : strlen(b);
    if (la != lb || memcmp(a, b, la) != 0)
      return 0;
    a += la;
    b += lb;
  }
}

int verify_workdir_open(const char *dir, const char *plan, char *msg,
                        size_t size)
{
  char path[1100], have[4096];
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
    snprintf(msg, size, "%s: cannot create: %s", dir, strerror(errno));
    return -1;
  }
  snprintf(path, sizeof path, "%s/plan.txt", dir);
  int got = verify_workdir_slurp(path, have, sizeof have);
  if (got == 0) {
    if (!verify_workdir_same_plan(have, plan)) {
      snprintf(msg, size, "%s: plan.txt is another study's (other shells, "
               "tensions or solver parameters); remove the directory to "
               "start afresh", dir);
      return -1;
    }
    return 0;
  }
  if (got == -2) {
    snprintf(msg, size, "%s: cannot read", path);
    return -1;
  }
  char tmp[1200];  /* this process's own: another run may write its plan */
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long) getpid());
  FILE *f = fopen(tmp, "w");
  int bad = f == NULL || fputs(plan, f) == EOF;
  if (f != NULL && fclose(f) != 0)
    bad = 1;
  if (bad || rename(tmp, path) != 0) {
    snprintf(msg, size, "%s: cannot write", path);
    remove(tmp);
    return -1;
  }
  return 0;
}

FILE *verify_workdir_create(const char *path, char *tmp, size_t tmp_size,
                            char *msg, size_t size)
{
  snprintf(tmp, tmp_size, "%s.tmp.%ld", path, (long) getpid());
  FILE *f = fopen(tmp, "w");
  if (f == NULL)
    snprintf(msg, size, "%s: cannot write: %s", tmp, strerror(errno));
  return f;
}

int verify_workdir_commit(FILE *f, const char *tmp, const char *path,
                          char *msg, size_t size)
{
  if (ferror(f) | (fclose(f) != 0) || rename(tmp, path) != 0) {
    snprintf(msg, size, "%s: cannot write", path);
    remove(tmp);
    return -1;
  }
  return 0;
}

void verify_workdir_put_values(FILE *f, const char *key, const double *v,
                               size_t n)
{
  fprintf(f, "%s,%zu", key, n);
  for (size_t i = 0; i < n; i++)
    fprintf(f, ",%.17g", v[i]);
  fputc('\n', f);
}

void verify_workdir_put_flags(FILE *f, const char *key, const int *v,
                              size_t n)
{
  fprintf(f, "%s,%zu", key, n);
  for (size_t i = 0; i < n; i++)
    fprintf(f, ",%d", v[i]);
  fputc('\n', f);
}

int verify_workdir_get_values(char *rest, size_t want, double *d, int *flags)
{
  char *end;
  errno = 0;
  unsigned long n = strtoul(rest, &end, 10);
  if (end == rest || errno != 0 || n != want)
    return -1;
  for (size_t i = 0; i < want; i++) {
    if (*end != ',')
      return -1;
    rest = end + 1;
    if (d != NULL)
      d[i] = strtod(rest, &end);
    else {
      long v = strtol(rest, &end, 10);
      if (v != 0 && v != 1)
        return -1;
      flags[i] = (int) v;
    }
    if (end == rest)
      return -1;
  }
  return strcmp(end, "\n") == 0 ? 0 : -1;
}
