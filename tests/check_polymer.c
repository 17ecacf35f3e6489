/* tests/check_polymer.c: polymer.h, the nucleus model (Fig. 4).
 *
 *  params     the two presets' defaults (values from the Methods and the
 *             authors' production script, docs/nucleus.md) and every refusal
 *             of shellbd_nucleus_params_check;
 *  steps      the walk (step lengths, confinement), cross-link choice (both
 *             rules: spacing, one link per bead, counts, infeasible counts),
 *             tethers on a hand-made network (nearest free shell bead, rest
 *             rules, eligibility, too few eligible beads);
 *  pull       one-sided (PULL) bonds of forces.c at and around their rest
 *             length: forces against finite differences of the energy from
 *             both sides, the first derivative continuous at the rest length,
 *             the one-sided second derivatives k (stretched) and 0
 *             (compressed); the harmonic bond for contrast; the whole
 *             gradient of an authors-code nucleus;
 *  nucleus    builds of both presets with production counts.  The invariant
 *             tests shorten the relaxations (tau_build 4, tau_polymer 2,
 *             tau_tether 2 instead of 100, 50, 0/10): counts, spacing, rest
 *             lengths, kinds, tether partners and poles do not depend on
 *             them; "inside the shell" does, so it is also checked on one
 *             full-length build per preset.  Reproducibility, a nucleus
 *             without polymer equal to shellbd_build_shell bit for bit, and
 *             observables blind to the polymer. */
#include <float.h>
#include <stdint.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include "shellbd.h"
#include "testutil.h"

static double bead_dist(const shellbd_network *net, const double *r, size_t i,
                        size_t j) {
  const size_t n = net->n_beads;
  double dx = r[i] - r[j], dy = r[n + i] - r[n + j],
         dz = r[2 * n + i] - r[2 * n + j];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

static double bead_norm(const double *r, size_t n, size_t i) {
  return sqrt(r[i] * r[i] + r[n + i] * r[n + i] + r[2 * n + i] * r[2 * n + i]);
}

static size_t gap(size_t i, size_t j) { return i > j ? i - j : j - i; }

/* -------------------------------------------------------------- params */

START_TEST(test_defaults_paper) {
  shellbd_polymer_params p;
  shellbd_nucleus_params_default(&p, SHELLBD_PRESET_PAPER);
  /* Methods, "For simulations modeling a cell nucleus..." */
  ck_assert_uint_eq(p.shell.beads, 1000);
  ck_assert(p.shell.radius == 7.1);
  ck_assert_int_eq(p.shell.z, 4);
  ck_assert_int_eq(p.shell.z_max, 8);
  ck_assert(p.shell.k_bond == 100.0 && p.shell.k_exc == 100.0);
  ck_assert_int_eq(p.shell.mixing, SHELLBD_MIXING_PAPER);
  ck_assert_uint_eq(p.beads, 552);
  ck_assert(p.diameter == 0.8);
  ck_assert(p.chain.stiffness == 200.0);   /* k_p = 2 k_bond */
  ck_assert(p.k_exc == 200.0);             /* k_exc,p = k_p */
  ck_assert_uint_eq(p.crosslinks, 55);     /* 2 N_c = 110 */
  ck_assert_uint_eq(p.crosslink_min_separation, 4);  /* "at least four" */
  ck_assert(p.crosslink.stiffness == 200.0);         /* k_c = k_p */
  ck_assert_uint_eq(p.tethers, 40);                  /* N_s */
  ck_assert(p.tether.stiffness == 200.0);            /* k_s = k_p */
  ck_assert_int_eq(p.chain.kind, SHELLBD_BOND_HARMONIC);
  ck_assert_int_eq(p.crosslink.kind, SHELLBD_BOND_HARMONIC);
  ck_assert_int_eq(p.tether.kind, SHELLBD_BOND_HARMONIC);
  /* shellbd's choices for what the text leaves open */
  ck_assert(p.chain.rest_rule == SHELLBD_REST_FIXED &&
            p.chain.rest_length == 0.8);
  ck_assert(p.crosslink.rest_rule == SHELLBD_REST_FIXED &&
            p.crosslink.rest_length == 0.8);
  ck_assert_int_eq(p.tether.rest_rule, SHELLBD_REST_SEPARATION);
  ck_assert(p.walk_step == 0.8);
  ck_assert(p.tau_tether == 0.0);
  shellbd_error err = {0};
  ck_assert_msg(shellbd_nucleus_params_check(&p, &err) == SHELLBD_OK, "%s",
                err.message);
}
END_TEST

START_TEST(test_defaults_code) {
  shellbd_polymer_params p;
  shellbd_nucleus_params_default(&p, SHELLBD_PRESET_AUTHORS_CODE);
  /* the production script of the authors' repository */
  ck_assert_uint_eq(p.shell.beads, 1000);
  ck_assert(p.shell.radius == sqrt(50.0));
  ck_assert_int_eq(p.shell.z, 4);
  ck_assert_int_eq(p.shell.mixing, SHELLBD_MIXING_CODE);
  ck_assert_uint_eq(p.beads, 552);
  ck_assert(p.diameter == 0.8);
  ck_assert(p.chain.stiffness == 200.0 && p.k_exc == 200.0);
  ck_assert_uint_eq(p.crosslinks, 41);  /* floor(0.5 * 0.15 * 552) */
  ck_assert_uint_eq(p.crosslinks, (size_t)(0.5 * 0.15 * 552));
  ck_assert_uint_eq(p.crosslink_min_separation, 5);  /* "more than 4" */
  ck_assert(p.crosslink.rest_length == 0.8);
  ck_assert_uint_eq(p.tethers, 40);
  ck_assert(p.tether.rest_rule == SHELLBD_REST_FIXED &&
            p.tether.rest_length == 0.9);  /* 0.5 + 0.4 */
  ck_assert(p.chain.rest_length == 1.0);
  ck_assert_int_eq(p.chain.kind, SHELLBD_BOND_PULL);
  ck_assert_int_eq(p.crosslink.kind, SHELLBD_BOND_PULL);
  ck_assert_int_eq(p.tether.kind, SHELLBD_BOND_PULL);
  ck_assert_int_eq(p.crosslink_rule, SHELLBD_CROSSLINK_RANDOM);
  ck_assert(p.tau_polymer == 50.0);  /* 100,000 steps of 5e-4 */
  ck_assert(p.walk_step == 0.8 / sqrt(3.0));
  shellbd_error err = {0};
  ck_assert_msg(shellbd_nucleus_params_check(&p, &err) == SHELLBD_OK, "%s",
                err.message);
  /* an unknown preset gives the paper's */
  shellbd_polymer_params q;
  shellbd_nucleus_params_default(&q, 17);
  ck_assert_uint_eq(q.crosslinks, 55);
}
END_TEST

/* Each bad parameter and a word its message must contain. */
static const char *bad_word[] = {
    "radius",    "diameter",  "k_exc",     "walk",      "walk",
    "margin",    "tau",       "chain",     "chain",     "crosslink",
    "crosslink", "tether",    "crosslinks", "crosslink", "crosslink",
    "capture",   "tethers",   "tethers",   "tether",    "tau",
    "walk",      "chain",
};

static void set_bad(shellbd_polymer_params *p, int which) {
  switch (which) {
    case 0: p->shell.radius = -7.1; break;
    case 1: p->diameter = 0.0; break;
    case 2: p->k_exc = -200.0; break;
    case 3: p->walk_step = 0.0; break;
    case 4: p->walk_step = p->shell.radius - p->confine_margin; break;
    case 5: p->confine_margin = -0.5; break;
    case 6: p->tau_polymer = -1.0; break;
    case 7: p->chain.kind = 7; break;
    case 8: p->chain.stiffness = 0.0; break;
    case 9: p->crosslink.rest_rule = 9; break;
    case 10: p->crosslink.rest_length = -0.8; break;
    case 11: p->tether.stiffness = NAN; break;
    case 12: p->crosslinks = p->beads / 2 + 1; break;
    case 13: p->crosslink_min_separation = 0; break;
    case 14: p->crosslink_rule = 3; break;
    case 15: p->crosslink_rule = SHELLBD_CROSSLINK_NEAREST;
             p->capture_radius = 0.0; break;
    case 16: p->tethers = p->beads + 1; break;
    case 17: p->beads = 2000; p->tethers = 1001; break;  /* > shell beads */
    case 18: p->tether_margin = -2.0; break;
    case 19: p->tau_tether = INFINITY; break;
    case 20: p->walk_step = NAN; break;
    case 21: p->chain.rest_length = INFINITY; break;
  }
}

START_TEST(test_params_refused) {
  shellbd_polymer_params p;
  shellbd_nucleus_params_default(&p, _i % 2 ? SHELLBD_PRESET_AUTHORS_CODE
                                            : SHELLBD_PRESET_PAPER);
  set_bad(&p, _i);
  shellbd_error err = {0};
  ck_assert_msg(shellbd_nucleus_params_check(&p, &err) == SHELLBD_EINVAL,
                "case %d accepted", _i);
  ck_assert_msg(strstr(err.message, bad_word[_i]) != NULL,
                "case %d: \"%s\" does not name %s", _i, err.message,
                bad_word[_i]);
  shellbd_network *net = NULL;
  ck_assert_int_eq(shellbd_build_nucleus(&p, &net, &err), SHELLBD_EINVAL);
  ck_assert_ptr_null(net);
}
END_TEST

START_TEST(test_params_edges) {
  /* accepted limits: no cross-links, no tethers, no polymer at all,
   * exactly N_p / 2 pairs, N_s = N_p */
  shellbd_polymer_params p;
  shellbd_nucleus_params_default(&p, SHELLBD_PRESET_PAPER);
  shellbd_error err = {0};
  shellbd_polymer_params q = p;
  q.crosslinks = 0;
  q.tethers = 0;
  ck_assert_int_eq(shellbd_nucleus_params_check(&q, &err), SHELLBD_OK);
  q.beads = 0;
  ck_assert_int_eq(shellbd_nucleus_params_check(&q, &err), SHELLBD_OK);
  q = p;
  q.crosslinks = q.beads / 2;
  q.tethers = q.beads;
  ck_assert_int_eq(shellbd_nucleus_params_check(&q, &err), SHELLBD_OK);
  q = p;
  q.crosslink.rest_length = -1.0;  /* unused under the separation rule */
  q.crosslink.rest_rule = SHELLBD_REST_SEPARATION;
  ck_assert_int_eq(shellbd_nucleus_params_check(&q, &err), SHELLBD_OK);
  ck_assert_int_eq(shellbd_polymer_crosslink_rule_from_name("nearest"),
                   SHELLBD_CROSSLINK_NEAREST);
  ck_assert_int_eq(shellbd_polymer_crosslink_rule_from_name("random"),
                   SHELLBD_CROSSLINK_RANDOM);
  ck_assert_int_eq(shellbd_polymer_crosslink_rule_from_name("Random"), -1);
  ck_assert_int_eq(shellbd_polymer_crosslink_rule_from_name(NULL), -1);
  ck_assert_str_eq(shellbd_polymer_crosslink_rule_name(1), "nearest");
  ck_assert_str_eq(shellbd_polymer_crosslink_rule_name(5), "unknown");
}
END_TEST

/* -------------------------------------------------------------- steps */

START_TEST(test_walk) {
  const size_t n = 389;
  const double step = 0.7913, radius = 3.2417;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20170834);
  double *r = malloc(3 * n * sizeof *r);
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_polymer_walk(n, step, radius, rng, r, &err),
                   SHELLBD_OK);
  /* steps: translation leaves differences exact up to the rounding of the
   * shift, |shift| <= radius: 4 ulp of ~radius */
  for (size_t i = 0; i + 1 < n; i++)
    ck_assert_close(bead_dist(&(shellbd_network){.n_beads = n}, r, i, i + 1),
                    step, 16 * DBL_EPSILON * radius);
  /* bead 0 started at the origin, so r_i - r_0 is the walk before the
   * centroid was moved: confined to the radius (same rounding) */
  double c[3] = {0, 0, 0};
  for (size_t i = 0; i < n; i++) {
    double d[3] = {r[i] - r[0], r[n + i] - r[n], r[2 * n + i] - r[2 * n]};
    ck_assert(sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) <=
              radius * (1 + 16 * DBL_EPSILON));
    c[0] += r[i];
    c[1] += r[n + i];
    c[2] += r[2 * n + i];
  }
  /* centroid at the origin: n terms of size <= 2 radius, rounding n eps */
  for (int k = 0; k < 3; k++)
    ck_assert_close(c[k] / (double)n, 0.0,
                    4.0 * (double)n * DBL_EPSILON * radius);
  /* the walk explores the ball: its radius of gyration is a sizeable
   * fraction of the confining radius (a uniform ball has sqrt(3/5) R =
   * 0.77 R; an unconfined walk of 388 steps would have 6.4 R): > 0.4 R */
  double rg2 = 0;
  for (size_t i = 0; i < n; i++) rg2 += bead_norm(r, n, i) * bead_norm(r, n, i);
  ck_assert(sqrt(rg2 / (double)n) > 0.4 * radius);
  /* refusals */
  ck_assert_int_eq(shellbd_polymer_walk(n, radius, radius, rng, r, &err),
                   SHELLBD_EINVAL);
  ck_assert_ptr_nonnull(strstr(err.message, "walk"));
  ck_assert_int_eq(shellbd_polymer_walk(n, 0.0, radius, rng, r, &err),
                   SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_polymer_walk(0, step, radius, rng, r, &err),
                   SHELLBD_OK);
  free(r);
  gsl_rng_free(rng);
}
END_TEST

