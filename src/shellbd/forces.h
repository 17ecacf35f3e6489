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
 * energy; with e NULL the energy is not computed (about 10 % faster).  A
 * list that leaves pairs out (shellbd_neighbours_exclude) is taken as one
 * made to merge bonds: its exclusions are made the network's bonded pairs
 * (shellbd_forces_merge_bonds, below).  Returns SHELLBD_OK, the status of
 * the neighbour update, or SHELLBD_ENOMEM if the exclusions cannot be made
 * again. */
int shellbd_forces_compute(const shellbd_network *net, const double *r,
                           double tension, shellbd_neighbours *nl, double *f,
                           shellbd_energy *e);

/* A neighbour list suited to net (cutoff = largest contact, given skin). */
shellbd_neighbours *shellbd_forces_neighbours_alloc(const shellbd_network *net,
                                                    double skin);

/* Makes shellbd_forces_compute with nl carry the repulsion of each bonded
 * pair in the bond pass, from the bond's own distance, and leave bonded
 * pairs out of the list (shellbd_neighbours_exclude), which at the paper's
 * densities takes nearly every contact out of the pair pass.  The forces
 * are those of the all-pairs sum to round-off, but not bit for bit: the two
 * terms of a bonded pair in contact are added as one.  Results stay
 * bit-identical whatever the skin and rebuild schedule.  The exclusions
 * follow the bonds: shellbd_forces_compute makes them again when the bonds
 * of the network it is given differ from those they were made from (a
 * record of the bonds' bead pairs, O(bonds) per call).  A network with two
 * bonds on one pair is computed without merging.  Only the force
 * evaluation reads such a list: the Hessian refuses one (the stability
 * estimate makes its own).  SHELLBD_ENOMEM, or SHELLBD_EINVAL for a bond beyond the
 * list's beads. */
int shellbd_forces_merge_bonds(shellbd_neighbours *nl,
                               const shellbd_network *net);

/* Largest |f_i| over beads (f0). */
double shellbd_forces_max_norm(size_t n_beads, const double *f);

#endif
