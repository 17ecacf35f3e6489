#!/bin/sh
# tests/cli_analysis.sh: the analysis commands (fit, scaling, units,
# linescan, buckling, plot) on synthetic files of known answer, and on bad
# input.  Every bad input must give exit status 2, exactly one line on
# stderr naming the file:line (or the option), and leave no file behind.
#
# The synthetic sweep: Eq. 3 with k1 = 2.385, k2 = 31.7, F1 = 6.1 f0 for a
# shell of N = 250, R = sqrt(12.5), 5 shells whose extensions scatter by a
# deterministic +-2% about the curve (awk, no random numbers), written in
# the format of `shellbd sweep` (curve.csv, shells.csv; docs/formats.md).
#
# Run by `make check` with SHELLBD set; standalone: sh tests/cli_analysis.sh
# from the build tree.  Exit 0 when every case passes; last line
# "N passed, M failed".

SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}

test_name=cli_analysis
# shellcheck source=tests/lib.sh
. "$srcdir/tests/lib.sh"

# expect_success NAME COMMAND...: exit 0, nothing on stderr.
expect_success() {
  name=$1
  shift
  if "$@" >"$work/out" 2>"$work/err" && [ ! -s "$work/err" ]; then
    pass
  else
    fail "$name: exit $?, stderr: $(cat "$work/err")"
  fi
}

# check NAME CONDITION-COMMAND...
check() {
  name=$1
  shift
  if "$@"; then pass; else fail "$name"; fi
}

# value KEY FILE: the first number after "KEY =" in a fit report.
value() { awk -v k="$1" '$1 == k && $2 == "=" { print $3; exit }' "$2"; }

# within X Y TOL: |X - Y| <= TOL
within() { awk -v x="$1" -v y="$2" -v t="$3" \
  'BEGIN { d = x - y; if (d < 0) d = -d; exit !(x != "" && d <= t) }'; }

# ---------------------------------------------------------------- synthetic sweep
# gen_sweep DIR FORCES JUMP: curve.csv and shells.csv in DIR; JUMP adds a
# strain step of JUMP (and a drop of L_perp, a rise of f2..f5) above 7 f0.
# The modes f_n are proportional to each shell's L_perp, so that F_n of
# Eq. 8 is flat except where f2..f5 are made to rise.
gen_sweep() {
  awk -v out="$1" -v forces="$2" -v jump="$3" 'BEGIN {
    N = 250; R = sqrt(12.5); k1 = 2.385; k2 = 31.7; F1 = 6.1; S = 5
    nf = split(forces, F, ",")
    curve = out "/curve.csv"; shells = out "/shells.csv"
    print "# program = synthetic (tests/cli_analysis.sh)" > curve
    print "# program = synthetic (tests/cli_analysis.sh)" > shells
    h = "beads,radius,kbond,kT,preset,force,direction,shells,extension,extension_se,strain,strain_se,transverse,transverse_se,transverse_strain,transverse_strain_se"
    for (m = 0; m <= 8; m++) h = h ",f" m ",f" m "_se"
    print h > curve
    h = "beads,radius,kbond,kT,preset,force,direction,shell,seed,samples,tau_int,reliable,extension,extension_se,transverse,transverse_se,transverse_y,transverse_z,pole_distance"
    for (m = 0; m <= 8; m++) h = h ",f" m
    print h > shells
    for (s = 0; s < S; s++) L0[s] = 2 * R * (1 + 0.01 * sin(1.7 * s + 0.3))
    for (j = 1; j <= nf; j++) {
      f = F[j] + 0
      dl = f * (F1 / k1 + f / k2) / (F1 + f)
      for (s = 0; s < S; s++) {
        L[s] = L0[s] + dl * (1 + 0.02 * cos(2.3 * s + 0.7 * j)) + (f > 7 ? jump * L0[s] : 0)
        P[s] = L0[s] * (1 - 0.2 * dl / L0[s]) - (f > 7 && jump > 0 ? 0.3 : 0) + 0.01 * sin(s + j)
        for (m = 0; m <= 8; m++)
          Q[s, m] = P[s] / 8 / (m + 1) * (1 + 0.01 * cos(s * m + j)) * (m >= 2 && m <= 5 && f > 7 && jump > 0 ? 2 : 1)
        if (f == 0) { Z[s] = L[s]; ZP[s] = P[s] }
        printf "%d,%.17g,100,0.001,paper,%.17g,up,%d,%d,7500,3.1,1,%.17g,0.01,%.17g,0.01,%.17g,%.17g,%.17g",
          N, R, f, s, 1000 + s, L[s], P[s], P[s], P[s], L[s] > shells
        for (m = 0; m <= 8; m++) printf ",%.17g", Q[s, m] > shells
        printf "\n" > shells
      }
      printf "%d,%.17g,100,0.001,paper,%.17g,up,%d", N, R, f, S > curve
      ens(L); printf ",%.17g,%.17g", mu, se > curve
      for (s = 0; s < S; s++) V[s] = (L[s] - Z[s]) / Z[s]
      ens(V); printf ",%.17g,%.17g", mu, se > curve
      ens(P); printf ",%.17g,%.17g", mu, se > curve
      for (s = 0; s < S; s++) V[s] = (P[s] - ZP[s]) / Z[s]
      ens(V); printf ",%.17g,%.17g", mu, se > curve
      for (m = 0; m <= 8; m++) {
        for (s = 0; s < S; s++) V[s] = Q[s, m]
        ens(V); printf ",%.17g,%.17g", mu, se > curve
      }
      printf "\n" > curve
    }
  }
  function ens(x,   s, ss) {
    mu = 0; for (s = 0; s < S; s++) mu += x[s]; mu /= S
    ss = 0; for (s = 0; s < S; s++) ss += (x[s] - mu) ^ 2
    se = sqrt(ss / (S - 1) / S)
  }'
}

