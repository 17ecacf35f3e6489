/* tests/check_zerot.c: the zero-temperature solvers of shellbd/zerot.h.
 *
 * Tolerances.  Two equilibria r, r' of residuals eps, eps' (max bead force)
 * near the same minimum differ, off the symmetry modes, by
 *   |r - r'|_2 <= |f - f'|_2 / lambda_min <= sqrt(N) (eps + eps') / lambda_min,
 * (H the Hessian there, lambda_min its smallest eigenvalue off the modes);
 * a rigid-invariant observable then moves by at most its Lipschitz constant
 * times that: a bond length by 2 |r - r'|_inf <= 2 |r - r'|_2, the pole
 * separation x_max - x_min by sqrt(2) |r - r'|_2.  Each use below says which
 * residuals enter. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd.h"
#include "shellbd/hessian.h"
#include "shellbd/zerot.h"
#include "testutil.h"

static shellbd_network *built_shell(size_t n, unsigned long seed)
{
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = n;
  p.radius = sqrt((double) n / 20.0);
  p.seed = seed;
  p.tau_build = 20;
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_build_shell(&p, &net, &err) == SHELLBD_OK, "%s",
                err.message);
  return net;
}

static shellbd_zerot *workspace(const shellbd_network *net,
                                const shellbd_zerot_params *p)
{
  shellbd_zerot_params defaults;
  shellbd_zerot_params_default(&defaults);
  shellbd_error err = { 0 };
  shellbd_zerot *z = shellbd_zerot_alloc(net, p != NULL ? p : &defaults, &err);
  ck_assert_msg(z != NULL, "%s", err.message);
  return z;
}

static double *copy_positions(const shellbd_network *net)
{
  double *r = malloc(3 * net->n_beads * sizeof *r);
  memcpy(r, net->r, 3 * net->n_beads * sizeof *r);
  return r;
}

static double residual(const shellbd_network *net, const double *r,
                       double tension)
{
  double *f = malloc(3 * net->n_beads * sizeof *f);
  ck_assert_int_eq(shellbd_forces_compute(net, r, tension, NULL, f, NULL),
                   SHELLBD_OK);
  double m = shellbd_forces_max_norm(net->n_beads, f);
  free(f);
  return m;
}

static double max_bond_length_difference(const shellbd_network *net,
                                         const double *a, const double *b)
{
  size_t n = net->n_beads;
  double worst = 0;
  for (size_t k = 0; k < net->n_bonds; k++) {
    size_t i = net->bond_i[k], j = net->bond_j[k];
    double da = sqrt(pow(a[i] - a[j], 2) + pow(a[n + i] - a[n + j], 2)
                     + pow(a[2 * n + i] - a[2 * n + j], 2));
    double db = sqrt(pow(b[i] - b[j], 2) + pow(b[n + i] - b[n + j], 2)
                     + pow(b[2 * n + i] - b[2 * n + j], 2));
    worst = fmax(worst, fabs(da - db));
  }
  return worst;
}

/* x_max - x_min of the poles: conjugate to the load, invariant under the
 * symmetries at F != 0 (translations, rotations about x). */
static double pole_separation(const shellbd_network *net, const double *r)
{
  return r[net->pole_max] - r[net->pole_min];
}

/* |r_max - r_min|: invariant under every rigid motion. */
static double pole_distance(const shellbd_network *net, const double *r)
{
  size_t n = net->n_beads, a = net->pole_min, b = net->pole_max;
  return sqrt(pow(r[b] - r[a], 2) + pow(r[n + b] - r[n + a], 2)
              + pow(r[2 * n + b] - r[2 * n + a], 2));
}

/* ---- parameters ------------------------------------------------------------ */

START_TEST(test_params)
{
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_zerot_params_check(&p, &err), SHELLBD_OK);
  ck_assert(p.force_tol == 1e-9 && p.drag == 1.0);
  double *fields[] = { &p.drag, &p.force_tol, &p.rtol, &p.atol, &p.nonlin_coef,
                       &p.t_max, &p.newton_from, &p.max_tension_step,
                       &p.eigen_shift, &p.eigen_tol, &p.escape };
  for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) {
    shellbd_zerot_params q = p;
    double *field = (double *) ((char *) &q + ((char *) fields[k] - (char *) &p));
    *field = -0.5;
    ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
    *field = NAN;
    ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
  }
  shellbd_zerot_params q = p;
  q.skin = -1;
  ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
  q = p;
  q.max_steps = 0;
  ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
  q = p;
  q.eigen_tol = 1.5;
  ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
  ck_assert(strstr(err.message, "eigen_tol") != NULL);
  q = p;
  q.nonlin_coef = 1.0;
  ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
  ck_assert_str_eq(shellbd_zerot_method_name(SHELLBD_ZEROT_KINSOL), "kinsol");
  ck_assert_str_eq(shellbd_zerot_method_name(SHELLBD_ZEROT_CVODE), "cvode");
  ck_assert_str_eq(shellbd_zerot_method_name(SHELLBD_ZEROT_MINIMIZE),
                   "minimize");
  ck_assert_str_eq(shellbd_zerot_method_name(99), "none");
  ck_assert_int_eq(p.descent, SHELLBD_ZEROT_DESCENT_FLOW);
  q = p;
  q.descent = 2;
  ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
  ck_assert(strstr(err.message, "descent") != NULL);
  q = p;
  q.max_move = 0;
  ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
  ck_assert(strstr(err.message, "max_move") != NULL);
  q = p;
  q.max_minimize = 0;
  ck_assert_int_eq(shellbd_zerot_params_check(&q, &err), SHELLBD_EINVAL);
  ck_assert(strlen(shellbd_zerot_sundials_version()) > 0);
}
END_TEST

