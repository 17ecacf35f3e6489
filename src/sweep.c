/* sweep.c: a study as independent tasks with files in a work directory
 * (shellbd/sweep.h; layout in docs/protocol.md).
 *
 *   <workdir>/plan.txt                    the plan (written by the driver)
 *   <workdir>/shell-p<P>-s<S>.net         the built shell of point P, shell S
 *   <workdir>/result-t<T>-k<K>.csv        tension K of task T: one row
 *   <workdir>/checkpoint-t<T>.txt         the running tension of task T
 * Every file is written to a temporary and renamed into place. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "shellbd/bd.h"
#include "shellbd/meta.h"
#include "shellbd/noise.h"
#include "shellbd/output.h"
#include "shellbd/parse.h"
#include "shellbd/preset.h"
#include "shellbd/integrator.h"
#include "shellbd/rng.h"
#include "shellbd/stats.h"
#include "shellbd/sweep.h"
#include "shellbd/table.h"
#include "shellbd/version.h"

void shellbd_sweep_plan_default(shellbd_sweep_plan *plan)
{
  memset(plan, 0, sizeof *plan);
  plan->n_beads = plan->n_radius = plan->n_kbond = plan->n_kT = 1;
  plan->beads[0] = 250;
  plan->radius[0] = sqrt(250.0 / 20.0);
  plan->kbond[0] = 100;
  plan->kT[0] = 1e-3;
  plan->n_forces = 1;
  plan->forces[0] = 0;
  plan->shells = 11;
  plan->master_seed = 1;
  plan->path = SHELLBD_PATH_INDEPENDENT;
  shellbd_build_params_default(&plan->build);
  shellbd_protocol_spec_default(&plan->spec);
  plan->dt = 5e-4;
  plan->sample_every = 1.0;
  plan->skin = SHELLBD_SKIN_AUTO;
  plan->textbook_dt = 5e-4;
  plan->textbook_drift = 0.05;
  strcpy(plan->rng, SHELLBD_NOISE_DEFAULT);
  strcpy(plan->integrator, SHELLBD_INTEGRATOR_DEFAULT);
  plan->nucleus = 0;
  shellbd_nucleus_params_default(&plan->polymer, SHELLBD_PRESET_PAPER);
}

static int compare_doubles(const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;
  return (x > y) - (x < y);
}

int shellbd_sweep_plan_finish(shellbd_sweep_plan *plan, shellbd_error *err)
{
  if (plan->n_forces < 1 || plan->n_forces > SHELLBD_SWEEP_MAX_VALUES)
    return shellbd_error_set(err, SHELLBD_EINVAL, "force: 1..%d values",
                             SHELLBD_SWEEP_MAX_VALUES);
  for (size_t k = 0; k < plan->n_forces; k++)
    if (!(plan->forces[k] >= 0) || !isfinite(plan->forces[k]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "force: tensions must be finite and >= 0, got %g",
                               plan->forces[k]);
  qsort(plan->forces, plan->n_forces, sizeof plan->forces[0], compare_doubles);
  for (size_t k = 1; k < plan->n_forces; k++)
    if (plan->forces[k] == plan->forces[k - 1])
      return shellbd_error_set(err, SHELLBD_EINVAL, "force: %g given twice",
                               plan->forces[k]);
  if (plan->forces[0] != 0) {
    if (plan->n_forces == SHELLBD_SWEEP_MAX_VALUES)
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "force: too many values to add F = 0");
    memmove(plan->forces + 1, plan->forces, plan->n_forces * sizeof plan->forces[0]);
    plan->forces[0] = 0;
    plan->n_forces++;
  }
  if (plan->shells < 1)
    return shellbd_error_set(err, SHELLBD_EINVAL, "shells: must be >= 1");
  if (!(plan->textbook_dt > 0) || !isfinite(plan->textbook_dt)
      || !(plan->textbook_drift > 0) || !isfinite(plan->textbook_drift))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "textbook-dt, textbook-drift: must be > 0");
  if (plan->density > 0) {
    plan->n_beads = 1;
    plan->beads[0] = 0;
  } else if (plan->n_beads < 1) {
    return shellbd_error_set(err, SHELLBD_EINVAL, "beads: at least one value");
  }
  if (plan->n_radius < 1 || plan->n_kbond < 1 || plan->n_kT < 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "radius, kbond and kT need at least one value each");
  for (size_t k = 0; k < plan->n_radius; k++)
    if (!(plan->radius[k] > 0) || !isfinite(plan->radius[k]))
      return shellbd_error_set(err, SHELLBD_EINVAL, "radius: must be > 0");
  for (size_t k = 0; k < plan->n_kbond; k++)
    if (!(plan->kbond[k] > 0) || !isfinite(plan->kbond[k]))
      return shellbd_error_set(err, SHELLBD_EINVAL, "kbond: must be > 0");
  for (size_t k = 0; k < plan->n_kT; k++)
    if (!(plan->kT[k] >= 0) || !isfinite(plan->kT[k])
        || (plan->spec.preset == SHELLBD_PRESET_AUTHORS_CODE && !(plan->kT[k] > 0)))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "kT: must be > 0 (>= 0 for the paper preset)");
  /* check one full point: catches z > zmax, N too small, bad durations */
  for (size_t p = 0; p < shellbd_sweep_points(plan); p++) {
    shellbd_sweep_task task;
    int status = shellbd_sweep_task_describe(plan, p * plan->shells
                                                 * (plan->path == SHELLBD_PATH_INDEPENDENT
                                                        ? plan->n_forces : 1),
                                             &task);
    if (status != SHELLBD_OK)
      return shellbd_error_set(err, status, "plan: bad point %zu", p);
    shellbd_build_params b = plan->build;
    b.beads = task.beads;
    b.radius = task.radius;
    b.k_bond = task.kbond;
    status = shellbd_build_params_check(&b, err);
    if (status == SHELLBD_OK && plan->nucleus) {
      shellbd_polymer_params np = plan->polymer;
      np.shell = b;
      np.shell.mixing = shellbd_preset_mixing(plan->spec.preset);
      status = shellbd_nucleus_params_check(&np, err);
    }
    if (status != SHELLBD_OK)
      return status;
    shellbd_protocol_spec spec = plan->spec;
    spec.kT = task.kT;
    shellbd_protocol_params pp;
    status = shellbd_protocol_params_from_spec(&spec, &pp, err);
    if (status != SHELLBD_OK)
      return status;
  }
  return SHELLBD_OK;
}

size_t shellbd_sweep_points(const shellbd_sweep_plan *plan)
{
  size_t beads = plan->density > 0 ? 1 : plan->n_beads;
  return beads * plan->n_radius * plan->n_kbond * plan->n_kT;
}

size_t shellbd_sweep_task_length(const shellbd_sweep_plan *plan)
{
  switch (plan->path) {
  case SHELLBD_PATH_UP: return plan->n_forces;
  case SHELLBD_PATH_UP_DOWN: return 2 * plan->n_forces - 1;
  default: return 1;
  }
}

