/* tests/check_network.c: network.h, the bead-spring network and its file
 * format.
 *
 *  core       allocation defaults, add_bond, degrees, components, pair
 *             parameters under both mixing rules, poles, validate, clone;
 *  roundtrip  write/read and save/read reproduce every array bit for bit
 *             (awkward doubles: 1/3, 1e-300, -0.0, DBL_MAX-sized values);
 *  malformed  every broken file is refused with SHELLBD_EFORMAT (SHELLBD_EIO
 *             for a missing file) and a message "NAME:LINE: ..." naming the
 *             file and the offending line.  The broken files are made by
 *             editing, in memory, the text that shellbd_network_write wrote
 *             for a valid network, locating lines by section markers and
 *             header keys, so the cases do not depend on header details. */
#define _GNU_SOURCE
#include <float.h>
#include <stdint.h>
#include "shellbd.h"
#include "testutil.h"

/* ------------------------------------------------------------- fixtures */

#define tmpdir tu_dir  /* a fresh directory per test (testutil.h) */

enum { AWK_N = 7 };

/* A network of 7 beads with awkward doubles, two species, every bond kind
 * and origin, PAPER mixing and metadata with '=' and '#' in a value. */
static shellbd_network *awkward_network(void) {
  shellbd_network *net = shellbd_network_alloc(AWK_N);
  ck_assert_ptr_nonnull(net);
  const size_t n = AWK_N;
  const double x[AWK_N] = {1.0 / 3.0, 1e-300, -0.0, -2.385e7, 0.1, M_PI,
                           1.0000000000000002};
  const double y[AWK_N] = {-0.0, 2.0 / 3.0, 1e-300, 0.7, -1.0 / 3.0,
                           6.02214076e23, -1.7976931348623157e308};
  const double z[AWK_N] = {2.385, -0.0, 1e-300, 1e300, 0.0, -5e-17,
                           123456789.01234567};
  for (size_t i = 0; i < n; i++) {
    net->r[i] = x[i];
    net->r[n + i] = y[i];
    net->r[2 * n + i] = z[i];
  }
  net->n_species = 2;
  snprintf(net->species_table[1].name, sizeof net->species_table[1].name,
           "poly_mer-2");
  net->species_table[1].diameter = 0.8;
  net->species_table[1].k_exc = 213.7;
  net->species_table[0].k_exc = 97.3;
  net->species[1] = 1;
  net->species[4] = 1;
  net->mixing = SHELLBD_MIXING_PAPER;
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 1.0 / 3.0, 2.385,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 1, 2, 0.0, 1e-300,
                                            SHELLBD_BOND_PULL,
                                            SHELLBD_ORIGIN_CHAIN), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 2, 3, 0.8, 200.0,
                                            SHELLBD_BOND_PULL,
                                            SHELLBD_ORIGIN_CROSSLINK), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 3, 4, 0.9, 0.0,
                                            SHELLBD_BOND_PULL,
                                            SHELLBD_ORIGIN_TETHER), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 4, 5, 1.2345678901234567,
                                            100.0, SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_CONNECT), SHELLBD_OK);
  ck_assert_int_eq(shellbd_network_add_bond(net, 6, 0, 2.0 / 7.0, 97.3,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL), SHELLBD_OK);
  shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
  ck_assert_int_eq(shellbd_meta_set(net->meta, "seed", "57"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set(net->meta, "note", "a = b # c"), SHELLBD_OK);
  ck_assert_int_eq(shellbd_meta_set_double(net->meta, "tension", 1.0 / 3.0),
                   SHELLBD_OK);
  shellbd_error err = {0};
  ck_assert_msg(shellbd_network_validate(net, &err) == SHELLBD_OK, "%s",
                err.message);
  return net;
}

