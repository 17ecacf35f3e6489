/* hessian.c: the analytic Hessian of the shell energy (shellbd/hessian.h).
 *
 * For each pair term phi(d) = k (d - l)^2 / 2 (a bond, l = rest length; or
 * Eq. 1, l = c_ij, for d < c_ij, from the kernel of pair.h) the block
 *   K = (phi'' - t) u u^T + t I,   t = phi'(d) / d = k (d - l) / d,
 * enters H_ii, H_jj with + and H_ij, H_ji with -.  Assembly: collect the
 * blocks of the terms that act (the conditions of forces.c, line for line),
 * sort them by bead pair with a counting sort over the first bead and merge
 * a bonded pair that is also in contact into one block, build each bead's
 * sorted partner list, and expand the 3x3 blocks into CSR rows. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/hessian.h"
#include "pair.h"

/* Symmetric 3x3 block: xx, yy, zz, xy, xz, yz. */
typedef struct {
  size_t i, j; /* i < j */
  double k[6];
} pair_block;

static const int sym[3][3] = { { 0, 3, 4 }, { 3, 1, 5 }, { 4, 5, 2 } };

#define DIAGONAL ((size_t) -1)

struct shellbd_hessian {
  size_t n, dim;
  size_t n_raw, n_pairs, pair_capacity;
  pair_block *raw;     /* blocks as collected */
  pair_block *pairs;   /* sorted by (i, j), merged */
  size_t *first;       /* n + 1: pairs with i == b at [first[b], first[b+1]) */
  double *diag;        /* 6 n: the diagonal blocks */
  size_t *adj_ptr;     /* n + 1 */
  size_t *cursor;      /* n */
  size_t adj_capacity;
  size_t *adj_bead;    /* partner bead of each adjacency entry */
  size_t *adj_pair;    /* its pair index, DIAGONAL for the bead itself */
  size_t nnz, capacity;
  size_t *row_ptr;     /* dim + 1 */
  size_t *col;
  double *val;
};

shellbd_hessian *shellbd_hessian_alloc(size_t n_beads)
{
  if (n_beads == 0)
    return NULL;
  shellbd_hessian *h = calloc(1, sizeof *h);
  if (h == NULL)
    return NULL;
  h->n = n_beads;
  h->dim = 3 * n_beads;
  h->pair_capacity = 8 * n_beads + 16;
  h->adj_capacity = n_beads + 2 * h->pair_capacity;
  h->capacity = 9 * h->adj_capacity;
  h->raw = malloc(h->pair_capacity * sizeof *h->raw);
  h->pairs = malloc(h->pair_capacity * sizeof *h->pairs);
  h->first = malloc((n_beads + 1) * sizeof *h->first);
  h->diag = malloc(6 * n_beads * sizeof *h->diag);
  h->adj_ptr = malloc((n_beads + 1) * sizeof *h->adj_ptr);
  h->cursor = malloc(n_beads * sizeof *h->cursor);
  h->adj_bead = malloc(h->adj_capacity * sizeof *h->adj_bead);
  h->adj_pair = malloc(h->adj_capacity * sizeof *h->adj_pair);
  h->row_ptr = malloc((h->dim + 1) * sizeof *h->row_ptr);
  h->col = malloc(h->capacity * sizeof *h->col);
  h->val = malloc(h->capacity * sizeof *h->val);
  if (h->raw == NULL || h->pairs == NULL || h->first == NULL
      || h->diag == NULL || h->adj_ptr == NULL || h->cursor == NULL
      || h->adj_bead == NULL || h->adj_pair == NULL || h->row_ptr == NULL
      || h->col == NULL || h->val == NULL) {
    shellbd_hessian_free(h);
    return NULL;
  }
  return h;
}

void shellbd_hessian_free(shellbd_hessian *h)
{
  if (h == NULL)
    return;
  free(h->raw);
  free(h->pairs);
  free(h->first);
  free(h->diag);
  free(h->adj_ptr);
  free(h->cursor);
  free(h->adj_bead);
  free(h->adj_pair);
  free(h->row_ptr);
  free(h->col);
  free(h->val);
  free(h);
}

/* Grows a to hold count elements of size bytes (doubling); 0 on success. */
static int grow(void **a, size_t *capacity, size_t count, size_t size)
{
  if (count <= *capacity)
    return 0;
  size_t c = *capacity;
  while (c < count)
    c *= 2;
  void *p = realloc(*a, c * size);
  if (p == NULL)
    return -1;
  *a = p;
  *capacity = c;
  return 0;
}

