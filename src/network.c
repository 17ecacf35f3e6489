/* network.c: the bead-spring network in memory (shellbd/network.h). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/network.h"
#include "pair.h"

shellbd_network *shellbd_network_alloc(size_t n_beads)
{
  if (n_beads == 0 || n_beads > SIZE_MAX / (3 * sizeof(double)))
    return NULL;
  shellbd_network *net = calloc(1, sizeof *net);
  if (net == NULL)
    return NULL;
  net->n_beads = n_beads;
  net->r = calloc(3 * n_beads, sizeof *net->r);
  net->species = calloc(n_beads, sizeof *net->species);
  net->meta = shellbd_meta_alloc();
  if (net->r == NULL || net->species == NULL || net->meta == NULL) {
    shellbd_network_free(net);
    return NULL;
  }
  net->n_species = 1;
  strcpy(net->species_table[0].name, "shell");
  net->species_table[0].diameter = 1.0;
  net->species_table[0].k_exc = 100.0;
  net->mixing = SHELLBD_MIXING_CODE;
  return net;
}

void shellbd_network_free(shellbd_network *net)
{
  if (net == NULL)
    return;
  free(net->r);
  free(net->species);
  free(net->bond_i);
  free(net->bond_j);
  free(net->rest_length);
  free(net->stiffness);
  free(net->bond_kind);
  free(net->bond_origin);
  shellbd_meta_free(net->meta);
  free(net);
}

static int reserve_bonds(shellbd_network *net, size_t capacity)
{
  if (capacity <= net->bond_capacity)
    return SHELLBD_OK;
  size_t *bi = realloc(net->bond_i, capacity * sizeof *bi);
  if (bi == NULL)
    return SHELLBD_ENOMEM;
  net->bond_i = bi;
  size_t *bj = realloc(net->bond_j, capacity * sizeof *bj);
  if (bj == NULL)
    return SHELLBD_ENOMEM;
  net->bond_j = bj;
  double *rest = realloc(net->rest_length, capacity * sizeof *rest);
  if (rest == NULL)
    return SHELLBD_ENOMEM;
  net->rest_length = rest;
  double *k = realloc(net->stiffness, capacity * sizeof *k);
  if (k == NULL)
    return SHELLBD_ENOMEM;
  net->stiffness = k;
  int *kind = realloc(net->bond_kind, capacity * sizeof *kind);
  if (kind == NULL)
    return SHELLBD_ENOMEM;
  net->bond_kind = kind;
  int *origin = realloc(net->bond_origin, capacity * sizeof *origin);
  if (origin == NULL)
    return SHELLBD_ENOMEM;
  net->bond_origin = origin;
  net->bond_capacity = capacity;
  return SHELLBD_OK;
}

shellbd_network *shellbd_network_clone(const shellbd_network *net)
{
  shellbd_network *copy = shellbd_network_alloc(net->n_beads);
  if (copy == NULL)
    return NULL;
  size_t n = net->n_beads;
  memcpy(copy->r, net->r, 3 * n * sizeof *net->r);
  memcpy(copy->species, net->species, n * sizeof *net->species);
  if (net->n_bonds > 0 && reserve_bonds(copy, net->n_bonds) != SHELLBD_OK) {
    shellbd_network_free(copy);
    return NULL;
  }
  size_t m = net->n_bonds;
  if (m > 0) {
    memcpy(copy->bond_i, net->bond_i, m * sizeof *net->bond_i);
    memcpy(copy->bond_j, net->bond_j, m * sizeof *net->bond_j);
    memcpy(copy->rest_length, net->rest_length, m * sizeof(double));
    memcpy(copy->stiffness, net->stiffness, m * sizeof(double));
    memcpy(copy->bond_kind, net->bond_kind, m * sizeof(int));
    memcpy(copy->bond_origin, net->bond_origin, m * sizeof(int));
  }
  copy->n_bonds = m;
  copy->n_species = net->n_species;
  memcpy(copy->species_table, net->species_table, sizeof net->species_table);
  copy->mixing = net->mixing;
  copy->pole_min = net->pole_min;
  copy->pole_max = net->pole_max;
  shellbd_meta_free(copy->meta);
  copy->meta = shellbd_meta_clone(net->meta);
  if (copy->meta == NULL) {
    shellbd_network_free(copy);
    return NULL;
  }
  return copy;
}

int shellbd_network_add_bond(shellbd_network *net, size_t i, size_t j,
                             double rest_length, double stiffness, int kind,
                             int origin)
{
  if (i == j || i >= net->n_beads || j >= net->n_beads
      || !isfinite(rest_length) || rest_length < 0 || !isfinite(stiffness)
      || stiffness < 0 || (kind != SHELLBD_BOND_HARMONIC
                           && kind != SHELLBD_BOND_PULL)
      || origin < SHELLBD_ORIGIN_SHELL || origin > SHELLBD_ORIGIN_TETHER)
    return SHELLBD_EINVAL;
  if (net->n_bonds == net->bond_capacity) {
    size_t capacity = net->bond_capacity ? 2 * net->bond_capacity : 64;
    int status = reserve_bonds(net, capacity);
    if (status != SHELLBD_OK)
      return status;
  }
  size_t b = net->n_bonds++;
  net->bond_i[b] = i;
  net->bond_j[b] = j;
  net->rest_length[b] = rest_length;
  net->stiffness[b] = stiffness;
  net->bond_kind[b] = kind;
  net->bond_origin[b] = origin;
  return SHELLBD_OK;
}

void shellbd_network_degrees(const shellbd_network *net, unsigned origin_mask,
                             size_t *degree)
{
  memset(degree, 0, net->n_beads * sizeof *degree);
  for (size_t b = 0; b < net->n_bonds; b++) {
    if (origin_mask & (1u << net->bond_origin[b])) {
      degree[net->bond_i[b]]++;
      degree[net->bond_j[b]]++;
    }
  }
}

static size_t find_root(size_t *parent, size_t i)
{
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

size_t shellbd_network_components(const shellbd_network *net,
                                  size_t *component)
{
  size_t n = net->n_beads;
  size_t *parent = malloc(n * sizeof *parent);
  size_t *label = malloc(n * sizeof *label);
  if (parent == NULL || label == NULL) {
    free(parent);
    free(label);
    return 0;
  }
  for (size_t i = 0; i < n; i++)
    parent[i] = i;
  for (size_t b = 0; b < net->n_bonds; b++) {
    size_t ri = find_root(parent, net->bond_i[b]);
    size_t rj = find_root(parent, net->bond_j[b]);
    if (ri != rj) {
      if (ri < rj)
        parent[rj] = ri;
      else
        parent[ri] = rj;
    }
  }
  size_t count = 0;
  for (size_t i = 0; i < n; i++)
    label[i] = SIZE_MAX;
  for (size_t i = 0; i < n; i++) {
    size_t root = find_root(parent, i);
    if (label[root] == SIZE_MAX)
      label[root] = count++;
    if (component != NULL)
      component[i] = label[root];
  }
  free(parent);
  free(label);
  return count;
}

/* The enums' names, indexed by value (network.h). */
static const char *const kind_names[] = { "harmonic", "pull" };
static const char *const origin_names[] = { "shell", "connect", "chain",
                                            "crosslink", "tether" };
