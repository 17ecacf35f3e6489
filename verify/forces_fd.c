/* verify/forces_fd.c: forces and Hessian of built shells against finite
 * differences, and the balance of total force and torque (verification
 * item 1).
 *
 * Shells: the paper's construction (sigma = N / R^2 = 20, seed 1), brought
 * near the force balance at F = 0, 5 and 50 f0 by zero-temperature Euler
 * steps (2 tau), so that bonds are stretched and contacts pressed as in a
 * loaded shell.  At each state, for random unit directions v of R^3N:
 *
 * Forces.  D(h) = (U(r + h v) - U(r - h v)) / (2 h) against -f.v, within
 *   truncation  (h^2 / 6) max |d^3 U / ds^3|.  A pair term k (d - l)^2 / 2
 *     has d^3/ds^3 = -k l d'''(s) (d^2 is quadratic in s), and for the norm
 *     d(s) = |Delta + s w|, d''' = -3 (w.u) |w_perp|^2 / d^2, at most
 *     (2 / sqrt 3) |w|^3 / d^2 (maximised over the angle).  The load term is
 *     linear in r and differences exactly.  So
 *       T = (h^2 / 6) sum_terms k l (2 / sqrt 3) |w|^3 / (d - h |w|)^2;
 *   round-off   the energy is a sum of M terms each to a few ulps, so each
 *     evaluation errs by at most (M + 8) eps S (S = sum of |terms|), and
 *     the difference by R = (M + 8) eps S / h.
 * Hessian.  H v against -(f(r + h v) - f(r - h v)) / (2 h), component by
 *   component, within the bound derived in tests/check_hessian.c (one order
 *   higher: the unit vector's third derivative is at most 3 |w|^3 / d^3):
 *   T_i = (h^2 / 6) sum_terms k l 3 |w|^3 / (d - h |w|)^3 and round-off
 *   8 eps S_i / h + 4 eps sum_j |H_ij v_j|, S_i the sum over the terms on
 *   bead i of k (|d - l| + d): a term's force k (d - l) u is computed to a
 *   few ulps of its size plus the error k eps d of the distance itself,
 *   which dominates for bonds near their rest length.
 * Both bounds need every term smooth on the segment: no contact (d = c)
 * and no pull-only bond (d = l) within h |w| of switching; a direction
 * that would cross one is redrawn (counted).
 * Balance.  Without load, sum_i f_i = 0 and sum_i r_i x f_i = 0 (pair
 * forces are equal, opposite and central); the sums of m addends err by at
 * most m eps S (and m eps sum_i S_i |r_i| for the torque), S_i the sum of
 * the sizes k (|d - l| + d) of the terms acting on bead i, S = sum_i S_i +
 * 2F:
 * the forces of a balanced shell are small differences of large terms, so
 * the terms, not the net forces, set the round-off.  With the load the
 * total force still vanishes (+F and -F on the poles).
 * Each check reports the largest ratio |difference| / bound: PASS when it
 * is at most 1. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "shellbd.h"
#include "verify.h"

static const double fd_step = 1e-5;   /* a: T ~ 1e-8, R ~ 1e-9 here */
static const double eps = DBL_EPSILON;

