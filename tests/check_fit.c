/* tests/check_fit.c: fit.h on synthetic data of known answer.
 *
 *  eq3        Eq. 3 and Eqs. 4-5 agree (l1 = dL(F1), l2 = dL(F2)); the
 *             delta-method SEs of F2, l1, l2 equal a finite-difference
 *             propagation; noise-free data are recovered exactly; the
 *             length error enters as k ~ 1/L.
 *  coverage   over many seeds of noisy Eq. 3 data, each estimate lies
 *             within 3 (and 1) reported SEs of the truth at the normal
 *             rates, to a binomial tolerance computed below.
 *  refusals   curves that do not constrain both regimes are refused with
 *             the reason; bad input is an error.
 *  bootstrap  over shells: deterministic for a seed, comparable to the
 *             covariance SE when tensions are independent.
 *  two_lines  the split and both slopes of a piecewise-linear response.
 *  power      a known exponent is recovered; the t interval covers it at
 *             its nominal rate.
 *
 * True values are "high-entropy" (2.385, not 1).  Every tolerance says
 * where it comes from. */
#include <float.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_erf.h>
#include "shellbd.h"
#include "testutil.h"

/* The truth of the synthetic curves: an N = 250-like shell (f0/a, f0). */
static const double K1 = 2.385, K2 = 31.7, F1 = 6.1;

/* The tensions of a typical sweep (f0): both regimes sampled, the largest
 * tension below F2 = F1 K2 / K1 = 81.1 as in the paper's sweeps. */
static const double FORCES[] = { 1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 25,
                                 30, 40, 50, 60 };
enum { NF = sizeof FORCES / sizeof FORCES[0] };

/* The SE of each synthetic point: 1.5% of dL plus 0.004 a, like the
 * shell-to-shell scatter of 11 shells. */
static double point_se(double dL) { return 0.015 * dL + 0.004; }

/* ------------------------------------------------------------------ eq3 */

START_TEST(test_eq3_model_and_lengths) {
  /* The limits of Eq. 3: dL/F -> 1/k1 as F -> 0, and the slope -> 1/k2 as
   * F -> infinity.  At F = 1e-9 the relative correction is F/F1 (1 -
   * k1/k2) ~ 1.5e-10; at F = 1e9 and 2e9 the slope differs from 1/k2 by
   * O(F1/F)^2 ~ 4e-17 plus the cancellation error of the difference,
   * ~ 1e9 * eps / 1e9 ~ 1e-7 relative to 1/k2 = 0.0315. */
  ck_assert_close(shellbd_fit_eq3_model(K1, K2, F1, 1e-9) / 1e-9, 1.0 / K1,
                  1e-9 / K1);
  double slope = (shellbd_fit_eq3_model(K1, K2, F1, 2e9)
                  - shellbd_fit_eq3_model(K1, K2, F1, 1e9)) / 1e9;
  ck_assert_close(slope, 1.0 / K2, 1e-7);
  /* Eqs. 4-5 are Eq. 3 at F1 and F2: the same numbers by two routes,
   * equal to a few ulps (1e-14 relative). */
  shellbd_fit_result r = { .k1 = K1, .k2 = K2, .F1 = F1 };
  shellbd_fit_eq3_derive(&r);
  ck_assert_close(r.F2, F1 * K2 / K1, 1e-14 * r.F2);
  ck_assert_close(r.l1, shellbd_fit_eq3_model(K1, K2, F1, F1), 1e-14 * r.l1);
  ck_assert_close(r.l2, shellbd_fit_eq3_model(K1, K2, F1, r.F2), 1e-14 * r.l2);
  /* The paper: "Since k2 >> k1, l1 ~ F1/(2 k1) and l2/l1 ~ 4"; exactly
   * l2/l1 = 4 k2^2 / (k1 + k2)^2 (from Eqs. 4-5), = 3.46 here. */
  ck_assert_close(r.l2 / r.l1, 4.0 * K2 * K2 / ((K1 + K2) * (K1 + K2)), 1e-13);
}
END_TEST

/* F2, l1, l2 as functions of (k1, k2, F1), for the finite differences. */
static void derived(const double t[3], double out[3]) {
  shellbd_fit_result r = { .k1 = t[0], .k2 = t[1], .F1 = t[2] };
  shellbd_fit_eq3_derive(&r);
  out[0] = r.F2;
  out[1] = r.l1;
  out[2] = r.l2;
}

