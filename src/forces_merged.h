/* src/forces_merged.h (private, not installed): the BD step's force
 * evaluation, a fast path to the energy and forces of shellbd/forces.h.
 *
 * At the paper's densities (sigma = N / R^2 = 20) nearly every pair in
 * contact is a bonded pair, and the reference sum (forces.c) visits such a
 * pair twice: once in the bond pass, once in the pair pass, each time with
 * its square root, division and scatter.  Here each bond adds Eq. 1 for its
 * own pair (pair.h), from the distance it already has, to its U'(d), so
 * that one central force carries both terms; the pair pass runs over the
 * neighbour list less the bonded pairs.  The bonded pairs come from the
 * network's bond list alone (the neighbour list knows nothing of bonds).
 *
 * The energy is the same function as forces.h's; the forces equal the
 * reference's to round-off, not bit for bit (the two terms of a bonded pair
 * in contact are added as one).  The order of the sums is: f zeroed, the
 * bonds with their pairs' repulsion in bond order, the other pairs in
 * contact in (i, j) order, the load.  It depends neither on the skin nor on
 * the rebuild schedule, so BD trajectories are bit-identical whatever the
 * skin.  A network with two bonds on one pair is computed by the reference
 * path on the same list (shellbd_forces_compute), bit for bit.
 *
 * The bonded pairs follow the bonds: each evaluation computes a record of
 * the bonds' bead pairs (O(bonds)) and makes the bonded pairs again when it
 * differs from the one they were made from, since the construction and the
 * polymer relaxations add bonds while a network is in use, and nothing
 * stops a caller from editing the bond arrays. */
#ifndef SHELLBD_FORCES_MERGED_H
#define SHELLBD_FORCES_MERGED_H

#include "shellbd/forces.h"
#include "shellbd/status.h"

typedef struct shellbd_forces_merged shellbd_forces_merged;

/* A workspace for networks of net's size, with its own neighbour list of
 * the given skin (a, >= 0; shellbd_forces_neighbours_alloc) and net's
 * bonded pairs.  NULL with err set: SHELLBD_ENOMEM, or SHELLBD_EINVAL for a
 * bad skin or a bond that joins a bead to itself or to one beyond the
 * network.  shellbd_forces_merged_free(NULL) is a no-op. */
shellbd_forces_merged *shellbd_forces_merged_alloc(const shellbd_network *net,
                                                   double skin,
                                                   shellbd_error *err);
void shellbd_forces_merged_free(shellbd_forces_merged *m);

/* shellbd_forces_compute(net, r, tension, list, f, e) by the fast path:
 * f (3N, overwritten; may be NULL), e (may be NULL: no energy sums).
 * Returns SHELLBD_OK, the status of the neighbour update, SHELLBD_ENOMEM,
 * or SHELLBD_EINVAL for a network of another size or a bad bond. */
int shellbd_forces_merged_compute(shellbd_forces_merged *m,
                                  const shellbd_network *net, const double *r,
                                  double tension, double *f, shellbd_energy *e);

/* The workspace's neighbour list (every pair; for rebuild counts and
 * shellbd_neighbours_invalidate). */
shellbd_neighbours *shellbd_forces_merged_neighbours(shellbd_forces_merged *m);
/* Of the last evaluation: whether the bond pass carried the bonded pairs'
 * repulsion (0: two bonds on one pair, the reference path), and the number
 * of pairs left to the pair pass. */
int shellbd_forces_merged_merging(const shellbd_forces_merged *m);
size_t shellbd_forces_merged_pairs(const shellbd_forces_merged *m);

#endif
