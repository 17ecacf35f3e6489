/* spectrum.c: bordered solves: lambda_min and the linear response.
 *
 * Off the symmetry modes C (gauge.c) H is inverted through the bordered
 * matrix [H + sI, beta C; beta C^T, 0] (sparse.c), factorised by KLU: its
 * solve with [b; 0] is (compressed H + sI)^-1 b on the complement of C.
 *   lambda_min: shift-invert Lanczos with full reorthogonalisation on
 *     S = (compressed H + sI)^-1, the largest Ritz value theta giving
 *     lambda_min = 1/theta - s; the shift grows until H + sI is positive
 *     definite.
 *   compliance: c = e.H_g^+ e for the pole load e (the linear response
 *     dr/dF = H_g^+ e; k1 = 1/c), by Richardson extrapolation from two
 *     shifted solves, and the share of the load on floppy modes. */
#include <math.h>
#include <string.h>

#include "zerot_private.h"

/* LAPACK: eigenpairs of a symmetric tridiagonal matrix (gfortran's hidden
 * length of the character argument last). */
extern void dstev_(const char *jobz, const int *n, double *d, double *e,
                   double *z, const int *ldz, double *work, int *info,
                   size_t jobz_len);

/* ---- the bordered factorisation ----------------------------------------- */

/* Assembles and factorises [H + shift I, beta C; beta C^T, 0] at r, with C
 * the modes at r of the translations and `rotations`. */
static int factor_bordered(shellbd_zerot *z, const double *r, double shift,
                           unsigned rotations, shellbd_error *err)
{
  int status = shellbd_hessian_compute(z->h, z->net, r, z->nl, err);
  if (status != SHELLBD_OK)
    return status;
  z->n_modes = shellbd_hessian_rigid_modes(z->net, r, rotations, z->modes);
  int changed = zerot_pattern_update(&z->bordered.analysed, z->h, NULL, 0);
  if (changed < 0
      || zerot_fill_bordered(z, z->bordered.a, shift, z->modes, z->n_modes)
             != 0)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: out of memory");
  if (changed && zerot_klu_reanalyse(&z->bordered, zerot_bordered_nnz(z)) != 0)
    return zerot_solver_failure(z, err, "SUNLinSol_KLUReInit", -1);
  int flag = zerot_klu_setup(z->bordered.klu, z->bordered.a);
  if (flag != 0)
    return shellbd_error_set(err, SHELLBD_ESOLVER,
                             "zerot: KLU factorisation failed (flag %d): "
                             "singular matrix", flag);
  return SHELLBD_OK;
}

/* out = the first 3N components of the bordered solve with [rhs; 0]. */
static int bordered_solve(shellbd_zerot *z, const double *rhs, double *out,
                          shellbd_error *err)
{
  memcpy(z->bb, rhs, z->dim * sizeof *rhs);
  for (size_t b = 0; b < N_BORDER; b++)
    z->bb[z->dim + b] = 0;
  int flag =
      SUNLinSolSolve(z->bordered.klu, z->bordered.a, z->xv, z->bv, 0.0);
  if (flag != 0)
    return shellbd_error_set(err, SHELLBD_ESOLVER,
                             "zerot: KLU solve failed (flag %d)", flag);
  for (size_t k = 0; k < z->dim; k++)
    if (!isfinite(z->xb[k]))
      return shellbd_error_set(err, SHELLBD_ESOLVER,
                               "zerot: KLU solve: non-finite solution "
                               "(singular matrix)");
  memcpy(out, z->xb, z->dim * sizeof *out);
  return SHELLBD_OK;
}

/* ---- lambda_min: shift-invert Lanczos ----------------------------------- */

/* Eigenpairs of the Lanczos tridiagonal T_k into t_d (ascending) and t_z. */
static int tridiagonal_eigen(shellbd_zerot *z, size_t k)
{
  memcpy(z->t_d, z->t_alpha, k * sizeof *z->t_d);
  if (k > 1)
    memcpy(z->t_e, z->t_beta, (k - 1) * sizeof *z->t_e);
  int n = (int) k, info = 0;
  dstev_("V", &n, z->t_d, z->t_e, z->t_z, &n, z->t_work, &info, 1);
  return info;
}