size_t shellbd_sweep_tasks(const shellbd_sweep_plan *plan)
{
  size_t chains = plan->path == SHELLBD_PATH_INDEPENDENT ? plan->n_forces : 1;
  return shellbd_sweep_points(plan) * plan->shells * chains;
}

int shellbd_sweep_interior(const shellbd_sweep_plan *plan, char *buffer,
                           size_t size)
{
  if (!plan->nucleus) {
    snprintf(buffer, size, "empty");
    return SHELLBD_OK;
  }
  shellbd_meta *m = shellbd_meta_alloc();
  if (m == NULL || shellbd_nucleus_params_record(m, &plan->polymer) != SHELLBD_OK) {
    shellbd_meta_free(m);
    return SHELLBD_ENOMEM;
  }
  /* the digest of "key=value;" over the keys in their recorded order */
  size_t length = 1;
  for (size_t k = 0; k < shellbd_meta_count(m); k++)
    length += strlen(shellbd_meta_key(m, k)) + strlen(shellbd_meta_value(m, k)) + 2;
  char *text = malloc(length);
  if (text == NULL) {
    shellbd_meta_free(m);
    return SHELLBD_ENOMEM;
  }
  size_t used = 0;
  for (size_t k = 0; k < shellbd_meta_count(m); k++)
    used += (size_t) snprintf(text + used, length - used, "%s=%s;",
                              shellbd_meta_key(m, k), shellbd_meta_value(m, k));
  snprintf(buffer, size, "nucleus-%016llx",
           (unsigned long long) shellbd_seed_derive(0, text));
  free(text);
  shellbd_meta_free(m);
  return SHELLBD_OK;
}

int shellbd_sweep_task_describe(const shellbd_sweep_plan *plan, size_t index,
                                shellbd_sweep_task *task)
{
  if (index >= shellbd_sweep_tasks(plan))
    return SHELLBD_EINVAL;
  size_t chains = plan->path == SHELLBD_PATH_INDEPENDENT ? plan->n_forces : 1;
  size_t rest = index;
  task->index = index;
  task->first_force = rest % chains;
  rest /= chains;
  task->shell = rest % plan->shells;
  rest /= plan->shells;
  task->point = rest;
  /* point = ((beads * n_radius + radius) * n_kbond + kbond) * n_kT + kT */
  size_t ikT = rest % plan->n_kT;
  rest /= plan->n_kT;
  size_t ik = rest % plan->n_kbond;
  rest /= plan->n_kbond;
  size_t ir = rest % plan->n_radius;
  rest /= plan->n_radius;
  size_t ib = rest;
  task->radius = plan->radius[ir];
  task->kbond = plan->kbond[ik];
  task->kT = plan->kT[ikT];
  task->beads = plan->density > 0
                    ? (size_t) llround(plan->density * task->radius * task->radius)
                    : plan->beads[ib];
  snprintf(task->point_key, sizeof task->point_key,
           "N=%zu/R=%.17g/kbond=%.17g/kT=%.17g/preset=%s", task->beads,
           task->radius, task->kbond, task->kT,
           shellbd_preset_name(plan->spec.preset));
  return shellbd_sweep_interior(plan, task->interior, sizeof task->interior);
}

/* The tension of step k of a task's chain and its direction. */
static double chain_force(const shellbd_sweep_plan *plan,
                          const shellbd_sweep_task *task, size_t k, int *down)
{
  *down = 0;
  if (plan->path == SHELLBD_PATH_INDEPENDENT)
    return plan->forces[task->first_force];
  if (k < plan->n_forces)
    return plan->forces[k];
  *down = 1;
  return plan->forces[2 * plan->n_forces - 2 - k];
}

static void path_name(char *buffer, size_t size, const char *workdir,
                      const char *fmt, size_t a, size_t b)
{
  char leaf[96];
  snprintf(leaf, sizeof leaf, fmt, a, b);
  snprintf(buffer, size, "%s/%s", workdir, leaf);
}

static int file_exists(const char *path)
{
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

int shellbd_sweep_task_finished(const shellbd_sweep_plan *plan,
                                const char *workdir, size_t index)
{
  char path[4096];
  for (size_t k = 0; k < shellbd_sweep_task_length(plan); k++) {
    path_name(path, sizeof path, workdir, "result-t%zu-k%zu.csv", index, k);
    if (!file_exists(path))
      return 0;
  }
  return 1;
}

/* The shell of (point, shell): read from the work directory or built and
 * saved there.  Two processes building it at once write the same bytes. */
static int obtain_shell(const shellbd_sweep_plan *plan,
                        const shellbd_sweep_task *task, const char *workdir,
                        shellbd_network **out, shellbd_error *err)
{
  char path[4096];
  path_name(path, sizeof path, workdir, "shell-p%zu-s%zu.net", task->point,
            task->shell);
  if (file_exists(path)) {
    int status = shellbd_network_read(path, out, err);
    if (status != SHELLBD_OK)
      return status;
    const char *interior = shellbd_meta_get((*out)->meta, "sweep.interior");
    if (strcmp(interior ? interior : "empty", task->interior) != 0) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s: holds a shell with interior %s, the plan "
                                 "asks for %s", path,
                                 interior ? interior : "empty", task->interior);
      shellbd_network_free(*out);
      *out = NULL;
    }
    return status;
  }
  shellbd_build_params b = plan->build;
  b.beads = task->beads;
  b.radius = task->radius;
  b.k_bond = task->kbond;
  b.mixing = shellbd_preset_mixing(plan->spec.preset);
  /* the empty shell is built as the preset builds it at the kT the run
   * starts at (authors-code: the code's mobility D = kT, its box
   * re-centring, post-bond steps and poles; preset.h) */
  shellbd_protocol_spec start = plan->spec;
  start.kT = task->kT;
  double build_kT = shellbd_protocol_spec_initial_kT(&start);
  if (!plan->nucleus)
    shellbd_preset_build(plan->spec.preset, build_kT, &b);
  char key[300];
  snprintf(key, sizeof key, "build/%s/shell=%zu", task->point_key, task->shell);
  b.seed = shellbd_seed_for_gsl(shellbd_seed_derive(plan->master_seed, key));
  shellbd_network *net;
  int status;
  if (plan->nucleus) {
    /* the same seed as the empty shell of this point and shell: paired */
    shellbd_polymer_params np = plan->polymer;
    np.shell = b;
    status = shellbd_build_nucleus(&np, &net, err);
  } else {
    status = shellbd_build_shell(&b, &net, err);
  }
  if (status != SHELLBD_OK)
    return status;
  status = shellbd_meta_set(net->meta, "preset", shellbd_preset_name(plan->spec.preset));
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(net->meta, "sweep.seed_key", key);
  if (status == SHELLBD_OK && plan->nucleus)
    status = shellbd_meta_set(net->meta, "sweep.interior", task->interior);
  if (status == SHELLBD_OK && !plan->nucleus
      && plan->spec.preset == SHELLBD_PRESET_AUTHORS_CODE)
    status = shellbd_meta_set_double(net->meta, "build.kT", build_kT);
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    return shellbd_error_set(err, status, "out of memory");
  }
  status = shellbd_network_save(path, net, err);
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    return status;
  }
  /* Read back what was saved, so that a fresh build and a cached one give
   * the same bits whichever process made the file. */
  shellbd_network_free(net);
  return shellbd_network_read(path, out, err);
}

