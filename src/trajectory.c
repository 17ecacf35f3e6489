/* trajectory.c: the sampled Brownian-dynamics loop (shellbd/trajectory.h):
 * Euler-Maruyama steps of Eq. 2 (shellbd_bd_step), a sample callback every
 * sample_steps steps.  The steps and the samples alternate in one fixed
 * order (sample, step, sample, ...), so a trajectory's bits depend only on
 * the workspace's noise and the parameters, never on the caller. */
#include <math.h>

#include "shellbd/trajectory.h"

int shellbd_trajectory_steps(double duration, double dt,
                             unsigned long long minimum,
                             unsigned long long *steps, shellbd_error *err)
{
  const double largest = 9007199254740992.0;   /* 2^53 */
  double count = floor(duration / dt + 0.5);
  if (!(count <= largest))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%g / dt = %g steps is too many", duration,
                             duration / dt);
  if (count < (double) minimum)
    count = (double) minimum;
  if (count < 1.0)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%g is shorter than half a time step (dt = %g)",
                             duration, dt);
  *steps = (unsigned long long) count;
  return SHELLBD_OK;
}

unsigned long long shellbd_trajectory_sample_count(unsigned long long steps,
                                                   unsigned long long sample_steps)
{
  return sample_steps == 0 ? 0 : steps / sample_steps + 1;
}

int shellbd_trajectory_run(shellbd_bd *bd, const shellbd_network *net,
                           double *r, const shellbd_trajectory_params *p,
                           shellbd_trajectory_sample_fn on_sample, void *data,
                           unsigned long long *steps_done,
                           shellbd_error *err)
{
  unsigned long long done = 0;
  if (steps_done != NULL)
    *steps_done = 0;
  if (p->sample_steps == 0)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "trajectory: sample_steps must be >= 1");
  int status = SHELLBD_OK;
  if (on_sample != NULL && p->sample_first
      && p->first_step % p->sample_steps == 0)
    status = on_sample(data, net, r, p->first_step, err);
  while (status == SHELLBD_OK && done < p->steps) {
    status = shellbd_bd_step(bd, net, r, &p->bd, err);
    if (status != SHELLBD_OK)
      break;
    done++;
    unsigned long long step = p->first_step + done;
    if (on_sample != NULL && step % p->sample_steps == 0)
      status = on_sample(data, net, r, step, err);
  }
  if (steps_done != NULL)
    *steps_done = done;
  return status;
}