/* Lanczos with full reorthogonalisation on S = (compressed H + sI)^-1 (one
 * bordered solve per vector), from a fixed start vector, until the residual
 * bound beta_k |s_k| of the largest Ritz value theta is at most eigen_tol
 * theta (for a symmetric operator |theta - eigenvalue| <= beta_k |s_k|).
 * *theta_max, *theta_min: the extreme Ritz values; ritz (3N): the unit Ritz
 * vector of theta_max. */
static int lanczos(shellbd_zerot *z, double *theta_max, double *theta_min,
                   double *ritz, long *iterations, shellbd_error *err)
{
  size_t dim = z->dim;
  size_t k_max = z->lanczos_max;
  if (k_max > dim - z->n_modes)
    k_max = dim - z->n_modes;
  double *q = z->basis;
  for (size_t e = 0; e < dim; e++)
    q[e] = sin(0.7 + 1.3 * (double) e); /* deterministic, generic */
  zerot_project_out_modes(z, q);
  double norm = sqrt(zerot_dot(dim, q, q));
  for (size_t e = 0; e < dim; e++)
    q[e] /= norm;
  size_t k = 0;
  int converged = 0;
  while (k < k_max) {
    double *qk = z->basis + k * dim, *w = z->basis + (k + 1) * dim;
    int status = bordered_solve(z, qk, w, err);
    if (status != SHELLBD_OK)
      return status;
    zerot_project_out_modes(z, w);
    z->t_alpha[k] = zerot_dot(dim, qk, w);
    for (int pass = 0; pass < 2; pass++)
      for (size_t i = 0; i <= k; i++) {
        const double *qi = z->basis + i * dim;
        double c = zerot_dot(dim, qi, w);
        for (size_t e = 0; e < dim; e++)
          w[e] -= c * qi[e];
      }
    double b = sqrt(zerot_dot(dim, w, w));
    k++;
    if (k < 20 || k % 5 == 0 || k == k_max || b == 0) {
      if (tridiagonal_eigen(z, k) != 0)
        return shellbd_error_set(err, SHELLBD_ESOLVER,
                                 "zerot: LAPACK dstev failed");
      double theta = z->t_d[k - 1];
      double bound = b * fabs(z->t_z[(k - 1) * k + (k - 1)]);
      if (bound <= z->p.eigen_tol * fabs(theta)
          || b <= 1e-14 * fabs(theta)) {
        converged = 1;
        break;
      }
    }
    if (b == 0)
      break;
    z->t_beta[k - 1] = b;
    for (size_t e = 0; e < dim; e++)
      w[e] /= b;
  }
  *iterations = (long) k;
  if (!converged)
    return shellbd_error_set(err, SHELLBD_ENOCONV,
                             "zerot: Lanczos did not converge in %zu vectors",
                             k);
  *theta_max = z->t_d[k - 1];
  *theta_min = z->t_d[0];
  const double *s = z->t_z + (k - 1) * k;
  memset(ritz, 0, dim * sizeof *ritz);
  for (size_t i = 0; i < k; i++)
    for (size_t e = 0; e < dim; e++)
      ritz[e] += s[i] * z->basis[i * dim + e];
  norm = sqrt(zerot_dot(dim, ritz, ritz));
  for (size_t e = 0; e < dim; e++)
    ritz[e] /= norm;
  return SHELLBD_OK;
}

/* lambda_min with the current z->net; eigenvector into z->vec. */
int zerot_lambda_min(shellbd_zerot *z, const double *r, unsigned rotations,
                     double *lambda, long *iterations, shellbd_error *err)
{
  double shift = z->p.eigen_shift;
  *iterations = 0;
  for (int attempt = 0; attempt < 60; attempt++) {
    int status = factor_bordered(z, r, shift, rotations, err);
    if (status != SHELLBD_OK)
      return status;
    double theta_max = 0, theta_min = 0;
    long it = 0;
    status = lanczos(z, &theta_max, &theta_min, z->vec, &it, err);
    *iterations += it;
    if (status != SHELLBD_OK)
      return status;
    if (theta_min < 0 || theta_max <= 0) {
      /* A negative Ritz value proves an eigenvalue of H below -shift
       * (interlacing): shift beyond it and start again. */
      double below = theta_min < 0 ? 1.0 / theta_min - shift : -2 * shift;
      shift = fmax(4 * shift, -2 * below);
      continue;
    }
    *lambda = 1.0 / theta_max - shift;
    return SHELLBD_OK;
  }
  return shellbd_error_set(err, SHELLBD_ENOCONV,
                           "zerot: lambda_min: no positive-definite shift "
                           "found");
}

