/* cli/cmd_solve.c: `shellbd solve`, the zero-temperature tension-strain
 * curve (docs/model.md, "Zero temperature"; docs/zerot.md).
 *
 * For tensions F_1, F_2, ... (a list of values and start:step:end ranges),
 * the force balance f(r) = 0 of the shell under pole tension F
 * (shellbd/zerot.h): the first tension from the network's state by the
 * gradient flow (CVODE) and a Newton polish (KINSOL), every next one by
 * continuation from the previous solution in sub-steps of at most
 * --max-step (Newton from the previous solution; at a fold, the snap-
 * through, the gradient flow from the previous solution decides).  With
 * --down the tensions are then visited again in reverse order from the
 * last state, so that hysteresis shows as two rows at one tension.  With
 * --independent each tension starts from the network's state instead (the
 * paper's protocol, a zero-temperature stage per tension).  --descent
 * minimize replaces the gradient flow by the damped-Newton minimiser of
 * zerot.h: a local minimum of U, not necessarily the flow's, found in
 * minutes where the flow crawls for hours (the filled shells of the
 * nucleus model, docs/nucleus.md); the default, auto, takes it for a
 * network with beads of any species but the shell's.
 *
 * One CSV row per visited tension: the observables of shellbd_observe,
 *   lambda_min   smallest eigenvalue of H off the symmetry modes (f0/a):
 *                the stability of the state, zero at a fold;
 *   residual     max_i |f_i| (f0), at most --tol;
 *   method       kinsol, or cvode when the gradient flow was needed
 *                (minimize with --descent minimize);
 *   direction    up (the list), down (--down's return);
 *   lambda_shape smallest eigenvalue off all six rigid modes (the shape's
 *                stiffness with the orientation held);
 *   stiffness    dF/dL = 1 / (e . H_g^+ e) along the branch (f0/a);
 *   energy       U including the load (f0 a). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "common.h"
#include "shellbd/hessian.h"
#include "shellbd/zerot.h"

int shellbd_cli_solve(int argc, char **argv);

static const char cmd[] = "solve";

/* Tensions in one command at most. */
#define MAX_TENSIONS 1000000

/* The curve's columns: the tension, the per-configuration observables of
 * observe.h's table, then the solver's. */
static int columns(char *buffer, size_t size)
{
  return cli_observable_columns(buffer, size, "force", SHELLBD_OBS_FRAME,
                                "lambda_min,residual,method,direction,"
                                "lambda_shape,stiffness,energy");
}

typedef struct {
  const char *network, *forces, *output, *final;
  int down, independent, stiffness, dense, preset;
  int descent_auto;  /* --descent auto (the default): chosen per network */
  shellbd_zerot_params zp;
} solve_options;

enum {
  OPT_FORCE = 256, OPT_DOWN, OPT_PRESET, OPT_TOL, OPT_MAX_STEP, OPT_SKIN,
  OPT_INDEPENDENT, OPT_STIFFNESS, OPT_EIGEN, OPT_FINAL, OPT_RTOL, OPT_DESCENT,
  OPT_LANCZOS_VECTORS
};

