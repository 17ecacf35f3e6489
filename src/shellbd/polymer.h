/* shellbd/polymer.h: the nucleus model, a cross-linked polymer tethered
 * inside the shell (Methods, "For simulations modeling a cell nucleus...";
 * Fig. 4; the authors' production script, see docs/nucleus.md).
 *
 * Construction, in this order (every draw from one generator seeded with
 * shell.seed, in the order listed):
 *  1. place: the N shell beads on a sphere of radius 2R exactly as
 *     shellbd_build_shell does (the same draws: the empty shell of the same
 *     seed starts from the same placement);
 *  2. walk: N_p polymer beads as a random walk from the origin with steps of
 *     length walk_step in uniform random directions, each step redrawn until
 *     it lands within R - confine_margin of the origin; then the walk's
 *     centroid is moved to the origin;
 *  3. chain bonds (i, i+1); cross-link pairs (rule below) with
 *     |i - j| >= crosslink_min_separation, each bead in at most one pair;
 *  4. polymer relaxation, tau_polymer: zero-temperature Euler steps (drag 1)
 *     of the polymer alone (the shell, still at 2R, cannot touch it), each
 *     polymer bead farther than R - confine_margin from the origin projected
 *     radially back onto that sphere after every step; the cross-links are
 *     switched on gradually, k(s) = k_c s / S at step s = 1..S;
 *  5. shell relaxation, shell.tau_build: every bead moves (zero temperature,
 *     drag 1) under all forces; the shell beads alone are projected onto a
 *     sphere about the origin whose radius shrinks linearly 2R -> R over the
 *     first half and stays R (as shellbd_build_relax); the polymer is held
 *     inside by the shell's repulsion only;
 *  6. shell bonding and connection: shellbd_build_bond and
 *     shellbd_build_connect on the shell beads alone;
 *  7. tethers: N_s times, a polymer bead drawn uniformly among those not yet
 *     tethered and within R - tether_margin of the origin (full 3-D
 *     distance), linked to its nearest (3-D) shell bead not yet tethered;
 *     then, when tau_tether > 0, zero-temperature Euler steps (drag 1) of
 *     every bead for tau_tether with the tether stiffness ramped
 *     k(s) = k_s s / S (tethers made stretched would otherwise start the
 *     run with steps beyond bd.h's blow-up limit);
 *  8. poles: the extremal shell beads along x.
 * With tau_tether = 0 no motion follows step 6, so shell bonds rest at
 * their bonding-time separation, as for the empty shell, and a nucleus with
 * N_p = 0 is shellbd_build_shell's network bit for bit.
 *
 * Bead layout: shell beads 0..N-1 (species 0, as in the empty shell),
 * polymer beads N..N+N_p-1 in chain order (species SHELLBD_SPECIES_POLYMER).
 * Bond order: shell and connect bonds (as shellbd_build_shell makes them),
 * then chain, cross-link and tether bonds, each in creation order.
 *
 * Units: a, f0, tau (network.h). */
#ifndef SHELLBD_POLYMER_H
#define SHELLBD_POLYMER_H

#include <gsl/gsl_rng.h>
#include "shellbd/build.h"
#include "shellbd/meta.h"
#include "shellbd/network.h"
#include "shellbd/status.h"

#define SHELLBD_SPECIES_POLYMER 1

/* How a link's rest length is set when it is created. */
enum {
  SHELLBD_REST_FIXED = 0,      /* rest_length */
  SHELLBD_REST_SEPARATION = 1  /* the separation of the two beads then */
};

/* How cross-link partners are chosen (docs/nucleus.md).
 *  RANDOM   (the authors' code) repeatedly: bead i uniform among the free
 *           beads (free: in no cross-link) that have at least one eligible
 *           partner; partner j uniform among the free beads with
 *           |i - j| >= crosslink_min_separation.
 *  NEAREST  repeatedly: bead i uniform among the free beads still
 *           candidates; partner j the nearest free bead (in the walk's
 *           positions, lowest index on ties) with |i - j| >=
 *           crosslink_min_separation within capture_radius; if none, i stops
 *           being a candidate (it may still be chosen as a partner). */
enum { SHELLBD_CROSSLINK_RANDOM = 0, SHELLBD_CROSSLINK_NEAREST = 1 };

/* One class of polymer links (chain bonds, cross-links or tethers). */
typedef struct {
  int kind;            /* SHELLBD_BOND_HARMONIC (two-sided) or _PULL */
  double stiffness;    /* f0/a */
  int rest_rule;       /* SHELLBD_REST_* */
  double rest_length;  /* a, used when rest_rule is SHELLBD_REST_FIXED */
} shellbd_link_params;

