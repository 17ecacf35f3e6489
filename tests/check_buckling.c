/* tests/check_buckling.c: buckling.h on curves whose answer is known.
 *
 *  modes     Eq. 8 by hand: F_n = f_n(F) / (L_perp(F) f_n(0)), its SE the
 *            relative SEs in quadrature;
 *  trend     the jump contrast vanishes on straight lines and, at equal
 *            spacing h, is minus half the third difference:
 *              J_i = -(e_{i+2} - 3 e_{i+1} + 3 e_i - e_{i-1}) / 2,
 *            so a cubic c F^3 gives J = -3 c h^3 on every interval;
 *  jump      a step added to a smooth two-regime curve is found in its
 *            interval with its size, significance, the drop of L_perp and
 *            exactly the modes that were made to rise;
 *  errors    short, unsorted or non-zero-based curves. */
#include "shellbd.h"
#include "testutil.h"

enum { M = SHELLBD_N_MODES };

START_TEST(test_modes) {
  const double force[3] = { 0.0, 3.5, 7.25 };
  const double Lp[3] = { 9.13, 8.41, 7.02 }, Lp_se[3] = { 0.021, 0.033, 0.05 };
  double f[3 * M], f_se[3 * M], zero[3] = { 0 };
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < M; k++) {
      f[i * M + k] = (2.3 - 0.17 * k) * (1.0 + 0.11 * i * k);
      f_se[i * M + k] = 0.013 * (1 + k) * (1 + i);
    }
  shellbd_buckling_curve c = {
    .n = 3, .force = force, .strain = zero, .strain_se = zero,
    .transverse = Lp, .transverse_se = Lp_se, .modes = f, .modes_se = f_se
  };
  double Fn[3 * M], Fn_se[3 * M];
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_buckling_normalise(&c, Fn, Fn_se, &err), SHELLBD_OK);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < M; k++) {
      double v = f[i * M + k] / (Lp[i] * f[k]);
      /* the same three operations in another order: 2 ulp */
      ck_assert_close(Fn[i * M + k], v, 4.5e-16 * v);
      double rel2 = pow(Lp_se[i] / Lp[i], 2);
      if (i > 0)
        rel2 += pow(f_se[i * M + k] / f[i * M + k], 2) + pow(f_se[k] / f[k], 2);
      ck_assert_close(Fn_se[i * M + k], v * sqrt(rel2), 1e-14 * v);
    }
  /* at F = 0, L_perp(0) F_n(0) = 1 for every mode */
  for (int k = 0; k < M; k++)
    ck_assert_close(Lp[0] * Fn[k], 1.0, 1e-15);
  /* an explicit reference (a branch loaded on the way down) */
  double ref[M], ref_se[M];
  for (int k = 0; k < M; k++) {
    ref[k] = 0.5 * f[k];
    ref_se[k] = 0.0;
  }
  c.reference = ref;
  c.reference_se = ref_se;
  ck_assert_int_eq(shellbd_buckling_normalise(&c, Fn, Fn_se, &err), SHELLBD_OK);
  ck_assert_close(Lp[0] * Fn[3], 2.0, 1e-15);
  /* errors */
  c.reference = NULL;
  double bad_Lp[3] = { 9.13, 0.0, 7.02 };
  c.transverse = bad_Lp;
  ck_assert_int_eq(shellbd_buckling_normalise(&c, Fn, Fn_se, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "L_perp") != NULL, "%s", err.message);
  c.transverse = Lp;
  f[4] = 0.0;
  ck_assert_int_eq(shellbd_buckling_normalise(&c, Fn, Fn_se, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "f_4(0)") != NULL, "%s", err.message);
}
END_TEST

/* A curve of n tensions with everything but the strain flat. */
typedef struct {
  double force[32], strain[32], strain_se[32], Lp[32], Lp_se[32];
  double f[32 * M], f_se[32 * M], Fn[32 * M], Fn_se[32 * M];
  shellbd_buckling_curve c;
} test_curve;

