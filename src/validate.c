/* validate.c: the validation ladder (shellbd/validate.h): the manifest of
 * checks, each run by compare.h on a reference and a candidate table; the
 * inputs a candidate needs; the states of the forces reference. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gsl/gsl_cdf.h>

#include "shellbd/output.h"
#include "shellbd/parse.h"
#include "shellbd/table.h"
#include "shellbd/validate.h"
#include "shellbd/zerot.h"

/* ---- states ----------------------------------------------------------------- */

static const char *const state_names[] = { "built", "stretch", "wave" };

const char *shellbd_state_name(int deformation)
{
  return deformation >= 0 && deformation < 3 ? state_names[deformation] : "?";
}

int shellbd_state_parse(const char *text, shellbd_state *s, shellbd_error *err)
{
  const char *at = strrchr(text, '@');
  char deformation[64];
  if (at == NULL || (size_t) (at - text) >= sizeof deformation)
    return shellbd_error_set(err, SHELLBD_EINVAL, "expected DEFORMATION@"
                             "TENSION, got '%s'", text);
  if (shellbd_parse_double(at + 1, &s->tension) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EINVAL, "'%s': tension: expected a "
                             "finite number", text);
  snprintf(deformation, sizeof deformation, "%.*s", (int) (at - text), text);
  char *colon = strchr(deformation, ':');
  if (colon != NULL)
    *colon++ = '\0';
  s->deformation = -1;
  for (int d = 0; d < 3; d++)
    if (strcmp(deformation, state_names[d]) == 0)
      s->deformation = d;
  if (s->deformation < 0)
    return shellbd_error_set(err, SHELLBD_EINVAL, "'%s': expected built, "
                             "stretch:S or wave:A before '@'", text);
  s->amplitude = 0.0;
  if (s->deformation == SHELLBD_STATE_BUILT) {
    if (colon != NULL)
      return shellbd_error_set(err, SHELLBD_EINVAL, "'%s': built takes no "
                               "amplitude", text);
    return SHELLBD_OK;
  }
  if (colon == NULL || shellbd_parse_double(colon, &s->amplitude) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EINVAL, "'%s': expected an "
                             "amplitude after ':'", text);
  if (s->deformation == SHELLBD_STATE_STRETCH && !(s->amplitude > -1.0))
    return shellbd_error_set(err, SHELLBD_EINVAL, "'%s': stretch needs "
                             "S > -1", text);
  return SHELLBD_OK;
}

void shellbd_state_positions(const shellbd_network *net, const shellbd_state *s,
                             double *r)
{
  const size_t n = net->n_beads;
  const double *r0 = net->r;
  memcpy(r, r0, 3 * n * sizeof *r);
  if (s->deformation == SHELLBD_STATE_STRETCH) {
    double c[3] = { 0.0, 0.0, 0.0 };
    for (int a = 0; a < 3; a++) {
      for (size_t i = 0; i < n; i++)
        c[a] += r0[a * n + i];
      c[a] /= (double) n;
    }
    double along = 1.0 + s->amplitude, across = 1.0 / sqrt(1.0 + s->amplitude);
    for (size_t i = 0; i < n; i++) {
      r[i] = c[0] + along * (r0[i] - c[0]);
      r[n + i] = c[1] + across * (r0[n + i] - c[1]);
      r[2 * n + i] = c[2] + across * (r0[2 * n + i] - c[2]);
    }
  } else if (s->deformation == SHELLBD_STATE_WAVE) {
    const double a = s->amplitude;
    for (size_t i = 0; i < n; i++) {
      double x = r0[i], y = r0[n + i], z = r0[2 * n + i];
      r[i] = x + a * sin(3.1 * y + 1.7 * z);
      r[n + i] = y + a * sin(2.3 * z + 1.3 * x);
      r[2 * n + i] = z + a * sin(2.9 * x + 1.1 * y);
    }
  }
}

void shellbd_state_vector(size_t n, double *v)
{
  for (size_t i = 0; i < n; i++) {
    double k = (double) i;
    v[i] = sin(1.1 * k + 0.3);
    v[n + i] = sin(0.7 * k + 1.2);
    v[2 * n + i] = sin(0.37 * k + 2.1);
  }
}

/* ---- the manifest ------------------------------------------------------------ */

static char *dup_string(const char *s)
{
  size_t n = strlen(s) + 1;
  char *copy = malloc(n);
  if (copy != NULL)
    memcpy(copy, s, n);
  return copy;
}

static void check_clear(shellbd_validate_check *c)
{
  char **fields[] = { &c->quantity, &c->reference, &c->candidate, &c->key,
                      &c->columns, &c->text, &c->count, &c->network,
                      &c->input, &c->pending, &c->why };
  for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) {
    free(*fields[k]);
    *fields[k] = NULL;
  }
}

void shellbd_validate_manifest_free(shellbd_validate_manifest *m)
{
  if (m == NULL)
    return;
  for (size_t k = 0; k < m->n_checks; k++)
    check_clear(&m->check[k]);
  free(m->check);
  free(m->path);
  free(m->dir);
  free(m);
}

static char **string_field(shellbd_validate_check *c, const char *name)
{
  static const char *const names[] = { "quantity", "reference", "candidate",
                                       "key", "columns", "text", "count",
                                       "network", "input", "pending", "why" };
  char **fields[] = { &c->quantity, &c->reference, &c->candidate, &c->key,
                      &c->columns, &c->text, &c->count, &c->network,
                      &c->input, &c->pending, &c->why };
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
    if (strcmp(name, names[k]) == 0)
      return fields[k];
  return NULL;
}

/* Trims blanks at both ends in place. */
static char *trim(char *s)
{
  while (*s == ' ' || *s == '\t')
    s++;
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\n'
                   || s[n - 1] == '\r'))
    s[--n] = '\0';
  return s;
}

