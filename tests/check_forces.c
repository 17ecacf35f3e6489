/* tests/check_forces.c: forces.h and neighbours.h.
 *
 *  energy      hand-computed energies and forces of 2- and 3-bead
 *              configurations (Eq. 1, harmonic and pull bonds, the load),
 *              the contact and coincident-bead limits;
 *  gradient    f = -grad U: every force component against gsl_deriv_central
 *              of the total energy, on random overlapping configurations of
 *              two species under both mixing rules, with stretched and
 *              compressed harmonic bonds, pull bonds above and below their
 *              rest length and a pole tension; total force and torque;
 *  cells       cell-list forces and energies equal the all-pairs sums on
 *              built shells (N = 80, 250, 1000, 2000), over many small random
 *              moves, with skin 0 and 0.3; the Verlet criterion (rebuild only
 *              after a bead moved more than skin/2) keeps them equal;
 *  neighbours  the pair list against brute force, rebuild counting,
 *              invalidate, bad arguments and non-finite coordinates. */
#include <float.h>
#include <gsl/gsl_deriv.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_rng.h>
#include "shellbd.h"
#include "shellutil.h"
#include "testutil.h"

#define X(net, r, i) ((r)[(i)])
#define Y(net, r, i) ((r)[(net)->n_beads + (i)])
#define Z(net, r, i) ((r)[2 * (net)->n_beads + (i)])

static double dist(const shellbd_network *net, const double *r, size_t i,
                   size_t j) {
  double dx = X(net, r, i) - X(net, r, j), dy = Y(net, r, i) - Y(net, r, j),
         dz = Z(net, r, i) - Z(net, r, j);
  return sqrt(dx * dx + dy * dy + dz * dz);
}

static void set_bead(shellbd_network *net, size_t i, double x, double y,
                     double z) {
  net->r[i] = x;
  net->r[net->n_beads + i] = y;
  net->r[2 * net->n_beads + i] = z;
}

/* Species 0: diameter 1, k_exc 97.3; species 1: diameter 0.83, k_exc 213.7. */
static void two_species(shellbd_network *net, int mixing) {
  net->n_species = 2;
  net->species_table[0].diameter = 1.0;
  net->species_table[0].k_exc = 97.3;
  snprintf(net->species_table[1].name, sizeof net->species_table[1].name,
           "polymer");
  net->species_table[1].diameter = 0.83;
  net->species_table[1].k_exc = 213.7;
  net->mixing = mixing;
}

/* ---------------------------------------------------------------- energy */

/* Beads 0 and 1 (species 0) 0.7 apart along u = (2, 3, 6)/7, bonded by a
 * harmonic spring of rest 0.55 and stiffness 2.385 and by a pull bond of
 * rest 0.85 (slack: d < l); bead 2 (species 1) 0.8 from bead 0 along -x and
 * beyond contact of bead 1; poles 0 (min x) and 1 (max x), tension 3.71.
 *   repulsion 0-1: 97.3 (1 - 0.7)^2 / 2                   = 4.3785
 *   repulsion 0-2: k_02 (0.915 - 0.8)^2 / 2, contact (1 + 0.83)/2 = 0.915,
 *                  k_02 = 2 k0 k1/(k0 + k1) (CODE) or k0 k1/(k0 + k1) (PAPER)
 *   bond 0-1:      2.385 (0.7 - 0.55)^2 / 2                = 0.02683125
 *   pull 0-1:      0 (slack)
 *   load:          -3.71 (0.3 - 0.1)                      = -0.742. */
