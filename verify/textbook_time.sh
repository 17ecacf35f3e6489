#!/bin/sh
# verify/textbook_time.sh: the authors-code finite-temperature stage in
# textbook time is the same process (docs/protocol.md, "Textbook time (--textbook-time)"), and its zero stage
# may be the solver's (part 3).
#
# Euler-Maruyama moves a bead by (F / zeta) dt + sqrt(2 kT_eff dt / zeta) g:
# it depends on dt / zeta only.  The authors' finite-T stage (zeta = 1/kT,
# kT_eff = 1, dt = 5e-4, duration tau) is therefore the process of
# dr = F dt' + sqrt(2) dW' over t' = kT tau at drag 1, integrated with the
# step h = kT dt; `--textbook-time` integrates that process at drag 1 with a
# coarser step (at most --textbook-dt, and |F| dt' <= --textbook-drift).
#
# One protocol point, seed-paired (the same built shells, the same seeds),
# run three ways with `shellbd sweep --preset authors-code`:
#   A  as the code runs it: drag 1/kT, dt = 5e-4 (h = kT dt);
#   B  --textbook-time: drag 1, dt' = 5e-4 (1/kT times fewer steps);
#   C  --textbook-time --textbook-dt 2.5e-4: B with half the step.
# B and C read the shells A built (copied into their work directories: the
# point, hence every seed, is the same).  Fast tier: N = 80, R = 2 (sigma =
# 20), kT = 0.1 (B is 10x coarser than A), F = 10, 4 shells, tau_sim 50 and
# a window of 250 (5 and 25 tau' of textbook time; the shell's slowest
# relaxation is a few tau'), no zero stage (tau_zero 0: that stage is the
# same in A and B).  Full tier: 8 shells, tau_sim 100, window 1000.
#
# Checks (observable: the mean extension over the window at F = 10):
#  textbook-equivalence  mean over shells of B_s - A_s is 0 within 4 SE;
#      SE = sqrt(sum_s (se_A,s^2 + se_B,s^2)) / S from the per-shell
#      block-averaging SEs of the window means (the shells are common to
#      both runs, so only the time averages' noise remains in the paired
#      difference; the two runs' noise streams are independent).
#  textbook-dt-halving   the step's bias is below the coarse run's
#      resolution: the shift C - B of the ensemble mean (paired, as above)
#      lies within SE_B + 4 SE_pair, SE_B the coarse run's SE over shells
#      (the issue's criterion, "halving dt moves it less than its SE") and
#      4 SE_pair the noise of measuring that shift with independent noise
#      streams.  Euler-Maruyama's weak error is O(dt): a step too coarse
#      for the stationary law shows as a shift growing with dt.
SHELLBD=${SHELLBD:-./shellbd}
. "${srcdir:-.}/verify/lib.sh"
verify_begin textbook_time

verify_scratch

if [ "$verify_tier" = full ]; then shells=8; tau_sim=100; window=1000
else shells=4; tau_sim=50; window=250; fi
# The sweeps' work directories: in the full tier under SHELLBD_VERIFY_WORK
# (kept, resumed where a run stopped, archived by verify/partial.sh), else
# in the scratch directory.
if [ "$verify_tier" = full ]; then
  work=${SHELLBD_VERIFY_WORK:-.}/textbook_time
  mkdir -p "$work" || verify_die "the work directory $work"
else
  work=$tmp
fi
kT=0.1
force=10
common="--preset authors-code --kT $kT --beads 80 --radius 2 --force $force \
  --shells $shells --tau-zero 0 --tau-sim $tau_sim --window $window --quiet"

run() {  # name common-options extra-options
  name=$1 opts=$2
  shift 2
  # shellcheck disable=SC2086 # option lists: split on purpose
  resume=
  [ -f "$work/$name.work/plan.txt" ] && resume=--resume
  verify_sweep $opts "$@" $resume --workdir "$work/$name.work" -o "$tmp/$name.csv" \
    --shells-output "$tmp/$name-shells.csv" > "$tmp/out" 2> "$tmp/err" \
    || verify_die "sweep $name"
}
run code "$common"
for name in textbook half; do
  mkdir -p "$work/$name.work" && cp "$work"/code.work/shell-*.net "$work/$name.work/" \
    || verify_die "sharing the shells"
done
run textbook "$common" --textbook-time
run half "$common" --textbook-time --textbook-dt 2.5e-4
grep -q '^# textbook_time = 1' "$tmp/textbook.csv" \
  || verify_die "the textbook run's table does not record textbook_time"

# the F = force rows of a per-shell table: shell extension extension_se
rows() {
  grep -v '^#' "$1" | awk -F, -v f=$force '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["force"] == f { print $c["shell"], $c["extension"], $c["extension_se"] }'
}
rows "$tmp/code-shells.csv" > "$tmp/a"
rows "$tmp/textbook-shells.csv" > "$tmp/b"
rows "$tmp/half-shells.csv" > "$tmp/c"
for f in a b c; do
  [ "$(wc -l < "$tmp/$f")" -eq "$shells" ] || verify_die "per-shell table $f: expected $shells rows at F = $force"
