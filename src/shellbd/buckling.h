/* shellbd/buckling.h: signatures of the buckling transition in a
 * tension-strain curve (Results, "Shells under tension undergo an
 * azimuthal-symmetry-breaking buckling transition"; Fig. 2 B-D).
 *
 *  normalised Fourier modes (Eq. 8)
 *      F_n(F) = f_n(F) / (L_perp(F) f_n(0)),
 *    with f_n the ensemble mean of the time-averaged |f_n| (Eq. 9, the
 *    authors' 1/(pi N) normalisation; shellbd/observe.h), L_perp the mean
 *    transverse diameter (L_y + L_z)/2 and f_n(0) from the zero-tension
 *    runs of the same shells.  F_n has the unit 1/a; L_perp(0) F_n(F) is
 *    1 at F = 0.
 *
 *  the strain jump: for each interval (F_i, F_{i+1}) with a neighbouring
 *    interval on both sides, the rise of the strain beyond the local trend,
 *      J_i = (e_{i+1} - e_i) - h_i (s_{i-1} + s_{i+1}) / 2,
 *    h_i = F_{i+1} - F_i, s_k = (e_{k+1} - e_k) / h_k the slopes of the
 *    neighbouring intervals: zero for any straight line, and of second
 *    order in the curvature of a smooth curve, so the two-regime crossover
 *    itself gives no jump.  The jump is the interval of largest J; J is a
 *    fixed linear combination sum_k c_k e_k of four strains, so its SE is
 *    sqrt(sum c_k^2 se_k^2) from the curve's SEs (independent tensions), or
 *    the SE over shells of the same combination of each shell's strains
 *    (paired, shellbd_buckling_contrast).  The same combination applied to
 *    L_perp and to each F_n gives their change at the jump beyond their own
 *    trend: the paper's "L_perp(F) and F_0(F) drop, Fourier modes with
 *    n >= 2 increase sharply". */
#ifndef SHELLBD_BUCKLING_H
#define SHELLBD_BUCKLING_H

#include <stddef.h>
#include "shellbd/observe.h"
#include "shellbd/status.h"

/* One parameter point's curve: n tensions, strictly ascending, force[0] =
 * 0.  modes and modes_se are n x SHELLBD_N_MODES, row-major (tension i,
 * mode k at [i * SHELLBD_N_MODES + k]).  reference and reference_se are
 * f_n(0) of Eq. 8 (SHELLBD_N_MODES values); NULL means row 0 (a branch
 * loaded on the way down has its own F = 0 row, but its reference is the
 * zero-tension run before loading). */
typedef struct {
  size_t n;
  const double *force;                    /* f0 */
  const double *strain, *strain_se;       /* (L - L(0)) / L(0) */
  const double *transverse, *transverse_se; /* L_perp, a */
  const double *modes, *modes_se;         /* f_n, a */
  const double *reference, *reference_se; /* f_n(0), a (may be NULL) */
} shellbd_buckling_curve;

/* Eq. 8 into Fn and Fn_se (n x SHELLBD_N_MODES each, 1/a).  The SE
 * combines the relative SEs of f_n(F), L_perp(F) and f_n(0) in quadrature
 * (as independent; when row i is the reference itself, f_n(F)/f_n(0) = 1
 * exactly and only L_perp contributes).  SHELLBD_EINVAL for a curve that
 * is not ascending from F = 0, a non-positive L_perp or f_n(0). */
int shellbd_buckling_normalise(const shellbd_buckling_curve *c, double *Fn,
                               double *Fn_se, shellbd_error *err);

typedef struct {
  double z;   /* significance, in standard errors (3) */
} shellbd_buckling_params;

void shellbd_buckling_params_default(shellbd_buckling_params *p);

typedef struct {
  size_t interval;                 /* the jump lies between tensions
                                      interval and interval + 1 */
  double force_low, force_high;    /* those tensions */
  double force;                    /* their midpoint: the jump's tension */
  /* the contrast: J(v) = sum_{k < 4} coefficient[k] v[first + k] */
  size_t first;
  double coefficient[4];
  double jump, jump_se;            /* J of the strain */
  double raw_jump;                 /* e_{i+1} - e_i */
  double significance;             /* jump / jump_se (INFINITY if se = 0) */
  int significant;                 /* significance >= z */
  double transverse_change, transverse_change_se;  /* J of L_perp, a */
  double transverse_raw;           /* L_perp(F_{i+1}) - L_perp(F_i) */
  double mode_change[SHELLBD_N_MODES], mode_change_se[SHELLBD_N_MODES];
  double mode_raw[SHELLBD_N_MODES];  /* of F_n, 1/a */
  unsigned rising;                 /* bit k: mode k >= 2 with J > z SE */
} shellbd_buckling_result;

/* The largest strain jump of c (n >= 4) with the changes of L_perp and of
 * the normalised modes Fn (from shellbd_buckling_normalise) there.
 * SHELLBD_EINVAL for a curve of fewer than 4 tensions or not ascending. */
int shellbd_buckling_detect(const shellbd_buckling_curve *c, const double *Fn,
                            const double *Fn_se,
                            const shellbd_buckling_params *p,
                            shellbd_buckling_result *r, shellbd_error *err);

/* The jump's contrast sum_k c_k v[(first + k) stride] of any quantity v
 * sampled at the curve's tensions (stride 1 for a column, SHELLBD_N_MODES
 * for one mode of a modes array), and its SE for independent values. */
double shellbd_buckling_contrast(const shellbd_buckling_result *r,
                                 const double *v, size_t stride);
double shellbd_buckling_contrast_se(const shellbd_buckling_result *r,
                                    const double *se, size_t stride);

#endif