int shellbd_sweep_protocol(const shellbd_sweep_plan *plan,
                           const shellbd_sweep_task *task, int continuing,
                           shellbd_protocol_params *pp, shellbd_error *err)
{
  shellbd_protocol_spec spec = plan->spec;
  spec.kT = task->kT;
  if (continuing) {
    /* a path continues from the previous tension's state: only the
     * finite-temperature stage and the window are repeated */
    spec.tau_zero = 0;
    spec.zero_solver = 0;
    spec.tau_transient = 0;
  }
  int status = shellbd_protocol_params_from_spec(&spec, pp, err);
  if (status != SHELLBD_OK)
    return status;
  pp->dt = plan->dt;
  pp->sample_every = plan->sample_every;
  pp->skin = plan->skin;
  pp->textbook_dt = plan->textbook_dt;
  pp->textbook_drift = plan->textbook_drift;
  snprintf(pp->rng, sizeof pp->rng, "%s", plan->rng);
  snprintf(pp->integrator, sizeof pp->integrator, "%s", plan->integrator);
  return SHELLBD_OK;
}

/* Textbook time in a header (only when on: the files of other runs keep
 * their bits): each textbook stage's step and its time scale. */
static void write_textbook(FILE *f, const shellbd_protocol *run)
{
  const shellbd_protocol_params *p = shellbd_protocol_params_of(run);
  int any = 0;
  for (size_t k = 0; k < p->n_stages; k++)
    any |= p->stage[k].textbook;
  if (!any)
    return;
  fprintf(f, "# textbook_time = 1\n# textbook_dt = %.17g\n# textbook_drift = %.17g\n",
          p->textbook_dt, p->textbook_drift);
  for (size_t k = 0; k < p->n_stages; k++)
    if (p->stage[k].textbook)
      fprintf(f, "# textbook.%s = drag 1, time_scale %.17g, duration %.17g, dt %.17g\n",
              p->stage[k].name, p->stage[k].time_scale, p->stage[k].duration,
              shellbd_protocol_stage_dt(run, k));
}

static const char *result_columns =
    "point,shell,step,force,direction,seed,samples,tau_int,reliable";

static int write_result(const char *path, const shellbd_sweep_task *task, size_t k, double force,
                        int down, unsigned long seed,
                        const shellbd_protocol *run, shellbd_error *err)
{
  shellbd_series_stats s[SHELLBD_OBS_COUNT];
  int status = shellbd_protocol_summary(run, s, err);
  if (status != SHELLBD_OK)
    return status;
  shellbd_output *out = shellbd_output_open(path, err);
  if (out == NULL)
    return err ? err->status : SHELLBD_EIO;
  FILE *f = shellbd_output_stream(out);
  fprintf(f, "# program = shellbd %s\n# point_key = %s\n# interior = %s\n",
          shellbd_version(), task->point_key, task->interior);
  fprintf(f, "# beads = %zu\n# radius = %.17g\n# kbond = %.17g\n# kT = %.17g\n",
          task->beads, task->radius, task->kbond, task->kT);
  write_textbook(f, run);
  fprintf(f, "%s", result_columns);
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
    fprintf(f, ",%s,%s_se", shellbd_observe_name(o),
            shellbd_observe_name(o));
  fprintf(f, "\n%zu,%zu,%zu,%.17g,%s,%lu,%zu,%.17g,%d", task->point, task->shell,
          k, force, down ? "down" : "up", seed, s[0].n, s[0].tau_int,
          s[0].reliable);
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
    fprintf(f, ",%.17g,%.17g", s[o].mean, s[o].se);
  fputc('\n', f);
  return shellbd_output_commit(out, err);
}

static int save_checkpoint(const char *path, size_t k, const char *interior,
                           const shellbd_protocol *run, shellbd_error *err)
{
  shellbd_output *out = shellbd_output_open(path, err);
  if (out == NULL)
    return err ? err->status : SHELLBD_EIO;
  FILE *f = shellbd_output_stream(out);
  if (fprintf(f, "# shellbd sweep checkpoint\nstep = %zu\ninterior = %s\n", k,
              interior) < 0
      || shellbd_protocol_checkpoint_write(run, f) != SHELLBD_OK) {
    shellbd_output_abort(out);
    return shellbd_error_set(err, SHELLBD_EIO, "%s: write failed", path);
  }
  return shellbd_output_commit(out, err);
}

/* Reads "step = K" and "interior = X" (a checkpoint written before the
 * line existed is of an empty shell), refuses an interior other than the
 * task's, and positions the stream at the protocol checkpoint, which starts
 * on line *first_line of the file. */
static int checkpoint_step(FILE *stream, const char *path, size_t *k,
                           const char *interior, size_t *first_line,
                           shellbd_error *err)
{
  *first_line = 3;
  char line[256];
  if (fgets(line, sizeof line, stream) == NULL
      || strcmp(line, "# shellbd sweep checkpoint\n") != 0
      || fgets(line, sizeof line, stream) == NULL || strncmp(line, "step = ", 7) != 0)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:1: not a shellbd sweep checkpoint", path);
  line[strcspn(line, "\n")] = '\0';
  if (shellbd_parse_size(line + 7, k) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s:2: step: bad value", path);
  long here = ftell(stream);
  if (here < 0)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: cannot tell the position", path);
  const char *saved = "empty";
  if (fgets(line, sizeof line, stream) != NULL && strncmp(line, "interior = ", 11) == 0) {
    line[strcspn(line, "\n")] = '\0';
    saved = line + 11;
    *first_line = 4;
  } else if (fseek(stream, here, SEEK_SET) != 0) {
    return shellbd_error_set(err, SHELLBD_EIO, "%s: cannot seek", path);
  }
  if (strcmp(saved, interior) != 0)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:3: interior: the checkpoint is of a shell with "
                             "interior %s, the plan asks for %s", path, saved,
                             interior);
  return SHELLBD_OK;
}

static double seconds_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

