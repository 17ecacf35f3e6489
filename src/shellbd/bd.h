/* shellbd/bd.h: Brownian dynamics, the integration of Eq. 2,
 *   zeta dr/dt = -grad U + eta(t),   <eta eta> = 2 zeta kT delta(t - t'),
 * by a step type (integrator.h), by default Euler-Maruyama, in textbook
 * form one step of dt:
 *   r <- r + (f(r) / zeta) dt + sqrt(2 kT dt / zeta) xi,   xi ~ N(0, 1)^3N.
 * The workspace owns the generator, the force arrays, the force evaluation
 * with its neighbour list, and the step's starting positions: it computes
 * the forces, the step type moves the beads from them;
 * shellbd_bd_step does no I/O and allocates nothing, unless the network's
 * bonds changed since the last step (its bonded pairs are then made again)
 * or the neighbour list outgrows its storage. */
#ifndef SHELLBD_BD_H
#define SHELLBD_BD_H

#include <stdint.h>
#include <gsl/gsl_rng.h>
#include "shellbd/forces.h"
#include "shellbd/integrator.h"
#include "shellbd/network.h"
#include "shellbd/status.h"

#define SHELLBD_DT_DEFAULT 5e-4
/* A step that moves a bead farther than this (a) stops the run. */
#define SHELLBD_BD_MAX_DISPLACEMENT 0.5

/* A skin of SHELLBD_SKIN_AUTO means shellbd_bd_skin_auto's choice. */
#define SHELLBD_SKIN_AUTO (-1.0)
#define SHELLBD_SKIN_AUTO_MIN 0.3
#define SHELLBD_SKIN_AUTO_MAX 1.0
#define SHELLBD_SKIN_AUTO_SIGMAS 30.0

typedef struct {
  double dt;        /* time step, tau */
  double drag;      /* zeta, f0 tau / a */
  double kT;        /* temperature sampled, f0 a (0: no noise) */
  double tension;   /* F on each pole, f0 */
} shellbd_bd_params;

typedef struct shellbd_bd shellbd_bd;

/* A workspace for net: generator rng_name (noise.h: SHELLBD_NOISE_PHILOX or
 * a GSL name; NULL: SHELLBD_NOISE_DEFAULT) for seed, neighbour list of the
 * given skin (a).  Its noise counter starts at stage SHELLBD_STAGE_PLAIN,
 * step 0.  Returns NULL and fills err on failure. */
shellbd_bd *shellbd_bd_alloc(const shellbd_network *net, const char *rng_name,
                             unsigned long seed, double skin,
                             shellbd_error *err);
/* The same with step type `type` (integrator.h; shellbd_bd_alloc uses
 * shellbd_integrator_euler_maruyama); the table must outlive the
 * workspace. */
shellbd_bd *shellbd_bd_alloc_with(const shellbd_network *net,
                                  const shellbd_integrator_type *type,
                                  const char *rng_name, unsigned long seed,
                                  double skin, shellbd_error *err);
/* Frees the workspace (its generator, forces and neighbour list, never the
 * network); NULL is a no-op. */
void shellbd_bd_free(shellbd_bd *bd);

/* The neighbour-list skin (a) for steps of dt at kT with drag zeta:
 *   skin = min(1, max(0.3, 30 sigma)),  sigma = sqrt(2 kT dt / zeta),
 * sigma the rms displacement per step and axis.  0.3 is the best skin of
 * the kT = 1e-3 runs, 1.0 that of the kT = 1 runs (docs/performance.md,
 * "Results at kT = 1"); 30 sigma puts kT = 1, dt = 5e-4 at 0.95.  The skin
 * changes the cost only, never the bits of a trajectory (the list is
 * sorted; forces.h). */
double shellbd_bd_skin_auto(double dt, double kT, double drag);

/* SHELLBD_EINVAL for dt <= 0, drag <= 0, kT < 0 or non-finite values. */
int shellbd_bd_params_check(const shellbd_bd_params *p, shellbd_error *err);

/* One step of r (3N, updated in place) by the workspace's step type.  On a non-finite
 * coordinate or a displacement above SHELLBD_BD_MAX_DISPLACEMENT it returns
 * SHELLBD_EBLOWUP naming the step and the bead, and leaves r as it was
 * before the step. */
int shellbd_bd_step(shellbd_bd *bd, const shellbd_network *net, double *r,
                    const shellbd_bd_params *p, shellbd_error *err);

/* The counter of the next step's noise (streams.h): stage and the step
 * within it; each step then adds one to step.  A counter-based generator
 * draws the Gaussians of (seed, stage, step, bead, axis), so seeking to a
 * step reproduces it wherever a run resumes; a GSL generator ignores the
 * counter (its state is the checkpoint). */
void shellbd_bd_seek(shellbd_bd *bd, uint64_t stage, uint64_t step);
/* Steps taken by this workspace; the GSL generator (for checkpoints; NULL
 * under a counter-based generator) and the generator's name. */
unsigned long long shellbd_bd_steps(const shellbd_bd *bd);
gsl_rng *shellbd_bd_rng(shellbd_bd *bd);
const char *shellbd_bd_rng_name(const shellbd_bd *bd);
/* The workspace's step type. */
const shellbd_integrator_type *shellbd_bd_integrator(const shellbd_bd *bd);
/* Forces and energy of the last step's starting point.  The step computes
 * forces only: the energy is computed on the first call after a step (one
 * more evaluation at that point), from the network the step was given,
 * which must not have changed since.  NULL before the first step, or when
 * the evaluation fails (out of memory). */
const double *shellbd_bd_forces(const shellbd_bd *bd);
const shellbd_energy *shellbd_bd_energy(shellbd_bd *bd);

#endif
