/* tests/check_hessian.c: the analytic Hessian of shellbd/hessian.h.
 *
 * "fd": H v against the central difference of the forces along v,
 *   D(h) = -(f(r + h v) - f(r - h v)) / (2 h),
 * component by component, within the bound of the difference:
 *   truncation  (h^2 / 6) |d^3 f / ds^3|.  A pair term's force on bead i is
 *     -k Delta + k l u(Delta) (Delta = r_i - r_j, u = Delta / |Delta|); the
 *     linear part differences exactly, and |D^3 u [w, w, w]| <= 3 |w|^3 /
 *     |Delta|^3 (the maximum over directions, reached for w orthogonal to
 *     Delta, computed when this test was written).  With w = v_i - v_j and
 *     the separation on the segment at least d - h |w|:
 *       T_i = (h^2 / 6) sum_terms k l 3 |w|^3 / (d - h |w|)^3;
 *   round-off   each force component is a sum of terms of size |k (d - l)|
 *     and F, each computed to a few ulps, and each term also carries the
 *     error k eps d of its computed distance (dominant near rest, d ~ l):
 *     |delta f| <= 8 eps S_i, S_i the sum of k (|d - l| + d) over the terms
 *     and F, and the difference divides 2 |delta f| by 2 h:
 *       R_i = 8 eps S_i / h,
 *   plus 4 eps sum_j |H_ij v_j| for the product itself.
 * The bound holds only when no term switches on or off on the segment
 * (PULL bonds at d = l, contacts at d = c): the test checks that first.
 * h = 1e-6 a balances the two (T ~ 1e-10, R ~ 1e-8 relative to H ~ 1e3).
 *
 * Configurations: built shells (Methods) deformed by zero-temperature Euler
 * steps at F = 0, 7.5 and 23.5 f0; random dense configurations of two
 * species (overlaps everywhere) with harmonic and pull-only bonds, under
 * both mixing rules. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort_vector.h>

#include "shellbd.h"
#include "shellbd/hessian.h"
#include "testutil.h"

static const double fd_step = 1e-6;

/* A built shell of n beads at the paper's density N / R^2 = 20. */
static shellbd_network *built_shell(size_t n, unsigned long seed)
{
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = n;
  p.radius = sqrt((double) n / 20.0);
  p.seed = seed;
  p.tau_build = 10; /* a shorter construction is as good a test state */
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_build_shell(&p, &net, &err) == SHELLBD_OK, "%s",
                err.message);
  return net;
}

/* Zero-temperature Euler steps under tension F: a deformed shell. */
static void deform(shellbd_network *net, double tension, int steps)
{
  shellbd_error err = { 0 };
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 1, 0.3, &err);
  ck_assert_ptr_nonnull(bd);
  shellbd_bd_params p = { .dt = 5e-4, .drag = 1.0, .kT = 0.0,
                          .tension = tension };
  for (int k = 0; k < steps; k++)
    ck_assert_msg(shellbd_bd_step(bd, net, net->r, &p, &err) == SHELLBD_OK,
                  "%s", err.message);
  shellbd_bd_free(bd);
}

/* n beads uniformly in a cube of side `side` (dense: overlaps), species 1
 * for every third bead, `bonds` random bonds of rest length 0.7..1.3 times
 * the current separation, every other one pull-only. */
static shellbd_network *random_network(size_t n, double side, size_t bonds,
                                       int mixing, unsigned long seed)
{
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  net->n_species = 2;
  strcpy(net->species_table[1].name, "polymer");
  net->species_table[1].diameter = 0.8;
  net->species_table[1].k_exc = 213.7;
  net->species_table[0].k_exc = 97.3;
  net->mixing = mixing;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  for (size_t k = 0; k < 3 * n; k++)
    net->r[k] = side * gsl_rng_uniform(rng);
  for (size_t i = 0; i < n; i++)
    net->species[i] = i % 3 == 2 ? 1 : 0;
  for (size_t b = 0; b < bonds; b++) {
    size_t i = gsl_rng_uniform_int(rng, n), j = gsl_rng_uniform_int(rng, n);
    if (i == j)
      continue;
    double dx = net->r[i] - net->r[j], dy = net->r[n + i] - net->r[n + j],
           dz = net->r[2 * n + i] - net->r[2 * n + j];
    double d = sqrt(dx * dx + dy * dy + dz * dz);
    double rest = d * (0.7 + 0.6 * gsl_rng_uniform(rng));
    double k = 50 + 150 * gsl_rng_uniform(rng);
    ck_assert_int_eq(shellbd_network_add_bond(
                         net, i, j, rest, k,
                         b % 2 ? SHELLBD_BOND_PULL : SHELLBD_BOND_HARMONIC,
                         SHELLBD_ORIGIN_CHAIN),
                     SHELLBD_OK);
  }
  gsl_rng_free(rng);
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  return net;
}

