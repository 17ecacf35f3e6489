/* cli/cmd_import.c: `shellbd import`, a network from a frame of an XYZ
 * file, with the topology from a bond list (the sidecar of `export
 * --format xyz`, or any "i j [rest [stiffness [kind [origin]]]]" list made
 * elsewhere) or from an existing network file (the frame of a trajectory,
 * e.g. LAMMPS's final state, on a known topology).  shellbd/export.h. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"
#include "validate.h"

static const char cmd[] = "import";

typedef struct {
  const char *xyz, *bonds, *network, *output;
  shellbd_import_params p;
  int species_given;
} import_options;

enum { OPT_BONDS = 256, OPT_NETWORK, OPT_FRAME, OPT_ONE_BASED, OPT_KBOND,
       OPT_SPECIES, OPT_MIXING, OPT_POLES };

static const struct option long_options[] = {
  { "bonds", required_argument, NULL, OPT_BONDS },
  { "network", required_argument, NULL, OPT_NETWORK },
  { "frame", required_argument, NULL, OPT_FRAME },
  { "one-based", no_argument, NULL, OPT_ONE_BASED },
  { "kbond", required_argument, NULL, OPT_KBOND },
  { "species", required_argument, NULL, OPT_SPECIES },
  { "mixing", required_argument, NULL, OPT_MIXING },
  { "poles", required_argument, NULL, OPT_POLES },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(void)
{
  printf(
      "usage: shellbd import frames.xyz --bonds LIST -o shell.net [options]\n"
      "       shellbd import frames.xyz --network shell.net -o state.net\n"
      "\n"
      "A network from one frame of an (extended) XYZ file: positions and\n"
      "species names from the frame, the rest from\n"
      "  --bonds LIST     a bond list: 'i j [rest_length [stiffness [kind\n"
      "                   [origin]]]]' per line (blanks or commas; '#' lines\n"
      "                   skipped; the '# key = value' header that `export\n"
      "                   --format xyz` writes sets species, mixing and\n"
      "                   poles).  A bond without rest length gets its\n"
      "                   length in the frame (the model's rest length).\n"
      "  --network NET    the topology of NET (bead i's species name must\n"
      "                   match the frame's)\n"
      "\n"
      "  --frame K              0-based frame, or last (default last)\n"
      "  -o, --output FILE      network file to write (required)\n"
      "bond lists without a header:\n"
      "  --one-based            indices start at 1 (LAMMPS atom ids)\n"
      "  --kbond K              stiffness of bonds without one, f0/a (100)\n"
      "  --species N:D:K        a species (repeat, in order): name, diameter\n"
      "                         a, k_exc f0/a (default shell:1:100)\n"
      "  --mixing M             code | paper (default paper)\n"
      "  --poles I,J            pole_min, pole_max (default: the extremal\n"
      "                         shell beads along x of the frame)\n"
      "  -h, --help             this help\n");
}

static int parse_species(const char *text, shellbd_species *sp)
{
  char name[64], d[64], k[64];
  const char *c1 = strchr(text, ':');
  const char *c2 = c1 != NULL ? strchr(c1 + 1, ':') : NULL;
  if (c1 == NULL || c2 == NULL || strchr(c2 + 1, ':') != NULL
      || (size_t) (c1 - text) >= sizeof sp->name || c1 == text
      || (size_t) (c2 - c1 - 1) >= sizeof d || strlen(c2 + 1) >= sizeof k)
    return cli_usage_error(cmd, "--species: expected NAME:DIAMETER:KEXC, got "
                           "'%s'", text);
  snprintf(name, sizeof name, "%.*s", (int) (c1 - text), text);
  snprintf(d, sizeof d, "%.*s", (int) (c2 - c1 - 1), c1 + 1);
  snprintf(k, sizeof k, "%s", c2 + 1);
  for (const char *c = name; *c != '\0'; c++)
    if (!(((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z')
           || (*c >= '0' && *c <= '9')) || *c == '_' || *c == '-'))
      return cli_usage_error(cmd, "--species: name '%s': letters, digits, "
                             "'_' or '-' only", name);
  if (shellbd_parse_double(d, &sp->diameter) != SHELLBD_OK
      || !(sp->diameter > 0.0)
      || shellbd_parse_double(k, &sp->k_exc) != SHELLBD_OK
      || !(sp->k_exc >= 0.0))
    return cli_usage_error(cmd, "--species: '%s': diameter > 0 and k_exc >= 0 "
                           "expected", text);
  memcpy(sp->name, name, strlen(name) + 1);  /* checked shorter above */
  return CLI_EXIT_OK;
}

