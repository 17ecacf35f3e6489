#!/bin/sh
# verify/paper_claims.sh: the paper's quantitative claims on the empty shell
# (verification items 7-11 and 14), each a replication check: REPRODUCED or NOT
# REPRODUCED with both numbers, never a failure of the build.
#
# One sweep (the Methods' protocol, `shellbd sweep`) over R at sigma = N /
# R^2 = 20, then `shellbd fit` (Eq. 3 on every R), `shellbd scaling` (the
# power laws of Fig. 1 B-D) and `shellbd buckling` (Fig. 2):
#   7.  k1 / (sigma sqrt(k_bond)) ~ R^-1 (Eq. 6);
#   8.  k2 / k_bond ~ R^-0.25 (Eq. 7);
#   9.  l1, l2 ~ R (Fig. 1 B) and l2 / l1 ~ 4;
#   10. f_n(0) ~ n^-1 for n = 2..8 (Results, "zero-tension amplitudes");
#   11. a significant strain jump (Fig. 2 C), with L_perp (Fig. 2 B) and F_0
#       dropping and the modes n >= 2 rising at it (Fig. 2 D);
#   14. the full tier repeats the sweep under the authors-code preset.
# Verdicts (verify/README.md, "Margins"): each claim has a margin fixed
# here before any data, and is REPRODUCED when our 95 % CI lies inside it,
# NOT REPRODUCED when the CI lies wholly outside, INCONCLUSIVE otherwise.
#   exponents (Eqs. 6, 7, l1, l2, f_n(0)): the paper's +- 0.15, which
#     separates Eq. 7's -0.25 from both 0 and -0.5;
#   l2 / l1 ~ 4 (Fig. 1B): 4 +- 20 % = [3.2, 4.8], a ratio read off a figure;
#   the strain jump (Fig. 2C): a detrended step of at least 0.01 in strain,
#     the smallest step Fig. 2C's scale resolves;
#   at the jump L_perp and F_0 drop, F_2..F_8 rise (Fig. 2B, D): the sign
#     (a CI wholly below, resp. above, 0).
# CIs: the power laws and l2/l1 = 4 k2^2 / (k1 + k2)^2 (Eqs. 4-5, which
# carries the covariance of k1 and k2) from a bootstrap over shells (`fit
# --bootstrap --replicates`, verify/bootstrap.awk: OLS of ln y on ln R, a
# failed replicate counted at both ends), f_n(0) likewise over the shells'
# F = 0 amplitudes; the jump with a Bonferroni interval over the intervals
# scanned, and the changes at it located on the even shells and measured on
# the odd ones (verify/jumps.awk), so that no test picks its own interval.
# Tiers.  fast (make check): R = 2, 2.8, 3.2, 4 (N = 80, 157, 205, 320),
# 3 shells, tau_build 10, tau_zero 2, tau_sim 5, window 10 — a smoke test
# of the whole chain: with 3 shells and tiny shells its verdicts are
# mostly INCONCLUSIVE, which is honest.  Four radii, because `fit` refuses
# the R = 2.8 curve of these short runs (its F1* lies beyond the
# tensions) and a power law needs three fitted radii; the seeds derive from
# each point's parameters, so adding R = 3.2 left the other radii's curves
# unchanged.  full (make verify): the paper's scale, 5 radii at sigma = 20,
# N = 250, 500, 1000, 1500, 2000, 11 shells, tau_build 100, tau_zero 1000,
# tau_sim 7500, window 2500, both presets; SHELLBD_VERIFY_TAU_SIM and
# SHELLBD_VERIFY_WINDOW shorten it (the cost estimate is in
# verify/README.md).  The sweep resumes from its work directory.
SHELLBD=${SHELLBD:-./shellbd}
. "${srcdir:-.}/verify/lib.sh"
verify_begin paper_claims

verify_scratch
forces=0,1,2,3,4,6,8,10,13,16,20,25,30,40,50,60,80,100
if [ "$verify_tier" = full ]; then
  work=${SHELLBD_VERIFY_WORK:-.}/paper_claims
  radii=3.5355339059327378,5,7.0710678118654755,8.6602540378443873,10
  # SHELLBD_VERIFY_PRESETS: a subset, to run one reading in a session
  presets=${SHELLBD_VERIFY_PRESETS:-paper authors-code}
  boot=2000
  protocol="--shells 11 --tau-build 100 --tau-zero 1000 --tau-sim ${SHELLBD_VERIFY_TAU_SIM:-7500} --window ${SHELLBD_VERIFY_WINDOW:-2500}"