static double sep(const shellbd_network *net, const double *r, size_t i,
                  size_t j)
{
  size_t n = net->n_beads;
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
         dz = r[2 * n + i] - r[2 * n + j];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

static double rel_norm(const shellbd_network *net, const double *v, size_t i,
                       size_t j)
{
  return sep(net, v, i, j); /* |v_i - v_j|, the same formula */
}

/* Adds one term's truncation bound and force size to beads i and j; fails
 * when the term could switch on the FD segment. */
static void add_term(const shellbd_network *net, const double *r,
                     const double *v, size_t i, size_t j, double k,
                     double l, int pull, double *trunc, double *size)
{
  double d = sep(net, r, i, j), w = rel_norm(net, v, i, j);
  double reach = fd_step * w;
  ck_assert_msg(d > 2 * reach, "beads %zu, %zu nearly coincide", i, j);
  if (pull)
    ck_assert_msg(fabs(d - l) > 2 * reach,
                  "pull bond %zu-%zu within the FD step of its rest length",
                  i, j);
  double dmin = d - reach;
  double t = fd_step * fd_step / 6 * k * l * 3 * w * w * w
             / (dmin * dmin * dmin);
  /* plus the error k eps d of the computed distance (verify/forces_fd.c) */
  double s = k * (fabs(d - l) + d);
  trunc[i] += t;
  trunc[j] += t;
  size[i] += s;
  size[j] += s;
}

/* The comparison for one configuration and one direction v. */
static void fd_check(const shellbd_network *net, const double *r,
                     double tension, const double *v)
{
  size_t n = net->n_beads, dim = 3 * n;
  double *hv = malloc(dim * sizeof *hv), *fp = malloc(dim * sizeof *fp),
         *fm = malloc(dim * sizeof *fm), *rp = malloc(dim * sizeof *rp),
         *trunc = calloc(n, sizeof *trunc), *size = calloc(n, sizeof *size);
  ck_assert(hv && fp && fm && rp && trunc && size);
  shellbd_error err = { 0 };
  shellbd_hessian *h = shellbd_hessian_alloc(n);
  ck_assert_int_eq(shellbd_hessian_compute(h, net, r, NULL, &err), SHELLBD_OK);
  shellbd_hessian_matvec(h, v, hv);
  for (size_t k = 0; k < dim; k++)
    rp[k] = r[k] + fd_step * v[k];
  ck_assert_int_eq(shellbd_forces_compute(net, rp, tension, NULL, fp, NULL),
                   SHELLBD_OK);
  for (size_t k = 0; k < dim; k++)
    rp[k] = r[k] - fd_step * v[k];
  ck_assert_int_eq(shellbd_forces_compute(net, rp, tension, NULL, fm, NULL),
                   SHELLBD_OK);
  /* The bound, term by term, with the conditions of forces.c. */
  for (size_t b = 0; b < net->n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    double l = net->rest_length[b];
    int pull = net->bond_kind[b] == SHELLBD_BOND_PULL;
    if (pull && sep(net, r, i, j) <= l) {
      ck_assert(fabs(sep(net, r, i, j) - l) > 2 * fd_step
                                                * rel_norm(net, v, i, j));
      continue;
    }
    add_term(net, r, v, i, j, net->stiffness[b], l, pull, trunc, size);
  }
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double k, c;
      shellbd_network_pair(net, net->species[i], net->species[j], &k, &c);
      double d = sep(net, r, i, j);
      ck_assert_msg(fabs(d - c) > 2 * fd_step * rel_norm(net, v, i, j),
                    "pair %zu-%zu within the FD step of contact", i, j);
      if (d < c)
        add_term(net, r, v, i, j, k, c, 0, trunc, size);
    }
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  const double eps = 2.220446049250313e-16;
  for (size_t k = 0; k < dim; k++) {
    size_t bead = k % n;
    double prod = 0;
    for (size_t e = row_ptr[k]; e < row_ptr[k + 1]; e++)
      prod += fabs(val[e] * v[col[e]]);
    double tol = trunc[bead] + 8 * eps * (size[bead] + fabs(tension)) / fd_step
                 + 4 * eps * prod;
    double fd = -(fp[k] - fm[k]) / (2 * fd_step);
    ck_assert_msg(fabs(fd - hv[k]) <= tol,
                  "component %zu: H v = %.17g, FD = %.17g, |diff| %.3g > "
                  "bound %.3g", k, hv[k], fd, fabs(fd - hv[k]), tol);
  }
  shellbd_hessian_free(h);
  free(hv);
  free(fp);
  free(fm);
  free(rp);
  free(trunc);
  free(size);
}

