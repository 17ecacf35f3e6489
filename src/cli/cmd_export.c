/* cli/cmd_export.c: `shellbd export`, a network in another program's
 * format (shellbd/export.h, docs/validating.md):
 *   lammps  -o DIR: data file, input script, pair table (+ pull-bond table)
 *   xyz     -o FILE.xyz: extended XYZ (OVITO, ASE) + FILE.bonds (bond list)
 *   vtk     -o FILE.vtk: legacy polydata, bonds as lines (ParaView)
 * The positions are the network's, or frames of an XYZ trajectory
 * (`run --xyz`) given with --positions. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "common.h"
#include "validate.h"

static const char cmd[] = "export";

enum { FORMAT_LAMMPS, FORMAT_XYZ, FORMAT_VTK };

typedef struct {
  const char *network, *output, *positions, *bonds;
  int format, format_given, no_bonds;
  long frame;
  shellbd_export_lammps_params lammps;
} export_options;

enum { OPT_FORMAT = 256, OPT_POSITIONS, OPT_FRAME, OPT_TENSION, OPT_BONDS,
       OPT_NO_BONDS, OPT_TABLE_POINTS, OPT_TABLE_INNER, OPT_FTOL, OPT_ETOL };

static const struct option long_options[] = {
  { "format", required_argument, NULL, OPT_FORMAT },
  { "output", required_argument, NULL, 'o' },
  { "positions", required_argument, NULL, OPT_POSITIONS },
  { "frame", required_argument, NULL, OPT_FRAME },
  { "tension", required_argument, NULL, OPT_TENSION },
  { "bonds", required_argument, NULL, OPT_BONDS },
  { "no-bonds", no_argument, NULL, OPT_NO_BONDS },
  { "table-points", required_argument, NULL, OPT_TABLE_POINTS },
  { "table-inner", required_argument, NULL, OPT_TABLE_INNER },
  { "ftol", required_argument, NULL, OPT_FTOL },
  { "etol", required_argument, NULL, OPT_ETOL },
  { "help", no_argument, NULL, 'h' },
  { NULL, 0, NULL, 0 }
};

static void print_help(void)
{
  printf(
      "usage: shellbd export shell.net --format lammps|xyz|vtk -o DIR_or_FILE "
      "[options]\n"
      "\n"
      "Writes the network (the same energy, docs/model.md) for other "
      "programs:\n"
      "  lammps  -o DIR (created): shell.data, in.shellbd, repulsion.table\n"
      "          (+ pull.table for pull-only bonds).  Bonds: harmonic with\n"
      "          K = k/2 (LAMMPS puts the 1/2 inside K); Eq. 1: pair_style\n"
      "          table; special_bonds lj 1 1 1 (bonded pairs keep their\n"
      "          repulsion); the load: fix addforce, fix_modify energy yes.\n"
      "          Run: cd DIR && lmp -in in.shellbd\n"
      "  xyz     -o FILE.xyz: extended XYZ (OVITO, ASE; a trajectory with\n"
      "          --frame all) and the bond list FILE.bonds (shellbd import\n"
      "          reads both back)\n"
      "  vtk     -o FILE.vtk: legacy VTK polydata, bonds as lines (ParaView);\n"
      "          several frames: FILE_000000.vtk, FILE_000001.vtk, ...\n"
      "\n"
      "  --format F          lammps | xyz | vtk (required)\n"
      "  -o, --output PATH   directory (lammps) or file (required)\n"
      "  --positions FILE    take positions from frames of an XYZ file (e.g.\n"
      "                      'run --xyz'), species checked against the network\n"
      "  --frame K           frame of --positions: index from 0, last or all\n"
      "                      (default last; all: xyz and vtk only)\n"
      "  --tension LIST      lammps: tensions minimised in turn, f0\n"
      "                      (comma list or start:step:end; default 0)\n"
      "  --table-points N    lammps: pair-table points (default 10000)\n"
      "  --table-inner X     lammps: table starts at X c_ij (default 0.1)\n"
      "  --ftol F, --etol E  lammps: minimize tolerances (default 1e-10, 0)\n"
      "  --bonds FILE        xyz: the bond list (default: FILE.xyz -> "
      "FILE.bonds)\n"
      "  --no-bonds          xyz: no bond list\n"
      "  -h, --help          this help\n");
}

static int parse_option(int c, const char *arg, void *context)
{
  export_options *o = context;
  int rc = CLI_EXIT_OK;
  switch (c) {
  case 'o': o->output = arg; break;
  case OPT_FORMAT:
    if (strcmp(arg, "lammps") == 0)
      o->format = FORMAT_LAMMPS;
    else if (strcmp(arg, "xyz") == 0)
      o->format = FORMAT_XYZ;
    else if (strcmp(arg, "vtk") == 0)
      o->format = FORMAT_VTK;
    else
      return cli_usage_error(cmd, "--format: expected lammps, xyz or vtk, "
                             "got '%s'", arg);
    o->format_given = 1;
    break;
  case OPT_POSITIONS: o->positions = arg; break;
  case OPT_FRAME: rc = cli_frame_spec(cmd, "--frame", arg, 1, &o->frame); break;
  case OPT_TENSION:
    rc = cli_value_list(cmd, "--tension", arg, o->lammps.tensions,
                        sizeof o->lammps.tensions / sizeof o->lammps.tensions[0],
                        &o->lammps.n_tensions);
    break;
  case OPT_TABLE_POINTS:
    rc = cli_positive_size(cmd, "--table-points", arg,
                           &o->lammps.table_points);
    if (rc == CLI_EXIT_OK && (o->lammps.table_points < 2
                              || o->lammps.table_points > 10000000))
      rc = cli_usage_error(cmd, "--table-points: expected 2..10000000, "
                           "got '%s'", arg);
    break;
  case OPT_TABLE_INNER:
    rc = cli_positive_double(cmd, "--table-inner", arg,
                             &o->lammps.table_inner);
    if (rc == CLI_EXIT_OK && !(o->lammps.table_inner < 1.0))
      rc = cli_usage_error(cmd, "--table-inner: expected a number in "
                           "(0, 1), got '%s'", arg);
    break;
  case OPT_FTOL: rc = cli_nonnegative_double(cmd, "--ftol", arg, &o->lammps.ftol); break;
  case OPT_ETOL: rc = cli_nonnegative_double(cmd, "--etol", arg, &o->lammps.etol); break;
  case OPT_BONDS: o->bonds = arg; break;
  case OPT_NO_BONDS: o->no_bonds = 1; break;
  default: return CLI_EXIT_USAGE;
  }
  return rc;
}

static int parse(int argc, char **argv, export_options *o)
{
  shellbd_export_lammps_params_default(&o->lammps);
  int rc = cli_parse_options(cmd, argc, argv, ":o:h", long_options,
                             print_help, parse_option, o);
  if (rc != CLI_EXIT_OK)
    return rc;
  if (optind >= argc)
    return cli_usage_error(cmd, "missing the network file (see 'shellbd "
                           "export --help')");
  rc = cli_no_extra_arguments(cmd, argc, argv, optind, 1);
  if (rc != CLI_EXIT_OK)
    return rc;
  o->network = argv[optind];
  if (!o->format_given)
    return cli_missing(cmd, "--format");
  if (o->output == NULL)
    return cli_missing(cmd, "-o");
  shellbd_error err = { 0 };
  if (shellbd_export_lammps_params_check(&o->lammps, &err) != SHELLBD_OK)
    return cli_usage_error(cmd, "%s", err.message);
  if (o->format == FORMAT_LAMMPS && o->frame == CLI_FRAME_ALL)
    return cli_usage_error(cmd, "--frame: 'all' needs --format xyz or vtk "
                           "(LAMMPS starts from one state)");
  if (o->frame != SHELLBD_XYZ_LAST && o->positions == NULL)
    return cli_usage_error(cmd, "--frame: needs --positions");
  if (o->format != FORMAT_XYZ && (o->bonds != NULL || o->no_bonds))
    return cli_usage_error(cmd, "%s: only with --format xyz",
                           o->bonds != NULL ? "--bonds" : "--no-bonds");
  return CLI_EXIT_OK;
}

/* PATH with its extension (".xyz", ".vtk") replaced by ext, into buffer. */
static int sibling(const char *path, const char *ext, char *buffer, size_t size)
{
  const char *slash = strrchr(path, '/');
  const char *dot = strrchr(path, '.');
  size_t stem = dot != NULL && (slash == NULL || dot > slash)
                    ? (size_t) (dot - path) : strlen(path);
  int n = snprintf(buffer, size, "%.*s%s", (int) stem, path, ext);
  return n < 0 || (size_t) n >= size ? CLI_EXIT_USAGE : CLI_EXIT_OK;
}

