/* tests/check_bd.c: bd.h, the Euler-Maruyama step, and preset.h.
 *
 *  statistics  a harmonic dimer: the exact discrete-time variance and lag-one
 *              autocorrelation of the bond vector, the free diffusion of its
 *              midpoint, free beads' noise (all within 4 standard errors);
 *  exact       drift of loaded free beads by F dt / zeta per step; noise-free
 *              contraction of the dimer; determinism by seed; kT = 0 does
 *              not depend on the seed;
 *  errors      blow-up (oversized step, non-finite coordinate) leaves r as it
 *              was and names the step and the bead; bad parameters;
 *  preset      the paper / authors-code mappings of preset.h;
 *  noise       noise.h: Random123's known answers for Philox4x64-10, the
 *              Gaussians a pure function of (seed, stage, step, bead, axis),
 *              the polynomials against libm, a run resumed by seeking the
 *              counter equals the uninterrupted one, the automatic skin.
 * The statistics and the determinism run under mt19937 and Philox. */
#include <ctype.h>
#include <float.h>
#include <gsl/gsl_randist.h>
#include "shellbd.h"
#include "testutil.h"

/* The statistics and determinism tests run under both kinds of generator:
 * GSL's mt19937 (sequential) and Philox (counter-based, the default). */
static const char *const generators[] = { SHELLBD_RNG_DEFAULT,
                                          SHELLBD_NOISE_PHILOX };
static const char *generator = SHELLBD_RNG_DEFAULT;

static shellbd_bd *bd_for(const shellbd_network *net, unsigned long seed) {
  shellbd_error err = {0};
  shellbd_bd *bd = shellbd_bd_alloc(net, generator, seed, 0.3, &err);
  ck_assert_msg(bd != NULL, "%s", err.message);
  return bd;
}

static void step_ok(shellbd_bd *bd, const shellbd_network *net, double *r,
                    const shellbd_bd_params *p) {
  shellbd_error err = {0};
  int status = shellbd_bd_step(bd, net, r, p, &err);
  ck_assert_msg(status == SHELLBD_OK, "step %llu: %s",
                shellbd_bd_steps(bd), err.message);
}

/* Two beads joined by a HARMONIC bond of rest length 0 and stiffness k, with
 * k_exc = 0 (no repulsion), no load. */
static shellbd_network *dimer(double k) {
  shellbd_network *net = shellbd_network_alloc(2);
  ck_assert_ptr_nonnull(net);
  net->species_table[0].k_exc = 0.0;
  net->r[0] = 0.1; net->r[2] = 0.2; net->r[4] = 0.3;    /* bead 0 */
  net->r[1] = 0.15; net->r[3] = 0.17; net->r[5] = 0.31; /* bead 1 */
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 0.0, k,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  net->pole_min = 0;
  net->pole_max = 1;
  return net;
}

/* ------------------------------------------------------------ statistics */

/* The bond vector u = r_0 - r_1 of the dimer.  With f_0 = -k u = -f_1 and
 * c = k dt / zeta, one step gives
 *   u' = u - 2 c u + sqrt(2 kT dt / zeta) (xi_0 - xi_1)
 *      = a u + b xi,  a = 1 - 2c,  b^2 = 4 kT dt / zeta,  xi ~ N(0, 1),
 * an exact linear AR(1) process per component.  Its stationary variance
 *   V = b^2 / (1 - a^2) = (4 kT dt / zeta) / (4c (1 - c))
 *     = (kT / k) / (1 - k dt / zeta)
 * (the single-bead result (kT/k)/(1 - k dt/(2 zeta)) with k -> 2k, kT ->
 * 2kT: u is one particle of stiffness 2k and noise of two beads), against
 * the continuum value kT / k (equipartition for the energy k u^2 / 2).  Its
 * lag-one autocorrelation is a.
 * Parameters: zeta = 1.7, k = 2.385, dt = 0.0713 (c = 0.10003, a = 0.7999,
 * Euler correction +11%), kT = 0.0241 (noise per component 0.045 per step:
 * far below the 0.5 blow-up limit).
 * Estimates: V from <u^2> over the 3 components (mean 0 is known), rho from
 * sum u_t u_{t+1} / sum u_t^2.  Standard errors by batch means: B = 200
 * batches of 2000 steps, each much longer than the correlation time of u^2
 * ((1 + a^2)/(1 - a^2) = 4.6 steps), so the batches are effectively
 * independent; SE(V) = sd(batch V) / sqrt(B); SE(rho) by the ratio-estimator
 * formula sqrt(sum_b (N_b - rho D_b)^2 / (B (B - 1))) / mean D_b.  Expected
 * relative SE(V) ~ sqrt(2 * 4.6 / (3 * 4e5)) = 0.28%, so the 11% correction is
 * ~40 SE: the test asserts both |V - V_euler| < 4 SE and
 * |V_euler - V_continuum| > 10 SE. */