static const struct option long_options[] = {
  { "force", required_argument, NULL, OPT_FORCE },
  { "down", no_argument, NULL, OPT_DOWN },
  { "preset", required_argument, NULL, OPT_PRESET },
  { "tol", required_argument, NULL, OPT_TOL },
  { "max-step", required_argument, NULL, OPT_MAX_STEP },
  { "rtol", required_argument, NULL, OPT_RTOL },
  { "skin", required_argument, NULL, OPT_SKIN },
  { "independent", no_argument, NULL, OPT_INDEPENDENT },
  { "stiffness", no_argument, NULL, OPT_STIFFNESS },
  { "eigen", required_argument, NULL, OPT_EIGEN },
  { "lanczos-vectors", required_argument, NULL, OPT_LANCZOS_VECTORS },
  { "descent", required_argument, NULL, OPT_DESCENT },
  { "final", required_argument, NULL, OPT_FINAL },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(const shellbd_zerot_params *d)
{
  char header[1024];
  (void) columns(header, sizeof header);
  printf("usage: shellbd solve shell.net --force LIST -o curve.csv [options]\n"
         "\n"
         "The zero-temperature force balance of the shell at each tension of "
         "LIST,\nfollowed by continuation (KINSOL Newton; CVODE gradient flow "
         "at a snap).\nLengths in a, forces in f0, stiffnesses in f0/a.\n"
         "\n"
         "  --force LIST        tensions, f0: values and start:step:end "
         "ranges,\n"
         "                      comma-separated (0:2:60, 0,0.5,1:1:10) "
         "(required)\n"
         "  --down              then visit the tensions again in reverse "
         "order\n"
         "  --independent       every tension from the network's state (no\n"
         "                      continuation: the paper's protocol)\n"
         "  --tol F             largest force at a solution, f0 (default %g)\n"
         "  --max-step DF       largest continuation sub-step, f0 (default "
         "%g)\n"
         "  --rtol R            CVODE relative tolerance (default %g)\n"
         "  --skin S            neighbour-list skin, a (default %g)\n"
         "  --preset P          paper | authors-code: recorded; both have "
         "drag 1\n"
         "                      at zero temperature (default paper)\n"
         "  --eigen M           lanczos (sparse, default; dense where it\n"
         "                      does not converge) | dense (LAPACK)\n"
         "  --lanczos-vectors K Lanczos vectors at most, >= 2 (default %ld)\n"
         "  --descent D         auto (default: minimize for a network with "
         "polymer\n"
         "                      beads, a nucleus; else flow) | flow (CVODE "
         "gradient\n"
         "                      flow) | minimize (damped Newton on the "
         "energy)\n"
         "  --stiffness         print k1 = 1/(e.H+e) at F = 0 (and record "
         "it)\n"
         "  --final FILE        also write the last state as a network\n"
         "  -o, --output FILE   CSV to write (required)\n"
         "  -h, --help          this help\n"
         "\n"
         "columns: %s\n",
         d->force_tol, d->max_tension_step, d->rtol, d->skin,
         d->eigen_max_iter, header);
}

static int parse_option(int c, const char *arg, void *context)
{
  solve_options *o = context;
  switch (c) {
  case OPT_FORCE: o->forces = arg; return CLI_EXIT_OK;
  case OPT_DOWN: o->down = 1; return CLI_EXIT_OK;
  case OPT_INDEPENDENT: o->independent = 1; return CLI_EXIT_OK;
  case OPT_STIFFNESS: o->stiffness = 1; return CLI_EXIT_OK;
  case OPT_PRESET: return cli_preset(cmd, "--preset", arg, &o->preset);
  case OPT_TOL:
    return cli_positive_double(cmd, "--tol", arg, &o->zp.force_tol);
  case OPT_MAX_STEP:
    return cli_positive_double(cmd, "--max-step", arg,
                               &o->zp.max_tension_step);
  case OPT_RTOL: return cli_positive_double(cmd, "--rtol", arg, &o->zp.rtol);
  case OPT_SKIN:
    return cli_nonnegative_double(cmd, "--skin", arg, &o->zp.skin);
  case OPT_EIGEN:
    if (strcmp(arg, "lanczos") == 0)
      o->dense = 0;
    else if (strcmp(arg, "dense") == 0)
      o->dense = 1;
    else
      return cli_usage_error(cmd, "--eigen: '%s': expected lanczos or dense",
                             arg);
    return CLI_EXIT_OK;
  case OPT_DESCENT:
    o->descent_auto = strcmp(arg, "auto") == 0;
    if (o->descent_auto)
      o->zp.descent = SHELLBD_ZEROT_DESCENT_FLOW;
    else if (strcmp(arg, "flow") == 0)
      o->zp.descent = SHELLBD_ZEROT_DESCENT_FLOW;
    else if (strcmp(arg, "minimize") == 0)
      o->zp.descent = SHELLBD_ZEROT_DESCENT_MINIMIZE;
    else
      return cli_usage_error(cmd, "--descent: '%s': expected auto, flow "
                             "or minimize", arg);
    return CLI_EXIT_OK;
  case OPT_LANCZOS_VECTORS: {
    int vectors = 0;
    int rc = cli_positive_int(cmd, "--lanczos-vectors", arg, &vectors);
    if (rc != CLI_EXIT_OK)
      return rc;
    if (vectors < 2)
      return cli_usage_error(cmd, "--lanczos-vectors: at least 2, got %d",
                             vectors);
    o->zp.eigen_max_iter = vectors;
    return CLI_EXIT_OK;
  }
  case OPT_FINAL: o->final = arg; return CLI_EXIT_OK;
  case 'o': o->output = arg; return CLI_EXIT_OK;
  default: return CLI_EXIT_USAGE;
  }
}

/* Returns CLI_EXIT_HELP after --help, else an exit status. */
static int parse_options(int argc, char **argv, solve_options *o)
{
  memset(o, 0, sizeof *o);
  o->preset = SHELLBD_PRESET_PAPER;
  o->descent_auto = 1;
  shellbd_zerot_params_default(&o->zp);
  int rc = cli_parse_options(cmd, argc, argv, ":ho:", long_options, NULL,
                             parse_option, o);
  if (rc == CLI_EXIT_HELP)
    print_help(&o->zp);   /* its defaults are the options read so far */
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the network file (see 'shellbd "
                           "solve --help')");
  o->network = argv[optind];
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (o->forces == NULL)
    return cli_missing(cmd, "--force");
  if (o->output == NULL)
    return cli_missing(cmd, "-o");
  if (o->final != NULL && strcmp(o->final, o->output) == 0)
    return cli_usage_error(cmd, "--final: '%s' is also the -o file",
                           o->final);
  if (o->zp.rtol >= 1)
    return cli_usage_error(cmd, "--rtol: must be < 1, got %g", o->zp.rtol);
  return CLI_EXIT_OK;
}

/* ---- the tension list ----------------------------------------------------- */

typedef struct {
  double *value;
  size_t count, capacity;
} tension_list;

static int list_push(tension_list *l, double v)
{
  if (l->count == l->capacity) {
    size_t c = l->capacity ? 2 * l->capacity : 64;
    double *p = realloc(l->value, c * sizeof *p);
    if (p == NULL)
      return -1;
    l->value = p;
    l->capacity = c;
  }
  l->value[l->count++] = v;
  return 0;
}

/* One comma-separated item: a number or start:step:end (end included when
 * it is a whole number of steps from start, to 1e-9 of a step). */
static int parse_item(const char *item, tension_list *l)
{
  char buffer[256];
  if (strlen(item) >= sizeof buffer)
    return cli_usage_error(cmd, "--force: '%.40s...': item too long", item);
  strcpy(buffer, item);
  char *colon1 = strchr(buffer, ':');
  if (colon1 == NULL) {
    double v;
    if (shellbd_parse_double(buffer, &v) != SHELLBD_OK)
      return cli_usage_error(cmd, "--force: '%s': not a number", item);
    return list_push(l, v) ? cli_runtime_error(cmd, "out of memory")
                           : CLI_EXIT_OK;
  }
  char *colon2 = strchr(colon1 + 1, ':');
  if (colon2 == NULL || strchr(colon2 + 1, ':') != NULL)
    return cli_usage_error(cmd, "--force: '%s': a range is start:step:end",
                           item);
  *colon1 = '\0';
  *colon2 = '\0';
  double start, step, end;
  if (shellbd_parse_double(buffer, &start) != SHELLBD_OK
      || shellbd_parse_double(colon1 + 1, &step) != SHELLBD_OK
      || shellbd_parse_double(colon2 + 1, &end) != SHELLBD_OK)
    return cli_usage_error(cmd, "--force: '%s': start, step and end must be "
                           "numbers", item);
  if (step == 0 || (end - start) / step < 0)
    return cli_usage_error(cmd, "--force: '%s': the step must be nonzero and "
                           "point from start to end", item);
  double span = (end - start) / step;
  if (!(span < MAX_TENSIONS))
    return cli_usage_error(cmd, "--force: '%s': more than %d tensions", item,
                           MAX_TENSIONS);
  size_t count = (size_t) floor(span + 1e-9) + 1;
  for (size_t k = 0; k < count; k++) {
    double v = start + (double) k * step;
    if (k + 1 == count && fabs(v - end) <= 1e-9 * fabs(step))
      v = end;
    if (list_push(l, v))
      return cli_runtime_error(cmd, "out of memory");
  }
  return CLI_EXIT_OK;
}

static int parse_tensions(const char *text, tension_list *l)
{
  const char *p = text;
  for (;;) {
    size_t n = strcspn(p, ",");
    char item[256];
    if (n == 0 || n >= sizeof item)
      return cli_usage_error(cmd, "--force: '%s': empty or overlong item",
                             text);
    memcpy(item, p, n);
    item[n] = '\0';
    int rc = parse_item(item, l);
    if (rc != CLI_EXIT_OK)
      return rc;
    if (l->count > MAX_TENSIONS)
      return cli_usage_error(cmd, "--force: more than %d tensions",
                             MAX_TENSIONS);
    if (p[n] == '\0')
      return CLI_EXIT_OK;
    p += n + 1;
  }
}

/* ---- the sweep ------------------------------------------------------------- */

typedef struct {
  const solve_options *o;
  const shellbd_network *net;
  shellbd_zerot *z;
  shellbd_hessian *h;            /* --eigen dense, or Lanczos's fallback */
  shellbd_hessian_eigen *dense;
  double *modes;
  FILE *csv;
  size_t rows, kinsol_rows, cvode_rows, minimize_rows;
  size_t dense_fallbacks;        /* eigenvalues Lanczos did not converge on */
  long escapes, ldlt_decisions;  /* saddles left; stability by the LDL^T */
  double max_residual;
} sweep;

/* The dense workspace, allocated at the first need (~3 (3N)^2 doubles). */
static int dense_alloc(sweep *w, shellbd_error *err)
{
  if (w->dense != NULL)
    return SHELLBD_OK;
  size_t n = w->net->n_beads;
  w->h = shellbd_hessian_alloc(n);
  w->dense = shellbd_hessian_eigen_alloc(n, 1);
  w->modes = malloc(SHELLBD_MAX_RIGID_MODES * 3 * n * sizeof *w->modes);
  if (w->h == NULL || w->dense == NULL || w->modes == NULL) {
    shellbd_hessian_eigen_free(w->dense);
    shellbd_hessian_free(w->h);
    free(w->modes);
    w->dense = NULL;
    w->h = NULL;
    w->modes = NULL;
    return shellbd_error_set(err, SHELLBD_ENOMEM,
                             "dense eigensolver: out of memory for %zu beads",
                             n);
  }
  return SHELLBD_OK;
}

static int dense_lambda(sweep *w, const double *r, unsigned rotations,
                        double *lambda, shellbd_error *err)
{
  int status = shellbd_hessian_compute(w->h, w->net, r, NULL, err);
  if (status != SHELLBD_OK)
    return status;
  size_t m = shellbd_hessian_rigid_modes(w->net, r, rotations, w->modes);
  return shellbd_hessian_eigen_lowest(w->dense, w->h, w->modes, m, 1, lambda,
                                      NULL, err);
}

/* Lanczos, or the dense spectrum (--eigen dense, and where Lanczos does
 * not converge: a cluster of floppy modes that the load splits by less
 * than Lanczos resolves, the paper-size filled nucleus of docs/nucleus.md;
 * tens of CPU seconds per eigenvalue there). */
static int lambda_of(sweep *w, const double *r, unsigned rotations,
                     double *lambda, shellbd_error *err)
{
  if (!w->o->dense) {
    int status = shellbd_zerot_lambda_rigid(w->z, w->net, r, rotations,
                                            lambda, NULL, err);
    if (status != SHELLBD_ENOCONV)
      return status;
    if ((status = dense_alloc(w, err)) != SHELLBD_OK)
      return status;
    w->dense_fallbacks++;
  }
  return dense_lambda(w, r, rotations, lambda, err);
}

static int write_row(sweep *w, const double *r, double tension,
                     const shellbd_zerot_stats *s, const char *direction,
                     shellbd_error *err)
{
  shellbd_observables obs;
  if (shellbd_observe(w->net, r, &obs) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EINVAL, "no shell bead to observe");
  double lambda = NAN, shape = NAN, c = NAN;
  int status = lambda_of(w, r, shellbd_hessian_symmetries(tension), &lambda,
                         err);
  if (status == SHELLBD_OK)
    status = lambda_of(w, r, SHELLBD_ROTATE_ALL, &shape, err);
  if (status == SHELLBD_OK)
    status = shellbd_zerot_compliance(w->z, w->net, r, tension, &c, NULL, err);
  if (status != SHELLBD_OK)
    return status;
  double stiffness = c > 0 ? 1.0 / c : NAN;
  FILE *f = w->csv;
  int bad = fprintf(f, "%.17g,", tension) < 0
            || shellbd_observe_write(f, shellbd_observe_table(), SHELLBD_OBS_COUNT,
                                     SHELLBD_OBS_FRAME, obs.value) != SHELLBD_OK;
  bad |= fprintf(f, ",%.17g,%.17g,%s,%s,%.17g,%.17g,%.17g\n", lambda,
                 s->residual, shellbd_zerot_method_name(s->method), direction,
                 shape, stiffness, s->energy) < 0;
  if (bad)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: write failed",
                             w->o->output);
  w->rows++;
  if (s->method == SHELLBD_ZEROT_KINSOL)
    w->kinsol_rows++;
  else if (s->method == SHELLBD_ZEROT_MINIMIZE)
    w->minimize_rows++;
  else
    w->cvode_rows++;
  if (s->residual > w->max_residual)
    w->max_residual = s->residual;
  w->escapes += s->escapes;
  w->ldlt_decisions += s->ldlt_decisions;
  return SHELLBD_OK;
}

