/* tests/check_build.c: build.h, shell construction.
 *
 *  params  the paper's defaults and every refusal of params_check;
 *  steps   place (radius, uniformity), relax (projection onto R), bond (a
 *          hand-worked example of the annulus rule and an independent
 *          re-implementation on random spheres), connect (closest pairs);
 *  shells  full builds with the paper's parameters, sigma = N / R^2 = 20:
 *          degrees, connectivity, <z>, rest lengths, poles, radius,
 *          determinism. */
#include <float.h>
#include <gsl/gsl_rng.h>
#include "shellbd.h"
#include "testutil.h"

static double bead_dist(const shellbd_network *net, size_t i, size_t j) {
  const size_t n = net->n_beads;
  double dx = net->r[i] - net->r[j], dy = net->r[n + i] - net->r[n + j],
         dz = net->r[2 * n + i] - net->r[2 * n + j];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

static double bead_norm(const shellbd_network *net, size_t i) {
  const size_t n = net->n_beads;
  return sqrt(net->r[i] * net->r[i] + net->r[n + i] * net->r[n + i] +
              net->r[2 * n + i] * net->r[2 * n + i]);
}

/* -------------------------------------------------------------- params */

START_TEST(test_params_default) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  ck_assert_int_eq(p.z, 6);
  ck_assert_int_eq(p.z_max, 8);
  ck_assert(p.k_bond == 100.0);
  ck_assert(p.k_exc == 100.0);
  ck_assert(p.tau_build == 100.0);
  ck_assert(p.dt == 5e-4);
  ck_assert(p.annulus_start == 0.75);
  ck_assert(p.annulus_step == 0.075);
  ck_assert_uint_eq(p.seed, 1);
  ck_assert_ptr_nonnull(p.rng);
  ck_assert_str_eq(p.rng, SHELLBD_RNG_DEFAULT);
  ck_assert(p.mixing == SHELLBD_MIXING_CODE || p.mixing == SHELLBD_MIXING_PAPER);
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_params_check(&p, &err) == SHELLBD_OK, "%s",
                err.message);
}
END_TEST

/* Each bad parameter, with the names a message may use for it. */
static void set_bad(shellbd_build_params *p, int which) {
  switch (which) {
    case 0: p->beads = (size_t)p->z; break;       /* N < z + 1 */
    case 1: p->beads = 0; break;
    case 2: p->radius = 0.0; break;
    case 3: p->radius = -2.385; break;
    case 4: p->radius = NAN; break;
    case 5: p->z = 0; break;
    case 6: p->z = p->z_max + 1; break;
    case 7: p->k_bond = 0.0; break;
    case 8: p->k_bond = -100.0; break;
    case 9: p->k_exc = 0.0; break;
    case 10: p->dt = 0.0; break;
    case 11: p->dt = -5e-4; break;
    case 12: p->dt = NAN; break;
    case 13: p->tau_build = 0.0; break;
    case 14: p->tau_build = -1.0; break;
    case 15: p->annulus_start = 0.0; break;
    case 16: p->annulus_step = 0.0; break;
    case 17: p->annulus_step = -0.075; break;
  }
}
static const char *bad_names[][3] = {
    {"beads", "N", NULL},      {"beads", "N", NULL},
    {"radius", "R", NULL},     {"radius", "R", NULL},
    {"radius", "R", NULL},     {"z", NULL, NULL},
    {"z", NULL, NULL},         {"k_bond", "kbond", NULL},
    {"k_bond", "kbond", NULL}, {"k_exc", "kexc", NULL},
    {"dt", NULL, NULL},        {"dt", NULL, NULL},
    {"dt", NULL, NULL},        {"tau", NULL, NULL},
    {"tau", NULL, NULL},       {"annulus", NULL, NULL},
    {"annulus", NULL, NULL},   {"annulus", NULL, NULL},
};

START_TEST(test_params_refused) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = 250;
  p.radius = sqrt(250.0 / 20.0);
  /* the smallest accepted network: N = z + 1 */
  shellbd_error err = {0};
  shellbd_build_params q = p;
  q.beads = (size_t)q.z + 1;
  ck_assert_msg(shellbd_build_params_check(&q, &err) == SHELLBD_OK, "%s",
                err.message);
  q = p;
  q.z = q.z_max;  /* z == z_max is allowed */
  ck_assert_int_eq(shellbd_build_params_check(&q, &err), SHELLBD_OK);
  q = p;
  set_bad(&q, _i);
  memset(&err, 0, sizeof err);
  ck_assert_msg(shellbd_build_params_check(&q, &err) == SHELLBD_EINVAL,
                "case %d accepted", _i);
  int named = 0;
  for (int k = 0; k < 3 && bad_names[_i][k] != NULL; k++)
    if (strstr(err.message, bad_names[_i][k]) != NULL) named = 1;
  ck_assert_msg(named, "case %d: message does not name %s: \"%s\"", _i,
                bad_names[_i][0], err.message);
  /* shellbd_build_shell refuses them too, leaving *out NULL */
  shellbd_network *net = NULL;
  ck_assert_int_eq(shellbd_build_shell(&q, &net, &err), SHELLBD_EINVAL);
  ck_assert_ptr_null(net);
}
END_TEST