START_TEST(test_dimer_variance) {
  generator = generators[_i];
  const double zeta = 1.7, k = 2.385, dt = 0.0713, kT = 0.0241;
  const double c = k * dt / zeta, a = 1 - 2 * c;
  const double v_euler = (kT / k) / (1 - c), v_cont = kT / k;
  shellbd_network *net = dimer(k);
  shellbd_bd *bd = bd_for(net, 2385);
  shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = kT, .tension = 0.0 };
  double r[6];
  memcpy(r, net->r, sizeof r);
  for (int s = 0; s < 200; s++) step_ok(bd, net, r, &p);  /* a^200 ~ 1e-19 */
  enum { B = 200, L = 2000 };
  static double bv[B], bn[B], bd_[B];
  double u_prev[3];
  for (int cpt = 0; cpt < 3; cpt++) u_prev[cpt] = r[2 * cpt] - r[2 * cpt + 1];
  for (int b = 0; b < B; b++) {
    double sum2 = 0, num = 0, den = 0;
    for (int s = 0; s < L; s++) {
      step_ok(bd, net, r, &p);
      for (int cpt = 0; cpt < 3; cpt++) {
        double u = r[2 * cpt] - r[2 * cpt + 1];
        sum2 += u * u;
        num += u_prev[cpt] * u;
        den += u_prev[cpt] * u_prev[cpt];
        u_prev[cpt] = u;
      }
    }
    bv[b] = sum2 / (3.0 * L);
    bn[b] = num;
    bd_[b] = den;
  }
  double v = 0, nsum = 0, dsum = 0;
  for (int b = 0; b < B; b++) {
    v += bv[b] / B;
    nsum += bn[b];
    dsum += bd_[b];
  }
  double var_b = 0;
  for (int b = 0; b < B; b++) var_b += (bv[b] - v) * (bv[b] - v) / (B - 1);
  const double se_v = sqrt(var_b / B);
  const double rho = nsum / dsum;
  double res = 0;
  for (int b = 0; b < B; b++)
    res += (bn[b] - rho * bd_[b]) * (bn[b] - rho * bd_[b]);
  const double se_rho = sqrt(res / (B * (B - 1.0))) / (dsum / B);
  printf("dimer: V = %.6g +- %.2g (Euler %.6g, continuum %.6g); "
         "rho = %.5f +- %.2g (%.5f)\n", v, se_v, v_euler, v_cont, rho, se_rho, a);
  ck_assert_msg(fabs(v_euler - v_cont) > 10 * se_v,
                "the test cannot tell the Euler value from the continuum one");
  ck_assert_close(v, v_euler, 4 * se_v);
  ck_assert_close(rho, a, 4 * se_rho);
  ck_assert_uint_eq(shellbd_bd_steps(bd), 200 + (unsigned long long)B * L);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

/* The midpoint m = (r_0 + r_1)/2 of the dimer: the internal forces cancel,
 * so dm = sqrt(2 kT dt / zeta) (xi_0 + xi_1) / 2 per step, of variance
 * (2 kT dt / zeta) * 2 / 4 = kT dt / zeta per component, independent of u
 * and of earlier steps: a free random walk with D_m = kT / (2 zeta) (half
 * the single-bead D), MSD(t) = 6 D_m t = 3 kT t / zeta.  Measured over
 * non-overlapping windows of lag 1 and of lag 100 steps: the 3 W squared
 * window displacements are i.i.d. (sigma^2 chi^2_1), so the mean has a
 * relative SE of exactly sqrt(2 / (3 W)).  Assert within 4 SE. */
START_TEST(test_dimer_midpoint) {
  generator = generators[_i];
  const double zeta = 1.7, k = 2.385, dt = 0.0713, kT = 0.0241;
  shellbd_network *net = dimer(k);
  shellbd_bd *bd = bd_for(net, 57);
  shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = kT, .tension = 0.0 };
  double r[6];
  memcpy(r, net->r, sizeof r);
  enum { W = 4000, LAG = 100 };
  double msd1 = 0, msd_lag = 0;
  double m_start[3];
  for (int w = 0; w < W; w++) {
    for (int cpt = 0; cpt < 3; cpt++)
      m_start[cpt] = 0.5 * (r[2 * cpt] + r[2 * cpt + 1]);
    for (int s = 0; s < LAG; s++) {
      double before[3];
      for (int cpt = 0; cpt < 3; cpt++)
        before[cpt] = 0.5 * (r[2 * cpt] + r[2 * cpt + 1]);
      step_ok(bd, net, r, &p);
      for (int cpt = 0; cpt < 3; cpt++) {
        double d = 0.5 * (r[2 * cpt] + r[2 * cpt + 1]) - before[cpt];
        msd1 += d * d;
      }
    }
    for (int cpt = 0; cpt < 3; cpt++) {
      double d = 0.5 * (r[2 * cpt] + r[2 * cpt + 1]) - m_start[cpt];
      msd_lag += d * d;
    }
  }
  msd1 /= (double)W * LAG;   /* per step, summed over the 3 components */
  msd_lag /= (double)W;
  const double D_m = kT / (2 * zeta);
  const double expect1 = 6 * D_m * dt, expect_lag = 6 * D_m * dt * LAG;
  const double se1 = expect1 * sqrt(2.0 / (3.0 * W * LAG));
  const double se_lag = expect_lag * sqrt(2.0 / (3.0 * W));
  printf("midpoint: MSD(dt) = %.5g (%.5g +- %.2g), MSD(100 dt) = %.5g "
         "(%.5g +- %.2g)\n", msd1, expect1, se1, msd_lag, expect_lag, se_lag);
  ck_assert_close(msd1, expect1, 4 * se1);
  ck_assert_close(msd_lag, expect_lag, 4 * se_lag);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

