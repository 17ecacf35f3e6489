/* tests/check_neighbours.c: the Verlet-skin neighbour list (neighbours.h) is
 * safe and the forces over it are the all-pairs forces (docs/performance.md).
 *
 *  verlet    random walks of beads (Gaussian jitter, persistent drift, pairs
 *            driven toward each other from just outside the list's reach),
 *            hundreds of updates each; after EVERY update, checked against
 *            all N(N-1)/2 pairs: every pair closer than the cutoff is in the
 *            list; the list is sorted by (i, j) without repeats; a rebuild
 *            happened exactly when some bead had moved more than skin/2
 *            since the previous one (the criterion, neither weaker nor
 *            needlessly stronger); a rebuilt list holds exactly the pairs
 *            closer than cutoff + skin; a dense cluster makes the list
 *            outgrow its initial storage.
 *  forces    along such walks on built shells (one species, and two species
 *            of different diameter), forces and energies over the list are
 *            bit-identical to the all-pairs sum, for skins 0, 0.1 and 0.3:
 *            both add the same non-zero terms in the same (i, j) order.
 *  schedule  BD trajectories with skins 0, 0.1, 0.3 and 1 (different rebuild
 *            schedules, counted on twin lists) are bit-identical. */
#include <float.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include "shellbd.h"
#include "shellutil.h"
#include "testutil.h"

static double dist2(size_t n, const double *r, size_t i, size_t j) {
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
         dz = r[2 * n + i] - r[2 * n + j];
  return dx * dx + dy * dy + dz * dz;
}

/* ---------------------------------------------------------------- verlet */

/* What one walk checks, with the test's own record of the positions at the
 * last rebuild. */
typedef struct {
  size_t n;
  double cutoff, skin;
  double *reference; /* 3n: positions at the last rebuild */
  char *listed;      /* n * n */
  size_t updates, rebuilds;
  size_t close; /* pairs closer than the cutoff, summed over updates */
} walk_check;

static void walk_init(walk_check *w, size_t n, double cutoff, double skin) {
  w->n = n;
  w->cutoff = cutoff;
  w->skin = skin;
  w->reference = malloc(3 * n * sizeof *w->reference);
  w->listed = calloc(n * n, 1);
  ck_assert(w->reference != NULL && w->listed != NULL);
  w->updates = w->rebuilds = w->close = 0;
}

static void walk_free(walk_check *w) {
  ck_assert_uint_gt(w->close, 0); /* the walk had content */
  free(w->reference);
  free(w->listed);
}