START_TEST(test_eq3_propagation) {
  /* A full, positive-definite covariance with correlations of both signs
   * (as a real fit has: k1 and F1 correlate positively). */
  const double sd[3] = { 0.0437, 1.93, 0.271 };
  const double rho[3][3] = { { 1, -0.31, 0.64 }, { -0.31, 1, 0.22 },
                             { 0.64, 0.22, 1 } };
  shellbd_fit_result r = { .k1 = K1, .k2 = K2, .F1 = F1 };
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r.covariance[i][j] = rho[i][j] * sd[i] * sd[j];
  shellbd_fit_eq3_derive(&r);
  ck_assert_close(r.k1_se, sd[0], 1e-15);
  ck_assert_close(r.k2_se, sd[1], 1e-15);
  ck_assert_close(r.F1_se, sd[2], 1e-15);
  /* Central differences with relative step h = 1e-5: truncation error
   * O(h^2) = 1e-10 relative, rounding eps/h ~ 2e-11; so the gradients and
   * the SEs agree to 1e-8 relative. */
  const double t0[3] = { K1, K2, F1 };
  double g[3][3];
  for (int p = 0; p < 3; p++) {
    double tp[3] = { t0[0], t0[1], t0[2] }, tm[3] = { t0[0], t0[1], t0[2] };
    double h = 1e-5 * t0[p];
    tp[p] += h;
    tm[p] -= h;
    double up[3], um[3];
    derived(tp, up);
    derived(tm, um);
    for (int q = 0; q < 3; q++)
      g[q][p] = (up[q] - um[q]) / (2 * h);
  }
  const double se[3] = { r.F2_se, r.l1_se, r.l2_se };
  for (int q = 0; q < 3; q++) {
    double v = 0;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        v += g[q][i] * r.covariance[i][j] * g[q][j];
    ck_assert_close(se[q], sqrt(v), 1e-8 * sqrt(v));
  }
}
END_TEST

START_TEST(test_eq3_length_error) {
  /* k = K/L: a relative SE rel of L adds rel k to the SE of k1 and k2 in
   * quadrature, nothing to F1 and F2 (F2 = F1 k2/k1 is scale-free), and
   * rel l in quadrature to l1 and l2 (l ~ L); exact algebra, so 1e-13. */
  shellbd_fit_result r = { .k1 = K1, .k2 = K2, .F1 = F1 };
  const double sd[3] = { 0.0437, 1.93, 0.271 };
  for (int i = 0; i < 3; i++)
    r.covariance[i][i] = sd[i] * sd[i];
  r.covariance[0][2] = r.covariance[2][0] = 0.5 * sd[0] * sd[2];
  shellbd_fit_eq3_derive(&r);
  shellbd_fit_result before = r;
  const double rel = 0.00731;
  shellbd_fit_eq3_add_length_error(&r, rel);
  ck_assert_close(r.k1_se, hypot(before.k1_se, rel * K1), 1e-13);
  ck_assert_close(r.k2_se, hypot(before.k2_se, rel * K2), 1e-13);
  ck_assert_close(r.F1_se, before.F1_se, 1e-15);
  ck_assert_close(r.F2_se, before.F2_se, 1e-12);
  /* The added variance of q is rel^2 (g_q . v)^2 with v = (-k1, -k2, 0):
   * g . v = l1 for l1 and l2 for l2 (both scale as L), 0 for F2. */
  ck_assert_close(r.l1_se, hypot(before.l1_se, rel * r.l1), 1e-13);
  ck_assert_close(r.l2_se, hypot(before.l2_se, rel * r.l2), 1e-13);
}
END_TEST

static void make_curve(gsl_rng *rng, double noise, double *dL, double *sigma) {
  for (int i = 0; i < NF; i++) {
    double truth = shellbd_fit_eq3_model(K1, K2, F1, FORCES[i]);
    sigma[i] = point_se(truth);
    dL[i] = noise != 0.0 ? truth + noise * gsl_ran_gaussian(rng, sigma[i])
                         : truth;
  }
}

