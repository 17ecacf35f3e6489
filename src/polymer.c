/* polymer.c: the nucleus model, a cross-linked polymer tethered inside the
 * shell (shellbd/polymer.h; Methods, "For simulations modeling a cell
 * nucleus..."; every choice and both presets in docs/nucleus.md).
 *
 * Energy terms added to the shell's (forces.h, one source of truth):
 *   chain      k_p (d - l_p)^2 / 2 between beads i, i+1     (PULL: d > l_p)
 *   cross-link k_c (d - l_c)^2 / 2, |i - j| >= 4 (paper) / > 4 (code)
 *   tether     k_s (d - l_s)^2 / 2, polymer bead - nearest shell bead
 *   repulsion  Eq. 1 with contact (d_i + d_j)/2: 0.8 polymer-polymer, 0.9
 *              shell-polymer; k_exc,p = k_p; k_exc,inter by the preset's
 *              mixing rule (k k_p/(k + k_p) paper, twice that code).
 * The construction follows the order of the authors' code: polymer first
 * (walk, cross-links, relaxation with the cross-links ramped in), then the
 * shell shrinks onto it and is bonded, then the tethers are made (and, for
 * tau_tether > 0, ramped in the same way). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>

#include "shellbd/forces.h"
#include "shellbd/meta.h"
#include "shellbd/parse.h"
#include "shellbd/polymer.h"
#include "shellbd/preset.h"
#include "shellbd/rng.h"
#include "shellbd/version.h"

/* A walk step is redrawn at most this often before the walk gives up.  With
 * step < radius a direction towards the origin always lands inside, and the
 * accepted solid angle is at least that of a cap of half-angle
 * acos(step / (2 radius)) > 0: in practice a step needs a handful of draws. */
#define WALK_MAX_TRIES 1000000

/* Neighbour-list skin of the relaxations (a): only speed depends on it
 * (neighbours.h), the value of shellbd_build_relax. */
#define RELAX_SKIN 0.3

/* ---------------------------------------------------------------- params */

static void link_set(shellbd_link_params *l, int kind, double k, int rule,
                     double rest)
{
  l->kind = kind;
  l->stiffness = k;
  l->rest_rule = rule;
  l->rest_length = rest;
}

void shellbd_nucleus_params_default(shellbd_polymer_params *p, int preset)
{
  int code = preset == SHELLBD_PRESET_AUTHORS_CODE;
  shellbd_build_params_default(&p->shell);
  /* Methods: N = 1000, R = 7.1 a, z = 4..8; the production script:
   * R = 7.07106781 = sqrt(50) (sigma = N / R^2 = 20). */
  p->shell.beads = 1000;
  p->shell.radius = code ? sqrt(50.0) : 7.1;
  p->shell.z = 4;
  p->shell.z_max = 8;
  p->shell.k_bond = 100;
  p->shell.k_exc = 100;
  p->shell.mixing = shellbd_preset_mixing(code ? SHELLBD_PRESET_AUTHORS_CODE
                                               : SHELLBD_PRESET_PAPER);
  /* Methods: N_p = 552 beads of diameter 0.8 a, k_p = 2 k_bond,
   * k_exc,p = k_p. */
  p->beads = 552;
  p->diameter = 0.8;
  p->k_exc = 2 * p->shell.k_bond;
  /* The code's walk step is 2 r_p / sqrt(3) (its displacement is normalised
   * so); the paper's text gives none: one bead diameter, so that chain
   * bonds start at their rest length. */
  p->walk_step = code ? 2 * 0.4 / sqrt(3.0) : 0.8;
  p->confine_margin = 0.5;   /* the code keeps the polymer within R - 0.5 */
  p->tau_polymer = 50;       /* the code: 100,000 steps of dt = 5e-4 */
  /* Chain: two-sided (paper) / pull-only (code).  Rest length: the bead
   * diameter (paper: the beads touch at rest); the code creates each chain
   * pair while its second bead sits 1 a from the first, and a pair's rest
   * length is the separation at creation: 1 a. */
  link_set(&p->chain, code ? SHELLBD_BOND_PULL : SHELLBD_BOND_HARMONIC,
           2 * p->shell.k_bond, SHELLBD_REST_FIXED, code ? 1.0 : 0.8);
  /* Cross-links: 2 N_c = 110 beads, "at least four subunits away" (paper);
   * floor(0.5 * 0.15 * 552) = 41 pairs "more than 4 apart" (code); rest
   * length two polymer radii, k_c = k_p. */
  p->crosslinks = code ? 41 : 55;
  p->crosslink_min_separation = code ? 5 : 4;
  p->crosslink_rule = SHELLBD_CROSSLINK_RANDOM;
  p->capture_radius = 1.5;
  link_set(&p->crosslink, code ? SHELLBD_BOND_PULL : SHELLBD_BOND_HARMONIC,
           2 * p->shell.k_bond, SHELLBD_REST_FIXED, 0.8);
  /* Tethers: N_s = 40, k_s = k_p.  Rest length 0.9 = 0.5 + 0.4 (code); the
   * paper gives none: the separation at linking time (no prestress, as the
   * shell's own bonds). */
  p->tethers = 40;
  p->tether_margin = 2.0;
  link_set(&p->tether, code ? SHELLBD_BOND_PULL : SHELLBD_BOND_HARMONIC,
           2 * p->shell.k_bond,
           code ? SHELLBD_REST_FIXED : SHELLBD_REST_SEPARATION, 0.9);
  /* Tethers of rest length 0.9 start stretched by ~3 a (the polymer has
   * contracted away from the shell): at full k_s a drag-1 Euler step would
   * move a bead by up to ~0.5 a, bd.h's blow-up limit.  They are switched
   * on over tau_tether instead (docs/nucleus.md); tethers made at their
   * separation need nothing. */
  p->tau_tether = code ? 10 : 0;
}

