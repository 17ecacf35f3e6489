/* shellbd/compare.h: does a candidate table agree with a reference table?
 * docs/validating.md.
 *
 * Both are CSV tables of table.h (the formats of docs/formats.md).  Rows
 * are matched by their key columns; every other column of the reference is
 * a quantity, compared cell by cell:
 *   deterministic (no X_se column in the reference): agreement when
 *       |c - r| <= atol + rtol |r|;
 *   stochastic (the reference has X_se): the z-score with both standard
 *       errors, z = |c - r| / sqrt(se_r^2 + se_c^2), agreement when
 *       z <= z_max (se_c = 0 when the candidate has no X_se; when both are
 *       0 the deterministic test applies);
 *   text (a column that is not all numbers): equal text.
 * Columns named *_se are standard errors, not quantities.  A quantity the
 * candidate lacks, or a reference row it lacks, is a disagreement.  A
 * quantity with no cell compared (no reference row matched) neither
 * agrees nor disagrees: it is counted as not compared.  A key cell that
 * reads as NaN or an infinity is bad input (SHELLBD_EFORMAT): no row can
 * be matched by it.
 *
 * The reference may carry its own settings as metadata, used unless the
 * caller sets them:
 *   # compare.key = state,bead        key columns
 *   # compare.rtol = 1e-12            # compare.atol = 1e-12
 *   # compare.z = 4                   # compare.ignore = residual,...
 * Without compare.key the key columns are those of the documented formats
 * present in the reference (state, bead, beads, radius, kbond, kT, preset,
 * force, tension, direction, shell); without any key, rows are matched by
 * position.  Always ignored: tau_int_max, unreliable_shells (diagnostics
 * of the sweep curve).  An ignored column is not a key either.
 *
 * Default z_max = 4: for m quantities compared at once, the chance that
 * at least one agreeing quantity exceeds z is about m * erfc(z / sqrt 2);
 * at z = 4 that is 6.3e-5 per quantity, under 1% for the ~100 cells of a
 * sweep curve, where z = 3 (2.7e-3 each) would fail one honest comparison
 * in four. */
#ifndef SHELLBD_COMPARE_H
#define SHELLBD_COMPARE_H

#include <stdio.h>
#include <stddef.h>
#include "shellbd/table.h"
#include "shellbd/status.h"

typedef struct {
  /* < 0: from the reference's metadata, else the built-in default
   * (rtol 1e-12, atol 1e-12, z 4). */
  double rtol, atol, z;
  const char *key;      /* comma list of key columns, NULL: as above */
  const char *ignore;   /* comma list of columns neither compared nor
                           keys, in addition to the reference's
                           compare.ignore and the default ones (NULL:
                           none) */
  const char *text;     /* comma list of columns compared as text (equal
                           strings) even when they are numbers: integers
                           beyond 2^53, which a double would round (NULL:
                           none) */
  const char *count;    /* NULL, or the column holding the number n of
                           independent samples behind each row's means
                           (a sweep's "shells"): the z-score of a
                           stochastic cell is then Welch's t with
                           nu = (s_r^2 + s_c^2)^2 / (s_r^4/(n_r - 1)
                           + s_c^4/(n_c - 1)) degrees of freedom, reported
                           as the normal z of the same two-sided p-value,
                           so that z_max keeps its meaning when the SEs
                           come from a few samples (a candidate without the
                           column counts as n_c = infinity) */
} shellbd_compare_params;

void shellbd_compare_params_default(shellbd_compare_params *p);

enum {
  SHELLBD_COMPARE_TOLERANCE = 0,  /* deterministic */
  SHELLBD_COMPARE_ZSCORE = 1,     /* stochastic */
  SHELLBD_COMPARE_TEXT = 2,
  SHELLBD_COMPARE_MISSING = 3,    /* the candidate has no such column */
  SHELLBD_COMPARE_ROWS = 4        /* reference rows the candidate lacks */
};

typedef struct {
  char name[64];
  int kind;                 /* SHELLBD_COMPARE_* */
  size_t compared, failed;  /* cells */
  /* The worst cell: largest score (tolerance: |c - r| / (atol + rtol |r|);
   * z-score: z; agreement when score <= 1, resp. <= z_max). */
  int have_worst;
  double score, reference, candidate;
  size_t line;              /* its reference file line */
  char key[160];            /* its key, "state=2 bead=17" */
} shellbd_compare_quantity;

typedef struct {
  size_t n_quantities;
  shellbd_compare_quantity *quantity;
  size_t agree, disagree;   /* quantities */
  size_t not_compared;      /* quantities with no cell compared */
  size_t rows, missing_rows, extra_rows;
  double rtol, atol, z;     /* the settings used */
  char key[160];            /* the key columns used ("" for by position) */
} shellbd_compare_result;

/* Compares candidate with reference.  SHELLBD_EFORMAT (file:line:column)
 * for a cell that should be a number and is not, SHELLBD_EINVAL for bad
 * settings (a key column missing from either table, duplicate keys),
 * SHELLBD_ENOMEM.  The counts are in *out; the caller frees it. */
int shellbd_compare_tables(const shellbd_table *reference,
                           const shellbd_table *candidate,
                           const shellbd_compare_params *p,
                           shellbd_compare_result **out, shellbd_error *err);
/* The same on two files (SHELLBD_EIO, SHELLBD_EFORMAT when unreadable). */
int shellbd_compare_files(const char *reference, const char *candidate,
                          const shellbd_compare_params *p,
                          shellbd_compare_result **out, shellbd_error *err);
void shellbd_compare_result_free(shellbd_compare_result *r);

/* The per-quantity table and a summary line. */
int shellbd_compare_write(FILE *stream, const shellbd_compare_result *r);

#endif
