#!/bin/sh
# tests/archive_fingerprint.sh: the partial archive of verify/partial.sh is
# keyed by what the program computes, not by the text of its sources.  Both
# directions, with real programs: the archive is kept by a program rebuilt
# after a comment-only edit of src/forces.c and by the same program, and
# refused, naming what changed, by a program rebuilt with the repulsion
# prefactor (Eq. 1) 1% larger, by a program whose generator taus2 draws
# other numbers, by one whose builds start from another seed, by plans
# naming a generator or skin the fingerprint lacks, and when it is an old
# archive keyed by source.cksum; a program that writes other provenance
# with the same numbers keeps it.  The rebuilt programs
# come from a copy of the built tree in which make rebuilds one object
# (src/forces.lo) and relinks; that needs the build directory to be the
# source directory or below it (make distcheck's is), else those two checks
# are skipped with a message.  Last line: "N passed, M failed".
set -u
srcdir=${srcdir:-.}
SHELLBD=${SHELLBD:-./shellbd}
case $SHELLBD in /*) ;; */*) SHELLBD="$(pwd)/$SHELLBD" ;; esac
partial="$srcdir/verify/partial.sh"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/shellbd-archive.XXXXXX") || exit 1
trap 'chmod -R u+w "$tmp" 2> /dev/null; rm -rf "$tmp"' EXIT
passed=0 failed=0
ok() { passed=$((passed + 1)); echo "ok: $1"; }
bad() { failed=$((failed + 1)); echo "FAIL: $1"; }

# Restore ARCHIVE into a new, empty work tree TO with program PROG; the
# message in $tmp/msg.  Accepted: every archived file restored.
restore() {  # PROG ARCHIVE TO
  mkdir "$3" || exit 1
  sh "$partial" restore "$3" g "$2" "$1" > "$tmp/msg" 2> "$tmp/err"
}
restored() {  # TO: how many files a restore put there
  find "$1" -type f | wc -l | tr -d ' '
}
refused() {  # TO: exit 0, nothing restored, and the message says so
  [ -z "$(ls "$1")" ] && grep -q 'not used, the group starts afresh' "$tmp/msg"
}

# A group g of two small studies (a plan and one result each; partial.sh
# keeps a finished task as it keeps one of a stopped study): one under the
# default generator of the program, one under taus2.
args="--beads 60 --radius 2 --shells 1 --tau-build 5 --tau-zero 1 \
 --tau-sim 4 --window 2 --quiet"
mkdir -p "$tmp/work/g" || exit 1
for study in default taus2; do
  rng=
  [ $study = taus2 ] && rng="--rng taus2"
  # shellcheck disable=SC2086 # option lists
  $SHELLBD sweep $args $rng --force 0 -o "$tmp/work/g/$study.csv" > /dev/null \
    || { bad "sweep of the $study study: exit $?"; exit 1; }
done
files=$(find "$tmp/work/g" -name 'plan.txt' -o -name 'result-*.csv' | wc -l | tr -d ' ')

# 1. save keys it by the fingerprint: the default generator (asked of the
# program), mt19937 and the plans' taus2, each computation of both presets.
if sh "$partial" save "$tmp/work" g "$tmp/archive" "$SHELLBD" > "$tmp/msg" 2> "$tmp/err"; then
  fp="$tmp/archive/g/fingerprint.txt"
  default=$(sed -n 's/^default-generator //p' "$fp")
  missing=
  for p in paper authors-code; do
    for c in build solve zero-stage nucleus; do
      grep -q "^$c/$p [0-9]* [0-9]*\$" "$fp" || missing="$missing $c/$p"
    done
    for g in $default mt19937 taus2; do
      for c in "bd/$p/$g/kT=1e-3/skin=0.3" "bd/$p/$g/kT=1/skin=0.3" "nucleus-bd/$p/$g/skin=0.3"; do
        grep -q "^$c [0-9]* [0-9]*\$" "$fp" || missing="$missing $c"
      done
    done
  done
  for p in paper authors-code; do
    for n in shell nucleus; do
      [ -s "$tmp/archive/g/fingerprint-networks/$n-$p.net" ] || missing="$missing $n-$p.net"
    done
  done
  if [ -n "$default" ] && [ -z "$missing" ] && [ ! -f "$tmp/archive/g/source.cksum" ] \
     && [ "$(find "$tmp/archive/g" -name 'plan.txt' -o -name 'result-*.csv' | wc -l | tr -d ' ')" -eq "$files" ]; then
    ok "save: fingerprint.txt with every computation (the default generator, $default; mt19937; taus2) and its networks"
  else
    bad "save: fingerprint.txt lacks:${missing:- the default generator, or the files}"
  fi
