/* verify/nucleus_t0.c: the zero-temperature reference of the nucleus model
 * (verification item 12): the small-tension stiffness k1 of the
 * filled and the empty shell of the same construction at T = 0, for both
 * presets, from the solver of shellbd/zerot.h.
 *
 * The nucleus shell has z = 4 (<z> ~ 4.7): fewer bonds (N <z> / 2) than the
 * 3N - 6 degrees of freedom off the rigid motions.  At F = 0, with every
 * bond at its rest length and no contact compressed, such a network has
 * zero modes (mechanisms), and when the pole load works on one of them the
 * linear stiffness is zero: the load moves the mechanism until the bonds
 * pull taut.  The filled shell adds the polymer's chain bonds, cross-links
 * and tethers; whether they block the mechanisms is the question.
 *
 * For each preset and interior (same build seed: the same shell):
 *   1. the F = 0 steady state (shellbd_zerot_k1: relax, Newton, aligned);
 *   2. the share of the pole load on the floppy modes, two ways:
 *        sparse: shellbd_zerot_floppy_load, s (c(s) - c(2s)) from two
 *                shifted KLU solves (src/zerot/spectrum.c);
 *        dense:  sum_m (e.v_m)^2 g(lambda_m / s) / |e|^2 over every
 *                eigenpair of H off the symmetry modes (LAPACK dsyevr),
 *                g(x) = 2 / ((1 + x)(2 + x)), the same filter;
 *      a correctness check (PASS/FAIL), tolerance below;
 *   3. the number of zero modes (|lambda| < s) of the dense spectrum,
 *      beside the Maxwell count 3N - 6 - (acting bonds + unbonded
 *      contacts): the nullity of an unstressed network less its states of
 *      self-stress (pull-only links count when taut; a contact of a
 *      bonded pair acts along its bond and adds nothing); prestress moves
 *      the count either way by a few modes;
 *   4. k1 (0 when the share exceeds floppy_share: the load moves a
 *      mechanism), and the replication check of Fig. 4B at T = 0: k1
 *      filled / k1 empty >= 1.5;
 *   5. the same F = 0 steady state by the minimiser (descent minimize,
 *      zerot.h), which the T = 0 curves of the filled shells need: the
 *      same energy as the flow's, a correctness check (the derivation is
 *      beside it); fast tier only: in the full tier the minimiser alone
 *      gives the F = 0 state of steps 1-4.
 *
 * Tolerance of 2 (G: the Gershgorin bound of H, eps: DBL_EPSILON).  The
 * shifted KLU solves are backward stable: x(s) solves (H + sI + dH) x = e
 * with |dH| <= c_1 eps G, so each c(s) is off by at most c_1 eps (G / s)
 * c(s) relative (1/s bounds (H + sI)^-1 off the symmetry modes), and the
 * share s (c(s) - c(2s)) by c_1 eps (G / s) s (c(s) + c(2s)) <= c_1 eps
 * (G / s) (share + 2 s c_range) (c(s) = share / s + c_range + ...), with
 * c_1 = 10 for a pivoted sparse LU of this size.  The dense eigenvalues
 * are off by at most eps G each (Weyl), which moves the filter g(lambda/s)
 * by at most |g'| eps G / s <= 1.5 eps G / s per unit of load weight;
 * mixing inside the cluster of zero modes leaves the sum unchanged.  The
 * tolerance is the sum, (10 + 1.5) eps (G / s) (share + 2 s c_range).
 *
 * Tiers: fast, the quarter-size nucleus of verify/nucleus_fig4.sh (N = 250
 * shell beads at the paper's density, N_p = 69, N_c = nc / 8, N_s = 10,
 * tether margin 1), seed 1; full, the paper's sizes (N = 1000, N_p = 552;
 * dense spectra of up to 4650 coordinates: 910 CPU s and 612 MB in all).
 * Last line "N passed, M failed". */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd.h"
#include "shellbd/hessian.h"
#include "shellbd/polymer.h"
#include "shellbd/zerot.h"
#include "verify.h"

typedef struct {
  double k1, share_sparse, share_dense, tolerance;
  double energy_flow, energy_minimize;
  long minimize_steps;
  size_t zero_modes, maxwell, dim_free;
} t0_result;

