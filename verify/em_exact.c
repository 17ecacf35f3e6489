/* verify/em_exact.c: the Euler-Maruyama integrator of bd.h against the
 * results it must reproduce exactly at finite dt (verification item 2).
 *
 * The step of Eq. 2 is r <- r + (dt / zeta) f + sqrt(2 kT dt / zeta) xi.
 *
 * Harmonic well.  Two beads joined by one bond of rest length 0 and
 * stiffness k, no repulsion (k_exc = 0): the relative coordinate q = r_1 -
 * r_2 obeys q <- (1 - a) q + sqrt(4 kT dt / zeta) xi with a = 2 k dt / zeta,
 * an AR(1) process per component, exactly.  So (a bead in a well of
 * stiffness k with drag zeta / 2, the formula with zeta -> zeta / 2)
 *   stationary variance  <q_x^2> = (kT / k) / (1 - k dt / zeta),
 *   lag-one autocorrelation rho = 1 - 2 k dt / zeta.
 * Free beads and a constant force.  Two beads, no bond, the tension F on
 * the poles (bead 1: +F x^, bead 0: -F x^): each displacement over a time
 * t = n dt is a sum of n independent Gaussian steps, so exactly
 *   <dx_1> = F t / zeta,   <|dr - <dr>|^2> = 6 kT t / zeta
 * for every dt (the step has no error for a constant force).
 *
 * Standard errors.  Variance: block averaging of the series q_x^2, q_y^2,
 * q_z^2 (stats.h), averaged over the three independent components.  Lag
 * one: for an AR(1) series of n samples the estimator sum q_n q_{n+1} /
 * sum q_n^2 has variance (1 - rho^2) / n (Bartlett), so over three
 * components SE = sqrt((1 - rho^2) / (3 n)).  Free beads: the windows are
 * disjoint, so their displacements are independent; dx has variance
 * s^2 = 2 kT t / zeta, |dr|^2 / s^2 is chi-squared with 3 degrees of
 * freedom (variance 6), so SE(<dx>) = s / sqrt(m) and SE(MSD) = sqrt(6) s^2
 * / sqrt(m) over m windows.  Tolerance: 4 SE (a correct integrator fails one
 * such check with probability 6e-5 under the normal approximation). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "shellbd.h"
#include "verify.h"

static const double k_bond = 100.0, zeta = 1.0, kT = 1.0, dt = 5e-4;

/* Two beads at (0,0,0) and (d,0,0), no repulsion; a bond of stiffness k
 * and rest length 0 when k > 0. */
static shellbd_network *dimer(double k, double d)
{
  shellbd_network *net = shellbd_network_alloc(2);
  if (net == NULL)
    return NULL;
  net->species_table[0].k_exc = 0.0;
  net->mixing = SHELLBD_MIXING_PAPER;
  net->r[1] = d;
  net->pole_min = 0;
  net->pole_max = 1;
  if (k > 0.0 && shellbd_network_add_bond(net, 0, 1, 0.0, k,
                                          SHELLBD_BOND_HARMONIC,
                                          SHELLBD_ORIGIN_SHELL) != SHELLBD_OK) {
    shellbd_network_free(net);
    return NULL;
  }
  return net;
}

/* The samples of well(): q^2 per axis and step, the lag-1 sums of q. */
typedef struct {
  size_t n;
  double *sq;                 /* 3 x n */
  double lag[3], norm[3], prev[3];
} well_samples;

/* The sample callback of well(): q = r_0 - r_1 per axis after step `step`
 * (1..n) of the measured part. */
static int well_sample(void *data, const shellbd_network *net,
                       const double *r, unsigned long long step,
                       shellbd_error *err)
{
  (void) net;
  (void) err;
  well_samples *w = data;
  size_t s = (size_t) step - 1;
  for (int c = 0; c < 3; c++) {
    double q = r[2 * c] - r[2 * c + 1];
    w->sq[c * w->n + s] = q * q;
    w->lag[c] += w->prev[c] * q;
    w->norm[c] += w->prev[c] * w->prev[c];
    w->prev[c] = q;
  }
  return SHELLBD_OK;
}