static double *random_direction(size_t dim, unsigned long seed)
{
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  double *v = malloc(dim * sizeof *v);
  for (size_t k = 0; k < dim; k++)
    v[k] = 2 * gsl_rng_uniform(rng) - 1;
  gsl_rng_free(rng);
  return v;
}

static const double shell_tensions[] = { 0.0, 7.5, 23.5 };

START_TEST(test_fd_built_shell)
{
  double tension = shell_tensions[_i];
  shellbd_network *net = built_shell(60, 3);
  deform(net, tension, 3000);
  for (unsigned long seed = 1; seed <= 3; seed++) {
    double *v = random_direction(3 * net->n_beads, seed);
    fd_check(net, net->r, tension, v);
    free(v);
  }
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_fd_random_two_species)
{
  int mixing = _i % 2 ? SHELLBD_MIXING_PAPER : SHELLBD_MIXING_CODE;
  shellbd_network *net = random_network(37, 2.6, 70, mixing, 11 + _i);
  double *v = random_direction(3 * net->n_beads, 101 + _i);
  fd_check(net, net->r, 4.25, v);
  free(v);
  shellbd_network_free(net);
}
END_TEST

/* ---- structure ------------------------------------------------------------ */

START_TEST(test_symmetric_sorted_diagonal)
{
  shellbd_network *net = random_network(41, 2.9, 60, SHELLBD_MIXING_CODE, 5);
  size_t dim = 3 * net->n_beads;
  shellbd_hessian *h = shellbd_hessian_alloc(net->n_beads);
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, NULL),
                   SHELLBD_OK);
  ck_assert_uint_eq(shellbd_hessian_dim(h), dim);
  double *a = malloc(dim * dim * sizeof *a);
  shellbd_hessian_to_dense(h, a);
  /* Exactly symmetric: the two blocks of a pair are the same numbers. */
  for (size_t p = 0; p < dim; p++)
    for (size_t q = 0; q < dim; q++)
      ck_assert_msg(a[p * dim + q] == a[q * dim + p], "H[%zu][%zu]", p, q);
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  ck_assert_uint_eq(row_ptr[dim], shellbd_hessian_nnz(h));
  for (size_t row = 0; row < dim; row++) {
    int diagonal = 0;
    for (size_t e = row_ptr[row]; e < row_ptr[row + 1]; e++) {
      if (e > row_ptr[row])
        ck_assert_uint_lt(col[e - 1], col[e]);
      diagonal |= col[e] == row;
    }
    ck_assert_msg(diagonal, "row %zu has no diagonal entry", row);
  }
  /* matvec equals the dense product to round-off of the sum. */
  double *v = random_direction(dim, 7), *hv = malloc(dim * sizeof *hv);
  shellbd_hessian_matvec(h, v, hv);
  for (size_t p = 0; p < dim; p++) {
    double s = 0, mag = 0;
    for (size_t q = 0; q < dim; q++) {
      s += a[p * dim + q] * v[q];
      mag += fabs(a[p * dim + q] * v[q]);
    }
    ck_assert_close(hv[p], s, 4 * 2.3e-16 * mag * 40);
  }
  free(v);
  free(hv);
  free(a);
  shellbd_hessian_free(h);
  shellbd_network_free(net);
}
END_TEST