/* Values: paper / authors-code (docs/nucleus.md has the table). */
typedef struct {
  shellbd_build_params shell;  /* N = 1000, R = 7.1 / sqrt(50), z = 4,
                                  z_max = 8, k_bond = k_exc = 100, mixing of
                                  the preset */
  size_t beads;                /* N_p (552) */
  double diameter;             /* polymer bead diameter, a (0.8) */
  double k_exc;                /* k_exc,p, f0/a (200 = k_p) */
  double walk_step;            /* a (0.8 / 2*0.4/sqrt(3)) */
  double confine_margin;       /* walk and step 4 kept within R - this (0.5) */
  double tau_polymer;          /* step 4 and the cross-link ramp, tau (50) */
  shellbd_link_params chain;   /* k_p = 200; rest 0.8 / 1; harmonic / pull */
  size_t crosslinks;           /* pairs N_c (55 / 41) */
  size_t crosslink_min_separation;  /* |i - j| >= this (4 / 5) */
  int crosslink_rule;          /* SHELLBD_CROSSLINK_* (RANDOM) */
  double capture_radius;       /* NEAREST only, a (1.5) */
  shellbd_link_params crosslink;  /* k_c = 200; rest 0.8; harmonic / pull */
  size_t tethers;              /* N_s (40) */
  double tether_margin;        /* eligible within R - this, a (2) */
  shellbd_link_params tether;  /* k_s = 200; rest separation / 0.9;
                                  harmonic / pull */
  double tau_tether;           /* step 7's relaxation, tau (0 / 10) */
} shellbd_polymer_params;

/* The defaults of preset (SHELLBD_PRESET_*); an unknown preset gives the
 * paper's. */
void shellbd_nucleus_params_default(shellbd_polymer_params *p, int preset);
/* SHELLBD_EINVAL with a message naming the parameter: the shell's
 * parameters (shellbd_build_params_check), non-positive diameter, k_exc,
 * step, tau, stiffness; walk_step >= R - confine_margin (the walk could not
 * be confined); 2 N_c > N_p; N_s > N_p or > N; a negative margin or rest
 * length; unknown kind, rest rule or cross-link rule. */
int shellbd_nucleus_params_check(const shellbd_polymer_params *p,
                                 shellbd_error *err);

/* Every nucleus parameter (not the shell's) as the "nucleus.*" keys of
 * docs/nucleus.md (doubles with %.17g: the round trip is exact), into m.
 * SHELLBD_ENOMEM. */
int shellbd_nucleus_params_record(shellbd_meta *m,
                                  const shellbd_polymer_params *p);
/* The inverse: reads those keys of m into p (p->shell untouched).
 * SHELLBD_EFORMAT naming `name` (the file) and the first missing or
 * malformed key.  The values are not range-checked: that is
 * shellbd_nucleus_params_check's work. */
int shellbd_nucleus_params_read(const shellbd_meta *m,
                                shellbd_polymer_params *p, const char *name,
                                shellbd_error *err);

/* Steps 1-8: a new network in *out (the caller frees it); every parameter
 * is recorded in out->meta.  SHELLBD_EINVAL also when fewer than N_s polymer
 * beads are eligible for tethers or the cross-links cannot all be placed. */
int shellbd_build_nucleus(const shellbd_polymer_params *p,
                          shellbd_network **out, shellbd_error *err);

/* ---- the steps, for teaching and tests ---------------------------------- */

/* Step 2: beads positions (layout of network.h with stride `beads`) from rng.
 * SHELLBD_EINVAL when step >= radius (the walk cannot be confined). */
int shellbd_polymer_walk(size_t beads, double step, double radius,
                         gsl_rng *rng, double *r, shellbd_error *err);

/* Step 3, cross-links: pairs (first[k], second[k]), k < count, first < second
 * (indices 0..beads-1), in creation order.  r (stride beads) is used by
 * NEAREST only (may be NULL for RANDOM).  SHELLBD_EINVAL when fewer than
 * count pairs can be placed. */
int shellbd_polymer_crosslinks(size_t beads, size_t count,
                               size_t min_separation, int rule,
                               double capture_radius, const double *r,
                               gsl_rng *rng, size_t *first, size_t *second,
                               shellbd_error *err);

/* Step 7's linking (not its relaxation) on a network whose shell
 * (species 0) and polymer (SHELLBD_SPECIES_POLYMER) are in place: adds
 * count TETHER bonds (polymer bead, shell bead) with link's kind, stiffness
 * and rest rule.  Eligible polymer beads lie within radius - margin of the
 * origin.  SHELLBD_EINVAL when fewer than count are eligible or the shell
 * beads run out (bonds made so far stay). */
int shellbd_polymer_tether(shellbd_network *net, size_t count,
                           double radius, double margin,
                           const shellbd_link_params *link, gsl_rng *rng,
                           shellbd_error *err);

/* ---- description -------------------------------------------------------- */

typedef struct {
  size_t polymer_beads;        /* beads of SHELLBD_SPECIES_POLYMER */
  size_t chain_bonds, crosslinks, tethers;  /* bonds by origin */
  double radius_of_gyration;   /* of the polymer beads, a (0 without) */
  double max_radius;           /* largest distance of a polymer bead from the
                                  shell's centroid, a */
  double shell_radius;         /* mean distance of the shell beads from
                                  their centroid, a */
} shellbd_polymer_summary;

/* The summary of net at positions r (3N).  Never fails. */
void shellbd_polymer_summarize(const shellbd_network *net, const double *r,
                               shellbd_polymer_summary *s);

/* "random" or "nearest" -> SHELLBD_CROSSLINK_*, -1 when unknown; and back. */
int shellbd_polymer_crosslink_rule_from_name(const char *name);
const char *shellbd_polymer_crosslink_rule_name(int rule);

#endif