static double distance(size_t n, const double *r, size_t i, size_t j)
{
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
         dz = r[2 * n + i] - r[2 * n + j];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/* The terms of U that are active at r, as (i, j, k, l) with the smoothness
 * condition on the segment r +- h v; returns 0 when v must be redrawn. */
typedef struct {
  size_t n;
  size_t *i, *j;
  double *k, *l;
  size_t count;
} term_list;

static int collect_terms(const shellbd_network *net, const double *r,
                         const double *v, term_list *t)
{
  size_t n = net->n_beads;
  t->count = 0;
  for (size_t b = 0; b < net->n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    double d = distance(n, r, i, j), w = distance(n, v, i, j);
    double l = net->rest_length[b];
    if (net->bond_kind[b] == SHELLBD_BOND_PULL) {
      if (fabs(d - l) <= 2 * fd_step * w)
        return 0;
      if (d < l)
        continue;
    }
    if (d <= 2 * fd_step * w)
      return 0;
    t->i[t->count] = i;
    t->j[t->count] = j;
    t->k[t->count] = net->stiffness[b];
    t->l[t->count] = l;
    t->count++;
  }
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double k, c;
      shellbd_network_pair(net, net->species[i], net->species[j], &k, &c);
      double d = distance(n, r, i, j), w = distance(n, v, i, j);
      if (fabs(d - c) <= 2 * fd_step * w || d <= 2 * fd_step * w)
        return 0;
      if (d < c && k > 0) {
        t->i[t->count] = i;
        t->j[t->count] = j;
        t->k[t->count] = k;
        t->l[t->count] = c;
        t->count++;
      }
    }
  return 1;
}

typedef struct {
  double force_ratio, hessian_ratio, balance_ratio;
  size_t redrawn;
} fd_result;

