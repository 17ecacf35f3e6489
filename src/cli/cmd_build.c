/* cli/cmd_build.c: `shellbd build`, the shell construction of the Methods
 * (place N beads on a sphere of radius 2R, relax under Eq. 1 while the
 * radius shrinks to R, bond each bead to z..z_max neighbours, connect the
 * components; shellbd/build.h) written to a network file with its
 * provenance.  With --nucleus: the shell with a cross-linked polymer
 * tethered inside (shellbd/polymer.h, docs/nucleus.md), defaults of the
 * --preset given. */
#include <getopt.h>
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
} build_options;

enum {
  OPT_BEADS = 256, OPT_RADIUS, OPT_Z, OPT_ZMAX, OPT_KBOND, OPT_KEXC,
  OPT_SEED, OPT_PRESET, OPT_TAU, OPT_DT, OPT_RNG, OPT_ANNULUS_START,
  OPT_ANNULUS_STEP,
  OPT_NUCLEUS, OPT_POLYMER_BEADS, OPT_POLYMER_DIAMETER, OPT_KEXC_POLYMER,
  OPT_KP, OPT_CHAIN_REST, OPT_CROSSLINKS, OPT_KC, OPT_CROSSLINK_REST,
  OPT_CROSSLINK_SPACING, OPT_CROSSLINK_RULE, OPT_CAPTURE_RADIUS, OPT_TETHERS,
  OPT_KS, OPT_TETHER_REST, OPT_TETHER_MARGIN, OPT_LINK_KIND, OPT_WALK_STEP,
  OPT_CONFINE_MARGIN, OPT_TAU_POLYMER, OPT_TAU_TETHER
};

static const struct option long_options[] = {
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
  { "nucleus", no_argument, NULL, OPT_NUCLEUS },
  { "polymer-beads", required_argument, NULL, OPT_POLYMER_BEADS },
  { "polymer-diameter", required_argument, NULL, OPT_POLYMER_DIAMETER },
  { "kexc-polymer", required_argument, NULL, OPT_KEXC_POLYMER },
  { "kp", required_argument, NULL, OPT_KP },
  { "chain-rest", required_argument, NULL, OPT_CHAIN_REST },
  { "crosslinks", required_argument, NULL, OPT_CROSSLINKS },
  { "kc", required_argument, NULL, OPT_KC },
  { "crosslink-rest", required_argument, NULL, OPT_CROSSLINK_REST },
  { "crosslink-spacing", required_argument, NULL, OPT_CROSSLINK_SPACING },
  { "crosslink-rule", required_argument, NULL, OPT_CROSSLINK_RULE },
  { "capture-radius", required_argument, NULL, OPT_CAPTURE_RADIUS },
  { "tethers", required_argument, NULL, OPT_TETHERS },
  { "ks", required_argument, NULL, OPT_KS },
  { "tether-rest", required_argument, NULL, OPT_TETHER_REST },
  { "tether-margin", required_argument, NULL, OPT_TETHER_MARGIN },
  { "link-kind", required_argument, NULL, OPT_LINK_KIND },
  { "walk-step", required_argument, NULL, OPT_WALK_STEP },
  { "confine-margin", required_argument, NULL, OPT_CONFINE_MARGIN },
  { "tau-polymer", required_argument, NULL, OPT_TAU_POLYMER },
  { "tau-tether", required_argument, NULL, OPT_TAU_TETHER },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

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
         "  --preset P         paper | authors-code: the mixing rule "
         "(default paper)\n"
         "  --tau-build T      relaxation time tau_1 (default %g)\n"
         "  --dt DT            relaxation time step (default %g)\n"
         "  --rng NAME         GSL generator (default %s)\n"
         "  --annulus-start A  first annulus radius / spacing (default %g)\n"
         "  --annulus-step A   annulus width / spacing (default %g)\n"
         "  -o, --output FILE  network file to write (required)\n"
         "  -h, --help         this help\n",
         d.z, d.z_max, d.k_bond, d.k_exc, d.seed, d.tau_build, d.dt, d.rng,
         d.annulus_start, d.annulus_step);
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

