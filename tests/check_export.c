/* tests/check_export.c: export.h and compare.h (docs/validating.md).
 *
 *  xyz      export -> import round trips are exact (positions bit for bit,
 *           species, bonds, mixing, poles, metadata), for a hand-made
 *           two-species network with every bond kind and origin and for a
 *           random one; the reader honours Properties columns in any
 *           order, plain XYZ, Time=; errors name file:line:field;
 *  lammps   the data file, tables and script of a hand-made 3-bead
 *           network, line by line (K = k/2, one type per distinct bond,
 *           pull bonds through bond_style hybrid, special_bonds lj 1 1 1,
 *           the poles' fix addforce with fix_modify energy yes);
 *  vtk      point, line and cell counts of the polydata;
 *  compare  the tolerance and z-score rules at their boundaries, key
 *           matching in any row order, missing columns and rows, text
 *           columns, settings from the reference's metadata, bad cells. */
#include <stdint.h>
#include "shellbd.h"
#include "testutil.h"

/* ---------------------------------------------------------------- helpers */

static void set_bead(shellbd_network *net, size_t i, double x, double y,
                     double z) {
  net->r[i] = x;
  net->r[net->n_beads + i] = y;
  net->r[2 * net->n_beads + i] = z;
}

/* Five beads, two species (shell 1 / 97.3, polymer 0.83 / 213.7, paper
 * mixing), one bond of each origin, a pull bond, metadata. */
static shellbd_network *hand_network(void) {
  shellbd_network *net = shellbd_network_alloc(5);
  ck_assert_ptr_nonnull(net);
  net->n_species = 2;
  net->species_table[0].k_exc = 97.3;
  snprintf(net->species_table[1].name, sizeof net->species_table[1].name,
           "polymer");
  net->species_table[1].diameter = 0.83;
  net->species_table[1].k_exc = 213.7;
  net->mixing = SHELLBD_MIXING_PAPER;
  set_bead(net, 0, 0.1, 0.2, 0.3);
  set_bead(net, 1, 0.3, 0.5, 0.9);
  set_bead(net, 2, -0.7, 0.2, 1.0 / 3.0);
  set_bead(net, 3, 1.234567890123456789, -2.5e-17, 4.0);
  set_bead(net, 4, -1e-300, 7.0, -0.0);
  net->species[3] = 1;
  net->species[4] = 1;
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 0.55, 2.385,
                   SHELLBD_BOND_HARMONIC, SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 1, 2, 0.1 + 0.2, 100,
                   SHELLBD_BOND_HARMONIC, SHELLBD_ORIGIN_CONNECT), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 3, 4, 0.8, 200,
                   SHELLBD_BOND_PULL, SHELLBD_ORIGIN_CHAIN), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 4, 3, 1.0, 200,
                   SHELLBD_BOND_PULL, SHELLBD_ORIGIN_CROSSLINK), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 3, 0.9, 213.7,
                   SHELLBD_BOND_HARMONIC, SHELLBD_ORIGIN_TETHER), SHELLBD_OK);
  net->pole_min = 2;
  net->pole_max = 1;
  ck_assert_int_eq(shellbd_meta_set(net->meta, "seed", "57"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(net->meta, "command",
                                    "shellbd build --beads 5 -o x.net"),
                   SHELLBD_OK);
  return net;
}

static void write_exports(const shellbd_network *net, const char *xyz,
                          const char *bonds) {
  FILE *f = fopen(xyz, "w");
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(shellbd_export_xyz_frame(f, net, NULL, -1.0, NULL),
                   SHELLBD_OK);
  ck_assert_int_eq(fclose(f), 0);
  f = fopen(bonds, "w");
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(shellbd_export_bonds(f, net), SHELLBD_OK);
  ck_assert_int_eq(fclose(f), 0);
}

