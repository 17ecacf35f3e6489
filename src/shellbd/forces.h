/* shellbd/forces.h: energy and forces of the shell model, one source of truth.
 *
 *   U = sum_bonds k_b (d - l_b)^2 / 2           (harmonic; pull-only: d > l_b)
 *     + sum_{all pairs i<j, d < c_ij} k_ij (d - c_ij)^2 / 2        (Eq. 1)
 *     - F (x_pole_max - x_pole_min)                   (constant pole tension)
 *   f = -grad U.
 * The repulsion acts between ALL pairs, bonded ones included (Methods).  A
 * pair exactly at contact contributes nothing (the one-sided limit).  Two
 * beads at the same point exert no force on each other (no direction), but
 * their energy terms are counted. */
#ifndef SHELLBD_FORCES_H
#define SHELLBD_FORCES_H

#include "shellbd/network.h"
#include "shellbd/neighbours.h"

typedef struct {
  double bond;       /* f0 a */
  double repulsion;  /* f0 a */
  double load;       /* -F (x_max - x_min), f0 a */
  double total;
} shellbd_energy;

/* Forces f (3N, overwritten) and energy e (may be NULL) at positions r under
 * pole tension F.  nl: a neighbour list with cutoff >= the network's largest
 * contact distance, updated here; NULL selects the O(N^2) all-pairs sum (the
 * reference the cell list is tested against).  f may be NULL to get only the
 * energy; with e NULL the energy is not computed (about 10 % faster).
 * Returns SHELLBD_OK or the status of the neighbour update.  (The BD step
 * computes the same energy by a fast path, src/forces_merged.h.) */
int shellbd_forces_compute(const shellbd_network *net, const double *r,
                           double tension, shellbd_neighbours *nl, double *f,
                           shellbd_energy *e);

/* A neighbour list suited to net (cutoff = largest contact, given skin);
 * NULL with err set as shellbd_neighbours_alloc. */
shellbd_neighbours *shellbd_forces_neighbours_alloc(const shellbd_network *net,
                                                    double skin,
                                                    shellbd_error *err);

/* Largest |f_i| over beads (f0). */
double shellbd_forces_max_norm(size_t n_beads, const double *f);

#endif
