/* export.c: the network in LAMMPS, extended-XYZ and legacy-VTK form, and
 * extended XYZ + bond list back into a network (shellbd/export.h).
 *
 * The energy every export must reproduce (docs/model.md, forces.h):
 *   U = sum_bonds k_b (d - l_b)^2 / 2                    (pull: d > l_b only)
 *     + sum_{all pairs i<j, d < c_ij} k_ij (d - c_ij)^2 / 2          (Eq. 1)
 *     - F (x_pole_max - x_pole_min).
 * In LAMMPS terms: bond_style harmonic with K = k/2 (its E = K (r - r0)^2),
 * pair_style table for Eq. 1 with special_bonds lj 1 1 1 (every bonded
 * pair keeps its repulsion), and fix addforce with fix_modify energy yes
 * for the load, whose energy LAMMPS counts as -x . f, here -F x_max + F x_min.
 *
 * Why one bond type per distinct (k, l) and not bond_style table: every
 * shell bond has its own rest length (its length at bonding time), so a
 * table would also need one table per bond, and tables interpolate, while
 * harmonic with its own r0 is exact.  Thousands of bond types cost LAMMPS
 * only a few arrays of that length. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/export.h"
#include "shellbd/output.h"
#include "shellbd/parse.h"
#include "shellbd/version.h"
#include "pair.h"

static const double *positions(const shellbd_network *net, const double *r)
{
  return r != NULL ? r : net->r;
}

/* ---- LAMMPS parameters ---------------------------------------------------- */

void shellbd_export_lammps_params_default(shellbd_export_lammps_params *p)
{
  memset(p, 0, sizeof *p);
  p->n_tensions = 1;
  p->tensions[0] = 0.0;
  p->table_points = 10000;
  p->table_inner = 0.1;
  p->bond_table_per_rest = 1000;
  p->bond_table_max = 3;
  p->etol = 0.0;
  p->ftol = 1e-10;
  p->maxiter = 100000;
  p->maxeval = 1000000;
}

int shellbd_export_lammps_params_check(const shellbd_export_lammps_params *p,
                                       shellbd_error *err)
{
  size_t max_tensions = sizeof p->tensions / sizeof p->tensions[0];
  if (p->n_tensions < 1 || p->n_tensions > max_tensions)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "tensions: %zu values, expected 1..%zu",
                             p->n_tensions, max_tensions);
  for (size_t k = 0; k < p->n_tensions; k++)
    if (!isfinite(p->tensions[k]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "tensions: value %zu is not finite", k + 1);
  /* LAMMPS keeps an int table length; beyond 10^7 points the file itself
   * (60 bytes a line) becomes the problem. */
  if (p->table_points < 2 || p->table_points > 10000000)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "table_points: %zu not in 2..10000000",
                             p->table_points);
  if (!(p->table_inner > 0.0 && p->table_inner < 1.0))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "table_inner: %g not in (0, 1)", p->table_inner);
  if (p->bond_table_per_rest < 1 || p->bond_table_max < 2
      || p->bond_table_per_rest * p->bond_table_max > 10000000)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "bond table: per_rest %zu >= 1, max %zu >= 2 and "
                             "at most 10^7 points",
                             p->bond_table_per_rest, p->bond_table_max);
  if (!(p->etol >= 0.0) || !isfinite(p->etol))
    return shellbd_error_set(err, SHELLBD_EINVAL, "etol: %g is not >= 0",
                             p->etol);
  if (!(p->ftol >= 0.0) || !isfinite(p->ftol))
    return shellbd_error_set(err, SHELLBD_EINVAL, "ftol: %g is not >= 0",
                             p->ftol);
  if (p->maxiter < 1 || p->maxeval < 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "maxiter, maxeval: must be positive");
  return SHELLBD_OK;
}

/* ---- bond types ----------------------------------------------------------- */

void shellbd_export_bond_types_free(shellbd_export_bond_types *types)
{
  if (types == NULL)
    return;
  free(types->type_of_bond);
  free(types->k);
  free(types->r0);
  free(types->kind);
  memset(types, 0, sizeof *types);
}

/* Open addressing over (kind, k, l) bit patterns: O(M) for the thousands of
 * bonds of a large shell, where a linear search over types would be
 * O(M^2). */
static uint64_t bond_hash(int kind, double k, double l)
{
  uint64_t a, b;
  memcpy(&a, &k, sizeof a);
  memcpy(&b, &l, sizeof b);
  uint64_t h = (uint64_t) kind * 0x9e3779b97f4a7c15ull;
  h ^= a + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h ^= b + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}

int shellbd_export_bond_types_alloc(const shellbd_network *net,
                                    shellbd_export_bond_types *types,
                                    shellbd_error *err)
{
  memset(types, 0, sizeof *types);
  size_t m = net->n_bonds;
  size_t slots = 16;
  while (slots < 2 * m + 2)
    slots *= 2;
  size_t *table = malloc(slots * sizeof *table);
  types->type_of_bond = malloc((m > 0 ? m : 1) * sizeof *types->type_of_bond);
  types->k = malloc((m > 0 ? m : 1) * sizeof *types->k);
  types->r0 = malloc((m > 0 ? m : 1) * sizeof *types->r0);
  types->kind = malloc((m > 0 ? m : 1) * sizeof *types->kind);
  if (table == NULL || types->type_of_bond == NULL || types->k == NULL
      || types->r0 == NULL || types->kind == NULL) {
    free(table);
    shellbd_export_bond_types_free(types);
    return shellbd_error_set(err, SHELLBD_ENOMEM,
                             "out of memory for %zu bond types", m);
  }
  for (size_t s = 0; s < slots; s++)
    table[s] = SIZE_MAX;
  for (size_t b = 0; b < m; b++) {
    int kind = net->bond_kind[b];
    double k = net->stiffness[b], l = net->rest_length[b];
    size_t s = (size_t) (bond_hash(kind, k, l) & (slots - 1));
    for (;;) {
      size_t t = table[s];
      if (t == SIZE_MAX) {
        t = types->n_types++;
        table[s] = t;
        types->k[t] = k;
        types->r0[t] = l;
        types->kind[t] = kind;
        if (kind == SHELLBD_BOND_PULL)
          types->n_pull_types++;
        types->type_of_bond[b] = t + 1;
        break;
      }
      /* Bitwise equality: the same doubles, the same LAMMPS coefficients. */
      if (types->kind[t] == kind && memcmp(&types->k[t], &k, sizeof k) == 0
          && memcmp(&types->r0[t], &l, sizeof l) == 0) {
        types->type_of_bond[b] = t + 1;
        break;
      }
      s = (s + 1) & (slots - 1);
    }
  }
  free(table);
  return SHELLBD_OK;
}

/* ---- LAMMPS data file -------------------------------------------------------- */

