/* tests/check_protocol.c: protocol.h's checkpoints and the observables they
 * name.
 *
 *  names    a checkpoint's `observables` line is observe.h's table, every
 *           row in order, and names the columns of its [samples];
 *  resume   a run restored from a checkpoint ends bit for bit as the run
 *           that was not stopped;
 *  refused  a checkpoint whose observables differ from this build's (one
 *           more, one fewer, two swapped, none) or of the older format is
 *           refused with the file, the line and the column named, and the
 *           run is left as it was.
 *
 * The run: an octahedron of 6 beads, its 12 edges bonded (the run of
 * fuzz/fuzz_checkpoint.c, defined in fuzz/checkpoint_run.h), 20 unsampled
 * steps then 40 sampled every 10,
 * tension 1.5, seed 7, mt19937 (a generator whose state the checkpoint
 * carries).  Stopped after 35 steps: in the sampled stage, 1 sample. */
#define _GNU_SOURCE /* open_memstream, fmemopen */
#include "shellbd.h"
#include "testutil.h"
#include "../fuzz/checkpoint_run.h"

static shellbd_network *octahedron(void) {
  shellbd_network *net = checkpoint_run_network();
  ck_assert_ptr_nonnull(net);
  return net;
}

static shellbd_protocol *fixed_run(const shellbd_network *net) {
  shellbd_error err = { 0 };
  shellbd_protocol *run = checkpoint_run_alloc(net, &err);
  ck_assert_msg(run != NULL, "%s", err.message);
  return run;
}

/* The checkpoint after 35 steps, as text (malloc'd). */
static char *checkpoint_after_35(const shellbd_network *net) {
  shellbd_protocol *run = fixed_run(net);
  ck_assert_int_eq(shellbd_protocol_advance(run, 35, NULL), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_protocol_samples(run), 1);
  char *text = NULL;
  size_t length = 0;
  FILE *f = open_memstream(&text, &length);
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(shellbd_protocol_checkpoint_write(run, f), SHELLBD_OK);
  ck_assert_int_eq(fclose(f), 0);
  shellbd_protocol_free(run);
  return text;
}

/* Reads text, its first line line first_line of "ck.txt", into a fresh
 * run; returns the status, the message in err. */
static int read_text(const shellbd_network *net, const char *text,
                     size_t first_line, shellbd_protocol **out,
                     shellbd_error *err) {
  shellbd_protocol *run = fixed_run(net);
  FILE *f = fmemopen((void *)text, strlen(text), "r");
  ck_assert_ptr_nonnull(f);
  int status = shellbd_protocol_checkpoint_read(run, f, "ck.txt", first_line, err);
  fclose(f);
  if (out != NULL)
    *out = run;
  else
    shellbd_protocol_free(run);
  return status;
}

/* The 1-based number of the line of text that starts with prefix (0:
 * none). */
static size_t line_of(const char *text, const char *prefix) {
  size_t line = 1;
  for (const char *p = text; *p != '\0'; line++) {
    if (strncmp(p, prefix, strlen(prefix)) == 0) return line;
    const char *nl = strchr(p, '\n');
    if (nl == NULL) break;
    p = nl + 1;
  }
  return 0;
}

/* text with its line starting with prefix replaced by `with` (NULL: the
 * line removed); malloc'd. */
static char *replace_line(const char *text, const char *prefix, const char *with) {
  const char *at = strstr(text, prefix);
  ck_assert_ptr_nonnull(at);
  const char *end = strchr(at, '\n');
  ck_assert_ptr_nonnull(end);
  size_t n = strlen(text) + (with ? strlen(with) : 0) + 2;
  char *out = malloc(n);
  ck_assert_ptr_nonnull(out);
  snprintf(out, n, "%.*s%s%s%s", (int)(at - text), text, with ? with : "",
           with ? "\n" : "", end + 1);
  return out;
}

