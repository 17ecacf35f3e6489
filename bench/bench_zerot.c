/* bench/bench_zerot.c: the zero-temperature steady state three ways, in one
 * run (the solver's benchmark, docs/zerot.md; `make bench`, not a test).
 *
 * Shell: N = 1000 beads, R = sqrt(N / 20) = sqrt(50), the paper's
 * construction (shellbd_build_params_default), seed 1, at tension F = 10,
 * all from the built state:
 *   kinsol  shellbd_zerot_steady_state: the CVODE flow until the largest
 *           force is below newton_from, then KINSOL Newton to 1e-9 f0;
 *   cvode   shellbd_zerot_relax: CVODE alone to 1e-9 f0;
 *   euler   the paper's zero-temperature stage: tau_2 = 1000 of Euler steps
 *           (2,000,000 steps of dt = 5e-4, drag 1, kT = 0, shellbd_bd_step).
 * Prints CPU seconds, the ratio to Euler's time, the extension reached and
 * the residual (max bead force) of each, and the difference of each
 * extension from KINSOL's.  Euler's tau_2 end is not a steady state yet
 * (its slowest modes, the rotation of the pole axis among them, relax at
 * rates ~ F (x_max - x_min) / sum r_perp^2 ~ 5e-3 / tau): the last line
 * finishes it with steady_state, which says whether Euler was heading for
 * the same minimum.
 *
 * Options: --beads N, --force F, --steps S (Euler steps, default 2000000),
 * --seed S. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "shellbd.h"
#include "shellbd/zerot.h"

static double cpu_seconds(void)
{
  return (double) clock() / CLOCKS_PER_SEC;
}

static double max_force(const shellbd_network *net, const double *r, double F)
{
  double *f = malloc(3 * net->n_beads * sizeof *f);
  if (f == NULL)
    return NAN;
  shellbd_forces_compute(net, r, F, NULL, f, NULL);
  double m = shellbd_forces_max_norm(net->n_beads, f);
  free(f);
  return m;
}

static int option(int argc, char **argv, const char *name, double *value)
{
  for (int i = 1; i + 1 < argc; i++)
    if (strcmp(argv[i], name) == 0) {
      char *end = NULL;
      double v = strtod(argv[i + 1], &end);
      if (end == argv[i + 1] || *end != '\0' || !isfinite(v)) {
        fprintf(stderr, "bench_zerot: %s: not a number\n", name);
        exit(2);
      }
      *value = v;
      return 1;
    }
  return 0;
}

int main(int argc, char **argv)
{
  double beads = 1000, tension = 10, steps = 2000000, seed = 1;
  option(argc, argv, "--beads", &beads);
  option(argc, argv, "--force", &tension);
  option(argc, argv, "--steps", &steps);
  option(argc, argv, "--seed", &seed);
  shellbd_build_params bp;
  shellbd_build_params_default(&bp);
  bp.beads = (size_t) beads;
  bp.radius = sqrt(beads / 20.0);
  bp.seed = (unsigned long) seed;
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  double t0 = cpu_seconds();
  if (shellbd_build_shell(&bp, &net, &err) != SHELLBD_OK) {
    fprintf(stderr, "bench_zerot: build: %s\n", err.message);
    return 1;
  }
  printf("# bench_zerot: N = %zu, R = %.6g, seed %lu, F = %g; build %.2f s "
         "CPU; SUNDIALS %s\n", bp.beads, bp.radius, bp.seed, tension,
         cpu_seconds() - t0, shellbd_zerot_sundials_version());
  size_t dim = 3 * net->n_beads;
  double *r_kin = malloc(dim * sizeof *r_kin);
  double *r_cv = malloc(dim * sizeof *r_cv);
  double *r_eu = malloc(dim * sizeof *r_eu);
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  shellbd_zerot *z = shellbd_zerot_alloc(net, &zp, &err);
  if (z == NULL || r_kin == NULL || r_cv == NULL || r_eu == NULL) {
    fprintf(stderr, "bench_zerot: %s\n", err.message);
    return 1;
  }

  shellbd_zerot_stats sk, sc;
  memcpy(r_kin, net->r, dim * sizeof *r_kin);
  t0 = cpu_seconds();
  int st_k = shellbd_zerot_steady_state(z, net, r_kin, tension, &sk, &err);
  double t_kin = cpu_seconds() - t0;
  if (st_k != SHELLBD_OK)
    fprintf(stderr, "bench_zerot: kinsol: %s\n", err.message);

  memcpy(r_cv, net->r, dim * sizeof *r_cv);
  t0 = cpu_seconds();
  int st_c = shellbd_zerot_relax(z, net, r_cv, tension, &sc, &err);
  double t_cv = cpu_seconds() - t0;
  if (st_c != SHELLBD_OK)
    fprintf(stderr, "bench_zerot: cvode: %s\n", err.message);

  memcpy(r_eu, net->r, dim * sizeof *r_eu);
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 1, 0.3, &err);
  shellbd_bd_params p = { .dt = SHELLBD_DT_DEFAULT, .drag = 1.0, .kT = 0.0,
                          .tension = tension };
  unsigned long long n_steps = (unsigned long long) steps;
  int st_e = bd != NULL ? SHELLBD_OK : SHELLBD_ENOMEM;
  t0 = cpu_seconds();
  for (unsigned long long k = 0; k < n_steps && st_e == SHELLBD_OK; k++)
    st_e = shellbd_bd_step(bd, net, r_eu, &p, &err);
  double t_eu = cpu_seconds() - t0;
  if (st_e != SHELLBD_OK)
    fprintf(stderr, "bench_zerot: euler: %s\n", err.message);

  shellbd_observables ok, oc, oe;
  shellbd_observe(net, r_kin, &ok);
  shellbd_observe(net, r_cv, &oc);
  shellbd_observe(net, r_eu, &oe);
  printf("method,cpu_seconds,euler_time_ratio,extension,extension_minus_kinsol,"
         "residual,detail\n");
  printf("kinsol,%.4g,%.4g,%.12g,0,%.3g,cvode %ld steps %ld setups then "
         "newton %ld iterations (%s)\n",
         t_kin, t_eu / t_kin, ok.extension, max_force(net, r_kin, tension),
         sk.cv_steps, sk.cv_lin_setups, sk.kin_iters,
         st_k == SHELLBD_OK ? shellbd_zerot_method_name(sk.method) : "failed");
  printf("cvode,%.4g,%.4g,%.12g,%.3g,%.3g,%ld steps %ld Jacobians %ld "
         "setups %ld nonlinear iterations t = %.4g (%s)\n",
         t_cv, t_eu / t_cv, oc.extension, oc.extension - ok.extension,
         max_force(net, r_cv, tension), sc.cv_steps, sc.cv_jac_evals,
         sc.cv_lin_setups, sc.cv_nonlin_iters, sc.time,
         st_c == SHELLBD_OK ? "converged" : "failed");
  printf("euler,%.4g,1,%.12g,%.3g,%.3g,%llu steps of %g (tau = %g)%s\n", t_eu,
         oe.extension, oe.extension - ok.extension,
         max_force(net, r_eu, tension), n_steps, p.dt,
         (double) n_steps * p.dt, st_e == SHELLBD_OK ? "" : " (failed)");
  /* Where Euler was heading: its end finished by the flow and Newton. */
  shellbd_zerot_stats se;
  t0 = cpu_seconds();
  int st_f = shellbd_zerot_steady_state(z, net, r_eu, tension, &se, &err);
  double t_f = cpu_seconds() - t0;
  shellbd_observe(net, r_eu, &oe);
  printf("euler+steady,%.4g,,%.12g,%.3g,%.3g,Euler's end finished by "
         "steady_state (%s)\n", t_f, oe.extension, oe.extension - ok.extension,
         max_force(net, r_eu, tension),
         st_f == SHELLBD_OK ? shellbd_zerot_method_name(se.method) : "failed");
  shellbd_bd_free(bd);
  shellbd_zerot_free(z);
  free(r_kin);
  free(r_cv);
  free(r_eu);
  shellbd_network_free(net);
  return st_k == SHELLBD_OK && st_c == SHELLBD_OK && st_e == SHELLBD_OK ? 0
                                                                        : 1;
}
