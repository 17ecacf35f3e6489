/* shellbd/fit.h: the fits of the paper's analysis (docs/analysis.md).
 *
 *  eq3       the two-regime tension-extension relation of Eq. 3,
 *              dL(F) = F (1/k1 + (1/k2) F/F1) / (1 + F/F1),
 *            by weighted nonlinear least squares (GSL multifit_nlinear,
 *            trust region / Levenberg-Marquardt, Jacobian by hand), started
 *            from the best point of a scan over F1 in which (1/k1, 1/k2)
 *            are solved linearly.  Derived: F2 = F1 k2/k1, the crossover
 *            lengths l1 = dL(F1) = F1 (k1 + k2)/(2 k1 k2) (Eq. 4) and
 *            l2 = dL(F2) = 2 F2/(k1 + k2) (Eq. 5), each with its standard
 *            error from the full covariance of (k1, k2, F1) by the delta
 *            method (gradients written out in fit.c).
 *  bootstrap the same fit on curves resampled over shells (cases), for a
 *            standard error that does not rely on linearisation or on the
 *            SE columns being right.
 *  two_lines the force-extension of a micromanipulation experiment
 *            (Fig. 4A): straight lines through the short- and the
 *            long-extension points, split where the total residual sum of
 *            squares is least (or at a given extension).
 *  power     y = A x^alpha by weighted linear least squares of ln y on
 *            ln x (gsl_fit_wlinear), alpha with a t-based interval (the
 *            scaling laws of Eqs. 6-7 and Fig. 1 B-D).
 *
 * Every function is unit-agnostic: forces, lengths and stiffnesses come out
 * in the units they went in (a, f0, f0/a for simulations; um, nN, nN/um for
 * experiments). */
#ifndef SHELLBD_FIT_H
#define SHELLBD_FIT_H

#include <stddef.h>
#include <gsl/gsl_rng.h>
#include "shellbd/status.h"

/* ------------------------------------------------------------ Eq. 3 */

typedef struct {
  size_t max_iter;          /* trust-region iterations (500) */
  double xtol, gtol, ftol;  /* gsl_multifit_nlinear_test (1e-12, 1e-12, 0) */
  size_t grid;              /* F1 values of the starting scan (64) */
  double grid_low;          /* scan from grid_low * min F ... (0.2) */
  double grid_high;         /* ... to grid_high * max F, log-spaced (5) */
  int weighted;             /* 1: weights 1/sigma_i^2, covariance (J'WJ)^-1
                               as is; 0: sigma ignored, unit weights and the
                               covariance scaled by chi2/dof (1) */
  int scale_covariance;     /* weighted only: multiply the covariance by
                               chi2/dof when that exceeds 1 (0) */
  /* shellbd_fit_eq3_check: when a curve constrains both regimes */
  size_t min_points_regime; /* tensions needed below and above F1 (3) */
  double max_relative_se;   /* refuse k1, k2 or F1 with SE/value above (1) */
} shellbd_fit_params;

/* The defaults in the comments above. */
void shellbd_fit_params_default(shellbd_fit_params *p);

typedef struct {
  /* estimates; covariance of (k1, k2, F1), in that order */
  double k1, k2, F1;
  double covariance[3][3];
  /* derived (shellbd_fit_eq3_derive) */
  double F2, l1, l2;
  double k1_se, k2_se, F1_se, F2_se, l1_se, l2_se;
  /* goodness of fit: chi2 = sum w_i r_i^2 (unit weights: the RSS) */
  double chi2, chi2_dof, p_value;  /* p_value = Q(chi2 | dof), weighted */
  size_t points, dof, iterations;
  /* tensions 0 < F < F1, F > F1 and F > F2 */
  size_t below_F1, above_F1, above_F2;
  double force_min, force_max;     /* range of the fitted tensions */
} shellbd_fit_result;

/* dL(F) of Eq. 3. */
double shellbd_fit_eq3_model(double k1, double k2, double F1, double F);

