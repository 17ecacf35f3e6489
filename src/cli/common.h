/* cli/common.h: what the shellbd subcommands share: their entry points, the
 * exit statuses, one-line error reporting, strict option parsing with range
 * checks, provenance metadata, and the samples (observables and energy)
 * that both `run` and `demo` take along the library's trajectory loop
 * (shellbd/trajectory.h).
 *
 * Conventions of every cli_* function that can fail on user input: it prints
 * exactly one line "shellbd <command>: <option or file:line>: <problem>" on
 * stderr and returns CLI_EXIT_USAGE; on success it returns CLI_EXIT_OK.  The
 * callers therefore only propagate the status. */
#ifndef SHELLBD_CLI_COMMON_H
#define SHELLBD_CLI_COMMON_H

#include <getopt.h>
#include <stdio.h>

#include "shellbd.h"

/* Exit statuses of the program. */
enum {
  CLI_EXIT_OK = 0,
  CLI_EXIT_RUNTIME = 1, /* blow-up, write failure, out of memory */
  CLI_EXIT_USAGE = 2,   /* any bad input: options, numbers, input files */
  /* Not an exit status: the command's help was printed (cli_parse_options),
   * so it stops there and exits with CLI_EXIT_OK.  The only negative value,
   * so that the commands' "rc < 0 ? CLI_EXIT_OK : rc" maps it. */
  CLI_EXIT_HELP = -1
};

/* The subcommands.  argv[0] is the subcommand's name ("build", ...). */
int shellbd_cli_build(int argc, char **argv);
int shellbd_cli_info(int argc, char **argv);
int shellbd_cli_run(int argc, char **argv);
int shellbd_cli_demo(int argc, char **argv);
int shellbd_cli_fit(int argc, char **argv);
int shellbd_cli_scaling(int argc, char **argv);
int shellbd_cli_units(int argc, char **argv);
int shellbd_cli_linescan(int argc, char **argv);
int shellbd_cli_buckling(int argc, char **argv);
int shellbd_cli_plot(int argc, char **argv);
int shellbd_cli_sweep(int argc, char **argv);
int shellbd_cli_merge(int argc, char **argv);
int shellbd_cli_solve(int argc, char **argv);
int shellbd_cli_relax(int argc, char **argv);
int shellbd_cli_export(int argc, char **argv);
int shellbd_cli_import(int argc, char **argv);
int shellbd_cli_compare(int argc, char **argv);
int shellbd_cli_reference(int argc, char **argv);
int shellbd_cli_validate(int argc, char **argv);

/* ---- error reporting ---------------------------------------------------- */

