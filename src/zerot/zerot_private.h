/* zerot_private.h: the workspace of the zero-temperature solver and the
 * functions its files share (private to src/zerot/; the public API is
 * shellbd/zerot.h).  The package, read top-down:
 *
 *   params.c     parameters, their defaults and checks
 *   workspace.c  shellbd_zerot_alloc / _free (create -> configure the
 *                SUNDIALS objects), force evaluation, statistics, errors
 *   gauge.c      the symmetry modes, the pinned coordinates that fix them,
 *                the pole-axis alignment
 *   sparse.c     H and the matrices built from it in CSR (KLU) and as
 *                upper triangles (CHOLMOD); the analysed-pattern record
 *   linsol.c     the linear solver CVODE and KINSOL call: CHOLMOD where
 *                positive definite, else KLU keeping its analysis
 *   flow.c       the gradient flow zeta dr/dt = f(r) (Eq. 2, kT = 0), CVODE
 *   newton.c     Newton's method on f(r) = 0 in the gauge, KINSOL
 *   inertia.c    the number of negative eigenvalues of H (Sylvester), the
 *                diagonal-pivot LDL^T and its direction of negative curvature
 *   spectrum.c   bordered solves: lambda_min (shift-invert Lanczos), the
 *                compliance e.H^+ e and k1
 *   minimize.c   damped Newton (Levenberg-Marquardt) on the energy
 *   drivers.c    relax, steady_state, follow (continuation in F), k1
 *
 * The only files of shellbd that include SUNDIALS headers (6.x and 7.x
 * differences: sundials_compat.h).  The sparsity pattern of H changes when
 * beads come into or leave contact, and the pinned set can change between
 * solves: each KLU solver records the pattern (and pins) it last analysed
 * and asks for a new symbolic analysis (SUNLinSol_KLUReInit) exactly when
 * they differ; matrix storage grows with SUNSparseMatrix_Reallocate.
 *
 * Callbacks return 0 on success, 1 (recoverable: the solver retries with a
 * smaller step) for a non-finite trial state, -1 (fatal) otherwise, with
 * the status behind a fatal return in z->failure. */
#ifndef SHELLBD_ZEROT_PRIVATE_H
#define SHELLBD_ZEROT_PRIVATE_H

#include <math.h>
#include <stddef.h>

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "cholesky.h"
#include "sundials_compat.h"

#include "shellbd/forces.h"
#include "shellbd/hessian.h"
#include "shellbd/zerot.h"

/* Shared between the package's files, not exported from the library. */
#if defined(__GNUC__)
#define ZEROT_PRIVATE __attribute__((visibility("hidden")))
#else
#define ZEROT_PRIVATE
#endif

#define N_BORDER SHELLBD_MAX_RIGID_MODES

/* The pattern of H and the pinned set a KLU solver last analysed. */
typedef struct {
  int valid;
  size_t nnz, capacity, dim;
  size_t *row_ptr; /* dim + 1 */
  size_t *col;     /* capacity */
  size_t n_pins;
  size_t pins[N_BORDER];
} zerot_pattern;

/* One sparse factorisation: a CSR matrix, the KLU solver that factors it,
 * and the pattern that solver last analysed. */
typedef struct {
  SUNMatrix a;
  SUNLinearSolver klu;
  zerot_pattern analysed;
} zerot_klu;

