/* fuzz/fuzz_manifest.c: the manifest reader of `shellbd validate`
 * (shellbd_validate_manifest_read, shellbd/validate.h).
 *
 * Promises checked on every manifest read: at least one check; each has a
 * unique non-empty name, a level of 1 to 4, every required field, a
 * candidate file name without '/', and a tolerance (rtol and atol, or
 * alpha in (0, 1)) unless pending; a refused manifest's message names the
 * file. */
#include <string.h>

#include "fuzz.h"
#include "shellbd.h"

static int fuzz_manifest(const uint8_t *data, size_t size)
{
  fuzz_file f;
  if (fuzz_file_open(&f, data, size) != 0)
    return 0;
  shellbd_validate_manifest *m = NULL;
  shellbd_error err = { 0 };
  if (shellbd_validate_manifest_read(f.path, &m, &err) != SHELLBD_OK) {
    if (strstr(err.message, f.path) == NULL)
      fuzz_fail("manifest", "a refused manifest's message lacks the file");
    fuzz_file_close(&f);
    return 0;
  }
  if (m->n_checks == 0)
    fuzz_fail("manifest", "a manifest without checks");
  for (size_t k = 0; k < m->n_checks; k++) {
    const shellbd_validate_check *c = &m->check[k];
    if (c->name[0] == '\0')
      fuzz_fail("manifest", "a check without a name");
    for (size_t j = 0; j < k; j++)
      if (strcmp(m->check[j].name, c->name) == 0)
        fuzz_fail("manifest", "two checks of one name");
    if (c->level < 1 || c->level > SHELLBD_VALIDATE_LEVELS)
      fuzz_fail("manifest", "a level out of range");
    if (c->quantity == NULL || c->reference == NULL || c->candidate == NULL
        || c->key == NULL || c->columns == NULL || c->why == NULL)
      fuzz_fail("manifest", "a required field missing");
    if (strchr(c->candidate, '/') != NULL)
      fuzz_fail("manifest", "a candidate path with '/'");
    if (c->pending == NULL && !(c->alpha > 0.0 && c->alpha < 1.0)
        && !(c->rtol >= 0.0 && c->atol >= 0.0))
      fuzz_fail("manifest", "a check without a tolerance");
  }
  shellbd_validate_manifest_free(m);
  fuzz_file_close(&f);
  return 0;
}

SHELLBD_FUZZ_ENTRY(manifest)
