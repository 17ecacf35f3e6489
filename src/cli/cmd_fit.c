/* cli/cmd_fit.c: `shellbd fit`, the two-regime tension-extension relation.
 *
 *   shellbd fit curve.csv       Eq. 3 on each branch of a sweep's curve,
 *       dL(F) = F (1/k1 + (1/k2) F/F1) / (1 + F/F1),   dL = L(0) strain,
 *     by weighted least squares (weights 1/(L(0) strain_se)^2) with k1, k2,
 *     F1*, F2* = F1* k2/k1, l1 (Eq. 4), l2 (Eq. 5) and their SEs (the
 *     covariance, with the SE of L(0) added), chi2/dof, optionally a
 *     bootstrap over shells from the per-shell file.  A branch that does
 *     not constrain both regimes is refused with the reason.
 *   shellbd fit --experiment data.csv   force (nN) against extension (um)
 *     of a micromanipulation run (Fig. 4A): the short- and long-extension
 *     spring constants (two straight lines, split found or given) and
 *     Eq. 3, in nN/um.
 * docs/analysis.md describes both, and the fits.csv written by -o. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "common.h"

static const char cmd[] = "fit";

static const unsigned long default_seed = 1;
static const size_t default_min_points = 3;

typedef struct {
  const char *input, *shells, *output, *experiment, *replicates;
  size_t bootstrap, min_points;
  unsigned long seed;
  int physical, unweighted, scale_errors, skip_refused;
  double a, temperature, kT_sim, viscosity;   /* kT_sim NAN: from the run */
  double split;                               /* NAN: scan */
} fit_options;

enum {
  OPT_PER_SHELL = 256, OPT_BOOTSTRAP, OPT_SEED, OPT_UNITS, OPT_A,
  OPT_TEMPERATURE, OPT_KT_SIM, OPT_UNWEIGHTED,
  OPT_SCALE_ERRORS, OPT_MIN_POINTS, OPT_SKIP_REFUSED, OPT_EXPERIMENT,
  OPT_BREAK, OPT_REPLICATES
};