START_TEST(test_unknown_rng) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = 80;
  p.radius = 2.0;
  p.rng = "no-such-generator";
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  ck_assert_int_ne(shellbd_build_shell(&p, &net, &err), SHELLBD_OK);
  ck_assert_ptr_null(net);
  ck_assert_msg(strstr(err.message, "no-such-generator") != NULL, "\"%s\"",
                err.message);
}
END_TEST

/* ---------------------------------------------------------------- place */

/* N points uniform on the sphere of radius r.  |r_i| = r to round-off:
 * gsl_ran_dir_3d normalises to ~3 eps, scaling adds 0.5 eps and our own
 * norm ~2 eps; 8 eps r bounds it.  Uniformity: the means of x, y, z are 0
 * and <x^2> = r^2/3 within 4 standard errors (SE of a mean of x: r/sqrt(3N);
 * of a mean of x^2: r^2 sqrt(4/45 / N) since var x^2 = r^4/5 - r^4/9); the
 * fraction with x > r/2 is 1/4 (uniform cos theta) within 4 SE =
 * 4 sqrt(3/16 / N), which refuses a uniform-in-theta placement (1/3). */
START_TEST(test_place) {
  enum { n = 4000 };
  const double radius = 2.385;
  static double r[3 * n], r2[3 * n];
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 57);
  shellbd_build_place(n, radius, rng, r);
  gsl_rng_set(rng, 57);
  shellbd_build_place(n, radius, rng, r2);
  ck_assert(memcmp(r, r2, sizeof r) == 0);  /* a function of the stream */
  double mean[3] = {0, 0, 0}, mean_x2 = 0;
  int above = 0;
  for (size_t i = 0; i < n; i++) {
    double x = r[i], y = r[n + i], z = r[2 * n + i];
    ck_assert_close(sqrt(x * x + y * y + z * z), radius,
                    8 * DBL_EPSILON * radius);
    mean[0] += x / n;
    mean[1] += y / n;
    mean[2] += z / n;
    mean_x2 += x * x / n;
    if (x > radius / 2) above++;
  }
  for (int c = 0; c < 3; c++)
    ck_assert_close(mean[c], 0.0, 4 * radius / sqrt(3.0 * n));
  ck_assert_close(mean_x2, radius * radius / 3,
                  4 * radius * radius * sqrt(4.0 / 45.0 / n));
  ck_assert_close((double)above / n, 0.25, 4 * sqrt(3.0 / 16.0 / n));
  gsl_rng_free(rng);
}
END_TEST

/* ---------------------------------------------------------------- relax */

static double repulsion(const shellbd_network *net, const double *r) {
  shellbd_energy e;
  ck_assert_int_eq(shellbd_forces_compute(net, r, 0.0, NULL, NULL, &e),
                   SHELLBD_OK);
  return e.repulsion;
}

/* After relax every bead is on the sphere of radius R (the last operation
 * of each step is the projection; 8 eps R as for place), and the soft
 * repulsion is far below that of the unrelaxed placement brought to R. */
START_TEST(test_relax) {
  const size_t n = 80;
  const double R = 2.0;  /* sigma = 20 */
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2385);
  shellbd_build_place(n, 2 * R, rng, net->r);
  double *scaled = malloc(3 * n * sizeof *scaled);
  for (size_t k = 0; k < 3 * n; k++) scaled[k] = 0.5 * net->r[k];
  const double before = repulsion(net, scaled);
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_relax(net, R, 5.0, 5e-4, &err) == SHELLBD_OK,
                "%s", err.message);
  for (size_t i = 0; i < n; i++)
    ck_assert_close(bead_norm(net, i), R, 8 * DBL_EPSILON * R);
  const double after = repulsion(net, net->r);
  printf("relax N = 80: repulsion %.4g placed at R, %.4g relaxed\n", before,
         after);
  ck_assert_double_lt(after, 0.5 * before);
  free(scaled);
  gsl_rng_free(rng);
  shellbd_network_free(net);
}
END_TEST

/* ----------------------------------------------------------------- bond */

typedef struct { size_t i, j; } pair;

static int same_pair(pair a, size_t i, size_t j) {
  return (a.i == i && a.j == j) || (a.i == j && a.j == i);
}

/* Asserts that the bonds of net are exactly `expect` in this order, each a
 * harmonic SHELL bond of stiffness k with rest length = current distance
 * (the same coordinates and the same formula up to evaluation order: 8 eps
 * relative). */
static void assert_bonds(const shellbd_network *net, const pair *expect,
                         size_t count, double k) {
  ck_assert_uint_eq(net->n_bonds, count);
  for (size_t b = 0; b < count; b++) {
    ck_assert_msg(same_pair(expect[b], net->bond_i[b], net->bond_j[b]),
                  "bond %zu is %zu-%zu, expected %zu-%zu", b, net->bond_i[b],
                  net->bond_j[b], expect[b].i, expect[b].j);
    double d = bead_dist(net, net->bond_i[b], net->bond_j[b]);
    ck_assert_close(net->rest_length[b], d, 8 * DBL_EPSILON * d);
    ck_assert(net->stiffness[b] == k);
    ck_assert_int_eq(net->bond_kind[b], SHELLBD_BOND_HARMONIC);
    ck_assert_int_eq(net->bond_origin[b], SHELLBD_ORIGIN_SHELL);
  }
}

