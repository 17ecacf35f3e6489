/* cli/cmd_plot.c: `shellbd plot KIND INPUT -o PREFIX`, the paper's figures
 * drawn by gnuplot as PREFIX.png and PREFIX.svg:
 *   curve curve.csv...     tension-strain with the Eq. 3 fits (Fig. 1A;
 *                          filled against empty shells, Fig. 4B)
 *   scaling fits.csv       l1, l2, k1/(sigma sqrt(kbond)), k2/kbond against
 *                          R on log-log axes with the fitted power laws
 *                          (Fig. 1 B-D)
 *   buckling curve.csv...  transverse strain and the normalised Fourier
 *                          modes of Eq. 8 against tension (Fig. 2 B, D;
 *                          filled against empty, Fig. 4D and its inset)
 *   network shell.net      a shell state with its bonds, side and end-on
 *                          (Fig. 2A)
 *   spectrum spectra.csv   f_n(0) against n (paper_t0's spectrum part)
 *   experiment data.csv    force against extension with the short- and
 *                          long-extension lines (Fig. 4A)
 * The data (PREFIX.dat, PREFIX-fit.dat, ...) and the script PREFIX.gp are
 * always written first (atomically), so the figure can be redrawn or
 * restyled without shellbd; then gnuplot renders, into temporary names
 * renamed only when it succeeded.  Without gnuplot the command says so and
 * exits with status 1, the data and script in place.
 * curve and buckling take several curve files, to compare studies in one
 * figure (Fig. 4B, D: the same shells with and without a nucleus): their
 * branches are drawn together, each titled by its file's name. */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "common.h"

extern char **environ;

static const char cmd[] = "plot";

enum { M = SHELLBD_N_MODES };

/* Curve files of one figure: beyond a few, neither the key nor the
 * default line colours tell them apart. */
enum { MAX_INPUTS = 8 };

typedef struct {
  const char *kind, *input, *prefix, *gnuplot, *zero_t;
  const char *title;    /* curve: the figure's title, NULL for the default */
  const char *inputs[MAX_INPUTS];   /* input == inputs[0] */
  size_t n_inputs;
  size_t branch;        /* buckling: the branch whose modes are drawn (1..) */
  int render;
} plot_options;

enum { OPT_GNUPLOT = 256, OPT_NO_RENDER, OPT_BRANCH, OPT_ZERO_T, OPT_TITLE };

static const struct option long_options[] = {
  { "gnuplot", required_argument, NULL, OPT_GNUPLOT },
  { "no-render", no_argument, NULL, OPT_NO_RENDER },
  { "branch", required_argument, NULL, OPT_BRANCH },
  { "zero-t", required_argument, NULL, OPT_ZERO_T },
  { "title", required_argument, NULL, OPT_TITLE },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(void)
{
  printf("usage: shellbd plot KIND INPUT... -o PREFIX [options]\n"
         "\n"
         "kinds:\n"
         "  curve curve.csv      tension-strain with Eq. 3 fits (Fig. 1A)\n"
         "  scaling fits.csv     l1, l2, k1/(sigma sqrt(kbond)), k2/kbond vs R"
         " with the\n"
         "                       fitted power laws (Fig. 1 B-D)\n"
         "  buckling curve.csv   transverse strain and normalised Fourier "
         "modes vs\n"
         "                       tension (Fig. 2 B, D)\n"
         "  network shell.net    the shell and its bonds, two views (Fig. "
         "2A)\n"
         "  experiment data.csv  force vs extension with the two regimes "
         "(Fig. 4A)\n"
         "  spectrum spectra.csv mean f_n(0) against n per (preset, N, "
         "state), the\n"
         "                       paper's n^-1 beside them (verify/paper_t0's\n"
         "                       paper_t0-spectrum.csv)\n"
         "\n"
         "curve and buckling take up to 8 curve files, drawn in one figure "
         "(filled vs\n"
         "empty shells: Fig. 4B, 4D), each file's branches titled by its "
         "name without\n"
         "directory and .csv; buckling then draws the modes of each file "
         "in a panel\n"
         "of its own, on a common scale.\n"
         "\n"
         "Writes PREFIX.dat (and PREFIX-*.dat), the gnuplot script PREFIX.gp,"
         " then\nrenders PREFIX.png and PREFIX.svg with gnuplot.\n"
         "\n"
         "  -o, --output PREFIX  file name prefix (required)\n"
         "  --gnuplot PROG       the gnuplot to run (default: $SHELLBD_GNUPLOT"
         " or gnuplot)\n"
         "  --no-render          write the data and the script only\n"
         "  --branch K           buckling: the branch whose modes are drawn "
         "(default 1),\n"
         "                       of each file\n"
         "  --zero-t FILE        curve: also draw, as a line, a curve with "
         "columns force\n"
         "                       and strain, or the output of 'shellbd solve' "
         "(strain\n"
         "                       L/L(0) - 1 from its extension column)\n"
         "  --title TEXT         curve: the figure's title (default: the "
         "tension-strain\n"
         "                       relation with Eq. 3 fits, Fig. 1A for one "
         "file)\n"
         "  -h, --help           this help\n");
}

static int parse_option(int c, const char *arg, void *context)
{
  plot_options *o = context;
  int rc = CLI_EXIT_OK;
  switch (c) {
  case OPT_GNUPLOT: o->gnuplot = arg; break;
  case OPT_NO_RENDER: o->render = 0; break;
  case OPT_BRANCH:
    rc = cli_positive_size(cmd, "--branch", arg, &o->branch);
    break;
  case OPT_ZERO_T: o->zero_t = arg; break;
  case OPT_TITLE: o->title = arg; break;
  case 'o': o->prefix = arg; break;
  default: return CLI_EXIT_USAGE;
  }
  return rc;
}

static int parse_options(int argc, char **argv, plot_options *o)
{
  const char *env = getenv("SHELLBD_GNUPLOT");
  *o = (plot_options) {
    .gnuplot = env != NULL && env[0] != '\0' ? env : "gnuplot", .branch = 1,
    .render = 1
  };
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the kind (curve, scaling, buckling, "
                           "network, experiment, spectrum; see 'shellbd plot "
                           "--help')");
  o->kind = argv[optind];
  static const char *kinds[] = { "curve", "scaling", "buckling", "network",
                                 "experiment", "spectrum" };
  int known = 0;
  for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++)
    known |= strcmp(o->kind, kinds[k]) == 0;
  if (!known)
    return cli_usage_error(cmd, "'%s': unknown kind (curve, scaling, "
                           "buckling, network, experiment, spectrum)",
                           o->kind);
  if (optind + 1 >= argc)
    return cli_usage_error(cmd, "%s: missing the input file", o->kind);
  const int several = strcmp(o->kind, "curve") == 0
                      || strcmp(o->kind, "buckling") == 0;
  rc = cli_no_extra_arguments(cmd, argc, argv, optind,
                              several ? 1 + MAX_INPUTS : 2);
  if (rc != CLI_EXIT_OK)
    return rc;
  for (int k = optind + 1; k < argc; k++)
    o->inputs[o->n_inputs++] = argv[k];
  o->input = o->inputs[0];
  if (o->prefix == NULL)
    return cli_missing(cmd, "--output");
  if (strpbrk(o->prefix, "\n\r") != NULL || o->prefix[0] == '\0')
    return cli_usage_error(cmd, "--output: a prefix without line breaks, "
                           "please");
  if (o->zero_t != NULL && strcmp(o->kind, "curve") != 0)
    return cli_usage_error(cmd, "--zero-t: applies to 'curve' only");
  if (o->title != NULL && strcmp(o->kind, "curve") != 0)
    return cli_usage_error(cmd, "--title: applies to 'curve' only");
  if (o->title != NULL && strpbrk(o->title, "\n\r") != NULL)
    return cli_usage_error(cmd, "--title: a title without line breaks, "
                           "please");
  return CLI_EXIT_OK;
}

