/* shellbd/export.h: the same network in other programs' formats, and back.
 * docs/validating.md walks through their use, docs/formats.md
 * ("Exports") defines every file.
 *
 *  LAMMPS   a data file (atom_style bond), an input script and the tables
 *           it needs, which together define the energy of forces.h:
 *             bonds     bond_style harmonic, one bond type per distinct
 *                       (stiffness, rest length), K = k/2 because LAMMPS
 *                       writes E = K (r - r0)^2 ("LAMMPS puts the 1/2
 *                       inside K"); pull-only bonds as bond_style table
 *                       (linear) through bond_style hybrid;
 *             Eq. 1     pair_style table spline, one table per species
 *                       pair, E = k_ij (c_ij - r)^2 / 2 tabulated on the
 *                       grid LAMMPS itself uses (uniform in r^2 up to the
 *                       cutoff c_ij), since Debian's LAMMPS has no
 *                       harmonic/cut;
 *             all pairs special_bonds lj 1 1 1, so that bonded pairs keep
 *                       their repulsion (LAMMPS's default drops it);
 *             load      fix addforce +F x^ on pole_max and -F x^ on
 *                       pole_min with fix_modify energy yes, so that the
 *                       minimiser sees -F (x_max - x_min).
 *           The script minimises at each tension of a list in turn
 *           (quasi-static continuation) and prints energy and extension
 *           with %.17g.
 *  XYZ      extended XYZ frames (OVITO, ASE) with a species column, and a
 *           bond-list sidecar that carries everything else the energy
 *           needs (species table, mixing, poles), so that
 *           export -> import reproduces the network exactly.
 *  VTK      legacy polydata: beads as vertices, bonds as lines, with
 *           species, pole and degree per bead and rest length, length,
 *           strain and origin per bond (ParaView).
 *
 * Positions r are 3N in the layout of network.h; NULL means the network's
 * own.  Every real number is written with %.17g, so a reader gets the same
 * doubles back.  The writers take an open stream and never close it; the
 * directory writer goes through atomic outputs (output.h). */
#ifndef SHELLBD_EXPORT_H
#define SHELLBD_EXPORT_H

#include <stdio.h>
#include <stddef.h>
#include "shellbd/network.h"
#include "shellbd/status.h"

/* ---- LAMMPS --------------------------------------------------------------- */

typedef struct {
  /* Tensions the script minimises at, in this order, each from the state
   * the previous one reached (f0).  Overridable with lmp -var F ... */
  size_t n_tensions;
  double tensions[64];
  /* Pair table: points (uniform in r^2 from (inner c_ij)^2 to c_ij^2) and
   * the inner end as a fraction of the contact distance.  The cubic spline
   * of E(r^2) has error (5/384) h^4 max|E''''| with E'''' = 15 k c/(16 r^7)
   * (r^2 = s, E = k (c - s^1/2)^2 / 2); for h = (1 - 0.01)/9999 ~ 1e-4 and
   * r >= 0.5 that is ~2e-14 k c per pair, far below the 1e-10 relative the
   * cross-check asks.  A pair closer than inner c_ij stops LAMMPS with
   * "Pair distance < table inner cutoff". */
  size_t table_points;     /* 10000 */
  double table_inner;      /* 0.1 */
  /* Pull-only bonds: a linear table uniform in r over [0, bond_table_max
   * l] with bond_table_per_rest intervals per rest length l, so that l is a
   * grid point, the force (piecewise linear) is interpolated exactly and the
   * energy to within k h^2 / 8 = k l^2 / (8 per_rest^2) per bond (1e-7 k l^2
   * for 1000: enough to run the nucleus, not for a 1e-10 energy check).  A
   * bond longer than bond_table_max l stops LAMMPS. */
  size_t bond_table_per_rest; /* 1000 */
  size_t bond_table_max;      /* 3 */
  /* minimize etol ftol maxiter maxeval of the script.  ftol bounds the
   * 2-norm of the 3N force vector at the end (f0). */
  double etol, ftol;       /* 0, 1e-10 */
  long maxiter, maxeval;   /* 100000, 1000000 */
} shellbd_export_lammps_params;

