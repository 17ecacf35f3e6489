/* resources.c: memory estimates and the limit they are checked against
 * (shellbd/resources.h).
 *
 * Sizes per bead and per bond, from the arrays the library allocates:
 *   network (network.h)   3 doubles of position + 1 int of species per bead;
 *                         2 size_t + 2 doubles + 2 ints per bond, and the
 *                         bond arrays grow by doubling, so up to twice that
 *                         (plus the old block during realloc: 3x at worst);
 *   neighbour list        3 doubles of reference + cell_of + cell_beads
 *   (neighbours.c)        + 2 cell_start entries (2N + 64 cells) per bead,
 *                         and 8 pairs of 2 size_t per bead to start with;
 *   BD workspace (bd.c)   forces and trial state, 3 doubles each per bead,
 *                         one neighbour list, and the fast path's bonded
 *                         pairs and copy of the list less them
 *                         (forces_merged.c);
 *   build (build.c)       the network with up to z_max/2 bonds per bead and
 *                         the relaxation's BD-like workspace.
 * The sums are rounded up to whole factors (noted) rather than tracked to
 * the byte: a limit check needs the order of magnitude. */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <unistd.h>

#include "shellbd/parse.h"
#include "shellbd/resources.h"

/* Bytes per bead and per bond of a network. */
static const double network_bead_bytes = 3 * sizeof(double) + sizeof(int);
static const double network_bond_bytes =
    3.0 * (2 * sizeof(size_t) + 2 * sizeof(double) + 2 * sizeof(int));

/* Bytes per bead of one neighbour list (pair storage at its initial 8 pairs
 * per bead; it grows when beads crowd, hence the factor 2 on the pairs),
 * and of its pair storage alone. */
#define NEIGHBOUR_PAIR_BYTES (2.0 * 8 * 2 * sizeof(size_t))
static const double neighbour_bead_bytes =
    3 * sizeof(double) + 2 * sizeof(size_t) + 2 * sizeof(size_t)
    + NEIGHBOUR_PAIR_BYTES;

/* Fixed overhead (metadata, the generator, small structures). */
static const double fixed_bytes = 1 << 20;

static double limit_from_rlimit(int resource)
{
  struct rlimit rl;
  if (getrlimit(resource, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY)
    return INFINITY;
  return (double) rl.rlim_cur;
}

double shellbd_resources_limit(const char **source)
{
  const char *from = "physical memory";
  long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGESIZE);
  double limit = pages > 0 && page_size > 0
                     ? (double) pages * (double) page_size
                     : INFINITY;
  double as = limit_from_rlimit(RLIMIT_AS);
  if (as < limit) {
    limit = as;
    from = "RLIMIT_AS";
  }
  double data = limit_from_rlimit(RLIMIT_DATA);
  if (data < limit) {
    limit = data;
    from = "RLIMIT_DATA";
  }
  const char *env = getenv("SHELLBD_MEMORY_LIMIT");
  if (env != NULL && *env != '\0') {
    double value; /* decimal only, as every number shellbd reads (parse.h) */
    if (shellbd_parse_double(env, &value) == SHELLBD_OK && value > 0
        && value < limit) {
      limit = value;
      from = "SHELLBD_MEMORY_LIMIT";
    }
  }
  if (source != NULL)
    *source = from;
  return limit;
}

double shellbd_resources_network_bytes(double n_beads, double n_bonds)
{
  return fixed_bytes + n_beads * network_bead_bytes
         + n_bonds * network_bond_bytes;
}

double shellbd_resources_run_bytes(double n_beads, double n_bonds)
{
  /* the BD step's fast path holds the bonded pairs and a copy of the list
   * less them (2 size_t per pair, at most the list's pairs) */
  double bd = n_beads * (6 * sizeof(double)) + n_beads * neighbour_bead_bytes
              + (n_beads + 1 + n_bonds) * sizeof(size_t)
              + n_beads * NEIGHBOUR_PAIR_BYTES;
  double samples_list = n_beads * neighbour_bead_bytes;
  double positions = 2 * n_beads * 3 * sizeof(double);
  return shellbd_resources_network_bytes(n_beads, n_bonds) + bd + samples_list
         + positions;
}

double shellbd_resources_build_bytes(double n_beads, double z_max)
{
  /* at most z_max bonds per bead, each counted at both ends, plus the
   * connectivity bonds (fewer than N) */
  double bonds = n_beads * (z_max / 2 + 1);
  return shellbd_resources_run_bytes(n_beads, bonds);
}

/* "1.5 GB": decimal units, three digits. */
static void human(double bytes, char *out, size_t size)
{
  static const char *const unit[] = { "bytes", "kB", "MB", "GB", "TB", "PB",
                                      "EB" };
  int k = 0;
  while (bytes >= 1000 && k < 6) {
    bytes /= 1000;
    k++;
  }
  if (k == 6 && bytes >= 1000)
    snprintf(out, size, "%.3g EB", bytes);
  else
    snprintf(out, size, "%.3g %s", bytes, unit[k]);
}

int shellbd_resources_check(double bytes, const char *what,
                            shellbd_error *err)
{
  const char *source;
  double limit = shellbd_resources_limit(&source);
  if (bytes <= limit)
    return SHELLBD_OK;
  char need[32], have[32];
  human(bytes, need, sizeof need);
  human(limit, have, sizeof have);
  return shellbd_error_set(err, SHELLBD_ENOMEM,
                           "%s: needs about %s of memory, more than the "
                           "limit of %s (%s)",
                           what, need, have, source);
}