struct shellbd_zerot {
  shellbd_zerot_params p;
  size_t n, dim, dim_b;          /* N, 3N, 3N + 6 */
  double beta;                   /* gauge and border scale, f0/a */
  const shellbd_network *net;    /* of the current call */
  double tension;                /* of the current call */
  double jacobian_shift;         /* added to H's diagonal in Newton's
                                    Jacobian: 0, or floppy_shift on retry
                                    (read by the KINSOL callbacks) */
  int failure;                   /* status behind a fatal callback return */
  shellbd_neighbours *nl;
  shellbd_hessian *h;
  double *f;                     /* 3N forces */
  double *y;                     /* 3N: CVODE's state */
  double *u;                     /* 3N: KINSOL's unknowns */
  double *ones;                  /* 3N + 6 */
  double *r0;                    /* 3N: gauge reference of the Newton solve */
  /* The gauge (gauge.c): the symmetry modes and the pinned coordinates. */
  double *modes;                 /* N_BORDER x 3N, orthonormal */
  size_t n_modes;
  size_t pins[N_BORDER];         /* pinned coordinates, ascending */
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
  double *pin_x, *pin_b;         /* 3N: solution and right-hand side of
                                    zerot_pinned_solve (the continuation's
                                    tangent dr/dF and load e; minimize's
                                    step and forces) */
  double *min_force, *min_next;  /* 3N: minimize's forces at the iterate,
                                    its candidate */
  /* The last state the drivers accepted, and whether the inertia factor
   * (zerot_factor_pinned at shift 0) is still that state's: the first
   * predictor of a continuation that starts there reuses it. */
  double *accepted;              /* 3N */
  double accepted_tension;
  int accepted_factored;
  SUNContext ctx;
  N_Vector yv, uv, ones_v, xv, bv, pin_xv, pin_bv;
  /* The KLU factorisations, named for what they factor. */
  zerot_klu flow;     /* CVODE's Newton matrix I - gamma J, J = -H / zeta */
  zerot_klu newton;   /* KINSOL's Jacobian: rows of H + shift I on the free
                         coordinates, beta e_k on the pinned ones */
  zerot_klu inertia;  /* H_free + shift I, beta on the pinned diagonal;
                         no BTF, diagonal pivots preferred */
  zerot_klu bordered; /* [H + sI, beta C; beta C^T, 0] */
  zerot_klu ldlt;     /* H_free + shift I, diagonal pivots only */
  /* The solvers CVODE and KINSOL call (linsol.c), around flow.klu and
   * newton.klu. */
  SUNLinearSolver flow_ls, newton_ls;
  /* CHOLMOD LDL^T of the flow's, Newton's and the inertia test's matrices
   * where they are positive definite (cholesky.h); inertia_by_cholmod: the
   * factor of the last zerot_factor_pinned is chol_inertia's, not
   * inertia.klu's. */
  shellbd_cholesky *chol_flow, *chol_newton, *chol_inertia;
  int inertia_by_cholmod;
  double *chol_rhs;              /* 3N: KINSOL's reduced right-hand side */
  void *cvode, *kinsol;
  shellbd_sun_log log;
};

static inline double zerot_dot(size_t len, const double *a, const double *b)
{
  double s = 0;
  for (size_t k = 0; k < len; k++)
    s += a[k] * b[k];
  return s;
}

static inline int zerot_positive(double v) { return v > 0 && isfinite(v); }

/* ---- workspace.c: calls, forces, statistics, errors --------------------- */
ZEROT_PRIVATE void zerot_begin_call(shellbd_zerot *z,
                                    const shellbd_network *net,
                                    double tension);
ZEROT_PRIVATE int zerot_check_size(const shellbd_zerot *z,
                                   const shellbd_network *net,
                                   shellbd_error *err);
ZEROT_PRIVATE int zerot_evaluate(shellbd_zerot *z, const double *x,
                                 double *residual, double *energy,
                                 shellbd_error *err);
ZEROT_PRIVATE int zerot_callback_status(shellbd_zerot *z, int status);
ZEROT_PRIVATE int zerot_solver_failure(shellbd_zerot *z, shellbd_error *err,
                                       const char *what, int flag);
ZEROT_PRIVATE void zerot_stats_clear(shellbd_zerot_stats *s);
ZEROT_PRIVATE void zerot_stats_add(shellbd_zerot_stats *to,
                                   const shellbd_zerot_stats *s);

/* ---- gauge.c ------------------------------------------------------------ */
ZEROT_PRIVATE void zerot_select_gauge(shellbd_zerot *z, const double *r,
                                      unsigned rotations);
