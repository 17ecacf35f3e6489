#!/bin/sh
# verify/tzero_limit.sh: the zero-temperature answer as the limit of
# Brownian dynamics, and k1 three ways (verification items 5 and 6).
#
# One shell of the paper's construction (N = 60 fast / 250 full, sigma =
# N / R^2 = 20, seed 1).  The observable is the pole separation d = |r_max -
# r_min| (the `pole_distance` column): unlike the extension along x it does
# not change when the whole shell turns, so a rigid rotation towards the
# tension axis (free at F = 0) does not enter it.
#
# T = 0 (`shellbd solve`, continuation 0 -> F_load in steps of 0.05,
# residual <= 1e-9 f0): d_0(F).  F_load = 0.5 lies below the first fold of
# both shells (the continuation needs Newton only, checked below).
#
# Check 6, k1 three ways:
#  a. the Hessian linear response k1 = 1 / (e.H^+ e) at F = 0 (`solve
#     --stiffness`, docs/zerot.md);
#  b. the solver's slope: s(h) = (d_0(h) - d_0(0)) / h = 1/k1 + C h + O(h^2),
#     so the Richardson value R(h) = 2 s(h) - s(2h) is 1/k1 + O(h^2); with
#     R(h) and R(2h) the O(h^2) remainder of R(h) is (R(2h) - R(h)) / 3.
#     Tolerance on 1/k1: 3 times that estimate (h = 0.05);
#  c. Brownian dynamics at kT = 1e-4 (preset paper) at F = 0 and F_load
#     from the T = 0 states: the secant stiffness F_load / (<d>(F_load) -
#     <d>(0)) against the T = 0 secant F_load / (d_0(F_load) - d_0(0)),
#     an INFO row (below).
# Check 5, the T -> 0 limit: <d>(F_load) at kT = 1e-4, 3e-4, 1e-3 from the
#  T = 0 state; the deviation <d> - d_0 is fitted by a + b kT (weighted
#  least squares), an INFO row: the intercept a is what the correct, paired
#  form in verify/tzero_quench.c tests.  The issue names kT = 1e-2 too: there the N = 60
#  shell leaves the T = 0 branch (measured: <d> - d_0 = -0.052 a, 460 SE,
#  against -4e-5 a at 1e-3), so a line through it says nothing about the
#  limit; the full tier runs kT = 1e-2 and prints its deviation.
#  verify/tzero_quench.c measures the same limit about the T = 0 minimum of
#  each BD sample's own basin, which hops between minima do not disturb.
# Standard errors of a BD mean: the series (sampled every 0.05 tau) after
# its first 10% is cut into 20 batches; SE = sd(batch means) / sqrt(20).
# The batches are 18 (fast) or 225 (full) tau long, but the slowest mode of
# the branch's minimum relaxes in 1 / lambda_min = 70 (fast) and 685 (full)
# tau (verify/tzero_quench.c measures it), longer than the batches: these
# SEs understate the error, and the comparison is with the minimum of the
# continuation branch, which BD leaves for nearby ones at these kT.  So
# checks 5 and 6c are INFO rows here (verify_note); their correctness
# checks are tzero_quench's quench-paired forms (tzero-limit-quench,
# k1-bd-quench), with SEs by block averaging over measured autocorrelation
# times.
SHELLBD=${SHELLBD:-./shellbd}
. "${srcdir:-.}/verify/lib.sh"
verify_begin tzero_limit

verify_scratch

if [ "$verify_tier" = full ]; then beads=250; bd_time=5000; kTs='1e-4 3e-4 1e-3 1e-2'
else beads=60; bd_time=400; kTs='1e-4 3e-4 1e-3'; fi
radius=$(awk -v n=$beads 'BEGIN { printf "%.17g", sqrt(n / 20) }')
load=0.5

"$SHELLBD" build --beads $beads --radius "$radius" --seed 1 -o "$tmp/shell.net" \
  > "$tmp/out" 2> "$tmp/err" || verify_die "build"
"$SHELLBD" solve "$tmp/shell.net" --force 0:0.05:$load --stiffness \
  --final "$tmp/loaded.net" -o "$tmp/t0.csv" > "$tmp/solve.out" 2> "$tmp/err" || verify_die "solve"
"$SHELLBD" solve "$tmp/shell.net" --force 0 --final "$tmp/free.net" \
  -o "$tmp/t0free.csv" > "$tmp/out" 2> "$tmp/err" || verify_die "solve F = 0"

k1_hessian=$(awk '$1 == "k1:" { print $2 }' "$tmp/solve.out")
cvode=$(awk '$1 == "cvode:" { print $2 }' "$tmp/solve.out")
# columns: 1 force, 3 pole_distance
t0() { grep -v '^#' "$tmp/t0.csv" | awk -F, -v f="$1" 'NR > 1 && ($1 - f < 1e-12 && f - $1 < 1e-12) { print $3 }'; }
d0=$(t0 0); d05=$(t0 0.05); d10=$(t0 0.1); d20=$(t0 0.2); dload=$(t0 $load)
set -- $(awk -v a="$d0" -v b="$d05" -v c="$d10" -v e="$d20" -v L="$dload" -v F=$load 'BEGIN {
  s1 = (b - a) / 0.05; s2 = (c - a) / 0.1; s4 = (e - a) / 0.2
  r1 = 2 * s1 - s2; r2 = 2 * s2 - s4
  est = (r2 - r1) / 3; if (est < 0) est = -est
  printf "%.10g %.10g %.10g\n", r1, 3 * est, F / (L - a) }')
