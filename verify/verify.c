/* verify/verify.c: the report of a verification program (verify.h). */
#include "verify.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/build.h"

typedef struct {
  char *fields[15];   /* the TSV columns after id (see verify/README.md) */
  char *id;
} verify_row;

struct verify_run {
  char *name;
  verify_tier tier;
  verify_row *rows;
  size_t n, capacity;
  int passed, failed, write_error;
};

static char *copy_text(const char *s)
{
  if (s == NULL)
    s = "";
  char *c = malloc(strlen(s) + 1);
  if (c != NULL) {
    strcpy(c, s);
    /* one row per check: the TSV has no quoting */
    for (char *p = c; *p != '\0'; p++)
      if (*p == '\t' || *p == '\n' || *p == '\r')
        *p = ' ';
  }
  return c;
}

verify_tier verify_tier_get(void)
{
  const char *t = getenv("SHELLBD_VERIFY_TIER");
  return t != NULL && strcmp(t, "full") == 0 ? VERIFY_TIER_FULL
                                               : VERIFY_TIER_FAST;
}

const char *verify_tier_name(verify_tier tier)
{
  return tier == VERIFY_TIER_FULL ? "full" : "fast";
}

verify_run *verify_begin(const char *name)
{
  verify_run *run = calloc(1, sizeof *run);
  if (run == NULL)
    return NULL;
  run->name = copy_text(name);
  if (run->name == NULL) {
    free(run);
    return NULL;
  }
  run->tier = verify_tier_get();
  printf("== %s (%s tier)\n", name, verify_tier_name(run->tier));
  return run;
}

static int passes(const verify_check *c)
{
  double d = c->measured - c->expected;
  switch (c->compare) {
  case VERIFY_ABOVE: return d > c->tolerance;
  case VERIFY_BELOW: return -d > c->tolerance;
  default: return fabs(d) <= c->tolerance;
  }
}

static const char *verdict(const verify_check *c, int ok)
{
  (void) c;
  return ok ? "PASS" : "FAIL";
}

static const char *relation(verify_compare compare)
{
  switch (compare) {
  case VERIFY_ABOVE: return "measured - expected > tolerance";
  case VERIFY_BELOW: return "expected - measured > tolerance";
  default: return "|measured - expected| <= tolerance";
  }
}

static void number(char *buffer, size_t size, double x)
{
  if (isnan(x))
    snprintf(buffer, size, "-");
  else
    snprintf(buffer, size, "%.6g", x);
}

/* Appends one row of the 15 TSV columns after id (values[0..14]). */
static void add_fields(verify_run *run, const char *id, const char **values)
{
  if (run->n == run->capacity) {
    size_t cap = run->capacity ? 2 * run->capacity : 16;
    verify_row *rows = realloc(run->rows, cap * sizeof *rows);
    if (rows == NULL) {
      run->write_error = 1;
      return;
    }
    run->rows = rows;
    run->capacity = cap;
  }
  verify_row *row = &run->rows[run->n];
  row->id = copy_text(id);
  int ok = row->id != NULL;
  for (int k = 0; k < 15; k++) {
    row->fields[k] = copy_text(values[k]);
    ok &= row->fields[k] != NULL;
  }
  if (!ok) {
    run->write_error = 1;
    free(row->id);
    for (int k = 0; k < 15; k++)
      free(row->fields[k]);
    return;
  }
  run->n++;
}

static void add_row(verify_run *run, const verify_check *c, const char *v)
{
  char e[32], t[32], m[32], s[32];
  number(e, sizeof e, c->expected);
  number(t, sizeof t, c->tolerance);
  number(m, sizeof m, c->measured);
  number(s, sizeof s, c->se);
  const char *values[15] = {
    c->item, "correctness", verify_tier_name(run->tier), v, c->claim, e, m,
    s, t, c->unit, c->source, c->derivation, c->method, "-", "-"
  };
  add_fields(run, c->id, values);
}