static int positive(double x)
{
  return x > 0 && isfinite(x);
}

static int check_link(const shellbd_link_params *l, const char *name,
                      shellbd_error *err)
{
  if (l->kind != SHELLBD_BOND_HARMONIC && l->kind != SHELLBD_BOND_PULL)
    return shellbd_error_set(err, SHELLBD_EINVAL, "%s kind: unknown bond kind",
                             name);
  if (!positive(l->stiffness))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%s stiffness: must be > 0, got %g", name,
                             l->stiffness);
  if (l->rest_rule != SHELLBD_REST_FIXED
      && l->rest_rule != SHELLBD_REST_SEPARATION)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%s rest length: unknown rule", name);
  if (l->rest_rule == SHELLBD_REST_FIXED
      && !(l->rest_length >= 0 && isfinite(l->rest_length)))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%s rest length: must be >= 0, got %g", name,
                             l->rest_length);
  return SHELLBD_OK;
}

int shellbd_nucleus_params_check(const shellbd_polymer_params *p,
                                 shellbd_error *err)
{
  int status = shellbd_build_params_check(&p->shell, err);
  if (status != SHELLBD_OK)
    return status;
  if (!positive(p->diameter))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "polymer diameter: must be > 0, got %g",
                             p->diameter);
  if (!positive(p->k_exc))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "polymer k_exc: must be > 0, got %g", p->k_exc);
  if (!(p->confine_margin >= 0 && isfinite(p->confine_margin)))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "confine margin: must be >= 0, got %g",
                             p->confine_margin);
  double room = p->shell.radius - p->confine_margin;
  if (!positive(p->walk_step) || !(p->walk_step < room))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "walk step: must be > 0 and below R - margin = "
                             "%g, got %g", room, p->walk_step);
  if (!(p->tau_polymer >= 0 && isfinite(p->tau_polymer)))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "tau polymer: must be >= 0, got %g",
                             p->tau_polymer);
  if ((status = check_link(&p->chain, "chain", err)) != SHELLBD_OK
      || (status = check_link(&p->crosslink, "crosslink", err)) != SHELLBD_OK
      || (status = check_link(&p->tether, "tether", err)) != SHELLBD_OK)
    return status;
  if (p->crosslinks > p->beads / 2)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "crosslinks: %zu pairs need %zu beads, the "
                             "polymer has %zu", p->crosslinks,
                             2 * p->crosslinks, p->beads);
  if (p->crosslinks > 0 && p->crosslink_min_separation < 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "crosslink separation: must be >= 1");
  if (p->crosslink_rule != SHELLBD_CROSSLINK_RANDOM
      && p->crosslink_rule != SHELLBD_CROSSLINK_NEAREST)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "crosslink rule: unknown rule %d",
                             p->crosslink_rule);
  if (p->crosslink_rule == SHELLBD_CROSSLINK_NEAREST
      && !positive(p->capture_radius))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "capture radius: must be > 0, got %g",
                             p->capture_radius);
  if (p->tethers > p->beads || p->tethers > p->shell.beads)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "tethers: %zu exceed the polymer (%zu) or the "
                             "shell (%zu) beads", p->tethers, p->beads,
                             p->shell.beads);
  if (!(p->tether_margin >= 0 && isfinite(p->tether_margin)))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "tether margin: must be >= 0, got %g",
                             p->tether_margin);
  if (!(p->tau_tether >= 0 && isfinite(p->tau_tether)))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "tau tether: must be >= 0, got %g",
                             p->tau_tether);
  return SHELLBD_OK;
}

int shellbd_polymer_crosslink_rule_from_name(const char *name)
{
  if (name == NULL)
    return -1;
  if (strcmp(name, "random") == 0)
    return SHELLBD_CROSSLINK_RANDOM;
  if (strcmp(name, "nearest") == 0)
    return SHELLBD_CROSSLINK_NEAREST;
  return -1;
}

