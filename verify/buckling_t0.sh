#!/bin/sh
# verify/buckling_t0.sh: the two parts of verification item 11 that the strain
# jump of paper_claims.sh leaves out: the stability eigenvalue at the T = 0
# fold (correctness) and the hysteresis after a kT = 1 transient (Fig. 2 C,
# black squares; replication).
#
# A. Hysteresis (REPRODUCED / NOT REPRODUCED, never a failure of the build):
#    "stretched, buckled shells from high temperature simulations remain in
#    the larger extension state after T is decreased".  Two `shellbd sweep`
#    studies of the same shells and seeds (one master seed: the build and run
#    seeds derive from the point, shell and tension, not from the stages), at
#    one tension F_h inside the jump of the kT = 1 curve and above the
#    tensions where kT = 1e-3 shells stay unbuckled (N = 250: the kT = 1
#    strain rises from 0.22 at F = 45 to 0.36 at 60, kT = 1e-3 from 0.21 to
#    0.26, in a 3-shell exploratory sweep when this check was written):
#      heated:  zero stage -> kT = 1 for tau_tr (--transient-kT,
#               --transient-time) -> kT = 1e-3 for tau_sim -> window;
#      control: zero stage -> kT = 1e-3 for tau_tr + tau_sim -> window;
#    the same duration and the same window at kT = 1e-3.  Measured: the
#    paired difference of the mean extension, shell by shell; claim: larger
#    by more than 3 paired SE (SE = sd / sqrt(M) over the M shells).
# B. The fold eigenvalue (PASS / FAIL).  `shellbd solve` follows the T = 0
#    branch of a built shell (sigma = N / R^2 = 20) up in tension; the branch
#    ends at a fold (a snap-through) where Newton's continuation state is
#    refused and the row's method becomes "cvode".  At a saddle-node fold
#    the eigenvalue that goes soft vanishes as lambda ~ sqrt(F* - F), so
#    lambda^2 is linear in F just below F*.  That eigenvalue is lambda_shape
#    (the lowest eigenvalue of H off all six rigid modes), not lambda_min:
#    off the four symmetry modes at F > 0 the lowest two are the tilts of
#    the pole axis, whose curvature ~F (x_max - x_min) / sum r_perp^2 (about
#    0.003 F here) does not vanish at a fold.  Removing the rotations about
#    y and z removes them; by interlacing (a compression to a codimension-2
#    subspace) lambda_shape lies between the lowest and the third
#    eigenvalue off the symmetry modes, so it follows the soft eigenvalue
#    down to at most the tilt eigenvalue lambda_t at F*.
#    The fold is bracketed in three continuation passes from F = 0 (rows
#    every 0.05, then 0.001, then 1e-4 f0 around the previous bracket;
#    each row spacing is below --max-step = 0.1, so every row is one
#    continuation sub-step, and before the first fold the branch does not
#    depend on the sub-steps): F* lies in (F_a, F_b], F_a the last Newton
#    row, F_b the first gradient-flow row.  lambda_shape^2 = a + b F is
#    fitted (least squares) on the last K = 8 rows before F_b (spacing 1e-4,
#    lambda_shape ~ 0.01-0.04 f0/a there) and its zero F_0 = -a / b
#    compared with the bracket's midpoint.  Tolerance, the sum of
#      (F_b - F_a) / 2             where in the bracket the fold lies;
#      lambda_t^2 / |b|            lambda_shape may stay up to lambda_t at F*
#                                  (interlacing, above), lambda_t the largest
#                                  lambda_min of the fitted rows;
#      3 SE(F_0)                   the fit's residual scatter (K - 2 dof),
#                                  delta method;
#      3 |F_0(2K) - F_0(K)| / 3    3 x the Richardson estimate of the
#                                  O(window^2) truncation of the linear law
#                                  (the zero of a line through c1 d + c2 d^2
#                                  on d in [0, w] is off by c2 w^2 / (6 c1));
#    The same fit on lambda_min is printed: its zero lies 0.06-0.7 f0 from
#    F* (seeds 1-3), hundreds of tolerances: what this check reports for the
#    wrong eigenvalue.  Not every "cvode" row is a saddle-node: the first
#    one of the N = 1000 shell of seed 1 (F = 0.05 -> 0.1) is the pole beads
#    popping out to the extremes of the shell (pole distance 14.68 -> 15.03
#    a = the extension) with lambda_shape = 0.26 f0/a, not soft; this check
#    is therefore run on the N = 250 shells, whose first fold is one.
# The T = 0 fold is compared with the BD jump by an INFO line: whether they
#    coincide would need a BD curve of this shell, which the fast tier does
#    not run.
# Tiers.  fast (make check): fold of N = 250, seed 1; hysteresis of N = 250,
#    F_h = 60, 4 shells, the zero stage by the solver, tau_tr = 30,
#    tau_sim = 10, window 20 (about 70 CPU s in all).  full (make verify):
#    folds of N = 250, seeds 1-3; hysteresis with 11 shells and the paper's
#    stages: Euler zero stage tau_2 = 1000, tau_tr = 1000, tau_sim = 7500,
#    window 2500 (SHELLBD_VERIFY_TAU_SIM, SHELLBD_VERIFY_WINDOW shorten it):
#    44 tasks of ~12,000 tau at N = 250, about 6 CPU hours (8.5 CPU
#    minutes a task, measured).  The sweeps resume from their work
#    directories.
# Word splitting of $(...) into set -- and of option strings is deliberate.
# shellcheck disable=SC2046,SC2086
SHELLBD=${SHELLBD:-./shellbd}
# shellcheck source=verify/lib.sh
. "${srcdir:-.}/verify/lib.sh"
verify_begin buckling_t0

