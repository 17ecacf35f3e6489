/* shellbd/zerot.h: the zero-temperature force balance of the shell, on
 * SUNDIALS (CVODE, KINSOL, KLU).  docs/model.md, "Zero temperature".
 *
 * At kT = 0, Eq. 2 is the gradient flow
 *   zeta dr/dt = f(r) = -grad U(r)                                    (1)
 * with U of forces.h (bonds, Eq. 1, and the pole load -F (x_max - x_min)).
 * Its steady states are the force balances f(r) = 0.
 *
 *  relax   CVODE (BDF, KLU with the analytic Jacobian -H / zeta, hessian.h)
 *          integrates (1) until the largest force on any bead is at most
 *          force_tol: the state the paper's zero-temperature Euler stage
 *          approaches.
 *  newton  KINSOL (Newton with line search, KLU) on f(r) = 0 with the
 *          exact symmetries of U removed by a gauge that pins m coordinates
 *          at their starting values r0:
 *            G_k = -f_k(r)               for the free coordinates,
 *            G_k = beta (r_k - r0_k)     for the m pinned ones,
 *          Jacobian: the rows of H, the pinned rows beta e_k (sparse, no
 *          border).  The symmetry modes (hessian.h: six at F = 0; three
 *          translations and the rotation about the load axis x otherwise,
 *          the tension fixing the rotations about y and z) are the columns
 *          of C at r0; the pinned coordinates are the m rows of C chosen by
 *          pivoted Gram-Schmidt, so that C restricted to them is invertible
 *          and well conditioned: no symmetry motion leaves them fixed.  At a
 *          solution the pins carry no reaction (f sums to zero force and to
 *          zero torque about every symmetry axis identically, and the pins
 *          determine a rigid motion uniquely), so f(r) = 0 on every
 *          coordinate: a true balance.  beta, the network's largest
 *          stiffness, puts both kinds of rows on one scale.
 *  minimize  the alternative descent for floppy networks (the nucleus):
 *          damped Newton on U, (H_free + mu I) p = f_free on the free
 *          coordinates of newton's gauge, mu > 0 adapted on the energy
 *          (Levenberg-Marquardt; Nocedal & Wright, Numerical Optimization,
 *          2nd ed., Sec. 4.1 and 10.3).  It ends in a local minimum of U,
 *          which is the end of the flow (1) from the same start when the
 *          two stay in one basin, not necessarily otherwise: past a fold
 *          the flow, not the minimiser, decides which branch the shell
 *          snaps to, so the flow is the default.  The filled shells'
 *          polymer makes the flow crawl (docs/nucleus.md).
 *  steady_state  relax until max |f_i| <= newton_from, rotate the pole
 *          axis onto x (F > 0), then newton; the Newton result is accepted
 *          only if converged, stable and not higher in energy than its
 *          start (the flow only descends), else relax continues to
 *          force_tol.  The `--zero-t-stage solver` of `run`.  With
 *          descent MINIMIZE: minimize to force_tol (its last steps are
 *          Newton's, mu -> floppy_shift).
 *  follow  natural-parameter continuation in F along the branch of
 *          quasi-static loading: sub-steps of at most max_tension_step;
 *          each starts Newton from the previous solution plus the tangent
 *          dF H_g^-1 e (the first step from F = 0: rotated so that the
 *          pole axis is along x); accepted as above, else (a fold of the
 *          branch: a snap-through) steady_state from the previous solution
 *          at the new tension.
 *
 * Stability.  A state is stable when H is positive definite on the
 * complement of the symmetry modes.  At an equilibrium the modes are exact
 * zero modes of H, so this holds on one complement iff on every one; the
 * drivers test it on the pinned coordinates' complement by the inertia of
 * H restricted to the free coordinates (Sylvester: the signs of the pivots
 * of a symmetric LDU factorisation, KLU with symmetric AMD ordering, no
 * BTF, diagonal pivots).  Non-positive pivots are tested by the inertia of
 * H_free + floppy_shift I (positive definite: only floppy modes of
 * round-off sign, stable), and then by lambda_min >= -floppy_shift
 * (Lanczos), also when KLU had to pivot off the diagonal.
 * lambda_min, the smallest eigenvalue of H on the orthogonal complement of
 * chosen rigid modes, comes from shift-invert Lanczos with full
 * reorthogonalisation on the bordered matrix [H + sI, beta C; beta C^T, 0]
 * (its solve is the inverse of H + sI compressed to the complement), which
 * is exact at any state, equilibrium or not.
 *
 * Every equilibrium this module returns has max |f_i| <= force_tol, checked
 * on forces recomputed by shellbd_forces_compute; an unconverged state is
 * never returned (SHELLBD_ENOCONV, positions untouched).
 *
 * Units: a, f0, tau = zeta a / f0 (f0 a energies, f0/a stiffnesses). */