static int well(verify_run *run, size_t n)
{
  shellbd_error err = { 0 };
  shellbd_network *net = dimer(k_bond, 0.0);
  shellbd_bd *bd = net ? shellbd_bd_alloc(net, "mt19937",
                                          shellbd_seed_derive(1, "em-well"),
                                          0.3, &err)
                       : NULL;
  double *sq = malloc(3 * n * sizeof *sq);
  if (bd == NULL || sq == NULL) {
    verify_error(run, "em-variance", "2", err.message[0] ? err.message
                                                         : "out of memory");
    free(sq);
    shellbd_bd_free(bd);
    shellbd_network_free(net);
    return 0;
  }
  const shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = kT,
                                .tension = 0.0 };
  const double a = 2 * k_bond * dt / zeta;
  /* start from the stationary law's scale; 20 / a steps forget it */
  const shellbd_trajectory_params burn_in = {
    .bd = p, .steps = (size_t) (20 / a), .sample_steps = 1
  };
  int status = shellbd_trajectory_run(bd, net, net->r, &burn_in, NULL,
                                      NULL, NULL, &err);
  well_samples w = { .n = n, .sq = sq, .lag = { 0, 0, 0 },
                     .norm = { 0, 0, 0 } };
  for (int c = 0; c < 3; c++)
    w.prev[c] = net->r[2 * c] - net->r[2 * c + 1];
  const shellbd_trajectory_params measured = {
    .bd = p, .steps = n, .sample_steps = 1
  };
  if (status == SHELLBD_OK)
    status = shellbd_trajectory_run(bd, net, net->r, &measured, well_sample,
                                    &w, NULL, &err);
  double *lag = w.lag, *norm = w.norm;
  int ok = status == SHELLBD_OK;
  if (!ok)
    verify_error(run, "em-variance", "2", err.message);
  double var = 0, var_se2 = 0, rho = 0;
  for (int c = 0; ok && c < 3; c++) {
    shellbd_series_stats st;
    if (shellbd_stats_series(sq + c * n, n, &st) != SHELLBD_OK) {
      verify_error(run, "em-variance", "2", "statistics of q^2 failed");
      ok = 0;
      break;
    }
    var += st.mean / 3;
    var_se2 += st.se * st.se / 9;
    rho += lag[c] / norm[c] / 3;
  }
  if (ok) {
    double expected = (kT / k_bond) / (1 - k_bond * dt / zeta);
    double se = sqrt(var_se2);
    char method[200];
    snprintf(method, sizeof method, "dimer, bond k = %g rest 0, kT = %g, "
             "zeta = %g, dt = %g: %zu steps", k_bond, kT, zeta, dt, n);
    verify_report(run, &(verify_check) {
      .id = "em-variance", .item = "2", .kind = VERIFY_CORRECTNESS,
      .compare = VERIFY_WITHIN,
      .claim = "Euler-Maruyama stationary variance in a harmonic well",
      .method = method,
      .source = "(kT/k)/(1 - k dt/zeta) for the relative coordinate (drag "
                "zeta/2)",
      .derivation = "4 SE, block-averaging SE", .unit = "a^2",
      .expected = expected, .tolerance = 4 * se, .measured = var, .se = se });
    verify_info(run, "the continuous-time value kT/k = %.6g is %.1f SE "
                "away: the dt correction is resolved", kT / k_bond,
                fabs(var - kT / k_bond) / se);
    double rho_expected = 1 - a;
    double rho_se = sqrt((1 - rho_expected * rho_expected) / (3.0 * n));
    verify_report(run, &(verify_check) {
      .id = "em-lag-one", .item = "2", .kind = VERIFY_CORRECTNESS,
      .compare = VERIFY_WITHIN,
      .claim = "Euler-Maruyama lag-one autocorrelation in a harmonic well",
      .method = method,
      .source = "1 - k dt/(zeta/2) (AR(1) map of the relative coordinate)",
      .derivation = "4 SE, Bartlett SE sqrt((1 - rho^2)/(3n))", .unit = "",
      .expected = rho_expected, .tolerance = 4 * rho_se, .measured = rho,
      .se = rho_se });
  }
  free(sq);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
  return ok;
}