START_TEST(test_eq3_exact_recovery) {
  double dL[NF], sigma[NF];
  make_curve(NULL, 0.0, dL, sigma);
  shellbd_fit_workspace *w = shellbd_fit_alloc(NF);
  ck_assert_ptr_nonnull(w);
  ck_assert_uint_eq(shellbd_fit_size(w), NF);
  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  shellbd_fit_result r;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_fit_eq3(w, FORCES, dL, sigma, &p, &r, &err),
                   SHELLBD_OK);
  /* Noise-free data: the minimum is the truth, chi2 = 0; the solver stops
   * at xtol = 1e-12 relative steps, so 1e-8 relative is generous. */
  ck_assert_close(r.k1, K1, 1e-8 * K1);
  ck_assert_close(r.k2, K2, 1e-8 * K2);
  ck_assert_close(r.F1, F1, 1e-8 * F1);
  ck_assert_msg(r.chi2 < 1e-16, "chi2 = %g", r.chi2);
  ck_assert_uint_eq(r.points, NF);
  ck_assert_uint_eq(r.dof, NF - 3);
  /* F1 = 6.1: tensions 1..6 below, 8..60 above; none above F2 = 81 */
  ck_assert_uint_eq(r.below_F1, 6);
  ck_assert_uint_eq(r.above_F1, 10);
  ck_assert_uint_eq(r.above_F2, 0);
  ck_assert_int_eq(shellbd_fit_eq3_check(&r, &p, &err), SHELLBD_OK);
  /* unweighted: the same minimum */
  p.weighted = 0;
  ck_assert_int_eq(shellbd_fit_eq3(w, FORCES, dL, NULL, &p, &r, &err),
                   SHELLBD_OK);
  ck_assert_close(r.k2, K2, 1e-8 * K2);
  ck_assert_msg(isnan(r.p_value), "p-value of an unweighted fit");
  shellbd_fit_free(w);
  shellbd_fit_free(NULL);
  ck_assert_ptr_null(shellbd_fit_alloc(3));   /* 3 points, 3 parameters */
}
END_TEST

/* The number of successes k such that a Binomial(M, p) count falls below
 * it with probability < alpha (lower) or above it with probability < alpha
 * (upper): the acceptance band of an observed rate. */
static void binomial_band(unsigned M, double p, double alpha, unsigned *lo,
                          unsigned *hi) {
  *lo = 0;
  while (*lo < M && gsl_cdf_binomial_P(*lo, p, M) < alpha)
    (*lo)++;
  *hi = M;
  while (*hi > 0 && gsl_cdf_binomial_Q(*hi - 1, p, M) < alpha)
    (*hi)--;
}

START_TEST(test_eq3_coverage) {
  /* Over M seeds, z = (estimate - truth)/SE is, for a correct linearised
   * covariance, standard normal to first order in the noise (1.5% here, so
   * the O(noise^2) bias and skewness are small against the SE): |z| <= 3
   * with probability p3 = erf(3/sqrt 2) = 0.99730 and |z| <= 1 with p1 =
   * erf(1/sqrt 2) = 0.68269.  The count within is Binomial(M, p); the band
   * leaves a probability < 1e-4 on each side (the seeds are fixed, so the
   * test is deterministic; the band says a correct implementation passes
   * for all but ~1 in 5000 choices of seeds).  The 1-SE rate catches SEs
   * too large as well as too small (twice the true SE would give 0.954;
   * half of it 0.383), which the 3-SE rate alone would not. */
  enum { M = 1000 };
  const double p3 = gsl_sf_erf(3.0 / M_SQRT2), p1 = gsl_sf_erf(1.0 / M_SQRT2);
  ck_assert_close(p3, 0.99730020393674, 1e-12);
  unsigned lo3, hi3, lo1, hi1;
  binomial_band(M, p3, 1e-4, &lo3, &hi3);
  binomial_band(M, p1, 1e-4, &lo1, &hi1);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20170834);
  shellbd_fit_workspace *w = shellbd_fit_alloc(NF);
  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  shellbd_fit_result truth = { .k1 = K1, .k2 = K2, .F1 = F1 };
  shellbd_fit_eq3_derive(&truth);
  const double t[6] = { K1, K2, F1, truth.F2, truth.l1, truth.l2 };
  static const char *names[6] = { "k1", "k2", "F1", "F2", "l1", "l2" };
  unsigned in3[6] = { 0 }, in1[6] = { 0 };
  for (int s = 0; s < M; s++) {
    double dL[NF], sigma[NF];
    make_curve(rng, 1.0, dL, sigma);
    shellbd_fit_result r;
    shellbd_error err = { 0 };
    ck_assert_msg(shellbd_fit_eq3(w, FORCES, dL, sigma, &p, &r, &err)
                      == SHELLBD_OK, "seed %d: %s", s, err.message);
    const double est[6] = { r.k1, r.k2, r.F1, r.F2, r.l1, r.l2 };
    const double se[6] = { r.k1_se, r.k2_se, r.F1_se, r.F2_se, r.l1_se,
                           r.l2_se };
    for (int q = 0; q < 6; q++) {
      double z = fabs(est[q] - t[q]) / se[q];
      in3[q] += z <= 3.0;
      in1[q] += z <= 1.0;
    }
  }
  for (int q = 0; q < 6; q++) {
    fprintf(stderr, "coverage %s: %u/%d within 3 SE (band %u..%u), %u/%d "
            "within 1 SE (band %u..%u)\n", names[q], in3[q], M, lo3, hi3,
            in1[q], M, lo1, hi1);
    ck_assert_msg(in3[q] >= lo3 && in3[q] <= hi3, "%s: %u of %d within 3 SE,"
                  " band %u..%u", names[q], in3[q], M, lo3, hi3);
    ck_assert_msg(in1[q] >= lo1 && in1[q] <= hi1, "%s: %u of %d within 1 SE,"
                  " band %u..%u", names[q], in1[q], M, lo1, hi1);
  }
  shellbd_fit_free(w);
  gsl_rng_free(rng);
}
END_TEST

