/* buckling.c: normalised Fourier modes (Eq. 8) and the strain-jump
 * detector of shellbd/buckling.h (Fig. 2 B-D). */
#include <math.h>

#include "shellbd/buckling.h"

enum { M = SHELLBD_N_MODES };

void shellbd_buckling_params_default(shellbd_buckling_params *p)
{
  p->z = 3.0;
}

static int check_curve(const shellbd_buckling_curve *c, size_t minimum,
                       shellbd_error *err)
{
  if (c->n < minimum)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "%zu tensions: the buckling analysis needs at "
                             "least %zu", c->n, minimum);
  if (c->force[0] != 0.0)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "the first tension is %g: the curve must start "
                             "at F = 0", c->force[0]);
  for (size_t i = 1; i < c->n; i++)
    if (!(c->force[i] > c->force[i - 1]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "tensions not strictly ascending at %g",
                               c->force[i]);
  return SHELLBD_OK;
}

int shellbd_buckling_normalise(const shellbd_buckling_curve *c, double *Fn,
                               double *Fn_se, shellbd_error *err)
{
  int status = check_curve(c, 1, err);
  if (status != SHELLBD_OK)
    return status;
  const double *ref = c->reference != NULL ? c->reference : c->modes;
  const double *ref_se = c->reference != NULL ? c->reference_se : c->modes_se;
  for (size_t i = 0; i < c->n; i++)
    if (!(c->transverse[i] > 0.0))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "L_perp = %g at F = %g: Eq. 8 needs L_perp > 0",
                               c->transverse[i], c->force[i]);
  for (size_t k = 0; k < M; k++)
    if (!(ref[k] > 0.0))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "f_%zu(0) = %g: Eq. 8 needs f_n(0) > 0", k,
                               ref[k]);
  for (size_t i = 0; i < c->n; i++) {
    const double L = c->transverse[i], L_se = c->transverse_se[i];
    /* f_n(F) / f_n(0) is exactly 1 on the reference row itself */
    const int same = c->reference == NULL && i == 0;
    for (size_t k = 0; k < M; k++) {
      const double f = c->modes[i * M + k], f0 = ref[k];
      const double v = f / (L * f0);
      double rel2 = (L_se / L) * (L_se / L);
      if (!same) {
        const double b = ref_se[k] / f0;
        rel2 += b * b;
        if (f > 0.0) {
          const double a = c->modes_se[i * M + k] / f;
          rel2 += a * a;
        }
      }
      Fn[i * M + k] = v;
      Fn_se[i * M + k] = fabs(v) * sqrt(rel2);
    }
  }
  return SHELLBD_OK;
}

double shellbd_buckling_contrast(const shellbd_buckling_result *r,
                                 const double *v, size_t stride)
{
  double sum = 0;
  for (size_t k = 0; k < 4; k++)
    sum += r->coefficient[k] * v[(r->first + k) * stride];
  return sum;
}

double shellbd_buckling_contrast_se(const shellbd_buckling_result *r,
                                    const double *se, size_t stride)
{
  double sum = 0;
  for (size_t k = 0; k < 4; k++) {
    double t = r->coefficient[k] * se[(r->first + k) * stride];
    sum += t * t;
  }
  return sqrt(sum);
}

/* The coefficients of J_i on e_{i-1}, e_i, e_{i+1}, e_{i+2}. */
static void jump_coefficients(const double *F, size_t i, double c[4])
{
  const double h = F[i + 1] - F[i];
  const double left = h / (2.0 * (F[i] - F[i - 1]));
  const double right = h / (2.0 * (F[i + 2] - F[i + 1]));
  c[0] = left;
  c[1] = -1.0 - left;
  c[2] = 1.0 + right;
  c[3] = -right;
}

int shellbd_buckling_detect(const shellbd_buckling_curve *c, const double *Fn,
                            const double *Fn_se,
                            const shellbd_buckling_params *p,
                            shellbd_buckling_result *r, shellbd_error *err)
{
  int status = check_curve(c, 4, err);
  if (status != SHELLBD_OK)
    return status;
  if (!(p->z > 0.0))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "significance z = %g: expected > 0", p->z);
  *r = (shellbd_buckling_result) { 0 };
  double best = -INFINITY;
  for (size_t i = 1; i + 2 < c->n; i++) {
    double coefficient[4];
    jump_coefficients(c->force, i, coefficient);
    double J = 0;
    for (size_t k = 0; k < 4; k++)
      J += coefficient[k] * c->strain[i - 1 + k];
    if (J > best) {
      best = J;
      r->interval = i;
      r->first = i - 1;
      for (size_t k = 0; k < 4; k++)
        r->coefficient[k] = coefficient[k];
    }
  }
  const size_t i = r->interval;
  r->force_low = c->force[i];
  r->force_high = c->force[i + 1];
  r->force = 0.5 * (r->force_low + r->force_high);
  r->jump = best;
  r->jump_se = shellbd_buckling_contrast_se(r, c->strain_se, 1);
  r->raw_jump = c->strain[i + 1] - c->strain[i];
  r->significance = r->jump_se > 0.0 ? r->jump / r->jump_se
                                     : (r->jump > 0.0 ? INFINITY : 0.0);
  r->significant = r->significance >= p->z;
  r->transverse_change = shellbd_buckling_contrast(r, c->transverse, 1);
  r->transverse_change_se = shellbd_buckling_contrast_se(r, c->transverse_se,
                                                         1);
  r->transverse_raw = c->transverse[i + 1] - c->transverse[i];
  r->rising = 0;
  for (size_t k = 0; k < M; k++) {
    r->mode_change[k] = shellbd_buckling_contrast(r, Fn + k, M);
    r->mode_change_se[k] = shellbd_buckling_contrast_se(r, Fn_se + k, M);
    r->mode_raw[k] = Fn[(i + 1) * M + k] - Fn[i * M + k];
    if (k >= 2 && r->mode_change[k] > p->z * r->mode_change_se[k])
      r->rising |= 1u << k;
  }
  return SHELLBD_OK;
}