/* ---- files ---------------------------------------------------------------- */

/* The outputs of one plot: data files and the script, committed together
 * at the end. */
enum { MAX_FILES = 4 };
typedef struct {
  const plot_options *o;
  size_t n;
  char *path[MAX_FILES];
  shellbd_output *out[MAX_FILES];
} plot_files;

static char *joined(const char *prefix, const char *suffix)
{
  size_t a = strlen(prefix), b = strlen(suffix);
  char *s = malloc(a + b + 1);
  if (s != NULL) {
    memcpy(s, prefix, a);
    memcpy(s + a, suffix, b + 1);
  }
  return s;
}

static int open_file(plot_files *files, const char *suffix, FILE **stream)
{
  if (files->n == MAX_FILES)
    return cli_runtime_error(cmd, "too many files");
  char *path = joined(files->o->prefix, suffix);
  if (path == NULL)
    return cli_runtime_error(cmd, "out of memory");
  shellbd_output *out;
  int rc = cli_open_output(cmd, "--output", path, &out);
  if (rc != CLI_EXIT_OK) {
    free(path);
    return rc;
  }
  files->path[files->n] = path;
  files->out[files->n] = out;
  files->n++;
  *stream = shellbd_output_stream(out);
  return CLI_EXIT_OK;
}

static int commit_files(plot_files *files)
{
  int rc = CLI_EXIT_OK;
  for (size_t k = 0; k < files->n; k++) {
    shellbd_error err = { 0 };
    if (rc == CLI_EXIT_OK) {
      if (shellbd_output_commit(files->out[k], &err) != SHELLBD_OK)
        rc = cli_runtime_error(cmd, "%s", err.message);
    } else {
      shellbd_output_abort(files->out[k]);
    }
    files->out[k] = NULL;
  }
  return rc;
}

static void free_files(plot_files *files)
{
  for (size_t k = 0; k < files->n; k++) {
    shellbd_output_abort(files->out[k]);
    free(files->path[k]);
  }
}

/* A gnuplot single-quoted string ('' stands for one quote). */
static void gp_string(FILE *f, const char *text)
{
  fputc('\'', f);
  for (const char *p = text; *p; p++) {
    if (*p == '\'')
      fputc('\'', f);
    fputc(*p, f);
  }
  fputc('\'', f);
}

/* ---- several curve files ----------------------------------------------------- */

/* The legend title of a file: its name without directory and ".csv". */
static void file_stem(const char *path, char *stem, size_t size)
{
  const char *base = strrchr(path, '/');
  base = base != NULL ? base + 1 : path;
  size_t n = strlen(base);
  if (n > 4 && strcmp(base + n - 4, ".csv") == 0)
    n -= 4;
  if (n >= size)
    n = size - 1;
  memcpy(stem, base, n);
  stem[n] = '\0';
}

/* Reads o->inputs into one set: the branches of file k are
 * curve[first[k] .. first[k + 1] - 1], first[] of o->n_inputs + 1 entries.
 * One file is read as is; with several, each branch is titled by its file
 * (the stem alone when the file has one branch, "stem: label" else), so
 * that the key tells the files apart.  The merged set owns the branches'
 * arrays; its table and path are the first file's. */