/* Iterates over the frames asked for (the network's own positions when
 * there is no --positions), calling write_one for each. */
typedef int (*frame_fn)(void *context, const shellbd_network *net,
                        const double *r, double time, size_t index);

static int each_frame(const export_options *o, shellbd_network *net,
                      frame_fn write_one, void *context)
{
  if (o->positions == NULL)
    return write_one(context, net, net->r, -1.0, 0);
  shellbd_error err = { 0 };
  if (o->frame != CLI_FRAME_ALL) {
    int status = shellbd_import_positions(o->positions, o->frame, net, &err);
    if (status != SHELLBD_OK)
      return cli_input_error(cmd, status, &err);
    return write_one(context, net, net->r, -1.0, 0);
  }
  shellbd_xyz_reader *rd = shellbd_xyz_open(o->positions, &err);
  if (rd == NULL)
    return cli_input_error(cmd, err.status, &err);
  const shellbd_xyz_frame *frame;
  int got, status, rc = CLI_EXIT_OK;
  size_t index = 0;
  while ((status = shellbd_xyz_next(rd, &frame, &got, &err)) == SHELLBD_OK
         && got) {
    if (frame->n_atoms != net->n_beads) {
      rc = cli_usage_error(cmd, "%s:%zu: atoms: %zu, but %s has %zu beads",
                           o->positions, frame->line, frame->n_atoms,
                           o->network, net->n_beads);
      break;
    }
    for (size_t i = 0; i < frame->n_atoms && rc == CLI_EXIT_OK; i++)
      if (strcmp(frame->names[i],
                 net->species_table[net->species[i]].name) != 0)
        rc = cli_usage_error(cmd, "%s:%zu: species: '%s', but bead %zu is "
                             "'%s'", o->positions, frame->line + 2 + i,
                             frame->names[i], i,
                             net->species_table[net->species[i]].name);
    if (rc == CLI_EXIT_OK)
      rc = write_one(context, net, frame->r, frame->time, index++);
    if (rc != CLI_EXIT_OK)
      break;
  }
  shellbd_xyz_close(rd);
  if (rc == CLI_EXIT_OK && status != SHELLBD_OK)
    rc = cli_input_error(cmd, status, &err);
  return rc;
}