int shellbd_export_lammps_data(FILE *stream, const shellbd_network *net,
                               const double *r, const char *bond_table,
                               const shellbd_export_lammps_params *p,
                               shellbd_error *err)
{
  (void) p;
  const size_t n = net->n_beads;
  r = positions(net, r);
  shellbd_export_bond_types types;
  int status = shellbd_export_bond_types_alloc(net, &types, err);
  if (status != SHELLBD_OK)
    return status;
  /* A box around the beads with a margin of one contact distance: the
   * script shrink-wraps it (boundary s s s), so it only has to hold them. */
  double lo[3], hi[3];
  for (int a = 0; a < 3; a++) {
    lo[a] = hi[a] = r[a * n];
    for (size_t i = 1; i < n; i++) {
      double v = r[a * n + i];
      if (v < lo[a])
        lo[a] = v;
      if (v > hi[a])
        hi[a] = v;
    }
    double margin = shellbd_network_max_contact(net);
    if (!(margin > 0.0))
      margin = 1.0;
    lo[a] -= margin;
    hi[a] += margin;
  }
  int failed = 0;
  failed |= fprintf(stream, "LAMMPS data file: shellbd network, %zu beads, "
                    "%zu bonds (shellbd %s, docs/validating.md)\n\n",
                    n, net->n_bonds, shellbd_version()) < 0;
  failed |= fprintf(stream, "%zu atoms\n%zu bonds\n%zu atom types\n"
                    "%zu bond types\n\n", n, net->n_bonds, net->n_species,
                    types.n_types > 0 ? types.n_types : (size_t) 1) < 0;
  static const char *const axis[] = { "x", "y", "z" };
  for (int a = 0; a < 3; a++)
    failed |= fprintf(stream, "%.17g %.17g %slo %shi\n", lo[a], hi[a],
                      axis[a], axis[a]) < 0;
  /* Mass plays no part in a minimisation; 1 is the lj unit. */
  failed |= fputs("\nMasses\n\n", stream) < 0;
  for (size_t s = 0; s < net->n_species; s++)
    failed |= fprintf(stream, "%zu 1 # %s\n", s + 1,
                      net->species_table[s].name) < 0;
  if (types.n_types > 0) {
    int hybrid = types.n_pull_types > 0;
    failed |= fprintf(stream, "\nBond Coeffs # %s\n\n",
                      hybrid ? "hybrid" : "harmonic") < 0;
    for (size_t t = 0; t < types.n_types && !failed; t++) {
      if (types.kind[t] == SHELLBD_BOND_PULL)
        failed |= fprintf(stream, "%zu table %s PULL_%zu\n", t + 1,
                          bond_table != NULL ? bond_table
                                             : SHELLBD_EXPORT_LAMMPS_BOND_TABLE,
                          t + 1) < 0;
      else
        /* K = k/2: LAMMPS's harmonic bond is K (r - r0)^2.  Halving a
         * double is exact, so K is the network's k bit for bit over 2. */
        failed |= fprintf(stream, "%zu %s%.17g %.17g\n", t + 1,
                          hybrid ? "harmonic " : "", 0.5 * types.k[t],
                          types.r0[t]) < 0;
    }
  }
  failed |= fputs("\nAtoms # bond\n\n", stream) < 0;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(stream, "%zu 1 %d %.17g %.17g %.17g\n", i + 1,
                      net->species[i] + 1, r[i], r[n + i], r[2 * n + i]) < 0;
  if (net->n_bonds > 0) {
    failed |= fputs("\nBonds\n\n", stream) < 0;
    for (size_t b = 0; b < net->n_bonds && !failed; b++)
      failed |= fprintf(stream, "%zu %zu %zu %zu\n", b + 1,
                        types.type_of_bond[b], net->bond_i[b] + 1,
                        net->bond_j[b] + 1) < 0;
  }
  shellbd_export_bond_types_free(&types);
  if (failed || ferror(stream))
    return shellbd_error_set(err, SHELLBD_EIO, "LAMMPS data file: write failed");
  return SHELLBD_OK;
}

/* ---- LAMMPS tables --------------------------------------------------------- */

/* Species present in the network (a table for an absent species pair would
 * be harmless, but LAMMPS needs coefficients for every type pair anyway, so
 * all are written). */
int shellbd_export_lammps_pair_table(FILE *stream, const shellbd_network *net,
                                     const shellbd_export_lammps_params *p,
                                     shellbd_error *err)
{
  int status = shellbd_export_lammps_params_check(p, err);
  if (status != SHELLBD_OK)
    return status;
  int failed = fprintf(stream,
      "# Eq. 1 of Banigan, Stephens & Marko (2017) for pair_style table "
      "spline %zu (shellbd %s):\n"
      "#   E(r) = k (c - r)^2 / 2,  F(r) = -dE/dr = k (c - r)  for r < c\n"
      "# on LAMMPS's own grid (RSQ: uniform in r^2), so that its spline "
      "passes through these exact values.\n",
      p->table_points, shellbd_version()) < 0;
  const size_t m = p->table_points;
  for (size_t si = 0; si < net->n_species && !failed; si++)
    for (size_t sj = si; sj < net->n_species && !failed; sj++) {
      double k, c;
      shellbd_network_pair(net, (int) si, (int) sj, &k, &c);
      double lo = p->table_inner * c, hi = c;
      failed |= fprintf(stream, "\n# %s - %s: k = %.17g f0/a, c = %.17g a\n"
                        "REP_%zu_%zu\nN %zu RSQ %.17g %.17g\n\n",
                        net->species_table[si].name,
                        net->species_table[sj].name, k, c, si, sj, m, lo,
                        hi) < 0;
      for (size_t i = 0; i < m && !failed; i++) {
        /* The expression LAMMPS's read_table evaluates for RSQ tables, in
         * its order, so that file and program agree on every r. */
        double rsq = lo * lo + (hi * hi - lo * lo) * (double) i
                     / (double) (m - 1);
        double rr = sqrt(rsq);
        /* Eq. 1 (pair.h); F = -U'(r); 0 from contact on */
        double energy = rr < c ? shellbd_pair_energy(k, c, rr) : 0.0;
        double force = rr < c ? -shellbd_pair_slope(k, c, rr) : 0.0;
        failed |= fprintf(stream, "%zu %.17g %.17g %.17g\n", i + 1, rr,
                          energy, force) < 0;
      }
    }
  if (failed || ferror(stream))
    return shellbd_error_set(err, SHELLBD_EIO, "LAMMPS pair table: write failed");
  return SHELLBD_OK;
}