static void assert_same_network(const shellbd_network *a,
                                const shellbd_network *b) {
  ck_assert_uint_eq(a->n_beads, b->n_beads);
  /* Bit for bit: %.17g and strtod round trip every double (signed zero,
   * subnormal-adjacent and 17-digit values included). */
  ck_assert_int_eq(memcmp(a->r, b->r, 3 * a->n_beads * sizeof *a->r), 0);
  for (size_t i = 0; i < a->n_beads; i++)
    ck_assert_int_eq(a->species[i], b->species[i]);
  ck_assert_uint_eq(a->n_species, b->n_species);
  for (size_t s = 0; s < a->n_species; s++) {
    ck_assert_str_eq(a->species_table[s].name, b->species_table[s].name);
    ck_assert(a->species_table[s].diameter == b->species_table[s].diameter);
    ck_assert(a->species_table[s].k_exc == b->species_table[s].k_exc);
  }
  ck_assert_int_eq(a->mixing, b->mixing);
  ck_assert_uint_eq(a->pole_min, b->pole_min);
  ck_assert_uint_eq(a->pole_max, b->pole_max);
  ck_assert_uint_eq(a->n_bonds, b->n_bonds);
  for (size_t k = 0; k < a->n_bonds; k++) {
    ck_assert_uint_eq(a->bond_i[k], b->bond_i[k]);
    ck_assert_uint_eq(a->bond_j[k], b->bond_j[k]);
    ck_assert(memcmp(&a->rest_length[k], &b->rest_length[k],
                     sizeof(double)) == 0);
    ck_assert(a->stiffness[k] == b->stiffness[k]);
    ck_assert_int_eq(a->bond_kind[k], b->bond_kind[k]);
    ck_assert_int_eq(a->bond_origin[k], b->bond_origin[k]);
  }
  ck_assert_uint_eq(shellbd_meta_count(a->meta), shellbd_meta_count(b->meta));
  for (size_t k = 0; k < shellbd_meta_count(a->meta); k++) {
    ck_assert_str_eq(shellbd_meta_key(a->meta, k), shellbd_meta_key(b->meta, k));
    ck_assert_str_eq(shellbd_meta_value(a->meta, k),
                     shellbd_meta_value(b->meta, k));
  }
}

static void path_in(char *buffer, size_t size, const char *name) {
  snprintf(buffer, size, "%s/%s", tu_dir, name);
}

/* ---------------------------------------------------------------- xyz */

START_TEST(test_xyz_round_trip_hand) {
  shellbd_network *net = hand_network();
  char xyz[1024], bonds[1024];
  path_in(xyz, sizeof xyz, "hand.xyz");
  path_in(bonds, sizeof bonds, "hand.bonds");
  write_exports(net, xyz, bonds);
  shellbd_import_params p;
  shellbd_import_params_default(&p);
  shellbd_network *back = NULL;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_import_network(xyz, bonds, &p, &back, &err)
                == SHELLBD_OK, "%s", err.message);
  assert_same_network(net, back);
  /* The positions alone, onto the original topology. */
  shellbd_network *copy = shellbd_network_clone(net);
  memset(copy->r, 0, 3 * copy->n_beads * sizeof *copy->r);
  ck_assert_int_eq(shellbd_import_positions(xyz, 0, copy, &err), SHELLBD_OK);
  assert_same_network(net, copy);
  shellbd_network_free(copy);
  shellbd_network_free(back);
  shellbd_network_free(net);
}
END_TEST

/* 60 beads at random in a box, 150 random bonds with random rest lengths
 * (every double drawn from the full 53-bit mantissa); a pair drawn again is
 * skipped, since a bond list bonds a pair once. */
