#!/bin/sh
# verify/partial.sh: keep the finished part of a full-tier group that has not
# finished, so that its sweeps go on from there in another build, on another
# machine or in a later session (make verify-archive saves, make verify
# restores).  A full-tier group can need days of CPU (verify/README.md),
# longer than a machine may run; its sweeps resume bit for bit from their
# work directories (docs/protocol.md), so the work directory is what to keep.
#
#   partial.sh save        WORK NAME ARCHIVE SHELLBD
#   partial.sh restore     WORK NAME ARCHIVE SHELLBD
#   partial.sh drop        NAME ARCHIVE
#   partial.sh fingerprint SHELLBD [GENERATOR ...]
#
# The sweep work directories of group NAME are those holding a plan.txt at
# or below WORK/NAME and WORK/NAME.work.  Of each, save keeps plan.txt, the
# results of finished tensions (result-*.csv) and the checkpoints of running
# ones (checkpoint-*.txt), in ARCHIVE/NAME/ under the same relative paths.
# The built shells are not kept: a resumed task builds its shell again from
# the same derived seed, the same bytes.
#
# A result is only as good as the program that made it, and mixing the
# results of two builds that compute differently would break "same seed,
# same bits".  So the archive is keyed by what the program computes, not by
# the text of its sources: save records in ARCHIVE/NAME/fingerprint.txt the
# fingerprint of SHELLBD (the program, e.g. the built ./shellbd), a digest
# of short reference computations that every result depends on, and restore
# uses an archive only when the program it is given computes the same
# digests; otherwise it names each computation whose numbers changed and
# the group starts afresh.  An edit that changes no number (a comment, a
# rename, a refactor that keeps the bits) keeps the archive.  The reference
# computations, for each preset (paper, authors-code):
#   build        shellbd build of a 60-bead shell, tau_build 5
#   solve        shellbd solve of that shell at F = 0, 2, 5 (T = 0)
#   zero-stage   the SUNDIALS zero-temperature stage of shellbd run
#                (--zero-t-stage solver) at F = 5
#   nucleus      shellbd build --nucleus: 120 shell and 40 polymer beads
# and for each preset, generator G and neighbour-list skin S:
#   bd           shellbd run --rng G --skin S of the shell, 100 steps of the
#                Euler zero stage then 400 of BD at F = 5, kT = 1e-3 and 1
#   nucleus-bd   the same of the nucleus, 200 steps at kT = 1e-3
# The generators are the one shellbd run uses when given none (asked of
# the program: the rng its output records), mt19937, and every one named by
# an archived plan.txt; the skins 0.3 and every one a plan names (a plan
# fixes its skin and generator, so a changed default of the program does
# not change a resumed task, and is not asked).  restore computes those
# its archive names.  save
# keeps the networks it built in ARCHIVE/NAME/fingerprint-networks/, and
# restore starts the runs and solves from them, so that a changed build is
# named as the build and changed dynamics as the runs.  A digest
# is the cksum of the numbers of the computation's output files, each
# written back with %.17g, with provenance left out (program and library
# versions, command lines, file names and other words): only numbers count.
# It takes about a CPU second (verify/README.md).
#
# restore never replaces a file WORK already has (a local file is as new or
# newer), nor adds a checkpoint of a task that WORK has carried further (it
# has a result the archive lacks), and skips a work directory whose local
# plan.txt is not the archived one (another study).  An archive without
# fingerprint.txt (one keyed by the cksum of the sources, source.cksum, by
# an older partial.sh) is not used.  fingerprint prints the fingerprint of
# SHELLBD for those generators (default: the program's and mt19937) and
# the skin 0.3.  Exit
# status 0, or 1 on an error (a message on stderr).
set -u
LC_ALL=C
export LC_ALL

die() {
  echo "partial.sh: $*" >&2
  exit 1
}

PRESETS="paper authors-code"

