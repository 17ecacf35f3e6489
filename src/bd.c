/* bd.c: the Brownian-dynamics step of Eq. 2 (shellbd/bd.h) by the
 * workspace's step type (integrator.h; Euler-Maruyama by default,
 *   r(t + dt) = r(t) + (f(r) / zeta) dt + sqrt(2 kT dt / zeta) xi),
 * xi the step's standard Gaussians (x of every bead, then y, then z) from
 * the workspace's generator (noise.h): under Philox those of (seed, stage,
 * step, bead, axis) for the workspace's counter (shellbd_bd_seek), under a
 * GSL generator its next draws of gsl_ran_gaussian_ziggurat.  r(t) is kept
 * in the workspace (start) while r is overwritten with r(t + dt); a step
 * with a non-finite coordinate or a bead moved farther than
 * SHELLBD_BD_MAX_DISPLACEMENT copies start back, so a failed step leaves r
 * as it was.  The step computes forces only; the energy at start is
 * computed when shellbd_bd_energy asks for it.  The forces are computed by
 * the fast path of forces_merged.h (bonded pairs' repulsion in the bond
 * pass): those of forces.h to round-off. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/bd.h"
#include "shellbd/integrator.h"
#include "shellbd/noise.h"
#include "forces_merged.h"
#include "shellbd/streams.h"

struct shellbd_bd {
  size_t n;
  const shellbd_integrator_type *type;
  shellbd_noise *noise;
  uint64_t stage, step; /* the counter of the next step's noise */
  shellbd_forces_merged *eval; /* the force evaluation, with its neighbour list */
  double *force;   /* 3n, at start */
  double *stage_force[SHELLBD_INTEGRATOR_MAX_STAGES]; /* [0] = force */
  double *start;   /* 3n: r at the start of the last step */
  double *xi;      /* 3n: the last step's standard Gaussians */
  /* of the last step, for its energy: the network, F, and whether energy
   * already holds the energy at start */
  const shellbd_network *net;
  double tension;
  int energy_known;
  shellbd_energy energy;
  unsigned long long steps;
};

shellbd_bd *shellbd_bd_alloc(const shellbd_network *net, const char *rng_name,
                             unsigned long seed, double skin,
                             shellbd_error *err)
{
  return shellbd_bd_alloc_with(net, shellbd_integrator_euler_maruyama,
                               rng_name, seed, skin, err);
}

shellbd_bd *shellbd_bd_alloc_with(const shellbd_network *net,
                                  const shellbd_integrator_type *type,
                                  const char *rng_name, unsigned long seed,
                                  double skin, shellbd_error *err)
{
  if (shellbd_integrator_check(type, err) != SHELLBD_OK)
    return NULL;
  if (!(skin >= 0) || !isfinite(skin)) {
    shellbd_error_set(err, SHELLBD_EINVAL, "skin: must be >= 0");
    return NULL;
  }
  shellbd_bd *bd = calloc(1, sizeof *bd);
  if (bd == NULL) {
    shellbd_error_set(err, SHELLBD_ENOMEM, "BD workspace: out of memory");
    return NULL;
  }
  bd->n = net->n_beads;
  bd->type = type;
  bd->stage = SHELLBD_STAGE_PLAIN;
  bd->noise = shellbd_noise_alloc(rng_name, seed, err);
  if (bd->noise == NULL) {
    free(bd);
    return NULL;
  }
  bd->eval = shellbd_forces_merged_alloc(net, skin, err);
  if (bd->eval == NULL) {
    shellbd_bd_free(bd);
    return NULL;
  }
  bd->force = malloc(3 * bd->n * sizeof *bd->force);
  bd->start = malloc(3 * bd->n * sizeof *bd->start);
  bd->xi = malloc(3 * bd->n * sizeof *bd->xi);
  bd->stage_force[0] = bd->force;
  int missing = bd->force == NULL || bd->start == NULL || bd->xi == NULL;
  for (unsigned k = 1; k < type->stages; k++) {
    bd->stage_force[k] = malloc(3 * bd->n * sizeof *bd->stage_force[k]);
    missing |= bd->stage_force[k] == NULL;
  }
  if (missing) {
    shellbd_bd_free(bd);
    shellbd_error_set(err, SHELLBD_ENOMEM, "BD workspace: out of memory");
    return NULL;
  }
  return bd;
}

void shellbd_bd_free(shellbd_bd *bd)
{
  if (bd == NULL)
    return;
  shellbd_noise_free(bd->noise);
  shellbd_forces_merged_free(bd->eval);
  free(bd->force);
  for (unsigned k = 1; k < SHELLBD_INTEGRATOR_MAX_STAGES; k++)
    free(bd->stage_force[k]);
  free(bd->start);
  free(bd->xi);
  free(bd);
}

double shellbd_bd_skin_auto(double dt, double kT, double drag)
{
  double sigma = kT > 0 && drag > 0 ? sqrt(2 * kT * dt / drag) : 0.0;
  double skin = SHELLBD_SKIN_AUTO_SIGMAS * sigma;
  if (!(skin >= SHELLBD_SKIN_AUTO_MIN))
    skin = SHELLBD_SKIN_AUTO_MIN;
  if (skin > SHELLBD_SKIN_AUTO_MAX)
    skin = SHELLBD_SKIN_AUTO_MAX;
  return skin;
}

