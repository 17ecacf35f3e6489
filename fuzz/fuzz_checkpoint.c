/* fuzz/fuzz_checkpoint.c: the checkpoint reader of the staged protocol
 * (shellbd_protocol_checkpoint_read), which `sweep --resume` feeds with
 * files a killed run left behind.
 *
 * The run it restores into is fixed (fuzz_checkpoint_run): an octahedron
 * of 6 beads with its 12 edges bonded, two stages (20 unsampled steps,
 * then 40 steps sampled every 10), tension 1.5, seed 7, mt19937.  The
 * seed corpus holds checkpoints of this run written by
 * shellbd_protocol_checkpoint_write at several points.
 *
 * Promises checked: a checkpoint that is refused leaves the run as it was
 * (it can still run to the end); one that is accepted can be run to the
 * end, and written again, and what is written reads back. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "shellbd.h"

static shellbd_network *octahedron(void)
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

/* The run the checkpoints belong to (also used to write the seeds). */
shellbd_protocol *fuzz_checkpoint_run(const shellbd_network *net);
shellbd_protocol *fuzz_checkpoint_run(const shellbd_network *net)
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
  return shellbd_protocol_alloc(net, NULL, &p, 1.5, 7, NULL);
}

/* Runs to the end: at most the run's 60 steps, in chunks. */
static void finish(shellbd_protocol *run)
{
  for (int chunk = 0; chunk < 100 && !shellbd_protocol_done(run); chunk++)
    if (shellbd_protocol_advance(run, 7, NULL) != SHELLBD_OK)
      return;
  if (shellbd_protocol_samples(run) > 0) {
    shellbd_series_stats stats[SHELLBD_OBS_COUNT];
    (void) shellbd_protocol_summary(run, stats, NULL);
  }
}

static void rewrite(const shellbd_network *net, const shellbd_protocol *run)
{
  char *text = NULL;
  size_t length = 0;
  FILE *out = open_memstream(&text, &length);
  if (out == NULL)
    return;
  int status = shellbd_protocol_checkpoint_write(run, out);
  fclose(out);
  shellbd_protocol *again = fuzz_checkpoint_run(net);
  FILE *in = status == SHELLBD_OK ? fmemopen(text, length, "r") : NULL;
  if (again != NULL && in != NULL) {
    shellbd_error err = { 0 };
    if (shellbd_protocol_checkpoint_read(again, in, "again", 1, &err)
        != SHELLBD_OK) {
      fprintf(stderr, "%s\n", err.message);
      fuzz_fail("checkpoint", "a checkpoint written by shellbd does not read back");
    }
    if (memcmp(shellbd_protocol_positions(again),
               shellbd_protocol_positions(run), 18 * sizeof(double)) != 0)
      fuzz_fail("checkpoint", "a checkpoint round trip changed the positions");
  }
  if (in != NULL)
    fclose(in);
  shellbd_protocol_free(again);
  free(text);
}

static int fuzz_checkpoint(const uint8_t *data, size_t size)
{
  shellbd_network *net = octahedron();
  shellbd_protocol *run = net != NULL ? fuzz_checkpoint_run(net) : NULL;
  /* a run that cannot be allocated would leave every input untested */
  if (net != NULL && run == NULL)
    fuzz_fail("checkpoint", "the fixed run is refused by shellbd_protocol_alloc");
  fuzz_stream in;
  if (run == NULL || fuzz_stream_open(&in, data, size) != 0) {
    shellbd_protocol_free(run);
    shellbd_network_free(net);
    return 0;
  }
  shellbd_error err = { 0 };
  int status = shellbd_protocol_checkpoint_read(run, in.stream, "fuzz.ckpt", 1,
                                                &err);
  fuzz_stream_close(&in);
  if (status != SHELLBD_OK && shellbd_protocol_steps_done(run) != 0)
    fuzz_fail("checkpoint", "a refused checkpoint changed the run");
  finish(run);
  if (status == SHELLBD_OK)
    rewrite(net, run);
  shellbd_protocol_free(run);
  shellbd_network_free(net);
  return 0;
}

SHELLBD_FUZZ_ENTRY(checkpoint)
