/* cli/cmd_sweep.c: `shellbd sweep` and `shellbd merge`, a whole study of the
 * paper's protocol (shellbd/sweep.h) as independent tasks: on this machine
 * in J processes (--jobs), as one slice of a cluster job (--task I/M or a
 * Slurm array), stopped by SIGINT/SIGTERM with a checkpoint and resumed
 * with --resume.  The merged curve is bit-identical however it was run. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "common.h"

static const char cmd[] = "sweep";

/* This command's one piece of global state (common.c keeps the other, the
 * names of the open temporaries): set by the signal handler, read between
 * chunks of steps (a handler can do nothing else safely). */
static volatile sig_atomic_t stop_requested = 0;

static void on_signal(int signal_number)
{
  (void) signal_number;
  stop_requested = 1;
}

enum {
  OPT_BEADS = 256, OPT_RADIUS, OPT_KBOND, OPT_KT, OPT_DENSITY, OPT_FORCE,
  OPT_SHELLS, OPT_JOBS, OPT_TASK, OPT_PRESET, OPT_SEED, OPT_TAU_BUILD,
  OPT_TAU_ZERO, OPT_TAU_SIM, OPT_WINDOW, OPT_DRAG_ZERO, OPT_DRAG, OPT_KT_ZERO,
  OPT_ZERO_STAGE, OPT_TRANSIENT_KT, OPT_TRANSIENT_TIME, OPT_PATH, OPT_DT,
  OPT_SAMPLE_EVERY, OPT_RNG, OPT_SKIN, OPT_Z, OPT_ZMAX, OPT_KEXC, OPT_WORKDIR,
  OPT_SHELLS_OUTPUT, OPT_CHECKPOINT_EVERY, OPT_QUIET, OPT_PROGRESS, OPT_RESUME,
  OPT_TEXTBOOK, OPT_TEXTBOOK_DT, OPT_TEXTBOOK_DRIFT
};

