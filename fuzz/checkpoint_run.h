/* fuzz/checkpoint_run.h: the fixed run whose checkpoints the checkpoint
 * fuzz target reads (fuzz/fuzz_checkpoint.c, its seed corpus) and
 * tests/check_protocol.c writes and resumes: one definition, so that the
 * corpus and the unit test stay about the same run.
 *
 * An octahedron of 6 beads (vertices +-1 on each axis), its 12 edges
 * bonded (rest length sqrt 2, stiffness 10 f0/a), poles 1 and 0; two
 * stages (0.01 tau unsampled, 0.02 tau sampled every 5e-3 tau, i.e. 20
 * then 40 steps of 5e-4 tau at drag 1, kT 1e-3), tension 1.5, seed 7,
 * mt19937 (a generator whose state the checkpoint carries), skin 0.3. */
#ifndef SHELLBD_FUZZ_CHECKPOINT_RUN_H
#define SHELLBD_FUZZ_CHECKPOINT_RUN_H

#include <math.h>
#include <stdio.h>

#include "shellbd.h"

/* The octahedron, or NULL when out of memory. */
static inline shellbd_network *checkpoint_run_network(void)
{
  static const double vertex[6][3] = { { 1, 0, 0 },  { -1, 0, 0 },
                                       { 0, 1, 0 },  { 0, -1, 0 },
                                       { 0, 0, 1 },  { 0, 0, -1 } };
  shellbd_network *net = shellbd_network_alloc(6);
  if (net == NULL)
    return NULL;
  for (size_t i = 0; i < 6; i++)
    for (size_t c = 0; c < 3; c++)
      net->r[c * 6 + i] = vertex[i][c];
  /* every pair but the three opposite ones (0-1, 2-3, 4-5) is an edge */
  for (size_t i = 0; i < 6; i++)
    for (size_t j = i + 1; j < 6; j++)
      if (!(j == i + 1 && i % 2 == 0)
          && shellbd_network_add_bond(net, i, j, sqrt(2.0), 10.0,
                                      SHELLBD_BOND_HARMONIC,
                                      SHELLBD_ORIGIN_SHELL) != SHELLBD_OK) {
        shellbd_network_free(net);
        return NULL;
      }
  net->pole_max = 0;
  net->pole_min = 1;
  return net;
}

/* The run of net (the octahedron), or NULL with err set. */
static inline shellbd_protocol *checkpoint_run_alloc(const shellbd_network *net,
                                                     shellbd_error *err)
{
  shellbd_protocol_params p;
  shellbd_protocol_params_init(&p);
  p.n_stages = 2;
  p.stage[0] = (shellbd_stage_spec) { .name = "sim", .duration = 0.01,
                                      .drag = 1.0, .kT = 1e-3,
                                      .time_scale = 1.0 };
  p.stage[1] = (shellbd_stage_spec) { .name = "window", .duration = 0.02,
                                      .drag = 1.0, .kT = 1e-3, .measure = 1,
                                      .time_scale = 1.0 };
  p.dt = 5e-4;
  p.sample_every = 5e-3;
  p.skin = 0.3;
  snprintf(p.rng, sizeof p.rng, "%s", "mt19937");
  return shellbd_protocol_alloc(net, NULL, &p, 1.5, 7, err);
}

#endif
