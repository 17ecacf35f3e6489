/* src/cholesky.h (private, not installed): sparse LDL^T of a symmetric
 * positive definite matrix by CHOLMOD, for the zero-temperature solver's
 * linear systems (src/zerot/; docs/zerot.md, "Cost").
 *
 * The caller writes the upper triangle of the matrix in compressed sparse
 * columns (column j: the rows i <= j, ascending) into the arrays of
 * shellbd_cholesky_reserve and calls shellbd_cholesky_factor.  The
 * fill-reducing ordering (METIS nested dissection, AMD when CHOLMOD has no
 * METIS) and the symbolic analysis are computed again only when the pattern
 * differs from the one last analysed: once per contact topology.  The
 * factorisation is simplicial LDL^T without pivoting; it is kept only when
 * every pivot d_k is positive and finite, i.e. when the matrix is positive
 * definite (Sylvester), where the elimination is as backward stable as
 * Cholesky's.  Otherwise the caller falls back on its pivoting solver. */
#ifndef SHELLBD_CHOLESKY_H
#define SHELLBD_CHOLESKY_H

#include <stddef.h>

typedef struct shellbd_cholesky shellbd_cholesky;

/* NULL when memory runs out. */
shellbd_cholesky *shellbd_cholesky_alloc(void);
void shellbd_cholesky_free(shellbd_cholesky *c);

/* Room for an n x n upper triangle of nnz entries; 0, or -1 when memory
 * runs out.  The arrays stay valid until the next reserve. */
int shellbd_cholesky_reserve(shellbd_cholesky *c, size_t n, size_t nnz);
long *shellbd_cholesky_colptr(shellbd_cholesky *c); /* n + 1 */
long *shellbd_cholesky_rowind(shellbd_cholesky *c); /* nnz */
double *shellbd_cholesky_values(shellbd_cholesky *c);  /* nnz */

/* Factorises the matrix written (colptr[n] entries).  0: positive
 * definite, factor kept; 1: not positive definite (a pivot <= 0 or not
 * finite), no factor; -1: CHOLMOD failed (memory). */
int shellbd_cholesky_factor(shellbd_cholesky *c);

/* x = A^-1 b with the kept factor (b and x may be the same array); 0, or
 * -1 without a factor or when CHOLMOD fails. */
int shellbd_cholesky_solve(shellbd_cholesky *c, const double *b, double *x);

/* Numeric factorisations and symbolic analyses so far. */
long shellbd_cholesky_factorizations(const shellbd_cholesky *c);
long shellbd_cholesky_analyses(const shellbd_cholesky *c);

#endif
