/* shellbd/resources.h: memory estimates, checked before large allocations.
 *
 * A computation whose estimated memory exceeds the limit is refused before
 * anything is allocated, with the estimate in the message, instead of
 * failing half-way or being killed by the kernel's out-of-memory killer
 * (which leaves no message and, on a shared node, may kill someone else's
 * job).  The limit is the smallest of
 *   - the physical memory, sysconf(_SC_PHYS_PAGES) * sysconf(_SC_PAGESIZE);
 *   - RLIMIT_AS and RLIMIT_DATA when set (`ulimit -v`, `ulimit -d`);
 *   - the environment variable SHELLBD_MEMORY_LIMIT (bytes) when set to a
 *     positive integer: a batch job's share of a node, which neither of
 *     the others shows.
 * Estimates are doubles, in bytes, so that no product of counts can
 * overflow; they count the arrays the library allocates (per-bead and
 * per-bond sizes are derived in resources.c from the structures) and are
 * meant to within a factor of about 2, which is what a refusal needs. */
#ifndef SHELLBD_RESOURCES_H
#define SHELLBD_RESOURCES_H

#include "shellbd/status.h"

/* The limit in bytes, and where it comes from ("physical memory",
 * "RLIMIT_AS", "RLIMIT_DATA", "SHELLBD_MEMORY_LIMIT"); source may be NULL. */
double shellbd_resources_limit(const char **source);

/* A network of n_beads beads and n_bonds bonds (network.h). */
double shellbd_resources_network_bytes(double n_beads, double n_bonds);

/* One Brownian-dynamics run of such a network (cli `run`, one task of a
 * sweep): the network, a BD workspace (bd.h: forces, trial state and a
 * neighbour list), a second neighbour list (the samples' energies) and
 * two copies of the positions. */
double shellbd_resources_run_bytes(double n_beads, double n_bonds);

/* Building a shell of n_beads beads with at most z_max bonds per bead
 * (build.h): the network and the workspace of its relaxation. */
double shellbd_resources_build_bytes(double n_beads, double z_max);

/* SHELLBD_OK when bytes <= shellbd_resources_limit(), else SHELLBD_ENOMEM
 * with "<what>: needs about <bytes> of memory, more than the limit of
 * <limit> (<source>)".  what names the request ("beads = 1e12"). */
int shellbd_resources_check(double bytes, const char *what,
                            shellbd_error *err);

#endif