ZEROT_PRIVATE void zerot_project_out_modes(const shellbd_zerot *z, double *v);

/* ---- sparse.c ----------------------------------------------------------- */
ZEROT_PRIVATE int zerot_pattern_alloc(zerot_pattern *pt, size_t dim);
ZEROT_PRIVATE void zerot_pattern_free(zerot_pattern *pt);
ZEROT_PRIVATE int zerot_pattern_update(zerot_pattern *pt,
                                       const shellbd_hessian *h,
                                       const size_t *pins, size_t n_pins);
ZEROT_PRIVATE int zerot_klu_reanalyse(zerot_klu *k, size_t nnz);
ZEROT_PRIVATE int zerot_fill_scaled(SUNMatrix a, const shellbd_hessian *h,
                                    double scale);
ZEROT_PRIVATE int zerot_fill_pinned(const shellbd_zerot *z, SUNMatrix a,
                                    double shift, int drop_pinned_columns);
ZEROT_PRIVATE int zerot_fill_bordered(const shellbd_zerot *z, SUNMatrix a,
                                      double shift, const double *modes,
                                      size_t m);
ZEROT_PRIVATE size_t zerot_bordered_nnz(const shellbd_zerot *z);
ZEROT_PRIVATE int zerot_chol_fill_matrix(shellbd_cholesky *c, SUNMatrix a);
ZEROT_PRIVATE int zerot_chol_fill_pinned(const shellbd_zerot *z,
                                         shellbd_cholesky *c, double shift);

/* ---- linsol.c ----------------------------------------------------------- */
enum { ZEROT_LINSOL_FLOW, ZEROT_LINSOL_NEWTON };
ZEROT_PRIVATE SUNLinearSolver zerot_linsol_alloc(SUNLinearSolver klu,
                                                 shellbd_zerot *z, int kind);
ZEROT_PRIVATE void zerot_linsol_reset(SUNLinearSolver s);
ZEROT_PRIVATE int zerot_klu_setup(SUNLinearSolver klu, SUNMatrix a);

/* ---- flow.c ------------------------------------------------------------- */
ZEROT_PRIVATE const char *zerot_flow_configure(shellbd_zerot *z);
ZEROT_PRIVATE int zerot_relax_to(shellbd_zerot *z, double *r,
                                 double threshold, shellbd_zerot_stats *s,
                                 shellbd_error *err);

/* ---- newton.c ----------------------------------------------------------- */
ZEROT_PRIVATE const char *zerot_newton_configure(shellbd_zerot *z);
ZEROT_PRIVATE int zerot_newton(shellbd_zerot *z, double *r,
                               shellbd_zerot_stats *s, shellbd_error *err);

/* ---- inertia.c ---------------------------------------------------------- */
ZEROT_PRIVATE int zerot_factor_pinned(shellbd_zerot *z, double shift,
                                      int *negative, shellbd_error *err);
ZEROT_PRIVATE int zerot_pinned_solve(shellbd_zerot *z);
ZEROT_PRIVATE int zerot_inertia(shellbd_zerot *z, const double *r,
                                int *negative, shellbd_error *err);
ZEROT_PRIVATE int zerot_diagonal_ldlt(shellbd_zerot *z, double shift,
                                      int *negative, double *direction,
                                      shellbd_error *err);

/* ---- spectrum.c --------------------------------------------------------- */
ZEROT_PRIVATE int zerot_lambda_min(shellbd_zerot *z, const double *r,
                                   unsigned rotations, double *lambda,
                                   long *iterations, shellbd_error *err);
ZEROT_PRIVATE int zerot_compliance(shellbd_zerot *z, const double *r,
                                   double *c, double *response, double *share,
                                   shellbd_error *err);

/* ---- minimize.c --------------------------------------------------------- */
ZEROT_PRIVATE int zerot_minimize_to(shellbd_zerot *z, double *r,
                                    double threshold, shellbd_zerot_stats *s,
                                    shellbd_error *err);

#endif
