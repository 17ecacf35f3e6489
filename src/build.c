/* build.c: shell construction (shellbd/build.h; Methods of the paper and the
 * annulus bonding of the authors' code, documented in docs/model.md). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>

#include "shellbd/build.h"
#include "shellbd/forces.h"
#include "shellbd/rng.h"
#include "shellbd/stability.h"
#include "shellbd/version.h"

void shellbd_build_params_default(shellbd_build_params *p)
{
  p->beads = 250;
  p->radius = sqrt(250.0 / 20.0); /* sigma = N / R^2 = 20, as in Fig. 1 */
  p->z = 6;
  p->z_max = 8;
  p->k_bond = 100;
  p->k_exc = 100;
  p->tau_build = 100;
  p->dt = 5e-4;
  p->annulus_start = 0.75;
  p->annulus_step = 0.075;
  p->seed = 1;
  p->rng = SHELLBD_RNG_DEFAULT;
  p->mixing = SHELLBD_MIXING_PAPER;
  p->drag = 1;
  p->recentre_every = 0;
  p->post_bond_steps = 0;
  p->pole_rule = SHELLBD_POLES_EXTREMAL;
  p->load_fraction = 0;
}

int shellbd_build_params_check(const shellbd_build_params *p,
                               shellbd_error *err)
{
  if (p->z < 1)
    return shellbd_error_set(err, SHELLBD_EINVAL, "z: must be >= 1, got %d",
                             p->z);
  if (p->z > p->z_max)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "z: must not exceed zmax (%d), got %d", p->z_max,
                             p->z);
  if (p->beads < (size_t) p->z + 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "beads: need at least z + 1 = %d beads, got %zu",
                             p->z + 1, p->beads);
  if (!(p->radius > 0) || !isfinite(p->radius))
    return shellbd_error_set(err, SHELLBD_EINVAL, "radius: must be > 0, got %g",
                             p->radius);
  if (!(p->k_bond > 0) || !isfinite(p->k_bond))
    return shellbd_error_set(err, SHELLBD_EINVAL, "kbond: must be > 0, got %g",
                             p->k_bond);
  if (!(p->k_exc > 0) || !isfinite(p->k_exc))
    return shellbd_error_set(err, SHELLBD_EINVAL, "kexc: must be > 0, got %g",
                             p->k_exc);
  if (!(p->dt > 0) || !isfinite(p->dt))
    return shellbd_error_set(err, SHELLBD_EINVAL, "dt: must be > 0, got %g",
                             p->dt);
  if (!(p->tau_build > 0) || !isfinite(p->tau_build))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "tau-build: must be > 0, got %g", p->tau_build);
  if (!(p->annulus_start > 0) || !(p->annulus_step > 0)
      || !isfinite(p->annulus_start) || !isfinite(p->annulus_step))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "annulus: start and step must be > 0");
  if (p->mixing != SHELLBD_MIXING_CODE && p->mixing != SHELLBD_MIXING_PAPER)
    return shellbd_error_set(err, SHELLBD_EINVAL, "mixing: unknown rule");
  /* The relaxation is explicit Euler at the build's drag (1, or 1/kT under
   * the authors' mobility) under Eq. 1 alone (no bonds yet): the stability
   * bound of stability.h with up to z_max contacts of k_exc per bead, the
   * estimate `sweep` uses for its stages (docs/robustness.md), and at least
   * one step. */
  if (llround(p->tau_build / p->dt) < 1)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "dt: %g is longer than twice tau-build %g: the "
                             "relaxation would take no step", p->dt,
                             p->tau_build);
  if (!(p->drag > 0) || !isfinite(p->drag))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "build drag: must be > 0, got %g", p->drag);
  const double relax_drag = p->drag, k_eff = (double) p->z_max * p->k_exc;
  shellbd_stability bound = { .k_eff = k_eff, .bead = SIZE_MAX, .bonds = 0,
                              .contacts = (size_t) p->z_max,
                              .dt_max = 2.0 * relax_drag / k_eff };
  int status = shellbd_stability_check(&bound, p->dt, relax_drag,
                                       "dt (relaxation)", err);
  if (status != SHELLBD_OK)
    return status;
  /* The beads are placed and relaxed at their mean spacing
   * sqrt(4 pi R^2 / N), against the contact distance of the shell species
   * (1 a): far below it every bead overlaps dozens, far above it none
   * touches and Eq. 1 does nothing.  Both are refused at a factor of 10,
   * well outside the paper's densities sigma = N/R^2 = 2..40 (spacing
   * 2.5..0.56 a). */
  const double contact = 1.0, factor = 10.0;
  double spacing = p->radius * sqrt(4 * M_PI / (double) p->beads);
  if (!(spacing >= contact / factor) || !(spacing <= contact * factor))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "radius: R = %g with %zu beads gives a bead "
                             "spacing sqrt(4 pi R^2/N) = %.3g a, %s the contact "
                             "distance %g a (beads %s); choose R near "
                             "sqrt(N/sigma), sigma = 2..40 in the paper",
                             p->radius, p->beads, spacing,
                             spacing < contact ? "below a tenth of"
                                               : "above ten times",
                             contact,
                             spacing < contact ? "would overlap by dozens"
                                               : "would never touch");
  return SHELLBD_OK;
}