/* The three comparisons at state r under tension F, `directions` v's. */
static int compare(const shellbd_network *net, const double *r, double F,
                   gsl_rng *rng, int directions, fd_result *out,
                   shellbd_error *err)
{
  const size_t n = net->n_beads, dim = 3 * n;
  const size_t max_terms = net->n_bonds + n * (n - 1) / 2;
  term_list t = { n, malloc(max_terms * sizeof(size_t)),
                  malloc(max_terms * sizeof(size_t)),
                  malloc(max_terms * sizeof(double)),
                  malloc(max_terms * sizeof(double)), 0 };
  double *v = malloc(dim * sizeof *v), *rp = malloc(dim * sizeof *rp),
         *f = malloc(dim * sizeof *f), *fp = malloc(dim * sizeof *fp),
         *fm = malloc(dim * sizeof *fm), *hv = malloc(dim * sizeof *hv),
         *trunc = malloc(n * sizeof *trunc), *size = malloc(n * sizeof *size);
  shellbd_hessian *h = shellbd_hessian_alloc(n);
  int status = SHELLBD_ENOMEM;
  if (!t.i || !t.j || !t.k || !t.l || !v || !rp || !f || !fp || !fm || !hv
      || !trunc || !size || !h)
    goto done;
  *out = (fd_result) { 0, 0, 0, 0 };
  status = shellbd_forces_compute(net, r, F, NULL, f, NULL);
  if (status == SHELLBD_OK)
    status = shellbd_hessian_compute(h, net, r, NULL, err);
  if (status != SHELLBD_OK)
    goto done;
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  for (int a = 0; a < directions && status == SHELLBD_OK; a++) {
    do {
      double norm = 0;
      for (size_t k = 0; k < dim; k++) {
        v[k] = gsl_ran_gaussian(rng, 1.0);
        norm += v[k] * v[k];
      }
      for (size_t k = 0; k < dim; k++)
        v[k] /= sqrt(norm);
    } while (!collect_terms(net, r, v, &t) && ++out->redrawn < 100);
    if (out->redrawn >= 100) {
      status = SHELLBD_ENOCONV;
      snprintf(err->message, sizeof err->message,
               "100 directions crossed a contact within the FD step");
      break;
    }
    /* forces: the energy difference along v */
    shellbd_energy ep, em;
    for (size_t k = 0; k < dim; k++)
      rp[k] = r[k] + fd_step * v[k];
    status = shellbd_forces_compute(net, rp, F, NULL, fp, &ep);
    for (size_t k = 0; k < dim; k++)
      rp[k] = r[k] - fd_step * v[k];
    if (status == SHELLBD_OK)
      status = shellbd_forces_compute(net, rp, F, NULL, fm, &em);
    if (status != SHELLBD_OK)
      break;
    double T = 0, S = fabs(ep.load) + ep.bond + ep.repulsion;
    for (size_t i = 0; i < n; i++)
      trunc[i] = size[i] = 0;
    for (size_t q = 0; q < t.count; q++) {
      size_t i = t.i[q], j = t.j[q];
      double d = distance(n, r, i, j), w = distance(n, v, i, j);
      double dmin = d - fd_step * w, kl = t.k[q] * t.l[q], w3 = w * w * w;
      T += fd_step * fd_step / 6 * kl * (2 / sqrt(3.0)) * w3 / (dmin * dmin);
      double th = fd_step * fd_step / 6 * kl * 3 * w3 / (dmin * dmin * dmin);
      /* the term's force k (d - l) u carries the absolute error k eps d of
       * the computed distance d, which dominates near rest (d ~ l) */
      double s = t.k[q] * (fabs(d - t.l[q]) + d);
      trunc[i] += th;
      trunc[j] += th;
      size[i] += s;
      size[j] += s;
    }
    double bound = T + (double) (t.count + 8) * eps * S / fd_step;
    double fv = 0;
    for (size_t k = 0; k < dim; k++)
      fv += f[k] * v[k];
    double D = (ep.total - em.total) / (2 * fd_step);
    out->force_ratio = fmax(out->force_ratio, fabs(D + fv) / bound);
    /* Hessian: the force difference along v, component by component */
    shellbd_hessian_matvec(h, v, hv);
    for (size_t k = 0; k < dim; k++) {
      size_t bead = k % n;
      double prod = 0;
      for (size_t e = row_ptr[k]; e < row_ptr[k + 1]; e++)
        prod += fabs(val[e] * v[col[e]]);
      double tol = trunc[bead] + 8 * eps * (size[bead] + fabs(F)) / fd_step
                   + 4 * eps * prod;
      double fd = -(fp[k] - fm[k]) / (2 * fd_step);
      out->hessian_ratio = fmax(out->hessian_ratio, fabs(fd - hv[k]) / tol);
    }
  }
  if (status == SHELLBD_OK) {
    /* balance: total force (with load) and torque (without load) */
    double sum[3] = { 0, 0, 0 }, torque[3] = { 0, 0, 0 }, sabs = 0, srf = 0;
    status = shellbd_forces_compute(net, r, 0.0, NULL, fp, NULL);
    for (size_t i = 0; status == SHELLBD_OK && i < n; i++) {
      double fi[3] = { fp[i], fp[n + i], fp[2 * n + i] };
      double ri[3] = { r[i], r[n + i], r[2 * n + i] };
      for (int c = 0; c < 3; c++)
        sum[c] += f[c * n + i];
      torque[0] += ri[1] * fi[2] - ri[2] * fi[1];
      torque[1] += ri[2] * fi[0] - ri[0] * fi[2];
      torque[2] += ri[0] * fi[1] - ri[1] * fi[0];
      sabs += size[i] + (i == net->pole_min || i == net->pole_max ? F : 0.0);
      srf += size[i] * sqrt(ri[0] * ri[0] + ri[1] * ri[1] + ri[2] * ri[2]);
    }
    /* addends: two per active term and bead, plus the load */
    const double m = 2.0 * (double) t.count + (double) n + 2;
    for (int c = 0; c < 3; c++) {
      out->balance_ratio = fmax(out->balance_ratio,
                                fabs(sum[c]) / (m * eps * sabs));
      out->balance_ratio = fmax(out->balance_ratio,
                                fabs(torque[c]) / (m * eps * srf));
    }
  }
done:
  shellbd_hessian_free(h);
  free(t.i); free(t.j); free(t.k); free(t.l);
  free(v); free(rp); free(f); free(fp); free(fm); free(hv);
  free(trunc); free(size);
  return status;
}