/* Five beads in a plane, coordinates in units of s = 1.13 (R chosen so that
 * sqrt(4 pi R^2 / N) = s), z = 2, z_max = 3.  Distances / s:
 *        0      1      2      3      4
 *   0    -     0.6    0.55   0.7    0.74
 *   1           -     1.15   0.922  0.953
 *   2                  -     0.890  0.922
 *   3                         -     1.44
 * Annuli / s: (0, 0.75], (0.75, 0.825], (0.825, 0.9], (0.9, 0.975], ...
 * (every distance is >= 0.01 s from a boundary).
 *   bead 0: annulus 1 holds 1, 2, 3, 4: bonds 0-1, 0-2, 0-3; then bead 0
 *           has z_max = 3 bonds, so 0-4 is not made.
 *   bead 1: (1 bond) annulus 1: only 0, bonded; annuli 2, 3 empty;
 *           annulus 4 holds 3 and 4: bonds 1-3 and 1-4 (the whole annulus
 *           is bonded although 1-3 already brought bead 1 to z).
 *   bead 2: (1 bond) annulus 3 holds 3 (0.890): bond 2-3; z reached.
 *   bead 3: 3 bonds, nothing to do.
 *   bead 4: (1 bond) annulus 1 holds 0, which is full; annulus 4 holds 2
 *           (0.922, 2 bonds) and 1 (bonded): bond 2-4.
 * Result: 0-1, 0-2, 0-3, 1-3, 1-4, 2-3, 2-4 in this order. */
START_TEST(test_bond_by_hand) {
  const double s = 1.13;
  const double xy[5][2] = {{0, 0}, {0.6, 0}, {-0.55, 0}, {0, 0.7}, {0, -0.74}};
  shellbd_network *net = shellbd_network_alloc(5);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < 5; i++) {
    net->r[i] = s * xy[i][0];
    net->r[5 + i] = s * xy[i][1];
    net->r[10 + i] = 0.37;  /* a plane off the origin: the rule is metric */
  }
  const double R = s * sqrt(5.0 / (4 * M_PI));
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_bond(net, R, 2, 3, 2.385, 0.75, 0.075, &err) ==
                    SHELLBD_OK, "%s", err.message);
  const pair expect[] = {{0, 1}, {0, 2}, {0, 3}, {1, 3}, {1, 4}, {2, 3}, {2, 4}};
  assert_bonds(net, expect, 7, 2.385);
  size_t deg[5];
  shellbd_network_degrees(net, 1u << SHELLBD_ORIGIN_SHELL, deg);
  const size_t expect_deg[5] = {3, 3, 3, 3, 2};
  for (size_t i = 0; i < 5; i++) ck_assert_uint_eq(deg[i], expect_deg[i]);
  shellbd_network_free(net);
}
END_TEST

/* The rule as build.h states it (and as the authors' code runs it: a bead
 * that already has z bonds when its turn comes looks at no annulus),
 * written independently; on generic random configurations no distance falls
 * on an annulus boundary, so the two must agree bond for bond. */
static size_t reference_bond(const shellbd_network *net, double radius, int z,
                             int z_max, double start, double step, pair *out) {
  const size_t n = net->n_beads;
  const double s = sqrt(4 * M_PI * radius * radius / (double)n);
  int *deg = calloc(n, sizeof *deg);
  char *bonded = calloc(n * n, 1);
  size_t count = 0;
  double far = 0;  /* no annulus beyond the largest distance can add a bond */
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) far = fmax(far, bead_dist(net, i, j));
  for (size_t i = 0; i < n; i++) {
    double inner = 0, outer = start * s;
    for (int k = 1; deg[i] < z && inner <= far; k++) {
      for (size_t j = 0; j < n; j++) {
        if (j == i || bonded[i * n + j]) continue;
        double d = bead_dist(net, i, j);
        if (d > inner && d <= outer && deg[i] < z_max && deg[j] < z_max) {
          bonded[i * n + j] = bonded[j * n + i] = 1;
          deg[i]++;
          deg[j]++;
          out[count].i = i;
          out[count].j = j;
          count++;
        }
      }
      inner = outer;
      outer = (start + k * step) * s;
    }
  }
  free(deg);
  free(bonded);
  return count;
}

/* loop: 0, 1 random placements (clumpy: many beads saturate at z_max, the
 * annulus grows far), 2 a relaxed shell */
START_TEST(test_bond_reference) {
  const size_t n = 150;
  const double R = sqrt(n / 20.0);
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 100 + (unsigned long)_i);
  shellbd_build_place(n, _i == 2 ? 2 * R : R, rng, net->r);
  shellbd_error err = {0};
  if (_i == 2)
    ck_assert_msg(shellbd_build_relax(net, R, 5.0, 5e-4, &err) == SHELLBD_OK,
                  "%s", err.message);
  pair *expect = malloc(n * 8 * sizeof *expect);
  size_t count = reference_bond(net, R, 6, 8, 0.75, 0.075, expect);
  ck_assert_msg(shellbd_build_bond(net, R, 6, 8, 100.0, 0.75, 0.075, &err) ==
                    SHELLBD_OK, "%s", err.message);
  assert_bonds(net, expect, count, 100.0);
  free(expect);
  gsl_rng_free(rng);
  shellbd_network_free(net);
}
END_TEST

/* -------------------------------------------------------------- connect */

