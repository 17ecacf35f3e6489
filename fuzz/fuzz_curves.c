/* fuzz/fuzz_curves.c: the readers of the analysis commands over the CSV
 * tables (src/cli/curves.c): a sweep's curve file (cli_curves_read, with
 * the strain and shape columns), its per-shell file (cli_shells_read and
 * cli_shells_matrix against the branches of the curve) and `fit`'s
 * fits file (cli_fits_read).  The first byte selects the reader; the rest
 * is the file.  Their errors are one line on stderr (cli/common.h).
 *
 * Bits of the first byte: 0-1 the reader (0 curves, 1 shells, 2 fits,
 * 3 curves read twice as curve and shells, which exercises the matrix);
 * bit 2 adds CLI_CURVE_SHAPE; bits 3-4 the fits direction (NULL, "up",
 * "down"). */
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "curves.h"

static const char cmd[] = "fuzz";

static void curves(const char *path, unsigned what)
{
  cli_curve_set *set = NULL;
  if (cli_curves_read(cmd, path, what, &set) != CLI_EXIT_OK)
    return;
  for (size_t b = 0; b < set->n; b++) {
    const cli_curve *c = &set->curve[b];
    if (c->n == 0)
      fuzz_fail("curves", "an empty branch");
    for (size_t j = 1; j < c->n; j++)
      if (!(c->force[j] >= c->force[j - 1]))
        fuzz_fail("curves", "a branch not sorted by tension");
    (void) cli_curve_zero(c);
  }
  cli_curves_free(set);
}

static void matrix(const char *path, unsigned what)
{
  cli_curve_set *set = NULL;
  if (cli_curves_read(cmd, path, what, &set) != CLI_EXIT_OK)
    return;
  shellbd_table *shells = NULL;
  if (cli_shells_read(cmd, path, &shells) == CLI_EXIT_OK) {
    static const char *const columns[] = { "extension", "strain",
                                           "transverse", "f2" };
    for (size_t b = 0; b < set->n; b++)
      for (size_t k = 0; k < sizeof columns / sizeof columns[0]; k++) {
        cli_shell_matrix mat;
        if (cli_shells_matrix(cmd, shells, &set->curve[b], columns[k], &mat)
            == CLI_EXIT_OK)
          cli_shell_matrix_free(&mat);
      }
    shellbd_table_free(shells);
  }
  cli_curves_free(set);
}

static int fuzz_curves(const uint8_t *data, size_t size)
{
  if (size < 1)
    return 0;
  const unsigned selector = data[0];
  fuzz_file file;
  if (fuzz_file_open(&file, data + 1, size - 1) != 0)
    return 0;
  unsigned what = CLI_CURVE_STRAIN | ((selector & 4) ? CLI_CURVE_SHAPE : 0);
  static const char *const directions[] = { NULL, "up", "down", "up" };
  switch (selector & 3) {
  case 0:
    curves(file.path, what);
    break;
  case 1: {
    shellbd_table *t = NULL;
    if (cli_shells_read(cmd, file.path, &t) == CLI_EXIT_OK)
      shellbd_table_free(t);
    break;
  }
  case 2: {
    cli_fits *fits = NULL;
    if (cli_fits_read(cmd, file.path, directions[(selector >> 3) & 3], &fits)
        == CLI_EXIT_OK)
      cli_fits_free(fits);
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