/* Checks pairs of shellbd_polymer_crosslinks: count, order, spacing, one
 * link per bead. */
static void check_pairs(size_t beads, size_t count, size_t min_sep,
                        const size_t *first, const size_t *second) {
  unsigned char *seen = calloc(beads, 1);
  for (size_t k = 0; k < count; k++) {
    ck_assert_uint_lt(first[k], second[k]);
    ck_assert_uint_lt(second[k], beads);
    ck_assert_uint_ge(gap(first[k], second[k]), min_sep);
    ck_assert_msg(!seen[first[k]] && !seen[second[k]],
                  "pair %zu (%zu, %zu) reuses a bead", k, first[k], second[k]);
    seen[first[k]] = seen[second[k]] = 1;
  }
  free(seen);
}

START_TEST(test_crosslinks_random) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 6173);
  size_t first[300], second[300];
  shellbd_error err = {0};
  /* the two presets' counts and spacings, and the densest packing: 276 pairs
   * of 552 beads (every bead linked) */
  const size_t counts[] = {55, 41, 276}, seps[] = {4, 5, 5};
  for (int c = 0; c < 3; c++) {
    int status = shellbd_polymer_crosslinks(552, counts[c], seps[c],
                                            SHELLBD_CROSSLINK_RANDOM, 0.0,
                                            NULL, rng, first, second, &err);
    ck_assert_msg(status == SHELLBD_OK, "%zu pairs: %s", counts[c],
                  err.message);
    check_pairs(552, counts[c], seps[c], first, second);
  }
  /* random pairs: chain gaps spread over the whole chain, mean gap of two
   * uniform beads ~ 552/3 = 184; 55 pairs give an SE ~ 130/sqrt(55) = 18,
   * so > 100 is a 4.6-sigma bound */
  shellbd_polymer_crosslinks(552, 55, 4, SHELLBD_CROSSLINK_RANDOM, 0.0, NULL,
                             rng, first, second, &err);
  double mean = 0;
  for (int k = 0; k < 55; k++) mean += (double)gap(first[k], second[k]);
  ck_assert(mean / 55 > 100);
  /* infeasible: 10 beads, spacing 9, only the pair (0, 9) exists */
  ck_assert_int_eq(shellbd_polymer_crosslinks(10, 1, 9,
                                              SHELLBD_CROSSLINK_RANDOM, 0.0,
                                              NULL, rng, first, second, &err),
                   SHELLBD_OK);
  ck_assert(first[0] == 0 && second[0] == 9);
  ck_assert_int_eq(shellbd_polymer_crosslinks(10, 2, 9,
                                              SHELLBD_CROSSLINK_RANDOM, 0.0,
                                              NULL, rng, first, second, &err),
                   SHELLBD_EINVAL);
  ck_assert_ptr_nonnull(strstr(err.message, "only 1 of 2"));
  /* NEAREST needs positions */
  ck_assert_int_eq(shellbd_polymer_crosslinks(10, 1, 2,
                                              SHELLBD_CROSSLINK_NEAREST, 1.0,
                                              NULL, rng, first, second, &err),
                   SHELLBD_EINVAL);
  gsl_rng_free(rng);
}
END_TEST

