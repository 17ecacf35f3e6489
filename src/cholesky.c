/* src/cholesky.c: CHOLMOD's simplicial LDL^T for the symmetric positive
 * definite systems of src/zerot/ (src/cholesky.h). */
#include "cholesky.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cholmod.h>

_Static_assert(sizeof(SuiteSparse_long) == sizeof(long),
               "SuiteSparse_long must be long");

struct shellbd_cholesky {
  cholmod_common cc;
  int started;
  cholmod_sparse *a;       /* the caller's upper triangle (stype 1) */
  cholmod_factor *l;       /* analysed for `pattern` */
  int factored;            /* l holds a positive definite factorisation */
  size_t n, capacity;
  long *pattern_p, *pattern_i; /* the pattern l was analysed for */
  size_t pattern_n, pattern_nnz, pattern_capacity;
  int analysed;
  cholmod_dense *x, *y, *e; /* solve2's workspaces */
  double *rhs;             /* n: b copied (b may be x) */
  long factorizations, analyses;
};

shellbd_cholesky *shellbd_cholesky_alloc(void)
{
  shellbd_cholesky *c = calloc(1, sizeof *c);
  if (c == NULL)
    return NULL;
  if (!cholmod_l_start(&c->cc)) {
    free(c);
    return NULL;
  }
  c->started = 1;
  /* Silent: a matrix that is not positive definite is an answer here, not
   * an error (the caller falls back); failures are seen in the status. */
  c->cc.print = 0;
  c->cc.error_handler = NULL;
  /* LDL^T, simplicial: its pivots are the d_k tested below.  (Supernodal
   * LL^T is no faster with the reference BLAS at these sizes: 0.13 s
   * against 0.12 s at N = 4000, docs/performance.md.) */
  c->cc.supernodal = CHOLMOD_SIMPLICIAL;
  c->cc.final_ll = 0;
  c->cc.nmethods = 1;
  c->cc.method[0].ordering = CHOLMOD_METIS;
  return c;
}

void shellbd_cholesky_free(shellbd_cholesky *c)
{
  if (c == NULL)
    return;
  if (c->started) {
    cholmod_l_free_factor(&c->l, &c->cc);
    cholmod_l_free_sparse(&c->a, &c->cc);
    cholmod_l_free_dense(&c->x, &c->cc);
    cholmod_l_free_dense(&c->y, &c->cc);
    cholmod_l_free_dense(&c->e, &c->cc);
    cholmod_l_finish(&c->cc);
  }
  free(c->pattern_p);
  free(c->pattern_i);
  free(c->rhs);
  free(c);
}

int shellbd_cholesky_reserve(shellbd_cholesky *c, size_t n, size_t nnz)
{
  if (nnz < 1)
    nnz = 1;
  if (c->a != NULL && c->n == n && c->capacity >= nnz)
    return 0;
  if (c->a != NULL && c->n == n) {
    size_t grown = nnz + nnz / 2;
    if (!cholmod_l_reallocate_sparse(grown, c->a, &c->cc))
      return -1;
    c->capacity = grown;
    return 0;
  }
  cholmod_l_free_sparse(&c->a, &c->cc);
  free(c->rhs);
  c->rhs = malloc((n > 0 ? n : 1) * sizeof *c->rhs);
  c->a = cholmod_l_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, &c->cc);
  if (c->a == NULL || c->rhs == NULL)
    return -1;
  c->n = n;
  c->capacity = nnz;
  c->analysed = 0;
  c->factored = 0;
  return 0;
}

long *shellbd_cholesky_colptr(shellbd_cholesky *c) { return c->a->p; }
long *shellbd_cholesky_rowind(shellbd_cholesky *c) { return c->a->i; }
double *shellbd_cholesky_values(shellbd_cholesky *c) { return c->a->x; }

long shellbd_cholesky_factorizations(const shellbd_cholesky *c)
{
  return c->factorizations;
}

long shellbd_cholesky_analyses(const shellbd_cholesky *c)
{
  return c->analyses;
}

/* 1 when the pattern in a differs from the one analysed; the new one is
 * recorded (0 on equality, -1 on memory). */
