/* tests/check_observe.c: observe.h, shape observables on shapes whose
 * answers are known in closed form.
 *
 *  sphere  golden-spiral points on a sphere of radius R: f_0 = R/4, the
 *          extents 2R, f_n (n >= 1) ~ 0;
 *  ring    a planar ring r = R (1 + eps cos 3 phi) in the y-z plane:
 *          f_0 = R/pi, f_3 = R eps / (2 pi), the others 0; invariant under
 *          translation and rotation about x;
 *  box     extents of a box-shaped set, extremal beads first and last;
 *  species beads of species 1 change nothing; pole_distance uses the
 *          network's poles; no shell bead is an error;
 *  table   the descriptor table: every row's field, index and name agree,
 *          the column lists of the file formats (docs/formats.md) are its
 *          rows; and its recipe followed on a table of this test's own,
 *          one row more (the radius of gyration) and its computation. */
#define _GNU_SOURCE /* open_memstream */
#include <float.h>
#include <gsl/gsl_rng.h>
#include "shellbd.h"
#include "testutil.h"

/* Golden-spiral ("Fibonacci") points, polar axis x: u_k = 1 - (2k + 1)/N,
 * x = R u_k, (y, z) = R sqrt(1 - u_k^2) (cos k g, sin k g), g = pi (3 -
 * sqrt 5).  Equal-area bands in u, so the points are quasi-uniform. */
static shellbd_network *spiral(size_t n, double R) {
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  const double g = M_PI * (3.0 - sqrt(5.0));
  for (size_t k = 0; k < n; k++) {
    double u = 1.0 - (2.0 * (double)k + 1.0) / (double)n;
    double rp = sqrt(fmax(0.0, 1.0 - u * u));
    net->r[k] = R * u;
    net->r[n + k] = R * rp * cos(g * (double)k);
    net->r[2 * n + k] = R * rp * sin(g * (double)k);
  }
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  return net;
}

/* f_0 = (1/(pi N)) sum_j r_perp,j.  For a uniform sphere r_perp = R sin
 * theta (theta from the x axis) and <sin theta> = int_0^pi sin^2 theta
 * dtheta / 2 = pi/4, so f_0 = R/4.
 * Discretisation: the spiral's u_k are the midpoints of N equal bands, so
 * f_0 is the midpoint rule for (R/pi) int_{-1}^{1} sqrt(1 - u^2) du / 2;
 * the square-root endpoint singularities make its error O(N^-3/2) (not
 * O(1/N)).  Measured (independently, in double precision): error 1.01e-7
 * at N = 20000 and 1.27e-8 at 4N (ratio 8.0 = 4^1.5) for R = 3.7, i.e.
 * error ~ 0.078 R N^-3/2.  Tolerance: 0.2 R N^-3/2 (2.6 times the measured
 * error), and the error must shrink by >= 4 from N to 4N.  A normalisation
 * by N - 1 or N + 1 would be off by R/(4N) = 4.6e-5, 180 tolerances.
 * Extents: the x extent is exactly 2R (1 - 1/N).  In y and z the
 * extremal point lies within the spiral's covering radius h < R sqrt(4 pi /
 * N) of the extremal point of the sphere, so each side falls short by at
 * most h^2 / (2R): the extent is in [2R - 4 pi R / N, 2R] (measured
 * shortfall 2.3e-4 at N = 20000 against the bound 2.3e-3).
 * f_n, n >= 1: the golden angle's sums of exp(i n k g) stay bounded, so
 * |f_n| = O(R/N) (measured max 5.9e-6 at N = 20000, 3.8e-7 at 4N): bound
 * R / N. */
