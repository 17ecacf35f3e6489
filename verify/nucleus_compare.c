/* verify/nucleus_compare.c: the small-tension stiffness of the filled shell
 * (the nucleus model, Fig. 4 B) against the empty shell of the same
 * construction, at zero temperature.
 *
 * Both networks come from one seed and one set of shell parameters: the
 * nucleus from shellbd_build_nucleus, the empty shell from
 * shellbd_build_shell with the nucleus's shell parameters (the same
 * placement draws; tests/check_polymer.c shows that a nucleus without
 * polymer is that shell bit for bit).  Each is brought to its force balance
 * by the kT = 0 gradient flow of Eq. 2,
 *     zeta dr/dt = -grad U(r),   zeta = 1,
 * integrated by shellbd_bd_step (Euler, dt = 5e-4) at F = 0, then at each
 * tension of an increasing list, continuing from the previous state (a
 * quasi-static ramp).  A state counts as balanced when the extension L =
 * max x - min x over shell beads changes by less than `tol` over a window
 * of `window` time units (then |dL/dt| < tol / window); the largest force
 * on any bead is printed beside it.  The stiffness of each interval is
 *     k = (F_b - F_a) / (L_b - L_a)   (f0/a),
 * and k[nN/um] = k[f0/a] * 5.9 pN / 0.7 um (Methods: a = 0.7 um,
 * f0 = 5.9 pN).
 *
 * Build (from a configured and built tree):
 *   ./libtool --mode=link cc -std=c11 -O2 -I src -I . \
 *      verify/nucleus_compare.c libshellbd.la -lm -o nucleus_compare
 * Run:
 *   ./nucleus_compare [preset [seed [tensions [window [tol [t_max]]]]]]
 * tensions: a comma-separated increasing list starting at 0; defaults:
 * paper 1 0,1,2,4,7,10,20,30,40,50 10 1e-4 600. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd.h"

#define MAX_TENSIONS 32
static double tensions[MAX_TENSIONS];
static int n_tensions;

/* "0,1,2.5" -> tensions; refuses anything else. */
static int parse_tensions(const char *text)
{
  char buffer[512];
  if (strlen(text) >= sizeof buffer)
    return SHELLBD_EINVAL;
  strcpy(buffer, text);
  n_tensions = 0;
  for (char *item = strtok(buffer, ","); item != NULL;
       item = strtok(NULL, ",")) {
    if (n_tensions == MAX_TENSIONS
        || shellbd_parse_double(item, &tensions[n_tensions]) != SHELLBD_OK
        || (n_tensions > 0 && !(tensions[n_tensions]
                                > tensions[n_tensions - 1])))
      return SHELLBD_EINVAL;
    n_tensions++;
  }
  return n_tensions >= 2 && tensions[0] == 0 ? SHELLBD_OK : SHELLBD_EINVAL;
}

/* Methods: a = 0.7 um, f0 = 5.9 pN, so 1 f0/a = 5.9 / 0.7 pN/um. */
#define NN_PER_UM_PER_F0_PER_A (5.9e-3 / 0.7)

typedef struct {
  double window, tol, t_max, dt;
} flow_params;

static int check(int status, const shellbd_error *err, const char *what)
{
  if (status != SHELLBD_OK) {
    fprintf(stderr, "nucleus_compare: %s: %s\n", what,
            err->message[0] ? err->message : shellbd_strerror(status));
    exit(EXIT_FAILURE);
  }
  return status;
}

/* Runs the gradient flow at tension F from r until L is steady; returns L,
 * the time used in *t and the largest bead force in *fmax. */
static double balance(const shellbd_network *net, double *r, double F,
                      const flow_params *fp, double *t, double *fmax)
{
  shellbd_error err = { 0 };
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 1, 0.3, &err);
  if (bd == NULL)
    check(SHELLBD_ENOMEM, &err, "BD workspace");
  shellbd_bd_params p = { fp->dt, 1.0, 0.0, F };
  check(shellbd_bd_params_check(&p, &err), &err, "BD parameters");
  unsigned long chunk = (unsigned long) llround(fp->window / fp->dt);
  shellbd_observables obs;
  check(shellbd_observe(net, r, &obs), &err, "observe");
  double L = obs.extension;
  *t = 0;
  for (;;) {
    for (unsigned long s = 0; s < chunk; s++)
      check(shellbd_bd_step(bd, net, r, &p, &err), &err, "BD step");
    *t += fp->window;
    check(shellbd_observe(net, r, &obs), &err, "observe");
    double change = fabs(obs.extension - L);
    L = obs.extension;
    if (change < fp->tol || *t >= fp->t_max)
      break;
  }
  double *f = malloc(3 * net->n_beads * sizeof *f);
  if (f == NULL)
    check(SHELLBD_ENOMEM, &err, "forces");
  check(shellbd_forces_compute(net, r, F, NULL, f, NULL), &err, "forces");
  *fmax = shellbd_forces_max_norm(net->n_beads, f);
  free(f);
  shellbd_bd_free(bd);
  return L;
}

