/* protocol.c: the staged protocol of the Methods for one shell at one
 * tension (shellbd/protocol.h). */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/bd.h"
#include "shellbd/integrator.h"
#include "shellbd/meta.h"
#include "shellbd/noise.h"
#include "shellbd/parse.h"
#include "shellbd/preset.h"
#include "shellbd/protocol.h"
#include "shellbd/streams.h"
#include "shellbd/trajectory.h"
#include "shellbd/zerot.h"

struct shellbd_protocol {
  const shellbd_network *net;
  shellbd_protocol_params p;
  double tension;
  unsigned long seed;
  double *r;                       /* 3N, the current state */
  shellbd_bd *bd;
  shellbd_zerot *zerot;            /* allocated on the first solver stage */
  unsigned long long stage_steps[SHELLBD_MAX_STAGES];
  unsigned long long sample_steps[SHELLBD_MAX_STAGES]; /* between samples */
  double stage_dt[SHELLBD_MAX_STAGES];
  size_t stage;                    /* current stage */
  unsigned long long stage_step;   /* steps done in the current stage */
  unsigned long long steps_done, steps_total;
  size_t samples, sample_capacity;
  double *series;                  /* SHELLBD_OBS_COUNT x sample_capacity */
};

void shellbd_protocol_params_init(shellbd_protocol_params *p)
{
  memset(p, 0, sizeof *p);
  p->dt = 5e-4;
  p->sample_every = 1.0;
  p->skin = SHELLBD_SKIN_AUTO;
  strcpy(p->rng, SHELLBD_NOISE_DEFAULT);
  strcpy(p->integrator, SHELLBD_INTEGRATOR_DEFAULT);
  p->textbook_dt = 5e-4;
  p->textbook_drift = 0.05;
}

double shellbd_protocol_textbook_step(const shellbd_protocol_params *p,
                                      double tension, double interval)
{
  double bound = p->textbook_dt;
  if (fabs(tension) > 0 && p->textbook_drift / fabs(tension) < bound)
    bound = p->textbook_drift / fabs(tension);
  double m = ceil(interval / bound * (1 - 1e-12));
  return interval / (m < 1 ? 1 : m);
}

void shellbd_protocol_stage_steps(const shellbd_protocol_params *p,
                                  size_t k, double tension, double *dt,
                                  unsigned long long *sample_steps)
{
  const shellbd_stage_spec *s = &p->stage[k];
  /* a textbook stage samples at the same times of the stage as given:
   * every sample_every * time_scale of t' */
  double interval = p->sample_every * s->time_scale;
  *dt = s->textbook ? shellbd_protocol_textbook_step(p, tension, interval)
                    : p->dt;
  *sample_steps = (unsigned long long) llround(interval / *dt);
  if (*sample_steps < 1)
    *sample_steps = 1;
}

double shellbd_protocol_spec_initial_kT(const shellbd_protocol_spec *s)
{
  return s->tau_transient > 0 ? s->kT_transient : s->kT;
}

void shellbd_protocol_spec_default(shellbd_protocol_spec *s)
{
  memset(s, 0, sizeof *s);
  s->preset = SHELLBD_PRESET_PAPER;
  s->kT = 1e-3;
  s->tau_zero = 1000;
  s->tau_sim = 7500;
  s->window = 2500;
  s->kT_zero = -1;
}

static void add_stage(shellbd_protocol_params *p, const char *name,
                      double duration, shellbd_stage stage, int measure,
                      int solver)
{
  shellbd_stage_spec *s = &p->stage[p->n_stages++];
  snprintf(s->name, sizeof s->name, "%s", name);
  s->duration = duration;
  s->drag = stage.drag;
  s->kT = stage.kT;
  s->measure = measure;
  s->solver = solver;
  s->textbook = 0;
  s->time_scale = 1;
}

/* Textbook time: t' = t / zeta at drag 1 (Euler-Maruyama sees dt / zeta
 * only). */
static void to_textbook(shellbd_stage_spec *s)
{
  if (s->solver || s->drag == 1)
    return;
  s->textbook = 1;
  s->time_scale = 1 / s->drag;
  s->duration = s->duration / s->drag;
  s->drag = 1;
}