const char *shellbd_polymer_crosslink_rule_name(int rule)
{
  switch (rule) {
  case SHELLBD_CROSSLINK_RANDOM: return "random";
  case SHELLBD_CROSSLINK_NEAREST: return "nearest";
  default: return "unknown";
  }
}

/* ---------------------------------------------------------------- geometry */

static double dist(const double *r, size_t n, size_t i, size_t j)
{
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
         dz = r[2 * n + i] - r[2 * n + j];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

static double norm(const double *r, size_t n, size_t i)
{
  return sqrt(r[i] * r[i] + r[n + i] * r[n + i] + r[2 * n + i] * r[2 * n + i]);
}

/* Projects every bead farther than radius from the origin radially back
 * onto that sphere (stride n). */
static void project_outside(size_t n, double *r, double radius)
{
  for (size_t i = 0; i < n; i++) {
    double d = sqrt(r[i] * r[i] + r[n + i] * r[n + i]
                    + r[2 * n + i] * r[2 * n + i]);
    if (d > radius) { /* radius > 0 */
      double s = radius / d;
      r[i] *= s;
      r[n + i] *= s;
      r[2 * n + i] *= s;
    }
  }
}

/* ---------------------------------------------------------------- step 2 */

int shellbd_polymer_walk(size_t beads, double step, double radius,
                         gsl_rng *rng, double *r, shellbd_error *err)
{
  if (beads == 0)
    return SHELLBD_OK;
  if (!(step > 0) || !(step < radius))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "walk: step %g must lie in (0, %g)", step,
                             radius);
  size_t n = beads;
  r[0] = r[n] = r[2 * n] = 0;
  for (size_t i = 1; i < n; i++) {
    long tries = 0;
    double x, y, z;
    do {
      if (++tries > WALK_MAX_TRIES)
        return shellbd_error_set(err, SHELLBD_EINVAL,
                                 "walk: bead %zu: no step inside radius %g "
                                 "in %d draws", i, radius, WALK_MAX_TRIES);
      double ux, uy, uz;
      gsl_ran_dir_3d(rng, &ux, &uy, &uz);
      x = r[i - 1] + step * ux;
      y = r[n + i - 1] + step * uy;
      z = r[2 * n + i - 1] + step * uz;
    } while (x * x + y * y + z * z > radius * radius);
    r[i] = x;
    r[n + i] = y;
    r[2 * n + i] = z;
  }
  /* centroid to the origin (the code recentres the polymer likewise) */
  for (int c = 0; c < 3; c++) {
    double mean = 0;
    for (size_t i = 0; i < n; i++)
      mean += r[c * n + i];
    mean /= (double) n;
    for (size_t i = 0; i < n; i++)
      r[c * n + i] -= mean;
  }
  return SHELLBD_OK;
}

/* ---------------------------------------------------------------- step 3 */

static size_t gap(size_t i, size_t j)
{
  return i > j ? i - j : j - i;
}

int shellbd_polymer_crosslinks(size_t beads, size_t count,
                               size_t min_separation, int rule,
                               double capture_radius, const double *r,
                               gsl_rng *rng, size_t *first, size_t *second,
                               shellbd_error *err)
{
  if (count == 0)
    return SHELLBD_OK;
  if (rule == SHELLBD_CROSSLINK_NEAREST && r == NULL)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "crosslinks: the nearest rule needs positions");
  /* state: 0 free, 1 cross-linked, 2 free but no longer drawn as the first
   * bead (NEAREST: nothing within the capture radius) */
  unsigned char *state = calloc(beads, 1);
  size_t *list = malloc(beads * sizeof *list);
  if (state == NULL || list == NULL) {
    free(state);
    free(list);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "crosslinks: out of memory");
  }
  size_t made = 0;
  int status = SHELLBD_OK;
  while (made < count) {
    /* candidates for the first bead, in index order */
    size_t m = 0;
    for (size_t i = 0; i < beads; i++) {
      if (state[i] != 0)
        continue;
      if (rule == SHELLBD_CROSSLINK_RANDOM) {
        int partner = 0; /* RANDOM: only beads that have a partner at all */
        for (size_t j = 0; j < beads && !partner; j++)
          partner = state[j] != 1 && gap(i, j) >= min_separation;
        if (!partner)
          continue;
      }
      list[m++] = i;
    }
    if (m == 0) {
      status = shellbd_error_set(err, SHELLBD_EINVAL,
                                 "crosslinks: only %zu of %zu pairs could be "
                                 "placed (separation >= %zu%s)", made, count,
                                 min_separation,
                                 rule == SHELLBD_CROSSLINK_NEAREST
                                     ? ", within the capture radius" : "");
      break;
    }
    size_t i = list[gsl_rng_uniform_int(rng, m)];
    size_t j = SIZE_MAX;
    if (rule == SHELLBD_CROSSLINK_RANDOM) {
      size_t k = 0;
      for (size_t q = 0; q < beads; q++)
        if (state[q] != 1 && gap(i, q) >= min_separation)
          list[k++] = q;
      j = list[gsl_rng_uniform_int(rng, k)];
    } else {
      double best = capture_radius;
      for (size_t q = 0; q < beads; q++) {
        if (state[q] == 1 || gap(i, q) < min_separation)
          continue;
        double d = dist(r, beads, i, q);
        if (d < best || (d == best && j == SIZE_MAX)) {
          best = d;
          j = q;
        }
      }
      if (j == SIZE_MAX) {
        state[i] = 2;
        continue;
      }
    }
    state[i] = state[j] = 1;
    first[made] = i < j ? i : j;
    second[made] = i < j ? j : i;
    made++;
  }
  free(state);
  free(list);
  return status;
}

