/* tests/check_forces_merged.c: the BD step's fast path (src/forces_merged.h)
 * against the reference sum of forces.h.
 *
 *  reference  forces and energies equal the all-pairs sum to round-off on
 *             built shells (N = 250, 1000; skin 0 and 0.3) over many small
 *             random moves, and on two species with pull and harmonic
 *             bonds; the pair pass holds exactly the list less the bonded
 *             pairs;
 *  schedule   the fast path's bits do not depend on the skin or the
 *             rebuild schedule;
 *  bonds      the bonded pairs follow the bonds (added, moved, repeated:
 *             the reference's bits);
 *  errors     bad skin, bad bonds, another network's size, non-finite
 *             coordinates. */
#include <float.h>
#include <gsl/gsl_rng.h>
#include "shellbd.h"
#include "forces_merged.h"
#include "shellutil.h"
#include "testutil.h"

static double dist(const shellbd_network *net, const double *r, size_t i,
                   size_t j) {
  size_t n = net->n_beads;
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
         dz = r[2 * n + i] - r[2 * n + j];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

static shellbd_forces_merged *merged_alloc(const shellbd_network *net,
                                           double skin) {
  shellbd_error err = {0};
  shellbd_forces_merged *m = shellbd_forces_merged_alloc(net, skin, &err);
  ck_assert_msg(m != NULL, "%s", err.message);
  return m;
}

/* Fast-path and all-pairs forces at r agree.  The two sum the same terms
 * in different orders, and the fast path adds the two terms of a bonded
 * pair in contact as one: a component has at most ~40 terms (<= 8 bonds,
 * the overlapping neighbours, the load) of size <= G, so they differ by at
 * most 2 * 40 * eps * G; 256 eps G leaves a factor 3.  The energies are
 * sums of m positive terms (the pair pass's, the bonds' and each bond's
 * repulsion term: m = pairs + 2 bonds), plus the load: they differ by at
 * most 2 m eps (|U_b| + |U_r| + |U_l|).  A pair's repulsion counted twice
 * or not at all is an error of a whole term, far beyond both. */
static void assert_same_as_all_pairs(const shellbd_network *net,
                                     const double *r, double tension,
                                     shellbd_forces_merged *m,
                                     const char *what, int step) {
  const size_t n3 = 3 * net->n_beads;
  double *f = malloc(n3 * sizeof *f), *g = malloc(n3 * sizeof *g);
  ck_assert(f != NULL && g != NULL);
  shellbd_energy e, eref;
  ck_assert_int_eq(shellbd_forces_merged_compute(m, net, r, tension, f, &e),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_forces_compute(net, r, tension, NULL, g, &eref),
                   SHELLBD_OK);
  const double tol = 256 * DBL_EPSILON * tu_largest_term(net, r, tension);
  for (size_t k = 0; k < n3; k++)
    ck_assert_msg(fabs(f[k] - g[k]) <= tol,
                  "%s step %d, N = %zu, component %zu: fast path %.17g, all "
                  "pairs %.17g", what, step, net->n_beads, k, f[k], g[k]);
  double terms = (double)(shellbd_forces_merged_pairs(m) + 2 * net->n_bonds);
  double etol = 2 * terms * DBL_EPSILON *
                (fabs(eref.bond) + fabs(eref.repulsion) + fabs(eref.load));
  ck_assert_close(e.repulsion, eref.repulsion, etol);
  ck_assert_close(e.bond, eref.bond, etol);
  ck_assert_close(e.load, eref.load, etol);
  ck_assert_close(e.total, eref.total, etol);
  /* without the energy: the same forces, bit for bit */
  ck_assert_int_eq(shellbd_forces_merged_compute(m, net, r, tension, g, NULL),
                   SHELLBD_OK);
  ck_assert_mem_eq(f, g, n3 * sizeof *f);
  free(f);
  free(g);
}

/* Whether i and j are joined by a bond of net (by a search of the bond
 * list, independent of the workspace's rows). */
static int bonded(const shellbd_network *net, size_t i, size_t j) {
  for (size_t b = 0; b < net->n_bonds; b++)
    if ((net->bond_i[b] == i && net->bond_j[b] == j)
        || (net->bond_i[b] == j && net->bond_j[b] == i))
      return 1;
  return 0;
}

/* The pair pass of the last evaluation holds the list less its bonded
 * pairs: as many pairs as the list has unbonded ones. */
static void assert_pairs_unbonded(const shellbd_network *net,
                                  shellbd_forces_merged *m) {
  shellbd_neighbours *nl = shellbd_forces_merged_neighbours(m);
  size_t count = shellbd_neighbours_count(nl), unbonded = 0;
  const size_t *a = shellbd_neighbours_first(nl);
  const size_t *b = shellbd_neighbours_second(nl);
  for (size_t k = 0; k < count; k++)
    unbonded += !bonded(net, a[k], b[k]);
  ck_assert(shellbd_forces_merged_merging(m));
  ck_assert_uint_eq(shellbd_forces_merged_pairs(m), unbonded);
  /* the merge has content: bonded pairs left the pair pass */
  ck_assert_uint_lt(unbonded, count);
}

/* ------------------------------------------------------------- reference */

static const size_t shell_sizes[] = {250, 1000};

/* loop index: shell size (index / 2) and skin 0 or 0.3 (index % 2) */
START_TEST(test_shell_matches_all_pairs) {
  const size_t n = shell_sizes[_i / 2];
  const double skin = (_i % 2) ? 0.3 : 0.0;
  shellbd_network *net = tu_short_shell(n, 157 + (unsigned long)_i);
  shellbd_forces_merged *m = merged_alloc(net, skin);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2000 + (unsigned long)_i);
  double *r = malloc(3 * n * sizeof *r);
  memcpy(r, net->r, 3 * n * sizeof *r);
  for (int s = 0; s < 30; s++) {
    assert_same_as_all_pairs(net, r, 2.385, m, skin > 0 ? "skin 0.3" : "skin 0",
                             s);
    if (s % 10 == 0)
      assert_pairs_unbonded(net, m);
    /* small random moves, uniform in [-0.02, 0.02]^3 per bead */
    for (size_t k = 0; k < 3 * n; k++) r[k] += 0.04 * (gsl_rng_uniform(rng) - 0.5);
  }
  free(r);
  gsl_rng_free(rng);
  shellbd_forces_merged_free(m);
  shellbd_network_free(net);
}
END_TEST