int shellbd_protocol_params_from_spec(const shellbd_protocol_spec *s,
                                      shellbd_protocol_params *p,
                                      shellbd_error *err)
{
  if (s->preset != SHELLBD_PRESET_PAPER && s->preset != SHELLBD_PRESET_AUTHORS_CODE)
    return shellbd_error_set(err, SHELLBD_EINVAL, "preset: unknown");
  if (!(s->kT >= 0) || (s->preset == SHELLBD_PRESET_AUTHORS_CODE && !(s->kT > 0)))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "kT: must be > 0 (>= 0 for the paper preset), got %g",
                             s->kT);
  if (!(s->tau_zero >= 0) || !(s->tau_sim >= 0) || !(s->window > 0)
      || !(s->tau_transient >= 0))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "stage durations must be >= 0 and the window > 0");
  shellbd_protocol_params_init(p);
  double initial_kT = shellbd_protocol_spec_initial_kT(s);
  if ((s->zero_solver || s->tau_zero > 0)
      && shellbd_preset_has_zero_stage(s->preset, initial_kT)) {
    shellbd_stage zero = shellbd_preset_zero_stage(
        s->preset, s->preset == SHELLBD_PRESET_AUTHORS_CODE ? initial_kT : s->kT);
    if (s->drag_zero > 0)
      zero.drag = s->drag_zero;
    if (s->kT_zero >= 0)
      zero.kT = s->kT_zero;
    add_stage(p, "zero", s->tau_zero, zero, 0, s->zero_solver);
  }
  if (s->tau_transient > 0) {
    if (s->preset == SHELLBD_PRESET_AUTHORS_CODE && !(s->kT_transient > 0))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "kT-transient: must be > 0 for authors-code");
    shellbd_stage transient = shellbd_preset_sim_stage(s->preset, s->kT_transient);
    if (s->drag > 0)
      transient.drag = s->drag;
    add_stage(p, "transient", s->tau_transient, transient, 0, 0);
  }
  shellbd_stage sim = shellbd_preset_sim_stage(s->preset, s->kT);
  if (s->drag > 0)
    sim.drag = s->drag;
  if (s->tau_sim > 0)
    add_stage(p, "sim", s->tau_sim, sim, 0, 0);
  add_stage(p, "window", s->window, sim, 1, 0);
  if (s->textbook_time)
    for (size_t k = 0; k < p->n_stages; k++)
      to_textbook(&p->stage[k]);
  return SHELLBD_OK;
}

int shellbd_protocol_params_check(const shellbd_protocol_params *p,
                                  shellbd_error *err)
{
  if (p->n_stages < 1 || p->n_stages > SHELLBD_MAX_STAGES)
    return shellbd_error_set(err, SHELLBD_EINVAL, "protocol: 1..%d stages",
                             SHELLBD_MAX_STAGES);
  if (!(p->dt > 0) || !isfinite(p->dt))
    return shellbd_error_set(err, SHELLBD_EINVAL, "dt: must be > 0");
  if (!(p->sample_every >= p->dt) || !isfinite(p->sample_every))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "sample-every: must be >= dt (%g)", p->dt);
  if ((!(p->skin >= 0) || !isfinite(p->skin)) && p->skin != SHELLBD_SKIN_AUTO)
    return shellbd_error_set(err, SHELLBD_EINVAL, "skin: must be >= 0 or auto");
  if (shellbd_noise_name_check(p->rng, err) != SHELLBD_OK)
    return err ? err->status : SHELLBD_EINVAL;
  if (shellbd_integrator_lookup(p->integrator, err) == NULL)
    return SHELLBD_EINVAL;
  if (!(p->textbook_dt > 0) || !isfinite(p->textbook_dt)
      || !(p->textbook_drift > 0) || !isfinite(p->textbook_drift))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "textbook-dt and textbook-drift: must be > 0");
  for (size_t k = 0; k < p->n_stages; k++) {
    const shellbd_stage_spec *s = &p->stage[k];
    if (!(s->duration >= 0) || !isfinite(s->duration) || !(s->drag > 0)
        || !isfinite(s->drag) || !(s->kT >= 0) || !isfinite(s->kT))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "stage %s: duration >= 0, drag > 0, kT >= 0 required",
                               s->name);
    if (!(s->time_scale > 0) || !isfinite(s->time_scale))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "stage %s: time scale must be > 0", s->name);
    if (s->duration / (s->textbook ? p->textbook_dt : p->dt) > 1e15)
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "stage %s: too many steps", s->name);
  }
  return SHELLBD_OK;
}

