/* curves.c: the readers of a sweep's curve.csv and shells.csv and of
 * `fit`'s fits.csv (shellbd/curves.h; docs/formats.md).  No physics beyond
 * the sigma = N / R^2 scalings of Eqs. 6-7; every failure is a status and
 * a one-line message naming the file, the line and the column. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/curves.h"
#include "shellbd/parse.h"

enum { M = SHELLBD_N_MODES };

static void curve_free_arrays(shellbd_curve *c)
{
  double **arrays[] = { &c->force, &c->shells, &c->extension, &c->extension_se,
                        &c->strain, &c->strain_se, &c->transverse,
                        &c->transverse_se, &c->transverse_strain,
                        &c->transverse_strain_se, &c->modes, &c->modes_se };
  for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++) {
    free(*arrays[k]);
    *arrays[k] = NULL;
  }
  free(c->line);
  c->line = NULL;
}

void shellbd_curves_free(shellbd_curve_set *set)
{
  if (set == NULL)
    return;
  for (size_t k = 0; k < set->n; k++)
    curve_free_arrays(&set->curve[k]);
  free(set->curve);
  shellbd_table_free(set->table);
  free(set->path);
  free(set);
}

size_t shellbd_curves_zero(const shellbd_curve *c)
{
  for (size_t j = 0; j < c->n; j++)
    if (c->force[j] == 0.0)
      return j;
  return c->n;
}

/* ---- reading a key ------------------------------------------------------ */

typedef struct {
  long beads, radius, kbond, kT, preset, direction, force;
} key_columns;

typedef struct {
  double beads, radius, kbond, kT, force;
  const char *preset, *direction;
} row_key;

static int find_required(const shellbd_table *t, const char *name, long *col,
                         shellbd_error *err)
{
  *col = shellbd_table_find(t, name);
  if (*col < 0)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no column '%s'",
                             shellbd_table_name(t), name);
  return SHELLBD_OK;
}

static int key_find(const shellbd_table *t, key_columns *k, shellbd_error *err)
{
  int rc = find_required(t, "beads", &k->beads, err);
  if (rc == SHELLBD_OK) rc = find_required(t, "radius", &k->radius, err);
  if (rc == SHELLBD_OK) rc = find_required(t, "kbond", &k->kbond, err);
  if (rc == SHELLBD_OK) rc = find_required(t, "kT", &k->kT, err);
  if (rc == SHELLBD_OK) rc = find_required(t, "preset", &k->preset, err);
  if (rc == SHELLBD_OK) rc = find_required(t, "force", &k->force, err);
  k->direction = shellbd_table_find(t, "direction");
  return rc;
}

static int cell_double(const shellbd_table *t, size_t row, long col,
                       double *out, shellbd_error *err)
{
  return shellbd_table_double(t, row, (size_t) col, out, err);
}

static int key_read(const shellbd_table *t, const key_columns *k, size_t row,
                    row_key *key, shellbd_error *err)
{
  int rc = cell_double(t, row, k->beads, &key->beads, err);
  if (rc == SHELLBD_OK) rc = cell_double(t, row, k->radius, &key->radius, err);
  if (rc == SHELLBD_OK) rc = cell_double(t, row, k->kbond, &key->kbond, err);
  if (rc == SHELLBD_OK) rc = cell_double(t, row, k->kT, &key->kT, err);
  if (rc == SHELLBD_OK) rc = cell_double(t, row, k->force, &key->force, err);
  if (rc != SHELLBD_OK)
    return rc;
  key->preset = shellbd_table_cell(t, row, (size_t) k->preset);
  key->direction = k->direction >= 0
                       ? shellbd_table_cell(t, row, (size_t) k->direction) : "";
  if (key->preset[0] == '\0' || strlen(key->preset) >= 32)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: preset: expected a preset name, got "
                             "'%s'", shellbd_table_name(t),
                             shellbd_table_line(t, row), key->preset);
  if (k->direction >= 0 && strcmp(key->direction, "up") != 0
      && strcmp(key->direction, "down") != 0)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: direction: expected 'up' or 'down', "
                             "got '%s'", shellbd_table_name(t),
                             shellbd_table_line(t, row), key->direction);
  if (!(key->force >= 0.0))
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: force: expected a tension >= 0, got "
                             "%g", shellbd_table_name(t),
                             shellbd_table_line(t, row), key->force);
  return SHELLBD_OK;
}

