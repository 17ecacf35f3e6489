/* cli/cmd_linescan.c: `shellbd linescan FILE...`, the excess peaks of
 * GFP-lamin A line scans (Methods; Fig. 3 C-E): for each ImageJ/Fiji
 * "Plot Profile" export, smooth, take the outermost local maxima as the
 * boundary of the nucleus and count the peaks between them that exceed the
 * mean signal by at least the threshold (15%); then the mean number of
 * peaks per scan and its SE over the files (the paper: 0.29 +- 0.18
 * relaxed, 0.86 +- 0.14 stretched laminas, 0 with chromatin).  The rules
 * are those of shellbd/linescan.h. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"

static const char cmd[] = "linescan";

typedef struct {
  shellbd_linescan_params p;
  const char *output;
  int first_file;
} linescan_options;

enum { OPT_SMOOTH = 256, OPT_TRUNCATE, OPT_THRESHOLD, OPT_BOUNDARY,
       OPT_BACKGROUND };

static const struct option long_options[] = {
  { "smooth", required_argument, NULL, OPT_SMOOTH },
  { "truncate", required_argument, NULL, OPT_TRUNCATE },
  { "threshold", required_argument, NULL, OPT_THRESHOLD },
  { "boundary-level", required_argument, NULL, OPT_BOUNDARY },
  { "background", required_argument, NULL, OPT_BACKGROUND },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static const char columns[] =
    "file,samples,x_left,x_right,width,mean,level,peaks,positions";

static void print_help(void)
{
  shellbd_linescan_params d;
  shellbd_linescan_params_default(&d);
  printf("usage: shellbd linescan FILE... [options] [-o counts.csv]\n"
         "\n"
         "Counts axial buckles in line scans (ImageJ/Fiji Plot Profile CSV: "
         "X,Y or\nDistance_(microns),Gray_Value, optionally with an index "
         "column, or two bare\ncolumns).  Per file: Gaussian smoothing, the "
         "outermost local maxima above the\nboundary level as the boundary "
         "peaks, the peaks between them exceeding the\nmean signal there by "
         "the threshold; then the mean count +- SE over files.\n"
         "\n"
         "  --smooth S          Gaussian standard deviation, samples (default"
         " %g; 0: none)\n"
         "  --truncate T        kernel half-width, standard deviations "
         "(default %g)\n"
         "  --threshold Q       peaks exceed the mean by this fraction "
         "(default %g)\n"
         "  --boundary-level B  boundary peaks reach min + B (max - min) "
         "(default %g)\n"
         "  --background V      subtracted from the intensity (default %g)\n"
         "  -o, --output FILE   write one row per file: %s\n"
         "  -h, --help          this help\n",
         d.smooth, d.truncate, d.threshold, d.boundary_level, d.background,
         columns);
}

static int parse_option(int c, const char *arg, void *context)
{
  linescan_options *o = context;
  int rc = CLI_EXIT_OK;
  switch (c) {
  case OPT_SMOOTH:
    rc = cli_nonnegative_double(cmd, "--smooth", arg, &o->p.smooth);
    break;
  case OPT_TRUNCATE:
    rc = cli_positive_double(cmd, "--truncate", arg, &o->p.truncate);
    break;
  case OPT_THRESHOLD:
    rc = cli_nonnegative_double(cmd, "--threshold", arg, &o->p.threshold);
    break;
  case OPT_BOUNDARY:
    rc = cli_nonnegative_double(cmd, "--boundary-level", arg,
                                &o->p.boundary_level);
    if (rc == CLI_EXIT_OK && !(o->p.boundary_level < 1.0))
      rc = cli_usage_error(cmd, "--boundary-level: expected a fraction "
                           "below 1, got '%s'", arg);
    break;
  case OPT_BACKGROUND:
    rc = cli_finite_double(cmd, "--background", arg, &o->p.background);
    break;
  case 'o': o->output = arg; break;
  default: return CLI_EXIT_USAGE;
  }
  return rc;
}

static int parse_options(int argc, char **argv, linescan_options *o)
{
  shellbd_linescan_params_default(&o->p);
  o->output = NULL;
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the line-scan files (see 'shellbd "
                           "linescan --help')");
  o->first_file = optind;
  /* the file names go into the counts table as cells */
  for (int k = optind; o->output != NULL && k < argc; k++)
    if (strpbrk(argv[k], ",\"\n") != NULL)
      return cli_usage_error(cmd, "'%s': a file name with a comma or a quote "
                             "cannot be a cell of %s", argv[k], o->output);
  return CLI_EXIT_OK;
}

typedef struct {
  shellbd_linescan_result r;
  double *positions;   /* r.peaks */
} scan;

