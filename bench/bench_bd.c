/* bench/bench_bd.c: the cost of one Brownian-dynamics step (issue 9;
 * docs/performance.md).  Built and run by `make bench`, never by
 * `make check`.
 *
 * For shells of N beads at sigma = N / R^2 = 20 (R = sqrt(N / 20)) and for
 * each generator it measures, in one fresh process per N:
 *   step     shellbd_bd_step (Eq. 2: forces, noise, the displacement check)
 *            at kT = 1e-3, dt = 5e-4, zeta = 1, F = 0, after a warm-up;
 *   floor    drawing the 3N Gaussians of one step alone
 *            (gsl_ran_gaussian_ziggurat, a generator of the same type): the
 *            cost no Euler-Maruyama step can avoid;
 *   forces   shellbd_forces_compute alone on a valid neighbour list, as
 *            the step calls it (bonds, pairs and the O(N) rebuild check;
 *            no energy; bonded pairs merged into the bond pass,
 *            shellbd_forces_merge_bonds);
 *   all      the same on a list that holds every pair (the repulsion of
 *            bonded pairs in the pair pass, as before the merge);
 *   check    shellbd_neighbours_update on a valid list (the rebuild check);
 *   rebuild  one full rebuild of the list (invalidate + update);
 * each as ns per bead (per bead-step), the median over --repeats timed
 * blocks of process CPU time.  The blocks of the five measurements are
 * interleaved, so that noise from other processes hits them alike, and
 * step/floor is the median of the per-block ratios.  Rebuilds of the step's
 * list are counted on a twin list during the warm-up.
 *
 * Peak memory: ru_maxrss of the process that reads the network file and
 * runs (as `shellbd run` does), per bead raw and above an empty process.
 *
 * Networks come from the full construction (shellbd_build_shell) with
 * tau_build shortened (default 10 instead of the paper's 100): the step's
 * cost depends on N, the density and the bond count, not on how long the
 * beads were relaxed before bonding.  The built shell then settles for
 * --settle (2 tau) of BD at kT = 1e-3 (mt19937): its prestress expands it
 * once bonded, and the timed steps should not see that transient.  Each
 * network is built in its own process and passed on through a temporary
 * network file.
 *
 * Internal modes (also useful under valgrind --tool=callgrind):
 *   bench_bd --build N TAU SETTLE FILE [--kT T]  build, settle, save
 *   bench_bd --memory FILE [--skin S]   peak memory of reading and stepping
 *   bench_bd --measure FILE [opts]      the measurements above, as CSV rows
 *   bench_bd --profile FILE RNG K       K steps and nothing else
 *   bench_bd --empty                    an empty process (memory baseline) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "shellbd/bd.h"
#include "shellbd/build.h"
#include "shellbd/forces.h"
#include "shellbd/network.h"
#include "shellbd/neighbours.h"
#include "shellbd/rng.h"

#define MAX_SIZES 16
#define MAX_RNGS 8
#define MAX_REPEATS 101

typedef struct {
  size_t sizes[MAX_SIZES];
  int n_sizes;
  const char *rngs[MAX_RNGS];
  int n_rngs;
  int repeats;
  double tau_build;
  double settle;  /* tau of BD after the construction */
  double skin;
  double block;   /* bead-steps per timed block */
  double warmup;  /* bead-steps of warm-up */
  const char *csv;
} options;

/* One row of results: one N, one generator. */
typedef struct {
  size_t n;
  char rng[32];
  double bonds, pairs, contacts;  /* per bead */
  double step, floor, ratio, forces, forces_all, check, rebuild; /* ns/bead */
  double rebuilds_per_1000;
  long maxrss_kb;  /* of the run process (memory_mode) */
} row;

static double cpu_seconds(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double) t.tv_sec + 1e-9 * (double) t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;
  return (x > y) - (x < y);
}