/* The sweep's own options; the nucleus options (common.h) are appended. */
static const struct option sweep_options[] = {
  { "beads", required_argument, NULL, OPT_BEADS },
  { "radius", required_argument, NULL, OPT_RADIUS },
  { "kbond", required_argument, NULL, OPT_KBOND },
  { "kT", required_argument, NULL, OPT_KT },
  { "density", required_argument, NULL, OPT_DENSITY },
  { "force", required_argument, NULL, OPT_FORCE },
  { "shells", required_argument, NULL, OPT_SHELLS },
  { "jobs", required_argument, NULL, OPT_JOBS },
  { "task", required_argument, NULL, OPT_TASK },
  { "preset", required_argument, NULL, OPT_PRESET },
  { "seed", required_argument, NULL, OPT_SEED },
  { "tau-build", required_argument, NULL, OPT_TAU_BUILD },
  { "tau-zero", required_argument, NULL, OPT_TAU_ZERO },
  { "tau-sim", required_argument, NULL, OPT_TAU_SIM },
  { "window", required_argument, NULL, OPT_WINDOW },
  { "drag-zero", required_argument, NULL, OPT_DRAG_ZERO },
  { "drag", required_argument, NULL, OPT_DRAG },
  { "kT-zero", required_argument, NULL, OPT_KT_ZERO },
  { "zero-t-stage", required_argument, NULL, OPT_ZERO_STAGE },
  { "textbook-time", no_argument, NULL, OPT_TEXTBOOK },
  { "textbook-dt", required_argument, NULL, OPT_TEXTBOOK_DT },
  { "textbook-drift", required_argument, NULL, OPT_TEXTBOOK_DRIFT },
  { "transient-kT", required_argument, NULL, OPT_TRANSIENT_KT },
  { "transient-time", required_argument, NULL, OPT_TRANSIENT_TIME },
  { "path", required_argument, NULL, OPT_PATH },
  { "dt", required_argument, NULL, OPT_DT },
  { "sample-every", required_argument, NULL, OPT_SAMPLE_EVERY },
  { "rng", required_argument, NULL, OPT_RNG },
  { "skin", required_argument, NULL, OPT_SKIN },
  { "z", required_argument, NULL, OPT_Z },
  { "zmax", required_argument, NULL, OPT_ZMAX },
  { "kexc", required_argument, NULL, OPT_KEXC },
  { "workdir", required_argument, NULL, OPT_WORKDIR },
  { "shells-output", required_argument, NULL, OPT_SHELLS_OUTPUT },
  { "checkpoint-every", required_argument, NULL, OPT_CHECKPOINT_EVERY },
  { "quiet", no_argument, NULL, OPT_QUIET },
  { "progress", no_argument, NULL, OPT_PROGRESS },
  { "resume", no_argument, NULL, OPT_RESUME },
  { "output", required_argument, NULL, 'o' },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static struct option long_options[sizeof sweep_options / sizeof sweep_options[0]
                                  + CLI_NUCLEUS_OPTIONS];

static void print_help(void)
{
  printf(
      "usage: shellbd sweep --beads N --radius R --force LIST --kT T -o curve.csv [options]\n"
      "\n"
      "The paper's protocol (Methods) for every parameter point, tension and shell:\n"
      "build (tau-build) -> zero-temperature stage (tau-zero, or the SUNDIALS steady\n"
      "state) -> [transient] -> finite-temperature stage (tau-sim) -> measured window.\n"
      "Writes one row per point and tension (ensemble mean and SE over shells) and a\n"
      "per-shell table.  LIST: comma list (0,10,20) or range start:step:end (0:5:60).\n"
      "\n"
      "parameter points (Cartesian product):\n"
      "  --beads LIST        N (default 250)\n"
      "  --radius LIST       R, a (default sqrt(N/20))\n"
      "  --density S         choose N = round(S R^2) for each R (Fig. 1: S = 20)\n"
      "  --kbond LIST        k_bond, f0/a (default 100)\n"
      "  --kT LIST           kT, f0 a (default 1e-3)\n"
      "  --force LIST        tensions, f0 (F = 0 is added when missing)\n"
      "  --shells M          independent shells per point (default 11)\n"
      "protocol:\n"
      "  --preset P          paper | authors-code (default paper; docs/model.md)\n"
      "  --tau-build T       construction relaxation (default 100)\n"
      "  --tau-zero T        zero-temperature stage (default 1000)\n"
      "  --zero-t-stage S    euler | solver (default euler)\n"
      "  --drag-zero Z       drag of the zero stage (default: preset)\n"
      "  --kT-zero T         temperature of the zero stage (default: preset)\n"
      "  --transient-kT T, --transient-time t   a stage at another kT before tau-sim\n"
      "  --tau-sim T         finite-temperature stage (default 7500)\n"
      "  --window W          measured window after tau-sim (default 2500)\n"
      "  --drag Z            drag of the finite-T stages (default: preset)\n"
      "  --textbook-time     integrate every Euler stage of drag zeta != 1 (the\n"
      "                      authors-code finite-T stages, zeta = 1/kT) at drag 1\n"
      "                      for duration/zeta: the same process (Euler-Maruyama\n"
      "                      sees dt/zeta only) at a coarser step; docs/protocol.md\n"
      "  --textbook-dt DT    its largest step (default 5e-4)\n"
      "  --textbook-drift D  and |F| dt <= D, a (default 0.05)\n"
      "  --path P            independent | up | up-down (default independent: every\n"
      "                      tension from the built shell; up/up-down continue from\n"
      "                      the previous tension's state: hysteresis)\n"
      "  --dt DT (5e-4)  --sample-every t (1)  --rng NAME (philox4x64-10, or a GSL\n"
      "  generator: mt19937, taus2, ...; a GSL one also builds the shells)\n"
      "  --skin S|auto (auto: 30 rms displacements per step, within [0.3, 1] a)\n"
      "  --z Z (6)  --zmax Z (8)  --kexc K (100)  --seed S (master seed, 1)\n"
      "running:\n"
      "  --jobs J            J processes on this machine (default 1)\n"
      "  --task I/M          run slice I of M (0 <= I < M); default from\n"
      "                      SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT when set\n"
      "  --workdir DIR       task files (default: <output>.work)\n"
      "  --resume            continue a stopped or partial study in DIR\n"
      "  --checkpoint-every S  wall seconds between checkpoints (default 300)\n"
      "  --progress, --quiet progress on stderr (default: when it is a terminal)\n"
      "  -o, --output FILE   the curve (required); --shells-output FILE the per-shell\n"
      "                      table (default: FILE with -shells.csv)\n"
      "\n"
      "\n"
      "With --nucleus every shell is built as `shellbd build --nucleus` builds it\n"
      "(seeds as for the empty shells: a filled and an empty study of one --seed\n"
      "are paired shell by shell); --beads, --radius and --z then default to the\n"
      "nucleus's and the tables carry '# interior' and an 'interior' column.\n");
  cli_nucleus_help();
  printf("\nExit status: 0 done, 1 failure, 2 bad input, 3 stopped (resumable).\n");
}

/* "a,b,c" or "start:step:end" (end included when within 1e-9 of a step). */
static int parse_list(const char *opt, const char *text, double *values,
                      size_t *n)
{
  char copy[1024];
  if (strlen(text) >= sizeof copy)
    return cli_usage_error(cmd, "%s: list too long", opt);
  strcpy(copy, text);
  *n = 0;
  if (strchr(copy, ':') != NULL) {
    char *a = copy, *b = strchr(a, ':');
    *b++ = '\0';
    char *c = strchr(b, ':');
    if (c == NULL)
      return cli_usage_error(cmd, "%s: expected start:step:end, got '%s'", opt, text);
    *c++ = '\0';
    double start, step, end;
    if (shellbd_parse_double(a, &start) || shellbd_parse_double(b, &step)
        || shellbd_parse_double(c, &end) || !(step > 0) || end < start)
      return cli_usage_error(cmd, "%s: expected start:step:end with step > 0 and end >= start, got '%s'",
                             opt, text);
    double count = floor((end - start) / step + 1e-9) + 1;
    if (count > SHELLBD_SWEEP_MAX_VALUES)
      return cli_usage_error(cmd, "%s: at most %d values, '%s' has %.0f", opt,
                             SHELLBD_SWEEP_MAX_VALUES, text, count);
    for (size_t k = 0; k < (size_t) count; k++)
      values[(*n)++] = start + (double) k * step;
    return CLI_EXIT_OK;
  }
  for (char *tok = strtok(copy, ","); tok != NULL; tok = strtok(NULL, ",")) {
    if (*n == SHELLBD_SWEEP_MAX_VALUES)
      return cli_usage_error(cmd, "%s: at most %d values", opt, SHELLBD_SWEEP_MAX_VALUES);
    if (shellbd_parse_double(tok, &values[*n]) != SHELLBD_OK)
      return cli_usage_error(cmd, "%s: expected a number, got '%s'", opt, tok);
    (*n)++;
  }
  if (*n == 0)
    return cli_usage_error(cmd, "%s: empty list", opt);
  return CLI_EXIT_OK;
}

static int parse_slice(const char *opt, const char *text, size_t *index,
                       size_t *count)
{
  const char *slash = strchr(text, '/');
  char left[64];
  if (slash == NULL || (size_t) (slash - text) >= sizeof left)
    return cli_usage_error(cmd, "%s: expected I/M, got '%s'", opt, text);
  memcpy(left, text, (size_t) (slash - text));
  left[slash - text] = '\0';
  if (shellbd_parse_size(left, index) || shellbd_parse_size(slash + 1, count)
      || *count < 1 || *index >= *count)
    return cli_usage_error(cmd, "%s: expected I/M with 0 <= I < M, got '%s'", opt, text);
  return CLI_EXIT_OK;
}

/* The options whose defaults depend on others, settled after the parse:
 * which of them were given. */
typedef struct {
  cli_sweep_options *o;
  int radius_given, have_force, beads_given, z_given;
} sweep_parse;

static int sweep_option(int c, const char *arg, void *context)
{
  sweep_parse *p = context;
  cli_sweep_options *o = p->o;
  shellbd_sweep_plan *plan = &o->plan;
  double list[SHELLBD_SWEEP_MAX_VALUES];
  size_t n;
  int st = CLI_EXIT_OK;
  switch (c) {
  case 'o': o->output = arg; break;
  case OPT_BEADS:
    st = parse_list("--beads", arg, list, &n);
    for (size_t k = 0; st == CLI_EXIT_OK && k < n; k++) {
      /* any whole number a size_t and the plan file hold (2^53): the
       * memory check before any work names what is too large */
      if (!(list[k] >= 1) || list[k] != floor(list[k]))
        return cli_usage_error(cmd, "--beads: expected positive integers, got '%s'", arg);
      if (list[k] > 9007199254740992.0)
        return cli_runtime_error(cmd, "--beads %.0f: too many beads to count "
                                 "(more than 2^53)", list[k]);
      plan->beads[k] = (size_t) list[k];
    }
    plan->n_beads = n;
    p->beads_given = 1;
    break;
  case OPT_RADIUS: st = parse_list("--radius", arg, plan->radius, &plan->n_radius); p->radius_given = 1; break;
  case OPT_KBOND: st = parse_list("--kbond", arg, plan->kbond, &plan->n_kbond); break;
  case OPT_KT: st = parse_list("--kT", arg, plan->kT, &plan->n_kT); break;
  case OPT_FORCE: st = parse_list("--force", arg, plan->forces, &plan->n_forces); p->have_force = 1; break;
  case OPT_DENSITY: st = cli_positive_double(cmd, "--density", arg, &plan->density); break;
  case OPT_SHELLS: st = cli_positive_size(cmd, "--shells", arg, &plan->shells); break;
  case OPT_JOBS: st = cli_positive_size(cmd, "--jobs", arg, &o->jobs); break;
  case OPT_TASK: st = parse_slice("--task", arg, &o->slice, &o->slice_count); o->slice_given = 1; break;
  case OPT_PRESET: st = cli_preset(cmd, "--preset", arg, &plan->spec.preset); break;
  case OPT_SEED: {
    unsigned long seed;
    st = cli_positive_ulong(cmd, "--seed", arg, &seed);
    plan->master_seed = seed;
    break;
  }
  case OPT_TAU_BUILD: st = cli_positive_double(cmd, "--tau-build", arg, &plan->build.tau_build); break;
  case OPT_TAU_ZERO: st = cli_nonnegative_double(cmd, "--tau-zero", arg, &plan->spec.tau_zero); break;
  case OPT_TAU_SIM: st = cli_nonnegative_double(cmd, "--tau-sim", arg, &plan->spec.tau_sim); break;
  case OPT_WINDOW: st = cli_positive_double(cmd, "--window", arg, &plan->spec.window); break;
  case OPT_DRAG_ZERO: st = cli_positive_double(cmd, "--drag-zero", arg, &plan->spec.drag_zero); break;
  case OPT_DRAG: st = cli_positive_double(cmd, "--drag", arg, &plan->spec.drag); break;
  case OPT_KT_ZERO: st = cli_nonnegative_double(cmd, "--kT-zero", arg, &plan->spec.kT_zero); break;
  case OPT_ZERO_STAGE:
    if (strcmp(arg, "euler") == 0)
      plan->spec.zero_solver = 0;
    else if (strcmp(arg, "solver") == 0)
      plan->spec.zero_solver = 1;
    else
      return cli_usage_error(cmd, "--zero-t-stage: expected 'euler' or 'solver', got '%s'", arg);
    break;
  case OPT_TRANSIENT_KT: st = cli_positive_double(cmd, "--transient-kT", arg, &plan->spec.kT_transient); break;
  case OPT_TRANSIENT_TIME: st = cli_positive_double(cmd, "--transient-time", arg, &plan->spec.tau_transient); break;
  case OPT_PATH:
    if (strcmp(arg, "independent") == 0)
      plan->path = SHELLBD_PATH_INDEPENDENT;
    else if (strcmp(arg, "up") == 0)
      plan->path = SHELLBD_PATH_UP;
    else if (strcmp(arg, "up-down") == 0)
      plan->path = SHELLBD_PATH_UP_DOWN;
    else
      return cli_usage_error(cmd, "--path: expected independent, up or up-down, got '%s'", arg);
    break;
  case OPT_DT: st = cli_positive_double(cmd, "--dt", arg, &plan->dt); plan->build.dt = plan->dt; break;
  case OPT_SAMPLE_EVERY: st = cli_positive_double(cmd, "--sample-every", arg, &plan->sample_every); break;
  case OPT_RNG:
    st = cli_noise_name(cmd, "--rng", arg);
    if (st == CLI_EXIT_OK && strlen(arg) >= sizeof plan->rng)
      return cli_usage_error(cmd, "--rng: name too long");
    if (st == CLI_EXIT_OK)
      strcpy(plan->rng, arg);
    /* a GSL generator also builds the shells; under counter-based noise
     * they are built with GSL's default (SHELLBD_RNG_DEFAULT) */
    if (!shellbd_noise_name_counter_based(arg))
      plan->build.rng = arg;
    break;
  case OPT_SKIN: st = cli_skin(cmd, "--skin", arg, &plan->skin); break;
  case OPT_TEXTBOOK: plan->spec.textbook_time = 1; break;
  case OPT_TEXTBOOK_DT: st = cli_positive_double(cmd, "--textbook-dt", arg, &plan->textbook_dt); break;
  case OPT_TEXTBOOK_DRIFT: st = cli_positive_double(cmd, "--textbook-drift", arg, &plan->textbook_drift); break;
  case OPT_Z: st = cli_positive_int(cmd, "--z", arg, &plan->build.z); p->z_given = 1; break;
  case OPT_ZMAX: st = cli_positive_int(cmd, "--zmax", arg, &plan->build.z_max); break;
  case OPT_KEXC: st = cli_positive_double(cmd, "--kexc", arg, &plan->build.k_exc); break;
  case OPT_WORKDIR: o->workdir = arg; break;
  case OPT_SHELLS_OUTPUT: o->shells_output = arg; break;
  case OPT_CHECKPOINT_EVERY: st = cli_positive_double(cmd, "--checkpoint-every", arg, &o->checkpoint_seconds); break;
  case OPT_QUIET: o->progress = 0; break;
  case OPT_PROGRESS: o->progress = 1; break;
  case OPT_RESUME: o->resume = 1; break;
  case CLI_OPT_NUCLEUS: break; /* seen by the prescan */
  default:
    if (cli_is_nucleus_option(c)) {
      st = cli_nucleus_option(cmd, c, arg, plan->nucleus, &plan->polymer);
      break;
    }
    return CLI_EXIT_USAGE;
  }
  return st;
}

int cli_sweep_parse(int argc, char **argv, cli_sweep_options *o)
{
  memset(o, 0, sizeof *o);
  shellbd_sweep_plan *plan = &o->plan;
  shellbd_sweep_plan_default(plan);
  o->jobs = 1;
  o->slice_count = 1;
  o->checkpoint_seconds = 300;
  o->progress = isatty(STDERR_FILENO);
  int st;
  if (cli_options_with_nucleus(sweep_options, long_options,
                               sizeof long_options / sizeof long_options[0])
      != 0)
    return cli_runtime_error(cmd, "internal: option table too small");
  /* first pass: --nucleus and --preset choose the polymer's defaults, which
   * the options given override in any order */
  st = cli_nucleus_prescan(cmd, argc, argv, long_options, OPT_PRESET,
                           &plan->nucleus, &plan->spec.preset);
  if (st != CLI_EXIT_OK)
    return st;
  shellbd_nucleus_params_default(&plan->polymer, plan->spec.preset);
  sweep_parse p = { .o = o };
  st = cli_parse_options(cmd, argc, argv, ":ho:", long_options, print_help,
                         sweep_option, &p);
  if (st == CLI_EXIT_HELP) {
    o->help = 1;
    return CLI_EXIT_OK;
  }
  if (st != CLI_EXIT_OK)
    return st;
  if ((st = cli_no_extra_arguments(cmd, argc, argv, optind, 0)) != CLI_EXIT_OK)
    return st;
  if (o->output == NULL)
    return cli_missing(cmd, "-o");
  if (!p.have_force)
    return cli_missing(cmd, "--force");
  if ((plan->spec.tau_transient > 0) != (plan->spec.kT_transient > 0))
    return cli_usage_error(cmd, "--transient-kT and --transient-time go together");
  if (plan->nucleus) {
    /* the nucleus's shell (Methods: N = 1000, R = 7.1 a, z = 4; the preset's
     * R) where the options do not say otherwise */
    const shellbd_build_params *shell = &plan->polymer.shell;
    if (!p.beads_given && plan->density <= 0)
      plan->beads[0] = shell->beads;
    if (!p.radius_given && plan->density <= 0) {
      plan->radius[0] = shell->radius;
      p.radius_given = 1;
    }
    if (!p.z_given)
      plan->build.z = shell->z;
  }
  if (!p.radius_given && plan->density <= 0) {
    for (size_t k = 0; k < plan->n_beads; k++)
      if (k > 0 && plan->beads[k] != plan->beads[0])
        return cli_usage_error(cmd, "--radius: required when --beads has several values");
    plan->radius[0] = sqrt((double) plan->beads[0] / 20.0);
  }
  if (!o->slice_given) {
    const char *id = getenv("SLURM_ARRAY_TASK_ID");
    const char *count = getenv("SLURM_ARRAY_TASK_COUNT");
    const char *minimum = getenv("SLURM_ARRAY_TASK_MIN");
    size_t i, m, lo = 0;
    if (id != NULL && count != NULL) {
      if (shellbd_parse_size(id, &i) || shellbd_parse_size(count, &m) || m < 1
          || (minimum != NULL && shellbd_parse_size(minimum, &lo)) || i < lo
          || i - lo >= m)
        return cli_usage_error(cmd, "SLURM_ARRAY_TASK_ID/COUNT/MIN: inconsistent values '%s', '%s'",
                               id, count);
      o->slice = i - lo;
      o->slice_count = m;
    }
  }
  shellbd_error err;
  if (shellbd_sweep_plan_finish(plan, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s", err.message);
  return CLI_EXIT_OK;
}

/* ---- running -------------------------------------------------------------- */

typedef struct {
  double started, last_report;
  size_t tasks_done, tasks_total;
  int job;
} progress_state;

static double now_seconds(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

static void report_progress(void *context, size_t task, unsigned long long done,
                            unsigned long long total)
{
  progress_state *ps = context;
  double t = now_seconds();
  if (t - ps->last_report < 10 && done < total)
    return;
  ps->last_report = t;
  double fraction = total ? (double) done / (double) total : 1;
  double elapsed = t - ps->started;
  double overall = ((double) ps->tasks_done + fraction) / (double) ps->tasks_total;
  double remaining = overall > 0 ? elapsed * (1 - overall) / overall : 0;
  fprintf(stderr, "shellbd sweep: job %d: task %zu %3.0f%%, %zu/%zu tasks of this job done, "
                  "%.0f s elapsed, ~%.0f s left\n",
          ps->job, task, 100 * fraction, ps->tasks_done, ps->tasks_total, elapsed,
          remaining);
}

/* In a job of --jobs: the sweep's process id (0 in the sweep itself). */
static pid_t job_parent = 0;

/* Runs the tasks of slice (slice, count) with index % jobs == job. */
static int run_tasks(const cli_sweep_options *o, const char *workdir, int job,
                     size_t jobs, shellbd_error *err)
{
  size_t total = shellbd_sweep_tasks(&o->plan), mine = 0;
  for (size_t t = 0; t < total; t++)
    if (t % o->slice_count == o->slice && (t / o->slice_count) % jobs == (size_t) job)
      mine++;
  progress_state ps = { now_seconds(), 0, 0, mine ? mine : 1, job };
  shellbd_sweep_control control = {
    .stop = &stop_requested, .checkpoint_seconds = o->checkpoint_seconds,
    .progress = o->progress ? report_progress : NULL, .context = &ps
  };
  for (size_t t = 0; t < total; t++) {
    if (t % o->slice_count != o->slice || (t / o->slice_count) % jobs != (size_t) job)
      continue;
    int status = shellbd_sweep_run_task(&o->plan, workdir, t, &control, err);
    if (status != SHELLBD_OK)
      return status;
    ps.tasks_done++;
    if (job_parent != 0 && getppid() != job_parent)
      stop_requested = 1; /* the sweep is gone (where PR_SET_PDEATHSIG is not) */
    if (stop_requested)
      return shellbd_error_set(err, SHELLBD_ESTOPPED, "stopped between tasks");
  }
  return SHELLBD_OK;
}

static int ensure_directory(const char *path)
{
  if (mkdir(path, 0777) == 0 || errno == EEXIST) {
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode) && access(path, W_OK) == 0)
      return CLI_EXIT_OK;
  }
  return cli_usage_error(cmd, "--workdir: %s: cannot create or write a directory there", path);
}

static char *shells_name(const char *output)
{
  size_t n = strlen(output);
  char *name = malloc(n + 16);
  if (name == NULL)
    return NULL;
  strcpy(name, output);
  if (n > 4 && strcmp(name + n - 4, ".csv") == 0)
    name[n - 4] = '\0';
  strcat(name, "-shells.csv");
  return name;
}

int cli_sweep_merge_outputs(const cli_sweep_options *o, const char *const *workdirs,
                            size_t n_workdirs, const char *command)
{
  const char *name = o->name != NULL ? o->name : cmd;
  char *shells = o->shells_output ? NULL : shells_name(o->output);
  if (!o->shells_output && shells == NULL)
    return cli_runtime_error(name, "out of memory");
  shellbd_error err;
  int status = shellbd_sweep_merge(&o->plan, workdirs, n_workdirs, o->output,
                                   o->shells_output ? o->shells_output : shells,
                                   command, &err);
  if (status == SHELLBD_OK && !o->quiet_merge)
    printf("curve: %s\nper shell: %s\n", o->output,
           o->shells_output ? o->shells_output : shells);
  free(shells);
  if (status != SHELLBD_OK)
    return cli_library_error(name, status, &err);
  return CLI_EXIT_OK;
}

int cli_sweep_workdir(const cli_sweep_options *o, char *buffer, size_t size)
{
  if (o->workdir != NULL)
    snprintf(buffer, size, "%s", o->workdir);
  else
    snprintf(buffer, size, "%s.work", o->output);
  return ensure_directory(buffer);
}

/* 1 when both plans build the same shells' interior (empty, or a nucleus
 * of the same parameters). */
static int same_interior(const shellbd_sweep_plan *a, const shellbd_sweep_plan *b)
{
  char x[40], y[40];
  if (shellbd_sweep_interior(a, x, sizeof x) != SHELLBD_OK
      || shellbd_sweep_interior(b, y, sizeof y) != SHELLBD_OK)
    return 0;
  return strcmp(x, y) == 0;
}

/* Writes the plan into the work directory, or (with --resume, or a plan
 * already there) checks that it is the same study. */
int cli_sweep_prepare(const cli_sweep_options *o, const char *workdir,
                      const char *command)
{
  char path[4096], fresh[4096];
  snprintf(path, sizeof path, "%s/plan.txt", workdir);
  shellbd_error err;
  struct stat st;
  if (stat(path, &st) == 0) {
    shellbd_sweep_plan saved;
    if (shellbd_sweep_plan_load(path, &saved, &err) != SHELLBD_OK)
      return cli_usage_error(cmd, "%s", err.message);
    /* compare by what defines the tasks: the saved text of both plans */
    snprintf(fresh, sizeof fresh, "%s/plan.check.tmp", workdir);
    if (shellbd_sweep_plan_save(fresh, &o->plan, "", &err) != SHELLBD_OK)
      return cli_library_error(cmd, err.status, &err);
    shellbd_sweep_plan mine;
    int status = shellbd_sweep_plan_load(fresh, &mine, &err);
    remove(fresh);
    if (status != SHELLBD_OK)
      return cli_library_error(cmd, status, &err);
    if (memcmp(&mine.spec, &saved.spec, sizeof mine.spec) != 0
        || mine.n_forces != saved.n_forces || mine.shells != saved.shells
        || mine.master_seed != saved.master_seed || mine.path != saved.path
        || shellbd_sweep_tasks(&mine) != shellbd_sweep_tasks(&saved)
        || memcmp(mine.forces, saved.forces, mine.n_forces * sizeof mine.forces[0]) != 0
        || mine.dt != saved.dt || mine.sample_every != saved.sample_every
        || mine.textbook_dt != saved.textbook_dt
        || mine.textbook_drift != saved.textbook_drift
        || strcmp(mine.rng, saved.rng) != 0
        || strcmp(mine.integrator, saved.integrator) != 0
        || !same_interior(&mine, &saved))
      return cli_usage_error(cmd, "%s: holds a different study (plan.txt differs); "
                                  "use another --workdir", workdir);
    if (!o->resume)
      return cli_usage_error(cmd, "%s: holds this study already; add --resume to continue it",
                             workdir);
    return CLI_EXIT_OK;
  }
  if (shellbd_sweep_plan_save(path, &o->plan, command, &err) != SHELLBD_OK)
    return cli_library_error(cmd, err.status, &err);
  return CLI_EXIT_OK;
}

/* Before any task runs: every Euler stage's step against the stability
 * bound estimated for a built shell (stability.h: z_max bonds and z_max
 * contacts per bead), and the memory of the largest task times the jobs
 * plus the merge's table (resources.h).  A bad dt is the user's input
 * (exit 2); too little memory is the machine's (exit 1). */
static int sweep_feasible(const cli_sweep_options *o)
{
  const shellbd_sweep_plan *plan = &o->plan;
  const size_t stride = plan->shells * (plan->path == SHELLBD_PATH_INDEPENDENT
                                            ? plan->n_forces : 1);
  size_t largest = 0;
  double samples = 0;
  shellbd_error err = { 0 };
  for (size_t p = 0; p < shellbd_sweep_points(plan); p++) {
    shellbd_sweep_task task;
    shellbd_protocol_params pp;
    if (shellbd_sweep_task_describe(plan, p * stride, &task) != SHELLBD_OK)
      continue; /* shellbd_sweep_plan_finish has refused such a plan */
    if (shellbd_sweep_protocol(plan, &task, 0, &pp, &err) != SHELLBD_OK)
      return cli_library_error(cmd, err.status, &err);
    size_t beads = task.beads + (plan->nucleus ? plan->polymer.beads : 0);
    if (beads > largest)
      largest = beads;
    double measured = 0;
    for (size_t k = 0; k < pp.n_stages; k++) {
      const shellbd_stage_spec *st = &pp.stage[k];
      if (st->solver)
        continue;
      if (st->measure)
        measured += st->duration / st->time_scale; /* in the stage's own time */
      /* a textbook stage's step is at most --textbook-dt (protocol.h) */
      double dt = st->textbook ? plan->textbook_dt : plan->dt;
      const char *dt_name = st->textbook ? "--textbook-dt" : "--dt";
      shellbd_stability bound;
      shellbd_stability_estimate(plan->build.z_max, task.kbond,
                                 plan->build.k_exc, st->drag, &bound);
      char what[96];
      snprintf(what, sizeof what, "%s (stage %s, kbond %g)", dt_name, st->name,
               task.kbond);
      if (shellbd_stability_check(&bound, dt, st->drag, what, &err)
          != SHELLBD_OK)
        return cli_usage_error(cmd, "%s", err.message);
      if (plan->nucleus) {
        /* a polymer bead: two chain bonds, one cross-link and one tether of
         * the stiffest link class, and contacts of k_exc,p with as many */
        const shellbd_polymer_params *np = &plan->polymer;
        double k = fmax(np->chain.stiffness,
                        fmax(np->crosslink.stiffness, np->tether.stiffness));
        shellbd_stability_estimate(4, k, fmax(np->k_exc, plan->build.k_exc),
                                   st->drag, &bound);
        snprintf(what, sizeof what, "%s (stage %s, polymer links %g)",
                 dt_name, st->name, k);
        if (shellbd_stability_check(&bound, dt, st->drag, what, &err)
            != SHELLBD_OK)
          return cli_usage_error(cmd, "%s", err.message);
      }
    }
    if (measured / plan->sample_every + 1 > samples)
      samples = measured / plan->sample_every + 1;
  }
  /* a process builds and runs one shell at a time and holds its samples
   * twice (the series, and a checkpoint's copy while resuming); the merge
   * holds about 256 bytes per shell and tension (two doubles per
   * observable and a few counters) */
  const double n = (double) largest, z_max = plan->build.z_max;
  double per_job = shellbd_resources_build_bytes(n, z_max)
                   + shellbd_resources_run_bytes(n, n * (z_max / 2 + 1))
                   + 2.0 * SHELLBD_OBS_COUNT * sizeof(double) * samples;
  double merge = 256.0 * (double) plan->shells * 2.0 * (double) plan->n_forces;
  char what[128];
  snprintf(what, sizeof what, "--beads %zu, %zu job%s, %.3g samples a task",
           largest, o->jobs, o->jobs == 1 ? "" : "s", samples);
  if (shellbd_resources_check(per_job * (double) o->jobs + merge, what, &err)
      != SHELLBD_OK)
    return cli_runtime_error(cmd, "%s", err.message);
  return CLI_EXIT_OK;
}

/* What the study can mean, before any work: every Euler stage's
 * thermal step (a kT that every step would blow up with is refused,
 * naming kT), and the samples of the window, counted as the protocol
 * takes them (protocol.c: every sample_steps steps of a measured Euler
 * stage), so that a window too short for an average is refused before
 * shell 0 is built and before the work directory exists. */
static int sweep_sensible(const cli_sweep_options *o)
{
  const shellbd_sweep_plan *plan = &o->plan;
  const size_t stride = plan->shells * (plan->path == SHELLBD_PATH_INDEPENDENT
                                            ? plan->n_forces : 1);
  shellbd_error err = { 0 };
  for (size_t p = 0; p < shellbd_sweep_points(plan); p++) {
    shellbd_sweep_task task;
    shellbd_protocol_params pp;
    if (shellbd_sweep_task_describe(plan, p * stride, &task) != SHELLBD_OK)
      continue; /* shellbd_sweep_plan_finish has refused such a plan */
    if (shellbd_sweep_protocol(plan, &task, 0, &pp, &err) != SHELLBD_OK)
      return cli_library_error(cmd, err.status, &err);
    unsigned long long sample_count = 0;
    for (size_t k = 0; k < pp.n_stages; k++) {
      const shellbd_stage_spec *st = &pp.stage[k];
      if (st->solver)
        continue;
      if (st->measure) {
        /* the protocol's own steps: a textbook stage's duration and
         * sampling interval are in t' (protocol.h) */
        double dt;
        unsigned long long sample_steps;
        shellbd_protocol_stage_steps(&pp, k, plan->forces[0], &dt,
                                     &sample_steps);
        sample_count += (unsigned long long) llround(st->duration / dt) / sample_steps;
      }
      char what[64];
      snprintf(what, sizeof what, "--kT (stage %s)", st->name);
      int rc = cli_thermal_step_check(cmd, what, st->kT, plan->dt, st->drag);
      if (rc != CLI_EXIT_OK)
        return rc;
    }
    if (sample_count < 2)
      return cli_usage_error(cmd, "--window: %g tau gives %llu sample%s at --sample-every %g; "
                                  "the averages need at least 2 (a window of at least "
                                  "2 x --sample-every)", plan->spec.window, sample_count,
                             sample_count == 1 ? "" : "s", plan->sample_every);
  }
  return CLI_EXIT_OK;
}

int shellbd_cli_sweep(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  cli_sweep_options o;
  int st = cli_sweep_parse(argc, argv, &o);
  if (st != CLI_EXIT_OK || o.help) {
    free(command);
    return st;
  }
  if ((st = sweep_feasible(&o)) != CLI_EXIT_OK
      || (st = sweep_sensible(&o)) != CLI_EXIT_OK
      || (st = cli_check_output(cmd, "-o", o.output)) != CLI_EXIT_OK) {
    free(command);
    return st;
  }
  char workdir[4096];
  if ((st = cli_sweep_workdir(&o, workdir, sizeof workdir)) != CLI_EXIT_OK
      || (st = cli_sweep_prepare(&o, workdir, command)) != CLI_EXIT_OK) {
    free(command);
    return st;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0) {
    free(command);
    return cli_runtime_error(cmd, "cannot install signal handlers");
  }
  size_t total = shellbd_sweep_tasks(&o.plan);
  if (o.progress)
    fprintf(stderr, "shellbd sweep: %zu tasks (%zu points x %zu shells x %zu tensions), "
                    "slice %zu/%zu, %zu job(s), work directory %s\n",
            total, shellbd_sweep_points(&o.plan), o.plan.shells, o.plan.n_forces,
            o.slice, o.slice_count, o.jobs, workdir);
  shellbd_error err;
  int status = SHELLBD_OK;
  if (o.jobs == 1) {
    status = run_tasks(&o, workdir, 0, 1, &err);
  } else {
    pid_t *children = calloc(o.jobs, sizeof *children);
    if (children == NULL) {
      free(command);
      return cli_runtime_error(cmd, "out of memory");
    }
    fflush(NULL);
    size_t started = 0;
    const pid_t parent = getpid();
    for (size_t j = 0; j < o.jobs; j++) {
      pid_t pid = fork();
      if (pid < 0) {
        status = shellbd_error_set(&err, SHELLBD_EIO, "fork: %s", strerror(errno));
        break;
      }
      if (pid == 0) {
        /* A job dies with the sweep: if the parent is killed (even by
         * SIGKILL, which it cannot pass on) the kernel sends the job
         * SIGTERM, which checkpoints its task as a stop does (on_signal),
         * so that --resume continues the study.  A parent already gone
         * before the request was made is seen by getppid. */
#ifdef __linux__
        if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) {
          fprintf(stderr, "shellbd sweep: job %zu: prctl(PR_SET_PDEATHSIG): %s\n", j,
                  strerror(errno));
          _exit(1);
        }
#endif
        if (getppid() != parent)
          _exit(3);
        job_parent = parent;
        shellbd_error child_err;
        int s = run_tasks(&o, workdir, (int) j, o.jobs, &child_err);
        if (s != SHELLBD_OK && s != SHELLBD_ESTOPPED)
          fprintf(stderr, "shellbd sweep: job %zu: %s\n", j, child_err.message);
        fflush(NULL);
        _exit(s == SHELLBD_OK ? 0 : s == SHELLBD_ESTOPPED ? 3 : 1);
      }
      children[started++] = pid;
    }
    int any_failed = 0, any_stopped = 0;
    for (size_t j = 0; j < started; j++) {
      int wstatus;
      while (waitpid(children[j], &wstatus, 0) < 0) {
        if (errno != EINTR) {
          any_failed = 1;
          break;
        }
        /* a signal reached the parent: pass it on to the jobs */
        for (size_t q = 0; q < started; q++)
          kill(children[q], SIGTERM);
      }
      if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 3)
        any_stopped = 1;
      else if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0)
        any_failed = 1;
    }
    free(children);
    if (status == SHELLBD_OK && any_failed)
      status = shellbd_error_set(&err, SHELLBD_ESOLVER, "a job failed (its message is above)");
    else if (status == SHELLBD_OK && any_stopped)
      status = shellbd_error_set(&err, SHELLBD_ESTOPPED, "stopped");
  }
  if (status == SHELLBD_ESTOPPED) {
    fprintf(stderr, "shellbd sweep: stopped; checkpoints are in %s: rerun the same command "
                    "with --resume to continue\n", workdir);
    free(command);
    return 3;
  }
  if (status != SHELLBD_OK) {
    free(command);
    return cli_library_error(cmd, status, &err);
  }
  size_t finished = 0;
  for (size_t t = 0; t < total; t++)
    finished += shellbd_sweep_task_finished(&o.plan, workdir, t);
  if (finished < total) {
    printf("slice %zu/%zu done: %zu of %zu tasks finished in %s; when all slices are done "
           "run: shellbd merge %s -o %s\n",
           o.slice, o.slice_count, finished, total, workdir, workdir, o.output);
    free(command);
    return CLI_EXIT_OK;
  }
  const char *dirs[1] = { workdir };
  st = cli_sweep_merge_outputs(&o, dirs, 1, command);
  free(command);
  return st;
}

