#!/bin/sh
# tests/man_check.sh: the committed manual page man/shellbd.1 against the
# built program.
#
#  1. regeneration: man/mkman.sh run on $SHELLBD must reproduce
#     man/shellbd.1 byte for byte (a help text changed without
#     `make man-update` fails here);
#  2. read back: for every command of `shellbd --help`, the page's section
#     `.SS "shellbd COMMAND"`, with troff's escapes undone, must equal
#     `shellbd help COMMAND` -- an independent check of the generator;
#  3. the page must render without warnings (groff -man -ww), when groff
#     is installed.
#
# Run by `make check` with SHELLBD and srcdir set; standalone:
#   SHELLBD=./shellbd srcdir=. sh tests/man_check.sh
# Exit 0 when every case passes; last line "N passed, M failed".

SHELLBD=${SHELLBD:-./shellbd}
srcdir=${srcdir:-.}
page="$srcdir/man/shellbd.1"

passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }

work=$(mktemp -d "${TMPDIR:-/tmp}/man_check.XXXXXX") || {
  echo "man_check: cannot create a temporary directory" >&2
  exit 1
}
trap 'rm -rf "$work"' EXIT
trap 'exit 1' HUP INT TERM

if [ ! -r "$page" ]; then
  echo "man_check: cannot read $page"
  echo "0 passed, 1 failed"
  exit 1
fi

# 1. regeneration
if ${SHELL:-/bin/sh} "$srcdir/man/mkman.sh" "$SHELLBD" > "$work/shellbd.1"; then
  if diff "$page" "$work/shellbd.1" > "$work/regen.diff"; then
    pass
  else
    fail "man/shellbd.1 is not what man/mkman.sh makes of $SHELLBD (run 'make man-update'):"
    head -n 40 "$work/regen.diff" | sed 's/^/    /'
  fi
else
  fail "man/mkman.sh failed"
fi

# 2. read back each command's section from the committed page
commands=$("$SHELLBD" --help | awk '
  /^commands:/ { on = 1; next }
  on && /^  [a-z]/ { print $1; next }
  on { on = 0 }' | grep -v '^help$')
n=0
for c in $commands; do
  n=$((n + 1))
  # The lines between `.SS "shellbd C"` + `.nf` and the next `.fi`,
  # unescaped: '\&' at a line start, '\-' -> '-', '\e' -> '\'.
  awk -v want=".SS \"shellbd $c\"" '
    $0 == want { on = 1; getline; next }
    on && $0 == ".fi" { exit }
    on { print }' "$page" |
    sed -e 's/^\\&//' -e 's/\\-/-/g' -e 's/\\e/\\/g' > "$work/section"
  "$SHELLBD" help "$c" > "$work/help" 2>&1
  if [ ! -s "$work/section" ]; then
    fail "$c: no section '.SS \"shellbd $c\"' in man/shellbd.1"
  elif diff "$work/help" "$work/section" > "$work/section.diff"; then
    pass
  else
    fail "$c: the man page's section differs from 'shellbd help $c':"
    head -n 20 "$work/section.diff" | sed 's/^/    /'
  fi
done
if [ "$n" -ge 10 ]; then
  pass
else
  fail "only $n commands in 'shellbd --help'"
fi

# 3. rendering
if command -v groff >/dev/null 2>&1; then
  if groff -man -ww -z "$page" > "$work/groff.out" 2>&1 && [ ! -s "$work/groff.out" ]; then
    pass
  else
    fail "groff -man -ww: $(head -n 5 "$work/groff.out")"
  fi
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