#ifndef SHELLBD_ZEROT_H
#define SHELLBD_ZEROT_H

#include "shellbd/network.h"
#include "shellbd/status.h"

/* Which solver produced a state. */
enum { SHELLBD_ZEROT_NONE = 0, SHELLBD_ZEROT_KINSOL = 1, SHELLBD_ZEROT_CVODE = 2,
       SHELLBD_ZEROT_MINIMIZE = 3 };

/* How relax and steady_state descend (shellbd_zerot_params.descent). */
enum { SHELLBD_ZEROT_DESCENT_FLOW = 0, SHELLBD_ZEROT_DESCENT_MINIMIZE = 1 };

/* The factorisation of the symmetric systems (shellbd_zerot_params.linear):
 * CHOLMOD's LDL^T where the matrix is positive definite, KLU otherwise
 * (default), or KLU always (the solver before CHOLMOD; for benchmarks). */
enum { SHELLBD_ZEROT_LINEAR_CHOLMOD = 0, SHELLBD_ZEROT_LINEAR_KLU = 1 };

typedef struct {
  double drag;             /* zeta, f0 tau / a (1) */
  double force_tol;        /* steady state: max_i |f_i| <= this, f0 (1e-9) */
  double skin;             /* neighbour-list skin, a (0.3) */
  /* relax: CVODE BDF */
  double rtol;             /* relative tolerance (1e-6) */
  double atol;             /* absolute tolerance, a (1e-8) */
  double nonlin_coef;      /* CVODE's nonlinear convergence coefficient
                              (0.01; CVODE's default 0.1 can freeze the
                              state next to a contact, see
                              src/zerot/flow.c) */
  double t_max;            /* give up at this time, tau (1e10) */
  long max_steps;          /* give up after this many steps (200000) */
  /* newton: KINSOL */
  long max_newton;         /* Newton iterations per solve (12: a good start
                              converges in 3-5, a failing one is cut short) */
  double newton_from;      /* steady_state: hand over to Newton below
                              this largest force, f0 (1e-4) */
  double max_tension_step; /* follow: largest sub-step in F, f0 (0.1) */
  /* stability */
  double eigen_shift;      /* Lanczos shift s > 0, f0/a (1) */
  double eigen_tol;        /* relative accuracy of 1/(lambda_min + s) (1e-10) */
  long eigen_max_iter;     /* Lanczos vectors at most (400) */
  double escape;           /* relax: largest bead displacement along the
                              unstable eigenvector to leave a saddle, a
                              (1e-3) */
  /* floppy modes (shellbd_zerot_floppy_load) */
  double floppy_shift;     /* s, f0/a: modes with lambda << s count as
                              floppy (1e-6) */
  double floppy_share;     /* above this share of the load on them the
                              compliance is infinite (1e-6) */
  /* descent (relax, steady_state, follow's fallback) */
  int descent;             /* SHELLBD_ZEROT_DESCENT_FLOW: CVODE along (1)
                              (default); _MINIMIZE: damped Newton on U */
  double max_move;         /* minimize: largest bead displacement of one
                              step, a (0.1) */
  long max_minimize;       /* minimize: steps at most (20000) */
  int linear;              /* SHELLBD_ZEROT_LINEAR_CHOLMOD (default) or
                              _KLU */
} shellbd_zerot_params;

/* The defaults above. */
void shellbd_zerot_params_default(shellbd_zerot_params *p);
/* SHELLBD_EINVAL naming the first parameter out of range. */
int shellbd_zerot_params_check(const shellbd_zerot_params *p,
                               shellbd_error *err);

