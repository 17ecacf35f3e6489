/* shellbd/validate.h: the validation ladder of another implementation
 * (docs/validating.md).
 *
 * A manifest (verify/reference/manifest.ini) lists checks, each a pair of
 * tables compared by compare.h: a stored reference file and the file a
 * candidate implementation writes.  The format is line based:
 *
 *   # comment
 *   [name]                    a check; its fields follow, one a line
 *   key = value
 *
 * Fields of a check (every path relative to the manifest's directory):
 *   level      1 energy, forces, H v; 2 T = 0 equilibria; 3 same-noise
 *              trajectory; 4 BD ensemble statistics
 *   quantity   what it checks, in words ("forces", "energy", ...)
 *   reference  the stored reference table
 *   candidate  the file name the candidate writes in its directory
 *   key        the key columns matching rows (comma list)
 *   columns    the quantities compared (comma list); every other column
 *              of the reference is ignored
 *   rtol, atol deterministic: |c - r| <= atol + rtol |r|
 *   text       columns (of columns) compared as text, digit for digit:
 *              integers beyond 2^53, which a double would round
 *   alpha      stochastic: the family-wise error rate of the level; the
 *              z threshold is Bonferroni's, z = Q^{-1}(alpha / 2m) over
 *              the m cells of the level compared (Holm's step-down gives
 *              the same verdict for the family: its first step is this)
 *   count      stochastic: the column of sample counts (compare.h, count)
 *   network    the input network of the candidate (for --init)
 *   input      what --init writes: "states" (level 1: the states'
 *              positions, tensions and the vector of H v), "path" (level
 *              2: shellbd's F = 0 equilibrium and the tensions), "protocol"
 *              (level 4: the protocol's parameters and points),
 *              "trajectory" (level 3: the reference's parameters, the
 *              steps to write, the candidate file and the network; a
 *              trajectory or a table of the noise)
 *   pending    the reference is not stored yet: why; the check is reported
 *              not run
 *   why        the derivation of the tolerance (required)
 *
 * A check whose candidate file is absent is not run; a level is passed only
 * by the checks that ran. */
#ifndef SHELLBD_VALIDATE_H
#define SHELLBD_VALIDATE_H

#include <stdio.h>
#include <stddef.h>
#include "shellbd/compare.h"
#include "shellbd/network.h"
#include "shellbd/status.h"

#define SHELLBD_VALIDATE_LEVELS 4

typedef struct {
  char name[64];
  int level;
  size_t line;          /* the manifest line of "[name]" */
  /* Owned strings; NULL when absent. */
  char *quantity, *reference, *candidate, *key, *columns, *text, *count,
       *network, *input, *pending, *why;
  double rtol, atol;    /* < 0: not given */
  double alpha;         /* > 0: stochastic */
} shellbd_validate_check;

typedef struct {
  char *path;           /* the manifest file */
  char *dir;            /* its directory */
  size_t n_checks;
  shellbd_validate_check *check;
} shellbd_validate_manifest;

/* Reads and checks a manifest: SHELLBD_EIO when unreadable,
 * SHELLBD_EFORMAT with "file:line: field: problem" when malformed (an
 * unknown field, a bad number, a missing required field). */
int shellbd_validate_manifest_read(const char *path,
                                   shellbd_validate_manifest **out,
                                   shellbd_error *err);
void shellbd_validate_manifest_free(shellbd_validate_manifest *m);

enum {
  SHELLBD_VALIDATE_AGREE = 0,
  SHELLBD_VALIDATE_DISAGREE = 1,
  SHELLBD_VALIDATE_NOT_RUN = 2
};

typedef struct {
  int verdict;                    /* SHELLBD_VALIDATE_* */
  char reason[256];               /* not run: why */
  shellbd_compare_result *result; /* when run */
  size_t worst;                   /* index of the worst quantity */
  double z;                       /* stochastic: the threshold used */
  size_t family;                  /* stochastic: cells m of the family */
} shellbd_validate_outcome;

/* Runs every check of m on the candidate files of dir; outcome[k] for
 * check k (caller-allocated, m->n_checks entries; free each with
 * shellbd_validate_outcome_clear).  A missing candidate file is "not run";
 * an unreadable or malformed one is SHELLBD_EIO / SHELLBD_EFORMAT (with
 * file, line and field), as is a missing or malformed reference. */
int shellbd_validate_run(const shellbd_validate_manifest *m, const char *dir,
                         shellbd_validate_outcome *outcome, shellbd_error *err);
void shellbd_validate_outcome_clear(shellbd_validate_outcome *o);

/* The table (level, check, quantity, worst cell, tolerance, verdict) and
 * a summary; markdown != 0 writes it as Markdown. */
int shellbd_validate_write(FILE *stream, const shellbd_validate_manifest *m,
                           const shellbd_validate_outcome *outcome,
                           const char *dir, int markdown);

/* Writes into dir (created if needed) the inputs of every check (dir/inputs)
 * and dir/README.md: what to compute and write back.  Nothing is
 * half-written: each file is written atomically. */
int shellbd_validate_init(const shellbd_validate_manifest *m, const char *dir,
                          shellbd_error *err);

/* ---- the states of the forces reference (cmd_reference.c) ---------------
 * SPEC = DEFORMATION@F: "built" (r0), "stretch:S" (x -> c + (1+S)(x - c),
 * y, z -> c + (y - c)/sqrt(1+S); c the centroid of all beads) or "wave:A"
 * (x += A sin(3.1 y + 1.7 z), y += A sin(2.3 z + 1.3 x), z += A sin(2.9 x
 * + 1.1 y), all of r0), at tension F. */
enum { SHELLBD_STATE_BUILT = 0, SHELLBD_STATE_STRETCH = 1,
       SHELLBD_STATE_WAVE = 2 };

typedef struct {
  int deformation;    /* SHELLBD_STATE_* */
  double amplitude;   /* S or A; 0 for built */
  double tension;
} shellbd_state;

/* SHELLBD_EINVAL with a message (without the spec's origin) when malformed. */
int shellbd_state_parse(const char *text, shellbd_state *s,
                        shellbd_error *err);
const char *shellbd_state_name(int deformation);
/* The positions of state s of net (3N, the layout of network.h). */
void shellbd_state_positions(const shellbd_network *net, const shellbd_state *s,
                             double *r);
/* The vector of the Hessian-vector product: v_i = (sin(1.1 i + 0.3),
 * sin(0.7 i + 1.2), sin(0.37 i + 2.1)), i the 0-based bead index. */
void shellbd_state_vector(size_t n, double *v);

#endif