int shellbd_zerot_lambda_rigid(shellbd_zerot *z, const shellbd_network *net,
                               const double *r, unsigned rotations,
                               double *lambda, double *vector,
                               shellbd_error *err)
{
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  zerot_begin_call(z, net, 0.0);
  long iterations = 0;
  status = zerot_lambda_min(z, r, rotations, lambda, &iterations, err);
  if (status == SHELLBD_OK && vector != NULL)
    memcpy(vector, z->vec, z->dim * sizeof *vector);
  return status;
}

int shellbd_zerot_lambda_min(shellbd_zerot *z, const shellbd_network *net,
                             const double *r, double tension, double *lambda,
                             double *vector, shellbd_error *err)
{
  if (!isfinite(tension))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: lambda_min: tension must be finite");
  return shellbd_zerot_lambda_rigid(z, net, r,
                                    shellbd_hessian_symmetries(tension),
                                    lambda, vector, err);
}

/* ---- the compliance e.H^+ e --------------------------------------------- */

/* x = (H_g + shift I)^-1 e and *c = e.x, e the pole load direction
 * (z->pin_b). */
static int shifted_response(shellbd_zerot *z, const double *r, double shift,
                            double *x, double *c, shellbd_error *err)
{
  int status = factor_bordered(z, r, shift,
                               shellbd_hessian_symmetries(z->tension), err);
  if (status != SHELLBD_OK)
    return status;
  double *e = z->pin_b;
  memset(e, 0, z->dim * sizeof *e);
  e[z->net->pole_max] += 1.0;
  e[z->net->pole_min] -= 1.0;
  if ((status = bordered_solve(z, e, x, err)) != SHELLBD_OK)
    return status;
  *c = zerot_dot(z->dim, e, x);
  return SHELLBD_OK;
}

/* The compliance from two shifted solves, never factorising H_g itself
 * (singular beyond the symmetry modes for a network with floppy modes,
 * e.g. a polymer chain at rest length, even where the load does not touch
 * them).  With a_m = (e.v_m)^2 over the eigenpairs off the symmetry modes,
 * c(s) = sum_m a_m / (lambda_m + s), and with
 * g_m = 2 s^2 / ((lambda_m + s)(lambda_m + 2 s)):
 *   share = s (c(s) - c(2s))  = sum_m a_m g_m / 2   (|e|^2 = 2),
 *   c     = 2 c(s) - c(2s)    = sum_m (a_m / lambda_m)(1 - g_m),
 * so the share counts the load on modes with lambda_m << s, and the
 * Richardson value c is e.H_g^+ e to a relative 2 (s / lambda_m)^2 (below
 * 1e-8 for s = 1e-6 f0/a and lambda_m >= 0.01 f0/a).  A share above
 * floppy_share makes c = +INFINITY: the load moves a mechanism.
 * response (may be NULL) receives 2 x(s) - x(2s), or 0 when floppy. */
int zerot_compliance(shellbd_zerot *z, const double *r, double *c,
                     double *response, double *share, shellbd_error *err)
{
  double s = z->p.floppy_shift, c1 = 0, c2 = 0;
  double *x1 = z->vec, *x2 = z->trial;
  int status = shifted_response(z, r, s, x1, &c1, err);
  if (status == SHELLBD_OK)
    status = shifted_response(z, r, 2 * s, x2, &c2, err);
  if (status != SHELLBD_OK)
    return status;
  double w = s * (c1 - c2);
  if (share != NULL)
    *share = w;
  int floppy = w > z->p.floppy_share;
  *c = floppy ? INFINITY : 2 * c1 - c2;
  if (response != NULL)
    for (size_t e = 0; e < z->dim; e++)
      response[e] = floppy ? 0.0 : 2 * x1[e] - x2[e];
  return SHELLBD_OK;
}

int shellbd_zerot_compliance(shellbd_zerot *z, const shellbd_network *net,
                             const double *r, double tension, double *c,
                             double *response, shellbd_error *err)
{
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  zerot_begin_call(z, net, tension);
  return zerot_compliance(z, r, c, response, NULL, err);
}

int shellbd_zerot_floppy_load(shellbd_zerot *z, const shellbd_network *net,
                              const double *r, double tension, double *share,
                              shellbd_error *err)
{
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  zerot_begin_call(z, net, tension);
  double c = 0;
  return zerot_compliance(z, r, &c, NULL, share, err);
}