START_TEST(test_xyz_round_trip_random) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2385);
  shellbd_network *net = shellbd_network_alloc(60);
  for (size_t k = 0; k < 180; k++)
    net->r[k] = 20.0 * (gsl_rng_uniform(rng) - 0.5);
  for (int b = 0; b < 150; b++) {
    size_t i = gsl_rng_uniform_int(rng, 60), j = gsl_rng_uniform_int(rng, 60);
    if (i == j)
      continue;
    double rest = gsl_rng_uniform(rng), k = 100 * gsl_rng_uniform(rng);
    int seen = 0;
    for (size_t e = 0; e < net->n_bonds; e++)
      seen |= (net->bond_i[e] == i && net->bond_j[e] == j)
              || (net->bond_i[e] == j && net->bond_j[e] == i);
    if (seen)
      continue;
    ck_assert_int_eq(shellbd_network_add_bond(net, i, j, rest, k,
                     SHELLBD_BOND_HARMONIC, SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  }
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  char xyz[1024], bonds[1024];
  path_in(xyz, sizeof xyz, "random.xyz");
  path_in(bonds, sizeof bonds, "random.bonds");
  write_exports(net, xyz, bonds);
  shellbd_import_params p;
  shellbd_import_params_default(&p);
  shellbd_network *back = NULL;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_import_network(xyz, bonds, &p, &back, &err)
                == SHELLBD_OK, "%s", err.message);
  assert_same_network(net, back);
  shellbd_network_free(back);
  shellbd_network_free(net);
  gsl_rng_free(rng);
}
END_TEST

/* A trajectory of three frames with extra columns before pos; the last
 * frame is the default; Time= is read; a bare bond list gets rest lengths
 * from the frame and 1-based indices are shifted. */
START_TEST(test_xyz_reader_layouts) {
  char xyz[1024], bonds[1024];
  path_in(xyz, sizeof xyz, "traj.xyz");
  path_in(bonds, sizeof bonds, "bare.bonds");
  tu_write_file(xyz,
      "2\nProperties=id:I:1:species:S:1:pos:R:3 Time=0.5 pbc=\"F F F\"\n"
      "1 shell 0 0 0\n2 shell 0.75 0 0\n"
      "\n2\nProperties=id:I:1:species:S:1:pos:R:3 Time=1.5\n"
      "1 shell 0 0 0\n2 shell 0 0.625 0\n"
      "2\nAtoms. Timestep: 3\nshell 0 0 0\nshell 0 0 2.385\n");
  tu_write_file(bonds, "# a bare list\ni j\n1 2\n");
  shellbd_xyz_reader *rd = shellbd_xyz_open(xyz, NULL);
  ck_assert_ptr_nonnull(rd);
  const shellbd_xyz_frame *frame;
  int got;
  double times[3] = { 0.5, 1.5, -1.0 };
  for (int k = 0; k < 3; k++) {
    ck_assert_int_eq(shellbd_xyz_next(rd, &frame, &got, NULL), SHELLBD_OK);
    ck_assert_int_eq(got, 1);
    ck_assert(frame->time == times[k]);
    ck_assert_str_eq(frame->names[1], "shell");
  }
  ck_assert(frame->r[2 * 2 + 1] == 2.385);
  ck_assert_int_eq(shellbd_xyz_next(rd, &frame, &got, NULL), SHELLBD_OK);
  ck_assert_int_eq(got, 0);
  shellbd_xyz_close(rd);

  shellbd_import_params p;
  shellbd_import_params_default(&p);
  p.one_based = 1;
  p.stiffness = 51.7;
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  ck_assert_msg(shellbd_import_network(xyz, bonds, &p, &net, &err)
                == SHELLBD_OK, "%s", err.message);
  ck_assert_uint_eq(net->n_bonds, 1);
  ck_assert(net->rest_length[0] == 2.385);   /* the last frame */
  ck_assert(net->stiffness[0] == 51.7);
  shellbd_network_free(net);
  p.frame = 1;
  ck_assert_int_eq(shellbd_import_network(xyz, bonds, &p, &net, &err),
                   SHELLBD_OK);
  ck_assert(net->rest_length[0] == 0.625);
  shellbd_network_free(net);
}
END_TEST