/* Updates nl at r and checks everything the header promises. */
static void walk_update(walk_check *w, shellbd_neighbours *nl, const double *r,
                        const char *what) {
  const size_t n = w->n;
  size_t before = shellbd_neighbours_rebuilds(nl);
  ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_OK);
  size_t after = shellbd_neighbours_rebuilds(nl);
  ck_assert_uint_le(after, before + 1);
  int rebuilt = after == before + 1;

  /* the criterion: rebuild iff some bead moved more than skin/2 (always for
   * skin 0, and on the first update) */
  if (w->updates > 0 && w->skin > 0) {
    double moved2 = 0;
    for (size_t i = 0; i < n; i++) {
      double dx = r[i] - w->reference[i], dy = r[n + i] - w->reference[n + i],
             dz = r[2 * n + i] - w->reference[2 * n + i];
      moved2 = fmax(moved2, dx * dx + dy * dy + dz * dz);
    }
    int must = moved2 > 0.25 * w->skin * w->skin;
    ck_assert_msg(rebuilt == must,
                  "%s, update %zu: largest move %.6g, skin/2 = %.6g, but the "
                  "list was %s", what, w->updates, sqrt(moved2), 0.5 * w->skin,
                  rebuilt ? "rebuilt" : "kept");
  } else {
    ck_assert_msg(rebuilt, "%s, update %zu: not rebuilt", what, w->updates);
  }
  if (rebuilt) {
    memcpy(w->reference, r, 3 * n * sizeof *r);
    w->rebuilds++;
  }
  w->updates++;

  /* sorted by (i, j), i < j < n, no pair twice.  (Inside the O(N^2) loops
   * a failure aborts; a passing ck_assert costs a system call.) */
  size_t count = shellbd_neighbours_count(nl);
  const size_t *a = shellbd_neighbours_first(nl), *b = shellbd_neighbours_second(nl);
  for (size_t k = 0; k < count; k++) {
    if (!(a[k] < b[k] && b[k] < n))
      ck_abort_msg("%s: pair %zu is (%zu, %zu), n = %zu", what, k, a[k], b[k],
                   n);
    if (k > 0 && !(a[k - 1] < a[k] || (a[k - 1] == a[k] && b[k - 1] < b[k])))
      ck_abort_msg("%s: pairs %zu (%zu, %zu) and %zu (%zu, %zu) out of order",
                   what, k - 1, a[k - 1], b[k - 1], k, a[k], b[k]);
    w->listed[a[k] * n + b[k]] = 1;
  }
  /* against all pairs: every pair closer than the cutoff is listed; a fresh
   * list holds exactly the pairs closer than cutoff + skin */
  const double cut2 = w->cutoff * w->cutoff,
               reach2 = (w->cutoff + w->skin) * (w->cutoff + w->skin);
  size_t close = 0, in_reach = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double d2 = dist2(n, r, i, j);
      if (d2 < cut2) {
        close++;
        if (!w->listed[i * n + j])
          ck_abort_msg("%s, update %zu: pair (%zu, %zu) at %.6g < cutoff "
                       "%.6g is not listed", what, w->updates, i, j, sqrt(d2),
                       w->cutoff);
      }
      if (rebuilt && d2 < reach2) {
        in_reach++;
        if (!w->listed[i * n + j])
          ck_abort_msg("%s: fresh list misses (%zu, %zu) at %.6g", what, i, j,
                       sqrt(d2));
      }
    }
  if (rebuilt)
    ck_assert_uint_eq(count, in_reach);
  w->close += close;
  for (size_t k = 0; k < count; k++)
    w->listed[a[k] * n + b[k]] = 0;
}

/* Gaussian jitter of a built shell: sigma = skin/15 per coordinate and
 * update, 400 updates (each bead drifts ~ sqrt(3 * 400) sigma ~ 2.3 skin). */
START_TEST(test_walk_shell) {
  static const double skins[] = {0.3, 0.05, 0.71};
  const double skin = skins[_i];
  shellbd_network *net = tu_short_shell(250, 23 + (unsigned long)_i);
  const size_t n = net->n_beads;
  const double cutoff = shellbd_network_max_contact(net);
  shellbd_neighbours *nl = shellbd_neighbours_alloc(n, cutoff, skin, NULL);
  ck_assert_ptr_nonnull(nl);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2385 + (unsigned long)_i);
  double *r = malloc(3 * n * sizeof *r);
  memcpy(r, net->r, 3 * n * sizeof *r);
  walk_check w;
  walk_init(&w, n, cutoff, skin);
  for (int s = 0; s < 400; s++) {
    walk_update(&w, nl, r, "shell jitter");
    for (size_t k = 0; k < 3 * n; k++)
      r[k] += gsl_ran_gaussian_ziggurat(rng, skin / 15);
  }
  /* the list was both kept and rebuilt, many times */
  ck_assert_uint_gt(w.rebuilds, 5);
  ck_assert_uint_lt(w.rebuilds, w.updates / 2);
  /* replaced positions: invalidate forces a rebuild */
  size_t built = shellbd_neighbours_rebuilds(nl);
  shellbd_neighbours_invalidate(nl);
  ck_assert_int_eq(shellbd_neighbours_update(nl, r), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl), built + 1);
  walk_free(&w);
  free(r);
  gsl_rng_free(rng);
  shellbd_neighbours_free(nl);
  shellbd_network_free(net);
}
END_TEST

/* Persistent drift: 300 beads in a box of side 6.3, each moving along its
 * own random direction at speed 0.0137 per update plus a jitter of 0.004,
 * so that displacements grow linearly (the worst case for a criterion that
 * only looks at recent moves); one bead sits far away, making the bounding
 * box much larger than the cluster.  Cutoff 1.1, skin 0.25. */
