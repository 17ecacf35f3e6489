/* cli/cmd_scaling.c: `shellbd scaling fits.csv`, the scaling laws of the
 * spring constants and crossover lengths with the shell radius (Fig. 1
 * B-D; Eqs. 6-7):
 *   l1, l2 ~ R,   k1 / (sigma sqrt(k_bond)) ~ R^-1,   k2 / k_bond ~ R^-0.25,
 * sigma = N/R^2, each by a weighted linear fit of ln y on ln R
 * (gsl_fit_wlinear, weights 1/(se_y/y)^2, covariance scaled by chi2/dof),
 * with the exponent's t-based interval (gsl_cdf_tdist_Pinv, n - 2 dof) and
 * whether the paper's exponent lies inside it. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "common.h"

static const char cmd[] = "scaling";

static const double default_confidence = 0.95;

typedef struct {
  const char *input, *output, *direction;
  double confidence;
  int physical;
  double a, temperature, kT_sim;
} scaling_options;

enum { OPT_CONFIDENCE = 256, OPT_DIRECTION, OPT_UNITS, OPT_A,
       OPT_TEMPERATURE, OPT_KT_SIM };

static const struct option long_options[] = {
  { "confidence", required_argument, NULL, OPT_CONFIDENCE },
  { "direction", required_argument, NULL, OPT_DIRECTION },
  { "units", required_argument, NULL, OPT_UNITS },
  { "a", required_argument, NULL, OPT_A },
  { "temperature", required_argument, NULL, OPT_TEMPERATURE },
  { "kT-sim", required_argument, NULL, OPT_KT_SIM },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static const char columns[] =
    "quantity,points,exponent,exponent_se,ci_low,ci_high,confidence,"
    "paper_exponent,paper_inside,prefactor,log_prefactor,log_prefactor_se,"
    "covariance,chi2,chi2_dof";

static void print_help(void)
{
  printf("usage: shellbd scaling fits.csv [-o scaling.csv] [options]\n"
         "\n"
         "Power laws y = A R^alpha of the fits of 'shellbd fit' (Fig. 1 "
         "B-D): l1 and\nl2 (paper: alpha = 1), k1/(sigma sqrt(kbond)) (Eq. 6:"
         " -1) and k2/kbond\n(Eq. 7: -0.25), sigma = N/R^2, by weighted "
         "least squares of ln y on ln R\nwith the covariance scaled by "
         "chi2/dof and a t interval for alpha.\n"
         "\n"
         "  --confidence C        of the interval (default %g)\n"
         "  --direction D         up | down | all rows of fits.csv (default "
         "up)\n"
         "  --units sim|physical  prefactors also in um, nN/um (default "
         "sim)\n"
         "  --a L, --temperature T, --kT-sim K\n"
         "                        the mapping (defaults 0.7um, 300K, 1e-3)\n"
         "  -o, --output FILE     write one row per law: %s\n"
         "  -h, --help            this help\n", default_confidence, columns);
}

static int parse_quantity(const char *opt, const char *text, int quantity,
                          double *out)
{
  shellbd_error err = { 0 };
  if (shellbd_units_parse(text, quantity, out, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s: %s", opt, err.message);
  return CLI_EXIT_OK;
}

static int parse_option(int c, const char *arg, void *context)
{
  scaling_options *o = context;
  int rc = CLI_EXIT_OK;
  switch (c) {
  case OPT_CONFIDENCE:
    rc = cli_positive_double(cmd, "--confidence", arg, &o->confidence);
    if (rc == CLI_EXIT_OK && !(o->confidence < 1.0))
      rc = cli_usage_error(cmd, "--confidence: expected a number in (0, 1),"
                           " got '%s'", arg);
    break;
  case OPT_DIRECTION:
    if (strcmp(arg, "up") == 0 || strcmp(arg, "down") == 0)
      o->direction = arg;
    else if (strcmp(arg, "all") == 0)
      o->direction = NULL;
    else
      rc = cli_usage_error(cmd, "--direction: expected up, down or all, got"
                           " '%s'", arg);
    break;
  case OPT_UNITS:
    if (strcmp(arg, "sim") == 0)
      o->physical = 0;
    else if (strcmp(arg, "physical") == 0)
      o->physical = 1;
    else
      rc = cli_usage_error(cmd, "--units: expected 'sim' or 'physical', got"
                           " '%s'", arg);
    break;
  case OPT_A:
    rc = parse_quantity("--a", arg, SHELLBD_UNITS_LENGTH, &o->a);
    break;
  case OPT_TEMPERATURE:
    rc = parse_quantity("--temperature", arg, SHELLBD_UNITS_TEMPERATURE,
                        &o->temperature);
    break;
  case OPT_KT_SIM:
    rc = cli_positive_double(cmd, "--kT-sim", arg, &o->kT_sim);
    break;
  case 'o': o->output = arg; break;
  default: return CLI_EXIT_USAGE;
  }
  return rc;
}

static int parse_options(int argc, char **argv, scaling_options *o)
{
  *o = (scaling_options) {
    .direction = "up", .confidence = default_confidence,
    .a = SHELLBD_UNITS_LENGTH_DEFAULT,
    .temperature = SHELLBD_UNITS_TEMPERATURE_DEFAULT,
    .kT_sim = SHELLBD_UNITS_KT_SIM_DEFAULT
  };
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the fits file (see 'shellbd scaling"
                           " --help')");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  o->input = argv[optind];
  return rc;
}

/* The prefactor in lab units: y_phys = A u_y (R_phys / a)^alpha, with R_phys
 * in um, so A_phys = A u_y a_um^-alpha. */
