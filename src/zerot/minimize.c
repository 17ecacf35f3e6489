/* minimize.c: damped Newton (Levenberg-Marquardt) on the energy U.
 *
 * The descent for networks the gradient flow crosses slowly (floppy modes:
 * the nucleus polymer; docs/zerot.md, "minimize"): steps
 * (H_free + mu I) p = f_free on the free coordinates of the gauge,
 * factorised by the inertia factor (inertia.c: CHOLMOD, else KLU, which
 * also says whether H + mu I is positive definite), with Nocedal &
 * Wright's ratio test (Algorithm 4.1) on the fall of U. */
#include <math.h>
#include <string.h>

#include "zerot_private.h"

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
int zerot_minimize_to(shellbd_zerot *z, double *r, double threshold,
                      shellbd_zerot_stats *s, shellbd_error *err)
{
  size_t dim = z->dim, n = z->n;
  double *x = z->y, *force = z->min_force, *next = z->min_next;
  double *step = z->pin_x, *rhs = z->pin_b;
  memcpy(x, r, dim * sizeof *r);
  if (z->tension > 0)
    shellbd_zerot_align(z->net, x);
  double residual = 0, energy = 0;
  int status = zerot_evaluate(z, x, &residual, &energy, err);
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
      zerot_select_gauge(z, x, shellbd_hessian_symmetries(z->tension));
      fresh = 1;
    }
    int negative = -1;
    if ((status = zerot_factor_pinned(z, mu, &negative, err)) != SHELLBD_OK)
      break;
    s->min_factorisations++;
    if (negative != 0) {
      mu *= 4;
      continue;
    }
    for (size_t k = 0; k < dim; k++)
      rhs[k] = z->pinned[k] ? 0.0 : force[k];
    if (zerot_pinned_solve(z) != 0) {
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
    if ((status = zerot_evaluate(z, next, &next_residual, &next_energy, err))
        != SHELLBD_OK)
      break;
    double pred = 0.5 * (zerot_dot(dim, force, step)
                         + mu * zerot_dot(dim, step, step));
    double fall = energy - next_energy;
    if (pred <= ENERGY_ROUNDOFF * fmax(1.0, fabs(energy)))
      fall = 0.5 * (zerot_dot(dim, force, step) + zerot_dot(dim, z->f, step));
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
  /* The inertia factor holds the last step's matrix. */
  z->accepted_factored = 0;
  if (status != SHELLBD_OK)
    return status;
  s->method = SHELLBD_ZEROT_MINIMIZE;
  s->residual = residual;
  s->energy = energy;
  memcpy(r, x, dim * sizeof *r);
  return SHELLBD_OK;
}
