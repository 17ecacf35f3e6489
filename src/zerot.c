/* zerot.c: the zero-temperature force balance on SUNDIALS (shellbd/zerot.h).
 * The only file of shellbd that includes SUNDIALS headers (6.x and 7.x
 * differences: sundials_compat.h).
 *
 *   relax   zeta dr/dt = f(r)  (Eq. 2 at kT = 0), CVODE BDF, Jacobian
 *           -H/zeta from hessian.c in a CSR SUNMatrix, KLU; stepped in
 *           CV_ONE_STEP mode until max_i |f_i| <= tolerance.
 *   newton  KINSOL on G_k = -f_k (free k), beta (r_k - r0_k) (pinned k),
 *           Jacobian = rows of H and beta e_k, KLU, line search.
 *   inertia H on the free coordinates, factorised by a KLU solver with
 *           symmetric AMD ordering and no BTF: with diagonal pivots only,
 *           the number of negative pivots is the number of negative
 *           eigenvalues (Sylvester's law of inertia).
 *   lambda_min / linear response: solves with [H + sI, beta C; beta C^T, 0]
 *           factorised by a fourth KLU solver; shift-invert Lanczos.
 *
 * The sparsity pattern of H changes when beads come into or leave contact,
 * and the pinned set can change between solves.  Each matrix fill compares
 * the pattern (and pins) with the ones its KLU solver last analysed and,
 * when they differ, calls SUNLinSol_KLUReInit so the next setup redoes the
 * symbolic analysis (otherwise KLU would refactor with a stale pattern).
 * Matrix storage grows with SUNSparseMatrix_Reallocate when needed.
 *
 * Callbacks return 0 on success, 1 (recoverable: the solver retries with a
 * smaller step) for a non-finite trial state, -1 (fatal) otherwise. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "cholesky.h"
#include "sundials_compat.h"

#include "shellbd/forces.h"
#include "shellbd/hessian.h"
#include "shellbd/zerot.h"

#define N_BORDER SHELLBD_MAX_RIGID_MODES
/* relax: CVODE steps between two stall checks. */
#define STALL_WINDOW 1000

/* LAPACK: eigenpairs of a symmetric tridiagonal matrix (gfortran's hidden
 * length of the character argument last). */
extern void dstev_(const char *jobz, const int *n, double *d, double *e,
                   double *z, const int *ldz, double *work, int *info,
                   size_t jobz_len);

/* The pattern of H and the pinned set a KLU solver last analysed. */
typedef struct {
  int valid;
  size_t nnz, capacity, dim;
  size_t *row_ptr; /* dim + 1 */
  size_t *col;     /* capacity */
  size_t n_pins;
  size_t pins[N_BORDER];
} pattern;

struct shellbd_zerot {
  shellbd_zerot_params p;
  size_t n, dim, dim_b;          /* N, 3N, 3N + 6 */
  double beta;                   /* gauge and border scale, f0/a */
  const shellbd_network *net;    /* of the current call */
  double tension;                /* of the current call */
  double jacobian_shift;         /* added to H's diagonal in Newton's
                                    Jacobian: 0, or floppy_shift on retry */
  int failure;                   /* status behind a fatal callback return */
  shellbd_neighbours *nl;
  shellbd_hessian *h;
  double *f;                     /* 3N forces */
  double *y;                     /* 3N: CVODE's state */
  double *u;                     /* 3N: KINSOL's unknowns */
  double *ones;                  /* 3N + 6 */
  double *r0;                    /* 3N: gauge reference of the Newton solve */
  double *modes;                 /* N_BORDER x 3N, orthonormal */
  size_t n_modes;
  size_t pins[N_BORDER];         /* pinned coordinates of the gauge */
  size_t n_pins;
  unsigned char *pinned;         /* 3N flags */
  double *pin_work;              /* 3N x N_BORDER */
  double *xb, *bb;               /* 3N + 6: bordered solves */
  size_t lanczos_max;
  double *basis;                 /* (lanczos_max + 1) x 3N */
  double *t_alpha, *t_beta;      /* tridiagonal of Lanczos */
  double *t_d, *t_e, *t_z, *t_work;
  double *start, *trial, *saved; /* 3N state copies of the drivers */
  double *vec;                   /* 3N eigenvector / response */
  double *tangent, *load;        /* 3N: continuation predictor dr/dF, e;
                                    minimize's step and right-hand side */
  double *min_force, *min_next;  /* 3N: minimize's forces at the iterate,
                                    its candidate */
  int inertia_current;           /* lsp holds the factor of `accepted` */
  double *accepted;              /* 3N: the last state the drivers accepted */
  double accepted_tension;
  SUNContext ctx;
  N_Vector yv, uv, ones_v, xv, bv, tv, lv;
  SUNMatrix jc, jk, jp, je;      /* CVODE, KINSOL, inertia, bordered */
  SUNMatrix jd;                  /* H_free + sI for the diagonal-pivot LDL^T */
  SUNLinearSolver lsc, lsk, lsp, lse; /* the KLU solvers */
  SUNLinearSolver lsd;           /* KLU with diagonal pivots only */
  int escape_ready;              /* vec holds unstable_count's direction */
  SUNLinearSolver kept_c, kept_k;     /* CVODE's and KINSOL's wrappers */
  /* CHOLMOD LDL^T of CVODE's, KINSOL's and the inertia test's matrices
   * where they are positive definite (cholesky.h); chol_p_current: the
   * inertia factor of the last factor_pinned is chol_p's, not lsp's. */
  shellbd_cholesky *chol_c, *chol_k, *chol_p;
  int chol_p_current;
  double *chol_rhs;              /* 3N: KINSOL's reduced right-hand side */
  pattern pc, pk, pp, pe;
  void *cvode, *kinsol;
  shellbd_sun_log log;
};

/* ---- parameters ------------------------------------------------------- */

void shellbd_zerot_params_default(shellbd_zerot_params *p)
{
  *p = (shellbd_zerot_params) {
    .drag = 1.0, .force_tol = 1e-9, .skin = 0.3,
    .rtol = 1e-6, .atol = 1e-8, .nonlin_coef = 0.01, .t_max = 1e10, .max_steps = 200000,
    .max_newton = 12, .newton_from = 1e-4, .max_tension_step = 0.1,
    .eigen_shift = 1.0, .eigen_tol = 1e-10,
    .eigen_max_iter = 400, .escape = 1e-3,
    .floppy_shift = 1e-6, .floppy_share = 1e-6,
    .descent = SHELLBD_ZEROT_DESCENT_FLOW, .max_move = 0.1,
    .max_minimize = 20000, .linear = SHELLBD_ZEROT_LINEAR_CHOLMOD
  };
}

static int positive(double v) { return v > 0 && isfinite(v); }

int shellbd_zerot_params_check(const shellbd_zerot_params *p,
                               shellbd_error *err)
{
  static const char fmt[] = "zerot: %s must be > 0 and finite, got %g";
  if (!positive(p->drag))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "drag", p->drag);
  if (!positive(p->force_tol))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "force_tol",
                             p->force_tol);
  if (!(p->skin >= 0) || !isfinite(p->skin))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: skin must be >= 0, got %g", p->skin);
  if (!positive(p->rtol))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "rtol", p->rtol);
  if (!positive(p->atol))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "atol", p->atol);
  if (!positive(p->nonlin_coef) || p->nonlin_coef >= 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: nonlin_coef must be in (0, 1), got %g",
                             p->nonlin_coef);
  if (!positive(p->t_max))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "t_max", p->t_max);
  if (p->max_steps < 1 || p->max_newton < 1 || p->eigen_max_iter < 2)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: max_steps, max_newton >= 1 and "
                             "eigen_max_iter >= 2 required");
  if (!positive(p->newton_from))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "newton_from",
                             p->newton_from);
  if (!positive(p->max_tension_step))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "max_tension_step",
                             p->max_tension_step);
  if (!positive(p->eigen_shift))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "eigen_shift",
                             p->eigen_shift);
  if (!positive(p->eigen_tol) || p->eigen_tol >= 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: eigen_tol must be in (0, 1), got %g",
                             p->eigen_tol);
  if (!positive(p->escape))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "escape", p->escape);
  if (!positive(p->floppy_shift))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "floppy_shift",
                             p->floppy_shift);
  if (!positive(p->floppy_share))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "floppy_share",
                             p->floppy_share);
  if (p->descent != SHELLBD_ZEROT_DESCENT_FLOW
      && p->descent != SHELLBD_ZEROT_DESCENT_MINIMIZE)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: descent must be flow or minimize, got %d",
                             p->descent);
  if (!positive(p->max_move))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "max_move",
                             p->max_move);
  if (p->max_minimize < 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: max_minimize must be >= 1, got %ld",
                             p->max_minimize);
  if (p->linear != SHELLBD_ZEROT_LINEAR_CHOLMOD
      && p->linear != SHELLBD_ZEROT_LINEAR_KLU)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: linear must be cholmod or klu, got %d",
                             p->linear);
  return SHELLBD_OK;
}

const char *shellbd_zerot_method_name(int method)
{
  switch (method) {
  case SHELLBD_ZEROT_KINSOL: return "kinsol";
  case SHELLBD_ZEROT_CVODE: return "cvode";
  case SHELLBD_ZEROT_MINIMIZE: return "minimize";
  default: return "none";
  }
}

const char *shellbd_zerot_sundials_version(void)
{
  return SUNDIALS_VERSION;
}

const shellbd_zerot_params *shellbd_zerot_get_params(const shellbd_zerot *z)
{
  return &z->p;
}

/* ---- small helpers ------------------------------------------------------ */

static double dot(size_t len, const double *a, const double *b)
{
  double s = 0;
  for (size_t k = 0; k < len; k++)
    s += a[k] * b[k];
  return s;
}

/* Removes the components along the current modes (orthonormal). */
static void project_out_modes(const shellbd_zerot *z, double *v)
{
  for (size_t k = 0; k < z->n_modes; k++) {
    const double *q = z->modes + k * z->dim;
    double c = dot(z->dim, q, v);
    for (size_t e = 0; e < z->dim; e++)
      v[e] -= c * q[e];
  }
}

static void stats_clear(shellbd_zerot_stats *s)
{
  *s = (shellbd_zerot_stats) { 0 };
  s->method = SHELLBD_ZEROT_NONE;
  s->residual = NAN;
  s->energy = NAN;
  s->unstable = -1;
}