static void curve(const char *name, const shellbd_network *net,
                  const flow_params *fp, double *L)
{
  size_t n = net->n_beads;
  double *r = malloc(3 * n * sizeof *r);
  if (r == NULL) {
    fprintf(stderr, "nucleus_compare: out of memory\n");
    exit(EXIT_FAILURE);
  }
  memcpy(r, net->r, 3 * n * sizeof *r);
  for (int k = 0; k < n_tensions; k++) {
    double t, fmax;
    L[k] = balance(net, r, tensions[k], fp, &t, &fmax);
    printf("%-7s F = %5.1f  L = %.6f  (t = %5.0f, max|f| = %.2e)\n", name,
           tensions[k], L[k], t, fmax);
    fflush(stdout);
  }
  free(r);
}

int main(int argc, char **argv)
{
  int preset = argc > 1 ? shellbd_preset_from_name(argv[1])
                        : SHELLBD_PRESET_PAPER;
  if (preset < 0) {
    fprintf(stderr, "nucleus_compare: unknown preset %s\n", argv[1]);
    return EXIT_FAILURE;
  }
  shellbd_polymer_params p;
  shellbd_nucleus_params_default(&p, preset);
  if (argc > 2)
    p.shell.seed = strtoul(argv[2], NULL, 10);
  if (parse_tensions(argc > 3 ? argv[3] : "0,1,2,4,7,10,20,30,40,50")
      != SHELLBD_OK) {
    fprintf(stderr, "nucleus_compare: tensions: expected an increasing "
            "list 0,F1,F2,... of at most %d values\n", MAX_TENSIONS);
    return EXIT_FAILURE;
  }
  flow_params fp = { 10, 1e-4, 600, p.shell.dt };
  if (argc > 4)
    fp.window = atof(argv[4]);
  if (argc > 5)
    fp.tol = atof(argv[5]);
  if (argc > 6)
    fp.t_max = atof(argv[6]);
  printf("preset %s, seed %lu: N = %zu, R = %.6g, z = %d..%d, N_p = %zu, "
         "N_c = %zu, N_s = %zu\n", shellbd_preset_name(preset), p.shell.seed,
         p.shell.beads, p.shell.radius, p.shell.z, p.shell.z_max, p.beads,
         p.crosslinks, p.tethers);
  printf("gradient flow: zeta = 1, kT = 0, dt = %g; steady when |dL| < %g "
         "over %g tau (at most %g tau per tension)\n", fp.dt, fp.tol,
         fp.window, fp.t_max);

  shellbd_error err = { 0 };
  shellbd_network *filled = NULL, *empty = NULL;
  check(shellbd_build_nucleus(&p, &filled, &err), &err, "nucleus");
  check(shellbd_build_shell(&p.shell, &empty, &err), &err, "shell");
  shellbd_polymer_summary s;
  shellbd_polymer_summarize(filled, filled->r, &s);
  printf("nucleus: %zu polymer beads, %zu chain bonds, %zu cross-links, "
         "%zu tethers, R_g = %.4f, shell mean radius %.4f\n",
         s.polymer_beads, s.chain_bonds, s.crosslinks, s.tethers,
         s.radius_of_gyration, s.shell_radius);

  double Lf[MAX_TENSIONS], Le[MAX_TENSIONS];
  curve("empty", empty, &fp, Le);
  curve("filled", filled, &fp, Lf);

  printf("\n interval      k empty   k filled  (f0/a)   k empty   k filled "
         "(nN/um)  filled/empty\n");
  for (int k = 1; k < n_tensions; k++) {
    double dF = tensions[k] - tensions[k - 1];
    double ke = dF / (Le[k] - Le[k - 1]), kf = dF / (Lf[k] - Lf[k - 1]);
    printf(" %4.0f..%-4.0f  %9.3f  %9.3f           %8.4f  %8.4f         "
           "%6.2f\n", tensions[k - 1], tensions[k], ke, kf,
           ke * NN_PER_UM_PER_F0_PER_A, kf * NN_PER_UM_PER_F0_PER_A, kf / ke);
  }
  int last = n_tensions - 1;
  double dF = tensions[last] - tensions[0];
  double ke = dF / (Le[last] - Le[0]), kf = dF / (Lf[last] - Lf[0]);
  printf(" %4.0f..%-4.0f  %9.3f  %9.3f           %8.4f  %8.4f         "
         "%6.2f\n", tensions[0], tensions[last], ke, kf,
         ke * NN_PER_UM_PER_F0_PER_A, kf * NN_PER_UM_PER_F0_PER_A, kf / ke);
  printf("strain L/L(0) - 1:\n");
  for (int k = 1; k < n_tensions; k++)
    printf("  F = %5.1f  empty %.4f  filled %.4f\n", tensions[k],
           Le[k] / Le[0] - 1, Lf[k] / Lf[0] - 1);
  shellbd_network_free(filled);
  shellbd_network_free(empty);
  return EXIT_SUCCESS;
}
