#!/bin/sh
# verify/partial.sh: keep the finished part of a full-tier group that has not
# finished, so that its sweeps go on from there in another build, on another
# machine or in a later session (make verify-archive saves, make verify
# restores).  A full-tier group can need days of CPU (verify/README.md),
# longer than a machine may run; its sweeps resume bit for bit from their
# work directories (docs/protocol.md), so the work directory is what to keep.
#
#   partial.sh save    WORK NAME ARCHIVE SRCDIR
#   partial.sh restore WORK NAME ARCHIVE SRCDIR
#   partial.sh drop    NAME ARCHIVE
#
# The sweep work directories of group NAME are those holding a plan.txt at
# or below WORK/NAME and WORK/NAME.work.  Of each, save keeps plan.txt, the
# results of finished tensions (result-*.csv) and the checkpoints of running
# ones (checkpoint-*.txt), in ARCHIVE/NAME/ under the same relative paths.
# The built shells are not kept: a resumed task builds its shell again from
# the same derived seed, the same bytes.
#
# A result is only as good as the code that made it, and mixing the results
# of two builds would break "same seed, same bits".  So save records the
# cksum of each of SRCDIR's sources (every .c and .h under src/) in
# ARCHIVE/NAME/source.cksum, and restore uses an archive only when the
# sources it builds from have the same cksum; otherwise it says so and the
# group starts afresh.  restore never replaces a file WORK already has (a
# local file is as new or newer), nor adds a checkpoint of a task that WORK
# has carried further (it has a result the archive lacks), and skips a work
# directory whose local plan.txt is not the archived one (another study).
# Exit status 0, or 1 on an error (a message on stderr).
set -u

die() {
  echo "partial.sh: $*" >&2
  exit 1
}

source_cksum() {  # SRCDIR -> "CRC SIZE FILE" of each library and program source
  (cd "$1" && find src -type f \( -name '*.c' -o -name '*.h' \) | LC_ALL=C sort \
     | xargs cksum) || die "$1: cannot read the sources"
}

sweep_dirs() {  # WORK NAME -> the work directories of the group, relative to WORK
  (cd "$1" && for top in "$2" "$2.work"; do
     [ -d "$top" ] && find "$top" -name plan.txt -type f
   done) | sed 's,/plan\.txt$,,' | LC_ALL=C sort -u
}

save() {
  work=$1 name=$2 archive=$3 srcdir=$4
  dirs=$(sweep_dirs "$work" "$name")
  [ -n "$dirs" ] || return 0
  mkdir -p "$archive" || die "$archive: cannot create"
  new="$archive/$name.new.$$"
  rm -rf "$new"
  trap 'rm -rf "$new"' EXIT
  for d in $dirs; do
    mkdir -p "$new/$d" || die "$new/$d: cannot create"
    for f in "$work/$d"/plan.txt "$work/$d"/result-*.csv "$work/$d"/checkpoint-*.txt; do
      [ -f "$f" ] || continue
      cp "$f" "$new/$d/" || die "$f: cannot copy"
    done
    echo "$name: kept $d: $(ls "$new/$d" | grep -c '^result-') results, $(ls "$new/$d" | grep -c '^checkpoint-') checkpoints"
  done
  source_cksum "$srcdir" > "$new/source.cksum" || die "$new/source.cksum: cannot write"
  rm -rf "${archive:?}/$name" && mv "$new" "$archive/$name" || die "$archive/$name: cannot replace"
  trap - EXIT
}

restore() {
  work=$1 name=$2 archive=$3 srcdir=$4
  [ -f "$archive/$name/source.cksum" ] || return 0
  sums=$(source_cksum "$srcdir") || exit 1
  archived=$(cat "$archive/$name/source.cksum") \
    || die "$archive/$name/source.cksum: cannot read"
  if [ "$sums" != "$archived" ]; then
    changed=$(printf '%s\n' "$sums" | diff - "$archive/$name/source.cksum" \
              | awk '/^[<>]/ { print $4 }' | LC_ALL=C sort -u | tr '\n' ' ')
    echo "$name: the partial archive was made from other sources (${changed% }); not used, the group starts afresh"
    return 0
  fi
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

[ $# -ge 1 ] || die "usage: partial.sh save|restore WORK NAME ARCHIVE SRCDIR, or drop NAME ARCHIVE"
verb=$1
shift
case $verb in
  save)
    [ $# -eq 4 ] || die "save: needs WORK NAME ARCHIVE SRCDIR"
    save "$@" ;;
  restore)
    [ $# -eq 4 ] || die "restore: needs WORK NAME ARCHIVE SRCDIR"
    restore "$@" ;;
  drop)
    [ $# -eq 2 ] || die "drop: needs NAME ARCHIVE"
    rm -rf "${2:?}/${1:?}" || die "$2/$1: cannot remove" ;;
  *) die "$verb: not save, restore or drop" ;;
esac
exit 0