static void stats_add(shellbd_zerot_stats *to, const shellbd_zerot_stats *s)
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

static int check_size(const shellbd_zerot *z, const shellbd_network *net,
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
static int evaluate(shellbd_zerot *z, const double *x, double *residual,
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

/* ---- sparse matrices ------------------------------------------------------ */

static void pattern_free(pattern *pt)
{
  free(pt->row_ptr);
  free(pt->col);
}

static int pattern_alloc(pattern *pt, size_t dim)
{
  pt->dim = dim;
  pt->valid = 0;
  pt->capacity = 0;
  pt->col = NULL;
  pt->row_ptr = malloc((dim + 1) * sizeof *pt->row_ptr);
  return pt->row_ptr == NULL ? -1 : 0;
}

/* 1 when h's pattern or the pins differ from the stored ones (which they
 * replace), 0 when the same, -1 when out of memory. */
static int pattern_update(pattern *pt, const shellbd_hessian *h,
                          const size_t *pins, size_t n_pins)
{
  size_t nnz = shellbd_hessian_nnz(h);
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  if (pt->valid && pt->nnz == nnz && pt->n_pins == n_pins
      && (n_pins == 0 || memcmp(pt->pins, pins, n_pins * sizeof *pins) == 0)
      && memcmp(pt->row_ptr, row_ptr, (pt->dim + 1) * sizeof *row_ptr) == 0
      && memcmp(pt->col, col, nnz * sizeof *col) == 0)
    return 0;
  if (nnz > pt->capacity) {
    size_t *c = realloc(pt->col, nnz * sizeof *c);
    if (c == NULL)
      return -1;
    pt->col = c;
    pt->capacity = nnz;
  }
  memcpy(pt->row_ptr, row_ptr, (pt->dim + 1) * sizeof *row_ptr);
  memcpy(pt->col, col, nnz * sizeof *col);
  pt->nnz = nnz;
  pt->n_pins = n_pins;
  if (n_pins > 0)
    memcpy(pt->pins, pins, n_pins * sizeof *pins);
  pt->valid = 1;
  return 1;
}

static int ensure_capacity(SUNMatrix a, size_t nnz)
{
  if ((size_t) SUNSparseMatrix_NNZ(a) >= nnz)
    return 0;
  return SUNSparseMatrix_Reallocate(a, (sunindextype) nnz) == 0 ? 0 : -1;
}

/* a = scale H (3N x 3N CSR). */
static int fill_scaled(SUNMatrix a, const shellbd_hessian *h, double scale)
{
  size_t dim = shellbd_hessian_dim(h), nnz = shellbd_hessian_nnz(h);
  if (ensure_capacity(a, nnz) != 0)
    return -1;
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  sunindextype *ap = SUNSparseMatrix_IndexPointers(a);
  sunindextype *ai = SUNSparseMatrix_IndexValues(a);
  shellbd_sunreal *ax = SUNSparseMatrix_Data(a);
  for (size_t row = 0; row <= dim; row++)
    ap[row] = (sunindextype) row_ptr[row];
  for (size_t e = 0; e < nnz; e++) {
    ai[e] = (sunindextype) col[e];
    ax[e] = scale * val[e];
  }
  return 0;
}

/* The KINSOL Jacobian: rows of H for the free coordinates, beta e_k for
 * the pinned ones. */
static int fill_pinned_jacobian(const shellbd_zerot *z, SUNMatrix a)
{
  const shellbd_hessian *h = z->h;
  if (ensure_capacity(a, shellbd_hessian_nnz(h)) != 0)
    return -1;
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  sunindextype *ap = SUNSparseMatrix_IndexPointers(a);
  sunindextype *ai = SUNSparseMatrix_IndexValues(a);
  shellbd_sunreal *ax = SUNSparseMatrix_Data(a);
  size_t e = 0;
  for (size_t row = 0; row < z->dim; row++) {
    ap[row] = (sunindextype) e;
    if (z->pinned[row]) {
      ai[e] = (sunindextype) row;
      ax[e++] = z->beta;
      continue;
    }
    for (size_t k = row_ptr[row]; k < row_ptr[row + 1]; k++) {
      ai[e] = (sunindextype) col[k];
      ax[e++] = val[k] + (col[k] == row ? z->jacobian_shift : 0.0);
    }
  }
  ap[z->dim] = (sunindextype) e;
  return 0;
}

/* The symmetric matrix of the inertia test: H + shift I restricted to the
 * free coordinates, beta on the pinned diagonal (a positive pivot each). */
static int fill_pinned_symmetric(const shellbd_zerot *z, SUNMatrix a,
                                 double shift)
{
  const shellbd_hessian *h = z->h;
  if (ensure_capacity(a, shellbd_hessian_nnz(h)) != 0)
    return -1;
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  sunindextype *ap = SUNSparseMatrix_IndexPointers(a);
  sunindextype *ai = SUNSparseMatrix_IndexValues(a);
  shellbd_sunreal *ax = SUNSparseMatrix_Data(a);
  size_t e = 0;
  for (size_t row = 0; row < z->dim; row++) {
    ap[row] = (sunindextype) e;
    if (z->pinned[row]) {
      ai[e] = (sunindextype) row;
      ax[e++] = z->beta;
      continue;
    }
    for (size_t k = row_ptr[row]; k < row_ptr[row + 1]; k++) {
      if (z->pinned[col[k]])
        continue;
      ai[e] = (sunindextype) col[k];
      ax[e++] = val[k] + (col[k] == row ? shift : 0.0);
    }
  }
  ap[z->dim] = (sunindextype) e;
  return 0;
}

/* ---- CHOLMOD's upper triangles ----------------------------------------------
 * H and the matrices built from it are symmetric with every row sorted, so
 * the entries j <= i of CSR row i are, ascending, column i of the upper
 * triangle in compressed sparse columns (cholesky.h). */

/* The upper triangle of a symmetric CSR SUNMatrix (CVODE's I - gamma J). */
static int chol_fill_matrix(shellbd_cholesky *c, SUNMatrix a)
{
  size_t dim = (size_t) SUNSparseMatrix_Rows(a);
  const sunindextype *ap = SUNSparseMatrix_IndexPointers(a);
  const sunindextype *ai = SUNSparseMatrix_IndexValues(a);
  const shellbd_sunreal *ax = SUNSparseMatrix_Data(a);
  if (shellbd_cholesky_reserve(c, dim, (size_t) ap[dim]) != 0)
    return -1;
  long *cp = shellbd_cholesky_colptr(c), *ci = shellbd_cholesky_rowind(c);
  double *cx = shellbd_cholesky_values(c);
  size_t e = 0;
  for (size_t row = 0; row < dim; row++) {
    cp[row] = (long) e;
    for (sunindextype k = ap[row]; k < ap[row + 1] && (size_t) ai[k] <= row;
         k++) {
      ci[e] = (long) ai[k];
      cx[e++] = ax[k];
    }
  }
  cp[dim] = (long) e;
  return 0;
}

/* The upper triangle of H + shift I on the free coordinates of the gauge,
 * beta on the pinned diagonal: fill_pinned_symmetric's matrix (and the
 * symmetric part of fill_pinned_jacobian's), stored on the pattern of H
 * itself (the entries of pinned rows and columns kept as zeros), so that a
 * new gauge does not change the pattern and needs no new analysis. */
static int chol_fill_pinned(const shellbd_zerot *z, shellbd_cholesky *c,
                            double shift)
{
  const shellbd_hessian *h = z->h;
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  if (shellbd_cholesky_reserve(c, z->dim, shellbd_hessian_nnz(h)) != 0)
    return -1;
  long *cp = shellbd_cholesky_colptr(c), *ci = shellbd_cholesky_rowind(c);
  double *cx = shellbd_cholesky_values(c);
  size_t e = 0;
  for (size_t row = 0; row < z->dim; row++) {
    cp[row] = (long) e;
    for (size_t k = row_ptr[row]; k < row_ptr[row + 1] && col[k] <= row;
         k++) {
      ci[e] = (long) col[k];
      if (col[k] == row)
        cx[e++] = z->pinned[row] ? z->beta : val[k] + shift;
      else
        cx[e++] = z->pinned[row] || z->pinned[col[k]] ? 0.0 : val[k];
    }
  }
  cp[z->dim] = (long) e;
  return 0;
}

/* a = [H + shift I, beta Q; beta Q^T, 0] with the first m of the N_BORDER
 * border rows active and the others the identity (a fixed pattern for any
 * m: every border entry is stored). */
static int fill_bordered(const shellbd_zerot *z, SUNMatrix a, double shift,
                         const double *modes, size_t m)
{
  const shellbd_hessian *h = z->h;
  size_t dim = z->dim, nnz_h = shellbd_hessian_nnz(h);
  size_t nnz = nnz_h + 2 * N_BORDER * dim + N_BORDER;
  if (ensure_capacity(a, nnz) != 0)
    return -1;
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  sunindextype *ap = SUNSparseMatrix_IndexPointers(a);
  sunindextype *ai = SUNSparseMatrix_IndexValues(a);
  shellbd_sunreal *ax = SUNSparseMatrix_Data(a);
  size_t e = 0;
  for (size_t row = 0; row < dim; row++) {
    ap[row] = (sunindextype) e;
    for (size_t k = row_ptr[row]; k < row_ptr[row + 1]; k++) {
      ai[e] = (sunindextype) col[k];
      ax[e] = val[k] + (col[k] == row ? shift : 0.0);
      e++;
    }
    for (size_t b = 0; b < N_BORDER; b++) {
      ai[e] = (sunindextype) (dim + b);
      ax[e] = b < m ? z->beta * modes[b * dim + row] : 0.0;
      e++;
    }
  }
  for (size_t b = 0; b < N_BORDER; b++) {
    ap[dim + b] = (sunindextype) e;
    for (size_t c = 0; c < dim; c++) {
      ai[e] = (sunindextype) c;
      ax[e] = b < m ? z->beta * modes[b * dim + c] : 0.0;
      e++;
    }
    ai[e] = (sunindextype) (dim + b);
    ax[e] = b < m ? 0.0 : 1.0;
    e++;
  }
  ap[dim + N_BORDER] = (sunindextype) e;
  return 0;
}

static size_t bordered_nnz(const shellbd_zerot *z)
{
  return shellbd_hessian_nnz(z->h) + 2 * N_BORDER * z->dim + N_BORDER;
}

/* ---- SUNDIALS callbacks ----------------------------------------------------- */

static int callback_status(shellbd_zerot *z, int status)
{
  if (status == SHELLBD_OK)
    return 0;
  if (status == SHELLBD_EBLOWUP)
    return 1;
  z->failure = status;
  return -1;
}

/* CVODE right-hand side: dr/dt = f(r) / zeta. */
static int cv_rhs(shellbd_sunreal t, N_Vector yy, N_Vector ydot, void *data)
{
  (void) t;
  shellbd_zerot *z = data;
  const double *y = N_VGetArrayPointer(yy);
  double *out = N_VGetArrayPointer(ydot);
  int status = shellbd_forces_compute(z->net, y, z->tension, z->nl, out, NULL);
  if (status != SHELLBD_OK)
    return callback_status(z, status);
  double mobility = 1.0 / z->p.drag;
  for (size_t k = 0; k < z->dim; k++) {
    out[k] *= mobility;
    if (!isfinite(out[k]))
      return 1;
  }
  return 0;
}

/* CVODE Jacobian: d(f/zeta)/dr = -H / zeta. */
static int cv_jacobian(shellbd_sunreal t, N_Vector yy, N_Vector fy,
                       SUNMatrix jac, void *data, N_Vector t1, N_Vector t2,
                       N_Vector t3)
{
  (void) t;
  (void) fy;
  (void) t1;
  (void) t2;
  (void) t3;
  shellbd_zerot *z = data;
  int status = shellbd_hessian_compute(z->h, z->net, N_VGetArrayPointer(yy),
                                       z->nl, NULL);
  if (status != SHELLBD_OK)
    return callback_status(z, status);
  int changed = pattern_update(&z->pc, z->h, NULL, 0);
  if (changed < 0 || fill_scaled(jac, z->h, -1.0 / z->p.drag) != 0)
    return callback_status(z, SHELLBD_ENOMEM);
  if (changed
      && SUNLinSol_KLUReInit(z->lsc, jac,
                             (sunindextype) shellbd_hessian_nnz(z->h),
                             SUNKLU_REINIT_PARTIAL) != 0)
    return callback_status(z, SHELLBD_ESOLVER);
  return 0;
}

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
    return callback_status(z, status);
  for (size_t k = 0; k < z->dim; k++) {
    g[k] = z->pinned[k] ? z->beta * (u[k] - z->r0[k]) : -z->f[k];
    if (!isfinite(g[k]))
      return 1;
  }
  return 0;
}

/* KINSOL Jacobian: dG/dr. */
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
    return callback_status(z, status);
  int changed = pattern_update(&z->pk, z->h, z->pins, z->n_pins);
  if (changed < 0 || fill_pinned_jacobian(z, jac) != 0)
    return callback_status(z, SHELLBD_ENOMEM);
  if (changed
      && SUNLinSol_KLUReInit(z->lsk, jac,
                             (sunindextype) shellbd_hessian_nnz(z->h),
                             SUNKLU_REINIT_PARTIAL) != 0)
    return callback_status(z, SHELLBD_ESOLVER);
  return 0;
}