int shellbd_bd_params_check(const shellbd_bd_params *p, shellbd_error *err)
{
  if (!(p->dt > 0) || !isfinite(p->dt))
    return shellbd_error_set(err, SHELLBD_EINVAL, "dt: must be > 0, got %g",
                             p->dt);
  if (!(p->drag > 0) || !isfinite(p->drag))
    return shellbd_error_set(err, SHELLBD_EINVAL, "drag: must be > 0, got %g",
                             p->drag);
  if (!(p->kT >= 0) || !isfinite(p->kT))
    return shellbd_error_set(err, SHELLBD_EINVAL, "kT: must be >= 0, got %g",
                             p->kT);
  if (!isfinite(p->tension))
    return shellbd_error_set(err, SHELLBD_EINVAL, "tension: must be finite");
  return SHELLBD_OK;
}

int shellbd_bd_step(shellbd_bd *bd, const shellbd_network *net, double *r,
                    const shellbd_bd_params *p, shellbd_error *err)
{
  size_t n = bd->n;
  double *start = bd->start;
  memcpy(start, r, 3 * n * sizeof *start);
  bd->net = net;
  bd->tension = p->tension;
  bd->energy_known = 0;
  double mobility_dt = p->dt / p->drag;
  double noise = sqrt(2 * p->kT * p->dt / p->drag);
  const double *xi = NULL;
  /* the step type's stages (integrator.h): f at start, then at each
   * stage's positions, the same Gaussians throughout (drawn once the
   * forces at start are known: a step that fails there draws none) */
  const shellbd_integrator_type *type = bd->type;
  for (unsigned k = 0; k < type->stages; k++) {
    int status = shellbd_forces_merged_compute(bd->eval, net,
                                               k == 0 ? start : r,
                                               p->tension,
                                               bd->stage_force[k], NULL);
    if (status != SHELLBD_OK) {
      if (k > 0)
        memcpy(r, start, 3 * n * sizeof *r);
      return shellbd_error_set(err, status, "step %llu: %s", bd->steps + 1,
                               status == SHELLBD_EBLOWUP
                                   ? "non-finite coordinate"
                                   : shellbd_strerror(status));
    }
    if (k == 0 && noise > 0) {
      shellbd_noise_gaussians(bd->noise, bd->stage, bd->step, n, bd->xi);
      xi = bd->xi;
    }
    type->stage(k, 3 * n, start, (const double *const *) bd->stage_force,
                xi, mobility_dt, noise, r);
  }
  const double *force = bd->force;
  const double limit2 = SHELLBD_BD_MAX_DISPLACEMENT * SHELLBD_BD_MAX_DISPLACEMENT;
  for (size_t i = 0; i < n; i++) {
    double dx = r[i] - start[i], dy = r[n + i] - start[n + i],
           dz = r[2 * n + i] - start[2 * n + i];
    double d2 = dx * dx + dy * dy + dz * dz;
    if (!(d2 <= limit2)) { /* NaN fails too */
      memcpy(r, start, 3 * n * sizeof *r);
      return shellbd_error_set(
          err, SHELLBD_EBLOWUP,
          "step %llu: bead %zu %s (|f| = %g f0, dt = %g): unstable; reduce dt or the forces",
          bd->steps + 1, i,
          isfinite(d2) ? "moved farther than 0.5 a" : "has a non-finite coordinate",
          sqrt(force[i] * force[i] + force[n + i] * force[n + i]
               + force[2 * n + i] * force[2 * n + i]),
          p->dt);
    }
  }
  bd->steps++;
  bd->step++;
  return SHELLBD_OK;
}

void shellbd_bd_seek(shellbd_bd *bd, uint64_t stage, uint64_t step)
{
  bd->stage = stage;
  bd->step = step;
}

unsigned long long shellbd_bd_steps(const shellbd_bd *bd)
{
  return bd->steps;
}

gsl_rng *shellbd_bd_rng(shellbd_bd *bd)
{
  return shellbd_noise_gsl(bd->noise);
}

const char *shellbd_bd_rng_name(const shellbd_bd *bd)
{
  return shellbd_noise_name(bd->noise);
}

const shellbd_integrator_type *shellbd_bd_integrator(const shellbd_bd *bd)
{
  return bd->type;
}

const double *shellbd_bd_forces(const shellbd_bd *bd)
{
  return bd->force;
}

const shellbd_energy *shellbd_bd_energy(shellbd_bd *bd)
{
  if (bd->net == NULL)
    return NULL;
  if (!bd->energy_known) {
    if (shellbd_forces_merged_compute(bd->eval, bd->net, bd->start,
                                      bd->tension, NULL, &bd->energy)
        != SHELLBD_OK)
      return NULL;
    bd->energy_known = 1;
  }
  return &bd->energy;
}
