#!/bin/sh
# tests/cli_errors.sh: the shellbd program on bad input and on a few good
# ones.  Every bad input must give exit status 2, exactly one line on
# stderr naming the offending option (or file:line), and leave no file
# behind (not even a temporary).  The good cases: a build + info round
# trip with every key info promises, a short run, --help of every command
# and --version.
#
# Run by `make check` with SHELLBD (the built program) and srcdir set;
# standalone: sh tests/cli_errors.sh from the build tree (SHELLBD defaults
# to ./shellbd).  Exit 0 when every case passes; last line "N passed, M failed".

SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}

test_name=cli_errors
# shellcheck source=tests/lib.sh
. "$srcdir/tests/lib.sh"

# ---------------------------------------------------------------- build
new_case_dir
expect_usage "build --beads 0" "--beads" \
  "$SHELLBD" build --beads 0 --radius 1.414 -o "$dir/s.net"
new_case_dir
expect_usage "build --beads -5" "--beads" \
  "$SHELLBD" build --beads -5 --radius 1.414 -o "$dir/s.net"
new_case_dir
expect_usage "build --beads abc" "--beads" \
  "$SHELLBD" build --beads abc --radius 1.414 -o "$dir/s.net"
new_case_dir
expect_usage "build --radius 0" "--radius" \
  "$SHELLBD" build --beads 40 --radius 0 -o "$dir/s.net"
new_case_dir
expect_usage "build --radius nan" "--radius" \
  "$SHELLBD" build --beads 40 --radius nan -o "$dir/s.net"
new_case_dir
expect_usage "build --kbond -1" "--kbond" \
  "$SHELLBD" build --beads 40 --radius 1.414 --kbond -1 -o "$dir/s.net"
new_case_dir
expect_usage "build --dt 0" "--dt" \
  "$SHELLBD" build --beads 40 --radius 1.414 --dt 0 -o "$dir/s.net"
new_case_dir
expect_usage "build --z 9 --zmax 8" "--z" \
  "$SHELLBD" build --beads 40 --radius 1.414 --z 9 --zmax 8 -o "$dir/s.net"
new_case_dir
expect_usage "build --beads 5 (too few for z = 6)" "--beads" \
  "$SHELLBD" build --beads 5 --radius 1.414 -o "$dir/s.net"
new_case_dir
expect_usage "build unknown option" "--bogus" \
  "$SHELLBD" build --beads 40 --radius 1.414 --bogus 3 -o "$dir/s.net"
new_case_dir
expect_usage "build missing -o" "-o" \
  "$SHELLBD" build --beads 40 --radius 1.414
new_case_dir
expect_usage "build --preset unknown" "--preset" \
  "$SHELLBD" build --beads 40 --radius 1.414 --preset bogus -o "$dir/s.net"
new_case_dir
expect_usage "build --rng unknown" "--rng" \
  "$SHELLBD" build --beads 40 --radius 1.414 --rng bogus -o "$dir/s.net"
new_case_dir
expect_usage "build -o into a missing directory" "nodir" \
  "$SHELLBD" build --beads 40 --radius 1.414 -o "$dir/nodir/s.net"
new_case_dir
expect_usage "unknown command" "bogus" "$SHELLBD" bogus

# ---------------------------------------------------------------- a valid network
# N = 40, R = 1.414 (sigma = N / R^2 = 20); tau-build 1 keeps it fast.
net="$work/shell.net"
if "$SHELLBD" build --beads 40 --radius 1.414 --tau-build 1 -o "$net" \
     >"$work/build.out" 2>"$work/build.err" && [ -s "$net" ] \
   && [ ! -s "$work/build.err" ]; then
  pass
else
  fail "build of the test network: $(cat "$work/build.err")"
fi

if "$SHELLBD" info "$net" >"$work/info.out" 2>"$work/info.err"; then
  pass
else
  fail "info of the test network: $(cat "$work/info.err")"
fi
for key in beads bonds mean_degree min_degree max_degree connectivity_bonds \
           components poles radius mean_radius energy energy_bond \
           energy_repulsion species mixing seed degree_histogram; do
  if grep -q "^$key: ." "$work/info.out"; then
    pass
  else
    fail "info does not print '$key: <value>'"
  fi
done
if grep -q '^beads: 40$' "$work/info.out" \
   && grep -q '^components: 1$' "$work/info.out"; then
  pass
