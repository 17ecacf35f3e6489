/* neighbours.c: cell-list neighbour pairs with a Verlet skin
 * (shellbd/neighbours.h).
 *
 * Rebuild: bin beads into a grid of cubic cells of side >= cutoff + skin over
 * their bounding box (counting sort), then for each bead i in index order
 * collect the j > i of the 27 surrounding cells closer than cutoff + skin and
 * sort them, so the list is ordered by (i, j).  The grid never has more than
 * 2N + 64 cells (the side grows for sparse configurations such as the 2R
 * sphere at the start of construction), so all storage but the pair list is
 * allocated once. */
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
  size_t *cell_of;         /* n */
  size_t *cell_start;      /* max_cells + 1 */
  size_t *cell_beads;      /* n, beads sorted by cell */
  size_t count, capacity;
  size_t *first, *second;
  size_t rebuilds;
};

shellbd_neighbours *shellbd_neighbours_alloc(size_t n_beads, double cutoff,
                                             double skin)
{
  if (n_beads == 0 || !(cutoff > 0) || !(skin >= 0) || !isfinite(cutoff)
      || !isfinite(skin))
    return NULL;
  shellbd_neighbours *nl = calloc(1, sizeof *nl);
  if (nl == NULL)
    return NULL;
  nl->n = n_beads;
  nl->cutoff = cutoff;
  nl->skin = skin;
  nl->max_cells = 2 * n_beads + 64;
  nl->capacity = 8 * n_beads + 16;
  nl->reference = malloc(3 * n_beads * sizeof *nl->reference);
  nl->cell_of = malloc(n_beads * sizeof *nl->cell_of);
  nl->cell_start = malloc((nl->max_cells + 1) * sizeof *nl->cell_start);
  nl->cell_beads = malloc(n_beads * sizeof *nl->cell_beads);
  nl->first = malloc(nl->capacity * sizeof *nl->first);
  nl->second = malloc(nl->capacity * sizeof *nl->second);
  if (nl->reference == NULL || nl->cell_of == NULL || nl->cell_start == NULL
      || nl->cell_beads == NULL || nl->first == NULL || nl->second == NULL) {
    shellbd_neighbours_free(nl);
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
  free(nl->first);
  free(nl->second);
  free(nl);
}

void shellbd_neighbours_invalidate(shellbd_neighbours *nl)
{
  nl->valid = 0;
}

static int append_pair(shellbd_neighbours *nl, size_t i, size_t j)
{
  if (nl->count == nl->capacity) {
    size_t capacity = 2 * nl->capacity;
    size_t *first = realloc(nl->first, capacity * sizeof *first);
    if (first == NULL)
      return SHELLBD_ENOMEM;
    nl->first = first;
    size_t *second = realloc(nl->second, capacity * sizeof *second);
    if (second == NULL)
      return SHELLBD_ENOMEM;
    nl->second = second;
    nl->capacity = capacity;
  }
  nl->first[nl->count] = i;
  nl->second[nl->count] = j;
  nl->count++;
  return SHELLBD_OK;
}

static int rebuild(shellbd_neighbours *nl, const double *r)
{
  size_t n = nl->n;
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
  double range = nl->cutoff + nl->skin;
  double side = range;
  size_t dims[3], cells;
  for (;;) {
    cells = 1;
    for (int c = 0; c < 3; c++) {
      double span = (hi[c] - lo[c]) / side;
      dims[c] = span < 1 ? 1 : (size_t) span;
      if (dims[c] > nl->max_cells)
        dims[c] = nl->max_cells;
      cells *= dims[c];
      if (cells > nl->max_cells)
        break;
    }
    if (cells <= nl->max_cells)
      break;
    side *= 1.26; /* about 2^(1/3): halves the cell count per round */
  }
  /* dims[c] = floor(span / side) makes every cell at least `side` wide. */
  double width[3];
  for (int c = 0; c < 3; c++)
    width[c] = dims[c] > 1 ? (hi[c] - lo[c]) / (double) dims[c] : 1.0;
  memset(nl->cell_start, 0, (cells + 1) * sizeof *nl->cell_start);
  for (size_t i = 0; i < n; i++) {
    const double p[3] = { x[i], y[i], z[i] };
    size_t index[3];
    for (int c = 0; c < 3; c++) {
      size_t k = dims[c] > 1 ? (size_t) ((p[c] - lo[c]) / width[c]) : 0;
      index[c] = k >= dims[c] ? dims[c] - 1 : k;
    }
    size_t cell = (index[2] * dims[1] + index[1]) * dims[0] + index[0];
    nl->cell_of[i] = cell;
    nl->cell_start[cell + 1]++;
  }
  for (size_t c = 0; c < cells; c++)
    nl->cell_start[c + 1] += nl->cell_start[c];
  /* Fill in index order using cell_of as a cursor-free counting sort. */
  for (size_t i = 0; i < n; i++)
    nl->cell_beads[nl->cell_start[nl->cell_of[i]]++] = i;
  for (size_t c = cells; c > 0; c--)
    nl->cell_start[c] = nl->cell_start[c - 1];
  nl->cell_start[0] = 0;

  double range2 = range * range;
  nl->count = 0;
  for (size_t i = 0; i < n; i++) {
    size_t cell = nl->cell_of[i];
    size_t ci[3] = { cell % dims[0], (cell / dims[0]) % dims[1],
                     cell / (dims[0] * dims[1]) };
    size_t begin = nl->count;
    for (int dz = -1; dz <= 1; dz++)
      for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
          long cx = (long) ci[0] + dx, cy = (long) ci[1] + dy,
               cz = (long) ci[2] + dz;
          if (cx < 0 || cy < 0 || cz < 0 || cx >= (long) dims[0]
              || cy >= (long) dims[1] || cz >= (long) dims[2])
            continue;
          size_t other = ((size_t) cz * dims[1] + (size_t) cy) * dims[0]
                         + (size_t) cx;
          for (size_t k = nl->cell_start[other]; k < nl->cell_start[other + 1];
               k++) {
            size_t j = nl->cell_beads[k];
            if (j <= i)
              continue;
            double ddx = x[i] - x[j], ddy = y[i] - y[j], ddz = z[i] - z[j];
            if (ddx * ddx + ddy * ddy + ddz * ddz < range2
                && append_pair(nl, i, j) != SHELLBD_OK)
              return SHELLBD_ENOMEM;
          }
        }
    /* insertion sort of this bead's partners: short runs */
    for (size_t a = begin + 1; a < nl->count; a++) {
      size_t j = nl->second[a], b = a;
      while (b > begin && nl->second[b - 1] > j) {
        nl->second[b] = nl->second[b - 1];
        b--;
      }
      nl->second[b] = j;
    }
  }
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