START_TEST(test_sphere) {
  const double R = 3.7;
  const size_t sizes[2] = {20000, 80000};
  double err0[2];
  for (int s = 0; s < 2; s++) {
    const size_t n = sizes[s];
    const double dn = (double)n;
    shellbd_network *net = spiral(n, R);
    shellbd_observables obs;
    ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_OK);
    err0[s] = obs.f0 - R / 4;
    printf("sphere N = %zu: f_0 - R/4 = %.3g, max f_n (n >= 1) = ", n, err0[s]);
    ck_assert_close(obs.f0, R / 4, 0.2 * R * pow(dn, -1.5));
    double fmax_n = 0;
    for (int m = 1; m < SHELLBD_N_MODES; m++) {
      ck_assert_msg(obs.value[SHELLBD_OBS_F0 + m] >= 0.0 && obs.value[SHELLBD_OBS_F0 + m] <= R / dn,
                    "N = %zu: f_%d = %.3g > R/N", n, m, obs.value[SHELLBD_OBS_F0 + m]);
      fmax_n = fmax(fmax_n, obs.value[SHELLBD_OBS_F0 + m]);
    }
    printf("%.3g\n", fmax_n);
    /* R u_0 - R u_{N-1}: a few roundings of numbers <= R, 8 eps R */
    ck_assert_close(obs.extension, 2 * R * (1 - 1 / dn), 8 * DBL_EPSILON * R);
    const double ty = obs.transverse_y, tz = obs.transverse_z;
    ck_assert_msg(ty <= 2 * R * (1 + 4 * DBL_EPSILON) &&
                      ty >= 2 * R - 4 * M_PI * R / dn,
                  "transverse_y %.17g", ty);
    ck_assert_msg(tz <= 2 * R * (1 + 4 * DBL_EPSILON) &&
                      tz >= 2 * R - 4 * M_PI * R / dn,
                  "transverse_z %.17g", tz);
    /* poles: the first and last spiral points, (x = +-R (1 - 1/N)) */
    ck_assert_uint_eq(net->pole_max, 0);
    ck_assert_uint_eq(net->pole_min, n - 1);
    shellbd_network_free(net);
  }
  ck_assert_msg(fabs(err0[1]) <= fabs(err0[0]) / 4,
                "f_0 error does not converge: %.3g at N, %.3g at 4N", err0[0],
                err0[1]);
}
END_TEST

/* The ring: M beads at phi_j = 2 pi j / M in the y-z plane, radius
 * r_j = R (1 + eps cos(n phi_j)), x = 0.  Its centre of mass is the origin:
 * sum_j r_j (cos phi_j, sin phi_j) contains only sums of exp(i k phi_j)
 * with k = 1, n - 1, n + 1, all nonzero mod M, which vanish.  Then
 *   (1/(pi M)) sum_j r_j exp(i m phi_j)
 *     = (R/pi) [delta_m0 + (eps/2) (delta_{m,n} + delta_{m,-n})]   (m < M - n)
 * so f_0 = R/pi, f_n = R eps/(2 pi) and f_m = 0 otherwise.  Round-off: the
 * coordinates and angles carry a few eps relative error, the sums of M
 * terms at most M eps R; divided by pi M that is < 1e-15 R.  Tolerance
 * 1e-13 R (a factor 100). */
enum { RING_M = 360, RING_N = 3 };
static const double RING_R = 2.3, RING_EPS = 0.137;

static void ring(double *r, size_t stride_n, size_t first, double x0,
                 double y0, double z0, double rot) {
  for (size_t j = 0; j < RING_M; j++) {
    double phi = 2 * M_PI * (double)j / RING_M;
    double rr = RING_R * (1 + RING_EPS * cos(RING_N * phi));
    r[first + j] = x0;
    r[stride_n + first + j] = y0 + rr * cos(phi + rot);
    r[2 * stride_n + first + j] = z0 + rr * sin(phi + rot);
  }
}

static void assert_ring_modes(const shellbd_observables *obs, double tol) {
  for (int m = 0; m < SHELLBD_N_MODES; m++) {
    double expect = m == 0 ? RING_R / M_PI
                           : m == RING_N ? RING_R * RING_EPS / (2 * M_PI) : 0.0;
    ck_assert_msg(tu_close(obs->value[SHELLBD_OBS_F0 + m], expect, tol),
                  "ring f_%d = %.17g, expected %.17g", m, obs->value[SHELLBD_OBS_F0 + m], expect);
  }
}

