#!/bin/sh
# tests/report_findings.sh: verify/report.sh and the notes of findings.txt.
#   1. a note is printed beside the row of its id and tier, not beside the
#      same id in the other tier;
#   2. a note whose quoted number matches its row to the digits written is
#      accepted, one whose quoted number does not is refused (exit 1, the
#      line named), so that a rerun cannot leave a stale sentence;
#   3. the headline counts claims per tier and reading, INCONCLUSIVE too;
#   4. the table claim by claim (verify/headline.txt) shows each reading's
#      row, the full tier's where both tiers have one, and "not measured"
#      where none has.
srcdir=${srcdir:-.}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/report_findings.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
mkdir -p "$tmp/results/fast" "$tmp/results/full" "$tmp/archive"
tab=$(printf '\t')
row() {  # id tier verdict measured ci_low ci_high
  echo "$1${tab}g${tab}7${tab}replication${tab}$2${tab}$3${tab}claim $1${tab}-1${tab}$4${tab}-${tab}[-1.15, -0.85]${tab}${tab}Eq. 6${tab}+-0.15${tab}method${tab}$5${tab}$6"
}
{ row k1-exponent-paper fast INCONCLUSIVE -1.254 -2.5 0.2
  row k2-exponent-authors-code fast "NOT REPRODUCED" -0.868 -0.95 -0.78; } > "$tmp/results/fast/g.tsv"
row k1-exponent-paper full REPRODUCED -0.9712 -1.05 -0.9 > "$tmp/results/full/h.tsv"
printf '# a comment\nEq. 6\t-1\tt0-k1-exponent\tk2-exponent\tk1-exponent\n' > "$tmp/headline"
report() {  # findings -> status; the report in $tmp/out
  SHELLBD_VERIFY_HEADLINE="$tmp/headline" \
  SHELLBD_VERIFY_FINDINGS=$1 SHELLBD_VERIFY_ARCHIVE="$tmp/archive" srcdir=$srcdir \
    sh "$srcdir/verify/report.sh" "$tmp/results" "g h" > "$tmp/out" 2> "$tmp/err"
}
printf 'k1-exponent-paper\tfast\tmeasured=-1.25 ci_high=0.2\tFAST NOTE\nk1-exponent-paper\tfull\tmeasured=-0.971\tFULL NOTE\n' > "$tmp/good"
if report "$tmp/good"; then
  grep -q 'k1-exponent-paper\*\* (fast tier, inconclusive): FAST NOTE' "$tmp/out" || fail "the fast note is not beside the fast row"
  grep -q 'FULL NOTE' "$tmp/out" || fail "the full note of a REPRODUCED row is not printed"
  [ "$(grep -c 'FAST NOTE' "$tmp/out")" -eq 1 ] || fail "the fast note is printed beside another row"
  grep -q '| fast | paper | 0 | 0 | 1 |' "$tmp/out" || fail "headline: fast/paper should count 1 INCONCLUSIVE"
  grep -q '| fast | authors-code | 0 | 1 | 0 |' "$tmp/out" || fail "headline: fast/authors-code should count 1 NOT REPRODUCED"
  grep -q '| full | paper | 1 | 0 | 0 |' "$tmp/out" || fail "headline: full/paper should count 1 REPRODUCED"
  grep -q '^| Eq. 6 | -1 | not measured | -0.868, CI \[-0.95, -0.78\]: \*\*NOT REPRODUCED\*\* (fast) | -0.9712, CI \[-1.05, -0.9\]: \*\*REPRODUCED\*\* (full) |$' "$tmp/out" \
    || fail "the table claim by claim: $(grep '^| Eq. 6' "$tmp/out")"
else
  fail "matching quotes refused: $(cat "$tmp/err")"
fi
printf 'k1-exponent-paper\tfast\tmeasured=-1.25\tFAST NOTE\nk1-exponent-paper\tfull\tmeasured=-0.95\tFULL NOTE\n' > "$tmp/stale"
if report "$tmp/stale"; then
  fail "a note quoting -0.95 for a row of -0.9712 was accepted"
else
  grep -q 'stale:2: k1-exponent-paper (full tier): the note quotes measured = -0.95, the row has -0.9712' "$tmp/err" \
    || fail "the refusal does not name the line and the numbers: $(cat "$tmp/err")"
fi
printf 'k1-exponent-paper\tfast\tmeasured=-1.2\tFAST NOTE\n' > "$tmp/rounded"
report "$tmp/rounded" && fail "-1.2 accepted for -1.254, which rounds to -1.3" || :
[ "$fails" -eq 0 ] && echo "report findings: all cases as expected" && exit 0
cat "$tmp/err"
exit 1