static double median(const double *v, int n)
{
  double s[MAX_REPEATS];
  memcpy(s, v, (size_t) n * sizeof *s);
  qsort(s, (size_t) n, sizeof *s, cmp_double);
  return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

static long maxrss_kb(void)
{
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

/* ------------------------------------------------------------ child modes */

/* The benchmark's step (kT may be changed with --kT). */
static shellbd_bd_params step_params = {
  .dt = SHELLBD_DT_DEFAULT, .drag = 1.0, .kT = 1e-3, .tension = 0.0
};

/* Builds a network of n beads with tau_build = tau, lets it settle for
 * `settle` (tau) of BD at the benchmark's kT (the prestressed shell expands
 * once its bonds are formed: the list would be rebuilt often meanwhile),
 * and saves it with the settled positions. */
static int build_mode(size_t n, double tau, double settle, const char *path)
{
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = n;
  p.radius = sqrt((double) n / 20.0);
  p.tau_build = tau;
  shellbd_error err = {0};
  shellbd_network *net = NULL;
  double t0 = cpu_seconds();
  int status = shellbd_build_params_check(&p, &err);
  if (status == SHELLBD_OK)
    status = shellbd_build_shell(&p, &net, &err);
  if (status == SHELLBD_OK) {
    shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 3, 0.3, &err);
    status = bd == NULL ? err.status : SHELLBD_OK;
    long steps = lround(settle / step_params.dt);
    for (long s = 0; s < steps && status == SHELLBD_OK; s++)
      status = shellbd_bd_step(bd, net, net->r, &step_params, &err);
    shellbd_bd_free(bd);
  }
  if (status == SHELLBD_OK)
    status = shellbd_network_save(path, net, &err);
  if (status != SHELLBD_OK) {
    fprintf(stderr, "bench_bd: build N = %zu: %s\n", n, err.message);
    shellbd_network_free(net);
    return 1;
  }
  printf("build,%zu,%.3f,%ld\n", n, cpu_seconds() - t0, maxrss_kb());
  shellbd_network_free(net);
  return 0;
}

static shellbd_network *read_network(const char *path)
{
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  if (shellbd_network_read(path, &net, &err) != SHELLBD_OK) {
    fprintf(stderr, "bench_bd: %s\n", err.message);
    return NULL;
  }
  return net;
}

static int step_or_report(shellbd_bd *bd, const shellbd_network *net,
                          double *r)
{
  shellbd_error err = {0};
  if (shellbd_bd_step(bd, net, r, &step_params, &err) != SHELLBD_OK) {
    fprintf(stderr, "bench_bd: %s\n", err.message);
    return 1;
  }
  return 0;
}

/* Pairs of the list closer than contact (the ones that exert a force). */
static size_t contacts(const shellbd_network *net, const double *r,
                       const shellbd_neighbours *nl)
{
  size_t n = net->n_beads, count = shellbd_neighbours_count(nl), in = 0;
  const size_t *a = shellbd_neighbours_first(nl);
  const size_t *b = shellbd_neighbours_second(nl);
  for (size_t k = 0; k < count; k++) {
    size_t i = a[k], j = b[k];
    double k_exc, c;
    shellbd_network_pair(net, net->species[i], net->species[j], &k_exc, &c);
    double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
           dz = r[2 * n + i] - r[2 * n + j];
    in += dx * dx + dy * dy + dz * dz < c * c;
  }
  return in;
}

/* CPU seconds of block force evaluations at r on nl into *seconds (the
 * list, built at an earlier r, is rebuilt first, untimed).  Returns 0, or
 * -1 if an evaluation failed. */
static int time_forces(const shellbd_network *net, const double *r,
                       shellbd_neighbours *nl, double *f, long block,
                       double *seconds)
{
  shellbd_neighbours_invalidate(nl);
  if (shellbd_neighbours_update(nl, r) != SHELLBD_OK)
    return -1;
  double t = cpu_seconds();
  for (long s = 0; s < block; s++)
    if (shellbd_forces_compute(net, r, 0.0, nl, f, NULL) != SHELLBD_OK)
      return -1;
  *seconds = cpu_seconds() - t;
  return 0;
}

/* The measurements for one generator; fills *out. */
static int measure_rng(const shellbd_network *net, const char *rng_name,
                       const options *o, row *out)
{
  size_t n = net->n_beads;
  shellbd_error err = {0};
  shellbd_bd *bd = shellbd_bd_alloc(net, rng_name, 1, o->skin, &err);
  gsl_rng *floor_rng = shellbd_rng_alloc(rng_name, 2, &err);
  shellbd_neighbours *twin = shellbd_forces_neighbours_alloc(net, o->skin);
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, o->skin);
  shellbd_neighbours *all = shellbd_forces_neighbours_alloc(net, o->skin);
  double *r = malloc(3 * n * sizeof *r), *buf = malloc(3 * n * sizeof *buf);
  int status = 1;
  if (bd == NULL || floor_rng == NULL || twin == NULL || nl == NULL
      || all == NULL || r == NULL || buf == NULL
      || shellbd_forces_merge_bonds(nl, net) != SHELLBD_OK) {
    fprintf(stderr, "bench_bd: %s: %s\n", rng_name,
            err.message[0] ? err.message : "out of memory");
    goto done;
  }
  memcpy(r, net->r, 3 * n * sizeof *r);

  /* warm-up; over its second half a twin list follows r */
  long warm = 2 * lround(fmax(100.0, 0.5 * o->warmup / (double) n));
  size_t built = 0;
  for (long s = 0; s < warm; s++) {
    if (s == warm / 2) {
      if (shellbd_neighbours_update(twin, r) != SHELLBD_OK)
        goto done;
      built = shellbd_neighbours_rebuilds(twin);
    }
    if (step_or_report(bd, net, r))
      goto done;
    if (s >= warm / 2 && shellbd_neighbours_update(twin, r) != SHELLBD_OK)
      goto done;
  }
  out->rebuilds_per_1000 =
      1000.0 * (double) (shellbd_neighbours_rebuilds(twin) - built)
      / (double) (warm / 2);

  if (shellbd_neighbours_update(nl, r) != SHELLBD_OK
      || shellbd_neighbours_update(all, r) != SHELLBD_OK)
    goto done;
  out->n = n;
  snprintf(out->rng, sizeof out->rng, "%s", rng_name);
  out->bonds = (double) net->n_bonds / (double) n;
  out->pairs = (double) shellbd_neighbours_count(all) / (double) n;
  out->contacts = (double) contacts(net, r, all) / (double) n;

  long block = lround(fmax(20.0, o->block / (double) n));
  long rebuild_block = block / 50 > 3 ? block / 50 : 3;
  double step[MAX_REPEATS], fl[MAX_REPEATS], ratio[MAX_REPEATS],
      forces[MAX_REPEATS], forces_all[MAX_REPEATS], check[MAX_REPEATS],
      rebuild[MAX_REPEATS];
  double *f = buf; /* the force timing may overwrite the Gaussians */
  volatile double sink = 0;
  double per = 1e9 / ((double) n * (double) block);
  for (int rep = 0; rep < o->repeats; rep++) {
    double t = cpu_seconds();
    for (long s = 0; s < block; s++)
      if (step_or_report(bd, net, r))
        goto done;
    step[rep] = (cpu_seconds() - t) * per;

    t = cpu_seconds();
    for (long s = 0; s < block; s++)
      for (size_t k = 0; k < 3 * n; k++)
        buf[k] = gsl_ran_gaussian_ziggurat(floor_rng, 1.0);
    fl[rep] = (cpu_seconds() - t) * per;
    sink += buf[3 * n - 1];
    ratio[rep] = step[rep] / fl[rep];

    if (time_forces(net, r, nl, f, block, &forces[rep])
        || time_forces(net, r, all, f, block, &forces_all[rep]))
      goto done;
    forces[rep] *= per;
    forces_all[rep] *= per;
    sink += f[0];

    t = cpu_seconds();
    for (long s = 0; s < block; s++)
      if (shellbd_neighbours_update(nl, r) != SHELLBD_OK)
        goto done;
    check[rep] = (cpu_seconds() - t) * per;

    t = cpu_seconds();
    for (long s = 0; s < rebuild_block; s++) {
      shellbd_neighbours_invalidate(nl);
      if (shellbd_neighbours_update(nl, r) != SHELLBD_OK)
        goto done;
    }
    rebuild[rep] = (cpu_seconds() - t) * 1e9
                   / ((double) n * (double) rebuild_block);
  }
  (void) sink;
  out->step = median(step, o->repeats);
  out->floor = median(fl, o->repeats);
  out->ratio = median(ratio, o->repeats);
  out->forces = median(forces, o->repeats);
  out->forces_all = median(forces_all, o->repeats);
  out->check = median(check, o->repeats);
  out->rebuild = median(rebuild, o->repeats);
  status = 0;
done:
  free(r);
  free(buf);
  shellbd_neighbours_free(nl);
  shellbd_neighbours_free(all);
  shellbd_neighbours_free(twin);
  if (floor_rng != NULL)
    gsl_rng_free(floor_rng);
  shellbd_bd_free(bd);
  return status;
}

