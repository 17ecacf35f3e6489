/* tests/check_trajectory.c: trajectory.h, the sampled BD loop.
 *
 *  core    shellbd_trajectory_run is the hand-written loop of shellbd_bd_step
 *          calls bit for bit (positions and the states sampled), with and
 *          without the starting sample, under mt19937 and Philox; a segment
 *          done in pieces (first_step, the noise counter sought) is the
 *          segment done at once, samples included; no callback: no samples;
 *  errors  sample_steps 0 is refused before any step; a callback's status
 *          stops the loop at that sample and is returned, the steps taken
 *          counted; a blow-up returns SHELLBD_EBLOWUP with the steps before
 *          it and r as it was before the failed step;
 *  steps   shellbd_trajectory_steps: rounding to the nearest whole step,
 *          the minimum, and the refusals (under half a step, above 2^53)
 *          leaving *steps untouched. */
#include "shellbd.h"
#include "testutil.h"

static const char *const generators[] = { SHELLBD_RNG_DEFAULT,
                                          SHELLBD_NOISE_PHILOX };

/* Two beads joined by a harmonic bond of rest length 0.37 and stiffness k,
 * no repulsion, poles 0 and 1 (the load acts on them). */
static shellbd_network *dimer(double k)
{
  shellbd_network *net = shellbd_network_alloc(2);
  ck_assert_ptr_nonnull(net);
  net->species_table[0].k_exc = 0.0;
  net->r[0] = 0.11; net->r[2] = 0.23; net->r[4] = 0.31;   /* bead 0 */
  net->r[1] = 0.52; net->r[3] = 0.19; net->r[5] = 0.29;   /* bead 1 */
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 0.37, k,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  net->pole_min = 0;
  net->pole_max = 1;
  return net;
}

static shellbd_bd *bd_for(const shellbd_network *net, const char *generator,
                          unsigned long seed)
{
  shellbd_error err = { 0 };
  shellbd_bd *bd = shellbd_bd_alloc(net, generator, seed, 0.3, &err);
  ck_assert_msg(bd != NULL, "%s", err.message);
  return bd;
}

/* What the callback saw: each sample's step and state (6 coordinates). */
enum { MAX_SAMPLES = 64 };
typedef struct {
  size_t n;
  unsigned long long step[MAX_SAMPLES];
  double r[MAX_SAMPLES][6];
  size_t stop_at;        /* return stop_status at this sample (SIZE_MAX: never) */
  int stop_status;
} recorder;

static int record(void *data, const shellbd_network *net, const double *r,
                  unsigned long long step, shellbd_error *err)
{
  (void) net;
  recorder *rec = data;
  ck_assert_uint_lt(rec->n, MAX_SAMPLES);
  rec->step[rec->n] = step;
  memcpy(rec->r[rec->n], r, sizeof rec->r[0]);
  if (rec->n++ == rec->stop_at)
    return shellbd_error_set(err, rec->stop_status, "stopped by the test");
  return SHELLBD_OK;
}

static const shellbd_bd_params params = { .dt = 5e-4, .drag = 1.3,
                                          .kT = 0.0237, .tension = 2.385 };