int verify_report(verify_run *run, const verify_check *c)
{
  if (c->kind != VERIFY_CORRECTNESS) {
    fprintf(stderr, "verify_report [%s]: a claim of the paper is reported "
            "by verify_replicate\n", c->id);
    run->failed++;
    return 0;
  }
  int ok = passes(c);
  const char *v = verdict(c, ok);
  char se[40] = "";
  if (!isnan(c->se))
    snprintf(se, sizeof se, " +- %.3g", c->se);
  printf("%s [%s] %s\n", v, c->id, c->claim);
  printf("    method:    %s\n", c->method);
  printf("    expected:  %.6g %s (%s)\n", c->expected, c->unit, c->source);
  printf("    measured:  %.6g%s %s\n", c->measured, se, c->unit);
  printf("    tolerance: %.3g (%s; %s)\n", c->tolerance, c->derivation,
         relation(c->compare));
  add_row(run, c, v);
  if (c->kind == VERIFY_CORRECTNESS && !ok) {
    run->failed++;
    return 0;
  }
  run->passed++;
  return 1;
}

verify_verdict verify_claim_verdict(const verify_claim *c)
{
  const double lo = c->region_low, hi = c->region_high;
  if (isnan(lo) || isnan(hi) || lo > hi
      || (!isnan(c->paper) && (c->paper < lo || c->paper > hi)))
    return VERIFY_BAD_CLAIM;
  if (isnan(c->ci_low) || isnan(c->ci_high))
    return VERIFY_INCONCLUSIVE;
  if (c->ci_low > c->ci_high)
    return VERIFY_BAD_CLAIM;
  if (c->ci_low >= lo && c->ci_high <= hi)
    return VERIFY_REPRODUCED;
  if (c->ci_high < lo || c->ci_low > hi)
    return VERIFY_NOT_REPRODUCED;
  return VERIFY_INCONCLUSIVE;
}

static const char *verdict_name(verify_verdict v)
{
  switch (v) {
  case VERIFY_REPRODUCED: return "REPRODUCED";
  case VERIFY_NOT_REPRODUCED: return "NOT REPRODUCED";
  case VERIFY_INCONCLUSIVE: return "INCONCLUSIVE";
  default: return "BAD CLAIM";
  }
}

/* A bound as lib.sh writes it: inf, -inf or %.6g. */
static void bound(char *buffer, size_t size, double x)
{
  if (isinf(x))
    snprintf(buffer, size, "%sinf", x < 0 ? "-" : "");
  else
    number(buffer, size, x);
}

verify_verdict verify_replicate(verify_run *run, const verify_claim *c)
{
  const verify_verdict v = verify_claim_verdict(c);
  char p[32], lo[32], hi[32], m[32], s[32], cl[32], ch[32], region[80],
    method[1024];
  number(p, sizeof p, c->paper);
  bound(lo, sizeof lo, c->region_low);
  bound(hi, sizeof hi, c->region_high);
  number(m, sizeof m, c->measured);
  number(s, sizeof s, c->se);
  number(cl, sizeof cl, c->ci_low);
  number(ch, sizeof ch, c->ci_high);
  snprintf(region, sizeof region, "[%s, %s]", lo, hi);
  snprintf(method, sizeof method, "%s; CI: %s", c->method,
           c->ci_method != NULL ? c->ci_method : "exact");
  if (v == VERIFY_BAD_CLAIM) {
    fprintf(stderr, "verify_replicate [%s]: margin %s, paper %s, CI [%s, %s]:"
            " an empty margin, the paper's value outside it, or an inverted"
            " interval\n", c->id, region, p, cl, ch);
    run->failed++;
    return v;
  }
  printf("%s [%s] %s\n", verdict_name(v), c->id, c->claim);
  printf("    method:    %s\n", method);
  printf("    paper:     %s %s (%s)\n", p, c->unit, c->source);
  printf("    margin:    %s (%s)\n", region, c->reason);
  printf("    measured:  %s%s%s %s, 95%% CI [%s, %s]\n", m,
         isnan(c->se) ? "" : " +- ", isnan(c->se) ? "" : s, c->unit, cl, ch);
  const char *values[15] = {
    c->item, "replication", verify_tier_name(run->tier), verdict_name(v),
    c->claim, p, m, s, region, c->unit, c->source, c->reason, method, cl, ch
  };
  add_fields(run, c->id, values);
  run->passed++;
  return v;
}

