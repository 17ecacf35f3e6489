/* tests/check_fuzz_regressions.c: every input that ever crashed or hung a
 * fuzz target (tests/fuzz-regressions/<target>/), and every seed of the
 * corpus (fuzz/corpus/<target>/), replayed through the target's own code
 * (fuzz/fuzz_<target>.c, compiled here without libFuzzer).  A target
 * aborts on a broken promise of the API, so a replay passes when the
 * target returns; under tests/sanitize.sh AddressSanitizer and UBSan watch
 * it too.  Inputs are files named after what they provoked; see
 * docs/robustness.md for the list and the fix of each. */
#include "fuzz.h"
#include "testutil.h"

typedef int (*fuzz_fn)(const uint8_t *data, size_t size);

typedef struct {
  const char *name;
  fuzz_fn fn;
} target;

static const target targets[] = {
  { "network", shellbd_fuzz_network },   { "table", shellbd_fuzz_table },
  { "curves", shellbd_fuzz_curves },     { "meta", shellbd_fuzz_meta },
  { "numbers", shellbd_fuzz_numbers },   { "linescan", shellbd_fuzz_linescan },
  { "checkpoint", shellbd_fuzz_checkpoint }, { "plan", shellbd_fuzz_plan },
  { "manifest", shellbd_fuzz_manifest },
};
enum { N_TARGETS = sizeof targets / sizeof targets[0] };

static const char *source_dir(void)
{
  const char *s = getenv("srcdir");
  return s != NULL && *s != '\0' ? s : ".";
}

static int compare_names(const void *a, const void *b)
{
  return strcmp(*(char *const *) a, *(char *const *) b);
}

static int read_all(const char *path, uint8_t **data, size_t *size)
{
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return -1;
  size_t capacity = 4096, n = 0;
  uint8_t *buffer = malloc(capacity);
  size_t got;
  while (buffer != NULL && (got = fread(buffer + n, 1, capacity - n, f)) > 0) {
    n += got;
    if (n == capacity) {
      uint8_t *grown = realloc(buffer, 2 * capacity);
      if (grown == NULL) {
        free(buffer);
        buffer = NULL;
        break;
      }
      buffer = grown;
      capacity *= 2;
    }
  }
  int failed = buffer == NULL || ferror(f);
  fclose(f);
  if (failed) {
    free(buffer);
    return -1;
  }
  *data = buffer;
  *size = n;
  return 0;
}

/* Replays every file of directory dir (relative to srcdir) through t;
 * returns how many.  A missing directory holds nothing. */
static size_t replay(const target *t, const char *dir)
{
  char path[4096];
  snprintf(path, sizeof path, "%s/%s/%s", source_dir(), dir, t->name);
  DIR *d = opendir(path);
  if (d == NULL)
    return 0;
  char **names = NULL;
  size_t count = 0, capacity = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (e->d_name[0] == '.')
      continue;
    if (count == capacity) {
      capacity = capacity ? 2 * capacity : 64;
      names = realloc(names, capacity * sizeof *names);
      ck_assert_ptr_nonnull(names);
    }
    names[count] = strdup(e->d_name);
    ck_assert_ptr_nonnull(names[count]);
    count++;
  }
  closedir(d);
  if (count > 0)
    qsort(names, count, sizeof *names, compare_names);
  for (size_t k = 0; k < count; k++) {
    char file[8192];
    snprintf(file, sizeof file, "%s/%s", path, names[k]);
    uint8_t *data;
    size_t size;
    ck_assert_msg(read_all(file, &data, &size) == 0, "cannot read %s", file);
    /* named first, so that a crash in the replay says which input */
    fprintf(stderr, "replay %s/%s/%s (%zu bytes)\n", dir, t->name, names[k],
            size);
    ck_assert_int_eq(t->fn(data, size), 0);
    free(data);
    free(names[k]);
  }
  free(names);
  return count;
}

START_TEST(test_regressions)
{
  const target *t = &targets[_i];
  size_t n = replay(t, "tests/fuzz-regressions");
  fprintf(stderr, "%s: %zu regression inputs\n", t->name, n);
}
END_TEST

START_TEST(test_corpus)
{
  const target *t = &targets[_i];
  size_t n = replay(t, "fuzz/corpus");
  /* every target has seeds: an empty corpus means a wrong srcdir */
  ck_assert_msg(n > 0, "no seeds for %s in %s/fuzz/corpus", t->name,
                source_dir());
}
END_TEST

static Suite *fuzz_suite(void)
{
  Suite *s = suite_create("fuzz_regressions");
  TCase *tc = tcase_create("regressions");
  /* the seeds include a few networks of some hundred beads, integrated a
   * step each: seconds under the sanitizers, more under valgrind */
  tcase_set_timeout(tc, 120);
  tcase_add_loop_test(tc, test_regressions, 0, N_TARGETS);
  suite_add_tcase(s, tc);
  tc = tcase_create("corpus");
  tcase_set_timeout(tc, 120);
  tcase_add_loop_test(tc, test_corpus, 0, N_TARGETS);
  suite_add_tcase(s, tc);
  return s;
}

int main(void)
{
  fuzz_setup();
  return tu_run(fuzz_suite());
}
