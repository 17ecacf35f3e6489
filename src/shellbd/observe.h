/* shellbd/observe.h: shape observables, as the authors' code defines them.
 * Taken over the shell beads (species 0) only:
 *   extension L      = max x - min x
 *   transverse_y, _z = max - min of y, of z
 *   transverse       = (L_y + L_z) / 2
 *   pole_distance    = |r_pole_max - r_pole_min|
 *   f_n = |(1 / (pi N_s)) sum_j r_perp,j exp(i n phi_j)|,  n = 0..8 (Eq. 9),
 * with (r_perp, phi) polar coordinates in the y-z plane about the shell's
 * centre of mass; a uniform sphere of radius R has f_0 = R/4.
 *
 * The observables are declared once, in SHELLBD_OBSERVABLES below.  From
 * that table come the fields of shellbd_observables and the order of its
 * value array, the indices SHELLBD_OBS_<ID>, the names, every CSV header
 * that lists observables (run's trajectory, solve's rows, reference tzero's
 * curve, the sweep's results, curve and shells tables) and the column names
 * a protocol checkpoint carries (protocol.h).
 *
 * Adding an observable is one row and its computation:
 *   1. a row X(ID, field, "unit", outputs, "description") at the end of
 *      SHELLBD_OBSERVABLES (at the end, so that every existing column keeps
 *      its position in the files written before);
 *   2. its computation in shellbd_observe (observe.c): obs->field = ...;
 * and nothing else.  The staged protocol samples it, a checkpoint names it
 * (so a checkpoint of an older build is refused, not misread), the sweep
 * writes its time average and SE per shell and its ensemble mean and SE per
 * tension, and with SHELLBD_OBS_FRAME in `outputs` run and solve write it
 * per configuration.  tests/check_observe.c follows this recipe for the
 * radius of gyration on a table of its own. */
#ifndef SHELLBD_OBSERVE_H
#define SHELLBD_OBSERVE_H

#include <stdio.h>

#include "shellbd/network.h"

#define SHELLBD_N_MODES 9  /* f_0 .. f_8: rows F0 .. F8 below */

/* Where a row is written besides the staged protocol's outputs (its
 * series, checkpoints, the sweep's result, curve and shells tables, which
 * carry every row): */
enum {
  SHELLBD_OBS_FRAME = 1u << 0,  /* per configuration: run's trajectory CSV,
                                   solve's rows */
  SHELLBD_OBS_TZERO = 1u << 1   /* reference tzero's T = 0 curve */
};

/* X(ID, field, unit, outputs, description), in column order. */
#define SHELLBD_OBSERVABLES(X)                                                \
  X(EXTENSION, extension, "a", SHELLBD_OBS_FRAME | SHELLBD_OBS_TZERO,         \
    "L = max x - min x over the shell beads (x: the tension axis)")           \
  X(POLE_DISTANCE, pole_distance, "a", SHELLBD_OBS_FRAME | SHELLBD_OBS_TZERO, \
    "|r_pole_max - r_pole_min|")                                              \
  X(TRANSVERSE_Y, transverse_y, "a", SHELLBD_OBS_FRAME | SHELLBD_OBS_TZERO,   \
    "L_y = max y - min y over the shell beads")                               \
  X(TRANSVERSE_Z, transverse_z, "a", SHELLBD_OBS_FRAME | SHELLBD_OBS_TZERO,   \
    "L_z = max z - min z over the shell beads")                               \
  X(TRANSVERSE, transverse, "a", 0,                                           \
    "(L_y + L_z) / 2, the transverse diameter")                               \
  X(F0, f0, "a", SHELLBD_OBS_FRAME, "f_0 of Eq. 9 (a sphere of radius R: R/4)") \
  X(F1, f1, "a", SHELLBD_OBS_FRAME, "f_1 of Eq. 9")                           \
  X(F2, f2, "a", SHELLBD_OBS_FRAME, "f_2 of Eq. 9")                           \
  X(F3, f3, "a", SHELLBD_OBS_FRAME, "f_3 of Eq. 9")                           \
  X(F4, f4, "a", SHELLBD_OBS_FRAME, "f_4 of Eq. 9")                           \
  X(F5, f5, "a", SHELLBD_OBS_FRAME, "f_5 of Eq. 9")                           \
  X(F6, f6, "a", SHELLBD_OBS_FRAME, "f_6 of Eq. 9")                           \
  X(F7, f7, "a", SHELLBD_OBS_FRAME, "f_7 of Eq. 9")                           \
  X(F8, f8, "a", SHELLBD_OBS_FRAME, "f_8 of Eq. 9")