/* Each bad input names its file, line and field. */
static const struct {
  const char *xyz, *bonds, *message;
} bad_inputs[] = {
  { "2\n\nshell 0 0 0\n", "0 1\n", "bad.xyz:4: atom 2 of 2 missing" },
  { "2\n\nshell 0 0 0\nshell 0 nan 0\n", "0 1\n", "bad.xyz:4: y:" },
  { "two\n\n", "0 1\n", "bad.xyz:1: atoms:" },
  { "2\nProperties=species:S:1\nshell\nshell\n", "0 1\n",
    "bad.xyz:2: Properties: needs" },
  { "2\n\nshell 0 0 0 7\nshell 1 0 0\n", "0 1\n",
    "bad.xyz:3: expected 4 columns" },
  { "2\n\nshell 0 0 0\nbone 1 0 0\n", "0 1\n", "bad.xyz:4: species: 'bone'" },
  { "2\n\nshell 0 0 0\nshell 1 0 0\n", "0 2\n", "bad.bonds:1: j:" },
  { "2\n\nshell 0 0 0\nshell 1 0 0\n", "0 1 -1\n",
    "bad.bonds:1: rest_length:" },
  { "2\n\nshell 0 0 0\nshell 1 0 0\n", "0 1 1 1 springy\n",
    "bad.bonds:1: kind:" },
  { "2\n\nshell 0 0 0\nshell 1 0 0\n", "# beads = 3\n0 1\n", "bad.bonds: beads:" },
  { "2\n\nshell 0 0 0\nshell 1 0 0\n", "# format = other 2\n0 1\n",
    "bad.bonds:1: format:" },
};

START_TEST(test_import_errors) {
  char xyz[1024], bonds[1024];
  path_in(xyz, sizeof xyz, "bad.xyz");
  path_in(bonds, sizeof bonds, "bad.bonds");
  tu_write_file(xyz, bad_inputs[_i].xyz);
  tu_write_file(bonds, bad_inputs[_i].bonds);
  shellbd_import_params p;
  shellbd_import_params_default(&p);
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_import_network(xyz, bonds, &p, &net, &err);
  ck_assert_int_eq(status, SHELLBD_EFORMAT);
  ck_assert_ptr_null(net);
  ck_assert_msg(strstr(err.message, bad_inputs[_i].message) != NULL,
                "'%s' lacks '%s'", err.message, bad_inputs[_i].message);
}
END_TEST

START_TEST(test_import_missing_file) {
  shellbd_import_params p;
  shellbd_import_params_default(&p);
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_import_network("/nonexistent/a.xyz", "b", &p, &net,
                                          &err), SHELLBD_EIO);
  ck_assert_ptr_nonnull(strstr(err.message, "/nonexistent/a.xyz"));
}
END_TEST

/* ---------------------------------------------------------------- lammps */

/* Three beads: 0 and 1 bonded twice with the same (k, l) (one type), 1-2
 * with another rest length; poles 0 (min) and 2 (max). */
static shellbd_network *three_beads(int with_pull) {
  shellbd_network *net = shellbd_network_alloc(3);
  set_bead(net, 0, -0.5, 0.25, 0.0);
  set_bead(net, 1, 0.125, 0.0, 0.0);
  set_bead(net, 2, 0.75, -0.25, 0.5);
  shellbd_network_add_bond(net, 0, 1, 0.55, 2.385, SHELLBD_BOND_HARMONIC,
                           SHELLBD_ORIGIN_SHELL);
  shellbd_network_add_bond(net, 1, 2, 0.7, 100, SHELLBD_BOND_HARMONIC,
                           SHELLBD_ORIGIN_SHELL);
  shellbd_network_add_bond(net, 0, 1, 0.55, 2.385,
                           with_pull ? SHELLBD_BOND_PULL : SHELLBD_BOND_HARMONIC,
                           SHELLBD_ORIGIN_SHELL);
  net->pole_min = 0;
  net->pole_max = 2;
  return net;
}

static char *write_to_string(int which, const shellbd_network *net,
                             const shellbd_export_lammps_params *p) {
  char path[1024];
  path_in(path, sizeof path, "out.txt");
  FILE *f = fopen(path, "w");
  ck_assert_ptr_nonnull(f);
  int status;
  switch (which) {
  case 0: status = shellbd_export_lammps_data(f, net, NULL, "pull.table", p, NULL); break;
  case 1: status = shellbd_export_lammps_script(f, net, p, "shell.data",
                                                "repulsion.table", "pull.table",
                                                "cmd", NULL); break;
  case 2: status = shellbd_export_lammps_pair_table(f, net, p, NULL); break;
  default: status = shellbd_export_lammps_bond_table(f, net, p, NULL); break;
  }
  ck_assert_int_eq(status, SHELLBD_OK);
  ck_assert_int_eq(fclose(f), 0);
  char *text = tu_slurp(path);
  ck_assert_ptr_nonnull(text);
  return text;
}

