/* verify/paper_t0.c: the paper's empty-shell claims at zero temperature
 * over radii at the paper's density and >= 11 shells per
 * radius, with bootstrap confidence intervals over shells.
 *
 * Shells.  sigma = N / R^2 = 20, the paper's construction
 * (shellbd_build_params_default, the preset's mixing rule), built with the
 * seeds `shellbd sweep` derives for the same study: master seed 1,
 * build seed = derive(1, "build/<point>/shell=<s>") with the point of
 * `sweep --radius R --density 20 --kT 1e-3 --preset P` (shellbd/sweep.h),
 * so shell s of radius R here is shell s of verify/paper_claims.sh's BD
 * sweep at that radius: the two can be paired shell by shell.
 *
 * Per shell, at the tensions of paper_claims.sh (0 .. 100 f0, 18):
 *   independent   each tension's steady state from the built shell
 *                 (shellbd_zerot_steady_state: the paper's protocol, a
 *                 zero-temperature stage per tension, done exactly);
 *   up, down      continuation (shellbd_zerot_follow, sub-steps of 0.1 f0)
 *                 up through the tensions and back down: the hysteresis;
 *   snaps         the intervals where the continued branch ended at a
 *                 fold (lambda_min reached 0: Newton's continuation was
 *                 refused and the gradient flow decided); the first fold;
 *   Eq. 3         the fit of the independent curve, dL = L(F) - L(0),
 *                 unit weights (shellbd_fit_eq3), counted as refused when
 *                 it does not constrain both regimes (shellbd_fit_eq3_check);
 *   k1 Hessian    1 / (e . H^+ e) at the F = 0 steady state
 *                 (shellbd_zerot_k1; a diagnostic: pole-local);
 *   f_n(0)        n = 0..8 at the F = 0 steady state (Eq. 9, the authors'
 *                 normalisation, shellbd/observe.h).
 * The table of all of it goes to SHELLBD_VERIFY_DIR/paper_t0-shells.csv.
 *
 * Ensemble (each claim from the ensemble-mean curves, as the paper fits
 * averages over >= 11 shells):
 *   k1-exponent   Eq. 6: k1 / (sigma sqrt(k_bond)) ~ R^-1 (sigma, k_bond
 *                 fixed: the slope of ln k1 on ln R);
 *   k2-exponent   Eq. 7: k2 / k_bond ~ R^-0.25;
 *   l1-, l2-exponent  Fig. 1 B: l1, l2 ~ R;
 *   l2-over-l1    l2 / l1 ~ 4 (Results, the k2 >> k1 limit), over radii;
 *   mode-exponent f_n(0) ~ n^-1, n = 2..8, at the largest radius;
 *   t0-jump       Fig. 2 C, red: at T = 0 the curve is "relatively smooth";
 *                 the largest strain jump beyond the local trend
 *                 (shellbd/buckling.h's J_i) of the mean independent curve
 *                 of the largest radius.
 * Each estimate has a 95% percentile bootstrap interval over shells (2000
 * resamples, shells drawn with replacement within each radius, the same
 * draws for every claim, a derived fixed seed); a resample whose fit fails
 * at any radius is dropped and counted.  Verdict (the rule of verify/README.md, "Two kinds of verdict"):
 * REPRODUCED when the interval lies inside the paper's value +- the margin,
 * NOT REPRODUCED when it lies wholly outside, INCONCLUSIVE otherwise.  The
 * margins are fixed here, before the data, each with its reason.  Until
 * verify.h has that verdict, each row is reported as a replication check
 * `within` the margin, its interval and its own verdict in the method text.
 *
 * Tiers.  fast (make check): R = 2, 2.5, 2.8 (N = 80, 125, 157), 3 shells:
 * a smoke test of the chain, whose intervals are wide (mostly INCONCLUSIVE,
 * honestly).  full (make verify): N = 250, 500, 1000, 2000, 4000, 11
 * shells, the paper preset (SHELLBD_VERIFY_PRESETS="paper authors-code"
 * adds the other), SHELLBD_VERIFY_SHELLS and SHELLBD_VERIFY_RADII override
 * the shells and the radii, SHELLBD_VERIFY_RADII_PAPER and
 * SHELLBD_VERIFY_RADII_AUTHORS_CODE the radii of one preset (the claims of
 * each construction on the radii it has finished). */
#include <errno.h>
#include <fcntl.h>
#include <dirent.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_rng.h>

#include "shellbd.h"
#include "shellbd/buckling.h"
#include "shellbd/fit.h"
#include "shellbd/sweep.h"
#include "shellbd/zerot.h"
#include "verify.h"
#include "workdir.h"

static const double tensions[] = { 0, 1, 2, 3, 4, 6, 8, 10, 13, 16, 20, 25,
                                   30, 40, 50, 60, 80, 100 };
#define NF (sizeof tensions / sizeof tensions[0])
#define MAX_RADII 8
#define MAX_SHELLS 64
#define REPLICATES 2000
#define NM SHELLBD_N_MODES
#define NS 31               /* the spectrum part: f_n, n = 0..30 */

typedef struct {
  unsigned long seed;
  double L_ind[NF], L_up[NF], L_down[NF];
  int snap_up[NF];          /* the interval (k-1, k) crossed a fold */
  int snap_down[NF];
  double fn0[NM];
  double k1_hessian;
  int fit_ok;               /* the shell's own Eq. 3 fit constrained */
  double k1, k2, F1, l1, l2;
  double fn_built[NS], fn_relaxed[NS]; /* f_n, n = 0 .. NS - 1 */
  double cpu[4];            /* CPU seconds of the parts curve, k1, follow,
                               spectrum */
} shell_result;

typedef struct {
  size_t beads;
  double radius;
  size_t shells;
  shell_result *s;
} radius_result;

static double cpu_seconds(void)
{
  return (double) clock() / CLOCKS_PER_SEC;
}

/* Eq. 3 on the curve L (NF tensions): 0 and the fit, or -1 (no fit) or 1
 * (fitted but not constraining both regimes). */
static int fit_curve(shellbd_fit_workspace *w, const double *L,
                     shellbd_fit_result *out)
{
  double F[NF - 1], dL[NF - 1], sigma[NF - 1];
  for (size_t k = 1; k < NF; k++) {
    F[k - 1] = tensions[k];
    dL[k - 1] = L[k] - L[0];
    sigma[k - 1] = 1;
  }
  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  p.weighted = 0;
  shellbd_error err = { 0 };
  if (shellbd_fit_eq3(w, F, dL, sigma, &p, out, &err) != SHELLBD_OK)
    return -1;
  return shellbd_fit_eq3_check(out, &p, &err) == SHELLBD_OK ? 0 : 1;
}

/* The largest strain jump beyond the local trend (shellbd/buckling.h):
 * J_i = (e_{i+1} - e_i) - h_i (s_{i-1} + s_{i+1}) / 2; returns J and the
 * interval's upper tension in *at. */
static double largest_jump(const double *L, double *at)
{
  double e[NF];
  for (size_t k = 0; k < NF; k++)
    e[k] = L[k] / L[0] - 1;
  double best = -INFINITY;
  *at = NAN;
  for (size_t i = 1; i + 2 < NF; i++) {
    double h = tensions[i + 1] - tensions[i];
    double sl = (e[i] - e[i - 1]) / (tensions[i] - tensions[i - 1]);
    double sr = (e[i + 2] - e[i + 1]) / (tensions[i + 2] - tensions[i + 1]);
    double J = (e[i + 1] - e[i]) - h * (sl + sr) / 2;
    if (J > best) {
      best = J;
      *at = tensions[i + 1];
    }
  }
  return best;
}

/* Slope of least squares of y on x (n points). */
static double slope(const double *x, const double *y, size_t n)
{
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; i++) {
    mx += x[i];
    my += y[i];
  }
  mx /= (double) n;
  my /= (double) n;
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < n; i++) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxy / sxx;
}

static int compare_doubles(const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;
  return (x > y) - (x < y);
}

/* ---- one shell, in three parts ----------------------------------------- */

/* The parts of a shell's computation, each a task of its own so that the
 * claims (which need only the independent curve) can be had before the
 * continuation, the most expensive part, has run. */
enum { PART_CURVE, PART_K1, PART_FOLLOW, PART_SPECTRUM, N_PARTS };
static const char *const part_names[N_PARTS] = { "curve", "k1", "follow",
                                                 "spectrum" };
/* the order tasks are taken in: the claims' part, then the cheap spectrum */
static const int part_order[N_PARTS] = { PART_CURVE, PART_SPECTRUM, PART_K1,
                                         PART_FOLLOW };

/* curve: the paper's protocol, every tension from the built shell, and
 * f_n(0) at the F = 0 steady state. */
static int run_curve(shellbd_zerot *z, const shellbd_network *net, double *r,
                     shell_result *out, shellbd_error *err)
{
  size_t dim = 3 * net->n_beads;
  shellbd_zerot_stats s;
  shellbd_observables o;
  for (size_t k = 0; k < NF; k++) {
    memcpy(r, net->r, dim * sizeof *r);
    int status = shellbd_zerot_steady_state(z, net, r, tensions[k], &s, err);
    if (status == SHELLBD_OK)
      status = shellbd_observe(net, r, &o);
    if (status != SHELLBD_OK)
      return status;
    out->L_ind[k] = o.extension;
    if (k == 0)
      memcpy(out->fn0, &o.value[SHELLBD_OBS_F0], sizeof out->fn0);
  }
  return SHELLBD_OK;
}