static const struct option long_options[] = {
  { "per-shell", required_argument, NULL, OPT_PER_SHELL },
  { "bootstrap", required_argument, NULL, OPT_BOOTSTRAP },
  { "replicates", required_argument, NULL, OPT_REPLICATES },
  { "seed", required_argument, NULL, OPT_SEED },
  { "units", required_argument, NULL, OPT_UNITS },
  { "a", required_argument, NULL, OPT_A },
  { "temperature", required_argument, NULL, OPT_TEMPERATURE },
  { "kT-sim", required_argument, NULL, OPT_KT_SIM },
  { "unweighted", no_argument, NULL, OPT_UNWEIGHTED },
  { "scale-errors", no_argument, NULL, OPT_SCALE_ERRORS },
  { "min-points", required_argument, NULL, OPT_MIN_POINTS },
  { "skip-refused", no_argument, NULL, OPT_SKIP_REFUSED },
  { "experiment", required_argument, NULL, OPT_EXPERIMENT },
  { "break", required_argument, NULL, OPT_BREAK },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static const char fits_columns[] =
    "beads,radius,kbond,kT,preset,direction,sigma,shells,length,length_se,"
    "k1,k1_se,k2,k2_se,F1,F1_se,F2,F2_se,l1,l1_se,l2,l2_se,"
    "chi2,chi2_dof,p_value,points,dof,below_F1,above_F1,above_F2,"
    "bootstrap,k1_bse,k2_bse,F1_bse,F2_bse,l1_bse,l2_bse";

static const char experiment_columns[] =
    "points,split,scanned,k_short,k_short_se,short_points,k_long,k_long_se,"
    "long_points,ratio,ratio_se,eq3,k1,k1_se,k2,k2_se,F1,F1_se,F2,F2_se,"
    "l1,l1_se,l2,l2_se,eq3_rss_dof";

static void print_help(void)
{
  printf("usage: shellbd fit curve.csv [-o fits.csv] [options]\n"
         "       shellbd fit --experiment data.csv [--break X] [-o fit.csv]\n"
         "\n"
         "Eq. 3, dL(F) = F (1/k1 + (1/k2) F/F1) / (1 + F/F1), on every branch"
         " (beads,\nradius, kbond, kT, preset[, direction]) of a sweep's "
         "curve, with dL = L(0)\nstrain and weights 1/(L(0) strain_se)^2; "
         "reports k1, k2 (f0/a), F1*, F2* =\nF1* k2/k1 (f0), l1 (Eq. 4), l2 "
         "(Eq. 5) (a), each with its SE from the\ncovariance (the SE of L(0) "
         "included), and chi2/dof.  A branch that does\nnot constrain both "
         "regimes (fewer than --min-points tensions on either\nside of F1*, "
         "F1* outside the tensions, an SE above its value) is refused.\n"
         "\n"
         "  -o, --output FILE     write fits.csv (columns below; simulation "
         "units)\n"
         "  --per-shell FILE      the sweep's shells.csv, for --bootstrap\n"
         "  --replicates FILE     write every replicate's k1, k2, F1*, F2*, l1, l2\n"
         "                        (empty where its fit failed), for derived quantities\n"
         "  --bootstrap B         B replicates resampling shells (default 0:"
         " none)\n"
         "  --seed S              seed of the resampling, > 0 (default %lu)\n"
         "  --unweighted          ignore strain_se: unit weights, covariance"
         " scaled by\n"
         "                        chi2/dof\n"
         "  --scale-errors        multiply the covariance by chi2/dof when "
         "that is > 1\n"
         "  --min-points N        tensions needed below and above F1* "
         "(default %zu)\n"
         "  --skip-refused        leave refused branches out (one line each "
         "on stderr)\n"
         "                        instead of failing\n"
         "  --units sim|physical  also print um, pN and nN/um (default sim)\n"
         "  --a L                 bead diameter (default 0.7um)\n"
         "  --temperature T       (default 300K)\n"
         "  --kT-sim K            kT of the mapping, f0 a (default: the run's"
         " sampled\n"
         "                        kT: kT for paper, 1 for authors-code)\n"
         "  --experiment FILE     fit a force-extension measurement instead:"
         " columns\n"
         "                        extension (um) and force (nN), by name or "
         "as two bare\n"
         "                        columns\n"
         "  --break X             split the two regimes at extension X (um; "
         "default:\n"
         "                        the least total residual)\n"
         "  -h, --help            this help\n"
         "\n"
         "fits.csv columns: %s\n"
         "(*_bse: bootstrap SEs, half the central 68%% of the replicates; "
         "empty\nwithout --bootstrap)\n",
         default_seed, default_min_points, fits_columns);
}

static int parse_units(const char *text, int *physical)
{
  if (strcmp(text, "sim") == 0)
    *physical = 0;
  else if (strcmp(text, "physical") == 0)
    *physical = 1;
  else
    return cli_usage_error(cmd, "--units: expected 'sim' or 'physical', got "
                           "'%s'", text);
  return CLI_EXIT_OK;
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
  fit_options *o = context;
  switch (c) {
  case OPT_PER_SHELL: o->shells = arg; return CLI_EXIT_OK;
  case OPT_BOOTSTRAP:
    return cli_positive_size(cmd, "--bootstrap", arg, &o->bootstrap);
  case OPT_REPLICATES: o->replicates = arg; return CLI_EXIT_OK;
  case OPT_SEED: return cli_positive_ulong(cmd, "--seed", arg, &o->seed);
  case OPT_UNITS: return parse_units(arg, &o->physical);
  case OPT_A:
    return parse_quantity("--a", arg, SHELLBD_UNITS_LENGTH, &o->a);
  case OPT_TEMPERATURE:
    return parse_quantity("--temperature", arg, SHELLBD_UNITS_TEMPERATURE,
                          &o->temperature);
  case OPT_KT_SIM:
    return cli_positive_double(cmd, "--kT-sim", arg, &o->kT_sim);
  case OPT_UNWEIGHTED: o->unweighted = 1; return CLI_EXIT_OK;
  case OPT_SCALE_ERRORS: o->scale_errors = 1; return CLI_EXIT_OK;
  case OPT_MIN_POINTS: {
    int rc = cli_positive_size(cmd, "--min-points", arg, &o->min_points);
    if (rc == CLI_EXIT_OK && o->min_points < 2)
      rc = cli_usage_error(cmd, "--min-points: expected at least 2, got %zu",
                           o->min_points);
    return rc;
  }
  case OPT_SKIP_REFUSED: o->skip_refused = 1; return CLI_EXIT_OK;
  case OPT_EXPERIMENT: o->experiment = arg; return CLI_EXIT_OK;
  case OPT_BREAK: return cli_positive_double(cmd, "--break", arg, &o->split);
  case 'o': o->output = arg; return CLI_EXIT_OK;
  default: return CLI_EXIT_USAGE;
  }
}

/* Returns CLI_EXIT_HELP after --help, else an exit status. */
static int parse_options(int argc, char **argv, fit_options *o)
{
  *o = (fit_options) {
    .bootstrap = 0, .min_points = default_min_points, .seed = default_seed,
    .a = SHELLBD_UNITS_LENGTH_DEFAULT,
    .temperature = SHELLBD_UNITS_TEMPERATURE_DEFAULT, .kT_sim = NAN,
    .viscosity = SHELLBD_UNITS_VISCOSITY_DEFAULT, .split = NAN
  };
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (o->experiment != NULL) {
    rc = cli_no_extra_arguments(cmd, argc, argv, optind, 0);
    if (rc != CLI_EXIT_OK)
      return rc;
    if (o->shells != NULL || o->bootstrap > 0)
      return cli_usage_error(cmd, "--experiment: --per-shell and --bootstrap "
                             "apply to simulation curves only");
    return CLI_EXIT_OK;
  }
  if (!isnan(o->split))
    return cli_usage_error(cmd, "--break: applies to --experiment only");
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the curve file (see 'shellbd fit "
                           "--help')");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  o->input = argv[optind];
  if (o->bootstrap > 0 && o->shells == NULL)
    return cli_usage_error(cmd, "--bootstrap: needs --per-shell shells.csv "
                           "(the shells to resample)");
  if (o->replicates != NULL && o->bootstrap == 0)
    return cli_usage_error(cmd, "--replicates: needs --bootstrap B");
  return CLI_EXIT_OK;
}

/* ---- physical units ------------------------------------------------------ */

typedef struct {
  int on;
  shellbd_units u;
  double kT_sim;
} units_view;

static int units_for(const fit_options *o, const shellbd_curve *c,
                     units_view *v)
{
  v->on = o->physical;
  if (!o->physical)
    return CLI_EXIT_OK;
  shellbd_units_params p;
  shellbd_units_params_default(&p);
  p.length = o->a;
  p.temperature = o->temperature;
  p.viscosity = o->viscosity;
  shellbd_error err = { 0 };
  int preset = shellbd_preset_from_name(c->preset);
  if (!isnan(o->kT_sim)) {
    p.kT_sim = o->kT_sim;
  } else if (preset < 0) {
    return cli_usage_error(cmd, "%s: preset '%s' unknown: give --kT-sim for "
                           "physical units", c->label, c->preset);
  } else if (shellbd_units_for_run(&p, preset, c->kT, &err) != SHELLBD_OK) {
    return cli_usage_error(cmd, "%s: %s (give --kT-sim)", c->label,
                           err.message);
  }
  if (shellbd_units_compute(&p, &v->u, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s", err.message);
  v->kT_sim = p.kT_sim;
  return CLI_EXIT_OK;
}

enum { Q_STIFFNESS, Q_FORCE, Q_LENGTH };

static void print_quantity(const char *name, double value, double se,
                           double bse, int kind, const units_view *v,
                           const char *note)
{
  static const char *sim_units[] = { "f0/a", "f0", "a" };
  static const char *phys_units[] = { "nN/um", "pN", "um" };
  printf("  %-4s = %-12.6g +- %-10.3g %-5s", name, value, se, sim_units[kind]);
  if (v->on) {
    double factor = kind == Q_STIFFNESS ? v->u.stiffness * 1e3
                  : kind == Q_FORCE ? v->u.force * 1e12 : v->u.length * 1e6;
    printf(" = %-10.5g +- %-9.3g %-5s", value * factor, se * factor,
           phys_units[kind]);
  }
  if (!isnan(bse))
    printf("  (bootstrap +- %.3g)", bse);
  if (note != NULL)
    printf("  %s", note);
  putchar('\n');
}

/* ---- one branch ------------------------------------------------------------ */

typedef struct {
  shellbd_fit_result fit;
  shellbd_fit_bootstrap_result boot;
  int have_boot;
  double *replicates;   /* SHELLBD_FIT_QUANTITIES x bootstrap, NAN: failed */
  size_t shells;
} branch_fit;

/* The workspace for n points, reallocated only when n changes. */
static int workspace_for(size_t n, shellbd_fit_workspace **w)
{
  if (*w != NULL && shellbd_fit_size(*w) == n)
    return CLI_EXIT_OK;
  shellbd_fit_free(*w);
  *w = shellbd_fit_alloc(n);
  return *w != NULL ? CLI_EXIT_OK
                    : cli_runtime_error(cmd, "out of memory for the fit");
}

/* The fit; SHELLBD_EINVAL-class refusals are returned as CLI_EXIT_USAGE
 * with the reason in *reason (nothing printed). */
static int fit_branch(const fit_options *o, const shellbd_fit_params *p,
                      const shellbd_curve *c, const shellbd_table *shells,
                      shellbd_fit_workspace **w, gsl_rng *rng,
                      branch_fit *out, char *reason, size_t reason_size)
{
  reason[0] = '\0';
  size_t n = 0;
  for (size_t j = 0; j < c->n; j++)
    n += c->force[j] > 0.0;
  if (n < 4) {
    snprintf(reason, reason_size, "only %zu tension%s > 0: Eq. 3 has 3 "
             "parameters and needs at least 4", n, n == 1 ? "" : "s");
    return CLI_EXIT_USAGE;
  }
  if (!(c->length0 > 0.0)) {
    snprintf(reason, reason_size, "L(0) = %g on line %zu: expected > 0",
             c->length0, c->line0);
    return CLI_EXIT_USAGE;
  }
  double *buffer = malloc(3 * n * sizeof *buffer);
  if (buffer == NULL)
    return cli_runtime_error(cmd, "out of memory");
  double *force = buffer, *dL = buffer + n, *sigma = buffer + 2 * n;
  size_t k = 0;
  for (size_t j = 0; j < c->n; j++)
    if (c->force[j] > 0.0) {
      force[k] = c->force[j];
      dL[k] = c->length0 * c->strain[j];
      sigma[k] = c->length0 * c->strain_se[j];
      k++;
    }
  int rc = workspace_for(n, w);
  shellbd_error err = { 0 };
  int status = SHELLBD_OK;
  if (rc == CLI_EXIT_OK) {
    status = shellbd_fit_eq3(*w, force, dL, sigma, p, &out->fit, &err);
    if (status == SHELLBD_OK && c->length0_se > 0.0)
      shellbd_fit_eq3_add_length_error(&out->fit, c->length0_se / c->length0);
    if (status == SHELLBD_OK)
      status = shellbd_fit_eq3_check(&out->fit, p, &err);
    if (status == SHELLBD_EINVAL || status == SHELLBD_ENOCONV) {
      snprintf(reason, reason_size, "%s", err.message);
      rc = CLI_EXIT_USAGE;
    } else if (status != SHELLBD_OK) {
      rc = cli_library_error(cmd, status, &err);
    }
  }
  out->have_boot = 0;
  out->shells = isnan(c->shells0) ? 0 : (size_t) c->shells0;
  if (rc == CLI_EXIT_OK && shells != NULL) {
    shellbd_curves_matrix ext;
    shellbd_error read_err = { 0 };
    status = shellbd_curves_shells_matrix(shells, c, "extension", &ext,
                                          &read_err);
    if (status == SHELLBD_OK)
      status = shellbd_curves_check_strain(o->shells, c, &ext, &read_err);
    rc = cli_input_status(cmd, status, &read_err);
    if (rc == CLI_EXIT_OK && ext.m < 2)
      rc = cli_usage_error(cmd, "%s: %s has %zu shell: the bootstrap needs at"
                           " least 2", o->shells, c->label, ext.m);
    double *length = NULL;
    shellbd_fit_bootstrap_workspace *b = NULL;
    if (rc == CLI_EXIT_OK && o->bootstrap > 0) {
      length = malloc(ext.m * n * sizeof *length);
      b = shellbd_fit_bootstrap_alloc(n, ext.m, o->bootstrap);
      if (length == NULL || b == NULL)
        rc = cli_runtime_error(cmd, "out of memory for the bootstrap");
    }
    if (rc == CLI_EXIT_OK && o->bootstrap > 0) {
      for (size_t s = 0; s < ext.m; s++) {
        size_t q = 0;
        for (size_t j = 0; j < c->n; j++)
          if (c->force[j] > 0.0)
            length[s * n + q++] = ext.value[s * ext.n + j];
      }
      status = shellbd_fit_eq3_bootstrap(*w, b, force, ext.ref, length, sigma,
                                         o->bootstrap, rng, p, &out->boot,
                                         &err);
      if (status != SHELLBD_OK)
        rc = cli_library_error(cmd, status, &err);
      else
        out->have_boot = 1;
    }
    if (rc == CLI_EXIT_OK && out->have_boot && o->replicates != NULL) {
      const size_t B = o->bootstrap;
      out->replicates = malloc(SHELLBD_FIT_QUANTITIES * B
                               * sizeof *out->replicates);
      if (out->replicates == NULL)
        rc = cli_runtime_error(cmd, "out of memory for the replicates");
      for (int q = 0; rc == CLI_EXIT_OK && q < SHELLBD_FIT_QUANTITIES; q++)
        memcpy(out->replicates + (size_t) q * B,
               shellbd_fit_bootstrap_replicates(b, q),
               B * sizeof *out->replicates);
    }
    if (rc == CLI_EXIT_OK)
      out->shells = ext.m;
    free(length);
    shellbd_fit_bootstrap_free(b);
    shellbd_curves_matrix_free(&ext);
  }
  free(buffer);
  return rc;
}

static int print_branch(const fit_options *o, const shellbd_curve *c,
                        const branch_fit *b)
{
  units_view v;
  int rc = units_for(o, c, &v);
  if (rc != CLI_EXIT_OK)
    return rc;
  const shellbd_fit_result *r = &b->fit;
  const shellbd_fit_bootstrap_result *s = b->have_boot ? &b->boot : NULL;
  printf("%s: %zu tensions > 0 (%.6g..%.6g f0), %zu shells, L(0) = %.6g +- "
         "%.3g a, sigma = N/R^2 = %.6g\n", c->label, r->points, r->force_min,
         r->force_max, b->shells, c->length0, c->length0_se,
         c->beads / (c->radius * c->radius));
  if (v.on)
    printf("  units: a = %.4g um, T = %.6g K, kT_sim = %.4g f0 a -> f0 = %.4g "
           "pN, f0/a = %.4g nN/um\n", v.u.length * 1e6, o->temperature,
           v.kT_sim, v.u.force * 1e12, v.u.stiffness * 1e3);
  print_quantity("k1", r->k1, r->k1_se, s ? s->se[SHELLBD_FIT_K1] : NAN,
                 Q_STIFFNESS, &v, NULL);
  print_quantity("k2", r->k2, r->k2_se, s ? s->se[SHELLBD_FIT_K2] : NAN,
                 Q_STIFFNESS, &v, NULL);
  print_quantity("F1*", r->F1, r->F1_se, s ? s->se[SHELLBD_FIT_F1] : NAN,
                 Q_FORCE, &v, NULL);
  print_quantity("F2*", r->F2, r->F2_se, s ? s->se[SHELLBD_FIT_F2] : NAN,
                 Q_FORCE, &v, "F1* k2/k1");
  print_quantity("l1", r->l1, r->l1_se, s ? s->se[SHELLBD_FIT_L1] : NAN,
                 Q_LENGTH, &v, "Eq. 4");
  print_quantity("l2", r->l2, r->l2_se, s ? s->se[SHELLBD_FIT_L2] : NAN,
                 Q_LENGTH, &v, "Eq. 5");
  if (o->unweighted)
    printf("  residual variance = %.4g (unweighted, dof %zu)\n", r->chi2_dof,
           r->dof);
  else
    printf("  chi2/dof = %.4g (dof %zu, p = %.3g)%s\n", r->chi2_dof, r->dof,
           r->p_value,
           o->scale_errors && r->chi2_dof > 1.0 ? ", SEs scaled by sqrt" : "");
  printf("  tensions: %zu below F1*, %zu above F1*, %zu above F2*; l2/l1 = "
         "%.4g\n", r->below_F1, r->above_F1, r->above_F2, r->l2 / r->l1);
  if (s != NULL) {
    printf("  bootstrap: %zu of %zu replicates converged; SEs from the "
           "central 68%% of the replicates\n", s->successful, s->replicates);
    static const char *names[] = { "k1", "k2", "F1*", "F2*", "l1", "l2" };
    for (int q = 0; q < SHELLBD_FIT_QUANTITIES; q++)
      if (s->sd[q] > 3.0 * s->se[q])
        printf("  bootstrap: %s has outlying replicates (SD %.3g, 95%% "
               "interval %.4g..%.4g)\n", names[q], s->sd[q], s->low[q],
               s->high[q]);
  }
  return CLI_EXIT_OK;
}

static void write_row(FILE *f, const shellbd_curve *c, const branch_fit *b)
{
  const shellbd_fit_result *r = &b->fit;
  fprintf(f, "%.17g,%.17g,%.17g,%.17g,%s,%s,%.17g,%zu,%.17g,%.17g", c->beads,
          c->radius, c->kbond, c->kT, c->preset,
          c->direction[0] != '\0' ? c->direction : "up",
          c->beads / (c->radius * c->radius), b->shells, c->length0,
          c->length0_se);
  const double values[] = { r->k1, r->k1_se, r->k2, r->k2_se, r->F1, r->F1_se,
                            r->F2, r->F2_se, r->l1, r->l1_se, r->l2, r->l2_se,
                            r->chi2, r->chi2_dof, r->p_value };
  for (size_t k = 0; k < sizeof values / sizeof values[0]; k++) {
    fputc(',', f);
    cli_print_cell(f, values[k]);
  }
  fprintf(f, ",%zu,%zu,%zu,%zu,%zu,", r->points, r->dof, r->below_F1,
          r->above_F1, r->above_F2);
  if (b->have_boot) {
    const shellbd_fit_bootstrap_result *s = &b->boot;
    fprintf(f, "%zu", s->successful);
    for (int q = 0; q < SHELLBD_FIT_QUANTITIES; q++) {
      fputc(',', f);
      cli_print_cell(f, s->se[q]);
    }
  } else {
    fprintf(f, "0,,,,,,");
  }
  fputc('\n', f);
}

static int write_header(FILE *f, const char *command, const fit_options *o,
                        const shellbd_fit_params *p,
                        const shellbd_curve_set *set)
{
  shellbd_meta *meta = shellbd_meta_alloc();
  if (meta == NULL)
    return SHELLBD_ENOMEM;
  int status = cli_meta_provenance(meta, command);
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "input", o->input);
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "model", "Eq. 3: dL = F (1/k1 + F/(F1 k2))"
                              " / (1 + F/F1), dL = L(0) strain");
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "units", "k in f0/a, F in f0, l and "
                              "length in a");
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "weights", o->unweighted ? "none (covariance"
                              " scaled by chi2/dof)" : "1/(L(0) strain_se)^2");
  if (status == SHELLBD_OK)
    status = shellbd_meta_setf(meta, "scale_errors", "%d", o->scale_errors);
  if (status == SHELLBD_OK)
    status = shellbd_meta_setf(meta, "min_points", "%zu", p->min_points_regime);
  if (status == SHELLBD_OK)
    status = shellbd_meta_setf(meta, "bootstrap", "%zu", o->bootstrap);
  if (status == SHELLBD_OK && o->bootstrap > 0)
    status = shellbd_meta_setf(meta, "bootstrap_seed", "%lu", o->seed);
  if (status == SHELLBD_OK && o->shells != NULL)
    status = shellbd_meta_set(meta, "per_shell", o->shells);
  const shellbd_meta *in = shellbd_table_meta(set->table);
  for (size_t k = 0; status == SHELLBD_OK && k < shellbd_meta_count(in); k++) {
    char key[256];
    snprintf(key, sizeof key, "curve.%s", shellbd_meta_key(in, k));
    status = shellbd_meta_set(meta, key, shellbd_meta_value(in, k));
  }
  if (status == SHELLBD_OK)
    status = cli_write_header(f, meta, NULL);
  shellbd_meta_free(meta);
  if (status == SHELLBD_OK && fprintf(f, "%s\n", fits_columns) < 0)
    status = SHELLBD_EIO;
  return status;
}