START_TEST(test_energy_by_hand) {
  const int mixing = _i;
  shellbd_network *net = shellbd_network_alloc(3);
  ck_assert_ptr_nonnull(net);
  two_species(net, mixing);
  net->species[2] = 1;
  set_bead(net, 0, 0.1, 0.2, 0.3);
  set_bead(net, 1, 0.3, 0.5, 0.9);
  set_bead(net, 2, -0.7, 0.2, 0.3);
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 0.55, 2.385,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 1, 0, 0.85, 50.0,
                                            SHELLBD_BOND_PULL,
                                            SHELLBD_ORIGIN_CHAIN), SHELLBD_OK);
  net->pole_min = 0;
  net->pole_max = 1;
  const double k0 = 97.3, k1 = 213.7, F = 3.71;
  const double k02 = (mixing == SHELLBD_MIXING_CODE ? 2.0 : 1.0) * k0 * k1 /
                     (k0 + k1);
  const double u[3] = {2.0 / 7, 3.0 / 7, 6.0 / 7};
  const double rep01 = 0.5 * k0 * 0.3 * 0.3;
  const double rep02 = 0.5 * k02 * 0.115 * 0.115;
  const double bond = 0.5 * 2.385 * 0.15 * 0.15;
  const double load = -F * 0.2;
  double f[9];
  shellbd_energy e;
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, F, NULL, f, &e),
                   SHELLBD_OK);
  /* The coordinates carry a relative error of ~eps, the distances of a few
   * eps; each energy and force is a product of a handful of such numbers, and
   * the overlaps (0.3, 0.115) are differences that amplify a relative error
   * of d by d/overlap <= 7.  So 64 eps relative is a safe bound. */
  const double rel = 64 * DBL_EPSILON;
  ck_assert_close(e.repulsion, rep01 + rep02, rel * (rep01 + rep02));
  ck_assert_close(e.bond, bond, rel * bond);
  ck_assert_close(e.load, load, rel * fabs(load));
  ck_assert_close(e.total, e.repulsion + e.bond + e.load,
                  4 * DBL_EPSILON * (e.repulsion + e.bond + fabs(e.load)));
  /* Bead 1: pushed along +u by 97.3 * 0.3, pulled back by 2.385 * 0.15,
   * plus +F x.  Bead 2: pushed along -x by k02 * 0.115.  Bead 0: the rest. */
  const double g01 = k0 * 0.3 - 2.385 * 0.15, g02 = k02 * 0.115;
  const double f1[3] = {g01 * u[0] + F, g01 * u[1], g01 * u[2]};
  const double f2[3] = {-g02, 0.0, 0.0};
  const double f0[3] = {-g01 * u[0] + g02 - F, -g01 * u[1], -g01 * u[2]};
  const double tolf = rel * 40.0;  /* forces are at most ~40 */
  for (int c = 0; c < 3; c++) {
    ck_assert_close(f[3 * c + 0], f0[c], tolf);
    ck_assert_close(f[3 * c + 1], f1[c], tolf);
    ck_assert_close(f[3 * c + 2], f2[c], tolf);
  }
  /* f may be NULL: energy only, the same numbers */
  shellbd_energy e2;
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, F, NULL, NULL, &e2),
                   SHELLBD_OK);
  /* the same sum, perhaps formed in another order: 4 eps of its terms */
  ck_assert_close(e2.total, e.total,
                  4 * DBL_EPSILON * (e.repulsion + e.bond + fabs(e.load)));
  /* the pull bond does act once stretched past its rest length: move bead 1
   * out to d = 0.7 * 1.5 = 1.05 > 0.85 (and beyond contact with bead 0) */
  for (int c = 0; c < 3; c++) net->r[3 * c + 1] = net->r[3 * c] + 1.05 * u[c];
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, NULL, f, &e),
                   SHELLBD_OK);
  const double b2 = 0.5 * 2.385 * 0.5 * 0.5 + 0.5 * 50.0 * 0.2 * 0.2;
  ck_assert_close(e.bond, b2, rel * b2);
  ck_assert_close(e.load, 0.0, 0.0);  /* F = 0: exactly 0 */
  shellbd_network_free(net);
}
END_TEST

/* At contact nothing; coincident beads: energy but no force. */
START_TEST(test_energy_limits) {
  shellbd_network *net = shellbd_network_alloc(2);
  ck_assert_ptr_nonnull(net);
  net->species_table[0].k_exc = 97.3;
  set_bead(net, 0, 0.25, -1.5, 2.0);
  set_bead(net, 1, 1.25, -1.5, 2.0);  /* exactly 1 = contact apart */
  double f[6];
  shellbd_energy e;
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, NULL, f, &e),
                   SHELLBD_OK);
  ck_assert(e.repulsion == 0.0);
  for (int k = 0; k < 6; k++) ck_assert(f[k] == 0.0);
  /* both at one point, plus a harmonic bond of rest 0.5 between them */
  set_bead(net, 1, 0.25, -1.5, 2.0);
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 0.5, 2.385,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, NULL, f, &e),
                   SHELLBD_OK);
  for (int k = 0; k < 6; k++)
    ck_assert_msg(f[k] == 0.0, "coincident beads: f[%d] = %g", k, f[k]);
  /* U = k_b l^2 / 2 + k_exc c^2 / 2 (d = 0 in both formulas of forces.h;
   * only the force lacks a direction); products of two or three numbers:
   * 4 eps relative */
  ck_assert_close(e.bond, 0.5 * 2.385 * 0.25, 4 * DBL_EPSILON * 2.385);
  ck_assert_close(e.repulsion, 0.5 * 97.3, 4 * DBL_EPSILON * 97.3);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_max_norm) {
  /* layout of network.h: x block, y block, z block.  |f_i| = 5, 7.25, sqrt 3 */
  const double f[9] = {3.0, 0.0, 1.0, 4.0, 0.0, 1.0, 0.0, -7.25, 1.0};
  /* |f| = sqrt of a sum of squares of exact values: a few roundings, 4 eps */
  ck_assert_close(shellbd_forces_max_norm(3, f), 7.25, 4 * DBL_EPSILON * 7.25);
  const double g[3] = {-0.0, 0.0, -2.385};
  ck_assert_close(shellbd_forces_max_norm(1, g), 2.385, 4 * DBL_EPSILON * 2.385);
}
END_TEST

