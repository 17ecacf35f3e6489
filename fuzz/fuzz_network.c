/* fuzz/fuzz_network.c: the network reader (shellbd_network_read_stream)
 * and everything a command does with a network it has read.
 *
 * Promises checked on every input the reader accepts:
 *   - shellbd_network_validate accepts it, its poles are two beads and no
 *     pair is bonded twice with one origin;
 *   - write then read gives the same network bit for bit (docs/formats.md);
 *   - the computations `info` and `run` start with do not crash: the
 *     observables, the energy and forces through the cell list (and the
 *     all-pairs sum for small networks, which must agree on the energy
 *     within rounding), the stability bound, the memory estimate, and one
 *     BD step, which on failure must leave the positions untouched (bd.h). */
#define _GNU_SOURCE
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "shellbd.h"

/* Networks above this size are read but not integrated: an exec must stay
 * in the milliseconds. */
static const size_t deep_beads = 4096;
static const size_t all_pairs_beads = 256;

static void same_network(const shellbd_network *a, const shellbd_network *b)
{
  size_t n = a->n_beads, m = a->n_bonds;
  if (b->n_beads != n || b->n_bonds != m || b->n_species != a->n_species
      || b->mixing != a->mixing || b->pole_min != a->pole_min
      || b->pole_max != a->pole_max)
    fuzz_fail("network", "round trip changed a count or the poles");
  if (memcmp(a->r, b->r, 3 * n * sizeof *a->r) != 0
      || memcmp(a->species, b->species, n * sizeof *a->species) != 0)
    fuzz_fail("network", "round trip changed the positions or species");
  for (size_t k = 0; k < m; k++)
    if (a->bond_i[k] != b->bond_i[k] || a->bond_j[k] != b->bond_j[k]
        || memcmp(&a->rest_length[k], &b->rest_length[k], sizeof(double))
        || memcmp(&a->stiffness[k], &b->stiffness[k], sizeof(double))
        || a->bond_kind[k] != b->bond_kind[k]
        || a->bond_origin[k] != b->bond_origin[k])
      fuzz_fail("network", "round trip changed a bond");
  for (size_t s = 0; s < a->n_species; s++)
    if (strcmp(a->species_table[s].name, b->species_table[s].name) != 0
        || memcmp(&a->species_table[s].diameter,
                  &b->species_table[s].diameter, sizeof(double))
        || memcmp(&a->species_table[s].k_exc, &b->species_table[s].k_exc,
                  sizeof(double)))
      fuzz_fail("network", "round trip changed a species");
  if (shellbd_meta_count(a->meta) != shellbd_meta_count(b->meta))
    fuzz_fail("network", "round trip changed the metadata");
  for (size_t k = 0; k < shellbd_meta_count(a->meta); k++)
    if (strcmp(shellbd_meta_key(a->meta, k), shellbd_meta_key(b->meta, k))
        || strcmp(shellbd_meta_value(a->meta, k),
                  shellbd_meta_value(b->meta, k)))
      fuzz_fail("network", "round trip changed a metadata entry");
}

static void round_trip(const shellbd_network *net)
{
  char *text = NULL;
  size_t length = 0;
  FILE *out = open_memstream(&text, &length);
  if (out == NULL)
    return;
  int status = shellbd_network_write(out, net);
  fclose(out);
  if (status != SHELLBD_OK) {
    free(text);
    return; /* out of memory in the stream */
  }
  FILE *in = fmemopen(text, length, "r");
  shellbd_network *again = NULL;
  shellbd_error err = { 0 };
  status = in != NULL ? shellbd_network_read_stream(in, "again", &again, &err)
                      : SHELLBD_ENOMEM;
  if (in != NULL)
    fclose(in);
  free(text);
  if (status == SHELLBD_ENOMEM)
    return;
  if (status != SHELLBD_OK) {
    fprintf(stderr, "%s\n", err.message);
    fuzz_fail("network", "a network written by shellbd does not read back");
  }
  same_network(net, again);
  shellbd_network_free(again);
}

static void compute(const shellbd_network *net)
{
  const size_t n = net->n_beads;
  shellbd_observables obs;
  (void) shellbd_observe(net, net->r, &obs);
  shellbd_stability stab;
  (void) shellbd_stability_bound(net, NULL, 1.0, &stab, NULL);
  (void) shellbd_resources_run_bytes((double) n, (double) net->n_bonds);

  double *f = malloc(3 * n * sizeof *f);
  double *r = malloc(3 * n * sizeof *r);
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.3, NULL);
  if (f == NULL || r == NULL || nl == NULL)
    goto done;
  shellbd_energy e_cells, e_pairs;
  int s_cells = shellbd_forces_compute(net, net->r, 1.5, nl, f, &e_cells);
  if (n <= all_pairs_beads && s_cells == SHELLBD_OK) {
    int s_pairs = shellbd_forces_compute(net, net->r, 1.5, NULL, f, &e_pairs);
    /* The two sums add the same repulsion terms in different orders, so
     * they agree to rounding: n eps relative to the sum of the terms'
     * magnitudes (all terms are >= 0), well inside 1e-9 for n <= 256. */
    double scale = e_cells.repulsion + e_pairs.repulsion + 1e-300;
    if (s_pairs == SHELLBD_OK && isfinite(scale)
        && fabs(e_cells.repulsion - e_pairs.repulsion) > 1e-9 * scale)
      fuzz_fail("network", "cell-list and all-pairs energies disagree");
  }

  shellbd_error err = { 0 };
  shellbd_bd *bd = shellbd_bd_alloc(net, "mt19937", 1, 0.3, &err);
  if (bd != NULL) {
    shellbd_bd_params p = { .dt = 5e-4, .drag = 1.0, .kT = 1e-3,
                            .tension = 1.5 };
    memcpy(r, net->r, 3 * n * sizeof *r);
    int status = shellbd_bd_step(bd, net, r, &p, &err);
    if (status != SHELLBD_OK
        && memcmp(r, net->r, 3 * n * sizeof *r) != 0)
      fuzz_fail("network", "a failed BD step changed the positions");
    shellbd_bd_free(bd);
  }
done:
  shellbd_neighbours_free(nl);
  free(r);
  free(f);
}

static int fuzz_network(const uint8_t *data, size_t size)
{
  fuzz_stream in;
  if (fuzz_stream_open(&in, data, size) != 0)
    return 0;
  shellbd_network *net = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_network_read_stream(in.stream, "fuzz.net", &net, &err);
  fuzz_stream_close(&in);
  if (status != SHELLBD_OK) {
    if (net != NULL)
      fuzz_fail("network", "a failed read returned a network");
    if (err.message[0] == '\0')
      fuzz_fail("network", "a failed read left no message");
    return 0;
  }
  if (shellbd_network_validate(net, &err) != SHELLBD_OK) {
    fprintf(stderr, "%s\n", err.message);
    fuzz_fail("network", "the reader accepted an invalid network");
  }
  size_t earlier, later;
  if (net->pole_min == net->pole_max)
    fuzz_fail("network", "the reader accepted pole_min = pole_max");
  if (shellbd_network_duplicate_bond(net, &earlier, &later) > 0)
    fuzz_fail("network", "the reader accepted a duplicate bond");
  round_trip(net);
  if (net->n_beads <= deep_beads)
    compute(net);
  shellbd_network_free(net);
  return 0;
}

SHELLBD_FUZZ_ENTRY(network)
