/* gauge.c: the symmetry modes of H and the gauge that removes them.
 *
 * At zero tension the energy is invariant under the rigid translations and
 * rotations of the network; under a tension F along the pole axis only the
 * translations and the rotation about that axis remain
 * (shellbd_hessian_symmetries).  H is singular along these m <= 6 modes
 * (shellbd_hessian_rigid_modes, orthonormal).  Newton's method and the
 * inertia test remove them by pinning m coordinates (the gauge: G_k =
 * beta (r_k - r0_k) replaces -f_k there; beta the stiffness scale of the
 * network), the bordered solves by Lagrange multipliers (spectrum.c).
 * shellbd_zerot_align rotates a state so that its pole axis is along x,
 * the orientation of every equilibrium under F > 0. */
#include <math.h>
#include <string.h>

#include "zerot_private.h"

/* ---- the modes and the pinned coordinates ------------------------------- */

/* Removes the components along the current modes (orthonormal). */
void zerot_project_out_modes(const shellbd_zerot *z, double *v)
{
  for (size_t k = 0; k < z->n_modes; k++) {
    const double *q = z->modes + k * z->dim;
    double c = zerot_dot(z->dim, q, v);
    for (size_t e = 0; e < z->dim; e++)
      v[e] -= c * q[e];
  }
}

/* The symmetry modes at r for `rotations` into z->modes and the gauge's
 * pinned coordinates: pivoted Gram-Schmidt on the rows of the 3N x m mode
 * matrix (each step pins the coordinate whose row has the largest norm
 * left, then removes that row's direction from all rows), so that the m x m
 * block of the pinned rows is invertible and well conditioned. */
void zerot_select_gauge(shellbd_zerot *z, const double *r, unsigned rotations)
{
  size_t dim = z->dim;
  size_t m = shellbd_hessian_rigid_modes(z->net, r, rotations, z->modes);
  z->n_modes = m;
  double *w = z->pin_work; /* row k of the mode matrix at w + m k */
  for (size_t k = 0; k < dim; k++)
    for (size_t c = 0; c < m; c++)
      w[k * m + c] = z->modes[c * dim + k];
  memset(z->pinned, 0, dim);
  z->n_pins = 0;
  for (size_t step = 0; step < m; step++) {
    size_t best = 0;
    double best2 = -1;
    for (size_t k = 0; k < dim; k++) {
      if (z->pinned[k])
        continue;
      double n2 = zerot_dot(m, w + k * m, w + k * m);
      if (n2 > best2) {
        best2 = n2;
        best = k;
      }
    }
    double q[N_BORDER], norm = sqrt(best2);
    for (size_t c = 0; c < m; c++)
      q[c] = w[best * m + c] / norm;
    for (size_t k = 0; k < dim; k++) {
      double proj = zerot_dot(m, w + k * m, q);
      for (size_t c = 0; c < m; c++)
        w[k * m + c] -= proj * q[c];
    }
    z->pinned[best] = 1;
    z->pins[z->n_pins++] = best;
  }
  /* Ascending, so that the same set always compares equal. */
  for (size_t a = 1; a < z->n_pins; a++)
    for (size_t b = a; b > 0 && z->pins[b - 1] > z->pins[b]; b--) {
      size_t t = z->pins[b];
      z->pins[b] = z->pins[b - 1];
      z->pins[b - 1] = t;
    }
}

/* ---- the pole axis ------------------------------------------------------ */

void shellbd_zerot_align(const shellbd_network *net, double *r)
{
  size_t n = net->n_beads, a = net->pole_min, b = net->pole_max;
  double d[3] = { r[b] - r[a], r[n + b] - r[n + a],
                  r[2 * n + b] - r[2 * n + a] };
  double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (len == 0)
    return;
  /* Axis k = d^ x x^ = (0, d_z, -d_y) / |d|, sin = |k|, cos = d_x / |d|. */
  double k[3] = { 0, d[2] / len, -d[1] / len };
  double sine = sqrt(k[1] * k[1] + k[2] * k[2]), cosine = d[0] / len;
  if (sine == 0) {
    if (cosine > 0)
      return;
    k[0] = 0, k[1] = 0, k[2] = 1; /* anti-aligned: half a turn about z */
  } else {
    k[1] /= sine;
    k[2] /= sine;
  }
  double c[3] = { 0, 0, 0 };
  for (size_t m = 0; m < 3; m++) {
    for (size_t i = 0; i < n; i++)
      c[m] += r[m * n + i];
    c[m] /= (double) n;
  }
  /* Rodrigues: v' = v cos + (k x v) sin + k (k . v)(1 - cos). */
  for (size_t i = 0; i < n; i++) {
    double v[3] = { r[i] - c[0], r[n + i] - c[1], r[2 * n + i] - c[2] };
    double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    double cross[3] = { k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2],
                        k[0] * v[1] - k[1] * v[0] };
    for (size_t m = 0; m < 3; m++)
      r[m * n + i] = c[m] + v[m] * cosine + cross[m] * sine
                     + k[m] * kv * (1 - cosine);
  }
}