static void print_row_csv(FILE *s, const row *w)
{
  fprintf(s,
          "row,%zu,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n",
          w->n, w->rng, w->bonds, w->pairs, w->contacts, w->step, w->floor,
          w->ratio, w->forces, w->forces_all, w->check, w->rebuild,
          w->rebuilds_per_1000);
}

static int measure_mode(const char *path, const options *o)
{
  shellbd_network *net = read_network(path);
  if (net == NULL)
    return 1;
  row rows[MAX_RNGS];
  for (int g = 0; g < o->n_rngs; g++)
    if (measure_rng(net, o->rngs[g], o, &rows[g])) {
      shellbd_network_free(net);
      return 1;
    }
  for (int g = 0; g < o->n_rngs; g++)
    print_row_csv(stdout, &rows[g]);
  shellbd_network_free(net);
  return 0;
}

/* What `shellbd run` holds: the network read from its file, a BD workspace
 * (generator, forces, trial state, neighbour list) and steps taken; prints
 * the peak resident set. */
static int memory_mode(const char *path, double skin)
{
  shellbd_network *net = read_network(path);
  if (net == NULL)
    return 1;
  shellbd_error err = {0};
  shellbd_bd *bd = shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 1, skin, &err);
  if (bd == NULL) {
    fprintf(stderr, "bench_bd: %s\n", err.message);
    shellbd_network_free(net);
    return 1;
  }
  int status = 0;
  for (long s = 0; s < 20 && status == 0; s++)
    status = step_or_report(bd, net, net->r);
  printf("memory,%zu,%ld\n", net->n_beads, maxrss_kb());
  shellbd_bd_free(bd);
  shellbd_network_free(net);
  return status;
}

