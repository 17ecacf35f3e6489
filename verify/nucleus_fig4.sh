#!/bin/sh
# verify/nucleus_fig4.sh: Fig. 4 B-D of the paper, the filled shell (the
# nucleus: a cross-linked polymer tethered inside, docs/nucleus.md) against
# the empty shell of the same construction, under both presets (issue 6,
# verification item 12).  For each preset:
#   1. `shellbd sweep` of the empty shells and `shellbd sweep --nucleus` of
#      the filled ones, same master seed: shell s of both studies is built
#      from the same seed (paired, docs/protocol.md);
#   2. `shellbd fit` (Eq. 3) of both curves: k1, k2 with their SEs;
#   3. `shellbd buckling` of both curves with the per-shell tables: the
#      largest strain jump (paired SE over shells) and the modes F_n (Eq. 8);
# The T = 0 reference of the same shells (k1 at T = 0, which is 0 for both
# interiors: the z = 4 shells are floppy) is verify/nucleus_t0.c.
# Claims (replication: REPRODUCED / NOT REPRODUCED, never a failure):
#   (a) k1 filled - k1 empty > 3 SE (Fig. 4B: chromatin stiffens the
#       small-tension response);
#   (b) |k2 filled - k2 empty| <= 3 SE (Fig. 4B: similar large-tension
#       slopes);
#   (c) jump empty - jump filled > 3 SE (Fig. 4B/C: the strain jump of the
#       empty shell is absent in the filled one);
#   (d) rise of the n >= 2 modes, empty - filled > 3 SE (Fig. 4D).
# Spring constants in nN/um (a = 0.7 um, f0 = 5.9 pN: `shellbd units
# --kT-sim 1e-3`) beside the paper's isolated laminas (~0.1 nN/um small,
# ~1 nN/um large extension).
#
# Tiers (SHELLBD_VERIFY_TIER, verify/lib.sh):
#   fast  a quarter-size nucleus: N = 250 shell beads at the paper's bead
#         density (R = R_paper sqrt(250/1000)), N_p = 69 polymer beads (the
#         paper's polymer volume fraction: 552 (250/1000)^(3/2)), cross-links
#         and tethers in proportion (N_c = 7 / 5, N_s = 10, tether margin
#         2 R/7.1 = 1), 3 shells, 10 tensions, tau_zero 10, tau_sim 5,
#         window 10: about 2-3 CPU minutes in all.  Short runs: the
#         response measured is that of one short protocol, the same for
#         filled and empty shells, not the equilibrium one.
#   full  the paper's sizes (N = 1000, N_p = 552, 11 shells, tau_zero 1000,
#         tau_sim 7500, window 2500), both presets: hundreds of CPU hours;
#         --jobs ${SHELLBD_VERIFY_JOBS:-2}, work directory under
#         ${SHELLBD_VERIFY_WORK:-.} with --resume: rerun the same command to
#         continue after a stop.
# Reads $SHELLBD (the binary); last line "N passed, M failed".
set -u
SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}
. "$srcdir/verify/lib.sh"
verify_begin nucleus_fig4

jobs=${SHELLBD_VERIFY_JOBS:-2}
if [ "$verify_tier" = full ]; then
  work=${SHELLBD_VERIFY_WORK:-.}/nucleus_fig4.work
  mkdir -p "$work" || { echo "cannot create $work" >&2; exit 1; }
  resume=--resume
  shells=11
  forces=0,1,2,5,10,20,50,100,200,300,400,500,600
  stages="--tau-zero 1000 --tau-sim 7500 --window 2500"
else
  work=$(mktemp -d "${TMPDIR:-/tmp}/nucleus_fig4.XXXXXX") || exit 1
  trap 'rm -rf "$work"' EXIT
  resume=
  shells=3
  forces=0,0.25,0.5,1,2,4,8,16,32,60
  stages="--tau-zero 10 --tau-sim 5 --window 10"
fi
trap 'exit 1' HUP INT TERM
verify_info "tier $verify_tier: $shells shells, tensions $forces f0, $stages," \
  "kT 1e-3, --jobs $jobs, work directory $work"

# f0/a in nN/um at a = 0.7 um, f0 = 5.9 pN (kT_sim = 1e-3 for both presets:
# the issue's physical units, not the authors' kT_eff = 1 mapping).
unit=$("$SHELLBD" units --kT-sim 1e-3 | awk '/^stiffness_unit:/ { print $2 }')
case $unit in
  ''|*[!0-9.e-]*) echo "shellbd units: no stiffness_unit" >&2; exit 1 ;;
esac

# The value of column $2 in the first data row of CSV $1 whose column
# "direction" is up (the '#' header skipped), or "" when absent.
csv_value() {
  grep -v '^#' "$1" | awk -F, -v want="$2" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    (!("direction" in c) || $c["direction"] == "up") && (want in c) {
      print $c[want]; exit }'
}

# a - b and sqrt(sa^2 + sb^2), or "n/a" when a number is missing.
difference() { awk -v a="$1" -v b="$2" 'BEGIN {
  if (a == "" || b == "") print "n/a"; else printf "%.6g\n", a - b }'; }
