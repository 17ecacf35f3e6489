/* shellbd/linescan.h: counting axial buckles in fluorescence line scans
 * (Methods, "Nucleus micromanipulation experiments"; Fig. 3 C-E).
 *
 * A line scan is the GFP-lamin A intensity along a line through the centre
 * of the nucleus, perpendicular to the stretching axis.  The Methods: "the
 * data was smoothed and outermost local maxima in signal intensity were
 * identified as the peaks marking the boundaries of the nucleus.  Between
 * boundary peaks, fluorescence peaks exceeding the mean signal by at least
 * 15% were counted as peaks that indicate the presence of axial buckles."
 * shellbd makes each step definite (docs/analysis.md, "Line scans"):
 *
 *  1. background: b is subtracted from every sample (default 0);
 *  2. smoothing: s = y convolved with a Gaussian of standard deviation
 *     `smooth` samples, truncated at `truncate` standard deviations and
 *     renormalised over the samples that exist near the ends (so a constant
 *     profile stays constant); smooth = 0 leaves y as it is;
 *  3. local maxima of s: samples (or the middle of a plateau of equal
 *     samples) higher than both neighbours; the ends are never maxima;
 *  4. boundary peaks: the first and the last local maximum whose height is
 *     at least min(s) + boundary_level (max(s) - min(s)), so that noise in
 *     the background outside the nucleus is not taken for its rim;
 *  5. mean signal m: the mean of s strictly between the boundary peaks;
 *  6. interior peaks: maximal runs of samples strictly between the
 *     boundary peaks with s >= (1 + threshold) m, except runs that begin
 *     right after the left boundary peak or end right before the right one
 *     (the shoulders of the rim).  Each run is one peak, at its maximum; a
 *     run is bounded by lower samples, so it holds a local maximum.
 *
 * Units: x as in the file (um for "Distance_(microns)"), intensity
 * arbitrary. */
#ifndef SHELLBD_LINESCAN_H
#define SHELLBD_LINESCAN_H

#include <stddef.h>
#include "shellbd/status.h"

typedef struct {
  double smooth;          /* Gaussian standard deviation, samples (2) */
  double truncate;        /* kernel half-width, standard deviations (4) */
  double boundary_level;  /* fraction of the range, in [0, 1) (0.5) */
  double threshold;       /* peaks exceed the mean by this fraction (0.15) */
  double background;      /* subtracted from the intensity (0) */
} shellbd_linescan_params;

void shellbd_linescan_params_default(shellbd_linescan_params *p);
/* SHELLBD_EINVAL naming the first parameter out of range. */
int shellbd_linescan_params_check(const shellbd_linescan_params *p,
                                  shellbd_error *err);

/* A profile read from a file (owned arrays). */
typedef struct {
  size_t n;
  double *x, *y;
  char x_column[64], y_column[64];  /* the columns used */
} shellbd_linescan_profile;

/* Reads an ImageJ/Fiji "Plot Profile" export: header "X,Y" or
 * "Distance_(microns),Gray_Value" (any Distance_* / Gray* column names,
 * case-insensitive), optionally with a leading index column (blank or
 * named), or two (or three: index, x, y) bare numeric columns.  "# key =
 * value" lines and blank lines are skipped.  x must increase strictly, at
 * least 3 samples.  SHELLBD_EIO for an unreadable file, SHELLBD_EFORMAT
 * with file:line (and the column) for a malformed one, SHELLBD_ENOMEM. */
int shellbd_linescan_read(const char *path, shellbd_linescan_profile **out,
                          shellbd_error *err);
void shellbd_linescan_profile_free(shellbd_linescan_profile *profile);

typedef struct {
  size_t samples;
  size_t left, right;        /* indices of the boundary peaks */
  double x_left, x_right;    /* their positions */
  double mean;               /* m, between the boundary peaks */
  double level;              /* (1 + threshold) m */
  size_t peaks;              /* interior peaks counted */
} shellbd_linescan_result;

/* Workspace for profiles of up to n samples: the smoothed signal and the
 * peak list. */
typedef struct shellbd_linescan_workspace shellbd_linescan_workspace;
shellbd_linescan_workspace *shellbd_linescan_alloc(size_t n);
void shellbd_linescan_free(shellbd_linescan_workspace *w);

/* Steps 1-6 on (x, y) of n samples (n <= the workspace's size, n >= 3).
 * SHELLBD_EINVAL when the parameters are out of range, a value is not
 * finite, fewer than two boundary peaks qualify, they are adjacent, or the
 * mean signal between them is not positive (the message says which). */
int shellbd_linescan_analyse(shellbd_linescan_workspace *w, const double *x,
                             const double *y, size_t n,
                             const shellbd_linescan_params *p,
                             shellbd_linescan_result *r, shellbd_error *err);

/* After shellbd_linescan_analyse: the smoothed signal (n samples, background
 * subtracted) and the sample index of interior peak k < r->peaks. */
const double *shellbd_linescan_smoothed(const shellbd_linescan_workspace *w);
size_t shellbd_linescan_peak(const shellbd_linescan_workspace *w, size_t k);

#endif
