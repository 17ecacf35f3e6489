/* workspace.c: the zero-temperature solver's workspace (shellbd/zerot.h).
 *
 * shellbd_zerot_alloc reads like a SUNDIALS example: create the context
 * and the vectors (wrapping arrays the workspace owns, N_VMake_Serial),
 * the sparse matrices and their KLU solvers (AMD ordering; the inertia
 * test's without BTF), the linear solvers CVODE and KINSOL call
 * (linsol.c) and CHOLMOD's factors; then configure CVODE (flow.c) and
 * KINSOL (newton.c).  Every SUNDIALS call is checked at its call site and
 * a failure names it.  Also here: what every public call does first
 * (zerot_begin_call, zerot_check_size), the force evaluation of the
 * drivers, the statistics and the error of a failed solver call. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <kinsol/kinsol.h>

#include "zerot_private.h"

/* ---- every call --------------------------------------------------------- */

void zerot_begin_call(shellbd_zerot *z, const shellbd_network *net,
                      double tension)
{
  z->net = net;
  z->tension = tension;
  z->failure = SHELLBD_OK;
  z->log.message[0] = '\0';
}

void zerot_stats_clear(shellbd_zerot_stats *s)
{
  *s = (shellbd_zerot_stats) { 0 };
  s->method = SHELLBD_ZEROT_NONE;
  s->residual = NAN;
  s->energy = NAN;
  s->unstable = -1;
}

void zerot_stats_add(shellbd_zerot_stats *to, const shellbd_zerot_stats *s)
{
  to->time += s->time;
  to->cv_steps += s->cv_steps;
  to->cv_rhs_evals += s->cv_rhs_evals;
  to->cv_jac_evals += s->cv_jac_evals;
  to->cv_lin_setups += s->cv_lin_setups;
  to->cv_nonlin_iters += s->cv_nonlin_iters;
  to->cv_nonlin_fails += s->cv_nonlin_fails;
  to->cv_err_fails += s->cv_err_fails;
  to->kin_solves += s->kin_solves;
  to->kin_iters += s->kin_iters;
  to->kin_func_evals += s->kin_func_evals;
  to->kin_jac_evals += s->kin_jac_evals;
  to->kin_backtracks += s->kin_backtracks;
  to->newton_rejected += s->newton_rejected;
  to->substeps += s->substeps;
  to->escapes += s->escapes;
  to->min_steps += s->min_steps;
  to->min_factorisations += s->min_factorisations;
  to->lanczos_iters += s->lanczos_iters;
  to->ldlt_decisions += s->ldlt_decisions;
}

int zerot_check_size(const shellbd_zerot *z, const shellbd_network *net,
                     shellbd_error *err)
{
  if (net->n_beads != z->n)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: workspace for %zu beads, network has %zu",
                             z->n, net->n_beads);
  return SHELLBD_OK;
}

/* Forces at x into z->f; the largest bead force in *residual and the energy
 * in *energy (may be NULL). */
int zerot_evaluate(shellbd_zerot *z, const double *x, double *residual,
                   double *energy, shellbd_error *err)
{
  shellbd_energy e;
  int status = shellbd_forces_compute(z->net, x, z->tension, z->nl, z->f, &e);
  if (status != SHELLBD_OK)
    return shellbd_error_set(err, status, "zerot: forces: %s",
                             status == SHELLBD_EBLOWUP ? "non-finite position"
                                                       : shellbd_strerror(status));
  *residual = shellbd_forces_max_norm(z->n, z->f);
  if (energy != NULL)
    *energy = e.total;
  if (!isfinite(*residual))
    return shellbd_error_set(err, SHELLBD_EBLOWUP,
                             "zerot: non-finite forces");
  return SHELLBD_OK;
}

int zerot_callback_status(shellbd_zerot *z, int status)
{
  if (status == SHELLBD_OK)
    return 0;
  if (status == SHELLBD_EBLOWUP)
    return 1;
  z->failure = status;
  return -1;
}

