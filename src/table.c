/* table.c: CSV tables with metadata headers (shellbd/table.h). */
#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/parse.h"
#include "shellbd/table.h"

struct shellbd_table {
  char *name;
  shellbd_meta *meta;
  size_t columns;
  char **column_names;   /* columns */
  size_t rows, capacity;
  char **cells;          /* rows * columns, row-major */
  size_t *lines;         /* rows */
};

void shellbd_table_free(shellbd_table *t)
{
  if (t == NULL)
    return;
  for (size_t c = 0; c < t->columns; c++)
    free(t->column_names[c]);
  free(t->column_names);
  for (size_t k = 0; k < t->rows * t->columns; k++)
    free(t->cells[k]);
  free(t->cells);
  free(t->lines);
  shellbd_meta_free(t->meta);
  free(t->name);
  free(t);
}

static char *copy_range(const char *begin, const char *end)
{
  while (begin < end && isspace((unsigned char) *begin))
    begin++;
  while (end > begin && isspace((unsigned char) end[-1]))
    end--;
  if (end - begin >= 2 && *begin == '"' && end[-1] == '"') {
    begin++;
    end--;
  }
  size_t n = (size_t) (end - begin);
  char *s = malloc(n + 1);
  if (s != NULL) {
    memcpy(s, begin, n);
    s[n] = '\0';
  }
  return s;
}

/* Splits line at commas into newly allocated cells; returns the count or 0
 * when out of memory (*cells NULL). */
static size_t split_cells(const char *line, char ***cells)
{
  size_t count = 1;
  for (const char *p = line; *p; p++)
    count += *p == ',';
  char **out = calloc(count, sizeof *out);
  if (out == NULL) {
    *cells = NULL;
    return 0;
  }
  const char *begin = line;
  for (size_t k = 0; k < count; k++) {
    const char *end = strchr(begin, ',');
    if (end == NULL)
      end = begin + strlen(begin);
    out[k] = copy_range(begin, end);
    if (out[k] == NULL) {
      for (size_t j = 0; j < k; j++)
        free(out[j]);
      free(out);
      *cells = NULL;
      return 0;
    }
    begin = *end ? end + 1 : end;
  }
  *cells = out;
  return count;
}

static void free_cells(char **cells, size_t count)
{
  for (size_t k = 0; cells != NULL && k < count; k++)
    free(cells[k]);
  free(cells);
}

static int all_numbers(char **cells, size_t count)
{
  double value;
  for (size_t k = 0; k < count; k++)
    if (shellbd_parse_double(cells[k], &value) != SHELLBD_OK)
      return 0;
  return 1;
}

static int append_row(shellbd_table *t, char **cells, size_t line)
{
  if (t->rows == t->capacity) {
    size_t capacity = t->capacity ? 2 * t->capacity : 64;
    char **grown = realloc(t->cells, capacity * t->columns * sizeof *grown);
    if (grown == NULL)
      return SHELLBD_ENOMEM;
    t->cells = grown;
    size_t *lines = realloc(t->lines, capacity * sizeof *lines);
    if (lines == NULL)
      return SHELLBD_ENOMEM;
    t->lines = lines;
    t->capacity = capacity;
  }
  memcpy(t->cells + t->rows * t->columns, cells, t->columns * sizeof *cells);
  t->lines[t->rows++] = line;
  return SHELLBD_OK;
}

