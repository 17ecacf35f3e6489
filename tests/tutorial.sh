#!/bin/sh
# tests/tutorial.sh: runs every command of docs/tutorial.md, so that the
# tutorial never goes stale.
#
# The runnable blocks are the fenced code blocks opened by a line "```sh"
# (output is shown in "```text" blocks, which are not run).  Each block is
# written to its own script and run with $SHELL -e, in order, in one
# temporary directory (later steps use the files of earlier ones), with
# `shellbd` defined as a function calling $SHELLBD.  A block fails when its
# script exits non-zero or when any shellbd call in it fails -- also one
# inside a pipeline, whose status sh -e would not see (the function records
# it).  Without gnuplot, `shellbd plot` runs with --no-render (data and
# script only) and the test says so.
#
# Run by `make check` with SHELLBD and srcdir set; standalone:
#   SHELLBD=./shellbd sh tests/tutorial.sh   (from the build tree).
# Exit 0 when every block passes; last line "N passed, M failed".

SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}
tutorial="$srcdir/docs/tutorial.md"
# The tutorial has eleven steps, most with several blocks; fewer than this
# many blocks means the extraction no longer matches the document.
min_blocks=15

passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }

case $SHELLBD in
  /*) ;;
  *) SHELLBD="$(pwd)/$SHELLBD" ;;
esac
if [ ! -r "$tutorial" ]; then
  echo "tutorial: cannot read $tutorial"
  echo "0 passed, 1 failed"
  exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/tutorial.XXXXXX") || {
  echo "tutorial: cannot create a temporary directory" >&2
  exit 1
}
trap 'rm -rf "$work"' EXIT
trap 'exit 1' HUP INT TERM
mkdir "$work/run"

# blockK.sh for the K-th "```sh" block, and blockK.line its first line.
awk -v dir="$work" '
  /^```sh[ \t]*$/ { k++; f = dir "/block" k ".sh"; on = 1
                    print NR + 1 > (dir "/block" k ".line"); next }
  on && /^```/ { on = 0; close(f); next }
  on { print > f }
  END { print k + 0 > (dir "/count") }' "$tutorial"
count=$(cat "$work/count")
if [ "$count" -ge "$min_blocks" ]; then
  pass
else
  fail "only $count sh blocks in $tutorial (expected at least $min_blocks)"
fi

no_render=
if ! command -v "${SHELLBD_GNUPLOT:-gnuplot}" >/dev/null 2>&1; then
  no_render=yes
  echo "tutorial: no gnuplot: 'shellbd plot' runs with --no-render"
fi

# The prelude of every block: the shellbd function.
cat > "$work/prelude.sh" <<PRELUDE
shellbd() {
  if [ "\$1" = plot ] && [ -n "$no_render" ]; then set -- "\$@" --no-render; fi
  # "|| status=" and not "status=\$?": under sh -e a bare failing call
  # would end the (pipeline's sub)shell before it is recorded.
  status=0
  "$SHELLBD" "\$@" || status=\$?
  if [ \$status -ne 0 ]; then
    echo "shellbd \$*: exit status \$status" >> "$work/calls-failed"
  fi
  return \$status
}
PRELUDE

start=$(date +%s)
k=1
while [ "$k" -le "$count" ]; do
  line=$(cat "$work/block$k.line")
  rm -f "$work/calls-failed"
  cat "$work/prelude.sh" "$work/block$k.sh" > "$work/run-block$k.sh"
  (cd "$work/run" && ${SHELL:-/bin/sh} -e "$work/run-block$k.sh") \
    > "$work/out$k" 2>&1
  status=$?
  if [ "$status" -eq 0 ] && [ ! -s "$work/calls-failed" ]; then
    pass
  else
    fail "block $k (docs/tutorial.md:$line): exit status $status; $(cat "$work/calls-failed" 2>/dev/null)"
    sed 's/^/    /' "$work/out$k" | tail -n 20
  fi
  k=$((k + 1))
done
echo "tutorial: $count blocks in $(($(date +%s) - start)) s wall"

# Every figure the tutorial shows from docs/figures/ must exist.
for f in $(sed -n 's/.*](figures\/\([^)]*\)).*/\1/p' "$tutorial"); do
  if [ -r "$srcdir/docs/figures/$f" ]; then
    pass
  else
    fail "docs/tutorial.md shows figures/$f, which does not exist"
  fi
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
