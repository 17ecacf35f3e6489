/* shellbd/sweep.h: a study as a list of independent tasks (Methods: each
 * curve is >= 11 shells x many tensions x the staged protocol).
 *
 * A plan is the Cartesian product of parameter lists (beads or surface
 * density, radius, k_bond, kT) times `shells` independent shells; for each
 * (point, shell) the tensions are run either independently (each from the
 * freshly built shell, as in the paper) or as a path that continues from the
 * previous tension's final state (up, or up then down: hysteresis, Fig. 2C).
 *
 * Task = (point, shell, chain of tensions); independent mode has one chain
 * per tension.  Every seed is derived from (master seed, task key) by
 * shellbd_seed_derive, never from consecutive integers:
 *   build seed  = derive(master, "build/<point>/shell=<s>")
 *   run seed    = derive(master, "run/<point>/shell=<s>/force=<F>/<dir>")
 * with <point> = "N=<N>/R=<R>/kbond=<k>/kT=<kT>/preset=<name>" (%.17g).
 * With `nucleus` set every shell is built as a nucleus (polymer.h) with the
 * plan's polymer parameters and the point's shell parameters; the seeds are
 * those of the empty shell of the same point and shell (a filled and an
 * empty study of one master seed are paired shell by shell: the same
 * placement draws, docs/nucleus.md), and the task's `interior` ("empty", or
 * "nucleus-<digest of every nucleus parameter>") is recorded in every file
 * of the work directory and checked whenever one is read, so that filled
 * and empty shells never mix in a resumed or merged study.
 * A task's results are files in the work directory, written atomically as
 * each tension finishes, so a rerun skips finished work and the merged result
 * is the same bit for bit however the tasks were distributed (one process,
 * J processes, slices on a cluster, MPI ranks) or interrupted and resumed.
 * Layout and formats: docs/protocol.md. */
#ifndef SHELLBD_SWEEP_H
#define SHELLBD_SWEEP_H

#include <signal.h>
#include <stdint.h>
#include "shellbd/build.h"
#include "shellbd/polymer.h"
#include "shellbd/protocol.h"
#include "shellbd/status.h"

#define SHELLBD_SWEEP_MAX_VALUES 64

enum { SHELLBD_PATH_INDEPENDENT = 0, SHELLBD_PATH_UP = 1, SHELLBD_PATH_UP_DOWN = 2 };

typedef struct {
  size_t n_beads, n_radius, n_kbond, n_kT, n_forces;
  size_t beads[SHELLBD_SWEEP_MAX_VALUES];   /* ignored when density > 0 */
  double radius[SHELLBD_SWEEP_MAX_VALUES];
  double kbond[SHELLBD_SWEEP_MAX_VALUES];
  double kT[SHELLBD_SWEEP_MAX_VALUES];
  double forces[SHELLBD_SWEEP_MAX_VALUES];  /* sorted ascending, 0 first */
  double density;          /* > 0: N = round(density R^2) (sigma, Fig. 1) */
  size_t shells;           /* independent shells per point (11) */
  uint64_t master_seed;
  int path;                /* SHELLBD_PATH_* */
  shellbd_build_params build;   /* beads, radius, k_bond, seed overridden */
  shellbd_protocol_spec spec;   /* kT overridden per point */
  double dt, sample_every, skin;
  /* textbook time (spec.textbook_time; protocol.h): the step's bounds */
  double textbook_dt, textbook_drift;
  char rng[32];
  char integrator[32];     /* step type (integrator.h; the library's name) */
  int nucleus;                     /* 1: every shell a nucleus (polymer.h) */
  shellbd_polymer_params polymer;  /* used when nucleus; polymer.shell is
                                      ignored (the shell's parameters are
                                      build and the lists above) */
} shellbd_sweep_plan;

/* Defaults: one point (N = 250, R = sqrt(250/20), k_bond 100, kT 1e-3),
 * forces {0}, 11 shells, master seed 1, independent tensions, the paper's
 * protocol (protocol.h). */
