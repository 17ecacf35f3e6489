#!/bin/sh
# verify/paper_claims.sh: the paper's quantitative claims on the empty shell
# (issue 7, checks 7-11 and 14), each a replication check: REPRODUCED or NOT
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
# Tolerances: an exponent is reproduced when the paper's value lies inside
# the 95% t interval of the fitted one (`shellbd scaling`: weighted least
# squares of ln y on ln R, covariance scaled by chi^2/dof, points - 2 dof),
# so the tolerance is the interval's half-width; l2/l1 and the mode exponent
# within 2 SE (95% normal); the jump must exceed 3 SE (`shellbd buckling`,
# paired over shells).
# Tiers.  fast (make check): R = 2, 2.8, 3.2, 4 (N = 80, 157, 205, 320),
# 3 shells, tau_build 10, tau_zero 2, tau_sim 5, window 10 — a smoke test
# of the whole chain whose verdicts are those of tiny shells and short
# runs, not of the paper's.  Four radii, because `fit` refuses the R = 2.8
# curve of these short runs (its F1* lies beyond the tensions) and a power
# law needs three fitted radii; the seeds derive from each point's
# parameters, so adding R = 3.2 left the other radii's curves unchanged.  full (make verify): the paper's scale, R = 5, 7.07, 10
# (N = 500, 1000, 2000), 11 shells, tau_build 100, tau_zero 1000, tau_sim
# 7500, window 2500, both presets; SHELLBD_VERIFY_TAU_SIM and
# SHELLBD_VERIFY_WINDOW shorten it (the cost estimate is in
# verify/README.md).  The sweep resumes from its work directory.
SHELLBD=${SHELLBD:-./shellbd}
. "${srcdir:-.}/verify/lib.sh"
verify_begin paper_claims

verify_scratch
forces=0,1,2,3,4,6,8,10,13,16,20,25,30,40,50,60,80,100
if [ "$verify_tier" = full ]; then
  work=${SHELLBD_VERIFY_WORK:-.}/paper_claims
  radii=5,7.0710678118654755,10
  presets="paper authors-code"
  protocol="--shells 11 --tau-build 100 --tau-zero 1000 --tau-sim ${SHELLBD_VERIFY_TAU_SIM:-7500} --window ${SHELLBD_VERIFY_WINDOW:-2500}"
else
  work=$tmp
  radii=2,2.8,3.2,4
  presets=paper
  protocol="--shells 3 --tau-build 10 --tau-zero 2 --tau-sim 5 --window 10"
fi
verify_enter_work "$work"