START_TEST(test_walk_drift) {
  enum { n = 300 };
  const double cutoff = 1.1, skin = 0.25;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 4711);
  double *r = malloc(3 * n * sizeof *r), *v = malloc(3 * n * sizeof *v);
  for (size_t k = 0; k < 3 * n; k++) r[k] = 6.3 * gsl_rng_uniform(rng) - 1.1;
  r[n - 1] = 40.0;
  r[2 * n - 1] = -40.0;
  r[3 * n - 1] = 40.0;
  for (size_t i = 0; i < n; i++) {
    double x, y, z;
    gsl_ran_dir_3d(rng, &x, &y, &z);
    v[i] = 0.0137 * x;
    v[n + i] = 0.0137 * y;
    v[2 * n + i] = 0.0137 * z;
  }
  shellbd_neighbours *nl = shellbd_neighbours_alloc(n, cutoff, skin, NULL);
  ck_assert_ptr_nonnull(nl);
  walk_check w;
  walk_init(&w, n, cutoff, skin);
  for (int s = 0; s < 300; s++) {
    walk_update(&w, nl, r, "drift");
    for (size_t k = 0; k < 3 * n; k++)
      r[k] += v[k] + gsl_ran_gaussian_ziggurat(rng, 0.004);
  }
  ck_assert_uint_gt(w.rebuilds, 10);
  ck_assert_uint_lt(w.rebuilds, w.updates / 3);
  walk_free(&w);
  free(r);
  free(v);
  gsl_rng_free(rng);
  shellbd_neighbours_free(nl);
}
END_TEST

/* The adversarial case in bulk: 64 pairs, each 0.0005 beyond the list's
 * reach cutoff + skin (so not listed), on a lattice of spacing 4 (no other
 * pair near), both partners moving toward each other by skin/37 per update.
 * Each partner crosses skin/2 after 19 updates, when the pair is at
 * cutoff + skin - 38 skin/37 + 0.0005 < cutoff + 0.0005: the rebuild must
 * come then, and the pairs, overlapping from the 20th update on, must stay
 * listed while they close to 0.33 apart.  Cutoff 1, skin 0.3. */
START_TEST(test_walk_converging_pairs) {
  enum { pairs = 64, n = 2 * pairs };
  const double cutoff = 1.0, skin = 0.3, start = cutoff + skin + 0.0005;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1618);
  double r[3 * n], u[3 * pairs];
  for (size_t p = 0; p < pairs; p++) {
    double x, y, z;
    gsl_ran_dir_3d(rng, &x, &y, &z);
    u[3 * p] = x;
    u[3 * p + 1] = y;
    u[3 * p + 2] = z;
    const double centre[3] = {4.0 * (double)(p % 4), 4.0 * (double)((p / 4) % 4),
                              4.0 * (double)(p / 16)};
    /* partners interleaved with other pairs' beads: indices p and n-1-p */
    size_t a = p, b = n - 1 - p;
    for (int c = 0; c < 3; c++) {
      r[c * n + a] = centre[c] + 0.5 * start * u[3 * p + c];
      r[c * n + b] = centre[c] - 0.5 * start * u[3 * p + c];
    }
  }
  shellbd_neighbours *nl = shellbd_neighbours_alloc(n, cutoff, skin, NULL);
  ck_assert_ptr_nonnull(nl);
  walk_check w;
  walk_init(&w, n, cutoff, skin);
  const double step = skin / 37;
  for (int s = 0; s < 60; s++) {
    walk_update(&w, nl, r, "converging pairs");
    for (size_t p = 0; p < pairs; p++)
      for (int c = 0; c < 3; c++) {
        r[c * n + p] -= step * u[3 * p + c];
        r[c * n + (n - 1 - p)] += step * u[3 * p + c];
      }
  }
  ck_assert_uint_ge(w.rebuilds, 3);
  walk_free(&w);
  gsl_rng_free(rng);
  shellbd_neighbours_free(nl);
}
END_TEST