static void physical_prefactor(int law, const shellbd_fit_power_result *r,
                               const shellbd_units *u, double *value,
                               const char **unit)
{
  const double a_um = u->length * 1e6, k_nN_um = u->stiffness * 1e3;
  double u_y;
  switch (law) {
  case SHELLBD_CURVES_LAW_L1:
  case SHELLBD_CURVES_LAW_L2: u_y = a_um; *unit = "um / um^alpha"; break;
  case SHELLBD_CURVES_LAW_K1:
    /* k1 [f0/a] / (sigma [1/a^2] sqrt(kbond [f0/a])) */
    u_y = sqrt(k_nN_um) * a_um * a_um;
    *unit = "(nN/um)^1/2 um^2 / um^alpha";
    break;
  default: u_y = 1.0; *unit = "1 / um^alpha"; break;
  }
  *value = r->prefactor * u_y * pow(a_um, -r->exponent);
}

int shellbd_cli_scaling(int argc, char **argv)
{
  gsl_set_error_handler_off();
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  scaling_options o;
  int rc = parse_options(argc, argv, &o);
  if (rc != CLI_EXIT_OK) {
    free(command);
    return rc < 0 ? CLI_EXIT_OK : rc;
  }
  shellbd_curves_fits *fits = NULL;
  shellbd_error read_err = { 0 };
  rc = cli_input_status(cmd, shellbd_curves_fits_read(o.input, o.direction,
                                                      &fits, &read_err),
                        &read_err);
  shellbd_units u;
  if (rc == CLI_EXIT_OK && o.physical) {
    shellbd_units_params p;
    shellbd_units_params_default(&p);
    p.length = o.a;
    p.temperature = o.temperature;
    p.kT_sim = o.kT_sim;
    shellbd_error err = { 0 };
    if (shellbd_units_compute(&p, &u, &err) != SHELLBD_OK)
      rc = cli_usage_error(cmd, "%s", err.message);
  }
  shellbd_output *out = NULL;
  if (rc == CLI_EXIT_OK && o.output != NULL)
    rc = cli_open_output(cmd, "--output", o.output, &out);
  double *work = rc == CLI_EXIT_OK ? malloc(3 * fits->n * sizeof *work) : NULL;
  if (rc == CLI_EXIT_OK && work == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  shellbd_fit_power_result res[SHELLBD_CURVES_LAWS];
  for (int q = 0; rc == CLI_EXIT_OK && q < SHELLBD_CURVES_LAWS; q++) {
    shellbd_error err = { 0 };
    int status = shellbd_fit_power(fits->radius, fits->y[q], fits->y_se[q],
                                   fits->n, o.confidence, work, &res[q], &err);
    if (status != SHELLBD_OK)
      rc = cli_usage_error(cmd, "%s: %s: %s", o.input,
                           shellbd_curves_laws[q].name, err.message);
  }
  if (rc == CLI_EXIT_OK) {
    double rmin = fits->radius[0], rmax = fits->radius[0];
    for (size_t i = 1; i < fits->n; i++) {
      rmin = fmin(rmin, fits->radius[i]);
      rmax = fmax(rmax, fits->radius[i]);
    }
    printf("%s: %zu fits, R = %.4g..%.4g a%s%s\n", o.input, fits->n, rmin,
           rmax, o.direction != NULL ? ", direction " : "",
           o.direction != NULL ? o.direction : "");
    printf("%-24s %6s %9s %8s %21s %7s %6s %11s %9s  %s\n", "quantity",
           "points", "exponent", "se", "interval", "paper", "inside",
           "prefactor", "chi2/dof", "source");
    for (int q = 0; q < SHELLBD_CURVES_LAWS; q++) {
      const shellbd_fit_power_result *r = &res[q];
      const double paper = shellbd_curves_laws[q].paper_exponent;
      int inside = paper >= r->ci_low && paper <= r->ci_high;
      char interval[64];
      snprintf(interval, sizeof interval, "[%.3f, %.3f]", r->ci_low,
               r->ci_high);
      printf("%-24s %6zu %9.4f %8.4f %21s %7.3g %6s %11.4g %9.3g  %s\n",
             shellbd_curves_laws[q].name, r->points, r->exponent,
             r->exponent_se, interval, paper, inside ? "yes" : "no",
             r->prefactor, r->chi2_dof, shellbd_curves_laws[q].source);
    }
    printf("intervals: %g%% (t, %zu dof); prefactor A of y = A R^alpha in "
           "simulation units (R in a)\n", 100.0 * o.confidence, res[0].dof);
    if (o.physical) {
      printf("physical prefactors (a = %.4g um, f0 = %.4g pN, f0/a = %.4g "
             "nN/um; R in um):\n", u.length * 1e6, u.force * 1e12,
             u.stiffness * 1e3);
      for (int q = 0; q < SHELLBD_CURVES_LAWS; q++) {
        double value;
        const char *unit;
        physical_prefactor(q, &res[q], &u, &value, &unit);
        printf("  %-24s %.4g %s\n", shellbd_curves_laws[q].name, value, unit);
      }
    }
  }
  if (rc == CLI_EXIT_OK && out != NULL) {
    FILE *f = shellbd_output_stream(out);
    shellbd_meta *meta = shellbd_meta_alloc();
    int status = meta != NULL ? cli_meta_provenance(meta, command)
                              : SHELLBD_ENOMEM;
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "input", o.input);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "direction",
                                o.direction != NULL ? o.direction : "all");
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "model", "ln y = ln A + alpha ln R, "
                                "weights 1/(se_y/y)^2, covariance scaled by "
                                "chi2/dof, t interval");
    if (status == SHELLBD_OK)
      status = cli_write_header(f, meta, NULL);
    shellbd_meta_free(meta);
    if (status == SHELLBD_OK) {
      fprintf(f, "%s\n", columns);
      for (int q = 0; q < SHELLBD_CURVES_LAWS; q++) {
        const shellbd_fit_power_result *r = &res[q];
        const double paper = shellbd_curves_laws[q].paper_exponent;
        fprintf(f, "%s,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,"
                "%.17g,%.17g,%.17g,%.17g,%.17g\n", shellbd_curves_laws[q].key,
                r->points, r->exponent, r->exponent_se, r->ci_low,
                r->ci_high, r->confidence, paper,
                paper >= r->ci_low && paper <= r->ci_high, r->prefactor,
                r->log_prefactor, r->log_prefactor_se, r->covariance, r->chi2,
                r->chi2_dof);
      }
      shellbd_error err = { 0 };
      status = shellbd_output_commit(out, &err);
      out = NULL;
      if (status != SHELLBD_OK)
        rc = cli_runtime_error(cmd, "%s", err.message);
    } else {
      rc = cli_runtime_error(cmd, "out of memory");
    }
  }
  shellbd_output_abort(out);
  free(work);
  shellbd_curves_fits_free(fits);
  free(command);
  return rc;
}