/* The required fields of a finished check, named at its "[name]" line. */
static int check_complete(const char *path, const shellbd_validate_check *c,
                          shellbd_error *err)
{
  const char *missing = NULL;
  if (c->level < 1 || c->level > SHELLBD_VALIDATE_LEVELS)
    missing = "level";
  else if (c->quantity == NULL)
    missing = "quantity";
  else if (c->reference == NULL)
    missing = "reference";
  else if (c->candidate == NULL)
    missing = "candidate";
  else if (c->key == NULL)
    missing = "key";
  else if (c->columns == NULL)
    missing = "columns";
  else if (c->why == NULL)
    missing = "why";
  else if (c->pending == NULL && c->alpha <= 0.0
           && (c->rtol < 0.0 || c->atol < 0.0))
    missing = "rtol and atol (or alpha)";
  if (missing != NULL)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: [%s]: %s: "
                             "missing", path, c->line, c->name, missing);
  if (strchr(c->candidate, '/') != NULL)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: [%s]: candidate: "
                             "expected a file name without '/'", path,
                             c->line, c->name);
  return SHELLBD_OK;
}

int shellbd_validate_manifest_read(const char *path,
                                   shellbd_validate_manifest **out,
                                   shellbd_error *err)
{
  *out = NULL;
  FILE *f = fopen(path, "r");
  if (f == NULL)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: %s", path,
                             strerror(errno));
  shellbd_validate_manifest *m = calloc(1, sizeof *m);
  int status = SHELLBD_OK;
  if (m == NULL || (m->path = dup_string(path)) == NULL)
    status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  if (status == SHELLBD_OK) {
    const char *slash = strrchr(path, '/');
    m->dir = slash == NULL ? dup_string(".") : malloc((size_t) (slash - path) + 2);
    if (m->dir == NULL)
      status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    else if (slash != NULL)
      snprintf(m->dir, (size_t) (slash - path) + 2, "%.*s",
               slash == path ? 1 : (int) (slash - path), path);
  }
  size_t capacity = 0, lineno = 0;
  char line[4096];
  shellbd_validate_check *c = NULL;
  char **last = NULL;   /* the text field an indented line continues */
  while (status == SHELLBD_OK && fgets(line, sizeof line, f) != NULL) {
    lineno++;
    if (strchr(line, '\n') == NULL && !feof(f)) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: line longer "
                                 "than %zu characters", path, lineno,
                                 sizeof line - 2);
      break;
    }
    int indented = line[0] == ' ' || line[0] == '\t';
    char *s = trim(line);
    if (*s == '\0' || *s == '#')
      continue;
    if (indented) {
      /* An indented line continues the text of the field before it. */
      if (last == NULL) {
        status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: an indented "
                                   "line continues a text field, and none "
                                   "precedes it", path, lineno);
        break;
      }
      size_t a = strlen(*last), b = strlen(s);
      char *longer = realloc(*last, a + b + 2);
      if (longer == NULL) {
        status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
        break;
      }
      longer[a] = ' ';
      memcpy(longer + a + 1, s, b + 1);
      *last = longer;
      continue;
    }
    last = NULL;
    if (*s == '[') {
      size_t n = strlen(s);
      if (n < 3 || s[n - 1] != ']' || n - 2 >= sizeof c->name) {
        status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: expected "
                                   "[name] (at most %zu characters)", path,
                                   lineno, sizeof c->name - 1);
        break;
      }
      if (c != NULL
          && (status = check_complete(path, c, err)) != SHELLBD_OK)
        break;
      for (size_t k = 0; k < m->n_checks; k++)
        if (strncmp(m->check[k].name, s + 1, n - 2) == 0
            && m->check[k].name[n - 2] == '\0') {
          status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: [%.*s]: "
                                     "also the name of line %zu", path,
                                     lineno, (int) (n - 2), s + 1,
                                     m->check[k].line);
          break;
        }
      if (status != SHELLBD_OK)
        break;
      if (m->n_checks == capacity) {
        size_t bigger = capacity > 0 ? 2 * capacity : 16;
        shellbd_validate_check *grown = realloc(m->check,
                                                bigger * sizeof *grown);
        if (grown == NULL) {
          status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
          break;
        }
        m->check = grown;
        capacity = bigger;
      }
      c = &m->check[m->n_checks++];
      memset(c, 0, sizeof *c);
      snprintf(c->name, sizeof c->name, "%.*s", (int) (n - 2), s + 1);
      c->line = lineno;
      c->rtol = c->atol = -1.0;
      continue;
    }
    char *eq = strchr(s, '=');
    if (eq == NULL || c == NULL) {
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: expected "
                                 "%s", path, lineno, c == NULL ? "[name]"
                                 : "field = value");
      break;
    }
    *eq = '\0';
    char *name = trim(s), *value = trim(eq + 1);
    if (strcmp(name, "level") == 0) {
      long v;
      if (shellbd_parse_long(value, &v) != SHELLBD_OK || v < 1
          || v > SHELLBD_VALIDATE_LEVELS)
        status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: level: "
                                   "expected 1 to %d, got '%s'", path, lineno,
                                   SHELLBD_VALIDATE_LEVELS, value);
      else
        c->level = (int) v;
    } else if (strcmp(name, "rtol") == 0 || strcmp(name, "atol") == 0
               || strcmp(name, "alpha") == 0) {
      double v;
      int bad = shellbd_parse_double(value, &v) != SHELLBD_OK || v < 0.0
                || (name[0] == 'a' && name[1] == 'l' && !(v > 0.0 && v < 1.0));
      if (bad)
        status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: %s: "
                                   "expected a number %s, got '%s'", path,
                                   lineno, name, name[1] == 'l'
                                   ? "in (0, 1)" : ">= 0", value);
      else if (strcmp(name, "rtol") == 0)
        c->rtol = v;
      else if (strcmp(name, "atol") == 0)
        c->atol = v;
      else
        c->alpha = v;
    } else {
      char **field = string_field(c, name);
      if (field == NULL)
        status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: %s: unknown "
                                   "field", path, lineno, name);
      else if (*value == '\0')
        status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: %s: empty",
                                   path, lineno, name);
      else if (*field != NULL)
        status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: %s: given "
                                   "twice", path, lineno, name);
      else if ((*field = dup_string(value)) == NULL)
        status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
      else
        last = field;
    }
  }
  if (status == SHELLBD_OK && ferror(f))
    status = shellbd_error_set(err, SHELLBD_EIO, "%s: read error", path);
  fclose(f);
  if (status == SHELLBD_OK && c != NULL)
    status = check_complete(path, c, err);
  if (status == SHELLBD_OK && m->n_checks == 0)
    status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no [check]", path);
  if (status != SHELLBD_OK) {
    shellbd_validate_manifest_free(m);
    return status;
  }
  *out = m;
  return SHELLBD_OK;
}