static void print_merge_help(void)
{
  printf("usage: shellbd merge WORKDIR... -o curve.csv [--shells-output FILE]\n\n"
         "Combines the task results of a sweep run in slices (--task I/M, a Slurm\n"
         "array, MPI ranks) into the curve and the per-shell table.  Every work\n"
         "directory must hold the same plan.txt.\n");
}

static int merge_option(int c, const char *arg, void *context)
{
  cli_sweep_options *o = context;
  switch (c) {
  case 'o': o->output = arg; return CLI_EXIT_OK;
  case OPT_SHELLS_OUTPUT: o->shells_output = arg; return CLI_EXIT_OK;
  default: return CLI_EXIT_USAGE;
  }
}

/* `shellbd merge DIR... -o curve.csv [--shells-output F]` */
int shellbd_cli_merge(int argc, char **argv)
{
  static const char mcmd[] = "merge";
  static const struct option merge_options[] = {
    { "output", required_argument, NULL, 'o' },
    { "shells-output", required_argument, NULL, OPT_SHELLS_OUTPUT },
    { "help", no_argument, NULL, 'h' },
    { NULL, 0, NULL, 0 }
  };
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(mcmd, "out of memory");
  cli_sweep_options o;
  memset(&o, 0, sizeof o);
  o.name = mcmd;
  int st = cli_parse_options(mcmd, argc, argv, ":ho:", merge_options,
                             print_merge_help, merge_option, &o);
  if (st != CLI_EXIT_OK) {
    free(command);
    return st == CLI_EXIT_HELP ? CLI_EXIT_OK : st;
  }
  if (o.output == NULL) {
    free(command);
    return cli_missing(mcmd, "-o");
  }
  if (optind >= argc) {
    free(command);
    return cli_usage_error(mcmd, "expected at least one work directory");
  }
  shellbd_error err;
  char plan_path[4096];
  for (int k = optind; k < argc; k++) {
    shellbd_sweep_plan plan;
    snprintf(plan_path, sizeof plan_path, "%s/plan.txt", argv[k]);
    if (shellbd_sweep_plan_load(plan_path, &plan, &err) != SHELLBD_OK) {
      free(command);
      return cli_usage_error(mcmd, "%s", err.message);
    }
    if (k == optind)
      o.plan = plan;
    else if (shellbd_sweep_tasks(&plan) != shellbd_sweep_tasks(&o.plan)
             || plan.master_seed != o.plan.master_seed
             || !same_interior(&plan, &o.plan)) {
      free(command);
      return cli_usage_error(mcmd, "%s: a different study from %s (tasks, seed or "
                                   "interior)", argv[k], argv[optind]);
    }
  }
  st = cli_sweep_merge_outputs(&o, (const char *const *) argv + optind,
                               (size_t) (argc - optind), command);
  free(command);
  return st;
}
