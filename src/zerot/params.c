/* params.c: the parameters of the zero-temperature solver (shellbd/zerot.h):
 * defaults, checks, and the names of methods and of the SUNDIALS release.
 * Every tolerance and step bound of the package is one of these fields;
 * what each controls is documented in shellbd/zerot.h and docs/zerot.md. */
#include <math.h>

#include "zerot_private.h"

void shellbd_zerot_params_default(shellbd_zerot_params *p)
{
  *p = (shellbd_zerot_params) {
    .drag = 1.0, .force_tol = 1e-9, .skin = 0.3,
    .rtol = 1e-6, .atol = 1e-8, .nonlin_coef = 0.01, .t_max = 1e10, .max_steps = 200000,
    .max_newton = 12, .newton_from = 1e-4, .max_tension_step = 0.1,
    .eigen_shift = 1.0, .eigen_tol = 1e-10,
    .eigen_max_iter = 400, .escape = 1e-3,
    .floppy_shift = 1e-6, .floppy_share = 1e-6,
    .descent = SHELLBD_ZEROT_DESCENT_FLOW, .max_move = 0.1,
    .max_minimize = 20000, .linear = SHELLBD_ZEROT_LINEAR_CHOLMOD
  };
}

int shellbd_zerot_params_check(const shellbd_zerot_params *p,
                               shellbd_error *err)
{
  static const char fmt[] = "zerot: %s must be > 0 and finite, got %g";
  if (!zerot_positive(p->drag))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "drag", p->drag);
  if (!zerot_positive(p->force_tol))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "force_tol",
                             p->force_tol);
  if (!(p->skin >= 0) || !isfinite(p->skin))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: skin must be >= 0, got %g", p->skin);
  if (!zerot_positive(p->rtol))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "rtol", p->rtol);
  if (!zerot_positive(p->atol))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "atol", p->atol);
  if (!zerot_positive(p->nonlin_coef) || p->nonlin_coef >= 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: nonlin_coef must be in (0, 1), got %g",
                             p->nonlin_coef);
  if (!zerot_positive(p->t_max))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "t_max", p->t_max);
  if (p->max_steps < 1 || p->max_newton < 1 || p->eigen_max_iter < 2)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: max_steps, max_newton >= 1 and "
                             "eigen_max_iter >= 2 required");
  if (!zerot_positive(p->newton_from))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "newton_from",
                             p->newton_from);
  if (!zerot_positive(p->max_tension_step))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "max_tension_step",
                             p->max_tension_step);
  if (!zerot_positive(p->eigen_shift))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "eigen_shift",
                             p->eigen_shift);
  if (!zerot_positive(p->eigen_tol) || p->eigen_tol >= 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: eigen_tol must be in (0, 1), got %g",
                             p->eigen_tol);
  if (!zerot_positive(p->escape))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "escape", p->escape);
  if (!zerot_positive(p->floppy_shift))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "floppy_shift",
                             p->floppy_shift);
  if (!zerot_positive(p->floppy_share))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "floppy_share",
                             p->floppy_share);
  if (p->descent != SHELLBD_ZEROT_DESCENT_FLOW
      && p->descent != SHELLBD_ZEROT_DESCENT_MINIMIZE)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: descent must be flow or minimize, got %d",
                             p->descent);
  if (!zerot_positive(p->max_move))
    return shellbd_error_set(err, SHELLBD_EINVAL, fmt, "max_move",
                             p->max_move);
  if (p->max_minimize < 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: max_minimize must be >= 1, got %ld",
                             p->max_minimize);
  if (p->linear != SHELLBD_ZEROT_LINEAR_CHOLMOD
      && p->linear != SHELLBD_ZEROT_LINEAR_KLU)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "zerot: linear must be cholmod or klu, got %d",
                             p->linear);
  return SHELLBD_OK;
}

const char *shellbd_zerot_method_name(int method)
{
  switch (method) {
  case SHELLBD_ZEROT_KINSOL: return "kinsol";
  case SHELLBD_ZEROT_CVODE: return "cvode";
  case SHELLBD_ZEROT_MINIMIZE: return "minimize";
  default: return "none";
  }
}

const char *shellbd_zerot_sundials_version(void)
{
  return SUNDIALS_VERSION;
}

const shellbd_zerot_params *shellbd_zerot_get_params(const shellbd_zerot *z)
{
  return &z->p;
}
