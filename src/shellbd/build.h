/* shellbd/build.h: shell construction (Methods, "Model and Brownian dynamics
 * simulations").
 *
 *  1. place: N beads uniformly at random on a sphere of radius 2R
 *     (gsl_ran_dir_3d);
 *  2. relax: tau_build / dt zero-temperature Euler steps (drag 1) under the
 *     soft repulsion of Eq. 1 alone, each bead projected back onto a sphere
 *     whose radius shrinks linearly from 2R to R over the first half of
 *     tau_build and stays R in the second half;
 *  3. bond: the annulus algorithm of the authors' code (docs/model.md):
 *     bead by bead in index order, spherical annuli (d_prev, d] from
 *     d = 0.75 s growing by 0.075 s, s = sqrt(4 pi R^2 / N), bonding to every
 *     bead of the annulus (in index order) not yet bonded, while both have
 *     fewer than z_max bonds, until the bead has at least z bonds;
 *  4. connect: while there is more than one component, bond the closest pair
 *     between the component of bead 0 and the rest (the fewest bonds, k - 1
 *     for k components, each as short as possible);
 *  5. poles: the extremal beads along x.
 * Rest length of every bond = the separation at bonding time. */
#ifndef SHELLBD_BUILD_H
#define SHELLBD_BUILD_H

#include <gsl/gsl_rng.h>
#include "shellbd/network.h"
#include "shellbd/status.h"

typedef struct {
  size_t beads;          /* N */
  double radius;         /* R, a */
  int z;                 /* minimum bonds per bead (6) */
  int z_max;             /* maximum bonds per bead (8) */
  double k_bond;         /* f0/a (100) */
  double k_exc;          /* f0/a (100), Eq. 1 */
  double tau_build;      /* tau_1 (100) */
  double dt;             /* Euler step of the relaxation (5e-4) */
  double annulus_start;  /* first annulus outer radius / s (0.75) */
  double annulus_step;   /* annulus width / s (0.075) */
  unsigned long seed;    /* GSL seed of the placement (1) */
  const char *rng;       /* GSL generator name (SHELLBD_RNG_DEFAULT) */
  int mixing;            /* SHELLBD_MIXING_* */
} shellbd_build_params;

/* The paper's defaults (values in the comments above). */
void shellbd_build_params_default(shellbd_build_params *p);
/* SHELLBD_EINVAL with a message naming the parameter: N < z + 1, R <= 0,
 * z < 1, z > z_max, non-positive stiffness, dt or tau, bad annulus. */
int shellbd_build_params_check(const shellbd_build_params *p,
                               shellbd_error *err);

/* Steps 1-5: a new network in *out (the caller frees it).  Records every
 * parameter in out->meta. */
int shellbd_build_shell(const shellbd_build_params *p, shellbd_network **out,
                        shellbd_error *err);

/* The steps one at a time, for teaching and tests. */
void shellbd_build_place(size_t n_beads, double radius, gsl_rng *rng,
                         double *r);
int shellbd_build_relax(shellbd_network *net, double radius, double tau,
                        double dt, shellbd_error *err);
int shellbd_build_bond(shellbd_network *net, double radius, int z, int z_max,
                       double k_bond, double annulus_start,
                       double annulus_step, shellbd_error *err);
/* Returns the number of bonds added in *added (may be NULL). */
int shellbd_build_connect(shellbd_network *net, double k_bond, size_t *added,
                          shellbd_error *err);

#endif