/* Two free beads 10 apart: each coordinate's increment is
 * sqrt(2 kT dt / zeta) xi with independent xi.  n = 3e5 steps: the sample
 * variance (mean 0 known) of each of the 6 coordinates has relative SE
 * sqrt(2 / n); the sample correlation of two independent series has SE
 * 1 / sqrt(n) (bead 0 x with bead 1 x, bead 0 x with bead 0 y, and x with
 * the next step's x).  All within 4 SE. */
START_TEST(test_free_noise) {
  generator = generators[_i];
  shellbd_network *net = shellbd_network_alloc(2);
  ck_assert_ptr_nonnull(net);
  net->r[1] = 10.0;
  net->pole_min = 0;
  net->pole_max = 1;
  const double zeta = 0.73, kT = 0.0385, dt = 0.0123;
  shellbd_bd *bd = bd_for(net, 99);
  shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = kT, .tension = 0.0 };
  double r[6], before[6];
  memcpy(r, net->r, sizeof r);
  enum { n = 300000 };
  double var[6] = {0}, c01 = 0, cxy = 0, clag = 0, prev = 0;
  for (int s = 0; s < n; s++) {
    memcpy(before, r, sizeof r);
    step_ok(bd, net, r, &p);
    double d[6];
    for (int k = 0; k < 6; k++) {
      d[k] = r[k] - before[k];
      var[k] += d[k] * d[k] / n;
    }
    c01 += d[0] * d[1] / n;  /* x of bead 0 with x of bead 1 */
    cxy += d[0] * d[2] / n;  /* x with y of bead 0 */
    clag += d[0] * prev / n;
    prev = d[0];
  }
  const double s2 = 2 * kT * dt / zeta;
  for (int k = 0; k < 6; k++)
    ck_assert_close(var[k], s2, 4 * s2 * sqrt(2.0 / n));
  ck_assert_close(c01 / s2, 0.0, 4 / sqrt((double)n));
  ck_assert_close(cxy / s2, 0.0, 4 / sqrt((double)n));
  ck_assert_close(clag / s2, 0.0, 4 / sqrt((double)n));
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

/* ----------------------------------------------------------------- exact */

/* kT = 0, two free beads 10 apart loaded as poles: bead 1 (pole_max) moves
 * by +F dt / zeta along x each step, bead 0 by -F dt / zeta; y and z do not
 * change at all.  After s steps x = x_0 +- s F dt/zeta up to the rounding of
 * s additions (s eps |x|, |x| <= 12). */
START_TEST(test_drift) {
  shellbd_network *net = shellbd_network_alloc(2);
  ck_assert_ptr_nonnull(net);
  net->r[0] = -0.37; net->r[2] = 1.25; net->r[4] = -0.5;
  net->r[1] = 9.63;  net->r[3] = 0.75; net->r[5] = 2.0;
  net->pole_min = 0;
  net->pole_max = 1;
  const double F = 2.385, dt = 5e-4, zeta = 1.7;
  shellbd_bd *bd = bd_for(net, 3);
  shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = 0.0, .tension = F };
  double r[6];
  memcpy(r, net->r, sizeof r);
  step_ok(bd, net, r, &p);
  const double move = F * dt / zeta;
  /* one step: x + f dt / zeta rounds by ~eps |x| (|x| <= 10), the
   * subtraction is exact (Sterbenz) or adds as much: 4 eps |x| */
  ck_assert_close(r[1] - net->r[1], move, 4 * DBL_EPSILON * 10.0);
  ck_assert_close(r[0] - net->r[0], -move, 4 * DBL_EPSILON * 1.0);
  for (int s = 1; s < 1000; s++) step_ok(bd, net, r, &p);
  ck_assert_close(r[1], net->r[1] + 1000 * move, 1000 * DBL_EPSILON * 12.0);
  ck_assert_close(r[0], net->r[0] - 1000 * move, 1000 * DBL_EPSILON * 12.0);
  for (int k = 2; k < 6; k++) ck_assert(r[k] == net->r[k]);
  /* the forces of the last step's start: +-F on the poles, nothing else */
  const double *f = shellbd_bd_forces(bd);
  ck_assert_ptr_nonnull(f);
  ck_assert(f[1] == F && f[0] == -F);
  for (int k = 2; k < 6; k++) ck_assert(f[k] == 0.0);
  const shellbd_energy *e = shellbd_bd_energy(bd);
  ck_assert_ptr_nonnull(e);
  /* U_load = -F (x_1 - x_0) before the 1000th step */
  const double x1 = net->r[1] + 999 * move, x0 = net->r[0] - 999 * move;
  ck_assert_close(e->load, -F * (x1 - x0), 1000 * DBL_EPSILON * 12.0 * F);
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

