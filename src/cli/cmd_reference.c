/* cli/cmd_reference.c: `shellbd reference`, the reference data sets of
 * verify/reference/ (docs/validating.md, docs/formats.md):
 *
 *  forces NET --state SPEC ...   energy, every bead's force and a Hessian-
 *        vector product at given states, from the all-pairs sums of
 *        forces.h and hessian.h (no neighbour list: the reference).  States
 *        are deformations of the network's positions r0 (centroid c of all
 *        beads), each at a tension F:
 *          built@F        r = r0
 *          stretch:S@F    x = c_x + (1 + S)(x0 - c_x),
 *                         y = c_y + (y0 - c_y)/sqrt(1 + S), z likewise
 *          wave:A@F       x = x0 + A sin(3.1 y0 + 1.7 z0)
 *                         y = y0 + A sin(2.3 z0 + 1.3 x0)
 *                         z = z0 + A sin(2.9 x0 + 1.1 y0)
 *        and the vector of the product, for bead i (0-based),
 *          v_i = (sin(1.1 i + 0.3), sin(0.7 i + 1.2), sin(0.37 i + 2.1)).
 *        Both are formulas another implementation can evaluate; sin's
 *        last-bit differences between C libraries move the results by
 *        ~1e-16 relative, far inside the 1e-12 tolerance.
 *  tzero NET --tensions LIST      the T = 0 tension-extension curve along a
 *        stated path: the steady state of the gradient flow at F = 0 from
 *        the network's positions (zerot.h relax + Newton), then
 *        natural-parameter continuation in F (sub-steps <= 0.1 f0) through
 *        the listed tensions in increasing order.
 *  bd NET --kT T -o traj.csv     a short Euler-Maruyama trajectory (Eq. 2)
 *        from the network's positions under the documented counter-based
 *        noise (docs/model.md; stage 0, steps 0, 1, ...), positions at
 *        step 0, every --every steps and the last; --noise-output also
 *        writes the Philox words and Gaussians of the first --noise-steps
 *        steps.  Another implementation with the same noise follows the
 *        same trajectory up to round-off (docs/validating.md). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"
#include "validate.h"

static const char cmd[] = "reference";

#define MAX_STATES 16
#define MAX_TENSIONS 256

typedef struct {
  int deformation;
  double amplitude;   /* S or A; 0 for built */
  double tension;
  char text[64];
} state_spec;

static void print_help(void)
{
  printf(
      "usage: shellbd reference forces NET --state SPEC [--state ...] -o "
      "forces.csv\n"
      "                         [--energy-output energy.csv]\n"
      "       shellbd reference tzero NET --tensions LIST -o curve.csv\n"
      "                         [--save-states PREFIX] [--step S] "
      "[--force-tol T]\n"
      "\n"
      "forces: energy (f0 a), every bead's force (f0) and H v (f0/a * a) at\n"
      "  each state SPEC = DEFORMATION@F, DEFORMATION one of\n"
      "    built          the network's positions r0\n"
      "    stretch:S      x -> c + (1+S)(x - c), y, z -> c + (y - c)/sqrt(1+S)\n"
      "    wave:A         x += A sin(3.1 y + 1.7 z), y += A sin(2.3 z + 1.3 x),\n"
      "                   z += A sin(2.9 x + 1.1 y)   (of r0)\n"
      "  c: centroid of all beads; v_i = (sin(1.1 i + 0.3), sin(0.7 i + 1.2),\n"
      "  sin(0.37 i + 2.1)).  Columns state,bead,fx,fy,fz,hvx,hvy,hvz; the\n"
      "  energies (state,deformation,amplitude,tension,energy,energy_bond,\n"
      "  energy_repulsion,energy_load) go to --energy-output (default:\n"
      "  forces-energy.csv beside -o).\n"
      "tzero: steady state at F = 0 from r0, then continuation in F through\n"
      "  LIST (comma list or start:step:end, increasing, >= 0).  Columns\n"
      "  tension,extension,pole_distance,transverse_y,transverse_z,energy,\n"
      "  lambda_shape,unstable,residual,method.\n"
      "  --save-states PREFIX  each equilibrium as PREFIX-<k>.net\n"
      "  --step S              largest continuation sub-step, f0 (0.1)\n"
      "  --force-tol T         steady state: max |f_i| <= T, f0 (1e-9)\n"
      "       shellbd reference bd NET --kT T -o traj.csv [--steps M] [--every K]\n"
      "                         [--dt DT] [--drag Z] [--force F] [--seed S]\n"
      "                         [--skin S] [--noise-output noise.csv]\n"
      "                         [--noise-steps S]\n"
      "bd: M (1000) Euler-Maruyama steps of Eq. 2 from r0 under the counter-\n"
      "  based noise philox4x64-10 (docs/model.md; stage 0), dt (5e-4), drag\n"
      "  (1), F (0), seed (1), skin (0.3).  Columns step,bead,x,y,z at step 0,\n"
      "  every K (500) steps and the last.  --noise-output: step,bead,w0..w3\n"
      "  (the Philox words),xi_x,xi_y,xi_z of the first S (2) steps.\n");
}

