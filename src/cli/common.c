/* cli/common.c: helpers shared by the shellbd subcommands (cli/common.h):
 * one-line error messages, strict option values with range checks, output
 * probes, provenance metadata, network summaries, the nucleus options of
 * `build` and `sweep`, and the samples of a BD run (observables and
 * energy) taken along the library's loop (shellbd/trajectory.h).
 * No physics here: every number about the model comes from the library. */
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common.h"

static void vreport(const char *cmd, const char *fmt, va_list ap)
{
  /* Nothing sensible is left to do when stderr itself fails. */
  fprintf(stderr, "shellbd %s: ", cmd);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vreport(cmd, fmt, ap);
  va_end(ap);
  return CLI_EXIT_USAGE;
}

int cli_runtime_error(const char *cmd, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vreport(cmd, fmt, ap);
  va_end(ap);
  return CLI_EXIT_RUNTIME;
}

int cli_library_error(const char *cmd, int status, const shellbd_error *err)
{
  const char *message = err->message[0] != '\0' ? err->message
                                                : shellbd_strerror(status);
  if (status == SHELLBD_EINVAL || status == SHELLBD_EFORMAT)
    return cli_usage_error(cmd, "%s", message);
  return cli_runtime_error(cmd, "%s", message);
}

int cli_input_error(const char *cmd, int status, const shellbd_error *err)
{
  const char *message = err->message[0] != '\0' ? err->message
                                                : shellbd_strerror(status);
  if (status == SHELLBD_ENOMEM)
    return cli_runtime_error(cmd, "%s", message);
  return cli_usage_error(cmd, "%s", message);
}

int cli_input_status(const char *cmd, int status, const shellbd_error *err)
{
  return status == SHELLBD_OK ? CLI_EXIT_OK
                              : cli_input_error(cmd, status, err);
}

void cli_print_cell(FILE *f, double value)
{
  if (!isnan(value))
    fprintf(f, "%.17g", value);
}

/* The message for getopt_long's '?' (unknown option) or ':' (missing
 * value), given the option character c it returned; CLI_EXIT_USAGE. */
static int getopt_error(const char *cmd, int c, char **argv)
{
  /* getopt_long leaves the offending element at argv[optind - 1] for long
   * options; for short ones optopt holds the character. */
  const char *element = optind > 0 ? argv[optind - 1] : "";
  char name[64];
  if (strncmp(element, "--", 2) == 0) {
    size_t n = strcspn(element, "=");
    if (n >= sizeof name)
      n = sizeof name - 1;
    memcpy(name, element, n);
    name[n] = '\0';
  } else {
    snprintf(name, sizeof name, "-%c", optopt != 0 ? optopt : '?');
  }
  if (c == ':')
    return cli_usage_error(cmd, "%s: missing value", name);
  return cli_usage_error(cmd, "%s: unknown option (see 'shellbd %s --help')",
                         name, cmd);
}

int cli_parse_options(const char *cmd, int argc, char **argv,
                      const char *shortopts, const struct option *longopts,
                      void (*help)(void),
                      int (*apply)(int c, const char *arg, void *context),
                      void *context)
{
  /* getopt_long keeps its place in optind: a second pass over the same
   * argv (after cli_nucleus_prescan) starts over from argv[1]. */
  optind = 1;
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
    if (c == 'h') {
      if (help != NULL)
        help();
      return CLI_EXIT_HELP;
    }
    if (c == '?' || c == ':' || apply == NULL)
      return getopt_error(cmd, c, argv);
    int rc = apply(c, optarg, context);
    if (rc != CLI_EXIT_OK)
      return rc;
  }
  return CLI_EXIT_OK;
}

int cli_no_extra_arguments(const char *cmd, int argc, char **argv, int first,
                           int allowed)
{
  if (argc - first > allowed)
    return cli_usage_error(cmd, "'%s': unexpected argument",
                           argv[first + allowed]);
  return CLI_EXIT_OK;
}

