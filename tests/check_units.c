/* tests/check_units.c: units.h against hand calculation.
 *
 * The paper's numbers (Methods): a = 0.7 um, T = 300 K, kT_sim = 1e-3:
 *   k_B T  = 1.380649e-23 J/K * 300 K            = 4.141947e-21 J
 *   f0     = k_B T / (kT_sim a) = 4.141947e-21 / 7e-10 m
 *                                                = 5.917067e-12 N (5.9 pN)
 *   f0 / a = 5.917067e-12 / 0.7e-6               = 8.452953e-6 N/m
 *          = 8.452953e-3 nN/um, so k_bond = 100 f0/a = 0.8452953 nN/um
 *   Stokes drag of a bead of diameter a in water (eta = 1e-3 Pa s):
 *     3 pi eta a = 3 pi 1e-3 0.7e-6              = 6.597345e-9 N s/m
 *   tau (paper preset, zeta_sim = 1) = 6.597345e-9 * 0.7e-6 / 5.917067e-12
 *                                                = 7.804782e-4 s
 *   tau (authors-code, zeta_sim = 1/kT = 1000)   = 7.804782e-7 s (~1 us)
 * The hand values are given to 7 digits, so they are compared to 5e-7
 * relative; the library's own formulas are checked exactly where the
 * arithmetic is the same. */
#include "shellbd.h"
#include "testutil.h"

static void paper_params(shellbd_units_params *p) {
  shellbd_units_params_default(p);
  p->length = 0.7e-6;
  p->temperature = 300.0;
  p->kT_sim = 1e-3;
  p->viscosity = 1e-3;
  p->drag = 1.0;
}

START_TEST(test_paper_numbers) {
  shellbd_units_params p;
  paper_params(&p);
  shellbd_units u;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_units_compute(&p, &u, &err), SHELLBD_OK);
  const double rel = 5e-7;   /* 7 hand digits */
  ck_assert_close(u.kBT, 4.141947e-21, rel * 4.141947e-21);
  ck_assert_close(u.force, 5.917067e-12, rel * 5.917067e-12);
  ck_assert_close(u.stiffness, 8.452953e-6, rel * 8.452953e-6);
  ck_assert_close(100.0 * u.stiffness * 1e3, 0.8452953, rel);  /* nN/um */
  ck_assert_close(u.energy, 4.141947e-18, rel * 4.141947e-18);
  ck_assert_close(u.stokes_drag, 6.597345e-9, rel * 6.597345e-9);
  ck_assert_close(u.time, 7.804782e-4, rel * 7.804782e-4);
  /* the paper's rounded values: 5.9 pN and 0.8 nN/um */
  ck_assert_close(u.force * 1e12, 5.9, 0.05);
  ck_assert_close(100.0 * u.stiffness * 1e3, 0.8, 0.05);
  /* the energy unit is 1/kT_sim k_B T: exactly 1000 k_B T up to rounding */
  ck_assert_close(u.energy / u.kBT, 1000.0, 1e-12);
  /* Stokes-Einstein: D = k_B T / zeta = 6.278e-13 m^2/s = 0.6278 um^2/s */
  ck_assert_close(u.diffusion * 1e12, 0.6278204, rel);
}
END_TEST

