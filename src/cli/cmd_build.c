/* cli/cmd_build.c: `shellbd build`, the shell construction of the Methods
 * (place N beads on a sphere of radius 2R, relax under Eq. 1 while the
 * radius shrinks to R, bond each bead to z..z_max neighbours, connect the
 * components; shellbd/build.h) written to a network file with its
 * provenance.  With --nucleus: the shell with a cross-linked polymer
 * tethered inside (shellbd/polymer.h, docs/nucleus.md), defaults of the
 * --preset given. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"

static const char cmd[] = "build";

typedef struct {
  shellbd_build_params build;
  int preset;
  const char *output;
  int nucleus;                      /* --nucleus */
  shellbd_polymer_params polymer;   /* its parameters (polymer.shell unused:
                                       the shell's are in build) */
  /* the authors' construction (build.h): NAN / -1 = the preset's */
  double kT;
  int poles;
  double load_fraction;
} build_options;

enum {
  OPT_BEADS = 256, OPT_RADIUS, OPT_Z, OPT_ZMAX, OPT_KBOND, OPT_KEXC,
  OPT_SEED, OPT_PRESET, OPT_TAU, OPT_DT, OPT_RNG, OPT_ANNULUS_START,
  OPT_ANNULUS_STEP, OPT_KT, OPT_POLES, OPT_LOAD_FRACTION
};