combined() { awk -v a="$1" -v b="$2" 'BEGIN {
  if (a == "" || b == "") print "n/a"; else printf "%.6g\n", sqrt(a * a + b * b) }'; }
times3() { awk -v s="$1" 'BEGIN { if (s == "n/a" || s == "") print "n/a";
  else printf "%.6g\n", 3 * s }'; }
nn_um() { awk -v k="$1" -v u="$unit" 'BEGIN { if (k == "") print "n/a";
  else printf "%.3g\n", k * u }'; }

# The largest strain jump of `shellbd buckling` output $1: "size se", the
# paired SE over shells when printed.
jump_of() {
  awk '/largest strain jump:/ {
         for (i = 1; i <= NF; i++) {
           if ($i == "+-" && size == "") { size = $(i - 1); se = $(i + 1) }
           if ($i == "shells:" && $(i + 1) == "+-") { paired = $(i + 2); sub(/,$/, "", paired) }
         }
         if (paired != "") se = paired
         print size, se; exit }' "$1"
}

# The rise of the n >= 2 modes of buckling's modes table $1: the mean over
# n = 2..8 of F_n(largest tension) - F_n(0), and its SE from the per-row SEs
# (independent rows: sqrt(sum se^2) / 7).
rise_of() {
  grep -v '^#' "$1" | awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["direction"] == "up" { n++; for (m = 2; m <= 8; m++) {
        v = $c["F" m]; s = $c["F" m "_se"]
        if (n == 1) { v0[m] = v; s0[m] = s } last[m] = v; slast[m] = s } }
    END { if (n < 2) { print "n/a n/a"; exit }
      r = 0; q = 0
      for (m = 2; m <= 8; m++) { r += last[m] - v0[m]; q += slast[m]^2 + s0[m]^2 }
      printf "%.6g %.6g\n", r / 7, sqrt(q) / 7 }'
}