forces="0,1,2,3,4,5,6,8,10,12,15,20,25,30,40,50,60"
good="$work/good"
mkdir "$good"
gen_sweep "$good" "$forces" 0

# ---------------------------------------------------------------- fit
expect_success "fit a synthetic curve" \
  "$SHELLBD" fit "$good/curve.csv" --per-shell "$good/shells.csv" \
  --bootstrap 50 -o "$good/fits.csv"
cp "$work/out" "$work/fit.out"
# The deterministic scatter is +-2% of dL per shell, so the estimates lie
# within a few percent of the truth: k1 to 5%, k2 and F1 to 25% (k2 rests
# on the curvature of the large-tension points).
check "fit recovers k1 = 2.385" within "$(value k1 "$work/fit.out")" 2.385 0.12
check "fit recovers k2 = 31.7" within "$(value k2 "$work/fit.out")" 31.7 8
check "fit recovers F1* = 6.1" within "$(value 'F1*' "$work/fit.out")" 6.1 1.5
check "fit reports chi2/dof" grep -q 'chi2/dof = ' "$work/fit.out"
check "fit reports the bootstrap" grep -q 'bootstrap: 50 of 50' "$work/fit.out"
check "fits.csv header" grep -q '^beads,radius,kbond,kT,preset,direction,sigma,shells,length,length_se,k1,k1_se,k2,k2_se,F1,F1_se,F2,F2_se,l1,l1_se,l2,l2_se,chi2,chi2_dof' "$good/fits.csv"
check "fits.csv provenance" grep -q '^# command = shellbd fit' "$good/fits.csv"
check "fits.csv carries the curve's metadata" grep -q '^# curve.program = synthetic' "$good/fits.csv"
check "fits.csv one row" test "$(grep -c '^250,' "$good/fits.csv")" -eq 1
expect_success "fit --units physical" \
  "$SHELLBD" fit "$good/curve.csv" --units physical
check "physical units printed" grep -q 'nN/um' "$work/out"

new_case_dir
awk -F, 'NR <= 3 || ($6 + 0 <= 2 && $1 != "beads")' "$good/curve.csv" >"$work/low.csv"
expect_usage "fit: too few tensions" "refused" \
  "$SHELLBD" fit "$work/low.csv" -o "$dir/fits.csv"
