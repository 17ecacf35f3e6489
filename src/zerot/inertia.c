/* inertia.c: the number of negative eigenvalues of H off the symmetry modes.
 *
 * Sylvester's law of inertia: a symmetric A = L D L^T has as many negative
 * eigenvalues as D has negative pivots.  A = H_free + shift I (H on the
 * free coordinates of the gauge, gauge.c; beta on the pinned diagonal, one
 * positive pivot each) is factorised by CHOLMOD when positive definite
 * (no negative eigenvalue), else by KLU with AMD ordering, no BTF and a
 * pivot tolerance that keeps to the diagonal where it can: with diagonal
 * pivots only, U's diagonal has A's inertia; with any off-diagonal pivot
 * the count is undetermined (-1).  That factor also serves the
 * continuation's tangent and the minimiser's step (zerot_pinned_solve).
 * zerot_diagonal_ldlt factorises with pivot tolerance 0 (every pivot
 * diagonal) and returns, with the count, a direction of negative curvature
 * (Gill & Murray). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "zerot_private.h"

/* ---- the inertia factor ------------------------------------------------- */

/* Factorises H + shift I on the free coordinates of the current gauge
 * (z->h computed, pins selected) by CHOLMOD (chol_inertia) when positive
 * definite, else by KLU (z->inertia), and counts its non-positive
 * pivots into *negative: Sylvester's inertia when KLU kept to the diagonal,
 * else -1 (the pivot signs then say nothing; also for a zero pivot, which
 * KLU refuses: exactly singular). */
int zerot_factor_pinned(shellbd_zerot *z, double shift, int *negative,
                        shellbd_error *err)
{
  /* The factor is overwritten: no longer the accepted state's. */
  z->accepted_factored = 0;
  z->inertia_by_cholmod = 0;
  if (z->p.linear == SHELLBD_ZEROT_LINEAR_CHOLMOD) {
    /* Positive definite: no negative pivot (Sylvester), and the factor
     * serves the continuation's tangent and minimize's step. */
    int st = zerot_chol_fill_pinned(z, z->chol_inertia, shift) == 0
                 ? shellbd_cholesky_factor(z->chol_inertia)
                 : -1;
    if (st < 0)
      return shellbd_error_set(err, SHELLBD_ENOMEM,
                               "zerot: CHOLMOD: out of memory");
    if (st == 0) {
      z->inertia_by_cholmod = 1;
      *negative = 0;
      return SHELLBD_OK;
    }
  }
  int changed = zerot_pattern_update(&z->inertia.analysed, z->h, z->pins,
                                     z->n_pins);
  if (changed < 0 || zerot_fill_pinned(z, z->inertia.a, shift, 1) != 0)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: out of memory");
  if (changed
      && zerot_klu_reanalyse(&z->inertia, shellbd_hessian_nnz(z->h)) != 0)
    return zerot_solver_failure(z, err, "SUNLinSol_KLUReInit", -1);
  *negative = -1;
  if (zerot_klu_setup(z->inertia.klu, z->inertia.a) != 0)
    return SHELLBD_OK;
  const sun_klu_common *common = SUNLinSol_KLUGetCommon(z->inertia.klu);
  const sun_klu_numeric *numeric = SUNLinSol_KLUGetNumeric(z->inertia.klu);
  if (common == NULL || numeric == NULL || common->noffdiag != 0
      || numeric->nblocks != 1)
    return SHELLBD_OK;
  const double *pivot = numeric->Udiag;
  int count = 0;
  for (size_t k = 0; k < z->dim; k++)
    if (!(pivot[k] > 0))
      count++;
  *negative = count;
  return SHELLBD_OK;
}

/* z->pin_x = A^-1 z->pin_b with the factor of the last zerot_factor_pinned
 * (CHOLMOD's or KLU's); 0 on success. */