/* ---------------------------------------------------------------- step 7 */

int shellbd_polymer_tether(shellbd_network *net, size_t count,
                           double radius, double margin,
                           const shellbd_link_params *link, gsl_rng *rng,
                           shellbd_error *err)
{
  if (count == 0)
    return SHELLBD_OK;
  size_t n = net->n_beads;
  size_t *eligible = malloc(n * sizeof *eligible);
  unsigned char *used = calloc(n, 1);
  if (eligible == NULL || used == NULL) {
    free(eligible);
    free(used);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "tethers: out of memory");
  }
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (net->species[i] == SHELLBD_SPECIES_POLYMER
        && norm(net->r, n, i) <= radius - margin)
      eligible[m++] = i;
  int status = SHELLBD_OK;
  for (size_t t = 0; t < count && status == SHELLBD_OK; t++) {
    if (m == 0) {
      status = shellbd_error_set(err, SHELLBD_EINVAL,
                                 "tethers: only %zu polymer beads lie within "
                                 "R - margin = %g of the centre, %zu needed",
                                 t, radius - margin, count);
      break;
    }
    size_t k = gsl_rng_uniform_int(rng, m);
    size_t p = eligible[k];
    eligible[k] = eligible[--m];
    size_t s = SIZE_MAX;
    double best = INFINITY;
    for (size_t j = 0; j < n; j++) {
      if (net->species[j] != SHELLBD_SPECIES_SHELL || used[j])
        continue;
      double d = dist(net->r, n, p, j);
      if (d < best) {
        best = d;
        s = j;
      }
    }
    if (s == SIZE_MAX) {
      status = shellbd_error_set(err, SHELLBD_EINVAL,
                                 "tethers: every shell bead is already "
                                 "tethered (%zu tethers)", t);
      break;
    }
    used[s] = 1;
    double rest = link->rest_rule == SHELLBD_REST_SEPARATION
                      ? best : link->rest_length;
    status = shellbd_network_add_bond(net, p, s, rest, link->stiffness,
                                      link->kind, SHELLBD_ORIGIN_TETHER);
    if (status != SHELLBD_OK)
      shellbd_error_set(err, status, "tethers: %s", shellbd_strerror(status));
  }
  free(eligible);
  free(used);
  return status;
}

/* ---------------------------------------------------------------- steps 4-5 */

/* Zero-temperature Euler steps (drag 1) for tau on the whole of net, the
 * stiffness of the bonds of the given origin ramped k(s) = k_full s / S at
 * step s = 1..S ("switched on gradually").  radius > 0: every bead farther
 * than radius from the origin is projected radially back onto that sphere
 * after each step (step 4); radius <= 0: no confinement (step 7). */
static int relax_ramp(shellbd_network *net, int origin, double k_full,
                      double radius, double tau, double dt, const char *stage,
                      shellbd_error *err)
{
  size_t n = net->n_beads;
  unsigned long steps = (unsigned long) llround(tau / dt);
  if (steps == 0)
    return SHELLBD_OK;
  double *f = malloc(3 * n * sizeof *f);
  shellbd_error nl_err = { 0 };
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, RELAX_SKIN,
                                                           &nl_err);
  if (f == NULL || nl == NULL) {
    free(f);
    shellbd_neighbours_free(nl);
    return nl == NULL ? shellbd_error_set(err, nl_err.status, "%s: %s", stage,
                                          nl_err.message)
                      : shellbd_error_set(err, SHELLBD_ENOMEM,
                                          "%s: out of memory", stage);
  }
  int status = SHELLBD_OK;
  for (unsigned long s = 1; s <= steps; s++) {
    double k = k_full * ((double) s / (double) steps);
    for (size_t b = 0; b < net->n_bonds; b++)
      if (net->bond_origin[b] == origin)
        net->stiffness[b] = k;
    status = shellbd_forces_compute(net, net->r, 0.0, nl, f, NULL);
    if (status != SHELLBD_OK) {
      shellbd_error_set(err, status, "%s step %lu: %s", stage, s,
                        shellbd_strerror(status));
      break;
    }
    for (size_t q = 0; q < 3 * n; q++)
      net->r[q] += f[q] * dt; /* zero temperature, drag 1 */
    if (radius > 0)
      project_outside(n, net->r, radius);
  }
  free(f);
  shellbd_neighbours_free(nl);
  return status;
}

