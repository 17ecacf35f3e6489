/* tests/check_util.c: the utility modules, parse.h, meta.h, output.h, rng.h,
 * status.h and version.h.
 *
 * Decisions pinned here where the headers leave room:
 *  - integers are decimal: "010" is ten (not octal eight) and "0x10" is
 *    refused as trailing garbage; a leading '+' is not tested;
 *  - hexadecimal floating-point text ("0x1p3") is not part of parse.h's
 *    contract and is not tested;
 *  - subnormal doubles are accepted (they are exact values that %.17g
 *    writes, although strtod reports ERANGE for them);
 *  - an unsigned parser refuses "-1" (a value out of its range, i.e. an
 *    overflow), for size_t as parse.h states and for unsigned long too;
 *  - an error message about a file names that file. */
#define _GNU_SOURCE
#include <fcntl.h>
#include <float.h>
#include <limits.h>
#include <stdint.h>
#include <gsl/gsl_rng.h>
#include "shellbd.h"
#include "testutil.h"

/* ------------------------------------------------------------------ parse */

/* A sentinel that no test string parses to, to see that *out is untouched. */
#define SENTINEL 2.385

static const struct { const char *text; double value; } double_ok[] = {
    {"2.5", 2.5},
    {" 2.5 ", 2.5},
    {"\t-7.125\n", -7.125},
    {"1e308", 1e308},
    {"-1e308", -1e308},
    {"2.2250738585072014e-308", 2.2250738585072014e-308}, /* DBL_MIN */
    {"0.1", 0.1},
    {"0.33333333333333331", 1.0 / 3.0},
    {"1e-300", 1e-300},
    {"6.02214076e23", 6.02214076e23},
    {"0", 0.0},
    {"  5e-4", 5e-4},
    /* subnormals are accepted (glibc sets ERANGE for them, but they are
     * exact values %.17g writes; refusing them would break round trips) */
    {"4.9406564584124654e-324", 4.9406564584124654e-324},
    {"2.2250738585072009e-308", 2.2250738585072009e-308},
};

static const char *double_bad[] = {
    "", " ", "\t\n", "1e309", "-1e309", "nan", "NaN", "-nan", "inf", "-inf",
    "INF", "infinity", "3x", "2.5 x", "x", "1,5", "1.5.2", "e5", "--1",
    "2.5e", "1 2",
};

START_TEST(test_parse_double_accepts) {
  for (size_t k = 0; k < sizeof double_ok / sizeof double_ok[0]; k++) {
    double out = SENTINEL;
    ck_assert_msg(shellbd_parse_double(double_ok[k].text, &out) == SHELLBD_OK,
                  "refused \"%s\"", double_ok[k].text);
    /* the decimal text is the correctly rounded double: exact equality */
    ck_assert_msg(out == double_ok[k].value, "\"%s\" -> %.17g",
                  double_ok[k].text, out);
  }
  double out = SENTINEL;
  ck_assert_int_eq(shellbd_parse_double("-0.0", &out), SHELLBD_OK);
  ck_assert_msg(out == 0.0 && signbit(out), "-0.0 lost its sign");
}
END_TEST

START_TEST(test_parse_double_refuses) {
  for (size_t k = 0; k < sizeof double_bad / sizeof double_bad[0]; k++) {
    double out = SENTINEL;
    ck_assert_msg(shellbd_parse_double(double_bad[k], &out) == SHELLBD_EINVAL,
                  "accepted \"%s\"", double_bad[k]);
    ck_assert_msg(out == SENTINEL, "\"%s\" changed *out", double_bad[k]);
  }
}
END_TEST

START_TEST(test_parse_long) {
  static const struct { const char *text; long value; } ok[] = {
      {"42", 42}, {" -17 ", -17}, {"0", 0}, {"010", 10},
      {"9223372036854775807", LONG_MAX}, {"-9223372036854775808", LONG_MIN},
  };
  static const char *bad[] = {
      "", " ", "2.5", "1e3", "3x", "0x10", "x", "9223372036854775808",
      "-9223372036854775809", "1 2", "nan",
  };
  ck_assert_msg(LONG_MAX == 9223372036854775807L, "this table assumes LP64");
  for (size_t k = 0; k < sizeof ok / sizeof ok[0]; k++) {
    long out = 2385;
    ck_assert_msg(shellbd_parse_long(ok[k].text, &out) == SHELLBD_OK,
                  "refused \"%s\"", ok[k].text);
    ck_assert_msg(out == ok[k].value, "\"%s\" -> %ld", ok[k].text, out);
  }
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    long out = 2385;
    ck_assert_msg(shellbd_parse_long(bad[k], &out) == SHELLBD_EINVAL,
                  "accepted \"%s\"", bad[k]);
    ck_assert_msg(out == 2385, "\"%s\" changed *out", bad[k]);
  }
}
END_TEST

