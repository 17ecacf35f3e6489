/* preset.c: the paper's and the authors' code's dynamics in textbook form
 * (shellbd/preset.h; derivation in docs/model.md, "Presets").
 *
 * The authors' code moves a bead by D F dt + sqrt(2 D dt) g with D = kT.
 * Matching dr = (F/zeta) dt + sqrt(2 kT_eff dt / zeta) g term by term gives
 * zeta = 1/kT (drift) and kT_eff / zeta = kT, i.e. kT_eff = 1 (noise).  Its
 * zero-temperature stage uses D = 1 with the noise sqrt(2 kT dt) kept:
 * zeta = 1, kT_eff = kT. */
#include <string.h>

#include "shellbd/network.h"
#include "shellbd/preset.h"

int shellbd_preset_from_name(const char *name)
{
  if (name == NULL)
    return -1;
  if (strcmp(name, "paper") == 0)
    return SHELLBD_PRESET_PAPER;
  if (strcmp(name, "authors-code") == 0)
    return SHELLBD_PRESET_AUTHORS_CODE;
  return -1;
}

const char *shellbd_preset_name(int preset)
{
  switch (preset) {
  case SHELLBD_PRESET_PAPER: return "paper";
  case SHELLBD_PRESET_AUTHORS_CODE: return "authors-code";
  default: return "unknown";
  }
}

shellbd_stage shellbd_preset_sim_stage(int preset, double kT)
{
  shellbd_stage stage = { .drag = 1.0, .kT = kT };
  if (preset == SHELLBD_PRESET_AUTHORS_CODE) {
    stage.drag = 1.0 / kT;
    stage.kT = 1.0;
  }
  return stage;
}

shellbd_stage shellbd_preset_zero_stage(int preset, double kT)
{
  shellbd_stage stage = { .drag = 1.0, .kT = 0.0 };
  if (preset == SHELLBD_PRESET_AUTHORS_CODE)
    stage.kT = kT;
  return stage;
}

int shellbd_preset_mixing(int preset)
{
  return preset == SHELLBD_PRESET_AUTHORS_CODE ? SHELLBD_MIXING_CODE
                                               : SHELLBD_MIXING_PAPER;
}

void shellbd_preset_build(int preset, double kT, shellbd_build_params *p)
{
  p->mixing = shellbd_preset_mixing(preset);
  if (preset == SHELLBD_PRESET_AUTHORS_CODE) {
    p->drag = 1.0 / kT;           /* D = TDIFF_COEFF = kT, params.h:135 */
    p->recentre_every = 25000;    /* create_shell.cpp:91, 25 * NUMSKIP */
    p->post_bond_steps = 10;      /* NUM_INIT_STEPS, params.h:78 */
    p->pole_rule = SHELLBD_POLES_BOX; /* initialize_sim.cpp:275-330 */
  } else {
    p->drag = 1.0;
    p->recentre_every = 0;
    p->post_bond_steps = 0;
    p->pole_rule = SHELLBD_POLES_EXTREMAL;
  }
}

int shellbd_preset_has_zero_stage(int preset, double kT)
{
  return preset != SHELLBD_PRESET_AUTHORS_CODE
         || kT < SHELLBD_PRESET_CODE_LOWT_BELOW;
}