/* The shell's options; the nucleus options (common.h) are appended. */
static const struct option shell_options[] = {
  { "beads", required_argument, NULL, OPT_BEADS },
  { "radius", required_argument, NULL, OPT_RADIUS },
  { "z", required_argument, NULL, OPT_Z },
  { "zmax", required_argument, NULL, OPT_ZMAX },
  { "kbond", required_argument, NULL, OPT_KBOND },
  { "kexc", required_argument, NULL, OPT_KEXC },
  { "seed", required_argument, NULL, OPT_SEED },
  { "preset", required_argument, NULL, OPT_PRESET },
  { "tau-build", required_argument, NULL, OPT_TAU },
  { "dt", required_argument, NULL, OPT_DT },
  { "rng", required_argument, NULL, OPT_RNG },
  { "annulus-start", required_argument, NULL, OPT_ANNULUS_START },
  { "annulus-step", required_argument, NULL, OPT_ANNULUS_STEP },
  { "kT", required_argument, NULL, OPT_KT },
  { "poles", required_argument, NULL, OPT_POLES },
  { "load-fraction", required_argument, NULL, OPT_LOAD_FRACTION },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static struct option long_options[sizeof shell_options / sizeof shell_options[0]
                                  + CLI_NUCLEUS_OPTIONS];

static void print_help(void)
{
  shellbd_build_params d;
  shellbd_build_params_default(&d);
  printf("usage: shellbd build --beads N --radius R [options] -o shell.net\n"
         "\n"
         "Builds a shell as in the Methods: N beads placed at random on a\n"
         "sphere of radius 2R, relaxed under the soft repulsion (Eq. 1) while\n"
         "the radius shrinks to R, each bead bonded to z..zmax neighbours,\n"
         "components connected.  Lengths in a, stiffnesses in f0/a, time in "
         "tau.\n"
         "\n"
         "  --beads N          number of beads (required)\n"
         "  --radius R         shell radius, a (required)\n"
         "  --z Z              minimum bonds per bead (default %d)\n"
         "  --zmax Z           maximum bonds per bead (default %d)\n"
         "  --kbond K          bond stiffness, f0/a (default %g)\n"
         "  --kexc K           excluded-volume stiffness, f0/a (default %g)\n"
         "  --seed S           seed of the placement, > 0 (default %lu)\n"
         "  --preset P         paper | authors-code (default paper): the\n"
         "                     mixing rule and, for authors-code, its\n"
         "                     construction: drag 1/kT, box re-centring, 10\n"
         "                     post-bond steps, box poles (docs/model.md)\n"
         "  --kT K             authors-code: build as the code does at its\n"
         "                     kT = K (mobility D = K; default 1, its -y)\n"
         "  --poles RULE       extremal (paper) | box (authors-code): the\n"
         "                     extremal beads along x, or those nearest to\n"
         "                     (+-L/2, 0, 0) of the code's box\n"
         "  --load-fraction F  loaded beads per pole floor(N F), which must\n"
         "                     be 1 (the code's -F; default: one bead)\n"
         "  --tau-build T      relaxation time tau_1 (default %g)\n"
         "  --dt DT            relaxation time step (default %g)\n"
         "  --rng NAME         GSL generator (default %s)\n"
         "  --annulus-start A  first annulus radius / spacing (default %g)\n"
         "  --annulus-step A   annulus width / spacing (default %g)\n"
         "  -o, --output FILE  network file to write (required)\n"
         "  -h, --help         this help\n",
         d.z, d.z_max, d.k_bond, d.k_exc, d.seed, d.tau_build, d.dt, d.rng,
         d.annulus_start, d.annulus_step);
  cli_nucleus_help();
}

static int parse_option(int c, const char *arg, void *context)
{
  build_options *o = context;
  shellbd_build_params *b = &o->build;
  switch (c) {
  case OPT_BEADS: return cli_positive_size(cmd, "--beads", arg, &b->beads);
  case OPT_RADIUS:
    return cli_positive_double(cmd, "--radius", arg, &b->radius);
  case OPT_Z: return cli_positive_int(cmd, "--z", arg, &b->z);
  case OPT_ZMAX: return cli_positive_int(cmd, "--zmax", arg, &b->z_max);
  case OPT_KBOND:
    return cli_positive_double(cmd, "--kbond", arg, &b->k_bond);
  case OPT_KEXC: return cli_positive_double(cmd, "--kexc", arg, &b->k_exc);
  case OPT_SEED: return cli_positive_ulong(cmd, "--seed", arg, &b->seed);
  case OPT_PRESET: return cli_preset(cmd, "--preset", arg, &o->preset);
  case OPT_TAU:
    return cli_positive_double(cmd, "--tau-build", arg, &b->tau_build);
  case OPT_DT: return cli_positive_double(cmd, "--dt", arg, &b->dt);
  case OPT_RNG: b->rng = arg; return CLI_EXIT_OK;
  case OPT_ANNULUS_START:
    return cli_positive_double(cmd, "--annulus-start", arg,
                               &b->annulus_start);
  case OPT_ANNULUS_STEP:
    return cli_positive_double(cmd, "--annulus-step", arg,
                               &b->annulus_step);
  case OPT_KT: return cli_positive_double(cmd, "--kT", arg, &o->kT);
  case OPT_POLES:
    if (strcmp(arg, "extremal") == 0)
      o->poles = SHELLBD_POLES_EXTREMAL;
    else if (strcmp(arg, "box") == 0)
      o->poles = SHELLBD_POLES_BOX;
    else
      return cli_usage_error(cmd, "--poles: expected 'extremal' or 'box', "
                             "got '%s'", arg);
    return CLI_EXIT_OK;
  case OPT_LOAD_FRACTION:
    return cli_positive_double(cmd, "--load-fraction", arg,
                               &o->load_fraction);
  case 'o': o->output = arg; return CLI_EXIT_OK;
  case CLI_OPT_NUCLEUS: return CLI_EXIT_OK; /* seen by the prescan */
  default:
    if (cli_is_nucleus_option(c))
      return cli_nucleus_option(cmd, c, arg, o->nucleus, &o->polymer);
    return CLI_EXIT_USAGE;
  }
}

/* The preset's construction at --kT, then --poles and --load-fraction. */
static int apply_preset(build_options *o)
{
  int code = o->preset == SHELLBD_PRESET_AUTHORS_CODE;
  if (o->nucleus && (!isnan(o->kT) || o->poles >= 0 || o->load_fraction > 0))
    return cli_usage_error(cmd, "--kT, --poles and --load-fraction: for "
                           "empty shells only, not with --nucleus");
  if (o->nucleus)
    return CLI_EXIT_OK;
  if (!isnan(o->kT) && !code)
    return cli_usage_error(cmd, "--kT: only the authors-code preset builds "
                           "at a kT-dependent mobility (paper: drag 1)");
  shellbd_preset_build(o->preset,
                       isnan(o->kT) ? SHELLBD_PRESET_CODE_KT_DEFAULT : o->kT,
                       &o->build);
  if (o->poles >= 0)
    o->build.pole_rule = o->poles;
  o->build.load_fraction = o->load_fraction;
  return CLI_EXIT_OK;
}

/* Returns CLI_EXIT_HELP after --help, else an exit status. */
static int parse_options(int argc, char **argv, build_options *o)
{
  o->preset = SHELLBD_PRESET_PAPER;
  o->nucleus = 0;
  if (cli_options_with_nucleus(shell_options, long_options,
                               sizeof long_options / sizeof long_options[0])
      != 0)
    return cli_runtime_error(cmd, "internal: option table too small");
  /* first pass: --nucleus and --preset choose every default */
  int rc = cli_nucleus_prescan(cmd, argc, argv, long_options, OPT_PRESET,
                               &o->nucleus, &o->preset);
  if (rc != CLI_EXIT_OK)
    return rc;
  shellbd_nucleus_params_default(&o->polymer, o->preset);
  if (o->nucleus) {
    o->build = o->polymer.shell;
  } else {
    shellbd_build_params_default(&o->build);
    o->build.beads = 0;   /* required: no default */
    o->build.radius = 0.0;
  }
  o->output = NULL;
  o->kT = NAN;
  o->poles = -1;
  o->load_fraction = 0;
  rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options,
                         print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 0);
  if (rc != CLI_EXIT_OK)
    return rc;
  return apply_preset(o);
}

