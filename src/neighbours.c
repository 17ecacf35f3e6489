/* neighbours.c: cell-list neighbour pairs with a Verlet skin
 * (shellbd/neighbours.h).
 *
 * Rebuild: bin beads into a grid of cubic cells of side >= cutoff + skin over
 * their bounding box (a counting sort, which also copies the positions in
 * cell order); then, cell by cell, collect for each bead i of the cell the
 * j > i of the 27 surrounding cells closer than cutoff + skin, sorted; then
 * place these runs in bead order, so the list is ordered by (i, j).  Going
 * cell by cell keeps the 27-cell block in cache for all beads of a cell, and
 * in cell order the three cells of a row of the block are consecutive: nine
 * contiguous runs of positions.  The test "j > i and closer than
 * cutoff + skin" is taken without a branch (the slot is always written and
 * kept only when the test holds), since j > i is a coin toss for the branch
 * predictor.  The list is the same whatever the order of the search: every
 * pair closer than cutoff + skin, each once, sorted.
 *
 * The grid never has more than 8N + 64 cells (the side grows for sparse
 * configurations such as the 2R sphere at the start of construction), so all
 * storage but the pair list is allocated once; the pair list grows
 * geometrically when a rebuild needs more room than it ever had.
 *
 * Update: the list is kept while every bead is within skin/2 of where it was
 * at the last rebuild (one pass over the positions, stopping at the first
 * bead that is not).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/neighbours.h"

struct shellbd_neighbours {
  size_t n;
  double cutoff, skin;
  double *reference;       /* 3n positions at the last rebuild */
  int valid;
  size_t max_cells;
  size_t *cell_of;         /* n: cell of each bead */
  size_t *cell_start;      /* max_cells + 1: first entry of each cell */
  size_t *cell_beads;      /* n: beads in cell order (index order within) */
  double *cell_r;          /* 3n: their positions, x block, y block, z block */
  size_t *run_start;       /* n: where each bead's partners are in scratch */
  size_t count, capacity;
  size_t *first, *second;  /* capacity */
  size_t *scratch;         /* capacity: partners in cell order */
  size_t rebuilds;
};

shellbd_neighbours *shellbd_neighbours_alloc(size_t n_beads, double cutoff,
                                             double skin, shellbd_error *err)
{
  if (n_beads == 0) {
    shellbd_error_set(err, SHELLBD_EINVAL, "neighbour list: no beads");
    return NULL;
  }
  if (!(cutoff > 0) || !isfinite(cutoff)) {
    shellbd_error_set(err, SHELLBD_EINVAL, "neighbour list: cutoff must be "
                      "> 0 and finite, got %g", cutoff);
    return NULL;
  }
  if (!(skin >= 0) || !isfinite(skin)) {
    shellbd_error_set(err, SHELLBD_EINVAL, "neighbour list: skin must be "
                      ">= 0 and finite, got %g", skin);
    return NULL;
  }
  shellbd_neighbours *nl = calloc(1, sizeof *nl);
  if (nl == NULL) {
    shellbd_error_set(err, SHELLBD_ENOMEM, "neighbour list: %zu beads: out "
                      "of memory", n_beads);
    return NULL;
  }
  nl->n = n_beads;
  nl->cutoff = cutoff;
  nl->skin = skin;
  nl->max_cells = 8 * n_beads + 64;
  nl->capacity = 8 * n_beads + 16;
  nl->reference = malloc(3 * n_beads * sizeof *nl->reference);
  nl->cell_of = malloc(n_beads * sizeof *nl->cell_of);
  nl->cell_start = malloc((nl->max_cells + 1) * sizeof *nl->cell_start);
  nl->cell_beads = malloc(n_beads * sizeof *nl->cell_beads);
  nl->cell_r = malloc(3 * n_beads * sizeof *nl->cell_r);
  nl->run_start = malloc(n_beads * sizeof *nl->run_start);
  nl->first = malloc(nl->capacity * sizeof *nl->first);
  nl->second = malloc(nl->capacity * sizeof *nl->second);
  nl->scratch = malloc(nl->capacity * sizeof *nl->scratch);
  if (nl->reference == NULL || nl->cell_of == NULL || nl->cell_start == NULL
      || nl->cell_beads == NULL || nl->cell_r == NULL || nl->run_start == NULL
      || nl->first == NULL || nl->second == NULL || nl->scratch == NULL) {
    shellbd_neighbours_free(nl);
    shellbd_error_set(err, SHELLBD_ENOMEM, "neighbour list: %zu beads: out "
                      "of memory", n_beads);
    return NULL;
  }
  return nl;
}

void shellbd_neighbours_free(shellbd_neighbours *nl)
{
  if (nl == NULL)
    return;
  free(nl->reference);
  free(nl->cell_of);
  free(nl->cell_start);
  free(nl->cell_beads);
  free(nl->cell_r);
  free(nl->run_start);
  free(nl->first);
  free(nl->second);
  free(nl->scratch);
  free(nl);
}