/* kT = 0 dimer: u' = (1 - 2 k dt / zeta) u exactly, up to round-off: the
 * force k u carries a few eps relative error, and the positions (|r| < 0.5)
 * an absolute one of eps per addition: 16 eps (|r_0| + |r_1| + |u|). */
START_TEST(test_dimer_contraction) {
  const double k = 2.385, zeta = 1.7, dt = 0.0713;
  shellbd_network *net = dimer(k);
  shellbd_bd *bd = bd_for(net, 1);
  shellbd_bd_params p = { .dt = dt, .drag = zeta, .kT = 0.0, .tension = 0.0 };
  double r[6];
  memcpy(r, net->r, sizeof r);
  const double a = 1 - 2 * k * dt / zeta;
  for (int s = 0; s < 5; s++) {
    double u[3], scale = 0;
    for (int c = 0; c < 3; c++) {
      u[c] = r[2 * c] - r[2 * c + 1];
      scale += fabs(r[2 * c]) + fabs(r[2 * c + 1]) + fabs(u[c]);
    }
    step_ok(bd, net, r, &p);
    for (int c = 0; c < 3; c++)
      ck_assert_close(r[2 * c] - r[2 * c + 1], a * u[c], 16 * DBL_EPSILON * scale);
  }
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

static shellbd_network *small_shell(void) {
  shellbd_build_params bp;
  shellbd_build_params_default(&bp);
  bp.beads = 80;
  bp.radius = 2.0;
  bp.tau_build = 5.0;  /* any compressed shell will do here */
  bp.seed = 11;
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_shell(&bp, &net, &err) == SHELLBD_OK, "%s",
                err.message);
  return net;
}

static void run(const shellbd_network *net, unsigned long seed,
                const shellbd_bd_params *p, int steps, double *r) {
  shellbd_bd *bd = bd_for(net, seed);
  memcpy(r, net->r, 3 * net->n_beads * sizeof *r);
  for (int s = 0; s < steps; s++) step_ok(bd, net, r, p);
  shellbd_bd_free(bd);
}

START_TEST(test_determinism) {
  generator = generators[_i];
  shellbd_network *net = small_shell();
  const size_t n3 = 3 * net->n_beads;
  double *a = malloc(n3 * sizeof *a), *b = malloc(n3 * sizeof *b);
  shellbd_bd_params p = { .dt = 5e-4, .drag = 1.0, .kT = 0.3,
                          .tension = 2.385 };
  run(net, 7, &p, 300, a);
  run(net, 7, &p, 300, b);
  ck_assert(memcmp(a, b, n3 * sizeof *a) == 0);
  run(net, 8, &p, 300, b);
  ck_assert(memcmp(a, b, n3 * sizeof *a) != 0);
  /* without noise the seed does not matter, and the shell moves */
  p.kT = 0.0;
  run(net, 7, &p, 300, a);
  run(net, 8, &p, 300, b);
  ck_assert(memcmp(a, b, n3 * sizeof *a) == 0);
  ck_assert(memcmp(a, net->r, n3 * sizeof *a) != 0);
  free(a);
  free(b);
  shellbd_network_free(net);
}
END_TEST

/* The largest single force term G: a repulsion k c (at d -> 0) or a bond's
 * k |d - l|, plus the load (as in check_forces.c). */
static double largest_term(const shellbd_network *net, const double *r,
                           double tension) {
  const size_t n = net->n_beads;
  double k, c;
  shellbd_network_pair(net, 0, 0, &k, &c);
  double g = k * c;
  for (size_t b = 0; b < net->n_bonds; b++) {
    size_t i = net->bond_i[b], j = net->bond_j[b];
    double dx = r[i] - r[j], dy = r[n + i] - r[n + j], dz = r[2 * n + i] - r[2 * n + j];
    g = fmax(g, net->stiffness[b] *
                    fabs(sqrt(dx * dx + dy * dy + dz * dz) - net->rest_length[b]));
  }
  return g + fabs(tension);
}

/* bd_forces / bd_energy are those of the last step's starting point
 * (cell list against all pairs: the 256 eps G bound of check_forces.c). */