/* ---- xyz ---------------------------------------------------------------- */

typedef struct {
  FILE *stream;
  const char *path;
} xyz_context;

static int write_xyz(void *context, const shellbd_network *net,
                     const double *r, double time, size_t index)
{
  (void) index;
  xyz_context *x = context;
  if (shellbd_export_xyz_frame(x->stream, net, r, time, NULL) != SHELLBD_OK)
    return cli_runtime_error(cmd, "%s: write failed", x->path);
  return CLI_EXIT_OK;
}

static int export_xyz(const export_options *o, shellbd_network *net)
{
  char bonds_path[4096];
  const char *bonds = o->bonds;
  if (bonds == NULL && !o->no_bonds) {
    if (sibling(o->output, ".bonds", bonds_path, sizeof bonds_path)
        != CLI_EXIT_OK)
      return cli_usage_error(cmd, "-o: path too long");
    bonds = bonds_path;
  }
  if (bonds != NULL && strcmp(bonds, o->output) == 0)
    return cli_usage_error(cmd, "--bonds: '%s' is also the -o file", bonds);
  shellbd_output *frames, *list = NULL;
  int rc = cli_open_output(cmd, "-o", o->output, &frames);
  if (rc == CLI_EXIT_OK && bonds != NULL)
    rc = cli_open_output(cmd, "--bonds", bonds, &list);
  if (rc != CLI_EXIT_OK) {
    shellbd_output_abort(frames);
    return rc;
  }
  xyz_context x = { shellbd_output_stream(frames), o->output };
  rc = each_frame(o, net, write_xyz, &x);
  if (rc == CLI_EXIT_OK && list != NULL
      && shellbd_export_bonds(shellbd_output_stream(list), net) != SHELLBD_OK)
    rc = cli_runtime_error(cmd, "%s: write failed", bonds);
  if (rc != CLI_EXIT_OK) {
    shellbd_output_abort(frames);
    shellbd_output_abort(list);
    return rc;
  }
  shellbd_error err = { 0 };
  if (shellbd_output_commit(frames, &err) != SHELLBD_OK) {
    shellbd_output_abort(list);
    return cli_runtime_error(cmd, "%s", err.message);
  }
  if (list != NULL && shellbd_output_commit(list, &err) != SHELLBD_OK)
    return cli_runtime_error(cmd, "%s", err.message);
  printf("%s: %s%s%s\n", cmd, o->output, bonds != NULL ? ", " : "",
         bonds != NULL ? bonds : "");
  return CLI_EXIT_OK;
}

/* ---- vtk ---------------------------------------------------------------- */

typedef struct {
  const export_options *o;
  int series;                /* several frames: numbered files */
  size_t written;
} vtk_context;