int shellbd_sweep_run_task(const shellbd_sweep_plan *plan, const char *workdir,
                           size_t index, const shellbd_sweep_control *control,
                           shellbd_error *err)
{
  shellbd_sweep_task task;
  if (shellbd_sweep_task_describe(plan, index, &task) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EINVAL, "task %zu: out of range", index);
  if (shellbd_sweep_task_finished(plan, workdir, index))
    return SHELLBD_OK;
  shellbd_network *net = NULL;
  int status = obtain_shell(plan, &task, workdir, &net, err);
  if (status != SHELLBD_OK)
    return status;
  size_t length = shellbd_sweep_task_length(plan);
  size_t n = net->n_beads;
  double *state = malloc(3 * n * sizeof *state);
  if (state == NULL) {
    shellbd_network_free(net);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "task %zu: out of memory", index);
  }
  memcpy(state, net->r, 3 * n * sizeof *state);
  char checkpoint[4096], result[4096];
  path_name(checkpoint, sizeof checkpoint, workdir, "checkpoint-t%zu.txt", index, 0);
  size_t start = 0, first_line = 1;
  FILE *resume = fopen(checkpoint, "r");
  if (resume != NULL) {
    status = checkpoint_step(resume, checkpoint, &start, task.interior,
                             &first_line, err);
    if (status == SHELLBD_OK && start >= length)
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: step out of range",
                                 checkpoint);
  }
  unsigned long long total = 0, done_before = 0;
  for (size_t k = 0; k < length && status == SHELLBD_OK; k++) {
    shellbd_protocol_params pp;
    status = shellbd_sweep_protocol(plan, &task, k > 0, &pp, err);
    if (status != SHELLBD_OK)
      break;
    unsigned long long steps = 0;
    for (size_t st = 0; st < pp.n_stages; st++)
      steps += pp.stage[st].solver ? 1 : (unsigned long long) llround(pp.stage[st].duration / pp.dt);
    total += steps;
    if (k < start)
      done_before += steps;
  }
  for (size_t k = start; k < length && status == SHELLBD_OK; k++) {
    int down;
    double force = chain_force(plan, &task, k, &down);
    path_name(result, sizeof result, workdir, "result-t%zu-k%zu.csv", index, k);
    shellbd_protocol_params pp;
    status = shellbd_sweep_protocol(plan, &task, k > 0, &pp, err);
    if (status != SHELLBD_OK)
      break;
    char key[320];
    snprintf(key, sizeof key, "run/%s/shell=%zu/force=%.17g/%s", task.point_key,
             task.shell, force, down ? "down" : "up");
    unsigned long seed = shellbd_seed_for_gsl(shellbd_seed_derive(plan->master_seed, key));
    shellbd_protocol *run = shellbd_protocol_alloc(net, state, &pp, force, seed, err);
    if (run == NULL) {
      status = err ? err->status : SHELLBD_ENOMEM;
      break;
    }
    if (resume != NULL && k == start) {
      status = shellbd_protocol_checkpoint_read(run, resume, checkpoint,
                                                first_line, err);
      fclose(resume);
      resume = NULL;
      if (status != SHELLBD_OK) {
        shellbd_protocol_free(run);
        break;
      }
    } else if (file_exists(result) && plan->path == SHELLBD_PATH_INDEPENDENT) {
      shellbd_protocol_free(run);
      continue;
    }
    double last = seconds_now();
    const unsigned long long chunk = 20000;
    while (!shellbd_protocol_done(run)) {
      status = shellbd_protocol_advance(run, chunk, err);
      if (status != SHELLBD_OK)
        break;
      if (control != NULL && control->progress != NULL)
        control->progress(control->context, index,
                          done_before + shellbd_protocol_steps_done(run), total);
      int stop = control != NULL && control->stop != NULL && *control->stop;
      int due = control != NULL && control->checkpoint_seconds > 0
                && seconds_now() - last >= control->checkpoint_seconds;
      if ((stop || due) && !shellbd_protocol_done(run)) {
        status = save_checkpoint(checkpoint, k, task.interior, run, err);
        last = seconds_now();
        if (status == SHELLBD_OK && stop)
          status = shellbd_error_set(err, SHELLBD_ESTOPPED,
                                     "task %zu: stopped, checkpoint %s", index,
                                     checkpoint);
        if (status != SHELLBD_OK)
          break;
      }
    }
    if (status == SHELLBD_OK) {
      status = write_result(result, &task, k, force, down, seed, run, err);
      memcpy(state, shellbd_protocol_positions(run), 3 * n * sizeof *state);
      done_before += shellbd_protocol_steps_done(run);
      /* the next tension starts from this state: checkpoint it so that a
       * resumed path continues from exactly here */
      if (status == SHELLBD_OK && k + 1 < length) {
        shellbd_protocol_params next;
        int down_next;
        double next_force = chain_force(plan, &task, k + 1, &down_next);
        status = shellbd_sweep_protocol(plan, &task, 1, &next, err);
        if (status == SHELLBD_OK) {
          snprintf(key, sizeof key, "run/%s/shell=%zu/force=%.17g/%s",
                   task.point_key, task.shell, next_force,
                   down_next ? "down" : "up");
          unsigned long next_seed =
              shellbd_seed_for_gsl(shellbd_seed_derive(plan->master_seed, key));
          shellbd_protocol *fresh = shellbd_protocol_alloc(net, state, &next,
                                                           next_force, next_seed, err);
          if (fresh == NULL)
            status = err ? err->status : SHELLBD_ENOMEM;
          else
            status = save_checkpoint(checkpoint, k + 1, task.interior, fresh, err);
          shellbd_protocol_free(fresh);
        }
      }
    }
    shellbd_protocol_free(run);
  }
  if (resume != NULL)
    fclose(resume);
  if (status == SHELLBD_OK && unlink(checkpoint) != 0 && errno != ENOENT)
    status = shellbd_error_set(err, SHELLBD_EIO, "%s: cannot remove: %s",
                               checkpoint, strerror(errno));
  free(state);
  shellbd_network_free(net);
  return status;
}

/* ---- merging ------------------------------------------------------------- */

typedef struct {
  double mean[SHELLBD_OBS_COUNT], se[SHELLBD_OBS_COUNT];
  double tau_int;
  unsigned long seed;
  size_t samples;
  int reliable;
} shell_result;

