/* verify/zerot_crosscheck.c: the zero-temperature solvers against the
 * Euler integrator of bd.h (docs/zerot.md, cross-validations 1-3).  Exit status 0
 * when every check passes; one line per check on stdout.
 *
 * Reported through verify/verify.h; last line "N passed, M failed".
 *
 * Shell: N = 60 beads, R = sqrt(N / 20), the paper's construction, seed 1.
 * Start: its F = 0 steady state rotated so that the pole axis is along x
 * (shellbd_zerot_k1 returns it), loaded at F = 0.5, below the first fold of
 * this shell (checked: the continuation 0 -> 0.5 needs no CVODE).
 *
 * 1. Euler at kT = 0, dt = 5e-4, drag 1 (shellbd_bd_step) from the start
 *    reaches the KINSOL state.  The Euler map r -> r + dt f(r) has exactly
 *    the equilibria f = 0 as fixed points, so its step error shapes the
 *    path but not the end: from the same basin it converges to the same
 *    minimum.  When it is stopped with max_i |f_i| <= eps_E (here after
 *    tau_2 = 1000, the paper's zero-temperature stage, whatever residual
 *    that leaves), it is off that minimum by |r - r*|_2 <= sqrt(N) eps_E /
 *    lambda_min (lambda_min: smallest eigenvalue of H off the symmetry
 *    modes), the KINSOL state by sqrt(N) eps_K / lambda_min; the pole
 *    separation x_max - x_min (invariant under the symmetries at F > 0)
 *    moves by at most sqrt(2) times the sum, a bond length by 2 times it.
 * 2. CVODE (rtol 1e-12, atol 1e-14 a) and Euler trajectories from the
 *    start under F = 3 agree at t = 0.05 and 0.2 (the shell is still
 *    moving; by t ~ 1 it has nearly stopped): the Euler error e(dt) = max_i |r_E - r_C| at
 *    dt = 4e-4 ... 5e-5 (halving) is first order: the least-squares slope
 *    of log e against log dt is 1 within 0.1, and each halving of dt
 *    halves e within 0.05 (e(dt) = C1 dt + C2 dt^2: the ratio is 1/2 +
 *    (C2 / C1) dt / 2 + ..., the slope 1 + (C2 / C1) dt; the checks allow
 *    |C2 / C1| dt <= 0.1).  CVODE's own error, from a run at rtol 1e-9,
 *    must be below 1% of the smallest Euler error.
 * 3. KINSOL (continuation, steady_state) and CVODE (relax) steady states
 *    agree within sqrt(N) (eps_K + eps_C) / lambda_min (as in 1). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd.h"
#include "shellbd/hessian.h"
#include "shellbd/zerot.h"
#include "verify.h"

/* One check of this program: |measured - expected| <= tolerance, item 4 of
 * the verification suite (the T = 0 answer three ways). */
static void check(verify_run *run, const char *id, const char *claim,
                  const char *source, const char *derivation, const char *unit,
                  double expected, double measured, double tolerance)
{
  verify_report(run, &(verify_check) {
    .id = id, .item = "4", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN, .claim = claim,
    .method = "N = 60 shell (seed 1), F = 0 steady state loaded at F = 0.5 "
              "(trajectories at F = 3)",
    .source = source, .derivation = derivation, .unit = unit,
    .expected = expected, .tolerance = tolerance, .measured = measured,
    .se = NAN });
}

static void die(const char *what, const shellbd_error *err)
{
  printf("FAIL %s: %s\n0 passed, 1 failed\n", what, err->message);
  exit(1);
}

static double pole_separation(const shellbd_network *net, const double *r)
{
  return r[net->pole_max] - r[net->pole_min];
}

static double bond_difference(const shellbd_network *net, const double *a,
                              const double *b)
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

static double max_bead_distance(size_t n, const double *a, const double *b)
{
  double worst = 0;
  for (size_t i = 0; i < n; i++)
    worst = fmax(worst, sqrt(pow(a[i] - b[i], 2) + pow(a[n + i] - b[n + i], 2)
                             + pow(a[2 * n + i] - b[2 * n + i], 2)));
  return worst;
}