START_TEST(test_crosslinks_nearest) {
  /* a walk of 240 beads; every pair must join, at its creation, one bead
   * and the nearest free bead at least min_sep away within the capture
   * radius (the test cannot know which of the two was drawn first, so it
   * accepts either direction) */
  const size_t n = 240, count = 37, min_sep = 4;
  const double capture = 1.37;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 4411);
  double *r = malloc(3 * n * sizeof *r);
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_polymer_walk(n, 0.8, 3.3, rng, r, &err), SHELLBD_OK);
  size_t first[64], second[64];
  ck_assert_msg(shellbd_polymer_crosslinks(n, count, min_sep,
                                           SHELLBD_CROSSLINK_NEAREST, capture,
                                           r, rng, first, second, &err) ==
                    SHELLBD_OK,
                "%s", err.message);
  check_pairs(n, count, min_sep, first, second);
  shellbd_network geometry = {.n_beads = n};
  unsigned char *linked = calloc(n, 1);
  for (size_t k = 0; k < count; k++) {
    size_t a = first[k], b = second[k];
    double d = bead_dist(&geometry, r, a, b);
    ck_assert(d <= capture);
    int ok[2] = {1, 1};
    for (int side = 0; side < 2; side++) {
      size_t i = side ? b : a, j = side ? a : b;
      for (size_t q = 0; q < n; q++) {
        if (linked[q] || q == j || gap(i, q) < min_sep) continue;
        double dq = bead_dist(&geometry, r, i, q);
        if (dq < d || (dq == d && q < j)) ok[side] = 0;
      }
    }
    ck_assert_msg(ok[0] || ok[1], "pair %zu (%zu, %zu) is not a nearest pair",
                  k, a, b);
    linked[a] = linked[b] = 1;
  }
  /* a capture radius below every separation: nothing can be placed */
  ck_assert_int_eq(shellbd_polymer_crosslinks(n, 1, min_sep,
                                              SHELLBD_CROSSLINK_NEAREST, 1e-3,
                                              r, rng, first, second, &err),
                   SHELLBD_EINVAL);
  ck_assert_ptr_nonnull(strstr(err.message, "capture"));
  free(linked);
  free(r);
  gsl_rng_free(rng);
}
END_TEST

/* A hand-made network: 6 shell beads on the axes at distance 5, polymer
 * beads at chosen points. */
static shellbd_network *tether_network(void) {
  const double shell[6][3] = {{5, 0, 0}, {-5, 0, 0}, {0, 5, 0},
                              {0, -5, 0}, {0, 0, 5}, {0, 0, -5}};
  const double poly[4][3] = {{1.7, 0.3, 0}, {2.9, 0.1, 0.2},  /* both near +x */
                             {0, 0, -1.1}, {0, 0, 4.2}};     /* 4.2 > 5 - 1 */
  shellbd_network *net = shellbd_network_alloc(10);
  ck_assert_ptr_nonnull(net);
  for (size_t i = 0; i < 10; i++)
    for (int c = 0; c < 3; c++)
      net->r[c * 10 + i] = i < 6 ? shell[i][c] : poly[i - 6][c];
  net->n_species = 2;
  strcpy(net->species_table[1].name, "polymer");
  net->species_table[1].diameter = 0.8;
  net->species_table[1].k_exc = 200;
  for (size_t i = 6; i < 10; i++) net->species[i] = SHELLBD_SPECIES_POLYMER;
  return net;
}

START_TEST(test_tether_by_hand) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 97);
  shellbd_error err = {0};
  /* margin 1 around radius 5: beads 6, 7, 8 eligible, 9 (|r| = 4.2) not */
  shellbd_link_params link = { .kind = SHELLBD_BOND_PULL, .stiffness = 213.7,
                                .rest_rule = SHELLBD_REST_FIXED,
                                .rest_length = 0.9 };
  shellbd_network *net = tether_network();
  ck_assert_int_eq(shellbd_polymer_tether(net, 3, 5.0, 1.0, &link, rng, &err),
                   SHELLBD_OK);
  ck_assert_uint_eq(net->n_bonds, 3);
  int shell_used[6] = {0}, poly_used[4] = {0};
  for (size_t b = 0; b < 3; b++) {
    size_t p = net->bond_i[b], s = net->bond_j[b];
    ck_assert_uint_ge(p, 6);
    ck_assert_uint_lt(s, 6);
    ck_assert_uint_ne(p, 9);
    ck_assert_int_eq(net->bond_origin[b], SHELLBD_ORIGIN_TETHER);
    ck_assert_int_eq(net->bond_kind[b], SHELLBD_BOND_PULL);
    ck_assert(net->stiffness[b] == 213.7 && net->rest_length[b] == 0.9);
    /* nearest shell bead not used by an earlier tether */
    for (size_t q = 0; q < 6; q++)
      if (!shell_used[q])
        ck_assert(bead_dist(net, net->r, p, s) <=
                  bead_dist(net, net->r, p, q));
    ck_assert(!shell_used[s] && !poly_used[p - 6]);
    shell_used[s] = 1;
    poly_used[p - 6] = 1;
  }
  /* bead 8 (0, 0, -1.1) -> (0, 0, -5); of 6 and 7 near +x, the first drawn
   * takes (5, 0, 0) and the other the nearest remaining one */
  for (size_t b = 0; b < 3; b++)
    if (net->bond_i[b] == 8) ck_assert_uint_eq(net->bond_j[b], 5);
  ck_assert(shell_used[0]);
  shellbd_network_free(net);

  /* separation rule: rest = the distance at linking time */
  net = tether_network();
  link.rest_rule = SHELLBD_REST_SEPARATION;
  link.kind = SHELLBD_BOND_HARMONIC;
  ck_assert_int_eq(shellbd_polymer_tether(net, 1, 5.0, 0.5, &link, rng, &err),
                   SHELLBD_OK);
  ck_assert(net->rest_length[0] ==
            bead_dist(net, net->r, net->bond_i[0], net->bond_j[0]));
  ck_assert_int_eq(net->bond_kind[0], SHELLBD_BOND_HARMONIC);
  shellbd_network_free(net);

  /* too few eligible beads: 3 lie within 5 - 1, 4 requested */
  net = tether_network();
  ck_assert_int_eq(shellbd_polymer_tether(net, 4, 5.0, 1.0, &link, rng, &err),
                   SHELLBD_EINVAL);
  ck_assert_ptr_nonnull(strstr(err.message, "tethers"));
  /* margin 0: all 4 eligible */
  shellbd_network_free(net);
  net = tether_network();
  ck_assert_int_eq(shellbd_polymer_tether(net, 4, 5.0, 0.0, &link, rng, &err),
                   SHELLBD_OK);
  shellbd_network_free(net);
  gsl_rng_free(rng);
}
END_TEST