#define ARRAY_EQ(a, b, count)                                              \
  ck_assert_msg(memcmp((a), (b), (count) * sizeof *(a)) == 0,              \
                "%s differs after the round trip", #a)

/* Every array bit for bit, and every metadata entry of a in b in order. */
static void assert_networks_identical(const shellbd_network *a,
                                      const shellbd_network *b) {
  ck_assert_uint_eq(a->n_beads, b->n_beads);
  ck_assert_uint_eq(a->n_bonds, b->n_bonds);
  ARRAY_EQ(a->r, b->r, 3 * a->n_beads);
  ARRAY_EQ(a->species, b->species, a->n_beads);
  ARRAY_EQ(a->bond_i, b->bond_i, a->n_bonds);
  ARRAY_EQ(a->bond_j, b->bond_j, a->n_bonds);
  ARRAY_EQ(a->rest_length, b->rest_length, a->n_bonds);
  ARRAY_EQ(a->stiffness, b->stiffness, a->n_bonds);
  ARRAY_EQ(a->bond_kind, b->bond_kind, a->n_bonds);
  ARRAY_EQ(a->bond_origin, b->bond_origin, a->n_bonds);
  ck_assert_uint_eq(a->n_species, b->n_species);
  for (size_t s = 0; s < a->n_species; s++) {
    ck_assert_str_eq(a->species_table[s].name, b->species_table[s].name);
    ARRAY_EQ(&a->species_table[s].diameter, &b->species_table[s].diameter, 1);
    ARRAY_EQ(&a->species_table[s].k_exc, &b->species_table[s].k_exc, 1);
  }
  ck_assert_int_eq(a->mixing, b->mixing);
  ck_assert_uint_eq(a->pole_min, b->pole_min);
  ck_assert_uint_eq(a->pole_max, b->pole_max);
  size_t last = 0;
  for (size_t k = 0; k < shellbd_meta_count(a->meta); k++) {
    const char *key = shellbd_meta_key(a->meta, k);
    const char *value = shellbd_meta_get(b->meta, key);
    ck_assert_msg(value != NULL, "meta key %s lost", key);
    ck_assert_str_eq(value, shellbd_meta_value(a->meta, k));
    size_t pos = 0;
    while (strcmp(shellbd_meta_key(b->meta, pos), key) != 0) pos++;
    ck_assert_msg(k == 0 || pos > last, "meta key %s out of order", key);
    last = pos;
  }
}

/* The text shellbd_network_write produces (malloc'ed). */
static char *network_text(const shellbd_network *net) {
  char *text = NULL;
  size_t len = 0;
  FILE *s = open_memstream(&text, &len);
  ck_assert_ptr_nonnull(s);
  ck_assert_int_eq(shellbd_network_write(s, net), SHELLBD_OK);
  ck_assert_int_eq(fclose(s), 0);
  return text;
}

/* ------------------------------------------------------------------ core */

START_TEST(test_alloc_defaults) {
  ck_assert_ptr_null(shellbd_network_alloc(0));
  shellbd_network_free(NULL);
  shellbd_network *net = shellbd_network_alloc(5);
  ck_assert_ptr_nonnull(net);
  ck_assert_uint_eq(net->n_beads, 5);
  ck_assert_uint_eq(net->n_bonds, 0);
  for (size_t k = 0; k < 15; k++) ck_assert(net->r[k] == 0.0);
  for (size_t i = 0; i < 5; i++) ck_assert_int_eq(net->species[i], 0);
  ck_assert_uint_eq(net->n_species, 1);
  ck_assert_str_eq(net->species_table[0].name, "shell");
  ck_assert(net->species_table[0].diameter == 1.0);
  ck_assert(net->species_table[0].k_exc == 100.0);
  ck_assert_int_eq(net->mixing, SHELLBD_MIXING_CODE);
  ck_assert_ptr_nonnull(net->meta);
  shellbd_error err = {0};
  ck_assert_msg(shellbd_network_validate(net, &err) == SHELLBD_OK, "%s",
                err.message);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_add_bond) {
  shellbd_network *net = shellbd_network_alloc(4);
  ck_assert_ptr_nonnull(net);
  const int H = SHELLBD_BOND_HARMONIC, S = SHELLBD_ORIGIN_SHELL;
  ck_assert_int_eq(shellbd_network_add_bond(net, 0, 1, 0.93, 100.0, H, S),
                   SHELLBD_OK);
  /* zero rest length and zero stiffness are allowed (not negative) */
  ck_assert_int_eq(shellbd_network_add_bond(net, 3, 2, 0.0, 0.0,
                                            SHELLBD_BOND_PULL,
                                            SHELLBD_ORIGIN_TETHER), SHELLBD_OK);
  const struct { size_t i, j; double l, k; int kind, origin; } bad[] = {
      {1, 1, 0.9, 100, H, S},        {4, 0, 0.9, 100, H, S},
      {0, 4, 0.9, 100, H, S},        {0, (size_t)-1, 0.9, 100, H, S},
      {0, 1, -0.5, 100, H, S},       {0, 1, -1e-300, 100, H, S},
      {0, 1, NAN, 100, H, S},        {0, 1, INFINITY, 100, H, S},
      {0, 1, 0.9, -2.385, H, S},     {0, 1, 0.9, NAN, H, S},
      {0, 1, 0.9, INFINITY, H, S},   {0, 1, 0.9, 100, 2, S},
      {0, 1, 0.9, 100, -1, S},       {0, 1, 0.9, 100, H, 5},
      {0, 1, 0.9, 100, H, -1},
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
    ck_assert_msg(shellbd_network_add_bond(net, bad[k].i, bad[k].j, bad[k].l,
                                           bad[k].k, bad[k].kind,
                                           bad[k].origin) == SHELLBD_EINVAL,
                  "bad bond %zu accepted", k);
  ck_assert_uint_eq(net->n_bonds, 2);
  /* growth keeps every earlier bond */
  for (size_t k = 0; k < 1000; k++)
    ck_assert_int_eq(shellbd_network_add_bond(net, k % 4, (k + 1) % 4,
                                              0.001 * (double)k, 2.385, H, S),
                     SHELLBD_OK);
  ck_assert_uint_eq(net->n_bonds, 1002);
  ck_assert_uint_ge(net->bond_capacity, 1002);
  ck_assert_uint_eq(net->bond_i[1], 3);
  ck_assert_uint_eq(net->bond_j[1], 2);
  ck_assert_int_eq(net->bond_kind[1], SHELLBD_BOND_PULL);
  ck_assert_int_eq(net->bond_origin[1], SHELLBD_ORIGIN_TETHER);
  for (size_t k = 0; k < 1000; k++) {
    ck_assert_uint_eq(net->bond_i[k + 2], k % 4);
    ck_assert_uint_eq(net->bond_j[k + 2], (k + 1) % 4);
    ck_assert(net->rest_length[k + 2] == 0.001 * (double)k);
    ck_assert(net->stiffness[k + 2] == 2.385);
  }
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_components) {
  /* 7 beads: {0,3,5} chain, {1,2}, {4} and {6} alone.  Labels in order of
   * the lowest bead: 0 -> 0, 1 -> 1, 4 -> 2, 6 -> 3. */
  shellbd_network *net = shellbd_network_alloc(7);
  ck_assert_ptr_nonnull(net);
  const int H = SHELLBD_BOND_HARMONIC, S = SHELLBD_ORIGIN_SHELL;
  ck_assert_uint_eq(shellbd_network_components(net, NULL), 7);
  shellbd_network_add_bond(net, 5, 3, 1, 1, H, S);
  shellbd_network_add_bond(net, 2, 1, 1, 1, H, S);
  shellbd_network_add_bond(net, 3, 0, 1, 1, H, S);
  size_t comp[7];
  ck_assert_uint_eq(shellbd_network_components(net, comp), 4);
  const size_t expect[7] = {0, 1, 1, 0, 2, 0, 3};
  for (size_t i = 0; i < 7; i++)
    ck_assert_msg(comp[i] == expect[i], "bead %zu in component %zu, not %zu",
                  i, comp[i], expect[i]);
  /* a bond of any origin counts; a cycle does not confuse it */
  shellbd_network_add_bond(net, 6, 4, 1, 1, SHELLBD_BOND_PULL,
                           SHELLBD_ORIGIN_CROSSLINK);
  shellbd_network_add_bond(net, 5, 0, 1, 1, H, S);
  ck_assert_uint_eq(shellbd_network_components(net, comp), 3);
  ck_assert_uint_eq(comp[6], 2);
  ck_assert_uint_eq(comp[4], 2);
  shellbd_network_add_bond(net, 4, 2, 1, 1, H, SHELLBD_ORIGIN_CONNECT);
  shellbd_network_add_bond(net, 1, 5, 1, 1, H, SHELLBD_ORIGIN_CONNECT);
  ck_assert_uint_eq(shellbd_network_components(net, comp), 1);
  for (size_t i = 0; i < 7; i++) ck_assert_uint_eq(comp[i], 0);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_degrees) {
  shellbd_network *net = shellbd_network_alloc(5);
  ck_assert_ptr_nonnull(net);
  const int H = SHELLBD_BOND_HARMONIC;
  shellbd_network_add_bond(net, 0, 1, 1, 1, H, SHELLBD_ORIGIN_SHELL);
  shellbd_network_add_bond(net, 0, 2, 1, 1, H, SHELLBD_ORIGIN_SHELL);
  shellbd_network_add_bond(net, 3, 0, 1, 1, H, SHELLBD_ORIGIN_CONNECT);
  shellbd_network_add_bond(net, 3, 4, 1, 1, SHELLBD_BOND_PULL,
                           SHELLBD_ORIGIN_TETHER);
  size_t d[5];
  const unsigned shell = 1u << SHELLBD_ORIGIN_SHELL;
  const unsigned connect = 1u << SHELLBD_ORIGIN_CONNECT;
  const unsigned tether = 1u << SHELLBD_ORIGIN_TETHER;
  const struct { unsigned mask; size_t d[5]; } cases[] = {
      {shell, {2, 1, 1, 0, 0}},
      {connect, {1, 0, 0, 1, 0}},
      {shell | connect, {3, 1, 1, 1, 0}},
      {tether, {0, 0, 0, 1, 1}},
      {0u, {0, 0, 0, 0, 0}},
      {0x1fu, {3, 1, 1, 2, 1}},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    for (size_t i = 0; i < 5; i++) d[i] = 2385;
    shellbd_network_degrees(net, cases[c].mask, d);
    for (size_t i = 0; i < 5; i++)
      ck_assert_msg(d[i] == cases[c].d[i], "mask %#x bead %zu: %zu, not %zu",
                    cases[c].mask, i, d[i], cases[c].d[i]);
  }
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_pair_mixing) {
  shellbd_network *net = shellbd_network_alloc(4);
  ck_assert_ptr_nonnull(net);
  net->n_species = 2;
  snprintf(net->species_table[1].name, 32, "polymer");
  net->species_table[0].diameter = 1.0;
  net->species_table[0].k_exc = 97.3;
  net->species_table[1].diameter = 0.83;
  net->species_table[1].k_exc = 213.7;
  /* The products and quotients below are single correctly rounded
   * operations, so a few ulps (8 eps relative) bound any evaluation order. */
  const double tol = 8 * DBL_EPSILON * 300;
  /* contact (d_i + d_j) / 2: one rounded addition (the halving is exact),
   * 4 eps for ~1 */
  double k, c;
  net->mixing = SHELLBD_MIXING_CODE;  /* 2 k_i k_j / (k_i + k_j) */
  shellbd_network_pair(net, 0, 1, &k, &c);
  ck_assert_close(k, 2 * 97.3 * 213.7 / (97.3 + 213.7), tol);
  ck_assert_close(c, (1.0 + 0.83) / 2, 4 * DBL_EPSILON);
  shellbd_network_pair(net, 1, 0, &k, &c);
  ck_assert_close(k, 2 * 97.3 * 213.7 / (97.3 + 213.7), tol);
  shellbd_network_pair(net, 0, 0, &k, &c);
  ck_assert_close(k, 97.3, tol);
  ck_assert_close(c, 1.0, 4 * DBL_EPSILON);
  shellbd_network_pair(net, 1, 1, &k, &c);
  ck_assert_close(k, 213.7, tol);
  ck_assert_close(c, 0.83, 4 * DBL_EPSILON);
  net->mixing = SHELLBD_MIXING_PAPER;  /* k_i k_j / (k_i + k_j), like: k_i */
  shellbd_network_pair(net, 0, 1, &k, &c);
  ck_assert_close(k, 97.3 * 213.7 / (97.3 + 213.7), tol);
  ck_assert_close(c, (1.0 + 0.83) / 2, 4 * DBL_EPSILON);
  shellbd_network_pair(net, 0, 0, &k, &c);
  ck_assert_close(k, 97.3, tol);
  shellbd_network_pair(net, 1, 1, &k, &c);
  ck_assert_close(k, 213.7, tol);
  /* k_exc = 0 for both (no repulsion at all): 0, not 0/0 */
  net->species_table[0].k_exc = 0.0;
  net->species_table[1].k_exc = 0.0;
  for (int rule = 0; rule < 2; rule++) {
    net->mixing = rule;
    shellbd_network_pair(net, 0, 0, &k, &c);
    ck_assert_msg(k == 0.0, "rule %d: like k_exc = 0 mixes to %g", rule, k);
    shellbd_network_pair(net, 0, 1, &k, &c);
    ck_assert_msg(k == 0.0, "rule %d: unlike k_exc = 0 mixes to %g", rule, k);
  }
  shellbd_network_free(net);
}
END_TEST

/* The enums' names: every value to its name and back; a value out of range
 * has no name, a word that is no name has no value. */
START_TEST(test_names) {
  static const struct {
    const char *(*name)(int);
    int (*value)(const char *);
    int count;
    const char *expected[5];
  } table[] = {
      {shellbd_network_kind_name, shellbd_network_kind_value, 2,
       {"harmonic", "pull"}},
      {shellbd_network_origin_name, shellbd_network_origin_value, 5,
       {"shell", "connect", "chain", "crosslink", "tether"}},
      {shellbd_network_mixing_name, shellbd_network_mixing_value, 2,
       {"code", "paper"}},
  };
  for (size_t t = 0; t < sizeof table / sizeof table[0]; t++) {
    for (int v = 0; v < table[t].count; v++) {
      ck_assert_str_eq(table[t].name(v), table[t].expected[v]);
      ck_assert_int_eq(table[t].value(table[t].expected[v]), v);
    }
    ck_assert_ptr_null(table[t].name(-1));
    ck_assert_ptr_null(table[t].name(table[t].count));
    ck_assert_int_eq(table[t].value("Harmonic"), -1);
    ck_assert_int_eq(table[t].value(""), -1);
  }
  /* the enums' values are the tables' indices */
  ck_assert_str_eq(shellbd_network_kind_name(SHELLBD_BOND_PULL), "pull");
  ck_assert_int_eq(shellbd_network_origin_value("tether"),
                   SHELLBD_ORIGIN_TETHER);
  ck_assert_int_eq(shellbd_network_mixing_value("paper"),
                   SHELLBD_MIXING_PAPER);
}
END_TEST

START_TEST(test_max_contact) {
  shellbd_network *net = shellbd_network_alloc(4);
  ck_assert_ptr_nonnull(net);
  net->n_species = 2;
  snprintf(net->species_table[1].name, 32, "big");
  net->species_table[1].diameter = 1.37;
  net->species_table[1].k_exc = 50.0;
  /* species 1 in the table but on no bead: not present.  A contact is
   * (d_i + d_j) / 2, one rounding: 4 eps */
  ck_assert_close(shellbd_network_max_contact(net), 1.0, 4 * DBL_EPSILON);
  net->species[1] = 1;
  net->species[3] = 1;
  ck_assert_close(shellbd_network_max_contact(net), 1.37, 4 * DBL_EPSILON);
  net->species_table[1].diameter = 0.61;
  ck_assert_close(shellbd_network_max_contact(net), 1.0, 4 * DBL_EPSILON);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_find_poles) {
  shellbd_network *net = shellbd_network_alloc(6);
  ck_assert_ptr_nonnull(net);
  const double x[6] = {0.3, -1.7, 2.9, 2.9, -1.7, 5.0};
  for (size_t i = 0; i < 6; i++) net->r[i] = x[i];
  net->n_species = 2;
  snprintf(net->species_table[1].name, 32, "polymer");
  net->species_table[1].diameter = 0.8;
  net->species_table[1].k_exc = 200.0;
  net->species[5] = 1;  /* the most extreme bead is not a shell bead */
  size_t lo = 99, hi = 99;
  shellbd_network_find_poles(net, net->r, &lo, &hi);
  ck_assert_uint_eq(lo, 1);  /* tie -1.7 at beads 1 and 4: lowest index */
  ck_assert_uint_eq(hi, 2);  /* tie 2.9 at beads 2 and 3 */
  net->species[1] = 1;
  shellbd_network_find_poles(net, net->r, &lo, &hi);
  ck_assert_uint_eq(lo, 4);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_validate) {
  shellbd_error err;
  shellbd_network *net = awkward_network();
  shellbd_network *bad = shellbd_network_clone(net);
  ck_assert_ptr_nonnull(bad);
  bad->species[3] = 2;  /* only 2 species */
  ck_assert_int_ne(shellbd_network_validate(bad, &err), SHELLBD_OK);
  ck_assert(err.message[0] != '\0');
  bad->species[3] = 0;
  bad->r[AWK_N + 2] = NAN;
  ck_assert_int_ne(shellbd_network_validate(bad, &err), SHELLBD_OK);
  bad->r[AWK_N + 2] = INFINITY;
  ck_assert_int_ne(shellbd_network_validate(bad, &err), SHELLBD_OK);
  bad->r[AWK_N + 2] = 0.5;
  bad->bond_j[2] = AWK_N;
  ck_assert_int_ne(shellbd_network_validate(bad, &err), SHELLBD_OK);
  bad->bond_j[2] = bad->bond_i[2];
  ck_assert_int_ne(shellbd_network_validate(bad, &err), SHELLBD_OK);
  bad->bond_j[2] = 3;
  bad->stiffness[1] = NAN;
  ck_assert_int_ne(shellbd_network_validate(bad, &err), SHELLBD_OK);
  bad->stiffness[1] = 1.0;
  bad->pole_max = AWK_N;
  ck_assert_int_ne(shellbd_network_validate(bad, &err), SHELLBD_OK);
  bad->pole_max = net->pole_max;
  ck_assert_int_eq(shellbd_network_validate(bad, &err), SHELLBD_OK);
  shellbd_network_free(bad);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_clone_deep) {
  shellbd_network *net = awkward_network();
  shellbd_network *c = shellbd_network_clone(net);
  ck_assert_ptr_nonnull(c);
  assert_networks_identical(net, c);
  ck_assert_ptr_ne(c->r, net->r);
  ck_assert_ptr_ne(c->meta, net->meta);
  c->r[0] = 99.0;
  c->rest_length[0] = 99.0;
  shellbd_meta_set(c->meta, "seed", "58");
  ck_assert(net->r[0] == 1.0 / 3.0);
  ck_assert(net->rest_length[0] == 1.0 / 3.0);
  ck_assert_str_eq(shellbd_meta_get(net->meta, "seed"), "57");
  /* the clone grows on its own */
  ck_assert_int_eq(shellbd_network_add_bond(c, 0, 2, 1, 1, 0, 0), SHELLBD_OK);
  ck_assert_uint_eq(net->n_bonds, 6);
  shellbd_network_free(net);
  shellbd_network_free(c);
}
END_TEST

/* ------------------------------------------------------------- roundtrip */

START_TEST(test_roundtrip_file) {
  shellbd_network *net = awkward_network();
  char path[1024];
  snprintf(path, sizeof path, "%s/awkward.net", tmpdir);
  shellbd_error err = {0};
  ck_assert_msg(shellbd_network_save(path, net, &err) == SHELLBD_OK, "%s",
                err.message);
  ck_assert_int_eq(tu_dir_entries(tmpdir), 1);  /* no temporary left */
  shellbd_network *back = NULL;
  ck_assert_msg(shellbd_network_read(path, &back, &err) == SHELLBD_OK, "%s",
                err.message);
  assert_networks_identical(net, back);
  /* the file is what write produces, and rewriting the read network gives
   * the same text again (a fixed point) */
  char *saved = tu_slurp(path);
  char *t1 = network_text(net);
  char *t2 = network_text(back);
  ck_assert_str_eq(saved, t1);
  ck_assert_str_eq(t1, t2);
  free(saved);
  free(t1);
  free(t2);
  shellbd_network_free(back);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_roundtrip_stream) {
  shellbd_network *net = awkward_network();
  char *text = network_text(net);
  ck_assert(strncmp(text, "# shellbd network\n", 18) == 0);
  FILE *s = fmemopen(text, strlen(text), "r");
  ck_assert_ptr_nonnull(s);
  shellbd_network *back = NULL;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_network_read_stream(s, "memory.net", &back, &err) ==
                    SHELLBD_OK, "%s", err.message);
  fclose(s);
  assert_networks_identical(net, back);
  shellbd_network_free(back);
  free(text);
  shellbd_network_free(net);
}
END_TEST

/* A built shell (a short relaxation suffices: the point is many realistic
 * doubles) survives the round trip too. */
START_TEST(test_roundtrip_built) {
  shellbd_build_params p;
  shellbd_build_params_default(&p);
  p.beads = 80;
  p.radius = 2.0;  /* sqrt(80 / 20) */
  p.tau_build = 5.0;
  p.seed = 2385;
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_build_shell(&p, &net, &err) == SHELLBD_OK, "%s",
                err.message);
  char path[1024];
  snprintf(path, sizeof path, "%s/built.net", tmpdir);
  ck_assert_msg(shellbd_network_save(path, net, &err) == SHELLBD_OK, "%s",
                err.message);
  shellbd_network *back = NULL;
  ck_assert_msg(shellbd_network_read(path, &back, &err) == SHELLBD_OK, "%s",
                err.message);
  assert_networks_identical(net, back);
  shellbd_network_free(back);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_save_fails) {
  shellbd_network *net = awkward_network();
  char path[1024];
  snprintf(path, sizeof path, "%s/missing-dir/x.net", tmpdir);
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_network_save(path, net, &err), SHELLBD_EIO);
  ck_assert_msg(strstr(err.message, "missing-dir") != NULL,
                "message does not name the file: \"%s\"", err.message);
  ck_assert_int_eq(tu_dir_entries(tmpdir), 0);
  shellbd_network_free(net);
}
END_TEST