double shellbd_protocol_params_skin(const shellbd_protocol_params *p)
{
  if (p->skin != SHELLBD_SKIN_AUTO)
    return p->skin;
  /* the stage that moves the beads fastest sets the rebuild rate */
  double skin = shellbd_bd_skin_auto(p->dt, 0.0, 1.0);
  for (size_t k = 0; k < p->n_stages; k++) {
    const shellbd_stage_spec *s = &p->stage[k];
    double stage_skin = shellbd_bd_skin_auto(p->dt, s->kT, s->drag);
    if (!s->solver && stage_skin > skin)
      skin = stage_skin;
  }
  return skin;
}

void shellbd_protocol_free(shellbd_protocol *run)
{
  if (run == NULL)
    return;
  free(run->r);
  free(run->series);
  shellbd_bd_free(run->bd);
  shellbd_zerot_free(run->zerot);
  free(run);
}

shellbd_protocol *shellbd_protocol_alloc(const shellbd_network *net,
                                         const double *r0,
                                         const shellbd_protocol_params *p,
                                         double tension, unsigned long seed,
                                         shellbd_error *err)
{
  if (shellbd_protocol_params_check(p, err) != SHELLBD_OK)
    return NULL;
  if (!isfinite(tension)) {
    shellbd_error_set(err, SHELLBD_EINVAL, "tension: must be finite");
    return NULL;
  }
  shellbd_protocol *run = calloc(1, sizeof *run);
  if (run == NULL) {
    shellbd_error_set(err, SHELLBD_ENOMEM, "protocol: out of memory");
    return NULL;
  }
  run->net = net;
  run->p = *p;
  run->p.skin = shellbd_protocol_params_skin(p);
  run->tension = tension;
  run->seed = seed;
  size_t n = net->n_beads;
  run->r = malloc(3 * n * sizeof *run->r);
  if (run->r == NULL) {
    shellbd_error_set(err, SHELLBD_ENOMEM, "protocol: out of memory");
    shellbd_protocol_free(run);
    return NULL;
  }
  memcpy(run->r, r0 != NULL ? r0 : net->r, 3 * n * sizeof *run->r);
  run->bd = shellbd_bd_alloc_with(net,
                                  shellbd_integrator_lookup(p->integrator, err),
                                  p->rng, seed, run->p.skin, err);
  if (run->bd == NULL) {
    shellbd_protocol_free(run);
    return NULL;
  }
  size_t capacity = 0;
  for (size_t k = 0; k < p->n_stages; k++) {
    const shellbd_stage_spec *s = &p->stage[k];
    double dt;
    shellbd_protocol_stage_steps(p, k, tension, &dt, &run->sample_steps[k]);
    run->stage_dt[k] = dt;
    if (!s->solver && s->duration / dt > 1e15) {
      shellbd_error_set(err, SHELLBD_EINVAL, "stage %s: too many steps", s->name);
      shellbd_protocol_free(run);
      return NULL;
    }
    run->stage_steps[k] = s->solver ? 1 : (unsigned long long) llround(s->duration / dt);
    run->steps_total += run->stage_steps[k];
    if (s->measure && !s->solver)
      capacity += (size_t) (run->stage_steps[k] / run->sample_steps[k]);
  }
  run->sample_capacity = capacity;
  if (capacity > 0) {
    run->series = malloc((size_t) SHELLBD_OBS_COUNT * capacity * sizeof *run->series);
    if (run->series == NULL) {
      shellbd_error_set(err, SHELLBD_ENOMEM,
                        "protocol: %zu samples: out of memory", capacity);
      shellbd_protocol_free(run);
      return NULL;
    }
  }
  while (run->stage < p->n_stages && run->stage_steps[run->stage] == 0)
    run->stage++;
  return run;
}