/* The symmetry modes at r for `rotations` into z->modes and the gauge's
 * pinned coordinates: pivoted Gram-Schmidt on the rows of the 3N x m mode
 * matrix (each step pins the coordinate whose row has the largest norm
 * left, then removes that row's direction from all rows), so that the m x m
 * block of the pinned rows is invertible and well conditioned. */
static void select_gauge(shellbd_zerot *z, const double *r, unsigned rotations)
{
  size_t dim = z->dim;
  size_t m = shellbd_hessian_rigid_modes(z->net, r, rotations, z->modes);
  z->n_modes = m;
  double *w = z->pin_work; /* row k of the mode matrix at w + m k */
  for (size_t k = 0; k < dim; k++)
    for (size_t c = 0; c < m; c++)
      w[k * m + c] = z->modes[c * dim + k];
  memset(z->pinned, 0, dim);
  z->n_pins = 0;
  for (size_t step = 0; step < m; step++) {
    size_t best = 0;
    double best2 = -1;
    for (size_t k = 0; k < dim; k++) {
      if (z->pinned[k])
        continue;
      double n2 = dot(m, w + k * m, w + k * m);
      if (n2 > best2) {
        best2 = n2;
        best = k;
      }
    }
    double q[N_BORDER], norm = sqrt(best2);
    for (size_t c = 0; c < m; c++)
      q[c] = w[best * m + c] / norm;
    for (size_t k = 0; k < dim; k++) {
      double proj = dot(m, w + k * m, q);
      for (size_t c = 0; c < m; c++)
        w[k * m + c] -= proj * q[c];
    }
    z->pinned[best] = 1;
    z->pins[z->n_pins++] = best;
  }
  /* Ascending, so that the same set always compares equal. */
  for (size_t a = 1; a < z->n_pins; a++)
    for (size_t b = a; b > 0 && z->pins[b - 1] > z->pins[b]; b--) {
      size_t t = z->pins[b];
      z->pins[b] = z->pins[b - 1];
      z->pins[b - 1] = t;
    }
}

/* ---- a KLU solver that keeps its analysis ----------------------------------------
 * CVODE and KINSOL call SUNLinSolInitialize at every CVodeReInit / KINSol,
 * and SUNLinSol_KLU's initialize forces a new symbolic analysis (AMD) and
 * a full factorisation at the next setup.  In a continuation that is one
 * analysis per solve for an unchanged pattern.  This wrapper forwards setup
 * and solve to the KLU solver and makes initialize a no-op: the Jacobian
 * callbacks request a new analysis themselves (SUNLinSol_KLUReInit) exactly
 * when the pattern changed, and KLU refactors otherwise (SUNDIALS' KLU
 * setup still recomputes the factorisation when its condition estimate
 * degrades). */

/* The wrapper also factorises by CHOLMOD (cholesky.h) first, when the
 * parameters ask for it, and keeps to it whenever the matrix is positive
 * definite: CVODE's I + (gamma/zeta) H away from saddles, KINSOL's H_free
 * near a stable equilibrium.  KLU (with its pivoting) factorises the
 * others.  KINSOL's Jacobian (rows of H, beta e_k on the pinned rows) is
 * not symmetric; its solve is: x_p = b_p / beta on the pinned coordinates,
 * then H_free x_f = b_f - H_fp x_p, the symmetric system
 * chol_fill_pinned factorises. */
enum { KEPT_CVODE, KEPT_KINSOL };
typedef struct {
  SUNLinearSolver klu;
  shellbd_zerot *z;
  int kind;
  int use_chol;  /* the last setup's factor is CHOLMOD's */
  int klu_only;  /* a setup of this solve found the matrix indefinite */
} kept;

/* At the start of a KINSOL or CVODE solve: CHOLMOD first again.  Within a
 * solve, once a matrix was not positive definite the next ones (nearby
 * iterates or steps, as a rule indefinite as well) go to KLU directly, so
 * that a Newton iteration beyond a fold does not pay for both. */
static void kept_reset(SUNLinearSolver s)
{
  ((kept *) s->content)->klu_only = 0;
}

static SUNLinearSolver_Type kept_gettype(SUNLinearSolver s)
{
  (void) s;
  return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID kept_getid(SUNLinearSolver s)
{
  (void) s;
  return SUNLINEARSOLVER_CUSTOM;
}

static int kept_initialize(SUNLinearSolver s)
{
  (void) s;
  return 0;
}

/* SUNLinSolSetup of a KLU solver; when the refactorisation fails (it
 * keeps the pivot sequence of the last full factorisation, which a new
 * matrix can make singular: a zero pivot), once more with a new analysis
 * and full partial pivoting. */
static int klu_setup(SUNLinearSolver klu, SUNMatrix a)
{
  int flag = SUNLinSolSetup(klu, a);
  if (flag == 0)
    return 0;
  if (SUNLinSol_KLUReInit(klu, a, SUNSparseMatrix_NNZ(a),
                          SUNKLU_REINIT_PARTIAL) != 0)
    return flag;
  return SUNLinSolSetup(klu, a);
}

static int kept_setup(SUNLinearSolver s, SUNMatrix a)
{
  kept *k = s->content;
  shellbd_zerot *z = k->z;
  k->use_chol = 0;
  if (z->p.linear == SHELLBD_ZEROT_LINEAR_CHOLMOD && !k->klu_only) {
    /* KINSOL's setup follows kin_jacobian, which left H at the iterate in
     * z->h. */
    shellbd_cholesky *c = k->kind == KEPT_CVODE ? z->chol_c : z->chol_k;
    int filled = k->kind == KEPT_CVODE
                     ? chol_fill_matrix(c, a)
                     : chol_fill_pinned(z, c, z->jacobian_shift);
    int st = filled == 0 ? shellbd_cholesky_factor(c) : -1;
    if (st < 0)
      return -1;
    if (st == 0) {
      k->use_chol = 1;
      return 0;
    }
    k->klu_only = 1;
  }
  return klu_setup(k->klu, a);
}

static int kept_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b,
                      shellbd_sunreal tol)
{
  kept *k = s->content;
  if (!k->use_chol)
    return SUNLinSolSolve(k->klu, a, x, b, tol);
  shellbd_zerot *z = k->z;
  const double *bd = N_VGetArrayPointer(b);
  double *xd = N_VGetArrayPointer(x);
  if (k->kind == KEPT_CVODE)
    return shellbd_cholesky_solve(z->chol_c, bd, xd) == 0 ? 0 : -1;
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
  return shellbd_cholesky_solve(z->chol_k, rhs, xd) == 0 ? 0 : -1;
}

static sunindextype kept_lastflag(SUNLinearSolver s)
{
  kept *k = s->content;
  return k->use_chol ? 0 : SUNLinSolLastFlag(k->klu);
}

/* Frees the wrapper only; the KLU solver has its own owner. */
static int kept_free(SUNLinearSolver s)
{
  if (s != NULL) {
    free(s->content);
    s->content = NULL;
    SUNLinSolFreeEmpty(s);
  }
  return 0;
}