/* Expanders of the table (also for a table that extends it, as in
 * tests/check_observe.c). */
#define SHELLBD_OBS_INDEX_(ID, field, unit, outputs, description) SHELLBD_OBS_##ID,
#define SHELLBD_OBS_FIELD_(ID, field, unit, outputs, description) double field;
#define SHELLBD_OBS_ROW_(ID, field, unit, outputs, description) \
  { #field, unit, outputs, description },

/* SHELLBD_OBS_EXTENSION, ..., SHELLBD_OBS_F8: the indices of the value
 * array, in the table's order; SHELLBD_OBS_COUNT of them. */
enum { SHELLBD_OBSERVABLES(SHELLBD_OBS_INDEX_) SHELLBD_OBS_COUNT };

/* The observables of one configuration: by name (obs.extension) or by
 * index (obs.value[SHELLBD_OBS_F0 + n]), the same storage. */
typedef union {
  struct { SHELLBD_OBSERVABLES(SHELLBD_OBS_FIELD_) };
  double value[SHELLBD_OBS_COUNT];
} shellbd_observables;

_Static_assert(sizeof(shellbd_observables) == SHELLBD_OBS_COUNT * sizeof(double),
               "shellbd_observables: the fields and the value array differ");
_Static_assert(SHELLBD_OBS_F8 - SHELLBD_OBS_F0 + 1 == SHELLBD_N_MODES,
               "the rows F0 .. F8 are the SHELLBD_N_MODES modes");

/* A row of the table. */
typedef struct {
  const char *name;         /* the field: the column name */
  const char *unit;         /* in a, f0, tau (units.h) */
  unsigned outputs;         /* SHELLBD_OBS_FRAME | SHELLBD_OBS_TZERO */
  const char *description;
} shellbd_observable_desc;

/* The table: SHELLBD_OBS_COUNT rows, row o of index o. */
const shellbd_observable_desc *shellbd_observe_table(void);
/* The name of observable o; "unknown" out of range. */
const char *shellbd_observe_name(int observable);

/* The names of the rows of table (count rows) whose outputs include every
 * bit of `outputs` (0: every row), separated by `separator`, into buffer
 * (size bytes, NUL-terminated when size > 0).  Returns the length of the
 * whole list as snprintf does (a return >= size: truncated). */
size_t shellbd_observe_names(char *buffer, size_t size,
                             const shellbd_observable_desc *table, size_t count,
                             unsigned outputs, const char *separator);
/* The values value[] of those rows, with %.17g, separated by commas: the
 * cells under shellbd_observe_names(..., ","). SHELLBD_EIO on a failed
 * write. */
int shellbd_observe_write(FILE *stream, const shellbd_observable_desc *table,
                          size_t count, unsigned outputs, const double *value);

/* Every observable of the table.  Returns SHELLBD_EINVAL when the network
 * has no shell bead. */
int shellbd_observe(const shellbd_network *net, const double *r,
                    shellbd_observables *obs);

/* f_n for n = 0 .. count - 1 (Eq. 9, the same sums as shellbd_observe's
 * f0 .. f8), into f[count]: the spectrum beyond n = 8.  SHELLBD_EINVAL when
 * the network has no shell bead. */
int shellbd_observe_modes(const shellbd_network *net, const double *r,
                          size_t count, double *f);

#endif
