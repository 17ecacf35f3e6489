/* fit_eq3.c: the two-regime fit of Eq. 3 on synthetic data of known answer.
 *
 *   dL(F) = F (1/k1 + (1/k2) F/F1) / (1 + F/F1)                  (Eq. 3)
 *
 * Data: Eq. 3 with k1 = 17.3, k2 = 54.6 f0/a, F1 = 4.35 f0 (about what the
 * tutorial's N = 80 shells give) at 12 tensions, each point moved by a
 * deterministic +-1.5% ripple (no random numbers, so the output is
 * reproducible), with standard errors of 2% of dL.  The fit should recover
 * the parameters to within a few of its standard errors, and the derived
 * F2 = F1 k2/k1, l1 = dL(F1) (Eq. 4) and l2 = dL(F2) (Eq. 5).
 *
 * Build: cc fit_eq3.c $(pkg-config --cflags --libs shellbd)
 * Units: whatever goes in (here f0, a, f0/a). */
#include <math.h>
#include <stdio.h>
#include <shellbd.h>

#define N_POINTS 12

int main(void)
{
  const double k1 = 17.3, k2 = 54.6, F1 = 4.35;
  const double force[N_POINTS] = { 1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64 };
  double dL[N_POINTS], sigma[N_POINTS];

  printf("true: k1 = %g, k2 = %g f0/a, F1* = %g f0\n", k1, k2, F1);
  printf("     F          dL       sigma\n");
  for (size_t i = 0; i < N_POINTS; i++) {
    double exact = shellbd_fit_eq3_model(k1, k2, F1, force[i]);
    dL[i] = exact * (1 + 0.015 * sin(2.7 * (double) i + 0.4));
    sigma[i] = 0.02 * exact;
    printf("%6g  %10.6f  %10.6f\n", force[i], dL[i], sigma[i]);
  }

  shellbd_fit_params p;
  shellbd_fit_params_default(&p);
  shellbd_fit_workspace *w = shellbd_fit_alloc(N_POINTS);
  if (w == NULL) {
    fprintf(stderr, "fit_eq3: cannot allocate the fit workspace\n");
    return 1;
  }
  shellbd_error err = { 0 };
  shellbd_fit_result r;
  if (shellbd_fit_eq3(w, force, dL, sigma, &p, &r, &err) != SHELLBD_OK) {
    fprintf(stderr, "fit_eq3: %s\n", err.message);
    shellbd_fit_free(w);
    return 1;
  }
  /* A fit can converge and still not constrain both regimes. */
  int constrained = shellbd_fit_eq3_check(&r, &p, &err) == SHELLBD_OK;

  printf("fit (%zu points, weights 1/sigma^2):\n", r.points);
  printf("  k1  = %.4g +- %.2g f0/a\n", r.k1, r.k1_se);
  printf("  k2  = %.4g +- %.2g f0/a\n", r.k2, r.k2_se);
  printf("  F1* = %.4g +- %.2g f0\n", r.F1, r.F1_se);
  printf("  F2* = %.4g +- %.2g f0   (F1* k2/k1)\n", r.F2, r.F2_se);
  printf("  l1  = %.4g +- %.2g a    (Eq. 4)\n", r.l1, r.l1_se);
  printf("  l2  = %.4g +- %.2g a    (Eq. 5)\n", r.l2, r.l2_se);
  printf("  chi2/dof = %.3g (dof %zu)\n", r.chi2_dof, r.dof);
  printf("  tensions below F1* %zu, above F1* %zu, above F2* %zu\n",
         r.below_F1, r.above_F1, r.above_F2);
  printf("  both regimes constrained: %s\n",
         constrained ? "yes" : err.message);
  printf("  |fit - true| / se: k1 %.2f, k2 %.2f, F1* %.2f\n",
         fabs(r.k1 - k1) / r.k1_se, fabs(r.k2 - k2) / r.k2_se,
         fabs(r.F1 - F1) / r.F1_se);

  shellbd_fit_free(w);
  return 0;
}
