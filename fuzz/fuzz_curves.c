/* fuzz/fuzz_curves.c: the readers of the analysis commands over the CSV
 * tables (src/curves.c): a sweep's curve file (shellbd_curves_read, with
 * the strain and shape columns), its per-shell file
 * (shellbd_curves_shells_read and shellbd_curves_shells_matrix against the
 * branches of the curve) and `fit`'s fits file (shellbd_curves_fits_read).
 * The first byte selects the reader; the rest is the file.  Their errors
 * are a status and a one-line message (shellbd/curves.h).
 *
 * Bits of the first byte: 0-1 the reader (0 curves, 1 shells, 2 fits,
 * 3 curves read twice as curve and shells, which exercises the matrix);
 * bit 2 adds SHELLBD_CURVES_SHAPE; bits 3-4 the fits direction (NULL, "up",
 * "down"). */
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "shellbd.h"

static void curves(const char *path, unsigned what)
{
  shellbd_curve_set *set = NULL;
  shellbd_error err = { 0 };
  if (shellbd_curves_read(path, what, &set, &err) != SHELLBD_OK)
    return;
  for (size_t b = 0; b < set->n; b++) {
    const shellbd_curve *c = &set->curve[b];
    if (c->n == 0)
      fuzz_fail("curves", "an empty branch");
    for (size_t j = 1; j < c->n; j++)
      if (!(c->force[j] >= c->force[j - 1]))
        fuzz_fail("curves", "a branch not sorted by tension");
    (void) shellbd_curves_zero(c);
  }
  shellbd_curves_free(set);
}

static void matrix(const char *path, unsigned what)
{
  shellbd_curve_set *set = NULL;
  shellbd_error err = { 0 };
  if (shellbd_curves_read(path, what, &set, &err) != SHELLBD_OK)
    return;
  shellbd_table *shells = NULL;
  if (shellbd_curves_shells_read(path, &shells, &err) == SHELLBD_OK) {
    static const char *const columns[] = { "extension", "strain",
                                           "transverse", "f2" };
    for (size_t b = 0; b < set->n; b++)
      for (size_t k = 0; k < sizeof columns / sizeof columns[0]; k++) {
        shellbd_curves_matrix mat;
        if (shellbd_curves_shells_matrix(shells, &set->curve[b], columns[k],
                                         &mat, &err) == SHELLBD_OK)
          shellbd_curves_matrix_free(&mat);
      }
    shellbd_table_free(shells);
  }
  shellbd_curves_free(set);
}

static int fuzz_curves(const uint8_t *data, size_t size)
{
  if (size < 1)
    return 0;
  const unsigned selector = data[0];
  fuzz_file file;
  if (fuzz_file_open(&file, data + 1, size - 1) != 0)
    return 0;
  unsigned what = SHELLBD_CURVES_STRAIN
                  | ((selector & 4) ? SHELLBD_CURVES_SHAPE : 0);
  static const char *const directions[] = { NULL, "up", "down", "up" };
  switch (selector & 3) {
  case 0:
    curves(file.path, what);
    break;
  case 1: {
    shellbd_table *t = NULL;
    shellbd_error err = { 0 };
    if (shellbd_curves_shells_read(file.path, &t, &err) == SHELLBD_OK)
      shellbd_table_free(t);
    break;
  }
  case 2: {
    shellbd_curves_fits *fits = NULL;
    shellbd_error err = { 0 };
    if (shellbd_curves_fits_read(file.path, directions[(selector >> 3) & 3],
                                 &fits, &err) == SHELLBD_OK)
      shellbd_curves_fits_free(fits);
    break;
  }
  default:
    matrix(file.path, what);
    break;
  }
  fuzz_file_close(&file);
  return 0;
}

SHELLBD_FUZZ_ENTRY(curves)
