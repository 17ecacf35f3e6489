#!/bin/sh
# tests/lammps_crosscheck.sh: LAMMPS as a candidate implementation of
# `shellbd validate` (docs/validating.md), on shellbd's
# own export (`shellbd export --format lammps`) of the networks that
# `shellbd validate --init` writes:
#  level 1  energy and forces (`run 0`, the pair table of Eq. 1, the load as
#           two `fix addforce` with fix_modify energy yes) at every state of
#           inputs/NET-states.csv, for the two shells.  LAMMPS computes no
#           H v, and its pull-only bonds (the nucleus) are a linear table,
#           exact only to k h^2/8: those checks are not run.
#  level 2  `minimize` (CG) from shellbd's F = 0 equilibrium
#           (inputs/NET-start.net) through the tensions of the path in
#           sub-steps of at most 0.1 f0, each from the state before; the
#           extension (LAMMPS's bound()), the pole distance (from its frame)
#           and pe at the listed tensions.
# `shellbd validate` must agree at both levels.  Two deliberately wrong
# LAMMPS inputs must fail at level 1 naming the quantity: K = k in
# bond_style harmonic (the 1/2 missing: LAMMPS's E = K (r - r0)^2) and
# LAMMPS's default special_bonds lj 0 0 0 (bonded pairs out of Eq. 1).
# Without lmp (Debian package lammps) the test is skipped (exit 77).  Last
# line: "N passed, M failed".
set -u
SHELLBD=${SHELLBD:-./shellbd}
case $SHELLBD in
*/*) SHELLBD=$(cd "$(dirname "$SHELLBD")" && pwd)/$(basename "$SHELLBD") ;;
esac
srcdir=${srcdir:-.}
manifest=$(cd "$srcdir/verify/reference" && pwd)/manifest.ini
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
v() { "$SHELLBD" validate --manifest "$manifest" "$@"; }

init="$tmp/init"
if ! v --init "$init" > /dev/null; then
  bad "shellbd validate --init failed"
  echo "$passed passed, $failed failed"
  exit 1
fi

# level1 NET OUTDIR [WRONG]: energy-NET.csv and forces-NET.csv in OUTDIR.
level1() {
  net=$1
  out=$2
  wrong=${3:-}
  work="$out/lmp1-$net"
  "$SHELLBD" export "$init/inputs/$net.net" --format lammps -o "$work" \
    > /dev/null || return 1
  case $wrong in
  half-bond)
    # K = k: E = k (r - r0)^2, the 1/2 missing.
    awk '/^Bond Coeffs/ { on = 1; print; next }
         on && NF == 0 && seen { on = 0 }
         on && NF >= 3 { $2 = 2 * $2; seen = 1 } { print }' \
      "$work/shell.data" > "$work/wrong.data" \
      && mv "$work/wrong.data" "$work/shell.data" || return 1 ;;
  exclude-bonded)
    sed -i 's/^special_bonds lj 1 1 1$/special_bonds lj 0 0 0/' \
      "$work/in.shellbd" || return 1 ;;
  esac
  # The force field of the export (everything before its minimiser), then
  # per state: positions (LAMMPS ids are beads + 1), the load, run 0.
  {
    sed '/^min_style/,$d' "$work/in.shellbd"
    grep -v '^#' "$init/inputs/$net-states.csv" | sed 1d | awk -F, '
      function finish() {
        printf "fix load_min pole_min addforce %.17g 0 0\n", -F
        printf "fix load_max pole_max addforce %.17g 0 0\n", F
        print "fix_modify load_min energy yes"
        print "fix_modify load_max energy yes"
        print "run 0"
        printf "print \"shellbd_state %d energy $(pe:%%.17g)\"\n", s
        printf "write_dump all custom forces_%d.txt id fx fy fz modify sort id format float %%.17g\n", s
        print "unfix load_min"
        print "unfix load_max"
      }
      NR > 1 && $1 != s { finish() }
      { s = $1; F = $2; printf "set atom %d x %s y %s z %s\n", $3 + 1, $4, $5, $6 }
      END { finish() }'
  } > "$work/in.states"
  (cd "$work" && "$LMP" -in in.states -log none -screen lmp.out > /dev/null 2>&1) \
    || { grep ERROR "$work/lmp.out" | head -n 3; return 1; }
  { echo "state,energy"
    sed -n 's/^shellbd_state \([0-9]*\) energy \(.*\)$/\1,\2/p' "$work/lmp.out"
  } > "$out/energy-$net.csv"
  { echo "state,bead,fx,fy,fz"
    for f in "$work"/forces_*.txt; do
      s=$(basename "$f" .txt | sed 's/^forces_//')
      awk -v s="$s" 'p { printf "%d,%d,%s,%s,%s\n", s, $1 - 1, $2, $3, $4 }
        /^ITEM: ATOMS/ { p = 1 }' "$f"
    done
  } > "$out/forces-$net.csv"
}

# level2 NET OUTDIR: tzero-NET.csv in OUTDIR.
level2() {
  net=$1
  out=$2
  work="$out/lmp2-$net"
  points=$(grep -v '^#' "$init/inputs/tzero-$net-points.csv" | sed 1d)
  # The path: every point, with sub-steps of at most 0.1 f0 between them.
  path=$(echo "$points" | awk 'NR == 1 { print $1; a = $1; next }
    { n = int(($1 - a) / 0.1 - 1e-9) + 1
      for (k = 1; k <= n; k++) printf "%.17g\n", a + ($1 - a) * k / n
      a = $1 }' | tr '\n' ' ')
  "$SHELLBD" export "$init/inputs/$net-start.net" --format lammps \
    --tension "$(echo "$path" | tr ' ' ',' | sed 's/,$//')" -o "$work" \
    > /dev/null || return 1
  (cd "$work" && "$LMP" -in in.shellbd -log none -screen lmp.out > /dev/null 2>&1) \
    || { grep ERROR "$work/lmp.out" | head -n 3; return 1; }
  pmin=$(sed -n 's/^pole_min = //p' "$init/inputs/$net-start.net")
  pmax=$(sed -n 's/^pole_max = //p' "$init/inputs/$net-start.net")
  echo "tension,extension,pole_distance,energy,fnorm" > "$out/tzero-$net.csv"
  k=0
  grep '^shellbd_result' "$work/lmp.out" | while read -r _ _ force _ energy _ extension _ fnorm; do
    k=$((k + 1))
    # Only the listed tensions (the sub-steps are the path).
    echo "$points" | awk -v F="$force" '$1 + 0 == F + 0 { found = 1 }
      END { exit !found }' || continue
    pole=$(awk -v a="$pmin" -v b="$pmax" 'NR == a + 3 { x = $2; y = $3; z = $4 }
      NR == b + 3 { u = $2; v = $3; w = $4 }
      END { printf "%.17g", sqrt((u - x)^2 + (v - y)^2 + (w - z)^2) }' \
      "$work/shellbd_$k.xyz")
    echo "$force,$extension,$pole,$energy,$fnorm"
  done >> "$out/tzero-$net.csv"
}

good="$tmp/lammps"
mkdir "$good"
for net in shell-N80 shell-N250; do
  level1 "$net" "$good" || bad "$net: LAMMPS at the level-1 states failed"
  level2 "$net" "$good" || bad "$net: LAMMPS along the T = 0 path failed"
done
v "$good" > "$tmp/out" 2>&1
status=$?
cat "$tmp/out"
cat "$good"/tzero-*.csv
if [ "$status" -eq 0 ] \
   && grep -q '^level 1: agree (4 of 9 checks run' "$tmp/out" \
   && grep -q '^level 2: agree (2 of 2 checks run' "$tmp/out"; then
  ok "LAMMPS agrees at levels 1 (energy, forces of two shells) and 2"
else
  bad "LAMMPS does not agree at levels 1-2 (exit $status)"
fi

for wrong in half-bond exclude-bonded; do
  d="$tmp/$wrong"
  mkdir "$d"
  level1 shell-N80 "$d" "$wrong" || bad "$wrong: LAMMPS failed"
  v "$d" > "$tmp/out" 2>&1
  status=$?
  cat "$tmp/out"
  case $wrong in
  half-bond) needle="level 1 energy-shell-N80: energy disagrees in 2 of 3" ;;
  *) needle="level 1 energy-shell-N80: energy disagrees in 3 of 3" ;;
  esac
  if [ "$status" -eq 1 ] && grep -q "$needle" "$tmp/out" \
     && grep -q "level 1 forces-shell-N80: fx disagrees" "$tmp/out"; then
    ok "LAMMPS with $wrong fails at level 1 in the energy and the forces"
  else
    bad "LAMMPS with $wrong: exit $status, no '$needle' and fx"
  fi
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
