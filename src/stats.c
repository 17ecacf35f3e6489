/* stats.c: autocorrelation time, block averaging, ensemble means
 * (shellbd/stats.h).  The autocorrelation is computed directly, O(n W) for
 * the window W reached, which is short compared with n for any usable
 * series; no FFT, no allocation. */
#include <math.h>

#include "shellbd/stats.h"

static double mean_of(const double *x, size_t n)
{
  double sum = 0;
  for (size_t i = 0; i < n; i++)
    sum += x[i];
  return sum / (double) n;
}

double shellbd_stats_tau_int(const double *x, size_t n)
{
  if (n < 2)
    return 0.5;
  double mean = mean_of(x, n);
  double c0 = 0;
  for (size_t i = 0; i < n; i++)
    c0 += (x[i] - mean) * (x[i] - mean);
  c0 /= (double) n;
  if (c0 == 0)
    return 0.5;
  /* Sokal's window: stop at the first W with W >= 6 tau_int(W).  The lag
   * is capped at n/2 where the estimator is meaningless anyway. */
  const double window_factor = 6.0;
  double tau = 0.5;
  for (size_t t = 1; t < n / 2; t++) {
    double ct = 0;
    for (size_t i = 0; i + t < n; i++)
      ct += (x[i] - mean) * (x[i + t] - mean);
    ct /= (double) n;
    tau += ct / c0;
    if ((double) t >= window_factor * tau)
      break;
  }
  return tau < 0.5 ? 0.5 : tau;
}

int shellbd_stats_series(const double *x, size_t n, shellbd_series_stats *out)
{
  if (n < 2)
    return SHELLBD_EINVAL;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return SHELLBD_EINVAL;
  double mean = mean_of(x, n);
  double ss = 0;
  for (size_t i = 0; i < n; i++)
    ss += (x[i] - mean) * (x[i] - mean);
  double tau = shellbd_stats_tau_int(x, n);
  size_t block = (size_t) ceil(5.0 * tau);
  if (block < 2)
    block = 2;
  size_t blocks = n / block;
  if (blocks < 2) {         /* too short: two blocks of whatever fits */
    block = n / 2;
    blocks = 2;
  }
  /* Blocks cover the last blocks*block samples, so that the oldest (least
   * equilibrated) samples are the ones dropped. */
  size_t offset = n - blocks * block;
  /* two passes over the block means: no cancellation */
  double bsum = 0;
  for (size_t b = 0; b < blocks; b++)
    bsum += mean_of(x + offset + b * block, block);
  double bmean = bsum / (double) blocks, bss = 0;
  for (size_t b = 0; b < blocks; b++) {
    double d = mean_of(x + offset + b * block, block) - bmean;
    bss += d * d;
  }
  double bvar = bss / (double) (blocks - 1);
  out->mean = mean;
  out->se = sqrt(bvar / (double) blocks);
  out->variance = ss / (double) (n - 1);
  out->tau_int = tau;
  out->n = n;
  out->block_length = block;
  out->n_blocks = blocks;
  out->reliable = (double) n >= 20.0 * tau && blocks >= 10;
  return SHELLBD_OK;
}

void shellbd_stats_ensemble(const double *values, size_t m, double *mean,
                            double *se)
{
  if (m == 0) {
    *mean = NAN;
    *se = NAN;
    return;
  }
  double mu = mean_of(values, m);
  double ss = 0;
  for (size_t i = 0; i < m; i++)
    ss += (values[i] - mu) * (values[i] - mu);
  *mean = mu;
  *se = m > 1 ? sqrt(ss / (double) (m - 1) / (double) m) : 0;
}