# The numbers of output files, provenance aside.  Of each line (a leading
# "# " dropped), a "KEY = VALUE" line is kept only when VALUE is numbers
# and KEY (its last dotted part) is not program, library, command, network,
# input, output, path, sundials, version, date or host: words (a version,
# a command line, a file name, a description) are provenance or prose.  Of
# every other line, a row of data, the numeric fields are kept (split at
# blanks and commas).  Each number is written with %.17g: the same double,
# the same text.
numbers() {  # FILE... -> the numbers, one output line per line that has some
  awk '
    function numeric(t) {
      return t ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/
    }
    FNR == 1 { print "@file " ++files }
    {
      line = $0
      sub(/^#[ \t]*/, "", line)
      key = ""
      if (match(line, /^[A-Za-z_][A-Za-z0-9_.]*[ \t]*=/)) {
        key = substr(line, 1, RLENGTH)
        sub(/[ \t]*=$/, "", key)
        line = substr(line, RLENGTH + 1)
        last = key
        sub(/.*\./, "", last)
        if (last ~ /^(program|library|command|network|input|output|path|sundials|version|date|host)$/)
          next
      }
      n = split(line, t, /[ \t,]+/)
      out = ""
      for (i = 1; i <= n; i++) {
        if (t[i] == "") continue
        if (numeric(t[i])) out = out " " sprintf("%.17g", t[i] + 0)
        else if (tolower(t[i]) ~ /^[-+]?(inf|infinity|nan)$/) out = out " " tolower(t[i])
        else if (key != "") next
      }
      if (out != "") print key out
    }' "$@"
}

digest() {  # FILE... -> "CRC BYTES" of their numbers
  numbers "$@" | cksum
}

generator_ok() {  # NAME: a generator name safe as an argument and a key
  case $1 in
    '' | *[!A-Za-z0-9._-]*) return 1 ;;
  esac
  return 0
}