static int read_curve_inputs(const plot_options *o, unsigned what,
                             shellbd_curve_set **out, size_t *first)
{
  shellbd_curve_set *sets[MAX_INPUTS] = { NULL };
  int rc = CLI_EXIT_OK;
  size_t total = 0;
  first[0] = 0;
  for (size_t k = 0; rc == CLI_EXIT_OK && k < o->n_inputs; k++) {
    shellbd_error read_err = { 0 };
    rc = cli_input_status(cmd, shellbd_curves_read(o->inputs[k], what,
                                                   &sets[k], &read_err),
                          &read_err);
    if (rc == CLI_EXIT_OK) {
      total += sets[k]->n;
      first[k + 1] = total;
    }
  }
  if (rc == CLI_EXIT_OK && o->n_inputs == 1) {
    *out = sets[0];
    return CLI_EXIT_OK;
  }
  shellbd_curve *curve = rc == CLI_EXIT_OK ? malloc(total * sizeof *curve)
                                           : NULL;
  if (rc == CLI_EXIT_OK && curve == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  if (rc != CLI_EXIT_OK) {
    for (size_t k = 0; k < o->n_inputs; k++)
      shellbd_curves_free(sets[k]);
    return rc;
  }
  for (size_t k = 0; k < o->n_inputs; k++) {
    char stem[sizeof curve->label];
    file_stem(o->inputs[k], stem, sizeof stem);
    for (size_t b = 0; b < sets[k]->n; b++) {
      shellbd_curve *c = &curve[first[k] + b];
      *c = sets[k]->curve[b];
      char title[sizeof c->label];
      /* a title cut short still names the file first */
      if (sets[k]->n == 1
          || snprintf(title, sizeof title, "%s: %s", stem, c->label) < 0)
        snprintf(title, sizeof title, "%s", stem);
      memcpy(c->label, title, sizeof title);
    }
    /* the arrays now belong to curve[]: the set gives up its branches */
    if (k > 0) {
      sets[k]->n = 0;
      shellbd_curves_free(sets[k]);
    }
  }
  free(sets[0]->curve);
  sets[0]->curve = curve;
  sets[0]->n = total;
  *out = sets[0];
  return CLI_EXIT_OK;
}

/* ---- the script ------------------------------------------------------------ */

typedef void (*body_fn)(FILE *f, const void *context);

/* The script: the body once for PNG and once for SVG, each into a
 * temporary output renamed by shellbd after gnuplot succeeded. */
static void write_script(FILE *f, const plot_options *o, int width,
                         int height, body_fn body, const void *context)
{
  fprintf(f, "# %s: shellbd plot %s", o->prefix, o->kind);
  for (size_t k = 0; k < o->n_inputs; k++)
    fprintf(f, " %s", o->inputs[k]);
  fprintf(f, " (data beside this script)\n");
  fprintf(f, "# rerun with: gnuplot <this file>; the figures go to *.part\n");
  static const char *terms[] = { "pngcairo", "svg" };
  static const char *exts[] = { ".png.part", ".svg.part" };
  for (int k = 0; k < 2; k++) {
    fprintf(f, "\nreset\nset terminal %s size %d,%d noenhanced font ',11'\n",
            terms[k], width, height);
    fputs("set output ", f);
    char *path = joined(o->prefix, exts[k]);
    gp_string(f, path != NULL ? path : "plot.part");
    free(path);
    fputs("\nset encoding utf8\nset grid lc rgb '#dddddd'\nset key top left "
          "box opaque\n", f);
    body(f, context);
    fputs("unset multiplot\nset output\n", f);
  }
}

static int render(const plot_options *o, const char *script)
{
  if (!o->render) {
    printf("wrote %s and its data (not rendered)\n", script);
    return CLI_EXIT_OK;
  }
  char *log = joined(o->prefix, ".gnuplot.log");
  char *png_part = joined(o->prefix, ".png.part");
  char *svg_part = joined(o->prefix, ".svg.part");
  char *png = joined(o->prefix, ".png");
  char *svg = joined(o->prefix, ".svg");
  int rc = CLI_EXIT_OK;
  if (log == NULL || png_part == NULL || svg_part == NULL || png == NULL
      || svg == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  posix_spawn_file_actions_t actions;
  int have_actions = 0;
  if (rc == CLI_EXIT_OK) {
    if (posix_spawn_file_actions_init(&actions) != 0)
      rc = cli_runtime_error(cmd, "posix_spawn_file_actions_init failed");
    else
      have_actions = 1;
  }
  if (rc == CLI_EXIT_OK
      && (posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null",
                                           O_WRONLY, 0) != 0
          || posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log,
                                              O_WRONLY | O_CREAT | O_TRUNC,
                                              0644) != 0))
    rc = cli_runtime_error(cmd, "posix_spawn_file_actions_addopen failed");
  pid_t pid = 0;
  if (rc == CLI_EXIT_OK) {
    char *argv[] = { (char *) o->gnuplot, (char *) script, NULL };
    int e = posix_spawnp(&pid, o->gnuplot, &actions, NULL, argv, environ);
    if (e == ENOENT) {
      remove(log);
      rc = cli_runtime_error(cmd, "'%s' not found: install gnuplot (Debian: "
                             "apt-get install gnuplot-nox) or give --gnuplot "
                             "PROG; the data and the script %s are written",
                             o->gnuplot, script);
    } else if (e != 0) {
      rc = cli_runtime_error(cmd, "cannot run '%s': %s (the data and the "
                             "script %s are written)", o->gnuplot,
                             strerror(e), script);
    }
  }
  if (have_actions)
    posix_spawn_file_actions_destroy(&actions);
  if (rc == CLI_EXIT_OK) {
    int wstatus = 0;
    while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR)
      ;
    int ok = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0
             && access(png_part, F_OK) == 0 && access(svg_part, F_OK) == 0;
    if (!ok) {
      remove(png_part);
      remove(svg_part);
      rc = cli_runtime_error(cmd, "'%s %s' failed (%s %d); its messages are "
                             "in %s", o->gnuplot, script,
                             WIFEXITED(wstatus) ? "exit status" : "signal",
                             WIFEXITED(wstatus) ? WEXITSTATUS(wstatus)
                                                : WTERMSIG(wstatus), log);
    } else if (rename(png_part, png) != 0 || rename(svg_part, svg) != 0) {
      rc = cli_runtime_error(cmd, "cannot rename the figures into place: %s",
                             strerror(errno));
      remove(png_part);
      remove(svg_part);
    } else {
      remove(log);
      printf("wrote %s and %s (script %s)\n", png, svg, script);
    }
  }
  free(log);
  free(png_part);
  free(svg_part);
  free(png);
  free(svg);
  return rc;
}

/* ---- curve (Fig. 1A) ------------------------------------------------------- */

typedef struct {
  const plot_options *o;
  const shellbd_curve_set *set;
  const int *fitted;
  const char *data, *fit, *zero;
} curve_context;

static void curve_body(FILE *f, const void *context)
{
  const curve_context *c = context;
  /* several files are a comparison of studies (Fig. 4B), not Fig. 1A */
  fprintf(f, "set xlabel 'tension F (f0)'\nset ylabel 'strain dL/L'\n");
  if (c->o->title != NULL) {
    fputs("set title ", f);
    gp_string(f, c->o->title);
    fputs("\nplot ", f);
  } else {
    fprintf(f, "set title 'Tension-strain relation%s with Eq. 3 fits%s'\n"
            "plot ", c->o->n_inputs > 1 ? "s" : "",
            c->o->n_inputs > 1 ? "" : " (Fig. 1A)");
  }
  const char *sep = "";
  for (size_t b = 0; b < c->set->n; b++) {
    fprintf(f, "%s", sep);
    gp_string(f, c->data);
    fprintf(f, " index %zu using 1:2:3 with yerrorbars pt 7 ps 0.8 lc %zu "
            "title ", b, b + 1);
    gp_string(f, c->set->curve[b].label);
    sep = ", \\\n     ";
    if (c->fitted[b]) {
      fprintf(f, "%s", sep);
      gp_string(f, c->fit);
      fprintf(f, " index %zu using 1:2 with lines lw 2 lc %zu notitle", b,
              b + 1);
    }
  }
  if (c->zero != NULL) {
    fprintf(f, "%s", sep);
    gp_string(f, c->zero);
    fputs(" using 1:2 with lines lw 2 dt 2 lc rgb 'black' title 'T = 0'", f);
  }
  fputc('\n', f);
}