int cli_positive_size(const char *cmd, const char *opt, const char *text,
                      size_t *out)
{
  size_t value;
  if (shellbd_parse_size(text, &value) != SHELLBD_OK || value == 0)
    return cli_usage_error(cmd, "%s: expected a positive integer, got '%s'",
                           opt, text);
  *out = value;
  return CLI_EXIT_OK;
}

int cli_positive_int(const char *cmd, const char *opt, const char *text,
                     int *out)
{
  long value;
  if (shellbd_parse_long(text, &value) != SHELLBD_OK || value <= 0
      || value > INT_MAX)
    return cli_usage_error(cmd, "%s: expected a positive integer, got '%s'",
                           opt, text);
  *out = (int) value;
  return CLI_EXIT_OK;
}

int cli_positive_ulong(const char *cmd, const char *opt, const char *text,
                       unsigned long *out)
{
  unsigned long value;
  if (shellbd_parse_ulong(text, &value) != SHELLBD_OK || value == 0)
    return cli_usage_error(cmd, "%s: expected a positive integer, got '%s'",
                           opt, text);
  *out = value;
  return CLI_EXIT_OK;
}

int cli_positive_double(const char *cmd, const char *opt, const char *text,
                        double *out)
{
  double value;
  if (shellbd_parse_double(text, &value) != SHELLBD_OK || !(value > 0.0))
    return cli_usage_error(cmd, "%s: expected a positive number, got '%s'",
                           opt, text);
  *out = value;
  return CLI_EXIT_OK;
}

int cli_nonnegative_double(const char *cmd, const char *opt,
                           const char *text, double *out)
{
  double value;
  if (shellbd_parse_double(text, &value) != SHELLBD_OK || !(value >= 0.0))
    return cli_usage_error(cmd,
                           "%s: expected a non-negative number, got '%s'",
                           opt, text);
  *out = value;
  return CLI_EXIT_OK;
}

int cli_finite_double(const char *cmd, const char *opt, const char *text,
                      double *out)
{
  double value;
  if (shellbd_parse_double(text, &value) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s: expected a finite number, got '%s'", opt,
                           text);
  *out = value;
  return CLI_EXIT_OK;
}

int cli_preset(const char *cmd, const char *opt, const char *text,
               int *preset)
{
  int value = shellbd_preset_from_name(text);
  if (value < 0)
    return cli_usage_error(cmd,
                           "%s: expected 'paper' or 'authors-code', got '%s'",
                           opt, text);
  *preset = value;
  return CLI_EXIT_OK;
}

int cli_rng_name(const char *cmd, const char *opt, const char *name)
{
  shellbd_error err = { 0 };
  gsl_rng *rng = shellbd_rng_alloc(name, 1, &err);
  if (rng == NULL) {
    if (err.status == SHELLBD_ENOMEM)
      return cli_runtime_error(cmd, "%s: %s", opt, err.message);
    return cli_usage_error(cmd, "%s: unknown GSL generator '%s'", opt, name);
  }
  gsl_rng_free(rng);
  return CLI_EXIT_OK;
}

int cli_noise_name(const char *cmd, const char *opt, const char *name)
{
  if (shellbd_noise_name_counter_based(name))
    return CLI_EXIT_OK;
  shellbd_error err = { 0 };
  gsl_rng *rng = shellbd_rng_alloc(name, 1, &err);
  if (rng == NULL) {
    if (err.status == SHELLBD_ENOMEM)
      return cli_runtime_error(cmd, "%s: %s", opt, err.message);
    return cli_usage_error(cmd, "%s: unknown generator '%s' (expected %s or "
                           "a GSL generator such as mt19937)", opt, name,
                           SHELLBD_NOISE_PHILOX);
  }
  gsl_rng_free(rng);
  return CLI_EXIT_OK;
}

int cli_skin(const char *cmd, const char *opt, const char *text, double *out)
{
  if (strcmp(text, "auto") == 0) {
    *out = SHELLBD_SKIN_AUTO;
    return CLI_EXIT_OK;
  }
  return cli_nonnegative_double(cmd, opt, text, out);
}

int cli_missing(const char *cmd, const char *opt)
{
  return cli_usage_error(cmd, "%s: required option missing", opt);
}