static shellbd_network *clusters(size_t n, const double (*xyz)[3],
                                 const pair *bonds, size_t n_bonds) {
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < n; i++)
    for (int c = 0; c < 3; c++) net->r[c * n + i] = xyz[i][c];
  for (size_t b = 0; b < n_bonds; b++)
    ck_assert_int_eq(shellbd_network_add_bond(
                         net, bonds[b].i, bonds[b].j,
                         bead_dist(net, bonds[b].i, bonds[b].j), 100.0,
                         SHELLBD_BOND_HARMONIC, SHELLBD_ORIGIN_SHELL),
                     SHELLBD_OK);
  return net;
}

static void assert_connect_bond(const shellbd_network *net, size_t b,
                                size_t i, size_t j, double k) {
  ck_assert_msg(same_pair((pair){net->bond_i[b], net->bond_j[b]}, i, j),
                "connect bond %zu-%zu, expected %zu-%zu", net->bond_i[b],
                net->bond_j[b], i, j);
  double d = bead_dist(net, i, j);
  /* the same distance up to evaluation order: 8 eps, as in assert_bonds */
  ck_assert_close(net->rest_length[b], d, 8 * DBL_EPSILON * d);
  ck_assert(net->stiffness[b] == k);
  ck_assert_int_eq(net->bond_kind[b], SHELLBD_BOND_HARMONIC);
  ck_assert_int_eq(net->bond_origin[b], SHELLBD_ORIGIN_CONNECT);
}

/* Two triangles; the closest pair between them is 2-4 (1.913), not a pair
 * of lowest indices. */
START_TEST(test_connect_two) {
  const double xyz[6][3] = {{0, 0, 0},   {0.9, 0.3, 0},  {1.1, -0.6, 0.2},
                            {4.0, 1.0, 0}, {3.0, -0.7, 0}, {4.2, -0.9, 0.5}};
  const pair b[6] = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}};
  shellbd_network *net = clusters(6, xyz, b, 6);
  ck_assert_uint_eq(shellbd_network_components(net, NULL), 2);
  size_t added = 99;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_connect(net, 2.385, &added, &err) == SHELLBD_OK,
                "%s", err.message);
  ck_assert_uint_eq(added, 1);
  ck_assert_uint_eq(net->n_bonds, 7);
  assert_connect_bond(net, 6, 2, 4, 2.385);
  ck_assert_uint_eq(shellbd_network_components(net, NULL), 1);
  /* connected already: nothing to add; added may be NULL */
  ck_assert_int_eq(shellbd_build_connect(net, 2.385, &added, &err), SHELLBD_OK);
  ck_assert_uint_eq(added, 0);
  ck_assert_int_eq(shellbd_build_connect(net, 2.385, NULL, &err), SHELLBD_OK);
  ck_assert_uint_eq(net->n_bonds, 7);
  shellbd_network_free(net);
}
END_TEST

/* Three pairs A = {0,1}, B = {2,3}, C = {4,5}.  Closest A-(B u C) pair:
 * 1-2 (2.0; 1-4 is 2.97).  Then (A u B)-C: 3-4 (sqrt(0.25 + 1.96) = 1.487;
 * 2-4 is 1.676).  Kruskal (globally closest pair first) would add the same
 * bonds in the other order; measuring C only against the initial component
 * of bead 0 would give 1-4 (2.97). */
START_TEST(test_connect_three) {
  const double xyz[6][3] = {{0, 0, 0},   {1, 0, 0},   {3, 0, 0},
                            {4, 0.2, 0}, {3.5, 1.6, 0}, {4.5, 2.0, 0}};
  const pair b[3] = {{0, 1}, {2, 3}, {4, 5}};
  shellbd_network *net = clusters(6, xyz, b, 3);
  size_t added = 0;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_connect(net, 100.0, &added, &err) == SHELLBD_OK,
                "%s", err.message);
  ck_assert_uint_eq(added, 2);  /* k - 1 for k components */
  ck_assert_uint_eq(net->n_bonds, 5);
  assert_connect_bond(net, 3, 1, 2, 100.0);
  assert_connect_bond(net, 4, 3, 4, 100.0);
  ck_assert_uint_eq(shellbd_network_components(net, NULL), 1);
  shellbd_network_free(net);
}
END_TEST

/* Isolated beads are components of their own. */
START_TEST(test_connect_isolated) {
  const double xyz[4][3] = {{0, 0, 0}, {0.5, 0, 0}, {2.0, 0, 0}, {-1.2, 0, 0}};
  shellbd_network *net = clusters(4, xyz, NULL, 0);
  size_t added = 0;
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_build_connect(net, 100.0, &added, &err), SHELLBD_OK);
  ck_assert_uint_eq(added, 3);
  /* {0}: nearest 1 (0.5); {0,1}: nearest 3 (1.2 from 0; 2 is 1.5 from 1);
   * {0,1,3}: 2 (1.5 from 1) */
  assert_connect_bond(net, 0, 0, 1, 100.0);
  assert_connect_bond(net, 1, 0, 3, 100.0);
  assert_connect_bond(net, 2, 1, 2, 100.0);
  shellbd_network_free(net);
}
END_TEST

/* --------------------------------------------------------------- shells */

/* Keys of out->meta that may record a parameter: the bare name or any
 * "prefix.name". */
