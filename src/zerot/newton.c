/* newton.c: Newton's method on the force balance f(r) = 0 by KINSOL.
 *
 * The unknowns are all 3N coordinates; the m symmetry modes (gauge.c) are
 * fixed by pinning m of them, so the residual is
 *   G_k = -f_k (free k),   G_k = beta (r_k - r0_k) (pinned k),
 * with the Jacobian dG/dr: the rows of H for the free coordinates, beta e_k
 * for the pinned ones (sparse.c), solved by linsol.c (CHOLMOD on the
 * reduced symmetric system where H_free is positive definite, else KLU).
 * Exact Newton (a new Jacobian at every iteration) with KINSOL's line
 * search; a failed solve is retried with H + floppy_shift I
 * (Levenberg-Marquardt) for networks with floppy modes.
 *
 * Read top-down: the callbacks, configure (once, at alloc), solve. */
#include <math.h>
#include <string.h>

#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>

#include "zerot_private.h"

/* ---- callbacks ---------------------------------------------------------- */

/* KINSOL residual: -f on the free coordinates, beta (r - r0) on the
 * pinned ones. */
static int kin_residual(N_Vector uu, N_Vector gg, void *data)
{
  shellbd_zerot *z = data;
  const double *u = N_VGetArrayPointer(uu);
  double *g = N_VGetArrayPointer(gg);
  int status = shellbd_forces_compute(z->net, u, z->tension, z->nl, z->f,
                                      NULL);
  if (status != SHELLBD_OK)
    return zerot_callback_status(z, status);
  for (size_t k = 0; k < z->dim; k++) {
    g[k] = z->pinned[k] ? z->beta * (u[k] - z->r0[k]) : -z->f[k];
    if (!isfinite(g[k]))
      return 1;
  }
  return 0;
}

/* KINSOL Jacobian: dG/dr, rows of H + jacobian_shift I and beta e_k; H at
 * the iterate stays in z->h for linsol.c's CHOLMOD setup. */
static int kin_jacobian(N_Vector uu, N_Vector fu, SUNMatrix jac, void *data,
                        N_Vector t1, N_Vector t2)
{
  (void) fu;
  (void) t1;
  (void) t2;
  shellbd_zerot *z = data;
  int status = shellbd_hessian_compute(z->h, z->net, N_VGetArrayPointer(uu),
                                       z->nl, NULL);
  if (status != SHELLBD_OK)
    return zerot_callback_status(z, status);
  int changed = zerot_pattern_update(&z->newton.analysed, z->h, z->pins,
                                     z->n_pins);
  if (changed < 0 || zerot_fill_pinned(z, jac, z->jacobian_shift, 0) != 0)
    return zerot_callback_status(z, SHELLBD_ENOMEM);
  /* jac is z->newton.a, the matrix KINSOL was given. */
  if (changed
      && zerot_klu_reanalyse(&z->newton, shellbd_hessian_nnz(z->h)) != 0)
    return zerot_callback_status(z, SHELLBD_ESOLVER);
  return 0;
}

/* ---- configure ---------------------------------------------------------- */

/* KINSOL on z->u with linsol.c's solver on z->newton.a, the Jacobian
 * callback, exact Newton and the tolerances of the parameters; the name of
 * the call that failed, or NULL. */
const char *zerot_newton_configure(shellbd_zerot *z)
{
  const shellbd_zerot_params *p = &z->p;
  z->kinsol = KINCreate(z->ctx);
  if (z->kinsol == NULL)
    return "KINCreate";
  if (shellbd_sun_capture_kinsol(z->kinsol, &z->log) != 0)
    return "KINSetErrHandlerFn";
  if (KINInit(z->kinsol, kin_residual, z->uv) != KIN_SUCCESS)
    return "KINInit";
  if (KINSetUserData(z->kinsol, z) != KIN_SUCCESS)
    return "KINSetUserData";
  if (KINSetLinearSolver(z->kinsol, z->newton_ls, z->newton.a)
      != KINLS_SUCCESS)
    return "KINSetLinearSolver";
  if (KINSetJacFn(z->kinsol, kin_jacobian) != KINLS_SUCCESS)
    return "KINSetJacFn";
  /* Exact Newton: a new Jacobian at every iteration (KINSOL's default
   * reuses one for ten iterations, modified Newton). */
  if (KINSetMaxSetupCalls(z->kinsol, 1) != KIN_SUCCESS)
    return "KINSetMaxSetupCalls";
  if (KINSetNumMaxIters(z->kinsol, p->max_newton) != KIN_SUCCESS)
    return "KINSetNumMaxIters";
  /* KINSOL tests max_k |G_k|; a bead's |f_i| <= sqrt(3) max_k |f_k|, so
   * force_tol / sqrt(3) makes the per-bead criterion hold as well (it is
   * checked again on recomputed forces). */
  if (KINSetFuncNormTol(z->kinsol, p->force_tol / sqrt(3.0)) != KIN_SUCCESS)
    return "KINSetFuncNormTol";
  if (KINSetScaledStepTol(z->kinsol, 1e-15) != KIN_SUCCESS)
    return "KINSetScaledStepTol";
  return NULL;
}

