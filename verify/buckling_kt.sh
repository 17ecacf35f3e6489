#!/bin/sh
# verify/buckling_kt.sh: Fig. 2 C, the strain jump at several temperatures
# (issue 7, check 11; replication: REPRODUCED or NOT REPRODUCED, never a
# failure of the build).
#
# The paper (Results, Fig. 2 C): "the tension-strain curve exhibits a
# signature of the buckling transition, with a jump in strain that
# increases with increasing temperature (kT = 0, 1e-3, 1e-2, 1e-1, 1)";
# "for low temperatures the curve is relatively smooth, but for higher
# temperatures the jump in the tension-strain curve is ~20 % in strain".
# One `shellbd sweep` of one shell size over those kT (kT = 0 is Euler
# without noise, the paper's "no Langevin noise"), then `shellbd buckling`
# on every kT's curve: the largest strain jump beyond the local trend of
# its neighbours, with its SE paired over shells (the same shells at every
# tension; docs/analysis.md).  Two claims:
#   a. the jump grows with kT: J(kT_max) - J(kT_min) > 3 SE, the SE of the
#      difference from the two paired SEs in quadrature (the curves of
#      different kT are independent ensembles: their seeds derive from the
#      point, kT included).  The same 3 SE as paper_claims.sh's jump, and
#      as weak: each J is the largest of the curve's 15 inner intervals and
#      its SE is estimated from M shells, so with no jump at all J(kT_max)
#      exceeds 3 of its SE with probability up to 15 P(t_{M-1} > 3) (a
#      union bound): ~10 % with the full tier's 11 shells, and no useful
#      bound with the fast tier's 3 (P(t_2 > 3) = 4.8 %).  The INFO lines
#      print every kT's jump and tension, to be read beside the verdict;
#   b. at kT = 1 the jump is ~20 % in strain: |J(1) - 0.2| <= 0.05 + 2 SE,
#      0.05 the half-width of the paper's one-figure "20 %" and 2 SE the
#      95 % normal interval of ours.
# Under the authors-code preset (full tier) the kT flag sets the mobility,
# not the sampled temperature (kT_eff = 1 at every flag; docs/model.md), so
# claim a. there asks whether a time scale, not a temperature, makes the
# jump; kT = 0 has no meaning under it (no motion) and is left out.
# Tiers.  fast (make check): R = 4 (N = 320), 3 shells, tau_build 10,
# tau_zero 2, tau_sim 5, window 10, paper preset (the protocol of
# paper_claims.sh's fast tier, whose kT = 1e-3 curve at R = 4 this one
# repeats bit for bit) -- about 4 CPU minutes, most of it at kT = 1.
# full (make verify): N = 250 (sigma = 20), 11 shells, the Methods' stages
# (tau_build 100, tau_zero 1000, tau_sim 7500, window 2500), both presets:
# 18 tensions x 11 shells x 9 (preset, kT) points = 1782 tasks of
# 2.2e7 steps at N = 250, about 190 CPU hours at ~70 ns per bead-step, more
# at kT = 1 (neighbour rebuilds); SHELLBD_VERIFY_TAU_SIM and
# SHELLBD_VERIFY_WINDOW shorten it.  The sweeps resume from their work
# directories.
# Word splitting of $(...) into set -- and of option strings is deliberate.
# shellcheck disable=SC2046,SC2086
SHELLBD=${SHELLBD:-./shellbd}
# shellcheck source=verify/lib.sh
. "${srcdir:-.}/verify/lib.sh"
verify_begin buckling_kt

verify_scratch
forces=0,1,2,3,4,6,8,10,13,16,20,25,30,40,50,60,80,100
if [ "$verify_tier" = full ]; then
  work=${SHELLBD_VERIFY_WORK:-.}/buckling_kt
  size="--beads 250 --radius $(awk 'BEGIN { printf "%.17g", sqrt(250 / 20) }')"
  presets="paper authors-code"
  protocol="--shells 11 --tau-build 100 --tau-zero 1000 --tau-sim ${SHELLBD_VERIFY_TAU_SIM:-7500} --window ${SHELLBD_VERIFY_WINDOW:-2500}"
else
  work=$tmp
  size="--radius 4 --density 20"
  presets=paper
  protocol="--shells 3 --tau-build 10 --tau-zero 2 --tau-sim 5 --window 10"
fi
verify_enter_work "$work"