START_TEST(test_eq3_scaled_covariance) {
  /* Data with SEs three times too small: chi2/dof ~ 9; --scale-errors
   * multiplies the covariance by chi2/dof, i.e. the SEs by sqrt(chi2/dof),
   * exactly (same minimum, same Jacobian). */
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 6871);
  double dL[NF], sigma[NF];
  make_curve(rng, 3.0, dL, sigma);
  shellbd_fit_workspace *w = shellbd_fit_alloc(NF);
  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  shellbd_fit_result plain, scaled;
  ck_assert_int_eq(shellbd_fit_eq3(w, FORCES, dL, sigma, &p, &plain, NULL),
                   SHELLBD_OK);
  p.scale_covariance = 1;
  ck_assert_int_eq(shellbd_fit_eq3(w, FORCES, dL, sigma, &p, &scaled, NULL),
                   SHELLBD_OK);
  ck_assert_msg(plain.chi2_dof > 1.0, "chi2/dof = %g", plain.chi2_dof);
  ck_assert_close(scaled.k2_se, plain.k2_se * sqrt(plain.chi2_dof),
                  1e-9 * scaled.k2_se);
  ck_assert_close(scaled.l1_se, plain.l1_se * sqrt(plain.chi2_dof),
                  1e-9 * scaled.l1_se);
  shellbd_fit_free(w);
  gsl_rng_free(rng);
}
END_TEST

/* ------------------------------------------------------------- refusals */

