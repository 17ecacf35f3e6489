/* shellbd/rng.h: named GSL generators and derived seeds.
 *
 * Independent streams (shells of an ensemble, tasks of a sweep) never use
 * consecutive seeds: each seed is derived from a master seed and a task key
 * by shellbd_seed_derive (SplitMix64 finalizer over FNV-1a of the key, see
 * docs/model.md), so streams are decorrelated and independent of the order
 * or the number of processes that run them. */
#ifndef SHELLBD_RNG_H
#define SHELLBD_RNG_H

#include <stdint.h>
#include <gsl/gsl_rng.h>
#include "shellbd/status.h"

/* The default GSL generator: GSL's mt19937, for the construction of
 * networks and the analyses' resampling.  The noise of BD runs defaults to
 * the counter-based SHELLBD_NOISE_DEFAULT (noise.h). */
#define SHELLBD_RNG_DEFAULT "mt19937"

/* Allocates the GSL generator called name ("mt19937", "taus2", "ranlxd1",
 * ... any name in gsl_rng_types_setup()) seeded with seed.  Returns NULL and
 * fills err for an unknown name or when out of memory.  Free with
 * gsl_rng_free. */
gsl_rng *shellbd_rng_alloc(const char *name, unsigned long seed,
                           shellbd_error *err);

/* A 64-bit seed from (master, key); deterministic across platforms. */
uint64_t shellbd_seed_derive(uint64_t master, const char *key);

/* The seed as GSL takes it: derived seed folded to unsigned long, never 0
 * (GSL maps 0 to a default seed, which would alias two streams). */
unsigned long shellbd_seed_for_gsl(uint64_t seed);

#endif