static int parse_option(int c, const char *arg, void *context)
{
  import_options *o = context;
  int rc = CLI_EXIT_OK;
  switch (c) {
  case 'o': o->output = arg; break;
  case OPT_BONDS: o->bonds = arg; break;
  case OPT_NETWORK: o->network = arg; break;
  case OPT_FRAME: rc = cli_frame_spec(cmd, "--frame", arg, 0, &o->p.frame); break;
  case OPT_ONE_BASED: o->p.one_based = 1; break;
  case OPT_KBOND: rc = cli_nonnegative_double(cmd, "--kbond", arg, &o->p.stiffness); break;
  case OPT_SPECIES:
    if (!o->species_given)
      o->p.n_species = 0;
    o->species_given = 1;
    if (o->p.n_species == SHELLBD_MAX_SPECIES)
      return cli_usage_error(cmd, "--species: at most %d species",
                             SHELLBD_MAX_SPECIES);
    rc = parse_species(arg, &o->p.species[o->p.n_species]);
    if (rc == CLI_EXIT_OK)
      o->p.n_species++;
    break;
  case OPT_MIXING:
    if (strcmp(arg, "code") == 0)
      o->p.mixing = SHELLBD_MIXING_CODE;
    else if (strcmp(arg, "paper") == 0)
      o->p.mixing = SHELLBD_MIXING_PAPER;
    else
      return cli_usage_error(cmd, "--mixing: expected code or paper, got "
                             "'%s'", arg);
    break;
  case OPT_POLES: {
    const char *comma = strchr(arg, ',');
    char first[64];
    if (comma == NULL || (size_t) (comma - arg) >= sizeof first)
      return cli_usage_error(cmd, "--poles: expected I,J, got '%s'", arg);
    snprintf(first, sizeof first, "%.*s", (int) (comma - arg), arg);
    if (shellbd_parse_size(first, &o->p.pole_min) != SHELLBD_OK
        || shellbd_parse_size(comma + 1, &o->p.pole_max) != SHELLBD_OK)
      return cli_usage_error(cmd, "--poles: expected two bead indices, got "
                             "'%s'", arg);
    o->p.poles_given = 1;
    break;
  }
  default: return CLI_EXIT_USAGE;
  }
  return rc;
}

static int parse(int argc, char **argv, import_options *o)
{
  shellbd_import_params_default(&o->p);
  int rc = cli_parse_options(cmd, argc, argv, ":o:h", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the XYZ file (see 'shellbd import "
                           "--help')");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  o->xyz = argv[optind];
  if (o->output == NULL)
    return cli_missing(cmd, "-o");
  if ((o->bonds == NULL) == (o->network == NULL))
    return cli_usage_error(cmd, "give exactly one of --bonds and --network");
  if (o->network != NULL
      && (o->species_given || o->p.poles_given || o->p.one_based))
    return cli_usage_error(cmd, "--network: the topology comes from the "
                           "network; --species, --poles and --one-based are "
                           "for --bonds");
  return CLI_EXIT_OK;
}

int shellbd_cli_import(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  import_options o = { 0 };
  int rc = parse(argc, argv, &o);
  if (rc != CLI_EXIT_OK) {
    free(command);
    return rc < 0 ? CLI_EXIT_OK : rc;
  }
  rc = cli_check_output(cmd, "-o", o.output);
  if (rc != CLI_EXIT_OK) {
    free(command);
    return rc;
  }
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  int status;
  if (o.network != NULL) {
    status = shellbd_network_read(o.network, &net, &err);
    if (status == SHELLBD_OK)
      status = shellbd_import_positions(o.xyz, o.p.frame, net, &err);
  } else {
    status = shellbd_import_network(o.xyz, o.bonds, &o.p, &net, &err);
  }
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    free(command);
    return cli_input_error(cmd, status, &err);
  }
  /* Provenance of the import beside that of the network. */
  char frame[32];
  if (o.p.frame == SHELLBD_XYZ_LAST)
    snprintf(frame, sizeof frame, "last");
  else
    snprintf(frame, sizeof frame, "%ld", o.p.frame);
  status = shellbd_meta_setf(net->meta, "import.program", "shellbd %s",
                             shellbd_version());
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(net->meta, "import.command", command);
  if (status == SHELLBD_OK)
    status = shellbd_meta_setf(net->meta, "import.frame", "%s", frame);
  free(command);
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    return cli_runtime_error(cmd, "recording provenance: %s",
                             shellbd_strerror(status));
  }
  status = shellbd_network_save(o.output, net, &err);
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    return cli_library_error(cmd, status, &err);
  }
  if (cli_print_network_summary(stdout, net) == SHELLBD_OK)
    printf(" -> %s\n", o.output);
  shellbd_network_free(net);
  return CLI_EXIT_OK;
}