int cli_step_count(const char *cmd, const char *opt, double duration,
                   double dt, unsigned long long minimum,
                   unsigned long long *steps)
{
  shellbd_error err = { 0 };
  if (shellbd_trajectory_steps(duration, dt, minimum, steps, &err)
      != SHELLBD_OK)
    return cli_usage_error(cmd, "%s: %s", opt, err.message);
  return CLI_EXIT_OK;
}

/* The option an argument names ("force" of "--force" or "--force=5", "o"
 * of "-o" or "-ofile"), its length in *length; NULL for anything else. */
static const char *option_name(const char *arg, size_t *length)
{
  if (arg[0] == '-' && arg[1] == '-' && arg[2] != '\0') {
    *length = strcspn(arg + 2, "=");
    return arg + 2;
  }
  if (arg[0] == '-' && arg[1] == 'o') {
    *length = 1;
    return arg + 1;
  }
  return NULL;
}

/* The options made to be repeated: one value each time, in order. */
static int repeatable(const char *cmd, const char *name, size_t length)
{
  static const char *const options[][2] = { { "import", "species" },
                                            { "reference", "state" } };
  for (size_t k = 0; k < sizeof options / sizeof options[0]; k++)
    if (strcmp(cmd, options[k][0]) == 0 && strlen(options[k][1]) == length
        && strncmp(options[k][1], name, length) == 0)
      return 1;
  return 0;
}

int cli_repeated_options(const char *cmd, int argc, char **argv)
{
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], "--") == 0)
      break;
    size_t length, other;
    const char *name = option_name(argv[k], &length);
    if (name == NULL || repeatable(cmd, name, length))
      continue;
    for (int j = 1; j < k; j++) {
      const char *earlier = option_name(argv[j], &other);
      if (earlier != NULL && other == length
          && strncmp(earlier, name, length) == 0)
        return cli_usage_error(cmd, "%s%.*s: given more than once; give each "
                               "option once (shellbd does not take the last "
                               "silently)", length == 1 && *name == 'o' ? "-" : "--",
                               (int) length, name);
    }
  }
  return CLI_EXIT_OK;
}

int cli_thermal_step_check(const char *cmd, const char *opt, double kT,
                           double dt, double drag)
{
  double rms = sqrt(6.0 * kT * dt / drag);
  if (!(kT >= 0) || rms < SHELLBD_BD_MAX_DISPLACEMENT)
    return CLI_EXIT_OK;
  return cli_usage_error(cmd, "%s: kT = %g gives a thermal step "
                         "sqrt(6 kT dt/zeta) = %.3g a (dt = %g, zeta = %g), "
                         "not below the %g a a step may move a bead: every "
                         "step would blow up; lower the temperature or dt",
                         opt, kT, rms, dt, drag, SHELLBD_BD_MAX_DISPLACEMENT);
}

/* A command stopped by SIGINT, SIGTERM or SIGHUP removes the temporaries
 * of its outputs before it dies, so that it leaves no PATH.tmp.XXXXXX
 * beside its destinations (SIGKILL still can).  The names are copied here
 * because a handler may read nothing that the program frees; this is the
 * CLI's only global state besides sweep's stop flag.  Slots are never
 * released: the temporary of a committed or aborted output no longer
 * exists, and unlinking a missing name is harmless.  A name beyond the
 * slots, or longer than one, is simply not removed. */
enum { CLI_TEMPORARIES = 32, CLI_TEMPORARY_LENGTH = 4096 };
static char temporaries[CLI_TEMPORARIES][CLI_TEMPORARY_LENGTH];
static volatile sig_atomic_t n_temporaries = 0;
static const int stop_signals[] = { SIGINT, SIGTERM, SIGHUP };

static void remove_temporaries(int signal_number)
{
  for (sig_atomic_t k = 0; k < n_temporaries; k++)
    unlink(temporaries[k]);
  /* SA_RESETHAND restored the default action: die of the same signal. */
  raise(signal_number);
}

/* Installed only over the default action: sweep's own handler (a clean
 * stop with checkpoints) and a SIGHUP ignored under nohup stay as they are.
 * An installation that fails costs only the clean-up, so it is not an
 * error of the command. */
