/* shellbd/integrator.h: the step type of Brownian dynamics (bd.h): how one
 * step of dt moves the beads from the forces another module computed.
 *
 * Eq. 2, zeta dr/dt = -grad U + eta(t), is integrated by a scheme chosen
 * when the workspace is allocated (shellbd_bd_alloc_with), in the manner of
 * GSL's ode-initval2 step types: a scheme is a small constant table (its
 * name, its reference, how many force evaluations a step takes and the
 * update of each), one file per scheme exporting one pointer, so that a
 * second scheme is one file (docs/examples/heun.c is one written outside
 * the library).  The scheme never computes a force: the workspace
 * evaluates f = -grad U (forces_merged.h) at the positions a stage asks
 * for, draws the step's Gaussians xi once (noise.h), and hands both to the
 * stage, which writes the positions the next stage (or the step) starts
 * from.  Stage k of a step:
 *   force[j]   f at the positions after stage j - 1 (force[0]: f(start)),
 *              j = 0..k;
 *   xi         the step's 3N standard Gaussians, the same for every stage
 *              (NULL when the noise amplitude is 0);
 *   mobility_dt = dt / zeta, noise = sqrt(2 kT dt / zeta);
 *   r          written: the stage's positions (3N, x of every bead, then
 *              y, then z).
 * The name of the scheme a run used is recorded in every sweep plan and
 * checkpoint (a resumed run must use the same one), and in output headers
 * when it is not Euler-Maruyama, the scheme of every file without it. */
#ifndef SHELLBD_INTEGRATOR_H
#define SHELLBD_INTEGRATOR_H

#include <stddef.h>

#include "shellbd/status.h"

#define SHELLBD_INTEGRATOR_MAX_STAGES 4

typedef struct {
  const char *name;       /* "euler-maruyama": in headers, plans, checkpoints */
  const char *reference;  /* where the scheme and its order come from */
  unsigned stages;        /* force evaluations per step, 1..MAX_STAGES */
  void (*stage)(unsigned k, size_t n3, const double *start,
                const double *const *force, const double *xi,
                double mobility_dt, double noise, double *r);
} shellbd_integrator_type;

/* Euler-Maruyama (the paper's and the authors' scheme; weak order 1):
 *   r(t + dt) = r(t) + f(r(t)) dt / zeta + sqrt(2 kT dt / zeta) xi. */
extern const shellbd_integrator_type *const shellbd_integrator_euler_maruyama;

#define SHELLBD_INTEGRATOR_DEFAULT "euler-maruyama"

/* The library's scheme of that name, or NULL (err: the names it has). */
const shellbd_integrator_type *shellbd_integrator_lookup(const char *name,
                                                         shellbd_error *err);

/* SHELLBD_EINVAL with a message when the table is not a usable scheme (no
 * name, no stage function, 0 or too many stages). */
int shellbd_integrator_check(const shellbd_integrator_type *type,
                             shellbd_error *err);

#endif
