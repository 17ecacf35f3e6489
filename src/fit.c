/* fit.c: the fits of shellbd/fit.h.
 *
 * Eq. 3, written with the compliances c1 = 1/k1, c2 = 1/k2:
 *   dL(F) = F (c1 F1 + c2 F) / (F1 + F),
 * which is dL = F/k1 for F << F1 and dL = F/k2 + F1 (c1 - c2) for
 * F >> F1.  For fixed F1 it is linear in (c1, c2): the start of the
 * nonlinear fit is the best point of a log-spaced scan over F1 with
 * (c1, c2) from the 2 x 2 weighted normal equations (variable projection),
 * so the solver never starts far from the minimum.  The solver then fits
 * (k1, k2, F1) directly, with the Jacobian
 *   d dL/dk1 = -F F1 / (k1^2 (F1 + F)),
 *   d dL/dk2 = -F^2  / (k2^2 (F1 + F)),
 *   d dL/dF1 =  F^2 (c1 - c2) / (F1 + F)^2,
 * and the covariance (J' W J)^-1 at the minimum.  Eqs. 4-5 and F2 follow
 * by the delta method with the full covariance (shellbd_fit_eq3_derive). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "shellbd/fit.h"

/* ------------------------------------------------------------ Eq. 3 */

void shellbd_fit_params_default(shellbd_fit_params *p)
{
  *p = (shellbd_fit_params) {
    .max_iter = 500, .xtol = 1e-12, .gtol = 1e-12, .ftol = 0.0,
    .grid = 64, .grid_low = 0.2, .grid_high = 5.0,
    .weighted = 1, .scale_covariance = 0,
    .min_points_regime = 3, .max_relative_se = 1.0
  };
}

double shellbd_fit_eq3_model(double k1, double k2, double F1, double F)
{
  return F * (F1 / k1 + F / k2) / (F1 + F);
}

struct shellbd_fit_workspace {
  size_t n;
  gsl_multifit_nlinear_workspace *solver;
  gsl_vector *x;        /* (k1, k2, F1) */
  gsl_vector *weights;  /* 1 / sigma^2 */
  gsl_vector *gradient; /* J' r at the solution */
  gsl_matrix *covariance;
  /* the data of the current fit, for the callbacks */
  const double *force, *dL;
};

shellbd_fit_workspace *shellbd_fit_alloc(size_t n)
{
  if (n < 4)
    return NULL;
  shellbd_fit_workspace *w = calloc(1, sizeof *w);
  if (w == NULL)
    return NULL;
  w->n = n;
  gsl_multifit_nlinear_parameters params =
      gsl_multifit_nlinear_default_parameters();
  /* Levenberg-Marquardt with More's scaling: k2 is typically 10-100 times
   * k1, so the parameters need scaling by the Jacobian's columns. */
  params.trs = gsl_multifit_nlinear_trs_lm;
  params.scale = gsl_multifit_nlinear_scale_more;
  w->solver = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params,
                                         n, 3);
  w->x = gsl_vector_alloc(3);
  w->weights = gsl_vector_alloc(n);
  w->gradient = gsl_vector_alloc(3);
  w->covariance = gsl_matrix_alloc(3, 3);
  if (w->solver == NULL || w->x == NULL || w->weights == NULL
      || w->gradient == NULL || w->covariance == NULL) {
    shellbd_fit_free(w);
    return NULL;
  }
  return w;
}

void shellbd_fit_free(shellbd_fit_workspace *w)
{
  if (w == NULL)
    return;
  if (w->solver != NULL)
    gsl_multifit_nlinear_free(w->solver);
  if (w->x != NULL)
    gsl_vector_free(w->x);
  if (w->weights != NULL)
    gsl_vector_free(w->weights);
  if (w->gradient != NULL)
    gsl_vector_free(w->gradient);
  if (w->covariance != NULL)
    gsl_matrix_free(w->covariance);
  free(w);
}

size_t shellbd_fit_size(const shellbd_fit_workspace *w)
{
  return w->n;
}