static int profile_mode(const char *path, const char *rng_name, long steps)
{
  shellbd_network *net = read_network(path);
  if (net == NULL)
    return 1;
  shellbd_error err = {0};
  shellbd_bd *bd = shellbd_bd_alloc(net, rng_name, 1, 0.3, &err);
  if (bd == NULL) {
    fprintf(stderr, "bench_bd: %s\n", err.message);
    shellbd_network_free(net);
    return 1;
  }
  int status = 0;
  for (long s = 0; s < steps && status == 0; s++)
    status = step_or_report(bd, net, net->r);
  printf("profile,%zu,%s,%ld,%.17g\n", net->n_beads, rng_name, steps,
         net->r[0]);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
  return status;
}

/* ------------------------------------------------------------ the driver */

/* Runs this program with args; the lines of its stdout starting with
 * prefix go to lines (up to max, each < 512 chars).  Returns the count, or
 * -1 when the child failed. */
static int run_self(char *const args[], const char *prefix,
                    char lines[][512], int max)
{
  int fd[2];
  if (pipe(fd) != 0)
    return -1;
  pid_t pid = fork();
  if (pid < 0)
    return -1;
  if (pid == 0) {
    close(fd[0]);
    dup2(fd[1], STDOUT_FILENO);
    close(fd[1]);
    execv("/proc/self/exe", args);
    execv(args[0], args);
    _exit(127);
  }
  close(fd[1]);
  FILE *in = fdopen(fd[0], "r");
  int count = 0;
  char line[512];
  while (in != NULL && fgets(line, sizeof line, in) != NULL)
    if (strncmp(line, prefix, strlen(prefix)) == 0 && count < max)
      snprintf(lines[count++], 512, "%s", line);
  if (in != NULL)
    fclose(in);
  int ws;
  if (waitpid(pid, &ws, 0) != pid || !WIFEXITED(ws) || WEXITSTATUS(ws) != 0)
    return -1;
  return count;
}

static int parse_row(const char *line, row *w)
{
  char rng[32];
  int got = sscanf(line,
                   "row,%zu,%31[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf",
                   &w->n, rng, &w->bonds, &w->pairs, &w->contacts, &w->step,
                   &w->floor, &w->ratio, &w->forces, &w->forces_all,
                   &w->check, &w->rebuild, &w->rebuilds_per_1000);
  snprintf(w->rng, sizeof w->rng, "%s", rng);
  w->maxrss_kb = 0;
  return got == 13 ? 0 : -1;
}

