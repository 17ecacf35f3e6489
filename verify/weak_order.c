/* verify/weak_order.c: Euler-Maruyama is of first weak order in dt, the
 * stochastic Heun scheme of docs/examples/heun.c (a step type written
 * against integrator.h outside the library) of second order (check 3).
 *
 * System: two beads joined by a bond of rest length l and stiffness k, no
 * repulsion, no load; the observable is the mean extension <|q|>, q = r_1 -
 * r_2.  The rest length equals the thermal length sqrt(kT / k), so the
 * dimer is far from both its linear limits (l = 0: a Gaussian q; l >> the
 * thermal length: a 1-D oscillator in |q|), and the observable |q| is
 * nonlinear: <|q|>_dt = <|q|>_0 + c1 dt + c2 dt^2 + ... for a first-order
 * weak scheme, with c1 != 0.
 * The limit is known exactly from the Boltzmann law of q (the pair's
 * relative coordinate, U = k (|q| - l)^2 / 2):
 *   <|q|>_0 = int r^3 w(r) dr / int r^2 w(r) dr,  w = exp(-k (r - l)^2 / 2kT),
 * by adaptive quadrature (gsl_integration_qag, its error estimate kept).
 *
 * Method: <|q|> at four dt, each doubling the last (2 k dt / zeta = 0.05
 * ... 0.4), each from blocks of 0.1 tau (20 relaxation times zeta / 2k of
 * the bond, so the block means are independent: their SE is std /
 * sqrt(blocks), and their tau_int is checked); weighted least squares of
 * c0 + c1 dt + c2 dt^2 through the four points (gsl_multifit_wlinear: at
 * the largest dt the quadratic term of the bias is of the order of the SE,
 * so it is fitted rather than left to bias the intercept).  Checks:
 *   - the intercept c0 equals <|q|>_0 within 4 SE (plus the quadrature
 *     error): the scheme converges to the right law;
 *   - |c1| exceeds 4 SE: the bias is first order in dt and resolved (a
 *     scheme of zeroth weak order would fail the intercept, one of second
 *     order would leave c1 insignificant);
 *   - the model fits: chi^2 with 1 degree of freedom at most 10.8 (its
 *     p = 0.001 point).
 * The same four dt by the Heun scheme (same seeds), weak order 2 for the
 * additive noise of Eq. 2 (Kloeden & Platen 1992, sec. 15.1): its bias is
 * c2 dt^2 + c3 dt^3 + ..., so its model is c0 + c2 dt^2 + c3 dt^3 (the
 * leading term and the next, as Euler's is c0 + c1 dt + c2 dt^2; fitted
 * with a linear term instead, the full tier gave c1 = 0.023 +- 0.007 a/tau
 * at 3 SE from 0: the dt^3 term, resolved at 2 k dt / zeta = 0.4, leaks
 * into c1).  Checks: its intercept is the Boltzmann mean within 4 SE (plus
 * the quadrature error); its chi^2 (1 dof) at most 10.8; and, so that the
 * model can fail, Euler's four means under the same second-order model
 * give chi^2 above 10.8 (a first-order bias does not fit c0 + c2 dt^2 +
 * c3 dt^3; more noise makes this control harder to pass, not easier). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_integration.h>

#include "shellbd.h"
#include "verify.h"

/* docs/examples/heun.c */
extern const shellbd_integrator_type example_heun;

static const double k_bond = 100.0, rest = 0.01, kT = 0.01, zeta = 1.0;

typedef struct { int power; } moment;

static double integrand(double r, void *p)
{
  const moment *m = p;
  double u = k_bond * (r - rest) * (r - rest) / (2 * kT);
  return pow(r, m->power) * exp(-u);
}

/* <|q|>_0 and its quadrature error; the integrals run over l +- 14 thermal
 * lengths (cut at 0), beyond which w < exp(-98). */
