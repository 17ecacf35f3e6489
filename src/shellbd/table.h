/* shellbd/table.h: reading the CSV files shellbd and other programs write.
 *
 * A table is: optional "# key = value" metadata lines (other lines starting
 * with '#' and blank lines are skipped), one line of column names, then rows
 * of comma-separated cells.  Cells are kept as text and converted on demand
 * with strict parsing, so that every error names the file, the line and the
 * column ("curve.csv:14: extension_se: expected a finite number, got 'nan'").
 * Surrounding blanks and double quotes around a cell are removed.
 *
 * With SHELLBD_TABLE_HEADER_AUTO the column line is optional: when every
 * cell of the first data line is a number, the table has no header and its
 * columns are named "1", "2", ... (ImageJ's bare two-column exports). */
#ifndef SHELLBD_TABLE_H
#define SHELLBD_TABLE_H

#include <stdio.h>
#include <stddef.h>
#include "shellbd/meta.h"
#include "shellbd/status.h"

enum { SHELLBD_TABLE_HEADER_REQUIRED = 0, SHELLBD_TABLE_HEADER_AUTO = 1 };

typedef struct shellbd_table shellbd_table;

/* Reads path (or an open stream, name used in messages).  Every row must
 * have as many cells as there are columns.  SHELLBD_EIO for an unreadable
 * file, SHELLBD_EFORMAT (with file:line) for a malformed one, SHELLBD_ENOMEM.
 * The caller frees *out with shellbd_table_free. */
int shellbd_table_read(const char *path, int header_mode, shellbd_table **out,
                       shellbd_error *err);
int shellbd_table_read_stream(FILE *stream, const char *name, int header_mode,
                              shellbd_table **out, shellbd_error *err);
/* NULL is a no-op. */
void shellbd_table_free(shellbd_table *table);

/* Data rows and columns; the file name given to the reader and the name of
 * column col (strings owned by the table, col < columns). */
size_t shellbd_table_rows(const shellbd_table *table);
size_t shellbd_table_columns(const shellbd_table *table);
const char *shellbd_table_name(const shellbd_table *table);
const char *shellbd_table_column_name(const shellbd_table *table, size_t col);
/* Index of the column called name, or -1. */
long shellbd_table_find(const shellbd_table *table, const char *name);
/* The "# key = value" metadata (owned by the table). */
const shellbd_meta *shellbd_table_meta(const shellbd_table *table);
/* The raw text of a cell (owned by the table) and the file line of a row. */
const char *shellbd_table_cell(const shellbd_table *table, size_t row,
                               size_t col);
size_t shellbd_table_line(const shellbd_table *table, size_t row);

/* The cell as a finite double; SHELLBD_EFORMAT with file:line:column. */
int shellbd_table_double(const shellbd_table *table, size_t row, size_t col,
                         double *out, shellbd_error *err);
/* The whole column called name as finite doubles into out (rows entries,
 * caller-allocated).  SHELLBD_EFORMAT when the column is missing or a cell
 * is not a finite number. */
int shellbd_table_column_doubles(const shellbd_table *table, const char *name,
                                 double *out, shellbd_error *err);

#endif