static void remember_temporary(const char *name)
{
  if (name == NULL || n_temporaries >= CLI_TEMPORARIES
      || strlen(name) >= CLI_TEMPORARY_LENGTH)
    return;
  if (n_temporaries == 0) {
    for (size_t k = 0; k < sizeof stop_signals / sizeof *stop_signals; k++) {
      struct sigaction old;
      if (sigaction(stop_signals[k], NULL, &old) != 0 || old.sa_handler != SIG_DFL)
        continue;
      struct sigaction sa;
      memset(&sa, 0, sizeof sa);
      sa.sa_handler = remove_temporaries;
      sa.sa_flags = SA_RESETHAND;
      sigemptyset(&sa.sa_mask);
      (void) sigaction(stop_signals[k], &sa, NULL);
    }
  }
  strcpy(temporaries[n_temporaries], name);
  n_temporaries = n_temporaries + 1;   /* the name is complete before it counts */
}

int cli_open_output(const char *cmd, const char *opt, const char *path,
                    shellbd_output **out)
{
  shellbd_error err = { 0 };
  *out = shellbd_output_open(path, &err);
  if (*out == NULL) {
    if (err.status == SHELLBD_ENOMEM)
      return cli_runtime_error(cmd, "%s: %s", opt, err.message);
    return cli_usage_error(cmd, "%s: %s", opt, err.message);
  }
  remember_temporary(shellbd_output_temporary(*out));
  return CLI_EXIT_OK;
}

int cli_observable_columns(char *buffer, size_t size, const char *head,
                           unsigned outputs, const char *tail)
{
  int n = snprintf(buffer, size, "%s,", head);
  if (n < 0 || (size_t) n >= size)
    return SHELLBD_EINVAL;
  size_t used = (size_t) n;
  used += shellbd_observe_names(buffer + used, size - used, shellbd_observe_table(),
                                SHELLBD_OBS_COUNT, outputs, ",");
  if (used >= size)
    return SHELLBD_EINVAL;
  n = snprintf(buffer + used, size - used, ",%s", tail);
  return n < 0 || (size_t) n >= size - used ? SHELLBD_EINVAL : SHELLBD_OK;
}

int cli_check_output(const char *cmd, const char *opt, const char *path)
{
  shellbd_output *probe;
  int rc = cli_open_output(cmd, opt, path, &probe);
  if (rc == CLI_EXIT_OK)
    shellbd_output_abort(probe);
  return rc;
}

char *cli_command_line(int argc, char **argv)
{
  static const char program[] = "shellbd";
  size_t length = sizeof program;
  for (int i = 0; i < argc; i++)
    length += strlen(argv[i]) + 1;
  char *line = malloc(length);
  if (line == NULL)
    return NULL;
  char *end = line + sizeof program - 1;
  memcpy(line, program, sizeof program);
  for (int i = 0; i < argc; i++) {
    size_t n = strlen(argv[i]);
    *end++ = ' ';
    memcpy(end, argv[i], n);
    end += n;
  }
  *end = '\0';
  /* A metadata value is one line; an argument with a newline would break
   * the header, so it is shown as a blank. */
  for (char *p = line; *p != '\0'; p++)
    if (*p == '\n' || *p == '\r')
      *p = ' ';
  return line;
}

int cli_meta_provenance(shellbd_meta *meta, const char *command)
{
  int status = shellbd_meta_setf(meta, "program", "shellbd %s",
                                 shellbd_version());
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(meta, "command", command);
  return status;
}

int cli_write_header(FILE *stream, const shellbd_meta *meta,
                     const shellbd_network *network)
{
  int status = shellbd_meta_write(stream, meta, "# ");
  if (status == SHELLBD_OK && network != NULL && network->meta != NULL)
    status = shellbd_meta_write(stream, network->meta, "# network.");
  return status;
}

