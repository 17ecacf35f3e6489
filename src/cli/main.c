/* cli/main.c: the shellbd program's entry point.  Dispatches
 *   shellbd <command> [options]
 * to the subcommands of cli/cmd_*.c, answers --version and --help, and
 * turns a failed write to standard output into a runtime failure, so that
 * no command reports success with a truncated answer. */
#include <stdio.h>
#include <string.h>

#include "common.h"

typedef struct {
  const char *name;
  int (*run)(int argc, char **argv);
  const char *summary;
} command_entry;

static const command_entry commands[] = {
  { "build", shellbd_cli_build, "build a bonded shell network (Methods)" },
  { "info", shellbd_cli_info, "describe a network file" },
  { "run", shellbd_cli_run, "Brownian dynamics of a shell under tension" },
  { "sweep", shellbd_cli_sweep,
    "the paper's protocol over tensions, shells and parameters" },
  { "merge", shellbd_cli_merge, "combine the slices of a sweep" },
  { "solve", shellbd_cli_solve,
    "zero-temperature tension-strain curve (KINSOL, CVODE)" },
  { "relax", shellbd_cli_relax, "zero-temperature steady state at one tension" },
  { "demo", shellbd_cli_demo,
    "tension-extension table of a small shell, nothing written" },
  { "fit", shellbd_cli_fit, "Eq. 3 two-regime fit of a curve or an experiment" },
  { "scaling", shellbd_cli_scaling, "power laws of k1, k2, l1, l2 with R (Fig. 1)" },
  { "units", shellbd_cli_units, "simulation units in pN, nN/um, us" },
  { "linescan", shellbd_cli_linescan, "count buckles in line scans (Fig. 3)" },
  { "buckling", shellbd_cli_buckling, "strain jump and Fourier modes (Fig. 2)" },
  { "plot", shellbd_cli_plot, "figures with gnuplot (PNG, SVG)" },
  { "export", shellbd_cli_export, "the network for LAMMPS, OVITO/ASE (XYZ), ParaView" },
  { "import", shellbd_cli_import, "a network from an XYZ frame and a bond list" },
  { "compare", shellbd_cli_compare, "a result against reference data (tolerance, z)" },
  { "reference", shellbd_cli_reference, "reference energies, forces, T = 0 curves, same-noise BD" },
  { "validate", shellbd_cli_validate,
    "another implementation against the whole reference ladder" },
};

static const size_t n_commands = sizeof commands / sizeof commands[0];

static void print_usage(FILE *stream)
{
  fprintf(stream,
          "usage: shellbd <command> [options]\n"
          "       shellbd <command> --help\n"
          "       shellbd --version\n"
          "\n"
          "Brownian dynamics of biopolymeric shells (Banigan, Stephens and "
          "Marko,\nBiophys. J. 2017).  Lengths in bead diameters a, forces "
          "in f0, time in tau.\n\ncommands:\n");
  for (size_t i = 0; i < n_commands; i++)
    fprintf(stream, "  %-6s %s\n", commands[i].name, commands[i].summary);
  fprintf(stream, "  %-6s %s\n", "help", "this list, or 'help <command>'");
}

static const command_entry *find_command(const char *name)
{
  for (size_t i = 0; i < n_commands; i++)
    if (strcmp(commands[i].name, name) == 0)
      return &commands[i];
  return NULL;
}

/* "shellbd help build" is "shellbd build --help". */
static int help(int argc, char **argv)
{
  if (argc < 2) {
    print_usage(stdout);
    return CLI_EXIT_OK;
  }
  const command_entry *command = find_command(argv[1]);
  if (command == NULL)
    return cli_usage_error("help", "'%s': unknown command", argv[1]);
  char option[] = "--help";
  char *help_argv[] = { argv[1], option, NULL };
  return command->run(2, help_argv);
}

static int dispatch(int argc, char **argv)
{
  if (argc < 2) {
    fprintf(stderr, "shellbd: missing command (see 'shellbd --help')\n");
    return CLI_EXIT_USAGE;
  }
  const char *name = argv[1];
  if (strcmp(name, "--version") == 0 || strcmp(name, "-V") == 0) {
    printf("shellbd %s\n", shellbd_version());
    return CLI_EXIT_OK;
  }
  if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
    print_usage(stdout);
    return CLI_EXIT_OK;
  }
  if (strcmp(name, "help") == 0)
    return help(argc - 1, argv + 1);
  const command_entry *command = find_command(name);
  if (command == NULL) {
    fprintf(stderr, "shellbd: '%s': unknown command (see 'shellbd --help')\n",
            name);
    return CLI_EXIT_USAGE;
  }
  int rc = cli_repeated_options(command->name, argc - 1, argv + 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  return command->run(argc - 1, argv + 1);
}

int main(int argc, char **argv)
{
  int rc = dispatch(argc, argv);
  /* A failed command has already said why, in its one line. */
  if ((fflush(stdout) != 0 || ferror(stdout)) && rc == CLI_EXIT_OK) {
    fprintf(stderr, "shellbd: write error on standard output\n");
    rc = CLI_EXIT_RUNTIME;
  }
  return rc;
}