static SUNLinearSolver kept_klu(SUNLinearSolver klu, shellbd_zerot *z,
                                int kind)
{
  SUNLinearSolver s = SUNLinSolNewEmpty(z->ctx);
  if (s == NULL)
    return NULL;
  kept *k = malloc(sizeof *k);
  if (k == NULL) {
    SUNLinSolFreeEmpty(s);
    return NULL;
  }
  *k = (kept) { .klu = klu, .z = z, .kind = kind, .use_chol = 0,
                .klu_only = 0 };
  s->content = k;
  s->ops->gettype = kept_gettype;
  s->ops->getid = kept_getid;
  s->ops->initialize = kept_initialize;
  s->ops->setup = kept_setup;
  s->ops->solve = kept_solve;
  s->ops->lastflag = kept_lastflag;
  s->ops->free = kept_free;
  return s;
}

/* ---- workspace -------------------------------------------------------------- */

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
  z->tangent = malloc(dim * sizeof *z->tangent);
  z->load = malloc(dim * sizeof *z->load);
  z->accepted = malloc(dim * sizeof *z->accepted);
  z->min_force = malloc(dim * sizeof *z->min_force);
  z->min_next = malloc(dim * sizeof *z->min_next);
  if (z->tangent == NULL || z->load == NULL || z->accepted == NULL
      || z->min_force == NULL || z->min_next == NULL)
    return -1;
  if (z->f == NULL || z->y == NULL || z->u == NULL || z->ones == NULL
      || z->r0 == NULL || z->modes == NULL || z->pinned == NULL
      || z->pin_work == NULL || z->xb == NULL || z->bb == NULL
      || z->basis == NULL || z->t_alpha == NULL || z->t_beta == NULL
      || z->t_d == NULL || z->t_e == NULL || z->t_z == NULL
      || z->t_work == NULL || z->start == NULL || z->trial == NULL
      || z->saved == NULL || z->vec == NULL || pattern_alloc(&z->pc, dim)
      || pattern_alloc(&z->pk, dim) || pattern_alloc(&z->pp, dim)
      || pattern_alloc(&z->pe, dim))
    return -1;
  for (size_t k = 0; k < dim_b; k++)
    z->ones[k] = 1.0;
  return 0;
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
  size_t dim = z->dim, dim_b = z->dim_b;
  z->lanczos_max = (size_t) p->eigen_max_iter;
  if (z->lanczos_max + 1 > dim)
    z->lanczos_max = dim - 1;
  z->nl = shellbd_forces_neighbours_alloc(net, p->skin);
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
  size_t nnz = shellbd_hessian_nnz(z->h), nnz_b = bordered_nnz(z);

  if (shellbd_sun_context_create(&z->ctx) != 0)
    SUN_FAIL("SUNContext_Create");
  if (shellbd_sun_capture_context(z->ctx, &z->log) != 0)
    SUN_FAIL("error handler");
  z->yv = N_VMake_Serial((sunindextype) dim, z->y, z->ctx);
  z->uv = N_VMake_Serial((sunindextype) dim, z->u, z->ctx);
  z->ones_v = N_VMake_Serial((sunindextype) dim, z->ones, z->ctx);
  z->xv = N_VMake_Serial((sunindextype) dim_b, z->xb, z->ctx);
  z->bv = N_VMake_Serial((sunindextype) dim_b, z->bb, z->ctx);
  z->tv = N_VMake_Serial((sunindextype) dim, z->tangent, z->ctx);
  z->lv = N_VMake_Serial((sunindextype) dim, z->load, z->ctx);
  if (z->yv == NULL || z->uv == NULL || z->ones_v == NULL || z->xv == NULL
      || z->bv == NULL || z->tv == NULL || z->lv == NULL)
    SUN_FAIL("N_VMake_Serial");
  z->jc = SUNSparseMatrix((sunindextype) dim, (sunindextype) dim,
                          (sunindextype) nnz, CSR_MAT, z->ctx);
  z->jk = SUNSparseMatrix((sunindextype) dim, (sunindextype) dim,
                          (sunindextype) nnz, CSR_MAT, z->ctx);
  z->jp = SUNSparseMatrix((sunindextype) dim, (sunindextype) dim,
                          (sunindextype) nnz, CSR_MAT, z->ctx);
  z->je = SUNSparseMatrix((sunindextype) dim_b, (sunindextype) dim_b,
                          (sunindextype) nnz_b, CSR_MAT, z->ctx);
  z->jd = SUNSparseMatrix((sunindextype) dim, (sunindextype) dim,
                          (sunindextype) nnz, CSR_MAT, z->ctx);
  if (z->jc == NULL || z->jk == NULL || z->jp == NULL || z->je == NULL
      || z->jd == NULL)
    SUN_FAIL("SUNSparseMatrix");
  z->lsc = SUNLinSol_KLU(z->yv, z->jc, z->ctx);
  z->lsk = SUNLinSol_KLU(z->uv, z->jk, z->ctx);
  z->lsp = SUNLinSol_KLU(z->uv, z->jp, z->ctx);
  z->lse = SUNLinSol_KLU(z->xv, z->je, z->ctx);
  z->lsd = SUNLinSol_KLU(z->uv, z->jd, z->ctx);
  if (z->lsc == NULL || z->lsk == NULL || z->lsp == NULL || z->lse == NULL
      || z->lsd == NULL)
    SUN_FAIL("SUNLinSol_KLU");
  /* AMD (KLU ordering 0) rather than SUNDIALS' default COLAMD: a symmetric
   * ordering for symmetric patterns, and AMD recognises the dense border
   * rows and columns and orders them last, so they do not fill the rest. */
  if (SUNLinSol_KLUSetOrdering(z->lsc, 0) != 0
      || SUNLinSol_KLUSetOrdering(z->lsk, 0) != 0
      || SUNLinSol_KLUSetOrdering(z->lsp, 0) != 0
      || SUNLinSol_KLUSetOrdering(z->lse, 0) != 0
      || SUNLinSol_KLUSetOrdering(z->lsd, 0) != 0)
    SUN_FAIL("SUNLinSol_KLUSetOrdering");
  /* The inertia test needs P A P^T = L D U with the AMD permutation alone:
   * no block triangular form, and a diagonal pivot whenever it is not
   * negligible (off-diagonal pivots are detected and counted by KLU). */
  sun_klu_common *common = SUNLinSol_KLUGetCommon(z->lsp);
  if (common == NULL)
    SUN_FAIL("SUNLinSol_KLUGetCommon");
  common->btf = 0;
  common->tol = 1e-10;
  /* diagonal_ldlt: pivot tolerance 0 takes every diagonal pivot. */
  sun_klu_common *diagonal = SUNLinSol_KLUGetCommon(z->lsd);
  if (diagonal == NULL)
    SUN_FAIL("SUNLinSol_KLUGetCommon");
  diagonal->btf = 0;
  diagonal->tol = 0.0;
  if (SUNLinSolInitialize(z->lsc) != 0 || SUNLinSolInitialize(z->lsk) != 0
      || SUNLinSolInitialize(z->lsp) != 0 || SUNLinSolInitialize(z->lse) != 0
      || SUNLinSolInitialize(z->lsd) != 0)
    SUN_FAIL("SUNLinSolInitialize");
  z->kept_c = kept_klu(z->lsc, z, KEPT_CVODE);
  z->kept_k = kept_klu(z->lsk, z, KEPT_KINSOL);
  if (z->kept_c == NULL || z->kept_k == NULL)
    SUN_FAIL("SUNLinSolNewEmpty");
  z->chol_c = shellbd_cholesky_alloc();
  z->chol_k = shellbd_cholesky_alloc();
  z->chol_p = shellbd_cholesky_alloc();
  z->chol_rhs = malloc(dim * sizeof *z->chol_rhs);
  if (z->chol_c == NULL || z->chol_k == NULL || z->chol_p == NULL
      || z->chol_rhs == NULL)
    ALLOC_FAIL("CHOLMOD");

  z->cvode = CVodeCreate(CV_BDF, z->ctx);
  if (z->cvode == NULL)
    SUN_FAIL("CVodeCreate");
  if (shellbd_sun_capture_cvode(z->cvode, &z->log) != 0)
    SUN_FAIL("CVodeSetErrHandlerFn");
  if (CVodeInit(z->cvode, cv_rhs, 0.0, z->yv) != CV_SUCCESS)
    SUN_FAIL("CVodeInit");
  if (CVodeSetUserData(z->cvode, z) != CV_SUCCESS)
    SUN_FAIL("CVodeSetUserData");
  if (CVodeSStolerances(z->cvode, p->rtol, p->atol) != CV_SUCCESS)
    SUN_FAIL("CVodeSStolerances");
  if (CVodeSetLinearSolver(z->cvode, z->kept_c, z->jc) != CVLS_SUCCESS)
    SUN_FAIL("CVodeSetLinearSolver");
  if (CVodeSetJacFn(z->cvode, cv_jacobian) != CVLS_SUCCESS)
    SUN_FAIL("CVodeSetJacFn");
  if (CVodeSetMaxNumSteps(z->cvode, p->max_steps) != CV_SUCCESS)
    SUN_FAIL("CVodeSetMaxNumSteps");
  /* CVODE's Newton iteration stops when its correction is small in the
   * WRMS norm over all 3N coordinates, which dilutes one bead's error by
   * sqrt(3N).  Near a steady state whose pair has just come into contact
   * (H jumps by k_exc there; the stored Jacobian does not know) the default
   * 0.1 let steps be accepted with the state frozen at a residual force of
   * 4e-4 f0 (N = 250, F = 29.8); 0.01 forces the iteration to converge. */
  if (CVodeSetNonlinConvCoef(z->cvode, p->nonlin_coef) != CV_SUCCESS)
    SUN_FAIL("CVodeSetNonlinConvCoef");
  /* t + h == t is expected when the state has converged: no warnings. */
  if (CVodeSetMaxHnilWarns(z->cvode, -1) != CV_SUCCESS)
    SUN_FAIL("CVodeSetMaxHnilWarns");

  z->kinsol = KINCreate(z->ctx);
  if (z->kinsol == NULL)
    SUN_FAIL("KINCreate");
  if (shellbd_sun_capture_kinsol(z->kinsol, &z->log) != 0)
    SUN_FAIL("KINSetErrHandlerFn");
  if (KINInit(z->kinsol, kin_residual, z->uv) != KIN_SUCCESS)
    SUN_FAIL("KINInit");
  if (KINSetUserData(z->kinsol, z) != KIN_SUCCESS)
    SUN_FAIL("KINSetUserData");
  if (KINSetLinearSolver(z->kinsol, z->kept_k, z->jk) != KINLS_SUCCESS)
    SUN_FAIL("KINSetLinearSolver");
  if (KINSetJacFn(z->kinsol, kin_jacobian) != KINLS_SUCCESS)
    SUN_FAIL("KINSetJacFn");
  /* Exact Newton: a new Jacobian at every iteration (KINSOL's default
   * reuses one for ten iterations, modified Newton). */
  if (KINSetMaxSetupCalls(z->kinsol, 1) != KIN_SUCCESS)
    SUN_FAIL("KINSetMaxSetupCalls");
  if (KINSetNumMaxIters(z->kinsol, p->max_newton) != KIN_SUCCESS)
    SUN_FAIL("KINSetNumMaxIters");
  /* KINSOL tests max_k |G_k|; a bead's |f_i| <= sqrt(3) max_k |f_k|, so
   * force_tol / sqrt(3) makes the per-bead criterion hold as well (it is
   * checked again on recomputed forces). */
  if (KINSetFuncNormTol(z->kinsol, p->force_tol / sqrt(3.0)) != KIN_SUCCESS)
    SUN_FAIL("KINSetFuncNormTol");
  if (KINSetScaledStepTol(z->kinsol, 1e-15) != KIN_SUCCESS)
    SUN_FAIL("KINSetScaledStepTol");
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
  SUNLinearSolver solvers[] = { z->kept_c, z->kept_k, z->lsc, z->lsk,
                                z->lsp, z->lse, z->lsd };
  for (size_t k = 0; k < sizeof solvers / sizeof solvers[0]; k++)
    if (solvers[k] != NULL)
      SUNLinSolFree(solvers[k]);
  SUNMatrix matrices[] = { z->jc, z->jk, z->jp, z->je, z->jd };
  for (size_t k = 0; k < sizeof matrices / sizeof matrices[0]; k++)
    if (matrices[k] != NULL)
      SUNMatDestroy(matrices[k]);
  N_Vector vectors[] = { z->yv, z->uv, z->ones_v, z->xv, z->bv, z->tv, z->lv };
  for (size_t k = 0; k < sizeof vectors / sizeof vectors[0]; k++)
    if (vectors[k] != NULL)
      N_VDestroy(vectors[k]);
  if (z->ctx != NULL)
    SUNContext_Free(&z->ctx);
  shellbd_cholesky_free(z->chol_c);
  shellbd_cholesky_free(z->chol_k);
  shellbd_cholesky_free(z->chol_p);
  free(z->chol_rhs);
  shellbd_neighbours_free(z->nl);
  shellbd_hessian_free(z->h);
  pattern_free(&z->pc);
  pattern_free(&z->pk);
  pattern_free(&z->pp);
  pattern_free(&z->pe);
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
  free(z->tangent);
  free(z->load);
  free(z->accepted);
  free(z->min_force);
  free(z->min_next);
  free(z);
}