int cli_network_stats_compute(const shellbd_network *net, size_t *degree,
                              cli_network_stats *stats)
{
  const unsigned mask = (1u << SHELLBD_ORIGIN_SHELL)
                        | (1u << SHELLBD_ORIGIN_CONNECT);
  shellbd_network_degrees(net, mask, degree);
  size_t total = 0;
  *stats = (cli_network_stats) { 0 };
  stats->min_degree = SIZE_MAX;
  for (size_t i = 0; i < net->n_beads; i++) {
    if (net->species[i] != SHELLBD_SPECIES_SHELL)
      continue;
    stats->shell_beads++;
    total += degree[i];
    if (degree[i] < stats->min_degree)
      stats->min_degree = degree[i];
    if (degree[i] > stats->max_degree)
      stats->max_degree = degree[i];
  }
  if (stats->shell_beads == 0)
    stats->min_degree = 0;
  else
    stats->mean_degree = (double) total / (double) stats->shell_beads;
  for (size_t b = 0; b < net->n_bonds; b++)
    if (net->bond_origin[b] == SHELLBD_ORIGIN_CONNECT)
      stats->connectivity_bonds++;
  stats->components = shellbd_network_components(net, NULL);
  return stats->components == 0 ? SHELLBD_ENOMEM : SHELLBD_OK;
}

int cli_print_network_summary(FILE *stream, const shellbd_network *net)
{
  size_t *degree = malloc(net->n_beads * sizeof *degree);
  if (degree == NULL)
    return SHELLBD_ENOMEM;
  cli_network_stats stats;
  int status = cli_network_stats_compute(net, degree, &stats);
  free(degree);
  if (status != SHELLBD_OK)
    return status;
  if (fprintf(stream,
              "%zu beads, %zu bonds (%zu connectivity), mean degree %.4g, "
              "degree %zu..%zu, %zu component%s",
              net->n_beads, net->n_bonds, stats.connectivity_bonds,
              stats.mean_degree, stats.min_degree, stats.max_degree,
              stats.components, stats.components == 1 ? "" : "s") < 0)
    return SHELLBD_EIO;
  return SHELLBD_OK;
}

int cli_auto_descent(const shellbd_network *net)
{
  for (size_t i = 0; i < net->n_beads; i++)
    if (net->species[i] != SHELLBD_SPECIES_SHELL)
      return SHELLBD_ZEROT_DESCENT_MINIMIZE;
  return SHELLBD_ZEROT_DESCENT_FLOW;
}

unsigned long long cli_sample_count(const cli_trajectory_params *p)
{
  return shellbd_trajectory_sample_count(p->steps, p->sample_steps);
}

/* What the library's loop hands each sample to: the run's parameters, the
 * samples' own neighbour list and the subcommand's callback. */
typedef struct {
  const cli_trajectory_params *p;
  shellbd_neighbours *nl;
  cli_sample_fn on_sample;
  void *context;
} sampler;

/* The observables (Eq. 9's extension, the modes) and the energy at the
 * run's tension of the state after `step` steps, for the callback. */
static int take_sample(void *data, const shellbd_network *net,
                       const double *r, unsigned long long step,
                       shellbd_error *err)
{
  const sampler *s = data;
  cli_sample sample;
  sample.step = step;
  sample.time = (double) step * s->p->bd.dt;
  sample.r = r;
  int status = shellbd_observe(net, r, &sample.obs);
  if (status != SHELLBD_OK)
    return shellbd_error_set(err, status, "no shell bead to observe");
  status = shellbd_forces_compute(net, r, s->p->bd.tension, s->nl, NULL,
                                  &sample.energy);
  if (status != SHELLBD_OK)
    return shellbd_error_set(err, status,
                             "energy at step %llu: %s", step,
                             shellbd_strerror(status));
  return s->on_sample(s->context, net, &sample, err);
}