/* -------------------------------------------------------------- gradient */

enum { FD_N = 14, FD_BONDS = 22 };

typedef struct {
  int overlaps, unlike_overlaps, stretched, compressed, pull_taut, pull_slack;
} fd_census;

/* A random configuration: 14 beads (9 of species 0, 5 of species 1) in a
 * cube of side 2.1, so that about a third of all pairs overlap; 22 bonds
 * between random pairs, alternately harmonic with rest length 0.7 d or 1.3 d
 * (stretched/compressed) and pull with rest 0.8 d (taut) or 1.25 d (slack).
 * Every pair distance stays >= 0.02 away from its contact distance and from
 * 0, and every bond length >= 20% from its rest length, so the energy is
 * smooth (C-infinity) within the finite-difference stencil, whose points
 * move one coordinate by at most h = 1e-4 (gsl_deriv_central only ever
 * shrinks its step). */
static shellbd_network *fd_network(unsigned long seed, int mixing,
                                   fd_census *census) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  shellbd_network *net = shellbd_network_alloc(FD_N);
  ck_assert_ptr_nonnull(net);
  two_species(net, mixing);
  for (size_t i = 9; i < FD_N; i++) net->species[i] = 1;
  for (;;) {
    for (size_t k = 0; k < 3 * FD_N; k++) net->r[k] = 2.1 * gsl_rng_uniform(rng);
    int ok = 1;
    memset(census, 0, sizeof *census);
    for (size_t i = 0; i < FD_N && ok; i++)
      for (size_t j = i + 1; j < FD_N && ok; j++) {
        double k, c, d = dist(net, net->r, i, j);
        shellbd_network_pair(net, net->species[i], net->species[j], &k, &c);
        if (d < 0.1 || fabs(d - c) < 0.02) ok = 0;
        if (d < c) {
          census->overlaps++;
          if (net->species[i] != net->species[j]) census->unlike_overlaps++;
        }
      }
    if (ok) break;
  }
  for (int b = 0; b < FD_BONDS; b++) {
    size_t i = gsl_rng_uniform_int(rng, FD_N), j;
    do j = gsl_rng_uniform_int(rng, FD_N); while (j == i);
    double d = dist(net, net->r, i, j);
    int pull = b % 2, longer = (b / 2) % 2;
    double rest = pull ? (longer ? 1.25 : 0.8) * d : (longer ? 1.3 : 0.7) * d;
    double k = 5.0 + 150.0 * gsl_rng_uniform(rng);
    ck_assert_int_eq(shellbd_network_add_bond(
                         net, i, j, rest, k,
                         pull ? SHELLBD_BOND_PULL : SHELLBD_BOND_HARMONIC,
                         pull ? SHELLBD_ORIGIN_CROSSLINK : SHELLBD_ORIGIN_SHELL),
                     SHELLBD_OK);
    if (pull) {
      if (longer) census->pull_slack++; else census->pull_taut++;
    } else {
      if (longer) census->compressed++; else census->stretched++;
    }
  }
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  gsl_rng_free(rng);
  return net;
}

typedef struct {
  const shellbd_network *net;
  double *r;
  size_t k;
  double tension;
} fd_params;

static double fd_energy(double x, void *params) {
  fd_params *p = params;
  double saved = p->r[p->k];
  p->r[p->k] = x;
  shellbd_energy e;
  int status = shellbd_forces_compute(p->net, p->r, p->tension, NULL, NULL, &e);
  p->r[p->k] = saved;
  ck_assert_int_eq(status, SHELLBD_OK);
  return e.total;
}