START_TEST(test_ring) {
  shellbd_network *net = shellbd_network_alloc(RING_M);
  ck_assert_ptr_nonnull(net);
  ring(net->r, RING_M, 0, 0.0, 0.0, 0.0, 0.0);
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  shellbd_observables obs;
  ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_OK);
  const double tol = 1e-13 * RING_R;
  assert_ring_modes(&obs, tol);
  ck_assert_close(obs.extension, 0.0, 0.0);  /* every x is 0: exactly 0 */
  /* y extent: max y = R (1 + eps) at phi = 0 (r and cos phi both maximal);
   * the minimum is not at phi = pi for eps > 1/10, so only the maximum is
   * checked in closed form, and the extent is at least R(1+eps) + R(1-eps) */
  ck_assert_double_ge(obs.transverse_y, 2 * RING_R * (1 - 4 * DBL_EPSILON));
  ck_assert_double_ge(obs.transverse_z, 2 * RING_R * (1 - 4 * DBL_EPSILON));
  ck_assert_double_le(obs.transverse_y, 2 * RING_R * (1 + RING_EPS));

  /* translated off the origin (f_n are about the centre of mass) and rotated
   * about x (|f_n| are invariant): the same modes.  The offset of size ~1
   * adds ~eps to each coordinate, far inside the tolerance. */
  ring(net->r, RING_M, 0, 1.1, 0.37, -0.52, 0.4);
  ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_OK);
  assert_ring_modes(&obs, tol);
  shellbd_network_free(net);
}
END_TEST

/* shellbd_observe_modes beyond n = 8 and across its blocks of 64 modes:
 * the ring above with its bump at n = 23, 130 modes.  The M = 360 points
 * are equally spaced, so sum_j e^{i m phi_j} vanishes unless m = 0 mod 360:
 * f_0 = R/pi, f_23 = R eps/(2 pi), every other f_m = 0 for m < 337.  The
 * recurrence e^{i m phi} = e^{i phi}^m carries about m eps relative error,
 * so the sums of M terms divided by pi M are off by < 130 eps R / pi ~
 * 1e-14 R; tolerance 1e-12 R.  Its first nine values are shellbd_observe's
 * f[] bit for bit (the same sums in the same order). */
START_TEST(test_ring_spectrum) {
  shellbd_network *net = shellbd_network_alloc(RING_M);
  ck_assert_ptr_nonnull(net);
  enum { COUNT = 130, BUMP = 23 };
  for (size_t j = 0; j < RING_M; j++) {
    double phi = 2 * M_PI * (double)j / RING_M;
    double rr = RING_R * (1 + RING_EPS * cos(BUMP * phi));
    net->r[j] = 0.2;
    net->r[RING_M + j] = 0.3 + rr * cos(phi);
    net->r[2 * RING_M + j] = -0.1 + rr * sin(phi);
  }
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  double f[COUNT];
  ck_assert_int_eq(shellbd_observe_modes(net, net->r, COUNT, f), SHELLBD_OK);
  for (int m = 0; m < COUNT; m++) {
    double expect = m == 0 ? RING_R / M_PI
                           : m == BUMP ? RING_R * RING_EPS / (2 * M_PI) : 0.0;
    ck_assert_msg(tu_close(f[m], expect, 1e-12 * RING_R),
                  "ring f_%d = %.17g, expected %.17g", m, f[m], expect);
  }
  shellbd_observables obs;
  ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_OK);
  for (int m = 0; m < SHELLBD_N_MODES; m++)
    ck_assert_msg(obs.value[SHELLBD_OBS_F0 + m] == f[m], "f_%d: %.17g from observe, %.17g from "
                  "observe_modes", m, obs.value[SHELLBD_OBS_F0 + m], f[m]);
  /* no shell bead: refused */
  for (size_t j = 0; j < RING_M; j++)
    net->species[j] = SHELLBD_SPECIES_POLYMER;
  ck_assert_int_eq(shellbd_observe_modes(net, net->r, COUNT, f),
                   SHELLBD_EINVAL);
  shellbd_network_free(net);
}
END_TEST

/* Species-1 beads far out, interleaved with the ring's beads, and two
 * species-1 beads on the x axis: nothing changes.  The shell beads and
 * their order are the same, so the same sums are formed; 1e-13 R as above
 * covers any difference in evaluation. */
