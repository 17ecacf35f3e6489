#!/bin/sh
# tests/validate_numpy.sh: the worked candidate of docs/validating.md, an
# independent implementation in numpy (tests/validate_numpy.py), through
# `shellbd validate --init` and `shellbd validate` (docs/validating.md):
#  - the right candidate agrees at levels 1 (energy, forces, H v of three
#    networks), 2 (two T = 0 paths) and 3 (the counter-based noise bit for
#    bit, and two same-noise trajectories within round-off); level 4 (BD
#    ensembles, not run by this candidate) is reported not run;
#  - two deliberately wrong ones fail at level 1 naming the quantity: the
#    1/2 missing in the bond energy, and bonded pairs excluded from Eq. 1
#    (LAMMPS's default special_bonds);
#  - two fail at level 3: a Gaussian moved by one ulp (bead 0, step 1),
#    which only the bit-for-bit noise check can see, and another seed's
#    noise, which every level-3 check sees.
# Python: $PYTHON, else the first of python3, /usr/bin/python3 that has
# numpy; without one the test is skipped (exit 77; Debian python3-numpy).
# Last line: "N passed, M failed".
test_name=validate_numpy
. "${srcdir:-.}/tests/lib.sh"
SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}
manifest="$srcdir/verify/reference/manifest.ini"
candidate="$srcdir/tests/validate_numpy.py"

python=
for p in ${PYTHON:-} python3 /usr/bin/python3; do
  if command -v "$p" > /dev/null 2>&1 && "$p" -c 'import numpy' 2> /dev/null
  then
    python=$p
    break
  fi
done
if [ -z "$python" ]; then
  echo "SKIP: no Python with numpy (set PYTHON; Debian: apt-get install python3-numpy)"
  echo "0 passed, 0 failed"
  exit 77
fi
echo "python: $python ($("$python" -c 'import numpy; print("numpy", numpy.__version__)'))"

v() { "$SHELLBD" validate --manifest "$manifest" "$@"; }

run() { # name expected-status dir needle...
  name=$1
  expected=$2
  d=$3
  shift 3
  v "$d" > "$work/out" 2>&1
  status=$?
  cat "$work/out"
  if [ "$status" -ne "$expected" ]; then
    fail "$name: exit status $status, expected $expected"
    return
  fi
  for needle in "$@"; do
    if ! grep -q -e "$needle" "$work/out"; then
      fail "$name: no '$needle' in the output"
      return
    fi
  done
  pass
}

good="$work/numpy"
if v --init "$good" > /dev/null; then pass; else fail "--init failed"; fi
if "$python" "$candidate" "$good"; then
  pass
else
  fail "the numpy candidate failed"
fi
run "numpy candidate" 0 "$good" "level 1: agree (9 of 9 checks run" \
  "level 2: agree (2 of 2 checks run" "level 3: agree (3 of 3 checks run" \
  "^3  *trajectory-N250-kT1 .* agree$" "^3  *trajectory-N250-kT0.001 .* agree$" \
  "level 4: not run" "validate: agree"

# The wrong candidates, at level 1 only.
for wrong in half-bond exclude-bonded; do
  d="$work/$wrong"
  mkdir "$d"
  cp -R "$good/inputs" "$d/"
  if ! "$python" "$candidate" "$d" --levels 1 --wrong "$wrong" > /dev/null
  then
    fail "the $wrong candidate failed to run"
    continue
  fi
  case $wrong in
  # No bond is stretched in the built state: the missing 1/2 shows in the
  # deformed ones, in the energy and (consistently) the forces and H v.
  half-bond) needles="level 1 energy-shell-N80: energy disagrees in 2 of 3 cells
level 1 forces-shell-N250: fx disagrees
level 1 hv-nucleus-N388: hvx disagrees" ;;
  exclude-bonded) needles="level 1 energy-shell-N80: energy disagrees in 3 of 3 cells
level 1 forces-shell-N80: fx disagrees
level 1 hv-shell-N250: hvy disagrees" ;;
  esac
  v "$d" > "$work/out" 2>&1
  status=$?
  cat "$work/out"
  problem=
  [ "$status" -eq 1 ] || problem="exit status $status, expected 1"
  grep -q "^level 1: DISAGREE (9 of 9 checks run, 9 disagree)" "$work/out" \
    || problem="$problem; level 1 not DISAGREE in all 9 checks"
  echo "$needles" | while read -r needle; do
    grep -q -e "$needle" "$work/out" || echo "no '$needle'"
  done > "$work/missing"
  [ -s "$work/missing" ] && problem="$problem; $(cat "$work/missing")"
  if [ -z "$problem" ]; then pass; else fail "$wrong candidate: $problem"; fi
done

# The wrong candidates at level 3 only.
for wrong in noise-ulp seed; do
  d="$work/$wrong"
  mkdir "$d"
  cp -R "$good/inputs" "$d/"
  if ! "$python" "$candidate" "$d" --levels 3 --wrong "$wrong" > /dev/null
  then
    fail "the $wrong candidate failed to run"
    continue
  fi
  case $wrong in
  # One ulp of one Gaussian moves the trajectory by ~1e-17 a, far below its
  # round-off tolerance: the noise check is the one that sees it.
  noise-ulp) needles="level 3: DISAGREE (3 of 3 checks run, 1 disagree)
level 3 noise-N250: xi_x disagrees in 1 of 500 cells; worst at step=1 bead=0" ;;
  seed) needles="level 3: DISAGREE (3 of 3 checks run, 3 disagree)
level 3 noise-N250: w0 disagrees in 500 of 500 cells
level 3 noise-N250: xi_x disagrees in 500 of 500 cells
level 3 trajectory-N250-kT1: x disagrees
level 3 trajectory-N250-kT0.001: x disagrees" ;;
  esac
  v "$d" > "$work/out" 2>&1
  status=$?
  cat "$work/out"
  problem=
  [ "$status" -eq 1 ] || problem="exit status $status, expected 1"
  echo "$needles" | while read -r needle; do
    grep -q -e "$needle" "$work/out" || echo "no '$needle'"
  done > "$work/missing"
  [ -s "$work/missing" ] && problem="$problem; $(cat "$work/missing")"
  if [ -z "$problem" ]; then pass; else fail "$wrong candidate: $problem"; fi
done

test_end