/* loop index: mixing rule (bit 0) and random seed (the rest) */
START_TEST(test_gradient) {
  const int mixing = _i % 2;
  const unsigned long seed = 2385 + (unsigned long)(_i / 2);
  fd_census census;
  shellbd_network *net = fd_network(seed, mixing, &census);
  /* the configuration exercises every term */
  ck_assert_int_ge(census.overlaps, 5);
  ck_assert_int_ge(census.unlike_overlaps, 1);
  ck_assert_int_ge(census.stretched, 1);
  ck_assert_int_ge(census.compressed, 1);
  ck_assert_int_ge(census.pull_taut, 1);
  ck_assert_int_ge(census.pull_slack, 1);
  const double F = 3.71;
  double f[3 * FD_N], r[3 * FD_N];
  shellbd_energy e;
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, F, NULL, f, &e),
                   SHELLBD_OK);
  ck_assert(e.bond > 0 && e.repulsion > 0 && e.load < 0);
  memcpy(r, net->r, sizeof r);
  fd_params p = {net, r, 0, F};
  gsl_function fn = {fd_energy, &p};
  double worst = 0.0;
  for (size_t k = 0; k < 3 * FD_N; k++) {
    p.k = k;
    double dU, abserr;
    gsl_deriv_central(&fn, r[k], 1e-4, &dU, &abserr);
    /* gsl_deriv_central returns an error estimate (truncation from the
     * difference of its h and h/2 rules, round-off from eps |U| / h), not a
     * bound: 10 abserr allows for that.  The analytic force carries its own
     * round-off, at most (#terms ~ 40) * eps * (largest term ~ 300) < 3e-12;
     * 1e-10 covers it with a wide margin. */
    double tol = 10 * abserr + 1e-10;
    ck_assert_msg(fabs(f[k] + dU) <= tol,
                  "seed %lu mixing %d coordinate %zu: f = %.12g, -dU/dx = "
                  "%.12g (+- %.3g)", seed, mixing, k, f[k], -dU, abserr);
    if (fabs(f[k] + dU) > worst) worst = fabs(f[k] + dU);
  }
  /* The check has teeth: the finite difference resolves the forces far
   * better than any plausible error (a wrong mixing factor changes a force
   * by ~10; scaling one bond force by 1 + 1e-4 is caught). */
  printf("gradient seed %lu mixing %d: max |f + dU/dx| = %.3g\n", seed, mixing,
         worst);
  ck_assert_double_lt(worst, 1e-5);
  shellbd_network_free(net);
}
END_TEST

/* Without load the pair and bond forces are equal and opposite and central:
 * sum_i f_i = 0 and sum_i r_i x f_i = 0 up to round-off.  The sums have
 * ~(2 * #pair terms + N) < 500 addends; the float sum of m terms errs by at
 * most m eps sum|terms| ~ 1e-13 sum|terms|, and sum|terms| is within a
 * small factor of sum_i |f_i| here (few near-cancelling forces), so
 * 1e-12 sum_i |f_i| (and 1e-12 sum_i |r_i||f_i| for the torque) is the
 * bound.  With a load F the total force still vanishes and the forces differ
 * from the unloaded ones by exactly -F x on pole_min and +F x on pole_max. */
START_TEST(test_total_force_torque) {
  const int mixing = _i % 2;
  fd_census census;
  shellbd_network *net = fd_network(4711 + (unsigned long)_i, mixing, &census);
  const size_t n = FD_N;
  double f[3 * FD_N], fl[3 * FD_N];
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, NULL, f, NULL),
                   SHELLBD_OK);
  double sum[3] = {0, 0, 0}, torque[3] = {0, 0, 0}, sabs = 0, srf = 0;
  for (size_t i = 0; i < n; i++) {
    double fi[3] = {f[i], f[n + i], f[2 * n + i]};
    double ri[3] = {net->r[i], net->r[n + i], net->r[2 * n + i]};
    for (int c = 0; c < 3; c++) sum[c] += fi[c];
    torque[0] += ri[1] * fi[2] - ri[2] * fi[1];
    torque[1] += ri[2] * fi[0] - ri[0] * fi[2];
    torque[2] += ri[0] * fi[1] - ri[1] * fi[0];
    double nf = sqrt(fi[0] * fi[0] + fi[1] * fi[1] + fi[2] * fi[2]);
    sabs += nf;
    srf += nf * sqrt(ri[0] * ri[0] + ri[1] * ri[1] + ri[2] * ri[2]);
  }
  ck_assert_double_gt(sabs, 10.0);  /* the forces are not trivially zero */
  for (int c = 0; c < 3; c++) {
    ck_assert_close(sum[c], 0.0, 1e-12 * sabs);
    ck_assert_close(torque[c], 0.0, 1e-12 * srf);
  }
  const double F = 2.385;
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, F, NULL, fl, NULL),
                   SHELLBD_OK);
  double sx = 0;
  for (size_t i = 0; i < n; i++) sx += fl[i];
  ck_assert_close(sx, 0.0, 1e-12 * (sabs + 2 * F));
  for (size_t i = 0; i < n; i++)
    for (int c = 0; c < 3; c++) {
      double expect = 0.0;
      if (c == 0 && i == net->pole_max) expect += F;
      if (c == 0 && i == net->pole_min) expect -= F;
      /* the load term may be added at any point of the accumulation, which
       * reorders a sum of <= ~40 terms of size <= G: 256 eps G as in
       * assert_same_as_all_pairs below */
      ck_assert_close(fl[c * n + i] - f[c * n + i], expect,
                      256 * DBL_EPSILON * tu_largest_term(net, net->r, F));
    }
  shellbd_network_free(net);
}
END_TEST