/* ---- states ------------------------------------------------------------- */

static int parse_state(const char *text, state_spec *s)
{
  if (strlen(text) >= sizeof s->text)
    return cli_usage_error(cmd, "--state: expected DEFORMATION@TENSION, got "
                           "'%s'", text);
  snprintf(s->text, sizeof s->text, "%s", text);
  shellbd_state st;
  shellbd_error err = { 0 };
  if (shellbd_state_parse(text, &st, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "--state: %s", err.message);
  s->deformation = st.deformation;
  s->amplitude = st.amplitude;
  s->tension = st.tension;
  return CLI_EXIT_OK;
}

/* The formulas live in validate.c (shellbd_state_positions), shared with
 * `shellbd validate --init`. */
static void deform(const shellbd_network *net, const state_spec *s,
                   double *r)
{
  const shellbd_state st = { .deformation = s->deformation,
                             .amplitude = s->amplitude,
                             .tension = s->tension };
  shellbd_state_positions(net, &st, r);
}

static void product_vector(size_t n, double *v)
{
  shellbd_state_vector(n, v);
}

/* ---- output helpers ------------------------------------------------------- */

typedef struct {
  shellbd_meta *meta;
  const char *command;
} header_info;

static int default_sibling(const char *path, const char *suffix, char *buffer,
                           size_t size)
{
  size_t len = strlen(path);
  if (len > 4 && strcmp(path + len - 4, ".csv") == 0)
    len -= 4;
  int n = snprintf(buffer, size, "%.*s%s", (int) len, path, suffix);
  return n < 0 || (size_t) n >= size ? -1 : 0;
}

/* ---- forces ----------------------------------------------------------------- */

typedef struct {
  const char *network, *output, *energy_output;
  size_t n_states;
  state_spec states[MAX_STATES];
} forces_options;

enum { OPT_STATE = 256, OPT_ENERGY_OUTPUT, OPT_TENSIONS, OPT_SAVE_STATES,
       OPT_STEP, OPT_FORCE_TOL };

static int write_forces_meta(shellbd_meta *meta, const forces_options *o,
                             const char *command)
{
  int status = cli_meta_provenance(meta, command);
  /* Tolerances (docs/validating.md): a bead's force sums ~20 terms of at
   * most k c ~ 100 f0, so rounding in any order is below 20 * 1.1e-16 *
   * 2000 ~ 5e-12 f0: atol 1e-10 f0 leaves a factor 20; rtol 1e-12 for the
   * rest (the tolerance). */
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "compare.key", "state,bead");
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "compare.rtol", "1e-12");
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "compare.atol", "1e-10");
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "vector",
                              "v_i = (sin(1.1 i + 0.3), sin(0.7 i + 1.2), "
                              "sin(0.37 i + 2.1))");
  for (size_t k = 0; k < o->n_states && status == SHELLBD_OK; k++) {
    char key[32];
    snprintf(key, sizeof key, "state.%zu", k);
    status = shellbd_meta_set(meta, key, o->states[k].text);
  }
  return status;
}

static int forces_option(int c, const char *arg, void *context)
{
  forces_options *o = context;
  switch (c) {
  case 'o': o->output = arg; return CLI_EXIT_OK;
  case OPT_ENERGY_OUTPUT: o->energy_output = arg; return CLI_EXIT_OK;
  case OPT_STATE: {
    if (o->n_states == MAX_STATES)
      return cli_usage_error(cmd, "--state: at most %d states", MAX_STATES);
    int rc = parse_state(arg, &o->states[o->n_states]);
    if (rc == CLI_EXIT_OK)
      o->n_states++;
    return rc;
  }
  default: return CLI_EXIT_USAGE;
  }
}

