/* linescan.c: boundary and interior peaks of fluorescence line scans
 * (shellbd/linescan.h; the Methods' peak counting behind Fig. 3 E).
 *
 * Smoothing: s_i = sum_j K(i - j) y_j / sum_j K(i - j) over the samples j
 * that exist with |i - j| <= ceil(truncate * smooth), K(d) =
 * exp(-d^2 / (2 smooth^2)): a Gaussian in sample units, renormalised at the
 * ends.  The peak rules are listed in the header. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/linescan.h"
#include "shellbd/parse.h"
#include "shellbd/table.h"

void shellbd_linescan_params_default(shellbd_linescan_params *p)
{
  *p = (shellbd_linescan_params) {
    .smooth = 2.0, .truncate = 4.0, .boundary_level = 0.5,
    .threshold = 0.15, .background = 0.0
  };
}

int shellbd_linescan_params_check(const shellbd_linescan_params *p,
                                  shellbd_error *err)
{
  if (!(p->smooth >= 0.0) || !isfinite(p->smooth))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "smooth = %g: expected >= 0 samples", p->smooth);
  if (!(p->truncate > 0.0) || !isfinite(p->truncate))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "truncate = %g: expected > 0", p->truncate);
  if (!(p->boundary_level >= 0.0 && p->boundary_level < 1.0))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "boundary level = %g: expected 0 <= level < 1",
                             p->boundary_level);
  if (!(p->threshold >= 0.0) || !isfinite(p->threshold))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "threshold = %g: expected >= 0", p->threshold);
  if (!isfinite(p->background))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "background = %g: expected a finite number",
                             p->background);
  return SHELLBD_OK;
}

/* ------------------------------------------------------------ reading */

void shellbd_linescan_profile_free(shellbd_linescan_profile *profile)
{
  if (profile == NULL)
    return;
  free(profile->x);
  free(profile->y);
  free(profile);
}

/* The whole file in memory (NUL-terminated); *length without the NUL.
 * Read line by line through shellbd_read_line, so that a binary or
 * NUL-filled file is refused at its first NUL or overlong line rather
 * than read whole. */
static int slurp(const char *path, char **text, size_t *length,
                 shellbd_error *err)
{
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: cannot open: %s", path,
                             strerror(errno));
  size_t capacity = 4096, n = 0, line_capacity = 0, line_length, number = 0;
  char *buffer = malloc(capacity), *line = NULL;
  int status = SHELLBD_OK, got = SHELLBD_LINE_EOF;
  if (buffer == NULL)
    status = shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", path);
  while (status == SHELLBD_OK
         && (got = shellbd_read_line(f, &line, &line_capacity, &line_length))
                == SHELLBD_LINE_OK) {
    number++;
    while (capacity - n < line_length + 2) {
      char *grown = realloc(buffer, 2 * capacity);
      if (grown == NULL) {
        status = shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory",
                                   path);
        break;
      }
      buffer = grown;
      capacity *= 2;
    }
    if (status != SHELLBD_OK)
      break;
    memcpy(buffer + n, line, line_length);
    n += line_length;
    buffer[n++] = '\n';
  }
  if (status == SHELLBD_OK && got < 0)
    status = shellbd_line_error(err, got, path, number + 1);
  free(line);
  fclose(f);
  if (status != SHELLBD_OK) {
    free(buffer);
    return status;
  }
  buffer[n] = '\0';
  *text = buffer;
  *length = n;
  return SHELLBD_OK;
}

/* ImageJ's results tables begin with an unnamed index column (" ,X,Y"),
 * which the table reader refuses as a column without a name: name it
 * "index" in place (the line count does not change, so messages keep their
 * line numbers).  Returns the possibly reallocated text. */
