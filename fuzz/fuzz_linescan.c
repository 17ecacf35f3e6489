/* fuzz/fuzz_linescan.c: the line-scan reader (shellbd_linescan_read: ImageJ
 * "Plot Profile" exports, bare columns, a blank index column) and the peak
 * count run on what it accepts (shellbd_linescan_analyse, default
 * parameters, as `shellbd linescan` does).
 *
 * Promises checked: an accepted profile has n >= 3 finite samples with x
 * strictly increasing; an analysis that succeeds has boundary peaks
 * left < right < n and at most n - 2 interior peaks, each strictly between
 * them. */
#include <math.h>
#include <stdlib.h>

#include "fuzz.h"
#include "shellbd.h"

static int fuzz_linescan(const uint8_t *data, size_t size)
{
  fuzz_file file;
  if (fuzz_file_open(&file, data, size) != 0)
    return 0;
  shellbd_linescan_profile *profile = NULL;
  shellbd_error err = { 0 };
  int status = shellbd_linescan_read(file.path, &profile, &err);
  fuzz_file_close(&file);
  if (status != SHELLBD_OK) {
    if (profile != NULL)
      fuzz_fail("linescan", "a failed read returned a profile");
    return 0;
  }
  const size_t n = profile->n;
  if (n < 3)
    fuzz_fail("linescan", "a profile of fewer than 3 samples");
  for (size_t i = 0; i < n; i++)
    if (!isfinite(profile->x[i]) || !isfinite(profile->y[i])
        || (i > 0 && !(profile->x[i] > profile->x[i - 1])))
      fuzz_fail("linescan", "a profile with a bad sample");
  shellbd_linescan_workspace *w = shellbd_linescan_alloc(n);
  if (w != NULL) {
    shellbd_linescan_params p;
    shellbd_linescan_params_default(&p);
    shellbd_linescan_result r;
    if (shellbd_linescan_analyse(w, profile->x, profile->y, n, &p, &r, &err)
        == SHELLBD_OK) {
      if (!(r.left < r.right && r.right < n) || r.peaks > n - 2)
        fuzz_fail("linescan", "boundary peaks out of order");
      for (size_t k = 0; k < r.peaks; k++) {
        size_t at = shellbd_linescan_peak(w, k);
        if (!(at > r.left && at < r.right))
          fuzz_fail("linescan", "an interior peak outside the boundaries");
      }
    }
    shellbd_linescan_free(w);
  }
  shellbd_linescan_profile_free(profile);
  return 0;
}

SHELLBD_FUZZ_ENTRY(linescan)