/* ---- relax and newton --------------------------------------------------------- */

START_TEST(test_relax_reaches_tolerance)
{
  shellbd_network *net = built_shell(60, 2);
  shellbd_zerot *z = workspace(net, NULL);
  double *r = copy_positions(net);
  shellbd_energy e0;
  shellbd_forces_compute(net, r, 0.0, NULL, NULL, &e0);
  shellbd_zerot_stats s;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_zerot_relax(z, net, r, 0.0, &s, &err) == SHELLBD_OK,
                "%s", err.message);
  ck_assert_int_eq(s.method, SHELLBD_ZEROT_CVODE);
  ck_assert(s.residual <= 1e-9);
  ck_assert(residual(net, r, 0.0) <= 1e-9);
  ck_assert(s.energy < e0.total); /* the flow only goes down */
  ck_assert(s.cv_steps > 0 && s.cv_jac_evals > 0 && s.cv_nonlin_iters > 0
            && s.cv_rhs_evals > 0 && s.time > 0);
  ck_assert_int_eq(s.unstable, 0);
  free(r);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_newton_returns_to_equilibrium)
{
  double tension = _i == 0 ? 0.0 : 1.75;
  shellbd_network *net = built_shell(60, 2);
  shellbd_zerot *z = workspace(net, NULL);
  double *r = copy_positions(net), *p = malloc(3 * net->n_beads * sizeof *p);
  shellbd_zerot_stats s;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_zerot_steady_state(z, net, r, tension, &s, &err)
                    == SHELLBD_OK, "%s", err.message);
  /* Perturb every bead by up to 0.01 a (deterministically) and solve. */
  for (size_t k = 0; k < 3 * net->n_beads; k++)
    p[k] = r[k] + 0.01 * sin(1.7 * (double) k + 0.3);
  ck_assert_msg(shellbd_zerot_newton(z, net, p, tension, &s, &err)
                    == SHELLBD_OK, "%s", err.message);
  ck_assert_int_eq(s.method, SHELLBD_ZEROT_KINSOL);
  ck_assert(s.kin_iters >= 2 && s.kin_jac_evals >= 1);
  double res = residual(net, p, tension);
  ck_assert(res <= 1e-9);
  double lambda = 0;
  ck_assert_int_eq(shellbd_zerot_lambda_min(z, net, r, tension, &lambda, NULL,
                                            &err), SHELLBD_OK);
  ck_assert(lambda > 0);
  /* Residuals 1e-9 each: see the file's comment. */
  double bound = sqrt((double) net->n_beads) * 2e-9 / lambda;
  ck_assert_close(max_bond_length_difference(net, r, p), 0.0, 2 * bound);
  ck_assert_close(pole_distance(net, p), pole_distance(net, r), 2 * bound);
  free(p);
  free(r);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* Cross-validation 3: KINSOL (steady_state: the flow to newton_from, then
 * Newton) and CVODE alone (relax) from the same start agree. */
START_TEST(test_kinsol_cvode_agree)
{
  double tension = _i == 0 ? 0.0 : 0.85;
  shellbd_network *net = built_shell(60, 6);
  shellbd_zerot *z = workspace(net, NULL);
  double *a = copy_positions(net), *b = copy_positions(net);
  shellbd_zerot_stats sa, sb;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_zerot_steady_state(z, net, a, tension, &sa, &err),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_zerot_relax(z, net, b, tension, &sb, &err),
                   SHELLBD_OK);
  ck_assert_int_eq(sa.method, SHELLBD_ZEROT_KINSOL);
  ck_assert_int_eq(sb.method, SHELLBD_ZEROT_CVODE);
  double lambda = 0;
  ck_assert_int_eq(shellbd_zerot_lambda_min(z, net, a, tension, &lambda, NULL,
                                            &err), SHELLBD_OK);
  double bound = sqrt((double) net->n_beads) * (sa.residual + sb.residual)
                 / lambda;
  ck_assert_close(max_bond_length_difference(net, a, b), 0.0, 2 * bound);
  ck_assert_close(sa.energy, sb.energy, 1e-10 * fabs(sa.energy));
  free(a);
  free(b);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* The minimiser (damped Newton on U) and the flow-then-Newton path from the
 * same start end at the same equilibrium, to the bound of
 * test_kinsol_cvode_agree: two states within force_tol of one stable
 * balance differ by at most sqrt(N) (res_a + res_b) / lambda_min.  And the
 * minimiser goes only down in energy. */
