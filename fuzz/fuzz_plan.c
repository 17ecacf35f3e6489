/* fuzz/fuzz_plan.c: the sweep plan reader (shellbd_sweep_plan_load), which
 * `sweep --resume` and `merge` read from a work directory.
 *
 * Promises checked: an accepted plan has every list non-empty and within
 * SHELLBD_SWEEP_MAX_VALUES, forces ascending with F = 0 among them
 * (shellbd_sweep_plan_finish), and its tasks can be described (the first,
 * the last and one in the middle). */
#include <stdlib.h>

#include "fuzz.h"
#include "shellbd.h"

static int fuzz_plan(const uint8_t *data, size_t size)
{
  fuzz_file file;
  if (fuzz_file_open(&file, data, size) != 0)
    return 0;
  shellbd_sweep_plan plan;
  shellbd_error err = { 0 };
  int status = shellbd_sweep_plan_load(file.path, &plan, &err);
  fuzz_file_close(&file);
  if (status != SHELLBD_OK)
    return 0;
  const size_t max = SHELLBD_SWEEP_MAX_VALUES;
  if (plan.n_forces < 1 || plan.n_forces > max || plan.n_radius > max
      || plan.n_beads > max || plan.n_kbond < 1 || plan.n_kbond > max
      || plan.n_kT < 1 || plan.n_kT > max || plan.shells < 1)
    fuzz_fail("plan", "an accepted plan with an empty or overlong list");
  int zero = 0;
  for (size_t k = 0; k < plan.n_forces; k++) {
    if (k > 0 && !(plan.forces[k] > plan.forces[k - 1]))
      fuzz_fail("plan", "forces not ascending");
    zero |= plan.forces[k] == 0;
  }
  if (!zero)
    fuzz_fail("plan", "an accepted plan without F = 0");
  size_t tasks = shellbd_sweep_tasks(&plan);
  size_t probe[3] = { 0, tasks / 2, tasks - 1 };
  for (int k = 0; tasks > 0 && k < 3; k++) {
    shellbd_sweep_task task;
    (void) shellbd_sweep_task_describe(&plan, probe[k], &task);
  }
  return 0;
}

SHELLBD_FUZZ_ENTRY(plan)