static const char *meta_find(const shellbd_meta *m, const char *const *names) {
  for (size_t k = 0; k < shellbd_meta_count(m); k++) {
    const char *key = shellbd_meta_key(m, k);
    for (const char *const *n = names; *n != NULL; n++) {
      size_t lk = strlen(key), ln = strlen(*n);
      if (strcmp(key, *n) == 0 ||
          (lk > ln && key[lk - ln - 1] == '.' && strcmp(key + lk - ln, *n) == 0))
        return shellbd_meta_value(m, k);
    }
  }
  return NULL;
}

static void assert_meta_number(const shellbd_meta *m, const char *const *names,
                               double value) {
  const char *v = meta_find(m, names);
  ck_assert_msg(v != NULL, "parameter %s not recorded in meta", names[0]);
  double got;
  ck_assert_msg(shellbd_parse_double(v, &got) == SHELLBD_OK && got == value,
                "meta %s = \"%s\", expected %.17g", names[0], v, value);
}

static shellbd_network *build(size_t n, double tau, unsigned long seed) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = n;
  p.radius = sqrt((double)n / 20.0);  /* sigma = N / R^2 = 20 (Fig. 1) */
  p.tau_build = tau;
  p.seed = seed;
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_shell(&p, &net, &err) == SHELLBD_OK,
                "N = %zu: %s", n, err.message);
  ck_assert_ptr_nonnull(net);
  return net;
}

/* Full builds with the paper's parameters (tau_build = 100, all sizes:
 * about a minute in total on one core). */
static const size_t shell_sizes[] = {80, 250, 1000, 2000};

START_TEST(test_shell) {
  const size_t n = shell_sizes[_i];
  const double R = sqrt((double)n / 20.0);
  const unsigned long seed = 57;
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  shellbd_network *net = build(n, p.tau_build, seed);
  shellbd_error err = {0};
  ck_assert_msg(shellbd_network_validate(net, &err) == SHELLBD_OK, "%s",
                err.message);
  ck_assert_uint_eq(net->n_beads, n);
  ck_assert_int_eq(net->mixing, p.mixing);
  for (size_t i = 0; i < n; i++) ck_assert_int_eq(net->species[i], 0);

  /* degrees: every bead has z..z_max shell bonds; connect bonds come on
   * top of those and are the only other bonds */
  size_t *shell_deg = malloc(n * sizeof *shell_deg);
  size_t *all_deg = malloc(n * sizeof *all_deg);
  shellbd_network_degrees(net, 1u << SHELLBD_ORIGIN_SHELL, shell_deg);
  shellbd_network_degrees(net, ~0u, all_deg);
  size_t n_connect = 0;
  for (size_t b = 0; b < net->n_bonds; b++) {
    ck_assert(net->bond_origin[b] == SHELLBD_ORIGIN_SHELL ||
              net->bond_origin[b] == SHELLBD_ORIGIN_CONNECT);
    if (net->bond_origin[b] == SHELLBD_ORIGIN_CONNECT) n_connect++;
  }
  size_t *connect_deg = calloc(n, sizeof *connect_deg);
  shellbd_network_degrees(net, 1u << SHELLBD_ORIGIN_CONNECT, connect_deg);
  for (size_t i = 0; i < n; i++) {
    ck_assert_msg(shell_deg[i] >= (size_t)p.z && shell_deg[i] <= (size_t)p.z_max,
                  "N = %zu: bead %zu has %zu shell bonds", n, i, shell_deg[i]);
    ck_assert_uint_eq(all_deg[i], shell_deg[i] + connect_deg[i]);
  }
  ck_assert_uint_eq(shellbd_network_components(net, NULL), 1);
  const double mean_z = 2.0 * (double)net->n_bonds / (double)n;
  printf("build N = %zu, R = %.4f: <z> = %.4f, %zu connect bonds\n", n, R,
         mean_z, n_connect);
  /* the paper: <z> ~ 6.5 */
  ck_assert_double_ge(mean_z, 6.0);
  ck_assert_double_le(mean_z, 7.0);

  /* bonds: harmonic, k_bond, rest length = separation (no motion after
   * bonding; 8 eps relative for the evaluation order of the distance) */
  for (size_t b = 0; b < net->n_bonds; b++) {
    double d = bead_dist(net, net->bond_i[b], net->bond_j[b]);
    ck_assert_double_gt(net->rest_length[b], 0.0);
    ck_assert_close(net->rest_length[b], d, 8 * DBL_EPSILON * d);
    ck_assert(net->stiffness[b] == p.k_bond);
    ck_assert_int_eq(net->bond_kind[b], SHELLBD_BOND_HARMONIC);
  }
  /* every bead on the sphere of radius R (8 eps, as for place) */
  for (size_t i = 0; i < n; i++)
    ck_assert_msg(tu_close(bead_norm(net, i), R, 8 * DBL_EPSILON * R),
                  "N = %zu: bead %zu at |r| = %.17g, R = %.17g", n, i,
                  bead_norm(net, i), R);
  /* poles: the extremal beads along x, lowest index on ties */
  size_t lo = 0, hi = 0;
  for (size_t i = 1; i < n; i++) {
    if (net->r[i] < net->r[lo]) lo = i;
    if (net->r[i] > net->r[hi]) hi = i;
  }
  ck_assert_uint_eq(net->pole_min, lo);
  ck_assert_uint_eq(net->pole_max, hi);

  /* every parameter recorded */
  const char *beads[] = {"beads", "N", NULL}, *radius[] = {"radius", "R", NULL},
             *z[] = {"z", NULL}, *zmax[] = {"z_max", "zmax", NULL},
             *kb[] = {"k_bond", "kbond", NULL}, *ke[] = {"k_exc", "kexc", NULL},
             *tau[] = {"tau_build", "tau", NULL}, *dt[] = {"dt", NULL},
             *as[] = {"annulus_start", NULL}, *st[] = {"annulus_step", NULL},
             *sd[] = {"seed", NULL}, *rng[] = {"rng", NULL};
  assert_meta_number(net->meta, beads, (double)n);
  assert_meta_number(net->meta, radius, R);
  assert_meta_number(net->meta, z, p.z);
  assert_meta_number(net->meta, zmax, p.z_max);
  assert_meta_number(net->meta, kb, p.k_bond);
  assert_meta_number(net->meta, ke, p.k_exc);
  assert_meta_number(net->meta, tau, p.tau_build);
  assert_meta_number(net->meta, dt, p.dt);
  assert_meta_number(net->meta, as, p.annulus_start);
  assert_meta_number(net->meta, st, p.annulus_step);
  assert_meta_number(net->meta, sd, (double)seed);
  ck_assert_ptr_nonnull(meta_find(net->meta, rng));
  ck_assert_str_eq(meta_find(net->meta, rng), p.rng);
  free(shell_deg);
  free(all_deg);
  free(connect_deg);
  shellbd_network_free(net);
}
END_TEST