START_TEST(test_step_forces) {
  shellbd_network *net = small_shell();
  const size_t n3 = 3 * net->n_beads;
  double *r = malloc(n3 * sizeof *r), *r0 = malloc(n3 * sizeof *r0),
         *f = malloc(n3 * sizeof *f);
  memcpy(r, net->r, n3 * sizeof *r);
  shellbd_bd *bd = bd_for(net, 5);
  ck_assert_ptr_nonnull(shellbd_bd_rng(bd));
  ck_assert_str_eq(gsl_rng_name(shellbd_bd_rng(bd)), SHELLBD_RNG_DEFAULT);
  ck_assert_uint_eq(shellbd_bd_steps(bd), 0);
  shellbd_bd_params p = { .dt = 5e-4, .drag = 1.0, .kT = 0.1,
                          .tension = 2.385 };
  for (int s = 0; s < 20; s++) {
    memcpy(r0, r, n3 * sizeof *r);
    step_ok(bd, net, r, &p);
  }
  ck_assert_uint_eq(shellbd_bd_steps(bd), 20);
  shellbd_energy e;
  ck_assert_int_eq(shellbd_forces_compute(net, r0, p.tension, NULL, f, &e),
                   SHELLBD_OK);
  const double *fb = shellbd_bd_forces(bd);
  const double tol = 256 * DBL_EPSILON * largest_term(net, r0, p.tension);
  for (size_t k = 0; k < n3; k++) ck_assert_close(fb[k], f[k], tol);
  const shellbd_energy *eb = shellbd_bd_energy(bd);
  /* sums of ~1000 terms: 2 * 1000 eps relative */
  ck_assert_close(eb->total, e.total, 2000 * DBL_EPSILON *
                  (fabs(e.bond) + fabs(e.repulsion) + fabs(e.load)));
  shellbd_bd_free(bd);
  free(r);
  free(r0);
  free(f);
  shellbd_network_free(net);
}
END_TEST

/* ---------------------------------------------------------------- errors */

/* Whether text contains value as a whole decimal number. */
static int has_number(const char *text, unsigned long long value) {
  char num[32];
  snprintf(num, sizeof num, "%llu", value);
  size_t len = strlen(num);
  for (const char *p = strstr(text, num); p != NULL; p = strstr(p + 1, num))
    if ((p == text || !isdigit((unsigned char)p[-1])) && !isdigit((unsigned char)p[len]))
      return 1;
  return 0;
}

/* 13 beads on a grid of spacing 3 (no interactions), poles 9 and 5.
 * 17 good steps, then a tension with F dt / zeta = 1 > 0.5: EBLOWUP, r as
 * before, a message naming the step (17 or 18, counting from 0 or 1) and a
 * pole bead. */
START_TEST(test_blowup) {
  shellbd_network *net = shellbd_network_alloc(13);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < 13; i++) {
    net->r[i] = 3.0 * (double)(i % 3);
    net->r[13 + i] = 3.0 * (double)((i / 3) % 3);
    net->r[26 + i] = 3.0 * (double)(i / 9);
  }
  net->pole_min = 9;
  net->pole_max = 5;
  shellbd_bd *bd = bd_for(net, 1);
  double r[39], saved[39];
  memcpy(r, net->r, sizeof r);
  shellbd_bd_params p = { .dt = 5e-4, .drag = 1.0, .kT = 1e-4,
                          .tension = 1.0 };
  for (int s = 0; s < 17; s++) step_ok(bd, net, r, &p);
  memcpy(saved, r, sizeof r);
  p.tension = 2000.0;
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_bd_step(bd, net, r, &p, &err), SHELLBD_EBLOWUP);
  ck_assert_int_eq(err.status, SHELLBD_EBLOWUP);
  ck_assert(memcmp(r, saved, sizeof r) == 0);
  ck_assert_msg(has_number(err.message, 17) || has_number(err.message, 18),
                "message does not name the step: \"%s\"", err.message);
  ck_assert_msg(has_number(err.message, 9) || has_number(err.message, 5),
                "message does not name the bead: \"%s\"", err.message);
  /* a non-finite coordinate: EBLOWUP, r as before (NaN bits included) */
  p.tension = 1.0;
  r[13 + 4] = NAN;
  memcpy(saved, r, sizeof r);
  memset(&err, 0, sizeof err);
  ck_assert_int_eq(shellbd_bd_step(bd, net, r, &p, &err), SHELLBD_EBLOWUP);
  ck_assert(memcmp(r, saved, sizeof r) == 0);
  ck_assert(err.message[0] != '\0');
  shellbd_bd_free(bd);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_params_check) {
  shellbd_error err = {0};
  const shellbd_bd_params good[] = {
      {5e-4, 1.0, 0.001, 600.0}, {5e-4, 1000.0, 1.0, 0.0},
      {0.0713, 1.7, 0.0, -2.385},  /* kT = 0 and a compressive load are fine */
  };
  for (size_t k = 0; k < sizeof good / sizeof good[0]; k++)
    ck_assert_msg(shellbd_bd_params_check(&good[k], &err) == SHELLBD_OK,
                  "good params %zu refused: %s", k, err.message);
  const shellbd_bd_params bad[] = {
      {0.0, 1.0, 0.1, 0.0},      {-5e-4, 1.0, 0.1, 0.0},
      {NAN, 1.0, 0.1, 0.0},      {INFINITY, 1.0, 0.1, 0.0},
      {5e-4, 0.0, 0.1, 0.0},     {5e-4, -1.0, 0.1, 0.0},
      {5e-4, NAN, 0.1, 0.0},     {5e-4, INFINITY, 0.1, 0.0},
      {5e-4, 1.0, -1e-9, 0.0},   {5e-4, 1.0, NAN, 0.0},
      {5e-4, 1.0, INFINITY, 0.0}, {5e-4, 1.0, 0.1, NAN},
      {5e-4, 1.0, 0.1, INFINITY},
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    memset(&err, 0, sizeof err);
    ck_assert_msg(shellbd_bd_params_check(&bad[k], &err) == SHELLBD_EINVAL,
                  "bad params %zu accepted", k);
    ck_assert_msg(err.message[0] != '\0', "bad params %zu: no message", k);
  }
}
END_TEST