START_TEST(test_parse_size) {
  static const struct { const char *text; size_t value; } ok[] = {
      {"2000", 2000}, {" 80 ", 80}, {"0", 0}, {"010", 10},
      {"18446744073709551615", SIZE_MAX},
  };
  static const char *bad[] = {
      "-1", " -1", "-2385", "", "2.5", "1e3", "3x", "0x10",
      "18446744073709551616", "99999999999999999999999", "nan",
  };
  ck_assert_msg(SIZE_MAX == 18446744073709551615ULL, "table assumes 64 bits");
  for (size_t k = 0; k < sizeof ok / sizeof ok[0]; k++) {
    size_t out = 2385;
    ck_assert_msg(shellbd_parse_size(ok[k].text, &out) == SHELLBD_OK,
                  "refused \"%s\"", ok[k].text);
    ck_assert_msg(out == ok[k].value, "\"%s\" -> %zu", ok[k].text, out);
  }
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    size_t out = 2385;
    ck_assert_msg(shellbd_parse_size(bad[k], &out) == SHELLBD_EINVAL,
                  "accepted \"%s\"", bad[k]);
    ck_assert_msg(out == 2385, "\"%s\" changed *out", bad[k]);
  }
}
END_TEST

START_TEST(test_parse_ulong) {
  static const struct { const char *text; unsigned long value; } ok[] = {
      {"57", 57}, {" 4294967296 ", 4294967296UL}, {"0", 0},
      {"18446744073709551615", ULONG_MAX},
  };
  static const char *bad[] = {
      "-1", "", "2.5", "3x", "0x10", "18446744073709551616", "1 2",
  };
  ck_assert_msg(ULONG_MAX == 18446744073709551615UL, "table assumes LP64");
  for (size_t k = 0; k < sizeof ok / sizeof ok[0]; k++) {
    unsigned long out = 2385;
    ck_assert_msg(shellbd_parse_ulong(ok[k].text, &out) == SHELLBD_OK,
                  "refused \"%s\"", ok[k].text);
    ck_assert_msg(out == ok[k].value, "\"%s\" -> %lu", ok[k].text, out);
  }
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    unsigned long out = 2385;
    ck_assert_msg(shellbd_parse_ulong(bad[k], &out) == SHELLBD_EINVAL,
                  "accepted \"%s\"", bad[k]);
    ck_assert_msg(out == 2385, "\"%s\" changed *out", bad[k]);
  }
}
END_TEST

/* ------------------------------------------------------------------- meta */