done

# paired: X Y -> mean(Y - X) SE_pair mean(X) SE_ens(X) mean(Y) SE_ens(Y)
paired() {
  paste -d' ' "$1" "$2" | awk '{ n++; x[n] = $2; y[n] = $5; v += $3 * $3 + $6 * $6 }
    END { for (i = 1; i <= n; i++) { d += (y[i] - x[i]) / n; mx += x[i] / n; my += y[i] / n }
      for (i = 1; i <= n; i++) { sx += (x[i] - mx) ^ 2 / (n - 1); sy += (y[i] - my) ^ 2 / (n - 1) }
      printf "%.8g %.4g %.8g %.4g %.8g %.4g\n", d, sqrt(v) / n, mx, sqrt(sx / n), my, sqrt(sy / n) }'
}
for s in $(awk '{ print $1 }' "$tmp/a"); do
  verify_info "shell $s: extension A $(awk -v s=$s '$1 == s { print $2 " +- " $3 }' "$tmp/a"), B $(awk -v s=$s '$1 == s { print $2 " +- " $3 }' "$tmp/b"), C $(awk -v s=$s '$1 == s { print $2 " +- " $3 }' "$tmp/c") a"
done

set -- $(paired "$tmp/a" "$tmp/b")
verify_info "A (drag 1/kT, dt 5e-4): <ext> = $3 +- $4 a; B (textbook, dt' 5e-4): $5 +- $6 a (SE over $shells shells)"
verify_report textbook-equivalence 2 correctness within \
  "the authors-code finite-T stage in textbook time (drag 1, t' = kT t) is the same process" \
  "sweep --preset authors-code, N = 80, kT = $kT, F = $force, $shells seed-paired shells; B - A per shell" \
  0 "Euler-Maruyama depends on dt/zeta only" \
  "$(awk -v s=$2 'BEGIN { printf "%.4g", 4 * s }')" \
  "4 SE of the paired difference (per-shell block-averaging SEs)" "$1" "$2" a

set -- $(paired "$tmp/b" "$tmp/c")
verify_info "C (textbook, dt' 2.5e-4): <ext> = $5 +- $6 a; paired C - B = $1 +- $2 a"
verify_report textbook-dt-halving 2 correctness within \
  "halving the textbook step moves the coarse run's mean extension less than its SE" \
  "the runs B and C (--textbook-dt 2.5e-4) of the same shells and seeds; C - B paired" \
  0 "a step fine enough for the stationary law" \
  "$(awk -v e=$4 -v s=$2 'BEGIN { printf "%.4g", e + 4 * s }')" \
  "SE of B's ensemble mean over shells ($4) + 4 SE of the paired shift" "$1" "$2" a

# D, E: the zero stage.  Below kT = 0.5 the authors' code first runs a zero
# stage of 2e6 steps at drag 1, with noise of the point's kT and the
# tension on (tau_zero 1000); textbook time cannot shorten it, and at
# kT = 1e-3 it is 95 % of an authors-code task (verify/README.md).
# `--zero-t-stage solver` replaces it with the T = 0 steady state at the
# tension: the same gradient flow without its 1e-3 noise, run to its end.
# Seed-paired (D's shells, every point's seeds), at the Methods' stage
# lengths (tau_build 100, tau_zero 1000, tau_sim 7500, window 2500, kT =
# 1e-3, the finite-T stage in textbook time):
#   D  --textbook-time, the Euler zero stage, as the code runs it;
#   E  --textbook-time --zero-t-stage solver;
#   D0 (full tier, INFO) D with --kT-zero 0: the Euler zero stage without
#      its noise, to tell the stage's noise from its finite length.
# Fast tier: N = 80, R = 2, F = 0 and 10, 4 shells; full tier: N = 250 (the
# paper's smallest shell), F = 0, 4, 20 and 60, 8 shells.
#  zero-stage-solver-F<F>  (INFO: it decides whether the shortcut may be
#      used, it does not test the code) at each tension, the 95 % t interval over shells
#      of the paired difference E_s - D_s of the window's mean extension
#      lies within +-SE_ens(D), D's standard error over its shells there
#      (the margin, fixed before the data: the substitution must not move a
#      point by more than the uncertainty the tier reports for it).  The
#      interval is the shells' scatter of the difference, so a noisier
#      comparison widens it and cannot be called equivalent more easily.
#      Measured: the end of the interval farthest from 0.
if [ "$verify_tier" = full ]; then
  zshells=8 zbeads=250 zradius=3.5355339059327378 zforces=4,20,60
else
  zshells=4 zbeads=80 zradius=2 zforces=10
fi
zcommon="--preset authors-code --kT 1e-3 --beads $zbeads --radius $zradius \
  --force $zforces --shells $zshells --tau-build 100 --tau-zero 1000 \
  --tau-sim 7500 --window 2500 --textbook-time --quiet"
