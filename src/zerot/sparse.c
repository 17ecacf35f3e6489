/* sparse.c: H and the matrices the solvers factor, built from it.
 *
 * H (shellbd_hessian_compute: the second derivatives of Eq. 1's pair
 * repulsion, the bond springs and the load) is symmetric, in CSR with every
 * row sorted.  The KLU solvers take CSR SUNMatrix copies of
 *   scale H                                  (CVODE's Jacobian -H/zeta),
 *   H + shift I on the free rows, beta e_k on the pinned ones (KINSOL's
 *   Jacobian; without the pinned columns, the symmetric matrix of the
 *   inertia test),
 *   [H + shift I, beta C; beta C^T, 0]       (the bordered solves);
 * the last two write their rows of H + shift I with one helper, put_row.
 * CHOLMOD takes upper triangles (cholesky.h).  Each KLU solver records the
 * pattern and pins it last analysed (zerot_pattern) so that a new symbolic
 * analysis is asked for exactly when they change. */
#include <stdlib.h>
#include <string.h>

#include "zerot_private.h"

/* ---- the analysed pattern ----------------------------------------------- */

void zerot_pattern_free(zerot_pattern *pt)
{
  free(pt->row_ptr);
  free(pt->col);
}

int zerot_pattern_alloc(zerot_pattern *pt, size_t dim)
{
  pt->dim = dim;
  pt->valid = 0;
  pt->capacity = 0;
  pt->col = NULL;
  pt->row_ptr = malloc((dim + 1) * sizeof *pt->row_ptr);
  return pt->row_ptr == NULL ? -1 : 0;
}

/* 1 when h's pattern or the pins differ from the stored ones (which they
 * replace), 0 when the same, -1 when out of memory. */
int zerot_pattern_update(zerot_pattern *pt, const shellbd_hessian *h,
                         const size_t *pins, size_t n_pins)
{
  size_t nnz = shellbd_hessian_nnz(h);
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  if (pt->valid && pt->nnz == nnz && pt->n_pins == n_pins
      && (n_pins == 0 || memcmp(pt->pins, pins, n_pins * sizeof *pins) == 0)
      && memcmp(pt->row_ptr, row_ptr, (pt->dim + 1) * sizeof *row_ptr) == 0
      && memcmp(pt->col, col, nnz * sizeof *col) == 0)
    return 0;
  if (nnz > pt->capacity) {
    size_t *c = realloc(pt->col, nnz * sizeof *c);
    if (c == NULL)
      return -1;
    pt->col = c;
    pt->capacity = nnz;
  }
  memcpy(pt->row_ptr, row_ptr, (pt->dim + 1) * sizeof *row_ptr);
  memcpy(pt->col, col, nnz * sizeof *col);
  pt->nnz = nnz;
  pt->n_pins = n_pins;
  if (n_pins > 0)
    memcpy(pt->pins, pins, n_pins * sizeof *pins);
  pt->valid = 1;
  return 1;
}

/* A new symbolic analysis at k's next setup (pattern of nnz entries); 0 on
 * success. */
int zerot_klu_reanalyse(zerot_klu *k, size_t nnz)
{
  return SUNLinSol_KLUReInit(k->klu, k->a, (sunindextype) nnz,
                             SUNKLU_REINIT_PARTIAL);
}

/* ---- CSR matrices for KLU ----------------------------------------------- */

/* The arrays of a CSR SUNMatrix and of H. */
typedef struct {
  sunindextype *ap, *ai;
  shellbd_sunreal *ax;
} csr_out;

typedef struct {
  const size_t *row_ptr, *col;
  const double *val;
} csr_in;

/* Room for nnz entries in a, and its arrays in *out; -1 when out of
 * memory. */
static int csr_open(SUNMatrix a, size_t nnz, csr_out *out)
{
  if ((size_t) SUNSparseMatrix_NNZ(a) < nnz
      && SUNSparseMatrix_Reallocate(a, (sunindextype) nnz) != 0)
    return -1;
  out->ap = SUNSparseMatrix_IndexPointers(a);
  out->ai = SUNSparseMatrix_IndexValues(a);
  out->ax = SUNSparseMatrix_Data(a);
  return 0;
}

static csr_in csr_of(const shellbd_hessian *h)
{
  return (csr_in) { .row_ptr = shellbd_hessian_row_ptr(h),
                    .col = shellbd_hessian_col(h),
                    .val = shellbd_hessian_val(h) };
}

/* Row `row` of H + shift I into out from entry e on, without the columns
 * flagged in skip (NULL: all); the next free entry. */
static size_t put_row(const csr_out *out, size_t e, const csr_in *h,
                      size_t row, double shift, const unsigned char *skip)
{
  for (size_t k = h->row_ptr[row]; k < h->row_ptr[row + 1]; k++) {
    if (skip != NULL && skip[h->col[k]])
      continue;
    out->ai[e] = (sunindextype) h->col[k];
    out->ax[e++] = h->val[k] + (h->col[k] == row ? shift : 0.0);
  }
  return e;
}

/* a = scale H (3N x 3N CSR). */
int zerot_fill_scaled(SUNMatrix a, const shellbd_hessian *h, double scale)
{
  size_t dim = shellbd_hessian_dim(h), nnz = shellbd_hessian_nnz(h);
  csr_out out;
  if (csr_open(a, nnz, &out) != 0)
    return -1;
  csr_in in = csr_of(h);
  for (size_t row = 0; row <= dim; row++)
    out.ap[row] = (sunindextype) in.row_ptr[row];
  for (size_t e = 0; e < nnz; e++) {
    out.ai[e] = (sunindextype) in.col[e];
    out.ax[e] = scale * in.val[e];
  }
  return 0;
}

