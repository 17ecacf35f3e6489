/* bench/bench_bd.c: the cost of one Brownian-dynamics step (docs/performance.md;
 * docs/performance.md).  Built and run by `make bench`, never by
 * `make check`.
 *
 * For shells of N beads at sigma = N / R^2 = 20 (R = sqrt(N / 20)) and for
 * each configuration NAME[:SKIN] (a generator, noise.h, and a skin, a
 * number or auto; default mt19937:0.3, the step before the counter-based noise, and
 * philox4x64-10:auto, the default of new runs) it measures, in one fresh
 * process per N:
 *   step     shellbd_bd_step (Eq. 2: forces, noise, the displacement check)
 *            at kT = 1e-3, dt = 5e-4, zeta = 1, F = 0, after a warm-up;
 *   floor    drawing the 3N Gaussians of one step alone
 *            (shellbd_noise_gaussians, a generator of the same type): the
 *            cost no Euler-Maruyama step can avoid;
 *   speedup  the first configuration's step time over this one's, the
 *            median of per-block ratios of step blocks interleaved across
 *            the configurations (the same run, the same load);
 *   forces   the step's force evaluation alone on a valid neighbour list
 *            (shellbd_forces_merged_compute: bonds with their pairs'
 *            repulsion, the other pairs and the O(N) rebuild check; no
 *            energy);
 *   all      shellbd_forces_compute, the reference, on the same list (the
 *            repulsion of bonded pairs in the pair pass, as before the
 *            merge);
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
#include "shellbd/noise.h"
#include "shellbd/rng.h"
#include "forces_merged.h"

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
  double warm_kT;                 /* the second pass (rebuild-heavy) */
  size_t warm_sizes[MAX_SIZES];
  int n_warm_sizes;
} options;