static double distance(const shellbd_network *net, const double *r,
                       size_t i, size_t j)
{
  size_t n = net->n_beads;
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j];
  double dz = r[2 * n + i] - r[2 * n + j];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Bonds that act at r: harmonic ones always, pull-only ones when
 * stretched beyond their rest length (slack ones have no stiffness). */
static size_t active_bonds(const shellbd_network *net, const double *r)
{
  size_t count = 0;
  for (size_t b = 0; b < net->n_bonds; b++)
    count += net->bond_kind[b] != SHELLBD_BOND_PULL
             || distance(net, r, net->bond_i[b], net->bond_j[b])
                    > net->rest_length[b];
  return count;
}

/* Unbonded pairs closer than their contact distance at r (Eq. 1 acts on
 * them). */
static size_t contacts(const shellbd_network *net, const double *r)
{
  size_t n = net->n_beads, count = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double d = distance(net, r, i, j), contact = 0, k = 0;
      shellbd_network_pair(net, net->species[i], net->species[j], &k,
                           &contact);
      if (!(d < contact * (1 - 1e-9)))
        continue;
      /* a bonded pair's contact acts along its bond: no new constraint */
      int bonded = 0;
      for (size_t b = 0; b < net->n_bonds && !bonded; b++)
        bonded = (net->bond_i[b] == i && net->bond_j[b] == j)
                 || (net->bond_i[b] == j && net->bond_j[b] == i);
      count += !bonded;
    }
  return count;
}

/* with_flow: the F = 0 steady state by the flow (then again by the
 * minimiser, for the comparison of item 5); else by the minimiser only
 * (the full tier: at N = 1552 the flow had not finished after 27 CPU
 * minutes, the minimiser takes about 80 s). */
static int analyse(const shellbd_network *net, t0_result *out, int with_flow,
                   shellbd_error *err)
{
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  if (!with_flow)
    p.descent = SHELLBD_ZEROT_DESCENT_MINIMIZE;
  size_t n = net->n_beads, dim = 3 * n;
  int status = SHELLBD_ENOMEM;
  shellbd_zerot *z = shellbd_zerot_alloc(net, &p, err);
  shellbd_hessian *h = shellbd_hessian_alloc(n);
  double *r = malloc(dim * sizeof *r);
  double *modes = malloc(SHELLBD_MAX_RIGID_MODES * dim * sizeof *modes);
  double *lambda = malloc(dim * sizeof *lambda);
  double *vectors = malloc(dim * dim * sizeof *vectors);
  shellbd_hessian_eigen *w = NULL;
  if (z == NULL || h == NULL || r == NULL || modes == NULL || lambda == NULL
      || vectors == NULL) {
    if (z != NULL)
      shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    goto done;
  }
  shellbd_zerot_stats stats;
  if ((status = shellbd_zerot_k1(z, net, net->r, &out->k1, r, &stats, err)))
    goto done;
  out->energy_flow = with_flow ? stats.energy : NAN;
  out->energy_minimize = stats.energy;
  out->minimize_steps = stats.min_steps;
  /* The same F = 0 steady state by the minimiser (zerot.h, "minimize"),
   * in a workspace of its own, from the same built state. */
  if (with_flow) {
    shellbd_zerot_params pm = p;
    pm.descent = SHELLBD_ZEROT_DESCENT_MINIMIZE;
    shellbd_zerot *zm = shellbd_zerot_alloc(net, &pm, err);
    if (zm == NULL) {
      status = err->status != SHELLBD_OK ? err->status : SHELLBD_ENOMEM;
      goto done;
    }
    memcpy(vectors, net->r, dim * sizeof *vectors);
    status = shellbd_zerot_steady_state(zm, net, vectors, 0.0, &stats, err);
    shellbd_zerot_free(zm);
    if (status != SHELLBD_OK)
      goto done;
    out->energy_minimize = stats.energy;
    out->minimize_steps = stats.min_steps;
  }
  if ((status = shellbd_zerot_floppy_load(z, net, r, 0.0, &out->share_sparse,
                                          err)))
    goto done;
  double c_range = 0;
  if ((status = shellbd_zerot_compliance(z, net, r, 0.0, &c_range, NULL,
                                         err)))
    goto done;
  if ((status = shellbd_hessian_compute(h, net, r, NULL, err)))
    goto done;
  size_t m = shellbd_hessian_rigid_modes(net, r, shellbd_hessian_symmetries(0),
                                         modes);
  size_t k = dim - m;
  if ((w = shellbd_hessian_eigen_alloc(n, k)) == NULL) {
    status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    goto done;
  }
  if ((status = shellbd_hessian_eigen_lowest(w, h, modes, m, k, lambda,
                                             vectors, err)))
    goto done;
  double s = p.floppy_shift, share = 0;
  out->zero_modes = 0;
  for (size_t j = 0; j < k; j++) {
    const double *v = vectors + dim * j;
    double ev = v[net->pole_max] - v[net->pole_min];
    double x = lambda[j] / s;
    /* g is meaningful for lambda > -s; below, an unstable mode, which the
     * steady state has none of (its inertia check) */
    share += ev * ev * 2 / ((1 + x) * (2 + x)) / 2;
    out->zero_modes += fabs(lambda[j]) < s;
  }
  out->share_dense = share;
  out->dim_free = k;
  size_t constraints = active_bonds(net, r) + contacts(net, r);
  out->maxwell = k > constraints ? k - constraints : 0;
  double g = shellbd_hessian_gershgorin(h);
  if (!isfinite(c_range))
    c_range = 0;   /* floppy: the share term dominates */
  out->tolerance = (10 + 1.5) * DBL_EPSILON * (g / s)
                   * (share + 2 * s * c_range) + 1e-300;
  status = SHELLBD_OK;
done:
  shellbd_hessian_eigen_free(w);
  free(vectors);
  free(lambda);
  free(modes);
  free(r);
  shellbd_hessian_free(h);
  shellbd_zerot_free(z);
  return status;
}