else
  bad "save: exit $?: $(cat "$tmp/err")"
  exit 1
fi

# 2. The same program: the archive is used.  Its fingerprint is computed
# again in another temporary directory (other paths, other command lines):
# only numbers count.
restore "$SHELLBD" "$tmp/archive" "$tmp/same"
if [ $? -eq 0 ] && [ "$(restored "$tmp/same")" -eq "$files" ] \
   && grep -q 'computes as the one that made' "$tmp/msg"; then
  ok "the same program: the archive restored"
else
  bad "the same program: not restored: $(cat "$tmp/msg" "$tmp/err")"
fi

# A program that writes other provenance (another version and command line
# in every file, a date in its tables) and the same numbers: the archive is
# used.
cat > "$tmp/other-text" << EOF
#!/bin/sh
"$SHELLBD" "\$@" || exit
prev=
for a do
  case \$prev in
    -o | --final)
      { case \$a in *.csv) echo "# date = 2027-01-01 12:00:00" ;; esac
        sed -e 's/shellbd [0-9][0-9.]*/shellbd 9.9/' \
            -e 's/^\(#* *command = .*\)\$/\1 --a-longer 1 --command-line 2/' \
            -e 's/^\(#* *network = \)/\1elsewhere-/' "\$a"; } > "\$a.new" \
        && mv "\$a.new" "\$a" || exit 1 ;;
  esac
  prev=\$a
done
EOF
chmod +x "$tmp/other-text"
restore "$tmp/other-text" "$tmp/archive" "$tmp/text"
if [ $? -eq 0 ] && [ "$(restored "$tmp/text")" -eq "$files" ] \
   && grep -q 'computes as the one that made' "$tmp/msg"; then
  ok "another version, command line, date and file names in the outputs: the archive restored"
else
  bad "other provenance, same numbers: not restored: $(cat "$tmp/msg" "$tmp/err")"
fi

# 3. A program whose generator taus2 draws other numbers (its --rng taus2
# runs ranlxd1): refused, naming the BD runs under taus2 and nothing else.
cat > "$tmp/other-taus2" << EOF
#!/bin/sh
prev=
for a do
  shift
  if [ "\$prev" = --rng ] && [ "\$a" = taus2 ]; then set -- "\$@" ranlxd1
  else set -- "\$@" "\$a"; fi
  prev=\$a
done
exec "$SHELLBD" "\$@"
EOF
chmod +x "$tmp/other-taus2"
restore "$tmp/other-taus2" "$tmp/archive" "$tmp/taus2"
st=$?
named=$(grep -c '^  the BD run.*generator taus2.* changed: cksum' "$tmp/msg")
# 3 runs per preset and skin: the skins are 0.3 and those the plans name
# (the default sweep's automatic skin among them)
nskins=$(sed -n 's/^skins //p' "$tmp/archive/g/fingerprint.txt" 2>/dev/null | wc -w)
[ "$nskins" -ge 1 ] || nskins=1
want=$((6 * nskins))
if [ $st -eq 0 ] && refused "$tmp/taus2" && [ "$named" -eq "$want" ] \
   && grep -q '^  the BD run under preset paper, generator taus2, kT = 1, skin 0.3 changed' "$tmp/msg" \
   && [ "$(grep -c '^  ' "$tmp/msg")" -eq "$want" ]; then
  ok "another generator behind the name taus2: refused, naming its $want BD runs only ($nskins skins)"
