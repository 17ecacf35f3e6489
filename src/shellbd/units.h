/* shellbd/units.h: simulation units in physical units (Methods, "Model and
 * Brownian dynamics simulations"; docs/analysis.md, "Physical units").
 *
 * The simulation measures lengths in the bead diameter a, forces in f0,
 * energies in f0 a, stiffnesses in f0/a and time in tau = zeta a / f0
 * (zeta = 1).  A run that samples the Boltzmann weight exp(-U / kT_sim) with
 * kT_sim in f0 a is a physical system at temperature T when
 *   kT_sim f0 a = k_B T,   so   f0 = k_B T / (kT_sim a).
 * For a = 0.7 um, T = 300 K and kT_sim = 1e-3 this is f0 = 5.92 pN, f0/a =
 * 8.45e-3 nN/um and k_bond = 100 f0/a = 0.845 nN/um (the paper: 5.9 pN and
 * 0.8 nN/um).
 *
 * Time: a run with textbook drag zeta_sim (in f0 tau / a) whose beads have
 * the physical drag zeta_phys maps one unit of simulation time onto
 *   tau_phys = zeta_phys a / (zeta_sim f0)
 * (from zeta_phys d(a r)/dt_phys = f0 F and zeta_sim dr/dt = F).  With the
 * Stokes drag of a bead of diameter a, zeta_phys = 3 pi eta a, in water
 * (eta = 1 mPa s): tau_phys = 0.78 ms for zeta_sim = 1 (the paper preset)
 * and 0.78 us for zeta_sim = 1/kT = 1000 (the authors' code, whose drift
 * is kT F dt): the paper's "tau ~ 1 us" is the latter.
 *
 * The authors-code preset samples kT_eff = 1 f0 a whatever its kT
 * (shellbd/preset.h), so the temperature its runs represent is T when
 * f0 = k_B T / a (5.9 fN for the numbers above), or, keeping f0 = 5.9 pN,
 * T / kT_sim = 3e5 K: shellbd_units_for_run takes kT_sim from the run's
 * preset so that the mapping is the one the run actually sampled. */
#ifndef SHELLBD_UNITS_H
#define SHELLBD_UNITS_H

#include "shellbd/status.h"

/* k_B, J/K: exact since the 2019 SI redefinition. */
#define SHELLBD_BOLTZMANN 1.380649e-23

/* Defaults: the paper's numbers and water. */
#define SHELLBD_UNITS_LENGTH_DEFAULT 0.7e-6      /* a, m */
#define SHELLBD_UNITS_TEMPERATURE_DEFAULT 300.0  /* K */
#define SHELLBD_UNITS_KT_SIM_DEFAULT 1e-3        /* f0 a */
#define SHELLBD_UNITS_VISCOSITY_DEFAULT 1e-3     /* Pa s (water, ~20 C) */

typedef struct {
  double length;       /* a, m (> 0) */
  double temperature;  /* T, K (> 0) */
  double kT_sim;       /* the kT_eff the run sampled, f0 a (> 0) */
  double viscosity;    /* eta for the Stokes drag of one bead, Pa s (> 0) */
  double drag;         /* the run's textbook drag zeta_sim, f0 tau / a (> 0) */
} shellbd_units_params;

typedef struct {
  double kBT;          /* k_B T, J */
  double length;       /* a, m */
  double force;        /* f0 = k_B T / (kT_sim a), N */
  double energy;       /* f0 a, J */
  double stiffness;    /* f0 / a, N/m */
  double stokes_drag;  /* zeta_phys = 3 pi eta a, N s/m */
  double time;         /* tau_phys = zeta_phys a / (zeta_sim f0), s */
  double diffusion;    /* k_B T / zeta_phys, m^2/s */
} shellbd_units;

/* The defaults above with drag 1 (the paper preset). */
void shellbd_units_params_default(shellbd_units_params *p);

/* Fills p->kT_sim and p->drag from the finite-temperature stage of preset
 * (SHELLBD_PRESET_*) at the run's kT (f0 a): (kT, 1) for paper, (1, 1/kT)
 * for authors-code.  SHELLBD_EINVAL for an unknown preset, kT <= 0, or a
 * non-finite kT. */
int shellbd_units_for_run(shellbd_units_params *p, int preset, double kT,
                          shellbd_error *err);

/* The physical values of the units.  SHELLBD_EINVAL naming the first
 * parameter that is not a finite positive number. */
int shellbd_units_compute(const shellbd_units_params *p, shellbd_units *u,
                          shellbd_error *err);

/* Quantities that shellbd_units_parse reads. */
enum {
  SHELLBD_UNITS_LENGTH = 0,       /* m, mm, um (or µm, μm), nm; bare: um */
  SHELLBD_UNITS_TEMPERATURE = 1,  /* K; bare: K */
  SHELLBD_UNITS_VISCOSITY = 2     /* Pa.s (Pa*s, Pas), mPa.s, cP; bare: Pa.s */
};

/* Parses "0.7um", "700 nm", "300K", "1mPa.s" into SI units (m, K, Pa s):
 * a finite positive number, optional blanks, an optional unit of the
 * quantity.  SHELLBD_EINVAL (message naming the accepted units) otherwise. */
int shellbd_units_parse(const char *text, int quantity, double *si,
                        shellbd_error *err);

#endif