/* ---- running the checks ------------------------------------------------------- */

static int join_path(char *buffer, size_t size, const char *dir,
                     const char *name, shellbd_error *err)
{
  int n = snprintf(buffer, size, "%s/%s", dir, name);
  if (n < 0 || (size_t) n >= size)
    return shellbd_error_set(err, SHELLBD_EINVAL, "%s/%s: path too long", dir,
                             name);
  return SHELLBD_OK;
}

/* 1 when name is an item of the comma list. */
static int listed(const char *list, const char *name)
{
  size_t n = strlen(name);
  for (const char *p = list; *p != '\0';) {
    while (*p == ' ' || *p == ',')
      p++;
    const char *end = p;
    while (*end != '\0' && *end != ',')
      end++;
    const char *last = end;
    while (last > p && last[-1] == ' ')
      last--;
    if ((size_t) (last - p) == n && n > 0 && strncmp(p, name, n) == 0)
      return 1;
    p = end;
  }
  return 0;
}

/* Every item of list is a column of t. */
static int columns_present(const shellbd_table *t, const char *list,
                           const char *what, const char *manifest,
                           const shellbd_validate_check *c, shellbd_error *err)
{
  char buffer[1024];
  snprintf(buffer, sizeof buffer, "%s", list);
  char *save = NULL;
  for (char *tok = strtok_r(buffer, ",", &save); tok != NULL;
       tok = strtok_r(NULL, ",", &save)) {
    tok = trim(tok);
    if (*tok != '\0' && shellbd_table_find(t, tok) < 0)
      return shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: [%s]: %s: '%s' "
                               "is not a column of %s", manifest, c->line,
                               c->name, what, tok, shellbd_table_name(t));
  }
  return SHELLBD_OK;
}

/* How far a quantity is from failing: score over its limit (> 1: fails). */
static double badness(const shellbd_compare_quantity *q, double z)
{
  switch (q->kind) {
  case SHELLBD_COMPARE_TOLERANCE: return q->have_worst ? q->score : 0.0;
  case SHELLBD_COMPARE_ZSCORE: return q->have_worst ? q->score / z : 0.0;
  default: return q->failed > 0 ? HUGE_VAL : 0.0;
  }
}

/* One check at threshold z (stochastic checks) into o. */
static int run_check(const shellbd_validate_manifest *m,
                     const shellbd_validate_check *c, const char *dir, double z,
                     shellbd_validate_outcome *o, shellbd_error *err)
{
  char ref_path[4096], cand_path[4096];
  int status = join_path(ref_path, sizeof ref_path, m->dir, c->reference, err);
  if (status == SHELLBD_OK)
    status = join_path(cand_path, sizeof cand_path, dir, c->candidate, err);
  if (status != SHELLBD_OK)
    return status;
  struct stat st;
  if (stat(cand_path, &st) != 0 && errno == ENOENT) {
    o->verdict = SHELLBD_VALIDATE_NOT_RUN;
    snprintf(o->reason, sizeof o->reason, "no %s", c->candidate);
    return SHELLBD_OK;
  }
  shellbd_table *ref = NULL, *cand = NULL;
  status = shellbd_table_read(ref_path, SHELLBD_TABLE_HEADER_REQUIRED, &ref,
                              err);
  if (status == SHELLBD_OK)
    status = columns_present(ref, c->columns, "columns", m->path, c, err);
  if (status == SHELLBD_OK)
    status = columns_present(ref, c->key, "key", m->path, c, err);
  if (status == SHELLBD_OK)
    status = shellbd_table_read(cand_path, SHELLBD_TABLE_HEADER_REQUIRED,
                                &cand, err);
  /* Everything but the key and the listed columns is ignored. */
  char *ignore = NULL;
  if (status == SHELLBD_OK) {
    size_t size = 1;
    for (size_t k = 0; k < shellbd_table_columns(ref); k++)
      size += strlen(shellbd_table_column_name(ref, k)) + 1;
    ignore = malloc(size);
    if (ignore == NULL)
      status = shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    else {
      ignore[0] = '\0';
      for (size_t k = 0; k < shellbd_table_columns(ref); k++) {
        const char *name = shellbd_table_column_name(ref, k);
        if (listed(c->columns, name) || listed(c->key, name))
          continue;
        if (ignore[0] != '\0')
          strcat(ignore, ",");
        strcat(ignore, name);
      }
    }
  }
  if (status == SHELLBD_OK) {
    shellbd_compare_params p;
    shellbd_compare_params_default(&p);
    p.key = c->key;
    p.ignore = ignore;
    p.count = c->count;
    p.text = c->text;
    if (c->alpha > 0.0) {
      /* Stochastic cells by z; a deterministic one (both SEs 0, e.g. a
       * quantity zero by symmetry) by rounding. */
      p.z = z;
      p.rtol = c->rtol >= 0.0 ? c->rtol : 1e-12;
      p.atol = c->atol >= 0.0 ? c->atol : 1e-12;
    } else {
      p.rtol = c->rtol;
      p.atol = c->atol;
    }
    status = shellbd_compare_tables(ref, cand, &p, &o->result, err);
  }
  free(ignore);
  shellbd_table_free(ref);
  shellbd_table_free(cand);
  if (status != SHELLBD_OK)
    return status;
  o->verdict = o->result->disagree > 0 ? SHELLBD_VALIDATE_DISAGREE
                                       : SHELLBD_VALIDATE_AGREE;
  o->z = z;
  double worst = -1.0;
  for (size_t k = 0; k < o->result->n_quantities; k++) {
    double b = badness(&o->result->quantity[k], z);
    if (b > worst) {
      worst = b;
      o->worst = k;
    }
  }
  return SHELLBD_OK;
}

