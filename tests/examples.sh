#!/bin/sh
# tests/examples.sh: runs the example programs of docs/examples/ (built by
# `make check` from docs/examples/NAME.c against the in-tree library, as
# tests/example_NAME) and compares what each prints with its captured output
# docs/examples/NAME.out.
#
# The comparison is exact: the examples print a few significant digits
# (%.4f, %.4g) so that their output does not depend on the last bits of
# the arithmetic.  A program that fails, prints to stderr or prints
# anything else fails its case, with the diff.
#
# Run by `make check` with srcdir and abs_top_builddir set; standalone:
#   srcdir=. abs_top_builddir=$(pwd) sh tests/examples.sh
# Exit 0 when every case passes; last line "N passed, M failed".
#
# To refresh a captured output after a deliberate change of an example or
# of the library, run the program and review the new output before
# committing it:  tests/example_NAME > $(srcdir)/docs/examples/NAME.out

srcdir=${srcdir:-.}
builddir=${abs_top_builddir:-.}
EXAMPLES=${EXAMPLES:-"degree_histogram trajectory zero_t fit_eq3 heun"}

passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }

work=$(mktemp -d "${TMPDIR:-/tmp}/examples.XXXXXX") || {
  echo "examples: cannot create a temporary directory" >&2
  exit 1
}
trap 'rm -rf "$work"' EXIT
trap 'exit 1' HUP INT TERM

for e in $EXAMPLES; do
  program="$builddir/tests/example_$e"
  expected="$srcdir/docs/examples/$e.out"
  if [ ! -x "$program" ]; then
    fail "$e: $program not built"
    continue
  fi
  if [ ! -r "$expected" ]; then
    fail "$e: no captured output $expected"
    continue
  fi
  (cd "$work" && "$program") > "$work/$e.out" 2> "$work/$e.err"
  status=$?
  if [ "$status" -ne 0 ]; then
    fail "$e: exit status $status; stderr: $(cat "$work/$e.err")"
  elif [ -s "$work/$e.err" ]; then
    fail "$e: wrote to stderr: $(cat "$work/$e.err")"
  elif ! diff "$expected" "$work/$e.out" > "$work/$e.diff"; then
    fail "$e: output differs from docs/examples/$e.out:"
    sed 's/^/    /' "$work/$e.diff"
  else
    pass
  fi
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