/* A dense cluster: 300 beads in a cube of side 2.1 with cutoff 1 and skin
 * 0.5, so most of the 44850 pairs are in reach, far beyond the list's
 * initial room of 8N + 16 pairs: the rebuild must grow its storage (several
 * doublings) and still list every pair.  40 updates of jitter 0.05. */
START_TEST(test_walk_dense) {
  enum { n = 300 };
  const double cutoff = 1.0, skin = 0.5;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1234);
  double *r = malloc(3 * n * sizeof *r);
  for (size_t k = 0; k < 3 * n; k++) r[k] = 2.1 * gsl_rng_uniform(rng);
  shellbd_neighbours *nl = shellbd_neighbours_alloc(n, cutoff, skin, NULL);
  ck_assert_ptr_nonnull(nl);
  walk_check w;
  walk_init(&w, n, cutoff, skin);
  for (int s = 0; s < 40; s++) {
    walk_update(&w, nl, r, "dense");
    for (size_t k = 0; k < 3 * n; k++)
      r[k] += gsl_ran_gaussian_ziggurat(rng, 0.05);
  }
  ck_assert_uint_gt(shellbd_neighbours_count(nl), 8 * n + 16);
  ck_assert_uint_gt(w.rebuilds, 2);
  walk_free(&w);
  free(r);
  gsl_rng_free(rng);
  shellbd_neighbours_free(nl);
}
END_TEST

/* ---------------------------------------------------------------- forces */

/* Forces and energy over nl equal the all-pairs ones bit for bit. */
static void assert_bitwise_all_pairs(const shellbd_network *net,
                                     const double *r, double tension,
                                     shellbd_neighbours *nl, double *f,
                                     double *g, const char *what, int step) {
  const size_t n3 = 3 * net->n_beads;
  shellbd_energy e, eref;
  ck_assert_int_eq(shellbd_forces_compute(net, r, tension, nl, f, &e),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_forces_compute(net, r, tension, NULL, g, &eref),
                   SHELLBD_OK);
  for (size_t k = 0; k < n3; k++)
    if (memcmp(&f[k], &g[k], sizeof f[k]) != 0)
      ck_abort_msg("%s step %d, component %zu: list %.17g, all pairs %.17g",
                   what, step, k, f[k], g[k]);
  ck_assert_msg(memcmp(&e, &eref, sizeof e) == 0,
                "%s step %d: energies differ (repulsion %.17g vs %.17g)", what,
                step, e.repulsion, eref.repulsion);
  /* energy only (f = NULL): the same energy */
  shellbd_energy e_only;
  ck_assert_int_eq(shellbd_forces_compute(net, r, tension, nl, NULL, &e_only),
                   SHELLBD_OK);
  ck_assert(memcmp(&e_only, &eref, sizeof e) == 0);
}

/* loop index: 0 one species (N = 250), 1 two species (every 7th bead of
 * diameter 1.21 and k_exc 61.3, PAPER mixing: a larger cutoff and three
 * pair types), 2 the same under CODE mixing. */
START_TEST(test_forces_bitwise) {
  shellbd_network *net = tu_short_shell(250, 77);
  const size_t n = net->n_beads;
  if (_i > 0) {
    net->n_species = 2;
    snprintf(net->species_table[1].name, sizeof net->species_table[1].name,
             "big");
    net->species_table[1].diameter = 1.21;
    net->species_table[1].k_exc = 61.3;
    net->mixing = _i == 1 ? SHELLBD_MIXING_PAPER : SHELLBD_MIXING_CODE;
    for (size_t i = 3; i < n; i += 7) net->species[i] = 1;
  }
  static const double skins[] = {0.0, 0.1, 0.3};
  shellbd_neighbours *nl[3];
  for (int s = 0; s < 3; s++) {
    nl[s] = shellbd_forces_neighbours_alloc(net, skins[s], NULL);
    ck_assert_ptr_nonnull(nl[s]);
  }
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 99 + (unsigned long)_i);
  double *r = malloc(3 * n * sizeof *r), *f = malloc(3 * n * sizeof *f),
         *g = malloc(3 * n * sizeof *g);
  memcpy(r, net->r, 3 * n * sizeof *r);
  for (int step = 0; step < 120; step++) {
    for (int s = 0; s < 3; s++)
      assert_bitwise_all_pairs(net, r, 2.385, nl[s], f, g, "skin", step);
    /* a compressing drift toward the centre plus jitter: contacts change */
    for (size_t k = 0; k < 3 * n; k++)
      r[k] += -0.002 * r[k] + gsl_ran_gaussian_ziggurat(rng, 0.006);
  }
  ck_assert_uint_eq(shellbd_neighbours_rebuilds(nl[0]), 240); /* two updates a step */
  ck_assert_uint_gt(shellbd_neighbours_rebuilds(nl[1]),
                    shellbd_neighbours_rebuilds(nl[2]));
  ck_assert_uint_gt(shellbd_neighbours_rebuilds(nl[2]), 1);
  for (int s = 0; s < 3; s++) shellbd_neighbours_free(nl[s]);
  free(r);
  free(f);
  free(g);
  gsl_rng_free(rng);
  shellbd_network_free(net);
}
END_TEST