static int grow_pairs(shellbd_hessian *h, size_t count)
{
  if (count <= h->pair_capacity)
    return 0;
  size_t c = h->pair_capacity;
  if (grow((void **) &h->raw, &c, count, sizeof *h->raw) != 0)
    return -1;
  void *p = realloc(h->pairs, c * sizeof *h->pairs);
  if (p == NULL)
    return -1;
  h->pairs = p;
  h->pair_capacity = c;
  return 0;
}

/* Appends the block of a central term with phi'' = k and phi'/d = t at
 * separation (dx, dy, dz) = r_i - r_j of length d. */
static int add_block(shellbd_hessian *h, size_t i, size_t j, double k,
                     double t, double dx, double dy, double dz, double d)
{
  if (grow_pairs(h, h->n_raw + 1) != 0)
    return SHELLBD_ENOMEM;
  pair_block *b = &h->raw[h->n_raw++];
  b->i = i < j ? i : j;
  b->j = i < j ? j : i;
  double u[3] = { dx / d, dy / d, dz / d };
  double a = k - t;
  for (int p = 0; p < 3; p++)
    for (int q = p; q < 3; q++)
      b->k[sym[p][q]] = a * u[p] * u[q] + (p == q ? t : 0.0);
  return SHELLBD_OK;
}

/* Bonds: exactly the terms bond_terms() of forces.c adds. */
static int collect_bonds(shellbd_hessian *h, const shellbd_network *net,
                         const double *r)
{
  size_t n = net->n_beads;
  const double *x = r, *y = r + n, *z = r + 2 * n;
  for (size_t b = 0; b < net->n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    double d = sqrt(dx * dx + dy * dy + dz * dz);
    double stretch = d - net->rest_length[b];
    if (d == 0 || (net->bond_kind[b] == SHELLBD_BOND_PULL && stretch <= 0))
      continue;
    double k = net->stiffness[b];
    if (k == 0)
      continue;
    if (add_block(h, i, j, k, k * stretch / d, dx, dy, dz, d) != SHELLBD_OK)
      return SHELLBD_ENOMEM;
  }
  return SHELLBD_OK;
}

/* Eq. 1 for one pair (pair.h): U'' and U'/d where forces.c adds its force
 * (in contact, d > 0); and with margin > 0 a pair with c <= d < c + margin
 * adds the normal stiffness k u u^T it will have once it touches (the
 * model of shellbd_hessian_compute_model). */
static int collect_pair(shellbd_hessian *h, const shellbd_network *net,
                        const shellbd_pair_table *t, const double *r,
                        size_t i, size_t j, double margin)
{
  size_t n = net->n_beads;
  int si = net->species[i], sj = net->species[j];
  double c = t->contact[si][sj], reach = c + margin;
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
         dz = r[2 * n + i] - r[2 * n + j];
  double d2 = dx * dx + dy * dy + dz * dz;
  if (!shellbd_pair_in_contact(d2, reach) || d2 == 0)
    return SHELLBD_OK;
  double k = t->k[si][sj];
  if (k == 0)
    return SHELLBD_OK;
  double d = sqrt(d2);
  double curvature = shellbd_pair_curvature(k);
  if (d >= c) /* within the margin, not yet in contact */
    return add_block(h, i, j, curvature, 0.0, dx, dy, dz, d);
  return add_block(h, i, j, curvature, shellbd_pair_slope(k, c, d) / d, dx,
                   dy, dz, d);
}

static int collect_repulsion(shellbd_hessian *h, const shellbd_network *net,
                             const double *r, shellbd_neighbours *nl,
                             double margin)
{
  shellbd_pair_table table;
  shellbd_pair_table_fill(net, &table);
  if (nl == NULL) {
    for (size_t i = 0; i < net->n_beads; i++)
      for (size_t j = i + 1; j < net->n_beads; j++)
        if (collect_pair(h, net, &table, r, i, j, margin))
          return SHELLBD_ENOMEM;
    return SHELLBD_OK;
  }
  size_t count = shellbd_neighbours_count(nl);
  const size_t *first = shellbd_neighbours_first(nl);
  const size_t *second = shellbd_neighbours_second(nl);
  for (size_t p = 0; p < count; p++)
    if (collect_pair(h, net, &table, r, first[p], second[p], margin))
      return SHELLBD_ENOMEM;
  return SHELLBD_OK;
}

