#!/bin/sh
# verify/report.sh RESULTS "GROUPS": docs/verification.md on stdout, from
# the TSV files of the verification groups (verify/verify.h) in
# RESULTS/full/ and RESULTS/fast/.  For each group the full tier is used
# when it has run (in RESULTS/full/, else in the committed archive
# verify/results/full/), else the fast tier; each row names its tier.  The
# sentences on why a claim is not reproduced (or is reproduced only by a
# weak test), or a correctness check failed, come from verify/findings.txt
# (lines "id<TAB>tier<TAB>quotes<TAB>sentence"), written by hand from the
# measurements: a note is printed only beside the row of its id and tier,
# and "quotes" lists the row's numbers the sentence quotes (measured=...,
# se=..., ci_low=..., ci_high=..., or "-"): the report refuses (exit 1) a
# note whose quoted number no longer matches its row to the digits quoted,
# so that no frozen sentence stands beside a rerun's numbers.
# Exit status 1 when a group has no results in either tier.
results=$1
groups=$2
figures=${3:-}    # a directory for the figures, drawn with $SHELLBD plot
srcdir=${srcdir:-$(dirname "$0")/..}
# (both overridable, for tests/report_findings.sh)
findings=${SHELLBD_VERIFY_FINDINGS:-$srcdir/verify/findings.txt}
# the committed full-tier results (make verify-archive), used for a group
# whose full tier has not run in this build
archive=${SHELLBD_VERIFY_ARCHIVE:-$srcdir/verify/results/full}
rows=$(mktemp "${TMPDIR:-/tmp}/report.XXXXXX") || exit 1
trap 'rm -f "$rows"' EXIT
missing=""
tiers=""
partial=""
for g in $groups; do
  name=$(basename "$g" .sh)
  if [ -f "$results/full/$name.tsv" ]; then f="$results/full/$name.tsv"; t=full
  elif [ -f "$archive/$name.tsv" ]; then f="$archive/$name.tsv"; t=full
  elif [ -f "$results/fast/$name.tsv" ]; then f="$results/fast/$name.tsv"; t=fast
  else missing="$missing $name"; continue; fi
  tiers="$tiers $name:$t"
  cat "$f" >> "$rows"
  # a full tier under way, kept across builds by verify/partial.sh
  if [ $t = fast ] && [ -d "$archive/partial/$name" ]; then
    done_n=$(find "$archive/partial/$name" -name 'result-*.csv' | wc -l)
    running_n=$(find "$archive/partial/$name" -name 'checkpoint-*.txt' | wc -l)
    partial="$partial${partial:+; }\`$name\`: $((done_n)) tension results and $((running_n)) checkpoints"
  fi
done
if [ -n "$missing" ]; then
  echo "report.sh: no results for:$missing (run make check or make verify)" >&2
  exit 1
fi
[ -f "$findings" ] || findings=/dev/null
headline=${SHELLBD_VERIFY_HEADLINE:-$srcdir/verify/headline.txt}
[ -f "$headline" ] || headline=/dev/null

awk -F'\t' -v tiers="$tiers" -v partial="$partial" -v date="$(date -u +%Y-%m-%d)" \
    -v findings="$findings" -v headline="$headline" '