static const char *const mixing_names[] = { "code", "paper" };
#define COUNT(names) ((int) (sizeof names / sizeof names[0]))

static const char *name_of(const char *const *names, int count, int value)
{
  return value >= 0 && value < count ? names[value] : NULL;
}

static int value_of(const char *const *names, int count, const char *word)
{
  for (int k = 0; k < count; k++)
    if (strcmp(names[k], word) == 0)
      return k;
  return -1;
}

const char *shellbd_network_kind_name(int kind)
{
  return name_of(kind_names, COUNT(kind_names), kind);
}

const char *shellbd_network_origin_name(int origin)
{
  return name_of(origin_names, COUNT(origin_names), origin);
}

const char *shellbd_network_mixing_name(int mixing)
{
  return name_of(mixing_names, COUNT(mixing_names), mixing);
}

int shellbd_network_kind_value(const char *name)
{
  return value_of(kind_names, COUNT(kind_names), name);
}

int shellbd_network_origin_value(const char *name)
{
  return value_of(origin_names, COUNT(origin_names), name);
}

int shellbd_network_mixing_value(const char *name)
{
  return value_of(mixing_names, COUNT(mixing_names), name);
}

void shellbd_network_pair(const shellbd_network *net, int si, int sj,
                          double *k_exc, double *contact)
{
  shellbd_pair_coefficients(net, si, sj, k_exc, contact); /* pair.h */
}

double shellbd_network_max_contact(const shellbd_network *net)
{
  int present[SHELLBD_MAX_SPECIES] = { 0 };
  for (size_t i = 0; i < net->n_beads; i++)
    present[net->species[i]] = 1;
  double largest = 0;
  for (size_t a = 0; a < net->n_species; a++)
    for (size_t b = a; b < net->n_species; b++) {
      if (!present[a] || !present[b])
        continue;
      double k, c;
      shellbd_network_pair(net, (int) a, (int) b, &k, &c);
      if (k > 0 && c > largest)
        largest = c;
    }
  return largest;
}