new_case_dir
awk -F, 'BEGIN { OFS = "," } NR == 9 { $11 = "abc" } { print }' "$good/curve.csv" >"$work/bad.csv"
expect_usage "fit: a non-number" "bad.csv:9: strain" \
  "$SHELLBD" fit "$work/bad.csv" -o "$dir/fits.csv"
new_case_dir
awk -F, '$6 != "0"' "$good/curve.csv" >"$work/nozero.csv"
expect_usage "fit: no F = 0 row" "no F = 0 row" \
  "$SHELLBD" fit "$work/nozero.csv" -o "$dir/fits.csv"
new_case_dir
{ cat "$good/curve.csv"; sed -n 8p "$good/curve.csv"; } >"$work/dup.csv"
expect_usage "fit: a repeated tension" "dup.csv:[0-9]*: force" \
  "$SHELLBD" fit "$work/dup.csv" -o "$dir/fits.csv"
new_case_dir
expect_usage "fit: --bootstrap without --per-shell" "--per-shell" \
  "$SHELLBD" fit "$good/curve.csv" --bootstrap 10 -o "$dir/fits.csv"
new_case_dir
expect_usage "fit: missing file" "missing.csv" \
  "$SHELLBD" fit "$work/missing.csv" -o "$dir/fits.csv"
new_case_dir
awk -F, 'BEGIN { OFS = "," } NR > 3 && $6 == "10" && $8 == "2" { $13 = $13 + 0.5 } { print }' \
  "$good/shells.csv" >"$work/othershells.csv"
expect_usage "fit: shells of another sweep" "not the same sweep" \
  "$SHELLBD" fit "$good/curve.csv" --per-shell "$work/othershells.csv" \
  --bootstrap 10 -o "$dir/fits.csv"
new_case_dir
expect_usage "fit: --units bogus" "--units" \
  "$SHELLBD" fit "$good/curve.csv" --units bogus -o "$dir/fits.csv"

# ---------------------------------------------------------------- experiment
# force = 0.137 x up to 3.1 um, then 1.23 nN/um, plus +-0.01 nN
awk 'BEGIN { print "extension,force"
  for (i = 0; i < 40; i++) { x = 0.1 + 0.2 * i
    y = x <= 3.1 ? 0.137 * x : 0.137 * 3.1 + 1.23 * (x - 3.1)
    printf "%.6f,%.6f\n", x, y + 0.01 * sin(7.3 * i) } }' >"$work/exp.csv"
expect_success "fit --experiment" "$SHELLBD" fit --experiment "$work/exp.csv"
short=$(awk '/short extension/ { print $5 }' "$work/out")
long=$(awk '/long extension/ { print $5 }' "$work/out")
check "experiment: short-extension k = 0.137 nN/um" within "$short" 0.137 0.02
check "experiment: long-extension k = 1.23 nN/um" within "$long" 1.23 0.05
new_case_dir
head -n 5 "$work/exp.csv" >"$work/exp4.csv"
expect_usage "fit --experiment: too few points" "4 points" \
  "$SHELLBD" fit --experiment "$work/exp4.csv" -o "$dir/x.csv"
new_case_dir
expect_usage "fit --experiment: no extension column" "no extension column" \
  "$SHELLBD" fit --experiment "$good/fits.csv" -o "$dir/x.csv"

# ---------------------------------------------------------------- scaling
# exact power laws: l1 = 0.41 R, l2 = 1.6 R, k1 = 0.0731 sigma sqrt(kbond)/R,
# k2 = 0.4137 kbond R^-0.25, SEs 3%: the exponents come back exactly
awk 'BEGIN { print "beads,radius,kbond,kT,preset,direction,k1,k1_se,k2,k2_se,l1,l1_se,l2,l2_se"
  split("2.5 3.5355 5 7.0711 10 14.142", R, " ")
  for (i = 1; i <= 6; i++) { r = R[i]; n = 20 * r * r; kb = (i % 2) ? 100 : 50
    k1 = 0.0731 * (n / (r * r)) * sqrt(kb) / r; k2 = 0.4137 * kb * r ^ -0.25
    printf "%.17g,%.17g,%g,0.001,paper,up,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
      n, r, kb, k1, 0.03 * k1, k2, 0.03 * k2, 0.41 * r, 0.0123 * r, 1.6 * r, 0.048 * r } }' \
  >"$work/fits.csv"
