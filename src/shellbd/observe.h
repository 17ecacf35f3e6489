/* shellbd/observe.h: shape observables, as the authors' code defines them.
 * Taken over the shell beads (species 0) only:
 *   extension L      = max x - min x
 *   transverse_y, _z = max - min of y, of z
 *   pole_distance    = |r_pole_max - r_pole_min|
 *   f_n = |(1 / (pi N_s)) sum_j r_perp,j exp(i n phi_j)|,  n = 0..8 (Eq. 9),
 * with (r_perp, phi) polar coordinates in the y-z plane about the shell's
 * centre of mass; a uniform sphere of radius R has f_0 = R/4. */
#ifndef SHELLBD_OBSERVE_H
#define SHELLBD_OBSERVE_H

#include "shellbd/network.h"

#define SHELLBD_N_MODES 9

typedef struct {
  double extension;
  double pole_distance;
  double transverse_y, transverse_z;
  double f[SHELLBD_N_MODES];
} shellbd_observables;

/* Returns SHELLBD_EINVAL when the network has no shell bead. */
int shellbd_observe(const shellbd_network *net, const double *r,
                    shellbd_observables *obs);

/* f_n for n = 0 .. count - 1 (Eq. 9, the same sums as shellbd_observe's
 * f[]), into f[count]: the spectrum beyond n = 8.  SHELLBD_EINVAL when the
 * network has no shell bead. */
int shellbd_observe_modes(const shellbd_network *net, const double *r,
                          size_t count, double *f);

#endif