void shellbd_validate_outcome_clear(shellbd_validate_outcome *o)
{
  shellbd_compare_result_free(o->result);
  memset(o, 0, sizeof *o);
}

int shellbd_validate_run(const shellbd_validate_manifest *m, const char *dir,
                         shellbd_validate_outcome *outcome, shellbd_error *err)
{
  int status = SHELLBD_OK;
  for (size_t k = 0; k < m->n_checks; k++)
    memset(&outcome[k], 0, sizeof outcome[k]);
  /* First pass: deterministic checks, and the stochastic ones at z = inf to
   * count the cells m of each level's family. */
  size_t cells[SHELLBD_VALIDATE_LEVELS + 1] = { 0 };
  double alpha[SHELLBD_VALIDATE_LEVELS + 1] = { 0 };
  for (size_t k = 0; k < m->n_checks && status == SHELLBD_OK; k++) {
    const shellbd_validate_check *c = &m->check[k];
    if (c->pending != NULL) {
      outcome[k].verdict = SHELLBD_VALIDATE_NOT_RUN;
      snprintf(outcome[k].reason, sizeof outcome[k].reason,
               "reference pending: %s", c->pending);
      continue;
    }
    status = run_check(m, c, dir, HUGE_VAL, &outcome[k], err);
    if (status != SHELLBD_OK || c->alpha <= 0.0 || outcome[k].result == NULL)
      continue;
    if (alpha[c->level] > 0.0 && alpha[c->level] != c->alpha)
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: [%s]: alpha: "
                                 "the level's checks need one family-wise "
                                 "rate", m->path, c->line, c->name);
    alpha[c->level] = c->alpha;
    for (size_t q = 0; q < outcome[k].result->n_quantities; q++)
      if (outcome[k].result->quantity[q].kind == SHELLBD_COMPARE_ZSCORE)
        cells[c->level] += outcome[k].result->quantity[q].compared;
  }
  /* Second pass: Bonferroni's threshold over the family, z =
   * Q^{-1}(alpha / 2m) (two-sided). */
  for (size_t k = 0; k < m->n_checks && status == SHELLBD_OK; k++) {
    const shellbd_validate_check *c = &m->check[k];
    if (c->alpha <= 0.0 || outcome[k].result == NULL)
      continue;
    size_t family = cells[c->level] > 0 ? cells[c->level] : 1;
    double z = gsl_cdf_ugaussian_Qinv(c->alpha / (2.0 * (double) family));
    shellbd_validate_outcome_clear(&outcome[k]);
    status = run_check(m, c, dir, z, &outcome[k], err);
    outcome[k].family = family;
  }
  if (status != SHELLBD_OK)
    for (size_t k = 0; k < m->n_checks; k++)
      shellbd_validate_outcome_clear(&outcome[k]);
  return status;
}

/* ---- the table ----------------------------------------------------------------- */

static const char *verdict_name(int v)
{
  return v == SHELLBD_VALIDATE_AGREE ? "agree"
         : v == SHELLBD_VALIDATE_DISAGREE ? "DISAGREE" : "not run";
}

static void describe_worst(const shellbd_validate_outcome *o, char *buffer,
                           size_t size)
{
  if (o->result == NULL || o->result->n_quantities == 0) {
    snprintf(buffer, size, "-");
    return;
  }
  const shellbd_compare_quantity *q = &o->result->quantity[o->worst];
  switch (q->kind) {
  case SHELLBD_COMPARE_TOLERANCE:
    snprintf(buffer, size, "%s: |c - r| = %.3g (%.3g of tol) at %s", q->name,
             fabs(q->candidate - q->reference), q->score, q->key);
    break;
  case SHELLBD_COMPARE_ZSCORE:
    snprintf(buffer, size, "%s: z = %.3g at %s", q->name, q->score, q->key);
    break;
  case SHELLBD_COMPARE_MISSING:
    snprintf(buffer, size, "%s: column missing", q->name);
    break;
  case SHELLBD_COMPARE_ROWS:
    snprintf(buffer, size, "%zu rows missing, first %s", q->failed, q->key);
    break;
  default:
    if (q->failed > 0)
      snprintf(buffer, size, "%s: text differs at %s", q->name, q->key);
    else
      snprintf(buffer, size, "%s: equal as text in %zu cells", q->name,
               q->compared);
  }
}

static void describe_tolerance(const shellbd_validate_check *c,
                               const shellbd_validate_outcome *o, char *buffer,
                               size_t size)
{
  if (c->alpha > 0.0 && o->result != NULL)
    snprintf(buffer, size, "z <= %.3g (alpha %g / 2m, m = %zu; Welch)", o->z,
             c->alpha, o->family);
  else if (c->alpha > 0.0)
    snprintf(buffer, size, "z: Bonferroni, alpha %g", c->alpha);
  else if (c->rtol == 0.0 && c->atol == 0.0)
    snprintf(buffer, size, "equal, bit for bit");
  else if (c->rtol >= 0.0)
    snprintf(buffer, size, "%g + %g |r|", c->atol, c->rtol);
  else
    snprintf(buffer, size, "-");
}