/* Counting sort of raw by i into pairs, then per bead an insertion sort by
 * j merging equal pairs (a bond also in contact): sorted, unique pairs, and
 * first[] indexing them by their first bead. */
static void sort_and_merge(shellbd_hessian *h)
{
  size_t n = h->n;
  size_t *first = h->first;
  memset(first, 0, (n + 1) * sizeof *first);
  for (size_t p = 0; p < h->n_raw; p++)
    first[h->raw[p].i + 1]++;
  for (size_t b = 0; b < n; b++)
    first[b + 1] += first[b];
  for (size_t b = 0; b < n; b++)
    h->cursor[b] = first[b];
  for (size_t p = 0; p < h->n_raw; p++)
    h->pairs[h->cursor[h->raw[p].i]++] = h->raw[p];
  size_t out = 0;
  for (size_t b = 0; b < n; b++) {
    size_t begin = first[b], end = first[b + 1];
    for (size_t a = begin + 1; a < end; a++) {
      pair_block key = h->pairs[a];
      size_t c = a;
      while (c > begin && h->pairs[c - 1].j > key.j) {
        h->pairs[c] = h->pairs[c - 1];
        c--;
      }
      h->pairs[c] = key;
    }
    first[b] = out;
    for (size_t a = begin; a < end; a++) {
      if (out > first[b] && h->pairs[out - 1].j == h->pairs[a].j) {
        for (int s = 0; s < 6; s++)
          h->pairs[out - 1].k[s] += h->pairs[a].k[s];
      } else {
        h->pairs[out++] = h->pairs[a];
      }
    }
  }
  first[n] = out;
  h->n_pairs = out;
}

/* Diagonal blocks and each bead's ascending partner list (itself included):
 * the partners a < b of bead b are appended while the pairs of a are
 * visited, i.e. before b's own turn and in ascending a. */
static int build_adjacency(shellbd_hessian *h)
{
  size_t n = h->n;
  memset(h->diag, 0, 6 * n * sizeof *h->diag);
  for (size_t b = 0; b <= n; b++)
    h->adj_ptr[b] = 0;
  for (size_t p = 0; p < h->n_pairs; p++) {
    const pair_block *q = &h->pairs[p];
    for (size_t s = 0; s < 6; s++) {
      h->diag[6 * q->i + s] += q->k[s];
      h->diag[6 * q->j + s] += q->k[s];
    }
    h->adj_ptr[q->i + 1]++;
    h->adj_ptr[q->j + 1]++;
  }
  for (size_t b = 0; b < n; b++)
    h->adj_ptr[b + 1] += h->adj_ptr[b] + 1;
  size_t entries = h->adj_ptr[n];
  size_t capacity = h->adj_capacity;
  if (grow((void **) &h->adj_bead, &capacity, entries, sizeof(size_t)) != 0)
    return SHELLBD_ENOMEM;
  capacity = h->adj_capacity;
  if (grow((void **) &h->adj_pair, &capacity, entries, sizeof(size_t)) != 0)
    return SHELLBD_ENOMEM;
  h->adj_capacity = capacity;
  for (size_t b = 0; b < n; b++)
    h->cursor[b] = h->adj_ptr[b];
  for (size_t b = 0; b < n; b++) {
    size_t c = h->cursor[b]++;
    h->adj_bead[c] = b;
    h->adj_pair[c] = DIAGONAL;
    for (size_t p = h->first[b]; p < h->first[b + 1]; p++) {
      size_t j = h->pairs[p].j;
      c = h->cursor[b]++;
      h->adj_bead[c] = j;
      h->adj_pair[c] = p;
      c = h->cursor[j]++;
      h->adj_bead[c] = b;
      h->adj_pair[c] = p;
    }
  }
  return SHELLBD_OK;
}

/* Row a N + i: for b = x, y, z the partners j of i, value (a, b) of +D_i
 * or -K_ij. */
