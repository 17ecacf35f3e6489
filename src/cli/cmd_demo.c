/* cli/cmd_demo.c: `shellbd demo`, the tension-strain relation of Fig. 1 A
 * in miniature, on built-in defaults and without writing anything: build
 * one shell of N = 250 beads with the paper's parameters at surface density
 * sigma = N / R^2 = 20, then for each tension F run Brownian dynamics
 * (paper preset: drag 1, kT) from the built state and report
 *   L(F)   = time average of the extension over the second half of the run,
 *   strain = (L(F) - L(0)) / L(0).
 * The paper's production protocol (a zero-temperature stage, tau_sim >=
 * 7500, 11 shells) is far longer; this is a quick look, not a result. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"

static const char cmd[] = "demo";

/* Defaults.  sigma = N / R^2 = 20 as in the paper (N = 1000, R = sqrt 50).
 * With these the whole demo (build + six runs of 200,000 steps) took 20-24 s
 * on one core when measured, inside the two-minute budget of the
 * quickstart, so the run time was not shortened. */
static const size_t default_beads = 250;
static const double default_sigma = 20.0;
static const unsigned long default_seed = 1;
static const double default_kT = 1e-3;       /* f0 a */
static const double default_time = 100.0;    /* tau per tension */
static const double sample_every = 1.0;      /* tau */
static const double skin = 0.3;              /* a, as for `run` */
static const char default_forces[] = "0,2,4,6,8,10";

typedef struct {
  size_t beads;
  double radius;          /* NAN: sqrt(N / sigma) */
  unsigned long seed;
  double kT, time;
  const char *forces_text;
  double *forces;         /* owned */
  size_t n_forces;
  const char *output;
} demo_options;

enum { OPT_BEADS = 256, OPT_RADIUS, OPT_SEED, OPT_KT, OPT_TIME, OPT_FORCES };

static const struct option long_options[] = {
  { "beads", required_argument, NULL, OPT_BEADS },
  { "radius", required_argument, NULL, OPT_RADIUS },
  { "seed", required_argument, NULL, OPT_SEED },
  { "kT", required_argument, NULL, OPT_KT },
  { "time", required_argument, NULL, OPT_TIME },
  { "forces", required_argument, NULL, OPT_FORCES },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(void)
{
  printf("usage: shellbd demo [options]\n"
         "\n"
         "Builds one shell (paper defaults) and prints its tension-strain "
         "table:\nBrownian dynamics (paper preset: drag 1, kT) from the built "
         "state at each\ntension, extension averaged over the second half "
         "of each run (sampled\nevery %g).  Lengths in a, forces in f0, "
         "time in tau.  Writes nothing\nunless -o is given.\n"
         "\n"
         "  --beads N          number of beads (default %zu)\n"
         "  --radius R         shell radius, a (default sqrt(N/%g))\n"
         "  --seed S           seed of the build; runs use seeds derived "
         "from it\n"
         "                     (default %lu)\n"
         "  --kT T             temperature, f0 a (default %g)\n"
         "  --time t           duration of each run, tau (default %g)\n"
         "  --forces LIST      comma-separated tensions, f0, must include 0\n"
         "                     (default %s)\n"
         "  -o, --output FILE  also write the table as CSV (default: none)\n"
         "  -h, --help         this help\n",
         sample_every, default_beads, default_sigma, default_seed,
         default_kT, default_time, default_forces);
}

/* "0,2,4" -> {0, 2, 4}; every item a finite number; 0 must be present
 * (the reference of the strain). */
static int parse_forces(demo_options *o)
{
  const char *text = o->forces_text;
  size_t n = 1;
  for (const char *p = text; *p != '\0'; p++)
    n += *p == ',';
  o->forces = malloc(n * sizeof *o->forces);
  char *copy = malloc(strlen(text) + 1);
  if (o->forces == NULL || copy == NULL) {
    free(copy);
    return cli_runtime_error(cmd, "out of memory");
  }
  strcpy(copy, text);
  int rc = CLI_EXIT_OK, has_zero = 0;
  char *item = copy;
  for (size_t k = 0; k < n && rc == CLI_EXIT_OK; k++) {
    char *comma = strchr(item, ',');
    if (comma != NULL)
      *comma = '\0';
    if (shellbd_parse_double(item, &o->forces[k]) != SHELLBD_OK)
      rc = cli_usage_error(cmd, "--forces: item %zu: expected a finite "
                           "number, got '%s'", k + 1, item);
    else
      has_zero |= o->forces[k] == 0.0;
    if (comma != NULL)
      item = comma + 1;
  }
  free(copy);
  o->n_forces = n;
  if (rc == CLI_EXIT_OK && !has_zero)
    rc = cli_usage_error(cmd, "--forces: '%s' lacks 0, the reference L(0) "
                         "of the strain", text);
  return rc;
}

static int parse_option(int c, const char *arg, void *context)
{
  demo_options *o = context;
  switch (c) {
  case OPT_BEADS: return cli_positive_size(cmd, "--beads", arg, &o->beads);
  case OPT_RADIUS:
    return cli_positive_double(cmd, "--radius", arg, &o->radius);
  case OPT_SEED: return cli_positive_ulong(cmd, "--seed", arg, &o->seed);
  case OPT_KT: return cli_nonnegative_double(cmd, "--kT", arg, &o->kT);
  case OPT_TIME: return cli_positive_double(cmd, "--time", arg, &o->time);
  case OPT_FORCES: o->forces_text = arg; return CLI_EXIT_OK;
  case 'o': o->output = arg; return CLI_EXIT_OK;
  default: return CLI_EXIT_USAGE;
  }
}

/* Returns CLI_EXIT_HELP after --help, else an exit status. */
static int parse_options(int argc, char **argv, demo_options *o)
{
  *o = (demo_options) {
    .beads = default_beads, .radius = NAN, .seed = default_seed,
    .kT = default_kT, .time = default_time, .forces_text = default_forces,
    .forces = NULL, .n_forces = 0, .output = NULL
  };
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 0);
  if (rc == CLI_EXIT_OK)
    rc = parse_forces(o);
  if (isnan(o->radius))
    o->radius = sqrt((double) o->beads / default_sigma);
  return rc;
}

