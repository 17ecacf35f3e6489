#!/bin/sh
# verify/nucleus_fig4.sh: Fig. 4 B-D of the paper, the filled shell (the
# nucleus: a cross-linked polymer tethered inside, docs/nucleus.md) against
# the empty shell of the same construction, under both presets
# (verification item 12).  For each preset:
#   1. `shellbd sweep` of the empty shells and `shellbd sweep --nucleus` of
#      the filled ones, same master seed: shell s of both studies is built
#      from the same seed (paired, docs/protocol.md);
#   2. `shellbd fit` (Eq. 3) of both curves: k1, k2 with their SEs;
#   3. `shellbd buckling` of both curves with the per-shell tables: the
#      largest strain jump (paired SE over shells) and the modes F_n (Eq. 8);
# The T = 0 reference of the same shells (k1 at T = 0, which is 0 for both
# interiors: the z = 4 shells are floppy) is verify/nucleus_t0.c.
# Claims (replication: REPRODUCED, NOT REPRODUCED or INCONCLUSIVE, never a
# failure), each with its margin fixed here before the data
# (verify/README.md, "Margins"):
#   (a) "markedly stiffens" (Fig. 4B): k1 filled / k1 empty >= 1.5;
#   (b) "similar slopes at large tension" (Fig. 4B): k2 filled / k2 empty in
#       [0.8, 1.2], +-20 % on a ratio of spring constants;
#   (c) the filled shell "does not display the jump" (Fig. 4B, C): its
#       detrended jump below 0.01, the smallest step Fig. 2C resolves
#       (Bonferroni interval over the intervals scanned, verify/jumps.awk);
#   (d) the rise of the n >= 2 modes "greatly suppressed" (Fig. 4D): the
#       filled shell's rise at most half the empty one's,
#       rise_filled - rise_empty / 2 <= 0.
# CIs: (a), (b) from a bootstrap over shells of both fits (`fit --bootstrap
# --replicates`, the same seed and shell count, so replicate r resamples
# the same shell numbers of both studies: paired), failed replicates
# counted at both ends, none below 5 shells (verify/bootstrap.awk); (d) a
# t interval, shells - 1 dof, the two SEs in quadrature.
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
  if [ -n "${SHELLBD_VERIFY_FAST_WORK:-}" ]; then
    # keep the fast tier's sweeps there, and use them when present
    work=$SHELLBD_VERIFY_FAST_WORK/nucleus_fig4.work
    mkdir -p "$work" || exit 1
  else
    work=$(mktemp -d "${TMPDIR:-/tmp}/nucleus_fig4.XXXXXX") || exit 1
    trap 'rm -rf "$work"' EXIT
  fi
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

# A stiffness in nN/um (f0/a times $unit), or "n/a".
nn_um() { awk -v k="$1" -v u="$unit" 'BEGIN { if (k == "") print "n/a";
  else printf "%.3g\n", k * u }'; }