int shellbd_validate_write(FILE *stream, const shellbd_validate_manifest *m,
                           const shellbd_validate_outcome *outcome,
                           const char *dir, int markdown)
{
  int failed = 0;
  if (markdown)
    failed |= fprintf(stream, "# shellbd validate: %s\n\nManifest: `%s`.\n\n"
                      "| level | check | quantity | worst cell | tolerance "
                      "| verdict |\n|---|---|---|---|---|---|\n", dir,
                      m->path) < 0;
  else
    failed |= fprintf(stream, "%-5s %-24s %-22s %-60s %-30s %s\n", "level",
                      "check", "quantity", "worst cell", "tolerance",
                      "verdict") < 0;
  for (size_t k = 0; k < m->n_checks && !failed; k++) {
    const shellbd_validate_check *c = &m->check[k];
    const shellbd_validate_outcome *o = &outcome[k];
    char worst[400], tolerance[160];
    if (o->verdict == SHELLBD_VALIDATE_NOT_RUN && c->pending != NULL)
      snprintf(worst, sizeof worst, "(reference pending)");
    else if (o->verdict == SHELLBD_VALIDATE_NOT_RUN)
      snprintf(worst, sizeof worst, "(%s)", o->reason);
    else
      describe_worst(o, worst, sizeof worst);
    describe_tolerance(c, o, tolerance, sizeof tolerance);
    if (markdown) {
      /* '|' ends a Markdown table cell: written as "\|". */
      const char *cells[] = { c->name, c->quantity, worst, tolerance,
                              verdict_name(o->verdict) };
      failed |= fprintf(stream, "| %d |", c->level) < 0;
      for (size_t j = 0; j < 5 && !failed; j++) {
        failed |= fputc(' ', stream) == EOF;
        for (const char *p = cells[j]; *p != '\0' && !failed; p++)
          failed |= (*p == '|' && fputc('\\', stream) == EOF)
                    || fputc(*p, stream) == EOF;
        failed |= fputs(" |", stream) == EOF;
      }
      failed |= fputc('\n', stream) == EOF;
    }
    else
      failed |= fprintf(stream, "%-5d %-24s %-22s %-60s %-30s %s\n", c->level,
                        c->name, c->quantity, worst, tolerance,
                        verdict_name(o->verdict)) < 0;
  }
  /* Every quantity that disagrees, by name. */
  int any = 0;
  for (size_t k = 0; k < m->n_checks && !failed; k++) {
    const shellbd_validate_outcome *o = &outcome[k];
    if (o->verdict != SHELLBD_VALIDATE_DISAGREE)
      continue;
    for (size_t j = 0; j < o->result->n_quantities && !failed; j++) {
      const shellbd_compare_quantity *q = &o->result->quantity[j];
      if (q->failed == 0)
        continue;
      if (!any && markdown)
        failed |= fputs("\nDisagreements:\n\n", stream) < 0;
      any = 1;
      if (q->kind == SHELLBD_COMPARE_MISSING)
        failed |= fprintf(stream, "%slevel %d %s: %s: the candidate has no "
                          "such column\n", markdown ? "- " : "",
                          m->check[k].level, m->check[k].name, q->name) < 0;
      else if (q->kind == SHELLBD_COMPARE_ROWS)
        failed |= fprintf(stream, "%slevel %d %s: %zu of %zu reference rows "
                          "missing (first: line %zu, %s)\n",
                          markdown ? "- " : "", m->check[k].level,
                          m->check[k].name, q->failed, q->compared, q->line,
                          q->key) < 0;
      else if (q->kind == SHELLBD_COMPARE_TEXT)
        failed |= fprintf(stream, "%slevel %d %s: %s disagrees in %zu of %zu "
                          "cells (as text); first at %s (line %zu)\n",
                          markdown ? "- " : "", m->check[k].level,
                          m->check[k].name, q->name, q->failed, q->compared,
                          q->key, q->line) < 0;
      else
        failed |= fprintf(stream, "%slevel %d %s: %s disagrees in %zu of %zu "
                          "cells; worst at %s (line %zu): reference %.17g, "
                          "candidate %.17g\n", markdown ? "- " : "",
                          m->check[k].level, m->check[k].name, q->name,
                          q->failed, q->compared, q->key, q->line,
                          q->reference, q->candidate) < 0;
    }
  }
  /* One line per level. */
  failed |= fputs(markdown ? "\nLevels:\n\n" : "", stream) < 0;
  for (int level = 1; level <= SHELLBD_VALIDATE_LEVELS && !failed; level++) {
    size_t total = 0, ran = 0, bad = 0;
    for (size_t k = 0; k < m->n_checks; k++) {
      if (m->check[k].level != level)
        continue;
      total++;
      ran += outcome[k].verdict != SHELLBD_VALIDATE_NOT_RUN;
      bad += outcome[k].verdict == SHELLBD_VALIDATE_DISAGREE;
    }
    const char *v = bad > 0 ? "DISAGREE" : ran > 0 ? "agree" : "not run";
    failed |= fprintf(stream, "%slevel %d: %s (%zu of %zu checks run, %zu "
                      "disagree)", markdown ? "- " : "", level, v, ran,
                      total, bad) < 0;
    /* Why a check is pending, once per level. */
    for (size_t k = 0; k < m->n_checks && !failed; k++)
      if (m->check[k].level == level && m->check[k].pending != NULL) {
        failed |= fprintf(stream, "; reference pending: %s",
                          m->check[k].pending) < 0;
        break;
      }
    failed |= fputc('\n', stream) == EOF;
  }
  return failed || ferror(stream) ? SHELLBD_EIO : SHELLBD_OK;
}