/* The build and the per-tension trajectory, checked before any work. */
typedef struct {
  shellbd_build_params build;
  cli_trajectory_params traj;   /* tension and seed set per run */
  shellbd_stage stage;
} demo_plan;

static int plan_demo(const demo_options *o, demo_plan *plan)
{
  shellbd_build_params_default(&plan->build);
  plan->build.beads = o->beads;
  plan->build.radius = o->radius;
  plan->build.seed = o->seed;
  if (o->beads < (size_t) plan->build.z + 1)
    return cli_usage_error(cmd, "--beads: %zu beads are too few for z = %d "
                           "(at least %d needed)", o->beads, plan->build.z,
                           plan->build.z + 1);
  shellbd_error err = { 0 };
  int status = shellbd_build_params_check(&plan->build, &err);
  if (status != SHELLBD_OK)
    return cli_library_error(cmd, status, &err);
  plan->stage = shellbd_preset_sim_stage(SHELLBD_PRESET_PAPER, o->kT);
  cli_trajectory_params *t = &plan->traj;
  t->bd = (shellbd_bd_params) { .dt = SHELLBD_DT_DEFAULT,
                                .drag = plan->stage.drag,
                                .kT = plan->stage.kT, .tension = 0.0 };
  t->rng = SHELLBD_RNG_DEFAULT;
  t->seed = o->seed;
  t->skin = skin;
  status = shellbd_bd_params_check(&t->bd, &err);
  if (status != SHELLBD_OK)
    return cli_library_error(cmd, status, &err);
  int rc = cli_step_count(cmd, "--time", o->time, t->bd.dt, 0, &t->steps);
  if (rc == CLI_EXIT_OK)
    rc = cli_step_count(cmd, "--time", sample_every, t->bd.dt, 1,
                        &t->sample_steps);
  if (rc == CLI_EXIT_OK && o->output != NULL)
    rc = cli_check_output(cmd, "-o", o->output);
  return rc;
}

/* Mean extension over the second half of one run's samples. */
typedef struct {
  unsigned long long index, first_averaged, averaged;
  double sum;
} extension_mean;