void shellbd_build_place(size_t n_beads, double radius, gsl_rng *rng,
                         double *r)
{
  for (size_t i = 0; i < n_beads; i++) {
    double x, y, z;
    gsl_ran_dir_3d(rng, &x, &y, &z);
    r[i] = radius * x;
    r[n_beads + i] = radius * y;
    r[2 * n_beads + i] = radius * z;
  }
}

/* Projects beads 0 .. count - 1 (stride n) radially onto the sphere of the
 * given radius. */
static void project(size_t n, double *r, size_t count, double radius)
{
  for (size_t i = 0; i < count; i++) {
    double d = sqrt(r[i] * r[i] + r[n + i] * r[n + i]
                    + r[2 * n + i] * r[2 * n + i]);
    if (d > 0) {
      double s = radius / d;
      r[i] *= s;
      r[n + i] *= s;
      r[2 * n + i] *= s;
    }
  }
}

void shellbd_build_box_init(shellbd_build_box *box, double radius)
{
  box->lx = 4.05 * radius; /* initialize_system_params, BOX_RESIZE on */
  box->ly = box->lx;
}

/* resize_box (run_resize_box.cpp:36-84); lengths in a = the code's
 * MONO_DIAM. */
int shellbd_build_box_resize(shellbd_build_box *box, double radius,
                             double width_x, double width_y, double width_z)
{
  double predicted = 1.25 * (width_x + 0.75 * radius);
  int changed = 0;
  if (predicted > box->lx) {
    box->lx = 1.14 * predicted;
    changed = 1;
  } else if (predicted < 0.73 * box->lx) {
    box->lx = 0.9 * box->lx;
    changed = 1;
  }
  if (width_y < 0.6 * box->ly) {
    if (box->ly > 6.0 && width_z < 0.6 * box->ly) {
      box->ly = 0.9 * box->ly;
      changed = 1;
    }
  } else if (1.38 * width_y > box->ly || 1.38 * width_z > box->ly) {
    box->ly = 1.09 * box->ly;
    changed = 1;
  }
  return changed;
}

static void centre_of_mass(size_t n, const double *r, double cm[3])
{
  for (int d = 0; d < 3; d++) {
    double sum = 0;
    for (size_t i = 0; i < n; i++)
      sum += r[(size_t) d * n + i];
    cm[d] = sum / (double) n;
  }
}

/* recenter (initialize_sim.cpp:443-476) in the frame centred on the box:
 * subtract cm; should a bead then lie outside the box, shift every bead
 * back by 1.5 times the largest overshoot on each side, as the code does. */
static void recentre(size_t n, double *r, const double cm[3],
                     const shellbd_build_box *box)
{
  for (int d = 0; d < 3; d++) {
    double *c = r + (size_t) d * n;
    double half = box == NULL ? INFINITY : 0.5 * (d == 0 ? box->lx : box->ly);
    double low = 0, high = 0;
    for (size_t i = 0; i < n; i++) {
      c[i] -= cm[d];
      if (c[i] < -half) {
        if (c[i] + half < low)
          low = c[i] + half;
      } else if (c[i] > half) {
        if (c[i] - half > high)
          high = c[i] - half;
      }
    }
    double shift = -1.5 * low - 1.5 * high;
    if (shift != 0)
      for (size_t i = 0; i < n; i++)
        c[i] += shift;
  }
}