START_TEST(test_species_excluded) {
  const size_t n = RING_M + 3 * 40;
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  net->n_species = 2;
  snprintf(net->species_table[1].name, 32, "polymer");
  net->species_table[1].diameter = 0.8;
  net->species_table[1].k_exc = 200.0;
  /* bead layout: 40 groups of (9 ring beads, 3 polymer beads) */
  double ringr[3 * RING_M];
  ring(ringr, RING_M, 0, 0.0, 0.0, 0.0, 0.0);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 5);
  size_t k = 0, next_ring = 0;
  for (size_t g = 0; g < 40; g++) {
    for (int q = 0; q < 9; q++, k++, next_ring++)
      for (int c = 0; c < 3; c++)
        net->r[c * n + k] = ringr[c * RING_M + next_ring];
    for (int q = 0; q < 3; q++, k++) {
      net->species[k] = 1;
      for (int c = 0; c < 3; c++)
        net->r[c * n + k] = 50.0 * (gsl_rng_uniform(rng) - 0.3);
    }
  }
  /* two polymer beads exactly on the x axis, far along it */
  net->r[n - 1] = 80.0; net->r[2 * n - 1] = 0.0; net->r[3 * n - 1] = 0.0;
  net->r[n - 2] = -80.0; net->r[2 * n - 2] = 0.0; net->r[3 * n - 2] = 0.0;
  ck_assert_uint_eq(next_ring, RING_M);
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  ck_assert_int_eq(net->species[net->pole_min], 0);
  ck_assert_int_eq(net->species[net->pole_max], 0);
  shellbd_observables obs;
  ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_OK);
  assert_ring_modes(&obs, 1e-13 * RING_R);
  ck_assert_close(obs.extension, 0.0, 0.0);  /* shell x are all 0: exact */
  ck_assert_double_le(obs.transverse_y, 2 * RING_R * (1 + RING_EPS));
  ck_assert_double_le(obs.transverse_z, 2 * RING_R * (1 + RING_EPS));
  /* no shell bead at all */
  for (size_t i = 0; i < n; i++) net->species[i] = 1;
  ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_EINVAL);
  gsl_rng_free(rng);
  shellbd_network_free(net);
}
END_TEST

/* A box [x0, x1] x [y0, y1] x [z0, z1]: eight corners and random interior
 * points.  The extents are differences of two given doubles, formed exactly
 * as max - min: a tolerance of 4 eps times the extent allows for any other
 * evaluation order.  loop 0: bead 0 is the minimal corner and the last bead
 * the maximal one; loop 1: the other way round.  (A min/max scan written as
 * "if (x > max) ... else if (x < min)" started from -inf/+inf misses the
 * first bead's minimum: loop 0 catches it.) */
START_TEST(test_box) {
  const double lo[3] = {-1.37, 0.41, -3.3}, hi[3] = {2.9, 1.83, -0.2};
  const size_t n = 8 + 50;
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 11);
  size_t idx[8];
  for (int c = 0; c < 8; c++) idx[c] = (size_t)c * 7;  /* corners spread out */
  idx[0] = _i == 0 ? 0 : n - 1;   /* the all-min corner */
  idx[7] = _i == 0 ? n - 1 : 0;   /* the all-max corner */
  for (size_t i = 0; i < n; i++)
    for (int c = 0; c < 3; c++)
      net->r[c * n + i] = lo[c] + (hi[c] - lo[c]) * (0.05 + 0.9 * gsl_rng_uniform(rng));
  for (int corner = 0; corner < 8; corner++)
    for (int c = 0; c < 3; c++)
      net->r[c * n + idx[corner]] = (corner >> c) & 1 ? hi[c] : lo[c];
  net->pole_min = idx[0];
  net->pole_max = idx[7];
  shellbd_observables obs;
  ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_OK);
  ck_assert_close(obs.extension, hi[0] - lo[0], 4 * DBL_EPSILON * 4.27);
  ck_assert_close(obs.transverse_y, hi[1] - lo[1], 4 * DBL_EPSILON * 1.42);
  ck_assert_close(obs.transverse_z, hi[2] - lo[2], 4 * DBL_EPSILON * 3.1);
  /* poles at opposite corners: the box diagonal */
  const double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
                           (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           (hi[2] - lo[2]) * (hi[2] - lo[2]));
  ck_assert_close(obs.pole_distance, diag, 8 * DBL_EPSILON * diag);
  gsl_rng_free(rng);
  shellbd_network_free(net);
}
END_TEST

/* pole_distance is |r_pole_max - r_pole_min| for the network's poles,
 * whichever beads they are: beads 3 and 7 differ by (3, 4, 12), length 13
 * (exact in binary: the coordinates are multiples of 1/4). */