/* A workspace for curves of n tensions (n >= 4): the GSL solver and its
 * vectors, allocated once, reused by every fit of n points (bootstrap
 * replicates included).  NULL when n < 4 or out of memory. */
typedef struct shellbd_fit_workspace shellbd_fit_workspace;
shellbd_fit_workspace *shellbd_fit_alloc(size_t n);
/* NULL is a no-op. */
void shellbd_fit_free(shellbd_fit_workspace *w);
/* The number of tensions n the workspace was allocated for. */
size_t shellbd_fit_size(const shellbd_fit_workspace *w);

/* Fits dL[i] at force[i] > 0 (i < n of the workspace), standard errors
 * sigma[i] > 0 (read only when p->weighted).  Fills r completely (derived
 * quantities included).  SHELLBD_EINVAL for a non-positive or non-finite
 * force or sigma, SHELLBD_ENOCONV when no start gives positive k1, k2 (the
 * data show no two-regime response) or the solver does not converge,
 * SHELLBD_ESOLVER for another GSL failure; the message says which. */
int shellbd_fit_eq3(shellbd_fit_workspace *w, const double *force,
                    const double *dL, const double *sigma,
                    const shellbd_fit_params *p, shellbd_fit_result *r,
                    shellbd_error *err);

/* F2, l1, l2 and all standard errors from (k1, k2, F1) and the covariance
 * (first-order propagation with the full covariance). */
void shellbd_fit_eq3_derive(shellbd_fit_result *r);

/* When the fitted dL = L * strain used an estimated length L with relative
 * standard error rel = se(L)/L, independent of the strains: k1 and k2 scale
 * as 1/L (F1 and F2 do not), so the covariance gains rel^2 v v' with
 * v = (k1, k2, 0); the derived errors are recomputed. */
void shellbd_fit_eq3_add_length_error(shellbd_fit_result *r, double rel);

/* SHELLBD_OK when r constrains both regimes, else SHELLBD_EINVAL with the
 * reason: F1 outside [force_min, force_max]; fewer than
 * p->min_points_regime tensions below or above F1; k1, k2 or F1 with
 * SE/value above p->max_relative_se; dof = 0. */
int shellbd_fit_eq3_check(const shellbd_fit_result *r,
                          const shellbd_fit_params *p, shellbd_error *err);

/* ------------------------------------------------------------ bootstrap */

/* The quantities of a bootstrap, in this order. */
enum {
  SHELLBD_FIT_K1, SHELLBD_FIT_K2, SHELLBD_FIT_F1, SHELLBD_FIT_F2,
  SHELLBD_FIT_L1, SHELLBD_FIT_L2, SHELLBD_FIT_QUANTITIES
};

typedef struct {
  size_t replicates;   /* requested */
  size_t successful;   /* fits that converged */
  /* over the successful replicates, per quantity (SHELLBD_FIT_*): */
  double mean[SHELLBD_FIT_QUANTITIES];
  double sd[SHELLBD_FIT_QUANTITIES];      /* standard deviation */
  double se[SHELLBD_FIT_QUANTITIES];      /* half the central 68.27%
                                             interval: the SE of a normal
                                             estimate, robust to the few
                                             replicates that run away when
                                             a resample hardly constrains
                                             k2 */
  double low[SHELLBD_FIT_QUANTITIES];     /* 2.5% percentile */
  double high[SHELLBD_FIT_QUANTITIES];    /* 97.5% percentile */
} shellbd_fit_bootstrap_result;

/* Scratch for m shells at n tensions and up to `replicates` replicates,
 * owned by the caller; NULL when a size is 0 or out of memory.
 * shellbd_fit_bootstrap_free(NULL) is a no-op. */
typedef struct shellbd_fit_bootstrap_workspace shellbd_fit_bootstrap_workspace;
shellbd_fit_bootstrap_workspace *shellbd_fit_bootstrap_alloc(size_t n,
                                                             size_t m,
                                                             size_t replicates);
void shellbd_fit_bootstrap_free(shellbd_fit_bootstrap_workspace *b);