typedef struct {
  int method;              /* SHELLBD_ZEROT_*: what produced the state
                              (follow: the descent's, CVODE or
                              MINIMIZE, when any sub-step needed it) */
  double residual;         /* max_i |f_i| at the returned state, f0 */
  double energy;           /* U at the returned state, f0 a */
  int unstable;            /* negative eigenvalues of H off the symmetry
                              modes at the returned state (0: stable; -1:
                              not determined) */
  /* CVODE, summed over the calls made */
  double time;             /* integrated time, tau */
  long cv_steps, cv_rhs_evals, cv_jac_evals, cv_lin_setups;
  long cv_nonlin_iters, cv_nonlin_fails, cv_err_fails;
  /* KINSOL */
  long kin_solves, kin_iters, kin_func_evals, kin_jac_evals, kin_backtracks;
  long newton_rejected;    /* Newton results refused */
  long substeps;           /* follow: continuation sub-steps */
  long escapes;            /* saddles left along the unstable direction */
  long min_steps;          /* minimize: steps accepted */
  long min_factorisations; /* minimize: KLU factorisations (rejected
                              steps and mu increases included) */
  long lanczos_iters;      /* Lanczos vectors built */
  long ldlt_decisions;     /* stability decided by the diagonal-pivot LDL^T
                              (shellbd_zerot_ldlt_inertia) where Lanczos
                              did not converge */
} shellbd_zerot_stats;

typedef struct shellbd_zerot shellbd_zerot;

/* A workspace for networks of net's size: SUNDIALS context, vectors,
 * matrices, the three KLU solvers, CVODE and KINSOL memory, the Hessian and
 * the neighbour list, allocated once.  Returns NULL and fills err. */
shellbd_zerot *shellbd_zerot_alloc(const shellbd_network *net,
                                   const shellbd_zerot_params *p,
                                   shellbd_error *err);
/* Frees the workspace and every SUNDIALS object it holds (not the network);
 * NULL is a no-op. */
void shellbd_zerot_free(shellbd_zerot *z);
/* The parameters in use (a copy made at alloc). */
const shellbd_zerot_params *shellbd_zerot_get_params(const shellbd_zerot *z);

/* In every function below, r is the 3N positions (network.h layout), net
 * has the size the workspace was allocated for, stats (may be NULL) is
 * overwritten, and on any failure r is left as it was. */

/* CVODE from r to time t_end (> 0) under tension F: the trajectory of (1)
 * at a fixed time (the cross-check of the Euler integrator). */
int shellbd_zerot_integrate(shellbd_zerot *z, const shellbd_network *net,
                            double *r, double tension, double t_end,
                            shellbd_zerot_stats *stats, shellbd_error *err);

/* The descent from r (CVODE along (1), or the minimiser, per
 * p.descent) until max_i |f_i| <= force_tol; an unstable end
 * (a saddle the flow stalled at) is left along its unstable eigenvector
 * and the flow resumed, up to four times. */
int shellbd_zerot_relax(shellbd_zerot *z, const shellbd_network *net,
                        double *r, double tension, shellbd_zerot_stats *stats,
                        shellbd_error *err);

/* KINSOL Newton from r: an equilibrium (stable or not: Newton also finds
 * saddles; see shellbd_zerot_unstable_modes),
 * or SHELLBD_ENOCONV. */
int shellbd_zerot_newton(shellbd_zerot *z, const shellbd_network *net,
                         double *r, double tension, shellbd_zerot_stats *stats,
                         shellbd_error *err);

/* The steady state of (1) from r: relax, Newton polish, relax fallback. */
int shellbd_zerot_steady_state(shellbd_zerot *z, const shellbd_network *net,
                               double *r, double tension,
                               shellbd_zerot_stats *stats, shellbd_error *err);

/* Continuation from the equilibrium r at tension_from to tension_to. */
int shellbd_zerot_follow(shellbd_zerot *z, const shellbd_network *net,
                         double *r, double tension_from, double tension_to,
                         shellbd_zerot_stats *stats, shellbd_error *err);

/* lambda_min at r (f0/a): the smallest eigenvalue of H on the orthogonal
 * complement of the symmetry modes at this tension (hessian.h): the
 * stability of a state, zero at a fold.  vector (3N, may be NULL) receives
 * the unit eigenvector.  SHELLBD_ENOCONV when Lanczos does not converge
 * within eigen_max_iter vectors. */
int shellbd_zerot_lambda_min(shellbd_zerot *z, const shellbd_network *net,
                             const double *r, double tension, double *lambda,
                             double *vector, shellbd_error *err);

/* The same off the translations and the rotations in `rotations`
 * (SHELLBD_ROTATE_*): SHELLBD_ROTATE_ALL gives the stiffness of the shape
 * with the orientation held (lambda_shape of `shellbd solve`). */