START_TEST(test_same_as_hand_loop)
{
  const char *generator = generators[_i / 2];
  const int sample_first = _i % 2;
  const unsigned long long steps = 47, every = 6;
  shellbd_network *net = dimer(41.0);
  /* by hand: the loop the library's replaces */
  shellbd_bd *bd = bd_for(net, generator, 19);
  double r[6];
  memcpy(r, net->r, sizeof r);
  recorder hand = { .stop_at = SIZE_MAX };
  shellbd_error err = { 0 };
  if (sample_first)
    record(&hand, net, r, 0, &err);
  for (unsigned long long s = 1; s <= steps; s++) {
    ck_assert_int_eq(shellbd_bd_step(bd, net, r, &params, &err), SHELLBD_OK);
    if (s % every == 0)
      record(&hand, net, r, s, &err);
  }
  shellbd_bd_free(bd);
  /* by the library */
  bd = bd_for(net, generator, 19);
  double q[6];
  memcpy(q, net->r, sizeof q);
  recorder lib = { .stop_at = SIZE_MAX };
  const shellbd_trajectory_params tp = {
    .bd = params, .first_step = 0, .steps = steps, .sample_steps = every,
    .sample_first = sample_first
  };
  unsigned long long done = 0;
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, q, &tp, record, &lib,
                                          &done, &err), SHELLBD_OK);
  ck_assert_uint_eq(done, steps);
  ck_assert_uint_eq(shellbd_bd_steps(bd), steps);
  ck_assert(memcmp(q, r, sizeof q) == 0);
  /* 47 / 6 = 7 samples after steps, one more at step 0 */
  ck_assert_uint_eq(lib.n, 7 + (size_t) sample_first);
  ck_assert_uint_eq(lib.n, hand.n);
  for (size_t k = 0; k < lib.n; k++) {
    ck_assert_uint_eq(lib.step[k], hand.step[k]);
    ck_assert(memcmp(lib.r[k], hand.r[k], sizeof lib.r[k]) == 0);
  }
  if (sample_first)
    ck_assert_uint_eq(shellbd_trajectory_sample_count(steps, every), lib.n);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

/* 40 steps sampled every 7, as 40 at once and as 13 + 27 (the noise
 * counter sought to the second piece's first step, as the protocol does
 * when it resumes a stage): the same samples at the same steps. */
START_TEST(test_pieces)
{
  shellbd_network *net = dimer(41.0);
  shellbd_error err = { 0 };
  shellbd_bd *bd = bd_for(net, SHELLBD_NOISE_PHILOX, 23);
  double whole[6];
  memcpy(whole, net->r, sizeof whole);
  recorder once = { .stop_at = SIZE_MAX };
  shellbd_trajectory_params tp = { .bd = params, .first_step = 0,
                                   .steps = 40, .sample_steps = 7,
                                   .sample_first = 0 };
  shellbd_bd_seek(bd, SHELLBD_STAGE_PROTOCOL(1), 0);
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, whole, &tp, record, &once,
                                          NULL, &err), SHELLBD_OK);
  shellbd_bd_free(bd);

  bd = bd_for(net, SHELLBD_NOISE_PHILOX, 23);
  double split[6];
  memcpy(split, net->r, sizeof split);
  recorder twice = { .stop_at = SIZE_MAX };
  tp.steps = 13;
  shellbd_bd_seek(bd, SHELLBD_STAGE_PROTOCOL(1), 0);
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, split, &tp, record, &twice,
                                          NULL, &err), SHELLBD_OK);
  shellbd_bd_free(bd);
  bd = bd_for(net, SHELLBD_NOISE_PHILOX, 23);  /* a fresh process */
  tp.first_step = 13;
  tp.steps = 27;
  tp.sample_first = 1;   /* step 13 is no multiple of 7: no extra sample */
  shellbd_bd_seek(bd, SHELLBD_STAGE_PROTOCOL(1), 13);
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, split, &tp, record, &twice,
                                          NULL, &err), SHELLBD_OK);
  ck_assert(memcmp(split, whole, sizeof split) == 0);
  ck_assert_uint_eq(once.n, 5);   /* steps 7, 14, 21, 28, 35 */
  ck_assert_uint_eq(twice.n, once.n);
  for (size_t k = 0; k < once.n; k++) {
    ck_assert_uint_eq(twice.step[k], 7 * (k + 1));
    ck_assert_uint_eq(twice.step[k], once.step[k]);
    ck_assert(memcmp(twice.r[k], once.r[k], sizeof once.r[k]) == 0);
  }
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_no_callback)
{
  shellbd_network *net = dimer(41.0);
  shellbd_error err = { 0 };
  shellbd_bd *bd = bd_for(net, SHELLBD_RNG_DEFAULT, 5);
  const shellbd_trajectory_params tp = { .bd = params, .steps = 29,
                                         .sample_steps = 1, .sample_first = 1 };
  unsigned long long done = 0;
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, net->r, &tp, NULL, NULL,
                                          &done, &err), SHELLBD_OK);
  ck_assert_uint_eq(done, 29);
  ck_assert_uint_eq(shellbd_bd_steps(bd), 29);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_zero_interval)
{
  shellbd_network *net = dimer(41.0);
  shellbd_error err = { 0 };
  shellbd_bd *bd = bd_for(net, SHELLBD_RNG_DEFAULT, 5);
  double r[6];
  memcpy(r, net->r, sizeof r);
  const shellbd_trajectory_params tp = { .bd = params, .steps = 3,
                                         .sample_steps = 0 };
  unsigned long long done = 99;
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, r, &tp, NULL, NULL, &done,
                                          &err), SHELLBD_EINVAL);
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  ck_assert_uint_eq(done, 0);
  ck_assert_uint_eq(shellbd_bd_steps(bd), 0);
  ck_assert(memcmp(r, net->r, sizeof r) == 0);
  ck_assert_uint_eq(shellbd_trajectory_sample_count(10, 0), 0);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