START_TEST(test_meta_set_get_order) {
  shellbd_meta *m = shellbd_meta_alloc();
  ck_assert_ptr_nonnull(m);
  ck_assert_uint_eq(shellbd_meta_count(m), 0);
  ck_assert_ptr_null(shellbd_meta_get(m, "seed"));
  ck_assert_int_eq(shellbd_meta_set(m, "seed", "57"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(m, "tension", "2.385"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_setf(m, "beads", "%d", 1000), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(m, "note", "x = 1 # not a comment"),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(m, "empty", ""), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_meta_count(m), 5);
  /* replacing keeps the position of the first insertion */
  ck_assert_int_eq(shellbd_meta_set(m, "tension", "600"), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_meta_count(m), 5);
  static const char *keys[] = {"seed", "tension", "beads", "note", "empty"};
  static const char *values[] = {"57", "600", "1000", "x = 1 # not a comment",
                                 ""};
  for (size_t k = 0; k < 5; k++) {
    ck_assert_str_eq(shellbd_meta_key(m, k), keys[k]);
    ck_assert_str_eq(shellbd_meta_value(m, k), values[k]);
    ck_assert_str_eq(shellbd_meta_get(m, keys[k]), values[k]);
  }
  ck_assert_ptr_null(shellbd_meta_get(m, "Seed"));
  ck_assert_ptr_null(shellbd_meta_get(m, "see"));
  /* the value is copied */
  char buf[16] = "abc";
  ck_assert_int_eq(shellbd_meta_set(m, "copied", buf), SHELLBD_OK);
  buf[0] = 'X';
  ck_assert_str_eq(shellbd_meta_get(m, "copied"), "abc");
  shellbd_meta_free(m);
  shellbd_meta_free(NULL);
}
END_TEST

START_TEST(test_meta_refuses) {
  shellbd_meta *m = shellbd_meta_alloc();
  ck_assert_ptr_nonnull(m);
  ck_assert_int_eq(shellbd_meta_set(m, "ok", "1"), SHELLBD_OK);
  static const char *bad_keys[] = {"", "a b", "a=b", "#a", "a#", "a\tb",
                                   " a", "a\n"};
  for (size_t k = 0; k < sizeof bad_keys / sizeof bad_keys[0]; k++)
    ck_assert_msg(shellbd_meta_set(m, bad_keys[k], "v") == SHELLBD_EINVAL,
                  "accepted key \"%s\"", bad_keys[k]);
  ck_assert_int_eq(shellbd_meta_set(m, "key", "two\nlines"), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_meta_set(m, "ok", "a\nb"), SHELLBD_EINVAL);
  /* a refused replacement leaves the old value */
  ck_assert_str_eq(shellbd_meta_get(m, "ok"), "1");
  ck_assert_uint_eq(shellbd_meta_count(m), 1);
  shellbd_meta_free(m);
}
END_TEST

START_TEST(test_meta_set_double_exact) {
  static const double values[] = {1.0 / 3.0, 1e-300, -0.0, 0.1, 2.385,
                                  6.02214076e23, M_PI, -1.7976931348623157e308};
  shellbd_meta *m = shellbd_meta_alloc();
  ck_assert_ptr_nonnull(m);
  for (size_t k = 0; k < sizeof values / sizeof values[0]; k++) {
    char key[16];
    snprintf(key, sizeof key, "v%zu", k);
    ck_assert_int_eq(shellbd_meta_set_double(m, key, values[k]), SHELLBD_OK);
    double back = strtod(shellbd_meta_get(m, key), NULL);
    ck_assert_msg(memcmp(&back, &values[k], sizeof back) == 0,
                  "%.17g written as \"%s\"", values[k], shellbd_meta_get(m, key));
  }
  shellbd_meta_free(m);
}
END_TEST

START_TEST(test_meta_parse_line) {
  shellbd_meta *m = shellbd_meta_alloc();
  ck_assert_ptr_nonnull(m);
  ck_assert_int_eq(shellbd_meta_parse_line(m, "seed = 57\n"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_parse_line(m, "dt=5e-4"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_parse_line(m, "label =  two words   \n"),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_parse_line(m, "expr = a=b"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_parse_line(m, "seed = 58"), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_meta_count(m), 4);
  ck_assert_str_eq(shellbd_meta_key(m, 0), "seed");
  ck_assert_str_eq(shellbd_meta_get(m, "seed"), "58");
  ck_assert_str_eq(shellbd_meta_get(m, "dt"), "5e-4");
  ck_assert_str_eq(shellbd_meta_get(m, "label"), "two words");
  /* the split is at the first '=' since keys cannot contain one */
  ck_assert_str_eq(shellbd_meta_get(m, "expr"), "a=b");
  static const char *bad[] = {"no equals sign", "= value", "a b = c",
                              "#x = 1", "\n", ""};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
    ck_assert_msg(shellbd_meta_parse_line(m, bad[k]) == SHELLBD_EFORMAT,
                  "accepted line \"%s\"", bad[k]);
  ck_assert_uint_eq(shellbd_meta_count(m), 4);
  shellbd_meta_free(m);
}
END_TEST

START_TEST(test_meta_clone_deep) {
  shellbd_meta *m = shellbd_meta_alloc();
  ck_assert_ptr_nonnull(m);
  ck_assert_int_eq(shellbd_meta_set(m, "b", "2"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(m, "a", "1"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(m, "c", "3"), SHELLBD_OK);
  shellbd_meta *c = shellbd_meta_clone(m);
  ck_assert_ptr_nonnull(c);
  ck_assert_uint_eq(shellbd_meta_count(c), 3);
  ck_assert_int_eq(shellbd_meta_set(m, "a", "changed"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(m, "d", "4"), SHELLBD_OK);
  shellbd_meta_free(m);  /* the clone must not share storage */
  ck_assert_uint_eq(shellbd_meta_count(c), 3);
  ck_assert_str_eq(shellbd_meta_key(c, 0), "b");
  ck_assert_str_eq(shellbd_meta_key(c, 1), "a");
  ck_assert_str_eq(shellbd_meta_key(c, 2), "c");
  ck_assert_str_eq(shellbd_meta_get(c, "a"), "1");
  ck_assert_ptr_null(shellbd_meta_get(c, "d"));
  shellbd_meta *e = shellbd_meta_alloc();
  shellbd_meta *ec = shellbd_meta_clone(e);
  ck_assert_ptr_nonnull(ec);
  ck_assert_uint_eq(shellbd_meta_count(ec), 0);
  shellbd_meta_free(e);
  shellbd_meta_free(ec);
  shellbd_meta_free(c);
}
END_TEST

START_TEST(test_meta_write) {
  shellbd_meta *m = shellbd_meta_alloc();
  ck_assert_ptr_nonnull(m);
  ck_assert_int_eq(shellbd_meta_set(m, "seed", "57"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(m, "kT", "0.001"), SHELLBD_OK);
  char *text = NULL;
  size_t len = 0;
  FILE *s = open_memstream(&text, &len);
  ck_assert_ptr_nonnull(s);
  ck_assert_int_eq(shellbd_meta_write(s, m, "# "), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_write(s, m, ""), SHELLBD_OK);
  ck_assert_int_eq(fclose(s), 0);
  ck_assert_str_eq(text, "# seed = 57\n# kT = 0.001\nseed = 57\nkT = 0.001\n");
  free(text);

  /* a write that fails: unbuffered /dev/full fails at the first fprintf */
  FILE *full = fopen("/dev/full", "w");
  if (full != NULL) {
    setvbuf(full, NULL, _IONBF, 0);
    ck_assert_int_eq(shellbd_meta_write(full, m, "# "), SHELLBD_EIO);
    fclose(full);
  }
  /* a stream opened for reading only refuses every write */
  FILE *ro = fopen("/dev/null", "r");
  ck_assert_ptr_nonnull(ro);
  ck_assert_int_eq(shellbd_meta_write(ro, m, "# "), SHELLBD_EIO);
  fclose(ro);
  shellbd_meta_free(m);
}
END_TEST

/* ----------------------------------------------------------------- output */

#define tmpdir tu_dir  /* a fresh directory per test (testutil.h) */

static void write_via_output(const char *path, const char *text, int commit,
                             int expect) {
  shellbd_error err = {0};
  shellbd_output *out = shellbd_output_open(path, &err);
  ck_assert_msg(out != NULL, "open %s: %s", path, err.message);
  FILE *s = shellbd_output_stream(out);
  ck_assert_ptr_nonnull(s);
  ck_assert_int_ge(fputs(text, s), 0);
  if (commit) {
    int status = shellbd_output_commit(out, &err);
    ck_assert_msg(status == expect, "commit %s: status %d (%s)", path, status,
                  err.message);
  } else {
    shellbd_output_abort(out);
  }
}

START_TEST(test_output_commit) {
  char path[1024];
  snprintf(path, sizeof path, "%s/result.txt", tmpdir);
  write_via_output(path, "extension 2.385\n", 1, SHELLBD_OK);
  char *text = tu_slurp(path);
  ck_assert_ptr_nonnull(text);
  ck_assert_str_eq(text, "extension 2.385\n");
  free(text);
  /* the temporary was renamed, not left beside the result */
  ck_assert_int_eq(tu_dir_entries(tmpdir), 1);
  /* a second commit replaces the file */
  write_via_output(path, "second\n", 1, SHELLBD_OK);
  text = tu_slurp(path);
  ck_assert_str_eq(text, "second\n");
  free(text);
  ck_assert_int_eq(tu_dir_entries(tmpdir), 1);
}
END_TEST

START_TEST(test_output_abort) {
  char path[1024];
  snprintf(path, sizeof path, "%s/never.txt", tmpdir);
  write_via_output(path, "lost\n", 0, 0);
  ck_assert(!tu_exists(path));
  ck_assert_int_eq(tu_dir_entries(tmpdir), 0);
  shellbd_output_abort(NULL);

  /* an existing file is untouched by an aborted replacement, and also while
   * the replacement is being written */
  snprintf(path, sizeof path, "%s/keep.txt", tmpdir);
  tu_write_file(path, "old contents\n");
  shellbd_error err = {0};
  shellbd_output *out = shellbd_output_open(path, &err);
  ck_assert_ptr_nonnull(out);
  fputs("new contents\n", shellbd_output_stream(out));
  fflush(shellbd_output_stream(out));
  char *text = tu_slurp(path);
  ck_assert_str_eq(text, "old contents\n");
  free(text);
  shellbd_output_abort(out);
  text = tu_slurp(path);
  ck_assert_str_eq(text, "old contents\n");
  free(text);
  ck_assert_int_eq(tu_dir_entries(tmpdir), 1);
}
END_TEST

START_TEST(test_output_open_fails) {
  char path[1024];
  shellbd_error err = {0};
  snprintf(path, sizeof path, "%s/no-such-dir/out.txt", tmpdir);
  ck_assert_ptr_null(shellbd_output_open(path, &err));
  ck_assert_int_ne(err.status, SHELLBD_OK);
  ck_assert_msg(strstr(err.message, "no-such-dir") != NULL,
                "message does not name the file: \"%s\"", err.message);

  /* the destination is a directory */
  memset(&err, 0, sizeof err);
  ck_assert_ptr_null(shellbd_output_open(tmpdir, &err));
  ck_assert_int_ne(err.status, SHELLBD_OK);
  ck_assert_msg(err.message[0] != '\0', "no message");
  snprintf(path, sizeof path, "%s/sub", tmpdir);
  ck_assert_int_eq(mkdir(path, 0700), 0);
  memset(&err, 0, sizeof err);
  ck_assert_ptr_null(shellbd_output_open(path, &err));
  ck_assert_int_ne(err.status, SHELLBD_OK);
  ck_assert_msg(strstr(err.message, "sub") != NULL,
                "message does not name the file: \"%s\"", err.message);
  ck_assert_int_eq(tu_dir_entries(path), 0);
  ck_assert_int_eq(tu_dir_entries(tmpdir), 1);
  /* err may be NULL */
  ck_assert_ptr_null(shellbd_output_open(path, NULL));
}
END_TEST

/* A write error detected at commit: the descriptor under the stream is
 * replaced by /dev/full (every write fails with ENOSPC), so the data still
 * in the stream's buffer cannot be flushed. */
START_TEST(test_output_write_error) {
  int full = open("/dev/full", O_WRONLY);
  if (full < 0) full = open("/dev/null", O_RDONLY); /* EBADF on write */
  ck_assert_int_ge(full, 0);
  char path[1024];
  snprintf(path, sizeof path, "%s/keep.txt", tmpdir);
  tu_write_file(path, "old contents\n");
  shellbd_error err = {0};
  shellbd_output *out = shellbd_output_open(path, &err);
  ck_assert_ptr_nonnull(out);
  FILE *s = shellbd_output_stream(out);
  fputs("new contents\n", s);
  ck_assert_int_ge(dup2(full, fileno(s)), 0);
  close(full);
  ck_assert_int_eq(shellbd_output_commit(out, &err), SHELLBD_EIO);
  ck_assert_msg(err.message[0] != '\0', "no message");
  char *text = tu_slurp(path);
  ck_assert_str_eq(text, "old contents\n");
  free(text);
  /* the temporary is removed */
  ck_assert_int_eq(tu_dir_entries(tmpdir), 1);
}
END_TEST

/* The rename fails: a non-empty directory appears at the destination while
 * the temporary is written (rename(2) of a file onto a directory fails). */
START_TEST(test_output_rename_error) {
  char path[1024], inner[1100];
  snprintf(path, sizeof path, "%s/target", tmpdir);
  shellbd_error err = {0};
  shellbd_output *out = shellbd_output_open(path, &err);
  ck_assert_ptr_nonnull(out);
  fputs("data\n", shellbd_output_stream(out));
  ck_assert_int_eq(mkdir(path, 0700), 0);
  snprintf(inner, sizeof inner, "%s/inside", path);
  tu_write_file(inner, "x\n");
  ck_assert_int_eq(shellbd_output_commit(out, &err), SHELLBD_EIO);
  ck_assert_msg(err.message[0] != '\0', "no message");
  ck_assert_int_eq(tu_dir_entries(path), 1);
  ck_assert_int_eq(tu_dir_entries(tmpdir), 1);  /* temporary removed */
}
END_TEST

/* -------------------------------------------------------------------- rng */

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return (x > y) - (x < y);
}

START_TEST(test_seed_derive) {
  enum { n = 2000 };
  ck_assert(shellbd_seed_derive(57, "shell/3") ==
            shellbd_seed_derive(57, "shell/3"));
  ck_assert(shellbd_seed_derive(57, "shell/3") !=
            shellbd_seed_derive(57, "shell/4"));
  ck_assert(shellbd_seed_derive(57, "shell/3") !=
            shellbd_seed_derive(58, "shell/3"));
  ck_assert(shellbd_seed_derive(0, "") != shellbd_seed_derive(0, "a"));
  /* distinct keys -> distinct seeds; distinct masters -> distinct seeds.
   * A 64-bit hash collides among 2000 values with probability ~1e-13. */
  static uint64_t s[2 * n];
  for (int k = 0; k < n; k++) {
    char key[32];
    snprintf(key, sizeof key, "shell/%d", k);
    s[k] = shellbd_seed_derive(57, key);
    s[n + k] = shellbd_seed_derive((uint64_t)k + 1000, "tension/600");
  }
  qsort(s, 2 * n, sizeof s[0], cmp_u64);
  for (int k = 1; k < 2 * n; k++)
    ck_assert_msg(s[k] != s[k - 1], "collision at %d", k);
  /* consecutive masters give decorrelated seeds: the low bits of derived
   * seeds of masters 0..n-1 are balanced (a binomial(n, 1/2) count of set
   * lowest bits, 5 standard deviations = 5 sqrt(n)/2 = 112) */
  int ones = 0;
  for (int k = 0; k < n; k++) ones += (int)(shellbd_seed_derive((uint64_t)k, "x") & 1u);
  ck_assert_int_lt(abs(ones - n / 2), 112);
}
END_TEST

START_TEST(test_seed_for_gsl) {
  static const uint64_t edge[] = {0, 1, 0xffffffffULL, 0x100000000ULL,
                                  0xffffffff00000000ULL, UINT64_MAX,
                                  0x8000000000000000ULL};
  for (size_t k = 0; k < sizeof edge / sizeof edge[0]; k++) {
    unsigned long g = shellbd_seed_for_gsl(edge[k]);
    ck_assert_msg(g != 0, "seed %llx folds to 0", (unsigned long long)edge[k]);
    ck_assert(g == shellbd_seed_for_gsl(edge[k]));
  }
  for (uint64_t k = 0; k < 5000; k++)
    ck_assert(shellbd_seed_for_gsl(shellbd_seed_derive(k, "fold")) != 0);
  ck_assert(shellbd_seed_for_gsl(shellbd_seed_derive(1, "a")) !=
            shellbd_seed_for_gsl(shellbd_seed_derive(1, "b")));
}
END_TEST

START_TEST(test_rng_alloc) {
  shellbd_error err = {0};
  gsl_rng *a = shellbd_rng_alloc("mt19937", 2385, &err);
  ck_assert_ptr_nonnull(a);
  ck_assert_str_eq(gsl_rng_name(a), "mt19937");
  gsl_rng *b = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(b, 2385);
  for (int k = 0; k < 100; k++) ck_assert(gsl_rng_get(a) == gsl_rng_get(b));
  gsl_rng_free(a);
  gsl_rng_free(b);

  a = shellbd_rng_alloc(SHELLBD_RNG_DEFAULT, 7, &err);
  ck_assert_ptr_nonnull(a);
  ck_assert_str_eq(gsl_rng_name(a), "mt19937");
  gsl_rng_free(a);

  a = shellbd_rng_alloc("taus2", 7, &err);
  ck_assert_ptr_nonnull(a);
  ck_assert_str_eq(gsl_rng_name(a), "taus2");
  gsl_rng_free(a);

  memset(&err, 0, sizeof err);
  ck_assert_ptr_null(shellbd_rng_alloc("no-such-generator", 7, &err));
  ck_assert_int_ne(err.status, SHELLBD_OK);
  ck_assert_msg(strstr(err.message, "no-such-generator") != NULL,
                "message does not name the generator: \"%s\"", err.message);
  ck_assert_ptr_null(shellbd_rng_alloc("", 7, &err));
  ck_assert_ptr_null(shellbd_rng_alloc("no-such-generator", 7, NULL));
}
END_TEST

/* ----------------------------------------------------------------- status */

START_TEST(test_status) {
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_error_set(&err, SHELLBD_EFORMAT, "line %d: %s", 12,
                                     "bonds"),
                   SHELLBD_EFORMAT);
  ck_assert_int_eq(err.status, SHELLBD_EFORMAT);
  ck_assert_str_eq(err.message, "line 12: bonds");
  shellbd_error_prefix(&err, "shell.net");
  ck_assert_str_eq(err.message, "shell.net: line 12: bonds");
  ck_assert_int_eq(shellbd_error_set(NULL, SHELLBD_EIO, "x"), SHELLBD_EIO);
  shellbd_error_prefix(NULL, "x");
  /* an overlong message is truncated, not overrun */
  char longtext[2000];
  memset(longtext, 'q', sizeof longtext - 1);
  longtext[sizeof longtext - 1] = '\0';
  shellbd_error_set(&err, SHELLBD_EINVAL, "%s", longtext);
  ck_assert_uint_lt(strlen(err.message), sizeof err.message);
  shellbd_error_prefix(&err, longtext);
  ck_assert_uint_lt(strlen(err.message), sizeof err.message);
  for (int s = SHELLBD_OK; s <= SHELLBD_ESOLVER + 1; s++) {
    ck_assert_ptr_nonnull(shellbd_strerror(s));
    ck_assert_uint_gt(strlen(shellbd_strerror(s)), 0);
  }
  ck_assert_ptr_nonnull(shellbd_strerror(-2385));
  ck_assert_str_ne(shellbd_strerror(SHELLBD_EIO), shellbd_strerror(SHELLBD_EFORMAT));

  const char *v = shellbd_version();
  ck_assert_ptr_nonnull(v);
  int a, b, c, used = 0;
  ck_assert_msg(sscanf(v, "%d.%d.%d%n", &a, &b, &c, &used) == 3 &&
                    v[used] == '\0',
                "version \"%s\" is not major.minor.patch", v);
}
END_TEST

static Suite *util_suite(void) {
  Suite *s = suite_create("util");
  TCase *tc = tcase_create("parse");
  tcase_add_test(tc, test_parse_double_accepts);
  tcase_add_test(tc, test_parse_double_refuses);
  tcase_add_test(tc, test_parse_long);
  tcase_add_test(tc, test_parse_size);
  tcase_add_test(tc, test_parse_ulong);
  suite_add_tcase(s, tc);

  tc = tcase_create("meta");
  tcase_add_test(tc, test_meta_set_get_order);
  tcase_add_test(tc, test_meta_refuses);
  tcase_add_test(tc, test_meta_set_double_exact);
  tcase_add_test(tc, test_meta_parse_line);
  tcase_add_test(tc, test_meta_clone_deep);
  tcase_add_test(tc, test_meta_write);
  suite_add_tcase(s, tc);

  tc = tcase_create("output");
  tcase_add_unchecked_fixture(tc, tu_root_setup, tu_root_teardown);
  tcase_add_checked_fixture(tc, tu_dir_setup, tu_dir_teardown);
  tcase_add_test(tc, test_output_commit);
  tcase_add_test(tc, test_output_abort);
  tcase_add_test(tc, test_output_open_fails);
  tcase_add_test(tc, test_output_write_error);
  tcase_add_test(tc, test_output_rename_error);
  suite_add_tcase(s, tc);

  tc = tcase_create("rng");
  tcase_add_test(tc, test_seed_derive);
  tcase_add_test(tc, test_seed_for_gsl);
  tcase_add_test(tc, test_rng_alloc);
  suite_add_tcase(s, tc);

  tc = tcase_create("status");
  tcase_add_test(tc, test_status);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(util_suite()); }