/* ---- --init ----------------------------------------------------------------------- */

static int make_dir(const char *path, shellbd_error *err)
{
  if (mkdir(path, 0777) != 0 && errno != EEXIST)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: %s", path,
                             strerror(errno));
  return SHELLBD_OK;
}

/* The network's file name without directory and ".net". */
static void network_base(const char *network, char *buffer, size_t size)
{
  const char *slash = strrchr(network, '/');
  const char *base = slash != NULL ? slash + 1 : network;
  size_t n = strlen(base);
  if (n > 4 && strcmp(base + n - 4, ".net") == 0)
    n -= 4;
  snprintf(buffer, size, "%.*s", (int) n, base);
}

/* dir/<name><suffix> into buffer. */
static int input_path(char *buffer, size_t size, const char *dir,
                      const char *name, const char *suffix, shellbd_error *err)
{
  int n = snprintf(buffer, size, "%s/%s%s", dir, name, suffix);
  if (n < 0 || (size_t) n >= size)
    return shellbd_error_set(err, SHELLBD_EINVAL, "%s/%s%s: path too long",
                             dir, name, suffix);
  return SHELLBD_OK;
}

static int commit(shellbd_output *out, int failed, const char *path,
                  shellbd_error *err)
{
  if (failed) {
    shellbd_output_abort(out);
    return shellbd_error_set(err, SHELLBD_EIO, "%s: write failed", path);
  }
  return shellbd_output_commit(out, err);
}

/* inputs/<base>.net: the network as the manifest names it. */
static int write_network(const char *path, const shellbd_network *net,
                         shellbd_error *err)
{
  return shellbd_network_save(path, net, err);
}

/* inputs/<base>-states.csv: state, tension, positions and v of every state
 * of the forces reference (its "# state.K = SPEC" lines). */
static int write_states(const char *path, const shellbd_network *net,
                        const shellbd_table *ref, const char *base,
                        shellbd_error *err)
{
  const shellbd_meta *meta = shellbd_table_meta(ref);
  const size_t n = net->n_beads;
  double *r = malloc(3 * n * sizeof *r), *v = malloc(3 * n * sizeof *v);
  if (r == NULL || v == NULL) {
    free(r);
    free(v);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  }
  shellbd_state_vector(n, v);
  shellbd_output *out = shellbd_output_open(path, err);
  int status = out == NULL ? err->status : SHELLBD_OK, failed = 0;
  FILE *s = out != NULL ? shellbd_output_stream(out) : NULL;
  if (status == SHELLBD_OK) {
    failed |= fprintf(s, "# network = %s.net\n# vector = v_i = (sin(1.1 i + "
                      "0.3), sin(0.7 i + 1.2), sin(0.37 i + 2.1))\n", base) < 0;
    failed |= fputs("state,tension,bead,x,y,z,vx,vy,vz\n", s) < 0;
  }
  for (size_t k = 0; status == SHELLBD_OK && !failed; k++) {
    char key[32];
    snprintf(key, sizeof key, "state.%zu", k);
    const char *spec = shellbd_meta_get(meta, key);
    if (spec == NULL) {
      if (k == 0)
        status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s: no '# state.0 "
                                   "= SPEC' line", shellbd_table_name(ref));
      break;
    }
    shellbd_state st;
    status = shellbd_state_parse(spec, &st, err);
    if (status != SHELLBD_OK) {
      shellbd_error_prefix(err, shellbd_table_name(ref));
      break;
    }
    shellbd_state_positions(net, &st, r);
    for (size_t i = 0; i < n && !failed; i++)
      failed |= fprintf(s, "%zu,%.17g,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,"
                        "%.17g\n", k, st.tension, i, r[i], r[n + i],
                        r[2 * n + i], v[i], v[n + i], v[2 * n + i]) < 0;
  }
  free(r);
  free(v);
  if (status != SHELLBD_OK) {
    shellbd_output_abort(out);
    return status;
  }
  return commit(out, failed, path, err);
}

/* inputs/<check>-points.csv: the reference's metadata and the key columns
 * of its rows, the points at which the candidate reports (rows = 0: the
 * column names only, for a trajectory whose rows are every bead at each
 * step of "# validate.steps = S0 S1 ...", the distinct values of the
 * reference's column "step", and whose noise "# validate.noise" names;
 * "# validate.candidate" and "# validate.network" name the file to write
 * and the network to start from). */
static int write_points(const char *path, const shellbd_table *ref,
                        const char *key, int rows,
                        const shellbd_validate_check *c, const char *base,
                        shellbd_error *err)
{
  shellbd_output *out = shellbd_output_open(path, err);
  if (out == NULL)
    return err->status;
  FILE *s = shellbd_output_stream(out);
  int failed = shellbd_meta_write(s, shellbd_table_meta(ref), "# ")
               != SHELLBD_OK;
  long step = shellbd_table_find(ref, "step");
  if (!rows && !failed) {
    failed |= fputs("# validate.noise = the counter-based noise of "
                    "docs/model.md (\"Counter-based noise\"): the rng, "
                    "seed, stage and layout above\n", s) < 0;
    failed |= fprintf(s, "# validate.candidate = %s\n", c->candidate) < 0;
    if (base[0] != '\0')
      failed |= fprintf(s, "# validate.network = %s.net\n", base) < 0;
    failed |= fputs("# validate.steps =", s) < 0;
    /* The reference's rows are grouped by step. */
    for (size_t row = 0; step >= 0 && row < shellbd_table_rows(ref)
                         && !failed; row++) {
      const char *cell = shellbd_table_cell(ref, row, (size_t) step);
      if (row == 0
          || strcmp(cell, shellbd_table_cell(ref, row - 1, (size_t) step)) != 0)
        failed |= fprintf(s, " %s", cell) < 0;
    }
    failed |= fputc('\n', s) == EOF;
  }
  long cols[64];
  size_t n_cols = 0;
  for (size_t c = 0; c < shellbd_table_columns(ref) && n_cols < 64; c++)
    if (listed(key, shellbd_table_column_name(ref, c)))
      cols[n_cols++] = (long) c;
  for (size_t k = 0; k < n_cols && !failed; k++)
    failed |= fprintf(s, "%s%s", k > 0 ? "," : "",
                      shellbd_table_column_name(ref, (size_t) cols[k])) < 0;
  failed |= fputc('\n', s) == EOF;
  for (size_t row = 0; rows && row < shellbd_table_rows(ref) && !failed;
       row++) {
    for (size_t k = 0; k < n_cols && !failed; k++)
      failed |= fprintf(s, "%s%s", k > 0 ? "," : "",
                        shellbd_table_cell(ref, row, (size_t) cols[k])) < 0;
    failed |= fputc('\n', s) == EOF;
  }
  return commit(out, failed, path, err);
}

