/* noise.c: the Gaussian noise of Eq. 2 (shellbd/noise.h).
 *
 * Counter-based draws (docs/model.md, "Counter-based noise", is the
 * specification; this file follows it line by line):
 *   w = Philox4x64-10(counter = (bead, step, stage, 0),
 *                     key = (seed, SHELLBD_STREAM_BD_NOISE))
 *   rho_a   = sqrt(-2 ln u(w[a])),   u(w) = ((w >> 11) + 1) 2^-53 in (0, 1]
 *   theta_a = q pi/2 + y,  j = w[a+1] >> 11,  q = j >> 51,
 *             y = ((j & (2^51 - 1)) - 2^50) (pi 2^-52) in [-pi/4, pi/4)
 *   xi_x = rho_0 cos theta_0,  xi_y = rho_0 sin theta_0,
 *   xi_z = rho_2 cos theta_2   (a = 0 and a = 2; sin theta_2 is not used)
 * ln, sin and cos are the fixed polynomials below, not libm's, so the bits
 * do not depend on the C library; the file must be compiled without
 * contraction of a * b + c into fused multiply-adds (configure adds
 * -ffp-contract=off where the compiler knows it). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <Random123/philox.h>
#include <gsl/gsl_randist.h>

#include "shellbd/noise.h"
#include "shellbd/rng.h"
#include "shellbd/streams.h"

struct shellbd_noise {
  gsl_rng *gsl;      /* NULL: counter-based */
  uint64_t seed;
};

static int is_philox(const char *name)
{
  return name != NULL && strcmp(name, SHELLBD_NOISE_PHILOX) == 0;
}

int shellbd_noise_name_counter_based(const char *name)
{
  return is_philox(name != NULL ? name : SHELLBD_NOISE_DEFAULT);
}

shellbd_noise *shellbd_noise_alloc(const char *name, uint64_t seed,
                                   shellbd_error *err)
{
  if (name == NULL)
    name = SHELLBD_NOISE_DEFAULT;
  shellbd_noise *noise = calloc(1, sizeof *noise);
  if (noise == NULL) {
    shellbd_error_set(err, SHELLBD_ENOMEM, "generator %s: out of memory",
                      name);
    return NULL;
  }
  noise->seed = seed;
  if (!is_philox(name)) {
    noise->gsl = shellbd_rng_alloc(name, (unsigned long) seed, err);
    if (noise->gsl == NULL) {
      if (err != NULL && err->status == SHELLBD_EINVAL)
        shellbd_error_set(err, SHELLBD_EINVAL,
                          "unknown generator '%s' (%s, or a GSL generator: "
                          "mt19937, taus2, ranlxd1, ...)",
                          name, SHELLBD_NOISE_PHILOX);
      free(noise);
      return NULL;
    }
  }
  return noise;
}

void shellbd_noise_free(shellbd_noise *noise)
{
  if (noise == NULL)
    return;
  if (noise->gsl != NULL)
    gsl_rng_free(noise->gsl);
  free(noise);
}

int shellbd_noise_name_check(const char *name, shellbd_error *err)
{
  shellbd_noise *noise = shellbd_noise_alloc(name, 1, err);
  if (noise == NULL)
    return err != NULL ? err->status : SHELLBD_EINVAL;
  shellbd_noise_free(noise);
  return SHELLBD_OK;
}

const char *shellbd_noise_name(const shellbd_noise *noise)
{
  return noise->gsl != NULL ? gsl_rng_name(noise->gsl) : SHELLBD_NOISE_PHILOX;
}

gsl_rng *shellbd_noise_gsl(shellbd_noise *noise)
{
  return noise->gsl;
}

void shellbd_noise_philox(const uint64_t key[2], const uint64_t counter[4],
                          uint64_t out[4])
{
  philox4x64_key_t k = { { key[0], key[1] } };
  philox4x64_ctr_t c = { { counter[0], counter[1], counter[2], counter[3] } };
  philox4x64_ctr_t r = philox4x64_R(10, c, k);
  for (int a = 0; a < 4; a++)
    out[a] = r.v[a];
}