static void assert_same_build(const shellbd_network *a,
                              const shellbd_network *b) {
  ck_assert_uint_eq(a->n_bonds, b->n_bonds);
  ck_assert(memcmp(a->r, b->r, 3 * a->n_beads * sizeof *a->r) == 0);
  ck_assert(memcmp(a->bond_i, b->bond_i, a->n_bonds * sizeof *a->bond_i) == 0);
  ck_assert(memcmp(a->bond_j, b->bond_j, a->n_bonds * sizeof *a->bond_j) == 0);
  ck_assert(memcmp(a->rest_length, b->rest_length,
                   a->n_bonds * sizeof *a->rest_length) == 0);
  ck_assert(memcmp(a->stiffness, b->stiffness,
                   a->n_bonds * sizeof *a->stiffness) == 0);
  ck_assert(memcmp(a->bond_origin, b->bond_origin,
                   a->n_bonds * sizeof *a->bond_origin) == 0);
  ck_assert_uint_eq(a->pole_min, b->pole_min);
  ck_assert_uint_eq(a->pole_max, b->pole_max);
}

START_TEST(test_deterministic) {
  shellbd_network *a = build(80, 100.0, 2385);
  shellbd_network *b = build(80, 100.0, 2385);
  assert_same_build(a, b);
  shellbd_network *c = build(80, 100.0, 2386);
  ck_assert(memcmp(a->r, c->r, 3 * 80 * sizeof *a->r) != 0);
  shellbd_network_free(a);
  shellbd_network_free(b);
  shellbd_network_free(c);
}
END_TEST

/* The mixing rule and the generator are honoured. */
START_TEST(test_build_options) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = 80;
  p.radius = 2.0;
  p.tau_build = 5.0;
  shellbd_network *net = NULL, *other = NULL;
  shellbd_error err = {0};
  for (int mixing = 0; mixing < 2; mixing++) {
    p.mixing = mixing;
    ck_assert_int_eq(shellbd_build_shell(&p, &net, &err), SHELLBD_OK);
    ck_assert_int_eq(net->mixing, mixing);
    shellbd_network_free(net);
  }
  ck_assert_int_eq(shellbd_build_shell(&p, &net, &err), SHELLBD_OK);
  p.rng = "taus2";
  ck_assert_int_eq(shellbd_build_shell(&p, &other, &err), SHELLBD_OK);
  ck_assert(memcmp(net->r, other->r, 3 * 80 * sizeof *net->r) != 0);
  shellbd_network_free(net);
  shellbd_network_free(other);
}
END_TEST

/* ------------------------------------------------- the authors' build */

/* resize_box by hand, R = 1: a shell of width 4 in a box of 4.05 grows the
 * box along x to 1.14 * 1.25 * (4 + 0.75) and along y, z to 1.09 * 4.05
 * (1.38 * 4 > 4.05); a shell of width 2 in that box changes nothing along x
 * (1.25 * 2.75 = 3.4375 lies in [0.73 lx, lx]) and shrinks y, z only when
 * ly > 6. */