/* Visits the tensions in order (step +1) or reverse (-1, from the one
 * before the last); r carries the state from row to row. */
static int visit(sweep *w, const tension_list *l, int reverse, double *r,
                 double *previous, int *have_previous, shellbd_error *err)
{
  size_t n = l->count;
  for (size_t k = 0; k < n; k++) {
    size_t index = reverse ? n - 2 - k : k;
    if (reverse && k + 1 >= n)
      break;
    double tension = l->value[index];
    shellbd_zerot_stats s;
    int status;
    if (w->o->independent || !*have_previous) {
      memcpy(r, w->net->r, 3 * w->net->n_beads * sizeof *r);
      status = shellbd_zerot_steady_state(w->z, w->net, r, tension, &s, err);
    } else {
      status = shellbd_zerot_follow(w->z, w->net, r, *previous, tension, &s,
                                    err);
    }
    if (status != SHELLBD_OK) {
      char context[64];
      snprintf(context, sizeof context, "F = %g", tension);
      shellbd_error_prefix(err, context);
      return status;
    }
    if ((status = write_row(w, r, tension, &s, reverse ? "down" : "up", err)))
      return status;
    *previous = tension;
    *have_previous = 1;
  }
  return SHELLBD_OK;
}

/* ---- provenance ---------------------------------------------------------------- */

