/* verify/tzero_quench.c: the T -> 0 limit of Brownian dynamics measured
 * about the minimum each sample belongs to (verification item 5).
 *
 * tzero_limit.sh compares the BD mean of the pole separation d with d_0,
 * the T = 0 solution of the continuation branch.  A shell with several
 * minima near the branch does not give a deviation linear in kT that way:
 * once kT reaches the barriers between minima, BD visits the others too,
 * and <d> - d_0 picks up a part that does not vanish smoothly with kT.
 * Here every sample x of the BD run is quenched, by the steady state of
 * the gradient flow (zerot.h (1)) from x at the same tension
 * (shellbd_zerot_steady_state: CVODE's descent, then Newton), to q(x), the
 * minimum of its basin of attraction, and the observable is the paired
 * difference
 *
 *   Y(x) = d(x) - d(q(x)).
 *
 * Why <Y> is a + b kT with a = 0: within one basin, expanding U about its
 * minimum, <d(x) - d(q)> = kT [ (1/2) tr(H^-1 grad grad d) - (third
 * derivatives of U) ] + O(kT^2), with no term of order kT^0; the weights
 * of the basins change with kT but every basin's term vanishes with it.
 * The Euler-Maruyama bias of the stationary law is O(dt) times the noise
 * variance, O(kT dt): no constant either.  So the weighted least-squares
 * line through <Y> at kT = 1e-4, 3e-4 and 1e-3 must have an intercept
 * |a| <= 4 SE(a).  A constant that survives would be an error of the BD
 * step or of the solvers, not of the landscape.
 *
 * The same samples also give the unpaired deviation d(x) - d_0, whose line
 * is what tzero_limit.sh fits (printed, not checked here), the share of
 * samples whose minimum is not the branch's (|d(q) - d_0| > 1e-6 a, far
 * above the solver's 1e-8) and the number of distinct minima met.
 *
 * Shell: the paper's construction, sigma = N / R^2 = 20, seed 1, N = 60
 * (fast) or 250 (full), as tzero_limit.sh; F = 0.5, below the first fold;
 * BD from the branch minimum (preset paper: drag 1, kT), dt = 5e-4, for
 * 400 (fast) or 5000 (full) tau, a sample every 2 or 5 tau.  SE: of the
 * series of Y after its first 10%, by block averaging over blocks of at
 * least 5 integrated autocorrelation times (shellbd/stats.h); the slowest
 * mode of the branch's minimum relaxes in 1 / lambda_min = 70 (fast) or
 * 685 (full) tau, so the correlation of the series is measured, not
 * assumed, and a series shorter than 20 autocorrelation times is named.
 * Seeds: shellbd_seed_derive(1, "tzero-quench-kT<kT>").
 *
 * k1 by BD, quench-paired (check 6c in the form of check 5): the BD
 * secant F / (<d>_F - <d>_0) against the secant of the samples' own minima,
 * F / (<d(q)>_F - <d(q)>_0), where the F = 0 samples come from a second run
 * at each kT from the F = 0 minimum of the same shell (seeds
 * "tzero-quench-F0-kT<kT>", independent of the loaded runs).  Their
 * inverse secants differ by D = (<Y>_F - <Y>_0) / F, and by the same
 * expansion D = a + b kT with a = 0: the intercept of the weighted line
 * through D at the three kT must vanish within 4 SE (the two series are
 * independent, so the SEs add in quadrature).  tzero_limit.sh's unpaired
 * secant, against the continuation branch's, is kept there as an INFO
 * row. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>

#include "shellbd.h"
#include "shellbd/zerot.h"
#include "verify.h"

enum { N_KT = 3 };

/* Minima are told apart by their pole separations: a difference above
 * this (a) is another minimum, as the solver's states are within ~1e-8 a
 * of theirs (two minima of equal d would count as one). */
static const double same_minimum = 1e-6;

/* Intercept a and its SE of the weighted (1/SE^2) line y = a + b x
 * (gsl_fit_wlinear: cov00 is (X'WX)^-1, unscaled, as the SEs are known). */
static int fit_intercept(const double *x, const shellbd_series_stats *y,
                         double *a, double *se_a)
{
  double w[N_KT], mean[N_KT], b, cov00, cov01, cov11, chi2;
  for (size_t k = 0; k < N_KT; k++) {
    w[k] = 1 / (y[k].se * y[k].se);
    mean[k] = y[k].mean;
  }
  int status = gsl_fit_wlinear(x, 1, w, 1, mean, 1, N_KT, a, &b, &cov00,
                               &cov01, &cov11, &chi2);
  *se_a = sqrt(cov00);
  return status == GSL_SUCCESS && isfinite(*a) && isfinite(*se_a) ? 0 : -1;
}

