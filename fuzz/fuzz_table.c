/* fuzz/fuzz_table.c: the CSV reader (shellbd_table_read_stream) and the
 * cell conversions its consumers use (shellbd_table_double,
 * shellbd_table_column_doubles, the metadata).  The first byte selects the
 * header mode (bit 0: SHELLBD_TABLE_HEADER_AUTO); the rest is the file.
 *
 * Promises checked on every table read: every row has as many cells as
 * there are columns; lines increase; a cell the conversion accepts is a
 * finite number equal to strtod's; column lookup finds each name at or
 * before its index; a refused conversion names the file. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "shellbd.h"

static void walk(const shellbd_table *t)
{
  const size_t rows = shellbd_table_rows(t), cols = shellbd_table_columns(t);
  if (cols == 0)
    fuzz_fail("table", "a table without columns");
  for (size_t c = 0; c < cols; c++) {
    const char *name = shellbd_table_column_name(t, c);
    if (name == NULL)
      fuzz_fail("table", "a column without a name");
    long found = shellbd_table_find(t, name);
    if (found < 0 || (size_t) found > c)
      fuzz_fail("table", "shellbd_table_find misses a column");
  }
  if (shellbd_table_cell(t, rows, 0) != NULL
      || shellbd_table_cell(t, 0, cols) != NULL
      || shellbd_table_column_name(t, cols) != NULL)
    fuzz_fail("table", "an out-of-range cell or column is not NULL");
  size_t previous = 0;
  for (size_t r = 0; r < rows; r++) {
    size_t line = shellbd_table_line(t, r);
    if (line <= previous)
      fuzz_fail("table", "row lines do not increase");
    previous = line;
    for (size_t c = 0; c < cols; c++) {
      const char *cell = shellbd_table_cell(t, r, c);
      if (cell == NULL)
        fuzz_fail("table", "a missing cell");
      double value;
      shellbd_error err = { 0 };
      if (shellbd_table_double(t, r, c, &value, &err) == SHELLBD_OK) {
        if (!isfinite(value) || value != strtod(cell, NULL))
          fuzz_fail("table", "an accepted cell is not its number");
      } else if (strstr(err.message, shellbd_table_name(t)) == NULL) {
        fuzz_fail("table", "a refused cell's message lacks the file name");
      }
    }
  }
  double *column = malloc((rows > 0 ? rows : 1) * sizeof *column);
  for (size_t c = 0; column != NULL && c < cols; c++) {
    shellbd_error err = { 0 };
    (void) shellbd_table_column_doubles(t, shellbd_table_column_name(t, c),
                                        column, &err);
  }
  free(column);
  shellbd_error err = { 0 };
  double one;
  /* no cell holds a newline (lines end there), so no column is "\n" */
  if (shellbd_table_column_doubles(t, "\n", &one, &err)
      != SHELLBD_EFORMAT)
    fuzz_fail("table", "a missing column is not an error");
  const shellbd_meta *m = shellbd_table_meta(t);
  for (size_t k = 0; k < shellbd_meta_count(m); k++)
    if (shellbd_meta_get(m, shellbd_meta_key(m, k)) == NULL)
      fuzz_fail("table", "a metadata key does not look up");
}

static int fuzz_table(const uint8_t *data, size_t size)
{
  if (size < 1)
    return 0;
  int mode = (data[0] & 1) ? SHELLBD_TABLE_HEADER_AUTO
                           : SHELLBD_TABLE_HEADER_REQUIRED;
  fuzz_stream in;
  if (fuzz_stream_open(&in, data + 1, size - 1) != 0)
    return 0;
  shellbd_table *t = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_table_read_stream(in.stream, "fuzz.csv", mode, &t, &err);
  fuzz_stream_close(&in);
  if (status == SHELLBD_OK) {
    walk(t);
    shellbd_table_free(t);
  } else if (err.message[0] == '\0') {
    fuzz_fail("table", "a failed read left no message");
  }
  return 0;
}

SHELLBD_FUZZ_ENTRY(table)