static int read_result(const char *const *workdirs, size_t n_workdirs,
                       size_t task, size_t k, const char *interior,
                       shell_result *out, shellbd_error *err)
{
  char path[4096];
  const char *found = NULL;
  for (size_t w = 0; w < n_workdirs && found == NULL; w++) {
    path_name(path, sizeof path, workdirs[w], "result-t%zu-k%zu.csv", task, k);
    if (file_exists(path))
      found = path;
  }
  if (found == NULL)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "task %zu, tension step %zu: no result yet (result-t%zu-k%zu.csv in no work directory): run the remaining tasks first",
                             task, k, task, k);
  shellbd_table *t;
  int status = shellbd_table_read(found, SHELLBD_TABLE_HEADER_REQUIRED, &t, err);
  if (status != SHELLBD_OK)
    return status;
  if (shellbd_table_rows(t) != 1) {
    shellbd_table_free(t);
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: expected one row", found);
  }
  /* a result written before the key existed is of an empty shell */
  const char *saved = shellbd_meta_get(shellbd_table_meta(t), "interior");
  if (strcmp(saved ? saved : "empty", interior) != 0) {
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: a result for a shell with interior %s, the "
                               "plan asks for %s", found, saved ? saved : "empty",
                               interior);
    shellbd_table_free(t);
    return status;
  }
  double value;
  for (int o = 0; o < SHELLBD_OBS_COUNT && status == SHELLBD_OK; o++) {
    char name[64];
    snprintf(name, sizeof name, "%s", shellbd_observe_name(o));
    long c = shellbd_table_find(t, name);
    snprintf(name, sizeof name, "%s_se", shellbd_observe_name(o));
    long cse = shellbd_table_find(t, name);
    if (c < 0 || cse < 0) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no column %s", found,
                                 shellbd_observe_name(o));
      break;
    }
    status = shellbd_table_double(t, 0, (size_t) c, &out->mean[o], err);
    if (status == SHELLBD_OK)
      status = shellbd_table_double(t, 0, (size_t) cse, &out->se[o], err);
  }
  const char *names[] = { "tau_int", "seed", "samples", "reliable" };
  for (int q = 0; q < 4 && status == SHELLBD_OK; q++) {
    long c = shellbd_table_find(t, names[q]);
    if (c < 0) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no column %s", found,
                                 names[q]);
      break;
    }
    status = shellbd_table_double(t, 0, (size_t) c, &value, err);
    if (status != SHELLBD_OK)
      break;
    if (q == 0)
      out->tau_int = value;
    else if (q == 1)
      out->seed = (unsigned long) value;
    else if (q == 2)
      out->samples = (size_t) value;
    else
      out->reliable = value != 0;
  }
  /* the seed is an integer that a double may not hold exactly: reread */
  long cs = shellbd_table_find(t, "seed");
  if (status == SHELLBD_OK && cs >= 0
      && shellbd_parse_ulong(shellbd_table_cell(t, 0, (size_t) cs), &out->seed) != SHELLBD_OK)
    status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: seed: not an integer", found);
  shellbd_table_free(t);
  return status;
}

/* The columns of the merged tables (docs/protocol.md) come from observe.h's
 * table.  The curve gives the extension and the transverse diameter columns
 * of their own (the extension's time SE, the strains) and then every other
 * observable, ensemble mean and SE, in the table's order; the shells table
 * starts with the extension and the transverse diameter (with their SE) and
 * the three extents, then every other observable.  A new row of the table
 * is thus a new column of both, at the end. */
static const int curve_lead[] = { SHELLBD_OBS_EXTENSION, SHELLBD_OBS_TRANSVERSE };
static const int shells_lead[] = { SHELLBD_OBS_EXTENSION, SHELLBD_OBS_TRANSVERSE,
                                   SHELLBD_OBS_TRANSVERSE_Y, SHELLBD_OBS_TRANSVERSE_Z,
                                   SHELLBD_OBS_POLE_DISTANCE };
enum { N_CURVE_LEAD = sizeof curve_lead / sizeof curve_lead[0],
       N_SHELLS_LEAD = sizeof shells_lead / sizeof shells_lead[0],
       N_SHELLS_WITH_SE = 2 /* the first two of shells_lead */ };

static int in_list(int o, const int *list, size_t n)
{
  for (size_t k = 0; k < n; k++)
    if (list[k] == o)
      return 1;
  return 0;
}

static void ensemble(const double *values, size_t m, FILE *f)
{
  double mean, se;
  shellbd_stats_ensemble(values, m, &mean, &se);
  fprintf(f, ",%.17g,%.17g", mean, se);
}