/* inputs/<base>-start.net: shellbd's F = 0 equilibrium, the steady state
 * of the gradient flow from the network's positions (the start of the
 * path of `shellbd reference tzero`). */
static int write_start(const char *path, const shellbd_network *net,
                       const shellbd_table *ref, shellbd_error *err)
{
  shellbd_zerot_params zp;
  shellbd_zerot_params_default(&zp);
  const char *tol = shellbd_meta_get(shellbd_table_meta(ref), "force_tol");
  if (tol != NULL && shellbd_parse_double(tol, &zp.force_tol) != SHELLBD_OK)
    return shellbd_error_set(err, SHELLBD_EFORMAT, "%s: force_tol: expected "
                             "a number, got '%s'", shellbd_table_name(ref), tol);
  shellbd_network *copy = shellbd_network_clone(net);
  if (copy == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  shellbd_zerot *z = shellbd_zerot_alloc(copy, &zp, err);
  int status = z == NULL ? (err->status ? err->status : SHELLBD_ENOMEM)
                         : SHELLBD_OK;
  shellbd_zerot_stats stats;
  if (status == SHELLBD_OK)
    status = shellbd_zerot_steady_state(z, copy, copy->r, 0.0, &stats, err);
  if (status == SHELLBD_OK)
    status = shellbd_meta_set(copy->meta, "validate.start",
                              "steady state of the gradient flow at F = 0 "
                              "from the network's positions (shellbd's T = 0 "
                              "solver)");
  if (status == SHELLBD_OK)
    status = shellbd_meta_set_double(copy->meta, "validate.residual",
                                     stats.residual);
  if (status == SHELLBD_OK)
    status = shellbd_network_save(path, copy, err);
  shellbd_zerot_free(z);
  shellbd_network_free(copy);
  return status;
}

static int write_readme(const char *path, const shellbd_validate_manifest *m,
                        shellbd_error *err)
{
  shellbd_output *out = shellbd_output_open(path, err);
  if (out == NULL)
    return err->status;
  FILE *s = shellbd_output_stream(out);
  int failed = fputs(
      "# What to write back for `shellbd validate`\n\n"
      "Written by `shellbd validate --init` from the manifest of the "
      "validation ladder\n(verify/reference/manifest.ini; docs/validating.md "
      "walks through it).  Compute\nwhat each check below asks with your "
      "implementation, from the files in\n`inputs/`, and write it into this "
      "directory under the name given, as a CSV\ntable: optional `# key = "
      "value` lines, one line of column names, then rows\n(docs/formats.md).  "
      "Write every number with 17 significant digits (`%.17g`).\nUnits: "
      "lengths in bead diameters a, forces in f0, energies in f0 a.  Then\n\n"
      "    shellbd validate DIR          # exit 0 agree, 1 disagree, 2 "
      "unreadable\n\n"
      "A check whose file is absent is reported as not run, never as "
      "passed.\n\n"
      "Inputs: `inputs/NET.net` are networks (docs/formats.md, \"Network "
      "format\":\npositions, species with diameter and k_exc, the mixing "
      "rule, bonds with rest\nlength, stiffness and kind, the two pole "
      "beads); the energy is\n\n"
      "    U = sum_bonds k_b (d - l_b)^2 / 2                 (pull bonds: d > "
      "l_b only)\n"
      "      + sum_{all pairs i<j, d < c_ij} k_ij (d - c_ij)^2 / 2   (Eq. 1; "
      "bonded pairs included)\n"
      "      - F (x_pole_max - x_pole_min)\n\n", s) < 0;
  for (int level = 1; level <= SHELLBD_VALIDATE_LEVELS && !failed; level++) {
    static const char *const titles[] = {
      "", "Level 1: energy, forces and H v at given states",
      "Level 2: T = 0 equilibria along a path",
      "Level 3: the same noise, the same trajectory",
      "Level 4: Brownian-dynamics ensemble statistics" };
    failed |= fprintf(s, "## %s\n\n", titles[level]) < 0;
    for (size_t k = 0; k < m->n_checks && !failed; k++) {
      const shellbd_validate_check *c = &m->check[k];
      if (c->level != level)
        continue;
      char base[256] = "";
      if (c->network != NULL)
        network_base(c->network, base, sizeof base);
      failed |= fprintf(s, "- **`%s`** (%s): columns `%s,%s`", c->candidate,
                        c->quantity, c->key, c->columns) < 0;
      if (c->pending != NULL)
        failed |= fprintf(s, ".  Not yet: %s.\n", c->pending) < 0;
      else {
        if (c->input != NULL && strcmp(c->input, "states") == 0)
          failed |= fprintf(s, "; at each state of `inputs/%s-states.csv` "
                            "(positions x,y,z and tension of each state; "
                            "vx,vy,vz: the v of H v) of `inputs/%s.net`",
                            base, base) < 0;
        else if (c->input != NULL && strcmp(c->input, "path") == 0)
          failed |= fprintf(s, "; from `inputs/%s-start.net` (shellbd's F = "
                            "0 equilibrium), minimise U at each tension of "
                            "`inputs/%s-points.csv` in turn, each from the "
                            "previous equilibrium, in steps of at most 0.1 f0, "
                            "to max_i |f_i| <= 1e-9 f0", base, c->name) < 0;
        else if (c->input != NULL && strcmp(c->input, "protocol") == 0)
          failed |= fprintf(s, "; run the protocol whose parameters are the "
                            "`#` lines of `inputs/%s-points.csv` at each of "
                            "its rows, with your own random numbers, and "
                            "write each mean X with its standard error "
                            "`X_se` over independent samples and their "
                            "number in the column `%s`", c->name,
                            c->count != NULL ? c->count : "n") < 0;
        else if (c->input != NULL && strcmp(c->input, "trajectory") == 0)
          failed |= fprintf(s, "; with the documented noise (docs/model.md, "
                            "\"Counter-based noise\") and, for a trajectory, "
                            "Euler-Maruyama steps r <- r + (dt / drag) f(r) + "
                            "sqrt(2 kT dt / drag) xi from the positions of "
                            "`inputs/%s.net`: the parameters (rng, seed, "
                            "stage, kT, drag, dt, tension, steps) are the `#` "
                            "lines of `inputs/%s-points.csv`, the steps to "
                            "write (every bead at each) its `# validate.steps` "
                            "line", base, c->name) < 0;
        else if (c->input != NULL)
          failed |= fprintf(s, "; inputs: `inputs/%s-points.csv`", c->name) < 0;
        if (c->alpha > 0.0)
          failed |= fprintf(s, ".  Tolerance: z-score with both SEs (Welch), "
                            "Bonferroni over the level at family-wise "
                            "alpha = %g.\n", c->alpha) < 0;
        else if (c->rtol == 0.0 && c->atol == 0.0)
          failed |= fputs(".  Tolerance: equal, bit for bit.\n", s) < 0;
        else
          failed |= fprintf(s, ".  Tolerance: |c - r| <= %g + %g |r|.\n",
                            c->atol, c->rtol) < 0;
      }
    }
    failed |= fputc('\n', s) == EOF;
  }
  return commit(out, failed, path, err);
}

int shellbd_validate_init(const shellbd_validate_manifest *m, const char *dir,
                          shellbd_error *err)
{
  char inputs[4096], path[4096];
  int status = make_dir(dir, err);
  if (status == SHELLBD_OK)
    status = join_path(inputs, sizeof inputs, dir, "inputs", err);
  if (status == SHELLBD_OK)
    status = make_dir(inputs, err);
  for (size_t k = 0; k < m->n_checks && status == SHELLBD_OK; k++) {
    const shellbd_validate_check *c = &m->check[k];
    if (c->pending != NULL || c->input == NULL)
      continue;
    char ref_path[4096], net_path[4096], base[256] = "";
    shellbd_table *ref = NULL;
    shellbd_network *net = NULL;
    status = join_path(ref_path, sizeof ref_path, m->dir, c->reference, err);
    if (status == SHELLBD_OK)
      status = shellbd_table_read(ref_path, SHELLBD_TABLE_HEADER_REQUIRED,
                                  &ref, err);
    if (status == SHELLBD_OK && c->network != NULL) {
      network_base(c->network, base, sizeof base);
      status = join_path(net_path, sizeof net_path, m->dir, c->network, err);
      if (status == SHELLBD_OK)
        status = shellbd_network_read(net_path, &net, err);
      if (status == SHELLBD_OK)
        status = input_path(path, sizeof path, inputs, base, ".net", err);
      if (status == SHELLBD_OK)
        status = write_network(path, net, err);
    }
    int needs_network = strcmp(c->input, "states") == 0
                        || strcmp(c->input, "path") == 0;
    if (status == SHELLBD_OK && needs_network && net == NULL)
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: [%s]: "
                                 "network: missing (input = %s needs it)",
                                 m->path, c->line, c->name, c->input);
    if (status == SHELLBD_OK && strcmp(c->input, "states") == 0) {
      status = input_path(path, sizeof path, inputs, base, "-states.csv",
                          err);
      if (status == SHELLBD_OK)
        status = write_states(path, net, ref, base, err);
    } else if (status == SHELLBD_OK && strcmp(c->input, "path") == 0) {
      status = input_path(path, sizeof path, inputs, base, "-start.net",
                          err);
      if (status == SHELLBD_OK)
        status = write_start(path, net, ref, err);
      if (status == SHELLBD_OK)
        status = input_path(path, sizeof path, inputs, c->name,
                            "-points.csv", err);
      if (status == SHELLBD_OK)
        status = write_points(path, ref, c->key, 1, c, base, err);
    } else if (status == SHELLBD_OK && (strcmp(c->input, "protocol") == 0
                                        || strcmp(c->input, "trajectory")
                                           == 0)) {
      status = input_path(path, sizeof path, inputs, c->name, "-points.csv",
                          err);
      if (status == SHELLBD_OK)
        status = write_points(path, ref, c->key,
                              strcmp(c->input, "protocol") == 0, c, base,
                              err);
    } else if (status == SHELLBD_OK)
      status = shellbd_error_set(err, SHELLBD_EFORMAT, "%s:%zu: [%s]: input: "
                                 "expected states, path, protocol or "
                                 "trajectory, got '%s'", m->path, c->line,
                                 c->name, c->input);
    shellbd_network_free(net);
    shellbd_table_free(ref);
  }
  if (status == SHELLBD_OK)
    status = join_path(path, sizeof path, dir, "README.md", err);
  if (status == SHELLBD_OK)
    status = write_readme(path, m, err);
  return status;
}
