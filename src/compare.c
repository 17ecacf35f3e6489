/* compare.c: a candidate table against a reference table (shellbd/compare.h):
 * deterministic quantities by |c - r| <= atol + rtol |r|, stochastic ones by
 * the z-score |c - r| / sqrt(se_r^2 + se_c^2) <= z, text by equality, one
 * summary per quantity (column) with its worst cell. */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "shellbd/compare.h"
#include "shellbd/parse.h"

void shellbd_compare_params_default(shellbd_compare_params *p)
{
  p->rtol = -1.0;
  p->atol = -1.0;
  p->z = -1.0;
  p->key = NULL;
  p->ignore = NULL;
  p->count = NULL;
  p->text = NULL;
}

void shellbd_compare_result_free(shellbd_compare_result *r)
{
  if (r == NULL)
    return;
  free(r->quantity);
  free(r);
}

/* Key columns of the documented formats (docs/formats.md): the parameters
 * that identify a row of a forces file, a T = 0 curve or a sweep curve. */
static const char *const default_keys[] = {
  "state", "bead", "beads", "radius", "kbond", "kT", "preset", "force",
  "tension", "direction", "shell"
};
static const char *const default_ignored[] = { "tau_int_max",
                                               "unreliable_shells" };

/* 1 when name is an item of the comma list (NULL: never). */
static int in_list(const char *list, const char *name)
{
  if (list == NULL)
    return 0;
  size_t n = strlen(name);
  const char *p = list;
  while (*p != '\0') {
    while (*p == ' ' || *p == ',')
      p++;
    const char *end = p;
    while (*end != '\0' && *end != ',')
      end++;
    const char *last = end;
    while (last > p && last[-1] == ' ')
      last--;
    if ((size_t) (last - p) == n && strncmp(p, name, n) == 0)
      return 1;
    p = end;
  }
  return 0;
}

static int is_se_name(const char *name)
{
  size_t n = strlen(name);
  return n > 3 && strcmp(name + n - 3, "_se") == 0;
}

/* The value of a setting: the caller's, the reference's compare.<name>, or
 * the default. */
static int setting(const shellbd_table *ref, const char *name, double given,
                   double fallback, double *out, shellbd_error *err)
{
  if (given >= 0.0) {
    *out = given;
    return SHELLBD_OK;
  }
  char key[64];
  snprintf(key, sizeof key, "compare.%s", name);
  const char *text = shellbd_meta_get(shellbd_table_meta(ref), key);
  if (text == NULL) {
    *out = fallback;
    return SHELLBD_OK;
  }
  double v;
  if (shellbd_parse_double(text, &v) != SHELLBD_OK || v < 0.0)
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s: %s: expected a non-negative number, got "
                             "'%s'", shellbd_table_name(ref), key, text);
  *out = v;
  return SHELLBD_OK;
}

/* A row's key as one string: numeric cells normalised by value, so that
 * "0.5" and "5e-1" are the same key. */
static char *row_key(const shellbd_table *t, size_t row, const long *cols,
                     size_t n_cols)
{
  size_t capacity = 16, length = 0;
  char *s = malloc(capacity);
  if (s == NULL)
    return NULL;
  s[0] = '\0';
  for (size_t k = 0; k < n_cols; k++) {
    const char *cell = shellbd_table_cell(t, row, (size_t) cols[k]);
    char number[40];
    double v;
    if (shellbd_parse_double(cell, &v) == SHELLBD_OK) {
      snprintf(number, sizeof number, "%.17g", v == 0.0 ? 0.0 : v);
      cell = number;
    }
    size_t need = length + strlen(cell) + 2;
    if (need > capacity) {
      while (capacity < need)
        capacity *= 2;
      char *bigger = realloc(s, capacity);
      if (bigger == NULL) {
        free(s);
        return NULL;
      }
      s = bigger;
    }
    if (k > 0)
      s[length++] = '\x1f';
    strcpy(s + length, cell);
    length += strlen(cell);
  }
  return s;
}

