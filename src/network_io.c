/* network_io.c: the plain-text network format, version 1 (docs/formats.md).
 *
 *   # shellbd network
 *   format = shellbd-network 1
 *   beads = N
 *   bonds = M
 *   mixing = code | paper
 *   species = K
 *   species.0 = <name> <diameter> <k_exc>      (one line per species)
 *   pole_min = i
 *   pole_max = j
 *   <provenance: any other key = value lines>
 *   [positions]
 *   x y z species                               (N lines, %.17g)
 *   [bonds]
 *   i j rest_length stiffness kind origin       (M lines)
 *   [end]
 *
 * kind: harmonic | pull;  origin: shell | connect | chain | crosslink | tether.
 * Header lines starting with '#' and blank header lines are ignored. */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/network.h"
#include "shellbd/output.h"
#include "shellbd/parse.h"
#include "shellbd/resources.h"

static int reserved_key(const char *key)
{
  static const char *const reserved[] = { "format", "beads", "bonds", "mixing",
                                          "species", "pole_min", "pole_max" };
  for (size_t k = 0; k < sizeof reserved / sizeof reserved[0]; k++)
    if (strcmp(key, reserved[k]) == 0)
      return 1;
  return strncmp(key, "species.", 8) == 0;
}

int shellbd_network_write(FILE *stream, const shellbd_network *net)
{
  size_t n = net->n_beads;
  const double *x = net->r, *y = net->r + n, *z = net->r + 2 * n;
  int failed = 0;
  failed |= fprintf(stream, "# shellbd network\nformat = shellbd-network %d\n",
                    SHELLBD_NETWORK_FORMAT_VERSION) < 0;
  failed |= fprintf(stream, "beads = %zu\nbonds = %zu\nmixing = %s\nspecies = %zu\n",
                    n, net->n_bonds,
                    shellbd_network_mixing_name(net->mixing),
                    net->n_species) < 0;
  for (size_t s = 0; s < net->n_species; s++)
    failed |= fprintf(stream, "species.%zu = %s %.17g %.17g\n", s,
                      net->species_table[s].name,
                      net->species_table[s].diameter,
                      net->species_table[s].k_exc) < 0;
  failed |= fprintf(stream, "pole_min = %zu\npole_max = %zu\n", net->pole_min,
                    net->pole_max) < 0;
  for (size_t k = 0; k < shellbd_meta_count(net->meta); k++) {
    const char *key = shellbd_meta_key(net->meta, k);
    if (!reserved_key(key))
      failed |= fprintf(stream, "%s = %s\n", key,
                        shellbd_meta_value(net->meta, k)) < 0;
  }
  failed |= fputs("[positions]\n", stream) < 0;
  for (size_t i = 0; i < n && !failed; i++)
    failed |= fprintf(stream, "%.17g %.17g %.17g %d\n", x[i], y[i], z[i],
                      net->species[i]) < 0;
  failed |= fputs("[bonds]\n", stream) < 0;
  for (size_t b = 0; b < net->n_bonds && !failed; b++)
    failed |= fprintf(stream, "%zu %zu %.17g %.17g %s %s\n", net->bond_i[b],
                      net->bond_j[b], net->rest_length[b], net->stiffness[b],
                      shellbd_network_kind_name(net->bond_kind[b]),
                      shellbd_network_origin_name(net->bond_origin[b])) < 0;
  failed |= fputs("[end]\n", stream) < 0;
  return failed || ferror(stream) ? SHELLBD_EIO : SHELLBD_OK;
}

int shellbd_network_save(const char *path, const shellbd_network *net,
                         shellbd_error *err)
{
  shellbd_output *out = shellbd_output_open(path, err);
  if (out == NULL)
    return err ? err->status : SHELLBD_EIO;
  if (shellbd_network_write(shellbd_output_stream(out), net) != SHELLBD_OK) {
    int saved = errno; /* of the failed write: ENOSPC for a full disk */
    shellbd_output_abort(out);
    return shellbd_error_set(err, SHELLBD_EIO, "%s: write failed: %s", path,
                             strerror(saved));
  }
  return shellbd_output_commit(out, err);
}