/* ----------------------------------------------------------------- cells */

/* Cell-list forces (from nl) and all-pairs forces at r agree.  The two sum
 * the same terms in different orders: a component has at most ~40 terms
 * (<= 8 bonds, the overlapping neighbours, the load) of size <= G, so they
 * differ by at most 2 * 40 * eps * G; 256 eps G leaves a factor 3.  The
 * energies are sums of m = (#listed pairs + #bonds) positive terms (plus the
 * load): they differ by at most 2 m eps (|U_b| + |U_r| + |U_l|). */
static void assert_same_as_all_pairs(const shellbd_network *net,
                                     const double *r, double tension,
                                     shellbd_neighbours *nl, const char *what,
                                     int step) {
  const size_t n3 = 3 * net->n_beads;
  double *f = malloc(n3 * sizeof *f), *g = malloc(n3 * sizeof *g);
  ck_assert(f != NULL && g != NULL);
  shellbd_energy e, eref;
  ck_assert_int_eq(shellbd_forces_compute(net, r, tension, nl, f, &e),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_forces_compute(net, r, tension, NULL, g, &eref),
                   SHELLBD_OK);
  const double tol = 256 * DBL_EPSILON * tu_largest_term(net, r, tension);
  for (size_t k = 0; k < n3; k++)
    ck_assert_msg(fabs(f[k] - g[k]) <= tol,
                  "%s step %d, N = %zu, component %zu: cell list %.17g, all "
                  "pairs %.17g", what, step, net->n_beads, k, f[k], g[k]);
  double m = (double)(shellbd_neighbours_count(nl) + net->n_bonds);
  double etol = 2 * m * DBL_EPSILON *
                (fabs(eref.bond) + fabs(eref.repulsion) + fabs(eref.load));
  ck_assert_close(e.repulsion, eref.repulsion, etol);
  ck_assert_close(e.bond, eref.bond, etol);
  ck_assert_close(e.load, eref.load, etol);
  ck_assert_close(e.total, eref.total, etol);
  free(f);
  free(g);
}

static const size_t cell_sizes[] = {80, 250, 1000, 2000};

/* Two species, the second larger than the first (diameter 1.37): the
 * neighbour list must reach the largest contact distance, not 1.  300 beads
 * in a box of side 6, 30 rounds of moves. */
START_TEST(test_cells_two_species) {
  enum { n = 300 };
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  two_species(net, _i);
  net->species_table[1].diameter = 1.37;
  net->species_table[1].k_exc = 50.0;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 31 + (unsigned long)_i);
  for (size_t k = 0; k < 3 * n; k++) net->r[k] = 6.0 * gsl_rng_uniform(rng);
  for (size_t i = 0; i < n; i += 3) net->species[i] = 1;
  for (size_t i = 0; i + 1 < n; i += 2)
    ck_assert_int_eq(shellbd_network_add_bond(net, i, i + 1, 0.9, 100.0,
                                              i % 4 ? SHELLBD_BOND_PULL
                                                    : SHELLBD_BOND_HARMONIC,
                                              SHELLBD_ORIGIN_CHAIN), SHELLBD_OK);
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  /* (1.37 + 1.37) / 2 is exact; 4 eps allows another evaluation */
  ck_assert_close(shellbd_network_max_contact(net), 1.37, 4 * DBL_EPSILON);
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.2, NULL);
  ck_assert_ptr_nonnull(nl);
  double *r = malloc(3 * n * sizeof *r);
  memcpy(r, net->r, 3 * n * sizeof *r);
  for (int s = 0; s < 30; s++) {
    assert_same_as_all_pairs(net, r, 1.3, nl, "two species", s);
    for (size_t k = 0; k < 3 * n; k++) r[k] += 0.03 * (gsl_rng_uniform(rng) - 0.5);
  }
  free(r);
  gsl_rng_free(rng);
  shellbd_neighbours_free(nl);
  shellbd_network_free(net);
}
END_TEST