else
  bad "another generator behind the name taus2: $(cat "$tmp/msg" "$tmp/err")"
fi

# A program whose builds place the beads from another seed (its --seed 7
# of build is 8): refused, naming the four builds; the runs and solves
# start from the archived networks and are not named.
cat > "$tmp/other-build" << EOF
#!/bin/sh
[ "\$1" = build ] || exec "$SHELLBD" "\$@"
prev=
for a do
  shift
  if [ "\$prev" = --seed ] && [ "\$a" = 7 ]; then set -- "\$@" 8
  else set -- "\$@" "\$a"; fi
  prev=\$a
done
exec "$SHELLBD" "\$@"
EOF
chmod +x "$tmp/other-build"
restore "$tmp/other-build" "$tmp/archive" "$tmp/build"
st=$?
if [ $st -eq 0 ] && refused "$tmp/build" \
   && [ "$(grep -c -e '^  the shell build under preset [a-z-]* changed: cksum' \
             -e '^  the nucleus build under preset [a-z-]* changed: cksum' "$tmp/msg")" -eq 4 ] \
   && [ "$(grep -c '^  ' "$tmp/msg")" -eq 4 ]; then
  ok "builds from another seed: refused, naming the 4 builds only"
else
  bad "builds from another seed: $(cat "$tmp/msg" "$tmp/err")"
fi

# 4. A plan naming a generator the fingerprint does not cover: refused.
cp -pR "$tmp/archive" "$tmp/archive-gfsr4"
sed 's/^rng = taus2$/rng = gfsr4/' "$tmp/archive/g/g/taus2.csv.work/plan.txt" \
  > "$tmp/archive-gfsr4/g/g/taus2.csv.work/plan.txt"
restore "$SHELLBD" "$tmp/archive-gfsr4" "$tmp/gfsr4"
if [ $? -eq 0 ] && refused "$tmp/gfsr4" && grep -q 'generator gfsr4' "$tmp/msg"; then
  ok "a plan naming gfsr4, not fingerprinted: refused, naming gfsr4"
else
  bad "a plan naming gfsr4: $(cat "$tmp/msg" "$tmp/err")"
fi

# A plan naming a neighbour-list skin the fingerprint does not cover.
cp -pR "$tmp/archive" "$tmp/archive-skin"
sed 's/^skin = .*/skin = 0.5/' "$tmp/archive/g/g/taus2.csv.work/plan.txt" \
  > "$tmp/archive-skin/g/g/taus2.csv.work/plan.txt"
restore "$SHELLBD" "$tmp/archive-skin" "$tmp/skin"
if [ $? -eq 0 ] && refused "$tmp/skin" && grep -q 'skin 0.5' "$tmp/msg"; then
  ok "a plan naming the skin 0.5, not fingerprinted: refused, naming it"
else
  bad "a plan naming the skin 0.5: $(cat "$tmp/msg" "$tmp/err")"
fi

# 5. An archive of an older partial.sh, keyed by the sources' cksum: refused.
cp -pR "$tmp/archive" "$tmp/archive-old"
rm "$tmp/archive-old/g/fingerprint.txt"
echo "0 0 src/forces.c" > "$tmp/archive-old/g/source.cksum"
restore "$SHELLBD" "$tmp/archive-old" "$tmp/old"
if [ $? -eq 0 ] && refused "$tmp/old" && grep -q 'cksum of the sources' "$tmp/msg"; then
  ok "an archive keyed by source.cksum: refused with its reason"
else
  bad "an archive keyed by source.cksum: $(cat "$tmp/msg" "$tmp/err")"
fi