static int take_sample(shellbd_protocol *run, shellbd_error *err)
{
  shellbd_observables obs;
  if (shellbd_observe(run->net, run->r, &obs) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EINVAL, "observables: no shell bead");
  if (run->samples >= run->sample_capacity)
    return shellbd_error_set(err, SHELLBD_EINVAL, "protocol: sample overflow");
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
    run->series[(size_t) o * run->sample_capacity + run->samples] = obs.value[o];
  run->samples++;
  return SHELLBD_OK;
}

/* The protocol's sample callback for shellbd_trajectory_run: a sample of
 * the measured stage.  status keeps the sample's own failure apart from a
 * failed step (whose message names the stage). */
typedef struct {
  shellbd_protocol *run;
  int status;
} sampler;

static int sample_stage(void *data, const shellbd_network *net,
                        const double *r, unsigned long long step,
                        shellbd_error *err)
{
  (void) net;
  (void) r;
  (void) step;
  sampler *smp = data;
  smp->status = take_sample(smp->run, err);
  return smp->status;
}

static int solver_stage(shellbd_protocol *run, const shellbd_stage_spec *s,
                        shellbd_error *err)
{
  if (run->zerot == NULL) {
    shellbd_zerot_params zp;
    shellbd_zerot_params_default(&zp);
    zp.drag = s->drag;
    zp.skin = run->p.skin;
    run->zerot = shellbd_zerot_alloc(run->net, &zp, err);
    if (run->zerot == NULL)
      return err ? err->status : SHELLBD_ESOLVER;
  }
  return shellbd_zerot_steady_state(run->zerot, run->net, run->r, run->tension,
                                    NULL, err);
}

int shellbd_protocol_advance(shellbd_protocol *run,
                             unsigned long long max_steps, shellbd_error *err)
{
  const shellbd_protocol_params *p = &run->p;
  while (max_steps > 0 && run->stage < p->n_stages) {
    const shellbd_stage_spec *s = &p->stage[run->stage];
    if (s->solver) {
      int status = solver_stage(run, s, err);
      if (status != SHELLBD_OK) {
        shellbd_error_prefix(err, "zero-temperature solver stage");
        return status;
      }
      run->stage_step = 1;
      run->steps_done++;
      max_steps--;
    } else {
      unsigned long long left = run->stage_steps[run->stage] - run->stage_step;
      unsigned long long chunk = left < max_steps ? left : max_steps;
      const shellbd_trajectory_params tp = {
        .bd = { run->stage_dt[run->stage], s->drag, s->kT, run->tension },
        .first_step = run->stage_step,
        .steps = chunk,
        .sample_steps = run->sample_steps[run->stage],
        .sample_first = 0
      };
      /* the noise of (stage, step): wherever the run was resumed */
      shellbd_bd_seek(run->bd, SHELLBD_STAGE_PROTOCOL(run->stage),
                      run->stage_step);
      sampler smp = { run, SHELLBD_OK };
      unsigned long long done = 0;
      int status = shellbd_trajectory_run(run->bd, run->net, run->r, &tp,
                                          s->measure ? sample_stage : NULL,
                                          &smp, &done, err);
      run->stage_step += done;
      run->steps_done += done;
      if (status != SHELLBD_OK) {
        if (smp.status == SHELLBD_OK) {  /* the step failed, not a sample */
          char context[64];
          snprintf(context, sizeof context, "stage %s", s->name);
          shellbd_error_prefix(err, context);
        }
        return status;
      }
      max_steps -= chunk;
    }
    if (run->stage_step >= run->stage_steps[run->stage]) {
      run->stage++;
      run->stage_step = 0;
      while (run->stage < p->n_stages && run->stage_steps[run->stage] == 0)
        run->stage++;
    }
  }
  return SHELLBD_OK;
}

int shellbd_protocol_done(const shellbd_protocol *run)
{
  return run->stage >= run->p.n_stages;
}

unsigned long long shellbd_protocol_steps_done(const shellbd_protocol *run)
{
  return run->steps_done;
}

unsigned long long shellbd_protocol_steps_total(const shellbd_protocol *run)
{
  return run->steps_total;
}