START_TEST(test_eq3_refusals) {
  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  shellbd_error err = { 0 };
  shellbd_fit_result r;
  /* (a) only the small-tension regime: every tension below F1/3, so the
   * fit cannot place F1 (or k2) and is refused, either by the check (F1
   * outside the tensions, or an SE above its value) or by the solver. */
  {
    const double F[6] = { 0.21, 0.43, 0.67, 0.88, 1.13, 1.41 };
    double dL[6], se[6];
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 4412);
    for (int i = 0; i < 6; i++) {
      double truth = shellbd_fit_eq3_model(K1, K2, F1, F[i]);
      se[i] = point_se(truth);
      dL[i] = truth + gsl_ran_gaussian(rng, se[i]);
    }
    shellbd_fit_workspace *w = shellbd_fit_alloc(6);
    int status = shellbd_fit_eq3(w, F, dL, se, &p, &r, &err);
    if (status == SHELLBD_OK)
      status = shellbd_fit_eq3_check(&r, &p, &err);
    ck_assert_msg(status == SHELLBD_EINVAL || status == SHELLBD_ENOCONV,
                  "accepted a curve below the crossover: %d", status);
    ck_assert_msg(err.message[0] != '\0', "no reason given");
    shellbd_fit_free(w);
    gsl_rng_free(rng);
  }
  /* (b) a straight line dL = F / 3.17: no stiffening, so no F1 gives
   * positive (1/k1, 1/k2) apart from k1 = k2 at the grid's ends: the fit
   * is refused. */
  {
    double dL[NF], se[NF];
    for (int i = 0; i < NF; i++) {
      dL[i] = FORCES[i] / 3.17;
      se[i] = point_se(dL[i]);
    }
    shellbd_fit_workspace *w = shellbd_fit_alloc(NF);
    int status = shellbd_fit_eq3(w, FORCES, dL, se, &p, &r, &err);
    if (status == SHELLBD_OK)
      status = shellbd_fit_eq3_check(&r, &p, &err);
    ck_assert_msg(status != SHELLBD_OK, "a straight line passed as two "
                  "regimes: F1 = %g +- %g", r.F1, r.F1_se);
    shellbd_fit_free(w);
  }
  /* (c) the check's own rules on a constructed result */
  shellbd_fit_result good = { .k1 = K1, .k2 = K2, .F1 = F1, .points = 16,
                              .dof = 13, .below_F1 = 6, .above_F1 = 10,
                              .force_min = 1, .force_max = 60,
                              .k1_se = 0.05, .k2_se = 2, .F1_se = 0.3 };
  ck_assert_int_eq(shellbd_fit_eq3_check(&good, &p, &err), SHELLBD_OK);
  shellbd_fit_result bad = good;
  bad.above_F1 = 2;
  ck_assert_int_eq(shellbd_fit_eq3_check(&bad, &p, &err), SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "above F1*") != NULL
                    && strstr(err.message, "k2") != NULL, "%s", err.message);
  bad = good;
  bad.below_F1 = 1;
  ck_assert_int_eq(shellbd_fit_eq3_check(&bad, &p, &err), SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "below F1*") != NULL, "%s", err.message);
  bad = good;
  bad.k2_se = 33.4;
  ck_assert_int_eq(shellbd_fit_eq3_check(&bad, &p, &err), SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "k2 = ") != NULL
                    && strstr(err.message, "SE") != NULL, "%s", err.message);
  bad = good;
  bad.F1 = 71.3;
  ck_assert_int_eq(shellbd_fit_eq3_check(&bad, &p, &err), SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "outside the measured tensions") != NULL,
                "%s", err.message);
  bad = good;
  bad.dof = 0;
  ck_assert_int_eq(shellbd_fit_eq3_check(&bad, &p, &err), SHELLBD_EINVAL);
  /* (d) bad input */
  double dL[NF], se[NF];
  make_curve(NULL, 0.0, dL, se);
  shellbd_fit_workspace *w = shellbd_fit_alloc(NF);
  se[4] = 0.0;
  ck_assert_int_eq(shellbd_fit_eq3(w, FORCES, dL, se, &p, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "standard error") != NULL, "%s",
                err.message);
  make_curve(NULL, 0.0, dL, se);
  double F[NF];
  memcpy(F, FORCES, sizeof F);
  F[0] = 0.0;   /* F = 0 carries no information and no weight */
  ck_assert_int_eq(shellbd_fit_eq3(w, F, dL, se, &p, &r, &err),
                   SHELLBD_EINVAL);
  dL[3] = NAN;
  ck_assert_int_eq(shellbd_fit_eq3(w, FORCES, dL, se, &p, &r, &err),
                   SHELLBD_EINVAL);
  shellbd_fit_free(w);
}
END_TEST

/* ------------------------------------------------------------ bootstrap */

/* m shells: L_s(0) = 7.07 (1 + 0.01 g), L_s(F) = L_s(0) + dL(F) + an
 * independent scatter 0.05 dL + 0.013 per tension; the curve's strain and
 * SE as the sweep forms them. */
static void make_shells(gsl_rng *rng, size_t m, double *L0, double *L,
                        double *dL, double *sigma) {
  for (size_t s = 0; s < m; s++) {
    L0[s] = 7.0711 * (1.0 + 0.01 * gsl_ran_gaussian(rng, 1.0));
    for (int j = 0; j < NF; j++) {
      double truth = shellbd_fit_eq3_model(K1, K2, F1, FORCES[j]);
      L[s * NF + j] = L0[s] + truth
                      + gsl_ran_gaussian(rng, 0.05 * truth + 0.013);
    }
  }
  double Lbar = 0;
  for (size_t s = 0; s < m; s++)
    Lbar += L0[s] / (double) m;
  for (int j = 0; j < NF; j++) {
    double e[64];
    for (size_t s = 0; s < m; s++)
      e[s] = (L[s * NF + j] - L0[s]) / L0[s];
    double mean, se;
    shellbd_stats_ensemble(e, m, &mean, &se);
    dL[j] = Lbar * mean;
    sigma[j] = Lbar * se;
  }
}