void shellbd_neighbours_invalidate(shellbd_neighbours *nl)
{
  nl->valid = 0;
}

/* Doubles the pair storage. */
static int grow(shellbd_neighbours *nl)
{
  size_t capacity = 2 * nl->capacity;
  size_t *scratch = realloc(nl->scratch, capacity * sizeof *scratch);
  if (scratch == NULL)
    return SHELLBD_ENOMEM;
  nl->scratch = scratch;
  size_t *first = realloc(nl->first, capacity * sizeof *first);
  if (first == NULL)
    return SHELLBD_ENOMEM;
  nl->first = first;
  size_t *second = realloc(nl->second, capacity * sizeof *second);
  if (second == NULL)
    return SHELLBD_ENOMEM;
  nl->second = second;
  nl->capacity = capacity;
  return SHELLBD_OK;
}

/* The grid over the bounding box [lo, hi]: dims[c] cells of width[c] >=
 * side along each axis, at most max_cells in all; returns the cell count. */
static size_t grid(const double lo[3], const double hi[3], double side,
                   size_t max_cells, size_t dims[3], double width[3])
{
  size_t cells;
  for (;;) {
    cells = 1;
    for (int c = 0; c < 3; c++) {
      double span = (hi[c] - lo[c]) / side;
      /* capped before the conversion: (size_t) of a double beyond
       * SIZE_MAX is undefined (it gave 0 cells and a division by zero) */
      dims[c] = span < 1 ? 1
                : span < (double) max_cells ? (size_t) span
                                            : max_cells;
      /* floor(span) cells are each at least `side` wide, unless span was
       * rounded up to an integer */
      while (dims[c] > 1 && (hi[c] - lo[c]) / (double) dims[c] < side)
        dims[c]--;
      cells *= dims[c];
      if (cells > max_cells)
        break;
    }
    if (cells <= max_cells)
      break;
    side *= 1.26; /* about 2^(1/3): halves the cell count per round */
  }
  for (int c = 0; c < 3; c++)
    width[c] = dims[c] > 1 ? (hi[c] - lo[c]) / (double) dims[c] : 1.0;
  return cells;
}