expect_success "scaling" "$SHELLBD" scaling "$work/fits.csv"
check "scaling: k2/kbond exponent -0.25" \
  within "$(awk '$1 == "k2/kbond" { print $3 }' "$work/out")" -0.25 1e-4
check "scaling: k1 exponent -1" \
  within "$(awk '$1 == "k1/(sigma" { print $4 }' "$work/out")" -1 1e-4
check "scaling: l1 exponent 1" \
  within "$(awk '$1 == "l1" { print $3 }' "$work/out")" 1 1e-4
new_case_dir
expect_usage "scaling: one fit is not a law" "at least 3" \
  "$SHELLBD" scaling "$good/fits.csv" -o "$dir/s.csv"
new_case_dir
awk -F, 'BEGIN { OFS = "," } NR == 4 { $9 = -1 } { print }' "$work/fits.csv" >"$work/negfits.csv"
expect_usage "scaling: a negative k2" "negfits.csv:4" \
  "$SHELLBD" scaling "$work/negfits.csv" -o "$dir/s.csv"
new_case_dir
expect_usage "scaling: --confidence 1" "--confidence" \
  "$SHELLBD" scaling "$work/fits.csv" --confidence 1 -o "$dir/s.csv"

# ---------------------------------------------------------------- units
expect_success "units" "$SHELLBD" units --a 0.7um --temperature 300K --kT-sim 1e-3
check "units: f0 = 5.917 pN" grep -q '^f0: 5.91707 pN' "$work/out"
check "units: k_bond = 0.845 nN/um" grep -q '^kbond: 100 f0/a = 0.845295 nN/um' "$work/out"
check "units: the paper's tau ~ 1 us" grep -q '^time_unit_authors_code: 780.478 ns' "$work/out"
new_case_dir
expect_usage "units --a 0.7 furlong" "--a" "$SHELLBD" units --a "0.7 furlong"
new_case_dir
expect_usage "units --temperature -3K" "--temperature" "$SHELLBD" units --temperature -3K

# ---------------------------------------------------------------- linescan
# scans of 160 samples of 90 nm: rims at samples 25 and 135, plateau 200,
# k interior peaks of +200 (cos-shaped noise of +-5)
gen_scan() {
  awk -v k="$2" -v header="$3" 'BEGIN {
    if (header != "") print header
    for (i = 0; i < 160; i++) {
      v = (i > 25 && i < 135) ? 200 : 60
      v += 800 * (exp(-((i - 25) / 2.2) ^ 2 / 2) + exp(-((i - 135) / 2.2) ^ 2 / 2))
      if (k >= 1) v += 200 * exp(-((i - 62) / 3) ^ 2 / 2)
      if (k >= 2) v += 200 * exp(-((i - 98) / 3) ^ 2 / 2)
      printf "%.4f,%.4f\n", 0.09 * i, v + 5 * cos(2.1 * i) } }' >"$1"
}
gen_scan "$work/relaxed.csv" 0 "Distance_(microns),Gray_Value"
gen_scan "$work/stretched.csv" 1 "X,Y"
gen_scan "$work/twice.csv" 2 ""
expect_success "linescan" "$SHELLBD" linescan "$work/relaxed.csv" \
  "$work/stretched.csv" "$work/twice.csv" -o "$work/counts.csv"