/* Residuals model - data (GSL applies the weights). */
static int eq3_f(const gsl_vector *x, void *data, gsl_vector *f)
{
  const shellbd_fit_workspace *w = data;
  double k1 = gsl_vector_get(x, 0), k2 = gsl_vector_get(x, 1),
         F1 = gsl_vector_get(x, 2);
  for (size_t i = 0; i < w->n; i++)
    gsl_vector_set(f, i, shellbd_fit_eq3_model(k1, k2, F1, w->force[i])
                             - w->dL[i]);
  return GSL_SUCCESS;
}

static int eq3_df(const gsl_vector *x, void *data, gsl_matrix *J)
{
  const shellbd_fit_workspace *w = data;
  double k1 = gsl_vector_get(x, 0), k2 = gsl_vector_get(x, 1),
         F1 = gsl_vector_get(x, 2);
  for (size_t i = 0; i < w->n; i++) {
    double F = w->force[i], s = F1 + F;
    gsl_matrix_set(J, i, 0, -F * F1 / (k1 * k1 * s));
    gsl_matrix_set(J, i, 1, -F * F / (k2 * k2 * s));
    gsl_matrix_set(J, i, 2, F * F * (1.0 / k1 - 1.0 / k2) / (s * s));
  }
  return GSL_SUCCESS;
}

/* The best (c1, c2) for fixed F1 and its chi2; 0 when (c1, c2) is not
 * positive or the normal equations are singular. */
static int eq3_linear(const double *force, const double *dL,
                      const double *wt, size_t n, double F1, double *c1,
                      double *c2, double *chi2)
{
  double saa = 0, sab = 0, sbb = 0, say = 0, sby = 0;
  for (size_t i = 0; i < n; i++) {
    double F = force[i], a = F * F1 / (F1 + F), b = F * F / (F1 + F);
    saa += wt[i] * a * a;
    sab += wt[i] * a * b;
    sbb += wt[i] * b * b;
    say += wt[i] * a * dL[i];
    sby += wt[i] * b * dL[i];
  }
  double det = saa * sbb - sab * sab;
  if (!(det > 1e-14 * saa * sbb))
    return 0;
  *c1 = (say * sbb - sby * sab) / det;
  *c2 = (sby * saa - say * sab) / det;
  if (!(*c1 > 0.0) || !(*c2 > 0.0))
    return 0;
  double sum = 0;
  for (size_t i = 0; i < n; i++) {
    double F = force[i];
    double r = F * (*c1 * F1 + *c2 * F) / (F1 + F) - dL[i];
    sum += wt[i] * r * r;
  }
  *chi2 = sum;
  return 1;
}

void shellbd_fit_eq3_derive(shellbd_fit_result *r)
{
  const double k1 = r->k1, k2 = r->k2, F1 = r->F1;
  r->F2 = F1 * k2 / k1;
  r->l1 = F1 * (k1 + k2) / (2.0 * k1 * k2);              /* Eq. 4 */
  r->l2 = 2.0 * r->F2 / (k1 + k2);                       /* Eq. 5 */
  /* gradients with respect to (k1, k2, F1) */
  const double s = k1 + k2;
  const double g_F2[3] = { -F1 * k2 / (k1 * k1), F1 / k1, k2 / k1 };
  const double g_l1[3] = { -F1 / (2.0 * k1 * k1), -F1 / (2.0 * k2 * k2),
                           (1.0 / k1 + 1.0 / k2) / 2.0 };
  const double g_l2[3] = { -2.0 * F1 * k2 * (2.0 * k1 + k2) / (k1 * k1 * s * s),
                           2.0 * F1 / (s * s), 2.0 * k2 / (k1 * s) };
  const double *g[3] = { g_F2, g_l1, g_l2 };
  double *se[3] = { &r->F2_se, &r->l1_se, &r->l2_se };
  for (int q = 0; q < 3; q++) {
    double v = 0;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        v += g[q][i] * r->covariance[i][j] * g[q][j];
    *se[q] = sqrt(fmax(v, 0.0));
  }
  r->k1_se = sqrt(fmax(r->covariance[0][0], 0.0));
  r->k2_se = sqrt(fmax(r->covariance[1][1], 0.0));
  r->F1_se = sqrt(fmax(r->covariance[2][2], 0.0));
}

