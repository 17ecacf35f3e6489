/* units.c: the simulation's units in SI (shellbd/units.h).
 *
 *   f0       = k_B T / (kT_sim a)            (Methods: 5.9 pN)
 *   f0 / a   = stiffness unit                (k_bond = 100 f0/a = 0.8 nN/um)
 *   tau_phys = zeta_phys a / (zeta_sim f0),  zeta_phys = 3 pi eta a.
 * docs/analysis.md derives these and compares them with the paper's
 * numbers under both presets. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/parse.h"
#include "shellbd/preset.h"
#include "shellbd/units.h"

void shellbd_units_params_default(shellbd_units_params *p)
{
  p->length = SHELLBD_UNITS_LENGTH_DEFAULT;
  p->temperature = SHELLBD_UNITS_TEMPERATURE_DEFAULT;
  p->kT_sim = SHELLBD_UNITS_KT_SIM_DEFAULT;
  p->viscosity = SHELLBD_UNITS_VISCOSITY_DEFAULT;
  p->drag = 1.0;
}

int shellbd_units_for_run(shellbd_units_params *p, int preset, double kT,
                          shellbd_error *err)
{
  if (preset != SHELLBD_PRESET_PAPER && preset != SHELLBD_PRESET_AUTHORS_CODE)
    return shellbd_error_set(err, SHELLBD_EINVAL, "unknown preset %d", preset);
  if (!(kT > 0.0) || !isfinite(kT))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "kT = %g: a physical temperature needs kT > 0",
                             kT);
  shellbd_stage stage = shellbd_preset_sim_stage(preset, kT);
  p->kT_sim = stage.kT;
  p->drag = stage.drag;
  return SHELLBD_OK;
}

static int positive(double value)
{
  return value > 0.0 && isfinite(value);
}

int shellbd_units_compute(const shellbd_units_params *p, shellbd_units *u,
                          shellbd_error *err)
{
  static const char *names[] = { "length", "temperature", "kT_sim",
                                 "viscosity", "drag" };
  const double values[] = { p->length, p->temperature, p->kT_sim,
                            p->viscosity, p->drag };
  for (size_t k = 0; k < sizeof values / sizeof values[0]; k++)
    if (!positive(values[k]))
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "%s = %g: expected a finite positive number",
                               names[k], values[k]);
  u->kBT = SHELLBD_BOLTZMANN * p->temperature;
  u->length = p->length;
  /* kT_sim f0 a = k_B T: the simulation's temperature is the physical one. */
  u->force = u->kBT / (p->kT_sim * p->length);
  u->energy = u->force * p->length;
  u->stiffness = u->force / p->length;
  /* Stokes: a sphere of diameter a, radius a/2, has drag 6 pi eta (a/2). */
  u->stokes_drag = 3.0 * M_PI * p->viscosity * p->length;
  u->time = u->stokes_drag * p->length / (p->drag * u->force);
  u->diffusion = u->kBT / u->stokes_drag;
  return SHELLBD_OK;
}

typedef struct {
  const char *suffix;
  double factor;   /* to SI */
} unit_suffix;

/* "" is the bare number; longest suffixes first is not needed because the
 * whole remainder must match exactly. */
static const unit_suffix length_units[] = {
  { "", 1e-6 }, { "m", 1.0 }, { "mm", 1e-3 }, { "um", 1e-6 },
  { "\xc2\xb5m", 1e-6 },   /* µm, MICRO SIGN */
  { "\xce\xbcm", 1e-6 },   /* μm, GREEK SMALL LETTER MU */
  { "micron", 1e-6 }, { "microns", 1e-6 }, { "nm", 1e-9 },
};
static const unit_suffix temperature_units[] = { { "", 1.0 }, { "K", 1.0 } };
static const unit_suffix viscosity_units[] = {
  { "", 1.0 }, { "Pa.s", 1.0 }, { "Pa*s", 1.0 }, { "Pas", 1.0 },
  { "mPa.s", 1e-3 }, { "mPa*s", 1e-3 }, { "mPas", 1e-3 }, { "cP", 1e-3 },
};

int shellbd_units_parse(const char *text, int quantity, double *si,
                        shellbd_error *err)
{
  const unit_suffix *units;
  size_t n_units;
  const char *accepted;
  switch (quantity) {
  case SHELLBD_UNITS_LENGTH:
    units = length_units;
    n_units = sizeof length_units / sizeof length_units[0];
    accepted = "a length such as 0.7um, 700nm or 7e-7m (bare: um)";
    break;
  case SHELLBD_UNITS_TEMPERATURE:
    units = temperature_units;
    n_units = sizeof temperature_units / sizeof temperature_units[0];
    accepted = "a temperature such as 300K";
    break;
  case SHELLBD_UNITS_VISCOSITY:
    units = viscosity_units;
    n_units = sizeof viscosity_units / sizeof viscosity_units[0];
    accepted = "a viscosity such as 1mPa.s, 1cP or 1e-3Pa.s (bare: Pa.s)";
    break;
  default:
    return shellbd_error_set(err, SHELLBD_EINVAL, "unknown quantity %d",
                             quantity);
  }
  /* The number is the longest prefix strtod accepts; the rest, without
   * blanks, must be one of the quantity's units. */
  char *end = NULL;
  (void) strtod(text, &end);
  size_t number_length = (size_t) (end - text);
  char *number = malloc(number_length + 1);
  if (number == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "out of memory");
  memcpy(number, text, number_length);
  number[number_length] = '\0';
  double value;
  int status = shellbd_parse_double(number, &value);
  free(number);
  const char *unit = end;
  while (*unit == ' ' || *unit == '\t')
    unit++;
  size_t unit_length = strlen(unit);
  while (unit_length > 0 && (unit[unit_length - 1] == ' '
                             || unit[unit_length - 1] == '\t'))
    unit_length--;
  if (status != SHELLBD_OK || !positive(value))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "'%s': expected %s (positive)", text, accepted);
  for (size_t k = 0; k < n_units; k++)
    if (strlen(units[k].suffix) == unit_length
        && strncmp(units[k].suffix, unit, unit_length) == 0) {
      /* a positive number can still underflow to 0 in SI ("1e-320nm") */
      if (!positive(value * units[k].factor))
        return shellbd_error_set(err, SHELLBD_EINVAL,
                                 "'%s': out of range: expected %s", text,
                                 accepted);
      *si = value * units[k].factor;
      return SHELLBD_OK;
    }
  return shellbd_error_set(err, SHELLBD_EINVAL, "'%s': expected %s", text,
                           accepted);
}
