/* forces.c: energy and forces of the shell model (shellbd/forces.h).
 *
 *   bonds      U = k (d - l)^2 / 2      (PULL bonds: only where d > l)
 *   repulsion  U = k_ij (d - c_ij)^2 / 2 for d < c_ij, all pairs   (Eq. 1,
 *              evaluated by the kernel of pair.h)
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
 * The BD step takes a fast path with the same energy (forces_merged.c):
 * the repulsion of each bonded pair added in the bond pass, and the pair
 * pass of shellbd_forces_finish over the list less the bonded pairs. */
#include <math.h>
#include <string.h>

#include "forces_internal.h"

#define KERNEL SHELLBD_FORCES_KERNEL

/* Harmonic bonds (PULL: only stretched); f may be NULL.  Adds the energy
 * to *bond_energy when with_energy. */
KERNEL void bond_terms(const shellbd_network *net, const double *r, double *f,
                       const int with_energy, double *bond_energy)
{
  const size_t n = net->n_beads, n_bonds = net->n_bonds;
  const size_t *bond_i = net->bond_i, *bond_j = net->bond_j;
  const double *rest = net->rest_length, *stiffness = net->stiffness;
  const int *kind = net->bond_kind;
  const shellbd_const_coords p = shellbd_split_const(r, n);
  double bond = 0;
  for (size_t b = 0; b < n_bonds; b++) {
    size_t i = bond_i[b], j = bond_j[b];
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    double d2 = dx * dx + dy * dy + dz * dz;
    double d = sqrt(d2);
    double stretch = d - rest[b];
    if (kind[b] == SHELLBD_BOND_PULL && stretch <= 0)
      continue;
    double k = stiffness[b];
    if (with_energy)
      bond += 0.5 * k * stretch * stretch;
    if (f != NULL && d > 0) /* coincident beads: no direction */
      shellbd_add_central(shellbd_split(f, n), i, j,
                          shellbd_central_factor(k * stretch, d), dx, dy, dz);
  }
  *bond_energy += bond;
}

/* Eq. 1 for one pair in contact at squared distance d2: its energy, and
 * the central factor in *s (0 for coincident beads: no direction, no
 * force). */
static inline double repulsion_term(double k, double c, double d2, double *s)
{
  double d = sqrt(d2);
  *s = d > 0 ? shellbd_central_factor(shellbd_pair_slope(k, c, d), d) : 0;
  return shellbd_pair_energy(k, c, d);
}

/* Eq. 1 for the pair (i, j) as a term of the all-pairs sum; f may be NULL.
 * Returns its energy. */
static inline double repulsion_pair(const shellbd_network *net,
                                    const shellbd_pair_table *t,
                                    const double *r, size_t i, size_t j,
                                    double *f)
{
  size_t n = net->n_beads;
  const shellbd_const_coords p = shellbd_split_const(r, n);
  int si = net->species[i], sj = net->species[j];
  double c = t->contact[si][sj];
  double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
  double d2 = dx * dx + dy * dy + dz * dz;
  if (!shellbd_pair_in_contact(d2, c))
    return 0;
  double s;
  double energy = repulsion_term(t->k[si][sj], c, d2, &s);
  if (f != NULL && s != 0)
    shellbd_add_central(shellbd_split(f, n), i, j, s, dx, dy, dz);
  return energy;
}

/* Eq. 1 over a sorted pair list, bead by bead: for bead i, the run of its
 * partners j > i (the force on i is summed over the run in registers).  f
 * may be NULL.  Returns the energy (0 without with_energy, as bond_terms). */
KERNEL double repulsion_list(const shellbd_network *net,
                             const shellbd_pair_table *t, const double *r,
                             size_t count, const size_t *first,
                             const size_t *second, double *f,
                             const int with_energy)
{
  const size_t n = net->n_beads;
  const int *species = net->species;
  const shellbd_const_coords p = shellbd_split_const(r, n);
  shellbd_coords force = { NULL, NULL, NULL };
  if (f != NULL)
    force = shellbd_split(f, n);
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
      if (!shellbd_pair_in_contact(d2, c))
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

/* The load's forces added to f (may be NULL), and e (may be NULL) from the
 * three sums. */
static void finish_load(const shellbd_network *net, const double *r,
                        double tension, double bond, double repulsion,
                        double *f, shellbd_energy *e)
{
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
}

void shellbd_forces_finish(const shellbd_network *net,
                           const shellbd_pair_table *t, const double *r,
                           double tension, size_t count, const size_t *first,
                           const size_t *second, double bond,
                           double repulsion, double *f, shellbd_energy *e)
{
  repulsion += e != NULL
                   ? repulsion_list(net, t, r, count, first, second, f, 1)
                   : repulsion_list(net, t, r, count, first, second, f, 0);
  finish_load(net, r, tension, bond, repulsion, f, e);
}

int shellbd_forces_compute(const shellbd_network *net, const double *r,
                           double tension, shellbd_neighbours *nl, double *f,
                           shellbd_energy *e)
{
  size_t n = net->n_beads;
  if (nl != NULL) {
    int status = shellbd_neighbours_update(nl, r);
    if (status != SHELLBD_OK)
      return status;
  }
  if (f != NULL)
    memset(f, 0, 3 * n * sizeof *f);
  shellbd_pair_table table;
  shellbd_pair_table_fill(net, &table);
  /* the copies of the bond pass with and without the energy, so that its
   * loop tests no flag */
  double bond = 0, repulsion = 0;
  if (e != NULL)
    bond_terms(net, r, f, 1, &bond);
  else
    bond_terms(net, r, f, 0, &bond);
  if (nl != NULL) {
    shellbd_forces_finish(net, &table, r, tension,
                          shellbd_neighbours_count(nl),
                          shellbd_neighbours_first(nl),
                          shellbd_neighbours_second(nl), bond, repulsion, f,
                          e);
    return SHELLBD_OK;
  }
  double pairs = 0; /* the O(N^2) reference: every pair i < j */
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++)
      pairs += repulsion_pair(net, &table, r, i, j, f);
  repulsion += pairs;
  finish_load(net, r, tension, bond, repulsion, f, e);
  return SHELLBD_OK;
}

shellbd_neighbours *shellbd_forces_neighbours_alloc(const shellbd_network *net,
                                                    double skin,
                                                    shellbd_error *err)
{
  double cutoff = shellbd_network_max_contact(net);
  if (!(cutoff > 0))
    cutoff = 1.0; /* no repulsion at all: any positive cutoff is correct */
  return shellbd_neighbours_alloc(net->n_beads, cutoff, skin, err);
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
