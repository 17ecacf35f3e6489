/* drivers.c: the zero-temperature steady states and their continuation in
 * the tension F (shellbd/zerot.h), from the solvers of the package.
 *
 *   relax         descend (the gradient flow, flow.c, or the minimiser,
 *                 minimize.c) to force_tol; at a saddle (unstable_count:
 *                 inertia.c, spectrum.c) escape along the direction of
 *                 negative curvature and descend again.
 *   steady_state  the flow to newton_from, then Newton (newton.c), kept
 *                 when converged, stable and not higher in energy; else
 *                 relax.
 *   follow        continuation F_0 -> F_1 in sub-steps of at most
 *                 max_tension_step: the predictor r + dF dr/dF (the tangent
 *                 H_g^-1 e from the last accepted state's inertia factor),
 *                 the corrector Newton; a rejected corrector (a fold: the
 *                 snap-through) hands the sub-step to steady_state's path.
 *   k1            the steady state at F = 0 and 1 / (e.H_g^+ e)
 *                 (spectrum.c, compliance).
 *
 * Read top-down: the public drivers first, then the steps they share. */
#include <math.h>
#include <string.h>

#include "zerot_private.h"

static int settle(shellbd_zerot *z, double *state, shellbd_zerot_stats *s,
                  shellbd_error *err);
static int relax_stable(shellbd_zerot *z, double *r, shellbd_zerot_stats *s,
                        shellbd_error *err);
static int newton_accept(shellbd_zerot *z, double *trial, double e_from,
                         shellbd_zerot_stats *s);
static int descend(shellbd_zerot *z, double *r, double threshold,
                   shellbd_zerot_stats *s, shellbd_error *err);
static int unstable_count(shellbd_zerot *z, const double *r, int *negative,
                          int *have_direction, shellbd_zerot_stats *s,
                          shellbd_error *err);
static void accept_state(shellbd_zerot *z, const double *r);
static int tangent(shellbd_zerot *z);

/* ---- the drivers -------------------------------------------------------- */

int shellbd_zerot_steady_state(shellbd_zerot *z, const shellbd_network *net,
                               double *r, double tension,
                               shellbd_zerot_stats *stats, shellbd_error *err)
{
  shellbd_zerot_stats local;
  shellbd_zerot_stats *s = stats != NULL ? stats : &local;
  zerot_stats_clear(s);
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  zerot_begin_call(z, net, tension);
  memcpy(z->start, r, z->dim * sizeof *r);
  if ((status = settle(z, z->start, s, err)) != SHELLBD_OK)
    return status;
  memcpy(r, z->start, z->dim * sizeof *r);
  return SHELLBD_OK;
}

int shellbd_zerot_relax(shellbd_zerot *z, const shellbd_network *net,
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
  memcpy(z->start, r, z->dim * sizeof *r);
  status = relax_stable(z, z->start, s, err);
  if (status == SHELLBD_OK)
    memcpy(r, z->start, z->dim * sizeof *r);
  return status;
}