/* follow: continuation up through the tensions, then back down. */
static int run_follow(shellbd_zerot *z, const shellbd_network *net,
                      double *r, shell_result *out, shellbd_error *err)
{
  size_t dim = 3 * net->n_beads;
  shellbd_zerot_stats s;
  shellbd_observables o;
  memcpy(r, net->r, dim * sizeof *r);
  for (size_t k = 0; k < NF; k++) {
    int status = k == 0
        ? shellbd_zerot_steady_state(z, net, r, 0.0, &s, err)
        : shellbd_zerot_follow(z, net, r, tensions[k - 1], tensions[k], &s,
                               err);
    if (status == SHELLBD_OK)
      status = shellbd_observe(net, r, &o);
    if (status != SHELLBD_OK)
      return status;
    out->L_up[k] = o.extension;
    out->snap_up[k] = k > 0 && s.method != SHELLBD_ZEROT_KINSOL;
  }
  out->L_down[NF - 1] = out->L_up[NF - 1];
  out->snap_down[NF - 1] = 0;
  for (size_t k = NF - 1; k-- > 0;) {
    int status = shellbd_zerot_follow(z, net, r, tensions[k + 1],
                                      tensions[k], &s, err);
    if (status == SHELLBD_OK)
      status = shellbd_observe(net, r, &o);
    if (status != SHELLBD_OK)
      return status;
    out->L_down[k] = o.extension;
    out->snap_down[k] = s.method != SHELLBD_ZEROT_KINSOL;
  }
  return SHELLBD_OK;
}

/* spectrum: f_n, n = 0..30, of the built shell and of its F = 0 steady
 * state, to tell what sets f_n(0): placement (Poisson placement gives
 * <f_n> ~ 0.886 R sqrt(2/(3N))/pi for every n, constant in N at fixed
 * sigma; the built shell is the placement), short-range shape disorder (a
 * flat spectrum below the bead granularity whose level falls as N^-1/2 at
 * fixed disorder per bead), or the relaxation of the built shell's
 * prestress (the relaxed level above the built one). */
static int run_spectrum(shellbd_zerot *z, const shellbd_network *net,
                        double *r, shell_result *out, shellbd_error *err)
{
  shellbd_zerot_stats s;
  int status = shellbd_observe_modes(net, net->r, NS, out->fn_built);
  if (status != SHELLBD_OK)
    return shellbd_error_set(err, status, "no shell bead");
  memcpy(r, net->r, 3 * net->n_beads * sizeof *r);
  status = shellbd_zerot_steady_state(z, net, r, 0.0, &s, err);
  if (status != SHELLBD_OK)
    return status;
  status = shellbd_observe_modes(net, r, NS, out->fn_relaxed);
  return status == SHELLBD_OK
             ? status
             : shellbd_error_set(err, status, "no shell bead");
}

/* One part of one shell: its values in *out and its CPU time. */
static int run_part(int part, const shellbd_network *net, shell_result *out,
                    shellbd_error *err)
{
  double t0 = cpu_seconds();
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  shellbd_zerot *z = shellbd_zerot_alloc(net, &zp, err);
  double *r = malloc(3 * net->n_beads * sizeof *r);
  if (z == NULL || r == NULL) {
    shellbd_zerot_free(z);
    free(r);
    return z == NULL ? err->status
                     : shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  }
  int status;
  switch (part) {
  case PART_CURVE:
    status = run_curve(z, net, r, out, err);
    break;
  case PART_K1:
    status = shellbd_zerot_k1(z, net, net->r, &out->k1_hessian, NULL, NULL,
                              err);
    break;
  case PART_SPECTRUM:
    status = run_spectrum(z, net, r, out, err);
    break;
  default:
    status = run_follow(z, net, r, out, err);
    break;
  }
  shellbd_zerot_free(z);
  free(r);
  out->cpu[part] = cpu_seconds() - t0;
  return status;
}

/* ---- the work directory: one task per (part, shell), resumable ---------
 *
 * Each radius of a preset has a directory WORK/paper_t0/PRESET-N<beads>
 * holding plan.txt (what its tasks compute: the shells, the tensions, the
 * solver's parameters) and result-<part>-s<shell>.csv, one per finished
 * task, written whole (a temporary file renamed), "key,count,values" lines with
 * every number in %.17g, so that a value read back is the value computed.  A run finds
 * the finished tasks and computes only the others: stopped, it goes on
 * where it was, and verify/partial.sh keeps and restores these directories
 * (plan.txt and result-*) as it does a sweep's, keyed by the program's
 * fingerprint.  A directory whose plan.txt is not this run's is another
 * study and is refused.  Tasks are taken in the order curve, spectrum, k1,
 * follow and by radius from the smallest, by SHELLBD_VERIFY_JOBS processes
 * (default 1) that claim a task by creating its claim file with their
 * process id; several runs may share a work directory (a task claimed by a
 * running process is waited for, one whose claimer has gone is taken
 * over), and a task's numbers do not depend on which process ran it or on
 * how many there were. */

typedef struct {
  char dir[1024];
  size_t beads;
  double radius;
  const char *point_key;
} point_dir;

static int write_plan_text(FILE *f, const char *pname, const point_dir *p,
                           unsigned long master_seed)
{
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  fprintf(f, "# paper_t0 work directory (verify/paper_t0.c): one result file "
          "per task, a part of a shell's work\nformat = 1\npreset = %s\nbeads = %zu\n"
          "radius = %.17g\ndensity = 20\nmaster_seed = %lu\n"
          "build_seed = derive(master_seed, \"build/%s/shell=<s>\")\n"
          "tensions =", pname, p->beads, p->radius, master_seed,
          p->point_key);
  for (size_t k = 0; k < NF; k++)
    fprintf(f, "%s%.17g", k ? "," : " ", tensions[k]);
  return fprintf(f, "\nzerot.drag = %.17g\nzerot.force_tol = %.17g\n"
                 "zerot.skin = %.17g\nzerot.rtol = %.17g\nzerot.atol = %.17g\n"
                 "zerot.nonlin_coef = %.17g\nzerot.t_max = %.17g\n"
                 "zerot.max_steps = %ld\nzerot.max_newton = %ld\n"
                 "zerot.newton_from = %.17g\nzerot.max_tension_step = %.17g\n"
                 "zerot.eigen_shift = %.17g\nzerot.eigen_tol = %.17g\n"
                 "zerot.eigen_max_iter = %ld\nzerot.escape = %.17g\n"
                 "zerot.descent = %d\nzerot.max_move = %.17g\n"
                 "zerot.max_minimize = %ld\nzerot.linear = %d\n",
                 zp.drag, zp.force_tol, zp.skin, zp.rtol, zp.atol,
                 zp.nonlin_coef, zp.t_max, zp.max_steps, zp.max_newton,
                 zp.newton_from, zp.max_tension_step, zp.eigen_shift,
                 zp.eigen_tol, zp.eigen_max_iter, zp.escape, zp.descent,
                 zp.max_move, zp.max_minimize, zp.linear) < 0 ? -1 : 0;
}

/* Make the directory and its plan.txt, or check that the plan there is
 * this run's.  0, or -1 with a message in msg. */
static int open_point_dir(const char *pname, const point_dir *p,
                          unsigned long master_seed, char *msg, size_t size)
{
  char want[4096];
  FILE *m = fmemopen(want, sizeof want, "w");
  int written = m != NULL && write_plan_text(m, pname, p, master_seed) == 0;
  if (m != NULL && fclose(m) != 0)
    written = 0;
  if (!written) {
    snprintf(msg, size, "%s: cannot make the plan text", p->dir);
    return -1;
  }
  return verify_workdir_open(p->dir, want, msg, size);
}

static void result_path(char *path, size_t size, const point_dir *p,
                        int part, size_t shell)
{
  snprintf(path, size, "%s/result-%s-s%zu.csv", p->dir, part_names[part],
           shell);
}

/* A finished task's result, written whole. */
static int write_result(const point_dir *p, int part, size_t shell,
                        const shell_result *s, char *msg, size_t size)
{
  char path[1100], tmp[1200];
  result_path(path, sizeof path, p, part, shell);
  FILE *f = verify_workdir_create(path, tmp, sizeof tmp, msg, size);
  if (f == NULL)
    return -1;
  fprintf(f, "# paper_t0 task result (verify/paper_t0.c)\nformat,1\n"
          "part,%s\nshell,%zu\nseed,%lu\ncpu,%.17g\n", part_names[part],
          shell, s->seed, s->cpu[part]);
  switch (part) {
  case PART_CURVE:
    verify_workdir_put_values(f, "L_ind", s->L_ind, NF);
    verify_workdir_put_values(f, "fn0", s->fn0, NM);
    break;
  case PART_K1:
    verify_workdir_put_values(f, "k1_hessian", &s->k1_hessian, 1);
    break;
  case PART_SPECTRUM:
    verify_workdir_put_values(f, "fn_built", s->fn_built, NS);
    verify_workdir_put_values(f, "fn_relaxed", s->fn_relaxed, NS);
    break;
  default:
    verify_workdir_put_values(f, "L_up", s->L_up, NF);
    verify_workdir_put_values(f, "L_down", s->L_down, NF);
    verify_workdir_put_flags(f, "snap_up", s->snap_up, NF);
    verify_workdir_put_flags(f, "snap_down", s->snap_down, NF);
    break;
  }
  return verify_workdir_commit(f, tmp, path, msg, size);
}