static int exact_mean(double *mean, double *error)
{
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
  if (w == NULL)
    return 0;
  double s = sqrt(kT / k_bond), lo = fmax(0.0, rest - 14 * s),
         hi = rest + 14 * s;
  moment m3 = { 3 }, m2 = { 2 };
  gsl_function f3 = { integrand, &m3 }, f2 = { integrand, &m2 };
  double i3, e3, i2, e2;
  int status = gsl_integration_qag(&f3, lo, hi, 0, 1e-13, 1000,
                                   GSL_INTEG_GAUSS61, w, &i3, &e3);
  if (status == GSL_SUCCESS)
    status = gsl_integration_qag(&f2, lo, hi, 0, 1e-13, 1000,
                                 GSL_INTEG_GAUSS61, w, &i2, &e2);
  gsl_integration_workspace_free(w);
  if (status != GSL_SUCCESS)
    return 0;
  *mean = i3 / i2;
  *error = *mean * (e3 / i3 + e2 / i2);
  return 1;
}

/* The sample callback of a block: adds |q| of the state r to *data. */
static int add_length(void *data, const shellbd_network *net,
                      const double *r, unsigned long long step,
                      shellbd_error *err)
{
  (void) net;
  (void) step;
  (void) err;
  double *sum = data;
  double dx = r[1] - r[0], dy = r[3] - r[2], dz = r[5] - r[4];
  *sum += sqrt(dx * dx + dy * dy + dz * dz);
  return SHELLBD_OK;
}

/* <|q|> by step type `type` at time step dt over `blocks` blocks of 0.1
 * tau. */
static int mean_extension(const shellbd_integrator_type *type, double dt,
                          size_t blocks, unsigned long seed, double *mean,
                          double *se, shellbd_error *err)
{
  shellbd_network *net = shellbd_network_alloc(2);
  if (net == NULL)
    return SHELLBD_ENOMEM;
  net->species_table[0].k_exc = 0.0;
  net->mixing = SHELLBD_MIXING_PAPER;
  net->r[1] = rest;
  net->pole_min = 0;
  net->pole_max = 1;
  int status = shellbd_network_add_bond(net, 0, 1, rest, k_bond,
                                        SHELLBD_BOND_HARMONIC,
                                        SHELLBD_ORIGIN_SHELL);
  shellbd_bd *bd = status == SHELLBD_OK
                     ? shellbd_bd_alloc_with(net, type, "mt19937", seed, 0.3,
                                             err)
                     : NULL;
  double *block = malloc(blocks * sizeof *block);
  if (bd == NULL || block == NULL) {
    free(block);
    shellbd_bd_free(bd);
    shellbd_network_free(net);
    return status != SHELLBD_OK ? status : SHELLBD_ENOMEM;
  }
  const shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = kT,
                                .tension = 0.0 };
  const size_t per_block = (size_t) llround(0.1 / dt);
  /* a block: per_block steps, |q| summed after each */
  const shellbd_trajectory_params block_run = {
    .bd = p, .steps = per_block, .sample_steps = 1, .sample_first = 0
  };
  if (status == SHELLBD_OK)   /* burn-in: one block, no samples */
    status = shellbd_trajectory_run(bd, net, net->r, &block_run, NULL, NULL,
                                    NULL, err);
  for (size_t b = 0; b < blocks && status == SHELLBD_OK; b++) {
    double sum = 0;
    status = shellbd_trajectory_run(bd, net, net->r, &block_run, add_length,
                                    &sum, NULL, err);
    block[b] = sum / per_block;
  }
  if (status == SHELLBD_OK) {
    shellbd_series_stats st;
    status = shellbd_stats_series(block, blocks, &st);
    *mean = st.mean;
    /* independent blocks: s / sqrt(m); block averaging of the block means
     * agrees when tau_int ~ 1/2, which the caller prints */
    *se = sqrt(st.variance / blocks);
    if (status == SHELLBD_OK && st.tau_int > 1.0)
      fprintf(stderr, "weak_order: dt = %g: block means correlated "
              "(tau_int %.2f)\n", dt, st.tau_int);
  }
  free(block);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
  return status;
}

/* Weighted least squares of y = sum_k c_k x^power[k] (k < 3) through four
 * points: the coefficients, their SEs and chi^2 (1 degree of freedom). */