static int free_beads(verify_run *run, size_t windows, double t_window)
{
  const double F = 2.0;
  shellbd_error err = { 0 };
  shellbd_network *net = dimer(0.0, 3.0);
  shellbd_bd *bd = net ? shellbd_bd_alloc(net, "mt19937",
                                          shellbd_seed_derive(1, "em-free"),
                                          0.3, &err)
                       : NULL;
  if (bd == NULL) {
    verify_error(run, "em-drift", "2", err.message[0] ? err.message
                                                      : "out of memory");
    shellbd_network_free(net);
    return 0;
  }
  const shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = kT,
                                .tension = F };
  const size_t steps = (size_t) llround(t_window / dt);
  const double t = steps * dt;
  double drift = 0, msd = 0;
  int status = SHELLBD_OK;
  double start[6];
  for (size_t w = 0; w < windows && status == SHELLBD_OK; w++) {
    for (int k = 0; k < 6; k++)
      start[k] = net->r[k];
    const shellbd_trajectory_params window = {
      .bd = p, .steps = steps, .sample_steps = 1
    };
    status = shellbd_trajectory_run(bd, net, net->r, &window, NULL, NULL,
                                    NULL, &err);
    /* bead 1 (pole_max) drifts by +F t, bead 0 by -F t */
    double d1 = net->r[1] - start[1], d0 = net->r[0] - start[0];
    drift += (d1 - d0) / 2;
    for (int b = 0; b < 2; b++) {
      double mean_x = (b == 1 ? 1 : -1) * F * t / zeta;
      double dx = net->r[b] - start[b] - mean_x,
             dy = net->r[2 + b] - start[2 + b],
             dz = net->r[4 + b] - start[4 + b];
      msd += dx * dx + dy * dy + dz * dz;
    }
  }
  if (status != SHELLBD_OK) {
    verify_error(run, "em-drift", "2", err.message);
    shellbd_bd_free(bd);
    shellbd_network_free(net);
    return 0;
  }
  drift /= windows;
  msd /= 2.0 * windows;
  const double s2 = 2 * kT * t / zeta;
  /* (d1 - d0)/2 has variance s^2 / 2 per window */
  const double drift_se = sqrt(s2 / 2 / windows);
  const double msd_se = sqrt(6.0) * s2 / sqrt(2.0 * windows);
  char method[200];
  snprintf(method, sizeof method, "two free beads, F = %g on the poles, "
           "kT = %g, dt = %g: %zu disjoint windows of t = %g", F, kT, dt,
           windows, t);
  verify_report(run, &(verify_check) {
    .id = "em-drift", .item = "2", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN,
    .claim = "drift under a constant force is F t / zeta",
    .method = method, .source = "exact for Euler-Maruyama",
    .derivation = "4 SE, SE = sqrt(kT t/zeta / m)", .unit = "a",
    .expected = F * t / zeta, .tolerance = 4 * drift_se, .measured = drift,
    .se = drift_se });
  verify_report(run, &(verify_check) {
    .id = "em-msd", .item = "2", .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN,
    .claim = "free-bead mean-square displacement is 6 kT t / zeta",
    .method = method, .source = "exact for Euler-Maruyama",
    .derivation = "4 SE, chi-squared(3) SE sqrt(6) s^2 / sqrt(2m)",
    .unit = "a^2", .expected = 6 * kT * t / zeta, .tolerance = 4 * msd_se,
    .measured = msd, .se = msd_se });
  shellbd_bd_free(bd);
  shellbd_network_free(net);
  return 1;
}

int main(void)
{
  verify_run *run = verify_begin("em_exact");
  if (run == NULL)
    return 1;
  int full = verify_tier_get() == VERIFY_TIER_FULL;
  /* fast: SE of the variance ~0.2%, of rho ~1.5e-4; full: 10x the samples */
  well(run, full ? 20000000 : 2000000);
  free_beads(run, full ? 20000 : 2000, 0.5);
  return verify_end(run);
}