/* Read a finished task's result into *s: 1 read, 0 absent, -1 bad (msg:
 * the file, the line and the field). */
static int read_result(const point_dir *p, int part, size_t shell,
                       shell_result *s, char *msg, size_t size)
{
  char path[1100];
  result_path(path, sizeof path, p, part, shell);
  FILE *f = fopen(path, "r");
  if (f == NULL) {
    if (errno == ENOENT)
      return 0;
    snprintf(msg, size, "%s: cannot read: %s", path, strerror(errno));
    return -1;
  }
  static const char *const keys[] = { "format", "part", "shell", "seed",
                                      "cpu", "L_ind", "fn0", "k1_hessian",
                                      "L_up", "L_down", "snap_up",
                                      "snap_down", "fn_built",
                                      "fn_relaxed" };
  enum { NKEYS = sizeof keys / sizeof keys[0] };
  int seen[NKEYS] = { 0 };
  char line[2048];
  int lineno = 0, bad = 0;
  const char *field = "";
  while (!bad && fgets(line, sizeof line, f) != NULL) {
    lineno++;
    if (strchr(line, '\n') == NULL && !feof(f)) {
      bad = 1;
      field = "line too long";
      break;
    }
    if (line[0] == '#')
      continue;
    char *sp = strchr(line, ',');
    if (sp == NULL) {
      bad = 1;
      field = "no value";
      break;
    }
    *sp = '\0';
    char *rest = sp + 1;
    size_t k = 0;
    while (k < NKEYS && strcmp(line, keys[k]) != 0)
      k++;
    field = line;
    if (k == NKEYS || seen[k]) {
      bad = 1;
      break;
    }
    seen[k] = 1;
    char *end;
    switch (k) {
    case 0:
      bad = strcmp(rest, "1\n") != 0;
      break;
    case 1:
      bad = strncmp(rest, part_names[part], strlen(part_names[part])) != 0
            || strcmp(rest + strlen(part_names[part]), "\n") != 0;
      break;
    case 2:
      bad = strtoul(rest, &end, 10) != shell || *end != '\n';
      break;
    case 3:
      bad = strtoul(rest, &end, 10) != s->seed || *end != '\n';
      break;
    case 4:
      s->cpu[part] = strtod(rest, &end);
      bad = end == rest || *end != '\n';
      break;
    case 5:
      bad = verify_workdir_get_values(rest, NF, s->L_ind, NULL) != 0;
      break;
    case 6:
      bad = verify_workdir_get_values(rest, NM, s->fn0, NULL) != 0;
      break;
    case 7:
      bad = verify_workdir_get_values(rest, 1, &s->k1_hessian, NULL) != 0;
      break;
    case 8:
      bad = verify_workdir_get_values(rest, NF, s->L_up, NULL) != 0;
      break;
    case 9:
      bad = verify_workdir_get_values(rest, NF, s->L_down, NULL) != 0;
      break;
    case 10:
      bad = verify_workdir_get_values(rest, NF, NULL, s->snap_up) != 0;
      break;
    case 11:
      bad = verify_workdir_get_values(rest, NF, NULL, s->snap_down) != 0;
      break;
    case 12:
      bad = verify_workdir_get_values(rest, NS, s->fn_built, NULL) != 0;
      break;
    default:
      bad = verify_workdir_get_values(rest, NS, s->fn_relaxed, NULL) != 0;
      break;
    }
  }
  if ((ferror(f) | (fclose(f) != 0)) && !bad) {
    bad = 1;
    field = "read error";
  }
  if (bad) {
    snprintf(msg, size, "%s:%d: %.40s: not a result of this task (remove "
             "the file to compute it again)", path, lineno, field);
    return -1;
  }
  static const int need[N_PARTS][NKEYS] = {
    [PART_CURVE] = { 1, 1, 1, 1, 1, 1, 1 },
    [PART_K1] = { 1, 1, 1, 1, 1, 0, 0, 1 },
    [PART_FOLLOW] = { 1, 1, 1, 1, 1, 0, 0, 0, 1, 1, 1, 1 },
    [PART_SPECTRUM] = { 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 1, 1 },
  };
  for (size_t k = 0; k < NKEYS; k++)
    if (need[part][k] && !seen[k]) {
      snprintf(msg, size, "%s:%d: %s: missing", path, lineno, keys[k]);
      return -1;
    }
  return 1;
}

/* The build seed of a task's shell: sweep.c's derivation. */
static unsigned long task_seed(const shellbd_sweep_plan *plan,
                               const shellbd_sweep_task *task)
{
  char key[300];
  snprintf(key, sizeof key, "build/%s/shell=%zu", task->point_key,
           task->shell);
  return shellbd_seed_for_gsl(shellbd_seed_derive(plan->master_seed, key));
}

static void claim_path(char *path, size_t size, const point_dir *p, int part,
                       size_t shell)
{
  snprintf(path, size, "%s/claim-%s-s%zu", p->dir, part_names[part], shell);
}

/* Claim the task whose claim file is path: 1 taken, 0 held by another
 * process, -1 after a message.  The claim holds the claimer's process id
 * (claim_alive) and appears whole: written to a file of this process's own
 * and linked to path, which fails when path exists, so that no other run
 * ever reads a claim without its id. */
static int take_claim(const char *path)
{
  char tmp[1200], pid_text[32];
  snprintf(tmp, sizeof tmp, "%s.%ld", path, (long) getpid());
  snprintf(pid_text, sizeof pid_text, "%ld\n", (long) getpid());
  FILE *f = fopen(tmp, "w");
  if (f == NULL || fputs(pid_text, f) == EOF || fclose(f) != 0) {
    fprintf(stderr, "paper_t0: %s: cannot write\n", tmp);
    remove(tmp);
    return -1;
  }
  int linked = link(tmp, path);
  int link_errno = errno;
  if (remove(tmp) != 0) {
    fprintf(stderr, "paper_t0: %s: cannot remove: %s\n", tmp,
            strerror(errno));
    return -1;
  }
  if (linked == 0)
    return 1;
  if (link_errno == EEXIST)
    return 0;
  fprintf(stderr, "paper_t0: %s: cannot create: %s\n", path,
          strerror(link_errno));
  return -1;
}

/* sweep.c's build of a task's shell */
static int build_task_shell(const shellbd_sweep_plan *plan, int preset,
                            const shellbd_sweep_task *task,
                            shellbd_network **net, shellbd_error *err)
{
  shellbd_build_params b = plan->build;
  b.beads = task->beads;
  b.radius = task->radius;
  b.k_bond = task->kbond;
  b.mixing = shellbd_preset_mixing(preset);
  b.seed = task_seed(plan, task);
  return shellbd_build_shell(&b, net, err);
}

/* One process's share: every task of the enabled parts that has no result
 * and that no other process has claimed.  0, or 1 after a message. */
static int work_tasks(const shellbd_sweep_plan *plan, int preset,
                      const char *pname, const shellbd_sweep_task *items,
                      const point_dir *pd, size_t nr, size_t shells,
                      const int *parts_on)
{
  for (int o = 0; o < N_PARTS; o++) {
    const int part = part_order[o];
    if (!parts_on[part])
      continue;
    for (size_t i = 0; i < nr; i++)
      for (size_t j = 0; j < shells; j++) {
        char path[1100], msg[1400];
        result_path(path, sizeof path, &pd[i], part, j);
        if (access(path, F_OK) == 0)
          continue;
        claim_path(path, sizeof path, &pd[i], part, j);
        int got = take_claim(path);
        if (got < 0)
          return 1;
        if (got == 0)
          continue;
        const shellbd_sweep_task *task = &items[i * shells + j];
        shell_result s = { .seed = task_seed(plan, task) };
        shellbd_error err = { 0 };
        shellbd_network *net = NULL;
        int st = build_task_shell(plan, preset, task, &net, &err);
        if (st == SHELLBD_OK)
          st = run_part(part, net, &s, &err);
        shellbd_network_free(net);
        if (st != SHELLBD_OK) {
          fprintf(stderr, "paper_t0: %s N = %zu shell %zu, %s: %s\n", pname,
                  task->beads, j, part_names[part], err.message);
          return 1;
        }
        if (write_result(&pd[i], part, j, &s, msg, sizeof msg) != 0) {
          fprintf(stderr, "paper_t0: %s\n", msg);
          return 1;
        }
        printf("INFO %s N = %zu shell %zu: %s done, %.1f CPU s\n", pname,
               task->beads, j, part_names[part], s.cpu[part]);
      }
  }
  return 0;
}

/* Is the claim at path held by a running process?  A claim names its
 * process (work_tasks); one whose process has gone (killed, a session
 * ended) or that names none is stale. */
static int claim_alive(const char *path)
{
  char text[32];
  if (verify_workdir_slurp(path, text, sizeof text) != 0)
    return 0;
  char *end;
  errno = 0;
  long pid = strtol(text, &end, 10);
  if (end == text || *end != '\n' || errno != 0 || pid <= 0)
    return 0;
  if ((pid_t) pid == getpid())
    return 0; /* our own, of a task we have finished */
  return kill((pid_t) pid, 0) == 0 || errno == EPERM;
}

/* Count the enabled tasks without a result, removing stale claims; those
 * claimed by another running process (another run on the same work
 * directory) in *elsewhere; a claim beside a finished task's result is
 * removed unless its process runs.  0, or 1 after a message. */