int shellbd_export_lammps_bond_table(FILE *stream, const shellbd_network *net,
                                     const shellbd_export_lammps_params *p,
                                     shellbd_error *err)
{
  int status = shellbd_export_lammps_params_check(p, err);
  if (status != SHELLBD_OK)
    return status;
  shellbd_export_bond_types types;
  status = shellbd_export_bond_types_alloc(net, &types, err);
  if (status != SHELLBD_OK)
    return status;
  int failed = 0;
  if (types.n_pull_types > 0)
    failed |= fprintf(stream,
        "# Pull-only bonds for bond_style table linear (shellbd %s):\n"
        "#   E(r) = k (r - l)^2 / 2 for r > l, 0 otherwise; F = -dE/dr\n"
        "# uniform in r on [0, %zu l], l on a grid point.\n",
        shellbd_version(), p->bond_table_max) < 0;
  const size_t m = p->bond_table_per_rest * p->bond_table_max + 1;
  for (size_t t = 0; t < types.n_types && !failed; t++) {
    if (types.kind[t] != SHELLBD_BOND_PULL)
      continue;
    double k = types.k[t], l = types.r0[t];
    if (!(l > 0.0)) {
      shellbd_export_bond_types_free(&types);
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "bond type %zu: a pull bond of rest length 0 "
                               "cannot be tabulated on [0, %zu l]",
                               t + 1, p->bond_table_max);
    }
    double hi = (double) p->bond_table_max * l;
    double delta = (hi - 0.0) / (double) (m - 1);
    failed |= fprintf(stream, "\n# type %zu: k = %.17g f0/a, l = %.17g a\n"
                      "PULL_%zu\nN %zu EQ %.17g\n\n", t + 1, k, l, t + 1, m,
                      l) < 0;
    for (size_t i = 0; i < m && !failed; i++) {
      /* LAMMPS's internal grid is lo + i * delta; the file uses the same
       * points, so its spline returns these values at every node. */
      double rr = 0.0 + (double) i * delta;
      double stretch = rr - l > 0.0 ? rr - l : 0.0;
      failed |= fprintf(stream, "%zu %.17g %.17g %.17g\n", i + 1, rr,
                        0.5 * k * stretch * stretch, -k * stretch) < 0;
    }
  }
  shellbd_export_bond_types_free(&types);
  if (failed || ferror(stream))
    return shellbd_error_set(err, SHELLBD_EIO, "LAMMPS bond table: write failed");
  return SHELLBD_OK;
}

/* ---- LAMMPS input script ----------------------------------------------------- */

int shellbd_export_lammps_script(FILE *stream, const shellbd_network *net,
                                 const shellbd_export_lammps_params *p,
                                 const char *data, const char *pair_table,
                                 const char *bond_table, const char *command,
                                 shellbd_error *err)
{
  int status = shellbd_export_lammps_params_check(p, err);
  if (status != SHELLBD_OK)
    return status;
  size_t n_pull = 0;
  for (size_t b = 0; b < net->n_bonds; b++)
    n_pull += net->bond_kind[b] == SHELLBD_BOND_PULL;
  int failed = 0;
  failed |= fprintf(stream,
      "# in.shellbd: a shellbd network in LAMMPS (docs/validating.md).\n"
      "# Written by shellbd %s%s%s\n"
      "#\n"
      "# Energy (docs/model.md; the same as shellbd's forces.c):\n"
      "#   U = sum_bonds k (d - l)^2 / 2\n"
      "#     + sum_{all pairs i<j, d < c_ij} k_ij (d - c_ij)^2 / 2   (Eq. 1)\n"
      "#     - F (x_pole_max - x_pole_min)\n"
      "# Units: lj with a = 1, f0 = 1 (energies f0 a).\n"
      "#\n"
      "# Minimises at each tension F in turn, each from the state the last\n"
      "# one reached, and prints one line per tension:\n"
      "#   shellbd_result tension F energy U extension L fnorm |f|\n"
      "# (L = max x - min x over the shell), then writes ${out}_<k>.xyz.\n"
      "#   lmp -in in.shellbd [-var F \"0.5 1 1.5\"] [-var out PREFIX]\n\n",
      shellbd_version(), command != NULL ? ": " : "",
      command != NULL ? command : "") < 0;
  failed |= fputs("variable F index", stream) < 0;
  for (size_t k = 0; k < p->n_tensions; k++)
    failed |= fprintf(stream, " %.17g", p->tensions[k]) < 0;
  failed |= fprintf(stream,
      "\nvariable etol index %.17g\nvariable ftol index %.17g\n"
      "variable maxiter index %ld\nvariable maxeval index %ld\n"
      "variable out index shellbd\n\n",
      p->etol, p->ftol, p->maxiter, p->maxeval) < 0;
  failed |= fputs(
      "units lj\natom_style bond\n"
      "# Shrink-wrapped, never periodic: the load's energy -x . f needs\n"
      "# unwrapped coordinates.\n"
      "boundary s s s\n"
      "# Every bonded pair keeps the repulsion of Eq. 1: LAMMPS's default\n"
      "# (special_bonds lj 0 0 0) would drop it and compute another model.\n"
      "special_bonds lj 1 1 1\n", stream) < 0;
  if (n_pull > 0)
    failed |= fprintf(stream,
        "# Two-sided bonds: E = K (r - r0)^2 with K = k/2 (LAMMPS puts the\n"
        "# 1/2 inside K); %zu pull-only bonds: tables (E = 0 below rest).\n"
        "bond_style hybrid harmonic table linear %zu\n", n_pull,
        p->bond_table_per_rest * p->bond_table_max + 1) < 0;
  else
    failed |= fputs(
        "# E = K (r - r0)^2 with K = k/2: LAMMPS puts the 1/2 inside K.\n"
        "bond_style harmonic\n", stream) < 0;
  (void) bond_table;
  failed |= fprintf(stream, "read_data %s\n\n", data) < 0;
  failed |= fprintf(stream,
      "# Eq. 1 tabulated (Debian's LAMMPS has no harmonic/cut).\n"
      "pair_style table spline %zu\n", p->table_points) < 0;
  for (size_t si = 0; si < net->n_species && !failed; si++)
    for (size_t sj = si; sj < net->n_species && !failed; sj++) {
      double k, c;
      shellbd_network_pair(net, (int) si, (int) sj, &k, &c);
      failed |= fprintf(stream, "pair_coeff %zu %zu %s REP_%zu_%zu %.17g\n",
                        si + 1, sj + 1, pair_table, si, sj, c) < 0;
    }
  /* Ghost atoms must reach across the longest bond LAMMPS expects (it
   * estimates 1.5 r0 + skin); serial runs need none, the warning goes. */
  double longest = 0.0;
  for (size_t b = 0; b < net->n_bonds; b++)
    if (net->rest_length[b] > longest)
      longest = net->rest_length[b];
  double cut = shellbd_network_max_contact(net) + 0.3;
  if (3.0 * longest + 0.3 > cut)
    cut = 3.0 * longest + 0.3;
  failed |= fprintf(stream, "comm_modify cutoff %.17g\n", cut) < 0;
  failed |= fprintf(stream,
      "neighbor 0.3 bin\nneigh_modify every 1 delay 0 check yes\n\n"
      "group shell type 1\n"
      "group pole_min id %zu\ngroup pole_max id %zu\n"
      "variable L equal bound(shell,xmax)-bound(shell,xmin)\n"
      "thermo 1000\n"
      "thermo_style custom step pe ebond evdwl fnorm v_L\n"
      "# lj units normalise energies per atom unless told not to.\n"
      "thermo_modify norm no format float %%.17g\n"
      "min_style cg\n\n"
      "variable k loop 1000000\n"
      "label tension\n"
      "# The load: +F x on pole_max, -F x on pole_min; fix_modify energy\n"
      "# yes puts -F (x_max - x_min) into the energy the minimiser sees.\n"
      "fix load_min pole_min addforce $(-v_F:%%.17g) 0 0\n"
      "fix load_max pole_max addforce $(v_F:%%.17g) 0 0\n"
      "fix_modify load_min energy yes\n"
      "fix_modify load_max energy yes\n"
      "minimize ${etol} ${ftol} ${maxiter} ${maxeval}\n"
      "print \"shellbd_result tension $(v_F:%%.17g) energy $(pe:%%.17g) "
      "extension $(v_L:%%.17g) fnorm $(fnorm:%%.17g)\"\n"
      "write_dump all xyz ${out}_${k}.xyz modify sort id element",
      net->pole_min + 1, net->pole_max + 1) < 0;
  for (size_t s = 0; s < net->n_species; s++)
    failed |= fprintf(stream, " %s", net->species_table[s].name) < 0;
  failed |= fputs(" format line \"%s %.17g %.17g %.17g\"\n"
                  "next k\nnext F\njump SELF tension\n", stream) < 0;
  if (failed || ferror(stream))
    return shellbd_error_set(err, SHELLBD_EIO, "LAMMPS input script: write failed");
  return SHELLBD_OK;
}

