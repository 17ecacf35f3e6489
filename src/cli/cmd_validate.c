/* cli/cmd_validate.c: `shellbd validate DIR`, the validation ladder of
 * verify/reference/manifest.ini run on a candidate implementation's files
 * (shellbd/validate.h; docs/validating.md), and `shellbd validate --init
 * DIR`, the inputs the candidate needs. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "common.h"
#include "validate.h"

static const char cmd[] = "validate";

enum { OPT_INIT = 256, OPT_REPORT, OPT_MANIFEST };

static const struct option long_options[] = {
  { "init", no_argument, NULL, OPT_INIT },
  { "report", required_argument, NULL, OPT_REPORT },
  { "manifest", required_argument, NULL, OPT_MANIFEST },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static const char default_manifest[] = "verify/reference/manifest.ini";

static void print_help(void)
{
  printf(
      "usage: shellbd validate DIR [--report FILE] [--manifest FILE]\n"
      "       shellbd validate --init DIR [--manifest FILE]\n"
      "\n"
      "The validation ladder of another implementation (docs/validating.md):\n"
      "each check of the manifest compares a stored reference table with the\n"
      "file the candidate wrote into DIR (shellbd compare's rules):\n"
      "  level 1  energy, forces and H v at given states (tolerance)\n"
      "  level 2  T = 0 equilibria along a path, up to the first fold\n"
      "  level 3  the counter-based noise bit for bit, then the same-noise\n"
      "           trajectories (tolerance: round-off growth)\n"
      "  level 4  BD ensemble statistics (Welch z-scores, Bonferroni over\n"
      "           the level's cells at the manifest's family-wise alpha)\n"
      "Prints one row per check (level, check, quantity, worst cell,\n"
      "tolerance, verdict), each disagreeing quantity by name and a line per\n"
      "level.  A check whose file is not in DIR is 'not run', never passed.\n"
      "\n"
      "  --init          write DIR/inputs (networks, states, tensions, the\n"
      "                  F = 0 start, trajectory and protocol parameters) and\n"
      "                  DIR/README.md: what to compute and write back\n"
      "  --report FILE   also write the table as Markdown\n"
      "  --manifest FILE the manifest (default: $SHELLBD_MANIFEST, else\n"
      "                  %s, from the source tree)\n"
      "  -h, --help      this help\n"
      "\n"
      "Exit status: 0 every check run agrees (at least one ran), 1 one\n"
      "disagrees or none ran, 2 unreadable input or bad option.\n",
      default_manifest);
}

typedef struct {
  int init;
  const char *report, *manifest;
} validate_options;

static int parse_option(int c, const char *arg, void *context)
{
  validate_options *o = context;
  switch (c) {
  case OPT_INIT: o->init = 1; return CLI_EXIT_OK;
  case OPT_REPORT: o->report = arg; return CLI_EXIT_OK;
  case OPT_MANIFEST: o->manifest = arg; return CLI_EXIT_OK;
  default: return CLI_EXIT_USAGE;
  }
}

int shellbd_cli_validate(int argc, char **argv)
{
  validate_options opt = { .init = 0, .report = NULL,
                           .manifest = getenv("SHELLBD_MANIFEST") };
  if (opt.manifest == NULL || *opt.manifest == '\0')
    opt.manifest = default_manifest;
  int rc = cli_parse_options(cmd, argc, argv, ":h", long_options, print_help,
                             parse_option, &opt);
  if (rc != CLI_EXIT_OK)
    return rc == CLI_EXIT_HELP ? CLI_EXIT_OK : rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "expected the candidate's directory DIR (see "
                           "'shellbd validate --help')");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (opt.init && opt.report != NULL)
    return cli_usage_error(cmd, "--report: not with --init");
  const char *dir = argv[optind];
  shellbd_error err = { 0 };
  shellbd_validate_manifest *m = NULL;
  int status = shellbd_validate_manifest_read(opt.manifest, &m, &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  if (opt.init) {
    status = shellbd_validate_init(m, dir, &err);
    shellbd_validate_manifest_free(m);
    if (status != SHELLBD_OK)
      return cli_library_error(cmd, status, &err);
    printf("%s: inputs in %s/inputs; what to write back: %s/README.md\n", cmd,
           dir, dir);
    return CLI_EXIT_OK;
  }
  /* A candidate directory that is not there is bad input, not a candidate
   * that wrote nothing. */
  struct stat st;
  const char *problem = NULL;
  if (stat(dir, &st) != 0)
    problem = strerror(errno);
  else if (!S_ISDIR(st.st_mode))
    problem = "not a directory";
  if (problem != NULL) {
    shellbd_validate_manifest_free(m);
    return cli_usage_error(cmd, "%s: %s", dir, problem);
  }
  shellbd_validate_outcome *o = calloc(m->n_checks, sizeof *o);
  if (o == NULL) {
    shellbd_validate_manifest_free(m);
    return cli_runtime_error(cmd, "out of memory");
  }
  status = shellbd_validate_run(m, dir, o, &err);
  if (status != SHELLBD_OK) {
    free(o);
    shellbd_validate_manifest_free(m);
    return cli_input_error(cmd, status, &err);
  }
  size_t ran = 0, bad = 0;
  for (size_t k = 0; k < m->n_checks; k++) {
    ran += o[k].verdict != SHELLBD_VALIDATE_NOT_RUN;
    bad += o[k].verdict == SHELLBD_VALIDATE_DISAGREE;
  }
  rc = CLI_EXIT_OK;
  if (shellbd_validate_write(stdout, m, o, dir, 0) != SHELLBD_OK)
    rc = cli_runtime_error(cmd, "write error on standard output");
  if (rc == CLI_EXIT_OK && opt.report != NULL) {
    shellbd_output *out = NULL;
    rc = cli_open_output(cmd, "--report", opt.report, &out);
    if (rc == CLI_EXIT_OK) {
      if (shellbd_validate_write(shellbd_output_stream(out), m, o, dir, 1)
          != SHELLBD_OK) {
        shellbd_output_abort(out);
        rc = cli_runtime_error(cmd, "%s: write failed", opt.report);
      } else if (shellbd_output_commit(out, &err) != SHELLBD_OK)
        rc = cli_runtime_error(cmd, "%s", err.message);
    }
  }
  if (rc == CLI_EXIT_OK) {
    if (bad > 0)
      printf("validate: DISAGREE (%zu of %zu checks run disagree)\n", bad,
             ran);
    else if (ran == 0)
      printf("validate: nothing validated: no file of the manifest in %s\n",
             dir);
    else
      printf("validate: agree (%zu of %zu checks run, every one agrees)\n",
             ran, m->n_checks);
    rc = bad > 0 || ran == 0 ? CLI_EXIT_RUNTIME : CLI_EXIT_OK;
  }
  for (size_t k = 0; k < m->n_checks; k++)
    shellbd_validate_outcome_clear(&o[k]);
  free(o);
  shellbd_validate_manifest_free(m);
  return rc;
}