/* The third sample (step 3 * 4 = 12) returns SHELLBD_ESTOPPED: the loop
 * ends there, after 12 steps, with the callback's status and message. */
START_TEST(test_callback_stops)
{
  shellbd_network *net = dimer(41.0);
  shellbd_error err = { 0 };
  shellbd_bd *bd = bd_for(net, SHELLBD_RNG_DEFAULT, 5);
  recorder rec = { .stop_at = 2, .stop_status = SHELLBD_ESTOPPED };
  const shellbd_trajectory_params tp = { .bd = params, .steps = 50,
                                         .sample_steps = 4 };
  unsigned long long done = 0;
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, net->r, &tp, record, &rec,
                                          &done, &err), SHELLBD_ESTOPPED);
  ck_assert_uint_eq(rec.n, 3);
  ck_assert_uint_eq(rec.step[2], 12);
  ck_assert_uint_eq(done, 12);
  ck_assert_uint_eq(shellbd_bd_steps(bd), 12);
  ck_assert_str_eq(err.message, "stopped by the test");
  /* a failing starting sample: no step at all */
  shellbd_bd_free(bd);
  bd = bd_for(net, SHELLBD_RNG_DEFAULT, 5);
  recorder first = { .stop_at = 0, .stop_status = SHELLBD_EINVAL };
  const shellbd_trajectory_params tf = { .bd = params, .steps = 50,
                                         .sample_steps = 4, .sample_first = 1 };
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, net->r, &tf, record, &first,
                                          &done, &err), SHELLBD_EINVAL);
  ck_assert_uint_eq(done, 0);
  ck_assert_uint_eq(shellbd_bd_steps(bd), 0);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

/* A bond of k = 5000 at dt = 5e-4, drag 1: the bond vector is multiplied by
 * 1 - 2 k dt = -4 each step, so a step soon moves a bead by more than
 * SHELLBD_BD_MAX_DISPLACEMENT.  The loop stops there, as the hand loop
 * does, with the steps before the failed one. */
