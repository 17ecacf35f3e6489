#!/bin/sh
# tests/validate_check.sh: `shellbd validate` (docs/validating.md)
# without another implementation: shellbd's own results as the candidate
# (the stored level 1-2 references, and at level 4 a sweep with another
# master seed, an independent ensemble), perturbed candidates that must
# disagree with the quantity named, and unreadable inputs (exit 2, one line
# naming file, line and field).  The numpy candidate is
# tests/validate_numpy.sh.  Last line: "N passed, M failed".
test_name=validate_check
. "${srcdir:-.}/tests/lib.sh"
SHELLBD=${SHELLBD:-./shellbd}
case $SHELLBD in
*/*) SHELLBD=$(cd "$(dirname "$SHELLBD")" && pwd)/$(basename "$SHELLBD") ;;
esac
srcdir=${srcdir:-.}
ref="$srcdir/verify/reference"
manifest="$ref/manifest.ini"
v() { "$SHELLBD" validate --manifest "$manifest" "$@"; }

check() { # name expected-status needle... (each a grep -e pattern on stdout)
  name=$1
  expected=$2
  shift 2
  if [ "$status" -ne "$expected" ]; then
    fail "$name: exit status $status, expected $expected"
    sed -n '1,40p' "$work/out"
    return
  fi
  for needle in "$@"; do
    if ! grep -q -e "$needle" "$work/out"; then
      fail "$name: no '$needle' in the output"
      cat "$work/out"
      return
    fi
  done
  pass
}

# Nothing in the directory: every check not run, and that is no pass.
new_case_dir
v "$dir" > "$work/out" 2>&1
status=$?
check "empty directory" 1 "nothing validated" "level 1: not run" \
  "level 3: not run" "level 4: not run"
[ "$(grep -c ' not run$' "$work/out")" -eq "$(grep -c '^\[' "$manifest")" ] \
  && pass || fail "empty directory: not every check is 'not run'"

# shellbd's own results: the stored level 1-2 files, and at level 4 the
# paper preset's sweep with master seed 2 (3 shells, ~4 s).
cand="$work/shellbd"
mkdir "$cand"
for n in shell-N80 shell-N250 nucleus-N388; do
  cp "$ref/forces/forces-$n-energy.csv" "$cand/energy-$n.csv"
  cp "$ref/forces/forces-$n.csv" "$cand/forces-$n.csv"
  cp "$ref/forces/forces-$n.csv" "$cand/hv-$n.csv"
done
for n in shell-N80 shell-N250; do
  cp "$ref/tzero/tzero-$n.csv" "$cand/"
done
cp "$ref/trajectory/"*.csv "$cand/"
command=$(sed -n 's/^# command = shellbd //p' "$ref/bd/sweep-paper.csv")
(cd "$work" && eval "\"$SHELLBD\" $command --seed 2" > /dev/null 2>&1) \
  && mv "$work/sweep-paper.csv" "$cand/sweep-paper.csv" \
  || fail "shellbd sweep --seed 2 failed"
v "$cand" --report "$work/report.md" > "$work/out" 2>&1
status=$?
check "shellbd as candidate" 0 "level 1: agree (9 of 9" "level 2: agree (2 of 2" \
  "level 3: agree (3 of 3" "^4  *sweep-paper .* agree$" "sweep-authors-code .*not run$" \
  "validate: agree"
cat "$work/out"
if grep -q '^| level | check | quantity | worst cell | tolerance | verdict |$' \
     "$work/report.md" \
   && grep -q '^| 1 | energy-shell-N80 | energy | .* | agree |$' "$work/report.md"
then pass; else fail "--report: no Markdown table"; cat "$work/report.md"; fi

# A perturbation just beyond the tolerance: U of state 1 of N = 80 by 1e-9
# relative (the tolerance there is 1e-10 + 1e-12 |U| ~ 4e-10).
bad="$work/bad"
mkdir "$bad"
awk -F, -v OFS=, '!/^#/ && $1 == "1" { $5 = $5 * (1 + 1e-9) } { print }' \
  "$ref/forces/forces-shell-N80-energy.csv" > "$bad/energy-shell-N80.csv"
v "$bad" > "$work/out" 2>&1
status=$?
check "energy off by 1e-9" 1 "^1  *energy-shell-N80 .*DISAGREE$" \
  "level 1 energy-shell-N80: energy disagrees in 1 of 3 cells" \
  "level 1: DISAGREE" "validate: DISAGREE"

# A column or a row missing.
cut -d, -f1-4 "$ref/forces/forces-shell-N80.csv" > "$bad/forces-shell-N80.csv"
grep -v '^2,' "$ref/forces/forces-shell-N80.csv" > "$bad/hv-shell-N80.csv"
v "$bad" > "$work/out" 2>&1
status=$?
check "missing column and rows" 1 \
  "level 1 forces-shell-N80: fz: the candidate has no such column" \
  "level 1 hv-shell-N80: 80 of 240 reference rows missing"

# The noise's 64-bit words are compared as text (manifest: text = ...):
# one word off by 1 in its last digit, which a double (53 bits) would
# round to the same number.
awk -F, -v OFS=, '!/^#/ && $1 == "1" && $2 == "7" {
    $3 = substr($3, 1, length($3) - 1) ((substr($3, length($3)) + 1) % 10) }
  { print }' "$ref/trajectory/noise-shell-N250.csv" > "$bad/noise-shell-N250.csv"
v "$bad" > "$work/out" 2>&1
status=$?
check "a Philox word off by 1" 1 \
  "level 3 noise-N250: w0 disagrees in 1 of 500 cells (as text); first at step=1 bead=7" \
  "level 3: DISAGREE (1 of 3 checks run, 1 disagree)"

# Welch's z (compare --count, level 4): means 0 and 3, SEs 1, 3 samples
# each: t = 3 / sqrt 2 = 2.121 with nu = (1 + 1)^2 / (1/2 + 1/2) = 4; the
# Student tail Q_4(2.121) = 0.05060 (numerical integration) is the normal
# tail of z = 1.639.  (The normal z would be 2.12.)
printf 'point,x,x_se,n\n0,0,1,3\n' > "$work/wa.csv"
printf 'point,x,x_se,n\n0,3,1,3\n' > "$work/wb.csv"
"$SHELLBD" compare "$work/wa.csv" "$work/wb.csv" --key point --count n \
  > "$work/out" 2>&1
status=$?
check "Welch z" 0 "^x  *z  *1  *0 1.64 "

# Unreadable input: exit 2, one line naming the file, its line, the field.
new_case_dir
mkdir "$work/badcell"
printf 'state,energy\n0,291.95\n1,nan\n2,1\n' > "$work/badcell/energy-shell-N80.csv"
expect_failure 2 "bad cell" "energy-shell-N80.csv:3: energy" v "$work/badcell"
printf '[x]\nlevel = 1\nquantity = q\ncolour = red\n' > "$work/m.ini"
new_case_dir
expect_failure 2 "unknown manifest field" "m.ini:4: colour: unknown field" \
  "$SHELLBD" validate --manifest "$work/m.ini" "$dir"
printf '[x]\nlevel = 1\nquantity = q\nreference = r.csv\ncandidate = c.csv\nkey = k\ncolumns = a\nrtol = 0\natol = 0\n' \
  > "$work/m.ini"
expect_failure 2 "tolerance without its derivation" "m.ini:1: \[x\]: why: missing" \
  "$SHELLBD" validate --manifest "$work/m.ini" "$dir"
printf '[x]\nlevel = 5\n' > "$work/m.ini"
expect_failure 2 "bad level" "m.ini:2: level: expected 1 to 4" \
  "$SHELLBD" validate --manifest "$work/m.ini" "$dir"
expect_failure 2 "no manifest" "nowhere.ini" \
  "$SHELLBD" validate --manifest "$work/nowhere.ini" "$dir"
expect_failure 2 "no directory" "expected the candidate's directory" \
  "$SHELLBD" validate --manifest "$manifest"
expect_failure 2 "a directory that is not there" "nowhere: No such file" \
  v "$work/nowhere"

# --init: the inputs, and the states are those of the reference (built@0
# is the network's own positions).
init="$work/init"
if v --init "$init" > /dev/null 2>&1; then
  pass
else
  fail "--init failed"
fi
for f in README.md inputs/shell-N80.net inputs/shell-N80-states.csv \
  inputs/shell-N250-start.net inputs/tzero-shell-N250-points.csv \
  inputs/nucleus-N388-states.csv inputs/sweep-paper-points.csv; do
  [ -s "$init/$f" ] && pass || fail "--init did not write $f"
done
x0=$(sed -n '/^\[positions\]/{n;p;}' "$ref/networks/shell-N80.net" | cut -d' ' -f1)
x1=$(grep '^0,0,0,' "$init/inputs/shell-N80-states.csv" | cut -d, -f4)
[ -n "$x0" ] && [ "$x0" = "$x1" ] && pass \
  || fail "--init: built@0 bead 0 at x = '$x1', the network's x = '$x0'"
grep -q '^- \*\*`forces-shell-N80.csv`\*\* (forces): columns `state,bead,fx,fy,fz`' \
  "$init/README.md" && pass || fail "README.md: no forces-shell-N80.csv entry"

# A level-3 check: --init writes its network and parameters (the steps,
# the file to write, the network) and validate compares positions.  A
# stand-in ladder with a made-up trajectory (the N = 80 network's positions
# at steps 0 and 1), and a pending check, reported not run with its reason.
ladder="$work/ladder"
mkdir -p "$ladder/networks" "$ladder/trajectory"
cp "$ref/networks/shell-N80.net" "$ladder/networks/"
{ printf '# seed = 7\n# kT = 1\nstep,bead,x,y,z\n'
  for step in 0 1; do
    sed -n '/^\[positions\]/,/^\[bonds\]/p' "$ref/networks/shell-N80.net" \
      | sed '1d;$d' | awk -v s="$step" '{ printf "%d,%d,%s,%s,%s\n", s, NR - 1, $1, $2, $3 }'
  done; } > "$ladder/trajectory/t.csv"
cat > "$ladder/manifest.ini" <<'INI'
[traj-N80]
level = 3
quantity = positions, same noise
reference = trajectory/t.csv
candidate = traj-N80.csv
key = step,bead
columns = x,y,z
rtol = 0
atol = 1e-12
network = networks/shell-N80.net
input = trajectory
why = a stand-in for the test

[later]
level = 4
quantity = later
reference = trajectory/t.csv
candidate = later.csv
key = step,bead
columns = x
pending = not stored yet
why = a stand-in for the test
INI
"$SHELLBD" validate --manifest "$ladder/manifest.ini" --init "$work/l3" \
  > /dev/null 2>&1 || fail "level 3 --init failed"
if grep -q '^# seed = 7$' "$work/l3/inputs/traj-N80-points.csv" \
   && grep -q '^# validate.steps = 0 1$' "$work/l3/inputs/traj-N80-points.csv" \
   && grep -q '^# validate.candidate = traj-N80.csv$' "$work/l3/inputs/traj-N80-points.csv" \
   && grep -q '^# validate.network = shell-N80.net$' "$work/l3/inputs/traj-N80-points.csv" \
   && [ "$(grep -v '^#' "$work/l3/inputs/traj-N80-points.csv")" = "step,bead" ] \
   && [ -s "$work/l3/inputs/shell-N80.net" ]; then
  pass
else
  fail "level 3 --init: no parameters or network"
fi
cp "$ladder/trajectory/t.csv" "$work/l3/traj-N80.csv"
"$SHELLBD" validate --manifest "$ladder/manifest.ini" "$work/l3" > "$work/out" 2>&1
status=$?
check "level 3 stand-in" 0 "level 3: agree (1 of 1" \
  "level 4: not run (0 of 1 checks run, 0 disagree); reference pending: not stored yet"
awk -F, -v OFS=, '$1 == "1" && $2 == "5" { $3 = $3 + 1e-9 } { print }' \
  "$ladder/trajectory/t.csv" > "$work/l3/traj-N80.csv"
"$SHELLBD" validate --manifest "$ladder/manifest.ini" "$work/l3" > "$work/out" 2>&1
status=$?
check "level 3 stand-in, one position off by 1e-9" 1 \
  "level 3 traj-N80: x disagrees in 1 of 160 cells; worst at step=1 bead=5"

test_end