for preset in $presets; do
  curve=curve-$preset.csv
  method="sweep --radius $radii --density 20 --force 0..100 (18) --kT 1e-3 --preset $preset $protocol"
  if [ ! -f "$curve" ]; then
    resume=""
    [ -d "$curve.work" ] && resume=--resume
    verify_sweep --radius $radii --density 20 --force $forces --kT 1e-3 \
      --preset $preset $protocol --jobs ${SHELLBD_VERIFY_JOBS:-2} --quiet $resume \
      -o "$curve" > "$tmp/out" 2> "$tmp/err" || verify_die "sweep ($preset)"
  fi
  "$SHELLBD" fit "$curve" --skip-refused -o "fits-$preset.csv" > "$tmp/fit.out" 2> "$tmp/err" \
    || verify_die "fit ($preset)"
  cat "$tmp/err"
  nfits=$(grep -v '^#' "fits-$preset.csv" | awk 'END { print NR - 1 }')
  verify_info "$preset: Eq. 3 fitted on $nfits of the radii $radii"

  # 7, 8, 9: the power laws (rows of scaling.csv: quantity, points,
  # exponent, exponent_se, ci_low, ci_high, ...)
  if [ "$nfits" -ge 3 ] && "$SHELLBD" scaling "fits-$preset.csv" -o "$tmp/scaling.csv" \
       > "$tmp/out" 2> "$tmp/err"; then
    for law in "k1_scaled 7 -1 Eq._6:_k1/(sigma_sqrt(kbond))_~_R^-1" \
               "k2_scaled 8 -0.25 Eq._7:_k2/kbond_~_R^-0.25" \
               "l1 9 1 Fig._1B:_l1_~_R" "l2 9 1 Fig._1B:_l2_~_R"; do
      set -- $law
      row=$(grep -v '^#' "$tmp/scaling.csv" | awk -F, -v q=$1 '$1 == q { printf "%.6g %.4g %.4g %d", $3, $4, $6 - $3, $2 }')
      set -- $1 $2 $3 "$(echo "$4" | tr _ ' ')" $row
      verify_report "$1-exponent-$preset" $2 replication within "$4 ($preset preset)" "$method" \
        $3 "the paper" "$7" "95% t interval half-width, $8 radii ($(($8 - 2)) dof)" "$5" "$6" ""
    done
  else
    verify_info "$preset: fewer than 3 radii fitted: no power laws (the fit's reasons above)"
    for law in "k1_scaled 7 -1 Eq._6:_k1/(sigma_sqrt(kbond))_~_R^-1" \
               "k2_scaled 8 -0.25 Eq._7:_k2/kbond_~_R^-0.25" \
               "l1 9 1 Fig._1B:_l1_~_R" "l2 9 1 Fig._1B:_l2_~_R"; do
      set -- $law
      verify_report "$1-exponent-$preset" $2 replication within \
        "$(echo "$4" | tr _ ' ') ($preset preset)" "$method" $3 "the paper" - \
        "no fit: Eq. 3 constrained on fewer than 3 radii" none - ""
    done
  fi
  # l2 / l1, weighted mean over radii (SE of each ratio from the two SEs)
  set -- $(grep -v '^#' "fits-$preset.csv" | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { r = $c["l2"] / $c["l1"]; se = r * sqrt(($c["l2_se"] / $c["l2"]) ^ 2 + ($c["l1_se"] / $c["l1"]) ^ 2)
      w = 1 / (se * se); S += w; Sy += w * r }
    END { if (S > 0) printf "%.4g %.3g\n", Sy / S, 1 / sqrt(S); else print "none -" }')
  verify_report "l2-over-l1-$preset" 9 replication within "l2 / l1 ~ 4 ($preset preset)" "$method" \
    4 "Fig. 1B" "$(awk -v s="$2" 'BEGIN { printf "%.3g", 2 * s }')" "2 SE" "$1" "$2" ""

  # 10: f_n(0) ~ n^-1, weighted log-log fit over n = 2..8 at F = 0 of each
  # radius, the exponents combined by their weighted mean
  set -- $(grep -v '^#' "$curve" | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["force"] == 0 { S = Sx = Sy = Sxx = Sxy = 0
      for (n = 2; n <= 8; n++) { f = $c["f" n]; se = $c["f" n "_se"]
        if (f <= 0 || se <= 0) continue
        x = log(n); y = log(f); w = (f / se) ^ 2
        S += w; Sx += w * x; Sy += w * y; Sxx += w * x * x; Sxy += w * x * y }
      D = S * Sxx - Sx * Sx; if (D <= 0) next
      b = (S * Sxy - Sx * Sy) / D; v = S / D; W += 1 / v; Wb += b / v }
    END { if (W > 0) printf "%.4g %.3g\n", Wb / W, 1 / sqrt(W); else print "none -" }')
  verify_report "mode-exponent-$preset" 10 replication within \
    "zero-tension Fourier amplitudes f_n(0) ~ n^-1, n = 2..8 ($preset preset)" "$method" \
    -1 "Results, Fig. 2" "$(awk -v s="$2" 'BEGIN { printf "%.3g", 2 * s }')" "2 SE" "$1" "$2" ""

  # 11: the strain jump of the largest radius (paired SE over shells)
  "$SHELLBD" buckling "$curve" --per-shell "${curve%.csv}-shells.csv" -o "$tmp/modes.csv" \
    > "$tmp/buckling.out" 2> "$tmp/err" || verify_die "buckling ($preset)"
  z=$(awk '/largest strain jump/ { for (i = 1; i < NF; i++) if ($(i + 1) == "SE]") v = $i } END { print v + 0 }' "$tmp/buckling.out" | tail -n 1)
  verify_info "$(grep 'largest strain jump' "$tmp/buckling.out" | tail -n 1)"
  verify_report "strain-jump-$preset" 11 replication above \
    "a first-order strain jump in the tension-strain curve of the largest shell ($preset preset)" "$method" \
    0 "Fig. 2 C" 3 "3 SE, paired over shells" "$z" - "SE"

  # 11 (Fig. 2 B, D): at that jump L_perp and F_0 drop and the modes
  # n >= 2 rise.  Each change is `buckling`'s contrast beyond the local
  # trend over the jump's interval, read from the largest radius's block:
  #   L_perp: -0.0027 +- 0.077 a beyond the trend (step ...) [paired: +- 0.001]
  #   F_0: +6.4e-05 +- 0.0021 1/a beyond the trend (step ...)
  #   changes F_n (1/a): 0:+6.45e-05(0.0021) 1:... 2:-0.00923(0.19) ...
  # L_perp's SE is paired over shells; those of F_0 and F_n are of the
  # ensemble means, which overstates a contrast's SE when the shells are
  # positively correlated across tensions (conservative).  The rise of the
  # modes is the sum of the changes of F_2..F_8, its SE theirs in
  # quadrature.  Each claim is decided at 3 SE.
  set -- $(awk '/^N=/ { lp = lps = f0 = f0s = ""; rise = var = 0 }
    $1 == "L_perp:" { lp = $2; for (i = 1; i < NF; i++) if ($i == "[paired:") lps = $(i + 2) }
    $1 == "F_0:" { f0 = $2; f0s = $4 }
    $1 == "changes" { rise = var = 0
      for (i = 4; i <= NF; i++) { split($i, a, /[:()]/); if (a[1] + 0 >= 2) { rise += a[2]; var += a[3] * a[3] } } }
    END { sub(/]$/, "", lps); printf "%.6g %s %.6g %s %.6g %.3g\n", lp, lps, f0, f0s, rise, sqrt(var) }' \
    "$tmp/buckling.out")
  tol3() { awk -v s="$1" 'BEGIN { printf "%.3g", 3 * s }'; }
  verify_report "transverse-drop-$preset" 11 replication below \
    "L_perp drops at the strain jump of the largest shell ($preset preset)" "$method" \
    0 "Fig. 2 B" "$(tol3 "$2")" "3 SE, paired over shells" "$1" "$2" a
  verify_report "F0-drop-$preset" 11 replication below \
    "the normalised mode F_0 drops at the strain jump of the largest shell ($preset preset)" "$method" \
    0 "Fig. 2 D; Results" "$(tol3 "$4")" "3 SE of the ensemble means' contrast" "$3" "$4" 1/a
  verify_report "modes-rise-$preset" 11 replication above \
    "the modes n >= 2 rise at the strain jump of the largest shell: sum of the changes of F_2..F_8 ($preset preset)" "$method" \
    0 "Fig. 2 D; Results" "$(tol3 "$6")" "3 SE, the modes' SEs in quadrature" "$5" "$6" 1/a
done
# The data behind the report's figures (verify/report.sh): the curves, the
# per-shell tables and the fits, kept beside the results.
if [ -n "${SHELLBD_VERIFY_DIR:-}" ]; then
  keep="$SHELLBD_VERIFY_DIR/paper_claims.data"
  mkdir -p "$keep" || exit 1
  for preset in $presets; do
    cp "curve-$preset.csv" "curve-$preset-shells.csv" "fits-$preset.csv" \
       "$keep/" || exit 1
  done
fi
verify_end
exit $?