START_TEST(test_minimize_agrees)
{
  double tension = _i == 0 ? 0.0 : 0.85;
  shellbd_network *net = built_shell(60, 6);
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  p.descent = SHELLBD_ZEROT_DESCENT_MINIMIZE;
  shellbd_zerot *flow = workspace(net, NULL), *minimize = workspace(net, &p);
  double *a = copy_positions(net), *b = copy_positions(net);
  shellbd_energy e0;
  shellbd_forces_compute(net, b, tension, NULL, NULL, &e0);
  shellbd_zerot_stats sa, sb;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_zerot_steady_state(flow, net, a, tension, &sa,
                                              &err), SHELLBD_OK);
  ck_assert_msg(shellbd_zerot_steady_state(minimize, net, b, tension, &sb,
                                           &err) == SHELLBD_OK, "%s",
                err.message);
  ck_assert_int_eq(sb.method, SHELLBD_ZEROT_MINIMIZE);
  ck_assert(sb.min_steps > 0 && sb.min_factorisations >= sb.min_steps);
  ck_assert(sb.cv_steps == 0 && sb.kin_solves == 0);
  ck_assert(sb.residual <= 1e-9 && residual(net, b, tension) <= 1e-9);
  ck_assert_int_eq(sb.unstable, 0);
  ck_assert(sb.energy < e0.total);
  double lambda = 0;
  ck_assert_int_eq(shellbd_zerot_lambda_min(flow, net, a, tension, &lambda,
                                            NULL, &err), SHELLBD_OK);
  double bound = sqrt((double) net->n_beads) * (sa.residual + sb.residual)
                 / lambda;
  ck_assert_close(max_bond_length_difference(net, a, b), 0.0, 2 * bound);
  ck_assert_close(pole_distance(net, a), pole_distance(net, b), 2 * bound);
  ck_assert_close(sa.energy, sb.energy, 1e-10 * fabs(sa.energy));
  /* A budget of one step is not enough from the built state: an error
   * naming the minimiser, and the positions left as they were. */
  shellbd_zerot_free(minimize);
  p.max_minimize = 1;
  minimize = workspace(net, &p);
  memcpy(b, net->r, 3 * net->n_beads * sizeof *b);
  ck_assert_int_eq(shellbd_zerot_relax(minimize, net, b, tension, &sb, &err),
                   SHELLBD_ENOCONV);
  ck_assert(strstr(err.message, "minimize") != NULL);
  ck_assert(memcmp(b, net->r, 3 * net->n_beads * sizeof *b) == 0);
  free(a);
  free(b);
  shellbd_zerot_free(flow);
  shellbd_zerot_free(minimize);
  shellbd_network_free(net);
}
END_TEST

/* ---- stability ---------------------------------------------------------------- */

/* Lanczos (bordered KLU solves) against LAPACK on the dense compressed
 * matrix.  Lanczos stops when the residual bound of theta = 1/(lambda + s)
 * is eigen_tol theta, so |delta lambda| <= eigen_tol (lambda + s) (first
 * order in delta theta / theta); the dense error is ~eps ||H|| dim. */
START_TEST(test_lambda_min_against_dense)
{
  static const double tensions[] = { 0.0, 0.6, 0.6 };
  static const unsigned rotations[] = { SHELLBD_ROTATE_ALL, SHELLBD_ROTATE_X,
                                        SHELLBD_ROTATE_ALL };
  double tension = tensions[_i];
  shellbd_network *net = built_shell(60, 8);
  shellbd_zerot *z = workspace(net, NULL);
  double *r = copy_positions(net);
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_zerot_steady_state(z, net, r, tension, NULL, &err),
                   SHELLBD_OK);
  size_t n = net->n_beads, dim = 3 * n;
  double lambda = 0, *vec = malloc(dim * sizeof *vec);
  ck_assert_int_eq(shellbd_zerot_lambda_rigid(z, net, r, rotations[_i],
                                              &lambda, vec, &err), SHELLBD_OK);
  if (rotations[_i] == shellbd_hessian_symmetries(tension)) {
    double same = 0;
    ck_assert_int_eq(shellbd_zerot_lambda_min(z, net, r, tension, &same, NULL,
                                              &err), SHELLBD_OK);
    ck_assert(same == lambda);
  }
  shellbd_hessian *h = shellbd_hessian_alloc(n);
  shellbd_hessian_compute(h, net, r, NULL, NULL);
  double *modes = malloc(SHELLBD_MAX_RIGID_MODES * dim * sizeof *modes);
  size_t m = shellbd_hessian_rigid_modes(net, r, rotations[_i], modes);
  shellbd_hessian_eigen *w = shellbd_hessian_eigen_alloc(n, 1);
  double dense = 0;
  ck_assert_int_eq(shellbd_hessian_eigen_lowest(w, h, modes, m, 1, &dense,
                                                NULL, &err), SHELLBD_OK);
  const shellbd_zerot_params *p = shellbd_zerot_get_params(z);
  double tol = 2 * p->eigen_tol * (fabs(lambda) + p->eigen_shift)
               + 2.3e-16 * shellbd_hessian_gershgorin(h) * (double) dim * 4;
  ck_assert_close(lambda, dense, tol);
  /* The vector: unit, orthogonal to the modes, Rayleigh quotient lambda. */
  double norm = 0, rq = 0, *hv = malloc(dim * sizeof *hv);
  shellbd_hessian_matvec(h, vec, hv);
  for (size_t k = 0; k < dim; k++) {
    norm += vec[k] * vec[k];
    rq += vec[k] * hv[k];
  }
  ck_assert_close(norm, 1.0, 1e-12);
  ck_assert_close(rq, lambda, 1e-6 * (1 + fabs(lambda)));
  int negative = -2;
  ck_assert_int_eq(shellbd_zerot_unstable_modes(z, net, r, tension, &negative,
                                                &err), SHELLBD_OK);
  ck_assert_int_eq(negative, 0);
  free(hv);
  shellbd_hessian_eigen_free(w);
  free(modes);
  shellbd_hessian_free(h);
  free(vec);
  free(r);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* An equilibrium with known unstable directions: three beads on the x axis
 * held apart (d = 1.5 > contact) by two springs of rest length 2 against a
 * compressive load F = -50 = -k (l - d): the middle bead buckles sideways
 * (two directions, stiffness 2 k (d - l) / d each) and the compressed pair
 * turns (rotations about y, z: the load lowers its energy).  The inertia
 * count equals the number of negative dense eigenvalues. */
