/* cli/cmd_info.c: `shellbd info`, a description of a network file as
 * "key: value" lines: size, degrees (shell and connectivity bonds),
 * components, poles, radius, the energy of Eq. 1 plus the bonds at zero
 * tension, species, mixing rule, the nucleus's polymer, cross-links and
 * tethers (shellbd/polymer.h), provenance and the file's metadata. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "common.h"

static const char cmd[] = "info";

static const struct option long_options[] = {
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(void)
{
  printf("usage: shellbd info shell.net\n"
         "\n"
         "Prints 'key: value' lines describing a network file: beads, bonds,\n"
         "mean/min/max degree (shell + connectivity bonds of shell beads),\n"
         "connectivity_bonds, components, poles, radius, mean_radius,\n"
         "energy, energy_bond, energy_repulsion (at zero tension, f0 a),\n"
         "species, mixing, polymer_beads, chain_bonds, crosslinks, tethers,\n"
         "polymer_rg (radius of gyration), polymer_max_radius (from the\n"
         "shell's centroid), seed, degree_histogram, then the file's\n"
         "metadata as meta.<key>.  Lengths in a.\n"
         "\n"
         "  -h, --help   this help (no other options)\n");
}

/* Mean distance of the shell beads from their centroid (a). */
static double mean_shell_radius(const shellbd_network *net)
{
  const size_t n = net->n_beads;
  const double *x = net->r, *y = net->r + n, *z = net->r + 2 * n;
  double c[3] = { 0.0, 0.0, 0.0 };
  size_t count = 0;
  for (size_t i = 0; i < n; i++) {
    if (net->species[i] != SHELLBD_SPECIES_SHELL)
      continue;
    c[0] += x[i];
    c[1] += y[i];
    c[2] += z[i];
    count++;
  }
  if (count == 0)
    return 0.0;
  for (int k = 0; k < 3; k++)
    c[k] /= (double) count;
  double sum = 0.0;
  for (size_t i = 0; i < n; i++)
    if (net->species[i] == SHELLBD_SPECIES_SHELL)
      sum += sqrt((x[i] - c[0]) * (x[i] - c[0]) + (y[i] - c[1]) * (y[i] - c[1])
                  + (z[i] - c[2]) * (z[i] - c[2]));
  return sum / (double) count;
}

static int print_degrees(const shellbd_network *net)
{
  size_t *degree = malloc(net->n_beads * sizeof *degree);
  if (degree == NULL)
    return cli_runtime_error(cmd, "out of memory");
  cli_network_stats s;
  if (cli_network_stats_compute(net, degree, &s) != SHELLBD_OK) {
    free(degree);
    return cli_runtime_error(cmd, "out of memory");
  }
  printf("beads: %zu\nbonds: %zu\nshell_beads: %zu\n", net->n_beads,
         net->n_bonds, s.shell_beads);
  printf("mean_degree: %.17g\nmin_degree: %zu\nmax_degree: %zu\n",
         s.mean_degree, s.min_degree, s.max_degree);
  printf("connectivity_bonds: %zu\ncomponents: %zu\n", s.connectivity_bonds,
         s.components);
  printf("degree_histogram:");
  for (size_t d = s.min_degree; d <= s.max_degree && s.shell_beads > 0; d++) {
    size_t count = 0;
    for (size_t i = 0; i < net->n_beads; i++)
      if (net->species[i] == SHELLBD_SPECIES_SHELL && degree[i] == d)
        count++;
    printf(" %zu:%zu", d, count);
  }
  putchar('\n');
  free(degree);
  return CLI_EXIT_OK;
}

static int print_energy(const shellbd_network *net)
{
  /* One evaluation: no skin is worth keeping. */
  shellbd_error err = { 0 };
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.0, &err);
  if (nl == NULL)
    return cli_runtime_error(cmd, "%s", err.message);
  shellbd_energy e;
  int status = shellbd_forces_compute(net, net->r, 0.0, nl, NULL, &e);
  shellbd_neighbours_free(nl);
  if (status != SHELLBD_OK)
    return cli_runtime_error(cmd, "energy: %s", shellbd_strerror(status));
  printf("energy: %.17g\nenergy_bond: %.17g\nenergy_repulsion: %.17g\n",
         e.total, e.bond, e.repulsion);
  return CLI_EXIT_OK;
}

static void print_species(const shellbd_network *net)
{
  printf("species:");
  for (size_t s = 0; s < net->n_species; s++) {
    size_t count = 0;
    for (size_t i = 0; i < net->n_beads; i++)
      if (net->species[i] == (int) s)
        count++;
    const shellbd_species *sp = &net->species_table[s];
    printf("%s %s (%zu beads, diameter %.17g, k_exc %.17g)",
           s == 0 ? "" : ",", sp->name, count, sp->diameter, sp->k_exc);
  }
  printf("\nmixing: %s\n", shellbd_network_mixing_name(net->mixing));
}

/* The nucleus's interior (all zero for an empty shell). */
static void print_polymer(const shellbd_network *net)
{
  shellbd_polymer_summary s;
  shellbd_polymer_summarize(net, net->r, &s);
  printf("polymer_beads: %zu\nchain_bonds: %zu\ncrosslinks: %zu\n"
         "tethers: %zu\npolymer_rg: %.17g\npolymer_max_radius: %.17g\n",
         s.polymer_beads, s.chain_bonds, s.crosslinks, s.tethers,
         s.radius_of_gyration, s.max_radius);
}

static void print_geometry(const shellbd_network *net)
{
  printf("poles: %zu %zu\n", net->pole_min, net->pole_max);
  double mean_radius = mean_shell_radius(net);
  const char *radius = shellbd_meta_get(net->meta, "radius");
  if (radius != NULL)
    printf("radius: %s\n", radius);
  else
    printf("radius: %.17g\n", mean_radius);
  printf("mean_radius: %.17g\n", mean_radius);
}

static void print_meta(const shellbd_network *net)
{
  const char *seed = shellbd_meta_get(net->meta, "seed");
  printf("seed: %s\n", seed != NULL ? seed : "unknown");
  for (size_t k = 0; k < shellbd_meta_count(net->meta); k++)
    printf("meta.%s: %s\n", shellbd_meta_key(net->meta, k),
           shellbd_meta_value(net->meta, k));
}

static int describe(const shellbd_network *net)
{
  int rc = print_degrees(net);
  if (rc != CLI_EXIT_OK)
    return rc;
  print_geometry(net);
  rc = print_energy(net);
  if (rc != CLI_EXIT_OK)
    return rc;
  print_species(net);
  print_polymer(net);
  print_meta(net);
  /* Write errors on stdout are caught by main's final ferror check. */
  return CLI_EXIT_OK;
}

int shellbd_cli_info(int argc, char **argv)
{
  /* no option but --help: no handler */
  int rc = cli_parse_options(cmd, argc, argv, ":h", long_options, print_help,
                             NULL, NULL);
  if (rc != CLI_EXIT_OK)
    return rc == CLI_EXIT_HELP ? CLI_EXIT_OK : rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the network file (see 'shellbd "
                           "info --help')");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_network_read(argv[optind], &net, &err);
  if (status != SHELLBD_OK)
    return status == SHELLBD_ENOMEM ? cli_runtime_error(cmd, "%s", err.message)
                                    : cli_usage_error(cmd, "%s", err.message);
  rc = describe(net);
  shellbd_network_free(net);
  return rc;
}
