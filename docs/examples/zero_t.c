/* zero_t.c: the zero-temperature answer at one tension.
 *
 * At kT = 0, Eq. 2 is the gradient flow zeta dr/dt = f(r) = -grad U(r),
 * U = bonds + Eq. 1 - F (x_pole_max - x_pole_min); its end points are the
 * force balances f(r) = 0.  shellbd_zerot_steady_state runs the flow with
 * CVODE and polishes the balance with KINSOL Newton (shellbd/zerot.h).  At
 * the balance we print the extension, the smallest Hessian eigenvalue off
 * the rigid motions (> 0: stable) and the local stiffness 1/c, c the
 * compliance d(x_pole_max - x_pole_min)/dF; at F = 0 that stiffness is the
 * k1 of Eq. 3, the small-tension spring constant.
 *
 * Build: cc zero_t.c $(pkg-config --cflags --libs shellbd)
 * Units: a, f0, f0/a, energies f0 a. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <shellbd.h>

static int fail(const char *what, const shellbd_error *err)
{
  fprintf(stderr, "zero_t: %s: %s\n", what, err->message);
  return 1;
}

int main(void)
{
  shellbd_build_params bp;
  shellbd_build_params_default(&bp);
  bp.beads = 100;
  bp.radius = 2.24;
  bp.seed = 3;
  bp.tau_build = 10;
  const double tension = 8;   /* f0 */

  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  printf("build: N = %zu, R = %g a, seed %lu, tau_build = %g\n", bp.beads,
         bp.radius, bp.seed, bp.tau_build);
  printf("solve: F = %g f0, force_tol = %g f0\n", tension, zp.force_tol);

  shellbd_error err = { 0 };
  shellbd_network *net = NULL;
  if (shellbd_build_shell(&bp, &net, &err) != SHELLBD_OK)
    return fail("build", &err);
  shellbd_zerot *z = shellbd_zerot_alloc(net, &zp, &err);
  if (z == NULL) {
    shellbd_network_free(net);
    return fail("zerot_alloc", &err);
  }

  int rc = 1;
  size_t n3 = 3 * net->n_beads;
  double *r = malloc(n3 * sizeof *r);
  if (r == NULL) {
    shellbd_error_set(&err, SHELLBD_ENOMEM, "out of memory");
    fail("positions", &err);
    goto done;
  }
  memcpy(r, net->r, n3 * sizeof *r);

  /* k1 at F = 0, from the built state (r is not modified). */
  double k1;
  if (shellbd_zerot_k1(z, net, r, &k1, NULL, NULL, &err) != SHELLBD_OK) {
    fail("k1", &err);
    goto done;
  }
  printf("k1 (F = 0 linear response) = %.4f f0/a\n", k1);

  shellbd_zerot_stats stats;
  if (shellbd_zerot_steady_state(z, net, r, tension, &stats, &err)
      != SHELLBD_OK) {
    fail("steady state", &err);
    goto done;
  }
  shellbd_observables obs;
  double lambda, c;
  int negative;
  if (shellbd_observe(net, r, &obs) != SHELLBD_OK) {
    shellbd_error_set(&err, SHELLBD_EINVAL, "no shell bead");
    fail("observe", &err);
    goto done;
  }
  if (shellbd_zerot_lambda_min(z, net, r, tension, &lambda, NULL, &err)
          != SHELLBD_OK
      || shellbd_zerot_unstable_modes(z, net, r, tension, &negative, &err)
          != SHELLBD_OK
      || shellbd_zerot_compliance(z, net, r, tension, &c, NULL, &err)
          != SHELLBD_OK) {
    fail("stability", &err);
    goto done;
  }
  printf("balance found by %s, residual below %g f0: %s\n",
         shellbd_zerot_method_name(stats.method), zp.force_tol,
         stats.residual <= zp.force_tol ? "yes" : "no");
  printf("energy U = %.4f f0 a\n", stats.energy);
  printf("extension L = %.4f a, pole distance %.4f a\n", obs.extension,
         obs.pole_distance);
  printf("transverse L_y = %.4f a, L_z = %.4f a\n", obs.transverse_y,
         obs.transverse_z);
  printf("lambda_min = %.4f f0/a, unstable modes %d\n", lambda, negative);
  printf("local stiffness 1/c = %.4f f0/a\n", 1 / c);
  rc = 0;

done:
  free(r);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
  return rc;
}