int shellbd_zerot_lambda_rigid(shellbd_zerot *z, const shellbd_network *net,
                               const double *r, unsigned rotations,
                               double *lambda, double *vector,
                               shellbd_error *err);

/* The inertia test of the drivers: the number of negative eigenvalues of H
 * on the complement of the symmetry modes at this tension into *negative
 * (meaningful at an equilibrium). */
int shellbd_zerot_unstable_modes(shellbd_zerot *z, const shellbd_network *net,
                                 const double *r, double tension,
                                 int *negative, shellbd_error *err);

/* The inertia of H_free + shift I (H on the free coordinates of the gauge
 * of the inertia test) from its LDL^T factorisation with diagonal pivots
 * only, which needs no pivoting to keep the inertia: *negative = 0 when
 * it is positive definite (every eigenvalue of H_free above -shift), else
 * the number of its non-positive pivots (at least one eigenvalue below
 * -shift), and then direction (3N, may be NULL) a unit vector, zero on the
 * pinned coordinates, of curvature v.H.v < 0 (at most -shift to
 * round-off); -1 when undetermined.  The drivers' last resort where
 * Lanczos does not converge (src/zerot/drivers.c, unstable_count). */
int shellbd_zerot_ldlt_inertia(shellbd_zerot *z, const shellbd_network *net,
                               const double *r, double tension, double shift,
                               int *negative, double *direction,
                               shellbd_error *err);

/* The share of the pole load on the floppy modes at r: the zero-stiffness
 * directions of H off the symmetry modes, which a network with fewer bonds
 * than degrees of freedom (the nucleus shells, z = 4) has at F = 0.
 *   share = sum_m (e.v_m)^2 g(lambda_m / s) / |e|^2,
 * g(x) = 2 / ((1 + x)(2 + x)): 1 for lambda_m << s, 2 (s/lambda_m)^2 for
 * lambda_m >> s; s = floppy_shift.  From two shifted solves (no
 * eigenvectors).  A rigid state gives at most 2 (s/lambda_soft)^2 (for
 * the defaults and the shells of N = 250-1000, below 1e-10; docs/zerot.md);
 * a floppy one, the load's share on the null space, 0.01-0.1 for the
 * nucleus shells. */
int shellbd_zerot_floppy_load(shellbd_zerot *z, const shellbd_network *net,
                              const double *r, double tension, double *share,
                              shellbd_error *err);

/* The compliance c = e . H_g^+ e (a/f0) at r: the change of
 * x_pole_max - x_pole_min per unit change of F along the branch, H_g^+ the
 * inverse of H compressed to the complement of the symmetry modes at this
 * tension, e = +1 on x of pole_max and -1 on x of pole_min (not normalised:
 * the load is F e).  The local stiffness is 1 / c.  response (3N, may be
 * NULL) receives H_g^+ e = dr/dF.  Meaningful at a stable equilibrium whose
 * pole axis is along x (where e is orthogonal to the modes).  +INFINITY
 * (response 0) when the floppy share exceeds floppy_share: the load then
 * moves the shell along a mechanism and the linear stiffness 1/c is 0. */
int shellbd_zerot_compliance(shellbd_zerot *z, const shellbd_network *net,
                             const double *r, double tension, double *c,
                             double *response, shellbd_error *err);

/* k1 = 1 / (e . H^+ e) at F = 0 (Eq. 3's small-tension spring constant, a
 * deterministic linear response; 0 for a floppy state): the steady state at F = 0 from r (r is
 * not modified), rotated so that its pole axis is along x, then
 * 1 / compliance.  equilibrium (3N, may be NULL) receives that state. */
int shellbd_zerot_k1(shellbd_zerot *z, const shellbd_network *net,
                     const double *r, double *k1, double *equilibrium,
                     shellbd_zerot_stats *stats, shellbd_error *err);

/* Rotates r rigidly about the centroid of all beads so that
 * r_pole_max - r_pole_min points along +x (the orientation every
 * equilibrium under F > 0 has: zero torque from the two pole forces). */
void shellbd_zerot_align(const shellbd_network *net, double *r);

/* "kinsol", "cvode" or "none". */
const char *shellbd_zerot_method_name(int method);
/* The SUNDIALS version the library was built with ("6.4.1"). */
const char *shellbd_zerot_sundials_version(void);

#endif