/* ---- LAMMPS: all files --------------------------------------------------------- */

int shellbd_export_lammps(const char *dir, const shellbd_network *net,
                          const double *r,
                          const shellbd_export_lammps_params *p,
                          const char *command, shellbd_error *err)
{
  int status = shellbd_export_lammps_params_check(p, err);
  if (status != SHELLBD_OK)
    return status;
  size_t n_pull = 0;
  for (size_t b = 0; b < net->n_bonds; b++)
    n_pull += net->bond_kind[b] == SHELLBD_BOND_PULL;
  const char *names[4] = { SHELLBD_EXPORT_LAMMPS_DATA,
                           SHELLBD_EXPORT_LAMMPS_SCRIPT,
                           SHELLBD_EXPORT_LAMMPS_PAIR_TABLE,
                           SHELLBD_EXPORT_LAMMPS_BOND_TABLE };
  size_t count = n_pull > 0 ? 4 : 3;
  shellbd_output *out[4] = { NULL, NULL, NULL, NULL };
  char path[4][4096];
  for (size_t f = 0; f < count; f++) {
    int len = snprintf(path[f], sizeof path[f], "%s/%s", dir, names[f]);
    if (len < 0 || (size_t) len >= sizeof path[f]) {
      status = shellbd_error_set(err, SHELLBD_EINVAL, "%s: path too long",
                                 dir);
      break;
    }
    out[f] = shellbd_output_open(path[f], err);
    if (out[f] == NULL) {
      status = err != NULL && err->status != SHELLBD_OK ? err->status
                                                        : SHELLBD_EIO;
      break;
    }
  }
  if (status == SHELLBD_OK)
    status = shellbd_export_lammps_data(shellbd_output_stream(out[0]), net, r,
                                        names[3], p, err);
  if (status == SHELLBD_OK)
    status = shellbd_export_lammps_script(shellbd_output_stream(out[1]), net,
                                          p, names[0], names[2], names[3],
                                          command, err);
  if (status == SHELLBD_OK)
    status = shellbd_export_lammps_pair_table(shellbd_output_stream(out[2]),
                                              net, p, err);
  if (status == SHELLBD_OK && count == 4)
    status = shellbd_export_lammps_bond_table(shellbd_output_stream(out[3]),
                                              net, p, err);
  if (status != SHELLBD_OK) {
    for (size_t f = 0; f < count; f++)
      shellbd_output_abort(out[f]);
    if (err != NULL && status == SHELLBD_EIO)
      shellbd_error_prefix(err, dir);
    return status;
  }
  /* Committing renames each file into place; a failure after the first
   * leaves a mixed set only when the file system fails between renames. */
  for (size_t f = 0; f < count; f++) {
    int s = shellbd_output_commit(out[f], err);
    if (s != SHELLBD_OK && status == SHELLBD_OK)
      status = s;
  }
  return status;
}

/* ---- extended XYZ and the bond list ------------------------------------------ */

int shellbd_export_xyz_frame(FILE *stream, const shellbd_network *net,
                             const double *r, double time, const char *extra)
{
  const size_t n = net->n_beads;
  r = positions(net, r);
  int failed = fprintf(stream, "%zu\nProperties=species:S:1:pos:R:3 "
                       "pbc=\"F F F\"", n) < 0;
  if (time >= 0.0)
    failed |= fprintf(stream, " Time=%.17g", time) < 0;
  if (extra != NULL && extra[0] != '\0') {
    failed |= fputc(' ', stream) == EOF;
    for (const char *c = extra; *c != '\0' && !failed; c++)
      failed |= fputc(*c == '\n' || *c == '\r' ? ' ' : *c, stream) == EOF;
  }
  failed |= fputc('\n', stream) == EOF;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(stream, "%s %.17g %.17g %.17g\n",
                      net->species_table[net->species[i]].name, r[i],
                      r[n + i], r[2 * n + i]) < 0;
  return failed || ferror(stream) ? SHELLBD_EIO : SHELLBD_OK;
}

#define BONDS_FORMAT "shellbd-bonds 1"

int shellbd_export_bonds(FILE *stream, const shellbd_network *net)
{
  int failed = 0;
  failed |= fprintf(stream, "# format = %s\n# beads = %zu\n# bonds = %zu\n"
                    "# mixing = %s\n# species = %zu\n", BONDS_FORMAT,
                    net->n_beads, net->n_bonds,
                    shellbd_network_mixing_name(net->mixing),
                    net->n_species) < 0;
  for (size_t s = 0; s < net->n_species; s++)
    failed |= fprintf(stream, "# species.%zu = %s %.17g %.17g\n", s,
                      net->species_table[s].name,
                      net->species_table[s].diameter,
                      net->species_table[s].k_exc) < 0;
  failed |= fprintf(stream, "# pole_min = %zu\n# pole_max = %zu\n",
                    net->pole_min, net->pole_max) < 0;
  if (net->meta != NULL && !failed)
    failed |= shellbd_meta_write(stream, net->meta, "# network.")
              != SHELLBD_OK;
  failed |= fputs("# i j rest_length stiffness kind origin\n", stream) < 0;
  for (size_t b = 0; b < net->n_bonds && !failed; b++)
    failed |= fprintf(stream, "%zu %zu %.17g %.17g %s %s\n", net->bond_i[b],
                      net->bond_j[b], net->rest_length[b], net->stiffness[b],
                      shellbd_network_kind_name(net->bond_kind[b]),
                      shellbd_network_origin_name(net->bond_origin[b])) < 0;
  return failed || ferror(stream) ? SHELLBD_EIO : SHELLBD_OK;
}

/* ---- legacy VTK ------------------------------------------------------------------ */