START_TEST(test_bootstrap) {
  enum { MS = 11, B = 400 };
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 57);
  double L0[MS], L[MS * NF], dL[NF], sigma[NF];
  make_shells(rng, MS, L0, L, dL, sigma);
  shellbd_fit_workspace *w = shellbd_fit_alloc(NF);
  shellbd_fit_bootstrap_workspace *b = shellbd_fit_bootstrap_alloc(NF, MS, B);
  ck_assert_ptr_nonnull(b);
  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  shellbd_fit_result r;
  ck_assert_int_eq(shellbd_fit_eq3(w, FORCES, dL, sigma, &p, &r, NULL),
                   SHELLBD_OK);
  shellbd_fit_bootstrap_result b1, b2;
  shellbd_error err = { 0 };
  gsl_rng_set(rng, 9931);
  ck_assert_int_eq(shellbd_fit_eq3_bootstrap(w, b, FORCES, L0, L, sigma, B,
                                             rng, &p, &b1, &err), SHELLBD_OK);
  gsl_rng_set(rng, 9931);
  ck_assert_int_eq(shellbd_fit_eq3_bootstrap(w, b, FORCES, L0, L, sigma, B,
                                             rng, &p, &b2, &err), SHELLBD_OK);
  /* the same seed, the same replicates, bit for bit */
  ck_assert(b1.se[SHELLBD_FIT_K2] == b2.se[SHELLBD_FIT_K2]
            && b1.mean[SHELLBD_FIT_L2] == b2.mean[SHELLBD_FIT_L2]);
  ck_assert_uint_eq(b1.replicates, B);
  ck_assert_uint_eq(b1.successful, B);
  /* With scatter independent across tensions, the covariance SE (from the
   * curve's SEs) and the bootstrap SE estimate the same sampling spread.
   * Each is itself an estimate from 11 shells: the relative SD of an SD
   * estimate with 10 dof is 1/sqrt(20) = 0.22, and the bootstrap is low by
   * sqrt(10/11) on average.  Their ratio therefore lies within a factor 2
   * of 1 (about 3 SDs of each) for every quantity. */
  const double cov[6] = { r.k1_se, r.k2_se, r.F1_se, r.F2_se, r.l1_se,
                          r.l2_se };
  for (int q = 0; q < SHELLBD_FIT_QUANTITIES; q++) {
    ck_assert_msg(b1.se[q] > 0.5 * cov[q] && b1.se[q] < 2.0 * cov[q],
                  "quantity %d: bootstrap SE %g, covariance SE %g", q,
                  b1.se[q], cov[q]);
    /* for a near-normal spread the SD and the percentile SE agree (their
     * ratio for 400 normal replicates is 1 within ~10%) */
    ck_assert_msg(b1.sd[q] > 0.7 * b1.se[q] && b1.sd[q] < 1.4 * b1.se[q],
                  "quantity %d: SD %g, percentile SE %g", q, b1.sd[q],
                  b1.se[q]);
    ck_assert(b1.low[q] < b1.mean[q] && b1.mean[q] < b1.high[q]);
  }
  /* The bootstrap mean of k1 is near the full-sample fit: within 3
   * bootstrap SEs (a mean of 400 replicates is far tighter than one). */
  ck_assert_close(b1.mean[SHELLBD_FIT_K1], r.k1, 3 * b1.se[SHELLBD_FIT_K1]);
  /* errors */
  ck_assert_int_eq(shellbd_fit_eq3_bootstrap(w, b, FORCES, L0, L, sigma,
                                             B + 1, rng, &p, &b1, &err),
                   SHELLBD_EINVAL);
  ck_assert_ptr_null(shellbd_fit_bootstrap_alloc(NF, MS, 0));
  shellbd_fit_bootstrap_workspace *one = shellbd_fit_bootstrap_alloc(NF, 1, B);
  ck_assert_int_eq(shellbd_fit_eq3_bootstrap(w, one, FORCES, L0, L, sigma, B,
                                             rng, &p, &b1, &err),
                   SHELLBD_EINVAL);
  shellbd_fit_bootstrap_free(one);
  shellbd_fit_workspace *w5 = shellbd_fit_alloc(5);
  ck_assert_int_eq(shellbd_fit_eq3_bootstrap(w5, b, FORCES, L0, L, sigma, B,
                                             rng, &p, &b1, &err),
                   SHELLBD_EINVAL);
  L0[3] = 0.0;
  ck_assert_int_eq(shellbd_fit_eq3_bootstrap(w, b, FORCES, L0, L, sigma, B,
                                             rng, &p, &b1, &err),
                   SHELLBD_EINVAL);
  shellbd_fit_free(w5);
  shellbd_fit_bootstrap_free(b);
  shellbd_fit_bootstrap_free(NULL);
  shellbd_fit_free(w);
  gsl_rng_free(rng);
}
END_TEST

/* ------------------------------------------------------------ two lines */