/* The cell list and the all-pairs sum collect the same terms in the same
 * order (bonds, then pairs by (i, j)): bit-identical matrices. */
START_TEST(test_neighbour_list_identical)
{
  shellbd_network *net = built_shell(80, 9);
  deform(net, 12.5, 500);
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.3, NULL);
  shellbd_hessian *a = shellbd_hessian_alloc(net->n_beads);
  shellbd_hessian *b = shellbd_hessian_alloc(net->n_beads);
  ck_assert_int_eq(shellbd_hessian_compute(a, net, net->r, NULL, NULL),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_hessian_compute(b, net, net->r, nl, NULL),
                   SHELLBD_OK);
  size_t nnz = shellbd_hessian_nnz(a);
  ck_assert_uint_eq(nnz, shellbd_hessian_nnz(b));
  ck_assert_uint_eq(shellbd_hessian_pairs(a), shellbd_hessian_pairs(b));
  ck_assert(memcmp(shellbd_hessian_row_ptr(a), shellbd_hessian_row_ptr(b),
                   (3 * net->n_beads + 1) * sizeof(size_t)) == 0);
  ck_assert(memcmp(shellbd_hessian_col(a), shellbd_hessian_col(b),
                   nnz * sizeof(size_t)) == 0);
  ck_assert(memcmp(shellbd_hessian_val(a), shellbd_hessian_val(b),
                   nnz * sizeof(double)) == 0);
  shellbd_hessian_free(a);
  shellbd_hessian_free(b);
  shellbd_neighbours_free(nl);
  shellbd_network_free(net);
}
END_TEST

/* ---- the one-sided limits -------------------------------------------------- */

/* Two beads along x at separation d; returns H's (0,0) entry (x of bead 0
 * with itself) and (N, N) (y of bead 0). */
static void two_beads_model(double d, int bond_kind, double rest, int bonded,
                            double margin, double *hxx, double *hyy,
                            size_t *pairs)
{
  shellbd_network *net = shellbd_network_alloc(2);
  net->species_table[0].k_exc = 100;
  net->r[0] = 0.0; /* d exact: at the switching points exactly */
  net->r[1] = d;
  if (bonded)
    ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, rest, 61.5,
                                              bond_kind, SHELLBD_ORIGIN_SHELL),
                     SHELLBD_OK);
  shellbd_hessian *h = shellbd_hessian_alloc(2);
  if (margin == 0)
    ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, NULL),
                     SHELLBD_OK);
  else
    ck_assert_int_eq(shellbd_hessian_compute_model(h, net, net->r, NULL,
                                                   margin, NULL),
                     SHELLBD_OK);
  double a[36];
  shellbd_hessian_to_dense(h, a);
  *hxx = a[0];
  *hyy = a[2 * 6 + 2];
  *pairs = shellbd_hessian_pairs(h);
  shellbd_hessian_free(h);
  shellbd_network_free(net);
}

static void two_beads(double d, int bond_kind, double rest, int bonded,
                      double *hxx, double *hyy, size_t *pairs)
{
  two_beads_model(d, bond_kind, rest, bonded, 0.0, hxx, hyy, pairs);
}

START_TEST(test_contact_limits)
{
  double hxx, hyy;
  size_t pairs;
  /* Exactly at contact (d = c = 1): nothing, like forces.c. */
  two_beads(1.0, 0, 0, 0, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 0);
  ck_assert(hxx == 0 && hyy == 0);
  /* Inside: along u the stiffness k, across it t = k (d - c) / d < 0. */
  two_beads(0.75, 0, 0, 0, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 1);
  ck_assert_close(hxx, 100.0, 1e-13);
  ck_assert_close(hyy, 100.0 * (0.75 - 1.0) / 0.75, 1e-13);
  /* Coincident beads: no direction, nothing (forces.c skips d == 0). */
  two_beads(0.0, 0, 0, 0, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 0);
  /* A pull-only bond at its rest length (and out of contact): nothing. */
  two_beads(1.3, SHELLBD_BOND_PULL, 1.3, 1, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 0);
  /* ... compressed: nothing; stretched: k along, k (d - l)/d across. */
  two_beads(1.3, SHELLBD_BOND_PULL, 1.45, 1, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 0);
  two_beads(1.3, SHELLBD_BOND_PULL, 1.1, 1, &hxx, &hyy, &pairs);
  ck_assert_close(hxx, 61.5, 1e-13);
  ck_assert_close(hyy, 61.5 * (1.3 - 1.1) / 1.3, 1e-13);
  /* A harmonic bond in contact: one merged pair, the sum of both terms. */
  two_beads(0.8, SHELLBD_BOND_HARMONIC, 0.9, 1, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 1);
  ck_assert_close(hxx, 61.5 + 100.0, 1e-12);
  ck_assert_close(hyy, 61.5 * (0.8 - 0.9) / 0.8 + 100.0 * (0.8 - 1.0) / 0.8,
                  1e-12);
}
END_TEST