else
  fail "info: expected 'beads: 40' and 'components: 1'"
fi

# corrupt NAME AWK-PROGRAM: a copy of the test network through awk; fails
# the case when the copy came out identical (the corruption missed).
corrupt() {
  awk "$2" "$net" >"$work/$1" || return 1
  if cmp -s "$net" "$work/$1"; then
    fail "corruption '$1' did not change the file"
    return 1
  fi
  return 0
}

positions_line=$(grep -n '^\[positions\]' "$net" | cut -d: -f1)
head -n "$((positions_line + 5))" "$net" >"$work/truncated.net"
if corrupt nan.net \
     'after == 1 { $1 = "nan"; after = 0 }
      /^\[positions\]/ { after = 1 }
      { print }'; then
  new_case_dir
  expect_usage "info on a NaN coordinate" "nan.net:[0-9]" \
    "$SHELLBD" info "$work/nan.net"
fi
if corrupt badbond.net \
     'after == 1 { $1 = "99999"; after = 0 }
      /^\[bonds\]/ { after = 1 }
      { print }'; then
  new_case_dir
  expect_usage "info on a bad bond index" "badbond.net:[0-9]" \
    "$SHELLBD" info "$work/badbond.net"
fi
if corrupt version.net \
     '/^format *= *shellbd-network/ { sub(/[0-9]+ *$/, "99") }
      { print }'; then
  new_case_dir
  expect_usage "info on a wrong format version" "version.net:[0-9]" \
    "$SHELLBD" info "$work/version.net"
fi
new_case_dir
expect_usage "info on a truncated file" "truncated.net:[0-9]" \
  "$SHELLBD" info "$work/truncated.net"
new_case_dir
expect_usage "info on a missing file" "missing.net" \
  "$SHELLBD" info "$work/missing.net"
new_case_dir
expect_usage "info without a file" "network file" "$SHELLBD" info

# ---------------------------------------------------------------- run
new_case_dir
expect_usage "run --time 0" "--time" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 0 -o "$dir/s.csv"
new_case_dir
expect_usage "run --dt -1" "--dt" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 1 --dt -1 -o "$dir/s.csv"
new_case_dir
expect_usage "run --force nan" "--force" \
  "$SHELLBD" run "$net" --force nan --kT 0.001 --time 1 -o "$dir/s.csv"
new_case_dir
expect_usage "run missing --kT" "--kT" \
  "$SHELLBD" run "$net" --force 1 --time 1 -o "$dir/s.csv"
new_case_dir
expect_usage "run --preset authors-code --kT 0" "--kT" \
  "$SHELLBD" run "$net" --force 1 --kT 0 --time 1 --preset authors-code \
  -o "$dir/s.csv"
new_case_dir
expect_usage "run --rng unknown" "--rng" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 1 --rng bogus -o "$dir/s.csv"
new_case_dir
expect_usage "run --skin -1" "--skin" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 1 --skin -1 -o "$dir/s.csv"
new_case_dir
expect_usage "run --skin autox" "--skin" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 1 --skin autox -o "$dir/s.csv"
new_case_dir
expect_usage "reference bd missing --kT" "--kT" \
  "$SHELLBD" reference bd "$net" -o "$dir/t.csv"
new_case_dir
expect_usage "reference bd --steps 0" "--steps" \
  "$SHELLBD" reference bd "$net" --kT 1 --steps 0 -o "$dir/t.csv"
new_case_dir
expect_usage "reference bd --noise-output = -o" "--noise-output" \
  "$SHELLBD" reference bd "$net" --kT 1 --noise-output "$dir/t.csv" -o "$dir/t.csv"
new_case_dir
expect_usage "run -o into a missing directory" "nodir" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 0.01 --sample-every 0.005 \
  -o "$dir/nodir/s.csv"
new_case_dir
expect_usage "run --xyz into a missing directory" "nodir" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 0.01 --sample-every 0.005 \
  -o "$dir/s.csv" --xyz "$dir/nodir/t.xyz"
new_case_dir
expect_usage "run on a NaN coordinate" "nan.net:[0-9]" \
  "$SHELLBD" run "$work/nan.net" --force 1 --kT 0.001 --time 0.01 --sample-every 0.005 \
  -o "$dir/s.csv"