/* ------------------------------------------------------------- malformed */

typedef struct {
  char **line;  /* without the newline */
  size_t n;
} lines;

static lines split_lines(const char *text) {
  lines l = {NULL, 0};
  size_t cap = 0;
  const char *p = text;
  while (*p != '\0') {
    const char *e = strchr(p, '\n');
    size_t len = e != NULL ? (size_t)(e - p) : strlen(p);
    if (l.n == cap) {
      cap = cap ? 2 * cap : 64;
      l.line = realloc(l.line, cap * sizeof *l.line);
      ck_assert_ptr_nonnull(l.line);
    }
    l.line[l.n] = strndup(p, len);
    l.n++;
    p += len + (e != NULL);
  }
  return l;
}

static char *join_lines(const lines *l) {
  size_t len = 1;
  for (size_t k = 0; k < l->n; k++) len += strlen(l->line[k]) + 1;
  char *text = malloc(len), *q = text;
  ck_assert_ptr_nonnull(text);
  for (size_t k = 0; k < l->n; k++) q = stpcpy(stpcpy(q, l->line[k]), "\n");
  *q = '\0';
  return text;
}

static void free_lines(lines *l) {
  for (size_t k = 0; k < l->n; k++) free(l->line[k]);
  free(l->line);
}

/* Index of the line equal to marker, or of the header line "key = ...". */
static size_t find_marker(const lines *l, const char *marker) {
  for (size_t k = 0; k < l->n; k++)
    if (strcmp(l->line[k], marker) == 0) return k;
  ck_abort_msg("no line %s", marker);
  return 0;
}

