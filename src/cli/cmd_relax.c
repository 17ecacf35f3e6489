/* cli/cmd_relax.c: `shellbd relax`, the zero-temperature steady state of
 * one tension (shellbd/zerot.h): the state the paper's zero-temperature
 * stage (tau_2 = 1000 of Euler steps, Eq. 2 without noise) approaches.
 *
 *   --method steady   CVODE gradient flow to --newton-from, KINSOL Newton
 *                     polish, CVODE on when Newton is refused (default);
 *   --method cvode    CVODE alone, to --tol;
 *   --method kinsol   KINSOL alone from the network's state (any
 *                     equilibrium, stable or not: its inertia is printed);
 *   --method minimize the damped-Newton minimiser of U to --tol (zerot.h:
 *                     a local minimum, for floppy networks such as the
 *                     nucleus, where the flow crawls).
 *
 * Writes the state as a network file (atomic) with the run's parameters
 * added to its metadata as relax.<key>, and prints the solver statistics. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "common.h"
#include "shellbd/zerot.h"

int shellbd_cli_relax(int argc, char **argv);

static const char cmd[] = "relax";

enum { METHOD_STEADY, METHOD_CVODE, METHOD_KINSOL, METHOD_MINIMIZE,
       N_METHODS };
static const char *const method_names[] = { "steady", "cvode", "kinsol",
                                            "minimize" };

typedef struct {
  const char *network, *output;
  double tension;
  int method;
  shellbd_zerot_params zp;
} relax_options;

enum { OPT_FORCE = 256, OPT_METHOD, OPT_TOL, OPT_NEWTON_FROM, OPT_RTOL };

static const struct option long_options[] = {
  { "force", required_argument, NULL, OPT_FORCE },
  { "method", required_argument, NULL, OPT_METHOD },
  { "tol", required_argument, NULL, OPT_TOL },
  { "newton-from", required_argument, NULL, OPT_NEWTON_FROM },
  { "rtol", required_argument, NULL, OPT_RTOL },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(const shellbd_zerot_params *d)
{
  printf("usage: shellbd relax shell.net --force F -o relaxed.net [options]\n"
         "\n"
         "The zero-temperature steady state of the shell under tension F "
         "(the\ngradient flow zeta dr/dt = f(r) of Eq. 2 without noise, "
         "solved by CVODE\nand KINSOL).  Lengths in a, forces in f0.\n"
         "\n"
         "  --force F           tension on each pole, f0 (required)\n"
         "  --method M          steady (CVODE, then KINSOL polish; default) |"
         "\n"
         "                      cvode | kinsol | minimize (damped Newton on "
         "the\n"
         "                      energy: floppy networks, the nucleus)\n"
         "  --tol F             largest force at the solution, f0 (default "
         "%g)\n"
         "  --newton-from F     steady: hand over to Newton below this force"
         "\n"
         "                      (default %g)\n"
         "  --rtol R            CVODE relative tolerance (default %g)\n"
         "  -o, --output FILE   network file to write (required)\n"
         "  -h, --help          this help\n",
         d->force_tol, d->newton_from, d->rtol);
}

static int parse_option(int c, const char *arg, void *context)
{
  relax_options *o = context;
  switch (c) {
  case OPT_FORCE:
    return cli_finite_double(cmd, "--force", arg, &o->tension);
  case OPT_METHOD:
    for (int m = 0; m < N_METHODS; m++)
      if (strcmp(arg, method_names[m]) == 0) {
        o->method = m;
        return CLI_EXIT_OK;
      }
    return cli_usage_error(cmd, "--method: '%s': expected steady, cvode, "
                           "kinsol or minimize", arg);
  case OPT_TOL:
    return cli_positive_double(cmd, "--tol", arg, &o->zp.force_tol);
  case OPT_NEWTON_FROM:
    return cli_positive_double(cmd, "--newton-from", arg,
                               &o->zp.newton_from);
  case OPT_RTOL: return cli_positive_double(cmd, "--rtol", arg, &o->zp.rtol);
  case 'o': o->output = arg; return CLI_EXIT_OK;
  default: return CLI_EXIT_USAGE;
  }
}

static int parse_options(int argc, char **argv, relax_options *o)
{
  memset(o, 0, sizeof *o);
  o->tension = NAN;
  o->method = METHOD_STEADY;
  shellbd_zerot_params_default(&o->zp);
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options, NULL,
                             parse_option, o);
  if (rc == CLI_EXIT_HELP)
    print_help(&o->zp);   /* its defaults are the options read so far */
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the network file (see 'shellbd "
                           "relax --help')");
  o->network = argv[optind];
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (isnan(o->tension))
    return cli_missing(cmd, "--force");
  if (o->output == NULL)
    return cli_missing(cmd, "-o");
  if (o->zp.rtol >= 1)
    return cli_usage_error(cmd, "--rtol: must be < 1, got %g", o->zp.rtol);
  return cli_check_output(cmd, "-o", o->output);
}