# A blow-up is a runtime failure (status 1) and leaves none of the run's
# outputs, only the state before the failing step beside -o
# (<output>.lastgood.net).  dt = 0.001 (below the stability bound, which
# refuses dt = 0.05 up front: tests/numeric_faults.sh) with F = 1000 moves
# a pole bead by 1 a in the first step.
new_case_dir
"$SHELLBD" run "$net" --force 1000 --kT 0.001 --time 1 --dt 0.001 \
  -o "$dir/s.csv" --final "$dir/f.net" --xyz "$dir/t.xyz" \
  >"$work/stdout" 2>"$work/stderr"
status=$?
if [ "$status" -eq 1 ] && [ "$(lines_of "$work/stderr")" -eq 1 ] \
   && grep -q "step .*last good state saved" "$work/stderr" \
   && [ "$(ls -A "$dir")" = "s.csv.lastgood.net" ]; then
  pass
else
  fail "run blow-up: exit status $status, files '$(ls -A "$dir")', stderr: $(cat "$work/stderr")"
fi

# A short good run: 100 steps sampled every 10; header, columns, rows.
series="$work/series.csv"
if "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 0.05 \
     --sample-every 0.005 -o "$series" --final "$work/final.net" \
     >"$work/run.out" 2>"$work/run.err"; then
  pass
else
  fail "short run: $(cat "$work/run.err")"
fi
columns='time,extension,pole_distance,transverse_y,transverse_z,f0,f1,f2,f3,f4,f5,f6,f7,f8,energy'
if grep -q "^$columns\$" "$series" 2>/dev/null \
   && [ "$(grep -c -v '^#' "$series")" -eq 12 ] \
   && grep -q '^# steps = 100$' "$series" \
   && grep -q '^# network\.' "$series"; then
  pass
else
  fail "short run: series.csv lacks the column line, 11 rows or the header"
fi
if "$SHELLBD" info "$work/final.net" 2>/dev/null | grep -q '^meta.run.steps: 100$'; then
  pass
else
  fail "short run: the --final network lacks run.steps"
fi

# ---------------------------------------------------------------- solve --descent
new_case_dir
expect_usage "solve --descent unknown" "--descent" \
  "$SHELLBD" solve "$net" --force 0 --descent bogus -o "$dir/c.csv"
# The minimiser settles F = 0 (method minimize), continuation's Newton the
# next tension; the summary counts minimize rows and the header records it.
if "$SHELLBD" solve "$net" --force 0,1 --descent minimize -o "$work/m.csv" \
     >"$work/m.out" 2>"$work/m.err" \
   && grep -q '^minimize: [1-9]' "$work/m.out" \
   && ! grep -q '^cvode:' "$work/m.out" \
   && grep -q '^# descent = minimize' "$work/m.csv" \
   && grep -v '^#' "$work/m.csv" | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        $c["method"] == "minimize" { m++ } END { exit m < 1 }'; then
  pass
else
  fail "solve --descent minimize: $(cat "$work/m.err") $(cat "$work/m.out")"
fi
# The default, auto, keeps the flow for a shell without polymer beads.
if "$SHELLBD" solve "$net" --force 0 -o "$work/a.csv" >"$work/a.out" 2>"$work/a.err" \
   && grep -q '^cvode: ' "$work/a.out" \
   && grep -q '^# descent = flow' "$work/a.csv" \
   && grep -q '^# descent_chosen_by = auto' "$work/a.csv"; then
  pass
else
  fail "solve --descent auto on a shell: $(cat "$work/a.err")"
fi
# ---------------------------------------------------------------- solve --lanczos-vectors
new_case_dir
expect_usage "solve --lanczos-vectors 1" "--lanczos-vectors" \
  "$SHELLBD" solve "$net" --force 0 --lanczos-vectors 1 -o "$dir/c.csv"
# Two Lanczos vectors do not converge on a shell's spectrum, so both
# eigenvalue columns of both rows come from the dense fallback (4 in the
# summary) and equal those of --eigen dense exactly: the same dsyevr on the
# same states (the rigid shell's stability needs no Lanczos, so the two
# runs visit the same states).
if "$SHELLBD" solve "$net" --force 0,1 --lanczos-vectors 2 -o "$work/l2.csv" \
     >"$work/l2.out" 2>"$work/l2.err" \
   && "$SHELLBD" solve "$net" --force 0,1 --eigen dense -o "$work/ld.csv" \
     >/dev/null 2>&1 \
   && grep -q '^lambda_dense_fallbacks: 4$' "$work/l2.out" \
   && grep -v '^#' "$work/l2.csv" | cut -d, -f15,19 >"$work/l2.cols" \
   && grep -v '^#' "$work/ld.csv" | cut -d, -f15,19 >"$work/ld.cols" \
   && [ "$(head -1 "$work/l2.cols")" = "lambda_min,lambda_shape" ] \
   && [ "$(lines_of "$work/l2.cols")" -eq 3 ] \
   && cmp -s "$work/l2.cols" "$work/ld.cols"; then
  pass