START_TEST(test_names) {
  shellbd_network *net = octahedron();
  char *text = checkpoint_after_35(net);
  /* the table's names, every row in order */
  char names[512], expect[600];
  size_t n = shellbd_observe_names(names, sizeof names, shellbd_observe_table(),
                                   SHELLBD_OBS_COUNT, 0, " ");
  ck_assert_uint_lt(n, sizeof names);
  snprintf(expect, sizeof expect, "\nobservables = %s\n", names);
  ck_assert_msg(strstr(text, expect) != NULL, "no '%s' in\n%s", expect, text);
  ck_assert_ptr_nonnull(strstr(text, "\nformat = shellbd-checkpoint 2\n"));
  /* the one sample line has one number per name */
  const char *samples = strstr(text, "[samples]\n");
  ck_assert_ptr_nonnull(samples);
  samples += strlen("[samples]\n");
  int numbers = 0;
  for (const char *p = samples; *p != '\n' && *p != '\0'; p++)
    if (*p != ' ' && (p == samples || p[-1] == ' ')) numbers++;
  ck_assert_int_eq(numbers, SHELLBD_OBS_COUNT);
  free(text);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_resume) {
  shellbd_network *net = octahedron();
  char *text = checkpoint_after_35(net);
  shellbd_protocol *whole = fixed_run(net), *resumed = NULL;
  shellbd_error err = { 0 };
  ck_assert_msg(read_text(net, text, 1, &resumed, &err) == SHELLBD_OK, "%s",
                err.message);
  ck_assert_int_eq(shellbd_protocol_advance(whole, 1000, NULL), SHELLBD_OK);
  ck_assert_int_eq(shellbd_protocol_advance(resumed, 1000, NULL), SHELLBD_OK);
  ck_assert(shellbd_protocol_done(whole) && shellbd_protocol_done(resumed));
  ck_assert(memcmp(shellbd_protocol_positions(whole),
                   shellbd_protocol_positions(resumed), 18 * sizeof(double)) == 0);
  size_t m = shellbd_protocol_samples(whole);
  ck_assert_uint_eq(m, 4);
  ck_assert_uint_eq(shellbd_protocol_samples(resumed), m);
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
    ck_assert(memcmp(shellbd_protocol_series(whole, o),
                     shellbd_protocol_series(resumed, o), m * sizeof(double)) == 0);
  shellbd_protocol_free(whole);
  shellbd_protocol_free(resumed);
  free(text);
  shellbd_network_free(net);
}
END_TEST

/* The tampered observables lines and the message each gets (the line
 * number is inserted as %zu). */
static const struct {
  const char *line; /* NULL: the line removed */
  const char *message;
} refusals[] = {
  /* a build with one row more (the radius of gyration of check_observe) */
  { "observables = extension pole_distance transverse_y transverse_z "
    "transverse f0 f1 f2 f3 f4 f5 f6 f7 f8 radius_of_gyration",
    "ck.txt:%zu: checkpoint: observables: column 15 is 'radius_of_gyration', "
    "this build's is '(none)': the samples are of other observables" },
  /* one row fewer */
  { "observables = extension pole_distance transverse_y transverse_z "
    "transverse f0 f1 f2 f3 f4 f5 f6 f7",
    "ck.txt:%zu: checkpoint: observables: column 14 is '(none)', this "
    "build's is 'f8': the samples are of other observables" },
  /* two swapped */
  { "observables = extension pole_distance transverse_z transverse_y "
    "transverse f0 f1 f2 f3 f4 f5 f6 f7 f8",
    "ck.txt:%zu: checkpoint: observables: column 3 is 'transverse_z', this "
    "build's is 'transverse_y': the samples are of other observables" },
  { "observables =",
    "ck.txt:%zu: checkpoint: observables: column 1 is '(none)', this "
    "build's is 'extension': the samples are of other observables" },
  { NULL, "ck.txt: checkpoint: observables: missing (the names of the "
          "[samples] columns)" },
};

START_TEST(test_refused) {
  shellbd_network *net = octahedron();
  char *text = checkpoint_after_35(net);
  char *bad = replace_line(text, "observables = ", refusals[_i].line);
  /* a file of its own, and after 3 lines of a caller's (a sweep's) */
  for (size_t first = 1; first <= 4; first += 3) {
    char expect[512];
    snprintf(expect, sizeof expect, refusals[_i].message,
             line_of(text, "observables = ") + first - 1);
    shellbd_protocol *run = NULL;
    shellbd_error err = { 0 };
    ck_assert_int_eq(read_text(net, bad, first, &run, &err), SHELLBD_EFORMAT);
    ck_assert_str_eq(err.message, expect);
    /* the run is left as it was: it starts from step 0 */
    ck_assert_uint_eq(shellbd_protocol_steps_done(run), 0);
    ck_assert_uint_eq(shellbd_protocol_samples(run), 0);
    shellbd_protocol_free(run);
  }
  free(bad);
  free(text);
  shellbd_network_free(net);
}
END_TEST

/* A checkpoint of the format before the observables were named: its
 * columns cannot be checked, so it is refused by its format. */
START_TEST(test_old_format) {
  shellbd_network *net = octahedron();
  char *text = checkpoint_after_35(net);
  char *no_names = replace_line(text, "observables = ", NULL);
  char *old = replace_line(no_names, "format = ", "format = shellbd-checkpoint 1");
  shellbd_error err = { 0 };
  ck_assert_int_eq(read_text(net, old, 1, NULL, &err), SHELLBD_EFORMAT);
  ck_assert_str_eq(err.message, "ck.txt: checkpoint: format: expected "
                                "'shellbd-checkpoint 2' (this run), got "
                                "'shellbd-checkpoint 1'");
  free(old);
  free(no_names);
  free(text);
  shellbd_network_free(net);
}
END_TEST

static Suite *protocol_suite(void) {
  Suite *s = suite_create("protocol");
  TCase *tc = tcase_create("checkpoints");
  tcase_add_test(tc, test_names);
  tcase_add_test(tc, test_resume);
  tcase_add_loop_test(tc, test_refused, 0,
                      (int)(sizeof refusals / sizeof refusals[0]));
  tcase_add_test(tc, test_old_format);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(protocol_suite()); }