/* |r_pole_max - r_pole_min|, as the pole_distance column of `shellbd run`
 * (observe.h): unchanged by rotations of the whole shell. */
static int pole_distance(const shellbd_network *net, const double *r,
                         double *d)
{
  shellbd_observables obs;
  int status = shellbd_observe(net, r, &obs);
  *d = obs.pole_distance;
  return status;
}

static int compare_doubles(const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;
  return (x > y) - (x < y);
}

/* Minima among the quenched separations d_q[0..n) (sorted in place): runs
 * of values closer than same_minimum count as one. */
static size_t distinct_minima(double *d_q, size_t n)
{
  qsort(d_q, n, sizeof *d_q, compare_doubles);
  size_t count = n > 0;
  for (size_t k = 1; k < n; k++)
    count += d_q[k] - d_q[k - 1] > same_minimum;
  return count;
}

typedef struct {
  shellbd_series_stats paired, unpaired;
  double off_branch;      /* share of samples with another minimum */
  double first_off;       /* time of the first such sample, tau (NAN) */
  double energy_shift;    /* mean U(q) - U_0, f0 a */
  size_t minima;          /* distinct minima met */
  double worst_residual;  /* largest max |f| of a quench, f0 */
} kt_result;

/* The samples of run_kt: the state after each `every` steps quenched. */
typedef struct {
  shellbd_zerot *z;
  double *q;                  /* dim: the quenched copy */
  size_t dim;
  double tension, d0, u0;
  size_t samples;
  unsigned long long every;
  double dt;
  double *paired, *unpaired, *d_q;  /* per sample */
  size_t off;                 /* samples quenched to another minimum */
  kt_result *out;
} quench_samples;

/* The sample callback: sample s = step / every - 1 of the trajectory r,
 * quenched by the steady-state solver, its pole distance paired with the
 * quench's. */
static int quench_sample(void *data, const shellbd_network *net,
                         const double *r, unsigned long long step,
                         shellbd_error *err)
{
  quench_samples *qs = data;
  kt_result *out = qs->out;
  size_t s = (size_t) (step / qs->every) - 1;
  memcpy(qs->q, r, qs->dim * sizeof *qs->q);
  shellbd_zerot_stats st;
  int status;
  if ((status = shellbd_zerot_steady_state(qs->z, net, qs->q, qs->tension,
                                           &st, err)))
    return status;
  out->worst_residual = fmax(out->worst_residual, st.residual);
  double d;
  if ((status = pole_distance(net, r, &d))
      || (status = pole_distance(net, qs->q, &qs->d_q[s])))
    return shellbd_error_set(err, status, "observables: no shell bead");
  qs->paired[s] = d - qs->d_q[s];
  qs->unpaired[s] = d - qs->d0;
  if (fabs(qs->d_q[s] - qs->d0) > same_minimum) {
    if (qs->off++ == 0)
      out->first_off = (double) ((s + 1) * qs->every) * qs->dt;
  }
  out->energy_shift += (st.energy - qs->u0) / (double) qs->samples;
  return SHELLBD_OK;
}

/* BD at kT from the branch minimum `start` (d_0 = d0); a sample every
 * `every` steps, `samples` in all, each quenched in z. */
