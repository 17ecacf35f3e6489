/* forces.c: energy and forces of the shell model (shellbd/forces.h).
 *
 *   bonds      U = k (d - l)^2 / 2      (PULL bonds: only where d > l)
 *   repulsion  U = k_ij (d - c_ij)^2 / 2 for d < c_ij, all pairs   (Eq. 1)
 *   load       U = -F (x_pole_max - x_pole_min)
 * For a pair at separation d along u = (r_i - r_j)/d with U(d), the force on
 * i is -U'(d) u and on j is +U'(d) u (Newton's third law): each bond and
 * each neighbour pair is visited once.
 *
 * Order of the sums (what makes results bit-identical): f is zeroed, then
 * every bond adds its terms in bond order, then every pair in contact in
 * (i, j) order, then the load.  The neighbour list is sorted by (i, j), and
 * the all-pairs reference visits i < j in the same order, so the two add the
 * same non-zero terms in the same order and agree bit for bit, whatever the
 * list's skin and rebuild schedule.  In the list the partners of bead i are
 * consecutive, so the force on i is summed in registers over them and
 * stored once: the same additions in the same order as updating f[i] pair
 * by pair.
 *
 * A list made to merge bonds (shellbd_forces_merge_bonds; the BD step's)
 * leaves bonded pairs out, and each bond adds its pair's repulsion to its
 * own term: at sigma = 20 nearly every contact is a bonded pair, and this
 * spares the pair pass a second square root, division and scatter for it.
 * The order is then: bonds (with their pairs' repulsion) in bond order,
 * the other pairs in contact in (i, j) order, the load.  It still does not
 * depend on the skin or the rebuild schedule, but it differs from the
 * all-pairs sum at round-off. */
#include <math.h>
#include <string.h>

#include "shellbd/forces.h"

/* The two passes below take a flag with_energy that is a constant at each
 * call site; inlined there, the copy without it has no energy sum.  GCC
 * and clang inline a function of two call sites only when told to. */
#if defined(__GNUC__)
#define KERNEL static inline __attribute__((always_inline))
#else
#define KERNEL static inline
#endif

/* Positions or forces in the layout of network.h: x, y, z blocks of n. */
typedef struct {
  double *x, *y, *z;
} coords;

typedef struct {
  const double *x, *y, *z;
} const_coords;

static const_coords split_const(const double *v, size_t n)
{
  return (const_coords) { v, v + n, v + 2 * n };
}

static coords split(double *v, size_t n)
{
  return (coords) { v, v + n, v + 2 * n };
}

/* The factor s of a central force: the force on i is s (r_i - r_j), on j
 * -s (r_i - r_j), for U'(d) = slope at distance d > 0. */
static inline double central_factor(double slope, double d)
{
  return -(slope / d);
}

/* Adds s (dx, dy, dz) to bead i and subtracts it from bead j. */
static inline void add_central(coords f, size_t i, size_t j, double s,
                               double dx, double dy, double dz)
{
  f.x[i] += s * dx;
  f.y[i] += s * dy;
  f.z[i] += s * dz;
  f.x[j] -= s * dx;
  f.y[j] -= s * dy;
  f.z[j] -= s * dz;
}

typedef struct {
  double k[SHELLBD_MAX_SPECIES][SHELLBD_MAX_SPECIES];
  double contact[SHELLBD_MAX_SPECIES][SHELLBD_MAX_SPECIES];
} pair_table;

static void fill_pair_table(const shellbd_network *net, pair_table *t)
{
  for (size_t a = 0; a < net->n_species; a++)
    for (size_t b = 0; b < net->n_species; b++)
      shellbd_network_pair(net, (int) a, (int) b, &t->k[a][b],
                           &t->contact[a][b]);
}

/* Harmonic bonds (PULL: only stretched); f may be NULL.  With merged, also
 * Eq. 1 for each bond's pair when in contact, from the bond's own distance:
 * the neighbour list then excludes bonded pairs (shellbd_forces_merge_bonds),
 * so each pair's repulsion is still counted once, and one central force
 * carries both terms.  Adds the energies to *bond_energy and
 * *repulsion_energy when with_energy. */
