/* shellbd/curves.h: the sweep's curve.csv and shells.csv, and `fit`'s
 * fits.csv, read as the analysis (fit, scaling, buckling, plot, linescan)
 * uses them (docs/formats.md; docs/analysis.md).
 *
 * A curve file has one row per (parameter point, tension[, direction]); its
 * rows are grouped into branches by the key (beads, radius, kbond, kT,
 * preset[, direction]) in order of first appearance, and each branch is
 * sorted by tension.  Every branch needs the F = 0 row of its point's "up"
 * branch (or of itself when the file has no direction column): the
 * reference L(0), L_perp(0) and f_n(0).  Every reader returns a status:
 * SHELLBD_EFORMAT for a malformed file, with the one-line message
 * "file:line: column: problem" in err, the table reader's status for a
 * file that cannot be read, SHELLBD_ENOMEM when out of memory. */
#ifndef SHELLBD_CURVES_H
#define SHELLBD_CURVES_H

#include <stddef.h>
#include "shellbd/observe.h"
#include "shellbd/status.h"
#include "shellbd/table.h"

/* What to load beyond the key and the tension. */
enum {
  SHELLBD_CURVES_STRAIN = 1, /* extension, extension_se, strain, strain_se */
  SHELLBD_CURVES_SHAPE = 2   /* transverse(_se), transverse_strain(_se),
                                f0..f8 with _se */
};

typedef struct {
  double beads, radius, kbond, kT;
  char preset[32];
  char direction[8];     /* "up", "down", or "" without a direction column */
  char label[160];       /* "N=250 R=3.536 kbond=100 kT=0.001 paper[ up]" */
  size_t n;              /* tensions, ascending; force[0] may be > 0 for a
                            down branch without its own F = 0 row */
  double *force, *shells;
  double *extension, *extension_se, *strain, *strain_se;
  double *transverse, *transverse_se, *transverse_strain, *transverse_strain_se;
  double *modes, *modes_se;            /* n x SHELLBD_N_MODES */
  size_t *line;                        /* file line of each row */
  /* the reference F = 0 row (of the up branch) */
  double length0, length0_se, shells0;
  double transverse0, transverse0_se;
  double modes0[SHELLBD_N_MODES], modes0_se[SHELLBD_N_MODES];
  size_t line0;
} shellbd_curve;

typedef struct {
  size_t n;
  shellbd_curve *curve;
  shellbd_table *table;  /* the file, for its metadata */
  char *path;
} shellbd_curve_set;

/* Reads path (what: SHELLBD_CURVES_* flags) into a new set (*out, freed
 * by shellbd_curves_free). */
int shellbd_curves_read(const char *path, unsigned what,
                        shellbd_curve_set **out, shellbd_error *err);
void shellbd_curves_free(shellbd_curve_set *set);

/* Index of the row with force F = 0 in c, or c->n. */
size_t shellbd_curves_zero(const shellbd_curve *c);

/* Per-shell values of one branch from a shells.csv: value[s * n + j] the
 * column's value for shell s at the branch's tension j, ref[s] at the
 * reference F = 0 row (up branch), shell ids ascending. */
typedef struct {
  size_t m, n;
  double *value, *ref;
  long *shell;
} shellbd_curves_matrix;

/* Loads shells.csv (kept as a table). */
int shellbd_curves_shells_read(const char *path, shellbd_table **out,
                               shellbd_error *err);
/* The matrix of column for the branch c; every shell of the branch must
 * have a row at every tension and at the reference (SHELLBD_EFORMAT
 * otherwise).  *out is freed by shellbd_curves_matrix_free. */
int shellbd_curves_shells_matrix(const shellbd_table *shells,
                                 const shellbd_curve *c, const char *column,
                                 shellbd_curves_matrix *out,
                                 shellbd_error *err);
void shellbd_curves_matrix_free(shellbd_curves_matrix *mat);

/* Checks that the shells reproduce the curve's strain column (the mean of
 * (L_s(F) - L_s(0)) / L_s(0), to 1e-9): the two files come from one sweep
 * (SHELLBD_EFORMAT naming shells_path otherwise). */
int shellbd_curves_check_strain(const char *shells_path,
                                const shellbd_curve *c,
                                const shellbd_curves_matrix *ext,
                                shellbd_error *err);

/* ---- fits.csv (written by `shellbd fit`) ----------------------------- */

/* The scaling laws of Fig. 1 B-D against R: l1, l2 (Fig. 1B),
 * k1/(sigma sqrt(k_bond)) (Eq. 6, Fig. 1C) and k2/k_bond (Eq. 7, Fig. 1D),
 * sigma = N/R^2. */
enum {
  SHELLBD_CURVES_LAW_L1, SHELLBD_CURVES_LAW_L2, SHELLBD_CURVES_LAW_K1,
  SHELLBD_CURVES_LAW_K2, SHELLBD_CURVES_LAWS
};

typedef struct {
  const char *name;       /* "l1", "l2", "k1/(sigma sqrt(kbond))", ... */
  const char *key;        /* column-safe: "l1", "l2", "k1_scaled", ... */
  double paper_exponent;  /* 1, 1, -1, -0.25 */
  const char *source;     /* "Fig. 1B", "Eq. 6, Fig. 1C", ... */
} shellbd_curves_law;

extern const shellbd_curves_law shellbd_curves_laws[SHELLBD_CURVES_LAWS];

typedef struct {
  size_t n;
  double *radius, *beads, *kbond, *kT, *sigma;
  /* the laws' quantities */
  double *y[SHELLBD_CURVES_LAWS], *y_se[SHELLBD_CURVES_LAWS];
  size_t *line;
  shellbd_table *table;
} shellbd_curves_fits;

/* Reads fits.csv, keeping the rows whose direction (when the file has the
 * column) is `direction` ("up", "down"; NULL: all); no row left is an
 * error (SHELLBD_EFORMAT). */
int shellbd_curves_fits_read(const char *path, const char *direction,
                             shellbd_curves_fits **out, shellbd_error *err);
void shellbd_curves_fits_free(shellbd_curves_fits *fits);

#endif
