#!/bin/sh
# verify/reference/generate.sh: the commands that produce the reference data
# of verify/reference/ (README.md there says what each item is and which
# tolerance applies).  tests/reference_check.sh runs this into a temporary
# directory and compares the result with the stored files.
#
#   SHELLBD=./shellbd sh verify/reference/generate.sh OUTDIR [ITEM...]
#
# ITEM: networks forces tzero bd trajectory (default: all).  forces and tzero read the
# networks of $NETWORKS (default: OUTDIR/networks when the networks item is
# made in the same call, else the stored ones beside this script), so that
# they test the energy and the solver, not the construction; they are
# copied to OUTDIR/networks when they are elsewhere.  Every command runs
# inside OUTDIR/<item> with relative file names (../networks/NAME.net), so
# the command lines recorded in the files' headers are the same wherever it
# runs, and valid inside verify/reference/<item>.
set -eu
SHELLBD=${SHELLBD:-shellbd}
# A relative program path must survive the cd into each item's directory.
case $SHELLBD in
*/*) SHELLBD=$(cd "$(dirname "$SHELLBD")" && pwd)/$(basename "$SHELLBD") ;;
esac
here=$(cd "$(dirname "$0")" && pwd)
out=${1:?usage: generate.sh OUTDIR [networks forces tzero bd trajectory]}
shift
items=${*:-networks forces tzero bd trajectory}
mkdir -p "$out"
out=$(cd "$out" && pwd)
case " $items " in
*" networks "*) NETWORKS=${NETWORKS:-$out/networks} ;;
*) NETWORKS=${NETWORKS:-$here/networks} ;;
esac

# The input networks at ../networks of each item's directory.
inputs() {
  if [ "$(cd "$NETWORKS" && pwd)" != "$out/networks" ]; then
    mkdir -p "$out/networks"
    cp "$NETWORKS"/*.net "$out/networks/"
  fi
}

for item in $items; do
  mkdir -p "$out/$item"
  cd "$out/$item"
  case $item in
  networks)
    # sigma = N / R^2 = 20 (Fig. 1 A) for the empty shells; the nucleus at
    # reduced size (N = 250 shell beads, N_p = 138 polymer beads, the
    # authors'-code preset: pull-only links, the code's mixing rule).
    "$SHELLBD" build --beads 80 --radius 2 --seed 1 -o shell-N80.net
    "$SHELLBD" build --beads 250 --radius 3.5355339059327378 --seed 1 \
      -o shell-N250.net
    "$SHELLBD" build --beads 1000 --radius 7.0710678118654755 --seed 1 \
      -o shell-N1000.net
    "$SHELLBD" build --nucleus --preset authors-code --beads 250 \
      --radius 3.5355339059327378 --polymer-beads 138 --crosslinks 10 \
      --tethers 10 --seed 3 -o nucleus-N388.net
    ;;
  forces)
    # Energy, forces and H v at the built state and two deformations of
    # it (cmd_reference.c defines them), at three tensions.
    inputs
    for name in shell-N80 shell-N250 nucleus-N388; do
      "$SHELLBD" reference forces "../networks/$name.net" --state built@0 \
        --state stretch:0.05@3.7 --state wave:0.02@1.5 -o "forces-$name.csv"
    done
    # N = 1000: two states, to keep the data small (~140 B per bead each).
    "$SHELLBD" reference forces ../networks/shell-N1000.net --state built@0 \
      --state wave:0.02@1.5 -o forces-shell-N1000.csv
    ;;
  tzero)
    # Along the continuation path from the built state, up to the last
    # tension before the first fold of the branch (kinsol on every row).
    inputs
    "$SHELLBD" reference tzero ../networks/shell-N80.net --tensions 0:0.5:5 \
      -o tzero-shell-N80.csv
    "$SHELLBD" reference tzero ../networks/shell-N250.net \
      --tensions 0:0.125:1.25 -o tzero-shell-N250.csv
    ;;
  bd)
    # The paper's protocol in miniature (every stage present, < 10 s per
    # preset): N = 80, R = 2, tensions 0 and 5, 3 shells, kT = 0.1; under
    # the GSL generator mt19937 (sweep-PRESET.csv, the references from
    # before the counter-based noise) and under the default counter-based noise
    # (sweep-PRESET-philox.csv, docs/model.md).
    for preset in paper authors-code; do
      "$SHELLBD" sweep --preset "$preset" --kT 0.1 --beads 80 --radius 2 \
        --force 0,5 --shells 3 --tau-build 10 --tau-zero 10 --tau-sim 30 \
        --window 20 --rng mt19937 --quiet -o "sweep-$preset.csv" > /dev/null
      rm -rf "sweep-$preset.csv.work"
      "$SHELLBD" sweep --preset "$preset" --kT 0.1 --beads 80 --radius 2 \
        --force 0,5 --shells 3 --tau-build 10 --tau-zero 10 --tau-sim 30 \
        --window 20 --quiet -o "sweep-$preset-philox.csv" > /dev/null
      rm -rf "sweep-$preset-philox.csv.work"
    done
    ;;
  trajectory)
    # Same noise, same trajectory (docs/validating.md): 1000 Euler-Maruyama
    # steps of the N = 250 shell at F = 2 under the counter-based noise,
    # kT = 1 and 1e-3, positions every 500 steps; the noise of the first
    # two steps of the first, word for word.
    inputs
    "$SHELLBD" reference bd ../networks/shell-N250.net --kT 1 --force 2 \
      --seed 2385 --noise-output noise-shell-N250.csv \
      -o trajectory-shell-N250-kT1.csv > /dev/null
    "$SHELLBD" reference bd ../networks/shell-N250.net --kT 1e-3 --force 2 \
      --seed 2385 -o trajectory-shell-N250-kT0.001.csv > /dev/null
    ;;
  *)
    echo "generate.sh: unknown item '$item'" >&2
    exit 2
    ;;
  esac
done