int cli_trajectory(const shellbd_network *net, double *r,
                   const cli_trajectory_params *p, cli_sample_fn on_sample,
                   void *context, shellbd_error *err)
{
  shellbd_bd *bd = shellbd_bd_alloc(net, p->rng, p->seed, p->skin, err);
  if (bd == NULL)
    return err != NULL && err->status != SHELLBD_OK ? err->status
                                                    : SHELLBD_ENOMEM;
  /* The samples' energies get their own list: the workspace's list belongs
   * to the integrator. */
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, p->skin, err);
  if (nl == NULL) {
    shellbd_bd_free(bd);
    return err != NULL ? err->status : SHELLBD_ENOMEM;
  }
  const shellbd_trajectory_params tp = {
    .bd = p->bd, .first_step = 0, .steps = p->steps,
    .sample_steps = p->sample_steps, .sample_first = 1
  };
  sampler s = { .p = p, .nl = nl, .on_sample = on_sample, .context = context };
  int status = shellbd_trajectory_run(bd, net, r, &tp, take_sample, &s, NULL,
                                      err);
  shellbd_neighbours_free(nl);
  shellbd_bd_free(bd);
  return status;
}

int cli_build_network(const char *cmd, const shellbd_build_params *p,
                      int preset, const char *command,
                      shellbd_network **out)
{
  shellbd_build_params params = *p;
  params.mixing = shellbd_preset_mixing(preset);
  shellbd_error err = { 0 };
  int status = shellbd_build_shell(&params, out, &err);
  if (status != SHELLBD_OK)
    return cli_library_error(cmd, status, &err);
  status = cli_meta_provenance((*out)->meta, command);
  if (status == SHELLBD_OK)
    status = shellbd_meta_set((*out)->meta, "preset",
                              shellbd_preset_name(preset));
  if (status != SHELLBD_OK) {
    shellbd_network_free(*out);
    *out = NULL;
    return cli_runtime_error(cmd, "recording provenance: %s",
                             shellbd_strerror(status));
  }
  return CLI_EXIT_OK;
}

/* ---- nucleus options ------------------------------------------------------ */

static const struct option nucleus_options[CLI_NUCLEUS_OPTIONS + 1] = {
  { "nucleus", no_argument, NULL, CLI_OPT_NUCLEUS },
  { "polymer-beads", required_argument, NULL, CLI_OPT_POLYMER_BEADS },
  { "polymer-diameter", required_argument, NULL, CLI_OPT_POLYMER_DIAMETER },
  { "kexc-polymer", required_argument, NULL, CLI_OPT_KEXC_POLYMER },
  { "kp", required_argument, NULL, CLI_OPT_KP },
  { "chain-rest", required_argument, NULL, CLI_OPT_CHAIN_REST },
  { "crosslinks", required_argument, NULL, CLI_OPT_CROSSLINKS },
  { "kc", required_argument, NULL, CLI_OPT_KC },
  { "crosslink-rest", required_argument, NULL, CLI_OPT_CROSSLINK_REST },
  { "crosslink-spacing", required_argument, NULL, CLI_OPT_CROSSLINK_SPACING },
  { "crosslink-rule", required_argument, NULL, CLI_OPT_CROSSLINK_RULE },
  { "capture-radius", required_argument, NULL, CLI_OPT_CAPTURE_RADIUS },
  { "tethers", required_argument, NULL, CLI_OPT_TETHERS },
  { "ks", required_argument, NULL, CLI_OPT_KS },
  { "tether-rest", required_argument, NULL, CLI_OPT_TETHER_REST },
  { "tether-margin", required_argument, NULL, CLI_OPT_TETHER_MARGIN },
  { "link-kind", required_argument, NULL, CLI_OPT_LINK_KIND },
  { "walk-step", required_argument, NULL, CLI_OPT_WALK_STEP },
  { "confine-margin", required_argument, NULL, CLI_OPT_CONFINE_MARGIN },
  { "tau-polymer", required_argument, NULL, CLI_OPT_TAU_POLYMER },
  { "tau-tether", required_argument, NULL, CLI_OPT_TAU_TETHER },
  { NULL, 0, NULL, 0 }
};

int cli_options_with_nucleus(const struct option *options,
                             struct option *out, size_t capacity)
{
  size_t n = 0;
  while (options[n].name != NULL)
    n++;
  if (n + CLI_NUCLEUS_OPTIONS + 1 > capacity)
    return -1;
  memcpy(out, options, n * sizeof *out);
  memcpy(out + n, nucleus_options, (CLI_NUCLEUS_OPTIONS + 1) * sizeof *out);
  return 0;
}