/* ---- reading ---------------------------------------------------------- */

typedef struct {
  FILE *stream;
  const char *name;
  char *line;
  size_t capacity;
  size_t number;        /* 1-based number of the line in `line` */
  shellbd_error *err;
} reader;

/* Next line without its newline (shellbd_read_line: at most
 * SHELLBD_LINE_MAX bytes, no NUL): 1, 0 at end of file, or a negative
 * SHELLBD_LINE_* code, which line_fail reports. */
static int next_line(reader *rd)
{
  size_t length;
  errno = 0;
  int got = shellbd_read_line(rd->stream, &rd->line, &rd->capacity, &length);
  if (got == SHELLBD_LINE_OK)
    rd->number++;
  return got;
}

/* The error of a negative code of next_line, on the line after the last
 * one read; for a read error errno must still be the read's. */
static int line_fail(reader *rd, int code)
{
  return shellbd_line_error(rd->err, code, rd->name, rd->number + 1);
}

static int fail(reader *rd, const char *fmt, const char *a, const char *b)
{
  char detail[400];
  snprintf(detail, sizeof detail, fmt, a, b);
  return shellbd_error_set(rd->err, SHELLBD_EFORMAT, "%s:%zu: %s", rd->name,
                           rd->number, detail);
}

static int fail_eof(reader *rd, const char *what)
{
  return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                           "%s:%zu: unexpected end of file: %s", rd->name,
                           rd->number, what);
}

/* Splits line into at most max whitespace-separated words; returns count,
 * or max + 1 when there are more. */
static size_t split(char *line, char **words, size_t max)
{
  size_t count = 0;
  char *p = line;
  for (;;) {
    while (isspace((unsigned char) *p))
      p++;
    if (*p == '\0')
      return count;
    if (count == max)
      return max + 1;
    words[count++] = p;
    while (*p != '\0' && !isspace((unsigned char) *p))
      p++;
    if (*p != '\0')
      *p++ = '\0';
  }
}

static int header_size(reader *rd, const shellbd_meta *h, const char *key,
                       size_t *out)
{
  const char *value = shellbd_meta_get(h, key);
  if (value == NULL)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                             "%s:%zu: header: missing '%s'", rd->name,
                             rd->number, key);
  if (shellbd_parse_size(value, out) != SHELLBD_OK)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                             "%s:%zu: header: %s: expected a non-negative integer, got '%s'",
                             rd->name, rd->number, key, value);
  return SHELLBD_OK;
}

static int check_entry(reader *rd, const char *key, const char *value)
{
  size_t number;
  if (strcmp(key, "format") == 0) {
    char expected[64];
    snprintf(expected, sizeof expected, "shellbd-network %d",
             SHELLBD_NETWORK_FORMAT_VERSION);
    if (strcmp(value, expected) != 0)
      return fail(rd, "format: expected 'shellbd-network 1' (this reader's version), got '%s'%s",
                  value, "");
  } else if (strcmp(key, "beads") == 0 || strcmp(key, "bonds") == 0
             || strcmp(key, "species") == 0 || strcmp(key, "pole_min") == 0
             || strcmp(key, "pole_max") == 0) {
    if (shellbd_parse_size(value, &number) != SHELLBD_OK)
      return fail(rd, "%s: expected a non-negative integer, got '%s'", key,
                  value);
    if (strcmp(key, "beads") == 0 && number == 0)
      return fail(rd, "beads: must be > 0, got '%s'%s", value, "");
    if (strcmp(key, "species") == 0
        && (number < 1 || number > SHELLBD_MAX_SPECIES))
      return fail(rd, "species: must be 1..4, got '%s'%s", value, "");
  } else if (strncmp(key, "species.", 8) == 0) {
    char copy[256], *words[4];
    double diameter, k_exc;
    if (strlen(value) >= sizeof copy)
      return fail(rd, "%s: value too long%s", key, "");
    strcpy(copy, value);
    if (split(copy, words, 3) != 3 || strlen(words[0]) >= 32
        || shellbd_parse_double(words[1], &diameter) != SHELLBD_OK
        || shellbd_parse_double(words[2], &k_exc) != SHELLBD_OK
        || !(diameter > 0) || !(k_exc >= 0))
      return fail(rd, "%s: expected '<name> <diameter > 0> <k_exc >= 0>', got '%s'",
                  key, value);
  } else if (strcmp(key, "mixing") == 0) {
    if (shellbd_network_mixing_value(value) < 0)
      return fail(rd, "mixing: expected 'code' or 'paper', got '%s'%s", value,
                  "");
  }
  return SHELLBD_OK;
}