static int scan_tasks(const point_dir *pd, size_t nr, size_t shells,
                      const int *parts_on, size_t *pending,
                      size_t *elsewhere)
{
  char path[1100];
  *pending = *elsewhere = 0;
  for (int part = 0; part < N_PARTS; part++)
    for (size_t i = 0; parts_on[part] && i < nr; i++)
      for (size_t j = 0; j < shells; j++) {
        result_path(path, sizeof path, &pd[i], part, j);
        int finished = access(path, F_OK) == 0;
        claim_path(path, sizeof path, &pd[i], part, j);
        if (finished) {  /* a claim left beside a result is spent */
          if (!claim_alive(path) && remove(path) != 0 && errno != ENOENT) {
            fprintf(stderr, "paper_t0: %s: cannot remove: %s\n", path,
                    strerror(errno));
            return 1;
          }
          continue;
        }
        if (claim_alive(path)) {
          (*elsewhere)++;
          continue;
        }
        if (remove(path) != 0 && errno != ENOENT) {
          fprintf(stderr, "paper_t0: %s: cannot remove: %s\n", path,
                  strerror(errno));
          return 1;
        }
        (*pending)++;
      }
  return 0;
}

/* Run the pending tasks with `jobs` processes, then wait for those that
 * another run is computing; 0, or 1. */
static int run_tasks(const shellbd_sweep_plan *plan, int preset,
                     const char *pname, const shellbd_sweep_task *items,
                     const point_dir *pd, size_t nr, size_t shells,
                     const int *parts_on, long jobs)
{
  size_t pending, elsewhere;
  if (scan_tasks(pd, nr, shells, parts_on, &pending, &elsewhere) != 0)
    return 1;
  if (elsewhere > 0)
    printf("INFO %s: %zu tasks are being computed by another run on this "
           "work directory\n", pname, elsewhere);
  printf("INFO %s: %zu tasks to run (%zu radii x %zu shells x the parts), "
         "by %ld processes\n", pname, pending, nr, shells,
         jobs < (long) pending ? jobs : (long) pending);
  int failed = 0;
  if (jobs <= 1 || pending <= 1)
    failed = work_tasks(plan, preset, pname, items, pd, nr, shells,
                        parts_on);
  else {
    pid_t children[64];
    long started = 0;
    fflush(stdout);
    fflush(stderr);
    for (long w = 0; w < jobs && w < (long) pending && w < 64; w++) {
      pid_t pid = fork();
      if (pid < 0) {
        fprintf(stderr, "paper_t0: fork: %s\n", strerror(errno));
        failed = 1;
        break;
      }
      if (pid == 0) {
        int st = work_tasks(plan, preset, pname, items, pd, nr, shells,
                            parts_on);
        fflush(stdout);
        fflush(stderr);
        _exit(st);
      }
      children[started++] = pid;
    }
    for (long w = 0; w < started; w++) {
      int ws;
      while (waitpid(children[w], &ws, 0) < 0)
        if (errno != EINTR) {
          ws = -1;
          break;
        }
      if (ws == -1 || !WIFEXITED(ws) || WEXITSTATUS(ws) != 0)
        failed = 1;
    }
  }
  /* our claims are stale now; wait for tasks another run holds, and
   * compute those whose claimer has gone */
  while (!failed) {
    if (scan_tasks(pd, nr, shells, parts_on, &pending, &elsewhere) != 0)
      return 1;
    if (pending > 0)
      failed = work_tasks(plan, preset, pname, items, pd, nr, shells,
                          parts_on);
    else if (elsewhere > 0)
      sleep(10);
    else
      break;
  }
  return failed;
}

/* ---- the ensemble ------------------------------------------------------- */

/* The claims' estimates from the shells chosen by pick[r][j] (NULL: all,
 * as they are): per radius the fit of the mean independent curve and the
 * mean f_n(0).  The power laws and l2/l1 use the radii whose mean curve
 * constrains both regimes of Eq. 3 (*used of them); returns 0, or -1 when
 * fewer than 2 do (the f_n, jump and Hessian estimates are set anyway). */
enum { C_K1, C_K2, C_L1, C_L2, C_RATIO, C_MODE, C_JUMP, C_K1H, C_CLAIMS };

static int estimate(const radius_result *rr, size_t nr, size_t **pick,
                    shellbd_fit_workspace *w, double *est, double *per_radius,
                    size_t *used)
{
  double lnR[MAX_RADII], lk1[MAX_RADII], lk2[MAX_RADII], ll1[MAX_RADII],
      ll2[MAX_RADII], lnRh[MAX_RADII], lk1h[MAX_RADII];
  double ratio = 0;
  size_t m = 0; /* radii whose mean curve constrains Eq. 3 */
  for (size_t i = 0; i < nr; i++) {
    const radius_result *x = &rr[i];
    double L[NF] = { 0 }, fn[NM] = { 0 }, k1h = 0;
    for (size_t j = 0; j < x->shells; j++) {
      const shell_result *s = &x->s[pick ? pick[i][j] : j];
      for (size_t k = 0; k < NF; k++)
        L[k] += s->L_ind[k] / (double) x->shells;
      for (size_t n = 0; n < NM; n++)
        fn[n] += s->fn0[n] / (double) x->shells;
      k1h += s->k1_hessian / (double) x->shells;
    }
    lnRh[i] = log(x->radius);
    lk1h[i] = log(k1h);
    shellbd_fit_result f;
    int fitted = fit_curve(w, L, &f) == 0;
    if (fitted) {
      lnR[m] = log(x->radius);
      lk1[m] = log(f.k1);
      lk2[m] = log(f.k2);
      ll1[m] = log(f.l1);
      ll2[m] = log(f.l2);
      ratio += f.l2 / f.l1;
      m++;
    }
    if (per_radius != NULL) {
      double *p = per_radius + i * 7;
      p[0] = fitted ? f.k1 : NAN;
      p[1] = fitted ? f.k2 : NAN;
      p[2] = fitted ? f.l1 : NAN;
      p[3] = fitted ? f.l2 : NAN;
      p[4] = k1h;
      p[5] = fitted ? f.F1 : NAN;
      p[6] = fitted;
    }
    if (i + 1 == nr) {
      double lnn[7], lf[7];
      for (size_t n = 2; n <= 8; n++) {
        lnn[n - 2] = log((double) n);
        lf[n - 2] = log(fn[n]);
      }
      est[C_MODE] = slope(lnn, lf, 7);
      double at;
      est[C_JUMP] = largest_jump(L, &at);
    }
  }
  est[C_K1H] = slope(lnRh, lk1h, nr);
  if (used != NULL)
    *used = m;
  if (m < 2)
    return -1;
  est[C_K1] = slope(lnR, lk1, m);
  est[C_K2] = slope(lnR, lk2, m);
  est[C_L1] = slope(lnR, ll1, m);
  est[C_L2] = slope(lnR, ll2, m);
  est[C_RATIO] = ratio / (double) m;
  return 0;
}

static int parse_list(const char *text, double *v, size_t max)
{
  size_t n = 0;
  char buffer[512], *state = NULL;
  snprintf(buffer, sizeof buffer, "%s", text);
  /* strtok_r: a caller may be inside a strtok loop of its own */
  for (char *t = strtok_r(buffer, ", ", &state); t != NULL && n < max;
       t = strtok_r(NULL, ", ", &state))
    if (shellbd_parse_double(t, &v[n]) == SHELLBD_OK && v[n] > 0)
      n++;
  return (int) n;
}

/* One bootstrap resample: shells drawn with replacement within each
 * radius, pick[i][j] the j-th draw at radius i. */
static void draw_resample(gsl_rng *rng, const radius_result *rr, size_t nr,
                          size_t **pick)
{
  for (size_t i = 0; i < nr; i++)
    for (size_t j = 0; j < rr[i].shells; j++)
      pick[i][j] = gsl_rng_uniform_int(rng, rr[i].shells);
}

/* ---- the spectrum part: what sets f_n(0) -------------------------------- */

/* The radius means of f_n (relaxed or built) of the shells pick[i][j]. */
static void spectrum_means(const radius_result *rr, size_t nr, size_t **pick,
                           int relaxed, double (*mean)[NS])
{
  for (size_t i = 0; i < nr; i++) {
    for (size_t n = 0; n < NS; n++)
      mean[i][n] = 0;
    for (size_t j = 0; j < rr[i].shells; j++) {
      const shell_result *s = &rr[i].s[pick ? pick[i][j] : j];
      for (size_t n = 0; n < NS; n++)
        mean[i][n] += (relaxed ? s->fn_relaxed[n] : s->fn_built[n])
                      / (double) rr[i].shells;
    }
  }
}

/* The level of f_n(0) (its mean over the paper's n = 2..8), its exponent
 * on N over the radii; at the largest radius the slope of ln f_n on ln n
 * over n = 2..floor(pi R) (the spectrum below the bead granularity: about
 * 2 pi R / 0.8 beads go round the equator, and f_n rises towards the
 * Poisson level as n approaches that count), the level over the Poisson
 * one, and the level of the built shells over that of the relaxed. */
enum { S_EXPONENT, S_SLOPE, S_POISSON, S_BUILT, S_STATS };

static double poisson_level(size_t beads, double radius)
{
  /* |sum_j r_perp e^{i n phi}| of N uniform points on the sphere: Rayleigh
   * with <|.|^2> = N <r_perp^2> = 2 N R^2 / 3, mean sqrt(pi)/2 of its root */
  return 0.886226925452758 * radius * sqrt(2.0 / (3.0 * (double) beads))
         / M_PI;
}