typedef struct {
  char *key;
  size_t row;
} keyed_row;

static int keyed_compare(const void *a, const void *b)
{
  return strcmp(((const keyed_row *) a)->key, ((const keyed_row *) b)->key);
}

static void free_keyed(keyed_row *rows, size_t n)
{
  if (rows == NULL)
    return;
  for (size_t k = 0; k < n; k++)
    free(rows[k].key);
  free(rows);
}

/* Sorted keys of every row of t; a duplicate key is SHELLBD_EINVAL. */
static int index_rows(const shellbd_table *t, const long *cols, size_t n_cols,
                      keyed_row **out, shellbd_error *err)
{
  size_t n = shellbd_table_rows(t);
  keyed_row *rows = calloc(n > 0 ? n : 1, sizeof *rows);
  if (rows == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  for (size_t k = 0; k < n; k++) {
    for (size_t c = 0; c < n_cols; c++) {
      /* "nan" (or "inf") is neither a number that keys a row nor a text a
       * user would mean as one */
      const char *cell = shellbd_table_cell(t, k, (size_t) cols[c]);
      char *end;
      double v = strtod(cell, &end);
      while (end != cell && isspace((unsigned char) *end))
        end++;
      if (end != cell && *end == '\0' && !isfinite(v)) {
        free_keyed(rows, n);
        return shellbd_error_set(err, SHELLBD_EFORMAT,
                                 "%s:%zu: key column '%s': '%s' is not a "
                                 "key (expected a finite number or a name)",
                                 shellbd_table_name(t),
                                 shellbd_table_line(t, k),
                                 shellbd_table_column_name(t, (size_t) cols[c]),
                                 cell);
      }
    }
    rows[k].row = k;
    rows[k].key = row_key(t, k, cols, n_cols);
    if (rows[k].key == NULL) {
      free_keyed(rows, n);
      return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    }
  }
  qsort(rows, n, sizeof *rows, keyed_compare);
  for (size_t k = 1; k < n; k++)
    if (strcmp(rows[k - 1].key, rows[k].key) == 0) {
      size_t line = shellbd_table_line(t, rows[k].row);
      size_t other = shellbd_table_line(t, rows[k - 1].row);
      free_keyed(rows, n);
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "%s:%zu: the key of this row is also that of "
                               "line %zu (add key columns with --key)",
                               shellbd_table_name(t), line > other ? line
                                                                   : other,
                               line > other ? other : line);
    }
  *out = rows;
  return SHELLBD_OK;
}

/* "name=value name=value" of a reference row's key. */
static void describe_key(const shellbd_table *t, size_t row, const long *cols,
                         size_t n_cols, char *buffer, size_t size)
{
  size_t used = 0;
  buffer[0] = '\0';
  if (n_cols == 0) {
    snprintf(buffer, size, "row=%zu", row + 1);
    return;
  }
  for (size_t k = 0; k < n_cols && used + 1 < size; k++) {
    int n = snprintf(buffer + used, size - used, "%s%s=%s", k > 0 ? " " : "",
                     shellbd_table_column_name(t, (size_t) cols[k]),
                     shellbd_table_cell(t, row, (size_t) cols[k]));
    if (n < 0)
      break;
    used += (size_t) n;
  }
}

/* 1 when every cell of the column is a finite number. */
static int numeric_column(const shellbd_table *t, size_t col)
{
  for (size_t row = 0; row < shellbd_table_rows(t); row++) {
    double v;
    if (shellbd_parse_double(shellbd_table_cell(t, row, col), &v)
        != SHELLBD_OK)
      return 0;
  }
  return shellbd_table_rows(t) > 0;
}

/* The key columns: those of list (or, for NULL, the documented ones),
 * less any named by ignore_a or ignore_b. */