/* loop index: shell size (index / 2) and skin 0 or 0.3 (index % 2) */
START_TEST(test_cells_match_all_pairs) {
  const size_t n = cell_sizes[_i / 2];
  const double skin = (_i % 2) ? 0.3 : 0.0;
  shellbd_network *net = tu_short_shell(n, 57 + (unsigned long)_i);
  /* the shell is compressed: many overlapping pairs, so the comparison has
   * content */
  shellbd_energy e;
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, NULL, NULL, &e),
                   SHELLBD_OK);
  ck_assert_double_gt(e.repulsion, 0.0);
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, skin, NULL);
  ck_assert_ptr_nonnull(nl);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1000 + (unsigned long)_i);
  double *r = malloc(3 * n * sizeof *r);
  memcpy(r, net->r, 3 * n * sizeof *r);
  const int steps = 40;
  const double tension = 2.385;
  for (int s = 0; s < steps; s++) {
    assert_same_as_all_pairs(net, r, tension, nl, skin > 0 ? "skin 0.3" : "skin 0",
                             s);
    /* small random moves, uniform in [-0.02, 0.02]^3 per bead */
    for (size_t k = 0; k < 3 * n; k++) r[k] += 0.04 * (gsl_rng_uniform(rng) - 0.5);
  }
  size_t rebuilds = shellbd_neighbours_rebuilds(nl);
  if (skin == 0.0) {
    ck_assert_uint_eq(rebuilds, (size_t)steps);  /* every update */
  } else {
    /* after ~10 moves some bead has gone skin/2 = 0.15: the list was both
     * kept and rebuilt over the run */
    ck_assert_uint_gt(rebuilds, 1);
    ck_assert_uint_lt(rebuilds, (size_t)steps / 2);
  }
  free(r);
  gsl_rng_free(rng);
  shellbd_neighbours_free(nl);
  shellbd_network_free(net);
}
END_TEST

/* Moves below skin/2 keep the list, and the kept list is still complete. */
START_TEST(test_skin_keeps_list) {
  shellbd_network *net = tu_short_shell(250, 91);
  const size_t n = net->n_beads;
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.3, NULL);
  ck_assert_ptr_nonnull(nl);
  double *r = malloc(3 * n * sizeof *r), *dir = malloc(3 * n * sizeof *dir);
  memcpy(r, net->r, 3 * n * sizeof *r);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 17);
  for (size_t i = 0; i < n; i++) {  /* a random unit direction per bead */
    double v[3], norm;
    do {
      norm = 0;
      for (int c = 0; c < 3; c++) {
        v[c] = 2 * gsl_rng_uniform(rng) - 1;
        norm += v[c] * v[c];
      }
    } while (norm > 1 || norm < 1e-6);
    for (int c = 0; c < 3; c++) dir[c * n + i] = v[c] / sqrt(norm);
  }
  assert_same_as_all_pairs(net, r, 0.0, nl, "start", 0);
  size_t built = shellbd_neighbours_rebuilds(nl);
  ck_assert_uint_eq(built, 1);
  /* two moves of 0.07 along the same direction: every bead 0.14 < 0.15 */
  for (int s = 1; s <= 2; s++) {
    for (size_t k = 0; k < 3 * n; k++) r[k] += 0.07 * dir[k];
    assert_same_as_all_pairs(net, r, 0.0, nl, "below skin/2", s);
    ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), built);
  }
  /* a third: 0.21 > 0.15, the list must be rebuilt */
  for (size_t k = 0; k < 3 * n; k++) r[k] += 0.07 * dir[k];
  assert_same_as_all_pairs(net, r, 0.0, nl, "above skin/2", 3);
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), built + 1);
  free(r);
  free(dir);
  gsl_rng_free(rng);
  shellbd_neighbours_free(nl);
  shellbd_network_free(net);
}
END_TEST

/* The adversarial pairs of the Verlet criterion, cutoff 1, skin 0.3:
 *  - A, B 1.31 apart (not listed: > 1.3) each move 0.16 toward the other:
 *    0.99 apart, overlapping.  Each moved more than skin/2 (but less than
 *    skin), so the list must be rebuilt and the overlap found; a criterion of
 *    "moved more than skin" would miss it.
 *  - C, D 1.29 apart (listed) each move 0.149 toward the other: 0.992 apart,
 *    overlapping; nobody moved more than skin/2, the kept list has the pair. */