/* The status of a failed SUNDIALS call: a callback's own failure when there
 * was one, else SHELLBD_ENOCONV with the solver's message. */
int zerot_solver_failure(shellbd_zerot *z, shellbd_error *err,
                         const char *what, int flag)
{
  if (z->failure != SHELLBD_OK)
    return shellbd_error_set(err, z->failure, "zerot: %s: %s", what,
                             shellbd_strerror(z->failure));
  return shellbd_error_set(err, SHELLBD_ENOCONV,
                           "zerot: %s failed (flag %d)%s%s", what, flag,
                           z->log.message[0] ? ": " : "", z->log.message);
}

/* ---- create -> configure ------------------------------------------------ */

/* The largest stiffness of the network (bonds, species), at least 1 f0/a:
 * the scale of H's entries, used for the gauge rows and the border. */
static double stiffness_scale(const shellbd_network *net)
{
  double s = 1.0;
  for (size_t b = 0; b < net->n_bonds; b++)
    if (net->stiffness[b] > s)
      s = net->stiffness[b];
  for (size_t k = 0; k < net->n_species; k++)
    if (net->species_table[k].k_exc > s)
      s = net->species_table[k].k_exc;
  return s;
}

#define ALLOC_FAIL(what)                                                     \
  do {                                                                       \
    shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: %s: out of memory", what); \
    shellbd_zerot_free(z);                                                   \
    return NULL;                                                             \
  } while (0)

#define SUN_FAIL(call)                                                       \
  do {                                                                       \
    shellbd_error_set(err, SHELLBD_ESOLVER, "zerot: %s failed%s%s", call,     \
                      z->log.message[0] ? ": " : "", z->log.message);        \
    shellbd_zerot_free(z);                                                   \
    return NULL;                                                             \
  } while (0)

static int alloc_arrays(shellbd_zerot *z)
{
  size_t dim = z->dim, dim_b = z->dim_b, lm = z->lanczos_max;
  z->f = malloc(dim * sizeof *z->f);
  z->y = malloc(dim * sizeof *z->y);
  z->u = malloc(dim * sizeof *z->u);
  z->ones = malloc(dim_b * sizeof *z->ones);
  z->r0 = malloc(dim * sizeof *z->r0);
  z->modes = malloc(N_BORDER * dim * sizeof *z->modes);
  z->pinned = calloc(dim, 1);
  z->pin_work = malloc(N_BORDER * dim * sizeof *z->pin_work);
  z->xb = calloc(dim_b, sizeof *z->xb);
  z->bb = calloc(dim_b, sizeof *z->bb);
  z->basis = malloc((lm + 1) * dim * sizeof *z->basis);
  z->t_alpha = malloc(lm * sizeof *z->t_alpha);
  z->t_beta = malloc(lm * sizeof *z->t_beta);
  z->t_d = malloc(lm * sizeof *z->t_d);
  z->t_e = malloc(lm * sizeof *z->t_e);
  z->t_z = malloc(lm * lm * sizeof *z->t_z);
  z->t_work = malloc((2 * lm + 2) * sizeof *z->t_work);
  z->start = malloc(dim * sizeof *z->start);
  z->trial = malloc(dim * sizeof *z->trial);
  z->saved = malloc(dim * sizeof *z->saved);
  z->vec = malloc(dim * sizeof *z->vec);
  z->pin_x = malloc(dim * sizeof *z->pin_x);
  z->pin_b = malloc(dim * sizeof *z->pin_b);
  z->accepted = malloc(dim * sizeof *z->accepted);
  z->min_force = malloc(dim * sizeof *z->min_force);
  z->min_next = malloc(dim * sizeof *z->min_next);
  if (z->pin_x == NULL || z->pin_b == NULL || z->accepted == NULL
      || z->min_force == NULL || z->min_next == NULL)
    return -1;
  if (z->f == NULL || z->y == NULL || z->u == NULL || z->ones == NULL
      || z->r0 == NULL || z->modes == NULL || z->pinned == NULL
      || z->pin_work == NULL || z->xb == NULL || z->bb == NULL
      || z->basis == NULL || z->t_alpha == NULL || z->t_beta == NULL
      || z->t_d == NULL || z->t_e == NULL || z->t_z == NULL
      || z->t_work == NULL || z->start == NULL || z->trial == NULL
      || z->saved == NULL || z->vec == NULL
      || zerot_pattern_alloc(&z->flow.analysed, dim)
      || zerot_pattern_alloc(&z->newton.analysed, dim)
      || zerot_pattern_alloc(&z->inertia.analysed, dim)
      || zerot_pattern_alloc(&z->bordered.analysed, dim))
    return -1;
  for (size_t k = 0; k < dim_b; k++)
    z->ones[k] = 1.0;
  return 0;
}

/* The context and the vectors, wrapping arrays of the workspace; the name
 * of the call that failed, or NULL. */
static const char *create_vectors(shellbd_zerot *z)
{
  if (shellbd_sun_context_create(&z->ctx) != 0)
    return "SUNContext_Create";
  if (shellbd_sun_capture_context(z->ctx, &z->log) != 0)
    return "error handler";
  sunindextype dim = (sunindextype) z->dim, dim_b = (sunindextype) z->dim_b;
  z->yv = N_VMake_Serial(dim, z->y, z->ctx);
  z->uv = N_VMake_Serial(dim, z->u, z->ctx);
  z->ones_v = N_VMake_Serial(dim, z->ones, z->ctx);
  z->xv = N_VMake_Serial(dim_b, z->xb, z->ctx);
  z->bv = N_VMake_Serial(dim_b, z->bb, z->ctx);
  z->pin_xv = N_VMake_Serial(dim, z->pin_x, z->ctx);
  z->pin_bv = N_VMake_Serial(dim, z->pin_b, z->ctx);
  if (z->yv == NULL || z->uv == NULL || z->ones_v == NULL || z->xv == NULL
      || z->bv == NULL || z->pin_xv == NULL || z->pin_bv == NULL)
    return "N_VMake_Serial";
  return NULL;
}

/* The five CSR matrices (nnz entries, nnz_b for the bordered one) and
 * their KLU solvers; the name of the call that failed, or NULL. */
static const char *create_klu_solvers(shellbd_zerot *z, size_t nnz,
                                      size_t nnz_b)
{
  size_t dim = z->dim, dim_b = z->dim_b;
  z->flow.a = SUNSparseMatrix((sunindextype) dim, (sunindextype) dim,
                              (sunindextype) nnz, CSR_MAT, z->ctx);
  z->newton.a = SUNSparseMatrix((sunindextype) dim, (sunindextype) dim,
                                (sunindextype) nnz, CSR_MAT, z->ctx);
  z->inertia.a = SUNSparseMatrix((sunindextype) dim, (sunindextype) dim,
                                 (sunindextype) nnz, CSR_MAT, z->ctx);
  z->bordered.a = SUNSparseMatrix((sunindextype) dim_b, (sunindextype) dim_b,
                                  (sunindextype) nnz_b, CSR_MAT, z->ctx);
  z->ldlt.a = SUNSparseMatrix((sunindextype) dim, (sunindextype) dim,
                              (sunindextype) nnz, CSR_MAT, z->ctx);
  if (z->flow.a == NULL || z->newton.a == NULL || z->inertia.a == NULL
      || z->bordered.a == NULL || z->ldlt.a == NULL)
    return "SUNSparseMatrix";
  z->flow.klu = SUNLinSol_KLU(z->yv, z->flow.a, z->ctx);
  z->newton.klu = SUNLinSol_KLU(z->uv, z->newton.a, z->ctx);
  z->inertia.klu = SUNLinSol_KLU(z->uv, z->inertia.a, z->ctx);
  z->bordered.klu = SUNLinSol_KLU(z->xv, z->bordered.a, z->ctx);
  z->ldlt.klu = SUNLinSol_KLU(z->uv, z->ldlt.a, z->ctx);
  if (z->flow.klu == NULL || z->newton.klu == NULL || z->inertia.klu == NULL
      || z->bordered.klu == NULL || z->ldlt.klu == NULL)
    return "SUNLinSol_KLU";
  /* AMD (KLU ordering 0) rather than SUNDIALS' default COLAMD: a symmetric
   * ordering for symmetric patterns, and AMD recognises the dense border
   * rows and columns and orders them last, so they do not fill the rest. */
  if (SUNLinSol_KLUSetOrdering(z->flow.klu, 0) != 0
      || SUNLinSol_KLUSetOrdering(z->newton.klu, 0) != 0
      || SUNLinSol_KLUSetOrdering(z->inertia.klu, 0) != 0
      || SUNLinSol_KLUSetOrdering(z->bordered.klu, 0) != 0
      || SUNLinSol_KLUSetOrdering(z->ldlt.klu, 0) != 0)
    return "SUNLinSol_KLUSetOrdering";
  /* The inertia test needs P A P^T = L D U with the AMD permutation alone:
   * no block triangular form, and a diagonal pivot whenever it is not
   * negligible (off-diagonal pivots are detected and counted by KLU). */
  sun_klu_common *common = SUNLinSol_KLUGetCommon(z->inertia.klu);
  if (common == NULL)
    return "SUNLinSol_KLUGetCommon";
  common->btf = 0;
  common->tol = 1e-10;
  /* zerot_diagonal_ldlt: pivot tolerance 0 takes every diagonal pivot. */
  sun_klu_common *diagonal = SUNLinSol_KLUGetCommon(z->ldlt.klu);
  if (diagonal == NULL)
    return "SUNLinSol_KLUGetCommon";
  diagonal->btf = 0;
  diagonal->tol = 0.0;
  if (SUNLinSolInitialize(z->flow.klu) != 0
      || SUNLinSolInitialize(z->newton.klu) != 0
      || SUNLinSolInitialize(z->inertia.klu) != 0
      || SUNLinSolInitialize(z->bordered.klu) != 0
      || SUNLinSolInitialize(z->ldlt.klu) != 0)
    return "SUNLinSolInitialize";
  /* What CVODE and KINSOL call: CHOLMOD first, these KLU solvers else. */
  z->flow_ls = zerot_linsol_alloc(z->flow.klu, z, ZEROT_LINSOL_FLOW);
  z->newton_ls = zerot_linsol_alloc(z->newton.klu, z, ZEROT_LINSOL_NEWTON);
  if (z->flow_ls == NULL || z->newton_ls == NULL)
    return "SUNLinSolNewEmpty";
  return NULL;
}

shellbd_zerot *shellbd_zerot_alloc(const shellbd_network *net,
                                   const shellbd_zerot_params *p,
                                   shellbd_error *err)
{
  if (shellbd_zerot_params_check(p, err) != SHELLBD_OK)
    return NULL;
  shellbd_zerot *z = calloc(1, sizeof *z);
  if (z == NULL) {
    shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: out of memory");
    return NULL;
  }
  z->p = *p;
  z->n = net->n_beads;
  z->dim = 3 * z->n;
  z->dim_b = z->dim + N_BORDER;
  z->beta = stiffness_scale(net);
  z->net = net;
  size_t dim = z->dim;
  z->lanczos_max = (size_t) p->eigen_max_iter;
  if (z->lanczos_max + 1 > dim)
    z->lanczos_max = dim - 1;
  z->nl = shellbd_forces_neighbours_alloc(net, p->skin, err);
  if (z->nl == NULL) {
    shellbd_error_prefix(err, "zerot");
    shellbd_zerot_free(z);
    return NULL;
  }
  z->h = shellbd_hessian_alloc(z->n);
  if (z->nl == NULL || z->h == NULL || alloc_arrays(z) != 0)
    ALLOC_FAIL("arrays");
  memcpy(z->y, net->r, dim * sizeof *z->y);
  memcpy(z->u, net->r, dim * sizeof *z->u);
  /* The first assembly sizes the matrices (they grow on demand later). */
  if (shellbd_hessian_compute(z->h, net, net->r, z->nl, err) != SHELLBD_OK) {
    shellbd_zerot_free(z);
    return NULL;
  }

  /* Create. */
  const char *failed = create_vectors(z);
  if (failed == NULL)
    failed = create_klu_solvers(z, shellbd_hessian_nnz(z->h),
                                zerot_bordered_nnz(z));
  if (failed != NULL)
    SUN_FAIL(failed);
  z->chol_flow = shellbd_cholesky_alloc();
  z->chol_newton = shellbd_cholesky_alloc();
  z->chol_inertia = shellbd_cholesky_alloc();
  z->chol_rhs = malloc(dim * sizeof *z->chol_rhs);
  if (z->chol_flow == NULL || z->chol_newton == NULL
      || z->chol_inertia == NULL || z->chol_rhs == NULL)
    ALLOC_FAIL("CHOLMOD");

  /* Configure the integrator and the nonlinear solver. */
  if ((failed = zerot_flow_configure(z)) != NULL
      || (failed = zerot_newton_configure(z)) != NULL)
    SUN_FAIL(failed);
  return z;
}

void shellbd_zerot_free(shellbd_zerot *z)
{
  if (z == NULL)
    return;
  if (z->cvode != NULL)
    CVodeFree(&z->cvode);
  if (z->kinsol != NULL)
    KINFree(&z->kinsol);
  SUNLinearSolver solvers[] = { z->flow_ls, z->newton_ls, z->flow.klu,
                                z->newton.klu, z->inertia.klu,
                                z->bordered.klu, z->ldlt.klu };
  for (size_t k = 0; k < sizeof solvers / sizeof solvers[0]; k++)
    if (solvers[k] != NULL)
      SUNLinSolFree(solvers[k]);
  SUNMatrix matrices[] = { z->flow.a, z->newton.a, z->inertia.a,
                           z->bordered.a, z->ldlt.a };
  for (size_t k = 0; k < sizeof matrices / sizeof matrices[0]; k++)
    if (matrices[k] != NULL)
      SUNMatDestroy(matrices[k]);
  N_Vector vectors[] = { z->yv, z->uv, z->ones_v, z->xv, z->bv, z->pin_xv,
                         z->pin_bv };
  for (size_t k = 0; k < sizeof vectors / sizeof vectors[0]; k++)
    if (vectors[k] != NULL)
      N_VDestroy(vectors[k]);
  if (z->ctx != NULL)
    SUNContext_Free(&z->ctx);
  shellbd_cholesky_free(z->chol_flow);
  shellbd_cholesky_free(z->chol_newton);
  shellbd_cholesky_free(z->chol_inertia);
  free(z->chol_rhs);
  shellbd_neighbours_free(z->nl);
  shellbd_hessian_free(z->h);
  zerot_pattern_free(&z->flow.analysed);
  zerot_pattern_free(&z->newton.analysed);
  zerot_pattern_free(&z->inertia.analysed);
  zerot_pattern_free(&z->bordered.analysed);
  free(z->f);
  free(z->y);
  free(z->u);
  free(z->ones);
  free(z->r0);
  free(z->modes);
  free(z->pinned);
  free(z->pin_work);
  free(z->xb);
  free(z->bb);
  free(z->basis);
  free(z->t_alpha);
  free(z->t_beta);
  free(z->t_d);
  free(z->t_e);
  free(z->t_z);
  free(z->t_work);
  free(z->start);
  free(z->trial);
  free(z->saved);
  free(z->vec);
  free(z->pin_x);
  free(z->pin_b);
  free(z->accepted);
  free(z->min_force);
  free(z->min_next);
  free(z);
}

