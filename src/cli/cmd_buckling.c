/* cli/cmd_buckling.c: `shellbd buckling curve.csv`, the signatures of the
 * buckling transition (Fig. 2 B-D) on each branch of a sweep's curve:
 *   - the normalised Fourier modes F_n(F) = f_n(F) / (L_perp(F) f_n(0))
 *     (Eq. 8) and the transverse strain dL_perp/L (Fig. 2B), written by -o;
 *   - the strain jump: the interval of tensions where the strain rises most
 *     beyond its local trend, its size with SE (from the curve, and paired
 *     over shells with --per-shell), the change of L_perp and of F_0 there
 *     beyond their trends ("L_perp(F) and F_0(F) drop"), and the modes
 *     n >= 2 that rise by more than z SE ("modes with n >= 2 increase
 *     sharply").  shellbd/buckling.h defines the contrast. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"

static const char cmd[] = "buckling";

enum { M = SHELLBD_N_MODES };

typedef struct {
  const char *input, *shells, *output, *zero_t;
  shellbd_buckling_params p;
} buckling_options;

enum { OPT_PER_SHELL = 256, OPT_Z, OPT_ZERO_T };

static const struct option long_options[] = {
  { "per-shell", required_argument, NULL, OPT_PER_SHELL },
  { "z", required_argument, NULL, OPT_Z },
  { "zero-t", required_argument, NULL, OPT_ZERO_T },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(void)
{
  shellbd_buckling_params d;
  shellbd_buckling_params_default(&d);
  printf("usage: shellbd buckling curve.csv [--per-shell shells.csv] [--z Z]"
         " [--zero-t shell.net]\n"
         "                        [-o modes.csv]\n"
         "\n"
         "For each branch of a sweep's curve: the strain jump (the interval "
         "whose\nstrain rise beyond the trend of its neighbours is largest), "
         "its size with SE,\nthe change of L_perp and of F_0 there, and which"
         " normalised Fourier modes\nn >= 2 (Eq. 8) rise by more than Z SE.\n"
         "\n"
         "  --per-shell FILE    the sweep's shells.csv: SEs of the jump and "
         "of the L_perp\n"
         "                      change over shells (paired)\n"
         "  --z Z               significance, standard errors (default %g)\n"
         "  --zero-t NET        also follow the T = 0 branch of this shell "
         "(a network\n"
         "                      file) through the same tensions: lambda_min, "
         "snap-throughs\n"
         "                      and its largest jump, compared with the "
         "curve's\n"
         "                      (a nucleus by the minimiser of solve "
         "--descent)\n"
         "  -o, --output FILE   write the modes table: branch key, force, "
         "strain(_se),\n"
         "                      transverse_strain(_se), transverse(_se), "
         "F0(_se)..F8(_se)\n"
         "                      (F_n of Eq. 8 in 1/a)\n"
         "  -h, --help          this help\n", d.z);
}

static int parse_option(int c, const char *arg, void *context)
{
  buckling_options *o = context;
  int rc = CLI_EXIT_OK;
  switch (c) {
  case OPT_PER_SHELL: o->shells = arg; break;
  case OPT_Z: rc = cli_positive_double(cmd, "--z", arg, &o->p.z); break;
  case OPT_ZERO_T: o->zero_t = arg; break;
  case 'o': o->output = arg; break;
  default: return CLI_EXIT_USAGE;
  }
  return rc;
}

static int parse_options(int argc, char **argv, buckling_options *o)
{
  *o = (buckling_options) { 0 };
  shellbd_buckling_params_default(&o->p);
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the curve file (see 'shellbd "
                           "buckling --help')");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  o->input = argv[optind];
  return rc;
}

/* The SE over shells of the jump contrast of per-shell values v(s, j),
 * each first mapped by the strain reference when strain is set. */
static double paired_se(const shellbd_buckling_result *r,
                        const shellbd_curves_matrix *mat, int strain,
                        double *scratch)
{
  for (size_t s = 0; s < mat->m; s++) {
    const double *row = mat->value + s * mat->n;
    double sum = 0;
    for (size_t k = 0; k < 4; k++) {
      double v = row[r->first + k];
      if (strain)
        v = (v - mat->ref[s]) / mat->ref[s];
      sum += r->coefficient[k] * v;
    }
    scratch[s] = sum;
  }
  double mean, se;
  shellbd_stats_ensemble(scratch, mat->m, &mean, &se);
  return mat->m > 1 ? se : NAN;
}

/* ---- the zero-temperature branch ------------------------------------------ */

