/* shellbd/hessian.h: the analytic Hessian H = d^2 U / dr dr of the energy of
 * forces.h, as a compressed-sparse-row (CSR) matrix that needs no SUNDIALS.
 *
 * Every pair term U = phi(d) of forces.h (bonds, and Eq. 1 for all pairs)
 * with phi(d) = k (d - l)^2 / 2, u = (r_i - r_j) / d and t = phi'(d) / d =
 * k (d - l) / d contributes the 3x3 block
 *   K = phi''(d) u u^T + (phi'(d) / d) (I - u u^T) = (k - t) u u^T + t I
 * to H_ii and H_jj and -K to H_ij and H_ji.  The load -F (x_max - x_min) is
 * linear in r and contributes nothing, so H does not depend on F.  A term
 * contributes exactly where forces.c adds a force: bonds with d > 0 (PULL
 * bonds only for d > l), repulsive pairs with 0 < d < c_ij.  A pair exactly
 * at contact (d = c_ij) or a PULL bond exactly at rest length contributes
 * nothing: the one-sided limit from the side where the term vanishes, the
 * side forces.c takes.
 *
 * Layout: degree of freedom a N + i is coordinate a (x, y, z) of bead i, as
 * positions (network.h), so H acts on the 3N position vector directly.  Row
 * a N + i holds the columns b N + j for b = x, y, z and j in {i} U {beads
 * interacting with i}, ascending.  Every diagonal entry is stored (possibly
 * zero), which SUNDIALS needs to form I - gamma J in place.  H is exactly
 * symmetric (the two blocks of a pair are the same numbers), so the arrays
 * are also its compressed-sparse-column form.
 *
 * The rigid modes (the zero modes of the internal energy) and a dense
 * eigen-solver for the stability of a state live here too; the sparse
 * shift-invert solver needs KLU and lives in zerot.h. */
#ifndef SHELLBD_HESSIAN_H
#define SHELLBD_HESSIAN_H

#include <stddef.h>
#include "shellbd/network.h"
#include "shellbd/neighbours.h"
#include "shellbd/status.h"

typedef struct shellbd_hessian shellbd_hessian;

/* A Hessian for networks of n_beads beads; storage grows as pairs come into
 * contact (geometrically, like the neighbour list).  NULL when n_beads is 0
 * or memory runs out.  shellbd_hessian_free(NULL) is a no-op. */
shellbd_hessian *shellbd_hessian_alloc(size_t n_beads);
void shellbd_hessian_free(shellbd_hessian *h);

/* Assembles H at positions r (3N).  nl: a neighbour list with cutoff >= the
 * network's largest contact distance (updated here, as in
 * shellbd_forces_compute), or NULL for the O(N^2) all-pairs reference.
 * SHELLBD_EINVAL when the network's size differs from the allocation,
 * SHELLBD_ENOMEM when storage cannot grow, or the neighbour update's
 * status. */
int shellbd_hessian_compute(shellbd_hessian *h, const shellbd_network *net,
                            const double *r, shellbd_neighbours *nl,
                            shellbd_error *err);

/* A model of H for a minimiser's step (zerot/minimize.c): H plus, for
 * every pair with c <= d < c + margin, the normal stiffness k_ij u u^T it
 * will have once the pair touches.  Eq. 1 has no force at contact, so a
 * relaxed packing has pairs at d = c (to round-off), where H jumps by k_ij:
 * H alone is the model on the opening side only, and a step that closes
 * such a pair meets a stiffness H does not know.  margin = 0 is H.  With
 * a neighbour list the extra pairs are those it holds (all within
 * c + margin right after a rebuild when margin <= skin, possibly fewer
 * later: a model, not an exact matrix).  SHELLBD_EINVAL for a negative or
 * non-finite margin, else as shellbd_hessian_compute. */
int shellbd_hessian_compute_model(shellbd_hessian *h,
                                  const shellbd_network *net, const double *r,
                                  shellbd_neighbours *nl, double margin,
                                  shellbd_error *err);

/* The CSR arrays of the last assembly, owned by h, valid until the next
 * compute: dim() = 3N rows and columns, row_ptr[dim + 1], col[nnz],
 * val[nnz]. */