START_TEST(test_skin_adversarial) {
  shellbd_network *net = shellbd_network_alloc(6);
  ck_assert_ptr_nonnull(net);
  set_bead(net, 0, 0.0, 0.0, 0.0);     /* A */
  set_bead(net, 1, 1.31, 0.0, 0.0);    /* B */
  set_bead(net, 2, 0.0, 4.0, 0.0);     /* C */
  set_bead(net, 3, 0.0, 4.0, 1.29);    /* D */
  set_bead(net, 4, 6.0, -3.0, 5.0);    /* far away: a large bounding box */
  set_bead(net, 5, -4.0, 7.0, -2.0);
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.3, NULL);
  ck_assert_ptr_nonnull(nl);
  double r[18], f[18];
  memcpy(r, net->r, sizeof r);
  shellbd_energy e;
  ck_assert_int_eq(shellbd_forces_compute(net, r, 0.0, nl, f, &e), SHELLBD_OK);
  ck_assert(e.repulsion == 0.0);
  size_t built = shellbd_neighbours_rebuilds(nl);
  /* C and D: 0.149 each, no rebuild, overlap found */
  r[6 * 2 + 2] += 0.149;  /* z of C */
  r[6 * 2 + 3] -= 0.149;  /* z of D */
  ck_assert_int_eq(shellbd_forces_compute(net, r, 0.0, nl, f, &e), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), built);
  /* species 0 has the default k_exc 100 and diameter 1: overlap 0.008.
   * The distance carries an absolute error of a few eps (~1e-15), which
   * changes the energy by k * overlap * 1e-15 ~ 1e-15: tolerance 1e-13. */
  ck_assert_close(e.repulsion, 0.5 * 100 * 0.008 * 0.008, 1e-13);
  assert_same_as_all_pairs(net, r, 0.0, nl, "listed pair", 1);
  /* A and B: 0.16 each, must rebuild and see the new overlap */
  r[0] += 0.16;
  r[1] -= 0.16;
  ck_assert_int_eq(shellbd_forces_compute(net, r, 0.0, nl, f, &e), SHELLBD_OK);
  ck_assert_uint_gt(shellbd_neighbours_rebuilds(nl), built);
  ck_assert_close(e.repulsion,
                  0.5 * 100 * 0.008 * 0.008 + 0.5 * 100 * 0.01 * 0.01, 1e-13);
  assert_same_as_all_pairs(net, r, 0.0, nl, "unlisted pair", 2);
  shellbd_neighbours_free(nl);
  shellbd_network_free(net);
}
END_TEST

/* ------------------------------------------------------------ neighbours */

/* Every pair closer than cutoff + skin is listed exactly once with i < j. */
static void assert_list_complete(size_t n, const double *r, double reach,
                                 const shellbd_neighbours *nl) {
  size_t count = shellbd_neighbours_count(nl);
  const size_t *a = shellbd_neighbours_first(nl), *b = shellbd_neighbours_second(nl);
  char *seen = calloc(n * n, 1);
  ck_assert_ptr_nonnull(seen);
  for (size_t k = 0; k < count; k++) {
    ck_assert_uint_lt(a[k], b[k]);
    ck_assert_uint_lt(b[k], n);
    ck_assert_msg(!seen[a[k] * n + b[k]], "pair %zu %zu twice", a[k], b[k]);
    seen[a[k] * n + b[k]] = 1;
  }
  size_t close_pairs = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
             dz = r[2 * n + i] - r[2 * n + j];
      if (sqrt(dx * dx + dy * dy + dz * dz) < reach) {
        close_pairs++;
        ck_assert_msg(seen[i * n + j], "pair %zu %zu at %g not listed", i, j,
                      sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
  ck_assert_uint_gt(close_pairs, 0);
  free(seen);
}

START_TEST(test_neighbours_brute_force) {
  enum { n = 300 };
  static double r[3 * n];
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2385);
  /* three geometries: a cube, a plane (zero thickness in z) and a cluster
   * with one bead far away (a bounding box much larger than the cluster) */
  for (int geometry = 0; geometry < 3; geometry++) {
    for (size_t k = 0; k < 3 * n; k++) r[k] = 6.3 * gsl_rng_uniform(rng) - 1.1;
    if (geometry == 1)
      for (size_t i = 0; i < n; i++) r[2 * n + i] = 0.37;
    if (geometry == 2) {
      r[n - 1] = 40.0;
      r[2 * n - 1] = -40.0;
      r[3 * n - 1] = 40.0;
    }
    for (int pass = 0; pass < 2; pass++) {
      const double cutoff = 1.1, skin = pass ? 0.25 : 0.0;
      shellbd_neighbours *nl = shellbd_neighbours_alloc(n, cutoff, skin, NULL);
      ck_assert_ptr_nonnull(nl);
      ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_OK);
      ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), 1);
      assert_list_complete(n, r, cutoff + skin, nl);
      shellbd_neighbours_free(nl);
    }
  }
  gsl_rng_free(rng);
}
END_TEST

