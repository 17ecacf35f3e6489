#!/bin/sh
# tests/numeric_faults.sh: numeric faults and resource limits.
#
#   stability   `run --dt` above the Euler bound 2 zeta/k_eff of the stiffest
#               bead is refused before anything is written, with the bound
#               (exit 2); so is a sweep whose dt is above the bound
#               estimated for a built shell;
#   blow-up     a dimer integrated between the exact limit zeta/k and the
#               bound 2 zeta/k (stability.h: the documented gap) diverges:
#               the run stops (exit 1), names the step, writes no series
#               and saves the state before the failing step as
#               <output>.lastgood.net, which reads back;
#   non-finite  nan or inf in a network is refused with file:line (exit 2);
#   memory      a network header of 10^12 beads, `build --beads 10^10`, a
#               sweep of 10^8-bead shells and SHELLBD_MEMORY_LIMIT are
#               refused before allocation with the estimate (exit 1);
#               `bonds = 10^12` is blamed on the bonds, `sweep --beads 10^9`
#               gets the memory estimate, not "expected positive integers";
#   refusals    build refuses a dt above the relaxation's stability bound, a
#               dt that gives no step, and a radius whose bead spacing is
#               ten times off the contact distance (exit 2); `--kT 1e300`
#               is blamed on kT (run, sweep); `run` shorter than its
#               sampling interval and `sweep --window` giving one sample are
#               refused before any work (no o.csv.work left).
#
# Run by `make check` with SHELLBD set; last line "N passed, M failed".

SHELLBD=${SHELLBD:-./shellbd}

passed=0
failed=0
work=$(mktemp -d "${TMPDIR:-/tmp}/numeric_faults.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT
trap 'exit 1' HUP INT TERM

pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }
lines_of() { awk 'END { print NR }' "$1"; }

# expect STATUS NAME NEEDLE COMMAND...: exit STATUS, one stderr line that
# contains NEEDLE (a fixed string).
expect() {
  expected=$1 name=$2 needle=$3
  shift 3
  "$@" >"$work/stdout" 2>"$work/stderr"
  status=$?
  if [ "$status" -ne "$expected" ]; then
    fail "$name: exit status $status, expected $expected; stderr: $(cat "$work/stderr")"
  elif [ "$(lines_of "$work/stderr")" -ne 1 ]; then
    fail "$name: $(lines_of "$work/stderr") lines on stderr, expected 1: $(cat "$work/stderr")"
  elif ! grep -q -F -e "$needle" "$work/stderr"; then
    fail "$name: stderr does not name '$needle': $(cat "$work/stderr")"
  else
    pass
  fi
}

empty_dir() {
  if [ -z "$(ls -A "$2")" ]; then pass; else fail "$1: left $(ls -A "$2" | tr '\n' ' ')"; fi
}

# ---------------------------------------------------------------- stability
net="$work/shell.net"
"$SHELLBD" build --beads 40 --radius 1.414 --tau-build 1 -o "$net" >/dev/null \
  || { echo "numeric_faults: cannot build the test network" >&2; exit 1; }
mkdir "$work/out"
# a built shell has k_eff of some 1200-1400 f0/a: dt_max ~ 1.5e-3 at drag 1
expect 2 "run --dt 0.01" "--dt: dt = 0.01 is above the Euler stability bound" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 1 --dt 0.01 -o "$work/out/s.csv"
expect 2 "run --dt 0.01 --drag 2 (bound scales with drag)" "zeta = 2" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 1 --dt 0.01 --drag 2 \
  -o "$work/out/s.csv"
expect 2 "run: the zero-temperature stage's drag" "zero-temperature stage" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 1 --dt 0.002 --drag 5 \
  --tau-zero 1 --drag-zero 1 -o "$work/out/s.csv"
expect 2 "sweep --dt 0.005" "estimated" \
  "$SHELLBD" sweep --beads 40 --radius 1.414 --force 0,1 --shells 1 --dt 0.005 \
  --quiet -o "$work/out/curve.csv"