verify_scratch
if [ "$verify_tier" = full ]; then
  work=${SHELLBD_VERIFY_WORK:-.}/buckling_t0
  fold_shells='250:1 250:2 250:3'
  shells=11
  stages="--tau-zero 1000"
  tau_tr=1000 tau_sim=${SHELLBD_VERIFY_TAU_SIM:-7500} window=${SHELLBD_VERIFY_WINDOW:-2500}
else
  work=$tmp
  fold_shells=250:1
  shells=4
  stages="--zero-t-stage solver --tau-zero 0"
  tau_tr=30 tau_sim=10 window=20
fi
beads=250
radius=$(awk -v n=$beads 'BEGIN { printf "%.17g", sqrt(n / 20) }')
verify_enter_work "$work"

# ---- B. the eigenvalue at the T = 0 fold ---------------------------------
# Columns of `solve`: 1 force, 2 extension, 15 lambda_min, 17 method,
# 19 lambda_shape.
coarse=0.05
first_fold() {  # curve -> "F_a F_b ext_a ext_b" around the first cvode row
  grep -v '^#' "$1" | awk -F, 'NR > 1 { if ($17 == "cvode") { printf "%.10g %.10g %.12g %.12g\n", p, $1, e, $2; f = 1; exit }
    p = $1; e = $2 } END { if (!f) print "none" }'
}
grid() {  # lo h hi -> lo + h, lo + 2h, ..., hi (comma list)
  awk -v a="$1" -v h="$2" -v b="$3" 'BEGIN { n = int((b - a) / h + 0.5)
    for (k = 1; k <= n; k++) printf "%s%.10g", (k > 1 ? "," : ""), a + k * h; print "" }'
}
fit_zero() {  # K < "F y" lines -> "F_0(K) SE trunc slope"; y = a + b F
  awk -v K="$1" '
    function fit(k,   i, S, Sx, Sy, Sxx, Sxy, xb, a, b, e, rss) {
      S = Sx = Sy = Sxx = Sxy = 0
      for (i = n - k + 1; i <= n; i++) { S++; Sx += x[i]; Sy += y[i] }
      xb = Sx / S
      for (i = n - k + 1; i <= n; i++) { Sxx += (x[i] - xb) ^ 2; Sxy += (x[i] - xb) * y[i] }
      b = Sxy / Sxx; a = Sy / S - b * xb
      rss = 0; for (i = n - k + 1; i <= n; i++) { e = y[i] - a - b * x[i]; rss += e * e }
      z = -a / b; se = sqrt(rss / (k - 2) / (b * b) * (1 / S + (z - xb) ^ 2 / Sxx)); slope = b }
    { n++; x[n] = $1; y[n] = $2 }
    END { if (n < 2 * K) { print "none - - -"; exit }
      fit(2 * K); z2 = z; fit(K)
      printf "%.10g %.3g %.3g %.6g\n", z, se, (z2 > z ? z2 - z : z - z2) / 3, slope }'
}
K=8
for shell in $fold_shells; do
  n=${shell%:*} seed=${shell#*:}
  r=$(awk -v n="$n" 'BEGIN { printf "%.17g", sqrt(n / 20) }')
  id=N$n-s$seed
  net=fold-$id.net
  "$SHELLBD" build --beads "$n" --radius "$r" --seed "$seed" -o "$net" \
    > "$tmp/out" 2> "$tmp/err" || verify_die "build $id"
  "$SHELLBD" solve "$net" --force 0:$coarse:5 -o "$tmp/p1.csv" > "$tmp/out" 2> "$tmp/err" \
    || verify_die "solve (coarse) $id"
  set -- $(first_fold "$tmp/p1.csv")
  if [ "$1" = none ]; then
    verify_report "fold-eigenvalue-$id" 11 correctness within \
      "the soft eigenvalue of the T = 0 branch vanishes at its first fold (N = $n, seed $seed)" \
      "solve 0..5 f0 in steps of $coarse" 0 "a fold below 5 f0" 0 "no fold found" none - f0
    continue
  fi
  a1=$1 b1=$2
  prefix=0,$(grid 0 $coarse "$a1")
  "$SHELLBD" solve "$net" --force "$prefix,$(grid "$a1" 0.001 "$b1")" -o "$tmp/p2.csv" \
    > "$tmp/out" 2> "$tmp/err" || verify_die "solve (0.001) $id"
  set -- $(first_fold "$tmp/p2.csv")
  [ "$1" = none ] && verify_die "$id: the fold of the coarse pass is not in ($a1, $b1] at steps of 0.001"
  a2=$1 b2=$2
  lo=$(awk -v a="$a2" -v A="$a1" 'BEGIN { x = a - 0.002; if (x < A) x = A; printf "%.10g", x }')
  mid=$(grid "$a1" 0.001 "$lo")
  "$SHELLBD" solve "$net" --force "$prefix${mid:+,$mid},$(grid "$lo" 0.0001 "$b2")" \
    -o "fold-$id.csv" > "$tmp/out" 2> "$tmp/err" || verify_die "solve (1e-4) $id"
  set -- $(first_fold "fold-$id.csv")
  [ "$1" = none ] && verify_die "$id: the fold is not in ($a2, $b2] at steps of 1e-4"
  fa=$1 fb=$2 snap=$(awk -v a="$3" -v b="$4" 'BEGIN { printf "%.3g", b - a }')
  grep -v '^#' "fold-$id.csv" | awk -F, -v b="$fb" 'NR > 1 && $1 < b - 1e-12 { printf "%.17g %.17g %.17g\n", $1, $19 * $19, $15 }' \
    > "$tmp/points"
  set -- $(fit_zero $K < "$tmp/points")
  z=$1 se=$2 trunc=$3 slope=$4
  set -- $(tail -n $K "$tmp/points" | awk '{ if ($3 > t) t = $3; if (NR == 1 || $2 > hi) hi = $2; if (NR == 1 || $2 < lo) lo = $2 }
    END { printf "%.6g %.3g %.3g\n", t, sqrt(lo), sqrt(hi) }')
  lt=$1 lmin=$2 lmax=$3
  set -- $(awk '{ print $1, $3 * $3 }' "$tmp/points" | fit_zero $K)
  verify_info "N = $n, seed $seed: fold in ($fa, $fb] f0 (extension change across it $snap a); lambda_shape = $lmax .. $lmin f0/a on the fitted rows; lambda_min there (the tilt) $lt f0/a; the same fit on lambda_min^2 puts its zero at F = $1 f0"
  set -- $(awk -v a="$fa" -v b="$fb" -v lt="$lt" -v s="$slope" -v se="$se" -v tr="$trunc" 'BEGIN {
    if (s < 0) s = -s
    printf "%.10g %.3g\n", (a + b) / 2, (b - a) / 2 + lt * lt / s + 3 * se + 3 * tr }')
  verify_report "fold-eigenvalue-$id" 11 correctness within \
    "the soft eigenvalue (lambda_shape) of the T = 0 branch extrapolates to zero at its first fold (N = $n, seed $seed)" \
    "solve --force 0..F* in three passes (steps 0.05, 0.001, 1e-4); lambda_shape^2 = a + b F on the last $K rows before the fold, zero at -a/b" \
    "$1" "midpoint of the continuation's fold bracket ($fa, $fb]" "$2" \
    "half the bracket + lambda_t^2/|b| (lambda_shape's floor at F*, interlacing) + 3 SE of the zero (K - 2 dof) + 3 x the Richardson truncation estimate" \
    "$z" "$se" f0
  [ "$shell" = 250:1 ] && fold1=$z
done

# ---- A. hysteresis after a kT = 1 transient (Fig. 2 C, black squares) ----
force=60
kT=1e-3
jobs=${SHELLBD_VERIFY_JOBS:-2}
common="--beads $beads --radius $radius --force $force --kT $kT --shells $shells --tau-build 100 $stages --window $window --jobs $jobs --quiet"
study() {  # name options...
  s_name=$1
  shift
  [ -f "$s_name.csv" ] && return 0
  s_resume=""
  [ -d "$s_name.csv.work" ] && s_resume=--resume
  verify_sweep $common "$@" $s_resume -o "$s_name.csv" > "$tmp/out" 2> "$tmp/err" \
    || verify_die "sweep ($s_name)"
}
study heated --transient-kT 1 --transient-time $tau_tr --tau-sim $tau_sim
study control --tau-sim $((tau_tr + tau_sim))
per_shell() {  # table -> "shell seed extension transverse" at the tension
  grep -v '^#' "$1" | awk -F, -v f=$force 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["force"] == f { print $c["shell"], $c["seed"], $c["extension"], $c["transverse"] }' | sort -n
}
per_shell heated-shells.csv > "$tmp/h"
per_shell control-shells.csv > "$tmp/c"
set -- $(paste -d ' ' "$tmp/h" "$tmp/c" | awk '
  $1 != $5 || $2 != $6 { bad = 1 }
  { n++; d = $3 - $7; S += d; Q += d * d; Lh += $3; Lc += $7; Th += $4; Tc += $8 }
  END { if (bad || n < 2) { print "unpaired"; exit }
    m = S / n; v = (Q - n * m * m) / (n - 1); if (v < 0) v = 0
    printf "%.6g %.3g %.6g %.6g %.5g %.5g %d\n", m, sqrt(v / n), Lh / n, Lc / n, Th / n, Tc / n, n }')
[ "$1" = unpaired ] && verify_die "the two studies do not have the same shells and seeds"
verify_info "F = $force f0, $7 shells: mean extension $3 a (heated) against $4 a (control); mean transverse diameter $5 a against $6 a"
# Margin: the sign (the heated shells "remain in the larger extension
# state"), fixed before the data; CI: t over the paired shells.
set -- "$1" "$2" $(verify_t_interval "$1" "$2" $(($7 - 1))) "$7"
verify_replicate hysteresis-kT1-transient 11 \
  "after a kT = 1 transient, shells brought back to kT = $kT stay more extended than shells always at $kT (N = $beads, F = $force)" \
  "two sweeps, same shells and seeds: zero stage, kT = 1 for $tau_tr tau, kT = $kT for $tau_sim tau, window $window; against kT = $kT for $((tau_tr + tau_sim)) tau, window $window; CI: t over the $5 paired shells" \
  - "Fig. 2 C, black squares; Results" 0 inf "the sign: the heated shells remain in the larger extension state" \
  "$1" "$2" "$3" "$4" a
if [ -n "${fold1:-}" ]; then
  verify_info "the first T = 0 fold of the seed-1 shell (F* = $fold1 f0) lies far below the tensions of the BD jump (the hysteresis tension F = $force f0 sits in the kT = 1 jump): it is a local snap, not the buckling; a BD curve of this shell, not run here, would place the jump"
fi
if [ -n "${SHELLBD_VERIFY_DIR:-}" ]; then
  keep="$SHELLBD_VERIFY_DIR/buckling_t0.data"
  mkdir -p "$keep" || exit 1
  cp heated.csv heated-shells.csv control.csv control-shells.csv fold-*.csv "$keep/" || exit 1
fi
verify_end
exit $?
