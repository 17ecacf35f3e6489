/* verify/nucleus_compare.c: Fig. 4B at zero temperature, the filled shell
 * (the nucleus model) against the empty shell of the same construction,
 * over several nuclei (verification item 12; the T = 0 analogue of
 * verify/nucleus_fig4.sh).
 *
 * Fig. 4B's two statements: "the tethered cross-linked polymer interior
 * markedly stiffens the small-tension response", and beyond l1 "the
 * stiffness is dominated by the properties of the exterior polymer shell,
 * as shown by the similar slopes for large tensions".  At T = 0 each is a
 * ratio of secants of the tension-extension curve, filled over empty:
 *     k_small = (F_s - 0) / (L(F_s) - L(0)),
 *     k_large = (F_b - F_a) / (L(F_b) - L(F_a)),
 * L = max x - min x of the shell beads, each L(F) the steady state of the
 * gradient flow of Eq. 2 at tension F reached from the built network (as
 * the paper's protocol starts every tension from the built shell), by
 * shellbd_zerot_steady_state with the minimiser's descent (zerot.h: the
 * flow does not finish on paper-size nuclei in a session; nucleus_t0.c).
 * F_s = 1 f0 lies in the first regime (the empty z = 4 shell's F1* is a
 * few f0), F_a = 30 and F_b = 50 f0 in the second, as the default ramp of
 * this program's first version, whose Euler flow this replaces.
 *
 * Nuclei: the nucleus of each preset (build.h, polymer.h defaults: N =
 * 1000, R = 7.1, z = 4, N_p = 552) from the seeds
 * shellbd_seed_derive(1, "nucleus-compare/<preset>/nucleus=<k>"), and the
 * empty shell from the same shell parameters (the same placement draws: a
 * nucleus without polymer is that shell bit for bit, tests/check_polymer.c).
 * Full tier: 5 nuclei per preset at the paper's size; fast tier: 3 nuclei
 * of 120 shell beads (R = 2.45, sigma = 20) and 40 polymer beads, paper
 * preset only (a test of the program: its verdicts say nothing about the
 * paper's nuclei).
 *
 * Each ratio's CI: the 95 % t interval of the mean over nuclei of the
 * logarithm of the per-nucleus ratio (a ratio is positive, its log is
 * closer to normal), mapped back by exp; measured: exp of that mean (the
 * geometric mean ratio).  Margins, fixed before the data:
 *   small-tension ratio >= 1.5   ("markedly stiffer": at least 1.5 times,
 *                                 as nucleus_t0.c's Hessian k1 check);
 *   large-tension ratio in [0.8, 1.25]  ("similar slopes": within a
 *                                 quarter either way, symmetric in log).
 *
 * Resumable (a paper-size curve takes minutes to tens of minutes): with
 * SHELLBD_VERIFY_WORK set, each finished curve is kept in
 * WORK/nucleus_compare/ (workdir.h: plan.txt, then one
 * result-<preset>-n<k>-<empty|filled>.csv per curve with L at the four
 * tensions in %.17g), a later run reads it instead of computing it again,
 * and verify/partial.sh archives the directory.  SHELLBD_VERIFY_PRESETS
 * (default: both in the full tier, paper in the fast one) picks the
 * presets, so that two processes can run one each. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_cdf.h>

#include "shellbd.h"
#include "shellbd/zerot.h"
#include "verify.h"
#include "workdir.h"

enum { N_TENSIONS = 4, MAX_NUCLEI = 8 };
/* 0, F_s, F_a, F_b (f0) */
static const double tensions[N_TENSIONS] = { 0, 1, 30, 50 };

/* L(F) at each tension, each from the built state; SHELLBD_OK or the
 * solver's status with err set. */
static int curve(const shellbd_network *net, double *L, long *steps,
                 shellbd_error *err)
{
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  p.descent = SHELLBD_ZEROT_DESCENT_MINIMIZE;
  size_t dim = 3 * net->n_beads;
  shellbd_zerot *z = shellbd_zerot_alloc(net, &p, err);
  double *r = malloc(dim * sizeof *r);
  int status = SHELLBD_ENOMEM;
  if (z == NULL || r == NULL) {
    if (z != NULL)
      shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
    goto done;
  }
  *steps = 0;
  for (int k = 0; k < N_TENSIONS; k++) {
    memcpy(r, net->r, dim * sizeof *r);
    shellbd_zerot_stats stats;
    status = shellbd_zerot_steady_state(z, net, r, tensions[k], &stats, err);
    if (status != SHELLBD_OK)
      goto done;
    *steps += stats.min_steps;
    shellbd_observables obs;
    if ((status = shellbd_observe(net, r, &obs)) != SHELLBD_OK) {
      shellbd_error_set(err, status, "observe");
      goto done;
    }
    L[k] = obs.extension;
  }
  status = SHELLBD_OK;
done:
  free(r);
  shellbd_zerot_free(z);
  return status;
}

