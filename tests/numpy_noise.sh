#!/bin/sh
# tests/numpy_noise.sh: a second implementation of the counter-based noise
# and of the BD step (tests/numpy_noise.py, numpy) against shellbd (docs/model.md;
# docs/model.md "Counter-based noise", docs/validating.md "Same noise, same
# trajectory"):
#   - the Philox words and Gaussians of `shellbd reference bd --noise-output`
#     (N = 250, 3 steps), bit for bit;
#   - the trajectories of `shellbd reference bd` (N = 250, 1000 steps, kT = 1
#     and 1e-3, F = 2), re-integrated in numpy with the same noise, within
#     the tolerance derived from round-off growth;
#   - negative controls: a Gaussian moved by one ulp, and a trajectory read
#     with another seed, must fail.
# Python: $PYTHON, else the first of python3 and /usr/bin/python3 that can
# import numpy; none: skipped (exit 77).  Last line: "N passed, M failed".
set -u
SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}
script="$srcdir/tests/numpy_noise.py"
net="$srcdir/verify/reference/networks/shell-N250.net"
python=
for candidate in ${PYTHON:-} python3 /usr/bin/python3; do
  if "$candidate" -c 'import numpy' > /dev/null 2>&1; then
    python=$candidate
    break
  fi
done
if [ -z "$python" ]; then
  echo "SKIP: no Python with numpy (set PYTHON, or install python3-numpy)"
  exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/shellbd-numpy.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); echo "ok: $1"; }
bad() { failed=$((failed + 1)); echo "FAIL: $1"; }
echo "python: $python (numpy $("$python" -c 'import numpy; print(numpy.__version__)'))"

check() { # label python-arguments...
  label=$1
  shift
  if "$python" "$script" "$@" > "$tmp/out" 2>&1; then
    ok "$label"
  else
    bad "$label"
  fi
  sed 's/^/    /' "$tmp/out"
}
refuses() { # label python-arguments...: a check that must fail
  label=$1
  shift
  if "$python" "$script" "$@" > "$tmp/out" 2>&1; then
    bad "$label"
    sed 's/^/    /' "$tmp/out"
  elif grep -q '^FAIL' "$tmp/out"; then
    ok "$label"
  else
    bad "$label (no FAIL line: the script broke)"
    sed 's/^/    /' "$tmp/out"
  fi
}

if "$SHELLBD" reference bd "$net" --kT 1 --force 2 --seed 2385 \
     --noise-steps 3 --noise-output "$tmp/noise.csv" -o "$tmp/traj-kT1.csv" \
     > /dev/null \
   && "$SHELLBD" reference bd "$net" --kT 1e-3 --force 2 --seed 2385 \
     -o "$tmp/traj-kT0.001.csv" > /dev/null; then
  ok "shellbd reference bd: noise and two trajectories written"
else
  bad "shellbd reference bd failed"
fi

check "noise: numpy reproduces shellbd's words and Gaussians" noise "$tmp/noise.csv"
for kT in 1 0.001; do
  check "trajectory kT = $kT: numpy Euler-Maruyama with the same noise" \
    trajectory "$net" "$tmp/traj-kT$kT.csv"
done

# Negative controls.
awk -F, 'BEGIN { OFS = "," } /^#/ || /^step/ { print; next }
  !done { $7 = sprintf("%.17g", $7 * (1 + 2^-52)); done = 1 } { print }' \
  "$tmp/noise.csv" > "$tmp/noise-ulp.csv"
refuses "noise: a Gaussian moved by one ulp is noticed" noise "$tmp/noise-ulp.csv"
sed 's/^# seed = 2385$/# seed = 2386/' "$tmp/traj-kT0.001.csv" > "$tmp/traj-seed.csv"
refuses "trajectory: another seed's noise is noticed (kT = 1e-3)" \
  trajectory "$net" "$tmp/traj-seed.csv"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