int cli_nucleus_prescan(const char *cmd, int argc, char **argv,
                        const struct option *options, int preset_value,
                        int *nucleus, int *preset)
{
  optind = 1;
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, ":ho:", options, NULL)) != -1) {
    if (c == CLI_OPT_NUCLEUS)
      *nucleus = 1;
    else if (c == preset_value) {
      int rc = cli_preset(cmd, "--preset", optarg, preset);
      if (rc != CLI_EXIT_OK)
        return rc;
    }
  }
  return CLI_EXIT_OK;
}

int cli_is_nucleus_option(int c)
{
  return c > CLI_OPT_NUCLEUS && c <= CLI_OPT_TAU_TETHER;
}

/* A count that may be zero (--crosslinks 0, --tethers 0). */
static int count_option(const char *cmd, const char *opt, const char *text,
                        size_t *out)
{
  if (shellbd_parse_size(text, out) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s: expected a non-negative integer, got "
                           "'%s'", opt, text);
  return CLI_EXIT_OK;
}

/* A rest length: a number >= 0 or 'separation'. */
static int rest_option(const char *cmd, const char *opt, const char *text,
                       int separation_allowed, shellbd_link_params *l)
{
  if (separation_allowed && strcmp(text, "separation") == 0) {
    l->rest_rule = SHELLBD_REST_SEPARATION;
    return CLI_EXIT_OK;
  }
  l->rest_rule = SHELLBD_REST_FIXED;
  return cli_nonnegative_double(cmd, opt, text, &l->rest_length);
}

int cli_nucleus_option(const char *cmd, int c, const char *text, int nucleus,
                       shellbd_polymer_params *p)
{
  if (!cli_is_nucleus_option(c))
    return cli_usage_error(cmd, "internal: not a nucleus option");
  if (!nucleus)
    return cli_usage_error(cmd, "--%s: needs --nucleus",
                           nucleus_options[c - CLI_OPT_NUCLEUS].name);
  switch (c) {
  case CLI_OPT_POLYMER_BEADS:
    return count_option(cmd, "--polymer-beads", text, &p->beads);
  case CLI_OPT_POLYMER_DIAMETER:
    return cli_positive_double(cmd, "--polymer-diameter", text, &p->diameter);
  case CLI_OPT_KEXC_POLYMER:
    return cli_positive_double(cmd, "--kexc-polymer", text, &p->k_exc);
  case CLI_OPT_KP:
    return cli_positive_double(cmd, "--kp", text, &p->chain.stiffness);
  case CLI_OPT_CHAIN_REST:
    return rest_option(cmd, "--chain-rest", text, 0, &p->chain);
  case CLI_OPT_CROSSLINKS:
    return count_option(cmd, "--crosslinks", text, &p->crosslinks);
  case CLI_OPT_KC:
    return cli_positive_double(cmd, "--kc", text, &p->crosslink.stiffness);
  case CLI_OPT_CROSSLINK_REST:
    return rest_option(cmd, "--crosslink-rest", text, 1, &p->crosslink);
  case CLI_OPT_CROSSLINK_SPACING:
    return cli_positive_size(cmd, "--crosslink-spacing", text,
                             &p->crosslink_min_separation);
  case CLI_OPT_CROSSLINK_RULE:
    p->crosslink_rule = shellbd_polymer_crosslink_rule_from_name(text);
    if (p->crosslink_rule < 0)
      return cli_usage_error(cmd, "--crosslink-rule: expected random or "
                             "nearest, got '%s'", text);
    return CLI_EXIT_OK;
  case CLI_OPT_CAPTURE_RADIUS:
    return cli_positive_double(cmd, "--capture-radius", text,
                               &p->capture_radius);
  case CLI_OPT_TETHERS:
    return count_option(cmd, "--tethers", text, &p->tethers);
  case CLI_OPT_KS:
    return cli_positive_double(cmd, "--ks", text, &p->tether.stiffness);
  case CLI_OPT_TETHER_REST:
    return rest_option(cmd, "--tether-rest", text, 1, &p->tether);
  case CLI_OPT_TETHER_MARGIN:
    return cli_nonnegative_double(cmd, "--tether-margin", text,
                                  &p->tether_margin);
  case CLI_OPT_LINK_KIND: {
    int kind = shellbd_network_kind_value(text);
    if (kind < 0)
      return cli_usage_error(cmd, "--link-kind: expected harmonic or pull, "
                             "got '%s'", text);
    p->chain.kind = p->crosslink.kind = p->tether.kind = kind;
    return CLI_EXIT_OK;
  }
  case CLI_OPT_WALK_STEP:
    return cli_positive_double(cmd, "--walk-step", text, &p->walk_step);
  case CLI_OPT_CONFINE_MARGIN:
    return cli_nonnegative_double(cmd, "--confine-margin", text,
                                  &p->confine_margin);
  case CLI_OPT_TAU_POLYMER:
    return cli_nonnegative_double(cmd, "--tau-polymer", text,
                                  &p->tau_polymer);
  default: /* CLI_OPT_TAU_TETHER */
    return cli_nonnegative_double(cmd, "--tau-tether", text, &p->tau_tether);
  }
}