static char *name_blank_index(char *text, size_t *length)
{
  char *line = text;
  while (*line != '\0') {
    char *p = line;
    while (*p == ' ' || *p == '\t' || *p == '\r')
      p++;
    if (*p == '\n') {
      line = p + 1;
      continue;
    }
    if (*p == '#') {
      char *end = strchr(p, '\n');
      if (end == NULL)
        return text;
      line = end + 1;
      continue;
    }
    /* the first content line: is its first cell blank (or "")? */
    char *q = p;
    if (q[0] == '"' && q[1] == '"')
      q += 2;
    while (*q == ' ' || *q == '\t')
      q++;
    if (*q != ',')
      return text;
    static const char name[] = "index";
    size_t offset = (size_t) (p - text), tail = *length - (size_t) (q - text);
    size_t grown_length = offset + (sizeof name - 1) + tail;
    char *grown = malloc(grown_length + 1);
    if (grown == NULL)
      return NULL;
    memcpy(grown, text, offset);
    memcpy(grown + offset, name, sizeof name - 1);
    memcpy(grown + offset + sizeof name - 1, q, tail);
    grown[grown_length] = '\0';
    free(text);
    *length = grown_length;
    return grown;
  }
  return text;
}

static int starts_with_nocase(const char *s, const char *prefix)
{
  for (; *prefix != '\0'; s++, prefix++)
    if (tolower((unsigned char) *s) != *prefix)
      return 0;
  return 1;
}

static int equals_nocase(const char *s, const char *word)
{
  return starts_with_nocase(s, word) && s[strlen(word)] == '\0';
}

static int is_x_name(const char *name)
{
  return equals_nocase(name, "x") || starts_with_nocase(name, "distance");
}

static int is_y_name(const char *name)
{
  return equals_nocase(name, "y") || starts_with_nocase(name, "gray")
         || starts_with_nocase(name, "grey")
         || starts_with_nocase(name, "intensity");
}

/* The table has no header when its columns are named "1", "2", ... */
static int bare_columns(const shellbd_table *t)
{
  for (size_t c = 0; c < shellbd_table_columns(t); c++) {
    char label[32];
    snprintf(label, sizeof label, "%zu", c + 1);
    if (strcmp(shellbd_table_column_name(t, c), label) != 0)
      return 0;
  }
  return 1;
}

static int choose_columns(const shellbd_table *t, long *xc, long *yc,
                          shellbd_error *err)
{
  const char *name = shellbd_table_name(t);
  const size_t columns = shellbd_table_columns(t);
  *xc = *yc = -1;
  if (bare_columns(t)) {
    if (columns == 2) {
      *xc = 0;
      *yc = 1;
    } else if (columns == 3) {   /* index, x, y */
      *xc = 1;
      *yc = 2;
    } else {
      return shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: expected 2 columns (x, intensity) or"
                               " 3 (index, x, intensity), got %zu", name,
                               shellbd_table_rows(t) > 0
                                   ? shellbd_table_line(t, 0) : (size_t) 1,
                               columns);
    }
    return SHELLBD_OK;
  }
  for (size_t c = 0; c < columns; c++) {
    const char *column = shellbd_table_column_name(t, c);
    if (*xc < 0 && is_x_name(column))
      *xc = (long) c;
    else if (*yc < 0 && is_y_name(column))
      *yc = (long) c;
  }
  if (*xc >= 0 && *yc >= 0)
    return SHELLBD_OK;
  /* unknown names: two columns are (x, intensity), three with an index
   * first are (index, x, intensity) */
  if (columns == 2) {
    *xc = 0;
    *yc = 1;
    return SHELLBD_OK;
  }
  if (columns == 3 && equals_nocase(shellbd_table_column_name(t, 0), "index")) {
    *xc = 1;
    *yc = 2;
    return SHELLBD_OK;
  }
  return shellbd_error_set(err, SHELLBD_EFORMAT,
                           "%s: no %s column (expected X or Distance_*, and Y"
                           " or Gray_Value)", name,
                           *xc < 0 ? "position" : "intensity");
}

