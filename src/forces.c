/* forces.c: energy and forces of the shell model (shellbd/forces.h).
 *
 *   bonds      U = k (d - l)^2 / 2      (PULL bonds: only where d > l)
 *   repulsion  U = k_ij (d - c_ij)^2 / 2 for d < c_ij, all pairs   (Eq. 1)
 *   load       U = -F (x_pole_max - x_pole_min)
 * For a pair at separation d along u = (r_i - r_j)/d with U(d), the force on
 * i is -U'(d) u and on j is +U'(d) u (Newton's third law): each bond and
 * each neighbour pair is visited once. */
#include <math.h>
#include <string.h>

#include "shellbd/forces.h"

/* Adds the central force of U'(d) = slope at separation (dx, dy, dz)/d. */
static inline void add_central(double *f, size_t n, size_t i, size_t j,
                               double slope_over_d, double dx, double dy,
                               double dz)
{
  double fx = -slope_over_d * dx, fy = -slope_over_d * dy,
         fz = -slope_over_d * dz;
  f[i] += fx;
  f[n + i] += fy;
  f[2 * n + i] += fz;
  f[j] -= fx;
  f[n + j] -= fy;
  f[2 * n + j] -= fz;
}

static double bond_terms(const shellbd_network *net, const double *r, double *f)
{
  size_t n = net->n_beads;
  const double *x = r, *y = r + n, *z = r + 2 * n;
  double energy = 0;
  for (size_t b = 0; b < net->n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    double d = sqrt(dx * dx + dy * dy + dz * dz);
    double stretch = d - net->rest_length[b];
    if (net->bond_kind[b] == SHELLBD_BOND_PULL && stretch <= 0)
      continue;
    double k = net->stiffness[b];
    energy += 0.5 * k * stretch * stretch;
    if (f != NULL && d > 0) /* coincident beads: no direction, no force */
      add_central(f, n, i, j, k * stretch / d, dx, dy, dz);
  }
  return energy;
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

/* Eq. 1 for one pair; returns its energy. */
static inline double repulsion_pair(const shellbd_network *net,
                                    const pair_table *t, const double *r,
                                    size_t i, size_t j, double *f)
{
  size_t n = net->n_beads;
  int si = net->species[i], sj = net->species[j];
  double c = t->contact[si][sj];
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
         dz = r[2 * n + i] - r[2 * n + j];
  double d2 = dx * dx + dy * dy + dz * dz;
  if (d2 >= c * c)
    return 0;
  double d = sqrt(d2);
  double k = t->k[si][sj];
  double overlap = d - c; /* < 0 */
  if (f != NULL && d > 0) /* coincident beads: no direction, no force */
    add_central(f, n, i, j, k * overlap / d, dx, dy, dz);
  return 0.5 * k * overlap * overlap;
}

static double repulsion_terms(const shellbd_network *net, const double *r,
                              shellbd_neighbours *nl, double *f)
{
  pair_table table;
  fill_pair_table(net, &table);
  double energy = 0;
  if (nl == NULL) {
    for (size_t i = 0; i < net->n_beads; i++)
      for (size_t j = i + 1; j < net->n_beads; j++)
        energy += repulsion_pair(net, &table, r, i, j, f);
    return energy;
  }
  size_t count = shellbd_neighbours_count(nl);
  const size_t *first = shellbd_neighbours_first(nl);
  const size_t *second = shellbd_neighbours_second(nl);
  for (size_t k = 0; k < count; k++)
    energy += repulsion_pair(net, &table, r, first[k], second[k], f);
  return energy;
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
  double bond = bond_terms(net, r, f);
  double repulsion = repulsion_terms(net, r, nl, f);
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