empty_dir "stability refusals" "$work/out"

# ---------------------------------------------------------------- blow-up
# Two beads 0.1 a apart, one bond k = 100 of rest length 0, diameter 0.01
# (no contact): k_eff = 100, bound 2 zeta/k = 0.02; the exact limit is
# zeta/k = 0.01 (the bond vector is multiplied by 1 - 2 k dt/zeta = -2 at
# dt = 0.015), so the run passes the check and diverges within steps.
cat >"$work/dimer.net" <<'EOF'
# shellbd network
format = shellbd-network 1
beads = 2
bonds = 1
mixing = code
species = 1
species.0 = shell 0.01 100
pole_min = 0
pole_max = 1
[positions]
0 0 0 0
0.1 0 0 0
[bonds]
0 1 0 100 harmonic shell
[end]
EOF
mkdir "$work/blow"
expect 1 "run a dimer at dt = 0.015" "last good state saved to $work/blow/series.csv.lastgood.net" \
  "$SHELLBD" run "$work/dimer.net" --force 0 --kT 0 --time 1 --dt 0.015 \
  -o "$work/blow/series.csv"
if grep -q 'step [0-9]' "$work/stderr"; then pass; else fail "blow-up: the step is not named"; fi
if [ ! -e "$work/blow/series.csv" ] && [ -z "$(ls -A "$work/blow" | grep '\.tmp\.')" ]; then
  pass
else
  fail "blow-up: a series or a temporary was left"
fi
if "$SHELLBD" info "$work/blow/series.csv.lastgood.net" >"$work/info.out" 2>&1 \
   && grep -q '^beads: 2$' "$work/info.out" \
   && grep -q '^lastgood.error = ' "$work/blow/series.csv.lastgood.net" \
   && grep -q "^run.dt = 0.01499" "$work/blow/series.csv.lastgood.net"; then
  pass
else
  fail "blow-up: the last good state does not read back with its provenance: $(cat "$work/info.out")"
fi

# ---------------------------------------------------------------- non-finite
for bad in nan inf -inf 1e999; do
  sed "s/^0\.1 0 0 0\$/$bad 0 0 0/" "$work/dimer.net" >"$work/bad.net"
  expect 2 "network with x = $bad" "bad.net:12: positions: x" \
    "$SHELLBD" info "$work/bad.net"
done

# ---------------------------------------------------------------- memory
sed 's/^beads = 2$/beads = 1000000000000/' "$work/dimer.net" >"$work/huge.net"
expect 1 "network header beads = 10^12" "huge.net:10: beads = 1000000000000: needs about 28 TB" \
  "$SHELLBD" info "$work/huge.net"
mkdir "$work/mem"
expect 1 "build --beads 10^10" "--beads 10000000000: needs about" \
  "$SHELLBD" build --beads 10000000000 --radius 22360 -o "$work/mem/s.net"
# (with a limit of 10^9 bytes: the refusal must not depend on this machine)
expect 1 "sweep of 10^8-bead shells" "needs about" \
  env SHELLBD_MEMORY_LIMIT=1000000000 "$SHELLBD" sweep --beads 100000000 \
  --radius 2236 --force 0,1 --shells 1 --quiet -o "$work/mem/curve.csv"
expect 1 "SHELLBD_MEMORY_LIMIT=1000000 run" "SHELLBD_MEMORY_LIMIT" \
  env SHELLBD_MEMORY_LIMIT=1000000 "$SHELLBD" run "$net" --force 1 --kT 0.001 \
  --time 0.01 --sample-every 0.005 -o "$work/mem/s.csv"
sed 's/^bonds = 1$/bonds = 1000000000000/' "$work/dimer.net" >"$work/bonds.net"
expect 1 "network header bonds = 10^12" "bonds.net:10: bonds = 1000000000000 (with beads = 2): needs about" \
  "$SHELLBD" info "$work/bonds.net"
