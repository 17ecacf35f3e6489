#!/bin/sh
# tests/reference_check.sh: regenerates the reference data of
# verify/reference/ (its generate.sh) and compares each item with the
# stored one (verify/reference/README.md):
#   networks, bd,    bit-identical for our own generator (cmp), after
#   trajectory
#                    dropping the provenance lines program, library and
#                    command (a new version number is not a new physics);
#   forces, tzero    `shellbd compare` within the tolerances recorded in
#                    each reference file (forces 1e-12 relative, 1e-10 f0
#                    absolute; T = 0 curves 1e-6), from the stored networks.
# A difference prints the comparison table or the first lines of the diff.
# Last line: "N passed, M failed".
set -u
SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}
ref="$srcdir/verify/reference"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/shellbd-reference.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); echo "ok: $1"; }
bad() { failed=$((failed + 1)); echo "FAIL: $1"; }

if [ ! -f "$ref/generate.sh" ]; then
  echo "no $ref/generate.sh"
  exit 1
fi

# Provenance that may change without the physics changing.
strip() {
  grep -v -E '^(# )?(network\.)?(program|library|command) = ' "$1"
}
same_bits() { # stored regenerated label
  strip "$1" > "$tmp/a.cmp"
  strip "$2" > "$tmp/b.cmp"
  if cmp -s "$tmp/a.cmp" "$tmp/b.cmp"; then
    ok "$3: bit-identical"
  else
    bad "$3: differs from the stored file"
    diff -u "$tmp/a.cmp" "$tmp/b.cmp" | head -n 20
  fi
}
within() { # stored regenerated label
  if "$SHELLBD" compare "$1" "$2" > "$tmp/compare.out" 2>&1; then
    ok "$3: $(tail -n 1 "$tmp/compare.out" | cut -d';' -f1)"
  else
    bad "$3: disagrees with the stored file"
    grep -E 'DISAGREE|quantity|shellbd compare' "$tmp/compare.out" | head -n 20
  fi
}

# Networks (construction) and BD ensembles (the generator): bit for bit.
if SHELLBD="$SHELLBD" sh "$ref/generate.sh" "$tmp/built" networks > /dev/null
then
  for f in "$ref"/networks/*.net; do
    same_bits "$f" "$tmp/built/networks/$(basename "$f")" \
      "networks/$(basename "$f")"
  done
else
  bad "generate.sh networks failed"
fi

# Energies, forces, H v and T = 0 curves from the stored networks.
if SHELLBD="$SHELLBD" sh "$ref/generate.sh" "$tmp/data" forces tzero > /dev/null
then
  for f in "$ref"/forces/*.csv "$ref"/tzero/*.csv; do
    item=$(basename "$(dirname "$f")")
    within "$f" "$tmp/data/$item/$(basename "$f")" "$item/$(basename "$f")"
  done
else
  bad "generate.sh forces tzero failed"
fi

if SHELLBD="$SHELLBD" sh "$ref/generate.sh" "$tmp/data" bd > /dev/null; then
  for f in "$ref"/bd/*.csv; do
    same_bits "$f" "$tmp/data/bd/$(basename "$f")" "bd/$(basename "$f")"
  done
else
  bad "generate.sh bd failed"
fi

# The same-noise trajectories and their noise (counter-based): bit for bit.
if SHELLBD="$SHELLBD" NETWORKS=$(cd "$ref/networks" && pwd) sh "$ref/generate.sh" \
     "$tmp/data" trajectory > /dev/null; then
  for f in "$ref"/trajectory/*.csv; do
    same_bits "$f" "$tmp/data/trajectory/$(basename "$f")" \
      "trajectory/$(basename "$f")"
  done
else
  bad "generate.sh trajectory failed"
fi

# The comparison must notice a change: the N = 80 forces with one force
# component moved by 1e-9 relative.
f="$ref/forces/forces-shell-N80.csv"
awk -F, 'BEGIN { OFS = "," } /^#/ || /^state/ { print; next }
  !done && $2 == 17 { $3 = sprintf("%.17g", $3 * (1 + 1e-9)); done = 1 }
  { print }' \
  "$f" > "$tmp/perturbed.csv"
if "$SHELLBD" compare "$f" "$tmp/perturbed.csv" > /dev/null 2>&1; then
  bad "compare accepted a force moved by 1e-9 relative"
else
  ok "compare refuses a force moved by 1e-9 relative"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
