/* tests/check_linescan.c: linescan.h on synthetic line scans whose number
 * of buckles is known, and on ImageJ exports good and bad.
 *
 * A synthetic scan (5-pixel-wide line scans of 90 nm pixels, Methods):
 * n = 180 samples at x = 0.09 i um; background 61.3 outside the nucleus,
 * a lamina plateau of 207.5 inside (samples 31..149), two rim peaks of
 * height 830 (Gaussian, SD 2.2 samples) at samples 30 and 150, and k
 * interior peaks of height PLATEAU above the plateau (SD 3 samples), plus
 * Gaussian noise of SD s.
 *
 * The rims' maxima fall on samples 31 and 149 (the plateau step adds to
 * the rim's tail there), and the mean is taken strictly between them,
 * over 117 samples: the plateau plus the rims' tails from two samples out,
 * 2 * 830 * sum_{d >= 2} exp(-d^2 / (2 2.2^2)) / 117 = 19.2, plus
 * 207.5 * 3 sqrt(2 pi) / 117 = 13.3 per interior peak: 226.7 (k = 0) to
 * 266.6 (k = 3); the 15% threshold is then 53 to 99 above the plateau.
 * Smoothing white noise with a Gaussian of SD 2 samples divides its SD by
 * sqrt(2 sqrt(pi) 2) = 2.66.  Why the counts must be exact for s = 8
 * (smoothed SD 3.0): a false peak needs >= 17 SDs; a true one, smoothed
 * (SD 3 with SD 2: height times 3/sqrt(13) = 0.83, 172 above the plateau),
 * clears the highest threshold by 73 = 24 SDs. */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include "shellbd.h"
#include "testutil.h"

enum { NS = 180, RIM_L = 30, RIM_R = 150 };
static const double PLATEAU = 207.5, BACKGROUND = 61.3, RIM = 830.0;

static double gauss(double i, double centre, double sd) {
  double d = (i - centre) / sd;
  return exp(-0.5 * d * d);
}

/* The scan with interior peaks at the given sample positions. */
static void synth(gsl_rng *rng, double noise, const double *peaks, int k,
                  double *x, double *y) {
  for (int i = 0; i < NS; i++) {
    x[i] = 0.09 * i;
    double v = (i > RIM_L && i < RIM_R) ? PLATEAU : BACKGROUND;
    v += RIM * (gauss(i, RIM_L, 2.2) + gauss(i, RIM_R, 2.2));
    for (int q = 0; q < k; q++)
      v += PLATEAU * gauss(i, peaks[q], 3.0);
    y[i] = noise > 0 ? v + gsl_ran_gaussian(rng, noise) : v;
  }
}

START_TEST(test_known_counts) {
  static const double at[3] = { 63.0, 91.4, 122.7 };
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 3141);
  shellbd_linescan_workspace *w = shellbd_linescan_alloc(NS);
  ck_assert_ptr_nonnull(w);
  shellbd_linescan_params p;
  shellbd_linescan_params_default(&p);
  for (int k = 0; k <= 3; k++)
    for (int seed = 0; seed < 50; seed++) {
      double x[NS], y[NS];
      synth(rng, 8.0, at, k, x, y);
      shellbd_linescan_result r;
      shellbd_error err = { 0 };
      ck_assert_msg(shellbd_linescan_analyse(w, x, y, NS, &p, &r, &err)
                        == SHELLBD_OK, "k = %d: %s", k, err.message);
      ck_assert_msg(r.peaks == (size_t) k, "k = %d, seed %d: counted %zu", k,
                    seed, r.peaks);
      /* the rims are found at their samples (smoothing and noise move a
       * maximum of SD 2.2 by less than a sample here) */
      ck_assert_msg(r.left >= RIM_L - 1 && r.left <= RIM_L + 1, "left %zu",
                    r.left);
      ck_assert_msg(r.right >= RIM_R - 1 && r.right <= RIM_R + 1, "right %zu",
                    r.right);
      for (int q = 0; q < k; q++) {
        double pos = (double) shellbd_linescan_peak(w, (size_t) q);
        ck_assert_msg(fabs(pos - at[q]) <= 2.0, "peak %d at %g, not %g", q,
                      pos, at[q]);
      }
      ck_assert_close(r.level, (1.0 + p.threshold) * r.mean, 1e-12 * r.level);
    }
  shellbd_linescan_free(w);
  gsl_rng_free(rng);
}
END_TEST

