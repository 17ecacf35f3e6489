#!/bin/sh
# tests/claims_analysis.sh: the analysis behind the claims of the paper
# (verify/bootstrap.awk, verify/jumps.awk) on synthetic tables whose
# answers are known by construction, so that a verdict's estimate and CI
# are tested apart from the simulations that feed them.
#   1. a power law: k2 = 30 R^-0.25 at four radii, each replicate scaled by
#      a factor (1 + 0.02 u), u in [-1, 1] from an LCG: the estimate is
#      -0.25 to round-off and the CI lies within -0.25 +- 0.03 (|ln(1.02/
#      0.98)| / ln 8 < 0.02 bounds any replicate's slope error); failures
#      widen the CI: 2 failed replicates of 200 leave it finite, 10 (5 %,
#      more than the 2.5 % tail) make it unbounded;
#   2. l2/l1 = 4 k2^2/(k1 + k2)^2: k1 = 1, k2 = 3 give 2.25 exactly;
#   3. f_n(0) = 0.3 / n at every shell (times 1 + 0.05 u): the exponent -1
#      within 0.05, no CI with 3 shells (fewer than 5);
#   4. a jump: strain e(F) = 0.002 F per shell (slopes 0.002 +- 10 %), plus
#      0.2 from F = 50 on, L_perp = 6 - 0.01 F - 0.5 from F = 50 on, 8
#      shells: the jump is located at F = 40..50 by both tests, its
#      detrended size is 0.2 (the trend is straight), the raw step 0.2 +
#      10 x slope, the L_perp contrast -0.5.
srcdir=${srcdir:-.}
. "$srcdir/verify/lib.sh"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/claims_analysis.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { exit !(a - b <= t && b - a <= t) }'; }

# 1, 2. fits and replicates
fits() {  # k1 k2 -> fits.csv on stdout, radii 2 4 8 16, sigma = 20
  echo "beads,radius,kbond,kT,preset,direction,sigma,shells,k1,k2,l1,l2"
  for R in 2 4 8 16; do
    awk -v R=$R -v k1="$1" -v k2="$2" 'BEGIN { K2 = k2 == "law" ? 30 * R ^ -0.25 : k2
      printf "%g,%g,100,0.001,paper,up,20,11,%g,%.17g,%g,%g\n", 20 * R * R, R, k1, K2, R, 4 * R }'
  done
}
reps() {  # k1 k2 failures -> replicates.csv on stdout (200 per radius)
  echo "beads,radius,kbond,kT,preset,direction,replicate,k1,k2,F1,F2,l1,l2"
  awk -v k1="$1" -v k2="$2" -v nfail="$3" 'BEGIN { x = 7
    for (i = 0; i < 4; i++) { R = 2 ^ (i + 1)
      for (r = 0; r < 200; r++) {
        x = (1103515245 * x + 12345) % 2147483648; u = 2 * x / 2147483648 - 1
        K2 = (k2 == "law" ? 30 * R ^ -0.25 : k2) * (1 + 0.02 * u)
        if (i == 0 && r < nfail) printf "%g,%g,100,0.001,paper,up,%d,,,,,,\n", 20 * R * R, R, r
        else printf "%g,%g,100,0.001,paper,up,%d,%g,%.17g,1,1,%g,%g\n", 20 * R * R, R, r, k1, K2, R, 4 * R } } }'
}
fits 1 law > "$tmp/fits.csv"
reps 1 law 2 > "$tmp/reps.csv"
set -- $(awk -v quantity=k2_scaled -f "$srcdir/verify/bootstrap.awk" "$tmp/fits.csv" "$tmp/reps.csv")
near "$1" -0.25 1e-9 || fail "k2 exponent $1, expected -0.25"
[ "$4" = 2 ] && [ "$5" = 200 ] || fail "failures $4 of $5, expected 2 of 200"
if [ "$2" = - ] || [ "$3" = - ]; then fail "CI [$2, $3] with 1 % failures: expected finite"
else near "$2" -0.25 0.03 && near "$3" -0.25 0.03 || fail "CI [$2, $3] not within -0.25 +- 0.03"; fi
reps 1 law 10 > "$tmp/reps10.csv"
set -- $(awk -v quantity=k2_scaled -f "$srcdir/verify/bootstrap.awk" "$tmp/fits.csv" "$tmp/reps10.csv")
[ "$2" = - ] && [ "$3" = - ] || fail "CI [$2, $3] with 5 % failed replicates: expected unbounded"
fits 1 3 > "$tmp/fits2.csv"
reps 1 3 0 > "$tmp/reps2.csv"
set -- $(awk -v quantity=l2_over_l1 -f "$srcdir/verify/bootstrap.awk" "$tmp/fits2.csv" "$tmp/reps2.csv")
near "$1" 2.25 1e-9 || fail "l2/l1 = $1, expected 4 * 9 / 16 = 2.25"