/* ---------------------------------------------------------------- assembly */

static void copy_block(double *dst, size_t dst_n, size_t offset,
                       const double *src, size_t src_n)
{
  for (int c = 0; c < 3; c++)
    memcpy(dst + c * dst_n + offset, src + c * src_n, src_n * sizeof *src);
}

static int copy_bonds(shellbd_network *dst, const shellbd_network *src,
                      size_t offset)
{
  for (size_t b = 0; b < src->n_bonds; b++) {
    int status = shellbd_network_add_bond(
        dst, src->bond_i[b] + offset, src->bond_j[b] + offset,
        src->rest_length[b], src->stiffness[b], src->bond_kind[b],
        src->bond_origin[b]);
    if (status != SHELLBD_OK)
      return status;
  }
  return SHELLBD_OK;
}

static void set_species(shellbd_network *net, const shellbd_polymer_params *p)
{
  net->species_table[SHELLBD_SPECIES_SHELL].k_exc = p->shell.k_exc;
  shellbd_species *poly = &net->species_table[SHELLBD_SPECIES_POLYMER];
  strcpy(poly->name, "polymer");
  poly->diameter = p->diameter;
  poly->k_exc = p->k_exc;
  net->n_species = 2;
  net->mixing = p->shell.mixing;
  for (size_t i = p->shell.beads; i < net->n_beads; i++)
    net->species[i] = SHELLBD_SPECIES_POLYMER;
}

/* The polymer alone after steps 2-3: positions of the walk, chain and
 * cross-link bonds (rest lengths by their rules at the walk's positions,
 * cross-links at full stiffness). */
static int make_polymer(const shellbd_polymer_params *p, gsl_rng *rng,
                        shellbd_network **out, shellbd_error *err)
{
  size_t np = p->beads;
  shellbd_network *poly = shellbd_network_alloc(np);
  size_t *first = malloc((p->crosslinks + 1) * sizeof *first);
  size_t *second = malloc((p->crosslinks + 1) * sizeof *second);
  int status = SHELLBD_OK;
  if (poly == NULL || first == NULL || second == NULL) {
    status = shellbd_error_set(err, SHELLBD_ENOMEM, "polymer: out of memory");
    goto done;
  }
  /* one species: like pairs get k_exc,p under both mixing rules */
  strcpy(poly->species_table[0].name, "polymer");
  poly->species_table[0].diameter = p->diameter;
  poly->species_table[0].k_exc = p->k_exc;
  poly->mixing = p->shell.mixing;
  status = shellbd_polymer_walk(np, p->walk_step,
                                p->shell.radius - p->confine_margin, rng,
                                poly->r, err);
  if (status != SHELLBD_OK)
    goto done;
  const shellbd_link_params *c = &p->chain;
  for (size_t i = 0; i + 1 < np && status == SHELLBD_OK; i++) {
    double rest = c->rest_rule == SHELLBD_REST_SEPARATION
                      ? dist(poly->r, np, i, i + 1) : c->rest_length;
    status = shellbd_network_add_bond(poly, i, i + 1, rest, c->stiffness,
                                      c->kind, SHELLBD_ORIGIN_CHAIN);
  }
  if (status != SHELLBD_OK) {
    shellbd_error_set(err, status, "chain: %s", shellbd_strerror(status));
    goto done;
  }
  status = shellbd_polymer_crosslinks(np, p->crosslinks,
                                      p->crosslink_min_separation,
                                      p->crosslink_rule, p->capture_radius,
                                      poly->r, rng, first, second, err);
  if (status != SHELLBD_OK)
    goto done;
  const shellbd_link_params *x = &p->crosslink;
  for (size_t k = 0; k < p->crosslinks && status == SHELLBD_OK; k++) {
    double rest = x->rest_rule == SHELLBD_REST_SEPARATION
                      ? dist(poly->r, np, first[k], second[k])
                      : x->rest_length;
    status = shellbd_network_add_bond(poly, first[k], second[k], rest,
                                      x->stiffness, x->kind,
                                      SHELLBD_ORIGIN_CROSSLINK);
  }
  if (status != SHELLBD_OK)
    shellbd_error_set(err, status, "crosslinks: %s", shellbd_strerror(status));
done:
  free(first);
  free(second);
  if (status != SHELLBD_OK) {
    shellbd_network_free(poly);
    return status;
  }
  *out = poly;
  return SHELLBD_OK;
}