int shellbd_sweep_merge(const shellbd_sweep_plan *plan,
                        const char *const *workdirs, size_t n_workdirs,
                        const char *curve_path, const char *shells_path,
                        const char *command, shellbd_error *err)
{
  size_t S = plan->shells, length = shellbd_sweep_task_length(plan);
  size_t rows_per_point = plan->path == SHELLBD_PATH_INDEPENDENT ? plan->n_forces : length;
  char interior[40];
  shellbd_meta *nucleus_keys = plan->nucleus ? shellbd_meta_alloc() : NULL;
  if (shellbd_sweep_interior(plan, interior, sizeof interior) != SHELLBD_OK
      || (plan->nucleus && (nucleus_keys == NULL
                            || shellbd_nucleus_params_record(nucleus_keys, &plan->polymer)
                                   != SHELLBD_OK))) {
    shellbd_meta_free(nucleus_keys);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "merge: out of memory");
  }
  /* Filled shells are marked by "# interior = nucleus-<digest>", the
   * nucleus.* keys and a last column "interior" (= nucleus) in both tables;
   * an empty study's tables are as they were before the nucleus existed
   * (the stored reference curves of verify/reference stay bit-identical). */
  const char *interior_column = plan->nucleus ? ",interior" : "";
  const char *interior_cell = plan->nucleus ? ",nucleus" : "";
  shell_result *res = malloc(S * rows_per_point * sizeof *res);
  double *values = malloc(S * sizeof *values);
  if (res == NULL || values == NULL) {
    free(res);
    free(values);
    shellbd_meta_free(nucleus_keys);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "merge: out of memory");
  }
  shellbd_output *curve = shellbd_output_open(curve_path, err);
  shellbd_output *shells = curve ? shellbd_output_open(shells_path, err) : NULL;
  if (curve == NULL || shells == NULL) {
    shellbd_output_abort(curve);
    free(res);
    free(values);
    shellbd_meta_free(nucleus_keys);
    return err ? err->status : SHELLBD_EIO;
  }
  FILE *fc = shellbd_output_stream(curve), *fs = shellbd_output_stream(shells);
  FILE *streams[2] = { fc, fs };
  /* the skin changes the cost, not the bits (bd.h); recorded anyway */
  char skin_text[96];
  if (plan->skin == SHELLBD_SKIN_AUTO)
    snprintf(skin_text, sizeof skin_text,
             "auto (per task: min(1, max(0.3, 30 sqrt(2 kT dt / drag))))");
  else
    snprintf(skin_text, sizeof skin_text, "%.17g", plan->skin);
  for (int q = 0; q < 2; q++) {
    FILE *f = streams[q];
    fprintf(f, "# program = shellbd %s\n", shellbd_version());
    if (command != NULL)
      fprintf(f, "# command = %s\n", command);
    fprintf(f, "# shells = %zu\n# master_seed = %llu\n# preset = %s\n# path = %s\n",
            S, (unsigned long long) plan->master_seed,
            shellbd_preset_name(plan->spec.preset),
            plan->path == SHELLBD_PATH_INDEPENDENT ? "independent"
            : plan->path == SHELLBD_PATH_UP ? "up" : "up-down");
    fprintf(f, "# tau_build = %.17g\n# tau_zero = %.17g\n# zero_t_stage = %s\n"
            "# tau_transient = %.17g\n# kT_transient = %.17g\n# tau_sim = %.17g\n"
            "# window = %.17g\n# drag = %.17g\n# drag_zero = %.17g\n# kT_zero = %.17g\n"
            "# dt = %.17g\n# sample_every = %.17g\n# rng = %s\n# skin = %s\n# z = %d\n# zmax = %d\n"
            "# kexc = %.17g\n# density = %.17g\n",
            plan->build.tau_build, plan->spec.tau_zero,
            plan->spec.zero_solver ? "solver" : "euler", plan->spec.tau_transient,
            plan->spec.kT_transient, plan->spec.tau_sim, plan->spec.window,
            plan->spec.drag, plan->spec.drag_zero, plan->spec.kT_zero, plan->dt,
            plan->sample_every, plan->rng, skin_text, plan->build.z, plan->build.z_max,
            plan->build.k_exc, plan->density);
    /* the step type: named when it is not Euler-Maruyama, the scheme of
     * every output written without the line (the stored references) */
    if (strcmp(plan->integrator, SHELLBD_INTEGRATOR_DEFAULT) != 0)
      fprintf(f, "# integrator = %s\n", plan->integrator);
    if (plan->spec.textbook_time)
      fprintf(f, "# textbook_time = 1 (finite-T stages at drag 1 in t' = t / zeta)\n"
              "# textbook_dt = %.17g\n# textbook_drift = %.17g\n",
              plan->textbook_dt, plan->textbook_drift);
    if (plan->nucleus) {
      fprintf(f, "# interior = %s\n", interior);
      /* a failed write sets the stream error: shellbd_output_commit refuses */
      (void) shellbd_meta_write(f, nucleus_keys, "# ");
    }
    fprintf(f, "# statistics = time averages over the window with block-averaging SE "
               "(per shell); ensemble mean and SE over shells (curve)\n");
  }
  shellbd_meta_free(nucleus_keys);
  const char *ext = shellbd_observe_name(SHELLBD_OBS_EXTENSION);
  const char *tr = shellbd_observe_name(SHELLBD_OBS_TRANSVERSE);
  fprintf(fc, "beads,radius,kbond,kT,preset,force,direction,shells,%s,%s_se,"
              "%s_time_se,strain,strain_se,%s,%s_se,transverse_strain,"
              "transverse_strain_se", ext, ext, ext, tr, tr);
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
    if (!in_list(o, curve_lead, N_CURVE_LEAD))
      fprintf(fc, ",%s,%s_se", shellbd_observe_name(o), shellbd_observe_name(o));
  fprintf(fc, ",tau_int_max,unreliable_shells%s\n", interior_column);
  fprintf(fs, "beads,radius,kbond,kT,preset,force,direction,shell,seed,samples,"
              "tau_int,reliable");
  for (size_t q = 0; q < N_SHELLS_LEAD; q++) {
    fprintf(fs, ",%s", shellbd_observe_name(shells_lead[q]));
    if (q < N_SHELLS_WITH_SE)
      fprintf(fs, ",%s_se", shellbd_observe_name(shells_lead[q]));
  }
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
    if (!in_list(o, shells_lead, N_SHELLS_LEAD))
      fprintf(fs, ",%s", shellbd_observe_name(o));
  fprintf(fs, "%s\n", interior_column);

  int status = SHELLBD_OK;
  for (size_t p = 0; p < shellbd_sweep_points(plan) && status == SHELLBD_OK; p++) {
    for (size_t s = 0; s < S && status == SHELLBD_OK; s++)
      for (size_t row = 0; row < rows_per_point && status == SHELLBD_OK; row++) {
        size_t task, k;
        if (plan->path == SHELLBD_PATH_INDEPENDENT) {
          task = (p * S + s) * plan->n_forces + row;
          k = 0;
        } else {
          task = p * S + s;
          k = row;
        }
        status = read_result(workdirs, n_workdirs, task, k, interior,
                             &res[s * rows_per_point + row], err);
      }
    if (status != SHELLBD_OK)
      break;
    shellbd_sweep_task task;
    shellbd_sweep_task_describe(plan, p * S * (plan->path == SHELLBD_PATH_INDEPENDENT
                                                   ? plan->n_forces : 1),
                                &task);
    for (size_t row = 0; row < rows_per_point; row++) {
      int down = 0;
      double force;
      if (plan->path == SHELLBD_PATH_INDEPENDENT) {
        force = plan->forces[row];
      } else {
        shellbd_sweep_task chain = task;
        force = chain_force(plan, &chain, row, &down);
      }
      const char *preset = shellbd_preset_name(plan->spec.preset);
      fprintf(fc, "%zu,%.17g,%.17g,%.17g,%s,%.17g,%s,%zu", task.beads, task.radius,
              task.kbond, task.kT, preset, force, down ? "down" : "up", S);
      const shell_result *r0 = res;          /* row 0 is F = 0, going up */
      double tau_max = 0, time_var = 0;
      size_t unreliable = 0;
      for (size_t s = 0; s < S; s++) {
        const shell_result *r = &res[s * rows_per_point + row];
        values[s] = r->mean[SHELLBD_OBS_EXTENSION];
        time_var += r->se[SHELLBD_OBS_EXTENSION] * r->se[SHELLBD_OBS_EXTENSION];
        if (r->tau_int > tau_max)
          tau_max = r->tau_int;
        unreliable += !r->reliable;
      }
      ensemble(values, S, fc);
      fprintf(fc, ",%.17g", sqrt(time_var) / (double) S);
      for (size_t s = 0; s < S; s++) {
        const shell_result *r = &res[s * rows_per_point + row];
        double L0 = r0[s * rows_per_point].mean[SHELLBD_OBS_EXTENSION];
        values[s] = (r->mean[SHELLBD_OBS_EXTENSION] - L0) / L0;
      }
      ensemble(values, S, fc);
      for (size_t s = 0; s < S; s++)
        values[s] = res[s * rows_per_point + row].mean[SHELLBD_OBS_TRANSVERSE];
      ensemble(values, S, fc);
      for (size_t s = 0; s < S; s++) {
        const shell_result *r = &res[s * rows_per_point + row];
        const shell_result *z = &r0[s * rows_per_point];
        values[s] = (r->mean[SHELLBD_OBS_TRANSVERSE] - z->mean[SHELLBD_OBS_TRANSVERSE])
                    / z->mean[SHELLBD_OBS_EXTENSION];
      }
      ensemble(values, S, fc);
      for (int o = 0; o < SHELLBD_OBS_COUNT; o++) {
        if (in_list(o, curve_lead, N_CURVE_LEAD))
          continue;
        for (size_t s = 0; s < S; s++)
          values[s] = res[s * rows_per_point + row].mean[o];
        ensemble(values, S, fc);
      }
      fprintf(fc, ",%.17g,%zu%s\n", tau_max, unreliable, interior_cell);
      for (size_t s = 0; s < S; s++) {
        const shell_result *r = &res[s * rows_per_point + row];
        fprintf(fs, "%zu,%.17g,%.17g,%.17g,%s,%.17g,%s,%zu,%lu,%zu,%.17g,%d",
                task.beads, task.radius, task.kbond, task.kT, preset, force,
                down ? "down" : "up", s, r->seed, r->samples, r->tau_int, r->reliable);
        for (size_t q = 0; q < N_SHELLS_LEAD; q++) {
          fprintf(fs, ",%.17g", r->mean[shells_lead[q]]);
          if (q < N_SHELLS_WITH_SE)
            fprintf(fs, ",%.17g", r->se[shells_lead[q]]);
        }
        for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
          if (!in_list(o, shells_lead, N_SHELLS_LEAD))
            fprintf(fs, ",%.17g", r->mean[o]);
        fprintf(fs, "%s\n", interior_cell);
      }
    }
  }
  free(res);
  free(values);
  if (status != SHELLBD_OK) {
    shellbd_output_abort(curve);
    shellbd_output_abort(shells);
    return status;
  }
  status = shellbd_output_commit(curve, err);
  if (status != SHELLBD_OK) {
    shellbd_output_abort(shells);
    return status;
  }
  return shellbd_output_commit(shells, err);
}