int shellbd_export_vtk(FILE *stream, const shellbd_network *net,
                       const double *r, const char *title)
{
  const size_t n = net->n_beads, m = net->n_bonds;
  r = positions(net, r);
  size_t *degree = malloc(n * sizeof *degree);
  if (degree == NULL)
    return SHELLBD_ENOMEM;
  shellbd_network_degrees(net, ~0u, degree);
  int failed = fputs("# vtk DataFile Version 3.0\n", stream) < 0;
  /* The title line: at most 256 characters by the format, one line. */
  const char *t = title != NULL ? title : "shellbd network";
  for (size_t c = 0; t[c] != '\0' && c < 200 && !failed; c++)
    failed |= fputc(t[c] == '\n' || t[c] == '\r' ? ' ' : t[c], stream) == EOF;
  failed |= fprintf(stream, "\nASCII\nDATASET POLYDATA\nPOINTS %zu double\n",
                    n) < 0;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(stream, "%.17g %.17g %.17g\n", r[i], r[n + i],
                      r[2 * n + i]) < 0;
  if (m > 0) {
    failed |= fprintf(stream, "LINES %zu %zu\n", m, 3 * m) < 0;
    for (size_t b = 0; b < m && !failed; b++)
      failed |= fprintf(stream, "2 %zu %zu\n", net->bond_i[b],
                        net->bond_j[b]) < 0;
    /* Per bond: rest length, current length, strain (d - l)/l (0 for
     * l = 0), origin and kind as the network file's indices. */
    failed |= fprintf(stream, "CELL_DATA %zu\n", m) < 0;
    static const char *const fields[] = { "rest_length", "length", "strain" };
    for (int f = 0; f < 3 && !failed; f++) {
      failed |= fprintf(stream, "SCALARS %s double 1\nLOOKUP_TABLE default\n",
                        fields[f]) < 0;
      for (size_t b = 0; b < m && !failed; b++) {
        size_t i = net->bond_i[b], j = net->bond_j[b];
        double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
               dz = r[2 * n + i] - r[2 * n + j];
        double d = sqrt(dx * dx + dy * dy + dz * dz), l = net->rest_length[b];
        double v = f == 0 ? l : f == 1 ? d : (l > 0.0 ? (d - l) / l : 0.0);
        failed |= fprintf(stream, "%.17g\n", v) < 0;
      }
    }
    failed |= fputs("SCALARS origin int 1\nLOOKUP_TABLE default\n", stream) < 0;
    for (size_t b = 0; b < m && !failed; b++)
      failed |= fprintf(stream, "%d\n", net->bond_origin[b]) < 0;
    failed |= fputs("SCALARS kind int 1\nLOOKUP_TABLE default\n", stream) < 0;
    for (size_t b = 0; b < m && !failed; b++)
      failed |= fprintf(stream, "%d\n", net->bond_kind[b]) < 0;
  }
  failed |= fprintf(stream, "POINT_DATA %zu\n"
                    "SCALARS species int 1\nLOOKUP_TABLE default\n", n) < 0;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(stream, "%d\n", net->species[i]) < 0;
  /* -1 on pole_min, +1 on pole_max, 0 elsewhere: the load's direction. */
  failed |= fputs("SCALARS pole int 1\nLOOKUP_TABLE default\n", stream) < 0;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(stream, "%d\n", i == net->pole_max ? 1
                                      : i == net->pole_min ? -1 : 0) < 0;
  failed |= fputs("SCALARS degree int 1\nLOOKUP_TABLE default\n", stream) < 0;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(stream, "%zu\n", degree[i]) < 0;
  free(degree);
  return failed || ferror(stream) ? SHELLBD_EIO : SHELLBD_OK;
}

/* ---- reading XYZ ------------------------------------------------------------------ */

struct shellbd_xyz_reader {
  FILE *stream;
  int owned;
  char name[1024];
  char *line;
  size_t capacity;
  size_t number;          /* 1-based number of the line in `line` */
  size_t capacity_atoms;
  shellbd_xyz_frame frame;
  size_t frames;
};

static shellbd_xyz_reader *reader_new(FILE *stream, int owned,
                                      const char *name, shellbd_error *err)
{
  shellbd_xyz_reader *rd = calloc(1, sizeof *rd);
  if (rd == NULL) {
    shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", name);
    return NULL;
  }
  rd->stream = stream;
  rd->owned = owned;
  snprintf(rd->name, sizeof rd->name, "%s", name);
  return rd;
}

shellbd_xyz_reader *shellbd_xyz_open(const char *path, shellbd_error *err)
{
  FILE *f = fopen(path, "r");
  if (f == NULL) {
    shellbd_error_set(err, SHELLBD_EIO, "%s: cannot open: %s", path,
                      strerror(errno));
    return NULL;
  }
  shellbd_xyz_reader *rd = reader_new(f, 1, path, err);
  if (rd == NULL)
    fclose(f);
  return rd;
}

shellbd_xyz_reader *shellbd_xyz_open_stream(FILE *stream, const char *name,
                                            shellbd_error *err)
{
  return reader_new(stream, 0, name, err);
}

void shellbd_xyz_close(shellbd_xyz_reader *rd)
{
  if (rd == NULL)
    return;
  if (rd->owned)
    fclose(rd->stream);
  free(rd->line);
  free(rd->frame.r);
  free(rd->frame.names);
  free(rd);
}

/* 1: a line (newline removed), 0: end of file, or a negative
 * SHELLBD_LINE_* code of shellbd_read_line (a read error, a NUL byte, a
 * line above SHELLBD_LINE_MAX), which xyz_fail reports. */
static int xyz_line(shellbd_xyz_reader *rd)
{
  size_t length;
  errno = 0;
  int got = shellbd_read_line(rd->stream, &rd->line, &rd->capacity, &length);
  if (got != SHELLBD_LINE_OK)
    return got;
  rd->number++;
  while (length > 0 && rd->line[length - 1] == '\r')
    rd->line[--length] = '\0';
  return 1;
}

static int xyz_fail(shellbd_xyz_reader *rd, int code, shellbd_error *err)
{
  return shellbd_line_error(err, code, rd->name, rd->number + 1);
}

static int blank(const char *s)
{
  for (; *s != '\0'; s++)
    if (!isspace((unsigned char) *s))
      return 0;
  return 1;
}

/* The columns of the Properties key: species (S, 1) and pos (R, 3). */
typedef struct {
  size_t species_col, pos_col, n_cols;
  double time;
} xyz_layout;

/* Reads "key=value" (value possibly "quoted") pairs of an extended-XYZ
 * comment line into layout; a line without Properties is plain XYZ. */