START_TEST(test_presets) {
  shellbd_units_params p;
  paper_params(&p);
  shellbd_error err = { 0 };
  /* paper: the run's kT is the temperature, drag 1 */
  ck_assert_int_eq(shellbd_units_for_run(&p, SHELLBD_PRESET_PAPER, 2.5e-3,
                                         &err), SHELLBD_OK);
  ck_assert_close(p.kT_sim, 2.5e-3, 0);
  ck_assert_close(p.drag, 1.0, 0);
  /* authors-code: kT_eff = 1 and drag 1/kT whatever its kT */
  ck_assert_int_eq(shellbd_units_for_run(&p, SHELLBD_PRESET_AUTHORS_CODE,
                                         1e-3, &err), SHELLBD_OK);
  ck_assert_close(p.kT_sim, 1.0, 0);
  ck_assert_close(p.drag, 1000.0, 1e-9);
  shellbd_units u;
  ck_assert_int_eq(shellbd_units_compute(&p, &u, &err), SHELLBD_OK);
  /* f0 = k_B T / a = 4.141947e-21 / 0.7e-6 = 5.917067e-15 N (5.9 fN), and
   * tau = 3 pi eta a^2 kT / f0 = 6.597345e-9 * 0.7e-6 / 1000 / 5.917067e-15
   * = 7.804782e-4 s, the paper preset's value at the paper's f0. */
  ck_assert_close(u.force, 5.917067e-15, 5e-7 * 5.917067e-15);
  ck_assert_close(u.time, 7.804782e-4, 5e-7 * 7.804782e-4);
  /* the paper's "tau ~ 1 us": authors-code drag at the nominal f0 */
  paper_params(&p);
  p.drag = 1000.0;
  ck_assert_int_eq(shellbd_units_compute(&p, &u, &err), SHELLBD_OK);
  ck_assert_close(u.time, 7.804782e-7, 5e-7 * 7.804782e-7);
  /* errors */
  ck_assert_int_eq(shellbd_units_for_run(&p, 7, 1e-3, &err), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_units_for_run(&p, SHELLBD_PRESET_PAPER, 0.0, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_units_for_run(&p, SHELLBD_PRESET_PAPER, NAN, &err),
                   SHELLBD_EINVAL);
}
END_TEST

START_TEST(test_compute_errors) {
  /* every parameter must be a finite positive number; the message names
   * it */
  static const char *names[] = { "length", "temperature", "kT_sim",
                                 "viscosity", "drag" };
  const double bad[] = { 0.0, -2.5, NAN, INFINITY };
  for (int k = 0; k < 5; k++)
    for (int b = 0; b < 4; b++) {
      shellbd_units_params p;
      paper_params(&p);
      double *field[] = { &p.length, &p.temperature, &p.kT_sim, &p.viscosity,
                          &p.drag };
      *field[k] = bad[b];
      shellbd_units u;
      shellbd_error err = { 0 };
      ck_assert_int_eq(shellbd_units_compute(&p, &u, &err), SHELLBD_EINVAL);
      ck_assert_msg(strncmp(err.message, names[k], strlen(names[k])) == 0,
                    "'%s' does not name %s", err.message, names[k]);
    }
}
END_TEST

START_TEST(test_parse) {
  static const struct {
    const char *text;
    int quantity;
    double si;
  } ok[] = {
    { "0.7um", SHELLBD_UNITS_LENGTH, 0.7e-6 },
    { "0.7 um", SHELLBD_UNITS_LENGTH, 0.7e-6 },
    { "0.7", SHELLBD_UNITS_LENGTH, 0.7e-6 },
    { "700nm", SHELLBD_UNITS_LENGTH, 700e-9 },
    { "7e-7m", SHELLBD_UNITS_LENGTH, 7e-7 },
    { "0.0007mm", SHELLBD_UNITS_LENGTH, 0.0007e-3 },
    { "0.7\xc2\xb5m", SHELLBD_UNITS_LENGTH, 0.7e-6 },
    { "0.7\xce\xbcm", SHELLBD_UNITS_LENGTH, 0.7e-6 },
    { "2.385microns", SHELLBD_UNITS_LENGTH, 2.385e-6 },
    { "300K", SHELLBD_UNITS_TEMPERATURE, 300.0 },
    { "310.15", SHELLBD_UNITS_TEMPERATURE, 310.15 },
    { "1mPa.s", SHELLBD_UNITS_VISCOSITY, 1e-3 },
    { "0.89cP", SHELLBD_UNITS_VISCOSITY, 0.89e-3 },
    { "1e-3Pa.s", SHELLBD_UNITS_VISCOSITY, 1e-3 },
    { "0.0025", SHELLBD_UNITS_VISCOSITY, 0.0025 },
  };
  for (size_t k = 0; k < sizeof ok / sizeof ok[0]; k++) {
    double v = -1;
    shellbd_error err = { 0 };
    ck_assert_msg(shellbd_units_parse(ok[k].text, ok[k].quantity, &v, &err)
                      == SHELLBD_OK, "'%s': %s", ok[k].text, err.message);
    /* decimal scaling by a power of ten: one rounding, 2 ulp */
    ck_assert_close(v, ok[k].si, 4.5e-16 * ok[k].si);
  }
  static const struct {
    const char *text;
    int quantity;
  } bad[] = {
    { "", SHELLBD_UNITS_LENGTH }, { "um", SHELLBD_UNITS_LENGTH },
    { "-0.7um", SHELLBD_UNITS_LENGTH }, { "0um", SHELLBD_UNITS_LENGTH },
    { "0.7 furlong", SHELLBD_UNITS_LENGTH }, { "nanum", SHELLBD_UNITS_LENGTH },
    { "1e999um", SHELLBD_UNITS_LENGTH }, { "0.7umm", SHELLBD_UNITS_LENGTH },
    { "300C", SHELLBD_UNITS_TEMPERATURE }, { "300um", SHELLBD_UNITS_TEMPERATURE },
    { "1Pa", SHELLBD_UNITS_VISCOSITY }, { "1 K", SHELLBD_UNITS_VISCOSITY },
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    double v = 2.385;
    shellbd_error err = { 0 };
    ck_assert_msg(shellbd_units_parse(bad[k].text, bad[k].quantity, &v, &err)
                      == SHELLBD_EINVAL, "accepted '%s'", bad[k].text);
    ck_assert_msg(v == 2.385, "'%s' changed the output", bad[k].text);
    ck_assert_msg(strstr(err.message, bad[k].text) != NULL,
                  "'%s' not named in '%s'", bad[k].text, err.message);
  }
  double v;
  ck_assert_int_eq(shellbd_units_parse("1", 9, &v, NULL), SHELLBD_EINVAL);
}
END_TEST

static Suite *units_suite(void) {
  Suite *s = suite_create("units");
  TCase *core = tcase_create("core");
  tcase_add_test(core, test_paper_numbers);
  tcase_add_test(core, test_presets);
  suite_add_tcase(s, core);
  TCase *errors = tcase_create("errors");
  tcase_add_test(errors, test_compute_errors);
  tcase_add_test(errors, test_parse);
  suite_add_tcase(s, errors);
  return s;
}

int main(void) {
  return tu_run(units_suite());
}