# One reference computation: component KEY with its programme's output
# files in DIR; prints "KEY CRC BYTES", or "KEY failed: first error line".
component() {  # SHELLBD DIR KEY COMMAND-ARGS... (the files to digest: after --)
  prog=$1 dir=$2 key=$3
  shift 3
  args=''
  while [ $# -gt 0 ] && [ "$1" != -- ]; do
    args="$args $1"
    shift
  done
  shift
  # shellcheck disable=SC2086 # args: words without blanks
  if (cd "$dir" && "$prog" $args) > "$dir/out" 2> "$dir/err"; then
    echo "$key $(cd "$dir" && digest "$@")"
  else
    echo "$key failed: $(head -n 1 "$dir/err")"
  fi
}

# The fingerprint: the components, then "fingerprint CRC BYTES" of them.
# The runs and the solve start from the networks in NETS (an archive's
# fingerprint-networks/, those the program that made it built) when it has
# them, else from the ones built here: then a change of the build is named
# as the build's, a change of the dynamics as the runs'.
fingerprint() {  # SHELLBD TMPDIR NETS|- "SKIN..." GENERATOR...
  prog=$1 dir=$2 nets=$3 skins=$4
  shift 4
  for p in $PRESETS; do
    component "$prog" "$dir" "build/$p" build --beads 60 --radius 2 --tau-build 5 \
      --seed 7 --preset "$p" -o "shell-$p.net" -- "shell-$p.net"
    component "$prog" "$dir" "nucleus/$p" build --nucleus --preset "$p" \
      --beads 120 --radius 3 --polymer-beads 40 --crosslinks 4 --tethers 4 \
      --tether-margin 1 --tau-build 5 --tau-polymer 5 --tau-tether 1 \
      --seed 7 -o "nucleus-$p.net" -- "nucleus-$p.net"
    for net in shell nucleus; do
      from="$dir/$net-$p.net"
      [ "$nets" != - ] && [ -f "$nets/$net-$p.net" ] && from="$nets/$net-$p.net"
      rm -f "$dir/in-$net-$p.net"
      [ -f "$from" ] && cp "$from" "$dir/in-$net-$p.net"
    done
    component "$prog" "$dir" "solve/$p" solve "in-shell-$p.net" --force 0,2,5 \
      --preset "$p" -o "solve-$p.csv" --final "solve-$p.net" \
      -- "solve-$p.csv" "solve-$p.net"
    # The stage and one step after it, sampled there (a run shorter than
    # its sampling interval is refused; the step's noise is the default
    # generator's, which the fingerprint covers anyway).
    component "$prog" "$dir" "zero-stage/$p" run "in-shell-$p.net" --force 5 \
      --kT 1e-3 --time 0.0005 --sample-every 0.0005 --zero-t-stage solver --tau-zero 1 \
      --preset "$p" -o "zero-$p.csv" -- "zero-$p.csv"
    for g in "$@"; do
      for sk in $skins; do
        for kt in 1e-3 1; do
          component "$prog" "$dir" "bd/$p/$g/kT=$kt/skin=$sk" run "in-shell-$p.net" \
            --force 5 --kT "$kt" --time 0.2 --dt 0.0005 --tau-zero 0.05 \
            --seed 11 --sample-every 0.05 --rng "$g" --skin "$sk" --preset "$p" \
            -o "bd-$p-$g-$kt-$sk.csv" --final "bd-$p-$g-$kt-$sk.net" \
            -- "bd-$p-$g-$kt-$sk.csv" "bd-$p-$g-$kt-$sk.net"
        done
        component "$prog" "$dir" "nucleus-bd/$p/$g/skin=$sk" run "in-nucleus-$p.net" \
          --force 5 --kT 1e-3 --time 0.1 --dt 0.0005 --seed 11 \
          --sample-every 0.05 --rng "$g" --skin "$sk" --preset "$p" \
          -o "nbd-$p-$g-$sk.csv" --final "nbd-$p-$g-$sk.net" \
          -- "nbd-$p-$g-$sk.csv" "nbd-$p-$g-$sk.net"
      done
    done
  done > "$dir/components"
  cat "$dir/components"
  echo "fingerprint $(cksum < "$dir/components" | awk '{ print $1, $2 }')"
}

describe() {  # KEY -> what the component is, in words
  echo "$1" | awk -F/ '
    $1 == "build" { print "the shell build under preset " $2 }
    $1 == "solve" { print "the T = 0 solve under preset " $2 }
    $1 == "zero-stage" { print "the solver zero-temperature stage of the BD run under preset " $2 }
    $1 == "nucleus" { print "the nucleus build under preset " $2 }
    $1 == "bd" { sub(/^kT=/, "", $4); sub(/^skin=/, "", $5)
                 print "the BD run under preset " $2 ", generator " $3 ", kT = " $4 ", skin " $5 }
    $1 == "nucleus-bd" { sub(/^skin=/, "", $4)
                         print "the BD run of the nucleus under preset " $2 ", generator " $3 ", skin " $4 }
    $1 !~ /^(build|solve|zero-stage|nucleus|bd|nucleus-bd)$/ { print "the component " $0 }'
}

plan_values() {  # DIR NAME KEY -> the values of KEY in the plans of group NAME under DIR
  for d in $(sweep_dirs "$1" "$2"); do
    sed -n "s/^$3 = //p" "$1/$d/plan.txt"
  done | LC_ALL=C sort -u
}

# A skin as an argument and a key: the shortest of %.15g and %.17g that is
# the same double (0.29999999999999999 is 0.3), or the word (auto); a
# plan.txt records the automatic skin as -1 (SHELLBD_SKIN_AUTO, bd.h).
skin_text() {  # SKIN...
  for s in "$@"; do echo "$s"; done | awk '
    /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ && $0 + 0 == -1 { print "auto"; next }
    /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ {
      t = sprintf("%.15g", $0 + 0)
      if (t + 0 != $0 + 0) t = sprintf("%.17g", $0 + 0)
      print t; next }
    { print }' | awk '!seen[$0]++'
}

# The generator shellbd run uses when given none: the rng its output records.
default_generator() {  # SHELLBD TMPDIR
  (cd "$2" && "$1" build --beads 20 --radius 1 --tau-build 0.05 -o probe.net \
     && "$1" run probe.net --force 0 --kT 1 --time 0.0005 --sample-every 0.0005 \
          -o probe.csv) \
    > "$2/out" 2> "$2/err" || die "$1: cannot run: $(head -n 1 "$2/err")"
  g=$(sed -n 's/^# rng = //p' "$2/probe.csv")
  generator_ok "$g" || die "$1: run records no generator ('# rng = ' in its output)"
  echo "$g"
}

sweep_dirs() {  # WORK NAME -> the work directories of the group, relative to WORK
  (cd "$1" && for top in "$2" "$2.work"; do
     [ -d "$top" ] && find "$top" -name plan.txt -type f
   done) | sed 's,/plan\.txt$,,' | LC_ALL=C sort -u
}

# The fingerprint file of an archive: the generators, the components, the
# fingerprint, as fingerprint prints them.
fingerprint_file() {  # SHELLBD TMPDIR DEFAULT "SKIN..." GENERATOR...
  prog=$1 dir=$2 default=$3 skins=$4
  shift 4
  echo "# the fingerprint of the program that made this archive (verify/partial.sh):"
  echo "# per reference computation, the cksum (CRC, bytes) of its numbers"
  echo "default-generator $default"
  echo "generators $*"
  echo "skins $skins"
  fingerprint "$prog" "$dir" - "$skins" "$@"
}

value_ok() {  # NAME: a generator name or a skin, safe as an argument and a key
  generator_ok "$1"
}

save() {
  work=$1 name=$2 archive=$3 prog=$4
  dirs=$(sweep_dirs "$work" "$name")
  [ -n "$dirs" ] || return 0
  mkdir -p "$archive" || die "$archive: cannot create"
  new="$archive/$name.new.$$"
  rm -rf "$new"
  scratch=$(mktemp -d "${TMPDIR:-/tmp}/partial.XXXXXX") || die "cannot make a temporary directory"
  trap 'rm -rf "$new" "$scratch"' EXIT
  for d in $dirs; do
    mkdir -p "$new/$d" || die "$new/$d: cannot create"
    for f in "$work/$d"/plan.txt "$work/$d"/result-*.csv "$work/$d"/checkpoint-*.txt; do
      [ -f "$f" ] || continue
      cp "$f" "$new/$d/" || die "$f: cannot copy"
    done
    echo "$name: kept $d: $(ls "$new/$d" | grep -c '^result-') results, $(ls "$new/$d" | grep -c '^checkpoint-') checkpoints"
  done
  default=$(default_generator "$prog" "$scratch") || exit 1
  gens=$( { echo "$default"; echo mt19937; plan_values "$work" "$name" rng; } \
          | awk '!seen[$0]++' | tr '\n' ' ')
  gens=${gens% }
  # shellcheck disable=SC2046 # the skins: words without blanks
  skins=$(skin_text 0.3 $(plan_values "$work" "$name" skin) | tr '\n' ' ')
  skins=${skins% }
  for g in $gens $skins; do
    value_ok "$g" || die "$work: a plan names the generator or skin '$g', not a name"
  done
  # shellcheck disable=SC2086 # the generators: words without blanks
  fingerprint_file "$prog" "$scratch" "$default" "$skins" $gens > "$new/fingerprint.txt" \
    || die "$new/fingerprint.txt: cannot write"
  if grep -q '^[^ ]* failed:' "$new/fingerprint.txt"; then
    grep '^[^ ]* failed:' "$new/fingerprint.txt" | while read -r key rest; do
      echo "partial.sh: $prog: $(describe "$key") $rest" >&2
    done
    die "$name: no fingerprint of $prog; the archive is not replaced"
  fi
  mkdir "$new/fingerprint-networks" || die "$new/fingerprint-networks: cannot create"
  for p in $PRESETS; do
    cp "$scratch/shell-$p.net" "$scratch/nucleus-$p.net" "$new/fingerprint-networks/" \
      || die "$new/fingerprint-networks: cannot write"
  done
  rm -rf "${archive:?}/$name" && mv "$new" "$archive/$name" || die "$archive/$name: cannot replace"
  rm -rf "$scratch"
  trap - EXIT
  echo "$name: $(grep '^fingerprint ' "$archive/$name/fingerprint.txt") (generators $gens; skins $skins)"
}

restore() {
  work=$1 name=$2 archive=$3 prog=$4
  [ -d "$archive/$name" ] || return 0
  kept="$archive/$name/fingerprint.txt"
  if [ ! -f "$kept" ]; then
    if [ -f "$archive/$name/source.cksum" ]; then
      echo "$name: the partial archive is keyed by the cksum of the sources (an older verify/partial.sh), not by what the program computes; not used, the group starts afresh"
    else
      echo "$name: the partial archive has no fingerprint.txt; not used, the group starts afresh"
    fi
    return 0
  fi
  gens=$(sed -n 's/^generators //p' "$kept")
  skins=$(sed -n 's/^skins //p' "$kept")
  for g in $(plan_values "$archive/$name" "$name" rng); do
    case " $gens " in
      *" $g "*) ;;
      *) echo "$name: the archived plans name the generator $g, of which the archive's fingerprint has no computation; not used, the group starts afresh"
         return 0 ;;
    esac
  done
  # shellcheck disable=SC2046 # the skins: words without blanks
  for s in $(skin_text $(plan_values "$archive/$name" "$name" skin)); do
    case " $skins " in
      *" $s "*) ;;
      *) echo "$name: the archived plans name the skin $s, of which the archive's fingerprint has no computation; not used, the group starts afresh"
         return 0 ;;
    esac
  done
  [ -n "$gens" ] && [ -n "$skins" ] || die "$kept: no generators or no skins"
  for g in $gens $skins; do
    value_ok "$g" || die "$kept: '$g' is not a generator name or a skin"
  done
  scratch=$(mktemp -d "${TMPDIR:-/tmp}/partial.XXXXXX") || die "cannot make a temporary directory"
  trap 'rm -rf "$scratch"' EXIT
  # shellcheck disable=SC2086 # the generators: words without blanks
  nets=-
  [ -d "$archive/$name/fingerprint-networks" ] && nets="$archive/$name/fingerprint-networks"
  case $nets in /* | -) ;; *) nets="$(pwd)/$nets" ;; esac
  fingerprint "$prog" "$scratch" "$nets" "$skins" $gens > "$scratch/now" || die "$prog: no fingerprint"
  # Each archived computation against this program's: the ones that differ.
  awk 'NR == FNR { now[$1] = substr($0, length($1) + 2); next }
       /^#/ || $1 == "generators" || $1 == "skins" || $1 == "default-generator" || $1 == "fingerprint" { next }
       { was = substr($0, length($1) + 2)
         if (!($1 in now)) print $1 " is not computed by this program"
         else if (now[$1] != was) print $1 " " now[$1] ", archived " was }' \
    "$scratch/now" "$kept" > "$scratch/changed"
  if [ -s "$scratch/changed" ]; then
    echo "$name: the partial archive was made by a program that computes otherwise; not used, the group starts afresh:"
    while read -r key rest; do
      case $rest in
        "failed: "*) echo "  $(describe "$key") failed in this program: ${rest#failed: }" ;;
        *) echo "  $(describe "$key") changed: cksum $rest" ;;
      esac
    done < "$scratch/changed"
    rm -rf "$scratch"
    trap - EXIT
    return 0
  fi
  rm -rf "$scratch"
  trap - EXIT
  echo "$name: the program computes as the one that made the partial archive ($(grep '^fingerprint ' "$kept"))"
  for d in $(sweep_dirs "$archive/$name" "$name"); do
    from="$archive/$name/$d" to="$work/$d"
    if [ -f "$to/plan.txt" ] && ! cmp -s "$from/plan.txt" "$to/plan.txt"; then
      echo "$name: $d: the local plan is another study; the archived one is not used"
      continue
    fi
    mkdir -p "$to" || die "$to: cannot create"
    copied=0
    for f in "$from"/*; do
      base=${f##*/}
      [ -f "$f" ] || continue
      [ -f "$to/$base" ] && continue
      case $base in checkpoint-t*.txt)  # stale if the local task is further on
        task=${base#checkpoint-t}; task=${task%.txt}
        newer=0
        for r in "$to"/result-t"$task"-k*.csv; do
          [ -f "$r" ] && [ ! -f "$from/${r##*/}" ] && newer=1
        done
        [ $newer -eq 1 ] && continue ;;
      esac
      cp "$f" "$to/$base.part" && mv "$to/$base.part" "$to/$base" \
        || die "$to/$base: cannot write"
      copied=$((copied + 1))
    done
    echo "$name: $d: $copied files restored from the partial archive"
  done
}