static int parse_comment(shellbd_xyz_reader *rd, xyz_layout *layout,
                         shellbd_error *err)
{
  layout->species_col = 0;
  layout->pos_col = 1;
  layout->n_cols = 4;
  layout->time = -1.0;
  char *s = rd->line;
  while (*s != '\0') {
    while (isspace((unsigned char) *s))
      s++;
    if (*s == '\0')
      break;
    char *key = s;
    while (*s != '\0' && *s != '=' && !isspace((unsigned char) *s))
      s++;
    if (*s != '=') {            /* a bare word: plain XYZ comment text */
      while (*s != '\0' && !isspace((unsigned char) *s))
        s++;
      continue;
    }
    char *key_end = s++;
    char *value, *value_end;
    if (*s == '"') {
      value = ++s;
      while (*s != '\0' && *s != '"')
        s++;
      value_end = s;
      if (*s == '"')
        s++;
    } else {
      value = s;
      while (*s != '\0' && !isspace((unsigned char) *s))
        s++;
      value_end = s;
    }
    size_t key_len = (size_t) (key_end - key);
    size_t value_len = (size_t) (value_end - value);
    char buffer[1024];
    if (value_len >= sizeof buffer)
      value_len = sizeof buffer - 1;
    memcpy(buffer, value, value_len);
    buffer[value_len] = '\0';
    if (key_len == 4 && strncmp(key, "Time", 4) == 0) {
      if (shellbd_parse_double(buffer, &layout->time) != SHELLBD_OK)
        return shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: Time: expected a finite number, "
                                 "got '%s'", rd->name, rd->number, buffer);
    } else if (key_len == 10 && strncasecmp(key, "Properties", 10) == 0) {
      /* name:type:count triples */
      size_t col = 0;
      int have_species = 0, have_pos = 0;
      char *save = NULL;
      char *name = strtok_r(buffer, ":", &save);
      while (name != NULL) {
        char *type = strtok_r(NULL, ":", &save);
        char *count_text = strtok_r(NULL, ":", &save);
        size_t count;
        if (type == NULL || count_text == NULL
            || shellbd_parse_size(count_text, &count) != SHELLBD_OK
            || count == 0)
          return shellbd_error_set(err, SHELLBD_EFORMAT,
                                   "%s:%zu: Properties: expected "
                                   "name:type:count triples", rd->name,
                                   rd->number);
        if (strcmp(name, "species") == 0 && type[0] == 'S' && count == 1) {
          layout->species_col = col;
          have_species = 1;
        } else if (strcmp(name, "pos") == 0 && type[0] == 'R' && count == 3) {
          layout->pos_col = col;
          have_pos = 1;
        }
        col += count;
        name = strtok_r(NULL, ":", &save);
      }
      if (!have_species || !have_pos)
        return shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: Properties: needs species:S:1 and "
                                 "pos:R:3", rd->name, rd->number);
      layout->n_cols = col;
    }
  }
  return SHELLBD_OK;
}

int shellbd_xyz_next(shellbd_xyz_reader *rd, const shellbd_xyz_frame **frame,
                     int *got, shellbd_error *err)
{
  *got = 0;
  int r;
  /* Blank lines between frames and at the end are tolerated. */
  do {
    r = xyz_line(rd);
  } while (r == 1 && blank(rd->line));
  if (r < 0)
    return xyz_fail(rd, r, err);
  if (r == 0) {
    if (rd->frames == 0)
      return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no frame",
                               rd->name);
    return SHELLBD_OK;
  }
  size_t first_line = rd->number;
  size_t n;
  if (shellbd_parse_size(rd->line, &n) != SHELLBD_OK || n == 0)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: atoms: expected a positive count, got "
                             "'%.40s'", rd->name, rd->number, rd->line);
  if (rd->frames > 0 && n != rd->frame.n_atoms)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: atoms: %zu, but the first frame has %zu",
                             rd->name, rd->number, n, rd->frame.n_atoms);
  /* An absurd count would exhaust memory before the file ran out. */
  if (n > (SIZE_MAX / 3) / sizeof(double) || n > 100000000)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: atoms: %zu is too many", rd->name,
                             rd->number, n);
  if (n > rd->capacity_atoms) {
    double *rr = realloc(rd->frame.r, 3 * n * sizeof *rr);
    if (rr == NULL)
      return shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory",
                               rd->name);
    rd->frame.r = rr;
    char (*names)[32] = realloc(rd->frame.names, n * sizeof *names);
    if (names == NULL)
      return shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory",
                               rd->name);
    rd->frame.names = names;
    rd->capacity_atoms = n;
  }
  r = xyz_line(rd);
  if (r < 0)
    return xyz_fail(rd, r, err);
  if (r == 0)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: comment line missing", rd->name,
                             rd->number + 1);
  xyz_layout layout;
  int status = parse_comment(rd, &layout, err);
  if (status != SHELLBD_OK)
    return status;
  for (size_t i = 0; i < n; i++) {
    r = xyz_line(rd);
    if (r < 0)
      return xyz_fail(rd, r, err);
    if (r == 0)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: atom %zu of %zu missing", rd->name,
                               rd->number + 1, i + 1, n);
    char *save = NULL;
    size_t col = 0;
    int have = 0;
    for (char *tok = strtok_r(rd->line, " \t", &save); tok != NULL;
         tok = strtok_r(NULL, " \t", &save), col++) {
      if (col == layout.species_col) {
        if (strlen(tok) >= sizeof rd->frame.names[i])
          return shellbd_error_set(err, SHELLBD_EFORMAT,
                                   "%s:%zu: species: name longer than %zu "
                                   "characters", rd->name, rd->number,
                                   sizeof rd->frame.names[i] - 1);
        strcpy(rd->frame.names[i], tok);
        have++;
      } else if (col >= layout.pos_col && col < layout.pos_col + 3) {
        static const char *const axis[] = { "x", "y", "z" };
        size_t a = col - layout.pos_col;
        double v;
        if (shellbd_parse_double(tok, &v) != SHELLBD_OK)
          return shellbd_error_set(err, SHELLBD_EFORMAT,
                                   "%s:%zu: %s: expected a finite number, "
                                   "got '%.40s'", rd->name, rd->number,
                                   axis[a], tok);
        rd->frame.r[a * n + i] = v;
        have++;
      }
    }
    if (have != 4 || col != layout.n_cols)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: expected %zu columns, got %zu",
                               rd->name, rd->number, layout.n_cols, col);
  }
  rd->frame.n_atoms = n;
  rd->frame.time = layout.time;
  rd->frame.line = first_line;
  rd->frames++;
  *frame = &rd->frame;
  *got = 1;
  return SHELLBD_OK;
}

/* The frame asked for, copied into r_out (3N, allocated here) and names_out
 * (N, allocated here). */
static int read_frame(const char *path, long which, size_t *n_out,
                      double **r_out, char (**names_out)[32], size_t *line,
                      shellbd_error *err)
{
  shellbd_xyz_reader *rd = shellbd_xyz_open(path, err);
  if (rd == NULL)
    return err != NULL ? err->status : SHELLBD_EIO;
  const shellbd_xyz_frame *frame = NULL, *chosen = NULL;
  int got = 0, status;
  long index = 0;
  double *r = NULL;
  char (*names)[32] = NULL;
  size_t n = 0, chosen_line = 0;
  while ((status = shellbd_xyz_next(rd, &frame, &got, err)) == SHELLBD_OK
         && got) {
    if (which == SHELLBD_XYZ_LAST || index == which) {
      if (r == NULL) {
        n = frame->n_atoms;
        r = malloc(3 * n * sizeof *r);
        names = malloc(n * sizeof *names);
        if (r == NULL || names == NULL) {
          status = shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory",
                                     path);
          break;
        }
      }
      memcpy(r, frame->r, 3 * n * sizeof *r);
      memcpy(names, frame->names, n * sizeof *names);
      chosen = frame;
      chosen_line = frame->line;
      if (index == which)
        break;
    }
    index++;
  }
  shellbd_xyz_close(rd);
  if (status == SHELLBD_OK && chosen == NULL)
    status = shellbd_error_set(err, SHELLBD_EINVAL,
                               "%s: frame %ld: the file has %ld frame%s",
                               path, which, index, index == 1 ? "" : "s");
  if (status != SHELLBD_OK) {
    free(r);
    free(names);
    return status;
  }
  *n_out = n;
  *r_out = r;
  *names_out = names;
  *line = chosen_line;
  return SHELLBD_OK;
}