int main(void)
{
  verify_run *run = verify_begin("nucleus_t0");
  if (run == NULL)
    return 1;
  int full = verify_tier_get() == VERIFY_TIER_FULL;
  static const int presets[] = { SHELLBD_PRESET_PAPER,
                                 SHELLBD_PRESET_AUTHORS_CODE };
  for (int q = 0; q < 2; q++) {
    int preset = presets[q];
    const char *name = shellbd_preset_name(preset);
    shellbd_polymer_params np;
    shellbd_nucleus_params_default(&np, preset);
    np.shell.mixing = shellbd_preset_mixing(preset);
    np.shell.seed = 1;
    if (!full) {
      /* verify/nucleus_fig4.sh's fast tier: a quarter of the beads at the
       * paper's density and polymer volume fraction */
      np.crosslinks = np.crosslinks / 8;
      np.shell.beads = 250;
      np.shell.radius *= 0.5;
      np.beads = 69;
      np.tethers = 10;
      np.tether_margin = 1;
    }
    t0_result res[2];
    int ok = 1;
    for (int filled = 0; filled < 2 && ok; filled++) {
      shellbd_network *net = NULL;
      shellbd_error err = { 0 };
      int status = filled ? shellbd_build_nucleus(&np, &net, &err)
                          : shellbd_build_shell(&np.shell, &net, &err);
      if (status == SHELLBD_OK)
        status = analyse(net, &res[filled], !full, &err);
      char id[64];
      snprintf(id, sizeof id, "nucleus-t0-floppy-%s-%s", name,
               filled ? "filled" : "empty");
      if (status != SHELLBD_OK) {
        verify_error(run, id, "12", err.message);
        ok = 0;
      } else {
        const t0_result *t = &res[filled];
        verify_info(run, "%s %s, T = 0, F = 0: %zu beads, k1 = %.6g f0/a; "
                    "%zu zero modes (|lambda| < 1e-6 f0/a) of %zu "
                    "coordinates off the rigid motions; Maxwell count "
                    "3N - 6 - acting bonds - unbonded contacts = %zu; "
                    "floppy share sparse - dense = %.3g (tolerance %.3g)",
                    name, filled ? "filled" : "empty", net->n_beads, t->k1,
                    t->zero_modes, t->dim_free, t->maxwell,
                    t->share_sparse - t->share_dense, t->tolerance);
        char claim[160];
        snprintf(claim, sizeof claim,
                 "%s %s shell at T = 0, F = 0: the share of the pole load on "
                 "the floppy modes, sparse = dense", name,
                 filled ? "filled" : "empty");
        verify_report(run, &(verify_check) {
          .id = id, .item = "12", .kind = VERIFY_CORRECTNESS,
          .compare = VERIFY_WITHIN, .claim = claim,
          .method = "shellbd_zerot_floppy_load (two shifted KLU solves, "
                    "s = 1e-6 f0/a) against the full dense spectrum off the "
                    "rigid motions (LAPACK), the same filter "
                    "2 / ((1 + l/s)(2 + l/s))",
          .source = "the dense eigendecomposition",
          .derivation = "backward error of the shifted solves, 10 eps G/s "
                        "relative, plus Weyl's bound eps G on each dense "
                        "eigenvalue through the filter's slope 1.5/s "
                        "(G: Gershgorin bound of H; header of "
                        "verify/nucleus_t0.c)",
          .unit = "",
          .expected = t->share_dense, .tolerance = t->tolerance,
          .measured = t->share_sparse, .se = NAN });
        snprintf(id, sizeof id, "nucleus-t0-minimize-%s-%s", name,
                 filled ? "filled" : "empty");
        snprintf(claim, sizeof claim,
                 "%s %s shell at T = 0, F = 0: the minimiser reaches the "
                 "flow's minimum (same energy)", name,
                 filled ? "filled" : "empty");
        verify_info(run, "%s %s: minimiser %ld steps, U = %.12g f0 a; flow "
                    "and Newton U = %.12g f0 a", name,
                    filled ? "filled" : "empty", t->minimize_steps,
                    t->energy_minimize, t->energy_flow);
        if (isnan(t->energy_flow))
          verify_info(run, "%s: not checked in the full tier (the flow "
                      "does not finish at this size in a session)", id);
        else
          verify_report(run, &(verify_check) {
            .id = id, .item = "12", .kind = VERIFY_CORRECTNESS,
            .compare = VERIFY_WITHIN, .claim = claim,
            .method = "shellbd_zerot_steady_state at F = 0 from the built "
                      "state, descent minimize (damped Newton on U) against "
                      "the default (CVODE flow, KINSOL polish)",
            .source = "the flow's steady state",
            .derivation = "both within force_tol = 1e-9 f0 per bead of "
                          "one minimum set: they differ in U by at most "
                          "N force_tol^2 / (2 lambda_+), N 5e-13 f0 a for "
                          "modes stiffer than lambda_+ = floppy_shift = "
                          "1e-6 f0/a (softer ones are the flat floppy "
                          "directions), plus the summation round-off of U, "
                          "bounded by 1e-10 |U| (the drivers' energy "
                          "round-off)",
            .unit = "f0 a",
            .expected = t->energy_flow,
            .tolerance = 1e-10 * fabs(t->energy_flow)
                         + (double) net->n_beads * 1e-18 / (2 * 1e-6),
            .measured = t->energy_minimize, .se = NAN });
      }
      shellbd_network_free(net);
    }
    if (!ok)
      continue;
    char id[64], claim[160];
    snprintf(id, sizeof id, "nucleus-t0-k1-%s", name);
    snprintf(claim, sizeof claim,
             "%s: at T = 0 the filled shell's small-tension stiffness k1 "
             "is markedly higher than the empty shell's", name);
    /* "Markedly stiffens" (Fig. 4B): k1 filled / k1 empty >= 1.5, a margin
     * fixed before the data.  k1 = 0 is a floppy shell, so a rigid filled
     * shell over a floppy empty one is infinitely stiffer, and two floppy
     * shells are equally soft (ratio 1).  At T = 0 the value is exact. */
    const double k1e = res[0].k1, k1f = res[1].k1;
    const double ratio = k1e > 0.0 ? k1f / k1e : (k1f > 0.0 ? INFINITY : 1.0);
    verify_replicate(run, &(verify_claim) {
      .id = id, .item = "12", .claim = claim,
      .method = "shellbd_zerot_k1 (1/(e.H+e) at the F = 0 steady state; 0 "
                "when the load moves a mechanism) of a shell and of the same "
                "shell filled (same build seed); k1 filled / k1 empty (both "
                "0: 1, equally floppy; only the empty one 0: inf)",
      .source = "Fig. 4B (chromatin markedly stiffens the small-tension "
                "response)",
      .reason = "'markedly stiffer' read as at least 1.5 times as stiff",
      .ci_method = "exact (deterministic T = 0 state)",
      .unit = "", .paper = NAN, .region_low = 1.5, .region_high = INFINITY,
      .measured = ratio, .se = NAN, .ci_low = ratio, .ci_high = ratio });
  }
  return verify_end(run);
}