/* The minimiser's model (shellbd_hessian_compute_model): a pair at or just
 * beyond contact, within the margin, adds the stiffness k u u^T it has
 * once it touches (nothing across u: no tension at contact); beyond the
 * margin nothing; inside contact and for bonds, exactly H. */
START_TEST(test_model_margin)
{
  double hxx, hyy;
  size_t pairs;
  two_beads_model(1.0, 0, 0, 0, 0.05, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 1);
  ck_assert(hxx == 100.0 && hyy == 0.0);
  two_beads_model(1.04, 0, 0, 0, 0.05, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 1);
  ck_assert(hxx == 100.0 && hyy == 0.0);
  two_beads_model(1.06, 0, 0, 0, 0.05, &hxx, &hyy, &pairs);
  ck_assert_uint_eq(pairs, 0);
  two_beads_model(0.75, 0, 0, 0, 0.05, &hxx, &hyy, &pairs);
  ck_assert_close(hxx, 100.0, 1e-13);
  ck_assert_close(hyy, 100.0 * (0.75 - 1.0) / 0.75, 1e-13);
  two_beads_model(1.3, SHELLBD_BOND_PULL, 1.1, 1, 0.05, &hxx, &hyy, &pairs);
  ck_assert_close(hxx, 61.5, 1e-13);
  ck_assert_close(hyy, 61.5 * (1.3 - 1.1) / 1.3, 1e-13);
  /* margin 0 is H, entry for entry, on a built shell under tension */
  shellbd_network *net = built_shell(80, 5);
  deform(net, 7.5, 200);
  shellbd_hessian *h = shellbd_hessian_alloc(net->n_beads);
  shellbd_hessian *m = shellbd_hessian_alloc(net->n_beads);
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, &err),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_hessian_compute_model(m, net, net->r, NULL, 0.0,
                                                 &err), SHELLBD_OK);
  ck_assert_uint_eq(shellbd_hessian_nnz(h), shellbd_hessian_nnz(m));
  ck_assert(memcmp(shellbd_hessian_val(h), shellbd_hessian_val(m),
                   shellbd_hessian_nnz(h) * sizeof(double)) == 0);
  ck_assert(memcmp(shellbd_hessian_col(h), shellbd_hessian_col(m),
                   shellbd_hessian_nnz(h) * sizeof(size_t)) == 0);
  /* a positive margin adds the pairs just out of contact (a sheared
   * shell has unbonded second neighbours within 0.8 a of contact) */
  ck_assert_int_eq(shellbd_hessian_compute_model(m, net, net->r, NULL, 0.8,
                                                 &err), SHELLBD_OK);
  ck_assert(shellbd_hessian_pairs(m) > shellbd_hessian_pairs(h));
  ck_assert_int_eq(shellbd_hessian_compute_model(m, net, net->r, NULL, -0.1,
                                                 &err), SHELLBD_EINVAL);
  ck_assert(strstr(err.message, "margin") != NULL);
  ck_assert_int_eq(shellbd_hessian_compute_model(m, net, net->r, NULL, NAN,
                                                 &err), SHELLBD_EINVAL);
  shellbd_hessian_free(h);
  shellbd_hessian_free(m);
  shellbd_network_free(net);
}
END_TEST

/* ---- rigid modes -------------------------------------------------------------- */