static size_t find_key(const lines *l, const char *key) {
  size_t len = strlen(key);
  for (size_t k = 0; k < l->n; k++) {
    const char *s = l->line[k];
    if (strncmp(s, key, len) != 0) continue;
    s += len;
    while (*s == ' ' || *s == '\t') s++;
    if (*s == '=') return k;
  }
  ck_abort_msg("no header key %s", key);
  return 0;
}

static void replace_line(lines *l, size_t k, const char *text) {
  free(l->line[k]);
  l->line[k] = strdup(text);
}

static void delete_lines(lines *l, size_t from, size_t count) {
  for (size_t k = from; k < from + count; k++) free(l->line[k]);
  memmove(l->line + from, l->line + from + count,
          (l->n - from - count) * sizeof *l->line);
  l->n -= count;
}

/* Replaces whitespace-separated field f of line k with text. */
static void replace_field(lines *l, size_t k, int f, const char *text) {
  char *copy = strdup(l->line[k]), *save = NULL;
  char out[1024] = "";
  int i = 0;
  for (char *tok = strtok_r(copy, " \t", &save); tok != NULL;
       tok = strtok_r(NULL, " \t", &save), i++) {
    if (i > 0) strcat(out, " ");
    strcat(out, i == f ? text : tok);
  }
  ck_assert_int_gt(i, f);
  free(copy);
  replace_line(l, k, out);
}