START_TEST(test_pole_distance) {
  shellbd_network *net = shellbd_network_alloc(9);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < 9; i++)
    for (int c = 0; c < 3; c++) net->r[c * 9 + i] = 0.25 * (double)((i * 5 + c) % 7);
  const double a[3] = {0.5, 1.25, -2.0}, b[3] = {3.5, 5.25, 10.0};
  for (int c = 0; c < 3; c++) {
    net->r[c * 9 + 3] = a[c];
    net->r[c * 9 + 7] = b[c];
  }
  net->pole_min = 7;  /* deliberately not the extremal beads' order */
  net->pole_max = 3;
  shellbd_observables obs;
  ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_OK);
  /* exact inputs, a correctly rounded sqrt of the exact 169: 4 eps allows
   * other evaluations */
  ck_assert_close(obs.pole_distance, 13.0, 4 * DBL_EPSILON * 13.0);
  /* positions passed in, not net->r, are observed */
  double r2[27];
  for (int k = 0; k < 27; k++) r2[k] = 2.0 * net->r[k];
  ck_assert_int_eq(shellbd_observe(net, r2, &obs), SHELLBD_OK);
  ck_assert_close(obs.pole_distance, 26.0, 4 * DBL_EPSILON * 26.0);
  shellbd_network_free(net);
}
END_TEST

/* A single shell bead: extents 0, f_0 = 0 (r_perp = 0 about itself), all
 * exactly (x - x = 0; the centre of mass of one bead is that bead). */
START_TEST(test_single_bead) {
  shellbd_network *net = shellbd_network_alloc(1);
  ck_assert_ptr_nonnull(net);
  net->r[0] = 1.5; net->r[1] = -2.0; net->r[2] = 0.25;
  shellbd_observables obs;
  ck_assert_int_eq(shellbd_observe(net, net->r, &obs), SHELLBD_OK);
  ck_assert_close(obs.extension, 0.0, 0.0);
  ck_assert_close(obs.transverse_y, 0.0, 0.0);
  ck_assert_close(obs.pole_distance, 0.0, 0.0);
  for (int m = 0; m < SHELLBD_N_MODES; m++) {
    ck_assert(isfinite(obs.value[SHELLBD_OBS_F0 + m]));
    ck_assert_close(obs.value[SHELLBD_OBS_F0 + m], 0.0, 0.0);
  }
  shellbd_network_free(net);
}
END_TEST

/* ---- the descriptor table ------------------------------------------------ */

/* Every row: its field and value[SHELLBD_OBS_<ID>] are one storage, its name
 * is its field's, and the row of the table is that index's. */