/* ---- solve -------------------------------------------------------------- */

/* One KINSOL solve from r with the Jacobian H + shift I (on the free
 * coordinates of the gauge chosen at r); r updated only on success. */
static int newton_attempt(shellbd_zerot *z, double *r, double shift,
                          shellbd_zerot_stats *s, shellbd_error *err)
{
  size_t dim = z->dim;
  z->jacobian_shift = shift;
  memcpy(z->r0, r, dim * sizeof *r);
  zerot_select_gauge(z, z->r0, shellbd_hessian_symmetries(z->tension));
  memcpy(z->u, r, dim * sizeof *r);
  zerot_linsol_reset(z->newton_ls);
  int flag = KINSol(z->kinsol, z->uv, KIN_LINESEARCH, z->ones_v, z->ones_v);
  long v = 0;
  s->kin_solves++;
  if (KINGetNumNonlinSolvIters(z->kinsol, &v) == KIN_SUCCESS)
    s->kin_iters += v;
  if (KINGetNumFuncEvals(z->kinsol, &v) == KIN_SUCCESS)
    s->kin_func_evals += v;
  if (KINGetNumJacEvals(z->kinsol, &v) == KINLS_SUCCESS)
    s->kin_jac_evals += v;
  if (KINGetNumBacktrackOps(z->kinsol, &v) == KIN_SUCCESS)
    s->kin_backtracks += v;
  if (flag < 0)
    return zerot_solver_failure(z, err, "KINSOL", flag);
  double residual = 0, energy = 0;
  int status = zerot_evaluate(z, z->u, &residual, &energy, err);
  if (status != SHELLBD_OK)
    return status;
  if (!(residual <= z->p.force_tol))
    return shellbd_error_set(err, SHELLBD_ENOCONV,
                             "zerot: KINSOL stopped (flag %d) at max |f| = %g "
                             "> %g f0", flag, residual, z->p.force_tol);
  s->method = SHELLBD_ZEROT_KINSOL;
  s->residual = residual;
  s->energy = energy;
  memcpy(r, z->u, dim * sizeof *r);
  return SHELLBD_OK;
}

/* Newton with the Jacobian H; when that fails, once more with H +
 * floppy_shift I (Levenberg-Marquardt): H is singular off the gauge when
 * the network has floppy modes (the nucleus polymer at rest length), and
 * the shifted step converges at the rate floppy_shift / lambda on the
 * stiff modes while the residual has no component on the floppy ones at a
 * solution.  The first attempt leaves every rigid network's solution as it
 * was. */
int zerot_newton(shellbd_zerot *z, double *r, shellbd_zerot_stats *s,
                 shellbd_error *err)
{
  int status = newton_attempt(z, r, 0.0, s, err);
  if (status != SHELLBD_OK && status != SHELLBD_ENOMEM)
    status = newton_attempt(z, r, z->p.floppy_shift, s, err);
  z->jacobian_shift = 0.0;
  return status;
}

int shellbd_zerot_newton(shellbd_zerot *z, const shellbd_network *net,
                         double *r, double tension, shellbd_zerot_stats *stats,
                         shellbd_error *err)
{
  shellbd_zerot_stats local;
  shellbd_zerot_stats *s = stats != NULL ? stats : &local;
  zerot_stats_clear(s);
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  zerot_begin_call(z, net, tension);
  return zerot_newton(z, r, s, err);
}