size_t shellbd_hessian_dim(const shellbd_hessian *h);
size_t shellbd_hessian_nnz(const shellbd_hessian *h);
const size_t *shellbd_hessian_row_ptr(const shellbd_hessian *h);
const size_t *shellbd_hessian_col(const shellbd_hessian *h);
const double *shellbd_hessian_val(const shellbd_hessian *h);
/* Interacting bead pairs of the last assembly (bond or contact, merged). */
size_t shellbd_hessian_pairs(const shellbd_hessian *h);

/* out = H v (3N each, distinct arrays). */
void shellbd_hessian_matvec(const shellbd_hessian *h, const double *v,
                            double *out);
/* The dense matrix, dim x dim, into a (symmetric: row- and column-major
 * alike). */
void shellbd_hessian_to_dense(const shellbd_hessian *h, double *a);
/* Gershgorin bound max_i sum_j |H_ij| >= the largest |eigenvalue|. */
double shellbd_hessian_gershgorin(const shellbd_hessian *h);

/* ---- rigid modes ---------------------------------------------------------
 * The internal energy (bonds and Eq. 1) is invariant under translations and
 * rotations, so its Hessian H always has the three translations as zero
 * modes.  The rotations are zero modes only where the internal forces vanish:
 * differentiating V(R r) = V(r) twice gives H (A r) = A grad V for a
 * rotation generator A.  At an equilibrium under tension F, grad V = F e (e:
 * +x^ on pole_max, -x^ on pole_min), so H (A r) = F A e, which vanishes for
 * rotations about the load axis x only.  The load -F (x_max - x_min) is
 * itself invariant under translations and rotations about x, not about y or
 * z (the tension aligns the poles with x, with stiffness F (x_max - x_min)).
 * The exact symmetries of U are therefore the six rigid motions at F = 0
 * and four (three translations, rotation about x) at F != 0; these are the
 * modes the solvers of zerot.h remove. */
#define SHELLBD_ROTATE_X 1u
#define SHELLBD_ROTATE_Y 2u
#define SHELLBD_ROTATE_Z 4u
#define SHELLBD_ROTATE_ALL 7u
#define SHELLBD_MAX_RIGID_MODES 6

/* The rotations that are symmetries of U at this tension:
 * SHELLBD_ROTATE_ALL for F == 0, SHELLBD_ROTATE_X otherwise. */
unsigned shellbd_hessian_symmetries(double tension);

/* The three translations and the rotations in `rotations` (about the axes
 * through the centroid of all beads) at positions r, orthonormalised
 * (modified Gram-Schmidt, twice), into modes (SHELLBD_MAX_RIGID_MODES x 3N,
 * mode k at modes + 3N k).  A rotation that vanishes for this geometry (all
 * beads on a line) is dropped.  Returns the number of modes written. */
size_t shellbd_hessian_rigid_modes(const shellbd_network *net, const double *r,
                                   unsigned rotations, double *modes);

/* ---- dense eigenvalues (LAPACK dsyevr) ----------------------------------
 * The lowest eigenvalues of H on the orthogonal complement of m orthonormal
 * modes Q, from B = P H P + alpha Q Q^T with P = I - Q Q^T and alpha above
 * the Gershgorin bound, so that the m eigenvalues alpha of B lie above the
 * spectrum of interest.  Memory: (3N)^2 doubles plus LAPACK's work, so
 * meant for N up to about 2000 (the cross-check of the sparse solver). */
typedef struct shellbd_hessian_eigen shellbd_hessian_eigen;

/* A workspace for n_beads beads and up to k_max eigenpairs.  NULL on bad
 * sizes or out of memory. */
shellbd_hessian_eigen *shellbd_hessian_eigen_alloc(size_t n_beads,
                                                   size_t k_max);
void shellbd_hessian_eigen_free(shellbd_hessian_eigen *w);

/* The k lowest eigenvalues (ascending) into lambda, and when vectors is not
 * NULL the eigenvectors (3N x k, vector j at vectors + 3N j).  modes: m
 * orthonormal vectors of 3N (m <= SHELLBD_MAX_RIGID_MODES), e.g. from
 * shellbd_hessian_rigid_modes.  SHELLBD_EINVAL for k = 0, k > k_max or
 * k > 3N - m; SHELLBD_ESOLVER when LAPACK reports a failure. */
int shellbd_hessian_eigen_lowest(shellbd_hessian_eigen *w,
                                 const shellbd_hessian *h, const double *modes,
                                 size_t m, size_t k, double *lambda,
                                 double *vectors, shellbd_error *err);

#endif
