/* shellbd/noise.h: the Gaussian noise xi of Eq. 2.
 *
 * Two kinds of generator:
 *  - counter-based, "philox4x64-10" (the default of new runs): the Gaussian
 *    of (seed, stage, step, bead, axis) is a pure function of those numbers
 *    (Random123's Philox4x64-10, key and counter in streams.h, uniforms and
 *    the Box-Muller transform in docs/model.md), built from IEEE-754
 *    operations only (+ - * / sqrt, exact scalings), so any implementation
 *    with binary64 arithmetic and no fused multiply-add reproduces it bit for
 *    bit;
 *  - sequential, any GSL generator by name ("mt19937", "taus2", ...): the
 *    draws of gsl_ran_gaussian_ziggurat in order (the default before the
 *    counter-based generator).
 * The workspace is allocated once; shellbd_noise_gaussians allocates
 * nothing. */
#ifndef SHELLBD_NOISE_H
#define SHELLBD_NOISE_H

#include <stddef.h>
#include <stdint.h>
#include <gsl/gsl_rng.h>
#include "shellbd/status.h"

#define SHELLBD_NOISE_PHILOX "philox4x64-10"
/* The generator of new BD runs. */
#define SHELLBD_NOISE_DEFAULT SHELLBD_NOISE_PHILOX

typedef struct shellbd_noise shellbd_noise;

/* The generator called name (SHELLBD_NOISE_PHILOX or a GSL name; NULL:
 * SHELLBD_NOISE_DEFAULT) for seed.  A GSL generator is seeded with
 * gsl_rng_set(seed) (seed as unsigned long).  NULL and err on an unknown
 * name or out of memory. */
shellbd_noise *shellbd_noise_alloc(const char *name, uint64_t seed,
                                   shellbd_error *err);
void shellbd_noise_free(shellbd_noise *noise);

/* SHELLBD_OK when name is a generator shellbd_noise_alloc accepts. */
int shellbd_noise_name_check(const char *name, shellbd_error *err);
/* 1 for a counter-based name (no state to save), else 0. */
int shellbd_noise_name_counter_based(const char *name);

const char *shellbd_noise_name(const shellbd_noise *noise);
/* The GSL generator (its state is what a checkpoint saves); NULL for a
 * counter-based generator. */
gsl_rng *shellbd_noise_gsl(shellbd_noise *noise);

/* xi (3n, x of every bead, then y, then z): the standard Gaussians of one
 * step.  Counter-based: those of (seed, stage, step, bead i, axis), whatever
 * was drawn before.  GSL: the next 3n draws, in the order of xi; stage and
 * step are ignored. */
void shellbd_noise_gaussians(shellbd_noise *noise, uint64_t stage,
                             uint64_t step, size_t n, double *xi);

/* The documented pieces, exported for tests and for other implementations
 * to check themselves against (docs/model.md). */
/* out = Philox4x64-10(counter, key). */
void shellbd_noise_philox(const uint64_t key[2], const uint64_t counter[4],
                          uint64_t out[4]);
/* The three Gaussians (x, y, z) of one block of four words. */
void shellbd_noise_block_gaussians(const uint64_t w[4], double xi[3]);
/* ln u for 0 < u <= 1 (the polynomial of docs/model.md; within 3 ulp of
 * libm's, tests/check_bd). */
double shellbd_noise_log(double u);
/* sin y and cos y for |y| <= pi/4 (likewise). */
void shellbd_noise_sincos(double y, double *s, double *c);

#endif