START_TEST(test_two_lines) {
  /* force = 0.137 x for x <= 3.1 um, then 0.137 * 3.1 + 1.23 (x - 3.1)
   * (the short and long spring constants of Fig. 4A's order of magnitude,
   * nN/um), sampled every 0.25 um from 0.125 to 7.875 um. */
  enum { NX = 32 };
  const double ks = 0.137, kl = 1.23, xb = 3.1;
  double x[NX], y[NX];
  for (int i = 0; i < NX; i++) {
    x[i] = 0.125 + 0.25 * i;
    y[i] = x[i] <= xb ? ks * x[i] : ks * xb + kl * (x[i] - xb);
  }
  shellbd_fit_two_lines_result r;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_fit_two_lines(x, y, NX, NAN, 3, &r, &err),
                   SHELLBD_OK);
  /* exact data: the split is between 2.875 and 3.125, the slopes exact
   * (rounding of a 16-point regression: 1e-12) */
  ck_assert(r.scanned);
  ck_assert_close(r.x_split, 3.0, 1e-12);
  ck_assert_uint_eq(r.short_regime.points, 12);
  ck_assert_uint_eq(r.long_regime.points, 20);
  ck_assert_close(r.short_regime.slope, ks, 1e-12);
  ck_assert_close(r.long_regime.slope, kl, 1e-12);
  /* noisy data (SD 0.03 nN): slopes within 4 reported SEs (a two-sided
   * normal tail of 6e-5 each; the SE is the regression's own) */
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 3301);
  for (int i = 0; i < NX; i++)
    y[i] += gsl_ran_gaussian(rng, 0.03);
  ck_assert_int_eq(shellbd_fit_two_lines(x, y, NX, NAN, 3, &r, &err),
                   SHELLBD_OK);
  ck_assert_close(r.short_regime.slope, ks, 4 * r.short_regime.slope_se);
  ck_assert_close(r.long_regime.slope, kl, 4 * r.long_regime.slope_se);
  /* a given split */
  ck_assert_int_eq(shellbd_fit_two_lines(x, y, NX, 4.4, 3, &r, &err),
                   SHELLBD_OK);
  ck_assert(!r.scanned);
  ck_assert_uint_eq(r.short_regime.points, 18);   /* x = 0.125 .. 4.375 */
  ck_assert_close(r.x_split, 4.4, 0);
  /* errors: a split leaving 2 points, too few points, unsorted x */
  ck_assert_int_eq(shellbd_fit_two_lines(x, y, NX, 0.4, 3, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_fit_two_lines(x, y, 5, NAN, 3, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_fit_two_lines(x, y, NX, NAN, 2, &r, &err),
                   SHELLBD_EINVAL);
  double t = x[5];
  x[5] = x[6];
  x[6] = t;
  ck_assert_int_eq(shellbd_fit_two_lines(x, y, NX, NAN, 3, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "ascending") != NULL, "%s", err.message);
  gsl_rng_free(rng);
}
END_TEST

/* ------------------------------------------------------------ power law */

static const double RADII[] = { 2.0, 2.2361, 3.1623, 3.5355, 5.0, 7.0711,
                                10.0, 12.247, 15.811, 19.365, 27.386 };
enum { NR = sizeof RADII / sizeof RADII[0] };

START_TEST(test_power_exact) {
  /* y = 0.4137 R^-0.25 (Eq. 7's exponent) exactly: the fit returns it to
   * rounding (1e-12), whatever the weights. */
  double y[NR], se[NR], work[3 * NR];
  for (int i = 0; i < NR; i++) {
    y[i] = 0.4137 * pow(RADII[i], -0.25);
    se[i] = 0.02 * y[i] * (1.0 + 0.1 * i);
  }
  shellbd_fit_power_result r;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_fit_power(RADII, y, se, NR, 0.95, work, &r, &err),
                   SHELLBD_OK);
  ck_assert_close(r.exponent, -0.25, 1e-12);
  ck_assert_close(r.prefactor, 0.4137, 1e-12);
  ck_assert_uint_eq(r.dof, NR - 2);
  /* t_{0.975, 9} = 2.262157 (tables) */
  ck_assert_close(r.t, 2.2621571628, 1e-9);
  ck_assert_int_eq(shellbd_fit_power(RADII, y, NULL, NR, 0.95, work, &r, &err),
                   SHELLBD_OK);
  ck_assert_close(r.exponent, -0.25, 1e-12);
  ck_assert(!r.weighted);
}
END_TEST

