/* cli/common.c: helpers shared by the shellbd subcommands (cli/common.h):
 * one-line error messages, strict option values with range checks, output
 * probes, provenance metadata, network summaries and the sampled BD loop.
 * No physics here: every number about the model comes from the library. */
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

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

int cli_getopt_error(const char *cmd, int c, char **argv)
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

int cli_missing(const char *cmd, const char *opt)
{
  return cli_usage_error(cmd, "%s: required option missing", opt);
}

int cli_step_count(const char *cmd, const char *opt, double duration,
                   double dt, unsigned long long minimum,
                   unsigned long long *steps)
{
  /* Beyond 2^53 consecutive step counts are no longer distinct doubles, so
   * step * dt would stop naming the sample times. */
  const double largest = 9007199254740992.0;
  double count = floor(duration / dt + 0.5);
  if (!(count <= largest))
    return cli_usage_error(cmd, "%s: %g / dt = %g steps is too many", opt,
                           duration, duration / dt);
  if (count < (double) minimum)
    count = (double) minimum;
  if (count < 1.0)
    return cli_usage_error(cmd, "%s: %g is shorter than half a time step "
                           "(dt = %g)", opt, duration, dt);
  *steps = (unsigned long long) count;
  return CLI_EXIT_OK;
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
  return CLI_EXIT_OK;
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

const char *cli_mixing_name(int mixing)
{
  switch (mixing) {
  case SHELLBD_MIXING_CODE: return "code";
  case SHELLBD_MIXING_PAPER: return "paper";
  default: return "unknown";
  }
}

unsigned long long cli_sample_count(const cli_trajectory_params *p)
{
  return p->steps / p->sample_steps + 1;
}

static int take_sample(const shellbd_network *net, const double *r,
                       unsigned long long step, const cli_trajectory_params *p,
                       shellbd_neighbours *nl, cli_sample *sample,
                       shellbd_error *err)
{
  sample->step = step;
  sample->time = (double) step * p->bd.dt;
  sample->r = r;
  int status = shellbd_observe(net, r, &sample->obs);
  if (status != SHELLBD_OK)
    return shellbd_error_set(err, status, "no shell bead to observe");
  status = shellbd_forces_compute(net, r, p->bd.tension, nl, NULL,
                                  &sample->energy);
  if (status != SHELLBD_OK)
    return shellbd_error_set(err, status,
                             "energy at step %llu: %s", step,
                             shellbd_strerror(status));
  return SHELLBD_OK;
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
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, p->skin);
  if (nl == NULL) {
    shellbd_bd_free(bd);
    return shellbd_error_set(err, SHELLBD_ENOMEM,
                             "out of memory for a neighbour list");
  }
  int status = SHELLBD_OK;
  for (unsigned long long step = 0;; step++) {
    if (step % p->sample_steps == 0) {
      cli_sample sample;
      status = take_sample(net, r, step, p, nl, &sample, err);
      if (status == SHELLBD_OK)
        status = on_sample(context, net, &sample, err);
      if (status != SHELLBD_OK)
        break;
    }
    if (step == p->steps)
      break;
    status = shellbd_bd_step(bd, net, r, &p->bd, err);
    if (status != SHELLBD_OK)
      break;
  }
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
