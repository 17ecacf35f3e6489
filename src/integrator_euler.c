/* integrator_euler.c: the Euler-Maruyama step type (shellbd/integrator.h).
 *
 * Kloeden & Platen, Numerical Solution of Stochastic Differential
 * Equations (Springer 1992), sec. 9.1 and 14.1: weak order 1.  One force
 * evaluation, at the start of the step; Eq. 2 in one line:
 *   r(t + dt) = r(t) + f(r(t)) dt / zeta + sqrt(2 kT dt / zeta) xi. */
#include "shellbd/integrator.h"

static void euler_stage(unsigned k, size_t n3, const double *start,
                        const double *const *force, const double *xi,
                        double mobility_dt, double noise, double *r)
{
  (void) k;
  const double *f = force[0];
  if (xi != NULL)
    for (size_t j = 0; j < n3; j++)
      r[j] = start[j] + f[j] * mobility_dt + noise * xi[j];
  else
    for (size_t j = 0; j < n3; j++)
      r[j] = start[j] + f[j] * mobility_dt;
}

static const shellbd_integrator_type euler_type = {
  .name = "euler-maruyama",
  .reference = "Kloeden & Platen (1992) sec. 14.1: weak order 1",
  .stages = 1,
  .stage = euler_stage,
};

const shellbd_integrator_type *const shellbd_integrator_euler_maruyama =
    &euler_type;
