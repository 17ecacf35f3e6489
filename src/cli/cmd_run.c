/* cli/cmd_run.c: `shellbd run`, Brownian dynamics of a shell held at
 * tension F (Eq. 2 with the pole load of the Methods),
 *   r <- r + (f(r) / zeta) dt + sqrt(2 kT_eff dt / zeta) xi,
 * integrated by shellbd_bd_step with the textbook (zeta, kT_eff) of the
 * chosen preset's finite-temperature stage (shellbd/preset.h), sampled with
 * shellbd_observe into a CSV time series with a provenance header, and
 * optionally the final state (a network file) and an extended-XYZ
 * trajectory.  Every output is atomic: after any failure none is left. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"

static const char cmd[] = "run";

/* Defaults of the options that have one. */
static const double default_sample_every = 1.0;  /* tau */
static const double default_skin = SHELLBD_SKIN_AUTO; /* a */
static const unsigned long default_seed = 1;

typedef struct {
  const char *network;
  /* NAN marks an option not given: the parsers never return NaN. */
  double tension, kT, drag, time;
  double dt, sample_every, skin;
  /* the zero-temperature stage before the run (Methods): 0 = none */
  double tau_zero, drag_zero, kT_zero;
  int zero_solver;
  /* textbook time (docs/protocol.md): drag 1 over time / zeta */
  int textbook;
  double textbook_dt, textbook_drift;
  unsigned long seed;
  int preset;
  const char *rng;
  const char *output, *final, *xyz;
} run_options;

enum {
  OPT_FORCE = 256, OPT_KT, OPT_DRAG, OPT_TIME, OPT_DT, OPT_SEED,
  OPT_SAMPLE_EVERY, OPT_PRESET, OPT_RNG, OPT_SKIN, OPT_FINAL, OPT_XYZ,
  OPT_TAU_ZERO, OPT_ZERO_STAGE, OPT_DRAG_ZERO, OPT_KT_ZERO, OPT_TEXTBOOK,
  OPT_TEXTBOOK_DT, OPT_TEXTBOOK_DRIFT
};

