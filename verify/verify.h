/* verify/verify.h: the report of one verification program (verify/README.md).
 *
 * Every check states its claim, its method, the expected value and where
 * that value comes from, the tolerance and how it was derived, and the
 * measured value with its standard error; the verdict follows from them:
 *
 *   correctness (analytic, cross-method, invariance): PASS or FAIL; a FAIL
 *     makes the program exit 1, so `make check` fails;
 *   replication (a quantitative claim of the paper): REPRODUCED, NOT
 *     REPRODUCED or INCONCLUSIVE, never a failure; reported by
 *     verify_replicate (below), never by verify_report.
 *
 * The comparison of a correctness check is one of
 *   VERIFY_WITHIN  |measured - expected| <= tolerance
 *   VERIFY_ABOVE   measured - expected  >  tolerance  (e.g. stiffer by 3 SE)
 *   VERIFY_BELOW   expected - measured  >  tolerance
 *
 * Each program prints a block per check on stdout, ends with the line
 * "N passed, M failed" (M counts FAILs only), and, when the environment
 * names a directory in SHELLBD_VERIFY_DIR, writes DIR/<program>.tsv (one
 * row per check, tab-separated, columns in verify/README.md) through a
 * temporary file renamed into place.  verify/report.sh turns those files
 * into docs/verification.md.
 *
 * The tier comes from SHELLBD_VERIFY_TIER: "fast" (the default: small
 * systems, run by `make check`) or "full" (paper scale, `make verify`). */
#ifndef SHELLBD_VERIFY_H
#define SHELLBD_VERIFY_H

#include <stddef.h>

#include "shellbd/network.h"
#include "shellbd/status.h"

typedef enum { VERIFY_CORRECTNESS, VERIFY_REPLICATION } verify_kind;
typedef enum { VERIFY_WITHIN, VERIFY_ABOVE, VERIFY_BELOW } verify_compare;
typedef enum { VERIFY_TIER_FAST, VERIFY_TIER_FULL } verify_tier;

typedef struct {
  const char *id;          /* short and unique: "em-variance" */
  const char *item;        /* the check number: "2" */
  verify_kind kind;
  verify_compare compare;
  const char *claim;       /* one sentence */
  const char *method;      /* what was run */
  const char *source;      /* of the expected value: formula, Eq., Fig. */
  const char *derivation;  /* of the tolerance */
  const char *unit;        /* "" when dimensionless */
  double expected, tolerance, measured, se;   /* se: NAN when exact */
} verify_check;

typedef struct verify_run verify_run;

/* Starts the report of program `name`; NULL when out of memory. */
verify_run *verify_begin(const char *name);

/* The tier of this run (SHELLBD_VERIFY_TIER). */
verify_tier verify_tier_get(void);
const char *verify_tier_name(verify_tier tier);

/* Prints one check and records it; returns 1 when it passes (or is a
 * replication check), 0 for a FAIL.  The strings are copied. */
int verify_report(verify_run *run, const verify_check *check);

/* A claim of the paper, decided as an equivalence test: the margin
 * [region_low, region_high] is fixed in the program before any data (reason:
 * one line on why), holds the paper's value, and is compared with our 95 %
 * CI [ci_low, ci_high] (both = measured for an exact value, NAN for none):
 *   REPRODUCED      the CI lies inside the margin,
 *   NOT REPRODUCED  the CI lies wholly outside it,
 *   INCONCLUSIVE    the CI straddles an end of the margin, or there is none.
 * Bounds may be -INFINITY / INFINITY (a one-sided claim).  The same rule as
 * verify/lib.sh's verify_replicate. */
typedef struct {
  const char *id, *item, *claim, *method;
  const char *source;      /* of the paper's value */
  const char *reason;      /* of the margin */
  const char *ci_method;   /* how the CI was made ("bootstrap over shells") */
  const char *unit;
  double paper;            /* NAN for a qualitative claim */
  double region_low, region_high;
  double measured, se;     /* se: NAN when exact */
  double ci_low, ci_high;
} verify_claim;

typedef enum { VERIFY_REPRODUCED, VERIFY_NOT_REPRODUCED, VERIFY_INCONCLUSIVE,
               VERIFY_BAD_CLAIM } verify_verdict;

/* The verdict of the rule above; VERIFY_BAD_CLAIM for a margin that is
 * empty or does not hold the paper's value, or an inverted CI. */
verify_verdict verify_claim_verdict(const verify_claim *claim);

/* Prints and records the claim; returns its verdict (a bad claim counts as a
 * FAIL of the program). */
verify_verdict verify_replicate(verify_run *run, const verify_claim *claim);

/* A number the report shows without a verdict (kind info), e.g. a
 * diagnostic or a comparison with a hypothesis rather than with the paper;
 * `why` says why it decides nothing.  The row of verify/lib.sh's
 * verify_note.  reference, se: NAN for none. */
typedef struct {
  const char *id, *item, *claim, *method;
  const char *source;      /* of the reference value */
  const char *why;         /* why no verdict */
  const char *unit;
  double reference, measured, se;
} verify_note_row;

void verify_note(verify_run *run, const verify_note_row *note);

/* A line of context ("INFO ...") printed but not recorded. */
void verify_info(verify_run *run, const char *format, ...)
  __attribute__((format(printf, 2, 3)));

/* A check that could not be carried out (a library error): a FAIL with the
 * message as its measured value. */
void verify_error(verify_run *run, const char *id, const char *item,
                  const char *what);

/* The shell most checks use: the paper's construction (build.h defaults)
 * of `beads` beads at sigma = N / R^2 = 20, placement seed `seed`. */
int verify_build_shell(size_t beads, unsigned long seed,
                       shellbd_network **net, shellbd_error *err);

/* Prints "N passed, M failed", writes the TSV file, frees the run;
 * returns the exit status (0, or 1 after any FAIL or a write error). */
int verify_end(verify_run *run);

#endif