static int fit_curves(const fit_options *o, const char *command)
{
  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  p.weighted = !o->unweighted;
  p.scale_covariance = o->scale_errors;
  p.min_points_regime = o->min_points;

  shellbd_curve_set *set = NULL;
  shellbd_error read_err = { 0 };
  int rc = cli_input_status(cmd, shellbd_curves_read(o->input,
                                                     SHELLBD_CURVES_STRAIN,
                                                     &set, &read_err),
                            &read_err);
  if (rc != CLI_EXIT_OK)
    return rc;
  shellbd_table *shells = NULL;
  if (o->shells != NULL)
    rc = cli_input_status(cmd, shellbd_curves_shells_read(o->shells, &shells,
                                                          &read_err),
                          &read_err);
  shellbd_output *out = NULL;
  if (rc == CLI_EXIT_OK && o->output != NULL)
    rc = cli_open_output(cmd, "--output", o->output, &out);
  shellbd_output *reps = NULL;
  if (rc == CLI_EXIT_OK && o->replicates != NULL)
    rc = cli_open_output(cmd, "--replicates", o->replicates, &reps);
  gsl_rng *rng = NULL;
  if (rc == CLI_EXIT_OK && o->bootstrap > 0) {
    shellbd_error err = { 0 };
    rng = shellbd_rng_alloc(SHELLBD_RNG_DEFAULT, o->seed, &err);
    if (rng == NULL)
      rc = cli_runtime_error(cmd, "%s", err.message);
  }
  branch_fit *fits = calloc(set->n, sizeof *fits);
  int *accepted = calloc(set->n, sizeof *accepted);
  if (rc == CLI_EXIT_OK && (fits == NULL || accepted == NULL))
    rc = cli_runtime_error(cmd, "out of memory");
  shellbd_fit_workspace *w = NULL;
  size_t n_accepted = 0;
  for (size_t k = 0; rc == CLI_EXIT_OK && k < set->n; k++) {
    char reason[600];
    rc = fit_branch(o, &p, &set->curve[k], shells, &w, rng, &fits[k], reason,
                    sizeof reason);
    if (rc == CLI_EXIT_USAGE && reason[0] != '\0') {
      if (!o->skip_refused) {
        rc = cli_usage_error(cmd, "%s:%zu: %s: refused: %s", o->input,
                             set->curve[k].line[0], set->curve[k].label,
                             reason);
        break;
      }
      fprintf(stderr, "shellbd %s: %s:%zu: %s: skipped: %s\n", cmd, o->input,
              set->curve[k].line[0], set->curve[k].label, reason);
      rc = CLI_EXIT_OK;
      continue;
    }
    if (rc == CLI_EXIT_OK) {
      accepted[k] = 1;
      n_accepted++;
    }
  }
  if (rc == CLI_EXIT_OK && n_accepted == 0)
    rc = cli_usage_error(cmd, "%s: every branch was refused", o->input);
  for (size_t k = 0; rc == CLI_EXIT_OK && k < set->n; k++)
    if (accepted[k])
      rc = print_branch(o, &set->curve[k], &fits[k]);
  if (rc == CLI_EXIT_OK && out != NULL) {
    FILE *f = shellbd_output_stream(out);
    int status = write_header(f, command, o, &p, set);
    for (size_t k = 0; status == SHELLBD_OK && k < set->n; k++)
      if (accepted[k])
        write_row(f, &set->curve[k], &fits[k]);
    shellbd_error err = { 0 };
    if (status == SHELLBD_ENOMEM)
      rc = cli_runtime_error(cmd, "out of memory");
    else if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "%s: write error", o->output);
    if (rc == CLI_EXIT_OK) {
      status = shellbd_output_commit(out, &err);
      out = NULL;
      if (status != SHELLBD_OK)
        rc = cli_runtime_error(cmd, "%s", err.message);
      else
        printf("wrote %s (%zu row%s)\n", o->output, n_accepted,
               n_accepted == 1 ? "" : "s");
    }
  }
  if (rc == CLI_EXIT_OK && reps != NULL) {
    FILE *f = shellbd_output_stream(reps);
    int ok = fprintf(f, "# program = shellbd %s\n# bootstrap = %zu\n"
                     "# seed = %lu\n", shellbd_version(), o->bootstrap,
                     o->seed) > 0
             && fputs("beads,radius,kbond,kT,preset,direction,replicate,"
                      "k1,k2,F1,F2,l1,l2\n", f) != EOF;
    for (size_t k = 0; ok && k < set->n; k++) {
      if (!accepted[k] || fits[k].replicates == NULL)
        continue;
      const shellbd_curve *c = &set->curve[k];
      for (size_t r = 0; ok && r < o->bootstrap; r++) {
        ok = fprintf(f, "%.17g,%.17g,%.17g,%.17g,%s,%s,%zu", c->beads,
                     c->radius, c->kbond, c->kT, c->preset,
                     c->direction[0] != '\0' ? c->direction : "up", r) > 0;
        for (int q = 0; ok && q < SHELLBD_FIT_QUANTITIES; q++) {
          ok = fputc(',', f) != EOF;
          cli_print_cell(f, fits[k].replicates[(size_t) q * o->bootstrap + r]);
        }
        ok = ok && fputc('\n', f) != EOF;
      }
    }
    shellbd_error err = { 0 };
    if (!ok || ferror(f)) {
      rc = cli_runtime_error(cmd, "%s: write error", o->replicates);
      shellbd_output_abort(reps);
    } else if (shellbd_output_commit(reps, &err) != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "%s", err.message);
    else
      printf("wrote %s (%zu replicates per branch)\n", o->replicates,
             o->bootstrap);
    reps = NULL;
  }
  shellbd_output_abort(out);
  shellbd_output_abort(reps);
  shellbd_fit_free(w);
  gsl_rng_free(rng);
  for (size_t k = 0; fits != NULL && k < set->n; k++)
    free(fits[k].replicates);
  free(fits);
  free(accepted);
  shellbd_table_free(shells);
  shellbd_curves_free(set);
  return rc;
}