/* -------------------------------------------------------------- pull */

/* Two beads along the unit vector u at separation d; returns the energy and
 * the force on bead 0 projected on u (f . u, negative = attraction). */
static double pair_energy(shellbd_network *net, const double *u, double d,
                          double *f_along) {
  const double base[3] = {0.3172, -1.4459, 0.8803};
  for (int c = 0; c < 3; c++) {
    net->r[2 * c] = base[c] + d * u[c];
    net->r[2 * c + 1] = base[c];
  }
  double f[6];
  shellbd_energy e;
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, 0.0, NULL, f, &e),
                   SHELLBD_OK);
  /* Newton's third law, exactly (the same numbers added and subtracted) */
  for (int c = 0; c < 3; c++) ck_assert(f[2 * c] == -f[2 * c + 1]);
  if (f_along != NULL) *f_along = f[0] * u[0] + f[2] * u[1] + f[4] * u[2];
  return e.total;
}

static shellbd_network *pair_network(int kind, double k, double rest) {
  shellbd_network *net = shellbd_network_alloc(2);
  ck_assert_ptr_nonnull(net);
  net->species_table[0].k_exc = 0.0;  /* the bond alone */
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, rest, k, kind,
                                            SHELLBD_ORIGIN_CROSSLINK),
                   SHELLBD_OK);
  net->pole_min = 0;
  net->pole_max = 1;
  return net;
}

START_TEST(test_pull_at_rest) {
  const double k = 187.3;
  const double u[3] = {0.48, -0.6, 0.64};  /* unit: 0.2304+0.36+0.4096 = 1 */
  shellbd_network *net = pair_network(SHELLBD_BOND_PULL, k, 0.8731);
  /* "at the rest length" exactly: the rest length is the separation forces.c
   * computes from the coordinates placed at 0.8731 along u (which differs
   * from 0.8731 by rounding) */
  pair_energy(net, u, 0.8731, NULL);
  const double l = sqrt((net->r[0] - net->r[1]) * (net->r[0] - net->r[1]) +
                        (net->r[2] - net->r[3]) * (net->r[2] - net->r[3]) +
                        (net->r[4] - net->r[5]) * (net->r[4] - net->r[5]));
  net->rest_length[0] = l;
  double f0;
  /* at the rest length: no energy, no force */
  ck_assert(pair_energy(net, u, 0.8731, &f0) == 0.0);
  ck_assert(f0 == 0.0);
  /* compressed: nothing at all */
  for (double h = 1e-1; h > 1e-7; h /= 10) {
    double fm;
    ck_assert(pair_energy(net, u, l - h, &fm) == 0.0);
    ck_assert(fm == 0.0);
  }
  /* one-sided limits at d = l, for h -> 0:
   *   D+ U = (U(l+h) - U(l)) / h = k h / 2            -> 0
   *   D- U = (U(l) - U(l-h)) / h = 0
   * so U' is continuous (= 0) at l; the one-sided second differences
   *   D+^2 U = (U(l+2h) - 2 U(l+h) + U(l)) / h^2 = k  (U exactly quadratic)
   *   D-^2 U = (U(l) - 2 U(l-h) + U(l-2h)) / h^2 = 0
   * jump by k.  Rounding: U(l+h) ~ k h^2 carries a relative error of a few
   * eps plus that of d - l, whose absolute error is ~ eps l (the separation
   * is computed from coordinates of size ~1): the difference d - l = h has
   * a relative error ~ eps l / h, so D+^2 U is k (1 +- ~8 eps l / h). */
  for (double h = 1e-1; h > 1e-6; h /= 10) {
    double up1 = pair_energy(net, u, l + h, NULL);
    double up2 = pair_energy(net, u, l + 2 * h, NULL);
    double dn1 = pair_energy(net, u, l - h, NULL);
    double dn2 = pair_energy(net, u, l - 2 * h, NULL);
    double tol = k * 64 * DBL_EPSILON * (l + 3) / h;
    ck_assert_close((up1 - 0.0) / h, 0.5 * k * h, tol * h);
    ck_assert((0.0 - dn1) / h == 0.0);
    ck_assert_close((up2 - 2 * up1 + 0.0) / (h * h), k, tol);
    ck_assert((0.0 - 2 * dn1 + dn2) / (h * h) == 0.0);
    /* the force itself is continuous: -k h on the stretched side */
    double fp;
    pair_energy(net, u, l + h, &fp);
    ck_assert_close(fp, -k * h, tol * h);
  }
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_pull_around_rest) {
  /* away from the kink U is one smooth quadratic on each side: the central
   * difference (U(d+h) - U(d-h)) / 2h is exact up to rounding,
   * ~ 4 eps U / h + k * (eps l): tol 1e-6 at h = 1e-5 for U <= 10 */
  const double k = 187.3, l = 0.8731, h = 1e-5;
  const double u[3] = {-0.36, 0.48, 0.8};
  const double offsets[] = {-0.2113, -0.0371, -3e-5, 3e-5, 0.0419, 0.1877};
  for (int kind = 0; kind < 2; kind++) {
    shellbd_network *net = pair_network(kind, k, l);
    for (size_t t = 0; t < sizeof offsets / sizeof offsets[0]; t++) {
      double d = l + offsets[t], f;
      double U = pair_energy(net, u, d, &f);
      double dU = (pair_energy(net, u, d + h, NULL) -
                   pair_energy(net, u, d - h, NULL)) / (2 * h);
      /* f on bead 0 along u is -dU/dd */
      ck_assert_close(f, -dU, 1e-6);
      double expect = (kind == SHELLBD_BOND_HARMONIC || d > l)
                          ? 0.5 * k * offsets[t] * offsets[t] : 0.0;
      ck_assert_close(U, expect, 64 * DBL_EPSILON * k);
      /* the second difference: k on a stretched or harmonic bond, 0 on a
       * compressed pull bond; rounding ~ 4 eps U / h^2 ~ 1e-4 relative */
      double d2 = (pair_energy(net, u, d + h, NULL) - 2 * U +
                   pair_energy(net, u, d - h, NULL)) / (h * h);
      double k_expect = (kind == SHELLBD_BOND_HARMONIC || d > l) ? k : 0.0;
      ck_assert_close(d2, k_expect, 1e-3 * k);
    }
    shellbd_network_free(net);
  }
}
END_TEST

/* Reduced relaxations for the invariants that do not depend on them. */
static void short_params(shellbd_polymer_params *p, int preset,
                         unsigned long seed) {
  shellbd_nucleus_params_default(p, preset);
  p->shell.seed = seed;
  p->shell.tau_build = 4;
  p->tau_polymer = 2;
  if (p->tau_tether > 0) p->tau_tether = 2;
}

static shellbd_network *build(const shellbd_polymer_params *p) {
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  int status = shellbd_build_nucleus(p, &net, &err);
  ck_assert_msg(status == SHELLBD_OK, "build: %s", err.message);
  return net;
}