void shellbd_fit_eq3_add_length_error(shellbd_fit_result *r, double rel)
{
  /* k = K / L with K fitted: dk = -k dL/L; F1 does not involve L. */
  const double v[3] = { -r->k1, -r->k2, 0.0 };
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r->covariance[i][j] += rel * rel * v[i] * v[j];
  shellbd_fit_eq3_derive(r);
}

/* Counts of tensions below and above F1 and F2, and their range. */
static void eq3_counts(const double *force, size_t n, shellbd_fit_result *r)
{
  r->below_F1 = r->above_F1 = r->above_F2 = 0;
  r->force_min = INFINITY;
  r->force_max = -INFINITY;
  for (size_t i = 0; i < n; i++) {
    double F = force[i];
    r->below_F1 += F < r->F1;
    r->above_F1 += F > r->F1;
    r->above_F2 += F > r->F2;
    r->force_min = fmin(r->force_min, F);
    r->force_max = fmax(r->force_max, F);
  }
}

int shellbd_fit_eq3(shellbd_fit_workspace *w, const double *force,
                    const double *dL, const double *sigma,
                    const shellbd_fit_params *p, shellbd_fit_result *r,
                    shellbd_error *err)
{
  const size_t n = w->n;
  double fmin_ = INFINITY, fmax_ = 0;
  for (size_t i = 0; i < n; i++) {
    if (!(force[i] > 0.0) || !isfinite(force[i]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "Eq. 3 fit: tension %g: expected F > 0",
                               force[i]);
    if (!isfinite(dL[i]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "Eq. 3 fit: extension at F = %g is not finite",
                               force[i]);
    if (p->weighted && (!(sigma[i] > 0.0) || !isfinite(sigma[i])))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "Eq. 3 fit: standard error %g at F = %g: "
                               "weights need SE > 0 (at least 2 shells)",
                               sigma[i], force[i]);
    gsl_vector_set(w->weights, i,
                   p->weighted ? 1.0 / (sigma[i] * sigma[i]) : 1.0);
    fmin_ = fmin(fmin_, force[i]);
    fmax_ = fmax(fmax_, force[i]);
  }
  if (p->grid < 2 || !(p->grid_low > 0.0) || !(p->grid_high > 0.0))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "Eq. 3 fit: the F1 scan needs grid >= 2 and "
                             "positive bounds");

  /* the start: a scan over F1 with (c1, c2) linear */
  const double *wt = gsl_vector_const_ptr(w->weights, 0);
  const double lo = log(p->grid_low * fmin_), hi = log(p->grid_high * fmax_);
  double best = INFINITY, best_F1 = NAN, best_c1 = NAN, best_c2 = NAN;
  for (size_t g = 0; g < p->grid; g++) {
    double F1 = exp(lo + (hi - lo) * (double) g / (double) (p->grid - 1));
    double c1, c2, chi2;
    if (eq3_linear(force, dL, wt, n, F1, &c1, &c2, &chi2) && chi2 < best) {
      best = chi2;
      best_F1 = F1;
      best_c1 = c1;
      best_c2 = c2;
    }
  }
  if (!isfinite(best))
    return shellbd_error_set(err, SHELLBD_ENOCONV,
                             "Eq. 3 fit: no F1 in %g..%g gives positive k1 "
                             "and k2: the curve shows no two-regime response",
                             exp(lo), exp(hi));

  gsl_vector_set(w->x, 0, 1.0 / best_c1);
  gsl_vector_set(w->x, 1, 1.0 / best_c2);
  gsl_vector_set(w->x, 2, best_F1);
  w->force = force;
  w->dL = dL;
  gsl_multifit_nlinear_fdf fdf = {
    .f = eq3_f, .df = eq3_df, .fvv = NULL, .n = n, .p = 3, .params = w
  };
  int status = gsl_multifit_nlinear_winit(w->x, w->weights, &fdf, w->solver);
  if (status != GSL_SUCCESS)
    return shellbd_error_set(err, SHELLBD_ESOLVER,
                             "Eq. 3 fit: gsl_multifit_nlinear_winit: %s",
                             gsl_strerror(status));
  int info = 0;
  status = gsl_multifit_nlinear_driver(p->max_iter, p->xtol, p->gtol, p->ftol,
                                       NULL, NULL, &info, w->solver);
  const gsl_vector *x = gsl_multifit_nlinear_position(w->solver);
  const gsl_vector *f = gsl_multifit_nlinear_residual(w->solver);
  const gsl_matrix *J = gsl_multifit_nlinear_jac(w->solver);
  double chi2;
  if (gsl_blas_ddot(f, f, &chi2) != GSL_SUCCESS
      || gsl_blas_dgemv(CblasTrans, 1.0, J, f, 0.0, w->gradient) != GSL_SUCCESS)
    return shellbd_error_set(err, SHELLBD_ESOLVER, "Eq. 3 fit: BLAS failed");
  if (status != GSL_SUCCESS) {
    /* The trust region can stop making progress exactly at the minimum
     * (the step is below rounding).  Accept that when the scaled gradient
     * |g_i x_i|, the change of chi2/2 per unit relative change of each
     * parameter, is negligible against chi2. */
    double g = 0;
    for (size_t i = 0; i < 3; i++)
      g = fmax(g, fabs(gsl_vector_get(w->gradient, i) * gsl_vector_get(x, i)));
    if (!(g <= 1e-6 * fmax(chi2, 1e-20)) && !(g <= 1e-24))
      return shellbd_error_set(err, SHELLBD_ENOCONV,
                               "Eq. 3 fit: %s after %zu iterations "
                               "(scaled gradient %.3g)",
                               status == GSL_EMAXITER ? "no convergence"
                                                      : gsl_strerror(status),
                               gsl_multifit_nlinear_niter(w->solver), g);
  }
  *r = (shellbd_fit_result) { 0 };
  r->k1 = gsl_vector_get(x, 0);
  r->k2 = gsl_vector_get(x, 1);
  r->F1 = gsl_vector_get(x, 2);
  if (!(r->k1 > 0.0) || !(r->k2 > 0.0) || !(r->F1 > 0.0)
      || !isfinite(r->k1 + r->k2 + r->F1))
    return shellbd_error_set(err, SHELLBD_ENOCONV,
                             "Eq. 3 fit: the solution left the physical "
                             "domain (k1 = %g, k2 = %g, F1 = %g)",
                             r->k1, r->k2, r->F1);
  status = gsl_multifit_nlinear_covar(J, 0.0, w->covariance);
  if (status != GSL_SUCCESS)
    return shellbd_error_set(err, SHELLBD_ESOLVER,
                             "Eq. 3 fit: covariance: %s", gsl_strerror(status));
  r->points = n;
  r->dof = n - 3;
  r->iterations = gsl_multifit_nlinear_niter(w->solver);
  r->chi2 = chi2;
  r->chi2_dof = chi2 / (double) r->dof;
  r->p_value = p->weighted ? gsl_cdf_chisq_Q(chi2, (double) r->dof) : NAN;
  double scale = 1.0;
  if (!p->weighted)
    scale = r->chi2_dof;   /* unit weights: the residual variance */
  else if (p->scale_covariance && r->chi2_dof > 1.0)
    scale = r->chi2_dof;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r->covariance[i][j] = scale * gsl_matrix_get(w->covariance, i, j);
  shellbd_fit_eq3_derive(r);
  eq3_counts(force, n, r);
  return SHELLBD_OK;
}

