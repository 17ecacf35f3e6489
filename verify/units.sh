#!/bin/sh
# verify/units.sh: the paper's physical numbers from its simulation units
# (verification item 13), by `shellbd units` on the Methods' values
# a = 0.7 um, T = 300 K, kT_sim = 1e-3 f0 a, k_bond = 100 f0/a.
#   f0 = k_B T / (kT_sim a) = 1.380649e-23 J/K * 300 K / (1e-3 * 0.7e-6 m)
#      = 5.917 pN                       (the paper: 5.9 pN)
#   k_bond = 100 f0 / a = 100 * 5.917 pN / 0.7 um = 0.8453 nN/um
#                                       (the paper: ~0.8 nN/um)
# Correctness: the program's numbers against this hand calculation, to the
# 6 significant digits it prints (tolerance 5e-6 relative).  Replication:
# the paper's rounded figures, within their last printed digit (0.05 pN,
# 0.05 nN/um).  The same for both presets: the authors' code samples
# kT_eff = 1 (docs/model.md), and if that is read as 300 K the units are
# 1000 times smaller (f0 = 5.9 fN), which `shellbd units` also prints.
SHELLBD=${SHELLBD:-./shellbd}
. "${srcdir:-.}/verify/lib.sh"
verify_begin units

out=$("$SHELLBD" units --a 0.7um --temperature 300K --kT-sim 1e-3 --kbond 100) || {
  echo "FAIL: shellbd units exited with status $?"; echo "0 passed, 1 failed"; exit 1; }
f0=$(printf '%s\n' "$out" | awk '$1 == "f0:" { print $2 }')
kb=$(printf '%s\n' "$out" | awk '$1 == "kbond:" { for (i = 1; i < NF; i++) if ($(i+1) == "nN/um") print $i }')
hand_f0=$(awk 'BEGIN { printf "%.10g", 1.380649e-23 * 300 / (1e-3 * 0.7e-6) * 1e12 }')
hand_kb=$(awk -v f="$hand_f0" 'BEGIN { printf "%.10g", 100 * f / 0.7 * 1e-3 }')
tol_f0=$(awk -v f="$hand_f0" 'BEGIN { printf "%.3g", 5e-6 * f }')
tol_kb=$(awk -v f="$hand_kb" 'BEGIN { printf "%.3g", 5e-6 * f }')
method="shellbd units --a 0.7um --temperature 300K --kT-sim 1e-3 --kbond 100"

verify_report units-f0 13 correctness within \
  "f0 = k_B T / (kT_sim a) computed correctly" "$method" "$hand_f0" \
  "hand calculation, CODATA k_B" "$tol_f0" "6 printed digits" "${f0:-missing}" - pN
verify_report units-kbond 13 correctness within \
  "k_bond = 100 f0/a converted correctly" "$method" "$hand_kb" \
  "hand calculation" "$tol_kb" "6 printed digits" "${kb:-missing}" - nN/um
# The paper's rounded values: an exact computation, so the CI is the value
# itself and the margin is the rounding of the paper's last printed digit.
verify_replicate paper-f0 13 "the paper's force unit f0 = 5.9 pN" "$method" \
  5.9 "Methods" 5.85 5.95 "the paper's last printed digit (rounding: +-0.05)" \
  "${f0:-missing}" - "${f0:--}" "${f0:--}" pN
verify_replicate paper-kbond 13 "the paper's bond stiffness k_bond = 0.8 nN/um" "$method" \
  0.8 "Methods" 0.75 0.85 "the paper's last printed digit (rounding: +-0.05)" \
  "${kb:-missing}" - "${kb:--}" "${kb:--}" nN/um
verify_end
exit $?