static int fit_powers(const double *x, const double *y, const double *se,
                      const int power[3], double c[3], double c_se[3],
                      double *chi2)
{
  gsl_matrix *X = gsl_matrix_alloc(4, 3), *cov = gsl_matrix_alloc(3, 3);
  gsl_vector *Y = gsl_vector_alloc(4), *W = gsl_vector_alloc(4),
             *cv = gsl_vector_alloc(3);
  gsl_multifit_linear_workspace *ws = gsl_multifit_linear_alloc(4, 3);
  int ok = X && cov && Y && W && cv && ws;
  if (ok) {
    for (size_t i = 0; i < 4; i++) {
      for (size_t k = 0; k < 3; k++)
        gsl_matrix_set(X, i, k, pow(x[i], power[k]));
      gsl_vector_set(Y, i, y[i]);
      gsl_vector_set(W, i, 1 / (se[i] * se[i]));
    }
    ok = gsl_multifit_wlinear(X, W, Y, cv, cov, chi2, ws) == GSL_SUCCESS;
  }
  if (ok)
    for (size_t k = 0; k < 3; k++) {
      c[k] = gsl_vector_get(cv, k);
      c_se[k] = sqrt(gsl_matrix_get(cov, k, k));
    }
  gsl_multifit_linear_free(ws);
  gsl_matrix_free(X);
  gsl_matrix_free(cov);
  gsl_vector_free(Y);
  gsl_vector_free(W);
  gsl_vector_free(cv);
  return ok;
}

/* The four means of scheme `type`; 0, or -1 after reporting the error. */
typedef struct {
  double mean[4], se[4];
} scheme_means;

/* A fit of the means: y = c[0] x^p[0] + c[1] x^p[1] + c[2] x^p[2]. */
typedef struct {
  double c[3], se[3], chi2;
} scheme_fit;

static const double dts[4] = { 2.5e-4, 5e-4, 1e-3, 2e-3 };
static const int first_order[3] = { 0, 1, 2 }, second_order[3] = { 0, 2, 3 };

static int measure(verify_run *run, const shellbd_integrator_type *type,
                   size_t blocks, const char *id, scheme_means *out)
{
  for (int i = 0; i < 4; i++) {
    shellbd_error err = { 0 };
    char key[32];
    /* the same seeds for both schemes: the same Gaussians (mt19937 draws
     * them in the same order, one set a step) */
    snprintf(key, sizeof key, "weak-order-%d", i);
    int status = mean_extension(type, dts[i], blocks,
                                shellbd_seed_derive(1, key), &out->mean[i],
                                &out->se[i], &err);
    if (status != SHELLBD_OK) {
      verify_error(run, id, "3",
                   err.message[0] ? err.message : shellbd_strerror(status));
      return -1;
    }
    verify_info(run, "%s: dt = %g (a = 2 k dt / zeta = %.2f): <|q|> = %.7f "
                "+- %.2g a", type->name, dts[i], 2 * k_bond * dts[i] / zeta,
                out->mean[i], out->se[i]);
  }
  return 0;
}

static int fit(verify_run *run, const char *name, const scheme_means *m,
               const int power[3], const char *id, scheme_fit *out)
{
  if (!fit_powers(dts, m->mean, m->se, power, out->c, out->se, &out->chi2)) {
    verify_error(run, id, "3", "the fit failed");
    return -1;
  }
  verify_info(run, "%s fit c0 + c%d dt^%d + c%d dt^%d: c0 = %.8f +- %.2g a, "
              "c%d = %.4g +- %.2g, c%d = %.4g +- %.2g, chi^2 = %.3g", name,
              power[1], power[1], power[2], power[2], out->c[0], out->se[0],
              power[1], out->c[1], out->se[1], power[2], out->c[2],
              out->se[2], out->chi2);
  return 0;
}