int shellbd_import_positions(const char *xyz_path, long frame,
                             shellbd_network *net, shellbd_error *err)
{
  size_t n, line;
  double *r;
  char (*names)[32];
  int status = read_frame(xyz_path, frame, &n, &r, &names, &line, err);
  if (status != SHELLBD_OK)
    return status;
  if (n != net->n_beads) {
    free(r);
    free(names);
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: atoms: %zu, but the network has %zu "
                             "beads", xyz_path, line, n, net->n_beads);
  }
  for (size_t i = 0; i < n; i++) {
    const char *want = net->species_table[net->species[i]].name;
    if (strcmp(names[i], want) != 0) {
      /* The frame's second line is its comment; atom i is line + 2 + i. */
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: species: '%s', but bead %zu is '%s'",
                                 xyz_path, line + 2 + i, names[i], i, want);
      free(r);
      free(names);
      return status;
    }
  }
  memcpy(net->r, r, 3 * n * sizeof *r);
  free(r);
  free(names);
  return SHELLBD_OK;
}

/* ---- reading the bond list -------------------------------------------------------- */

void shellbd_import_params_default(shellbd_import_params *p)
{
  memset(p, 0, sizeof *p);
  p->frame = SHELLBD_XYZ_LAST;
  p->one_based = 0;
  p->stiffness = 100.0;
  p->mixing = SHELLBD_MIXING_PAPER;
  p->n_species = 1;
  snprintf(p->species[0].name, sizeof p->species[0].name, "shell");
  p->species[0].diameter = 1.0;
  p->species[0].k_exc = 100.0;
}

typedef struct {
  shellbd_import_params p;       /* with the header's keys applied */
  int have_beads, have_bonds, have_pole_min, have_pole_max;
  size_t beads, bonds;
  int species_set[SHELLBD_MAX_SPECIES];
  shellbd_meta *meta;            /* network.<key> entries, prefix removed */
} bonds_header;

/* "# key = value" of the sidecar header. */
static int header_entry(bonds_header *h, const char *name, size_t line,
                        const char *key, const char *value,
                        shellbd_error *err)
{
  if (strcmp(key, "format") == 0) {
    if (strcmp(value, BONDS_FORMAT) != 0)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: format: '%s', expected '%s'", name,
                               line, value, BONDS_FORMAT);
  } else if (strcmp(key, "beads") == 0 || strcmp(key, "bonds") == 0) {
    size_t v;
    if (shellbd_parse_size(value, &v) != SHELLBD_OK)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: %s: expected a count, got '%s'", name,
                               line, key, value);
    if (key[1] == 'e') {
      h->beads = v;
      h->have_beads = 1;
    } else {
      h->bonds = v;
      h->have_bonds = 1;
    }
  } else if (strcmp(key, "mixing") == 0) {
    int m = shellbd_network_mixing_value(value);
    if (m < 0)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: mixing: '%s', expected code or paper",
                               name, line, value);
    h->p.mixing = m;
  } else if (strcmp(key, "species") == 0) {
    size_t v;
    if (shellbd_parse_size(value, &v) != SHELLBD_OK || v < 1
        || v > SHELLBD_MAX_SPECIES)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: species: expected 1..%d, got '%s'",
                               name, line, SHELLBD_MAX_SPECIES, value);
    h->p.n_species = v;
  } else if (strncmp(key, "species.", 8) == 0) {
    size_t s;
    if (shellbd_parse_size(key + 8, &s) != SHELLBD_OK
        || s >= SHELLBD_MAX_SPECIES)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: %s: species index not in 0..%d", name,
                               line, key, SHELLBD_MAX_SPECIES - 1);
    char sname[64], d[64], k[64], extra[2];
    shellbd_species *sp = &h->p.species[s];
    if (sscanf(value, "%63s %63s %63s %1s", sname, d, k, extra) != 3
        || strlen(sname) >= sizeof sp->name
        || shellbd_parse_double(d, &sp->diameter) != SHELLBD_OK
        || shellbd_parse_double(k, &sp->k_exc) != SHELLBD_OK)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: %s: expected 'name diameter k_exc'",
                               name, line, key);
    strcpy(sp->name, sname);
    h->species_set[s] = 1;
  } else if (strcmp(key, "pole_min") == 0 || strcmp(key, "pole_max") == 0) {
    size_t v;
    if (shellbd_parse_size(value, &v) != SHELLBD_OK)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: %s: expected a bead index, got '%s'",
                               name, line, key, value);
    if (key[6] == 'i') {
      h->p.pole_min = v;
      h->have_pole_min = 1;
    } else {
      h->p.pole_max = v;
      h->have_pole_max = 1;
    }
  } else if (strncmp(key, "network.", 8) == 0) {
    if (shellbd_meta_set(h->meta, key + 8, value) != SHELLBD_OK)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: %s: not a valid metadata entry", name,
                               line, key);
  }
  /* Other keys are comments to us. */
  return SHELLBD_OK;
}

/* Splits s in place at blanks and commas into at most max fields. */
static size_t split_fields(char *s, char **fields, size_t max)
{
  size_t count = 0;
  char *save = NULL;
  for (char *tok = strtok_r(s, " \t,", &save); tok != NULL;
       tok = strtok_r(NULL, " \t,", &save)) {
    if (count == max)
      return max + 1;
    fields[count++] = tok;
  }
  return count;
}