void shellbd_sweep_plan_default(shellbd_sweep_plan *plan);
/* Sorts the forces, adds F = 0 when missing (strain needs L(0)), and checks
 * every value; SHELLBD_EINVAL naming the field. */
int shellbd_sweep_plan_finish(shellbd_sweep_plan *plan, shellbd_error *err);

/* The interior of every shell of plan: "empty", or "nucleus-" and 16 hex
 * digits of a 64-bit FNV-1a/SplitMix64 digest (rng.h's
 * shellbd_seed_derive) of the plan's "nucleus.*" keys
 * (shellbd_nucleus_params_record).  SHELLBD_ENOMEM. */
int shellbd_sweep_interior(const shellbd_sweep_plan *plan, char *buffer,
                           size_t size);

/* Writes/reads the plan as "key = value" lines (docs/protocol.md); a plan
 * without the key "nucleus" (written before it existed) is empty-shelled. */
int shellbd_sweep_plan_save(const char *path, const shellbd_sweep_plan *plan,
                            const char *command, shellbd_error *err);
int shellbd_sweep_plan_load(const char *path, shellbd_sweep_plan *plan,
                            shellbd_error *err);

size_t shellbd_sweep_points(const shellbd_sweep_plan *plan);
size_t shellbd_sweep_tasks(const shellbd_sweep_plan *plan);
/* Tensions run by one task (1 when independent; n_forces, or 2 n_forces - 1
 * for up-down). */
size_t shellbd_sweep_task_length(const shellbd_sweep_plan *plan);

/* What a task is. */
typedef struct {
  size_t index, point, shell;
  size_t beads;
  double radius, kbond, kT;
  size_t first_force;      /* independent mode: the force's index */
  char point_key[200];
  char interior[40];       /* "empty" or "nucleus-<16 hex digits>" */
} shellbd_sweep_task;
int shellbd_sweep_task_describe(const shellbd_sweep_plan *plan, size_t index,
                                shellbd_sweep_task *task);
/* The protocol of a task (its point's kT, the plan's dt, sampling, skin,
 * textbook step and generator); continuing: a tension reached from the
 * previous one on a path, which repeats only the finite-T stage and the
 * window. */
int shellbd_sweep_protocol(const shellbd_sweep_plan *plan,
                           const shellbd_sweep_task *task, int continuing,
                           shellbd_protocol_params *pp, shellbd_error *err);

/* Progress and stop control between chunks of steps. */
typedef struct {
  const volatile sig_atomic_t *stop;   /* nonzero: checkpoint and stop */
  double checkpoint_seconds;           /* wall time between checkpoints */
  /* called after each chunk with the steps done and in all for the task */
  void (*progress)(void *context, size_t task, unsigned long long done,
                   unsigned long long total);
  void *context;
} shellbd_sweep_control;

/* SHELLBD_OK, or SHELLBD_EINTR-like SHELLBD_ESTOPPED when *stop was set
 * (a checkpoint was written). */
#define SHELLBD_ESTOPPED 100

/* Runs task `index` of plan in workdir: builds (or reads) its shell, resumes
 * from its checkpoint if there is one, skips the tensions whose results
 * exist, and writes each result as it finishes. */
int shellbd_sweep_run_task(const shellbd_sweep_plan *plan, const char *workdir,
                           size_t index, const shellbd_sweep_control *control,
                           shellbd_error *err);
/* 1 when every result of the task is in workdir. */
int shellbd_sweep_task_finished(const shellbd_sweep_plan *plan,
                                const char *workdir, size_t index);

/* Reads every task's results from the work directories (a result may be in
 * any of them) and writes the curve (one row per point, tension and
 * direction) and the per-shell table.  SHELLBD_EINVAL naming the first
 * missing task when the study is incomplete. */
int shellbd_sweep_merge(const shellbd_sweep_plan *plan, const char *const *workdirs,
                        size_t n_workdirs, const char *curve_path,
                        const char *shells_path, const char *command,
                        shellbd_error *err);

#endif
