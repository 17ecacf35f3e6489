/* src/pair.h (private, not installed): Eq. 1 of the paper, the soft
 * repulsion ("excluded volume") between two beads i, j at distance d:
 *
 *   U(d)   = k_ij (d - c_ij)^2 / 2   for d < c_ij,   0 otherwise   (Eq. 1)
 *   U'(d)  = k_ij (d - c_ij)         (< 0: the pair is pushed apart)
 *   U''(d) = k_ij                    (both for d < c_ij; 0 beyond)
 *
 * with the pair's contact distance and stiffness from the beads' species
 * (diameters d_s, stiffnesses k_s) and the network's mixing rule:
 *   c_ij = (d_si + d_sj) / 2
 *   code:  k_ij = 2 k_si k_sj / (k_si + k_sj)   (the authors' code)
 *   paper: k_ij = k_si for like species, k_si k_sj / (k_si + k_sj) for
 *          unlike ones (the paper's k_exc,inter; Methods)
 * and k_ij = 0 when k_si + k_sj <= 0.  Eq. 1 acts between ALL pairs, bonded
 * ones included (Methods).  The contact test is d^2 < c_ij^2, so that pairs
 * that do not touch cost no square root; a pair exactly at contact
 * contributes nothing (the one-sided limit of U' and U'').
 *
 * This file is the one home of Eq. 1 in the code: the force sums of
 * forces.c (the reference, over all pairs or a neighbour list), the BD
 * step's bond pass (forces_merged.c), the Hessian (hessian.c: U'' and
 * U'/d), the stability bound (stability.c: U''), the LAMMPS pair table
 * (export.c) and shellbd_network_pair (network.c) all evaluate it through
 * the functions below.  Each is written so that every caller rounds exactly as
 * before the kernel was shared (one expression, one order). */
#ifndef SHELLBD_PAIR_H
#define SHELLBD_PAIR_H

#include "shellbd/network.h"

/* k_ij and c_ij of Eq. 1 for species si, sj under net's mixing rule. */
static inline void shellbd_pair_coefficients(const shellbd_network *net,
                                             int si, int sj, double *k_ij,
                                             double *c_ij)
{
  double ki = net->species_table[si].k_exc;
  double kj = net->species_table[sj].k_exc;
  double k;
  if (ki + kj <= 0)
    k = 0;
  else if (net->mixing == SHELLBD_MIXING_PAPER)
    k = si == sj ? ki : ki * kj / (ki + kj);
  else
    k = 2 * ki * kj / (ki + kj);
  *k_ij = k;
  *c_ij = 0.5 * (net->species_table[si].diameter
                 + net->species_table[sj].diameter);
}

/* k_ij and c_ij for every species pair of a network, filled once per
 * evaluation: the pair passes look them up by the beads' species. */
typedef struct {
  double k[SHELLBD_MAX_SPECIES][SHELLBD_MAX_SPECIES];
  double contact[SHELLBD_MAX_SPECIES][SHELLBD_MAX_SPECIES];
} shellbd_pair_table;

static inline void shellbd_pair_table_fill(const shellbd_network *net,
                                           shellbd_pair_table *t)
{
  for (size_t a = 0; a < net->n_species; a++)
    for (size_t b = 0; b < net->n_species; b++)
      shellbd_pair_coefficients(net, (int) a, (int) b, &t->k[a][b],
                                &t->contact[a][b]);
}

/* The contact test of Eq. 1 on the squared distance: d < c.  A NaN
 * distance passes, so that it reaches the sums (as NaN) instead of
 * vanishing from them. */
static inline int shellbd_pair_in_contact(double d2, double c)
{
  return !(d2 >= c * c);
}

/* U(d) of a pair in contact (d < c). */
static inline double shellbd_pair_energy(double k, double c, double d)
{
  double overlap = d - c;
  return 0.5 * k * overlap * overlap;
}

/* U'(d) of a pair in contact. */
static inline double shellbd_pair_slope(double k, double c, double d)
{
  return k * (d - c);
}

/* U''(d) of a pair in contact. */
static inline double shellbd_pair_curvature(double k)
{
  return k;
}

#endif