static int run_forces(int argc, char **argv, const char *command)
{
  static const struct option options[] = {
    { "state", required_argument, NULL, OPT_STATE },
    { "energy-output", required_argument, NULL, OPT_ENERGY_OUTPUT },
    { "output", required_argument, NULL, 'o' },
    { "help", no_argument, NULL, 'h' },
    { NULL, 0, NULL, 0 }
  };
  forces_options o = { 0 };
  int rc = cli_parse_options(cmd, argc, argv, ":o:h", options, print_help,
                             forces_option, &o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "forces: missing the network file");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  o.network = argv[optind];
  if (o.n_states == 0)
    return cli_missing(cmd, "--state");
  if (o.output == NULL)
    return cli_missing(cmd, "-o");
  char energy_path[4096];
  if (o.energy_output == NULL) {
    if (default_sibling(o.output, "-energy.csv", energy_path,
                        sizeof energy_path) != 0)
      return cli_usage_error(cmd, "-o: path too long");
    o.energy_output = energy_path;
  }
  if (strcmp(o.energy_output, o.output) == 0)
    return cli_usage_error(cmd, "--energy-output: '%s' is also the -o file",
                           o.output);

  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_network_read(o.network, &net, &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  const size_t n = net->n_beads;
  double *r = malloc(3 * n * sizeof *r), *f = malloc(3 * n * sizeof *f);
  double *v = malloc(3 * n * sizeof *v), *hv = malloc(3 * n * sizeof *hv);
  shellbd_hessian *h = shellbd_hessian_alloc(n);
  shellbd_meta *meta = shellbd_meta_alloc();
  shellbd_output *out = NULL, *eout = NULL;
  rc = CLI_EXIT_OK;
  if (r == NULL || f == NULL || v == NULL || hv == NULL || h == NULL
      || meta == NULL || write_forces_meta(meta, &o, command) != SHELLBD_OK)
    rc = cli_runtime_error(cmd, "out of memory");
  if (rc == CLI_EXIT_OK)
    rc = cli_open_output(cmd, "-o", o.output, &out);
  if (rc == CLI_EXIT_OK)
    rc = cli_open_output(cmd, "--energy-output", o.energy_output, &eout);
  FILE *fs = out != NULL ? shellbd_output_stream(out) : NULL;
  FILE *es = eout != NULL ? shellbd_output_stream(eout) : NULL;
  int failed = 0;
  if (rc == CLI_EXIT_OK) {
    failed |= cli_write_header(fs, meta, net) != SHELLBD_OK;
    failed |= fputs("state,bead,fx,fy,fz,hvx,hvy,hvz\n", fs) < 0;
    shellbd_meta_set(meta, "compare.key", "state");
    failed |= cli_write_header(es, meta, net) != SHELLBD_OK;
    failed |= fputs("state,deformation,amplitude,tension,energy,energy_bond,"
                    "energy_repulsion,energy_load\n", es) < 0;
    product_vector(n, v);
  }
  for (size_t k = 0; k < o.n_states && rc == CLI_EXIT_OK && !failed; k++) {
    const state_spec *s = &o.states[k];
    deform(net, s, r);
    shellbd_energy e;
    status = shellbd_forces_compute(net, r, s->tension, NULL, f, &e);
    if (status == SHELLBD_OK)
      status = shellbd_hessian_compute(h, net, r, NULL, &err);
    if (status != SHELLBD_OK) {
      rc = cli_runtime_error(cmd, "state %s: %s", s->text,
                             err.message[0] ? err.message
                                            : shellbd_strerror(status));
      break;
    }
    shellbd_hessian_matvec(h, v, hv);
    for (size_t i = 0; i < n && !failed; i++)
      failed |= fprintf(fs, "%zu,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                        k, i, f[i], f[n + i], f[2 * n + i], hv[i], hv[n + i],
                        hv[2 * n + i]) < 0;
    failed |= fprintf(es, "%zu,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", k,
                      shellbd_state_name(s->deformation), s->amplitude, s->tension,
                      e.total, e.bond, e.repulsion, e.load) < 0;
  }
  if (rc == CLI_EXIT_OK && failed)
    rc = cli_runtime_error(cmd, "%s: write failed", o.output);
  if (rc == CLI_EXIT_OK && shellbd_output_commit(out, &err) != SHELLBD_OK) {
    out = NULL;
    rc = cli_runtime_error(cmd, "%s", err.message);
  } else if (rc == CLI_EXIT_OK) {
    out = NULL;
  }
  if (rc == CLI_EXIT_OK && shellbd_output_commit(eout, &err) != SHELLBD_OK) {
    eout = NULL;
    rc = cli_runtime_error(cmd, "%s", err.message);
  } else if (rc == CLI_EXIT_OK) {
    eout = NULL;
  }
  shellbd_output_abort(out);
  shellbd_output_abort(eout);
  if (rc == CLI_EXIT_OK)
    printf("%s forces: %zu states of %zu beads -> %s, %s\n", cmd, o.n_states,
           n, o.output, o.energy_output);
  shellbd_meta_free(meta);
  shellbd_hessian_free(h);
  free(r);
  free(f);
  free(v);
  free(hv);
  shellbd_network_free(net);
  return rc;
}

/* ---- tzero ------------------------------------------------------------------ */

static int save_state(const char *prefix, size_t k, const shellbd_network *net,
                      const double *r, double tension, const char *command)
{
  char path[4096];
  if (snprintf(path, sizeof path, "%s-%zu.net", prefix, k) >= (int) sizeof path)
    return cli_usage_error(cmd, "--save-states: path too long");
  shellbd_network *copy = shellbd_network_clone(net);
  if (copy == NULL)
    return cli_runtime_error(cmd, "out of memory");
  memcpy(copy->r, r, 3 * net->n_beads * sizeof *r);
  shellbd_error err = { 0 };
  int status = shellbd_meta_set_double(copy->meta, "tzero.tension", tension);
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(copy->meta, "tzero.command", command);
  if (status == SHELLBD_OK)
    status = shellbd_network_save(path, copy, &err);
  shellbd_network_free(copy);
  if (status != SHELLBD_OK)
    return cli_library_error(cmd, status, &err);
  return CLI_EXIT_OK;
}

typedef struct {
  const char *output, *prefix;
  double tensions[MAX_TENSIONS];
  size_t n_tensions;
  shellbd_zerot_params zp;
} tzero_options;

static int tzero_option(int c, const char *arg, void *context)
{
  tzero_options *o = context;
  switch (c) {
  case 'o': o->output = arg; return CLI_EXIT_OK;
  case OPT_SAVE_STATES: o->prefix = arg; return CLI_EXIT_OK;
  case OPT_TENSIONS:
    return cli_value_list(cmd, "--tensions", arg, o->tensions, MAX_TENSIONS,
                          &o->n_tensions);
  case OPT_STEP:
    return cli_positive_double(cmd, "--step", arg, &o->zp.max_tension_step);
  case OPT_FORCE_TOL:
    return cli_positive_double(cmd, "--force-tol", arg, &o->zp.force_tol);
  default: return CLI_EXIT_USAGE;
  }
}

static int run_tzero(int argc, char **argv, const char *command)
{
  static const struct option options[] = {
    { "tensions", required_argument, NULL, OPT_TENSIONS },
    { "save-states", required_argument, NULL, OPT_SAVE_STATES },
    { "step", required_argument, NULL, OPT_STEP },
    { "force-tol", required_argument, NULL, OPT_FORCE_TOL },
    { "output", required_argument, NULL, 'o' },
    { "help", no_argument, NULL, 'h' },
    { NULL, 0, NULL, 0 }
  };
  tzero_options o = { .output = NULL, .prefix = NULL, .n_tensions = 0 };
  shellbd_zerot_params_default(&o.zp);
  int rc = cli_parse_options(cmd, argc, argv, ":o:h", options, print_help,
                             tzero_option, &o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "tzero: missing the network file");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  const char *network = argv[optind];
  if (o.n_tensions == 0)
    return cli_missing(cmd, "--tensions");
  if (o.output == NULL)
    return cli_missing(cmd, "-o");
  for (size_t k = 0; k < o.n_tensions; k++)
    if (o.tensions[k] < 0.0 || (k > 0 && !(o.tensions[k] > o.tensions[k - 1])))
      return cli_usage_error(cmd, "--tensions: expected increasing values "
                             ">= 0 (the continuation path goes up)");
  shellbd_error err = { 0 };
  if (shellbd_zerot_params_check(&o.zp, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s", err.message);
  shellbd_network *net = NULL;
  int status = shellbd_network_read(network, &net, &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  const size_t n = net->n_beads;
  double *r = malloc(3 * n * sizeof *r);
  shellbd_meta *meta = shellbd_meta_alloc();
  shellbd_zerot *z = NULL;
  shellbd_output *out = NULL;
  if (r == NULL || meta == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  if (rc == CLI_EXIT_OK) {
    memcpy(r, net->r, 3 * n * sizeof *r);
    z = shellbd_zerot_alloc(net, &o.zp, &err);
    if (z == NULL)
      rc = cli_library_error(cmd, err.status ? err.status : SHELLBD_ENOMEM,
                             &err);
  }
  /* Tolerances (docs/validating.md): every state has max |f_i| <= force_tol
   * = 1e-9 f0, so its positions are within |f|_2 / lambda_shape <= sqrt(3N)
   * 1e-9 / lambda_shape ~ 1e-7 a of the exact balance for N = 250 and
   * lambda_shape ~ 0.3 f0/a; atol = rtol = 1e-6 keeps a factor 10.  The
   * solver's name, the residual and the rows after a snap-through (method
   * cvode: the state reached by the gradient flow, which another minimiser
   * may not reach) are not compared by default. */
  if (rc == CLI_EXIT_OK) {
    status = cli_meta_provenance(meta, command);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "compare.key", "tension");
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "compare.rtol", "1e-6");
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "compare.atol", "1e-6");
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "compare.ignore", "residual,method");
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "path",
                                "steady state of the gradient flow at F = 0 "
                                "from the network's positions, then "
                                "natural-parameter continuation in F");
    if (status == SHELLBD_OK)
      status = shellbd_meta_set_double(meta, "force_tol", o.zp.force_tol);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set_double(meta, "max_tension_step",
                                       o.zp.max_tension_step);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "sundials",
                                shellbd_zerot_sundials_version());
    if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "out of memory");
  }
  if (rc == CLI_EXIT_OK)
    rc = cli_open_output(cmd, "-o", o.output, &out);
  FILE *s = out != NULL ? shellbd_output_stream(out) : NULL;
  int failed = 0;
  if (rc == CLI_EXIT_OK) {
    failed |= cli_write_header(s, meta, net) != SHELLBD_OK;
    /* the tension, the extents of observe.h's table, the solver's */
    char header[1024];
    if (cli_observable_columns(header, sizeof header, "tension",
                               SHELLBD_OBS_TZERO, "energy,lambda_shape,"
                               "unstable,residual,method") != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "the column names exceed %zu bytes",
                             sizeof header);
    else
      failed |= fprintf(s, "%s\n", header) < 0;
  }
  double at = 0.0;
  shellbd_zerot_stats stats;
  if (rc == CLI_EXIT_OK) {
    status = shellbd_zerot_steady_state(z, net, r, 0.0, &stats, &err);
    if (status != SHELLBD_OK)
      rc = cli_library_error(cmd, status, &err);
  }
  for (size_t k = 0; k < o.n_tensions && rc == CLI_EXIT_OK && !failed; k++) {
    if (o.tensions[k] > at) {
      status = shellbd_zerot_follow(z, net, r, at, o.tensions[k], &stats, &err);
      if (status != SHELLBD_OK) {
        rc = cli_library_error(cmd, status, &err);
        break;
      }
      at = o.tensions[k];
    }
    shellbd_observables obs;
    double lambda = NAN;
    status = shellbd_observe(net, r, &obs);
    if (status == SHELLBD_OK)
      status = shellbd_zerot_lambda_rigid(z, net, r, SHELLBD_ROTATE_ALL, &lambda,
                                        NULL, &err);
    if (status != SHELLBD_OK) {
      rc = cli_library_error(cmd, status, &err);
      break;
    }
    failed |= fprintf(s, "%.17g,", o.tensions[k]) < 0
              || shellbd_observe_write(s, shellbd_observe_table(),
                                       SHELLBD_OBS_COUNT, SHELLBD_OBS_TZERO,
                                       obs.value) != SHELLBD_OK
              || fprintf(s, ",%.17g,%.17g,%d,%.17g,%s\n", stats.energy, lambda,
                         stats.unstable, stats.residual,
                         shellbd_zerot_method_name(stats.method)) < 0;
    if (o.prefix != NULL)
      rc = save_state(o.prefix, k, net, r, o.tensions[k], command);
  }
  if (rc == CLI_EXIT_OK && failed)
    rc = cli_runtime_error(cmd, "%s: write failed", o.output);
  if (rc == CLI_EXIT_OK) {
    status = shellbd_output_commit(out, &err);
    out = NULL;
    if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "%s", err.message);
  }
  shellbd_output_abort(out);
  if (rc == CLI_EXIT_OK)
    printf("%s tzero: %zu tensions -> %s\n", cmd, o.n_tensions, o.output);
  shellbd_zerot_free(z);
  shellbd_meta_free(meta);
  free(r);
  shellbd_network_free(net);
  return rc;
}