static int describe(const relax_options *o, const char *command,
                    const shellbd_zerot_stats *s, shellbd_meta *m)
{
  int st = cli_meta_provenance(m, command);
  if (!st) st = shellbd_meta_set_double(m, "tension", o->tension);
  if (!st) st = shellbd_meta_set(m, "method", method_names[o->method]);
  if (!st) st = shellbd_meta_set(m, "solved_by",
                                 shellbd_zerot_method_name(s->method));
  if (!st) st = shellbd_meta_set_double(m, "force_tol", o->zp.force_tol);
  if (!st) st = shellbd_meta_set_double(m, "residual", s->residual);
  if (!st) st = shellbd_meta_set_double(m, "energy", s->energy);
  if (!st) st = shellbd_meta_set(m, "sundials",
                                 shellbd_zerot_sundials_version());
  return st;
}

static int solve(const relax_options *o, shellbd_network *net,
                 const char *command)
{
  shellbd_error err = { 0 };
  shellbd_zerot_params zp = o->zp;
  if (o->method == METHOD_MINIMIZE)
    zp.descent = SHELLBD_ZEROT_DESCENT_MINIMIZE;
  shellbd_zerot *z = shellbd_zerot_alloc(net, &zp, &err);
  if (z == NULL)
    return cli_library_error(cmd, err.status, &err);
  clock_t started = clock();
  shellbd_zerot_stats s;
  int status;
  switch (o->method) {
  case METHOD_CVODE:
  case METHOD_MINIMIZE:
    status = shellbd_zerot_relax(z, net, net->r, o->tension, &s, &err);
    break;
  case METHOD_KINSOL:
    status = shellbd_zerot_newton(z, net, net->r, o->tension, &s, &err);
    if (status == SHELLBD_OK)
      status = shellbd_zerot_unstable_modes(z, net, net->r, o->tension,
                                            &s.unstable, &err);
    break;
  default:
    status = shellbd_zerot_steady_state(z, net, net->r, o->tension, &s, &err);
  }
  double cpu = (double) (clock() - started) / CLOCKS_PER_SEC;
  shellbd_zerot_free(z);
  if (status != SHELLBD_OK)
    return cli_runtime_error(cmd, "%s", err.message);
  shellbd_meta *m = shellbd_meta_alloc();
  int rc = CLI_EXIT_OK;
  if (m == NULL || describe(o, command, &s, m) != SHELLBD_OK) {
    shellbd_meta_free(m);
    return cli_runtime_error(cmd, "out of memory");
  }
  for (size_t k = 0; k < shellbd_meta_count(m) && rc == CLI_EXIT_OK; k++) {
    char key[128];
    snprintf(key, sizeof key, "relax.%s", shellbd_meta_key(m, k));
    if (shellbd_meta_set(net->meta, key, shellbd_meta_value(m, k)))
      rc = cli_runtime_error(cmd, "out of memory");
  }
  shellbd_meta_free(m);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (shellbd_network_save(o->output, net, &err) != SHELLBD_OK)
    return cli_runtime_error(cmd, "-o: %s", err.message);
  shellbd_observables obs;
  shellbd_observe(net, net->r, &obs);
  printf("method: %s\nresidual: %.3g\nenergy: %.17g\nextension: %.17g\n"
         "pole_distance: %.17g\nunstable_modes: %d\n",
         shellbd_zerot_method_name(s.method), s.residual, s.energy,
         obs.extension, obs.pole_distance, s.unstable);
  printf("cvode_time: %.6g\ncvode_steps: %ld\ncvode_rhs_evals: %ld\n"
         "cvode_jac_evals: %ld\ncvode_lin_setups: %ld\n"
         "cvode_nonlin_iters: %ld\ncvode_nonlin_fails: %ld\n"
         "cvode_err_test_fails: %ld\n",
         s.time, s.cv_steps, s.cv_rhs_evals, s.cv_jac_evals, s.cv_lin_setups,
         s.cv_nonlin_iters, s.cv_nonlin_fails, s.cv_err_fails);
  printf("kinsol_solves: %ld\nkinsol_iters: %ld\nkinsol_jac_evals: %ld\n"
         "kinsol_backtracks: %ld\nnewton_rejected: %ld\n",
         s.kin_solves, s.kin_iters, s.kin_jac_evals, s.kin_backtracks,
         s.newton_rejected);
  if (o->method == METHOD_MINIMIZE)
    printf("minimize_steps: %ld\nminimize_factorisations: %ld\n",
           s.min_steps, s.min_factorisations);
  printf("cpu_seconds: %.3g\n", cpu);
  return CLI_EXIT_OK;
}

int shellbd_cli_relax(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  relax_options o;
  shellbd_network *net = NULL;
  int rc = parse_options(argc, argv, &o);
  if (rc == CLI_EXIT_OK) {
    shellbd_error err = { 0 };
    int status = shellbd_network_read(o.network, &net, &err);
    if (status != SHELLBD_OK)
      rc = status == SHELLBD_ENOMEM ? cli_runtime_error(cmd, "%s", err.message)
                                    : cli_usage_error(cmd, "%s", err.message);
  }
  if (rc == CLI_EXIT_OK)
    rc = solve(&o, net, command);
  shellbd_network_free(net);
  free(command);
  return rc < 0 ? CLI_EXIT_OK : rc;
}