static int same_point(const shellbd_curve *c, const row_key *k)
{
  return c->beads == k->beads && c->radius == k->radius
         && c->kbond == k->kbond && c->kT == k->kT
         && strcmp(c->preset, k->preset) == 0;
}

/* ---- curve.csv --------------------------------------------------------- */

typedef struct {
  double force;
  size_t row;
} force_row;

static int by_force(const void *a, const void *b)
{
  double x = ((const force_row *) a)->force, y = ((const force_row *) b)->force;
  return (x > y) - (x < y);
}

static double *column_alloc(size_t n)
{
  return calloc(n, sizeof(double));
}

static int load_values(const shellbd_table *t, shellbd_curve *c, unsigned what,
                       shellbd_error *err)
{
  const size_t n = c->n;
  struct { const char *name; double **dest; unsigned need; } cols[] = {
    { "extension", &c->extension, SHELLBD_CURVES_STRAIN },
    { "extension_se", &c->extension_se, SHELLBD_CURVES_STRAIN },
    { "strain", &c->strain, SHELLBD_CURVES_STRAIN },
    { "strain_se", &c->strain_se, SHELLBD_CURVES_STRAIN },
    { "transverse", &c->transverse, SHELLBD_CURVES_SHAPE },
    { "transverse_se", &c->transverse_se, SHELLBD_CURVES_SHAPE },
    { "transverse_strain", &c->transverse_strain, SHELLBD_CURVES_SHAPE },
    { "transverse_strain_se", &c->transverse_strain_se, SHELLBD_CURVES_SHAPE },
  };
  for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++) {
    if (!(what & cols[k].need))
      continue;
    long col;
    int rc = find_required(t, cols[k].name, &col, err);
    if (rc != SHELLBD_OK)
      return rc;
    if ((*cols[k].dest = column_alloc(n)) == NULL)
      return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    for (size_t j = 0; j < n; j++) {
      rc = cell_double(t, c->line[j], col, &(*cols[k].dest)[j], err);
      if (rc != SHELLBD_OK)
        return rc;
    }
  }
  long shells = shellbd_table_find(t, "shells");
  if ((c->shells = column_alloc(n)) == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  for (size_t j = 0; j < n; j++) {
    c->shells[j] = NAN;
    if (shells >= 0) {
      int rc = cell_double(t, c->line[j], shells, &c->shells[j], err);
      if (rc != SHELLBD_OK)
        return rc;
    }
  }
  if (what & SHELLBD_CURVES_SHAPE) {
    if ((c->modes = column_alloc(n * M)) == NULL
        || (c->modes_se = column_alloc(n * M)) == NULL)
      return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    for (int m = 0; m < M; m++) {
      char name[16], name_se[16];
      snprintf(name, sizeof name, "f%d", m);
      snprintf(name_se, sizeof name_se, "f%d_se", m);
      long col, col_se;
      int rc = find_required(t, name, &col, err);
      if (rc == SHELLBD_OK)
        rc = find_required(t, name_se, &col_se, err);
      for (size_t j = 0; rc == SHELLBD_OK && j < n; j++) {
        rc = cell_double(t, c->line[j], col, &c->modes[j * M + m], err);
        if (rc == SHELLBD_OK)
          rc = cell_double(t, c->line[j], col_se, &c->modes_se[j * M + m], err);
      }
      if (rc != SHELLBD_OK)
        return rc;
    }
  }
  return SHELLBD_OK;
}

/* c->line holds table row indices while loading; converted to file lines
 * at the end. */