static int describe(const solve_options *o, const tension_list *l,
                    const char *command, double k1, double floppy,
                    shellbd_meta *m)
{
  const shellbd_zerot_params *p = &o->zp;
  int s = cli_meta_provenance(m, command);
  if (!s) s = shellbd_meta_set(m, "network", o->network);
  if (!s) s = shellbd_meta_set(m, "preset", shellbd_preset_name(o->preset));
  if (!s) s = shellbd_meta_set(m, "forces", o->forces);
  if (!s) s = shellbd_meta_setf(m, "tensions", "%zu", l->count);
  if (!s) s = shellbd_meta_set(m, "down", o->down ? "yes" : "no");
  if (!s) s = shellbd_meta_set(m, "protocol",
                               o->independent
                                   ? "independent: each tension from the "
                                     "network's state"
                                   : "continuation from the previous "
                                     "solution");
  if (!s) s = shellbd_meta_set_double(m, "force_tol", p->force_tol);
  if (!s) s = shellbd_meta_set_double(m, "max_tension_step",
                                      p->max_tension_step);
  if (!s) s = shellbd_meta_set_double(m, "drag", p->drag);
  if (!s) s = shellbd_meta_set_double(m, "cvode_rtol", p->rtol);
  if (!s) s = shellbd_meta_set_double(m, "cvode_atol", p->atol);
  if (!s) s = shellbd_meta_set_double(m, "newton_from", p->newton_from);
  if (!s) s = shellbd_meta_set(m, "descent",
                               p->descent == SHELLBD_ZEROT_DESCENT_MINIMIZE
                                   ? "minimize: damped Newton on U"
                                   : "flow: CVODE gradient flow");
  if (!s) s = shellbd_meta_set(m, "descent_chosen_by",
                               o->descent_auto ? "auto (polymer beads: "
                                                 "minimize; else flow)"
                                               : "--descent");
  if (!s) s = shellbd_meta_set_double(m, "skin", p->skin);
  if (!s) s = shellbd_meta_set(m, "gauge",
                               "pinned coordinates blocking the symmetry "
                               "modes: six rigid motions at F = 0, three "
                               "translations and the rotation about x "
                               "otherwise");
  if (!s) s = shellbd_meta_set(m, "eigen", o->dense ? "dense LAPACK dsyevr"
                                                    : "shift-invert Lanczos, "
                                                      "KLU; dense LAPACK "
                                                      "dsyevr where it does "
                                                      "not converge");
  if (!s) s = shellbd_meta_set(m, "sundials", shellbd_zerot_sundials_version());
  if (!s && o->stiffness) s = shellbd_meta_set_double(m, "k1", k1);
  if (!s && o->stiffness)
    s = shellbd_meta_set_double(m, "k1_floppy_share", floppy);
  if (!s) s = shellbd_meta_set(m, "units", "length a, force f0, stiffness "
                               "f0/a, energy f0 a");
  return s;
}