/* Two species (the second of diameter 1.37 and k_exc 50), 300 beads in a
 * box of side 6, harmonic and pull bonds on every other pair, under both
 * mixing rules; 30 rounds of moves. */
START_TEST(test_two_species) {
  enum { n = 300 };
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  net->n_species = 2;
  net->species_table[0].k_exc = 97.3;
  snprintf(net->species_table[1].name, sizeof net->species_table[1].name,
           "polymer");
  net->species_table[1].diameter = 1.37;
  net->species_table[1].k_exc = 50.0;
  net->mixing = _i ? SHELLBD_MIXING_PAPER : SHELLBD_MIXING_CODE;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 41 + (unsigned long)_i);
  for (size_t k = 0; k < 3 * n; k++) net->r[k] = 6.0 * gsl_rng_uniform(rng);
  for (size_t i = 0; i < n; i += 3) net->species[i] = 1;
  for (size_t i = 0; i + 1 < n; i += 2)
    ck_assert_int_eq(shellbd_network_add_bond(net, i, i + 1, 0.9, 100.0,
                                              i % 4 ? SHELLBD_BOND_PULL
                                                    : SHELLBD_BOND_HARMONIC,
                                              SHELLBD_ORIGIN_CHAIN), SHELLBD_OK);
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  shellbd_forces_merged *m = merged_alloc(net, 0.2);
  double *r = malloc(3 * n * sizeof *r);
  memcpy(r, net->r, 3 * n * sizeof *r);
  for (int s = 0; s < 30; s++) {
    assert_same_as_all_pairs(net, r, 1.3, m, "two species", s);
    for (size_t k = 0; k < 3 * n; k++) r[k] += 0.03 * (gsl_rng_uniform(rng) - 0.5);
  }
  ck_assert(shellbd_forces_merged_merging(m));
  free(r);
  gsl_rng_free(rng);
  shellbd_forces_merged_free(m);
  shellbd_network_free(net);
}
END_TEST

/* -------------------------------------------------------------- schedule */

/* Skins 0, 0.1, 0.3 and 1 rebuild their lists at different steps; the
 * forces and energies of the fast path are the same bits at every step. */