static int expand_csr(shellbd_hessian *h)
{
  size_t n = h->n;
  h->row_ptr[0] = 0;
  for (size_t a = 0; a < 3; a++)
    for (size_t i = 0; i < n; i++) {
      size_t row = a * n + i;
      h->row_ptr[row + 1] = h->row_ptr[row]
                            + 3 * (h->adj_ptr[i + 1] - h->adj_ptr[i]);
    }
  h->nnz = h->row_ptr[h->dim];
  size_t capacity = h->capacity;
  if (grow((void **) &h->col, &capacity, h->nnz, sizeof *h->col) != 0)
    return SHELLBD_ENOMEM;
  capacity = h->capacity;
  if (grow((void **) &h->val, &capacity, h->nnz, sizeof *h->val) != 0)
    return SHELLBD_ENOMEM;
  h->capacity = capacity;
  for (size_t a = 0; a < 3; a++)
    for (size_t i = 0; i < n; i++) {
      size_t e = h->row_ptr[a * n + i];
      for (size_t b = 0; b < 3; b++) {
        size_t s = (size_t) sym[a][b];
        for (size_t c = h->adj_ptr[i]; c < h->adj_ptr[i + 1]; c++) {
          size_t p = h->adj_pair[c];
          h->col[e] = b * n + h->adj_bead[c];
          h->val[e] = p == DIAGONAL ? h->diag[6 * i + s] : -h->pairs[p].k[s];
          e++;
        }
      }
    }
  return SHELLBD_OK;
}

static int assemble(shellbd_hessian *h, const shellbd_network *net,
                    const double *r, shellbd_neighbours *nl, double margin,
                    shellbd_error *err)
{
  if (net->n_beads != h->n)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "hessian: allocated for %zu beads, network has "
                             "%zu", h->n, net->n_beads);
  if (nl != NULL) {
    int status = shellbd_neighbours_update(nl, r);
    if (status != SHELLBD_OK)
      return shellbd_error_set(err, status, "hessian: neighbour list: %s",
                               shellbd_strerror(status));
  }
  h->n_raw = 0;
  if (collect_bonds(h, net, r) != SHELLBD_OK
      || collect_repulsion(h, net, r, nl, margin) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "hessian: out of memory");
  sort_and_merge(h);
  if (build_adjacency(h) != SHELLBD_OK || expand_csr(h) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "hessian: out of memory");
  return SHELLBD_OK;
}

int shellbd_hessian_compute(shellbd_hessian *h, const shellbd_network *net,
                            const double *r, shellbd_neighbours *nl,
                            shellbd_error *err)
{
  return assemble(h, net, r, nl, 0.0, err);
}

int shellbd_hessian_compute_model(shellbd_hessian *h,
                                  const shellbd_network *net, const double *r,
                                  shellbd_neighbours *nl, double margin,
                                  shellbd_error *err)
{
  if (!(margin >= 0) || !isfinite(margin))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "hessian: margin must be >= 0, got %g", margin);
  return assemble(h, net, r, nl, margin, err);
}

size_t shellbd_hessian_dim(const shellbd_hessian *h) { return h->dim; }
size_t shellbd_hessian_nnz(const shellbd_hessian *h) { return h->nnz; }
const size_t *shellbd_hessian_row_ptr(const shellbd_hessian *h)
{
  return h->row_ptr;
}
const size_t *shellbd_hessian_col(const shellbd_hessian *h) { return h->col; }
const double *shellbd_hessian_val(const shellbd_hessian *h) { return h->val; }
size_t shellbd_hessian_pairs(const shellbd_hessian *h) { return h->n_pairs; }

void shellbd_hessian_matvec(const shellbd_hessian *h, const double *v,
                            double *out)
{
  for (size_t row = 0; row < h->dim; row++) {
    double sum = 0;
    for (size_t e = h->row_ptr[row]; e < h->row_ptr[row + 1]; e++)
      sum += h->val[e] * v[h->col[e]];
    out[row] = sum;
  }
}

void shellbd_hessian_to_dense(const shellbd_hessian *h, double *a)
{
  memset(a, 0, h->dim * h->dim * sizeof *a);
  for (size_t row = 0; row < h->dim; row++)
    for (size_t e = h->row_ptr[row]; e < h->row_ptr[row + 1]; e++)
      a[row * h->dim + h->col[e]] = h->val[e];
}

double shellbd_hessian_gershgorin(const shellbd_hessian *h)
{
  double largest = 0;
  for (size_t row = 0; row < h->dim; row++) {
    double sum = 0;
    for (size_t e = h->row_ptr[row]; e < h->row_ptr[row + 1]; e++)
      sum += fabs(h->val[e]);
    if (sum > largest)
      largest = sum;
  }
  return largest;
}