static int read_header(reader *rd, shellbd_meta *header)
{
  /* The first line identifies the format. */
  int first = next_line(rd);
  if (first == 0)
    return fail_eof(rd, "expected '# shellbd network'");
  if (first < 0) /* not readable at all (a directory), binary, NUL-filled */
    return line_fail(rd, first);
  if (strcmp(rd->line, "# shellbd network") != 0)
    return fail(rd, "expected the first line '# shellbd network'%s%s", "", "");
  for (;;) {
    int got = next_line(rd);
    if (got == 0)
      return fail_eof(rd, "expected '[positions]'");
    if (got < 0)
      return line_fail(rd, got);
    char *p = rd->line;
    while (isspace((unsigned char) *p))
      p++;
    if (*p == '\0' || *p == '#')
      continue;
    if (strcmp(p, "[positions]") == 0)
      return SHELLBD_OK;
    size_t before = shellbd_meta_count(header);
    int status = shellbd_meta_parse_line(header, p);
    if (status == SHELLBD_ENOMEM)
      return shellbd_error_set(rd->err, SHELLBD_ENOMEM, "%s: out of memory",
                               rd->name);
    if (status != SHELLBD_OK)
      return fail(rd, "header: expected 'key = value', got '%s'%s", p, "");
    if (shellbd_meta_count(header) == 1
        && strcmp(shellbd_meta_key(header, 0), "format") != 0)
      return fail(rd, "header: the first entry must be 'format = shellbd-network %s'%s",
                  "1", "");
    /* Check each structural entry where it stands, so that its message can
     * name this line.  The entry just set is the last one, or an earlier
     * one when the key repeats (refused: a header defines each key once). */
    if (shellbd_meta_count(header) == before)
      return fail(rd, "header: key repeated: '%s'%s", p, "");
    status = check_entry(rd, shellbd_meta_key(header, before),
                         shellbd_meta_value(header, before));
    if (status != SHELLBD_OK)
      return status;
  }
}