/* The long name of option value c. */
static const char *option_name(int c)
{
  for (const struct option *opt = long_options; opt->name != NULL; opt++)
    if (opt->val == c)
      return opt->name;
  return "?";
}

/* A count that may be zero (--crosslinks 0, --tethers 0). */
static int count_option(const char *opt, const char *text, size_t *out)
{
  if (shellbd_parse_size(text, out) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s: expected a non-negative integer, got "
                           "'%s'", opt, text);
  return CLI_EXIT_OK;
}

/* The options of --nucleus; CLI_EXIT_USAGE for any other c. */
static int parse_polymer_option(int c, shellbd_polymer_params *p)
{
  switch (c) {
  case OPT_POLYMER_BEADS: return count_option("--polymer-beads", optarg,
                                              &p->beads);
  case OPT_POLYMER_DIAMETER:
    return cli_positive_double(cmd, "--polymer-diameter", optarg,
                               &p->diameter);
  case OPT_KEXC_POLYMER:
    return cli_positive_double(cmd, "--kexc-polymer", optarg, &p->k_exc);
  case OPT_KP:
    return cli_positive_double(cmd, "--kp", optarg, &p->chain.stiffness);
  case OPT_CHAIN_REST:
    p->chain.rest_rule = SHELLBD_REST_FIXED;
    return cli_nonnegative_double(cmd, "--chain-rest", optarg,
                                  &p->chain.rest_length);
  case OPT_CROSSLINKS:
    return count_option("--crosslinks", optarg, &p->crosslinks);
  case OPT_KC:
    return cli_positive_double(cmd, "--kc", optarg, &p->crosslink.stiffness);
  case OPT_CROSSLINK_REST:
    if (strcmp(optarg, "separation") == 0) {
      p->crosslink.rest_rule = SHELLBD_REST_SEPARATION;
      return CLI_EXIT_OK;
    }
    p->crosslink.rest_rule = SHELLBD_REST_FIXED;
    return cli_nonnegative_double(cmd, "--crosslink-rest", optarg,
                                  &p->crosslink.rest_length);
  case OPT_CROSSLINK_SPACING:
    return cli_positive_size(cmd, "--crosslink-spacing", optarg,
                             &p->crosslink_min_separation);
  case OPT_CROSSLINK_RULE:
    p->crosslink_rule = shellbd_polymer_crosslink_rule_from_name(optarg);
    if (p->crosslink_rule < 0)
      return cli_usage_error(cmd, "--crosslink-rule: expected random or "
                             "nearest, got '%s'", optarg);
    return CLI_EXIT_OK;
  case OPT_CAPTURE_RADIUS:
    return cli_positive_double(cmd, "--capture-radius", optarg,
                               &p->capture_radius);
  case OPT_TETHERS: return count_option("--tethers", optarg, &p->tethers);
  case OPT_KS:
    return cli_positive_double(cmd, "--ks", optarg, &p->tether.stiffness);
  case OPT_TETHER_REST:
    if (strcmp(optarg, "separation") == 0) {
      p->tether.rest_rule = SHELLBD_REST_SEPARATION;
      return CLI_EXIT_OK;
    }
    p->tether.rest_rule = SHELLBD_REST_FIXED;
    return cli_nonnegative_double(cmd, "--tether-rest", optarg,
                                  &p->tether.rest_length);
  case OPT_TETHER_MARGIN:
    return cli_nonnegative_double(cmd, "--tether-margin", optarg,
                                  &p->tether_margin);
  case OPT_LINK_KIND: {
    int kind = strcmp(optarg, "harmonic") == 0 ? SHELLBD_BOND_HARMONIC
               : strcmp(optarg, "pull") == 0   ? SHELLBD_BOND_PULL : -1;
    if (kind < 0)
      return cli_usage_error(cmd, "--link-kind: expected harmonic or pull, "
                             "got '%s'", optarg);
    p->chain.kind = p->crosslink.kind = p->tether.kind = kind;
    return CLI_EXIT_OK;
  }
  case OPT_WALK_STEP:
    return cli_positive_double(cmd, "--walk-step", optarg, &p->walk_step);
  case OPT_CONFINE_MARGIN:
    return cli_nonnegative_double(cmd, "--confine-margin", optarg,
                                  &p->confine_margin);
  case OPT_TAU_POLYMER:
    return cli_nonnegative_double(cmd, "--tau-polymer", optarg,
                                  &p->tau_polymer);
  case OPT_TAU_TETHER:
    return cli_nonnegative_double(cmd, "--tau-tether", optarg,
                                  &p->tau_tether);
  default: return CLI_EXIT_USAGE;
  }
}