int shellbd_fit_eq3_check(const shellbd_fit_result *r,
                          const shellbd_fit_params *p, shellbd_error *err)
{
  if (r->dof == 0)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%zu tensions leave no degree of freedom for "
                             "3 parameters", r->points);
  if (!(r->F1 >= r->force_min && r->F1 <= r->force_max))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "F1* = %.4g lies outside the measured tensions "
                             "%.4g..%.4g: the curve does not show the "
                             "crossover", r->F1, r->force_min, r->force_max);
  if (r->below_F1 < p->min_points_regime)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "only %zu tension%s below F1* = %.4g (need %zu):"
                             " the small-tension regime (k1) is not "
                             "constrained", r->below_F1,
                             r->below_F1 == 1 ? "" : "s", r->F1,
                             p->min_points_regime);
  if (r->above_F1 < p->min_points_regime)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "only %zu tension%s above F1* = %.4g (need %zu):"
                             " the large-tension regime (k2) is not "
                             "constrained", r->above_F1,
                             r->above_F1 == 1 ? "" : "s", r->F1,
                             p->min_points_regime);
  const struct { const char *name; double value, se; } q[] = {
    { "k1", r->k1, r->k1_se }, { "k2", r->k2, r->k2_se },
    { "F1*", r->F1, r->F1_se },
  };
  for (size_t k = 0; k < 3; k++)
    if (!(q[k].se <= p->max_relative_se * q[k].value))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "%s = %.4g has SE %.4g, more than %g times its"
                               " value: not constrained by the curve",
                               q[k].name, q[k].value, q[k].se,
                               p->max_relative_se);
  return SHELLBD_OK;
}