static const double saddle_tension = -50.0;

static shellbd_network *saddle_chain(void)
{
  shellbd_network *net = shellbd_network_alloc(3);
  for (size_t i = 0; i < 3; i++)
    net->r[i] = 1.5 * (double) i;
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 2.0, 100.0,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 1, 2, 2.0, 100.0,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  net->pole_min = 0;
  net->pole_max = 2;
  ck_assert_close(residual(net, net->r, saddle_tension), 0.0, 1e-12);
  return net;
}

START_TEST(test_inertia_of_a_saddle)
{
  shellbd_network *net = saddle_chain();
  double tension = saddle_tension;
  shellbd_zerot *z = workspace(net, NULL);
  int negative = -2;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_zerot_unstable_modes(z, net, net->r, tension,
                                                &negative, &err), SHELLBD_OK);
  shellbd_hessian *h = shellbd_hessian_alloc(3);
  shellbd_hessian_compute(h, net, net->r, NULL, NULL);
  double modes[SHELLBD_MAX_RIGID_MODES * 9], lambda[6];
  size_t m = shellbd_hessian_rigid_modes(net, net->r,
                                         shellbd_hessian_symmetries(tension),
                                         modes);
  ck_assert_uint_eq(m, 3); /* on the x axis: no rotation about x */
  shellbd_hessian_eigen *w = shellbd_hessian_eigen_alloc(3, 6);
  ck_assert_int_eq(shellbd_hessian_eigen_lowest(w, h, modes, m, 6, lambda,
                                                NULL, &err), SHELLBD_OK);
  int dense_negative = 0;
  for (int k = 0; k < 6; k++)
    dense_negative += lambda[k] < 0;
  ck_assert_int_eq(dense_negative, 4);
  ck_assert_int_eq(negative, dense_negative);
  double lmin = 0;
  ck_assert_int_eq(shellbd_zerot_lambda_min(z, net, net->r, tension, &lmin,
                                            NULL, &err), SHELLBD_OK);
  ck_assert_close(lmin, lambda[0], 1e-8 * (1 + fabs(lambda[0])));
  shellbd_hessian_eigen_free(w);
  shellbd_hessian_free(h);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* The diagonal-pivot LDL^T on the saddle above: its count of non-positive
 * pivots of H_free + sI is the dense count of negative eigenvalues (4, all
 * far below -s), and its direction, checked here against the quadratic
 * form of H assembled from the Hessian's own rows, has negative
 * curvature. */