static void extents(size_t n, const double *r, double width[3])
{
  for (int d = 0; d < 3; d++) {
    const double *c = r + (size_t) d * n;
    double lo = c[0], hi = c[0];
    for (size_t i = 1; i < n; i++) {
      if (c[i] < lo)
        lo = c[i];
      if (c[i] > hi)
        hi = c[i];
    }
    width[d] = hi - lo;
  }
}

int shellbd_build_relax(shellbd_network *net, double radius, double tau,
                        double dt, shellbd_error *err)
{
  return shellbd_build_relax_at(net, radius, tau, dt, 1.0, 0, NULL, err);
}

int shellbd_build_relax_at(shellbd_network *net, double radius, double tau,
                           double dt, double drag,
                           unsigned long recentre_every,
                           shellbd_build_box *box, shellbd_error *err)
{
  return shellbd_build_relax_confined(net, net->n_beads, radius, tau, dt,
                                      drag, recentre_every, box, err);
}

int shellbd_build_relax_confined(shellbd_network *net, size_t confined,
                                 double radius, double tau, double dt,
                                 double drag, unsigned long recentre_every,
                                 shellbd_build_box *box, shellbd_error *err)
{
  if (confined > net->n_beads)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "relaxation: %zu beads to confine, network has "
                             "%zu", confined, net->n_beads);
  if (!(drag > 0) || !isfinite(drag))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "relaxation: drag must be > 0, got %g", drag);
  if (recentre_every > 0 && box == NULL)
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "relaxation: box checks need a box");
  size_t n = net->n_beads;
  double *f = malloc(3 * n * sizeof *f);
  shellbd_error nl_err = { 0 };
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.3, &nl_err);
  if (f == NULL || nl == NULL) {
    free(f);
    shellbd_neighbours_free(nl);
    return nl == NULL ? shellbd_error_set(err, nl_err.status, "relaxation: "
                                          "%s", nl_err.message)
                      : shellbd_error_set(err, SHELLBD_ENOMEM,
                                          "relaxation: out of memory");
  }
  unsigned long steps = (unsigned long) llround(tau / dt);
  double half = 0.5 * tau;
  double mobility_dt = dt / drag; /* dt itself at drag 1 */
  int status = SHELLBD_OK;
  for (unsigned long s = 1; s <= steps; s++) {
    status = shellbd_forces_compute(net, net->r, 0.0, nl, f, NULL);
    if (status != SHELLBD_OK) {
      shellbd_error_set(err, status, "relaxation step %lu: %s", s,
                        shellbd_strerror(status));
      break;
    }
    for (size_t k = 0; k < 3 * n; k++)
      net->r[k] += f[k] * mobility_dt; /* zero temperature */
    /* the code's step index is s - 1; its centre of mass is taken after
     * the move, before the projection (create_shell.cpp:53-92) */
    int check = recentre_every > 0 && (s - 1) % recentre_every == 0;
    double cm[3];
    if (check)
      centre_of_mass(n, net->r, cm);
    double t = (double) s * dt;
    double target = t < half ? radius * (2.0 - t / half) : radius;
    project(n, net->r, confined, target);
    if (check) {
      double width[3];
      extents(n, net->r, width);
      if (shellbd_build_box_resize(box, radius, width[0], width[1], width[2]))
        recentre(n, net->r, cm, box);
    }
  }
  free(f);
  shellbd_neighbours_free(nl);
  return status;
}

int shellbd_build_settle(shellbd_network *net, unsigned long steps,
                         double dt, double drag,
                         const shellbd_build_box *box, shellbd_error *err)
{
  if (!(drag > 0) || !isfinite(drag) || !(dt > 0) || !isfinite(dt))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "post-bond steps: drag and dt must be > 0");
  size_t n = net->n_beads;
  double *f = malloc(3 * n * sizeof *f);
  shellbd_error nl_err = { 0 };
  shellbd_neighbours *nl = shellbd_forces_neighbours_alloc(net, 0.3, &nl_err);
  if (f == NULL || nl == NULL) {
    free(f);
    shellbd_neighbours_free(nl);
    return nl == NULL ? shellbd_error_set(err, nl_err.status, "post-bond "
                                          "steps: %s", nl_err.message)
                      : shellbd_error_set(err, SHELLBD_ENOMEM,
                                          "post-bond steps: out of memory");
  }
  double mobility_dt = dt / drag;
  int status = SHELLBD_OK;
  for (unsigned long s = 1; s <= steps; s++) {
    status = shellbd_forces_compute(net, net->r, 0.0, nl, f, NULL);
    if (status != SHELLBD_OK) {
      shellbd_error_set(err, status, "post-bond step %lu: %s", s,
                        shellbd_strerror(status));
      break;
    }
    for (size_t k = 0; k < 3 * n; k++)
      net->r[k] += f[k] * mobility_dt;
  }
  if (status == SHELLBD_OK) {
    double cm[3];
    centre_of_mass(n, net->r, cm);
    recentre(n, net->r, cm, box);
  }
  free(f);
  shellbd_neighbours_free(nl);
  return status;
}