run zero-euler "$zcommon"
mkdir -p "$work/zero-solver.work" \
  && cp "$work"/zero-euler.work/shell-*.net "$work/zero-solver.work/" \
  || verify_die "sharing the shells"
run zero-solver "$zcommon" --zero-t-stage solver
if [ "$verify_tier" = full ]; then
  # D0: D's Euler zero stage without its noise (--kT-zero 0): whether a
  # difference of E from D is the stage's noise or its finite length
  mkdir -p "$work/zero-quiet.work" \
    && cp "$work"/zero-euler.work/shell-*.net "$work/zero-quiet.work/" \
    || verify_die "sharing the shells"
  run zero-quiet "$zcommon" --kT-zero 0
fi
# the per-shell table's rows: force shell extension
zrows() {
  grep -v '^#' "$1" | awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { print $c["force"], $c["shell"], $c["extension"] }' | sort -k1,1g -k2,2n
}
zrows "$tmp/zero-euler-shells.csv" > "$tmp/d"
zrows "$tmp/zero-solver-shells.csv" > "$tmp/e"
if [ -f "$tmp/zero-quiet-shells.csv" ]; then
  zrows "$tmp/zero-quiet-shells.csv" > "$tmp/q"
  # f starts as a word: an unset f would equal the first force 0 (awk
  # compares an unset variable as 0), and F = 0's rows would go unprinted
  paste -d' ' "$tmp/d" "$tmp/q" "$tmp/e" | awk 'BEGIN { f = "none" }
    $1 != f { if (n) print f, n, dq / n, eq / n; f = $1; n = dq = eq = 0 }
    { n++; dq += ($6 - $3) ^ 2; eq += ($9 - $6) ^ 2 }
    END { if (n) print f, n, dq / n, eq / n }' | while read -r f n dq eq; do
    verify_info "F = $f: rms over $n shells of D0 - D (the zero stage's kT = 1e-3 noise) $(awk -v x="$dq" 'BEGIN { printf "%.3g", sqrt(x) }') a, of E - D0 (its finite length, 1000 tau) $(awk -v x="$eq" 'BEGIN { printf "%.3g", sqrt(x) }') a"
  done
fi
[ "$(wc -l < "$tmp/d")" -eq "$(wc -l < "$tmp/e")" ] \
  && [ "$(awk '{ print $1, $2 }' "$tmp/d")" = "$(awk '{ print $1, $2 }' "$tmp/e")" ] \
  || verify_die "the Euler and solver runs' per-shell tables name other points"
for f in $(awk '{ print $1 }' "$tmp/d" | uniq); do
  # F -> S mean(E - D) SE(E - D) mean(D) SE_ens(D) mean(E) SE_ens(E)
  set -- $(paste -d' ' "$tmp/d" "$tmp/e" | awk -v f="$f" '$1 == f {
      n++; x[n] = $3; y[n] = $6 }
    END { for (i = 1; i <= n; i++) { d += (y[i] - x[i]) / n; mx += x[i] / n; my += y[i] / n }
      for (i = 1; i <= n; i++) { sd += (y[i] - x[i] - d) ^ 2 / (n - 1)
        sx += (x[i] - mx) ^ 2 / (n - 1); sy += (y[i] - my) ^ 2 / (n - 1) }
      printf "%d %.8g %.4g %.8g %.4g %.8g %.4g\n", n, d, sqrt(sd / n), mx, sqrt(sx / n), my, sqrt(sy / n) }')
  [ "$1" -eq "$zshells" ] || verify_die "F = $f: $1 shells, expected $zshells"
  ci=$(verify_t_interval "$2" "$3" $(( $1 - 1 )))
  far=$(echo "$ci" | awk '{ a = $1 < 0 ? -$1 : $1; b = $2 < 0 ? -$2 : $2; printf "%.4g", (a > b ? a : b) }')
  # inside the margin: equivalent; wholly outside: not equivalent
  decision=$(echo "$ci" | awk -v m="$5" '{
    if ($1 !~ /[0-9]/) print "undecided (no interval)"
    else if ($1 >= -m && $2 <= m) print "equivalent"
    else if ($2 < -m || $1 > m) print "not equivalent"
    else print "undecided" }')
  verify_info "F = $f: <ext> Euler zero stage $4 +- $5 a, solver zero stage $6 +- $7 a (SE over $1 shells); paired E - D = $2 +- $3 a, 95 % CI [$ci]: $decision"
  verify_note "zero-stage-solver-F$f" 3 \
    "the solver zero stage in place of the authors-code Euler zero stage at F = $f: $decision (95 % CI of E - D [$ci] against +-$5 a)" \
    "sweep --preset authors-code --textbook-time, N = $zbeads, kT = 1e-3, tau_zero 1000, $1 seed-paired shells; far end of the 95 % t interval over shells of E - D" \
    "$5" "the margin: SE over shells of the Euler run at that tension" "$far" "$3" a \
    "a decision about a shortcut, not a property of the code: the authors-code tier may use the solver zero stage only where every tension is equivalent (verify/README.md)"
done
verify_end
exit $?