static int parse_header(reader *rd, const shellbd_meta *header,
                        shellbd_network **out)
{
  const char *format = shellbd_meta_get(header, "format");
  char expected[64];
  snprintf(expected, sizeof expected, "shellbd-network %d",
           SHELLBD_NETWORK_FORMAT_VERSION);
  if (format == NULL || strcmp(format, expected) != 0)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                             "%s:%zu: format: expected '%s', got '%s'", rd->name, rd->number,
                             expected, format ? format : "(none)");
  size_t beads, bonds, species, pole_min, pole_max;
  int status;
  if ((status = header_size(rd, header, "beads", &beads)) != SHELLBD_OK
      || (status = header_size(rd, header, "bonds", &bonds)) != SHELLBD_OK
      || (status = header_size(rd, header, "species", &species)) != SHELLBD_OK
      || (status = header_size(rd, header, "pole_min", &pole_min)) != SHELLBD_OK
      || (status = header_size(rd, header, "pole_max", &pole_max)) != SHELLBD_OK)
    return status;
  if (beads == 0)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT, "%s:%zu: beads: must be > 0",
                             rd->name, rd->number);
  if (species < 1 || species > SHELLBD_MAX_SPECIES)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                             "%s:%zu: species: must be 1..%d, got %zu", rd->name, rd->number,
                             SHELLBD_MAX_SPECIES, species);
  if (pole_min >= beads || pole_max >= beads)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                             "%s:%zu: pole_min/pole_max: must be < beads (%zu)",
                             rd->name, rd->number, beads);
  if (pole_min == pole_max)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                             "%s:%zu: pole_min = pole_max = %zu: the tension "
                             "would pull one bead both ways (poles must be "
                             "two beads)", rd->name, rd->number, pole_min);
  const char *mixing = shellbd_meta_get(header, "mixing");
  int mixing_rule = mixing ? shellbd_network_mixing_value(mixing) : -1;
  if (mixing_rule < 0)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                             "%s:%zu: mixing: expected 'code' or 'paper', got '%s'",
                             rd->name, rd->number, mixing ? mixing : "(none)");
  /* A header can claim any count: refuse what cannot fit before allocating
   * (shellbd/resources.h), naming the claim and the estimate. */
  char claim[96], where[300];
  snprintf(claim, sizeof claim, "beads = %zu", beads);
  snprintf(where, sizeof where, "%s:%zu", rd->name, rd->number);
  status = shellbd_resources_check(
      shellbd_resources_network_bytes((double) beads, 0.0), claim, rd->err);
  if (status == SHELLBD_OK) { /* the beads fit: the bonds are to blame */
    snprintf(claim, sizeof claim, "bonds = %zu (with beads = %zu)", bonds,
             beads);
    status = shellbd_resources_check(
        shellbd_resources_network_bytes((double) beads, (double) bonds), claim,
        rd->err);
  }
  if (status != SHELLBD_OK) {
    shellbd_error_prefix(rd->err, where);
    return status;
  }
  shellbd_network *net = shellbd_network_alloc(beads);
  if (net == NULL)
    return shellbd_error_set(rd->err, SHELLBD_ENOMEM,
                             "%s:%zu: beads = %zu: out of memory", rd->name, rd->number, beads);
  net->mixing = mixing_rule;
  net->n_species = species;
  net->pole_min = pole_min;
  net->pole_max = pole_max;
  for (size_t s = 0; s < species; s++) {
    char key[32], copy[256];
    snprintf(key, sizeof key, "species.%zu", s);
    const char *value = shellbd_meta_get(header, key);
    char *words[4];
    double diameter, k_exc;
    if (value == NULL || strlen(value) >= sizeof copy) {
      shellbd_network_free(net);
      return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                               "%s:%zu: header: missing or overlong '%s'", rd->name, rd->number,
                               key);
    }
    strcpy(copy, value);
    if (split(copy, words, 3) != 3 || strlen(words[0]) >= 32
        || shellbd_parse_double(words[1], &diameter) != SHELLBD_OK
        || shellbd_parse_double(words[2], &k_exc) != SHELLBD_OK
        || !(diameter > 0) || !(k_exc >= 0)) {
      shellbd_network_free(net);
      return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                               "%s:%zu: %s: expected '<name> <diameter > 0> <k_exc >= 0>', got '%s'",
                               rd->name, rd->number, key, value);
    }
    strcpy(net->species_table[s].name, words[0]);
    net->species_table[s].diameter = diameter;
    net->species_table[s].k_exc = k_exc;
  }
  for (size_t k = 0; k < shellbd_meta_count(header); k++) {
    const char *key = shellbd_meta_key(header, k);
    if (!reserved_key(key)
        && shellbd_meta_set(net->meta, key, shellbd_meta_value(header, k))
               != SHELLBD_OK) {
      shellbd_network_free(net);
      return shellbd_error_set(rd->err, SHELLBD_ENOMEM, "%s:%zu: out of memory",
                               rd->name, rd->number);
    }
  }
  *out = net;
  return SHELLBD_OK;
}