static void append_to_line(lines *l, size_t k, const char *text) {
  char out[1024];
  snprintf(out, sizeof out, "%s%s", l->line[k], text);
  replace_line(l, k, out);
}

enum {
  ANY_LINE = -1,   /* any line number */
  EOF_LINE = -2    /* the last line or the one after it */
};

typedef struct {
  const char *name;
  void (*edit)(lines *l, size_t pos, size_t bonds, size_t end);
} malformed_case;

/* The line the case being edited must be refused at: 1-based, or ANY_LINE /
 * EOF_LINE; set by each edit function. */
static int g_line;

#define N_POS AWK_N
#define N_BONDS 6

/* pos, bonds, end: 0-based indices of the "[positions]", "[bonds]" and
 * "[end]" lines of the valid text. */
static void e_trunc_pos_eof(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  delete_lines(l, pos + 3, l->n - (pos + 3));  /* 2 positions remain */
  g_line = EOF_LINE;
}
static void e_trunc_pos_section(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  delete_lines(l, pos + 3, N_POS - 2);  /* [bonds] where position 3 belongs */
  g_line = (int)(pos + 3) + 1;
}
static void e_trunc_bonds_eof(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  delete_lines(l, b + 3, l->n - (b + 3));
  g_line = EOF_LINE;
}
static void e_trunc_bonds_section(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b;
  delete_lines(l, e - 1, 1);  /* last bond gone: [end] where it belongs */
  g_line = (int)(e - 1) + 1;
}
static void e_missing_end(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b;
  delete_lines(l, e, 1);
  g_line = EOF_LINE;
}
static void e_nan_coordinate(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  replace_field(l, pos + 3, 1, "nan");
  g_line = (int)(pos + 3) + 1;
}
static void e_inf_coordinate(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  replace_field(l, pos + 5, 2, "-inf");
  g_line = (int)(pos + 5) + 1;
}
static void e_huge_coordinate(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  replace_field(l, pos + 1, 0, "1e400");  /* overflows to inf */
  g_line = (int)(pos + 1) + 1;
}
static void e_inf_stiffness(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_field(l, b + 2, 3, "inf");
  g_line = (int)(b + 2) + 1;
}
static void e_nan_rest(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_field(l, b + 4, 2, "nan");
  g_line = (int)(b + 4) + 1;
}
static void e_negative_rest(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_field(l, b + 3, 2, "-0.5");
  g_line = (int)(b + 3) + 1;
}
static void e_negative_stiffness(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_field(l, b + 1, 3, "-2.385");
  g_line = (int)(b + 1) + 1;
}
static void e_bond_index_range(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  char n[16];
  snprintf(n, sizeof n, "%d", N_POS);
  replace_field(l, b + 2, 1, n);
  g_line = (int)(b + 2) + 1;
}
static void e_bond_index_negative(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_field(l, b + 1, 0, "-1");
  g_line = (int)(b + 1) + 1;
}
static void e_bond_index_real(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_field(l, b + 5, 0, "1.5");
  g_line = (int)(b + 5) + 1;
}
static void e_bond_self(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  char *copy = strdup(l->line[b + 3]);
  char *first = strtok(copy, " ");
  replace_field(l, b + 3, 1, first);
  free(copy);
  g_line = (int)(b + 3) + 1;
}
static void e_unknown_kind(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_field(l, b + 1, 4, "spring");
  g_line = (int)(b + 1) + 1;
}
static void e_unknown_origin(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_field(l, b + 6, 5, "glue");
  g_line = (int)(b + 6) + 1;
}
static void e_bond_few_fields(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_line(l, b + 2, "1 2 0.5 100 harmonic");
  g_line = (int)(b + 2) + 1;
}
static void e_bond_trailing_field(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  append_to_line(l, b + 4, " 7");
  g_line = (int)(b + 4) + 1;
}
static void e_wrong_version(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  size_t k = find_key(l, "format");
  replace_line(l, k, "format = shellbd-network 2");
  g_line = (int)k + 1;
}
static void e_wrong_format_name(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  size_t k = find_key(l, "format");
  replace_line(l, k, "format = pdb 1");
  g_line = (int)k + 1;
}
static void e_bad_first_line(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  replace_line(l, 0, "# some other file");
  g_line = 1;
}
static void e_beads_more(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  char v[32];
  snprintf(v, sizeof v, "beads = %d", N_POS + 1);
  replace_line(l, find_key(l, "beads"), v);
  g_line = (int)b + 1;  /* [bonds] where position N+1 belongs */
}
static void e_beads_fewer(lines *l, size_t p, size_t b, size_t e) {
  (void)b; (void)e;
  char v[32];
  snprintf(v, sizeof v, "beads = %d", N_POS - 1);
  replace_line(l, find_key(l, "beads"), v);
  g_line = (int)(p + N_POS) + 1;  /* position N where [bonds] belongs */
}
static void e_beads_garbage(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  size_t k = find_key(l, "beads");
  append_to_line(l, k, "x");
  g_line = (int)k + 1;
}
static void e_bonds_more(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b;
  char v[32];
  snprintf(v, sizeof v, "bonds = %d", N_BONDS + 1);
  replace_line(l, find_key(l, "bonds"), v);
  g_line = (int)e + 1;
}
static void e_bonds_fewer(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b;
  char v[32];
  snprintf(v, sizeof v, "bonds = %d", N_BONDS - 1);
  replace_line(l, find_key(l, "bonds"), v);
  g_line = (int)(e - 1) + 1;
}
static void e_species_index(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  replace_field(l, pos + 2, 3, "2");  /* two species: 0 and 1 */
  g_line = (int)(pos + 2) + 1;
}
static void e_species_negative(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  replace_field(l, pos + 4, 3, "-1");
  g_line = (int)(pos + 4) + 1;
}
static void e_species_real(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  replace_field(l, pos + 4, 3, "0.5");
  g_line = (int)(pos + 4) + 1;
}
static void e_position_garbage(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  replace_field(l, pos + 6, 0, "0.5x");
  g_line = (int)(pos + 6) + 1;
}
static void e_position_trailing_field(lines *l, size_t pos, size_t b,
                                      size_t e) {
  (void)b; (void)e;
  append_to_line(l, pos + 7, " extra");
  g_line = (int)(pos + 7) + 1;
}
static void e_position_few_fields(lines *l, size_t pos, size_t b, size_t e) {
  (void)b; (void)e;
  replace_line(l, pos + 1, "0.5 0.25");
  g_line = (int)(pos + 1) + 1;
}
static void e_species_count(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  char v[32];
  snprintf(v, sizeof v, "species = %d", SHELLBD_MAX_SPECIES + 1);
  size_t k = find_key(l, "species");
  replace_line(l, k, v);
  g_line = ANY_LINE;  /* the count line or the first missing species line */
}
static void e_species_diameter(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  size_t k = find_key(l, "species.1");
  replace_line(l, k, "species.1 = poly_mer-2 -0.8 213.7");
  g_line = (int)k + 1;
}
static void e_species_kexc(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  size_t k = find_key(l, "species.0");
  replace_line(l, k, "species.0 = shell 1 nan");
  g_line = (int)k + 1;
}
static void e_mixing(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  size_t k = find_key(l, "mixing");
  replace_line(l, k, "mixing = average");
  g_line = (int)k + 1;
}
static void e_pole_range(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  char v[32];
  snprintf(v, sizeof v, "pole_max = %d", N_POS);
  replace_line(l, find_key(l, "pole_max"), v);
  g_line = ANY_LINE;  /* the header line or where the check is made */
}
static void e_missing_beads(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b; (void)e;
  delete_lines(l, find_key(l, "beads"), 1);
  g_line = ANY_LINE;
}
static void e_section_early(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)e;
  replace_line(l, b, "[bond]");
  g_line = (int)b + 1;
}
static void e_after_end(lines *l, size_t p, size_t b, size_t e) {
  (void)p; (void)b;
  replace_line(l, e, "[end] trailing");
  g_line = (int)e + 1;
}