/* Runs one child process that must print exactly one line starting with
 * prefix; the line in line (512 chars).  Returns 0 or -1. */
static int run_one(char *const args[], const char *prefix, char line[512])
{
  char lines[1][512];
  if (run_self(args, prefix, lines, 1) != 1)
    return -1;
  memcpy(line, lines[0], 512);
  return 0;
}

static void print_table(const options *o, const row *rows, int n_rows,
                        long empty_kb)
{
  printf("\n%6s %-8s %7s %7s %6s %7s %7s %6s %8s %7s %6s %6s %7s %7s\n",
         "N", "rng", "step", "floor", "step/", "forces", "all", "check",
         "rebuild", "reb per", "pairs", "cont-", "rss", "above");
  printf("%6s %-8s %7s %7s %6s %7s %7s %6s %8s %7s %6s %6s %7s %7s\n", "",
         "", "ns/bs", "ns/bs", "floor", "ns/bs", "ns/bs", "ns/bs", "ns/bead",
         "1000 st", "/bead", "acts", "B/bead", "B/bead");
  for (int k = 0; k < n_rows; k++) {
    const row *w = &rows[k];
    printf("%6zu %-8s %7.1f %7.1f %6.2f %7.1f %7.1f %6.2f %8.1f %7.2f %6.2f "
           "%6.2f %7.0f %7.0f\n",
           w->n, w->rng, w->step, w->floor, w->ratio, w->forces,
           w->forces_all, w->check,
           w->rebuild, w->rebuilds_per_1000, w->pairs, w->contacts,
           1024.0 * (double) w->maxrss_kb / (double) w->n,
           1024.0 * (double) (w->maxrss_kb - empty_kb) / (double) w->n);
  }
  printf("ns/bs: ns per bead-step (median of %d blocks); step/floor: median "
         "of the per-block ratios;\nrss: peak resident set of a process that "
         "reads the network and steps (as shellbd run);\nabove: less an empty "
         "process (%ld kB); forces: as the step (bonded pairs in the bond "
         "pass);\nall: on a list of every pair; pairs, contacts: of that "
         "list (contacts: closer than contact)\n",
         o->repeats, empty_kb);
}

/* The goals of issue 9, from the rows. */
static void print_goals(const options *o, const row *rows, int n_rows,
                        long empty_kb)
{
  printf("\ngoals (issue 9):\n");
  for (int g = 0; g < o->n_rngs; g++) {
    double lo = INFINITY, hi = 0, at1000 = NAN;
    for (int k = 0; k < n_rows; k++) {
      if (strcmp(rows[k].rng, o->rngs[g]) != 0)
        continue;
      lo = fmin(lo, rows[k].step);
      hi = fmax(hi, rows[k].step);
      if (rows[k].n == 1000)
        at1000 = rows[k].ratio;
    }
    if (!isnan(at1000))
      printf("  %-8s step/floor at N = 1000: %.2f (goal <= 2)\n", o->rngs[g],
             at1000);
    printf("  %-8s step max/min over N = %zu..%zu: %.2f (goal <= 1.2)\n",
           o->rngs[g], o->sizes[0], o->sizes[o->n_sizes - 1], hi / lo);
  }
  const row *last = &rows[n_rows - 1];
  printf("  memory at N = %zu: %.0f B/bead above an empty process (goal <= "
         "1024)\n", last->n,
         1024.0 * (double) (last->maxrss_kb - empty_kb) / (double) last->n);
  if (o->n_sizes >= 2) {
    const row *prev = &rows[(o->n_sizes - 2) * o->n_rngs];
    printf("  memory slope between N = %zu and %zu: %.0f B/bead\n", prev->n,
           last->n,
           1024.0 * (double) (last->maxrss_kb - prev->maxrss_kb)
               / ((double) last->n - (double) prev->n));
  }
}