/* ------------------------------------------------------------ bootstrap */

struct shellbd_fit_bootstrap_workspace {
  size_t n, m, capacity;
  size_t *pick;    /* m */
  double *dL;      /* n */
  double *values;  /* SHELLBD_FIT_QUANTITIES x capacity, sorted */
  double *ordered; /* the same in replicate order, NAN where a fit failed */
};

shellbd_fit_bootstrap_workspace *shellbd_fit_bootstrap_alloc(size_t n,
                                                             size_t m,
                                                             size_t replicates)
{
  if (n == 0 || m == 0 || replicates == 0)
    return NULL;
  shellbd_fit_bootstrap_workspace *b = calloc(1, sizeof *b);
  if (b == NULL)
    return NULL;
  b->n = n;
  b->m = m;
  b->capacity = replicates;
  b->pick = malloc(m * sizeof *b->pick);
  b->dL = malloc(n * sizeof *b->dL);
  b->values = malloc(SHELLBD_FIT_QUANTITIES * replicates * sizeof *b->values);
  b->ordered = malloc(SHELLBD_FIT_QUANTITIES * replicates * sizeof *b->ordered);
  if (b->pick == NULL || b->dL == NULL || b->values == NULL
      || b->ordered == NULL) {
    shellbd_fit_bootstrap_free(b);
    return NULL;
  }
  return b;
}

void shellbd_fit_bootstrap_free(shellbd_fit_bootstrap_workspace *b)
{
  if (b == NULL)
    return;
  free(b->pick);
  free(b->dL);
  free(b->values);
  free(b->ordered);
  free(b);
}

int shellbd_fit_eq3_bootstrap(shellbd_fit_workspace *w,
                              shellbd_fit_bootstrap_workspace *b,
                              const double *force, const double *length0,
                              const double *length, const double *sigma,
                              size_t replicates, gsl_rng *rng,
                              const shellbd_fit_params *p,
                              shellbd_fit_bootstrap_result *out,
                              shellbd_error *err)
{
  const size_t n = b->n, m = b->m;
  if (w->n != n)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "bootstrap: fit workspace for %zu tensions, "
                             "data for %zu", w->n, n);
  if (replicates > b->capacity)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "bootstrap: %zu replicates, workspace for %zu",
                             replicates, b->capacity);
  if (m < 2)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "bootstrap: needs at least 2 shells, got %zu", m);
  for (size_t s = 0; s < m; s++)
    if (!(length0[s] > 0.0) || !isfinite(length0[s]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "bootstrap: shell %zu has zero-tension "
                               "extension %g", s, length0[s]);
  const size_t cap = b->capacity;
  size_t good = 0;
  for (size_t rep = 0; rep < replicates; rep++) {
    double L0 = 0;
    for (size_t k = 0; k < m; k++) {
      b->pick[k] = (size_t) gsl_rng_uniform_int(rng, (unsigned long) m);
      L0 += length0[b->pick[k]];
    }
    L0 /= (double) m;
    for (size_t j = 0; j < n; j++) {
      double strain = 0;
      for (size_t k = 0; k < m; k++) {
        size_t s = b->pick[k];
        strain += (length[s * n + j] - length0[s]) / length0[s];
      }
      b->dL[j] = L0 * strain / (double) m;
    }
    shellbd_fit_result r;
    if (shellbd_fit_eq3(w, force, b->dL, sigma, p, &r, NULL) != SHELLBD_OK) {
      for (int q = 0; q < SHELLBD_FIT_QUANTITIES; q++)
        b->ordered[q * cap + rep] = NAN;
      continue;
    }
    const double v[SHELLBD_FIT_QUANTITIES] = { r.k1, r.k2, r.F1, r.F2, r.l1,
                                               r.l2 };
    for (int q = 0; q < SHELLBD_FIT_QUANTITIES; q++) {
      b->values[q * cap + good] = v[q];
      b->ordered[q * cap + rep] = v[q];
    }
    good++;
  }
  out->replicates = replicates;
  out->successful = good;
  /* The central 68.27% interval is +-1 SD of a normal distribution. */
  const double lo68 = 0.5 * (1.0 - 0.682689492137086),
               hi68 = 1.0 - lo68;
  for (int q = 0; q < SHELLBD_FIT_QUANTITIES; q++) {
    double *v = b->values + q * cap;
    out->mean[q] = out->sd[q] = out->se[q] = out->low[q] = out->high[q] = NAN;
    if (good == 0)
      continue;
    out->mean[q] = gsl_stats_mean(v, 1, good);
    if (good < 2)
      continue;
    out->sd[q] = gsl_stats_sd_m(v, 1, good, out->mean[q]);
    gsl_sort(v, 1, good);
    out->se[q] = 0.5 * (gsl_stats_quantile_from_sorted_data(v, 1, good, hi68)
                        - gsl_stats_quantile_from_sorted_data(v, 1, good,
                                                              lo68));
    out->low[q] = gsl_stats_quantile_from_sorted_data(v, 1, good, 0.025);
    out->high[q] = gsl_stats_quantile_from_sorted_data(v, 1, good, 0.975);
  }
  return SHELLBD_OK;
}