#define ck_assert_has(text, needle) \
  ck_assert_msg(strstr((text), (needle)) != NULL, "missing: %s", (needle))

START_TEST(test_lammps_data_three_beads) {
  shellbd_network *net = three_beads(0);
  shellbd_export_lammps_params p;
  shellbd_export_lammps_params_default(&p);
  char *data = write_to_string(0, net, &p);
  ck_assert_has(data, "\n3 atoms\n3 bonds\n1 atom types\n2 bond types\n");
  /* The box: extremes -/+ one contact distance. */
  ck_assert_has(data, "\n-1.5 1.75 xlo xhi\n");
  ck_assert_has(data, "\nMasses\n\n1 1 # shell\n");
  /* K = k/2: the double nearest 2.385, halved exactly (1.1924999999999999
   * in %.17g), and 100/2 = 50. */
  char coeffs[160];
  snprintf(coeffs, sizeof coeffs, "\nBond Coeffs # harmonic\n\n1 %.17g "
           "0.55000000000000004\n2 50 0.69999999999999996\n", 0.5 * 2.385);
  ck_assert_has(data, coeffs);
  ck_assert_has(data, "\nAtoms # bond\n\n1 1 1 -0.5 0.25 0\n"
                      "2 1 1 0.125 0 0\n3 1 1 0.75 -0.25 0.5\n");
  ck_assert_has(data, "\nBonds\n\n1 1 1 2\n2 2 2 3\n3 1 1 2\n");
  free(data);
  /* With a pull bond: its own type, a table, bond_style hybrid. */
  shellbd_network_free(net);
  net = three_beads(1);
  data = write_to_string(0, net, &p);
  ck_assert_has(data, "\n3 bond types\n");
  snprintf(coeffs, sizeof coeffs, "\nBond Coeffs # hybrid\n\n1 harmonic %.17g "
           "0.55000000000000004\n2 harmonic 50 0.69999999999999996\n"
           "3 table pull.table PULL_3\n", 0.5 * 2.385);
  ck_assert_has(data, coeffs);
  char *script = write_to_string(1, net, &p);
  ck_assert_has(script, "\nbond_style hybrid harmonic table linear 3001\n");
  free(script);
  /* The pull table: 0 below the rest length, k (r - l)^2 / 2 above, on
   * LAMMPS's grid r_i = i (3 l) / 3000, so the rest length is point 1000
   * (line 1001) and r = 2 l point 2000. */
  char *table = write_to_string(3, net, &p);
  ck_assert_has(table, "\nPULL_3\nN 3001 EQ 0.55000000000000004\n\n1 0 0 -0\n");
  char line[128];
  double l = 0.55, k = 2.385, delta = 3 * l / 3000;
  snprintf(line, sizeof line, "\n999 %.17g 0 -0\n", 998 * delta);
  ck_assert_has(table, line);
  double rr = 2000 * delta;
  snprintf(line, sizeof line, "\n2001 %.17g %.17g %.17g\n", rr,
           0.5 * k * (rr - l) * (rr - l), -k * (rr - l));
  ck_assert_has(table, line);
  free(table);
  free(data);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_lammps_script_and_pair_table) {
  shellbd_network *net = three_beads(0);
  shellbd_export_lammps_params p;
  shellbd_export_lammps_params_default(&p);
  p.n_tensions = 2;
  p.tensions[0] = 0.5;
  p.tensions[1] = 2.385;
  p.table_points = 101;
  char *script = write_to_string(1, net, &p);
  ck_assert_has(script, "\nvariable F index 0.5 2.3849999999999998\n");
  ck_assert_has(script, "\nspecial_bonds lj 1 1 1\n");
  ck_assert_has(script, "\nbond_style harmonic\nread_data shell.data\n");
  ck_assert_has(script, "\npair_style table spline 101\n"
                        "pair_coeff 1 1 repulsion.table REP_0_0 1\n");
  ck_assert_has(script, "\ngroup pole_min id 1\ngroup pole_max id 3\n");
  ck_assert_has(script, "\nfix load_min pole_min addforce $(-v_F:%.17g) 0 0\n"
                        "fix load_max pole_max addforce $(v_F:%.17g) 0 0\n"
                        "fix_modify load_min energy yes\n"
                        "fix_modify load_max energy yes\n");
  ck_assert_has(script, "\nthermo_modify norm no");
  free(script);
  /* The pair table on LAMMPS's RSQ grid: first point r = 0.1 c, last r = c
   * with E = F = 0; a middle point obeys E = F^2 / (2 k). */
  char *table = write_to_string(2, net, &p);
  ck_assert_has(table, "\nREP_0_0\nN 101 RSQ 0.10000000000000001 1\n\n"
                       "1 0.10000000000000001 40.5 90\n");
  ck_assert_has(table, "\n101 1 0 0\n");
  double rsq = 0.01 + (1.0 - 0.01) * 50.0 / 100.0, r = sqrt(rsq);
  char line[160];
  snprintf(line, sizeof line, "\n51 %.17g %.17g %.17g\n", r,
           0.5 * 100 * (1 - r) * (1 - r), 100 * (1 - r));
  ck_assert_has(table, line);
  free(table);
  /* Bad parameters are refused before anything is written. */
  p.table_points = 1;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_export_lammps_params_check(&p, &err), SHELLBD_EINVAL);
  ck_assert_has(err.message, "table_points");
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_lammps_directory) {
  shellbd_network *net = three_beads(0);
  shellbd_export_lammps_params p;
  shellbd_export_lammps_params_default(&p);
  p.table_points = 11;
  ck_assert_int_eq(shellbd_export_lammps(tu_dir, net, NULL, &p, "cmd", NULL),
                   SHELLBD_OK);
  ck_assert_int_eq(tu_dir_entries(tu_dir), 3);   /* no pull table */
  shellbd_error err = { 0 };
  ck_assert_int_ne(shellbd_export_lammps("/nonexistent/dir", net, NULL, &p,
                                         NULL, &err), SHELLBD_OK);
  shellbd_network_free(net);
}
END_TEST