/* ln u, 0 < u <= 1: u = m 2^e with m in [sqrt(1/2), sqrt(2)) (frexp, then
 * one doubling, both exact); ln m = 2 atanh(s), s = (m - 1)/(m + 1),
 * |s| <= 0.1716, summed to s^21 (the first term left out is below 2^-54
 * relative); ln 2 split as fdlibm's ln2_hi (e ln2_hi exact) + ln2_lo. */
static const double log_coefficient[10] = { /* 2/(2k + 1), k = 1..10 */
  0x1.5555555555555p-1, 0x1.999999999999ap-2, 0x1.2492492492492p-2,
  0x1.c71c71c71c71cp-3, 0x1.745d1745d1746p-3, 0x1.3b13b13b13b14p-3,
  0x1.1111111111111p-3, 0x1.e1e1e1e1e1e1ep-4, 0x1.af286bca1af28p-4,
  0x1.8618618618618p-4
};
static const double ln2_hi = 0x1.62e42fee00000p-1,
                    ln2_lo = 0x1.a39ef35793c76p-33,
                    sqrt_half = 0x1.6a09e667f3bcdp-1;

/* frexp for a normal u > 0, by its bits (the same m and e; it compiles to
 * integer operations that vectorise, where frexp is a call). */
static inline double split_exponent(double u, int64_t *e)
{
  uint64_t bits;
  memcpy(&bits, &u, sizeof bits);
  *e = (int64_t) ((bits >> 52) & 0x7ff) - 1022;
  bits = (bits & ((UINT64_C(1) << 52) - 1)) | (UINT64_C(0x3fe) << 52);
  double m;
  memcpy(&m, &bits, sizeof m);
  return m;
}

static inline double log_inline(double u)
{
  int64_t e;
  double m = split_exponent(u, &e);
  if (m < sqrt_half) {
    m = 2 * m;
    e = e - 1;
  }
  double f = m - 1;
  double s = f / (m + 1);
  double z = s * s;
  const double *a = log_coefficient; /* Horner, written out */
  double p = ((((((((a[9] * z + a[8]) * z + a[7]) * z + a[6]) * z + a[5])
                 * z + a[4]) * z + a[3]) * z + a[2]) * z + a[1]) * z + a[0];
  double ln_m = 2 * s + s * (z * p);
  double de = (double) e;
  return de * ln2_hi + (de * ln2_lo + ln_m);
}

double shellbd_noise_log(double u)
{
  return log_inline(u);
}

/* Taylor polynomials on |y| <= pi/4: sin to y^17, cos to y^18 (the first
 * terms left out are below 2^-60 relative), coefficients the doubles
 * nearest (-1)^k / (2k+1)! and (-1)^k / (2k)!. */
static const double sin_coefficient[8] = { /* k = 1..8 */
  -0x1.5555555555555p-3, 0x1.1111111111111p-7, -0x1.a01a01a01a01ap-13,
  0x1.71de3a556c734p-19, -0x1.ae64567f544e4p-26, 0x1.6124613a86d09p-33,
  -0x1.ae7f3e733b81fp-41, 0x1.952c77030ad4ap-49
};
static const double cos_coefficient[9] = { /* k = 1..9 */
  -0x1.0000000000000p-1, 0x1.5555555555555p-5, -0x1.6c16c16c16c17p-10,
  0x1.a01a01a01a01ap-16, -0x1.27e4fb7789f5cp-22, 0x1.1eed8eff8d898p-29,
  -0x1.93974a8c07c9dp-37, 0x1.ae7f3e733b81fp-45, -0x1.6827863b97d97p-53
};

static inline void sincos_inline(double y, double *s, double *c)
{
  double z = y * y;
  const double *a = sin_coefficient, *b = cos_coefficient; /* Horner */
  double ps = ((((((a[7] * z + a[6]) * z + a[5]) * z + a[4]) * z + a[3])
                * z + a[2]) * z + a[1]) * z + a[0];
  double pc = (((((((b[8] * z + b[7]) * z + b[6]) * z + b[5]) * z + b[4])
                 * z + b[3]) * z + b[2]) * z + b[1]) * z + b[0];
  *s = y + y * (z * ps);
  *c = 1 + z * pc;
}

void shellbd_noise_sincos(double y, double *s, double *c)
{
  sincos_inline(y, s, c);
}

/* u in (0, 1] from the top 53 bits of w: exact. */
static inline double uniform_open0(uint64_t w)
{
  return (double) ((w >> 11) + 1) * 0x1p-53;
}