static int accumulate(void *context, const shellbd_network *net,
                      const cli_sample *s, shellbd_error *err)
{
  (void) net;
  (void) err;
  extension_mean *m = context;
  if (m->index++ >= m->first_averaged) {
    m->sum += s->obs.extension;
    m->averaged++;
  }
  return SHELLBD_OK;
}

typedef struct {
  double tension, mean_extension, strain;
  unsigned long long samples;
} demo_row;

/* One run at tension F from the built state, with a seed derived from the
 * demo's seed and F, so that each tension's noise is its own stream. */
static int run_tension(const shellbd_network *net, const demo_plan *plan,
                       double tension, double *r, demo_row *row)
{
  cli_trajectory_params t = plan->traj;
  t.bd.tension = tension;
  char key[64];
  snprintf(key, sizeof key, "demo/tension=%.17g", tension);
  t.seed = shellbd_seed_for_gsl(shellbd_seed_derive(plan->traj.seed, key));
  extension_mean m = { 0, cli_sample_count(&t) / 2, 0, 0.0 };
  memcpy(r, net->r, 3 * net->n_beads * sizeof *r);
  shellbd_error err = { 0 };
  int status = cli_trajectory(net, r, &t, accumulate, &m, &err);
  if (status != SHELLBD_OK)
    return cli_runtime_error(cmd, "tension %g: %s", tension, err.message);
  row->tension = tension;
  row->mean_extension = m.sum / (double) m.averaged;
  row->samples = m.averaged;
  return CLI_EXIT_OK;
}

static void print_title(const demo_options *o, const demo_plan *plan)
{
  printf("shellbd demo: tension-strain relation of one shell (Fig. 1 A in "
         "miniature)\n"
         "N = %zu beads, R = %.4g (sigma = N/R^2 = %.4g); paper preset: "
         "drag %g, kT %g\n"
         "each tension F: BD from the built state for t = %g (dt = %g), "
         "sampled every %g;\n"
         "mean_extension L(F): mean over the second half; "
         "strain = (L(F) - L(0)) / L(0)\n"
         "units: lengths in bead diameters a, forces in f0, time in tau\n",
         o->beads, o->radius, (double) o->beads / (o->radius * o->radius),
         plan->stage.drag, plan->stage.kT, o->time, plan->traj.bd.dt,
         sample_every);
}

static int build(const demo_plan *plan, const char *command,
                 shellbd_network **net)
{
  int rc = cli_build_network(cmd, &plan->build, SHELLBD_PRESET_PAPER, command,
                             net);
  if (rc != CLI_EXIT_OK)
    return rc;
  printf("shell: ");
  if (cli_print_network_summary(stdout, *net) == SHELLBD_ENOMEM)
    return cli_runtime_error(cmd, "out of memory");
  printf("\n\n%8s  %14s  %10s  %7s\n", "tension", "mean_extension", "strain",
         "samples");
  return fflush(stdout) == 0 ? CLI_EXIT_OK
                             : cli_runtime_error(cmd, "standard output: "
                                                 "write failed");
}

/* The zero-tension run first (it defines L(0)), then the other tensions
 * as listed; rows[] is in that order.  Rows are printed as they finish, so
 * a reader sees progress. */
static int run_table(const demo_options *o, const demo_plan *plan,
                     const shellbd_network *net, demo_row *rows)
{
  double *r = malloc(3 * net->n_beads * sizeof *r);
  if (r == NULL)
    return cli_runtime_error(cmd, "out of memory");
  size_t zero = 0;
  while (o->forces[zero] != 0.0)
    zero++;
  int rc = CLI_EXIT_OK;
  for (size_t k = 0; k < o->n_forces && rc == CLI_EXIT_OK; k++) {
    /* run k >= 1 is list item k - 1 before the zero, item k after it */
    double tension = k == 0 ? 0.0 : o->forces[k - 1 < zero ? k - 1 : k];
    rc = run_tension(net, plan, tension, r, &rows[k]);
    if (rc != CLI_EXIT_OK)
      break;
    rows[k].strain = (rows[k].mean_extension - rows[0].mean_extension)
                     / rows[0].mean_extension;
    printf("%8.4g  %14.6f  %10.6f  %7llu\n", rows[k].tension,
           rows[k].mean_extension, rows[k].strain, rows[k].samples);
    fflush(stdout);
  }
  free(r);
  return rc;
}