/* Case bootstrap over shells.  length0[s] is shell s's extension at F = 0,
 * length[s * n + j] its extension at force[j] > 0 (n = the size of w and
 * b, m >= 2 shells, replicates <= the size of b).  Each replicate draws m
 * shells with replacement and fits dL_j = <L_s(0)> <(L_s(F_j) - L_s(0)) /
 * L_s(0)> (the quantities `fit` takes from the curve) with the fixed sigma
 * of the full sample, so replicates differ only through their data.
 * SHELLBD_EINVAL for bad sizes or values; a replicate whose fit fails only
 * counts as unsuccessful.  Fewer than 2 successful replicates leave the
 * spreads NAN. */
int shellbd_fit_eq3_bootstrap(shellbd_fit_workspace *w,
                              shellbd_fit_bootstrap_workspace *b,
                              const double *force, const double *length0,
                              const double *length, const double *sigma,
                              size_t replicates, gsl_rng *rng,
                              const shellbd_fit_params *p,
                              shellbd_fit_bootstrap_result *out,
                              shellbd_error *err);

/* The `replicates` values of one quantity (SHELLBD_FIT_*) of the last
 * shellbd_fit_eq3_bootstrap, in replicate order, NAN where that replicate's
 * fit failed: the joint draws from which a derived quantity (a power law
 * over radii, l2/l1) gets its own bootstrap distribution.  Owned by b, valid
 * until its next bootstrap; NULL for a bad quantity. */
const double *shellbd_fit_bootstrap_replicates(
    const shellbd_fit_bootstrap_workspace *b, int quantity);

/* ------------------------------------------------------------ two lines */

typedef struct {
  double slope, slope_se;          /* the spring constant and its SE */
  double intercept, intercept_se;
  double rss;
  size_t points;
} shellbd_fit_line;

typedef struct {
  shellbd_fit_line short_regime;   /* points with x <= x_split */
  shellbd_fit_line long_regime;    /* points with x > x_split */
  double x_split;                  /* midpoint between the two regimes */
  double rss;                      /* total residual sum of squares */
  int scanned;                     /* 1: split found by the scan */
} shellbd_fit_two_lines_result;

/* x ascending (n points), y the response.  x_split NAN: scan every split
 * leaving at least min_points (>= 3) points on each side and take the least
 * total RSS; else split at x_split (each side still needs min_points).
 * SEs from gsl_fit_linear (residual variance, n - 2 dof per line).
 * SHELLBD_EINVAL for unsorted or non-finite data or too few points. */
int shellbd_fit_two_lines(const double *x, const double *y, size_t n,
                          double x_split, size_t min_points,
                          shellbd_fit_two_lines_result *out,
                          shellbd_error *err);

/* ------------------------------------------------------------ power law */

typedef struct {
  double exponent, exponent_se;        /* alpha */
  double ci_low, ci_high;              /* alpha -/+ t se */
  double log_prefactor, log_prefactor_se, covariance; /* ln A; cov(ln A, alpha) */
  double prefactor;                    /* A */
  double chi2, chi2_dof;               /* weighted residuals in ln y */
  double t;                            /* t quantile used */
  double confidence;
  size_t points, dof;
  int weighted;
} shellbd_fit_power_result;

/* Fits ln y = ln A + alpha ln x over n >= 3 points (x, y > 0).  y_se (may
 * be NULL: unweighted) gives weights 1/(y_se/y)^2, the SE of ln y.  The
 * covariance is scaled by chi2/dof (the weights are taken as relative: the
 * scatter of points from different sigma, k_bond and kT about one law is
 * not in their SEs), and the interval is alpha +- t_{(1+c)/2, n-2} se with
 * confidence c in (0, 1).  work holds 3n doubles.  SHELLBD_EINVAL for bad
 * data, SHELLBD_ESOLVER when GSL fails (e.g. all x equal). */
int shellbd_fit_power(const double *x, const double *y, const double *y_se,
                      size_t n, double confidence, double *work,
                      shellbd_fit_power_result *out, shellbd_error *err);

#endif
