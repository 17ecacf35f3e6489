#!/bin/sh
# verify/textbook_time.sh: the authors-code finite-temperature stage in
# textbook time is the same process (issue 28, part 2).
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
kT=0.1
force=10
common="--preset authors-code --kT $kT --beads 80 --radius 2 --force $force \
  --shells $shells --tau-zero 0 --tau-sim $tau_sim --window $window --quiet"

run() {  # name extra-options
  name=$1
  shift
  # shellcheck disable=SC2086 # option lists: split on purpose
  verify_sweep $common "$@" --workdir "$tmp/$name.work" -o "$tmp/$name.csv" \
    --shells-output "$tmp/$name-shells.csv" > "$tmp/out" 2> "$tmp/err" \
    || verify_die "sweep $name"
}
run code
for name in textbook half; do
  mkdir -p "$tmp/$name.work" && cp "$tmp"/code.work/shell-*.net "$tmp/$name.work/" \
    || verify_die "sharing the shells"
done
run textbook --textbook-time
run half --textbook-time --textbook-dt 2.5e-4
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
verify_end
exit $?
