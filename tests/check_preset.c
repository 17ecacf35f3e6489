/* tests/check_preset.c: the presets' stages (preset.h) and the protocol
 * built from them (protocol.h), by hand.
 *
 *  zero     under authors-code the zero stage (Euler or solver) exists only
 *           when the starting kT is below 0.5 (the code's main.cpp:310),
 *           the starting kT being the transient's when there is one, and
 *           its noise is that kT's; under paper it exists whenever asked;
 *  textbook --textbook-time turns every Euler stage of drag zeta != 1 into
 *           one at drag 1 of duration tau / zeta (time scale 1 / zeta),
 *           leaves drag-1 stages alone, and its step is the largest
 *           s / m <= min(textbook_dt, textbook_drift / |F|) (s the
 *           sampling interval in t'); a run samples as many times as
 *           without it. */
#include "shellbd.h"
#include "testutil.h"

static shellbd_protocol_spec code_spec(double kT) {
  shellbd_protocol_spec s;
  shellbd_protocol_spec_default(&s);
  s.preset = SHELLBD_PRESET_AUTHORS_CODE;
  s.kT = kT;
  return s;
}

static shellbd_protocol_params params_of(const shellbd_protocol_spec *s) {
  shellbd_protocol_params p;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_protocol_params_from_spec(s, &p, &err) == SHELLBD_OK,
                "%s", err.message);
  return p;
}

START_TEST(test_zero_stage_rule) {
  /* kT just below and at the code's threshold, and the paper at kT = 1 */
  shellbd_protocol_spec s = code_spec(0.49);
  shellbd_protocol_params p = params_of(&s);
  ck_assert_uint_eq(p.n_stages, 3);
  ck_assert_str_eq(p.stage[0].name, "zero");
  ck_assert(p.stage[0].drag == 1 && p.stage[0].kT == 0.49);
  s = code_spec(0.5);
  p = params_of(&s);
  ck_assert_uint_eq(p.n_stages, 2);
  ck_assert_str_eq(p.stage[0].name, "sim");
  s.zero_solver = 1; /* the solver stands in for the zero stage: none too */
  p = params_of(&s);
  ck_assert_uint_eq(p.n_stages, 2);
  ck_assert(shellbd_preset_has_zero_stage(SHELLBD_PRESET_AUTHORS_CODE, 0.4999));
  ck_assert(!shellbd_preset_has_zero_stage(SHELLBD_PRESET_AUTHORS_CODE, 0.5));
  ck_assert(shellbd_preset_has_zero_stage(SHELLBD_PRESET_PAPER, 1.0));
  shellbd_protocol_spec q;
  shellbd_protocol_spec_default(&q);
  q.kT = 1.0;
  p = params_of(&q);
  ck_assert_uint_eq(p.n_stages, 3);
  ck_assert(p.stage[0].kT == 0); /* paper: no noise */
  /* a transient first: the code starts at its -y, the transient's kT */
  s = code_spec(1e-3);
  s.tau_transient = 100;
  s.kT_transient = 1.0;
  ck_assert(shellbd_protocol_spec_initial_kT(&s) == 1.0);
  p = params_of(&s);
  ck_assert_str_eq(p.stage[0].name, "transient"); /* kT 1: no zero stage */
  s.kT_transient = 0.2;
  p = params_of(&s);
  ck_assert_str_eq(p.stage[0].name, "zero");
  ck_assert(p.stage[0].kT == 0.2); /* the starting kT's noise */
}
END_TEST