START_TEST(test_alloc_errors) {
  shellbd_network *net = dimer(2.385);
  shellbd_error err = {0};
  ck_assert_ptr_null(shellbd_bd_alloc(net, "no-such-generator", 1, 0.3, &err));
  ck_assert_msg(strstr(err.message, "no-such-generator") != NULL, "\"%s\"",
                err.message);
  memset(&err, 0, sizeof err);
  ck_assert_ptr_null(shellbd_bd_alloc(net, SHELLBD_RNG_DEFAULT, 1, -0.3, &err));
  ck_assert(err.message[0] != '\0');
  shellbd_bd_free(NULL);
  shellbd_network_free(net);
}
END_TEST

/* ---------------------------------------------------------------- preset */

START_TEST(test_preset) {
  const double kT = 0.0137;
  ck_assert_int_eq(shellbd_preset_from_name("paper"), SHELLBD_PRESET_PAPER);
  ck_assert_int_eq(shellbd_preset_from_name("authors-code"),
                   SHELLBD_PRESET_AUTHORS_CODE);
  for (int p = SHELLBD_PRESET_PAPER; p <= SHELLBD_PRESET_AUTHORS_CODE; p++) {
    const char *name = shellbd_preset_name(p);
    ck_assert_ptr_nonnull(name);
    ck_assert_int_eq(shellbd_preset_from_name(name), p);
  }
  static const char *unknown[] = {"", "nope", "Paper", "paper ", "authors",
                                  "authors-code-2"};
  for (size_t k = 0; k < sizeof unknown / sizeof unknown[0]; k++)
    ck_assert_msg(shellbd_preset_from_name(unknown[k]) == -1,
                  "\"%s\" is a preset", unknown[k]);

  /* paper: zeta = 1 and kT as given; zero stage: zeta = 1, no noise */
  shellbd_stage s = shellbd_preset_sim_stage(SHELLBD_PRESET_PAPER, kT);
  ck_assert(s.drag == 1.0 && s.kT == kT);
  s = shellbd_preset_sim_stage(SHELLBD_PRESET_PAPER, 0.0);
  ck_assert(s.drag == 1.0 && s.kT == 0.0);
  s = shellbd_preset_zero_stage(SHELLBD_PRESET_PAPER, kT);
  ck_assert(s.drag == 1.0 && s.kT == 0.0);
  /* authors-code: zeta = 1/kT, kT_eff = 1; zero stage: zeta = 1, kT kept */
  s = shellbd_preset_sim_stage(SHELLBD_PRESET_AUTHORS_CODE, kT);
  ck_assert_close(s.drag, 1.0 / kT, 2 * DBL_EPSILON / kT);  /* one division */
  ck_assert(s.kT == 1.0);
  s = shellbd_preset_zero_stage(SHELLBD_PRESET_AUTHORS_CODE, kT);
  ck_assert(s.drag == 1.0 && s.kT == kT);
  /* the mobility D = kT_eff / zeta of the authors' code is its kT */
  s = shellbd_preset_sim_stage(SHELLBD_PRESET_AUTHORS_CODE, 0.1);
  ck_assert_close(s.kT / s.drag, 0.1, 2 * DBL_EPSILON);  /* two roundings of ~0.1 */

  ck_assert_int_eq(shellbd_preset_mixing(SHELLBD_PRESET_PAPER),
                   SHELLBD_MIXING_PAPER);
  ck_assert_int_eq(shellbd_preset_mixing(SHELLBD_PRESET_AUTHORS_CODE),
                   SHELLBD_MIXING_CODE);
}
END_TEST


/* ----------------------------------------------------------------- noise */

/* Random123's kat_vectors for philox4x64 10: zero counter and key, and the
 * digits of pi. */
START_TEST(test_philox_kat) {
  const uint64_t zero_key[2] = {0, 0}, zero_ctr[4] = {0, 0, 0, 0};
  const uint64_t zero_out[4] = {0x16554d9eca36314cULL, 0xdb20fe9d672d0fdcULL,
                                0xd7e772cee186176bULL, 0x7e68b68aec7ba23bULL};
  const uint64_t pi_key[2] = {0x452821e638d01377ULL, 0xbe5466cf34e90c6cULL};
  const uint64_t pi_ctr[4] = {0x243f6a8885a308d3ULL, 0x13198a2e03707344ULL,
                              0xa4093822299f31d0ULL, 0x082efa98ec4e6c89ULL};
  const uint64_t pi_out[4] = {0xa528f45403e61d95ULL, 0x38c72dbd566e9788ULL,
                              0xa5a1610e72fd18b5ULL, 0x57bd43b5e52b7fe6ULL};
  uint64_t w[4];
  shellbd_noise_philox(zero_key, zero_ctr, w);
  for (int a = 0; a < 4; a++) ck_assert(w[a] == zero_out[a]);
  shellbd_noise_philox(pi_key, pi_ctr, w);
  for (int a = 0; a < 4; a++) ck_assert(w[a] == pi_out[a]);
}
END_TEST

