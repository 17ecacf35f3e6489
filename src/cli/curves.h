/* cli/curves.h: the sweep's curve.csv and shells.csv as the analysis
 * commands (fit, buckling, plot) use them (docs/formats.md; docs/analysis.md).
 *
 * A curve file has one row per (parameter point, tension[, direction]); its
 * rows are grouped into branches by the key (beads, radius, kbond, kT,
 * preset[, direction]) in order of first appearance, and each branch is
 * sorted by tension.  Every branch needs the F = 0 row of its point's "up"
 * branch (or of itself when the file has no direction column): the
 * reference L(0), L_perp(0) and f_n(0).  Errors follow cli/common.h: one
 * line "shellbd <cmd>: file:line: column: problem", exit status 2. */
#ifndef SHELLBD_CLI_CURVES_H
#define SHELLBD_CLI_CURVES_H

#include "common.h"

/* What to load beyond the key and the tension. */
enum {
  CLI_CURVE_STRAIN = 1,  /* extension, extension_se, strain, strain_se */
  CLI_CURVE_SHAPE = 2    /* transverse(_se), transverse_strain(_se), f0..f8
                            with _se */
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
} cli_curve;

typedef struct {
  size_t n;
  cli_curve *curve;
  shellbd_table *table;  /* the file, for its metadata */
  char *path;
} cli_curve_set;

/* Reads path; prints the one-line error and returns CLI_EXIT_USAGE (bad
 * file) or CLI_EXIT_RUNTIME (out of memory). */
int cli_curves_read(const char *cmd, const char *path, unsigned what,
                    cli_curve_set **out);
void cli_curves_free(cli_curve_set *set);

/* Index of the row with force F = 0 in c, or c->n. */
size_t cli_curve_zero(const cli_curve *c);

/* Per-shell values of one branch from a shells.csv: value[s * n + j] the
 * column's value for shell s at the branch's tension j, ref[s] at the
 * reference F = 0 row (up branch), shell ids ascending. */
typedef struct {
  size_t m, n;
  double *value, *ref;
  long *shell;
} cli_shell_matrix;

/* Loads shells.csv (kept as a table). */
int cli_shells_read(const char *cmd, const char *path, shellbd_table **out);
/* The matrix of column for the branch c; every shell of the branch must
 * have a row at every tension and at the reference.  Prints and returns an
 * exit status like cli_curves_read. */
int cli_shells_matrix(const char *cmd, const shellbd_table *shells,
                      const cli_curve *c, const char *column,
                      cli_shell_matrix *out);
void cli_shell_matrix_free(cli_shell_matrix *mat);

/* Checks that the shells reproduce the curve's strain column (the mean of
 * (L_s(F) - L_s(0)) / L_s(0), to 1e-9): the two files come from one sweep. */
int cli_shells_check_strain(const char *cmd, const char *shells_path,
                            const cli_curve *c, const cli_shell_matrix *ext);

/* ---- fits.csv (written by `shellbd fit`) ----------------------------- */

/* The scaling laws of Fig. 1 B-D against R: l1, l2 (Fig. 1B),
 * k1/(sigma sqrt(k_bond)) (Eq. 6, Fig. 1C) and k2/k_bond (Eq. 7, Fig. 1D),
 * sigma = N/R^2. */
enum { CLI_LAW_L1, CLI_LAW_L2, CLI_LAW_K1, CLI_LAW_K2, CLI_LAWS };

typedef struct {
  const char *name;       /* "l1", "l2", "k1/(sigma sqrt(kbond))", ... */
  const char *key;        /* column-safe: "l1", "l2", "k1_scaled", ... */
  double paper_exponent;  /* 1, 1, -1, -0.25 */
  const char *source;     /* "Fig. 1B", "Eq. 6, Fig. 1C", ... */
} cli_law;

extern const cli_law cli_laws[CLI_LAWS];

typedef struct {
  size_t n;
  double *radius, *beads, *kbond, *kT, *sigma;
  double *y[CLI_LAWS], *y_se[CLI_LAWS];   /* the laws' quantities */
  size_t *line;
  shellbd_table *table;
} cli_fits;

/* Reads fits.csv, keeping the rows whose direction (when the file has the
 * column) is `direction` ("up", "down"; NULL: all).  Prints and returns an
 * exit status like cli_curves_read; no row left is an error. */
int cli_fits_read(const char *cmd, const char *path, const char *direction,
                  cli_fits **out);
void cli_fits_free(cli_fits *fits);

/* The message of a failed read of an input file: out of memory is a
 * runtime failure (exit 1), anything else (missing, unreadable, malformed)
 * the user's input (exit 2). */
int cli_curves_input_error(const char *cmd, int status, const shellbd_error *err);

/* Writes a double as %.17g, or nothing (an empty cell) when it is NaN. */
void cli_print_cell(FILE *f, double value);

#endif