for preset in paper authors-code; do
  if [ "$preset" = paper ]; then R=7.1; nc=55; else R=7.0710678118654752; nc=41; fi
  if [ "$verify_tier" = full ]; then
    shell="--beads 1000 --radius $R --z 4"
    polymer=""
  else
    r=$(awk -v R="$R" 'BEGIN { printf "%.17g", R * 0.5 }')   # sqrt(250/1000)
    shell="--beads 250 --radius $r --z 4"
    polymer="--polymer-beads 69 --crosslinks $((nc / 8)) --tethers 10 --tether-margin 1"
  fi
  common="--preset $preset $shell --force $forces --shells $shells $stages \
    --kT 1e-3 --seed 1 --jobs $jobs --quiet $resume"
  ok=1
  for interior in empty filled; do
    extra=
    [ "$interior" = filled ] && extra="--nucleus $polymer"
    out="$work/$preset-$interior"
    t0=$(date +%s)
    # shellcheck disable=SC2086
    if ! verify_sweep $common $extra --workdir "$out.work" -o "$out.csv" \
         > "$out.sweep.log" 2>&1; then
      cat "$out.sweep.log"
      verify_report "nucleus-sweep-$preset-$interior" 12 correctness within \
        "$preset: the $interior study runs" "shellbd sweep" 0 "exit status" 0 \
        "exit 0 expected" failed - ""
      ok=0
      continue
    fi
    verify_info "$preset $interior: sweep done in $(( $(date +%s) - t0 )) s wall"
    if ! "$SHELLBD" fit "$out.csv" -o "$out-fit.csv" > "$out.fit.log" 2>&1; then
      verify_info "$preset $interior: fit refused: $(tail -n 1 "$out.fit.log")"
      : > "$out-fit.csv"
    fi
    "$SHELLBD" buckling "$out.csv" --per-shell "$out-shells.csv" \
      -o "$out-modes.csv" > "$out.buckling.log" 2>&1 \
      || verify_info "$preset $interior: buckling failed: $(tail -n 1 "$out.buckling.log")"
  done
  # The data behind the report's Fig. 4B, D (verify/report.sh): both
  # curves, their fits and modes tables, kept beside the results.  The
  # preset's old copies go first, so that a failed study leaves no stale
  # file to be drawn beside a fresh one.  The commands ran on names under
  # $work, which their provenance headers ("# command = ...") record: that
  # prefix is cut (literally, by index(): $work may hold regex characters)
  # so that what is kept names no path of this machine.
  if [ -n "${SHELLBD_VERIFY_DIR:-}" ]; then
    keep="$SHELLBD_VERIFY_DIR/nucleus_fig4.data"
    mkdir -p "$keep" || exit 1
    for interior in empty filled; do
      for table in "" -fit -modes; do
        name=$preset-$interior$table.csv
        rm -f "$keep/$name"
        # a refused fit leaves an empty file, a failed buckling none
        [ $ok = 1 ] && [ -s "$work/$name" ] || continue
        prefix="$work/" awk '{
            while ((i = index($0, ENVIRON["prefix"])) > 0)
              $0 = substr($0, 1, i - 1) substr($0, i + length(ENVIRON["prefix"]))
            print }' "$work/$name" > "$keep/$name.tmp" \
          && mv "$keep/$name.tmp" "$keep/$name" || exit 1
      done
    done
  fi
  [ $ok = 1 ] || continue
  e="$work/$preset-empty"
  f="$work/$preset-filled"
  k1e=$(csv_value "$e-fit.csv" k1); k1e_se=$(csv_value "$e-fit.csv" k1_se)
  k1f=$(csv_value "$f-fit.csv" k1); k1f_se=$(csv_value "$f-fit.csv" k1_se)
  k2e=$(csv_value "$e-fit.csv" k2); k2e_se=$(csv_value "$e-fit.csv" k2_se)
  k2f=$(csv_value "$f-fit.csv" k2); k2f_se=$(csv_value "$f-fit.csv" k2_se)
  verify_info "$preset: k1 empty ${k1e:-n/a} +- ${k1e_se:-n/a}, filled ${k1f:-n/a} +- ${k1f_se:-n/a} f0/a;" \
    "k2 empty ${k2e:-n/a} +- ${k2e_se:-n/a}, filled ${k2f:-n/a} +- ${k2f_se:-n/a} f0/a"
  verify_info "$preset: physical units (a = 0.7 um, f0 = 5.9 pN; 1 f0/a = $unit nN/um):" \
    "k1 empty $(nn_um "$k1e"), filled $(nn_um "$k1f") nN/um (isolated laminas ~0.1);" \
    "k2 empty $(nn_um "$k2e"), filled $(nn_um "$k2f") nN/um (isolated laminas ~1)"

  d=$(difference "$k1f" "$k1e"); s=$(combined "$k1f_se" "$k1e_se")
  verify_report "nucleus-k1-$preset" 12 replication above \
    "$preset: the filled shell's small-tension stiffness k1 is markedly higher than the empty shell's" \
    "shellbd fit (Eq. 3) of a sweep and a sweep --nucleus, same seeds; k1 filled - k1 empty" \
    0 "Fig. 4B (chromatin stiffens the small-tension response)" "$(times3 "$s")" \
    "3 SE of the difference; SE = sqrt(SE_filled^2 + SE_empty^2) from the fits' covariances (the paired shells' positive correlation ignored: conservative)" \
    "$d" "$s" "f0/a"

  d=$(difference "$k2f" "$k2e"); s=$(combined "$k2f_se" "$k2e_se")
  verify_report "nucleus-k2-$preset" 12 replication within \
    "$preset: the large-tension slopes k2 of filled and empty shells are similar" \
    "shellbd fit (Eq. 3); k2 filled - k2 empty" \
    0 "Fig. 4B (parallel curves at large tension)" "$(times3 "$s")" \
    "3 combined SE, sqrt(SE_filled^2 + SE_empty^2) from the fits" "$d" "$s" "f0/a"

  set -- $(jump_of "$e.buckling.log") ; je=${1:-}; je_se=${2:-}
  set -- $(jump_of "$f.buckling.log") ; jf=${1:-}; jf_se=${2:-}
  verify_info "$preset: largest strain jump empty ${je:-n/a} +- ${je_se:-n/a}, filled ${jf:-n/a} +- ${jf_se:-n/a}"
  d=$(difference "$je" "$jf"); s=$(combined "$je_se" "$jf_se")
  verify_report "nucleus-jump-$preset" 12 replication above \
    "$preset: the empty shell's strain jump is absent in the filled one" \
    "shellbd buckling --per-shell: the largest strain rise beyond the local trend; jump empty - jump filled" \
    0 "Fig. 4B, C" "$(times3 "$s")" \
    "3 SE of the difference; each jump's SE paired over shells (buckling), combined in quadrature" \
    "$d" "$s" ""

  set -- $(rise_of "$e-modes.csv"); re=${1:-}; re_se=${2:-}
  set -- $(rise_of "$f-modes.csv"); rf=${1:-}; rf_se=${2:-}
  [ "$re" = n/a ] && re=
  [ "$rf" = n/a ] && rf=
  verify_info "$preset: rise of F_2..F_8 (mean, largest tension - 0) empty ${re:-n/a} +- ${re_se:-n/a}," \
    "filled ${rf:-n/a} +- ${rf_se:-n/a} 1/a"
  d=$(difference "$re" "$rf"); s=$(combined "$re_se" "$rf_se")
  verify_report "nucleus-modes-$preset" 12 replication above \
    "$preset: the rise of the n >= 2 Fourier modes with tension is suppressed in the filled shell" \
    "shellbd buckling modes table: mean over n = 2..8 of F_n(F_max) - F_n(0); empty - filled" \
    0 "Fig. 4D" "$(times3 "$s")" \
    "3 SE of the difference; SEs of the ensemble means (shells) in quadrature over modes, tensions and studies" \
    "$d" "$s" "1/a"

done

verify_end
exit $?
