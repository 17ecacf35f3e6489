/* trajectory.c: one Brownian-dynamics trajectory of a small shell under a
 * constant pole tension, printing the extension as it settles.
 *
 * Eq. 2 of the paper, zeta dr/dt = -grad U + eta(t) with
 * <eta eta> = 2 zeta kT delta(t - t'), integrated by Euler-Maruyama
 * (shellbd/bd.h):
 *   r <- r + (f(r) / zeta) dt + sqrt(2 kT dt / zeta) xi,   xi ~ N(0, 1),
 * where f includes +F x on one pole bead and -F x on the other.  The steps
 * and the samples are shellbd_trajectory_run's (shellbd/trajectory.h); at
 * each sample the extension L = max x - min x over the shell beads
 * (shellbd/observe.h) is printed.
 *
 * Build: cc trajectory.c $(pkg-config --cflags --libs shellbd)
 * Units: a, f0, tau, kT in f0 a. */
#include <stdio.h>
#include <string.h>
#include <shellbd.h>

/* The sample callback: one line per sample at time step * dt (data points
 * at dt). */
static int print_sample(void *data, const shellbd_network *net,
                        const double *r, unsigned long long step,
                        shellbd_error *err)
{
  const double *dt = data;
  shellbd_observables obs;
  int status = shellbd_observe(net, r, &obs);
  if (status != SHELLBD_OK)
    return shellbd_error_set(err, status, "no shell bead to observe");
  printf("%6.2f  %10.4f  %13.4f\n", (double) step * *dt,
         obs.extension, obs.pole_distance);
  return SHELLBD_OK;
}

int main(void)
{
  shellbd_build_params bp;
  shellbd_build_params_default(&bp);
  bp.beads = 60;
  bp.radius = 1.73;       /* sigma = 60 / 1.73^2 = 20 */
  bp.seed = 11;
  bp.tau_build = 10;
  shellbd_bd_params p = {
    .dt = SHELLBD_DT_DEFAULT,   /* 5e-4 tau (Methods) */
    .drag = 1,                  /* the `paper` preset: zeta = 1 */
    .kT = 1e-3,                 /* the paper's usual temperature */
    .tension = 4                /* F on each pole, f0 */
  };
  const unsigned long long steps = 4000, every = 400;
  const unsigned long noise_seed = 5;
  const double skin = 0.3;

  printf("build: N = %zu, R = %g a, seed %lu, tau_build = %g\n", bp.beads,
         bp.radius, bp.seed, bp.tau_build);
  printf("run: F = %g f0, kT = %g f0 a, zeta = %g, dt = %g tau, %llu steps, "
         "noise seed %lu\n", p.tension, p.kT, p.drag, p.dt, steps,
         noise_seed);

  shellbd_error err = { 0 };
  shellbd_network *net = NULL;
  if (shellbd_build_shell(&bp, &net, &err) != SHELLBD_OK
      || shellbd_bd_params_check(&p, &err) != SHELLBD_OK) {
    fprintf(stderr, "trajectory: %s\n", err.message);
    shellbd_network_free(net);
    return 1;
  }
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, noise_seed,
                                    skin, &err);
  if (bd == NULL) {
    fprintf(stderr, "trajectory: %s\n", err.message);
    shellbd_network_free(net);
    return 1;
  }

  /* The positions are integrated in net->r itself: the network owns them.
   * shellbd_trajectory_run takes the steps and calls print_sample at step 0
   * and every `every` steps. */
  const shellbd_trajectory_params tp = {
    .bd = p, .first_step = 0, .steps = steps, .sample_steps = every,
    .sample_first = 1
  };
  printf("  time   extension  pole_distance\n");
  int status = shellbd_trajectory_run(bd, net, net->r, &tp, print_sample,
                                      &p.dt, NULL, &err);
  if (status != SHELLBD_OK)
    fprintf(stderr, "trajectory: %s\n", err.message);
  else
    printf("steps taken: %llu\n", shellbd_bd_steps(bd));

  shellbd_bd_free(bd);
  shellbd_network_free(net);
  return status == SHELLBD_OK ? 0 : 1;
}