START_TEST(test_skin_independent_bits) {
  shellbd_network *net = tu_short_shell(250, 201);
  const size_t n = net->n_beads;
  static const double skins[] = {0.0, 0.1, 0.3, 1.0};
  enum { n_skins = sizeof skins / sizeof skins[0] };
  shellbd_forces_merged *m[n_skins];
  for (int s = 0; s < n_skins; s++) m[s] = merged_alloc(net, skins[s]);
  double *r = malloc(3 * n * sizeof *r), *f0 = malloc(3 * n * sizeof *f0),
         *f = malloc(3 * n * sizeof *f);
  ck_assert(r != NULL && f0 != NULL && f != NULL);
  memcpy(r, net->r, 3 * n * sizeof *r);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2385);
  for (int step = 0; step < 40; step++) {
    shellbd_energy e0, e;
    ck_assert_int_eq(shellbd_forces_merged_compute(m[0], net, r, 0.7, f0, &e0),
                     SHELLBD_OK);
    for (int s = 1; s < n_skins; s++) {
      ck_assert_int_eq(shellbd_forces_merged_compute(m[s], net, r, 0.7, f, &e),
                       SHELLBD_OK);
      ck_assert_mem_eq(f, f0, 3 * n * sizeof *f);
      ck_assert_mem_eq(&e, &e0, sizeof e);
    }
    for (size_t k = 0; k < 3 * n; k++) r[k] += 0.03 * (gsl_rng_uniform(rng) - 0.5);
  }
  /* the schedules differed: skin 0 rebuilt at every step, skin 1 rarely */
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(
                        shellbd_forces_merged_neighbours(m[0])), 40);
  ck_assert_uint_lt(shellbd_neighbours_rebuilds(
                        shellbd_forces_merged_neighbours(m[n_skins - 1])), 20);
  gsl_rng_free(rng);
  free(r);
  free(f0);
  free(f);
  for (int s = 0; s < n_skins; s++) shellbd_forces_merged_free(m[s]);
  shellbd_network_free(net);
}
END_TEST

/* ----------------------------------------------------------------- bonds */

/* The bonded pairs follow the bonds.  A bond added between two beads in
 * contact, or a bond moved in place to such a pair, would have its pair's
 * repulsion counted twice (bond pass and pair pass) by stale bonded pairs:
 * an error of a whole repulsion term, far beyond the round-off tolerance
 * of assert_same_as_all_pairs.  Two bonds on one pair: the reference path,
 * whose bits are those of shellbd_forces_compute on a list. */
START_TEST(test_follows_bonds) {
  shellbd_network *net = tu_short_shell(250, 77);
  const size_t n = net->n_beads;
  shellbd_forces_merged *m = merged_alloc(net, 0.3);
  shellbd_neighbours *plain = shellbd_forces_neighbours_alloc(net, 0.3, NULL);
  ck_assert_ptr_nonnull(plain);
  assert_same_as_all_pairs(net, net->r, 0.0, m, "as built", 0);
  /* two non-bonded pairs in contact */
  ck_assert_int_eq(shellbd_neighbours_update(plain, net->r), SHELLBD_OK);
  const size_t *a = shellbd_neighbours_first(plain);
  const size_t *b = shellbd_neighbours_second(plain);
  size_t found = 0, pair_i[2] = {0, 0}, pair_j[2] = {0, 0};
  for (size_t k = 0; k < shellbd_neighbours_count(plain) && found < 2; k++)
    if (dist(net, net->r, a[k], b[k]) < 1.0 && !bonded(net, a[k], b[k])
        && (found == 0 || a[k] != pair_i[0])) {
      pair_i[found] = a[k];
      pair_j[found] = b[k];
      found++;
    }
  ck_assert_uint_eq(found, 2);
  ck_assert_int_eq(shellbd_network_add_bond(net, pair_i[0], pair_j[0], 1.0,
                                            10.0, SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  assert_same_as_all_pairs(net, net->r, 0.0, m, "bond added", 1);
  assert_pairs_unbonded(net, m);
  /* its second bead replaced in place by a bead it is not bonded to, out
   * of contact: stale bonded pairs would leave out the first pair's
   * repulsion */
  size_t other = 0;
  do
    other = (other + 1) % n;
  while (other == pair_i[0] || bonded(net, pair_i[0], other));
  net->bond_j[net->n_bonds - 1] = other;
  assert_same_as_all_pairs(net, net->r, 0.0, m, "bead replaced", 2);
  /* the new bond moved in place to the second pair, its beads swapped */
  net->bond_i[net->n_bonds - 1] = pair_j[1];
  net->bond_j[net->n_bonds - 1] = pair_i[1];
  assert_same_as_all_pairs(net, net->r, 0.0, m, "bond moved", 3);
  assert_pairs_unbonded(net, m);
  /* a second bond on that pair: the reference path's bits */
  ck_assert_int_eq(shellbd_network_add_bond(net, pair_i[1], pair_j[1], 0.8,
                                            5.0, SHELLBD_BOND_PULL,
                                            SHELLBD_ORIGIN_CHAIN), SHELLBD_OK);
  double *f = malloc(3 * n * sizeof *f), *g = malloc(3 * n * sizeof *g);
  ck_assert(f != NULL && g != NULL);
  shellbd_energy e, eplain;
  ck_assert_int_eq(shellbd_forces_merged_compute(m, net, net->r, 0.0, f, &e),
                   SHELLBD_OK);
  ck_assert(!shellbd_forces_merged_merging(m));
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, plain, g, &eplain),
                   SHELLBD_OK);
  ck_assert_mem_eq(f, g, 3 * n * sizeof *f);
  ck_assert_mem_eq(&e, &eplain, sizeof e);
  ck_assert_uint_eq(shellbd_forces_merged_pairs(m),
                    shellbd_neighbours_count(plain));
  /* and the repeat removed again: merging once more */
  net->n_bonds--;
  assert_same_as_all_pairs(net, net->r, 0.0, m, "repeat removed", 4);
  assert_pairs_unbonded(net, m);
  free(f);
  free(g);
  shellbd_forces_merged_free(m);
  shellbd_neighbours_free(plain);
  shellbd_network_free(net);
}
END_TEST

