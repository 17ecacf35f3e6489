/* degree_histogram.c: build a shell as in the paper's Methods and print
 * its degree histogram.
 *
 * The construction (shellbd/build.h): N beads at random on a sphere of
 * radius 2R, relaxed under the soft repulsion of Eq. 1,
 *   U = k_exc (r - a)^2 / 2  for r < a,
 * while the sphere shrinks to R; then every bead is bonded to at least z = 6
 * and at most z_max = 8 neighbours (rest length = separation at bonding),
 * and bonds are added until the network is one component.  The paper's
 * shells have sigma = N/R^2 = 20 and a mean degree <z> of about 6.5.
 *
 * Build: cc degree_histogram.c $(pkg-config --cflags --libs shellbd)
 * Units: lengths in bead diameters a, stiffnesses in f0/a. */
#include <stdio.h>
#include <stdlib.h>
#include <shellbd.h>

int main(void)
{
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = 100;
  p.radius = 2.24;      /* sigma = N/R^2 = 20 */
  p.seed = 3;
  p.tau_build = 10;     /* the paper's tau_1 is 100; 10 keeps this quick */

  printf("build: N = %zu, R = %g a, z = %d..%d, k_bond = %g f0/a, "
         "tau_build = %g, seed %lu\n", p.beads, p.radius, p.z, p.z_max,
         p.k_bond, p.tau_build, p.seed);

  shellbd_error err = { 0 };
  shellbd_network *net = NULL;
  if (shellbd_build_shell(&p, &net, &err) != SHELLBD_OK) {
    fprintf(stderr, "degree_histogram: %s\n", err.message);
    return 1;
  }

  /* Degrees over the shell's bonds and the connectivity bonds (the nucleus
   * would add chain, cross-link and tether bonds of other origins). */
  size_t *degree = malloc(net->n_beads * sizeof *degree);
  if (degree == NULL) {
    fprintf(stderr, "degree_histogram: out of memory\n");
    shellbd_network_free(net);
    return 1;
  }
  shellbd_network_degrees(net, (1u << SHELLBD_ORIGIN_SHELL)
                                   | (1u << SHELLBD_ORIGIN_CONNECT), degree);
  size_t histogram[16] = { 0 }, total = 0;
  for (size_t i = 0; i < net->n_beads; i++) {
    if (degree[i] < 16)
      histogram[degree[i]]++;
    total += degree[i];
  }
  size_t connect = 0;
  for (size_t b = 0; b < net->n_bonds; b++)
    connect += net->bond_origin[b] == SHELLBD_ORIGIN_CONNECT;

  size_t components = shellbd_network_components(net, NULL);
  if (components == 0) {
    fprintf(stderr, "degree_histogram: out of memory\n");
    free(degree);
    shellbd_network_free(net);
    return 1;
  }
  printf("beads %zu, bonds %zu (%zu for connectivity), components %zu\n",
         net->n_beads, net->n_bonds, connect, components);
  printf("mean degree %.4f (the paper: about 6.5)\n",
         (double) total / (double) net->n_beads);
  printf("degree  beads\n");
  for (size_t d = 0; d < 16; d++)
    if (histogram[d] > 0)
      printf("%6zu  %5zu\n", d, histogram[d]);
  printf("poles: beads %zu and %zu\n", net->pole_min, net->pole_max);

  free(degree);
  shellbd_network_free(net);
  return 0;
}
