/* shellbd/network.h: the bead-spring network and its plain-text file format.
 *
 * Units: lengths in bead diameters a, stiffnesses in f0/a, energies in f0*a.
 *
 * Positions are a structure of arrays in one block of 3N doubles, so that the
 * same memory serves the BD integrator and a SUNDIALS N_Vector:
 *   x_i = r[i],  y_i = r[N + i],  z_i = r[2N + i].
 * Forces use the same layout.
 *
 * The network alone defines the energy (with the pole tension F given at run
 * time): per-bond rest length, stiffness and kind, per-bead species, and a
 * per-species diameter and excluded-volume stiffness combined by the network's
 * mixing rule (Eq. 1 of the paper, see docs/model.md). */
#ifndef SHELLBD_NETWORK_H
#define SHELLBD_NETWORK_H

#include <stddef.h>
#include <stdio.h>
#include "shellbd/meta.h"
#include "shellbd/status.h"

#define SHELLBD_NETWORK_FORMAT_VERSION 1
#define SHELLBD_MAX_SPECIES 4
#define SHELLBD_SPECIES_SHELL 0   /* observables are taken over species 0 */

/* The bond potential.  HARMONIC: U = k (d - l)^2 / 2 for every d (the shell's
 * bonds).  PULL: the same for d > l and 0 for d <= l (pull-only; the authors'
 * code uses it for the nucleus polymer). */
enum { SHELLBD_BOND_HARMONIC = 0, SHELLBD_BOND_PULL = 1 };

/* Why a bond exists (no effect on the energy). */
enum {
  SHELLBD_ORIGIN_SHELL = 0,     /* annulus nearest-neighbour bonding */
  SHELLBD_ORIGIN_CONNECT = 1,   /* added to make the network one component */
  SHELLBD_ORIGIN_CHAIN = 2,     /* interior polymer backbone */
  SHELLBD_ORIGIN_CROSSLINK = 3, /* polymer-polymer cross-link */
  SHELLBD_ORIGIN_TETHER = 4     /* polymer-shell link */
};

/* How the excluded-volume stiffnesses of two species combine.
 *   CODE:  k_ij = 2 k_i k_j / (k_i + k_j)   (the authors' code; k for like beads)
 *   PAPER: k_ij =   k_i k_j / (k_i + k_j)   for unlike species, k_i for like
 *          ones (the paper's text writes the inter-species rule only).
 * Contact distance of a pair: (d_i + d_j) / 2 under both rules. */
enum { SHELLBD_MIXING_CODE = 0, SHELLBD_MIXING_PAPER = 1 };

/* The names of the three enums above, as network files, exports, options
 * and messages spell them: harmonic, pull; shell, connect, chain,
 * crosslink, tether; code, paper.  _name: NULL for a value out of range;
 * _value: the value of a name, -1 for any other word. */
const char *shellbd_network_kind_name(int kind);
const char *shellbd_network_origin_name(int origin);
const char *shellbd_network_mixing_name(int mixing);
int shellbd_network_kind_value(const char *name);
int shellbd_network_origin_value(const char *name);
int shellbd_network_mixing_value(const char *name);

typedef struct {
  char name[32];    /* "shell", "polymer": letters, digits, '_' or '-' */
  double diameter;  /* a */
  double k_exc;     /* f0/a, Eq. 1 */
} shellbd_species;

typedef struct {
  size_t n_beads;
  double *r;        /* 3N positions (layout above), owned */
  int *species;     /* N species indices into species_table, owned */

  size_t n_bonds, bond_capacity;
  size_t *bond_i, *bond_j;          /* bead indices, i != j */
  double *rest_length;              /* a */
  double *stiffness;                /* f0/a */
  int *bond_kind;                   /* SHELLBD_BOND_* */
  int *bond_origin;                 /* SHELLBD_ORIGIN_* */

  size_t n_species;
  shellbd_species species_table[SHELLBD_MAX_SPECIES];
  int mixing;                       /* SHELLBD_MIXING_* */

  /* The loaded beads: +F x^ on pole_max, -F x^ on pole_min. */
  size_t pole_min, pole_max;

  shellbd_meta *meta;               /* provenance written to the file, owned */
} shellbd_network;