START_TEST(test_rigid_modes)
{
  shellbd_network *net = random_network(33, 2.7, 50, SHELLBD_MIXING_CODE, 21);
  size_t n = net->n_beads, dim = 3 * n;
  ck_assert_uint_eq(shellbd_hessian_symmetries(0.0), SHELLBD_ROTATE_ALL);
  ck_assert_uint_eq(shellbd_hessian_symmetries(3.5), SHELLBD_ROTATE_X);
  ck_assert_uint_eq(shellbd_hessian_symmetries(-3.5), SHELLBD_ROTATE_X);
  double *modes = malloc(SHELLBD_MAX_RIGID_MODES * dim * sizeof *modes);
  ck_assert_uint_eq(shellbd_hessian_rigid_modes(net, net->r, SHELLBD_ROTATE_ALL,
                                                modes), 6);
  for (size_t a = 0; a < 6; a++)
    for (size_t b = 0; b < 6; b++) {
      double s = 0;
      for (size_t k = 0; k < dim; k++)
        s += modes[a * dim + k] * modes[b * dim + k];
      ck_assert_close(s, a == b ? 1.0 : 0.0, 1e-13);
    }
  ck_assert_uint_eq(shellbd_hessian_rigid_modes(net, net->r, SHELLBD_ROTATE_X,
                                                modes), 4);
  shellbd_hessian *h = shellbd_hessian_alloc(n);
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, NULL),
                   SHELLBD_OK);
  double scale = shellbd_hessian_gershgorin(h);
  double *hv = malloc(dim * sizeof *hv), *v = malloc(dim * sizeof *v),
         *f = malloc(dim * sizeof *f);
  /* Translations: H t = 0 at any configuration, to round-off. */
  for (size_t a = 0; a < 3; a++) {
    memset(v, 0, dim * sizeof *v);
    for (size_t i = 0; i < n; i++)
      v[a * n + i] = 1.0;
    shellbd_hessian_matvec(h, v, hv);
    for (size_t k = 0; k < dim; k++)
      ck_assert_close(hv[k], 0.0, 64 * 2.3e-16 * scale);
  }
  /* Rotations: H (A r) = A grad V = -A f_int (hessian.h), far from any
   * equilibrium: this configuration is full of overlaps.  About z:
   * A r = (-y, x, 0) per bead. */
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, NULL, f, NULL),
                   SHELLBD_OK);
  for (size_t i = 0; i < n; i++) {
    v[i] = -net->r[n + i];
    v[n + i] = net->r[i];
    v[2 * n + i] = 0;
  }
  shellbd_hessian_matvec(h, v, hv);
  for (size_t i = 0; i < n; i++) {
    /* -A f: (f_y, -f_x, 0) */
    ck_assert_close(hv[i], f[n + i], 1e-10 * scale);
    ck_assert_close(hv[n + i], -f[i], 1e-10 * scale);
    ck_assert_close(hv[2 * n + i], 0.0, 1e-10 * scale);
  }
  /* Beads on a line along x: no rotation about x exists. */
  shellbd_network *line = shellbd_network_alloc(4);
  for (size_t i = 0; i < 4; i++)
    line->r[i] = 1.7 * (double) i;
  ck_assert_uint_eq(shellbd_hessian_rigid_modes(line, line->r,
                                                SHELLBD_ROTATE_ALL, modes), 5);
  ck_assert_uint_eq(shellbd_hessian_rigid_modes(line, line->r,
                                                SHELLBD_ROTATE_X, modes), 3);
  shellbd_network_free(line);
  free(hv);
  free(v);
  free(f);
  free(modes);
  shellbd_hessian_free(h);
  shellbd_network_free(net);
}
END_TEST

/* ---- dense eigenvalues ----------------------------------------------------------- */

/* The lowest eigenvalues of H compressed to the complement of the modes,
 * independently: an orthonormal basis of the complement by Gram-Schmidt of
 * the unit vectors against the modes, Q_c^T H Q_c, GSL's symmetric
 * eigen-solver (not LAPACK). */