/* ---- bd: the same noise, the same trajectory ----------------------------- */

typedef struct {
  const char *network, *output, *noise_output;
  double kT, dt, drag, tension, skin;
  unsigned long seed, steps, every, noise_steps;
} bd_options;

enum { OPT_KT = 300, OPT_DT, OPT_DRAG, OPT_FORCE, OPT_SEED, OPT_STEPS,
       OPT_EVERY, OPT_NOISE_OUTPUT, OPT_NOISE_STEPS, OPT_SKIN };

static int write_snapshot(FILE *s, unsigned long step, const double *r,
                          size_t n)
{
  int failed = 0;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(s, "%lu,%zu,%.17g,%.17g,%.17g\n", step, i, r[i],
                      r[n + i], r[2 * n + i]) < 0;
  return failed;
}

/* The trajectory's sample callback: the snapshot of step `step` to the
 * stream of data; a failed write sets failed and stops the loop
 * (SHELLBD_EIO). */
typedef struct {
  FILE *stream;
  int failed;
} snapshot_writer;

static int snapshot_sample(void *data, const shellbd_network *net,
                           const double *r, unsigned long long step,
                           shellbd_error *err)
{
  (void) err;
  snapshot_writer *w = data;
  w->failed = write_snapshot(w->stream, (unsigned long) step, r, net->n_beads);
  return w->failed ? SHELLBD_EIO : SHELLBD_OK;
}

