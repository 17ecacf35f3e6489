/* forces_merged.c: the BD step's fast path to the forces of forces.h, the
 * repulsion of bonded pairs carried by the bond pass (forces_merged.h).
 *
 * Bonded pairs: for each bead i its bonded partners j > i, sorted and
 * unique (compressed rows, made from the bond list by a counting sort over
 * the lower index).  Pair pass: the neighbour list less the bonded pairs,
 * filtered by a merge of two sorted runs per bead whenever the list was
 * rebuilt or the bonded pairs were made again, and kept in the workspace;
 * on it shellbd_forces_finish (forces.c) runs the reference's list pass and
 * the load, so that only the bond pass below is this file's own. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "forces_internal.h"
#include "forces_merged.h"

#define KERNEL SHELLBD_FORCES_KERNEL

struct shellbd_forces_merged {
  size_t n;
  shellbd_neighbours *nl;  /* every pair within cutoff + skin */
  /* the bonded pairs, as made from the bonds recorded by stamp */
  unsigned long long stamp;
  int merging;             /* each bonded pair has exactly one bond */
  size_t *bonded_start;    /* n + 1: bead i's partners at [start[i], start[i+1]) */
  size_t *bonded_j;        /* bonded_capacity: partners j > i, sorted */
  size_t bonded_capacity;
  /* the list less the bonded pairs, valid while filtered_rebuilds is the
   * list's rebuild count and filtered is set */
  int filtered;
  size_t filtered_rebuilds;
  size_t count, capacity;
  size_t *first, *second;  /* capacity */
};

/* What the bonded pairs were made from: the bead pairs of the bonds, in
 * order.  A change of one bond's beads always changes it (the weights
 * 2b + 1 are odd, so invertible mod 2^64), as does any append. */
static unsigned long long bond_stamp(const shellbd_network *net)
{
  const unsigned long long n = net->n_beads;
  unsigned long long stamp = net->n_bonds * 0x9e3779b97f4a7c15ULL + n;
  for (size_t b = 0; b < net->n_bonds; b++)
    stamp += (net->bond_i[b] * n + net->bond_j[b])
             * (2 * (unsigned long long) b + 1);
  return stamp;
}

static int compare_index(const void *a, const void *b)
{
  size_t x = *(const size_t *) a, y = *(const size_t *) b;
  return (x > y) - (x < y);
}

/* Makes the bonded pairs of net's bonds; on error the workspace is as it
 * was. */
static int make_bonded(shellbd_forces_merged *m, const shellbd_network *net,
                       unsigned long long stamp)
{
  const size_t n = m->n, n_bonds = net->n_bonds;
  for (size_t b = 0; b < n_bonds; b++)
    if (net->bond_i[b] >= n || net->bond_j[b] >= n
        || net->bond_i[b] == net->bond_j[b])
      return SHELLBD_EINVAL;
  if (n_bonds > m->bonded_capacity) {
    size_t *grown = realloc(m->bonded_j, n_bonds * sizeof *grown);
    if (grown == NULL)
      return SHELLBD_ENOMEM;
    m->bonded_j = grown;
    m->bonded_capacity = n_bonds;
  }
  /* counting sort by the lower index; start[i + 1] counts bead i's pairs,
   * then start[i] is where its partners go */
  size_t *start = m->bonded_start, *partner = m->bonded_j;
  memset(start, 0, (n + 1) * sizeof *start);
  for (size_t b = 0; b < n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    start[(i < j ? i : j) + 1]++;
  }
  for (size_t i = 0; i < n; i++)
    start[i + 1] += start[i];
  for (size_t b = 0; b < n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    partner[start[i < j ? i : j]++] = i < j ? j : i;
  }
  for (size_t i = n; i > 0; i--)
    start[i] = start[i - 1];
  start[0] = 0;
  /* sort each bead's partners and drop repeats, compacting in place */
  size_t kept = 0;
  for (size_t i = 0; i < n; i++) {
    size_t begin = start[i], end = start[i + 1];
    if (end - begin > 1) /* also keeps a NULL partner list out of qsort */
      qsort(partner + begin, end - begin, sizeof *partner, compare_index);
    start[i] = kept;
    for (size_t u = begin; u < end; u++)
      if (u == begin || partner[u] != partner[u - 1])
        partner[kept++] = partner[u];
  }
  start[n] = kept;
  m->merging = kept == n_bonds;
  m->stamp = stamp;
  m->filtered = 0;
  return SHELLBD_OK;
}