KERNEL void bond_terms(const shellbd_network *net, const pair_table *t,
                       const double *r, double *f, const int with_energy,
                       const int merged, double *bond_energy,
                       double *repulsion_energy)
{
  const size_t n = net->n_beads, n_bonds = net->n_bonds;
  const size_t *bond_i = net->bond_i, *bond_j = net->bond_j;
  const double *rest = net->rest_length, *stiffness = net->stiffness;
  const int *kind = net->bond_kind, *species = net->species;
  const const_coords p = split_const(r, n);
  double bond = 0, repulsion = 0;
  for (size_t b = 0; b < n_bonds; b++) {
    size_t i = bond_i[b], j = bond_j[b];
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    double d2 = dx * dx + dy * dy + dz * dz;
    double d = sqrt(d2);
    double stretch = d - rest[b];
    double slope = 0; /* U'(d) */
    int acts = 0;
    if (!(kind[b] == SHELLBD_BOND_PULL && stretch <= 0)) {
      double k = stiffness[b];
      slope = k * stretch;
      acts = 1;
      if (with_energy)
        bond += 0.5 * k * stretch * stretch;
    }
    if (merged) {
      int si = species[i], sj = species[j];
      double c = t->contact[si][sj];
      if (d2 < c * c) { /* the test of the pair pass */
        double k = t->k[si][sj], overlap = d - c;
        slope += k * overlap;
        acts = 1;
        if (with_energy)
          repulsion += 0.5 * k * overlap * overlap;
      }
    }
    if (f != NULL && acts && d > 0) /* coincident beads: no direction */
      add_central(split(f, n), i, j, central_factor(slope, d), dx, dy, dz);
  }
  *bond_energy += bond;
  *repulsion_energy += repulsion;
}

/* Eq. 1 for one pair at squared distance d2 < c^2: its energy, and the
 * central factor in *s (0 for coincident beads: no direction, no force). */
static inline double repulsion_term(double k, double c, double d2, double *s)
{
  double d = sqrt(d2);
  double overlap = d - c; /* < 0 */
  *s = d > 0 ? central_factor(k * overlap, d) : 0;
  return 0.5 * k * overlap * overlap;
}

/* Eq. 1 for the pair (i, j) as a term of the all-pairs sum; f may be NULL.
 * Returns its energy. */
static inline double repulsion_pair(const shellbd_network *net,
                                    const pair_table *t, const double *r,
                                    size_t i, size_t j, double *f)
{
  size_t n = net->n_beads;
  const const_coords p = split_const(r, n);
  int si = net->species[i], sj = net->species[j];
  double c = t->contact[si][sj];
  double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
  double d2 = dx * dx + dy * dy + dz * dz;
  if (d2 >= c * c)
    return 0;
  double s;
  double energy = repulsion_term(t->k[si][sj], c, d2, &s);
  if (f != NULL && s != 0)
    add_central(split(f, n), i, j, s, dx, dy, dz);
  return energy;
}

/* Eq. 1 over the neighbour list, bead by bead: for bead i, the run of its
 * partners j > i (the force on i is summed over the run in registers).  f
 * may be NULL.  Returns the energy (0 without with_energy, as bond_terms). */
KERNEL double repulsion_list(const shellbd_network *net, const pair_table *t,
                             const double *r, const shellbd_neighbours *nl,
                             double *f, const int with_energy)
{
  const size_t n = net->n_beads, count = shellbd_neighbours_count(nl);
  const size_t *first = shellbd_neighbours_first(nl);
  const size_t *second = shellbd_neighbours_second(nl);
  const int *species = net->species;
  const const_coords p = split_const(r, n);
  coords force = { NULL, NULL, NULL };
  if (f != NULL)
    force = split(f, n);
  double energy = 0;
  for (size_t k = 0; k < count;) {
    const size_t i = first[k];
    const int si = species[i];
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    double fxi = 0, fyi = 0, fzi = 0;
    if (f != NULL) {
      fxi = force.x[i];
      fyi = force.y[i];
      fzi = force.z[i];
    }
    for (; k < count && first[k] == i; k++) {
      const size_t j = second[k];
      const int sj = species[j];
      const double c = t->contact[si][sj];
      double dx = xi - p.x[j], dy = yi - p.y[j], dz = zi - p.z[j];
      double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= c * c)
        continue;
      double s;
      double u = repulsion_term(t->k[si][sj], c, d2, &s);
      if (with_energy)
        energy += u;
      if (f != NULL && s != 0) {
        fxi += s * dx;
        fyi += s * dy;
        fzi += s * dz;
        force.x[j] -= s * dx;
        force.y[j] -= s * dy;
        force.z[j] -= s * dz;
      }
    }
    if (f != NULL) {
      force.x[i] = fxi;
      force.y[i] = fyi;
      force.z[i] = fzi;
    }
  }
  return energy;
}