/* The words and Gaussians of steps 0 .. noise_steps - 1 (stage 0). */
static int write_noise(const bd_options *o, const shellbd_network *net,
                       const char *command)
{
  const size_t n = net->n_beads;
  shellbd_error err = { 0 };
  shellbd_noise *noise = shellbd_noise_alloc(SHELLBD_NOISE_PHILOX, o->seed,
                                             &err);
  double *xi = malloc(3 * n * sizeof *xi);
  shellbd_meta *meta = shellbd_meta_alloc();
  shellbd_output *out = NULL;
  int rc = CLI_EXIT_OK;
  if (noise == NULL || xi == NULL || meta == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  int status = SHELLBD_OK;
  if (rc == CLI_EXIT_OK) {
    status = cli_meta_provenance(meta, command);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "rng", SHELLBD_NOISE_PHILOX);
    if (status == SHELLBD_OK)
      status = shellbd_meta_setf(meta, "seed", "%lu", o->seed);
    if (status == SHELLBD_OK)
      status = shellbd_meta_setf(meta, "stream", "%u",
                                 (unsigned) SHELLBD_STREAM_BD_NOISE);
    if (status == SHELLBD_OK)
      status = shellbd_meta_setf(meta, "stage", "%u", SHELLBD_STAGE_PLAIN);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "layout",
                                "key = (seed, stream), counter = (bead, step, "
                                "stage, 0); w0..w3 = Philox4x64-10(counter, "
                                "key); xi as docs/model.md");
    if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "out of memory");
  }
  if (rc == CLI_EXIT_OK)
    rc = cli_open_output(cmd, "--noise-output", o->noise_output, &out);
  int failed = 0;
  if (rc == CLI_EXIT_OK) {
    FILE *s = shellbd_output_stream(out);
    failed |= cli_write_header(s, meta, NULL) != SHELLBD_OK;
    failed |= fputs("step,bead,w0,w1,w2,w3,xi_x,xi_y,xi_z\n", s) < 0;
    const uint64_t key[2] = { o->seed, SHELLBD_STREAM_BD_NOISE };
    for (unsigned long step = 0; step < o->noise_steps && !failed; step++) {
      shellbd_noise_gaussians(noise, SHELLBD_STAGE_PLAIN, step, n, xi);
      for (size_t i = 0; i < n && !failed; i++) {
        const uint64_t counter[4] = { i, step, SHELLBD_STAGE_PLAIN, 0 };
        uint64_t w[4];
        shellbd_noise_philox(key, counter, w);
        failed |= fprintf(s, "%lu,%zu,%llu,%llu,%llu,%llu,%.17g,%.17g,%.17g\n",
                          step, i, (unsigned long long) w[0],
                          (unsigned long long) w[1], (unsigned long long) w[2],
                          (unsigned long long) w[3], xi[i], xi[n + i],
                          xi[2 * n + i]) < 0;
      }
    }
    if (failed)
      rc = cli_runtime_error(cmd, "%s: write failed", o->noise_output);
  }
  if (rc == CLI_EXIT_OK) {
    status = shellbd_output_commit(out, &err);
    out = NULL;
    if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "%s", err.message);
  }
  shellbd_output_abort(out);
  shellbd_meta_free(meta);
  free(xi);
  shellbd_noise_free(noise);
  return rc;
}