static const malformed_case cases[] = {
    {"truncated-positions-eof", e_trunc_pos_eof},
    {"truncated-positions", e_trunc_pos_section},
    {"truncated-bonds-eof", e_trunc_bonds_eof},
    {"truncated-bonds", e_trunc_bonds_section},
    {"missing-end", e_missing_end},
    {"nan-coordinate", e_nan_coordinate},
    {"inf-coordinate", e_inf_coordinate},
    {"huge-coordinate", e_huge_coordinate},
    {"inf-stiffness", e_inf_stiffness},
    {"nan-rest-length", e_nan_rest},
    {"negative-rest-length", e_negative_rest},
    {"negative-stiffness", e_negative_stiffness},
    {"bond-index-out-of-range", e_bond_index_range},
    {"bond-index-negative", e_bond_index_negative},
    {"bond-index-real", e_bond_index_real},
    {"bond-i-equals-j", e_bond_self},
    {"unknown-kind", e_unknown_kind},
    {"unknown-origin", e_unknown_origin},
    {"bond-few-fields", e_bond_few_fields},
    {"bond-trailing-field", e_bond_trailing_field},
    {"wrong-format-version", e_wrong_version},
    {"wrong-format-name", e_wrong_format_name},
    {"bad-first-line", e_bad_first_line},
    {"beads-more", e_beads_more},
    {"beads-fewer", e_beads_fewer},
    {"beads-garbage", e_beads_garbage},
    {"bonds-more", e_bonds_more},
    {"bonds-fewer", e_bonds_fewer},
    {"species-index-unknown", e_species_index},
    {"species-index-negative", e_species_negative},
    {"species-index-real", e_species_real},
    {"position-trailing-garbage", e_position_garbage},
    {"position-trailing-field", e_position_trailing_field},
    {"position-few-fields", e_position_few_fields},
    {"species-count", e_species_count},
    {"species-diameter", e_species_diameter},
    {"species-kexc", e_species_kexc},
    {"mixing-unknown", e_mixing},
    {"pole-out-of-range", e_pole_range},
    {"missing-beads-key", e_missing_beads},
    {"misspelt-section", e_section_early},
    {"garbage-after-end", e_after_end},
};