void shellbd_build_box_poles(const shellbd_network *net,
                             const shellbd_build_box *box, size_t *pole_min,
                             size_t *pole_max)
{
  size_t n = net->n_beads;
  const double *x = net->r, *y = net->r + n, *z = net->r + 2 * n;
  double half = 0.5 * box->lx, best_lo = INFINITY, best_hi = INFINITY;
  size_t lo = 0, hi = 0;
  for (size_t i = 0; i < n; i++) {
    if (net->species[i] != SHELLBD_SPECIES_SHELL)
      continue;
    double t = y[i] * y[i] + z[i] * z[i];
    double d_lo = (x[i] + half) * (x[i] + half) + t;
    double d_hi = (x[i] - half) * (x[i] - half) + t;
    if (d_lo < best_lo) {
      best_lo = d_lo;
      lo = i;
    }
    if (d_hi < best_hi) {
      best_hi = d_hi;
      hi = i;
    }
  }
  *pole_min = lo;
  *pole_max = hi;
}

/* adjacency of the annulus phase: at most z_max partners per bead */
typedef struct {
  size_t *partner;  /* n * width */
  size_t *degree;   /* n */
  size_t width;
} adjacency;

static int bonded(const adjacency *a, size_t i, size_t j)
{
  for (size_t k = 0; k < a->degree[i]; k++)
    if (a->partner[i * a->width + k] == j)
      return 1;
  return 0;
}

int shellbd_build_bond(shellbd_network *net, double radius, int z, int z_max,
                       double k_bond, double annulus_start,
                       double annulus_step, shellbd_error *err)
{
  size_t n = net->n_beads;
  const double *x = net->r, *y = net->r + n, *zc = net->r + 2 * n;
  adjacency a = { calloc(n * (size_t) z_max, sizeof(size_t)),
                  calloc(n, sizeof(size_t)), (size_t) z_max };
  double *dist = malloc(n * sizeof *dist);
  size_t *near = malloc(n * sizeof *near);
  if (a.partner == NULL || a.degree == NULL || dist == NULL || near == NULL) {
    free(a.partner);
    free(a.degree);
    free(dist);
    free(near);
    return shellbd_error_set(err, SHELLBD_ENOMEM, "bonding: out of memory");
  }
  double spacing = sqrt(4 * M_PI * radius * radius / (double) n);
  double farthest = 0;
  for (size_t i = 0; i < n; i++) {
    double d = sqrt(x[i] * x[i] + y[i] * y[i] + zc[i] * zc[i]);
    if (d > farthest)
      farthest = d;
  }
  /* No two beads are farther apart than 2 * farthest: past that radius the
   * annuli are empty and the search for bead i ends unsatisfied. */
  double search_end = 2 * farthest + annulus_step * spacing;
  double local = 3 * spacing;
  int status = SHELLBD_OK;
  for (size_t i = 0; i < n && status == SHELLBD_OK; i++) {
    size_t count = 0;
    for (size_t j = 0; j < n; j++) {
      double dx = x[i] - x[j], dy = y[i] - y[j], dz = zc[i] - zc[j];
      dist[j] = sqrt(dx * dx + dy * dy + dz * dz);
      if (j != i && dist[j] <= local)
        near[count++] = j;
    }
    int widened = 0;
    double inner = 0, outer = annulus_start * spacing;
    while (a.degree[i] < (size_t) z && inner < search_end) {
      if (outer > local && !widened) {
        count = 0; /* rare: fall back to every bead, still in index order */
        for (size_t j = 0; j < n; j++)
          if (j != i)
            near[count++] = j;
        widened = 1;
      }
      for (size_t k = 0; k < count; k++) {
        size_t j = near[k];
        if (dist[j] > inner && dist[j] <= outer && !bonded(&a, i, j)
            && a.degree[i] < (size_t) z_max && a.degree[j] < (size_t) z_max) {
          status = shellbd_network_add_bond(net, i, j, dist[j], k_bond,
                                            SHELLBD_BOND_HARMONIC,
                                            SHELLBD_ORIGIN_SHELL);
          if (status != SHELLBD_OK)
            break;
          a.partner[i * a.width + a.degree[i]++] = j;
          a.partner[j * a.width + a.degree[j]++] = i;
        }
      }
      inner = outer;
      outer += annulus_step * spacing;
    }
  }
  free(a.partner);
  free(a.degree);
  free(dist);
  free(near);
  if (status != SHELLBD_OK)
    return shellbd_error_set(err, status, "bonding: %s",
                             shellbd_strerror(status));
  return SHELLBD_OK;
}