START_TEST(test_pull_gradient) {
  /* the whole gradient of a small authors-code nucleus (pull chain,
   * cross-links and tethers, two species, code mixing) after a random
   * displacement of every bead by up to 0.05 a, so that bonds sit on both
   * sides of their rest lengths.  Central differences of U with h = 1e-7:
   * U is piecewise quadratic, so the difference is exact unless a kink
   * (a bond at its rest length, a pair at contact) lies within h of the
   * point (probability ~ 1e-5 per coordinate); rounding of U (~1e2 f0 a,
   * eps ~ 2e-16, some 1e3 terms) is ~ 1e-12, divided by 2h: 1e-5.  tol
   * 1e-4 f0; h = 1e-7 keeps the error of a kink within h of the point,
   * at most k h / 2 = 1e-5 for k = 200, below it too. */
  shellbd_polymer_params p;
  short_params(&p, SHELLBD_PRESET_AUTHORS_CODE, 3);
  p.shell.beads = 300;
  p.shell.radius = sqrt(300.0 / 20.0);
  p.beads = 120;
  p.crosslinks = 9;
  p.tethers = 10;
  p.tether_margin = 1.2;
  shellbd_network *net = build(&p);
  const size_t n = net->n_beads;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2385);
  for (size_t q = 0; q < 3 * n; q++)
    net->r[q] += 0.05 * (2 * gsl_rng_uniform(rng) - 1);
  double *f = malloc(3 * n * sizeof *f), *r = malloc(3 * n * sizeof *r);
  const double tension = 23.85, h = 1e-7;
  ck_assert_int_eq(shellbd_forces_compute(net, net->r, tension, NULL, f, NULL),
                   SHELLBD_OK);
  size_t slack = 0;
  for (size_t b = 0; b < net->n_bonds; b++)
    if (net->bond_kind[b] == SHELLBD_BOND_PULL &&
        bead_dist(net, net->r, net->bond_i[b], net->bond_j[b]) <=
            net->rest_length[b])
      slack++;
  ck_assert_msg(slack > 10, "only %zu slack pull bonds: the test needs both "
                "sides", slack);
  for (int t = 0; t < 150; t++) {
    /* polymer coordinates twice as often: they carry the pull bonds */
    size_t bead = t % 3 ? net->n_beads - 1 - gsl_rng_uniform_int(rng, p.beads)
                        : gsl_rng_uniform_int(rng, n);
    size_t q = (size_t)(t % 3) * n + bead;
    shellbd_energy ep, em;
    memcpy(r, net->r, 3 * n * sizeof *r);
    r[q] += h;
    shellbd_forces_compute(net, r, tension, NULL, NULL, &ep);
    r[q] -= 2 * h;
    shellbd_forces_compute(net, r, tension, NULL, NULL, &em);
    ck_assert_close(f[q], -(ep.total - em.total) / (2 * h), 1e-4);
  }
  free(f);
  free(r);
  gsl_rng_free(rng);
  shellbd_network_free(net);
}
END_TEST

/* -------------------------------------------------------------- nucleus */

/* The shell's local radius in the direction u from its centroid c: the mean
 * distance from c of the three shell beads nearest to u in angle (the
 * shell's surface there, interpolated; with a shell dimpled by its tethers
 * a single bead of a dimple can sit deeper than a polymer bead beside it,
 * so no single bead is the surface). */