for preset in $presets; do
  if [ "$preset" = paper ]; then temps=0,1e-3,1e-2,1e-1,1; else temps=1e-3,1e-2,1e-1,1; fi
  curve=kT-$preset.csv
  method="sweep $size --force 0..100 (18) --kT $temps --preset $preset $protocol; buckling --per-shell"
  if [ ! -f "$curve" ]; then
    resume=""
    [ -d "$curve.work" ] && resume=--resume
    verify_sweep $size --force $forces --kT $temps --preset $preset $protocol \
      --jobs ${SHELLBD_VERIFY_JOBS:-2} --quiet $resume -o "$curve" > "$tmp/out" 2> "$tmp/err" \
      || verify_die "sweep ($preset)"
  fi
  "$SHELLBD" buckling "$curve" --per-shell "${curve%.csv}-shells.csv" -o "$tmp/modes.csv" \
    > "$tmp/buckling.out" 2> "$tmp/err" || verify_die "buckling ($preset)"
  # One line per branch (one kT each): kT, the jump beyond the trend, its
  # paired SE, the raw step and the interval, from `buckling`'s text:
  #   N=... kT=0.001 paper up: ...
  #     largest strain jump: F = 4..6 f0 (at 5): +0.01 +- 0.029 beyond the
  #     local trend (0.36 SE; step +0.019) [paired over shells: +- 0.0046, 2.31 SE]
  awk '/^N=/ { for (i = 1; i <= NF; i++) if ($i ~ /^kT=/) kT = substr($i, 4) }
    /largest strain jump/ {
      range = jump = step = se = ""   # nothing carried over from a branch before
      for (i = 1; i <= NF; i++) {
        if ($i == "F" && $(i + 1) == "=") range = $(i + 2)
        if ($i == "beyond") jump = $(i - 3)
        if ($i == "step") { step = $(i + 1); sub(/\)$/, "", step) }
        if ($i == "shells:") { se = $(i + 2); sub(/,$/, "", se) }
      }
      if (jump == "" || se == "") { print "unparsed"; exit }
      printf "%s %.6g %s %.6g %s\n", kT, jump, se, step, range }' "$tmp/buckling.out" \
    | sort -g > "$tmp/jumps"
  grep -q unparsed "$tmp/jumps" && verify_die "buckling ($preset): a jump without its paired SE"
  [ "$(wc -l < "$tmp/jumps")" -ge 2 ] || verify_die "buckling ($preset): fewer than two kT branches with a jump"
  while read -r kT jump se step range; do
    verify_info "$preset, kT = $kT: largest jump $jump +- $se (paired) beyond the trend at F = $range f0 (raw step $step)"
  done < "$tmp/jumps"

  # a. the jump grows with kT: the highest against the lowest temperature
  set -- $(awk 'NR == 1 { lo = $1; jl = $2; sl = $3 } { hi = $1; jh = $2; sh = $3 }
    END { printf "%s %s %.6g %.3g\n", lo, hi, jh - jl, sqrt(sl * sl + sh * sh) }' "$tmp/jumps")
  verify_report "jump-grows-with-kT-$preset" 11 replication above \
    "the strain jump grows with temperature: larger at kT = $2 than at kT = $1 ($preset preset)" "$method" \
    0 "Fig. 2 C; Results" "$(awk -v s="$4" 'BEGIN { printf "%.3g", 3 * s }')" \
    "3 SE of the difference; each jump's SE paired over shells, combined in quadrature" "$3" "$4" ""

  # b. at kT = 1 the jump is ~20 % in strain
  set -- $(awk '$1 + 0 == 1 { print $2, $3 }' "$tmp/jumps")
  if [ $# -eq 2 ]; then
    verify_report "jump-20pc-kT1-$preset" 11 replication within \
      "at kT = 1 the strain jump is ~20 % in strain ($preset preset)" "$method" \
      0.2 "Results (Fig. 2 C, purple)" "$(awk -v s="$2" 'BEGIN { printf "%.3g", 0.05 + 2 * s }')" \
      "0.05, the half-width of the paper's one-figure 20 %, plus 2 SE (95 %) of ours" "$1" "$2" ""
  fi
done
# The curves behind the report's Fig. 2 C (verify/report.sh).
if [ -n "${SHELLBD_VERIFY_DIR:-}" ]; then
  keep="$SHELLBD_VERIFY_DIR/buckling_kt.data"
  mkdir -p "$keep" || exit 1
  for preset in $presets; do
    cp "kT-$preset.csv" "kT-$preset-shells.csv" "$keep/" || exit 1
  done
fi
verify_end
exit $?