int zerot_pinned_solve(shellbd_zerot *z)
{
  if (z->inertia_by_cholmod)
    return shellbd_cholesky_solve(z->chol_inertia, z->pin_b, z->pin_x);
  return SUNLinSolSolve(z->inertia.klu, z->inertia.a, z->pin_xv, z->pin_bv,
                        0.0);
}

/* The number of negative eigenvalues of H on the complement of the symmetry
 * modes at r (the free coordinates of the gauge chosen at r) into
 * *negative, or -1 when undetermined (zerot_factor_pinned). */
int zerot_inertia(shellbd_zerot *z, const double *r, int *negative,
                  shellbd_error *err)
{
  int status = shellbd_hessian_compute(z->h, z->net, r, z->nl, err);
  if (status != SHELLBD_OK)
    return status;
  zerot_select_gauge(z, r, shellbd_hessian_symmetries(z->tension));
  return zerot_factor_pinned(z, 0.0, negative, err);
}

int shellbd_zerot_unstable_modes(shellbd_zerot *z, const shellbd_network *net,
                                 const double *r, double tension,
                                 int *negative, shellbd_error *err)
{
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  zerot_begin_call(z, net, tension);
  return zerot_inertia(z, r, negative, err);
}

/* ---- LDL^T with diagonal pivots ----------------------------------------- */

/* v.H_free.v for v zero on the pinned coordinates (z->h, pins selected). */
static double free_curvature(const shellbd_zerot *z, const double *v)
{
  const size_t *row_ptr = shellbd_hessian_row_ptr(z->h);
  const size_t *col = shellbd_hessian_col(z->h);
  const double *val = shellbd_hessian_val(z->h);
  double sum = 0;
  for (size_t row = 0; row < z->dim; row++) {
    if (z->pinned[row] || v[row] == 0)
      continue;
    double hv = 0;
    for (size_t k = row_ptr[row]; k < row_ptr[row + 1]; k++)
      if (!z->pinned[col[k]])
        hv += val[k] * v[col[k]];
    sum += v[row] * hv;
  }
  return sum;
}

/* The inertia test where KLU's pivoting hides it: A = H_free + shift I
 * (z->h computed, pins selected) factorised by KLU with pivot tolerance 0,
 * so that every pivot is diagonal: P A P^T = R L U with R KLU's positive
 * row scaling, i.e. the LDL^T factorisation L~ D L~^T with L~ = R L R^-1
 * and D = R diag(U), whose pivots have A's inertia (Sylvester's law).
 * Without pivoting the elimination is Cholesky's for as long as its pivots
 * stay positive, and as backward stable, so the first pivot d_k <= 0 is
 * computed reliably (pivots after it may grow without bound: their count,
 * in *negative, is Sylvester's in exact arithmetic only).  No pivot <= 0:
 * A is positive definite to round-off, *negative = 0.  Otherwise
 * w = L~^-T e_k has w.A.w = d_k <= 0 (Gill & Murray's direction of
 * negative curvature); as L~^T = D^-1 R U, w is proportional to U^-1 e_k,
 * which only the first k rows of U, the positive-definite part, enter.
 * direction (3N, unit length) gets w in the original order, and is kept
 * only when v.H_free.v < 0 recomputed from H itself: curvature at most
 * -shift to round-off.  *negative = -1 when undetermined (a zero pivot,
 * which KLU refuses, or a direction that fails that check). */