const shellbd_protocol_params *shellbd_protocol_params_of(const shellbd_protocol *run)
{
  return &run->p;
}

double shellbd_protocol_stage_dt(const shellbd_protocol *run, size_t k)
{
  return k < run->p.n_stages ? run->stage_dt[k] : run->p.dt;
}

size_t shellbd_protocol_stage(const shellbd_protocol *run)
{
  return run->stage;
}

const double *shellbd_protocol_positions(const shellbd_protocol *run)
{
  return run->r;
}

size_t shellbd_protocol_samples(const shellbd_protocol *run)
{
  return run->samples;
}

const double *shellbd_protocol_series(const shellbd_protocol *run,
                                      int observable)
{
  if (observable < 0 || observable >= SHELLBD_OBS_COUNT || run->series == NULL)
    return NULL;
  return run->series + (size_t) observable * run->sample_capacity;
}

int shellbd_protocol_summary(const shellbd_protocol *run,
                             shellbd_series_stats out[SHELLBD_OBS_COUNT],
                             shellbd_error *err)
{
  if (run->samples < 2)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "protocol: %zu samples; the window needs at least 2",
                             run->samples);
  for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
    if (shellbd_stats_series(shellbd_protocol_series(run, o), run->samples,
                             &out[o]) != SHELLBD_OK)
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "protocol: %s: non-finite sample",
                               shellbd_observe_name(o));
  return SHELLBD_OK;
}

/* ---- checkpoints --------------------------------------------------------- */

/* FNV-1a (64 bits) of the generator's state bytes, written beside them: GSL
 * indexes its state without bounds checks (mt19937's mti), so a corrupted
 * state is refused on reading instead of crashing the resumed run. */
static unsigned long long state_check(const unsigned char *p, size_t n)
{
  unsigned long long h = 14695981039346656037ULL;
  for (size_t k = 0; k < n; k++) {
    h ^= p[k];
    h = (h * 1099511628211ULL) & 0xffffffffffffffffULL;
  }
  return h;
}

int shellbd_protocol_checkpoint_write(const shellbd_protocol *run,
                                      FILE *stream)
{
  size_t n = run->net->n_beads;
  /* a GSL generator's state, or nothing: counter-based noise is a function
   * of (stage, stage_step), which the checkpoint holds anyway */
  gsl_rng *rng = shellbd_bd_rng(run->bd);
  const unsigned char *state = rng != NULL ? gsl_rng_state(rng) : NULL;
  size_t size = rng != NULL ? gsl_rng_size(rng) : 0;
  int failed = 0;
  failed |= fprintf(stream,
                    "# shellbd checkpoint\nformat = shellbd-checkpoint 2\n"
                    "beads = %zu\ntension = %.17g\nseed = %lu\nrng = %s\n"
                    "integrator = %s\n"
                    "stages = %zu\nstage = %zu\nstage_step = %llu\n"
                    "steps_done = %llu\nsamples = %zu\n",
                    n, run->tension, run->seed, run->p.rng,
                    run->p.integrator, run->p.n_stages,
                    run->stage, run->stage_step, run->steps_done,
                    run->samples) < 0;
  /* the names of the [samples] columns (observe.h's table) */
  failed |= fputs("observables =", stream) < 0;
  for (int o = 0; o < SHELLBD_OBS_COUNT && !failed; o++)
    failed |= fprintf(stream, " %s", shellbd_observe_name(o)) < 0;
  failed |= fputc('\n', stream) == EOF;
  if (rng != NULL) {
    failed |= fputs("rng_state = ", stream) < 0;
    for (size_t k = 0; k < size && !failed; k++)
      failed |= fprintf(stream, "%02x", state[k]) < 0;
    failed |= fprintf(stream, "\nrng_state_check = %016llx\n",
                      state_check(state, size)) < 0;
  }
  failed |= fputs("[positions]\n", stream) < 0;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(stream, "%.17g %.17g %.17g\n", run->r[i], run->r[n + i],
                      run->r[2 * n + i]) < 0;
  failed |= fputs("[samples]\n", stream) < 0;
  for (size_t s = 0; s < run->samples && !failed; s++)
    for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
      failed |= fprintf(stream, "%.17g%c",
                        run->series[(size_t) o * run->sample_capacity + s],
                        o + 1 < SHELLBD_OBS_COUNT ? ' ' : '\n') < 0;
  failed |= fputs("[end]\n", stream) < 0;
  return failed || ferror(stream) ? SHELLBD_EIO : SHELLBD_OK;
}