/* What every curve of this run computes (workdir.h): a result is reused
 * only by a run with the same plan. */
static int write_plan(char *buf, size_t size, int full)
{
  shellbd_zerot_params p;
  shellbd_zerot_params_default(&p);
  FILE *f = fmemopen(buf, size, "w");
  if (f == NULL)
    return -1;
  fprintf(f, "# nucleus_compare work directory (verify/nucleus_compare.c): "
          "one result file per curve, L(F) of a nucleus or its empty shell\n"
          "format = 1\ntier = %s\nnuclei = %d\n"
          "seed = derive(1, \"nucleus-compare/<preset>/nucleus=<k>\")\n"
          "tensions = %.17g,%.17g,%.17g,%.17g\n", full ? "full" : "fast",
          full ? 5 : 3, tensions[0], tensions[1], tensions[2], tensions[3]);
  int bad = fprintf(f, "zerot.drag = %.17g\nzerot.force_tol = %.17g\n"
                    "zerot.skin = %.17g\nzerot.max_move = %.17g\n"
                    "zerot.max_minimize = %ld\nzerot.descent = %d\n",
                    p.drag, p.force_tol, p.skin, p.max_move, p.max_minimize,
                    SHELLBD_ZEROT_DESCENT_MINIMIZE) < 0;
  if (fclose(f) != 0)
    bad = 1;
  return bad ? -1 : 0;
}

static void result_path(char *path, size_t size, const char *work,
                        const char *preset, int k, int filled)
{
  snprintf(path, size, "%s/result-%s-n%d-%s.csv", work, preset, k,
           filled ? "filled" : "empty");
}

/* A finished curve: 1 read into L and steps, 0 absent, -1 bad (msg). */
static int read_curve(const char *path, unsigned long seed, double *L,
                      long *steps, char *msg, size_t size)
{
  FILE *f = fopen(path, "r");
  if (f == NULL) {
    if (errno == ENOENT)
      return 0;
    snprintf(msg, size, "%s: cannot read: %s", path, strerror(errno));
    return -1;
  }
  char line[1024];
  int lineno = 0, bad = 0, have_L = 0, have_steps = 0, have_seed = 0;
  const char *field = "";
  while (!bad && fgets(line, sizeof line, f) != NULL) {
    lineno++;
    if (line[0] == '#')
      continue;
    char *sp = strchr(line, ','), *end;
    if (sp == NULL || strchr(line, '\n') == NULL) {
      bad = 1;
      field = "not a key,value line";
      break;
    }
    *sp = '\0';
    field = line;
    if (strcmp(line, "format") == 0)
      bad = strcmp(sp + 1, "1\n") != 0;
    else if (strcmp(line, "seed") == 0) {
      bad = have_seed++ || strtoul(sp + 1, &end, 10) != seed || *end != '\n';
    } else if (strcmp(line, "cpu") == 0) {
      strtod(sp + 1, &end);
      bad = end == sp + 1 || *end != '\n';
    } else if (strcmp(line, "minimiser_steps") == 0) {
      double v = 0;
      bad = have_steps++ || verify_workdir_get_values(sp + 1, 1, &v, NULL)
            != 0;
      *steps = (long) v;
    } else if (strcmp(line, "L") == 0)
      bad = have_L++
            || verify_workdir_get_values(sp + 1, N_TENSIONS, L, NULL) != 0;
    else
      bad = 1;
  }
  if ((ferror(f) | (fclose(f) != 0)) && !bad) {
    bad = 1;
    field = "read error";
  }
  if (!bad && !(have_L && have_steps && have_seed)) {
    bad = 1;
    field = !have_seed ? "seed" : !have_L ? "L" : "minimiser_steps";
  }
  if (bad) {
    snprintf(msg, size, "%s:%d: %.40s: not a result of this curve (remove "
             "the file to compute it again)", path, lineno, field);
    return -1;
  }
  return 1;
}

static int write_curve(const char *path, unsigned long seed, const double *L,
                       long steps, double cpu, char *msg, size_t size)
{
  char tmp[1200];
  FILE *f = verify_workdir_create(path, tmp, sizeof tmp, msg, size);
  if (f == NULL)
    return -1;
  double s = (double) steps;
  fprintf(f, "# nucleus_compare curve (verify/nucleus_compare.c)\nformat,1\n"
          "seed,%lu\ncpu,%.17g\n", seed, cpu);
  verify_workdir_put_values(f, "minimiser_steps", &s, 1);
  verify_workdir_put_values(f, "L", L, N_TENSIONS);
  return verify_workdir_commit(f, tmp, path, msg, size);
}