/* The angle of w: quadrant q and y in [-pi/4, pi/4), exact reduction. */
static inline double angle_offset(uint64_t w, unsigned *q)
{
  uint64_t j = w >> 11;
  *q = (unsigned) (j >> 51);
  int64_t t = (int64_t) (j & ((UINT64_C(1) << 51) - 1)) - (INT64_C(1) << 50);
  return (double) t * 0x1.921fb54442d18p-51; /* pi 2^-52 */
}

/* cos and sin of q pi/2 + y from c = cos y, s = sin y: a table lookup, not
 * a branch (q is random). */
static inline void rotate(unsigned q, double c, double s, double *cos_theta,
                          double *sin_theta)
{
  const double table[4] = { c, -s, -c, s };
  *cos_theta = table[q & 3];
  *sin_theta = table[(q + 3) & 3];
}

void shellbd_noise_block_gaussians(const uint64_t w[4], double xi[3])
{
  double rho0 = sqrt(-2 * log_inline(uniform_open0(w[0])));
  double rho2 = sqrt(-2 * log_inline(uniform_open0(w[2])));
  unsigned q1, q3;
  double y1 = angle_offset(w[1], &q1), y3 = angle_offset(w[3], &q3);
  double s1, c1, s3, c3, cos1, sin1, cos3, sin3;
  sincos_inline(y1, &s1, &c1);
  sincos_inline(y3, &s3, &c3);
  rotate(q1, c1, s1, &cos1, &sin1);
  rotate(q3, c3, s3, &cos3, &sin3);
  xi[0] = rho0 * cos1;
  xi[1] = rho0 * sin1;
  xi[2] = rho2 * cos3;
}

/* Beads per batch of shellbd_noise_gaussians: each pass over a batch is a
 * loop of independent iterations (Philox rounds, then the logarithms, then
 * the polynomials), which the processor overlaps; one bead at a time would
 * wait on each dependency chain in turn. */
#define BATCH 64

#if defined(__GNUC__) && (__GNUC__ >= 9 || defined(__clang__))
/* The logarithms and polynomials two lanes at a time (GCC's vector
 * extension: SSE2 on x86-64).  Each lane performs the operations of
 * log_inline and sincos_inline in the same order, so the bits are the
 * same (tests/check_bd compares the two paths). */
#define VECTOR_PASSES 1
typedef double v2d __attribute__((vector_size(16)));
typedef int64_t v2i __attribute__((vector_size(16)));
typedef uint64_t v2u __attribute__((vector_size(16)));

static inline v2d as_v2d(v2u bits)
{
  v2d d;
  memcpy(&d, &bits, sizeof d);
  return d;
}

static inline v2u as_v2u(v2d d)
{
  v2u bits;
  memcpy(&bits, &d, sizeof bits);
  return bits;
}

/* -2 ln u(w) for two words */
static inline v2d minus_two_log_v(v2u w)
{
  v2i k = (v2i) ((w >> 11) + 1);
  v2d u = __builtin_convertvector(k, v2d) * 0x1p-53;
  v2u bits = as_v2u(u);
  v2i e = (v2i) ((bits >> 52) & 0x7ff) - 1022;
  v2d m = as_v2d((bits & ((UINT64_C(1) << 52) - 1)) | (UINT64_C(0x3fe) << 52));
  v2i small = m < sqrt_half;           /* -1 where m < sqrt(1/2) */
  v2u doubled = as_v2u(2 * m);
  m = as_v2d((doubled & (v2u) small) | (as_v2u(m) & ~(v2u) small));
  e = e + small;
  v2d f = m - 1;
  v2d s = f / (m + 1);
  v2d z = s * s;
  const double *c = log_coefficient;
  v2d p = ((((((((c[9] * z + c[8]) * z + c[7]) * z + c[6]) * z + c[5])
              * z + c[4]) * z + c[3]) * z + c[2]) * z + c[1]) * z + c[0];
  v2d ln_m = 2 * s + s * (z * p);
  v2d de = __builtin_convertvector(e, v2d);
  return -2 * (de * ln2_hi + (de * ln2_lo + ln_m));
}