/* ---------------------------------------------------------------- vtk */

START_TEST(test_vtk_counts) {
  shellbd_network *net = hand_network();
  char path[1024];
  path_in(path, sizeof path, "net.vtk");
  FILE *f = fopen(path, "w");
  ck_assert_int_eq(shellbd_export_vtk(f, net, NULL, "a\ntitle"), SHELLBD_OK);
  fclose(f);
  char *text = tu_slurp(path);
  ck_assert_has(text, "# vtk DataFile Version 3.0\na title\nASCII\n"
                      "DATASET POLYDATA\nPOINTS 5 double\n");
  ck_assert_has(text, "\nLINES 5 15\n2 0 1\n2 1 2\n2 3 4\n2 4 3\n2 0 3\n");
  ck_assert_has(text, "\nCELL_DATA 5\nSCALARS rest_length double 1\n");
  ck_assert_has(text, "\nPOINT_DATA 5\nSCALARS species int 1\n"
                      "LOOKUP_TABLE default\n0\n0\n0\n1\n1\n");
  ck_assert_has(text, "\nSCALARS pole int 1\nLOOKUP_TABLE default\n0\n1\n-1\n0\n0\n");
  free(text);
  shellbd_network_free(net);
}
END_TEST

/* ---------------------------------------------------------------- compare */

static shellbd_compare_result *compare_text(const char *ref, const char *cand,
                                            const shellbd_compare_params *p,
                                            int expect_status) {
  char a[1024], b[1024];
  path_in(a, sizeof a, "ref.csv");
  path_in(b, sizeof b, "cand.csv");
  tu_write_file(a, ref);
  tu_write_file(b, cand);
  shellbd_compare_result *r = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_compare_files(a, b, p, &r, &err);
  ck_assert_msg(status == expect_status, "status %d: %s", status, err.message);
  return r;
}

