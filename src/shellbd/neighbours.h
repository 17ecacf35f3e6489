/* shellbd/neighbours.h: cell-list neighbour pairs, O(N).
 *
 * Beads are binned into cubic cells of side >= cutoff + skin over their
 * bounding box; the pair list holds every pair (i < j) closer than
 * cutoff + skin.
 * With skin > 0 the list is kept until some bead has moved more than skin/2
 * since the last build (then no pair can have come closer than cutoff
 * unseen: each of the two beads moved at most skin/2), which is the
 * standard Verlet-list criterion; with skin = 0 it is rebuilt on every
 * update.
 *
 * The list is kept sorted by (first, second), so a force sum over it adds the
 * same non-zero terms in the same order whenever the list was rebuilt: the
 * result is bit-identical whatever the rebuild schedule (a resumed run equals
 * an uninterrupted one). */
#ifndef SHELLBD_NEIGHBOURS_H
#define SHELLBD_NEIGHBOURS_H

#include <stddef.h>
#include "shellbd/status.h"

typedef struct shellbd_neighbours shellbd_neighbours;

/* cutoff, skin in a (cutoff > 0, skin >= 0).  NULL with err set (status.h:
 * the _alloc convention) on no beads, a bad cutoff or skin, or out of
 * memory. */
shellbd_neighbours *shellbd_neighbours_alloc(size_t n_beads, double cutoff,
                                             double skin, shellbd_error *err);
/* NULL is a no-op. */
void shellbd_neighbours_free(shellbd_neighbours *nl);

/* Makes the pair list valid for positions r (layout of network.h): rebuilds
 * it when required.  Returns SHELLBD_ENOMEM when the pair list cannot grow,
 * SHELLBD_EBLOWUP for a non-finite coordinate. */
int shellbd_neighbours_update(shellbd_neighbours *nl, const double *r);
/* Forces a rebuild on the next update (after positions were replaced). */
void shellbd_neighbours_invalidate(shellbd_neighbours *nl);

/* The current pair list: pairs (first[k], second[k]), k < count, bead
 * indices; the arrays are owned by nl and valid until its next update. */
size_t shellbd_neighbours_count(const shellbd_neighbours *nl);
const size_t *shellbd_neighbours_first(const shellbd_neighbours *nl);
const size_t *shellbd_neighbours_second(const shellbd_neighbours *nl);
/* The cutoff and skin the list was allocated with (a). */
double shellbd_neighbours_cutoff(const shellbd_neighbours *nl);
double shellbd_neighbours_skin(const shellbd_neighbours *nl);
/* Number of rebuilds since allocation (for benchmarks and tests). */
size_t shellbd_neighbours_rebuilds(const shellbd_neighbours *nl);

#endif