int shellbd_linescan_read(const char *path, shellbd_linescan_profile **out,
                          shellbd_error *err)
{
  char *text = NULL;
  size_t length = 0;
  int status = slurp(path, &text, &length, err);
  if (status != SHELLBD_OK)
    return status;
  if (memchr(text, '\0', length) != NULL) {
    free(text);
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: a NUL byte: not a text file", path);
  }
  char *patched = name_blank_index(text, &length);
  if (patched == NULL) {
    free(text);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", path);
  }
  text = patched;
  if (length == 0) {
    free(text);
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s:1: empty file", path);
  }
  FILE *stream = fmemopen(text, length, "r");
  if (stream == NULL) {
    free(text);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "%s: fmemopen: %s", path,
                             strerror(errno));
  }
  shellbd_table *t = NULL;
  status = shellbd_table_read_stream(stream, path, SHELLBD_TABLE_HEADER_AUTO,
                                     &t, err);
  fclose(stream);
  free(text);
  if (status != SHELLBD_OK)
    return status;
  long xc, yc;
  status = choose_columns(t, &xc, &yc, err);
  const size_t n = shellbd_table_rows(t);
  if (status == SHELLBD_OK && n < 3)
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s: %zu sample%s: a line scan needs at least 3",
                               path, n, n == 1 ? "" : "s");
  shellbd_linescan_profile *profile = NULL;
  if (status == SHELLBD_OK) {
    profile = calloc(1, sizeof *profile);
    if (profile == NULL || (profile->x = malloc(n * sizeof *profile->x)) == NULL
        || (profile->y = malloc(n * sizeof *profile->y)) == NULL)
      status = shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory",
                                 path);
  }
  for (size_t i = 0; status == SHELLBD_OK && i < n; i++) {
    status = shellbd_table_double(t, i, (size_t) xc, &profile->x[i], err);
    if (status == SHELLBD_OK)
      status = shellbd_table_double(t, i, (size_t) yc, &profile->y[i], err);
    if (status == SHELLBD_OK && i > 0 && !(profile->x[i] > profile->x[i - 1]))
      status = shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: %s: positions must increase (%.17g "
                                 "after %.17g)", path, shellbd_table_line(t, i),
                                 shellbd_table_column_name(t, (size_t) xc),
                                 profile->x[i], profile->x[i - 1]);
  }
  if (status == SHELLBD_OK) {
    profile->n = n;
    snprintf(profile->x_column, sizeof profile->x_column, "%s",
             shellbd_table_column_name(t, (size_t) xc));
    snprintf(profile->y_column, sizeof profile->y_column, "%s",
             shellbd_table_column_name(t, (size_t) yc));
    *out = profile;
  } else {
    shellbd_linescan_profile_free(profile);
  }
  shellbd_table_free(t);
  return status;
}

/* ------------------------------------------------------------ analysis */

struct shellbd_linescan_workspace {
  size_t capacity;
  double *s;       /* smoothed signal */
  size_t *peaks;   /* interior peak indices */
};

shellbd_linescan_workspace *shellbd_linescan_alloc(size_t n)
{
  if (n == 0)
    return NULL;
  shellbd_linescan_workspace *w = calloc(1, sizeof *w);
  if (w == NULL)
    return NULL;
  w->capacity = n;
  w->s = malloc(n * sizeof *w->s);
  w->peaks = malloc(n * sizeof *w->peaks);
  if (w->s == NULL || w->peaks == NULL) {
    shellbd_linescan_free(w);
    return NULL;
  }
  return w;
}

void shellbd_linescan_free(shellbd_linescan_workspace *w)
{
  if (w == NULL)
    return;
  free(w->s);
  free(w->peaks);
  free(w);
}

const double *shellbd_linescan_smoothed(const shellbd_linescan_workspace *w)
{
  return w->s;
}

size_t shellbd_linescan_peak(const shellbd_linescan_workspace *w, size_t k)
{
  return w->peaks[k];
}