# 6 and 7. Rebuilt programs: a copy of the built tree, src/forces.c (a
# comment) or src/pair.h (Eq. 1) edited, make shellbd (the objects that
# include it compiled, the library and program relinked).
top_src=$(cd "$srcdir" && pwd) top_build=$(pwd)
case $top_build in
  "$top_src") rel=. ;;
  "$top_src"/*) rel=${top_build#"$top_src"/} ;;
  *) rel= ;;
esac
if [ -z "$rel" ] || [ ! -f "$top_build/Makefile" ]; then
  echo "SKIP: the rebuilt programs: the build directory is not the source directory or below it"
else
  mkdir "$tmp/tree" || exit 1
  for e in "$top_src"/* "$top_src"/.[!.]*; do
    [ -e "$e" ] || continue
    case ${e##*/} in .git | verify-results) continue ;; esac
    cp -pR "$e" "$tmp/tree/" || { bad "cannot copy the tree"; exit 1; }
  done
  chmod -R u+w "$tmp/tree"
  copy="$tmp/tree/$rel"
  rebuild() {  # WHAT: make shellbd in the copy, its CPU seconds in $tmp/cpu
    (unset MAKEFLAGS MFLAGS MAKELEVEL
     cd "$copy" && ${MAKE:-make} shellbd) > "$tmp/make.log" 2>&1 \
      || { bad "$1: make shellbd in the copy failed: $(tail -n 3 "$tmp/make.log")"; return 1; }
    # The libtool wrapper must run the copy's library, not the original's.
    if grep -q LD_LIBRARY_PATH "$copy/shellbd" 2> /dev/null \
       && ! grep -q "$tmp/tree" "$copy/shellbd"; then
      bad "$1: the rebuilt ./shellbd does not run the copy's library"
      return 1
    fi
    grep -q 'forces' "$tmp/make.log" \
      || { bad "$1: make did not rebuild src/forces.c"; return 1; }
  }
  forces="$tmp/tree/src/forces.c"
  echo '/* a comment: the partial archive is kept (tests/archive_fingerprint.sh) */' >> "$forces"
  if rebuild "a comment added"; then
    restore "$copy/shellbd" "$tmp/archive" "$tmp/comment"
    if [ $? -eq 0 ] && [ "$(restored "$tmp/comment")" -eq "$files" ] \
       && grep -q 'computes as the one that made' "$tmp/msg"; then
      ok "rebuilt with a comment added to src/forces.c: the archive restored"
    else
      bad "rebuilt with a comment added: not restored: $(cat "$tmp/msg" "$tmp/err")"
    fi
  fi
  # Eq. 1's prefactor k_ij 1% larger, in the repulsion of every pair (its
  # one home, src/pair.h, which forces.c includes).
  pair="$tmp/tree/src/pair.h"
  line='  \*k_ij = k;'
  if [ "$(grep -c "^$line\$" "$pair")" -ne 1 ]; then
    bad "src/pair.h has not one line '$line' (shellbd_pair_coefficients) to change: update this test"
  else
    sed "s|^$line\$|  k *= 1.01;\\
&|" "$pair" > "$tmp/pair.h" && cp "$tmp/pair.h" "$pair" || exit 1
    if rebuild "the repulsion 1% stiffer"; then
      restore "$copy/shellbd" "$tmp/archive" "$tmp/stiffer"
      if [ $? -eq 0 ] && refused "$tmp/stiffer" \
         && grep -q '^  the BD run under preset paper, generator mt19937, kT = 1e-3, skin 0.3 changed: cksum' "$tmp/msg" \
         && grep -q '^  the BD run under preset authors-code, generator taus2, kT = 1, skin 0.3 changed' "$tmp/msg" \
         && grep -q '^  the T = 0 solve under preset paper changed' "$tmp/msg" \
         && grep -q '^  the shell build under preset paper changed' "$tmp/msg"; then
        ok "rebuilt with the repulsion 1% stiffer: refused, naming the build, the BD runs and the T = 0 solve"
      else
        bad "rebuilt with the repulsion 1% stiffer: $(cat "$tmp/msg" "$tmp/err")"
      fi
    fi
  fi
fi

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