static int run_kt(const shellbd_network *net, shellbd_zerot *z,
                  const double *start, double d0, double u0, double tension,
                  double kT, unsigned long long every, size_t samples,
                  const char *stream, kt_result *out, shellbd_error *err)
{
  size_t dim = 3 * net->n_beads;
  char key[64];
  snprintf(key, sizeof key, "%s%g", stream, kT);
  unsigned long seed = shellbd_seed_for_gsl(shellbd_seed_derive(1, key));
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, seed, 0.3, err);
  double *r = malloc(dim * sizeof *r), *q = malloc(dim * sizeof *q);
  double *paired = malloc(samples * sizeof *paired);
  double *unpaired = malloc(samples * sizeof *unpaired);
  double *d_q = malloc(samples * sizeof *d_q);
  int status = SHELLBD_ENOMEM;
  if (bd == NULL || r == NULL || q == NULL || paired == NULL
      || unpaired == NULL || d_q == NULL) {
    if (bd != NULL)
      shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    else
      status = err->status;
    goto done;
  }
  memcpy(r, start, dim * sizeof *r);
  shellbd_bd_params p = { .dt = SHELLBD_DT_DEFAULT, .drag = 1.0, .kT = kT,
                          .tension = tension };
  out->worst_residual = 0;
  out->first_off = NAN;
  out->energy_shift = 0;
  quench_samples qs = { .z = z, .q = q, .dim = dim, .tension = tension,
                        .d0 = d0, .u0 = u0, .samples = samples,
                        .every = every, .dt = p.dt, .paired = paired,
                        .unpaired = unpaired, .d_q = d_q, .off = 0,
                        .out = out };
  const shellbd_trajectory_params tp = {
    .bd = p, .steps = (unsigned long long) samples * every,
    .sample_steps = every, .sample_first = 0
  };
  if ((status = shellbd_trajectory_run(bd, net, r, &tp, quench_sample, &qs,
                                       NULL, err)))
    goto done;
  size_t off = qs.off;
  const size_t skip = samples / 10;
  if ((status = shellbd_stats_series(paired + skip, samples - skip,
                                     &out->paired))
      || (status = shellbd_stats_series(unpaired + skip, samples - skip,
                                        &out->unpaired))) {
    shellbd_error_set(err, status, "kT = %g: a non-finite sample", kT);
    goto done;
  }
  out->off_branch = (double) off / (double) samples;
  out->minima = distinct_minima(d_q, samples);
  status = SHELLBD_OK;
done:
  shellbd_bd_free(bd);
  free(r);
  free(q);
  free(paired);
  free(unpaired);
  free(d_q);
  return status;
}