START_TEST(test_neighbours_rebuilds) {
  enum { n = 50 };
  double r[3 * n];
  for (size_t k = 0; k < 3 * n; k++) r[k] = 0.137 * (double)((k * 7919) % 31);
  shellbd_neighbours *nl = shellbd_neighbours_alloc(n, 1.0, 0.0, NULL);
  ck_assert_ptr_nonnull(nl);
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), 0);
  for (int k = 1; k <= 5; k++) {
    ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_OK);
    ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), (size_t)k);
  }
  shellbd_neighbours_free(nl);
  nl = shellbd_neighbours_alloc(n, 1.0, 0.4, NULL);
  ck_assert_ptr_nonnull(nl);
  ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_OK);
  ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), 1);  /* nothing moved */
  shellbd_neighbours_invalidate(nl);
  ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), 2);
  /* one bead moves 0.21 > skin/2 = 0.2 */
  r[n + 7] += 0.21;
  ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), 3);
  /* non-finite coordinates */
  r[2 * n + 3] = NAN;
  ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_EBLOWUP);
  r[2 * n + 3] = INFINITY;
  shellbd_neighbours_invalidate(nl);
  ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_EBLOWUP);
  shellbd_neighbours_free(nl);
  shellbd_neighbours_free(NULL);
}
END_TEST

START_TEST(test_neighbours_bad_args) {
  ck_assert_ptr_null(shellbd_neighbours_alloc(10, 0.0, 0.3, NULL));
  ck_assert_ptr_null(shellbd_neighbours_alloc(10, -1.0, 0.3, NULL));
  ck_assert_ptr_null(shellbd_neighbours_alloc(10, NAN, 0.3, NULL));
  ck_assert_ptr_null(shellbd_neighbours_alloc(10, INFINITY, 0.3, NULL));
  ck_assert_ptr_null(shellbd_neighbours_alloc(10, 1.0, -0.1, NULL));
  ck_assert_ptr_null(shellbd_neighbours_alloc(10, 1.0, NAN, NULL));
  shellbd_neighbours *nl = shellbd_neighbours_alloc(10, 1.0, 0.0, NULL);
  ck_assert_ptr_nonnull(nl);
  shellbd_neighbours_free(nl);
  /* forces over a neighbour list see a non-finite coordinate */
  shellbd_network *net = shellbd_network_alloc(3);
  set_bead(net, 0, 0.1, 0.2, 0.3);
  set_bead(net, 1, 0.5, 0.2, 0.3);
  set_bead(net, 2, NAN, 0.2, 0.3);
  nl = shellbd_forces_neighbours_alloc(net, 0.3, NULL);
  ck_assert_ptr_nonnull(nl);
  double f[9];
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, nl, f, NULL),
                   SHELLBD_EBLOWUP);
  shellbd_neighbours_free(nl);
  ck_assert_ptr_null(shellbd_forces_neighbours_alloc(net, -0.3, NULL));
  /* the reason is named (the _alloc convention, status.h), not reported
   * as a lack of memory */
  shellbd_error err = { 0 };
  ck_assert_ptr_null(shellbd_forces_neighbours_alloc(net, -0.3, &err));
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "skin") != NULL, "%s", err.message);
  err = (shellbd_error) { 0 };
  ck_assert_ptr_null(shellbd_neighbours_alloc(10, NAN, 0.3, &err));
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "cutoff") != NULL, "%s", err.message);
  shellbd_network_free(net);
}
END_TEST

static Suite *forces_suite(void) {
  Suite *s = suite_create("forces");
  TCase *tc = tcase_create("energy");
  tcase_add_loop_test(tc, test_energy_by_hand, 0, 2);
  tcase_add_test(tc, test_energy_limits);
  tcase_add_test(tc, test_max_norm);
  suite_add_tcase(s, tc);

  tc = tcase_create("gradient");
  tcase_set_timeout(tc, 20);
  tcase_add_loop_test(tc, test_gradient, 0, 6);
  tcase_add_loop_test(tc, test_total_force_torque, 0, 4);
  suite_add_tcase(s, tc);

  tc = tcase_create("cells");
  /* each case builds a shell (tau_build = 10; ~10 s for N = 2000) */
  tcase_set_timeout(tc, 120);
  tcase_add_loop_test(tc, test_cells_match_all_pairs, 0,
                      2 * (int)(sizeof cell_sizes / sizeof cell_sizes[0]));
  tcase_add_loop_test(tc, test_cells_two_species, 0, 2);
  tcase_add_test(tc, test_skin_keeps_list);
  tcase_add_test(tc, test_skin_adversarial);
  suite_add_tcase(s, tc);

  tc = tcase_create("neighbours");
  tcase_set_timeout(tc, 20);
  tcase_add_test(tc, test_neighbours_brute_force);
  tcase_add_test(tc, test_neighbours_rebuilds);
  tcase_add_test(tc, test_neighbours_bad_args);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(forces_suite()); }
