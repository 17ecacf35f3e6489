/* heun.c: a second integrator for Eq. 2, written against the step-type
 * seam of shellbd/integrator.h, outside the library: the stochastic Heun
 * (predictor-corrector) scheme, and a run that shows its smaller bias.
 *
 * The scheme (Kloeden & Platen, Numerical Solution of Stochastic
 * Differential Equations, Springer 1992, sec. 15.1; Greiner, Strittmatter
 * & Honerkamp, J. Stat. Phys. 51, 95 (1988)), one step of dt with the
 * step's Gaussians xi used twice:
 *   predictor  r~ = r + f(r) dt / zeta + sqrt(2 kT dt / zeta) xi
 *   corrector  r' = r + (f(r) + f(r~)) dt / (2 zeta)
 *                     + sqrt(2 kT dt / zeta) xi.
 * With additive noise, as in Eq. 2 (the noise does not depend on r), it is
 * of weak order 2: the bias of a stationary average is O(dt^2), against
 * Euler-Maruyama's O(dt).  Two force evaluations a step; the library
 * computes both (at r and at r~) and this file only moves the beads.
 * verify/weak_order.c measures its order (linked with this file, built
 * with SHELLBD_EXAMPLE_NO_MAIN).
 *
 * The run: the dimer of verify/weak_order.c (two beads, a harmonic bond of
 * k = 100 f0/a and rest length l = 0.01 a, kT = 0.01 f0 a, zeta = 1), its
 * mean extension <|q|> at dt = 2e-3 tau (2 k dt / zeta = 0.4) by both
 * schemes from the same noise, against the exact Boltzmann mean
 * 0.021257 a (verify/weak_order.c's quadrature).
 *
 * Build: cc heun.c $(pkg-config --cflags --libs shellbd) -lm
 * Units: a, f0, tau, kT in f0 a. */
#include <math.h>
#include <stdio.h>
#include <shellbd.h>

/* Stage 0 is the predictor (it is Euler-Maruyama), stage 1 the corrector;
 * force[0] = f(r), force[1] = f(r~) (integrator.h). */
static void heun_stage(unsigned k, size_t n3, const double *start,
                       const double *const *force, const double *xi,
                       double mobility_dt, double noise, double *r)
{
  const double *f0 = force[0];
  if (k == 0) {
    for (size_t j = 0; j < n3; j++)
      r[j] = start[j] + f0[j] * mobility_dt
             + (xi != NULL ? noise * xi[j] : 0.0);
    return;
  }
  const double *f1 = force[1];
  for (size_t j = 0; j < n3; j++)
    r[j] = start[j] + 0.5 * (f0[j] + f1[j]) * mobility_dt
           + (xi != NULL ? noise * xi[j] : 0.0);
}

const shellbd_integrator_type example_heun = {
  .name = "heun",
  .reference = "Kloeden & Platen (1992) sec. 15.1: weak order 2 for "
               "additive noise",
  .stages = 2,
  .stage = heun_stage,
};

#ifndef SHELLBD_EXAMPLE_NO_MAIN
/* The sample callback: adds |q| to *data. */
static int add_length(void *data, const shellbd_network *net,
                      const double *r, unsigned long long step,
                      shellbd_error *err)
{
  (void) net;
  (void) step;
  (void) err;
  double *sum = data;
  double dx = r[1] - r[0], dy = r[3] - r[2], dz = r[5] - r[4];
  *sum += sqrt(dx * dx + dy * dy + dz * dz);
  return SHELLBD_OK;
}

/* <|q|> of the dimer by `type` over 2000 tau (after 10 tau of burn-in),
 * in *mean; SHELLBD_OK or the failing call's status with err set. */
static int dimer_mean(const shellbd_integrator_type *type, double dt,
                      double *mean, shellbd_error *err)
{
  const double k_bond = 100, rest = 0.01;
  shellbd_network *net = shellbd_network_alloc(2);
  if (net == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  net->species_table[0].k_exc = 0.0;   /* the bond only */
  net->mixing = SHELLBD_MIXING_PAPER;
  net->r[1] = rest;
  net->pole_min = 0;
  net->pole_max = 1;
  int status = shellbd_network_add_bond(net, 0, 1, rest, k_bond,
                                        SHELLBD_BOND_HARMONIC,
                                        SHELLBD_ORIGIN_SHELL);
  if (status != SHELLBD_OK)
    shellbd_error_set(err, status, "the dimer's bond");
  shellbd_bd *bd = NULL;
  if (status == SHELLBD_OK) {
    /* the same generator and seed for both schemes: the same xi */
    bd = shellbd_bd_alloc_with(net, type, SHELLBD_RNG_DEFAULT, 7, 0.3, err);
    if (bd == NULL)
      status = err->status;
  }
  const shellbd_bd_params p = { .dt = dt, .drag = 1, .kT = 0.01,
                                .tension = 0 };
  const unsigned long long burn = (unsigned long long) llround(10 / dt),
                           steps = (unsigned long long) llround(2000 / dt);
  double sum = 0;
  if (status == SHELLBD_OK)
    status = shellbd_trajectory_run(bd, net, net->r, &(shellbd_trajectory_params) {
      .bd = p, .first_step = 0, .steps = burn, .sample_steps = 1,
      .sample_first = 0 }, NULL, NULL, NULL, err);
  if (status == SHELLBD_OK)
    status = shellbd_trajectory_run(bd, net, net->r, &(shellbd_trajectory_params) {
      .bd = p, .first_step = burn, .steps = steps, .sample_steps = 1,
      .sample_first = 0 }, add_length, &sum, NULL, err);
  *mean = sum / (double) steps;
  shellbd_bd_free(bd);
  shellbd_network_free(net);
  return status;
}

int main(void)
{
  const double dt = 2e-3, exact = 0.021257;
  printf("dimer: k = 100 f0/a, l = 0.01 a, kT = 0.01 f0 a, zeta = 1, "
         "dt = %g tau, 2000 tau\n", dt);
  printf("exact <|q|> = %.5f a (Boltzmann law)\n", exact);
  const shellbd_integrator_type *types[2] = {
    shellbd_integrator_euler_maruyama, &example_heun
  };
  for (int i = 0; i < 2; i++) {
    shellbd_error err = { 0 };
    double mean = NAN;
    if (dimer_mean(types[i], dt, &mean, &err) != SHELLBD_OK) {
      fprintf(stderr, "heun: %s\n", err.message);
      return 1;
    }
    printf("%-15s <|q|> = %.5f a, bias %+.1f %%\n", types[i]->name, mean,
           100 * (mean - exact) / exact);
  }
  return 0;
}
#endif