check "linescan: counts 0, 1, 2" test "$(awk 'NR > 1 && NF > 6 && $1 !~ /^mean/ { printf "%s", $8 }' "$work/out")" = "012"
check "linescan: mean 1 +- 0.58" grep -q 'mean peaks per scan: 1 +- 0.58' "$work/out"
check "linescan: counts.csv" test "$(grep -c '^"' "$work/counts.csv")" -eq 3
new_case_dir
{ echo "X,Y"; echo "0,100"; echo "0.09,oops"; echo "0.18,100"; } >"$work/badscan.csv"
expect_usage "linescan: a non-number" "badscan.csv:3: Y" \
  "$SHELLBD" linescan "$work/badscan.csv" -o "$dir/c.csv"
new_case_dir
awk 'BEGIN { print "X,Y"; for (i = 0; i < 50; i++) printf "%g,%g\n", 0.09 * i, 100 + i }' >"$work/ramp.csv"
expect_usage "linescan: no boundary peaks" "ramp.csv: fewer than two boundary" \
  "$SHELLBD" linescan "$work/ramp.csv" -o "$dir/c.csv"
new_case_dir
expect_usage "linescan: --threshold -1" "--threshold" \
  "$SHELLBD" linescan "$work/relaxed.csv" --threshold -1

# ---------------------------------------------------------------- buckling
jumpy="$work/jumpy"
mkdir "$jumpy"
gen_sweep "$jumpy" "$forces" 0.05
expect_success "buckling" "$SHELLBD" buckling "$jumpy/curve.csv" \
  --per-shell "$jumpy/shells.csv" -o "$jumpy/modes.csv"
check "buckling: the jump between 6 and 8 f0" grep -q 'F = 6..8 f0' "$work/out"
check "buckling: significant" grep -q 'significant: a buckling jump' "$work/out"
check "buckling: modes 2..5 rise" grep -q 'rising by > 3 SE: 2 3 4 5$' "$work/out"
check "buckling: modes.csv" grep -q '^beads,radius,kbond,kT,preset,direction,force,strain,strain_se,transverse_strain,transverse_strain_se,transverse,transverse_se,F0,F0_se' "$jumpy/modes.csv"
expect_success "buckling without a jump" "$SHELLBD" buckling "$good/curve.csv"
check "buckling: no jump in a smooth curve" grep -q 'not significant' "$work/out"
new_case_dir
cut -d, -f1-30 "$good/curve.csv" >"$work/nomodes.csv"
expect_usage "buckling: no mode columns" "no column 'f7'" \
  "$SHELLBD" buckling "$work/nomodes.csv" -o "$dir/m.csv"

# ---------------------------------------------------------------- plot
new_case_dir
SHELLBD_GNUPLOT="$work/no-such-gnuplot" "$SHELLBD" plot curve "$good/curve.csv" \
  -o "$dir/fig" >"$work/out" 2>"$work/err"
status=$?
check "plot without gnuplot: exit 1" test "$status" -eq 1
check "plot without gnuplot: one clear line" grep -q 'not found: install gnuplot' "$work/err"
check "plot without gnuplot: the data and script are written" \
  test -s "$dir/fig.dat" -a -s "$dir/fig-fit.dat" -a -s "$dir/fig.gp"
check "plot without gnuplot: no figure" test ! -e "$dir/fig.png"
new_case_dir
expect_usage "plot: unknown kind" "bogus" "$SHELLBD" plot bogus "$good/curve.csv" -o "$dir/f"
new_case_dir
expect_usage "plot: missing -o" "--output" "$SHELLBD" plot curve "$good/curve.csv"
# several curve files in one figure (Fig. 4B, D: filled against empty):
# each file's branch titled by its file's stem; the merged modes are those
# of each file drawn alone
cp "$good/curve.csv" "$work/smooth.csv"
cp "$jumpy/curve.csv" "$work/jumpy.csv"
new_case_dir
expect_success "plot curve, two files" "$SHELLBD" plot curve "$work/smooth.csv" \
  "$work/jumpy.csv" --no-render -o "$dir/two"
check "plot curve, two files: one block each, titled by file" \
  test "$(grep -c '^# smooth$\|^# jumpy$' "$dir/two.dat")" -eq 2
# a fitted branch has a line of 201 points, a refused one the point "0 0"
check "plot curve, two files: both fitted" \
  test "$(grep -c '^# smooth: Eq. 3$\|^# jumpy: Eq. 3$' "$dir/two-fit.dat")" -eq 2 \
  -a "$(grep -c '^[0-9]' "$dir/two-fit.dat")" -eq 402
