/* mpi/shellbd_mpi.c: `shellbd-mpi sweep ...`, the sweep of cmd_sweep.c run
 * across MPI ranks (configure --with-mpi; OpenMPI from Debian).
 *
 * Every rank parses the same options and writes the plan (identical bytes,
 * atomic rename); rank r runs the tasks whose index is r modulo the number
 * of ranks, exactly as slice r/M of `shellbd sweep --task r/M` would; after a
 * barrier, rank 0 merges.  The merged files are therefore bit-identical to a
 * serial run: the tasks and their seeds do not depend on who runs them. */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../cli/common.h"

static int run(int argc, char **argv, int rank, int size)
{
  if (argc < 2 || strcmp(argv[1], "sweep") != 0) {
    if (rank == 0)
      fprintf(stderr, "usage: mpirun -np M shellbd-mpi sweep [sweep options]\n");
    return CLI_EXIT_USAGE;
  }
  char *command = cli_command_line(argc - 1, argv + 1);
  if (command == NULL)
    return cli_runtime_error("sweep", "out of memory");
  cli_sweep_options o;
  /* an option given twice is refused, as by the shellbd program (main.c) */
  int st = cli_repeated_options("sweep", argc - 1, argv + 1);
  if (st == CLI_EXIT_OK)
    st = cli_sweep_parse(argc - 1, argv + 1, &o);
  if (st != CLI_EXIT_OK || o.help) {
    free(command);
    return st;
  }
  if (o.slice_given || o.slice_count > 1) {
    free(command);
    return cli_usage_error("sweep", "--task (or a Slurm array) and MPI ranks do not mix");
  }
  o.slice = (size_t) rank;
  o.slice_count = (size_t) size;
  o.jobs = 1;
  char workdir[4096];
  st = cli_sweep_workdir(&o, workdir, sizeof workdir);
  /* rank 0 writes or checks the plan first; the others only check it */
  if (st == CLI_EXIT_OK && rank == 0)
    st = cli_sweep_prepare(&o, workdir, command);
  int ok = st == CLI_EXIT_OK, all_ok;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  if (!all_ok) {
    free(command);
    return st != CLI_EXIT_OK ? st : CLI_EXIT_USAGE;
  }
  shellbd_error err;
  int status = SHELLBD_OK;
  size_t total = shellbd_sweep_tasks(&o.plan);
  for (size_t t = (size_t) rank; t < total && status == SHELLBD_OK; t += (size_t) size)
    status = shellbd_sweep_run_task(&o.plan, workdir, t, NULL, &err);
  if (status != SHELLBD_OK)
    fprintf(stderr, "shellbd-mpi: rank %d: %s\n", rank, err.message);
  ok = status == SHELLBD_OK;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  if (!all_ok) {
    free(command);
    return CLI_EXIT_RUNTIME;
  }
  if (rank == 0) {
    const char *dirs[1] = { workdir };
    st = cli_sweep_merge_outputs(&o, dirs, 1, command);
  }
  free(command);
  return st;
}

int main(int argc, char **argv)
{
  if (MPI_Init(&argc, &argv) != MPI_SUCCESS) {
    fprintf(stderr, "shellbd-mpi: MPI_Init failed\n");
    return CLI_EXIT_RUNTIME;
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int st = run(argc, argv, rank, size);
  /* the worst status of any rank is the program's */
  int worst;
  MPI_Allreduce(&st, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