/* ---- experiment ------------------------------------------------------------ */

typedef struct {
  double x, y;
} point;

static int by_x(const void *a, const void *b)
{
  double u = ((const point *) a)->x, v = ((const point *) b)->x;
  return (u > v) - (u < v);
}

static int starts_with(const char *s, const char *prefix)
{
  for (; *prefix; s++, prefix++)
    if ((*s | 0x20) != *prefix)
      return 0;
  return 1;
}

/* Columns: "extension*" and "force*" by name (case-insensitive), else two
 * bare columns (extension, force). */
static int experiment_read(const char *path, point **out, size_t *n_out)
{
  shellbd_table *t = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_table_read(path, SHELLBD_TABLE_HEADER_AUTO, &t, &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  long xc = -1, yc = -1;
  const size_t columns = shellbd_table_columns(t);
  for (size_t c = 0; c < columns; c++) {
    const char *name = shellbd_table_column_name(t, c);
    if (xc < 0 && starts_with(name, "extension"))
      xc = (long) c;
    else if (yc < 0 && starts_with(name, "force"))
      yc = (long) c;
  }
  if ((xc < 0 || yc < 0) && columns == 2
      && strcmp(shellbd_table_column_name(t, 0), "1") == 0) {
    xc = 0;
    yc = 1;
  }
  int rc = CLI_EXIT_OK;
  if (xc < 0 || yc < 0)
    rc = cli_usage_error(cmd, "%s: no %s column (expected 'extension' in um "
                         "and 'force' in nN, or two bare columns)", path,
                         xc < 0 ? "extension" : "force");
  const size_t n = shellbd_table_rows(t);
  point *p = rc == CLI_EXIT_OK ? malloc((n + 1) * sizeof *p) : NULL;
  if (rc == CLI_EXIT_OK && p == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  for (size_t r = 0; rc == CLI_EXIT_OK && r < n; r++) {
    status = shellbd_table_double(t, r, (size_t) xc, &p[r].x, &err);
    if (status == SHELLBD_OK)
      status = shellbd_table_double(t, r, (size_t) yc, &p[r].y, &err);
    if (status != SHELLBD_OK)
      rc = cli_library_error(cmd, status, &err);
  }
  shellbd_table_free(t);
  if (rc != CLI_EXIT_OK) {
    free(p);
    return rc;
  }
  qsort(p, n, sizeof *p, by_x);
  *out = p;
  *n_out = n;
  return CLI_EXIT_OK;
}

static int fit_experiment(const fit_options *o, const char *command)
{
  point *pts = NULL;
  size_t n = 0;
  int rc = experiment_read(o->experiment, &pts, &n);
  if (rc != CLI_EXIT_OK)
    return rc;
  shellbd_output *out = NULL;
  if (o->output != NULL)
    rc = cli_open_output(cmd, "--output", o->output, &out);
  double *buffer = malloc((5 * n + 1) * sizeof *buffer);
  if (rc == CLI_EXIT_OK && buffer == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  shellbd_fit_two_lines_result lines;
  shellbd_error err = { 0 };
  if (rc == CLI_EXIT_OK) {
    double *x = buffer, *y = buffer + n;
    for (size_t i = 0; i < n; i++) {
      x[i] = pts[i].x;
      y[i] = pts[i].y;
    }
    int status = shellbd_fit_two_lines(x, y, n, o->split, o->min_points,
                                       &lines, &err);
    if (status != SHELLBD_OK)
      rc = cli_usage_error(cmd, "%s: %s", o->experiment, err.message);
  }
  /* Eq. 3 with the force as the control variable: extension against
   * force > 0, unit weights. */
  shellbd_fit_result eq3;
  int eq3_ok = 0;
  char eq3_reason[600] = "";
  if (rc == CLI_EXIT_OK) {
    double *F = buffer + 2 * n, *dL = buffer + 3 * n, *unused = buffer + 4 * n;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
      if (pts[i].y > 0.0) {
        F[m] = pts[i].y;
        dL[m] = pts[i].x;
        unused[m] = 1.0;
        m++;
      }
    shellbd_fit_params p;
    shellbd_fit_params_default(&p);
    p.weighted = 0;
    p.min_points_regime = o->min_points;
    shellbd_fit_workspace *w = m >= 4 ? shellbd_fit_alloc(m) : NULL;
    if (m < 4) {
      snprintf(eq3_reason, sizeof eq3_reason, "only %zu points with force > 0",
               m);
    } else if (w == NULL) {
      rc = cli_runtime_error(cmd, "out of memory");
    } else {
      int status = shellbd_fit_eq3(w, F, dL, unused, &p, &eq3, &err);
      if (status == SHELLBD_OK)
        status = shellbd_fit_eq3_check(&eq3, &p, &err);
      if (status == SHELLBD_OK)
        eq3_ok = 1;
      else if (status == SHELLBD_EINVAL || status == SHELLBD_ENOCONV)
        snprintf(eq3_reason, sizeof eq3_reason, "%s", err.message);
      else
        rc = cli_library_error(cmd, status, &err);
    }
    shellbd_fit_free(w);
  }
  if (rc == CLI_EXIT_OK) {
    const shellbd_fit_line *s = &lines.short_regime, *l = &lines.long_regime;
    double ratio = l->slope / s->slope;
    double ratio_se = fabs(ratio) * sqrt(pow(s->slope_se / s->slope, 2)
                                         + pow(l->slope_se / l->slope, 2));
    double fmin_ = pts[0].y, fmax_ = pts[0].y;
    for (size_t i = 1; i < n; i++) {
      fmin_ = fmin(fmin_, pts[i].y);
      fmax_ = fmax(fmax_, pts[i].y);
    }
    printf("%s: %zu points, extension %.4g..%.4g um, force %.4g..%.4g nN\n",
           o->experiment, n, pts[0].x, pts[n - 1].x, fmin_, fmax_);
    printf("  split at %.4g um (%s)\n", lines.x_split,
           lines.scanned ? "least total residual" : "given");
    printf("  short extension: k = %.4g +- %.2g nN/um (%zu points)\n",
           s->slope, s->slope_se, s->points);
    printf("  long extension:  k = %.4g +- %.2g nN/um (%zu points)\n",
           l->slope, l->slope_se, l->points);
    printf("  stiffening: k_long / k_short = %.3g +- %.2g\n", ratio, ratio_se);
    if (eq3_ok) {
      printf("  Eq. 3: k1 = %.4g +- %.2g nN/um, k2 = %.4g +- %.2g nN/um, "
             "F1* = %.4g +- %.2g nN\n", eq3.k1, eq3.k1_se, eq3.k2, eq3.k2_se,
             eq3.F1, eq3.F1_se);
      printf("         l1 = %.4g +- %.2g um, l2 = %.4g +- %.2g um, residual "
             "SD %.3g um\n", eq3.l1, eq3.l1_se, eq3.l2, eq3.l2_se,
             sqrt(eq3.chi2_dof));
    } else {
      printf("  Eq. 3: not constrained: %s\n", eq3_reason);
    }
    if (out != NULL) {
      FILE *f = shellbd_output_stream(out);
      shellbd_meta *meta = shellbd_meta_alloc();
      int status = meta != NULL ? cli_meta_provenance(meta, command)
                                : SHELLBD_ENOMEM;
      if (status == SHELLBD_OK)
        status = shellbd_meta_set(meta, "input", o->experiment);
      if (status == SHELLBD_OK)
        status = shellbd_meta_set(meta, "units", "k in nN/um, F in nN, l and "
                                  "split in um");
      if (status == SHELLBD_OK)
        status = cli_write_header(f, meta, NULL);
      shellbd_meta_free(meta);
      if (status == SHELLBD_OK) {
        fprintf(f, "%s\n%zu,%.17g,%d,%.17g,%.17g,%zu,%.17g,%.17g,%zu,%.17g,"
                "%.17g,%d", experiment_columns, n, lines.x_split,
                lines.scanned, s->slope, s->slope_se, s->points, l->slope,
                l->slope_se, l->points, ratio, ratio_se, eq3_ok);
        const double v[] = { eq3.k1, eq3.k1_se, eq3.k2, eq3.k2_se, eq3.F1,
                             eq3.F1_se, eq3.F2, eq3.F2_se, eq3.l1, eq3.l1_se,
                             eq3.l2, eq3.l2_se, eq3.chi2_dof };
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
          fputc(',', f);
          if (eq3_ok)
            cli_print_cell(f, v[k]);
        }
        fputc('\n', f);
        status = shellbd_output_commit(out, &err);
        out = NULL;
        if (status != SHELLBD_OK)
          rc = cli_runtime_error(cmd, "%s", err.message);
      } else {
        rc = cli_runtime_error(cmd, "out of memory");
      }
    }
  }
  shellbd_output_abort(out);
  free(buffer);
  free(pts);
  return rc;
}

int shellbd_cli_fit(int argc, char **argv)
{
  gsl_set_error_handler_off();
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  fit_options o;
  int rc = parse_options(argc, argv, &o);
  if (rc == CLI_EXIT_OK)
    rc = o.experiment != NULL ? fit_experiment(&o, command)
                              : fit_curves(&o, command);
  free(command);
  return rc < 0 ? CLI_EXIT_OK : rc;
}
