/* shellbd/protocol.h: the paper's staged protocol for one shell at one
 * tension (Methods): after construction, a zero-temperature stage
 * (tau_2 = 1000, its own drag; or the SUNDIALS steady state), optionally a
 * transient at another temperature (the hysteresis runs of Fig. 2C), the
 * finite-temperature stage (tau_sim >= 7500 at kT and its drag), then the
 * measurement window, over which the observables are sampled every
 * sample_every and time-averaged with block-averaging errors (stats.h).
 *
 * A protocol is a list of stages, each with its own duration, textbook drag
 * and kT (preset.h maps the paper's and the authors' code's conventions onto
 * them), integrated by shellbd_bd_step.  The run object is advanced in
 * chunks of steps (GSL style: alloc / advance / done), so that a driver can
 * report progress, checkpoint and stop between chunks.  A checkpoint holds
 * the positions, the stage and step counters, the samples under the names of
 * their observables (observe.h's table) and, for a GSL generator, its state
 * (counter-based noise needs none): a run restored from it continues bit for
 * bit as if it had never stopped. */
#ifndef SHELLBD_PROTOCOL_H
#define SHELLBD_PROTOCOL_H

#include <stdio.h>
#include "shellbd/network.h"
#include "shellbd/observe.h"
#include "shellbd/stats.h"
#include "shellbd/status.h"

#define SHELLBD_MAX_STAGES 8

/* A stage: `duration` of Euler-Maruyama at (drag, kT); with `solver` set the
 * stage is the T = 0 steady state of zerot.h instead (duration ignored). */
typedef struct {
  char name[16];
  double duration;  /* tau */
  double drag;      /* zeta */
  double kT;        /* f0 a */
  int measure;      /* sample the observables during this stage */
  int solver;
  /* textbook time (docs/protocol.md): the stage was given at a drag zeta
   * and is integrated at drag 1 in t' = t / zeta (duration and drag above
   * are already t' and 1; time_scale = 1 / zeta); its step is chosen at
   * allocation from textbook_dt and textbook_drift of the protocol.  Euler-
   * Maruyama depends on dt / zeta only: the same process, a coarser step. */
  int textbook;
  double time_scale;
} shellbd_stage_spec;

typedef struct {
  size_t n_stages;
  shellbd_stage_spec stage[SHELLBD_MAX_STAGES];
  double dt;            /* tau (5e-4) */
  double sample_every;  /* tau between samples in measured stages (1.0) */
  double skin;          /* neighbour-list skin, a (SHELLBD_SKIN_AUTO) */
  char rng[32];         /* generator (noise.h; SHELLBD_NOISE_DEFAULT) */
  char integrator[32];  /* step type of every BD stage (integrator.h:
                           the library's, by name; SHELLBD_INTEGRATOR_DEFAULT) */
  /* the step of textbook stages: the largest dt' <= textbook_dt with
   * |F| dt' <= textbook_drift that divides the stage's sampling interval */
  double textbook_dt;     /* tau' (5e-4, the zero stage's dt at drag 1) */
  double textbook_drift;  /* a (0.05: a tenth of the a/2 step guard) */
} shellbd_protocol_params;

/* The step of a textbook stage for tension F and a sampling interval
 * (tau'): interval / m, m = ceil(interval / min(textbook_dt,
 * textbook_drift / |F|)). */
double shellbd_protocol_textbook_step(const shellbd_protocol_params *p,
                                      double tension, double interval);
/* The step (dt, tau or a textbook stage's tau') and the steps between two
 * samples of stage k at tension F, as a run of p takes them; a measured
 * stage of duration d holds llround(d / dt) / sample_steps samples. */
void shellbd_protocol_stage_steps(const shellbd_protocol_params *p,
                                  size_t k, double tension, double *dt,
                                  unsigned long long *sample_steps);


/* The standard protocol: zero stage (tau_zero at the preset's zero stage;
 * omitted when tau_zero = 0 and solver is 0; the SUNDIALS steady state when
 * solver is 1), optional transient (tau_transient > 0 at kT_transient with
 * the preset's mapping), the finite-T stage (tau_sim) and the measured
 * window (window), both at the preset's finite-T stage for kT.  drag_zero
 * and drag override the preset's drags when > 0.  Under authors-code the
 * zero stage (Euler or solver) is omitted unless the initial kT is below
 * 0.5 (main.cpp:310), and its noise is that of the initial kT.  With
 * textbook_time every Euler stage of drag zeta != 1 becomes a textbook
 * stage (shellbd_stage_spec). */