inv_slope=$1 inv_tol=$2 k_secant_t0=$3
inv_hessian=$(awk -v k="$k1_hessian" 'BEGIN { printf "%.10g", 1 / k }')
verify_info "T = 0: d_0(0) = $d0, d_0($load) = $dload a; k1 (Hessian) = $k1_hessian f0/a; CVODE fallbacks on 0..$load: $cvode"

verify_report k1-hessian-slope 6 correctness within \
  "k1 from the Hessian equals the small-F slope of the T = 0 solutions (as 1/k1)" \
  "N = $beads shell, solve --stiffness; pole separation at F = 0, 0.05, 0.1, 0.2" \
  "$inv_hessian" "1/(e.H^+ e), Hessian linear response" "$inv_tol" \
  "3 x the Richardson estimate of the O(h^2) remainder" "$inv_slope" - a/f0

# Brownian dynamics from the T = 0 states.
stats() {  # file -> mean se lag1 of pole_distance over 20 batches
  grep -v '^#' "$1" | awk -F, 'NR > 1 { n++; d[n] = $3 } END {
    s = int(n / 10); m = n - s; b = int(m / 20)
    for (k = 0; k < 20; k++) { t = 0; for (i = 1; i <= b; i++) t += d[s + k * b + i]; x[k] = t / b; mu += x[k] / 20 }
    for (k = 0; k < 20; k++) v += (x[k] - mu) ^ 2 / 19
    for (k = 0; k < 19; k++) c += (x[k] - mu) * (x[k + 1] - mu) / 19
    printf "%.12g %.6g %.3f\n", mu, sqrt(v / 20), (v > 0 ? c / v : 0) }'
}
# Seeds of the independent runs: the low 32 bits of shellbd_seed_derive(1,
# "tzero-limit-F<force>-kT<kT>") (shellbd/rng.h), computed once with the
# library, so that no two runs share a noise stream.
seed_of() {
  case "$1" in
    F0.5-kT1e-4) echo 1201323272 ;;
    F0.5-kT3e-4) echo 3829879211 ;;
    F0.5-kT1e-3) echo 3106766814 ;;
    F0.5-kT1e-2) echo 1210074901 ;;
    F0-kT1e-4) echo 4074433258 ;;
    *) verify_die "no seed for $1" ;;
  esac
}
run_bd() {  # net force kT out
  seed=$(seed_of "F$2-kT$3") || exit 1
  "$SHELLBD" run "$1" --force "$2" --kT "$3" --time $bd_time --sample-every 0.05 \
    --seed "$seed" -o "$4" > "$tmp/out" 2> "$tmp/err" || verify_die "run F = $2 kT = $3"
}
rows=""
for kT in $kTs; do
  run_bd "$tmp/loaded.net" $load $kT "$tmp/bd_$kT.csv"
  set -- $(stats "$tmp/bd_$kT.csv")
  verify_info "BD kT = $kT, F = $load: <d> = $1 +- $2 a (batch lag-one correlation $3); <d> - d_0 = $(awk -v m=$1 -v d=$dload 'BEGIN { printf "%.4g", m - d }')"
  [ $kT = 1e-2 ] || rows="$rows$kT $1 $2
"
  [ $kT = 1e-4 ] && { m_load=$1; se_load=$2; }
done
run_bd "$tmp/free.net" 0 1e-4 "$tmp/bd_free.csv"
set -- $(stats "$tmp/bd_free.csv")
m_free=$1 se_free=$2
verify_info "BD kT = 1e-4, F = 0: <d> = $m_free +- $se_free a"

set -- $(awk -v a=$m_free -v sa=$se_free -v b=$m_load -v sb=$se_load -v F=$load 'BEGIN {
  k = F / (b - a); se = k * sqrt(sa * sa + sb * sb) / (b - a); printf "%.8g %.4g\n", k, se }')
verify_note k1-bd-secant 6 \
  "BD at kT = 1e-4 against the T = 0 secant stiffness of the continuation branch between F = 0 and $load (unpaired)" \
  "N = $beads shell; BD $bd_time tau at F = 0 and $load from the T = 0 states; SE from 20 batches" \
  "$k_secant_t0" "T = 0 solutions (solve)" "$1" "$2" f0/a \
  "compares BD with one path-dependent minimum, with batches shorter than the slowest relaxation; the check is tzero_quench's k1-bd-quench"

# a + b kT through the three deviations, weights 1/SE^2.
set -- $(printf '%s' "$rows" | awk -v d=$dload '{ x = $1; y = $2 - d; w = 1 / ($3 * $3)
    S += w; Sx += w * x; Sy += w * y; Sxx += w * x * x; Sxy += w * x * y }
  END { D = S * Sxx - Sx * Sx; a = (Sxx * Sy - Sx * Sxy) / D; b = (S * Sxy - Sx * Sy) / D
    printf "%.6g %.4g %.6g %.4g\n", a, sqrt(Sxx / D), b, sqrt(S / D) }')
verify_info "fit <d> - d_0 = a + b kT: a = $1 +- $2 a, b = $3 +- $4 a/(f0 a)"
verify_note tzero-limit 5 \
  "BD mean pole separation against the T = 0 solution of the continuation branch as kT -> 0: intercept of a + b kT (unpaired)" \
  "N = $beads shell at F = $load; BD at kT = 1e-4, 3e-4, 1e-3 (paper preset), $bd_time tau each; SEs from 20 batches" \
  0 "the T = 0 branch's solution" "$1" "$2" a \
  "compares BD with one path-dependent minimum, with batches shorter than the slowest relaxation; the check is tzero_quench's tzero-limit-quench"
verify_end
exit $?
