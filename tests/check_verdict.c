/* tests/check_verdict.c: the verdict rule of a claim of the paper in C
 * (verify/verify.c verify_claim_verdict), on the table that
 * tests/verdict_rules.sh feeds the shell twin (verify/lib.sh), so that the
 * two cannot drift apart, and the effect of more noise on it. */
#include <math.h>

#include "testutil.h"
#include "../verify/verify.h"

typedef struct {
  double paper, low, high, ci_low, ci_high;
  verify_verdict expected;
} verdict_case;

#define R VERIFY_REPRODUCED
#define N VERIFY_NOT_REPRODUCED
#define I VERIFY_INCONCLUSIVE
#define B VERIFY_BAD_CLAIM

/* The rows of tests/verdict_rules.sh's table, in its order. */
static const verdict_case cases[] = {
  { -1, -1.15, -0.85, -1.05, -0.95, R },
  { -1, -1.15, -0.85, -1.2, -1.0, I },
  { -1, -1.15, -0.85, -0.9, -0.7, I },
  { -1, -1.15, -0.85, -0.6, -0.4, N },
  { -1, -1.15, -0.85, -1.6, -1.3, N },
  { -1, -1.15, -0.85, -2, 0, I },
  { -0.25, -0.4, -0.1, -0.96, -0.78, N },
  { -0.25, -0.4, -0.1, -5.2, 4.3, I },
  { -1, -1.15, -0.85, -1.15, -0.85, R },
  { 5.9, 5.85, 5.95, 5.917, 5.917, R },
  { 0.8, 0.75, 0.85, 0.845, 0.845, R },
  { 0.8, 0.75, 0.85, 0.851, 0.851, N },
  { NAN, 1.5, INFINITY, 2.1, 3.5, R },
  { NAN, 1.5, INFINITY, 1.1, 1.4, N },
  { NAN, 1.5, INFINITY, 1.2, 2, I },
  { NAN, 1.5, INFINITY, INFINITY, INFINITY, R },
  { NAN, 1.5, INFINITY, 1, 1, N },
  { NAN, -INFINITY, 0, -0.3, -0.1, R },
  { NAN, -INFINITY, 0, -0.1, 0.2, I },
  { 0.2, 0.15, 0.25, 0.06, 0.13, N },
  { -1, -1.15, -0.85, NAN, NAN, I },
  { 4, 3.2, 4.8, 2.1, 2.7, N },
  { -1, -0.5, -0.2, -1, -1, B },
  { -1, -0.85, -1.15, -1, -1, B },
  { -1, -1.15, -0.85, -0.9, -1.0, B },
};

static verify_claim claim(const verdict_case *c)
{
  return (verify_claim) {
    .paper = c->paper, .region_low = c->low, .region_high = c->high,
    .ci_low = c->ci_low, .ci_high = c->ci_high
  };
}

START_TEST(test_table)
{
  const verdict_case *c = &cases[_i];
  const verify_claim v = claim(c);
  ck_assert_msg(verify_claim_verdict(&v) == c->expected,
                "row %d: margin [%g, %g], CI [%g, %g]: verdict %d, expected %d",
                _i + 1, c->low, c->high, c->ci_low, c->ci_high,
                (int) verify_claim_verdict(&v), (int) c->expected);
}
END_TEST

/* For every estimate m and half-width w on a grid, against the margin
 * [-1.15, -0.85]: the verdict with 2w is the verdict with w or
 * INCONCLUSIVE, and both transitions to INCONCLUSIVE occur. */
START_TEST(test_more_noise)
{
  int reproduced_lost = 0, refuted_lost = 0;
  for (int i = 0; i <= 200; i++)
    for (int j = 1; j <= 30; j++) {
      const double m = -1.5 + i * 0.005, w = 0.01 * j;
      verify_claim a = { .paper = -1, .region_low = -1.15,
                         .region_high = -0.85, .ci_low = m - w,
                         .ci_high = m + w };
      verify_claim b = a;
      b.ci_low = m - 2 * w;
      b.ci_high = m + 2 * w;
      const verify_verdict va = verify_claim_verdict(&a),
                           vb = verify_claim_verdict(&b);
      ck_assert_msg(vb == va || vb == VERIFY_INCONCLUSIVE,
                    "m = %g, w = %g: %d with w, %d with 2w", m, w, (int) va,
                    (int) vb);
      reproduced_lost += va == VERIFY_REPRODUCED && vb == VERIFY_INCONCLUSIVE;
      refuted_lost += va == VERIFY_NOT_REPRODUCED && vb == VERIFY_INCONCLUSIVE;
    }
  ck_assert_int_gt(reproduced_lost, 0);
  ck_assert_int_gt(refuted_lost, 0);
}
END_TEST

static Suite *verdict_suite(void)
{
  Suite *s = suite_create("verdict");
  TCase *rule = tcase_create("rule");
  tcase_add_loop_test(rule, test_table, 0,
                      (int) (sizeof cases / sizeof cases[0]));
  tcase_add_test(rule, test_more_noise);
  suite_add_tcase(s, rule);
  return s;
}

int main(void) { return tu_run(verdict_suite()); }