/* Follows net's T = 0 branch through the tensions of c (ascending from 0),
 * prints lambda_min, the strain and snap-throughs per tension, runs the
 * jump detector on the T = 0 curve and compares its interval with the
 * finite-temperature jump r. */
static int zero_t_branch(const buckling_options *o, const shellbd_curve *c,
                         const shellbd_buckling_result *finite)
{
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_network_read(o->zero_t, &net, &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  size_t shell_beads = 0;
  for (size_t i = 0; i < net->n_beads; i++)
    shell_beads += net->species[i] == SHELLBD_SPECIES_SHELL;
  if ((double) shell_beads != c->beads) {
    printf("  T = 0: skipped: %s has %zu shell beads, this branch %g\n",
           o->zero_t, shell_beads, c->beads);
    shellbd_network_free(net);
    return CLI_EXIT_OK;
  }
  if (c->force[0] != 0.0) {
    printf("  T = 0: skipped: the branch does not start at F = 0\n");
    shellbd_network_free(net);
    return CLI_EXIT_OK;
  }
  const size_t n = c->n, dim = 3 * net->n_beads;
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  zp.descent = cli_auto_descent(net);
  shellbd_zerot *z = shellbd_zerot_alloc(net, &zp, &err);
  double *r = malloc(dim * sizeof *r);
  double *buf = malloc((4 * n + 2 * n * M) * sizeof *buf);
  int *snap = calloc(n, sizeof *snap);
  int rc = CLI_EXIT_OK;
  if (z == NULL)
    rc = cli_runtime_error(cmd, "--zero-t: %s", err.message);
  else if (r == NULL || buf == NULL || snap == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  double *strain = buf, *lambda = buf + n, *Lp = buf + 2 * n,
         *zero = buf + 3 * n, *modes = buf + 4 * n, *zmodes = modes + n * M;
  if (rc == CLI_EXIT_OK) {
    memcpy(r, net->r, dim * sizeof *r);
    shellbd_zerot_stats st;
    status = shellbd_zerot_steady_state(z, net, r, 0.0, &st, &err);
    if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "--zero-t: F = 0: %s", err.message);
  }
  double L0 = NAN;
  for (size_t j = 0; rc == CLI_EXIT_OK && j < n; j++) {
    shellbd_zerot_stats st;
    if (c->force[j] > 0.0) {
      status = shellbd_zerot_follow(z, net, r, j > 0 ? c->force[j - 1] : 0.0,
                                    c->force[j], &st, &err);
      if (status != SHELLBD_OK) {
        rc = cli_runtime_error(cmd, "--zero-t: F = %g: %s", c->force[j],
                               err.message);
        break;
      }
      snap[j] = st.method == SHELLBD_ZEROT_CVODE;
    }
    status = shellbd_zerot_lambda_min(z, net, r, c->force[j], &lambda[j], NULL,
                                      &err);
    if (status != SHELLBD_OK)
      lambda[j] = NAN;
    shellbd_observables obs;
    if (shellbd_observe(net, r, &obs) != SHELLBD_OK) {
      rc = cli_usage_error(cmd, "%s: no shell beads", o->zero_t);
      break;
    }
    if (j == 0)
      L0 = obs.extension;
    strain[j] = (obs.extension - L0) / L0;
    Lp[j] = obs.transverse;
    zero[j] = 0.0;
    for (int k = 0; k < M; k++) {
      modes[j * M + k] = obs.value[SHELLBD_OBS_F0 + k];
      zmodes[j * M + k] = 0.0;
    }
  }
  if (rc == CLI_EXIT_OK) {
    printf("  T = 0 branch of %s (%zu beads; continuation, shellbd/zerot.h):\n"
           "    %10s %12s %14s %s\n", o->zero_t, net->n_beads, "F (f0)",
           "strain", "lambda_min", "");
    for (size_t j = 0; j < n; j++)
      printf("    %10.6g %12.6g %14.6g %s\n", c->force[j], strain[j],
             lambda[j], snap[j] ? "snap-through from the previous tension"
                                : "");
    shellbd_buckling_curve bc = {
      .n = n, .force = c->force, .strain = strain, .strain_se = zero,
      .transverse = Lp, .transverse_se = zero, .modes = modes,
      .modes_se = zmodes
    };
    double *Fn = malloc(2 * n * M * sizeof *Fn);
    shellbd_buckling_result r0;
    if (Fn == NULL) {
      rc = cli_runtime_error(cmd, "out of memory");
    } else if (shellbd_buckling_normalise(&bc, Fn, Fn + n * M, &err)
                   != SHELLBD_OK
               || shellbd_buckling_detect(&bc, Fn, Fn + n * M, &o->p, &r0,
                                          &err) != SHELLBD_OK) {
      printf("  T = 0: no jump analysis: %s\n", err.message);
    } else {
      int same = r0.interval == finite->interval;
      int near = r0.interval + 1 == finite->interval
                 || finite->interval + 1 == r0.interval;
      printf("  T = 0 largest strain jump: F = %.6g..%.6g f0: %+.4g beyond "
             "the trend%s\n", r0.force_low, r0.force_high, r0.jump,
             snap[r0.interval + 1] ? " (a snap-through)" : "");
      printf("  T = 0 vs this curve: %s\n",
             same ? "the same interval of tensions"
             : near ? "adjacent intervals of tensions"
                    : "different intervals of tensions");
    }
    free(Fn);
  }
  free(snap);
  free(buf);
  free(r);
  shellbd_zerot_free(z);
  shellbd_network_free(net);
  return rc;
}

static int analyse_branch(const buckling_options *o, const shellbd_curve *c,
                          const shellbd_table *shells, double *Fn,
                          double *Fn_se, FILE *table)
{
  shellbd_buckling_curve bc = {
    .n = c->n, .force = c->force, .strain = c->strain,
    .strain_se = c->strain_se, .transverse = c->transverse,
    .transverse_se = c->transverse_se, .modes = c->modes,
    .modes_se = c->modes_se, .reference = c->modes0,
    .reference_se = c->modes0_se
  };
  shellbd_error err = { 0 };
  int status = shellbd_buckling_normalise(&bc, Fn, Fn_se, &err);
  if (status != SHELLBD_OK)
    return cli_usage_error(cmd, "%s:%zu: %s: %s", o->input, c->line[0],
                           c->label, err.message);
  shellbd_buckling_result r;
  status = shellbd_buckling_detect(&bc, Fn, Fn_se, &o->p, &r, &err);
  if (status != SHELLBD_OK)
    return cli_usage_error(cmd, "%s:%zu: %s: %s", o->input, c->line[0],
                           c->label, err.message);
  double strain_pse = NAN, transverse_pse = NAN;
  if (shells != NULL) {
    shellbd_curves_matrix ext, trans;
    shellbd_error read_err = { 0 };
    status = shellbd_curves_shells_matrix(shells, c, "extension", &ext,
                                          &read_err);
    int rc = cli_input_status(cmd, status, &read_err);
    if (rc != CLI_EXIT_OK)
      return rc;
    status = shellbd_curves_check_strain(o->shells, c, &ext, &read_err);
    if (status == SHELLBD_OK)
      status = shellbd_curves_shells_matrix(shells, c, "transverse", &trans,
                                            &read_err);
    rc = cli_input_status(cmd, status, &read_err);
    if (rc != CLI_EXIT_OK) {
      shellbd_curves_matrix_free(&ext);
      return rc;
    }
    double *scratch = malloc(ext.m * sizeof *scratch);
    if (scratch == NULL)
      rc = cli_runtime_error(cmd, "out of memory");
    else {
      strain_pse = paired_se(&r, &ext, 1, scratch);
      transverse_pse = paired_se(&r, &trans, 0, scratch);
    }
    free(scratch);
    shellbd_curves_matrix_free(&ext);
    shellbd_curves_matrix_free(&trans);
    if (rc != CLI_EXIT_OK)
      return rc;
  }
  printf("%s: %zu tensions %.6g..%.6g f0\n", c->label, c->n, c->force[0],
         c->force[c->n - 1]);
  printf("  largest strain jump: F = %.6g..%.6g f0 (at %.6g): %+.4g +- %.2g "
         "beyond the local trend (%.3g SE; step %+.4g)", r.force_low,
         r.force_high, r.force, r.jump, r.jump_se, r.significance, r.raw_jump);
  if (!isnan(strain_pse))
    printf(" [paired over shells: +- %.2g, %.3g SE]", strain_pse,
           r.jump / strain_pse);
  printf("\n  %s\n", r.significant ? "significant: a buckling jump"
                                   : "not significant: no clear jump");
  printf("  L_perp: %+.4g +- %.2g a beyond the trend (step %+.4g a)",
         r.transverse_change, r.transverse_change_se, r.transverse_raw);
  if (!isnan(transverse_pse))
    printf(" [paired: +- %.2g]", transverse_pse);
  printf("\n  F_0: %+.4g +- %.2g 1/a beyond the trend (step %+.4g)\n",
         r.mode_change[0], r.mode_change_se[0], r.mode_raw[0]);
  printf("  modes n >= 2 rising by > %g SE:", o->p.z);
  int any = 0;
  for (int k = 2; k < M; k++)
    if (r.rising & (1u << k)) {
      printf(" %d", k);
      any = 1;
    }
  printf("%s\n  changes F_n (1/a):", any ? "" : " none");
  for (int k = 0; k < M; k++)
    printf(" %d:%+.3g(%.2g)", k, r.mode_change[k], r.mode_change_se[k]);
  putchar('\n');
  if (o->zero_t != NULL) {
    int rc = zero_t_branch(o, c, &r);
    if (rc != CLI_EXIT_OK)
      return rc;
  }
  if (table != NULL)
    for (size_t j = 0; j < c->n; j++) {
      fprintf(table, "%.17g,%.17g,%.17g,%.17g,%s,%s,%.17g,%.17g,%.17g,%.17g,"
              "%.17g,%.17g,%.17g", c->beads, c->radius, c->kbond, c->kT,
              c->preset, c->direction[0] != '\0' ? c->direction : "up",
              c->force[j], c->strain[j], c->strain_se[j],
              c->transverse_strain[j], c->transverse_strain_se[j],
              c->transverse[j], c->transverse_se[j]);
      for (int k = 0; k < M; k++)
        fprintf(table, ",%.17g,%.17g", Fn[j * M + k], Fn_se[j * M + k]);
      fputc('\n', table);
    }
  return CLI_EXIT_OK;
}

int shellbd_cli_buckling(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  buckling_options o;
  int rc = parse_options(argc, argv, &o);
  if (rc != CLI_EXIT_OK) {
    free(command);
    return rc < 0 ? CLI_EXIT_OK : rc;
  }
  shellbd_curve_set *set = NULL;
  shellbd_error read_err = { 0 };
  rc = cli_input_status(cmd, shellbd_curves_read(o.input,
                                                 SHELLBD_CURVES_STRAIN
                                                 | SHELLBD_CURVES_SHAPE,
                                                 &set, &read_err),
                        &read_err);
  shellbd_table *shells = NULL;
  if (rc == CLI_EXIT_OK && o.shells != NULL)
    rc = cli_input_status(cmd, shellbd_curves_shells_read(o.shells, &shells,
                                                          &read_err),
                          &read_err);
  shellbd_output *out = NULL;
  FILE *table = NULL;
  if (rc == CLI_EXIT_OK && o.output != NULL) {
    rc = cli_open_output(cmd, "--output", o.output, &out);
    if (rc == CLI_EXIT_OK) {
      table = shellbd_output_stream(out);
      shellbd_meta *meta = shellbd_meta_alloc();
      int status = meta != NULL ? cli_meta_provenance(meta, command)
                                : SHELLBD_ENOMEM;
      if (status == SHELLBD_OK)
        status = shellbd_meta_set(meta, "input", o.input);
      if (status == SHELLBD_OK)
        status = shellbd_meta_set(meta, "modes", "F_n = f_n(F) / (L_perp(F) "
                                  "f_n(0)) (Eq. 8), 1/a; f_n(0) at F = 0 "
                                  "going up");
      if (status == SHELLBD_OK)
        status = cli_write_header(table, meta, NULL);
      shellbd_meta_free(meta);
      if (status != SHELLBD_OK)
        rc = cli_runtime_error(cmd, "out of memory");
      else {
        fprintf(table, "beads,radius,kbond,kT,preset,direction,force,strain,"
                "strain_se,transverse_strain,transverse_strain_se,transverse,"
                "transverse_se");
        for (int k = 0; k < M; k++)
          fprintf(table, ",F%d,F%d_se", k, k);
        fputc('\n', table);
      }
    }
  }
  for (size_t b = 0; rc == CLI_EXIT_OK && b < set->n; b++) {
    const shellbd_curve *c = &set->curve[b];
    double *Fn = malloc(2 * c->n * M * sizeof *Fn);
    if (Fn == NULL) {
      rc = cli_runtime_error(cmd, "out of memory");
      break;
    }
    rc = analyse_branch(&o, c, shells, Fn, Fn + c->n * M, table);
    free(Fn);
  }
  if (rc == CLI_EXIT_OK && out != NULL) {
    shellbd_error err = { 0 };
    int status = shellbd_output_commit(out, &err);
    out = NULL;
    if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "%s", err.message);
    else
      printf("wrote %s\n", o.output);
  }
  shellbd_output_abort(out);
  shellbd_table_free(shells);
  shellbd_curves_free(set);
  free(command);
  return rc;
}