int zerot_diagonal_ldlt(shellbd_zerot *z, double shift, int *negative,
                        double *direction, shellbd_error *err)
{
  *negative = -1;
  if (zerot_fill_pinned(z, z->ldlt.a, shift, 1) != 0)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: out of memory");
  /* A new analysis every time: the pattern follows z->h, and this test is
   * rare (drivers.c, unstable_count). */
  if (zerot_klu_reanalyse(&z->ldlt, shellbd_hessian_nnz(z->h)) != 0)
    return zerot_solver_failure(z, err, "SUNLinSol_KLUReInit", -1);
  if (SUNLinSolSetup(z->ldlt.klu, z->ldlt.a) != 0)
    return SHELLBD_OK;
  sun_klu_common *common = SUNLinSol_KLUGetCommon(z->ldlt.klu);
  sun_klu_numeric *numeric = SUNLinSol_KLUGetNumeric(z->ldlt.klu);
  sun_klu_symbolic *symbolic = SUNLinSol_KLUGetSymbolic(z->ldlt.klu);
  if (common == NULL || numeric == NULL || symbolic == NULL
      || common->noffdiag != 0 || numeric->nblocks != 1)
    return SHELLBD_OK;
  const double *pivot = numeric->Udiag;
  size_t dim = z->dim, first = dim;
  int count = 0;
  for (size_t k = 0; k < dim; k++)
    if (!(pivot[k] > 0)) {
      if (first == dim)
        first = k;
      count++;
    }
  if (count == 0) {
    *negative = 0;
    return SHELLBD_OK;
  }
  size_t unz = (size_t) numeric->unz;
  sunindextype *up = malloc((dim + 1) * sizeof *up);
  sunindextype *ui = malloc((unz > 0 ? unz : 1) * sizeof *ui);
  double *ux = malloc((unz > 0 ? unz : 1) * sizeof *ux);
  sunindextype *p = malloc(dim * sizeof *p), *q = malloc(dim * sizeof *q);
  double *w = calloc(dim, sizeof *w);
  int status = SHELLBD_OK;
  if (up == NULL || ui == NULL || ux == NULL || p == NULL || q == NULL
      || w == NULL) {
    status = shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: out of memory");
    goto done;
  }
  if (!shellbd_klu_extract(numeric, symbolic, NULL, NULL, NULL, up, ui, ux,
                           NULL, NULL, NULL, p, q, NULL, NULL, common))
    goto done; /* undetermined */
  for (size_t k = 0; k < dim; k++)
    if (p[k] != q[k])
      goto done; /* not the symmetric elimination */
  /* U w = e_first by columns, from the last: U is upper triangular. */
  w[first] = 1.0;
  for (size_t j = first + 1; j-- > 0;) {
    double diagonal = 0;
    for (sunindextype e = up[j]; e < up[j + 1]; e++)
      if ((size_t) ui[e] == j)
        diagonal = ux[e];
    if (diagonal == 0)
      goto done;
    w[j] /= diagonal;
    for (sunindextype e = up[j]; e < up[j + 1]; e++)
      if ((size_t) ui[e] != j)
        w[ui[e]] -= ux[e] * w[j];
  }
  double norm = 0;
  for (size_t k = 0; k < dim; k++) {
    direction[p[k]] = w[k];
    norm += w[k] * w[k];
  }
  norm = sqrt(norm);
  if (!(norm > 0) || !isfinite(norm))
    goto done;
  for (size_t e = 0; e < dim; e++)
    direction[e] = z->pinned[e] ? 0.0 : direction[e] / norm;
  if (free_curvature(z, direction) < 0)
    *negative = count;
done:
  free(up);
  free(ui);
  free(ux);
  free(p);
  free(q);
  free(w);
  return status;
}

int shellbd_zerot_ldlt_inertia(shellbd_zerot *z, const shellbd_network *net,
                               const double *r, double tension, double shift,
                               int *negative, double *direction,
                               shellbd_error *err)
{
  if (!(shift >= 0) || !isfinite(shift))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: shift must be >= 0 and finite, got %g",
                             shift);
  if (!isfinite(tension))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: ldlt_inertia: tension must be finite");
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  zerot_begin_call(z, net, tension);
  if ((status = shellbd_hessian_compute(z->h, z->net, r, z->nl, err))
      != SHELLBD_OK)
    return status;
  zerot_select_gauge(z, r, shellbd_hessian_symmetries(z->tension));
  status = zerot_diagonal_ldlt(z, shift, negative, z->vec, err);
  if (status == SHELLBD_OK && *negative > 0 && direction != NULL)
    memcpy(direction, z->vec, z->dim * sizeof *direction);
  return status;
}