static const struct option long_options[] = {
  { "force", required_argument, NULL, OPT_FORCE },
  { "kT", required_argument, NULL, OPT_KT },
  { "drag", required_argument, NULL, OPT_DRAG },
  { "time", required_argument, NULL, OPT_TIME },
  { "dt", required_argument, NULL, OPT_DT },
  { "seed", required_argument, NULL, OPT_SEED },
  { "sample-every", required_argument, NULL, OPT_SAMPLE_EVERY },
  { "preset", required_argument, NULL, OPT_PRESET },
  { "rng", required_argument, NULL, OPT_RNG },
  { "skin", required_argument, NULL, OPT_SKIN },
  { "output", required_argument, NULL, 'o' },
  { "final", required_argument, NULL, OPT_FINAL },
  { "xyz", required_argument, NULL, OPT_XYZ },
  { "tau-zero", required_argument, NULL, OPT_TAU_ZERO },
  { "zero-t-stage", required_argument, NULL, OPT_ZERO_STAGE },
  { "drag-zero", required_argument, NULL, OPT_DRAG_ZERO },
  { "kT-zero", required_argument, NULL, OPT_KT_ZERO },
  { "textbook-time", no_argument, NULL, OPT_TEXTBOOK },
  { "textbook-dt", required_argument, NULL, OPT_TEXTBOOK_DT },
  { "textbook-drift", required_argument, NULL, OPT_TEXTBOOK_DRIFT },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

/* The series' columns: the time, the per-configuration observables of
 * observe.h's table, the energy. */
static int columns(char *buffer, size_t size)
{
  return cli_observable_columns(buffer, size, "time", SHELLBD_OBS_FRAME,
                                "energy");
}

static void print_help(void)
{
  char header[1024];
  (void) columns(header, sizeof header);
  printf("usage: shellbd run shell.net --force F --kT T --time t "
         "-o series.csv [options]\n"
         "\n"
         "Brownian dynamics (Euler-Maruyama, Eq. 2) of the shell with "
         "tension F on\nits two poles, sampled every --sample-every.  "
         "Lengths in a, forces in f0,\ntime in tau, energies in f0 a.\n"
         "\n"
         "  --force F           tension on each pole, f0 (required)\n"
         "  --kT T              temperature, f0 a (required; > 0 for "
         "authors-code)\n"
         "  --drag Z            drag zeta, overrides the preset's "
         "(default: preset)\n"
         "  --time t            duration, tau (required)\n"
         "  --dt DT             time step, tau (default %g)\n"
         "  --seed S            seed of the noise, > 0 (default %lu)\n"
         "  --sample-every t    sampling interval, tau, rounded to whole "
         "steps\n"
         "                      (default %g)\n"
         "  --preset P          paper (drag 1, kT) | authors-code (drag 1/kT,"
         "\n"
         "                      kT_eff 1) (default paper)\n"
         "  --rng NAME          noise generator: %s (default, counter-based)\n"
         "                      or a GSL generator (mt19937, taus2, ...)\n"
         "  --skin S|auto       neighbour-list skin, a (default auto: 30 rms\n"
         "                      displacements per step, within [0.3, 1])\n"
         "  -o, --output FILE   CSV time series to write (required)\n"
         "  --final FILE        also write the final state as a network "
         "(default: none)\n"
         "  --xyz FILE          also write an extended-XYZ trajectory "
         "(default: none)\n"
         "  --tau-zero T        first a zero-temperature stage of length T "
         "(Methods;\n"
         "                      default 0: none), at the preset's zero "
         "stage\n"
         "  --zero-t-stage S    euler (default) | solver: the SUNDIALS "
         "steady state\n"
         "                      instead of the Euler zero stage\n"
         "  --drag-zero Z, --kT-zero T   override the preset's zero stage\n"
         "  --textbook-time     integrate the run (drag zeta != 1, e.g. authors-code's\n"
         "                      1/kT) at drag 1 over time/zeta: the same process\n"
         "                      (Euler-Maruyama sees dt/zeta only) at a coarser step;\n"
         "                      times written in the preset's tau (docs/protocol.md)\n"
         "  --textbook-dt DT    its largest step, tau' (default 5e-4; --dt is unused)\n"
         "  --textbook-drift D  and |F| dt' <= D, a (default 0.05)\n"
         "  -h, --help          this help\n"
         "\n"
         "columns: %s\n",
         SHELLBD_DT_DEFAULT, default_seed, default_sample_every,
         SHELLBD_NOISE_PHILOX, header);
}

static int parse_option(int c, const char *arg, void *context)
{
  run_options *o = context;
  switch (c) {
  case OPT_FORCE: return cli_finite_double(cmd, "--force", arg, &o->tension);
  case OPT_KT: return cli_nonnegative_double(cmd, "--kT", arg, &o->kT);
  case OPT_DRAG: return cli_positive_double(cmd, "--drag", arg, &o->drag);
  case OPT_TIME: return cli_positive_double(cmd, "--time", arg, &o->time);
  case OPT_DT: return cli_positive_double(cmd, "--dt", arg, &o->dt);
  case OPT_SEED: return cli_positive_ulong(cmd, "--seed", arg, &o->seed);
  case OPT_SAMPLE_EVERY:
    return cli_positive_double(cmd, "--sample-every", arg,
                               &o->sample_every);
  case OPT_PRESET: return cli_preset(cmd, "--preset", arg, &o->preset);
  case OPT_RNG: o->rng = arg; return CLI_EXIT_OK;
  case OPT_SKIN: return cli_skin(cmd, "--skin", arg, &o->skin);
  case 'o': o->output = arg; return CLI_EXIT_OK;
  case OPT_FINAL: o->final = arg; return CLI_EXIT_OK;
  case OPT_XYZ: o->xyz = arg; return CLI_EXIT_OK;
  case OPT_TAU_ZERO:
    return cli_nonnegative_double(cmd, "--tau-zero", arg, &o->tau_zero);
  case OPT_DRAG_ZERO:
    return cli_positive_double(cmd, "--drag-zero", arg, &o->drag_zero);
  case OPT_KT_ZERO:
    return cli_nonnegative_double(cmd, "--kT-zero", arg, &o->kT_zero);
  case OPT_TEXTBOOK: o->textbook = 1; return CLI_EXIT_OK;
  case OPT_TEXTBOOK_DT:
    return cli_positive_double(cmd, "--textbook-dt", arg, &o->textbook_dt);
  case OPT_TEXTBOOK_DRIFT:
    return cli_positive_double(cmd, "--textbook-drift", arg,
                               &o->textbook_drift);
  case OPT_ZERO_STAGE:
    if (strcmp(arg, "euler") == 0)
      o->zero_solver = 0;
    else if (strcmp(arg, "solver") == 0)
      o->zero_solver = 1;
    else
      return cli_usage_error(cmd, "--zero-t-stage: expected 'euler' or "
                             "'solver', got '%s'", arg);
    return CLI_EXIT_OK;
  default: return CLI_EXIT_USAGE;
  }
}

/* Returns CLI_EXIT_HELP after --help, else an exit status. */
static int parse_options(int argc, char **argv, run_options *o)
{
  *o = (run_options) {
    .network = NULL, .tension = NAN, .kT = NAN, .drag = NAN, .time = NAN,
    .dt = SHELLBD_DT_DEFAULT, .sample_every = default_sample_every,
    .skin = default_skin, .seed = default_seed,
    .preset = SHELLBD_PRESET_PAPER, .rng = SHELLBD_NOISE_DEFAULT,
    .output = NULL, .final = NULL, .xyz = NULL,
    .tau_zero = 0, .drag_zero = 0, .kT_zero = -1, .zero_solver = 0,
    .textbook = 0, .textbook_dt = 5e-4, .textbook_drift = 0.05
  };
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the network file (see 'shellbd run "
                           "--help')");
  o->network = argv[optind];
  return cli_no_extra_arguments(cmd, argc, argv, optind, 1);
}

/* What the options imply: the textbook stage and the step counts. */
typedef struct {
  shellbd_stage stage;            /* the preset's, before --drag */
  cli_trajectory_params traj;
  int has_zero_stage;
  shellbd_protocol_params zero;   /* the zero-temperature stage alone */
  double time_factor;             /* preset's tau per integrated tau (zeta
                                     under --textbook-time, else 1) */
} run_plan;

static int check_required(const run_options *o)
{
  if (isnan(o->tension))
    return cli_missing(cmd, "--force");
  if (isnan(o->kT))
    return cli_missing(cmd, "--kT");
  if (isnan(o->time))
    return cli_missing(cmd, "--time");
  if (o->output == NULL)
    return cli_missing(cmd, "-o");
  return CLI_EXIT_OK;
}

static int check_distinct_outputs(const run_options *o)
{
  if (o->final != NULL && strcmp(o->final, o->output) == 0)
    return cli_usage_error(cmd, "--final: '%s' is also the -o file",
                           o->final);
  if (o->xyz != NULL && strcmp(o->xyz, o->output) == 0)
    return cli_usage_error(cmd, "--xyz: '%s' is also the -o file", o->xyz);
  if (o->xyz != NULL && o->final != NULL && strcmp(o->xyz, o->final) == 0)
    return cli_usage_error(cmd, "--xyz: '%s' is also the --final file",
                           o->xyz);
  return CLI_EXIT_OK;
}

static int plan_run(const run_options *o, run_plan *plan)
{
  int rc = check_required(o);
  if (rc != CLI_EXIT_OK || (rc = check_distinct_outputs(o)) != CLI_EXIT_OK)
    return rc;
  if (o->preset == SHELLBD_PRESET_AUTHORS_CODE && !(o->kT > 0.0))
    return cli_usage_error(cmd, "--kT: the authors-code preset needs kT > 0 "
                           "(its drag is 1/kT), got %g", o->kT);
  if ((rc = cli_noise_name(cmd, "--rng", o->rng)) != CLI_EXIT_OK)
    return rc;
  plan->stage = shellbd_preset_sim_stage(o->preset, o->kT);
  cli_trajectory_params *t = &plan->traj;
  t->bd.dt = o->dt;
  t->bd.drag = isnan(o->drag) ? plan->stage.drag : o->drag;
  t->bd.kT = plan->stage.kT;
  t->bd.tension = o->tension;
  t->rng = o->rng;
  t->seed = o->seed;
  t->skin = o->skin == SHELLBD_SKIN_AUTO
                ? shellbd_bd_skin_auto(t->bd.dt, t->bd.kT, t->bd.drag)
                : o->skin;
  shellbd_error err = { 0 };
  int status = shellbd_bd_params_check(&t->bd, &err);
  if (status != SHELLBD_OK)
    return cli_library_error(cmd, status, &err);
  plan->time_factor = 1;
  double time = o->time, sample_every = o->sample_every;
  if (o->textbook && t->bd.drag != 1) {
    /* t' = t / zeta at drag 1; the step divides the sampling interval */
    plan->time_factor = t->bd.drag;
    time /= t->bd.drag;
    sample_every /= t->bd.drag;
    t->bd.drag = 1;
    shellbd_protocol_params tb;
    shellbd_protocol_params_init(&tb);
    tb.textbook_dt = o->textbook_dt;
    tb.textbook_drift = o->textbook_drift;
    t->bd.dt = shellbd_protocol_textbook_step(&tb, o->tension, sample_every);
  }
  if ((rc = cli_step_count(cmd, "--time", time, t->bd.dt, 0, &t->steps)))
    return rc;
  /* The zero-temperature stage shares the protocol of `sweep`
   * (protocol.h): a one-stage protocol run before the sampled run. */
  plan->has_zero_stage = (o->tau_zero > 0 || o->zero_solver)
                         && shellbd_preset_has_zero_stage(o->preset, o->kT);
  if (plan->has_zero_stage) {
    shellbd_protocol_spec spec;
    shellbd_protocol_spec_default(&spec);
    spec.preset = o->preset;
    spec.kT = o->kT;
    spec.tau_zero = o->tau_zero;
    spec.zero_solver = o->zero_solver;
    spec.drag_zero = o->drag_zero;
    spec.kT_zero = o->kT_zero;
    status = shellbd_protocol_params_from_spec(&spec, &plan->zero, &err);
    if (status != SHELLBD_OK)
      return cli_library_error(cmd, status, &err);
    plan->zero.n_stages = 1; /* the zero stage alone: drop sim and window */
    plan->zero.dt = o->dt;
    plan->zero.skin = o->skin;
    snprintf(plan->zero.rng, sizeof plan->zero.rng, "%s", o->rng);
    status = shellbd_protocol_params_check(&plan->zero, &err);
    if (status != SHELLBD_OK)
      return cli_library_error(cmd, status, &err);
  }
  return cli_step_count(cmd, "--sample-every", sample_every, t->bd.dt, 1,
                        &t->sample_steps);
}

/* Every parameter of the run, in the order a reader wants them. */
static int describe_run(const run_options *o, const run_plan *plan,
                        const char *command, shellbd_meta *m)
{
  const cli_trajectory_params *t = &plan->traj;
  int s = cli_meta_provenance(m, command);
  if (!s) s = shellbd_meta_set(m, "network", o->network);
  if (!s) s = shellbd_meta_set(m, "preset", shellbd_preset_name(o->preset));
  if (!s) s = shellbd_meta_set_double(m, "tension", t->bd.tension);
  if (!s) s = shellbd_meta_set_double(m, "kT", o->kT);
  if (!s) s = shellbd_meta_set_double(m, "drag", t->bd.drag);
  if (!s) s = shellbd_meta_set(m, "drag_from",
                               isnan(o->drag) ? "preset" : "--drag");
  if (!s) s = shellbd_meta_set_double(m, "kT_eff", t->bd.kT);
  if (!s) s = shellbd_meta_set(m, "zero_t_stage",
                               !plan->has_zero_stage ? "none"
                               : o->zero_solver ? "solver" : "euler");
  if (!s && plan->has_zero_stage && !o->zero_solver) {
    s = shellbd_meta_set_double(m, "tau_zero", o->tau_zero);
    if (!s) s = shellbd_meta_set_double(m, "drag_zero", plan->zero.stage[0].drag);
    if (!s) s = shellbd_meta_set_double(m, "kT_zero", plan->zero.stage[0].kT);
  }
  if (!s && o->textbook) {
    s = shellbd_meta_set(m, "textbook_time", plan->time_factor != 1
                             ? "1 (integrated at drag 1 over time / drag_preset; "
                               "times in the preset's tau)"
                             : "1 (drag 1 already: no change)");
    if (!s) s = shellbd_meta_set_double(m, "drag_preset", plan->time_factor);
    if (!s) s = shellbd_meta_set_double(m, "textbook_dt", o->textbook_dt);
    if (!s) s = shellbd_meta_set_double(m, "textbook_drift", o->textbook_drift);
  }
  if (!s) s = shellbd_meta_set_double(m, "time", o->time);
  if (!s) s = shellbd_meta_set_double(m, "dt", t->bd.dt);
  if (!s) s = shellbd_meta_setf(m, "steps", "%llu", t->steps);
  if (!s) s = shellbd_meta_set_double(m, "sample_every", o->sample_every);
  if (!s) s = shellbd_meta_setf(m, "sample_steps", "%llu", t->sample_steps);
  if (!s) s = shellbd_meta_setf(m, "samples", "%llu", cli_sample_count(t));
  if (!s) s = shellbd_meta_set(m, "rng", t->rng);
  if (!s) s = shellbd_meta_setf(m, "seed", "%lu", t->seed);
  if (!s) s = shellbd_meta_set_double(m, "skin", t->skin);
  if (!s) s = shellbd_meta_set(m, "skin_from",
                               o->skin == SHELLBD_SKIN_AUTO
                                   ? "auto: min(1, max(0.3, 30 sqrt(2 kT_eff dt / drag)))"
                                   : "--skin");
  if (!s) s = shellbd_meta_set(m, "units", "length a, force f0, time tau, "
                               "energy f0 a");
  if (!s) s = shellbd_meta_set(m, "energy", "total U incl. the load "
                               "-F (x_pole_max - x_pole_min)");
  return s;
}

typedef struct {
  shellbd_output *series, *final, *xyz;
} run_outputs;

static void abort_outputs(run_outputs *out)
{
  shellbd_output_abort(out->series);
  shellbd_output_abort(out->final);
  shellbd_output_abort(out->xyz);
  *out = (run_outputs) { NULL, NULL, NULL };
}

static int open_outputs(const run_options *o, run_outputs *out)
{
  *out = (run_outputs) { NULL, NULL, NULL };
  int rc = cli_open_output(cmd, "-o", o->output, &out->series);
  if (rc == CLI_EXIT_OK && o->final != NULL)
    rc = cli_open_output(cmd, "--final", o->final, &out->final);
  if (rc == CLI_EXIT_OK && o->xyz != NULL)
    rc = cli_open_output(cmd, "--xyz", o->xyz, &out->xyz);
  if (rc != CLI_EXIT_OK)
    abort_outputs(out);
  return rc;
}

/* Commits the outputs in turn.  Should a later one fail, the ones already
 * renamed into place are removed, so that a run leaves all its files or
 * none. */
static int commit_outputs(const run_options *o, run_outputs *out)
{
  shellbd_output *pending[3] = { out->series, out->final, out->xyz };
  const char *paths[3] = { o->output, o->final, o->xyz };
  /* Flush all first: a full disk then fails before any file is renamed
   * into place, so no existing result is replaced and then removed. */
  for (int k = 0; k < 3; k++) {
    if (pending[k] == NULL)
      continue;
    FILE *stream = shellbd_output_stream(pending[k]);
    int flushed = fflush(stream) == 0;
    if (!flushed || ferror(stream)) {
      /* an earlier write's errno is gone by now: EIO stands for it */
      int saved = flushed ? EIO : errno;
      abort_outputs(out);
      return cli_runtime_error(cmd, "%s: write failed: %s", paths[k],
                               strerror(saved));
    }
  }
  *out = (run_outputs) { NULL, NULL, NULL };
  shellbd_error err = { 0 };
  for (int k = 0; k < 3; k++) {
    if (pending[k] == NULL)
      continue;
    if (shellbd_output_commit(pending[k], &err) != SHELLBD_OK) {
      /* Best effort: the run has failed already and says so. */
      for (int j = 0; j < k; j++)
        if (pending[j] != NULL)
          (void) remove(paths[j]);
      for (int j = k + 1; j < 3; j++)
        shellbd_output_abort(pending[j]);
      return cli_runtime_error(cmd, "%s", err.message);
    }
  }
  return CLI_EXIT_OK;
}

/* The per-sample writer and the running mean of the second half. */
typedef struct {
  FILE *series, *xyz;
  const char *series_path, *xyz_path;
  unsigned long long index, first_averaged;
  double extension_sum;
  unsigned long long averaged;
  double time_factor;  /* the preset's tau per integrated tau */
} run_recorder;

static int write_row(FILE *f, const cli_sample *s, double time_factor)
{
  if (fprintf(f, "%.17g,", s->time * time_factor) < 0
      || shellbd_observe_write(f, shellbd_observe_table(), SHELLBD_OBS_COUNT,
                               SHELLBD_OBS_FRAME, s->obs.value) != SHELLBD_OK)
    return SHELLBD_EIO;
  return fprintf(f, ",%.17g\n", s->energy.total) < 0 ? SHELLBD_EIO
                                                     : SHELLBD_OK;
}

static int write_frame(FILE *f, const shellbd_network *net,
                       const cli_sample *s, double time_factor)
{
  const size_t n = net->n_beads;
  const double *r = s->r;
  if (fprintf(f, "%zu\nProperties=species:S:1:pos:R:3 Time=%.17g\n", n,
              s->time * time_factor) < 0)
    return SHELLBD_EIO;
  for (size_t i = 0; i < n; i++)
    if (fprintf(f, "%s %.17g %.17g %.17g\n",
                net->species_table[net->species[i]].name, r[i], r[n + i],
                r[2 * n + i]) < 0)
      return SHELLBD_EIO;
  return SHELLBD_OK;
}

static int record_sample(void *context, const shellbd_network *net,
                         const cli_sample *s, shellbd_error *err)
{
  run_recorder *rec = context;
  if (write_row(rec->series, s, rec->time_factor) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: write failed: %s",
                             rec->series_path, strerror(errno));
  if (rec->xyz != NULL
      && write_frame(rec->xyz, net, s, rec->time_factor) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: write failed: %s",
                             rec->xyz_path, strerror(errno));
  if (rec->index >= rec->first_averaged) {
    rec->extension_sum += s->obs.extension;
    rec->averaged++;
  }
  rec->index++;
  return SHELLBD_OK;
}

/* The final state: the input's topology at the new positions, with the
 * run's parameters added to its metadata as run.<key>. */
static int write_final(FILE *f, const shellbd_network *net, const double *r,
                       const shellbd_meta *run_meta)
{
  shellbd_network *final = shellbd_network_clone(net);
  if (final == NULL)
    return SHELLBD_ENOMEM;
  memcpy(final->r, r, 3 * net->n_beads * sizeof *r);
  int status = SHELLBD_OK;
  for (size_t k = 0; k < shellbd_meta_count(run_meta) && !status; k++) {
    char key[128];
    int n = snprintf(key, sizeof key, "run.%s", shellbd_meta_key(run_meta, k));
    status = n < 0 || (size_t) n >= sizeof key
                 ? SHELLBD_EINVAL
                 : shellbd_meta_set(final->meta, key,
                                    shellbd_meta_value(run_meta, k));
  }
  if (status == SHELLBD_OK)
    status = shellbd_network_write(f, final);
  shellbd_network_free(final);
  return status;
}

static int print_result(const cli_trajectory_params *t,
                        const run_recorder *rec, const shellbd_network *net,
                        const double *r)
{
  shellbd_observables final;
  if (shellbd_observe(net, r, &final) != SHELLBD_OK)
    return cli_runtime_error(cmd, "final state: no shell bead to observe");
  printf("steps: %llu\nsamples: %llu\n", t->steps, rec->index);
  printf("mean_extension: %.17g\naveraged_samples: %llu\n",
         rec->extension_sum / (double) rec->averaged, rec->averaged);
  printf("final_extension: %.17g\n", final.extension);
  /* Write errors on stdout are caught by main's final ferror check. */
  return CLI_EXIT_OK;
}

/* Reads the network; a file the run cannot observe is bad input too. */
static int load_network(const char *path, shellbd_network **net)
{
  shellbd_error err = { 0 };
  int status = shellbd_network_read(path, net, &err);
  if (status != SHELLBD_OK)
    return status == SHELLBD_ENOMEM ? cli_runtime_error(cmd, "%s", err.message)
                                    : cli_usage_error(cmd, "%s", err.message);
  shellbd_observables obs;
  if (shellbd_observe(*net, (*net)->r, &obs) != SHELLBD_OK) {
    shellbd_network_free(*net);
    *net = NULL;
    return cli_usage_error(cmd, "%s: no shell bead (species 0) to observe",
                           path);
  }
  return CLI_EXIT_OK;
}

/* After a blow-up: the state before the failing step (bd.h and protocol.h
 * leave the positions there) as a network <output>.lastgood.net, with the
 * run's parameters and the error in its metadata; the message says where.
 * stage: NULL for the sampled run, else the stage's name.  Returns
 * CLI_EXIT_RUNTIME. */
static int blow_up(const run_options *o, const shellbd_network *net,
                   const double *r, const shellbd_meta *run_meta,
                   const char *stage, const char *message)
{
  size_t n = strlen(o->output);
  char *path = malloc(n + sizeof ".lastgood.net");
  shellbd_network *good = shellbd_network_clone(net);
  shellbd_error err = { 0 };
  int status = path != NULL && good != NULL ? SHELLBD_OK : SHELLBD_ENOMEM;
  if (status == SHELLBD_OK) {
    memcpy(path, o->output, n);
    memcpy(path + n, ".lastgood.net", sizeof ".lastgood.net");
    memcpy(good->r, r, 3 * net->n_beads * sizeof *r);
    for (size_t k = 0; k < shellbd_meta_count(run_meta) && !status; k++) {
      char key[128];
      snprintf(key, sizeof key, "run.%s", shellbd_meta_key(run_meta, k));
      status = shellbd_meta_set(good->meta, key,
                                shellbd_meta_value(run_meta, k));
    }
    if (!status) status = shellbd_meta_set(good->meta, "lastgood.stage",
                                           stage != NULL ? stage : "run");
    if (!status) status = shellbd_meta_set(good->meta, "lastgood.error", message);
    if (!status) status = shellbd_network_save(path, good, &err);
  }
  const char *colon = stage != NULL ? ": " : "";
  if (stage == NULL)
    stage = "";
  int rc = status == SHELLBD_OK
               ? cli_runtime_error(cmd, "%s%s%s; last good state saved to %s",
                                   stage, colon, message, path)
               : cli_runtime_error(cmd, "%s%s%s; the last good state could "
                                   "not be saved: %s", stage, colon, message,
                                   err.message[0] ? err.message
                                                  : shellbd_strerror(status));
  shellbd_network_free(good);
  free(path);
  return rc;
}

/* Before anything is written: the memory a run needs (resources.h) and the
 * Euler stability bound of every Euler stage at the network's state
 * (stability.h): dt <= 2 zeta / k_eff. */
static int check_feasible(const run_options *o, const run_plan *plan,
                          const shellbd_network *net)
{
  shellbd_error err = { 0 };
  char what[64];
  snprintf(what, sizeof what, "%s: %zu beads", o->network, net->n_beads);
  int status = shellbd_resources_check(
      shellbd_resources_run_bytes((double) net->n_beads,
                                  (double) net->n_bonds), what, &err);
  if (status != SHELLBD_OK)
    return cli_runtime_error(cmd, "%s", err.message);
  double drags[2] = { plan->traj.bd.drag, 0 };
  const char *names[2] = { "--dt", "--dt (zero-temperature stage)" };
  int count = 1;
  if (plan->has_zero_stage && !o->zero_solver)
    drags[count++] = plan->zero.stage[0].drag;
  if (o->textbook && plan->time_factor != 1)
    names[0] = "--textbook-dt";
  for (int k = 0; k < count; k++) {
    shellbd_stability s;
    /* the run's own step (the textbook step under --textbook-time) */
    double dt = k == 0 ? plan->traj.bd.dt : o->dt;
    status = shellbd_stability_bound(net, NULL, drags[k], &s, &err);
    if (status == SHELLBD_OK)
      status = shellbd_stability_check(&s, dt, drags[k], names[k], &err);
    if (status != SHELLBD_OK)
      return cli_library_error(cmd, status, &err);
  }
  return CLI_EXIT_OK;
}

/* The run proper, outputs open; leaves them ready to commit or aborts. */
static int simulate(const run_options *o, const run_plan *plan,
                    const shellbd_network *net, const shellbd_meta *run_meta,
                    run_outputs *out, double *r)
{
  FILE *series = shellbd_output_stream(out->series);
  run_recorder rec = {
    .series = series, .series_path = o->output,
    .xyz = out->xyz != NULL ? shellbd_output_stream(out->xyz) : NULL,
    .xyz_path = o->xyz, .index = 0,
    .first_averaged = cli_sample_count(&plan->traj) / 2,
    .extension_sum = 0.0, .averaged = 0, .time_factor = plan->time_factor
  };
  char header[1024];
  if (columns(header, sizeof header) != SHELLBD_OK)
    return cli_runtime_error(cmd, "the column names exceed %zu bytes",
                             sizeof header);
  if (cli_write_header(series, run_meta, net) != SHELLBD_OK
      || fprintf(series, "%s\n", header) < 0)
    return cli_runtime_error(cmd, "%s: write failed", o->output);
  memcpy(r, net->r, 3 * net->n_beads * sizeof *r);
  shellbd_error err = { 0 };
  if (plan->has_zero_stage) {
    /* its own seed stream, derived from the run's seed */
    unsigned long seed = shellbd_seed_for_gsl(
        shellbd_seed_derive(plan->traj.seed, "run/zero-stage"));
    shellbd_protocol *zero = shellbd_protocol_alloc(net, r, &plan->zero,
                                                    plan->traj.bd.tension,
                                                    seed, &err);
    int zs = zero == NULL ? (err.status ? err.status : SHELLBD_ENOMEM)
                          : shellbd_protocol_advance(zero, ~0ULL, &err);
    if (zs == SHELLBD_OK || zs == SHELLBD_EBLOWUP)
      memcpy(r, shellbd_protocol_positions(zero), 3 * net->n_beads * sizeof *r);
    shellbd_protocol_free(zero);
    if (zs == SHELLBD_EBLOWUP)
      return blow_up(o, net, r, run_meta, "zero-temperature stage",
                     err.message);
    if (zs != SHELLBD_OK)
      return cli_runtime_error(cmd, "zero-temperature stage: %s", err.message);
  }
  int status = cli_trajectory(net, r, &plan->traj, record_sample, &rec, &err);
  /* The input was checked: whatever stops the run now (a blow-up, a
   * write error) is a runtime failure. */
  if (status == SHELLBD_EBLOWUP)
    return blow_up(o, net, r, run_meta, NULL, err.message);
  if (status != SHELLBD_OK)
    return cli_runtime_error(cmd, "%s", err.message);
  if (out->final != NULL) {
    status = write_final(shellbd_output_stream(out->final), net, r, run_meta);
    if (status != SHELLBD_OK)
      return cli_runtime_error(cmd, "--final: %s: %s", o->final,
                               status == SHELLBD_EIO ? strerror(errno)
                                                     : shellbd_strerror(status));
  }
  int rc = commit_outputs(o, out);
  if (rc == CLI_EXIT_OK)
    rc = print_result(&plan->traj, &rec, net, r);
  return rc;
}

static int execute(const run_options *o, const run_plan *plan,
                   const char *command)
{
  shellbd_network *net = NULL;
  int rc = load_network(o->network, &net);
  if (rc == CLI_EXIT_OK)
    rc = check_feasible(o, plan, net);
  if (rc != CLI_EXIT_OK) {
    shellbd_network_free(net);
    return rc;
  }
  shellbd_meta *run_meta = shellbd_meta_alloc();
  double *r = malloc(3 * net->n_beads * sizeof *r);
  if (run_meta == NULL || r == NULL
      || describe_run(o, plan, command, run_meta) != SHELLBD_OK)
    rc = cli_runtime_error(cmd, "out of memory");
  run_outputs out = { NULL, NULL, NULL };
  if (rc == CLI_EXIT_OK)
    rc = open_outputs(o, &out);
  if (rc == CLI_EXIT_OK)
    rc = simulate(o, plan, net, run_meta, &out, r);
  abort_outputs(&out);
  free(r);
  shellbd_meta_free(run_meta);
  shellbd_network_free(net);
  return rc;
}

/* What the planned run can mean, from the steps plan_run chose: a thermal
 * step so large that every step would blow up (run and zero
 * stage), and a run shorter than one sampling interval, whose one sample
 * is the initial state and whose averages say nothing about the run. */
static int check_run_sense(const run_options *o, const run_plan *plan)
{
  const cli_trajectory_params *t = &plan->traj;
  int rc = cli_thermal_step_check(cmd, "--kT", t->bd.kT, t->bd.dt, t->bd.drag);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (plan->has_zero_stage && !plan->zero.stage[0].solver
      && (rc = cli_thermal_step_check(cmd, "--kT-zero", plan->zero.stage[0].kT,
                                      plan->zero.dt, plan->zero.stage[0].drag))
             != CLI_EXIT_OK)
    return rc;
  if (t->steps < t->sample_steps)
    return cli_usage_error(cmd, "--time: %g is shorter than the sampling "
                           "interval --sample-every %g: the only sample "
                           "would be the initial state; give a longer --time "
                           "or a shorter --sample-every", o->time,
                           o->sample_every);
  return CLI_EXIT_OK;
}

int shellbd_cli_run(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  run_options o;
  run_plan plan;
  int rc = parse_options(argc, argv, &o);
  if (rc == CLI_EXIT_OK)
    rc = plan_run(&o, &plan);
  if (rc == CLI_EXIT_OK)
    rc = check_run_sense(&o, &plan);
  if (rc == CLI_EXIT_OK)
    rc = execute(&o, &plan, command);
  free(command);
  return rc < 0 ? CLI_EXIT_OK : rc;
}