static int read_positions(reader *rd, shellbd_network *net)
{
  size_t n = net->n_beads;
  static const char *const field[] = { "x", "y", "z", "species" };
  for (size_t i = 0; i < n; i++) {
    int got = next_line(rd);
    if (got == 0)
      return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                               "%s:%zu: positions: file ends after %zu of %zu beads",
                               rd->name, rd->number, i, n);
    if (got < 0)
      return line_fail(rd, got);
    if (strcmp(rd->line, "[bonds]") == 0 || strcmp(rd->line, "[end]") == 0)
      return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                               "%s:%zu: positions: '%s' after %zu of %zu beads "
                               "(the header says beads = %zu)", rd->name,
                               rd->number, rd->line, i, n, n);
    char *words[4];
    size_t count = split(rd->line, words, 4);
    if (count != 4) {
      char what[64];
      snprintf(what, sizeof what, "%zu", count);
      return fail(rd, "positions: expected 4 fields 'x y z species', got %s%s",
                  count > 4 ? "more than 4" : what, "");
    }
    for (int c = 0; c < 3; c++) {
      double value;
      if (shellbd_parse_double(words[c], &value) != SHELLBD_OK)
        return fail(rd, "positions: %s: expected a finite number, got '%s'",
                    field[c], words[c]);
      net->r[(size_t) c * n + i] = value;
    }
    size_t species;
    if (shellbd_parse_size(words[3], &species) != SHELLBD_OK
        || species >= net->n_species)
      return fail(rd, "positions: species: expected an index below the species count, got '%s'%s",
                  words[3], "");
    net->species[i] = (int) species;
  }
  int got = next_line(rd);
  if (got == 0)
    return fail_eof(rd, "expected '[bonds]'");
  if (got < 0)
    return line_fail(rd, got);
  if (strcmp(rd->line, "[bonds]") != 0)
    return fail(rd, "expected '[bonds]' after %s positions, got '%s'", "all",
                rd->line);
  return SHELLBD_OK;
}