static double residual(const shellbd_network *net, const double *r, double F)
{
  double *f = malloc(3 * net->n_beads * sizeof *f);
  shellbd_forces_compute(net, r, F, NULL, f, NULL);
  double m = shellbd_forces_max_norm(net->n_beads, f);
  free(f);
  return m;
}

/* Euler at kT = 0 from r for `steps` steps of dt. */
static void euler(const shellbd_network *net, double *r, double tension,
                  double dt, unsigned long long steps)
{
  shellbd_error err = { 0 };
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 1, 0.3, &err);
  if (bd == NULL)
    die("Euler workspace", &err);
  const shellbd_trajectory_params tp = {
    .bd = { dt, 1.0, 0.0, tension }, .steps = steps, .sample_steps = 1
  };
  if (shellbd_trajectory_run(bd, net, r, &tp, NULL, NULL, NULL, &err)
      != SHELLBD_OK)
    die("Euler step", &err);
  shellbd_bd_free(bd);
}

int main(void)
{
  verify_run *run = verify_begin("zerot_crosscheck");
  if (run == NULL)
    return 1;
  const size_t n = 60;
  const double tension = 0.5;
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  if (verify_build_shell(n, 1, &net, &err) != SHELLBD_OK)
    die("build", &err);
  size_t dim = 3 * n;
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  shellbd_zerot *z = shellbd_zerot_alloc(net, &zp, &err);
  if (z == NULL)
    die("zerot workspace", &err);
  double *start = malloc(dim * sizeof *start);
  double *kin = malloc(dim * sizeof *kin), *cv = malloc(dim * sizeof *cv);
  double *eu = malloc(dim * sizeof *eu);
  double k1 = 0;
  if (shellbd_zerot_k1(z, net, net->r, &k1, start, NULL, &err))
    die("F = 0 steady state", &err);

  /* KINSOL: continuation from the start; CVODE: the flow from it. */
  shellbd_zerot_stats sk, sc;
  memcpy(kin, start, dim * sizeof *kin);
  if (shellbd_zerot_follow(z, net, kin, 0.0, tension, &sk, &err))
    die("continuation", &err);
  check(run, "zerot-newton-only", "the continuation 0 -> 0.5 needs Newton "
        "alone (below the first fold): CVODE fallbacks", "no fold below 0.5",
        "exact count", "", 0.0,
        sk.method == SHELLBD_ZEROT_KINSOL ? 0.0 : 1.0, 0.0);
  memcpy(cv, start, dim * sizeof *cv);
  if (shellbd_zerot_relax(z, net, cv, tension, &sc, &err))
    die("relax", &err);
  double lambda = 0;
  if (shellbd_zerot_lambda_min(z, net, kin, tension, &lambda, NULL, &err))
    die("lambda_min", &err);
  printf("INFO k1 = %.10g f0/a, lambda_min(F = %g) = %.6g f0/a, KINSOL "
         "residual %.3g, CVODE residual %.3g (%ld steps, %ld Jacobians, %ld "
         "Newton iterations)\n", k1, tension, lambda, sk.residual,
         sc.residual, sc.cv_steps, sc.cv_jac_evals, sc.cv_nonlin_iters);

  /* 3. KINSOL and CVODE. */
  double bound = sqrt((double) n) * (sk.residual + sc.residual) / lambda;
  double d = fabs(pole_separation(net, kin) - pole_separation(net, cv));
  check(run, "zerot-kinsol-cvode-poles", "KINSOL and CVODE steady states: "
        "pole separation", "the same minimum", "sqrt(2) sqrt(N) (eps_K + "
        "eps_C) / lambda_min", "a", 0.0, d, sqrt(2.0) * bound);
  d = bond_difference(net, kin, cv);
  check(run, "zerot-kinsol-cvode-bonds", "KINSOL and CVODE steady states: "
        "largest bond-length difference", "the same minimum", "2 sqrt(N) "
        "(eps_K + eps_C) / lambda_min", "a", 0.0, d, 2 * bound);

  /* 1. Euler for tau_2 = 1000 (2e6 steps of 5e-4). */
  memcpy(eu, start, dim * sizeof *eu);
  euler(net, eu, tension, 5e-4, 2000000ULL);
  double eps_e = residual(net, eu, tension);
  bound = sqrt((double) n) * (sk.residual + eps_e) / lambda;
  printf("INFO Euler after tau_2 = 1000: max |f| = %.3g f0\n", eps_e);
  d = fabs(pole_separation(net, kin) - pole_separation(net, eu));
  check(run, "zerot-euler-kinsol-poles", "noiseless Euler BD after tau_2 = "
        "1000 reaches the KINSOL state: pole separation", "the same minimum",
        "sqrt(2) sqrt(N) (eps_K + eps_E) / lambda_min", "a", 0.0, d,
        sqrt(2.0) * bound);
  d = bond_difference(net, kin, eu);
  check(run, "zerot-euler-kinsol-bonds", "noiseless Euler BD after tau_2 = "
        "1000 reaches the KINSOL state: bond lengths", "the same minimum",
        "2 sqrt(N) (eps_K + eps_E) / lambda_min", "a", 0.0, d, 2 * bound);

  /* 2. Trajectories. */
  shellbd_zerot_params tight = zp;
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  shellbd_zerot *zt = shellbd_zerot_alloc(net, &tight, &err);
  shellbd_zerot_params loose = zp;
  loose.rtol = 1e-11;
  loose.atol = 1e-13;
  shellbd_zerot *zl = shellbd_zerot_alloc(net, &loose, &err);
  if (zt == NULL || zl == NULL)
    die("zerot workspace", &err);
  const double times[] = { 0.05, 0.2 };
  const double dts[] = { 4e-4, 2e-4, 1e-4, 5e-5 };
  for (size_t t = 0; t < 2; t++) {
    double *ref = malloc(dim * sizeof *ref), *ref2 = malloc(dim * sizeof *ref2);
    memcpy(ref, start, dim * sizeof *ref);
    memcpy(ref2, start, dim * sizeof *ref2);
    if (shellbd_zerot_integrate(zt, net, ref, 3.0, times[t], NULL, &err)
        || shellbd_zerot_integrate(zl, net, ref2, 3.0, times[t], NULL, &err))
      die("CVODE trajectory", &err);
    double cvode_error = max_bead_distance(n, ref, ref2);
    double e[4], sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = 0; k < 4; k++) {
      memcpy(eu, start, dim * sizeof *eu);
      euler(net, eu, 3.0, dts[k],
            (unsigned long long) llround(times[t] / dts[k]));
      e[k] = max_bead_distance(n, eu, ref);
      double x = log(dts[k]), y = log(e[k]);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    double slope = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
    printf("INFO t = %g, F = 3: Euler errors %.4g %.4g %.4g %.4g a at dt = "
           "4e-4 ... 5e-5; CVODE error %.3g a\n", times[t], e[0], e[1], e[2],
           e[3], cvode_error);
    char id[64], claim[160];
    snprintf(id, sizeof id, "zerot-euler-order-t%g", times[t]);
    snprintf(claim, sizeof claim, "Euler trajectories converge to CVODE's at "
             "first order (log-log slope), t = %g", times[t]);
    check(run, id, claim, "first order: slope 1", "|C2/C1| dt <= 0.1", "",
          1.0, slope, 0.1);
    snprintf(id, sizeof id, "zerot-cvode-accuracy-t%g", times[t]);
    snprintf(claim, sizeof claim, "CVODE's own error is below 1%% of the "
             "smallest Euler error, t = %g", times[t]);
    check(run, id, claim, "rtol 1e-9 vs 1e-12 runs", "a reference 100x "
          "better than what it measures", "", 0.0, cvode_error / e[3], 0.01);
    for (int k = 0; k + 1 < 4; k++) {
      snprintf(id, sizeof id, "zerot-euler-halving-%d-t%g", k, times[t]);
      snprintf(claim, sizeof claim, "the Euler error halves with dt, %g -> "
               "%g, t = %g", dts[k], dts[k + 1], times[t]);
      check(run, id, claim, "first order: ratio 1/2", "|C2/C1| dt <= 0.1",
            "", 0.5, e[k + 1] / e[k], 0.05);
    }
    free(ref);
    free(ref2);
  }
  shellbd_zerot_free(zt);
  shellbd_zerot_free(zl);
  shellbd_zerot_free(z);
  free(start);
  free(kin);
  free(cv);
  free(eu);
  shellbd_network_free(net);
  return verify_end(run);
}