static int set_reference(const shellbd_curve_set *set, shellbd_curve *c,
                         unsigned what, shellbd_error *err)
{
  const shellbd_curve *ref = NULL;
  for (size_t k = 0; k < set->n && ref == NULL; k++) {
    const shellbd_curve *d = &set->curve[k];
    row_key key = { .beads = c->beads, .radius = c->radius, .kbond = c->kbond,
                    .kT = c->kT, .preset = c->preset };
    if (same_point(d, &key)
        && (c->direction[0] == '\0' || strcmp(d->direction, "up") == 0))
      ref = d;
  }
  size_t j0 = ref != NULL ? shellbd_curves_zero(ref) : 0;
  if (ref == NULL || j0 == ref->n)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: no F = 0 row%s for %s: the strain "
                             "reference L(0) is missing", set->path,
                             shellbd_table_line(set->table, c->line[0]),
                             c->direction[0] != '\0' ? " going up" : "",
                             c->label);
  c->line0 = ref->line[j0];
  c->shells0 = ref->shells[j0];
  if (what & SHELLBD_CURVES_STRAIN) {
    c->length0 = ref->extension[j0];
    c->length0_se = ref->extension_se[j0];
  }
  if (what & SHELLBD_CURVES_SHAPE) {
    c->transverse0 = ref->transverse[j0];
    c->transverse0_se = ref->transverse_se[j0];
    for (int m = 0; m < M; m++) {
      c->modes0[m] = ref->modes[j0 * M + m];
      c->modes0_se[m] = ref->modes_se[j0 * M + m];
    }
  }
  return SHELLBD_OK;
}

int shellbd_curves_read(const char *path, unsigned what,
                        shellbd_curve_set **out, shellbd_error *err)
{
  shellbd_curve_set *set = calloc(1, sizeof *set);
  if (set == NULL || (set->path = strdup(path)) == NULL) {
    shellbd_curves_free(set);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  }
  int status = shellbd_table_read(path, SHELLBD_TABLE_HEADER_REQUIRED,
                                  &set->table, err);
  if (status != SHELLBD_OK) {
    shellbd_curves_free(set);
    return status;
  }
  const shellbd_table *t = set->table;
  const size_t rows = shellbd_table_rows(t);
  key_columns kc;
  int rc = key_find(t, &kc, err);
  if (rc == SHELLBD_OK && rows == 0)
    rc = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no rows", path);
  size_t *owner = rc == SHELLBD_OK ? malloc(rows * sizeof *owner) : NULL;
  force_row *order = rc == SHELLBD_OK ? malloc(rows * sizeof *order) : NULL;
  if (rc == SHELLBD_OK && (owner == NULL || order == NULL))
    rc = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  size_t capacity = 0;
  /* pass 1: the branch of each row */
  for (size_t r = 0; rc == SHELLBD_OK && r < rows; r++) {
    row_key key;
    rc = key_read(t, &kc, r, &key, err);
    if (rc != SHELLBD_OK)
      break;
    size_t k = 0;
    while (k < set->n && !(same_point(&set->curve[k], &key)
                           && strcmp(set->curve[k].direction, key.direction) == 0))
      k++;
    if (k == set->n) {
      if (set->n == capacity) {
        size_t grown = capacity ? 2 * capacity : 8;
        shellbd_curve *bigger = realloc(set->curve, grown * sizeof *bigger);
        if (bigger == NULL) {
          rc = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
          break;
        }
        set->curve = bigger;
        capacity = grown;
      }
      shellbd_curve *c = &set->curve[set->n++];
      *c = (shellbd_curve) { .beads = key.beads, .radius = key.radius,
                         .kbond = key.kbond, .kT = key.kT };
      snprintf(c->preset, sizeof c->preset, "%s", key.preset);
      snprintf(c->direction, sizeof c->direction, "%s", key.direction);
      snprintf(c->label, sizeof c->label, "N=%.10g R=%.6g kbond=%.6g kT=%.6g %s%s%s",
               key.beads, key.radius, key.kbond, key.kT, key.preset,
               key.direction[0] != '\0' ? " " : "", key.direction);
    }
    owner[r] = k;
    set->curve[k].n++;
  }
  /* pass 2: rows of each branch by tension */
  for (size_t k = 0; rc == SHELLBD_OK && k < set->n; k++) {
    shellbd_curve *c = &set->curve[k];
    size_t n = 0;
    for (size_t r = 0; r < rows; r++)
      if (owner[r] == k) {
        double F;
        rc = cell_double(t, r, kc.force, &F, err);
        if (rc != SHELLBD_OK)
          break;
        order[n++] = (force_row) { F, r };
      }
    if (rc != SHELLBD_OK)
      break;
    qsort(order, n, sizeof *order, by_force);
    c->force = column_alloc(n);
    c->line = malloc(n * sizeof *c->line);
    if (c->force == NULL || c->line == NULL) {
      rc = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
      break;
    }
    for (size_t j = 0; j < n; j++) {
      c->force[j] = order[j].force;
      c->line[j] = order[j].row;
      if (j > 0 && c->force[j] == c->force[j - 1]) {
        size_t a = order[j - 1].row, b = order[j].row;
        rc = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: force: %g appears again for %s "
                               "(first on line %zu)", path,
                               shellbd_table_line(t, a > b ? a : b),
                               c->force[j], c->label,
                               shellbd_table_line(t, a < b ? a : b));
        break;
      }
    }
    if (rc == SHELLBD_OK)
      rc = load_values(t, c, what, err);
  }
  for (size_t k = 0; rc == SHELLBD_OK && k < set->n; k++)
    rc = set_reference(set, &set->curve[k], what, err);
  free(owner);
  free(order);
  if (rc != SHELLBD_OK) {
    shellbd_curves_free(set);
    return rc;
  }
  for (size_t k = 0; k < set->n; k++) {
    shellbd_curve *c = &set->curve[k];
    for (size_t j = 0; j < c->n; j++)
      c->line[j] = shellbd_table_line(t, c->line[j]);
    c->line0 = shellbd_table_line(t, c->line0);
  }
  *out = set;
  return SHELLBD_OK;
}