/* ---- rigid modes -------------------------------------------------------- */

unsigned shellbd_hessian_symmetries(double tension)
{
  return tension == 0 ? SHELLBD_ROTATE_ALL : SHELLBD_ROTATE_X;
}

static double dot(size_t len, const double *a, const double *b)
{
  double s = 0;
  for (size_t k = 0; k < len; k++)
    s += a[k] * b[k];
  return s;
}

size_t shellbd_hessian_rigid_modes(const shellbd_network *net, const double *r,
                                   unsigned rotations, double *modes)
{
  size_t n = net->n_beads, dim = 3 * n;
  double c[3] = { 0, 0, 0 };
  for (size_t a = 0; a < 3; a++) {
    for (size_t i = 0; i < n; i++)
      c[a] += r[a * n + i];
    c[a] /= (double) n;
  }
  size_t m = 0;
  for (int mode = 0; mode < 6; mode++) {
    if (mode >= 3 && !(rotations & (1u << (mode - 3))))
      continue;
    double *v = modes + m * dim;
    memset(v, 0, dim * sizeof *v);
    if (mode < 3) {
      for (size_t i = 0; i < n; i++)
        v[(size_t) mode * n + i] = 1;
    } else {
      /* omega x (r_i - c) for omega along axis p; q, s the other two axes
       * in cyclic order: component q gets -(r_s - c_s), s gets r_q - c_q. */
      size_t p = (size_t) mode - 3, q = (p + 1) % 3, s = (p + 2) % 3;
      for (size_t i = 0; i < n; i++) {
        v[q * n + i] = -(r[s * n + i] - c[s]);
        v[s * n + i] = r[q * n + i] - c[q];
      }
    }
    double norm0 = sqrt(dot(dim, v, v));
    for (int pass = 0; pass < 2; pass++)
      for (size_t k = 0; k < m; k++) {
        double proj = dot(dim, v, modes + k * dim);
        for (size_t e = 0; e < dim; e++)
          v[e] -= proj * modes[k * dim + e];
      }
    double norm = sqrt(dot(dim, v, v));
    if (!(norm > 1e-10 * norm0) || norm0 == 0)
      continue; /* no such rotation for this geometry */
    for (size_t e = 0; e < dim; e++)
      v[e] /= norm;
    m++;
  }
  return m;
}

/* ---- dense eigenvalues ---------------------------------------------------- */

/* LAPACK's symmetric eigen-solver (MRRR), with gfortran's hidden lengths of
 * the three character arguments. */
extern void dsyevr_(const char *jobz, const char *range, const char *uplo,
                    const int *n, double *a, const int *lda, const double *vl,
                    const double *vu, const int *il, const int *iu,
                    const double *abstol, int *m, double *w, double *z,
                    const int *ldz, int *isuppz, double *work,
                    const int *lwork, int *iwork, const int *liwork,
                    int *info, size_t jobz_len, size_t range_len,
                    size_t uplo_len);

struct shellbd_hessian_eigen {
  size_t dim, k_max;
  double *a;       /* dim x dim */
  double *w;       /* dim eigenvalues */
  double *z;       /* dim x k_max eigenvectors */
  int *isuppz;     /* 2 k_max */
  double *work;
  int *iwork;
  int lwork, liwork;
  double *hq, *zq; /* dim x SHELLBD_MAX_RIGID_MODES each */
};

