/* observe.c: shape observables over the shell beads (shellbd/observe.h).
 *   L = max x - min x;  L_y, L_z likewise, L_perp = (L_y + L_z) / 2;
 *   pole distance |r_max - r_min|;
 *   f_n = |sum_j r_perp,j e^{i n phi_j}| / (pi N_s)          (Eq. 9)
 * about the shell's centre of mass in the y-z plane.  The extents update the
 * minimum and the maximum independently (the authors' code's `else if` could
 * miss one, see the reference facts). */
#include <math.h>
#include <string.h>

#include "shellbd/observe.h"
#include "shellbd/status.h"

static const shellbd_observable_desc table[SHELLBD_OBS_COUNT] = {
  SHELLBD_OBSERVABLES(SHELLBD_OBS_ROW_)
};

const shellbd_observable_desc *shellbd_observe_table(void)
{
  return table;
}

const char *shellbd_observe_name(int observable)
{
  return observable >= 0 && observable < SHELLBD_OBS_COUNT
             ? table[observable].name
             : "unknown";
}

static int selected(const shellbd_observable_desc *row, unsigned outputs)
{
  return (row->outputs & outputs) == outputs;
}

size_t shellbd_observe_names(char *buffer, size_t size,
                             const shellbd_observable_desc *rows, size_t count,
                             unsigned outputs, const char *separator)
{
  size_t length = 0, gap = strlen(separator);
  int first = 1;
  if (size > 0)
    buffer[0] = '\0';
  for (size_t o = 0; o < count; o++) {
    if (!selected(&rows[o], outputs))
      continue;
    const char *parts[2] = { first ? "" : separator, rows[o].name };
    size_t lengths[2] = { first ? 0 : gap, strlen(rows[o].name) };
    for (int k = 0; k < 2; k++) {
      if (length < size) {
        size_t room = size - 1 - length;
        size_t n = lengths[k] < room ? lengths[k] : room;
        memcpy(buffer + length, parts[k], n);
        buffer[length + n] = '\0';
      }
      length += lengths[k];
    }
    first = 0;
  }
  return length;
}

int shellbd_observe_write(FILE *stream, const shellbd_observable_desc *rows,
                          size_t count, unsigned outputs, const double *value)
{
  int first = 1, failed = 0;
  for (size_t o = 0; o < count && !failed; o++) {
    if (!selected(&rows[o], outputs))
      continue;
    failed = fprintf(stream, first ? "%.17g" : ",%.17g", value[o]) < 0;
    first = 0;
  }
  return failed ? SHELLBD_EIO : SHELLBD_OK;
}

/* The centre of mass of the shell beads in the y-z plane, the axis of the
 * polar coordinates of Eq. 9; returns the number of shell beads (0: none,
 * the centre not set). */
static size_t shell_centre(const shellbd_network *net, const double *r,
                           double *cy, double *cz)
{
  size_t n = net->n_beads, shell = 0;
  const double *y = r + n, *z = r + 2 * n;
  double sy = 0, sz = 0;
  for (size_t i = 0; i < n; i++) {
    if (net->species[i] != SHELLBD_SPECIES_SHELL)
      continue;
    sy += y[i];
    sz += z[i];
    shell++;
  }
  if (shell == 0)
    return 0;
  *cy = sy / (double) shell;
  *cz = sz / (double) shell;
  return shell;
}

/* f_n, n = 0 .. count - 1 (Eq. 9), about (cy, cz), over `shell` shell beads:
 * e^{i n phi} by repeated multiplication with e^{i phi} = (dy + i dz)/r. */
static void modes(const shellbd_network *net, const double *r, double cy,
                  double cz, size_t shell, size_t count, double *f)
{
  size_t n = net->n_beads;
  const double *y = r + n, *z = r + 2 * n;
  for (size_t m = 0; m < count; m++)
    f[m] = 0;
  /* re in f[], im accumulated beside it, in blocks of 64 modes */
  for (size_t first = 0; first < count; first += 64) {
    size_t k = count - first < 64 ? count - first : 64;
    double re[64] = { 0 }, im[64] = { 0 };
    for (size_t i = 0; i < n; i++) {
      if (net->species[i] != SHELLBD_SPECIES_SHELL)
        continue;
      double dy = y[i] - cy, dz = z[i] - cz;
      double r_perp = sqrt(dy * dy + dz * dz);
      if (r_perp == 0)
        continue; /* on the axis: contributes nothing to any mode */
      double c1 = dy / r_perp, s1 = dz / r_perp;
      double cn = 1, sn = 0;
      for (size_t m = 0; m < first + k; m++) {
        if (m >= first) {
          re[m - first] += r_perp * cn;
          im[m - first] += r_perp * sn;
        }
        double next_c = cn * c1 - sn * s1;
        sn = sn * c1 + cn * s1;
        cn = next_c;
      }
    }
    double norm = 1.0 / (M_PI * (double) shell);
    for (size_t m = 0; m < k; m++)
      f[first + m] = norm * hypot(re[m], im[m]);
  }
}

int shellbd_observe(const shellbd_network *net, const double *r,
                    shellbd_observables *obs)
{
  size_t n = net->n_beads;
  const double *x = r, *y = r + n, *z = r + 2 * n;
  size_t shell = 0;
  double lo[3] = { INFINITY, INFINITY, INFINITY };
  double hi[3] = { -INFINITY, -INFINITY, -INFINITY };
  double cy = 0, cz = 0;
  for (size_t i = 0; i < n; i++) {
    if (net->species[i] != SHELLBD_SPECIES_SHELL)
      continue;
    const double p[3] = { x[i], y[i], z[i] };
    for (int c = 0; c < 3; c++) {
      if (p[c] < lo[c])
        lo[c] = p[c];
      if (p[c] > hi[c])
        hi[c] = p[c];
    }
    shell++;
  }
  if (shell == 0 || shell_centre(net, r, &cy, &cz) == 0)
    return SHELLBD_EINVAL;
  obs->extension = hi[0] - lo[0];
  obs->transverse_y = hi[1] - lo[1];
  obs->transverse_z = hi[2] - lo[2];
  obs->transverse = 0.5 * (obs->transverse_y + obs->transverse_z);
  size_t a = net->pole_min, b = net->pole_max;
  obs->pole_distance = sqrt((x[b] - x[a]) * (x[b] - x[a])
                            + (y[b] - y[a]) * (y[b] - y[a])
                            + (z[b] - z[a]) * (z[b] - z[a]));

  modes(net, r, cy, cz, shell, SHELLBD_N_MODES, &obs->value[SHELLBD_OBS_F0]);
  return SHELLBD_OK;
}

int shellbd_observe_modes(const shellbd_network *net, const double *r,
                          size_t count, double *f)
{
  double cy, cz;
  size_t shell = shell_centre(net, r, &cy, &cz);
  if (shell == 0)
    return SHELLBD_EINVAL;
  modes(net, r, cy, cz, shell, count, f);
  return SHELLBD_OK;
}
