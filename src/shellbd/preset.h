/* shellbd/preset.h: the two readings of the model's dynamics and parameters.
 *
 * Both are mapped onto the textbook Euler-Maruyama step of bd.h,
 *   dr = (F / zeta) dt + sqrt(2 kT_eff dt / zeta) xi,
 * so every stage of a run is fully described by (zeta, kT_eff).
 *
 *  paper         the Methods as written: the finite-temperature stage samples
 *                kT with drag zeta = 1 (the unit of drag); the zero-temperature
 *                stage has no noise and drag 1; shell-polymer repulsion mixes
 *                as k k_p / (k + k_p); nucleus bonds are two-sided.
 *  authors-code  what the authors' code does: the finite-temperature stage has
 *                zeta = 1/kT and kT_eff = 1 f0 a (its "kT" sets the mobility);
 *                the zero-temperature stage has zeta = 1 and kT_eff = kT (its
 *                noise is kept); mixing 2 k k_p / (k + k_p); nucleus chain
 *                bonds, cross-links and tethers pull only.
 * docs/model.md derives both mappings. */
#ifndef SHELLBD_PRESET_H
#define SHELLBD_PRESET_H

#include "shellbd/build.h"

enum { SHELLBD_PRESET_PAPER = 0, SHELLBD_PRESET_AUTHORS_CODE = 1 };

/* textbook parameters of one stage */
typedef struct {
  double drag;   /* zeta, f0 tau / a */
  double kT;     /* kT_eff, f0 a */
} shellbd_stage;

/* "paper" or "authors-code" -> SHELLBD_PRESET_*; returns -1 when unknown.
 * shellbd_preset_name is the inverse: a static string ("unknown" for any
 * other value). */
int shellbd_preset_from_name(const char *name);
const char *shellbd_preset_name(int preset);

/* Textbook (zeta, kT_eff) of the finite-temperature stage for the user's kT
 * (kT > 0 for authors-code, whose drag is 1/kT; kT >= 0 for paper). */
shellbd_stage shellbd_preset_sim_stage(int preset, double kT);
/* Textbook (zeta, kT_eff) of the zero-temperature stage. */
shellbd_stage shellbd_preset_zero_stage(int preset, double kT);
/* SHELLBD_MIXING_* of the preset. */
int shellbd_preset_mixing(int preset);

/* The preset's construction at temperature kT (build.h): paper, the
 * Methods' reading (drag 1, no re-centring, no post-bond steps, extremal
 * poles); authors-code, the code's (drag 1/kT, its box check every 25,000
 * relaxation steps with a re-centre on a resize, 10 post-bond steps at
 * drag 1/kT then a re-centre, poles nearest to the box's (+-L/2, 0, 0)).
 * Sets the mixing rule too; kT > 0 for authors-code.  The code's own
 * default -y is 1. */
void shellbd_preset_build(int preset, double kT, shellbd_build_params *p);
/* The authors' code runs its low-temperature stage only when kT < 0.5
 * (main.cpp:310): whether the preset has a zero stage at kT. */
int shellbd_preset_has_zero_stage(int preset, double kT);
#define SHELLBD_PRESET_CODE_KT_DEFAULT 1.0
#define SHELLBD_PRESET_CODE_LOWT_BELOW 0.5

#endif