static int pattern_changed(shellbd_cholesky *c)
{
  const long *p = c->a->p, *i = c->a->i;
  size_t n = c->n, nnz = (size_t) p[n];
  if (c->analysed && c->pattern_n == n && c->pattern_nnz == nnz
      && memcmp(c->pattern_p, p, (n + 1) * sizeof *p) == 0
      && memcmp(c->pattern_i, i, nnz * sizeof *i) == 0)
    return 0;
  if (c->pattern_capacity < nnz || c->pattern_n != n) {
    free(c->pattern_p);
    free(c->pattern_i);
    c->pattern_p = malloc((n + 1) * sizeof *c->pattern_p);
    c->pattern_i = malloc(nnz * sizeof *c->pattern_i);
    c->pattern_capacity = nnz;
    if (c->pattern_p == NULL || c->pattern_i == NULL) {
      c->pattern_capacity = 0;
      c->analysed = 0;
      return -1;
    }
  }
  memcpy(c->pattern_p, p, (n + 1) * sizeof *p);
  memcpy(c->pattern_i, i, nnz * sizeof *i);
  c->pattern_n = n;
  c->pattern_nnz = nnz;
  return 1;
}

static int analyse(shellbd_cholesky *c)
{
  cholmod_l_free_factor(&c->l, &c->cc);
  c->analysed = 0;
  c->cc.nmethods = 1;
  c->cc.method[0].ordering = CHOLMOD_METIS;
  c->l = cholmod_l_analyze(c->a, &c->cc);
  if (c->l == NULL && c->cc.status == CHOLMOD_NOT_INSTALLED) {
    /* A CHOLMOD built without METIS: AMD. */
    c->cc.method[0].ordering = CHOLMOD_AMD;
    c->l = cholmod_l_analyze(c->a, &c->cc);
  }
  if (c->l == NULL)
    return -1;
  c->analyses++;
  c->analysed = 1;
  return 0;
}

int shellbd_cholesky_factor(shellbd_cholesky *c)
{
  c->factored = 0;
  if (c->a == NULL)
    return -1;
  cholmod_sparse *a = c->a;
  a->nzmax = c->capacity;
  a->sorted = 1;
  a->packed = 1;
  int changed = pattern_changed(c);
  if (changed < 0)
    return -1;
  if (changed && analyse(c) != 0)
    return -1;
  c->factorizations++;
  if (!cholmod_l_factorize(a, c->l, &c->cc)) {
    /* The factor keeps its symbolic part; a numeric failure other than a
     * zero pivot (memory) invalidates the analysis too. */
    if (c->cc.status < CHOLMOD_OK)
      c->analysed = 0;
    return c->cc.status == CHOLMOD_OUT_OF_MEMORY ? -1 : 1;
  }
  if (c->cc.status == CHOLMOD_NOT_POSDEF || c->l->minor < c->n)
    return 1;
  if (c->l->is_super || c->l->is_ll)
    return -1; /* not the factor asked for */
  const long *lp = c->l->p, *li = c->l->i;
  const double *lx = c->l->x;
  for (size_t j = 0; j < c->n; j++) {
    long k = lp[j];
    if (li[k] != (long) j || !(lx[k] > 0) || !isfinite(lx[k]))
      return 1;
  }
  c->factored = 1;
  return 0;
}

int shellbd_cholesky_solve(shellbd_cholesky *c, const double *b, double *x)
{
  if (!c->factored)
    return -1;
  memcpy(c->rhs, b, c->n * sizeof *b);
  cholmod_dense rhs = {
    .nrow = c->n, .ncol = 1, .nzmax = c->n, .d = c->n, .x = c->rhs,
    .z = NULL, .xtype = CHOLMOD_REAL, .dtype = CHOLMOD_DOUBLE
  };
  if (!cholmod_l_solve2(CHOLMOD_A, c->l, &rhs, NULL, &c->x, NULL, &c->y,
                        &c->e, &c->cc))
    return -1;
  memcpy(x, c->x->x, c->n * sizeof *x);
  return 0;
}
