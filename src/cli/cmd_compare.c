/* cli/cmd_compare.c: `shellbd compare REFERENCE CANDIDATE`, the agreement
 * of a candidate table with a reference one (shellbd/compare.h): a table
 * of quantities on stdout, exit 0 when all agree, 1 when some disagree, 2
 * when an input is unreadable or an option is bad. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>

#include "common.h"
#include "validate.h"

static const char cmd[] = "compare";

enum { OPT_RTOL = 256, OPT_ATOL, OPT_Z, OPT_KEY, OPT_IGNORE, OPT_COUNT,
       OPT_QUIET };

static const struct option long_options[] = {
  { "rtol", required_argument, NULL, OPT_RTOL },
  { "atol", required_argument, NULL, OPT_ATOL },
  { "z", required_argument, NULL, OPT_Z },
  { "key", required_argument, NULL, OPT_KEY },
  { "ignore", required_argument, NULL, OPT_IGNORE },
  { "count", required_argument, NULL, OPT_COUNT },
  { "quiet", no_argument, NULL, OPT_QUIET },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(void)
{
  printf(
      "usage: shellbd compare REFERENCE CANDIDATE [options]\n"
      "\n"
      "Compares two CSV tables (docs/formats.md) quantity by quantity.  Rows\n"
      "are matched by their key columns; a column X is\n"
      "  stochastic    when the reference has X_se: agreement when\n"
      "                |c - r| / sqrt(se_r^2 + se_c^2) <= z\n"
      "  deterministic otherwise: agreement when |c - r| <= atol + rtol |r|\n"
      "  text          when it is not all numbers: equal text.\n"
      "Settings not given here come from the reference's '# compare.<name>'\n"
      "metadata, else the defaults.\n"
      "\n"
      "  --rtol R      relative tolerance (default 1e-12)\n"
      "  --atol A      absolute tolerance (default 1e-12)\n"
      "  --z Z         largest |z| that agrees (default 4)\n"
      "  --key COLS    key columns, comma list (default: compare.key, else\n"
      "                those of the documented formats: state, bead, beads,\n"
      "                radius, kbond, kT, preset, force, tension, direction,\n"
      "                shell; none: rows by position)\n"
      "  --ignore COLS columns not compared\n"
      "  --count COL   the column of sample counts n behind each mean (a\n"
      "                sweep's shells): z becomes Welch's t with the Welch-\n"
      "                Satterthwaite degrees of freedom, as the normal z of\n"
      "                the same p-value\n"
      "  --quiet       no table, only the summary line\n"
      "  -h, --help    this help\n"
      "\n"
      "Exit status: 0 all agree, 1 some disagree, 2 unreadable input or bad "
      "option.\n");
}

typedef struct {
  shellbd_compare_params p;
  int quiet;
} compare_options;

static int parse_option(int c, const char *arg, void *context)
{
  compare_options *o = context;
  switch (c) {
  case OPT_RTOL: return cli_nonnegative_double(cmd, "--rtol", arg, &o->p.rtol);
  case OPT_ATOL: return cli_nonnegative_double(cmd, "--atol", arg, &o->p.atol);
  case OPT_Z: return cli_positive_double(cmd, "--z", arg, &o->p.z);
  case OPT_KEY: o->p.key = arg; return CLI_EXIT_OK;
  case OPT_IGNORE: o->p.ignore = arg; return CLI_EXIT_OK;
  case OPT_COUNT: o->p.count = arg; return CLI_EXIT_OK;
  case OPT_QUIET: o->quiet = 1; return CLI_EXIT_OK;
  default: return CLI_EXIT_USAGE;
  }
}

int shellbd_cli_compare(int argc, char **argv)
{
  compare_options o = { .quiet = 0 };
  shellbd_compare_params_default(&o.p);
  int rc = cli_parse_options(cmd, argc, argv, ":h", long_options, print_help,
                             parse_option, &o);
  if (rc != CLI_EXIT_OK)
    return rc == CLI_EXIT_HELP ? CLI_EXIT_OK : rc;
  if (argc - optind < 2)
    return cli_usage_error(cmd, "expected REFERENCE and CANDIDATE (see "
                           "'shellbd compare --help')");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 2);
  if (rc != CLI_EXIT_OK)
    return rc;
  shellbd_compare_result *r = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_compare_files(argv[optind], argv[optind + 1], &o.p, &r,
                                     &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  if (o.quiet) {
    if (r->not_compared > 0)
      printf("%zu quantities: %zu agree, %zu disagree, %zu not compared (no cell)\n",
             r->n_quantities, r->agree, r->disagree, r->not_compared);
    else
      printf("%zu quantities: %zu agree, %zu disagree\n", r->n_quantities,
             r->agree, r->disagree);
  } else if (shellbd_compare_write(stdout, r) != SHELLBD_OK) {
    shellbd_compare_result_free(r);
    return cli_runtime_error(cmd, "write error on standard output");
  }
  /* agreement is every quantity compared and agreeing */
  rc = r->disagree > 0 || r->not_compared > 0 ? CLI_EXIT_RUNTIME : CLI_EXIT_OK;
  shellbd_compare_result_free(r);
  return rc;
}