static void compressed_spectrum(const shellbd_hessian *h, const double *modes,
                                size_t m, double *lambda)
{
  size_t dim = shellbd_hessian_dim(h), nc = dim - m;
  double *basis = malloc((dim + m) * dim * sizeof *basis);
  memcpy(basis, modes, m * dim * sizeof *basis);
  size_t have = m;
  for (size_t e = 0; e < dim && have < dim; e++) {
    double *q = basis + have * dim;
    memset(q, 0, dim * sizeof *q);
    q[e] = 1;
    for (int pass = 0; pass < 2; pass++)
      for (size_t k = 0; k < have; k++) {
        double c = 0;
        for (size_t p = 0; p < dim; p++)
          c += q[p] * basis[k * dim + p];
        for (size_t p = 0; p < dim; p++)
          q[p] -= c * basis[k * dim + p];
      }
    double norm = 0;
    for (size_t p = 0; p < dim; p++)
      norm += q[p] * q[p];
    norm = sqrt(norm);
    if (norm < 1e-6)
      continue;
    for (size_t p = 0; p < dim; p++)
      q[p] /= norm;
    have++;
  }
  ck_assert_uint_eq(have, dim);
  double *hq = malloc(dim * sizeof *hq);
  gsl_matrix *c = gsl_matrix_alloc(nc, nc);
  for (size_t a = 0; a < nc; a++) {
    shellbd_hessian_matvec(h, basis + (m + a) * dim, hq);
    for (size_t b = 0; b < nc; b++) {
      double s = 0;
      for (size_t p = 0; p < dim; p++)
        s += basis[(m + b) * dim + p] * hq[p];
      gsl_matrix_set(c, b, a, s);
    }
  }
  /* symmetrise the round-off */
  for (size_t a = 0; a < nc; a++)
    for (size_t b = a + 1; b < nc; b++) {
      double s = 0.5 * (gsl_matrix_get(c, a, b) + gsl_matrix_get(c, b, a));
      gsl_matrix_set(c, a, b, s);
      gsl_matrix_set(c, b, a, s);
    }
  gsl_vector *eval = gsl_vector_alloc(nc);
  gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(nc);
  ck_assert_int_eq(gsl_eigen_symm(c, eval, w), 0);
  gsl_sort_vector(eval);
  for (size_t a = 0; a < nc; a++)
    lambda[a] = gsl_vector_get(eval, a);
  gsl_eigen_symm_free(w);
  gsl_vector_free(eval);
  gsl_matrix_free(c);
  free(hq);
  free(basis);
}

START_TEST(test_dense_lowest_against_full)
{
  unsigned rotations = _i == 0 ? SHELLBD_ROTATE_ALL : SHELLBD_ROTATE_X;
  shellbd_network *net = built_shell(30, 4);
  deform(net, 2.5, 2000);
  size_t n = net->n_beads, dim = 3 * n, k = 7;
  shellbd_hessian *h = shellbd_hessian_alloc(n);
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, NULL),
                   SHELLBD_OK);
  double *modes = malloc(SHELLBD_MAX_RIGID_MODES * dim * sizeof *modes);
  size_t m = shellbd_hessian_rigid_modes(net, net->r, rotations, modes);
  double *full = malloc(dim * sizeof *full), lambda[7];
  double *vectors = malloc(k * dim * sizeof *vectors);
  compressed_spectrum(h, modes, m, full);
  shellbd_hessian_eigen *w = shellbd_hessian_eigen_alloc(n, k);
  ck_assert_ptr_nonnull(w);
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_hessian_eigen_lowest(w, h, modes, m, k, lambda,
                                                vectors, &err), SHELLBD_OK);
  /* Both solvers are backward stable: eigenvalue errors of a few eps times
   * ||H|| (<= the Gershgorin bound) times the dimension. */
  double tol = 2.3e-16 * shellbd_hessian_gershgorin(h) * (double) dim * 4;
  for (size_t a = 0; a < k; a++)
    ck_assert_close(lambda[a], full[a], tol);
  /* The vectors are orthogonal to the modes and satisfy H x = lambda x on
   * the complement (P H x = lambda x). */
  double *hx = malloc(dim * sizeof *hx);
  for (size_t a = 0; a < k; a++) {
    const double *x = vectors + a * dim;
    for (size_t c = 0; c < m; c++) {
      double s = 0;
      for (size_t p = 0; p < dim; p++)
        s += x[p] * modes[c * dim + p];
      ck_assert_close(s, 0.0, 1e-10);
    }
    shellbd_hessian_matvec(h, x, hx);
    for (size_t c = 0; c < m; c++) {
      double s = 0;
      for (size_t p = 0; p < dim; p++)
        s += hx[p] * modes[c * dim + p];
      for (size_t p = 0; p < dim; p++)
        hx[p] -= s * modes[c * dim + p];
    }
    for (size_t p = 0; p < dim; p++)
      ck_assert_close(hx[p], lambda[a] * x[p], 1e-9 * (1 + fabs(lambda[a])));
  }
  free(hx);
  shellbd_hessian_eigen_free(w);
  free(vectors);
  free(full);
  free(modes);
  shellbd_hessian_free(h);
  shellbd_network_free(net);
}
END_TEST