/* The checks the user can act on, naming options; the library's own check
 * stays as the last word. */
static int validate(const build_options *o)
{
  const shellbd_build_params *b = &o->build;
  if (b->beads == 0 && !o->nucleus)
    return cli_missing(cmd, "--beads");
  if (b->radius == 0.0 && !o->nucleus)
    return cli_missing(cmd, "--radius");
  if (o->output == NULL)
    return cli_missing(cmd, "-o");
  if (b->z > b->z_max)
    return cli_usage_error(cmd, "--z: %d exceeds --zmax %d", b->z, b->z_max);
  if (b->beads < (size_t) b->z + 1)
    return cli_usage_error(cmd, "--beads: %zu beads are too few for --z %d "
                           "(at least %d needed)", b->beads, b->z, b->z + 1);
  int rc = cli_rng_name(cmd, "--rng", b->rng);
  if (rc != CLI_EXIT_OK)
    return rc;
  shellbd_error err = { 0 };
  int status = shellbd_build_params_check(b, &err);
  if (status == SHELLBD_OK && o->nucleus) {
    shellbd_polymer_params p = o->polymer;
    p.shell = *b;
    p.shell.mixing = shellbd_preset_mixing(o->preset);
    status = shellbd_nucleus_params_check(&p, &err);
  }
  if (status != SHELLBD_OK)
    return cli_library_error(cmd, status, &err);
  /* too large for this machine: refused before anything is allocated */
  double beads = (double) b->beads
                 + (o->nucleus ? (double) o->polymer.beads : 0.0);
  char what[64];
  snprintf(what, sizeof what, "--beads %.0f", beads);
  status = shellbd_resources_check(
      shellbd_resources_build_bytes(beads, (double) b->z_max), what, &err);
  if (status != SHELLBD_OK)
    return cli_runtime_error(cmd, "%s", err.message);
  return cli_check_output(cmd, "-o", o->output);
}

/* cli_build_network for the nucleus: the same provenance. */
static int build_nucleus(const build_options *o, const char *command,
                         shellbd_network **out)
{
  shellbd_polymer_params p = o->polymer;
  p.shell = o->build;
  p.shell.mixing = shellbd_preset_mixing(o->preset);
  shellbd_error err = { 0 };
  int status = shellbd_build_nucleus(&p, out, &err);
  if (status != SHELLBD_OK)
    return cli_library_error(cmd, status, &err);
  status = cli_meta_provenance((*out)->meta, command);
  if (status == SHELLBD_OK)
    status = shellbd_meta_set((*out)->meta, "preset",
                              shellbd_preset_name(o->preset));
  if (status != SHELLBD_OK) {
    shellbd_network_free(*out);
    *out = NULL;
    return cli_runtime_error(cmd, "recording provenance: %s",
                             shellbd_strerror(status));
  }
  return CLI_EXIT_OK;
}

static int save(const build_options *o, const shellbd_network *net)
{
  shellbd_error err = { 0 };
  int status = shellbd_network_save(o->output, net, &err);
  if (status != SHELLBD_OK)
    return cli_runtime_error(cmd, "-o: %s", err.message);
  return CLI_EXIT_OK;
}

/* Write errors on stdout are caught once, by main's final ferror check. */
static int report(const build_options *o, const shellbd_network *net)
{
  printf("%s: ", o->output);
  int status = cli_print_network_summary(stdout, net);
  putchar('\n');
  if (status == SHELLBD_ENOMEM)
    return cli_runtime_error(cmd, "summary: out of memory");
  return CLI_EXIT_OK;
}

int shellbd_cli_build(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  build_options o;
  int rc = parse_options(argc, argv, &o);
  if (rc == CLI_EXIT_OK)
    rc = validate(&o);
  shellbd_network *net = NULL;
  if (rc == CLI_EXIT_OK)
    rc = o.nucleus ? build_nucleus(&o, command, &net)
                   : cli_build_network(cmd, &o.build, o.preset, command, &net);
  if (rc == CLI_EXIT_OK && !o.nucleus
      && o.preset == SHELLBD_PRESET_AUTHORS_CODE
      && shellbd_meta_set_double(net->meta, "build.kT",
                                 1.0 / o.build.drag) != SHELLBD_OK)
    rc = cli_runtime_error(cmd, "recording provenance: out of memory");
  if (rc == CLI_EXIT_OK)
    rc = save(&o, net);
  if (rc == CLI_EXIT_OK)
    rc = report(&o, net);
  shellbd_network_free(net);
  free(command);
  return rc < 0 ? CLI_EXIT_OK : rc;
}