static int split_key_list(const shellbd_table *ref, const shellbd_table *cand,
                          const char *list, const char *ignore_a,
                          const char *ignore_b, long **ref_cols,
                          long **cand_cols, size_t *n_cols, shellbd_error *err)
{
  size_t columns = shellbd_table_columns(ref);
  *ref_cols = malloc((columns + 1) * sizeof **ref_cols);
  *cand_cols = malloc((columns + 1) * sizeof **cand_cols);
  *n_cols = 0;
  if (*ref_cols == NULL || *cand_cols == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  for (size_t c = 0; c < columns; c++) {
    const char *name = shellbd_table_column_name(ref, c);
    int is_key = list != NULL ? in_list(list, name) : 0;
    if (list == NULL)
      for (size_t k = 0; k < sizeof default_keys / sizeof default_keys[0]; k++)
        if (strcmp(name, default_keys[k]) == 0)
          is_key = 1;
    if (!is_key || in_list(ignore_a, name) || in_list(ignore_b, name))
      continue;
    long other = shellbd_table_find(cand, name);
    if (other < 0)
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "%s: key column '%s' missing (it is in %s)",
                               shellbd_table_name(cand), name,
                               shellbd_table_name(ref));
    (*ref_cols)[*n_cols] = (long) c;
    (*cand_cols)[*n_cols] = other;
    (*n_cols)++;
  }
  /* Every listed key must exist in the reference. */
  if (list != NULL) {
    const char *p = list;
    while (*p != '\0') {
      while (*p == ' ' || *p == ',')
        p++;
      const char *end = p;
      while (*end != '\0' && *end != ',')
        end++;
      if (end > p) {
        char name[64];
        size_t n = (size_t) (end - p) < sizeof name - 1 ? (size_t) (end - p)
                                                        : sizeof name - 1;
        memcpy(name, p, n);
        name[n] = '\0';
        while (n > 0 && name[n - 1] == ' ')
          name[--n] = '\0';
        if (n > 0 && shellbd_table_find(ref, name) < 0)
          return shellbd_error_set(err, SHELLBD_EINVAL,
                                   "%s: key column '%s' missing",
                                   shellbd_table_name(ref), name);
      }
      p = end;
    }
  }
  return SHELLBD_OK;
}

/* Compares one reference column with the candidate's; fills q. */
/* Welch's t = diff / se with nu degrees of freedom (compare.h, count) as the
 * normal z of the same one-sided tail: Q(z) = Q_t(t; nu). */
static double welch_z(double t, double sa, double na, double sb, double nb)
{
  double va = sa * sa, vb = sb * sb;
  double denominator = va * va / (na - 1.0)
                       + (isinf(nb) ? 0.0 : vb * vb / (nb - 1.0));
  if (!(denominator > 0.0))
    return t;
  double nu = (va + vb) * (va + vb) / denominator;
  return gsl_cdf_ugaussian_Qinv(gsl_cdf_tdist_Q(t, nu));
}

/* The sample count of a row (compare.h, count): a number >= 2. */
static int row_count(const shellbd_table *t, size_t row, long col, double *n,
                     shellbd_error *err)
{
  int status = shellbd_table_double(t, row, (size_t) col, n, err);
  if (status == SHELLBD_OK && !(*n >= 2.0))
    return shellbd_error_set(err, SHELLBD_EFORMAT,
                             "%s:%zu: %s: a standard error needs a sample "
                             "count >= 2, got '%s'", shellbd_table_name(t),
                             shellbd_table_line(t, row),
                             shellbd_table_column_name(t, (size_t) col),
                             shellbd_table_cell(t, row, (size_t) col));
  return status;
}