/* The Gaussians of (seed, stage, step) for n beads are those of the block
 * of counter (bead, step, stage, 0) and key (seed, SHELLBD_STREAM_BD_NOISE),
 * whatever was drawn before; another seed, stage or step gives others. */
START_TEST(test_noise_pure) {
  enum { n = 203 }; /* not a multiple of the batch */
  shellbd_error err = {0};
  shellbd_noise *a = shellbd_noise_alloc(SHELLBD_NOISE_PHILOX, 2385, &err);
  shellbd_noise *b = shellbd_noise_alloc(NULL, 2385, &err);
  ck_assert_ptr_nonnull(a);
  ck_assert_ptr_nonnull(b);
  ck_assert_str_eq(shellbd_noise_name(b), SHELLBD_NOISE_PHILOX);
  ck_assert_ptr_null(shellbd_noise_gsl(a));
  static double x[3 * n], y[3 * n];
  shellbd_noise_gaussians(b, 4, 17, n, y);  /* an unrelated draw first */
  shellbd_noise_gaussians(a, 3, 11, n, x);
  shellbd_noise_gaussians(b, 3, 11, n, y);
  ck_assert(memcmp(x, y, sizeof x) == 0);
  const uint64_t key[2] = {2385, SHELLBD_STREAM_BD_NOISE};
  for (size_t i = 0; i < n; i++) {
    const uint64_t counter[4] = {i, 11, 3, 0};
    uint64_t w[4];
    double g[3];
    shellbd_noise_philox(key, counter, w);
    shellbd_noise_block_gaussians(w, g);
    ck_assert(g[0] == x[i] && g[1] == x[n + i] && g[2] == x[2 * n + i]);
  }
  shellbd_noise_gaussians(b, 3, 12, n, y);
  ck_assert(memcmp(x, y, sizeof x) != 0);
  shellbd_noise_gaussians(b, 2, 11, n, y);
  ck_assert(memcmp(x, y, sizeof x) != 0);
  shellbd_noise_free(b);
  b = shellbd_noise_alloc(SHELLBD_NOISE_PHILOX, 2386, &err);
  shellbd_noise_gaussians(b, 3, 11, n, y);
  ck_assert(memcmp(x, y, sizeof x) != 0);
  shellbd_noise_free(b);
  /* a GSL generator: its ziggurat draws in order, the counter ignored */
  b = shellbd_noise_alloc("mt19937", 2385, &err);
  ck_assert_ptr_nonnull(b);
  gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(g, 2385);
  shellbd_noise_gaussians(b, 3, 11, n, x);
  for (size_t k = 0; k < 3 * n; k++)
    ck_assert(x[k] == gsl_ran_gaussian_ziggurat(g, 1.0));
  gsl_rng_free(g);
  shellbd_noise_free(b);
  shellbd_noise_free(a);
  ck_assert_ptr_null(shellbd_noise_alloc("no-such-generator", 1, &err));
  ck_assert_int_eq(err.status, SHELLBD_EINVAL);
  ck_assert_ptr_nonnull(strstr(err.message, "no-such-generator"));
}
END_TEST

/* The polynomials of noise.c against libm (itself within 1 ulp): ln on
 * 2^-53 .. 1 and on a grid of (0, 1], sin and cos on a grid of [-pi/4,
 * pi/4); each within 3 ulp of libm's value (2 of its own, 1 of libm's). */
static double ulps(double a, double b) {
  double scale = fmax(fabs(a), fabs(b));
  return scale == 0 ? 0 : fabs(a - b) / (nextafter(scale, INFINITY) - scale);
}

START_TEST(test_noise_functions) {
  double worst_ln = 0, worst_s = 0, worst_c = 0;
  for (int e = 0; e <= 53; e++) {
    double u = ldexp(1.0, -e);
    ck_assert(e > 0 || shellbd_noise_log(u) == 0.0);
    if (e > 0) worst_ln = fmax(worst_ln, ulps(shellbd_noise_log(u), log(u)));
  }
  for (int k = 1; k < 200000; k++) {
    double u = (k - 0.5) / 200000.0 * 0.9999;
    worst_ln = fmax(worst_ln, ulps(shellbd_noise_log(u), log(u)));
    double y = (k / 200000.0 - 0.5) * (M_PI / 2);
    double s, c;
    shellbd_noise_sincos(y, &s, &c);
    worst_s = fmax(worst_s, ulps(s, sin(y)));
    worst_c = fmax(worst_c, ulps(c, cos(y)));
  }
  ck_assert_msg(worst_ln <= 3 && worst_s <= 3 && worst_c <= 3,
                "ln %g, sin %g, cos %g ulp", worst_ln, worst_s, worst_c);
}
END_TEST

