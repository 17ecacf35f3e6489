#!/bin/sh
# tests/valgrind.sh: the command-line smoke tests under valgrind's memcheck,
# `make check-valgrind`.  Every command (a small build, info, run with all
# its outputs, a blow-up, a tiny sweep, analysis commands on its files, and
# the error paths of bad options, bad files and refused outputs) runs as
#   valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect
#            --error-exitcode=99
# through libtool (the built ./shellbd is a wrapper script), and must end
# with its expected exit status, never 99: no invalid read or write, no use
# of uninitialised memory, no definite or indirect leak.  ("Possibly lost"
# blocks are GSL's and SUNDIALS' static tables, not leaks of ours.)
#
# Set by the Makefile: SHELLBD, LIBTOOL, VALGRIND, srcdir.

SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}
VALGRIND=${VALGRIND:-valgrind}
LIBTOOL=${LIBTOOL:-./libtool}

if ! command -v "$VALGRIND" >/dev/null 2>&1; then
  echo "check-valgrind: $VALGRIND not found (Debian: apt-get install valgrind)" >&2
  exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/valgrind.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT
trap 'exit 1' HUP INT TERM

passed=0
failed=0

# vg STATUS NAME COMMAND-ARGS...: shellbd ARGS under memcheck exits STATUS.
vg() {
  expected=$1 name=$2
  shift 2
  $LIBTOOL --mode=execute "$VALGRIND" -q --leak-check=full \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=99 \
    --log-file="$work/vg.log" "$SHELLBD" "$@" >"$work/stdout" 2>"$work/stderr"
  status=$?
  if [ "$status" -eq "$expected" ] && [ ! -s "$work/vg.log" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $name: exit status $status, expected $expected"
    sed 's/^/    /' "$work/vg.log" | head -n 40
    sed 's/^/    stderr: /' "$work/stderr" | head -n 5
  fi
}

net="$work/shell.net"
vg 0 "build" build --beads 20 --radius 1 --tau-build 0.5 -o "$net"
vg 0 "info" info "$net"
vg 0 "run with --final and --xyz" run "$net" --force 1 --kT 0.001 --time 0.02 \
  --sample-every 0.005 -o "$work/series.csv" --final "$work/final.net" \
  --xyz "$work/traj.xyz"
vg 0 "run with a zero-temperature stage" run "$net" --force 1 --kT 0.001 \
  --time 0.01 --sample-every 0.005 --tau-zero 0.01 -o "$work/series2.csv"
vg 0 "sweep" sweep --beads 20 --radius 1 --force 0,1 --shells 2 \
  --tau-build 0.2 --tau-zero 0.05 --tau-sim 0.05 --window 0.1 \
  --sample-every 0.01 --quiet -o "$work/curve.csv"
vg 0 "sweep --resume (nothing left to do)" sweep --beads 20 --radius 1 \
  --force 0,1 --shells 2 --tau-build 0.2 --tau-zero 0.05 --tau-sim 0.05 \
  --window 0.1 --sample-every 0.01 --quiet --resume -o "$work/curve.csv"
vg 0 "linescan" linescan "$srcdir/fuzz/corpus/linescan/imagej.csv"
printf 'extension,force\n0.1,0.01\n0.2,0.021\n0.3,0.029\n0.4,0.041\n0.5,0.06\n0.6,0.09\n0.7,0.12\n0.8,0.15\n' \
  >"$work/exp.csv"
vg 0 "fit --experiment" fit --experiment "$work/exp.csv"

# error paths: bad options, bad files, refused outputs, a blow-up
vg 2 "build --beads abc" build --beads abc --radius 1 -o "$work/x.net"
vg 2 "run without --force" run "$net" --kT 0.001 --time 1 -o "$work/x.csv"
vg 2 "run --dt above the stability bound" run "$net" --force 1 --kT 0.001 \
  --time 1 --dt 0.05 -o "$work/x.csv"
vg 2 "run -o a directory" run "$net" --force 1 --kT 0.001 --time 0.01 --sample-every 0.005 -o "$work"
vg 2 "info a missing file" info "$work/missing.net"
sed 's/^beads = 20$/beads = 21/' "$net" >"$work/bad.net"
vg 2 "info a truncated network" info "$work/bad.net"
printf 'X,Y\n0,1\n1,nan\n2,1\n' >"$work/badscan.csv"
vg 2 "linescan with nan" linescan "$work/badscan.csv"
sed 's/^beads = 20$/beads = 1000000000000/' "$net" >"$work/huge.net"
vg 1 "info beads = 10^12" info "$work/huge.net"
# a full device of our own (or a link to /dev/full), never /dev/full itself
if { [ "$(id -u)" -eq 0 ] && mknod "$work/full" c 1 7 2>/dev/null; } \
   || { [ -c /dev/full ] && ln -s /dev/full "$work/full"; }; then
  vg 1 "run -o a full device" run "$net" --force 1 --kT 0.001 --time 0.01 --sample-every 0.005 \
    -o "$work/full"
fi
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
vg 1 "run to a blow-up (last good state saved)" run "$work/dimer.net" \
  --force 0 --kT 0 --time 1 --dt 0.015 -o "$work/blow.csv"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