else
  fail "solve --lanczos-vectors 2: the dense fallback: $(cat "$work/l2.err") $(cat "$work/l2.out")"
fi
new_case_dir
expect_usage "relax --method unknown" "--method" \
  "$SHELLBD" relax "$net" --force 0 --method bogus -o "$dir/r.net"
if "$SHELLBD" relax "$net" --force 0.5 --method minimize -o "$work/r.net" \
     >"$work/r.out" 2>"$work/r.err" \
   && grep -q '^method: minimize$' "$work/r.out" \
   && grep -q '^minimize_steps: [0-9]' "$work/r.out" \
   && "$SHELLBD" info "$work/r.net" 2>/dev/null | grep -q '^meta.relax.method: minimize$'; then
  pass
else
  fail "relax --method minimize: $(cat "$work/r.err")"
fi

# ---------------------------------------------------------------- help, version
for command in build info run demo; do
  if "$SHELLBD" "$command" --help >"$work/help.out" 2>&1 \
     && grep -q "usage: shellbd $command" "$work/help.out"; then
    pass
  else
    fail "$command --help: exit status or usage line"
  fi
done
for option in --beads --radius --z --zmax --kbond --kexc --seed --preset \
              --tau-build --dt --rng; do
  if "$SHELLBD" build --help | grep -q -e "$option .*default\|$option .*required"; then
    pass
  else
    fail "build --help does not list $option with its default"
  fi
done
if "$SHELLBD" --help >"$work/help.out" 2>&1 && grep -q demo "$work/help.out" \
   && "$SHELLBD" help >/dev/null 2>&1; then
  pass
else
  fail "shellbd --help / shellbd help"
fi
if "$SHELLBD" --version 2>&1 | grep -q '^shellbd [0-9][0-9]*\.[0-9][0-9]*\.[0-9][0-9]*$'; then
  pass
else
  fail "--version: expected 'shellbd X.Y.Z'"
fi

# ---------------------------------------------------------------- unsafe inputs refused
# Silent acceptance (item 4): a pair bonded twice, in either order; poles
# that are one bead; an import of an empty bond list.
awk '/^bonds = /{ $3 = $3 + 1 } { print } /^\[bonds\]$/ { getline; print; print }' \
  "$net" >"$work/dup.net"
new_case_dir
expect_usage "a bond repeated" "dup.net:[0-9]*: bonds: .* repeats the bond of line" \
  "$SHELLBD" info "$work/dup.net"
awk '/^bonds = /{ $3 = $3 + 1 } { print }
     /^\[bonds\]$/ { getline; print; t = $1; $1 = $2; $2 = t; print }' \
  "$net" >"$work/reversed.net"
new_case_dir
expect_usage "a bond repeated reversed (j i)" "reversed.net:[0-9]*: bonds: .* repeats the bond of line" \
  "$SHELLBD" run "$work/reversed.net" --force 1 --kT 0.001 --time 0.01 \
  --sample-every 0.005 -o "$dir/s.csv"
pole=$(sed -n 's/^pole_min = //p' "$net")
sed "s/^pole_max = .*/pole_max = $pole/" "$net" >"$work/pole.net"
new_case_dir
expect_usage "pole_min = pole_max" "pole_min = pole_max = $pole" \
  "$SHELLBD" run "$work/pole.net" --force 1 --kT 0.001 --time 0.01 \
  --sample-every 0.005 -o "$dir/s.csv"
"$SHELLBD" export "$net" --format xyz -o "$work/x.xyz" >/dev/null 2>&1 \
  || fail "export of the test network to XYZ"