/* Doubles the storage of the filtered list (at least 64 pairs). */
static int grow(shellbd_forces_merged *m)
{
  size_t capacity = m->capacity > 0 ? 2 * m->capacity : 64;
  size_t *a = realloc(m->first, capacity * sizeof *a);
  if (a == NULL)
    return SHELLBD_ENOMEM;
  m->first = a;
  size_t *b = realloc(m->second, capacity * sizeof *b);
  if (b == NULL)
    return SHELLBD_ENOMEM;
  m->second = b;
  m->capacity = capacity;
  return SHELLBD_OK;
}

/* The list less the bonded pairs, in the list's (i, j) order; its storage
 * grows with the pairs kept (at sigma = 20, few: nearly every listed pair
 * is bonded). */
static int filter(shellbd_forces_merged *m)
{
  const shellbd_neighbours *nl = m->nl;
  const size_t count = shellbd_neighbours_count(nl);
  const size_t *first = shellbd_neighbours_first(nl);
  const size_t *second = shellbd_neighbours_second(nl);
  const size_t *start = m->bonded_start, *bonded = m->bonded_j;
  m->filtered = 0; /* until this filter completes */
  size_t kept = 0, e = 0, e_end = 0, bead = SIZE_MAX;
  for (size_t k = 0; k < count; k++) {
    const size_t i = first[k], j = second[k];
    if (i != bead) { /* the start of bead i's run */
      bead = i;
      e = start[i];
      e_end = start[i + 1];
    }
    while (e < e_end && bonded[e] < j)
      e++;
    if (e < e_end && bonded[e] == j)
      continue;
    if (kept == m->capacity && grow(m) != SHELLBD_OK)
      return SHELLBD_ENOMEM;
    m->first[kept] = i;
    m->second[kept] = j;
    kept++;
  }
  m->count = kept;
  m->filtered = 1;
  m->filtered_rebuilds = shellbd_neighbours_rebuilds(nl);
  return SHELLBD_OK;
}

shellbd_forces_merged *shellbd_forces_merged_alloc(const shellbd_network *net,
                                                   double skin,
                                                   shellbd_error *err)
{
  if (!(skin >= 0) || !isfinite(skin)) {
    shellbd_error_set(err, SHELLBD_EINVAL, "skin: must be >= 0");
    return NULL;
  }
  shellbd_forces_merged *m = calloc(1, sizeof *m);
  if (m == NULL) {
    shellbd_error_set(err, SHELLBD_ENOMEM, "forces: out of memory");
    return NULL;
  }
  m->n = net->n_beads;
  m->nl = shellbd_forces_neighbours_alloc(net, skin, err);
  if (m->nl == NULL) {
    shellbd_forces_merged_free(m);
    shellbd_error_prefix(err, "forces");
    return NULL;
  }
  m->bonded_start = malloc((m->n + 1) * sizeof *m->bonded_start);
  if (m->bonded_start == NULL) {
    shellbd_forces_merged_free(m);
    shellbd_error_set(err, SHELLBD_ENOMEM, "forces: out of memory");
    return NULL;
  }
  int status = make_bonded(m, net, bond_stamp(net));
  if (status != SHELLBD_OK) {
    shellbd_forces_merged_free(m);
    shellbd_error_set(err, status, "forces: bonded pairs: %s",
                      status == SHELLBD_EINVAL
                          ? "a bond joins a bead to itself or to one beyond "
                            "the network"
                          : shellbd_strerror(status));
    return NULL;
  }
  return m;
}

void shellbd_forces_merged_free(shellbd_forces_merged *m)
{
  if (m == NULL)
    return;
  shellbd_neighbours_free(m->nl);
  free(m->bonded_start);
  free(m->bonded_j);
  free(m->first);
  free(m->second);
  free(m);
}