int shellbd_build_connect(shellbd_network *net, double k_bond, size_t *added,
                          shellbd_error *err)
{
  size_t n = net->n_beads;
  const double *x = net->r, *y = net->r + n, *z = net->r + 2 * n;
  size_t *component = malloc(n * sizeof *component);
  if (component == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM, "connect: out of memory");
  size_t extra = 0;
  for (;;) {
    size_t count = shellbd_network_components(net, component);
    if (count == 0) {
      free(component);
      return shellbd_error_set(err, SHELLBD_ENOMEM, "connect: out of memory");
    }
    if (count == 1)
      break;
    /* closest pair between the component of bead 0 and the rest */
    double best = INFINITY;
    size_t best_i = 0, best_j = 0;
    for (size_t i = 0; i < n; i++) {
      if (component[i] != component[0])
        continue;
      for (size_t j = 0; j < n; j++) {
        if (component[j] == component[0])
          continue;
        double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
        double d = sqrt(dx * dx + dy * dy + dz * dz);
        if (d < best) {
          best = d;
          best_i = i;
          best_j = j;
        }
      }
    }
    int status = shellbd_network_add_bond(net, best_i, best_j, best, k_bond,
                                          SHELLBD_BOND_HARMONIC,
                                          SHELLBD_ORIGIN_CONNECT);
    if (status != SHELLBD_OK) {
      free(component);
      return shellbd_error_set(err, status, "connect: %s",
                               shellbd_strerror(status));
    }
    extra++;
  }
  free(component);
  if (added != NULL)
    *added = extra;
  return SHELLBD_OK;
}

int shellbd_build_record(shellbd_meta *m, const shellbd_build_params *p,
                         const char *model)
{
  int status = SHELLBD_OK;
  status |= shellbd_meta_setf(m, "library", "shellbd %s", shellbd_version());
  status |= shellbd_meta_set(m, "model", model);
  status |= shellbd_meta_setf(m, "build.beads", "%zu", p->beads);
  status |= shellbd_meta_set_double(m, "radius", p->radius);
  status |= shellbd_meta_setf(m, "build.z", "%d", p->z);
  status |= shellbd_meta_setf(m, "build.zmax", "%d", p->z_max);
  status |= shellbd_meta_set_double(m, "build.kbond", p->k_bond);
  status |= shellbd_meta_set_double(m, "build.kexc", p->k_exc);
  status |= shellbd_meta_set_double(m, "build.tau_build", p->tau_build);
  status |= shellbd_meta_set_double(m, "build.dt", p->dt);
  status |= shellbd_meta_set_double(m, "build.annulus_start", p->annulus_start);
  status |= shellbd_meta_set_double(m, "build.annulus_step", p->annulus_step);
  status |= shellbd_meta_setf(m, "seed", "%lu", p->seed);
  status |= shellbd_meta_set(m, "rng", p->rng ? p->rng : SHELLBD_RNG_DEFAULT);
  return status == SHELLBD_OK ? SHELLBD_OK : SHELLBD_ENOMEM;
}

/* The construction parameters of the authors' code (build.h); recorded
 * only where they differ from the paper's, so that a paper build's file is
 * what it was before they existed. */
