/* tests/check_stability.c: stability.h (the Euler bound of the BD step) and
 * resources.h (memory estimates and the limit).
 *
 *  bound      k_eff summed by hand for a small network (bonds, contacts
 *             under both mixing rules, a pair exactly at contact left out),
 *             dt_max = 2 zeta / k_eff, the message of a refused dt, the
 *             estimate of a plan;
 *  dimer      the bound against the exact Euler limit of a harmonic dimer
 *             (dt < zeta/k, check_bd.c): a step above dt_max is refused, a
 *             step between dt_max/2 and dt_max passes the check and is
 *             caught by bd.h's blow-up test instead (the documented gap);
 *  shell      a built shell: the largest eigenvalue of the Hessian lies in
 *             [max H_aa, 2 k_eff] (Rayleigh quotient on one coordinate;
 *             Gershgorin), so the true limit 2 zeta/lambda_max lies in
 *             [dt_max/2, 2 zeta/max H_aa]; for this shell lambda_max is
 *             0.89 k_eff (printed), the bound 11 % on the safe side;
 *  resources  estimates, the limit, refusals by SHELLBD_MEMORY_LIMIT, and
 *             the network reader refusing beads = 10^12 before allocating. */
#include <float.h>
#include "shellbd.h"
#include "testutil.h"

/* Beads on the x axis; bonds given; one species of diameter d, k_exc k. */
static shellbd_network *line_of(size_t n, const double *x, double d,
                                double k_exc)
{
  shellbd_network *net = shellbd_network_alloc(n);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < n; i++)
    net->r[i] = x[i];
  net->species_table[0].diameter = d;
  net->species_table[0].k_exc = k_exc;
  net->pole_min = 0;
  net->pole_max = n - 1;
  return net;
}

static void bond(shellbd_network *net, size_t i, size_t j, double l, double k)
{
  ck_assert_int_eq(shellbd_network_add_bond(net, i, j, l, k,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL),
                   SHELLBD_OK);
}

/* ------------------------------------------------------------ bound */

/* Beads at x = 0, 0.7, 1.3, 3.0 with diameter 1: pairs (0,1) d = 0.7 and
 * (1,2) d = 0.6 are in contact, (0,2) d = 1.3 is not, bead 3 is far.
 * Bonds 0-1 (2.385), 1-2 (1.5), 1-3 (4.25), 2-3 (0.5).  k_exc = 31.7:
 *   k_eff,0 = 2.385 + 31.7                 = 34.085
 *   k_eff,1 = 2.385 + 1.5 + 4.25 + 2 * 31.7 = 71.535   (the largest)
 *   k_eff,2 = 1.5 + 0.5 + 31.7             = 33.7
 *   k_eff,3 = 4.25 + 0.5                   = 4.75
 * dt_max = 2 zeta / 71.535 with zeta = 1.75. */
START_TEST(test_bound_by_hand)
{
  const double x[] = { 0.0, 0.7, 1.3, 3.0 };
  shellbd_network *net = line_of(4, x, 1.0, 31.7);
  bond(net, 0, 1, 0.7, 2.385);
  bond(net, 1, 2, 0.6, 1.5);
  bond(net, 1, 3, 2.3, 4.25);
  bond(net, 2, 3, 1.7, 0.5);
  shellbd_stability s;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_stability_bound(net, NULL, 1.75, &s, &err),
                   SHELLBD_OK);
  /* sums of four terms: a few ulp of 71.5 */
  ck_assert_close(s.k_eff, 71.535, 1e-12);
  ck_assert_uint_eq(s.bead, 1);
  ck_assert_uint_eq(s.bonds, 3);
  ck_assert_uint_eq(s.contacts, 2);
  ck_assert_close(s.dt_max, 2 * 1.75 / 71.535, 1e-15);

  /* at and below the bound: accepted; above: refused with the numbers */
  ck_assert_int_eq(shellbd_stability_check(&s, s.dt_max, 1.75, "--dt", &err),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_stability_check(&s, 1.01 * s.dt_max, 1.75, "--dt",
                                           &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "--dt: dt = ") == err.message
                    && strstr(err.message, "stability bound") != NULL
                    && strstr(err.message, "bead 1: 3 bonds, 2 contacts")
                           != NULL,
                "%s", err.message);
  shellbd_network_free(net);
}
END_TEST