/* ---------------------------------------------------------------- schedule */

/* 400 BD steps at kT = 0.3, F = 2.385 from the same seed with skins 0, 0.1,
 * 0.3 and 1: the same trajectory bit for bit, though the lists were rebuilt
 * on different steps (counted on a twin list of each skin). */
START_TEST(test_bd_schedule) {
  shellbd_network *net = tu_short_shell(250, 5);
  const size_t n = net->n_beads;
  static const double skins[] = {0.0, 0.1, 0.3, 1.0};
  const shellbd_bd_params p = { .dt = 5e-4, .drag = 1.0, .kT = 0.3,
                                .tension = 2.385 };
  double *r[4];
  size_t rebuilds[4];
  for (int s = 0; s < 4; s++) {
    shellbd_error err = {0};
    shellbd_bd *bd = shellbd_bd_alloc(net, "taus2", 31, skins[s], &err);
    ck_assert_msg(bd != NULL, "%s", err.message);
    shellbd_neighbours *twin = shellbd_forces_neighbours_alloc(net, skins[s], NULL);
    ck_assert_ptr_nonnull(twin);
    r[s] = malloc(3 * n * sizeof *r[s]);
    memcpy(r[s], net->r, 3 * n * sizeof *r[s]);
    for (int step = 0; step < 400; step++) {
      ck_assert_int_eq(shellbd_neighbours_update(twin, r[s]), SHELLBD_OK);
      ck_assert_msg(shellbd_bd_step(bd, net, r[s], &p, &err) == SHELLBD_OK,
                    "%s", err.message);
    }
    rebuilds[s] = shellbd_neighbours_rebuilds(twin);
    shellbd_neighbours_free(twin);
    shellbd_bd_free(bd);
  }
  ck_assert_uint_eq(rebuilds[0], 400);
  ck_assert_uint_gt(rebuilds[1], rebuilds[2]);
  ck_assert_uint_gt(rebuilds[2], rebuilds[3]);
  for (int s = 1; s < 4; s++)
    ck_assert_msg(memcmp(r[0], r[s], 3 * n * sizeof *r[0]) == 0,
                  "skin %g: trajectory differs from skin 0", skins[s]);
  ck_assert(memcmp(r[0], net->r, 3 * n * sizeof *r[0]) != 0);
  for (int s = 0; s < 4; s++) free(r[s]);
  shellbd_network_free(net);
}
END_TEST

static Suite *neighbours_suite(void) {
  Suite *s = suite_create("neighbours");
  TCase *tc = tcase_create("verlet");
  tcase_set_timeout(tc, 60);
  tcase_add_loop_test(tc, test_walk_shell, 0, 3);
  tcase_add_test(tc, test_walk_drift);
  tcase_add_test(tc, test_walk_converging_pairs);
  tcase_add_test(tc, test_walk_dense);
  suite_add_tcase(s, tc);

  tc = tcase_create("forces");
  tcase_set_timeout(tc, 60);
  tcase_add_loop_test(tc, test_forces_bitwise, 0, 3);
  suite_add_tcase(s, tc);

  tc = tcase_create("schedule");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_bd_schedule);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(neighbours_suite()); }