/* ---- shells.csv --------------------------------------------------------- */

int shellbd_curves_shells_read(const char *path, shellbd_table **out,
                               shellbd_error *err)
{
  return shellbd_table_read(path, SHELLBD_TABLE_HEADER_REQUIRED, out, err);
}

void shellbd_curves_matrix_free(shellbd_curves_matrix *mat)
{
  if (mat == NULL)
    return;
  free(mat->value);
  free(mat->ref);
  free(mat->shell);
  *mat = (shellbd_curves_matrix) { 0 };
}

static int by_long(const void *a, const void *b)
{
  long x = *(const long *) a, y = *(const long *) b;
  return (x > y) - (x < y);
}

int shellbd_curves_shells_matrix(const shellbd_table *t,
                                 const shellbd_curve *c, const char *column,
                                 shellbd_curves_matrix *out,
                                 shellbd_error *err)
{
  *out = (shellbd_curves_matrix) { 0 };
  const char *name = shellbd_table_name(t);
  key_columns kc;
  long shell_col, value_col;
  int rc = key_find(t, &kc, err);
  if (rc == SHELLBD_OK) rc = find_required(t, "shell", &shell_col, err);
  if (rc == SHELLBD_OK) rc = find_required(t, column, &value_col, err);
  if (rc != SHELLBD_OK)
    return rc;
  if ((kc.direction >= 0) != (c->direction[0] != '\0'))
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: %s a direction column and the curve %s",
                             name, kc.direction >= 0 ? "has" : "has no",
                             c->direction[0] != '\0' ? "has" : "has not");
  const size_t rows = shellbd_table_rows(t), n = c->n;
  /* the shell ids of this point */
  long *ids = malloc((rows + 1) * sizeof *ids);
  if (ids == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  size_t m = 0;
  for (size_t r = 0; r < rows; r++) {
    row_key key;
    rc = key_read(t, &kc, r, &key, err);
    if (rc != SHELLBD_OK) {
      free(ids);
      return rc;
    }
    if (!same_point(c, &key))
      continue;
    long id;
    if (shellbd_parse_long(shellbd_table_cell(t, r, (size_t) shell_col), &id)
        != SHELLBD_OK) {
      free(ids);
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: shell: expected an integer, got "
                               "'%s'", name, shellbd_table_line(t, r),
                               shellbd_table_cell(t, r, (size_t) shell_col));
    }
    ids[m++] = id;
  }
  qsort(ids, m, sizeof *ids, by_long);
  size_t unique = 0;
  for (size_t k = 0; k < m; k++)
    if (unique == 0 || ids[k] != ids[unique - 1])
      ids[unique++] = ids[k];
  m = unique;
  if (m == 0) {
    free(ids);
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no shells for %s",
                             name, c->label);
  }
  out->m = m;
  out->n = n;
  out->shell = ids;
  out->value = malloc(m * n * sizeof *out->value);
  out->ref = malloc(m * sizeof *out->ref);
  if (out->value == NULL || out->ref == NULL) {
    shellbd_curves_matrix_free(out);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  }
  for (size_t k = 0; k < m * n; k++)
    out->value[k] = NAN;
  for (size_t k = 0; k < m; k++)
    out->ref[k] = NAN;
  for (size_t r = 0; r < rows; r++) {
    row_key key;
    rc = key_read(t, &kc, r, &key, err);
    if (rc != SHELLBD_OK || !same_point(c, &key))
      continue;
    long id;
    (void) shellbd_parse_long(shellbd_table_cell(t, r, (size_t) shell_col), &id);
    long *hit = bsearch(&id, ids, m, sizeof *ids, by_long);
    size_t s = (size_t) (hit - ids);
    double v;
    rc = cell_double(t, r, value_col, &v, err);
    if (rc != SHELLBD_OK)
      break;
    int mine = strcmp(key.direction, c->direction) == 0;
    int reference = key.force == 0.0
                    && (c->direction[0] == '\0' || strcmp(key.direction, "up") == 0);
    if (reference)
      out->ref[s] = v;
    if (!mine)
      continue;
    size_t j = 0;
    while (j < n && c->force[j] != key.force)
      j++;
    if (j == n)
      continue;   /* a tension the curve does not have: not ours to judge */
    if (!isnan(out->value[s * n + j])) {
      rc = shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: shell %ld appears twice at F = %g for"
                             " %s", name, shellbd_table_line(t, r), id,
                             key.force, c->label);
      break;
    }
    out->value[s * n + j] = v;
  }
  for (size_t s = 0; rc == SHELLBD_OK && s < m; s++) {
    if (isnan(out->ref[s]))
      rc = shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: shell %ld of %s has no F = 0 row", name,
                             ids[s], c->label);
    for (size_t j = 0; rc == SHELLBD_OK && j < n; j++)
      if (isnan(out->value[s * n + j]))
        rc = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: shell %ld of %s has no row at F = %g",
                               name, ids[s], c->label, c->force[j]);
  }
  if (rc != SHELLBD_OK)
    shellbd_curves_matrix_free(out);
  return rc;
}

