/* integrator.c: the library's step types by name (shellbd/integrator.h). */
#include <string.h>

#include "shellbd/integrator.h"

int shellbd_integrator_check(const shellbd_integrator_type *type,
                             shellbd_error *err)
{
  if (type == NULL || type->name == NULL || type->stage == NULL)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "integrator: no name or no stage function");
  if (type->stages < 1 || type->stages > SHELLBD_INTEGRATOR_MAX_STAGES)
    return shellbd_error_set(err, SHELLBD_EINVAL, "integrator %s: %u stages "
                             "(1..%d)", type->name, type->stages,
                             SHELLBD_INTEGRATOR_MAX_STAGES);
  return SHELLBD_OK;
}

const shellbd_integrator_type *shellbd_integrator_lookup(const char *name,
                                                         shellbd_error *err)
{
  if (name != NULL && strcmp(name, shellbd_integrator_euler_maruyama->name)
                      == 0)
    return shellbd_integrator_euler_maruyama;
  shellbd_error_set(err, SHELLBD_EINVAL, "integrator: unknown '%s' (the "
                    "library has: %s)", name != NULL ? name : "",
                    shellbd_integrator_euler_maruyama->name);
  return NULL;
}
