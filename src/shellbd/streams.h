/* shellbd/streams.h: the identifiers of every counter-based random stream,
 * in one place (like HOOMD-blue's RNGIdentifiers.h).
 *
 * A Philox4x64-10 draw is addressed by a key of two 64-bit words and a
 * counter of four (docs/model.md, "Counter-based noise"):
 *   key     = (seed, stream)
 *   counter = (bead, step, stage, 0)
 * seed is the run's seed (derived per task by shellbd_seed_derive), stream
 * one of the identifiers below, stage a stage identifier below and step the
 * 0-based step within that stage.  Two draws that differ in any of these
 * numbers use different cipher inputs, so they are independent; a new kind
 * of draw takes a new stream identifier here and never reuses one. */
#ifndef SHELLBD_STREAMS_H
#define SHELLBD_STREAMS_H

/* Key word 1: what the numbers are for. */
enum {
  SHELLBD_STREAM_BD_NOISE = 1   /* xi of Eq. 2, one block per bead and step */
};

/* Counter word 2: the stage of a run.  A workspace outside the staged
 * protocol (shellbd run, shellbd reference bd, a library user's own loop)
 * draws in stage 0; stage k (0-based) of a protocol (protocol.h: the stages
 * zero, transient, sim, window that are present, in that order) in 1 + k. */
#define SHELLBD_STAGE_PLAIN 0u
#define SHELLBD_STAGE_PROTOCOL(k) (1u + (unsigned) (k))

#endif
