/* cli/cmd_units.c: `shellbd units`, the simulation's units in physical
 * units (Methods: a = 0.7 um, T = 300 K give f0 = 5.9 pN, k_bond = 100 f0/a
 * = 0.8 nN/um, tau ~ 1 us), as "key: value unit" lines:
 *   f0 = k_B T / (kT_sim a),  f0/a,  k_bond f0/a,
 *   tau = zeta_phys a / (zeta_sim f0) with the Stokes drag zeta_phys =
 *   3 pi eta a, for both presets (zeta_sim = 1 for paper, 1/kT for
 *   authors-code), and what the authors-code preset's kT_eff = 1 f0 a
 *   means physically.  shellbd/units.h and docs/analysis.md derive them. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "common.h"

static const char cmd[] = "units";

static const double default_kbond = 100.0;   /* f0/a, Methods */

typedef struct {
  double a, temperature, kT_sim, viscosity, kbond;
} units_options;

enum { OPT_A = 256, OPT_TEMPERATURE, OPT_KT_SIM, OPT_VISCOSITY, OPT_KBOND };

static const struct option long_options[] = {
  { "a", required_argument, NULL, OPT_A },
  { "temperature", required_argument, NULL, OPT_TEMPERATURE },
  { "kT-sim", required_argument, NULL, OPT_KT_SIM },
  { "viscosity", required_argument, NULL, OPT_VISCOSITY },
  { "kbond", required_argument, NULL, OPT_KBOND },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(void)
{
  printf("usage: shellbd units [--a 0.7um] [--temperature 300K] "
         "[--kT-sim 1e-3]\n"
         "                     [--viscosity 1mPa.s] [--kbond 100]\n"
         "\n"
         "The simulation units in SI and lab units: f0 = k_B T / (kT_sim a)"
         ", the\nstiffness unit f0/a, k_bond, the energy unit f0 a and the "
         "time unit\ntau = zeta a / (zeta_sim f0) of a bead with the Stokes "
         "drag zeta = 3 pi eta a,\nunder both presets.  Prints 'key: value "
         "unit' lines.\n"
         "\n"
         "  --a L            bead diameter: 0.7um, 700nm, 7e-7m (bare: um; "
         "default 0.7um)\n"
         "  --temperature T  300K (default 300K)\n"
         "  --kT-sim K       the simulation kT that is T, f0 a (default "
         "1e-3)\n"
         "  --viscosity E    of the medium: 1mPa.s, 1cP, 1e-3Pa.s (bare: "
         "Pa.s;\n"
         "                   default 1mPa.s, water)\n"
         "  --kbond K        a bond stiffness to convert, f0/a (default "
         "100)\n"
         "  -h, --help       this help\n");
}

static int parse_quantity(const char *opt, const char *text, int quantity,
                          double *out)
{
  shellbd_error err = { 0 };
  if (shellbd_units_parse(text, quantity, out, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s: %s", opt, err.message);
  return CLI_EXIT_OK;
}

static int parse_option(int c, const char *arg, void *context)
{
  units_options *o = context;
  switch (c) {
  case OPT_A: return parse_quantity("--a", arg, SHELLBD_UNITS_LENGTH, &o->a);
  case OPT_TEMPERATURE:
    return parse_quantity("--temperature", arg, SHELLBD_UNITS_TEMPERATURE,
                          &o->temperature);
  case OPT_KT_SIM:
    return cli_positive_double(cmd, "--kT-sim", arg, &o->kT_sim);
  case OPT_VISCOSITY:
    return parse_quantity("--viscosity", arg, SHELLBD_UNITS_VISCOSITY,
                          &o->viscosity);
  case OPT_KBOND: return cli_positive_double(cmd, "--kbond", arg, &o->kbond);
  default: return CLI_EXIT_USAGE;
  }
}

static int parse_options(int argc, char **argv, units_options *o)
{
  *o = (units_options) {
    .a = SHELLBD_UNITS_LENGTH_DEFAULT,
    .temperature = SHELLBD_UNITS_TEMPERATURE_DEFAULT,
    .kT_sim = SHELLBD_UNITS_KT_SIM_DEFAULT,
    .viscosity = SHELLBD_UNITS_VISCOSITY_DEFAULT, .kbond = default_kbond
  };
  int rc = cli_parse_options(cmd, argc, argv, ":h", long_options, print_help,
                             parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  return cli_no_extra_arguments(cmd, argc, argv, optind, 0);
}

/* A time in s as the most readable of s, ms, us, ns. */
static void print_time(const char *key, double seconds, const char *note)
{
  static const struct { double factor; const char *unit; } scales[] = {
    { 1.0, "s" }, { 1e3, "ms" }, { 1e6, "us" }, { 1e9, "ns" },
  };
  size_t k = 0;
  while (k + 1 < sizeof scales / sizeof scales[0]
         && seconds * scales[k].factor < 1.0)
    k++;
  printf("%s: %.6g %s  (%s)\n", key, seconds * scales[k].factor,
         scales[k].unit, note);
}

int shellbd_cli_units(int argc, char **argv)
{
  units_options o;
  int rc = parse_options(argc, argv, &o);
  if (rc != CLI_EXIT_OK)
    return rc < 0 ? CLI_EXIT_OK : rc;
  shellbd_units_params p;
  shellbd_units_params_default(&p);
  p.length = o.a;
  p.temperature = o.temperature;
  p.kT_sim = o.kT_sim;
  p.viscosity = o.viscosity;
  p.drag = 1.0;
  shellbd_units paper, code, code_hot;
  shellbd_error err = { 0 };
  if (shellbd_units_compute(&p, &paper, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s", err.message);
  /* authors-code: drift kT F dt, i.e. zeta_sim = 1/kT, at the nominal f0 */
  p.drag = 1.0 / o.kT_sim;
  if (shellbd_units_compute(&p, &code, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s", err.message);
  /* authors-code as sampled: kT_eff = 1 f0 a is the temperature T */
  p.kT_sim = 1.0;
  if (shellbd_units_compute(&p, &code_hot, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s", err.message);

  printf("a: %.6g um\n", paper.length * 1e6);
  printf("temperature: %.6g K\n", o.temperature);
  printf("kT_sim: %.6g f0 a\n", o.kT_sim);
  printf("viscosity: %.6g mPa s\n", o.viscosity * 1e3);
  printf("kBT: %.6g J = %.6g pN nm\n", paper.kBT, paper.kBT * 1e21);
  printf("f0: %.6g pN  (k_B T / (kT_sim a); the paper: 5.9 pN)\n",
         paper.force * 1e12);
  printf("energy_unit: %.6g J = %.6g k_B T  (f0 a)\n", paper.energy,
         paper.energy / paper.kBT);
  printf("stiffness_unit: %.6g nN/um = %.6g pN/um  (f0/a)\n",
         paper.stiffness * 1e3, paper.stiffness * 1e6);
  printf("kbond: %.6g f0/a = %.6g nN/um  (the paper: 100 f0/a = 0.8 "
         "nN/um)\n", o.kbond, o.kbond * paper.stiffness * 1e3);
  printf("stokes_drag: %.6g N s/m  (3 pi eta a)\n", paper.stokes_drag);
  printf("diffusion: %.6g um^2/s  (k_B T / (3 pi eta a))\n",
         paper.diffusion * 1e12);
  print_time("time_unit_paper", paper.time,
             "preset paper: zeta_sim = 1, tau = 3 pi eta a^2 / f0");
  print_time("time_unit_authors_code", code.time,
             "preset authors-code: zeta_sim = 1/kT_sim; the paper's "
             "'tau ~ 1 us'");
  printf("authors_code_sampled_kT: 1 f0 a = %.6g K at f0 = %.6g pN  (its "
         "noise samples kT_eff = 1)\n", o.temperature / o.kT_sim,
         paper.force * 1e12);
  printf("authors_code_f0_at_T: %.6g fN  (f0 = k_B T / a, if kT_eff = 1 is "
         "T)\n", code_hot.force * 1e15);
  printf("authors_code_kbond_at_T: %.6g pN/um\n",
         o.kbond * code_hot.stiffness * 1e6);
  print_time("authors_code_time_unit_at_T", code_hot.time,
             "zeta_sim = 1/kT_sim with f0 = k_B T / a");
  return CLI_EXIT_OK;
}