static int write_csv(const demo_options *o, const demo_plan *plan,
                     const char *command, const shellbd_network *net,
                     const demo_row *rows)
{
  shellbd_meta *m = shellbd_meta_alloc();
  int s = m == NULL ? SHELLBD_ENOMEM : cli_meta_provenance(m, command);
  if (!s) s = shellbd_meta_set(m, "preset", "paper");
  if (!s) s = shellbd_meta_setf(m, "beads", "%zu", o->beads);
  if (!s) s = shellbd_meta_set_double(m, "radius", o->radius);
  if (!s) s = shellbd_meta_setf(m, "seed", "%lu", o->seed);
  if (!s) s = shellbd_meta_set_double(m, "kT", o->kT);
  if (!s) s = shellbd_meta_set_double(m, "drag", plan->traj.bd.drag);
  if (!s) s = shellbd_meta_set_double(m, "kT_eff", plan->traj.bd.kT);
  if (!s) s = shellbd_meta_set_double(m, "time", o->time);
  if (!s) s = shellbd_meta_set_double(m, "dt", plan->traj.bd.dt);
  if (!s) s = shellbd_meta_setf(m, "steps", "%llu", plan->traj.steps);
  if (!s) s = shellbd_meta_setf(m, "sample_steps", "%llu",
                                plan->traj.sample_steps);
  if (!s) s = shellbd_meta_set(m, "rng", plan->traj.rng);
  if (!s) s = shellbd_meta_set_double(m, "skin", plan->traj.skin);
  if (!s) s = shellbd_meta_set(m, "seeds", "derived: shellbd_seed_derive("
                               "seed, \"demo/tension=<F>\")");
  if (!s) s = shellbd_meta_set(m, "units", "length a, force f0, time tau");
  if (s != SHELLBD_OK) {
    shellbd_meta_free(m);
    return cli_runtime_error(cmd, "out of memory");
  }
  shellbd_output *out;
  int rc = cli_open_output(cmd, "-o", o->output, &out);
  if (rc != CLI_EXIT_OK) {
    shellbd_meta_free(m);
    return rc;
  }
  FILE *f = shellbd_output_stream(out);
  /* Row errors show in ferror(f), which commit checks. */
  cli_write_header(f, m, net);
  fprintf(f, "tension,mean_extension,strain,samples\n");
  for (size_t k = 0; k < o->n_forces; k++)
    fprintf(f, "%.17g,%.17g,%.17g,%llu\n", rows[k].tension,
            rows[k].mean_extension, rows[k].strain, rows[k].samples);
  shellbd_meta_free(m);
  shellbd_error err = { 0 };
  if (shellbd_output_commit(out, &err) != SHELLBD_OK)
    return cli_runtime_error(cmd, "-o: %s", err.message);
  return CLI_EXIT_OK;
}

static int execute(const demo_options *o, const demo_plan *plan,
                   const char *command)
{
  demo_row *rows = calloc(o->n_forces, sizeof *rows);
  if (rows == NULL)
    return cli_runtime_error(cmd, "out of memory");
  print_title(o, plan);
  shellbd_network *net = NULL;
  int rc = build(plan, command, &net);
  if (rc == CLI_EXIT_OK)
    rc = run_table(o, plan, net, rows);
  if (rc == CLI_EXIT_OK && o->output != NULL)
    rc = write_csv(o, plan, command, net, rows);
  shellbd_network_free(net);
  free(rows);
  return rc;
}

int shellbd_cli_demo(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  demo_options o;
  demo_plan plan;
  int rc = parse_options(argc, argv, &o);
  if (rc == CLI_EXIT_OK)
    rc = plan_demo(&o, &plan);
  if (rc == CLI_EXIT_OK)
    rc = execute(&o, &plan, command);
  free(o.forces);
  free(command);
  return rc < 0 ? CLI_EXIT_OK : rc;
}