typedef struct {
  FILE *stream;
  const char *name;
  char *line;
  size_t capacity, number;
} line_reader;

static int read_line(line_reader *lr)
{
  ssize_t length = getline(&lr->line, &lr->capacity, lr->stream);
  if (length < 0)
    return 0;
  lr->number++;
  while (length > 0 && (lr->line[length - 1] == '\n' || lr->line[length - 1] == '\r'))
    lr->line[--length] = '\0';
  if (strlen(lr->line) != (size_t) length)
    lr->line[0] = '\0'; /* a NUL byte: refused as a malformed line */
  return 1;
}

static int bad(line_reader *lr, shellbd_error *err, const char *what)
{
  return shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: checkpoint: %s",
                           lr->name, lr->number, what);
}

static int expect_value(line_reader *lr, shellbd_meta *h, const char *key,
                        const char *expected, shellbd_error *err)
{
  const char *value = shellbd_meta_get(h, key);
  if (value == NULL || strcmp(value, expected) != 0)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: checkpoint: %s: expected '%s' (this run), got '%s'",
                             lr->name, key, expected, value ? value : "(none)");
  return SHELLBD_OK;
}

/* Whether line is "key = ..." (spaces around the key allowed). */
static int line_has_key(const char *line, const char *key)
{
  while (isspace((unsigned char) *line))
    line++;
  size_t n = strlen(key);
  if (strncmp(line, key, n) != 0)
    return 0;
  line += n;
  while (isspace((unsigned char) *line))
    line++;
  return *line == '=';
}

/* The checkpoint's observables (value, from line `line`) against this
 * build's table, column by column: the first that differs is named. */
static int expect_observables(const char *value, const char *name, size_t line,
                              shellbd_error *err)
{
  if (value == NULL)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: checkpoint: observables: missing (the names "
                             "of the [samples] columns)", name);
  const char *p = value;
  for (int o = 0;; o++) {
    while (isspace((unsigned char) *p))
      p++;
    const char *end = p;
    while (*end != '\0' && !isspace((unsigned char) *end))
      end++;
    int n = (int) (end - p);
    const char *mine = o < SHELLBD_OBS_COUNT ? shellbd_observe_name(o) : NULL;
    if (n == 0 && mine == NULL)
      return SHELLBD_OK;
    if (mine == NULL || (size_t) n != strlen(mine) || strncmp(p, mine, (size_t) n) != 0)
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: checkpoint: observables: column %d is "
                               "'%.*s', this build's is '%s': the samples are "
                               "of other observables", name, line, o + 1,
                               n > 0 ? n : 6, n > 0 ? p : "(none)",
                               mine != NULL ? mine : "(none)");
    p = end;
  }
}

/* Reads count numbers from the current line into out. */
static int read_numbers(line_reader *lr, double *out, size_t count)
{
  char *p = lr->line;
  for (size_t k = 0; k < count; k++) {
    while (isspace((unsigned char) *p))
      p++;
    char *end = p;
    while (*end != '\0' && !isspace((unsigned char) *end))
      end++;
    char saved = *end;
    *end = '\0';
    int status = shellbd_parse_double(p, &out[k]);
    *end = saved;
    if (status != SHELLBD_OK || end == p)
      return SHELLBD_EFORMAT;
    p = end;
  }
  while (isspace((unsigned char) *p))
    p++;
  return *p == '\0' ? SHELLBD_OK : SHELLBD_EFORMAT;
}

/* The GSL state of a checkpoint: size bytes in 2 size hex digits, checked
 * against check.  *out: malloc'd bytes on success. */