static int write_vtk(void *context, const shellbd_network *net,
                     const double *r, double time, size_t index)
{
  vtk_context *v = context;
  char path[4096], title[256];
  if (v->series) {
    char stem[4096];
    if (sibling(v->o->output, "", stem, sizeof stem) != CLI_EXIT_OK
        || snprintf(path, sizeof path, "%s_%06zu.vtk", stem, index)
               >= (int) sizeof path)
      return cli_usage_error(cmd, "-o: path too long");
  } else {
    snprintf(path, sizeof path, "%s", v->o->output);
  }
  if (time >= 0.0)
    snprintf(title, sizeof title, "shellbd network %s, frame %zu, time %.17g",
             v->o->network, index, time);
  else
    snprintf(title, sizeof title, "shellbd network %s", v->o->network);
  shellbd_output *out;
  int rc = cli_open_output(cmd, "-o", path, &out);
  if (rc != CLI_EXIT_OK)
    return rc;
  int status = shellbd_export_vtk(shellbd_output_stream(out), net, r, title);
  if (status != SHELLBD_OK) {
    shellbd_output_abort(out);
    return status == SHELLBD_ENOMEM ? cli_runtime_error(cmd, "out of memory")
                                    : cli_runtime_error(cmd, "%s: write "
                                                        "failed", path);
  }
  shellbd_error err = { 0 };
  if (shellbd_output_commit(out, &err) != SHELLBD_OK)
    return cli_runtime_error(cmd, "%s", err.message);
  v->written++;
  return CLI_EXIT_OK;
}

static int export_vtk(const export_options *o, shellbd_network *net)
{
  vtk_context v = { o, o->positions != NULL && o->frame == CLI_FRAME_ALL, 0 };
  int rc = each_frame(o, net, write_vtk, &v);
  if (rc == CLI_EXIT_OK)
    printf("%s: %zu VTK file%s (%s%s)\n", cmd, v.written,
           v.written == 1 ? "" : "s", o->output,
           v.series ? " numbered _000000, ..." : "");
  return rc;
}

/* ---- lammps ------------------------------------------------------------- */

typedef struct {
  const export_options *o;
  const char *command;
} lammps_context;

static int write_lammps(void *context, const shellbd_network *net,
                        const double *r, double time, size_t index)
{
  (void) time;
  (void) index;
  lammps_context *l = context;
  shellbd_error err = { 0 };
  int status = shellbd_export_lammps(l->o->output, net, r, &l->o->lammps,
                                     l->command, &err);
  if (status != SHELLBD_OK)
    return cli_library_error(cmd, status, &err);
  return CLI_EXIT_OK;
}

static int export_lammps(const export_options *o, shellbd_network *net,
                         const char *command)
{
  /* The directory is the user's: created when missing, one level. */
  if (mkdir(o->output, 0777) != 0 && errno != EEXIST)
    return cli_usage_error(cmd, "-o: %s: cannot create: %s", o->output,
                           strerror(errno));
  struct stat st;
  if (stat(o->output, &st) != 0 || !S_ISDIR(st.st_mode))
    return cli_usage_error(cmd, "-o: %s: not a directory", o->output);
  lammps_context l = { o, command };
  int rc = each_frame(o, net, write_lammps, &l);
  if (rc == CLI_EXIT_OK)
    printf("%s: %s/{%s,%s,%s} (run: cd %s && lmp -in %s)\n", cmd, o->output,
           SHELLBD_EXPORT_LAMMPS_DATA, SHELLBD_EXPORT_LAMMPS_SCRIPT,
           SHELLBD_EXPORT_LAMMPS_PAIR_TABLE, o->output,
           SHELLBD_EXPORT_LAMMPS_SCRIPT);
  return rc;
}

int shellbd_cli_export(int argc, char **argv)
{
  char *command = cli_command_line(argc, argv);
  if (command == NULL)
    return cli_runtime_error(cmd, "out of memory");
  export_options o = { .frame = SHELLBD_XYZ_LAST };
  int rc = parse(argc, argv, &o);
  if (rc != CLI_EXIT_OK) {
    free(command);
    return rc < 0 ? CLI_EXIT_OK : rc;
  }
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_network_read(o.network, &net, &err);
  if (status != SHELLBD_OK) {
    free(command);
    return status == SHELLBD_ENOMEM ? cli_runtime_error(cmd, "%s", err.message)
                                    : cli_usage_error(cmd, "%s", err.message);
  }
  switch (o.format) {
  case FORMAT_XYZ: rc = export_xyz(&o, net); break;
  case FORMAT_VTK: rc = export_vtk(&o, net); break;
  default: rc = export_lammps(&o, net, command); break;
  }
  shellbd_network_free(net);
  free(command);
  return rc;
}