int shellbd_zerot_follow(shellbd_zerot *z, const shellbd_network *net,
                         double *r, double tension_from, double tension_to,
                         shellbd_zerot_stats *stats, shellbd_error *err)
{
  shellbd_zerot_stats local;
  shellbd_zerot_stats *s = stats != NULL ? stats : &local;
  zerot_stats_clear(s);
  int status = zerot_check_size(z, net, err);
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
  /* The inertia factor serves the first predictor only when r is the
   * state it was computed for. */
  if (!(z->accepted_factored && z->accepted_tension == tension_from
        && memcmp(z->accepted, r, z->dim * sizeof *r) == 0))
    z->accepted_factored = 0;
  int any_descent = 0;  /* any sub-step settled by the descent */
  for (long k = 1; k <= steps; k++) {
    /* F_k by multiplication, not accumulation: the last is tension_to. */
    double f_k = k == steps ? tension_to
                            : tension_from + span * (double) k / (double) steps;
    zerot_begin_call(z, net, f_k);
    double residual = 0, e_from = 0;
    if ((status = zerot_evaluate(z, state, &residual, &e_from, err))
        != SHELLBD_OK)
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
        z->trial[e] += (f_k - f_prev) * z->pin_x[e];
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
    zerot_stats_clear(&cs);
    status = settle(z, state, &cs, err);
    zerot_stats_add(s, &cs);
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
  int status = zerot_check_size(z, net, err);
  if (status != SHELLBD_OK)
    return status;
  /* z->saved is touched neither by steady_state nor by compliance. */
  double *state = z->saved;
  memcpy(state, r, z->dim * sizeof *r);
  if ((status = shellbd_zerot_steady_state(z, net, state, 0.0, stats, err)))
    return status;
  shellbd_zerot_align(net, state);
  zerot_begin_call(z, net, 0.0);
  double c = 0;
  if ((status = zerot_compliance(z, state, &c, NULL, NULL, err))
      != SHELLBD_OK)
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

/* ---- steady states: settle, relax_stable, newton_accept ----------------- */

/* From any state: the flow until max |f| <= newton_from, Newton polish,
 * else the flow on to force_tol; or the minimiser to force_tol (its own
 * Newton polish).  state is updated only on success. */
static int settle(shellbd_zerot *z, double *state, shellbd_zerot_stats *s,
                  shellbd_error *err)
{
  if (z->p.descent == SHELLBD_ZEROT_DESCENT_MINIMIZE)
    return relax_stable(z, state, s, err);
  double threshold = fmax(z->p.newton_from, z->p.force_tol);
  int status = zerot_relax_to(z, state, threshold, s, err);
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

/* Descends to force_tol; an unstable end (stalled at a saddle) is
 * left along the unstable eigenvector, displaced by `escape` at most per
 * bead, and the flow resumed, at most four times. */
static int relax_stable(shellbd_zerot *z, double *r, shellbd_zerot_stats *s,
                        shellbd_error *err)
{
  int status = descend(z, r, z->p.force_tol, s, err);
  for (int escape = 0; status == SHELLBD_OK; escape++) {
    int negative = -1, have_direction = 0;
    if ((status = unstable_count(z, r, &negative, &have_direction, s, err))
        != SHELLBD_OK)
      break;
    s->unstable = negative;
    if (negative == 0 || escape == 4) {
      accept_state(z, r);
      break;
    }
    if (!have_direction) {
      double lambda = 0;
      long it = 0;
      status = zerot_lambda_min(z, r, shellbd_hessian_symmetries(z->tension),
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

/* Newton from `trial` as the continuation of a state of energy e_from at
 * this tension: accepted when converged, stable, and not higher in energy
 * (a gradient flow from the start can only go down).  On acceptance trial
 * holds the equilibrium and s its residual, energy and inertia. */
static int newton_accept(shellbd_zerot *z, double *trial, double e_from,
                         shellbd_zerot_stats *s)
{
  shellbd_error ignored = { 0 };
  shellbd_zerot_stats ns;
  zerot_stats_clear(&ns);
  int status = zerot_newton(z, trial, &ns, &ignored);
  zerot_stats_add(s, &ns);
  /* Energies are sums of O(N) terms of size up to |U|: 1e-10 relative
   * covers their round-off. */
  if (status != SHELLBD_OK
      || ns.energy > e_from + 1e-10 * fmax(1.0, fabs(e_from)))
    return 0;
  int negative = -1, have_direction = 0;
  if (unstable_count(z, trial, &negative, &have_direction, s, &ignored)
          != SHELLBD_OK
      || negative != 0)
    return 0;
  s->method = SHELLBD_ZEROT_KINSOL;
  s->residual = ns.residual;
  s->energy = ns.energy;
  s->unstable = 0;
  accept_state(z, trial);
  return 1;
}

/* The descent of p.descent from r until max |f_i| <= threshold. */
static int descend(shellbd_zerot *z, double *r, double threshold,
                   shellbd_zerot_stats *s, shellbd_error *err)
{
  return z->p.descent == SHELLBD_ZEROT_DESCENT_MINIMIZE
             ? zerot_minimize_to(z, r, threshold, s, err)
             : zerot_relax_to(z, r, threshold, s, err);
}

/* ---- stability, the accepted state, the tangent ------------------------- */

/* The number of negative eigenvalues at the equilibrium r into *negative:
 * the inertia, or Lanczos when the inertia is undetermined (then 1 for
 * lambda_min < 0), or the diagonal-pivot LDL^T of H_free + floppy_shift I
 * when Lanczos does not converge; *have_direction = 1 when z->vec then
 * holds its direction of negative curvature at r (relax_stable computes
 * lambda_min's eigenvector otherwise).  On return the inertia factor holds
 * H at r (zerot_factor_pinned at shift 0). */
static int unstable_count(shellbd_zerot *z, const double *r, int *negative,
                          int *have_direction, shellbd_zerot_stats *s,
                          shellbd_error *err)
{
  *have_direction = 0;
  int status = zerot_inertia(z, r, negative, err);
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
  if ((status = zerot_factor_pinned(z, z->p.floppy_shift, &shifted, err))
      != SHELLBD_OK)
    return status;
  /* The inertia factor holds H again, as accept_state() records (the
   * continuation's tangent). */
  if ((status = zerot_factor_pinned(z, 0.0, &again, err)) != SHELLBD_OK)
    return status;
  if (shifted == 0) {
    *negative = 0;
    return SHELLBD_OK;
  }
  /* lambda_min decides. */
  double lambda = 0;
  long it = 0;
  status = zerot_lambda_min(z, r, shellbd_hessian_symmetries(z->tension),
                            &lambda, &it, err);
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
   * the same gauge (zerot_select_gauge is a function of r). */
  zerot_select_gauge(z, r, shellbd_hessian_symmetries(z->tension));
  int below = -1;
  shellbd_error ldlt_err = { 0 };
  int ldlt =
      zerot_diagonal_ldlt(z, z->p.floppy_shift, &below, z->vec, &ldlt_err);
  if (ldlt != SHELLBD_OK) {
    *err = ldlt_err;
    return ldlt;
  }
  if (below < 0)
    return status; /* Lanczos's error stands */
  s->ldlt_decisions++;
  *negative = below;
  *have_direction = below > 0;
  return SHELLBD_OK;
}

/* Records r (at the current tension) as the accepted state, whose
 * inertia factor (H at r, unstable_count) the first predictor of a
 * continuation from r may reuse. */
static void accept_state(shellbd_zerot *z, const double *r)
{
  memcpy(z->accepted, r, z->dim * sizeof *r);
  z->accepted_tension = z->tension;
  z->accepted_factored = 1;
}

/* The tangent dr/dF = H_g^-1 e at the last accepted state, from its
 * inertia factorisation (H on the free coordinates; differentiating the
 * balance grad V(r(F)) = F e gives H dr/dF = e) into z->pin_x; 0 on
 * success, -1 when that factor is not the accepted state's or fails. */
static int tangent(shellbd_zerot *z)
{
  if (!z->accepted_factored)
    return -1;
  memset(z->pin_b, 0, z->dim * sizeof *z->pin_b);
  if (!z->pinned[z->net->pole_max])
    z->pin_b[z->net->pole_max] += 1.0;
  if (!z->pinned[z->net->pole_min])
    z->pin_b[z->net->pole_min] -= 1.0;
  if (zerot_pinned_solve(z) != 0)
    return -1;
  for (size_t k = 0; k < z->dim; k++)
    if (!isfinite(z->pin_x[k]))
      return -1;
  return 0;
}
