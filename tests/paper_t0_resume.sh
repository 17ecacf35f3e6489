#!/bin/sh
# tests/paper_t0_resume.sh: verify/paper_t0 keeps one result per task in its
# work directory and goes on from there (a full tier of tens of
# CPU hours runs across sessions).  The claims and the per-shell table are
# the same bits however the tasks were run: two processes into a work
# directory, one process in a temporary one, resumed after a result was
# lost, and two runs at once on one work directory (each task computed
# once; a claim left by a process that has gone is taken over); a result
# that is not the task's and a plan that is another study's are refused
# with a message naming the file.  Only the CPU-time columns of
# the per-shell table may differ.  Last line: "N passed, M failed".
set -u
PAPER_T0=${PAPER_T0:-${abs_top_builddir:-.}/verify/paper_t0}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/shellbd-paper-t0.XXXXXX") || exit 1
trap '[ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
passed=0 failed=0
ok() { echo "PASS: $1"; passed=$((passed + 1)); }
bad() { echo "FAIL: $1"; failed=$((failed + 1)); }

# Two radii of N = 80 and 97, 2 shells: a few CPU seconds a run.
run() {  # OUT [WORK] [JOBS]
  mkdir -p "$tmp/$1" || exit 1
  env SHELLBD_VERIFY_TIER=fast SHELLBD_VERIFY_DIR="$tmp/$1" \
      SHELLBD_VERIFY_RADII=2,2.2 SHELLBD_VERIFY_SHELLS=2 \
      SHELLBD_VERIFY_PAPER_T0_PARTS=curve,k1 \
      SHELLBD_VERIFY_WORK="${2:-}" SHELLBD_VERIFY_JOBS="${3:-1}" \
      TMPDIR="$tmp/scratch" "$PAPER_T0" > "$tmp/$1.log" 2>&1
}
# The per-shell table without its CPU-time columns (6-8).
table() { cut -d, -f1-5,9- "$tmp/$1/paper_t0-shells.csv"; }
same() {  # A B
  cmp -s "$tmp/$1/paper_t0.tsv" "$tmp/$2/paper_t0.tsv" \
    && table "$1" > "$tmp/a.csv" && table "$2" > "$tmp/b.csv" \
    && cmp -s "$tmp/a.csv" "$tmp/b.csv"
}
mkdir -p "$tmp/scratch" "$tmp/work" || exit 1

run two "$tmp/work" 2
if [ $? -eq 0 ] && [ "$(ls "$tmp/work/paper_t0/paper-N80" | grep -c '^result-')" -eq 4 ]; then
  ok "two processes: one result file per task (curve and k1 of 2 shells)"
else
  bad "two processes: $(tail -n 3 "$tmp/two.log")"
fi
run one "" 1
if [ $? -eq 0 ] && same two one && [ -z "$(ls -A "$tmp/scratch")" ]; then
  ok "one process in a temporary work directory: the same bits, the directory removed"
else
  bad "one process in a temporary work directory differs: $(tail -n 3 "$tmp/one.log")"
fi
rm -f "$tmp/work/paper_t0/paper-N97/result-curve-s1.csv"
run resumed "$tmp/work" 1
if [ $? -eq 0 ] && grep -q '^INFO paper: 1 tasks to run' "$tmp/resumed.log" && same two resumed; then
  ok "resumed after losing one result: that task alone is run again, the same bits"
else
  bad "resumed: $(grep 'tasks to run' "$tmp/resumed.log") $(tail -n 3 "$tmp/resumed.log")"
fi
# two runs at once on a fresh work directory, and a stale claim: a file
# naming a process that has exited
mkdir -p "$tmp/work2/paper_t0/paper-N97" || exit 1
sh -c 'echo $$' > "$tmp/work2/paper_t0/paper-N97/claim-k1-s0"
run a "$tmp/work2" 1 & pa=$!
run b "$tmp/work2" 1 & pb=$!
wait $pa; sa=$?
wait $pb; sb=$?
done_lines=$(cat "$tmp/a.log" "$tmp/b.log" | grep -c ': \(curve\|k1\) done,')
if [ $sa -eq 0 ] && [ $sb -eq 0 ] && same two a && same two b && [ "$done_lines" -eq 8 ] \
   && [ -z "$(ls "$tmp/work2/paper_t0/paper-N97" | grep '^claim-')" ]; then
  ok "two runs at once: the same bits, each of the 8 tasks computed once, the stale claim taken over"
else
  bad "two runs at once: status $sa $sb, $done_lines tasks computed (8 expected): $(tail -n 2 "$tmp/a.log" "$tmp/b.log")"
fi
f="$tmp/work/paper_t0/paper-N80/result-curve-s0.csv"
sed 's/^L_ind,18,/L_ind,17,/' "$f" > "$tmp/bad.csv" && cp "$tmp/bad.csv" "$f" || exit 1
run corrupt "$tmp/work" 1
if [ $? -ne 0 ] && grep -q "paper-t0-result.*result-curve-s0.csv:7: L_ind: not a result of this task" "$tmp/corrupt/paper_t0.tsv"; then
  ok "a result whose L_ind has 17 values is refused, naming file, line and field"
else
  bad "a damaged result: $(tail -n 3 "$tmp/corrupt.log")"
fi
rm -f "$f"
sed 's/^tensions = 0,/tensions = 0.5,/' "$tmp/work/paper_t0/paper-N97/plan.txt" > "$tmp/plan.txt" \
  && cp "$tmp/plan.txt" "$tmp/work/paper_t0/paper-N97/plan.txt" || exit 1
run other "$tmp/work" 1
if [ $? -ne 0 ] && grep -q 'paper-t0-work.*paper-N97: plan.txt is another study' "$tmp/other/paper_t0.tsv"; then
  ok "a work directory whose plan names other tensions is refused"
else
  bad "another study's plan: $(tail -n 3 "$tmp/other.log")"
fi

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