static int write_csv(const options *o, const row *rows, int n_rows,
                     long empty_kb, const double *build_s,
                     const long *build_kb)
{
  FILE *csv = fopen(o->csv, "w");
  if (csv == NULL) {
    fprintf(stderr, "bench_bd: %s: %s\n", o->csv, strerror(errno));
    return 1;
  }
  fprintf(csv, "# bench_bd: shellbd BD step, sigma = 20, kT = %g, dt = %g, "
          "zeta = %g, F = %g, skin = %g, tau_build = %g, settle = %g, %d "
          "repeats of %g bead-steps, process CPU time\n", step_params.kT,
          step_params.dt, step_params.drag, step_params.tension, o->skin,
          o->tau_build, o->settle, o->repeats, o->block);
  fprintf(csv, "N,rng,bonds_per_bead,pairs_per_bead,contacts_per_bead,"
          "step_ns,floor_ns,step_over_floor,forces_ns,forces_all_pairs_ns,"
          "check_ns,"
          "rebuild_ns_per_bead,rebuilds_per_1000_steps,run_maxrss_kB,"
          "empty_maxrss_kB,rss_B_per_bead,rss_above_empty_B_per_bead,"
          "build_s,build_maxrss_kB\n");
  for (int k = 0; k < n_rows; k++) {
    const row *w = &rows[k];
    int size_index = k / o->n_rngs;
    fprintf(csv, "%zu,%s,%.3f,%.3f,%.3f,%.2f,%.2f,%.3f,%.2f,%.2f,%.3f,%.2f,"
            "%.3f,%ld,%ld,%.0f,%.0f,%.2f,%ld\n",
            w->n, w->rng, w->bonds, w->pairs, w->contacts, w->step, w->floor,
            w->ratio, w->forces, w->forces_all, w->check, w->rebuild, w->rebuilds_per_1000,
            w->maxrss_kb, empty_kb,
            1024.0 * (double) w->maxrss_kb / (double) w->n,
            1024.0 * (double) (w->maxrss_kb - empty_kb) / (double) w->n,
            build_s[size_index], build_kb[size_index]);
  }
  if (fclose(csv) != 0) {
    fprintf(stderr, "bench_bd: %s: write failed\n", o->csv);
    return 1;
  }
  printf("wrote %s\n", o->csv);
  return 0;
}

static int driver(const char *self, const options *o)
{
  char rng_list[256] = "", num[5][64];
  for (int g = 0; g < o->n_rngs; g++) {
    if (g > 0)
      strncat(rng_list, ",", sizeof rng_list - strlen(rng_list) - 1);
    strncat(rng_list, o->rngs[g], sizeof rng_list - strlen(rng_list) - 1);
  }
  printf("bench_bd: BD step of shellbd (Eq. 2), sigma = N/R^2 = 20\n"
         "  kT = %g, dt = %g, zeta = %g, F = %g, skin = %g\n"
         "  networks: tau_build = %g (paper: 100), then %g tau of BD at this "
         "kT\n"
         "  generators %s; %d blocks of %g bead-steps after %g bead-steps of "
         "warm-up; process CPU time\n",
         step_params.kT, step_params.dt, step_params.drag,
         step_params.tension, o->skin, o->tau_build, o->settle, rng_list,
         o->repeats, o->block, o->warmup);
  fflush(stdout);
  snprintf(num[0], sizeof num[0], "%d", o->repeats);
  snprintf(num[1], sizeof num[1], "%.17g", o->skin);
  snprintf(num[2], sizeof num[2], "%.17g", o->block);
  snprintf(num[3], sizeof num[3], "%.17g", o->warmup);
  snprintf(num[4], sizeof num[4], "%.17g", step_params.kT);

  char line[512];
  char *empty_args[] = { (char *) self, "--empty", NULL };
  if (run_one(empty_args, "empty,", line) != 0) {
    fprintf(stderr, "bench_bd: the empty process failed\n");
    return 1;
  }
  long empty_kb = strtol(line + 6, NULL, 10);

  row rows[MAX_SIZES * MAX_RNGS];
  double build_s[MAX_SIZES];
  long build_kb[MAX_SIZES];
  int n_rows = 0;
  const char *tmpdir = getenv("TMPDIR");
  if (tmpdir == NULL || tmpdir[0] == '\0')
    tmpdir = "/tmp";
  for (int k = 0; k < o->n_sizes; k++) {
    char path[1024], n_text[32], tau_text[64], settle_text[64];
    snprintf(path, sizeof path, "%s/shellbd-bench-XXXXXX", tmpdir);
    int fd = mkstemp(path);
    if (fd < 0) {
      fprintf(stderr, "bench_bd: %s: %s\n", path, strerror(errno));
      return 1;
    }
    close(fd);
    snprintf(n_text, sizeof n_text, "%zu", o->sizes[k]);
    snprintf(tau_text, sizeof tau_text, "%.17g", o->tau_build);
    snprintf(settle_text, sizeof settle_text, "%.17g", o->settle);
    char *build_args[] = { (char *) self, "--build", n_text, tau_text,
                           settle_text, path, "--kT", num[4], NULL };
    char *memory_args[] = { (char *) self, "--memory", path, "--skin", num[1],
                            NULL };
    char *measure_args[] = { (char *) self, "--measure", path,
                             "--rng", rng_list, "--repeats", num[0],
                             "--skin", num[1], "--block", num[2],
                             "--warmup", num[3], "--kT", num[4], NULL };
    char lines[MAX_RNGS][512];
    long run_kb = 0;
    int got = -1;
    if (run_one(build_args, "build,", line) == 0) {
      sscanf(line, "build,%*[^,],%lf,%ld", &build_s[k], &build_kb[k]);
      if (run_one(memory_args, "memory,", line) == 0) {
        sscanf(line, "memory,%*[^,],%ld", &run_kb);
        got = run_self(measure_args, "row,", lines, MAX_RNGS);
      }
    }
    unlink(path);
    if (got != o->n_rngs) {
      fprintf(stderr, "bench_bd: N = %zu failed\n", o->sizes[k]);
      return 1;
    }
    for (int g = 0; g < got; g++) {
      if (parse_row(lines[g], &rows[n_rows]) != 0) {
        fprintf(stderr, "bench_bd: bad row: %s", lines[g]);
        return 1;
      }
      rows[n_rows++].maxrss_kb = run_kb;
    }
    fprintf(stderr, "bench_bd: N = %zu done (build %.1f s)\n", o->sizes[k],
            build_s[k]);
  }
  print_table(o, rows, n_rows, empty_kb);
  print_goals(o, rows, n_rows, empty_kb);
  return write_csv(o, rows, n_rows, empty_kb, build_s, build_kb);
}