START_TEST(test_smoothing_matters) {
  /* Noise of SD 35 and one peak: the threshold (1.15 (226.7 + 13.3) =
   * 276, 69 above the plateau) is 1.96 SDs of the raw noise, so ~2.5% of
   * the 117 interior samples cross it and false peaks appear in nearly
   * every raw scan; smoothed (SD 35/2.66 = 13.2), it is 5.2 SDs (P < 1e-7
   * per sample), and the peak (172 above the plateau) clears it by 7.8
   * SDs: exact counts. */
  static const double at[1] = { 88.8 };
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2718);
  shellbd_linescan_workspace *w = shellbd_linescan_alloc(NS);
  shellbd_linescan_params smooth, raw;
  shellbd_linescan_params_default(&smooth);
  raw = smooth;
  raw.smooth = 0.0;
  int raw_wrong = 0;
  for (int seed = 0; seed < 40; seed++) {
    double x[NS], y[NS];
    synth(rng, 35.0, at, 1, x, y);
    shellbd_linescan_result r;
    ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &smooth, &r, NULL),
                     SHELLBD_OK);
    ck_assert_msg(r.peaks == 1, "smoothed: %zu peaks", r.peaks);
    if (shellbd_linescan_analyse(w, x, y, NS, &raw, &r, NULL) != SHELLBD_OK
        || r.peaks != 1)
      raw_wrong++;
  }
  /* "nearly every scan": at least half of 40 (with ~2.9 crossings expected
   * per raw scan, merged into runs, P(a raw scan is right) < 0.2) */
  ck_assert_msg(raw_wrong >= 20, "only %d of 40 raw scans miscounted",
                raw_wrong);
  shellbd_linescan_free(w);
  gsl_rng_free(rng);
}
END_TEST

START_TEST(test_threshold) {
  /* One interior bump of 0.22 * 207.5 = 45.7 above the plateau (no noise,
   * no smoothing): the mean between the rims is 226.7 + 45.7 * 3 sqrt(2 pi)
   * / 117 = 229.6, so the bump's top (253.2) stands 10.3% above it:
   * counted at a 5% threshold, not at 15%.  The 10% is checked from the
   * result itself. */
  double x[NS], y[NS];
  for (int i = 0; i < NS; i++) {
    x[i] = 0.09 * i;
    y[i] = ((i > RIM_L && i < RIM_R) ? PLATEAU : BACKGROUND)
           + RIM * (gauss(i, RIM_L, 2.2) + gauss(i, RIM_R, 2.2))
           + 0.22 * PLATEAU * gauss(i, 97.0, 3.0);
  }
  shellbd_linescan_workspace *w = shellbd_linescan_alloc(NS);
  shellbd_linescan_params p;
  shellbd_linescan_params_default(&p);
  p.smooth = 0.0;
  shellbd_linescan_result r;
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &p, &r, NULL),
                   SHELLBD_OK);
  ck_assert_uint_eq(r.peaks, 0);
  double excess = y[97] / r.mean - 1.0;
  ck_assert_msg(excess > 0.07 && excess < 0.13, "bump %.3f above the mean",
                excess);
  p.threshold = 0.05;
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &p, &r, NULL),
                   SHELLBD_OK);
  ck_assert_uint_eq(r.peaks, 1);
  ck_assert_uint_eq(shellbd_linescan_peak(w, 0), 97);
  /* a flat-topped interior peak (5 equal samples) is one peak */
  for (int i = 70; i < 75; i++)
    y[i] = 1.5 * PLATEAU;
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &p, &r, NULL),
                   SHELLBD_OK);
  ck_assert_uint_eq(r.peaks, 2);
  ck_assert_uint_eq(shellbd_linescan_peak(w, 0), 70);
  /* background subtraction: with b above the plateau the mean between the
   * rims is negative and the scan is refused */
  p.background = 1000.0;
  shellbd_error err = { 0 };
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &p, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "mean signal") != NULL, "%s", err.message);
  shellbd_linescan_free(w);
}
END_TEST