typedef struct {
  int preset;
  double kT;
  double tau_zero, tau_sim, window;
  double drag_zero, drag;        /* 0: from the preset */
  double kT_zero;                /* < 0: from the preset */
  int zero_solver;
  double tau_transient, kT_transient;
  int textbook_time;             /* integrate drag != 1 stages at drag 1 */
} shellbd_protocol_spec;

/* The temperature the authors' code is started at: kT_transient when there
 * is a transient (its -y; the final kT is its -j), else kT.  Its build
 * mobility and whether it runs the low-temperature stage follow it. */
double shellbd_protocol_spec_initial_kT(const shellbd_protocol_spec *s);

/* The paper's values: tau_zero 1000, tau_sim 7500, window 2500 (the
 * authors' production length 10^4 after the stages), kT 1e-3. */
void shellbd_protocol_spec_default(shellbd_protocol_spec *s);
int shellbd_protocol_params_from_spec(const shellbd_protocol_spec *s,
                                      shellbd_protocol_params *p,
                                      shellbd_error *err);
void shellbd_protocol_params_init(shellbd_protocol_params *p);
int shellbd_protocol_params_check(const shellbd_protocol_params *p,
                                  shellbd_error *err);
/* The skin a run of p uses: p->skin, or for SHELLBD_SKIN_AUTO the largest
 * shellbd_bd_skin_auto over its Euler stages. */
double shellbd_protocol_params_skin(const shellbd_protocol_params *p);

typedef struct shellbd_protocol shellbd_protocol;

/* A run of p for net from positions r0 (3N; NULL: the network's own) at
 * pole tension F, the generator seeded with seed.  Stage k's step s draws
 * the noise of counter (stage SHELLBD_STAGE_PROTOCOL(k), step s) under a
 * counter-based generator (streams.h).  net must outlive it. */
shellbd_protocol *shellbd_protocol_alloc(const shellbd_network *net,
                                         const double *r0,
                                         const shellbd_protocol_params *p,
                                         double tension, unsigned long seed,
                                         shellbd_error *err);
void shellbd_protocol_free(shellbd_protocol *run);

/* Advances by at most max_steps Euler steps (a solver stage counts as one
 * step).  SHELLBD_EBLOWUP (with step and bead), or a solver status, stops
 * the run; the positions are then the last good state. */
int shellbd_protocol_advance(shellbd_protocol *run,
                             unsigned long long max_steps, shellbd_error *err);
int shellbd_protocol_done(const shellbd_protocol *run);
/* Steps done and in all (solver stages count one). */
unsigned long long shellbd_protocol_steps_done(const shellbd_protocol *run);
unsigned long long shellbd_protocol_steps_total(const shellbd_protocol *run);
/* The run's parameters. */
const shellbd_protocol_params *shellbd_protocol_params_of(const shellbd_protocol *run);
/* The Euler step of stage k (the protocol's dt, or a textbook stage's). */
double shellbd_protocol_stage_dt(const shellbd_protocol *run, size_t k);
/* The current stage's index (n_stages when done). */
size_t shellbd_protocol_stage(const shellbd_protocol *run);
const double *shellbd_protocol_positions(const shellbd_protocol *run);

/* Samples taken so far, and the series of one observable (every row of
 * observe.h's table, SHELLBD_OBS_<ID>). */
size_t shellbd_protocol_samples(const shellbd_protocol *run);
const double *shellbd_protocol_series(const shellbd_protocol *run,
                                      int observable);
/* Time average of every observable over the samples (stats.h). */
int shellbd_protocol_summary(const shellbd_protocol *run,
                             shellbd_series_stats out[SHELLBD_OBS_COUNT],
                             shellbd_error *err);

/* The full state as text (positions and samples with %.17g, a GSL
 * generator's state in hex): see docs/formats.md, "Checkpoints". */
int shellbd_protocol_checkpoint_write(const shellbd_protocol *run,
                                      FILE *stream);
/* Restores a checkpoint into run, which must have been allocated with the
 * same network, parameters, tension and seed, by a build of the same
 * observables (checked: a mismatch is SHELLBD_EFORMAT naming the field).
 * Messages name the file `name` and its lines, the checkpoint's first line
 * ("# shellbd checkpoint") being line first_line of it (1 for a file of its
 * own, more when the checkpoint follows lines of the caller's). */
int shellbd_protocol_checkpoint_read(shellbd_protocol *run, FILE *stream,
                                     const char *name, size_t first_line,
                                     shellbd_error *err);

#endif
