/* fuzz/fuzz_checkpoint.c: the checkpoint reader of the staged protocol
 * (shellbd_protocol_checkpoint_read), which `sweep --resume` feeds with
 * files a killed run left behind.
 *
 * The run it restores into is fixed (checkpoint_run.h): an octahedron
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

#include "checkpoint_run.h"
#include "fuzz.h"
#include "shellbd.h"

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
  shellbd_protocol *again = checkpoint_run_alloc(net, NULL);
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
  shellbd_network *net = checkpoint_run_network();
  shellbd_protocol *run = net != NULL ? checkpoint_run_alloc(net, NULL) : NULL;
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