/* ---- the plan file ------------------------------------------------------- */

static int put_list(shellbd_meta *m, const char *key, const double *v, size_t n)
{
  size_t size = 32 * n + 1, used = 0;
  char *text = malloc(size);
  if (text == NULL)
    return SHELLBD_ENOMEM;
  text[0] = '\0';
  for (size_t k = 0; k < n; k++)
    used += (size_t) snprintf(text + used, size - used, "%s%.17g", k ? "," : "", v[k]);
  int status = shellbd_meta_set(m, key, text);
  free(text);
  return status;
}

int shellbd_sweep_plan_save(const char *path, const shellbd_sweep_plan *plan,
                            const char *command, shellbd_error *err)
{
  shellbd_meta *m = shellbd_meta_alloc();
  if (m == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "plan: out of memory");
  double beads[SHELLBD_SWEEP_MAX_VALUES];
  for (size_t k = 0; k < plan->n_beads; k++)
    beads[k] = (double) plan->beads[k];
  const shellbd_build_params *b = &plan->build;
  const shellbd_protocol_spec *s = &plan->spec;
  int st = SHELLBD_OK;
  st |= shellbd_meta_set(m, "format", "shellbd-plan 1");
  st |= shellbd_meta_setf(m, "program", "shellbd %s", shellbd_version());
  st |= shellbd_meta_set(m, "command", command ? command : "");
  st |= put_list(m, "beads", beads, plan->n_beads);
  st |= put_list(m, "radius", plan->radius, plan->n_radius);
  st |= put_list(m, "kbond", plan->kbond, plan->n_kbond);
  st |= put_list(m, "kT", plan->kT, plan->n_kT);
  st |= put_list(m, "force", plan->forces, plan->n_forces);
  st |= shellbd_meta_set_double(m, "density", plan->density);
  st |= shellbd_meta_setf(m, "shells", "%zu", plan->shells);
  st |= shellbd_meta_setf(m, "master_seed", "%llu", (unsigned long long) plan->master_seed);
  st |= shellbd_meta_setf(m, "path", "%d", plan->path);
  st |= shellbd_meta_setf(m, "z", "%d", b->z);
  st |= shellbd_meta_setf(m, "zmax", "%d", b->z_max);
  st |= shellbd_meta_set_double(m, "kexc", b->k_exc);
  st |= shellbd_meta_set_double(m, "tau_build", b->tau_build);
  st |= shellbd_meta_set_double(m, "dt_build", b->dt);
  st |= shellbd_meta_set_double(m, "annulus_start", b->annulus_start);
  st |= shellbd_meta_set_double(m, "annulus_step", b->annulus_step);
  st |= shellbd_meta_set(m, "preset", shellbd_preset_name(s->preset));
  st |= shellbd_meta_set_double(m, "tau_zero", s->tau_zero);
  st |= shellbd_meta_set_double(m, "tau_sim", s->tau_sim);
  st |= shellbd_meta_set_double(m, "window", s->window);
  st |= shellbd_meta_set_double(m, "drag_zero", s->drag_zero);
  st |= shellbd_meta_set_double(m, "drag", s->drag);
  st |= shellbd_meta_set_double(m, "kT_zero", s->kT_zero);
  st |= shellbd_meta_setf(m, "zero_solver", "%d", s->zero_solver);
  st |= shellbd_meta_set_double(m, "tau_transient", s->tau_transient);
  st |= shellbd_meta_set_double(m, "kT_transient", s->kT_transient);
  st |= shellbd_meta_set_double(m, "dt", plan->dt);
  st |= shellbd_meta_set_double(m, "sample_every", plan->sample_every);
  st |= shellbd_meta_set_double(m, "skin", plan->skin);
  st |= shellbd_meta_set(m, "rng", plan->rng);
  st |= shellbd_meta_set(m, "integrator", plan->integrator);
  st |= shellbd_meta_setf(m, "nucleus", "%d", plan->nucleus ? 1 : 0);
  if (s->textbook_time) { /* absent: off (plans written before it existed) */
    st |= shellbd_meta_set(m, "textbook_time", "1");
    st |= shellbd_meta_set_double(m, "textbook_dt", plan->textbook_dt);
    st |= shellbd_meta_set_double(m, "textbook_drift", plan->textbook_drift);
  }
  if (plan->nucleus)
    st |= shellbd_nucleus_params_record(m, &plan->polymer);
  if (st != SHELLBD_OK) {
    shellbd_meta_free(m);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "plan: out of memory");
  }
  shellbd_output *out = shellbd_output_open(path, err);
  if (out == NULL) {
    shellbd_meta_free(m);
    return err ? err->status : SHELLBD_EIO;
  }
  int status = shellbd_meta_write(shellbd_output_stream(out), m, "");
  shellbd_meta_free(m);
  if (status != SHELLBD_OK) {
    shellbd_output_abort(out);
    return shellbd_error_set(err, status, "%s: write failed", path);
  }
  return shellbd_output_commit(out, err);
}

static int get_list(const shellbd_meta *m, const char *key, double *v,
                    size_t *n, const char *path, shellbd_error *err)
{
  const char *text = shellbd_meta_get(m, key);
  if (text == NULL)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: missing '%s'", path, key);
  char copy[4096];
  if (strlen(text) >= sizeof copy)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: %s: too long", path, key);
  strcpy(copy, text);
  *n = 0;
  for (char *tok = strtok(copy, ","); tok != NULL; tok = strtok(NULL, ",")) {
    if (*n == SHELLBD_SWEEP_MAX_VALUES || shellbd_parse_double(tok, &v[*n]) != SHELLBD_OK)
      return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: %s: bad list '%s'",
                               path, key, text);
    (*n)++;
  }
  return SHELLBD_OK;
}

static int get_double(const shellbd_meta *m, const char *key, double *v,
                      const char *path, shellbd_error *err)
{
  const char *text = shellbd_meta_get(m, key);
  if (text == NULL || shellbd_parse_double(text, v) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: %s: missing or not a number",
                             path, key);
  return SHELLBD_OK;
}