/* A run stopped after 137 steps and continued by a new workspace that
 * seeks the counter to step 137 equals the uninterrupted run bit for bit
 * (what a checkpoint under Philox relies on); a workspace that does not
 * seek draws the noise of step 0 again and differs. */
START_TEST(test_seek_resume) {
  shellbd_network *net = small_shell();
  const size_t n3 = 3 * net->n_beads;
  double *a = malloc(n3 * sizeof *a), *b = malloc(n3 * sizeof *b);
  double *c = malloc(n3 * sizeof *c);
  shellbd_bd_params p = { .dt = 5e-4, .drag = 1.0, .kT = 0.3,
                          .tension = 2.385 };
  generator = SHELLBD_NOISE_PHILOX;
  run(net, 7, &p, 300, a);
  shellbd_bd *bd = bd_for(net, 7);
  memcpy(b, net->r, n3 * sizeof *b);
  for (int s = 0; s < 137; s++) step_ok(bd, net, b, &p);
  shellbd_bd_free(bd);
  memcpy(c, b, n3 * sizeof *c);
  bd = bd_for(net, 7);
  shellbd_bd_seek(bd, SHELLBD_STAGE_PLAIN, 137);
  for (int s = 137; s < 300; s++) step_ok(bd, net, b, &p);
  shellbd_bd_free(bd);
  ck_assert(memcmp(a, b, n3 * sizeof *a) == 0);
  bd = bd_for(net, 7);
  for (int s = 137; s < 300; s++) step_ok(bd, net, c, &p);
  shellbd_bd_free(bd);
  ck_assert(memcmp(a, c, n3 * sizeof *a) != 0);
  /* another stage, the same steps: other noise */
  bd = bd_for(net, 7);
  shellbd_bd_seek(bd, SHELLBD_STAGE_PROTOCOL(0), 0);
  memcpy(c, net->r, n3 * sizeof *c);
  for (int s = 0; s < 300; s++) step_ok(bd, net, c, &p);
  shellbd_bd_free(bd);
  ck_assert(memcmp(a, c, n3 * sizeof *a) != 0);
  ck_assert_str_eq(generator, SHELLBD_NOISE_PHILOX);
  generator = SHELLBD_RNG_DEFAULT;
  free(a);
  free(b);
  free(c);
  shellbd_network_free(net);
}
END_TEST

/* skin = min(1, max(0.3, 30 sqrt(2 kT dt / zeta))). */
START_TEST(test_skin_auto) {
  ck_assert_double_eq_tol(shellbd_bd_skin_auto(5e-4, 1.0, 1.0),
                          30 * sqrt(1e-3), 1e-15);
  ck_assert(shellbd_bd_skin_auto(5e-4, 1e-3, 1.0) == 0.3);
  ck_assert(shellbd_bd_skin_auto(5e-4, 0.0, 1.0) == 0.3);
  ck_assert(shellbd_bd_skin_auto(5e-4, 10.0, 1.0) == 1.0);
  /* authors-code: zeta = 1/kT, so kT = 1e-3 moves by sqrt(2e-6 * 5e-4) */
  ck_assert(shellbd_bd_skin_auto(5e-4, 1.0, 1000.0) == 0.3);
}
END_TEST

static Suite *bd_suite(void) {
  Suite *s = suite_create("bd");
  TCase *tc = tcase_create("statistics");
  tcase_set_timeout(tc, 60);  /* 4e5 + 3e5 steps of two beads, a few s */
  tcase_add_loop_test(tc, test_dimer_variance, 0, 2);
  tcase_add_loop_test(tc, test_dimer_midpoint, 0, 2);
  tcase_add_loop_test(tc, test_free_noise, 0, 2);
  suite_add_tcase(s, tc);

  tc = tcase_create("exact");
  tcase_set_timeout(tc, 30);  /* small shell builds */
  tcase_add_test(tc, test_drift);
  tcase_add_test(tc, test_dimer_contraction);
  tcase_add_loop_test(tc, test_determinism, 0, 2);
  tcase_add_test(tc, test_step_forces);
  suite_add_tcase(s, tc);

  tc = tcase_create("errors");
  tcase_add_test(tc, test_blowup);
  tcase_add_test(tc, test_params_check);
  tcase_add_test(tc, test_alloc_errors);
  suite_add_tcase(s, tc);

  tc = tcase_create("preset");
  tcase_add_test(tc, test_preset);
  suite_add_tcase(s, tc);

  tc = tcase_create("noise");
  tcase_set_timeout(tc, 30);  /* a small shell build */
  tcase_add_test(tc, test_philox_kat);
  tcase_add_test(tc, test_noise_pure);
  tcase_add_test(tc, test_noise_functions);
  tcase_add_test(tc, test_seek_resume);
  tcase_add_test(tc, test_skin_auto);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(bd_suite()); }