START_TEST(test_ldlt_inertia_of_a_saddle)
{
  shellbd_network *net = saddle_chain();
  shellbd_zerot *z = workspace(net, NULL);
  shellbd_error err = { 0 };
  int negative = -2;
  double v[9];
  ck_assert_msg(shellbd_zerot_ldlt_inertia(z, net, net->r, saddle_tension,
                                           1e-6, &negative, v, &err)
                    == SHELLBD_OK, "%s", err.message);
  ck_assert_int_eq(negative, 4);
  shellbd_hessian *h = shellbd_hessian_alloc(3);
  ck_assert_int_eq(shellbd_hessian_compute(h, net, net->r, NULL, &err),
                   SHELLBD_OK);
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  double norm = 0, curvature = 0;
  for (size_t row = 0; row < 9; row++) {
    norm += v[row] * v[row];
    for (size_t k = row_ptr[row]; k < row_ptr[row + 1]; k++)
      curvature += v[row] * val[k] * v[col[k]];
  }
  /* |v| = 1 to the round-off of normalising 9 components (~10 eps);
   * the curvature is at most -s = -1e-6 by construction (v.(H + sI).v =
   * d_k <= 0), and the dense eigenvalues here are below -10 f0/a. */
  ck_assert_close(norm, 1.0, 1e-12);
  ck_assert_msg(curvature < -1e-6, "curvature %g", curvature);
  ck_assert_int_eq(shellbd_zerot_ldlt_inertia(z, net, net->r, saddle_tension,
                                              -1.0, &negative, v, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_ldlt_inertia(z, net, net->r, NAN, 1e-6,
                                              &negative, v, &err),
                   SHELLBD_EINVAL);
  shellbd_hessian_free(h);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* Where Lanczos does not converge (two vectors allowed), the drivers decide
 * by the LDL^T: relax leaves the saddle along its direction and ends at a
 * stable equilibrium; on the previous code it stopped with Lanczos's
 * error. */
START_TEST(test_relax_decides_by_ldlt)
{
  shellbd_network *net = saddle_chain();
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  p.eigen_max_iter = 2;
  shellbd_zerot *z = workspace(net, &p);
  double *r = copy_positions(net);
  shellbd_zerot_stats s;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_zerot_relax(z, net, r, saddle_tension, &s, &err)
                    == SHELLBD_OK, "%s", err.message);
  ck_assert_msg(s.ldlt_decisions >= 1, "ldlt_decisions %ld",
                s.ldlt_decisions);
  ck_assert_msg(s.escapes >= 1, "escapes %ld", s.escapes);
  ck_assert_int_eq(s.unstable, 0);
  ck_assert(residual(net, r, saddle_tension) <= p.force_tol);
  free(r);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* ---- linear response ------------------------------------------------------------ */

/* k1 = 1 / (e . H^+ e) against the slope of the solved branch.  With
 * D(F) = (L(F) - L(0)) / F = 1/k1 + a F + b F^2 + ..., L = x_max - x_min,
 * the Richardson combination R(h) = 2 D(h) - D(2h) = 1/k1 - 2 b h^2 + ...;
 * from h and 2h, |R(h) - 1/k1| ~ |R(2h) - R(h)| / 3 (the same expansion),
 * and each D carries the solver error sqrt(2 N) 2 eps / (lambda_min F). */
START_TEST(test_k1_is_the_slope)
{
  shellbd_network *net = built_shell(60, 5);
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  p.force_tol = 1e-12; /* ~100 eps times the largest forces, ~10 f0 */
  shellbd_zerot *z = workspace(net, &p);
  size_t dim = 3 * net->n_beads;
  double *r0 = malloc(dim * sizeof *r0), *r = malloc(dim * sizeof *r);
  double k1 = 0;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_zerot_k1(z, net, net->r, &k1, r0, NULL, &err)
                    == SHELLBD_OK, "%s", err.message);
  ck_assert(k1 > 0);
  /* r0 is aligned: the pole axis along x. */
  size_t n = net->n_beads, a = net->pole_min, b = net->pole_max;
  ck_assert_close(r0[n + b] - r0[n + a], 0.0, 1e-12);
  ck_assert_close(r0[2 * n + b] - r0[2 * n + a], 0.0, 1e-12);
  double lambda = 0;
  ck_assert_int_eq(shellbd_zerot_lambda_min(z, net, r0, 0.0, &lambda, NULL,
                                            &err), SHELLBD_OK);
  const double h = 2e-3;
  double d[3];
  for (int k = 0; k < 3; k++) {
    double f = h * (double) (1 << k);
    memcpy(r, r0, dim * sizeof *r);
    ck_assert_msg(shellbd_zerot_follow(z, net, r, 0.0, f, NULL, &err)
                      == SHELLBD_OK, "%s", err.message);
    d[k] = (pole_separation(net, r) - pole_separation(net, r0)) / f;
  }
  double r1 = 2 * d[0] - d[1], r2 = 2 * d[1] - d[2];
  double noise = sqrt(2.0 * (double) n) * 2 * p.force_tol / (lambda * h);
  double tol = 3 * fabs(r2 - r1) / 3 + 3 * noise;
  ck_assert_msg(fabs(r1 - 1 / k1) <= tol,
                "1/k1 = %.12g, Richardson slope %.12g (D = %.12g %.12g %.12g),"
                " tol %.3g", 1 / k1, r1, d[0], d[1], d[2], tol);
  /* The plain slope differs by O(h): the test above is not vacuous. */
  ck_assert(fabs(d[0] - 1 / k1) > tol || fabs(r2 - r1) < 1e-12);
  /* The compliance at the aligned F = 0 state is 1/k1 itself. */
  double c = 0;
  ck_assert_int_eq(shellbd_zerot_compliance(z, net, r0, 0.0, &c, NULL, &err),
                   SHELLBD_OK);
  ck_assert_close(c, 1 / k1, 1e-12 / k1);
  free(r);
  free(r0);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* A square of side l (corners 0, 1, 2, 3; bonds k along the sides, rest l)
 * pulled at the opposite corners 0 and 2 has, at F = 0, two zero modes off
 * the rigid motions (12 - 6 coordinates, 4 bonds): the rhombus, which
 * moves the poles apart, and the fold about a diagonal.  A bond k_d across
 * the other diagonal 1-3 stops the rhombus only: the fold stays, with e.v
 * = 0 (it moves the poles out of the plane), so H is still singular off
 * the modes while the load sees a rigid structure.  Pulling 0 and 2 apart
 * by 2u and letting 1 and 3 in by v each: U = k (u - v)^2 + 2 k_d v^2 -
 * F 2u, minimal at u - v = F/k, v = F/(2 k_d), so the compliance is
 * c = d(2u)/dF = 2/k + 1/k_d.  The Richardson value's error is
 * 2 (s/lambda)^2 relative (src/zerot/spectrum.c), s = 1e-6 against
 * lambda >= k_d/2 here: 1e-12 covers it with round-off. */
/* The square at rest, side 3 a, bonds 100 f0/a, poles 0 and 2; with a
 * bond k_d > 0 across the diagonal 1-3. */
static shellbd_network *floppy_square(double k_d)
{
  const double l = 3.0, k = 100.0, d = l / sqrt(2.0);
  const double x[4] = { d, 0, -d, 0 }, y[4] = { 0, d, 0, -d };
  shellbd_network *net = shellbd_network_alloc(4);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < 4; i++) {
    net->r[i] = x[i];
    net->r[4 + i] = y[i];
    net->r[8 + i] = 0.0;
  }
  for (size_t i = 0; i < 4; i++)
    ck_assert_int_eq(shellbd_network_add_bond(net, i, (i + 1) % 4, l, k,
                                              SHELLBD_BOND_HARMONIC,
                                              SHELLBD_ORIGIN_SHELL),
                     SHELLBD_OK);
  if (k_d > 0)
    ck_assert_int_eq(shellbd_network_add_bond(net, 1, 3, 2 * d, k_d,
                                              SHELLBD_BOND_HARMONIC,
                                              SHELLBD_ORIGIN_SHELL),
                     SHELLBD_OK);
  net->pole_min = 2;
  net->pole_max = 0;
  return net;
}

START_TEST(test_floppy_square)
{
  const double k = 100.0, k_d = 40.0;
  for (int diagonal = 0; diagonal < 2; diagonal++) {
    shellbd_network *net = floppy_square(diagonal ? k_d : 0.0);
    shellbd_zerot *z = workspace(net, NULL);
    shellbd_error err = { 0 };
    double c = 0, share = -1, k1 = -1;
    ck_assert_msg(shellbd_zerot_floppy_load(z, net, net->r, 0.0, &share,
                                            &err) == SHELLBD_OK, "%s",
                  err.message);
    ck_assert_msg(shellbd_zerot_compliance(z, net, net->r, 0.0, &c, NULL,
                                           &err) == SHELLBD_OK, "%s",
                  err.message);
    ck_assert_msg(shellbd_zerot_k1(z, net, net->r, &k1, NULL, NULL, &err)
                      == SHELLBD_OK, "%s", err.message);
    if (diagonal) {
      /* the fold carries no load: share ~ 2 (s/lambda)^2 or round-off */
      ck_assert_msg(share < 1e-10, "share %g", share);
      ck_assert_close(c, 2 / k + 1 / k_d, 1e-12 * (2 / k + 1 / k_d));
      ck_assert_close(k1, 1 / (2 / k + 1 / k_d), 1e-10 * k1);
    } else {
      /* the rhombus: (e.v)^2 / |e|^2 = 1/2 for v the rhombus mode
       * (0 and 2 out along x, 1 and 3 in along y, normalised) */
      ck_assert_close(share, 0.5, 1e-6);
      ck_assert(isinf(c) && c > 0);
      ck_assert(k1 == 0.0);
    }
    shellbd_zerot_free(z);
    shellbd_network_free(net);
  }
}
END_TEST

/* The floppy square above at rest is an equilibrium whose H has exact
 * zero modes off the rigid motions (the rhombus and the fold): the
 * inertia of H_free meets zero pivots, of round-off size or exactly zero,
 * and is inconclusive.  The shifted inertia (H_free + floppy_shift I
 * positive definite) must call it stable without Lanczos, whose
 * iterations would be counted in lanczos_iters; for either descent. */
START_TEST(test_floppy_stable_by_shifted_inertia)
{
  for (int descent = 0; descent < 2; descent++) {
    shellbd_network *net = floppy_square(0.0);
    shellbd_zerot_params p;
    shellbd_zerot_params_default(&p);
    p.descent = descent ? SHELLBD_ZEROT_DESCENT_MINIMIZE
                        : SHELLBD_ZEROT_DESCENT_FLOW;
    shellbd_zerot *z = workspace(net, &p);
    double *r = copy_positions(net);
    shellbd_zerot_stats s;
    shellbd_error err = { 0 };
    int negative = 0;
    ck_assert_int_eq(shellbd_zerot_unstable_modes(z, net, r, 0.0, &negative,
                                                  &err),
                     SHELLBD_OK);
    ck_assert_msg(negative != 0, "the plain inertia decided (%d): the "
                  "shifted path is not exercised", negative);
    /* the LDL^T with diagonal pivots agrees: positive definite */
    ck_assert_int_eq(shellbd_zerot_ldlt_inertia(z, net, r, 0.0,
                                                p.floppy_shift, &negative,
                                                NULL, &err),
                     SHELLBD_OK);
    ck_assert_int_eq(negative, 0);
    ck_assert_msg(shellbd_zerot_relax(z, net, r, 0.0, &s, &err) == SHELLBD_OK,
                  "%s", err.message);
    ck_assert_int_eq(s.unstable, 0);
    ck_assert_int_eq(s.escapes, 0);
    ck_assert_int_eq(s.lanczos_iters, 0);
    for (size_t e = 0; e < 12; e++)
      ck_assert(r[e] == net->r[e]);
    free(r);
    shellbd_zerot_free(z);
    shellbd_network_free(net);
  }
}
END_TEST

/* ---- continuation ------------------------------------------------------------------ */

START_TEST(test_follow_up_and_down)
{
  shellbd_network *net = built_shell(60, 7);
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  p.max_tension_step = 0.25;
  shellbd_zerot *z = workspace(net, &p);
  double *r = copy_positions(net);
  shellbd_zerot_stats s;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_zerot_steady_state(z, net, r, 0.0, &s, &err),
                   SHELLBD_OK);
  double e0 = s.energy;
  static const double path[] = { 0.0, 1.0, 3.0, 1.0, 0.0 };
  for (size_t k = 1; k < sizeof path / sizeof path[0]; k++) {
    ck_assert_msg(shellbd_zerot_follow(z, net, r, path[k - 1], path[k], &s,
                                       &err) == SHELLBD_OK, "%s", err.message);
    ck_assert(s.method == SHELLBD_ZEROT_KINSOL
              || s.method == SHELLBD_ZEROT_CVODE);
    ck_assert_int_eq(s.substeps,
                     (long) ceil(fabs(path[k] - path[k - 1]) / 0.25 - 1e-9));
    ck_assert(s.residual <= 1e-9);
    ck_assert(residual(net, r, path[k]) <= 1e-9);
    ck_assert_int_eq(s.unstable, 0);
    if (path[k] > 0) /* aligned: zero torque of the pole forces */
      ck_assert_close(r[net->n_beads + net->pole_max]
                          - r[net->n_beads + net->pole_min], 0.0, 1e-6);
  }
  /* Back at F = 0 the energy is at most the start's: a path of descents
   * (equal when no snap happened on the way). */
  ck_assert(s.energy <= e0 + 1e-10 * fabs(e0));
  /* F_from == F_to: one sub-step that polishes in place. */
  ck_assert_int_eq(shellbd_zerot_follow(z, net, r, 0.0, 0.0, &s, &err),
                   SHELLBD_OK);
  ck_assert_int_eq(s.substeps, 1);
  free(r);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* ---- integrate and align ---------------------------------------------------------- */

START_TEST(test_integrate_and_align)
{
  shellbd_network *net = built_shell(40, 3);
  shellbd_zerot *z = workspace(net, NULL);
  size_t n = net->n_beads, dim = 3 * n;
  double *a = copy_positions(net), *b = copy_positions(net);
  shellbd_zerot_stats s;
  shellbd_error err = { 0 };
  /* Integrating to 0.5 then on to 1.0 equals integrating to 1.0 within
   * CVODE's tolerances (rtol 1e-6 of positions ~ 1 a, a few steps). */
  ck_assert_int_eq(shellbd_zerot_integrate(z, net, a, 2.0, 0.5, &s, &err),
                   SHELLBD_OK);
  ck_assert_close(s.time, 0.5, 1e-12);
  ck_assert_int_eq(shellbd_zerot_integrate(z, net, a, 2.0, 0.5, &s, &err),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_zerot_integrate(z, net, b, 2.0, 1.0, &s, &err),
                   SHELLBD_OK);
  for (size_t k = 0; k < dim; k++)
    ck_assert_close(a[k], b[k], 1e-4);
  /* Align: rigid (all distances kept) and the pole axis along +x. */
  memcpy(a, net->r, dim * sizeof *a);
  shellbd_zerot_align(net, a);
  ck_assert_close(max_bond_length_difference(net, a, net->r), 0.0, 1e-12);
  size_t lo = net->pole_min, hi = net->pole_max;
  ck_assert_close(a[n + hi] - a[n + lo], 0.0, 1e-12);
  ck_assert_close(a[2 * n + hi] - a[2 * n + lo], 0.0, 1e-12);
  ck_assert(a[hi] - a[lo] > 0);
  /* Anti-aligned poles: half a turn. */
  for (size_t i = 0; i < n; i++)
    b[i] = -a[i];
  memcpy(b + n, a + n, 2 * n * sizeof *b);
  shellbd_zerot_align(net, b);
  ck_assert(b[hi] - b[lo] > 0);
  free(a);
  free(b);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
}
END_TEST

/* ---- errors -------------------------------------------------------------------------- */

START_TEST(test_errors)
{
  shellbd_network *net = built_shell(40, 3);
  shellbd_network *other = built_shell(41, 3);
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  shellbd_error err = { 0 };
  shellbd_zerot_params bad = p;
  bad.drag = 0;
  ck_assert_ptr_null(shellbd_zerot_alloc(net, &bad, &err));
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  shellbd_zerot_free(NULL);
  shellbd_zerot *z = workspace(net, &p);
  double *r = copy_positions(other), *keep = copy_positions(net);
  shellbd_zerot_stats s;
  double lambda, c;
  int negative;
  ck_assert_int_eq(shellbd_zerot_relax(z, other, r, 0, &s, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_newton(z, other, r, 0, &s, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_steady_state(z, other, r, 0, &s, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_follow(z, other, r, 0, 1, &s, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_integrate(z, other, r, 0, 1, &s, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_lambda_min(z, other, r, 0, &lambda, NULL,
                                            &err), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_lambda_rigid(z, other, r, 7, &lambda, NULL,
                                              &err), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_lambda_min(z, net, net->r, NAN, &lambda,
                                            NULL, &err), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_compliance(z, other, r, 0, &c, NULL, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_unstable_modes(z, other, r, 0, &negative,
                                                &err), SHELLBD_EINVAL);
  free(r);
  r = copy_positions(net);
  ck_assert_int_eq(shellbd_zerot_integrate(z, net, r, 0, -1, &s, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_zerot_follow(z, net, r, 0, INFINITY, &s, &err),
                   SHELLBD_EINVAL);
  shellbd_zerot_free(z);
  /* Unconverged: never returned, positions untouched. */
  p.max_steps = 3;
  z = workspace(net, &p);
  ck_assert_int_eq(shellbd_zerot_relax(z, net, r, 0, &s, &err),
                   SHELLBD_ENOCONV);
  ck_assert(strstr(err.message, "relax") != NULL);
  ck_assert(memcmp(r, keep, 3 * net->n_beads * sizeof *r) == 0);
  shellbd_zerot_free(z);
  p.max_steps = 200000;
  p.max_newton = 1;
  z = workspace(net, &p);
  ck_assert_int_eq(shellbd_zerot_newton(z, net, r, 0, &s, &err),
                   SHELLBD_ENOCONV);
  ck_assert(strstr(err.message, "KINSOL") != NULL);
  ck_assert(memcmp(r, keep, 3 * net->n_beads * sizeof *r) == 0);
  /* A non-finite position: the forces' blow-up status. */
  r[4] = NAN;
  ck_assert_int_eq(shellbd_zerot_relax(z, net, r, 0, &s, &err),
                   SHELLBD_EBLOWUP);
  shellbd_zerot_free(z);
  free(keep);
  free(r);
  shellbd_network_free(other);
  shellbd_network_free(net);
}
END_TEST

static Suite *zerot_suite(void)
{
  Suite *s = suite_create("zerot");
  TCase *core = tcase_create("core");
  tcase_set_timeout(core, 120);
  tcase_add_test(core, test_params);
  tcase_add_test(core, test_relax_reaches_tolerance);
  tcase_add_loop_test(core, test_newton_returns_to_equilibrium, 0, 2);
  tcase_add_loop_test(core, test_kinsol_cvode_agree, 0, 2);
  tcase_add_loop_test(core, test_minimize_agrees, 0, 2);
  tcase_add_test(core, test_integrate_and_align);
  suite_add_tcase(s, core);
  TCase *stability = tcase_create("stability");
  tcase_set_timeout(stability, 120);
  tcase_add_loop_test(stability, test_lambda_min_against_dense, 0, 3);
  tcase_add_test(stability, test_inertia_of_a_saddle);
  tcase_add_test(stability, test_ldlt_inertia_of_a_saddle);
  tcase_add_test(stability, test_relax_decides_by_ldlt);
  suite_add_tcase(s, stability);
  TCase *response = tcase_create("response");
  tcase_set_timeout(response, 120);
  tcase_add_test(response, test_k1_is_the_slope);
  tcase_add_test(response, test_floppy_square);
  tcase_add_test(response, test_floppy_stable_by_shifted_inertia);
  tcase_add_test(response, test_follow_up_and_down);
  suite_add_tcase(s, response);
  TCase *errors = tcase_create("errors");
  tcase_set_timeout(errors, 60);
  tcase_add_test(errors, test_errors);
  suite_add_tcase(s, errors);
  return s;
}

int main(void)
{
  return tu_run(zerot_suite());
}