function cell(s) { gsub(/\|/, "\\|", s); return s }
function num(m, se, u) { return (se == "-" || se == "" ? m : m " ± " se) (u == "" ? "" : " " u) }
function numeric(x) { return x ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
function abs(x) { return x < 0 ? -x : x }
function ci(i) { return f[i, 16] == "-" || f[i, 16] == "" ? "none" : "[" f[i, 16] ", " f[i, 17] "]" }
# the reading of a row: the preset its id names, else "both" (no preset)
function reading(i) { return f[i, 1] ~ /-authors-code(-|$)/ ? "authors-code" : f[i, 1] ~ /-paper(-|$)/ ? "paper" : "either" }
# does the quoted text q (as written in a note) match the value v to the
# digits it was written with?  q = 0.0529 matches 0.05291 and 0.05288.
function matches(q, v,    d, e, m, scale) {
  if (!numeric(q) || !numeric(v)) return q == v
  m = q; sub(/[eE].*/, "", m); e = (q ~ /[eE]/) ? substr(q, index(tolower(q), "e") + 1) + 0 : 0
  d = index(m, ".") ? length(m) - index(m, ".") : 0
  scale = 0.5 * 10 ^ (e - d)
  return abs(v - q) <= scale * (1 + 1e-9)
}
# Verification item 14: the rows measured under both presets, id "...-paper..."
# against the same id with "-authors-code".  Two values differ when their
# difference exceeds 3 SE of it (the SEs in quadrature, as for independent
# ensembles) or, for two exact values, the larger tolerance of
# the two checks (the resolution the check itself claims).
function presets(    i, j, id, a, b, d, se, differs, only, pairs, ndiffer) {
  print ""
  print "## The two presets"
  print ""
  print "Rows measured under both presets (`paper` and `authors-code`, docs/model.md),"
  print "side by side.  The two differ when their difference exceeds 3 SE of it"
  print "(the SEs in quadrature, as for independent ensembles), or, for exact values, the"
  print "larger tolerance of the two checks.  What the presets change is in"
  print "docs/model.md (\"Presets\") and, for the nucleus, docs/nucleus.md (\"The two"
  print "presets\"); why a claim is or is not reproduced, in the notes above."
  print ""
  for (i = 1; i <= n; i++) {
    id = f[i, 1]
    if (id !~ /-paper(-|$)/) continue
    sub(/-paper/, "-authors-code", id)
    for (j = 1; j <= n && f[j, 1] != id; j++) ;
    if (j > n) { only = only (only == "" ? "" : ", ") "`" f[i, 1] "` (" f[i, 5] ")"; continue }
    if (!pairs++) {
      print "| # | claim or check (paper preset) | paper | authors-code | authors-code − paper | verdicts | differ |"
      print "|---|---|---|---|---|---|---|"
    }
    a = f[i, 9]; b = f[j, 9]
    if (numeric(a) && numeric(b)) {
      d = b - a
      se = sqrt((numeric(f[i, 10]) ? f[i, 10]^2 : 0) + (numeric(f[j, 10]) ? f[j, 10]^2 : 0))
      if (!numeric(f[i, 10]) && !numeric(f[j, 10]))
        differs = f[i, 4] == "correctness" ? abs(d) > (f[i, 11] + 0 > f[j, 11] + 0 ? f[i, 11] + 0 : f[j, 11] + 0) : d != 0
      else
        differs = abs(d) > 3 * se
      d = sprintf("%.4g", d) (se > 0 ? sprintf(" ± %.2g", se) : "") (f[i, 12] == "" ? "" : " " f[i, 12])
      ndiffer += differs
    } else { d = "–"; differs = -1 }
    printf "| %s | %s | %s | %s | %s | %s / %s | %s |\n", f[i, 3], cell(f[i, 7]), \
      num(a, f[i, 10], f[i, 12]), num(b, f[j, 10], f[j, 12]), d, f[i, 6], f[j, 6], \
      differs < 0 ? "–" : differs ? "**yes**" : "no"
  }
  if (!pairs) print "No row has been measured under both presets yet."
  else printf "\nThe presets differ in %d of these %d rows.\n", ndiffer, pairs
  if (only != "") {
    print ""
    print "Measured under the paper preset only, in the tier shown (`paper_claims` and"
    print "`buckling_kt` add `authors-code` in their full tier): " only "."
  }
}
# The scale of a row, from its method: "N = ..." or the "--radius ..." of a sweep.
function row_scale(i,    m) {
  if (match(f[i, 15], /N = [0-9][0-9,]*[0-9]/)) return substr(f[i, 15], RSTART, RLENGTH)
  if (match(f[i, 15], /--radius [0-9][0-9.,]*/)) return "R = " substr(f[i, 15], RSTART + 9, RLENGTH - 9)
  return ""
}
# The cell of the headline for the row of id (with the preset appended
# unless the id exists as it is): estimate, CI, verdict, tier and scale.
function hcell(id, preset,    i, j, s, best) {
  if (id == "-") return "–"
  # the row of the id with its preset, else as it is; a full-tier row
  # before a fast one
  for (j = 0; j < 2; j++) {
    best = 0
    for (i = 1; i <= n; i++)
      if (f[i, 4] == "replication" && f[i, 1] == (j ? id : id "-" preset) \
          && (!best || f[i, 5] == "full" && f[best, 5] != "full")) best = i
    if (best) break
  }
  if (!best) return "not measured"
  i = best
  s = row_scale(i)
  return sprintf("%s, CI %s: **%s** (%s%s%s)", num(f[i, 9], f[i, 10], f[i, 12]), ci(i), \
    f[i, 6], f[i, 5], s == "" ? "" : ", " s, j ? ", either reading" : "")
}
# The T = 0 cell: the row of the paper preset, and that of authors-code where
# the presets differ at T = 0 (the nucleus build)
function t0cell(id,    a, i) {
  a = hcell(id, "paper")
  if (id == "-") return a
  for (i = 1; i <= n; i++) if (f[i, 4] == "replication" && f[i, 1] == id "-authors-code")
    return "paper: " a "<br>authors-code: " hcell(id, "authors-code")
  return a
}
function headline_table(    line, part, m) {
  m = 0
  while ((getline line < headline) > 0) {
    if (line ~ /^#/ || line == "") continue
    if (split(line, part, "\t") != 5) continue
    if (!m++) {
      print ""
      print "## The answer, claim by claim"
      print ""
      print "Each claim of the paper under each reading: the T = 0 tier (the paper preset, and"
      print "authors-code where its construction was run too),"
      print "the authors-code reading and the paper reading at their temperatures; in each cell"
      print "our estimate, its 95 % CI, the verdict, the tier (fast: tiny shells, decides"
      print "nothing about the paper'\''s systems; full: the paper'\''s scale) and the sizes."
      print "The rows behind the cells, with margins and methods, follow."
      print ""
      print "| claim | paper | T = 0 | authors-code | paper, thermal |"
      print "|---|---|---|---|---|"
    }
    printf "| %s | %s | %s | %s | %s |\n", cell(part[1]), part[2], t0cell(part[3]), \
      hcell(part[4], "authors-code"), hcell(part[5], "paper")
  }
}
BEGIN {
  line_no = 0
  while ((getline line < findings) > 0) {
    line_no++
    if (line ~ /^#/ || line == "") continue
    if (split(line, part, "\t") < 4) { printf "report.sh: %s:%d: expected id<TAB>tier<TAB>quotes<TAB>sentence\n", findings, line_no > "/dev/stderr"; bad = 1; continue }
    k = part[1] SUBSEP part[2]
    why[k] = part[4]; quotes[k] = part[3]; note_line[k] = line_no
  }
}
{ n++; for (k = 1; k <= 17; k++) f[n, k] = (k > NF ? "-" : $k)
  count[$5, reading(n), $6]++; total[$6]++
  if ($4 == "replication") claims[$5] = claims[$5] " " reading(n) }
END {
  # a note quoting numbers that no longer match its row is refused
  for (i = 1; i <= n; i++) {
    k = f[i, 1] SUBSEP f[i, 5]
    if (!(k in why) || quotes[k] == "-") continue
    m = split(quotes[k], q, " ")
    for (j = 1; j <= m; j++) {
      split(q[j], kv, "=")
      col = kv[1] == "measured" ? 9 : kv[1] == "se" ? 10 : kv[1] == "ci_low" ? 16 : kv[1] == "ci_high" ? 17 : 0
      if (col == 0) { printf "report.sh: %s:%d: %s (%s tier): unknown quote \"%s\"\n", findings, note_line[k], f[i, 1], f[i, 5], q[j] > "/dev/stderr"; bad = 1; continue }
      if (!matches(kv[2], f[i, col])) {
        printf "report.sh: %s:%d: %s (%s tier): the note quotes %s = %s, the row has %s: rewrite the note from the new numbers\n", \
          findings, note_line[k], f[i, 1], f[i, 5], kv[1], kv[2], f[i, col] > "/dev/stderr"
        bad = 1
      }
    }
  }
  if (bad) exit 1
  print "# Verification report"
  print ""
  print "Generated by `make verify-report` on " date " from the results of the"
  print "verification suite (verify/README.md).  The fast tier runs in"
  print "`make check` on small systems; the full tier (`make verify`) at the"
  print "paper'\''s scale.  Each row names the tier it comes from; by group:"
  print ""
  m = split(tiers, gt, " ")
  line = ""
  for (k = 1; k <= m; k++) { split(gt[k], p, ":"); line = line (k > 1 ? ", " : "") "`" p[1] "` " p[2] }
  print line "."
  if (tiers ~ /:fast/) {
    print ""
    print "The groups marked fast have not been run at the paper'\''s scale: their"
    print "replication verdicts are those of tiny shells and short runs, and say"
    print "nothing yet about the paper'\''s systems.  verify/README.md gives the cost"
    print "of their full tier: days on a 2-core machine, hours on a few hundred"
    print "cores of a cluster (`make verify VERIFY_MPIRUN='\''mpirun -np 256'\''`)."
    if (partial != "") {
      print ""
      print "Full tiers under way (their finished part, kept in"
      print "verify/results/full/partial/ by `make verify-archive`, from which"
      print "`make verify` goes on): " partial "."
    }
  }
  print ""
  printf "Correctness checks: %d PASS, %d FAIL (and %d INFO rows without a verdict).\n", total["PASS"], total["FAIL"], total["INFO"]
  print ""
  print "Claims of the paper, by tier and reading (a claim is REPRODUCED when our 95 % CI"
  print "lies inside the margin its check fixed before the data, NOT REPRODUCED when the CI"
  print "lies wholly outside it, INCONCLUSIVE otherwise; verify/README.md, \"Margins\"):"
  print ""
  print "| tier | reading | REPRODUCED | NOT REPRODUCED | INCONCLUSIVE |"
  print "|---|---|---|---|---|"
  split("full fast", tl, " "); split("paper authors-code either", rl, " ")
  for (a = 1; a <= 2; a++) for (b = 1; b <= 3; b++) {
    t = tl[a]; r = rl[b]
    if (count[t, r, "REPRODUCED"] + count[t, r, "NOT REPRODUCED"] + count[t, r, "INCONCLUSIVE"] == 0) continue
    printf "| %s | %s | %d | %d | %d |\n", t, r == "either" ? "no preset named" : r, \
      count[t, r, "REPRODUCED"], count[t, r, "NOT REPRODUCED"], count[t, r, "INCONCLUSIVE"]
  }
  headline_table()
  print ""
  print "## The paper'\''s claims"
  print ""
  print "| # | claim | paper | margin (why) | measured | 95 % CI | verdict | tier |"
  print "|---|---|---|---|---|---|---|---|"
  for (i = 1; i <= n; i++) if (f[i, 4] == "replication")
    printf "| %s | %s | %s (%s) | %s (%s) | %s | %s | **%s** | %s |\n", f[i, 3], cell(f[i, 7]), \
      f[i, 8], cell(f[i, 13]), f[i, 11], cell(f[i, 14]), num(f[i, 9], f[i, 10], f[i, 12]), ci(i), \
      f[i, 6], f[i, 5]
  print ""
  for (v = 1; v <= 3; v++) {
    want = v == 1 ? "NOT REPRODUCED" : v == 2 ? "INCONCLUSIVE" : "REPRODUCED"
    for (i = 1; i <= n; i++) if (f[i, 4] == "replication" && f[i, 6] == want) {
      k = f[i, 1] SUBSEP f[i, 5]
      if (want == "REPRODUCED" && !(k in why)) continue
      printf "- **%s** (%s tier, %s): %s\n", f[i, 1], f[i, 5], tolower(want), \
        (k in why ? why[k] : "no explanation recorded in verify/findings.txt yet.")
    }
  }
  presets()
  print ""
  print "## Correctness checks"
  print ""
  for (i = 1; i <= n; i++) if (f[i, 6] == "FAIL")
    printf "- **FAIL %s** (%s tier): %s\n", f[i, 1], f[i, 5], \
      (f[i, 1] SUBSEP f[i, 5] in why ? why[f[i, 1], f[i, 5]] : "no explanation recorded in verify/findings.txt yet.")
  print ""
  print "| # | check | claim | expected | measured | tolerance | verdict | tier |"
  print "|---|---|---|---|---|---|---|---|"
  for (i = 1; i <= n; i++) if (f[i, 4] == "correctness")
    printf "| %s | `%s` | %s | %s (%s) | %s | %s (%s) | %s | %s |\n", f[i, 3], f[i, 1], \
      cell(f[i, 7]), f[i, 8], cell(f[i, 13]), num(f[i, 9], f[i, 10], f[i, 12]), f[i, 11], \
      cell(f[i, 14]), f[i, 6], f[i, 5]
  info = 0
  for (i = 1; i <= n; i++) if (f[i, 4] == "info") {
    if (!info++) {
      print ""
      print "### Numbers without a verdict"
      print ""
      print "Kept beside the checks that decide, with the reason they decide nothing."
      print ""
      print "| # | id | what | reference | measured | why no verdict | tier |"
      print "|---|---|---|---|---|---|---|"
    }
    printf "| %s | `%s` | %s | %s (%s) | %s | %s | %s |\n", f[i, 3], f[i, 1], cell(f[i, 7]), \
      f[i, 8], cell(f[i, 13]), num(f[i, 9], f[i, 10], f[i, 12]), cell(f[i, 14]), f[i, 5]
    k = f[i, 1] SUBSEP f[i, 5]
    if (k in why) notes_info = notes_info sprintf("- **%s** (%s tier): %s\n", f[i, 1], f[i, 5], why[k])
  }
  if (notes_info != "") { print ""; printf "%s", notes_info }
  print ""
  print "## Methods"
  print ""
  for (i = 1; i <= n; i++)
    printf "- `%s` (%s): %s\n", f[i, 1], f[i, 2], cell(f[i, 15])
}' "$rows" || exit 1

# Figures named after the paper's, from the data paper_claims.sh (the
# empty shell, paper preset), buckling_kt.sh (the same at several kT) and
# nucleus_fig4.sh (filled against empty, both presets) kept, each from its
# newest tier, when a figure directory and $SHELLBD are given.  A figure that cannot be drawn (too few fits for the
# scaling plot, no gnuplot) is named with the reason instead.
[ -n "$figures" ] && [ -n "${SHELLBD:-}" ] || exit 0
# newest TABLE: the tier (full, else fast) whose results hold TABLE
newest() {
  for t in full fast; do
    if [ -f "$results/$t/$1" ]; then echo $t; return; fi
  done
}
# paper_t0 keeps its tables beside its TSV: the build's full tier, else
# the committed archive, else the fast tier
t0_data=""
for d in "$results/full" "$archive" "$results/fast"; do
  if [ -f "$d/paper_t0-curve.csv" ] && [ -f "$d/paper_t0.tsv" ]; then t0_data=$d; break; fi
done
claims_tier=$(newest paper_claims.data/curve-paper.csv)
nucleus_tier=$(newest nucleus_fig4.data/paper-filled.csv)
kt_tier=$(newest buckling_kt.data/kT-paper.csv)
[ -n "$claims_tier$nucleus_tier$kt_tier$t0_data" ] || exit 0
mkdir -p "$figures" || exit 1
# the data go beside the figures, and plot runs there, so that the scripts
# and data files name each other by relative paths only; each copy is
# renamed into place, so that an interrupted report leaves no torn table
keep() {  # directory file...
  from=$1
  shift
  for file in "$@"; do
    cp "$from/$file" "$figures/$file.tmp" && mv "$figures/$file.tmp" "$figures/$file" \
      || { rm -f "$figures/$file.tmp"; exit 1; }
  done
}
echo ""
echo "## Figures"
echo ""
rel=$(basename "$(dirname "$figures")")/$(basename "$figures")
draw() {  # name title kind input...
  name=$1 title=$2
  shift 2
  if (cd "$figures" && "$SHELLBD" plot "$@" -o "$name" > "$name.log" 2>&1); then
    echo "- $title: ![$title]($rel/$name.png)"
  else
    echo "- $title: not drawn ($(tail -n 1 "$figures/$name.log"))"
  fi
  rm -f "$figures/$name.log"
}
if [ -n "$t0_data" ]; then
  t0_tier=$(awk -F'\t' 'NR == 1 { print $5 }' "$t0_data/paper_t0.tsv")
  keep "$t0_data" paper_t0-curve.csv paper_t0-shells.csv
  links="[mean curves]($rel/paper_t0-curve.csv), [per shell]($rel/paper_t0-shells.csv)"
  for table in paper_t0-follow.csv paper_t0-spectrum.csv; do
    if [ -f "$t0_data/$table" ] && [ "$(grep -vc '^#' "$t0_data/$table")" -gt 1 ]; then
      keep "$t0_data" "$table"
      links="$links, [${table#paper_t0-}]($rel/$table)"
    fi
  done
  presets=$(awk -F, '!/^#/ && $1 != "beads" && !seen[$5]++ { print $5 }' "$t0_data/paper_t0-curve.csv")
  echo "From the $t0_tier tier of \`paper_t0\` (T = 0): per preset, the mean curve"
  echo "over the shells of each radius, each tension's steady state from the built"
  echo "shell; the Eq. 3 fits by \`shellbd fit --unweighted\` of the mean curves (the"
  echo "fits the verdicts use), drawn by \`shellbd plot\`."
  echo ""
  echo "The data: $links."
  echo ""
  if [ -f "$figures/paper_t0-spectrum.csv" ]; then
    draw fig2-t0-spectrum "The zero-tension Fourier amplitudes f_n(0) against n at T = 0, built shells (dashed) and their F = 0 steady states (solid), with the paper's n^-1" \
      spectrum paper_t0-spectrum.csv
  fi
  for preset in $presets; do
    case $preset in *[!a-z-]*) continue ;; esac
    suffix=""
    [ "$preset" = paper ] || suffix=-$preset
    for table in curve follow; do
      [ -f "$figures/paper_t0-$table.csv" ] || continue
      awk -F, -v p="$preset" '/^#/ || $1 == "beads" || $5 == p' "$figures/paper_t0-$table.csv" \
        > "$figures/paper_t0-$table-$preset.csv" || exit 1
    done
    radii=$(awk -F, '!/^#/ && $1 != "beads" { n[$1] = 1 } END { for (k in n) c++; print c + 0 }' \
      "$figures/paper_t0-curve-$preset.csv")
    shells=$(awk -F, '!/^#/ && $1 != "beads" { print $7; exit }' "$figures/paper_t0-curve-$preset.csv")
    draw "fig1a-t0$suffix" "Fig. 1A at T = 0 ($preset preset, $radii radii, $shells shells each), mean tension-strain curves with Eq. 3 fits" \
      curve "paper_t0-curve-$preset.csv" --title "T = 0 tension-strain relations with Eq. 3 fits (Fig. 1A), $preset preset"
    if (cd "$figures" && "$SHELLBD" fit "paper_t0-curve-$preset.csv" --unweighted --skip-refused \
          -o "paper_t0-fits-$preset.csv" > fit.log 2>&1); then
      draw "fig1bcd-t0$suffix" "Fig. 1B-D at T = 0 ($preset preset, $radii radii, $shells shells each), l1, l2, k1, k2 against R (dashed: the paper's exponents)" \
        scaling "paper_t0-fits-$preset.csv"
    else
      echo "- Fig. 1B-D at T = 0 ($preset preset): not drawn ($(tail -n 1 "$figures/fit.log"))"
    fi
    rm -f "$figures/fit.log"
    if [ -f "$figures/paper_t0-follow-$preset.csv" ] \
       && [ "$(grep -vc '^#' "$figures/paper_t0-follow-$preset.csv")" -gt 1 ]; then
      draw "fig2c-t0$suffix" "Fig. 2C at T = 0 ($preset preset), continuation up then down (hysteresis)" \
        curve "paper_t0-follow-$preset.csv" --title "T = 0 tension-strain relations, continued up and down, $preset preset"
    fi
  done
  echo ""
fi
if [ -n "$claims_tier" ]; then
  keep "$results/$claims_tier/paper_claims.data" curve-paper.csv \
    curve-paper-shells.csv fits-paper.csv
  echo "From the $claims_tier tier of \`paper_claims\` (paper preset), drawn by \`shellbd plot\`."
  echo ""
  echo "The data: [curve]($rel/curve-paper.csv), [per shell]($rel/curve-paper-shells.csv), [fits]($rel/fits-paper.csv)."
  echo ""
  draw fig1a "Fig. 1A, tension-strain curves with Eq. 3 fits" curve curve-paper.csv
  draw fig1bcd "Fig. 1B-D, l1, l2, k1, k2 against R" scaling fits-paper.csv
  draw fig2bd "Fig. 2B, D, transverse strain and normalised modes" buckling curve-paper.csv
fi
if [ -n "$kt_tier" ]; then
  keep "$results/$kt_tier/buckling_kt.data" kT-paper.csv kT-paper-shells.csv
  [ -z "$claims_tier" ] || echo ""
  echo "From the $kt_tier tier of \`buckling_kt\` (paper preset): one shell size at"
  echo "kT = 0 (Euler without noise), 1e-3, 1e-2, 1e-1 and 1, drawn by \`shellbd plot\`."
  echo ""
  echo "The data: [curves]($rel/kT-paper.csv), [per shell]($rel/kT-paper-shells.csv)."
  echo ""
  draw fig2c "Fig. 2C, tension-strain curves at several kT" curve kT-paper.csv \
    --title "Tension-strain relations at kT = 0 ... 1 with Eq. 3 fits (Fig. 2C)"
fi
if [ -n "$nucleus_tier" ]; then
  data="$results/$nucleus_tier/nucleus_fig4.data"
  [ -z "$claims_tier$kt_tier" ] || echo ""
  echo "From the $nucleus_tier tier of \`nucleus_fig4\`: shells filled with a tethered"
  echo "cross-linked polymer (the nucleus model) against the same shells empty,"
  echo "drawn by \`shellbd plot\` with both curve files in one figure."
  for preset in paper authors-code; do
    [ -f "$data/$preset-filled.csv" ] && [ -f "$data/$preset-empty.csv" ] || continue
    # the fits and modes tables are absent when the fit or buckling refused
    links="[filled]($rel/$preset-filled.csv), [empty]($rel/$preset-empty.csv)"
    keep "$data" "$preset-filled.csv" "$preset-empty.csv"
    for table in filled-fit empty-fit filled-modes empty-modes; do
      if [ -f "$data/$preset-$table.csv" ]; then
        keep "$data" "$preset-$table.csv"
        links="$links, [${table%-*} ${table#*-}]($rel/$preset-$table.csv)"
      fi
    done
    suffix=""
    [ "$preset" = paper ] || suffix=-$preset
    echo ""
    echo "The data ($preset preset): $links."
    echo ""
    draw "fig4b$suffix" "Fig. 4B, tension-strain curves of filled and empty shells with Eq. 3 fits ($preset preset)" \
      curve "$preset-filled.csv" "$preset-empty.csv"
    draw "fig4d$suffix" "Fig. 4D with its inset, normalised modes and transverse strain, filled and empty ($preset preset)" \
      buckling "$preset-filled.csv" "$preset-empty.csv"
  done
fi