static int compare_column(const shellbd_table *ref, const shellbd_table *cand,
                          size_t col, int as_text, const size_t *match,
                          const long *key_cols,
                          size_t n_key, long ref_count, long cand_count,
                          const shellbd_compare_result *r,
                          shellbd_compare_quantity *q, shellbd_error *err)
{
  const char *name = shellbd_table_column_name(ref, col);
  snprintf(q->name, sizeof q->name, "%s", name);
  long ccol = shellbd_table_find(cand, name);
  if (ccol < 0) {
    q->kind = SHELLBD_COMPARE_MISSING;
    q->failed = 1;
    return SHELLBD_OK;
  }
  char se_name[80];
  snprintf(se_name, sizeof se_name, "%s_se", name);
  long ref_se = shellbd_table_find(ref, se_name);
  long cand_se = shellbd_table_find(cand, se_name);
  int numeric = !as_text && numeric_column(ref, col);
  q->kind = !numeric ? SHELLBD_COMPARE_TEXT
            : ref_se >= 0 ? SHELLBD_COMPARE_ZSCORE : SHELLBD_COMPARE_TOLERANCE;
  for (size_t row = 0; row < shellbd_table_rows(ref); row++) {
    if (match[row] == SIZE_MAX)
      continue;
    size_t crow = match[row];
    double score, a = 0.0, b = 0.0;
    int failed;
    if (!numeric) {
      failed = strcmp(shellbd_table_cell(ref, row, col),
                      shellbd_table_cell(cand, crow, (size_t) ccol)) != 0;
      score = failed ? 1.0 : 0.0;
    } else {
      int status = shellbd_table_double(ref, row, col, &a, err);
      if (status == SHELLBD_OK)
        status = shellbd_table_double(cand, crow, (size_t) ccol, &b, err);
      if (status != SHELLBD_OK)
        return status;
      double diff = fabs(b - a);
      double se = 0.0, sa = 0.0, sb = 0.0;
      if (ref_se >= 0) {
        status = shellbd_table_double(ref, row, (size_t) ref_se, &sa, err);
        if (status == SHELLBD_OK && cand_se >= 0)
          status = shellbd_table_double(cand, crow, (size_t) cand_se, &sb, err);
        if (status != SHELLBD_OK)
          return status;
        se = sqrt(sa * sa + sb * sb);
      }
      if (se > 0.0) {
        score = diff / se;
        if (ref_count >= 0) {
          double na, nb = HUGE_VAL;
          status = row_count(ref, row, ref_count, &na, err);
          if (status == SHELLBD_OK && cand_count >= 0 && cand_se >= 0)
            status = row_count(cand, crow, cand_count, &nb, err);
          if (status != SHELLBD_OK)
            return status;
          score = welch_z(score, sa, na, sb, nb);
        }
        failed = !(score <= r->z);
      } else {
        double bound = r->atol + r->rtol * fabs(a);
        score = bound > 0.0 ? diff / bound : (diff == 0.0 ? 0.0 : HUGE_VAL);
        failed = !(diff <= bound);
      }
    }
    q->compared++;
    q->failed += (size_t) failed;
    if (!q->have_worst || score > q->score) {
      q->have_worst = 1;
      q->score = score;
      q->reference = a;
      q->candidate = b;
      q->line = shellbd_table_line(ref, row);
      describe_key(ref, row, key_cols, n_key, q->key, sizeof q->key);
    }
  }
  return SHELLBD_OK;
}