int shellbd_table_read_stream(FILE *stream, const char *name, int header_mode,
                              shellbd_table **out, shellbd_error *err)
{
  shellbd_table *t = calloc(1, sizeof *t);
  if (t == NULL || (t->meta = shellbd_meta_alloc()) == NULL
      || (t->name = copy_range(name, name + strlen(name))) == NULL) {
    shellbd_table_free(t);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", name);
  }
  char *line = NULL;
  size_t capacity = 0, number = 0, length;
  int status = SHELLBD_OK, have_columns = 0, got;
  /* line by line, each at most SHELLBD_LINE_MAX bytes (shellbd/parse.h) */
  while ((got = shellbd_read_line(stream, &line, &capacity, &length))
         == SHELLBD_LINE_OK) {
    number++;
    while (length > 0 && line[length - 1] == '\r')
      line[--length] = '\0';
    const char *p = line;
    while (isspace((unsigned char) *p))
      p++;
    if (*p == '\0')
      continue;
    if (*p == '#') {
      /* "# key = value" is metadata; any other comment is skipped */
      if (!have_columns && strchr(p, '=') != NULL) {
        int s = shellbd_meta_parse_line(t->meta, p + 1);
        if (s == SHELLBD_ENOMEM) {
          status = shellbd_error_set(err, s, "%s: out of memory", name);
          break;
        }
      }
      continue;
    }
    char **cells;
    size_t count = split_cells(p, &cells);
    if (cells == NULL) {
      status = shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", name);
      break;
    }
    if (!have_columns) {
      have_columns = 1;
      if (header_mode == SHELLBD_TABLE_HEADER_AUTO && all_numbers(cells, count)) {
        t->columns = count;
        t->column_names = calloc(count, sizeof *t->column_names);
        for (size_t c = 0; t->column_names != NULL && c < count; c++) {
          char label[32];
          snprintf(label, sizeof label, "%zu", c + 1);
          t->column_names[c] = copy_range(label, label + strlen(label));
          if (t->column_names[c] == NULL) {
            status = SHELLBD_ENOMEM;
            break;
          }
        }
        if (t->column_names == NULL)
          status = SHELLBD_ENOMEM;
        if (status == SHELLBD_OK)
          status = append_row(t, cells, number);
        if (status != SHELLBD_OK) {
          free_cells(cells, count);
          shellbd_error_set(err, status, "%s: out of memory", name);
          break;
        }
        free(cells);
        continue;
      }
      for (size_t c = 0; c < count; c++)
        if (cells[c][0] == '\0') {
          free_cells(cells, count);
          status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                     "%s:%zu: column %zu has no name", name,
                                     number, c + 1);
          break;
        }
      if (status != SHELLBD_OK)
        break;
      t->columns = count;
      t->column_names = cells;
      continue;
    }
    if (count != t->columns) {
      free_cells(cells, count);
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: expected %zu cells (the columns of the header), got %zu",
                                 name, number, t->columns, count);
      break;
    }
    status = append_row(t, cells, number);
    if (status != SHELLBD_OK) {
      free_cells(cells, count);
      shellbd_error_set(err, status, "%s: out of memory", name);
      break;
    }
    free(cells);
  }
  if (status == SHELLBD_OK && got < 0)
    status = shellbd_line_error(err, got, name, number + 1);
  if (status == SHELLBD_OK && !have_columns)
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: no column header and no data", name,
                               number);
  free(line);
  if (status != SHELLBD_OK) {
    shellbd_table_free(t);
    return status;
  }
  *out = t;
  return SHELLBD_OK;
}

int shellbd_table_read(const char *path, int header_mode, shellbd_table **out,
                       shellbd_error *err)
{
  FILE *stream = fopen(path, "r");
  if (stream == NULL)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: cannot open: %s", path,
                             strerror(errno));
  int status = shellbd_table_read_stream(stream, path, header_mode, out, err);
  fclose(stream);
  return status;
}

size_t shellbd_table_rows(const shellbd_table *t) { return t->rows; }
size_t shellbd_table_columns(const shellbd_table *t) { return t->columns; }
const char *shellbd_table_name(const shellbd_table *t) { return t->name; }
const shellbd_meta *shellbd_table_meta(const shellbd_table *t) { return t->meta; }

const char *shellbd_table_column_name(const shellbd_table *t, size_t col)
{
  return col < t->columns ? t->column_names[col] : NULL;
}

long shellbd_table_find(const shellbd_table *t, const char *name)
{
  for (size_t c = 0; c < t->columns; c++)
    if (strcmp(t->column_names[c], name) == 0)
      return (long) c;
  return -1;
}

const char *shellbd_table_cell(const shellbd_table *t, size_t row, size_t col)
{
  return row < t->rows && col < t->columns ? t->cells[row * t->columns + col]
                                           : NULL;
}

size_t shellbd_table_line(const shellbd_table *t, size_t row)
{
  return row < t->rows ? t->lines[row] : 0;
}

int shellbd_table_double(const shellbd_table *t, size_t row, size_t col,
                         double *out, shellbd_error *err)
{
  const char *cell = shellbd_table_cell(t, row, col);
  if (cell == NULL)
    return shellbd_error_set(err, SHELLBD_EINVAL, "%s: no cell (%zu, %zu)",
                             t->name, row, col);
  if (shellbd_parse_double(cell, out) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: %s: expected a finite number, got '%s'",
                             t->name, t->lines[row], t->column_names[col], cell);
  return SHELLBD_OK;
}

int shellbd_table_column_doubles(const shellbd_table *t, const char *name,
                                 double *out, shellbd_error *err)
{
  long col = shellbd_table_find(t, name);
  if (col < 0)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no column '%s'",
                             t->name, name);
  for (size_t row = 0; row < t->rows; row++) {
    int status = shellbd_table_double(t, row, (size_t) col, &out[row], err);
    if (status != SHELLBD_OK)
      return status;
  }
  return SHELLBD_OK;
}