static int read_zero_t(const char *path, shellbd_table **out)
{
  shellbd_error err = { 0 };
  int status = shellbd_table_read(path, SHELLBD_TABLE_HEADER_REQUIRED, out,
                                  &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  if (shellbd_table_find(*out, "force") < 0
      || (shellbd_table_find(*out, "strain") < 0
          && shellbd_table_find(*out, "extension") < 0)) {
    shellbd_table_free(*out);
    *out = NULL;
    return cli_usage_error(cmd, "%s: --zero-t needs columns 'force' and "
                           "'strain' (or 'extension' with a row at force "
                           "0, as `shellbd solve` writes)", path);
  }
  return CLI_EXIT_OK;
}

/* The T = 0 curve's strains: its 'strain' column, or (a `solve` output)
 * L / L(0) - 1 from 'extension', L(0) that of the first row at F = 0. */
static int zero_t_strains(const shellbd_table *zero, const char *path,
                          double *force, double *strain)
{
  size_t rows = shellbd_table_rows(zero);
  long cf = shellbd_table_find(zero, "force");
  long cs = shellbd_table_find(zero, "strain");
  long ce = shellbd_table_find(zero, "extension");
  shellbd_error err = { 0 };
  for (size_t r = 0; r < rows; r++) {
    int status = shellbd_table_double(zero, r, (size_t) cf, &force[r], &err);
    if (status == SHELLBD_OK)
      status = shellbd_table_double(zero, r, (size_t) (cs >= 0 ? cs : ce),
                                    &strain[r], &err);
    if (status != SHELLBD_OK)
      return cli_library_error(cmd, status, &err);
  }
  if (cs >= 0)
    return CLI_EXIT_OK;
  double length0 = NAN;
  for (size_t r = 0; r < rows && isnan(length0); r++)
    if (force[r] == 0.0)
      length0 = strain[r];
  if (!(length0 > 0.0))
    return cli_usage_error(cmd, "%s: --zero-t: no row at force 0 with a "
                           "positive extension, the reference of the strain",
                           path);
  for (size_t r = 0; r < rows; r++)
    strain[r] = strain[r] / length0 - 1.0;
  return CLI_EXIT_OK;
}

static int plot_curve(const plot_options *o, plot_files *files)
{
  shellbd_curve_set *set = NULL;
  size_t first[MAX_INPUTS + 1];
  int rc = read_curve_inputs(o, SHELLBD_CURVES_STRAIN, &set, first);
  if (rc != CLI_EXIT_OK)
    return rc;
  shellbd_table *zero = NULL;
  if (o->zero_t != NULL)
    rc = read_zero_t(o->zero_t, &zero);
  int *fitted = calloc(set->n, sizeof *fitted);
  if (rc == CLI_EXIT_OK && fitted == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  FILE *data = NULL, *fit = NULL, *zdat = NULL, *script = NULL;
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".dat", &data);
  if (rc == CLI_EXIT_OK) rc = open_file(files, "-fit.dat", &fit);
  if (rc == CLI_EXIT_OK && zero != NULL) rc = open_file(files, "-zero-t.dat", &zdat);
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".gp", &script);
  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  for (size_t b = 0; rc == CLI_EXIT_OK && b < set->n; b++) {
    const shellbd_curve *c = &set->curve[b];
    fprintf(data, "# %s\n# force strain strain_se\n", c->label);
    fprintf(fit, "# %s: Eq. 3\n", c->label);
    size_t n = 0;
    for (size_t j = 0; j < c->n; j++) {
      fprintf(data, "%.17g %.17g %.17g\n", c->force[j], c->strain[j],
              c->strain_se[j]);
      n += c->force[j] > 0.0;
    }
    /* the fit as `shellbd fit` does it; a refused branch gets no line */
    shellbd_fit_workspace *w = n >= 4 ? shellbd_fit_alloc(n) : NULL;
    double *buf = n >= 4 ? malloc(3 * n * sizeof *buf) : NULL;
    if (w != NULL && buf != NULL && c->length0 > 0.0) {
      size_t k = 0;
      for (size_t j = 0; j < c->n; j++)
        if (c->force[j] > 0.0) {
          buf[k] = c->force[j];
          buf[n + k] = c->length0 * c->strain[j];
          buf[2 * n + k] = c->length0 * c->strain_se[j];
          k++;
        }
      shellbd_fit_result r;
      shellbd_error err = { 0 };
      int status = shellbd_fit_eq3(w, buf, buf + n, buf + 2 * n, &p, &r, &err);
      if (status == SHELLBD_OK)
        status = shellbd_fit_eq3_check(&r, &p, &err);
      if (status == SHELLBD_OK) {
        fitted[b] = 1;
        const double Fmax = c->force[c->n - 1];
        for (int q = 0; q <= 200; q++) {
          double F = Fmax * q / 200.0;
          fprintf(fit, "%.17g %.17g\n", F,
                  shellbd_fit_eq3_model(r.k1, r.k2, r.F1, F) / c->length0);
        }
      } else {
        printf("%s: no fit line: %s\n", c->label, err.message);
        fprintf(fit, "0 0\n");
      }
    } else {
      printf("%s: no fit line: fewer than 4 tensions > 0\n", c->label);
      fprintf(fit, "0 0\n");
    }
    shellbd_fit_free(w);
    free(buf);
    fputs("\n\n", data);
    fputs("\n\n", fit);
  }
  if (rc == CLI_EXIT_OK && zero != NULL) {
    size_t rows = shellbd_table_rows(zero);
    double *F = malloc((rows + 1) * sizeof *F),
           *e = malloc((rows + 1) * sizeof *e);
    if (F == NULL || e == NULL)
      rc = cli_runtime_error(cmd, "out of memory");
    else
      rc = zero_t_strains(zero, o->zero_t, F, e);
    for (size_t r = 0; rc == CLI_EXIT_OK && r < rows; r++)
      fprintf(zdat, "%.17g %.17g\n", F[r], e[r]);
    free(F);
    free(e);
  }
  if (rc == CLI_EXIT_OK) {
    curve_context ctx = { o, set, fitted, files->path[0], files->path[1],
                          zero != NULL ? files->path[2] : NULL };
    write_script(script, o, 900, 650, curve_body, &ctx);
  }
  free(fitted);
  shellbd_table_free(zero);
  shellbd_curves_free(set);
  return rc;
}

/* ---- scaling (Fig. 1 B-D) --------------------------------------------------- */

typedef struct {
  const char *data;
  shellbd_fit_power_result res[SHELLBD_CURVES_LAWS];
  /* the paper's law, A_p R^alpha_p: the paper gives the exponent only, so
   * the line is drawn through the geometric centre of our points */
  double paper_prefactor[SHELLBD_CURVES_LAWS];
} scaling_context;

static void law_line(FILE *f, const scaling_context *c, int q)
{
  const shellbd_fit_power_result *r = &c->res[q];
  fprintf(f, "%.10g*x**(%.10g) with lines lw 2 title ", r->prefactor,
          r->exponent);
  char title[160];
  snprintf(title, sizeof title, "R^(%.3f +- %.3f)", r->exponent,
           r->exponent_se);
  gp_string(f, title);
  fprintf(f, ", %.10g*x**(%.10g) with lines dt 2 lw 1.5 lc rgb 'black' "
          "title ", c->paper_prefactor[q],
          shellbd_curves_laws[q].paper_exponent);
  snprintf(title, sizeof title, "paper: R^(%g), drawn through ours",
           shellbd_curves_laws[q].paper_exponent);
  gp_string(f, title);
}