# k1 or k2 of fit $2 over fit $3 (file stems), and the bootstrap percentile
# interval of the ratio from their replicates (replicate r of both resamples
# the same shell numbers): "ratio low high failures replicates", "none - -"
# when a fit was refused.
ratio_boot() {
  [ -s "$2-fit.csv" ] && [ -s "$3-fit.csv" ] || { echo "none - - 0 0"; return; }
  awk -F, -v q="$1" '
    FNR == 1 { file++; header = 0 }
    /^#/ { next }
    !header { delete c; for (i = 1; i <= NF; i++) c[$i] = i; header = 1; next }
    $c["direction"] != "up" { next }
    file == 1 { num = $c[q]; m1 = $c["shells"] } file == 2 { den = $c[q]; m2 = $c["shells"] }
    file == 3 { a[$c["replicate"]] = $c[q]; if ($c["replicate"] + 1 > B) B = $c["replicate"] + 1 }
    file == 4 { b[$c["replicate"]] = $c[q] }
    END {
      for (r = 0; r < B; r++)
        if (a[r] == "" || b[r] == "" || !(b[r] > 0)) fails++; else v[++good] = a[r] / b[r]
      for (i = 2; i <= good; i++) { t = v[i]; for (j = i - 1; j >= 1 && v[j] > t; j--) v[j + 1] = v[j]; v[j + 1] = t }
      kl = int(0.025 * B); if (kl < 0.025 * B) kl++; if (kl < 1) kl = 1
      kh = B + 1 - kl
      lo = kl - fails >= 1 ? sprintf("%.6g", v[kl - fails]) : "-"
      hi = kh <= good ? sprintf("%.6g", v[kh]) : "-"
      if (!(den > 0)) { print "none - - " fails + 0, B + 0; exit }
      if (m1 < 5 || m2 < 5) lo = hi = "-"   # as verify/bootstrap.awk: no CI below 5 shells
      printf "%.6g %s %s %d %d\n", num / den, lo, hi, fails, B }' \
    "$2-fit.csv" "$3-fit.csv" "$2-replicates.csv" "$3-replicates.csv"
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

# SHELLBD_VERIFY_PRESETS: a subset, to run one reading in a session
for preset in ${SHELLBD_VERIFY_PRESETS:-paper authors-code}; do
  if [ "$preset" = paper ]; then R=7.1; nc=55; else R=7.0710678118654752; nc=41; fi
  if [ "$verify_tier" = full ]; then
    shell="--beads 1000 --radius $R --z 4"
    polymer=""
  else
    r=$(awk -v R="$R" 'BEGIN { printf "%.17g", R * 0.5 }')   # sqrt(250/1000)
    shell="--beads 250 --radius $r --z 4"
    polymer="--polymer-beads 69 --crosslinks $((nc / 8)) --tethers 10 --tether-margin 1"
  fi
  # authors-code in the full tier: its finite-T stage in textbook time
  # (docs/protocol.md; SHELLBD_VERIFY_CODE_OPTS='' runs it at drag 1/kT)
  code_opts=""
  [ "$preset" = authors-code ] && [ "$verify_tier" = full ] \
    && code_opts=${SHELLBD_VERIFY_CODE_OPTS---textbook-time}
  common="--preset $preset $shell --force $forces --shells $shells $stages \
    --kT 1e-3 --seed 1 --jobs $jobs --quiet $resume $code_opts"
  ok=1
  for interior in empty filled; do
    extra=
    [ "$interior" = filled ] && extra="--nucleus $polymer"
    out="$work/$preset-$interior"
    t0=$(date +%s)
    # shellcheck disable=SC2086
    if [ -f "$out.csv" ] && [ -z "$resume" ]; then
      verify_info "$preset $interior: the kept sweep $out.csv"
    elif ! verify_sweep $common $extra --workdir "$out.work" -o "$out.csv" \
         > "$out.sweep.log" 2>&1; then
      cat "$out.sweep.log"
      verify_report "nucleus-sweep-$preset-$interior" 12 correctness within \
        "$preset: the $interior study runs" "shellbd sweep" 0 "exit status" 0 \
        "exit 0 expected" failed - ""
      ok=0
      continue
    fi
    verify_info "$preset $interior: sweep done in $(( $(date +%s) - t0 )) s wall"
    if ! "$SHELLBD" fit "$out.csv" --per-shell "$out-shells.csv" --bootstrap 1000 \
         --seed 20171 --replicates "$out-replicates.csv" -o "$out-fit.csv" > "$out.fit.log" 2>&1; then
      verify_info "$preset $interior: fit refused: $(tail -n 1 "$out.fit.log")"
      : > "$out-fit.csv"
      : > "$out-replicates.csv"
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

  for q in k1 k2; do
    if [ $q = k1 ]; then
      lo=1.5 hi=inf paper=- reason="'markedly stiffer' read as at least 1.5 times as stiff"
      claim="$preset: the filled shell's small-tension stiffness k1 is markedly higher than the empty shell's (k1 filled / k1 empty)"
      src="Fig. 4B (chromatin stiffens the small-tension response)"
    else
      lo=0.8 hi=1.2 paper=1 reason="+-20 % on a ratio of spring constants"
      claim="$preset: the large-tension slopes k2 of filled and empty shells are similar (k2 filled / k2 empty)"
      src="Fig. 4B (parallel curves at large tension)"
    fi
    set -- $(ratio_boot $q "$f" "$e")
    verify_replicate "nucleus-$q-$preset" 12 "$claim" \
      "shellbd fit (Eq. 3) of a sweep and a sweep --nucleus, same seeds; CI: bootstrap percentile over shells (paired), $4 of $5 replicates failed (counted at both ends)" \
      "$paper" "$src" "$lo" "$hi" "$reason" "$1" - "$2" "$3" ""
  done

  jf_line=$(verify_jumps "$f-shells.csv" | tail -n 1)
  je_line=$(verify_jumps "$e-shells.csv" | tail -n 1)
  verify_info "$preset: largest strain jump empty $(verify_field "$je_line" all_jump) +- $(verify_field "$je_line" all_jump_se)," \
    "filled $(verify_field "$jf_line" all_jump) +- $(verify_field "$jf_line" all_jump_se) (paired over shells)"
  J() { verify_field "$jf_line" "$1"; }
  verify_replicate "nucleus-jump-$preset" 12 \
    "$preset: the filled shell shows no strain jump (empty: $(verify_field "$je_line" all_jump) [$(verify_field "$je_line" all_jump_lo), $(verify_field "$je_line" all_jump_hi)])" \
    "verify/jumps.awk on the filled shells: the largest mean detrended jump over $(J intervals) intervals at F = $(J all_F_low)..$(J all_F_high), paired over $(J shells) shells; CI: Bonferroni over the intervals" \
    - "Fig. 4B, C" -inf 0.01 "below 0.01 in strain, the smallest step Fig. 2C resolves" \
    "$(J all_jump)" "$(J all_jump_se)" "$(J all_jump_lo)" "$(J all_jump_hi)" ""

  set -- $(rise_of "$e-modes.csv"); re=${1:-}; re_se=${2:-}
  set -- $(rise_of "$f-modes.csv"); rf=${1:-}; rf_se=${2:-}
  [ "$re" = n/a ] && re=
  [ "$rf" = n/a ] && rf=
  verify_info "$preset: rise of F_2..F_8 (mean, largest tension - 0) empty ${re:-n/a} +- ${re_se:-n/a}," \
    "filled ${rf:-n/a} +- ${rf_se:-n/a} 1/a"
  set -- $(awk -v a="$rf" -v sa="$rf_se" -v b="$re" -v sb="$re_se" 'BEGIN {
    if (a == "" || b == "" || sa == "" || sb == "") { print "none -"; exit }
    printf "%.6g %.4g\n", a - b / 2, sqrt(sa * sa + sb * sb / 4) }')
  d=$1 dse=$2
  if [ "$d" = none ]; then set -- - -; else set -- $(verify_t_interval "$d" "$dse" $((shells - 1))); fi
  verify_replicate "nucleus-modes-$preset" 12 \
    "$preset: the rise of the n >= 2 Fourier modes with tension is greatly suppressed in the filled shell (rise filled - rise empty / 2)" \
    "shellbd buckling modes table: mean over n = 2..8 of F_n(F_max) - F_n(0); CI: t, $((shells - 1)) dof, SEs of the ensemble means in quadrature" \
    - "Fig. 4D" -inf 0 "'greatly suppressed' read as at most half the empty shell's rise" \
    "$d" "$dse" "$1" "$2" "1/a"
done

verify_end
exit $?
