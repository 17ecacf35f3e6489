/* shellbd/stats.h: time averages with honest error bars, ensemble means.
 *
 * A time series x_0..x_{n-1} sampled at equal intervals is correlated.  Its
 * integrated autocorrelation time (in samples) is
 *   tau_int = 1/2 + sum_{t >= 1} rho(t),
 * estimated with Sokal's automatic window (the smallest W with
 * W >= c tau_int(W), c = 6), so that var(mean) ~ 2 tau_int var(x) / n.  The
 * standard error reported is the block-averaging one: the series is cut into
 * n_blocks blocks of length b >= 5 tau_int (at least 2 samples), whose means
 * are nearly independent, and SE = std(block means) / sqrt(n_blocks).  With
 * fewer than 20 tau_int in the series (or fewer than 10 blocks), `reliable`
 * is 0 and callers warn. */
#ifndef SHELLBD_STATS_H
#define SHELLBD_STATS_H

#include <stddef.h>
#include "shellbd/status.h"

typedef struct {
  double mean;
  double se;            /* block-averaging standard error of the mean */
  double variance;      /* sample variance of x (n - 1 denominator) */
  double tau_int;       /* integrated autocorrelation time, in samples */
  size_t n;             /* samples */
  size_t block_length;  /* samples per block */
  size_t n_blocks;
  int reliable;         /* n >= 20 tau_int and n_blocks >= 10 */
} shellbd_series_stats;

/* Statistics of x[0..n-1] (n >= 2).  Returns SHELLBD_EINVAL for n < 2 or a
 * non-finite sample.  Allocates nothing. */
int shellbd_stats_series(const double *x, size_t n, shellbd_series_stats *out);

/* tau_int alone (same estimator); 0.5 for an uncorrelated series. */
double shellbd_stats_tau_int(const double *x, size_t n);

/* Mean and standard error of m independent values (SE = s / sqrt(m); 0 for
 * m = 1). */
void shellbd_stats_ensemble(const double *values, size_t m, double *mean,
                            double *se);

#endif
