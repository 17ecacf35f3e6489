/* tests/testutil.h: helpers shared by the Check suites of tests/.
 *
 * One float comparison, tu_close / ck_assert_close, whose tolerance is always
 * passed in by the caller (each call site says how its tolerance is derived),
 * plus small file helpers for the I/O tests and the common main().
 * Everything is static inline so that each test program stays one file. */
#ifndef SHELLBD_TESTUTIL_H
#define SHELLBD_TESTUTIL_H

#include <check.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

/* |a - b| <= tol, with NaN never close to anything. */
static inline int tu_close(double a, double b, double tol) {
  return !(isnan(a) || isnan(b)) && fabs(a - b) <= tol;
}

#define ck_assert_close(a, b, tol)                                          \
  do {                                                                      \
    double tu_a_ = (a), tu_b_ = (b), tu_t_ = (tol);                         \
    ck_assert_msg(tu_close(tu_a_, tu_b_, tu_t_),                            \
                  "%s = %.17g and %s = %.17g differ by %.3g > tol %.3g",    \
                  #a, tu_a_, #b, tu_b_, fabs(tu_a_ - tu_b_), tu_t_);        \
  } while (0)

/* A fresh private directory under $TMPDIR (or /tmp); the caller removes it
 * with tu_rmdir_all.  dir must hold at least 512 bytes. */
static inline void tu_mkdtemp(char *dir, size_t size) {
  const char *base = getenv("TMPDIR");
  if (base == NULL || base[0] == '\0') base = "/tmp";
  snprintf(dir, size, "%s/shellbd-check-XXXXXX", base);
  ck_assert_msg(mkdtemp(dir) != NULL, "mkdtemp(%s): %s", dir, strerror(errno));
}

/* Number of entries in dir other than . and .. (-1 if it cannot be read). */
static inline int tu_dir_entries(const char *dir) {
  DIR *d = opendir(dir);
  if (d == NULL) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) n++;
  closedir(d);
  return n;
}

/* Removes dir and everything below it. */
static inline void tu_rmdir_all(const char *dir) {
  DIR *d = opendir(dir);
  if (d == NULL) return;
  struct dirent *e;
  char path[1024];
  while ((e = readdir(d)) != NULL) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    int len = snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    if (len < 0 || (size_t)len >= sizeof path) continue;
    struct stat st;
    if (lstat(path, &st) == 0 && S_ISDIR(st.st_mode))
      tu_rmdir_all(path);
    else
      unlink(path);
  }
  closedir(d);
  rmdir(dir);
}

/* Temporary directories of a TCase: tu_root_setup / tu_root_teardown as the
 * unchecked fixture (run in the parent process, so the tree is removed even
 * when a forked test fails), tu_dir_setup / tu_dir_teardown as the checked
 * fixture: tu_dir is a fresh empty directory for each test. */
static char tu_root[512] __attribute__((unused)), tu_dir[768] __attribute__((unused));

static inline void tu_root_setup(void) { tu_mkdtemp(tu_root, sizeof tu_root); }
static inline void tu_root_teardown(void) { tu_rmdir_all(tu_root); }
static inline void tu_dir_setup(void) {
  snprintf(tu_dir, sizeof tu_dir, "%s/test-XXXXXX", tu_root);
  ck_assert_msg(mkdtemp(tu_dir) != NULL, "mkdtemp(%s): %s", tu_dir,
                strerror(errno));
}
static inline void tu_dir_teardown(void) { tu_rmdir_all(tu_dir); }

/* The whole file as a NUL-terminated string (malloc'ed), NULL if unreadable. */
static inline char *tu_slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (f == NULL) return NULL;
  size_t cap = 4096, len = 0;
  char *buf = malloc(cap);
  size_t got;
  while (buf != NULL && (got = fread(buf + len, 1, cap - len - 1, f)) > 0) {
    len += got;
    if (cap - len - 1 == 0) {
      char *bigger = realloc(buf, 2 * cap);
      if (bigger == NULL) { free(buf); buf = NULL; break; }
      buf = bigger;
      cap *= 2;
    }
  }
  fclose(f);
  if (buf != NULL) buf[len] = '\0';
  return buf;
}

/* Writes text to path (replacing it); fails the test on error. */
static inline void tu_write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  ck_assert_msg(f != NULL, "fopen(%s): %s", path, strerror(errno));
  size_t len = strlen(text);
  ck_assert_uint_eq(fwrite(text, 1, len, f), len);
  ck_assert_int_eq(fclose(f), 0);
}

static inline int tu_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* The main() of every test program: runs the suite, EXIT_FAILURE on any
 * failure. */
static inline int tu_run(Suite *s) {
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

#endif
