#!/bin/sh
# verify/buckling_kt.sh: Fig. 2 C, the strain jump at several temperatures
# (verification item 11; replication: REPRODUCED, NOT REPRODUCED or
# INCONCLUSIVE, never a failure of the build).
#
# The paper (Results, Fig. 2 C): "the tension-strain curve exhibits a
# signature of the buckling transition, with a jump in strain that
# increases with increasing temperature (kT = 0, 1e-3, 1e-2, 1e-1, 1)";
# "for low temperatures the curve is relatively smooth, but for higher
# temperatures the jump in the tension-strain curve is ~20 % in strain".
# One `shellbd sweep` of one shell size over those kT (kT = 0 is Euler
# without noise, the paper's "no Langevin noise"), then `shellbd buckling`
# on every kT's curve: the largest strain jump beyond the local trend of
# its neighbours (shellbd/buckling.h), tested on the per-shell strains by
# verify/jumps.awk: the interval located on the even-numbered shells and
# the step measured on the odd-numbered ones, so that no estimate picks its
# own interval (the largest of 15 intervals tested on the same shells has
# up to 72 % false positives at 3 SE with 3 shells).  Margins, fixed here
# before the data (verify/README.md, "Margins"):
#   a. the jump grows with kT: J(kT_max) - J(kT_min) of the detrended jumps
#      at least 0.05, a quarter of the 20 % that separates "relatively
#      smooth" from the hot curves; CI: t with the smaller half's dof, the
#      two SEs in quadrature (the kT are independent ensembles: their seeds
#      derive from the point, kT included);
#   b. at kT = 1 the jump is ~20 % in strain, on the paper's definition,
#      the raw step e_{i+1} - e_i at the jump: 0.20 +- 0.05, the rounding of
#      a one-figure "20 %"; the detrended jump is printed beside it.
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
  # SHELLBD_VERIFY_PRESETS: a subset, to run one reading in a session
  presets=${SHELLBD_VERIFY_PRESETS:-paper authors-code}
  protocol="--shells 11 --tau-build 100 --tau-zero 1000 --tau-sim ${SHELLBD_VERIFY_TAU_SIM:-7500} --window ${SHELLBD_VERIFY_WINDOW:-2500}"
else
  # SHELLBD_VERIFY_FAST_WORK: keep the fast tier's sweeps there
  work=${SHELLBD_VERIFY_FAST_WORK:-$tmp}
  size="--radius 4 --density 20"
  presets=paper
  protocol="--shells 3 --tau-build 10 --tau-zero 2 --tau-sim 5 --window 10"
fi
verify_enter_work "$work"

for preset in $presets; do
  if [ "$preset" = paper ]; then temps=0,1e-3,1e-2,1e-1,1; else temps=1e-3,1e-2,1e-1,1; fi
  curve=kT-$preset.csv
  method="sweep $size --force 0..100 (18) --kT $temps --preset $preset $protocol; buckling --per-shell"
  [ "$preset" = authors-code ] && method="$method; ${SHELLBD_VERIFY_CODE_OPTS---textbook-time}"
  if [ ! -f "$curve" ]; then
    resume=""
    [ -d "$curve.work" ] && resume=--resume
    # authors-code: its finite-T stages in textbook time (docs/protocol.md;
    # SHELLBD_VERIFY_CODE_OPTS='' runs them at drag 1/kT)
    code_opts=""
    [ "$preset" = authors-code ] && code_opts=${SHELLBD_VERIFY_CODE_OPTS---textbook-time}
    # shellcheck disable=SC2086 # option lists: split on purpose
    verify_sweep $size --force $forces --kT $temps --preset $preset $protocol $code_opts \
      --jobs ${SHELLBD_VERIFY_JOBS:-2} --quiet $resume -o "$curve" > "$tmp/out" 2> "$tmp/err" \
      || verify_die "sweep ($preset)"
  fi
  verify_jumps "${curve%.csv}-shells.csv" > "$tmp/jumps" || verify_die "jumps ($preset)"
  [ "$(wc -l < "$tmp/jumps")" -ge 2 ] || verify_die "jumps ($preset): fewer than two kT branches"
  # kT of each line (branch=beads/radius/kT/preset/direction), lowest first
  awk '{ split($1, k, "/"); print k[3], $0 }' "$tmp/jumps" | sort -g > "$tmp/bykT"
  while read -r kT line; do
    J() { verify_field "$line" "$1"; }
    verify_info "$preset, kT = $kT: split (even shells locate F = $(J split_F_low)..$(J split_F_high), odd shells measure): detrended $(J split_jump) +- $(J split_jump_se), raw $(J split_raw) +- $(J split_raw_se); all shells: largest detrended $(J all_jump) +- $(J all_jump_se) at F = $(J all_F_low)..$(J all_F_high) (raw $(J all_raw))"
  done < "$tmp/bykT"
  lowline=$(head -n 1 "$tmp/bykT") highline=$(tail -n 1 "$tmp/bykT")
  kTlo=${lowline%% *} kThi=${highline%% *}
  lowline=${lowline#* } highline=${highline#* }

  # a. the jump grows with kT: the highest against the lowest temperature
  set -- $(awk -v a="$(verify_field "$highline" split_jump)" -v sa="$(verify_field "$highline" split_jump_se)" \
                -v b="$(verify_field "$lowline" split_jump)" -v sb="$(verify_field "$lowline" split_jump_se)" \
                -v na="$(verify_field "$highline" B)" -v nb="$(verify_field "$lowline" B)" '
    BEGIN { if (a == "-" || b == "-") { print "- - 0"; exit }
            if (sa == "-" || sb == "-") { printf "%.6g - 0\n", a - b; exit }
            n = (na < nb ? na : nb) - 1; printf "%.6g %.4g %d\n", a - b, sqrt(sa * sa + sb * sb), n }')
  d=$1 dse=$2 ddof=$3
  if [ "$ddof" -ge 1 ]; then set -- $(verify_t_interval "$d" "$dse" "$ddof"); else set -- - -; fi
  verify_replicate "jump-grows-with-kT-$preset" 11 \
    "the strain jump grows with temperature: larger at kT = $kThi than at kT = $kTlo ($preset preset)" \
    "$method; verify/jumps.awk split (located on the even shells, measured on the odd ones); CI: t, $ddof dof, SEs in quadrature" \
    - "Fig. 2 C; Results" 0.05 inf "at least 0.05 larger: a quarter of the 20 % between 'relatively smooth' and the hot curves" \
    "$d" "$dse" "$1" "$2" ""

  # b. at kT = 1 the jump is ~20 % in strain (the raw step)
  line=$(awk '$1 + 0 == 1 { sub(/^[^ ]* /, ""); print }' "$tmp/bykT")
  if [ -n "$line" ]; then
    J() { verify_field "$line" "$1"; }
    verify_replicate "jump-20pc-kT1-$preset" 11 \
      "at kT = 1 the strain jump is ~20 % in strain, the raw step at the jump (detrended: $(J split_jump) +- $(J split_jump_se)) ($preset preset)" \
      "$method; verify/jumps.awk split: located on the even shells at F = $(J split_F_low)..$(J split_F_high), the raw step of the $(J B) odd shells; CI: t, $(( $(J B) - 1 )) dof" \
      0.2 "Results (Fig. 2 C, purple)" 0.15 0.25 "0.20 +- 0.05, the rounding of a one-figure 20 %" \
      "$(J split_raw)" "$(J split_raw_se)" "$(J split_raw_lo)" "$(J split_raw_hi)" ""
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