START_TEST(test_paper_means) {
  /* Fig. 3E: 0.29 +- 0.18 for 7 relaxed laminas is 2 of 7 scans with one
   * peak: mean 2/7 = 0.2857, SE = sqrt((2 (5/7)^2 + 5 (2/7)^2) / 6 / 7)
   * = 0.1844; 0.86 +- 0.14 for stretched ones is 6 of 7: 0.8571 +-
   * 0.1429.  Synthetic scans with those counts reproduce them. */
  static const double at[1] = { 90.0 };
  const int relaxed[7] = { 0, 1, 0, 0, 0, 1, 0 };
  const int stretched[7] = { 1, 1, 1, 0, 1, 1, 1 };
  const int *sets[2] = { relaxed, stretched };
  const double mean_expect[2] = { 2.0 / 7.0, 6.0 / 7.0 };
  const double se_expect[2] = { 0.18442777, 0.14285714 };
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1654);
  shellbd_linescan_workspace *w = shellbd_linescan_alloc(NS);
  shellbd_linescan_params p;
  shellbd_linescan_params_default(&p);
  for (int set = 0; set < 2; set++) {
    double counts[7];
    for (int f = 0; f < 7; f++) {
      double x[NS], y[NS];
      synth(rng, 8.0, at, sets[set][f], x, y);
      shellbd_linescan_result r;
      ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &p, &r, NULL),
                       SHELLBD_OK);
      counts[f] = (double) r.peaks;
    }
    double mean, se;
    shellbd_stats_ensemble(counts, 7, &mean, &se);
    ck_assert_close(mean, mean_expect[set], 1e-15);
    ck_assert_close(se, se_expect[set], 1e-8);
  }
  shellbd_linescan_free(w);
  gsl_rng_free(rng);
}
END_TEST

START_TEST(test_analyse_errors) {
  shellbd_linescan_workspace *w = shellbd_linescan_alloc(NS);
  shellbd_linescan_params p;
  shellbd_linescan_params_default(&p);
  shellbd_linescan_result r;
  shellbd_error err = { 0 };
  double x[NS], y[NS];
  /* a ramp has no local maximum: no boundary */
  for (int i = 0; i < NS; i++) {
    x[i] = 0.09 * i;
    y[i] = 100.0 + 0.37 * i;
  }
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &p, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_msg(strstr(err.message, "boundary") != NULL, "%s", err.message);
  /* one rim only */
  for (int i = 0; i < NS; i++)
    y[i] = BACKGROUND + RIM * gauss(i, 77, 2.2);
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &p, &r, &err),
                   SHELLBD_EINVAL);
  /* parameters out of range, too many samples, a non-finite sample */
  shellbd_linescan_params bad = p;
  bad.boundary_level = 1.0;
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &bad, &r, &err),
                   SHELLBD_EINVAL);
  bad = p;
  bad.smooth = -1.0;
  ck_assert_int_eq(shellbd_linescan_params_check(&bad, &err), SHELLBD_EINVAL);
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS + 1, &p, &r, &err),
                   SHELLBD_EINVAL);
  y[17] = NAN;
  ck_assert_int_eq(shellbd_linescan_analyse(w, x, y, NS, &p, &r, &err),
                   SHELLBD_EINVAL);
  ck_assert_ptr_null(shellbd_linescan_alloc(0));
  shellbd_linescan_free(NULL);
  shellbd_linescan_free(w);
}
END_TEST

/* ---------------------------------------------------------------- files */

static char dir[512];

static void setup(void) { tu_mkdtemp(dir, sizeof dir); }
static void teardown(void) { tu_rmdir_all(dir); }

static char *file(const char *name, const char *text) {
  static char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  tu_write_file(path, text);
  return path;
}