static int record_code(shellbd_network *net, const shellbd_build_params *p,
                       const shellbd_build_box *box)
{
  shellbd_meta *m = net->meta;
  int status = SHELLBD_OK;
  if (p->drag != 1)
    status |= shellbd_meta_set_double(m, "build.drag", p->drag);
  if (p->recentre_every > 0)
    status |= shellbd_meta_setf(m, "build.recentre_every", "%lu",
                                p->recentre_every);
  if (p->post_bond_steps > 0)
    status |= shellbd_meta_setf(m, "build.post_bond_steps", "%lu",
                                p->post_bond_steps);
  if (p->pole_rule == SHELLBD_POLES_BOX) {
    status |= shellbd_meta_set(m, "build.poles", "box");
    status |= shellbd_meta_set_double(m, "build.box_x", box->lx);
  }
  if (p->load_fraction > 0)
    status |= shellbd_meta_set_double(m, "build.load_fraction",
                                      p->load_fraction);
  return status == SHELLBD_OK ? SHELLBD_OK : SHELLBD_ENOMEM;
}

/* The checks of the authors' construction parameters (build.h). */
static int check_code(const shellbd_build_params *p, shellbd_error *err)
{
  if (!(p->drag > 0) || !isfinite(p->drag))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "build drag: must be > 0, got %g", p->drag);
  if (p->pole_rule != SHELLBD_POLES_EXTREMAL && p->pole_rule != SHELLBD_POLES_BOX)
    return shellbd_error_set(err, SHELLBD_EINVAL, "poles: unknown rule");
  if (!(p->load_fraction >= 0) || !(p->load_fraction <= 1))
    return shellbd_error_set(err, SHELLBD_EINVAL,
                             "load-fraction: must be in [0, 1], got %g",
                             p->load_fraction);
  if (p->load_fraction > 0) {
    /* initialize_sim.cpp:15: (int) (N * frac) beads per pole */
    double count = floor((double) p->beads * p->load_fraction);
    if (count != 1)
      return shellbd_error_set(err, SHELLBD_EINVAL,
                               "load-fraction: floor(%zu * %g) = %.0f loaded "
                               "beads per pole; shellbd loads exactly one "
                               "(1/N <= fraction < 2/N)", p->beads,
                               p->load_fraction, count);
  }
  return SHELLBD_OK;
}

int shellbd_build_shell(const shellbd_build_params *p, shellbd_network **out,
                        shellbd_error *err)
{
  int status = shellbd_build_params_check(p, err);
  if (status == SHELLBD_OK)
    status = check_code(p, err);
  if (status != SHELLBD_OK)
    return status;
  shellbd_network *net = shellbd_network_alloc(p->beads);
  if (net == NULL)
    return shellbd_error_set(err, SHELLBD_ENOMEM,
                             "beads = %zu: out of memory", p->beads);
  net->species_table[0].k_exc = p->k_exc;
  net->mixing = p->mixing;
  gsl_rng *rng = shellbd_rng_alloc(p->rng, p->seed, err);
  if (rng == NULL) {
    shellbd_network_free(net);
    return err ? err->status : SHELLBD_EINVAL;
  }
  shellbd_build_place(p->beads, 2 * p->radius, rng, net->r);
  gsl_rng_free(rng);
  shellbd_build_box box;
  shellbd_build_box_init(&box, p->radius);
  status = shellbd_build_relax_at(net, p->radius, p->tau_build, p->dt,
                                  p->drag, p->recentre_every, &box, err);
  if (status == SHELLBD_OK)
    status = shellbd_build_bond(net, p->radius, p->z, p->z_max, p->k_bond,
                                p->annulus_start, p->annulus_step, err);
  size_t added = 0;
  if (status == SHELLBD_OK)
    status = shellbd_build_connect(net, p->k_bond, &added, err);
  if (status == SHELLBD_OK && p->post_bond_steps > 0)
    status = shellbd_build_settle(net, p->post_bond_steps, p->dt, p->drag,
                                  &box, err);
  if (status == SHELLBD_OK) {
    if (p->pole_rule == SHELLBD_POLES_BOX)
      shellbd_build_box_poles(net, &box, &net->pole_min, &net->pole_max);
    else
      shellbd_network_find_poles(net, net->r, &net->pole_min, &net->pole_max);
    status = shellbd_build_record(net->meta, p, "shell");
    if (status == SHELLBD_OK)
      status = record_code(net, p, &box);
    if (status == SHELLBD_OK)
      status = shellbd_meta_setf(net->meta, "build.connectivity_bonds", "%zu",
                                 added);
    if (status != SHELLBD_OK)
      shellbd_error_set(err, status, "build: out of memory");
  }
  if (status != SHELLBD_OK) {
    shellbd_network_free(net);
    return status;
  }
  *out = net;
  return SHELLBD_OK;
}