/* a = H + shift I on the rows of the free coordinates of the gauge, beta
 * e_k on the pinned rows k.  With the pinned columns (drop_pinned_columns
 * 0): KINSOL's Jacobian dG/dr, not symmetric.  Without them: the symmetric
 * matrix of the inertia test, H_free + shift I with a positive pivot beta
 * for each pinned coordinate. */
int zerot_fill_pinned(const shellbd_zerot *z, SUNMatrix a, double shift,
                      int drop_pinned_columns)
{
  csr_out out;
  if (csr_open(a, shellbd_hessian_nnz(z->h), &out) != 0)
    return -1;
  csr_in in = csr_of(z->h);
  const unsigned char *skip = drop_pinned_columns ? z->pinned : NULL;
  size_t e = 0;
  for (size_t row = 0; row < z->dim; row++) {
    out.ap[row] = (sunindextype) e;
    if (z->pinned[row]) {
      out.ai[e] = (sunindextype) row;
      out.ax[e++] = z->beta;
      continue;
    }
    e = put_row(&out, e, &in, row, shift, skip);
  }
  out.ap[z->dim] = (sunindextype) e;
  return 0;
}

/* a = [H + shift I, beta Q; beta Q^T, 0] with the first m of the N_BORDER
 * border rows active and the others the identity (a fixed pattern for any
 * m: every border entry is stored). */
int zerot_fill_bordered(const shellbd_zerot *z, SUNMatrix a, double shift,
                        const double *modes, size_t m)
{
  size_t dim = z->dim;
  csr_out out;
  if (csr_open(a, zerot_bordered_nnz(z), &out) != 0)
    return -1;
  csr_in in = csr_of(z->h);
  size_t e = 0;
  for (size_t row = 0; row < dim; row++) {
    out.ap[row] = (sunindextype) e;
    e = put_row(&out, e, &in, row, shift, NULL);
    for (size_t b = 0; b < N_BORDER; b++) {
      out.ai[e] = (sunindextype) (dim + b);
      out.ax[e++] = b < m ? z->beta * modes[b * dim + row] : 0.0;
    }
  }
  for (size_t b = 0; b < N_BORDER; b++) {
    out.ap[dim + b] = (sunindextype) e;
    for (size_t c = 0; c < dim; c++) {
      out.ai[e] = (sunindextype) c;
      out.ax[e++] = b < m ? z->beta * modes[b * dim + c] : 0.0;
    }
    out.ai[e] = (sunindextype) (dim + b);
    out.ax[e++] = b < m ? 0.0 : 1.0;
  }
  out.ap[dim + N_BORDER] = (sunindextype) e;
  return 0;
}

size_t zerot_bordered_nnz(const shellbd_zerot *z)
{
  return shellbd_hessian_nnz(z->h) + 2 * N_BORDER * z->dim + N_BORDER;
}

/* ---- CHOLMOD's upper triangles ---------------------------------------------
 * H and the matrices built from it are symmetric with every row sorted, so
 * the entries j <= i of CSR row i are, ascending, column i of the upper
 * triangle in compressed sparse columns (cholesky.h). */

/* The upper triangle of a symmetric CSR SUNMatrix (CVODE's I - gamma J). */
int zerot_chol_fill_matrix(shellbd_cholesky *c, SUNMatrix a)
{
  size_t dim = (size_t) SUNSparseMatrix_Rows(a);
  const sunindextype *ap = SUNSparseMatrix_IndexPointers(a);
  const sunindextype *ai = SUNSparseMatrix_IndexValues(a);
  const shellbd_sunreal *ax = SUNSparseMatrix_Data(a);
  if (shellbd_cholesky_reserve(c, dim, (size_t) ap[dim]) != 0)
    return -1;
  long *cp = shellbd_cholesky_colptr(c), *ci = shellbd_cholesky_rowind(c);
  double *cx = shellbd_cholesky_values(c);
  size_t e = 0;
  for (size_t row = 0; row < dim; row++) {
    cp[row] = (long) e;
    for (sunindextype k = ap[row]; k < ap[row + 1] && (size_t) ai[k] <= row;
         k++) {
      ci[e] = (long) ai[k];
      cx[e++] = ax[k];
    }
  }
  cp[dim] = (long) e;
  return 0;
}

/* The upper triangle of H + shift I on the free coordinates of the gauge,
 * beta on the pinned diagonal: zerot_fill_pinned's matrix without the
 * pinned columns (and the symmetric part of the one with them), stored on
 * the pattern of H itself (the entries of pinned rows and columns kept as
 * zeros), so that a new gauge does not change the pattern and needs no new
 * analysis. */
int zerot_chol_fill_pinned(const shellbd_zerot *z, shellbd_cholesky *c,
                           double shift)
{
  const shellbd_hessian *h = z->h;
  const size_t *row_ptr = shellbd_hessian_row_ptr(h);
  const size_t *col = shellbd_hessian_col(h);
  const double *val = shellbd_hessian_val(h);
  if (shellbd_cholesky_reserve(c, z->dim, shellbd_hessian_nnz(h)) != 0)
    return -1;
  long *cp = shellbd_cholesky_colptr(c), *ci = shellbd_cholesky_rowind(c);
  double *cx = shellbd_cholesky_values(c);
  size_t e = 0;
  for (size_t row = 0; row < z->dim; row++) {
    cp[row] = (long) e;
    for (size_t k = row_ptr[row]; k < row_ptr[row + 1] && col[k] <= row;
         k++) {
      ci[e] = (long) col[k];
      if (col[k] == row)
        cx[e++] = z->pinned[row] ? z->beta : val[k] + shift;
      else
        cx[e++] = z->pinned[row] || z->pinned[col[k]] ? 0.0 : val[k];
    }
  }
  cp[z->dim] = (long) e;
  return 0;
}