#define CHECK_ROW_(ID, field, u, out, text)                                   \
  ck_assert_ptr_eq(&obs.field, &obs.value[SHELLBD_OBS_##ID]);                 \
  ck_assert_str_eq(shellbd_observe_name(SHELLBD_OBS_##ID), #field);           \
  ck_assert_str_eq(table[SHELLBD_OBS_##ID].unit, u);                          \
  ck_assert_uint_eq(table[SHELLBD_OBS_##ID].outputs, out);                    \
  ck_assert_str_eq(table[SHELLBD_OBS_##ID].description, text);                \
  rows++;

START_TEST(test_table_rows) {
  const shellbd_observable_desc *table = shellbd_observe_table();
  shellbd_observables obs;
  int rows = 0;
  SHELLBD_OBSERVABLES(CHECK_ROW_)
  ck_assert_int_eq(rows, SHELLBD_OBS_COUNT);
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++) {
    ck_assert_ptr_eq(shellbd_observe_name(o), table[o].name);
    /* a column name: lower case, digits and '_', unique */
    ck_assert_uint_gt(strlen(table[o].name), 0);
    ck_assert_uint_eq(strspn(table[o].name, "abcdefghijklmnopqrstuvwxyz0123456789_"),
                      strlen(table[o].name));
    ck_assert_uint_gt(strlen(table[o].unit), 0);
    ck_assert_uint_gt(strlen(table[o].description), 0);
    for (int q = 0; q < o; q++)
      ck_assert_str_ne(table[q].name, table[o].name);
  }
  ck_assert_str_eq(shellbd_observe_name(-1), "unknown");
  ck_assert_str_eq(shellbd_observe_name(SHELLBD_OBS_COUNT), "unknown");
  /* f_n by index is the row F<n> */
  for (int m = 0; m < SHELLBD_N_MODES; m++) {
    char name[8];
    snprintf(name, sizeof name, "f%d", m);
    ck_assert_str_eq(shellbd_observe_name(SHELLBD_OBS_F0 + m), name);
  }
}
END_TEST

/* The column lists of the files, as docs/formats.md states them (written by
 * hand there and here): run's and solve's per-configuration columns, the
 * T = 0 reference curve's, and every row (the protocol's samples and
 * checkpoints, the sweep's results).  A row added to the table changes one
 * of these on purpose; this test then says which files change. */
START_TEST(test_table_formats) {
  const shellbd_observable_desc *table = shellbd_observe_table();
  char buffer[512];
  const char *frame = "extension,pole_distance,transverse_y,transverse_z,"
                      "f0,f1,f2,f3,f4,f5,f6,f7,f8";
  const char *tzero = "extension,pole_distance,transverse_y,transverse_z";
  const char *all = "extension pole_distance transverse_y transverse_z "
                    "transverse f0 f1 f2 f3 f4 f5 f6 f7 f8";
  ck_assert_uint_eq(shellbd_observe_names(buffer, sizeof buffer, table,
                                          SHELLBD_OBS_COUNT, SHELLBD_OBS_FRAME, ","),
                    strlen(frame));
  ck_assert_str_eq(buffer, frame);
  shellbd_observe_names(buffer, sizeof buffer, table, SHELLBD_OBS_COUNT,
                        SHELLBD_OBS_TZERO, ",");
  ck_assert_str_eq(buffer, tzero);
  shellbd_observe_names(buffer, sizeof buffer, table, SHELLBD_OBS_COUNT, 0, " ");
  ck_assert_str_eq(buffer, all);
  /* both bits: the rows that have both */
  shellbd_observe_names(buffer, sizeof buffer, table, SHELLBD_OBS_COUNT,
                        SHELLBD_OBS_FRAME | SHELLBD_OBS_TZERO, ",");
  ck_assert_str_eq(buffer, tzero);
  /* too small a buffer: the whole length returned, a NUL-terminated prefix
   * kept; none at all: only the length */
  char small[12];
  ck_assert_uint_eq(shellbd_observe_names(small, sizeof small, table,
                                          SHELLBD_OBS_COUNT, SHELLBD_OBS_TZERO, ","),
                    strlen(tzero));
  ck_assert_str_eq(small, "extension,p");
  ck_assert_uint_eq(shellbd_observe_names(NULL, 0, table, SHELLBD_OBS_COUNT, 0, " "),
                    strlen(all));
}
END_TEST

/* The recipe of observe.h followed on a table of this test's own: one row
 * more, the radius of gyration R_g = sqrt(<|r - r_cm|^2>) over the shell
 * beads, and its computation.  The struct, the indices, the names and the
 * CSV columns follow from the row; the rows before it keep their places. */
#define TEST_OBSERVABLES(X)                                                 \
  SHELLBD_OBSERVABLES(X)                                                    \
  X(RADIUS_OF_GYRATION, radius_of_gyration, "a", SHELLBD_OBS_FRAME,         \
    "R_g = sqrt(<|r - r_cm|^2>) over the shell beads")

#define TEST_INDEX_(ID, field, unit, outputs, description) TEST_OBS_##ID,
enum { TEST_OBSERVABLES(TEST_INDEX_) TEST_OBS_COUNT };
typedef union {
  struct { TEST_OBSERVABLES(SHELLBD_OBS_FIELD_) };
  double value[TEST_OBS_COUNT];
} test_observables;
static const shellbd_observable_desc test_table[TEST_OBS_COUNT] = {
  TEST_OBSERVABLES(SHELLBD_OBS_ROW_)
};

/* The computation: shellbd_observe's rows, then R_g. */
static int test_observe(const shellbd_network *net, const double *r,
                        test_observables *obs) {
  shellbd_observables base;
  int status = shellbd_observe(net, r, &base);
  if (status != SHELLBD_OK) return status;
  memcpy(obs->value, base.value, sizeof base.value);
  size_t n = net->n_beads, shell = 0;
  double c[3] = { 0, 0, 0 }, s2 = 0;
  for (size_t i = 0; i < n; i++)
    if (net->species[i] == SHELLBD_SPECIES_SHELL) {
      for (int k = 0; k < 3; k++) c[k] += r[k * n + i];
      shell++;
    }
  for (int k = 0; k < 3; k++) c[k] /= (double)shell;
  for (size_t i = 0; i < n; i++)
    if (net->species[i] == SHELLBD_SPECIES_SHELL)
      for (int k = 0; k < 3; k++)
        s2 += (r[k * n + i] - c[k]) * (r[k * n + i] - c[k]);
  obs->radius_of_gyration = sqrt(s2 / (double)shell);
  return SHELLBD_OK;
}

START_TEST(test_table_recipe) {
  /* the rows before the new one are the library's, at the same indices */
  ck_assert_int_eq(TEST_OBS_COUNT, SHELLBD_OBS_COUNT + 1);
  ck_assert_int_eq(TEST_OBS_RADIUS_OF_GYRATION, SHELLBD_OBS_COUNT);
  ck_assert_int_eq(TEST_OBS_F8, SHELLBD_OBS_F8);
  const shellbd_observable_desc *table = shellbd_observe_table();
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
    ck_assert_str_eq(test_table[o].name, table[o].name);
  /* the octahedron of half-diagonal 2.385 about (0.7, -1.3, 0.4): r_cm is
   * its centre, every bead at 2.385 from it, so R_g = 2.385 up to the
   * rounding of the shifted coordinates (a few ulp of 2.385) */
  const double h = 2.385, centre[3] = { 0.7, -1.3, 0.4 };
  shellbd_network *net = shellbd_network_alloc(6);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < 6; i++)
    for (int k = 0; k < 3; k++)
      net->r[k * 6 + i] = centre[k] + ((size_t)k == i / 2 ? (i % 2 ? -h : h) : 0.0);
  net->pole_max = 0;
  net->pole_min = 1;
  test_observables obs;
  ck_assert_int_eq(test_observe(net, net->r, &obs), SHELLBD_OK);
  ck_assert_close(obs.radius_of_gyration, h, 8 * DBL_EPSILON * h);
  ck_assert_ptr_eq(&obs.radius_of_gyration, &obs.value[TEST_OBS_RADIUS_OF_GYRATION]);
  ck_assert_close(obs.extension, 2 * h, 8 * DBL_EPSILON * h);
  /* the per-configuration header gains one column, at the end */
  char mine[512], extended[512];
  shellbd_observe_names(mine, sizeof mine, table, SHELLBD_OBS_COUNT,
                        SHELLBD_OBS_FRAME, ",");
  shellbd_observe_names(extended, sizeof extended, test_table, TEST_OBS_COUNT,
                        SHELLBD_OBS_FRAME, ",");
  ck_assert_str_eq(extended + strlen(mine), ",radius_of_gyration");
  ck_assert(strncmp(extended, mine, strlen(mine)) == 0);
  /* and its row one cell more: the library's cells, then R_g */
  char *a = NULL, *b = NULL;
  size_t na = 0, nb = 0;
  FILE *fa = open_memstream(&a, &na), *fb = open_memstream(&b, &nb);
  ck_assert_ptr_nonnull(fa);
  ck_assert_ptr_nonnull(fb);
  ck_assert_int_eq(shellbd_observe_write(fa, table, SHELLBD_OBS_COUNT,
                                         SHELLBD_OBS_FRAME, obs.value), SHELLBD_OK);
  ck_assert_int_eq(shellbd_observe_write(fb, test_table, TEST_OBS_COUNT,
                                         SHELLBD_OBS_FRAME, obs.value), SHELLBD_OK);
  fclose(fa);
  fclose(fb);
  char cell[64];
  snprintf(cell, sizeof cell, ",%.17g", obs.radius_of_gyration);
  ck_assert_uint_eq(nb, na + strlen(cell));
  ck_assert(strncmp(a, b, na) == 0);
  ck_assert_str_eq(b + na, cell);
  free(a);
  free(b);
  shellbd_network_free(net);
}
END_TEST

static Suite *observe_suite(void) {
  Suite *s = suite_create("observe");
  TCase *tc = tcase_create("shapes");
  tcase_set_timeout(tc, 20);  /* 100000 spiral points: well under a second */
  tcase_add_test(tc, test_sphere);
  tcase_add_test(tc, test_ring);
  tcase_add_test(tc, test_ring_spectrum);
  tcase_add_test(tc, test_species_excluded);
  tcase_add_loop_test(tc, test_box, 0, 2);
  tcase_add_test(tc, test_pole_distance);
  tcase_add_test(tc, test_single_bead);
  suite_add_tcase(s, tc);
  tc = tcase_create("table");
  tcase_add_test(tc, test_table_rows);
  tcase_add_test(tc, test_table_formats);
  tcase_add_test(tc, test_table_recipe);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(observe_suite()); }