static const shellbd_compare_quantity *quantity(const shellbd_compare_result *r,
                                                const char *name) {
  for (size_t k = 0; k < r->n_quantities; k++)
    if (strcmp(r->quantity[k].name, name) == 0)
      return &r->quantity[k];
  ck_abort_msg("no quantity %s", name);
  return NULL;
}

/* |c - r| <= atol + rtol |r| with rtol 1e-12, atol 1e-12: for r = 100 the
 * bound is 1.01e-10; 0.9e-10 agrees, 1.2e-10 does not (both far from the
 * rounding of 100 + d, ~1.4e-14). */
START_TEST(test_compare_tolerance) {
  shellbd_compare_params p;
  shellbd_compare_params_default(&p);
  const char *ref = "tension,energy\n1,100\n2,-3.5\n";
  shellbd_compare_result *r = compare_text(ref,
      "tension,energy\n1,100.00000000009\n2,-3.5\n", &p, SHELLBD_OK);
  ck_assert_uint_eq(r->disagree, 0);
  ck_assert(quantity(r, "energy")->score < 1.0);
  ck_assert(quantity(r, "energy")->score > 0.8);
  shellbd_compare_result_free(r);
  r = compare_text(ref, "tension,energy\n1,100.00000000012\n2,-3.5\n", &p,
                   SHELLBD_OK);
  ck_assert_uint_eq(r->disagree, 1);
  ck_assert_uint_eq(quantity(r, "energy")->failed, 1);
  ck_assert_str_eq(quantity(r, "energy")->key, "tension=1");
  shellbd_compare_result_free(r);
  /* The reference's own settings apply, the caller's override them. */
  r = compare_text("# compare.rtol = 1e-6\ntension,energy\n1,100\n",
                   "tension,energy\n1,100.00005\n", &p, SHELLBD_OK);
  ck_assert_uint_eq(r->disagree, 0);
  ck_assert(r->rtol == 1e-6);
  shellbd_compare_result_free(r);
  p.rtol = 1e-7;
  r = compare_text("# compare.rtol = 1e-6\ntension,energy\n1,100\n",
                   "tension,energy\n1,100.00005\n", &p, SHELLBD_OK);
  ck_assert_uint_eq(r->disagree, 1);
  shellbd_compare_result_free(r);
}
END_TEST

/* z = |c - r| / sqrt(se_r^2 + se_c^2): 0.45 / sqrt(0.1^2 + 0.1^2) = 3.18:
 * agrees at z 4 (default), not at z 3.  Without a candidate SE only the
 * reference's counts: 0.45 / 0.1 = 4.5 > 4. */
START_TEST(test_compare_zscore) {
  shellbd_compare_params p;
  shellbd_compare_params_default(&p);
  const char *ref = "force,extension,extension_se\n0,1.0,0.1\n5,2.0,0.2\n";
  const char *cand = "force,extension,extension_se\n5,2.1,0.2\n0,1.45,0.1\n";
  shellbd_compare_result *r = compare_text(ref, cand, &p, SHELLBD_OK);
  const shellbd_compare_quantity *q = quantity(r, "extension");
  ck_assert_int_eq(q->kind, SHELLBD_COMPARE_ZSCORE);
  ck_assert_uint_eq(q->compared, 2);   /* matched by key, not by order */
  ck_assert_uint_eq(q->failed, 0);
  ck_assert_close(q->score, 0.45 / sqrt(0.02), 1e-12);
  ck_assert_uint_eq(r->n_quantities, 1);   /* no quantity for the SE */
  shellbd_compare_result_free(r);
  p.z = 3.0;
  r = compare_text(ref, cand, &p, SHELLBD_OK);
  ck_assert_uint_eq(r->disagree, 1);
  shellbd_compare_result_free(r);
  p.z = -1.0;
  r = compare_text(ref, "force,extension\n0,1.45\n5,2.0\n", &p, SHELLBD_OK);
  ck_assert_close(quantity(r, "extension")->score, 4.5, 1e-12);
  ck_assert_uint_eq(r->disagree, 1);
  shellbd_compare_result_free(r);
}
END_TEST