void verify_note(verify_run *run, const verify_note_row *n)
{
  char r[32], m[32], s[32];
  number(r, sizeof r, n->reference);
  number(m, sizeof m, n->measured);
  number(s, sizeof s, n->se);
  printf("INFO [%s] %s\n", n->id, n->claim);
  printf("    method:    %s\n", n->method);
  printf("    reference: %s %s (%s)\n", r, n->unit, n->source);
  printf("    measured:  %s +- %s %s\n", m, s, n->unit);
  printf("    why no verdict: %s\n", n->why);
  const char *values[15] = {
    n->item, "info", verify_tier_name(run->tier), "INFO", n->claim, r, m, s,
    "-", n->unit, n->source, n->why, n->method, "-", "-"
  };
  add_fields(run, n->id, values);
}

void verify_info(verify_run *run, const char *format, ...)
{
  (void) run;
  va_list ap;
  va_start(ap, format);
  fputs("INFO ", stdout);
  vprintf(format, ap);
  fputc('\n', stdout);
  va_end(ap);
}

void verify_error(verify_run *run, const char *id, const char *item,
                  const char *what)
{
  verify_check c = {
    .id = id, .item = item, .kind = VERIFY_CORRECTNESS,
    .compare = VERIFY_WITHIN, .claim = what, .method = "(not run: error)",
    .source = "", .derivation = "", .unit = "", .expected = 0.0,
    .tolerance = -1.0, .measured = NAN, .se = NAN
  };
  verify_report(run, &c);
}

/* DIR/<name>.tsv through DIR/<name>.tsv.tmp, renamed when complete. */
static int write_table(const verify_run *run, const char *dir)
{
  size_t len = strlen(dir) + strlen(run->name) + 16;
  char *path = malloc(len), *tmp = malloc(len);
  if (path == NULL || tmp == NULL) {
    free(path);
    free(tmp);
    return -1;
  }
  snprintf(path, len, "%s/%s.tsv", dir, run->name);
  snprintf(tmp, len, "%s/%s.tsv.tmp", dir, run->name);
  FILE *f = fopen(tmp, "w");
  int ok = f != NULL;
  if (!ok)
    fprintf(stderr, "%s: %s: %s\n", run->name, tmp, strerror(errno));
  for (size_t i = 0; ok && i < run->n; i++) {
    ok = fprintf(f, "%s\t%s", run->rows[i].id, run->name) > 0;
    for (int k = 0; ok && k < 15; k++)
      ok = fprintf(f, "\t%s", run->rows[i].fields[k]) > 0;
    ok = ok && fputc('\n', f) != EOF;
  }
  if (f != NULL && fclose(f) != 0)
    ok = 0;
  if (ok && rename(tmp, path) != 0) {
    fprintf(stderr, "%s: %s: %s\n", run->name, path, strerror(errno));
    ok = 0;
  }
  if (!ok && f != NULL)
    remove(tmp);
  free(path);
  free(tmp);
  return ok ? 0 : -1;
}

int verify_end(verify_run *run)
{
  const char *dir = getenv("SHELLBD_VERIFY_DIR");
  int status = run->failed > 0 || run->write_error;
  if (run->write_error)
    fprintf(stderr, "%s: out of memory recording the checks\n", run->name);
  if (dir != NULL && dir[0] != '\0' && write_table(run, dir) != 0)
    status = 1;
  printf("%d passed, %d failed\n", run->passed, run->failed);
  for (size_t i = 0; i < run->n; i++) {
    free(run->rows[i].id);
    for (int k = 0; k < 15; k++)
      free(run->rows[i].fields[k]);
  }
  free(run->rows);
  free(run->name);
  free(run);
  return status;
}

int verify_build_shell(size_t beads, unsigned long seed,
                       shellbd_network **net, shellbd_error *err)
{
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = beads;
  p.radius = sqrt((double) beads / 20.0);
  p.seed = seed;
  return shellbd_build_shell(&p, net, err);
}