static int record_link(shellbd_meta *m, const char *name,
                       const shellbd_link_params *l)
{
  char key[64];
  int status = SHELLBD_OK;
  snprintf(key, sizeof key, "nucleus.%s.kind", name);
  const char *kind = shellbd_network_kind_name(l->kind);
  status |= shellbd_meta_set(m, key, kind != NULL ? kind : "harmonic");
  snprintf(key, sizeof key, "nucleus.%s.stiffness", name);
  status |= shellbd_meta_set_double(m, key, l->stiffness);
  snprintf(key, sizeof key, "nucleus.%s.rest", name);
  if (l->rest_rule == SHELLBD_REST_SEPARATION)
    status |= shellbd_meta_set(m, key, "separation");
  else
    status |= shellbd_meta_set_double(m, key, l->rest_length);
  return status;
}

int shellbd_nucleus_params_record(shellbd_meta *m,
                                  const shellbd_polymer_params *p)
{
  int status = SHELLBD_OK;
  status |= shellbd_meta_setf(m, "nucleus.polymer_beads", "%zu", p->beads);
  status |= shellbd_meta_set_double(m, "nucleus.polymer_diameter",
                                    p->diameter);
  status |= shellbd_meta_set_double(m, "nucleus.kexc_polymer", p->k_exc);
  status |= shellbd_meta_set_double(m, "nucleus.walk_step", p->walk_step);
  status |= shellbd_meta_set_double(m, "nucleus.confine_margin",
                                    p->confine_margin);
  status |= shellbd_meta_set_double(m, "nucleus.tau_polymer", p->tau_polymer);
  status |= record_link(m, "chain", &p->chain);
  status |= shellbd_meta_setf(m, "nucleus.crosslinks", "%zu", p->crosslinks);
  status |= shellbd_meta_setf(m, "nucleus.crosslink_min_separation", "%zu",
                              p->crosslink_min_separation);
  status |= shellbd_meta_set(m, "nucleus.crosslink_rule",
                             shellbd_polymer_crosslink_rule_name(
                                 p->crosslink_rule));
  status |= shellbd_meta_set_double(m, "nucleus.capture_radius",
                                    p->capture_radius);
  status |= record_link(m, "crosslink", &p->crosslink);
  status |= shellbd_meta_setf(m, "nucleus.tethers", "%zu", p->tethers);
  status |= shellbd_meta_set_double(m, "nucleus.tether_margin",
                                    p->tether_margin);
  status |= record_link(m, "tether", &p->tether);
  status |= shellbd_meta_set_double(m, "nucleus.tau_tether", p->tau_tether);
  return status == SHELLBD_OK ? SHELLBD_OK : SHELLBD_ENOMEM;
}

/* ---- reading the nucleus.* keys back ----------------------------------- */

static int read_missing(const char *name, const char *key, shellbd_error *err)
{
  return shellbd_error_set(err, SHELLBD_EFORMAT,
                           "%s: %s: missing or malformed", name, key);
}

static int read_double(const shellbd_meta *m, const char *key, double *out,
                       const char *name, shellbd_error *err)
{
  const char *text = shellbd_meta_get(m, key);
  if (text == NULL || shellbd_parse_double(text, out) != SHELLBD_OK)
    return read_missing(name, key, err);
  return SHELLBD_OK;
}

static int read_size(const shellbd_meta *m, const char *key, size_t *out,
                     const char *name, shellbd_error *err)
{
  const char *text = shellbd_meta_get(m, key);
  if (text == NULL || shellbd_parse_size(text, out) != SHELLBD_OK)
    return read_missing(name, key, err);
  return SHELLBD_OK;
}

static int read_link(const shellbd_meta *m, const char *link,
                     shellbd_link_params *l, const char *name,
                     shellbd_error *err)
{
  char key[64];
  snprintf(key, sizeof key, "nucleus.%s.kind", link);
  const char *kind = shellbd_meta_get(m, key);
  int value = kind != NULL ? shellbd_network_kind_value(kind) : -1;
  if (value < 0)
    return read_missing(name, key, err);
  l->kind = value;
  snprintf(key, sizeof key, "nucleus.%s.stiffness", link);
  int status = read_double(m, key, &l->stiffness, name, err);
  if (status != SHELLBD_OK)
    return status;
  snprintf(key, sizeof key, "nucleus.%s.rest", link);
  const char *rest = shellbd_meta_get(m, key);
  if (rest != NULL && strcmp(rest, "separation") == 0) {
    l->rest_rule = SHELLBD_REST_SEPARATION;
    return SHELLBD_OK;
  }
  l->rest_rule = SHELLBD_REST_FIXED;
  return read_double(m, key, &l->rest_length, name, err);
}