/* The status of a failed SUNDIALS call: a callback's own failure when there
 * was one, else SHELLBD_ENOCONV with the solver's message. */
static int solver_failure(shellbd_zerot *z, shellbd_error *err,
                          const char *what, int flag)
{
  if (z->failure != SHELLBD_OK)
    return shellbd_error_set(err, z->failure, "zerot: %s: %s", what,
                             shellbd_strerror(z->failure));
  return shellbd_error_set(err, SHELLBD_ENOCONV,
                           "zerot: %s failed (flag %d)%s%s", what, flag,
                           z->log.message[0] ? ": " : "", z->log.message);
}

static void begin_call(shellbd_zerot *z, const shellbd_network *net,
                       double tension)
{
  z->net = net;
  z->tension = tension;
  z->failure = SHELLBD_OK;
  z->log.message[0] = '\0';
}

/* ---- CVODE ---------------------------------------------------------------- */

static void cvode_stats(shellbd_zerot *z, shellbd_zerot_stats *s)
{
  long v = 0;
  if (CVodeGetNumSteps(z->cvode, &v) == CV_SUCCESS)
    s->cv_steps += v;
  if (CVodeGetNumRhsEvals(z->cvode, &v) == CV_SUCCESS)
    s->cv_rhs_evals += v;
  if (CVodeGetNumJacEvals(z->cvode, &v) == CVLS_SUCCESS)
    s->cv_jac_evals += v;
  if (CVodeGetNumLinSolvSetups(z->cvode, &v) == CV_SUCCESS)
    s->cv_lin_setups += v;
  if (CVodeGetNumNonlinSolvIters(z->cvode, &v) == CV_SUCCESS)
    s->cv_nonlin_iters += v;
  if (CVodeGetNumNonlinSolvConvFails(z->cvode, &v) == CV_SUCCESS)
    s->cv_nonlin_fails += v;
  if (CVodeGetNumErrTestFails(z->cvode, &v) == CV_SUCCESS)
    s->cv_err_fails += v;
}

static int cvode_start(shellbd_zerot *z, double t_stop, shellbd_error *err)
{
  kept_reset(z->kept_c);
  if (CVodeReInit(z->cvode, 0.0, z->yv) != CV_SUCCESS)
    return solver_failure(z, err, "CVodeReInit", -1);
  if (CVodeSetStopTime(z->cvode, t_stop) != CV_SUCCESS)
    return solver_failure(z, err, "CVodeSetStopTime", -1);
  return SHELLBD_OK;
}

/* CVODE from r until max |f_i| <= threshold; r updated only on success. */
static int relax_to(shellbd_zerot *z, double *r, double threshold,
                    shellbd_zerot_stats *s, shellbd_error *err)
{
  memcpy(z->y, r, z->dim * sizeof *r);
  double residual = 0, energy = 0;
  int status = evaluate(z, z->y, &residual, &energy, err);
  if (status != SHELLBD_OK)
    return status;
  double t = 0;
  if (residual > threshold) {
    if ((status = cvode_start(z, z->p.t_max, err)) != SHELLBD_OK)
      return status;
    long steps = 0, restarts = 0, failures = 0;
    double window_start = residual;
    for (;;) {
      int flag = CVode(z->cvode, z->p.t_max, z->yv, &t, CV_ONE_STEP);
      /* A failed step (the corrector or the error test failing at a
       * contact kink: the Hessian of Eq. 1 jumps where a pair reaches its
       * contact distance) restarts from the last accepted state, whose
       * time and position CVode returned, with a fresh history. */
      if ((flag == CV_CONV_FAILURE || flag == CV_ERR_FAILURE)
          && failures < 10) {
        failures++;
        if (CVodeReInit(z->cvode, t, z->yv) != CV_SUCCESS)
          return solver_failure(z, err, "CVodeReInit", -1);
        continue;
      }
      if (flag < 0) {
        cvode_stats(z, s);
        return solver_failure(z, err, "CVODE", flag);
      }
      steps++;
      if ((status = evaluate(z, z->y, &residual, &energy, err)) != SHELLBD_OK)
        break;
      if (residual <= threshold)
        break;
      /* A stalled integration (the residual not 10% lower after
       * STALL_WINDOW steps: a stale Jacobian at a contact kink) restarts
       * from the current state and time with a fresh Jacobian. */
      if (steps % STALL_WINDOW == 0) {
        if (residual > 0.9 * window_start && restarts < 3) {
          cvode_stats(z, s);
          if (CVodeReInit(z->cvode, t, z->yv) != CV_SUCCESS)
            return solver_failure(z, err, "CVodeReInit", -1);
          restarts++;
        }
        window_start = residual;
      }
      if (t >= z->p.t_max || steps >= z->p.max_steps) {
        status = shellbd_error_set(err, SHELLBD_ENOCONV,
                                   "zerot: relax: max |f| = %g > %g f0 after "
                                   "%ld steps, t = %g tau",
                                   residual, threshold, steps, t);
        break;
      }
    }
    cvode_stats(z, s);
    if (status != SHELLBD_OK)
      return status;
  }
  s->time += t;
  s->method = SHELLBD_ZEROT_CVODE;
  s->residual = residual;
  s->energy = energy;
  memcpy(r, z->y, z->dim * sizeof *r);
  return SHELLBD_OK;
}

int shellbd_zerot_integrate(shellbd_zerot *z, const shellbd_network *net,
                            double *r, double tension, double t_end,
                            shellbd_zerot_stats *stats, shellbd_error *err)
{
  shellbd_zerot_stats local;
  shellbd_zerot_stats *s = stats != NULL ? stats : &local;
  stats_clear(s);
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  if (!positive(t_end))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: integrate: t_end must be > 0, got %g",
                             t_end);
  begin_call(z, net, tension);
  memcpy(z->y, r, z->dim * sizeof *r);
  if ((status = cvode_start(z, t_end, err)) != SHELLBD_OK)
    return status;
  double t = 0;
  int flag = CVode(z->cvode, t_end, z->yv, &t, CV_NORMAL);
  cvode_stats(z, s);
  if (flag < 0)
    return solver_failure(z, err, "CVODE", flag);
  double residual = 0, energy = 0;
  if ((status = evaluate(z, z->y, &residual, &energy, err)) != SHELLBD_OK)
    return status;
  s->time = t;
  s->method = SHELLBD_ZEROT_CVODE;
  s->residual = residual;
  s->energy = energy;
  memcpy(r, z->y, z->dim * sizeof *r);
  return SHELLBD_OK;
}

/* ---- KINSOL ------------------------------------------------------------------ */