/* "shellbd <cmd>: <message>\n" on stderr; returns CLI_EXIT_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* The same line; returns CLI_EXIT_RUNTIME. */
int cli_runtime_error(const char *cmd, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* The library's message for status; the exit status it maps to (EINVAL and
 * EFORMAT are the user's input, everything else is a runtime failure). */
int cli_library_error(const char *cmd, int status, const shellbd_error *err);

/* The message of a failure to read an input file: exit 2 (the user's
 * input: missing, unreadable or malformed), 1 only when out of memory. */
int cli_input_error(const char *cmd, int status, const shellbd_error *err);
/* CLI_EXIT_OK for SHELLBD_OK, else cli_input_error's message and status:
 * wraps a call of a library reader, rc = cli_input_status(cmd,
 * shellbd_curves_read(..., &err), &err). */
int cli_input_status(const char *cmd, int status, const shellbd_error *err);

/* Writes a double as %.17g, or nothing (an empty cell) when it is NaN. */
void cli_print_cell(FILE *f, double value);

/* The option loop of every subcommand: parses argv with getopt_long from
 * argv[1] (optind = 1, opterr = 0: the messages are ours; shortopts begins
 * with ':' so that a missing value is told apart from an unknown option).
 * In the order given: -h or --help prints help() and returns CLI_EXIT_HELP
 * (help NULL: the caller prints it, when its text depends on the options
 * read so far); an unknown option or a missing value is refused, exit 2,
 * "--name: unknown option (see 'shellbd <cmd> --help')" or "--name:
 * missing value"; every other option is handed to apply(c, optarg,
 * context), whose status other than CLI_EXIT_OK stops the parse and is
 * returned.  apply may be NULL when --help is the only option.  On
 * CLI_EXIT_OK, optind is the first positional argument (getopt_long has
 * moved them all after the options). */
int cli_parse_options(const char *cmd, int argc, char **argv,
                      const char *shortopts, const struct option *longopts,
                      void (*help)(void),
                      int (*apply)(int c, const char *arg, void *context),
                      void *context);

/* Refuses positional arguments beyond `allowed`, starting at argv[first]. */
int cli_no_extra_arguments(const char *cmd, int argc, char **argv, int first,
                           int allowed);

/* ---- strict option values ----------------------------------------------- */

/* Each parses text as the value of option opt with full consumption (the
 * shellbd_parse_* functions) and checks the range in its name. */
int cli_positive_size(const char *cmd, const char *opt, const char *text,
                      size_t *out);
int cli_positive_int(const char *cmd, const char *opt, const char *text,
                     int *out);
int cli_positive_ulong(const char *cmd, const char *opt, const char *text,
                       unsigned long *out);
int cli_positive_double(const char *cmd, const char *opt, const char *text,
                        double *out);
int cli_nonnegative_double(const char *cmd, const char *opt,
                           const char *text, double *out);
int cli_finite_double(const char *cmd, const char *opt, const char *text,
                      double *out);
/* A preset name -> SHELLBD_PRESET_*. */
int cli_preset(const char *cmd, const char *opt, const char *text,
               int *preset);
/* The generator name must be one GSL knows (checked by allocating it). */
int cli_rng_name(const char *cmd, const char *opt, const char *name);
/* The noise generator of a BD run: SHELLBD_NOISE_PHILOX or a GSL name. */
int cli_noise_name(const char *cmd, const char *opt, const char *name);
/* --skin: "auto" (SHELLBD_SKIN_AUTO) or a number >= 0. */
int cli_skin(const char *cmd, const char *opt, const char *text, double *out);
/* The message for a required option that was not given. */
int cli_missing(const char *cmd, const char *opt);

/* A whole number of steps of dt closest to duration, at least `minimum`
 * (shellbd_trajectory_steps); refuses counts too large to represent
 * exactly, blaming opt. */
int cli_step_count(const char *cmd, const char *opt, double duration,
                   double dt, unsigned long long minimum,
                   unsigned long long *steps);

/* A thermal step too large for the BD step's blow-up test (bd.h): the rms
 * displacement of a bead in one step, sqrt(6 kT dt / zeta), at or above
 * SHELLBD_BD_MAX_DISPLACEMENT means that a typical step already moves a
 * bead farther than the test allows.  Refused (exit 2), blaming opt
 * ("--kT" or the stage it names). */
/* An option given twice (argv[1..]: "--name", "--name=value" or "-o",
 * as spelled, up to "--") is refused, exit 2, naming it: taking the last
 * silently hides a mistake in a long command line (docs/formats.md,
 * "Command lines").  The two options made to be repeated, one value each
 * time (import --species, reference --state), are not. */
int cli_repeated_options(const char *cmd, int argc, char **argv);

int cli_thermal_step_check(const char *cmd, const char *opt, double kT,
                           double dt, double drag);

/* Probes that path can be written (a temporary is created and removed),
 * before any work is done. */
int cli_check_output(const char *cmd, const char *opt, const char *path);
/* Opens an atomic output; on failure prints and returns CLI_EXIT_USAGE (the
 * path is the user's input: missing directory, a directory, no write
 * permission). */
int cli_open_output(const char *cmd, const char *opt, const char *path,
                    shellbd_output **out);

/* The header line of a table with observable columns: head, the names of
 * the rows of observe.h's table whose outputs include `outputs`, tail, comma
 * separated, into buffer.  SHELLBD_EINVAL when it does not fit (buffer then
 * holds the truncated line). */
int cli_observable_columns(char *buffer, size_t size, const char *head,
                           unsigned outputs, const char *tail);

/* ---- provenance ---------------------------------------------------------- */

/* "shellbd <argv[0]> <argv[1]> ...": the command line as typed after the
 * program name.  Must be called before cli_parse_options (getopt_long)
 * permutes argv.  Returns NULL when out of memory; the caller frees. */
char *cli_command_line(int argc, char **argv);

/* Sets "program" = "shellbd <version>" and "command" in meta. */
int cli_meta_provenance(shellbd_meta *meta, const char *command);

/* Writes the "# key = value" header: meta with prefix "# ", then the
 * network's meta with prefix "# network." (network may be NULL). */
int cli_write_header(FILE *stream, const shellbd_meta *meta,
                     const shellbd_network *network);

/* ---- network summaries --------------------------------------------------- */

typedef struct {
  size_t shell_beads;         /* beads of species 0 */
  double mean_degree;         /* over shell beads, shell + connect bonds */
  size_t min_degree, max_degree;
  size_t connectivity_bonds;  /* bonds of origin CONNECT */
  size_t components;          /* over all bonds */
} cli_network_stats;

/* Degree statistics of net; degree (N entries, caller-allocated) receives
 * each bead's shell + connect degree.  SHELLBD_ENOMEM when the component
 * count runs out of memory. */
int cli_network_stats_compute(const shellbd_network *net, size_t *degree,
                              cli_network_stats *stats);

/* "<N> beads, <M> bonds (<k> connectivity), mean degree <z>, degree
 * <min>..<max>, <c> component(s)" without a newline.  Returns a status
 * as cli_network_stats_compute (or SHELLBD_EIO for a failed write). */
int cli_print_network_summary(FILE *stream, const shellbd_network *net);

/* Builds the shell of p (p->mixing set from preset here) and records
 * "program", "command" and "preset" in its meta.  Prints the one-line
 * message on failure; returns an exit status. */
int cli_build_network(const char *cmd, const shellbd_build_params *p,
                      int preset, const char *command,
                      shellbd_network **out);

/* The zero-temperature descent for net (SHELLBD_ZEROT_DESCENT_*): the
 * minimiser when it holds beads of any species but the shell's (a
 * nucleus, whose polymer makes the gradient flow crawl: docs/nucleus.md),
 * else the flow. */
int cli_auto_descent(const shellbd_network *net);

/* ---- samples of a BD run (the loop: shellbd/trajectory.h) ---------------- */

/* One sample: the state after `step` steps (time = step * dt). */
typedef struct {
  unsigned long long step;
  double time;                 /* tau */
  shellbd_observables obs;
  shellbd_energy energy;       /* at the run's tension, f0 a */
  const double *r;             /* positions of this state (3N) */
} cli_sample;

/* Called for each sample, step 0 included; a nonzero return (a status)
 * stops the loop and is returned. */
typedef int (*cli_sample_fn)(void *context, const shellbd_network *net,
                             const cli_sample *sample, shellbd_error *err);

typedef struct {
  shellbd_bd_params bd;           /* dt, textbook drag and kT, tension */
  unsigned long long steps;       /* Euler-Maruyama steps */
  unsigned long long sample_steps;/* steps between samples (>= 1) */
  const char *rng;                /* noise generator (noise.h) */
  unsigned long seed;
  double skin;                    /* neighbour-list skin, a */
} cli_trajectory_params;

/* Integrates r (3N, updated in place; starts at the network's state or any
 * other) for p->steps steps with shellbd_trajectory_run, sampling every
 * p->sample_steps steps and at step 0.  Returns the first failing status
 * (SHELLBD_EBLOWUP with the library's message, or the callback's). */
int cli_trajectory(const shellbd_network *net, double *r,
                   const cli_trajectory_params *p, cli_sample_fn on_sample,
                   void *context, shellbd_error *err);

/* Number of samples cli_trajectory produces: steps / sample_steps + 1. */
unsigned long long cli_sample_count(const cli_trajectory_params *p);

/* ---- nucleus options (build --nucleus, sweep --nucleus) ------------------ */

/* getopt_long values of --nucleus and of the polymer's options; above every
 * subcommand's own values (256..). */
enum {
  CLI_OPT_NUCLEUS = 1000, CLI_OPT_POLYMER_BEADS, CLI_OPT_POLYMER_DIAMETER,
  CLI_OPT_KEXC_POLYMER, CLI_OPT_KP, CLI_OPT_CHAIN_REST, CLI_OPT_CROSSLINKS,
  CLI_OPT_KC, CLI_OPT_CROSSLINK_REST, CLI_OPT_CROSSLINK_SPACING,
  CLI_OPT_CROSSLINK_RULE, CLI_OPT_CAPTURE_RADIUS, CLI_OPT_TETHERS, CLI_OPT_KS,
  CLI_OPT_TETHER_REST, CLI_OPT_TETHER_MARGIN, CLI_OPT_LINK_KIND,
  CLI_OPT_WALK_STEP, CLI_OPT_CONFINE_MARGIN, CLI_OPT_TAU_POLYMER,
  CLI_OPT_TAU_TETHER
};
/* Entries of the nucleus table, --nucleus included. */
#define CLI_NUCLEUS_OPTIONS (CLI_OPT_TAU_TETHER - CLI_OPT_NUCLEUS + 1)

/* options (terminated by a NULL name) followed by the nucleus options and
 * the terminator, into out of `capacity` entries.  Returns 0, or -1 when
 * capacity is too small (a programming error). */
int cli_options_with_nucleus(const struct option *options,
                             struct option *out, size_t capacity);

/* A first pass over argv with options (which must include the nucleus
 * table): *nucleus = 1 when --nucleus is given, *preset from the last
 * option whose value is preset_value (--preset), so that every default is
 * known before the second pass reads the values.  Only a bad preset is
 * reported here (exit status); every other error is the second pass's. */
int cli_nucleus_prescan(const char *cmd, int argc, char **argv,
                        const struct option *options, int preset_value,
                        int *nucleus, int *preset);

/* 1 when c is one of the polymer's options (not --nucleus itself). */
int cli_is_nucleus_option(int c);

/* Parses polymer option c with value text into p ("--kp: needs --nucleus"
 * when nucleus is 0).  The option names and ranges are those of
 * docs/nucleus.md's table. */
int cli_nucleus_option(const char *cmd, int c, const char *text, int nucleus,
                       shellbd_polymer_params *p);

/* Prints the nucleus section of a help text: every option with its
 * defaults under both presets. */
void cli_nucleus_help(void);

/* ---- sweeps (cmd_sweep.c; shared with the MPI driver) --------------------- */

typedef struct {
  shellbd_sweep_plan plan;
  const char *output, *shells_output, *workdir;
  size_t jobs, slice, slice_count;
  int slice_given, resume, progress, help, quiet_merge;
  const char *name;  /* the command in messages: "sweep" when NULL, "merge" */
  double checkpoint_seconds;
} cli_sweep_options;

/* Parses `sweep` options (help printed: o->help set, CLI_EXIT_OK). */
int cli_sweep_parse(int argc, char **argv, cli_sweep_options *o);
/* The work directory (created) into buffer. */
int cli_sweep_workdir(const cli_sweep_options *o, char *buffer, size_t size);
/* Saves the plan, or checks the saved one (and --resume). */
int cli_sweep_prepare(const cli_sweep_options *o, const char *workdir,
                      const char *command);
/* Merges the results of the work directories into o->output. */
int cli_sweep_merge_outputs(const cli_sweep_options *o,
                            const char *const *workdirs, size_t n_workdirs,
                            const char *command);

#endif