int main(void)
{
  verify_run *run = verify_begin("tzero_quench");
  if (run == NULL)
    return 1;
  const int full = verify_tier_get() == VERIFY_TIER_FULL;
  const size_t n = full ? 250 : 60;
  const double tension = 0.5, bd_time = full ? 5000 : 400;
  const double sample_time = full ? 5 : 2;
  const double kTs[N_KT] = { 1e-4, 3e-4, 1e-3 };
  const unsigned long long every =
    (unsigned long long) llround(sample_time / SHELLBD_DT_DEFAULT);
  const size_t samples = (size_t) llround(bd_time / sample_time);
  char method[512];
  snprintf(method, sizeof method, "N = %zu shell (seed 1) at F = %g; BD at "
           "kT = 1e-4, 3e-4, 1e-3 (paper preset), %g tau each at F and at "
           "F = 0, every %g tau a sample quenched by the T = 0 steady state "
           "from it", n, tension,
           bd_time, sample_time);

  shellbd_network *net = NULL;
  shellbd_zerot *z = NULL;
  double *start = NULL;
  shellbd_error err = { 0 };
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  double k1, lambda;
  shellbd_zerot_stats branch;
  double *start0 = NULL;
  if (verify_build_shell(n, 1, &net, &err) != SHELLBD_OK
      || (z = shellbd_zerot_alloc(net, &zp, &err)) == NULL
      || (start = malloc(3 * n * sizeof *start)) == NULL
      || (start0 = malloc(3 * n * sizeof *start0)) == NULL
      || shellbd_zerot_k1(z, net, net->r, &k1, start, NULL, &err)
      || (memcpy(start0, start, 3 * n * sizeof *start0), 0)
      || shellbd_zerot_follow(z, net, start, 0.0, tension, &branch, &err)
      || shellbd_zerot_lambda_min(z, net, start, tension, &lambda, NULL,
                                  &err)) {
    verify_error(run, "tzero-limit-quench", "5",
                 err.message[0] ? err.message : "out of memory");
    goto done;
  }
  double d0, d00;
  if (pole_distance(net, start, &d0) != SHELLBD_OK
      || pole_distance(net, start0, &d00) != SHELLBD_OK) {
    verify_error(run, "tzero-limit-quench", "5", "no shell bead");
    goto done;
  }
  verify_info(run, "T = 0: d_0(%g) = %.10g a, U_0 = %.10g f0 a on the "
              "continuation branch; lambda_min there %.4g f0/a", tension, d0,
              branch.energy, lambda);

  shellbd_series_stats paired[N_KT], unpaired[N_KT], secant[N_KT];
  for (int k = 0; k < N_KT; k++) {
    kt_result res = { 0 }, free_res = { 0 };
    if (run_kt(net, z, start, d0, branch.energy, tension, kTs[k], every,
               samples, "tzero-quench-kT", &res, &err) != SHELLBD_OK) {
      verify_error(run, "tzero-limit-quench", "5", err.message);
      goto done;
    }
    if (run_kt(net, z, start0, d00, NAN, 0.0, kTs[k], every, samples,
               "tzero-quench-F0-kT", &free_res, &err) != SHELLBD_OK) {
      verify_error(run, "k1-bd-quench", "6", err.message);
      goto done;
    }
    /* D = (<Y>_F - <Y>_0) / F, its SE from the two independent series */
    secant[k] = (shellbd_series_stats) {
      .mean = (res.paired.mean - free_res.paired.mean) / tension,
      .se = hypot(res.paired.se, free_res.paired.se) / tension
    };
    verify_info(run, "kT = %g, F = 0: <d - d(q)> = %.4g +- %.2g a (tau_int "
                "%.3g tau%s), %zu distinct minima; BD secant %.6g f0/a "
                "against the secant of the samples' minima %.6g f0/a",
                kTs[k], free_res.paired.mean, free_res.paired.se,
                free_res.paired.tau_int * sample_time,
                free_res.paired.reliable ? "" : ", SHORTER than 20 tau_int",
                free_res.minima,
                tension / (res.unpaired.mean + d0 - free_res.unpaired.mean
                           - d00),
                tension / (res.unpaired.mean + d0 - res.paired.mean
                           - (free_res.unpaired.mean + d00
                              - free_res.paired.mean)));
    char first_off[32] = "none";
    if (isfinite(res.first_off))
      snprintf(first_off, sizeof first_off, "t = %g tau", res.first_off);
    paired[k] = res.paired;
    unpaired[k] = res.unpaired;
    verify_info(run, "kT = %g: <d - d(q)> = %.4g +- %.2g a (tau_int %.3g "
                "tau, %zu blocks%s); <d> - d_0 = %.4g +- %.2g a (tau_int "
                "%.3g tau%s); %.1f%% of samples in another minimum than the "
                "branch's (the first: %s), %zu distinct minima, "
                "<U(q)> - U_0 = %.3g f0 a; largest quench residual %.2g f0",
                kTs[k], res.paired.mean, res.paired.se,
                res.paired.tau_int * sample_time, res.paired.n_blocks,
                res.paired.reliable ? "" : ", SHORTER than 20 tau_int",
                res.unpaired.mean, res.unpaired.se,
                res.unpaired.tau_int * sample_time,
                res.unpaired.reliable ? "" : ", SHORTER than 20 tau_int",
                100 * res.off_branch, first_off, res.minima,
                res.energy_shift, res.worst_residual);
  }
  double a, se_a;
  if (fit_intercept(kTs, unpaired, &a, &se_a)) {
    verify_error(run, "tzero-limit-quench", "5", "the unpaired line fit failed");
    goto done;
  }
  verify_info(run, "unpaired line <d> - d_0 = a + b kT (as tzero_limit.sh): "
              "a = %.3g +- %.2g a", a, se_a);
  if (fit_intercept(kTs, paired, &a, &se_a)) {
    verify_error(run, "tzero-limit-quench", "5", "the line fit failed");
    goto done;
  }
  verify_report(run, &(verify_check) {
    .id = "tzero-limit-quench", .item = "5", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN,
    .claim = "BD tends to the T = 0 minimum of each sample's basin, "
             "linearly in kT: the intercept of <d(x) - d(q(x))> = a + b kT "
             "vanishes",
    .method = method,
    .source = "expansion of U about each minimum; Euler bias O(kT dt)",
    .derivation = "4 SE of the intercept", .unit = "a",
    .expected = 0.0, .tolerance = 4 * se_a, .measured = a, .se = se_a });
  if (fit_intercept(kTs, secant, &a, &se_a)) {
    verify_error(run, "k1-bd-quench", "6", "the line fit failed");
    goto done;
  }
  verify_report(run, &(verify_check) {
    .id = "k1-bd-quench", .item = "6", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN,
    .claim = "k1 by BD: the BD secant tends to the secant of the samples' "
             "own minima, linearly in kT: the intercept of "
             "(<d - d(q)>_F - <d - d(q)>_0) / F = a + b kT vanishes",
    .method = method,
    .source = "expansion of U about each minimum; Euler bias O(kT dt)",
    .derivation = "4 SE of the intercept", .unit = "a/f0",
    .expected = 0.0, .tolerance = 4 * se_a, .measured = a, .se = se_a });
done:
  shellbd_zerot_free(z);
  free(start0);
  free(start);
  shellbd_network_free(net);
  return verify_end(run);
}