START_TEST(test_textbook_stages) {
  shellbd_protocol_spec s = code_spec(1e-3);
  s.textbook_time = 1;
  s.tau_transient = 50;
  s.kT_transient = 0.1;
  shellbd_protocol_params p = params_of(&s);
  /* zero (drag 1: untouched), transient (drag 10), sim, window (1000) */
  ck_assert_uint_eq(p.n_stages, 4);
  ck_assert(!p.stage[0].textbook && p.stage[0].duration == 1000
            && p.stage[0].time_scale == 1);
  ck_assert(p.stage[1].textbook && p.stage[1].drag == 1);
  ck_assert_close(p.stage[1].duration, 5.0, 1e-15);
  ck_assert_close(p.stage[1].time_scale, 0.1, 1e-16);
  ck_assert(p.stage[2].textbook && p.stage[3].textbook);
  ck_assert_close(p.stage[2].duration, 7.5, 1e-14);
  ck_assert_close(p.stage[3].duration, 2.5, 1e-14);
  ck_assert(p.stage[3].kT == 1); /* kT_eff kept */
  /* the paper preset has no stage of drag != 1: nothing changes */
  shellbd_protocol_spec q;
  shellbd_protocol_spec_default(&q);
  q.textbook_time = 1;
  p = params_of(&q);
  for (size_t k = 0; k < p.n_stages; k++) ck_assert(!p.stage[k].textbook);
}
END_TEST

/* s = 1e-3 (sample_every 1 at kT 1e-3): up to F = 100 the bound is 5e-4
 * and m = 2; at F = 300 the bound is 0.05/300 = 1.667e-4, m = 6; at
 * F = 1e-3 the bound stays 5e-4; s = 1e-4 < bound: m = 1. */
START_TEST(test_textbook_step) {
  shellbd_protocol_params p;
  shellbd_protocol_params_init(&p);
  ck_assert(p.textbook_dt == 5e-4 && p.textbook_drift == 0.05);
  ck_assert_close(shellbd_protocol_textbook_step(&p, 0, 1e-3), 5e-4, 1e-19);
  ck_assert_close(shellbd_protocol_textbook_step(&p, 100, 1e-3), 5e-4, 1e-19);
  ck_assert_close(shellbd_protocol_textbook_step(&p, -300, 1e-3), 1e-3 / 6,
                  1e-19);
  ck_assert_close(shellbd_protocol_textbook_step(&p, 1e-3, 1e-3), 5e-4, 1e-19);
  ck_assert_close(shellbd_protocol_textbook_step(&p, 20, 1e-4), 1e-4, 1e-19);
}
END_TEST

/* A two-bead network run through a textbook protocol: the step of each
 * stage, the step count and the samples match the rule above. */
START_TEST(test_textbook_run) {
  shellbd_network *net = shellbd_network_alloc(2);
  ck_assert_ptr_nonnull(net);
  net->r[0] = -0.45;
  net->r[1] = 0.45;
  net->pole_min = 0;
  net->pole_max = 1;
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 0.9, 100,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL),
                   SHELLBD_OK);
  shellbd_protocol_spec s = code_spec(0.01);
  s.textbook_time = 1;
  s.tau_zero = 0;
  s.tau_sim = 100;  /* t' = 1 */
  s.window = 50;    /* t' = 0.5 */
  shellbd_protocol_params p = params_of(&s);
  shellbd_protocol *run = shellbd_protocol_alloc(net, NULL, &p, 200, 7, &err);
  ck_assert_msg(run != NULL, "%s", err.message);
  /* s = 0.01; bound 0.05/200 = 2.5e-4: m = 40, dt' = 2.5e-4 */
  ck_assert_close(shellbd_protocol_stage_dt(run, 0), 2.5e-4, 1e-19);
  ck_assert_uint_eq(shellbd_protocol_steps_total(run), 4000 + 2000);
  ck_assert_int_eq(shellbd_protocol_advance(run, ~0ULL, &err), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_protocol_samples(run), 50); /* window / 1 tau */
  shellbd_protocol_free(run);
  shellbd_network_free(net);
}
END_TEST

static Suite *preset_suite(void) {
  Suite *s = suite_create("preset");
  TCase *tc = tcase_create("stages");
  tcase_add_test(tc, test_zero_stage_rule);
  tcase_add_test(tc, test_textbook_stages);
  tcase_add_test(tc, test_textbook_step);
  tcase_add_test(tc, test_textbook_run);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(preset_suite()); }
