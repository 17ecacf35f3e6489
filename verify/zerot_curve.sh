#!/bin/sh
# verify/zerot_curve.sh: the zero-temperature tension-strain curve of issue
# 3's "done when": `shellbd solve` on the N = 250 shell built to the
# paper's rules (R = sqrt(250 / 20), seed 1), 0 <= F <= 60 in steps of 2 and
# back down, must
#   - exit 0 and write 61 rows (31 up, 30 down) after a '# key = value'
#     header with the program, the command and the network's keys;
#   - have every residual (max bead force) <= 1e-8 f0;
#   - name kinsol or cvode as the method of every row;
#   - show the hysteresis of the snap-throughs: some tension whose up and
#     down extensions differ by more than 1e-3 a;
#   - report k1 (--stiffness) > 0.
# Prints the solver's summary (its CPU time among it).  Run by `make check`
# with SHELLBD set; standalone: sh verify/zerot_curve.sh from the build tree.
# Last line "N passed, M failed".

SHELLBD=${SHELLBD:-./shellbd}
passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }

work=$(mktemp -d "${TMPDIR:-/tmp}/zerot_curve.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT
trap 'exit 1' HUP INT TERM

if "$SHELLBD" build --beads 250 --radius 3.5355339059327378 --seed 1 \
     -o "$work/shell.net" > "$work/build.out" 2>&1; then
  pass
else
  fail "build"; cat "$work/build.out"
  echo "$passed passed, $failed failed"; exit 1
fi

if "$SHELLBD" solve "$work/shell.net" --force 0:2:60 --down --stiffness \
     -o "$work/curve.csv" > "$work/solve.out" 2> "$work/solve.err"; then
  pass
else
  fail "solve exited with status $?"; cat "$work/solve.err"
  echo "$passed passed, $failed failed"; exit 1
fi
cat "$work/solve.out"

for key in '# program = ' '# command = ' '# network.build.beads = ' '# gauge = '; do
  if grep -q "^$key" "$work/curve.csv"; then pass; else fail "header: no '$key'"; fi
done

rows=$(grep -v '^#' "$work/curve.csv" | awk -F, 'NR > 1' | wc -l)
if [ "$rows" -eq 61 ]; then pass; else fail "rows: $rows, expected 61"; fi

# columns: 1 force, 2 extension, 16 residual, 17 method, 18 direction
bad=$(grep -v '^#' "$work/curve.csv" | awk -F, 'NR > 1 && !($16 <= 1e-8) { n++ } END { print n + 0 }')
if [ "$bad" -eq 0 ]; then pass; else fail "$bad rows with residual > 1e-8"; fi
bad=$(grep -v '^#' "$work/curve.csv" | awk -F, 'NR > 1 && $17 != "kinsol" && $17 != "cvode" { n++ } END { print n + 0 }')
if [ "$bad" -eq 0 ]; then pass; else fail "$bad rows with an unknown method"; fi

gap=$(grep -v '^#' "$work/curve.csv" | awk -F, 'NR > 1 {
        if ($18 == "up") up[$1] = $2; else down[$1] = $2 }
      END { g = 0; for (f in down) if (f in up) { d = down[f] - up[f];
            if (d < 0) d = -d; if (d > g) g = d } print g }')
if awk "BEGIN { exit !($gap > 1e-3) }"; then pass
else fail "no hysteresis: largest up/down extension gap $gap"; fi
echo "largest up/down extension gap: $gap a"

if grep -q '^k1: ' "$work/solve.out" \
   && awk '/^k1: / { exit !($2 > 0) }' "$work/solve.out"; then pass
else fail "k1 missing or not positive"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