START_TEST(test_read_formats) {
  static const struct {
    const char *name, *text, *xcol, *ycol;
  } cases[] = {
    { "xy.csv", "X,Y\n0,101.5\n0.09,133.25\n0.18,97\n0.27,88.5\n", "X", "Y" },
    { "fiji.csv", "Distance_(microns),Gray_Value\n0,101.5\n0.09,133.25\n"
      "0.18,97\n0.27,88.5\n", "Distance_(microns)", "Gray_Value" },
    { "index.csv", " ,X,Y\n1,0,101.5\n2,0.09,133.25\n3,0.18,97\n4,0.27,88.5\n",
      "X", "Y" },
    { "quoted.csv", "\"\",\"X\",\"Y\"\r\n1,0,101.5\r\n2,0.09,133.25\r\n"
      "3,0.18,97\r\n4,0.27,88.5\r\n", "X", "Y" },
    { "bare.csv", "0,101.5\n0.09,133.25\n0.18,97\n0.27,88.5\n", "1", "2" },
    { "bare3.csv", "1,0,101.5\n2,0.09,133.25\n3,0.18,97\n4,0.27,88.5\n", "2",
      "3" },
    { "meta.csv", "# source = Fiji\n\n# a comment\nX,Y\n0,101.5\n0.09,133.25\n"
      "\n0.18,97\n0.27,88.5\n", "X", "Y" },
    { "pixels.csv", "Distance_(pixels),Gray_Value\n0,101.5\n0.09,133.25\n"
      "0.18,97\n0.27,88.5\n", "Distance_(pixels)", "Gray_Value" },
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    shellbd_linescan_profile *prof = NULL;
    shellbd_error err = { 0 };
    const char *path = file(cases[k].name, cases[k].text);
    ck_assert_msg(shellbd_linescan_read(path, &prof, &err) == SHELLBD_OK,
                  "%s: %s", cases[k].name, err.message);
    ck_assert_uint_eq(prof->n, 4);
    ck_assert_str_eq(prof->x_column, cases[k].xcol);
    ck_assert_str_eq(prof->y_column, cases[k].ycol);
    ck_assert(prof->x[1] == 0.09 && prof->y[1] == 133.25);
    ck_assert(prof->x[3] == 0.27 && prof->y[3] == 88.5);
    shellbd_linescan_profile_free(prof);
  }
  shellbd_linescan_profile_free(NULL);
}
END_TEST

START_TEST(test_read_errors) {
  /* each malformed file is refused with its name and the line (and the
   * column where there is one) */
  static const struct {
    const char *name, *text, *where;
  } cases[] = {
    { "text.csv", "X,Y\n0,101.5\n0.09,abc\n0.18,97\n", "text.csv:3: Y" },
    { "nan.csv", "X,Y\n0,101.5\n0.09,133\n0.18,nan\n", "nan.csv:4: Y" },
    { "short.csv", "X,Y\n0,101.5\n0.09\n0.18,97\n", "short.csv:3:" },
    { "order.csv", "X,Y\n0,101.5\n0.18,133\n0.09,97\n", "order.csv:4: X" },
    { "equal.csv", "X,Y\n0,101.5\n0.09,133\n0.09,97\n", "equal.csv:4: X" },
    { "few.csv", "X,Y\n0,101.5\n0.09,133\n", "few.csv" },
    { "wide.csv", "1,2,3,4\n5,6,7,8\n9,10,11,12\n", "wide.csv:1:" },
    { "names.csv", "a,b,c\n1,2,3\n4,5,6\n7,8,9\n", "names.csv" },
    { "empty.csv", "", "empty.csv" },
    { "comments.csv", "# only = metadata\n", "comments.csv" },
    { "blankname.csv", "X,,Y\n1,2,3\n", "blankname.csv:1:" },
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    shellbd_linescan_profile *prof = NULL;
    shellbd_error err = { 0 };
    const char *path = file(cases[k].name, cases[k].text);
    int status = shellbd_linescan_read(path, &prof, &err);
    ck_assert_msg(status == SHELLBD_EFORMAT, "%s: status %d (%s)",
                  cases[k].name, status, err.message);
    ck_assert_ptr_null(prof);
    ck_assert_msg(strstr(err.message, cases[k].where) != NULL,
                  "%s: '%s' does not contain '%s'", cases[k].name, err.message,
                  cases[k].where);
  }
  shellbd_linescan_profile *prof = NULL;
  shellbd_error err = { 0 };
  char missing[1024];
  snprintf(missing, sizeof missing, "%s/no-such.csv", dir);
  ck_assert_int_eq(shellbd_linescan_read(missing, &prof, &err), SHELLBD_EIO);
  ck_assert_msg(strstr(err.message, "no-such.csv") != NULL, "%s", err.message);
}
END_TEST

static Suite *linescan_suite(void) {
  Suite *s = suite_create("linescan");
  TCase *core = tcase_create("counts");
  tcase_add_test(core, test_known_counts);
  tcase_add_test(core, test_smoothing_matters);
  tcase_add_test(core, test_threshold);
  tcase_add_test(core, test_paper_means);
  tcase_add_test(core, test_analyse_errors);
  suite_add_tcase(s, core);
  TCase *io = tcase_create("files");
  tcase_add_checked_fixture(io, setup, teardown);
  tcase_add_test(io, test_read_formats);
  tcase_add_test(io, test_read_errors);
  suite_add_tcase(s, io);
  return s;
}

int main(void) {
  return tu_run(linescan_suite());
}