/* ---- errors ------------------------------------------------------------------- */

START_TEST(test_errors)
{
  ck_assert_ptr_null(shellbd_hessian_alloc(0));
  shellbd_hessian_free(NULL);
  shellbd_hessian_eigen_free(NULL);
  ck_assert_ptr_null(shellbd_hessian_eigen_alloc(0, 3));
  ck_assert_ptr_null(shellbd_hessian_eigen_alloc(10, 0));
  ck_assert_ptr_null(shellbd_hessian_eigen_alloc(10, 31));
  shellbd_network *net = random_network(12, 2.0, 10, SHELLBD_MIXING_CODE, 2);
  shellbd_hessian *h = shellbd_hessian_alloc(13);
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, &err),
                   SHELLBD_EINVAL);
  ck_assert(strstr(err.message, "13") != NULL);
  shellbd_hessian_free(h);
  h = shellbd_hessian_alloc(12);
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, &err),
                   SHELLBD_OK);
  /* A neighbour list that cannot update (a non-finite position). */
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.3, NULL);
  net->r[5] = NAN;
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, nl, &err),
                   SHELLBD_EBLOWUP);
  net->r[5] = 0.5;
  shellbd_neighbours_free(nl);
  double modes[6 * 36], lambda[4];
  size_t m = shellbd_hessian_rigid_modes(net, net->r, SHELLBD_ROTATE_ALL,
                                         modes);
  shellbd_hessian_eigen *w = shellbd_hessian_eigen_alloc(12, 4);
  ck_assert_int_eq(shellbd_hessian_eigen_lowest(w, h, modes, m, 0, lambda,
                                                NULL, &err), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_hessian_eigen_lowest(w, h, modes, m, 5, lambda,
                                                NULL, &err), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_hessian_eigen_lowest(w, h, modes, 7, 2, lambda,
                                                NULL, &err), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_hessian_eigen_lowest(w, h, modes, m, 4, lambda,
                                                NULL, &err), SHELLBD_OK);
  for (int a = 1; a < 4; a++)
    ck_assert(lambda[a - 1] <= lambda[a]);
  shellbd_hessian_eigen_free(w);
  shellbd_hessian_free(h);
  shellbd_network_free(net);
}
END_TEST

static Suite *hessian_suite(void)
{
  Suite *s = suite_create("hessian");
  TCase *fd = tcase_create("fd");
  tcase_set_timeout(fd, 120);
  tcase_add_loop_test(fd, test_fd_built_shell, 0,
                      (int) (sizeof shell_tensions / sizeof shell_tensions[0]));
  tcase_add_loop_test(fd, test_fd_random_two_species, 0, 4);
  suite_add_tcase(s, fd);
  TCase *structure = tcase_create("structure");
  tcase_set_timeout(structure, 60);
  tcase_add_test(structure, test_symmetric_sorted_diagonal);
  tcase_add_test(structure, test_neighbour_list_identical);
  tcase_add_test(structure, test_contact_limits);
  tcase_add_test(structure, test_model_margin);
  suite_add_tcase(s, structure);
  TCase *modes = tcase_create("modes");
  tcase_add_test(modes, test_rigid_modes);
  suite_add_tcase(s, modes);
  TCase *eigen = tcase_create("eigen");
  tcase_set_timeout(eigen, 60);
  tcase_add_loop_test(eigen, test_dense_lowest_against_full, 0, 2);
  suite_add_tcase(s, eigen);
  TCase *errors = tcase_create("errors");
  tcase_add_test(errors, test_errors);
  suite_add_tcase(s, errors);
  return s;
}

int main(void)
{
  return tu_run(hessian_suite());
}