START_TEST(test_blowup)
{
  shellbd_network *net = dimer(5000.0);
  const shellbd_bd_params stiff = { .dt = 5e-4, .drag = 1.0, .kT = 0.0,
                                    .tension = 0.0 };
  shellbd_error err = { 0 };
  shellbd_bd *bd = bd_for(net, SHELLBD_RNG_DEFAULT, 5);
  double r[6], before[6];
  memcpy(r, net->r, sizeof r);
  unsigned long long good = 0;
  for (;;) {
    memcpy(before, r, sizeof r);
    if (shellbd_bd_step(bd, net, r, &stiff, &err) != SHELLBD_OK)
      break;
    good++;
    ck_assert_uint_lt(good, 100);
  }
  ck_assert_uint_gt(good, 0);
  shellbd_bd_free(bd);

  bd = bd_for(net, SHELLBD_RNG_DEFAULT, 5);
  double q[6];
  memcpy(q, net->r, sizeof q);
  recorder rec = { .stop_at = SIZE_MAX };
  const shellbd_trajectory_params tp = { .bd = stiff, .steps = 100,
                                         .sample_steps = 1 };
  unsigned long long done = 0;
  memset(&err, 0, sizeof err);
  ck_assert_int_eq(shellbd_trajectory_run(bd, net, q, &tp, record, &rec, &done,
                                          &err), SHELLBD_EBLOWUP);
  ck_assert_int_eq(err.status, SHELLBD_EBLOWUP);
  ck_assert_uint_eq(done, good);
  ck_assert_uint_eq(rec.n, good);
  ck_assert(memcmp(q, before, sizeof q) == 0);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_step_count)
{
  shellbd_error err = { 0 };
  unsigned long long steps = 0;
  /* 2.385 / 5e-4 = 4770 exactly in decimal; the double quotient rounds */
  ck_assert_int_eq(shellbd_trajectory_steps(2.385, 5e-4, 0, &steps, &err),
                   SHELLBD_OK);
  ck_assert_uint_eq(steps, 4770);
  /* 0.7 steps round to 1, 0.3 steps (under half a step) are refused */
  ck_assert_int_eq(shellbd_trajectory_steps(3.5e-4, 5e-4, 0, &steps, &err),
                   SHELLBD_OK);
  ck_assert_uint_eq(steps, 1);
  steps = 77;
  ck_assert_int_eq(shellbd_trajectory_steps(1.5e-4, 5e-4, 0, &steps, &err),
                   SHELLBD_EINVAL);
  ck_assert_uint_eq(steps, 77);
  ck_assert_ptr_nonnull(strstr(err.message, "shorter than half a time step"));
  /* the minimum lifts a short duration, even one under half a step */
  ck_assert_int_eq(shellbd_trajectory_steps(1.5e-4, 5e-4, 3, &steps, &err),
                   SHELLBD_OK);
  ck_assert_uint_eq(steps, 3);
  /* 2^53 steps are the largest count; one more step's worth is refused */
  ck_assert_int_eq(shellbd_trajectory_steps(9007199254740992.0, 1.0, 0,
                                            &steps, &err), SHELLBD_OK);
  ck_assert_uint_eq(steps, 9007199254740992ULL);
  steps = 77;
  ck_assert_int_eq(shellbd_trajectory_steps(2e16, 1.0, 0, &steps, &err),
                   SHELLBD_EINVAL);
  ck_assert_uint_eq(steps, 77);
  ck_assert_ptr_nonnull(strstr(err.message, "too many"));
  ck_assert_int_eq(shellbd_trajectory_steps(NAN, 5e-4, 0, &steps, &err),
                   SHELLBD_EINVAL);
  ck_assert_uint_eq(steps, 77);
}
END_TEST

static Suite *trajectory_suite(void)
{
  Suite *s = suite_create("trajectory");
  TCase *tc = tcase_create("core");
  tcase_add_loop_test(tc, test_same_as_hand_loop, 0, 4);
  tcase_add_test(tc, test_pieces);
  tcase_add_test(tc, test_no_callback);
  suite_add_tcase(s, tc);
  tc = tcase_create("errors");
  tcase_add_test(tc, test_zero_interval);
  tcase_add_test(tc, test_callback_stops);
  tcase_add_test(tc, test_blowup);
  suite_add_tcase(s, tc);
  tc = tcase_create("steps");
  tcase_add_test(tc, test_step_count);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(trajectory_suite()); }
