/* tests/shellutil.h: model helpers shared by the force and neighbour-list
 * suites (check_forces, check_forces_merged, check_neighbours).  Static
 * inline, as testutil.h, so that each test program stays one file. */
#ifndef SHELLBD_SHELLUTIL_H
#define SHELLBD_SHELLUTIL_H

#include "shellbd.h"
#include "testutil.h"

/* A built shell at sigma = N / R^2 = 20, as the paper, with the
 * construction shortened to tau_build = 10 (instead of 100): the tests that
 * use it are about forces and neighbour search on a realistic compressed
 * shell, not about construction (check_build.c tests that), and full builds
 * would multiply their run time by ten (N = 2000: 0.8 s instead of 7 s). */
static inline shellbd_network *tu_short_shell(size_t n, unsigned long seed) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = n;
  p.radius = sqrt((double)n / 20.0);
  p.tau_build = 10.0;
  p.seed = seed;
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_shell(&p, &net, &err) == SHELLBD_OK, "%s",
                err.message);
  return net;
}

/* The largest single force term G (repulsion k c at d -> 0 for any species
 * pair, or a bond's k |d - l|) plus the load, to scale the round-off
 * tolerances of force comparisons. */
static inline double tu_largest_term(const shellbd_network *net,
                                     const double *r, double tension) {
  const size_t n = net->n_beads;
  double g = 0;
  for (size_t a = 0; a < net->n_species; a++)
    for (size_t b = 0; b < net->n_species; b++) {
      double k, c;
      shellbd_network_pair(net, (int)a, (int)b, &k, &c);
      g = fmax(g, k * c);
    }
  for (size_t b = 0; b < net->n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
           dz = r[2 * n + i] - r[2 * n + j];
    g = fmax(g, net->stiffness[b] *
                    fabs(sqrt(dx * dx + dy * dy + dz * dz) -
                         net->rest_length[b]));
  }
  return g + tension;
}

#endif