shellbd_hessian_eigen *shellbd_hessian_eigen_alloc(size_t n_beads,
                                                   size_t k_max)
{
  size_t dim = 3 * n_beads;
  if (n_beads == 0 || k_max == 0 || k_max > dim || dim > 46000)
    return NULL; /* dim^2 must fit an int for LAPACK */
  shellbd_hessian_eigen *w = calloc(1, sizeof *w);
  if (w == NULL)
    return NULL;
  w->dim = dim;
  w->k_max = k_max;
  w->a = malloc(dim * dim * sizeof *w->a);
  w->w = malloc(dim * sizeof *w->w);
  w->z = malloc(dim * k_max * sizeof *w->z);
  w->isuppz = malloc(2 * k_max * sizeof *w->isuppz);
  w->hq = malloc(dim * SHELLBD_MAX_RIGID_MODES * sizeof *w->hq);
  w->zq = malloc(dim * SHELLBD_MAX_RIGID_MODES * sizeof *w->zq);
  if (w->a == NULL || w->w == NULL || w->z == NULL || w->isuppz == NULL
      || w->hq == NULL || w->zq == NULL) {
    shellbd_hessian_eigen_free(w);
    return NULL;
  }
  /* Workspace query. */
  int n = (int) dim, il = 1, iu = (int) k_max, m = 0, info = 0, query = -1;
  int iwork_size = 0;
  double vl = 0, vu = 0, abstol = 0, work_size = 0;
  dsyevr_("V", "I", "U", &n, w->a, &n, &vl, &vu, &il, &iu, &abstol, &m,
          w->w, w->z, &n, w->isuppz, &work_size, &query, &iwork_size, &query,
          &info, 1, 1, 1);
  if (info != 0) {
    shellbd_hessian_eigen_free(w);
    return NULL;
  }
  w->lwork = (int) work_size;
  w->liwork = iwork_size;
  w->work = malloc((size_t) w->lwork * sizeof *w->work);
  w->iwork = malloc((size_t) w->liwork * sizeof *w->iwork);
  if (w->work == NULL || w->iwork == NULL) {
    shellbd_hessian_eigen_free(w);
    return NULL;
  }
  return w;
}

void shellbd_hessian_eigen_free(shellbd_hessian_eigen *w)
{
  if (w == NULL)
    return;
  free(w->a);
  free(w->w);
  free(w->z);
  free(w->isuppz);
  free(w->work);
  free(w->iwork);
  free(w->hq);
  free(w->zq);
  free(w);
}

int shellbd_hessian_eigen_lowest(shellbd_hessian_eigen *w,
                                 const shellbd_hessian *h, const double *modes,
                                 size_t m, size_t k, double *lambda,
                                 double *vectors, shellbd_error *err)
{
  size_t dim = h->dim;
  if (dim != w->dim || m > SHELLBD_MAX_RIGID_MODES || k == 0 || k > w->k_max
      || k > dim - m)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "hessian eigen: k = %zu of dimension %zu with %zu "
                             "modes (workspace: dimension %zu, k <= %zu)",
                             k, dim, m, w->dim, w->k_max);
  /* B = H - Q W^T - W Q^T + Q (G + alpha I) Q^T with W = H Q, G = Q^T W:
   * B_pq = H_pq + sum_k (Z_pk Q_qk - Q_pk W_qk), Z = Q (G + alpha I) - W. */
  double alpha = shellbd_hessian_gershgorin(h) + 1.0;
  double *hq = w->hq, *zq = w->zq;
  for (size_t c = 0; c < m; c++)
    shellbd_hessian_matvec(h, modes + c * dim, hq + c * dim);
  for (size_t c = 0; c < m; c++) {
    for (size_t p = 0; p < dim; p++)
      zq[c * dim + p] = alpha * modes[c * dim + p] - hq[c * dim + p];
    for (size_t d = 0; d < m; d++) {
      double g = dot(dim, modes + d * dim, hq + c * dim);
      for (size_t p = 0; p < dim; p++)
        zq[c * dim + p] += modes[d * dim + p] * g;
    }
  }
  shellbd_hessian_to_dense(h, w->a);
  for (size_t q = 0; q < dim; q++)
    for (size_t p = 0; p < dim; p++) {
      double s = 0;
      for (size_t c = 0; c < m; c++)
        s += zq[c * dim + p] * modes[c * dim + q]
             - modes[c * dim + p] * hq[c * dim + q];
      w->a[q * dim + p] += s;
    }
  int n = (int) dim, il = 1, iu = (int) k, found = 0, info = 0;
  double vl = 0, vu = 0, abstol = 0;
  dsyevr_(vectors != NULL ? "V" : "N", "I", "U", &n, w->a, &n, &vl, &vu, &il,
          &iu, &abstol, &found, w->w, w->z, &n, w->isuppz, w->work, &w->lwork,
          w->iwork, &w->liwork, &info, 1, 1, 1);
  if (info != 0 || found != (int) k)
    return shellbd_error_set(err, SHELLBD_ESOLVER,
                             "hessian eigen: LAPACK dsyevr info = %d, %d of %zu "
                             "eigenvalues", info, found, k);
  memcpy(lambda, w->w, k * sizeof *lambda);
  if (vectors != NULL)
    memcpy(vectors, w->z, k * dim * sizeof *vectors);
  return SHELLBD_OK;
}