static double local_radius(const shellbd_network *net, const double *c,
                           const double *u) {
  const size_t n = net->n_beads;
  double best_cos[3] = {-2, -2, -2}, best_len[3] = {0, 0, 0};
  for (size_t i = 0; i < n; i++) {
    if (net->species[i] != SHELLBD_SPECIES_SHELL) continue;
    double d[3] = {net->r[i] - c[0], net->r[n + i] - c[1],
                   net->r[2 * n + i] - c[2]};
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double cosine = (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / len;
    for (int k = 0; k < 3; k++)
      if (cosine > best_cos[k]) {
        for (int m = 2; m > k; m--) {
          best_cos[m] = best_cos[m - 1];
          best_len[m] = best_len[m - 1];
        }
        best_cos[k] = cosine;
        best_len[k] = len;
        break;
      }
  }
  return (best_len[0] + best_len[1] + best_len[2]) / 3;
}

/* Every polymer bead is closer to the shell's centroid than the shell's
 * local radius in its direction. */
static void check_inside(const shellbd_network *net) {
  const size_t n = net->n_beads;
  double c[3] = {0, 0, 0};
  size_t ns = 0;
  for (size_t i = 0; i < n; i++)
    if (net->species[i] == SHELLBD_SPECIES_SHELL) {
      for (int k = 0; k < 3; k++) c[k] += net->r[k * n + i];
      ns++;
    }
  for (int k = 0; k < 3; k++) c[k] /= (double)ns;
  for (size_t i = 0; i < n; i++) {
    if (net->species[i] != SHELLBD_SPECIES_POLYMER) continue;
    double d[3] = {net->r[i] - c[0], net->r[n + i] - c[1],
                   net->r[2 * n + i] - c[2]};
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double u[3] = {d[0] / len, d[1] / len, d[2] / len};
    double local = local_radius(net, c, u);
    ck_assert_msg(len < local, "polymer bead %zu at %.4f from the centre, "
                  "shell there at %.4f", i, len, local);
  }
}

static void check_nucleus(const shellbd_network *net,
                          const shellbd_polymer_params *p, int link_time) {
  const size_t ns = p->shell.beads, np = p->beads, n = ns + np;
  shellbd_error err = {0};
  ck_assert_uint_eq(net->n_beads, n);
  ck_assert_msg(shellbd_network_validate(net, &err) == SHELLBD_OK, "%s",
                err.message);
  for (size_t i = 0; i < n; i++)
    ck_assert_int_eq(net->species[i], i < ns ? SHELLBD_SPECIES_SHELL
                                             : SHELLBD_SPECIES_POLYMER);
  /* species and the pair rules: contacts 0.8 and (1 + 0.8)/2 = 0.9; k_exc,p
   * = 200; shell-polymer 100*200/300 (paper) or twice that (code) */
  ck_assert_uint_eq(net->n_species, 2);
  ck_assert_str_eq(net->species_table[1].name, "polymer");
  double k, contact;
  shellbd_network_pair(net, 1, 1, &k, &contact);
  ck_assert_close(contact, 0.8, 4 * DBL_EPSILON);
  ck_assert(k == p->k_exc);
  shellbd_network_pair(net, 0, 1, &k, &contact);
  ck_assert_close(contact, 0.9, 4 * DBL_EPSILON);
  double inter = p->shell.k_exc * p->k_exc / (p->shell.k_exc + p->k_exc);
  ck_assert_close(k, p->shell.mixing == SHELLBD_MIXING_CODE ? 2 * inter : inter,
                  1e-12 * inter);
  /* bonds by origin, in the documented order: shell + connect, chain,
   * cross-links, tethers */
  size_t b = 0;
  while (b < net->n_bonds && net->bond_origin[b] <= SHELLBD_ORIGIN_CONNECT) {
    ck_assert_uint_lt(net->bond_i[b], ns);
    ck_assert_uint_lt(net->bond_j[b], ns);
    b++;
  }
  size_t shell_bonds = b;
  ck_assert_uint_gt(shell_bonds, (size_t)p->shell.z * ns / 2 - 1);
  /* chain connectivity: exactly the bonds (N + k, N + k + 1) */
  for (size_t k2 = 0; k2 + 1 < np; k2++, b++) {
    ck_assert_int_eq(net->bond_origin[b], SHELLBD_ORIGIN_CHAIN);
    ck_assert_uint_eq(net->bond_i[b], ns + k2);
    ck_assert_uint_eq(net->bond_j[b], ns + k2 + 1);
    ck_assert_int_eq(net->bond_kind[b], p->chain.kind);
    ck_assert(net->stiffness[b] == p->chain.stiffness);
    ck_assert(net->rest_length[b] == p->chain.rest_length);
  }
  /* cross-links: count, spacing rule, one per bead, full stiffness */
  unsigned char *linked = calloc(n, 1);
  for (size_t k2 = 0; k2 < p->crosslinks; k2++, b++) {
    ck_assert_int_eq(net->bond_origin[b], SHELLBD_ORIGIN_CROSSLINK);
    size_t i = net->bond_i[b], j = net->bond_j[b];
    ck_assert(i >= ns && j >= ns);
    ck_assert_uint_ge(gap(i, j), p->crosslink_min_separation);
    ck_assert(!linked[i] && !linked[j]);
    linked[i] = linked[j] = 1;
    ck_assert_int_eq(net->bond_kind[b], p->crosslink.kind);
    ck_assert(net->stiffness[b] == p->crosslink.stiffness);
    ck_assert(net->rest_length[b] == p->crosslink.rest_length);
  }
  /* tethers: count, one per polymer bead and per shell bead; at linking
   * time (link_time: no motion since) the partner is the nearest shell bead
   * not taken by an earlier tether and the bead lies within R - margin */
  memset(linked, 0, n);
  for (size_t k2 = 0; k2 < p->tethers; k2++, b++) {
    ck_assert_int_eq(net->bond_origin[b], SHELLBD_ORIGIN_TETHER);
    size_t i = net->bond_i[b], j = net->bond_j[b];
    ck_assert(i >= ns && j < ns);
    ck_assert(!linked[i] && !linked[j]);
    linked[i] = linked[j] = 1;
    ck_assert_int_eq(net->bond_kind[b], p->tether.kind);
    ck_assert(net->stiffness[b] == p->tether.stiffness);
    double d = bead_dist(net, net->r, i, j);
    if (p->tether.rest_rule == SHELLBD_REST_FIXED)
      ck_assert(net->rest_length[b] == p->tether.rest_length);
    else if (link_time)
      ck_assert_close(net->rest_length[b], d, 8 * DBL_EPSILON * d);
    if (link_time) {
      ck_assert(bead_norm(net->r, n, i) <=
                p->shell.radius - p->tether_margin);
      for (size_t q = 0; q < ns; q++)
        if (!linked[q] || q == j)
          ck_assert_msg(d <= bead_dist(net, net->r, i, q),
                        "tether %zu: shell bead %zu is nearer to %zu than "
                        "%zu", k2, q, i, j);
    }
  }
  ck_assert_uint_eq(b, net->n_bonds);
  free(linked);
  /* poles: the extremal shell beads along x */
  ck_assert_uint_lt(net->pole_min, ns);
  ck_assert_uint_lt(net->pole_max, ns);
  for (size_t i = 0; i < ns; i++) {
    ck_assert(net->r[i] >= net->r[net->pole_min]);
    ck_assert(net->r[i] <= net->r[net->pole_max]);
  }
  /* the summary agrees */
  shellbd_polymer_summary s;
  shellbd_polymer_summarize(net, net->r, &s);
  ck_assert_uint_eq(s.polymer_beads, np);
  ck_assert_uint_eq(s.chain_bonds, np - 1);
  ck_assert_uint_eq(s.crosslinks, p->crosslinks);
  ck_assert_uint_eq(s.tethers, p->tethers);
  ck_assert(s.radius_of_gyration > 0 && s.radius_of_gyration < s.max_radius);
  check_inside(net);
}

START_TEST(test_nucleus_short) {
  /* _i: 0 paper, 1 authors-code, 2 authors-code with tau_tether = 0 (the
   * tethers seen at linking time) */
  int preset = _i ? SHELLBD_PRESET_AUTHORS_CODE : SHELLBD_PRESET_PAPER;
  shellbd_polymer_params p;
  short_params(&p, preset, 1234567 + (unsigned long)_i);
  if (_i == 2) p.tau_tether = 0;
  shellbd_network *net = build(&p);
  check_nucleus(net, &p, p.tau_tether == 0);
  ck_assert_str_eq(shellbd_meta_get(net->meta, "model"), "nucleus");
  ck_assert_str_eq(shellbd_meta_get(net->meta, "nucleus.tether.rest"),
                   _i ? "0.90000000000000002" : "separation");
  /* a file round trip keeps everything */
  FILE *f = tmpfile();
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(shellbd_network_write(f, net), SHELLBD_OK);
  rewind(f);
  shellbd_network *back = NULL;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_network_read_stream(f, "nucleus.net", &back, &err) ==
                    SHELLBD_OK, "%s", err.message);
  fclose(f);
  ck_assert_uint_eq(back->n_bonds, net->n_bonds);
  ck_assert(memcmp(back->r, net->r, 3 * net->n_beads * sizeof *net->r) == 0);
  ck_assert(memcmp(back->bond_kind, net->bond_kind,
                   net->n_bonds * sizeof *net->bond_kind) == 0);
  ck_assert(memcmp(back->bond_origin, net->bond_origin,
                   net->n_bonds * sizeof *net->bond_origin) == 0);
  ck_assert(back->species_table[1].diameter == 0.8);
  shellbd_network_free(back);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_nucleus_full) {
  /* production relaxations: the polymer ends inside the shell (and every
   * other invariant), for each preset */
  int preset = _i ? SHELLBD_PRESET_AUTHORS_CODE : SHELLBD_PRESET_PAPER;
  shellbd_polymer_params p;
  shellbd_nucleus_params_default(&p, preset);
  p.shell.seed = 59;
  shellbd_network *net = build(&p);
  check_nucleus(net, &p, p.tau_tether == 0);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_nucleus_nearest) {
  shellbd_polymer_params p;
  short_params(&p, SHELLBD_PRESET_PAPER, 808);
  p.crosslink_rule = SHELLBD_CROSSLINK_NEAREST;
  shellbd_network *net = build(&p);
  check_nucleus(net, &p, 1);
  ck_assert_str_eq(shellbd_meta_get(net->meta, "nucleus.crosslink_rule"),
                   "nearest");
  shellbd_network_free(net);
}
END_TEST

static void assert_same(const shellbd_network *a, const shellbd_network *b) {
  ck_assert_uint_eq(a->n_beads, b->n_beads);
  ck_assert_uint_eq(a->n_bonds, b->n_bonds);
  size_t n = a->n_beads, m = a->n_bonds;
  ck_assert(memcmp(a->r, b->r, 3 * n * sizeof *a->r) == 0);
  ck_assert(memcmp(a->bond_i, b->bond_i, m * sizeof *a->bond_i) == 0);
  ck_assert(memcmp(a->bond_j, b->bond_j, m * sizeof *a->bond_j) == 0);
  ck_assert(memcmp(a->rest_length, b->rest_length, m * sizeof(double)) == 0);
  ck_assert(memcmp(a->stiffness, b->stiffness, m * sizeof(double)) == 0);
  ck_assert(memcmp(a->bond_kind, b->bond_kind, m * sizeof(int)) == 0);
  ck_assert(memcmp(a->bond_origin, b->bond_origin, m * sizeof(int)) == 0);
  ck_assert_uint_eq(a->pole_min, b->pole_min);
  ck_assert_uint_eq(a->pole_max, b->pole_max);
}