static void scaling_body(FILE *f, const void *context)
{
  const scaling_context *c = context;
  fputs("set multiplot layout 1,3\nset logscale xy\nset xlabel 'R (a)'\n"
        "set key top left\n", f);
  fputs("set title 'B: crossover lengths'\nset ylabel 'l1, l2 (a)'\nplot ", f);
  gp_string(f, c->data);
  fputs(" using 1:2:3 with yerrorbars pt 7 lc 1 title 'l1', ", f);
  law_line(f, c, SHELLBD_CURVES_LAW_L1);
  fputs(", \\\n     ", f);
  gp_string(f, c->data);
  fputs(" using 1:4:5 with yerrorbars pt 5 lc 2 title 'l2', ", f);
  law_line(f, c, SHELLBD_CURVES_LAW_L2);
  fputs("\nset key top right\nset title 'C: k1/(sigma sqrt(kbond)) (Eq. 6)'\n"
        "set ylabel 'k1/(sigma sqrt(kbond))'\nplot ", f);
  gp_string(f, c->data);
  fputs(" using 1:6:7 with yerrorbars pt 7 lc 3 title 'fits', ", f);
  law_line(f, c, SHELLBD_CURVES_LAW_K1);
  fputs("\nset title 'D: k2/kbond (Eq. 7)'\nset ylabel 'k2/kbond'\nplot ", f);
  gp_string(f, c->data);
  fputs(" using 1:8:9 with yerrorbars pt 7 lc 4 title 'fits', ", f);
  law_line(f, c, SHELLBD_CURVES_LAW_K2);
  fputc('\n', f);
}

static int plot_scaling(const plot_options *o, plot_files *files)
{
  shellbd_curves_fits *fits = NULL;
  shellbd_error read_err = { 0 };
  int rc = cli_input_status(cmd, shellbd_curves_fits_read(o->input, "up",
                                                          &fits, &read_err),
                            &read_err);
  if (rc != CLI_EXIT_OK)
    return rc;
  scaling_context ctx;
  double *work = malloc(3 * fits->n * sizeof *work);
  if (work == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  for (int q = 0; rc == CLI_EXIT_OK && q < SHELLBD_CURVES_LAWS; q++) {
    shellbd_error err = { 0 };
    int status = shellbd_fit_power(fits->radius, fits->y[q], fits->y_se[q],
                                   fits->n, 0.95, work, &ctx.res[q], &err);
    if (status != SHELLBD_OK)
      rc = cli_usage_error(cmd, "%s: %s: %s", o->input,
                           shellbd_curves_laws[q].name, err.message);
    double mean_lnR = 0, mean_lny = 0;
    for (size_t i = 0; i < fits->n; i++) {
      mean_lnR += log(fits->radius[i]) / (double) fits->n;
      mean_lny += log(fits->y[q][i]) / (double) fits->n;
    }
    ctx.paper_prefactor[q] =
        exp(mean_lny - shellbd_curves_laws[q].paper_exponent * mean_lnR);
  }
  FILE *data = NULL, *script = NULL;
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".dat", &data);
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".gp", &script);
  if (rc == CLI_EXIT_OK) {
    fputs("# R l1 l1_se l2 l2_se k1/(sigma sqrt(kbond)) se k2/kbond se beads "
          "kbond kT\n", data);
    for (size_t i = 0; i < fits->n; i++) {
      fprintf(data, "%.17g", fits->radius[i]);
      for (int q = 0; q < SHELLBD_CURVES_LAWS; q++)
        fprintf(data, " %.17g %.17g", fits->y[q][i], fits->y_se[q][i]);
      fprintf(data, " %.17g %.17g %.17g\n", fits->beads[i], fits->kbond[i],
              fits->kT[i]);
    }
    ctx.data = files->path[0];
    write_script(script, o, 1500, 520, scaling_body, &ctx);
  }
  free(work);
  shellbd_curves_fits_free(fits);
  return rc;
}

/* ---- buckling (Fig. 2 B, D; Fig. 4D) ----------------------------------------- */

typedef struct {
  const shellbd_curve_set *set;
  const size_t *shown;   /* the branch whose modes each file shows */
  size_t n_shown;
  double lo, hi;         /* several files: the modes panels' common range */
  const char *data, *modes;
} buckling_context;

static void buckling_body(FILE *f, const void *context)
{
  const buckling_context *c = context;
  fprintf(f, "set multiplot layout 1,%zu\nset xlabel 'tension F (f0)'\n"
          "set title 'B: transverse strain'\nset ylabel 'dL_perp / L'\n"
          "set key bottom left\nplot ", 1 + c->n_shown);
  const char *sep = "";
  for (size_t b = 0; b < c->set->n; b++) {
    fputs(sep, f);
    gp_string(f, c->data);
    fprintf(f, " index %zu using 1:2:3 with yerrorlines pt 7 lc %zu title ", b,
            b + 1);
    gp_string(f, c->set->curve[b].label);
    sep = ", \\\n     ";
  }
  /* the colours of Fig. 2D: n = 0 red, 2 orange, 3 yellow, 4 light green,
   * 5 dark green, 6 turquoise, 7 blue, 8 purple */
  static const char *colour[M] = { "#d62728", "", "#ff7f0e", "#e5c100",
                                   "#7fd34e", "#1a7f37", "#17becf",
                                   "#1f4fd6", "#8e44ad" };
  for (size_t i = 0; i < c->n_shown; i++) {
    fputs("\nset title ", f);
    char title[220];
    snprintf(title, sizeof title, "D: normalised Fourier modes (Eq. 8), %s",
             c->set->curve[c->shown[i]].label);
    gp_string(f, title);
    fputs("\nset ylabel 'F_n = f_n(F) / (L_perp(F) f_n(0))  (1/a)'\n"
          "set key outside right top\n", f);
    /* one scale for all files, so that their modes compare by eye */
    if (c->n_shown > 1 && c->lo < c->hi)
      fprintf(f, "set yrange [%.10g:%.10g]\n", c->lo, c->hi);
    fputs("plot ", f);
    sep = "";
    for (int k = 0; k < M; k++) {
      if (k == 1)
        continue;   /* a translation of the centre of mass: not drawn (Fig. 2D) */
      fputs(sep, f);
      gp_string(f, c->modes);
      if (c->n_shown > 1)
        fprintf(f, " index %zu", i);
      fprintf(f, " using 1:%d:%d with yerrorlines pt 7 ps 0.6 lc rgb '%s' "
              "title 'n = %d'", 2 + 2 * k, 3 + 2 * k, colour[k], k);
      sep = ", \\\n     ";
    }
  }
  fputc('\n', f);
}