static double repulsion_terms(const shellbd_network *net,
                              const pair_table *table, const double *r,
                              shellbd_neighbours *nl, double *f,
                              int with_energy)
{
  if (nl != NULL)
    return with_energy ? repulsion_list(net, table, r, nl, f, 1)
                       : repulsion_list(net, table, r, nl, f, 0);
  double energy = 0;
  for (size_t i = 0; i < net->n_beads; i++)
    for (size_t j = i + 1; j < net->n_beads; j++)
      energy += repulsion_pair(net, table, r, i, j, f);
  return energy;
}

/* What the list's exclusions were made from: the bead pairs of the bonds,
 * in order.  A change of one bond's beads always changes it (the weights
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

/* Makes a merging list's exclusions the bonded pairs of net again if the
 * bonds changed; *merged: whether the bond pass carries the repulsion of
 * bonded pairs, which needs each pair to have one bond (with repeats, the
 * list excludes nothing and the pair pass does it all). */
static int sync_exclusions(const shellbd_network *net, shellbd_neighbours *nl,
                           int *merged)
{
  unsigned long long stamp = bond_stamp(net);
  if (stamp != shellbd_neighbours_exclusion_stamp(nl)) {
    size_t distinct;
    int status = shellbd_neighbours_exclude(nl, net->n_bonds, net->bond_i,
                                            net->bond_j, stamp, &distinct);
    if (status == SHELLBD_OK && distinct != net->n_bonds)
      status = shellbd_neighbours_exclude(nl, 0, NULL, NULL, stamp, NULL);
    if (status != SHELLBD_OK)
      return status;
  }
  *merged = shellbd_neighbours_excluded(nl) == net->n_bonds;
  return SHELLBD_OK;
}

int shellbd_forces_merge_bonds(shellbd_neighbours *nl,
                               const shellbd_network *net)
{
  if (!shellbd_neighbours_excluding(nl)) {
    /* excluding, under a stamp the bonds do not have: the sync below makes
     * the exclusions */
    int status =
        shellbd_neighbours_exclude(nl, 0, NULL, NULL, ~bond_stamp(net), NULL);
    if (status != SHELLBD_OK)
      return status;
  }
  int merged;
  return sync_exclusions(net, nl, &merged);
}

int shellbd_forces_compute(const shellbd_network *net, const double *r,
                           double tension, shellbd_neighbours *nl, double *f,
                           shellbd_energy *e)
{
  size_t n = net->n_beads;
  int merged = 0;
  if (nl != NULL) {
    int status = SHELLBD_OK;
    if (shellbd_neighbours_excluding(nl))
      status = sync_exclusions(net, nl, &merged);
    if (status == SHELLBD_OK)
      status = shellbd_neighbours_update(nl, r);
    if (status != SHELLBD_OK)
      return status;
  }
  if (f != NULL)
    memset(f, 0, 3 * n * sizeof *f);
  pair_table table;
  fill_pair_table(net, &table);
  /* the copies of the bond pass for each case, so that its loop tests
   * neither flag */
  double bond = 0, repulsion = 0;
  if (e != NULL) {
    if (merged)
      bond_terms(net, &table, r, f, 1, 1, &bond, &repulsion);
    else
      bond_terms(net, &table, r, f, 1, 0, &bond, &repulsion);
  } else {
    if (merged)
      bond_terms(net, &table, r, f, 0, 1, &bond, &repulsion);
    else
      bond_terms(net, &table, r, f, 0, 0, &bond, &repulsion);
  }
  repulsion += repulsion_terms(net, &table, r, nl, f, e != NULL);
  double load = -tension * (r[net->pole_max] - r[net->pole_min]);
  if (f != NULL) {
    f[net->pole_max] += tension;
    f[net->pole_min] -= tension;
  }
  if (e != NULL) {
    e->bond = bond;
    e->repulsion = repulsion;
    e->load = load;
    e->total = bond + repulsion + load;
  }
  return SHELLBD_OK;
}

shellbd_neighbours *shellbd_forces_neighbours_alloc(const shellbd_network *net,
                                                    double skin)
{
  double cutoff = shellbd_network_max_contact(net);
  if (!(cutoff > 0))
    cutoff = 1.0; /* no repulsion at all: any positive cutoff is correct */
  return shellbd_neighbours_alloc(net->n_beads, cutoff, skin);
}

double shellbd_forces_max_norm(size_t n_beads, const double *f)
{
  double largest2 = 0;
  for (size_t i = 0; i < n_beads; i++) {
    double f2 = f[i] * f[i] + f[n_beads + i] * f[n_beads + i]
                + f[2 * n_beads + i] * f[2 * n_beads + i];
    if (f2 > largest2)
      largest2 = f2;
  }
  return sqrt(largest2);
}