/* Contacts follow the network's mixing rule and the one-sided limit. */
START_TEST(test_bound_contacts)
{
  /* two species: bead 0 shell (d 1, k 40), bead 1 polymer (d 0.6, k 10);
   * contact distance (1 + 0.6)/2 = 0.8 */
  const double x[] = { 0.0, 0.75, 5.0 };
  shellbd_network *net = line_of(3, x, 1.0, 40.0);
  net->n_species = 2;
  snprintf(net->species_table[1].name, sizeof net->species_table[1].name,
           "%s", "polymer");
  net->species_table[1].diameter = 0.6;
  net->species_table[1].k_exc = 10.0;
  net->species[1] = 1;
  shellbd_stability s;
  net->mixing = SHELLBD_MIXING_PAPER; /* k k_p/(k + k_p) = 8 */
  ck_assert_int_eq(shellbd_stability_bound(net, NULL, 1.0, &s, NULL),
                   SHELLBD_OK);
  ck_assert_close(s.k_eff, 8.0, 1e-14);
  ck_assert_uint_eq(s.contacts, 1);
  net->mixing = SHELLBD_MIXING_CODE;  /* 2 k k_p/(k + k_p) = 16 */
  ck_assert_int_eq(shellbd_stability_bound(net, NULL, 1.0, &s, NULL),
                   SHELLBD_OK);
  ck_assert_close(s.k_eff, 16.0, 1e-14);
  /* exactly at contact: no force, no stiffness (forces.h) */
  net->r[1] = 0.8;
  ck_assert_int_eq(shellbd_stability_bound(net, NULL, 1.0, &s, NULL),
                   SHELLBD_OK);
  ck_assert_uint_eq(s.contacts, 0);
  ck_assert(isinf(s.dt_max));
  /* bad drag, non-finite position */
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_stability_bound(net, NULL, 0.0, &s, &err),
                   SHELLBD_EINVAL);
  net->r[4] = NAN;
  ck_assert_int_eq(shellbd_stability_bound(net, NULL, 1.0, &s, &err),
                   SHELLBD_EBLOWUP);
  shellbd_network_free(net);
}
END_TEST

/* The plan estimate: z_max bonds of k_bond and z_max contacts of k_exc;
 * the paper's values z_max 8, k 100, k_exc 100: k_eff = 1600, dt_max =
 * 2/1600 = 1.25e-3 > the default dt 5e-4.  A refused estimate says so. */
START_TEST(test_estimate)
{
  shellbd_stability s;
  double dt_max = shellbd_stability_estimate(8, 100.0, 100.0, 1.0, &s);
  ck_assert_close(s.k_eff, 1600.0, 1e-12);
  ck_assert_close(dt_max, 2.0 / 1600.0, 1e-18);
  ck_assert(SHELLBD_DT_DEFAULT < dt_max);
  ck_assert_uint_eq(s.bonds, 8);
  ck_assert_uint_eq(s.contacts, 8);
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_stability_check(&s, 2e-3, 1.0, NULL, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "per bead, estimated: 8 bonds, 8 "
                                    "contacts") != NULL, "%s", err.message);
}
END_TEST

/* ------------------------------------------------------------ dimer */

/* A dimer of stiffness k = 37.5, rest length 0, no repulsion: k_eff = k
 * on each bead, dt_max = 2 zeta/k.  Its bond vector obeys u' = (1 - 2 k dt
 * / zeta) u at kT = 0 (check_bd.c), so the exact limit is zeta/k =
 * dt_max/2.  With zeta = 1.25: dt_max = 0.0667, the exact limit 0.0333. */