static int plot_buckling(const plot_options *o, plot_files *files)
{
  shellbd_curve_set *set = NULL;
  size_t first[MAX_INPUTS + 1];
  int rc = read_curve_inputs(o, SHELLBD_CURVES_STRAIN | SHELLBD_CURVES_SHAPE,
                             &set, first);
  if (rc != CLI_EXIT_OK)
    return rc;
  size_t shown[MAX_INPUTS];
  for (size_t k = 0; rc == CLI_EXIT_OK && k < o->n_inputs; k++) {
    size_t n = first[k + 1] - first[k];
    if (o->branch > n)
      rc = cli_usage_error(cmd, "--branch: %zu, but %s has %zu branch%s",
                           o->branch, o->inputs[k], n, n == 1 ? "" : "es");
    shown[k] = first[k] + o->branch - 1;
  }
  FILE *data = NULL, *modes = NULL, *script = NULL;
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".dat", &data);
  if (rc == CLI_EXIT_OK) rc = open_file(files, "-modes.dat", &modes);
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".gp", &script);
  buckling_context ctx = { set, shown, o->n_inputs, INFINITY, -INFINITY, NULL,
                           NULL };
  size_t next = 0;   /* the file whose shown branch comes next */
  for (size_t b = 0; rc == CLI_EXIT_OK && b < set->n; b++) {
    const shellbd_curve *c = &set->curve[b];
    fprintf(data, "# %s\n# force transverse_strain transverse_strain_se\n",
            c->label);
    for (size_t j = 0; j < c->n; j++)
      fprintf(data, "%.17g %.17g %.17g\n", c->force[j], c->transverse_strain[j],
              c->transverse_strain_se[j]);
    fputs("\n\n", data);
    if (next == o->n_inputs || b != shown[next])
      continue;
    const size_t file = next++;
    double *Fn = malloc(2 * c->n * M * sizeof *Fn);
    if (Fn == NULL) {
      rc = cli_runtime_error(cmd, "out of memory");
      break;
    }
    shellbd_buckling_curve bc = {
      .n = c->n, .force = c->force, .strain = c->strain,
      .strain_se = c->strain_se, .transverse = c->transverse,
      .transverse_se = c->transverse_se, .modes = c->modes,
      .modes_se = c->modes_se, .reference = c->modes0,
      .reference_se = c->modes0_se
    };
    shellbd_error err = { 0 };
    int status = shellbd_buckling_normalise(&bc, Fn, Fn + c->n * M, &err);
    if (status != SHELLBD_OK) {
      rc = cli_usage_error(cmd, "%s: %s: %s", o->inputs[file], c->label,
                           err.message);
    } else {
      /* one index block per file, as the script reads them */
      if (file > 0)
        fputs("\n\n", modes);
      fprintf(modes, "# %s\n# force F0 F0_se F1 F1_se ... F8 F8_se (Eq. 8, "
              "1/a)\n", c->label);
      for (size_t j = 0; j < c->n; j++) {
        fprintf(modes, "%.17g", c->force[j]);
        for (int k = 0; k < M; k++) {
          const double v = Fn[j * M + k], se = Fn[c->n * M + j * M + k];
          fprintf(modes, " %.17g %.17g", v, se);
          if (k != 1 && isfinite(v) && isfinite(se)) {
            ctx.lo = fmin(ctx.lo, v - se);
            ctx.hi = fmax(ctx.hi, v + se);
          }
        }
        fputc('\n', modes);
      }
    }
    free(Fn);
  }
  if (rc == CLI_EXIT_OK) {
    const double pad = 0.05 * (ctx.hi - ctx.lo);
    ctx.lo -= pad;
    ctx.hi += pad;
    ctx.data = files->path[0];
    ctx.modes = files->path[1];
    write_script(script, o, 700 * (int) (1 + o->n_inputs), 600, buckling_body,
                 &ctx);
  }
  shellbd_curves_free(set);
  return rc;
}

/* ---- network (Fig. 2A) ------------------------------------------------------ */

typedef struct {
  const char *beads, *bonds;
  double half;  /* half the largest extent, for equal ranges */
  double cx, cy, cz;
} network_context;

static void network_view(FILE *f, const network_context *c, const char *title,
                         int rot_x, int rot_z)
{
  fprintf(f, "set view %d,%d\nset title ", rot_x, rot_z);
  gp_string(f, title);
  fputs("\nsplot ", f);
  gp_string(f, c->bonds);
  fputs(" using 1:2:3 with lines lc rgb '#4a7ab5' lw 0.8 notitle, \\\n      ",
        f);
  gp_string(f, c->beads);
  fputs(" using 1:2:3:($4 + 1) with points pt 7 ps 0.7 lc variable "
        "notitle\n", f);
}

static void network_body(FILE *f, const void *context)
{
  const network_context *c = context;
  fputs("set multiplot layout 1,2\nunset key\nset view equal xyz\n"
        "set xyplane 0\nset xlabel 'x (a)'\nset ylabel 'y (a)'\n"
        "set zlabel 'z (a)'\nset ticslevel 0\n", f);
  fprintf(f, "set xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\n"
          "set zrange [%.10g:%.10g]\n", c->cx - c->half, c->cx + c->half,
          c->cy - c->half, c->cy + c->half, c->cz - c->half, c->cz + c->half);
  network_view(f, c, "side view (tension along x)", 90, 0);
  network_view(f, c, "end-on view (along x)", 90, 90);
}

static int plot_network(const plot_options *o, plot_files *files)
{
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_network_read(o->input, &net, &err);
  if (status != SHELLBD_OK)
    return status == SHELLBD_ENOMEM ? cli_runtime_error(cmd, "%s", err.message)
                                    : cli_usage_error(cmd, "%s", err.message);
  FILE *beads = NULL, *bonds = NULL, *script = NULL;
  int rc = open_file(files, "-beads.dat", &beads);
  if (rc == CLI_EXIT_OK) rc = open_file(files, "-bonds.dat", &bonds);
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".gp", &script);
  if (rc == CLI_EXIT_OK) {
    const size_t n = net->n_beads;
    const double *x = net->r, *y = net->r + n, *z = net->r + 2 * n;
    double lo[3] = { x[0], y[0], z[0] }, hi[3] = { x[0], y[0], z[0] };
    fputs("# x y z species (a)\n", beads);
    for (size_t i = 0; i < n; i++) {
      fprintf(beads, "%.17g %.17g %.17g %d\n", x[i], y[i], z[i],
              net->species[i]);
      const double v[3] = { x[i], y[i], z[i] };
      for (int k = 0; k < 3; k++) {
        lo[k] = fmin(lo[k], v[k]);
        hi[k] = fmax(hi[k], v[k]);
      }
    }
    fputs("# one segment per bond (a)\n", bonds);
    for (size_t b = 0; b < net->n_bonds; b++) {
      size_t i = net->bond_i[b], j = net->bond_j[b];
      fprintf(bonds, "%.17g %.17g %.17g\n%.17g %.17g %.17g\n\n", x[i], y[i],
              z[i], x[j], y[j], z[j]);
    }
    network_context ctx = { files->path[0], files->path[1], 0, 0, 0, 0 };
    double half = 0;
    for (int k = 0; k < 3; k++)
      half = fmax(half, 0.5 * (hi[k] - lo[k]));
    ctx.half = 1.05 * half + 0.5;
    ctx.cx = 0.5 * (lo[0] + hi[0]);
    ctx.cy = 0.5 * (lo[1] + hi[1]);
    ctx.cz = 0.5 * (lo[2] + hi[2]);
    write_script(script, o, 1400, 700, network_body, &ctx);
  }
  shellbd_network_free(net);
  return rc;
}