START_TEST(test_reproducible) {
  shellbd_polymer_params p;
  short_params(&p, _i ? SHELLBD_PRESET_AUTHORS_CODE : SHELLBD_PRESET_PAPER,
               918273);
  p.shell.beads = 400;
  p.shell.radius = sqrt(400.0 / 20.0);
  p.beads = 150;
  p.crosslinks = 14;
  p.tethers = 11;
  p.tether_margin = 1.5;
  shellbd_network *a = build(&p), *b = build(&p);
  assert_same(a, b);  /* bit for bit for one seed */
  p.shell.seed++;
  shellbd_network *c = build(&p);
  ck_assert(memcmp(a->r, c->r, 3 * a->n_beads * sizeof *a->r) != 0);
  shellbd_network_free(a);
  shellbd_network_free(b);
  shellbd_network_free(c);
}
END_TEST

START_TEST(test_no_polymer_is_the_shell) {
  /* two code paths that must agree: the nucleus builder without polymer and
   * shellbd_build_shell (same draws, same relaxation arithmetic, same
   * bonding) */
  shellbd_polymer_params p;
  shellbd_nucleus_params_default(&p, _i ? SHELLBD_PRESET_AUTHORS_CODE
                                        : SHELLBD_PRESET_PAPER);
  p.shell.beads = 250;
  p.shell.radius = sqrt(250.0 / 20.0);
  p.shell.tau_build = 10;
  p.shell.seed = 31337;
  p.beads = 0;
  p.crosslinks = 0;
  p.tethers = 0;
  shellbd_network *nucleus = build(&p), *shell = NULL;
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_build_shell(&p.shell, &shell, &err), SHELLBD_OK);
  assert_same(nucleus, shell);
  shellbd_network_free(nucleus);
  shellbd_network_free(shell);
}
END_TEST

START_TEST(test_observables_exclude_polymer) {
  shellbd_polymer_params p;
  short_params(&p, SHELLBD_PRESET_PAPER, 4242);
  p.shell.beads = 300;
  p.shell.radius = sqrt(300.0 / 20.0);
  p.beads = 100;
  p.crosslinks = 8;
  p.tethers = 6;
  p.tether_margin = 1.0;
  shellbd_network *net = build(&p);
  shellbd_observables a, b, c;
  ck_assert_int_eq(shellbd_observe(net, net->r, &a), SHELLBD_OK);
  /* move every polymer bead far out along x, y and z: nothing changes */
  const size_t n = net->n_beads;
  double *r = malloc(3 * n * sizeof *r);
  memcpy(r, net->r, 3 * n * sizeof *r);
  for (size_t i = p.shell.beads; i < n; i++)
    for (int k = 0; k < 3; k++) r[k * n + i] += 987.65;
  ck_assert_int_eq(shellbd_observe(net, r, &b), SHELLBD_OK);
  ck_assert(memcmp(&a, &b, sizeof a) == 0);
  /* and the shell alone gives the same numbers */
  shellbd_network *alone = shellbd_network_alloc(p.shell.beads);
  for (int k = 0; k < 3; k++)
    memcpy(alone->r + k * p.shell.beads, net->r + k * n,
           p.shell.beads * sizeof *r);
  alone->pole_min = net->pole_min;
  alone->pole_max = net->pole_max;
  ck_assert_int_eq(shellbd_observe(alone, alone->r, &c), SHELLBD_OK);
  ck_assert(memcmp(&a, &c, sizeof a) == 0);
  free(r);
  shellbd_network_free(alone);
  shellbd_network_free(net);
}
END_TEST

/* ------------------------------------------------------------- record */

/* Every nucleus field of a and b equal (the shell's are not recorded). */
static void assert_same_nucleus(const shellbd_polymer_params *a,
                                const shellbd_polymer_params *b) {
  ck_assert_uint_eq(a->beads, b->beads);
  ck_assert(a->diameter == b->diameter && a->k_exc == b->k_exc);
  ck_assert(a->walk_step == b->walk_step);
  ck_assert(a->confine_margin == b->confine_margin);
  ck_assert(a->tau_polymer == b->tau_polymer);
  ck_assert_uint_eq(a->crosslinks, b->crosslinks);
  ck_assert_uint_eq(a->crosslink_min_separation, b->crosslink_min_separation);
  ck_assert_int_eq(a->crosslink_rule, b->crosslink_rule);
  ck_assert(a->capture_radius == b->capture_radius);
  ck_assert_uint_eq(a->tethers, b->tethers);
  ck_assert(a->tether_margin == b->tether_margin);
  ck_assert(a->tau_tether == b->tau_tether);
  const shellbd_link_params *la[3] = {&a->chain, &a->crosslink, &a->tether};
  const shellbd_link_params *lb[3] = {&b->chain, &b->crosslink, &b->tether};
  for (int k = 0; k < 3; k++) {
    ck_assert_int_eq(la[k]->kind, lb[k]->kind);
    ck_assert(la[k]->stiffness == lb[k]->stiffness);
    ck_assert_int_eq(la[k]->rest_rule, lb[k]->rest_rule);
    if (la[k]->rest_rule == SHELLBD_REST_FIXED)
      ck_assert(la[k]->rest_length == lb[k]->rest_length);
  }
}

/* A nucleus unlike either preset's defaults: high-entropy values, the
 * nearest rule, separation rest lengths. */
static void odd_nucleus(shellbd_polymer_params *p, int preset) {
  shellbd_nucleus_params_default(p, preset);
  p->beads = 123;
  p->diameter = 0.7385;
  p->k_exc = 238.5;
  p->walk_step = 0.61803398874989485;
  p->confine_margin = 0.4142;
  p->tau_polymer = 12.5;
  p->chain.stiffness = 211.7;
  p->crosslinks = 17;
  p->crosslink_min_separation = 6;
  p->crosslink_rule = SHELLBD_CROSSLINK_NEAREST;
  p->capture_radius = 1.2345;
  p->crosslink.rest_rule = SHELLBD_REST_SEPARATION;
  p->tethers = 9;
  p->tether_margin = 1.0 / 3.0;
  p->tether.kind = SHELLBD_BOND_PULL;
  p->tether.stiffness = 1e-3 * 2385;
  p->tau_tether = 7.25;
}

START_TEST(test_record_roundtrip) {
  /* _i: 0, 1 the presets' defaults; 2, 3 odd values on each */
  shellbd_polymer_params p, q;
  int preset = _i % 2 ? SHELLBD_PRESET_AUTHORS_CODE : SHELLBD_PRESET_PAPER;
  if (_i < 2)
    shellbd_nucleus_params_default(&p, preset);
  else
    odd_nucleus(&p, preset);
  shellbd_meta *m = shellbd_meta_alloc();
  ck_assert_ptr_nonnull(m);
  ck_assert_int_eq(shellbd_nucleus_params_record(m, &p), SHELLBD_OK);
  /* read into the other preset's defaults: every field must be overwritten */
  shellbd_nucleus_params_default(&q, _i % 2 ? SHELLBD_PRESET_PAPER
                                            : SHELLBD_PRESET_AUTHORS_CODE);
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_nucleus_params_read(m, &q, "m", &err), SHELLBD_OK);
  assert_same_nucleus(&p, &q);
  shellbd_meta_free(m);
}
END_TEST

/* Keys whose absence or corruption the reader must name. */
static const char *const read_bad[][2] = {
  {"nucleus.tethers", NULL},
  {"nucleus.polymer_beads", "12.5"},
  {"nucleus.walk_step", "fast"},
  {"nucleus.chain.kind", "spring"},
  {"nucleus.tether.rest", "long"},
  {"nucleus.crosslink_rule", "closest"},
  {"nucleus.crosslink.stiffness", "nan"},
};

