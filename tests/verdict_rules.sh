#!/bin/sh
# tests/verdict_rules.sh: the three verdicts of a claim of the paper
# (verify/lib.sh verify_replicate; its C twin verify_claim_verdict in
# verify/verify.c is fed the same table by tests/check_verdict.c).
#   1. a table of synthetic estimates (inside, straddling and outside the
#      margin; narrow, wide and missing CIs; one-sided margins; exact
#      values), each verdict written by hand from the rule;
#   2. noise: 200 estimates with their CI and the same CI twice as wide (the
#      same estimate, twice the SE): doubling can turn REPRODUCED into
#      INCONCLUSIVE (it must, somewhere in the sample) and never NOT
#      REPRODUCED into REPRODUCED or the reverse;
#   3. bad claims (a margin that does not hold the paper's value, an empty
#      margin, an inverted CI) are refused, not given a verdict;
#   4. verify_t_quantile against tabulated values of Student's t.
srcdir=${srcdir:-.}
. "$srcdir/verify/lib.sh"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

verdict_of() {  # paper lo hi cl ch: prints the verdict verify_replicate gives
  verify_name=verdict_rules
  verify_rows=$(mktemp "${TMPDIR:-/tmp}/verdict.XXXXXX") || exit 1
  verify_replicate t 0 claim method "$1" source "$2" "$3" reason 0 - "$4" "$5" "" \
    > /dev/null 2>&1 || { rm -f "$verify_rows"; echo BAD; return; }
  cut -f6 "$verify_rows"
  rm -f "$verify_rows"
}

# 1. the table (also in tests/check_verdict.c)
while read -r paper lo hi cl ch expected; do
  got=$(verdict_of "$paper" "$lo" "$hi" "$cl" "$ch")
  [ "$got" = "$(echo "$expected" | tr _ ' ')" ] \
    || fail "paper $paper margin [$lo, $hi] CI [$cl, $ch]: $got, expected $expected"
done <<'TABLE'
-1 -1.15 -0.85 -1.05 -0.95 REPRODUCED
-1 -1.15 -0.85 -1.2 -1.0 INCONCLUSIVE
-1 -1.15 -0.85 -0.9 -0.7 INCONCLUSIVE
-1 -1.15 -0.85 -0.6 -0.4 NOT_REPRODUCED
-1 -1.15 -0.85 -1.6 -1.3 NOT_REPRODUCED
-1 -1.15 -0.85 -2 0 INCONCLUSIVE
-0.25 -0.4 -0.1 -0.96 -0.78 NOT_REPRODUCED
-0.25 -0.4 -0.1 -5.2 4.3 INCONCLUSIVE
-1 -1.15 -0.85 -1.15 -0.85 REPRODUCED
5.9 5.85 5.95 5.917 5.917 REPRODUCED
0.8 0.75 0.85 0.845 0.845 REPRODUCED
0.8 0.75 0.85 0.851 0.851 NOT_REPRODUCED
- 1.5 inf 2.1 3.5 REPRODUCED
- 1.5 inf 1.1 1.4 NOT_REPRODUCED
- 1.5 inf 1.2 2 INCONCLUSIVE
- 1.5 inf inf inf REPRODUCED
- 1.5 inf 1 1 NOT_REPRODUCED
- -inf 0 -0.3 -0.1 REPRODUCED
- -inf 0 -0.1 0.2 INCONCLUSIVE
0.2 0.15 0.25 0.06 0.13 NOT_REPRODUCED
-1 -1.15 -0.85 - - INCONCLUSIVE
4 3.2 4.8 2.1 2.7 NOT_REPRODUCED
-1 -0.5 -0.2 -1 -1 BAD
-1 -0.85 -1.15 -1 -1 BAD
-1 -1.15 -0.85 -0.9 -1.0 BAD
TABLE

# 2. noise.  Estimates m uniform in [-1.5, -0.5] with half-widths w in (0, 0.3]
# (an LCG, so that the sample is the same on every machine), against the
# margin [-1.15, -0.85]; each decided with w and 2w.
pairs=$(awk 'BEGIN { x = 12345
  for (i = 0; i < 200; i++) {
    x = (1103515245 * x + 12345) % 2147483648; m = -1.5 + x / 2147483648
    x = (1103515245 * x + 12345) % 2147483648; w = 0.3 * (x + 1) / 2147483648
    printf "%.6f %.6f %.6f %.6f %.6f\n", m, m - w, m + w, m - 2 * w, m + 2 * w } }')
transitions=$(echo "$pairs" | while read -r m cl ch cl2 ch2; do
  echo "$(verdict_of -1 -1.15 -0.85 "$cl" "$ch" | tr ' ' _)->$(verdict_of -1 -1.15 -0.85 "$cl2" "$ch2" | tr ' ' _)"
done | sort | uniq -c)
echo "verdicts with the CI, then with it twice as wide (200 estimates):"
echo "$transitions"
echo "$transitions" | grep -q ' NOT_REPRODUCED->REPRODUCED$' && fail "doubling the noise turned NOT REPRODUCED into REPRODUCED"
echo "$transitions" | grep -q ' REPRODUCED->NOT_REPRODUCED$' && fail "doubling the noise turned REPRODUCED into NOT REPRODUCED"
echo "$transitions" | grep -q ' INCONCLUSIVE->REPRODUCED$' && fail "doubling the noise turned INCONCLUSIVE into REPRODUCED"
echo "$transitions" | grep -q ' REPRODUCED->INCONCLUSIVE$' || fail "no REPRODUCED became INCONCLUSIVE with twice the noise: the sample does not exercise the rule"
echo "$transitions" | grep -q ' NOT_REPRODUCED->INCONCLUSIVE$' || fail "no NOT REPRODUCED became INCONCLUSIVE with twice the noise"

# 3. a correctness check cannot carry a claim of the paper
verify_name=verdict_rules
verify_rows=$(mktemp "${TMPDIR:-/tmp}/verdict.XXXXXX") || exit 1
verify_failed=0
verify_report t 0 replication within claim method 0 source 1 derivation 0 - "" > /dev/null 2>&1 \
  && fail "verify_report accepted a replication row"
[ "$verify_failed" -eq 1 ] || fail "verify_report's refused replication row was not counted as a failure"
rm -f "$verify_rows"

# 4. Student's t (two-sided 95 % and 99 % points; tables of Abramowitz & Stegun 26.10)
while read -r nu level q; do
  got=$(verify_t_quantile "$nu" "$level")
  awk -v a="$got" -v b="$q" 'BEGIN { exit !(a - b < 5e-4 && b - a < 5e-4) }' \
    || fail "t quantile nu = $nu level $level: $got, table $q"
done <<'TABLE'
1 0.95 12.706
2 0.95 4.303
3 0.95 3.182
10 0.95 2.228
30 0.95 2.042
5 0.99 4.032
20 0.99 2.845
1000 0.95 1.962
TABLE

if [ "$fails" -eq 0 ]; then echo "verdict rules: all cases as the rule says"; exit 0; fi
exit 1