static void smooth(const double *y, size_t n, double background,
                   double sigma, double truncate, double *s)
{
  if (sigma == 0.0) {
    for (size_t i = 0; i < n; i++)
      s[i] = y[i] - background;
    return;
  }
  const double half = ceil(truncate * sigma);
  const size_t h = half < (double) n ? (size_t) half : n;
  for (size_t i = 0; i < n; i++) {
    size_t lo = i >= h ? i - h : 0, hi = i + h < n ? i + h : n - 1;
    double sum = 0, norm = 0;
    for (size_t j = lo; j <= hi; j++) {
      double d = ((double) j - (double) i) / sigma;
      double k = exp(-0.5 * d * d);
      sum += k * (y[j] - background);
      norm += k;
    }
    s[i] = sum / norm;
  }
}

/* Index of the next local maximum at or after *from (the middle of a
 * plateau of equal samples), or n when there is none; *from is advanced
 * past it. */
static size_t next_maximum(const double *s, size_t n, size_t *from)
{
  size_t i = *from < 1 ? 1 : *from;
  while (i + 1 < n) {
    if (s[i] > s[i - 1]) {
      size_t j = i;
      while (j + 1 < n && s[j + 1] == s[i])
        j++;
      if (j + 1 < n && s[j + 1] < s[i]) {
        *from = j + 1;
        return (i + j) / 2;
      }
      i = j + 1;
    } else {
      i++;
    }
  }
  *from = n;
  return n;
}

int shellbd_linescan_analyse(shellbd_linescan_workspace *w, const double *x,
                             const double *y, size_t n,
                             const shellbd_linescan_params *p,
                             shellbd_linescan_result *r, shellbd_error *err)
{
  int status = shellbd_linescan_params_check(p, err);
  if (status != SHELLBD_OK)
    return status;
  if (n < 3 || n > w->capacity)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%zu samples (need 3 .. %zu)", n, w->capacity);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i]) || !isfinite(y[i]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "sample %zu is not finite", i);
  double *s = w->s;
  smooth(y, n, p->background, p->smooth, p->truncate, s);

  double lo = s[0], hi = s[0];
  for (size_t i = 1; i < n; i++) {
    lo = fmin(lo, s[i]);
    hi = fmax(hi, s[i]);
  }
  const double rim = lo + p->boundary_level * (hi - lo);
  size_t left = n, right = n, from = 0, m;
  while ((m = next_maximum(s, n, &from)) < n)
    if (s[m] >= rim) {
      if (left == n)
        left = m;
      right = m;
    }
  if (left == n || right == left)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "fewer than two boundary peaks (local maxima "
                             "above %.4g, %g of the way from the smoothed "
                             "minimum to the maximum)", rim,
                             p->boundary_level);
  if (right - left < 2)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "the boundary peaks at %g and %g are adjacent "
                             "samples: nothing lies between them", x[left],
                             x[right]);
  double mean = 0;
  for (size_t i = left + 1; i < right; i++)
    mean += s[i];
  mean /= (double) (right - left - 1);
  if (!(mean > 0.0))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "the mean signal between the boundary peaks is "
                             "%g: a relative threshold needs a positive mean "
                             "(background too large?)", mean);
  const double level = (1.0 + p->threshold) * mean;

  size_t peaks = 0, i = left + 1;
  while (i < right) {
    if (s[i] < level) {
      i++;
      continue;
    }
    size_t begin = i, top = i;
    while (i < right && s[i] >= level) {
      if (s[i] > s[top])
        top = i;
      i++;
    }
    /* the run is [begin, i); a shoulder of a rim touches it */
    if (begin == left + 1 || i == right)
      continue;
    w->peaks[peaks++] = top;
  }
  *r = (shellbd_linescan_result) {
    .samples = n, .left = left, .right = right, .x_left = x[left],
    .x_right = x[right], .mean = mean, .level = level, .peaks = peaks
  };
  return SHELLBD_OK;
}
