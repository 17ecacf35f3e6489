/* flow.c: the gradient flow zeta dr/dt = f(r) (Eq. 2 at kT = 0) by CVODE.
 *
 * BDF with its Newton iteration on the Jacobian d(f/zeta)/dr = -H/zeta
 * (sparse.c's copy of H in a CSR SUNMatrix), solved by linsol.c: CHOLMOD
 * where I + (gamma/zeta) H is positive definite, else KLU.
 * zerot_relax_to steps in CV_ONE_STEP mode until max_i |f_i| <= threshold,
 * restarting from the last accepted state after a failed step and from the
 * current one after a stall; shellbd_zerot_integrate integrates to a time.
 *
 * Read top-down: the callbacks, configure (once, at alloc), solve. */
#include <math.h>
#include <string.h>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>

#include "zerot_private.h"

/* relax: CVODE steps between two stall checks. */
#define STALL_WINDOW 1000

/* ---- callbacks ---------------------------------------------------------- */

/* CVODE right-hand side: dr/dt = f(r) / zeta. */
static int cv_rhs(shellbd_sunreal t, N_Vector yy, N_Vector ydot, void *data)
{
  (void) t;
  shellbd_zerot *z = data;
  const double *y = N_VGetArrayPointer(yy);
  double *out = N_VGetArrayPointer(ydot);
  int status = shellbd_forces_compute(z->net, y, z->tension, z->nl, out, NULL);
  if (status != SHELLBD_OK)
    return zerot_callback_status(z, status);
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
    return zerot_callback_status(z, status);
  int changed = zerot_pattern_update(&z->flow.analysed, z->h, NULL, 0);
  if (changed < 0 || zerot_fill_scaled(jac, z->h, -1.0 / z->p.drag) != 0)
    return zerot_callback_status(z, SHELLBD_ENOMEM);
  /* jac is z->flow.a, the matrix CVODE was given. */
  if (changed && zerot_klu_reanalyse(&z->flow, shellbd_hessian_nnz(z->h)) != 0)
    return zerot_callback_status(z, SHELLBD_ESOLVER);
  return 0;
}

/* ---- configure ---------------------------------------------------------- */

/* CVODE with BDF on z->y, the tolerances and step bounds of the parameters,
 * linsol.c's solver on z->flow.a and the Jacobian callback; the name of the
 * call that failed, or NULL. */
const char *zerot_flow_configure(shellbd_zerot *z)
{
  const shellbd_zerot_params *p = &z->p;
  z->cvode = CVodeCreate(CV_BDF, z->ctx);
  if (z->cvode == NULL)
    return "CVodeCreate";
  if (shellbd_sun_capture_cvode(z->cvode, &z->log) != 0)
    return "CVodeSetErrHandlerFn";
  if (CVodeInit(z->cvode, cv_rhs, 0.0, z->yv) != CV_SUCCESS)
    return "CVodeInit";
  if (CVodeSetUserData(z->cvode, z) != CV_SUCCESS)
    return "CVodeSetUserData";
  if (CVodeSStolerances(z->cvode, p->rtol, p->atol) != CV_SUCCESS)
    return "CVodeSStolerances";
  if (CVodeSetLinearSolver(z->cvode, z->flow_ls, z->flow.a) != CVLS_SUCCESS)
    return "CVodeSetLinearSolver";
  if (CVodeSetJacFn(z->cvode, cv_jacobian) != CVLS_SUCCESS)
    return "CVodeSetJacFn";
  if (CVodeSetMaxNumSteps(z->cvode, p->max_steps) != CV_SUCCESS)
    return "CVodeSetMaxNumSteps";
  /* CVODE's Newton iteration stops when its correction is small in the
   * WRMS norm over all 3N coordinates, which dilutes one bead's error by
   * sqrt(3N).  Near a steady state whose pair has just come into contact
   * (H jumps by k_exc there; the stored Jacobian does not know) the default
   * 0.1 let steps be accepted with the state frozen at a residual force of
   * 4e-4 f0 (N = 250, F = 29.8); 0.01 forces the iteration to converge. */
  if (CVodeSetNonlinConvCoef(z->cvode, p->nonlin_coef) != CV_SUCCESS)
    return "CVodeSetNonlinConvCoef";
  /* t + h == t is expected when the state has converged: no warnings. */
  if (CVodeSetMaxHnilWarns(z->cvode, -1) != CV_SUCCESS)
    return "CVodeSetMaxHnilWarns";
  return NULL;
}

/* ---- solve -------------------------------------------------------------- */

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
  zerot_linsol_reset(z->flow_ls);
  if (CVodeReInit(z->cvode, 0.0, z->yv) != CV_SUCCESS)
    return zerot_solver_failure(z, err, "CVodeReInit", -1);
  if (CVodeSetStopTime(z->cvode, t_stop) != CV_SUCCESS)
    return zerot_solver_failure(z, err, "CVodeSetStopTime", -1);
  return SHELLBD_OK;
}

/* CVODE from r until max |f_i| <= threshold; r updated only on success. */
int zerot_relax_to(shellbd_zerot *z, double *r, double threshold,
                   shellbd_zerot_stats *s, shellbd_error *err)
{
  memcpy(z->y, r, z->dim * sizeof *r);
  double residual = 0, energy = 0;
  int status = zerot_evaluate(z, z->y, &residual, &energy, err);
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
          return zerot_solver_failure(z, err, "CVodeReInit", -1);
        continue;
      }
      if (flag < 0) {
        cvode_stats(z, s);
        return zerot_solver_failure(z, err, "CVODE", flag);
      }
      steps++;
      if ((status = zerot_evaluate(z, z->y, &residual, &energy, err))
          != SHELLBD_OK)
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
            return zerot_solver_failure(z, err, "CVodeReInit", -1);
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
  zerot_stats_clear(s);
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  if (!zerot_positive(t_end))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: integrate: t_end must be > 0, got %g",
                             t_end);
  zerot_begin_call(z, net, tension);
  memcpy(z->y, r, z->dim * sizeof *r);
  if ((status = cvode_start(z, t_end, err)) != SHELLBD_OK)
    return status;
  double t = 0;
  int flag = CVode(z->cvode, t_end, z->yv, &t, CV_NORMAL);
  cvode_stats(z, s);
  if (flag < 0)
    return zerot_solver_failure(z, err, "CVODE", flag);
  double residual = 0, energy = 0;
  if ((status = zerot_evaluate(z, z->y, &residual, &energy, err))
      != SHELLBD_OK)
    return status;
  s->time = t;
  s->method = SHELLBD_ZEROT_CVODE;
  s->residual = residual;
  s->energy = energy;
  memcpy(r, z->y, z->dim * sizeof *r);
  return SHELLBD_OK;
}