int shellbd_compare_tables(const shellbd_table *ref, const shellbd_table *cand,
                           const shellbd_compare_params *p,
                           shellbd_compare_result **out, shellbd_error *err)
{
  *out = NULL;
  shellbd_compare_result *r = calloc(1, sizeof *r);
  if (r == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  int status = setting(ref, "rtol", p->rtol, 1e-12, &r->rtol, err);
  if (status == SHELLBD_OK)
    status = setting(ref, "atol", p->atol, 1e-12, &r->atol, err);
  if (status == SHELLBD_OK)
    status = setting(ref, "z", p->z, 4.0, &r->z, err);
  const shellbd_meta *meta = shellbd_table_meta(ref);
  const char *key_list = p->key != NULL ? p->key
                                        : shellbd_meta_get(meta, "compare.key");
  const char *meta_ignore = shellbd_meta_get(meta, "compare.ignore");
  long *ref_keys = NULL, *cand_keys = NULL;
  size_t n_key = 0;
  keyed_row *ref_index = NULL, *cand_index = NULL;
  size_t *match = NULL;
  const size_t n_ref = shellbd_table_rows(ref), n_cand = shellbd_table_rows(cand);
  if (status == SHELLBD_OK)
    status = split_key_list(ref, cand, key_list, p->ignore, meta_ignore,
                            &ref_keys, &cand_keys, &n_key, err);
  long ref_count = -1, cand_count = -1;
  if (status == SHELLBD_OK && p->count != NULL) {
    ref_count = shellbd_table_find(ref, p->count);
    cand_count = shellbd_table_find(cand, p->count);
    if (ref_count < 0)
      status = shellbd_error_set(err, SHELLBD_EINVAL,
                                 "%s: sample-count column '%s' missing",
                                 shellbd_table_name(ref), p->count);
  }
  match = malloc((n_ref > 0 ? n_ref : 1) * sizeof *match);
  if (status == SHELLBD_OK && match == NULL)
    status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  r->rows = n_ref;
  if (status == SHELLBD_OK && n_key == 0) {
    /* By position: the candidate must have the same rows in order. */
    for (size_t row = 0; row < n_ref; row++)
      match[row] = row < n_cand ? row : SIZE_MAX;
    r->missing_rows = n_ref > n_cand ? n_ref - n_cand : 0;
    r->extra_rows = n_cand > n_ref ? n_cand - n_ref : 0;
  } else if (status == SHELLBD_OK) {
    status = index_rows(ref, ref_keys, n_key, &ref_index, err);
    if (status == SHELLBD_OK)
      status = index_rows(cand, cand_keys, n_key, &cand_index, err);
    size_t found = 0;
    for (size_t k = 0; k < n_ref && status == SHELLBD_OK; k++) {
      keyed_row probe = { ref_index[k].key, 0 };
      keyed_row *hit = bsearch(&probe, cand_index, n_cand, sizeof *cand_index,
                               keyed_compare);
      match[ref_index[k].row] = hit != NULL ? hit->row : SIZE_MAX;
      if (hit == NULL)
        r->missing_rows++;
      else
        found++;
    }
    r->extra_rows = n_cand - found;
  }
  if (status == SHELLBD_OK) {
    size_t columns = shellbd_table_columns(ref);
    r->quantity = calloc(columns + 1, sizeof *r->quantity);
    if (r->quantity == NULL)
      status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    for (size_t c = 0; c < columns && status == SHELLBD_OK; c++) {
      const char *name = shellbd_table_column_name(ref, c);
      int skip = is_se_name(name) || in_list(meta_ignore, name)
                 || in_list(p->ignore, name);
      for (size_t k = 0; k < n_key; k++)
        skip |= ref_keys[k] == (long) c;
      for (size_t k = 0; k < sizeof default_ignored / sizeof default_ignored[0];
           k++)
        skip |= strcmp(name, default_ignored[k]) == 0;
      if (skip)
        continue;
      shellbd_compare_quantity *q = &r->quantity[r->n_quantities++];
      status = compare_column(ref, cand, c, in_list(p->text, name), match,
                              ref_keys, n_key, ref_count, cand_count, r, q,
                              err);
    }
    if (status == SHELLBD_OK && r->missing_rows > 0) {
      shellbd_compare_quantity *q = &r->quantity[r->n_quantities++];
      snprintf(q->name, sizeof q->name, "(rows)");
      q->kind = SHELLBD_COMPARE_ROWS;
      q->compared = n_ref;
      q->failed = r->missing_rows;
      for (size_t row = 0; row < n_ref; row++)
        if (match[row] == SIZE_MAX) {
          q->have_worst = 1;
          q->line = shellbd_table_line(ref, row);
          describe_key(ref, row, ref_keys, n_key, q->key, sizeof q->key);
          break;
        }
    }
  }
  if (status == SHELLBD_OK) {
    for (size_t k = 0; k < r->n_quantities; k++) {
      if (r->quantity[k].failed > 0)
        r->disagree++;
      else if (r->quantity[k].compared == 0)
        r->not_compared++;
      else
        r->agree++;
    }
    size_t used = 0;
    for (size_t k = 0; k < n_key && used + 1 < sizeof r->key; k++) {
      int n = snprintf(r->key + used, sizeof r->key - used, "%s%s",
                       k > 0 ? "," : "",
                       shellbd_table_column_name(ref, (size_t) ref_keys[k]));
      if (n < 0)
        break;
      used += (size_t) n;
    }
  }
  free(ref_keys);
  free(cand_keys);
  free_keyed(ref_index, n_ref);
  free_keyed(cand_index, n_cand);
  free(match);
  if (status != SHELLBD_OK) {
    shellbd_compare_result_free(r);
    return status;
  }
  *out = r;
  return SHELLBD_OK;
}

int shellbd_compare_files(const char *reference, const char *candidate,
                          const shellbd_compare_params *p,
                          shellbd_compare_result **out, shellbd_error *err)
{
  *out = NULL;
  shellbd_table *ref = NULL, *cand = NULL;
  int status = shellbd_table_read(reference, SHELLBD_TABLE_HEADER_REQUIRED,
                                  &ref, err);
  if (status == SHELLBD_OK)
    status = shellbd_table_read(candidate, SHELLBD_TABLE_HEADER_REQUIRED,
                                &cand, err);
  if (status == SHELLBD_OK)
    status = shellbd_compare_tables(ref, cand, p, out, err);
  shellbd_table_free(ref);
  shellbd_table_free(cand);
  return status;
}

static const char *kind_name(int kind)
{
  switch (kind) {
  case SHELLBD_COMPARE_TOLERANCE: return "tol";
  case SHELLBD_COMPARE_ZSCORE: return "z";
  case SHELLBD_COMPARE_TEXT: return "text";
  case SHELLBD_COMPARE_MISSING: return "missing";
  default: return "rows";
  }
}

int shellbd_compare_write(FILE *stream, const shellbd_compare_result *r)
{
  int failed = fprintf(stream, "%-22s %-7s %8s %8s %-9s %-24s %-24s %s\n",
                       "quantity", "kind", "cells", "failed", "score",
                       "reference", "candidate", "worst at") < 0;
  for (size_t k = 0; k < r->n_quantities && !failed; k++) {
    const shellbd_compare_quantity *q = &r->quantity[k];
    char score[32] = "-", a[32] = "-", b[32] = "-";
    if (q->have_worst && (q->kind == SHELLBD_COMPARE_TOLERANCE
                          || q->kind == SHELLBD_COMPARE_ZSCORE)) {
      snprintf(score, sizeof score, "%.3g", q->score);
      snprintf(a, sizeof a, "%.17g", q->reference);
      snprintf(b, sizeof b, "%.17g", q->candidate);
    }
    char where[200] = "-";
    if (q->have_worst)
      snprintf(where, sizeof where, "line %zu: %s", q->line, q->key);
    failed |= fprintf(stream, "%-22s %-7s %8zu %8zu %-9s %-24s %-24s %s%s\n",
                      q->name, kind_name(q->kind), q->compared, q->failed,
                      score, a, b, where,
                      q->failed > 0 ? "  DISAGREE"
                      : q->compared == 0 ? "  NOT COMPARED" : "") < 0;
  }
  char none[64] = "";
  if (r->not_compared > 0)
    snprintf(none, sizeof none, ", %zu not compared (no cell)",
             r->not_compared);
  failed |= fprintf(stream,
                    "%zu quantities: %zu agree, %zu disagree%s; %zu rows "
                    "(%zu missing, %zu extra); key %s; tol |c - r| <= %g + "
                    "%g |r| (score <= 1), z <= %g\n",
                    r->n_quantities, r->agree, r->disagree, none, r->rows,
                    r->missing_rows, r->extra_rows,
                    r->key[0] != '\0' ? r->key : "(row order)", r->atol,
                    r->rtol, r->z) < 0;
  return failed || ferror(stream) ? SHELLBD_EIO : SHELLBD_OK;
}