static int bd_option(int c, const char *arg, void *context)
{
  bd_options *o = context;
  switch (c) {
  case 'o': o->output = arg; return CLI_EXIT_OK;
  case OPT_KT: return cli_nonnegative_double(cmd, "--kT", arg, &o->kT);
  case OPT_DT: return cli_positive_double(cmd, "--dt", arg, &o->dt);
  case OPT_DRAG: return cli_positive_double(cmd, "--drag", arg, &o->drag);
  case OPT_FORCE: return cli_finite_double(cmd, "--force", arg, &o->tension);
  case OPT_SEED: return cli_positive_ulong(cmd, "--seed", arg, &o->seed);
  case OPT_STEPS: return cli_positive_ulong(cmd, "--steps", arg, &o->steps);
  case OPT_EVERY: return cli_positive_ulong(cmd, "--every", arg, &o->every);
  case OPT_SKIN: return cli_nonnegative_double(cmd, "--skin", arg, &o->skin);
  case OPT_NOISE_OUTPUT: o->noise_output = arg; return CLI_EXIT_OK;
  case OPT_NOISE_STEPS:
    return cli_positive_ulong(cmd, "--noise-steps", arg, &o->noise_steps);
  default: return CLI_EXIT_USAGE;
  }
}

static int run_bd(int argc, char **argv, const char *command)
{
  static const struct option options[] = {
    { "kT", required_argument, NULL, OPT_KT },
    { "dt", required_argument, NULL, OPT_DT },
    { "drag", required_argument, NULL, OPT_DRAG },
    { "force", required_argument, NULL, OPT_FORCE },
    { "seed", required_argument, NULL, OPT_SEED },
    { "steps", required_argument, NULL, OPT_STEPS },
    { "every", required_argument, NULL, OPT_EVERY },
    { "skin", required_argument, NULL, OPT_SKIN },
    { "noise-output", required_argument, NULL, OPT_NOISE_OUTPUT },
    { "noise-steps", required_argument, NULL, OPT_NOISE_STEPS },
    { "output", required_argument, NULL, 'o' },
    { "help", no_argument, NULL, 'h' },
    { NULL, 0, NULL, 0 }
  };
  bd_options o = { .kT = NAN, .dt = SHELLBD_DT_DEFAULT, .drag = 1.0,
                   .tension = 0.0, .skin = 0.3, .seed = 1, .steps = 1000,
                   .every = 500, .noise_steps = 2 };
  int rc = cli_parse_options(cmd, argc, argv, ":o:h", options, print_help,
                             bd_option, &o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "bd: missing the network file");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  o.network = argv[optind];
  if (isnan(o.kT))
    return cli_missing(cmd, "--kT");
  if (o.output == NULL)
    return cli_missing(cmd, "-o");
  if (o.noise_output != NULL && strcmp(o.noise_output, o.output) == 0)
    return cli_usage_error(cmd, "--noise-output: '%s' is also the -o file",
                           o.output);
  shellbd_bd_params bp = { .dt = o.dt, .drag = o.drag, .kT = o.kT,
                           .tension = o.tension };
  shellbd_error err = { 0 };
  if (shellbd_bd_params_check(&bp, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s", err.message);
  shellbd_network *net = NULL;
  int status = shellbd_network_read(o.network, &net, &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  const size_t n = net->n_beads;
  double *r = malloc(3 * n * sizeof *r);
  shellbd_meta *meta = shellbd_meta_alloc();
  shellbd_bd *bd = NULL;
  shellbd_output *out = NULL;
  if (r == NULL || meta == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  if (rc == CLI_EXIT_OK) {
    memcpy(r, net->r, 3 * n * sizeof *r);
    bd = shellbd_bd_alloc(net, SHELLBD_NOISE_PHILOX, o.seed, o.skin, &err);
    if (bd == NULL)
      rc = cli_library_error(cmd, err.status ? err.status : SHELLBD_ENOMEM,
                             &err);
  }
  /* No compare.* tolerance: the bound on another implementation's
   * difference depends on the trajectory (round-off amplified by the
   * Hessian's negative part; docs/validating.md, tests/trajectory_numpy.py). */
  if (rc == CLI_EXIT_OK) {
    status = cli_meta_provenance(meta, command);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "scheme",
                                "r <- r + (f(r) / drag) dt + sqrt(2 kT dt / "
                                "drag) xi, f of Eq. 1 and the load");
    if (status == SHELLBD_OK)
      status = shellbd_meta_set(meta, "rng", SHELLBD_NOISE_PHILOX);
    if (status == SHELLBD_OK)
      status = shellbd_meta_setf(meta, "seed", "%lu", o.seed);
    if (status == SHELLBD_OK)
      status = shellbd_meta_setf(meta, "stage", "%u", SHELLBD_STAGE_PLAIN);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set_double(meta, "kT", o.kT);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set_double(meta, "drag", o.drag);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set_double(meta, "dt", o.dt);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set_double(meta, "tension", o.tension);
    if (status == SHELLBD_OK)
      status = shellbd_meta_setf(meta, "steps", "%lu", o.steps);
    if (status == SHELLBD_OK)
      status = shellbd_meta_set_double(meta, "skin", o.skin);
    if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "out of memory");
  }
  if (rc == CLI_EXIT_OK && o.noise_output != NULL)
    rc = write_noise(&o, net, command);
  if (rc == CLI_EXIT_OK)
    rc = cli_open_output(cmd, "-o", o.output, &out);
  FILE *s = out != NULL ? shellbd_output_stream(out) : NULL;
  int failed = 0;
  if (rc == CLI_EXIT_OK) {
    failed |= cli_write_header(s, meta, net) != SHELLBD_OK;
    failed |= fputs("step,bead,x,y,z\n", s) < 0;
    failed |= write_snapshot(s, 0, r, n);
  }
  if (rc == CLI_EXIT_OK && !failed) {
    /* the snapshots of steps every, 2 every, ...; then the last */
    const shellbd_trajectory_params tp = {
      .bd = bp, .first_step = 0, .steps = o.steps, .sample_steps = o.every,
      .sample_first = 0
    };
    snapshot_writer w = { s, 0 };
    status = shellbd_trajectory_run(bd, net, r, &tp, snapshot_sample, &w,
                                    NULL, &err);
    if (w.failed)
      failed = 1;
    else if (status != SHELLBD_OK)
      rc = cli_library_error(cmd, status, &err);
    else if (o.steps % o.every != 0)
      failed |= write_snapshot(s, o.steps, r, n);
  }
  if (rc == CLI_EXIT_OK && failed)
    rc = cli_runtime_error(cmd, "%s: write failed", o.output);
  if (rc == CLI_EXIT_OK) {
    status = shellbd_output_commit(out, &err);
    out = NULL;
    if (status != SHELLBD_OK)
      rc = cli_runtime_error(cmd, "%s", err.message);
  }
  shellbd_output_abort(out);
  if (rc == CLI_EXIT_OK)
    printf("%s bd: %lu steps at kT = %g -> %s\n", cmd, o.steps, o.kT,
           o.output);
  shellbd_bd_free(bd);
  shellbd_meta_free(meta);
  free(r);
  shellbd_network_free(net);
  return rc;
}

int shellbd_cli_reference(int argc, char **argv)
{
  if (argc < 2) {
    return cli_usage_error(cmd, "expected 'forces', 'tzero' or 'bd' (see "
                           "'shellbd reference --help')");
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    print_help();
    return CLI_EXIT_OK;
  }
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  int rc;
  if (strcmp(argv[1], "forces") == 0)
    rc = run_forces(argc - 1, argv + 1, command);
  else if (strcmp(argv[1], "tzero") == 0)
    rc = run_tzero(argc - 1, argv + 1, command);
  else if (strcmp(argv[1], "bd") == 0)
    rc = run_bd(argc - 1, argv + 1, command);
  else
    rc = cli_usage_error(cmd, "'%s': expected 'forces', 'tzero' or 'bd'",
                         argv[1]);
  free(command);
  return rc < 0 ? CLI_EXIT_OK : rc;
}
