/* linsol.c: the linear solver CVODE and KINSOL call (a custom SUNLinearSolver
 * around a KLU solver), with CHOLMOD first where the matrix is positive
 * definite.
 *
 * A KLU solver that keeps its analysis: CVODE and KINSOL call
 * SUNLinSolInitialize at every CVodeReInit / KINSol, and SUNLinSol_KLU's
 * initialize forces a new symbolic analysis (AMD) and
 * a full factorisation at the next setup.  In a continuation that is one
 * analysis per solve for an unchanged pattern.  This wrapper forwards setup
 * and solve to the KLU solver and makes initialize a no-op: the Jacobian
 * callbacks request a new analysis themselves (SUNLinSol_KLUReInit) exactly
 * when the pattern changed, and KLU refactors otherwise (SUNDIALS' KLU
 * setup still recomputes the factorisation when its condition estimate
 * degrades).
 *
 * The wrapper also factorises by CHOLMOD (cholesky.h) first, when the
 * parameters ask for it, and keeps to it whenever the matrix is positive
 * definite: CVODE's I + (gamma/zeta) H away from saddles, KINSOL's H_free
 * near a stable equilibrium.  KLU (with its pivoting) factorises the
 * others.  KINSOL's Jacobian (rows of H, beta e_k on the pinned rows) is
 * not symmetric; its solve is: x_p = b_p / beta on the pinned coordinates,
 * then H_free x_f = b_f - H_fp x_p, the symmetric system
 * zerot_chol_fill_pinned factorises. */
#include <stdlib.h>

#include "zerot_private.h"

typedef struct {
  SUNLinearSolver klu;
  shellbd_zerot *z;
  int kind;
  int use_chol;  /* the last setup's factor is CHOLMOD's */
  int klu_only;  /* a setup of this solve found the matrix indefinite */
} linsol;

/* At the start of a KINSOL or CVODE solve: CHOLMOD first again.  Within a
 * solve, once a matrix was not positive definite the next ones (nearby
 * iterates or steps, as a rule indefinite as well) go to KLU directly, so
 * that a Newton iteration beyond a fold does not pay for both. */
void zerot_linsol_reset(SUNLinearSolver s)
{
  ((linsol *) s->content)->klu_only = 0;
}

static SUNLinearSolver_Type linsol_gettype(SUNLinearSolver s)
{
  (void) s;
  return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID linsol_getid(SUNLinearSolver s)
{
  (void) s;
  return SUNLINEARSOLVER_CUSTOM;
}

static int linsol_initialize(SUNLinearSolver s)
{
  (void) s;
  return 0;
}

/* SUNLinSolSetup of a KLU solver; when the refactorisation fails (it
 * keeps the pivot sequence of the last full factorisation, which a new
 * matrix can make singular: a zero pivot), once more with a new analysis
 * and full partial pivoting. */
int zerot_klu_setup(SUNLinearSolver klu, SUNMatrix a)
{
  int flag = SUNLinSolSetup(klu, a);
  if (flag == 0)
    return 0;
  if (SUNLinSol_KLUReInit(klu, a, SUNSparseMatrix_NNZ(a),
                          SUNKLU_REINIT_PARTIAL) != 0)
    return flag;
  return SUNLinSolSetup(klu, a);
}

static int linsol_setup(SUNLinearSolver s, SUNMatrix a)
{
  linsol *k = s->content;
  shellbd_zerot *z = k->z;
  k->use_chol = 0;
  if (z->p.linear == SHELLBD_ZEROT_LINEAR_CHOLMOD && !k->klu_only) {
    /* KINSOL's setup follows newton.c's Jacobian callback, which left H
     * at the iterate in z->h. */
    shellbd_cholesky *c =
        k->kind == ZEROT_LINSOL_FLOW ? z->chol_flow : z->chol_newton;
    int filled = k->kind == ZEROT_LINSOL_FLOW
                     ? zerot_chol_fill_matrix(c, a)
                     : zerot_chol_fill_pinned(z, c, z->jacobian_shift);
    int st = filled == 0 ? shellbd_cholesky_factor(c) : -1;
    if (st < 0)
      return -1;
    if (st == 0) {
      k->use_chol = 1;
      return 0;
    }
    k->klu_only = 1;
  }
  return zerot_klu_setup(k->klu, a);
}

static int linsol_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b,
                      shellbd_sunreal tol)
{
  linsol *k = s->content;
  if (!k->use_chol)
    return SUNLinSolSolve(k->klu, a, x, b, tol);
  shellbd_zerot *z = k->z;
  const double *bd = N_VGetArrayPointer(b);
  double *xd = N_VGetArrayPointer(x);
  if (k->kind == ZEROT_LINSOL_FLOW)
    return shellbd_cholesky_solve(z->chol_flow, bd, xd) == 0 ? 0 : -1;
  /* b_f - H_fp x_p with x_p = b_p / beta: the pinned columns of the free
   * rows of the Jacobian a. */
  const sunindextype *ap = SUNSparseMatrix_IndexPointers(a);
  const sunindextype *ai = SUNSparseMatrix_IndexValues(a);
  const shellbd_sunreal *ax = SUNSparseMatrix_Data(a);
  double *rhs = z->chol_rhs;
  for (size_t row = 0; row < z->dim; row++) {
    double v = bd[row];
    if (!z->pinned[row])
      for (sunindextype e = ap[row]; e < ap[row + 1]; e++)
        if (z->pinned[ai[e]])
          v -= ax[e] * (bd[ai[e]] / z->beta);
    rhs[row] = v;
  }
  return shellbd_cholesky_solve(z->chol_newton, rhs, xd) == 0 ? 0 : -1;
}

static sunindextype linsol_lastflag(SUNLinearSolver s)
{
  linsol *k = s->content;
  return k->use_chol ? 0 : SUNLinSolLastFlag(k->klu);
}

/* Frees the wrapper only; the KLU solver has its own owner. */
static int linsol_free(SUNLinearSolver s)
{
  if (s != NULL) {
    free(s->content);
    s->content = NULL;
    SUNLinSolFreeEmpty(s);
  }
  return 0;
}

SUNLinearSolver zerot_linsol_alloc(SUNLinearSolver klu, shellbd_zerot *z,
                                   int kind)
{
  SUNLinearSolver s = SUNLinSolNewEmpty(z->ctx);
  if (s == NULL)
    return NULL;
  linsol *k = malloc(sizeof *k);
  if (k == NULL) {
    SUNLinSolFreeEmpty(s);
    return NULL;
  }
  *k = (linsol) { .klu = klu, .z = z, .kind = kind, .use_chol = 0,
                  .klu_only = 0 };
  s->content = k;
  s->ops->gettype = linsol_gettype;
  s->ops->getid = linsol_getid;
  s->ops->initialize = linsol_initialize;
  s->ops->setup = linsol_setup;
  s->ops->solve = linsol_solve;
  s->ops->lastflag = linsol_lastflag;
  s->ops->free = linsol_free;
  return s;
}