void cli_nucleus_help(void)
{
  shellbd_polymer_params a, c;
  shellbd_nucleus_params_default(&a, SHELLBD_PRESET_PAPER);
  shellbd_nucleus_params_default(&c, SHELLBD_PRESET_AUTHORS_CODE);
  printf("\n"
         "Nucleus (Fig. 4, docs/nucleus.md); defaults paper / authors-code:\n"
         "  --nucleus              add the tethered cross-linked polymer;\n"
         "                         defaults --beads %zu, --radius %g / %.9g,"
         "\n"
         "                         --z %d\n"
         "  --polymer-beads N      N_p (%zu)\n"
         "  --polymer-diameter D   polymer bead diameter, a (%g)\n"
         "  --kexc-polymer K       k_exc,p, f0/a (%g)\n"
         "  --kp K                 chain stiffness k_p, f0/a (%g)\n"
         "  --chain-rest L         chain rest length, a (%g / %g)\n"
         "  --crosslinks N         cross-link pairs N_c (%zu / %zu)\n"
         "  --kc K                 cross-link stiffness, f0/a (%g)\n"
         "  --crosslink-rest L     cross-link rest length, a, or "
         "'separation' (%g)\n"
         "  --crosslink-spacing S  partners at least S apart along the chain "
         "(%zu / %zu)\n"
         "  --crosslink-rule R     random | nearest (%s)\n"
         "  --capture-radius C     nearest rule: largest partner distance, a "
         "(%g)\n"
         "  --tethers N            polymer-shell tethers N_s (%zu)\n"
         "  --ks K                 tether stiffness, f0/a (%g)\n"
         "  --tether-rest L        tether rest length, a, or 'separation'\n"
         "                         (separation / %g)\n"
         "  --tether-margin M      tethered beads within R - M of the centre, "
         "a (%g)\n"
         "  --link-kind K          harmonic | pull, for chain, cross-links, "
         "tethers\n"
         "                         (harmonic / pull)\n"
         "  --walk-step S          random-walk step, a (%g / %.6g)\n"
         "  --confine-margin M     walk kept within R - M, a (%g)\n"
         "  --tau-polymer T        polymer relaxation, cross-link ramp (%g)\n"
         "  --tau-tether T         tether ramp after linking (%g / %g)\n",
         a.shell.beads, a.shell.radius, c.shell.radius, a.shell.z, a.beads,
         a.diameter, a.k_exc, a.chain.stiffness, a.chain.rest_length,
         c.chain.rest_length, a.crosslinks, c.crosslinks,
         a.crosslink.stiffness, a.crosslink.rest_length,
         a.crosslink_min_separation, c.crosslink_min_separation,
         shellbd_polymer_crosslink_rule_name(a.crosslink_rule),
         a.capture_radius, a.tethers, a.tether.stiffness,
         c.tether.rest_length, a.tether_margin, a.walk_step, c.walk_step,
         a.confine_margin, a.tau_polymer, a.tau_tether, c.tau_tether);
}