int shellbd_cli_linescan(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  linescan_options o;
  int rc = parse_options(argc, argv, &o);
  if (rc != CLI_EXIT_OK) {
    free(command);
    return rc < 0 ? CLI_EXIT_OK : rc;
  }
  const size_t files = (size_t) (argc - o.first_file);
  scan *scans = calloc(files, sizeof *scans);
  double *counts = calloc(files, sizeof *counts);
  if (scans == NULL || counts == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  shellbd_output *out = NULL;
  if (rc == CLI_EXIT_OK && o.output != NULL)
    rc = cli_open_output(cmd, "--output", o.output, &out);
  for (size_t k = 0; rc == CLI_EXIT_OK && k < files; k++) {
    const char *path = argv[o.first_file + (int) k];
    shellbd_error err = { 0 };
    shellbd_linescan_profile *profile = NULL;
    int status = shellbd_linescan_read(path, &profile, &err);
    if (status != SHELLBD_OK) {
      rc = cli_input_error(cmd, status, &err);
      break;
    }
    shellbd_linescan_workspace *w = shellbd_linescan_alloc(profile->n);
    if (w == NULL) {
      rc = cli_runtime_error(cmd, "out of memory");
    } else {
      status = shellbd_linescan_analyse(w, profile->x, profile->y, profile->n,
                                        &o.p, &scans[k].r, &err);
      if (status != SHELLBD_OK) {
        rc = cli_usage_error(cmd, "%s: %s", path, err.message);
      } else {
        scans[k].positions = malloc((scans[k].r.peaks + 1) * sizeof(double));
        if (scans[k].positions == NULL)
          rc = cli_runtime_error(cmd, "out of memory");
        for (size_t q = 0; rc == CLI_EXIT_OK && q < scans[k].r.peaks; q++)
          scans[k].positions[q] = profile->x[shellbd_linescan_peak(w, q)];
        counts[k] = (double) scans[k].r.peaks;
      }
    }
    shellbd_linescan_free(w);
    shellbd_linescan_profile_free(profile);
  }
  double mean = NAN, se = NAN;
  if (rc == CLI_EXIT_OK) {
    shellbd_stats_ensemble(counts, files, &mean, &se);
    printf("%-28s %7s %10s %10s %9s %10s %10s %5s  %s\n", "file", "samples",
           "left", "right", "width", "mean", "level", "peaks", "at");
    for (size_t k = 0; k < files; k++) {
      const shellbd_linescan_result *r = &scans[k].r;
      printf("%-28s %7zu %10.4g %10.4g %9.4g %10.4g %10.4g %5zu ",
             argv[o.first_file + (int) k], r->samples, r->x_left, r->x_right,
             r->x_right - r->x_left, r->mean, r->level, r->peaks);
      for (size_t q = 0; q < r->peaks; q++)
        printf(" %.4g", scans[k].positions[q]);
      putchar('\n');
    }
    printf("mean peaks per scan: %.4g +- %.2g (SE over %zu file%s; threshold "
           "%g above the mean, smoothing %g samples)\n", mean,
           files > 1 ? se : NAN, files, files == 1 ? "" : "s", o.p.threshold,
           o.p.smooth);
  }
  if (rc == CLI_EXIT_OK && out != NULL) {
    FILE *f = shellbd_output_stream(out);
    shellbd_meta *meta = shellbd_meta_alloc();
    int status = meta != NULL ? cli_meta_provenance(meta, command)
                              : SHELLBD_ENOMEM;
    const struct { const char *key; double value; } params[] = {
      { "smooth", o.p.smooth }, { "truncate", o.p.truncate },
      { "threshold", o.p.threshold }, { "boundary_level", o.p.boundary_level },
      { "background", o.p.background }, { "mean_peaks", mean },
      { "se_peaks", files > 1 ? se : NAN },
    };
    for (size_t k = 0; status == SHELLBD_OK && k < 7; k++)
      status = isnan(params[k].value)
                   ? shellbd_meta_set(meta, params[k].key, "")
                   : shellbd_meta_set_double(meta, params[k].key,
                                             params[k].value);
    if (status == SHELLBD_OK)
      status = shellbd_meta_setf(meta, "files", "%zu", files);
    if (status == SHELLBD_OK)
      status = cli_write_header(f, meta, NULL);
    shellbd_meta_free(meta);
    if (status == SHELLBD_OK) {
      fprintf(f, "%s\n", columns);
      for (size_t k = 0; k < files; k++) {
        const shellbd_linescan_result *r = &scans[k].r;
        /* a file name with a comma or quote would break the row */
        const char *path = argv[o.first_file + (int) k];
        fprintf(f, "\"%s\",%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,", path,
                r->samples, r->x_left, r->x_right, r->x_right - r->x_left,
                r->mean, r->level, r->peaks);
        for (size_t q = 0; q < r->peaks; q++)
          fprintf(f, "%s%.17g", q > 0 ? ";" : "", scans[k].positions[q]);
        fputc('\n', f);
      }
      shellbd_error err = { 0 };
      status = shellbd_output_commit(out, &err);
      out = NULL;
      if (status != SHELLBD_OK)
        rc = cli_runtime_error(cmd, "%s", err.message);
    } else {
      rc = cli_runtime_error(cmd, "out of memory");
    }
  }
  shellbd_output_abort(out);
  for (size_t k = 0; scans != NULL && k < files; k++)
    free(scans[k].positions);
  free(scans);
  free(counts);
  free(command);
  return rc;
}
