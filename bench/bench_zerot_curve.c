/* bench/bench_zerot_curve.c: the cost of a T = 0 tension-strain curve and
 * of the Hessian k1 at the paper's density, against 100 tau of noiseless
 * Euler on the same shell, in one run (the paper-scale T = 0 goals of docs/performance.md; `make bench`, not
 * a test; docs/performance.md, "Zero temperature at the paper's scale").
 *
 * For each N of --beads (default 1000,4000): the shell of the paper's
 * construction at sigma = N / R^2 = 20, seed --seed (default 3: the
 * issue's `build --beads 1000 --radius 7.0710678118654755 --seed 3`), and
 *   euler   100 tau of Euler steps at kT = 0, F = 10 (2e5 steps of 5e-4);
 *   curve   what `shellbd solve --force 0,1,2,3,4,5,6,8,10,12,15,20,25,30,
 *           40,50,60,80` computes: the F = 0 steady state from the built
 *           shell, continuation through the tensions (sub-steps of 0.1),
 *           and per row lambda_min, lambda_shape and the compliance;
 *   k1      shellbd_zerot_k1 from the built shell (the F = 0 steady state
 *           and the Hessian compliance).
 * Each solver run is done with the CHOLMOD factorisation (the default) and,
 * with --klu, also with KLU alone (the solver before CHOLMOD), the two
 * interleaved; the ratios are CPU ratios within the run.  Prints one CSV
 * row per measurement.  --no-curve leaves the curves out (k1 only).
 * Options: --beads LIST, --seed S, --klu, --no-curve. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "shellbd.h"
#include "shellbd/zerot.h"

static const double tensions[] = { 0, 1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20,
                                   25, 30, 40, 50, 60, 80 };
#define N_TENSIONS (sizeof tensions / sizeof tensions[0])

static double cpu_seconds(void)
{
  return (double) clock() / CLOCKS_PER_SEC;
}

typedef struct {
  double cpu, last_extension, k1;
  long kinsol_rows, cvode_rows;
  int ok;
} result;

/* The curve as cmd_solve computes it. */
static result curve(const shellbd_network *net, int linear)
{
  result out = { 0 };
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  zp.linear = linear;
  shellbd_error err = { 0 };
  double t0 = cpu_seconds();
  shellbd_zerot *z = shellbd_zerot_alloc(net, &zp, &err);
  size_t dim = 3 * net->n_beads;
  double *r = malloc(dim * sizeof *r);
  if (z == NULL || r == NULL) {
    fprintf(stderr, "bench_zerot_curve: %s\n", err.message);
    shellbd_zerot_free(z);
    free(r);
    return out;
  }
  memcpy(r, net->r, dim * sizeof *r);
  int status = SHELLBD_OK;
  for (size_t k = 0; k < N_TENSIONS && status == SHELLBD_OK; k++) {
    shellbd_zerot_stats s;
    status = k == 0 ? shellbd_zerot_steady_state(z, net, r, tensions[0], &s,
                                                 &err)
                    : shellbd_zerot_follow(z, net, r, tensions[k - 1],
                                           tensions[k], &s, &err);
    if (status != SHELLBD_OK)
      break;
    if (s.method == SHELLBD_ZEROT_KINSOL)
      out.kinsol_rows++;
    else
      out.cvode_rows++;
    double lambda = 0, shape = 0, c = 0;
    status = shellbd_zerot_lambda_rigid(z, net, r,
                                        shellbd_hessian_symmetries(tensions[k]),
                                        &lambda, NULL, &err);
    if (status == SHELLBD_OK)
      status = shellbd_zerot_lambda_rigid(z, net, r, SHELLBD_ROTATE_ALL,
                                          &shape, NULL, &err);
    if (status == SHELLBD_OK)
      status = shellbd_zerot_compliance(z, net, r, tensions[k], &c, NULL,
                                        &err);
  }
  out.cpu = cpu_seconds() - t0;
  if (status != SHELLBD_OK)
    fprintf(stderr, "bench_zerot_curve: curve: %s\n", err.message);
  shellbd_observables o;
  shellbd_observe(net, r, &o);
  out.last_extension = o.extension;
  out.ok = status == SHELLBD_OK;
  shellbd_zerot_free(z);
  free(r);
  return out;
}