static int get_int(const shellbd_meta *m, const char *key, int *v,
                   const char *path, shellbd_error *err)
{
  long value;
  const char *text = shellbd_meta_get(m, key);
  if (text == NULL || shellbd_parse_long(text, &value) != SHELLBD_OK
      || value < -1000000 || value > 1000000)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: %s: missing or not an integer",
                             path, key);
  *v = (int) value;
  return SHELLBD_OK;
}

int shellbd_sweep_plan_load(const char *path, shellbd_sweep_plan *plan,
                            shellbd_error *err)
{
  FILE *f = fopen(path, "r");
  if (f == NULL)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: cannot open: %s", path,
                             strerror(errno));
  shellbd_meta *m = shellbd_meta_alloc();
  char line[8192];
  size_t number = 0;
  int status = m ? SHELLBD_OK : SHELLBD_ENOMEM;
  while (status == SHELLBD_OK && fgets(line, sizeof line, f) != NULL) {
    number++;
    if (shellbd_meta_parse_line(m, line) != SHELLBD_OK)
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: expected 'key = value'",
                                 path, number);
  }
  fclose(f);
  if (status != SHELLBD_OK) {
    shellbd_meta_free(m);
    return status;
  }
  shellbd_sweep_plan_default(plan);
  const char *format = shellbd_meta_get(m, "format");
  double beads[SHELLBD_SWEEP_MAX_VALUES], value;
  int zero_solver = 0, preset;
  if (format == NULL || strcmp(format, "shellbd-plan 1") != 0)
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: format: expected 'shellbd-plan 1'", path);
  if (status == SHELLBD_OK)
    status = get_list(m, "beads", beads, &plan->n_beads, path, err);
  /* whole numbers in range before the conversion ((size_t) of -3 or 1e30
   * is undefined); 2^53: every such double is an exact integer */
  for (size_t k = 0; status == SHELLBD_OK && k < plan->n_beads; k++) {
    if (!(beads[k] >= 0) || beads[k] != floor(beads[k]) || beads[k] > 0x1p53)
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s: beads: expected whole numbers, got %g",
                                 path, beads[k]);
    else
      plan->beads[k] = (size_t) beads[k];
  }
  if (status == SHELLBD_OK)
    status = get_list(m, "radius", plan->radius, &plan->n_radius, path, err);
  if (status == SHELLBD_OK)
    status = get_list(m, "kbond", plan->kbond, &plan->n_kbond, path, err);
  if (status == SHELLBD_OK)
    status = get_list(m, "kT", plan->kT, &plan->n_kT, path, err);
  if (status == SHELLBD_OK)
    status = get_list(m, "force", plan->forces, &plan->n_forces, path, err);
  if (status == SHELLBD_OK)
    status = get_double(m, "density", &plan->density, path, err);
  if (status == SHELLBD_OK && (status = get_double(m, "shells", &value, path, err)) == SHELLBD_OK) {
    if (!(value >= 0) || value != floor(value) || value > 0x1p53)
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s: shells: expected a whole number, got %g",
                                 path, value);
    else
      plan->shells = (size_t) value;
  }
  const char *seed = shellbd_meta_get(m, "master_seed");
  unsigned long master;
  if (status == SHELLBD_OK && (seed == NULL || shellbd_parse_ulong(seed, &master) != SHELLBD_OK))
    status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: master_seed: bad", path);
  if (status == SHELLBD_OK)
    plan->master_seed = master;
  if (status == SHELLBD_OK)
    status = get_int(m, "path", &plan->path, path, err);
  if (status == SHELLBD_OK)
    status = get_int(m, "z", &plan->build.z, path, err);
  if (status == SHELLBD_OK)
    status = get_int(m, "zmax", &plan->build.z_max, path, err);
  struct { const char *key; double *target; } doubles[] = {
    { "kexc", &plan->build.k_exc }, { "tau_build", &plan->build.tau_build },
    { "dt_build", &plan->build.dt }, { "annulus_start", &plan->build.annulus_start },
    { "annulus_step", &plan->build.annulus_step }, { "tau_zero", &plan->spec.tau_zero },
    { "tau_sim", &plan->spec.tau_sim }, { "window", &plan->spec.window },
    { "drag_zero", &plan->spec.drag_zero }, { "drag", &plan->spec.drag },
    { "kT_zero", &plan->spec.kT_zero }, { "tau_transient", &plan->spec.tau_transient },
    { "kT_transient", &plan->spec.kT_transient }, { "dt", &plan->dt },
    { "sample_every", &plan->sample_every }, { "skin", &plan->skin },
  };
  for (size_t k = 0; status == SHELLBD_OK && k < sizeof doubles / sizeof doubles[0]; k++)
    status = get_double(m, doubles[k].key, doubles[k].target, path, err);
  if (status == SHELLBD_OK)
    status = get_int(m, "zero_solver", &zero_solver, path, err);
  plan->spec.zero_solver = zero_solver;
  preset = shellbd_preset_from_name(shellbd_meta_get(m, "preset"));
  if (status == SHELLBD_OK && preset < 0)
    status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: preset: unknown", path);
  plan->spec.preset = preset;
  const char *rng = shellbd_meta_get(m, "rng");
  if (status == SHELLBD_OK && (rng == NULL || strlen(rng) >= sizeof plan->rng))
    status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: rng: missing", path);
  if (status == SHELLBD_OK)
    strcpy(plan->rng, rng);
  /* "integrator" absent: a plan written before the step type was
   * recorded, run by Euler-Maruyama */
  const char *integrator = shellbd_meta_get(m, "integrator");
  if (status == SHELLBD_OK && integrator != NULL) {
    if (strlen(integrator) >= sizeof plan->integrator
        || shellbd_integrator_lookup(integrator, NULL) == NULL)
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: integrator: "
                                 "unknown '%s'", path, integrator);
    else
      strcpy(plan->integrator, integrator);
  }
  /* "nucleus" absent: a plan of an empty-shelled study */
  if (status == SHELLBD_OK && shellbd_meta_get(m, "nucleus") != NULL)
    status = get_int(m, "nucleus", &plan->nucleus, path, err);
  if (status == SHELLBD_OK && plan->nucleus != 0 && plan->nucleus != 1)
    status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: nucleus: expected 0 or 1",
                               path);
  if (status == SHELLBD_OK && plan->nucleus)
    status = shellbd_nucleus_params_read(m, &plan->polymer, path, err);
  if (status == SHELLBD_OK && shellbd_meta_get(m, "textbook_time") != NULL) {
    status = get_int(m, "textbook_time", &plan->spec.textbook_time, path, err);
    if (status == SHELLBD_OK)
      status = get_double(m, "textbook_dt", &plan->textbook_dt, path, err);
    if (status == SHELLBD_OK)
      status = get_double(m, "textbook_drift", &plan->textbook_drift, path, err);
  }
  shellbd_meta_free(m);
  if (status == SHELLBD_OK)
    status = shellbd_sweep_plan_finish(plan, err);
  return status;
}