START_TEST(test_dimer_limits)
{
  const double k = 37.5, zeta = 1.25;
  const double x[] = { 0.0, 0.01 };
  shellbd_network *net = line_of(2, x, 1e-3, 0.0);
  bond(net, 0, 1, 0.0, k);
  shellbd_stability s;
  ck_assert_int_eq(shellbd_stability_bound(net, NULL, zeta, &s, NULL),
                   SHELLBD_OK);
  ck_assert_close(s.dt_max, 2 * zeta / k, 1e-15);
  ck_assert_int_eq(shellbd_stability_check(&s, 1.05 * s.dt_max, zeta, NULL,
                                           NULL),
                   SHELLBD_EINVAL);

  /* between the two limits: accepted, and |u| grows by |1 - 2 k dt/zeta|
   * = |1 - 4 * 0.65| = 1.6 per step at dt = 0.65 dt_max, until bd.h stops
   * it */
  const double dt = 0.65 * s.dt_max;
  ck_assert_int_eq(shellbd_stability_check(&s, dt, zeta, NULL, NULL),
                   SHELLBD_OK);
  shellbd_error err = { 0 };
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 1, 0.3, &err);
  ck_assert_ptr_nonnull(bd);
  shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = 0.0, .tension = 0.0 };
  double r[6];
  memcpy(r, net->r, sizeof r);
  int status = SHELLBD_OK;
  int steps = 0;
  while (status == SHELLBD_OK && steps < 200) {
    status = shellbd_bd_step(bd, net, r, &p, &err);
    steps++;
  }
  /* each bead moves by |1 - a| |u| / 2 = 1.3 |u| per step, 0.013 * 1.6^n:
   * above 0.5 a after 8 steps */
  ck_assert_int_eq(status, SHELLBD_EBLOWUP);
  ck_assert_int_lt(steps, 40);

  /* below the exact limit, dt = 0.2 dt_max: u shrinks by a factor
   * 1 - 0.8 = 0.2 per step, to 0.01 * 0.2^50 ~ 1e-37 */
  p.dt = 0.2 * s.dt_max;
  memcpy(r, net->r, sizeof r);
  for (int n = 0; n < 50; n++)
    ck_assert_int_eq(shellbd_bd_step(bd, net, r, &p, &err), SHELLBD_OK);
  ck_assert(fabs(r[1] - r[0]) < 1e-12);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

/* ------------------------------------------------------------ shell */

/* The largest eigenvalue of H by power iteration (H is symmetric; 400
 * iterations from a fixed start converge the Rayleigh quotient of a
 * 180-dimensional H to well under the 1 % used below). */
static double largest_eigenvalue(const shellbd_hessian *h, size_t dim)
{
  double *v = malloc(dim * sizeof *v), *w = malloc(dim * sizeof *w);
  ck_assert(v != NULL && w != NULL);
  for (size_t k = 0; k < dim; k++)
    v[k] = 1.0 + 0.37 * sin(2.385 * (double) k);
  double lambda = 0;
  for (int it = 0; it < 400; it++) {
    double norm = 0;
    for (size_t k = 0; k < dim; k++)
      norm += v[k] * v[k];
    norm = sqrt(norm);
    for (size_t k = 0; k < dim; k++)
      v[k] /= norm;
    shellbd_hessian_matvec(h, v, w);
    lambda = 0;
    for (size_t k = 0; k < dim; k++)
      lambda += v[k] * w[k];
    memcpy(v, w, dim * sizeof *v);
  }
  free(v);
  free(w);
  return lambda;
}

START_TEST(test_shell_hessian)
{
  shellbd_build_params bp;
  shellbd_build_params_default(&bp);
  bp.beads = 60;
  bp.radius = sqrt(60.0 / 20.0);
  bp.tau_build = 10;
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_build_shell(&bp, &net, &err) == SHELLBD_OK, "%s",
                err.message);
  shellbd_stability s;
  ck_assert_int_eq(shellbd_stability_bound(net, NULL, 1.0, &s, &err),
                   SHELLBD_OK);
  shellbd_hessian *h = shellbd_hessian_alloc(net->n_beads);
  ck_assert_ptr_nonnull(h);
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, &err),
                   SHELLBD_OK);
  double lambda = largest_eigenvalue(h, 3 * net->n_beads);
  /* the largest diagonal entry of H is a Rayleigh quotient on one bead */
  const size_t dim = shellbd_hessian_dim(h);
  const size_t *row = shellbd_hessian_row_ptr(h), *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  double diagonal = 0;
  for (size_t a = 0; a < dim; a++)
    for (size_t q = row[a]; q < row[a + 1]; q++)
      if (col[q] == a && val[q] > diagonal)
        diagonal = val[q];
  fprintf(stderr, "shell N = 60: k_eff = %g (bead %zu: %zu bonds, %zu "
                  "contacts), max H_aa = %g, lambda_max = %g, "
                  "lambda_max / k_eff = %.3f\n",
          s.k_eff, s.bead, s.bonds, s.contacts, diagonal, lambda,
          lambda / s.k_eff);
  ck_assert(lambda >= 0.99 * diagonal);
  ck_assert(lambda <= 2.0 * s.k_eff);
  /* the plan estimate covers the built shell */
  ck_assert(shellbd_stability_estimate(bp.z_max, bp.k_bond, bp.k_exc, 1.0,
                                       NULL)
            <= s.dt_max);
  shellbd_hessian_free(h);
  shellbd_network_free(net);
}
END_TEST

