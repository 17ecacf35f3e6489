/* stability.c: the Euler stability bound of the BD step
 * (shellbd/stability.h).
 *
 * Derivation.  At T = 0 the step of bd.h is explicit Euler on the gradient
 * flow zeta dr/dt = -grad U.  Near a configuration r*, with r = r* + e,
 *   e <- (I - (dt / zeta) H) e,   H = the Hessian of U at r*,
 * so a mode of stiffness lambda (an eigenvalue of H) is multiplied by
 * (1 - dt lambda / zeta) every step: it decays only when
 * |1 - dt lambda / zeta| < 1, i.e. dt < 2 zeta / lambda, and for
 * dt > 2 zeta / lambda it grows by more than a factor 1 per step, i.e.
 * exponentially (the noise at kT > 0 seeds it at once).
 *
 * Stiffness of one bead.  Hold bead i's neighbours fixed: its 3x3 block of
 * H is H_ii = sum_s K_s over the springs s acting on it, each harmonic
 * spring of stiffness k at rest length contributing k u u^T (forces.h;
 * hessian.h gives the general block (k - t) u u^T + t I, t = k (d - l)/d,
 * whose largest eigenvalue is still k for a stretched spring, t < k).  The
 * largest eigenvalue of H_ii is at most sum_s k_s = k_eff,i, with equality
 * when the springs are collinear (a bead pulled along the axis of the
 * shell, a pole).  The springs on bead i are its bonds (stiffness k_b) and
 * the pairs in contact (Eq. 1: stiffness k_ij while d < c_ij; they switch
 * on and off as beads move, so only the current ones can be counted here).
 * Hence the bound of the stiffest bead,
 *   dt_max = 2 zeta / max_i k_eff,i.
 * Above it the stiffest bead's own oscillation grows (exactly so for
 * collinear springs): such a dt is refused before the run.  Collective
 * modes are stiffer: by Gershgorin's theorem lambda_max(H) <= 2 max_i
 * k_eff,i (each off-diagonal block of a spring has norm k), and a dimer
 * reaches it (lambda = 2k, k_eff = k), so the true limit lies in
 * [dt_max / 2, dt_max] for springs at rest; a run between the two is
 * stopped by the blow-up check of bd.h instead of refused. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "shellbd/forces.h"
#include "shellbd/neighbours.h"
#include "shellbd/stability.h"
#include "pair.h"

int shellbd_stability_bound(const shellbd_network *net, const double *r,
                            double drag, shellbd_stability *out,
                            shellbd_error *err)
{
  if (!(drag > 0) || !isfinite(drag))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "stability: drag must be > 0, got %g", drag);
  const size_t n = net->n_beads;
  if (r == NULL)
    r = net->r;
  for (size_t k = 0; k < 3 * n; k++)
    if (!isfinite(r[k]))
      return shellbd_error_set(err, SHELLBD_EBLOWUP,
                               "stability: bead %zu: non-finite coordinate",
                               k % n);
  double *k_eff = calloc(n, sizeof *k_eff);
  size_t *bonds = calloc(n, sizeof *bonds);
  size_t *contacts = calloc(n, sizeof *contacts);
  shellbd_error nl_err = { 0 };
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.0, &nl_err);
  int status = SHELLBD_OK;
  if (nl == NULL)
    status = shellbd_error_set(err, nl_err.status, "stability: %s",
                               nl_err.message);
  else if (k_eff == NULL || bonds == NULL || contacts == NULL)
    status = shellbd_error_set(err, SHELLBD_ENOMEM,
                               "stability: %zu beads: out of memory", n);
  if (status == SHELLBD_OK) {
    status = shellbd_neighbours_update(nl, r);
    if (status != SHELLBD_OK)
      shellbd_error_set(err, status, "stability: contacts: %s",
                        shellbd_strerror(status));
  }
  if (status == SHELLBD_OK) {
    for (size_t b = 0; b < net->n_bonds; b++) {
      size_t i = net->bond_i[b], j = net->bond_j[b];
      k_eff[i] += net->stiffness[b];
      k_eff[j] += net->stiffness[b];
      bonds[i]++;
      bonds[j]++;
    }
    /* The list holds every pair within the largest contact distance; keep
     * those inside their own c_ij (the one-sided limit of forces.h: a pair
     * exactly at contact exerts nothing). */
    const size_t count = shellbd_neighbours_count(nl);
    const size_t *first = shellbd_neighbours_first(nl);
    const size_t *second = shellbd_neighbours_second(nl);
    shellbd_pair_table table;
    shellbd_pair_table_fill(net, &table);
    for (size_t p = 0; p < count; p++) {
      size_t i = first[p], j = second[p];
      int si = net->species[i], sj = net->species[j];
      double k = table.k[si][sj], c = table.contact[si][sj];
      double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
             dz = r[2 * n + i] - r[2 * n + j];
      /* finite positions (checked above): the test is d < c */
      if (k > 0 && shellbd_pair_in_contact(dx * dx + dy * dy + dz * dz, c)) {
        k_eff[i] += shellbd_pair_curvature(k);
        k_eff[j] += shellbd_pair_curvature(k);
        contacts[i]++;
        contacts[j]++;
      }
    }
    shellbd_stability s = { 0.0, 0, bonds[0], contacts[0], INFINITY };
    s.k_eff = k_eff[0];
    for (size_t i = 1; i < n; i++)
      if (k_eff[i] > s.k_eff) {
        s.k_eff = k_eff[i];
        s.bead = i;
        s.bonds = bonds[i];
        s.contacts = contacts[i];
      }
    s.dt_max = s.k_eff > 0 ? 2.0 * drag / s.k_eff : INFINITY;
    *out = s;
  }
  shellbd_neighbours_free(nl);
  free(contacts);
  free(bonds);
  free(k_eff);
  return status;
}

int shellbd_stability_check(const shellbd_stability *s, double dt,
                            double drag, const char *what,
                            shellbd_error *err)
{
  if (dt <= s->dt_max)
    return SHELLBD_OK;
  char where[64];
  if (s->bead == SIZE_MAX)
    snprintf(where, sizeof where, "%s", "per bead, estimated");
  else
    snprintf(where, sizeof where, "on bead %zu", s->bead);
  return shellbd_error_set(err, SHELLBD_EINVAL,
                           "%s%sdt = %g is above the Euler stability bound "
                           "2 zeta/k_eff = %.6g (zeta = %g, k_eff = %g f0/a "
                           "%s: %zu bonds, %zu contacts)",
                           what ? what : "", what ? ": " : "", dt, s->dt_max,
                           drag, s->k_eff, where, s->bonds, s->contacts);
}

double shellbd_stability_estimate(int z_max, double k_bond, double k_exc,
                                  double drag, shellbd_stability *out)
{
  size_t springs = z_max > 0 ? (size_t) z_max : 0;
  double k = (double) springs * (k_bond + k_exc);
  shellbd_stability s = { .k_eff = k, .bead = SIZE_MAX, .bonds = springs,
                          .contacts = springs,
                          .dt_max = k > 0 ? 2.0 * drag / k : INFINITY };
  if (out != NULL)
    *out = s;
  return s.dt_max;
}