check "plot curve, two files: the key names them" \
  grep -q "index 1 using 1:2:3 .* title 'jumpy'" "$dir/two.gp"
check "plot curve, two files: not titled Fig. 1A" \
  grep -q "^set title 'Tension-strain relations with Eq. 3 fits'$" "$dir/two.gp"
# --title replaces the default title, its quote doubled as gnuplot wants
new_case_dir
expect_success "plot curve --title" "$SHELLBD" plot curve "$work/smooth.csv" \
  --title "Fig. 2C, the shell's curves" --no-render -o "$dir/titled"
# (the script draws the figure twice, PNG then SVG: every title is it)
check "plot curve --title: the given title, quoted" \
  test "$(grep -c "^set title 'Fig. 2C, the shell''s curves'$" "$dir/titled.gp")" -eq 2 \
  -a "$(grep -c '^set title ' "$dir/titled.gp")" -eq 2
new_case_dir
expect_usage "plot: --title with a line break" "--title" \
  "$SHELLBD" plot curve "$work/smooth.csv" --title "$(printf 'a\nb')" -o "$dir/f"
expect_usage "plot: --title on another kind" "--title: applies to 'curve' only" \
  "$SHELLBD" plot scaling "$work/fits.csv" --title T -o "$dir/f"
expect_success "plot buckling, two files" "$SHELLBD" plot buckling \
  "$work/smooth.csv" "$work/jumpy.csv" --no-render -o "$dir/two"
check "plot buckling, two files: a modes panel each" \
  test "$(grep -c "^set title 'D: normalised Fourier modes (Eq. 8), \(smooth\|jumpy\)'$" "$dir/two.gp")" -eq 4 \
  -a "$(grep -c '^set multiplot layout 1,3$' "$dir/two.gp")" -eq 2
check "plot buckling, two files: one scale for the modes panels" \
  test "$(grep '^set yrange' "$dir/two.gp" | sort -u | wc -l)" -eq 1
expect_success "plot buckling, one file" "$SHELLBD" plot buckling \
  "$work/jumpy.csv" --no-render -o "$dir/one"
grep -v '^#' "$dir/one-modes.dat" >"$work/modes.one"
awk '/^$/ { blank++ } blank >= 2 && !/^#/ && !/^$/' "$dir/two-modes.dat" >"$work/modes.two"
check "plot buckling, two files: the second file's modes as drawn alone" \
  cmp -s "$work/modes.one" "$work/modes.two"
check "plot buckling, one file: no index in the modes panel" \
  test "$(grep -c "one-modes.dat' index" "$dir/one.gp")" -eq 0
new_case_dir
expect_usage "plot: a missing second file" "missing.csv" \
  "$SHELLBD" plot curve "$work/smooth.csv" "$work/missing.csv" -o "$dir/f"
new_case_dir
expect_usage "plot buckling: --branch beyond a file's branches" "smooth.csv has 1 branch" \
  "$SHELLBD" plot buckling "$work/smooth.csv" "$work/jumpy.csv" --branch 2 -o "$dir/f"
new_case_dir
expect_usage "plot scaling: one file only" "unexpected argument" \
  "$SHELLBD" plot scaling "$work/fits.csv" "$work/fits.csv" -o "$dir/f"
# the paper's exponents beside ours (it gives no prefactors: each line is
# drawn through the geometric centre of our points); the script holds the
# plots twice, once per terminal (PNG, SVG)
new_case_dir
expect_success "plot scaling, script only" "$SHELLBD" plot scaling "$work/fits.csv" \
  --no-render -o "$dir/s"
check "plot scaling: the paper's R^1, R^1, R^-1, R^-0.25 as dashed lines" \
  test "$(grep -o 'x\*\*(1) with lines dt 2' "$dir/s.gp" | wc -l)" -eq 4 \
  -a "$(grep -o 'x\*\*(-1) with lines dt 2' "$dir/s.gp" | wc -l)" -eq 2 \
  -a "$(grep -o 'x\*\*(-0.25) with lines dt 2' "$dir/s.gp" | wc -l)" -eq 2