/* Reads path, expecting status and a message naming base and a line. */
static void expect_refused(const char *path, const char *base, int status,
                           int line, int n_lines) {
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  int got = shellbd_network_read(path, &net, &err);
  if (net != NULL && got != SHELLBD_OK) shellbd_network_free(net);
  ck_assert_msg(got == status, "%s: status %d (expected %d), message \"%s\"",
                base, got, status, err.message);
  ck_assert_msg(got != SHELLBD_OK, "%s accepted", base);
  ck_assert_msg(strstr(err.message, base) != NULL,
                "%s: message does not name the file: \"%s\"", base,
                err.message);
  if (line == 0) return;  /* no line number expected */
  const char *at = strstr(err.message, base) + strlen(base);
  int reported = -1;
  ck_assert_msg(sscanf(at, ":%d:", &reported) == 1,
                "%s: message has no \":LINE:\" after the name: \"%s\"", base,
                err.message);
  if (line == ANY_LINE) {
    ck_assert_int_ge(reported, 1);
  } else if (line == EOF_LINE) {
    ck_assert_msg(reported == n_lines || reported == n_lines + 1,
                  "%s: end of file reported at line %d of %d: \"%s\"", base,
                  reported, n_lines, err.message);
  } else {
    ck_assert_msg(reported == line, "%s: line %d reported, %d expected: \"%s\"",
                  base, reported, line, err.message);
  }
}