int shellbd_nucleus_params_read(const shellbd_meta *m,
                                shellbd_polymer_params *p, const char *name,
                                shellbd_error *err)
{
  int status = SHELLBD_OK;
  struct { const char *key; double *target; } doubles[] = {
    { "nucleus.polymer_diameter", &p->diameter },
    { "nucleus.kexc_polymer", &p->k_exc },
    { "nucleus.walk_step", &p->walk_step },
    { "nucleus.confine_margin", &p->confine_margin },
    { "nucleus.tau_polymer", &p->tau_polymer },
    { "nucleus.capture_radius", &p->capture_radius },
    { "nucleus.tether_margin", &p->tether_margin },
    { "nucleus.tau_tether", &p->tau_tether },
  };
  struct { const char *key; size_t *target; } sizes[] = {
    { "nucleus.polymer_beads", &p->beads },
    { "nucleus.crosslinks", &p->crosslinks },
    { "nucleus.crosslink_min_separation", &p->crosslink_min_separation },
    { "nucleus.tethers", &p->tethers },
  };
  for (size_t k = 0; status == SHELLBD_OK && k < sizeof doubles / sizeof doubles[0]; k++)
    status = read_double(m, doubles[k].key, doubles[k].target, name, err);
  for (size_t k = 0; status == SHELLBD_OK && k < sizeof sizes / sizeof sizes[0]; k++)
    status = read_size(m, sizes[k].key, sizes[k].target, name, err);
  if (status == SHELLBD_OK) {
    p->crosslink_rule = shellbd_polymer_crosslink_rule_from_name(
        shellbd_meta_get(m, "nucleus.crosslink_rule"));
    if (p->crosslink_rule < 0)
      status = read_missing(name, "nucleus.crosslink_rule", err);
  }
  if (status == SHELLBD_OK)
    status = read_link(m, "chain", &p->chain, name, err);
  if (status == SHELLBD_OK)
    status = read_link(m, "crosslink", &p->crosslink, name, err);
  if (status == SHELLBD_OK)
    status = read_link(m, "tether", &p->tether, name, err);
  return status;
}

static int record(shellbd_network *net, const shellbd_polymer_params *p,
                  size_t connect_bonds)
{
  shellbd_meta *m = net->meta;
  /* the shell's construction, then the interior's (the same keys as an
   * empty shell's file) */
  int status = shellbd_build_record(m, &p->shell, "nucleus");
  if (status == SHELLBD_OK
      && shellbd_meta_setf(m, "build.connectivity_bonds", "%zu",
                           connect_bonds) != SHELLBD_OK)
    status = SHELLBD_ENOMEM;
  if (status != SHELLBD_OK)
    return status;
  return shellbd_nucleus_params_record(m, p);
}

int shellbd_build_nucleus(const shellbd_polymer_params *p,
                          shellbd_network **out, shellbd_error *err)
{
  int status = shellbd_nucleus_params_check(p, err);
  if (status != SHELLBD_OK)
    return status;
  const shellbd_build_params *b = &p->shell;
  size_t ns = b->beads, np = p->beads, n = ns + np;
  gsl_rng *rng = NULL;
  double *placed = NULL;
  shellbd_network *poly = NULL, *work = NULL, *shell = NULL, *net = NULL;
  size_t connect_bonds = 0;

  rng = shellbd_rng_alloc(b->rng, b->seed, err);
  if (rng == NULL)
    return err ? err->status : SHELLBD_EINVAL;
  placed = malloc(3 * ns * sizeof *placed);
  work = shellbd_network_alloc(n);
  shell = shellbd_network_alloc(ns);
  net = shellbd_network_alloc(n);
  if (placed == NULL || work == NULL || shell == NULL || net == NULL) {
    status = shellbd_error_set(err, SHELLBD_ENOMEM,
                               "nucleus: out of memory for %zu beads", n);
    goto done;
  }
  /* step 1: the draws of shellbd_build_shell */
  shellbd_build_place(ns, 2 * b->radius, rng, placed);
  /* steps 2-4 */
  if (np > 0) {
    status = make_polymer(p, rng, &poly, err);
    if (status == SHELLBD_OK)
      status = relax_ramp(poly, SHELLBD_ORIGIN_CROSSLINK,
                          p->crosslink.stiffness,
                          b->radius - p->confine_margin, p->tau_polymer,
                          b->dt, "polymer relaxation", err);
    if (status != SHELLBD_OK)
      goto done;
    for (size_t k = 0; k < poly->n_bonds; k++)
      if (poly->bond_origin[k] == SHELLBD_ORIGIN_CROSSLINK)
        poly->stiffness[k] = p->crosslink.stiffness;
  }
  /* step 5 */
  set_species(work, p);
  copy_block(work->r, n, 0, placed, ns);
  if (np > 0) {
    copy_block(work->r, n, ns, poly->r, np);
    status = copy_bonds(work, poly, ns);
    if (status != SHELLBD_OK) {
      shellbd_error_set(err, status, "nucleus: %s", shellbd_strerror(status));
      goto done;
    }
  }
  /* step 5 on the whole network: every bead moves, the shell beads (the
   * first ns) are projected onto the shrinking sphere, at drag 1 */
  status = shellbd_build_relax_confined(work, ns, b->radius, b->tau_build,
                                        b->dt, 1.0, 0, NULL, err);
  if (status != SHELLBD_OK)
    goto done;
  /* step 6 on the shell alone */
  shell->species_table[0].k_exc = b->k_exc;
  shell->mixing = b->mixing;
  for (int c = 0; c < 3; c++)
    memcpy(shell->r + c * ns, work->r + c * n, ns * sizeof *shell->r);
  status = shellbd_build_bond(shell, b->radius, b->z, b->z_max, b->k_bond,
                              b->annulus_start, b->annulus_step, err);
  if (status == SHELLBD_OK)
    status = shellbd_build_connect(shell, b->k_bond, &connect_bonds, err);
  if (status != SHELLBD_OK)
    goto done;
  /* the network: shell bonds first, then the polymer's, then tethers */
  set_species(net, p);
  memcpy(net->r, work->r, 3 * n * sizeof *net->r);
  status = copy_bonds(net, shell, 0);
  if (status == SHELLBD_OK && np > 0)
    status = copy_bonds(net, poly, ns);
  if (status != SHELLBD_OK) {
    shellbd_error_set(err, status, "nucleus: %s", shellbd_strerror(status));
    goto done;
  }
  /* step 7 */
  status = shellbd_polymer_tether(net, p->tethers, b->radius, p->tether_margin,
                                  &p->tether, rng, err);
  if (status == SHELLBD_OK && p->tethers > 0)
    status = relax_ramp(net, SHELLBD_ORIGIN_TETHER, p->tether.stiffness, 0.0,
                        p->tau_tether, b->dt, "tether relaxation", err);
  if (status != SHELLBD_OK)
    goto done;
  for (size_t k = 0; k < net->n_bonds; k++)
    if (net->bond_origin[k] == SHELLBD_ORIGIN_TETHER)
      net->stiffness[k] = p->tether.stiffness;
  /* step 8 */
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  status = record(net, p, connect_bonds);
  if (status != SHELLBD_OK)
    shellbd_error_set(err, status, "nucleus: out of memory");
done:
  gsl_rng_free(rng);
  free(placed);
  shellbd_network_free(poly);
  shellbd_network_free(work);
  shellbd_network_free(shell);
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    return status;
  }
  *out = net;
  return SHELLBD_OK;
}