/* exp of the mean of log x over n values, and exp of its 95 % t interval;
 * NAN bounds below 2 values or for a value <= 0. */
static void log_t_interval(const double *x, int n, double *mean, double *lo,
                           double *hi)
{
  double m = 0, v = 0;
  int ok = n >= 1;
  for (int i = 0; i < n; i++) {
    ok = ok && x[i] > 0 && isfinite(x[i]);
    m += log(x[i]) / n;
  }
  *mean = ok ? exp(m) : NAN;
  *lo = *hi = NAN;
  if (!ok || n < 2)
    return;
  for (int i = 0; i < n; i++)
    v += (log(x[i]) - m) * (log(x[i]) - m) / (n - 1);
  double q = gsl_cdf_tdist_Pinv(0.975, n - 1);
  *lo = exp(m - q * sqrt(v / n));
  *hi = exp(m + q * sqrt(v / n));
}

int main(void)
{
  verify_run *run = verify_begin("nucleus_compare");
  if (run == NULL)
    return 1;
  int full = verify_tier_get() == VERIFY_TIER_FULL;
  static const int presets[] = { SHELLBD_PRESET_PAPER,
                                 SHELLBD_PRESET_AUTHORS_CODE };
  const int n_nuclei = full ? 5 : 3;
  /* SHELLBD_VERIFY_PRESETS: the presets to run (words), by default both
   * in the full tier and the paper preset in the fast one */
  const char *chosen = getenv("SHELLBD_VERIFY_PRESETS");
  if (chosen == NULL || !*chosen)
    chosen = full ? "paper authors-code" : "paper";
  /* the work directory (header): kept curves */
  char work[900] = "", plan[2048], msg[1400];
  const char *wenv = getenv("SHELLBD_VERIFY_WORK");
  if (wenv != NULL && *wenv) {
    snprintf(work, sizeof work, "%s/nucleus_compare", wenv);
    if (write_plan(plan, sizeof plan, full) != 0) {
      verify_error(run, "nucleus-compare-work", "12", "cannot make the "
                   "plan text");
      return verify_end(run);
    }
    if (verify_workdir_open(work, plan, msg, sizeof msg) != 0) {
      verify_error(run, "nucleus-compare-work", "12", msg);
      return verify_end(run);
    }
  }
  for (int q = 0; q < 2; q++) {
    int preset = presets[q];
    const char *name = shellbd_preset_name(preset);
    size_t len = strlen(name);
    const char *hit = chosen;
    while ((hit = strstr(hit, name)) != NULL
           && !((hit == chosen || hit[-1] == ' ')
                && (hit[len] == '\0' || hit[len] == ' ')))
      hit += len;
    if (hit == NULL)
      continue;
    double small[MAX_NUCLEI], large[MAX_NUCLEI];
    int done = 0;
    for (int k = 0; k < n_nuclei; k++) {
      shellbd_polymer_params np;
      shellbd_nucleus_params_default(&np, preset);
      np.shell.mixing = shellbd_preset_mixing(preset);
      char key[96];
      snprintf(key, sizeof key, "nucleus-compare/%s/nucleus=%d", name, k);
      np.shell.seed = shellbd_seed_derive(1, key);
      if (!full) {
        /* a small nucleus at the paper's density sigma = 20: 120 shell
         * beads, 40 polymer beads (about the paper's polymer volume
         * fraction), 4 cross-links and 4 tethers; it tests the program,
         * not the claim (too few polymer beads to stiffen anything) */
        np.shell.beads = 120;
        np.shell.radius = sqrt(120.0 / 20.0);
        np.beads = 40;
        np.crosslinks = 4;
        np.tethers = 4;
        np.tether_margin = 1;
      }
      double L[2][N_TENSIONS];
      long steps[2] = { 0, 0 };
      int ok = 1;
      for (int filled = 0; filled < 2 && ok; filled++) {
        char id[96], path[1100];
        snprintf(id, sizeof id, "nucleus-compare-%s-%d-%s", name, k,
                 filled ? "filled" : "empty");
        int got = 0;
        if (work[0]) {
          result_path(path, sizeof path, work, name, k, filled);
          got = read_curve(path, np.shell.seed, L[filled], &steps[filled],
                           msg, sizeof msg);
          if (got < 0) {
            verify_error(run, id, "12", msg);
            ok = 0;
            break;
          }
        }
        if (got == 1)
          continue;
        double t0 = (double) clock() / CLOCKS_PER_SEC;
        shellbd_network *net = NULL;
        shellbd_error err = { 0 };
        int status = filled ? shellbd_build_nucleus(&np, &net, &err)
                            : shellbd_build_shell(&np.shell, &net, &err);
        if (status == SHELLBD_OK)
          status = curve(net, L[filled], &steps[filled], &err);
        shellbd_network_free(net);
        if (status != SHELLBD_OK) {
          verify_error(run, id, "12", err.message[0] ? err.message
                                                     : shellbd_strerror(status));
          ok = 0;
          break;
        }
        double cpu = (double) clock() / CLOCKS_PER_SEC - t0;
        if (work[0]) {
          if (write_curve(path, np.shell.seed, L[filled], steps[filled], cpu,
                          msg, sizeof msg) != 0) {
            verify_error(run, id, "12", msg);
            ok = 0;
            break;
          }
          printf("INFO %s nucleus %d %s: curve done, %.1f CPU s\n", name, k,
                 filled ? "filled" : "empty", cpu);
          fflush(stdout);
        }
      }
      if (!ok)
        continue;
      double ks[2], kl[2];
      for (int filled = 0; filled < 2; filled++) {
        ks[filled] = (tensions[1] - tensions[0])
                     / (L[filled][1] - L[filled][0]);
        kl[filled] = (tensions[3] - tensions[2])
                     / (L[filled][3] - L[filled][2]);
      }
      small[done] = ks[1] / ks[0];
      large[done] = kl[1] / kl[0];
      verify_info(run, "%s nucleus %d (seed %lu, %zu + %zu beads): L at F "
                  "= 0, 1, 30, 50: empty %.6f %.6f %.6f %.6f, filled %.6f "
                  "%.6f %.6f %.6f a; secant 0..1 empty %.4g, filled %.4g "
                  "f0/a (ratio %.4g); 30..50 empty %.4g, filled %.4g f0/a "
                  "(ratio %.4g); minimiser steps %ld, %ld", name, k,
                  np.shell.seed, np.shell.beads, np.beads, L[0][0], L[0][1],
                  L[0][2], L[0][3], L[1][0], L[1][1], L[1][2], L[1][3],
                  ks[0], ks[1], small[done], kl[0], kl[1], large[done],
                  steps[0], steps[1]);
      done++;
    }
    if (done == 0)
      continue;
    char method[320], ci_method[160];
    snprintf(method, sizeof method,
             "%d nuclei (%s preset; seeds derived from 1) and the same "
             "shells empty; each L(F) the T = 0 steady state from the built "
             "state (shellbd_zerot_steady_state, descent minimize); "
             "per-nucleus secant ratio filled / empty", done, name);
    snprintf(ci_method, sizeof ci_method, "95 %% t interval over %d nuclei "
             "of the mean log ratio, mapped by exp", done);
    /* Fig. 4B's two statements, their margins fixed here (header) */
    const struct {
      const char *part, *claim, *source, *reason;
      double paper, low, high;
      const double *ratios;
    } claims[] = {
      { "small", "the filled shell's secant over F = 0..1 f0 is markedly "
        "higher than the empty shell's (Fig. 4B, first regime)",
        "Fig. 4B (the interior markedly stiffens the small-tension "
        "response)", "'markedly stiffer' read as at least 1.5 times as "
        "stiff", NAN, 1.5, INFINITY, small },
      { "large", "the filled and the empty shell's slopes over F = 30..50 "
        "f0 are similar (Fig. 4B, large tensions)",
        "Fig. 4B (similar slopes for large tensions)", "'similar' read as "
        "within a quarter either way (0.8 to 1.25, symmetric in log)",
        1, 0.8, 1.25, large },
    };
    for (size_t c = 0; c < sizeof claims / sizeof claims[0]; c++) {
      double m, lo, hi;
      char id[64], claim[240];
      log_t_interval(claims[c].ratios, done, &m, &lo, &hi);
      snprintf(id, sizeof id, "nucleus-compare-%s-%s", claims[c].part, name);
      snprintf(claim, sizeof claim, "%s: at T = 0 %s", name, claims[c].claim);
      verify_replicate(run, &(verify_claim) {
        .id = id, .item = "12", .claim = claim, .method = method,
        .source = claims[c].source, .reason = claims[c].reason,
        .ci_method = ci_method, .unit = "", .paper = claims[c].paper,
        .region_low = claims[c].low, .region_high = claims[c].high,
        .measured = m, .se = NAN, .ci_low = lo, .ci_high = hi });
    }
  }
  return verify_end(run);
}