/* Harmonic bonds (PULL: only stretched) as in forces.c, and Eq. 1 for each
 * bond's pair when in contact, from the bond's own distance: one central
 * force carries both terms (f may be NULL).  Adds the energies to
 * *bond_energy and *repulsion_energy when with_energy. */
KERNEL void bond_terms_merged(const shellbd_network *net,
                              const shellbd_pair_table *t, const double *r,
                              double *f, const int with_energy,
                              double *bond_energy, double *repulsion_energy)
{
  const size_t n = net->n_beads, n_bonds = net->n_bonds;
  const size_t *bond_i = net->bond_i, *bond_j = net->bond_j;
  const double *rest = net->rest_length, *stiffness = net->stiffness;
  const int *kind = net->bond_kind, *species = net->species;
  const shellbd_const_coords p = shellbd_split_const(r, n);
  double bond = 0, repulsion = 0;
  for (size_t b = 0; b < n_bonds; b++) {
    size_t i = bond_i[b], j = bond_j[b];
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    double d2 = dx * dx + dy * dy + dz * dz;
    double d = sqrt(d2);
    double stretch = d - rest[b];
    double slope = 0; /* U'(d) of both terms */
    int acts = 0;
    if (!(kind[b] == SHELLBD_BOND_PULL && stretch <= 0)) {
      double k = stiffness[b];
      slope = k * stretch;
      acts = 1;
      if (with_energy)
        bond += 0.5 * k * stretch * stretch;
    }
    int si = species[i], sj = species[j];
    double c = t->contact[si][sj];
    if (shellbd_pair_in_contact(d2, c)) {
      double k = t->k[si][sj];
      slope += shellbd_pair_slope(k, c, d);
      acts = 1;
      if (with_energy)
        repulsion += shellbd_pair_energy(k, c, d);
    }
    if (f != NULL && acts && d > 0) /* coincident beads: no direction */
      shellbd_add_central(shellbd_split(f, n), i, j,
                          shellbd_central_factor(slope, d), dx, dy, dz);
  }
  *bond_energy += bond;
  *repulsion_energy += repulsion;
}

int shellbd_forces_merged_compute(shellbd_forces_merged *m,
                                  const shellbd_network *net, const double *r,
                                  double tension, double *f, shellbd_energy *e)
{
  if (net->n_beads != m->n)
    return SHELLBD_EINVAL;
  unsigned long long stamp = bond_stamp(net);
  if (stamp != m->stamp) {
    int status = make_bonded(m, net, stamp);
    if (status != SHELLBD_OK)
      return status;
  }
  if (!m->merging)
    return shellbd_forces_compute(net, r, tension, m->nl, f, e);
  int status = shellbd_neighbours_update(m->nl, r);
  if (status != SHELLBD_OK)
    return status;
  if (!m->filtered
      || m->filtered_rebuilds != shellbd_neighbours_rebuilds(m->nl)) {
    status = filter(m);
    if (status != SHELLBD_OK)
      return status;
  }
  if (f != NULL)
    memset(f, 0, 3 * m->n * sizeof *f);
  shellbd_pair_table table;
  shellbd_pair_table_fill(net, &table);
  /* the copies of the bond pass with and without the energy, so that its
   * loop tests no flag */
  double bond = 0, repulsion = 0;
  if (e != NULL)
    bond_terms_merged(net, &table, r, f, 1, &bond, &repulsion);
  else
    bond_terms_merged(net, &table, r, f, 0, &bond, &repulsion);
  shellbd_forces_finish(net, &table, r, tension, m->count, m->first,
                        m->second, bond, repulsion, f, e);
  return SHELLBD_OK;
}

shellbd_neighbours *shellbd_forces_merged_neighbours(shellbd_forces_merged *m)
{
  return m->nl;
}

int shellbd_forces_merged_merging(const shellbd_forces_merged *m)
{
  return m->merging;
}

size_t shellbd_forces_merged_pairs(const shellbd_forces_merged *m)
{
  return m->merging ? m->count : shellbd_neighbours_count(m->nl);
}