static void curve_init(test_curve *t, const double *force, size_t n) {
  memset(t, 0, sizeof *t);
  for (size_t i = 0; i < n; i++) {
    t->force[i] = force[i];
    t->strain_se[i] = 0.004;
    t->Lp[i] = 7.07 - 0.013 * force[i];
    t->Lp_se[i] = 0.009;
    for (int k = 0; k < M; k++) {
      t->f[i * M + k] = 1.77 / (1 + k);
      t->f_se[i * M + k] = 0.01 / (1 + k);
    }
  }
  t->c = (shellbd_buckling_curve) {
    .n = n, .force = t->force, .strain = t->strain,
    .strain_se = t->strain_se, .transverse = t->Lp,
    .transverse_se = t->Lp_se, .modes = t->f, .modes_se = t->f_se
  };
}

static int detect(test_curve *t, shellbd_buckling_result *r) {
  shellbd_buckling_params p;
  shellbd_buckling_params_default(&p);
  ck_assert_int_eq(shellbd_buckling_normalise(&t->c, t->Fn, t->Fn_se, NULL),
                   SHELLBD_OK);
  return shellbd_buckling_detect(&t->c, t->Fn, t->Fn_se, &p, r, NULL);
}

START_TEST(test_trend) {
  static const double F[9] = { 0, 1.5, 3, 4.5, 6, 7.5, 9, 10.5, 12 };
  test_curve t;
  shellbd_buckling_result r;
  /* a straight line: every contrast is 0 (rounding of ~5 terms of size
   * 0.38: 1e-15) */
  curve_init(&t, F, 9);
  for (int i = 0; i < 9; i++)
    t.strain[i] = 0.0317 * F[i];
  ck_assert_int_eq(detect(&t, &r), SHELLBD_OK);
  ck_assert_close(r.jump, 0.0, 1e-15);
  ck_assert(!r.significant);
  /* a cubic c F^3 at spacing h = 1.5: J = -3 c h^3 on every interval,
   * so the largest is that constant (for c < 0, positive): -3 (-0.00211)
   * 3.375 = 0.02136375 */
  for (int i = 0; i < 9; i++)
    t.strain[i] = -0.00211 * F[i] * F[i] * F[i];
  ck_assert_int_eq(detect(&t, &r), SHELLBD_OK);
  ck_assert_close(r.jump, -3 * -0.00211 * 3.375, 1e-14);
  /* J is a fixed combination of the four strains around the interval,
   * coefficients (1/2, -3/2, 3/2, -1/2) at equal spacing: the contrast of
   * the strain column reproduces it, and with equal SEs s its SE is
   * s sqrt(1/4 + 9/4 + 9/4 + 1/4) = s sqrt(5) */
  ck_assert_close(shellbd_buckling_contrast(&r, t.strain, 1), r.jump, 1e-16);
  ck_assert_close(r.jump_se, 0.004 * sqrt(5.0), 1e-16);
  ck_assert_close(shellbd_buckling_contrast_se(&r, t.strain_se, 1), r.jump_se,
                  0);
  /* the candidates are the intervals with a neighbour on both sides */
  ck_assert(r.interval >= 1 && r.interval <= 6);
}
END_TEST