static int newton_attempt(shellbd_zerot *z, double *r,
                          shellbd_zerot_stats *s, shellbd_error *err)
{
  size_t dim = z->dim;
  memcpy(z->r0, r, dim * sizeof *r);
  select_gauge(z, z->r0, shellbd_hessian_symmetries(z->tension));
  memcpy(z->u, r, dim * sizeof *r);
  kept_reset(z->kept_k);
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
    return solver_failure(z, err, "KINSOL", flag);
  double residual = 0, energy = 0;
  int status = evaluate(z, z->u, &residual, &energy, err);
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
static int newton(shellbd_zerot *z, double *r, shellbd_zerot_stats *s,
                  shellbd_error *err)
{
  z->jacobian_shift = 0.0;
  int status = newton_attempt(z, r, s, err);
  if (status == SHELLBD_OK || status == SHELLBD_ENOMEM)
    return status;
  z->jacobian_shift = z->p.floppy_shift;
  status = newton_attempt(z, r, s, err);
  z->jacobian_shift = 0.0;
  return status;
}

int shellbd_zerot_newton(shellbd_zerot *z, const shellbd_network *net,
                         double *r, double tension, shellbd_zerot_stats *stats,
                         shellbd_error *err)
{
  shellbd_zerot_stats local;
  shellbd_zerot_stats *s = stats != NULL ? stats : &local;
  stats_clear(s);
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  begin_call(z, net, tension);
  return newton(z, r, s, err);
}

/* ---- inertia --------------------------------------------------------------- */

/* Factorises H + shift I on the free coordinates of the current gauge
 * (z->h computed, pins selected) into lsp and counts its non-positive
 * pivots into *negative: Sylvester's inertia when KLU kept to the diagonal,
 * else -1 (the pivot signs then say nothing; also for a zero pivot, which
 * KLU refuses: exactly singular). */
static int factor_pinned(shellbd_zerot *z, double shift, int *negative,
                         shellbd_error *err)
{
  z->inertia_current = 0;
  z->chol_p_current = 0;
  if (z->p.linear == SHELLBD_ZEROT_LINEAR_CHOLMOD) {
    /* Positive definite: no negative pivot (Sylvester), and the factor
     * serves tangent() and minimize's step. */
    int st = chol_fill_pinned(z, z->chol_p, shift) == 0
                 ? shellbd_cholesky_factor(z->chol_p)
                 : -1;
    if (st < 0)
      return shellbd_error_set(err, SHELLBD_ENOMEM,
                               "zerot: CHOLMOD: out of memory");
    if (st == 0) {
      z->chol_p_current = 1;
      *negative = 0;
      return SHELLBD_OK;
    }
  }
  int changed = pattern_update(&z->pp, z->h, z->pins, z->n_pins);
  if (changed < 0 || fill_pinned_symmetric(z, z->jp, shift) != 0)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: out of memory");
  if (changed
      && SUNLinSol_KLUReInit(z->lsp, z->jp,
                             (sunindextype) shellbd_hessian_nnz(z->h),
                             SUNKLU_REINIT_PARTIAL) != 0)
    return solver_failure(z, err, "SUNLinSol_KLUReInit", -1);
  *negative = -1;
  if (klu_setup(z->lsp, z->jp) != 0)
    return SHELLBD_OK;
  const sun_klu_common *common = SUNLinSol_KLUGetCommon(z->lsp);
  const sun_klu_numeric *numeric = SUNLinSol_KLUGetNumeric(z->lsp);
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

/* z->tangent = A^-1 z->load with the factor of the last factor_pinned
 * (CHOLMOD's or lsp's); 0 on success. */
static int pinned_solve(shellbd_zerot *z)
{
  if (z->chol_p_current)
    return shellbd_cholesky_solve(z->chol_p, z->load, z->tangent);
  return SUNLinSolSolve(z->lsp, z->jp, z->tv, z->lv, 0.0);
}

/* The number of negative eigenvalues of H on the complement of the symmetry
 * modes at r (the free coordinates of the gauge chosen at r) into
 * *negative, or -1 when undetermined (factor_pinned). */
static int inertia(shellbd_zerot *z, const double *r, int *negative,
                   shellbd_error *err)
{
  int status = shellbd_hessian_compute(z->h, z->net, r, z->nl, err);
  if (status != SHELLBD_OK)
    return status;
  select_gauge(z, r, shellbd_hessian_symmetries(z->tension));
  return factor_pinned(z, 0.0, negative, err);
}

int shellbd_zerot_unstable_modes(shellbd_zerot *z, const shellbd_network *net,
                                 const double *r, double tension,
                                 int *negative, shellbd_error *err)
{
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  begin_call(z, net, tension);
  return inertia(z, r, negative, err);
}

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
static int diagonal_ldlt(shellbd_zerot *z, double shift, int *negative,
                         double *direction, shellbd_error *err)
{
  *negative = -1;
  if (fill_pinned_symmetric(z, z->jd, shift) != 0)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: out of memory");
  /* A new analysis every time: the pattern follows z->h, and this test is
   * rare (unstable_count). */
  if (SUNLinSol_KLUReInit(z->lsd, z->jd,
                          (sunindextype) shellbd_hessian_nnz(z->h),
                          SUNKLU_REINIT_PARTIAL) != 0)
    return solver_failure(z, err, "SUNLinSol_KLUReInit", -1);
  if (SUNLinSolSetup(z->lsd, z->jd) != 0)
    return SHELLBD_OK;
  sun_klu_common *common = SUNLinSol_KLUGetCommon(z->lsd);
  sun_klu_numeric *numeric = SUNLinSol_KLUGetNumeric(z->lsd);
  sun_klu_symbolic *symbolic = SUNLinSol_KLUGetSymbolic(z->lsd);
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
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  begin_call(z, net, tension);
  if ((status = shellbd_hessian_compute(z->h, z->net, r, z->nl, err))
      != SHELLBD_OK)
    return status;
  select_gauge(z, r, shellbd_hessian_symmetries(z->tension));
  status = diagonal_ldlt(z, shift, negative, z->vec, err);
  if (status == SHELLBD_OK && *negative > 0 && direction != NULL)
    memcpy(direction, z->vec, z->dim * sizeof *direction);
  return status;
}

/* ---- minimize: damped Newton on U ----------------------------------------- */

/* From r until max |f_i| <= threshold by Levenberg-Marquardt steps on the
 * energy (zerot.h, "minimize"); r updated only on success.  Each step
 * solves (H_free + mu I) p = f_free with the pins held (p = 0 there).  H
 * is the model of shellbd_hessian_compute_model: pairs within `margin` of
 * contact count with their contact stiffness.  H + mu I must be positive
 * definite on the free coordinates (checked by its pivots), and no bead
 * may move more than max_move.  The quadratic model predicts the fall
 *   pred = f.p - p.H.p / 2 = (f.p + mu |p|^2) / 2    (as (H + mu I) p = f);
 * the step is taken when U falls by at least pred / 10 (the ratio test of
 * Nocedal & Wright's Algorithm 4.1, mu in the role of the radius); mu
 * shrinks by 3 after a fall of at least 3 pred / 4 and grows by 4 after a
 * refused step or an indefinite or singular factorisation.  Near the
 * minimum pred sinks below the round-off of U (ENERGY_ROUNDOFF |U|: sums
 * of O(N) terms); the fall is then measured by the trapezoidal rule on the
 * forces, (f(x) + f(x + p)).p / 2, exact for a quadratic U and free of the
 * cancellation.  The last steps are Newton's (mu at its floor
 * floppy_shift): quadratic convergence on the stiff modes, the rate
 * floppy_shift / lambda on a soft mode of stiffness lambda. */
#define ENERGY_ROUNDOFF 1e-10
static int minimize_to(shellbd_zerot *z, double *r, double threshold,
                       shellbd_zerot_stats *s, shellbd_error *err)
{
  size_t dim = z->dim, n = z->n;
  double *x = z->y, *force = z->min_force, *next = z->min_next;
  double *step = z->tangent, *rhs = z->load;
  memcpy(x, r, dim * sizeof *r);
  if (z->tension > 0)
    shellbd_zerot_align(z->net, x);
  double residual = 0, energy = 0;
  int status = evaluate(z, x, &residual, &energy, err);
  if (status != SHELLBD_OK)
    return status;
  memcpy(force, z->f, dim * sizeof *force);
  /* From 1e-3 beta: a first step close to Newton's on every mode stiffer
   * than a thousandth of the stiffest spring, damped on the softer ones. */
  double mu = 1e-3 * z->beta, mu_floor = z->p.floppy_shift;
  double mu_ceiling = 1e12 * z->beta;
  int fresh = 0;  /* z->h holds the model at x */
  /* Pairs within this of contact enter the model with their contact
   * stiffness (shellbd_hessian_compute_model): twice the last step's
   * largest bead displacement, the most by which a pair can close in a
   * step like it; it shrinks with the steps, so that the last steps are
   * Newton's on H itself. */
  double margin = z->p.max_move;
  long taken = 0;
  while (residual > threshold) {
    if (taken >= z->p.max_minimize || mu > mu_ceiling) {
      status = shellbd_error_set(err, SHELLBD_ENOCONV,
                                 "zerot: minimize: max |f| = %g > %g f0 "
                                 "after %ld steps (mu = %g f0/a)",
                                 residual, threshold, taken, mu);
      break;
    }
    if (!fresh) {
      if ((status = shellbd_hessian_compute_model(z->h, z->net, x, z->nl,
                                                  margin, err))
          != SHELLBD_OK)
        break;
      select_gauge(z, x, shellbd_hessian_symmetries(z->tension));
      fresh = 1;
    }
    int negative = -1;
    if ((status = factor_pinned(z, mu, &negative, err)) != SHELLBD_OK)
      break;
    s->min_factorisations++;
    if (negative != 0) {
      mu *= 4;
      continue;
    }
    for (size_t k = 0; k < dim; k++)
      rhs[k] = z->pinned[k] ? 0.0 : force[k];
    if (pinned_solve(z) != 0) {
      mu *= 4;
      continue;
    }
    double largest = 0;
    for (size_t i = 0; i < n; i++) {
      double d2 = step[i] * step[i] + step[n + i] * step[n + i]
                  + step[2 * n + i] * step[2 * n + i];
      if (d2 > largest || !isfinite(d2))
        largest = d2;
    }
    if (!(largest <= z->p.max_move * z->p.max_move)) {
      mu *= 4;
      continue;
    }
    for (size_t k = 0; k < dim; k++)
      next[k] = x[k] + step[k];
    double next_residual = 0, next_energy = 0;
    if ((status = evaluate(z, next, &next_residual, &next_energy, err))
        != SHELLBD_OK)
      break;
    double pred = 0.5 * (dot(dim, force, step) + mu * dot(dim, step, step));
    double fall = energy - next_energy;
    if (pred <= ENERGY_ROUNDOFF * fmax(1.0, fabs(energy)))
      fall = 0.5 * (dot(dim, force, step) + dot(dim, z->f, step));
    if (!(fall >= 0.1 * pred)) {
      mu *= 4;
      continue;
    }
    if (fall >= 0.75 * pred)
      mu = fmax(mu / 3, mu_floor);
    memcpy(x, next, dim * sizeof *x);
    memcpy(force, z->f, dim * sizeof *force);
    margin = fmin(2 * sqrt(largest), z->p.max_move);
    residual = next_residual;
    energy = next_energy;
    fresh = 0;
    taken++;
  }
  s->min_steps += taken;
  z->inertia_current = 0;
  if (status != SHELLBD_OK)
    return status;
  s->method = SHELLBD_ZEROT_MINIMIZE;
  s->residual = residual;
  s->energy = energy;
  memcpy(r, x, dim * sizeof *r);
  return SHELLBD_OK;
}

/* The descent of p.descent from r until max |f_i| <= threshold. */
static int descend(shellbd_zerot *z, double *r, double threshold,
                   shellbd_zerot_stats *s, shellbd_error *err)
{
  return z->p.descent == SHELLBD_ZEROT_DESCENT_MINIMIZE
             ? minimize_to(z, r, threshold, s, err)
             : relax_to(z, r, threshold, s, err);
}

/* ---- bordered solves: lambda_min and linear response ------------------------- */

/* Assembles and factorises [H + shift I, beta C; beta C^T, 0] at r, with C
 * the modes at r of the translations and `rotations`. */
static int factor_bordered(shellbd_zerot *z, const double *r, double shift,
                           unsigned rotations, shellbd_error *err)
{
  int status = shellbd_hessian_compute(z->h, z->net, r, z->nl, err);
  if (status != SHELLBD_OK)
    return status;
  z->n_modes = shellbd_hessian_rigid_modes(z->net, r, rotations, z->modes);
  int changed = pattern_update(&z->pe, z->h, NULL, 0);
  if (changed < 0 || fill_bordered(z, z->je, shift, z->modes, z->n_modes) != 0)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "zerot: out of memory");
  if (changed
      && SUNLinSol_KLUReInit(z->lse, z->je, (sunindextype) bordered_nnz(z),
                             SUNKLU_REINIT_PARTIAL) != 0)
    return solver_failure(z, err, "SUNLinSol_KLUReInit", -1);
  int flag = klu_setup(z->lse, z->je);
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
  int flag = SUNLinSolSolve(z->lse, z->je, z->xv, z->bv, 0.0);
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
  project_out_modes(z, q);
  double norm = sqrt(dot(dim, q, q));
  for (size_t e = 0; e < dim; e++)
    q[e] /= norm;
  size_t k = 0;
  int converged = 0;
  while (k < k_max) {
    double *qk = z->basis + k * dim, *w = z->basis + (k + 1) * dim;
    int status = bordered_solve(z, qk, w, err);
    if (status != SHELLBD_OK)
      return status;
    project_out_modes(z, w);
    z->t_alpha[k] = dot(dim, qk, w);
    for (int pass = 0; pass < 2; pass++)
      for (size_t i = 0; i <= k; i++) {
        const double *qi = z->basis + i * dim;
        double c = dot(dim, qi, w);
        for (size_t e = 0; e < dim; e++)
          w[e] -= c * qi[e];
      }
    double b = sqrt(dot(dim, w, w));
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
  norm = sqrt(dot(dim, ritz, ritz));
  for (size_t e = 0; e < dim; e++)
    ritz[e] /= norm;
  return SHELLBD_OK;
}

/* lambda_min with the current z->net; eigenvector into z->vec. */
static int lambda_min(shellbd_zerot *z, const double *r, unsigned rotations,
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
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  begin_call(z, net, 0.0);
  long iterations = 0;
  status = lambda_min(z, r, rotations, lambda, &iterations, err);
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

/* x = (H_g + shift I)^-1 e and *c = e.x, e the pole load direction
 * (z->load). */
static int shifted_response(shellbd_zerot *z, const double *r, double shift,
                            double *x, double *c, shellbd_error *err)
{
  int status = factor_bordered(z, r, shift,
                               shellbd_hessian_symmetries(z->tension), err);
  if (status != SHELLBD_OK)
    return status;
  double *e = z->load;
  memset(e, 0, z->dim * sizeof *e);
  e[z->net->pole_max] += 1.0;
  e[z->net->pole_min] -= 1.0;
  if ((status = bordered_solve(z, e, x, err)) != SHELLBD_OK)
    return status;
  *c = dot(z->dim, e, x);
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
static int compliance(shellbd_zerot *z, const double *r, double *c,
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
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  begin_call(z, net, tension);
  return compliance(z, r, c, response, NULL, err);
}

int shellbd_zerot_floppy_load(shellbd_zerot *z, const shellbd_network *net,
                              const double *r, double tension, double *share,
                              shellbd_error *err)
{
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  begin_call(z, net, tension);
  double c = 0;
  return compliance(z, r, &c, NULL, share, err);
}

/* ---- geometry ----------------------------------------------------------------- */

void shellbd_zerot_align(const shellbd_network *net, double *r)
{
  size_t n = net->n_beads, a = net->pole_min, b = net->pole_max;
  double d[3] = { r[b] - r[a], r[n + b] - r[n + a],
                  r[2 * n + b] - r[2 * n + a] };
  double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (len == 0)
    return;
  /* Axis k = d^ x x^ = (0, d_z, -d_y) / |d|, sin = |k|, cos = d_x / |d|. */
  double k[3] = { 0, d[2] / len, -d[1] / len };
  double sine = sqrt(k[1] * k[1] + k[2] * k[2]), cosine = d[0] / len;
  if (sine == 0) {
    if (cosine > 0)
      return;
    k[0] = 0, k[1] = 0, k[2] = 1; /* anti-aligned: half a turn about z */
  } else {
    k[1] /= sine;
    k[2] /= sine;
  }
  double c[3] = { 0, 0, 0 };
  for (size_t m = 0; m < 3; m++) {
    for (size_t i = 0; i < n; i++)
      c[m] += r[m * n + i];
    c[m] /= (double) n;
  }
  /* Rodrigues: v' = v cos + (k x v) sin + k (k . v)(1 - cos). */
  for (size_t i = 0; i < n; i++) {
    double v[3] = { r[i] - c[0], r[n + i] - c[1], r[2 * n + i] - c[2] };
    double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    double cross[3] = { k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2],
                        k[0] * v[1] - k[1] * v[0] };
    for (size_t m = 0; m < 3; m++)
      r[m * n + i] = c[m] + v[m] * cosine + cross[m] * sine
                     + k[m] * kv * (1 - cosine);
  }
}

/* ---- drivers ------------------------------------------------------------------- */

/* The number of negative eigenvalues at the equilibrium r: the inertia, or
 * Lanczos when the inertia is undetermined (then 1 for lambda_min < 0), or
 * the diagonal-pivot LDL^T of H_free + floppy_shift I when Lanczos does
 * not converge; z->escape_ready then says that z->vec holds its direction
 * of negative curvature at r (relax_stable computes lambda_min's
 * eigenvector otherwise). */
static int unstable_count(shellbd_zerot *z, const double *r, int *negative,
                          shellbd_zerot_stats *s, shellbd_error *err)
{
  z->escape_ready = 0;
  int status = inertia(z, r, negative, err);
  if (status != SHELLBD_OK || *negative == 0)
    return status;
  /* Negative pivots (or an inconclusive count, -1).  A floppy mode
   * (lambda = 0, zerot.h) has a pivot of round-off size and either sign;
   * an eigenvalue above -floppy_shift is one of those, not an instability
   * to escape along.  The inertia of H_free + floppy_shift I says so when
   * it is positive definite (every eigenvalue of H_free above -s): one
   * factorisation, where Lanczos meets a cluster of hundreds of floppy
   * eigenvalues that tension has split by less than its tolerance, and
   * need not converge (the paper-size filled nucleus, docs/nucleus.md). */
  int shifted = -1, again = -1;
  if ((status = factor_pinned(z, z->p.floppy_shift, &shifted, err))
      != SHELLBD_OK)
    return status;
  /* lsp holds H again, as mark_accepted promises (tangent()). */
  if ((status = factor_pinned(z, 0.0, &again, err)) != SHELLBD_OK)
    return status;
  if (shifted == 0) {
    *negative = 0;
    return SHELLBD_OK;
  }
  /* lambda_min decides. */
  double lambda = 0;
  long it = 0;
  status = lambda_min(z, r, shellbd_hessian_symmetries(z->tension), &lambda,
                      &it, err);
  s->lanczos_iters += it;
  if (status == SHELLBD_OK) {
    *negative = lambda >= -z->p.floppy_shift ? 0
                : *negative > 0                ? *negative
                                               : 1;
    return status;
  }
  if (status != SHELLBD_ENOCONV)
    return status;
  /* The floppy cluster, split by the load by less than Lanczos resolves
   * (the paper-size filled nucleus, docs/nucleus.md), and KLU's pivots
   * off the diagonal: the LDL^T with diagonal pivots decides at the same
   * resolution (an eigenvalue of H_free below -s or not), and gives the
   * direction to escape along.  lambda_min is computed at the same r, with
   * the same gauge (select_gauge is a function of r). */
  select_gauge(z, r, shellbd_hessian_symmetries(z->tension));
  int below = -1;
  shellbd_error ldlt_err = { 0 };
  int ldlt = diagonal_ldlt(z, z->p.floppy_shift, &below, z->vec, &ldlt_err);
  if (ldlt != SHELLBD_OK) {
    *err = ldlt_err;
    return ldlt;
  }
  if (below < 0)
    return status; /* Lanczos's error stands */
  s->ldlt_decisions++;
  *negative = below;
  z->escape_ready = below > 0;
  return SHELLBD_OK;
}

/* Records that lsp now holds the inertia factorisation of r. */
static void mark_accepted(shellbd_zerot *z, const double *r)
{
  memcpy(z->accepted, r, z->dim * sizeof *r);
  z->accepted_tension = z->tension;
  z->inertia_current = 1;
}

/* Descends to force_tol; an unstable end (stalled at a saddle) is
 * left along the unstable eigenvector, displaced by `escape` at most per
 * bead, and the flow resumed, at most four times. */
static int relax_stable(shellbd_zerot *z, double *r, shellbd_zerot_stats *s,
                        shellbd_error *err)
{
  int status = descend(z, r, z->p.force_tol, s, err);
  for (int escape = 0; status == SHELLBD_OK; escape++) {
    int negative = -1;
    if ((status = unstable_count(z, r, &negative, s, err)) != SHELLBD_OK)
      break;
    s->unstable = negative;
    if (negative == 0 || escape == 4) {
      mark_accepted(z, r);
      break;
    }
    if (!z->escape_ready) {
      double lambda = 0;
      long it = 0;
      status = lambda_min(z, r, shellbd_hessian_symmetries(z->tension),
                          &lambda, &it, err);
      s->lanczos_iters += it;
      if (status != SHELLBD_OK)
        break;
    }
    double largest = 0;
    for (size_t i = 0; i < z->n; i++) {
      double v2 = z->vec[i] * z->vec[i] + z->vec[z->n + i] * z->vec[z->n + i]
                  + z->vec[2 * z->n + i] * z->vec[2 * z->n + i];
      if (v2 > largest)
        largest = v2;
    }
    double step = z->p.escape / sqrt(largest);
    for (size_t e = 0; e < z->dim; e++)
      r[e] += step * z->vec[e];
    s->escapes++;
    status = descend(z, r, z->p.force_tol, s, err);
  }
  return status;
}

int shellbd_zerot_relax(shellbd_zerot *z, const shellbd_network *net,
                        double *r, double tension, shellbd_zerot_stats *stats,
                        shellbd_error *err)
{
  shellbd_zerot_stats local;
  shellbd_zerot_stats *s = stats != NULL ? stats : &local;
  stats_clear(s);
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  begin_call(z, net, tension);
  memcpy(z->start, r, z->dim * sizeof *r);
  status = relax_stable(z, z->start, s, err);
  if (status == SHELLBD_OK)
    memcpy(r, z->start, z->dim * sizeof *r);
  return status;
}

/* Newton from `trial` as the continuation of a state of energy e_from at
 * this tension: accepted when converged, stable, and not higher in energy
 * (a gradient flow from the start can only go down).  On acceptance trial
 * holds the equilibrium and s its residual, energy and inertia. */
static int newton_accept(shellbd_zerot *z, double *trial, double e_from,
                         shellbd_zerot_stats *s)
{
  shellbd_error ignored = { 0 };
  shellbd_zerot_stats ns;
  stats_clear(&ns);
  int status = newton(z, trial, &ns, &ignored);
  stats_add(s, &ns);
  /* Energies are sums of O(N) terms of size up to |U|: 1e-10 relative
   * covers their round-off. */
  if (status != SHELLBD_OK
      || ns.energy > e_from + 1e-10 * fmax(1.0, fabs(e_from)))
    return 0;
  int negative = -1;
  if (unstable_count(z, trial, &negative, s, &ignored) != SHELLBD_OK
      || negative != 0)
    return 0;
  s->method = SHELLBD_ZEROT_KINSOL;
  s->residual = ns.residual;
  s->energy = ns.energy;
  s->unstable = 0;
  mark_accepted(z, trial);
  return 1;
}

/* From any state: the flow until max |f| <= newton_from, Newton polish,
 * else the flow on to force_tol; or the minimiser to force_tol (its own
 * Newton polish).  state is updated only on success. */
static int settle(shellbd_zerot *z, double *state, shellbd_zerot_stats *s,
                  shellbd_error *err)
{
  if (z->p.descent == SHELLBD_ZEROT_DESCENT_MINIMIZE)
    return relax_stable(z, state, s, err);
  double threshold = fmax(z->p.newton_from, z->p.force_tol);
  int status = relax_to(z, state, threshold, s, err);
  if (status != SHELLBD_OK)
    return status;
  if (s->residual > z->p.force_tol) {
    /* Rotated so that the pole axis is along x (an exact rigid motion, the
     * orientation of every equilibrium under F > 0): Newton's linearised
     * rotations would stretch the shell, and its line search would crawl
     * along the soft rotational modes (stiffness F (x_max - x_min)). */
    memcpy(z->trial, state, z->dim * sizeof *state);
    if (z->tension > 0)
      shellbd_zerot_align(z->net, z->trial);
    if (newton_accept(z, z->trial, s->energy, s)) {
      memcpy(state, z->trial, z->dim * sizeof *state);
      return SHELLBD_OK;
    }
    s->newton_rejected++;
  }
  if ((status = relax_stable(z, state, s, err)) != SHELLBD_OK)
    return status;
  s->method = SHELLBD_ZEROT_CVODE;
  return SHELLBD_OK;
}

int shellbd_zerot_steady_state(shellbd_zerot *z, const shellbd_network *net,
                               double *r, double tension,
                               shellbd_zerot_stats *stats, shellbd_error *err)
{
  shellbd_zerot_stats local;
  shellbd_zerot_stats *s = stats != NULL ? stats : &local;
  stats_clear(s);
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  begin_call(z, net, tension);
  memcpy(z->start, r, z->dim * sizeof *r);
  if ((status = settle(z, z->start, s, err)) != SHELLBD_OK)
    return status;
  memcpy(r, z->start, z->dim * sizeof *r);
  return SHELLBD_OK;
}

/* The tangent dr/dF = H_g^-1 e at the last accepted state, from its
 * inertia factorisation (H on the free coordinates; differentiating the
 * balance grad V(r(F)) = F e gives H dr/dF = e).  0 on success. */
static int tangent(shellbd_zerot *z)
{
  if (!z->inertia_current)
    return -1;
  memset(z->load, 0, z->dim * sizeof *z->load);
  if (!z->pinned[z->net->pole_max])
    z->load[z->net->pole_max] += 1.0;
  if (!z->pinned[z->net->pole_min])
    z->load[z->net->pole_min] -= 1.0;
  if (pinned_solve(z) != 0)
    return -1;
  for (size_t k = 0; k < z->dim; k++)
    if (!isfinite(z->tangent[k]))
      return -1;
  return 0;
}

int shellbd_zerot_follow(shellbd_zerot *z, const shellbd_network *net,
                         double *r, double tension_from, double tension_to,
                         shellbd_zerot_stats *stats, shellbd_error *err)
{
  shellbd_zerot_stats local;
  shellbd_zerot_stats *s = stats != NULL ? stats : &local;
  stats_clear(s);
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  if (!isfinite(tension_from) || !isfinite(tension_to))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: follow: tensions must be finite");
  double span = tension_to - tension_from;
  /* 1e-9: a span that is a whole number of steps up to round-off. */
  double count = ceil(fabs(span) / z->p.max_tension_step - 1e-9);
  if (!(count < 1e9))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: follow: %g sub-steps of %g f0: too many",
                             count, z->p.max_tension_step);
  long steps = count < 1 ? 1 : (long) count;
  double *state = z->start;
  memcpy(state, r, z->dim * sizeof *r);
  /* The factorisation in lsp serves the first predictor only when r is the
   * state it was computed for. */
  if (!(z->inertia_current && z->accepted_tension == tension_from
        && memcmp(z->accepted, r, z->dim * sizeof *r) == 0))
    z->inertia_current = 0;
  int any_descent = 0;  /* any sub-step settled by the descent */
  for (long k = 1; k <= steps; k++) {
    /* F_k by multiplication, not accumulation: the last is tension_to. */
    double f_k = k == steps ? tension_to
                            : tension_from + span * (double) k / (double) steps;
    begin_call(z, net, f_k);
    double residual = 0, e_from = 0;
    if ((status = evaluate(z, state, &residual, &e_from, err)) != SHELLBD_OK)
      return status;
    /* Predictor: the tangent from the last accepted state (whose pole
     * axis is along x already when its tension is positive), else the
     * state rotated so that its pole axis is along x. */
    double f_prev = k == 1 ? tension_from
                           : tension_from + span * (double) (k - 1)
                                                / (double) steps;
    memcpy(z->trial, state, z->dim * sizeof *state);
    if (f_prev > 0 && f_k > 0 && tangent(z) == 0) {
      for (size_t e = 0; e < z->dim; e++)
        z->trial[e] += (f_k - f_prev) * z->tangent[e];
    } else if (f_k > 0) {
      shellbd_zerot_align(net, z->trial);
    }
    s->substeps++;
    if (newton_accept(z, z->trial, e_from, s)) {
      memcpy(state, z->trial, z->dim * sizeof *state);
      continue;
    }
    /* Not the continued branch (a fold: the snap-through), or Newton
     * failed: the gradient flow from the previous state decides. */
    s->newton_rejected++;
    any_descent = 1;
    shellbd_zerot_stats cs;
    stats_clear(&cs);
    status = settle(z, state, &cs, err);
    stats_add(s, &cs);
    if (status != SHELLBD_OK)
      return status;
    s->residual = cs.residual;
    s->energy = cs.energy;
    s->unstable = cs.unstable;
  }
  s->method = !any_descent ? SHELLBD_ZEROT_KINSOL
              : z->p.descent == SHELLBD_ZEROT_DESCENT_MINIMIZE
                  ? SHELLBD_ZEROT_MINIMIZE
                  : SHELLBD_ZEROT_CVODE;
  memcpy(r, state, z->dim * sizeof *r);
  return SHELLBD_OK;
}

int shellbd_zerot_k1(shellbd_zerot *z, const shellbd_network *net,
                     const double *r, double *k1, double *equilibrium,
                     shellbd_zerot_stats *stats, shellbd_error *err)
{
  int status = check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  /* z->saved is touched neither by steady_state nor by compliance. */
  double *state = z->saved;
  memcpy(state, r, z->dim * sizeof *r);
  if ((status = shellbd_zerot_steady_state(z, net, state, 0.0, stats, err)))
    return status;
  shellbd_zerot_align(net, state);
  begin_call(z, net, 0.0);
  double c = 0;
  if ((status = compliance(z, state, &c, NULL, NULL, err)) != SHELLBD_OK)
    return status;
  if (!(c > 0))
    return shellbd_error_set(err, SHELLBD_ENOCONV,
                             "zerot: k1: compliance %g <= 0 (unstable state)",
                             c);
  *k1 = 1.0 / c;   /* 0 for a floppy shell (c = +inf) */
  if (equilibrium != NULL)
    memcpy(equilibrium, state, z->dim * sizeof *state);
  return SHELLBD_OK;
}
