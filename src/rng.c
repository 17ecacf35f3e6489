/* rng.c: named GSL generators and derived seeds (shellbd/rng.h).
 *
 * shellbd_seed_derive(master, key) = splitmix64(master ^ fnv1a64(key)) where
 * fnv1a64 is the 64-bit FNV-1a hash of the key's bytes (offset basis
 * 0xcbf29ce484222325, prime 0x100000001b3) and splitmix64 is Steele et al.'s
 * finalizer (x += 0x9e3779b97f4a7c15; x = (x ^ x>>30) * 0xbf58476d1ce4e5b9;
 * x = (x ^ x>>27) * 0x94d049bb133111eb; x ^= x>>31).  Both are fixed, so the
 * seed of a task depends on nothing but (master, key). */
#include <string.h>

#include <gsl/gsl_errno.h>

#include "shellbd/rng.h"

gsl_rng *shellbd_rng_alloc(const char *name, unsigned long seed,
                           shellbd_error *err)
{
  if (name == NULL)
    name = SHELLBD_RNG_DEFAULT;
  for (const gsl_rng_type **t = gsl_rng_types_setup(); *t != NULL; t++) {
    if (strcmp((*t)->name, name) == 0) {
      gsl_rng *rng = gsl_rng_alloc(*t);
      if (rng == NULL) {
        shellbd_error_set(err, SHELLBD_ENOMEM, "generator %s: out of memory",
                          name);
        return NULL;
      }
      gsl_rng_set(rng, seed);
      return rng;
    }
  }
  shellbd_error_set(err, SHELLBD_EINVAL,
                    "unknown GSL generator '%s' (e.g. mt19937, taus2, ranlxd1)",
                    name);
  return NULL;
}

static uint64_t splitmix64(uint64_t x)
{
  x += UINT64_C(0x9e3779b97f4a7c15);
  x = (x ^ (x >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
  x = (x ^ (x >> 27)) * UINT64_C(0x94d049bb133111eb);
  return x ^ (x >> 31);
}

uint64_t shellbd_seed_derive(uint64_t master, const char *key)
{
  uint64_t hash = UINT64_C(0xcbf29ce484222325);
  for (const unsigned char *p = (const unsigned char *) key; p && *p; p++) {
    hash ^= *p;
    hash *= UINT64_C(0x100000001b3);
  }
  return splitmix64(master ^ hash);
}

unsigned long shellbd_seed_for_gsl(uint64_t seed)
{
  unsigned long folded = (unsigned long) (seed ^ (seed >> 32));
  if (sizeof(unsigned long) >= 8)
    folded = (unsigned long) seed;
  return folded != 0 ? folded : 1;
}