[ $# -ge 1 ] || die "usage: partial.sh save|restore WORK NAME ARCHIVE SHELLBD, drop NAME ARCHIVE, or fingerprint SHELLBD [GENERATOR ...]"
verb=$1
shift
# The program of save, restore and fingerprint runs in a temporary directory.
case $verb in save | restore) i=4 ;; fingerprint) i=1 ;; *) i=0 ;; esac
if [ $i -gt 0 ] && [ $# -ge $i ]; then
  eval "prog=\${$i}"
  case $prog in
    /*) ;;
    */*) prog="$(pwd)/$prog" ;;
  esac
  [ $i -eq 4 ] && set -- "$1" "$2" "$3" "$prog"
  [ $i -eq 1 ] && { shift; set -- "$prog" "$@"; }
fi
case $verb in
  save)
    [ $# -eq 4 ] || die "save: needs WORK NAME ARCHIVE SHELLBD"
    save "$@" ;;
  restore)
    [ $# -eq 4 ] || die "restore: needs WORK NAME ARCHIVE SHELLBD"
    restore "$@" ;;
  drop)
    [ $# -eq 2 ] || die "drop: needs NAME ARCHIVE"
    rm -rf "${2:?}/${1:?}" || die "$2/$1: cannot remove" ;;
  fingerprint)
    [ $# -ge 1 ] || die "fingerprint: needs SHELLBD [GENERATOR ...]"
    prog=$1
    shift
    scratch=$(mktemp -d "${TMPDIR:-/tmp}/partial.XXXXXX") || die "cannot make a temporary directory"
    trap 'rm -rf "$scratch"' EXIT
    if [ $# -eq 0 ]; then
      default=$(default_generator "$prog" "$scratch") || exit 1
      # shellcheck disable=SC2046 # the generators: words without blanks
      set -- $( { echo "$default"; echo mt19937; } | awk '!seen[$0]++')
    else
      default=$(default_generator "$prog" "$scratch") || exit 1
    fi
    for g in "$@"; do
      generator_ok "$g" || die "fingerprint: '$g' is not a generator name"
    done
    fingerprint_file "$prog" "$scratch" "$default" 0.3 "$@" ;;
  *) die "$verb: not save, restore, drop or fingerprint" ;;
esac
exit 0