grep '^#' "$work/x.bonds" | grep -v '^# bonds = ' >"$work/empty.bonds"
new_case_dir
expect_usage "import an empty bond list" "empty.bonds: no bonds: the list is empty" \
  "$SHELLBD" import "$work/x.xyz" --bonds "$work/empty.bonds" -o "$dir/s.net"
{ grep -v '^# bonds = ' "$work/x.bonds"; grep -v '^#' "$work/x.bonds" | sed -n 2p; } \
  >"$work/dup.bonds"
new_case_dir
expect_usage "import a bond listed twice" "dup.bonds:[0-9]*: the pair .* is bonded already (line" \
  "$SHELLBD" import "$work/x.xyz" --bonds "$work/dup.bonds" -o "$dir/s.net"

# Messages (item 5): a bead list 3 short is reported where it ends.
awk '/^\[positions\]$/ { print; p = 1; next } /^\[bonds\]$/ { p = 0 }
     p { n++; if (n > 37) next } { print }' "$net" >"$work/short.net"
new_case_dir
expect_usage "a bead list 3 short" "short.net:[0-9]*: positions: '\\[bonds\\]' after 37 of 40 beads" \
  "$SHELLBD" info "$work/short.net"

# compare (item 6): a NaN key is bad input; a quantity without any compared
# cell is "not compared", and that is not agreement (exit 1).
printf 'force,extension\n0,1\n1,2\n' >"$work/ref.csv"
printf 'force,extension\nnan,1\n1,2\n' >"$work/nankey.csv"
printf 'force,extension\n5,1\n6,2\n' >"$work/other.csv"
new_case_dir
expect_usage "compare: a NaN key" "nankey.csv:2: key column 'force': 'nan' is not a key" \
  "$SHELLBD" compare "$work/ref.csv" "$work/nankey.csv"
"$SHELLBD" compare "$work/ref.csv" "$work/other.csv" >"$work/stdout" 2>"$work/stderr"
status=$?
if [ "$status" -eq 1 ] && grep -q '^extension .* NOT COMPARED$' "$work/stdout" \
   && grep -q '^2 quantities: 0 agree, 1 disagree, 1 not compared (no cell);' "$work/stdout"; then
  pass
else
  fail "compare with no row matched: exit $status: $(cat "$work/stdout")"
fi

# Small (item 7): hexadecimal is not a number; an option given twice is
# refused (docs/formats.md).
new_case_dir
expect_usage "run --force 0x10" "--force: expected a finite number, got '0x10'" \
  "$SHELLBD" run "$net" --force 0x10 --kT 0.001 --time 1 -o "$dir/s.csv"
new_case_dir
expect_usage "build --radius 0x1.8p0" "--radius" \
  "$SHELLBD" build --beads 40 --radius 0x1.8p0 -o "$dir/s.net"
sed 's/^0\.\([0-9]\)/0x0\1/' "$net" | awk '/^\[positions\]$/ { print; getline; $1 = "0x1"; print; next } { print }' \
  >"$work/hex.net"
new_case_dir
expect_usage "a network coordinate 0x1" "hex.net:[0-9]*: positions: x: expected a finite number, got '0x1'" \
  "$SHELLBD" info "$work/hex.net"
new_case_dir
expect_usage "run --force given twice" "--force: given more than once" \
  "$SHELLBD" run "$net" --force 1 --kT 0.001 --force 2 --time 1 -o "$dir/s.csv"
new_case_dir
expect_usage "build -o given twice" "-o: given more than once" \
  "$SHELLBD" build --beads 40 --radius 1.414 -o "$dir/a.net" -o "$dir/b.net"
# the two options made to be repeated are not refused as such
for repeated in "import $work/x.xyz --bonds $work/x.bonds --species a:1:100 --species b:1:100 -o $work/sp.net" \
                "reference forces $net --state stretch:0.05@3.7 --state wave:0.02@1.5 -o $work/st.csv"; do
  # shellcheck disable=SC2086
  "$SHELLBD" $repeated >/dev/null 2>"$work/stderr"
  if grep -q "given more than once" "$work/stderr"; then
    fail "${repeated%% *}: a repeatable option refused as repeated: $(cat "$work/stderr")"
  else
    pass
  fi
done
new_case_dir
expect_usage "sweep --quiet given twice" "--quiet: given more than once" \
  "$SHELLBD" sweep --beads 20 --radius 1 --force 0,1 --shells 1 --tau-build 0.2 \
  --tau-zero 0.05 --tau-sim 0.05 --window 0.1 --sample-every 0.01 --quiet --quiet \
  -o "$dir/c.csv"

test_end