static int parse_option(int c, build_options *o)
{
  shellbd_build_params *b = &o->build;
  switch (c) {
  case OPT_BEADS: return cli_positive_size(cmd, "--beads", optarg, &b->beads);
  case OPT_RADIUS:
    return cli_positive_double(cmd, "--radius", optarg, &b->radius);
  case OPT_Z: return cli_positive_int(cmd, "--z", optarg, &b->z);
  case OPT_ZMAX: return cli_positive_int(cmd, "--zmax", optarg, &b->z_max);
  case OPT_KBOND:
    return cli_positive_double(cmd, "--kbond", optarg, &b->k_bond);
  case OPT_KEXC: return cli_positive_double(cmd, "--kexc", optarg, &b->k_exc);
  case OPT_SEED: return cli_positive_ulong(cmd, "--seed", optarg, &b->seed);
  case OPT_PRESET: return cli_preset(cmd, "--preset", optarg, &o->preset);
  case OPT_TAU:
    return cli_positive_double(cmd, "--tau-build", optarg, &b->tau_build);
  case OPT_DT: return cli_positive_double(cmd, "--dt", optarg, &b->dt);
  case OPT_RNG: b->rng = optarg; return CLI_EXIT_OK;
  case OPT_ANNULUS_START:
    return cli_positive_double(cmd, "--annulus-start", optarg,
                               &b->annulus_start);
  case OPT_ANNULUS_STEP:
    return cli_positive_double(cmd, "--annulus-step", optarg,
                               &b->annulus_step);
  case 'o': o->output = optarg; return CLI_EXIT_OK;
  case OPT_NUCLEUS: return CLI_EXIT_OK; /* seen by find_mode */
  default:
    if (c > OPT_NUCLEUS && c <= OPT_TAU_TETHER) {
      if (!o->nucleus)
        return cli_usage_error(cmd, "--%s: needs --nucleus",
                               option_name(c));
      return parse_polymer_option(c, &o->polymer);
    }
    return CLI_EXIT_USAGE;
  }
}

/* First pass: --nucleus and --preset alone, which choose every default.
 * Errors other than a bad preset are left to the second pass. */
static int find_mode(int argc, char **argv, build_options *o)
{
  optind = 1;
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, ":ho:", long_options, NULL)) != -1) {
    if (c == OPT_NUCLEUS)
      o->nucleus = 1;
    else if (c == OPT_PRESET) {
      int rc = cli_preset(cmd, "--preset", optarg, &o->preset);
      if (rc != CLI_EXIT_OK)
        return rc;
    }
  }
  return CLI_EXIT_OK;
}

/* Returns -1 after --help, else an exit status. */
static int parse_options(int argc, char **argv, build_options *o)
{
  o->preset = SHELLBD_PRESET_PAPER;
  o->nucleus = 0;
  int rc = find_mode(argc, argv, o);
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
  optind = 1;
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, ":ho:", long_options, NULL)) != -1) {
    if (c == 'h') {
      print_help();
      return -1;
    }
    if (c == '?' || c == ':')
      return cli_getopt_error(cmd, c, argv);
    rc = parse_option(c, o);
    if (rc != CLI_EXIT_OK)
      return rc;
  }
  return cli_no_extra_arguments(cmd, argc, argv, optind, 0);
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
  if (rc == CLI_EXIT_OK)
    rc = save(&o, net);
  if (rc == CLI_EXIT_OK)
    rc = report(&o, net);
  shellbd_network_free(net);
  free(command);
  return rc < 0 ? CLI_EXIT_OK : rc;
}