const double *shellbd_fit_bootstrap_replicates(
    const shellbd_fit_bootstrap_workspace *b, int quantity)
{
  if (b == NULL || quantity < 0 || quantity >= SHELLBD_FIT_QUANTITIES)
    return NULL;
  return b->ordered + (size_t) quantity * b->capacity;
}

/* ------------------------------------------------------------ two lines */

static int fit_line(const double *x, const double *y, size_t n,
                    shellbd_fit_line *line, shellbd_error *err)
{
  double c0, c1, cov00, cov01, cov11, sumsq;
  int status = gsl_fit_linear(x, 1, y, 1, n, &c0, &c1, &cov00, &cov01, &cov11,
                              &sumsq);
  if (status != GSL_SUCCESS || !isfinite(c1) || !isfinite(cov11))
    return shellbd_error_set(err, SHELLBD_ESOLVER,
                             "straight-line fit of %zu points failed (%s)", n,
                             status != GSL_SUCCESS ? gsl_strerror(status)
                                                   : "all x equal?");
  *line = (shellbd_fit_line) {
    .slope = c1, .slope_se = sqrt(cov11), .intercept = c0,
    .intercept_se = sqrt(cov00), .rss = sumsq, .points = n
  };
  return SHELLBD_OK;
}

static int split_fit(const double *x, const double *y, size_t n, size_t k,
                     shellbd_fit_two_lines_result *out, shellbd_error *err)
{
  int status = fit_line(x, y, k, &out->short_regime, err);
  if (status == SHELLBD_OK)
    status = fit_line(x + k, y + k, n - k, &out->long_regime, err);
  if (status == SHELLBD_OK) {
    out->rss = out->short_regime.rss + out->long_regime.rss;
    out->x_split = 0.5 * (x[k - 1] + x[k]);
  }
  return status;
}