/* ------------------------------------------------------------ resources */

START_TEST(test_resources_estimates)
{
  /* 28 bytes a bead, 120 a bond (40 bytes, up to 3x while growing), 1 MiB */
  ck_assert_close(shellbd_resources_network_bytes(1e6, 2e6),
                  1048576.0 + 28e6 + 240e6, 1e-6);
  ck_assert(shellbd_resources_run_bytes(1e6, 4e6)
            > shellbd_resources_network_bytes(1e6, 4e6));
  ck_assert(shellbd_resources_build_bytes(1e6, 8)
            >= shellbd_resources_run_bytes(1e6, 4e6));
  /* no overflow for absurd counts */
  ck_assert(isfinite(shellbd_resources_network_bytes(1e18, 1e18)));
  unsetenv("SHELLBD_MEMORY_LIMIT");
  const char *source = NULL;
  double limit = shellbd_resources_limit(&source);
  ck_assert(limit > 0);
  ck_assert_ptr_nonnull(source);
}
END_TEST

START_TEST(test_resources_limit)
{
  setenv("SHELLBD_MEMORY_LIMIT", "2385000", 1);
  const char *source = NULL;
  ck_assert_close(shellbd_resources_limit(&source), 2385000.0, 0.0);
  ck_assert_str_eq(source, "SHELLBD_MEMORY_LIMIT");
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_resources_check(2385000.0, "x", &err), SHELLBD_OK);
  ck_assert_int_eq(shellbd_resources_check(2385001.0, "beads = 99", &err),
                   SHELLBD_ENOMEM);
  ck_assert_msg(strstr(err.message, "beads = 99: needs about 2.39 MB")
                    == err.message
                    && strstr(err.message, "limit of 2.38 MB") != NULL
                    && strstr(err.message, "SHELLBD_MEMORY_LIMIT") != NULL,
                "%s", err.message);
  ck_assert_int_eq(shellbd_resources_check(NAN, "nan", &err), SHELLBD_ENOMEM);
  /* an unusable value is ignored */
  setenv("SHELLBD_MEMORY_LIMIT", "12 GB", 1);
  ck_assert(shellbd_resources_limit(&source) > 2385001.0);
  ck_assert_str_ne(source, "SHELLBD_MEMORY_LIMIT");
  unsetenv("SHELLBD_MEMORY_LIMIT");
}
END_TEST

/* A header claiming 10^12 beads is refused before the reader allocates
 * (28 TB of positions), naming the file, the line and the field. */
START_TEST(test_network_too_large)
{
  unsetenv("SHELLBD_MEMORY_LIMIT");
  static const char text[] =
      "# shellbd network\n"
      "format = shellbd-network 1\n"
      "beads = 1000000000000\n"
      "bonds = 0\n"
      "mixing = code\n"
      "species = 1\n"
      "species.0 = shell 1 100\n"
      "pole_min = 0\n"
      "pole_max = 1\n"
      "[positions]\n";
  FILE *f = fmemopen((void *) text, sizeof text - 1, "r");
  ck_assert_ptr_nonnull(f);
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_network_read_stream(f, "huge.net", &net, &err),
                   SHELLBD_ENOMEM);
  fclose(f);
  ck_assert_ptr_null(net);
  ck_assert_msg(strstr(err.message, "huge.net:10: beads = 1000000000000: "
                                    "needs about 28 TB")
                    == err.message,
                "%s", err.message);
}
END_TEST

static Suite *stability_suite(void)
{
  Suite *s = suite_create("stability");
  TCase *tc = tcase_create("bound");
  tcase_add_test(tc, test_bound_by_hand);
  tcase_add_test(tc, test_bound_contacts);
  tcase_add_test(tc, test_estimate);
  suite_add_tcase(s, tc);
  tc = tcase_create("dimer");
  tcase_add_test(tc, test_dimer_limits);
  suite_add_tcase(s, tc);
  tc = tcase_create("shell");
  tcase_set_timeout(tc, 30);
  tcase_add_test(tc, test_shell_hessian);
  suite_add_tcase(s, tc);
  tc = tcase_create("resources");
  tcase_add_test(tc, test_resources_estimates);
  tcase_add_test(tc, test_resources_limit);
  tcase_add_test(tc, test_network_too_large);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(stability_suite()); }