static result k1_run(const shellbd_network *net, int linear)
{
  result out = { 0 };
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  zp.linear = linear;
  shellbd_error err = { 0 };
  double t0 = cpu_seconds();
  shellbd_zerot *z = shellbd_zerot_alloc(net, &zp, &err);
  int status = z != NULL ? shellbd_zerot_k1(z, net, net->r, &out.k1, NULL,
                                            NULL, &err)
                         : SHELLBD_ENOMEM;
  out.cpu = cpu_seconds() - t0;
  if (status != SHELLBD_OK)
    fprintf(stderr, "bench_zerot_curve: k1: %s\n", err.message);
  out.ok = status == SHELLBD_OK;
  shellbd_zerot_free(z);
  return out;
}

static double euler(const shellbd_network *net, int *ok)
{
  size_t dim = 3 * net->n_beads;
  double *r = malloc(dim * sizeof *r);
  shellbd_error err = { 0 };
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 1, 0.3, &err);
  *ok = 0;
  if (r == NULL || bd == NULL) {
    free(r);
    shellbd_bd_free(bd);
    return NAN;
  }
  memcpy(r, net->r, dim * sizeof *r);
  shellbd_bd_params p = { .dt = SHELLBD_DT_DEFAULT, .drag = 1.0, .kT = 0.0,
                          .tension = 10.0 };
  long steps = (long) llround(100.0 / p.dt);
  int status = SHELLBD_OK;
  double t0 = cpu_seconds();
  for (long k = 0; k < steps && status == SHELLBD_OK; k++)
    status = shellbd_bd_step(bd, net, r, &p, &err);
  double t = cpu_seconds() - t0;
  *ok = status == SHELLBD_OK;
  shellbd_bd_free(bd);
  free(r);
  return t;
}

int main(int argc, char **argv)
{
  const char *beads_list = "1000,4000";
  unsigned long seed = 3;
  int with_klu = 0, with_curve = 1;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--beads") == 0 && i + 1 < argc)
      beads_list = argv[++i];
    else if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc)
      seed = strtoul(argv[++i], NULL, 10);
    else if (strcmp(argv[i], "--klu") == 0)
      with_klu = 1;
    else if (strcmp(argv[i], "--no-curve") == 0)
      with_curve = 0;
    /* other flags (BENCH_FLAGS of other benchmarks) are ignored */
  }
  printf("# bench_zerot_curve: seed %lu, sigma = 20, %zu tensions 0..80; "
         "SUNDIALS %s\n", seed, N_TENSIONS, shellbd_zerot_sundials_version());
  printf("beads,what,solver,cpu_seconds,ratio_to_euler100,detail\n");
  int failed = 0;
  char *list = strdup(beads_list);
  for (char *tok = strtok(list, ","); tok != NULL; tok = strtok(NULL, ",")) {
    shellbd_build_params bp;
    shellbd_build_params_default(&bp);
    bp.beads = (size_t) strtoul(tok, NULL, 10);
    bp.radius = sqrt((double) bp.beads / 20.0);
    bp.seed = seed;
    shellbd_network *net = NULL;
    shellbd_error err = { 0 };
    if (shellbd_build_shell(&bp, &net, &err) != SHELLBD_OK) {
      fprintf(stderr, "bench_zerot_curve: build: %s\n", err.message);
      return 1;
    }
    int ok = 0;
    double t_eu = euler(net, &ok);
    failed |= !ok;
    printf("%zu,euler100,euler,%.4g,1,2e5 steps of 5e-4 at F = 10\n",
           bp.beads, t_eu);
    fflush(stdout);
    for (int pass = 0; pass < (with_klu ? 2 : 1); pass++) {
      int linear = pass == 0 ? SHELLBD_ZEROT_LINEAR_CHOLMOD
                             : SHELLBD_ZEROT_LINEAR_KLU;
      const char *name = pass == 0 ? "cholmod" : "klu";
      result k = k1_run(net, linear);
      failed |= !k.ok;
      printf("%zu,k1,%s,%.4g,%.4g,k1 = %.10g f0/a\n", bp.beads, name, k.cpu,
             k.cpu / t_eu, k.k1);
      fflush(stdout);
      if (!with_curve)
        continue;
      result c = curve(net, linear);
      failed |= !c.ok;
      printf("%zu,curve,%s,%.4g,%.4g,%ld kinsol %ld cvode rows; extension "
             "at 80 = %.12g\n", bp.beads, name, c.cpu, c.cpu / t_eu,
             c.kinsol_rows, c.cvode_rows, c.last_extension);
      fflush(stdout);
    }
    shellbd_network_free(net);
  }
  free(list);
  return failed;
}