/* The built shell relaxed at tension F for 2 tau (kT = 0). */
static int loaded_state(const shellbd_network *net, double F, double *r,
                        shellbd_error *err)
{
  memcpy(r, net->r, 3 * net->n_beads * sizeof *r);
  shellbd_bd *bd = shellbd_bd_alloc(net, "mt19937", 1, 0.3, err);
  if (bd == NULL)
    return SHELLBD_ENOMEM;
  const shellbd_trajectory_params tp = {
    .bd = { .dt = SHELLBD_DT_DEFAULT, .drag = 1.0, .kT = 0.0, .tension = F },
    .steps = 4000, .sample_steps = 1
  };
  int status = shellbd_trajectory_run(bd, net, r, &tp, NULL, NULL, NULL, err);
  shellbd_bd_free(bd);
  return status;
}

int main(void)
{
  verify_run *run = verify_begin("forces_fd");
  if (run == NULL)
    return 1;
  const int full = verify_tier_get() == VERIFY_TIER_FULL;
  const size_t beads = full ? 1000 : 120;
  const int directions = full ? 8 : 4;
  const double tensions[3] = { 0.0, 5.0, 50.0 };
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  double *r = NULL;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  int status = rng == NULL ? SHELLBD_ENOMEM
                           : verify_build_shell(beads, 1, &net, &err);
  if (status == SHELLBD_OK && (r = malloc(3 * beads * sizeof *r)) == NULL)
    status = SHELLBD_ENOMEM;
  if (status != SHELLBD_OK) {
    verify_error(run, "forces-fd", "1", err.message[0] ? err.message
                                                       : "out of memory");
    gsl_rng_free(rng);
    return verify_end(run);
  }
  gsl_rng_set(rng, shellbd_seed_derive(1, "forces-fd"));
  for (int a = 0; a < 3; a++) {
    const double F = tensions[a];
    fd_result res;
    status = loaded_state(net, F, r, &err);
    if (status == SHELLBD_OK)
      status = compare(net, r, F, rng, directions, &res, &err);
    if (status != SHELLBD_OK) {
      verify_error(run, "forces-fd", "1", err.message[0]
                   ? err.message : shellbd_strerror(status));
      continue;
    }
    char method[200], id[40];
    snprintf(method, sizeof method, "N = %zu shell (seed 1) relaxed 2 tau "
             "at F = %g; %d random directions, h = %g a (%zu redrawn)",
             beads, F, directions, fd_step, res.redrawn);
    snprintf(id, sizeof id, "forces-fd-F%g", F);
    verify_report(run, &(verify_check) {
      .id = id, .item = "1", .kind = VERIFY_CORRECTNESS,
      .compare = VERIFY_WITHIN,
      .claim = "forces are minus the gradient of the energy (Eq. 1, bonds, "
               "load)",
      .method = method,
      .source = "central difference of U along v",
      .derivation = "ratio |D(h) + f.v| / (truncation + round-off bound)",
      .unit = "", .expected = 0.0, .tolerance = 1.0,
      .measured = res.force_ratio, .se = NAN });
    snprintf(id, sizeof id, "hessian-fd-F%g", F);
    verify_report(run, &(verify_check) {
      .id = id, .item = "1", .kind = VERIFY_CORRECTNESS,
      .compare = VERIFY_WITHIN,
      .claim = "the analytic Hessian is minus the Jacobian of the forces",
      .method = method, .source = "central difference of f along v",
      .derivation = "ratio |H v - D(h)| / bound per component, maximum",
      .unit = "", .expected = 0.0, .tolerance = 1.0,
      .measured = res.hessian_ratio, .se = NAN });
    snprintf(id, sizeof id, "balance-F%g", F);
    verify_report(run, &(verify_check) {
      .id = id, .item = "1", .kind = VERIFY_CORRECTNESS,
      .compare = VERIFY_WITHIN,
      .claim = "total force and (unloaded) torque vanish",
      .method = method, .source = "Newton's third law, central pair forces",
      .derivation = "ratio |sum| / (m eps sum|f|), maximum over components",
      .unit = "", .expected = 0.0, .tolerance = 1.0,
      .measured = res.balance_ratio, .se = NAN });
  }
  free(r);
  shellbd_network_free(net);
  gsl_rng_free(rng);
  return verify_end(run);
}