static size_t granularity_band(double radius)
{
  size_t top = (size_t) floor(M_PI * radius);
  return top > NS - 1 ? NS - 1 : top < 3 ? 3 : top;
}

static double band_level(const double *f)
{
  double w = 0;
  for (size_t n = 2; n <= 8; n++)
    w += f[n] / 7.0;
  return w;
}

static void spectrum_stats(const radius_result *rr, size_t nr,
                           double (*mean)[NS], double (*built)[NS],
                           double *out)
{
  double lnN[MAX_RADII], lnW[MAX_RADII], lnn[NS], lf[NS];
  for (size_t i = 0; i < nr; i++) {
    lnN[i] = log((double) rr[i].beads);
    lnW[i] = log(band_level(mean[i]));
  }
  const size_t last = nr - 1;
  out[S_EXPONENT] = nr >= 2 ? slope(lnN, lnW, nr) : NAN;
  out[S_POISSON] = band_level(mean[last])
                   / poisson_level(rr[last].beads, rr[last].radius);
  out[S_BUILT] = band_level(built[last]) / band_level(mean[last]);
  const size_t top = granularity_band(rr[last].radius);
  for (size_t n = 2; n <= top; n++) {
    lnn[n - 2] = log((double) n);
    lf[n - 2] = log(mean[last][n]);
  }
  out[S_SLOPE] = slope(lnn, lf, top - 1);
}

static void spectrum_report(verify_run *run, const char *pname,
                            const radius_result *rr, size_t nr, FILE *table)
{
  double (*mean)[NS] = malloc(MAX_RADII * sizeof *mean);
  double (*built)[NS] = malloc(MAX_RADII * sizeof *built);
  size_t *pick_store = malloc(MAX_RADII * MAX_SHELLS * sizeof *pick_store);
  double *boot = malloc((size_t) REPLICATES * S_STATS * sizeof *boot);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (mean == NULL || built == NULL || pick_store == NULL || boot == NULL
      || rng == NULL) {
    verify_error(run, "paper-t0-spectrum", "26", "out of memory");
    goto done;
  }
  spectrum_means(rr, nr, NULL, 1, mean);
  spectrum_means(rr, nr, NULL, 0, built);
  for (size_t i = 0; i < nr; i++) {
    double lnn[7], lf[7];
    for (size_t n = 2; n <= 8; n++) {
      lnn[n - 2] = log((double) n);
      lf[n - 2] = log(mean[i][n]);
    }
    verify_info(run, "%s N = %zu spectrum, mean of %zu shells: F = 0 steady "
                "state f_2 %.3g f_4 %.3g f_8 %.3g f_16 %.3g f_30 %.3g "
                "(slope on n over 2..8: %.3g); as built f_2 %.3g f_8 %.3g "
                "f_30 %.3g; Poisson placement %.3g", pname, rr[i].beads,
                rr[i].shells, mean[i][2], mean[i][4], mean[i][8],
                mean[i][16], mean[i][30], slope(lnn, lf, 7), built[i][2],
                built[i][8], built[i][30],
                poisson_level(rr[i].beads, rr[i].radius));
    for (size_t j = 0; table != NULL && j < rr[i].shells; j++)
      for (int relaxed = 0; relaxed < 2; relaxed++) {
        const shell_result *s = &rr[i].s[j];
        fprintf(table, "%s,%zu,%.17g,%zu,%s", pname, rr[i].beads,
                rr[i].radius, j, relaxed ? "steady_state_F0" : "built");
        for (size_t n = 0; n < NS; n++)
          fprintf(table, ",%.8g",
                  relaxed ? s->fn_relaxed[n] : s->fn_built[n]);
        fputc('\n', table);
      }
  }
  double est[S_STATS];
  spectrum_stats(rr, nr, mean, built, est);
  size_t *pick[MAX_RADII];
  char key[64];
  snprintf(key, sizeof key, "paper_t0/spectrum/%s", pname);
  gsl_rng_set(rng, shellbd_seed_for_gsl(shellbd_seed_derive(1, key)));
  for (size_t i = 0; i < nr; i++)
    pick[i] = pick_store + i * MAX_SHELLS;
  for (size_t b = 0; b < REPLICATES; b++) {
    draw_resample(rng, rr, nr, pick);
    spectrum_means(rr, nr, pick, 1, mean);
    spectrum_means(rr, nr, pick, 0, built);
    spectrum_stats(rr, nr, mean, built, boot + b * S_STATS);
  }
  size_t fewest = SIZE_MAX;
  for (size_t i = 0; i < nr; i++)
    fewest = rr[i].shells < fewest ? rr[i].shells : fewest;
  static const struct {
    int stat;
    const char *id, *claim, *source, *why;
    double reference;
  } notes[] = {
    { S_EXPONENT, "t0-mode-level-N-exponent",
      "the level of f_n(0) (its mean over n = 2..8) against N at sigma = 20: "
      "its exponent", "shape disorder of fixed size per bead: -1/2 "
      "(Poisson placement: 0)",
      "a hypothesis about what sets f_n(0) (the claim is mode-exponent), "
      "not a claim of the paper", -0.5 },
    { S_SLOPE, "t0-mode-band-slope",
      "f_n(0) against n over n = 2..floor(pi R) (below the bead "
      "granularity) at the largest radius: the slope of ln f_n on ln n",
      "a white spectrum: 0 (the paper's n^-1: -1)",
      "a hypothesis about what sets f_n(0), not a claim of the paper", 0 },
    { S_POISSON, "t0-mode-over-poisson",
      "the level of f_n(0) (n = 2..8) at the largest radius over that of "
      "Poisson placement, 0.886 R sqrt(2/(3N))/pi",
      "Poisson placement: 1",
      "a hypothesis about what sets f_n(0), not a claim of the paper", 1 },
    { S_BUILT, "t0-mode-built-over-relaxed",
      "the level of f_n (n = 2..8) of the built shells over that of their "
      "F = 0 steady states, at the largest radius",
      "placement alone sets f_n(0): 1",
      "a hypothesis about what sets f_n(0), not a claim of the paper", 1 },
  };
  char radii_text[200] = "";
  for (size_t i = 0; i < nr; i++) {
    size_t len = strlen(radii_text);
    snprintf(radii_text + len, sizeof radii_text - len, "%s%zu",
             i ? "," : "", rr[i].beads);
  }
  for (size_t c = 0; c < sizeof notes / sizeof notes[0]; c++) {
    double col[REPLICATES];
    size_t count = 0;
    for (size_t b = 0; b < REPLICATES; b++)
      if (isfinite(boot[b * S_STATS + notes[c].stat]))
        col[count++] = boot[b * S_STATS + notes[c].stat];
    char ci[160] = "no interval (fewer than 5 shells at a radius)";
    if (fewest >= 5 && count == REPLICATES) {
      qsort(col, count, sizeof *col, compare_doubles);
      snprintf(ci, sizeof ci, "95%% percentile bootstrap CI [%.4g, %.4g] "
               "over shells (%d resamples)", col[49], col[REPLICATES - 50],
               REPLICATES);
    }
    char id[80], why[400], method[400];
    snprintf(id, sizeof id, "%s-%s", notes[c].id, pname);
    snprintf(why, sizeof why, "%s; %s", notes[c].why, ci);
    snprintf(method, sizeof method, "f_n, n = 0..30 (Eq. 9), of the F = 0 "
             "T = 0 steady state of %zu shells per N = %s (sigma = 20, the "
             "sweep's seeds, %s preset), means per N", fewest, radii_text,
             pname);
    verify_note(run, &(verify_note_row) {
      .id = id, .item = "26", .claim = notes[c].claim, .method = method,
      .source = notes[c].source, .why = why, .unit = "",
      .reference = notes[c].reference, .measured = est[notes[c].stat],
      .se = NAN });
  }
done:
  gsl_rng_free(rng);
  free(boot);
  free(pick_store);
  free(built);
  free(mean);
}

/* ---- the mean curves as a sweep's curve.csv ---------------------------- */

/* One branch of the mean curve over the shells of one radius, in the
 * columns of a sweep's curve.csv (docs/formats.md) that `shellbd fit`,
 * `scaling` and `plot curve` read: the mean extension and its SE over
 * shells; strain = <L(F)>/<L(0)> - 1 with the ratio estimator's SE,
 * SD_s(L_s(F) - (1 + strain) L_s(0)) / (sqrt(m) <L(0)>).  kT = 0.
 * which: 0 independent, 1 continued up, 2 continued down. */
static void write_branch(FILE *f, const char *pname, const radius_result *x,
                         double kbond, int which)
{
  const size_t m = x->shells;
  double L0 = 0;
  for (size_t j = 0; j < m; j++)
    L0 += (which == 0 ? x->s[j].L_ind[0] : x->s[j].L_up[0]) / (double) m;
  for (size_t kk = 0; kk < NF; kk++) {
    size_t k = which == 2 ? NF - 1 - kk : kk;
    double mean = 0;
    for (size_t j = 0; j < m; j++) {
      const shell_result *s = &x->s[j];
      mean += (which == 0 ? s->L_ind[k] : which == 1 ? s->L_up[k]
                                                     : s->L_down[k])
              / (double) m;
    }
    const double strain = mean / L0 - 1;
    double var = 0, var_ratio = 0;
    for (size_t j = 0; j < m; j++) {
      const shell_result *s = &x->s[j];
      double L = which == 0 ? s->L_ind[k] : which == 1 ? s->L_up[k]
                                                       : s->L_down[k];
      double l0 = which == 0 ? s->L_ind[0] : s->L_up[0];
      var += (L - mean) * (L - mean);
      double d = L - (1 + strain) * l0;
      var_ratio += d * d;
    }
    double se = m > 1 ? sqrt(var / (double) (m - 1) / (double) m) : NAN;
    double se_strain = m > 1 ? sqrt(var_ratio / (double) (m - 1)
                                    / (double) m) / L0 : NAN;
    fprintf(f, "%zu,%.17g,%.17g,0,%s,%.17g,%s%zu,%.17g,%.17g,%.17g,%.17g\n",
            x->beads, x->radius, kbond, pname, tensions[k],
            which == 0 ? "" : which == 1 ? "up," : "down,", m, mean, se,
            strain, se_strain);
  }
}