START_TEST(test_box_rule) {
  shellbd_build_box box;
  shellbd_build_box_init(&box, 1.0);
  ck_assert(box.lx == 4.05 && box.ly == 4.05);
  ck_assert_int_eq(shellbd_build_box_resize(&box, 1.0, 4, 4, 4), 1);
  ck_assert_close(box.lx, 1.14 * 1.25 * 4.75, 1e-15);
  ck_assert_close(box.ly, 1.09 * 4.05, 1e-15);
  shellbd_build_box b2 = { 4.0, 4.0 };
  ck_assert_int_eq(shellbd_build_box_resize(&b2, 1.0, 2.0, 2.0, 2.0), 0);
  ck_assert(b2.lx == 4.0 && b2.ly == 4.0); /* 2 < 0.6 * 4 but ly <= 6 */
  shellbd_build_box b3 = { 4.0, 10.0 };
  ck_assert_int_eq(shellbd_build_box_resize(&b3, 1.0, 2.0, 2.0, 2.0), 1);
  ck_assert(b3.lx == 4.0 && b3.ly == 9.0);
  shellbd_build_box b4 = { 10.0, 4.0 }; /* 1.25 * 2.75 < 7.3: shrink x */
  ck_assert_int_eq(shellbd_build_box_resize(&b4, 1.0, 2.0, 2.5, 2.5), 1);
  ck_assert(b4.lx == 9.0 && b4.ly == 4.0);
}
END_TEST

/* The box poles: nearest to (-lx/2, 0, 0) and (lx/2, 0, 0), which need
 * not be the extremal beads along x. */
START_TEST(test_box_poles) {
  const double xyz[4][3] = {
      {-1.0, 0.9, 0.0}, {-0.9, 0.0, 0.0}, {1.0, 0.9, 0.0}, {0.95, 0.0, 0.0}};
  shellbd_network *net = shellbd_network_alloc(4);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < 4; i++)
    for (int d = 0; d < 3; d++) net->r[(size_t)d * 4 + i] = xyz[i][d];
  shellbd_build_box box = { .lx = 4.0, .ly = 4.0 };
  size_t lo, hi;
  shellbd_build_box_poles(net, &box, &lo, &hi);
  ck_assert_uint_eq(lo, 1); /* 1.1^2 = 1.21 < 1^2 + 0.81 */
  ck_assert_uint_eq(hi, 3);
  shellbd_network_find_poles(net, net->r, &lo, &hi);
  ck_assert_uint_eq(lo, 0);
  ck_assert_uint_eq(hi, 2);
  shellbd_network_free(net);
}
END_TEST

/* floor(N frac) loaded beads per pole must be one. */
START_TEST(test_load_fraction) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = 40;
  p.radius = sqrt(2.0);
  p.tau_build = 0.5;
  const double ok[] = {0.025, 0.049}, bad[] = {0.02, 0.05, 0.5};
  shellbd_error err = {0};
  shellbd_network *net = NULL;
  for (size_t k = 0; k < 2; k++) {
    p.load_fraction = ok[k];
    ck_assert_msg(shellbd_build_shell(&p, &net, &err) == SHELLBD_OK, "%s",
                  err.message);
    shellbd_network_free(net);
    net = NULL;
  }
  for (size_t k = 0; k < 3; k++) {
    p.load_fraction = bad[k];
    ck_assert_int_eq(shellbd_build_shell(&p, &net, &err), SHELLBD_EINVAL);
    ck_assert_ptr_null(net);
    ck_assert_msg(strstr(err.message, "load-fraction") != NULL, "%s",
                  err.message);
  }
}
END_TEST

/* Post-bond steps end with the centre of mass at the origin; the preset
 * sets the code's values. */
START_TEST(test_code_build) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  ck_assert(p.drag == 1 && p.recentre_every == 0 && p.post_bond_steps == 0
            && p.pole_rule == SHELLBD_POLES_EXTREMAL && p.load_fraction == 0);
  shellbd_preset_build(SHELLBD_PRESET_AUTHORS_CODE, 1e-3, &p);
  ck_assert(p.drag == 1000 && p.recentre_every == 25000
            && p.post_bond_steps == 10 && p.pole_rule == SHELLBD_POLES_BOX
            && p.mixing == SHELLBD_MIXING_CODE);
  p.beads = 80;
  p.radius = 2;
  p.tau_build = 20;
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_shell(&p, &net, &err) == SHELLBD_OK, "%s",
                err.message);
  for (int d = 0; d < 3; d++) {
    double sum = 0;
    for (size_t i = 0; i < 80; i++) sum += net->r[(size_t)d * 80 + i];
    ck_assert_close(sum / 80, 0.0, 1e-14); /* round-off of 80 sums ~ 2 a */
  }
  ck_assert_str_eq(shellbd_meta_get(net->meta, "build.poles"), "box");
  shellbd_network_free(net);
  shellbd_preset_build(SHELLBD_PRESET_PAPER, 1e-3, &p);
  ck_assert(p.drag == 1 && p.recentre_every == 0 && p.post_bond_steps == 0
            && p.pole_rule == SHELLBD_POLES_EXTREMAL);
}
END_TEST

/* Per build: the mean over beads of the shortest rest length at the bead,
 * and the fraction of bonds longer than a. */
static void construction_stats(const shellbd_network *net, double *nn,
                               double *longer) {
  size_t n = net->n_beads, count = 0;
  double *shortest = malloc(n * sizeof *shortest);
  ck_assert_ptr_nonnull(shortest);
  for (size_t i = 0; i < n; i++) shortest[i] = INFINITY;
  for (size_t b = 0; b < net->n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    double rest = net->rest_length[b];
    if (rest < shortest[i]) shortest[i] = rest;
    if (rest < shortest[j]) shortest[j] = rest;
    count += rest > 1.0;
  }
  double sum = 0;
  for (size_t i = 0; i < n; i++) sum += shortest[i];
  free(shortest);
  *nn = sum / (double)n;
  *longer = (double)count / (double)net->n_bonds;
}