# the spectrum of paper_t0: one line per (preset, N, state), the paper's
# n^-1 through the geometric centre (n = 2..8) of the last steady state:
# f_n = 0.01 n at N = 100 (the built one twice that), so the prefactor is
# exp(mean ln(0.01 n) + mean ln n) = 0.01 exp(2 mean ln n), mean over 2..8
awk 'BEGIN {
  printf "preset,beads,radius,shell,state"
  for (n = 0; n <= 8; n++) printf ",f%d", n
  print ""
  for (s = 0; s < 2; s++) {
    printf "paper,100,2.2,%d,built", s
    for (n = 0; n <= 8; n++) printf ",%.17g", 0.02 * (n + 1)
    print ""
    printf "paper,100,2.2,%d,steady_state_F0", s
    for (n = 0; n <= 8; n++) printf ",%.17g", 0.01 * n
    print ""
  } }' > "$work/spectrum.csv"
new_case_dir
expect_success "plot spectrum, script only" "$SHELLBD" plot spectrum "$work/spectrum.csv" \
  --no-render -o "$dir/sp"
check "plot spectrum: two groups, the mean of two shells each" \
  test "$(grep -c 'mean of 2 shells' "$dir/sp.dat")" -eq 2
check "plot spectrum: the steady state's f_4 is 0.04" \
  test "$(awk '/steady state/ { g = 1 } g && $1 == 4 { printf "%.12g", $2 }' "$dir/sp.dat")" = 0.04
prefactor=$(awk 'BEGIN { for (n = 2; n <= 8; n++) s += log(n); printf "%.6g", 0.01 * exp(2 * s / 7) }')
check "plot spectrum: the paper's n^-1 drawn through the steady state's n = 2..8" \
  test "$(grep -o '[0-9.e+-]*/x with lines dt 3' "$dir/sp.gp" | head -n 1 | awk -F/ '{ printf "%.6g", $1 }')" = "$prefactor"
new_case_dir
expect_usage "plot spectrum: the columns it needs" "needs columns beads, state" \
  "$SHELLBD" plot spectrum "$good/curve.csv" -o "$dir/sp"
new_case_dir
expect_usage "plot curve: at most 8 files" "unexpected argument" \
  "$SHELLBD" plot curve "$work/smooth.csv" "$work/smooth.csv" "$work/smooth.csv" \
  "$work/smooth.csv" "$work/smooth.csv" "$work/smooth.csv" "$work/smooth.csv" \
  "$work/smooth.csv" "$work/jumpy.csv" -o "$dir/f"
if command -v gnuplot >/dev/null 2>&1; then
  out="$work/figs"
  mkdir "$out"
  expect_success "plot curve" "$SHELLBD" plot curve "$good/curve.csv" -o "$out/f1a"
  expect_success "plot scaling" "$SHELLBD" plot scaling "$work/fits.csv" -o "$out/f1bcd"
  expect_success "plot buckling" "$SHELLBD" plot buckling "$jumpy/curve.csv" -o "$out/f2bd"
  expect_success "plot experiment" "$SHELLBD" plot experiment "$work/exp.csv" -o "$out/f4a"
  expect_success "plot curve, two files" "$SHELLBD" plot curve "$work/smooth.csv" \
    "$work/jumpy.csv" -o "$out/f4b"
  expect_success "plot buckling, two files" "$SHELLBD" plot buckling \
    "$work/smooth.csv" "$work/jumpy.csv" -o "$out/f4d"
  for f in f1a f1bcd f2bd f4a f4b f4d; do
    check "plot $f: PNG and SVG" test -s "$out/$f.png" -a -s "$out/$f.svg"
    check "plot $f: no temporaries" test ! -e "$out/$f.png.part" -a ! -e "$out/$f.gnuplot.log"
  done
else
  echo "gnuplot not installed: rendering not tested"
fi

test_end