static int read_state(const char *state_hex, const char *check, size_t size,
                      const char *name, unsigned char **out,
                      shellbd_error *err)
{
  if (state_hex == NULL || strlen(state_hex) != 2 * size)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: checkpoint: rng_state: expected %zu hex digits",
                             name, 2 * size);
  unsigned char *state_bytes = malloc(size);
  if (state_bytes == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", name);
  for (size_t k = 0; k < size; k++) {
    unsigned int byte;
    char pair[3] = { state_hex[2 * k], state_hex[2 * k + 1], '\0' };
    if (!isxdigit((unsigned char) pair[0]) || !isxdigit((unsigned char) pair[1])
        || sscanf(pair, "%2x", &byte) != 1) {
      free(state_bytes);
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: checkpoint: rng_state: not hexadecimal", name);
    }
    state_bytes[k] = (unsigned char) byte;
  }
  char *check_end = NULL;
  if (check == NULL || strlen(check) != 16
      || strtoull(check, &check_end, 16) != state_check(state_bytes, size)
      || *check_end != '\0') {
    free(state_bytes);
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: checkpoint: rng_state_check: missing, or "
                             "rng_state is corrupted", name);
  }
  *out = state_bytes;
  return SHELLBD_OK;
}

int shellbd_protocol_checkpoint_read(shellbd_protocol *run, FILE *stream,
                                     const char *name, size_t first_line,
                                     shellbd_error *err)
{
  line_reader lr = { stream, name, NULL, 0, first_line > 0 ? first_line - 1 : 0 };
  shellbd_meta *h = shellbd_meta_alloc();
  size_t n = run->net->n_beads;
  double *r = malloc(3 * n * sizeof *r);
  double *series = run->sample_capacity > 0
                       ? malloc((size_t) SHELLBD_OBS_COUNT * run->sample_capacity * sizeof *series)
                       : NULL;
  int status = SHELLBD_OK;
  if (h == NULL || r == NULL || (run->sample_capacity > 0 && series == NULL)) {
    status = shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", name);
    goto done;
  }
  if (!read_line(&lr) || strcmp(lr.line, "# shellbd checkpoint") != 0) {
    status = bad(&lr, err, "expected '# shellbd checkpoint'");
    goto done;
  }
  size_t observables_line = 0;
  for (;;) {
    if (!read_line(&lr)) {
      status = bad(&lr, err, "unexpected end of file in the header");
      goto done;
    }
    if (strcmp(lr.line, "[positions]") == 0)
      break;
    if (shellbd_meta_parse_line(h, lr.line) != SHELLBD_OK) {
      status = bad(&lr, err, "expected 'key = value'");
      goto done;
    }
    if (line_has_key(lr.line, "observables"))
      observables_line = lr.number;
  }
  char buffer[64];
  snprintf(buffer, sizeof buffer, "%zu", n);
  if ((status = expect_value(&lr, h, "format", "shellbd-checkpoint 2", err))
      || (status = expect_value(&lr, h, "beads", buffer, err)))
    goto done;
  snprintf(buffer, sizeof buffer, "%.17g", run->tension);
  if ((status = expect_value(&lr, h, "tension", buffer, err)))
    goto done;
  snprintf(buffer, sizeof buffer, "%lu", run->seed);
  if ((status = expect_value(&lr, h, "seed", buffer, err))
      || (status = expect_value(&lr, h, "rng", run->p.rng, err)))
    goto done;
  /* absent: a checkpoint written before the step type was recorded, all
   * of them by Euler-Maruyama */
  if (shellbd_meta_get(h, "integrator") != NULL
      || strcmp(run->p.integrator, SHELLBD_INTEGRATOR_DEFAULT) != 0)
    if ((status = expect_value(&lr, h, "integrator", run->p.integrator,
                               err)))
      goto done;
  snprintf(buffer, sizeof buffer, "%zu", run->p.n_stages);
  if ((status = expect_value(&lr, h, "stages", buffer, err))
      || (status = expect_observables(shellbd_meta_get(h, "observables"), name,
                                      observables_line, err)))
    goto done;
  size_t stage, samples;
  unsigned long stage_step, steps_done;
  const char *state_hex = shellbd_meta_get(h, "rng_state");
  int counters_ok =
      shellbd_parse_size(shellbd_meta_get(h, "stage"), &stage) == SHELLBD_OK
      && shellbd_parse_ulong(shellbd_meta_get(h, "stage_step"), &stage_step) == SHELLBD_OK
      && shellbd_parse_ulong(shellbd_meta_get(h, "steps_done"), &steps_done) == SHELLBD_OK
      && shellbd_parse_size(shellbd_meta_get(h, "samples"), &samples) == SHELLBD_OK;
  if (!counters_ok || stage > run->p.n_stages || samples > run->sample_capacity
      || steps_done > run->steps_total
      || (stage < run->p.n_stages && stage_step > run->stage_steps[stage])) {
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: checkpoint: stage, stage_step, steps_done or samples out of range",
                               name);
    goto done;
  }
  /* steps_done and samples follow from (stage, stage_step) in this run's
   * schedule (shellbd_protocol_advance): a checkpoint whose counters
   * disagree would run past its end or average the wrong samples */
  unsigned long long expected_done = stage_step;
  size_t expected_samples = 0;
  for (size_t k = 0; k <= stage && k < run->p.n_stages; k++) {
    const shellbd_stage_spec *sk = &run->p.stage[k];
    unsigned long long steps = k < stage ? run->stage_steps[k] : stage_step;
    if (k < stage)
      expected_done += run->stage_steps[k];
    if (sk->measure && !sk->solver)
      expected_samples += (size_t) (steps / run->sample_steps[k]);
  }
  if (steps_done != expected_done || samples != expected_samples
      || (stage == run->p.n_stages && stage_step != 0)) {
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: checkpoint: steps_done and samples do not "
                               "match stage %zu, stage_step %lu", name, stage,
                               stage_step);
    goto done;
  }
  gsl_rng *rng = shellbd_bd_rng(run->bd);
  size_t size = rng != NULL ? gsl_rng_size(rng) : 0;
  unsigned char *state_bytes = NULL;
  if (rng == NULL) {
    if (state_hex != NULL || shellbd_meta_get(h, "rng_state_check") != NULL) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s: checkpoint: rng_state: unexpected for "
                                 "the counter-based generator %s", name,
                                 run->p.rng);
      goto done;
    }
  } else if ((status = read_state(state_hex, shellbd_meta_get(h, "rng_state_check"),
                                  size, name, &state_bytes, err)) != SHELLBD_OK)
    goto done;
  for (size_t i = 0; i < n; i++) {
    double xyz[3];
    if (!read_line(&lr) || read_numbers(&lr, xyz, 3) != SHELLBD_OK) {
      free(state_bytes);
      status = bad(&lr, err, "positions: expected 'x y z'");
      goto done;
    }
    r[i] = xyz[0];
    r[n + i] = xyz[1];
    r[2 * n + i] = xyz[2];
  }
  if (!read_line(&lr) || strcmp(lr.line, "[samples]") != 0) {
    free(state_bytes);
    status = bad(&lr, err, "expected '[samples]'");
    goto done;
  }
  for (size_t s = 0; s < samples; s++) {
    double values[SHELLBD_OBS_COUNT];
    if (!read_line(&lr) || read_numbers(&lr, values, SHELLBD_OBS_COUNT) != SHELLBD_OK) {
      free(state_bytes);
      char what[64];
      snprintf(what, sizeof what, "samples: expected %d numbers", SHELLBD_OBS_COUNT);
      status = bad(&lr, err, what);
      goto done;
    }
    for (int o = 0; o < SHELLBD_OBS_COUNT; o++)
      series[(size_t) o * run->sample_capacity + s] = values[o];
  }
  if (!read_line(&lr) || strcmp(lr.line, "[end]") != 0) {
    free(state_bytes);
    status = bad(&lr, err, "expected '[end]'");
    goto done;
  }
  /* everything read: commit to the run */
  if (rng != NULL)
    memcpy(gsl_rng_state(rng), state_bytes, size);
  free(state_bytes);
  memcpy(run->r, r, 3 * n * sizeof *r);
  if (samples > 0)
    memcpy(run->series, series,
           (size_t) SHELLBD_OBS_COUNT * run->sample_capacity * sizeof *series);
  run->samples = samples;
  run->stage = stage;
  run->stage_step = stage_step;
  run->steps_done = steps_done;
done:
  free(lr.line);
  shellbd_meta_free(h);
  free(r);
  free(series);
  return status;
}
