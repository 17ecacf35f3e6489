/* src/forces_internal.h (private, not installed): what the force sums of
 * forces.c share with the BD step's fast path (forces_merged.c): the
 * central force of a pair term, and the passes after the bond pass. */
#ifndef SHELLBD_FORCES_INTERNAL_H
#define SHELLBD_FORCES_INTERNAL_H

#include "shellbd/forces.h"
#include "pair.h"

/* The passes below take a flag with_energy that is a constant at each call
 * site; inlined there, the copy without it has no energy sum.  GCC and
 * clang inline a function of two call sites only when told to. */
#if defined(__GNUC__)
#define SHELLBD_FORCES_KERNEL static inline __attribute__((always_inline))
#else
#define SHELLBD_FORCES_KERNEL static inline
#endif

/* Positions or forces in the layout of network.h: x, y, z blocks of n. */
typedef struct {
  double *x, *y, *z;
} shellbd_coords;

typedef struct {
  const double *x, *y, *z;
} shellbd_const_coords;

static inline shellbd_const_coords shellbd_split_const(const double *v,
                                                       size_t n)
{
  return (shellbd_const_coords) { v, v + n, v + 2 * n };
}

static inline shellbd_coords shellbd_split(double *v, size_t n)
{
  return (shellbd_coords) { v, v + n, v + 2 * n };
}

/* The factor s of a central force: the force on i is s (r_i - r_j), on j
 * -s (r_i - r_j), for U'(d) = slope at distance d > 0. */
static inline double shellbd_central_factor(double slope, double d)
{
  return -(slope / d);
}

/* Adds s (dx, dy, dz) to bead i and subtracts it from bead j. */
static inline void shellbd_add_central(shellbd_coords f, size_t i, size_t j,
                                       double s, double dx, double dy,
                                       double dz)
{
  f.x[i] += s * dx;
  f.y[i] += s * dy;
  f.z[i] += s * dz;
  f.x[j] -= s * dx;
  f.y[j] -= s * dy;
  f.z[j] -= s * dz;
}

/* What follows the bond pass in shellbd_forces_compute: Eq. 1 over the pair
 * list (first[k], second[k]), k < count, sorted by (i, j) with i < j, then
 * the load -F (x_pole_max - x_pole_min); adds to f (may be NULL).  With e,
 * sets e from the bond pass's sums (bond energy, and repulsion: what it
 * already counted of Eq. 1) and these. */
void shellbd_forces_finish(const shellbd_network *net,
                           const shellbd_pair_table *t, const double *r,
                           double tension, size_t count, const size_t *first,
                           const size_t *second, double bond,
                           double repulsion, double *f, shellbd_energy *e);

#endif