/* ---- experiment (Fig. 4A) --------------------------------------------------- */

typedef struct {
  const char *data, *fit;
  double split;
  char short_title[96], long_title[96];
} experiment_context;

static void experiment_body(FILE *f, const void *context)
{
  const experiment_context *c = context;
  fputs("set xlabel 'extension (um)'\nset ylabel 'force (nN)'\n"
        "set title 'Force-extension with short- and long-extension fits (Fig. "
        "4A)'\n", f);
  fprintf(f, "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead dt 3 "
          "lc rgb 'gray'\nplot ", c->split, c->split);
  gp_string(f, c->data);
  fputs(" using 1:2 with points pt 7 ps 0.6 lc rgb '#555555' title 'data', "
        "\\\n     ", f);
  gp_string(f, c->fit);
  fputs(" index 0 using 1:2 with lines lw 2 lc 1 title ", f);
  gp_string(f, c->short_title);
  fputs(", \\\n     ", f);
  gp_string(f, c->fit);
  fputs(" index 1 using 1:2 with lines lw 2 lc 2 title ", f);
  gp_string(f, c->long_title);
  fputc('\n', f);
}

typedef struct {
  double x, y;
} xy;

static int by_x(const void *a, const void *b)
{
  double u = ((const xy *) a)->x, v = ((const xy *) b)->x;
  return (u > v) - (u < v);
}

static int plot_experiment(const plot_options *o, plot_files *files)
{
  shellbd_table *t = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_table_read(o->input, SHELLBD_TABLE_HEADER_AUTO, &t, &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  long xc = -1, yc = -1;
  for (size_t c = 0; c < shellbd_table_columns(t); c++) {
    const char *name = shellbd_table_column_name(t, c);
    if (xc < 0 && strncasecmp(name, "extension", 9) == 0)
      xc = (long) c;
    else if (yc < 0 && strncasecmp(name, "force", 5) == 0)
      yc = (long) c;
  }
  if ((xc < 0 || yc < 0) && shellbd_table_columns(t) == 2
      && strcmp(shellbd_table_column_name(t, 0), "1") == 0) {
    xc = 0;
    yc = 1;
  }
  int rc = CLI_EXIT_OK;
  if (xc < 0 || yc < 0)
    rc = cli_usage_error(cmd, "%s: no extension/force columns", o->input);
  const size_t n = shellbd_table_rows(t);
  xy *p = rc == CLI_EXIT_OK ? malloc((n + 1) * sizeof *p) : NULL;
  double *x = rc == CLI_EXIT_OK ? malloc((2 * n + 1) * sizeof *x) : NULL;
  if (rc == CLI_EXIT_OK && (p == NULL || x == NULL))
    rc = cli_runtime_error(cmd, "out of memory");
  for (size_t r = 0; rc == CLI_EXIT_OK && r < n; r++) {
    status = shellbd_table_double(t, r, (size_t) xc, &p[r].x, &err);
    if (status == SHELLBD_OK)
      status = shellbd_table_double(t, r, (size_t) yc, &p[r].y, &err);
    if (status != SHELLBD_OK)
      rc = cli_library_error(cmd, status, &err);
  }
  shellbd_fit_two_lines_result lines;
  if (rc == CLI_EXIT_OK) {
    qsort(p, n, sizeof *p, by_x);
    for (size_t i = 0; i < n; i++) {
      x[i] = p[i].x;
      x[n + i] = p[i].y;
    }
    status = shellbd_fit_two_lines(x, x + n, n, NAN, 3, &lines, &err);
    if (status != SHELLBD_OK)
      rc = cli_usage_error(cmd, "%s: %s", o->input, err.message);
  }
  FILE *data = NULL, *fit = NULL, *script = NULL;
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".dat", &data);
  if (rc == CLI_EXIT_OK) rc = open_file(files, "-fit.dat", &fit);
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".gp", &script);
  if (rc == CLI_EXIT_OK) {
    fputs("# extension (um) force (nN), sorted by extension\n", data);
    for (size_t i = 0; i < n; i++)
      fprintf(data, "%.17g %.17g\n", p[i].x, p[i].y);
    const shellbd_fit_line *s = &lines.short_regime, *l = &lines.long_regime;
    fprintf(fit, "# short-extension line\n%.17g %.17g\n%.17g %.17g\n\n\n",
            p[0].x, s->intercept + s->slope * p[0].x, lines.x_split,
            s->intercept + s->slope * lines.x_split);
    fprintf(fit, "# long-extension line\n%.17g %.17g\n%.17g %.17g\n",
            lines.x_split, l->intercept + l->slope * lines.x_split, p[n - 1].x,
            l->intercept + l->slope * p[n - 1].x);
    experiment_context ctx = { files->path[0], files->path[1], lines.x_split,
                               "", "" };
    snprintf(ctx.short_title, sizeof ctx.short_title, "short: %.3g +- %.2g "
             "nN/um", s->slope, s->slope_se);
    snprintf(ctx.long_title, sizeof ctx.long_title, "long: %.3g +- %.2g nN/um",
             l->slope, l->slope_se);
    write_script(script, o, 900, 650, experiment_body, &ctx);
  }
  free(p);
  free(x);
  shellbd_table_free(t);
  return rc;
}

/* ---- spectrum (what sets f_n(0); verify/paper_t0's spectrum part) ---------- */

/* The mean f_n, n = 2..count-1, of each (preset, beads, state) group of a
 * table with columns preset (optional), beads, state and f0, f1, ...
 * (paper_t0-spectrum.csv), log-log against n, one line per group: the
 * F = 0 steady states solid, the built shells dashed, and the paper's
 * f_n(0) ~ n^-1 (Results) drawn through the geometric centre, n = 2..8, of
 * the last steady-state group. */
enum { SPECTRUM_GROUPS = 16, SPECTRUM_MODES = 64 };

typedef struct {
  const char *data;
  size_t groups, modes;
  char title[SPECTRUM_GROUPS][96];
  int built[SPECTRUM_GROUPS];
  double paper_prefactor;
} spectrum_context;