/* y of two angle words, their sines and cosines */
static inline void sincos_v(v2u w, v2d *sin_y, v2d *cos_y)
{
  v2u j = w >> 11;
  v2i t = (v2i) (j & ((UINT64_C(1) << 51) - 1)) - (INT64_C(1) << 50);
  v2d y = __builtin_convertvector(t, v2d) * 0x1.921fb54442d18p-51;
  v2d z = y * y;
  const double *a = sin_coefficient, *b = cos_coefficient;
  v2d ps = ((((((a[7] * z + a[6]) * z + a[5]) * z + a[4]) * z + a[3])
             * z + a[2]) * z + a[1]) * z + a[0];
  v2d pc = (((((((b[8] * z + b[7]) * z + b[6]) * z + b[5]) * z + b[4])
              * z + b[3]) * z + b[2]) * z + b[1]) * z + b[0];
  *sin_y = y + y * (z * ps);
  *cos_y = 1 + z * pc;
}
#endif

void shellbd_noise_gaussians(shellbd_noise *noise, uint64_t stage,
                             uint64_t step, size_t n, double *xi)
{
  if (noise->gsl != NULL) {
    for (size_t k = 0; k < 3 * n; k++)
      xi[k] = gsl_ran_gaussian_ziggurat(noise->gsl, 1.0);
    return;
  }
  const philox4x64_key_t key = { { noise->seed, SHELLBD_STREAM_BD_NOISE } };
  for (size_t first = 0; first < n; first += BATCH) {
    size_t count = n - first < BATCH ? n - first : BATCH;
    uint64_t w[4][BATCH] __attribute__((aligned(16)));
    double rho0[BATCH], rho2[BATCH], s1[BATCH], c1[BATCH], s3[BATCH],
        c3[BATCH];
    for (size_t b = 0; b < count; b++) {
      philox4x64_ctr_t c = { { (uint64_t) (first + b), step, stage, 0 } };
      philox4x64_ctr_t r = philox4x64_R(10, c, key);
      for (int a = 0; a < 4; a++)
        w[a][b] = r.v[a];
    }
#ifdef VECTOR_PASSES
    if (count % 2) /* a spare lane, computed and not used */
      for (int a = 0; a < 4; a++)
        w[a][count] = 0;
    for (size_t b = 0; b < count; b += 2) {
      v2u w0, w1, w2, w3;
      memcpy(&w0, &w[0][b], sizeof w0);
      memcpy(&w1, &w[1][b], sizeof w1);
      memcpy(&w2, &w[2][b], sizeof w2);
      memcpy(&w3, &w[3][b], sizeof w3);
      v2d r0 = minus_two_log_v(w0), r2 = minus_two_log_v(w2);
      rho0[b] = sqrt(r0[0]);
      rho0[b + 1] = sqrt(r0[1]);
      rho2[b] = sqrt(r2[0]);
      rho2[b + 1] = sqrt(r2[1]);
      v2d vs1, vc1, vs3, vc3;
      sincos_v(w1, &vs1, &vc1);
      sincos_v(w3, &vs3, &vc3);
      memcpy(&s1[b], &vs1, sizeof vs1);
      memcpy(&c1[b], &vc1, sizeof vc1);
      memcpy(&s3[b], &vs3, sizeof vs3);
      memcpy(&c3[b], &vc3, sizeof vc3);
    }
#else
    for (size_t b = 0; b < count; b++) {
      unsigned q;
      rho0[b] = sqrt(-2 * log_inline(uniform_open0(w[0][b])));
      rho2[b] = sqrt(-2 * log_inline(uniform_open0(w[2][b])));
      sincos_inline(angle_offset(w[1][b], &q), &s1[b], &c1[b]);
      sincos_inline(angle_offset(w[3][b], &q), &s3[b], &c3[b]);
    }
#endif
    double *x = xi + first, *y = xi + n + first, *z = xi + 2 * n + first;
    for (size_t b = 0; b < count; b++) {
      unsigned q1 = (unsigned) (w[1][b] >> 62), q3 = (unsigned) (w[3][b] >> 62);
      double cos1, sin1, cos3, sin3;
      rotate(q1, c1[b], s1[b], &cos1, &sin1);
      rotate(q3, c3[b], s3[b], &cos3, &sin3);
      x[b] = rho0[b] * cos1;
      y[b] = rho0[b] * sin1;
      z[b] = rho2[b] * cos3;
    }
  }
}