int shellbd_curves_check_strain(const char *shells_path,
                                const shellbd_curve *c,
                                const shellbd_curves_matrix *ext,
                                shellbd_error *err)
{
  if (!isnan(c->shells0) && c->shells0 != (double) ext->m)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: %zu shells for %s, the curve says %g",
                             shells_path, ext->m, c->label, c->shells0);
  for (size_t j = 0; j < c->n; j++) {
    double sum = 0;
    for (size_t s = 0; s < ext->m; s++)
      sum += (ext->value[s * ext->n + j] - ext->ref[s]) / ext->ref[s];
    double mean = sum / (double) ext->m;
    if (!(fabs(mean - c->strain[j]) <= 1e-9 * (1.0 + fabs(c->strain[j]))))
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: the shells give strain %.10g at F = %g "
                               "for %s, the curve (line %zu) %.10g: not the "
                               "same sweep", shells_path, mean, c->force[j],
                               c->label, c->line[j], c->strain[j]);
  }
  return SHELLBD_OK;
}

/* ---- fits.csv ------------------------------------------------------------ */

const shellbd_curves_law shellbd_curves_laws[SHELLBD_CURVES_LAWS] = {
  { "l1", "l1", 1.0, "Eq. 4, Fig. 1B" },
  { "l2", "l2", 1.0, "Eq. 5, Fig. 1B" },
  { "k1/(sigma sqrt(kbond))", "k1_scaled", -1.0, "Eq. 6, Fig. 1C" },
  { "k2/kbond", "k2_scaled", -0.25, "Eq. 7, Fig. 1D" },
};

void shellbd_curves_fits_free(shellbd_curves_fits *fits)
{
  if (fits == NULL)
    return;
  free(fits->radius);
  free(fits->beads);
  free(fits->kbond);
  free(fits->kT);
  free(fits->sigma);
  for (int q = 0; q < SHELLBD_CURVES_LAWS; q++) {
    free(fits->y[q]);
    free(fits->y_se[q]);
  }
  free(fits->line);
  shellbd_table_free(fits->table);
  free(fits);
}