START_TEST(test_record_refused) {
  shellbd_polymer_params p, q;
  shellbd_nucleus_params_default(&p, SHELLBD_PRESET_AUTHORS_CODE);
  shellbd_meta *full = shellbd_meta_alloc(), *m = shellbd_meta_alloc();
  ck_assert_ptr_nonnull(full);
  ck_assert_ptr_nonnull(m);
  ck_assert_int_eq(shellbd_nucleus_params_record(full, &p), SHELLBD_OK);
  /* copy every key except the one removed (value NULL) or replaced */
  const char *key = read_bad[_i][0], *value = read_bad[_i][1];
  for (size_t k = 0; k < shellbd_meta_count(full); k++) {
    const char *kk = shellbd_meta_key(full, k);
    if (strcmp(kk, key) == 0 && value == NULL) continue;
    ck_assert_int_eq(shellbd_meta_set(m, kk, strcmp(kk, key) == 0
                                                 ? value
                                                 : shellbd_meta_value(full, k)),
                     SHELLBD_OK);
  }
  q = p;
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_nucleus_params_read(m, &q, "plan.txt", &err),
                   SHELLBD_EFORMAT);
  ck_assert_msg(strstr(err.message, key) != NULL &&
                    strstr(err.message, "plan.txt") != NULL,
                "message '%s' names neither %s nor the file", err.message, key);
  shellbd_meta_free(full);
  shellbd_meta_free(m);
}
END_TEST

START_TEST(test_sweep_plan_nucleus) {
  char dir[512], path[600];
  tu_mkdtemp(dir, sizeof dir);
  snprintf(path, sizeof path, "%s/plan.txt", dir);
  shellbd_sweep_plan plan, back;
  shellbd_error err = {0};
  char empty[40], filled[40], other[40], loaded[40];
  shellbd_sweep_plan_default(&plan);
  plan.forces[1] = 23.85;
  plan.n_forces = 2;
  ck_assert_int_eq(shellbd_sweep_plan_finish(&plan, &err), SHELLBD_OK);
  ck_assert_int_eq(shellbd_sweep_interior(&plan, empty, sizeof empty),
                   SHELLBD_OK);
  ck_assert_str_eq(empty, "empty");
  /* an empty plan round-trips as empty */
  ck_assert_int_eq(shellbd_sweep_plan_save(path, &plan, "test", &err),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_sweep_plan_load(path, &back, &err), SHELLBD_OK);
  ck_assert_int_eq(back.nucleus, 0);
  /* a filled one: every nucleus field and the interior survive */
  plan.nucleus = 1;
  odd_nucleus(&plan.polymer, SHELLBD_PRESET_PAPER);
  plan.beads[0] = 400;
  plan.radius[0] = sqrt(20.0);
  plan.polymer.tether_margin = 1.5;
  ck_assert_int_eq(shellbd_sweep_plan_finish(&plan, &err), SHELLBD_OK);
  ck_assert_int_eq(shellbd_sweep_interior(&plan, filled, sizeof filled),
                   SHELLBD_OK);
  ck_assert_uint_eq(strlen(filled), strlen("nucleus-") + 16);
  ck_assert(strncmp(filled, "nucleus-", 8) == 0);
  ck_assert_int_eq(shellbd_sweep_plan_save(path, &plan, "test", &err),
                   SHELLBD_OK);
  ck_assert_int_eq(shellbd_sweep_plan_load(path, &back, &err), SHELLBD_OK);
  ck_assert_int_eq(back.nucleus, 1);
  assert_same_nucleus(&plan.polymer, &back.polymer);
  ck_assert_int_eq(shellbd_sweep_interior(&back, loaded, sizeof loaded),
                   SHELLBD_OK);
  ck_assert_str_eq(loaded, filled);
  /* the task description carries it; the seed key does not (paired seeds) */
  shellbd_sweep_task task;
  ck_assert_int_eq(shellbd_sweep_task_describe(&back, 0, &task), SHELLBD_OK);
  ck_assert_str_eq(task.interior, filled);
  ck_assert_ptr_null(strstr(task.point_key, "nucleus"));
  /* one parameter changed by one part in 10^9: another digest */
  plan.polymer.tether.stiffness *= 1 + 1e-9;
  ck_assert_int_eq(shellbd_sweep_interior(&plan, other, sizeof other),
                   SHELLBD_OK);
  ck_assert_str_ne(other, filled);
  /* nucleus must be 0 or 1; a nucleus plan missing a key is refused */
  char *text = tu_slurp(path);
  ck_assert_ptr_nonnull(text);
  size_t length = strlen(text);
  char *bad = malloc(length + 32);
  snprintf(bad, length + 32, "%snucleus = 2\n", text);
  tu_write_file(path, bad);
  ck_assert_int_eq(shellbd_sweep_plan_load(path, &back, &err), SHELLBD_EFORMAT);
  ck_assert_ptr_nonnull(strstr(err.message, "nucleus"));
  char *cut = strstr(text, "nucleus.tethers = ");
  ck_assert_ptr_nonnull(cut);
  char *eol = strchr(cut, '\n');
  memmove(cut, eol + 1, strlen(eol + 1) + 1);
  tu_write_file(path, text);
  ck_assert_int_eq(shellbd_sweep_plan_load(path, &back, &err), SHELLBD_EFORMAT);
  ck_assert_ptr_nonnull(strstr(err.message, "nucleus.tethers"));
  /* an impossible nucleus for the plan's shell is refused by finish */
  plan.polymer.crosslinks = 62;  /* 2 N_c = 124 > N_p = 123 */
  ck_assert_int_eq(shellbd_sweep_plan_finish(&plan, &err), SHELLBD_EINVAL);
  free(bad);
  free(text);
  tu_rmdir_all(dir);
}
END_TEST

static Suite *polymer_suite(void) {
  Suite *s = suite_create("polymer");
  TCase *tc = tcase_create("params");
  tcase_add_test(tc, test_defaults_paper);
  tcase_add_test(tc, test_defaults_code);
  tcase_add_loop_test(tc, test_params_refused, 0,
                      (int)(sizeof bad_word / sizeof bad_word[0]));
  tcase_add_test(tc, test_params_edges);
  suite_add_tcase(s, tc);

  tc = tcase_create("steps");
  tcase_add_test(tc, test_walk);
  tcase_add_test(tc, test_crosslinks_random);
  tcase_add_test(tc, test_crosslinks_nearest);
  tcase_add_test(tc, test_tether_by_hand);
  suite_add_tcase(s, tc);

  tc = tcase_create("pull");
  tcase_set_timeout(tc, 60);  /* the gradient test builds a small nucleus */
  tcase_add_test(tc, test_pull_at_rest);
  tcase_add_test(tc, test_pull_around_rest);
  tcase_add_test(tc, test_pull_gradient);
  suite_add_tcase(s, tc);

  tc = tcase_create("nucleus");
  /* short builds ~0.5 s, full ones ~10 s each here; generous for slow
   * machines */
  tcase_set_timeout(tc, 300);
  tcase_add_loop_test(tc, test_nucleus_short, 0, 3);
  tcase_add_test(tc, test_nucleus_nearest);
  tcase_add_loop_test(tc, test_reproducible, 0, 2);
  tcase_add_loop_test(tc, test_no_polymer_is_the_shell, 0, 2);
  tcase_add_test(tc, test_observables_exclude_polymer);
  tcase_add_loop_test(tc, test_nucleus_full, 0, 2);
  suite_add_tcase(s, tc);

  tc = tcase_create("record");
  tcase_add_loop_test(tc, test_record_roundtrip, 0, 4);
  tcase_add_loop_test(tc, test_record_refused, 0,
                      (int)(sizeof read_bad / sizeof read_bad[0]));
  tcase_add_test(tc, test_sweep_plan_nucleus);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(polymer_suite()); }