static int read_bonds(reader *rd, shellbd_network *net, size_t bonds)
{
  const size_t first_line = rd->number + 1; /* bond b is on first_line + b */
  for (size_t b = 0; b < bonds; b++) {
    int got = next_line(rd);
    if (got == 0)
      return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                               "%s:%zu: bonds: file ends after %zu of %zu bonds",
                               rd->name, rd->number, b, bonds);
    if (got < 0)
      return line_fail(rd, got);
    if (strcmp(rd->line, "[end]") == 0)
      return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                               "%s:%zu: bonds: '[end]' after %zu of %zu bonds "
                               "(the header says bonds = %zu)", rd->name,
                               rd->number, b, bonds, bonds);
    char *words[6];
    if (split(rd->line, words, 6) != 6)
      return fail(rd, "bonds: expected 6 fields 'i j rest_length stiffness kind origin'%s%s",
                  "", "");
    size_t i, j;
    double rest, stiffness;
    if (shellbd_parse_size(words[0], &i) != SHELLBD_OK || i >= net->n_beads)
      return fail(rd, "bonds: i: expected a bead index below beads, got '%s'%s",
                  words[0], "");
    if (shellbd_parse_size(words[1], &j) != SHELLBD_OK || j >= net->n_beads)
      return fail(rd, "bonds: j: expected a bead index below beads, got '%s'%s",
                  words[1], "");
    if (i == j)
      return fail(rd, "bonds: a bead bonded to itself (%s)%s", words[0], "");
    if (shellbd_parse_double(words[2], &rest) != SHELLBD_OK || rest < 0)
      return fail(rd, "bonds: rest_length: expected a finite number >= 0, got '%s'%s",
                  words[2], "");
    if (shellbd_parse_double(words[3], &stiffness) != SHELLBD_OK
        || stiffness < 0)
      return fail(rd, "bonds: stiffness: expected a finite number >= 0, got '%s'%s",
                  words[3], "");
    int kind = shellbd_network_kind_value(words[4]);
    if (kind < 0)
      return fail(rd, "bonds: kind: expected 'harmonic' or 'pull', got '%s'%s",
                  words[4], "");
    int origin = shellbd_network_origin_value(words[5]);
    if (origin < 0)
      return fail(rd, "bonds: origin: expected shell, connect, chain, crosslink or tether, got '%s'%s",
                  words[5], "");
    int status = shellbd_network_add_bond(net, i, j, rest, stiffness, kind,
                                          origin);
    if (status != SHELLBD_OK)
      return shellbd_error_set(rd->err, status, "%s:%zu: bonds: %s", rd->name,
                               rd->number, shellbd_strerror(status));
  }
  /* A pair bonded twice with the same origin doubles its stiffness: almost
   * surely a repeated line (docs/formats.md). */
  size_t earlier, later;
  int duplicate = shellbd_network_duplicate_bond(net, &earlier, &later);
  if (duplicate < 0)
    return shellbd_error_set(rd->err, SHELLBD_ENOMEM, "%s: out of memory",
                             rd->name);
  if (duplicate > 0)
    return shellbd_error_set(rd->err, SHELLBD_EFORMAT,
                             "%s:%zu: bonds: %zu %zu repeats the bond of line "
                             "%zu (%zu %zu, origin %s): a pair is bonded once",
                             rd->name, first_line + later, net->bond_i[later],
                             net->bond_j[later], first_line + earlier,
                             net->bond_i[earlier], net->bond_j[earlier],
                             shellbd_network_origin_name(
                                 net->bond_origin[earlier]));
  int got = next_line(rd);
  if (got == 0)
    return fail_eof(rd, "expected '[end]'");
  if (got < 0)
    return line_fail(rd, got);
  if (strcmp(rd->line, "[end]") != 0)
    return fail(rd, "expected '[end]' after %s bonds, got '%s'", "all", rd->line);
  while ((got = next_line(rd)) == 1) {
    char *p = rd->line;
    while (isspace((unsigned char) *p))
      p++;
    if (*p != '\0')
      return fail(rd, "text after '[end]': '%s'%s", p, "");
  }
  if (got < 0)
    return line_fail(rd, got);
  return SHELLBD_OK;
}

int shellbd_network_read_stream(FILE *stream, const char *name,
                                shellbd_network **out, shellbd_error *err)
{
  reader rd = { stream, name, NULL, 0, 0, err };
  shellbd_meta *header = shellbd_meta_alloc();
  shellbd_network *net = NULL;
  size_t bonds = 0;
  if (header == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "%s: out of memory", name);
  int status = read_header(&rd, header);
  if (status == SHELLBD_OK)
    status = parse_header(&rd, header, &net);
  if (status == SHELLBD_OK)
    status = shellbd_parse_size(shellbd_meta_get(header, "bonds"), &bonds);
  if (status == SHELLBD_OK)
    status = read_positions(&rd, net);
  if (status == SHELLBD_OK)
    status = read_bonds(&rd, net, bonds);
  if (status == SHELLBD_OK && (net->species[net->pole_min] != SHELLBD_SPECIES_SHELL
                               || net->species[net->pole_max] != SHELLBD_SPECIES_SHELL))
    status = shellbd_error_set(err, SHELLBD_EFORMAT,
                               "%s:%zu: pole_min/pole_max: poles must be shell beads (species 0)",
                               name, rd.number);
  free(rd.line);
  shellbd_meta_free(header);
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    return status;
  }
  *out = net;
  return SHELLBD_OK;
}

int shellbd_network_read(const char *path, shellbd_network **out,
                         shellbd_error *err)
{
  FILE *stream = fopen(path, "r");
  if (stream == NULL)
    return shellbd_error_set(err, SHELLBD_EIO, "%s: cannot open: %s", path,
                             strerror(errno));
  int status = shellbd_network_read_stream(stream, path, out, err);
  fclose(stream);
  return status;
}