int main(void)
{
  gsl_set_error_handler_off();
  verify_run *run = verify_begin("weak_order");
  if (run == NULL)
    return 1;
  const int full = verify_tier_get() == VERIFY_TIER_FULL;
  const size_t blocks = full ? 1000000 : 100000;
  double exact, quad_error;
  if (!exact_mean(&exact, &quad_error)) {
    verify_error(run, "weak-order-limit", "3", "quadrature failed");
    return verify_end(run);
  }
  scheme_means em_means, heun_means;
  scheme_fit em, heun, em2;
  if (measure(run, shellbd_integrator_euler_maruyama, blocks,
              "weak-order-limit", &em_means) != 0
      || measure(run, &example_heun, blocks, "heun-weak-order-limit",
                 &heun_means) != 0
      || fit(run, "euler-maruyama", &em_means, first_order,
             "weak-order-limit", &em) != 0
      || fit(run, "heun", &heun_means, second_order,
             "heun-weak-order-limit", &heun) != 0
      || fit(run, "euler-maruyama (control)", &em_means, second_order,
             "heun-weak-order-control", &em2) != 0)
    return verify_end(run);
  char method[240], heun_method[240];
  snprintf(method, sizeof method, "dimer k = %g, l = %g, kT = %g, zeta = %g;"
           " <|q|> at dt = 2.5e-4 ... 2e-3 over %g tau each; weighted "
           "quadratic in dt", k_bond, rest, kT, zeta, 0.1 * blocks);
  snprintf(heun_method, sizeof heun_method, "the same by the Heun step type "
           "of docs/examples/heun.c, the same seeds; weighted c0 + c2 dt^2 + "
           "c3 dt^3");
  verify_report(run, &(verify_check) {
    .id = "weak-order-limit", .item = "3", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN,
    .claim = "the dt -> 0 extrapolation of the mean extension is the "
             "Boltzmann mean",
    .method = method,
    .source = "quadrature of the Boltzmann law of the dimer",
    .derivation = "4 SE of the intercept + the quadrature error",
    .unit = "a", .expected = exact, .tolerance = 4 * em.se[0] + quad_error,
    .measured = em.c[0], .se = em.se[0] });
  verify_report(run, &(verify_check) {
    .id = "weak-order-slope", .item = "3", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_ABOVE,
    .claim = "the bias of the mean extension is first order in dt and "
             "resolved",
    .method = method, .source = "first weak order: |slope| > 0",
    .derivation = "4 SE of the slope", .unit = "a/tau",
    .expected = 0.0, .tolerance = 4 * em.se[1], .measured = fabs(em.c[1]),
    .se = em.se[1] });
  verify_report(run, &(verify_check) {
    .id = "weak-order-line", .item = "3", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN,
    .claim = "the four means follow c0 + c1 dt + c2 dt^2",
    .method = method, .source = "chi^2 of the weighted fit, 1 dof",
    .derivation = "chi^2 <= 10.8, the p = 0.001 point of chi^2(1)",
    .unit = "", .expected = 0.0, .tolerance = 10.8, .measured = em.chi2,
    .se = NAN });
  verify_report(run, &(verify_check) {
    .id = "heun-weak-order-limit", .item = "3", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN,
    .claim = "Heun: the dt -> 0 extrapolation of the mean extension is the "
             "Boltzmann mean",
    .method = heun_method,
    .source = "quadrature of the Boltzmann law of the dimer",
    .derivation = "4 SE of the intercept + the quadrature error",
    .unit = "a", .expected = exact, .tolerance = 4 * heun.se[0] + quad_error,
    .measured = heun.c[0], .se = heun.se[0] });
  verify_report(run, &(verify_check) {
    .id = "heun-weak-order-line", .item = "3", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN,
    .claim = "Heun: the four means follow c0 + c2 dt^2 + c3 dt^3 (no "
             "first-order term)",
    .method = heun_method, .source = "chi^2 of the weighted fit, 1 dof",
    .derivation = "chi^2 <= 10.8, the p = 0.001 point of chi^2(1)",
    .unit = "", .expected = 0.0, .tolerance = 10.8, .measured = heun.chi2,
    .se = NAN });
  verify_report(run, &(verify_check) {
    .id = "heun-weak-order-control", .item = "3",
    .kind = VERIFY_CORRECTNESS, .compare = VERIFY_ABOVE,
    .claim = "the second-order model refuses Euler-Maruyama's means (the "
             "Heun checks can fail)",
    .method = "Euler-Maruyama's four means fitted by c0 + c2 dt^2 + c3 dt^3",
    .source = "a first-order bias is not c2 dt^2 + c3 dt^3",
    .derivation = "chi^2 > 10.8, the p = 0.001 point of chi^2(1)",
    .unit = "", .expected = 0.0, .tolerance = 10.8, .measured = em2.chi2,
    .se = NAN });
  return verify_end(run);
}