/* The authors' construction at kT = 1e-3 (mobility 1000 times lower) gives
 * less relaxed shells than the paper's drag 1, as measured with the
 * authors' program itself (N = 250, sigma = 20): per-bead shortest bond
 * 0.763 a against 0.800 a, 11 % against 6 % of bonds longer than a.  Six
 * seed-paired builds of each; the paired differences' mean must lie beyond
 * 4 SE of zero in the measured direction (SE = sd / sqrt(6), 5 degrees of
 * freedom: P(|t| > 4) ~ 0.01), and the nearest-neighbour gap must agree
 * with the authors' program's 0.037 within 4 combined SE (theirs: the gap
 * was 73 of its SE, 5.1e-4). */
START_TEST(test_code_construction_stats) {
  enum { S = 6 };
  double d_nn[S], d_long[S], code_nn = 0, code_long = 0;
  for (int s = 0; s < S; s++) {
    double nn[2], longer[2];
    for (int preset = 0; preset < 2; preset++) {
      shellbd_build_params p;
      shellbd_build_params_default(&p);
      shellbd_preset_build(preset, 1e-3, &p);
      p.beads = 250;
      p.radius = sqrt(250.0 / 20.0);
      p.seed = (unsigned long)(1 + s);
      shellbd_network *net = NULL;
      shellbd_error err = {0};
      ck_assert_msg(shellbd_build_shell(&p, &net, &err) == SHELLBD_OK, "%s",
                    err.message);
      construction_stats(net, &nn[preset], &longer[preset]);
      shellbd_network_free(net);
    }
    d_nn[s] = nn[SHELLBD_PRESET_AUTHORS_CODE] - nn[SHELLBD_PRESET_PAPER];
    d_long[s] = longer[SHELLBD_PRESET_AUTHORS_CODE] - longer[SHELLBD_PRESET_PAPER];
    code_nn += nn[SHELLBD_PRESET_AUTHORS_CODE] / S;
    code_long += longer[SHELLBD_PRESET_AUTHORS_CODE] / S;
  }
  double m[2] = {0, 0}, v[2] = {0, 0};
  for (int s = 0; s < S; s++) {
    m[0] += d_nn[s] / S;
    m[1] += d_long[s] / S;
  }
  for (int s = 0; s < S; s++) {
    v[0] += (d_nn[s] - m[0]) * (d_nn[s] - m[0]) / (S - 1);
    v[1] += (d_long[s] - m[1]) * (d_long[s] - m[1]) / (S - 1);
  }
  double se_nn = sqrt(v[0] / S), se_long = sqrt(v[1] / S);
  fprintf(stderr,
          "authors-code - paper at kT 1e-3: nn %.4f +- %.4f (code %.4f), "
          "bonds > a %.4f +- %.4f (code %.4f)\n",
          m[0], se_nn, code_nn, m[1], se_long, code_long);
  ck_assert_msg(m[0] < -4 * se_nn, "nn gap %g, SE %g", m[0], se_nn);
  ck_assert_msg(m[1] > 4 * se_long, "long-bond gap %g, SE %g", m[1], se_long);
  double se_gap = sqrt(se_nn * se_nn + 5.1e-4 * 5.1e-4);
  ck_assert_msg(fabs(-m[0] - 0.037) <= 4 * se_gap,
                "nn gap %g against the code's 0.037, 4 SE = %g", -m[0],
                4 * se_gap);
}
END_TEST

static Suite *build_suite(void) {
  Suite *s = suite_create("build");
  TCase *tc = tcase_create("params");
  tcase_add_test(tc, test_params_default);
  tcase_add_loop_test(tc, test_params_refused, 0,
                      (int)(sizeof bad_names / sizeof bad_names[0]));
  tcase_add_test(tc, test_unknown_rng);
  suite_add_tcase(s, tc);

  tc = tcase_create("steps");
  tcase_set_timeout(tc, 30);  /* relaxations of N = 80, 150: ~1 s each */
  tcase_add_test(tc, test_place);
  tcase_add_test(tc, test_relax);
  tcase_add_test(tc, test_bond_by_hand);
  tcase_add_loop_test(tc, test_bond_reference, 0, 3);
  tcase_add_test(tc, test_connect_two);
  tcase_add_test(tc, test_connect_three);
  tcase_add_test(tc, test_connect_isolated);
  suite_add_tcase(s, tc);

  tc = tcase_create("shells");
  /* full builds: N = 2000 takes the longest (see the report in the
   * summary of make check); generous against slow machines */
  tcase_set_timeout(tc, 300);
  tcase_add_loop_test(tc, test_shell, 0,
                      (int)(sizeof shell_sizes / sizeof shell_sizes[0]));
  tcase_add_test(tc, test_deterministic);
  tcase_add_test(tc, test_build_options);
  suite_add_tcase(s, tc);

  tc = tcase_create("authors-code");
  tcase_set_timeout(tc, 300); /* 12 builds of N = 250, ~1 s each */
  tcase_add_test(tc, test_box_rule);
  tcase_add_test(tc, test_box_poles);
  tcase_add_test(tc, test_load_fraction);
  tcase_add_test(tc, test_code_build);
  tcase_add_test(tc, test_code_construction_stats);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(build_suite()); }