static int load_network(const char *path, shellbd_network **net)
{
  shellbd_error err = { 0 };
  int status = shellbd_network_read(path, net, &err);
  if (status != SHELLBD_OK)
    return status == SHELLBD_ENOMEM ? cli_runtime_error(cmd, "%s", err.message)
                                    : cli_usage_error(cmd, "%s", err.message);
  shellbd_observables obs;
  if (shellbd_observe(*net, (*net)->r, &obs) != SHELLBD_OK) {
    shellbd_network_free(*net);
    *net = NULL;
    return cli_usage_error(cmd, "%s: no shell bead (species 0) to observe",
                           path);
  }
  return CLI_EXIT_OK;
}

static int write_final(const char *path, const shellbd_network *net,
                       const double *r, const shellbd_meta *meta)
{
  shellbd_network *final = shellbd_network_clone(net);
  if (final == NULL)
    return cli_runtime_error(cmd, "out of memory");
  memcpy(final->r, r, 3 * net->n_beads * sizeof *r);
  int status = SHELLBD_OK;
  for (size_t k = 0; k < shellbd_meta_count(meta) && !status; k++) {
    char key[128];
    int n = snprintf(key, sizeof key, "solve.%s", shellbd_meta_key(meta, k));
    status = n < 0 || (size_t) n >= sizeof key
                 ? SHELLBD_EINVAL
                 : shellbd_meta_set(final->meta, key,
                                    shellbd_meta_value(meta, k));
  }
  shellbd_error err = { 0 };
  if (status == SHELLBD_OK)
    status = shellbd_network_save(path, final, &err);
  shellbd_network_free(final);
  if (status != SHELLBD_OK)
    return cli_runtime_error(cmd, "--final: %s",
                             err.message[0] ? err.message
                                            : shellbd_strerror(status));
  return CLI_EXIT_OK;
}