static void write_curves(const char *pname, const radius_result *rr,
                         size_t nr, double kbond, FILE *curve, FILE *follow)
{
  for (size_t i = 0; i < nr; i++) {
    if (curve != NULL)
      write_branch(curve, pname, &rr[i], kbond, 0);
    if (follow != NULL && isfinite(rr[i].s[0].L_up[0])) {
      write_branch(follow, pname, &rr[i], kbond, 1);
      write_branch(follow, pname, &rr[i], kbond, 2);
    }
  }
}

static int run_preset(verify_run *run, int preset, const double *radii,
                      size_t nr, size_t shells, FILE *table,
                      FILE *spectrum, FILE *curve, FILE *follow,
                      const char *work, const int *parts_on, long jobs)
{
  const char *pname = shellbd_preset_name(preset);
  shellbd_sweep_plan plan;
  shellbd_sweep_plan_default(&plan);
  plan.density = 20;
  plan.n_radius = nr;
  memcpy(plan.radius, radii, nr * sizeof *radii);
  plan.kT[0] = 1e-3;
  plan.n_forces = NF;
  memcpy(plan.forces, tensions, sizeof tensions);
  plan.shells = shells;
  plan.spec.preset = preset;
  shellbd_error err = { 0 };
  if (shellbd_sweep_plan_finish(&plan, &err) != SHELLBD_OK) {
    verify_error(run, "paper-t0-plan", "-", err.message);
    return 1;
  }
  radius_result rr[MAX_RADII];
  memset(rr, 0, sizeof rr);
  shellbd_fit_workspace *w = shellbd_fit_alloc(NF - 1);
  shellbd_sweep_task *items = calloc(nr * shells, sizeof *items);
  point_dir *pd = calloc(nr, sizeof *pd);
  int failed = w == NULL || items == NULL || pd == NULL;
  size_t refused_total = 0, fitted_total = 0;
  /* tasks are (point, shell, force) in independent mode: the force-0 task
   * of each (point, shell) names its shell */
  size_t tasks = shellbd_sweep_tasks(&plan);
  for (size_t t = 0; t < tasks && !failed; t++) {
    shellbd_sweep_task task;
    if (shellbd_sweep_task_describe(&plan, t, &task) != SHELLBD_OK
        || task.first_force != 0)
      continue;
    items[task.point * shells + task.shell] = task;
    radius_result *x = &rr[task.point];
    if (x->s == NULL) {
      x->s = calloc(shells, sizeof *x->s);
      if (x->s == NULL) {
        failed = 1;
        break;
      }
      x->beads = task.beads;
      x->radius = task.radius;
      x->shells = shells;
      point_dir *p = &pd[task.point];
      snprintf(p->dir, sizeof p->dir, "%s/%s-N%zu", work, pname, task.beads);
      p->beads = task.beads;
      p->radius = task.radius;
      p->point_key = items[task.point * shells + task.shell].point_key;
      char msg[1400];
      if (open_point_dir(pname, p, plan.master_seed, msg, sizeof msg) != 0) {
        verify_error(run, "paper-t0-work", "-", msg);
        failed = 1;
        break;
      }
    }
  }
  if (!failed && run_tasks(&plan, preset, pname, items, pd, nr, shells,
                           parts_on, jobs) != 0) {
    char id[80];
    snprintf(id, sizeof id, "paper-t0-shell-%s", pname);
    verify_error(run, id, "-", "a task failed (its message is above)");
    failed = 1;
  }
  for (size_t i = 0; i < nr && !failed; i++)
    for (size_t j = 0; j < shells && !failed; j++) {
    const shellbd_sweep_task *task = &items[i * shells + j];
    radius_result *x = &rr[i];
    shell_result *s = &x->s[j];
    s->seed = task_seed(&plan, task);
    s->k1_hessian = NAN;
    for (size_t k = 0; k < NF; k++) {
      s->L_up[k] = s->L_down[k] = NAN;
      s->snap_up[k] = s->snap_down[k] = 0;
    }
    for (int part = 0; part < N_PARTS && !failed; part++) {
      char msg[1400];
      s->cpu[part] = NAN;
      if (!parts_on[part])
        continue;
      int got = read_result(&pd[i], part, j, s, msg, sizeof msg);
      if (got != 1) {
        if (got == 0) {
          char path[1100];
          result_path(path, sizeof path, &pd[i], part, j);
          snprintf(msg, sizeof msg, "%s: no result after the run", path);
        }
        verify_error(run, "paper-t0-result", "-", msg);
        failed = 1;
      }
    }
    if (failed)
      break;
    shellbd_fit_result f;
    int fr = fit_curve(w, s->L_ind, &f);
    s->fit_ok = fr == 0;
    if (fr == 0) {
      s->k1 = f.k1;
      s->k2 = f.k2;
      s->F1 = f.F1;
      s->l1 = f.l1;
      s->l2 = f.l2;
      fitted_total++;
    } else {
      s->k1 = s->k2 = s->F1 = s->l1 = s->l2 = NAN;
      refused_total++;
    }
    double at_ind, at_up;
    double j_ind = largest_jump(s->L_ind, &at_ind);
    double j_up = largest_jump(s->L_up, &at_up);
    double hyst = parts_on[PART_FOLLOW] ? 0 : NAN, first_fold = NAN;
    int folds = 0;
    for (size_t k = 0; k < NF; k++) {
      double d = fabs(s->L_up[k] - s->L_down[k]);
      if (d > hyst)
        hyst = d;
      if (s->snap_up[k]) {
        folds++;
        if (isnan(first_fold))
          first_fold = tensions[k];
      }
    }
    if (table != NULL) {
      fprintf(table, "%s,%zu,%.17g,%zu,%lu,%.4g,%.4g,%.4g,%d,%.10g,%.10g,"
              "%.10g,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.8g,%d,%.8g,%.8g,%.8g",
              pname, task->beads, task->radius, task->shell, s->seed,
              s->cpu[PART_CURVE], s->cpu[PART_K1], s->cpu[PART_FOLLOW],
              s->fit_ok, s->k1, s->k2, s->F1, s->l1, s->l2, s->k1_hessian,
              j_ind, at_ind, j_up, at_up, folds, first_fold, hyst,
              s->L_ind[0]);
      for (size_t n = 0; n < NM; n++)
        fprintf(table, ",%.8g", s->fn0[n]);
      for (size_t k = 0; k < NF; k++)
        fprintf(table, ",%.12g", s->L_ind[k]);
      for (size_t k = 0; k < NF; k++)
        fprintf(table, ",%.12g", s->L_up[k]);
      for (size_t k = 0; k < NF; k++)
        fprintf(table, ",%.12g", s->L_down[k]);
      fprintf(table, "\n");
      fflush(table);
    }
    verify_info(run, "%s N = %zu shell %zu (seed %lu): CPU s %.1f (curve) "
                "%.1f (k1) %.1f (follow); own "
                "Eq. 3 fit %s; Hessian k1 = %.4g; %d folds on the way up "
                "(first in the interval ending at F = %g); largest jump "
                "%.4g (independent, at %g) %.4g (continued, at %g); "
                "largest up/down gap %.4g a (nan: the part was not run)",
                pname, task->beads, task->shell, s->seed,
                s->cpu[PART_CURVE], s->cpu[PART_K1], s->cpu[PART_FOLLOW],
                s->fit_ok ? "constrained" : "refused",
                s->k1_hessian, folds, first_fold, j_ind, at_ind, j_up, at_up,
                hyst);
  }
  const double kbond = items != NULL ? items[0].kbond : NAN;
  free(items);
  free(pd);
  if (failed) {
    for (size_t i = 0; i < nr; i++)
      free(rr[i].s);
    shellbd_fit_free(w);
    return 1;
  }
  verify_info(run, "%s: own Eq. 3 fits of the independent curves: %zu "
              "constrained, %zu refused (both regimes not constrained)",
              pname, fitted_total, refused_total);

  if (parts_on[PART_SPECTRUM])
    spectrum_report(run, pname, rr, nr, spectrum);
  write_curves(pname, rr, nr, kbond, curve,
               parts_on[PART_FOLLOW] ? follow : NULL);

  /* the estimates, then the bootstrap */
  double est[C_CLAIMS], per_radius[MAX_RADII * 7];
  for (size_t c = 0; c < C_CLAIMS; c++)
    est[c] = NAN;
  size_t used = 0;
  int have = estimate(rr, nr, NULL, w, est, per_radius, &used) == 0;
  for (size_t i = 0; i < nr; i++)
    verify_info(run, "%s N = %zu (R = %.6g), mean independent curve of %zu "
                "shells: Eq. 3 %s: k1 = %.5g, k2 = %.5g, F1 = %.5g, "
                "l1 = %.5g, l2 = %.5g (f0/a, f0, a); mean Hessian k1 = %.5g",
                pname, rr[i].beads, rr[i].radius, rr[i].shells,
                per_radius[i * 7 + 6] != 0 ? "constrained" : "refused",
                per_radius[i * 7], per_radius[i * 7 + 1],
                per_radius[i * 7 + 5], per_radius[i * 7 + 2],
                per_radius[i * 7 + 3], per_radius[i * 7 + 4]);
  verify_info(run, "%s: the power laws use the %zu of %zu radii whose mean "
              "curve constrains Eq. 3", pname, used, nr);
  double *boot = malloc((size_t) REPLICATES * C_CLAIMS * sizeof *boot);
  size_t *pick_store = malloc(nr * shells * sizeof *pick_store);
  size_t *pick[MAX_RADII];
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  unsigned char *valid = malloc(REPLICATES);
  size_t good = 0, dropped = 0;
  if (boot != NULL && pick_store != NULL && rng != NULL && valid != NULL) {
    char key[64];
    snprintf(key, sizeof key, "paper_t0/bootstrap/%s", pname);
    gsl_rng_set(rng, shellbd_seed_for_gsl(shellbd_seed_derive(1, key)));
    for (size_t i = 0; i < nr; i++)
      pick[i] = pick_store + i * shells;
    for (size_t b = 0; b < REPLICATES; b++) {
      draw_resample(rng, rr, nr, pick);
      int ok = estimate(rr, nr, pick, w, boot + b * C_CLAIMS, NULL, NULL)
               == 0;
      valid[b] = (unsigned char) ok;
      good += ok;
      dropped += !ok;
    }
  }
  /* The margins, fixed before the data (verify/README.md, "Margins"), the
   * same as the thermal groups'. */
  static const struct {
    int claim;
    const char *id, *item, *text, *source, *reason;
    double paper, low, high;
  } claims[] = {
    { C_K1, "t0-k1-exponent", "26", "Eq. 6: k1 / (sigma sqrt(k_bond)) ~ R^-1",
      "Eq. 6", "+-0.15 on every exponent: separates Eq. 7's -0.25 from both "
      "0 and -0.5", -1, -1.15, -0.85 },
    { C_K2, "t0-k2-exponent", "26", "Eq. 7: k2 / k_bond ~ R^-0.25", "Eq. 7",
      "+-0.15 on every exponent: separates Eq. 7's -0.25 from both 0 and "
      "-0.5", -0.25, -0.4, -0.1 },
    { C_L1, "t0-l1-exponent", "26", "Fig. 1 B: l1 ~ R", "Fig. 1 B",
      "+-0.15 on every exponent", 1, 0.85, 1.15 },
    { C_L2, "t0-l2-exponent", "26", "Fig. 1 B: l2 ~ R", "Fig. 1 B",
      "+-0.15 on every exponent", 1, 0.85, 1.15 },
    { C_RATIO, "t0-l2-over-l1", "26",
      "l2 / l1 ~ 4 (4 k2^2/(k1 + k2)^2, Eqs. 4-5, mean over radii)",
      "Fig. 1 B", "+-20 %: a ratio read off Fig. 1B", 4, 3.2, 4.8 },
    { C_MODE, "t0-mode-exponent", "26",
      "zero-tension amplitudes f_n(0) ~ n^-1, n = 2..8 (largest radius)",
      "Results, Fig. 2", "+-0.15 on every exponent", -1, -1.15, -0.85 },
    { C_JUMP, "t0-jump", "26",
      "Fig. 2 C (red): at T = 0 the tension-strain curve is relatively "
      "smooth (largest strain jump beyond the trend, largest radius)",
      "Fig. 2 C",
      "below 0.05: a quarter of the ~20 % jump of the hot curves", NAN,
      -INFINITY, 0.05 },
  };
  /* The fewest shells at a radius: below 5 a percentile bootstrap covers
   * far less than 95 % (verify/bootstrap.awk gives no CI then either). */
  size_t fewest = SIZE_MAX;
  for (size_t i = 0; i < nr; i++)
    if (rr[i].shells < fewest)
      fewest = rr[i].shells;
  for (size_t c = 0; c < sizeof claims / sizeof claims[0]; c++) {
    char id[80], claim[300], method[900];
    snprintf(id, sizeof id, "%s-%s", claims[c].id, pname);
    snprintf(claim, sizeof claim, "%s (T = 0, %s preset)", claims[c].text,
             pname);
    int from_fit = claims[c].claim != C_MODE && claims[c].claim != C_JUMP;
    double lo = NAN, hi = NAN;
    double measured = have || !from_fit ? est[claims[c].claim] : NAN;
    /* Percentile ends with the failed resamples counted as -inf at the
     * lower end and +inf at the upper (as verify/bootstrap.awk): failures
     * widen the interval, and more than 2.5 % of them leave it open. */
    size_t count = 0, failed = 0;
    double *col = malloc(REPLICATES * sizeof *col);
    for (size_t b = 0; col != NULL && valid != NULL && boot != NULL
                       && b < REPLICATES; b++) {
      if (from_fit && !valid[b])
        failed++;
      else
        col[count++] = boot[b * C_CLAIMS + claims[c].claim];
    }
    if (col != NULL && count >= 2 && isfinite(measured)
        && fewest >= 5 && fewest != SIZE_MAX) {
      qsort(col, count, sizeof *col, compare_doubles);
      const size_t B = REPLICATES;
      size_t kl = (size_t) ceil(0.025 * (double) B);
      if (kl < 1)
        kl = 1;
      const size_t kh = B + 1 - kl;
      lo = kl > failed ? col[kl - failed - 1] : NAN;
      hi = kh <= count ? col[kh - 1] : NAN;
      if (isnan(lo) || isnan(hi))
        lo = hi = NAN;
    }
    free(col);
    char radii_text[200] = "";
    for (size_t i = 0; i < nr; i++) {
      size_t len = strlen(radii_text);
      snprintf(radii_text + len, sizeof radii_text - len, "%s%zu",
               i ? "," : "", rr[i].beads);
    }
    snprintf(method, sizeof method,
             "T = 0 steady states (KINSOL/CVODE, force_tol 1e-9 f0) of %zu "
             "shells per N = %s (sigma = 20, sweep's seeds, %s preset) at the "
             "paper's tensions 0..100 f0, each from the built shell; Eq. 3 "
             "on the mean curve per N", shells, radii_text, pname);
    char ci_method[200];
    snprintf(ci_method, sizeof ci_method,
             "95%% percentile bootstrap over shells, %d resamples, %zu failed "
             "(counted at both ends), none below 5 shells", REPLICATES,
             failed);
    verify_replicate(run, &(verify_claim) {
      .id = id, .item = claims[c].item, .claim = claim, .method = method,
      .source = claims[c].source, .reason = claims[c].reason,
      .ci_method = ci_method, .unit = "", .paper = claims[c].paper,
      .region_low = claims[c].low, .region_high = claims[c].high,
      .measured = measured, .se = NAN, .ci_low = lo, .ci_high = hi });
  }
  verify_info(run, "%s: %zu of %d bootstrap resamples had >= 2 radii whose "
              "mean curve constrains Eq. 3 (%zu dropped for the fitted "
              "claims)", pname, good, REPLICATES, dropped);
  /* the Hessian k1 (diagnostic) */
  if (boot != NULL && valid != NULL) {
    double *col = malloc(REPLICATES * sizeof *col);
    size_t good_all = REPLICATES;
    if (col != NULL) {
      for (size_t b = 0; b < REPLICATES; b++)
        col[b] = boot[b * C_CLAIMS + C_K1H];
      qsort(col, good_all, sizeof *col, compare_doubles);
      size_t good = good_all;
      verify_info(run, "%s: exponent of the mean Hessian k1 on R: %.4g, 95%% "
                  "CI [%.4g, %.4g] (a diagnostic: pole-local, Eq. 6 says -1)",
                  pname, est[C_K1H],
                  col[(size_t) floor(0.025 * (double) (good - 1))],
                  col[(size_t) ceil(0.975 * (double) (good - 1))]);
      free(col);
    }
  }
  gsl_rng_free(rng);
  free(valid);
  free(boot);
  free(pick_store);
  for (size_t i = 0; i < nr; i++)
    free(rr[i].s);
  shellbd_fit_free(w);
  return 0;
}