int shellbd_curves_fits_read(const char *path, const char *direction,
                             shellbd_curves_fits **out, shellbd_error *err)
{
  shellbd_curves_fits *f = calloc(1, sizeof *f);
  if (f == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  int status = shellbd_table_read(path, SHELLBD_TABLE_HEADER_REQUIRED,
                                  &f->table, err);
  if (status != SHELLBD_OK) {
    shellbd_curves_fits_free(f);
    return status;
  }
  const shellbd_table *t = f->table;
  static const char *names[] = { "radius", "beads", "kbond", "kT", "k1",
                                 "k1_se", "k2", "k2_se", "l1", "l1_se", "l2",
                                 "l2_se" };
  enum { NC = sizeof names / sizeof names[0] };
  long col[NC];
  int rc = SHELLBD_OK;
  for (size_t k = 0; rc == SHELLBD_OK && k < NC; k++)
    rc = find_required(t, names[k], &col[k], err);
  long dcol = shellbd_table_find(t, "direction");
  const size_t rows = shellbd_table_rows(t);
  if (rc == SHELLBD_OK) {
    double **arrays[] = { &f->radius, &f->beads, &f->kbond, &f->kT, &f->sigma };
    for (size_t k = 0; k < 5; k++)
      if ((*arrays[k] = column_alloc(rows + 1)) == NULL)
        rc = SHELLBD_ENOMEM;
    for (int q = 0; q < SHELLBD_CURVES_LAWS; q++)
      if ((f->y[q] = column_alloc(rows + 1)) == NULL
          || (f->y_se[q] = column_alloc(rows + 1)) == NULL)
        rc = SHELLBD_ENOMEM;
    if ((f->line = malloc((rows + 1) * sizeof *f->line)) == NULL)
      rc = SHELLBD_ENOMEM;
    if (rc != SHELLBD_OK)
      rc = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  }
  size_t n = 0;
  for (size_t r = 0; rc == SHELLBD_OK && r < rows; r++) {
    if (direction != NULL && dcol >= 0
        && strcmp(shellbd_table_cell(t, r, (size_t) dcol), direction) != 0)
      continue;
    double v[NC];
    for (size_t k = 0; rc == SHELLBD_OK && k < NC; k++)
      rc = cell_double(t, r, col[k], &v[k], err);
    if (rc != SHELLBD_OK)
      break;
    if (!(v[0] > 0.0) || !(v[1] > 0.0) || !(v[2] > 0.0))
      rc = shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: radius, beads and kbond must be "
                             "positive", path, shellbd_table_line(t, r));
    for (size_t k = 4; rc == SHELLBD_OK && k < NC; k += 2)
      if (!(v[k] > 0.0) || !(v[k + 1] > 0.0))
        rc = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: %s = %g with SE %g: a log-log fit "
                               "needs both positive", path,
                               shellbd_table_line(t, r), names[k], v[k],
                               v[k + 1]);
    if (rc != SHELLBD_OK)
      break;
    const double R = v[0], N = v[1], kb = v[2];
    const double sigma = N / (R * R);
    f->radius[n] = R;
    f->beads[n] = N;
    f->kbond[n] = kb;
    f->kT[n] = v[3];
    f->sigma[n] = sigma;
    f->line[n] = shellbd_table_line(t, r);
    f->y[SHELLBD_CURVES_LAW_L1][n] = v[8];
    f->y_se[SHELLBD_CURVES_LAW_L1][n] = v[9];
    f->y[SHELLBD_CURVES_LAW_L2][n] = v[10];
    f->y_se[SHELLBD_CURVES_LAW_L2][n] = v[11];
    f->y[SHELLBD_CURVES_LAW_K1][n] = v[4] / (sigma * sqrt(kb));
    f->y_se[SHELLBD_CURVES_LAW_K1][n] = v[5] / (sigma * sqrt(kb));
    f->y[SHELLBD_CURVES_LAW_K2][n] = v[6] / kb;
    f->y_se[SHELLBD_CURVES_LAW_K2][n] = v[7] / kb;
    n++;
  }
  if (rc == SHELLBD_OK && n == 0)
    rc = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no rows%s%s", path,
                           direction != NULL ? " with direction " : "",
                           direction != NULL ? direction : "");
  if (rc != SHELLBD_OK) {
    shellbd_curves_fits_free(f);
    return rc;
  }
  f->n = n;
  *out = f;
  return SHELLBD_OK;
}