START_TEST(test_compare_missing_and_text) {
  shellbd_compare_params p;
  shellbd_compare_params_default(&p);
  shellbd_compare_result *r = compare_text(
      "state,bead,fx,method\n0,0,1.5,kinsol\n0,1,2.5,kinsol\n",
      "state,bead,method\n0,1,cvode\n", &p, SHELLBD_OK);
  ck_assert_int_eq(quantity(r, "fx")->kind, SHELLBD_COMPARE_MISSING);
  ck_assert_int_eq(quantity(r, "method")->kind, SHELLBD_COMPARE_TEXT);
  ck_assert_uint_eq(quantity(r, "method")->failed, 1);
  ck_assert_int_eq(quantity(r, "(rows)")->kind, SHELLBD_COMPARE_ROWS);
  ck_assert_uint_eq(r->missing_rows, 1);
  ck_assert_uint_eq(r->disagree, 3);
  ck_assert_str_eq(r->key, "state,bead");
  shellbd_compare_result_free(r);
  /* Ignored columns are neither compared nor keys. */
  p.ignore = "method,fx";
  r = compare_text("state,bead,fx,method\n0,0,1.5,kinsol\n",
                   "state,bead,method\n0,0,cvode\n", &p, SHELLBD_OK);
  ck_assert_uint_eq(r->disagree, 0);
  shellbd_compare_result_free(r);
}
END_TEST

START_TEST(test_compare_bad_input) {
  shellbd_compare_params p;
  shellbd_compare_params_default(&p);
  compare_text("tension,energy\n1,100\n", "tension,energy\n1,oops\n", &p,
               SHELLBD_EFORMAT);
  compare_text("tension,energy\n1,100\n1,101\n", "tension,energy\n1,100\n", &p,
               SHELLBD_EINVAL);
  compare_text("tension,energy\n1,100\n", "energy\n100\n", &p, SHELLBD_EINVAL);
  p.key = "nothere";
  compare_text("tension,energy\n1,100\n", "tension,energy\n1,100\n", &p,
               SHELLBD_EINVAL);
  shellbd_compare_result *r = NULL;
  ck_assert_int_eq(shellbd_compare_files("/nonexistent/r.csv", "c.csv", &p, &r,
                                         NULL), SHELLBD_EIO);
}
END_TEST

/* ---------------------------------------------------------------- suite */

static Suite *export_suite(void) {
  Suite *s = suite_create("export");
  TCase *tc = tcase_create("xyz");
  tcase_add_unchecked_fixture(tc, tu_root_setup, tu_root_teardown);
  tcase_add_checked_fixture(tc, tu_dir_setup, tu_dir_teardown);
  tcase_add_test(tc, test_xyz_round_trip_hand);
  tcase_add_test(tc, test_xyz_round_trip_random);
  tcase_add_test(tc, test_xyz_reader_layouts);
  tcase_add_loop_test(tc, test_import_errors, 0,
                      sizeof bad_inputs / sizeof bad_inputs[0]);
  tcase_add_test(tc, test_import_missing_file);
  suite_add_tcase(s, tc);
  tc = tcase_create("lammps");
  tcase_add_unchecked_fixture(tc, tu_root_setup, tu_root_teardown);
  tcase_add_checked_fixture(tc, tu_dir_setup, tu_dir_teardown);
  tcase_add_test(tc, test_lammps_data_three_beads);
  tcase_add_test(tc, test_lammps_script_and_pair_table);
  tcase_add_test(tc, test_lammps_directory);
  tcase_add_test(tc, test_vtk_counts);
  suite_add_tcase(s, tc);
  tc = tcase_create("compare");
  tcase_add_unchecked_fixture(tc, tu_root_setup, tu_root_teardown);
  tcase_add_checked_fixture(tc, tu_dir_setup, tu_dir_teardown);
  tcase_add_test(tc, test_compare_tolerance);
  tcase_add_test(tc, test_compare_zscore);
  tcase_add_test(tc, test_compare_missing_and_text);
  tcase_add_test(tc, test_compare_bad_input);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(export_suite()); }