else
  # SHELLBD_VERIFY_FAST_WORK: keep the fast tier's sweeps there (to study
  # them, or to analyse them again without running them again)
  work=${SHELLBD_VERIFY_FAST_WORK:-$tmp}
  radii=2,2.8,3.2,4
  presets=paper
  boot=1000
  protocol="--shells 3 --tau-build 10 --tau-zero 2 --tau-sim 5 --window 10"
fi
verify_enter_work "$work"

for preset in $presets; do
  curve=curve-$preset.csv
  method="sweep --radius $radii --density 20 --force 0..100 (18) --kT 1e-3 --preset $preset $protocol"
  [ "$preset" = authors-code ] && method="$method ${SHELLBD_VERIFY_CODE_OPTS---textbook-time}"
  if [ ! -f "$curve" ]; then
    resume=""
    [ -d "$curve.work" ] && resume=--resume
    # authors-code in the full tier: its finite-T stage in textbook time
    # (docs/protocol.md; SHELLBD_VERIFY_CODE_OPTS='' runs it at drag 1/kT)
    code_opts=""
    [ "$preset" = authors-code ] && code_opts=${SHELLBD_VERIFY_CODE_OPTS---textbook-time}
    # shellcheck disable=SC2086 # option lists: split on purpose
    verify_sweep --radius $radii --density 20 --force $forces --kT 1e-3 \
      --preset $preset $protocol $code_opts --jobs ${SHELLBD_VERIFY_JOBS:-2} --quiet $resume \
      -o "$curve" > "$tmp/out" 2> "$tmp/err" || verify_die "sweep ($preset)"
  fi
  "$SHELLBD" fit "$curve" --skip-refused --per-shell "${curve%.csv}-shells.csv" \
    --bootstrap $boot --seed 20171 --replicates "replicates-$preset.csv" \
    -o "fits-$preset.csv" > "$tmp/fit.out" 2> "$tmp/err" || verify_die "fit ($preset)"
  cat "$tmp/err"
  nfits=$(grep -v '^#' "fits-$preset.csv" | awk 'END { print NR - 1 }')
  verify_info "$preset: Eq. 3 fitted on $nfits of the radii $radii"
  # the weighted fit of `shellbd scaling`, for comparison only
  if [ "$nfits" -ge 3 ] && "$SHELLBD" scaling "fits-$preset.csv" -o "$tmp/scaling.csv" \
       > "$tmp/out" 2> "$tmp/err"; then
    verify_info "$preset: shellbd scaling (weighted, chi2/dof-scaled t interval): $(grep -v '^#' "$tmp/scaling.csv" | awk -F, 'NR > 1 { printf "%s%s %.3g [%.3g, %.3g]", sep, $1, $3, $5, $6; sep = "; " }')"
  fi

  # 7, 8, 9: the power laws, and l2 / l1, from the bootstrap over shells
  for law in "k1_scaled 7 -1 -1.15 -0.85 Eq._6:_k1/(sigma_sqrt(kbond))_~_R^-1 Eq._6 exponent" \
             "k2_scaled 8 -0.25 -0.4 -0.1 Eq._7:_k2/kbond_~_R^-0.25 Eq._7 exponent" \
             "l1 9 1 0.85 1.15 Fig._1B:_l1_~_R Fig._1B exponent" \
             "l2 9 1 0.85 1.15 Fig._1B:_l2_~_R Fig._1B exponent" \
             "l2_over_l1 9 4 3.2 4.8 l2_/_l1_~_4_(4_k2^2/(k1_+_k2)^2,_Eqs._4-5,_mean_over_radii) Fig._1B ratio"; do
    set -- $law
    q=$1 item=$2 paper=$3 lo=$4 hi=$5 claim=$(echo "$6" | tr _ ' ') src=$(echo "$7" | tr _ ' ') what=$8
    boot_out=$(awk -v quantity="$q" -f "$srcdir/verify/bootstrap.awk" "fits-$preset.csv" "replicates-$preset.csv") \
      || verify_die "bootstrap of $q ($preset)"
    set -- $boot_out
    if [ "$what" = exponent ]; then
      id="$q-exponent-$preset"
      reason="+-0.15 on every exponent: separates Eq. 7's -0.25 from both 0 and -0.5"
    else
      id="l2-over-l1-$preset"
      reason="+-20 %: a ratio read off Fig. 1B"
    fi
    verify_replicate "$id" $item "$claim ($preset preset)" \
      "$method; fit --bootstrap $boot; $what over $6 radii by OLS on logs; CI: bootstrap percentile over shells, $4 of $5 replicates failed (counted at both ends)" \
      "$paper" "$src" "$lo" "$hi" "$reason" "$1" - "$2" "$3" ""
  done

  # 10: f_n(0) ~ n^-1, n = 2..8, at F = 0, the exponent averaged over radii
  boot_out=$(awk -v mode=modes -v replicates=$boot -v seed=20171 -f "$srcdir/verify/bootstrap.awk" "${curve%.csv}-shells.csv") \
    || verify_die "bootstrap of f_n(0) ($preset)"
  set -- $boot_out
  verify_replicate "mode-exponent-$preset" 10 \
    "zero-tension Fourier amplitudes f_n(0) ~ n^-1, n = 2..8 ($preset preset)" \
    "$method; OLS of ln f_n on ln n of the shells' mean f_n(0), averaged over $6 radii; CI: bootstrap percentile over shells ($5 replicates)" \
    -1 "Results, Fig. 2" -1.15 -0.85 "+-0.15 on every exponent" "$1" - "$2" "$3" ""

  # 11: the strain jump of the largest radius, tested on the per-shell strains
  jumps=$(verify_jumps "${curve%.csv}-shells.csv" | tail -n 1) || verify_die "jumps ($preset)"
  verify_info "$preset: jumps of the largest radius: $jumps"
  J() { verify_field "$jumps" "$1"; }
  m=$(J intervals) S=$(J shells)
  verify_replicate "strain-jump-$preset" 11 \
    "a strain jump at moderate tension beyond the local trend, largest shell ($preset preset; raw step $(J all_raw) [$(J all_raw_lo), $(J all_raw_hi)])" \
    "$method; verify/jumps.awk: largest mean detrended jump over $m intervals at F = $(J all_F_low)..$(J all_F_high), paired over $S shells; CI: Bonferroni over the $m intervals (t at 1 - 0.05/$m)" \
    - "Fig. 2 C" 0.01 inf "at least 0.01 in strain, the smallest step Fig. 2C's scale resolves" \
    "$(J all_jump)" "$(J all_jump_se)" "$(J all_jump_lo)" "$(J all_jump_hi)" ""
  split="located on the even shells at F = $(J split_F_low)..$(J split_F_high), measured on the $(J B) odd shells; CI: t, $(( $(J B) - 1 )) dof"
  verify_replicate "transverse-drop-$preset" 11 \
    "L_perp drops at the strain jump of the largest shell ($preset preset)" "$method; $split" \
    - "Fig. 2 B" -inf 0 "the sign: a drop" \
    "$(J split_Lperp)" "$(J split_Lperp_se)" "$(J split_Lperp_lo)" "$(J split_Lperp_hi)" a
  verify_replicate "F0-drop-$preset" 11 \
    "the normalised mode F_0 drops at the strain jump of the largest shell ($preset preset)" "$method; $split" \
    - "Fig. 2 D; Results" -inf 0 "the sign: a drop" \
    "$(J split_F0)" "$(J split_F0_se)" "$(J split_F0_lo)" "$(J split_F0_hi)" 1/a
  verify_replicate "modes-rise-$preset" 11 \
    "the modes n >= 2 rise at the strain jump of the largest shell: sum of the changes of F_2..F_8 ($preset preset)" "$method; $split" \
    - "Fig. 2 D; Results" 0 inf "the sign: a rise" \
    "$(J split_rise)" "$(J split_rise_se)" "$(J split_rise_lo)" "$(J split_rise_hi)" 1/a
done
# The data behind the report's figures (verify/report.sh): the curves, the
# per-shell tables and the fits, kept beside the results.
if [ -n "${SHELLBD_VERIFY_DIR:-}" ]; then
  keep="$SHELLBD_VERIFY_DIR/paper_claims.data"
  mkdir -p "$keep" || exit 1
  for preset in $presets; do
    cp "curve-$preset.csv" "curve-$preset-shells.csv" "fits-$preset.csv" \
       "replicates-$preset.csv" "$keep/" || exit 1
  done
fi
verify_end
exit $?