static void spectrum_body(FILE *f, const void *context)
{
  const spectrum_context *c = context;
  fputs("set logscale xy\nset xlabel 'n'\nset ylabel 'f_n (a)'\n"
        "set key outside right\n"
        "set title 'Zero-tension Fourier amplitudes f_n(0) (Eq. 9)'\nplot ", f);
  for (size_t g = 0; g < c->groups; g++) {
    gp_string(f, c->data);
    fprintf(f, " index %zu using 1:2 with linespoints pt 7 ps 0.6 lc %zu "
            "dt %d title ", g, g / 2 + 1, c->built[g] ? 2 : 1);
    gp_string(f, c->title[g]);
    fputs(", \\\n     ", f);
  }
  fprintf(f, "%.10g/x with lines dt 3 lw 2 lc rgb 'black' title "
          "'paper: n^-1, drawn through the last steady state (n = 2..8)'\n",
          c->paper_prefactor);
}

static int plot_spectrum(const plot_options *o, plot_files *files)
{
  shellbd_table *t = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_table_read(o->input, SHELLBD_TABLE_HEADER_REQUIRED, &t,
                                  &err);
  if (status != SHELLBD_OK)
    return cli_input_error(cmd, status, &err);
  int rc = CLI_EXIT_OK;
  const long cb = shellbd_table_find(t, "beads");
  const long cs = shellbd_table_find(t, "state");
  const long cp = shellbd_table_find(t, "preset");
  long cf[SPECTRUM_MODES];
  size_t modes = 0;
  for (; modes < SPECTRUM_MODES; modes++) {
    char name[16];
    snprintf(name, sizeof name, "f%zu", modes);
    cf[modes] = shellbd_table_find(t, name);
    if (cf[modes] < 0)
      break;
  }
  if (cb < 0 || cs < 0 || modes < 9)
    rc = cli_usage_error(cmd, "%s: needs columns beads, state and f0 .. f8 "
                         "at least (paper_t0-spectrum.csv)", o->input);
  spectrum_context ctx = { .modes = modes };
  double (*sum)[SPECTRUM_MODES] = calloc(SPECTRUM_GROUPS, sizeof *sum);
  size_t count[SPECTRUM_GROUPS] = { 0 };
  char key[SPECTRUM_GROUPS][96];
  if (rc == CLI_EXIT_OK && sum == NULL)
    rc = cli_runtime_error(cmd, "out of memory");
  for (size_t r = 0; rc == CLI_EXIT_OK && r < shellbd_table_rows(t); r++) {
    double beads;
    status = shellbd_table_double(t, r, (size_t) cb, &beads, &err);
    if (status != SHELLBD_OK) {
      rc = cli_library_error(cmd, status, &err);
      break;
    }
    const char *state = shellbd_table_cell(t, r, (size_t) cs);
    char k[96];
    snprintf(k, sizeof k, "%s N=%.0f %s",
             cp >= 0 ? shellbd_table_cell(t, r, (size_t) cp) : "", beads,
             strcmp(state, "built") == 0 ? "built" : "steady state F=0");
    size_t g = 0;
    while (g < ctx.groups && strcmp(key[g], k) != 0)
      g++;
    if (g == ctx.groups) {
      if (g == SPECTRUM_GROUPS) {
        rc = cli_usage_error(cmd, "%s:%zu: more than %d (preset, beads, "
                             "state) groups", o->input,
                             shellbd_table_line(t, r), SPECTRUM_GROUPS);
        break;
      }
      snprintf(key[g], sizeof key[g], "%s", k);
      snprintf(ctx.title[g], sizeof ctx.title[g], "%s", k[0] == ' ' ? k + 1
                                                                    : k);
      ctx.built[g] = strcmp(state, "built") == 0;
      ctx.groups++;
    }
    for (size_t n = 0; n < modes && rc == CLI_EXIT_OK; n++) {
      double v;
      status = shellbd_table_double(t, r, (size_t) cf[n], &v, &err);
      if (status != SHELLBD_OK)
        rc = cli_library_error(cmd, status, &err);
      sum[g][n] += v;
    }
    count[g]++;
  }
  if (rc == CLI_EXIT_OK && ctx.groups == 0)
    rc = cli_usage_error(cmd, "%s: no rows", o->input);
  FILE *data = NULL, *script = NULL;
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".dat", &data);
  if (rc == CLI_EXIT_OK) rc = open_file(files, ".gp", &script);
  if (rc == CLI_EXIT_OK) {
    double lnf = 0, lnn = 0;
    for (size_t g = 0; g < ctx.groups; g++) {
      fprintf(data, "%s# %s, mean of %zu shells\n# n f_n\n", g ? "\n\n" : "",
              ctx.title[g], count[g]);
      for (size_t n = 2; n < modes; n++)
        fprintf(data, "%zu %.17g\n", n, sum[g][n] / (double) count[g]);
      if (!ctx.built[g]) {
        lnf = lnn = 0;
        for (size_t n = 2; n <= 8; n++) {
          lnf += log(sum[g][n] / (double) count[g]) / 7;
          lnn += log((double) n) / 7;
        }
      }
    }
    ctx.paper_prefactor = exp(lnf + lnn);
    ctx.data = files->path[0];
    write_script(script, o, 1250, 600, spectrum_body, &ctx);
  }
  free(sum);
  shellbd_table_free(t);
  return rc;
}

int shellbd_cli_plot(int argc, char **argv)
{
  gsl_set_error_handler_off();
  plot_options o;
  int rc = parse_options(argc, argv, &o);
  if (rc != CLI_EXIT_OK)
    return rc < 0 ? CLI_EXIT_OK : rc;
  plot_files files = { .o = &o };
  if (strcmp(o.kind, "curve") == 0)
    rc = plot_curve(&o, &files);
  else if (strcmp(o.kind, "scaling") == 0)
    rc = plot_scaling(&o, &files);
  else if (strcmp(o.kind, "buckling") == 0)
    rc = plot_buckling(&o, &files);
  else if (strcmp(o.kind, "network") == 0)
    rc = plot_network(&o, &files);
  else if (strcmp(o.kind, "spectrum") == 0)
    rc = plot_spectrum(&o, &files);
  else
    rc = plot_experiment(&o, &files);
  /* the script is the last file opened */
  char *script = NULL;
  if (rc == CLI_EXIT_OK && files.n > 0) {
    script = strdup(files.path[files.n - 1]);
    if (script == NULL)
      rc = cli_runtime_error(cmd, "out of memory");
  }
  if (rc == CLI_EXIT_OK)
    rc = commit_files(&files);
  free_files(&files);
  if (rc == CLI_EXIT_OK)
    rc = render(&o, script);
  free(script);
  return rc;
}