# 3, 4. a per-shell table: 8 shells (or 3), tensions 0 10 ... 100
shells_table() {  # shells -> shells.csv on stdout
  awk -v m="$1" 'BEGIN { x = 11
    print "beads,radius,kbond,kT,preset,force,direction,shell,extension,transverse,f0,f1,f2,f3,f4,f5,f6,f7,f8"
    for (s = 0; s < m; s++) {
      x = (1103515245 * x + 12345) % 2147483648; slope = 0.002 * (1 + 0.1 * (2 * x / 2147483648 - 1))
      for (F = 0; F <= 100; F += 10) {
        e = slope * F + (F >= 50 ? 0.2 : 0); L = 10 * (1 + e)
        T = 6 - 0.01 * F - (F >= 50 ? 0.5 : 0)
        printf "320,4,100,0.001,paper,%g,up,%d,%.17g,%.17g,0.64", F, s, L, T
        for (n = 1; n <= 8; n++) {
          x = (1103515245 * x + 12345) % 2147483648
          printf ",%.17g", 0.3 / n * (1 + 0.05 * (2 * x / 2147483648 - 1))
        }
        printf "\n" } } }'
}
shells_table 8 > "$tmp/shells8.csv"
shells_table 3 > "$tmp/shells3.csv"
set -- $(awk -v mode=modes -v replicates=500 -v seed=3 -f "$srcdir/verify/bootstrap.awk" "$tmp/shells8.csv")
near "$1" -1 0.05 || fail "f_n(0) exponent $1, expected -1 within 0.05"
[ "$2" != - ] && near "$2" -1 0.1 && near "$3" -1 0.1 || fail "f_n(0) CI [$2, $3] with 8 shells: expected within -1 +- 0.1"
set -- $(awk -v mode=modes -v replicates=500 -v seed=3 -f "$srcdir/verify/bootstrap.awk" "$tmp/shells3.csv")
[ "$2" = - ] || fail "f_n(0) CI [$2, $3] with 3 shells: expected none"
line=$(verify_jumps "$tmp/shells8.csv")
J() { verify_field "$line" "$1"; }
[ "$(J all_F_low)" = 40 ] && [ "$(J all_F_high)" = 50 ] || fail "jump located at $(J all_F_low)..$(J all_F_high), expected 40..50"
[ "$(J split_F_low)" = 40 ] || fail "split jump located at $(J split_F_low), expected 40"
near "$(J all_jump)" 0.2 1e-9 || fail "detrended jump $(J all_jump), expected 0.2"
near "$(J split_jump)" 0.2 1e-9 || fail "split detrended jump $(J split_jump), expected 0.2"
near "$(J all_raw)" 0.22 0.002 || fail "raw step $(J all_raw), expected 0.2 + 10 x 0.002 (+-10 %)"
near "$(J split_Lperp)" -0.5 1e-9 || fail "L_perp contrast $(J split_Lperp), expected -0.5"
[ "$(J intervals)" = 8 ] && [ "$(J B)" = 4 ] || fail "intervals $(J intervals), B $(J B): expected 8 and 4"
# the Bonferroni interval is wider than the split's 95 % one at equal SE
awk -v a="$(J all_raw_lo)" -v b="$(J all_raw_hi)" -v s="$(J all_raw_se)" -v q="$(verify_t_quantile 7 0.99375)" \
  'BEGIN { exit !((b - a) / 2 - q * s < 1e-6 && q * s - (b - a) / 2 < 1e-6) }' \
  || fail "the Bonferroni half-width is not t(7 dof, 1 - 0.05/8) SE"
[ "$fails" -eq 0 ] && { echo "claims analysis: all synthetic answers recovered"; exit 0; }
exit 1