void shellbd_network_find_poles(const shellbd_network *net, const double *r,
                                size_t *pole_min, size_t *pole_max)
{
  size_t lo = SIZE_MAX, hi = SIZE_MAX;
  for (size_t i = 0; i < net->n_beads; i++) {
    if (net->species[i] != SHELLBD_SPECIES_SHELL)
      continue;
    if (lo == SIZE_MAX || r[i] < r[lo])
      lo = i;
    if (hi == SIZE_MAX || r[i] > r[hi])
      hi = i;
  }
  *pole_min = lo == SIZE_MAX ? 0 : lo;
  *pole_max = hi == SIZE_MAX ? 0 : hi;
}

typedef struct {
  size_t lo, hi, index;
  int origin;
} bond_key;

static int compare_bond_keys(const void *a, const void *b)
{
  const bond_key *x = a, *y = b;
  if (x->lo != y->lo)
    return x->lo < y->lo ? -1 : 1;
  if (x->hi != y->hi)
    return x->hi < y->hi ? -1 : 1;
  if (x->origin != y->origin)
    return x->origin < y->origin ? -1 : 1;
  return x->index < y->index ? -1 : x->index > y->index;
}

int shellbd_network_duplicate_bond(const shellbd_network *net, size_t *earlier,
                                   size_t *later)
{
  const size_t m = net->n_bonds;
  if (m < 2)
    return 0;
  bond_key *key = malloc(m * sizeof *key);
  if (key == NULL)
    return -1;
  for (size_t b = 0; b < m; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    key[b] = (bond_key) { .lo = i < j ? i : j, .hi = i < j ? j : i,
                          .index = b, .origin = net->bond_origin[b] };
  }
  qsort(key, m, sizeof *key, compare_bond_keys);
  /* sorted by pair, origin and index: the first repeat in file order is
   * the smallest second index of a run of equal keys */
  int found = 0;
  for (size_t k = 1; k < m; k++)
    if (key[k].lo == key[k - 1].lo && key[k].hi == key[k - 1].hi
        && key[k].origin == key[k - 1].origin
        && (!found || key[k].index < *later)
        && (k < 2 || key[k - 2].lo != key[k].lo || key[k - 2].hi != key[k].hi
            || key[k - 2].origin != key[k].origin)) {
      *earlier = key[k - 1].index;
      *later = key[k].index;
      found = 1;
    }
  free(key);
  return found;
}

int shellbd_network_validate(const shellbd_network *net, shellbd_error *err)
{
  size_t n = net->n_beads;
  if (net->n_species < 1 || net->n_species > SHELLBD_MAX_SPECIES)
    return shellbd_error_set(err, SHELLBD_EINVAL, "species: count %zu not in 1..%d",
                             net->n_species, SHELLBD_MAX_SPECIES);
  for (size_t s = 0; s < net->n_species; s++) {
    const shellbd_species *sp = &net->species_table[s];
    if (!(sp->diameter > 0) || !isfinite(sp->diameter) || !(sp->k_exc >= 0)
        || !isfinite(sp->k_exc))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "species %zu: diameter must be > 0 and k_exc >= 0",
                               s);
  }
  if (net->mixing != SHELLBD_MIXING_CODE && net->mixing != SHELLBD_MIXING_PAPER)
    return shellbd_error_set(err, SHELLBD_EINVAL, "mixing: unknown rule");
  for (size_t i = 0; i < 3 * n; i++)
    if (!isfinite(net->r[i]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "bead %zu: non-finite coordinate", i % n);
  for (size_t i = 0; i < n; i++)
    if (net->species[i] < 0 || (size_t) net->species[i] >= net->n_species)
      return shellbd_error_set(err, SHELLBD_EINVAL, "bead %zu: unknown species %d",
                               i, net->species[i]);
  for (size_t b = 0; b < net->n_bonds; b++) {
    if (net->bond_i[b] >= n || net->bond_j[b] >= n
        || net->bond_i[b] == net->bond_j[b])
      return shellbd_error_set(err, SHELLBD_EINVAL, "bond %zu: bad bead indices",
                               b);
    if (!isfinite(net->rest_length[b]) || net->rest_length[b] < 0
        || !isfinite(net->stiffness[b]) || net->stiffness[b] < 0)
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "bond %zu: rest length and stiffness must be finite and >= 0",
                               b);
  }
  if (net->pole_min >= n || net->pole_max >= n)
    return shellbd_error_set(err, SHELLBD_EINVAL, "poles: index out of range");
  return SHELLBD_OK;
}
