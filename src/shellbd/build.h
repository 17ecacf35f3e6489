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
 * Rest length of every bond = the separation at bonding time.
 *
 * The authors' code builds differently in four points, each a parameter
 * here (shellbd_preset_build sets them for the authors-code preset; the
 * defaults are the paper's reading, docs/model.md "Presets"):
 *  - drag: the relaxation moves a bead by (f / drag) dt; the code's
 *    mobility is its D = kT, i.e. drag = 1/kT (paper: 1);
 *  - recentre_every: every that many relaxation steps the code checks its
 *    simulation box against the shell's extents, and when the box is
 *    resized it moves the shell's centre of mass (of the positions before
 *    that step's projection) to the projection centre (0: never);
 *  - post_bond_steps: after connecting, that many Euler steps at drag with
 *    every force (no load, no noise), then a re-centre (0: none);
 *  - pole_rule: SHELLBD_POLES_BOX takes the beads nearest to (-L/2, 0, 0)
 *    and (L/2, 0, 0), L the box side along x (centred frame), instead of
 *    the extremal beads; load_fraction > 0 asks for floor(N frac) loaded
 *    beads per pole, which must be 1 (shellbd loads one bead per pole). */
#ifndef SHELLBD_BUILD_H
#define SHELLBD_BUILD_H

#include <gsl/gsl_rng.h>
#include "shellbd/meta.h"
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
  /* the authors' code's construction (above); defaults: the paper's */
  double drag;                    /* zeta of relaxation, post-bond steps (1) */
  unsigned long recentre_every;   /* steps between box checks (0: never) */
  unsigned long post_bond_steps;  /* (0) */
  int pole_rule;                  /* SHELLBD_POLES_* (EXTREMAL) */
  double load_fraction;           /* 0: one bead per pole */
} shellbd_build_params;

enum { SHELLBD_POLES_EXTREMAL = 0, SHELLBD_POLES_BOX = 1 };

/* The authors' code's box (run_resize_box.cpp): a side along x and one
 * along y and z, 4.05 R each at the start; resize_box's rule, given the
 * shell's extents, grows or shrinks them and says whether they changed. */
typedef struct {
  double lx, ly;
} shellbd_build_box;
void shellbd_build_box_init(shellbd_build_box *box, double radius);
int shellbd_build_box_resize(shellbd_build_box *box, double radius,
                             double width_x, double width_y, double width_z);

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
/* The relaxation at a drag, with the authors' box checks every
 * recentre_every steps (0: none; box may then be NULL) counted from the
 * first step, as the code's loop index 0, 25000, ...  With drag 1 and no
 * checks it is shellbd_build_relax, bit for bit. */
int shellbd_build_relax_at(shellbd_network *net, double radius, double tau,
                           double dt, double drag,
                           unsigned long recentre_every,
                           shellbd_build_box *box, shellbd_error *err);
/* shellbd_build_relax_at with only beads 0 .. confined - 1 projected onto
 * the shrinking sphere (confined <= N); the others move freely.  Step 5 of
 * the nucleus (polymer.h), whose shell beads come first; confined = N is
 * shellbd_build_relax_at, bit for bit. */
int shellbd_build_relax_confined(shellbd_network *net, size_t confined,
                                 double radius, double tau, double dt,
                                 double drag, unsigned long recentre_every,
                                 shellbd_build_box *box, shellbd_error *err);
/* steps Euler steps of every force at drag (zero tension, no noise), then
 * the shell's centre of mass moved to the origin (with the code's shift
 * back into box when a bead falls outside it; box may be NULL). */
int shellbd_build_settle(shellbd_network *net, unsigned long steps,
                         double dt, double drag,
                         const shellbd_build_box *box, shellbd_error *err);
/* The construction's record in m: library, model (the network's kind,
 * "shell" or "nucleus"), the build.* parameters of p, radius, seed, rng,
 * in that order.  SHELLBD_OK or SHELLBD_ENOMEM. */
int shellbd_build_record(shellbd_meta *m, const shellbd_build_params *p,
                         const char *model);
/* The poles of the box rule: the shell beads nearest to (-lx/2, 0, 0) and
 * (lx/2, 0, 0). */
void shellbd_build_box_poles(const shellbd_network *net,
                             const shellbd_build_box *box, size_t *pole_min,
                             size_t *pole_max);
int shellbd_build_bond(shellbd_network *net, double radius, int z, int z_max,
                       double k_bond, double annulus_start,
                       double annulus_step, shellbd_error *err);
/* Returns the number of bonds added in *added (may be NULL). */
int shellbd_build_connect(shellbd_network *net, double k_bond, size_t *added,
                          shellbd_error *err);

#endif