void shellbd_export_lammps_params_default(shellbd_export_lammps_params *p);
/* SHELLBD_EINVAL naming the first field out of range. */
int shellbd_export_lammps_params_check(const shellbd_export_lammps_params *p,
                                       shellbd_error *err);

/* The bond types: one per distinct (kind, stiffness, rest length), numbered
 * 1.. in order of first appearance; type_of_bond[b] is bond b's type. */
typedef struct {
  size_t n_types;
  size_t *type_of_bond;  /* n_bonds entries */
  double *k, *r0;        /* per type (index type - 1): f0/a, a */
  int *kind;             /* SHELLBD_BOND_* */
  size_t n_pull_types;   /* types of kind PULL */
} shellbd_export_bond_types;

int shellbd_export_bond_types_alloc(const shellbd_network *net,
                                    shellbd_export_bond_types *types,
                                    shellbd_error *err);
void shellbd_export_bond_types_free(shellbd_export_bond_types *types);

/* The data file: header, Masses, Bond Coeffs (harmonic K = k/2 r0; with
 * pull bonds "harmonic K r0" / "table FILE KEY" for bond_style hybrid),
 * Atoms (bond style: id mol type x y z; id = index + 1, type = species +
 * 1) and Bonds (id type i+1 j+1).  bond_table names the bond table file
 * (used only when there are pull bonds). */
int shellbd_export_lammps_data(FILE *stream, const shellbd_network *net,
                               const double *r, const char *bond_table,
                               const shellbd_export_lammps_params *p,
                               shellbd_error *err);
/* The pair tables, one section REP_<si>_<sj> per species pair si <= sj. */
int shellbd_export_lammps_pair_table(FILE *stream, const shellbd_network *net,
                                     const shellbd_export_lammps_params *p,
                                     shellbd_error *err);
/* The pull-bond tables, one section PULL_<type> per pull type (nothing
 * when there are none). */
int shellbd_export_lammps_bond_table(FILE *stream, const shellbd_network *net,
                                     const shellbd_export_lammps_params *p,
                                     shellbd_error *err);
/* The input script; data, pair_table, bond_table: the file names it
 * reads; command (may be NULL): recorded in its first lines. */
int shellbd_export_lammps_script(FILE *stream, const shellbd_network *net,
                                 const shellbd_export_lammps_params *p,
                                 const char *data, const char *pair_table,
                                 const char *bond_table, const char *command,
                                 shellbd_error *err);

/* The files written into an existing directory by
 * shellbd_export_lammps. */
#define SHELLBD_EXPORT_LAMMPS_DATA "shell.data"
#define SHELLBD_EXPORT_LAMMPS_SCRIPT "in.shellbd"
#define SHELLBD_EXPORT_LAMMPS_PAIR_TABLE "repulsion.table"
#define SHELLBD_EXPORT_LAMMPS_BOND_TABLE "pull.table"

/* All of the above into directory dir (which must exist), each file
 * atomic; the bond table only when there are pull bonds.  Either every
 * file is written or none is replaced. */
int shellbd_export_lammps(const char *dir, const shellbd_network *net,
                          const double *r,
                          const shellbd_export_lammps_params *p,
                          const char *command, shellbd_error *err);

/* ---- extended XYZ and the bond list -------------------------------------- */

/* One frame:
 *   N
 *   Properties=species:S:1:pos:R:3 pbc="F F F" [Time=t] [extra]
 *   <species name> x y z            (N lines)
 * time < 0 omits Time=; extra (may be NULL) is appended to the comment
 * line as it is (key=value pairs, no newline).  Frames written one after
 * another make a trajectory. */
int shellbd_export_xyz_frame(FILE *stream, const shellbd_network *net,
                             const double *r, double time, const char *extra);