/* One row of results: one N, one generator. */
typedef struct {
  size_t n;
  char rng[32];
  double bonds, pairs, contacts;  /* per bead */
  double step, floor, ratio, forces, forces_all, check, rebuild; /* ns/bead */
  double speedup;  /* the first configuration's step / this one's */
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

/* One force evaluation at r: by the step's fast path when merged is not
 * NULL, else by the reference on nl. */
static int evaluate(const shellbd_network *net, const double *r,
                    shellbd_forces_merged *merged, shellbd_neighbours *nl,
                    double *f)
{
  return merged != NULL
             ? shellbd_forces_merged_compute(merged, net, r, 0.0, f, NULL)
             : shellbd_forces_compute(net, r, 0.0, nl, f, NULL);
}

/* CPU seconds of block force evaluations at r into *seconds, by the fast
 * path (merged) or the reference on nl (merged NULL); the list, built at an
 * earlier r, is rebuilt first, untimed.  Returns 0, or -1 if an evaluation
 * failed. */
static int time_forces(const shellbd_network *net, const double *r,
                       shellbd_forces_merged *merged, shellbd_neighbours *nl,
                       double *f, long block, double *seconds)
{
  shellbd_neighbours_invalidate(merged != NULL
                                    ? shellbd_forces_merged_neighbours(merged)
                                    : nl);
  if (evaluate(net, r, merged, nl, f) != SHELLBD_OK)
    return -1;
  double t = cpu_seconds();
  for (long s = 0; s < block; s++)
    if (evaluate(net, r, merged, nl, f) != SHELLBD_OK)
      return -1;
  *seconds = cpu_seconds() - t;
  return 0;
}

/* A configuration NAME[:SKIN]: the generator into name, the skin (a
 * number, auto, or absent: the --skin default) into *skin. */
static int parse_config(const char *config, double default_skin,
                        char name[32], double *skin)
{
  const char *colon = strchr(config, ':');
  size_t len = colon != NULL ? (size_t) (colon - config) : strlen(config);
  if (len == 0 || len >= 32)
    return -1;
  memcpy(name, config, len);
  name[len] = '\0';
  *skin = default_skin;
  if (colon == NULL)
    return 0;
  if (strcmp(colon + 1, "auto") == 0) {
    *skin = shellbd_bd_skin_auto(step_params.dt, step_params.kT,
                                 step_params.drag);
    return 0;
  }
  char *end;
  *skin = strtod(colon + 1, &end);
  return *end == '\0' && *skin >= 0 && isfinite(*skin) ? 0 : -1;
}

/* The measurements for one configuration; fills *out. */
static int measure_rng(const shellbd_network *net, const char *config,
                       const options *o, row *out)
{
  size_t n = net->n_beads;
  shellbd_error err = {0};
  char rng_name[32];
  double skin;
  if (parse_config(config, o->skin, rng_name, &skin) != 0) {
    fprintf(stderr, "bench_bd: --rng: bad configuration '%s'\n", config);
    return 1;
  }
  shellbd_bd *bd = shellbd_bd_alloc(net, rng_name, 1, skin, &err);
  shellbd_noise *floor_rng = shellbd_noise_alloc(rng_name, 2, &err);
  shellbd_neighbours *twin = shellbd_forces_neighbours_alloc(net, skin, NULL);
  shellbd_forces_merged *merged = shellbd_forces_merged_alloc(net, skin, &err);
  shellbd_neighbours *all = shellbd_forces_neighbours_alloc(net, skin, NULL);
  double *r = malloc(3 * n * sizeof *r), *buf = malloc(3 * n * sizeof *buf);
  int status = 1;
  shellbd_neighbours *nl =
      merged != NULL ? shellbd_forces_merged_neighbours(merged) : NULL;
  if (bd == NULL || floor_rng == NULL || twin == NULL || merged == NULL
      || all == NULL || r == NULL || buf == NULL) {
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
  snprintf(out->rng, sizeof out->rng, "%s", config);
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
      shellbd_noise_gaussians(floor_rng, 0, (uint64_t) s, n, buf);
    fl[rep] = (cpu_seconds() - t) * per;
    sink += buf[3 * n - 1];
    ratio[rep] = step[rep] / fl[rep];

    if (time_forces(net, r, merged, NULL, f, block, &forces[rep])
        || time_forces(net, r, NULL, all, f, block, &forces_all[rep]))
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
  shellbd_forces_merged_free(merged);
  shellbd_neighbours_free(all);
  shellbd_neighbours_free(twin);
  shellbd_noise_free(floor_rng);
  shellbd_bd_free(bd);
  return status;
}

/* Step blocks of every configuration interleaved, rep after rep: each
 * row's speedup is the median over blocks of the first configuration's
 * time over its own. */
static int measure_speedups(const shellbd_network *net, const options *o,
                            row *rows)
{
  size_t n = net->n_beads;
  shellbd_bd *bd[MAX_RNGS] = { NULL };
  double *r[MAX_RNGS] = { NULL };
  double t_step[MAX_RNGS][MAX_REPEATS];
  int status = 1;
  for (int g = 0; g < o->n_rngs; g++) {
    char name[32];
    double skin;
    shellbd_error err = {0};
    if (parse_config(o->rngs[g], o->skin, name, &skin) != 0
        || (bd[g] = shellbd_bd_alloc(net, name, 1, skin, &err)) == NULL
        || (r[g] = malloc(3 * n * sizeof *r[g])) == NULL) {
      fprintf(stderr, "bench_bd: %s: setup failed\n", o->rngs[g]);
      goto done;
    }
    memcpy(r[g], net->r, 3 * n * sizeof *r[g]);
    for (long s = 0; s < 200; s++) /* the list built, caches warm */
      if (step_or_report(bd[g], net, r[g]))
        goto done;
  }
  long block = lround(fmax(20.0, o->block / (double) n));
  for (int rep = 0; rep < o->repeats; rep++)
    for (int g = 0; g < o->n_rngs; g++) {
      double t = cpu_seconds();
      for (long s = 0; s < block; s++)
        if (step_or_report(bd[g], net, r[g]))
          goto done;
      t_step[g][rep] = cpu_seconds() - t;
    }
  for (int g = 0; g < o->n_rngs; g++) {
    double ratio[MAX_REPEATS];
    for (int rep = 0; rep < o->repeats; rep++)
      ratio[rep] = t_step[0][rep] / t_step[g][rep];
    rows[g].speedup = median(ratio, o->repeats);
  }
  status = 0;
done:
  for (int g = 0; g < o->n_rngs; g++) {
    shellbd_bd_free(bd[g]);
    free(r[g]);
  }
  return status;
}

static void print_row_csv(FILE *s, const row *w)
{
  fprintf(s,
          "row,%zu,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
          "%.4f\n",
          w->n, w->rng, w->bonds, w->pairs, w->contacts, w->step, w->floor,
          w->ratio, w->forces, w->forces_all, w->check, w->rebuild,
          w->rebuilds_per_1000, w->speedup);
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
  if (measure_speedups(net, o, rows)) {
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
                   "row,%zu,%31[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf",
                   &w->n, rng, &w->bonds, &w->pairs, &w->contacts, &w->step,
                   &w->floor, &w->ratio, &w->forces, &w->forces_all,
                   &w->check, &w->rebuild, &w->rebuilds_per_1000, &w->speedup);
  snprintf(w->rng, sizeof w->rng, "%s", rng);
  w->maxrss_kb = 0;
  return got == 14 ? 0 : -1;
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
                        long empty_kb, double kT)
{
  printf("\nkT = %g:\n%6s %-20s %7s %7s %6s %7s %7s %7s %6s %8s %7s %6s %6s "
         "%7s %7s\n", kT,
         "N", "rng:skin", "step", "floor", "step/", "speed-", "forces", "all",
         "check", "rebuild", "reb per", "pairs", "cont-", "rss", "above");
  printf("%6s %-20s %7s %7s %6s %7s %7s %7s %6s %8s %7s %6s %6s %7s %7s\n", "",
         "", "ns/bs", "ns/bs", "floor", "up", "ns/bs", "ns/bs", "ns/bs",
         "ns/bead", "1000 st", "/bead", "acts", "B/bead", "B/bead");
  for (int k = 0; k < n_rows; k++) {
    const row *w = &rows[k];
    printf("%6zu %-20s %7.1f %7.1f %6.2f %7.2f %7.1f %7.1f %6.2f %8.1f %7.2f "
           "%6.2f %6.2f %7.0f %7.0f\n",
           w->n, w->rng, w->step, w->floor, w->ratio, w->speedup, w->forces,
           w->forces_all, w->check,
           w->rebuild, w->rebuilds_per_1000, w->pairs, w->contacts,
           1024.0 * (double) w->maxrss_kb / (double) w->n,
           1024.0 * (double) (w->maxrss_kb - empty_kb) / (double) w->n);
  }
  printf("ns/bs: ns per bead-step (median of %d blocks); step/floor: median "
         "of the per-block ratios;\nspeedup: %s's step over this one's, "
         "median of interleaved blocks (same run);\nrss: peak resident set "
         "of a process that reads the network and steps (as shellbd run);\n"
         "above: less an empty process (%ld kB); forces: as the step (bonded "
         "pairs in the bond pass);\nall: on a list of every pair; pairs, "
         "contacts: of that list (contacts: closer than contact)\n",
         o->repeats, o->rngs[0], empty_kb);
}

static const row *find_row(const row *rows, int n_rows, size_t n,
                           const char *config)
{
  for (int k = 0; k < n_rows; k++)
    if (rows[k].n == n && strcmp(rows[k].rng, config) == 0)
      return &rows[k];
  return NULL;
}

/* The goals of docs/performance.md (the BD step's cost, the counter-based
 * noise's), from the rows. */
static void print_goals(const options *o, const row *rows, int n_rows,
                        long empty_kb, const row *warm, int n_warm)
{
  printf("\ngoals (docs/performance.md; the first configuration, %s, is "
         "the step before the counter-based noise):\n", o->rngs[0]);
  for (int g = 0; g < o->n_rngs; g++) {
    double lo = INFINITY, hi = 0;
    for (int k = 0; k < n_rows; k++) {
      if (strcmp(rows[k].rng, o->rngs[g]) != 0)
        continue;
      lo = fmin(lo, rows[k].step);
      hi = fmax(hi, rows[k].step);
    }
    const row *w = find_row(rows, n_rows, 1000, o->rngs[g]);
    if (w != NULL) {
      printf("  %-20s kT = %g, N = 1000: step %.1f ns/bs (goal <= 30), "
             "step/floor %.2f, floor %.1f ns/bs\n", o->rngs[g], step_params.kT,
             w->step, w->ratio, w->floor);
      if (g > 0)
        printf("  %-20s kT = %g, N = 1000: %.2f x faster than %s (goal >= "
               "2.4)\n", o->rngs[g], step_params.kT, w->speedup, o->rngs[0]);
    }
    printf("  %-20s step max/min over N = %zu..%zu: %.2f (goal <= 1.2)\n",
           o->rngs[g], o->sizes[0], o->sizes[o->n_sizes - 1], hi / lo);
  }
  for (int k = 0; k < n_warm; k++)
    if (strcmp(warm[k].rng, o->rngs[0]) != 0)
      printf("  %-20s kT = %g, N = %zu: %.2f x faster than %s (goal >= 1.5)"
             "\n", warm[k].rng, o->warm_kT, warm[k].n, warm[k].speedup,
             o->rngs[0]);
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

static void csv_rows(FILE *csv, const options *o, const row *rows,
                     int n_rows, long empty_kb, const double *build_s,
                     const long *build_kb, double kT)
{
  for (int k = 0; k < n_rows; k++) {
    const row *w = &rows[k];
    int size_index = k / o->n_rngs;
    fprintf(csv, "%g,%zu,%s,%.3f,%.3f,%.3f,%.2f,%.2f,%.3f,%.4f,%.2f,%.2f,%.3f,"
            "%.2f,%.3f,%ld,%ld,%.0f,%.0f,%.2f,%ld\n",
            kT, w->n, w->rng, w->bonds, w->pairs, w->contacts, w->step,
            w->floor, w->ratio, w->speedup, w->forces, w->forces_all, w->check,
            w->rebuild, w->rebuilds_per_1000, w->maxrss_kb, empty_kb,
            1024.0 * (double) w->maxrss_kb / (double) w->n,
            1024.0 * (double) (w->maxrss_kb - empty_kb) / (double) w->n,
            build_s[size_index], build_kb[size_index]);
  }
}

static int write_csv(const options *o, const row *rows, int n_rows,
                     long empty_kb, const double *build_s,
                     const long *build_kb, const row *warm, int n_warm,
                     const double *warm_build_s, const long *warm_build_kb)
{
  FILE *csv = fopen(o->csv, "w");
  if (csv == NULL) {
    fprintf(stderr, "bench_bd: %s: %s\n", o->csv, strerror(errno));
    return 1;
  }
  fprintf(csv, "# bench_bd: shellbd BD step, sigma = 20, kT = %g (and %g), "
          "dt = %g, zeta = %g, F = %g, default skin = %g, tau_build = %g, "
          "settle = %g, %d repeats of %g bead-steps, process CPU time; "
          "speedup relative to %s\n", step_params.kT, o->warm_kT,
          step_params.dt, step_params.drag, step_params.tension, o->skin,
          o->tau_build, o->settle, o->repeats, o->block, o->rngs[0]);
  fprintf(csv, "kT,N,rng,bonds_per_bead,pairs_per_bead,contacts_per_bead,"
          "step_ns,floor_ns,step_over_floor,speedup,forces_ns,"
          "forces_all_pairs_ns,check_ns,"
          "rebuild_ns_per_bead,rebuilds_per_1000_steps,run_maxrss_kB,"
          "empty_maxrss_kB,rss_B_per_bead,rss_above_empty_B_per_bead,"
          "build_s,build_maxrss_kB\n");
  csv_rows(csv, o, rows, n_rows, empty_kb, build_s, build_kb, step_params.kT);
  csv_rows(csv, o, warm, n_warm, empty_kb, warm_build_s, warm_build_kb,
           o->warm_kT);
  if (fclose(csv) != 0) {
    fprintf(stderr, "bench_bd: %s: write failed\n", o->csv);
    return 1;
  }
  printf("wrote %s\n", o->csv);
  return 0;
}

/* Builds, measures the memory of and measures every size at kT (one
 * process each); appends the rows.  Returns 0 or 1. */
static int run_sizes(const char *self, const options *o, const size_t *sizes,
                     int n_sizes, double kT, const char *rng_list, row *rows,
                     int *n_rows, double *build_s, long *build_kb)
{
  char num[5][64];
  snprintf(num[0], sizeof num[0], "%d", o->repeats);
  snprintf(num[1], sizeof num[1], "%.17g", o->skin);
  snprintf(num[2], sizeof num[2], "%.17g", o->block);
  snprintf(num[3], sizeof num[3], "%.17g", o->warmup);
  snprintf(num[4], sizeof num[4], "%.17g", kT);
  char line[512];
  const char *tmpdir = getenv("TMPDIR");
  if (tmpdir == NULL || tmpdir[0] == '\0')
    tmpdir = "/tmp";
  for (int k = 0; k < n_sizes; k++) {
    char path[1024], n_text[32], tau_text[64], settle_text[64];
    snprintf(path, sizeof path, "%s/shellbd-bench-XXXXXX", tmpdir);
    int fd = mkstemp(path);
    if (fd < 0) {
      fprintf(stderr, "bench_bd: %s: %s\n", path, strerror(errno));
      return 1;
    }
    close(fd);
    snprintf(n_text, sizeof n_text, "%zu", sizes[k]);
    snprintf(tau_text, sizeof tau_text, "%.17g", o->tau_build);
    snprintf(settle_text, sizeof settle_text, "%.17g", o->settle);
    char *build_args[] = { (char *) self, "--build", n_text, tau_text,
                           settle_text, path, "--kT", num[4], NULL };
    char *memory_args[] = { (char *) self, "--memory", path, "--skin", num[1],
                            NULL };
    char *measure_args[] = { (char *) self, "--measure", path,
                             "--rng", (char *) rng_list, "--repeats", num[0],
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
      fprintf(stderr, "bench_bd: N = %zu, kT = %g failed\n", sizes[k], kT);
      return 1;
    }
    for (int g = 0; g < got; g++) {
      if (parse_row(lines[g], &rows[*n_rows]) != 0) {
        fprintf(stderr, "bench_bd: bad row: %s", lines[g]);
        return 1;
      }
      rows[(*n_rows)++].maxrss_kb = run_kb;
    }
    fprintf(stderr, "bench_bd: N = %zu, kT = %g done (build %.1f s)\n",
            sizes[k], kT, build_s[k]);
  }
  return 0;
}

static int driver(const char *self, const options *o)
{
  char rng_list[256] = "";
  for (int g = 0; g < o->n_rngs; g++) {
    if (g > 0)
      strncat(rng_list, ",", sizeof rng_list - strlen(rng_list) - 1);
    strncat(rng_list, o->rngs[g], sizeof rng_list - strlen(rng_list) - 1);
  }
  printf("bench_bd: BD step of shellbd (Eq. 2), sigma = N/R^2 = 20\n"
         "  kT = %g (sizes %zu..%zu) and %g (warm sizes), dt = %g, zeta = %g,"
         " F = %g, default skin = %g\n"
         "  networks: tau_build = %g (paper: 100), then %g tau of BD at the "
         "kT\n"
         "  configurations %s; %d blocks of %g bead-steps after %g bead-steps "
         "of warm-up; process CPU time\n",
         step_params.kT, o->sizes[0], o->sizes[o->n_sizes - 1], o->warm_kT,
         step_params.dt, step_params.drag, step_params.tension, o->skin,
         o->tau_build, o->settle, rng_list, o->repeats, o->block, o->warmup);
  fflush(stdout);
  char line[512];
  char *empty_args[] = { (char *) self, "--empty", NULL };
  if (run_one(empty_args, "empty,", line) != 0) {
    fprintf(stderr, "bench_bd: the empty process failed\n");
    return 1;
  }
  long empty_kb = strtol(line + 6, NULL, 10);

  static row rows[MAX_SIZES * MAX_RNGS], warm[MAX_SIZES * MAX_RNGS];
  double build_s[MAX_SIZES], warm_build_s[MAX_SIZES];
  long build_kb[MAX_SIZES], warm_build_kb[MAX_SIZES];
  int n_rows = 0, n_warm = 0;
  if (run_sizes(self, o, o->sizes, o->n_sizes, step_params.kT, rng_list, rows,
                &n_rows, build_s, build_kb)
      || run_sizes(self, o, o->warm_sizes, o->n_warm_sizes, o->warm_kT,
                   rng_list, warm, &n_warm, warm_build_s, warm_build_kb))
    return 1;
  print_table(o, rows, n_rows, empty_kb, step_params.kT);
  if (n_warm > 0)
    print_table(o, warm, n_warm, empty_kb, o->warm_kT);
  print_goals(o, rows, n_rows, empty_kb, warm, n_warm);
  return write_csv(o, rows, n_rows, empty_kb, build_s, build_kb, warm, n_warm,
                   warm_build_s, warm_build_kb);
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
          "  --rng LIST         configurations NAME[:SKIN], SKIN a number or auto\n"
          "                     (default mt19937:0.3,philox4x64-10:auto; the\n"
          "                     first is the baseline of the speedups)\n"
          "  --warm-kT T        kT of the second pass (default 1)\n"
          "  --warm-sizes LIST  its bead counts (default 1000)\n"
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
                .csv = "bench_bd.csv", .warm_kT = 1.0 };
  static char sizes_default[] = "250,1000,4000,15000",
              rngs_default[] = "mt19937:0.3,philox4x64-10:auto",
              warm_default[] = "1000";
  char *sizes_text = sizes_default, *rngs_text = rngs_default,
       *warm_text = warm_default;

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
    } else if (strcmp(opt, "--warm-sizes") == 0) {
      warm_text = val;
    } else if (strcmp(opt, "--warm-kT") == 0) {
      if (parse_positive(val, opt, &o.warm_kT))
        return 2;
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
  if (split_list(warm_text, "--warm-sizes", MAX_SIZES, size_items,
                 &o.n_warm_sizes))
    return 2;
  for (int k = 0; k < o.n_warm_sizes; k++) {
    double v;
    if (parse_positive(size_items[k], "--warm-sizes", &v) || v < 8)
      return 2;
    o.warm_sizes[k] = (size_t) v;
  }
  return driver(argv[0], &o);
}
