/* shellbd/trajectory.h: the sampled Brownian-dynamics loop, the one time
 * loop of the library.  It takes steps of Eq. 2 with shellbd_bd_step
 * (Euler-Maruyama, bd.h),
 *   r <- r + (f(r) / zeta) dt + sqrt(2 kT dt / zeta) xi,
 * and hands the state to a sample callback every sample_steps steps.  What
 * a sample measures (observe.h, forces.h) is the caller's: `shellbd run`
 * and `demo` record the observables and the energy, the staged protocol
 * (protocol.h) its series, the verification programs and the examples
 * their own quantities.
 *
 * Steps are counted from the start of a segment (a run, or one stage of
 * the protocol): the state after `step` steps of the segment is a sample
 * when step is a multiple of sample_steps.  A segment done in pieces (the
 * protocol's advance, resumed runs) passes the steps already taken as
 * first_step, so the samples fall where they would in one piece.  The loop
 * draws nothing itself and never seeks the noise counter: the caller
 * positions the workspace (shellbd_bd_seek) before the first step. */
#ifndef SHELLBD_TRAJECTORY_H
#define SHELLBD_TRAJECTORY_H

#include "shellbd/bd.h"
#include "shellbd/network.h"
#include "shellbd/status.h"

/* Called with the state r (3N, read-only) after `step` steps of the
 * segment.  Returns SHELLBD_OK to go on; any other status stops the loop
 * and is returned by shellbd_trajectory_run (fill err with its message). */
typedef int (*shellbd_trajectory_sample_fn)(void *data,
                                            const shellbd_network *net,
                                            const double *r,
                                            unsigned long long step,
                                            shellbd_error *err);

typedef struct {
  shellbd_bd_params bd;            /* dt, drag, kT, tension of every step */
  unsigned long long first_step;   /* steps of the segment already taken */
  unsigned long long steps;        /* steps to take now */
  unsigned long long sample_steps; /* steps between samples (>= 1) */
  int sample_first;                /* 1: the starting state (step
                                      first_step) is a sample too, when a
                                      multiple of sample_steps */
} shellbd_trajectory_params;

/* Integrates r (3N, updated in place) for p->steps steps of bd, calling
 * on_sample (NULL: no samples) with data at every state whose step
 * (first_step + steps taken) is a multiple of p->sample_steps: after each
 * step, and before the first when p->sample_first.  *steps_done (may be
 * NULL) receives the steps taken, also on failure.  Returns SHELLBD_OK,
 * SHELLBD_EINVAL for sample_steps = 0, the step's status (SHELLBD_EBLOWUP
 * with bd.h's message; r is then the state before the failed step) or the
 * callback's. */
int shellbd_trajectory_run(shellbd_bd *bd, const shellbd_network *net,
                           double *r, const shellbd_trajectory_params *p,
                           shellbd_trajectory_sample_fn on_sample, void *data,
                           unsigned long long *steps_done,
                           shellbd_error *err);

/* The whole number of steps of dt closest to duration (tau), at least
 * minimum, into *steps: floor(duration / dt + 1/2).  SHELLBD_EINVAL when
 * that exceeds 2^53 (beyond it consecutive counts are no longer distinct
 * doubles, so step * dt would stop naming the sample times) or when the
 * count is 0 (duration shorter than half a step); *steps is then left as
 * it was. */
int shellbd_trajectory_steps(double duration, double dt,
                             unsigned long long minimum,
                             unsigned long long *steps, shellbd_error *err);

/* Samples a segment of `steps` steps from step 0 with sample_first yields:
 * steps / sample_steps + 1 (0 for sample_steps = 0). */
unsigned long long shellbd_trajectory_sample_count(unsigned long long steps,
                                                   unsigned long long sample_steps);

#endif