START_TEST(test_power_coverage) {
  /* ln y = ln A + alpha ln R + e, e ~ N(0, s^2) with s = 0.04 and y_se =
   * s y: the weights are equal in ln y, so the fit is ordinary least
   * squares in logs with the residual variance, and (alpha_hat - alpha)/se
   * is exactly Student t with n - 2 dof: the 95% interval covers alpha
   * with probability 0.95 exactly.  The count over M seeds is Binomial(M,
   * 0.95); the band leaves < 1e-4 on each side.  A normal quantile (1.96)
   * instead of t (2.262) would cover only 91.8%, outside the band. */
  enum { MSEEDS = 2000 };
  unsigned lo, hi;
  binomial_band(MSEEDS, 0.95, 1e-4, &lo, &hi);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1654);
  unsigned covered = 0;
  double mean = 0;
  for (int s = 0; s < MSEEDS; s++) {
    double y[NR], se[NR], work[3 * NR];
    for (int i = 0; i < NR; i++) {
      y[i] = 0.0731 * pow(RADII[i], -1.0) * exp(gsl_ran_gaussian(rng, 0.04));
      se[i] = 0.04 * y[i];
    }
    shellbd_fit_power_result r;
    ck_assert_int_eq(shellbd_fit_power(RADII, y, se, NR, 0.95, work, &r, NULL),
                     SHELLBD_OK);
    covered += r.ci_low <= -1.0 && -1.0 <= r.ci_high;
    mean += r.exponent / MSEEDS;
  }
  fprintf(stderr, "power law: 95%% interval covered alpha = -1 in %u of %d "
          "(band %u..%u); mean exponent %.5f\n", covered, MSEEDS, lo, hi,
          mean);
  ck_assert_msg(covered >= lo && covered <= hi, "covered %u of %d, band "
                "%u..%u", covered, MSEEDS, lo, hi);
  /* the estimator is unbiased: the mean of 2000 exponents is within 4 SDs
   * of -1; one exponent's SD is s / sqrt(sum (ln R - mean)^2) = 0.04 /
   * 2.07 = 0.019, so the mean's is 4.3e-4 */
  ck_assert_close(mean, -1.0, 4 * 4.3e-4);
  gsl_rng_free(rng);
}
END_TEST

START_TEST(test_power_errors) {
  double x[4] = { 1.5, 2.5, 3.5, 4.5 }, y[4] = { 1.1, 0.9, 0.8, 0.75 };
  double se[4] = { 0.1, 0.1, 0.1, 0.1 }, work[12];
  shellbd_fit_power_result r;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_fit_power(x, y, se, 2, 0.95, work, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_fit_power(x, y, se, 4, 1.0, work, &r, &err),
                   SHELLBD_EINVAL);
  y[2] = -0.8;
  ck_assert_int_eq(shellbd_fit_power(x, y, se, 4, 0.95, work, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "positive") != NULL, "%s", err.message);
  y[2] = 0.8;
  se[1] = 0.0;
  ck_assert_int_eq(shellbd_fit_power(x, y, se, 4, 0.95, work, &r, &err),
                   SHELLBD_EINVAL);
  se[1] = 0.1;
  double same[4] = { 2.5, 2.5, 2.5, 2.5 };
  ck_assert_int_eq(shellbd_fit_power(same, y, se, 4, 0.95, work, &r, &err),
                   SHELLBD_ESOLVER);
}
END_TEST

static Suite *fit_suite(void) {
  Suite *s = suite_create("fit");
  TCase *eq3 = tcase_create("eq3");
  tcase_add_test(eq3, test_eq3_model_and_lengths);
  tcase_add_test(eq3, test_eq3_propagation);
  tcase_add_test(eq3, test_eq3_length_error);
  tcase_add_test(eq3, test_eq3_exact_recovery);
  tcase_add_test(eq3, test_eq3_scaled_covariance);
  suite_add_tcase(s, eq3);
  TCase *coverage = tcase_create("coverage");
  tcase_set_timeout(coverage, 60);
  tcase_add_test(coverage, test_eq3_coverage);
  tcase_add_test(coverage, test_power_coverage);
  suite_add_tcase(s, coverage);
  TCase *errors = tcase_create("refusals");
  tcase_add_test(errors, test_eq3_refusals);
  tcase_add_test(errors, test_power_errors);
  suite_add_tcase(s, errors);
  TCase *boot = tcase_create("bootstrap");
  tcase_set_timeout(boot, 60);
  tcase_add_test(boot, test_bootstrap);
  suite_add_tcase(s, boot);
  TCase *lines = tcase_create("lines");
  tcase_add_test(lines, test_two_lines);
  tcase_add_test(lines, test_power_exact);
  suite_add_tcase(s, lines);
  return s;
}

int main(void) {
  gsl_set_error_handler_off();
  return tu_run(fit_suite());
}