START_TEST(test_malformed) {
  const malformed_case *c = &cases[_i];
  shellbd_network *net = awkward_network();
  char *text = network_text(net);
  shellbd_network_free(net);
  lines l = split_lines(text);
  free(text);
  size_t pos = find_marker(&l, "[positions]");
  size_t bonds = find_marker(&l, "[bonds]");
  size_t end = find_marker(&l, "[end]");
  ck_assert_uint_eq(bonds, pos + N_POS + 1);
  ck_assert_uint_eq(end, bonds + N_BONDS + 1);
  c->edit(&l, pos, bonds, end);
  int expected_line = g_line;
  char *bad = join_lines(&l);
  int n_lines = (int)l.n;
  free_lines(&l);
  char base[128], path[1024];
  snprintf(base, sizeof base, "%s.net", c->name);
  snprintf(path, sizeof path, "%s/%s", tmpdir, base);
  tu_write_file(path, bad);
  free(bad);
  expect_refused(path, base, SHELLBD_EFORMAT, expected_line, n_lines);
}
END_TEST

/* The unedited text is accepted (so the edits above are what is refused),
 * and an extra provenance line lands in meta. */
START_TEST(test_malformed_control) {
  shellbd_network *net = awkward_network();
  char *text = network_text(net);
  lines l = split_lines(text);
  free(text);
  size_t pos = find_marker(&l, "[positions]");
  free(l.line[pos]);
  l.line[pos] = strdup("extra_key = 2.385");
  l.line = realloc(l.line, (l.n + 1) * sizeof *l.line);
  memmove(l.line + pos + 1, l.line + pos, (l.n - pos) * sizeof *l.line);
  l.line[pos + 1] = strdup("[positions]");
  l.n++;
  char *edited = join_lines(&l);
  free_lines(&l);
  char path[1024];
  snprintf(path, sizeof path, "%s/control.net", tmpdir);
  tu_write_file(path, edited);
  free(edited);
  shellbd_network *back = NULL;
  shellbd_error err = {0};
  ck_assert_msg(shellbd_network_read(path, &back, &err) == SHELLBD_OK, "%s",
                err.message);
  assert_networks_identical(net, back);
  ck_assert_ptr_nonnull(shellbd_meta_get(back->meta, "extra_key"));
  ck_assert_str_eq(shellbd_meta_get(back->meta, "extra_key"), "2.385");
  shellbd_network_free(back);
  shellbd_network_free(net);
}
END_TEST

START_TEST(test_empty_and_missing) {
  char path[1024];
  snprintf(path, sizeof path, "%s/empty.net", tmpdir);
  tu_write_file(path, "");
  shellbd_network *net = NULL;
  shellbd_error err = {0};
  ck_assert_int_eq(shellbd_network_read(path, &net, &err), SHELLBD_EFORMAT);
  ck_assert_msg(strstr(err.message, "empty.net") != NULL, "\"%s\"",
                err.message);
  /* an empty file ends at line 0 or 1: either is accepted */
  ck_assert_msg(strstr(err.message, "empty.net:0:") != NULL ||
                    strstr(err.message, "empty.net:1:") != NULL,
                "no line number: \"%s\"", err.message);

  snprintf(path, sizeof path, "%s/only-first-line.net", tmpdir);
  tu_write_file(path, "# shellbd network\n");
  expect_refused(path, "only-first-line.net", SHELLBD_EFORMAT, EOF_LINE, 1);

  snprintf(path, sizeof path, "%s/no-such-file.net", tmpdir);
  memset(&err, 0, sizeof err);
  ck_assert_int_eq(shellbd_network_read(path, &net, &err), SHELLBD_EIO);
  ck_assert_msg(strstr(err.message, "no-such-file.net") != NULL, "\"%s\"",
                err.message);
  /* a directory is not a network file */
  memset(&err, 0, sizeof err);
  int status = shellbd_network_read(tmpdir, &net, &err);
  ck_assert_msg(status == SHELLBD_EIO || status == SHELLBD_EFORMAT,
                "reading a directory: status %d", status);
}
END_TEST

static Suite *network_suite(void) {
  Suite *s = suite_create("network");
  TCase *tc = tcase_create("core");
  tcase_add_test(tc, test_alloc_defaults);
  tcase_add_test(tc, test_add_bond);
  tcase_add_test(tc, test_components);
  tcase_add_test(tc, test_degrees);
  tcase_add_test(tc, test_pair_mixing);
  tcase_add_test(tc, test_names);
  tcase_add_test(tc, test_max_contact);
  tcase_add_test(tc, test_find_poles);
  tcase_add_test(tc, test_validate);
  tcase_add_test(tc, test_clone_deep);
  suite_add_tcase(s, tc);

  tc = tcase_create("roundtrip");
  tcase_add_unchecked_fixture(tc, tu_root_setup, tu_root_teardown);
  tcase_add_checked_fixture(tc, tu_dir_setup, tu_dir_teardown);
  tcase_set_timeout(tc, 30);  /* the N = 80 build takes ~1 s */
  tcase_add_test(tc, test_roundtrip_file);
  tcase_add_test(tc, test_roundtrip_stream);
  tcase_add_test(tc, test_roundtrip_built);
  tcase_add_test(tc, test_save_fails);
  suite_add_tcase(s, tc);

  tc = tcase_create("malformed");
  tcase_add_unchecked_fixture(tc, tu_root_setup, tu_root_teardown);
  tcase_add_checked_fixture(tc, tu_dir_setup, tu_dir_teardown);
  tcase_add_loop_test(tc, test_malformed, 0,
                      (int)(sizeof cases / sizeof cases[0]));
  tcase_add_test(tc, test_malformed_control);
  tcase_add_test(tc, test_empty_and_missing);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return tu_run(network_suite()); }