/* Allocates a network of n_beads beads (positions zeroed, all species 0, no
 * bonds, one species "shell" of diameter 1 and k_exc 100, CODE mixing).
 * Returns NULL when n_beads is 0 or memory runs out. */
shellbd_network *shellbd_network_alloc(size_t n_beads);
/* Frees the network and every array and the metadata it owns; NULL is a
 * no-op. */
void shellbd_network_free(shellbd_network *net);
/* A deep copy of net (positions, bonds, species, poles, metadata), owned by
 * the caller (free with shellbd_network_free); NULL when out of memory. */
shellbd_network *shellbd_network_clone(const shellbd_network *net);

/* Appends a bond; grows storage geometrically.  SHELLBD_EINVAL for i == j,
 * an index out of range, a negative or non-finite rest length or stiffness,
 * or an unknown kind/origin. */
int shellbd_network_add_bond(shellbd_network *net, size_t i, size_t j,
                             double rest_length, double stiffness, int kind,
                             int origin);

/* Number of bonds of each bead (degree[i], caller-allocated N entries),
 * counting only bonds of the given origin mask (bit 1<<origin), e.g.
 * (1<<SHELLBD_ORIGIN_SHELL) | (1<<SHELLBD_ORIGIN_CONNECT). */
void shellbd_network_degrees(const shellbd_network *net, unsigned origin_mask,
                             size_t *degree);

/* Connected components over all bonds: component[i] in [0, count), labels in
 * order of the lowest bead index; returns count.  component may be NULL.
 * Returns 0 when out of memory. */
size_t shellbd_network_components(const shellbd_network *net,
                                  size_t *component);

/* Pair parameters of Eq. 1 for species si and sj under the network's mixing. */
void shellbd_network_pair(const shellbd_network *net, int si, int sj,
                          double *k_exc, double *contact);
/* The largest contact distance over all species pairs present (a). */
double shellbd_network_max_contact(const shellbd_network *net);

/* Poles = the extremal beads of species 0 along x (lowest index on ties). */
void shellbd_network_find_poles(const shellbd_network *net, const double *r,
                                size_t *pole_min, size_t *pole_max);

/* Consistency: indices in range, finite values, species and poles valid. */
int shellbd_network_validate(const shellbd_network *net, shellbd_error *err);

/* A bond that repeats the pair of an earlier one (i j or j i) with the same
 * origin, which would double that pair's stiffness: returns 1 and the two
 * bond indices (*later the first repeat in bond order), 0 when there is
 * none, -1 when out of memory.  Two bonds of one pair with different
 * origins (a cross-link along a chain bond) are not duplicates. */
int shellbd_network_duplicate_bond(const shellbd_network *net, size_t *earlier,
                                   size_t *later);

/* File format: docs/formats.md.  Positions and every real number are written
 * with %.17g, so write followed by read reproduces the network bit for bit.
 * shellbd_network_write writes to an open stream (the caller's; SHELLBD_EIO
 * when a write fails); shellbd_network_save goes through an atomic temporary
 * file (output.h: SHELLBD_EIO, the destination untouched, on any failure).
 * shellbd_network_read names the file and line of the first problem in err
 * ("shell.net:12: bonds: ..."): SHELLBD_EIO for an unreadable file,
 * SHELLBD_EFORMAT for a malformed or inconsistent one, SHELLBD_ENOMEM; on
 * success *out is a new network owned by the caller, on failure *out is
 * left untouched. */
int shellbd_network_write(FILE *stream, const shellbd_network *net);
int shellbd_network_save(const char *path, const shellbd_network *net,
                         shellbd_error *err);
int shellbd_network_read(const char *path, shellbd_network **out,
                         shellbd_error *err);
/* The same reader over an open stream; name is used in messages. */
int shellbd_network_read_stream(FILE *stream, const char *name,
                                shellbd_network **out, shellbd_error *err);

#endif