static int read_bond_list(const char *path, size_t n, const double *r,
                          shellbd_import_params *defaults,
                          shellbd_network *net, shellbd_error *err)
{
  FILE *f = fopen(path, "r");
  if (f == NULL)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: cannot open: %s", path,
                             strerror(errno));
  bonds_header h;
  memset(&h, 0, sizeof h);
  h.p = *defaults;
  /* Species not listed by the header keep the defaults'. */
  h.meta = shellbd_meta_alloc();
  char *line = NULL;
  size_t capacity = 0, number = 0, *lines = NULL, lines_capacity = 0;
  int status = h.meta == NULL
                   ? shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory")
                   : SHELLBD_OK;
  int seen_data = 0, got = SHELLBD_LINE_EOF;
  size_t length;
  while (status == SHELLBD_OK
         && (got = shellbd_read_line(f, &line, &capacity, &length))
                == SHELLBD_LINE_OK) {
    number++;
    char *s = line;
    while (isspace((unsigned char) *s))
      s++;
    if (*s == '\0')
      continue;
    if (*s == '#') {
      s++;
      while (isspace((unsigned char) *s))
        s++;
      char *eq = strchr(s, '=');
      if (seen_data || eq == NULL)
        continue;
      /* Parsed through a meta of its own: the key rules are the same. */
      shellbd_meta *one = shellbd_meta_alloc();
      if (one == NULL) {
        status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
        break;
      }
      if (shellbd_meta_parse_line(one, s) == SHELLBD_OK
          && shellbd_meta_count(one) == 1)
        status = header_entry(&h, path, number, shellbd_meta_key(one, 0),
                              shellbd_meta_value(one, 0), err);
      shellbd_meta_free(one);
      continue;
    }
    char *fields[7];
    size_t count = split_fields(s, fields, 6);
    if (!seen_data && count >= 2 && isalpha((unsigned char) fields[0][0])) {
      seen_data = 1;              /* a line of column names */
      continue;
    }
    seen_data = 1;
    if (count < 2 || count > 6) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: expected 'i j [rest_length "
                                 "[stiffness [kind [origin]]]]'", path,
                                 number);
      break;
    }
    size_t ij[2];
    static const char *const which[] = { "i", "j" };
    for (int e = 0; e < 2 && status == SHELLBD_OK; e++) {
      size_t v;
      if (shellbd_parse_size(fields[e], &v) != SHELLBD_OK
          || (defaults->one_based && v == 0)
          || v - (size_t) (defaults->one_based ? 1 : 0) >= n)
        status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                   "%s:%zu: %s: expected a bead index in "
                                   "%d..%zu, got '%s'", path, number, which[e],
                                   defaults->one_based, n - 1
                                   + (size_t) defaults->one_based, fields[e]);
      else
        ij[e] = v - (size_t) (defaults->one_based ? 1 : 0);
    }
    if (status != SHELLBD_OK)
      break;
    double rest, k = h.p.stiffness;
    if (count >= 3) {
      if (shellbd_parse_double(fields[2], &rest) != SHELLBD_OK || rest < 0) {
        status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                   "%s:%zu: rest_length: expected a "
                                   "non-negative number, got '%s'", path,
                                   number, fields[2]);
        break;
      }
    } else {
      size_t i = ij[0], j = ij[1];
      double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
             dz = r[2 * n + i] - r[2 * n + j];
      rest = sqrt(dx * dx + dy * dy + dz * dz);
    }
    if (count >= 4 && (shellbd_parse_double(fields[3], &k) != SHELLBD_OK
                       || k < 0)) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: stiffness: expected a non-negative "
                                 "number, got '%s'", path, number, fields[3]);
      break;
    }
    int kind = count >= 5 ? shellbd_network_kind_value(fields[4])
                          : SHELLBD_BOND_HARMONIC;
    if (kind < 0) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: kind: '%s', expected harmonic or "
                                 "pull", path, number, fields[4]);
      break;
    }
    int origin = count >= 6 ? shellbd_network_origin_value(fields[5])
                            : SHELLBD_ORIGIN_SHELL;
    if (origin < 0) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: origin: '%s', expected shell, "
                                 "connect, chain, crosslink or tether", path,
                                 number, fields[5]);
      break;
    }
    if (ij[0] == ij[1]) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: j: a bond of bead %zu to itself",
                                 path, number, ij[0]);
      break;
    }
    if (net->n_bonds == lines_capacity) {
      size_t grown_capacity = lines_capacity ? 2 * lines_capacity : 64;
      size_t *grown = realloc(lines, grown_capacity * sizeof *grown);
      if (grown == NULL) {
        status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
        break;
      }
      lines = grown;
      lines_capacity = grown_capacity;
    }
    lines[net->n_bonds] = number;
    int s2 = shellbd_network_add_bond(net, ij[0], ij[1], rest, k, kind,
                                      origin);
    if (s2 != SHELLBD_OK)
      status = shellbd_error_set(err, s2 == SHELLBD_ENOMEM ? SHELLBD_ENOMEM
                                                           : SHELLBD_EFORMAT,
                                 "%s:%zu: bond not accepted (%s)", path,
                                 number, shellbd_strerror(s2));
  }
  if (status == SHELLBD_OK && got < 0)
    status = shellbd_line_error(err, got, path, number + 1);
  free(line);
  fclose(f);
  /* An empty list would make every bead a component of its own, and a
   * pair listed twice (i j, or j i) would double its stiffness: neither is
   * a shell (docs/formats.md). */
  if (status == SHELLBD_OK && net->n_bonds == 0)
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: no bonds: the list is empty (%zu beads "
                               "without bonds are no shell)", path, n);
  size_t earlier, later;
  int duplicate = status == SHELLBD_OK
                      ? shellbd_network_duplicate_bond(net, &earlier, &later)
                      : 0;
  if (duplicate < 0)
    status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  else if (duplicate > 0)
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: the pair %zu %zu is bonded already "
                               "(line %zu): a pair is bonded once", path,
                               lines[later], net->bond_i[later]
                               + (size_t) defaults->one_based,
                               net->bond_j[later] + (size_t) defaults->one_based,
                               lines[earlier]);
  free(lines);
  if (status == SHELLBD_OK && h.have_beads && h.beads != n)
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: beads: %zu, but the frame has %zu atoms",
                               path, h.beads, n);
  if (status == SHELLBD_OK && h.have_bonds && h.bonds != net->n_bonds)
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: bonds: the header says %zu, the list has "
                               "%zu", path, h.bonds, net->n_bonds);
  for (size_t s = 0; status == SHELLBD_OK && s < h.p.n_species; s++)
    if (s >= defaults->n_species && !h.species_set[s])
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s: species.%zu: missing", path, s);
  if (status == SHELLBD_OK && h.have_pole_min != h.have_pole_max)
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: %s: missing (the header sets only one "
                               "pole)", path,
                               h.have_pole_min ? "pole_max" : "pole_min");
  if (status == SHELLBD_OK && h.have_pole_min)
    h.p.poles_given = 1;
  if (status == SHELLBD_OK) {
    *defaults = h.p;
    shellbd_meta_free(net->meta);
    net->meta = h.meta;
    h.meta = NULL;
  }
  shellbd_meta_free(h.meta);
  return status;
}

int shellbd_import_network(const char *xyz_path, const char *bonds_path,
                           const shellbd_import_params *params,
                           shellbd_network **out, shellbd_error *err)
{
  *out = NULL;
  size_t n, line;
  double *r;
  char (*names)[32];
  int status = read_frame(xyz_path, params->frame, &n, &r, &names, &line, err);
  if (status != SHELLBD_OK)
    return status;
  shellbd_network *net = shellbd_network_alloc(n);
  if (net == NULL) {
    free(r);
    free(names);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory for %zu beads",
                             n);
  }
  memcpy(net->r, r, 3 * n * sizeof *r);
  shellbd_import_params p = *params;
  status = read_bond_list(bonds_path, n, r, &p, net, err);
  free(r);
  if (status == SHELLBD_OK) {
    net->n_species = p.n_species;
    memcpy(net->species_table, p.species, sizeof net->species_table);
    net->mixing = p.mixing;
    for (size_t i = 0; i < n && status == SHELLBD_OK; i++) {
      int found = -1;
      for (size_t s = 0; s < net->n_species; s++)
        if (strcmp(names[i], net->species_table[s].name) == 0)
          found = (int) s;
      if (found < 0)
        status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                   "%s:%zu: species: '%s' is not in the "
                                   "species table (%s%s)", xyz_path,
                                   line + 2 + i, names[i],
                                   net->species_table[0].name,
                                   net->n_species > 1 ? ", ..." : "");
      else
        net->species[i] = found;
    }
  }
  free(names);
  if (status == SHELLBD_OK) {
    if (p.poles_given) {
      net->pole_min = p.pole_min;
      net->pole_max = p.pole_max;
    } else {
      shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
    }
    status = shellbd_network_validate(net, err);
    if (status != SHELLBD_OK) {
      shellbd_error_prefix(err, bonds_path);
      status = SHELLBD_EFORMAT;
      if (err != NULL)
        err->status = status;
    }
  }
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    return status;
  }
  *out = net;
  return SHELLBD_OK;
}