/* ---------------------------------------------------------------- errors */

START_TEST(test_errors) {
  shellbd_network *net = shellbd_network_alloc(4);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < 4; i++) {
    net->r[i] = 0.7 * (double)i;
    net->r[4 + i] = 0.1;
    net->r[8 + i] = -0.3;
  }
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 0.7, 2.385,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  shellbd_error err = {0};
  ck_assert_ptr_null(shellbd_forces_merged_alloc(net, -0.1, &err));
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  ck_assert_ptr_null(shellbd_forces_merged_alloc(net, NAN, &err));
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  /* a bond of a bead to itself, and one beyond the network */
  net->bond_j[0] = 0;
  ck_assert_ptr_null(shellbd_forces_merged_alloc(net, 0.3, &err));
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  ck_assert(strstr(err.message, "bonded pairs") != NULL);
  net->bond_j[0] = 4;
  ck_assert_ptr_null(shellbd_forces_merged_alloc(net, 0.3, &err));
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  net->bond_j[0] = 1;
  shellbd_forces_merged *m = merged_alloc(net, 0.3);
  double f[12];
  ck_assert_int_eq(shellbd_forces_merged_compute(m, net, net->r, 0.0, f, NULL),
                   SHELLBD_OK);
  /* the same bad bond made after the allocation */
  net->bond_i[0] = 7;
  ck_assert_int_eq(shellbd_forces_merged_compute(m, net, net->r, 0.0, f, NULL),
                   SHELLBD_EINVAL);
  net->bond_i[0] = 0;
  /* a non-finite coordinate */
  net->r[6] = NAN;
  ck_assert_int_eq(shellbd_forces_merged_compute(m, net, net->r, 0.0, f, NULL),
                   SHELLBD_EBLOWUP);
  net->r[6] = 0.1;
  /* a network of another size */
  shellbd_network *other = shellbd_network_alloc(5);
  ck_assert_ptr_nonnull(other);
  ck_assert_int_eq(shellbd_forces_merged_compute(m, other, other->r, 0.0, NULL,
                                                 NULL), SHELLBD_EINVAL);
  shellbd_network_free(other);
  shellbd_forces_merged_free(m);
  shellbd_forces_merged_free(NULL);
  shellbd_network_free(net);
}
END_TEST

static Suite *forces_merged_suite(void) {
  Suite *s = suite_create("forces_merged");
  TCase *tc = tcase_create("reference");
  /* each case builds a shell (tau_build = 10; ~5 s for N = 1000) */
  tcase_set_timeout(tc, 120);
  tcase_add_loop_test(tc, test_shell_matches_all_pairs, 0,
                      2 * (int)(sizeof shell_sizes / sizeof shell_sizes[0]));
  tcase_add_loop_test(tc, test_two_species, 0, 2);
  suite_add_tcase(s, tc);

  tc = tcase_create("schedule");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_skin_independent_bits);
  suite_add_tcase(s, tc);

  tc = tcase_create("bonds");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_follows_bonds);
  suite_add_tcase(s, tc);

  tc = tcase_create("errors");
  tcase_add_test(tc, test_errors);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(forces_merged_suite()); }
