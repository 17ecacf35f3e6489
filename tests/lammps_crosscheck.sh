#!/bin/sh
# tests/lammps_crosscheck.sh: the same network in LAMMPS and in shellbd
# (issue 8; docs/validating.md).  For the stored N = 80 and N = 250 shells:
#  1. shellbd's T = 0 path (`reference tzero`): the steady state at F = 0
#     from the built state, then continuation through the tensions, all on
#     the unique branch (Newton continuation, "kinsol", on every row; the
#     N = 250 branch folds near F = 1.4, so it stops at 1);
#  2. the F = 0 equilibrium exported (`export --format lammps`) and LAMMPS
#     `minimize` (CG) through the same tensions in turn, in steps small
#     enough to stay on the branch (below);
#  3. at each tension, with e = |f|_lammps + sqrt(N) r_shellbd the sum of
#     the two residual force norms (|f|_2 <= sqrt(N) max_i |f_i| for
#     shellbd's residual r):
#     - pole distance P (invariant under every rigid motion):
#       |dP| <= 4 e / lambda_shape.  A state with residual force f is
#       |f|_2 / lambda_shape from the balance along the shape modes
#       (lambda_shape: the smallest eigenvalue of H off the six rigid
#       modes, a column of the curve), twice that once the soft rotations
#       about y and z (not exact symmetries under load: H (A r) = F A e)
#       feed back into the shape; P moves by at most twice the largest
#       displacement;
#     - extension L = max x - min x, which a rotation about y or z changes:
#       |dL| <= 2 e / lambda_shape + 2 R^2 sqrt(N) e / (F P) for F > 0.  The
#       residual torque is at most sqrt(N) R e (R: the shell's half-size),
#       the load resists a rotation with stiffness F P, and a rotation by
#       theta moves the extremal beads along x by at most 2 R theta;
#     - energy: LAMMPS's pe at its final state equals shellbd's energy of
#       the same coordinates (read back through `import`) to 1e-10
#       relative: the pair table's spline error (~1e-14 k c per pair,
#       src/shellbd/export.h) and rounding are far below it.
# Without lmp (Debian package lammps) the test is skipped (exit 77).  Last
# line: "N passed, M failed".
set -u
SHELLBD=${SHELLBD:-./shellbd}
case $SHELLBD in
*/*) SHELLBD=$(cd "$(dirname "$SHELLBD")" && pwd)/$(basename "$SHELLBD") ;;
esac
srcdir=${srcdir:-.}
ref=$(cd "$srcdir/verify/reference" && pwd)
LMP=${LMP:-lmp}
if ! command -v "$LMP" > /dev/null 2>&1; then
  echo "SKIP: $LMP not installed (Debian: apt-get install lammps)"
  # No cases run: the summary of make check counts none.
  echo "0 passed, 0 failed"
  exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/shellbd-lammps.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); echo "ok: $1"; }
bad() { failed=$((failed + 1)); echo "FAIL: $1"; }

crosscheck() { # name tensions
  name=$1
  tensions=$2
  dir="$tmp/$name"
  mkdir -p "$dir"
  cd "$dir" || return
  if ! "$SHELLBD" reference tzero "$ref/networks/$name.net" \
         --tensions "$tensions" --save-states eq -o curve.csv > /dev/null; then
    bad "$name: shellbd reference tzero failed"
    return
  fi
  if grep -v '^#' curve.csv | sed 1d | cut -d, -f10 | grep -qv kinsol; then
    bad "$name: the T = 0 branch is not unique (a fold) below F = $tensions"
    return
  fi
  if ! "$SHELLBD" export eq-0.net --format lammps --tension "$tensions" \
         -o lmp > /dev/null; then
    bad "$name: shellbd export failed"
    return
  fi
  (cd lmp && "$LMP" -in in.shellbd -log none -screen lmp.out > /dev/null 2>&1)
  status=$?
  grep '^shellbd_result' lmp/lmp.out > results.txt
  if [ $status -ne 0 ] || [ ! -s results.txt ]; then
    bad "$name: lmp failed (exit $status)"
    grep ERROR lmp/lmp.out | head -n 5
    return
  fi
  n=$(sed -n 's/^beads = //p' eq-0.net)
  pmin=$(sed -n 's/^pole_min = //p' eq-0.net)
  pmax=$(sed -n 's/^pole_max = //p' eq-0.net)
  k=0
  echo "$name: F, L (lammps), |dL|, tolerance, P (lammps), |dP|, tolerance, U (lammps), U (shellbd, same coordinates), relative"
  while read -r _ _ force _ energy _ extension _ fnorm; do
    k=$((k + 1))
    row=$(grep -v '^#' curve.csv | sed -n "$((k + 1))p")
    if ! "$SHELLBD" import "lmp/shellbd_$k.xyz" --network eq-0.net \
           -o "lammps-$k.net" > /dev/null \
       || ! "$SHELLBD" reference forces "lammps-$k.net" --state "built@$force" \
              -o "forces-$k.csv" > /dev/null; then
      bad "$name F = $force: reading LAMMPS's state back failed"
      continue
    fi
    mine=$(grep -v '^#' "forces-$k-energy.csv" | sed -n 2p | cut -d, -f5)
    # LAMMPS's pole distance |r_pole_max - r_pole_min| from its frame
    # (atom i on line i + 3).
    pole=$(awk -v a="$pmin" -v b="$pmax" 'NR == a + 3 { x = $2; y = $3; z = $4 }
      NR == b + 3 { u = $2; v = $3; w = $4 }
      END { printf "%.17g", sqrt((u - x)^2 + (v - y)^2 + (w - z)^2) }' \
      "lmp/shellbd_$k.xyz")
    verdict=$(echo "$row" | awk -F, -v F="$force" -v L="$extension" \
      -v P="$pole" -v E="$energy" -v fn="$fnorm" -v n="$n" -v Es="$mine" '{
        e = fn + sqrt(n) * $9
        R = $2; if ($4 > R) R = $4; if ($5 > R) R = $5; R = R / 2
        dL = L - $2; if (dL < 0) dL = -dL
        dP = P - $3; if (dP < 0) dP = -dP
        tolP = 4 * e / $7
        tolL = 2 * e / $7
        if (F > 0) tolL += 2 * R * R * sqrt(n) * e / (F * $3)
        dE = E - Es; if (dE < 0) dE = -dE
        rel = dE / (Es < 0 ? -Es : Es)
        printf "  %-5.3g %.15g %.3g %.3g %.15g %.3g %.3g %.17g %.17g %.3g\n", F, L, dL, tolL, P, dP, tolP, E, Es, rel
        if ($1 + 0 != F + 0) print "MISMATCH"
        else if (dP > tolP) print "POLE"
        else if (dL > tolL) print "EXTENSION"
        else if (rel > 1e-10) print "ENERGY"
        else print "OK" }')
    echo "$verdict" | sed -n 1p
    case $(echo "$verdict" | sed -n 2p) in
    OK) ok "$name F = $force: extension and energy agree" ;;
    POLE) bad "$name F = $force: pole distance differs beyond the tolerance" ;;
    EXTENSION) bad "$name F = $force: extension differs beyond the tolerance" ;;
    ENERGY) bad "$name F = $force: energy differs beyond 1e-10 relative" ;;
    *) bad "$name F = $force: result and curve rows do not match" ;;
    esac
  done < results.txt
  expected=$(grep -v '^#' curve.csv | sed 1d | wc -l)
  [ "$k" -eq "$expected" ] \
    || bad "$name: LAMMPS reported $k tensions, expected $expected"
}

# LAMMPS minimises at every tension of the list, each from the last state,
# so the list is the continuation path: steps no larger than shellbd's
# sub-steps (0.1 f0 for N = 250) keep both on the same branch.  (A jump
# straight from 0 to 0.5 lets CG reach another, lower minimum of the N = 250
# shell: L = 7.40693 instead of 7.40594, U = 449.183 instead of 449.251.)
crosscheck shell-N80 0:0.5:5
crosscheck shell-N250 0:0.1:1

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