static int run_sweep(const solve_options *o, const tension_list *l,
                     const char *command, shellbd_network *net)
{
  shellbd_error err = { 0 };
  sweep w = { .o = o, .net = net };
  size_t dim = 3 * net->n_beads;
  double *r = malloc(dim * sizeof *r);
  shellbd_meta *meta = shellbd_meta_alloc();
  shellbd_output *out = NULL;
  int rc = CLI_EXIT_OK;
  clock_t started = clock();
  w.z = shellbd_zerot_alloc(net, &o->zp, &err);
  if (r == NULL || meta == NULL || w.z == NULL) {
    rc = w.z == NULL ? cli_library_error(cmd, err.status, &err)
                     : cli_runtime_error(cmd, "out of memory");
    goto done;
  }
  if (o->dense && dense_alloc(&w, &err) != SHELLBD_OK) {
    rc = cli_runtime_error(cmd, "--eigen dense: %s", err.message);
    goto done;
  }
  double k1 = NAN, floppy = NAN;
  if (o->stiffness) {
    shellbd_zerot_stats s;
    double *equilibrium = malloc(3 * net->n_beads * sizeof *equilibrium);
    if (equilibrium == NULL) {
      rc = cli_runtime_error(cmd, "out of memory");
      goto done;
    }
    int status = shellbd_zerot_k1(w.z, net, net->r, &k1, equilibrium, &s,
                                  &err);
    /* k1 = 0 says the load moves a mechanism; the share says how much of
     * it does (zerot.h), for a rigid shell a number near round-off. */
    if (status == SHELLBD_OK)
      status = shellbd_zerot_floppy_load(w.z, net, equilibrium, 0.0, &floppy,
                                         &err);
    free(equilibrium);
    if (status != SHELLBD_OK) {
      rc = cli_runtime_error(cmd, "--stiffness: %s", err.message);
      goto done;
    }
  }
  if (describe(o, l, command, k1, floppy, meta) != SHELLBD_OK) {
    rc = cli_runtime_error(cmd, "out of memory");
    goto done;
  }
  if ((rc = cli_open_output(cmd, "-o", o->output, &out)) != CLI_EXIT_OK)
    goto done;
  w.csv = shellbd_output_stream(out);
  char header[1024];
  if (columns(header, sizeof header) != SHELLBD_OK) {
    rc = cli_runtime_error(cmd, "the column names exceed %zu bytes",
                           sizeof header);
    goto done;
  }
  if (cli_write_header(w.csv, meta, net) != SHELLBD_OK
      || fprintf(w.csv, "%s\n", header) < 0) {
    rc = cli_runtime_error(cmd, "%s: write failed", o->output);
    goto done;
  }
  double previous = 0;
  int have_previous = 0;
  int status = visit(&w, l, 0, r, &previous, &have_previous, &err);
  if (status == SHELLBD_OK && o->down)
    status = visit(&w, l, 1, r, &previous, &have_previous, &err);
  if (status != SHELLBD_OK) {
    rc = cli_runtime_error(cmd, "%s", err.message);
    goto done;
  }
  /* --final first: committing the curve is the last step that can fail.
   * The curve is flushed before it, as run does, so that a full disk fails
   * here and not after --final has replaced an earlier file (which the
   * failure would then remove). */
  int flushed = fflush(w.csv) == 0;
  if (!flushed || ferror(w.csv)) {
    /* an earlier write's errno is gone by now: EIO stands for it */
    rc = cli_runtime_error(cmd, "%s: write failed: %s", o->output,
                           strerror(flushed ? EIO : errno));
    goto done;
  }
  if (o->final != NULL
      && (rc = write_final(o->final, net, r, meta)) != CLI_EXIT_OK)
    goto done;
  status = shellbd_output_commit(out, &err);
  out = NULL;
  if (status != SHELLBD_OK) {
    if (o->final != NULL)
      remove(o->final);
    rc = cli_runtime_error(cmd, "%s", err.message);
    goto done;
  }
  printf("rows: %zu\nkinsol: %zu\n", w.rows, w.kinsol_rows);
  if (o->zp.descent == SHELLBD_ZEROT_DESCENT_MINIMIZE)
    printf("minimize: %zu\n", w.minimize_rows);
  else
    printf("cvode: %zu\n", w.cvode_rows);
  printf("max_residual: %.3g\n", w.max_residual);
  printf("escapes: %ld\nldlt_decisions: %ld\n", w.escapes, w.ldlt_decisions);
  if (!o->dense)
    printf("lambda_dense_fallbacks: %zu\n", w.dense_fallbacks);
  if (o->stiffness)
    printf("k1: %.10g\nk1_floppy_share: %.3g\n", k1, floppy);
  printf("cpu_seconds: %.3g\n", (double) (clock() - started) / CLOCKS_PER_SEC);
done:
  shellbd_output_abort(out);
  shellbd_hessian_eigen_free(w.dense);
  shellbd_hessian_free(w.h);
  free(w.modes);
  shellbd_zerot_free(w.z);
  shellbd_meta_free(meta);
  free(r);
  return rc;
}

int shellbd_cli_solve(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  solve_options o;
  tension_list l = { NULL, 0, 0 };
  shellbd_network *net = NULL;
  int rc = parse_options(argc, argv, &o);
  if (rc == CLI_EXIT_OK)
    rc = parse_tensions(o.forces, &l);
  if (rc == CLI_EXIT_OK && o.down && l.count < 2)
    rc = cli_usage_error(cmd, "--down: needs at least two tensions");
  if (rc == CLI_EXIT_OK)
    rc = cli_check_output(cmd, "-o", o.output);
  if (rc == CLI_EXIT_OK && o.final != NULL)
    rc = cli_check_output(cmd, "--final", o.final);
  if (rc == CLI_EXIT_OK)
    rc = load_network(o.network, &net);
  if (rc == CLI_EXIT_OK && o.descent_auto)
    o.zp.descent = cli_auto_descent(net);
  if (rc == CLI_EXIT_OK)
    rc = run_sweep(&o, &l, command, net);
  shellbd_network_free(net);
  free(l.value);
  free(command);
  return rc < 0 ? CLI_EXIT_OK : rc;
}