/* Remove a directory and what it holds (the temporary work directory). */
static int remove_tree(const char *path)
{
  struct stat st;
  if (lstat(path, &st) != 0)
    return -1;
  if (S_ISDIR(st.st_mode)) {
    DIR *d = opendir(path);
    if (d == NULL)
      return -1;
    int bad = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
      if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
        continue;
      char child[1200];
      snprintf(child, sizeof child, "%s/%s", path, e->d_name);
      bad |= remove_tree(child) != 0;
    }
    bad |= closedir(d) != 0;
    if (bad)
      return -1;
  }
  return remove(path);
}

int main(void)
{
  setvbuf(stdout, NULL, _IOLBF, 0); /* progress, shell by shell */
  verify_run *run = verify_begin("paper_t0");
  if (run == NULL)
    return 1;
  int full = verify_tier_get() == VERIFY_TIER_FULL;
  double radii[MAX_RADII];
  size_t nr, shells;
  if (full) {
    static const double paper[] = { 3.5355339059327378, 5,
                                    7.0710678118654755, 10,
                                    14.142135623730951 };
    nr = 5;
    memcpy(radii, paper, sizeof paper);
    shells = 11;
  } else {
    static const double fast[] = { 2, 2.5, 2.8 };
    nr = 3;
    memcpy(radii, fast, sizeof fast);
    shells = 3;
  }
  const char *env = getenv("SHELLBD_VERIFY_RADII");
  if (env != NULL && *env) {
    int n = parse_list(env, radii, MAX_RADII);
    if (n >= 1)
      nr = (size_t) n;
  }
  env = getenv("SHELLBD_VERIFY_SHELLS");
  if (env != NULL && *env) {
    long s = strtol(env, NULL, 10);
    if (s >= 1 && s <= MAX_SHELLS)
      shells = (size_t) s;
  }
  const char *presets = getenv("SHELLBD_VERIFY_PRESETS");
  if (presets == NULL || !*presets)
    presets = "paper";
  FILE *table = NULL;
  const char *dir = getenv("SHELLBD_VERIFY_DIR");
  char path[1024];
  if (dir != NULL && *dir) {
    snprintf(path, sizeof path, "%s/paper_t0-shells.csv", dir);
    table = fopen(path, "w");
    if (table == NULL)
      verify_info(run, "cannot write paper_t0-shells.csv: the shell table "
                  "is not kept");
  }
  /* the mean curves, for shellbd fit / scaling / plot */
  FILE *curve = NULL, *follow = NULL;
  if (dir != NULL && *dir) {
    snprintf(path, sizeof path, "%s/paper_t0-curve.csv", dir);
    curve = fopen(path, "w");
    snprintf(path, sizeof path, "%s/paper_t0-follow.csv", dir);
    follow = fopen(path, "w");
    if (curve == NULL || follow == NULL)
      verify_info(run, "cannot write paper_t0-curve.csv or "
                  "paper_t0-follow.csv: the mean curves are not kept");
  }
  if (curve != NULL)
    fprintf(curve, "# paper_t0 (verify/paper_t0.c), %s tier: the mean T = 0 "
            "curve over shells per radius, each tension from the built "
            "shell (the paper's protocol)\n# kT = 0: zero temperature\n"
            "beads,radius,kbond,kT,preset,force,shells,extension,"
            "extension_se,strain,strain_se\n",
            verify_tier_name(verify_tier_get()));
  if (follow != NULL)
    fprintf(follow, "# paper_t0 (verify/paper_t0.c), %s tier: the mean T = 0 "
            "curve over shells per radius by continuation up, then down\n"
            "# kT = 0: zero temperature\n"
            "beads,radius,kbond,kT,preset,force,direction,shells,extension,"
            "extension_se,strain,strain_se\n",
            verify_tier_name(verify_tier_get()));
  FILE *spectrum = NULL;
  if (dir != NULL && *dir) {
    snprintf(path, sizeof path, "%s/paper_t0-spectrum.csv", dir);
    spectrum = fopen(path, "w");
    if (spectrum == NULL)
      verify_info(run, "cannot write paper_t0-spectrum.csv: the spectra "
                  "are not kept");
  }
  if (spectrum != NULL) {
    fprintf(spectrum, "# paper_t0 (verify/paper_t0.c), %s tier: f_n "
            "(Eq. 9), n = 0..%d, per shell, as built and at the F = 0 T = 0 "
            "steady state\npreset,beads,radius,shell,state",
            verify_tier_name(verify_tier_get()), NS - 1);
    for (size_t n = 0; n < NS; n++)
      fprintf(spectrum, ",f%zu", n);
    fputc('\n', spectrum);
  }
  if (table != NULL) {
    fprintf(table, "# paper_t0 (verify/paper_t0.c), %s tier: per shell, "
            "T = 0, tensions", verify_tier_name(verify_tier_get()));
    for (size_t k = 0; k < NF; k++)
      fprintf(table, "%s%g", k ? " " : " ", tensions[k]);
    fprintf(table, "\npreset,beads,radius,shell,seed,cpu_seconds,fit_ok,k1,"
            "k2,F1,l1,l2,k1_hessian,jump_independent,jump_independent_at,"
            "jump_up,jump_up_at,folds_up,first_fold_at,hysteresis,L0");
    for (size_t n = 0; n < NM; n++)
      fprintf(table, ",f%zu_0", n);
    const char *curve_names[] = { "ind", "up", "down" };
    for (size_t c = 0; c < 3; c++)
      for (size_t k = 0; k < NF; k++)
        fprintf(table, ",L_%s_%g", curve_names[c], tensions[k]);
    fprintf(table, "\n");
  }
  /* The work directory: SHELLBD_VERIFY_WORK/paper_t0 (make verify: kept,
   * resumed, archived by verify/partial.sh), else a temporary one. */
  char work[900];
  int scratch = 0;
  const char *wenv = getenv("SHELLBD_VERIFY_WORK");
  if (wenv != NULL && *wenv) {
    snprintf(work, sizeof work, "%s/paper_t0", wenv);
    if (mkdir(work, 0777) != 0 && errno != EEXIST) {
      verify_error(run, "paper-t0-work", "-", "SHELLBD_VERIFY_WORK: cannot "
                   "create its paper_t0 directory");
      return verify_end(run);
    }
  } else {
    const char *tmp = getenv("TMPDIR");
    snprintf(work, sizeof work, "%s/paper_t0.XXXXXX",
             tmp != NULL && *tmp ? tmp : "/tmp");
    if (mkdtemp(work) == NULL) {
      verify_error(run, "paper-t0-work", "-", "cannot make a temporary "
                   "work directory");
      return verify_end(run);
    }
    scratch = 1;
  }
  /* SHELLBD_VERIFY_PAPER_T0_PARTS: the parts to run (default all); the
   * claims need only curve. */
  int parts_on[N_PARTS] = { 1, 1, 1, 1 };
  env = getenv("SHELLBD_VERIFY_PAPER_T0_PARTS");
  if (env != NULL && *env) {
    char list[128];
    snprintf(list, sizeof list, "%s", env);
    for (int part = 0; part < N_PARTS; part++)
      parts_on[part] = 0;
    for (char *t = strtok(list, ", "); t != NULL; t = strtok(NULL, ", ")) {
      int part = 0;
      while (part < N_PARTS && strcmp(t, part_names[part]) != 0)
        part++;
      if (part == N_PARTS) {
        verify_error(run, "paper-t0-parts", "-", "SHELLBD_VERIFY_PAPER_T0_"
                     "PARTS: not one of curve, k1, follow, spectrum");
        return verify_end(run);
      }
      parts_on[part] = 1;
    }
    if (!parts_on[PART_CURVE]) {
      verify_error(run, "paper-t0-parts", "-", "SHELLBD_VERIFY_PAPER_T0_"
                   "PARTS: the claims need the part curve");
      return verify_end(run);
    }
  }
  long jobs = 1;
  env = getenv("SHELLBD_VERIFY_JOBS");
  if (env != NULL && *env) {
    char *end;
    jobs = strtol(env, &end, 10);
    if (*end != '\0' || jobs < 1 || jobs > 64)
      jobs = 1;
  }
  char buffer[128];
  snprintf(buffer, sizeof buffer, "%s", presets);
  int failed = 0;
  for (char *p = strtok(buffer, ", "); p != NULL; p = strtok(NULL, ", ")) {
    int preset = shellbd_preset_from_name(p);
    if (preset < 0) {
      verify_error(run, "paper-t0-preset", "-", "SHELLBD_VERIFY_PRESETS: "
                   "unknown preset");
      failed = 1;
      continue;
    }
    /* SHELLBD_VERIFY_RADII_<PRESET> (PAPER, AUTHORS_CODE): this preset's
     * radii, when its tasks have finished on other radii than another's */
    char name[64] = "SHELLBD_VERIFY_RADII_";
    size_t at = strlen(name);
    for (const char *c = p; *c && at + 1 < sizeof name; c++, at++)
      name[at] = *c == '-' ? '_' : (char) (*c >= 'a' && *c <= 'z'
                                           ? *c - 'a' + 'A' : *c);
    name[at] = '\0';
    double own[MAX_RADII];
    size_t n_own = nr;
    memcpy(own, radii, nr * sizeof *own);
    env = getenv(name);
    if (env != NULL && *env) {
      int n = parse_list(env, own, MAX_RADII);
      if (n < 1) {
        verify_error(run, "paper-t0-radii", "-", "SHELLBD_VERIFY_RADII_<PRESET>: "
                     "expected a comma-separated list of radii");
        failed = 1;
        continue;
      }
      n_own = (size_t) n;
    }
    failed |= run_preset(run, preset, own, n_own, shells, table, spectrum,
                         curve, follow, work, parts_on, jobs);
  }
  if (scratch && remove_tree(work) != 0)
    verify_info(run, "cannot remove the temporary work directory");
  if (curve != NULL && (ferror(curve) | (fclose(curve) != 0)))
    verify_info(run, "paper_t0-curve.csv: write failed");
  if (follow != NULL && (ferror(follow) | (fclose(follow) != 0)))
    verify_info(run, "paper_t0-follow.csv: write failed");
  if (spectrum != NULL && (ferror(spectrum) | (fclose(spectrum) != 0)))
    verify_info(run, "paper_t0-spectrum.csv: write failed");
  if (table != NULL && fclose(table) != 0)
    verify_info(run, "paper_t0-shells.csv: write failed");
  (void) failed;
  return verify_end(run);
}