/* The bond list that goes with the frames (docs/formats.md, "Bond list"):
 * "# key = value" lines (format, beads, bonds, mixing, species, species.S,
 * pole_min, pole_max, and the network's metadata as network.<key>), then
 * one line per bond "i j rest_length stiffness kind origin" (0-based). */
int shellbd_export_bonds(FILE *stream, const shellbd_network *net);

/* ---- legacy VTK ------------------------------------------------------------ */

/* One frame as "# vtk DataFile Version 3.0" ASCII POLYDATA; title (may be
 * NULL) is the second line (made one line of at most 200 characters). */
int shellbd_export_vtk(FILE *stream, const shellbd_network *net,
                       const double *r, const char *title);

/* ---- import ------------------------------------------------------------- */

/* A reader of XYZ frames: extended XYZ (the Properties key is honoured:
 * the species:S:1 and pos:R:3 columns are used wherever they are, other
 * columns skipped) and plain XYZ (no Properties: "name x y z").  Frames
 * must all have the same number of atoms. */
typedef struct shellbd_xyz_reader shellbd_xyz_reader;

typedef struct {
  size_t n_atoms;
  double *r;             /* 3N, network.h layout, owned by the reader */
  char (*names)[32];     /* N species names, owned by the reader */
  double time;           /* Time= of the comment line, or -1 */
  size_t line;           /* file line of the frame's first line */
} shellbd_xyz_frame;

shellbd_xyz_reader *shellbd_xyz_open(const char *path, shellbd_error *err);
/* The same over an open stream (not closed by shellbd_xyz_close). */
shellbd_xyz_reader *shellbd_xyz_open_stream(FILE *stream, const char *name,
                                            shellbd_error *err);
void shellbd_xyz_close(shellbd_xyz_reader *rd);
/* Reads the next frame into *frame (valid until the next call).  *got is 1
 * when a frame was read, 0 at the end of the file.  SHELLBD_EFORMAT names
 * file:line:field. */
int shellbd_xyz_next(shellbd_xyz_reader *rd, const shellbd_xyz_frame **frame,
                     int *got, shellbd_error *err);

/* Frame selection: a 0-based index, or SHELLBD_XYZ_LAST. */
#define SHELLBD_XYZ_LAST (-1L)

/* The positions of one frame of an XYZ file into net (the topology stays):
 * the frame must have net's number of atoms, and atom i's name must be the
 * name of bead i's species (SHELLBD_EFORMAT naming file:line otherwise). */
int shellbd_import_positions(const char *xyz_path, long frame,
                             shellbd_network *net, shellbd_error *err);

typedef struct {
  long frame;            /* 0-based frame, or SHELLBD_XYZ_LAST (default) */
  int one_based;         /* bond indices start at 1 (LAMMPS ids) (0) */
  /* Used when the bond list's header does not set them: */
  double stiffness;      /* bonds without a stiffness column, f0/a (100) */
  int mixing;            /* SHELLBD_MIXING_* (PAPER) */
  size_t n_species;      /* species table (1: "shell", diameter 1,
                            k_exc 100); atoms are matched by name */
  shellbd_species species[SHELLBD_MAX_SPECIES];
  int poles_given;       /* nonzero: pole_min and pole_max below; 0: the
                            extremal shell beads along x of the frame */
  size_t pole_min, pole_max;
} shellbd_import_params;

void shellbd_import_params_default(shellbd_import_params *p);

/* A network from a frame of an XYZ file and a bond list (the sidecar of
 * shellbd_export_bonds, or any list of lines "i j [rest [stiffness [kind
 * [origin]]]]", blanks or commas between fields, '#' lines skipped).  A
 * bond without a rest length gets the separation of its beads in the
 * frame: the model's definition of the rest length at bonding time.  The
 * header keys of the sidecar (species, mixing, poles, network.<key>)
 * override p.  The result passes shellbd_network_validate. */
int shellbd_import_network(const char *xyz_path, const char *bonds_path,
                           const shellbd_import_params *p,
                           shellbd_network **out, shellbd_error *err);

#endif