/* ---------------------------------------------------------------- summary */

void shellbd_polymer_summarize(const shellbd_network *net, const double *r,
                               shellbd_polymer_summary *s)
{
  size_t n = net->n_beads;
  memset(s, 0, sizeof *s);
  double cs[3] = { 0, 0, 0 }, cp[3] = { 0, 0, 0 };
  size_t ns = 0;
  for (size_t i = 0; i < n; i++)
    for (int c = 0; c < 3; c++) {
      if (net->species[i] == SHELLBD_SPECIES_SHELL)
        cs[c] += r[c * n + i];
      else if (net->species[i] == SHELLBD_SPECIES_POLYMER)
        cp[c] += r[c * n + i];
    }
  for (size_t i = 0; i < n; i++) {
    if (net->species[i] == SHELLBD_SPECIES_SHELL)
      ns++;
    else if (net->species[i] == SHELLBD_SPECIES_POLYMER)
      s->polymer_beads++;
  }
  for (int c = 0; c < 3; c++) {
    if (ns > 0)
      cs[c] /= (double) ns;
    if (s->polymer_beads > 0)
      cp[c] /= (double) s->polymer_beads;
  }
  double rg2 = 0, shell_sum = 0;
  for (size_t i = 0; i < n; i++) {
    double ds[3], dp[3];
    for (int c = 0; c < 3; c++) {
      ds[c] = r[c * n + i] - cs[c];
      dp[c] = r[c * n + i] - cp[c];
    }
    double from_shell = sqrt(ds[0] * ds[0] + ds[1] * ds[1] + ds[2] * ds[2]);
    if (net->species[i] == SHELLBD_SPECIES_SHELL) {
      shell_sum += from_shell;
    } else if (net->species[i] == SHELLBD_SPECIES_POLYMER) {
      rg2 += dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2];
      if (from_shell > s->max_radius)
        s->max_radius = from_shell;
    }
  }
  if (s->polymer_beads > 0)
    s->radius_of_gyration = sqrt(rg2 / (double) s->polymer_beads);
  if (ns > 0)
    s->shell_radius = shell_sum / (double) ns;
  for (size_t b = 0; b < net->n_bonds; b++) {
    switch (net->bond_origin[b]) {
    case SHELLBD_ORIGIN_CHAIN: s->chain_bonds++; break;
    case SHELLBD_ORIGIN_CROSSLINK: s->crosslinks++; break;
    case SHELLBD_ORIGIN_TETHER: s->tethers++; break;
    default: break;
    }
  }
}