expect 1 "sweep --beads 10^9" "--beads 1000000000, 1 job" \
  env SHELLBD_MEMORY_LIMIT=1000000000 "$SHELLBD" sweep --beads 1000000000 \
  --force 0,1 --shells 1 --quiet -o "$work/mem/curve.csv"
empty_dir "memory refusals" "$work/mem"

# ---------------------------------------------------------------- unsafe inputs refused
mkdir "$work/i31"
b40="--beads 40 --tau-build 1"
expect 2 "build --dt 1e300" "dt: 1e+300 is longer than twice tau-build 1: the relaxation would take no step" \
  "$SHELLBD" build $b40 --radius 1.414 --dt 1e300 -o "$work/i31/s.net"
# up to z_max = 8 contacts of k_exc = 100: 2 zeta/k_eff = 2/800
expect 2 "build --dt 0.003" "dt (relaxation): dt = 0.003 is above the Euler stability bound 2 zeta/k_eff = 0.0025" \
  "$SHELLBD" build $b40 --radius 1.414 --dt 0.003 -o "$work/i31/s.net"
expect 2 "build --radius 1e300" "radius: R = 1e+300 with 40 beads gives a bead spacing" \
  "$SHELLBD" build $b40 --radius 1e300 -o "$work/i31/s.net"
expect 2 "build --radius 1e-300" "below a tenth of the contact distance" \
  "$SHELLBD" build $b40 --radius 1e-300 -o "$work/i31/s.net"
expect 2 "build --radius 20 (spacing 11 a)" "above ten times the contact distance" \
  "$SHELLBD" build $b40 --radius 20 -o "$work/i31/s.net"
expect 2 "run --kT 1e300" "--kT: kT = 1e+300 gives a thermal step" \
  "$SHELLBD" run "$net" --force 1 --kT 1e300 --time 1 -o "$work/i31/s.csv"
expect 2 "sweep --kT 1e300" "--kT (stage sim): kT = 1e+300 gives a thermal step" \
  "$SHELLBD" sweep --beads 40 --radius 1.414 --force 0,1 --kT 1e300 --shells 1 \
  --quiet -o "$work/i31/o.csv"
expect 2 "run --time 0.2 (--sample-every 1)" "--time: 0.2 is shorter than the sampling interval --sample-every 1" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 0.2 -o "$work/i31/s.csv"
expect 2 "sweep --window 1 (one sample)" "--window: 1 tau gives 1 sample at --sample-every 1" \
  "$SHELLBD" sweep --beads 40 --radius 1.414 --force 0,1 --shells 1 \
  --tau-build 1 --tau-zero 1 --tau-sim 1 --window 1 --quiet -o "$work/i31/o.csv"
# a textbook stage's window is counted in its own time t' = kT t, with the
# step and sampling interval the protocol takes there
expect 2 "sweep --textbook-time --window 1 (one sample)" "--window: 1 tau gives 1 sample at --sample-every 1" \
  "$SHELLBD" sweep --preset authors-code --kT 0.01 --textbook-time --beads 40 \
  --radius 1.414 --force 0,1 --shells 1 --tau-build 1 --tau-zero 1 --tau-sim 1 \
  --window 1 --quiet -o "$work/i31/o.csv"
empty_dir "the refusals (no o.csv.work, no output)" "$work/i31"
if "$SHELLBD" sweep --preset authors-code --kT 0.01 --textbook-time --beads 40 \
     --radius 1.414 --force 0,1 --shells 1 --tau-build 1 --tau-zero 1 \
     --tau-sim 1 --window 2 --quiet -o "$work/tb.csv" >"$work/stdout" 2>"$work/stderr" \
   && [ "$(grep -v '^#' "$work/tb.csv" | awk 'END { print NR }')" -eq 3 ]; then
  pass
else
  fail "sweep --textbook-time --window 2 (two samples in t'): $(cat "$work/stderr")"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
