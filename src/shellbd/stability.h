/* shellbd/stability.h: the time step above which the Euler-Maruyama step of
 * bd.h is unstable for the stiffest bead, checked before a run starts.
 *
 * The bound (derivation in stability.c and docs/robustness.md):
 *   dt_max = 2 zeta / k_eff,   k_eff = max_i ( sum_{bonds b of i} k_b
 *                                             + sum_{j in contact} k_ij ),
 * the contacts being the pairs closer than their contact distance c_ij in
 * the state given (Eq. 1 acts on them now).  A step above dt_max makes the
 * stiffest bead overshoot its equilibrium by more than it started from,
 * and the run diverges (bd.h then stops it with SHELLBD_EBLOWUP).  The
 * bound is the frozen-neighbour one: collective modes can be up to twice
 * as stiff (Gershgorin), so a dt just below it may still diverge; the
 * blow-up check of bd.h catches that. */
#ifndef SHELLBD_STABILITY_H
#define SHELLBD_STABILITY_H

#include <stddef.h>
#include "shellbd/network.h"
#include "shellbd/status.h"

typedef struct {
  double k_eff;     /* f0/a: the largest sum of stiffnesses on one bead */
  size_t bead;      /* the bead it acts on (the lowest index on ties);
                       SIZE_MAX for an estimate */
  size_t bonds;     /* its bonds ... */
  size_t contacts;  /* ... and its current contacts */
  double dt_max;    /* 2 zeta / k_eff, tau; INFINITY when k_eff = 0 */
} shellbd_stability;

/* The bound for net at positions r (3N; NULL: the network's own) under drag
 * zeta.  Allocates a neighbour list for the contacts (a set-up check, not
 * for inner loops).  SHELLBD_EINVAL for drag <= 0 or non-finite,
 * SHELLBD_EBLOWUP for a non-finite coordinate, SHELLBD_ENOMEM. */
int shellbd_stability_bound(const shellbd_network *net, const double *r,
                            double drag, shellbd_stability *out,
                            shellbd_error *err);

/* SHELLBD_OK when dt <= s->dt_max, else SHELLBD_EINVAL with the message
 * "dt = <dt> is above the Euler stability bound 2 zeta/k_eff = <bound>
 * (zeta = <drag>, k_eff = <k> f0/a on bead <i>: <b> bonds, <c>
 * contacts)" ("per bead, estimated: ..." for an estimate).  what prefixes the message (e.g. "--dt"); may be NULL. */
int shellbd_stability_check(const shellbd_stability *s, double dt,
                            double drag, const char *what,
                            shellbd_error *err);

/* The bound before a shell exists (a sweep's plan): each bead with z_max
 * bonds of k_bond (build.h never bonds beyond z_max; the rare connectivity
 * bond aside) and in contact with z_max beads of k_exc (a built shell's
 * beads overlap their bonded neighbours: 7 bonds + 7 contacts, or 8 + 6,
 * at most in four shells of N = 250 against the 8 + 8 assumed here).
 * Returns dt_max (tau) and fills *out when not NULL, with bead = SIZE_MAX
 * (no particular bead). */
double shellbd_stability_estimate(int z_max, double k_bond, double k_exc,
                                  double drag, shellbd_stability *out);

#endif