static int rebuild(shellbd_neighbours *nl, const double *r)
{
  const size_t n = nl->n;
  const double *x = r, *y = r + n, *z = r + 2 * n;
  double lo[3] = { x[0], y[0], z[0] }, hi[3] = { x[0], y[0], z[0] };
  for (size_t i = 0; i < n; i++) {
    const double p[3] = { x[i], y[i], z[i] };
    for (int c = 0; c < 3; c++) {
      if (!isfinite(p[c]))
        return SHELLBD_EBLOWUP;
      if (p[c] < lo[c])
        lo[c] = p[c];
      if (p[c] > hi[c])
        hi[c] = p[c];
    }
  }
  for (int c = 0; c < 3; c++)
    if (!isfinite(hi[c] - lo[c])) /* an extent beyond DBL_MAX */
      return SHELLBD_EBLOWUP;
  nl->valid = 0; /* until this rebuild completes */
  const double range = nl->cutoff + nl->skin;
  /* cells a little wider than the range: two beads closer than the range
   * are in the same or in adjacent cells despite the rounding of the cell
   * indices */
  size_t dims[3];
  double width[3];
  const size_t cells = grid(lo, hi, range * (1 + 1e-9), nl->max_cells, dims,
                            width);

  /* counting sort of the beads by cell, in index order within a cell */
  size_t *start = nl->cell_start;
  memset(start, 0, (cells + 1) * sizeof *start);
  for (size_t i = 0; i < n; i++) {
    const double p[3] = { x[i], y[i], z[i] };
    size_t index[3];
    for (int c = 0; c < 3; c++) {
      size_t k = dims[c] > 1 ? (size_t) ((p[c] - lo[c]) / width[c]) : 0;
      index[c] = k >= dims[c] ? dims[c] - 1 : k;
    }
    size_t cell = (index[2] * dims[1] + index[1]) * dims[0] + index[0];
    nl->cell_of[i] = cell;
    start[cell + 1]++;
  }
  for (size_t c = 0; c < cells; c++)
    start[c + 1] += start[c];
  double *cx = nl->cell_r, *cy = cx + n, *cz = cx + 2 * n;
  for (size_t i = 0; i < n; i++) {
    size_t slot = start[nl->cell_of[i]]++; /* start[c] ends as start[c + 1] */
    nl->cell_beads[slot] = i;
    cx[slot] = x[i];
    cy[slot] = y[i];
    cz[slot] = z[i];
  }
  for (size_t c = cells; c > 0; c--)
    start[c] = start[c - 1];
  start[0] = 0;

  /* pass 1, cell by cell (the 27-cell block is the same for every bead of
   * a cell, so it stays in cache): each bead's run of partners j > i closer
   * than the range, sorted, into the scratch list */
  const double range2 = range * range;
  const size_t *beads = nl->cell_beads;
  size_t *run_start = nl->run_start, *run_length = nl->cell_of;
  size_t *scratch = nl->scratch, capacity = nl->capacity, used = 0;
  for (size_t c = 0; c < cells; c++) {
    if (start[c] == start[c + 1])
      continue;
    /* the block as nine runs of the cell order: rows of three cells in x */
    const size_t ci[3] = { c % dims[0], (c / dims[0]) % dims[1],
                           c / (dims[0] * dims[1]) };
    const size_t x_lo = ci[0] > 0 ? ci[0] - 1 : 0;
    const size_t x_hi = ci[0] + 1 < dims[0] ? ci[0] + 1 : ci[0];
    size_t from[9], to[9], candidates = 0;
    int rows = 0;
    for (int dz = -1; dz <= 1; dz++)
      for (int dy = -1; dy <= 1; dy++) {
        long ry = (long) ci[1] + dy, rz = (long) ci[2] + dz;
        if (ry < 0 || rz < 0 || ry >= (long) dims[1] || rz >= (long) dims[2])
          continue;
        size_t row = ((size_t) rz * dims[1] + (size_t) ry) * dims[0];
        from[rows] = start[row + x_lo];
        to[rows] = start[row + x_hi + 1];
        candidates += to[rows] - from[rows];
        rows++;
      }
    for (size_t a = start[c]; a < start[c + 1]; a++) {
      const size_t i = beads[a];
      const double xi = cx[a], yi = cy[a], zi = cz[a];
      const size_t begin = used;
      while (used + candidates > capacity) { /* room for every candidate */
        if (grow(nl) != SHELLBD_OK)
          return SHELLBD_ENOMEM;
        scratch = nl->scratch;
        capacity = nl->capacity;
      }
      for (int w = 0; w < rows; w++)
        for (size_t k = from[w]; k < to[w]; k++) {
          const size_t j = beads[k];
          double ddx = xi - cx[k], ddy = yi - cy[k], ddz = zi - cz[k];
          int keep = (j > i) & (ddx * ddx + ddy * ddy + ddz * ddz < range2);
          scratch[used] = j; /* kept only if used advances */
          used += (size_t) keep;
        }
      /* insertion sort of this bead's partners: short runs */
      for (size_t u = begin + 1; u < used; u++) {
        size_t j = scratch[u], b = u;
        while (b > begin && scratch[b - 1] > j) {
          scratch[b] = scratch[b - 1];
          b--;
        }
        scratch[b] = j;
      }
      run_start[i] = begin;
      run_length[i] = used - begin;
    }
  }
  /* pass 2: the runs in bead order, which sorts the list by (i, j) */
  size_t *first = nl->first, *second = nl->second, count = 0;
  for (size_t i = 0; i < n; i++) {
    const size_t *run = scratch + run_start[i], length = run_length[i];
    for (size_t u = 0; u < length; u++) {
      first[count] = i;
      second[count] = run[u];
      count++;
    }
  }
  nl->count = count;
  memcpy(nl->reference, r, 3 * n * sizeof *r);
  nl->valid = 1;
  nl->rebuilds++;
  return SHELLBD_OK;
}

int shellbd_neighbours_update(shellbd_neighbours *nl, const double *r)
{
  if (nl->valid && nl->skin > 0) {
    size_t n = nl->n;
    double limit2 = 0.25 * nl->skin * nl->skin;
    const double *x0 = nl->reference, *y0 = x0 + n, *z0 = x0 + 2 * n;
    int stale = 0;
    for (size_t i = 0; i < n; i++) {
      double dx = r[i] - x0[i], dy = r[n + i] - y0[i], dz = r[2 * n + i] - z0[i];
      double d2 = dx * dx + dy * dy + dz * dz;
      if (!(d2 <= limit2)) { /* also catches NaN */
        stale = 1;
        break;
      }
    }
    if (!stale)
      return SHELLBD_OK;
  }
  return rebuild(nl, r);
}

size_t shellbd_neighbours_count(const shellbd_neighbours *nl)
{
  return nl->count;
}

const size_t *shellbd_neighbours_first(const shellbd_neighbours *nl)
{
  return nl->first;
}

const size_t *shellbd_neighbours_second(const shellbd_neighbours *nl)
{
  return nl->second;
}

double shellbd_neighbours_cutoff(const shellbd_neighbours *nl)
{
  return nl->cutoff;
}

double shellbd_neighbours_skin(const shellbd_neighbours *nl)
{
  return nl->skin;
}

size_t shellbd_neighbours_rebuilds(const shellbd_neighbours *nl)
{
  return nl->rebuilds;
}