int shellbd_fit_two_lines(const double *x, const double *y, size_t n,
                          double x_split, size_t min_points,
                          shellbd_fit_two_lines_result *out,
                          shellbd_error *err)
{
  if (min_points < 3)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "two-regime fit: each line needs at least 3 "
                             "points for a standard error, got min %zu",
                             min_points);
  if (n < 2 * min_points)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "two-regime fit: %zu points, need at least %zu "
                             "(%zu per regime)", n, 2 * min_points,
                             min_points);
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(x[i]) || !isfinite(y[i]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "two-regime fit: point %zu is not finite", i);
    if (i > 0 && x[i] < x[i - 1])
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "two-regime fit: x not ascending at point %zu",
                               i);
  }
  if (!isnan(x_split)) {
    size_t k = 0;
    while (k < n && x[k] <= x_split)
      k++;
    if (k < min_points || n - k < min_points)
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "two-regime fit: the break at %g leaves %zu "
                               "and %zu points (need %zu on each side)",
                               x_split, k, n - k, min_points);
    int status = split_fit(x, y, n, k, out, err);
    out->x_split = x_split;
    out->scanned = 0;
    return status;
  }
  shellbd_fit_two_lines_result best = { 0 }, trial;
  best.rss = INFINITY;
  for (size_t k = min_points; k + min_points <= n; k++) {
    /* a split between equal x would not separate the regimes */
    if (x[k] == x[k - 1])
      continue;
    int status = split_fit(x, y, n, k, &trial, err);
    if (status != SHELLBD_OK)
      return status;
    if (trial.rss < best.rss)
      best = trial;
  }
  if (!isfinite(best.rss))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "two-regime fit: no split with %zu distinct "
                             "points on each side", min_points);
  best.scanned = 1;
  *out = best;
  return SHELLBD_OK;
}

/* ------------------------------------------------------------ power law */

int shellbd_fit_power(const double *x, const double *y, const double *y_se,
                      size_t n, double confidence, double *work,
                      shellbd_fit_power_result *out, shellbd_error *err)
{
  if (n < 3)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "power-law fit: %zu points, need at least 3", n);
  if (!(confidence > 0.0 && confidence < 1.0))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "power-law fit: confidence %g not in (0, 1)",
                             confidence);
  double *lx = work, *ly = work + n, *wt = work + 2 * n;
  for (size_t i = 0; i < n; i++) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0) || !isfinite(x[i]) || !isfinite(y[i]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "power-law fit: point %zu (%g, %g): a log-log "
                               "fit needs positive values", i, x[i], y[i]);
    lx[i] = log(x[i]);
    ly[i] = log(y[i]);
    if (y_se != NULL) {
      double s = y_se[i] / y[i];   /* SE of ln y, first order */
      if (!(s > 0.0) || !isfinite(s))
        return shellbd_error_set(err, SHELLBD_EINVAL,
                                 "power-law fit: point %zu has SE %g: "
                                 "weights need SE > 0", i, y_se[i]);
      wt[i] = 1.0 / (s * s);
    }
  }
  double c0, c1, cov00, cov01, cov11, chi2;
  int status = y_se != NULL
      ? gsl_fit_wlinear(lx, 1, wt, 1, ly, 1, n, &c0, &c1, &cov00, &cov01,
                        &cov11, &chi2)
      : gsl_fit_linear(lx, 1, ly, 1, n, &c0, &c1, &cov00, &cov01, &cov11,
                       &chi2);
  if (status != GSL_SUCCESS || !isfinite(c1) || !isfinite(cov11))
    return shellbd_error_set(err, SHELLBD_ESOLVER,
                             "power-law fit failed (%s)",
                             status != GSL_SUCCESS ? gsl_strerror(status)
                                                   : "all x equal?");
  const size_t dof = n - 2;
  const double chi2_dof = chi2 / (double) dof;
  /* gsl_fit_linear's covariance already carries the residual variance;
   * gsl_fit_wlinear's is (X'WX)^-1, scaled here by chi2/dof. */
  const double scale = y_se != NULL ? chi2_dof : 1.0;
  const double t = gsl_cdf_tdist_Pinv(0.5 * (1.0 + confidence), (double) dof);
  *out = (shellbd_fit_power_result) {
    .exponent = c1, .exponent_se = sqrt(scale * cov11),
    .log_prefactor = c0, .log_prefactor_se = sqrt(scale * cov00),
    .covariance = scale * cov01, .prefactor = exp(c0),
    .chi2 = chi2, .chi2_dof = chi2_dof, .t = t, .confidence = confidence,
    .points = n, .dof = dof, .weighted = y_se != NULL
  };
  out->ci_low = c1 - t * out->exponent_se;
  out->ci_high = c1 + t * out->exponent_se;
  return SHELLBD_OK;
}