/* ------------------------------------------------------------ options */

static int split_list(char *text, const char *what, int max,
                      const char *items[], int *count)
{
  *count = 0;
  for (char *tok = strtok(text, ","); tok != NULL; tok = strtok(NULL, ",")) {
    if (*count == max) {
      fprintf(stderr, "bench_bd: %s: at most %d entries\n", what, max);
      return 1;
    }
    items[(*count)++] = tok;
  }
  return *count == 0;
}

static int parse_positive(const char *text, const char *what, double *value)
{
  char *end;
  errno = 0;
  *value = strtod(text, &end);
  if (errno != 0 || *end != '\0' || !(*value > 0) || !isfinite(*value)) {
    fprintf(stderr, "bench_bd: %s: expected a positive number, got '%s'\n",
            what, text);
    return 1;
  }
  return 0;
}

static void usage(FILE *s)
{
  fprintf(s,
          "usage: bench_bd [options]\n"
          "  -o FILE            CSV output (default bench_bd.csv)\n"
          "  --sizes LIST       bead counts (default 250,1000,4000,15000)\n"
          "  --rng LIST         generators (default mt19937,taus2)\n"
          "  --repeats R        timed blocks per measurement, odd (default 7)\n"
          "  --block B          bead-steps per block (default 1e6)\n"
          "  --warmup W         bead-steps of warm-up (default 2e6)\n"
          "  --tau-build T      construction time tau_1 (default 10)\n"
          "  --settle S         BD time after the construction (default 2)\n"
          "  --skin S           neighbour skin, a (default 0.3)\n"
          "  --kT T             temperature, f0 a (default 1e-3)\n");
}