START_TEST(test_jump) {
  /* Eq. 3 (k1 = 2.385, k2 = 31.7, F1 = 6.1, L = 7.07) at a sweep's
   * tensions, plus a step of 0.0837 for F > 7 (between 6 and 8), with SE
   * 0.004 per point; L_perp drops by 0.31 there and modes 2..5 double.
   * The smooth part contributes O(h^3 e''') to J: with h = 2 and e''' of
   * Eq. 3 below 2e-3 at F ~ 6, |J_smooth| < 0.008, so the detected jump is
   * 0.0837 within 0.008. */
  static const double F[14] = { 0, 1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 25,
                                30 };
  test_curve t;
  curve_init(&t, F, 14);
  const double step = 0.0837;
  for (int i = 0; i < 14; i++) {
    t.strain[i] = shellbd_fit_eq3_model(2.385, 31.7, 6.1, F[i]) / 7.07
                  + (F[i] > 7 ? step : 0.0);
    if (F[i] > 7) {
      t.Lp[i] -= 0.31;
      for (int k = 2; k <= 5; k++)
        t.f[i * M + k] *= 2.0;
    }
  }
  shellbd_buckling_result r;
  ck_assert_int_eq(detect(&t, &r), SHELLBD_OK);
  ck_assert_uint_eq(r.interval, 6);
  ck_assert_close(r.force_low, 6.0, 0);
  ck_assert_close(r.force_high, 8.0, 0);
  ck_assert_close(r.force, 7.0, 0);
  ck_assert_close(r.jump, step, 0.008);
  ck_assert(r.significant);
  ck_assert_close(r.significance, r.jump / r.jump_se, 1e-12);
  /* L_perp: the drop of 0.31 beyond its linear trend, which the contrast
   * removes exactly */
  ck_assert_close(r.transverse_change, -0.31, 1e-12);
  ck_assert_close(r.transverse_raw, -0.31 - 0.013 * 2, 1e-12);
  /* F_0 = f_0 / (L_perp f_0(0)) rises (L_perp drops, f_0 flat) */
  ck_assert_msg(r.mode_change[0] > 0, "F_0 change %g", r.mode_change[0]);
  /* exactly modes 2..5 rise by more than 3 SE */
  ck_assert_uint_eq(r.rising, (1u << 2) | (1u << 3) | (1u << 4) | (1u << 5));
  /* the same curve without the step: the largest J is the smooth part's,
   * below 0.008, and not significant at 3 SE (every contrast's SE is at
   * least 0.004 sqrt(5) = 0.009, so 0.008 is below 1 SE) */
  for (int i = 0; i < 14; i++)
    if (F[i] > 7)
      t.strain[i] -= step;
  ck_assert_int_eq(detect(&t, &r), SHELLBD_OK);
  ck_assert_msg(fabs(r.jump) < 0.008 && !r.significant, "smooth J = %g (%g SE)",
                r.jump, r.significance);
}
END_TEST

START_TEST(test_errors) {
  static const double F[5] = { 0, 1, 2, 3, 4 };
  test_curve t;
  shellbd_buckling_result r;
  shellbd_buckling_params p;
  shellbd_buckling_params_default(&p);
  shellbd_error err = { 0 };
  curve_init(&t, F, 3);
  ck_assert_int_eq(shellbd_buckling_detect(&t.c, t.Fn, t.Fn_se, &p, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "at least 4") != NULL, "%s", err.message);
  curve_init(&t, F, 5);
  t.force[0] = 0.5;
  ck_assert_int_eq(shellbd_buckling_detect(&t.c, t.Fn, t.Fn_se, &p, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_buckling_normalise(&t.c, t.Fn, t.Fn_se, &err),
                   SHELLBD_EINVAL);
  t.force[0] = 0.0;
  t.force[3] = 1.5;
  ck_assert_int_eq(shellbd_buckling_detect(&t.c, t.Fn, t.Fn_se, &p, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "ascending") != NULL, "%s", err.message);
  t.force[3] = 3.0;
  p.z = 0.0;
  ck_assert_int_eq(shellbd_buckling_detect(&t.c, t.Fn, t.Fn_se, &p, &r, &err),
                   SHELLBD_EINVAL);
}
END_TEST

static Suite *buckling_suite(void) {
  Suite *s = suite_create("buckling");
  TCase *core = tcase_create("core");
  tcase_add_test(core, test_modes);
  tcase_add_test(core, test_trend);
  tcase_add_test(core, test_jump);
  suite_add_tcase(s, core);
  TCase *errors = tcase_create("errors");
  tcase_add_test(errors, test_errors);
  suite_add_tcase(s, errors);
  return s;
}

int main(void) {
  return tu_run(buckling_suite());
}