int main(int argc, char **argv)
{
  options o = { .n_sizes = 0, .n_rngs = 0, .repeats = 7, .tau_build = 10,
                .settle = 2, .skin = 0.3, .block = 1e6, .warmup = 2e6,
                .csv = "bench_bd.csv" };
  static char sizes_default[] = "250,1000,4000,15000",
              rngs_default[] = "mt19937,taus2";
  char *sizes_text = sizes_default, *rngs_text = rngs_default;

  /* the mode and its positional arguments, then the options */
  const char *mode = argc >= 2 && strncmp(argv[1], "--", 2) == 0
                             && (strcmp(argv[1], "--empty") == 0
                                 || strcmp(argv[1], "--build") == 0
                                 || strcmp(argv[1], "--memory") == 0
                                 || strcmp(argv[1], "--measure") == 0
                                 || strcmp(argv[1], "--profile") == 0)
                         ? argv[1] : NULL;
  int positional = mode == NULL ? 0
                   : strcmp(mode, "--empty") == 0 ? 0
                   : strcmp(mode, "--build") == 0 ? 4
                   : strcmp(mode, "--profile") == 0 ? 3 : 1;
  if (1 + (mode != NULL) + positional > argc) {
    fprintf(stderr, "bench_bd: %s: missing arguments\n", mode);
    return 2;
  }
  char **pos = argv + 2;
  for (int a = 1 + (mode != NULL) + positional; a < argc; a++) {
    const char *opt = argv[a];
    if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
      usage(stdout);
      return 0;
    }
    if (a + 1 >= argc) {
      fprintf(stderr, "bench_bd: %s: missing value\n", opt);
      usage(stderr);
      return 2;
    }
    char *val = argv[++a];
    double v;
    if (strcmp(opt, "-o") == 0) {
      o.csv = val;
    } else if (strcmp(opt, "--sizes") == 0) {
      sizes_text = val;
    } else if (strcmp(opt, "--rng") == 0) {
      rngs_text = val;
    } else if (strcmp(opt, "--repeats") == 0) {
      if (parse_positive(val, opt, &v) || v > MAX_REPEATS)
        return 2;
      o.repeats = (int) v;
    } else if (strcmp(opt, "--block") == 0) {
      if (parse_positive(val, opt, &o.block))
        return 2;
    } else if (strcmp(opt, "--warmup") == 0) {
      if (parse_positive(val, opt, &o.warmup))
        return 2;
    } else if (strcmp(opt, "--tau-build") == 0) {
      if (parse_positive(val, opt, &o.tau_build))
        return 2;
    } else if (strcmp(opt, "--settle") == 0) {
      if (parse_positive(val, opt, &o.settle))
        return 2;
    } else if (strcmp(opt, "--kT") == 0) {
      if (parse_positive(val, opt, &step_params.kT))
        return 2;
    } else if (strcmp(opt, "--skin") == 0) {
      char *end;
      o.skin = strtod(val, &end);
      if (*end != '\0' || !(o.skin >= 0) || !isfinite(o.skin)) {
        fprintf(stderr, "bench_bd: --skin: expected a number >= 0\n");
        return 2;
      }
    } else {
      fprintf(stderr, "bench_bd: unknown option %s\n", opt);
      usage(stderr);
      return 2;
    }
  }
  if (split_list(rngs_text, "--rng", MAX_RNGS, o.rngs, &o.n_rngs)) {
    fprintf(stderr, "bench_bd: --rng: empty list\n");
    return 2;
  }

  if (mode != NULL && strcmp(mode, "--empty") == 0) {
    printf("empty,%ld\n", maxrss_kb());
    return 0;
  }
  if (mode != NULL && strcmp(mode, "--build") == 0) {
    double n, tau, settle;
    if (parse_positive(pos[0], "--build N", &n)
        || parse_positive(pos[1], "--build TAU", &tau)
        || parse_positive(pos[2], "--build SETTLE", &settle))
      return 2;
    return build_mode((size_t) n, tau, settle, pos[3]);
  }
  if (mode != NULL && strcmp(mode, "--memory") == 0)
    return memory_mode(pos[0], o.skin);
  if (mode != NULL && strcmp(mode, "--measure") == 0)
    return measure_mode(pos[0], &o);
  if (mode != NULL && strcmp(mode, "--profile") == 0) {
    double steps;
    if (parse_positive(pos[2], "--profile K", &steps))
      return 2;
    return profile_mode(pos[0], pos[1], (long) steps);
  }

  const char *size_items[MAX_SIZES];
  if (split_list(sizes_text, "--sizes", MAX_SIZES, size_items, &o.n_sizes))
    return 2;
  for (int k = 0; k < o.n_sizes; k++) {
    double v;
    if (parse_positive(size_items[k], "--sizes", &v) || v < 8)
      return 2;
    o.sizes[k] = (size_t) v;
  }
  return driver(argv[0], &o);
}
